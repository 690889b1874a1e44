//! Validity checking in three roles (OMPL): the space, the [`ValidityChecker`] for single
//! configurations, and the [`LocalPlanner`] for motions between two configurations.

use crate::space::ConfigSpace;

/// Decides whether a single configuration is collision-free (OMPL `StateValidityChecker`).
///
/// Implementations must be thread-safe: one checker serves all rayon workers.
pub trait ValidityChecker: Send + Sync {
    /// Whether `q` is in `Q_free`. The caller guarantees `q` has the space's dimension.
    fn is_valid(&self, q: &[f64]) -> bool;

    /// A lower bound on the workspace distance from the robot at `q` to the nearest obstacle,
    /// when the checker can compute one (`None` otherwise; 0 or negative when in collision).
    fn clearance(&self, q: &[f64]) -> Option<f64> {
        let _ = q;
        None
    }
}

impl<F> ValidityChecker for F
where
    F: Fn(&[f64]) -> bool + Send + Sync,
{
    fn is_valid(&self, q: &[f64]) -> bool {
        self(q)
    }
}

/// Result of checking a straight motion from `a` to `b` (OMPL `checkMotion` with `lastValid`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MotionCheck {
    /// The whole motion is collision-free.
    Valid,
    /// The motion collides. `last_valid` is a fraction `t` in `[0, 1)` such that the motion from
    /// `a` to `a + t (b - a)` is known to be valid (0 when nothing beyond `a` is known).
    Invalid {
        /// Fraction of the motion known to be valid from its start.
        last_valid: f64,
    },
}

impl MotionCheck {
    /// Whether the motion is valid.
    pub fn is_valid(&self) -> bool {
        matches!(self, MotionCheck::Valid)
    }
}

/// Checks straight-line motions between configurations (OMPL `MotionValidator`).
pub trait LocalPlanner: Send + Sync {
    /// Checks the motion from `a` to `b`. Both endpoints are assumed valid already, but
    /// implementations may check `b` first since that is cheap and often fails.
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck;

    /// Checks the motion from `a` to `b`, reporting in `Invalid { last_valid }` the largest
    /// known-valid prefix (needed when a planner keeps the valid part of a motion).
    ///
    /// The default calls [`check_motion`](Self::check_motion); sampling planners override it
    /// with a forward scan.
    fn check_motion_prefix(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        self.check_motion(a, b)
    }
}

/// The straight-line local planner checked by sampling at the space's resolution, in
/// bisection order so that collisions are found early (OMPL `DiscreteMotionValidator`).
///
/// The endpoint `b` is checked first, then the midpoints of ever finer halvings, until every
/// sample `a + (i / n)(b - a)`, `n = ceil(|b - a| / resolution)`, has been checked.
///
/// # Examples
/// ```
/// use prm_core::{ConfigSpace, LocalPlanner, StraightLine};
/// let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.01).unwrap();
/// // a wall at x = 5 for y < 8
/// let checker = |q: &[f64]| !(q[0] > 4.9 && q[0] < 5.1 && q[1] < 8.0);
/// let local = StraightLine::new(&space, &checker);
/// assert!(!local.check_motion(&[1.0, 1.0], &[9.0, 1.0]).is_valid());
/// assert!(local.check_motion(&[1.0, 9.0], &[9.0, 9.0]).is_valid());
/// ```
#[derive(Clone, Copy)]
pub struct StraightLine<'a, V: ?Sized> {
    space: &'a ConfigSpace,
    checker: &'a V,
}

impl<'a, V: ValidityChecker + ?Sized> StraightLine<'a, V> {
    /// A straight-line planner over `space` using `checker`.
    pub fn new(space: &'a ConfigSpace, checker: &'a V) -> Self {
        Self { space, checker }
    }
}

impl<V: ValidityChecker + ?Sized> LocalPlanner for StraightLine<'_, V> {
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        let invalid = MotionCheck::Invalid { last_valid: 0.0 };
        if !self.checker.is_valid(b) {
            return invalid;
        }
        let n = self.space.steps(a, b);
        if n <= 1 {
            return MotionCheck::Valid;
        }
        let mut q = vec![0.0; a.len()];
        // Bisection order over the interior samples 1..n-1: check the midpoint of every
        // interval in a queue of (lo, hi) index pairs.
        let mut queue = std::collections::VecDeque::with_capacity(64);
        queue.push_back((0usize, n));
        while let Some((lo, hi)) = queue.pop_front() {
            if hi - lo < 2 {
                continue;
            }
            let mid = lo + (hi - lo) / 2;
            self.space
                .interpolate_into(a, b, mid as f64 / n as f64, &mut q);
            if !self.checker.is_valid(&q) {
                return invalid;
            }
            queue.push_back((lo, mid));
            queue.push_back((mid, hi));
        }
        MotionCheck::Valid
    }

    fn check_motion_prefix(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        let n = self.space.steps(a, b);
        let mut q = vec![0.0; a.len()];
        for i in 1..=n {
            let t = i as f64 / n as f64;
            self.space.interpolate_into(a, b, t, &mut q);
            if !self.checker.is_valid(&q) {
                return MotionCheck::Invalid {
                    last_valid: (i - 1) as f64 / n as f64,
                };
            }
        }
        MotionCheck::Valid
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn bisection_checks_every_sample_once() {
        let space = ConfigSpace::new(vec![[0.0, 1.0]], 0.1).unwrap();
        let count = AtomicUsize::new(0);
        let checker = |_: &[f64]| {
            count.fetch_add(1, Ordering::Relaxed);
            true
        };
        let local = StraightLine::new(&space, &checker);
        assert!(local.check_motion(&[0.0], &[1.0]).is_valid());
        // endpoint + 9 interior samples
        assert_eq!(count.load(Ordering::Relaxed), 10);
    }

    #[test]
    fn prefix_reports_last_valid() {
        let space = ConfigSpace::new(vec![[0.0, 1.0]], 0.1).unwrap();
        let checker = |q: &[f64]| q[0] < 0.55;
        let local = StraightLine::new(&space, &checker);
        match local.check_motion_prefix(&[0.0], &[1.0]) {
            MotionCheck::Invalid { last_valid } => assert!((last_valid - 0.5).abs() < 1e-12),
            MotionCheck::Valid => panic!("motion should collide"),
        }
    }
}
