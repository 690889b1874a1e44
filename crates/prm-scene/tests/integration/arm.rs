//! Planar arms: forward kinematics, self-collision, and the sampled motion check against the
//! dense checker at a tenth of the resolution.
//!
//! The sampled check looks at configurations at most `resolution` apart, so it can miss a
//! collision that only happens between two samples: a link grazing an obstacle for less
//! than one step. The dense check (ten times finer) sees more of those. Both directions of
//! disagreement are such near-grazing cases, and they must stay rare.

use crate::common::{random_config, scene};
use prm_scene::dense::DenseMotionChecker;
use prm_scene::prm_core::{LocalPlanner, ValidityChecker};
use prm_scene::{ArmEdgeCheck, Collision, Robot, Scene};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

#[test]
fn forward_kinematics_known_values() {
    let s = scene("arm7.toml");
    let Robot::PlanarArm(arm) = s.robot() else {
        panic!("arm7 has an arm")
    };
    let tip = arm.tip(&[FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(tip[0].abs() < 1e-12 && (tip[1] - 7.0).abs() < 1e-12);
    // a square: four quarter turns bring joint 4 back to the base
    let j = arm.joint_positions(&[0.0, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, 0.0, 0.0, 0.0]);
    assert!(j[4][0].abs() < 1e-12 && j[4][1].abs() < 1e-12, "{j:?}");
    // relative angles: link i points at q0 + ... + qi
    let q = [0.3, -0.2, 0.5, 0.1, -0.4, 0.2, 0.0];
    let j = arm.joint_positions(&q);
    let mut theta = 0.0;
    for i in 0..7 {
        theta += q[i];
        let d = [j[i + 1][0] - j[i][0], j[i + 1][1] - j[i][1]];
        assert!((d[0] - theta.cos()).abs() < 1e-12 && (d[1] - theta.sin()).abs() < 1e-12);
    }
    let pose = arm.tip_pose(&q);
    assert!((pose[2] - 0.5).abs() < 1e-12);
}

#[test]
fn self_collision_is_reported() {
    let text = r#"
[robot]
kind = "planar-arm"
links = [1.0, 1.0, 1.0]
link_radius = 0.0
self_collision = true
bounds = [[-3.2, 3.2], [-3.2, 3.2], [-3.2, 3.2]]
"#;
    let s = Scene::from_toml_str(text, "sc.toml").unwrap();
    let c = s.checker();
    assert!(c.is_valid(&[0.0, 0.0, 0.0]));
    // link 2 folds back across link 0
    let folded = [0.0, 2.5, 2.5];
    assert_eq!(
        c.first_collision(&folded),
        Some(Collision::SelfCollision {
            link_a: 0,
            link_b: 2
        })
    );
    assert_eq!(
        c.first_collision(&folded).unwrap().to_string(),
        "links 1 and 3 of the arm (self-collision)"
    );
    let dense = DenseMotionChecker::tenth_of_resolution(&s);
    assert!(!dense.is_valid(&folded));
    // without self-collision the same configuration is free
    let s = Scene::from_toml_str(&text.replace("self_collision = true", ""), "nosc.toml").unwrap();
    assert!(s.checker().is_valid(&folded));
    assert!(s.checker().is_valid(&[0.0, PI, 0.0]));
}

#[test]
fn sampled_arm_check_agrees_with_dense_except_grazing() {
    let s = scene("arm7.toml");
    let checker = s.checker().with_edge_check(ArmEdgeCheck::Sampled);
    let dense = DenseMotionChecker::tenth_of_resolution(&s);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut agree, mut missed, mut extra, mut invalid) = (0, 0, 0, 0);
    let mut tested = 0;
    while tested < 100 {
        let a = random_config(&s, &mut rng);
        if !checker.is_valid(&a) {
            continue;
        }
        let b: Vec<f64> = a
            .iter()
            .zip(s.bounds())
            .map(|(x, bd)| (x + rng.random_range(-0.8..0.8)).clamp(bd[0], bd[1]))
            .collect();
        if !checker.is_valid(&b) {
            continue;
        }
        tested += 1;
        let sampled = checker.check_motion(&a, &b).is_valid();
        let fine = dense.check_motion(&a, &b).is_valid();
        match (sampled, fine) {
            (x, y) if x == y => agree += 1,
            (true, false) => missed += 1,
            _ => extra += 1,
        }
        if !fine {
            invalid += 1;
        }
        // the forward scan agrees with the bisection order
        assert_eq!(checker.check_motion_prefix(&a, &b).is_valid(), sampled);
    }
    assert!(
        invalid >= 10,
        "too few colliding segments to compare: {invalid}"
    );
    assert!(
        missed + extra <= tested / 20,
        "agree {agree}, sampled missed {missed}, sampled-only {extra}"
    );
}

#[test]
fn arm_prefix_is_valid() {
    let s = scene("arm7.toml");
    let checker = s.checker();
    let query = s.query().unwrap();
    match checker.check_motion_prefix(&query.start, &query.goal) {
        prm_scene::prm_core::MotionCheck::Invalid { last_valid } => {
            assert!(last_valid > 0.0 && last_valid < 1.0);
            let mid: Vec<f64> = query
                .start
                .iter()
                .zip(&query.goal)
                .map(|(x, y)| x + last_valid * (y - x))
                .collect();
            assert!(checker.check_motion(&query.start, &mid).is_valid());
        }
        other => panic!("the straight line should collide: {other:?}"),
    }
}
