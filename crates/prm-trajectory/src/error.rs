//! The error type of every fallible constructor in this crate.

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
    /// A number that must be finite is NaN or infinite.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// The parameter name (`q0`, `tf`, `vmax`, …).
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A limit or other quantity that must be strictly positive is not.
    #[error("{field} must be positive, got {value}")]
    NotPositive {
        /// The parameter name (`vmax`, `amax`, `acceleration`, …).
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A quantity that must not be negative is.
    #[error("{field} must not be negative, got {value}")]
    Negative {
        /// The parameter name (`tolerance`, …).
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The final time is not after the start time.
    #[error("final time tf = {tf} must be greater than start time t0 = {t0}")]
    InvalidTimeInterval {
        /// Start time.
        t0: f64,
        /// Final time.
        tf: f64,
    },
    /// The LSPB cruise speed is outside `(|qf - q0| / T, 2 |qf - q0| / T]` (textbook eq. 5.73).
    #[error("cruise speed {speed} is outside the allowed range ({min}, {max}]")]
    SpeedOutOfRange {
        /// The requested cruise speed (magnitude).
        speed: f64,
        /// Exclusive lower bound `|qf - q0| / T`.
        min: f64,
        /// Inclusive upper bound `2 |qf - q0| / T`.
        max: f64,
    },
    /// The acceleration is too low to complete the motion in the given time.
    #[error("acceleration {acceleration} is too low, at least {min} is needed")]
    AccelerationTooLow {
        /// The requested acceleration (magnitude).
        acceleration: f64,
        /// The smallest acceleration that works.
        min: f64,
    },
    /// A required final velocity is above the velocity limit, so no profile can respect both.
    #[error("{field} = {value} exceeds the velocity limit {limit}")]
    VelocityAboveLimit {
        /// The parameter name (`vf`).
        field: &'static str,
        /// The requested velocity.
        value: f64,
        /// The velocity limit.
        limit: f64,
    },
    /// Two lists that must have the same length do not.
    #[error("{field} has {found} values but {expected} were expected")]
    DimensionMismatch {
        /// The list with the wrong length.
        field: &'static str,
        /// The expected length.
        expected: usize,
        /// The actual length.
        found: usize,
    },
    /// Via-point times are not strictly increasing.
    #[error("time {time} of point {index} must be greater than the previous time {previous}")]
    TimesNotIncreasing {
        /// Index of the offending point.
        index: usize,
        /// Time of the previous point.
        previous: f64,
        /// Time of the offending point.
        time: f64,
    },
    /// Too few points for the requested method.
    #[error("{found} points were given but at least {needed} are needed")]
    TooFewPoints {
        /// Number of points given.
        found: usize,
        /// Number of points needed.
        needed: usize,
    },
    /// A single polynomial through this many points would be numerically ill-conditioned.
    #[error(
        "one polynomial through {points} points is ill-conditioned, use at most {max} points or a piecewise method"
    )]
    IllConditioned {
        /// Number of points given.
        points: usize,
        /// The largest number of points accepted.
        max: usize,
    },
    /// A joint cannot reach its goal state in exactly the requested duration.
    #[error("the goal cannot be reached in exactly {duration} s under the limits")]
    DurationUnreachable {
        /// The requested duration.
        duration: f64,
    },
    /// A guard zone's interval is empty or reversed.
    #[error("zone {index} from {start} to {end} is not a valid path interval")]
    InvalidZone {
        /// Index of the zone.
        index: usize,
        /// Start of the interval (path distance).
        start: f64,
        /// End of the interval (path distance).
        end: f64,
    },
    /// A waypoint coordinate is NaN or infinite.
    #[error("waypoint {waypoint} joint {joint} must be finite, got {value}")]
    NonFiniteWaypoint {
        /// Index of the waypoint.
        waypoint: usize,
        /// Index of the joint.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// An error that concerns one joint of a multi-joint request.
    #[error("joint {joint}: {source}")]
    Joint {
        /// Index of the joint (0-based).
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

/// Checks that `value` is finite.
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

/// Checks `t0 < tf`, both finite, and returns `tf - t0`.
pub(crate) fn interval(t0: f64, tf: f64) -> Result<f64, TrajectoryError> {
    finite("t0", t0)?;
    finite("tf", tf)?;
    let d = tf - t0;
    if tf > t0 && d > 0.0 && d.is_finite() {
        Ok(d)
    } else {
        Err(TrajectoryError::InvalidTimeInterval { t0, tf })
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
            "joint 2: cruise speed 30 is outside the allowed range (40, 80]"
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
        assert!(interval(-f64::MAX, f64::MAX).is_err());
    }
}
