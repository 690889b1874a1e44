//! The scene's collision checker: [`SceneChecker`] implements prm-core's
//! [`ValidityChecker`] and [`LocalPlanner`] and counts the checks it performs;
//! [`SceneCheckers`] bundles it with the configuration space into a [`PlanningContext`].

use crate::arm::{ArmKernel, Certificate};
use crate::counters::{Count, Counters};
use crate::error::CheckerError;
use crate::obstacle::{Collision, Obstacle};
use crate::planar::{self, World2};
use crate::robot::{MAX_LINKS, PlanarArm, Robot, SelfCollision};
use crate::spatial::World3;
use prm_core::validity::CLOCK_STEPS;
use prm_core::{ConfigSpace, LocalPlanner, MotionCheck, PlanningContext, ValidityChecker};
use serde::{Deserialize, Serialize};

/// Number of bisection steps used to locate the last valid fraction of an exactly checked
/// motion in [`LocalPlanner::check_motion_prefix`] (the fraction is then known to 2⁻⁴⁸).
const PREFIX_BISECTIONS: u32 = 48;

/// How much farther than its radius a point robot stays from every obstacle along the valid
/// prefix that [`LocalPlanner::check_motion_prefix`] reports, relative to the magnitude of the
/// coordinates (the margin is this times `1 +` the largest coordinate of the motion's ends,
/// the form of the certified arm checks' tolerance): twice the contact tolerance of the
/// [`DenseMotionChecker`](crate::dense::DenseMotionChecker), so that a prefix ending where it
/// would touch an obstacle is backed off to one the oracle accepts too.
pub const PREFIX_MARGIN: f64 = 2.0 * crate::dense::CONTACT_TOLERANCE;

/// Most samples (resolution steps) of one sampled arm motion check
/// ([`ArmEdgeCheck::Sampled`], and the forward scan of `check_motion_prefix`): 10⁸, ten
/// times the most steps across a whole space ([`prm_core::space::MAX_STEPS`]), so never
/// reached by a motion inside the bounds of a space at its resolution. A longer motion (a
/// resolution out of proportion with the motion, or ends so far apart that their distance
/// overflows) is rejected without sampling (`last_valid` 0) instead of being sampled for
/// hours or coarser than the resolution.
pub const MAX_SAMPLED_STEPS: usize = 100_000_000;

#[derive(Clone, Debug)]
enum World {
    Planar(World2),
    Spatial(World3),
}

/// How a [`SceneChecker`] checks the motions of a planar arm (`[planner] edge_check` in a
/// scene file: `"sampled"` or `"certified"`). Point robots are always checked exactly, by
/// their swept volume, whatever this says.
///
/// The default is [`Certified`](Self::Certified): on the shipped arm scenes it is faster than
/// sampling at the default resolution 0.01 and it never accepts a colliding edge (see the
/// crate's `collision` bench and `edge_check_comparison` test).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArmEdgeCheck {
    /// Configurations at most `resolution` apart (configuration-space 2-norm) are checked,
    /// endpoint first, then in bisection order (OMPL `DiscreteMotionValidator`). A collision
    /// shorter than one step can be missed.
    Sampled,
    /// Proves the edge free. Along `q(t) = a + t Δq` (relative joint angles), a point of
    /// link `i` moves at most `t·Bᵢ` over a fraction `t`, with
    /// `Bᵢ = Σ_{j≤i} |Δq_j| (l_j + … + l_i)`; so from a configuration where link `i` is at
    /// distance `c` from every obstacle (its clearance, computed analytically for discs and
    /// boxes) the link is free for a further `c / Bᵢ` of the edge. Each link, and each
    /// non-adjacent link pair for self-collision (with the bound of their relative motion,
    /// `S_ij = Σ_{k=i+1..j} |Δq_k| (l_k + … + l_j)`), advances its own certified frontier
    /// from both ends until they meet. A few bisection-order samples first, and a probe
    /// two resolution steps ahead whenever a step gets shorter than that, find most
    /// collisions early.
    ///
    /// Accepted edges are collision-free (every link farther than its radius plus a 1e-9
    /// relative tolerance from every obstacle at every point of the edge), with no sampling
    /// gap. An edge is rejected when a configuration on it collides, or conservatively when
    /// the proof gets stuck without finding a collision (a clearance below the tolerance or
    /// a step below 1e-6 of the edge; counted in [`CheckCounts::uncertified`]).
    #[default]
    Certified,
}

impl ArmEdgeCheck {
    /// The name used in scene files and on the command line (`sampled`, `certified`).
    pub fn name(self) -> &'static str {
        match self {
            ArmEdgeCheck::Sampled => "sampled",
            ArmEdgeCheck::Certified => "certified",
        }
    }
}

impl std::fmt::Display for ArmEdgeCheck {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ArmEdgeCheck {
    type Err = ParseEdgeCheckError;

    /// Parses `sampled` or `certified` (the command-line and file spelling).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "sampled" => Ok(ArmEdgeCheck::Sampled),
            "certified" => Ok(ArmEdgeCheck::Certified),
            other => Err(ParseEdgeCheckError(other.to_string())),
        }
    }
}

/// A string that names no [`ArmEdgeCheck`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown edge check '{0}' (expected 'sampled' or 'certified')")]
pub struct ParseEdgeCheckError(pub String);

/// How many checks a [`SceneChecker`] has performed since it was built or last reset.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CheckCounts {
    /// Single-configuration collision tests: every [`ValidityChecker::is_valid`] call plus
    /// every configuration sampled inside a motion check (arms).
    pub configurations: u64,
    /// Motion checks: every [`LocalPlanner::check_motion`] or `check_motion_prefix` call
    /// (an exact swept-volume test of a point robot counts as one motion and no
    /// configuration).
    pub motions: u64,
    /// Configurations evaluated by certified arm edge checks ([`ArmEdgeCheck::Certified`]):
    /// forward kinematics plus the clearance of every link and link pair still unproven.
    /// Each costs about as much as two or three configuration checks.
    pub clearances: u64,
    /// Certified arm edges rejected without a collision found: the proof stopped within the
    /// tolerance of an obstacle (conservative rejections).
    pub uncertified: u64,
}

