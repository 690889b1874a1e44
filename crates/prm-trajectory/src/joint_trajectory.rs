//! [`JointTrajectory`]: one profile per joint, all starting and finishing together.

use crate::bang_bang::{self, BangBang};
use crate::error::{TrajectoryError, finite, positive};
use crate::piecewise::Piecewise;
use crate::profile::{Extrema, JointState, Limits, Profile};

/// How the joints of a multi-joint minimum-time motion are made to finish together.
///
/// The duration is always set by the slowest joint under its own limits; the choice is how
/// the faster joints are slowed down. No joint ever exceeds its limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Synchronization {
    /// Every joint uses the same blend-time fractions (one normalised profile scaled per
    /// joint), so the motion is a straight line in joint space and the robot stays on the
    /// collision-checked segment. The duration is the minimum time of that straight-line
    /// motion: the slowest joint's own minimum time whenever its fractions are feasible for
    /// all joints (the usual case), longer only when another joint would otherwise exceed a
    /// limit. Needs start and goal velocities parallel to the motion (e.g. zero), and no
    /// joint starting above its velocity limit unless it is the most constrained one
    /// ([`TrajectoryError::StartAboveLimit`]); otherwise falls back to
    /// [`Synchronization::Time`], which [`JointTrajectory::minimum_time_synchronized`]
    /// reports.
    #[default]
    Phase,
    /// Each joint keeps its own full acceleration in the ramps and lowers its cruise
    /// velocity so that all finish together; the path in joint space is generally curved.
    Time,
    /// No synchronisation: every joint moves in its own minimum time and then holds (so a
    /// joint that arrives before the slowest needs goal velocity 0:
    /// [`TrajectoryError::ArrivesMoving`] otherwise).
    None,
}

/// The most rows [`JointTrajectory::sample_every`], [`JointTrajectory::sample_evenly`] and
/// [`JointTrajectory::times_evenly`] return (ten million: about 0.5 GB of samples for a
/// seven-joint arm).
pub const MAX_SAMPLES: usize = 10_000_000;

/// One [`Piecewise`] profile per joint over a common time interval.
///
/// # Examples
/// A synchronised 2-joint minimum-time motion:
/// ```
/// use prm_trajectory::{JointTrajectory, Limits, Synchronization};
/// let limits = [Limits::new(1.0, 2.0), Limits::new(1.0, 2.0)];
/// let traj = JointTrajectory::minimum_time(&[0.0, 0.0], &[1.0, 0.25], &limits, Synchronization::Phase)?;
/// let s = traj.sample(0.5 * traj.duration());
/// assert!((s.position[0] - 0.5).abs() < 1e-12 && (s.position[1] - 0.125).abs() < 1e-12);
/// assert_eq!(traj.sample_evenly(11)?.len(), 11);
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawJointTrajectory"))]
pub struct JointTrajectory {
    joints: Vec<Piecewise>,
    t0: f64,
    tf: f64,
}

/// A [`JointTrajectory`] as stored, checked when read (serde): rebuilt by
/// [`JointTrajectory::new`] from its joints, whose interval must be the stored one.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawJointTrajectory {
    joints: Vec<Piecewise>,
    t0: f64,
    tf: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<RawJointTrajectory> for JointTrajectory {
    type Error = String;

    fn try_from(raw: RawJointTrajectory) -> Result<Self, String> {
        let (t0, tf) = span(&raw.joints).map_err(|e| e.to_string())?;
        // (the joints' own ends may differ from the interval by rounding: a held joint's
        // last piece ends at its start plus its duration)
        use crate::piecewise::same_time;
        if !(same_time(t0, raw.t0) && same_time(tf, raw.tf)) {
            return Err(format!(
                "the joints span [{t0}, {tf}], not the stored [{}, {}]",
                raw.t0, raw.tf
            ));
        }
        // as stored: a trajectory read back equals the one written
        Ok(JointTrajectory {
            joints: raw.joints,
            t0: raw.t0,
            tf: raw.tf,
        })
    }
}

/// A synchronised minimum-time motion and how its joints were actually synchronised
/// (returned by [`JointTrajectory::minimum_time_synchronized`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SynchronizedMotion {
    /// The motion.
    pub trajectory: JointTrajectory,
    /// The synchronisation used: the one requested, or [`Synchronization::Time`] when
    /// [`Synchronization::Phase`] was requested but is impossible.
    pub synchronization: Synchronization,
    /// Why the requested synchronisation was not used (`None` when it was), for example
    /// [`TrajectoryError::NotPhaseSynchronizable`].
    pub fallback: Option<TrajectoryError>,
}

/// `limits` broadcast to `dof` joints (one value for all, or one per joint), validated.
pub(crate) fn per_joint_limits(
    limits: &[Limits],
    dof: usize,
) -> Result<Vec<Limits>, TrajectoryError> {
    let out = match limits.len() {
        1 => vec![limits[0]; dof],
        n if n == dof => limits.to_vec(),
        n => {
            return Err(TrajectoryError::DimensionMismatch {
                field: "limits",
                expected: dof,
                found: n,
            });
        }
    };
    for (j, l) in out.iter().enumerate() {
        l.validate().map_err(|e| e.for_joint(j))?;
    }
    Ok(out)
}

