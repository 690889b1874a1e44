//! Cubic polynomial trajectories (textbook §5.6.1.1, eq. 5.37–5.45).

use crate::error::{TrajectoryError, finite, interval};
use crate::piecewise::Piecewise;
#[cfg(test)]
use crate::profile::Profile;

/// A cubic `q(t) = a0 + a1 τ + a2 τ² + a3 τ³` with `τ = t - t0`, from `(q0, v0)` at `t0` to
/// `(qf, vf)` at `tf`.
///
/// The coefficients are solved in `τ = t - t0` rather than in `t` (textbook eq. 5.43), so a
/// large `t0` does not ruin conditioning; the system always has a unique solution when
/// `tf > t0` (its determinant is `(tf - t0)^4`).
///
/// # Examples
/// Textbook example 5.7: 10 → 20 in one second at rest is `q = 10 + 30 t² - 20 t³`.
/// ```
/// use prm_trajectory::{Cubic, Profile};
/// let c = Cubic::new(10.0, 0.0, 20.0, 0.0, 0.0, 1.0)?;
/// assert_eq!(c.coefficients(), [10.0, 0.0, 30.0, -20.0]);
/// assert_eq!(c.sample(0.5).position, 15.0);
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawCubic"))]
pub struct Cubic {
    t0: f64,
    tf: f64,
    coefficients: [f64; 4],
    law: Piecewise,
}

/// A [`Cubic`] as stored, checked when read (serde): rebuilt by [`Cubic::new`] from its
/// `q0` and `v0` (its first two coefficients), its `qf` and `vf` (the end of its law), `t0`
/// and `tf`, it must be exactly the stored one.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawCubic {
    t0: f64,
    tf: f64,
    coefficients: [f64; 4],
    law: Piecewise,
}

#[cfg(feature = "serde")]
impl TryFrom<RawCubic> for Cubic {
    type Error = String;

    fn try_from(raw: RawCubic) -> Result<Self, String> {
        use crate::profile::Profile;
        let end = raw.law.sample(raw.law.end_time());
        let [q0, v0, ..] = raw.coefficients;
        let rebuilt = Cubic::new(q0, v0, end.position, end.velocity, raw.t0, raw.tf);
        let stored = Cubic {
            t0: raw.t0,
            tf: raw.tf,
            coefficients: raw.coefficients,
            law: raw.law,
        };
        crate::profile::as_rebuilt(
            "cubic",
            "start (first coefficients), end (law's end), t0 and tf",
            stored,
            rebuilt,
        )
    }
}

/// Coefficients (in local time) of the cubic Hermite segment `(q0, v0) → (qf, vf)` over `d`.
pub(crate) fn cubic_coefficients(q0: f64, v0: f64, qf: f64, vf: f64, d: f64) -> [f64; 4] {
    let h = qf - q0;
    [
        q0,
        v0,
        (3.0 * h - (2.0 * v0 + vf) * d) / (d * d),
        (-2.0 * h + (v0 + vf) * d) / (d * d * d),
    ]
}

