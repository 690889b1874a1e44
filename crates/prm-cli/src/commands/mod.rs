//! One module per subcommand. Each owns its clap arguments and a `run` function.
pub mod bench;
pub mod build;
pub mod ik;
pub mod info;
pub mod plan;
pub mod query;
pub mod render;
pub mod timing;
pub mod traj;
pub mod update;
