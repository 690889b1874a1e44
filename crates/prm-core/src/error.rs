//! Error types of the planner core. Messages are lowercase single sentences without a trailing
//! period; file context is added by callers.

use thiserror::Error;

/// A number as the messages show it: in scientific notation when very large or small
/// (`1e-300` rather than its 300 zeros), else as Rust prints it.
///
/// ```
/// use prm_core::error::message_number;
/// assert_eq!(message_number(1e-300), "1e-300");
/// assert_eq!(message_number(0.25), "0.25");
/// ```
pub fn message_number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() >= 1e16 || v.abs() < 1e-4) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A configuration that cannot be used: wrong dimension, not finite, or outside the limits.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The configuration has the wrong number of coordinates.
    #[error("configuration has {found} coordinates but the space has {expected}")]
    DimensionMismatch {
        /// Coordinates the space has.
        expected: usize,
        /// Coordinates given.
        found: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("coordinate {} is {value}, which is not a finite number", coordinate + 1)]
    NonFinite {
        /// Index of the coordinate (0-based; messages number coordinates from 1).
        coordinate: usize,
        /// The value given.
        value: f64,
    },
    /// A coordinate lies outside its limits.
    #[error("coordinate {} is {value}, outside its bounds [{min}, {max}]", coordinate + 1)]
    OutOfBounds {
        /// Index of the coordinate (0-based; messages number coordinates from 1).
        coordinate: usize,
        /// The value given.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
}

/// A configuration space that cannot be built.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum SpaceError {
    /// No bounds were given.
    #[error("the configuration space needs at least one coordinate")]
    NoCoordinates,
    /// A bound is NaN or infinite.
    #[error("bounds of coordinate {} are [{min}, {max}], which are not finite", coordinate + 1)]
    NonFiniteBound {
        /// Index of the coordinate (0-based; messages number coordinates from 1).
        coordinate: usize,
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
    /// A lower bound is above its upper bound (equal bounds fix the coordinate).
    #[error(
        "bounds of coordinate {} are [{min}, {max}]: the lower bound must not be above the upper (equal bounds fix the coordinate)",
        coordinate + 1
    )]
    InvertedBound {
        /// Index of the coordinate (0-based; messages number coordinates from 1).
        coordinate: usize,
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
    /// The resolution is not a positive finite number.
    #[error("resolution is {0}, but it must be a positive finite number")]
    BadResolution(f64),
    /// The resolution is as large as the space (every motion would be checked at its ends
    /// only) or so fine that one motion check would take very long.
    #[error(
        "resolution is {}, but it must be below the space's diagonal {} (a motion across the space is checked at steps of the resolution) and at least {} (ten million steps across it)",
        message_number(*resolution),
        message_number(*max),
        message_number(*min)
    )]
    ResolutionOutOfRange {
        /// The resolution given.
        resolution: f64,
        /// The least accepted.
        min: f64,
        /// The accepted resolutions are below this (the diagonal).
        max: f64,
    },
    /// The bounds' diagonal is outside [`EXTENT_RANGE`](crate::space::EXTENT_RANGE): the
    /// squared distances of the planner would overflow to infinity (a motion check would
    /// never end) or underflow to zero (a motion would be checked at its ends only).
    #[error(
        "the bounds' diagonal is {}, but it must be between {} and {} (squared distances in the space must stay finite and above zero)",
        message_number(*extent),
        message_number(*crate::space::EXTENT_RANGE.start()),
        message_number(*crate::space::EXTENT_RANGE.end())
    )]
    ExtentOutOfRange {
        /// The diagonal of the bounds (infinite when it overflows a float).
        extent: f64,
    },
}

/// An option value that cannot be used (returned by the `validate()` methods of the option
/// structs, and by every call that takes options).
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum OptionsError {
    /// An option has a value outside its allowed range.
    #[error("option `{field}` is {value}, but {reason}")]
    InvalidOption {
        /// The option's name, as written in the TOML/JSON form of the options (the key of a
        /// scene's `[planner]` table, where it has one).
        field: &'static str,
        /// The value given, formatted.
        value: String,
        /// What the value must be, as a sentence fragment (`"it must be positive"`).
        reason: &'static str,
    },
    /// Two options that exclude each other were both given.
    #[error("options `{first}` and `{second}` cannot be given together")]
    Conflict {
        /// The first option's name.
        first: &'static str,
        /// The second option's name.
        second: &'static str,
    },
}

