//! The four distance functions of textbook Table 5.1 and the workspace reference points they
//! may be computed over.

use crate::space::ConfigSpace;

/// A distance function between two configurations `q` and `q'` (textbook Table 5.1).
///
/// With `n` joints and a set `A` of workspace reference points `p(q)` of the robot:
///
/// | variant | distance |
/// |---|---|
/// | `ConfigEuclidean` | `(Σᵢ (q'ᵢ − qᵢ)²)^½` |
/// | `ConfigMax` | `maxᵢ |q'ᵢ − qᵢ|` |
/// | `WorkspaceEuclidean` | `(Σ_{p∈A} ‖p(q') − p(q)‖²)^½` |
/// | `WorkspaceMax` | `max_{p∈A} ‖p(q') − p(q)‖` |
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Metric {
    /// 2-norm in configuration space (the default, and the most common choice).
    #[default]
    #[cfg_attr(feature = "serde", serde(alias = "euclidean"))]
    ConfigEuclidean,
    /// Max-norm in configuration space.
    #[cfg_attr(feature = "serde", serde(alias = "max"))]
    ConfigMax,
    /// 2-norm over the displacements of the workspace reference points.
    WorkspaceEuclidean,
    /// Largest displacement of any workspace reference point.
    WorkspaceMax,
}

impl Metric {
    /// Whether the metric is computed over workspace reference points (needs a [`Workspace`]).
    pub fn needs_workspace(self) -> bool {
        matches!(self, Metric::WorkspaceEuclidean | Metric::WorkspaceMax)
    }

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Metric::ConfigEuclidean => "euclidean",
            Metric::ConfigMax => "max",
            Metric::WorkspaceEuclidean => "workspace-euclidean",
            Metric::WorkspaceMax => "workspace-max",
        }
    }

    /// Parses a command-line or file name (`euclidean`, `max`, `workspace-euclidean`,
    /// `workspace-max`; the `config-` prefixed forms are accepted too).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "euclidean" | "config-euclidean" => Some(Metric::ConfigEuclidean),
            "max" | "config-max" => Some(Metric::ConfigMax),
            "workspace-euclidean" => Some(Metric::WorkspaceEuclidean),
            "workspace-max" => Some(Metric::WorkspaceMax),
            _ => None,
        }
    }

    /// All four metrics, in the order of Table 5.1.
    pub const ALL: [Metric; 4] = [
        Metric::ConfigEuclidean,
        Metric::ConfigMax,
        Metric::WorkspaceEuclidean,
        Metric::WorkspaceMax,
    ];
}

impl std::fmt::Display for Metric {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The workspace reference points `p(q)` of a robot at configuration `q` (the set `A` of
/// Table 5.1): for a point robot the point itself, for a planar arm every joint and the tip.
///
/// Implemented by robot models (in `prm-scene`); the planner only sees flat coordinates.
pub trait Workspace: Send + Sync {
    /// Dimension of one reference point (2 for planar robots, 3 for spatial ones).
    fn point_dim(&self) -> usize;

    /// Number of reference points.
    fn point_count(&self) -> usize;

    /// Writes the reference points of `q`, `point_count() * point_dim()` values laid out point
    /// after point, into `out` (which the caller sized). The values must be finite for every
    /// configuration in the space: distances between keys with NaN or infinities mean
    /// nothing, and the roadmap does not check them.
    fn reference_points(&self, q: &[f64], out: &mut [f64]);
}

/// A distance function ready to evaluate: a [`Metric`] plus, for the workspace metrics, the
/// robot's [`Workspace`] map.
#[derive(Clone, Copy)]
pub struct Distance<'a> {
    metric: Metric,
    workspace: Option<&'a dyn Workspace>,
}

impl std::fmt::Debug for Distance<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Distance")
            .field("metric", &self.metric)
            .field("workspace", &self.workspace.is_some())
            .finish()
    }
}

impl<'a> Distance<'a> {
    /// Pairs `metric` with `workspace`. Returns `None` when the metric needs a workspace map
    /// and none is given.
    pub fn new(metric: Metric, workspace: Option<&'a dyn Workspace>) -> Option<Self> {
        if metric.needs_workspace() && workspace.is_none() {
            return None;
        }
        Some(Self { metric, workspace })
    }

    /// The metric.
    pub fn metric(&self) -> Metric {
        self.metric
    }

    /// Length of the key vector [`key`](Self::key) writes: the configuration dimension, or
    /// all workspace point coordinates (`usize::MAX` when their count overflows; a roadmap
    /// refuses such a map, and one without coordinates, when it is made).
    pub fn key_len(&self, space: &ConfigSpace) -> usize {
        match (self.metric.needs_workspace(), self.workspace) {
            (true, Some(w)) => w.point_count().saturating_mul(w.point_dim()),
            _ => space.dof(),
        }
    }

    /// The workspace map's shape when it cannot make keys: no coordinates (no point, or
    /// points of dimension 0), or more than `u32::MAX` of them. `None` for a usable map or a
    /// configuration metric.
    pub fn unusable_workspace(&self) -> Option<(usize, usize)> {
        match (self.metric.needs_workspace(), self.workspace) {
            (true, Some(w)) => {
                let (count, dim) = (w.point_count(), w.point_dim());
                let len = count.checked_mul(dim);
                (!len.is_some_and(|l| l > 0 && u32::try_from(l).is_ok())).then_some((count, dim))
            }
            _ => None,
        }
    }

    /// Dimension of one point of the key (1 for configuration metrics, the workspace point
    /// dimension otherwise): distances are taken per group of this many values.
    pub fn group(&self) -> usize {
        match (self.metric.needs_workspace(), self.workspace) {
            (true, Some(w)) => w.point_dim().max(1),
            _ => 1,
        }
    }

