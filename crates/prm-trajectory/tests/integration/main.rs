//! Integration tests of prm-trajectory: textbook worked examples (exact values) and
//! property tests acting as oracles (boundary conditions, continuity, limits, minimality).
#![allow(clippy::needless_range_loop)] // index loops over joints read clearer in tests

mod common;
mod multi_joint;
mod path;
mod point_to_point;
mod start_time;
mod textbook;
mod via;
