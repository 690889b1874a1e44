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
    F: Fn(&[f64]) -> bool + Send + Sync + ?Sized,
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

    /// [`check_motion`](Self::check_motion) that may give up once `deadline` has passed,
    /// returning `None` (the motion is then neither known valid nor invalid), so that one
    /// motion checked at a fine resolution does not hold a run long past its time limit.
    ///
    /// The default checks the whole motion; sampling planners look at the clock every
    /// [`CLOCK_STEPS`] samples.
    fn check_motion_until(
        &self,
        a: &[f64],
        b: &[f64],
        deadline: std::time::Instant,
    ) -> Option<MotionCheck> {
        let _ = deadline;
        Some(self.check_motion(a, b))
    }
}

/// `local`'s check of the motion from `a` to `b`: whole without a deadline, else as
/// [`LocalPlanner::check_motion_until`] (`None` when the deadline interrupted it).
pub fn check_motion_by(
    local: &dyn LocalPlanner,
    a: &[f64],
    b: &[f64],
    deadline: Option<std::time::Instant>,
) -> Option<MotionCheck> {
    match deadline {
        None => Some(local.check_motion(a, b)),
        Some(d) => local.check_motion_until(a, b, d),
    }
}

/// Samples a sampling local planner checks between two looks at the clock in
/// [`LocalPlanner::check_motion_until`] (a look costs about as much as checking one sample
/// of a point robot, a small share of a thousand).
pub const CLOCK_STEPS: usize = 1024;

/// The straight-line local planner checked by sampling at the space's resolution, in
/// bisection order so that collisions are found early (OMPL `DiscreteMotionValidator`).
///
/// The endpoint `b` is checked first, then the midpoints of ever finer halvings, until every
/// sample `a + (i / n)(b - a)`, `n = ceil(|b - a| / resolution)`, has been checked (in
/// `O(log n)` memory, whatever `n`). A motion with a NaN or infinite coordinate at either end
/// is invalid, and nothing is checked.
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

impl<V: ?Sized> std::fmt::Debug for StraightLine<'_, V> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // (the checker is the user's and need not be Debug)
        f.debug_struct("StraightLine")
            .field("space", self.space)
            .finish_non_exhaustive()
    }
}

impl<'a, V: ValidityChecker + ?Sized> StraightLine<'a, V> {
    /// A straight-line planner over `space` using `checker`.
    pub fn new(space: &'a ConfigSpace, checker: &'a V) -> Self {
        Self { space, checker }
    }
}

impl<V: ValidityChecker + ?Sized> StraightLine<'_, V> {
    /// [`LocalPlanner::check_motion`], giving up (`None`) once `deadline` has passed (looked
    /// at every [`CLOCK_STEPS`] samples).
    fn motion(
        &self,
        a: &[f64],
        b: &[f64],
        deadline: Option<std::time::Instant>,
    ) -> Option<MotionCheck> {
        let invalid = MotionCheck::Invalid { last_valid: 0.0 };
        if !finite(a, b) || !self.checker.is_valid(b) {
            return Some(invalid);
        }
        let n = self.space.steps(a, b);
        if n <= 1 {
            return Some(MotionCheck::Valid);
        }
        let mut checked = 0usize;
        let mut q = vec![0.0; a.len()];
        let mut stopped = None;
        bisection(n, |mid| {
            self.space
                .interpolate_into(a, b, mid as f64 / n as f64, &mut q);
            if !self.checker.is_valid(&q) {
                stopped = Some(Some(invalid));
                return false;
            }
            checked += 1;
            if checked.is_multiple_of(CLOCK_STEPS)
                && deadline.is_some_and(|d| std::time::Instant::now() >= d)
            {
                stopped = Some(None);
                return false;
            }
            true
        });
        stopped.unwrap_or(Some(MotionCheck::Valid))
    }
}

/// Whether every coordinate of `a` and `b` is finite: a motion with a NaN or infinite
/// coordinate is invalid without a check, since its step count means nothing (a NaN distance
/// gave one step, so that only `b` was checked and the motion passed; an infinite one gave
/// `usize::MAX` steps, a check without end).
fn finite(a: &[f64], b: &[f64]) -> bool {
    a.iter().chain(b).all(|v| v.is_finite())
}

/// Calls `visit` with the interior samples `1..n` of a motion split into `n` steps, in
/// bisection order, until it returns `false` (then returns `false`; `true` when every sample
/// was visited).
///
/// The order is breadth first over the halvings of `[0, n]`: the midpoint `lo + (hi - lo) / 2`
/// of every interval `[lo, hi]` of one depth (at least 2 steps long), left to right, then the
/// same for the halves at the next depth. A queue of intervals gives that order but holds up
/// to `n / 2` of them (131 MB for the 9.4 M steps of the finest resolution a space accepts, and
/// no end for the `usize::MAX` steps of an infinite distance); here each depth is reached by a
/// depth-first walk from `[0, n]` instead, whose stack holds at most one interval per depth
/// (at most 65), for about twice the interval halvings of the queue (integer work, beside one
/// validity check per sample).
fn bisection(n: usize, mut visit: impl FnMut(usize) -> bool) -> bool {
    if n < 2 {
        return true;
    }
    let mut stack: Vec<(usize, usize, u32)> = Vec::with_capacity(usize::BITS as usize + 1);
    let mut depth = 0u32;
    loop {
        // whether an interval of this depth has a half of at least 2 steps (3 or more long)
        let mut deeper = false;
        stack.clear();
        stack.push((0, n, 0));
        while let Some((lo, hi, d)) = stack.pop() {
            let mid = lo + (hi - lo) / 2;
            if d == depth {
                if !visit(mid) {
                    return false;
                }
                deeper |= hi - lo >= 3;
                continue;
            }
            // right half below the left, so that the left is walked first
            for (l, h) in [(mid, hi), (lo, mid)] {
                if h - l >= 2 {
                    stack.push((l, h, d + 1));
                }
            }
        }
        if !deeper {
            return true;
        }
        depth += 1;
    }
}

