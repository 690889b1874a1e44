//! Inverse kinematics of the planar arm: the closed form for two links (both elbow
//! branches) and a damped-least-squares solver for any number of links with joint limits,
//! seeded restarts and nearest-to-previous selection.
//!
//! "Cannot answer" is separate from "answered no" (DESIGN §7): malformed input (wrong bounds
//! count, non-finite target, bad options) is `Err(IkError)`; a target no attempt reaches
//! within the tolerance is `Ok(None)`.

use super::PlanarArm;
use std::f64::consts::{PI, TAU};
use thiserror::Error;

/// What the tip must reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkTarget {
    /// The tip position `(x, y)`; the orientation is free.
    Position([f64; 2]),
    /// The tip position and the absolute angle `θ` of the last link (compared modulo 2π).
    Pose([f64; 3]),
}

impl IkTarget {
    fn values(&self) -> &[f64] {
        match self {
            IkTarget::Position(p) => p,
            IkTarget::Pose(p) => p,
        }
    }
}

/// Settings of the numeric solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Largest accepted residual: position error norm, plus the wrapped angle error for
    /// [`IkTarget::Pose`] (same units, radians counted as lengths).
    pub tolerance: f64,
    /// Damped-least-squares iterations per attempt.
    pub max_iterations: usize,
    /// Attempts from pseudo-random seeds within the joint limits, after the attempt from the
    /// previous solution (or the middle of the limits).
    pub restarts: usize,
    /// Seed of the restart configurations.
    pub seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-11,
            max_iterations: 200,
            restarts: 24,
            seed: 0,
        }
    }
}

impl IkOptions {
    /// The default options with another restart seed.
    pub fn with_seed(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }
}

/// Inverse kinematics input that cannot be used.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum IkError {
    /// The joint limits do not have one entry per link.
    #[error("the arm has {links} links but {bounds} joint limits were given")]
    BoundsCount {
        /// Links of the arm.
        links: usize,
        /// Limits given.
        bounds: usize,
    },
    /// A joint limit is inverted or not finite.
    #[error("joint {} has limits [{min}, {max}], which are not a finite interval", joint + 1)]
    BadBounds {
        /// The joint (0-based; messages number joints from 1).
        joint: usize,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// The closed form needs exactly two links.
    #[error("the closed-form solution needs 2 links, but the arm has {0}")]
    NotTwoLinks(usize),
    /// The target or the previous configuration has a non-finite value, or the previous
    /// configuration has the wrong length.
    #[error("the target or previous configuration is malformed (wrong length or not finite)")]
    Malformed,
    /// The tolerance is not positive or no iteration is allowed.
    #[error("tolerance must be positive and max_iterations at least 1")]
    BadOptions,
}

/// Wraps an angle into `(-π, π]`.
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI { w - TAU } else { w }
}

