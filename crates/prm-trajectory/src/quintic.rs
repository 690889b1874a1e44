//! Quintic polynomial trajectories (textbook §5.6.1.2, eq. 5.55).

use crate::error::{TrajectoryError, finite, interval};
use crate::piecewise::Piecewise;
#[cfg(test)]
use crate::profile::Profile;

/// Position, velocity and acceleration of one joint at an end of a motion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Endpoint {
    /// Position.
    pub position: f64,
    /// Velocity.
    pub velocity: f64,
    /// Acceleration.
    pub acceleration: f64,
}

impl Endpoint {
    /// The endpoint `(position, velocity, acceleration)`.
    pub const fn new(position: f64, velocity: f64, acceleration: f64) -> Self {
        Endpoint {
            position,
            velocity,
            acceleration,
        }
    }

    /// At rest at `position`.
    pub const fn rest(position: f64) -> Self {
        Endpoint::new(position, 0.0, 0.0)
    }

    fn check(&self, which: [&'static str; 3]) -> Result<(), TrajectoryError> {
        finite(which[0], self.position)?;
        finite(which[1], self.velocity)?;
        finite(which[2], self.acceleration)?;
        Ok(())
    }
}

/// Coefficients (in local time) of the quintic segment between two endpoints over `d`.
pub(crate) fn quintic_coefficients(s: &Endpoint, e: &Endpoint, d: f64) -> [f64; 6] {
    let h = e.position - s.position;
    let (v0, vf, a0, af) = (s.velocity, e.velocity, s.acceleration, e.acceleration);
    let d2 = d * d;
    let d3 = d2 * d;
    [
        s.position,
        v0,
        0.5 * a0,
        (20.0 * h - (8.0 * vf + 12.0 * v0) * d - (3.0 * a0 - af) * d2) / (2.0 * d3),
        (-30.0 * h + (14.0 * vf + 16.0 * v0) * d + (3.0 * a0 - 2.0 * af) * d2) / (2.0 * d3 * d),
        (12.0 * h - 6.0 * (vf + v0) * d + (af - a0) * d2) / (2.0 * d3 * d2),
    ]
}

/// A quintic `q(t) = a0 + … + a5 τ⁵` with `τ = t - t0`, matching position, velocity and
/// acceleration at both ends (no impulsive jerk at the ends).
///
/// # Examples
/// Textbook example 5.8: 0 → 40 in 2 s with zero end velocities and accelerations.
/// ```
/// use prm_trajectory::{Endpoint, Profile, Quintic};
/// let q = Quintic::new(Endpoint::rest(0.0), Endpoint::rest(40.0), 0.0, 2.0)?;
/// assert_eq!(q.coefficients(), [0.0, 0.0, 0.0, 50.0, -37.5, 7.5]);
/// assert_eq!(q.sample(1.0).position, 20.0);
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawQuintic"))]
pub struct Quintic {
    t0: f64,
    tf: f64,
    coefficients: [f64; 6],
    law: Piecewise,
}

/// A [`Quintic`] as stored, checked when read (serde): rebuilt by [`Quintic::new`] from its
/// start (its first three coefficients), its end (the end of its law), `t0` and `tf`, it
/// must be exactly the stored one.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawQuintic {
    t0: f64,
    tf: f64,
    coefficients: [f64; 6],
    law: Piecewise,
}

#[cfg(feature = "serde")]
impl TryFrom<RawQuintic> for Quintic {
    type Error = String;

    fn try_from(raw: RawQuintic) -> Result<Self, String> {
        use crate::profile::Profile;
        let e = raw.law.sample(raw.law.end_time());
        let [q0, v0, half_a0, ..] = raw.coefficients;
        let rebuilt = Quintic::new(
            Endpoint::new(q0, v0, 2.0 * half_a0),
            Endpoint::new(e.position, e.velocity, e.acceleration),
            raw.t0,
            raw.tf,
        );
        let stored = Quintic {
            t0: raw.t0,
            tf: raw.tf,
            coefficients: raw.coefficients,
            law: raw.law,
        };
        crate::profile::as_rebuilt(
            "quintic",
            "start (first coefficients), end (law's end), t0 and tf",
            stored,
            rebuilt,
        )
    }
}

