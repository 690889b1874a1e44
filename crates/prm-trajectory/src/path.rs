//! Timing a planned path: straight segments between configuration-space waypoints, per-joint
//! velocity and acceleration limits, optional parabolic blends within a path-deviation
//! tolerance, and guarded zones with slower limits (textbook Fig. 5.10).

use crate::error::{TrajectoryError, finite};
use crate::joint_trajectory::{JointTrajectory, per_joint_limits};
use crate::piecewise::Piecewise;
use crate::profile::{JointState, Limits, Profile};

/// How a path's waypoints are passed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PathTiming {
    /// Stop at every waypoint: each segment is a straight-line, time-optimal trapezoid from
    /// rest to rest, so the motion is exactly on the path.
    #[default]
    StopAtWaypoints,
    /// Parabolic blends at the waypoints: the robot does not stop but cuts each corner with a
    /// constant-acceleration blend that stays within `tolerance` (configuration-space
    /// Euclidean distance) of the polyline and passes within `tolerance` of the waypoint.
    /// Between blends each segment is traversed as fast as the limits allow.
    /// `tolerance = 0` passes collinear waypoints without stopping and stops at corners.
    Blended {
        /// Largest allowed distance from the path (and closest approach to each waypoint).
        tolerance: f64,
    },
}

/// A stretch of the path, given as an interval of path distance (configuration-space
/// Euclidean arc length from the first waypoint), inside which other limits apply.
///
/// Inside the zone the elementwise minimum of the normal limits and the zone's limits holds.
/// The motion is already slow enough when it enters a zone (the segment before it
/// decelerates), so velocity stays continuous and no limit is ever exceeded.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Zone {
    /// Start of the interval (path distance, `>= 0`).
    pub start: f64,
    /// End of the interval (path distance, `>= start`).
    pub end: f64,
    /// Limits inside the zone: one per joint, or one for all joints.
    pub limits: Vec<Limits>,
}

impl Zone {
    /// A zone over `[start, end]` of path distance.
    pub fn new(start: f64, end: f64, limits: Vec<Limits>) -> Self {
        Zone { start, end, limits }
    }

    /// Guarded motion at both ends (textbook Fig. 5.10): zones `[0, distance]` and
    /// `[length - distance, length]` for a path of total `length` (see [`path_length`]).
    pub fn guarded_ends(length: f64, distance: f64, limits: Vec<Limits>) -> Vec<Zone> {
        let d = distance.min(length).max(0.0);
        vec![
            Zone::new(0.0, d, limits.clone()),
            Zone::new((length - d).max(0.0), length, limits),
        ]
    }
}

/// All options of [`time_path_with`].
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct PathOptions {
    /// Stop at waypoints, or blend within a tolerance.
    pub timing: PathTiming,
    /// Zones of path distance with slower limits (may be empty).
    pub zones: Vec<Zone>,
    /// Start time of the trajectory: the [`TimedPath`] is sampled in absolute time, from
    /// `t0` to `t0 + duration()`.
    pub t0: f64,
    /// With [`PathTiming::Blended`], a tolerance per input waypoint (empty: none), each
    /// capping the blend at its waypoint below the shared tolerance (the smaller of the two
    /// holds; 0 keeps the motion on the path there: through a collinear waypoint without
    /// stopping, stopped at a corner). A caller that finds one blend in collision shrinks
    /// that blend alone this way. Ignored by [`PathTiming::StopAtWaypoints`].
    pub waypoint_tolerances: Vec<f64>,
}

impl PathOptions {
    /// Options with the given timing and no zones.
    pub fn with_timing(timing: PathTiming) -> Self {
        PathOptions {
            timing,
            ..PathOptions::default()
        }
    }

    /// Checks the tolerances, the start time and the zones.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`], [`TrajectoryError::Negative`],
    /// [`TrajectoryError::InvalidZone`], and limit errors.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        finite("t0", self.t0)?;
        let shared = match self.timing {
            PathTiming::Blended { tolerance } => Some(("tolerance", tolerance)),
            PathTiming::StopAtWaypoints => None,
        };
        let each = self
            .waypoint_tolerances
            .iter()
            .map(|&t| ("waypoint tolerance", t));
        for (field, value) in shared.into_iter().chain(each) {
            finite(field, value)?;
            if value < 0.0 {
                return Err(TrajectoryError::Negative { field, value });
            }
        }
        for (index, z) in self.zones.iter().enumerate() {
            if !(z.start.is_finite() && z.end.is_finite() && z.start <= z.end) {
                return Err(TrajectoryError::InvalidZone {
                    index,
                    start: z.start,
                    end: z.end,
                });
            }
            if z.limits.is_empty() {
                return Err(TrajectoryError::DimensionMismatch {
                    field: "zone limits",
                    expected: 1,
                    found: 0,
                });
            }
            for l in &z.limits {
                l.validate()?;
            }
        }
        Ok(())
    }
}

/// A timed path: the multi-joint trajectory plus what the timing found out.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    trajectory: JointTrajectory,
    waypoint_times: Vec<f64>,
    max_deviation: f64,
    length: f64,
    zone_times: Vec<f64>,
    free_time: f64,
}

impl TimedPath {
    /// Total duration, `end_time() - start_time()` (a length of time, not the time of the
    /// end: with a start time [`PathOptions::t0`] other than 0 the motion ends at
    /// [`TimedPath::end_time`]).
    pub fn duration(&self) -> f64 {
        self.trajectory.duration()
    }

    /// Start time: [`PathOptions::t0`] (0 for [`time_path`]).
    pub fn start_time(&self) -> f64 {
        self.trajectory.start_time()
    }