/// Collision checker for a robot among obstacles, for every robot kind.
///
/// - configurations: robot geometry against every obstacle (AABB pre-test, then analytic
///   tests for boxes, circles and spheres, parry for polygons and ball-vs-box capsules), and
///   non-adjacent links against each other when the arm asks for self-collision;
/// - motions of point, disc and ball robots are checked exactly: the swept volume (a
///   capsule) is tested against each obstacle, so no collision hides between samples;
/// - motions of arms are sampled at the resolution (largest configuration-space 2-norm
///   step), endpoint first and then in bisection order, like prm-core's `StraightLine`.
///
/// Bounds are not checked here (keeping configurations inside them is the planner's job).
/// No check allocates. Each thread counts in a shard of its own (relaxed atomics on cache
/// lines no other thread writes), so one checker serves many threads at full speed.
///
/// # Examples
/// ```
/// use prm_scene::{Scene, prm_core::{LocalPlanner, ValidityChecker}};
/// let scene = Scene::from_toml_str(r#"
/// [robot]
/// kind = "point"
/// bounds = [[0.0, 10.0], [0.0, 10.0]]
/// [[obstacles]]
/// shape = "box"
/// name = "wall"
/// min = [4.0, 0.0]
/// max = [6.0, 8.0]
/// "#, "example.toml").unwrap();
/// let checkers = scene.checkers();
/// let checker = checkers.checker();
/// assert!(checker.is_valid(&[1.0, 1.0]));
/// assert_eq!(checker.first_collision(&[5.0, 1.0]).unwrap().to_string(), "obstacle 1 'wall' (box)");
/// assert!(!checker.check_motion(&[1.0, 1.0], &[9.0, 1.0]).is_valid());
/// assert!(checker.check_motion(&[1.0, 9.0], &[9.0, 9.0]).is_valid());
/// assert_eq!(checker.checks().configurations, 1);
/// ```
#[derive(Debug)]
pub struct SceneChecker {
    robot: Robot,
    obstacles: Vec<Obstacle>,
    world: World,
    resolution: f64,
    arm: Option<ArmKernel>,
    edge_check: ArmEdgeCheck,
    counts: Counters,
}

/// What a configuration hits, without allocating.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Hit {
    Obstacle(usize),
    Links(usize, usize),
    /// No configuration of the robot (wrong dimension, or a coordinate not finite).
    IllFormed,
}

impl SceneChecker {
    /// A checker for `robot` among `obstacles`, with arm motions checked by the default
    /// [`ArmEdgeCheck`] (certified; `resolution` is the sampling step of
    /// [`ArmEdgeCheck::Sampled`], and the look-ahead of the certified check).
    ///
    /// [`Scene::checker`](crate::Scene::checker) builds one for a loaded scene.
    ///
    /// # Errors
    /// [`CheckerError::NotPositive`] when `resolution` is not a positive finite number;
    /// [`CheckerError::Obstacle`] for an obstacle that [`Scene::new`](crate::Scene::new)
    /// would refuse (the same validation: finite coordinates within
    /// [`MAX_MAGNITUDE`](crate::MAX_MAGNITUDE), `min < max` boxes and positive radii,
    /// convex polygons, shapes of the robot's workspace dimension, names without control
    /// characters), the error naming `SceneChecker::new` as its origin and the obstacle as
    /// `obstacles[i]`.
    ///
    /// # Examples
    /// ```
    /// use prm_scene::{CheckerError, Obstacle, PointRobot, Robot, SceneChecker, Shape};
    /// let robot = Robot::Point(PointRobot::new(2, 0.1).unwrap());
    /// let wall = Obstacle::new(Shape::Box { min: vec![4.0, 0.0], max: vec![6.0, 8.0] });
    /// assert!(SceneChecker::new(robot.clone(), &[wall], 0.01).is_ok());
    /// let inverted = Obstacle::new(Shape::Box { min: vec![2.0, 2.0], max: vec![1.0, 1.0] });
    /// let e = SceneChecker::new(robot.clone(), &[inverted], 0.01).unwrap_err();
    /// assert!(matches!(e, CheckerError::Obstacle(_)));
    /// assert_eq!(
    ///     e.to_string(),
    ///     "SceneChecker::new: obstacles[0].min[0] is 2, but it must be below max[0] = 1"
    /// );
    /// assert!(matches!(
    ///     SceneChecker::new(robot, &[], 0.0),
    ///     Err(CheckerError::NotPositive { .. })
    /// ));
    /// ```
    pub fn new(
        robot: Robot,
        obstacles: &[Obstacle],
        resolution: f64,
    ) -> Result<Self, CheckerError> {
        CheckerError::check_parts(
            "SceneChecker::new",
            ("resolution", resolution),
            &robot,
            obstacles,
        )?;
        Ok(Self::from_valid(robot, obstacles, resolution))
    }

    /// [`new`](Self::new) for parts already validated (a [`Scene`](crate::Scene)'s robot and
    /// obstacles, and a resolution a [`ConfigSpace`] accepted).
    pub(crate) fn from_valid(robot: Robot, obstacles: &[Obstacle], resolution: f64) -> Self {
        debug_assert!(resolution.is_finite() && resolution > 0.0);
        let world = match robot.workspace_dim() {
            3 => World::Spatial(World3::new(obstacles)),
            _ => World::Planar(World2::new(obstacles)),
        };
        let arm = match (&robot, &world) {
            (Robot::PlanarArm(arm), World::Planar(w)) => Some(ArmKernel::new(arm, obstacles, w)),
            _ => None,
        };
        Self {
            robot,
            obstacles: obstacles.to_vec(),
            world,
            resolution,
            arm,
            edge_check: ArmEdgeCheck::default(),
            counts: Counters::default(),
        }
    }

    /// The same checker with arm motions checked by `edge_check` (builder style).
    ///
    /// # Examples
    /// ```
    /// use prm_scene::{ArmEdgeCheck, Scene, prm_core::LocalPlanner};
    /// let scene = Scene::from_path("../../scenes/arm7.toml".as_ref()).unwrap();
    /// let sampled = scene.checker().with_edge_check(ArmEdgeCheck::Sampled);
    /// assert_eq!(sampled.edge_check(), ArmEdgeCheck::Sampled);
    /// let (a, mut b) = ([0.0; 7], [0.0; 7]);
    /// b[6] = 0.3;
    /// assert!(sampled.check_motion(&a, &b).is_valid());
    /// assert!(scene.checker().check_motion(&a, &b).is_valid()); // certified by default
    /// ```
    pub fn with_edge_check(mut self, edge_check: ArmEdgeCheck) -> Self {
        self.edge_check = edge_check;
        self
    }

