//! `prm build SCENE -o FILE`: build and enhance a roadmap once and save it for many queries;
//! `prm build --extend FILE`: grow a saved roadmap.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::Args;
use prm_core::{EdgeChecking, RejectedEdges, Roadmap, StopReason, Termination};
use serde_json::json;

use crate::args::PlannerFlags;
use crate::commands::plan::{ProgressReporter, ms};
use crate::error::{CliError, CliResult};
use crate::job;

/// Arguments of `prm build`.
#[derive(Debug, Args)]
pub struct BuildArgs {
    /// Scene file (.toml or .json) to build a roadmap for.
    #[arg(required_unless_present = "extend", conflicts_with = "extend")]
    pub scene: Option<PathBuf>,

    /// Grow this saved roadmap by --samples more nodes, enhance it again (the enhancement adds
    /// nodes of its own, as in a build: about a tenth of the roadmap) and save it in place (or
    /// to -o); every old node and edge is kept.
    #[arg(long, value_name = "FILE")]
    pub extend: Option<PathBuf>,

    /// Roadmap file to write [default: the scene's file name with .roadmap, in the current
    /// folder].
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Lazy PRM: do not check edges now; `prm query` checks the ones its paths use.
    #[arg(long, conflicts_with = "extend")]
    pub lazy: bool,

    /// Do not keep the candidate edges that failed their check (by default they are kept as
    /// invalid, so that a revalidation after an obstacle is removed can free them again).
    #[arg(long, conflicts_with = "extend")]
    pub discard_rejected: bool,

    /// Prepare the roadmap for many queries and save that in the file: a contraction
    /// hierarchy of its graph (see `prm query --index`; about ten times the build's time),
    /// or why it would not pay. `prm query` then searches it from the first query. Growing a
    /// roadmap (--extend) drops a saved index; give --index again to make a new one.
    #[arg(long)]
    pub index: bool,

    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,

    #[command(flatten)]
    pub planner: PlannerFlags,
}

/// Runs `prm build`.
pub fn run(args: BuildArgs) -> CliResult {
    match (&args.scene, &args.extend) {
        (_, Some(file)) => extend(&args, file),
        (Some(scene), None) => build(&args, scene),
        (None, None) => Err(CliError::input("give a scene file or --extend FILE")),
    }
}

/// Whether the file gets its landmark table: computed for it unless the build's time limit
/// has passed (it is a cache, and at 10⁶ nodes it took 5.7 s after a 2 s `--timeout`); the
/// first query after loading computes it then.
fn landmarks_within(termination: &Termination) -> prm_core::SaveLandmarks {
    if termination.timed_out() {
        prm_core::SaveLandmarks::IfReady
    } else {
        prm_core::SaveLandmarks::Compute
    }
}

/// The deadline of a build: `timeout` seconds (`--timeout`, or the scene's `timeout`), or
/// none.
fn termination(timeout: Option<f64>) -> CliResult<Termination> {
    match timeout {
        None => Ok(Termination::none()),
        // (a timeout beyond what a `Duration` holds, about 5.8e11 years, or `inf`, is no
        // deadline)
        Some(t) if t > 0.0 => {
            Ok(Duration::try_from_secs_f64(t)
                .map_or_else(|_| Termination::none(), Termination::after))
        }
        Some(t) => Err(CliError::input(format!(
            "--timeout is {t}, but it must be a positive number of seconds"
        ))),
    }
}

