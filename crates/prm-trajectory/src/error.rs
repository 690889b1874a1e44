//! The error type of every fallible constructor in this crate.

use std::fmt;

/// A number as it appears in a message: the shortest form that reads back to the same
/// `f64`, in exponent notation for huge and tiny magnitudes (`1e308`, not 309 digits), and
/// never `-0`.
///
/// # Examples
/// ```
/// use prm_trajectory::error::Num;
/// assert_eq!(Num(1e308).to_string(), "1e308");
/// assert_eq!(Num(2.5).to_string(), "2.5");
/// assert_eq!(Num(-0.0).to_string(), "0");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0 + 0.0; // -0 -> 0
        if x.is_finite() && x != 0.0 && (x.abs() < 1e-4 || x.abs() >= 1e16) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

/// The text of [`TrajectoryError::IllConditioned`].
fn ill_conditioned(points: usize, miss: f64) -> String {
    if miss.is_finite() {
        format!(
            "one polynomial through these {points} points is too ill-conditioned: rounding would miss a point or an end condition by {:.1e} of the values involved, more than the 1e-9 allowed; use a piecewise method",
            miss
        )
    } else {
        format!(
            "one polynomial through these {points} points is too ill-conditioned: its linear system is numerically singular for these times; use a piecewise method"
        )
    }
}

