//! `prm plan SCENE`: build a roadmap, enhance it, answer the scene's query, smooth the path.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Duration;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use prm_core::{Control, Phase, PlanOutcome, PlanReport, Progress};
use serde_json::json;

use crate::args::{PictureFlags, PlannerFlags, QueryFlags, TimingFlags};
use crate::error::{CliError, CliResult};
use crate::job::{self, LoadedScene};

/// Arguments of `prm plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Scene file (.toml or .json).
    pub scene: PathBuf,

    #[command(flatten)]
    pub planner: PlannerFlags,

    #[command(flatten)]
    pub query: QueryFlags,

    /// Return the raw roadmap path, without shortcut smoothing.
    #[arg(long)]
    pub no_smooth: bool,

    /// Print exactly one JSON object on stdout instead of the human summary.
    #[arg(long)]
    pub json: bool,

    #[command(flatten)]
    pub timing: TimingFlags,

    #[command(flatten)]
    pub picture: PictureFlags,
}

/// Runs `prm plan`.
pub fn run(args: PlanArgs) -> CliResult {
    let loaded = job::load_scene_for(&args.scene, &args.planner)?;
    let options = job::plan_options(
        &loaded.scene,
        &loaded.origin,
        &args.planner,
        !args.no_smooth,
    )?;
    let (start, goal) = job::query_of(&loaded, &args.query)?;
    // flags that shape an output need that output (said before their values are judged)
    let (picture, plot, html) = (
        args.picture.picture.is_some(),
        args.timing.plot.is_some(),
        args.timing.html.is_some(),
    );
    let unused = [
        (
            args.picture.size.is_some() && !picture && !plot,
            "--size needs --picture or --plot, whose size it sets",
        ),
        (
            args.picture.projection.is_some() && !picture && !html,
            "--projection needs --picture or --html, whose drawing plane it sets",
        ),
    ];
    if let Some((_, what)) = unused.iter().find(|(u, _)| *u) {
        return Err(CliError::input(*what));
    }
    let timing = crate::commands::timing::TimingRequest::from_flags(&args.timing, start.len())?;
    // and the drawing flags parsed before the work, so that a bad one does not come after
    // the planning and the trajectory file
    for (flag, file) in [
        (args.picture.picture_flag(), &args.picture.picture),
        ("--plot", &args.timing.plot),
    ] {
        if let Some(file) = file {
            crate::draw::picture_format(flag, file)?;
        }
    }
    crate::draw::size_of(args.picture.size.as_deref(), (1, 1))?;
    let projection = crate::draw::projection_for(
        args.picture.projection.as_deref(),
        loaded.scene.robot().workspace_dim(),
    )?;
    // every output checked before the work, so a bad one does not leave the others written
    crate::output::check_outputs(&[
        ("--trajectory", args.timing.trajectory.as_deref()),
        ("--plot", args.timing.plot.as_deref()),
        ("--html", args.timing.html.as_deref()),
        (args.picture.picture_flag(), args.picture.picture.as_deref()),
    ])?;

    let show_bar =
        options.roadmap.samples >= 2000 && (!args.json || std::io::stderr().is_terminal());
    let mut bar = ProgressReporter::new(show_bar);
    let ctx = loaded.checkers.context();
    // the run's deadline, as the planner takes it from `--timeout` to bound its queries and
    // smoothing: it bounds the shrinking of blends too
    let until = options
        .timeout
        .map_or_else(prm_core::Termination::none, prm_core::Termination::after);
    let report = job::with_threads(args.planner.threads, || {
        prm_core::plan(&ctx, &start, &goal, &options, &mut |p| bar.update(p))
    })?
    .map_err(|e| CliError::input(format!("{}: {e}", loaded.origin)))?;
    bar.finish();
    // the planning's checks (timing a blended motion checks it too, which they do not count)
    let checks = loaded.checkers.checker().checks();

    // what fails once the path is found (its timing, the drawings of the timed motion, the
    // picture) does not hide the path: the summary is printed, or the JSON object, whose
    // "trajectory" says why the timing or its drawings failed, and then the reason (exit 2;
    // 1 for a timed motion that collides on the path itself); the outputs after it are not
    // written
    let mut failed: Option<CliError> = None;
    let timed = match (&timing, report.path()) {
        (Some(t), Some(path)) => t
            .time_and_write(path, &loaded, &until)
            .map_err(|e| failed = Some(e))
            .ok(),
        _ => None,
    };
    let mut picture_failed: Option<CliError> = None;
    if let (Some(file), None) = (&args.picture.picture, &failed) {
        let what = crate::draw::ScenePicture {
            roadmap: Some(&report.roadmap),
            raw: report.raw_path(),
            smooth: report.smoothed.as_ref().map(|s| &s.path),
            start: Some(&start),
            goal: Some(&goal),
            projection: Some(projection),
        };
        picture_failed = crate::draw::write_scene_picture(
            args.picture.picture_flag(),
            file,
            &loaded.scene,
            &what,
            args.picture.size.as_deref(),
        )
        .err();
    }
    if let (Some(t), Some(request), None) = (&timed, &timing, &picture_failed) {
        let drawings = crate::commands::timing::Drawings {
            plot: args.timing.plot.as_deref(),
            html: args.timing.html.as_deref(),
            size: args.picture.size.as_deref(),
            projection,
        };
        failed = drawings.write(t, request, &loaded).err();
    }

    if args.json {
        let mut v = plan_json(&report, options.roadmap.seed, &loaded, checks);
        if let Some(entry) =
            crate::commands::timing::trajectory_entry(failed.as_ref(), timed.as_ref())
        {
            v["trajectory"] = entry;
        }
        outln!("{v}");
    } else {
        print_summary(&report, &loaded, checks, timed.as_ref());
    }
    // (the JSON object saying why, stderr does not say it again)
    if let Some(e) = failed {
        return Err(e.reported_if(args.json));
    }
    if let Some(e) = picture_failed {
        return Err(e);
    }
    // the reason of no path is said once: on stderr after the human summary (whose path
    // line says "none"), in the JSON's "reason" with --json (stderr then says nothing)
    match &report.outcome {
        PlanOutcome::Found => Ok(()),
        other => Err(CliError::no_answer(format!("no path: {other}")).reported_if(args.json)),
    }
}

