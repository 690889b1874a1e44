//! [`Scene`]: a robot, its configuration bounds, obstacles, an optional query and planner
//! settings, loaded from a TOML or JSON file (see [`crate::format`]) and validated.

use crate::checker::{ArmEdgeCheck, SceneChecker, SceneCheckers};
use crate::error::{InvalidQueryError, LoadSceneError, PolygonProblem};
use crate::format::{self, RawObstacle, RawQuery, RawRobot, RawScene};
use crate::obstacle::{Collision, Obstacle, Shape};
use crate::planar;
use crate::robot::{MAX_LINKS, PlanarArm, PointRobot, Robot, SelfCollision};
use prm_core::{ConfigSpace, Metric, SpaceError};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Default resolution for arms, in radians of configuration-space 2-norm.
pub const DEFAULT_ARM_RESOLUTION: f64 = 0.01;

/// Default resolution for point robots, as a fraction of the bounds' diagonal (their motions
/// are checked exactly; the resolution only serves samplers and smoothing).
pub const DEFAULT_POINT_RESOLUTION_FRACTION: f64 = 1e-3;

/// Which sampler the planner should use (`[planner].sampler`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SamplerKind {
    /// Uniform sampling of the bounds.
    Uniform,
    /// Gaussian sampling (pairs straddling obstacle boundaries).
    Gaussian,
    /// Bridge-test sampling (midpoints of pairs in collision, for narrow passages).
    Bridge,
}

/// How the roadmap connects nodes (`[planner].connect`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConnectKind {
    /// Try every k-nearest pair (a graph with cycles).
    Graph,
    /// Skip pairs already in the same component (a forest).
    Forest,
}

/// The `[planner]` section: every setting optional, so the CLI can merge command-line flags
/// over these over its defaults. Validated on load (counts >= 1, samples at most
/// [`prm_core::MAX_SAMPLES`], positive durations and resolution).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSection {
    /// Number of roadmap samples (at most [`prm_core::MAX_SAMPLES`], which the roadmap
    /// options accept: a larger count is refused on load, at its line in the file).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "format::roadmap_samples"
    )]
    pub samples: Option<usize>,
    /// Neighbours tried per node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k: Option<usize>,
    /// The one random seed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Collision-checking resolution (largest configuration-space step between checks).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<f64>,
    /// Distance function.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metric: Option<Metric>,
    /// Sampler.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sampler: Option<SamplerKind>,
    /// Sample budget for building plus enhancement.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_samples: Option<u64>,
    /// Time budget in seconds (infinite: no limit; JSON, which has no infinity, writes it
    /// `"inf"`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "prm_core::options::seconds::deserialize"
    )]
    pub timeout: Option<f64>,
    /// Connection strategy.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub connect: Option<ConnectKind>,
    /// How arm motions are checked (`"sampled"` or `"certified"`; default certified). Point
    /// robots are always checked exactly; the key is accepted and ignored for them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge_check: Option<ArmEdgeCheck>,
}

impl PlannerSection {
    /// Whether no setting is given.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    fn validate(&self, origin: &str) -> Result<(), LoadSceneError> {
        let zero = |field: &str| LoadSceneError::Zero {
            origin: origin.to_string(),
            field: format!("planner.{field}"),
        };
        if self.samples == Some(0) {
            return Err(zero("samples"));
        }
        // (a file's count is refused by its parser, at its line; this is for a section made
        // in code, given to `Scene::new`): prm-core's own check, in its words
        if let Some(samples) = self.samples
            && let Err(prm_core::OptionsError::InvalidOption { reason, .. }) =
                prm_core::RoadmapOptions::default()
                    .with_samples(samples)
                    .validate()
        {
            return Err(LoadSceneError::OutOfRange {
                origin: origin.to_string(),
                field: "planner.samples".to_string(),
                value: samples as f64,
                allowed: reason.to_string(),
            });
        }
        if self.k == Some(0) {
            return Err(zero("k"));
        }
        if self.max_samples == Some(0) {
            return Err(zero("max_samples"));
        }
        // (a timeout of inf is no limit, as --timeout inf is)
        let timeout = self.timeout.filter(|&t| t != f64::INFINITY);
        for (field, value) in [("resolution", self.resolution), ("timeout", timeout)] {
            if let Some(value) = value
                && !(value.is_finite() && value > 0.0)
            {
                return Err(LoadSceneError::NotPositive {
                    origin: origin.to_string(),
                    field: format!("planner.{field}"),
                    value,
                });
            }
        }
        Ok(())
    }
}

