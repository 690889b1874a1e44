//! Paths: polylines in configuration space, parameterised by arc length.

use crate::config::Config;
use crate::metric::Distance;
use crate::space::ConfigSpace;

/// A piecewise-straight path through configuration space: waypoints `q₀ … q_m`, stored flat.
///
/// Lengths are configuration-space Euclidean (2-norm) unless a [`Distance`] is given.
///
/// # Examples
/// ```
/// use prm_core::Path;
/// let p = Path::from_configs(&[[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]]).unwrap();
/// assert_eq!(p.len(), 3);
/// assert_eq!(p.length(), 6.0);
/// let mut q = [0.0; 2];
/// p.point_at(2.5, &mut q);
/// assert_eq!(q, [1.5, 2.0]);
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawPath"))]
pub struct Path {
    dof: usize,
    points: Vec<f64>,
}

/// A [`Path`] as stored, checked by [`Path::from_flat`] when read (serde).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawPath {
    dof: usize,
    points: Vec<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawPath> for Path {
    type Error = String;

    fn try_from(raw: RawPath) -> Result<Self, String> {
        let (dof, n) = (raw.dof, raw.points.len());
        Path::from_flat(dof, raw.points).ok_or_else(|| {
            format!(
                "a path needs dof >= 1 and a non-empty list of finite points, a multiple of dof long (dof {dof}, {n} values)"
            )
        })
    }
}

impl Path {
    /// A path from flat waypoints (`dof` values each). `None` when `dof` is 0, the list is not
    /// a multiple of `dof`, it is empty, or a value is not finite (a path's length and every
    /// motion along it must be numbers).
    pub fn from_flat(dof: usize, points: Vec<f64>) -> Option<Self> {
        if dof == 0
            || points.is_empty()
            || !points.len().is_multiple_of(dof)
            || points.iter().any(|x| !x.is_finite())
        {
            return None;
        }
        Some(Self { dof, points })
    }

    /// A path through `waypoints`. `None` when there are none, their lengths differ or are 0,
    /// or a value is not finite.
    pub fn from_configs<Q: AsRef<[f64]>>(waypoints: &[Q]) -> Option<Self> {
        let dof = waypoints.first()?.as_ref().len();
        let mut points = Vec::with_capacity(dof * waypoints.len());
        for w in waypoints {
            let w = w.as_ref();
            if w.len() != dof {
                return None;
            }
            points.extend_from_slice(w);
        }
        Self::from_flat(dof, points)
    }

    /// Coordinates per waypoint.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of waypoints.
    pub fn len(&self) -> usize {
        self.points.len() / self.dof
    }

    /// Whether there are no waypoints (never true for a constructed path).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Waypoint `i` (empty if out of range).
    pub fn waypoint(&self, i: usize) -> &[f64] {
        i.checked_mul(self.dof)
            .and_then(|from| Some(from..from.checked_add(self.dof)?))
            .and_then(|range| self.points.get(range))
            .unwrap_or(&[])
    }

    /// The waypoints in order.
    pub fn waypoints(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        self.points.chunks_exact(self.dof)
    }

    /// The first waypoint.
    pub fn start(&self) -> &[f64] {
        self.waypoint(0)
    }

    /// The last waypoint.
    pub fn end(&self) -> &[f64] {
        self.waypoint(self.len().saturating_sub(1))
    }

    /// The waypoints, flat.
    pub fn as_flat(&self) -> &[f64] {
        &self.points
    }

    /// The waypoints as owned configurations.
    pub fn to_configs(&self) -> Vec<Config> {
        self.waypoints().map(Config::from).collect()
    }

    /// Euclidean length of segment `i` (from waypoint `i` to `i + 1`; 0 if out of range).
    pub fn segment_length(&self, i: usize) -> f64 {
        euclid(self.waypoint(i), self.waypoint(i.saturating_add(1)))
    }

    /// Configuration-space Euclidean length (sum of the segment 2-norms).
    pub fn length(&self) -> f64 {
        // (a fold from +0.0: `Sum` of no segment is -0.0, printed as "-0.0000")
        (0..self.len().saturating_sub(1))
            .map(|i| self.segment_length(i))
            .fold(0.0, |a, b| a + b)
    }

    /// Length under another distance function (sum over segments of the distance between their
    /// endpoints).
    pub fn length_with(&self, space: &ConfigSpace, distance: &Distance<'_>) -> f64 {
        (0..self.len().saturating_sub(1))
            .map(|i| distance.between(space, self.waypoint(i), self.waypoint(i + 1)))
            .fold(0.0, |a, b| a + b)
    }