    /// How arm motions are checked.
    pub fn edge_check(&self) -> ArmEdgeCheck {
        self.edge_check
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The obstacles, in scene order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The resolution at which arm motions are sampled.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The checks counted so far.
    pub fn checks(&self) -> CheckCounts {
        self.counts.total()
    }

    /// Sets the counters back to zero.
    pub fn reset_checks(&self) {
        self.counts.reset();
    }

    /// What the robot at `q` collides with (obstacles before self-collision; the
    /// lowest-index obstacle hit, except in scenes of 32 obstacles or more, where the
    /// broad phase reports the first it finds), or `None` when `q` is collision-free. Not
    /// counted as a check.
    ///
    /// A slice of the wrong dimension or with a non-finite coordinate is reported as
    /// [`Collision::NotAConfiguration`] (it is never valid): check it with the space first.
    pub fn first_collision(&self, q: &[f64]) -> Option<Collision> {
        match self.hit(q)? {
            Hit::IllFormed => Some(Collision::NotAConfiguration {
                dof: self.robot.dof(),
                found: q.len(),
                non_finite: (q.len() == self.robot.dof())
                    .then(|| q.iter().position(|v| !v.is_finite()))
                    .flatten(),
            }),
            Hit::Obstacle(index) => {
                let o = self.obstacles.get(index);
                Some(Collision::Obstacle {
                    index,
                    name: o.and_then(|o| o.name.clone()),
                    shape: o.map_or("obstacle", |o| o.shape.kind_name()),
                })
            }
            Hit::Links(link_a, link_b) => Some(Collision::SelfCollision { link_a, link_b }),
        }
    }

    /// Exact test of a point robot grown by `margin` moving straight from `a` to `b`: whether
    /// the capsule its disc (or ball) of radius `radius + margin` sweeps stays clear of every
    /// obstacle. `None` for robots without an exact motion test (arms); `Some(false)` when
    /// `a` or `b` is no configuration of the robot. A negative or NaN `margin` counts as 0.
    /// Counted as one motion check.
    ///
    /// This is how a curved motion is checked exactly: a capsule that contains the curve,
    /// grown by how far the curve can leave its axis, either is free (so is the curve) or
    /// is split.
    ///
    /// # Examples
    /// ```
    /// use prm_scene::{Obstacle, PointRobot, Robot, SceneChecker, Shape};
    /// let robot = Robot::Point(PointRobot::new(2, 0.0).unwrap());
    /// let wall = Obstacle::new(Shape::Box { min: vec![4.0, 0.0], max: vec![6.0, 5.0] });
    /// let checker = SceneChecker::new(robot, &[wall], 0.01).unwrap();
    /// // the straight line passes 0.5 above the wall
    /// assert_eq!(checker.grown_motion_free(&[0.0, 5.5], &[10.0, 5.5], 0.4), Some(true));
    /// assert_eq!(checker.grown_motion_free(&[0.0, 5.5], &[10.0, 5.5], 0.6), Some(false));
    /// assert_eq!(checker.grown_motion_free(&[0.0, 5.5], &[10.0], 0.0), Some(false));
    /// ```
    pub fn grown_motion_free(&self, a: &[f64], b: &[f64], margin: f64) -> Option<bool> {
        let Robot::Point(p) = &self.robot else {
            return None;
        };
        self.counts.add(Count::Motions, 1);
        self.point_motion_free_with(a, b, p.radius() + margin.max(0.0))
    }

    /// Proves an arm's motions near a straight motion free: `Some(true)` when every motion
    /// `q(t)` that stays within `deviation[j]` of the straight motion from `a` to `b` in each
    /// joint `j` (at the same fraction `t` of it) is collision-free, certified as
    /// [`ArmEdgeCheck::Certified`] certifies edges, with each link kept farther from the
    /// obstacles (and from the other links) by how far that deviation can move it.
    /// `Some(false)` when that cannot be proven (a configuration of the straight motion
    /// collides, or the margin is too small to prove: not a collision of the motion
    /// itself); `None` for robots other than arms ([`grown_motion_free`](Self::grown_motion_free)
    /// is the point robots' test). A missing or NaN deviation counts as unbounded, a negative
    /// one by its size. Counted as one motion check, with its clearance evaluations.
    ///
    /// This is how a curved motion of an arm is checked: its straight chords, grown by how
    /// far the curve can leave them, are proven free, or split.
    ///
    /// # Examples
    /// ```
    /// use prm_scene::Scene;
    /// let scene = Scene::from_path("../../scenes/arm4-discs.toml".as_ref()).unwrap();
    /// let checker = scene.checker();
    /// // the 7-link arm pointing east, its last link turning by 0.1
    /// let (a, mut b) = ([0.0; 7], [0.0; 7]);
    /// b[6] = 0.1;
    /// assert_eq!(checker.near_motion_free(&a, &b, &[0.01; 7]), Some(true));
    /// // the first joint 1.5 off the line swings the arm into the northern disc
    /// let mut wide = [0.0; 7];
    /// wide[0] = 1.5;
    /// assert_eq!(checker.near_motion_free(&a, &b, &wide), Some(false));
    /// assert_eq!(checker.near_motion_free(&a, &b, &[f64::NAN; 7]), Some(false));
    /// ```
    pub fn near_motion_free(&self, a: &[f64], b: &[f64], deviation: &[f64]) -> Option<bool> {
        let (Some(arm), World::Planar(w)) = (&self.arm, &self.world) else {
            return None;
        };
        self.counts.add(Count::Motions, 1);
        if !self.well_formed(a) || !self.well_formed(b) {
            return Some(false);
        }
        let (certificate, evaluated, probes) =
            arm.certify_near(w, a, b, Some(deviation), true, self.probe(a, b));
        self.counts.add(Count::Clearances, evaluated);
        self.counts.add(Count::Configurations, probes);
        Some(certificate == Certificate::Free)
    }

    /// The certified checks' look-ahead along `a → b`, as a fraction of it: when a step
    /// falls below two sampling steps, they probe that far ahead for a collision.
    fn probe(&self, a: &[f64], b: &[f64]) -> f64 {
        let length = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt();
        if length > 0.0 {
            2.0 * self.resolution / length
        } else {
            1.0
        }
    }

    /// Whether `q` has the robot's dimension and only finite coordinates.
    fn well_formed(&self, q: &[f64]) -> bool {
        q.len() == self.robot.dof() && q.iter().all(|v| v.is_finite())
    }

    /// Whether `q` collides (or is ill-formed): the fast path of [`ValidityChecker::is_valid`]
    /// and of sampled motions, same answer as [`hit`](Self::hit)`.is_some()`.
    #[inline]
    fn collides(&self, q: &[f64]) -> bool {
        match (&self.arm, &self.world) {
            (Some(arm), World::Planar(w)) => !self.well_formed(q) || arm.collides(w, q),
            _ => self.hit(q).is_some(),
        }
    }

    /// Certified check of an arm motion (`None` when the robot is no arm).
    fn certified_motion(&self, a: &[f64], b: &[f64], two_sided: bool) -> Option<MotionCheck> {
        let (Some(arm), World::Planar(w)) = (&self.arm, &self.world) else {
            return None;
        };
        if !self.well_formed(a) || !self.well_formed(b) {
            return Some(MotionCheck::Invalid { last_valid: 0.0 });
        }
        let (certificate, evaluated, probes) = arm.certify(w, a, b, two_sided, self.probe(a, b));
        self.counts.add(Count::Clearances, evaluated);
        self.counts.add(Count::Configurations, probes);
        Some(match certificate {
            Certificate::Free => MotionCheck::Valid,
            Certificate::Collides { last_valid } => MotionCheck::Invalid { last_valid },
            Certificate::Uncertified { last_valid } => {
                self.counts.add(Count::Uncertified, 1);
                MotionCheck::Invalid { last_valid }
            }
        })
    }

    /// The first thing `q` hits ([`Hit::IllFormed`] for no configuration of the robot).
    fn hit(&self, q: &[f64]) -> Option<Hit> {
        const BAD: Option<Hit> = Some(Hit::IllFormed);
        if !self.well_formed(q) {
            return BAD;
        }
        match (&self.robot, &self.world) {
            (Robot::Point(p), World::Planar(w)) => {
                let c = [q[0], q[1]];
                w.capsule_hit(&c, &c, p.radius()).map(Hit::Obstacle)
            }
            (Robot::Point(p), World::Spatial(w)) => {
                let c = [q[0], q[1], q[2]];
                w.capsule_hit(&c, &c, p.radius()).map(Hit::Obstacle)
            }
            (Robot::PlanarArm(arm), World::Planar(w)) => arm_hit(arm, w, q),
            _ => BAD,
        }
    }

    /// Exact swept-volume test of a point robot moving from `a` to `b` (`None` for arms).
    fn point_motion_free(&self, a: &[f64], b: &[f64]) -> Option<bool> {
        let Robot::Point(p) = &self.robot else {
            return None;
        };
        self.point_motion_free_with(a, b, p.radius())
    }

    /// [`point_motion_free`](Self::point_motion_free) for a point robot of radius `r`.
    fn point_motion_free_with(&self, a: &[f64], b: &[f64], r: f64) -> Option<bool> {
        let Robot::Point(_) = &self.robot else {
            return None;
        };
        if !self.well_formed(a) || !self.well_formed(b) {
            return Some(false);
        }
        Some(match &self.world {
            World::Planar(w) => w.capsule_hit(&[a[0], a[1]], &[b[0], b[1]], r).is_none(),
            World::Spatial(w) => w
                .capsule_hit(&[a[0], a[1], a[2]], &[b[0], b[1], b[2]], r)
                .is_none(),
        })
    }

    /// Number of equal steps of at most `resolution` along `[a, b]` (at least 1), or `None`
    /// when there would be more than [`MAX_SAMPLED_STEPS`] (or the distance overflows).
    fn steps(&self, a: &[f64], b: &[f64]) -> Option<usize> {
        let d = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt();
        let n = (d / self.resolution).ceil();
        if n <= MAX_SAMPLED_STEPS as f64 {
            // (a NaN fails the test above; a zero-length motion has one step)
            Some((n as usize).max(1))
        } else {
            None
        }
    }

    /// Sampled motion check of an arm, bisection order, no allocation.
    fn sampled_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        self.sampled_motion_until(a, b, None)
            .unwrap_or(MotionCheck::Invalid { last_valid: 0.0 })
    }

