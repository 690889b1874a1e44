//! `prm query FILE`: answer start/goal queries with a saved roadmap, optionally against a
//! changed scene (revalidated, not rebuilt).
//!
//! Lazy roadmaps (`prm build --lazy`) check the edges their paths use; what a run learns is
//! saved back into the file only with `--save`. With `--scene NEW.toml` the roadmap is
//! revalidated in memory; `--save` (or `prm update`) stores it with the new scene.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::Args;
use prm_core::{
    EdgeChecking, NoPathReason, QueryOptions, QueryOutcome, RevalidateReport, Roadmap,
    SmoothOptions, Termination, no_progress,
};
use prm_scene::{Scene, SceneCheckers};
use serde_json::json;

use crate::args::{QueryFlags, TimingFlags};
use crate::commands::plan::ms;
use crate::error::{CliError, CliResult};
use crate::job::{self, LoadedScene, RoadmapFile};
use crate::revalidate::SceneChange;

/// Arguments of `prm query`.
#[derive(Debug, Args)]
pub struct QueryArgs {
    /// Roadmap file written by `prm build`.
    pub roadmap: PathBuf,

    #[command(flatten)]
    pub query: QueryFlags,

    /// Many queries from a CSV file: one per line, the start's then the goal's coordinates
    /// (2 x dof numbers); an optional header line (2 x dof names, no number); `#` starts a
    /// comment line.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["start", "goal"])]
    pub queries: Option<PathBuf>,

    /// Answer in this scene instead of the one the roadmap was built for: the roadmap is
    /// revalidated against its added, moved and removed obstacles (same robot required).
    #[arg(long, value_name = "SCENE")]
    pub scene: Option<PathBuf>,

    /// Save the roadmap back into FILE afterwards: the edge states a lazy roadmap learned,
    /// the revalidated roadmap with the new scene after --scene, and the query index made by
    /// --index (if still current). Not when a query cannot be asked (exit 2): the file is
    /// then left as it was.
    #[arg(long)]
    pub save: bool,

    /// Prepare the roadmap for many queries first: a contraction hierarchy of its graph that
    /// the queries search instead of running A* (same costs; on 2-D scenes a query takes a
    /// fraction of the time, after a one-time cost of about ten times the roadmap's build).
    /// Declined, with a note, when it would not pay: the graph does not contract well (more
    /// than two dimensions, large k), or a fixed trial finds that A* does less work (open
    /// scenes); a lazy roadmap drops it when a query finds an edge in collision. A file built
    /// with `prm build --index` (or saved with --index --save) already holds the index or the
    /// decision, and every query uses it without this flag.
    #[arg(long)]
    pub index: bool,

    /// Return the raw roadmap paths, without shortcut smoothing.
    #[arg(long)]
    pub no_smooth: bool,

    /// Print one JSON object per query (JSON lines) instead of the human summary; a batch's
    /// summary then goes to stderr as JSON.
    #[arg(long)]
    pub json: bool,

    /// Worker threads [default: all cores; at most 64, or 4 per core on bigger machines].
    #[arg(long, value_name = "N", value_parser = crate::args::whole::<usize>(1))]
    pub threads: Option<usize>,

    /// Timing of the answer's path, as `prm plan` has it (one query: not with --queries).
    #[command(flatten)]
    pub timing: TimingFlags,

    /// Size of the --plot in pixels, e.g. 1200x900 [default: 900x700].
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,

    /// Plane a 3-D scene is drawn in by --html: xy (top view), xz or yz [default: xy].
    #[arg(long, value_name = "P")]
    pub projection: Option<String>,
}

/// A roadmap file made ready for queries in its (possibly new) scene.
pub struct Ready {
    /// The file as loaded (and revalidated).
    pub file: RoadmapFile,
    /// The scene queries are answered in.
    pub scene: LoadedScene,
    /// What revalidation did, when a new scene was given.
    pub revalidation: Option<Revalidation>,
}

/// What `--scene` did.
pub struct Revalidation {
    /// The core's report.
    pub report: RevalidateReport,
    /// Changed obstacles (names).
    pub changed: Vec<String>,
    /// Whether the bounds changed (nodes outside the new ones are invalid).
    pub bounds_changed: bool,
    /// Time taken.
    pub time: Duration,
}