fn same_len(field: &'static str, v: &[f64], dof: usize) -> Result<(), TrajectoryError> {
    if v.len() == dof {
        Ok(())
    } else {
        Err(TrajectoryError::DimensionMismatch {
            field,
            expected: dof,
            found: v.len(),
        })
    }
}

impl JointTrajectory {
    /// Bundles one profile per joint. The trajectory starts at the earliest start and ends at
    /// the latest end; joints that finish earlier hold their final state.
    ///
    /// # Errors
    /// [`TrajectoryError::TooFewPoints`] when `joints` is empty,
    /// [`TrajectoryError::NonFinite`] (wrapped in [`TrajectoryError::Joint`]) for a law whose
    /// start or end time, piece times or coefficients are not finite, and
    /// [`TrajectoryError::DurationOverflow`] when the span from the earliest start to the
    /// latest end overflows.
    pub fn new(joints: Vec<Piecewise>) -> Result<Self, TrajectoryError> {
        let (t0, tf) = span(&joints)?;
        let joints = joints.into_iter().map(|p| p.extended_to(tf)).collect();
        Ok(JointTrajectory { joints, t0, tf })
    }

    /// Bundles profiles of any kind ([`Cubic`](crate::Cubic), [`Lspb`](crate::Lspb), …).
    ///
    /// # Errors
    /// As [`JointTrajectory::new`].
    pub fn from_profiles<P: Into<Piecewise>>(
        profiles: impl IntoIterator<Item = P>,
    ) -> Result<Self, TrajectoryError> {
        JointTrajectory::new(profiles.into_iter().map(Into::into).collect())
    }

    /// The synchronised minimum-time motion from rest at `start` to rest at `goal`, from
    /// `t = 0`.
    ///
    /// `limits` holds one entry per joint, or one entry for all joints.
    ///
    /// # Errors
    /// [`TrajectoryError::DimensionMismatch`] for lists of different lengths,
    /// [`TrajectoryError::NonFinite`] and limit errors wrapped in [`TrajectoryError::Joint`].
    pub fn minimum_time(
        start: &[f64],
        goal: &[f64],
        limits: &[Limits],
        sync: Synchronization,
    ) -> Result<Self, TrajectoryError> {
        let zeros = vec![0.0; start.len()];
        JointTrajectory::minimum_time_between(start, &zeros, goal, &zeros, limits, sync, 0.0)
    }

    /// The synchronised minimum-time motion from `(start, start_velocity)` to
    /// `(goal, goal_velocity)`, beginning at `t0`.
    ///
    /// Each joint's minimum time is computed under its own limits
    /// ([`BangBang::with_velocities`]); the slowest sets the duration and the others are
    /// re-timed according to `sync`. With time synchronisation and non-zero end velocities,
    /// a joint may be unable to make some durations above its minimum time (it would have
    /// to cover more, or less, than its move while arriving at its velocity): the duration
    /// is then the least one every joint can make.
    ///
    /// # Errors
    /// As [`JointTrajectory::minimum_time`], plus [`TrajectoryError::VelocityAboveLimit`] (for
    /// a goal velocity above a joint's `vmax`) and [`TrajectoryError::DurationUnreachable`]
    /// when no common duration is found (rounding, with values far apart in magnitude).
    ///
    /// # Complexity
    /// O(dof) closed forms, plus 200-step bisections per joint for time synchronisation.
    pub fn minimum_time_between(
        start: &[f64],
        start_velocity: &[f64],
        goal: &[f64],
        goal_velocity: &[f64],
        limits: &[Limits],
        sync: Synchronization,
        t0: f64,
    ) -> Result<Self, TrajectoryError> {
        JointTrajectory::minimum_time_synchronized(
            start,
            start_velocity,
            goal,
            goal_velocity,
            limits,
            sync,
            t0,
        )
        .map(|m| m.trajectory)
    }

