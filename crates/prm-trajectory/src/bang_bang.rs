//! Minimum-time trajectories (textbook §5.6.1.4) and their generalisation: the time-optimal
//! double integrator under `|q̇| <= vmax`, `|q̈| <= amax` with arbitrary start and end
//! velocities.

use crate::error::{TrajectoryError, finite, positive};
use crate::piecewise::Piecewise;
use crate::profile::{Extrema, JointState, Limits, Profile};

/// One phase of constant acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Phase {
    /// Duration of the phase (`>= 0`).
    pub duration: f64,
    /// Constant acceleration during the phase (`±amax` or `0`).
    pub acceleration: f64,
}

/// A minimum-time (bang-bang or trapezoidal) profile: full acceleration, an optional cruise
/// at `±vmax`, full deceleration.
///
/// From rest to rest with an acceleration limit only this is the textbook's bang-bang
/// trajectory, switching at `ts = sqrt(|qf - q0| / amax)` with `tf = 2 ts` (eq. 5.79); with a
/// velocity limit it becomes a trapezoid when the triangle's peak `amax ts` would exceed
/// `vmax`. [`BangBang::with_velocities`] handles non-zero start and end velocities, including
/// moves that must brake or reverse first.
///
/// **Start velocity above `vmax`:** the profile first brakes at full deceleration until
/// `|q̇| = vmax` and continues time-optimally from there (a robot that is already moving too
/// fast is slowed down as quickly as possible rather than refused). A *final* velocity above
/// `vmax` cannot be respected and is an error.
///
/// # Examples
/// 0 → 40 with acceleration 160 switches at 0.5 s and arrives at 1 s:
/// ```
/// use prm_trajectory::{BangBang, Limits, Profile};
/// let b = BangBang::new(0.0, 40.0, 0.0, &Limits::acceleration(160.0))?;
/// assert_eq!(b.switch_times(), vec![0.5]);
/// assert_eq!(b.duration(), 1.0);
/// assert_eq!(b.peak_velocity(), 80.0);
/// // With vmax = 60 the peak is cut: a trapezoid.
/// let t = BangBang::new(0.0, 40.0, 0.0, &Limits::new(60.0, 160.0))?;
/// assert!(t.duration() > 1.0 && t.extrema().velocity.max <= 60.0);
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawBangBang"))]
pub struct BangBang {
    t0: f64,
    phases: Vec<Phase>,
    peak_velocity: f64,
    law: Piecewise,
}

/// A [`BangBang`] as stored, checked when read (serde). The limits it was computed under
/// are not stored, so it is rebuilt as the constructors build it from their phases: from its
/// start and end (those of its law), `t0` and its phases, which must be finite, of
/// durations of 0 or more and of accelerations of one magnitude (`amax`, or 0 in a
/// cruise); the law must be exactly the stored one, and the peak velocity that of the law
/// (to rounding).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawBangBang {
    t0: f64,
    phases: Vec<Phase>,
    peak_velocity: f64,
    law: Piecewise,
}

#[cfg(feature = "serde")]
impl TryFrom<RawBangBang> for BangBang {
    type Error = String;