/// Command-line overrides of the checker settings for [`Scene::checkers_with`]: `None`
/// keeps the scene file's value (or the default).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CheckerOptions {
    /// Collision-checking resolution (sampling step of arm motions, and the space's).
    pub resolution: Option<f64>,
    /// How arm motions are checked.
    pub edge_check: Option<ArmEdgeCheck>,
}

impl CheckerOptions {
    /// Options overriding only the edge check.
    pub fn with_edge_check(edge_check: ArmEdgeCheck) -> Self {
        Self {
            resolution: None,
            edge_check: Some(edge_check),
        }
    }
}

/// A start and goal configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
}

/// The one end a `[query]` gives when it gives only one.
#[derive(Clone, Debug, PartialEq)]
enum QueryEnd {
    Start(Vec<f64>),
    Goal(Vec<f64>),
}

/// A validated scene: robot, configuration bounds, obstacles, optional query, planner
/// settings.
///
/// # Examples
/// ```
/// use prm_scene::Scene;
/// let scene = Scene::from_toml_str(r#"
/// name = "tiny"
/// [robot]
/// kind = "point"
/// bounds = [[0.0, 10.0], [0.0, 10.0]]
/// radius = 0.1
/// [[obstacles]]
/// shape = "circle"
/// center = [5.0, 5.0]
/// radius = 1.0
/// [query]
/// start = [1.0, 1.0]
/// goal = [9.0, 9.0]
/// "#, "tiny.toml").unwrap();
/// assert_eq!(scene.robot().dof(), 2);
/// assert_eq!(scene.obstacles().len(), 1);
/// let again = Scene::from_toml_str(&scene.to_toml_string().unwrap(), "again").unwrap();
/// assert_eq!(again, scene);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    name: Option<String>,
    robot: Robot,
    obstacles: Vec<Obstacle>,
    query: Option<Query>,
    /// A `[query]` with one end only (`query` is `None` then): `start` or `goal`.
    query_end: Option<QueryEnd>,
    planner: PlannerSection,
    space: ConfigSpace,
}

impl Scene {
    /// Loads a scene file, TOML or JSON by its extension (`.toml`, `.json`).
    ///
    /// # Errors
    /// [`LoadSceneError`] when the file cannot be read, has another extension, does not parse,
    /// or describes an invalid scene; the error names the path.
    pub fn from_path(path: &Path) -> Result<Self, LoadSceneError> {
        let origin = path.display().to_string();
        let read_error = |source: std::io::Error| LoadSceneError::Read {
            origin: origin.clone(),
            source,
        };
        // (a folder or a pipe is refused before its extension is judged)
        crate::input::check_input_file(path, "a scene file").map_err(read_error)?;
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default();
        let json = match extension.to_ascii_lowercase().as_str() {
            "toml" => false,
            "json" => true,
            _ => {
                return Err(LoadSceneError::Extension {
                    origin: origin.clone(),
                    extension,
                });
            }
        };
        let text = crate::input::read_text_file(path, "a scene file").map_err(read_error)?;
        if json {
            Self::from_json_str(&text, &origin)
        } else {
            Self::from_toml_str(&text, &origin)
        }
    }

