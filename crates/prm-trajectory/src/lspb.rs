//! Linear segments with parabolic blends (textbook §5.6.1.3, eq. 5.57–5.73).

use crate::error::{TrajectoryError, finite, interval, positive};
use crate::piecewise::Piecewise;
#[cfg(test)]
use crate::profile::Profile;

/// An LSPB (trapezoidal velocity) profile from rest at `q0` to rest at `qf` over `[t0, tf]`:
/// a parabolic blend of duration `tb`, a linear segment at the cruise velocity `V`, and a
/// symmetric blend down to rest.
///
/// A zero move (`q0 == qf`) is a valid constant profile with `tb = 0` and `V = 0`.
///
/// # Examples
/// Textbook Figure 5.17: 0 → 40 in one second with `V = 60` has blend time `tb = 1/3`.
/// ```
/// use prm_trajectory::{Lspb, Profile};
/// let l = Lspb::new(0.0, 40.0, 0.0, 1.0, 60.0)?;
/// assert!((l.blend_time() - 1.0 / 3.0).abs() < 1e-12);
/// assert!((l.acceleration() - 180.0).abs() < 1e-9);
/// assert_eq!(l.sample(1.0).position, 40.0);
/// // Outside the allowed range (40, 80] the constructor says so:
/// let e = Lspb::new(0.0, 40.0, 0.0, 1.0, 90.0).unwrap_err();
/// assert_eq!(e.to_string(), "cruise speed 90 is outside the allowed range (40, 80]");
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Lspb {
    t0: f64,
    tf: f64,
    velocity: f64,
    acceleration: f64,
    blend_time: f64,
    law: Piecewise,
}