/// Why a trajectory could not be built from the given input.
///
/// Every variant names the culprit (field, joint, value and the allowed bound) so a caller can
/// report it without re-deriving it. Messages are lowercase single sentences without a
/// trailing period, for example `cruise speed 30 is outside the allowed range (40, 80]`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrajectoryError {
    /// The values are too far apart in magnitude for `f64` (e.g. a huge duration whose
    /// coefficients underflow, or a huge start velocity): the computed law would miss its end
    /// conditions, ending at this position and velocity.
    #[error(
        "the values are too far apart in magnitude to compute this motion: it would end at q = {position:e}, qd = {velocity:e} instead of the requested end"
    )]
    Precision {
        /// Where the computed law would end.
        position: f64,
        /// With this velocity.
        velocity: f64,
    },
    /// The values are too far apart in magnitude for `f64`: the computed law would jump in
    /// position or velocity at this time (e.g. a blend so short that its duration loses its
    /// precision).
    #[error(
        "the values are too far apart in magnitude to compute this motion: it would jump by {} in position and {} in velocity at t = {}",
        Num(*.position_jump),
        Num(*.velocity_jump),
        Num(*.time)
    )]
    Discontinuity {
        /// Where the law jumps.
        time: f64,
        /// The position jump.
        position_jump: f64,
        /// The velocity jump.
        velocity_jump: f64,
    },
    /// A number that must be finite is NaN or infinite.
    #[error("{field} must be finite, got {}", Num(*.value))]
    NonFinite {
        /// The parameter name (`q0`, `tf`, `vmax`, …).
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A limit or other quantity that must be strictly positive is not.
    #[error("{field} must be positive, got {}", Num(*.value))]
    NotPositive {
        /// The parameter name (`vmax`, `amax`, `acceleration`, …).
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A quantity that must not be negative is.
    #[error("{field} must not be negative, got {}", Num(*.value))]
    Negative {
        /// The parameter name (`tolerance`, …).
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The final time is not after the start time.
    #[error("final time tf = {} must be greater than start time t0 = {}", Num(*.tf), Num(*.t0))]
    InvalidTimeInterval {
        /// Start time.
        t0: f64,
        /// Final time.
        tf: f64,
    },
    /// The final time is after the start time, but the duration `tf - t0` is too large for
    /// `f64`.
    #[error("the duration tf - t0 = {} - ({}) overflows", Num(*.tf), Num(*.t0))]
    DurationOverflow {
        /// Start time.
        t0: f64,
        /// Final time.
        tf: f64,
    },
    /// A polynomial's duration too long for `f64`: its coefficients divide by the duration's
    /// `power`-th power (the cube for a cubic, the fifth power for a quintic), which
    /// overflows above `max` seconds, so the law would not move (its coefficients would be 0)
    /// or would not be finite, whatever the positions and velocities are.
    #[error(
        "the duration {} s is too long to compute this polynomial: its {}, which the coefficients divide by, overflows above {} s",
        Num(*.duration),
        power_name(*.power),
        Num(*.max)
    )]
    DurationTooLong {
        /// The duration (of the motion, or of one segment between via points).
        duration: f64,
        /// The power of the duration the coefficients divide by (3 or 5).
        power: i32,
        /// The longest duration whose power is finite.
        max: f64,
    },
    /// The LSPB cruise speed is outside `(|qf - q0| / T, 2 |qf - q0| / T]` (textbook eq. 5.73).
    #[error(
        "cruise speed {} is outside the allowed range ({}, {}]",
        Num(*.speed),
        Num(*.min),
        Num(*.max)
    )]
    SpeedOutOfRange {
        /// The requested cruise speed (magnitude).
        speed: f64,
        /// Exclusive lower bound `|qf - q0| / T`.
        min: f64,
        /// Inclusive upper bound `2 |qf - q0| / T`.
        max: f64,
    },
    /// The acceleration is too low to complete the motion in the given time.
    #[error(
        "acceleration {} is too low, at least {} is needed",
        Num(*.acceleration),
        Num(*.min)
    )]
    AccelerationTooLow {
        /// The requested acceleration (magnitude).
        acceleration: f64,
        /// The smallest acceleration that works.
        min: f64,
    },
    /// No finite acceleration is enough: the via points are too close together in time for
    /// their positions (the blends would need an acceleration beyond `f64`).
    #[error(
        "acceleration {} is too low and no finite acceleration is enough: the times are too close together for the positions",
        Num(*.acceleration)
    )]
    NoFeasibleAcceleration {
        /// The requested acceleration (magnitude).
        acceleration: f64,
    },
    /// A required final velocity is above the velocity limit, so no profile can respect both.
    #[error("{field} = {} exceeds the velocity limit {}", Num(*.value), Num(*.limit))]
    VelocityAboveLimit {
        /// The parameter name (`vf`).
        field: &'static str,
        /// The requested velocity.
        value: f64,
        /// The velocity limit.
        limit: f64,
    },
    /// Two lists that must have the same length do not.
    #[error(
        "{field} has {found} value{} but {expected} {} expected",
        if *found == 1 { "" } else { "s" },
        if *expected == 1 { "was" } else { "were" }
    )]
    DimensionMismatch {
        /// The list with the wrong length.
        field: &'static str,
        /// The expected length.
        expected: usize,
        /// The actual length.
        found: usize,
    },
    /// Via-point times are not strictly increasing.
    #[error(
        "time {} of point {index} must be greater than the previous time {}",
        Num(*.time),
        Num(*.previous)
    )]
    TimesNotIncreasing {
        /// Index of the offending point.
        index: usize,
        /// Time of the previous point.
        previous: f64,
        /// Time of the offending point.
        time: f64,
    },
    /// Without synchronisation ([`Synchronization::None`](crate::Synchronization::None)) a
    /// joint that arrives before the slowest one holds at its goal, which it cannot do with
    /// a goal velocity other than 0 (its velocity would jump to 0 on arrival).
    #[error(
        "this joint arrives at t = {} with velocity {}, before the motion ends at t = {}, and cannot hold at its goal with a velocity: give it goal velocity 0, or synchronise the joints",
        Num(*.arrival),
        Num(*.velocity),
        Num(*.end)
    )]
    ArrivesMoving {
        /// When the joint arrives.
        arrival: f64,
        /// Its goal velocity.
        velocity: f64,
        /// When the slowest joint arrives.
        end: f64,
    },
    /// [`JointTrajectory::sample_every`](crate::JointTrajectory::sample_every) would return
    /// more than [`MAX_SAMPLES`](crate::MAX_SAMPLES) rows.
    #[error(
        "sampling every {} s would give {} rows, more than {max}",
        Num(*.dt),
        Num(*.rows)
    )]
    TooManySamples {
        /// The time step asked for.
        dt: f64,
        /// The rows it would give (duration / dt, rounded up).
        rows: f64,
        /// The most rows returned.
        max: usize,
    },
    /// [`JointTrajectory::times_evenly`](crate::JointTrajectory::times_evenly) or
    /// [`JointTrajectory::sample_evenly`](crate::JointTrajectory::sample_evenly) (or
    /// [`TimedPath::sample_evenly`](crate::TimedPath::sample_evenly)) was asked for more
    /// than [`MAX_SAMPLES`](crate::MAX_SAMPLES) rows.
    #[error("sampling at {rows} evenly spaced times would give more than {max} rows")]
    TooManyRows {
        /// The rows asked for.
        rows: usize,
        /// The most rows returned.
        max: usize,
    },
    /// [`JointTrajectory::sample_every`](crate::JointTrajectory::sample_every) would repeat
    /// times: the step `dt` is below what `f64` resolves at the trajectory's times (a large
    /// start time), so the rows would not strictly increase in time.
    #[error(
        "sampling every {} s would repeat times: at t = {} the time resolves only steps of {} s",
        Num(*.dt),
        Num(*.time),
        Num(*.resolution)
    )]
    StepBelowResolution {
        /// The time step asked for.
        dt: f64,
        /// The first time that would be repeated (or not exceeded).
        time: f64,
        /// The spacing of `f64` values at that time.
        resolution: f64,
    },
    /// A single via point is held at rest: a velocity or acceleration given for it has no
    /// motion to belong to.
    #[error("a single via point is held at rest, so {field} must be 0, not {}", Num(*.value))]
    SinglePointMoving {
        /// The end condition given (`v0`, `a0`, `velocities[0]`, ...).
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// Too few points for the requested method.
    #[error("{found} points were given but at least {needed} are needed")]
    TooFewPoints {
        /// Number of points given.
        found: usize,
        /// Number of points needed.
        needed: usize,
    },
    /// More points than [`ViaPoints::polynomial`](crate::ViaPoints::polynomial) accepts
    /// ([`MAX_POLYNOMIAL_POINTS`](crate::MAX_POLYNOMIAL_POINTS)).
    #[error(
        "one polynomial through {points} points is not offered: it takes at most {max} points, use a piecewise method"
    )]
    TooManyPoints {
        /// Number of points given.
        points: usize,
        /// The largest number of points accepted.
        max: usize,
    },
    /// The single polynomial through these points (at most
    /// [`MAX_POLYNOMIAL_POINTS`](crate::MAX_POLYNOMIAL_POINTS)) cannot be computed accurately:
    /// its coefficients are so much larger than the values that rounding misses the
    /// interpolation or end conditions by more than 1e-9 of the values, or its system is
    /// numerically singular.
    #[error("{}", ill_conditioned(*.points, *.miss))]
    IllConditioned {
        /// Number of points given.
        points: usize,
        /// How far rounding misses the worst condition, relative to the values involved
        /// (infinite when the system is numerically singular).
        miss: f64,
    },
    /// A joint cannot reach its goal state in exactly the requested duration.
    #[error(
        "the goal cannot be reached in exactly {} s under the limits",
        Num(*.duration)
    )]
    DurationUnreachable {
        /// The requested duration.
        duration: f64,
    },
    /// Phase synchronisation (a straight line in joint space) needs start and goal
    /// velocities proportional to the displacement; this list is not.
    #[error(
        "phase synchronisation needs the {field} to be proportional to the displacement (for example zero)"
    )]
    NotPhaseSynchronizable {
        /// The list that is not proportional (`start velocity` or `goal velocity`).
        field: &'static str,
    },
    /// Phase synchronisation with a start velocity above a joint's velocity limit: on the
    /// straight line every joint brakes at the pace of the most constrained one, so this
    /// joint would stay above its limit longer than braking at its own acceleration.
    #[error(
        "phase synchronisation would brake joint {} from its start velocity {} down to its limit {} more slowly than the joint can (the straight line sets the pace)",
        joint + 1,
        Num(*.velocity),
        Num(*.vmax)
    )]
    StartAboveLimit {
        /// The joint (0-based; messages number joints from 1).
        joint: usize,
        /// Its start velocity.
        velocity: f64,
        /// Its velocity limit.
        vmax: f64,
    },
    /// A guard zone's interval is empty or reversed.
    #[error(
        "zone {index} from {} to {} is not a valid path interval",
        Num(*.start),
        Num(*.end)
    )]
    InvalidZone {
        /// Index of the zone.
        index: usize,
        /// Start of the interval (path distance).
        start: f64,
        /// End of the interval (path distance).
        end: f64,
    },
    /// A waypoint coordinate is NaN or infinite.
    #[error(
        "waypoint {} joint {} must be finite, got {}",
        waypoint + 1,
        joint + 1,
        Num(*.value)
    )]
    NonFiniteWaypoint {
        /// Index of the waypoint (0-based; messages number waypoints and joints from 1).
        waypoint: usize,
        /// Index of the joint (0-based).
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// An error that concerns one joint of a multi-joint request.
    #[error("joint {}: {source}", joint + 1)]
    Joint {
        /// Index of the joint (0-based; the message numbers joints from 1).
        joint: usize,
        /// The error of that joint.
        source: Box<TrajectoryError>,
    },
}

