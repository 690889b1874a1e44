//! Inverse kinematics: FK(IK(pose)) == pose to 1e-9 for many random reachable poses, both
//! two-link branches, unreachable targets reported as `Ok(None)`, and continuity along a
//! sequence of poses.

use prm_scene::robot::ik::{self, IkOptions, IkTarget};
use prm_scene::robot::{PlanarArm, SelfCollision};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

fn random_arm(rng: &mut ChaCha8Rng, links: usize) -> PlanarArm {
    let lengths = (0..links).map(|_| rng.random_range(0.3..1.5)).collect();
    let base = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
    PlanarArm::new(base, lengths, 0.0, SelfCollision::Ignore).unwrap()
}

#[test]
fn two_link_closed_form_both_branches() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for _ in 0..500 {
        let arm = random_arm(&mut rng, 2);
        let q = [rng.random_range(-PI..PI), rng.random_range(-PI..PI)];
        let target = arm.tip(&q);
        let [a, b] = ik::two_link(&arm, target)
            .unwrap()
            .expect("reachable by construction");
        assert!(a[1] >= 0.0 && b[1] <= 0.0);
        for s in [a, b] {
            let t = arm.tip(&s);
            assert!((t[0] - target[0]).abs() < 1e-9 && (t[1] - target[1]).abs() < 1e-9);
        }
        // the generating configuration is one of the two branches (modulo 2π)
        let matches = |s: [f64; 2]| angle_diff(s[0], q[0]) < 1e-6 && angle_diff(s[1], q[1]) < 1e-6;
        assert!(matches(a) || matches(b), "{q:?} not in {a:?} / {b:?}");
    }
    let arm = PlanarArm::new([0.0, 0.0], vec![1.0, 0.5], 0.0, SelfCollision::Ignore).unwrap();
    assert!(ik::two_link(&arm, [1.6, 0.0]).unwrap().is_none());
    assert!(ik::two_link(&arm, [0.4, 0.0]).unwrap().is_none());
    // at full stretch both branches coincide
    let [a, b] = ik::two_link(&arm, [0.0, 1.5]).unwrap().unwrap();
    assert!((a[0] - b[0]).abs() < 1e-6 && a[1].abs() < 1e-6);
}

#[test]
fn numeric_ik_reaches_random_poses() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let options = IkOptions::default();
    let mut solved = 0;
    for trial in 0..120 {
        let links = 3 + trial % 5;
        let arm = random_arm(&mut rng, links);
        let bounds = vec![[-2.5, 2.5]; links];
        let q: Vec<f64> = bounds
            .iter()
            .map(|b| rng.random_range(b[0]..b[1]))
            .collect();
        let pose = arm.tip_pose(&q);
        let target = if trial % 2 == 0 {
            IkTarget::Pose(pose)
        } else {
            IkTarget::Position([pose[0], pose[1]])
        };
        let s = ik::solve(&arm, &bounds, target, None, &options)
            .unwrap()
            .unwrap_or_else(|| panic!("reachable pose {pose:?} for {arm:?} not solved"));
        solved += 1;
        for (v, b) in s.iter().zip(&bounds) {
            assert!(*v >= b[0] && *v <= b[1], "joint limit violated: {s:?}");
        }
        let got = arm.tip_pose(&s);
        assert!(
            (got[0] - pose[0]).abs() < 1e-9 && (got[1] - pose[1]).abs() < 1e-9,
            "{got:?} vs {pose:?}"
        );
        if trial % 2 == 0 {
            assert!(angle_diff(got[2], pose[2]) < 1e-9, "{got:?} vs {pose:?}");
        }
    }
    assert_eq!(solved, 120);
}

#[test]
fn unreachable_targets_are_none() {
    let arm = PlanarArm::new([0.0, 0.0], vec![1.0; 3], 0.0, SelfCollision::Ignore).unwrap();
    let wide = [[-3.0, 3.0]; 3];
    let o = IkOptions::default();
    assert_eq!(
        ik::solve(&arm, &wide, IkTarget::Position([3.5, 0.0]), None, &o),
        Ok(None)
    );
    // reachable in position, but not with the tip pointing back at the base from full reach
    assert_eq!(
        ik::solve(&arm, &wide, IkTarget::Pose([3.0, 0.0, PI]), None, &o),
        Ok(None)
    );
    // reachable without limits, but the limits forbid bending back behind the base
    let tight = [[-0.2, 0.2]; 3];
    assert_eq!(
        ik::solve(&arm, &tight, IkTarget::Position([-2.0, 0.0]), None, &o),
        Ok(None)
    );
}

#[test]
fn sequence_stays_continuous() {
    let arm = PlanarArm::new([0.0, 0.0], vec![1.0; 4], 0.0, SelfCollision::Ignore).unwrap();
    let bounds = vec![[-3.0, 3.0]; 4];
    // the tip follows a circle arc with a fixed orientation
    let targets: Vec<IkTarget> = (0..40)
        .map(|i| {
            let a = 0.02 * i as f64;
            IkTarget::Pose([2.0 + 0.5 * a.cos(), 0.5 * a.sin(), 0.3])
        })
        .collect();
    let start = [0.3, 0.2, -0.1, -0.1];
    let out =
        ik::solve_sequence(&arm, &bounds, &targets, Some(&start), &IkOptions::default()).unwrap();
    let mut out = out
        .into_iter()
        .map(|q| q.expect("every pose on the arc is reachable"));
    let mut prev = out.next().unwrap();
    for q in out {
        let jump: f64 = q
            .iter()
            .zip(&prev)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        assert!(jump < 0.3, "jump of {jump} between consecutive solutions");
        prev = q;
    }
}
