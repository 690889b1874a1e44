//! Shared generators for the benches: a 2-D wall-with-gap scene with an analytic checker.
#![allow(dead_code)]

use prm_core::*;

/// Free unless inside the wall `4.5 < x < 5.5` outside the gap `4 < y < 6`.
pub fn wall_with_gap(q: &[f64]) -> bool {
    !(q[0] > 4.5 && q[0] < 5.5 && !(q[1] > 4.0 && q[1] < 6.0))
}

/// Exact straight-line check against the wall (two open boxes).
pub struct WallExact;

fn hits(a: &[f64], b: &[f64], lo: [f64; 2], hi: [f64; 2]) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..2 {
        let d = b[k] - a[k];
        if d.abs() < 1e-300 {
            if a[k] <= lo[k] || a[k] >= hi[k] {
                return false;
            }
        } else {
            let (mut l, mut h) = ((lo[k] - a[k]) / d, (hi[k] - a[k]) / d);
            if l > h {
                std::mem::swap(&mut l, &mut h);
            }
            t0 = t0.max(l);
            t1 = t1.min(h);
            if t0 >= t1 {
                return false;
            }
        }
    }
    true
}

impl LocalPlanner for WallExact {
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        if hits(a, b, [4.5, -1.0], [5.5, 4.0]) || hits(a, b, [4.5, 6.0], [5.5, 11.0]) {
            MotionCheck::Invalid { last_valid: 0.0 }
        } else {
            MotionCheck::Valid
        }
    }
}

pub fn space() -> ConfigSpace {
    ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.05).unwrap()
}

pub fn build(space: &ConfigSpace, local: &dyn LocalPlanner, n: usize) -> Roadmap {
    let ctx = PlanningContext {
        space,
        checker: &wall_with_gap,
        local_planner: local,
        workspace: None,
    };
    Roadmap::build(
        &ctx,
        &RoadmapOptions::default().with_samples(n).with_seed(1),
        &Termination::none(),
        &mut no_progress,
    )
    .unwrap()
}
