//! `prm traj`: joint-space trajectories from the command line (placeholder until implemented).

use clap::Args;

use crate::error::{CliError, CliResult};

/// Arguments of `prm traj`.
#[derive(Debug, Args)]
pub struct TrajArgs {}

/// Runs `prm traj`.
pub fn run(_args: TrajArgs) -> CliResult {
    Err(CliError::input("prm traj is not built yet"))
}