    /// As [`JointTrajectory::minimum_time_between`], also saying how the joints were
    /// synchronised: [`Synchronization::Phase`] falls back to [`Synchronization::Time`] when
    /// the start or goal velocities are not proportional to the displacement (a straight line
    /// in joint space is then impossible), and the result says so and why.
    ///
    /// # Errors
    /// As [`JointTrajectory::minimum_time_between`].
    ///
    /// # Examples
    /// ```
    /// use prm_trajectory::{JointTrajectory, Limits, Synchronization, TrajectoryError};
    /// let l = [Limits::new(60.0, 160.0), Limits::new(50.0, 100.0)];
    /// let m = JointTrajectory::minimum_time_synchronized(
    ///     &[0.0, 10.0], &[10.0, -5.0], &[40.0, -20.0], &[0.0, 0.0], &l, Synchronization::Phase, 0.0,
    /// )?;
    /// assert_eq!(m.synchronization, Synchronization::Time);
    /// assert_eq!(
    ///     m.fallback,
    ///     Some(TrajectoryError::NotPhaseSynchronizable { field: "start velocity" })
    /// );
    /// # Ok::<(), TrajectoryError>(())
    /// ```
    pub fn minimum_time_synchronized(
        start: &[f64],
        start_velocity: &[f64],
        goal: &[f64],
        goal_velocity: &[f64],
        limits: &[Limits],
        sync: Synchronization,
        t0: f64,
    ) -> Result<SynchronizedMotion, TrajectoryError> {
        let dof = start.len();
        if dof == 0 {
            return Err(TrajectoryError::TooFewPoints {
                found: 0,
                needed: 1,
            });
        }
        same_len("goal", goal, dof)?;
        same_len("start velocity", start_velocity, dof)?;
        same_len("goal velocity", goal_velocity, dof)?;
        finite("t0", t0)?;
        let limits = per_joint_limits(limits, dof)?;
        let mut fastest = Vec::with_capacity(dof);
        for j in 0..dof {
            let b = BangBang::with_velocities(
                start[j],
                start_velocity[j],
                goal[j],
                goal_velocity[j],
                t0,
                &limits[j],
            )
            .map_err(|e| e.for_joint(j))?;
            fastest.push(b);
        }
        let duration = fastest.iter().map(|b| b.duration()).fold(0.0, f64::max);
        let done = |trajectory, synchronization, fallback| SynchronizedMotion {
            trajectory,
            synchronization,
            fallback,
        };
        let mut fallback = None;
        match sync {
            Synchronization::None => {
                // a joint that arrives early holds at its goal: only at rest
                // (arrivals within rounding of the last are ties: the law is stretched to
                // the end, as `extended_to` does, not held)
                let tie = 1e-9 * (1.0 + duration.abs());
                for (j, b) in fastest.iter().enumerate() {
                    if b.duration() < duration - tie && goal_velocity[j] != 0.0 {
                        return Err(TrajectoryError::ArrivesMoving {
                            arrival: t0 + b.duration(),
                            velocity: goal_velocity[j],
                            end: t0 + duration,
                        }
                        .for_joint(j));
                    }
                }
                let t = JointTrajectory::new(fastest.into_iter().map(Piecewise::from).collect())?;
                return Ok(done(t, sync, None));
            }
            Synchronization::Phase => {
                match phase_synchronised(start, start_velocity, goal, goal_velocity, &limits, t0) {
                    Ok(t) => return Ok(done(t, sync, None)),
                    Err(e) => fallback = Some(e),
                }
            }
            Synchronization::Time => {}
        }
        let t = time_synchronised(
            start,
            start_velocity,
            goal,
            goal_velocity,
            &limits,
            t0,
            fastest,
            duration,
        )?;
        Ok(done(t, Synchronization::Time, fallback))
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Start time.
    pub fn start_time(&self) -> f64 {
        self.t0
    }

    /// End time.
    pub fn end_time(&self) -> f64 {
        self.tf
    }

    /// Duration: the longest joint's, in time relative to the start (the same for any
    /// `t0`, not `tf - t0` with both rounded).
    pub fn duration(&self) -> f64 {
        self.joints
            .iter()
            .map(|p| (p.start_time() - self.t0) + p.duration())
            .fold(0.0, f64::max)
    }

    /// The profile of every joint.
    pub fn joints(&self) -> &[Piecewise] {
        &self.joints
    }

    /// The profile of joint `j`, if it exists.
    pub fn joint(&self, j: usize) -> Option<&Piecewise> {
        self.joints.get(j)
    }

    /// The state of all joints at `t` (held outside `[t0, tf]`; NaN for a NaN `t`).
    pub fn sample(&self, t: f64) -> JointState {
        let n = self.joints.len();
        let mut s = JointState {
            position: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            acceleration: Vec::with_capacity(n),
            jerk: Vec::with_capacity(n),
        };
        for p in &self.joints {
            let x = p.sample(t);
            s.position.push(x.position);
            s.velocity.push(x.velocity);
            s.acceleration.push(x.acceleration);
            s.jerk.push(x.jerk);
        }
        s
    }

    /// The `n` times evenly spaced from `t0` to `tf`, both included (one time when the
    /// duration is zero or `n == 1`, none when `n == 0`).
    ///
    /// # Errors
    /// [`TrajectoryError::TooManyRows`] when `n` is more than [`MAX_SAMPLES`] (as
    /// [`JointTrajectory::sample_every`] refuses more rows than that).
    pub fn times_evenly(&self, n: usize) -> Result<Vec<f64>, TrajectoryError> {
        if n > MAX_SAMPLES {
            return Err(TrajectoryError::TooManyRows {
                rows: n,
                max: MAX_SAMPLES,
            });
        }
        if n == 0 {
            return Ok(Vec::new());
        }
        let d = self.duration();
        if n == 1 || d <= 0.0 {
            return Ok(vec![self.t0]);
        }
        Ok((0..n)
            .map(|i| {
                let (i, last) = (i as f64, (n - 1) as f64);
                if i == last {
                    self.tf
                } else if (d * i).is_finite() {
                    self.t0 + d * i / last
                } else {
                    // (a duration near f64::MAX: d * i overflows, the fraction first does not)
                    self.t0 + d * (i / last)
                }
            })
            .collect())
    }

    /// `(t, state)` at `n` times evenly spaced from `t0` to `tf`, both included
    /// (see [`JointTrajectory::times_evenly`]).
    ///
    /// # Errors
    /// [`TrajectoryError::TooManyRows`] when `n` is more than [`MAX_SAMPLES`].
    pub fn sample_evenly(&self, n: usize) -> Result<Vec<(f64, JointState)>, TrajectoryError> {
        Ok(self
            .times_evenly(n)?
            .into_iter()
            .map(|t| (t, self.sample(t)))
            .collect())
    }

    /// `(t, state)` every `dt` seconds from `t0`, with `tf` as the last row; the times
    /// strictly increase (see [`JointTrajectory::times_every`]).
    ///
    /// # Errors
    /// As [`JointTrajectory::times_every`].
    pub fn sample_every(&self, dt: f64) -> Result<Vec<(f64, JointState)>, TrajectoryError> {
        Ok(self
            .times_every(dt)?
            .into_iter()
            .map(|t| (t, self.sample(t)))
            .collect())
    }

    /// The times every `dt` seconds from `t0`, with `tf` as the last one (a time within
    /// `1e-9 dt` of `tf` is left to `tf`'s own); they strictly increase, and a step longer
    /// than the motion gives `t0` and `tf`.
    ///
    /// # Errors
    /// [`TrajectoryError::NotPositive`] unless `dt` is positive and finite;
    /// [`TrajectoryError::TooManySamples`] when that would be more than [`MAX_SAMPLES`] rows;
    /// [`TrajectoryError::StepBelowResolution`] when `dt` is too small for the resolution
    /// of `f64` at these times (every 1 s from t0 = 1e16, where times are 2 s apart), so that
    /// rows would repeat a time.
    pub fn times_every(&self, dt: f64) -> Result<Vec<f64>, TrajectoryError> {
        positive("dt", dt)?;
        let rows = (self.duration() / dt).ceil() + 1.0;
        if rows.is_nan() || rows > MAX_SAMPLES as f64 {
            return Err(TrajectoryError::TooManySamples {
                dt,
                rows,
                max: MAX_SAMPLES,
            });
        }
        // t0 always (a step longer than the motion writes its start and its end); a row
        // within 1e-9 of a step of the end is left to the end's own row
        let mut times = vec![self.t0];
        let mut k = 1u64;
        loop {
            let t = self.t0 + dt * k as f64;
            if t >= self.tf - 1e-9 * dt {
                break;
            }
            times.push(t);
            k += 1;
        }
        if self.tf > self.t0 {
            times.push(self.tf);
        }
        if let Some(w) = times.windows(2).find(|w| w[1] <= w[0]) {
            let time = w[0];
            return Err(TrajectoryError::StepBelowResolution {
                dt,
                time,
                resolution: time.next_up() - time,
            });
        }
        Ok(times)
    }

    /// The range of position, velocity and acceleration of every joint.
    pub fn extrema(&self) -> Vec<Extrema> {
        self.joints.iter().map(|p| p.extrema()).collect()
    }
}

/// The interval `[t0, tf]` that `joints` cover: the earliest start, the latest end.
///
/// Checks the caller's laws: at least one ([`TrajectoryError::TooFewPoints`]), each finite
/// in its times and coefficients ([`TrajectoryError::NonFinite`] for the joint), and a span
/// whose duration `tf - t0` is finite ([`TrajectoryError::DurationOverflow`]).
fn span(joints: &[Piecewise]) -> Result<(f64, f64), TrajectoryError> {
    if joints.is_empty() {
        return Err(TrajectoryError::TooFewPoints {
            found: 0,
            needed: 1,
        });
    }
    for (j, p) in joints.iter().enumerate() {
        finite_law(p).map_err(|e| e.for_joint(j))?;
    }
    let (t0, tf) = joints
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.start_time()), b.max(p.end_time()))
        });
    // (a joint's own duration is relative to its start, which is at least t0)
    let longest = joints
        .iter()
        .map(|p| (p.start_time() - t0) + p.duration())
        .fold(0.0, f64::max);
    if !((tf - t0).is_finite() && longest.is_finite()) {
        return Err(TrajectoryError::DurationOverflow { t0, tf });
    }
    Ok((t0, tf))
}

