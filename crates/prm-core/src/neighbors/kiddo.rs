//! The kiddo k-d tree back-end (the default until our own tree in `kd.rs` beat it; kept as a
//! second oracle and as the baseline of `benches/neighbors.rs`).
//!
//! kiddo's tree is const-generic in the dimension, so the tree sits behind a `match` over key
//! lengths 1 to [`MAX_KD_DIM`](super::MAX_KD_DIM); longer keys use [`LinearNeighbors`](super::LinearNeighbors).
//!
//! The tree searches in the Euclidean norm of the keys. Results are made exact for every metric
//! of Table 5.1 by re-ranking: with `c` = [`KeyMetric::euclid_lower_factor`], `metric >= c * 2-norm`,
//! so once `k` candidates with metric distance at most `r` are known, every point at metric
//! distance `<= r` lies within 2-norm `r / c` and one radius search finds them all (including
//! ties, which are then broken by id).

use std::collections::HashMap;

use kiddo::SquaredEuclidean;
use kiddo::float::kdtree::KdTree;

use super::{KeyMetric, NearestNeighbors, Neighbor, key_of, sort_neighbors};

/// Relative slack on search radii, far above the rounding error of a distance evaluation.
const SLACK: f64 = 1e-9;

type Tree<const K: usize> = KdTree<f64, u64, K, 32, u32>;

macro_rules! trees {
    ($($v:ident = $k:literal),* $(,)?) => {
        #[derive(Clone, Debug)]
        enum AnyTree {
            $($v(Tree<$k>),)*
        }

        impl AnyTree {
            fn new(dim: usize) -> Option<Self> {
                match dim {
                    $($k => Some(AnyTree::$v(Tree::<$k>::new())),)*
                    _ => None,
                }
            }

            /// Squared distance and item of the nearest point.
            fn nearest_one(&self, q: &[f64]) -> Option<(f64, u64)> {
                match self {
                    $(AnyTree::$v(t) => {
                        let p: &[f64; $k] = q.try_into().ok()?;
                        if t.size() == 0 {
                            return None;
                        }
                        let n = t.nearest_one::<SquaredEuclidean>(p);
                        Some((n.distance, n.item))
                    })*
                }
            }

            fn add(&mut self, q: &[f64], item: u64) -> bool {
                match self {
                    $(AnyTree::$v(t) => {
                        let Ok(p) = <&[f64; $k]>::try_from(q) else { return false };
                        t.add(p, item);
                        true
                    })*
                }
            }

            /// `(squared distance, item)` of the `n` nearest, nearest first.
            fn nearest_n(&self, q: &[f64], n: usize, out: &mut Vec<(f64, u64)>) {
                out.clear();
                match self {
                    $(AnyTree::$v(t) => {
                        let Ok(p) = <&[f64; $k]>::try_from(q) else { return };
                        out.extend(
                            t.nearest_n::<SquaredEuclidean>(p, n)
                                .into_iter()
                                .map(|r| (r.distance, r.item)),
                        );
                    })*
                }
            }

            /// Items within squared distance `r2` (inclusive), unsorted.
            fn within(&self, q: &[f64], r2: f64, out: &mut Vec<u64>) {
                out.clear();
                match self {
                    $(AnyTree::$v(t) => {
                        let Ok(p) = <&[f64; $k]>::try_from(q) else { return };
                        out.extend(
                            t.within_unsorted::<SquaredEuclidean>(p, r2)
                                .into_iter()
                                .map(|r| r.item),
                        );
                    })*
                }
            }
        }
    };
}

trees!(
    D1 = 1,
    D2 = 2,
    D3 = 3,
    D4 = 4,
    D5 = 5,
    D6 = 6,
    D7 = 7,
    D8 = 8,
    D9 = 9,
    D10 = 10,
    D11 = 11,
    D12 = 12,
    D13 = 13,
    D14 = 14,
    D15 = 15,
    D16 = 16,
);

/// A k-d tree index (kiddo 5) with exact results under any metric of Table 5.1.
///
/// Keys that coincide exactly with a stored key are kept beside it rather than in the tree
/// (kiddo's fixed-size buckets cannot split more than 32 identical points), and keys that are
/// not finite are kept in a list that every query scans; both are reported like any other id.
///
/// # Complexity
/// Insertion `O(log n)`; a k-nearest query `O(k log n)` expected in low dimension (two tree
/// searches when the metric is a max metric or when distances tie at the k-th place).
#[derive(Clone, Debug)]
pub struct KiddoNeighbors {
    metric: KeyMetric,
    key_len: usize,
    tree: AnyTree,
    len: usize,
    /// Ids whose key equals the key of a tree item, by that item.
    duplicates: HashMap<u32, Vec<u32>>,
    /// Ids with non-finite keys.
    unindexed: Vec<u32>,
}

