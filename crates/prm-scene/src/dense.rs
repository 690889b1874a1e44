//! An independent, slow and simple checker for tests: [`DenseMotionChecker`].
//!
//! It shares nothing with [`SceneChecker`](crate::SceneChecker) but forward kinematics: every
//! obstacle is a parry shape (`Cuboid`, `Ball`, `ConvexPolygon` from the convex hull), every
//! robot body is a point or a segment, and a body collides when parry's `distance` to a
//! shape is at most the body's radius. No broad phase, no analytic fast path, no exact
//! swept volumes: motions are walked in uniform steps of a fixed small length, checking
//! every configuration.
//!
//! A body counts as colliding when its distance is within [`CONTACT_TOLERANCE`] of its
//! radius: parry's GJK distance reports about 1e-16, not 0, for crossing segments.

use crate::error::CheckerError;
use crate::obstacle::{Obstacle, Shape};
use crate::robot::{Robot, SelfCollision};
use crate::scene::Scene;
use prm_core::{LocalPlanner, MotionCheck, ValidityChecker};

/// Distances up to the body radius plus this much count as contact.
pub const CONTACT_TOLERANCE: f64 = 1e-9;

enum Naive {
    Planar(Vec<(parry2d::math::Pose, Box<dyn parry2d::shape::Shape>)>),
    Spatial(Vec<(parry3d::math::Pose, Box<dyn parry3d::shape::Shape>)>),
}

/// A test oracle: per-configuration checks by naive per-obstacle parry distance queries,
/// and motions walked in uniform steps of at most `step` (configuration-space 2-norm).
pub struct DenseMotionChecker {
    robot: Robot,
    naive: Naive,
    step: f64,
}

impl std::fmt::Debug for DenseMotionChecker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DenseMotionChecker")
            .field("robot", &self.robot)
            .field("step", &self.step)
            .finish_non_exhaustive()
    }
}

impl DenseMotionChecker {
    /// A dense checker for `scene`, walking motions in steps of at most `step`.
    ///
    /// A non-positive or non-finite `step` is replaced by the scene's resolution / 10.
    pub fn new(scene: &Scene, step: f64) -> Self {
        let step = if step.is_finite() && step > 0.0 {
            step
        } else {
            scene.space().resolution() / 10.0
        };
        Self::from_valid(scene.robot().clone(), scene.obstacles(), step)
    }

    /// A dense checker for `scene` at a tenth of its resolution.
    pub fn tenth_of_resolution(scene: &Scene) -> Self {
        Self::new(scene, scene.space().resolution() / 10.0)
    }

    /// A dense checker for a robot among obstacles, walking motions in steps of at most
    /// `step`.
    ///
    /// # Errors
    /// [`CheckerError::NotPositive`] when `step` is not a positive finite number (unlike
    /// [`new`](Self::new), which has a scene's resolution to replace it with);
    /// [`CheckerError::Obstacle`] for an obstacle that [`Scene::new`] would refuse (the same
    /// validation, naming `DenseMotionChecker::from_parts` as the origin).
    pub fn from_parts(
        robot: Robot,
        obstacles: &[Obstacle],
        step: f64,
    ) -> Result<Self, CheckerError> {
        CheckerError::check_parts(
            "DenseMotionChecker::from_parts",
            ("step", step),
            &robot,
            obstacles,
        )?;
        Ok(Self::from_valid(robot, obstacles, step))
    }

