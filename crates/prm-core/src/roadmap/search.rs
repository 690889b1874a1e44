//! The layout the query search runs on: nodes renumbered so that nodes near each other in the
//! metric are near each other in memory, a compressed adjacency in that numbering, and the
//! keys (and the landmark table) in the same order.
//!
//! # Why a second numbering
//! Node ids follow sampling order, which is random in space, so the neighbours of a node sit
//! anywhere in memory and every edge a search relaxes costs a few cache misses (the edge, the
//! neighbour's search state, its key, its landmark row). Renumbering the nodes in the leaf
//! order of the nearest-neighbour k-d tree (nearby keys share buckets) keeps a search's
//! working set together; with the compact adjacency below, the query across the wall of a
//! 10^5-node, k = 10 roadmap went from 1.7 ms (petgraph, node order) to about 0.5 ms (figures
//! and commands in `docs/benchmarks.md`). The public ids do not change: the index maps both
//! ways (`order`: search id to node id, `rank`: node id to search id), and the search breaks
//! ties by node id, so answers do not depend on the numbering.
//!
//! # Contents
//! - [`SearchIndex`]: `order` / `rank`, the renumbering (the k-d tree's
//!   [`spatial_order`](crate::KdNeighbors::spatial_order), or for a linear index a k-d order
//!   of the keys: split at the median of the widest coordinate, ties by node id); `keys`, the
//!   metric keys in search order; the landmark table ([`Landmarks`], rows in search order),
//!   computed on first use; the adjacency, built on first use. Rebuilt after nodes were
//!   added.
//! - [`Adjacency`]: for search id `s`, `to[start[s]..start[s + 1]]` are the other ends of its
//!   edges that are not invalid, in increasing edge id: 4 bytes a half-edge. Edge ids are
//!   kept beside them only for a roadmap with unchecked edges (Lazy PRM, whose query checks
//!   the edges of a path); weights are the metric distances of the keys, exactly the stored
//!   weights for a roadmap whose weights are metric lengths (checked when it is made from
//!   parts), otherwise the stored weights are kept per half-edge. Rebuilt after edges were
//!   added or changed between invalid and not, in `O(n + m)`.

use std::sync::{Arc, OnceLock};

use crate::neighbors::KeyMetric;

use super::EdgeState;
use super::graph::Edge;
use super::hierarchy::{Hierarchy, QueryIndexDeclined};
use super::landmarks::Landmarks;

/// The query search's layout (see the [module docs](self)): the renumbering and the keys,
/// with the landmark table and the adjacency built on first use.
#[derive(Clone, Debug)]
pub(crate) struct SearchIndex {
    key_len: usize,
    metric: KeyMetric,
    order: Vec<u32>,
    rank: Arc<[u32]>,
    keys: Vec<f64>,
    /// The landmark table; dropped when an edge is added or freed (distances may shrink).
    pub(crate) landmarks: OnceLock<Landmarks>,
    /// The usable edges; dropped when an edge is added or its usability changes.
    pub(crate) adjacency: OnceLock<Adjacency>,
    /// The contraction hierarchy of the adjacency, or why there is none; made only when asked
    /// for, dropped with the adjacency.
    pub(crate) hierarchy: OnceLock<Result<Hierarchy, QueryIndexDeclined>>,
}

/// The edges that are not invalid, by search id (see the [module docs](self)).
#[derive(Clone, Debug)]
pub(crate) struct Adjacency {
    /// `start[s]..start[s + 1]` is the range of search id `s` in `to`.
    start: Vec<u32>,
    /// The other end's search id, per half-edge.
    to: Vec<u32>,
    /// The edge id per half-edge, kept only when asked for (a roadmap with unchecked edges,
    /// whose query must find the edges of a path to check them).
    ids: Option<Vec<u32>>,
    /// Per half-edge weights, only when the stored weights are not the metric lengths.
    weights: Option<Vec<f64>>,
    /// Whether some stored weight is below the metric distance of its ends' keys (then the
    /// metric distance is no lower bound of graph distances, and A* must not use it).
    below_metric: bool,
}

/// Cells at most this large are not split further when ordering.
const LEAF: usize = 4;

