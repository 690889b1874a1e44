//! Property tests of the single-joint profiles: boundary conditions, limits, minimality.

use prm_trajectory::{BangBang, Cubic, Endpoint, Limits, Lspb, Profile, Quintic, TrajectoryError};
use proptest::prelude::*;

use crate::common::{SLACK, close};

fn cfg() -> ProptestConfig {
    ProptestConfig::with_cases(256)
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn cubic_meets_boundary_conditions(
        q0 in -1e3..1e3f64, v0 in -1e2..1e2f64, qf in -1e3..1e3f64, vf in -1e2..1e2f64,
        t0 in -1e6..1e6f64, d in 0.01..100.0f64,
    ) {
        let c = Cubic::new(q0, v0, qf, vf, t0, t0 + d).unwrap();
        let (a, b) = (c.sample(t0), c.sample(t0 + d));
        let scale = q0.abs() + qf.abs() + (v0.abs() + vf.abs()) * d;
        prop_assert!(close(a.position, q0, 1e-9, scale));
        prop_assert!(close(b.position, qf, 1e-9, scale));
        prop_assert!(close(a.velocity, v0, 1e-9, scale / d));
        prop_assert!(close(b.velocity, vf, 1e-9, scale / d));
    }

    #[test]
    fn quintic_meets_boundary_conditions(
        q0 in -1e3..1e3f64, v0 in -1e2..1e2f64, a0 in -1e2..1e2f64,
        qf in -1e3..1e3f64, vf in -1e2..1e2f64, af in -1e2..1e2f64,
        t0 in -1e6..1e6f64, d in 0.05..50.0f64,
    ) {
        let q = Quintic::new(Endpoint::new(q0, v0, a0), Endpoint::new(qf, vf, af), t0, t0 + d).unwrap();
        let (s, e) = (q.sample(t0), q.sample(t0 + d));
        let scale = q0.abs() + qf.abs() + (v0.abs() + vf.abs()) * d + (a0.abs() + af.abs()) * d * d;
        prop_assert!(close(s.position, q0, 1e-9, scale));
        prop_assert!(close(e.position, qf, 1e-9, scale));
        prop_assert!(close(s.velocity, v0, 1e-9, scale / d));
        prop_assert!(close(e.velocity, vf, 1e-9, scale / d));
        prop_assert!(close(s.acceleration, a0, 1e-9, scale / (d * d)));
        prop_assert!(close(e.acceleration, af, 1e-9, scale / (d * d)));
    }

    #[test]
    fn lspb_range_boundaries_and_peak(
        q0 in -1e3..1e3f64, h in -1e3..1e3f64, t0 in -1e3..1e3f64, d in 0.01..100.0f64,
        f in 0.0..1.5f64,
    ) {
        prop_assume!(h.abs() > 1e-6);
        let qf = q0 + h;
        let (min, max) = (h.abs() / d, 2.0 * h.abs() / d);
        // f in (0,1]: inside the range; f in (1, 1.5): above it.
        let v = min + f * (max - min);
        let r = Lspb::new(q0, qf, t0, t0 + d, v);
        if f > 1.0 + 1e-9 || f == 0.0 {
            let is_range = matches!(r, Err(TrajectoryError::SpeedOutOfRange { .. }));
            prop_assert!(is_range);
        } else if f > 1e-6 && f <= 1.0 {
            let l = r.unwrap();
            let scale = q0.abs() + qf.abs();
            prop_assert!(close(l.sample(t0 + d).position, qf, 1e-9, scale));
            prop_assert!(close(l.sample(t0).position, q0, 1e-9, scale));
            let e = l.extrema();
            prop_assert!(e.velocity.abs_max() <= v * (1.0 + SLACK));
            prop_assert!(close(e.velocity.abs_max(), v, 1e-9, v));
            prop_assert!(e.acceleration.abs_max() <= l.acceleration() * (1.0 + SLACK));
            prop_assert!(close(l.acceleration() * l.blend_time(), v, 1e-9, v));
        }
    }

    #[test]
    fn bang_bang_rest_to_rest_is_the_closed_form(
        q0 in -1e3..1e3f64, h in -1e3..1e3f64, vmax in 0.1..100.0f64, amax in 0.1..1000.0f64,
    ) {
        let qf = q0 + h;
        let lim = Limits::new(vmax, amax);
        let b = BangBang::new(q0, qf, 0.0, &lim).unwrap();
        let ts = (h.abs() / amax).sqrt();
        let expected = if amax * ts <= vmax {
            2.0 * ts
        } else {
            let ta = vmax / amax;
            2.0 * ta + (h.abs() - vmax * ta) / vmax
        };
        prop_assert!(close(b.duration(), expected, 1e-9, expected));
        prop_assert!(close(b.sample(b.end_time()).position, qf, 1e-9, q0.abs() + qf.abs()));
        let e = b.extrema();
        prop_assert!(e.velocity.abs_max() <= vmax * (1.0 + SLACK));
        prop_assert!(e.acceleration.abs_max() <= amax * (1.0 + SLACK));
        // Acceleration only: the textbook bang-bang, tf = 2 ts.
        let p = BangBang::new(q0, qf, 0.0, &Limits::acceleration(amax)).unwrap();
        prop_assert!(close(p.duration(), 2.0 * ts, 1e-12, 2.0 * ts));
    }

    #[test]
    fn bang_bang_with_velocities_is_time_optimal(
        h in -100.0..100.0f64, v0 in -10.0..10.0f64, vf in -10.0..10.0f64,
        vmax in 0.5..10.0f64, amax in 0.1..100.0f64,
    ) {
        let lim = Limits::new(vmax, amax);
        let vf = vf.clamp(-vmax, vmax);
        let b = BangBang::with_velocities(0.0, v0, h, vf, 0.0, &lim).unwrap();
        let end = b.sample(b.end_time());
        let scale = h.abs() + v0 * v0 / amax + vmax * vmax / amax;
        prop_assert!(close(end.position, h, 1e-9, scale));
        prop_assert!(close(end.velocity, vf, 1e-9, vmax + v0.abs()));
        let e = b.extrema();
        prop_assert!(e.acceleration.abs_max() <= amax * (1.0 + SLACK));
        // Above vmax only while braking from a start above it.
        prop_assert!(e.velocity.abs_max() <= vmax.max(v0.abs()) * (1.0 + SLACK));
        // Bang-bang structure (Pontryagin): every phase at ±amax or cruising at ±vmax.
        for p in b.phases().iter().filter(|p| p.duration > 0.0) {
            prop_assert!(p.acceleration.abs() == amax || p.acceleration == 0.0);
        }
        // Minimality: no profile of the same family is shorter.
        if b.duration() > 1e-6 {
            let shorter = BangBang::with_duration(0.0, v0, h, vf, 0.0, b.duration() * (1.0 - 1e-6), &lim);
            prop_assert!(shorter.is_err());
        }
        // Stretching keeps boundary conditions and limits.
        let longer = BangBang::with_duration(0.0, v0, h, vf, 0.0, b.duration() * 1.5 + 0.1, &lim);
        if let Ok(l) = longer {
            let end = l.sample(l.end_time());
            prop_assert!(close(end.position, h, 1e-9, scale));
            prop_assert!(close(end.velocity, vf, 1e-9, vmax + v0.abs()));
            prop_assert!(close(l.duration(), b.duration() * 1.5 + 0.1, 1e-9, l.duration()));
            let e = l.extrema();
            prop_assert!(e.acceleration.abs_max() <= amax * (1.0 + SLACK));
            prop_assert!(e.velocity.abs_max() <= vmax.max(v0.abs()) * (1.0 + SLACK));
        }
    }
}

