//! `prm bench SCENE`: time each planner phase on its own over several seeded runs.
//!
//! Every run `r` (of `--repeat R`) uses seed `seed + r` and times, separately,
//! [`Roadmap::build`], [`Roadmap::enhance`], [`Roadmap::query`] (the scene's `[query]`, or
//! `--start`/`--goal`) and [`prm_core::smooth`]. Without a query only build and enhancement
//! are timed. The report gives the median, min and max of each phase, the roadmap size, the
//! collision checks per second (counted by the scene checker), the roadmap's own memory
//! estimate ([`Roadmap::memory_bytes`]) and the process's peak resident memory (`VmHWM` of
//! `/proc/self/status`; "unavailable" on systems without it).
//!
//! A run's roadmap is built once from its sample count and enhanced once: unlike `prm plan`,
//! it does not keep growing until start and goal are connected (`--max-samples` caps the
//! draws of its build and enhancement). When the scene has a query and no run found a path,
//! the report is printed and the command exits 1.
//!
//! The first query call of a run is reported on its own (`query_first`): it pays for any
//! structure the roadmap builds lazily for its queries (the landmark table, tens of
//! milliseconds at 10^4 nodes). The query is then repeated (at least [`QUERY_MIN_REPEATS`]
//! and at most [`QUERY_REPEATS`] times, stopping after about [`QUERY_BUDGET`]) and the median
//! of these repeats is the run's query time: one query takes microseconds, below the noise of
//! a single clock reading. This is the multi-query case the roadmap exists for: the roadmap
//! is shared and `query` never changes it.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Args;
use prm_core::{
    EdgeChecking, PlanOptions, QueryIndex, QueryIndexDeclined, QueryOutcome, RejectedEdges,
    Roadmap, Termination, no_progress,
};
use serde_json::{Value, json};

use crate::args::{PlannerFlags, QueryFlags};
use crate::error::{CliError, CliResult};
use crate::job::{self, LoadedScene};

/// Most runs `--repeat` asks for (each is a whole build: more is a mistake, not a benchmark).
const MAX_REPEAT: usize = 10_000;

/// Most times one run's query is repeated.
pub const QUERY_REPEATS: usize = 21;
/// Fewest times one run's query is repeated.
pub const QUERY_MIN_REPEATS: usize = 7;
/// Time after which a run stops repeating its query (once it ran [`QUERY_MIN_REPEATS`] times).
pub const QUERY_BUDGET: Duration = Duration::from_millis(50);

/// Arguments of `prm bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Scene file (.toml or .json).
    pub scene: PathBuf,

    #[command(flatten)]
    pub planner: PlannerFlags,

    #[command(flatten)]
    pub query: QueryFlags,

    /// Number of seeded runs (seeds seed .. seed + R - 1).
    #[arg(long, value_name = "R", default_value_t = 5, value_parser = crate::args::whole::<usize>(1))]
    pub repeat: usize,

    /// Skip path smoothing.
    #[arg(long)]
    pub no_smooth: bool,

    /// Prepare each roadmap for many queries before querying it (a contraction hierarchy,
    /// see `prm query --index`), timed as its own phase; roadmaps where it would not pay
    /// (more than two dimensions, large k, or A* doing less work in its trial) are queried
    /// with landmarks as without it.
    #[arg(long)]
    pub query_index: bool,

    /// Print exactly one JSON object on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// What one seeded run measured.
#[derive(Debug, Clone, Default)]
struct Run {
    seed: u64,
    build: Duration,
    enhance: Duration,
    query: Option<Duration>,
    /// The first query call alone (it may build lazy query structures, e.g. landmarks).
    query_first: Option<Duration>,
    smooth: Option<Duration>,
    /// Time to prepare the query index (with `--query-index`).
    index: Option<Duration>,
    /// The index made (`None`: not asked for or declined).
    index_made: Option<QueryIndex>,
    /// Why it was declined.
    index_declined: Option<QueryIndexDeclined>,
    nodes: usize,
    edges: usize,
    components: usize,
    memory_bytes: usize,
    /// Nodes and edges right after the build (before enhancement).
    build_nodes: usize,
    build_edges: usize,
    /// Collision checks (configurations + motions) made by build and by enhancement.
    build_checks: u64,
    enhance_checks: u64,
    found: Option<bool>,
    raw_length: Option<f64>,
    smooth_length: Option<f64>,
    stopped: Option<String>,
}