    /// End time, `start_time() + duration()`.
    pub fn end_time(&self) -> f64 {
        self.trajectory.end_time()
    }

    /// The state of all joints at the absolute time `t` (the time line of
    /// [`PathOptions::t0`], not time since the start; held outside
    /// [`start_time`](TimedPath::start_time)..=[`end_time`](TimedPath::end_time)). So the
    /// final state is `sample(end_time())`: with `t0 != 0`, `sample(duration())` is the
    /// start state (or a state along the way), not the end. A NaN `t` gives NaN values.
    pub fn sample(&self, t: f64) -> JointState {
        self.trajectory.sample(t)
    }

    /// `(t, state)` at `n` evenly spaced absolute times from start to end, both included.
    ///
    /// # Errors
    /// [`TrajectoryError::TooManyRows`] when `n` is more than [`MAX_SAMPLES`](crate::MAX_SAMPLES).
    pub fn sample_evenly(&self, n: usize) -> Result<Vec<(f64, JointState)>, TrajectoryError> {
        self.trajectory.sample_evenly(n)
    }

    /// The underlying multi-joint trajectory.
    pub fn trajectory(&self) -> &JointTrajectory {
        &self.trajectory
    }

    /// The underlying multi-joint trajectory, by value.
    pub fn into_trajectory(self) -> JointTrajectory {
        self.trajectory
    }

    /// For every input waypoint, the (absolute) time it is reached (stop mode) or the time of the middle
    /// of its blend (blended mode). Repeated waypoints share a time.
    pub fn waypoint_times(&self) -> &[f64] {
        &self.waypoint_times
    }

    /// The largest distance of the motion from the polyline (zero when stopping); an upper
    /// bound on the closest approach to any blended waypoint.
    pub fn max_deviation(&self) -> f64 {
        self.max_deviation
    }

    /// Configuration-space length of the path (sum of segment lengths).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Time spent inside each zone, in the order given (a blend that straddles a zone
    /// boundary counts half on each side).
    pub fn zone_times(&self) -> &[f64] {
        &self.zone_times
    }

    /// Time spent outside every zone.
    pub fn free_time(&self) -> f64 {
        self.free_time
    }
}

/// Configuration-space (Euclidean) length of the polyline through `waypoints`.
pub fn path_length<W: AsRef<[f64]>>(waypoints: &[W]) -> f64 {
    waypoints
        .windows(2)
        .map(|w| dist(w[0].as_ref(), w[1].as_ref()))
        // (from +0.0: `Sum` of nothing is -0.0)
        .fold(0.0, |a, b| a + b)
}

/// Euclidean distance, scaled by the largest coordinate difference so that the squares
/// neither overflow (differences of 1e200) nor underflow (1e-200); infinite only when the
/// distance itself is.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    let plain: f64 = a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum();
    if plain.is_finite() && plain >= f64::MIN_POSITIVE {
        return plain.sqrt();
    }
    let m = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((y - x).abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * a
        .iter()
        .zip(b)
        .map(|(x, y)| ((y - x) / m) * ((y - x) / m))
        .sum::<f64>()
        .sqrt()
}

/// Times a path of configuration-space waypoints so that it follows the straight segments
/// between them under per-joint limits.
///
/// This is the entry point behind `prm plan --trajectory` and `prm traj path`.
///
/// # Arguments
/// - `waypoints`: configurations (`&[Vec<f64>]`, `&[&[f64]]`, `&[[f64; N]]`, …), all of the
///   same dimension; repeated consecutive waypoints are skipped, a single waypoint gives a
///   motion of zero duration.
/// - `limits`: one [`Limits`] per joint, or one for all joints.
/// - `timing`: [`PathTiming::StopAtWaypoints`] or [`PathTiming::Blended`].
///
/// # Returns
/// A [`TimedPath`] starting at `t = 0`: its [`duration`](TimedPath::duration),
/// [`sample`](TimedPath::sample) and [`sample_evenly`](TimedPath::sample_evenly).
/// [`sample`](TimedPath::sample) takes absolute time: here, with a start at 0, that is
/// time since the start, but a path timed by [`time_path_with`] from another
/// [`PathOptions::t0`] is sampled from `t0` to [`end_time`](TimedPath::end_time)
/// (`t0 + duration()`), and `sample(duration())` is then not its end. No joint
/// ever exceeds its velocity or acceleration limit (up to floating-point rounding), and the
/// motion never leaves the tolerance around the polyline.
///
/// # Errors
/// [`TrajectoryError::TooFewPoints`] for no waypoint, [`TrajectoryError::DimensionMismatch`]
/// for waypoints or limits of the wrong length, [`TrajectoryError::NonFiniteWaypoint`],
/// limit errors wrapped in [`TrajectoryError::Joint`], and tolerance errors.
///
/// # Complexity
/// O(n · dof) for n waypoints (a few forward/backward passes over the corner speeds).
///
/// # Examples
/// ```
/// use prm_trajectory::{Limits, PathTiming, time_path};
/// let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
/// let limits = [Limits::new(1.0, 2.0)];
/// let stop = time_path(&path, &limits, PathTiming::StopAtWaypoints)?;
/// let blend = time_path(&path, &limits, PathTiming::Blended { tolerance: 0.05 })?;
/// assert!(blend.duration() < stop.duration());
/// assert!(blend.max_deviation() <= 0.05);
/// let end = stop.sample(stop.end_time()); // here also stop.duration(), as it starts at 0
/// assert!((end.position[1] - 1.0).abs() < 1e-12);
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
pub fn time_path<W: AsRef<[f64]>>(
    waypoints: &[W],
    limits: &[Limits],
    timing: PathTiming,
) -> Result<TimedPath, TrajectoryError> {
    time_path_with(waypoints, limits, &PathOptions::with_timing(timing))
}

