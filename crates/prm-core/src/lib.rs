//! # prm-core
//!
//! The planner core of prm: multi-query probabilistic roadmaps (textbook §5.5) with no
//! dependency on any geometry library. Robots and obstacles plug in through three traits.
//!
//! Entry points:
//! - [`plan()`] with [`PlanOptions`]: the whole pipeline (build, enhance, query, grow until
//!   solved or out of budget, smooth), answering [`PlanReport`] with a [`PlanOutcome`].
//! - [`Roadmap`]: [`Roadmap::build`], [`Roadmap::grow`], [`Roadmap::enhance`] (§5.5.3),
//!   [`Roadmap::query`] (on `&self`, answering a [`QueryOutcome`]), read-only accessors, and
//!   [`Roadmap::to_parts`] / [`Roadmap::from_parts`] for saving and loading.
//! - Roadmaps that last ([`roadmap::io`]): [`Roadmap::save`] / [`Roadmap::load`] (a versioned,
//!   checksummed binary file, written atomically; [`LoadRoadmapError`], [`SaveRoadmapError`]),
//!   [`roadmap::io::read_info`] (header only, [`RoadmapInfo`]); [`Roadmap::revalidate`]
//!   against a changed scene ([`RevalidateReport`], [`EdgeState`], [`NodeState`]); Lazy PRM
//!   with [`Roadmap::build_lazy`] and [`Roadmap::query_lazy`] ([`EdgeChecking`]).
//! - [`smooth()`] with [`SmoothOptions`]: random shortcuts (§5.5.4), never lengthening.
//! - [`RoadmapOptions`], [`EnhanceOptions`], [`QueryOptions`], [`SmoothOptions`]: plain option
//!   structs with `Default`, `validate()` and a TOML form ([`options`]).
//! - [`ConfigSpace`], [`Config`]: the space of configurations and its limits.
//! - [`Metric`], [`Workspace`], [`Distance`]: the four distance functions of Table 5.1.
//! - [`Sampler`] and the samplers of [`sampling`]: uniform, Gaussian, bridge test, near-node.
//! - [`NearestNeighbors`], [`KdNeighbors`], [`LinearNeighbors`]: exact nearest neighbours.
//! - [`ValidityChecker`], [`LocalPlanner`], [`StraightLine`]: collision checking roles.
//! - [`PlanningContext`]: the bundle of the above that every planner call takes.
//! - [`Control`], [`Progress`], [`Termination`]: progress, cancellation and budgets.
//!
//! Bad input is an `Err` ([`PlanError`], [`QueryError`], [`BuildRoadmapError`],
//! [`OptionsError`]); a well-posed problem without answer is `Ok` with a `NoPath` outcome and a
//! [`NoPathReason`].
//!
//! # Features
//! - `rayon` (default): sampling, neighbour searches and edge checks run in parallel. Every
//!   sample has its own random generator derived from `(seed, index)` and results are merged
//!   in index order, so the thread count never changes a roadmap.
//! - `serde` (default): serialization of options, paths, reports and [`RoadmapParts`].
//!
//! # Examples
//! ```
//! use prm_core::*;
//! let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.02).unwrap();
//! let checker = |q: &[f64]| (q[0] - 5.0).hypot(q[1] - 5.0) > 2.0;
//! let local = StraightLine::new(&space, &checker);
//! let ctx = PlanningContext { space: &space, checker: &checker, local_planner: &local, workspace: None };
//! let report = plan(&ctx, &[1.0, 5.0], &[9.0, 5.0], &PlanOptions::default().with_samples(300), &mut no_progress).unwrap();
//! assert!(report.is_found());
//! ```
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
    ConnectStrategy, Connection, DirectLine, EnhanceOptions, MAX_SAMPLES, PlanOptions,
    QueryOptions, RoadmapOptions, SamplerKind, SmoothOptions,
};
pub use path::Path;
pub use plan::{PlanOutcome, PlanReport, PlanTimings, QUERY_SHARE, plan};
pub use roadmap::{
    DEFAULT_LANDMARKS, EdgeChecking, EdgeState, EnhanceReport, GrowReport,
    HIGH_DIMENSION_LANDMARKS, Heuristic, IgnoredCache, Landmarks, LoadRoadmapError, LoadedRoadmap,
    NoPathReason, NodeId, NodeState, QueryIndex, QueryIndexDeclined, QueryOutcome, RejectedEdges,
    RevalidateReport, Roadmap, RoadmapInfo, RoadmapParts, SaveLandmarks, SaveRoadmapError,
    SavedIndex, Solution, StateCounts, landmarks_for,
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

impl std::fmt::Debug for PlanningContext<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // (the checkers and the map are the user's and need not be Debug)
        f.debug_struct("PlanningContext")
            .field("space", self.space)
            .field("workspace", &self.workspace.is_some())
            .finish_non_exhaustive()
    }
}