    fn try_from(raw: RawBangBang) -> Result<Self, String> {
        let amax = raw
            .phases
            .iter()
            .map(|p| p.acceleration.abs())
            .fold(0.0, f64::max);
        for (i, p) in raw.phases.iter().enumerate() {
            let a = p.acceleration.abs();
            if !(p.duration.is_finite() && p.duration >= 0.0 && a.is_finite())
                || !(a == 0.0 || a == amax)
            {
                return Err(format!(
                    "the stored bang-bang profile is invalid: phase {i} needs a finite duration of 0 or more and an acceleration of 0 or of the largest magnitude {}",
                    crate::error::Num(amax)
                ));
            }
        }
        let start = raw.law.sample(raw.law.start_time());
        let end = raw.law.sample(raw.law.end_time());
        let peak = raw.peak_velocity;
        let v = raw.law.extrema().velocity;
        let law_peak = if peak >= 0.0 { v.max } else { v.min };
        // (the constructors compute the peak in closed form, the law accumulates it)
        let tol = 1e-9 * peak.abs();
        if !(peak.is_finite() && (law_peak - peak).abs() <= tol && v.abs_max() <= peak.abs() + tol)
        {
            return Err(format!(
                "the stored bang-bang profile is invalid: its peak velocity {} is not its law's, {}",
                crate::error::Num(peak),
                crate::error::Num(if v.max >= -v.min { v.max } else { v.min })
            ));
        }
        let rebuilt = BangBang::reaching(
            raw.t0,
            (start.position, start.velocity),
            (end.position, end.velocity),
            raw.phases.clone(),
            peak,
        );
        let stored = BangBang {
            t0: raw.t0,
            phases: raw.phases,
            peak_velocity: peak,
            law: raw.law,
        };
        crate::profile::as_rebuilt(
            "bang-bang profile",
            "start and end (its law's), t0 and phases",
            stored,
            rebuilt,
        )
    }
}

fn check_limits(limits: &Limits) -> Result<(), TrajectoryError> {
    limits.validate()
}

/// Phases of the time-optimal profile for a displacement `h` from `v0` to `vf`.
pub(crate) fn min_time_phases(h: f64, v0: f64, vf: f64, a: f64, vmax: f64) -> (Vec<Phase>, f64) {
    let mut phases = Vec::with_capacity(4);
    let (mut h, mut v0) = (h, v0);
    if v0.abs() > vmax {
        // Brake to the limit as fast as possible.
        let v1 = vmax.copysign(v0);
        let tb = (v0.abs() - vmax) / a;
        phases.push(Phase {
            duration: tb,
            acceleration: -a.copysign(v0),
        });
        h -= 0.5 * (v0 + v1) * tb;
        v0 = v1;
    }
    // Displacement of braking/accelerating directly from v0 to vf.
    // (each formula has a scaled form for when its squares or products overflow: a long
    // move under high limits would otherwise lose its cruise and be refused)
    let mut direct = 0.5 * (v0 + vf) * (vf - v0).abs() / a;
    if !direct.is_finite() {
        direct = 0.5 * (v0 + vf) * ((vf - v0).abs() / a);
    }
    let s = if h >= direct { 1.0 } else { -1.0 };
    let (hs, v0s, vfs) = (s * h, s * v0, s * vf);
    let mut vp = (0.5 * (2.0 * a * hs + v0s * v0s + vfs * vfs))
        .max(0.0)
        .sqrt();
    if !vp.is_finite() && hs >= 0.0 {
        // sqrt(p² + (v0² + vf²) / 2) with p = sqrt(a h), scaled by the largest term
        let p = a.sqrt() * hs.sqrt();
        let m = p.max(v0s.abs()).max(vfs.abs());
        let (p, x0, x1) = (p / m, v0s / m, vfs / m);
        vp = m * (p * p + 0.5 * (x0 * x0 + x1 * x1)).sqrt();
    }
    vp = vp.max(v0s).max(vfs);
    let mut tc = 0.0;
    if vp > vmax {
        vp = vmax;
        tc = cruise_time(hs, vmax, v0s, vfs, a);
    }
    let t1 = ((vp - v0s) / a).max(0.0);
    let t3 = ((vp - vfs) / a).max(0.0);
    phases.push(Phase {
        duration: t1,
        acceleration: s * a,
    });
    phases.push(Phase {
        duration: tc,
        acceleration: 0.0,
    });
    phases.push(Phase {
        duration: t3,
        acceleration: -s * a,
    });
    (phases, s * vp)
}