impl Cubic {
    /// The cubic from `(q0, v0)` at `t0` to `(qf, vf)` at `tf` (argument order of the
    /// textbook's `cubic.m`).
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] for a non-finite argument,
    /// [`TrajectoryError::InvalidTimeInterval`] unless `tf > t0`,
    /// [`TrajectoryError::DurationTooLong`] when the cube of `tf - t0` overflows.
    pub fn new(
        q0: f64,
        v0: f64,
        qf: f64,
        vf: f64,
        t0: f64,
        tf: f64,
    ) -> Result<Self, TrajectoryError> {
        finite("q0", q0)?;
        finite("v0", v0)?;
        finite("qf", qf)?;
        finite("vf", vf)?;
        let d = interval(t0, tf)?;
        crate::error::polynomial_duration(d, 3)?;
        let coefficients = cubic_coefficients(q0, v0, qf, vf, d);
        if coefficients.iter().any(|c| !c.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                field: "coefficient",
                value: f64::INFINITY,
            });
        }
        let law = Piecewise::from_spans(vec![(t0, tf, coefficients.to_vec())]);
        // the velocities involved include the mean one, |qf - q0| / d (a rest-to-rest move
        // reaches 1.5 times it), whose rounding is what the end velocity carries
        let mean = ((qf - q0) / d).abs();
        crate::error::meets_end(
            &law,
            (qf, vf),
            (q0.abs().max(qf.abs()), v0.abs().max(vf.abs()).max(mean)),
        )?;
        // the last sample is exactly (tf, qf, vf), not the rounded end of the polynomial
        let law = law.ending_at(tf, qf, vf, None);
        Ok(Cubic {
            t0,
            tf,
            coefficients,
            law,
        })
    }

    /// Rest-to-rest cubic (`v0 = vf = 0`, eq. 5.54 when `t0 = 0`, `tf = 1`).
    ///
    /// # Errors
    /// As [`Cubic::new`].
    pub fn rest_to_rest(q0: f64, qf: f64, t0: f64, tf: f64) -> Result<Self, TrajectoryError> {
        Cubic::new(q0, 0.0, qf, 0.0, t0, tf)
    }

    /// `[a0, a1, a2, a3]` in local time `τ = t - t0`.
    pub fn coefficients(&self) -> [f64; 4] {
        self.coefficients
    }
}

crate::profile::piecewise_profile!(Cubic);

#[cfg(test)]
mod tests {
    /// Values too far apart in magnitude: an error, not a law that misses its end.
    #[test]
    fn lost_end_conditions_are_errors() {
        // a start velocity of 1e300 for a move of 1: the end is lost in the rounding
        assert!(matches!(
            Cubic::new(0.0, 1e300, 1.0, 0.0, 0.0, 1.0),
            Err(TrajectoryError::Precision { .. })
        ));
        // a duration whose cube overflows is said to be too long, not a law that would end
        // at q = 0 (its coefficients, divided by the cube, would all be 0)
        for tf in [1e103, 1e300] {
            let e = Cubic::new(0.0, 0.0, 1.0, 0.0, 0.0, tf).unwrap_err();
            let TrajectoryError::DurationTooLong {
                duration,
                power: 3,
                max,
            } = e
            else {
                panic!("{e:?}");
            };
            assert_eq!(duration, tf);
            // the longest duration whose cube is finite
            assert!(max.powi(3).is_finite() && !max.next_up().powi(3).is_finite());
            assert_eq!(
                e.to_string(),
                format!(
                    "the duration {} s is too long to compute this polynomial: its cube, which the coefficients divide by, overflows above {} s",
                    crate::error::Num(tf),
                    crate::error::Num(max)
                )
            );
            assert!(Cubic::rest_to_rest(0.0, 1.0, 0.0, max).is_ok());
            let q = crate::Quintic::new(
                crate::Endpoint::rest(0.0),
                crate::Endpoint::rest(1.0),
                0.0,
                tf,
            );
            assert!(
                matches!(q, Err(TrajectoryError::DurationTooLong { power: 5, .. })),
                "{q:?}"
            );
        }
        assert!(Cubic::rest_to_rest(0.0, 1.0, 0.0, 1e102).is_ok());
        assert!(Cubic::new(0.0, 100.0, 1.0, -50.0, 0.0, 1e3).is_ok());
        // fast moves are not values far apart: the end velocity's rounding is judged
        // against the mean velocity (1e7 here), not against 1
        for (qf, tf) in [(1e5, 0.01), (1.0, 1e-9), (3e4, 1e-3)] {
            let c = Cubic::rest_to_rest(0.0, qf, 0.0, tf).unwrap_or_else(|e| panic!("{qf}: {e}"));
            let end = c.sample(tf);
            assert_eq!((end.position, end.velocity), (qf, 0.0));
            let q = crate::Quintic::new(
                crate::Endpoint::rest(0.0),
                crate::Endpoint::rest(qf),
                0.0,
                tf,
            );
            assert!(q.is_ok(), "quintic {qf} in {tf}: {q:?}");
        }
        assert!(matches!(
            crate::BangBang::with_velocities(
                0.0,
                1e200,
                1.0,
                0.0,
                0.0,
                &crate::Limits::new(1.0, 1.0)
            ),
            Err(TrajectoryError::Precision { .. } | TrajectoryError::NonFinite { .. })
        ));
    }