    /// [`from_parts`](Self::from_parts) for a validated robot and obstacles and a positive
    /// finite step.
    fn from_valid(robot: Robot, obstacles: &[Obstacle], step: f64) -> Self {
        let naive = if robot.workspace_dim() == 3 {
            use parry3d::math::{Pose, Vector};
            use parry3d::shape::{Ball, Cuboid};
            let mut shapes: Vec<(Pose, Box<dyn parry3d::shape::Shape>)> = Vec::new();
            for o in obstacles {
                match &o.shape {
                    Shape::Box { min, max } if min.len() == 3 && max.len() == 3 => {
                        let c = Vector::new(
                            (min[0] + max[0]) / 2.0,
                            (min[1] + max[1]) / 2.0,
                            (min[2] + max[2]) / 2.0,
                        );
                        let h = Vector::new(
                            (max[0] - min[0]) / 2.0,
                            (max[1] - min[1]) / 2.0,
                            (max[2] - min[2]) / 2.0,
                        );
                        shapes.push((Pose::from_translation(c), Box::new(Cuboid::new(h))));
                    }
                    Shape::Sphere { center, radius } => {
                        let c = Vector::new(center[0], center[1], center[2]);
                        shapes.push((Pose::from_translation(c), Box::new(Ball::new(*radius))));
                    }
                    _ => {}
                }
            }
            Naive::Spatial(shapes)
        } else {
            use parry2d::math::{Pose, Vector};
            use parry2d::shape::{Ball, ConvexPolygon, Cuboid};
            let mut shapes: Vec<(Pose, Box<dyn parry2d::shape::Shape>)> = Vec::new();
            for o in obstacles {
                match &o.shape {
                    Shape::Box { min, max } if min.len() == 2 && max.len() == 2 => {
                        let c = Vector::new((min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0);
                        let h = Vector::new((max[0] - min[0]) / 2.0, (max[1] - min[1]) / 2.0);
                        shapes.push((Pose::from_translation(c), Box::new(Cuboid::new(h))));
                    }
                    Shape::Circle { center, radius } => {
                        let c = Vector::new(center[0], center[1]);
                        shapes.push((Pose::from_translation(c), Box::new(Ball::new(*radius))));
                    }
                    Shape::Polygon { points } => {
                        let pts: Vec<Vector> =
                            points.iter().map(|p| Vector::new(p[0], p[1])).collect();
                        if let Some(poly) = ConvexPolygon::from_convex_hull(&pts) {
                            shapes.push((Pose::IDENTITY, Box::new(poly)));
                        }
                    }
                    _ => {}
                }
            }
            Naive::Planar(shapes)
        };
        Self { robot, naive, step }
    }

    /// The step length along motions.
    pub fn step(&self) -> f64 {
        self.step
    }

    fn segment_collides_2d(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        use parry2d::math::{Pose, Vector};
        use parry2d::shape::Segment;
        let Naive::Planar(shapes) = &self.naive else {
            return false;
        };
        let seg = Segment::new(Vector::new(a[0], a[1]), Vector::new(b[0], b[1]));
        shapes.iter().any(|(pose, shape)| {
            parry2d::query::distance(&Pose::IDENTITY, &seg, pose, shape.as_ref())
                .map(|d| d.distance <= r + CONTACT_TOLERANCE)
                .unwrap_or(true)
        })
    }
}

impl ValidityChecker for DenseMotionChecker {
    fn is_valid(&self, q: &[f64]) -> bool {
        if q.len() != self.robot.dof() || q.iter().any(|v| !v.is_finite()) {
            return false;
        }
        match (&self.robot, &self.naive) {
            (Robot::Point(p), Naive::Planar(shapes)) => {
                let pt = parry2d::math::Vector::new(q[0], q[1]);
                !shapes.iter().any(|(pose, s)| {
                    s.distance_to_point(pose, pt, true) <= p.radius() + CONTACT_TOLERANCE
                })
            }
            (Robot::Point(p), Naive::Spatial(shapes)) => {
                let pt = parry3d::math::Vector::new(q[0], q[1], q[2]);
                !shapes.iter().any(|(pose, s)| {
                    s.distance_to_point(pose, pt, true) <= p.radius() + CONTACT_TOLERANCE
                })
            }
            (Robot::PlanarArm(arm), Naive::Planar(_)) => {
                let joints = arm.joint_positions(q);
                let r = arm.link_radius();
                if joints
                    .windows(2)
                    .any(|w| self.segment_collides_2d(w[0], w[1], r))
                {
                    return false;
                }
                if arm.self_collision() == SelfCollision::Check {
                    use parry2d::math::{Pose, Vector};
                    use parry2d::shape::Segment;
                    let segs: Vec<Segment> = joints
                        .windows(2)
                        .map(|w| {
                            Segment::new(
                                Vector::new(w[0][0], w[0][1]),
                                Vector::new(w[1][0], w[1][1]),
                            )
                        })
                        .collect();
                    for i in 0..segs.len() {
                        for j in (i + 2..segs.len()).filter(|&j| arm.checks_pair(i, j)) {
                            let d = parry2d::query::distance(
                                &Pose::IDENTITY,
                                &segs[i],
                                &Pose::IDENTITY,
                                &segs[j],
                            )
                            .map(|d| d.distance)
                            .unwrap_or(0.0);
                            if d <= 2.0 * r + CONTACT_TOLERANCE {
                                return false;
                            }
                        }
                    }
                }
                true
            }
            _ => false,
        }
    }
}

impl LocalPlanner for DenseMotionChecker {
    /// Checks `a`, `b` and every point `a + (i / n)(b - a)` with `n = ceil(|b - a| / step)`,
    /// at most 10⁹ (a longer motion is walked in 10⁹ longer steps).
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        self.check_motion_prefix(a, b)
    }

    fn check_motion_prefix(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        if a.len() != b.len() {
            return MotionCheck::Invalid { last_valid: 0.0 };
        }
        let d = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt();
        let n = (d / self.step).ceil().clamp(1.0, 1e9) as usize;
        let mut q = vec![0.0; a.len()];
        for i in 0..=n {
            let t = i as f64 / n as f64;
            for ((o, x), y) in q.iter_mut().zip(a).zip(b) {
                *o = x + t * (y - x);
            }
            if !self.is_valid(&q) {
                return MotionCheck::Invalid {
                    last_valid: (i.max(1) - 1) as f64 / n as f64,
                };
            }
        }
        MotionCheck::Valid
    }
}
