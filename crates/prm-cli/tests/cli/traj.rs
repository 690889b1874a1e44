//! Tests of `prm traj`.