/// Checks that `law`'s start and end times, its pieces' starts and durations and its
/// coefficients are finite.
fn finite_law(law: &Piecewise) -> Result<(), TrajectoryError> {
    finite("start time", law.start_time())?;
    finite("end time", law.end_time())?;
    for p in law.pieces() {
        finite("piece start", p.start)?;
        finite("piece duration", p.duration)?;
        for &c in &p.coefficients {
            finite("coefficient", c)?;
        }
    }
    Ok(())
}

/// Straight-line (phase) synchronisation; [`TrajectoryError::NotPhaseSynchronizable`] when
/// the boundary velocities are not parallel to the motion, [`TrajectoryError::StartAboveLimit`]
/// when a joint would brake from above its limit more slowly than it can, another error when
/// the normalised profile cannot be computed (values too far apart in magnitude).
fn phase_synchronised(
    start: &[f64],
    v0: &[f64],
    goal: &[f64],
    vf: &[f64],
    limits: &[Limits],
    t0: f64,
) -> Result<JointTrajectory, TrajectoryError> {
    let dof = start.len();
    let h: Vec<f64> = (0..dof).map(|j| goal[j] - start[j]).collect();
    let r = (0..dof)
        .max_by(|&a, &b| h[a].abs().total_cmp(&h[b].abs()))
        .ok_or(TrajectoryError::TooFewPoints {
            found: 0,
            needed: 1,
        })?;
    let not_parallel = |field| TrajectoryError::NotPhaseSynchronizable { field };
    if h[r] == 0.0 {
        // No displacement: only a motion at rest is a straight line (a point).
        if v0.iter().any(|v| *v != 0.0) {
            return Err(not_parallel("start velocity"));
        }
        if vf.iter().any(|v| *v != 0.0) {
            return Err(not_parallel("goal velocity"));
        }
        return JointTrajectory::new(start.iter().map(|&q| Piecewise::held(q, t0)).collect());
    }
    let (c0, cf) = (v0[r] / h[r], vf[r] / h[r]);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (a.abs() + b.abs()) + 1e-300;
    if (0..dof).any(|j| !close(v0[j], c0 * h[j])) {
        return Err(not_parallel("start velocity"));
    }
    if (0..dof).any(|j| !close(vf[j], cf * h[j])) {
        return Err(not_parallel("goal velocity"));
    }
    let mut norm = Limits::new(f64::INFINITY, f64::INFINITY);
    for j in 0..dof {
        if h[j] != 0.0 {
            norm.vmax = norm.vmax.min(limits[j].vmax / h[j].abs());
            norm.amax = norm.amax.min(limits[j].amax / h[j].abs());
        }
    }
    // a joint above its limit at the start brakes at the straight line's pace, slower than
    // its own unless it is the most constrained: it would stay above its limit for longer
    for j in 0..dof {
        // (within rounding of the most constrained is the most constrained)
        if v0[j].abs() > limits[j].vmax && limits[j].amax / h[j].abs() > norm.amax * (1.0 + 1e-12) {
            return Err(TrajectoryError::StartAboveLimit {
                joint: j,
                velocity: v0[j],
                vmax: limits[j].vmax,
            });
        }
    }
    if !(norm.amax.is_finite() && norm.amax > 0.0) {
        // amax / |h| underflows (or overflows): the values are too far apart in magnitude
        return Err(TrajectoryError::NotPositive {
            field: "the normalised acceleration limit amax / |qf - q0|",
            value: norm.amax,
        });
    }
    // |cf| <= norm.vmax holds since every joint's |vf_j| <= vmax_j was checked.
    let cf = cf.clamp(-norm.vmax, norm.vmax);
    let s = BangBang::with_velocities(0.0, c0, 1.0, cf, t0, &norm)?;
    let s = Piecewise::from(s);
    let tf = s.end_time();
    // every joint ends exactly at its goal, not at start + h * 1 rounded
    let joints = (0..dof)
        .map(|j| s.affine(start[j], h[j]).ending_at(tf, goal[j], vf[j], None))
        .collect();
    JointTrajectory::new(joints)
}

