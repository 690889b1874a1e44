//! Forward kinematics of the planar arm.
//!
//! With relative joint angles `q`, link `i` has absolute angle `θᵢ = q₀ + … + qᵢ`, and
//! joint `i + 1` sits at `pᵢ₊₁ = pᵢ + lᵢ (cos θᵢ, sin θᵢ)`, `p₀` being the base.

use super::PlanarArm;

impl PlanarArm {
    /// Calls `f(i, pᵢ)` for every joint position, `i = 0` (the base) to `i = links` (the tip),
    /// without allocating. Coordinates of `q` beyond its length are read as 0.
    #[inline]
    pub fn for_each_joint(&self, q: &[f64], mut f: impl FnMut(usize, [f64; 2])) {
        let mut p = self.base;
        let mut theta = 0.0;
        f(0, p);
        for (i, &l) in self.links.iter().enumerate() {
            theta += q.get(i).copied().unwrap_or(0.0);
            // the kernel's own (see `trig.rs`), so that every part of the crate places the
            // arm at the same points
            let (s, c) = crate::trig::sin_cos(theta);
            p = [p[0] + l * c, p[1] + l * s];
            f(i + 1, p);
        }
    }

    /// All joint positions at `q`: the base first, the tip last (`links + 1` points).
    ///
    /// # Examples
    /// ```
    /// use prm_scene::robot::{PlanarArm, SelfCollision};
    /// let arm = PlanarArm::new([0.0, 0.0], vec![1.0, 1.0], 0.0, SelfCollision::Ignore).unwrap();
    /// let joints = arm.joint_positions(&[0.0, std::f64::consts::FRAC_PI_2]);
    /// assert!((joints[2][0] - 1.0).abs() < 1e-12 && (joints[2][1] - 1.0).abs() < 1e-12);
    /// ```
    pub fn joint_positions(&self, q: &[f64]) -> Vec<[f64; 2]> {
        let mut out = Vec::with_capacity(self.links.len() + 1);
        self.for_each_joint(q, |_, p| out.push(p));
        out
    }

    /// The tip position at `q`.
    pub fn tip(&self, q: &[f64]) -> [f64; 2] {
        let mut tip = self.base;
        self.for_each_joint(q, |_, p| tip = p);
        tip
    }

    /// The tip pose `(x, y, θ)` at `q`, `θ` being the absolute angle of the last link
    /// (the plain sum of the joint angles, not wrapped).
    pub fn tip_pose(&self, q: &[f64]) -> [f64; 3] {
        let [x, y] = self.tip(q);
        let theta = q.iter().take(self.links.len()).sum();
        [x, y, theta]
    }
}

#[cfg(test)]
mod tests {
    use super::super::SelfCollision;
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    #[test]
    fn known_values() {
        let arm =
            PlanarArm::new([0.0, 0.0], vec![1.0, 1.0, 1.0], 0.0, SelfCollision::Ignore).unwrap();
        assert!(close(arm.tip(&[0.0, 0.0, 0.0]), [3.0, 0.0]));
        assert!(close(arm.tip(&[FRAC_PI_2, 0.0, 0.0]), [0.0, 3.0]));
        // elbow up by 90 degrees, then back down by 90 degrees
        let j = arm.joint_positions(&[0.0, FRAC_PI_2, -FRAC_PI_2]);
        assert!(close(j[1], [1.0, 0.0]) && close(j[2], [1.0, 1.0]) && close(j[3], [2.0, 1.0]));
        // folded back on itself
        assert!(close(arm.tip(&[0.0, PI, 0.0]), [-1.0, 0.0]));
        let pose = arm.tip_pose(&[0.1, 0.2, 0.3]);
        assert!((pose[2] - 0.6).abs() < 1e-12);
        let shifted = PlanarArm::new([2.0, -1.0], vec![2.0], 0.0, SelfCollision::Ignore).unwrap();
        assert!(close(shifted.tip(&[PI]), [0.0, -1.0]));
    }
}
