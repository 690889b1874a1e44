//! HTML animation (in progress).