impl Revalidation {
    /// The report as JSON.
    pub fn json(&self) -> serde_json::Value {
        let r = &self.report;
        json!({
            "changed_obstacles": self.changed,
            "bounds_changed": self.bounds_changed,
            "nodes_checked": r.nodes_checked,
            "nodes_changed": r.nodes_changed(),
            "nodes_invalidated": r.nodes_invalidated,
            "nodes_restored": r.nodes_restored,
            "edges_checked": r.edges_checked,
            "edges_changed": r.edges_changed(),
            "edges_invalidated": r.edges_invalidated,
            "edges_restored": r.edges_restored,
            "components_before": r.components_before,
            "components_after": r.components_after,
            "ms": ms(self.time),
        })
    }

    /// The report as one sentence.
    pub fn sentence(&self) -> String {
        let r = &self.report;
        format!(
            "revalidated against {} changed obstacle{}{}{}: {} node{} and {} edge{} changed state ({} and {} re-checked), {} -> {}, in {:.1} ms",
            self.changed.len(),
            if self.changed.len() == 1 { "" } else { "s" },
            named_list(&self.changed),
            if self.bounds_changed {
                " and changed bounds"
            } else {
                ""
            },
            r.nodes_changed(),
            if r.nodes_changed() == 1 { "" } else { "s" },
            r.edges_changed(),
            if r.edges_changed() == 1 { "" } else { "s" },
            crate::output::count(r.nodes_checked as f64, "node"),
            crate::output::count(r.edges_checked as f64, "edge"),
            r.components_before,
            crate::output::count(r.components_after as u32, "component"),
            ms(self.time)
        )
    }
}

/// Changed obstacles the sentence names; the others are counted (`--json` lists them all).
const NAMED: usize = 5;

/// ` (a, b, c)`, or ` (a, b, c, d, e and 9994 more)` past [`NAMED`] names; empty for none.
fn named_list(names: &[String]) -> String {
    match names.len() {
        0 => String::new(),
        n if n <= NAMED => format!(" ({})", names.join(", ")),
        n => format!(" ({} and {} more)", names[..NAMED].join(", "), n - NAMED),
    }
}

/// Loads `file` and, with `new_scene`, revalidates it against that scene.
pub fn prepare(file: &Path, new_scene: Option<&Path>, threads: Option<usize>) -> CliResult<Ready> {
    let mut file = job::load_roadmap_file(file)?;
    let Some(path) = new_scene else {
        let checkers = job::checkers_at(&file.scene, file.resolution, file.edge_check)?;
        let scene = LoadedScene {
            scene: file.scene.clone(),
            checkers,
            origin: file.origin.clone(),
        };
        return Ok(Ready {
            file,
            scene,
            revalidation: None,
        });
    };
    // (the roadmap's resolution and edge check, at which its edges were checked, hold in the
    // new scene too: its own planner.resolution does not apply)
    let loaded = job::load_scene_with(path, None, None).and_then(|l| {
        let options = prm_scene::CheckerOptions {
            resolution: Some(file.resolution),
            edge_check: file.edge_check,
        };
        let checkers = l.scene.checkers_with(&options).map_err(|e| {
            CliError::input(format!(
                "{}: the roadmap's resolution {} does not fit the scene {}: {e}",
                file.origin, file.resolution, l.origin
            ))
        })?;
        Ok(LoadedScene { checkers, ..l })
    })?;
    if loaded.scene.robot() != file.scene.robot() {
        let (old, new) = (file.scene.robot(), loaded.scene.robot());
        let same_shape = old.kind_name() == new.kind_name() && old.dof() == new.dof();
        return Err(CliError::input(format!(
            "{}: the roadmap was built for a different robot (a {} with {} degrees of freedom in {}), not the {} with {} degrees of freedom in {}{}",
            file.origin,
            old.kind_name(),
            old.dof(),
            file.scene.name().unwrap_or("its scene"),
            new.kind_name(),
            new.dof(),
            loaded.origin,
            match (same_shape, new) {
                (false, _) => "",
                (true, prm_scene::Robot::Point(_)) => " (its radius differs)",
                (true, prm_scene::Robot::PlanarArm(_)) => {
                    " (its links, link radius, base or self-collision differ)"
                }
                (true, _) => " (the same kind and degrees of freedom, but it differs)",
            }
        )));
    }
    let change = SceneChange::between(&file.scene, &loaded.scene);
    let robot = loaded.scene.robot().clone();
    let ctx = loaded.checkers.context();
    let t = Instant::now();
    let roadmap = &mut file.roadmap;
    let report = job::with_threads(threads, || {
        roadmap.revalidate(&ctx, &|a, b| change.affected(&robot, a, b))
    })?
    .map_err(|e| CliError::input(format!("{}: {e}", file.origin)))?;
    let time = t.elapsed();
    Ok(Ready {
        file,
        scene: loaded,
        revalidation: Some(Revalidation {
            report,
            bounds_changed: change.bounds.is_some(),
            changed: change.names,
            time,
        }),
    })
}

