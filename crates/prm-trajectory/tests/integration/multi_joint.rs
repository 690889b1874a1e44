//! Property tests of multi-joint synchronisation.

use prm_trajectory::{BangBang, JointTrajectory, Limits, Profile, Synchronization};
use proptest::prelude::*;

use crate::common::{SLACK, close};

fn joints() -> impl Strategy<Value = Vec<(f64, f64, f64, f64)>> {
    prop::collection::vec(
        (-10.0..10.0f64, -10.0..10.0f64, 0.1..5.0f64, 0.1..20.0f64),
        1..=7,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn synchronised_joints_finish_together_within_limits(js in joints()) {
        let start: Vec<f64> = js.iter().map(|j| j.0).collect();
        let goal: Vec<f64> = js.iter().map(|j| j.1).collect();
        let limits: Vec<Limits> = js.iter().map(|j| Limits::new(j.2, j.3)).collect();
        let slowest = js
            .iter()
            .map(|j| BangBang::new(j.0, j.1, 0.0, &Limits::new(j.2, j.3)).unwrap().duration())
            .fold(0.0, f64::max);
        for sync in [Synchronization::Phase, Synchronization::Time, Synchronization::None] {
            let t = JointTrajectory::minimum_time(&start, &goal, &limits, sync).unwrap();
            match sync {
                // Time and None: exactly the slowest joint's minimum time.
                Synchronization::Time | Synchronization::None => {
                    prop_assert!(close(t.duration(), slowest, 1e-9, slowest));
                }
                _ => prop_assert!(t.duration() >= slowest * (1.0 - 1e-12)),
            }
            let end = t.sample(t.end_time());
            for j in 0..start.len() {
                prop_assert!(close(end.position[j], goal[j], 1e-9, 10.0));
                prop_assert!(end.velocity[j].abs() < 1e-9);
            }
            for (e, l) in t.extrema().iter().zip(&limits) {
                prop_assert!(e.velocity.abs_max() <= l.vmax * (1.0 + SLACK));
                prop_assert!(e.acceleration.abs_max() <= l.amax * (1.0 + SLACK));
            }
            if sync == Synchronization::Phase {
                // A straight line in joint space.
                for k in 0..=50 {
                    let s = t.sample(t.duration() * k as f64 / 50.0);
                    let r = (0..start.len())
                        .max_by(|&a, &b| (goal[a] - start[a]).abs().total_cmp(&(goal[b] - start[b]).abs()))
                        .unwrap();
                    if goal[r] == start[r] { continue; }
                    let f = (s.position[r] - start[r]) / (goal[r] - start[r]);
                    for j in 0..start.len() {
                        prop_assert!(close(s.position[j], start[j] + f * (goal[j] - start[j]), 1e-9, 10.0));
                    }
                }
            }
        }
    }

    #[test]
    fn phase_equals_slowest_when_limits_are_proportional(
        h in prop::collection::vec(0.5..10.0f64, 1..=7), vmax in 0.1..5.0f64, amax in 0.1..20.0f64,
    ) {
        // Limits proportional to each joint's displacement: the slowest joint's fractions
        // are feasible for all, so phase synchronisation costs nothing.
        let start = vec![0.0; h.len()];
        let limits: Vec<Limits> = h.iter().map(|x| Limits::new(vmax * x, amax * x)).collect();
        let t = JointTrajectory::minimum_time(&start, &h, &limits, Synchronization::Phase).unwrap();
        let b = BangBang::new(0.0, 1.0, 0.0, &Limits::new(vmax, amax)).unwrap();
        prop_assert!(close(t.duration(), b.duration(), 1e-9, b.duration()));
    }

    #[test]
    fn nonzero_velocities_synchronise(
        js in prop::collection::vec((-5.0..5.0f64, -1.0..1.0f64, -1.0..1.0f64), 1..=7),
    ) {
        let start: Vec<f64> = vec![0.0; js.len()];
        let goal: Vec<f64> = js.iter().map(|j| j.0).collect();
        let v0: Vec<f64> = js.iter().map(|j| j.1).collect();
        let vf: Vec<f64> = js.iter().map(|j| j.2).collect();
        let limits = [Limits::new(2.0, 3.0)];
        for sync in [Synchronization::Phase, Synchronization::Time] {
            // Time synchronisation of non-zero velocities may be unreachable for a joint; it
            // must then be an error, never a wrong trajectory.
            if let Ok(t) = JointTrajectory::minimum_time_between(&start, &v0, &goal, &vf, &limits, sync, 0.0) {
                let end = t.sample(t.end_time());
                for j in 0..js.len() {
                    prop_assert!(close(end.position[j], goal[j], 1e-9, 10.0));
                    prop_assert!(close(end.velocity[j], vf[j], 1e-9, 1.0));
                }
                for e in t.extrema() {
                    prop_assert!(e.velocity.abs_max() <= 2.0 * (1.0 + SLACK));
                    prop_assert!(e.acceleration.abs_max() <= 3.0 * (1.0 + SLACK));
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Joints that arrive moving may be unable to make some durations above their minimum
    /// time; time synchronisation still finds a common duration, the least one (no duration
    /// between the slowest minimum time and it is made by every joint).
    #[test]
    fn time_sync_finds_the_least_common_duration(
        js in prop::collection::vec((-3.0..3.0f64, -1.5..1.5f64, -1.5..1.5f64), 2..=4),
        vmax in prop::option::of(1.6..4.0f64),
    ) {
        let n = js.len();
        let start = vec![0.0; n];
        let goal: Vec<f64> = js.iter().map(|j| j.0).collect();
        let v0: Vec<f64> = js.iter().map(|j| j.1).collect();
        let vf: Vec<f64> = js.iter().map(|j| j.2).collect();
        let limits = [Limits::new(vmax.unwrap_or(f64::INFINITY), 1.0)];
        let t = JointTrajectory::minimum_time_between(
            &start, &v0, &goal, &vf, &limits, Synchronization::Time, 0.0,
        );
        prop_assert!(t.is_ok(), "{:?}", t.err());
        let t = t.unwrap();
        let end = t.sample(t.end_time());
        for j in 0..n {
            prop_assert!(close(end.position[j], goal[j], 1e-9, 10.0));
            prop_assert!(close(end.velocity[j], vf[j], 1e-9, 1.0));
        }
        for e in t.extrema() {
            prop_assert!(e.velocity.abs_max() <= limits[0].vmax * (1.0 + SLACK));
            prop_assert!(e.acceleration.abs_max() <= 1.0 + SLACK);
        }
        let own: Vec<f64> = (0..n)
            .map(|j| BangBang::with_velocities(0.0, v0[j], goal[j], vf[j], 0.0, &limits[0]).unwrap().duration())
            .collect();
        let slowest = own.iter().copied().fold(0.0, f64::max);
        prop_assert!(t.duration() >= slowest * (1.0 - 1e-12));
        // every duration from the slowest minimum up to the one found (excluded) is one that
        // some joint cannot make
        for k in 0..200 {
            let d = slowest + (t.duration() - slowest) * f64::from(k) / 200.0;
            if d >= t.duration() * (1.0 - 1e-9) {
                break;
            }
            let every = (0..n).all(|j| {
                own[j] >= d * (1.0 - 1e-12)
                    || BangBang::with_duration(0.0, v0[j], goal[j], vf[j], 0.0, d, &limits[0]).is_ok()
            });
            prop_assert!(!every, "{d} s is made by every joint, but {} s was chosen", t.duration());
        }
    }
}

#[test]
fn time_sync_waits_out_a_joint_that_cannot_arrive_moving_sooner() {
    // joint 2 covers 0.1 from 1 to 1 in 0.0975 to 0.1026 s or from 3.897 s (2 + sqrt 3.6)
    let limits = [Limits::new(f64::INFINITY, 1.0)];
    let t = JointTrajectory::minimum_time_between(
        &[0.0, 0.0],
        &[0.0, 1.0],
        &[1.0, 0.1],
        &[0.0, 1.0],
        &limits,
        Synchronization::Time,
        0.0,
    )
    .unwrap();
    assert!(
        close(t.duration(), 2.0 + 3.6f64.sqrt(), 1e-9, 1.0),
        "{}",
        t.duration()
    );
    let end = t.sample(t.end_time());
    assert!(close(end.position[1], 0.1, 1e-9, 1.0) && close(end.velocity[1], 1.0, 1e-9, 1.0));
}

#[test]
fn phase_never_breaks_a_limit_even_when_slowest_fractions_would() {
    // Joint 0 is velocity limited, joint 1 acceleration limited: scaling joint 0's trapezoid
    // to joint 1 would exceed joint 1's acceleration; phase sync must take longer instead.
    let limits = [Limits::new(0.1, 100.0), Limits::new(100.0, 0.1)];
    let t =
        JointTrajectory::minimum_time(&[0.0, 0.0], &[1.0, 1.0], &limits, Synchronization::Phase)
            .unwrap();
    crate::common::assert_limits_1khz(&t, &limits);
    let b0 = BangBang::new(0.0, 1.0, 0.0, &limits[0]).unwrap();
    assert!(t.duration() >= b0.duration());
}
