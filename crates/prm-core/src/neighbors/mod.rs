//! Nearest-neighbour search over roadmap nodes (OMPL `NearestNeighbors`).
//!
//! An index stores only node ids (`u32`); the keys (the vectors the metric is evaluated on:
//! configurations, or workspace reference points) live in the roadmap and are passed to every
//! query as one flat slice with stride [`NearestNeighbors::key_len`]. Results are **exact**
//! under the chosen [`Metric`] and sorted by `(distance, id)`, so ties are broken by node id
//! and every back-end returns the same answer.
//!
//! - [`KdNeighbors`]: our own bucket k-d tree for key lengths 1 to [`MAX_KD_DIM`], searching
//!   in the roadmap's metric directly (faster than kiddo here: see `kd.rs` and
//!   `benches/neighbors.rs`).
//! - [`KiddoNeighbors`]: the kiddo 5 k-d tree with exact re-ranking for the max metrics; the
//!   former default, kept as a second oracle and as the bench baseline.
//! - [`LinearNeighbors`]: brute force; the test oracle and the fallback for long keys.
//! - [`NeighborIndex`]: picks the k-d tree when it can and the linear scan otherwise.

mod kd;
mod kiddo;
mod linear;

pub use kd::{BUCKET, KdNeighbors, MAX_KD_DIM};
pub use kiddo::KiddoNeighbors;
pub use linear::LinearNeighbors;

use crate::metric::Metric;

/// A metric evaluated on keys (see [`Distance::key`](crate::Distance::key)): the metric and
/// the number of values per workspace point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KeyMetric {
    metric: Metric,
    group: usize,
}

impl KeyMetric {
    /// `metric` over keys made of points of `group` values (1 for configuration metrics).
    pub fn new(metric: Metric, group: usize) -> Self {
        let group = if metric.needs_workspace() {
            group.max(1)
        } else {
            1
        };
        Self { metric, group }
    }

    /// The metric.
    pub fn metric(&self) -> Metric {
        self.metric
    }

    /// Values per point (1 for configuration metrics).
    pub fn group(&self) -> usize {
        self.group
    }

    /// The distance between two keys.
    #[inline]
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        match self.metric {
            Metric::ConfigEuclidean | Metric::WorkspaceEuclidean => sq_euclid(a, b).sqrt(),
            Metric::ConfigMax => a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max),
            Metric::WorkspaceMax => a
                .chunks(self.group)
                .zip(b.chunks(self.group))
                .map(|(p, r)| sq_euclid(p, r).sqrt())
                .fold(0.0, f64::max),
        }
    }

    /// The largest `c` with `distance(a, b) >= c * |a - b|₂` for keys of `key_len` values:
    /// 1 for the Euclidean metrics, `1/sqrt(groups)` for the max metrics (the max of `m`
    /// non-negative numbers is at least their 2-norm over `sqrt(m)`).
    pub fn euclid_lower_factor(&self, key_len: usize) -> f64 {
        match self.metric {
            Metric::ConfigEuclidean | Metric::WorkspaceEuclidean => 1.0,
            Metric::ConfigMax | Metric::WorkspaceMax => {
                let groups = key_len.div_ceil(self.group).max(1);
                1.0 / (groups as f64).sqrt()
            }
        }
    }
}

#[inline]
pub(crate) fn sq_euclid(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// One search result: a node id and its distance to the query under the index's metric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbor {
    /// The node id.
    pub id: u32,
    /// Distance to the query.
    pub distance: f64,
}

/// Whether `query` can have neighbours in an index of keys of `key_len` values: the right
/// length, every value finite.
pub(crate) fn askable(query: &[f64], key_len: usize) -> bool {
    query.len() == key_len && query.iter().all(|v| v.is_finite())
}

/// Sorts by `(distance, id)`, NaN distances last.
pub(crate) fn sort_neighbors(v: &mut [Neighbor]) {
    v.sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance).then(a.id.cmp(&b.id)));
}

/// The key of node `id` in the flat key slice `keys`.
#[inline]
pub(crate) fn key_of(keys: &[f64], key_len: usize, id: u32) -> &[f64] {
    let start = id as usize * key_len;
    keys.get(start..start + key_len).unwrap_or(&[])
}

/// A nearest-neighbour index over node ids.
///
/// Implementations must return exact results under [`metric`](Self::metric), sorted by
/// `(distance, id)`.
pub trait NearestNeighbors: Send + Sync {
    /// The metric results are exact under.
    fn metric(&self) -> KeyMetric;

    /// Values per key.
    fn key_len(&self) -> usize;

    /// Number of ids stored.
    fn len(&self) -> usize;

    /// Whether no id is stored.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Adds node `id`, whose key is the `id`-th of `keys` (`key_len()` values each, id after
    /// id). `keys` must hold the keys of every id inserted so far, as the `keys` of queries
    /// do (the k-d tree reads its stored ids' keys there when it splits a bucket); an id
    /// whose key is missing from `keys` or not finite is kept aside and scanned by every
    /// query.
    fn insert(&mut self, keys: &[f64], id: u32);

    /// Writes into `out` the `k` ids nearest to `query` (fewer if the index is smaller), sorted
    /// by `(distance, id)`, leaving out `exclude`. A query of the wrong length or with a value
    /// that is not finite has no neighbours (`out` is left empty), in every implementation.
    ///
    /// `keys` holds the keys of all inserted ids, id after id.
    ///
    /// # Complexity
    /// `O(k log n)` expected for the k-d tree in low dimension, `O(n)` for the linear scan.
    fn nearest(
        &self,
        keys: &[f64],
        query: &[f64],
        k: usize,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    );

