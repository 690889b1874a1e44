//! Errors of scene loading and query validation. Messages are lowercase single sentences
//! without a trailing period, naming the file (or origin), the field and the value.

use crate::obstacle::Collision;
use thiserror::Error;

/// Formats a configuration as `(1, 2.5)`.
pub(crate) fn fmt_config(q: &[f64]) -> String {
    let parts: Vec<String> = q.iter().map(|&v| num(v)).collect();
    format!("({})", parts.join(", "))
}

/// `n` and its noun, `one` for 1 and `many` otherwise: `1 coordinate`, `3 coordinates`.
pub(crate) fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// A number as a message shows it: in scientific notation when very large or small (`1e300`
/// rather than its 301 digits), else as Rust prints it.
pub(crate) fn num(v: f64) -> String {
    prm_core::error::message_number(v)
}

/// Why a polygon obstacle was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum PolygonProblem {
    /// Fewer than three vertices.
    #[error("has {0} points, but a polygon needs at least 3")]
    TooFewPoints(usize),
    /// The vertices do not form a convex polygon (in either orientation).
    #[error("is not convex (its vertices must go around a convex polygon once, in order)")]
    NotConvex,
    /// The polygon has (almost) no area or repeats a vertex.
    #[error("is degenerate (repeated points or no area)")]
    Degenerate,
}

/// Why a [`SceneChecker`](crate::SceneChecker) or a
/// [`DenseMotionChecker`](crate::dense::DenseMotionChecker) cannot be built from the parts
/// given: the checks would answer wrongly (or never) with them.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CheckerError {
    /// The sampling resolution or step is not a positive finite number.
    #[error("{what} is {}, but it must be a positive finite number", num(*value))]
    NotPositive {
        /// `resolution` (of a [`SceneChecker`](crate::SceneChecker)) or `step` (of a
        /// [`DenseMotionChecker`](crate::dense::DenseMotionChecker)).
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// An obstacle that a [`Scene`](crate::Scene) would refuse (not finite, too large, an
    /// inverted box, a radius that is not positive, a polygon that is not convex, a shape of another
    /// dimension than the robot's workspace, a name with a control character): the same
    /// error [`Scene::new`](crate::Scene::new) gives, its origin naming the constructor.
    #[error(transparent)]
    Obstacle(LoadSceneError),
    /// A space and a checker of different dimensions bundled together.
    #[error(
        "the space has {} but the robot has {}",
        count(*space, "coordinate", "coordinates"),
        count(*robot, "degree of freedom", "degrees of freedom")
    )]
    Dimension {
        /// Coordinates of the space.
        space: usize,
        /// Degrees of freedom of the checker's robot.
        robot: usize,
    },
}

impl CheckerError {
    /// Checks the parts of a checker made by `origin` (its error messages' origin): `value`
    /// (named `what`) positive and finite, and the obstacles valid for `robot`.
    pub(crate) fn check_parts(
        origin: &str,
        (what, value): (&'static str, f64),
        robot: &crate::Robot,
        obstacles: &[crate::Obstacle],
    ) -> Result<(), Self> {
        if !(value.is_finite() && value > 0.0) {
            return Err(Self::NotPositive { what, value });
        }
        crate::scene::validate_obstacles(origin, robot.workspace_dim(), obstacles)
            .map_err(Self::Obstacle)
    }
}

/// A start or goal configuration that cannot be used with a scene.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum InvalidQueryError {
    /// Wrong number of coordinates.
    #[error(
        "{which} has {}, but the robot has {expected} degrees of freedom",
        count(*found, "coordinate", "coordinates")
    )]
    Dimension {
        /// `start` or `goal`.
        which: &'static str,
        /// The robot's degrees of freedom.
        expected: usize,
        /// Coordinates given.
        found: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("{which} coordinate {} is {value}, which is not a finite number", coordinate + 1)]
    NonFinite {
        /// `start` or `goal`.
        which: &'static str,
        /// Index of the coordinate (0-based; messages number coordinates from 1).
        coordinate: usize,
        /// The value.
        value: f64,
    },
    /// A coordinate lies outside the bounds.
    #[error(
        "{which} coordinate {} is {}, outside its bounds [{}, {}]",
        coordinate + 1,
        num(*value),
        num(*min),
        num(*max)
    )]
    OutOfBounds {
        /// `start` or `goal`.
        which: &'static str,
        /// Index of the coordinate (0-based; messages number coordinates from 1).
        coordinate: usize,
        /// The value.
        value: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// The robot at this configuration collides.
    #[error("{which} {} collides with {collision}", fmt_config(config))]
    InCollision {
        /// `start` or `goal`.
        which: &'static str,
        /// The configuration.
        config: Vec<f64>,
        /// What it collides with.
        collision: Collision,
    },
}

