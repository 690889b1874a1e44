//! Via-point methods: interpolation, continuity to the promised order, degenerate input.

use prm_trajectory::{Piecewise, Profile, SplineEnds, ViaPoints};
use proptest::prelude::*;

use crate::common::close;

fn points() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    prop::collection::vec((0.05..3.0f64, -50.0..50.0f64), 2..=9).prop_map(|v| {
        let mut t = 0.0;
        let mut times = Vec::new();
        let mut q = Vec::new();
        for (dt, x) in v {
            times.push(t);
            q.push(x);
            t += dt;
        }
        (times, q)
    })
}

/// Left and right states at every interior break of `p`, compared up to `order`.
fn continuity(p: &Piecewise, order: usize, scale: f64) -> Result<(), TestCaseError> {
    let pieces = p.pieces();
    for w in pieces.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let eval = |c: &[f64], x: f64, k: usize| -> f64 {
            let mut acc = 0.0;
            for i in (k..c.len()).rev() {
                let f: f64 = (0..k).map(|m| (i - m) as f64).product();
                acc = acc * x + c[i] * f;
            }
            acc
        };
        for k in 0..=order {
            let left = eval(&a.coefficients, a.duration, k);
            let right = eval(&b.coefficients, 0.0, k);
            prop_assert!(
                close(left, right, 1e-9, scale),
                "order {} jump {} vs {}",
                k,
                left,
                right
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn spline_interpolates_and_is_c2((t, q) in points(), v0 in -10.0..10.0f64, vf in -10.0..10.0f64) {
        let via = ViaPoints::new(t.clone(), q.clone()).unwrap();
        for ends in [SplineEnds::Clamped { v0, vf }, SplineEnds::Natural] {
            let s = via.cubic_spline(ends).unwrap();
            for (ti, qi) in t.iter().zip(&q) {
                prop_assert!(close(s.sample(*ti).position, *qi, 1e-9, 50.0));
            }
            let scale = s.extrema().acceleration.abs_max().max(s.extrema().velocity.abs_max()).max(50.0);
            continuity(&s, 2, scale)?;
            if let SplineEnds::Clamped { v0, vf } = ends {
                prop_assert!(close(s.sample(t[0]).velocity, v0, 1e-9, 10.0));
                prop_assert!(close(s.sample(*t.last().unwrap()).velocity, vf, 1e-9, 10.0));
            } else {
                prop_assert!(close(s.sample(t[0]).acceleration, 0.0, 1e-9, scale));
                prop_assert!(close(s.sample(*t.last().unwrap()).acceleration, 0.0, 1e-9, scale));
            }
        }
    }

    #[test]
    fn piecewise_cubic_c1_quintic_c2((t, q) in points()) {
        let via = ViaPoints::new(t.clone(), q.clone()).unwrap();
        let v = via.heuristic_velocities(0.0, 0.0);
        let c = via.cubic(&v).unwrap();
        let scale = c.extrema().velocity.abs_max().max(50.0);
        continuity(&c, 1, scale)?;
        let a = vec![0.0; t.len()];
        let p = via.quintic(&v, &a).unwrap();
        let scale = p.extrema().acceleration.abs_max().max(50.0);
        continuity(&p, 2, scale)?;
        for (i, (ti, qi)) in t.iter().zip(&q).enumerate() {
            prop_assert!(close(c.sample(*ti).position, *qi, 1e-9, 50.0));
            prop_assert!(close(p.sample(*ti).velocity, v[i], 1e-9, 50.0));
        }
    }

    #[test]
    fn polynomial_interpolates_small_sets((t, q) in points(), v0 in -5.0..5.0f64, vf in -5.0..5.0f64) {
        let via = ViaPoints::new(t.clone(), q.clone()).unwrap();
        // Either refused as ill-conditioned, or accurate to 1e-9.
        match via.polynomial(v0, 0.0, vf, 0.0) {
            Ok(p) => {
                let big_t = t[t.len() - 1] - t[0];
                let scale = q.iter().fold(0.0f64, |a, x| a.max(x.abs())) + (v0.abs() + vf.abs()) * big_t;
                for (ti, qi) in t.iter().zip(&q) {
                    prop_assert!(close(p.sample(*ti).position, *qi, 1e-9, scale));
                }
                prop_assert!(close(p.sample(t[0]).velocity, v0, 1e-9, scale / big_t));
            }
            Err(e) => {
                let ill = matches!(e, prm_trajectory::TrajectoryError::IllConditioned { .. });
                prop_assert!(ill);
            }
        }
    }

    #[test]
    fn lspb_via_reaches_ends_and_reports_deviation((t, q) in points(), a in 10.0..10000.0f64) {
        let via = ViaPoints::new(t.clone(), q.clone()).unwrap();
        match via.lspb(a) {
            Ok(l) => {
                let p = l.profile();
                let n = t.len() - 1;
                prop_assert!(close(p.sample(t[0]).position, q[0], 1e-9, 50.0));
                prop_assert!(close(p.sample(t[n]).position, q[n], 1e-9, 50.0));
                prop_assert!(p.sample(t[n]).velocity.abs() < 1e-9 * a.max(1.0) * 10.0);
                prop_assert!(p.extrema().acceleration.abs_max() <= a * (1.0 + 1e-9));
                continuity(p, 1, a.max(50.0))?;
                for (k, d) in l.deviations().iter().enumerate() {
                    prop_assert!(close((p.sample(t[k + 1]).position - q[k + 1]).abs(), *d, 1e-12, 50.0));
                }
            }
            Err(prm_trajectory::TrajectoryError::AccelerationTooLow { min, .. }) => {
                prop_assert!(min > a);
                prop_assert!(via.lspb(min).is_ok());
            }
            Err(e) => prop_assert!(false, "unexpected {}", e),
        }
    }
}

#[test]
fn degenerate_via_points() {
    let one = ViaPoints::new(vec![2.0], vec![5.0]).unwrap();
    for p in [
        one.cubic_spline(SplineEnds::Natural).unwrap(),
        one.polynomial(0.0, 0.0, 0.0, 0.0).unwrap(),
        one.lspb(1.0).unwrap().into_profile(),
        one.cubic(&[0.0]).unwrap(),
    ] {
        assert_eq!(p.sample(100.0).position, 5.0);
    }
    // Repeated positions (a zero-length move) and repeated points.
    let rep = ViaPoints::new(vec![0.0, 1.0, 1.0, 2.0, 3.0], vec![1.0, 1.0, 1.0, 1.0, 4.0]).unwrap();
    assert_eq!(rep.len(), 4);
    let l = rep.lspb(50.0).unwrap();
    assert!((l.profile().sample(3.0).position - 4.0).abs() < 1e-9);
    assert!(rep.cubic_spline(SplineEnds::default()).is_ok());
    assert!(ViaPoints::new(vec![0.0, 0.0], vec![0.0, 1.0]).is_err());
    assert!(ViaPoints::new(vec![0.0, 1.0], vec![0.0]).is_err());
    assert!(ViaPoints::new(vec![], vec![]).is_err());
    assert!(ViaPoints::new(vec![0.0, f64::NAN], vec![0.0, 1.0]).is_err());
}

/// One polynomial through all points is solved for the displacement from the first point in
/// a well-conditioned (Newton) form: `prm traj via --q 1e6,... --t 0,1,2,3,3.1,3.2 --method
/// poly --v0 1` gave qd -0.4465717458 and qdd 0.386735494 at t = 0.8, and -0.4465717138,
/// 0.386735635 at offset 0; the exact (rational) values are -0.446571715661 and
/// 0.386735626951.
#[test]
fn polynomial_is_accurate_and_offset_invariant() {
    let times = vec![0.0, 1.0, 2.0, 3.0, 3.1, 3.2];
    let (v_exact, a_exact) = (-0.446571715661, 0.386735626951);
    let at = |off: f64| {
        ViaPoints::new(times.clone(), vec![off; 6])
            .unwrap()
            .polynomial(1.0, 0.0, 0.0, 0.0)
            .unwrap()
    };
    let reference = at(0.0).sample(0.8);
    for off in [0.0, 1e6, -3e8] {
        let p = at(off);
        let s = p.sample(0.8);
        // (the exact values are given to 12 digits)
        assert!(
            (s.velocity - v_exact).abs() <= 1e-9 * v_exact.abs(),
            "{off}: {}",
            s.velocity
        );
        assert!(
            (s.acceleration - a_exact).abs() <= 1e-9 * a_exact.abs(),
            "{off}: {}",
            s.acceleration
        );
        assert!((s.velocity - reference.velocity).abs() <= 1e-12);
        assert!((s.acceleration - reference.acceleration).abs() <= 1e-12);
        let tol = 1e-9 * off.abs().max(1.0);
        assert!((s.position - off - reference.position).abs() <= tol);
        for (t, want) in [(0.0, 1.0), (3.2, 0.0)] {
            let e = p.sample(t);
            assert!((e.velocity - want).abs() <= 1e-9 && e.acceleration.abs() <= 1e-9);
        }
        for &t in &times {
            assert!((p.sample(t).position - off).abs() <= tol, "{off} at {t}");
        }
    }
}
