//! Robots, obstacles and collision checking for prm.
#![warn(missing_docs)]
