//! Path smoothing (textbook §5.5.4): random shortcuts between points anywhere on the path,
//! until no significant progress is made (OMPL `PathSimplifier::shortcutPath` with
//! `maxEmptySteps`).

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::PlanningContext;
use crate::control::{Control, Phase, Progress, Reporter, StopReason, Termination, no_progress};
use crate::options::SmoothOptions;
use crate::path::{Path, euclid};
use crate::sampling::{sample_rng, splitmix64};
use crate::validity::check_motion_by;

/// What [`smooth`] did.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct SmoothReport {
    /// The smoothed path (same start and end; never longer than the input).
    pub path: Path,
    /// Euclidean length of the input path.
    pub initial_length: f64,
    /// Euclidean length of the smoothed path.
    pub final_length: f64,
    /// Random shortcut attempts made.
    pub steps: usize,
    /// Shortcuts applied (random and vertex-skipping).
    pub shortcuts: usize,
    /// Local-planner calls made.
    pub motion_checks: u64,
    /// Why smoothing stopped before running out of idle steps, if it did.
    pub stopped: Option<StopReason>,
}

/// Smooths `path` by shortcuts checked with the context's local planner.
///
/// 1. A deterministic pass drops every waypoint whose neighbours see each other.
/// 2. Random shortcuts: two points drawn uniformly by arc length, anywhere on the path
///    (not only waypoints), are joined when the local planner accepts the straight motion and
///    it is shorter than the path between them. This stops after `max_idle_steps` consecutive
///    attempts whose relative gain is below `min_improvement`, or after `max_steps`.
/// 3. The vertex pass again.
///
/// The result is never longer than the input (every change is a strict shortcut, re-measured
/// before it is kept) and has the same endpoints. The random choices come from
/// `options.seed`. Invalid options are clamped to their nearest valid value. A path of fewer
/// than three waypoints, or of another dimension than the context's space (which no query of
/// it returns), is returned as it is, with no step made (`steps` and `motion_checks` 0).
///
/// # Complexity
/// `O(max_steps)` local-planner calls; each step is `O(m)` in the number of waypoints.
///
/// # Examples
/// ```
/// use prm_core::*;
/// let space = ConfigSpace::new(vec![[0.0, 4.0], [0.0, 4.0]], 0.01).unwrap();
/// let free = |_: &[f64]| true;
/// let local = StraightLine::new(&space, &free);
/// let ctx = PlanningContext { space: &space, checker: &free, local_planner: &local, workspace: None };
/// let zigzag = Path::from_configs(&[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]]).unwrap();
/// let report = smooth(&ctx, &zigzag, &SmoothOptions::default());
/// assert!((report.final_length - 10f64.sqrt()).abs() < 1e-9);
/// ```
pub fn smooth(ctx: &PlanningContext<'_>, path: &Path, options: &SmoothOptions) -> SmoothReport {
    smooth_with(ctx, path, options, &Termination::none(), &mut no_progress)
}