/// Milliseconds as a float.
pub fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The JSON object of `prm plan --json` (whose keys `prm query --json` shares), with the
/// collision checks `counts` of the planning.
pub fn plan_json(
    report: &PlanReport,
    seed: u64,
    loaded: &LoadedScene,
    counts: prm_scene::CheckCounts,
) -> serde_json::Value {
    let path: Vec<&[f64]> = report
        .path()
        .map(|p| p.waypoints().collect())
        .unwrap_or_default();
    let mut v = json!({
        "status": if report.is_found() { "found" } else { "no_path" },
        "path": path,
        "path_length": report.path().map(|p| p.length()),
        "raw_path_length": report.raw_path().map(|p| p.length()),
        "roadmap": {
            "nodes": report.roadmap.node_count(),
            "invalid_nodes": report.roadmap.invalid_node_count(),
            "edges": crate::commands::query::usable_edges(&report.roadmap),
            "components": report.roadmap.component_count(),
        },
        "timings_ms": {
            "build": ms(report.timings.build),
            "enhance": ms(report.timings.enhance),
            "query": ms(report.timings.query),
            "smooth": ms(report.timings.smooth),
        },
        "seed": seed,
        "samples_drawn": report.samples_drawn,
        "stopped": stopped_early(report).map(|s| s.to_string()),
        "smoothing_stopped": report
            .smoothed
            .as_ref()
            .and_then(|s| s.stopped)
            .map(|s| s.to_string()),
        "collision_checks": {
            "configurations": counts.configurations,
            "motions": counts.motions,
        },
        // the summary's `note` lines (empty when it has none), so that JSON users see them
        "notes": sampled_note(loaded).into_iter().collect::<Vec<_>>(),
    });
    if let PlanOutcome::NoPath { .. } = &report.outcome {
        v["reason"] = json!(report.outcome.to_string());
    }
    v
}

/// Why the roadmap stopped growing before its sample count (a deadline, a sample budget),
/// if it did: said even when a path was found on what was built.
fn stopped_early(report: &PlanReport) -> Option<prm_core::StopReason> {
    let grown = report.growth.iter().filter_map(|g| g.stopped);
    grown
        .chain(report.enhancements.iter().filter_map(|e| e.stopped))
        .next()
}