/// Both closed-form solutions of a two-link arm reaching `target`, ignoring joint limits:
/// `[elbow with q₁ >= 0, elbow with q₁ <= 0]` (equal when the arm is stretched or folded),
/// or `None` when the target is out of reach.
///
/// # Errors
/// [`IkError::NotTwoLinks`], or [`IkError::Malformed`] for a non-finite target.
///
/// # Examples
/// ```
/// use prm_scene::robot::{PlanarArm, SelfCollision, ik};
/// let arm = PlanarArm::new([0.0, 0.0], vec![1.0, 1.0], 0.0, SelfCollision::Ignore).unwrap();
/// let [up, down] = ik::two_link(&arm, [1.0, 1.0]).unwrap().unwrap();
/// for q in [up, down] {
///     let tip = arm.tip(&q);
///     assert!((tip[0] - 1.0).abs() < 1e-12 && (tip[1] - 1.0).abs() < 1e-12);
/// }
/// assert!(ik::two_link(&arm, [3.0, 0.0]).unwrap().is_none());
/// ```
pub fn two_link(arm: &PlanarArm, target: [f64; 2]) -> Result<Option<[[f64; 2]; 2]>, IkError> {
    if arm.link_count() != 2 {
        return Err(IkError::NotTwoLinks(arm.link_count()));
    }
    if !target.iter().all(|v| v.is_finite()) {
        return Err(IkError::Malformed);
    }
    let (l1, l2) = (arm.links()[0], arm.links()[1]);
    let base = arm.base();
    let (dx, dy) = (target[0] - base[0], target[1] - base[1]);
    let d2 = dx * dx + dy * dy;
    let denom = 2.0 * l1 * l2;
    if denom == 0.0 {
        // a zero-length link: reachable only on the circle of the other one
        let r = l1 + l2;
        if (d2.sqrt() - r).abs() > 1e-12 * r.max(1.0) {
            return Ok(None);
        }
        let q0 = if r == 0.0 { 0.0 } else { dy.atan2(dx) };
        return Ok(Some([[q0, 0.0], [q0, 0.0]]));
    }
    // the triangle base-elbow-tip with sides l1, l2 and d, in products of differences that
    // keep their precision where the arm is nearly stretched or folded (the textbook's
    // acos of the law of cosines loses half the digits there: a target 1e-8 from the base of
    // a folded arm came out 1e-8 off)
    let d = d2.sqrt();
    let (sum, diff) = (l1 + l2, (l1 - l2).abs());
    let outer = (sum - d) * (sum + d);
    let inner = (d - diff) * (d + diff);
    let slack = 2e-12 * l1 * l2;
    if outer < -slack || inner < -slack {
        return Ok(None);
    }
    let (outer, inner) = (outer.max(0.0), inner.max(0.0));
    // elbow angle: tan(q1 / 2) = sqrt(outer / inner)
    let q1 = 2.0 * outer.sqrt().atan2(inner.sqrt());
    // angle at the base between the target direction and the first link
    let beta = (outer * inner).sqrt().atan2(d2 + (l1 - l2) * (l1 + l2));
    let phi = dy.atan2(dx);
    Ok(Some([[wrap(phi - beta), q1], [wrap(phi + beta), -q1]]))
}

/// A small deterministic generator for restart seeds (splitmix64), so this module needs no
/// random-number dependency.
struct SplitMix(u64);

impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Residual `target - f(q)` (angle wrapped) into `e`, returning its norm.
fn residual(arm: &PlanarArm, q: &[f64], target: &IkTarget, e: &mut [f64; 3]) -> f64 {
    let [x, y, theta] = arm.tip_pose(q);
    match target {
        IkTarget::Position(p) => {
            *e = [p[0] - x, p[1] - y, 0.0];
        }
        IkTarget::Pose(p) => {
            *e = [p[0] - x, p[1] - y, wrap(p[2] - theta)];
        }
    }
    (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt()
}

/// Solves the `m x m` system `a x = b` (m = 2 or 3) by Cramer's rule; `None` if singular.
fn solve_small(a: &[[f64; 3]; 3], b: &[f64; 3], m: usize) -> Option<[f64; 3]> {
    if m == 2 {
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if det.abs() < 1e-300 {
            return None;
        }
        return Some([
            (b[0] * a[1][1] - a[0][1] * b[1]) / det,
            (a[0][0] * b[1] - b[0] * a[1][0]) / det,
            0.0,
        ]);
    }
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let det = det3(a);
    if det.abs() < 1e-300 {
        return None;
    }
    let mut x = [0.0; 3];
    for (col, xc) in x.iter_mut().enumerate() {
        let mut m = *a;
        for row in 0..3 {
            m[row][col] = b[row];
        }
        *xc = det3(&m) / det;
    }
    Some(x)
}

/// One damped-least-squares descent from `q` (modified in place); returns the final
/// residual norm.
fn descend(
    arm: &PlanarArm,
    bounds: &[[f64; 2]],
    target: &IkTarget,
    q: &mut [f64],
    options: &IkOptions,
) -> f64 {
    let n = q.len();
    let m = match target {
        IkTarget::Position(_) => 2,
        IkTarget::Pose(_) => 3,
    };
    let mut e = [0.0; 3];
    let mut err = residual(arm, q, target, &mut e);
    let mut joints = vec![[0.0; 2]; n + 1];
    let mut jac = vec![[0.0; 3]; n];
    let mut trial = q.to_vec();
    let mut lambda = 1e-2;
    for _ in 0..options.max_iterations {
        if err <= options.tolerance {
            break;
        }
        arm.for_each_joint(q, |i, p| joints[i] = p);
        let tip = joints[n];
        for j in 0..n {
            jac[j] = [-(tip[1] - joints[j][1]), tip[0] - joints[j][0], 1.0];
        }
        // (J Jᵀ + λ² I) y = e, Δq = Jᵀ y
        let mut a = [[0.0; 3]; 3];
        for r in 0..m {
            for c in 0..m {
                a[r][c] = jac.iter().map(|col| col[r] * col[c]).sum();
            }
            a[r][r] += lambda * lambda;
        }
        let Some(y) = solve_small(&a, &e, m) else {
            break;
        };
        let mut step2 = 0.0;
        for j in 0..n {
            let d: f64 = (0..m).map(|r| jac[j][r] * y[r]).sum();
            trial[j] = d;
            step2 += d * d;
        }
        // limit the step to half a radian (norm) to stay in the linear regime
        let scale = if step2 > 0.25 {
            0.5 / step2.sqrt()
        } else {
            1.0
        };
        for j in 0..n {
            trial[j] = (q[j] + scale * trial[j]).clamp(bounds[j][0], bounds[j][1]);
        }
        let mut e_trial = [0.0; 3];
        let err_trial = residual(arm, &trial, target, &mut e_trial);
        if err_trial < err {
            q.copy_from_slice(&trial);
            e = e_trial;
            err = err_trial;
            lambda = (lambda * 0.3).max(1e-9);
        } else {
            lambda *= 4.0;
            if lambda > 1e6 {
                break;
            }
        }
    }
    err
}

/// Numeric inverse kinematics for any number of links within joint limits.
///
/// The first attempt starts from `previous` (clamped into the limits) when given, else from
/// the middle of the limits; then [`IkOptions::restarts`] attempts start from pseudo-random
/// configurations (with `previous`, the first quarter of them near it, ever farther). Among the attempts that reach the target within the tolerance, the one
/// nearest to `previous` (configuration-space 2-norm) is returned, which keeps a sequence of
/// targets continuous; without `previous`, the first found.
///
/// # Returns
/// `Ok(Some(q))` with `q` inside `bounds`, or `Ok(None)` when no attempt reaches the target
/// (out of reach, or not reachable within the limits).
///
/// # Errors
/// [`IkError`] for malformed input.
///
/// # Examples
/// ```
/// use prm_scene::robot::{PlanarArm, SelfCollision, ik::{self, IkOptions, IkTarget}};
/// let arm = PlanarArm::new([0.0, 0.0], vec![1.0; 4], 0.0, SelfCollision::Ignore).unwrap();
/// let bounds = [[-3.0, 3.0]; 4];
/// let q = ik::solve(&arm, &bounds, IkTarget::Pose([2.0, 1.0, 0.5]), None, &IkOptions::default())
///     .unwrap()
///     .expect("reachable");
/// let [x, y, _] = arm.tip_pose(&q);
/// assert!((x - 2.0).abs() < 1e-9 && (y - 1.0).abs() < 1e-9);
/// assert!(ik::solve(&arm, &bounds, IkTarget::Position([5.0, 0.0]), None, &IkOptions::default())
///     .unwrap()
///     .is_none());
/// ```
pub fn solve(
    arm: &PlanarArm,
    bounds: &[[f64; 2]],
    target: IkTarget,
    previous: Option<&[f64]>,
    options: &IkOptions,
) -> Result<Option<Vec<f64>>, IkError> {
    solve_accepting(arm, bounds, target, previous, options, &mut |_| true)
}

/// [`solve`] keeping only the solutions `accept` takes (collision-free ones, say): an
/// attempt whose solution it refuses counts as failed, and the next restart is tried.
/// `Ok(None)` then means that no attempt found an accepted solution, not that none exists.
///
/// # Errors
/// [`IkError`] for malformed input.
///
/// # Examples
/// ```
/// use prm_scene::robot::{PlanarArm, SelfCollision, ik::{self, IkOptions, IkTarget}};
/// let arm = PlanarArm::new([0.0, 0.0], vec![1.0; 3], 0.0, SelfCollision::Ignore).unwrap();
/// let bounds = [[-3.0, 3.0]; 3];
/// // a solution whose first joint turns clockwise
/// let q = ik::solve_accepting(&arm, &bounds, IkTarget::Position([1.5, 1.0]), None,
///     &IkOptions::default(), &mut |q| q[0] < 0.0)
///     .unwrap()
///     .expect("found");
/// assert!(q[0] < 0.0);
/// ```
pub fn solve_accepting(
    arm: &PlanarArm,
    bounds: &[[f64; 2]],
    target: IkTarget,
    previous: Option<&[f64]>,
    options: &IkOptions,
    accept: &mut dyn FnMut(&[f64]) -> bool,
) -> Result<Option<Vec<f64>>, IkError> {
    let n = arm.link_count();
    if bounds.len() != n {
        return Err(IkError::BoundsCount {
            links: n,
            bounds: bounds.len(),
        });
    }
    for (joint, b) in bounds.iter().enumerate() {
        if !(b[0].is_finite() && b[1].is_finite() && b[0] <= b[1]) {
            return Err(IkError::BadBounds {
                joint,
                min: b[0],
                max: b[1],
            });
        }
    }
    if !target.values().iter().all(|v| v.is_finite())
        || previous.is_some_and(|p| p.len() != n || !p.iter().all(|v| v.is_finite()))
    {
        return Err(IkError::Malformed);
    }
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) || options.max_iterations == 0 {
        return Err(IkError::BadOptions);
    }
    // quick reject: farther than the reach
    let p = match target {
        IkTarget::Position(p) => p,
        IkTarget::Pose([x, y, _]) => [x, y],
    };
    let base = arm.base();
    if (p[0] - base[0]).hypot(p[1] - base[1]) > arm.reach() + options.tolerance {
        return Ok(None);
    }
    let mut rng = SplitMix(options.seed ^ 0x5EED_1C0D_E000_0000);
    let mut best: Option<(f64, Vec<f64>)> = None;
    // with a previous configuration, the first quarter of the restarts start near it, ever
    // farther (a redundant arm reaches a pose along a whole family of postures: the one
    // nearest the previous may be refused, a neighbour of it not), the rest anywhere
    let near_restarts = if previous.is_some() {
        options.restarts / 4
    } else {
        0
    };
    for attempt in 0..=options.restarts {
        let mut q: Vec<f64> = match (attempt, previous) {
            (0, Some(p)) => p
                .iter()
                .zip(bounds)
                .map(|(v, b)| v.clamp(b[0], b[1]))
                .collect(),
            (0, None) => bounds.iter().map(|b| 0.5 * (b[0] + b[1])).collect(),
            (k, Some(p)) if k <= near_restarts => {
                let spread = 0.05 * 1.15f64.powi(k as i32);
                p.iter()
                    .zip(bounds)
                    .map(|(v, b)| {
                        let r = spread.min(b[1] - b[0]);
                        (v + r * (2.0 * rng.next_f64() - 1.0)).clamp(b[0], b[1])
                    })
                    .collect()
            }
            _ => bounds
                .iter()
                .map(|b| b[0] + rng.next_f64() * (b[1] - b[0]))
                .collect(),
        };
        let err = descend(arm, bounds, &target, &mut q, options);
        if err <= options.tolerance && accept(&q) {
            let Some(prev) = previous else {
                return Ok(Some(q));
            };
            let d: f64 = q.iter().zip(prev).map(|(a, b)| (a - b) * (a - b)).sum();
            if best.as_ref().is_none_or(|(bd, _)| d < *bd) {
                best = Some((d, q));
            }
        }
    }
    Ok(best.map(|(_, q)| q))
}

