//! One module per subcommand. Each owns its clap arguments and a `run` function.
pub mod traj;
