//! The whole pipeline in one call: build, enhance, query, and grow until solved or out of
//! budget, then smooth.

use std::time::{Duration, Instant};

use crate::PlanningContext;
use crate::control::{Control, Progress, StopReason, Termination};
use crate::error::PlanError;
use crate::options::PlanOptions;
use crate::path::Path;
use crate::roadmap::{EnhanceReport, GrowReport, NoPathReason, QueryOutcome, Roadmap, Solution};
use crate::smooth::{SmoothReport, smooth_with};

/// The share of [`PlanOptions::timeout`] kept for the queries and smoothing of [`plan`]:
/// growth and enhancement stop at `1 - QUERY_SHARE` of it. Joining start and goal checks a few
/// motions, usually a small share of a round's, but at a fine resolution a motion check of an
/// arm can take a second; the whole run ends at the timeout (within the granularity of
/// [`LocalPlanner::check_motion_until`](crate::LocalPlanner::check_motion_until)).
pub const QUERY_SHARE: f64 = 0.05;

/// Wall-clock time spent in each stage of [`plan`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct PlanTimings {
    /// Sampling and connecting (build and every growth step).
    pub build: Duration,
    /// Enhancement.
    pub enhance: Duration,
    /// Queries.
    pub query: Duration,
    /// Smoothing.
    pub smooth: Duration,
}

impl PlanTimings {
    /// The sum of all stages.
    pub fn total(&self) -> Duration {
        self.build + self.enhance + self.query + self.smooth
    }
}

/// The answer of [`plan`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum PlanOutcome {
    /// A path was found: [`PlanReport::path`] is the smoothed one (or the raw one without
    /// smoothing).
    Found,
    /// No path was found within the budget.
    NoPath {
        /// Why the last query failed.
        reason: NoPathReason,
        /// Which budget ended the search (`None` when growing was not possible at all).
        stopped: Option<StopReason>,
    },
}

impl std::fmt::Display for PlanOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlanOutcome::Found => f.write_str("a path was found"),
            PlanOutcome::NoPath { reason, stopped } => {
                match reason {
                    // (a deadline may have ended the run before any enhancement: not claimed)
                    NoPathReason::DifferentComponents { .. }
                        if *stopped != Some(StopReason::Timeout) =>
                    {
                        write!(f, "{reason} after enhancement")?
                    }
                    // (it says that the time ran out)
                    NoPathReason::OutOfTime => return write!(f, "{reason}"),
                    _ => write!(f, "{reason}")?,
                }
                if let Some(s) = stopped {
                    write!(f, ", and {s}")?;
                }
                Ok(())
            }
        }
    }
}

/// Everything [`plan`] found out.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct PlanReport {
    /// Found or not, and why not.
    pub outcome: PlanOutcome,
    /// The roadmap as it ended (reusable for further queries).
    pub roadmap: Roadmap,
    /// The path the query returned, before smoothing.
    pub raw: Option<Solution>,
    /// The smoothing result (`None` when smoothing was off or no path was found).
    pub smoothed: Option<SmoothReport>,
    /// Time per stage.
    pub timings: PlanTimings,
    /// One report per growth step (the first is the initial build).
    pub growth: Vec<GrowReport>,
    /// One report per enhancement call.
    pub enhancements: Vec<EnhanceReport>,
    /// Samples drawn in total (valid or not).
    pub samples_drawn: u64,
    /// Local-planner calls made by the planner (collision checks are counted by the checker).
    pub motion_checks: u64,
}

impl PlanReport {
    /// The final path: smoothed if smoothing ran, raw otherwise; `None` without a path.
    pub fn path(&self) -> Option<&Path> {
        match (&self.smoothed, &self.raw) {
            (Some(s), _) => Some(&s.path),
            (None, Some(r)) => Some(&r.path),
            _ => None,
        }
    }

    /// The raw path, before smoothing.
    pub fn raw_path(&self) -> Option<&Path> {
        self.raw.as_ref().map(|s| &s.path)
    }

    /// Whether a path was found.
    pub fn is_found(&self) -> bool {
        self.outcome == PlanOutcome::Found
    }
}

