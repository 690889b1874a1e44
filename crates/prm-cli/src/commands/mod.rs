//! One module per subcommand. Each owns its clap arguments and a `run` function.
pub mod bench;
pub mod ik;
pub mod plan;
pub mod render;
pub mod timing;
pub mod traj;