impl Quintic {
    /// The quintic from `start` at `t0` to `end` at `tf`.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] for a non-finite value,
    /// [`TrajectoryError::InvalidTimeInterval`] unless `tf > t0`,
    /// [`TrajectoryError::DurationTooLong`] when the fifth power of `tf - t0` overflows.
    pub fn new(start: Endpoint, end: Endpoint, t0: f64, tf: f64) -> Result<Self, TrajectoryError> {
        start.check(["q0", "v0", "a0"])?;
        end.check(["qf", "vf", "af"])?;
        let d = interval(t0, tf)?;
        crate::error::polynomial_duration(d, 5)?;
        let coefficients = quintic_coefficients(&start, &end, d);
        if coefficients.iter().any(|c| !c.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                field: "coefficient",
                value: f64::INFINITY,
            });
        }
        let law = Piecewise::from_spans(vec![(t0, tf, coefficients.to_vec())]);
        let q_scale = start.position.abs().max(end.position.abs());
        // the velocities involved include the mean one, |qf - q0| / d, and those the end
        // accelerations give over the interval: their rounding is what the end carries
        let mean = ((end.position - start.position) / d).abs();
        let from_accelerations = start.acceleration.abs().max(end.acceleration.abs()) * d;
        let v_scale = start
            .velocity
            .abs()
            .max(end.velocity.abs())
            .max(mean)
            .max(from_accelerations);
        crate::error::meets_end(&law, (end.position, end.velocity), (q_scale, v_scale))?;
        // the last sample is exactly the requested end, not the rounded polynomial
        let law = law.ending_at(tf, end.position, end.velocity, Some(end.acceleration));
        Ok(Quintic {
            t0,
            tf,
            coefficients,
            law,
        })
    }

    /// `[a0, …, a5]` in local time `τ = t - t0`.
    pub fn coefficients(&self) -> [f64; 6] {
        self.coefficients
    }
}

crate::profile::piecewise_profile!(Quintic);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_example() {
        let q = Quintic::new(Endpoint::rest(0.0), Endpoint::rest(40.0), 0.0, 2.0).unwrap();
        assert_eq!(q.coefficients(), [0.0, 0.0, 0.0, 50.0, -37.5, 7.5]);
        let s = q.sample(2.0);
        assert!((s.position - 40.0).abs() < 1e-12);
        assert!(s.velocity.abs() < 1e-12 && s.acceleration.abs() < 1e-12);
        // peak velocity 15/8 * 40 / 2 = 37.5 at mid time
        assert!((q.extrema().velocity.max - 37.5).abs() < 1e-12);
    }

    /// The end is exactly `(tf, qf, vf, af)`, even where the polynomial rounds.
    #[test]
    fn ends_exactly() {
        let e = Endpoint::new(0.7, 0.3, -0.1);
        let q = Quintic::new(Endpoint::new(0.1, 0.2, 0.0), e, 0.1, 0.3).unwrap();
        assert_eq!(q.end_time(), 0.3);
        let s = q.sample(0.3);
        assert_eq!((s.position, s.velocity, s.acceleration), (0.7, 0.3, -0.1));
        assert_eq!(q.sample(7.0), s);
    }

    /// Serde input goes through `Quintic::new`, and a quintic written reads back equal.
    #[cfg(feature = "serde")]
    #[test]
    fn stored_quintics_are_checked_when_read() {
        for q in [
            Quintic::new(Endpoint::rest(0.0), Endpoint::rest(40.0), 0.0, 2.0).unwrap(),
            Quintic::new(
                Endpoint::new(0.1, 0.2, 0.0),
                Endpoint::new(0.7, 0.3, -0.1),
                0.1,
                0.3,
            )
            .unwrap(),
            Quintic::new(
                Endpoint::new(1.0, 2.0, -3.0),
                Endpoint::new(-4.0, 0.5, 6.0),
                1e9,
                1e9 + 1e-3,
            )
            .unwrap(),
        ] {
            let text = serde_json::to_string(&q).unwrap();
            assert_eq!(serde_json::from_str::<Quintic>(&text).unwrap(), q, "{text}");
        }
        let q = Quintic::new(Endpoint::rest(0.0), Endpoint::rest(40.0), 0.0, 2.0).unwrap();
        let text = serde_json::to_string(&q).unwrap();
        for (from, to, says) in [
            (
                r#""tf":2.0"#,
                r#""tf":-3.0"#,
                "final time tf = -3 must be greater",
            ),
            (r#""tf":2.0"#, r#""tf":4.0"#, "is not the one its start"),
            (r#"50.0"#, r#"51.0"#, "is not the one"),
        ] {
            assert!(text.contains(from), "{text}");
            let bad = text.replacen(from, to, 1);
            let e = serde_json::from_str::<Quintic>(&bad)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("the stored quintic") && e.contains(says),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn general_boundary() {
        let s = Endpoint::new(1.0, 2.0, -3.0);
        let e = Endpoint::new(-4.0, 0.5, 6.0);
        let q = Quintic::new(s, e, 100.0, 101.5).unwrap();
        let a = q.sample(100.0);
        let b = q.sample(101.5);
        for (x, y) in [
            (a.position, 1.0),
            (a.velocity, 2.0),
            (a.acceleration, -3.0),
            (b.position, -4.0),
            (b.velocity, 0.5),
            (b.acceleration, 6.0),
        ] {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
    }
}
