//! The [`Profile`] trait, the sampled [`JointState`], per-joint [`Limits`] and [`Extrema`].

use crate::error::{TrajectoryError, positive};

/// Position, velocity, acceleration and jerk at one instant.
///
/// `JointState<f64>` is the state of one joint (returned by [`Profile::sample`]);
/// `JointState` (= `JointState<Vec<f64>>`) is the state of all joints of a robot, one entry
/// per joint (returned by [`JointTrajectory::sample`](crate::JointTrajectory::sample)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointState<T = Vec<f64>> {
    /// Position `q(t)`.
    pub position: T,
    /// Velocity `q̇(t)`.
    pub velocity: T,
    /// Acceleration `q̈(t)`.
    pub acceleration: T,
    /// Jerk (third derivative); zero inside parabolic pieces, and the one-sided value at a
    /// break where it is not defined.
    pub jerk: T,
}

/// A closed interval `[min, max]` of values taken by a quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bounds {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Bounds {
    /// The empty interval (`min = +inf`, `max = -inf`), the neutral element of [`Bounds::include`].
    pub const EMPTY: Bounds = Bounds {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
    };

    /// Widens the interval to contain `value`.
    pub fn include(&mut self, value: f64) {
        self.min = self.min.min(value);
        self.max = self.max.max(value);
    }

    /// The largest magnitude, `max(|min|, |max|)`.
    pub fn abs_max(&self) -> f64 {
        self.min.abs().max(self.max.abs())
    }
}

/// The range of position, velocity and acceleration over a whole profile.
///
/// Computed analytically (endpoints of every polynomial piece plus the real roots of the
/// next derivative), so tests can prove that limits are never exceeded.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Extrema {
    /// Range of the position.
    pub position: Bounds,
    /// Range of the velocity.
    pub velocity: Bounds,
    /// Range of the acceleration.
    pub acceleration: Bounds,
}

/// A time law for one joint: where it is at any time `t`.
///
/// Implemented by [`Cubic`](crate::Cubic), [`Quintic`](crate::Quintic), [`Lspb`](crate::Lspb),
/// [`BangBang`](crate::BangBang) and the general [`Piecewise`](crate::Piecewise) polynomial.
/// Outside `[start_time, end_time]` a profile holds its end state: `sample(t)` for
/// `t < start_time` returns the start state, for `t > end_time` the final state. At a NaN
/// time every field of the sample is NaN (no state is pretended).
///
/// Times inside a profile are relative to its start: the motion at `t` is the law at
/// `t - start_time`, so its shape does not depend on the magnitude of the start time.
pub trait Profile {
    /// Start time `t0`.
    fn start_time(&self) -> f64;
    /// Duration (zero for a constant profile): computed in time relative to the start, so
    /// it is the same for any `t0`, and `end_time` is `t0 + duration` rounded (or the `tf`
    /// the constructor was given).
    fn duration(&self) -> f64;
    /// End time `tf = t0 + duration`.
    fn end_time(&self) -> f64 {
        self.start_time() + self.duration()
    }
    /// The state at time `t` (clamped to `[t0, tf]`; every field NaN for a NaN `t`).
    fn sample(&self, t: f64) -> JointState<f64>;
    /// The range of position, velocity and acceleration over `[t0, tf]`.
    fn extrema(&self) -> Extrema;
}

/// Velocity and acceleration limits of one joint (symmetric: `|q̇| <= vmax`, `|q̈| <= amax`).
///
/// `vmax` may be `f64::INFINITY` (acceleration limit only, the textbook's bang-bang case);
/// `amax` must be finite.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Limits {
    /// Velocity limit, `> 0` (may be infinite).
    pub vmax: f64,
    /// Acceleration limit, `> 0` and finite.
    pub amax: f64,
}

impl Default for Limits {
    /// One unit per second and one unit per second squared.
    fn default() -> Self {
        Limits {
            vmax: 1.0,
            amax: 1.0,
        }
    }
}

