//! Generators shared by the benches.
#![allow(dead_code)]

use prm_trajectory::{JointTrajectory, Limits, Synchronization};

/// Seven joints' start, goal and limits (deterministic, varied).
pub fn seven_joints() -> (Vec<f64>, Vec<f64>, Vec<Limits>) {
    let start: Vec<f64> = (0..7).map(|j| (j as f64 * 0.7).sin()).collect();
    let goal: Vec<f64> = (0..7).map(|j| 1.5 * (j as f64 * 1.3 + 0.5).cos()).collect();
    let limits = (0..7)
        .map(|j| Limits::new(1.0 + 0.2 * j as f64, 2.0 + 0.5 * j as f64))
        .collect();
    (start, goal, limits)
}

/// A synchronised 7-joint minimum-time trajectory.
pub fn seven_joint_trajectory() -> JointTrajectory {
    let (s, g, l) = seven_joints();
    JointTrajectory::minimum_time(&s, &g, &l, Synchronization::Phase).expect("valid input")
}

/// A deterministic 7-joint zig-zag path of `n` waypoints.
pub fn path(n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| {
            (0..7)
                .map(|j| ((i * (j + 1)) as f64 * 0.37).sin() * 0.5 + i as f64 * 0.01)
                .collect()
        })
        .collect()
}