fn print_summary(
    report: &PlanReport,
    loaded: &LoadedScene,
    counts: prm_scene::CheckCounts,
    timed: Option<&crate::commands::timing::TimedSummary>,
) {
    let scene = &loaded.scene;
    let r = &report.roadmap;
    outln!(
        "scene      {} ({}, {} dof, {})",
        scene.name().unwrap_or(&loaded.origin),
        scene.robot().kind_name(),
        r.dof(),
        crate::output::count(scene.obstacles().len() as u32, "obstacle")
    );
    let merged: usize = report.enhancements.iter().map(|e| e.merges()).sum();
    if report.growth.is_empty() && report.is_found() {
        outln!("roadmap    none needed: the straight line from start to goal is free");
    } else {
        let early = stopped_early(report).map_or_else(String::new, |s| {
            format!("; the roadmap stopped growing early: {s}")
        });
        outln!(
            "roadmap    {}, {}, {} component{} ({} samples drawn, enhancement merged {}){early}",
            crate::output::count(r.node_count() as f64, "node"),
            crate::output::count(r.edge_count() as f64, "edge"),
            r.component_count(),
            if r.component_count() == 1 { "" } else { "s" },
            report.samples_drawn,
            merged
        );
    }
    let cut = match report.smoothed.as_ref().and_then(|s| s.stopped) {
        Some(s) => format!("; smoothing stopped early: {s}"),
        None => String::new(),
    };
    match report.path() {
        Some(path) => outln!(
            "path       {}, length {} (raw {}, {}){cut}",
            crate::output::count(path.len() as u32, "waypoint"),
            crate::output::length(path.length()),
            crate::output::length(report.raw_path().map_or(0.0, |p| p.length())),
            crate::output::count(report.raw_path().map_or(0, |p| p.len()) as u32, "waypoint"),
        ),
        // (the reason follows on stderr, as the sentence of exit 1)
        None => outln!("path       none"),
    }
    let t = &report.timings;
    outln!(
        "time       build {:.1} ms, enhance {:.1} ms, query {:.2} ms, smooth {:.1} ms",
        ms(t.build),
        ms(t.enhance),
        ms(t.query),
        ms(t.smooth)
    );
    outln!(
        "checks     {}, {}",
        crate::output::count(counts.configurations as f64, "configuration"),
        crate::output::count(counts.motions as f64, "motion")
    );
    if let Some(note) = sampled_note(loaded) {
        outln!("note       {note}");
    }
    if let Some(t) = timed {
        outln!("{}", crate::commands::timing::summary_line(t));
    }
}

/// What sampled arm motions cannot promise, for `plan`'s summary (a `note` line) and the
/// `notes` of `plan --json` and `query --json` (`None` unless the robot is an arm whose
/// motions are sampled).
pub fn sampled_note(loaded: &LoadedScene) -> Option<&'static str> {
    let sampled = loaded.checkers.checker().edge_check() == prm_scene::ArmEdgeCheck::Sampled;
    (sampled && matches!(loaded.scene.robot(), prm_scene::Robot::PlanarArm(_))).then_some(
        "arm motions are checked at sampled configurations (--edge-check sampled): an obstacle thinner than the arm moves between two of them can be missed; --edge-check certified proves motions free",
    )
}

/// What the bar shows for one progress report: the phase's label and a count that never
/// passes its total. Kept apart from the drawing so that it can be tested.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BarView {
    /// The phase's label (`sampling`, `connecting`, `enhancing`, `smoothing`, `querying`).
    pub label: &'static str,
    /// Units done, at most `len`.
    pub pos: u64,
    /// Units in the phase (at least 1).
    pub len: u64,
}

impl BarView {
    /// The view of `p`, or `None` for a report of no work (a total of 0: a full bar with
    /// `0/0` says nothing).
    pub fn of(p: Progress) -> Option<Self> {
        if p.total == 0 {
            return None;
        }
        Some(Self {
            label: phase_label(p.phase),
            pos: p.done.min(p.total),
            len: p.total,
        })
    }
}

/// The label of a phase on the bar.
pub fn phase_label(phase: Phase) -> &'static str {
    match phase {
        Phase::Sampling => "sampling",
        Phase::Connecting => "connecting",
        Phase::Enhancing => "enhancing",
        Phase::Smoothing => "smoothing",
        Phase::Querying => "querying",
        _ => "working",
    }
}

/// Draws an indicatif bar on stderr from planner progress reports: one bar per phase,
/// made when the phase's first report comes (with its label, count and total at once, so
/// that no frame shows one phase's count against another's total), and cleared when the
/// next phase begins.
pub struct ProgressReporter {
    show: bool,
    bar: Option<ProgressBar>,
    label: Option<&'static str>,
    started: std::time::Instant,
}