impl TrajectoryError {
    /// Wraps `self` as the error of joint `joint`.
    pub fn for_joint(self, joint: usize) -> Self {
        TrajectoryError::Joint {
            joint,
            source: Box::new(self),
        }
    }

    /// The innermost error, without the [`TrajectoryError::Joint`] wrappers.
    pub fn root(&self) -> &TrajectoryError {
        match self {
            TrajectoryError::Joint { source, .. } => source.root(),
            other => other,
        }
    }
}

/// Whether `law` is a usable time law ending at `(qf, vf)`: every coefficient finite (else
/// [`TrajectoryError::Precision`] with the end it would reach), position and velocity
/// continuous at every break ([`TrajectoryError::Discontinuity`]), and the end met
/// ([`meets_end`]), both to 1e-9 relative to the positions (`q_scale`) and velocities
/// (`v_scale`) involved, each at least 1 (a jump at a break may also be as large as what the
/// law's own velocity and acceleration give over two steps of `f64` at the break's time: a
/// break rounded to that time, at t = 1.7e9 say, moves by up to one). Laws built from values too far apart in magnitude
/// (a velocity whose square overflows, a blend duration that underflows) fail it.
pub(crate) fn sound(
    law: &crate::Piecewise,
    end: (f64, f64),
    (q_scale, v_scale): (f64, f64),
) -> Result<(), TrajectoryError> {
    use crate::Profile;
    use crate::piecewise::eval;
    if law
        .pieces()
        .iter()
        .any(|p| p.coefficients.iter().any(|c| !c.is_finite()))
    {
        let s = law.sample(law.end_time());
        return Err(TrajectoryError::Precision {
            position: s.position,
            velocity: s.velocity,
        });
    }
    let (qtol, vtol) = (1e-9 * q_scale.abs().max(1.0), 1e-9 * v_scale.abs().max(1.0));
    for p in law.pieces() {
        // a piece too short for the resolution of its start time is never sampled: the law
        // jumps from its start state to its end state between two representable times. That
        // is what the piece itself does at a finer time scale (a short ramp at the end of a
        // long motion, say), within its own velocity and acceleration across one step of
        // the time (`tick`); refused only beyond that (coefficients that do not describe
        // the jump)
        let start = law.absolute_start(p);
        if p.duration > 0.0 && start + p.duration == start {
            let before = eval(&p.coefficients, 0.0);
            let after = eval(&p.coefficients, p.duration);
            let tick = start.next_up() - start;
            let (dq, dv) = jump(before, after);
            if !within_a_tick(before, after, tick, (qtol, vtol)) {
                return Err(TrajectoryError::Discontinuity {
                    time: start,
                    position_jump: dq,
                    velocity_jump: dv,
                });
            }
        }
    }
    for w in law.pieces().windows(2) {
        let before = eval(&w[0].coefficients, w[0].duration);
        let after = eval(&w[1].coefficients, 0.0);
        let (dq, dv) = jump(before, after);
        // a break is sampled at absolute times, resolved by `f64` to `tick` there (2.4e-7 s
        // at t = 1.7e9; the pieces themselves are placed relative to the start): pieces that meet at the exact break time meet at the
        // rounded one within what the law's velocity and acceleration on either side give
        // over a step of the time, which no sample can tell apart from continuity; refused
        // only beyond that (below 1e-9 of the values whenever the times are small)
        let t = law.absolute_start(&w[1]);
        let tick = (t.next_up() - t).max(t - t.next_down());
        if !within_a_tick(before, after, tick, (qtol, vtol)) {
            return Err(TrajectoryError::Discontinuity {
                time: t,
                position_jump: dq,
                velocity_jump: dv,
            });
        }
    }
    meets_end(law, end, (q_scale, v_scale))
}

