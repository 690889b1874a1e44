//! Linear segments with parabolic blends (textbook §5.6.1.3, eq. 5.57–5.73).

use crate::error::{TrajectoryError, finite, interval, positive, sound};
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
#[cfg_attr(feature = "serde", serde(try_from = "RawLspb"))]
pub struct Lspb {
    t0: f64,
    tf: f64,
    velocity: f64,
    acceleration: f64,
    blend_time: f64,
    law: Piecewise,
}

/// An [`Lspb`] as stored, checked when read (serde): rebuilt from its `q0` and `qf` (the
/// start and end of its law), `t0` and `tf`, by [`Lspb::new`] with its cruise speed or else
/// by [`Lspb::with_acceleration`] with its acceleration, it must be exactly the stored one.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawLspb {
    t0: f64,
    tf: f64,
    velocity: f64,
    acceleration: f64,
    blend_time: f64,
    law: Piecewise,
}

#[cfg(feature = "serde")]
impl TryFrom<RawLspb> for Lspb {
    type Error = String;

    fn try_from(raw: RawLspb) -> Result<Self, String> {
        use crate::profile::Profile;
        let q0 = raw.law.sample(raw.law.start_time()).position;
        let qf = raw.law.sample(raw.law.end_time()).position;
        let (t0, tf) = (raw.t0, raw.tf);
        let stored = Lspb {
            t0,
            tf,
            velocity: raw.velocity,
            acceleration: raw.acceleration,
            blend_time: raw.blend_time,
            law: raw.law,
        };
        let by_speed = Lspb::new(q0, qf, t0, tf, raw.velocity.abs());
        if by_speed.as_ref() == Ok(&stored) {
            return Ok(stored);
        }
        let by_acceleration = Lspb::with_acceleration(q0, qf, t0, tf, raw.acceleration);
        let inputs = "start and end (its law's), t0, tf and cruise speed (Lspb::new) or acceleration (Lspb::with_acceleration)";
        match (by_speed, by_acceleration) {
            // neither constructor takes these: the cruise speed's reason (the acceleration's
            // when the speed was fine)
            (Err(e), Err(_)) | (Ok(_), Err(e)) => {
                crate::profile::as_rebuilt("LSPB", inputs, stored, Err(e))
            }
            (_, Ok(r)) => crate::profile::as_rebuilt("LSPB", inputs, stored, Ok(r)),
        }
    }
}

/// Relative tolerance of the cruise-speed range of [`Lspb::new`]: a few roundings of
/// `|qf - q0| / T`.
const RANGE_TOLERANCE: f64 = 8.0 * f64::EPSILON;