/// A scene that cannot be loaded: the file is missing, malformed or describes an invalid
/// scene. Every variant names the origin (the file path or the name given to
/// [`Scene::from_toml_str`](crate::Scene::from_toml_str)) and, where there is one, the field
/// (`obstacles[2].radius`) and the value at fault.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum LoadSceneError {
    /// The file cannot be read.
    #[error("cannot read {origin}: {source}")]
    Read {
        /// The path.
        origin: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file name does not end in `.toml` or `.json`.
    #[error("{origin}: unknown scene file extension '{extension}', expected .toml or .json")]
    Extension {
        /// The path.
        origin: String,
        /// The extension found (empty when there is none).
        extension: String,
    },
    /// TOML or JSON syntax error, or a value of the wrong type.
    #[error("{origin}:{line}:{column}: {message}")]
    Syntax {
        /// The origin.
        origin: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based, in characters).
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A key the schema does not know (a typo must not be silently ignored).
    #[error("{origin}:{line}:{column}: unknown key '{key}'{expected}")]
    UnknownKey {
        /// The origin.
        origin: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The unknown key.
        key: String,
        /// `, expected one of …` or empty.
        expected: String,
    },
    /// An unknown robot kind, obstacle shape, metric, sampler or connection strategy.
    #[error(
        "{origin}:{line}:{column}: {}unknown value '{value}'{expected}",
        key.as_ref().map_or_else(String::new, |k| format!("{k}: "))
    )]
    UnknownVariant {
        /// The origin.
        origin: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The key holding the value (`planner.metric`), when known.
        key: Option<String>,
        /// The unknown value.
        value: String,
        /// `, expected one of …` or empty.
        expected: String,
    },
    /// A required key is missing.
    #[error("{origin}:{line}:{column}: missing key '{key}'")]
    MissingKey {
        /// The origin.
        origin: String,
        /// Line (1-based) of the table that lacks it.
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The missing key.
        key: String,
    },
    /// A point, corner or bound has the wrong number of coordinates.
    #[error("{origin}: {field} has {}, but it needs {expected}", count(*found, "value", "values"))]
    Dimension {
        /// The origin.
        origin: String,
        /// The field, e.g. `obstacles[1].min`.
        field: String,
        /// Number of values expected.
        expected: usize,
        /// Number found.
        found: usize,
    },
    /// An obstacle shape that does not exist in the scene's dimension.
    #[error(
        "{origin}: {field} is a {shape}, which is {shape_dim}-d, but the scene is {scene_dim}-d"
    )]
    ShapeDimension {
        /// The origin.
        origin: String,
        /// The field, e.g. `obstacles[1]`.
        field: String,
        /// Shape kind.
        shape: &'static str,
        /// Dimension of that shape.
        shape_dim: usize,
        /// Dimension of the scene's workspace.
        scene_dim: usize,
    },
    /// A point robot has neither 2 nor 3 bounds.
    #[error(
        "{origin}: robot.bounds has {}, but a point robot needs 2 (planar) or 3 (spatial)",
        count(*found, "entry", "entries")
    )]
    RobotDimension {
        /// The origin.
        origin: String,
        /// Number of bounds given.
        found: usize,
    },
    /// A point robot given to [`Scene::new`](crate::Scene::new) whose dimension differs
    /// from the number of bounds.
    #[error(
        "{origin}: robot.bounds has {}, but the point robot is {dim}-d (one bound per coordinate)",
        count(*bounds, "entry", "entries")
    )]
    PointDimension {
        /// The origin.
        origin: String,
        /// Bounds given.
        bounds: usize,
        /// The point robot's dimension ([`PointRobot::dim`](crate::PointRobot::dim)).
        dim: usize,
    },
    /// A NaN or infinite number.
    #[error("{origin}: {field} is {value}, but it must be a finite number")]
    NonFinite {
        /// The origin.
        origin: String,
        /// The field.
        field: String,
        /// The value.
        value: f64,
    },
    /// A number too large for the collision checks (their squares and sums would lose all
    /// precision or overflow).
    #[error("{origin}: {field} is {value:e}, but scene numbers must lie within ±{max:e}")]
    TooLarge {
        /// The origin.
        origin: String,
        /// The field.
        field: String,
        /// The value.
        value: f64,
        /// The largest magnitude accepted ([`MAX_MAGNITUDE`](crate::MAX_MAGNITUDE)).
        max: f64,
    },
    /// A negative radius or length.
    #[error("{origin}: {field} is {value}, but a {what} must be >= 0")]
    Negative {
        /// The origin.
        origin: String,
        /// The field, e.g. `robot.radius`.
        field: String,
        /// The value.
        value: f64,
        /// `radius`, `link length` or `link radius`.
        what: &'static str,
    },
    /// A bound whose lower value is above its upper one (equal values fix the coordinate).
    #[error(
        "{origin}: {field} is [{min}, {max}], but the lower bound must not be above the upper (equal bounds fix the joint or coordinate)"
    )]
    InvertedBound {
        /// The origin.
        origin: String,
        /// The field, e.g. `robot.bounds[1]`.
        field: String,
        /// Lower value.
        min: f64,
        /// Upper value.
        max: f64,
    },
    /// A box whose `min` corner is not below its `max` corner.
    #[error(
        "{origin}: {field}.min[{coordinate}] is {min}, but it must be below max[{coordinate}] = {max}"
    )]
    InvertedBox {
        /// The origin.
        origin: String,
        /// The field, e.g. `obstacles[0]`.
        field: String,
        /// The coordinate at fault.
        coordinate: usize,
        /// `min` value.
        min: f64,
        /// `max` value.
        max: f64,
    },
    /// A planar arm without links.
    #[error("{origin}: robot.links is empty, but an arm needs at least one link")]
    NoLinks {
        /// The origin.
        origin: String,
    },
    /// A planar arm with more links than supported.
    #[error("{origin}: robot.links has {found} links, but an arm may have at most {max}")]
    TooManyLinks {
        /// The origin.
        origin: String,
        /// Links given.
        found: usize,
        /// The limit ([`MAX_LINKS`](crate::robot::MAX_LINKS)).
        max: usize,
    },
    /// An arm whose bounds count differs from its link count.
    #[error(
        "{origin}: robot.bounds has {}, but the arm has {} (one bound per joint)",
        count(*bounds, "entry", "entries"),
        count(*links, "link", "links")
    )]
    LinkCount {
        /// The origin.
        origin: String,
        /// Bounds given.
        bounds: usize,
        /// Links given.
        links: usize,
    },
    /// A count that must be at least 1 is 0 (`planner.k`, `planner.samples`, …).
    #[error("{origin}: {field} is 0, but it must be at least 1")]
    Zero {
        /// The origin.
        origin: String,
        /// The field.
        field: String,
    },
    /// A value that must be positive is not (`planner.resolution`, `planner.timeout`, an
    /// obstacle's `radius`).
    #[error("{origin}: {field} is {value}, but it must be a positive number")]
    NotPositive {
        /// The origin.
        origin: String,
        /// The field.
        field: String,
        /// The value.
        value: f64,
    },
    /// A value outside the range its meaning allows (`planner.resolution` against the size
    /// of the space).
    #[error("{origin}: {field} is {}, but {allowed}", num(*value))]
    OutOfRange {
        /// The origin.
        origin: String,
        /// The field.
        field: String,
        /// The value.
        value: f64,
        /// What is allowed, and why.
        allowed: String,
    },
    /// A name with a control character (a line break, a tab, a terminal escape), which
    /// would break the one-line messages that quote it.
    #[error(
        "{origin}: {field} contains a control character (a line break, tab or escape code), but names appear in one-line messages"
    )]
    ControlCharacter {
        /// The origin.
        origin: String,
        /// The field, e.g. `obstacles[2].name`.
        field: String,
    },
    /// A polygon obstacle that is not a proper convex polygon.
    #[error("{origin}: {field} {problem}")]
    Polygon {
        /// The origin.
        origin: String,
        /// The field, e.g. `obstacles[3].points`.
        field: String,
        /// What is wrong.
        problem: PolygonProblem,
    },
    /// The `[query]` start or goal is unusable.
    #[error("{origin}: query.{source}")]
    Query {
        /// The origin.
        origin: String,
        /// What is wrong with it.
        #[source]
        source: InvalidQueryError,
    },
}