    /// [`sampled_motion`](Self::sampled_motion) that gives up (`None`) once `deadline` has
    /// passed, looked at every [`CLOCK_STEPS`] samples.
    fn sampled_motion_until(
        &self,
        a: &[f64],
        b: &[f64],
        deadline: Option<std::time::Instant>,
    ) -> Option<MotionCheck> {
        let invalid = MotionCheck::Invalid { last_valid: 0.0 };
        let dof = a.len();
        if dof != b.len() || dof > MAX_LINKS {
            return Some(invalid);
        }
        let mut evaluated = 1u64;
        let result = (|| {
            if self.collides(b) {
                return Some(invalid);
            }
            let Some(n) = self.steps(a, b) else {
                return Some(invalid);
            };
            if n <= 1 {
                return Some(MotionCheck::Valid);
            }
            let mut buf = [0.0; MAX_LINKS];
            let q = &mut buf[..dof];
            // every interior index 1..n exactly once: odd multiples of s, for s = 2^k down to 1
            let mut s = 1usize;
            while s.saturating_mul(2) < n {
                s *= 2;
            }
            while s >= 1 {
                let mut i = s;
                while i < n {
                    let t = i as f64 / n as f64;
                    for ((o, x), y) in q.iter_mut().zip(a).zip(b) {
                        *o = x + t * (y - x);
                    }
                    evaluated += 1;
                    if self.collides(q) {
                        return Some(invalid);
                    }
                    if evaluated.is_multiple_of(CLOCK_STEPS as u64)
                        && deadline.is_some_and(|d| std::time::Instant::now() >= d)
                    {
                        return None;
                    }
                    i = match i.checked_add(2 * s) {
                        Some(i) => i,
                        None => break,
                    };
                }
                s /= 2;
            }
            Some(MotionCheck::Valid)
        })();
        self.counts.add(Count::Configurations, evaluated);
        result
    }