/// Plans a path from `start` to `goal`: tries the straight line from start to goal first
/// (unless `options.query.direct` is [`DirectLine::Skip`](crate::DirectLine::Skip)), which is
/// the answer when it is free, with an empty roadmap; else builds a roadmap of
/// `options.roadmap.samples` nodes, enhances it, queries it; while start and goal are not connected, grows it by another
/// `samples` nodes and enhances again, until they are or the budget (`max_samples` samples
/// drawn, `timeout`, or a `Break` from `progress`) runs out; then smooths the path.
///
/// The `timeout` bounds the whole run: growth and enhancement stop at `1 -`
/// [`QUERY_SHARE`] of it, and the queries ([`Roadmap::query_until`]) and smoothing at the
/// timeout itself; a query the deadline interrupts answers [`NoPathReason::OutOfTime`], and
/// smoothing keeps the shortcuts made so far ([`SmoothReport::stopped`]).
///
/// # Returns
/// `Ok` with [`PlanOutcome::Found`] or [`PlanOutcome::NoPath`] (a well-posed problem without
/// answer in the budget) and the roadmap, paths, timings and counters.
///
/// # Errors
/// [`PlanError`] for bad input: invalid options, start or goal malformed or in collision, a
/// workspace metric without a workspace map.
///
/// # Examples
/// ```
/// use prm_core::*;
/// let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.02).unwrap();
/// // a wall at 4.5 < x < 5.5 with a gap at 4 < y < 6
/// let checker = |q: &[f64]| !(q[0] > 4.5 && q[0] < 5.5 && !(q[1] > 4.0 && q[1] < 6.0));
/// let local = StraightLine::new(&space, &checker);
/// let ctx = PlanningContext { space: &space, checker: &checker, local_planner: &local, workspace: None };
/// let opts = PlanOptions::default().with_samples(300).with_seed(1);
/// let report = plan(&ctx, &[1.0, 1.0], &[9.0, 9.0], &opts, &mut no_progress).unwrap();
/// assert!(report.is_found());
/// assert!(report.path().unwrap().length() < 13.0);
/// ```
pub fn plan(
    ctx: &PlanningContext<'_>,
    start: &[f64],
    goal: &[f64],
    options: &PlanOptions,
    progress: &mut dyn FnMut(Progress) -> Control,
) -> Result<PlanReport, PlanError> {
    options.validate()?;
    crate::roadmap::validate_ends(ctx, start, goal)?;
    let mut roadmap = Roadmap::empty(ctx, &options.roadmap)?;
    let mut termination = Termination::none().with_max_samples(options.sample_budget());
    let started = Instant::now();
    // the whole run's deadline bounds the queries and smoothing; growth and enhancement stop
    // a twentieth of the time earlier, which leaves the last query its share
    let deadline = options.timeout.and_then(|t| started.checked_add(t));
    termination.deadline = options
        .timeout
        .and_then(|t| Duration::try_from_secs_f64(t.as_secs_f64() * (1.0 - QUERY_SHARE)).ok())
        .and_then(|t| started.checked_add(t));
    let mut timings = PlanTimings::default();
    let mut growth = Vec::new();
    let mut enhancements = Vec::new();
    let mut motion_checks = 0u64;
    let step = options.roadmap.samples.max(1);
    // one query on a roadmap that changes between queries: a landmark table would be rebuilt
    // for every query and never pay off
    let mut query = options.query.clone();
    query.heuristic = crate::roadmap::Heuristic::Metric;

    let mut raw = None;
    let mut direct = false;
    // the straight line first, before any roadmap: a free one is the answer (a query tries
    // it first too), and building thousands of nodes for it would only spend the budget (a
    // build that overran the deadline then left no time to try it: "no path"). The later
    // queries do not try it again.
    if query.direct == crate::options::DirectLine::Try {
        let t = Instant::now();
        let answer = roadmap.straight_if_free(ctx, start, goal, deadline)?;
        timings.query += t.elapsed();
        query.direct = crate::options::DirectLine::Skip;
        motion_checks += 1;
        direct = answer.is_some();
        raw = answer;
    }
    let outcome = loop {
        if direct {
            break PlanOutcome::Found;
        }
        let t = Instant::now();
        // a growth after the first counts the roadmap's nodes, from those it has, against the
        // size this growth aims at (not its own nodes from 0 again)
        let before = roadmap.node_count() as u64;
        let aim = before.saturating_add(step as u64);
        let mut growing =
            |p: Progress| progress(crate::control::within(p, before, step as u64, aim));
        let g = roadmap.grow(ctx, step, &termination, &mut growing)?;
        timings.build += t.elapsed();
        motion_checks += g.edge_checks;
        let mut stopped = g.stopped;
        growth.push(g);

        if stopped.is_none() && roadmap.node_count() > 0 {
            let t = Instant::now();
            let e = roadmap.enhance(ctx, &options.enhance, &termination, progress)?;
            timings.enhance += t.elapsed();
            motion_checks += e.motion_checks;
            stopped = e.stopped;
            enhancements.push(e);
        }

        let t = Instant::now();
        let answer = roadmap.query_until(ctx, start, goal, &query, deadline)?;
        timings.query += t.elapsed();
        let reason = match answer {
            QueryOutcome::Found(s) => {
                motion_checks += s.motion_checks;
                raw = Some(s);
                break PlanOutcome::Found;
            }
            QueryOutcome::NoPath { reason } => reason,
        };
        let reason = match reason {
            NoPathReason::EmptyRoadmap if roadmap.samples_drawn() > 0 => {
                NoPathReason::NoValidSamples {
                    attempts: roadmap.samples_drawn(),
                }
            }
            r => r,
        };
        if reason == NoPathReason::OutOfTime {
            stopped = Some(StopReason::Timeout);
        }
        if stopped.is_none() {
            if termination.timed_out() {
                stopped = Some(StopReason::Timeout);
            } else if termination.samples_exhausted(roadmap.samples_drawn()) {
                stopped = Some(StopReason::SampleBudget);
            }
        }
        // a grow step that added nothing while the budget remains: the attempt budget per step
        // is exhausted, growing again would draw from an almost empty free space; keep going
        // only while the sample budget lasts
        if stopped.is_some() {
            break PlanOutcome::NoPath { reason, stopped };
        }
    };

    let mut smoothed = None;
    if let (Some(s), Some(opts)) = (&raw, &options.smooth) {
        let t = Instant::now();
        let until = Termination {
            deadline,
            max_samples: None,
        };
        let r = smooth_with(ctx, &s.path, opts, &until, progress);
        timings.smooth += t.elapsed();
        motion_checks += r.motion_checks;
        smoothed = Some(r);
    }
    Ok(PlanReport {
        outcome,
        samples_drawn: roadmap.samples_drawn(),
        roadmap,
        raw,
        smoothed,
        timings,
        growth,
        enhancements,
        motion_checks,
    })
}