    /// Writes the point at arc length `s` (clamped to `[0, length]`) into `out`; returns the
    /// index of the segment it lies on. Only the first `min(out.len(), dof)` values are
    /// written (`out` should hold [`dof`](Self::dof)).
    pub fn point_at(&self, s: f64, out: &mut [f64]) -> usize {
        let segments = self.len().saturating_sub(1);
        if segments == 0 {
            for (o, a) in out.iter_mut().zip(self.start()) {
                *o = *a;
            }
            return 0;
        }
        let mut left = s.max(0.0);
        for i in 0..segments {
            let l = self.segment_length(i);
            if left <= l || i + 1 == segments {
                let t = if l > 0.0 { (left / l).min(1.0) } else { 0.0 };
                for ((o, a), b) in out
                    .iter_mut()
                    .zip(self.waypoint(i))
                    .zip(self.waypoint(i + 1))
                {
                    *o = a + t * (b - a);
                }
                return i;
            }
            left -= l;
        }
        segments - 1
    }

    /// Drops waypoints equal to their predecessor.
    pub fn dedup(&mut self) {
        let dof = self.dof;
        let mut out: Vec<f64> = Vec::with_capacity(self.points.len());
        for w in self.points.chunks_exact(dof) {
            if out.len() < dof || out[out.len() - dof..] != *w {
                out.extend_from_slice(w);
            }
        }
        self.points = out;
    }

    pub(crate) fn push(&mut self, q: &[f64]) {
        self.points.extend_from_slice(q);
    }
}

pub(crate) fn euclid(a: &[f64], b: &[f64]) -> f64 {
    crate::neighbors::sq_euclid(a, b).sqrt()
}

#[cfg(test)]
mod tests {
    #[cfg(feature = "serde")]
    #[test]
    fn stored_paths_are_checked_when_read() {
        use super::Path;
        for bad in [
            r#"{"dof":0,"points":[]}"#,
            r#"{"dof":0,"points":[1.0]}"#,
            r#"{"dof":2,"points":[]}"#,
            r#"{"dof":2,"points":[1.0,2.0,3.0]}"#,
        ] {
            let e = serde_json::from_str::<Path>(bad).unwrap_err().to_string();
            assert!(e.contains("a path needs dof >= 1"), "{bad}: {e}");
        }
        let p = Path::from_configs(&[[1.0, 2.0], [3.0, 4.0]]).unwrap();
        let back: Path = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
    }

    #[test]
    fn indices_out_of_range_give_nothing() {
        let p = super::Path::from_configs(&[[1.0, 2.0], [3.0, 2.0]]).unwrap();
        for i in [2, usize::MAX / 2, usize::MAX - 1, usize::MAX] {
            assert!(p.waypoint(i).is_empty(), "{i}");
            assert_eq!(p.segment_length(i), 0.0, "{i}");
        }
        assert_eq!(p.segment_length(0), 2.0);
    }

    #[test]
    fn point_at_writes_what_fits() {
        use super::Path;
        let one = Path::from_configs(&[[1.0, 2.0]]).unwrap();
        let two = Path::from_configs(&[[1.0, 2.0], [3.0, 2.0]]).unwrap();
        for p in [&one, &two] {
            let mut long = [9.0; 3];
            p.point_at(0.0, &mut long);
            assert_eq!(long, [1.0, 2.0, 9.0]);
            let mut short = [9.0; 1];
            p.point_at(0.0, &mut short);
            assert_eq!(short, [1.0]);
        }
    }

    use super::*;

    #[test]
    fn construction_checks_shape() {
        assert!(Path::from_flat(2, vec![1.0, 2.0, 3.0]).is_none());
        assert!(Path::from_flat(0, vec![]).is_none());
        assert!(Path::from_configs::<[f64; 2]>(&[]).is_none());
        assert!(Path::from_configs(&[vec![1.0], vec![1.0, 2.0]]).is_none());
        // (a NaN waypoint went through smoothing with a length of NaN)
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(Path::from_configs(&[[1.0, 1.0], [bad, 2.0]]).is_none());
            assert!(Path::from_flat(1, vec![bad]).is_none());
        }
    }

    #[test]
    fn a_one_point_path_has_length_plus_zero() {
        let p = Path::from_configs(&[[1.0, 1.0]]).unwrap();
        assert_eq!(p.length().to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn arc_length_points() {
        let p = Path::from_configs(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 2.0]]).unwrap();
        let mut q = [0.0; 2];
        assert_eq!(p.point_at(-1.0, &mut q), 0);
        assert_eq!(q, [0.0, 0.0]);
        p.point_at(2.0, &mut q);
        assert_eq!(q, [1.0, 1.0]);
        p.point_at(10.0, &mut q);
        assert_eq!(q, [1.0, 2.0]);
        let mut d = p.clone();
        d.dedup();
        assert_eq!(d.len(), 3);
        assert_eq!(d.length(), p.length());
    }
}
