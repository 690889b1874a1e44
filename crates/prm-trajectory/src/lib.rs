//! # prm-trajectory
//!
//! Joint-space trajectories (textbook §5.6): a path says where the robot goes, a trajectory
//! says when. Depends on no other prm crate.
//!
//! Entry points:
//! - Point-to-point profiles for one joint, all implementing [`Profile`] (`duration()`,
//!   `sample(t) -> JointState<f64>`, `extrema()`):
//!   [`Cubic`] (eq. 5.37–5.45), [`Quintic`] (eq. 5.55), [`Lspb`] (eq. 5.57–5.73, from a cruise
//!   speed or an acceleration) and [`BangBang`] (minimum time under [`Limits`], with
//!   non-zero start and end velocities). All convert into the general [`Piecewise`].
//! - [`JointTrajectory`]: one profile per joint over a common interval;
//!   [`JointTrajectory::minimum_time`] synchronises joints by [`Synchronization`].
//! - [`ViaPoints`]: one polynomial, cubic splines ([`SplineEnds`]), piecewise cubics and
//!   quintics, LSPB through via points ([`ViaLspb`]).
//! - [`time_path`] / [`time_path_with`]: time a configuration-space path under per-joint
//!   limits, stopping at waypoints or blending within a tolerance ([`PathTiming`]), with
//!   guarded [`Zone`]s; returns a [`TimedPath`].
//! - [`TrajectoryError`]: the one error type.
//!
//! Every constructor is fallible and validates its input (finite numbers, `tf > t0`,
//! positive limits), and so do [`Piecewise::shifted`] and [`JointTrajectory::new`], which
//! takes a caller's laws (finite times and values, a span whose duration is finite);
//! nothing here panics on user input.
//!
//! # Examples
//! ```
//! use prm_trajectory::{Limits, PathTiming, Profile, Cubic, time_path};
//! let c = Cubic::rest_to_rest(10.0, 20.0, 0.0, 1.0)?;
//! assert_eq!(c.sample(0.5).position, 15.0);
//!
//! let path = vec![vec![0.0, 0.0], vec![1.0, 0.5], vec![2.0, 0.0]];
//! let timed = time_path(&path, &[Limits::new(1.0, 2.0)], PathTiming::Blended { tolerance: 0.05 })?;
//! for (t, s) in timed.sample_evenly(5)? {
//!     assert!(t >= 0.0 && s.position.len() == 2);
//! }
//! # Ok::<(), prm_trajectory::TrajectoryError>(())
//! ```
#![warn(missing_docs)]

pub mod bang_bang;
pub mod cubic;
pub mod error;
pub mod joint_trajectory;
pub mod lspb;
pub mod path;
pub mod piecewise;
pub mod profile;
pub mod quintic;
pub mod via;

pub use bang_bang::{BangBang, Phase};
pub use cubic::Cubic;
pub use error::TrajectoryError;
pub use joint_trajectory::{JointTrajectory, MAX_SAMPLES, Synchronization, SynchronizedMotion};
pub use lspb::Lspb;
pub use path::{PathOptions, PathTiming, TimedPath, Zone, path_length, time_path, time_path_with};
pub use piecewise::{Piece, Piecewise};
pub use profile::{Bounds, Extrema, JointState, Limits, Profile};
pub use quintic::{Endpoint, Quintic};
pub use via::{MAX_POLYNOMIAL_POINTS, SplineEnds, ViaLspb, ViaPoints};