#[allow(clippy::too_many_arguments)]
fn time_synchronised(
    start: &[f64],
    v0: &[f64],
    goal: &[f64],
    vf: &[f64],
    limits: &[Limits],
    t0: f64,
    fastest: Vec<BangBang>,
    duration: f64,
) -> Result<JointTrajectory, TrajectoryError> {
    let duration = common_duration(start, v0, goal, vf, limits, &fastest, duration);
    let mut joints = Vec::with_capacity(start.len());
    for (j, b) in fastest.into_iter().enumerate() {
        if duration <= 0.0 || b.duration() >= duration * (1.0 - 1e-12) {
            joints.push(Piecewise::from(b));
        } else if start[j] == goal[j] && v0[j] == 0.0 && vf[j] == 0.0 {
            joints.push(Piecewise::from_pieces(t0, vec![(duration, vec![start[j]])]));
        } else {
            let s =
                BangBang::with_duration(start[j], v0[j], goal[j], vf[j], t0, duration, &limits[j])
                    .map_err(|e| e.for_joint(j))?;
            joints.push(Piecewise::from(s));
        }
    }
    JointTrajectory::new(joints)
}

/// The least duration from `longest` (the slowest joint's minimum time) in which every joint
/// can move in exactly that time: `longest` itself, or the end of a gap of durations some
/// joint that must arrive moving cannot make (`bang_bang::gap_ends`), the first such end
/// that every joint can make. `longest` when none is (the caller then reports the joint that
/// cannot).
fn common_duration(
    start: &[f64],
    v0: &[f64],
    goal: &[f64],
    vf: &[f64],
    limits: &[Limits],
    fastest: &[BangBang],
    longest: f64,
) -> f64 {
    let makes = |j: usize, t: f64| {
        fastest[j].duration() >= t * (1.0 - 1e-12)
            || (start[j] == goal[j] && v0[j] == 0.0 && vf[j] == 0.0)
            || bang_bang::fixed_time_phases(
                goal[j] - start[j],
                v0[j],
                vf[j],
                limits[j].amax,
                limits[j].vmax,
                t,
            )
            .is_some()
    };
    let all = |t: f64| (0..start.len()).all(|j| makes(j, t));
    if longest <= 0.0 || all(longest) {
        return longest;
    }
    let mut ends: Vec<f64> = (0..start.len())
        .flat_map(|j| {
            bang_bang::gap_ends(
                goal[j] - start[j],
                v0[j],
                vf[j],
                limits[j].amax,
                limits[j].vmax,
            )
        })
        .flatten()
        .filter(|&t| t > longest)
        .collect();
    ends.sort_by(f64::total_cmp);
    ends.into_iter().find(|&t| all(t)).unwrap_or(longest)
}

