//! `prm ik`: inverse kinematics of a scene's planar arm (placeholder until implemented).

use clap::Args;

use crate::error::{CliError, CliResult};

/// Arguments of `prm ik`.
#[derive(Debug, Args)]
pub struct IkArgs {}

/// Runs `prm ik`.
pub fn run(_args: IkArgs) -> CliResult {
    Err(CliError::input("prm ik is not built yet"))
}
