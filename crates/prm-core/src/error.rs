//! Error types of the planner core. Messages are lowercase single sentences without a trailing
//! period; file context is added by callers.

use thiserror::Error;

/// A configuration that cannot be used: wrong dimension, not finite, or outside the limits.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The configuration has the wrong number of coordinates.
    #[error("configuration has {found} coordinates but the space has {expected}")]
    DimensionMismatch {
        /// Coordinates the space has.
        expected: usize,
        /// Coordinates given.
        found: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("coordinate {coordinate} is {value}, which is not a finite number")]
    NonFinite {
        /// Index of the coordinate (0-based).
        coordinate: usize,
        /// The value given.
        value: f64,
    },
    /// A coordinate lies outside its limits.
    #[error("coordinate {coordinate} is {value}, outside its bounds [{min}, {max}]")]
    OutOfBounds {
        /// Index of the coordinate (0-based).
        coordinate: usize,
        /// The value given.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
}

/// A configuration space that cannot be built.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum SpaceError {
    /// No bounds were given.
    #[error("the configuration space needs at least one coordinate")]
    NoCoordinates,
    /// A bound is NaN or infinite.
    #[error("bounds of coordinate {coordinate} are [{min}, {max}], which are not finite")]
    NonFiniteBound {
        /// Index of the coordinate (0-based).
        coordinate: usize,
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
    /// A lower bound is not below its upper bound.
    #[error("bounds of coordinate {coordinate} are [{min}, {max}]: the lower bound must be below the upper")]
    InvertedBound {
        /// Index of the coordinate (0-based).
        coordinate: usize,
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
    /// The resolution is not a positive finite number.
    #[error("resolution is {0}, but it must be a positive finite number")]
    BadResolution(f64),
}