#[test]
fn bad_limits_are_errors_not_panics() {
    for l in [
        Limits::new(0.0, 1.0),
        Limits::new(1.0, 0.0),
        Limits::new(-1.0, 1.0),
        Limits::new(f64::NAN, 1.0),
        Limits::new(1.0, f64::INFINITY),
    ] {
        assert!(BangBang::new(0.0, 1.0, 0.0, &l).is_err());
    }
    assert!(BangBang::new(f64::NAN, 1.0, 0.0, &Limits::default()).is_err());
    assert!(Lspb::with_acceleration(0.0, 1.0, 0.0, 1.0, f64::NAN).is_err());
    assert!(Cubic::new(0.0, 0.0, 1.0, 0.0, 2.0, 1.0).is_err());
}

/// Sampling at a NaN time gives NaN in every field, for every time law and for piecewise,
/// multi-joint and path trajectories (`Cubic::rest_to_rest(0, 1, 0, 1).sample(NaN)` returned
/// the start state, q 0 and a 6); outside `[t0, tf]` the end states are still held.
#[test]
fn sampling_at_nan_is_nan() {
    use prm_trajectory::{
        JointState, JointTrajectory, PathTiming, Piecewise, Synchronization, ViaPoints, time_path,
    };
    let nan = |s: JointState<f64>, what: &str| {
        assert!(
            s.position.is_nan()
                && s.velocity.is_nan()
                && s.acceleration.is_nan()
                && s.jerk.is_nan(),
            "{what}: {s:?}"
        );
    };
    let cubic = Cubic::rest_to_rest(0.0, 1.0, 0.0, 1.0).unwrap();
    nan(cubic.sample(f64::NAN), "cubic");
    assert_eq!(cubic.sample(-1.0).position, 0.0);
    assert_eq!(cubic.sample(2.0).position, 1.0);
    let quintic = Quintic::new(Endpoint::rest(0.0), Endpoint::rest(1.0), 0.0, 1.0).unwrap();
    nan(quintic.sample(f64::NAN), "quintic");
    let lspb = Lspb::new(0.0, 40.0, 0.0, 1.0, 60.0).unwrap();
    nan(lspb.sample(f64::NAN), "lspb");
    let bang = BangBang::new(0.0, 1.0, 0.0, &Limits::new(1.0, 2.0)).unwrap();
    nan(bang.sample(f64::NAN), "bang-bang");
    nan(
        Piecewise::constant(2.0, 0.0).unwrap().sample(f64::NAN),
        "constant",
    );
    let via = ViaPoints::new(vec![0.0, 1.0, 2.5, 4.0], vec![0.0, 30.0, 10.0, 50.0]).unwrap();
    let spline = via
        .cubic_spline(prm_trajectory::SplineEnds::Natural)
        .unwrap();
    nan(spline.sample(f64::NAN), "spline");
    let multi = JointTrajectory::minimum_time(
        &[0.0, 1.0],
        &[2.0, -1.0],
        &[Limits::new(1.0, 2.0)],
        Synchronization::Phase,
    )
    .unwrap();
    let s = multi.sample(f64::NAN);
    assert!(
        s.position.iter().chain(&s.velocity).all(|x| x.is_nan()),
        "{s:?}"
    );
    let path = vec![vec![0.0, 0.0], vec![1.0, 0.5], vec![2.0, 0.0]];
    let timed = time_path(&path, &[Limits::new(1.0, 2.0)], PathTiming::StopAtWaypoints).unwrap();
    let s = timed.sample(f64::NAN);
    assert!(
        s.position.iter().chain(&s.acceleration).all(|x| x.is_nan()),
        "{s:?}"
    );
    assert_eq!(timed.sample(-1.0).position, vec![0.0, 0.0]);
}
