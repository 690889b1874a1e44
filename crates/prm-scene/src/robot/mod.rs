//! Robot models: what moves, its degrees of freedom, its forward kinematics, its workspace
//! reference points and its collision geometry at a configuration.
//!
//! [`Robot`] is an enum so that new kinds (a spatial serial arm read from URDF, with meshes
//! and self-collision pairs) are new variants: every consumer already goes through
//! [`Robot::dof`], [`Robot::workspace_dim`], [`Robot::geometry`] and the [`Workspace`] map.

pub mod ik;
pub mod kinematics;

use prm_core::Workspace;

/// The largest number of links a planar arm may have (checks use fixed-size stack buffers,
/// so a configuration check never allocates).
pub const MAX_LINKS: usize = 64;

/// Whether an arm's links are tested against each other.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SelfCollision {
    /// Links may overlap each other (only obstacles count).
    #[default]
    Ignore,
    /// Non-adjacent links must not intersect (adjacent links share a joint and always touch;
    /// so do links joined only by links shorter than the link diameter, which are not tested
    /// either, see [`PlanarArm::checks_pair`]).
    Check,
}

/// A free-flying point, disc (2-D) or ball (3-D) robot whose configuration is its position.
#[derive(Clone, Debug, PartialEq)]
pub struct PointRobot {
    dim: usize,
    radius: f64,
}

impl PointRobot {
    /// A point robot in `dim` dimensions (2 or 3) with the given radius (0 for a point).
    ///
    /// Returns `None` when `dim` is not 2 or 3 or the radius is negative or not finite.
    pub fn new(dim: usize, radius: f64) -> Option<Self> {
        if !(dim == 2 || dim == 3) || !(radius.is_finite() && radius >= 0.0) {
            return None;
        }
        Some(Self { dim, radius })
    }

    /// Workspace dimension (2 or 3), also the number of degrees of freedom.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Radius of the disc or ball (0 for a point).
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

/// A planar serial arm with revolute joints: link `i` starts at joint `i` and has absolute
/// angle `q[0] + … + q[i]` (relative joint angles), link 0 starting at the fixed `base`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarArm {
    base: [f64; 2],
    links: Vec<f64>,
    link_radius: f64,
    self_collision: SelfCollision,
}

impl PlanarArm {
    /// An arm with the given base point, link lengths (at least one, at most [`MAX_LINKS`],
    /// each finite and `>= 0`), link radius (`>= 0`: links are capsules) and self-collision
    /// choice. Returns `None` when a value is out of range.
    pub fn new(
        base: [f64; 2],
        links: Vec<f64>,
        link_radius: f64,
        self_collision: SelfCollision,
    ) -> Option<Self> {
        let ok = base.iter().all(|v| v.is_finite())
            && !links.is_empty()
            && links.len() <= MAX_LINKS
            && links.iter().all(|l| l.is_finite() && *l >= 0.0)
            && link_radius.is_finite()
            && link_radius >= 0.0;
        ok.then_some(Self {
            base,
            links,
            link_radius,
            self_collision,
        })
    }

    /// The fixed base point (joint 0).
    pub fn base(&self) -> [f64; 2] {
        self.base
    }

    /// Link lengths, from the base outwards.
    pub fn links(&self) -> &[f64] {
        &self.links
    }

    /// Radius of the capsule around every link (0 for line segments).
    pub fn link_radius(&self) -> f64 {
        self.link_radius
    }

    /// Whether non-adjacent links are checked against each other.
    pub fn self_collision(&self) -> SelfCollision {
        self.self_collision
    }

    /// Whether links `i < j` (numbered from 0) are tested against each other under
    /// [`SelfCollision::Check`]: they are not adjacent (`j >= i + 2`), and the links between
    /// them are together longer than the link diameter `2 r`. Links joined by shorter ones
    /// (a zero-length link, say) touch in every configuration, as adjacent links do, and
    /// testing them would leave no free configuration; like an allowed-collision matrix's
    /// "always in contact" pairs, they are not tested.
    ///
    /// ```
    /// use prm_scene::{PlanarArm, SelfCollision};
    /// let arm = PlanarArm::new([0.0, 0.0], vec![1.0, 0.0, 1.0, 1.0], 0.05, SelfCollision::Check)
    ///     .unwrap();
    /// assert!(!arm.checks_pair(0, 2)); // joined through a link of length 0
    /// assert!(arm.checks_pair(0, 3)); // and one of length 1
    /// assert!(!arm.checks_pair(1, 2)); // adjacent
    /// ```
    pub fn checks_pair(&self, i: usize, j: usize) -> bool {
        i + 2 <= j
            && j < self.links.len()
            && self.links[i + 1..j].iter().sum::<f64>() > 2.0 * self.link_radius
    }

    /// Number of links, also the number of joints and degrees of freedom.
    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// The sum of the link lengths (the largest distance the tip can be from the base).
    pub fn reach(&self) -> f64 {
        self.links.iter().sum()
    }
}

/// A robot model.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Robot {
    /// A point, disc or ball translating freely.
    Point(PointRobot),
    /// A planar serial arm with revolute joints.
    PlanarArm(PlanarArm),
}