fn build(args: &BuildArgs, scene_path: &Path) -> CliResult {
    let loaded = job::load_scene_for(scene_path, &args.planner)?;
    let options = job::plan_options(&loaded.scene, &loaded.origin, &args.planner, false)?;
    let output = match &args.output {
        Some(o) => o.clone(),
        None => default_output(scene_path)?,
    };
    // before the work: an output that cannot be written (or would replace the scene); the
    // default one is named as such, not as a flag that was not given
    let flag = if args.output.is_some() {
        "-o"
    } else {
        "the default output (-o)"
    };
    crate::output::check_roadmap_output(flag, &output)?;
    // the scene's [planner] keys are the defaults of the flags, as for plan and bench
    let planner = loaded.scene.planner();
    let mut termination = termination(args.planner.timeout.or(planner.timeout))?;
    termination.max_samples = args.planner.max_samples.or(planner.max_samples);
    let ctx = loaded.checkers.context();
    let mut bar = ProgressReporter::new(options.roadmap.samples >= 2000);
    let t = Instant::now();
    let (roadmap, build_time, enhance_time, (enhanced, stopped)) =
        job::with_threads(args.planner.threads, || {
            let how = if args.lazy {
                (RejectedEdges::Discard, EdgeChecking::Lazy)
            } else if args.discard_rejected {
                (RejectedEdges::Discard, EdgeChecking::Eager)
            } else {
                (RejectedEdges::Keep, EdgeChecking::Eager)
            };
            let (mut roadmap, grown) =
                Roadmap::build_reporting(&ctx, &options.roadmap, how, &termination, &mut |p| {
                    bar.update(p)
                })?;
            let build_time = t.elapsed();
            let t = Instant::now();
            let enhanced =
                roadmap.enhance(&ctx, &options.enhance, &termination, &mut |p| bar.update(p))?;
            let stopped = grown.stopped.or(enhanced.stopped);
            Ok::<_, prm_core::BuildRoadmapError>((
                roadmap,
                build_time,
                t.elapsed(),
                (enhanced, stopped),
            ))
        })?
        .map_err(|e| CliError::input(format!("{}: {e}", loaded.origin)))?;
    // (what the growth and the enhancement said: a deadline passed during a last connection
    // that was not cut stopped nothing)
    bar.finish();
    if roadmap.node_count() == 0 {
        // an empty roadmap answers nothing: a file that was there is kept
        let why = stopped.map_or_else(
            || "no valid configuration was found".to_string(),
            |s| format!("the build stopped before its first node ({s})"),
        );
        return Err(CliError::no_answer(format!(
            "{}: {why}, so {} was not written",
            loaded.origin,
            output.display()
        )));
    }
    let index = args.index.then(|| job::prepare_index(&roadmap));
    let t = Instant::now();
    let size = job::save_roadmap_with(
        &output,
        &roadmap,
        (&loaded.scene, Some(scene_path)),
        &loaded.checkers,
        landmarks_within(&termination),
    )?;
    let size = (size, t.elapsed());
    report(
        args.json,
        "built",
        &output,
        &roadmap,
        (build_time, enhance_time),
        size,
        None,
        index.as_ref(),
        (&enhanced, stopped),
    );
    Ok(())
}

