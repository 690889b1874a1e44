//! The layout the query search runs on: nodes renumbered so that nodes near each other in the
//! metric are near each other in memory, a compressed adjacency in that numbering, and the
//! keys (and the landmark table) in the same order.
//!
//! # Why a second numbering
//! Node ids follow sampling order, which is random in space, so the neighbours of a node sit
//! anywhere in memory and every edge a search relaxes costs a few cache misses (the edge, the
//! neighbour's search state, its key, its landmark row). Measured on a 10^5-node, k = 10
//! roadmap (wall-with-gap, `cargo bench -p prm-core --bench query`), renumbering the nodes
//! along a recursive median split of their keys makes the same search 2-3x faster; the
//! figures are in `docs/benchmarks.md`. The public ids do not change: the index maps both
//! ways (`order`: search id to node id, `rank`: node id to search id).
//!
//! # Contents
//! - `order` / `rank`: the renumbering, a k-d order (split at the median of the widest
//!   coordinate of each cell's bounding box, ties by node id), the same for any thread count;
//! - `start` / `half`: for search id `s`, `half[start[s]..start[s + 1]]` are its edges (every
//!   edge, whatever its state, in increasing edge id) with the other end's search id;
//! - `keys`: the metric keys in search order; edge weights are their metric distances,
//!   exactly the stored weights for a roadmap whose weights are the metric lengths (checked
//!   when the roadmap is made from parts); otherwise the stored weights are kept per half-edge;
//! - the landmark table ([`Landmarks`]), computed on first use, rows in search order.
//!
//! The index is built on first use after the roadmap's nodes or edges changed, in
//! `O(n log n + m)`.

use std::sync::{Arc, OnceLock};

use crate::neighbors::KeyMetric;

use super::graph::Edge;
use super::landmarks::Landmarks;

/// One end of an edge as seen from the other: the neighbour's search id and the edge id.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Half {
    pub(crate) to: u32,
    pub(crate) edge: u32,
}

/// The query search's layout (see the [module docs](self)).
#[derive(Clone, Debug)]
pub(crate) struct SearchIndex {
    key_len: usize,
    metric: KeyMetric,
    order: Vec<u32>,
    rank: Arc<[u32]>,
    start: Vec<u32>,
    half: Vec<Half>,
    keys: Vec<f64>,
    /// Per half-edge weights, only when the stored weights are not the metric lengths.
    weights: Option<Vec<f64>>,
    pub(crate) landmarks: OnceLock<Landmarks>,
}

/// Cells at most this large are not split further when ordering.
const LEAF: usize = 4;

/// Cells at least this large are ordered in parallel (with the `rayon` feature).
#[cfg(feature = "rayon")]
const PARALLEL_CELL: usize = 8192;

