//! `sin` and `cos` together, for the forward kinematics of planar arms.
//!
//! **Why not `f64::sin_cos`**: the arm kernels evaluate one `sin_cos` per link for every
//! configuration they check, and glibc's `sincos` (about 90 instructions a call, for any
//! argument) was a fifth of the instructions of an arm7 roadmap build (callgrind, 10⁴
//! samples, one thread: 1.68 G of 7.78 G). Joint angles are small numbers, so a table of the
//! 64 multiples of π/32 and two short polynomials do the same work in about a quarter of the
//! instructions (figures in `docs/benchmarks.md`, "Sixth session").
//!
//! **Accuracy**: for `|x| ≤` [`REDUCED`] both values are within `4.5e-16` (absolute, two
//! ulp of 1) of `f64::sin_cos` (tests below check 10⁶ arguments); the arm checkers certify
//! motions with a tolerance of `1e-9` times the arm's reach, far above it. Larger and
//! non-finite arguments go to `f64::sin_cos`. The result depends only on IEEE double
//! arithmetic (no fused multiply-add), so it is the same on every machine for a given table.

use std::f64::consts::PI;
use std::sync::LazyLock;

/// Arguments up to this magnitude are reduced here (`x · 32/π` stays below 2^20, so the
/// products of the reduction are exact); larger ones use `f64::sin_cos`.
pub(crate) const REDUCED: f64 = 1.0e5;

/// `π/32` (as `f64`) with its 20 low bits cleared: times any integer below 2^20 it is exact.
const STEP_HI: f64 = f64::from_bits((PI / 32.0).to_bits() & !((1u64 << 20) - 1));
/// The rest of `f64` `π/32` (exact: a difference of nearby doubles).
const STEP_MID: f64 = PI / 32.0 - STEP_HI;
/// `π/32` minus `f64` `π/32`: the tail of π (`π − f64 π`, about 1.2246e-16) over 32.
const STEP_LO: f64 = 1.224_646_799_147_353_2e-16 / 32.0;
/// Adding and subtracting `1.5 · 2^52` rounds a double below 2^51 to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// `(sin, cos)` of `k π/32`, `k = 0..64`, to within an ulp or so: `f64::sin_cos` of the
/// double `y` nearest the angle, corrected to first order by `e = k π/32 − y` (`|e|` below
/// `1e-15`, so the omitted `e²/2` is below `1e-30`).
static TABLE: LazyLock<[(f64, f64); 64]> = LazyLock::new(|| {
    let mut t = [(0.0, 1.0); 64];
    for (k, v) in t.iter_mut().enumerate() {
        let k = k as f64;
        // both products exact; `y` their rounded sum, `e` what the rounding and the f64 π lost
        let (hi, mid) = (k * STEP_HI, k * STEP_MID);
        let y = hi + mid;
        let e = ((hi - y) + mid) + k * STEP_LO;
        let (s, c) = y.sin_cos();
        *v = (s + e * c, c - e * s);
    }
    // exact where the value is exact
    t[16] = (1.0, 0.0);
    t[32] = (0.0, -1.0);
    t[48] = (-1.0, 0.0);
    t
});

/// `(sin x, cos x)`: within `4.5e-16` of `x.sin_cos()` for `|x| ≤ REDUCED`, `x.sin_cos()`
/// itself otherwise (and for NaN and infinities).
///
/// `x = k π/32 + r` with `|r| ≤ π/64` (Cody–Waite reduction in three parts), then
/// `sin(a + r) = sin a cos r + cos a sin r` and `cos(a + r) = cos a cos r − sin a sin r`,
/// with `sin a`, `cos a` from the table and Taylor polynomials of `r` whose first omitted
/// terms are below `5e-18`.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // (false for NaN too)
    let reduced = x.abs() <= REDUCED;
    if !reduced {
        return x.sin_cos();
    }
    let k = (x * (32.0 / PI) + ROUND) - ROUND;
    let r = ((x - k * STEP_HI) - k * STEP_MID) - k * STEP_LO;
    let (sa, ca) = TABLE[(k as i64 & 63) as usize];
    let r2 = r * r;
    // |r| ≤ 0.0491: r⁹/9! < 5e-18 and r¹⁰/10! < 3e-20
    let sr = r + r * r2 * (-1.0 / 6.0 + r2 * (1.0 / 120.0 + r2 * (-1.0 / 5040.0)));
    let cr = 1.0 - r2 * (0.5 - r2 * (1.0 / 24.0 - r2 * (1.0 / 720.0 - r2 * (1.0 / 40320.0))));
    (sa * cr + ca * sr, ca * cr - sa * sr)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn worst(xs: impl Iterator<Item = f64>) -> (f64, f64) {
        let mut worst = (0.0f64, 0.0);
        for x in xs {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            let e = (s - es).abs().max((c - ec).abs());
            if e > worst.0 {
                worst = (e, x);
            }
        }
        worst
    }

    #[test]
    fn agrees_with_std_on_joint_angles_and_far_out() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (e, x) = worst((0..500_000).map(|_| rng.random_range(-25.0..25.0)));
        assert!(e <= 4.5e-16, "{e:e} at {x}");
        let (e, x) = worst((0..500_000).map(|_| rng.random_range(-REDUCED..=REDUCED)));
        assert!(e <= 4.5e-16, "{e:e} at {x}");
        // near the table's points and the ends of the reduction's range
        let near = (-70i32..70).flat_map(|k| {
            let a = k as f64 * PI / 64.0;
            [a, a.next_up(), a.next_down(), a + 1e-9, a - 1e-9]
        });
        let (e, x) = worst(near.chain([REDUCED, -REDUCED, 1e-300, -1e-300, 5e-324]));
        assert!(e <= 4.5e-16, "{e:e} at {x}");
    }

    #[test]
    fn exact_values_and_identities() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(PI / 2.0);
        assert!((s - 1.0).abs() <= 1e-16 && c.abs() <= 1e-16);
        let (s, c) = sin_cos(-PI);
        assert!(s.abs() <= 1e-15 && (c + 1.0).abs() <= 1e-16);
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for _ in 0..10_000 {
            let x: f64 = rng.random_range(-50.0..50.0);
            let (s, c) = sin_cos(x);
            assert!((s * s + c * c - 1.0).abs() <= 6e-16, "{x}");
            let (sn, cn) = sin_cos(-x);
            assert!((sn + s).abs() <= 1e-15 && (cn - c).abs() <= 1e-15, "{x}");
        }
    }

    #[test]
    fn large_and_non_finite_arguments_are_std() {
        for x in [
            1.0e5 + 1.0,
            -3.0e7,
            1e300,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (es.to_bits(), ec.to_bits()),
                "{x}"
            );
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }
}