/// [`smooth`] with a budget and a progress callback (phase [`Phase::Smoothing`]; `total` is
/// `max_steps`). A deadline also ends the motion check under way (within the granularity of
/// [`LocalPlanner::check_motion_until`](crate::LocalPlanner::check_motion_until)); the path
/// then keeps the shortcuts made before it, and `stopped` says
/// [`StopReason::Timeout`].
pub fn smooth_with(
    ctx: &PlanningContext<'_>,
    path: &Path,
    options: &SmoothOptions,
    termination: &Termination,
    progress: &mut dyn FnMut(Progress) -> Control,
) -> SmoothReport {
    let min_improvement = if options.min_improvement.is_finite() {
        options.min_improvement.clamp(0.0, 0.999)
    } else {
        0.0
    };
    let initial_length = path.length();
    let mut report = SmoothReport {
        path: path.clone(),
        initial_length,
        final_length: initial_length,
        steps: 0,
        shortcuts: 0,
        motion_checks: 0,
        stopped: None,
    };
    let dof = path.dof();
    if path.len() < 3 || ctx.space.dof() != dof {
        return report;
    }
    let mut pts: Vec<f64> = path.as_flat().to_vec();
    pts = dedup_flat(pts, dof);
    let deadline = termination.deadline;
    if !vertex_pass(ctx, &mut pts, dof, deadline, &mut report) {
        report.stopped = Some(StopReason::Timeout);
        return report.with_path(pts, dof);
    }

    let mut rng: ChaCha8Rng = sample_rng(options.seed, splitmix64(0x5300_7400), 0);
    let mut reporter = Reporter::new(progress, Phase::Smoothing, options.max_steps as u64);
    let (mut p1, mut p2) = (vec![0.0; dof], vec![0.0; dof]);
    let mut cum: Vec<f64> = Vec::new();
    let mut idle = 0usize;
    let mut scratch: Vec<f64> = Vec::with_capacity(pts.len() + 2 * dof);
    while report.steps < options.max_steps && idle < options.max_idle_steps {
        if reporter.tick(report.steps as u64, termination) {
            break;
        }
        report.steps += 1;
        let m = pts.len() / dof;
        if m < 2 {
            break;
        }
        cumulative(&pts, dof, &mut cum);
        let total = cum[m - 1];
        if total <= 0.0 {
            break;
        }
        let (mut s1, mut s2) = (rng.random::<f64>() * total, rng.random::<f64>() * total);
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let i = point_on(&pts, dof, &cum, s1, &mut p1);
        let j = point_on(&pts, dof, &cum, s2, &mut p2);
        if i >= j {
            idle += 1;
            continue;
        }
        let along = s2 - s1;
        let direct = euclid(&p1, &p2);
        if direct >= along * (1.0 - 1e-12) {
            idle += 1;
            continue;
        }
        report.motion_checks += 1;
        match check_motion_by(ctx.local_planner, &p1, &p2, deadline) {
            Some(m) if m.is_valid() => {}
            Some(_) => {
                idle += 1;
                continue;
            }
            None => {
                report.stopped = Some(StopReason::Timeout);
                return report.with_path(pts, dof);
            }
        }
        // waypoints 0..=i, p1, p2, waypoints j+1..
        scratch.clear();
        scratch.extend_from_slice(&pts[..(i + 1) * dof]);
        scratch.extend_from_slice(&p1);
        scratch.extend_from_slice(&p2);
        scratch.extend_from_slice(&pts[(j + 1) * dof..]);
        let candidate = dedup_flat(std::mem::take(&mut scratch), dof);
        let new_len = flat_length(&candidate, dof);
        if new_len < total {
            let gain = (total - new_len) / total;
            scratch = std::mem::replace(&mut pts, candidate);
            report.shortcuts += 1;
            if gain >= min_improvement {
                idle = 0;
            } else {
                idle += 1;
            }
        } else {
            scratch = candidate;
            idle += 1;
        }
    }
    report.stopped = reporter.stopped();
    // (after a deadline the last pass is not started: the shortcuts so far are kept)
    if report.stopped != Some(StopReason::Timeout)
        && !vertex_pass(ctx, &mut pts, dof, deadline, &mut report)
    {
        report.stopped = Some(StopReason::Timeout);
    }
    report.with_path(pts, dof)
}

impl SmoothReport {
    /// The report with the smoothed waypoints `pts` (flat, `dof` per waypoint) as its path,
    /// unless they are not a path or longer than the input.
    fn with_path(mut self, pts: Vec<f64>, dof: usize) -> Self {
        if let Some(p) = Path::from_flat(dof, pts) {
            let len = p.length();
            if len <= self.initial_length {
                self.final_length = len;
                self.path = p;
            }
        }
        self
    }
}