impl SearchIndex {
    /// The index of `n` nodes with flat `keys` (`key_len` values each, node order) and
    /// `edges`; `weights` are the edge weights when they are not the metric distances of the
    /// ends' keys (copied per half-edge then).
    ///
    /// `order` is a proposed renumbering (search id to node id, e.g. the nearest-neighbour
    /// tree's [`spatial_order`](crate::KdNeighbors::spatial_order)); when it is not a
    /// permutation of the nodes, a k-d order of the keys is computed instead.
    pub(crate) fn new(
        metric: KeyMetric,
        key_len: usize,
        keys: &[f64],
        edges: &[Edge],
        weights: Option<&[f64]>,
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
        let mut start = vec![0u32; n + 1];
        for e in edges {
            start[rank[e.a as usize] as usize + 1] += 1;
            if e.a != e.b {
                start[rank[e.b as usize] as usize + 1] += 1;
            }
        }
        for s in 0..n {
            start[s + 1] += start[s];
        }
        let mut fill: Vec<u32> = start[..n].to_vec();
        let total = start[n] as usize;
        let mut half = vec![Half { to: 0, edge: 0 }; total];
        let mut per_half = weights.map(|_| vec![0.0; total]);
        for (i, e) in edges.iter().enumerate() {
            let (ra, rb) = (rank[e.a as usize], rank[e.b as usize]);
            let ends: &[(u32, u32)] = if ra == rb {
                &[(ra, rb)]
            } else {
                &[(ra, rb), (rb, ra)]
            };
            for &(x, y) in ends {
                let slot = fill[x as usize] as usize;
                half[slot] = Half {
                    to: y,
                    edge: i as u32,
                };
                if let (Some(w), Some(given)) = (per_half.as_mut(), weights) {
                    w[slot] = given[i];
                }
                fill[x as usize] += 1;
            }
        }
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
            start,
            half,
            keys: sorted_keys,
            weights: per_half,
            landmarks: OnceLock::new(),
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

    /// The range in `half` of search id `s` (empty out of range).
    #[inline]
    pub(crate) fn range(&self, s: u32) -> std::ops::Range<usize> {
        let s = s as usize;
        match (self.start.get(s), self.start.get(s + 1)) {
            (Some(&a), Some(&b)) => a as usize..b as usize,
            _ => 0..0,
        }
    }

    /// The edges at search id `s`.
    #[inline]
    pub(crate) fn at(&self, s: u32) -> &[Half] {
        &self.half[self.range(s)]
    }

    /// The key of search id `s`.
    #[inline]
    pub(crate) fn key(&self, s: u32) -> &[f64] {
        let i = s as usize * self.key_len;
        &self.keys[i..i + self.key_len]
    }

    /// The weight of half-edge `slot` (an index into `half`) from search id `from`.
    #[inline]
    pub(crate) fn weight(&self, slot: usize, from: u32) -> f64 {
        self.weight_with(slot, from, |a, b| self.metric.distance(a, b))
    }

    /// [`weight`](Self::weight) with `distance`, which must be the metric's own (bit for
    /// bit; see [`with_distance`]).
    #[inline]
    pub(crate) fn weight_with(
        &self,
        slot: usize,
        from: u32,
        distance: impl Fn(&[f64], &[f64]) -> f64,
    ) -> f64 {
        match &self.weights {
            Some(w) => w[slot],
            None => distance(self.key(from), self.key(self.half[slot].to)),
        }
    }

    /// All half-edges (index with [`range`](Self::range)).
    #[inline]
    pub(crate) fn halves(&self) -> &[Half] {
        &self.half
    }

    /// Heap memory in bytes, the landmark table included once computed.
    pub(crate) fn memory_bytes(&self) -> usize {
        let u = std::mem::size_of::<u32>();
        (self.order.capacity() + self.rank.len() + self.start.capacity()) * u
            + self.half.capacity() * std::mem::size_of::<Half>()
            + self.keys.capacity() * std::mem::size_of::<f64>()
            + self
                .weights
                .as_ref()
                .map_or(0, |w| w.capacity() * std::mem::size_of::<f64>())
            + self.landmarks.get().map_or(0, Landmarks::memory_bytes)
    }
}

/// Something that runs with a distance function, monomorphised per metric by
/// [`with_distance`].
pub(crate) trait WithDistance {
    /// The result.
    type Output;
    /// Runs with `distance`, equal bit for bit to [`KeyMetric::distance`].
    fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy>(self, distance: D) -> Self::Output;
}

/// Runs `job` with the distance of `metric` over keys of `key_len` values, unrolled for the
/// 2-norm in 2 and 3 dimensions (the search evaluates it for every edge it relaxes; the
/// general [`KeyMetric::distance`] is a loop over slices that the compiler does not inline
/// there). The unrolled sums add the squares in the same order from the same start, so the
/// results are bit for bit those of [`KeyMetric::distance`] (tested).
pub(crate) fn with_distance<J: WithDistance>(
    metric: KeyMetric,
    key_len: usize,
    job: J,
) -> J::Output {
    use crate::Metric;
    let euclid = matches!(
        metric.metric(),
        Metric::ConfigEuclidean | Metric::WorkspaceEuclidean
    );
    match (euclid, key_len) {
        (true, 2) => job.run(|a: &[f64], b: &[f64]| {
            let (x, y) = (a[0] - b[0], a[1] - b[1]);
            (x * x + y * y).sqrt()
        }),
        (true, 3) => job.run(|a: &[f64], b: &[f64]| {
            let (x, y, z) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
            (x * x + y * y + z * z).sqrt()
        }),
        _ => job.run(move |a: &[f64], b: &[f64]| metric.distance(a, b)),
    }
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
    fn index_renumbers_both_ways_and_keeps_every_edge() {
        // 6 nodes on a line, out of order; a path 0-1-2-3-4-5 by position plus a loop at 5
        let xs = [5.0, 0.0, 3.0, 1.0, 4.0, 2.0];
        let keys: Vec<f64> = xs.iter().flat_map(|&x| [x, 0.0]).collect();
        let by_x = [1u32, 3, 5, 2, 4, 0];
        let mut edges: Vec<Edge> = by_x.windows(2).map(|w| Edge { a: w[0], b: w[1] }).collect();
        edges.push(Edge { a: 0, b: 0 });
        let metric = KeyMetric::new(Metric::ConfigEuclidean, 1);
        let idx = SearchIndex::new(metric, 2, &keys, &edges, None, None);
        // a proposed order that is not a permutation is replaced by the k-d order
        let bad = SearchIndex::new(metric, 2, &keys, &edges, None, Some(vec![0, 0, 1, 2, 3, 4]));
        assert_eq!(bad.order(), idx.order());
        let given = SearchIndex::new(metric, 2, &keys, &edges, None, Some(vec![5, 4, 3, 2, 1, 0]));
        assert_eq!(given.order(), &[5, 4, 3, 2, 1, 0]);
        assert_eq!(given.rank(5), 0);
        assert_eq!(idx.len(), 6);
        for v in 0..6u32 {
            assert_eq!(idx.node(idx.rank(v)), v);
        }
        // search order follows x
        let sorted: Vec<f64> = (0..6).map(|s| idx.key(s)[0]).collect();
        assert_eq!(sorted, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let mut seen = 0;
        for s in 0..6u32 {
            for (i, h) in idx.at(s).iter().enumerate() {
                let e = edges[h.edge as usize];
                let (a, b) = (idx.rank(e.a), idx.rank(e.b));
                assert!((a, b) == (s, h.to) || (b, a) == (s, h.to));
                let slot = idx.range(s).start + i;
                assert_eq!(
                    idx.weight(slot, s),
                    (idx.key(s)[0] - idx.key(h.to)[0]).abs()
                );
                seen += 1;
            }
            let ids: Vec<u32> = idx.at(s).iter().map(|h| h.edge).collect();
            assert!(ids.windows(2).all(|w| w[0] < w[1]));
        }
        assert_eq!(seen, 2 * 5 + 1);
        let given = [7.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let stored = SearchIndex::new(metric, 2, &keys, &edges, Some(&given), None);
        let s = stored.rank(1);
        assert_eq!(stored.weight(stored.range(s).start, s), 7.0);
    }

    struct Apply<'a>(&'a [f64], &'a [f64]);

    impl WithDistance for Apply<'_> {
        type Output = f64;
        fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy>(self, distance: D) -> f64 {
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
            for len in [1usize, 2, 3, 4, 7] {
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