    /// Parses and validates a TOML scene; `origin` names it in errors (a path, or e.g.
    /// `<stdin>`).
    ///
    /// # Errors
    /// [`LoadSceneError`] with the line and column of syntax errors and unknown keys, or the
    /// field and value of invalid settings.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, LoadSceneError> {
        Self::from_raw(format::parse_toml(text, origin)?, origin)
    }

    /// Parses and validates a JSON scene with the same keys as the TOML form.
    ///
    /// # Errors
    /// As [`from_toml_str`](Self::from_toml_str).
    pub fn from_json_str(text: &str, origin: &str) -> Result<Self, LoadSceneError> {
        Self::from_raw(format::parse_json(text, origin)?, origin)
    }

    /// Builds a scene from its parts, validating them as the loader does (`origin` names the
    /// scene in errors).
    ///
    /// # Errors
    /// [`LoadSceneError`] for invalid bounds, obstacles, query or planner settings; a point
    /// robot needs one bound per coordinate ([`LoadSceneError::PointDimension`]), an arm one
    /// per link ([`LoadSceneError::LinkCount`]).
    pub fn new(
        robot: Robot,
        bounds: Vec<[f64; 2]>,
        obstacles: Vec<Obstacle>,
        query: Option<Query>,
        planner: PlannerSection,
        origin: &str,
    ) -> Result<Self, LoadSceneError> {
        // (a file's point robot takes its dimension from the bounds; this one has its own)
        if let Robot::Point(p) = &robot
            && p.dim() != bounds.len()
        {
            return Err(LoadSceneError::PointDimension {
                origin: origin.to_string(),
                bounds: bounds.len(),
                dim: p.dim(),
            });
        }
        let raw = RawScene {
            name: None,
            robot: raw_robot(&robot, &bounds),
            obstacles: obstacles.iter().map(raw_obstacle).collect(),
            query: query.map(|q| RawQuery {
                start: Some(q.start),
                goal: Some(q.goal),
            }),
            planner,
        };
        Self::from_raw(raw, origin)
    }

    /// The same scene with another name.
    pub fn with_name(mut self, name: Option<String>) -> Self {
        self.name = name;
        self
    }

    fn from_raw(raw: RawScene, origin: &str) -> Result<Self, LoadSceneError> {
        let o = || origin.to_string();
        let (robot, bounds_raw) = match raw.robot {
            RawRobot::Point { bounds, radius } => {
                let dim = bounds.len();
                if !(dim == 2 || dim == 3) {
                    return Err(LoadSceneError::RobotDimension {
                        origin: o(),
                        found: dim,
                    });
                }
                check_nonneg(origin, "robot.radius", radius, "radius")?;
                let robot =
                    PointRobot::new(dim, radius).ok_or_else(|| LoadSceneError::NonFinite {
                        origin: o(),
                        field: "robot.radius".into(),
                        value: radius,
                    })?;
                (Robot::Point(robot), bounds)
            }
            RawRobot::PlanarArm {
                bounds,
                base,
                links,
                link_radius,
                self_collision,
            } => {
                if links.is_empty() {
                    return Err(LoadSceneError::NoLinks { origin: o() });
                }
                if links.len() > MAX_LINKS {
                    return Err(LoadSceneError::TooManyLinks {
                        origin: o(),
                        found: links.len(),
                        max: MAX_LINKS,
                    });
                }
                for (i, &l) in links.iter().enumerate() {
                    check_nonneg(origin, &format!("robot.links[{i}]"), l, "link length")?;
                }
                check_nonneg(origin, "robot.link_radius", link_radius, "link radius")?;
                let base = match base {
                    None => [0.0, 0.0],
                    Some(b) => point2(origin, "robot.base", &b)?,
                };
                if bounds.len() != links.len() {
                    return Err(LoadSceneError::LinkCount {
                        origin: o(),
                        bounds: bounds.len(),
                        links: links.len(),
                    });
                }
                let sc = if self_collision {
                    SelfCollision::Check
                } else {
                    SelfCollision::Ignore
                };
                let arm = PlanarArm::new(base, links, link_radius, sc)
                    .ok_or_else(|| LoadSceneError::NoLinks { origin: o() })?;
                (Robot::PlanarArm(arm), bounds)
            }
        };
        // bounds
        let mut bounds = Vec::with_capacity(bounds_raw.len());
        for (i, b) in bounds_raw.iter().enumerate() {
            let field = format!("robot.bounds[{i}]");
            if b.len() != 2 {
                return Err(LoadSceneError::Dimension {
                    origin: o(),
                    field,
                    expected: 2,
                    found: b.len(),
                });
            }
            for (j, &v) in b.iter().enumerate() {
                check_finite(origin, &format!("{field}[{j}]"), v)?;
            }
            if b[0] > b[1] {
                return Err(LoadSceneError::InvertedBound {
                    origin: o(),
                    field,
                    min: b[0],
                    max: b[1],
                });
            }
            bounds.push([b[0], b[1]]);
        }
        // obstacles
        let dim = robot.workspace_dim();
        let mut obstacles = Vec::with_capacity(raw.obstacles.len());
        for (i, ob) in raw.obstacles.into_iter().enumerate() {
            obstacles.push(obstacle(origin, i, dim, ob)?);
        }
        // planner and space
        raw.planner.validate(origin)?;
        let resolution = raw
            .planner
            .resolution
            .unwrap_or_else(|| default_resolution(&robot, &bounds));
        let space = ConfigSpace::new(bounds, resolution).map_err(|e| space_error(origin, e))?;
        plain_name(origin, "name", raw.name.as_deref())?;
        let mut scene = Scene {
            name: raw.name,
            robot,
            obstacles,
            query: None,
            query_end: None,
            planner: raw.planner,
            space,
        };
        if let Some(q) = raw.query {
            // only the form here (dimension, finite values): bounds and collisions are
            // checked where the query is used (`check_query`), so that a scene whose
            // obstacles moved onto its old start still loads for building, revalidating or
            // queries given other ends
            let form = |which, q: &[f64]| {
                scene
                    .check_end_form(which, q)
                    .map_err(|source| LoadSceneError::Query {
                        origin: o(),
                        source,
                    })
            };
            for (which, end) in [("start", &q.start), ("goal", &q.goal)] {
                if let Some(end) = end {
                    form(which, end)?;
                }
            }
            match (q.start, q.goal) {
                (Some(start), Some(goal)) => scene.query = Some(Query { start, goal }),
                (Some(start), None) => scene.query_end = Some(QueryEnd::Start(start)),
                (None, Some(goal)) => scene.query_end = Some(QueryEnd::Goal(goal)),
                (None, None) => {}
            }
        }
        Ok(scene)
    }

    /// The scene's name, if the file gave one.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The obstacles, in file order (their indices are the ones collisions report).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The `[query]`, if any: of the robot's dimension and finite, but not checked against
    /// the bounds or the obstacles, which [`check_query`](Self::check_query) does where it
    /// is used (a scene whose obstacles moved onto its old start still loads).
    pub fn query(&self) -> Option<&Query> {
        self.query.as_ref()
    }

    /// The `[query]` start, whether or not the file gave a goal too (a `[query]` may give
    /// one end, the command line the other); checked like [`query`](Self::query).
    pub fn query_start(&self) -> Option<&[f64]> {
        match (&self.query, &self.query_end) {
            (Some(q), _) => Some(&q.start),
            (None, Some(QueryEnd::Start(q))) => Some(q),
            _ => None,
        }
    }

    /// The `[query]` goal, whether or not the file gave a start too; see
    /// [`query_start`](Self::query_start).
    pub fn query_goal(&self) -> Option<&[f64]> {
        match (&self.query, &self.query_end) {
            (Some(q), _) => Some(&q.goal),
            (None, Some(QueryEnd::Goal(q))) => Some(q),
            _ => None,
        }
    }

    /// The `[planner]` settings (all optional).
    pub fn planner(&self) -> &PlannerSection {
        &self.planner
    }

    /// The configuration bounds `[lo, hi]` per coordinate.
    pub fn bounds(&self) -> Vec<[f64; 2]> {
        self.space.limits().iter().map(|l| [l.min, l.max]).collect()
    }

    /// The configuration space: the bounds and the resolution of `[planner].resolution`, or
    /// the default ([`DEFAULT_ARM_RESOLUTION`] for arms, [`DEFAULT_POINT_RESOLUTION_FRACTION`]
    /// of the bounds' diagonal for point robots).
    pub fn space(&self) -> &ConfigSpace {
        &self.space
    }

    /// A collision checker for this scene at the space's resolution, checking arm motions
    /// as `[planner] edge_check` says (default [`ArmEdgeCheck::Certified`]).
    pub fn checker(&self) -> SceneChecker {
        SceneChecker::from_valid(self.robot.clone(), &self.obstacles, self.space.resolution())
            .with_edge_check(self.planner.edge_check.unwrap_or_default())
    }

    /// The space and checker with command-line overrides: each [`CheckerOptions`] field
    /// that is `Some` replaces the scene file's setting (flag > file > default).
    ///
    /// # Errors
    /// [`SpaceError::BadResolution`] when the resolution is not a positive finite number,
    /// [`SpaceError::ResolutionOutOfRange`] when it is out of proportion with the space.
    ///
    /// # Examples
    /// ```
    /// use prm_scene::{ArmEdgeCheck, CheckerOptions, Scene};
    /// let scene = Scene::from_path("../../scenes/arm7.toml".as_ref()).unwrap();
    /// let options = CheckerOptions {
    ///     edge_check: Some(ArmEdgeCheck::Sampled),
    ///     ..CheckerOptions::default()
    /// };
    /// let checkers = scene.checkers_with(&options).unwrap();
    /// assert_eq!(checkers.checker().edge_check(), ArmEdgeCheck::Sampled);
    /// assert_eq!(checkers.space().resolution(), 0.01);
    /// ```
    pub fn checkers_with(&self, options: &CheckerOptions) -> Result<SceneCheckers, SpaceError> {
        let resolution = options.resolution.unwrap_or(self.space.resolution());
        let space = self.space.with_resolution(resolution)?;
        let edge_check = options
            .edge_check
            .or(self.planner.edge_check)
            .unwrap_or_default();
        // (the resolution passed the space's check above)
        let checker = SceneChecker::from_valid(self.robot.clone(), &self.obstacles, resolution)
            .with_edge_check(edge_check);
        Ok(SceneCheckers::from_valid(space, checker))
    }

    /// The space and checker bundled, ready for [`SceneCheckers::context`].
    pub fn checkers(&self) -> SceneCheckers {
        SceneCheckers::from_valid(self.space.clone(), self.checker())
    }

    /// As [`checkers`](Self::checkers) with another resolution (a command-line override).
    ///
    /// # Errors
    /// [`SpaceError::BadResolution`] when `resolution` is not a positive finite number,
    /// [`SpaceError::ResolutionOutOfRange`] when it is out of proportion with the space.
    pub fn checkers_with_resolution(&self, resolution: f64) -> Result<SceneCheckers, SpaceError> {
        self.checkers_with(&CheckerOptions {
            resolution: Some(resolution),
            edge_check: None,
        })
    }

    /// What the robot at `q` collides with, if anything (see
    /// [`SceneChecker::first_collision`]).
    ///
    /// Each call builds a new [`SceneChecker`] (the broad phase and, for arms, the
    /// collision kernel), which can cost far more than the check itself: for many
    /// configurations, build one with [`checker`](Self::checker) and call its
    /// [`first_collision`](SceneChecker::first_collision).
    pub fn first_collision(&self, q: &[f64]) -> Option<Collision> {
        self.checker().first_collision(q)
    }

    /// Checks a start and goal: dimension, finite values, inside the bounds, collision-free.
    ///
    /// # Errors
    /// [`InvalidQueryError`] naming `start` or `goal`, the coordinate, and for collisions the
    /// obstacle: `goal (9, 9) collides with obstacle 2 'wall' (box)`.
    ///
    /// Each call builds a new [`SceneChecker`] for the collision test, as
    /// [`first_collision`](Self::first_collision) does: to check many queries, build one
    /// with [`checker`](Self::checker) and test the ends with it (after checking their
    /// dimension and bounds against [`space`](Self::space)).
    pub fn check_query(&self, start: &[f64], goal: &[f64]) -> Result<(), InvalidQueryError> {
        self.check_query_form(start, goal)?;
        let checker = self.checker();
        for (which, q) in [("start", start), ("goal", goal)] {
            for (coordinate, (&value, l)) in q.iter().zip(self.space.limits()).enumerate() {
                if !l.contains(value) {
                    return Err(InvalidQueryError::OutOfBounds {
                        which,
                        coordinate,
                        value,
                        min: l.min,
                        max: l.max,
                    });
                }
            }
            if let Some(collision) = checker.first_collision(q) {
                return Err(InvalidQueryError::InCollision {
                    which,
                    config: q.to_vec(),
                    collision,
                });
            }
        }
        Ok(())
    }

    /// The part of [`check_query`](Self::check_query) a scene file's `[query]` must pass to
    /// load: the dimension and finite values.
    fn check_query_form(&self, start: &[f64], goal: &[f64]) -> Result<(), InvalidQueryError> {
        self.check_end_form("start", start)?;
        self.check_end_form("goal", goal)
    }

    /// [`check_query_form`](Self::check_query_form) for one end, `which` (`start`, `goal`).
    fn check_end_form(&self, which: &'static str, q: &[f64]) -> Result<(), InvalidQueryError> {
        let dof = self.robot.dof();
        if q.len() != dof {
            return Err(InvalidQueryError::Dimension {
                which,
                expected: dof,
                found: q.len(),
            });
        }
        if let Some((coordinate, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(InvalidQueryError::NonFinite {
                which,
                coordinate,
                value,
            });
        }
        Ok(())
    }

    fn to_raw(&self) -> RawScene {
        RawScene {
            name: self.name.clone(),
            robot: raw_robot(&self.robot, &self.bounds()),
            obstacles: self.obstacles.iter().map(raw_obstacle).collect(),
            query: (self.query.is_some() || self.query_end.is_some()).then(|| RawQuery {
                start: self.query_start().map(<[f64]>::to_vec),
                goal: self.query_goal().map(<[f64]>::to_vec),
            }),
            planner: self.planner.clone(),
        }
    }

    /// The scene in the TOML file format; loading it gives back an equal scene.
    ///
    /// # Errors
    /// Only when a value has no TOML form (a seed above `i64::MAX`).
    pub fn to_toml_string(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(&self.to_raw())
    }

    /// The scene in the JSON file format (pretty-printed).
    ///
    /// # Errors
    /// Never in practice (serde_json's error type is kept for form).
    pub fn to_json_string(&self) -> Result<String, serde_json::Error> {
        let mut value = serde_json::to_value(self.to_raw())?;
        // (serde_json writes an infinite timeout as null, which reads back as none)
        if self.planner.timeout == Some(f64::INFINITY) {
            value["planner"]["timeout"] = serde_json::Value::from("inf");
        }
        serde_json::to_string_pretty(&value)
    }
}