fn extend(args: &BuildArgs, file: &Path) -> CliResult {
    let mut saved = job::load_roadmap_file(file)?;
    // before the work: an output that cannot be written, or a file there that is not a
    // roadmap (without -o, the file itself is written back)
    if let Some(o) = &args.output {
        crate::output::check_roadmap_output("-o", o)?;
    }
    // the roadmap records one resolution and one arm edge check for all its edges: the new
    // edges are checked as the old ones were
    if let Some(r) = args.planner.resolution
        && r != saved.resolution
    {
        return Err(CliError::input(format!(
            "--resolution {r} differs from the roadmap's {}, at which its edges were checked; --extend keeps it (build a new roadmap for another)",
            saved.resolution
        )));
    }
    let asked = job::edge_check_of(args.planner.edge_check.as_deref())?;
    let had = saved.edge_check.unwrap_or_default();
    // (point robots are checked exactly whatever the mode)
    let arm = matches!(saved.scene.robot(), prm_scene::Robot::PlanarArm(_));
    if let Some(c) = asked
        && c != had
        && arm
    {
        return Err(CliError::input(format!(
            "--edge-check {} differs from the roadmap's {}, with which its arm edges were checked; --extend keeps it (build a new roadmap for another)",
            c.name(),
            had.name()
        )));
    }
    let resolution = args.planner.resolution.unwrap_or(saved.resolution);
    let checkers = job::checkers_at(
        &saved.scene,
        resolution,
        job::edge_check_of(args.planner.edge_check.as_deref())?.or(saved.edge_check),
    )?;
    let options = job::plan_options(
        &saved.scene,
        &format!("the scene embedded in {}", saved.origin),
        &args.planner,
        false,
    )?;
    kept_settings(
        &args.planner,
        &options.roadmap,
        saved.roadmap.options(),
        &saved.origin,
    )?;
    let extra = args
        .planner
        .samples
        .unwrap_or(saved.roadmap.options().samples);
    // (the flags only: the stored scene's budgets were the first build's)
    let mut termination = termination(args.planner.timeout)?;
    if let Some(m) = args.planner.max_samples {
        // a budget for this extension's draws, on top of what the roadmap drew before
        termination.max_samples = Some(saved.roadmap.samples_drawn().saturating_add(m));
    }
    let ctx = checkers.context();
    // (edges counted as the report counts them: valid and unchecked, the rejected apart)
    let before = {
        let c = saved.roadmap.edge_state_counts();
        (saved.roadmap.node_count(), (c.valid + c.unchecked) as usize)
    };
    let mut bar = ProgressReporter::new(extra >= 2000);
    let roadmap = &mut saved.roadmap;
    let t = Instant::now();
    let (build_time, enhance_time, (enhanced, stopped)) =
        job::with_threads(args.planner.threads, || {
            let grown = roadmap.grow(&ctx, extra, &termination, &mut |p| bar.update(p))?;
            let build_time = t.elapsed();
            let t = Instant::now();
            let enhanced =
                roadmap.enhance(&ctx, &options.enhance, &termination, &mut |p| bar.update(p))?;
            let stopped = grown.stopped.or(enhanced.stopped);
            Ok::<_, prm_core::BuildRoadmapError>((build_time, t.elapsed(), (enhanced, stopped)))
        })?
        .map_err(|e| CliError::input(format!("{}: {e}", saved.origin)))?;
    // (as in `build`: what the growth and the enhancement said)
    bar.finish();
    let output = args.output.clone().unwrap_or_else(|| file.to_path_buf());
    let index = args.index.then(|| job::prepare_index(&saved.roadmap));
    let t = Instant::now();
    let size = job::save_roadmap_with(
        &output,
        &saved.roadmap,
        (&saved.scene, saved.scene_file.as_deref()),
        &checkers,
        landmarks_within(&termination),
    )?;
    let size = (size, t.elapsed());
    report(
        args.json,
        "extended",
        &output,
        &saved.roadmap,
        (build_time, enhance_time),
        size,
        Some(before),
        index.as_ref(),
        (&enhanced, stopped),
    );
    Ok(())
}

/// Refuses flags of `--extend` that would change what the roadmap keeps from its build
/// (the neighbours, seed, metric, sampler and connection strategy): its new nodes are made as
/// the old ones were, and a flag that silently did nothing would mislead. The same value as
/// the roadmap's is accepted.
fn kept_settings(
    flags: &PlannerFlags,
    asked: &prm_core::RoadmapOptions,
    kept: &prm_core::RoadmapOptions,
    origin: &str,
) -> CliResult {
    let differs = [
        (
            "--k",
            flags.k.is_some(),
            asked.connection != kept.connection,
        ),
        (
            "--prm-star",
            flags.prm_star,
            asked.connection != kept.connection,
        ),
        ("--seed", flags.seed.is_some(), asked.seed != kept.seed),
        (
            "--metric",
            flags.metric.is_some(),
            asked.metric != kept.metric,
        ),
        (
            "--sampler",
            flags.sampler.is_some(),
            asked.sampler != kept.sampler,
        ),
        (
            "--connect",
            flags.connect.is_some(),
            asked.strategy != kept.strategy,
        ),
    ];
    match differs
        .iter()
        .find(|(_, given, differs)| *given && *differs)
    {
        Some((flag, _, _)) => Err(CliError::input(format!(
            "{origin}: {flag} cannot change with --extend: the roadmap keeps the settings it was built with ({})",
            settings_text(kept)
        ))),
        None => Ok(()),
    }
}