/// One query's answer.
struct Answer {
    outcome: QueryOutcome,
    smoothed: Option<prm_core::SmoothReport>,
    query_time: Duration,
    smooth_time: Duration,
    configurations: u64,
    motions: u64,
}

impl Answer {
    fn found(&self) -> bool {
        self.outcome.path().is_some()
    }

    fn path(&self) -> Option<&prm_core::Path> {
        match &self.smoothed {
            Some(s) => Some(&s.path),
            None => self.outcome.path(),
        }
    }
}

fn answer(
    roadmap: &mut Roadmap,
    checkers: &SceneCheckers,
    start: &[f64],
    goal: &[f64],
    smooth: bool,
) -> Result<Answer, prm_core::QueryError> {
    let ctx = checkers.context();
    checkers.checker().reset_checks();
    let opts = QueryOptions::default();
    let t = Instant::now();
    let outcome =
        if roadmap.checking() == EdgeChecking::Lazy || roadmap.edge_state_counts().unchecked > 0 {
            roadmap.query_lazy(&ctx, start, goal, &opts)?
        } else {
            roadmap.query(&ctx, start, goal, &opts)?
        };
    let query_time = t.elapsed();
    let t = Instant::now();
    let smoothed = match (smooth, outcome.path()) {
        (true, Some(path)) => Some(prm_core::smooth_with(
            &ctx,
            path,
            &SmoothOptions::default().with_seed(roadmap.options().seed),
            &Termination::none(),
            &mut no_progress,
        )),
        _ => None,
    };
    let smooth_time = t.elapsed();
    let counts = checkers.checker().checks();
    Ok(Answer {
        outcome,
        smoothed,
        query_time,
        smooth_time,
        configurations: counts.configurations,
        motions: counts.motions,
    })
}

/// The JSON object of one answer: the keys of `prm plan --json`, plus `load_ms`.
fn answer_json(a: &Answer, ready: &Ready, index: Option<(usize, usize)>) -> serde_json::Value {
    let r = &ready.file.roadmap;
    let path: Vec<&[f64]> = a
        .path()
        .map(|p| p.waypoints().collect())
        .unwrap_or_default();
    let mut v = json!({
        "status": if a.found() { "found" } else { "no_path" },
        "path": path,
        "path_length": a.path().map(|p| p.length()),
        "raw_path_length": a.outcome.path().map(|p| p.length()),
        "roadmap": {
            // every node, and those of them in collision or outside the bounds after a
            // revalidation (which have no edge and are in no component)
            "nodes": r.node_count(),
            "invalid_nodes": r.invalid_node_count(),
            // the edges a query can use, as the text says (invalid ones are kept aside)
            "edges": usable_edges(r),
            "components": r.component_count(),
        },
        "timings_ms": {
            "build": 0.0,
            "enhance": 0.0,
            "query": ms(a.query_time),
            "smooth": ms(a.smooth_time),
        },
        "seed": r.options().seed,
        "samples_drawn": r.samples_drawn(),
        // (a saved roadmap does not grow here: it did not stop early)
        "stopped": null,
        "smoothing_stopped": a.smoothed.as_ref().and_then(|s| s.stopped).map(|s| s.to_string()),
        "collision_checks": {
            "configurations": a.configurations,
            "motions": a.motions,
        },
        "load_ms": ms(ready.file.load_time),
        // as in `prm plan --json`: what the answer cannot promise (sampled arm motions)
        "notes": crate::commands::plan::sampled_note(&ready.scene).into_iter().collect::<Vec<_>>(),
    });
    if let QueryOutcome::NoPath { reason } = &a.outcome {
        v["reason"] = json!(reason.to_string());
    }
    // (in a batch: the query's number and its line, as an invalid line's object has)
    if let Some((i, line)) = index {
        v["query"] = json!(i);
        v["line"] = json!(line);
    }
    if let Some(rv) = &ready.revalidation {
        v["revalidation"] = rv.json();
    }
    v
}