fn default_resolution(robot: &Robot, bounds: &[[f64; 2]]) -> f64 {
    let extent = bounds
        .iter()
        .map(|b| (b[1] - b[0]) * (b[1] - b[0]))
        .sum::<f64>()
        .sqrt();
    match robot {
        // (within the range a space accepts, for joint ranges far from radians' scale: a
        // hundredth of the diagonal at most, a millionth at least)
        Robot::PlanarArm(_) if extent.is_finite() && extent > 0.0 => {
            DEFAULT_ARM_RESOLUTION.clamp(extent * 1e-6, extent / 100.0)
        }
        Robot::PlanarArm(_) => DEFAULT_ARM_RESOLUTION,
        _ => {
            let r = extent * DEFAULT_POINT_RESOLUTION_FRACTION;
            if r.is_finite() && r > 0.0 {
                r
            } else {
                DEFAULT_ARM_RESOLUTION
            }
        }
    }
}

fn space_error(origin: &str, e: SpaceError) -> LoadSceneError {
    let origin = origin.to_string();
    match e {
        SpaceError::NonFiniteBound {
            coordinate, min, ..
        } => LoadSceneError::NonFinite {
            origin,
            field: format!("robot.bounds[{coordinate}]"),
            value: min,
        },
        SpaceError::InvertedBound {
            coordinate,
            min,
            max,
        } => LoadSceneError::InvertedBound {
            origin,
            field: format!("robot.bounds[{coordinate}]"),
            min,
            max,
        },
        SpaceError::BadResolution(value) => LoadSceneError::NotPositive {
            origin,
            field: "planner.resolution".into(),
            value,
        },
        SpaceError::ResolutionOutOfRange {
            resolution,
            min,
            max,
        } => LoadSceneError::OutOfRange {
            origin,
            field: "planner.resolution".into(),
            value: resolution,
            allowed: format!(
                "it must be below the diagonal of robot.bounds, {} (a motion across the space is checked at steps of the resolution), and at least {} (ten million steps across it)",
                crate::error::num(max),
                crate::error::num(min)
            ),
        },
        SpaceError::ExtentOutOfRange { extent } if extent == 0.0 => LoadSceneError::OutOfRange {
            origin,
            field: "the diagonal of robot.bounds".into(),
            value: extent,
            allowed: "it must be positive: every coordinate is fixed (lo = hi), so there is no motion to plan; give at least one coordinate a range".into(),
        },
        SpaceError::ExtentOutOfRange { extent } => LoadSceneError::OutOfRange {
            origin,
            field: "the diagonal of robot.bounds".into(),
            value: extent,
            allowed: format!(
                "it must be from {} to {} (the planner squares distances); rescale the scene's units",
                crate::error::num(*prm_core::space::EXTENT_RANGE.start()),
                crate::error::num(*prm_core::space::EXTENT_RANGE.end())
            ),
        },
        // NoCoordinates, and anything prm-core adds later
        _ => LoadSceneError::RobotDimension { origin, found: 0 },
    }
}