/// [`time_path`] with all options: zones of slower limits (guarded motion) and a start time.
///
/// The [`TimedPath`] runs from `options.t0` to `options.t0 + duration()`
/// ([`TimedPath::start_time`], [`TimedPath::end_time`]), and its
/// [`sample`](TimedPath::sample), [`sample_evenly`](TimedPath::sample_evenly) and
/// [`waypoint_times`](TimedPath::waypoint_times) are in that absolute time.
///
/// # Errors
/// Those of [`time_path`] and [`PathOptions::validate`].
///
/// # Examples
/// Guarded start and end (Fig. 5.10): slow within 0.2 of path distance from either end.
/// ```
/// use prm_trajectory::{Limits, PathOptions, PathTiming, Zone, path_length, time_path_with};
/// let path = [[0.0], [2.0]];
/// let zones = Zone::guarded_ends(path_length(&path), 0.2, vec![Limits::new(0.1, 1.0)]);
/// let opts = PathOptions { timing: PathTiming::StopAtWaypoints, zones, ..Default::default() };
/// let timed = time_path_with(&path, &[Limits::new(1.0, 1.0)], &opts)?;
/// assert_eq!(timed.zone_times().len(), 2);
/// assert!(timed.zone_times()[0] >= 0.2 / 0.1);
/// // from another start time, sampled in absolute time
/// let later = PathOptions { t0: 100.0, ..opts };
/// let timed = time_path_with(&path, &[Limits::new(1.0, 1.0)], &later)?;
/// assert_eq!(timed.end_time(), 100.0 + timed.duration());
/// assert_eq!(timed.sample(timed.end_time()).position, vec![2.0]);
/// assert_eq!(timed.sample(timed.duration()).position, vec![0.0]); // before the start
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
pub fn time_path_with<W: AsRef<[f64]>>(
    waypoints: &[W],
    limits: &[Limits],
    options: &PathOptions,
) -> Result<TimedPath, TrajectoryError> {
    options.validate()?;
    let Some(first) = waypoints.first() else {
        return Err(TrajectoryError::TooFewPoints {
            found: 0,
            needed: 1,
        });
    };
    let dof = first.as_ref().len();
    if dof == 0 {
        return Err(TrajectoryError::DimensionMismatch {
            field: "waypoint 0",
            expected: 1,
            found: 0,
        });
    }
    for (i, w) in waypoints.iter().enumerate() {
        let w = w.as_ref();
        if w.len() != dof {
            return Err(TrajectoryError::DimensionMismatch {
                field: "waypoint",
                expected: dof,
                found: w.len(),
            });
        }
        if let Some((j, &value)) = w.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(TrajectoryError::NonFiniteWaypoint {
                waypoint: i,
                joint: j,
                value,
            });
        }
    }
    let length = path_length(waypoints);
    if !length.is_finite() {
        // waypoints too far apart for f64: the motion would jump straight to the end
        return Err(TrajectoryError::NonFinite {
            field: "the path length",
            value: length,
        });
    }
    let base = per_joint_limits(limits, dof)?;
    let zone_limits: Vec<Vec<Limits>> = options
        .zones
        .iter()
        .map(|z| per_joint_limits(&z.limits, dof))
        .collect::<Result<_, _>>()?;
    let tolerance = match options.timing {
        PathTiming::StopAtWaypoints => None,
        PathTiming::Blended { tolerance } => Some(tolerance),
    };
    let each = &options.waypoint_tolerances;
    if !each.is_empty() && each.len() != waypoints.len() {
        return Err(TrajectoryError::DimensionMismatch {
            field: "waypoint tolerances",
            expected: waypoints.len(),
            found: each.len(),
        });
    }
    Planner {
        dof,
        base,
        zones: &options.zones,
        zone_limits,
        tolerance,
        waypoint_tolerances: each,
        t0: options.t0,
    }
    .run(waypoints)
}

struct Node {
    p: Vec<f64>,
    s: f64,
    original: bool,
    /// The blend tolerance at this node (the smallest of its waypoints').
    tol: f64,
}

struct Segment {
    u: Vec<f64>,
    len: f64,
    limits: Vec<Limits>,
    vpath: f64,
    apath: f64,
    zones: Vec<usize>,
}

struct Planner<'a> {
    dof: usize,
    base: Vec<Limits>,
    zones: &'a [Zone],
    zone_limits: Vec<Vec<Limits>>,
    tolerance: Option<f64>,
    /// Per input waypoint (empty: the shared tolerance everywhere).
    waypoint_tolerances: &'a [f64],
    t0: f64,
}

/// Path speed and acceleration limits along the unit direction `u`.
fn path_limits(u: &[f64], limits: &[Limits]) -> (f64, f64) {
    let (mut v, mut a) = (f64::INFINITY, f64::INFINITY);
    for (x, l) in u.iter().zip(limits) {
        if *x != 0.0 {
            v = v.min(l.vmax / x.abs());
            a = a.min(l.amax / x.abs());
        }
    }
    (v, a)
}

