//! # prm-scene
//!
//! Robots, obstacles, forward kinematics and collision checking (parry2d / parry3d) behind
//! prm-core's validity traits, plus the scene file format.
//!
//! Entry points:
//! - [`Scene`]: load with [`Scene::from_path`] (`.toml` or `.json`), [`Scene::from_toml_str`]
//!   or [`Scene::from_json_str`]; errors are [`LoadSceneError`]. Read [`Scene::robot`],
//!   [`Scene::obstacles`], [`Scene::bounds`], [`Scene::query`], [`Scene::planner`] (the
//!   optional `[planner]` settings, [`PlannerSection`]); save with [`Scene::to_toml_string`].
//!   Validate a command-line query with [`Scene::check_query`] ([`InvalidQueryError`]).
//! - [`SceneCheckers`] from [`Scene::checkers`]: owns the [`ConfigSpace`](prm_core::ConfigSpace)
//!   and the [`SceneChecker`]; [`SceneCheckers::context`] is the
//!   [`PlanningContext`](prm_core::PlanningContext) for the planner.
//! - [`SceneChecker`]: [`ValidityChecker`](prm_core::ValidityChecker) (with `clearance`),
//!   [`LocalPlanner`](prm_core::LocalPlanner) (exact swept-volume checks for point, disc and
//!   ball robots; for arms, certified edges by default or sampling at the resolution, chosen
//!   by [`ArmEdgeCheck`] through [`SceneChecker::with_edge_check`], [`Scene::checkers_with`]
//!   ([`CheckerOptions`]) or `[planner] edge_check`), [`SceneChecker::first_collision`]
//!   naming the culprit ([`Collision`]), and [`SceneChecker::checks`] counting checks
//!   ([`CheckCounts`]).
//! - [`robot`]: [`Robot`] ([`PointRobot`], [`PlanarArm`]), forward kinematics, the
//!   [`Workspace`](prm_core::Workspace) reference points, [`RobotGeometry`] for drawing, and
//!   inverse kinematics in [`robot::ik`] (two-link closed form, damped least squares).
//! - [`Obstacle`] / [`Shape`]: the obstacles as given in the file, for drawing.
//! - [`dense::DenseMotionChecker`]: an independent, slow test oracle.
//! - [`format`](mod@format): the file schema.
//! - [`input`]: reading input files as text with the scene loader's checks (a folder, not a
//!   regular file, not UTF-8), for other input files too.
//!
//! # Loading a scene and planning context
//! ```
//! use prm_scene::{Scene, prm_core::{LocalPlanner, ValidityChecker}};
//! let scene = Scene::from_path("../../scenes/narrow-passage.toml".as_ref()).unwrap();
//! let samples = scene.planner().samples.unwrap_or(1000); // flags > file > defaults
//! let checkers = scene.checkers();
//! let ctx = checkers.context(); // prm_core::PlanningContext
//! let query = scene.query().unwrap();
//! assert!(ctx.checker.is_valid(&query.start));
//! if let Err(e) = scene.check_query(&[1.0, 1.0], &[5.0, 1.0]) {
//!     assert_eq!(e.to_string(), "goal (5, 1) collides with obstacle 1 'wall-lower' (box)");
//! }
//! let _ = ctx.local_planner.check_motion(&query.start, &query.goal);
//! let counts = checkers.checker().checks();
//! assert_eq!((counts.configurations, counts.motions), (1, 1));
//! # let _ = samples;
//! ```
#![warn(missing_docs)]

mod arm;
mod broad;
pub mod checker;
mod counters;
pub mod dense;
pub mod error;
pub mod format;
mod geometry;
pub mod input;
pub mod obstacle;
mod planar;
pub mod robot;
pub mod scene;
mod spatial;
mod trig;

/// The largest magnitude of any number in a scene file (bounds, coordinates, sizes, link
/// lengths): 1e12. Squared distances of larger values lose all precision against the
/// collision checks' tolerances, and from about 1e154 they overflow to infinity, so a scene
/// holding one is refused instead of being checked wrongly.
pub const MAX_MAGNITUDE: f64 = 1e12;

pub use checker::{ArmEdgeCheck, CheckCounts, ParseEdgeCheckError, SceneChecker, SceneCheckers};
pub use error::{CheckerError, InvalidQueryError, LoadSceneError, PolygonProblem};
pub use obstacle::{Collision, Obstacle, Shape};
pub use robot::{PlanarArm, PointRobot, Robot, RobotGeometry, SelfCollision};
pub use scene::{CheckerOptions, ConnectKind, PlannerSection, Query, SamplerKind, Scene};

/// The planner core this crate implements against.
pub use prm_core;