#[cfg(test)]
mod tests {
    #[test]
    fn unsynchronised_joints_that_arrive_early_must_arrive_at_rest() {
        use crate::{JointTrajectory, Limits, Synchronization, TrajectoryError};
        let l = [Limits::new(1.0, 1.0)];
        let e = JointTrajectory::minimum_time_between(
            &[0.0, 0.0],
            &[0.0, 0.0],
            &[1.0, 10.0],
            &[0.5, 0.5],
            &l,
            Synchronization::None,
            0.0,
        )
        .unwrap_err();
        assert!(
            matches!(e.root(), TrajectoryError::ArrivesMoving { velocity, .. } if *velocity == 0.5),
            "{e}"
        );
        assert!(e.to_string().contains("joint 1"), "{e}");
        // the slowest joint may arrive moving, the early one at rest
        let t = JointTrajectory::minimum_time_between(
            &[0.0, 0.0],
            &[0.0, 0.0],
            &[1.0, 10.0],
            &[0.0, 0.5],
            &l,
            Synchronization::None,
            0.0,
        )
        .unwrap();
        let end = t.sample(t.end_time());
        assert_eq!(end.position, vec![1.0, 10.0]);
        assert!((end.velocity[1] - 0.5).abs() < 1e-9 && end.velocity[0] == 0.0);
        // joints whose arrivals differ by rounding only are ties, not early
        let tied = JointTrajectory::minimum_time_between(
            &[0.0, 0.0],
            &[0.0, 0.0],
            &[0.10000002845620237, 0.010000002845620238],
            &[0.08997974457536483, 0.008997974457536483],
            &[
                Limits::new(0.5321464998947698, 1.2406499975500644),
                Limits::new(0.05321464998947698, 0.12406499975500646),
            ],
            Synchronization::None,
            0.0,
        )
        .unwrap();
        let end = tied.sample(tied.end_time());
        assert!((end.velocity[0] - 0.08997974457536483).abs() < 1e-9);
        assert!((end.velocity[1] - 0.008997974457536483).abs() < 1e-9);
    }

    #[test]
    fn a_joint_starting_above_its_limit_brakes_at_its_own_pace() {
        use crate::{BangBang, JointTrajectory, Limits, Synchronization, TrajectoryError};
        let start = [7.080117397153181, -8.965718951218204, -7.954426636617544];
        let v0 = [1.2098921793604354, 5.030157269409718, 6.494848454557033];
        let goal = [9.23662119225132, 0.0, 3.621948167493816];
        let vf = [0.646437366677293, 2.687579665924233, 3.470154451408491];
        let lims = [
            Limits::new(9.82561268671228, 6.937774226837868),
            Limits::new(3.54560606498772, 5.630465447142608),
            Limits::new(f64::INFINITY, 5.784827702713809),
        ];
        let m = JointTrajectory::minimum_time_synchronized(
            &start,
            &v0,
            &goal,
            &vf,
            &lims,
            Synchronization::Phase,
            0.0,
        )
        .unwrap();
        assert_eq!(m.synchronization, Synchronization::Time);
        assert!(
            matches!(
                m.fallback,
                Some(TrajectoryError::StartAboveLimit { joint: 1, .. })
            ),
            "{:?}",
            m.fallback
        );
        let t = &m.trajectory;
        for j in 0..3 {
            let own = BangBang::with_velocities(start[j], v0[j], goal[j], vf[j], 0.0, &lims[j])
                .unwrap()
                .duration();
            assert!(t.duration() >= own * (1.0 - 1e-12), "joint {j}: {own}");
        }
        // a joint above its limit that is the most constrained, up to rounding, keeps the
        // straight line (its pace is the line's)
        for k in [3.7546132324233907, 1.1, 2.9, 7.3, 0.37] {
            let h = [0.1, 0.3, 0.7];
            let l: Vec<Limits> = h.iter().map(|x| Limits::new(1.0, x * k)).collect();
            let v0: Vec<f64> = h.iter().map(|x| x * 12.0).collect();
            let m = JointTrajectory::minimum_time_synchronized(
                &[0.0; 3],
                &v0,
                &h,
                &[0.0; 3],
                &l,
                Synchronization::Phase,
                0.0,
            )
            .unwrap();
            assert_eq!(
                m.synchronization,
                Synchronization::Phase,
                "{k}: {:?}",
                m.fallback
            );
        }
        let braking = (v0[1] - lims[1].vmax) / lims[1].amax;
        let over = (0..=20_000)
            .map(|i| t.duration() * f64::from(i) / 20_000.0)
            .filter(|&x| t.sample(x).velocity[1].abs() > lims[1].vmax * (1.0 + 1e-12))
            .fold(0.0, f64::max);
        assert!(
            over <= braking + t.duration() / 20_000.0,
            "{over} against {braking}"
        );
    }

    use super::*;

    fn lim() -> Vec<Limits> {
        vec![
            Limits::new(1.0, 2.0),
            Limits::new(0.5, 4.0),
            Limits::new(3.0, 1.0),
        ]
    }