/// Scalar phases over distance `r` from speed `w0` to `w1` (both `>= 0`, `<= vmax`), never
/// reversing, as fast as `a` and `vmax` allow.
fn segment_phases(r: f64, w0: f64, w1: f64, a: f64, vmax: f64) -> Vec<(f64, f64)> {
    if r <= 0.0 {
        return Vec::new();
    }
    // (each formula has a scaled form for when its squares or products overflow: a long
    // path under high limits used to lose its cruise and stop short of the goal)
    let mut direct = (w1 * w1 - w0 * w0).abs() / (2.0 * a);
    if !direct.is_finite() {
        direct = (w1 - w0).abs() / (2.0 * a) * (w1 + w0);
    }
    if r <= direct {
        // Only reachable through rounding: one ramp covering `r`. Its acceleration
        // (w1 - w0) / d is at least `a` here, and far above it where `r` and `w1 - w0` are
        // rounding noise (a segment the blends at both ends take up, leaving a sliver of
        // 1e-17 s): held to `a`, so the limit holds, and the ramp then misses w1 by at most
        // that noise
        let d = 2.0 * r / (w0 + w1);
        if !(d > 0.0 && d.is_finite()) {
            return Vec::new();
        }
        return vec![(d, ((w1 - w0) / d).max(-a).min(a))];
    }
    let mut vp = (0.5 * (2.0 * a * r + w0 * w0 + w1 * w1)).sqrt();
    if !vp.is_finite() {
        // sqrt(s² + (w0² + w1²) / 2) with s = sqrt(a r), scaled by the largest term
        let s = a.sqrt() * r.sqrt();
        let m = s.max(w0.abs()).max(w1.abs());
        let (s, x0, x1) = (s / m, w0 / m, w1 / m);
        vp = m * (s * s + 0.5 * (x0 * x0 + x1 * x1)).sqrt();
    }
    let mut tc = 0.0;
    if vp > vmax {
        vp = vmax;
        tc = crate::bang_bang::cruise_time(r, vmax, w0, w1, a);
    }
    vec![
        (((vp - w0) / a).max(0.0), a),
        (tc, 0.0),
        (((vp - w1) / a).max(0.0), -a),
    ]
}