/// The edges a query can use: valid and unchecked ones (a saved roadmap keeps its invalid
/// edges for revalidation), as the text output counts them.
pub fn usable_edges(r: &Roadmap) -> u64 {
    let c = r.edge_state_counts();
    c.valid + c.unchecked
}

fn reason_of(o: &QueryOutcome) -> Option<NoPathReason> {
    match o {
        QueryOutcome::NoPath { reason } => Some(*reason),
        _ => None,
    }
}

/// Runs `prm query`.
pub fn run(args: QueryArgs) -> CliResult {
    if args.queries.is_some() && args.timing.any() {
        return Err(CliError::input(
            "--trajectory, --plot and --html (and their --vmax, --amax, --blend, --traj-samples and --traj-dt) time the path of one query, not of a --queries batch; time an answer with `prm traj path --waypoints`, which reads a line of `prm query --json`",
        ));
    }
    if args.size.is_some() && args.timing.plot.is_none() {
        return Err(CliError::input("--size needs --plot, whose size it sets"));
    }
    if args.projection.is_some() && args.timing.html.is_none() {
        return Err(CliError::input(
            "--projection needs --html, whose drawing plane it sets",
        ));
    }
    let mut ready = prepare(&args.roadmap, args.scene.as_deref(), args.threads)?;
    // the timing flags and outputs judged before any query is answered
    let timing =
        crate::commands::timing::TimingRequest::from_flags(&args.timing, ready.file.roadmap.dof())?;
    if let Some(file) = &args.timing.plot {
        crate::draw::picture_format("--plot", file)?;
    }
    crate::draw::size_of(args.size.as_deref(), (1, 1))?;
    let projection = crate::draw::projection_for(
        args.projection.as_deref(),
        ready.scene.scene.robot().workspace_dim(),
    )?;
    crate::output::check_outputs(&[
        ("--trajectory", args.timing.trajectory.as_deref()),
        ("--plot", args.timing.plot.as_deref()),
        ("--html", args.timing.html.as_deref()),
    ])?;
    ready.file.warn_ignored(args.json);
    if args.scene.is_none()
        && let Some(note) = job::scene_file_changed(&ready.file)
    {
        if args.json {
            errln!("{}", serde_json::json!({ "warning": note }));
        } else {
            errln!("prm: warning: {note}");
        }
    }
    if let (Some(rv), false) = (&ready.revalidation, args.json) {
        outln!("{}", rv.sentence());
    }
    let queries: Vec<QueryLine> = match &args.queries {
        Some(file) => read_queries(file, &ready.scene.scene)?,
        None => {
            let (s, g) = job::query_of(&ready.scene, &args.query).map_err(|e| {
                if args.save {
                    CliError {
                        message: format!("{}; the roadmap was not saved", e.message),
                        ..e
                    }
                } else {
                    e
                }
            })?;
            vec![(0, s, g)]
        }
    };
    let batch = args.queries.is_some();
    // asked for, or saved with the roadmap (and still current after a revalidation)
    let index = if args.index {
        Some(job::prepare_index(&ready.file.roadmap))
    } else {
        ready
            .file
            .roadmap
            .query_index_decision()
            .map(|saved| (saved, None))
    };
    if let (Some(decision), false) = (&index, args.json) {
        outln!("{}", job::index_sentence(decision));
    }
    // a saved index that the revalidation made stale (edges changed): said, not left to be
    // found out
    let index_stale = ready.file.had_index && index.is_none();
    if index_stale && !args.json {
        outln!(
            "index      the saved index no longer fits the revalidated edges; queries use A* with landmarks (give --index to make a new one)"
        );
    }
    let mut answers = Vec::with_capacity(queries.len());
    let roadmap = &mut ready.file.roadmap;
    let checkers = &ready.scene.checkers;
    let origin = args
        .queries
        .as_ref()
        .map_or_else(|| ready.scene.origin.clone(), |p| p.display().to_string());
    let scene = &ready.scene.scene;
    // per query: its answer, or why it cannot be asked (its start or goal outside the bounds
    // or in an obstacle of this scene), which in a batch does not stop the others
    let results = job::with_threads(args.threads, || {
        queries
            .iter()
            .map(|(_, s, g)| {
                // (a single query's ends were checked by `query_of`)
                if batch {
                    scene.check_query(s, g).map_err(|e| e.to_string())?;
                }
                answer(roadmap, checkers, s, g, !args.no_smooth).map_err(|e| e.to_string())
            })
            .collect::<Vec<Result<Answer, String>>>()
    })?;
    // saved only when every query could be asked (a run that exits 2 leaves the file as it
    // was), before the answers are printed so that they can say so
    let all_asked = results.iter().all(Result::is_ok);
    let saved = if args.save && all_asked {
        let bytes = job::save_roadmap(
            &args.roadmap,
            &ready.file.roadmap,
            (
                &ready.scene.scene,
                args.scene.as_deref().or(ready.file.scene_file.as_deref()),
            ),
            &ready.scene.checkers,
        )?;
        Some(bytes)
    } else {
        None
    };
    let not_saved = if args.save {
        "; the roadmap was not saved"
    } else {
        ""
    };
    let saved_path = saved.map(|_| args.roadmap.display().to_string());
    // an index (made here or saved) that the queries made stale (a lazy roadmap's edges
    // checked) is no longer searched, nor saved: said, not left to be found out
    let index_dropped = index_stale
        || (matches!(&index, Some((Ok(_), _)))
            && ready.file.roadmap.query_index_decision().is_none());
    let mut invalid: Vec<(usize, String)> = Vec::new();
    // why the single query's path could not be timed, or its drawings made
    let mut failed: Option<CliError> = None;
    for (i, (r, q)) in results.into_iter().zip(&queries).enumerate() {
        let a = match r {
            Ok(a) => a,
            Err(e) if batch => {
                if args.json {
                    outln!(
                        "{}",
                        json!({"status": "invalid", "query": i + 1, "line": q.0, "reason": e})
                    );
                } else {
                    outln!("query {:<4} line {}: invalid: {e}", i + 1, q.0);
                }
                invalid.push((q.0, e));
                continue;
            }
            Err(e) => return Err(CliError::input(format!("{origin}: {e}{not_saved}"))),
        };
        // (a single query's path timed, as `prm plan --trajectory` times it; should that or
        // its drawings fail, the answer is said all the same, the summary or the JSON object,
        // whose "trajectory" says why, and then the reason)
        let timed = match (&timing, a.path()) {
            (Some(request), Some(path)) => request
                .time_and_write(path, &ready.scene, &Termination::none())
                .map_err(|e| failed = Some(e))
                .ok()
                .map(|t| (t, request)),
            _ => None,
        };
        if let Some((t, request)) = &timed {
            let drawings = crate::commands::timing::Drawings {
                plot: args.timing.plot.as_deref(),
                html: args.timing.html.as_deref(),
                size: args.size.as_deref(),
                projection,
            };
            failed = drawings.write(t, request, &ready.scene).err();
        }
        if args.json {
            let mut v = answer_json(&a, &ready, batch.then_some((i + 1, q.0)));
            if !batch {
                v["saved"] = json!(saved_path);
                v["index_dropped"] = json!(index_dropped);
            }
            let timed_summary = timed.as_ref().map(|(t, _)| t);
            if let Some(entry) =
                crate::commands::timing::trajectory_entry(failed.as_ref(), timed_summary)
            {
                v["trajectory"] = entry;
            }
            outln!("{v}");
        } else if batch {
            print_batch_line(i + 1, q.0, &a);
        } else {
            print_single(&a, &ready);
            if let Some((t, _)) = &timed {
                outln!("{}", crate::commands::timing::summary_line(t));
            }
        }
        answers.push(a);
    }
    let unsolved = answers.iter().filter(|a| !a.found()).count();
    if batch {
        let mut times: Vec<f64> = answers.iter().map(|a| ms(a.query_time)).collect();
        times.sort_by(f64::total_cmp);
        // (none when no query could be answered: no time to report, not a time of 0)
        let median = if times.is_empty() {
            None
        } else if times.len() % 2 == 1 {
            Some(times[times.len() / 2])
        } else {
            Some(0.5 * (times[times.len() / 2 - 1] + times[times.len() / 2]))
        };
        let worst = times.last().copied();
        if args.json {
            errln!(
                "{}",
                job::merged(
                    json!({
                        "queries": queries.len(),
                        "solved": answers.len() - unsolved,
                        "unsolved": unsolved,
                        "invalid": invalid.len(),
                        "median_query_ms": median,
                        "worst_query_ms": worst,
                        "load_ms": ms(ready.file.load_time),
                        "saved": saved_path,
                        "index_dropped": index_dropped,
                    }),
                    job::index_json(index.as_ref())
                )
            );
        } else {
            let bad = if invalid.is_empty() {
                String::new()
            } else {
                format!(", {} invalid", invalid.len())
            };
            let times = match (median, worst) {
                (Some(m), Some(w)) => format!("query time median {m:.3} ms, worst {w:.3} ms"),
                _ => "no query time (none answered)".to_string(),
            };
            outln!(
                "summary    {}: {} solved, {} unsolved{bad}; {times}; roadmap loaded in {:.1} ms",
                crate::output::count(queries.len() as u32, "query"),
                answers.len() - unsolved,
                unsolved,
                ms(ready.file.load_time)
            );
        }
    }
    let dropped_by_queries = index_dropped && !index_stale;
    if dropped_by_queries && !args.json {
        outln!(
            "index      dropped: the edges these queries checked (a lazy roadmap) made it stale; the queries after the first check used A* with landmarks"
        );
    }
    if let (Some(bytes), false) = (saved, args.json) {
        let dropped = if index_dropped {
            "; without the query index, which no longer fits its edges"
        } else {
            ""
        };
        outln!(
            "saved      {} (file {}{dropped})",
            args.roadmap.display(),
            job::human_bytes(bytes)
        );
    }
    // (after the summary, which says the path: the JSON object saying why, stderr does not
    // say it again)
    if let Some(e) = failed {
        return Err(e.reported_if(args.json));
    }
    // Each answer's reason is said once: a batch's on its line (stdout), a single query's on
    // stderr after its summary; with --json in the JSON only (its "reason", the batch's
    // summary object's counts), stderr saying nothing more
    if let Some((line, _)) = invalid.first() {
        let others = if invalid.len() < queries.len() {
            " (the others were asked)"
        } else {
            ""
        };
        return Err(CliError::input(format!(
            "{origin}: {} of {} queries could not be answered{others}, the first on line {line}{not_saved}",
            invalid.len(),
            queries.len()
        ))
        .reported_if(args.json));
    }
    match (
        unsolved,
        answers.first().and_then(|a| reason_of(&a.outcome)),
    ) {
        (0, _) => Ok(()),
        (_, Some(reason)) if !batch => {
            Err(CliError::no_answer(format!("no path: {reason}")).reported_if(args.json))
        }
        (n, _) => Err(CliError::no_answer(format!(
            "{n} of {} queries have no path",
            answers.len()
        ))
        .reported_if(args.json)),
    }
}