/// Phases of a profile of exactly `duration` from `v0` to `vf` over `h`, with full
/// acceleration `a` in the ramps and a cruise at some `|vp| <= vmax` in between; `None` when
/// no such profile exists.
pub(crate) fn fixed_time_phases(
    h: f64,
    v0: f64,
    vf: f64,
    a: f64,
    vmax: f64,
    duration: f64,
) -> Option<(Vec<Phase>, f64)> {
    let t = duration;
    let lo = (-vmax).max(0.5 * (v0 + vf - a * t));
    let hi = vmax.min(0.5 * (v0 + vf + a * t));
    if lo.partial_cmp(&hi) == Some(std::cmp::Ordering::Greater)
        || lo.is_nan()
        || hi.is_nan()
        || a * t < (v0 - vf).abs() * (1.0 - 1e-12)
    {
        return None;
    }
    let f = |vp: f64| displacement(v0, vf, a, t, vp);
    let (flo, fhi) = (f(lo), f(hi));
    let tol = 1e-12 * (h.abs() + (v0.abs() + vf.abs() + vmax.min(a * t)) * t + 1e-300);
    if h < flo - tol || h > fhi + tol {
        return None;
    }
    let (mut l, mut r) = (lo, hi);
    for _ in 0..200 {
        let m = 0.5 * (l + r);
        if m <= l || m >= r {
            break;
        }
        if f(m) < h { l = m } else { r = m }
    }
    let vp = if (f(l) - h).abs() <= (f(r) - h).abs() {
        l
    } else {
        r
    };
    let t1 = (vp - v0).abs() / a;
    let t3 = (vf - vp).abs() / a;
    let tc = (t - t1 - t3).max(0.0);
    Some((
        vec![
            Phase {
                duration: t1,
                acceleration: a.copysign(vp - v0),
            },
            Phase {
                duration: tc,
                acceleration: 0.0,
            },
            Phase {
                duration: t3,
                acceleration: a.copysign(vf - vp),
            },
        ],
        vp,
    ))
}

/// Displacement of the three-phase profile of [`fixed_time_phases`] over `duration` with
/// cruise velocity `vp` (ramps at full acceleration `a` from `v0` and to `vf`).
fn displacement(v0: f64, vf: f64, a: f64, duration: f64, vp: f64) -> f64 {
    let t1 = (vp - v0).abs() / a;
    let t3 = (vf - vp).abs() / a;
    let tc = (duration - t1 - t3).max(0.0);
    0.5 * (v0 + vp) * t1 + vp * tc + 0.5 * (vp + vf) * t3
}

/// Where the durations at which a displacement `h` from `v0` to `vf` cannot be made in
/// exactly that time end: a joint that must arrive moving may have durations above its
/// minimum time with no profile (a move of 0.1 from 1 to 1 at `a = 1` is made in 0.0975 to
/// 0.1026 s and in 3.897 s or more, not in between: it covers at least `T - T²/4` in `T`).
///
/// The least displacement over a duration `T` (cruise at the lowest velocity) first grows
/// with `T`, then falls without bound, and the greatest first falls, then grows; so the
/// durations that cover too much end where the least falls back to `h`, and those that
/// cover too little where the greatest climbs back to it. Returns those durations (at
/// which `h` is covered; `None` for a side without such a gap), for time synchronisation,
/// which looks for the least common duration of several joints among them.
pub(crate) fn gap_ends(h: f64, v0: f64, vf: f64, a: f64, vmax: f64) -> [Option<f64>; 2] {
    let least = |t: f64| displacement(v0, vf, a, t, (-vmax).max(0.5 * (v0 + vf - a * t)));
    let most = |t: f64| displacement(v0, vf, a, t, vmax.min(0.5 * (v0 + vf + a * t)));
    let shortest = (v0 - vf).abs() / a;
    // the least displacement peaks where its cruise velocity is zero, the greatest dips there
    let least_peak = shortest.max((v0 + vf) / a);
    let most_dip = shortest.max(-(v0 + vf) / a);
    [
        first_past(least_peak, |t| least(t) <= h),
        first_past(most_dip, |t| most(t) >= h),
    ]
}

