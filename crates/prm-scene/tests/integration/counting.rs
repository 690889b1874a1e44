//! Check counting for benchmarks.

use crate::common::scene;
use prm_scene::prm_core::LocalPlanner;
use prm_scene::{ArmEdgeCheck, CheckCounts, CheckerOptions};

#[test]
fn counts_configurations_and_motions_separately() {
    let s = scene("narrow-passage.toml");
    let checkers = s.checkers();
    let ctx = checkers.context();
    ctx.checker.is_valid(&[1.0, 1.0]);
    ctx.checker.is_valid(&[5.0, 1.0]);
    ctx.local_planner.check_motion(&[1.0, 1.0], &[2.0, 1.0]);
    assert_eq!(
        checkers.checker().checks(),
        CheckCounts {
            configurations: 2,
            motions: 1,
            ..CheckCounts::default()
        }
    );
    checkers.checker().reset_checks();
    assert_eq!(checkers.checker().checks(), CheckCounts::default());

    // a sampled arm motion counts its samples: the endpoint plus every interior sample
    let arm = scene("arm7.toml");
    let checkers = arm
        .checkers_with(&CheckerOptions::with_edge_check(ArmEdgeCheck::Sampled))
        .unwrap();
    let a = [0.0; 7];
    let mut b = [0.0; 7];
    b[6] = 0.1; // 0.1 rad at resolution 0.01: 10 steps
    assert!(checkers.checker().check_motion(&a, &b).is_valid());
    assert_eq!(
        checkers.checker().checks(),
        CheckCounts {
            configurations: 10,
            motions: 1,
            ..CheckCounts::default()
        }
    );

    // a certified arm motion counts its clearance evaluations (here one from each end: the
    // tip link turning 0.1 rad is far from everything)
    let checkers = arm.checkers();
    assert_eq!(checkers.checker().edge_check(), ArmEdgeCheck::Certified);
    assert!(checkers.checker().check_motion(&a, &b).is_valid());
    let counts = checkers.checker().checks();
    assert_eq!((counts.motions, counts.uncertified), (1, 0));
    assert!((1..=2).contains(&counts.clearances), "{counts:?}");
}

#[test]
fn resolution_override() {
    let arm = scene("arm7.toml");
    let checkers = arm
        .checkers_with(&CheckerOptions {
            resolution: Some(0.05),
            edge_check: Some(ArmEdgeCheck::Sampled),
        })
        .unwrap();
    assert_eq!(checkers.space().resolution(), 0.05);
    assert_eq!(
        arm.checkers_with_resolution(0.05)
            .unwrap()
            .space()
            .resolution(),
        0.05
    );
    let mut b = [0.0; 7];
    b[6] = 0.1;
    assert!(checkers.checker().check_motion(&[0.0; 7], &b).is_valid());
    assert_eq!(checkers.checker().checks().configurations, 2);
    assert!(arm.checkers_with_resolution(0.0).is_err());
}