/// The kept settings of a roadmap, for messages.
fn settings_text(o: &prm_core::RoadmapOptions) -> String {
    let connection = match o.connection {
        prm_core::Connection::KNearest(k) => format!("k {k}"),
        prm_core::Connection::KStar => "k* (--prm-star)".to_string(),
        prm_core::Connection::Radius(r) => format!("radius {r}"),
        _ => "its connection".to_string(),
    };
    format!(
        "{connection}, seed {}, metric {}, sampler {}, connect {}",
        o.seed,
        o.metric.name(),
        o.sampler.name(),
        o.strategy.name()
    )
}

/// `scenes/arm7.toml` gives `arm7.roadmap` in the current folder.
fn default_output(scene: &Path) -> CliResult<PathBuf> {
    let stem = scene.file_stem().ok_or_else(|| {
        CliError::input(format!(
            "{}: not a file name; give -o FILE",
            scene.display()
        ))
    })?;
    Ok(PathBuf::from(stem).with_extension("roadmap"))
}

/// The warning of a build (or `--extend`, `extended`) that a limit stopped before it made any
/// edge for its `nodes` new nodes (`edges` new usable edges): the file is written, but the
/// nodes are not connected, which the summary's counts alone do not make plain. `None`
/// otherwise.
fn unconnected_warning(
    file: &Path,
    stopped: Option<StopReason>,
    nodes: usize,
    edges: usize,
    extended: bool,
) -> Option<String> {
    let stopped = stopped?;
    // (one node of a new roadmap has nothing to connect to)
    if edges > 0 || nodes < if extended { 1 } else { 2 } {
        return None;
    }
    let f = file.display();
    Some(format!(
        "warning: {f}: the build stopped ({stopped}) before it made any edge: its {} {} not connected{}, so {} no query; the file is written all the same: build again with a larger --timeout (or none), or grow it with prm build --extend {f}, whose new nodes connect to these",
        crate::output::count(nodes as f64, if extended { "new node" } else { "node" }),
        if nodes == 1 { "is" } else { "are" },
        if extended { " to the roadmap" } else { "" },
        if nodes == 1 {
            "it answers"
        } else {
            "they answer"
        },
    ))
}