impl ProgressReporter {
    /// A reporter that draws only when `show` is true.
    pub fn new(show: bool) -> Self {
        Self {
            show,
            bar: None,
            label: None,
            started: std::time::Instant::now(),
        }
    }

    /// Updates the bar; never asks the planner to stop.
    pub fn update(&mut self, p: Progress) -> Control {
        if !self.show {
            return Control::Continue;
        }
        let Some(view) = BarView::of(p) else {
            return Control::Continue;
        };
        match &self.bar {
            Some(bar) if self.label == Some(view.label) => bar.update(|s| {
                s.set_len(view.len);
                s.set_pos(view.pos);
            }),
            _ => {
                if let Some(old) = self.bar.take() {
                    old.finish_and_clear();
                }
                let style =
                    ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} ({elapsed})")
                        .unwrap_or_else(|_| ProgressStyle::default_bar())
                        .progress_chars("=> ");
                let bar = ProgressBar::new(view.len)
                    .with_style(style)
                    .with_prefix(view.label)
                    .with_position(view.pos)
                    .with_elapsed(self.started.elapsed());
                bar.tick();
                self.bar = Some(bar);
                self.label = Some(view.label);
            }
        }
        Control::Continue
    }

    /// Removes the bar.
    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
        self.label = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(phase: Phase, done: u64, total: u64) -> Progress {
        Progress { phase, done, total }
    }

    #[test]
    fn bar_counts_never_pass_their_totals_and_each_phase_has_its_label() {
        let labels = [
            (Phase::Sampling, "sampling"),
            (Phase::Connecting, "connecting"),
            (Phase::Enhancing, "enhancing"),
            (Phase::Smoothing, "smoothing"),
            (Phase::Querying, "querying"),
        ];
        for (phase, label) in labels {
            let v = BarView::of(report(phase, 3031, 1959)).unwrap();
            assert_eq!(v.label, label);
            assert_eq!((v.pos, v.len), (1959, 1959));
            let v = BarView::of(report(phase, 12, 1959)).unwrap();
            assert_eq!((v.pos, v.len), (12, 1959));
        }
        // no work: nothing drawn (not a full bar at 0/0)
        assert_eq!(BarView::of(report(Phase::Sampling, 0, 0)), None);
    }

    #[test]
    fn a_plan_counts_on_from_round_to_round() {
        // what prm plan reports, through the bar's view: the counts of a second growth go on
        // from the first's nodes, against the size it aims at
        let ctx_reports = plan_reports();
        let mut last: Option<(&str, u64, u64)> = None;
        let mut went_on = false;
        for p in ctx_reports {
            let Some(v) = BarView::of(p) else { continue };
            assert!(v.pos <= v.len, "{v:?}");
            if let Some((label, pos, len)) = last
                && label == v.label
                && len == v.len
            {
                assert!(v.pos >= pos, "{v:?} after {pos}/{len}");
            }
            went_on |= v.label == "sampling" && v.len > 2000 && v.pos >= 2000;
            last = Some((v.label, v.pos, v.len));
        }
        assert!(went_on, "no second growth was counted on");
    }

    /// The progress reports of a plan in a scene with no path (the goal walled off), which
    /// grows its roadmap several times.
    fn plan_reports() -> Vec<Progress> {
        let text = r#"
[robot]
kind = "point"
bounds = [[0.0, 10.0], [0.0, 10.0]]
[[obstacles]]
shape = "box"
min = [6.0, 6.0]
max = [10.0, 6.5]
[[obstacles]]
shape = "box"
min = [6.0, 6.0]
max = [6.5, 10.0]
"#;
        let scene = prm_scene::Scene::from_toml_str(text, "closed").unwrap();
        let checkers = scene.checkers();
        let ctx = checkers.context();
        let mut options = prm_core::PlanOptions::default()
            .with_samples(2000)
            .with_seed(1);
        options.max_samples = Some(9000);
        let mut reports = Vec::new();
        let report = prm_core::plan(&ctx, &[1.0, 1.0], &[9.0, 9.0], &options, &mut |p| {
            reports.push(p);
            Control::Continue
        })
        .unwrap();
        assert!(!report.is_found());
        assert!(report.growth.len() >= 2, "{} growths", report.growth.len());
        reports
    }
}