/// Cells at least this large are ordered in parallel (with the `rayon` feature).
#[cfg(feature = "rayon")]
const PARALLEL_CELL: usize = 8192;

impl SearchIndex {
    /// The index of the nodes with flat `keys` (`key_len` values each, node order).
    ///
    /// `order` is a proposed renumbering (search id to node id, e.g. the nearest-neighbour
    /// tree's [`spatial_order`](crate::KdNeighbors::spatial_order)); when it is not a
    /// permutation of the nodes, a k-d order of the keys is computed instead.
    pub(crate) fn new(
        metric: KeyMetric,
        key_len: usize,
        keys: &[f64],
        order: Option<Vec<u32>>,
    ) -> Self {
        let n = keys.len() / key_len.max(1);
        let mut rank = vec![u32::MAX; n];
        let mut permutation = |order: &[u32]| {
            rank.fill(u32::MAX);
            if order.len() != n {
                return false;
            }
            for (s, &v) in order.iter().enumerate() {
                match rank.get_mut(v as usize) {
                    Some(r) if *r == u32::MAX => *r = s as u32,
                    _ => return false,
                }
            }
            true
        };
        let order = match order {
            Some(o) if permutation(&o) => o,
            _ => {
                let mut o: Vec<u32> = (0..n as u32).collect();
                kd_order(keys, key_len, &mut o);
                permutation(&o);
                o
            }
        };
        let mut sorted_keys = Vec::with_capacity(keys.len());
        for &v in &order {
            let s = v as usize * key_len;
            sorted_keys.extend_from_slice(&keys[s..s + key_len]);
        }
        Self {
            key_len,
            metric,
            order,
            rank: rank.into(),
            keys: sorted_keys,
            landmarks: OnceLock::new(),
            adjacency: OnceLock::new(),
            hierarchy: OnceLock::new(),
        }
    }

    /// Nodes indexed.
    pub(crate) fn len(&self) -> usize {
        self.order.len()
    }

    /// The search id of node `v` (`u32::MAX` for a node it does not know).
    #[inline]
    pub(crate) fn rank(&self, v: u32) -> u32 {
        self.rank.get(v as usize).copied().unwrap_or(u32::MAX)
    }

    /// The node id of search id `s`.
    #[inline]
    pub(crate) fn node(&self, s: u32) -> u32 {
        self.order[s as usize]
    }

    /// The renumbering, node id by search id.
    pub(crate) fn order(&self) -> &[u32] {
        &self.order
    }

    /// The renumbering, search id by node id, shared.
    pub(crate) fn shared_ranks(&self) -> Arc<[u32]> {
        Arc::clone(&self.rank)
    }

    /// The key of search id `s`.
    #[inline]
    pub(crate) fn key(&self, s: u32) -> &[f64] {
        let i = s as usize * self.key_len;
        &self.keys[i..i + self.key_len]
    }

    /// Values per key.
    pub(crate) fn key_len(&self) -> usize {
        self.key_len
    }

    /// The metric of the keys.
    pub(crate) fn metric(&self) -> KeyMetric {
        self.metric
    }

    /// Heap memory in bytes, the landmark table and the adjacency included once built.
    pub(crate) fn memory_bytes(&self) -> usize {
        (self.order.capacity() + self.rank.len()) * std::mem::size_of::<u32>()
            + self.keys.capacity() * std::mem::size_of::<f64>()
            + self.landmarks.get().map_or(0, Landmarks::memory_bytes)
            + self.adjacency.get().map_or(0, Adjacency::memory_bytes)
            + self
                .hierarchy
                .get()
                .and_then(|h| h.as_ref().ok())
                .map_or(0, Hierarchy::memory_bytes)
    }
}