    /// Writes into `out` every id within `radius` (inclusive) of `query`, sorted by
    /// `(distance, id)`, leaving out `exclude`; none for a query as in
    /// [`nearest`](Self::nearest), or a radius that is negative or NaN.
    fn within(
        &self,
        keys: &[f64],
        query: &[f64],
        radius: f64,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    );
}

/// The index a roadmap uses: a [`KdNeighbors`] when the key length allows it, a
/// [`LinearNeighbors`] otherwise.
#[derive(Clone, Debug)]
// one per roadmap, searched on every query: the k-d tree inline, not behind a box
#[allow(clippy::large_enum_variant)]
pub enum NeighborIndex {
    /// A k-d tree.
    Kd(KdNeighbors),
    /// A linear scan.
    Linear(LinearNeighbors),
}

impl NeighborIndex {
    /// The best index for keys of `key_len` values under `metric`.
    pub fn new(metric: KeyMetric, key_len: usize) -> Self {
        match KdNeighbors::new(metric, key_len) {
            Some(kd) => NeighborIndex::Kd(kd),
            None => NeighborIndex::Linear(LinearNeighbors::new(metric, key_len)),
        }
    }

    /// The best index for keys of `key_len` values under `metric`, holding ids `0..n` with
    /// keys `keys` (`n * key_len` values, id after id): the k-d tree is built at once
    /// ([`KdNeighbors::from_keys`]), and answers like an index filled by inserting the ids in
    /// order.
    pub fn from_keys(metric: KeyMetric, key_len: usize, keys: &[f64]) -> Self {
        if let Some(kd) = KdNeighbors::from_keys(metric, key_len, keys) {
            return NeighborIndex::Kd(kd);
        }
        let mut index = NeighborIndex::Linear(LinearNeighbors::new(metric, key_len));
        for i in 0..keys.len().checked_div(key_len).unwrap_or(0) {
            index.insert(keys, i as u32);
        }
        index
    }

    /// [`from_keys`](Self::from_keys) for keys that are all there is: the k-d tree with full
    /// buckets ([`KdNeighbors::packed_from_keys`]), the least memory.
    pub fn packed_from_keys(metric: KeyMetric, key_len: usize, keys: &[f64]) -> Self {
        match KdNeighbors::packed_from_keys(metric, key_len, keys) {
            Some(kd) => NeighborIndex::Kd(kd),
            None => {
                let mut index = Self::from_keys(metric, key_len, keys);
                index.shrink();
                index
            }
        }
    }

    /// Every id once in an order where nearby keys tend to be nearby ([`KdNeighbors::spatial_order`]);
    /// `None` for the linear scan.
    pub fn spatial_order(&self) -> Option<Vec<u32>> {
        match self {
            NeighborIndex::Kd(i) => Some(i.spatial_order()),
            NeighborIndex::Linear(_) => None,
        }
    }

    /// Gives back the spare capacity of the index's vectors.
    pub fn shrink(&mut self) {
        match self {
            NeighborIndex::Kd(i) => i.shrink(),
            NeighborIndex::Linear(i) => i.shrink(),
        }
    }

    /// Packs the index for keys that are done growing ([`KdNeighbors::pack`]; the linear
    /// scan only gives back spare capacity). `keys` holds every stored id's key.
    pub fn pack(&mut self, keys: &[f64]) {
        match self {
            NeighborIndex::Kd(i) => i.pack(keys),
            NeighborIndex::Linear(i) => i.shrink(),
        }
    }

    /// Heap memory held by the index itself, in bytes (the linear scan holds only ids).
    pub fn memory_bytes(&self) -> usize {
        match self {
            NeighborIndex::Kd(i) => i.memory_bytes(),
            NeighborIndex::Linear(i) => i.memory_bytes(),
        }
    }
}

impl NearestNeighbors for NeighborIndex {
    fn metric(&self) -> KeyMetric {
        match self {
            NeighborIndex::Kd(i) => i.metric(),
            NeighborIndex::Linear(i) => i.metric(),
        }
    }
    fn key_len(&self) -> usize {
        match self {
            NeighborIndex::Kd(i) => i.key_len(),
            NeighborIndex::Linear(i) => i.key_len(),
        }
    }
    fn len(&self) -> usize {
        match self {
            NeighborIndex::Kd(i) => i.len(),
            NeighborIndex::Linear(i) => i.len(),
        }
    }
    fn insert(&mut self, keys: &[f64], id: u32) {
        match self {
            NeighborIndex::Kd(i) => i.insert(keys, id),
            NeighborIndex::Linear(i) => i.insert(keys, id),
        }
    }
    fn nearest(
        &self,
        keys: &[f64],
        query: &[f64],
        k: usize,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    ) {
        // (no answer holds more than every id: a `k` beyond that would only size buffers)
        let k = k.min(self.len());
        match self {
            NeighborIndex::Kd(i) => i.nearest(keys, query, k, exclude, out),
            NeighborIndex::Linear(i) => i.nearest(keys, query, k, exclude, out),
        }
    }
    fn within(
        &self,
        keys: &[f64],
        query: &[f64],
        radius: f64,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    ) {
        match self {
            NeighborIndex::Kd(i) => i.within(keys, query, radius, exclude, out),
            NeighborIndex::Linear(i) => i.within(keys, query, radius, exclude, out),
        }
    }
}