impl Lspb {
    /// LSPB with cruise speed `speed` (its magnitude is used; the direction comes from `q0`
    /// and `qf`).
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`], [`TrajectoryError::InvalidTimeInterval`], and
    /// [`TrajectoryError::SpeedOutOfRange`] unless `|qf - q0| / T < |V| <= 2 |qf - q0| / T`
    /// with `T = tf - t0` (eq. 5.73, for moves in either direction).
    pub fn new(q0: f64, qf: f64, t0: f64, tf: f64, speed: f64) -> Result<Self, TrajectoryError> {
        finite("q0", q0)?;
        finite("qf", qf)?;
        finite("V", speed)?;
        let d = interval(t0, tf)?;
        let h = qf - q0;
        if h == 0.0 {
            return Ok(Lspb::constant(q0, t0, tf));
        }
        let v = speed.abs();
        let (min, max) = (h.abs() / d, 2.0 * h.abs() / d);
        if !(v > min && v <= max) {
            return Err(TrajectoryError::SpeedOutOfRange { speed: v, min, max });
        }
        let tb = (d - h.abs() / v).clamp(0.0, 0.5 * d);
        if tb <= 0.0 {
            return Err(TrajectoryError::SpeedOutOfRange { speed: v, min, max });
        }
        Ok(Lspb::build(q0, qf, t0, tf, tb, v))
    }

    /// LSPB whose blends use the acceleration magnitude `acceleration` (the cruise speed
    /// follows: `V = a tb` with `tb (T - tb) = |qf - q0| / a`).
    ///
    /// # Errors
    /// [`TrajectoryError::NotPositive`] for `acceleration <= 0`,
    /// [`TrajectoryError::AccelerationTooLow`] when `a < 4 |qf - q0| / T²` (the move cannot be
    /// completed in time), plus those of [`Lspb::new`].
    pub fn with_acceleration(
        q0: f64,
        qf: f64,
        t0: f64,
        tf: f64,
        acceleration: f64,
    ) -> Result<Self, TrajectoryError> {
        finite("q0", q0)?;
        finite("qf", qf)?;
        positive("acceleration", acceleration)?;
        let d = interval(t0, tf)?;
        let h = qf - q0;
        if h == 0.0 {
            return Ok(Lspb::constant(q0, t0, tf));
        }
        let a = acceleration;
        let min = 4.0 * h.abs() / (d * d);
        if a < min {
            return Err(TrajectoryError::AccelerationTooLow {
                acceleration: a,
                min,
            });
        }
        let disc = (d * d - 4.0 * h.abs() / a).max(0.0);
        let tb = (2.0 * h.abs() / a / (d + disc.sqrt())).min(0.5 * d);
        let v = h.abs() / (d - tb);
        Ok(Lspb::build(q0, qf, t0, tf, tb, v))
    }

    fn constant(q0: f64, t0: f64, tf: f64) -> Self {
        Lspb {
            t0,
            tf,
            velocity: 0.0,
            acceleration: 0.0,
            blend_time: 0.0,
            law: Piecewise::from_pieces(t0, vec![(tf - t0, vec![q0])]),
        }
    }

    fn build(q0: f64, qf: f64, t0: f64, tf: f64, tb: f64, v: f64) -> Self {
        let d = tf - t0;
        let s = (qf - q0).signum();
        let a = v / tb;
        let cruise = (d - 2.0 * tb).max(0.0);
        let law = Piecewise::from_pieces(
            t0,
            vec![
                (tb, vec![q0, 0.0, 0.5 * s * a]),
                (cruise, vec![q0 + 0.5 * s * v * tb, s * v]),
                (tb, vec![qf - 0.5 * s * v * tb, s * v, -0.5 * s * a]),
            ],
        );
        Lspb {
            t0,
            tf,
            velocity: s * v,
            acceleration: a,
            blend_time: tb,
            law,
        }
    }

    /// Blend duration `tb` (time from `t0` to the end of the first blend).
    pub fn blend_time(&self) -> f64 {
        self.blend_time
    }

    /// Signed cruise velocity `V` (negative for a move towards smaller values).
    pub fn velocity(&self) -> f64 {
        self.velocity
    }

    /// Blend acceleration magnitude `α = |V| / tb`.
    pub fn acceleration(&self) -> f64 {
        self.acceleration
    }
}

crate::profile::piecewise_profile!(Lspb);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_blend_time() {
        let l = Lspb::new(0.0, 40.0, 0.0, 1.0, 60.0).unwrap();
        assert!((l.blend_time() - 1.0 / 3.0).abs() < 1e-15);
        assert!((l.sample(0.5).position - 20.0).abs() < 1e-12);
        assert!((l.extrema().velocity.max - 60.0).abs() < 1e-12);
    }

    #[test]
    fn negative_move_and_range() {
        let l = Lspb::new(40.0, 0.0, 0.0, 1.0, 60.0).unwrap();
        assert_eq!(l.velocity(), -60.0);
        assert!((l.sample(1.0).position).abs() < 1e-12);
        assert!(Lspb::new(40.0, 0.0, 0.0, 1.0, 40.0).is_err());
        assert!(Lspb::new(40.0, 0.0, 0.0, 1.0, 80.0).is_ok());
    }

    #[test]
    fn zero_move_is_constant() {
        let l = Lspb::new(5.0, 5.0, 0.0, 2.0, 1.0).unwrap();
        assert_eq!(l.duration(), 2.0);
        assert_eq!(l.sample(1.0).position, 5.0);
        assert_eq!(l.sample(1.0).velocity, 0.0);
    }

    #[test]
    fn from_acceleration() {
        let l = Lspb::with_acceleration(0.0, 40.0, 0.0, 1.0, 180.0).unwrap();
        assert!((l.blend_time() - 1.0 / 3.0).abs() < 1e-12);
        assert!((l.velocity() - 60.0).abs() < 1e-9);
        let e = Lspb::with_acceleration(0.0, 40.0, 0.0, 1.0, 100.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "acceleration 100 is too low, at least 160 is needed"
        );
        // exactly the minimum: bang-bang
        let b = Lspb::with_acceleration(0.0, 40.0, 0.0, 1.0, 160.0).unwrap();
        assert!((b.blend_time() - 0.5).abs() < 1e-12);
    }
}