impl Planner<'_> {
    fn run<W: AsRef<[f64]>>(&self, waypoints: &[W]) -> Result<TimedPath, TrajectoryError> {
        let dof = self.dof;
        // Skip repeated consecutive waypoints; remember which node each input maps to.
        let mut nodes: Vec<Node> = Vec::new();
        let mut map = Vec::with_capacity(waypoints.len());
        let shared = self.tolerance.unwrap_or(0.0);
        for (i, w) in waypoints.iter().enumerate() {
            let w = w.as_ref();
            let tol = self
                .waypoint_tolerances
                .get(i)
                .map_or(shared, |&t| t.min(shared));
            match nodes.last_mut() {
                Some(last) if dist(&last.p, w) == 0.0 => last.tol = last.tol.min(tol),
                _ => {
                    let s = nodes.last().map_or(0.0, |l| l.s + dist(&l.p, w));
                    nodes.push(Node {
                        p: w.to_vec(),
                        s,
                        original: true,
                        tol,
                    });
                }
            }
            map.push(nodes.len() - 1);
        }
        let length = nodes.last().map_or(0.0, |n| n.s);
        if nodes.len() == 1 {
            let joints = nodes[0]
                .p
                .iter()
                .map(|&q| Piecewise::held(q, self.t0))
                .collect();
            return Ok(TimedPath {
                trajectory: JointTrajectory::new(joints)?,
                waypoint_times: vec![self.t0; waypoints.len()],
                max_deviation: 0.0,
                length,
                zone_times: vec![0.0; self.zones.len()],
                free_time: 0.0,
            });
        }
        // Insert zone boundaries as (collinear) nodes.
        let mut cuts: Vec<f64> = self
            .zones
            .iter()
            .flat_map(|z| [z.start, z.end])
            .filter(|&c| c > 0.0 && c < length)
            .collect();
        cuts.sort_by(f64::total_cmp);
        let mut with_cuts: Vec<Node> = Vec::with_capacity(nodes.len() + cuts.len());
        let mut ci = 0;
        let eps = 1e-12 * length;
        for (i, n) in nodes.iter().enumerate() {
            if i > 0 {
                let prev = &nodes[i - 1];
                while ci < cuts.len() && cuts[ci] < n.s - eps {
                    let c = cuts[ci];
                    ci += 1;
                    if c <= prev.s + eps {
                        continue;
                    }
                    let f = (c - prev.s) / (n.s - prev.s);
                    let p = prev
                        .p
                        .iter()
                        .zip(&n.p)
                        .map(|(a, b)| a + f * (b - a))
                        .collect();
                    with_cuts.push(Node {
                        p,
                        s: c,
                        original: false,
                        tol: 0.0,
                    });
                }
                while ci < cuts.len() && cuts[ci] <= n.s + eps {
                    ci += 1;
                }
            }
            with_cuts.push(Node {
                p: n.p.clone(),
                s: n.s,
                original: true,
                tol: n.tol,
            });
        }
        let nodes = with_cuts;
        let m = nodes.len() - 1; // segments
        let segs: Vec<Segment> = (0..m)
            .map(|i| {
                let (a, b) = (&nodes[i], &nodes[i + 1]);
                let len = dist(&a.p, &b.p);
                let u: Vec<f64> = a.p.iter().zip(&b.p).map(|(x, y)| (y - x) / len).collect();
                let mid = 0.5 * (a.s + b.s);
                let mut limits = self.base.clone();
                let mut zones = Vec::new();
                for (zi, z) in self.zones.iter().enumerate() {
                    if mid >= z.start && mid <= z.end {
                        zones.push(zi);
                        for (l, zl) in limits.iter_mut().zip(&self.zone_limits[zi]) {
                            *l = l.min(zl);
                        }
                    }
                }
                let (vpath, apath) = path_limits(&u, &limits);
                Segment {
                    u,
                    len,
                    limits,
                    vpath,
                    apath,
                    zones,
                }
            })
            .collect();
        // Corner data: beta (blend time per unit speed), cap on x = w².
        let mut beta = vec![0.0; m + 1];
        let mut x = vec![0.0; m + 1];
        let mut dev_coef = vec![0.0; m + 1];
        for k in 1..m {
            let (a, b) = (&segs[k - 1], &segs[k]);
            let bl: Vec<Limits> = a
                .limits
                .iter()
                .zip(&b.limits)
                .map(|(p, q)| p.min(q))
                .collect();
            let du: Vec<f64> = a.u.iter().zip(&b.u).map(|(p, q)| q - p).collect();
            let du_norm = du.iter().map(|v| v * v).sum::<f64>().sqrt();
            let bk = du
                .iter()
                .zip(&bl)
                .map(|(d, l)| d.abs() / l.amax)
                .fold(0.0, f64::max);
            let (va, _) = path_limits(&a.u, &bl);
            let (vb, _) = path_limits(&b.u, &bl);
            let mut cap = va.min(vb);
            cap = if cap.is_finite() { cap * cap } else { 0.0 };
            // Inserted zone boundaries are collinear by construction: no blend needed.
            let bk = if nodes[k].original { bk } else { 0.0 };
            let stop_here = self.tolerance.is_none() && nodes[k].original;
            if stop_here {
                cap = 0.0;
            } else if bk > 0.0 {
                let tol = nodes[k].tol;
                cap = cap.min(8.0 * tol / (du_norm * bk));
                cap = cap.min(a.len.min(b.len) / bk);
            }
            beta[k] = bk;
            dev_coef[k] = du_norm * bk / 8.0;
            x[k] = cap.max(0.0);
        }
        // Forward and backward passes until the corner speeds settle.
        for _ in 0..100 {
            let mut changed = false;
            for i in 0..m {
                let ai = segs[i].apath;
                let bound = (x[i] * (1.0 - ai * beta[i]) + 2.0 * ai * segs[i].len)
                    / (1.0 + ai * beta[i + 1]);
                if x[i + 1] > bound {
                    x[i + 1] = bound.max(0.0);
                    changed = true;
                }
            }
            for i in (0..m).rev() {
                let ai = segs[i].apath;
                let bound = (x[i + 1] * (1.0 - ai * beta[i + 1]) + 2.0 * ai * segs[i].len)
                    / (1.0 + ai * beta[i]);
                if x[i] > bound {
                    x[i] = bound.max(0.0);
                    changed = true;
                }
            }
            x[0] = 0.0;
            x[m] = 0.0;
            if !changed {
                break;
            }
        }
        // Guarantee every segment constraint by a final uniform scaling.
        let mut lambda: f64 = 1.0;
        for i in 0..m {
            let lhs = x[i] * beta[i] / 2.0
                + x[i + 1] * beta[i + 1] / 2.0
                + (x[i + 1] - x[i]).abs() / (2.0 * segs[i].apath);
            if lhs > segs[i].len {
                lambda = lambda.min(segs[i].len / lhs);
            }
        }
        if lambda < 1.0 {
            for v in &mut x {
                *v *= lambda * (1.0 - 1e-12);
            }
        }
        // Emit phases.
        let mut pieces: Vec<Vec<(f64, Vec<f64>)>> = vec![Vec::new(); dof];
        let mut node_time = vec![0.0; m + 1];
        let mut zone_times = vec![0.0; self.zones.len()];
        let mut free_time = 0.0;
        let mut t = self.t0;
        let mut max_dev: f64 = 0.0;
        fn account(seg: &Segment, d: f64, zone_times: &mut [f64], free: &mut f64) {
            if seg.zones.is_empty() {
                *free += d;
            }
            for &z in &seg.zones {
                zone_times[z] += d;
            }
        }
        for k in 0..=m {
            let w = x[k].sqrt();
            if k > 0 && k < m && w > 0.0 && beta[k] > 0.0 {
                let tau = w * beta[k];
                let (a, b) = (&segs[k - 1], &segs[k]);
                for (j, pj) in pieces.iter_mut().enumerate() {
                    let start = nodes[k].p[j] - a.u[j] * w * tau / 2.0;
                    let acc = (b.u[j] - a.u[j]) / beta[k];
                    pj.push((tau, vec![start, w * a.u[j], 0.5 * acc]));
                }
                node_time[k] = t + tau / 2.0;
                account(a, tau / 2.0, &mut zone_times, &mut free_time);
                account(b, tau / 2.0, &mut zone_times, &mut free_time);
                t += tau;
                max_dev = max_dev.max(x[k] * dev_coef[k]);
            } else {
                node_time[k] = t;
            }
            if k == m {
                break;
            }
            let seg = &segs[k];
            let off0 = if k > 0 { x[k] * beta[k] / 2.0 } else { 0.0 };
            let off1 = if k + 1 < m {
                x[k + 1] * beta[k + 1] / 2.0
            } else {
                0.0
            };
            let r = seg.len - off0 - off1;
            let (mut sigma, mut nu) = (off0, w);
            for (d, acc) in segment_phases(r, w, x[k + 1].sqrt(), seg.apath, seg.vpath) {
                if d <= 0.0 {
                    continue;
                }
                for (j, pj) in pieces.iter_mut().enumerate() {
                    let uj = seg.u[j];
                    pj.push((d, vec![nodes[k].p[j] + uj * sigma, uj * nu, 0.5 * uj * acc]));
                }
                sigma += nu * d + 0.5 * acc * d * d;
                nu += acc * d;
                t += d;
                account(seg, d, &mut zone_times, &mut free_time);
            }
        }
        let last = &nodes[m].p;
        let mut joints: Vec<Piecewise> = Vec::with_capacity(dof);
        for (j, p) in pieces.into_iter().enumerate() {
            let q_scale = nodes.iter().fold(0.0f64, |m, n| m.max(n.p[j].abs()));
            // a segment whose phases all underflowed to no time (an acceleration limit so
            // small that its products with the lengths vanish) emits nothing: the motion
            // would start elsewhere than at the first waypoint, a jump refused here
            let first = nodes[0].p[j];
            let starts_at = p.first().map_or(last[j], |(_, c)| c[0]);
            let jump = (starts_at - first).abs();
            if jump.is_nan() || jump > 1e-9 * q_scale.max(1.0) {
                return Err(TrajectoryError::Discontinuity {
                    time: self.t0,
                    position_jump: jump,
                    velocity_jump: 0.0,
                }
                .for_joint(j));
            }
            if p.is_empty() {
                joints.push(Piecewise::held(last[j], self.t0));
                continue;
            }
            let law = Piecewise::from_pieces(self.t0, p);
            // values too far apart in magnitude (a huge path under tiny limits): refused,
            // not a motion that jumps or never arrives
            let v_scale = law.pieces().iter().fold(0.0f64, |m, p| {
                m.max(p.coefficients.get(1).map_or(0.0, |v| v.abs()))
            });
            crate::error::sound(&law, (last[j], 0.0), (q_scale, v_scale))
                .map_err(|e| e.for_joint(j))?;
            // at rest exactly at the last waypoint, not at the rounded end of a blend
            let tf = law.end_time();
            joints.push(law.ending_at(tf, last[j], 0.0, None));
        }
        // Original waypoint k of the deduplicated list -> node index.
        let original_nodes: Vec<usize> = (0..=m).filter(|&i| nodes[i].original).collect();
        let waypoint_times = map
            .iter()
            .map(|&k| node_time[original_nodes.get(k).copied().unwrap_or(m)])
            .collect();
        Ok(TimedPath {
            trajectory: JointTrajectory::new(joints)?,
            waypoint_times,
            max_deviation: max_dev,
            length,
            zone_times,
            free_time,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Profile;

    fn check_limits(tp: &TimedPath, limits: &[Limits]) {
        for (e, l) in tp.trajectory().extrema().iter().zip(limits.iter().cycle()) {
            assert!(e.velocity.abs_max() <= l.vmax * (1.0 + 1e-9), "{e:?} {l:?}");
            assert!(
                e.acceleration.abs_max() <= l.amax * (1.0 + 1e-9),
                "{e:?} {l:?}"
            );
        }
    }

    #[test]
    fn single_segment_matches_trapezoid() {
        let tp = time_path(
            &[[0.0], [40.0]],
            &[Limits::new(60.0, 160.0)],
            PathTiming::StopAtWaypoints,
        )
        .unwrap();
        let b = crate::BangBang::new(0.0, 40.0, 0.0, &Limits::new(60.0, 160.0)).unwrap();
        assert!((tp.duration() - b.duration()).abs() < 1e-12);
    }

    #[test]
    fn corner_blend_is_faster_and_within_tolerance() {
        let path = vec![
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![1.0, 1.0],
            vec![0.0, 1.0],
        ];
        let lim = [Limits::new(1.0, 2.0), Limits::new(0.5, 1.0)];
        let stop = time_path(&path, &lim, PathTiming::StopAtWaypoints).unwrap();
        let blend = time_path(&path, &lim, PathTiming::Blended { tolerance: 0.1 }).unwrap();
        check_limits(&stop, &lim);
        check_limits(&blend, &lim);
        assert!(blend.duration() < stop.duration());
        assert!(blend.max_deviation() <= 0.1 * (1.0 + 1e-12));
        let end = blend.sample(blend.duration());
        assert!((end.position[0]).abs() < 1e-12 && (end.position[1] - 1.0).abs() < 1e-12);
        assert_eq!(stop.waypoint_times().len(), 4);
        let p = stop.sample(stop.waypoint_times()[1]);
        assert!((p.position[0] - 1.0).abs() < 1e-12 && p.velocity[0].abs() < 1e-12);
    }

    /// Waypoints too far apart for f64 are refused (the motion used to jump to the last
    /// waypoint at t = 0 with "duration 0 s"); large but representable distances work.
    #[test]
    fn extreme_paths() {
        let l = [Limits::new(1.0, 1.0)];
        let e = time_path(&[[0.0], [1e308], [-1e308]], &l, PathTiming::StopAtWaypoints);
        assert!(matches!(e, Err(TrajectoryError::NonFinite { .. })), "{e:?}");
        // a finite length whose final ramp of 1 s is below the resolution of t = 1e308: the
        // velocity drops from 1 to 0 between two representable times, 2e292 s apart, which
        // is far within the acceleration limit; the motion arrives at rest
        let t = time_path(&[[0.0, 0.0], [1e308, 1.0]], &l, PathTiming::StopAtWaypoints).unwrap();
        let end = t.sample(t.duration());
        assert_eq!(
            (end.position, end.velocity),
            (vec![1e308, 1.0], vec![0.0, 0.0])
        );
        let before = t.sample(t.duration().next_down());
        assert!(before.velocity[0] <= 1.0);
        // the same with a ramp of 1e-12 s at the end of a motion of 1e6 s (limits 1e-6, 1e6)
        let fine = [Limits::new(1e-6, 1e6)];
        let t = time_path(&[[0.0], [1.0]], &fine, PathTiming::StopAtWaypoints).unwrap();
        assert!((t.duration() - 1e6).abs() <= 1e-3, "{}", t.duration());
        let end = t.sample(t.duration());
        assert_eq!((end.position, end.velocity), (vec![1.0], vec![0.0]));
        let tick = t.duration() - t.duration().next_down();
        let before = t.sample(t.duration().next_down());
        assert!(
            before.velocity[0] / tick <= 1e6,
            "{}",
            before.velocity[0] / tick
        );
        // squares overflow (1e200² = inf) but the distance does not
        assert!((dist(&[0.0, 0.0], &[3e200, 4e200]) / 5e200 - 1.0).abs() < 1e-15);
        assert!((dist(&[0.0, 0.0], &[3e-200, 4e-200]) / 5e-200 - 1.0).abs() < 1e-15);
        assert_eq!(dist(&[0.0, 1.0], &[3.0, 5.0]), 5.0);
        let big = [Limits::new(1e190, 1e185)];
        let t = time_path(&[[0.0], [1e200]], &big, PathTiming::StopAtWaypoints).unwrap();
        assert!(t.duration().is_finite() && t.duration() > 0.0);
        assert_eq!(t.sample(0.0).position, vec![0.0]);
        assert_eq!(t.sample(t.duration()).position, vec![1e200]);
        // an acceleration limit whose products with the lengths underflow: every phase
        // vanishes, which must not give a motion of no time that starts at the goal
        let tiny = [Limits::new(1.0, 1.0), Limits::new(1.0, 5e-324)];
        for timing in [
            PathTiming::StopAtWaypoints,
            PathTiming::Blended { tolerance: 0.1 },
        ] {
            for w in [
                vec![vec![0.0, 0.0], vec![1e-6, 1e-6]],
                vec![vec![0.0, 0.0], vec![1e-6, 1e-6], vec![2e-6, 0.0]],
            ] {
                match time_path(&w, &tiny, timing) {
                    Ok(t) => {
                        assert_eq!(t.sample(0.0).position, w[0], "{w:?}");
                        assert_eq!(t.sample(t.duration()).position, *w.last().unwrap());
                        assert!(t.duration() > 0.0);
                    }
                    Err(e) => assert!(
                        matches!(
                            e.root(),
                            TrajectoryError::Discontinuity { .. }
                                | TrajectoryError::Precision { .. }
                        ),
                        "{w:?}: {e}"
                    ),
                }
            }
        }
    }

    /// The motion ends exactly at the last waypoint.
    #[test]
    fn ends_exactly_at_the_last_waypoint() {
        let path = [[0.1, 0.2], [0.7, -0.1], [0.3, 0.3]];
        for timing in [
            PathTiming::StopAtWaypoints,
            PathTiming::Blended { tolerance: 0.01 },
        ] {
            let t = time_path(&path, &[Limits::new(1.0, 3.0)], timing).unwrap();
            let e = t.sample(t.duration());
            assert_eq!((e.position, e.velocity), (vec![0.3, 0.3], vec![0.0, 0.0]));
        }
    }

    /// A segment that the blends at its ends take up leaves a sliver of rounding (1e-17 s)
    /// whose ramp used to accelerate at 4.74 under a limit of 4.03 (found by the path
    /// property test): held to the limit.
    #[test]
    fn slivers_between_blends_keep_the_limit() {
        let path = [
            [0.0],
            [-0.48682255298724125],
            [-0.4432567342883767],
            [-0.6500030302787426],
        ];
        let l = [Limits::new(0.5, 4.027449720843529)];
        let tp = time_path(
            &path,
            &l,
            PathTiming::Blended {
                tolerance: 0.10959839762696158,
            },
        )
        .unwrap();
        let e = &tp.trajectory().extrema()[0];
        assert!(e.acceleration.abs_max() <= l[0].amax, "{e:?}");
        assert!(e.velocity.abs_max() <= l[0].vmax, "{e:?}");
        let end = tp.sample(tp.end_time());
        assert_eq!(
            (end.position[0], end.velocity[0]),
            (-0.6500030302787426, 0.0)
        );
    }

    /// A timed path is sampled in absolute time: from a start time other than 0 its end is
    /// `sample(end_time())`, and `sample(duration())` is the start state.
    #[test]
    fn sampled_in_absolute_time() {
        let path = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]];
        let limits = [Limits::new(1.0, 2.0)];
        for timing in [
            PathTiming::StopAtWaypoints,
            PathTiming::Blended { tolerance: 0.05 },
        ] {
            let opts = PathOptions {
                t0: 50.0,
                ..PathOptions::with_timing(timing)
            };
            let timed = time_path_with(&path, &limits, &opts).unwrap();
            let from_zero = time_path(&path, &limits, timing).unwrap();
            assert_eq!(timed.start_time(), 50.0);
            assert_eq!(timed.end_time(), 50.0 + timed.duration());
            assert!((timed.duration() - from_zero.duration()).abs() < 1e-12);
            assert_eq!(timed.sample(timed.end_time()).position, vec![2.0, 0.0]);
            assert_eq!(timed.sample(timed.duration()).position, vec![0.0, 0.0]);
            assert_eq!(timed.waypoint_times()[0], 50.0);
            assert_eq!(from_zero.end_time(), from_zero.duration());
        }
    }

    #[test]
    fn degenerate_paths() {
        let one = time_path(
            &[[1.0, 2.0]],
            &[Limits::new(1.0, 1.0)],
            PathTiming::StopAtWaypoints,
        )
        .unwrap();
        assert_eq!(one.duration(), 0.0);
        let dup = time_path(
            &[[0.0], [0.0], [1.0], [1.0]],
            &[Limits::new(1.0, 1.0)],
            PathTiming::Blended { tolerance: 0.1 },
        )
        .unwrap();
        assert!((dup.duration() - 2.0).abs() < 1e-12);
        assert!(
            time_path::<Vec<f64>>(&[], &[Limits::new(1.0, 1.0)], PathTiming::StopAtWaypoints)
                .is_err()
        );
        assert!(
            time_path(
                &[[0.0], [f64::NAN]],
                &[Limits::new(1.0, 1.0)],
                PathTiming::StopAtWaypoints
            )
            .is_err()
        );
    }

    #[test]
    fn guard_zones_slow_down() {
        let path = [[0.0], [10.0]];
        let zones = Zone::guarded_ends(10.0, 1.0, vec![Limits::new(0.5, 0.5)]);
        let opts = PathOptions {
            timing: PathTiming::StopAtWaypoints,
            zones,
            t0: 0.0,
            waypoint_tolerances: Vec::new(),
        };
        let tp = time_path_with(&path, &[Limits::new(2.0, 1.0)], &opts).unwrap();
        assert!(tp.zone_times()[0] > 0.0 && tp.zone_times()[1] > 0.0 && tp.free_time() > 0.0);
        let total = tp.zone_times()[0] + tp.zone_times()[1] + tp.free_time();
        assert!((total - tp.duration()).abs() < 1e-9);
        let j = tp.trajectory().joint(0).unwrap();
        let mut t = 0.0;
        while t <= tp.duration() {
            let s = j.sample(t);
            if s.position <= 1.0 || s.position >= 9.0 {
                assert!(s.velocity.abs() <= 0.5 * (1.0 + 1e-9));
            }
            t += 1e-3;
        }
    }

    /// A tolerance per waypoint caps its blend alone: equal to the shared one it changes
    /// nothing; 0 at a corner stops there, on the waypoint; above the shared one the shared one
    /// holds; a list of the wrong length or a bad value is refused.
    #[test]
    fn waypoint_tolerances_cap_their_blends() {
        let path = vec![
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![1.0, 1.0],
            vec![2.0, 1.0],
            vec![2.0, 2.0],
        ];
        let limits = [Limits::new(1.0, 2.0)];
        let shared = PathTiming::Blended { tolerance: 0.1 };
        let plain = time_path(&path, &limits, shared).unwrap();
        let with = |each: Vec<f64>| {
            time_path_with(
                &path,
                &limits,
                &PathOptions {
                    waypoint_tolerances: each,
                    ..PathOptions::with_timing(shared)
                },
            )
        };
        assert_eq!(with(vec![0.1; 5]).unwrap(), plain);
        assert_eq!(with(vec![5.0; 5]).unwrap(), plain);
        // the corner at waypoint 2 with no blend: stopped on it, the others still blended
        let one = with(vec![0.1, 0.1, 0.0, 0.1, 0.1]).unwrap();
        let at = one.waypoint_times()[2];
        let state = one.sample(at);
        for (j, q) in path[2].iter().enumerate() {
            assert!((state.position[j] - q).abs() < 1e-12, "{state:?}");
            assert!(state.velocity[j].abs() < 1e-12, "{state:?}");
        }
        let other = plain.sample(plain.waypoint_times()[1]);
        assert!(other.velocity.iter().any(|v| v.abs() > 1e-3));
        let kept = one.sample(one.waypoint_times()[3]);
        assert!(kept.velocity.iter().any(|v| v.abs() > 1e-3), "{kept:?}");
        assert!(one.duration() > plain.duration());
        assert!(one.max_deviation() <= 0.1 * (1.0 + 1e-9));
        // a smaller cap gives a blend that stays nearer the corner
        let half = with(vec![0.1, 0.05, 0.1, 0.1, 0.1]).unwrap();
        let corner = |t: &TimedPath| {
            let q = t.sample(t.waypoint_times()[1]).position;
            ((q[0] - 1.0).powi(2) + q[1].powi(2)).sqrt()
        };
        assert!(corner(&half) < corner(&plain) && corner(&half) <= 0.05 * (1.0 + 1e-9));
        assert!(matches!(
            with(vec![0.1; 4]),
            Err(TrajectoryError::DimensionMismatch {
                field: "waypoint tolerances",
                expected: 5,
                found: 4
            })
        ));
        assert!(matches!(
            with(vec![0.1, -1.0, 0.1, 0.1, 0.1]),
            Err(TrajectoryError::Negative {
                field: "waypoint tolerance",
                ..
            })
        ));
        assert!(matches!(
            with(vec![0.1, f64::NAN, 0.1, 0.1, 0.1]),
            Err(TrajectoryError::NonFinite {
                field: "waypoint tolerance",
                ..
            })
        ));
        // stopping at waypoints ignores them
        let stop = PathOptions {
            waypoint_tolerances: vec![0.3; 5],
            ..PathOptions::with_timing(PathTiming::StopAtWaypoints)
        };
        assert_eq!(
            time_path_with(&path, &limits, &stop).unwrap(),
            time_path(&path, &limits, PathTiming::StopAtWaypoints).unwrap()
        );
    }
}