/// Prints what `prm build` made: the roadmap, the times of building and enhancing it, the
/// file's size and the time to write it (with the landmark table it stores, computed then),
/// the sizes before growing (`--extend`), the query index (`--index`), what the enhancement
/// did and why the build stopped early, if it did (the growth's reason, else the
/// enhancement's).
#[allow(clippy::too_many_arguments)]
fn report(
    json: bool,
    verb: &str,
    output: &Path,
    r: &Roadmap,
    (build, enhance): (Duration, Duration),
    (size, saved): (u64, Duration),
    before: Option<(usize, usize)>,
    index: Option<&job::IndexDecision>,
    (enhanced, stopped): (&prm_core::EnhanceReport, Option<StopReason>),
) {
    let c = r.edge_state_counts();
    let (nodes_before, edges_before) = before.unwrap_or((0, 0));
    let warning = unconnected_warning(
        output,
        stopped,
        r.node_count().saturating_sub(nodes_before),
        ((c.valid + c.unchecked) as usize).saturating_sub(edges_before),
        before.is_some(),
    );
    if let Some(w) = &warning {
        errln!("prm: {w}");
    }
    if json {
        let mut v = json!({
            "file": output.display().to_string(),
            "nodes": r.node_count(),
            // as query and plan count them (valid and unchecked); every stored edge by state
            "edges": c.valid + c.unchecked,
            "edges_by_state": { "valid": c.valid, "invalid": c.invalid, "unchecked": c.unchecked },
            "components": r.component_count(),
            "checking": r.checking().name(),
            "samples_drawn": r.samples_drawn(),
            "timings_ms": { "build": ms(build), "enhance": ms(enhance), "save": ms(saved) },
            "file_bytes": size,
            // left out past the time limit (the first query computes it)
            "landmark_table": r.landmarks_if_ready().is_some(),
            "stopped": stopped.map(|s| s.to_string()),
            // a limit stopped it before it made any edge (the warning on stderr)
            "stopped_before_connecting": warning.is_some(),
            // what the enhancement did (its draws are in samples_drawn too)
            "enhancement": {
                "nodes_added": enhanced.nodes_added,
                "edges_added": enhanced.edges_added,
                "samples_drawn": enhanced.samples_drawn,
                "components_before": enhanced.components_before,
                "components_after": enhanced.components_after,
                "merges": enhanced.merges(),
            },
        });
        if let Some((n, m)) = before {
            v["nodes_before"] = json!(n);
            v["edges_before"] = json!(m);
        }
        if index.is_some() {
            v = job::merged(v, job::index_json(index));
        }
        outln!("{v}");
        return;
    }
    let grown = match before {
        Some((n, m)) => format!(" (was {n} nodes and {m} edges; every old node and edge is kept)"),
        None => String::new(),
    };
    let early = stopped.map_or_else(String::new, |s| format!(" Stopped early: {s}."));
    let lazy = if r.checking() == EdgeChecking::Lazy {
        format!(
            " Lazy PRM: {} edges are unchecked and will be checked by the queries that use them.",
            c.unchecked
        )
    } else {
        String::new()
    };
    let table = if r.landmarks_if_ready().is_some() {
        "with its landmark table"
    } else {
        "without its landmark table, past the time limit: the first query computes it"
    };
    let usable = crate::output::count((c.valid + c.unchecked) as f64, "edge");
    let edges = if c.invalid > 0 {
        format!(
            "{usable} (+ {} rejected, kept as invalid for revalidation)",
            c.invalid
        )
    } else {
        usable
    };
    outln!(
        "{verb} {}: {} nodes, {edges}, {} component{}{grown}, in {:.2} s (sampling and connecting {:.2} s, enhancement {:.2} s); {} samples drawn; file {}, written in {:.2} s ({table}).{early}{lazy}",
        output.display(),
        r.node_count(),
        r.component_count(),
        if r.component_count() == 1 { "" } else { "s" },
        (build + enhance).as_secs_f64(),
        build.as_secs_f64(),
        enhance.as_secs_f64(),
        r.samples_drawn(),
        job::human_bytes(size),
        saved.as_secs_f64(),
    );
    if let Some(decision) = index {
        outln!("{}", job::index_sentence(decision));
    }
}

#[cfg(test)]
mod tests {
    use super::{landmarks_within, unconnected_warning};
    use prm_core::{SaveLandmarks, StopReason};
    use std::path::Path;
    use std::time::{Duration, Instant};

    /// Past its time limit a build leaves the landmark table to the first query; before it,
    /// or without one, the file gets it.
    #[test]
    fn the_landmark_table_is_left_out_past_the_time_limit() {
        let past = Termination {
            deadline: Instant::now().checked_sub(Duration::from_millis(1)),
            max_samples: None,
        };
        if past.deadline.is_some() {
            assert_eq!(landmarks_within(&past), SaveLandmarks::IfReady);
        }
        let later = Termination::after(Duration::from_secs(3600));
        assert_eq!(landmarks_within(&later), SaveLandmarks::Compute);
        assert_eq!(
            landmarks_within(&Termination::none()),
            SaveLandmarks::Compute
        );
    }

