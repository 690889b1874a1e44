//! Integration tests of prm-scene: shipped scenes, loader errors, loader fuzzing, exact
//! versus dense motion checks, arms, and check counting.

#[path = "../common/mod.rs"]
mod common;

mod arm;
mod certified;
mod counting;
mod errors;
mod exact_vs_dense;
mod fuzz;
mod ik;
mod parts;
mod planned;
mod scenes;