impl Adjacency {
    /// The usable edges of `edges` (those whose state is not invalid) for `index`;
    /// `weights` are the edge weights when they are not the metric distances of the ends'
    /// keys (copied per half-edge then); `with_ids` keeps the edge id of every half-edge.
    ///
    /// # Complexity
    /// `O(n + m)`: a counting sort of the edge ends; each node's edges in increasing edge id.
    pub(crate) fn new(
        index: &SearchIndex,
        edges: &[Edge],
        states: &[EdgeState],
        weights: Option<&[f64]>,
        with_ids: bool,
    ) -> Self {
        let n = index.len();
        let usable = |i: usize| states.get(i) != Some(&EdgeState::Invalid);
        let mut start = vec![0u32; n + 1];
        for (i, e) in edges.iter().enumerate() {
            if usable(i) {
                start[index.rank(e.a) as usize + 1] += 1;
                if e.a != e.b {
                    start[index.rank(e.b) as usize + 1] += 1;
                }
            }
        }
        for s in 0..n {
            start[s + 1] += start[s];
        }
        let mut fill: Vec<u32> = start[..n].to_vec();
        let total = start[n] as usize;
        let mut to = vec![0u32; total];
        let mut ids = with_ids.then(|| vec![0u32; total]);
        let mut per_half = weights.map(|_| vec![0.0; total]);
        for (i, e) in edges.iter().enumerate() {
            if !usable(i) {
                continue;
            }
            let (ra, rb) = (index.rank(e.a), index.rank(e.b));
            let ends: &[(u32, u32)] = if ra == rb {
                &[(ra, rb)]
            } else {
                &[(ra, rb), (rb, ra)]
            };
            for &(x, y) in ends {
                let slot = fill[x as usize] as usize;
                to[slot] = y;
                if let Some(ids) = ids.as_mut() {
                    ids[slot] = i as u32;
                }
                if let (Some(w), Some(given)) = (per_half.as_mut(), weights) {
                    w[slot] = given[i];
                }
                fill[x as usize] += 1;
            }
        }
        let below_metric = per_half.as_ref().is_some_and(|w| {
            (0..n as u32).any(|s| {
                let r = start[s as usize] as usize..start[s as usize + 1] as usize;
                r.into_iter().any(|slot| {
                    w[slot] < index.metric().distance(index.key(s), index.key(to[slot]))
                })
            })
        });
        Self {
            start,
            to,
            ids,
            weights: per_half,
            below_metric,
        }
    }

    /// The range in [`to`](Self::to) of search id `s` (empty out of range).
    #[inline]
    pub(crate) fn range(&self, s: u32) -> std::ops::Range<usize> {
        let s = s as usize;
        match (self.start.get(s), self.start.get(s + 1)) {
            (Some(&a), Some(&b)) => a as usize..b as usize,
            _ => 0..0,
        }
    }

    /// The other end (search id) of every half-edge.
    #[inline]
    pub(crate) fn to(&self) -> &[u32] {
        &self.to
    }

    /// The edge id of every half-edge, if kept.
    #[inline]
    pub(crate) fn ids(&self) -> Option<&[u32]> {
        self.ids.as_deref()
    }

    /// The usable edges at search id `s`.
    pub(crate) fn degree(&self, s: u32) -> usize {
        self.range(s).len()
    }

    /// The weight of half-edge `slot` from search id `from`, with `distance` the metric's
    /// own (bit for bit; see [`with_distance`]).
    #[inline]
    pub(crate) fn weight_with(
        &self,
        index: &SearchIndex,
        slot: usize,
        from: u32,
        distance: impl Fn(&[f64], &[f64]) -> f64,
    ) -> f64 {
        match &self.weights {
            Some(w) => w[slot],
            None => distance(index.key(from), index.key(self.to[slot])),
        }
    }

    /// [`weight_with`](Self::weight_with) with the index's metric.
    #[inline]
    pub(crate) fn weight(&self, index: &SearchIndex, slot: usize, from: u32) -> f64 {
        self.weight_with(index, slot, from, |a, b| index.metric().distance(a, b))
    }

    /// The weight of every half-edge, when the stored weights are not the metric lengths
    /// (see [`weight_with`](Self::weight_with)).
    #[inline]
    pub(crate) fn stored_weights(&self) -> Option<&[f64]> {
        self.weights.as_deref()
    }

    /// Whether the metric distance of two nodes' keys bounds their graph distance from
    /// below (every weight is at least the metric length of its edge), as A* needs.
    pub(crate) fn metric_bounds(&self) -> bool {
        !self.below_metric
    }