fn check_finite(origin: &str, field: &str, value: f64) -> Result<(), LoadSceneError> {
    if !value.is_finite() {
        Err(LoadSceneError::NonFinite {
            origin: origin.to_string(),
            field: field.to_string(),
            value,
        })
    } else if value.abs() > crate::MAX_MAGNITUDE {
        Err(LoadSceneError::TooLarge {
            origin: origin.to_string(),
            field: field.to_string(),
            value,
            max: crate::MAX_MAGNITUDE,
        })
    } else {
        Ok(())
    }
}

fn check_nonneg(
    origin: &str,
    field: &str,
    value: f64,
    what: &'static str,
) -> Result<(), LoadSceneError> {
    check_finite(origin, field, value)?;
    if value < 0.0 {
        return Err(LoadSceneError::Negative {
            origin: origin.to_string(),
            field: field.to_string(),
            value,
            what,
        });
    }
    Ok(())
}

/// An obstacle's radius (a circle's, a sphere's): finite and positive, as a box must have a
/// positive size and a polygon an area ([`LoadSceneError::NotPositive`] for 0 or less; a
/// disc of radius 0 is a point that blocks paths through it while drawn as nothing).
fn obstacle_radius(origin: &str, field: &str, value: f64) -> Result<(), LoadSceneError> {
    check_finite(origin, field, value)?;
    if value <= 0.0 {
        return Err(LoadSceneError::NotPositive {
            origin: origin.to_string(),
            field: field.to_string(),
            value,
        });
    }
    Ok(())
}

