//! The shape of a motion does not depend on its start time: the same durations, switch
//! times, accelerations and values (as functions of `t - t0`) for any `t0`, to 1e-9
//! relative (review: LSPB and minimum-time breakpoints were absolute times, rounded to the
//! resolution of `f64` there, 2.4e-7 s at t0 = 1.7e9).

use prm_trajectory::{
    BangBang, Cubic, Endpoint, JointTrajectory, Limits, Lspb, Piecewise, Profile, Quintic,
    Synchronization, ViaPoints,
};

const STARTS: [f64; 4] = [1e6, 1.7e9, 1e12, -1.7e9];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

/// `shifted` and `reference` (the same law at t0 = 0) have the same duration and, at every
/// representable `t0 + τ` on a grid, the same state at `τ` (to 1e-9 relative of the
/// reference's scale); `t0 + τ` is exactly representable for every grid point used.
fn assert_same_shape(shifted: &Piecewise, reference: &Piecewise, t0: f64, what: &str) {
    assert_eq!(shifted.start_time(), t0, "{what}");
    assert!(
        rel(shifted.duration(), reference.duration()) <= 1e-12,
        "{what} at t0 = {t0}: duration {} against {}",
        shifted.duration(),
        reference.duration()
    );
    let e = reference.extrema();
    let (qs, vs, as_) = (
        e.position.abs_max(),
        e.velocity.abs_max(),
        e.acceleration.abs_max(),
    );
    // times that are exact both at 0 and at t0: multiples of the resolution at t0
    let tick = (t0.abs().next_up() - t0.abs()).max(1.0 / 1024.0);
    let d = reference.duration();
    let n = (d / tick).floor() as i64;
    let step = (n / 400).max(1);
    let mut k = 0;
    while k <= n {
        let tau = k as f64 * tick;
        let (got, want) = (shifted.sample(t0 + tau), reference.sample(tau));
        assert!(
            (got.position - want.position).abs() <= 1e-9 * qs.max(1.0)
                && (got.velocity - want.velocity).abs() <= 1e-9 * vs.max(1.0)
                && (got.acceleration - want.acceleration).abs() <= 1e-9 * as_.max(1.0),
            "{what} at t0 = {t0}, τ = {tau}: {got:?} against {want:?}"
        );
        k += step;
    }
    let (end, want) = (
        shifted.sample(shifted.end_time()),
        reference.sample(reference.end_time()),
    );
    assert!(
        (end.position - want.position).abs() <= 1e-9 * qs.max(1.0)
            && (end.velocity - want.velocity).abs() <= 1e-9 * vs.max(1.0),
        "{what} at t0 = {t0}: end {end:?} against {want:?}"
    );
}

/// `prm traj min-time --t0 1700000000 --q0 0 --qf 1 --vmax 1.5 --amax 4.5` lasted
/// 0.9999997615814209 s (1 = 1/1.5 + 1.5/4.5), ended at 1700000000.9999998 and passed
/// the midpoint at 0.5000001192; at t0 = 1e12 it lasted 1.0001220703125 s.
#[test]
fn bang_bang_is_the_same_motion_at_any_start_time() {
    let limits = Limits::new(1.5, 4.5);
    let reference = BangBang::new(0.0, 1.0, 0.0, &limits).unwrap();
    assert_eq!(reference.duration(), 1.0);
    for t0 in STARTS {
        let b = BangBang::new(0.0, 1.0, t0, &limits).unwrap();
        assert_eq!(b.duration(), 1.0, "t0 = {t0}");
        assert_eq!(b.end_time(), t0 + 1.0, "t0 = {t0}");
        let mid = b.sample(t0 + 0.5);
        assert!((mid.position - 0.5).abs() <= 1e-12, "t0 = {t0}: {mid:?}");
        for (s, r) in b.switch_times().iter().zip(reference.switch_times()) {
            // the switch times are t0 + the reference's, rounded once
            assert_eq!(*s, t0 + r, "t0 = {t0}");
        }
        assert_same_shape(&b.into(), &reference.clone().into(), t0, "bang-bang");
        // non-zero velocities and a move that must reverse
        let l = Limits::new(10.0, 1.0);
        let r = BangBang::with_velocities(0.0, 2.0, 1.0, 0.0, 0.0, &l).unwrap();
        let b = BangBang::with_velocities(0.0, 2.0, 1.0, 0.0, t0, &l).unwrap();
        assert_eq!(b.duration(), r.duration(), "t0 = {t0}");
        assert_same_shape(&b.into(), &r.into(), t0, "reversing bang-bang");
    }
}