impl OptionsError {
    /// Shorthand for [`OptionsError::InvalidOption`].
    pub fn invalid(
        field: &'static str,
        value: impl std::fmt::Display,
        reason: &'static str,
    ) -> Self {
        OptionsError::InvalidOption {
            field,
            value: value.to_string(),
            reason,
        }
    }
}

/// A roadmap that cannot be built, grown or enhanced.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum BuildRoadmapError {
    /// The options are invalid.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// A workspace metric was chosen but the context has no workspace map.
    #[error("metric `{metric}` needs the robot's workspace reference points, but none were given")]
    WorkspaceRequired {
        /// The metric chosen.
        metric: crate::Metric,
    },
    /// The workspace map gives no coordinates to measure (no point, or points of dimension
    /// 0), or too many (more than `u32::MAX` in all).
    #[error(
        "the workspace map has {points} reference points of dimension {dim}: a workspace metric needs between 1 and {} coordinates in all",
        u32::MAX
    )]
    UnusableWorkspace {
        /// `Workspace::point_count`.
        points: usize,
        /// `Workspace::point_dim`.
        dim: usize,
    },
    /// The workspace map gives keys of another length than the roadmap's nodes have.
    #[error(
        "the roadmap's nodes have {roadmap} workspace coordinates each, but the workspace map gives {map}"
    )]
    WorkspaceMismatch {
        /// Workspace coordinates per roadmap node.
        roadmap: usize,
        /// Coordinates the map gives (`usize::MAX` when their count overflows).
        map: usize,
    },
    /// The roadmap and the configuration space have different dimensions.
    #[error("the roadmap has {roadmap} coordinates per node but the space has {space}")]
    DimensionMismatch {
        /// Coordinates per roadmap node.
        roadmap: usize,
        /// Coordinates of the space.
        space: usize,
    },
    /// No collision-free configuration was found (the whole space seems to be in collision).
    #[error(
        "no collision-free configuration found in {attempts} random samples; the free space is empty or very small"
    )]
    NoValidSamples {
        /// Samples drawn.
        attempts: u64,
    },
    /// The roadmap would exceed [`MAX_NODES`](crate::roadmap::MAX_NODES).
    #[error("the roadmap would have {nodes} nodes, more than the supported {max}")]
    TooManyNodes {
        /// Nodes requested.
        nodes: u64,
        /// Largest supported count.
        max: u64,
    },
    /// A usable node lies outside the space's bounds (a roadmap made from parts, or for
    /// other bounds): growing, enhancing or checking its edges would make motions out of the
    /// space. [`Roadmap::revalidate`](crate::Roadmap::revalidate) against the space makes
    /// such nodes invalid.
    #[error(
        "node {node} lies outside the space: its coordinate {coordinate} is {value}, out of the bounds; revalidate the roadmap against this space first"
    )]
    NodeOutOfBounds {
        /// The node's id.
        node: usize,
        /// The first coordinate out of its bounds.
        coordinate: usize,
        /// Its value.
        value: f64,
    },
}

