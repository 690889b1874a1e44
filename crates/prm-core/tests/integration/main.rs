//! Integration tests of prm-core: toy 2-D scenes with exact and sampled local planners, checked
//! against independent oracles.

#[path = "../common/mod.rs"]
mod common;

mod build;
mod determinism;
mod enhance;
mod hierarchy;
mod io;
mod landmarks;
mod motion;
mod neighbors;
mod parts;
mod plan;
mod query;
mod rejected;
mod smooth;