fn point_n(origin: &str, field: &str, p: &[f64], n: usize) -> Result<(), LoadSceneError> {
    if p.len() != n {
        return Err(LoadSceneError::Dimension {
            origin: origin.to_string(),
            field: field.to_string(),
            expected: n,
            found: p.len(),
        });
    }
    for (i, &v) in p.iter().enumerate() {
        check_finite(origin, &format!("{field}[{i}]"), v)?;
    }
    Ok(())
}

fn point2(origin: &str, field: &str, p: &[f64]) -> Result<[f64; 2], LoadSceneError> {
    point_n(origin, field, p, 2)?;
    Ok([p[0], p[1]])
}

fn point3(origin: &str, field: &str, p: &[f64]) -> Result<[f64; 3], LoadSceneError> {
    point_n(origin, field, p, 3)?;
    Ok([p[0], p[1], p[2]])
}

/// Validates `obstacles` for a robot whose workspace is `dim`-d exactly as a scene's are
/// validated on load (for the checkers built from parts), naming `origin` in the error.
pub(crate) fn validate_obstacles(
    origin: &str,
    dim: usize,
    obstacles: &[Obstacle],
) -> Result<(), LoadSceneError> {
    for (i, o) in obstacles.iter().enumerate() {
        obstacle(origin, i, dim, raw_obstacle(o))?;
    }
    Ok(())
}