/// Parts of a roadmap that do not fit together (see `Roadmap::from_parts`).
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum RoadmapPartsError {
    /// The options are invalid.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// The dimension is zero.
    #[error("the roadmap dimension must be at least 1")]
    ZeroDimension,
    /// The dimension, or for a workspace metric the key length or key group, is above
    /// `u32::MAX`, the largest a roadmap file stores (a dimension of `2^32 + 2` was saved cut
    /// to 32 bits, and read back as 2).
    #[error("the {what} is {value}, more than the {max} a roadmap file can store")]
    SizeTooLarge {
        /// `"dimension"`, `"key length"` or `"key group"`.
        what: &'static str,
        /// The size given.
        value: usize,
        /// The largest size supported (`u32::MAX`).
        max: usize,
    },
    /// The flat node list is not a multiple of the dimension.
    #[error("the node list has {len} values, which is not a multiple of the dimension {dof}")]
    RaggedNodes {
        /// Values in the node list.
        len: usize,
        /// The dimension.
        dof: usize,
    },
    /// The flat key list does not match the node count.
    #[error(
        "the key list has {len} values but {nodes} nodes of key length {key_len} need {expected}"
    )]
    RaggedKeys {
        /// Values in the key list.
        len: usize,
        /// Node count.
        nodes: usize,
        /// Key length per node.
        key_len: usize,
        /// Values needed.
        expected: usize,
    },
    /// A node or key coordinate is not finite.
    #[error("node {node} has a coordinate that is not a finite number")]
    NonFiniteNode {
        /// The node index.
        node: usize,
    },
    /// An edge refers to a node that does not exist.
    #[error("edge {edge} joins nodes {a} and {b}, but there are only {nodes} nodes")]
    EdgeOutOfRange {
        /// The edge index.
        edge: usize,
        /// First endpoint.
        a: u32,
        /// Second endpoint.
        b: u32,
        /// Node count.
        nodes: usize,
    },
    /// An edge weight is negative or not finite.
    #[error("edge {edge} has weight {weight}, but weights must be finite and non-negative")]
    BadEdgeWeight {
        /// The edge index.
        edge: usize,
        /// The weight given.
        weight: f64,
    },
    /// Too many nodes.
    #[error("the roadmap has {nodes} nodes, more than the supported {max}")]
    TooManyNodes {
        /// Nodes given.
        nodes: u64,
        /// Largest supported count.
        max: u64,
    },
    /// A list of node or edge states has the wrong length.
    #[error("the {what} state list has {len} entries but there are {expected} {what}s")]
    RaggedStates {
        /// `"node"` or `"edge"`.
        what: &'static str,
        /// Entries given.
        len: usize,
        /// Entries needed (or none).
        expected: usize,
    },
    /// An edge that is not [`EdgeState::Invalid`](crate::EdgeState::Invalid) joins an invalid
    /// node (every edge at an invalid node is invalid, as revalidation leaves them, so that
    /// no query passes through a node in collision).
    #[error(
        "edge {edge} is {state} but joins node {node}, which is invalid: every edge at an invalid node must be invalid"
    )]
    EdgeAtInvalidNode {
        /// Index of the edge.
        edge: usize,
        /// The invalid node it joins.
        node: u32,
        /// The edge's state (`"valid"` or `"unchecked"`).
        state: &'static str,
    },
}

/// Which end of a query is at fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Endpoint {
    /// The start configuration.
    Start,
    /// The goal configuration.
    Goal,
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

/// A query that cannot be answered because its input is bad (a well-posed query without
/// answer is `Ok(QueryOutcome::NoPath { .. })` instead).
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum QueryError {
    /// The options are invalid.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// The start configuration is malformed (dimension, NaN, out of bounds).
    #[error("start configuration is invalid: {0}")]
    StartInvalid(ConfigError),
    /// The goal configuration is malformed (dimension, NaN, out of bounds).
    #[error("goal configuration is invalid: {0}")]
    GoalInvalid(ConfigError),
    /// The start configuration is in collision.
    #[error("start configuration is in collision")]
    StartInCollision,
    /// The goal configuration is in collision.
    #[error("goal configuration is in collision")]
    GoalInCollision,
    /// A workspace metric was chosen but the context has no workspace map.
    #[error("metric `{metric}` needs the robot's workspace reference points, but none were given")]
    WorkspaceRequired {
        /// The metric of the roadmap.
        metric: crate::Metric,
    },
    /// The workspace map gives keys of another length than the roadmap's nodes have.
    #[error(
        "the roadmap's nodes have {roadmap} workspace coordinates each, but the workspace map gives {map}"
    )]
    WorkspaceMismatch {
        /// Workspace coordinates per roadmap node.
        roadmap: usize,
        /// Coordinates the map gives (`usize::MAX` when their count overflows).
        map: usize,
    },
    /// The roadmap and the configuration space have different dimensions.
    #[error("the roadmap has {roadmap} coordinates per node but the space has {space}")]
    DimensionMismatch {
        /// Coordinates per roadmap node.
        roadmap: usize,
        /// Coordinates of the space.
        space: usize,
    },
}

impl QueryError {
    /// The endpoint at fault, when the error is about one.
    pub fn endpoint(&self) -> Option<Endpoint> {
        match self {
            QueryError::StartInvalid(_) | QueryError::StartInCollision => Some(Endpoint::Start),
            QueryError::GoalInvalid(_) | QueryError::GoalInCollision => Some(Endpoint::Goal),
            _ => None,
        }
    }
}

/// A planning problem that cannot be solved because its input is bad (a well-posed problem
/// without answer is `Ok` with `PlanOutcome::NoPath`).
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The options are invalid.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// The start or goal is bad.
    #[error(transparent)]
    Query(#[from] QueryError),
    /// The roadmap cannot be built.
    #[error(transparent)]
    Build(#[from] BuildRoadmapError),
}