/// Median, min and max of some values.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stats {
    median: f64,
    min: f64,
    max: f64,
}

impl Stats {
    /// `None` for no values.
    fn of(values: impl IntoIterator<Item = f64>) -> Option<Self> {
        Self::of_with(values, false)
    }

    /// [`of`](Self::of) for counts (nodes, edges, components, checks, bytes): the median of
    /// an even number of runs is the lower middle one, a count some run had (not 1.5
    /// components).
    fn of_counts(values: impl IntoIterator<Item = f64>) -> Option<Self> {
        Self::of_with(values, true)
    }

    fn of_with(values: impl IntoIterator<Item = f64>, counts: bool) -> Option<Self> {
        let mut v: Vec<f64> = values.into_iter().collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 || counts {
            v[(n - 1) / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Some(Self {
            median,
            min: v[0],
            max: v[n - 1],
        })
    }

    fn json(self) -> Value {
        json!({ "median": self.median, "min": self.min, "max": self.max })
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn total_checks(loaded: &LoadedScene) -> u64 {
    let c = loaded.checkers.checker().checks();
    c.configurations + c.motions
}

/// Runs `prm bench`.
pub fn run(args: BenchArgs) -> CliResult {
    if args.repeat == 0 {
        return Err(CliError::input("--repeat is 0, but it must be at least 1"));
    }
    if args.repeat > MAX_REPEAT {
        return Err(CliError::input(format!(
            "--repeat is {}, but it must be at most {MAX_REPEAT}",
            args.repeat
        )));
    }
    let loaded = job::load_scene_for(&args.scene, &args.planner)?;
    let options = job::plan_options(
        &loaded.scene,
        &loaded.origin,
        &args.planner,
        !args.no_smooth,
    )?;
    let has_query = loaded.scene.query_start().is_some()
        || loaded.scene.query_goal().is_some()
        || args.query.start.is_some()
        || args.query.goal.is_some();
    let ends = if has_query {
        Some(job::query_of(&loaded, &args.query)?)
    } else {
        None
    };
    if options
        .roadmap
        .seed
        .checked_add(args.repeat as u64 - 1)
        .is_none()
    {
        return Err(CliError::input(format!(
            "--seed {} with --repeat {} would go past the largest seed, {}",
            options.roadmap.seed,
            args.repeat,
            u64::MAX
        )));
    }
    // a benchmark runs to its sample budget; a deadline applies only when asked for
    let timeout = args
        .planner
        .timeout
        .or(loaded.scene.planner().timeout)
        .and(options.timeout);
    let runs = job::with_threads(args.planner.threads, || {
        (0..args.repeat as u64)
            .map(|r| {
                let seed = options.roadmap.seed + r;
                one_run(
                    &loaded,
                    &options,
                    seed,
                    timeout,
                    ends.as_ref(),
                    args.query_index,
                )
            })
            .collect::<CliResult<Vec<Run>>>()
    })??;
    let threads = args
        .planner
        .threads
        .unwrap_or_else(rayon::current_num_threads);
    let peak = peak_memory_bytes();
    if args.json {
        outln!(
            "{}",
            bench_json(&loaded, &options, threads, &runs, peak, !args.no_smooth)
        );
    } else {
        print_table(&loaded, &options, threads, &runs, peak);
    }
    // a query that no run answered is no path (exit 1), as for plan and query, after the
    // whole report
    let asked = runs.iter().filter(|r| r.found.is_some()).count();
    if asked > 0 && !runs.iter().any(|r| r.found == Some(true)) {
        let which = match asked {
            1 => "the run found none".to_string(),
            n => format!("none of the {n} runs found one"),
        };
        return Err(CliError::no_answer(format!(
            "no path: {which} (bench keeps each roadmap at its --samples; prm plan grows it until solved)"
        )));
    }
    Ok(())
}

fn one_run(
    loaded: &LoadedScene,
    options: &PlanOptions,
    seed: u64,
    timeout: Option<Duration>,
    ends: Option<&(Vec<f64>, Vec<f64>)>,
    query_index: bool,
) -> CliResult<Run> {
    let ctx = loaded.checkers.context();
    let mut roadmap_options = options.roadmap.clone();
    roadmap_options.seed = seed;
    let mut termination = Termination::none().with_max_samples(options.sample_budget());
    if let Some(t) = timeout {
        termination.deadline = Instant::now().checked_add(t);
    }
    let fail = |e: &dyn std::fmt::Display| CliError::input(format!("{}: {e}", loaded.origin));

    let mut run = Run {
        seed,
        ..Run::default()
    };
    loaded.checkers.checker().reset_checks();
    let t = Instant::now();
    let (mut roadmap, grown) = Roadmap::build_reporting(
        &ctx,
        &roadmap_options,
        (RejectedEdges::Discard, EdgeChecking::Eager),
        &termination,
        &mut no_progress,
    )
    .map_err(|e| fail(&e))?;
    // as `prm build`: every draw in collision is a scene without free space (exit 2; without
    // a budget `build_reporting` says so itself, here the sample budget ends the drawing
    // first); a deadline before the first node is reported with the run (`stopped`)
    if roadmap.node_count() == 0 && grown.stopped == Some(prm_core::StopReason::SampleBudget) {
        return Err(fail(&prm_core::BuildRoadmapError::NoValidSamples {
            attempts: grown.samples_drawn,
        }));
    }
    run.build = t.elapsed();
    run.build_checks = total_checks(loaded);
    run.build_nodes = roadmap.node_count();
    run.build_edges = roadmap.edge_count();

    loaded.checkers.checker().reset_checks();
    let t = Instant::now();
    let e = roadmap
        .enhance(&ctx, &options.enhance, &termination, &mut no_progress)
        .map_err(|e| fail(&e))?;
    run.enhance = t.elapsed();
    run.enhance_checks = total_checks(loaded);
    run.stopped = grown.stopped.or(e.stopped).map(|s| s.to_string());

    run.nodes = roadmap.node_count();
    run.edges = roadmap.edge_count();
    run.components = roadmap.component_count();

    if query_index {
        let t = Instant::now();
        match roadmap.prepare_queries() {
            Ok(i) => run.index_made = Some(i),
            Err(why) => run.index_declined = Some(why),
        }
        run.index = Some(t.elapsed());
    }

    if let Some((start, goal)) = ends {
        let timed = || -> CliResult<(Duration, QueryOutcome)> {
            let t = Instant::now();
            let a = roadmap
                .query(&ctx, start, goal, &options.query)
                .map_err(|e| fail(&e))?;
            Ok((t.elapsed(), a))
        };
        // the first call alone (lazy structures), then the repeats on their own budget
        let (first, mut answer) = timed()?;
        run.query_first = Some(first);
        let mut times = Vec::with_capacity(QUERY_REPEATS);
        let began = Instant::now();
        // at least QUERY_MIN_REPEATS, so one preempted call cannot be the median
        while times.len() < QUERY_MIN_REPEATS
            || (times.len() < QUERY_REPEATS && began.elapsed() < QUERY_BUDGET)
        {
            let (t, a) = timed()?;
            times.push(t);
            answer = a;
        }
        times.sort();
        run.query = times.get(times.len() / 2).copied();
        match answer {
            QueryOutcome::Found(s) => {
                run.found = Some(true);
                run.raw_length = Some(s.path.length());
                if let Some(smooth) = &options.smooth {
                    let opts = smooth.clone().with_seed(seed);
                    let t = Instant::now();
                    let r = prm_core::smooth(&ctx, &s.path, &opts);
                    run.smooth = Some(t.elapsed());
                    run.smooth_length = Some(r.final_length);
                }
            }
            _ => run.found = Some(false),
        }
    }
    // the roadmap ready for queries, whatever this run's query needed (a straight-line
    // answer lays out nothing): search layout, adjacency, and the query index or the
    // landmark table
    if run.index_made.is_none() {
        let _ = roadmap.landmarks();
    }
    run.memory_bytes = roadmap.memory_bytes();
    Ok(run)
}

/// Peak resident set size of this process (`VmHWM`), when the system reports it.
pub fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line
        .trim_start_matches("VmHWM:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

/// Collision checks per second of a phase, over the runs.
fn rate(runs: &[Run], checks: impl Fn(&Run) -> u64, time: impl Fn(&Run) -> Duration) -> f64 {
    let c: u64 = runs.iter().map(&checks).sum();
    let t: f64 = runs.iter().map(|r| time(r).as_secs_f64()).sum();
    if t > 0.0 { c as f64 / t } else { 0.0 }
}

fn stats_ms(runs: &[Run], f: impl Fn(&Run) -> Option<Duration>) -> Option<Stats> {
    Stats::of(runs.iter().filter_map(|r| f(r).map(ms)))
}

fn connect_name(options: &PlanOptions) -> &'static str {
    options.roadmap.strategy.name()
}

fn connection_name(options: &PlanOptions) -> String {
    match options.roadmap.connection {
        prm_core::Connection::KNearest(k) => format!("k {k}"),
        prm_core::Connection::Radius(r) => format!("radius {r}"),
        _ => "k* (PRM*)".to_string(),
    }
}

/// `x` to six significant digits for the settings line (the JSON keeps every digit):
/// `0.0141421` for a resolution of `0.01414213562373095`.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let digits = 6 - (x.abs().log10().floor() as i32 + 1);
    let scale = 10f64.powi(digits.clamp(-300, 300));
    let r = (x * scale).round() / scale;
    if r.is_finite() {
        r.to_string()
    } else {
        x.to_string()
    }
}

/// How arm motions are checked, for an arm (point robots' motions are always exact).
fn arm_edge_check(loaded: &LoadedScene) -> Option<prm_scene::ArmEdgeCheck> {
    matches!(loaded.scene.robot(), prm_scene::Robot::PlanarArm(_))
        .then(|| loaded.checkers.checker().edge_check())
}

fn bench_json(
    loaded: &LoadedScene,
    options: &PlanOptions,
    threads: usize,
    runs: &[Run],
    peak: Option<u64>,
    smooth: bool,
) -> Value {
    let opt = |s: Option<Stats>| s.map_or(Value::Null, Stats::json);
    let median_of =
        |f: &dyn Fn(&Run) -> f64| Stats::of_counts(runs.iter().map(f)).map(|s| s.median);
    let nodes = median_of(&|r| r.nodes as f64).unwrap_or(0.0);
    let edges = median_of(&|r| r.edges as f64).unwrap_or(0.0);
    let memory = median_of(&|r| r.memory_bytes as f64).unwrap_or(0.0);
    let per_run: Vec<Value> = runs
        .iter()
        .map(|r| {
            json!({
                "seed": r.seed,
                "build_ms": ms(r.build),
                "enhance_ms": ms(r.enhance),
                "query_ms": r.query.map(ms),
                "query_first_ms": r.query_first.map(ms),
                "smooth_ms": r.smooth.map(ms),
                "query_index_ms": r.index.map(ms),
                "query_index_shortcuts": r.index_made.map(|i| i.shortcuts),
                "build_nodes": r.build_nodes,
                "build_edges": r.build_edges,
                "nodes": r.nodes,
                "edges": r.edges,
                "components": r.components,
                "memory_bytes": r.memory_bytes,
                "build_checks": r.build_checks,
                "enhance_checks": r.enhance_checks,
                "found": r.found,
                "raw_path_length": r.raw_length,
                "path_length": r.smooth_length.or(r.raw_length),
                "stopped": r.stopped,
            })
        })
        .collect();
    json!({
        "scene": loaded.scene.name().unwrap_or(&loaded.origin),
        "file": loaded.origin,
        "dof": loaded.checkers.context().space.dof(),
        "samples": options.roadmap.samples,
        "connection": connection_name(options),
        "connect": connect_name(options),
        "metric": options.roadmap.metric.to_string(),
        "sampler": options.roadmap.sampler.name(),
        "edge_check": arm_edge_check(loaded).map(|c| c.to_string()),
        "resolution": loaded.checkers.context().space.resolution(),
        "threads": threads,
        "repeat": runs.len(),
        "seeds": runs.iter().map(|r| r.seed).collect::<Vec<_>>(),
        "smooth": smooth,
        "timings_ms": {
            "build": opt(stats_ms(runs, |r| Some(r.build))),
            "enhance": opt(stats_ms(runs, |r| Some(r.enhance))),
            "query": opt(stats_ms(runs, |r| r.query)),
            "query_first": opt(stats_ms(runs, |r| r.query_first)),
            "smooth": opt(stats_ms(runs, |r| r.smooth)),
            "query_index": opt(stats_ms(runs, |r| r.index)),
        },
        "query_index": {
            "asked": runs.iter().any(|r| r.index.is_some()),
            "made": runs.iter().filter(|r| r.index_made.is_some()).count(),
            "shortcuts": opt(Stats::of_counts(runs.iter().filter_map(|r| r.index_made.map(|i| i.shortcuts as f64)))),
        },
        "roadmap": {
            "build_nodes": opt(Stats::of_counts(runs.iter().map(|r| r.build_nodes as f64))),
            "build_edges": opt(Stats::of_counts(runs.iter().map(|r| r.build_edges as f64))),
            "nodes": opt(Stats::of_counts(runs.iter().map(|r| r.nodes as f64))),
            "edges": opt(Stats::of_counts(runs.iter().map(|r| r.edges as f64))),
            "components": opt(Stats::of_counts(runs.iter().map(|r| r.components as f64))),
        },
        "path_length": opt(Stats::of(runs.iter().filter_map(|r| r.smooth_length.or(r.raw_length)))),
        "raw_path_length": opt(Stats::of(runs.iter().filter_map(|r| r.raw_length))),
        "found": runs.iter().filter(|r| r.found == Some(true)).count(),
        "collision_checks": {
            "build": opt(Stats::of_counts(runs.iter().map(|r| r.build_checks as f64))),
            "enhance": opt(Stats::of_counts(runs.iter().map(|r| r.enhance_checks as f64))),
            "build_per_second": rate(runs, |r| r.build_checks, |r| r.build),
            "enhance_per_second": rate(runs, |r| r.enhance_checks, |r| r.enhance),
        },
        "memory": {
            "roadmap_bytes": memory,
            "bytes_per_node": if nodes > 0.0 { memory / nodes } else { 0.0 },
            "bytes_per_edge": if edges > 0.0 { memory / edges } else { 0.0 },
            "peak_rss_bytes": peak.map_or(json!("unavailable"), |b| json!(b)),
        },
        "runs": per_run,
    })
}

fn print_table(
    loaded: &LoadedScene,
    options: &PlanOptions,
    threads: usize,
    runs: &[Run],
    peak: Option<u64>,
) {
    let space = loaded.checkers.context().space;
    let first = runs.first().map_or(0, |r| r.seed);
    let last = runs.last().map_or(0, |r| r.seed);
    outln!(
        "scene      {} ({}, {} dof, {})",
        loaded.scene.name().unwrap_or(&loaded.origin),
        loaded.scene.robot().kind_name(),
        space.dof(),
        crate::output::count(loaded.scene.obstacles().len() as u32, "obstacle")
    );
    outln!(
        "settings   {} samples, {}, connect {}, metric {}, sampler {}, resolution {}{}, {} thread{}, {} run{} (seeds {first}..={last})",
        options.roadmap.samples,
        connection_name(options),
        connect_name(options),
        options.roadmap.metric,
        options.roadmap.sampler.name(),
        short(space.resolution()),
        arm_edge_check(loaded).map_or_else(String::new, |c| format!(", {c} arm motions")),
        threads,
        if threads == 1 { "" } else { "s" },
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
    );
    outln!(
        "{:<10} {:>12} {:>12} {:>12}",
        "phase (ms)",
        "median",
        "min",
        "max"
    );
    let row = |name: &str, s: Option<Stats>| match s {
        Some(s) => outln!(
            "{name:<10} {:>12.3} {:>12.3} {:>12.3}",
            s.median,
            s.min,
            s.max
        ),
        None => outln!("{name:<10} {:>12} {:>12} {:>12}", "-", "-", "-"),
    };
    row("build", stats_ms(runs, |r| Some(r.build)));
    row("enhance", stats_ms(runs, |r| Some(r.enhance)));
    row("query", stats_ms(runs, |r| r.query));
    row("1st query", stats_ms(runs, |r| r.query_first));
    row("smooth", stats_ms(runs, |r| r.smooth));
    if runs.iter().any(|r| r.index.is_some()) {
        row("index", stats_ms(runs, |r| r.index));
    }
    let med =
        |f: &dyn Fn(&Run) -> f64| Stats::of_counts(runs.iter().map(f)).map_or(0.0, |s| s.median);
    let nodes = med(&|r| r.nodes as f64);
    let edges = med(&|r| r.edges as f64);
    let memory = med(&|r| r.memory_bytes as f64);
    outln!(
        "roadmap    {nodes} nodes, {edges} edges, {} (medians; after build {} nodes, {} edges)",
        crate::output::count(med(&|r| r.components as f64), "component"),
        med(&|r| r.build_nodes as f64),
        med(&|r| r.build_edges as f64),
    );
    let found = runs.iter().filter(|r| r.found == Some(true)).count();
    let asked = runs.iter().filter(|r| r.found.is_some()).count();
    if asked > 0 {
        let len = Stats::of(runs.iter().filter_map(|r| r.smooth_length.or(r.raw_length)));
        let raw = Stats::of(runs.iter().filter_map(|r| r.raw_length));
        match (len, raw) {
            (Some(l), Some(r)) => outln!(
                "path       found in {found} of {asked} runs, length median {} (raw {})",
                crate::output::length(l.median),
                crate::output::length(r.median)
            ),
            _ => outln!("path       found in {found} of {asked} runs"),
        }
    } else {
        outln!("path       no query in the scene: build and enhancement only");
    }
    outln!(
        "checks     {:.3} M/s in build ({:.0} per build), {:.3} M/s in enhancement",
        rate(runs, |r| r.build_checks, |r| r.build) / 1e6,
        med(&|r| r.build_checks as f64),
        rate(runs, |r| r.enhance_checks, |r| r.enhance) / 1e6,
    );
    if runs.iter().any(|r| r.index.is_some()) {
        let made: Vec<&QueryIndex> = runs.iter().filter_map(|r| r.index_made.as_ref()).collect();
        match Stats::of_counts(made.iter().map(|i| i.shortcuts as f64)) {
            Some(s) if made.len() == runs.len() => outln!(
                "index      contraction hierarchy in every run, {:.0} shortcuts (median); queries search it",
                s.median
            ),
            Some(s) => outln!(
                "index      contraction hierarchy in {} of {} runs ({:.0} shortcuts, median); declined in the others, queried with landmarks",
                made.len(),
                runs.len(),
                s.median
            ),
            None => outln!(
                "index      declined in every run ({}); queries use A* with landmarks",
                runs.iter()
                    .find_map(|r| r.index_declined)
                    .map_or_else(String::new, |w| w.to_string())
            ),
        }
    }
    let per_node = if nodes > 0.0 { memory / nodes } else { 0.0 };
    let peak = peak.map_or("unavailable".to_string(), |b| {
        format!("{:.1} MB", b as f64 / 1e6)
    });
    outln!(
        "memory     roadmap {:.2} MB ({per_node:.1} bytes/node), peak resident {peak}",
        memory / 1e6
    );
    if let Some(s) = runs.iter().find_map(|r| r.stopped.as_deref()) {
        outln!("note       a run stopped early: {s}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_of_odd_and_even() {
        let s = Stats::of([3.0, 1.0, 2.0]).unwrap();
        assert_eq!((s.median, s.min, s.max), (2.0, 1.0, 3.0));
        let s = Stats::of([4.0, 1.0, 2.0, 3.0]).unwrap();
        assert_eq!(s.median, 2.5);
        assert!(Stats::of([]).is_none());
        // counts: a value some run had
        let s = Stats::of_counts([4.0, 1.0, 2.0, 3.0]).unwrap();
        assert_eq!((s.median, s.min, s.max), (2.0, 1.0, 4.0));
        assert_eq!(Stats::of_counts([2.0, 1.0]).unwrap().median, 1.0);
    }

    #[test]
    fn short_numbers_for_the_settings_line() {
        assert_eq!(short(0.01414213562373095), "0.0141421");
        assert_eq!(short(0.01), "0.01");
        assert_eq!(short(0.5), "0.5");
        assert_eq!(short(1234567.0), "1234570");
        assert_eq!(short(0.0), "0");
    }
}