    #[test]
    fn phase_is_straight_line_and_within_limits() {
        let (a, b) = ([0.0, 1.0, 2.0], [2.0, -1.0, 2.5]);
        let t = JointTrajectory::minimum_time(&a, &b, &lim(), Synchronization::Phase).unwrap();
        for k in 0..=100 {
            let s = t.sample(t.duration() * k as f64 / 100.0);
            let f = (s.position[0] - a[0]) / (b[0] - a[0]);
            for j in 0..3 {
                assert!((s.position[j] - (a[j] + f * (b[j] - a[j]))).abs() < 1e-12);
            }
        }
        for (e, l) in t.extrema().iter().zip(lim()) {
            assert!(e.velocity.abs_max() <= l.vmax * (1.0 + 1e-12));
            assert!(e.acceleration.abs_max() <= l.amax * (1.0 + 1e-12));
        }
    }

    #[test]
    fn time_sync_finishes_together() {
        let (a, b) = ([0.0, 1.0, 2.0], [2.0, -1.0, 2.5]);
        let t = JointTrajectory::minimum_time(&a, &b, &lim(), Synchronization::Time).unwrap();
        let p = JointTrajectory::minimum_time(&a, &b, &lim(), Synchronization::Phase).unwrap();
        assert!(t.duration() <= p.duration() * (1.0 + 1e-12));
        let e = t.sample(t.end_time());
        for (j, bj) in b.iter().enumerate() {
            assert!((e.position[j] - bj).abs() < 1e-9);
            assert!(e.velocity[j].abs() < 1e-9);
        }
    }

    /// Velocities not proportional to the displacement: phase synchronisation is impossible,
    /// the fallback to time synchronisation is reported (it used to be silent), and the
    /// motion indeed leaves the straight line.
    #[test]
    fn impossible_phase_sync_is_reported() {
        let l = [Limits::new(60.0, 160.0), Limits::new(50.0, 100.0)];
        let (a, b) = ([0.0, 10.0], [40.0, -20.0]);
        let m = JointTrajectory::minimum_time_synchronized(
            &a,
            &[10.0, -5.0],
            &b,
            &[0.0, 0.0],
            &l,
            Synchronization::Phase,
            0.0,
        )
        .unwrap();
        assert_eq!(m.synchronization, Synchronization::Time);
        assert_eq!(
            m.fallback,
            Some(TrajectoryError::NotPhaseSynchronizable {
                field: "start velocity"
            })
        );
        let s = m.trajectory.sample(0.3);
        let f: Vec<f64> = (0..2)
            .map(|j| (s.position[j] - a[j]) / (b[j] - a[j]))
            .collect();
        assert!((f[0] - f[1]).abs() > 1e-3);
        // proportional velocities: phase synchronisation, a straight line
        let m = JointTrajectory::minimum_time_synchronized(
            &a,
            &[8.0, -6.0],
            &b,
            &[0.0, 0.0],
            &l,
            Synchronization::Phase,
            0.0,
        )
        .unwrap();
        assert_eq!(
            (m.synchronization, m.fallback),
            (Synchronization::Phase, None)
        );
        let z = JointTrajectory::minimum_time_synchronized(
            &a,
            &[0.0, 0.0],
            &a,
            &[0.0, 1.0],
            &l,
            Synchronization::Phase,
            0.0,
        )
        .unwrap();
        assert_eq!(
            z.fallback,
            Some(TrajectoryError::NotPhaseSynchronizable {
                field: "goal velocity"
            })
        );
    }

    /// Phase-synchronised joints end exactly at their goals.
    #[test]
    fn phase_sync_ends_exactly() {
        let (a, b) = ([0.1, 0.2, -0.3], [0.7, -0.1, 0.3]);
        let t = JointTrajectory::minimum_time(&a, &b, &lim(), Synchronization::Phase).unwrap();
        assert_eq!(t.sample(t.end_time()).position, b.to_vec());
    }