    /// Writes the vector in which this metric is evaluated: `q` itself, or its reference
    /// points. `out` should be [`key_len`](Self::key_len) long (`q.len()` for a
    /// configuration metric); when it is not, the first values of the key that fit are
    /// written and the rest of `out` is left as it was (the workspace map then writes into a
    /// key of its own length, copied; nothing is written for a map that
    /// [`unusable_workspace`](Self::unusable_workspace) refuses).
    pub fn key(&self, q: &[f64], out: &mut [f64]) {
        match (self.metric.needs_workspace(), self.workspace) {
            (true, Some(w)) => {
                let len = w.point_count().saturating_mul(w.point_dim());
                if len == out.len() {
                    w.reference_points(q, out);
                } else if self.unusable_workspace().is_none() {
                    let mut key = vec![0.0; len];
                    w.reference_points(q, &mut key);
                    let n = len.min(out.len());
                    out[..n].copy_from_slice(&key[..n]);
                }
            }
            _ => {
                // (a slice of the wrong length panicked in copy_from_slice)
                let n = q.len().min(out.len());
                out[..n].copy_from_slice(&q[..n]);
            }
        }
    }

    /// The distance between two keys written by [`key`](Self::key).
    pub fn between_keys(&self, a: &[f64], b: &[f64]) -> f64 {
        let g = self.group();
        match self.metric {
            Metric::ConfigEuclidean | Metric::WorkspaceEuclidean => a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
                .sqrt(),
            Metric::ConfigMax => a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max),
            Metric::WorkspaceMax => a
                .chunks(g)
                .zip(b.chunks(g))
                .map(|(p, r)| {
                    p.iter()
                        .zip(r)
                        .map(|(x, y)| (x - y) * (x - y))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(0.0, f64::max),
        }
    }

    /// The distance between two configurations.
    pub fn between(&self, space: &ConfigSpace, a: &[f64], b: &[f64]) -> f64 {
        if !self.metric.needs_workspace() {
            return self.between_keys(a, b);
        }
        let n = self.key_len(space);
        let mut ka = vec![0.0; n];
        let mut kb = vec![0.0; n];
        self.key(a, &mut ka);
        self.key(b, &mut kb);
        self.between_keys(&ka, &kb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two reference points: q itself and 2q.
    struct Doubler;
    impl Workspace for Doubler {
        fn point_dim(&self) -> usize {
            2
        }
        fn point_count(&self) -> usize {
            2
        }
        fn reference_points(&self, q: &[f64], out: &mut [f64]) {
            out[..2].copy_from_slice(q);
            out[2] = 2.0 * q[0];
            out[3] = 2.0 * q[1];
        }
    }

    #[test]
    fn table_5_1_values() {
        let space = ConfigSpace::new(vec![[-10.0, 10.0]; 2], 0.1).unwrap();
        let (a, b) = ([0.0, 0.0], [3.0, 4.0]);
        let d = |m| {
            Distance::new(m, Some(&Doubler))
                .unwrap()
                .between(&space, &a, &b)
        };
        assert_eq!(d(Metric::ConfigEuclidean), 5.0);
        assert_eq!(d(Metric::ConfigMax), 4.0);
        // points move by 5 and 10: sqrt(25 + 100) and max(5, 10)
        assert!((d(Metric::WorkspaceEuclidean) - 125f64.sqrt()).abs() < 1e-12);
        assert_eq!(d(Metric::WorkspaceMax), 10.0);
    }

    /// A key written into a slice of the wrong length: what fits, the rest left as it was
    /// (a configuration key panicked in `copy_from_slice`).
    #[test]
    fn keys_of_the_wrong_length_write_what_fits() {
        let config = Distance::new(Metric::ConfigEuclidean, None).unwrap();
        let mut short = [0.0; 1];
        config.key(&[1.0, 2.0], &mut short);
        assert_eq!(short, [1.0]);
        let mut long = [9.0; 3];
        config.key(&[1.0, 2.0], &mut long);
        assert_eq!(long, [1.0, 2.0, 9.0]);
        let work = Distance::new(Metric::WorkspaceMax, Some(&Doubler)).unwrap();
        let mut short = [0.0; 3];
        work.key(&[1.0, 2.0], &mut short);
        assert_eq!(short, [1.0, 2.0, 2.0]);
        let mut long = [9.0; 5];
        work.key(&[1.0, 2.0], &mut long);
        assert_eq!(long, [1.0, 2.0, 2.0, 4.0, 9.0]);
        let mut exact = [0.0; 4];
        work.key(&[1.0, 2.0], &mut exact);
        assert_eq!(exact, [1.0, 2.0, 2.0, 4.0]);
        // a map without coordinates writes nothing
        struct Empty;
        impl Workspace for Empty {
            fn point_dim(&self) -> usize {
                2
            }
            fn point_count(&self) -> usize {
                0
            }
            fn reference_points(&self, _: &[f64], _: &mut [f64]) {}
        }
        let empty = Distance::new(Metric::WorkspaceEuclidean, Some(&Empty)).unwrap();
        let mut out = [9.0; 2];
        empty.key(&[1.0, 2.0], &mut out);
        assert_eq!(out, [9.0; 2]);
    }

    #[test]
    fn workspace_metric_needs_map() {
        assert!(Distance::new(Metric::WorkspaceMax, None).is_none());
        assert!(Distance::new(Metric::ConfigMax, None).is_some());
        for m in Metric::ALL {
            assert_eq!(Metric::from_name(m.name()), Some(m));
        }
    }
}