impl KiddoNeighbors {
    /// An empty tree for keys of `key_len` values under `metric`, or `None` when `key_len` is 0
    /// or above [`MAX_KD_DIM`](super::MAX_KD_DIM).
    pub fn new(metric: KeyMetric, key_len: usize) -> Option<Self> {
        Some(Self {
            metric,
            key_len,
            tree: AnyTree::new(key_len)?,
            len: 0,
            duplicates: HashMap::new(),
            unindexed: Vec::new(),
        })
    }

    /// Appends `id` and the ids stored beside it to `out`.
    fn expand(&self, id: u32, out: &mut Vec<u32>) {
        out.push(id);
        if let Some(d) = self.duplicates.get(&id) {
            out.extend_from_slice(d);
        }
    }

    fn finish(
        &self,
        keys: &[f64],
        query: &[f64],
        ids: &[u32],
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    ) {
        out.clear();
        out.extend(
            ids.iter()
                .chain(&self.unindexed)
                .filter(|&&id| Some(id) != exclude)
                .map(|&id| Neighbor {
                    id,
                    distance: self.metric.distance(key_of(keys, self.key_len, id), query),
                }),
        );
        sort_neighbors(out);
        out.dedup_by_key(|n| n.id);
    }
}

impl NearestNeighbors for KiddoNeighbors {
    fn metric(&self) -> KeyMetric {
        self.metric
    }

    fn key_len(&self) -> usize {
        self.key_len
    }

    fn len(&self) -> usize {
        self.len
    }

    fn insert(&mut self, keys: &[f64], id: u32) {
        self.len += 1;
        let key = super::key_of(keys, self.key_len, id);
        if key.len() != self.key_len || !key.iter().all(|v| v.is_finite()) {
            self.unindexed.push(id);
            return;
        }
        if let Some((d2, item)) = self.tree.nearest_one(key)
            && d2 == 0.0
        {
            self.duplicates.entry(item as u32).or_default().push(id);
            return;
        }
        if !self.tree.add(key, u64::from(id)) {
            self.unindexed.push(id);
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
        out.clear();
        if k == 0 || self.len == 0 || !super::askable(query, self.key_len) {
            return;
        }
        // First pass: the Euclidean nearest, one extra to detect ties at the k-th place.
        let want = k + usize::from(exclude.is_some()) + 1;
        let mut raw = Vec::with_capacity(want);
        self.tree.nearest_n(query, want, &mut raw);
        let mut ids = Vec::with_capacity(raw.len() + 4);
        for &(_, item) in &raw {
            self.expand(item as u32, &mut ids);
        }
        let tree_exhausted = raw.len() < want;
        let euclid = matches!(
            self.metric.metric(),
            crate::Metric::ConfigEuclidean | crate::Metric::WorkspaceEuclidean
        );
        // Fast path: Euclidean metric, no duplicates among the candidates, and a clear gap
        // between the k-th and the extra candidate (or the tree holds nothing more).
        let no_dups = ids.len() == raw.len();
        if euclid && no_dups {
            let excluded = exclude.is_some_and(|e| ids.contains(&e));
            let kth = k + usize::from(excluded);
            let gap = tree_exhausted
                || (raw.len() > kth
                    && raw[kth].0 > raw[kth - 1].0 * (1.0 + 4.0 * SLACK) + f64::MIN_POSITIVE);
            if gap {
                self.finish(keys, query, &ids, exclude, out);
                out.truncate(k);
                return;
            }
        }
        if tree_exhausted {
            self.finish(keys, query, &ids, exclude, out);
            out.truncate(k);
            return;
        }
        // Exact pass: r = k-th metric distance among the candidates bounds the true k-th
        // distance; everything within metric r lies within 2-norm r / c.
        self.finish(keys, query, &ids, exclude, out);
        let finite: Vec<f64> = out
            .iter()
            .map(|n| n.distance)
            .filter(|d| d.is_finite())
            .collect();
        let Some(&r) = finite.get(k.saturating_sub(1)).or(finite.last()) else {
            out.truncate(k);
            return;
        };
        let c = self.metric.euclid_lower_factor(self.key_len);
        let e = r / c;
        let r2 = e * e * (1.0 + SLACK) + f64::MIN_POSITIVE;
        let mut hits = Vec::new();
        self.tree.within(query, r2, &mut hits);
        ids.clear();
        for &item in &hits {
            self.expand(item as u32, &mut ids);
        }
        self.finish(keys, query, &ids, exclude, out);
        out.truncate(k);
    }

    fn within(
        &self,
        keys: &[f64],
        query: &[f64],
        radius: f64,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    ) {
        out.clear();
        if self.len == 0 || !super::askable(query, self.key_len) || radius.is_nan() || radius < 0.0
        {
            return;
        }
        let c = self.metric.euclid_lower_factor(self.key_len);
        let e = radius / c;
        let r2 = e * e * (1.0 + SLACK) + f64::MIN_POSITIVE;
        let mut hits = Vec::new();
        self.tree.within(query, r2, &mut hits);
        let mut ids = Vec::with_capacity(hits.len());
        for &item in &hits {
            self.expand(item as u32, &mut ids);
        }
        self.finish(keys, query, &ids, exclude, out);
        out.retain(|n| n.distance <= radius);
    }
}

#[cfg(test)]
mod tests {
    use super::super::LinearNeighbors;
    use super::*;
    use crate::Metric;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every back-end answers a query that is not finite, or of the wrong length, with no
    /// neighbours (a max metric that skipped the NaN coordinate found some by a linear scan,
    /// none by a tree).
    #[test]
    fn queries_that_are_not_finite_have_no_neighbours() {
        use super::super::{KdNeighbors, NeighborIndex};
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for metric in [Metric::ConfigEuclidean, Metric::ConfigMax] {
            let km = KeyMetric::new(metric, 1);
            let dim = 3;
            let keys: Vec<f64> = (0..300 * dim).map(|_| rng.random::<f64>()).collect();
            let mut lin = LinearNeighbors::new(km, dim);
            let mut kd = KdNeighbors::new(km, dim).unwrap();
            let mut ki = KiddoNeighbors::new(km, dim).unwrap();
            for id in 0..300 {
                lin.insert(&keys, id);
                kd.insert(&keys, id);
                ki.insert(&keys, id);
            }
            let index = NeighborIndex::from_keys(km, dim, &keys);
            let all: [&dyn NearestNeighbors; 4] = [&lin, &kd, &ki, &index];
            for query in [
                vec![0.5, f64::NAN, 0.5],
                vec![f64::INFINITY, 0.5, 0.5],
                vec![0.5, 0.5],
                vec![0.5; 4],
            ] {
                for nn in all {
                    let mut out = vec![Neighbor {
                        id: 9,
                        distance: 0.0,
                    }];
                    nn.nearest(&keys, &query, 5, None, &mut out);
                    assert!(out.is_empty(), "{metric:?} {query:?}: {out:?}");
                    out.push(Neighbor {
                        id: 9,
                        distance: 0.0,
                    });
                    nn.within(&keys, &query, 10.0, None, &mut out);
                    assert!(out.is_empty(), "{metric:?} {query:?}: {out:?}");
                }
            }
            let mut a = Vec::new();
            let mut b = Vec::new();
            ki.within(&keys, &[0.5; 3], 0.3, None, &mut a);
            lin.within(&keys, &[0.5; 3], 0.3, None, &mut b);
            assert!(!a.is_empty() && a == b);
        }
    }

