//! The chapter's worked examples, with exact values.

use prm_trajectory::{BangBang, Cubic, Endpoint, Limits, Lspb, Profile, Quintic, ViaPoints};

#[test]
fn example_5_7_cubic_10_to_20_in_one_second() {
    let c = Cubic::new(10.0, 0.0, 20.0, 0.0, 0.0, 1.0).unwrap();
    // q(t) = 10 + 30 t^2 - 20 t^3
    assert_eq!(c.coefficients(), [10.0, 0.0, 30.0, -20.0]);
    for k in 0..=20 {
        let t = k as f64 / 20.0;
        let s = c.sample(t);
        assert!((s.position - (10.0 + 30.0 * t * t - 20.0 * t * t * t)).abs() < 1e-12);
        assert!((s.velocity - (60.0 * t - 60.0 * t * t)).abs() < 1e-12);
        assert!((s.acceleration - (60.0 - 120.0 * t)).abs() < 1e-12);
        assert_eq!(s.jerk, -120.0);
    }
}

#[test]
fn example_5_8_quintic_0_to_40_in_two_seconds() {
    let q = Quintic::new(Endpoint::rest(0.0), Endpoint::rest(40.0), 0.0, 2.0).unwrap();
    assert_eq!(q.coefficients(), [0.0, 0.0, 0.0, 50.0, -37.5, 7.5]);
    let e = q.sample(2.0);
    assert_eq!(e.position, 40.0);
    assert_eq!(e.velocity, 0.0);
    assert_eq!(e.acceleration, 0.0);
    assert_eq!(q.sample(1.0).position, 20.0);
}

#[test]
fn figure_5_17_lspb_blend_time_one_third() {
    let l = Lspb::new(0.0, 40.0, 0.0, 1.0, 60.0).unwrap();
    assert!((l.blend_time() - 1.0 / 3.0).abs() < 1e-15);
    assert_eq!(l.velocity(), 60.0);
    assert!((l.acceleration() - 180.0).abs() < 1e-12);
    assert_eq!(l.sample(1.0).position, 40.0);
    assert!((l.sample(0.5).position - 20.0).abs() < 1e-12);
    // eq. 5.73: 40 < V <= 80
    assert!(Lspb::new(0.0, 40.0, 0.0, 1.0, 40.0).is_err());
    assert!(Lspb::new(0.0, 40.0, 0.0, 1.0, 80.0).is_ok());
    assert_eq!(
        Lspb::new(0.0, 40.0, 0.0, 1.0, 81.0)
            .unwrap_err()
            .to_string(),
        "cruise speed 81 is outside the allowed range (40, 80]"
    );
}

#[test]
fn bang_bang_0_to_40_with_160_switches_at_half_second() {
    let b = BangBang::new(0.0, 40.0, 0.0, &Limits::acceleration(160.0)).unwrap();
    assert_eq!(b.switch_times(), vec![0.5]);
    assert_eq!(b.duration(), 1.0);
    // ts = sqrt(|qf - q0| / a) = 0.5, Vs = a ts = 80
    assert_eq!(b.peak_velocity(), 80.0);
    assert_eq!(b.sample(0.5).position, 20.0);
    assert_eq!(b.sample(1.0).position, 40.0);
}

#[test]
fn sixth_order_polynomial_through_three_points() {
    let v = ViaPoints::new(vec![0.0, 1.0, 2.0], vec![10.0, 20.0, 15.0]).unwrap();
    let p = v.polynomial(0.0, 0.0, 0.0, 0.0).unwrap();
    assert_eq!(p.pieces()[0].coefficients.len(), 7);
    for (t, q) in [(0.0, 10.0), (1.0, 20.0), (2.0, 15.0)] {
        assert!((p.sample(t).position - q).abs() < 1e-11);
    }
    for t in [0.0, 2.0] {
        let s = p.sample(t);
        assert!(s.velocity.abs() < 1e-10 && s.acceleration.abs() < 1e-9);
    }
}

#[test]
fn profiles_hold_their_end_states() {
    let c = Cubic::new(1.0, 2.0, 3.0, -1.0, 5.0, 6.0).unwrap();
    assert_eq!(c.sample(0.0), c.sample(5.0));
    assert_eq!(c.sample(100.0), c.sample(6.0));
    assert!((c.sample(100.0).position - 3.0).abs() < 1e-12);
}
