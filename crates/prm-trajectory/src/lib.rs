//! Joint-space trajectories (textbook §5.6).
#![warn(missing_docs)]