    fn compare(metric: Metric, dim: usize, group: usize, grid: bool) {
        let km = KeyMetric::new(metric, group);
        let mut kd = KiddoNeighbors::new(km, dim).unwrap();
        let mut lin = LinearNeighbors::new(km, dim);
        let mut rng = ChaCha8Rng::seed_from_u64(dim as u64);
        let n = 300;
        let mut keys = Vec::new();
        for id in 0..n {
            for _ in 0..dim {
                let v: f64 = if grid {
                    f64::from(rng.random_range(0..4u8))
                } else {
                    rng.random()
                };
                keys.push(v);
            }
            kd.insert(&keys, id);
            lin.insert(&keys, id);
        }
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for i in 0..40u32 {
            let q: Vec<f64> = keys[i as usize * dim..(i as usize + 1) * dim].to_vec();
            for k in [1, 5, 17] {
                kd.nearest(&keys, &q, k, Some(i), &mut a);
                lin.nearest(&keys, &q, k, Some(i), &mut b);
                assert_eq!(a, b, "{metric} dim {dim} k {k}");
            }
            kd.within(&keys, &q, 0.3, None, &mut a);
            lin.within(&keys, &q, 0.3, None, &mut b);
            assert_eq!(a, b, "{metric} dim {dim} within");
        }
    }

    #[test]
    fn matches_linear_scan() {
        for m in Metric::ALL {
            for dim in [1, 2, 3, 6] {
                compare(m, dim, if dim % 2 == 0 { 2 } else { 1 }, false);
            }
            // many exact ties and identical keys (more than a bucket)
            compare(m, 2, 2, true);
        }
    }

    #[test]
    fn too_long_keys_have_no_tree() {
        assert!(KiddoNeighbors::new(KeyMetric::new(Metric::ConfigEuclidean, 1), 17).is_none());
        assert!(KiddoNeighbors::new(KeyMetric::new(Metric::ConfigEuclidean, 1), 0).is_none());
    }
}
