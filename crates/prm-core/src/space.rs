//! The configuration space: joint limits, the straight-line interpolation and the collision
//! checking resolution.

use crate::error::{ConfigError, SpaceError};

/// The closed interval `[min, max]` a coordinate may take (`min == max` fixes it: the
/// coordinate keeps that value in every sample and motion).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointLimits {
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
}

impl JointLimits {
    /// The width `max - min` of the interval.
    pub fn span(&self) -> f64 {
        self.max - self.min
    }

    /// Whether `value` lies in `[min, max]`.
    pub fn contains(&self, value: f64) -> bool {
        value >= self.min && value <= self.max
    }

    /// Whether the interval is one value (`min == max`): the coordinate is fixed.
    pub fn is_fixed(&self) -> bool {
        self.min == self.max
    }
}

/// A box-shaped configuration space `Q` with a collision-checking resolution
/// (OMPL: `StateSpace` with `longestValidSegmentFraction`).
///
/// `resolution` is the largest step, in the configuration-space 2-norm, between two
/// consecutive collision checks of a sampled straight-line motion.
///
/// # Examples
/// ```
/// use prm_core::ConfigSpace;
/// let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 5.0]], 0.01).unwrap();
/// assert_eq!(space.dof(), 2);
/// assert!(space.check(&[1.0, 1.0]).is_ok());
/// assert!(space.check(&[1.0, 6.0]).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawSpace"))]
pub struct ConfigSpace {
    limits: Vec<JointLimits>,
    resolution: f64,
}

/// A [`ConfigSpace`] as stored, checked by [`ConfigSpace::new`] when read (serde).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawSpace {
    limits: Vec<JointLimits>,
    resolution: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<RawSpace> for ConfigSpace {
    type Error = SpaceError;

    fn try_from(raw: RawSpace) -> Result<Self, SpaceError> {
        ConfigSpace::new(
            raw.limits.iter().map(|l| [l.min, l.max]).collect(),
            raw.resolution,
        )
    }
}

/// Most resolution steps across a space's diagonal: a finer resolution is refused
/// ([`SpaceError::ResolutionOutOfRange`]).
pub const MAX_STEPS: f64 = 1e7;

/// The diagonals a space may have ([`SpaceError::ExtentOutOfRange`] outside): the planner
/// squares distances, and squares of up to `1e200` are finite, and of at least `1e-200`
/// (with the resolution's [`MAX_STEPS`] below them) well above the smallest float.
pub const EXTENT_RANGE: std::ops::RangeInclusive<f64> = 1e-100..=1e100;

impl ConfigSpace {
    /// Creates a space from `[min, max]` bounds per coordinate and a checking resolution.
    ///
    /// # Errors
    /// [`SpaceError`] when there are no coordinates, a bound is not finite, a lower bound is not
    /// below its upper bound, the bounds' diagonal is outside [`EXTENT_RANGE`], or the
    /// resolution is not a positive finite number within the range of
    /// [`with_resolution`](Self::with_resolution).
    pub fn new(bounds: Vec<[f64; 2]>, resolution: f64) -> Result<Self, SpaceError> {
        if bounds.is_empty() {
            return Err(SpaceError::NoCoordinates);
        }
        let mut limits = Vec::with_capacity(bounds.len());
        for (coordinate, [min, max]) in bounds.into_iter().enumerate() {
            if !min.is_finite() || !max.is_finite() {
                return Err(SpaceError::NonFiniteBound {
                    coordinate,
                    min,
                    max,
                });
            }
            if min > max {
                return Err(SpaceError::InvertedBound {
                    coordinate,
                    min,
                    max,
                });
            }
            limits.push(JointLimits { min, max });
        }
        let space = Self {
            limits,
            resolution: 1.0,
        };
        let extent = space.extent();
        if !EXTENT_RANGE.contains(&extent) {
            return Err(SpaceError::ExtentOutOfRange { extent });
        }
        space.with_resolution(resolution)
    }