fn print_single(a: &Answer, ready: &Ready) {
    let r = &ready.file.roadmap;
    let c = r.edge_state_counts();
    let invalid = if c.invalid > 0 {
        format!(" (+ {} invalid)", c.invalid)
    } else {
        String::new()
    };
    // (nodes in an obstacle of a changed scene are counted apart, as `prm update` does)
    let nodes = match r.invalid_node_count() {
        0 => crate::output::count(r.node_count() as f64, "node"),
        k => format!(
            "{} ({k} invalid)",
            crate::output::count(r.node_count() as f64, "node")
        ),
    };
    outln!(
        "roadmap    {} ({}): {nodes}, {}{invalid}, {} component{} (loaded in {:.1} ms)",
        ready.file.origin,
        job::human_bytes(ready.file.file_bytes),
        crate::output::count((c.valid + c.unchecked) as f64, "edge"),
        r.component_count(),
        if r.component_count() == 1 { "" } else { "s" },
        ms(ready.file.load_time)
    );
    match a.path() {
        Some(p) => outln!(
            "path       {}, length {} (raw {}, {})",
            crate::output::count(p.len() as u32, "waypoint"),
            crate::output::length(p.length()),
            crate::output::length(a.outcome.path().map_or(0.0, |p| p.length())),
            crate::output::count(a.outcome.path().map_or(0, |p| p.len()) as u32, "waypoint")
        ),
        // (the reason follows on stderr, as the sentence of exit 1)
        None => outln!("path       none"),
    }
    outln!(
        "time       query {:.3} ms, smooth {:.1} ms",
        ms(a.query_time),
        ms(a.smooth_time)
    );
    outln!(
        "checks     {}, {}",
        crate::output::count(a.configurations as f64, "configuration"),
        crate::output::count(a.motions as f64, "motion")
    );
}