/// The position and velocity jumps between two states `[q, v, a, j]`.
fn jump(before: [f64; 4], after: [f64; 4]) -> (f64, f64) {
    ((after[0] - before[0]).abs(), (after[1] - before[1]).abs())
}

/// Whether the jump from `before` to `after` (states `[q, v, a, j]`) is within the tolerances
/// `(qtol, vtol)`, or within what the larger velocity and acceleration of the two give over
/// two steps `tick` of the time there (see [`sound`]).
fn within_a_tick(before: [f64; 4], after: [f64; 4], tick: f64, (qtol, vtol): (f64, f64)) -> bool {
    let (dq, dv) = jump(before, after);
    let speed = before[1].abs().max(after[1].abs());
    let accel = before[2].abs().max(after[2].abs());
    dq <= qtol.max(2.0 * speed * tick) && dv <= vtol.max(2.0 * accel * tick)
}

/// Whether `law` meets its end conditions `(qf, vf)` at its end, to 1e-9 relative to the
/// positions (`q_scale`, at least 1) and to the velocities (`v_scale`, at least 1) involved: values far apart in magnitude (a huge duration whose
/// coefficients underflow, a start velocity whose square overflows) give a law that misses
/// them, or that is not finite, which is refused rather than returned.
pub(crate) fn meets_end(
    law: &crate::Piecewise,
    (qf, vf): (f64, f64),
    (q_scale, v_scale): (f64, f64),
) -> Result<(), TrajectoryError> {
    use crate::Profile;
    let end = law.sample(law.end_time());
    let ok = law.end_time().is_finite()
        && (end.position - qf).abs() <= 1e-9 * q_scale.abs().max(1.0)
        && (end.velocity - vf).abs() <= 1e-9 * v_scale.abs().max(1.0);
    if ok {
        Ok(())
    } else {
        Err(TrajectoryError::Precision {
            position: end.position,
            velocity: end.velocity,
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, TrajectoryError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TrajectoryError::NonFinite { field, value })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, TrajectoryError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(TrajectoryError::NotPositive { field, value })
    }
}

/// `cube` for 3, `fifth power` for 5 (`N-th power` otherwise), for messages.
fn power_name(power: i32) -> String {
    match power {
        2 => "square".into(),
        3 => "cube".into(),
        5 => "fifth power".into(),
        n => format!("{n}-th power"),
    }
}

/// Checks that `duration`'s `power`-th power, which a polynomial law's coefficients divide
/// by, is finite ([`TrajectoryError::DurationTooLong`] when it overflows).
pub(crate) fn polynomial_duration(duration: f64, power: i32) -> Result<(), TrajectoryError> {
    if duration.powi(power).is_finite() {
        Ok(())
    } else {
        // the longest duration whose power is finite (the root, moved to the last float
        // whose power does not overflow)
        let mut max = f64::MAX.powf(1.0 / f64::from(power));
        while !max.powi(power).is_finite() {
            max = max.next_down();
        }
        while max.next_up().powi(power).is_finite() {
            max = max.next_up();
        }
        Err(TrajectoryError::DurationTooLong {
            duration,
            power,
            max,
        })
    }
}

/// Checks `t0 < tf`, both finite, and returns `tf - t0`
/// ([`TrajectoryError::DurationOverflow`] when that difference overflows).
pub(crate) fn interval(t0: f64, tf: f64) -> Result<f64, TrajectoryError> {
    finite("t0", t0)?;
    finite("tf", tf)?;
    let d = tf - t0;
    if !(tf > t0 && d > 0.0) {
        Err(TrajectoryError::InvalidTimeInterval { t0, tf })
    } else if !d.is_finite() {
        Err(TrajectoryError::DurationOverflow { t0, tf })
    } else {
        Ok(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_one_lowercase_sentence() {
        let e = TrajectoryError::SpeedOutOfRange {
            speed: 30.0,
            min: 40.0,
            max: 80.0,
        };
        assert_eq!(
            e.to_string(),
            "cruise speed 30 is outside the allowed range (40, 80]"
        );
        let j = e.clone().for_joint(2);
        assert_eq!(
            j.to_string(),
            "joint 3: cruise speed 30 is outside the allowed range (40, 80]"
        );
        assert_eq!(j.root(), &e);
    }

    #[test]
    fn checks() {
        assert!(finite("q0", f64::NAN).is_err());
        assert!(positive("amax", 0.0).is_err());
        assert!(positive("amax", -1.0).is_err());
        assert_eq!(interval(1.0, 3.0), Ok(2.0));
        assert!(interval(1.0, 1.0).is_err());
        assert_eq!(
            interval(-f64::MAX, f64::MAX),
            Err(TrajectoryError::DurationOverflow {
                t0: -f64::MAX,
                tf: f64::MAX
            })
        );
    }

    /// A jump at a break is judged against what the law does over the rounding of the
    /// break's time: a law whose breaks moved by a step of `f64` at t = 1.7e9 is sound, one
    /// that jumps by more is still refused, and so is the same jump at small times.
    #[test]
    fn jumps_at_breaks_are_judged_against_the_time_resolution() {
        use crate::piecewise::Piecewise;
        let law = |t0: f64, jump: f64| {
            // 0 -> 1 at speed 1 over [t0, t0 + 1], then holding; the hold starts `jump` off
            let (b, tf) = (t0 + 1.0, t0 + 2.0);
            Piecewise::from_spans(vec![
                (t0, b, vec![0.0, 1.0]),
                (b, tf, vec![1.0 + jump, 1.0]),
            ])
        };
        for (t0, jump, ok) in [
            (1.7e9, 6e-8, true),
            (1.7e9, 2e-7, true),
            (1.7e9, 1e-6, false),
            (1.7e9, 1e-3, false),
            (0.0, 6e-8, false),
            (0.0, 5e-10, true),
        ] {
            let r = sound(&law(t0, jump), (2.0 + jump, 1.0), (2.0, 1.0));
            assert_eq!(r.is_ok(), ok, "t0 {t0}, jump {jump}: {r:?}");
            if !ok {
                assert!(
                    matches!(r, Err(TrajectoryError::Discontinuity { .. })),
                    "{r:?}"
                );
            }
        }
    }

    /// Extreme values are written compactly, never with hundreds of digits.
    #[test]
    fn numbers_in_messages_are_compact() {
        let e = interval(-1e308, 1e308).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the duration tf - t0 = 1e308 - (-1e308) overflows"
        );
        let e = TrajectoryError::AccelerationTooLow {
            acceleration: 1e-300,
            min: 2.5e300,
        };
        assert_eq!(
            e.to_string(),
            "acceleration 1e-300 is too low, at least 2.5e300 is needed"
        );
        assert_eq!(
            positive("amax", -1e300).unwrap_err().to_string(),
            "amax must be positive, got -1e300"
        );
        assert_eq!(Num(0.1 + 0.2).to_string(), "0.30000000000000004");
        assert_eq!(Num(f64::INFINITY).to_string(), "inf");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert_eq!(Num(-1.5e-7).to_string(), "-1.5e-7");
    }
}