impl<V: ValidityChecker + ?Sized> LocalPlanner for StraightLine<'_, V> {
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        self.motion(a, b, None)
            .unwrap_or(MotionCheck::Invalid { last_valid: 0.0 })
    }

    fn check_motion_until(
        &self,
        a: &[f64],
        b: &[f64],
        deadline: std::time::Instant,
    ) -> Option<MotionCheck> {
        self.motion(a, b, Some(deadline))
    }

    fn check_motion_prefix(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        if !finite(a, b) {
            return MotionCheck::Invalid { last_valid: 0.0 };
        }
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
    fn closures_behind_references_to_dyn_are_checkers() {
        fn free<C: ValidityChecker + ?Sized>(c: &C, q: &[f64]) -> bool {
            c.is_valid(q)
        }
        let dynamic: &(dyn Fn(&[f64]) -> bool + Send + Sync) = &|q: &[f64]| q[0] < 0.5;
        assert!(free(dynamic, &[0.2]));
        assert!(!free(dynamic, &[0.7]));
        let space = ConfigSpace::new(vec![[0.0, 1.0]], 0.1).unwrap();
        let local = StraightLine::new(&space, dynamic);
        assert!(!local.check_motion(&[0.1], &[0.9]).is_valid());
        let text = format!("{local:?}");
        assert!(
            text.starts_with("StraightLine { space: ConfigSpace"),
            "{text}"
        );
        let ctx = crate::PlanningContext {
            space: &space,
            checker: &dynamic,
            local_planner: &local,
            workspace: None,
        };
        let text = format!("{ctx:?}");
        assert!(text.contains("workspace: false"), "{text}");
    }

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

    /// The bisection order is the one a queue of intervals gives (the order before the
    /// queue was dropped), every interior sample once.
    #[test]
    fn bisection_is_the_queue_order() {
        let queued = |n: usize| {
            let mut out = Vec::new();
            let mut queue = std::collections::VecDeque::from([(0usize, n)]);
            while let Some((lo, hi)) = queue.pop_front() {
                if hi - lo >= 2 {
                    let mid = lo + (hi - lo) / 2;
                    out.push(mid);
                    queue.push_back((lo, mid));
                    queue.push_back((mid, hi));
                }
            }
            out
        };
        let walked = |n: usize| {
            let mut out = Vec::new();
            assert!(bisection(n, |i| {
                out.push(i);
                true
            }));
            out
        };
        for n in (0..1200).chain([4095, 4096, 4097, 65_537, 1_000_003]) {
            let order = walked(n);
            assert_eq!(order, queued(n), "{n}");
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert!(sorted.iter().copied().eq(1..n.max(1)), "{n}");
        }
        // a visit that says stop ends the walk there
        let mut seen = 0;
        assert!(!bisection(100, |_| {
            seen += 1;
            seen < 7
        }));
        assert_eq!(seen, 7);
        // the first samples of a count that a queue could never hold
        let mut first = Vec::new();
        bisection(usize::MAX, |i| {
            first.push(i);
            first.len() < 3
        });
        assert_eq!(
            first,
            [
                usize::MAX / 2,
                usize::MAX / 4,
                usize::MAX / 2 + usize::MAX / 4 + 1
            ]
        );
    }

    #[test]
    fn a_passed_deadline_interrupts_a_long_motion() {
        // 1e6 samples: the clock is looked at after CLOCK_STEPS of them
        let space = ConfigSpace::new(vec![[0.0, 1.0]], 1e-6).unwrap();
        let count = AtomicUsize::new(0);
        let checker = |_: &[f64]| {
            count.fetch_add(1, Ordering::Relaxed);
            true
        };
        let local = StraightLine::new(&space, &checker);
        let past = std::time::Instant::now();
        assert_eq!(local.check_motion_until(&[0.0], &[1.0], past), None);
        assert_eq!(count.load(Ordering::Relaxed), 1 + CLOCK_STEPS);
        // a far deadline: the whole motion, as check_motion
        let far = past + std::time::Duration::from_secs(3600);
        count.store(0, Ordering::Relaxed);
        assert_eq!(
            local.check_motion_until(&[0.0], &[1.0], far),
            Some(MotionCheck::Valid)
        );
        assert_eq!(count.load(Ordering::Relaxed), 1_000_000);
        // a short motion is checked whole whatever the deadline
        assert_eq!(
            local.check_motion_until(&[0.0], &[0.0005], past),
            Some(MotionCheck::Valid)
        );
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
