//! Tests of `prm ik`.