    use super::*;

    #[test]
    fn textbook_example() {
        let c = Cubic::rest_to_rest(10.0, 20.0, 0.0, 1.0).unwrap();
        assert_eq!(c.coefficients(), [10.0, 0.0, 30.0, -20.0]);
        let s = c.sample(1.0);
        assert_eq!((s.position, s.velocity), (20.0, 0.0));
        assert_eq!(c.extrema().velocity.max, 15.0);
    }

    /// The end is exactly `(tf, qf, vf)`, even where the polynomial rounds (0.7 would be
    /// 0.6999999999999997 at tf = 0.3).
    #[test]
    fn ends_exactly() {
        let c = Cubic::new(0.1, 0.0, 0.7, 0.25, 0.1, 0.3).unwrap();
        assert_eq!(c.end_time(), 0.3);
        let s = c.sample(0.3);
        assert_eq!((s.position, s.velocity), (0.7, 0.25));
        let raw = crate::piecewise::eval(&c.coefficients(), 0.3 - 0.1);
        assert!((raw[0] - 0.7).abs() < 1e-12 && (raw[2] - s.acceleration).abs() < 1e-9);
    }

    #[test]
    fn large_t0_is_well_conditioned() {
        let c = Cubic::new(1.0, 0.5, 2.0, -0.5, 1e9, 1e9 + 2.0).unwrap();
        let s = c.sample(1e9 + 2.0);
        assert!((s.position - 2.0).abs() < 1e-12);
        assert!((s.velocity + 0.5).abs() < 1e-12);
    }

    /// Serde input goes through `Cubic::new`: an interval it refuses, or coefficients and a
    /// law that are not the cubic's, are errors naming the problem; a cubic written reads
    /// back equal.
    #[cfg(feature = "serde")]
    #[test]
    fn stored_cubics_are_checked_when_read() {
        for c in [
            Cubic::rest_to_rest(10.0, 20.0, 0.0, 1.0).unwrap(),
            Cubic::new(0.1, 0.0, 0.7, 0.25, 0.1, 0.3).unwrap(),
            Cubic::new(1.0, 0.5, 2.0, -0.5, 1e9, 1e9 + 2.0).unwrap(),
            Cubic::new(0.0, 100.0, 1.0, -50.0, 0.0, 1e3).unwrap(),
            Cubic::rest_to_rest(0.0, 3e4, 0.0, 1e-3).unwrap(),
        ] {
            let text = serde_json::to_string(&c).unwrap();
            assert_eq!(serde_json::from_str::<Cubic>(&text).unwrap(), c, "{text}");
        }
        let c = Cubic::rest_to_rest(0.0, 1.0, 0.0, 3.0).unwrap();
        let text = serde_json::to_string(&c).unwrap();
        for (from, to, says) in [
            (
                r#""tf":3.0"#,
                r#""tf":-3.0"#,
                "final time tf = -3 must be greater",
            ),
            (r#""t0":0.0"#, r#""t0":1.0"#, "is not the one its start"),
            (
                r#""coefficients":[0.0,0.0"#,
                r#""coefficients":[0.0,1.0"#,
                "is not the one",
            ),
        ] {
            assert!(text.contains(from), "{text}");
            let bad = text.replacen(from, to, 1);
            let e = serde_json::from_str::<Cubic>(&bad).unwrap_err().to_string();
            assert!(
                e.contains("the stored cubic") && e.contains(says),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn bad_input() {
        assert!(matches!(
            Cubic::new(0.0, 0.0, 1.0, 0.0, 1.0, 1.0),
            Err(TrajectoryError::InvalidTimeInterval { .. })
        ));
        assert!(Cubic::new(f64::NAN, 0.0, 1.0, 0.0, 0.0, 1.0).is_err());
    }
}