    /// Sampled forward scan of an arm motion, reporting the last valid sample.
    fn sampled_prefix(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        let dof = a.len();
        if dof != b.len() || dof > MAX_LINKS {
            return MotionCheck::Invalid { last_valid: 0.0 };
        }
        let Some(n) = self.steps(a, b) else {
            return MotionCheck::Invalid { last_valid: 0.0 };
        };
        let mut buf = [0.0; MAX_LINKS];
        let q = &mut buf[..dof];
        let mut evaluated = 0u64;
        let mut result = MotionCheck::Valid;
        for i in 1..=n {
            let t = i as f64 / n as f64;
            for ((o, x), y) in q.iter_mut().zip(a).zip(b) {
                *o = x + t * (y - x);
            }
            evaluated += 1;
            if self.collides(q) {
                result = MotionCheck::Invalid {
                    last_valid: (i - 1) as f64 / n as f64,
                };
                break;
            }
        }
        self.counts.add(Count::Configurations, evaluated);
        result
    }
}

/// The first obstacle or link pair an arm at `q` hits.
fn arm_hit(arm: &PlanarArm, w: &World2, q: &[f64]) -> Option<Hit> {
    let mut joints = [[0.0; 2]; MAX_LINKS + 1];
    let n = arm.link_count();
    arm.for_each_joint(q, |i, p| {
        if let Some(slot) = joints.get_mut(i) {
            *slot = p;
        }
    });
    let r = arm.link_radius();
    // outer links sweep the most space, so test from the tip inwards
    for i in (0..n).rev() {
        if let Some(o) = w.capsule_hit(&joints[i], &joints[i + 1], r) {
            return Some(Hit::Obstacle(o));
        }
    }
    if arm.self_collision() == SelfCollision::Check
        && let Some((i, j)) = planar::self_collision(&joints[..=n], r, |i, j| arm.checks_pair(i, j))
    {
        return Some(Hit::Links(i, j));
    }
    None
}

impl ValidityChecker for SceneChecker {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.counts.add(Count::Configurations, 1);
        !self.collides(q)
    }

    /// The workspace distance from the robot's surface to the nearest obstacle (negative or 0
    /// in collision; infinity without obstacles). Self-collision is not part of it.
    fn clearance(&self, q: &[f64]) -> Option<f64> {
        if !self.well_formed(q) {
            return None;
        }
        match (&self.robot, &self.world) {
            (Robot::Point(p), World::Planar(w)) => {
                let c = [q[0], q[1]];
                Some(w.capsule_distance(&c, &c, p.radius()))
            }
            (Robot::Point(p), World::Spatial(w)) => {
                let c = [q[0], q[1], q[2]];
                Some(w.capsule_distance(&c, &c, p.radius()))
            }
            (Robot::PlanarArm(_), World::Planar(w)) => {
                self.arm.as_ref().map(|arm| arm.clearance(w, q))
            }
            _ => None,
        }
    }
}

impl LocalPlanner for SceneChecker {
    /// Point robots: exact swept-volume test (`last_valid` is 0 on failure). Arms:
    /// [`ArmEdgeCheck::Certified`] proves the motion free from both ends (`last_valid` is the
    /// certified prefix); [`ArmEdgeCheck::Sampled`] checks endpoint `b`, then samples in
    /// bisection order at the resolution (`last_valid` is 0).
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        self.counts.add(Count::Motions, 1);
        match self.point_motion_free(a, b) {
            Some(true) => MotionCheck::Valid,
            Some(false) => MotionCheck::Invalid { last_valid: 0.0 },
            None => match self.edge_check {
                ArmEdgeCheck::Certified => self
                    .certified_motion(a, b, true)
                    .unwrap_or_else(|| self.sampled_motion(a, b)),
                ArmEdgeCheck::Sampled => self.sampled_motion(a, b),
            },
        }
    }

    /// As [`check_motion`](Self::check_motion); a sampled arm motion gives up (`None`) once
    /// `deadline` has passed (looked at every [`CLOCK_STEPS`] samples). Exact point-robot
    /// tests and certified arm motions are not cut.
    fn check_motion_until(
        &self,
        a: &[f64],
        b: &[f64],
        deadline: std::time::Instant,
    ) -> Option<MotionCheck> {
        self.counts.add(Count::Motions, 1);
        match self.point_motion_free(a, b) {
            Some(true) => Some(MotionCheck::Valid),
            Some(false) => Some(MotionCheck::Invalid { last_valid: 0.0 }),
            None => match self.edge_check {
                ArmEdgeCheck::Certified => match self.certified_motion(a, b, true) {
                    Some(m) => Some(m),
                    None => self.sampled_motion_until(a, b, Some(deadline)),
                },
                ArmEdgeCheck::Sampled => self.sampled_motion_until(a, b, Some(deadline)),
            },
        }
    }

    /// Point robots: exact test, then bisection on the exact test of the prefix `[a, a + t (b -
    /// a)]` for the robot grown by a margin ([`PREFIX_MARGIN`] times `1 +` the largest
    /// coordinate of `a` and `b`), so `last_valid` is the largest fraction, to within 2⁻⁴⁸
    /// (rounded down), whose prefix passes the exact test and stays that margin clear of
    /// every obstacle: a prefix never ends touching an obstacle (`last_valid` is 0 when `a`
    /// itself is within the margin). Arms, certified: proof from `a` only, `last_valid`
    /// being the certified prefix; sampled: forward scan at the resolution.
    fn check_motion_prefix(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        self.counts.add(Count::Motions, 1);
        match self.point_motion_free(a, b) {
            Some(true) => MotionCheck::Valid,
            Some(false) => {
                let Robot::Point(p) = &self.robot else {
                    return MotionCheck::Invalid { last_valid: 0.0 };
                };
                if !self.well_formed(a) || !self.well_formed(b) {
                    return MotionCheck::Invalid { last_valid: 0.0 };
                }
                let scale = a.iter().chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
                let grown = p.radius() + PREFIX_MARGIN * (1.0 + scale);
                let dof = a.len().min(b.len()).min(3);
                let mut end = [0.0; 3];
                let (mut lo, mut hi) = (0.0f64, 1.0f64);
                for _ in 0..PREFIX_BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    for i in 0..dof {
                        end[i] = a[i] + mid * (b[i] - a[i]);
                    }
                    // (the grown robot is tested as well as the robot itself, whose test
                    // may be the more conservative one: parry's segment-polygon test
                    // reports contact within about 1e-7)
                    let prefix_end = &end[..dof];
                    if self.point_motion_free_with(a, prefix_end, grown) == Some(true)
                        && self.point_motion_free(a, prefix_end) == Some(true)
                    {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                MotionCheck::Invalid { last_valid: lo }
            }
            None => match self.edge_check {
                ArmEdgeCheck::Certified => self
                    .certified_motion(a, b, false)
                    .unwrap_or_else(|| self.sampled_prefix(a, b)),
                ArmEdgeCheck::Sampled => self.sampled_prefix(a, b),
            },
        }
    }
}