/// The least `t >= from` with `ok(t)`, for an `ok` false up to some point and true after it
/// (bracketed by doubling, then bisected to the side where it holds); `None` when it holds
/// at `from` already or no finite bracket is found.
fn first_past(from: f64, ok: impl Fn(f64) -> bool) -> Option<f64> {
    if !from.is_finite() || ok(from) {
        return None;
    }
    let (mut l, mut step) = (from, from.max(1e-9));
    let mut r = from + step;
    while !ok(r) {
        l = r;
        step *= 2.0;
        r = from + step;
        if !r.is_finite() {
            return None;
        }
    }
    for _ in 0..200 {
        let m = 0.5 * (l + r);
        if m <= l || m >= r {
            break;
        }
        if ok(m) { r = m } else { l = m }
    }
    Some(r)
}

impl BangBang {
    /// The minimum-time profile from rest at `q0` to rest at `qf`, starting at `t0`.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] for a non-finite position or time, and the errors of
    /// [`Limits::validate`].
    ///
    /// # Complexity
    /// Closed form, O(1).
    pub fn new(q0: f64, qf: f64, t0: f64, limits: &Limits) -> Result<Self, TrajectoryError> {
        BangBang::with_velocities(q0, 0.0, qf, 0.0, t0, limits)
    }

    /// The time-optimal profile from `(q0, v0)` to `(qf, vf)` under `limits`, starting at `t0`.
    ///
    /// The optimal profile accelerates with `+amax` or `-amax` (whichever is needed: a move that
    /// would overshoot when braking at once brakes first and comes back), cruises at `±vmax`
    /// if the peak would exceed it, and ends with the opposite acceleration.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`], the errors of [`Limits::validate`], and
    /// [`TrajectoryError::VelocityAboveLimit`] when `|vf| > vmax`.
    pub fn with_velocities(
        q0: f64,
        v0: f64,
        qf: f64,
        vf: f64,
        t0: f64,
        limits: &Limits,
    ) -> Result<Self, TrajectoryError> {
        finite("q0", q0)?;
        finite("v0", v0)?;
        finite("qf", qf)?;
        finite("vf", vf)?;
        finite("t0", t0)?;
        check_limits(limits)?;
        if vf.abs() > limits.vmax {
            return Err(TrajectoryError::VelocityAboveLimit {
                field: "vf",
                value: vf,
                limit: limits.vmax,
            });
        }
        let (phases, vp) = min_time_phases(qf - q0, v0, vf, limits.amax, limits.vmax);
        BangBang::reaching(t0, (q0, v0), (qf, vf), phases, vp)
    }

    /// A profile of exactly `duration` (at least the minimum time) from `(q0, v0)` to
    /// `(qf, vf)` that keeps the full acceleration `amax` in its ramps and lowers the cruise
    /// velocity instead (used by [`Synchronization::Time`](crate::Synchronization::Time)).
    ///
    /// # Errors
    /// As [`BangBang::with_velocities`], plus [`TrajectoryError::NotPositive`] for a
    /// non-positive duration and [`TrajectoryError::DurationUnreachable`] when the goal cannot
    /// be reached in exactly `duration`.
    pub fn with_duration(
        q0: f64,
        v0: f64,
        qf: f64,
        vf: f64,
        t0: f64,
        duration: f64,
        limits: &Limits,
    ) -> Result<Self, TrajectoryError> {
        let fastest = BangBang::with_velocities(q0, v0, qf, vf, t0, limits)?;
        positive("duration", duration)?;
        if duration <= fastest.duration() {
            if duration >= fastest.duration() * (1.0 - 1e-12) {
                return Ok(fastest);
            }
            return Err(TrajectoryError::DurationUnreachable { duration });
        }
        let (phases, vp) = fixed_time_phases(qf - q0, v0, vf, limits.amax, limits.vmax, duration)
            .ok_or(TrajectoryError::DurationUnreachable { duration })?;
        BangBang::reaching(t0, (q0, v0), (qf, vf), phases, vp)
    }