impl Limits {
    /// Limits `|q̇| <= vmax`, `|q̈| <= amax` (not validated; see [`Limits::validate`]).
    pub const fn new(vmax: f64, amax: f64) -> Self {
        Limits { vmax, amax }
    }

    /// Acceleration limit only (`vmax = inf`).
    pub const fn acceleration(amax: f64) -> Self {
        Limits {
            vmax: f64::INFINITY,
            amax,
        }
    }

    /// The same limits with another velocity limit.
    pub const fn with_vmax(self, vmax: f64) -> Self {
        Limits { vmax, ..self }
    }

    /// Checks `vmax > 0` (finite or `+inf`) and `0 < amax < inf`.
    ///
    /// # Errors
    /// [`TrajectoryError::NotPositive`] or [`TrajectoryError::NonFinite`] naming the field.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        if self.vmax.is_nan() {
            return Err(TrajectoryError::NonFinite {
                field: "vmax",
                value: self.vmax,
            });
        }
        if self.vmax <= 0.0 {
            return Err(TrajectoryError::NotPositive {
                field: "vmax",
                value: self.vmax,
            });
        }
        positive("amax", self.amax)?;
        Ok(())
    }

    /// Elementwise minimum of two limits (the stricter of both).
    pub fn min(&self, other: &Limits) -> Limits {
        Limits {
            vmax: self.vmax.min(other.vmax),
            amax: self.amax.min(other.amax),
        }
    }
}

/// Implements [`Profile`] and `From<$ty> for Piecewise` for a profile type with fields `t0`,
/// `tf` and `law: Piecewise`, delegating sampling and extrema to the piecewise law.
macro_rules! piecewise_profile {
    ($ty:ty) => {
        impl $crate::profile::Profile for $ty {
            fn start_time(&self) -> f64 {
                self.t0
            }
            fn duration(&self) -> f64 {
                $crate::profile::Profile::duration(&self.law)
            }
            fn end_time(&self) -> f64 {
                self.tf
            }
            fn sample(&self, t: f64) -> $crate::profile::JointState<f64> {
                $crate::profile::Profile::sample(&self.law, t)
            }
            fn extrema(&self) -> $crate::profile::Extrema {
                $crate::profile::Profile::extrema(&self.law)
            }
        }

        impl From<$ty> for $crate::piecewise::Piecewise {
            fn from(p: $ty) -> Self {
                p.law
            }
        }
    };
}
pub(crate) use piecewise_profile;

/// A law read from storage (serde), checked as its constructor checks it: `rebuilt` is what
/// the constructor builds from the stored law's defining inputs (start and end states,
/// times, ...), and the stored law is accepted only if it is exactly that (every derived
/// field included: the constructors are deterministic, so a law written reads back equal).
/// The error names the law (`what`), its defining inputs (`inputs`) and, when the
/// constructor refuses them, why.
#[cfg(feature = "serde")]
pub(crate) fn as_rebuilt<T: PartialEq>(
    what: &str,
    inputs: &str,
    stored: T,
    rebuilt: Result<T, TrajectoryError>,
) -> Result<T, String> {
    match rebuilt {
        Err(e) => Err(format!("the stored {what} is invalid: {e}")),
        Ok(r) if r == stored => Ok(r),
        Ok(_) => Err(format!(
            "the stored {what} is not the one its {inputs} give: its other fields disagree with them"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_validate() {
        assert!(Limits::new(1.0, 2.0).validate().is_ok());
        assert!(Limits::acceleration(2.0).validate().is_ok());
        assert!(Limits::new(0.0, 2.0).validate().is_err());
        assert!(Limits::new(1.0, f64::INFINITY).validate().is_err());
        assert!(Limits::new(f64::NAN, 1.0).validate().is_err());
        assert_eq!(
            Limits::new(1.0, -2.0).validate().unwrap_err().to_string(),
            "amax must be positive, got -2"
        );
    }

    #[test]
    fn bounds() {
        let mut b = Bounds::EMPTY;
        b.include(-3.0);
        b.include(2.0);
        assert_eq!(b.abs_max(), 3.0);
    }
}