/// Everything a planner call needs for one scene, owned in one place: the configuration
/// space and the [`SceneChecker`] (which is validity checker, local planner and, through its
/// robot, the workspace map).
///
/// # Examples
/// ```
/// use prm_scene::Scene;
/// let scene = Scene::from_path("../../scenes/narrow-passage.toml".as_ref()).unwrap();
/// let checkers = scene.checkers();
/// let ctx = checkers.context();
/// assert_eq!(ctx.space.dof(), 2);
/// assert!(ctx.checker.is_valid(&[1.0, 1.0]));
/// ```
#[derive(Debug)]
pub struct SceneCheckers {
    space: ConfigSpace,
    checker: SceneChecker,
}

impl SceneCheckers {
    /// Bundles a space and a checker of the same dimension.
    ///
    /// # Errors
    /// [`CheckerError::Dimension`] when the space has another number of coordinates than
    /// the checker's robot has degrees of freedom (every configuration of the space would
    /// be refused as no configuration of the robot).
    pub fn new(space: ConfigSpace, checker: SceneChecker) -> Result<Self, CheckerError> {
        if space.dof() != checker.robot().dof() {
            return Err(CheckerError::Dimension {
                space: space.dof(),
                robot: checker.robot().dof(),
            });
        }
        Ok(Self::from_valid(space, checker))
    }

    /// [`new`](Self::new) for a space and checker known to fit (a scene's own).
    pub(crate) fn from_valid(space: ConfigSpace, checker: SceneChecker) -> Self {
        Self { space, checker }
    }

    /// The configuration space.
    pub fn space(&self) -> &ConfigSpace {
        &self.space
    }

    /// The checker.
    pub fn checker(&self) -> &SceneChecker {
        &self.checker
    }