    /// The profile of `phases` from `(q0, v0)` at `t0`, if it is finite, continuous and ends
    /// at `(qf, vf)` (values too far apart in magnitude can make the computed one miss it:
    /// see [`TrajectoryError::Precision`]); its last sample is then exactly `(qf, vf)`.
    ///
    /// `vp` is the signed velocity between the ramps; the peak velocity is the largest in
    /// magnitude of `v0`, `vp` and `vf` (the velocity is piecewise linear, and braking from
    /// above `vmax` only lowers it).
    fn reaching(
        t0: f64,
        (q0, v0): (f64, f64),
        (qf, vf): (f64, f64),
        phases: Vec<Phase>,
        vp: f64,
    ) -> Result<Self, TrajectoryError> {
        let raw: Vec<(f64, f64)> = phases
            .iter()
            .map(|p| (p.duration, p.acceleration))
            .collect();
        let law = Piecewise::from_phases(t0, q0, v0, &raw);
        let peak = [vp, vf]
            .into_iter()
            .fold(v0, |m, v| if v.abs() > m.abs() { v } else { m });
        crate::error::sound(&law, (qf, vf), (q0.abs().max(qf.abs()), peak.abs()))?;
        let tf = law.end_time();
        Ok(BangBang {
            t0,
            law: law.ending_at(tf, qf, vf, None),
            phases,
            peak_velocity: peak,
        })
    }

    /// The absolute times where the acceleration changes (e.g. `[ts]` for a bang-bang
    /// profile, `[t0 + ta, tf - ta]` for a trapezoid): `t0` plus the phases' durations
    /// summed in time relative to `t0` (rounded once, to the resolution of `f64` at the
    /// switch).
    pub fn switch_times(&self) -> Vec<f64> {
        let mut out = Vec::new();
        let mut t = 0.0;
        let live: Vec<&Phase> = self.phases.iter().filter(|p| p.duration > 0.0).collect();
        for w in live.windows(2) {
            t += w[0].duration;
            if w[0].acceleration != w[1].acceleration {
                out.push(self.t0 + t);
            }
        }
        out
    }

    /// The constant-acceleration phases, in order (zero-length phases included).
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// The signed velocity of largest magnitude over the whole profile: the peak (or cruise)
    /// velocity between the ramps, or the start or final velocity when that is larger (a
    /// start above `vmax` that brakes first, or a move that must brake and come back).
    pub fn peak_velocity(&self) -> f64 {
        self.peak_velocity
    }
}

impl Profile for BangBang {
    fn start_time(&self) -> f64 {
        self.t0
    }
    fn duration(&self) -> f64 {
        self.law.duration()
    }
    fn sample(&self, t: f64) -> JointState<f64> {
        self.law.sample(t)
    }
    fn extrema(&self) -> Extrema {
        self.law.extrema()
    }
}

impl From<BangBang> for Piecewise {
    fn from(b: BangBang) -> Self {
        b.law
    }
}