    /// Heap memory in bytes.
    pub(crate) fn memory_bytes(&self) -> usize {
        let u = std::mem::size_of::<u32>();
        (self.start.capacity() + self.to.capacity()) * u
            + self.ids.as_ref().map_or(0, |x| x.capacity() * u)
            + self
                .weights
                .as_ref()
                .map_or(0, |w| w.capacity() * std::mem::size_of::<f64>())
    }
}

/// Something that runs with a distance function, monomorphised per metric by
/// [`with_distance`].
pub(crate) trait WithDistance {
    /// The result.
    type Output;
    /// Runs with `distance`, equal bit for bit to [`KeyMetric::distance`].
    fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy + Sync>(self, distance: D) -> Self::Output;
}

/// Runs `job` with the distance of `metric` over keys of `key_len` values, unrolled for the
/// configuration and workspace 2-norm and the configuration max-norm in 1 to 8 dimensions
/// (the search evaluates it for every edge it relaxes; the general [`KeyMetric::distance`]
/// is a loop over slices of any length that the compiler does not inline there). The
/// unrolled forms add the squares (or take the maxima) in the same order from the same start,
/// so the results are bit for bit those of [`KeyMetric::distance`] (tested).
pub(crate) fn with_distance<J: WithDistance>(
    metric: KeyMetric,
    key_len: usize,
    job: J,
) -> J::Output {
    use crate::Metric;
    let kind = match metric.metric() {
        Metric::ConfigEuclidean | Metric::WorkspaceEuclidean => 0,
        Metric::ConfigMax => 1,
        Metric::WorkspaceMax => 2,
    };
    macro_rules! unrolled {
        ($($n:literal)*) => {
            match (kind, key_len) {
                $((0, $n) => job.run(euclid::<$n>),)*
                $((1, $n) => job.run(max_abs::<$n>),)*
                _ => job.run(move |a: &[f64], b: &[f64]| metric.distance(a, b)),
            }
        };
    }
    unrolled!(1 2 3 4 5 6 7 8)
}

/// The 2-norm of `a - b` over their first `N` values.
#[inline]
fn euclid<const N: usize>(a: &[f64], b: &[f64]) -> f64 {
    let (a, b) = (&a[..N], &b[..N]);
    let mut s = 0.0;
    for i in 0..N {
        let d = a[i] - b[i];
        s += d * d;
    }
    s.sqrt()
}

/// The max-norm of `a - b` over their first `N` values.
#[inline]
fn max_abs<const N: usize>(a: &[f64], b: &[f64]) -> f64 {
    let (a, b) = (&a[..N], &b[..N]);
    let mut m = 0.0f64;
    for i in 0..N {
        m = m.max((a[i] - b[i]).abs());
    }
    m
}