    /// Laws with non-finite values are refused where they are made (a NaN constant, a NaN
    /// shift, a shift past `f64::MAX`) and where a caller's laws are bundled (a NaN law used
    /// to give t0 = inf, tf = -inf; constants at -MAX and MAX an infinite duration), also
    /// when read (serde).
    #[test]
    fn non_finite_laws_are_refused() {
        let non_finite = |r: Result<Piecewise, TrajectoryError>, name: &str| {
            assert!(
                matches!(r, Err(TrajectoryError::NonFinite { field, .. }) if field == name),
                "{name}: {r:?}"
            );
        };
        non_finite(Piecewise::constant(f64::NAN, 0.0), "position");
        non_finite(Piecewise::constant(0.0, f64::NAN), "t0");
        non_finite(Piecewise::constant(1.0, f64::INFINITY), "t0");
        let law = Piecewise::from(crate::Cubic::rest_to_rest(0.0, 1.0, 0.0, 1.0).unwrap());
        non_finite(law.clone().shifted(f64::NAN), "dt");
        non_finite(law.clone().shifted(f64::NEG_INFINITY), "dt");
        let far = law.clone().shifted(f64::MAX).unwrap();
        non_finite(far.clone().shifted(f64::MAX), "the shifted start time");
        assert_eq!(far.shifted(-f64::MAX).unwrap().start_time(), 0.0);
        // bundling checks the laws themselves (a crate-made law skips the constructor)
        let e = JointTrajectory::new(vec![law.clone(), Piecewise::held(f64::NAN, f64::NAN)])
            .unwrap_err();
        assert_eq!(e.to_string(), "joint 2: start time must be finite, got NaN");
        let e = JointTrajectory::new(vec![Piecewise::held(f64::NAN, 0.0)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "joint 1: coefficient must be finite, got NaN"
        );
        let ends = || {
            vec![
                Piecewise::constant(0.0, -f64::MAX).unwrap(),
                Piecewise::constant(1.0, f64::MAX).unwrap(),
            ]
        };
        assert_eq!(
            JointTrajectory::new(ends()),
            Err(TrajectoryError::DurationOverflow {
                t0: -f64::MAX,
                tf: f64::MAX
            })
        );
        assert!(JointTrajectory::from_profiles(ends()).is_err());
        #[cfg(feature = "serde")]
        {
            let held = |q: f64, t: f64| {
                format!(
                    r#"{{"origin":{t:e},"end":{t:e},"pieces":[{{"start":0.0,"duration":0.0,"coefficients":[{q:e}]}}]}}"#
                )
            };
            let text = format!(
                r#"{{"joints":[{},{}],"t0":-1.7e308,"tf":1.7e308}}"#,
                held(0.0, -1.7e308),
                held(1.0, 1.7e308)
            );
            let e = serde_json::from_str::<JointTrajectory>(&text)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("the duration tf - t0 = 1.7e308 - (-1.7e308) overflows"),
                "{e}"
            );
        }
    }

    #[test]
    fn mismatched_lengths() {
        let e = JointTrajectory::minimum_time(&[0.0, 1.0], &[1.0], &lim(), Synchronization::Phase)
            .unwrap_err();
        assert_eq!(e.to_string(), "goal has 1 value but 2 were expected");
    }

    #[test]
    fn evenly_and_every() {
        let t = JointTrajectory::minimum_time(
            &[0.0],
            &[1.0],
            &[Limits::new(1.0, 1.0)],
            Synchronization::Phase,
        )
        .unwrap();
        let s = t.sample_evenly(5).unwrap();
        assert_eq!(s.first().unwrap().0, 0.0);
        assert_eq!(s.last().unwrap().0, t.duration());
        let e = t.sample_every(0.3).unwrap();
        assert_eq!(e.last().unwrap().0, t.duration());
        assert!(t.sample_every(0.0).is_err());
        // a step longer than the motion (by any factor) writes its start and its end
        for dt in [3.0, 1e10, 1e300] {
            let rows: Vec<f64> = t.sample_every(dt).unwrap().iter().map(|r| r.0).collect();
            assert_eq!(rows, vec![0.0, t.duration()], "{dt}");
        }
        // more rows than MAX_SAMPLES are refused, not allocated
        assert!(matches!(
            t.sample_every(1e-9),
            Err(TrajectoryError::TooManySamples {
                max: MAX_SAMPLES,
                ..
            })
        ));
        let rows = t.sample_every(t.duration() / 1000.0).unwrap();
        assert!((1000..=1002).contains(&rows.len()), "{}", rows.len());
        // so are more evenly spaced rows (usize::MAX used to abort on "capacity overflow")
        for n in [usize::MAX, MAX_SAMPLES + 1] {
            let e = TrajectoryError::TooManyRows {
                rows: n,
                max: MAX_SAMPLES,
            };
            assert_eq!(t.times_evenly(n), Err(e.clone()));
            assert_eq!(t.sample_evenly(n), Err(e));
        }
        assert_eq!(
            t.sample_evenly(usize::MAX).unwrap_err().to_string(),
            "sampling at 18446744073709551615 evenly spaced times would give more than 10000000 rows"
        );
        assert_eq!(t.times_evenly(MAX_SAMPLES).unwrap().len(), MAX_SAMPLES);
        assert!(t.times_evenly(0).unwrap().is_empty());
    }

    /// At a large start time a step below the resolution of the times would repeat them
    /// (49 of 100 rows used to): an error saying so; a step the times resolve works, and its
    /// rows strictly increase.
    #[test]
    fn sampling_times_strictly_increase() {
        let at = |t0: f64| {
            JointTrajectory::from_profiles([
                crate::Cubic::rest_to_rest(0.0, 1.0, t0, t0 + 100.0).unwrap()
            ])
            .unwrap()
        };
        let e = at(1e16).sample_every(1.0).unwrap_err();
        assert_eq!(
            e,
            TrajectoryError::StepBelowResolution {
                dt: 1.0,
                time: 1e16,
                resolution: 2.0
            }
        );
        assert_eq!(
            e.to_string(),
            "sampling every 1 s would repeat times: at t = 1e16 the time resolves only steps of 2 s"
        );
        for (t0, dt) in [(1e16, 4.0), (1e16, 2.0), (1.7e9, 1e-3), (0.0, 0.3)] {
            let rows = at(t0).sample_every(dt).unwrap();
            assert!(rows.windows(2).all(|w| w[1].0 > w[0].0), "{t0}, {dt}");
            assert_eq!(rows.first().unwrap().0, t0);
            assert_eq!(rows.last().unwrap().0, t0 + 100.0);
        }
    }
}