/// Solves a sequence of targets, each attempt seeded by the previous solution (or `start`
/// for the first), so consecutive solutions stay close. An unreachable target gives `None`
/// in its slot and the next one is seeded by the last solution found.
///
/// # Errors
/// [`IkError`] for malformed input.
pub fn solve_sequence(
    arm: &PlanarArm,
    bounds: &[[f64; 2]],
    targets: &[IkTarget],
    start: Option<&[f64]>,
    options: &IkOptions,
) -> Result<Vec<Option<Vec<f64>>>, IkError> {
    let mut previous: Option<Vec<f64>> = start.map(<[f64]>::to_vec);
    let mut out = Vec::with_capacity(targets.len());
    for target in targets {
        let q = solve(arm, bounds, *target, previous.as_deref(), options)?;
        if let Some(q) = &q {
            previous = Some(q.clone());
        }
        out.push(q);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::SelfCollision;
    use super::*;

    #[test]
    fn wraps_angles() {
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-0.5) + 0.5).abs() < 1e-15);
        assert!((wrap(TAU + 0.25) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn two_link_branches_differ() {
        let arm = PlanarArm::new([0.5, -0.5], vec![1.0, 0.7], 0.0, SelfCollision::Ignore).unwrap();
        let [a, b] = two_link(&arm, [1.2, 0.4]).unwrap().unwrap();
        assert!(a[1] > 0.0 && b[1] < 0.0);
        for q in [a, b] {
            let t = arm.tip(&q);
            assert!((t[0] - 1.2).abs() < 1e-12 && (t[1] - 0.4).abs() < 1e-12);
        }
        // inside the inner radius |l1 - l2| = 0.3: unreachable
        assert!(two_link(&arm, [0.6, -0.5]).unwrap().is_none());
        let three = PlanarArm::new([0.0, 0.0], vec![1.0; 3], 0.0, SelfCollision::Ignore).unwrap();
        assert_eq!(two_link(&three, [1.0, 0.0]), Err(IkError::NotTwoLinks(3)));
    }

    #[test]
    fn two_link_keeps_its_precision_nearly_stretched_and_folded() {
        // targets a hair inside the outer and inner circles, and near the base of a folded
        // arm of equal links, reached to rounding (the law of cosines' acos missed by 1e-8)
        for links in [[1.0, 1.0], [2.0, 0.5], [0.3, 1.7]] {
            let arm =
                PlanarArm::new([0.2, -0.1], links.to_vec(), 0.0, SelfCollision::Ignore).unwrap();
            let (outer, inner) = (links[0] + links[1], (links[0] - links[1]).abs());
            for (i, r) in [outer, outer - 1e-9, inner + 1e-9, inner + 1e-7, inner]
                .into_iter()
                .enumerate()
            {
                let a = 0.7 + i as f64;
                let target = [0.2 + r * a.cos(), -0.1 + r * a.sin()];
                let [up, down] = two_link(&arm, target).unwrap().expect("reachable");
                for q in [up, down] {
                    let t = arm.tip(&q);
                    let miss = (t[0] - target[0]).hypot(t[1] - target[1]);
                    assert!(miss < 1e-14, "{links:?} r {r}: {q:?} misses by {miss}");
                }
            }
            // just outside either circle (beyond rounding): no solution
            assert!(
                two_link(&arm, [0.2 + outer + 1e-6, -0.1])
                    .unwrap()
                    .is_none()
            );
            if inner > 0.0 {
                assert!(
                    two_link(&arm, [0.2 + inner - 1e-6, -0.1])
                        .unwrap()
                        .is_none()
                );
            }
        }
    }

    #[test]
    fn solve_accepting_skips_refused_postures() {
        let arm = PlanarArm::new([0.0, 0.0], vec![1.0; 4], 0.0, SelfCollision::Ignore).unwrap();
        let bounds = [[-3.0, 3.0]; 4];
        let target = IkTarget::Position([1.0, 1.5]);
        let o = IkOptions::default();
        let plain = solve(&arm, &bounds, target, None, &o).unwrap().unwrap();
        let mut refused = 0;
        let other = solve_accepting(&arm, &bounds, target, None, &o, &mut |q| {
            let ok = (q[0] - plain[0]).abs() > 0.1;
            refused += usize::from(!ok);
            ok
        })
        .unwrap()
        .expect("another posture");
        assert!(refused >= 1 && (other[0] - plain[0]).abs() > 0.1);
        let t = arm.tip(&other);
        assert!((t[0] - 1.0).abs() < 1e-9 && (t[1] - 1.5).abs() < 1e-9);
        // nothing accepted: None, after every attempt
        let mut calls = 0;
        let none = solve_accepting(&arm, &bounds, target, None, &o, &mut |_| {
            calls += 1;
            false
        })
        .unwrap();
        assert!(none.is_none() && calls >= 1 && calls <= o.restarts + 1);
    }

    #[test]
    fn rejects_malformed_input() {
        let arm = PlanarArm::new([0.0, 0.0], vec![1.0; 3], 0.0, SelfCollision::Ignore).unwrap();
        let o = IkOptions::default();
        let b = [[-3.0, 3.0]; 3];
        assert!(matches!(
            solve(&arm, &b[..2], IkTarget::Position([1.0, 0.0]), None, &o),
            Err(IkError::BoundsCount { .. })
        ));
        assert_eq!(
            solve(&arm, &b, IkTarget::Position([f64::NAN, 0.0]), None, &o),
            Err(IkError::Malformed)
        );
        assert_eq!(
            solve(&arm, &b, IkTarget::Position([1.0, 0.0]), Some(&[0.0]), &o),
            Err(IkError::Malformed)
        );
    }
}