impl InvalidQueryError {
    /// Which end is at fault: `start` or `goal`.
    pub fn which(&self) -> &'static str {
        match self {
            InvalidQueryError::Dimension { which, .. }
            | InvalidQueryError::NonFinite { which, .. }
            | InvalidQueryError::OutOfBounds { which, .. }
            | InvalidQueryError::InCollision { which, .. } => which,
        }
    }
}

impl LoadSceneError {
    /// The file or origin name the error is about.
    pub fn origin(&self) -> &str {
        use LoadSceneError::*;
        match self {
            Read { origin, .. }
            | Extension { origin, .. }
            | Syntax { origin, .. }
            | UnknownKey { origin, .. }
            | UnknownVariant { origin, .. }
            | MissingKey { origin, .. }
            | Dimension { origin, .. }
            | ShapeDimension { origin, .. }
            | RobotDimension { origin, .. }
            | PointDimension { origin, .. }
            | NonFinite { origin, .. }
            | TooLarge { origin, .. }
            | Negative { origin, .. }
            | InvertedBound { origin, .. }
            | InvertedBox { origin, .. }
            | NoLinks { origin }
            | TooManyLinks { origin, .. }
            | LinkCount { origin, .. }
            | Zero { origin, .. }
            | NotPositive { origin, .. }
            | OutOfRange { origin, .. }
            | ControlCharacter { origin, .. }
            | Polygon { origin, .. }
            | Query { origin, .. } => origin,
        }
    }
}