    /// The planning context borrowing everything in this bundle.
    pub fn context(&self) -> PlanningContext<'_> {
        PlanningContext {
            space: &self.space,
            checker: &self.checker,
            local_planner: &self.checker,
            workspace: Some(self.checker.robot()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Shape;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    /// Random arms among random discs, boxes and triangles (and, with `many`, enough of them
    /// for the grid broad phase), with and without self-collision and zero-length links.
    fn random_case(rng: &mut ChaCha8Rng, many: bool) -> SceneChecker {
        let n = rng.random_range(1..=9);
        let links: Vec<f64> = (0..n)
            .map(|_| {
                if rng.random_bool(0.1) {
                    0.0
                } else {
                    rng.random_range(0.2..1.5)
                }
            })
            .collect();
        let sc = if rng.random_bool(0.5) {
            SelfCollision::Check
        } else {
            SelfCollision::Ignore
        };
        let radius = if rng.random_bool(0.2) {
            0.0
        } else {
            rng.random_range(0.0..0.2)
        };
        let base = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
        let arm = PlanarArm::new(base, links, radius, sc).unwrap();
        let count = if many { 40 } else { rng.random_range(0..8) };
        let span = arm.reach() + 1.0;
        let obstacles: Vec<Obstacle> = (0..count)
            .map(|_| {
                let c = [rng.random_range(-span..span), rng.random_range(-span..span)];
                let s = rng.random_range(0.1..1.0);
                match rng.random_range(0..3) {
                    0 => Obstacle::new(Shape::Circle {
                        center: c,
                        radius: s,
                    }),
                    1 => Obstacle::new(Shape::Box {
                        min: vec![c[0], c[1]],
                        max: vec![c[0] + s, c[1] + 0.5 * s],
                    }),
                    _ => Obstacle::new(Shape::Polygon {
                        points: vec![c, [c[0] + s, c[1]], [c[0], c[1] + s]],
                    }),
                }
            })
            .collect();
        SceneChecker::new(Robot::PlanarArm(arm), &obstacles, 0.01).unwrap()
    }

    #[test]
    fn a_sampled_arm_motion_gives_up_past_its_deadline() {
        let arm = PlanarArm::new([0.0, 0.0], vec![1.0; 3], 0.05, SelfCollision::Ignore).unwrap();
        let checker = SceneChecker::new(Robot::PlanarArm(arm), &[], 1e-6)
            .unwrap()
            .with_edge_check(ArmEdgeCheck::Sampled);
        let (a, b) = ([0.0, 0.0, 0.0], [1.0, 0.5, -0.5]);
        let past = std::time::Instant::now();
        checker.reset_checks();
        assert_eq!(checker.check_motion_until(&a, &b, past), None);
        // the endpoint, then CLOCK_STEPS - 1 interior samples before the look at the clock
        assert_eq!(checker.checks().configurations, CLOCK_STEPS as u64);
        let far = past + std::time::Duration::from_secs(3600);
        assert_eq!(
            checker.check_motion_until(&a, &b, far),
            Some(checker.check_motion(&a, &b))
        );
        // certified motions and point robots are not cut
        let certified = SceneChecker::new(checker.robot().clone(), &[], 1e-6).unwrap();
        assert_eq!(
            certified.check_motion_until(&a, &b, past),
            Some(MotionCheck::Valid)
        );
    }

    #[test]
    fn fast_arm_check_agrees_with_general_path() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut hits, mut total) = (0, 0);
        for case in 0..120 {
            let checker = random_case(&mut rng, case % 10 == 0);
            let n = checker.robot().dof();
            for _ in 0..400 {
                let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.2..3.2)).collect();
                let fast = checker.collides(&q);
                assert_eq!(fast, checker.hit(&q).is_some(), "case {case}, q {q:?}");
                hits += fast as usize;
                total += 1;
            }
            // ill-formed input collides with nothing in particular, never panics
            assert!(checker.collides(&vec![f64::NAN; n]));
            assert!(checker.collides(&vec![0.0; n + 1]));
        }
        // both answers are well represented
        assert!(
            hits > total / 10 && hits < total * 9 / 10,
            "{hits} of {total}"
        );
    }

    /// A motion near a straight one certified free by `near_motion_free`: every
    /// configuration within the deviation of a point of the straight motion is free, and a
    /// deviation that reaches a colliding configuration is never certified.
    #[test]
    fn near_motions_certified_free_are_free() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let (mut certified, mut refused_at_collision) = (0, 0);
        for case in 0..200 {
            let checker = random_case(&mut rng, case % 10 == 0);
            let n = checker.robot().dof();
            let a: Vec<f64> = (0..n).map(|_| rng.random_range(-3.2..3.2)).collect();
            let b: Vec<f64> = a.iter().map(|x| x + rng.random_range(-0.3..0.3)).collect();
            let deviation: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..0.2)).collect();
            let free = checker.near_motion_free(&a, &b, &deviation).unwrap();
            // configurations in the tube: corners of the deviation box at points of the edge
            let mut tube_hit = false;
            for _ in 0..400 {
                let t: f64 = rng.random_range(0.0..=1.0);
                let q: Vec<f64> = (0..n)
                    .map(|j| {
                        let corner = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                        let along = a[j] + t * (b[j] - a[j]);
                        along + corner * deviation[j] * rng.random_range(0.0..=1.0f64).sqrt()
                    })
                    .collect();
                tube_hit |= checker.collides(&q);
            }
            if free {
                certified += 1;
                assert!(!tube_hit, "case {case}: certified, but the tube collides");
                // and the edge itself is certified too
                assert!(checker.check_motion(&a, &b).is_valid(), "case {case}");
            } else if tube_hit {
                refused_at_collision += 1;
            }
        }
        // both answers are well represented
        assert!(
            certified > 20 && refused_at_collision > 20,
            "{certified} {refused_at_collision}"
        );
    }

    #[test]
    fn fast_clearance_matches_capsule_distances() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for case in 0..60 {
            let checker = random_case(&mut rng, case % 10 == 0);
            let (Robot::PlanarArm(arm), World::Planar(w)) = (&checker.robot, &checker.world) else {
                unreachable!()
            };
            let n = arm.link_count();
            for _ in 0..50 {
                let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.2..3.2)).collect();
                let j = arm.joint_positions(&q);
                let expected = (0..n)
                    .map(|i| w.capsule_distance(&j[i], &j[i + 1], arm.link_radius()))
                    .fold(f64::INFINITY, f64::min);
                let got = checker.clearance(&q).unwrap();
                assert!(
                    got == expected || (got - expected).abs() < 1e-12,
                    "{got} {expected}"
                );
                // a positive clearance means free of obstacles
                if got > 0.0 {
                    assert!(
                        !matches!(checker.hit(&q), Some(Hit::Obstacle(_))),
                        "case {case}"
                    );
                }
            }
        }
    }

    /// The one-link arm of length 3 at the origin, sweeping from +y to -y through a box on
    /// the +x axis, whose endpoints are both free.
    fn sweep_through_box() -> (Robot, Vec<Obstacle>, [f64; 1], [f64; 1]) {
        use std::f64::consts::FRAC_PI_2;
        let arm = PlanarArm::new([0.0, 0.0], vec![3.0], 0.05, SelfCollision::Ignore).unwrap();
        let wall = Obstacle::new(Shape::Box {
            min: vec![1.0, -0.2],
            max: vec![2.0, 0.2],
        });
        (Robot::PlanarArm(arm), vec![wall], [FRAC_PI_2], [-FRAC_PI_2])
    }

    #[test]
    fn checkers_bundle_only_a_space_of_the_robots_dimension() {
        let (arm, obstacles, _, _) = sweep_through_box();
        let checker = || SceneChecker::new(arm.clone(), &obstacles, 0.01).unwrap();
        let plane = ConfigSpace::new(vec![[-3.0, 3.0]; 2], 0.01).unwrap();
        let e = SceneCheckers::new(plane, checker()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the space has 2 coordinates but the robot has 1 degree of freedom"
        );
        let line = ConfigSpace::new(vec![[-3.0, 3.0]], 0.01).unwrap();
        let bundle = SceneCheckers::new(line, checker()).unwrap();
        assert_eq!(bundle.context().space.dof(), 1);
    }

    #[test]
    fn a_resolution_that_is_not_positive_and_finite_is_refused() {
        let (arm, obstacles, a, b) = sweep_through_box();
        for bad in [0.0, -0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            match SceneChecker::new(arm.clone(), &obstacles, bad) {
                Err(CheckerError::NotPositive { what, value }) => {
                    assert_eq!(what, "resolution");
                    assert!(value.total_cmp(&bad).is_eq(), "{value} {bad}");
                }
                other => panic!("resolution {bad}: {other:?}"),
            }
        }
        let e = SceneChecker::new(arm.clone(), &obstacles, 0.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "resolution is 0, but it must be a positive finite number"
        );
        // a good resolution finds the box between the free ends, sampled and certified
        for edge_check in [ArmEdgeCheck::Sampled, ArmEdgeCheck::Certified] {
            let checker = SceneChecker::new(arm.clone(), &obstacles, 0.01)
                .unwrap()
                .with_edge_check(edge_check);
            assert!(checker.is_valid(&a) && checker.is_valid(&b) && !checker.is_valid(&[0.0]));
            assert!(!checker.check_motion(&a, &b).is_valid(), "{edge_check}");
            assert!(
                !checker.check_motion_prefix(&a, &b).is_valid(),
                "{edge_check}"
            );
        }
    }

    #[test]
    fn a_sampled_motion_of_absurdly_many_steps_is_refused_not_sampled() {
        let (arm, obstacles, a, b) = sweep_through_box();
        // 1e-300: pi / 1e-300 steps would overflow the bisection order (and never end)
        let tiny = SceneChecker::new(arm.clone(), &obstacles, 1e-300)
            .unwrap()
            .with_edge_check(ArmEdgeCheck::Sampled);
        let refused = MotionCheck::Invalid { last_valid: 0.0 };
        let free = ([0.5 * PI], [0.6 * PI]);
        assert_eq!(tiny.check_motion(&free.0, &free.1), refused);
        assert_eq!(tiny.check_motion_prefix(&free.0, &free.1), refused);
        let later = std::time::Instant::now() + std::time::Duration::from_secs(3600);
        assert_eq!(
            tiny.check_motion_until(&free.0, &free.1, later),
            Some(refused)
        );
        assert_eq!(tiny.check_motion(&a, &b), refused);
        // ends so far apart that their distance overflows: refused, not checked at the ends
        let coarse = SceneChecker::new(arm, &obstacles, 0.01)
            .unwrap()
            .with_edge_check(ArmEdgeCheck::Sampled);
        let (far_a, far_b) = ([-1e308], [1e308]);
        assert!(coarse.is_valid(&far_a) && coarse.is_valid(&far_b));
        assert_eq!(coarse.check_motion(&far_a, &far_b), refused);
        assert_eq!(coarse.check_motion_prefix(&far_a, &far_b), refused);
        // the cap: up to MAX_SAMPLED_STEPS steps are sampled, one more is refused
        let unit = SceneChecker::new(coarse.robot().clone(), &[], 1.0).unwrap();
        let cap = MAX_SAMPLED_STEPS as f64;
        assert_eq!(unit.steps(&[0.0], &[cap]), Some(MAX_SAMPLED_STEPS));
        assert_eq!(unit.steps(&[0.0], &[cap + 1.0]), None);
        assert_eq!(unit.steps(&[0.0], &[0.0]), Some(1));
        assert_eq!(unit.steps(&[0.0], &[0.5]), Some(1));
        assert_eq!(unit.steps(&[0.0], &[f64::MAX]), None);
        // ten times the steps a space allows across itself
        assert_eq!(cap, 10.0 * prm_core::space::MAX_STEPS);
    }

    #[test]
    fn no_configuration_is_reported_as_such_not_as_an_obstacle() {
        let (arm, obstacles, _, _) = sweep_through_box();
        let checker = SceneChecker::new(arm, &obstacles, 0.01).unwrap();
        let wrong = checker.first_collision(&[0.0, 0.0]).unwrap();
        assert_eq!(
            wrong,
            Collision::NotAConfiguration {
                dof: 1,
                found: 2,
                non_finite: None
            }
        );
        assert_eq!(
            wrong.to_string(),
            "no configuration of the robot: 2 coordinates, but the robot has 1 degree of freedom"
        );
        for v in [f64::NAN, f64::INFINITY] {
            let c = checker.first_collision(&[v]).unwrap();
            assert_eq!(
                c,
                Collision::NotAConfiguration {
                    dof: 1,
                    found: 1,
                    non_finite: Some(0)
                }
            );
            assert_eq!(
                c.to_string(),
                "no configuration of the robot: coordinate 1 is not a finite number"
            );
        }
        let none = checker.first_collision(&[]).unwrap();
        assert!(matches!(
            none,
            Collision::NotAConfiguration { found: 0, .. }
        ));
        // real collisions still name the obstacle
        assert_eq!(
            checker.first_collision(&[0.0]).unwrap().to_string(),
            "obstacle 1 (box)"
        );
        let point = SceneChecker::new(
            Robot::Point(crate::robot::PointRobot::new(3, 0.1).unwrap()),
            &[],
            0.01,
        )
        .unwrap();
        assert!(matches!(
            point.first_collision(&[0.0; 5]),
            Some(Collision::NotAConfiguration {
                dof: 3,
                found: 5,
                ..
            })
        ));
    }

    #[test]
    fn a_point_prefix_ends_clear_of_the_obstacle_it_stops_at() {
        use crate::dense::DenseMotionChecker;
        // a point of radius 0 straight into a box face and a disc, and along a polygon edge
        let robot = Robot::Point(crate::robot::PointRobot::new(2, 0.0).unwrap());
        let obstacles = vec![
            Obstacle::new(Shape::Box {
                min: vec![1.0, -1.0],
                max: vec![2.0, 1.0],
            }),
            Obstacle::new(Shape::Circle {
                center: [0.0, 5.0],
                radius: 1.0,
            }),
            Obstacle::new(Shape::Polygon {
                points: vec![[5.0, 5.0], [7.0, 5.0], [6.0, 7.0]],
            }),
        ];
        let checker = SceneChecker::new(robot.clone(), &obstacles, 0.01).unwrap();
        let dense = DenseMotionChecker::from_parts(robot, &obstacles, 1e-3).unwrap();
        for (a, b) in [
            ([0.0, 0.0], [3.0, 0.0]),
            ([0.0, 2.0], [0.0, 5.0]),
            ([4.0, 3.0], [6.0, 6.0]),
            ([0.3, 0.1], [1.7, 0.4]),
        ] {
            let MotionCheck::Invalid { last_valid } = checker.check_motion_prefix(&a, &b) else {
                panic!("{a:?} -> {b:?} is free");
            };
            assert!(last_valid > 0.0, "{a:?} -> {b:?}");
            let end: Vec<f64> = (0..2).map(|i| a[i] + last_valid * (b[i] - a[i])).collect();
            let margin =
                PREFIX_MARGIN * (1.0 + a.iter().chain(&b).fold(0.0f64, |m, v| m.max(v.abs())));
            let clearance = checker.clearance(&end).unwrap();
            assert!(
                clearance >= margin,
                "{a:?} -> {b:?}: clearance {clearance:e}"
            );
            assert!(clearance < 1e-6, "{a:?} -> {b:?}: backed off {clearance:e}");
            assert!(dense.is_valid(&end), "{a:?} -> {b:?}: {end:?}");
            assert!(checker.check_motion(&a, &end).is_valid());
        }
    }
}
