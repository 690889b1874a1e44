//! Configurations: one coordinate per degree of freedom, with a dimension known only at run time.

use std::ops::Deref;

/// A configuration `q` of the robot: one value per joint or coordinate (textbook §5.5).
///
/// The dimension is a run-time value, so the same planner serves a 2-D point robot and a
/// 7-joint arm. Hot paths take `&[f64]`; `Config` is the owned form used at API boundaries.
///
/// # Examples
/// ```
/// use prm_core::Config;
/// let q = Config::from(vec![1.0, 2.0]);
/// assert_eq!(q.dof(), 2);
/// assert_eq!(q[1], 2.0);
/// ```
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(transparent))]
pub struct Config(Vec<f64>);

impl Config {
    /// Wraps a vector of coordinates.
    pub fn new(values: Vec<f64>) -> Self {
        Self(values)
    }

    /// The number of coordinates (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.0.len()
    }

    /// The coordinates as a slice.
    pub fn as_slice(&self) -> &[f64] {
        &self.0
    }

    /// The coordinates as a mutable slice.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.0
    }

    /// Unwraps the coordinates.
    pub fn into_vec(self) -> Vec<f64> {
        self.0
    }
}

impl Deref for Config {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.0
    }
}

impl AsRef<[f64]> for Config {
    fn as_ref(&self) -> &[f64] {
        &self.0
    }
}

impl From<Vec<f64>> for Config {
    fn from(values: Vec<f64>) -> Self {
        Self(values)
    }
}

impl From<&[f64]> for Config {
    fn from(values: &[f64]) -> Self {
        Self(values.to_vec())
    }
}

impl<const N: usize> From<[f64; N]> for Config {
    fn from(values: [f64; N]) -> Self {
        Self(values.to_vec())
    }
}
