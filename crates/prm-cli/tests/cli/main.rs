//! Integration tests that run the real `prm` binary.

mod bench;
mod common;
mod ik;
mod outputs;
mod pictures;
mod plan;
mod roadmap;
mod traj;