/// Time at the speed limit `vmax` of a move over `distance` that starts at speed `v0`, ends
/// at `v1` and ramps at acceleration `a`: the distance the ramps to and from `vmax` leave, over
/// `vmax` (0 when the ramps take it all), computed without the squares where they would
/// overflow.
pub(crate) fn cruise_time(distance: f64, vmax: f64, v0: f64, v1: f64, a: f64) -> f64 {
    let need = (2.0 * vmax * vmax - v0 * v0 - v1 * v1) / (2.0 * a);
    if need.is_finite() {
        (distance - need) / vmax
    } else {
        distance / vmax - (vmax - 0.5 * v0 * (v0 / vmax) - 0.5 * v1 * (v1 / vmax)) / a
    }
    .max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end(b: &BangBang) -> JointState<f64> {
        b.sample(b.end_time())
    }

    #[test]
    fn textbook_bang_bang() {
        let b = BangBang::new(0.0, 40.0, 0.0, &Limits::acceleration(160.0)).unwrap();
        assert_eq!(b.switch_times(), vec![0.5]);
        assert_eq!(b.duration(), 1.0);
        assert_eq!(end(&b).position, 40.0);
    }

    #[test]
    fn trapezoid_when_peak_exceeds_vmax() {
        let b = BangBang::new(0.0, 40.0, 0.0, &Limits::new(60.0, 160.0)).unwrap();
        // ta = 60/160 = 0.375, cruise = (40 - 60*0.375)/60
        let ta = 0.375;
        let tc = (40.0 - 60.0 * ta) / 60.0;
        assert!((b.duration() - (2.0 * ta + tc)).abs() < 1e-12);
        assert!((end(&b).position - 40.0).abs() < 1e-12);
        assert_eq!(b.switch_times().len(), 2);
    }

    #[test]
    fn must_reverse() {
        // Moving fast towards the goal, too close to stop: overshoot and come back.
        let l = Limits::new(10.0, 1.0);
        let b = BangBang::with_velocities(0.0, 2.0, 1.0, 0.0, 0.0, &l).unwrap();
        let e = end(&b);
        assert!((e.position - 1.0).abs() < 1e-12 && e.velocity.abs() < 1e-12);
        assert!(b.extrema().position.max > 1.0);
    }

    #[test]
    fn brakes_from_above_vmax() {
        let l = Limits::new(1.0, 1.0);
        let b = BangBang::with_velocities(0.0, 3.0, 10.0, 0.0, 0.0, &l).unwrap();
        let e = end(&b);
        assert!((e.position - 10.0).abs() < 1e-12 && e.velocity.abs() < 1e-12);
        assert_eq!(b.sample(0.0).acceleration, -1.0);
        assert!(BangBang::with_velocities(0.0, 0.0, 10.0, 3.0, 0.0, &l).is_err());
    }

    /// The peak velocity is the largest |q̇| of the profile, also when it is the start.
    #[test]
    fn peak_is_the_true_peak() {
        let l = Limits::new(1.0, 2.0);
        let b = BangBang::with_velocities(0.0, 2.0, 1.0, 0.0, 0.0, &l).unwrap();
        assert_eq!(b.peak_velocity(), 2.0);
        let e = b.extrema().velocity;
        assert_eq!(e.abs_max(), 2.0);
        // must reverse: the start (2) is faster than the way back
        let r = BangBang::with_velocities(0.0, 2.0, 1.0, 0.0, 0.0, &Limits::new(10.0, 1.0));
        assert_eq!(r.unwrap().peak_velocity(), 2.0);
        // a trapezoid's peak is its cruise
        let t = BangBang::new(0.0, -40.0, 0.0, &Limits::new(60.0, 160.0)).unwrap();
        assert_eq!(t.peak_velocity(), -60.0);
    }

    /// Values whose durations overflow are errors, never NaN or infinite samples.
    #[test]
    fn overflow_is_an_error() {
        for (qf, v0, vmax, amax) in [
            (1e308, 0.0, f64::INFINITY, 1e-308),
            (1e308, 0.0, 1e-300, 1.0),
            (-1e308, 1e300, f64::INFINITY, 1.0),
        ] {
            let r = BangBang::with_velocities(0.0, v0, qf, 0.0, 0.0, &Limits::new(vmax, amax));
            match r {
                Ok(b) => {
                    assert!(b.end_time().is_finite());
                    let e = b.extrema();
                    assert!(e.position.abs_max().is_finite() && e.velocity.abs_max().is_finite());
                }
                Err(e) => assert!(
                    matches!(
                        e,
                        TrajectoryError::Precision { .. }
                            | TrajectoryError::NonFinite { .. }
                            | TrajectoryError::Discontinuity { .. }
                    ),
                    "{e}"
                ),
            }
        }
    }

    /// A long move under high limits whose squares overflow (1e190² = inf) is computed, not
    /// refused as "too far apart" (its cruise used to be lost).
    #[test]
    fn huge_but_representable() {
        let b = BangBang::new(0.0, 1e200, 0.0, &Limits::new(1e190, 1e185)).unwrap();
        assert_eq!(end(&b).position, 1e200);
        assert!((b.duration() / (1e10 + 1e5) - 1.0).abs() < 1e-12);
        assert_eq!(b.peak_velocity(), 1e190);
        let t = BangBang::new(0.0, 1e300, 0.0, &Limits::acceleration(1e200)).unwrap();
        assert!((t.duration() / 2e50 - 1.0).abs() < 1e-12);
    }

    /// The last sample is exactly the requested end.
    #[test]
    fn ends_exactly() {
        let b =
            BangBang::with_velocities(0.1, 0.3, 0.7, -0.2, 5.0, &Limits::new(1.0, 3.0)).unwrap();
        let e = end(&b);
        assert_eq!((e.position, e.velocity), (0.7, -0.2));
    }

    #[test]
    fn fixed_duration() {
        let l = Limits::new(10.0, 2.0);
        let b = BangBang::with_duration(0.0, 0.5, 3.0, -0.5, 1.0, 7.0, &l).unwrap();
        assert!((b.duration() - 7.0).abs() < 1e-12);
        let e = end(&b);
        assert!((e.position - 3.0).abs() < 1e-9 && (e.velocity + 0.5).abs() < 1e-12);
        assert!(BangBang::with_duration(0.0, 0.0, 3.0, 0.0, 0.0, 0.1, &l).is_err());
    }

    /// Serde input is checked as the constructors check their phases: a law, peak or
    /// phases that disagree are errors naming the problem; a profile written reads back
    /// equal.
    #[cfg(feature = "serde")]
    #[test]
    fn stored_profiles_are_checked_when_read() {
        let l = Limits::new(10.0, 2.0);
        for b in [
            BangBang::new(0.0, 40.0, 0.0, &Limits::acceleration(160.0)).unwrap(),
            BangBang::new(0.0, -40.0, 0.0, &Limits::new(60.0, 160.0)).unwrap(),
            BangBang::with_velocities(0.0, 2.0, 1.0, 0.0, 0.0, &Limits::new(10.0, 1.0)).unwrap(),
            BangBang::with_velocities(0.0, 3.0, 10.0, 0.0, 0.0, &Limits::new(1.0, 1.0)).unwrap(),
            BangBang::with_velocities(0.1, 0.3, 0.7, -0.2, 5.0, &Limits::new(1.0, 3.0)).unwrap(),
            BangBang::with_duration(0.0, 0.5, 3.0, -0.5, 1.0, 7.0, &l).unwrap(),
            BangBang::new(0.0, 1e200, 0.0, &Limits::new(1e190, 1e185)).unwrap(),
            BangBang::new(0.0, 1.0, 1e12, &Limits::new(f64::INFINITY, 0.3)).unwrap(),
            BangBang::new(2.0, 2.0, 0.0, &Limits::new(1.0, 1.0)).unwrap(),
        ] {
            let text = serde_json::to_string(&b).unwrap();
            assert_eq!(
                serde_json::from_str::<BangBang>(&text).unwrap(),
                b,
                "{text}"
            );
        }
        let b = BangBang::new(0.0, 40.0, 0.0, &Limits::new(60.0, 160.0)).unwrap();
        let text = serde_json::to_string(&b).unwrap();
        for (from, to, says) in [
            (r#""t0":0.0"#, r#""t0":1.0"#, "is not the one its start"),
            (
                r#""duration":0.375"#,
                r#""duration":-0.375"#,
                "phase 0 needs",
            ),
            (
                r#""duration":0.375"#,
                r#""duration":0.5"#,
                "would end at q = 6.2",
            ),
            (
                r#""coefficients":[11.25"#,
                r#""coefficients":[11.5"#,
                "is not the one",
            ),
            (
                r#""acceleration":0.0"#,
                r#""acceleration":1.0"#,
                "phase 1 needs",
            ),
            (
                r#""peak_velocity":60.0"#,
                r#""peak_velocity":-1e300"#,
                "peak velocity -1e300",
            ),
            (
                r#""peak_velocity":60.0"#,
                r#""peak_velocity":61.0"#,
                "peak velocity 61",
            ),
        ] {
            assert!(text.contains(from), "{text}");
            let bad = text.replacen(from, to, 1);
            let e = serde_json::from_str::<BangBang>(&bad)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("the stored bang-bang") && e.contains(says),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn zero_move() {
        let b = BangBang::new(2.0, 2.0, 0.0, &Limits::new(1.0, 1.0)).unwrap();
        assert_eq!(b.duration(), 0.0);
        assert_eq!(b.sample(5.0).position, 2.0);
    }
}