/// `x` rounded to 12 significant digits (for the range an error reports).
fn significant(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

impl Lspb {
    /// LSPB with cruise speed `speed` (its magnitude is used; the direction comes from `q0`
    /// and `qf`).
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`], [`TrajectoryError::InvalidTimeInterval`],
    /// [`TrajectoryError::DurationOverflow`], and [`TrajectoryError::SpeedOutOfRange`] unless
    /// `|qf - q0| / T < |V| <= 2 |qf - q0| / T` with `T = tf - t0` (eq. 5.73, for moves in
    /// either direction; both bounds to a relative `8 f64::EPSILON`, so that a speed at a
    /// bound in decimal is at it: `V = 6` for a move of 0.3 in 0.1 s is the triangle profile,
    /// `V = 3` is refused; the error's bounds are rounded to 12 significant digits). Values too far apart in magnitude for `f64` (a blend acceleration
    /// `V / tb` that overflows, a blend duration that underflows) give
    /// [`TrajectoryError::NonFinite`] for a `coefficient`, [`TrajectoryError::Discontinuity`]
    /// or [`TrajectoryError::Precision`] rather than a law with NaN or infinite values.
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
        // the bounds within RANGE_TOLERANCE (relative): a speed equal to a bound in decimal
        // (6 for a move of 0.3 in 0.1 s, whose 2 |h| / T rounds to 5.999999999999999) is at
        // the bound, so the upper one is accepted (a triangle) and the lower one refused (an
        // infinite acceleration); the range is reported rounded to 12 digits
        let out = || TrajectoryError::SpeedOutOfRange {
            speed: v,
            min: significant(min),
            max: significant(max),
        };
        if !(v > min * (1.0 + RANGE_TOLERANCE) && v <= max * (1.0 + RANGE_TOLERANCE)) {
            return Err(out());
        }
        let tb = (d - h.abs() / v).clamp(0.0, 0.5 * d);
        if tb <= 0.0 {
            return Err(out());
        }
        Lspb::build(q0, qf, t0, tf, tb, v, v / tb)
    }

    /// LSPB whose blends use the acceleration magnitude `acceleration` (the cruise speed
    /// follows: `V = a tb` with `tb (T - tb) = |qf - q0| / a`).
    ///
    /// # Errors
    /// [`TrajectoryError::NotPositive`] for `acceleration <= 0`,
    /// [`TrajectoryError::AccelerationTooLow`] when `a < 4 |qf - q0| / T²` (the move cannot be
    /// completed in time), [`TrajectoryError::NoFeasibleAcceleration`] when that bound
    /// overflows, plus those of [`Lspb::new`] (except the speed range).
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
        if !min.is_finite() {
            return Err(TrajectoryError::NoFeasibleAcceleration { acceleration: a });
        }
        if a < min {
            return Err(TrajectoryError::AccelerationTooLow {
                acceleration: a,
                min,
            });
        }
        let disc = (d * d - 4.0 * h.abs() / a).max(0.0);
        let tb = (2.0 * h.abs() / a / (d + disc.sqrt())).min(0.5 * d);
        let v = h.abs() / (d - tb);
        // both blends accelerate at exactly the `a` asked for (the blend duration follows
        // from it), however short they are against the move
        Lspb::build(q0, qf, t0, tf, tb, v, a)
    }

    fn constant(q0: f64, t0: f64, tf: f64) -> Self {
        Lspb {
            t0,
            tf,
            velocity: 0.0,
            acceleration: 0.0,
            blend_time: 0.0,
            law: Piecewise::from_spans(vec![(t0, tf, vec![q0])]),
        }
    }

    /// The law with blends of duration `tb` and acceleration magnitude `a` around a cruise
    /// at speed `v`, ending exactly at `(tf, qf)`, checked to be finite, continuous and to
    /// arrive (see [`sound`]).
    ///
    /// The pieces are placed in time relative to `t0` (blend, cruise, blend of durations
    /// `tb`, `T - 2 tb`, `tb` with `T = tf - t0`), so the shape is the same for any `t0`:
    /// no break is an absolute time rounded to the resolution of `f64` there. Both blends
    /// use exactly the acceleration `a` (the first from `(t0, q0)` at rest, the last to
    /// `(tf, qf)` at rest), and the cruise continues the first blend at speed `v`.
    fn build(
        q0: f64,
        qf: f64,
        t0: f64,
        tf: f64,
        tb: f64,
        v: f64,
        a: f64,
    ) -> Result<Self, TrajectoryError> {
        if !(tb > 0.0 && a.is_finite() && v.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                field: "coefficient",
                value: if a.is_finite() { v } else { a },
            });
        }
        let d = tf - t0;
        let s = (qf - q0).signum();
        // the cruise whose pieces add up to exactly `T` with both blends lasting exactly
        // `tb` (`T - 2 tb` may be a rounding off, and a blend stretched by a rounding of `T`
        // would not end at rest when it is short against `T`: 2.2e-4 too fast at a = 1e12)
        let mut cruise = (d - 2.0 * tb).max(0.0);
        for c in [cruise, cruise.next_up(), cruise.next_down()] {
            if c >= 0.0 && (tb + c) + tb == d {
                cruise = c;
                break;
            }
        }
        let law = Piecewise::from_pieces(
            t0,
            vec![
                (tb, vec![q0, 0.0, 0.5 * s * a]),
                (cruise, vec![q0 + 0.5 * s * a * tb * tb, s * v]),
                (
                    tb,
                    vec![qf - 0.5 * s * a * tb * tb, s * a * tb, -0.5 * s * a],
                ),
            ],
        );
        sound(&law, (qf, 0.0), (q0.abs().max(qf.abs()), v))?;
        Ok(Lspb {
            t0,
            tf,
            velocity: s * v,
            acceleration: a,
            blend_time: tb,
            law: law.ending_at(tf, qf, 0.0, None),
        })
    }

    /// Blend duration `tb` (time from `t0` to the end of the first blend).
    pub fn blend_time(&self) -> f64 {
        self.blend_time
    }

    /// Signed cruise velocity `V` (negative for a move towards smaller values).
    pub fn velocity(&self) -> f64 {
        self.velocity
    }

    /// Blend acceleration magnitude `α = |V| / tb`: exactly the one asked for by
    /// [`Lspb::with_acceleration`], and exactly that of both blends.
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

    /// A speed at a bound of the range in decimal is at it, whatever the rounding of
    /// `|qf - q0| / T`: the upper bound is the triangle profile, the lower one refused
    /// (it would need an infinite acceleration); the error says the bounds in 12 digits.
    #[test]
    fn bounds_in_decimal_are_the_bounds() {
        for (h, d, lo, hi) in [
            (0.3, 0.1, 3.0, 6.0),
            (0.7, 0.1, 7.0, 14.0),
            (2.3, 0.1, 23.0, 46.0),
            (0.3, 3.0, 0.1, 0.2),
            (0.6, 3.0, 0.2, 0.4),
        ] {
            let l = Lspb::new(0.0, h, 0.0, d, hi).unwrap();
            assert!((l.blend_time() - 0.5 * d).abs() <= 1e-15 * d, "{h} {d}");
            assert!((l.sample(d).position - h).abs() <= 1e-12, "{h} {d}");
            assert!(l.extrema().velocity.abs_max() <= hi * (1.0 + 1e-12));
            match Lspb::new(0.0, h, 0.0, d, lo) {
                Err(TrajectoryError::SpeedOutOfRange { min, max, .. }) => {
                    assert_eq!((min, max), (lo, hi), "{h} {d}");
                }
                other => panic!("{h} {d}: {other:?}"),
            }
            // just inside the bounds in decimal: accepted
            assert!(Lspb::new(0.0, h, 0.0, d, lo * (1.0 + 1e-9)).is_ok());
            assert!(Lspb::new(0.0, h, 0.0, d, hi * (1.0 + 1e-9)).is_err());
        }
    }

    #[test]
    fn zero_move_is_constant() {
        let l = Lspb::new(5.0, 5.0, 0.0, 2.0, 1.0).unwrap();
        assert_eq!(l.duration(), 2.0);
        assert_eq!(l.sample(1.0).position, 5.0);
        assert_eq!(l.sample(1.0).velocity, 0.0);
    }

    /// A blend acceleration that overflows (or a huge move in a short time) is an error, not
    /// a law with NaN and infinite samples.
    #[test]
    fn overflow_is_an_error() {
        for (qf, tf, v) in [(1.0, 1e-300, 1.5e300), (1e308, 1.0, 1.5e308)] {
            let e = Lspb::new(0.0, qf, 0.0, tf, v).unwrap_err();
            assert!(
                matches!(
                    e,
                    TrajectoryError::NonFinite {
                        field: "coefficient",
                        ..
                    }
                ),
                "{e}"
            );
        }
        // a blend so short that it underflows
        let e = Lspb::with_acceleration(0.0, 1e-300, 0.0, 1.0, 1e300).unwrap_err();
        assert!(
            matches!(
                e,
                TrajectoryError::NonFinite { .. }
                    | TrajectoryError::Discontinuity { .. }
                    | TrajectoryError::Precision { .. }
            ),
            "{e}"
        );
        // large but representable: fine and finite everywhere
        let l = Lspb::new(0.0, 1e300, 0.0, 1.0, 1.5e300).unwrap();
        for k in 0..=10 {
            let s = l.sample(0.1 * f64::from(k));
            assert!(s.position.is_finite() && s.velocity.is_finite());
        }
    }

    /// The last sample is at exactly `tf` and exactly `qf` (5 + tb + cruise + tb used to
    /// round to 5.999999999999999).
    #[test]
    fn ends_exactly_at_tf_and_qf() {
        for l in [
            Lspb::new(0.0, 1.0, 5.0, 6.0, 1.5).unwrap(),
            Lspb::new(0.1, 0.7, 0.1, 0.3, 4.0).unwrap(),
            Lspb::with_acceleration(0.1, 0.7, 0.1, 0.3, 100.0).unwrap(),
        ] {
            let tf = l.end_time();
            assert!(tf == 6.0 || tf == 0.3, "{tf}");
            let law = Piecewise::from(l.clone());
            assert_eq!(law.end_time(), tf);
            let s = l.sample(tf);
            assert!((s.position == 1.0 || s.position == 0.7) && s.velocity == 0.0);
        }
    }

    /// With an acceleration given, the blends never exceed it, not even by the rounding of
    /// `V / tb` (7.797750641302964 for 7.797750641302963 here, and about one case in five).
    #[test]
    fn blends_respect_the_acceleration() {
        let cases = [
            (
                -2.68642299288493,
                1.2210125883262846,
                0.3746744533047398,
                3.0856216279026034,
                7.797750641302963,
            ),
            (
                2.2308176993470816,
                -1.0373040870045749,
                2.3038257586312456,
                2.7770025611135623,
                215.37329890535676,
            ),
            (
                2.562263789659762,
                1.176374006431951,
                1.749092355044613,
                3.643542990393223,
                3.394285941428188,
            ),
        ];
        for (q0, qf, t0, tf, a) in cases {
            let l = Lspb::with_acceleration(q0, qf, t0, tf, a).unwrap();
            assert!(l.acceleration() <= a, "{a}");
            assert!(l.extrema().acceleration.abs_max() <= a, "{a}");
            let e = l.sample(tf);
            assert_eq!((e.position, e.velocity), (qf, 0.0));
        }
    }

    /// Realistic absolute start times (seconds since 1970, say), where `f64` resolves time
    /// to 2.4e-7 s: the law is the same motion, meeting its ends to 1e-9 and never faster
    /// or harder than asked (it used to be refused, "would jump by 5.96e-8"; its breaks are
    /// now placed relative to `t0`).
    #[test]
    fn large_start_times() {
        for t0 in [0.0, 1e6, 1.7e9, 1e12] {
            let tf = t0 + 2.0;
            for (l, reference) in [
                (
                    Lspb::new(0.0, 1.0, t0, tf, 0.75),
                    Lspb::new(0.0, 1.0, 0.0, 2.0, 0.75).unwrap(),
                ),
                (
                    Lspb::with_acceleration(0.0, 1.0, t0, tf, 3.0),
                    Lspb::with_acceleration(0.0, 1.0, 0.0, 2.0, 3.0).unwrap(),
                ),
            ] {
                let l = l.unwrap_or_else(|e| panic!("t0 = {t0}: {e}"));
                assert_eq!(
                    (l.blend_time(), l.velocity(), l.acceleration()),
                    (
                        reference.blend_time(),
                        reference.velocity(),
                        reference.acceleration()
                    )
                );
                assert_eq!((l.start_time(), l.end_time()), (t0, tf));
                let (s, e) = (l.sample(t0), l.sample(tf));
                assert!(
                    s.position.abs() <= 1e-9 && s.velocity.abs() <= 1e-9,
                    "{s:?}"
                );
                assert!((e.position - 1.0).abs() <= 1e-9 && e.velocity.abs() <= 1e-9);
                let (v, a) = (l.velocity(), l.acceleration());
                let x = l.extrema();
                assert!(x.velocity.abs_max() <= v * (1.0 + 1e-12), "{t0}: {x:?}");
                assert!(x.acceleration.abs_max() <= a, "{t0}: {x:?}");
                assert!(x.position.min >= -1e-9 && x.position.max <= 1.0 + 1e-9);
                let tick = tf.next_up() - tf;
                for k in 0..=2000 {
                    let t = t0 + 2.0 * f64::from(k) / 2000.0;
                    let (got, want) = (l.sample(t), reference.sample(t - t0));
                    assert!(got.velocity.abs() <= v * (1.0 + 1e-12), "{t}: {got:?}");
                    assert!(got.acceleration.abs() <= a, "{t}: {got:?}");
                    // the same motion, to what it does over a step of the time
                    assert!(
                        (got.position - want.position).abs() <= 1e-9 + 2.0 * v * tick,
                        "{t}: {got:?} against {want:?}"
                    );
                    assert!((got.velocity - want.velocity).abs() <= 1e-9 + 2.0 * a * tick);
                }
            }
        }
    }

    /// Serde input goes through the constructors: values they refuse, or accessors that
    /// disagree with the law, are errors naming the problem; an LSPB written (by either
    /// constructor) reads back equal.
    #[cfg(feature = "serde")]
    #[test]
    fn stored_lspbs_are_checked_when_read() {
        for l in [
            Lspb::new(0.0, 40.0, 0.0, 1.0, 60.0).unwrap(),
            Lspb::new(40.0, 0.0, 0.0, 1.0, 80.0).unwrap(),
            Lspb::new(5.0, 5.0, 0.0, 2.0, 1.0).unwrap(),
            Lspb::new(0.0, 1.0, 1.7e9, 1.7e9 + 2.0, 0.75).unwrap(),
            Lspb::with_acceleration(0.0, 40.0, 0.0, 1.0, 160.0).unwrap(),
            Lspb::with_acceleration(0.1, 0.7, 0.1, 0.3, 100.0).unwrap(),
            Lspb::with_acceleration(
                -2.68642299288493,
                1.2210125883262846,
                0.3746744533047398,
                3.0856216279026034,
                7.797750641302963,
            )
            .unwrap(),
            Lspb::with_acceleration(0.0, 1.0, 1e12, 1e12 + 2.0, 3.0).unwrap(),
        ] {
            let text = serde_json::to_string(&l).unwrap();
            assert_eq!(serde_json::from_str::<Lspb>(&text).unwrap(), l, "{text}");
        }
        let l = Lspb::new(0.0, 40.0, 0.0, 1.0, 60.0).unwrap();
        let text = serde_json::to_string(&l).unwrap();
        let acc = format!(r#""acceleration":{}"#, serde_json::json!(l.acceleration()));
        for (from, to, says) in [
            (
                r#""tf":1.0"#,
                r#""tf":-3.0"#,
                "final time tf = -3 must be greater",
            ),
            (
                r#""velocity":60.0"#,
                r#""velocity":-1e300"#,
                "is not the one",
            ),
            (r#""velocity":60.0"#, r#""velocity":90.0"#, "is not the one"),
            (
                &acc,
                r#""acceleration":-1.0"#,
                "acceleration must be positive",
            ),
            (&acc, r#""acceleration":170.0"#, "is not the one"),
            (
                r#""blend_time":0.33"#,
                r#""blend_time":0.23"#,
                "is not the one",
            ),
        ] {
            assert!(text.contains(from), "{text}");
            let bad = text.replacen(from, to, 1);
            let e = serde_json::from_str::<Lspb>(&bad).unwrap_err().to_string();
            assert!(
                e.contains("the stored LSPB") && e.contains(says),
                "{bad}: {e}"
            );
        }
        // neither constructor takes a speed out of range and no acceleration: the speed's
        // reason
        let bad = text
            .replacen(r#""velocity":60.0"#, r#""velocity":90.0"#, 1)
            .replacen(&acc, r#""acceleration":-180.0"#, 1);
        let e = serde_json::from_str::<Lspb>(&bad).unwrap_err().to_string();
        assert!(e.contains("cruise speed 90 is outside"), "{e}");
    }

    /// A blend far shorter than the move (`prm traj lspb --q0 0 --qf 40 --tf 1 --amax 1e12`):
    /// both blends carry exactly the acceleration given (the last one had
    /// -999999917299.6359, its duration recovered from rounded break times), and the ends
    /// still meet the boundary conditions.
    #[test]
    fn both_blends_carry_the_given_acceleration() {
        for (qf, tf, a) in [(40.0, 1.0, 1e12), (-40.0, 1.0, 1e12), (1.0, 3.0, 1e9)] {
            let l = Lspb::with_acceleration(0.0, qf, 0.0, tf, a).unwrap();
            let s = qf.signum();
            assert_eq!(l.acceleration(), a);
            assert_eq!(l.sample(0.0).acceleration, s * a, "{qf} {a}");
            assert_eq!(l.sample(tf).acceleration, -s * a, "{qf} {a}");
            assert_eq!(l.sample(0.5 * l.blend_time()).acceleration, s * a);
            assert_eq!(l.sample(tf - 0.5 * l.blend_time()).acceleration, -s * a);
            assert_eq!(l.extrema().acceleration.abs_max(), a);
            let (b, e) = (l.sample(0.0), l.sample(tf));
            assert_eq!((b.position, b.velocity), (0.0, 0.0));
            assert_eq!((e.position, e.velocity), (qf, 0.0));
            // the polynomial itself (not only the held final state) meets the end
            let law = Piecewise::from(l.clone());
            let last = law
                .pieces()
                .iter()
                .rev()
                .find(|p| p.duration > 0.0)
                .unwrap();
            let [q, v, ..] = crate::piecewise::eval(&last.coefficients, last.duration);
            assert!(
                (q - qf).abs() <= 1e-9 * qf.abs() && v.abs() <= 1e-9 * l.velocity().abs(),
                "{qf} {a}: {q} {v} {:?} tb {}",
                law.pieces(),
                l.blend_time()
            );
        }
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