/// Orders `ids` (node ids into flat `keys`) so that each half of a cell is the nodes on one
/// side of the median of the cell's widest coordinate, recursively.
fn kd_order(keys: &[f64], key_len: usize, ids: &mut [u32]) {
    if ids.len() <= LEAF || key_len == 0 {
        return;
    }
    let key = |v: u32, d: usize| keys[v as usize * key_len + d];
    let mut best = (0usize, f64::NEG_INFINITY);
    for d in 0..key_len {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in ids.iter() {
            let x = key(v, d);
            lo = lo.min(x);
            hi = hi.max(x);
        }
        if hi - lo > best.1 {
            best = (d, hi - lo);
        }
    }
    let d = best.0;
    let mid = ids.len() / 2;
    ids.select_nth_unstable_by(mid, |&a, &b| {
        key(a, d).total_cmp(&key(b, d)).then(a.cmp(&b))
    });
    let (lo, hi) = ids.split_at_mut(mid);
    #[cfg(feature = "rayon")]
    if lo.len() >= PARALLEL_CELL {
        rayon::join(
            || kd_order(keys, key_len, lo),
            || kd_order(keys, key_len, hi),
        );
        return;
    }
    kd_order(keys, key_len, lo);
    kd_order(keys, key_len, hi);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Metric;

    #[test]
    fn index_renumbers_both_ways_and_keeps_every_usable_edge() {
        // 6 nodes on a line, out of order; a path 0-1-2-3-4-5 by position plus a loop at 5
        let xs = [5.0, 0.0, 3.0, 1.0, 4.0, 2.0];
        let keys: Vec<f64> = xs.iter().flat_map(|&x| [x, 0.0]).collect();
        let by_x = [1u32, 3, 5, 2, 4, 0];
        let mut edges: Vec<Edge> = by_x.windows(2).map(|w| Edge { a: w[0], b: w[1] }).collect();
        edges.push(Edge { a: 0, b: 0 });
        let mut states = vec![EdgeState::Valid; edges.len()];
        states[2] = EdgeState::Invalid; // 5-2
        states[3] = EdgeState::Unchecked; // 2-4
        let metric = KeyMetric::new(Metric::ConfigEuclidean, 1);
        let idx = SearchIndex::new(metric, 2, &keys, None);
        assert_eq!(idx.len(), 6);
        for v in 0..6u32 {
            assert_eq!(idx.node(idx.rank(v)), v);
        }
        // search order follows x
        let sorted: Vec<f64> = (0..6).map(|s| idx.key(s)[0]).collect();
        assert_eq!(sorted, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        // a proposed order that is not a permutation is replaced by the k-d order
        let bad = SearchIndex::new(metric, 2, &keys, Some(vec![0, 0, 1, 2, 3, 4]));
        assert_eq!(bad.order(), idx.order());
        let given = SearchIndex::new(metric, 2, &keys, Some(vec![5, 4, 3, 2, 1, 0]));
        assert_eq!(given.order(), &[5, 4, 3, 2, 1, 0]);
        assert_eq!(given.rank(5), 0);
        let adj = Adjacency::new(&idx, &edges, &states, None, true);
        let ids = adj.ids().unwrap();
        let mut seen = 0;
        for s in 0..6u32 {
            let r = adj.range(s);
            for slot in r.clone() {
                let e = edges[ids[slot] as usize];
                let (a, b) = (idx.rank(e.a), idx.rank(e.b));
                let to = adj.to()[slot];
                assert!((a, b) == (s, to) || (b, a) == (s, to));
                assert_ne!(ids[slot], 2, "an invalid edge is not usable");
                let w = adj.weight(&idx, slot, s);
                assert_eq!(w, (idx.key(s)[0] - idx.key(to)[0]).abs());
                seen += 1;
            }
            assert!(ids[r].windows(2).all(|w| w[0] < w[1]));
        }
        assert_eq!(seen, 2 * 4 + 1);
        assert_eq!(adj.degree(idx.rank(2)), 1);
        let given = [7.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let stored = Adjacency::new(&idx, &edges, &states, Some(&given), false);
        assert!(stored.ids().is_none());
        let s = idx.rank(1);
        assert_eq!(stored.weight(&idx, stored.range(s).start, s), 7.0);
    }

    struct Apply<'a>(&'a [f64], &'a [f64]);

    impl WithDistance for Apply<'_> {
        type Output = f64;
        fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy + Sync>(self, distance: D) -> f64 {
            distance(self.0, self.1)
        }
    }

    #[test]
    fn unrolled_distances_equal_the_metric_bit_for_bit() {
        let mut x = 0.123_456_789f64;
        let mut next = || {
            x = (x * 9301.0 + 0.497).fract();
            (x - 0.5) * 20.0
        };
        for metric in [
            Metric::ConfigEuclidean,
            Metric::ConfigMax,
            Metric::WorkspaceEuclidean,
            Metric::WorkspaceMax,
        ] {
            for len in [1usize, 2, 3, 4, 5, 6, 7, 8, 9, 24] {
                let km = KeyMetric::new(metric, if len % 3 == 0 { 3 } else { 1 });
                for _ in 0..200 {
                    let a: Vec<f64> = (0..len).map(|_| next()).collect();
                    let b: Vec<f64> = (0..len).map(|_| next()).collect();
                    let got = with_distance(km, len, Apply(&a, &b));
                    assert_eq!(
                        got.to_bits(),
                        km.distance(&a, &b).to_bits(),
                        "{metric:?} {len}"
                    );
                }
            }
        }
    }
}