/// Phase- and time-synchronised multi-joint motions, and their reported duration.
#[test]
fn synchronised_motions_are_the_same_at_any_start_time() {
    let limits = [Limits::new(1.5, 4.5), Limits::new(1.0, 2.0)];
    for sync in [
        Synchronization::Phase,
        Synchronization::Time,
        Synchronization::None,
    ] {
        let at = |t0| {
            JointTrajectory::minimum_time_synchronized(
                &[0.0, 0.0],
                &[0.0, 0.0],
                &[1.0, 0.5],
                &[0.0, 0.0],
                &limits,
                sync,
                t0,
            )
            .unwrap()
            .trajectory
        };
        let reference = at(0.0);
        for t0 in STARTS {
            let t = at(t0);
            assert!(
                rel(t.duration(), reference.duration()) <= 1e-12,
                "{sync:?} at t0 = {t0}: {} against {}",
                t.duration(),
                reference.duration()
            );
            for j in 0..2 {
                assert_same_shape(
                    &t.joints()[j],
                    &reference.joints()[j],
                    t0,
                    &format!("{sync:?} joint {j}"),
                );
            }
        }
    }
}

/// `prm traj lspb --t0 1700000000 --tf 1700000001 --q0 0 --qf 1 --amax 102.01` had blends
/// at ±102.00941629743788, and `--t0 1000000 --tf 1000000.001 --v 1000.001` at
/// ±954438131326.07 (V / tb = 954658126789.28); `with_acceleration(0, 1, 1.7e9, 1.7e9 + 1,
/// 102.01)` jumped by 2.86e-8 where the blends meet the cruise.
#[test]
fn lspb_is_the_same_motion_at_any_start_time() {
    for t0 in STARTS {
        let l = Lspb::with_acceleration(0.0, 1.0, t0, t0 + 1.0, 102.01).unwrap();
        let r = Lspb::with_acceleration(0.0, 1.0, 0.0, 1.0, 102.01).unwrap();
        assert_eq!(l.duration(), 1.0);
        for tau in [0.0, 0.5 * l.blend_time(), 1.0] {
            assert_eq!(l.sample(t0 + tau).acceleration.abs(), 102.01, "t0 = {t0}");
        }
        assert_eq!(l.extrema().acceleration.abs_max(), 102.01);
        // continuous where the blends meet the cruise
        let law = Piecewise::from(l.clone());
        for w in law.pieces().windows(2) {
            let c = &w[0].coefficients;
            let x = w[0].duration;
            let left_q = c[0] + c[1] * x + c.get(2).copied().unwrap_or(0.0) * x * x;
            assert!(
                (left_q - w[1].coefficients[0]).abs() <= 1e-12,
                "t0 = {t0}: {left_q} against {}",
                w[1].coefficients[0]
            );
        }
        assert_same_shape(&law, &r.into(), t0, "LSPB by acceleration");
    }
    let (t0, tf) = (1e6, 1e6 + 0.001);
    let l = Lspb::new(0.0, 1.0, t0, tf, 1000.001).unwrap();
    let expected = l.velocity() / l.blend_time();
    assert!(rel(l.acceleration(), expected) <= 1e-12);
    let s = l.sample(t0 + 0.25 * l.blend_time());
    assert!(
        rel(s.acceleration, expected) <= 1e-9,
        "{} against {expected}",
        s.acceleration
    );
    let e = l.sample(tf - 0.25 * l.blend_time());
    assert!(rel(-e.acceleration, expected) <= 1e-9, "{}", e.acceleration);
    for t0 in STARTS {
        let l = Lspb::new(0.0, 1.0, t0, t0 + 2.0, 0.75).unwrap();
        let r = Lspb::new(0.0, 1.0, 0.0, 2.0, 0.75).unwrap();
        assert_same_shape(&l.into(), &r.into(), t0, "LSPB by speed");
    }
}

/// Cubic, quintic and via-point motions were already exact at any start time: they stay so.
#[test]
fn polynomials_and_via_points_are_the_same_at_any_start_time() {
    for t0 in STARTS {
        let c = Cubic::new(1.0, 0.5, 2.0, -0.5, t0, t0 + 2.0).unwrap();
        let r = Cubic::new(1.0, 0.5, 2.0, -0.5, 0.0, 2.0).unwrap();
        assert_same_shape(&c.into(), &r.into(), t0, "cubic");
        let q = Quintic::new(Endpoint::rest(0.0), Endpoint::rest(3.0), t0, t0 + 2.0).unwrap();
        let r = Quintic::new(Endpoint::rest(0.0), Endpoint::rest(3.0), 0.0, 2.0).unwrap();
        assert_same_shape(&q.into(), &r.into(), t0, "quintic");
        let times = [0.0, 1.0, 2.5, 4.0];
        let q = vec![0.0, 30.0, 10.0, 50.0];
        let v = ViaPoints::new(times.iter().map(|t| t0 + t).collect(), q.clone()).unwrap();
        let r = ViaPoints::new(times.to_vec(), q).unwrap();
        assert_same_shape(
            &v.cubic_spline(prm_trajectory::SplineEnds::Clamped { v0: 0.0, vf: 0.0 })
                .unwrap(),
            &r.cubic_spline(prm_trajectory::SplineEnds::Clamped { v0: 0.0, vf: 0.0 })
                .unwrap(),
            t0,
            "cubic spline",
        );
    }
}