/// The collision geometry of a robot at one configuration, for drawing and inspection.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum RobotGeometry {
    /// A point robot at `position` (2 or 3 coordinates) with `radius`.
    Point {
        /// Centre of the robot.
        position: Vec<f64>,
        /// Radius (0 for a point).
        radius: f64,
    },
    /// A planar arm: `joints[0]` is the base, `joints[i + 1]` the end of link `i` (the last is
    /// the tip); every link is a capsule of `link_radius` around its segment.
    PlanarArm {
        /// Joint positions, base first, tip last (`links + 1` points).
        joints: Vec<[f64; 2]>,
        /// Capsule radius of every link.
        link_radius: f64,
    },
}

impl RobotGeometry {
    /// The link segments `(start, end)` of an arm (empty for a point robot).
    pub fn link_segments(&self) -> Vec<([f64; 2], [f64; 2])> {
        match self {
            RobotGeometry::Point { .. } => Vec::new(),
            RobotGeometry::PlanarArm { joints, .. } => {
                joints.windows(2).map(|w| (w[0], w[1])).collect()
            }
        }
    }
}

impl Robot {
    /// Number of degrees of freedom (the configuration dimension).
    pub fn dof(&self) -> usize {
        match self {
            Robot::Point(p) => p.dim,
            Robot::PlanarArm(a) => a.links.len(),
        }
    }

    /// Dimension of the workspace the robot moves in (2 or 3).
    pub fn workspace_dim(&self) -> usize {
        match self {
            Robot::Point(p) => p.dim,
            Robot::PlanarArm(_) => 2,
        }
    }

    /// The name of the robot kind used in scene files (`point`, `planar-arm`).
    pub fn kind_name(&self) -> &'static str {
        match self {
            Robot::Point(_) => "point",
            Robot::PlanarArm(_) => "planar-arm",
        }
    }

    /// The robot's collision geometry at configuration `q` (which must have [`dof`](Self::dof)
    /// coordinates; missing coordinates are read as 0).
    pub fn geometry(&self, q: &[f64]) -> RobotGeometry {
        match self {
            Robot::Point(p) => {
                let mut position = vec![0.0; p.dim];
                for (o, v) in position.iter_mut().zip(q) {
                    *o = *v;
                }
                RobotGeometry::Point {
                    position,
                    radius: p.radius,
                }
            }
            Robot::PlanarArm(a) => RobotGeometry::PlanarArm {
                joints: a.joint_positions(q),
                link_radius: a.link_radius,
            },
        }
    }
}

/// The workspace reference points of Table 5.1: for a point robot the point itself; for a
/// planar arm every joint position and the tip, in order (`links` points of 2 coordinates).
/// The base is excluded because it never moves, so it would add nothing to any distance.
impl Workspace for Robot {
    fn point_dim(&self) -> usize {
        self.workspace_dim()
    }

    fn point_count(&self) -> usize {
        match self {
            Robot::Point(_) => 1,
            Robot::PlanarArm(a) => a.links.len(),
        }
    }

    fn reference_points(&self, q: &[f64], out: &mut [f64]) {
        match self {
            Robot::Point(p) => {
                for (o, v) in out.iter_mut().zip(q).take(p.dim) {
                    *o = *v;
                }
            }
            Robot::PlanarArm(a) => a.for_each_joint(q, |i, p| {
                if i > 0
                    && let Some(slot) = out.get_mut(2 * (i - 1)..2 * i)
                {
                    slot.copy_from_slice(&p);
                }
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constructors_reject_bad_values() {
        assert!(PointRobot::new(1, 0.0).is_none());
        assert!(PointRobot::new(2, -0.1).is_none());
        assert!(PointRobot::new(3, 0.5).is_some());
        assert!(PlanarArm::new([0.0, 0.0], vec![], 0.0, SelfCollision::Ignore).is_none());
        assert!(PlanarArm::new([0.0, 0.0], vec![1.0, -1.0], 0.0, SelfCollision::Ignore).is_none());
        assert!(
            PlanarArm::new(
                [0.0, 0.0],
                vec![1.0; MAX_LINKS + 1],
                0.0,
                SelfCollision::Ignore
            )
            .is_none()
        );
    }

    #[test]
    fn workspace_points() {
        let arm = Robot::PlanarArm(
            PlanarArm::new([1.0, 0.0], vec![1.0, 2.0], 0.0, SelfCollision::Ignore).unwrap(),
        );
        assert_eq!(arm.point_count(), 2);
        assert_eq!(arm.point_dim(), 2);
        let mut out = [0.0; 4];
        arm.reference_points(&[0.0, std::f64::consts::FRAC_PI_2], &mut out);
        let expected = [2.0, 0.0, 2.0, 2.0];
        for (o, e) in out.iter().zip(expected) {
            assert!((o - e).abs() < 1e-12, "{out:?}");
        }
        let ball = Robot::Point(PointRobot::new(3, 0.2).unwrap());
        assert_eq!((ball.point_count(), ball.point_dim()), (1, 3));
        let mut out = [0.0; 3];
        ball.reference_points(&[1.0, 2.0, 3.0], &mut out);
        assert_eq!(out, [1.0, 2.0, 3.0]);
    }
}