fn obstacle(
    origin: &str,
    i: usize,
    dim: usize,
    raw: RawObstacle,
) -> Result<Obstacle, LoadSceneError> {
    let field = format!("obstacles[{i}]");
    let wrong_dim = |shape: &'static str, shape_dim: usize| LoadSceneError::ShapeDimension {
        origin: origin.to_string(),
        field: field.clone(),
        shape,
        shape_dim,
        scene_dim: dim,
    };
    let (name, shape) = match raw {
        RawObstacle::Box { name, min, max } => {
            point_n(origin, &format!("{field}.min"), &min, dim)?;
            point_n(origin, &format!("{field}.max"), &max, dim)?;
            for c in 0..dim {
                if min[c] >= max[c] {
                    return Err(LoadSceneError::InvertedBox {
                        origin: origin.to_string(),
                        field,
                        coordinate: c,
                        min: min[c],
                        max: max[c],
                    });
                }
            }
            (name, Shape::Box { min, max })
        }
        RawObstacle::Circle {
            name,
            center,
            radius,
        } => {
            if dim != 2 {
                return Err(wrong_dim("circle", 2));
            }
            let center = point2(origin, &format!("{field}.center"), &center)?;
            obstacle_radius(origin, &format!("{field}.radius"), radius)?;
            (name, Shape::Circle { center, radius })
        }
        RawObstacle::Sphere {
            name,
            center,
            radius,
        } => {
            if dim != 3 {
                return Err(wrong_dim("sphere", 3));
            }
            let center = point3(origin, &format!("{field}.center"), &center)?;
            obstacle_radius(origin, &format!("{field}.radius"), radius)?;
            (name, Shape::Sphere { center, radius })
        }
        RawObstacle::Polygon { name, points } => {
            if dim != 2 {
                return Err(wrong_dim("polygon", 2));
            }
            let pfield = format!("{field}.points");
            let mut pts = Vec::with_capacity(points.len());
            for (j, p) in points.iter().enumerate() {
                pts.push(point2(origin, &format!("{pfield}[{j}]"), p)?);
            }
            check_convex(&pts).map_err(|problem| LoadSceneError::Polygon {
                origin: origin.to_string(),
                field: pfield,
                problem,
            })?;
            (name, Shape::Polygon { points: pts })
        }
    };
    plain_name(origin, &format!("{field}.name"), name.as_deref())?;
    Ok(Obstacle { name, shape })
}