    /// A build stopped before any edge warns, naming the file, the reason and how to go on;
    /// one that made edges, or was not stopped, does not.
    #[test]
    fn a_build_stopped_before_any_edge_warns() {
        let f = Path::new("to.roadmap");
        let w = unconnected_warning(f, Some(StopReason::Timeout), 1000, 0, false).unwrap();
        assert!(
            w.starts_with("warning: to.roadmap: the build stopped (the time limit was reached) before it made any edge: its 1000 nodes are not connected, so they answer no query"),
            "{w}"
        );
        assert!(w.contains("a larger --timeout") && w.contains("prm build --extend to.roadmap"));
        let w = unconnected_warning(f, Some(StopReason::Timeout), 1, 0, true).unwrap();
        assert!(
            w.contains("its 1 new node is not connected to the roadmap, so it answers no query"),
            "{w}"
        );
        assert_eq!(
            unconnected_warning(f, Some(StopReason::Timeout), 1000, 5, false),
            None
        );
        assert_eq!(unconnected_warning(f, None, 1000, 0, false), None);
        assert_eq!(
            unconnected_warning(f, Some(StopReason::Timeout), 1, 0, false),
            None
        );
        assert_eq!(
            unconnected_warning(f, Some(StopReason::Timeout), 0, 0, true),
            None
        );
    }

    use prm_core::{
        EnhanceOptions, QueryOptions, Roadmap, RoadmapOptions, Termination, no_progress,
    };
    use prm_scene::Scene;

    /// Every shipped scene: a roadmap saved and loaded answers every query exactly as the one
    /// in memory (same path, same length), and `grow` keeps every old node and edge.
    #[test]
    fn loaded_roadmaps_answer_like_the_ones_in_memory_on_every_shipped_scene() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let mut names: Vec<_> = std::fs::read_dir(&root)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        names.sort();
        assert!(names.len() >= 4);
        for path in names {
            let scene = Scene::from_path(&path).unwrap();
            let checkers = scene.checkers();
            let ctx = checkers.context();
            let samples = if scene.robot().dof() > 3 { 300 } else { 500 };
            let opts = RoadmapOptions::default().with_samples(samples).with_seed(3);
            let mut r =
                Roadmap::build(&ctx, &opts, &Termination::none(), &mut no_progress).unwrap();
            r.enhance(
                &ctx,
                &EnhanceOptions::default(),
                &Termination::none(),
                &mut no_progress,
            )
            .unwrap();
            let text = scene.to_toml_string().unwrap();
            let loaded = Roadmap::from_bytes(&r.to_bytes(text.as_bytes(), b"")).unwrap();
            assert_eq!(
                loaded.roadmap.to_parts(),
                r.to_parts(),
                "{}",
                path.display()
            );
            assert_eq!(Scene::from_toml_str(&text, "x").unwrap(), scene);
            // the scene's query, and queries between random roadmap nodes
            let mut queries: Vec<(Vec<f64>, Vec<f64>)> = scene
                .query()
                .map(|q| (q.start.clone(), q.goal.clone()))
                .into_iter()
                .collect();
            let n = r.node_count() as u32;
            for i in 0..10u32 {
                let a = prm_core::NodeId((i * 7919) % n);
                let b = prm_core::NodeId((i * 104_729 + 13) % n);
                queries.push((r.node(a).to_vec(), r.node(b).to_vec()));
            }
            let q = QueryOptions::default();
            for (s, g) in &queries {
                let mine = r.query(&ctx, s, g, &q).unwrap();
                let theirs = loaded.roadmap.query(&ctx, s, g, &q).unwrap();
                assert_eq!(mine, theirs, "{}", path.display());
                if let (Some(a), Some(b)) = (mine.path(), theirs.path()) {
                    assert_eq!(a.length().to_bits(), b.length().to_bits());
                }
            }
            // growing keeps every old node and edge, in order
            let mut grown = loaded.roadmap;
            grown
                .grow(&ctx, 50, &Termination::none(), &mut no_progress)
                .unwrap();
            let (old, new) = (r.to_parts(), grown.to_parts());
            assert_eq!(&new.nodes[..old.nodes.len()], &old.nodes[..]);
            assert_eq!(&new.edges[..old.edges.len()], &old.edges[..]);
        }
    }
}