    /// Number of coordinates (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.limits.len()
    }

    /// The limits of every coordinate.
    pub fn limits(&self) -> &[JointLimits] {
        &self.limits
    }

    /// The collision-checking resolution (largest 2-norm step between checks).
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// A copy of this space with another resolution.
    ///
    /// # Errors
    /// [`SpaceError::BadResolution`] when `resolution` is not a positive finite number;
    /// [`SpaceError::ResolutionOutOfRange`] when it is not below the space's diagonal (every
    /// motion would be checked at its ends only) or below a ten-millionth of it
    /// ([`MAX_STEPS`] checks across the space: one motion check would take seconds to
    /// years).
    pub fn with_resolution(&self, resolution: f64) -> Result<Self, SpaceError> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(SpaceError::BadResolution(resolution));
        }
        let extent = self.extent();
        let (min, max) = (extent / MAX_STEPS, extent);
        if !(min..max).contains(&resolution) {
            return Err(SpaceError::ResolutionOutOfRange {
                resolution,
                min,
                max,
            });
        }
        Ok(Self {
            limits: self.limits.clone(),
            resolution,
        })
    }

    /// Length of the diagonal of the bounding box (the largest possible 2-norm distance),
    /// computed without overflow or underflow of the squares (infinite only when a span or
    /// the diagonal itself overflows).
    pub fn extent(&self) -> f64 {
        let largest = self
            .limits
            .iter()
            .map(JointLimits::span)
            .fold(0.0, f64::max);
        if !(largest.is_finite() && largest > 0.0) {
            return largest;
        }
        largest
            * self
                .limits
                .iter()
                .map(|l| (l.span() / largest).powi(2))
                .sum::<f64>()
                .sqrt()
    }

    /// Checks that `q` has the right dimension, finite values and lies within the limits.
    ///
    /// # Errors
    /// [`ConfigError`] naming the first coordinate at fault.
    pub fn check(&self, q: &[f64]) -> Result<(), ConfigError> {
        self.check_dimension(q)?;
        for (coordinate, (&value, limits)) in q.iter().zip(&self.limits).enumerate() {
            if !value.is_finite() {
                return Err(ConfigError::NonFinite { coordinate, value });
            }
            if !limits.contains(value) {
                return Err(ConfigError::OutOfBounds {
                    coordinate,
                    value,
                    min: limits.min,
                    max: limits.max,
                });
            }
        }
        Ok(())
    }

    /// Checks only that `q` has [`dof`](Self::dof) coordinates.
    ///
    /// # Errors
    /// [`ConfigError::DimensionMismatch`].
    pub fn check_dimension(&self, q: &[f64]) -> Result<(), ConfigError> {
        if q.len() != self.dof() {
            return Err(ConfigError::DimensionMismatch {
                expected: self.dof(),
                found: q.len(),
            });
        }
        Ok(())
    }

    /// Whether `q` lies within the limits (no dimension check beyond the zip).
    pub fn contains(&self, q: &[f64]) -> bool {
        q.len() == self.dof() && q.iter().zip(&self.limits).all(|(&v, l)| l.contains(v))
    }

    /// Clamps every coordinate of `q` into its limits.
    pub fn clamp(&self, q: &mut [f64]) {
        for (v, l) in q.iter_mut().zip(&self.limits) {
            *v = v.clamp(l.min, l.max);
        }
    }

    /// The 2-norm distance between `a` and `b` in configuration space.
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    }

    /// Writes the point `a + t (b - a)` of the straight line from `a` to `b` into `out`.
    pub fn interpolate_into(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
            *o = x + t * (y - x);
        }
    }

    /// The point `a + t (b - a)` of the straight line from `a` to `b`.
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
        let mut out = vec![0.0; a.len()];
        self.interpolate_into(a, b, t, &mut out);
        out
    }

    /// Number of equal steps, each at most [`resolution`](Self::resolution) long, that the
    /// straight line from `a` to `b` is split into for sampled checking (at least 1).
    ///
    /// Meaningless for an end that is not finite (1 for a NaN distance, `usize::MAX` for an
    /// infinite one): [`StraightLine`](crate::StraightLine) finds such a motion invalid
    /// without sampling it.
    pub fn steps(&self, a: &[f64], b: &[f64]) -> usize {
        let d = self.distance(a, b);
        ((d / self.resolution).ceil() as usize).max(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "serde")]
    #[test]
    fn stored_spaces_are_checked_when_read() {
        let space = ConfigSpace::new(vec![[0.0, 10.0], [-1.0, 1.0]], 0.01).unwrap();
        let text = serde_json::to_string(&space).unwrap();
        assert_eq!(serde_json::from_str::<ConfigSpace>(&text).unwrap(), space);
        for (bad, says) in [
            (
                r#"{"limits":[],"resolution":0.1}"#,
                "at least one coordinate",
            ),
            (
                r#"{"limits":[{"min":1.0,"max":0.0}],"resolution":0.1}"#,
                "the lower bound must not be above",
            ),
            (
                r#"{"limits":[{"min":0.0,"max":1e200}],"resolution":1.0}"#,
                "diagonal",
            ),
            (
                r#"{"limits":[{"min":0.0,"max":1.0}],"resolution":-1.0}"#,
                "positive",
            ),
        ] {
            let e = serde_json::from_str::<ConfigSpace>(bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn rejects_bad_bounds() {
        assert!(matches!(
            ConfigSpace::new(vec![], 0.1),
            Err(SpaceError::NoCoordinates)
        ));
        assert!(matches!(
            ConfigSpace::new(vec![[1.0, 0.0]], 0.1),
            Err(SpaceError::InvertedBound { coordinate: 0, .. })
        ));
        // equal bounds fix a coordinate; all of them fixed leave nothing to plan in
        let fixed = ConfigSpace::new(vec![[0.0, 1.0], [0.5, 0.5]], 0.1).unwrap();
        assert!(fixed.limits()[1].is_fixed() && !fixed.limits()[0].is_fixed());
        assert!(fixed.contains(&[0.3, 0.5]) && !fixed.contains(&[0.3, 0.6]));
        assert!(matches!(
            ConfigSpace::new(vec![[0.5, 0.5]], 0.1),
            Err(SpaceError::ExtentOutOfRange { extent: 0.0 })
        ));
        assert!(matches!(
            ConfigSpace::new(vec![[0.0, 1.0], [0.0, f64::NAN]], 0.1),
            Err(SpaceError::NonFiniteBound { coordinate: 1, .. })
        ));
        assert!(matches!(
            ConfigSpace::new(vec![[0.0, 1.0]], 0.0),
            Err(SpaceError::BadResolution(_))
        ));
        // a resolution of the whole space or more, or finer than 1e7 steps across it
        let square = || vec![[0.0, 3.0], [0.0, 4.0]];
        for r in [5.0, 100.0, 4.9e-7, 1e-300] {
            assert!(
                matches!(
                    ConfigSpace::new(square(), r),
                    Err(SpaceError::ResolutionOutOfRange { min, max, .. })
                        if (min - 5e-7).abs() < 1e-18 && max == 5.0
                ),
                "{r}"
            );
        }
        // diagonals whose squares overflow or underflow: refused, with the true diagonal
        for (bounds, extent) in [
            (vec![[0.0, 1e200]], 1e200),
            (vec![[0.0, 1.7e308], [0.0, 1.0]], 1.7e308),
            (vec![[-1e308, 1e308]], f64::INFINITY),
            (
                vec![[1e308, f64::MAX], [-f64::MAX, f64::MAX]],
                f64::INFINITY,
            ),
            (vec![[0.0, 1e-300]], 1e-300),
            (vec![[0.0, 3e-101], [0.0, 4e-101]], 5e-101),
        ] {
            match ConfigSpace::new(bounds.clone(), 1.0) {
                Err(SpaceError::ExtentOutOfRange { extent: e }) => {
                    assert!(
                        e == extent || (e / extent - 1.0).abs() < 1e-12,
                        "{bounds:?}: {e}"
                    );
                }
                other => panic!("{bounds:?}: {other:?}"),
            }
        }
        for bounds in [
            vec![[0.0, 1e100]],
            vec![[0.0, 1e-100]],
            vec![[-1e99, 1e99]; 7],
        ] {
            let extent = ConfigSpace::new(bounds.clone(), f64::MIN_POSITIVE)
                .map(|_| ())
                .unwrap_err();
            let SpaceError::ResolutionOutOfRange { max, .. } = extent else {
                panic!("{bounds:?}: {extent:?}");
            };
            let space = ConfigSpace::new(bounds.clone(), max / 2.0).unwrap();
            assert_eq!(space.extent(), max);
            let (lo, hi): (Vec<f64>, Vec<f64>) = bounds.iter().map(|b| (b[0], b[1])).unzip();
            assert!(space.steps(&lo, &hi) <= 2, "{bounds:?}");
        }
        for r in [4.99, 0.01, 5e-7] {
            assert!(ConfigSpace::new(square(), r).is_ok(), "{r}");
        }
        let s = ConfigSpace::new(square(), 0.01).unwrap();
        assert!(s.with_resolution(6.0).is_err() && s.with_resolution(0.5).is_ok());
    }

    #[test]
    fn checks_configs() {
        let s = ConfigSpace::new(vec![[0.0, 1.0], [-1.0, 1.0]], 0.1).unwrap();
        assert!(s.check(&[0.5, 0.0]).is_ok());
        assert_eq!(
            s.check(&[0.5]),
            Err(ConfigError::DimensionMismatch {
                expected: 2,
                found: 1
            })
        );
        assert!(matches!(
            s.check(&[0.5, 2.0]),
            Err(ConfigError::OutOfBounds { coordinate: 1, .. })
        ));
        assert!(matches!(
            s.check(&[f64::INFINITY, 0.0]),
            Err(ConfigError::NonFinite { coordinate: 0, .. })
        ));
    }

    #[test]
    fn interpolates_and_counts_steps() {
        let s = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.5).unwrap();
        assert_eq!(
            s.interpolate(&[0.0, 0.0], &[2.0, 4.0], 0.25),
            vec![0.5, 1.0]
        );
        assert_eq!(s.steps(&[0.0, 0.0], &[3.0, 4.0]), 10);
        assert_eq!(s.steps(&[1.0, 1.0], &[1.0, 1.0]), 1);
    }
}