fn print_batch_line(i: usize, line: usize, a: &Answer) {
    match a.path() {
        Some(p) => outln!(
            "query {i:<4} line {line}: found, {}, length {} (raw {}), {:.3} ms",
            crate::output::count(p.len() as u32, "waypoint"),
            crate::output::length(p.length()),
            crate::output::length(a.outcome.path().map_or(0.0, |p| p.length())),
            ms(a.query_time)
        ),
        None => outln!(
            "query {i:<4} line {line}: no path: {}, {:.3} ms",
            reason_of(&a.outcome).map_or_else(String::new, |r| r.to_string()),
            ms(a.query_time)
        ),
    }
}

/// One query of a CSV file: line number, start, goal.
type QueryLine = (usize, Vec<f64>, Vec<f64>);

/// Reads a queries CSV: per line the start's and the goal's coordinates; returns
/// `(line number, start, goal)`. Errors name the line and column.
fn read_queries(path: &Path, scene: &Scene) -> CliResult<Vec<QueryLine>> {
    let origin = path.display().to_string();
    let text = prm_scene::input::read_text_file(path, "a queries file")
        .map_err(|e| CliError::input(format!("cannot read the queries file {origin}: {e}")))?;
    parse_queries(&text, &origin, scene)
}

fn parse_queries(text: &str, origin: &str, scene: &Scene) -> CliResult<Vec<QueryLine>> {
    // (a byte-order mark, which some editors write, is not part of the first cell)
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let dof = scene.robot().dof();
    let mut out = Vec::new();
    let mut first = true;
    for (i, raw) in crate::args::csv_lines(text).enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        // (a cell in double quotes, as spreadsheets write them, is its content)
        let cells: Vec<&str> = crate::args::csv_cells(l);
        let parsed: Vec<Option<f64>> = cells
            .iter()
            .map(|c| c.parse::<f64>().ok().filter(|v| v.is_finite()))
            .collect();
        if first && cells.len() == 2 * dof && !crate::args::has_number(&cells) {
            // a header line: a name per column, no number (a mistyped first query, with a
            // number in it or the wrong count, is an error below, not a skipped header)
            first = false;
            continue;
        }
        first = false;
        if cells.len() != 2 * dof {
            return Err(CliError::input(format!(
                "{origin} line {line}: has {} value{}, but a query needs {} (the start's then the goal's {dof} coordinates)",
                cells.len(),
                if cells.len() == 1 { "" } else { "s" },
                2 * dof
            )));
        }
        let mut values = Vec::with_capacity(2 * dof);
        for (c, (cell, v)) in cells.iter().zip(&parsed).enumerate() {
            match v {
                Some(v) => values.push(*v),
                None => {
                    return Err(CliError::input(format!(
                        "{origin} line {line}, column {}: '{cell}' is not a finite number",
                        c + 1
                    )));
                }
            }
        }
        // (bounds and collisions are checked per query when it is answered: one start in
        // a changed scene's obstacle does not stop the others)
        let goal = values.split_off(dof);
        out.push((line, values, goal));
    }
    if out.is_empty() {
        return Err(CliError::input(format!("{origin}: has no queries")));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        Scene::from_path(&root.join("narrow-passage.toml")).unwrap()
    }

    #[test]
    fn changed_obstacles_are_named_up_to_five() {
        let names = |n: usize| (1..=n).map(|i| format!("o{i}")).collect::<Vec<_>>();
        assert_eq!(named_list(&names(0)), "");
        assert_eq!(named_list(&names(1)), " (o1)");
        assert_eq!(named_list(&names(5)), " (o1, o2, o3, o4, o5)");
        assert_eq!(named_list(&names(6)), " (o1, o2, o3, o4, o5 and 1 more)");
        assert_eq!(
            named_list(&names(9999)),
            " (o1, o2, o3, o4, o5 and 9994 more)"
        );
    }

    #[test]
    fn parses_queries_with_header_and_comments() {
        let q =
            parse_queries("sx,sy,gx,gy\n# c\n1,1, 9,9\n\n2,2,8,8\n", "q.csv", &scene()).unwrap();
        assert_eq!(q.len(), 2);
        assert_eq!(q[0], (3, vec![1.0, 1.0], vec![9.0, 9.0]));
        assert_eq!(q[1].0, 5);
    }

    #[test]
    fn a_mistyped_first_query_is_not_a_header() {
        // a byte-order mark before a data line or a header is not part of the first cell
        for text in ["\u{feff}1,1,9,9\n", "\u{feff}sx,sy,gx,gy\n1,1,9,9\n"] {
            let q = parse_queries(text, "q.csv", &scene()).unwrap();
            assert_eq!(q.len(), 1);
            assert_eq!(q[0].1, vec![1.0, 1.0]);
        }
        // lines ended by a lone carriage return (old Mac files) are lines, numbered as such
        let q = parse_queries("1,1,9,9\r2,2,8,8\r", "q.csv", &scene()).unwrap();
        assert_eq!((q.len(), q[1].0, &q[1].1), (2, 2, &vec![2.0, 2.0]));
        let e = parse_queries("1,1,9,9\r2,2,8\r", "q.csv", &scene()).unwrap_err();
        assert!(
            e.message.starts_with("q.csv line 2: has 3 values"),
            "{}",
            e.message
        );
        let e = parse_queries("1,1,9,9x\n2,2,8,8\n", "q.csv", &scene()).unwrap_err();
        assert_eq!(
            e.message,
            "q.csv line 1, column 4: '9x' is not a finite number"
        );
        let e = parse_queries("1,1,9,9,\n", "q.csv", &scene()).unwrap_err();
        assert!(
            e.message.starts_with("q.csv line 1: has 5 values"),
            "{}",
            e.message
        );
        // `inf` and `nan` read as numbers (not finite ones), as in the waypoint files: a
        // first line with them is a row, refused, not a header skipped
        let e = parse_queries("inf,nan,x,y\n1,1,9,9\n", "q.csv", &scene()).unwrap_err();
        assert_eq!(
            e.message,
            "q.csv line 1, column 1: 'inf' is not a finite number"
        );
        assert_eq!(
            parse_queries("x1,y1,x2,y2\n1,1,9,9\n", "q.csv", &scene())
                .unwrap()
                .len(),
            1
        );
        let e = parse_queries("1 1 9 9\n", "q.csv", &scene()).unwrap_err();
        assert!(
            e.message.starts_with("q.csv line 1: has 1 value,"),
            "{}",
            e.message
        );
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse_queries("1,1,9,9\n1,x,9,9\n", "q.csv", &scene()).unwrap_err();
        assert_eq!(
            e.message,
            "q.csv line 2, column 2: 'x' is not a finite number"
        );
        let e = parse_queries("1,1,9\n", "q.csv", &scene()).unwrap_err();
        assert!(
            e.message.starts_with("q.csv line 1: has 3 values"),
            "{}",
            e.message
        );
        // a goal in an obstacle is well-formed: it is refused when the query is answered
        assert!(parse_queries("1,1,5,1\n", "q.csv", &scene()).is_ok());
        assert!(parse_queries("# nothing\n", "q.csv", &scene()).is_err());
        // quoted cells, as spreadsheets write them
        let q = parse_queries("\"1\",\"1\",\"9\",\"9\"\n2,2,8,8\n", "q.csv", &scene()).unwrap();
        assert_eq!(q.len(), 2);
        assert_eq!(q[0], (1, vec![1.0, 1.0], vec![9.0, 9.0]));
        let q = parse_queries("\"sx\",\"sy\",\"gx\",\"gy\"\n2,2,8,8\n", "q.csv", &scene()).unwrap();
        assert_eq!(q.len(), 1);
    }
}
