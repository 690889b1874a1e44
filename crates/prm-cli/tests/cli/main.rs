//! Integration tests that run the real `prm` binary.

mod common;
mod plan;
mod traj;
