//! # prm-core
//!
//! The planner core of prm: multi-query probabilistic roadmaps (textbook §5.5) with no
//! dependency on any geometry library. Robots and obstacles plug in through three traits.
//!
//! Entry points:
//! - [`ConfigSpace`], [`Config`]: the space of configurations and its limits.
//! - [`Metric`], [`Workspace`], [`Distance`]: the four distance functions of Table 5.1.
//! - [`ValidityChecker`], [`LocalPlanner`], [`StraightLine`]: collision checking roles.
//! - [`PlanningContext`]: the bundle of the above that every planner call takes.
//! - [`Control`], [`Progress`], [`Termination`]: progress, cancellation and budgets.
#![warn(missing_docs)]

pub mod config;
pub mod control;
pub mod error;
pub mod metric;
pub mod neighbors;
pub mod options;
pub mod path;
pub mod plan;
pub mod roadmap;
pub mod sampling;
pub mod smooth;
pub mod space;
pub mod validity;

pub use config::Config;
pub use control::{Control, Phase, Progress, StopReason, Termination, no_progress};
pub use error::{
    BuildRoadmapError, ConfigError, Endpoint, OptionsError, PlanError, QueryError,
    RoadmapPartsError, SpaceError,
};
pub use metric::{Distance, Metric, Workspace};
pub use neighbors::{KdNeighbors, KeyMetric, LinearNeighbors, NearestNeighbors, Neighbor};
pub use options::{
    ConnectStrategy, Connection, DirectLine, EnhanceOptions, PlanOptions, QueryOptions,
    RoadmapOptions, SamplerKind, SmoothOptions,
};
pub use path::Path;
pub use plan::{PlanOutcome, PlanReport, PlanTimings, plan};
pub use roadmap::{
    EnhanceReport, GrowReport, NoPathReason, NodeId, QueryOutcome, Roadmap, RoadmapParts, Solution,
};
pub use sampling::Sampler;
pub use smooth::{SmoothReport, smooth, smooth_with};
pub use space::{ConfigSpace, JointLimits};
pub use validity::{LocalPlanner, MotionCheck, StraightLine, ValidityChecker};

/// Everything a planner call needs to know about the problem, borrowed: the space, the
/// validity checker, the local planner and (for workspace metrics) the workspace map.
///
/// The roadmap itself owns no reference to these, so a roadmap can be saved, loaded and
/// queried against a changed scene.
#[derive(Clone, Copy)]
pub struct PlanningContext<'a> {
    /// The configuration space.
    pub space: &'a ConfigSpace,
    /// The checker for single configurations.
    pub checker: &'a dyn ValidityChecker,
    /// The checker for straight motions.
    pub local_planner: &'a dyn LocalPlanner,
    /// The robot's workspace reference points, needed by the workspace metrics.
    pub workspace: Option<&'a dyn Workspace>,
}