/// Refuses a name with a control character ([`LoadSceneError::ControlCharacter`]).
fn plain_name(origin: &str, field: &str, name: Option<&str>) -> Result<(), LoadSceneError> {
    if name.is_some_and(|n| n.chars().any(char::is_control)) {
        return Err(LoadSceneError::ControlCharacter {
            origin: origin.to_string(),
            field: field.to_string(),
        });
    }
    Ok(())
}

/// Checks that `points` go once around a strictly convex polygon with positive area
/// (collinear intermediate vertices are allowed).
pub(crate) fn check_convex(points: &[[f64; 2]]) -> Result<(), PolygonProblem> {
    let n = points.len();
    if n < 3 {
        return Err(PolygonProblem::TooFewPoints(n));
    }
    let scale = points
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1.0);
    let eps = 1e-12 * scale * scale;
    let area = planar::signed_area(points);
    if area.abs() <= eps {
        return Err(PolygonProblem::Degenerate);
    }
    let sign = area.signum();
    let mut turning = 0.0;
    for i in 0..n {
        let (a, b, c) = (points[i], points[(i + 1) % n], points[(i + 2) % n]);
        let e1 = [b[0] - a[0], b[1] - a[1]];
        let e2 = [c[0] - b[0], c[1] - b[1]];
        if e1 == [0.0, 0.0] {
            return Err(PolygonProblem::Degenerate);
        }
        let cross = e1[0] * e2[1] - e1[1] * e2[0];
        let dot = e1[0] * e2[0] + e1[1] * e2[1];
        if cross * sign < -eps {
            return Err(PolygonProblem::NotConvex);
        }
        turning += cross.atan2(dot);
    }
    // a convex polygon turns exactly once; a star polygon turns twice or more
    if (turning.abs() - std::f64::consts::TAU).abs() > 1e-6 {
        return Err(PolygonProblem::NotConvex);
    }
    if planar::convex_polygon(points).is_none() {
        return Err(PolygonProblem::Degenerate);
    }
    Ok(())
}

fn raw_robot(robot: &Robot, bounds: &[[f64; 2]]) -> RawRobot {
    let bounds = bounds.iter().map(|b| b.to_vec()).collect();
    match robot {
        Robot::Point(p) => RawRobot::Point {
            bounds,
            radius: p.radius(),
        },
        Robot::PlanarArm(a) => RawRobot::PlanarArm {
            bounds,
            base: Some(a.base().to_vec()),
            links: a.links().to_vec(),
            link_radius: a.link_radius(),
            self_collision: a.self_collision() == SelfCollision::Check,
        },
    }
}

fn raw_obstacle(o: &Obstacle) -> RawObstacle {
    let name = o.name.clone();
    match &o.shape {
        Shape::Box { min, max } => RawObstacle::Box {
            name,
            min: min.clone(),
            max: max.clone(),
        },
        Shape::Circle { center, radius } => RawObstacle::Circle {
            name,
            center: center.to_vec(),
            radius: *radius,
        },
        Shape::Sphere { center, radius } => RawObstacle::Sphere {
            name,
            center: center.to_vec(),
            radius: *radius,
        },
        Shape::Polygon { points } => RawObstacle::Polygon {
            name,
            points: points.iter().map(|p| p.to_vec()).collect(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convexity() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(check_convex(&sq), Ok(()));
        let mut cw = sq;
        cw.reverse();
        assert_eq!(check_convex(&cw), Ok(()));
        assert_eq!(check_convex(&sq[..2]), Err(PolygonProblem::TooFewPoints(2)));
        let dart = [[0.0, 0.0], [2.0, 1.0], [0.0, 2.0], [0.5, 1.0]];
        assert_eq!(check_convex(&dart), Err(PolygonProblem::NotConvex));
        let line = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]];
        assert_eq!(check_convex(&line), Err(PolygonProblem::Degenerate));
        // a pentagram: every turn has the same sign, but it winds twice
        let star: Vec<[f64; 2]> = (0..5)
            .map(|i| {
                let a = std::f64::consts::TAU * (2 * i) as f64 / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        assert_eq!(check_convex(&star), Err(PolygonProblem::NotConvex));
        let dup = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        assert_eq!(check_convex(&dup), Err(PolygonProblem::Degenerate));
    }
}