/// Drops waypoint `i + 1` whenever waypoints `i` and `i + 2` see each other; `false` when
/// `deadline` interrupted a motion check (the drops made until then are kept).
fn vertex_pass(
    ctx: &PlanningContext<'_>,
    pts: &mut Vec<f64>,
    dof: usize,
    deadline: Option<std::time::Instant>,
    report: &mut SmoothReport,
) -> bool {
    let mut i = 0;
    while (i + 2) * dof < pts.len() {
        let a = &pts[i * dof..(i + 1) * dof];
        let c = &pts[(i + 2) * dof..(i + 3) * dof];
        let b = &pts[(i + 1) * dof..(i + 2) * dof];
        if euclid(a, c) < euclid(a, b) + euclid(b, c) {
            report.motion_checks += 1;
            match check_motion_by(ctx.local_planner, a, c, deadline) {
                Some(m) if m.is_valid() => {
                    pts.drain((i + 1) * dof..(i + 2) * dof);
                    report.shortcuts += 1;
                    continue;
                }
                Some(_) => {}
                None => return false,
            }
        }
        i += 1;
    }
    true
}

fn dedup_flat(pts: Vec<f64>, dof: usize) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(pts.len());
    for w in pts.chunks_exact(dof) {
        if out.len() < dof || out[out.len() - dof..] != *w {
            out.extend_from_slice(w);
        }
    }
    out
}

fn flat_length(pts: &[f64], dof: usize) -> f64 {
    pts.chunks_exact(dof)
        .zip(pts.chunks_exact(dof).skip(1))
        .map(|(a, b)| euclid(a, b))
        .sum()
}

/// `cum[i]` = arc length at waypoint `i`.
fn cumulative(pts: &[f64], dof: usize, cum: &mut Vec<f64>) {
    cum.clear();
    let mut acc = 0.0;
    cum.push(0.0);
    for (a, b) in pts.chunks_exact(dof).zip(pts.chunks_exact(dof).skip(1)) {
        acc += euclid(a, b);
        cum.push(acc);
    }
}

/// Writes the point at arc length `s` into `out`; returns its segment index.
fn point_on(pts: &[f64], dof: usize, cum: &[f64], s: f64, out: &mut [f64]) -> usize {
    let segments = cum.len() - 1;
    let i = cum
        .partition_point(|&c| c <= s)
        .saturating_sub(1)
        .min(segments - 1);
    let l = cum[i + 1] - cum[i];
    let t = if l > 0.0 {
        ((s - cum[i]) / l).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let a = &pts[i * dof..(i + 1) * dof];
    let b = &pts[(i + 1) * dof..(i + 2) * dof];
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = x + t * (y - x);
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ConfigSpace, StraightLine};

    #[test]
    fn keeps_ends_and_goes_around_a_wall() {
        let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.01).unwrap();
        // wall x in [4, 6], y < 8
        let checker = |q: &[f64]| !(q[0] >= 4.0 && q[0] <= 6.0 && q[1] <= 8.0);
        let local = StraightLine::new(&space, &checker);
        let ctx = PlanningContext {
            space: &space,
            checker: &checker,
            local_planner: &local,
            workspace: None,
        };
        let p = Path::from_configs(&[
            [1.0, 1.0],
            [1.0, 9.5],
            [3.0, 9.0],
            [7.0, 9.5],
            [9.0, 9.5],
            [9.0, 1.0],
        ])
        .unwrap();
        let r = smooth(&ctx, &p, &SmoothOptions::default());
        assert!(r.final_length <= r.initial_length);
        assert_eq!(r.path.start(), p.start());
        assert_eq!(r.path.end(), p.end());
        // optimum: (1,1)-(4,8)-(6,8)-(9,1) = 2 sqrt(58) + 2
        let best = 2.0 * 58f64.sqrt() + 2.0;
        assert!(r.final_length < best * 1.05, "{} vs {best}", r.final_length);
    }
}
