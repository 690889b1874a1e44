//! Our own bucket k-d tree: runtime dimension, exact under every metric of Table 5.1 in one
//! pass, no allocation per query.
//!
//! **Why not kiddo** (the project rule: a hand-written structure must beat the crate in a
//! criterion bench). `benches/neighbors.rs` measures both on the access pattern of a roadmap
//! build: insert n uniform keys one by one, then ask the k = 10 nearest of every key. CPU time
//! per insert-all-then-query-all (`perf stat -e task-clock` on the same workload, 2-core
//! machine under a load of about 4, two runs each):
//!
//! | keys, metric            | this tree  | kiddo 5    |
//! |-------------------------|------------|------------|
//! | 10,000 2-D, Euclidean   | 10-12 ms   | 12-14 ms   |
//! | 100,000 2-D, Euclidean  | 138-175 ms | 195-250 ms |
//! | 10,000 3-D, Euclidean   | 15 ms      | 16-17 ms   |
//! | 10,000 7-D, Euclidean   | 73-78 ms   | 81-93 ms   |
//! | 10,000 7-D, max metric  | 63-84 ms   | 770-840 ms |
//!
//! [`KiddoNeighbors`](super::KiddoNeighbors) stays as a second oracle and as the baseline.
//! The gains come from
//! - searching in the roadmap's own metric (the coordinate distances from the query to a
//!   cell bound all four metrics of Table 5.1 from below, since each grows with every
//!   coordinate distance), so the max metrics need no second, wider Euclidean search and no
//!   re-ranking pass; squared distances for the Euclidean metrics, with one extra candidate
//!   to catch ties the square root's rounding could create at the k-th place;
//! - bucket keys stored column by column, so a bucket's 32 distances vectorise; keys of four
//!   values or more as `f32` offsets from the bucket's first key, ranked in `f32` and
//!   re-ranked exactly from the roadmap's keys only where they can enter the answer (half the
//!   memory, twice the values per vector step; see [`KeyStore`] and [`Rank::slack`]);
//! - keeping the `k` best in the caller's output vector by insertion (k is small), instead of
//!   a heap allocated per query and sorted at the end;
//! - handling identical keys while splitting a full bucket (they hang off one stored id), so
//!   an insertion is one descent, not a nearest-one search plus a descent;
//! - flat arrays of nodes, bucket ids and bucket keys, so one type serves every key length
//!   (const generics only in the small distance kernels).
//!
//! Buckets hold up to [`BUCKET`] keys; a full bucket splits at the median of its widest
//! coordinate (ties moved so both sides are non-empty). A tree made deep by ordered insertions
//! is rebuilt balanced (median splits), at most geometrically often, so insertion stays
//! `O(log n)` amortised for random keys and never worse than `O(n / BUCKET)` per insertion.

use std::collections::HashMap;

use super::{KeyMetric, NearestNeighbors, Neighbor, key_of, sort_neighbors};

/// The longest key the k-d tree is used for (16: e.g. 8 planar workspace points); longer keys
/// fall back to the linear scan, where a k-d tree stops paying off.
pub const MAX_KD_DIM: usize = 16;

/// Keys per bucket.
pub const BUCKET: usize = 32;

/// Keys sampled to choose the split of a big node in a bulk build.
const SAMPLE: usize = 255;

/// Nodes of a bulk build with more records than this have their two halves built as separate
/// parts, in parallel with the `rayon` feature (see [`Part`]); fixed, so the tree never
/// depends on the thread count.
const PAR_BUILD: usize = 4096;

/// Marks a leaf in [`Node::dim`].
const LEAF: u32 = u32::MAX;

/// Relative slack on pruning bounds: a computed distance can be an ulp or so below the
/// computed plane distance (rounding of squares and square roots), never more than this.
const SLACK: f64 = 1e-12;

/// How full a bulk build leaves its buckets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fill {
    /// At most 3/4 full (median splits): room for the insertions of a growing roadmap.
    Spare,
    /// Full but for one bucket below each node split at a sampled median, and more where
    /// ties force a median split (each other split leaves a whole number of buckets below
    /// it): the least memory, for a tree that is done growing ([`KdNeighbors::pack`]).
    Full,
}

/// A tree node: inner (`dim`, `split`, children `a` (keys `< split`) and `b`), or a leaf
/// (`dim == LEAF`, bucket `a`).
#[derive(Clone, Copy, Debug)]
struct Node {
    split: f64,
    dim: u32,
    a: u32,
    b: u32,
}

impl Node {
    fn leaf(bucket: u32) -> Self {
        Self {
            split: 0.0,
            dim: LEAF,
            a: bucket,
            b: 0,
        }
    }
}

/// Keys of this length and more are kept as `f32` offsets (see [`KeyStore`]); shorter ones
/// exactly. Measured (docs/benchmarks.md, "Sixth session"): `f32` offsets for every length
/// made the 2-D and 3-D builds 4 % more instructions and 30–40 % slower at 10⁵ samples (the
/// exact re-ranking reads each candidate's key from the roadmap, out of the bucket), while on
/// 7-D roadmaps the nearest-node search from arm7's start takes 13 % fewer instructions and
/// about 1.3x less time, and the roadmap 39 bytes a node less.
const F32_FROM: usize = 4;

/// The keys of a tree's buckets, `BUCKET` slots per bucket, column by column (coordinate `d`
/// of slot `j` of bucket `b` at `(b * key_len + d) * BUCKET + j`, so a bucket's distances
/// vectorise), in one of two forms by key length:
/// - `exact` (keys shorter than [`F32_FROM`]): the keys themselves;
/// - `approx` (longer keys): each key less its bucket's `origin` (the bucket's first key),
///   rounded to `f32`: half the memory and twice the values per vector step; the search ranks
///   them in `f32` and re-ranks exactly, from the roadmap's keys, only the keys that can
///   enter the result ([`Rank::slack`]). `reach` is per bucket the largest `|x_d − origin_d|`.
#[derive(Clone, Debug, Default)]
struct KeyStore {
    approximate: bool,
    exact: Vec<f64>,
    approx: Vec<f32>,
    origin: Vec<f64>,
    reach: Vec<f64>,
}

impl KeyStore {
    fn new(key_len: usize) -> Self {
        Self {
            approximate: key_len >= F32_FROM,
            ..Self::default()
        }
    }

    fn with_capacity(key_len: usize, buckets: usize) -> Self {
        let mut s = Self::new(key_len);
        if s.approximate {
            s.approx.reserve(buckets * BUCKET * key_len);
            s.origin.reserve(buckets * key_len);
            s.reach.reserve(buckets);
        } else {
            s.exact.reserve(buckets * BUCKET * key_len);
        }
        s
    }

    fn add_bucket(&mut self, kl: usize) {
        if self.approximate {
            self.approx.resize(self.approx.len() + BUCKET * kl, 0.0);
            self.origin.resize(self.origin.len() + kl, 0.0);
            self.reach.push(0.0);
        } else {
            self.exact.resize(self.exact.len() + BUCKET * kl, 0.0);
        }
    }

    /// Writes `key` into slot `j` of bucket `b` (slot 0 sets an approximate bucket's origin).
    #[inline]
    fn put(&mut self, kl: usize, b: usize, j: usize, key: &[f64]) {
        // (`key` has `kl` values for every caller; `take` and `zip` keep a shorter one, from
        // a `keys` slice that breaks the `insert` contract, from writing past its slot)
        if !self.approximate {
            for (d, &v) in key.iter().enumerate().take(kl) {
                self.exact[(b * kl + d) * BUCKET + j] = v;
            }
            return;
        }
        let origin = &mut self.origin[b * kl..(b + 1) * kl];
        if j == 0 {
            origin.iter_mut().zip(key).for_each(|(o, &v)| *o = v);
            self.reach[b] = 0.0;
        }
        let mut reach = self.reach[b];
        for (d, (&v, &o)) in key.iter().zip(origin.iter()).enumerate() {
            let off = v - o;
            reach = reach.max(off.abs());
            self.approx[(b * kl + d) * BUCKET + j] = off as f32;
        }
        self.reach[b] = reach;
    }

    fn extend(&mut self, other: &KeyStore) {
        self.exact.extend_from_slice(&other.exact);
        self.approx.extend_from_slice(&other.approx);
        self.origin.extend_from_slice(&other.origin);
        self.reach.extend_from_slice(&other.reach);
    }

    fn shrink(&mut self) {
        self.exact.shrink_to_fit();
        self.approx.shrink_to_fit();
        self.origin.shrink_to_fit();
        self.reach.shrink_to_fit();
    }

    fn memory_bytes(&self) -> usize {
        (self.exact.capacity() + self.origin.capacity() + self.reach.capacity()) * 8
            + self.approx.capacity() * 4
    }
}

/// A bucket k-d tree with exact results under any metric of Table 5.1.
///
/// The tree keeps its own copy of the keys, bucket by bucket (so a search reads contiguous
/// memory): exact for keys of up to three values, `f32` offsets for longer ones, whose
/// candidates are re-ranked from the `keys` every call passes. Keys that coincide exactly
/// with more than a bucketful of others hang off one stored id, and keys that are not finite
/// are kept in a list every query scans; both are reported like any other id.
///
/// # Complexity
/// Insertion `O(log n)` amortised for keys in random order; a k-nearest query `O(k + log n)`
/// expected in low dimension.
#[derive(Clone, Debug)]
pub struct KdNeighbors {
    metric: KeyMetric,
    key_len: usize,
    nodes: Vec<Node>,
    bucket_len: Vec<u32>,
    /// `BUCKET` slots per bucket.
    bucket_ids: Vec<u32>,
    /// The buckets' keys, column by column.
    store: KeyStore,
    len: usize,
    /// Ids with finite keys: stored in buckets, or hanging off a stored id with an identical
    /// key ([`duplicates`](Self::duplicates)).
    in_tree: usize,
    /// Ids whose key equals the key of a stored id, by that id.
    duplicates: HashMap<u32, Vec<u32>>,
    /// Ids with non-finite keys.
    unindexed: Vec<u32>,
    /// Deepest leaf (root = 0).
    depth: u32,
    /// `in_tree` at the last balanced rebuild.
    rebuilt_at: usize,
    /// Whether the tree is as [`pack`](Self::pack) leaves it (no insertion since).
    packed: bool,
    /// Whether the ids are exactly `0..len`, each once, as [`from_keys`](Self::from_keys)
    /// makes them and a roadmap inserts them (what [`pack`](Self::pack)'s rebuild from the
    /// keys alone relies on).
    sequential: bool,
}

impl KdNeighbors {
    /// An empty tree for keys of `key_len` values under `metric`, or `None` when `key_len` is 0
    /// or above [`MAX_KD_DIM`].
    pub fn new(metric: KeyMetric, key_len: usize) -> Option<Self> {
        if key_len == 0 || key_len > MAX_KD_DIM {
            return None;
        }
        Some(Self {
            metric,
            key_len,
            nodes: Vec::new(),
            bucket_len: Vec::new(),
            bucket_ids: Vec::new(),
            store: KeyStore::new(key_len),
            len: 0,
            in_tree: 0,
            duplicates: HashMap::new(),
            unindexed: Vec::new(),
            depth: 0,
            rebuilt_at: 0,
            packed: false,
            sequential: true,
        })
    }

    /// Every stored id once, bucket after bucket in depth-first order of the tree (each id's
    /// duplicates right after it, ids with non-finite keys last): nearby keys come out
    /// nearby, an order for memory locality. `O(n)`.
    pub fn spatial_order(&self) -> Vec<u32> {
        let mut out = Vec::with_capacity(self.len);
        if !self.nodes.is_empty() {
            let mut stack = vec![0usize];
            while let Some(i) = stack.pop() {
                let n = self.nodes[i];
                if n.dim == LEAF {
                    let b = n.a as usize;
                    let len = self.bucket_len[b] as usize;
                    for &id in &self.bucket_ids[b * BUCKET..b * BUCKET + len] {
                        out.push(id);
                        if let Some(d) = self.duplicates.get(&id) {
                            out.extend_from_slice(d);
                        }
                    }
                } else {
                    stack.push(n.b as usize);
                    stack.push(n.a as usize);
                }
            }
        }
        out.extend_from_slice(&self.unindexed);
        out
    }

    /// A tree holding ids `0..n` with keys `keys` (`n * key_len` values, id after id), built
    /// at once by median splits in `O(n log n)`; `None` like [`new`](Self::new). With the
    /// `rayon` feature the two halves of big nodes are built in parallel; the tree is the
    /// same for any thread count.
    ///
    /// Queries answer exactly as on a tree built by inserting the same keys one by one (every
    /// answer is exact and sorted by `(distance, id)`); later insertions work as usual.
    /// Keys that are not finite are kept aside like [`insert`](NearestNeighbors::insert)
    /// does, and a trailing partial key is ignored.
    pub fn from_keys(metric: KeyMetric, key_len: usize, keys: &[f64]) -> Option<Self> {
        Self::from_keys_with(metric, key_len, keys, Fill::Spare)
    }

    /// [`from_keys`](Self::from_keys) with full buckets, for keys that are all there is: what
    /// [`pack`](Self::pack) makes of a tree filled with the same keys, in one build (the same
    /// tree where `pack` rebuilds from the keys; a rebuild from the buckets reads the keys in
    /// another order and may split differently, with the same answers).
    pub fn packed_from_keys(metric: KeyMetric, key_len: usize, keys: &[f64]) -> Option<Self> {
        let mut tree = Self::from_keys_with(metric, key_len, keys, Fill::Full)?;
        tree.shrink();
        tree.packed = true;
        Some(tree)
    }

    fn from_keys_with(metric: KeyMetric, key_len: usize, keys: &[f64], fill: Fill) -> Option<Self> {
        let mut tree = Self::new(metric, key_len)?;
        let n = keys.len() / key_len;
        let keys = &keys[..n * key_len];
        #[cfg(feature = "rayon")]
        let all_finite = {
            use rayon::prelude::*;
            keys.par_iter().with_min_len(4096).all(|v| v.is_finite())
        };
        #[cfg(not(feature = "rayon"))]
        let all_finite = keys.iter().all(|v| v.is_finite());
        if all_finite {
            // the usual case, without listing the ids
            tree.len = n;
            tree.in_tree = n;
            tree.build_all(None, keys, fill);
            tree.rebuilt_at = tree.in_tree;
            return Some(tree);
        }
        let finite: Vec<u32> = keys
            .chunks_exact(key_len)
            .enumerate()
            .filter(|(_, k)| k.iter().all(|v| v.is_finite()))
            .map(|(i, _)| i as u32)
            .collect();
        tree.len = n;
        tree.in_tree = finite.len();
        if finite.len() < n {
            let mut is_finite = vec![false; n];
            for &i in &finite {
                is_finite[i as usize] = true;
            }
            tree.unindexed = (0..n as u32).filter(|&i| !is_finite[i as usize]).collect();
        }
        if finite.is_empty() {
            return Some(tree);
        }
        let compact: Vec<f64> = finite
            .iter()
            .flat_map(|&i| keys[i as usize * key_len..(i as usize + 1) * key_len].iter())
            .copied()
            .collect();
        tree.build_all(Some(&finite), &compact, fill);
        tree.rebuilt_at = tree.in_tree;
        Some(tree)
    }

    /// Gives back the spare capacity of the tree's vectors.
    pub fn shrink(&mut self) {
        self.nodes.shrink_to_fit();
        self.bucket_len.shrink_to_fit();
        self.bucket_ids.shrink_to_fit();
        self.store.shrink();
        self.unindexed.shrink_to_fit();
    }

    /// Heap memory held by the tree, in bytes.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.bucket_len.capacity() * 4
            + self.bucket_ids.capacity() * 4
            + self.store.memory_bytes()
            + self.unindexed.capacity() * 4
            + self
                .duplicates
                .values()
                .map(|v| v.capacity() * 4 + 32)
                .sum::<usize>()
    }

    fn new_bucket(&mut self) -> u32 {
        let b = self.bucket_len.len() as u32;
        self.bucket_len.push(0);
        self.bucket_ids.resize(self.bucket_ids.len() + BUCKET, 0);
        self.store.add_bucket(self.key_len);
        b
    }

    fn push_into(&mut self, bucket: u32, id: u32, key: &[f64]) {
        let b = bucket as usize;
        let j = self.bucket_len[b] as usize;
        self.bucket_ids[b * BUCKET + j] = id;
        self.store.put(self.key_len, b, j, key);
        self.bucket_len[b] += 1;
    }

    /// Coordinate `d` of the key of `id` in `keys` (NaN if `keys` does not hold it, which
    /// the callers' contract rules out).
    #[inline]
    fn coord_of(&self, keys: &[f64], id: u32, d: usize) -> f64 {
        key_of(keys, self.key_len, id)
            .get(d)
            .copied()
            .unwrap_or(f64::NAN)
    }

    /// The split (dimension, value) of the keys of full bucket `b` plus `key`: the widest
    /// coordinate at its median, moved so both sides (`< split`, `>= split`) are non-empty;
    /// `None` when all the keys are identical.
    fn choose_split(&self, keys: &[f64], b: usize, key: &[f64]) -> Option<(usize, f64)> {
        let n = self.bucket_len[b] as usize;
        let ids = &self.bucket_ids[b * BUCKET..b * BUCKET + n];
        let mut best = (0usize, 0.0f64);
        for (d, &kd) in key.iter().enumerate().take(self.key_len) {
            let (mut lo, mut hi) = (kd, kd);
            for &id in ids {
                let v = self.coord_of(keys, id, d);
                lo = lo.min(v);
                hi = hi.max(v);
            }
            if hi - lo > best.1 {
                best = (d, hi - lo);
            }
        }
        if best.1 <= 0.0 {
            return None;
        }
        let d = best.0;
        let mut vals = [0.0f64; BUCKET + 1];
        for (v, &id) in vals.iter_mut().zip(ids) {
            *v = self.coord_of(keys, id, d);
        }
        vals[n] = key[d];
        let vals = &mut vals[..=n];
        vals.sort_unstable_by(f64::total_cmp);
        split_of(vals).map(|s| (d, s))
    }

    /// Splits full leaf `node` (bucket `b`) at `(dim, split)`, re-encoding both halves from
    /// their exact keys in `keys`.
    fn split_leaf(&mut self, keys: &[f64], node: usize, b: u32, dim: usize, split: f64) {
        let right = self.new_bucket();
        let bu = b as usize;
        let n = self.bucket_len[bu] as usize;
        let mut ids = [0u32; BUCKET];
        ids[..n].copy_from_slice(&self.bucket_ids[bu * BUCKET..bu * BUCKET + n]);
        self.bucket_len[bu] = 0;
        for &id in &ids[..n] {
            let key = key_of(keys, self.key_len, id);
            let to = if key.get(dim).copied().unwrap_or(f64::NAN) < split {
                b
            } else {
                right
            };
            self.push_into(to, id, key);
        }
        let left_node = self.nodes.len() as u32;
        self.nodes.push(Node::leaf(b));
        self.nodes.push(Node::leaf(right));
        self.nodes[node] = Node {
            split,
            dim: dim as u32,
            a: left_node,
            b: left_node + 1,
        };
    }

    /// Whether the tree is deep enough, and has grown enough since the last rebuild, to be
    /// rebuilt balanced.
    fn needs_rebuild(&self) -> bool {
        let buckets = self.bucket_len.len().max(1);
        let balanced = usize::BITS - buckets.leading_zeros();
        self.depth > 3 * balanced + 8
            && self.in_tree > self.rebuilt_at + self.rebuilt_at / 4 + BUCKET
    }

    /// Rebuilds the tree balanced: median splits of the widest coordinate, buckets 3/4 full.
    fn rebuild(&mut self, all_keys: &[f64]) {
        self.rebuild_with(all_keys, Fill::Spare);
    }

    /// Rebuilds the tree with full buckets and gives back spare capacity (no rebuild when
    /// nothing was inserted since the last packing, or when at least 90 % of the buckets'
    /// slots are in use), for a tree that is done growing: about 10 bytes a 2-D key less than
    /// a tree grown by insertions or built with room for them (buckets half to three
    /// quarters full). `keys` holds every stored id's key, as for the queries (where it does
    /// not, the tree is left as it is). Answers are unchanged (every answer is exact); later
    /// insertions work as usual, splitting the full buckets they reach.
    ///
    /// # Complexity
    /// `O(n log n)`, in parallel with the `rayon` feature; the tree is the same for any
    /// thread count.
    pub fn pack(&mut self, keys: &[f64]) {
        if self.packed {
            return;
        }
        // one bucket at most, or at least 90 % of the slots used (a packed tree that got a
        // few insertions): too little to gain for a rebuild
        let slots = self.bucket_len.len() * BUCKET;
        if self.in_tree > BUCKET && self.in_tree * 10 < slots * 9 {
            let n = self.len;
            if self.sequential
                && self.in_tree == n
                && self.duplicates.is_empty()
                && keys.len() >= n * self.key_len
            {
                // every id `0..n` is in a bucket: built from the keys as they are, in parallel
                self.rebuild_from(None, &keys[..n * self.key_len], Fill::Full);
            } else {
                self.rebuild_with(keys, Fill::Full);
            }
        }
        self.shrink();
        self.packed = true;
    }

    fn rebuild_with(&mut self, all_keys: &[f64], fill: Fill) {
        let kl = self.key_len;
        let mut ids = Vec::with_capacity(self.in_tree);
        let mut keys = Vec::with_capacity(self.in_tree * kl);
        for b in 0..self.bucket_len.len() {
            for &id in &self.bucket_ids[b * BUCKET..b * BUCKET + self.bucket_len[b] as usize] {
                let key = key_of(all_keys, kl, id);
                if key.len() != kl {
                    // `all_keys` does not hold every stored id's key (a broken contract):
                    // the tree is kept as it is rather than rebuilt from misaligned keys
                    return;
                }
                ids.push(id);
                keys.extend_from_slice(key);
            }
        }
        self.rebuild_from(Some(&ids), &keys, fill);
    }

    /// Empties the tree's buckets and builds it again from `ids` (`None`: `0..n`) and their
    /// keys, as [`build_all`](Self::build_all) does (duplicates and non-finite ids stay).
    fn rebuild_from(&mut self, ids: Option<&[u32]>, keys: &[f64], fill: Fill) {
        self.nodes.clear();
        self.bucket_len.clear();
        self.bucket_ids.clear();
        self.store = KeyStore::new(self.key_len);
        self.depth = 0;
        self.build_all(ids, keys, fill);
        self.rebuilt_at = self.in_tree;
    }

    /// Builds the tree (which must be empty) from `ids` (`None`: `0..n`) and their finite
    /// keys (`keys`, `key_len` values per id, in the order of `ids`).
    fn build_all(&mut self, ids: Option<&[u32]>, keys: &[f64], fill: Fill) {
        if keys.len() < self.key_len {
            return;
        }
        macro_rules! dispatch {
            ($($k:literal)*) => {
                match self.key_len {
                    $($k => self.build_records::<$k>(ids, keys, fill),)*
                    _ => {}
                }
            };
        }
        dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    }

    /// [`build_all`](Self::build_all) for keys of `K` values: records (id and key) are
    /// permuted in place, so every level reads contiguous memory, and big subtrees are built
    /// in parallel ([`Part::build`]).
    fn build_records<const K: usize>(&mut self, ids: Option<&[u32]>, keys: &[f64], fill: Fill) {
        let rec = |(i, k): (usize, &[f64])| {
            let id = ids.map_or(i as u32, |ids| ids.get(i).copied().unwrap_or(i as u32));
            let mut key = [0.0; K];
            key.copy_from_slice(k);
            (id, key)
        };
        #[cfg(feature = "rayon")]
        let mut recs: Vec<(u32, [f64; K])> = {
            use rayon::prelude::*;
            let mut recs = Vec::new();
            keys.par_chunks_exact(K)
                .enumerate()
                .with_min_len(4096)
                .map(rec)
                .collect_into_vec(&mut recs);
            recs
        };
        #[cfg(not(feature = "rayon"))]
        let mut recs: Vec<(u32, [f64; K])> = keys.chunks_exact(K).enumerate().map(rec).collect();
        let part = Part::build(&mut recs, fill);
        self.nodes = part.nodes;
        self.bucket_len = part.bucket_len;
        self.bucket_ids = part.bucket_ids;
        self.store = part.store;
        self.depth = part.depth;
        for (first, ids) in part.duplicates {
            self.duplicates.entry(first).or_default().extend(ids);
        }
    }

    /// Offers `id` at `distance` (and the ids identical to it) to the sorted best list `out`
    /// of at most `k`.
    #[inline(always)]
    fn offer(
        &self,
        id: u32,
        distance: f64,
        k: usize,
        exclude: Option<u32>,
        finite: bool,
        out: &mut Vec<Neighbor>,
    ) {
        if Some(id) != exclude {
            offer_one(Neighbor { id, distance }, k, out, finite);
        }
        if !self.duplicates.is_empty()
            && let Some(d) = self.duplicates.get(&id)
        {
            for &other in d {
                if Some(other) != exclude {
                    offer_one(
                        Neighbor {
                            id: other,
                            distance,
                        },
                        k,
                        out,
                        finite,
                    );
                }
            }
        }
    }

    /// The k-nearest search below `node` in `rank` units, keeping the `want` best in `out`;
    /// `prune` is false for a query with a non-finite value, where the plane distance bounds
    /// nothing (`f64::max` skips NaN). `leaves` reads the buckets ([`Leaves`]).
    ///
    /// `off` holds the distance from the query to the current cell along each coordinate; a
    /// cell is skipped when [`Rank::cell`] of it exceeds the current `want`-th best.
    #[allow(clippy::too_many_arguments)]
    fn knn<'k, R: Rank, L: Leaves<'k>>(
        &self,
        rank: &R,
        leaves: L,
        node: usize,
        query: &[f64],
        want: usize,
        exclude: Option<u32>,
        prune: bool,
        off: &mut [f64; MAX_KD_DIM],
        out: &mut Vec<Neighbor>,
    ) {
        let n = self.nodes[node];
        let kl = self.key_len;
        if n.dim == LEAF {
            let b = n.a as usize;
            match leaves.keys() {
                Some(keys) => self.scan_f32(rank, keys, b, query, want, exclude, prune, out),
                None => self.scan_exact(rank, b, query, want, exclude, prune, out),
            }
            return;
        }
        let dim = n.dim as usize;
        let diff = query[dim] - n.split;
        let (near, far) = if diff < 0.0 { (n.a, n.b) } else { (n.b, n.a) };
        self.knn(
            rank,
            leaves,
            near as usize,
            query,
            want,
            exclude,
            prune,
            off,
            out,
        );
        let old = off[dim];
        off[dim] = diff.abs();
        if !prune
            || out.len() < want
            || may_hold(rank.cell(&off[..kl]), bound(out[out.len() - 1].distance))
        {
            self.knn(
                rank,
                leaves,
                far as usize,
                query,
                want,
                exclude,
                prune,
                off,
                out,
            );
        }
        off[dim] = old;
    }

    /// [`knn`](Self::knn) from the root, reading the buckets as the store holds them.
    #[allow(clippy::too_many_arguments)]
    fn knn_root<R: Rank>(
        &self,
        rank: &R,
        keys: &[f64],
        query: &[f64],
        want: usize,
        exclude: Option<u32>,
        prune: bool,
        out: &mut Vec<Neighbor>,
    ) {
        let off = &mut [0.0; MAX_KD_DIM];
        if self.store.approximate {
            self.knn(
                rank,
                F32Columns(keys),
                0,
                query,
                want,
                exclude,
                prune,
                off,
                out,
            );
        } else {
            self.knn(rank, ExactColumns, 0, query, want, exclude, prune, off, out);
        }
    }

    /// A leaf of exact columns: every slot ranked exactly, in vector steps.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn scan_exact<R: Rank>(
        &self,
        rank: &R,
        b: usize,
        query: &[f64],
        want: usize,
        exclude: Option<u32>,
        prune: bool,
        out: &mut Vec<Neighbor>,
    ) {
        let kl = self.key_len;
        let len = self.bucket_len[b] as usize;
        let cols = &self.store.exact[b * kl * BUCKET..(b + 1) * kl * BUCKET];
        let ids = &self.bucket_ids[b * BUCKET..b * BUCKET + len];
        let mut ranks = [0.0f64; BUCKET];
        rank.bucket(cols, kl, query, len, &mut ranks);
        let dups = !self.duplicates.is_empty();
        for (group, ids) in ranks.chunks(GROUP).zip(ids.chunks(GROUP)) {
            // a full list and a group all farther than its worst: nothing to offer (a
            // minimum of 8 values in vector steps instead of 8 comparisons)
            if prune && !dups && out.len() == want {
                let nearest = group.iter().copied().fold(f64::INFINITY, f64::min);
                if nearest > out[want - 1].distance {
                    continue;
                }
            }
            for (&d, &id) in group.iter().zip(ids) {
                self.consider(id, d, dups, want, exclude, prune, out);
            }
        }
    }

    /// Offers `id` at rank `d` if it can enter the best `want` (with `dups`, every id is
    /// offered: an identical key with a smaller id may tie the worst).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn consider(
        &self,
        id: u32,
        d: f64,
        dups: bool,
        want: usize,
        exclude: Option<u32>,
        prune: bool,
        out: &mut Vec<Neighbor>,
    ) {
        if dups || out.len() < want || better(d, id, &out[out.len() - 1], prune) {
            self.offer(id, d, want, exclude, prune, out);
        }
    }

    /// A leaf of `f32` offsets: the `f32` ranks of its slots ([`Rank::approx`]) pass on only
    /// the keys (and groups of keys) that can beat the current `want`-th best by the bucket's
    /// [`Rank::slack`]; those are ranked exactly from `keys`, so answers are exact.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn scan_f32<R: Rank>(
        &self,
        rank: &R,
        keys: &[f64],
        b: usize,
        query: &[f64],
        want: usize,
        exclude: Option<u32>,
        prune: bool,
        out: &mut Vec<Neighbor>,
    ) {
        let kl = self.key_len;
        let len = self.bucket_len[b] as usize;
        let ids = &self.bucket_ids[b * BUCKET..b * BUCKET + len];
        let dups = !self.duplicates.is_empty();
        let offer = |id: u32, out: &mut Vec<Neighbor>| {
            let d = rank.exact(key_of(keys, kl, id), query);
            self.consider(id, d, dups, want, exclude, prune, out);
        };
        // the query as f32 offsets from the bucket's origin, and how far below the exact
        // ranks the f32 ones can be (none: a non-finite query, or values f32 cannot hold)
        let mut qf = [0.0f32; MAX_KD_DIM];
        let slack = prune
            .then(|| {
                let origin = &self.store.origin[b * kl..(b + 1) * kl];
                let reach = self.store.reach[b];
                let (mut sum2, mut max) = (0.0f64, 0.0f64);
                for ((f, &x), &o) in qf.iter_mut().zip(query).zip(origin) {
                    let d = x - o;
                    *f = d as f32;
                    let a = reach + d.abs();
                    sum2 += a * a;
                    max = max.max(a);
                }
                rank.slack(kl, sum2, max)
            })
            .flatten();
        let Some(slack) = slack else {
            for &id in ids {
                offer(id, out);
            }
            return;
        };
        let cols = &self.store.approx[b * kl * BUCKET..(b + 1) * kl * BUCKET];
        let mut approx = [0.0f32; BUCKET];
        rank.approx(cols, kl, &qf[..kl], len, &mut approx);
        for (group, ids) in approx.chunks(GROUP).zip(ids.chunks(GROUP)) {
            // a full list and a group all farther than its worst: nothing to offer (a
            // minimum of 8 values in vector steps; slots past `len` hold old values, which can
            // only keep a group from being skipped)
            if out.len() == want {
                let nearest = group.iter().copied().fold(f32::INFINITY, f32::min);
                if f64::from(nearest) > out[want - 1].distance + slack {
                    continue;
                }
            }
            for (&a, &id) in group.iter().zip(ids) {
                // `a > worst + slack` means an exact rank above the worst: neither the key
                // nor an identical one can enter
                if out.len() < want || f64::from(a) <= out[want - 1].distance + slack {
                    offer(id, out);
                }
            }
        }
    }

    /// The `k` nearest in the tree (not the unindexed ids), exact, sorted.
    fn tree_nearest(
        &self,
        keys: &[f64],
        query: &[f64],
        k: usize,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    ) {
        let prune = query.iter().all(|v| v.is_finite());
        let euclid = matches!(
            self.metric.metric(),
            crate::Metric::ConfigEuclidean | crate::Metric::WorkspaceEuclidean
        );
        if !euclid || !prune {
            match self.metric.metric() {
                crate::Metric::ConfigMax => {
                    self.knn_root(&MaxAbs, keys, query, k, exclude, prune, out)
                }
                _ => self.knn_root(&Exact(self.metric), keys, query, k, exclude, prune, out),
            }
            return;
        }
        // Squared distances, one extra to see whether rounding in the square root ties the
        // k-th place (then a radius search settles it).
        let want = k + 1;
        macro_rules! sq {
            ($d:literal) => {
                self.knn_root(&SqEuclid::<$d>, keys, query, want, exclude, prune, out)
            };
        }
        match self.key_len {
            1 => sq!(1),
            2 => sq!(2),
            3 => sq!(3),
            4 => sq!(4),
            6 => sq!(6),
            7 => sq!(7),
            _ => sq!(0),
        }
        for n in out.iter_mut() {
            n.distance = n.distance.sqrt();
        }
        if out.len() == want {
            if out[k - 1].distance.total_cmp(&out[k].distance).is_eq() {
                let r = out[k - 1].distance;
                self.within(keys, query, r, exclude, out);
                if !self.unindexed.is_empty() {
                    // `nearest` adds the unindexed ids itself
                    out.retain(|n| !self.unindexed.contains(&n.id));
                }
            }
            sort_neighbors(out);
            out.truncate(k);
        } else {
            sort_neighbors(out);
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn collect_within(
        &self,
        keys: &[f64],
        node: usize,
        query: &[f64],
        radius: f64,
        limit: f64,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    ) {
        let n = self.nodes[node];
        if n.dim == LEAF {
            let b = n.a as usize;
            for &id in &self.bucket_ids[b * BUCKET..b * BUCKET + self.bucket_len[b] as usize] {
                let distance = self.metric.distance(key_of(keys, self.key_len, id), query);
                if distance <= radius {
                    if Some(id) != exclude {
                        out.push(Neighbor { id, distance });
                    }
                    if let Some(d) = self.duplicates.get(&id) {
                        out.extend(
                            d.iter()
                                .filter(|&&o| Some(o) != exclude)
                                .map(|&o| Neighbor { id: o, distance }),
                        );
                    }
                }
            }
            return;
        }
        let diff = query[n.dim as usize] - n.split;
        let (near, far) = if diff < 0.0 { (n.a, n.b) } else { (n.b, n.a) };
        self.collect_within(keys, near as usize, query, radius, limit, exclude, out);
        if may_hold(diff.abs(), limit) {
            self.collect_within(keys, far as usize, query, radius, limit, exclude, out);
        }
    }
}

/// A subtree of a bulk build with its own arrays (node 0 is its root, bucket keys column by
/// column as in [`KdNeighbors`]), so that the two halves of a big node can be built at the
/// same time and then joined.
///
/// Nodes of more than [`PAR_BUILD`] records are split and their halves built as separate
/// parts (in parallel with the `rayon` feature), smaller ones in place. The split of a node
/// depends only on its records, and the parts are joined left before right, so the tree
/// (and its array layout) is the same for any thread count and with or without `rayon`.
#[derive(Debug, Default)]
struct Part {
    nodes: Vec<Node>,
    bucket_len: Vec<u32>,
    bucket_ids: Vec<u32>,
    store: KeyStore,
    /// Ids hanging off a stored id with an identical key, by that id.
    duplicates: Vec<(u32, Vec<u32>)>,
    /// Deepest leaf below the part's root (root = 0).
    depth: u32,
}

impl Part {
    /// The subtree of `recs` (ids with keys of `K` values), permuting `recs`.
    fn build<const K: usize>(recs: &mut [(u32, [f64; K])], fill: Fill) -> Part {
        let top = Top::build(recs, fill);
        let (mut nodes, mut buckets) = (0usize, 0usize);
        top.sizes(&mut nodes, &mut buckets);
        let mut part = Part {
            nodes: Vec::with_capacity(nodes),
            bucket_len: Vec::with_capacity(buckets),
            bucket_ids: Vec::with_capacity(buckets * BUCKET),
            store: KeyStore::with_capacity(K, buckets),
            ..Part::default()
        };
        part.depth = part.emit(top);
        part
    }

    /// The subtree of `recs` built in place (no parallel halves).
    fn build_small<const K: usize>(recs: &mut [(u32, [f64; K])], fill: Fill) -> Part {
        let buckets = recs.len().div_ceil(BUCKET / 2) + 1;
        let mut part = Part {
            nodes: Vec::with_capacity(2 * buckets),
            bucket_len: Vec::with_capacity(buckets),
            bucket_ids: Vec::with_capacity(buckets * BUCKET),
            store: KeyStore::with_capacity(K, buckets),
            ..Part::default()
        };
        part.nodes.push(Node::leaf(0));
        part.build_node(0, recs, 0, fill, &mut Vec::with_capacity(recs.len()));
        part
    }

    /// Appends the subtree `top` (its root first, then the subtree below, then the one
    /// above the split) and returns its depth.
    fn emit(&mut self, top: Top) -> u32 {
        match top {
            Top::Part(p) => {
                let depth = p.depth;
                let (nodes, buckets) = (self.nodes.len() as u32, self.bucket_len.len() as u32);
                self.append(p, nodes, buckets);
                depth
            }
            Top::Inner { split, dim, a, b } => {
                let at = self.nodes.len();
                self.nodes.push(Node::leaf(0));
                let da = self.emit(*a);
                let right = self.nodes.len() as u32;
                let db = self.emit(*b);
                self.nodes[at] = Node {
                    split,
                    dim: dim as u32,
                    a: at as u32 + 1,
                    b: right,
                };
                da.max(db) + 1
            }
        }
    }

    /// Appends the nodes and buckets of `other`, its node `i` becoming node `nodes + i` and
    /// its bucket `j` bucket `buckets + j`.
    fn append(&mut self, other: Part, nodes: u32, buckets: u32) {
        self.nodes.extend(other.nodes.iter().map(|n| {
            if n.dim == LEAF {
                Node::leaf(n.a + buckets)
            } else {
                Node {
                    a: n.a + nodes,
                    b: n.b + nodes,
                    ..*n
                }
            }
        }));
        self.bucket_len.extend_from_slice(&other.bucket_len);
        self.bucket_ids.extend_from_slice(&other.bucket_ids);
        self.store.extend(&other.store);
        self.duplicates.extend(other.duplicates);
    }

    fn new_bucket<const K: usize>(&mut self) -> u32 {
        let b = self.bucket_len.len() as u32;
        self.bucket_len.push(0);
        self.bucket_ids.resize(self.bucket_ids.len() + BUCKET, 0);
        self.store.add_bucket(K);
        b
    }

    fn push_into<const K: usize>(&mut self, bucket: u32, id: u32, key: &[f64; K]) {
        let b = bucket as usize;
        let j = self.bucket_len[b] as usize;
        self.bucket_ids[b * BUCKET + j] = id;
        self.store.put(K, b, j, key);
        self.bucket_len[b] += 1;
    }

    /// Builds the subtree of `recs` at `node` (a placeholder leaf), `depth` below the root;
    /// `scratch` is working space.
    fn build_node<const K: usize>(
        &mut self,
        node: usize,
        recs: &mut [(u32, [f64; K])],
        depth: u32,
        fill: Fill,
        scratch: &mut Vec<f64>,
    ) {
        self.depth = self.depth.max(depth);
        let leaf = match fill {
            Fill::Spare => BUCKET * 3 / 4,
            Fill::Full => BUCKET,
        };
        if recs.len() <= leaf {
            let b = self.new_bucket::<K>();
            self.nodes[node] = Node::leaf(b);
            for (id, key) in recs.iter() {
                self.push_into(b, *id, key);
            }
            return;
        }
        let Some((d, split, cut)) = cut_recs(recs, fill, scratch) else {
            // all identical: one bucket, the rest hang off its first id
            let b = self.new_bucket::<K>();
            self.nodes[node] = Node::leaf(b);
            let first = recs[0].0;
            for (id, key) in recs.iter().take(BUCKET) {
                self.push_into(b, *id, key);
            }
            if recs.len() > BUCKET {
                let rest = recs[BUCKET..].iter().map(|r| r.0).collect();
                self.duplicates.push((first, rest));
            }
            return;
        };
        let left = self.nodes.len() as u32;
        self.nodes.push(Node::leaf(0));
        self.nodes.push(Node::leaf(0));
        self.nodes[node] = Node {
            split,
            dim: d as u32,
            a: left,
            b: left + 1,
        };
        let (lo, hi) = recs.split_at_mut(cut);
        self.build_node(left as usize, lo, depth + 1, fill, scratch);
        self.build_node(left as usize + 1, hi, depth + 1, fill, scratch);
    }
}

/// The upper levels of a bulk build: nodes of more than [`PAR_BUILD`] records, split with
/// their halves built independently (in parallel with the `rayon` feature), down to parts
/// built in place. Joined into one [`Part`] by [`Part::emit`], copying every part once.
#[derive(Debug)]
enum Top {
    Inner {
        split: f64,
        dim: usize,
        a: Box<Top>,
        b: Box<Top>,
    },
    Part(Part),
}

impl Top {
    fn build<const K: usize>(recs: &mut [(u32, [f64; K])], fill: Fill) -> Top {
        if recs.len() > PAR_BUILD
            && let Some((dim, split, cut)) = cut_recs(recs, fill, &mut Vec::new())
        {
            let (lo, hi) = recs.split_at_mut(cut);
            #[cfg(feature = "rayon")]
            let (a, b) = rayon::join(|| Top::build(lo, fill), || Top::build(hi, fill));
            #[cfg(not(feature = "rayon"))]
            let (a, b) = (Top::build(lo, fill), Top::build(hi, fill));
            return Top::Inner {
                split,
                dim,
                a: Box::new(a),
                b: Box::new(b),
            };
        }
        Top::Part(Part::build_small(recs, fill))
    }

    /// Adds the tree nodes and buckets of the subtree to the counts.
    fn sizes(&self, nodes: &mut usize, buckets: &mut usize) {
        match self {
            Top::Part(p) => {
                *nodes += p.nodes.len();
                *buckets += p.bucket_len.len();
            }
            Top::Inner { a, b, .. } => {
                *nodes += 1;
                a.sizes(nodes, buckets);
                b.sizes(nodes, buckets);
            }
        }
    }
}

/// Splits a bulk-build node over `recs` (more than a leaf's worth of finite keys): returns
/// `(dim, split, cut)` with the records of coordinate `dim` below `split` moved to
/// `recs[..cut]`, both sides non-empty; `None` when all keys are identical.
/// - [`Fill::Spare`]: at the median ([`split_recs`]);
/// - [`Fill::Full`]: so that `cut` is a whole number of buckets, half of them (rounded down)
///   below, by selecting the record at that rank in the widest coordinate; where ties make
///   that impossible (the value at the rank is the minimum), at the median. Nodes of more
///   than `4 * SAMPLE` records split at the sampled median as for `Spare` (a selection over
///   all their records would be the build's slowest serial step, and it leaves only one
///   partial bucket per node of at most `4 * SAMPLE` records below it: about 3 % of the
///   slots).
fn cut_recs<const K: usize>(
    recs: &mut [(u32, [f64; K])],
    fill: Fill,
    scratch: &mut Vec<f64>,
) -> Option<(usize, f64, usize)> {
    if fill == Fill::Full && recs.len() > BUCKET && recs.len() <= 4 * SAMPLE {
        let (d, _, spread) = widest(recs);
        if spread <= 0.0 {
            return None;
        }
        let rank = BUCKET * (recs.len().div_ceil(BUCKET) / 2);
        recs.select_nth_unstable_by(rank, |x, y| x.1[d].total_cmp(&y.1[d]));
        let split = recs[rank].1[d];
        // `recs[..rank]` holds every record below `split`
        let cut = partition(&mut recs[..rank], d, split);
        if cut > 0 {
            return Some((d, split, cut));
        }
    }
    let (d, split) = split_recs(recs, scratch)?;
    Some((d, split, partition(recs, d, split)))
}

/// The coordinate of widest spread of `recs` (the first on ties), its smallest value and the
/// spread.
fn widest<const K: usize>(recs: &[(u32, [f64; K])]) -> (usize, f64, f64) {
    // (the keys are finite, so plain comparisons are `f64::min` and `f64::max`)
    let mut lo = [f64::INFINITY; K];
    let mut hi = [f64::NEG_INFINITY; K];
    for r in recs {
        for d in 0..K {
            let v = r.1[d];
            lo[d] = if v < lo[d] { v } else { lo[d] };
            hi[d] = if v > hi[d] { v } else { hi[d] };
        }
    }
    let mut best = (0usize, 0.0f64);
    for d in 0..K {
        if hi[d] - lo[d] > best.1 {
            best = (d, hi[d] - lo[d]);
        }
    }
    (best.0, lo[best.0], best.1)
}

/// The split `(dim, value)` of a bulk-build node over `recs` (more than a leaf's worth of
/// finite keys): the coordinate of widest spread, at the median, or the smallest value above
/// the minimum when the lower half is all the minimum; big nodes split at the median of an
/// evenly spaced sample (any split with both sides non-empty keeps the answers exact).
/// `None` when all keys are identical. `scratch` is working space.
fn split_recs<const K: usize>(
    recs: &[(u32, [f64; K])],
    scratch: &mut Vec<f64>,
) -> Option<(usize, f64)> {
    let (d, min, spread) = widest(recs);
    let sampled = (recs.len() > 4 * SAMPLE)
        .then(|| {
            let step = recs.len() / SAMPLE;
            let mut vals: Vec<f64> = recs.iter().step_by(step).map(|r| r.1[d]).collect();
            let mid = vals.len() / 2;
            let (_, &mut m, _) = vals.select_nth_unstable_by(mid, f64::total_cmp);
            m
        })
        .filter(|&m| m > min);
    if let Some(m) = sampled {
        return Some((d, m));
    }
    if spread <= 0.0 {
        return None;
    }
    // the exact median, selected among the values alone (8 bytes each, not whole records)
    scratch.clear();
    scratch.extend(recs.iter().map(|r| r.1[d]));
    let mid = scratch.len() / 2;
    let (_, &mut median, _) = scratch.select_nth_unstable_by(mid, f64::total_cmp);
    if median > min {
        Some((d, median))
    } else {
        recs.iter()
            .map(|r| r.1[d])
            .filter(|&v| v > min)
            .min_by(f64::total_cmp)
            .map(|v| (d, v))
    }
}

/// Moves the records with coordinate `d` below `split` first; returns how many there are.
fn partition<const K: usize>(recs: &mut [(u32, [f64; K])], d: usize, split: f64) -> usize {
    // branch-free (the comparison is a coin toss for the median): every record is swapped
    // with the first one not below, which stays put when the record is not below either
    let mut cut = 0usize;
    for j in 0..recs.len() {
        let r = recs[j];
        let low = r.1[d] < split;
        recs[j] = recs[cut];
        recs[cut] = r;
        cut += usize::from(low);
    }
    cut
}

/// How [`KdNeighbors::knn`] reads a leaf: a zero-sized marker for exact columns, or the
/// roadmap's keys for `f32` offsets (see [`KeyStore`]); a type parameter, so each form has its
/// own compiled search and the exact one carries no keys.
trait Leaves<'a>: Copy {
    /// The roadmap's keys for `f32` leaves, `None` for exact ones (a constant per type).
    fn keys(self) -> Option<&'a [f64]>;
}

/// Leaves of exact columns.
#[derive(Clone, Copy)]
struct ExactColumns;

impl Leaves<'static> for ExactColumns {
    #[inline(always)]
    fn keys(self) -> Option<&'static [f64]> {
        None
    }
}

/// Leaves of `f32` offsets, re-ranked from the roadmap's keys.
#[derive(Clone, Copy)]
struct F32Columns<'a>(&'a [f64]);

impl<'a> Leaves<'a> for F32Columns<'a> {
    #[inline(always)]
    fn keys(self) -> Option<&'a [f64]> {
        Some(self.0)
    }
}

/// What the search orders candidates by: a value monotone in the metric distance (so that
/// ordering by it and by the distance agree), exact and in `f32` from a bucket's columns, and
/// its lower bound over a cell.
trait Rank {
    /// The exact ranks of the first `len` keys of one bucket of exact columns (`kl` columns
    /// of [`BUCKET`] values) into `out`, in groups of [`GROUP`] slots (slots past `len` hold
    /// anything): a bucket partly filled costs only its groups.
    fn bucket(&self, cols: &[f64], kl: usize, q: &[f64], len: usize, out: &mut [f64; BUCKET]);
    /// The `f32` ranks of the first `len` slots of one bucket (`kl` columns of [`BUCKET`]
    /// offsets from the bucket's origin) from `q` (the query's offsets from that origin), in
    /// groups of [`GROUP`] slots (slots past `len` hold anything): a bucket partly filled
    /// costs only its groups. Each is at most the exact rank plus [`slack`](Self::slack)
    /// (so a slot whose `f32` rank exceeds the current worst by more cannot enter).
    fn approx(&self, cols: &[f32], kl: usize, q: &[f32], len: usize, out: &mut [f32; BUCKET]);
    /// The exact rank of `key` from `query`.
    fn exact(&self, key: &[f64], query: &[f64]) -> f64;
    /// How far above the exact rank [`approx`](Self::approx) can be for keys of `kl` values,
    /// given `sum2 = Σ_d a_d²` and `max = max_d a_d` with `a_d = reach + |q_d − o_d|` (every
    /// `|x_d − o_d| + |q_d − o_d|` of the bucket is at most `a_d`); `None` when the values are
    /// too large for `f32` (the bucket is then ranked exactly, slot by slot).
    fn slack(&self, kl: usize, sum2: f64, max: f64) -> Option<f64>;
    /// A lower bound of the rank of every key whose coordinate distances from the query are
    /// at least `off`.
    fn cell(&self, off: &[f64]) -> f64;
}

/// `f32`'s unit roundoff.
const U32: f64 = 1.0 / (1u64 << 24) as f64;

/// The largest `sum2` or `max` of [`Rank::slack`] for which `f32` ranks are used: squares and
/// sums below it stay far from `f32::MAX` (3.4e38).
const F32_SAFE: f64 = 1e36;

/// Squared Euclidean distance over `D` values (`D = 0`: any length); exactly by
/// [`sq_euclid`](super::sq_euclid), so its square root is bit-identical to the metric's.
struct SqEuclid<const D: usize>;

impl<const D: usize> Rank for SqEuclid<D> {
    #[inline(always)]
    fn bucket(&self, cols: &[f64], kl: usize, q: &[f64], len: usize, out: &mut [f64; BUCKET]) {
        sq_groups(cols, if D == 0 { kl } else { D }, q, len, out);
    }
    #[inline(always)]
    fn approx(&self, cols: &[f32], kl: usize, q: &[f32], len: usize, out: &mut [f32; BUCKET]) {
        sq_groups(cols, if D == 0 { kl } else { D }, q, len, out);
    }
    #[inline(always)]
    fn exact(&self, key: &[f64], query: &[f64]) -> f64 {
        super::sq_euclid(key, query)
    }
    #[inline(always)]
    fn slack(&self, kl: usize, sum2: f64, _max: f64) -> Option<f64> {
        // Each offset carries a relative error of u (f32) plus 2^-53 (the f64 difference),
        // each f32 difference u more: |t̃ − t| ≤ 2.0001 u a_d, so |t̃² − t²| ≤ 4.001 u a_d²;
        // the f32 squares and sum add at most 1.001 kl u of Σ t̃². With margin: (kl + 8) u
        // sum2, plus an absolute term for values in f32's subnormal range. (Both directions
        // hold; the search needs approx ≤ exact + slack.)
        (sum2 <= F32_SAFE).then_some((kl as f64 + 8.0) * U32 * sum2 * 1.01 + 1e-36)
    }
    #[inline(always)]
    fn cell(&self, off: &[f64]) -> f64 {
        off.iter().map(|o| o * o).sum()
    }
}

/// A value of a bucket's columns: `f64` (exact) or `f32` (offsets).
trait Lane: Copy + std::ops::Sub<Output = Self> + std::ops::Mul<Output = Self> {
    const ZERO: Self;
    fn add(self, other: Self) -> Self;
    fn max(self, other: Self) -> Self;
    fn abs(self) -> Self;
}

macro_rules! lane {
    ($t:ty) => {
        impl Lane for $t {
            const ZERO: Self = 0.0;
            #[inline(always)]
            fn add(self, other: Self) -> Self {
                self + other
            }
            #[inline(always)]
            fn max(self, other: Self) -> Self {
                <$t>::max(self, other)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
        }
    };
}
lane!(f64);
lane!(f32);

/// Squared differences summed over the first `kl` columns, for the groups holding the first
/// `len` slots (in `f64`: the order of [`sq_euclid`](super::sq_euclid), bit for bit).
#[inline(always)]
fn sq_groups<T: Lane>(cols: &[T], kl: usize, q: &[T], len: usize, out: &mut [T; BUCKET]) {
    let (groups, _) = out.as_chunks_mut::<GROUP>();
    for (g, acc) in groups.iter_mut().enumerate().take(len.div_ceil(GROUP)) {
        *acc = [T::ZERO; GROUP];
        for (d, &qd) in q.iter().enumerate().take(kl) {
            let Some(col) = group_of(cols, d, g) else {
                return;
            };
            for j in 0..GROUP {
                let t = col[j] - qd;
                acc[j] = acc[j].add(t * t);
            }
        }
    }
}

/// The largest coordinate difference, for the groups holding the first `len` slots. In
/// `f32`, a lower bound (less its slack) of both max metrics: every coordinate difference is
/// at most its point's Euclidean distance.
#[inline(always)]
fn max_abs_groups<T: Lane>(cols: &[T], q: &[T], len: usize, out: &mut [T; BUCKET]) {
    let (groups, _) = out.as_chunks_mut::<GROUP>();
    for (g, acc) in groups.iter_mut().enumerate().take(len.div_ceil(GROUP)) {
        *acc = [T::ZERO; GROUP];
        for (d, &qd) in q.iter().enumerate() {
            let Some(col) = group_of(cols, d, g) else {
                return;
            };
            for j in 0..GROUP {
                acc[j] = acc[j].max((col[j] - qd).abs());
            }
        }
    }
}

/// The slack of [`max_abs_groups`]: `|t̃ − t| ≤ 2.0001 u a_d` (see [`SqEuclid`]), with margin.
#[inline(always)]
fn max_abs_slack(max: f64) -> Option<f64> {
    (max <= F32_SAFE).then_some(2.1 * U32 * max + 1e-40)
}

/// The max metric over coordinates: `max |p - q|`, folded like [`KeyMetric::distance`].
struct MaxAbs;

impl Rank for MaxAbs {
    #[inline(always)]
    fn bucket(&self, cols: &[f64], _kl: usize, q: &[f64], len: usize, out: &mut [f64; BUCKET]) {
        max_abs_groups(cols, q, len, out);
    }
    #[inline(always)]
    fn approx(&self, cols: &[f32], _kl: usize, q: &[f32], len: usize, out: &mut [f32; BUCKET]) {
        max_abs_groups(cols, q, len, out);
    }
    #[inline(always)]
    fn exact(&self, key: &[f64], query: &[f64]) -> f64 {
        key.iter()
            .zip(query)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }
    #[inline(always)]
    fn slack(&self, _kl: usize, _sum2: f64, max: f64) -> Option<f64> {
        max_abs_slack(max)
    }
    #[inline(always)]
    fn cell(&self, off: &[f64]) -> f64 {
        off.iter().copied().fold(0.0, f64::max)
    }
}

/// Slots per group of a bucket's distance kernels: a multiple of the vector width.
const GROUP: usize = 8;
const _: () = assert!(BUCKET.is_multiple_of(GROUP));

/// Values `g * GROUP ..` of column `d` of a bucket's `cols`.
#[inline(always)]
fn group_of<T>(cols: &[T], d: usize, g: usize) -> Option<&[T; GROUP]> {
    let start = d * BUCKET + g * GROUP;
    cols.get(start..start + GROUP)?.first_chunk::<GROUP>()
}

/// Any metric, evaluated key by key (the workspace max metric, and any metric for a query
/// with a non-finite value), filtered by the largest coordinate difference.
struct Exact(KeyMetric);

impl Rank for Exact {
    fn bucket(&self, cols: &[f64], kl: usize, q: &[f64], len: usize, out: &mut [f64; BUCKET]) {
        let mut key = [0.0; MAX_KD_DIM];
        for (j, o) in out.iter_mut().enumerate().take(len) {
            for (d, k) in key.iter_mut().enumerate().take(kl) {
                *k = cols[d * BUCKET + j];
            }
            *o = self.0.distance(&key[..kl], q);
        }
    }
    fn approx(&self, cols: &[f32], _kl: usize, q: &[f32], len: usize, out: &mut [f32; BUCKET]) {
        max_abs_groups(cols, q, len, out);
    }
    fn exact(&self, key: &[f64], query: &[f64]) -> f64 {
        self.0.distance(key, query)
    }
    fn slack(&self, _kl: usize, _sum2: f64, max: f64) -> Option<f64> {
        // a lower bound for both max metrics only; the Euclidean ones take `SqEuclid` when
        // the query is finite, and a non-finite query is ranked exactly anyway
        match self.0.metric() {
            crate::Metric::ConfigMax | crate::Metric::WorkspaceMax => max_abs_slack(max),
            _ => None,
        }
    }
    fn cell(&self, off: &[f64]) -> f64 {
        // every metric of Table 5.1 grows with each coordinate distance
        let zero = [0.0; MAX_KD_DIM];
        self.0.distance(off, &zero[..off.len()])
    }
}

/// The split value of sorted `vals` (not all equal): the median, moved up past a run of the
/// minimum so that `< split` is non-empty (and `>= split` holds the median or above).
fn split_of(vals: &[f64]) -> Option<f64> {
    let mid = vals.len() / 2;
    let s = vals[mid];
    if s > vals[0] {
        return Some(s);
    }
    // the lower half is all the minimum: split at the first larger value
    vals.iter().copied().find(|&v| v > vals[0])
}

/// Whether a cell whose keys are at least `lower` away may hold keys within `limit`: not
/// `lower > limit` (so a NaN on either side visits the cell).
#[inline(always)]
fn may_hold(lower: f64, limit: f64) -> bool {
    lower.partial_cmp(&limit) != Some(std::cmp::Ordering::Greater)
}

/// Coordinate differences below this can vanish from a Euclidean distance (their squares
/// underflow: `sqrt(f64::MIN_POSITIVE)` is 1.5e-154, times `sqrt(MAX_KD_DIM)`); a radius
/// search never prunes a plane this close.
const UNDERFLOW: f64 = 1e-153;

/// The search bound for a current worst distance (slack for rounding).
#[inline]
fn bound(worst: f64) -> f64 {
    worst + worst.abs() * SLACK + f64::MIN_POSITIVE
}

/// Whether `(d, id)` sorts before `n`: by distance, then id. Distances are compared with
/// `<`, which agrees with the total order [`sort_neighbors`] uses for the ranks of a finite
/// query (never NaN, never `-0.0`); a query with a non-finite value takes `total_cmp`.
#[inline(always)]
fn better(d: f64, id: u32, n: &Neighbor, finite: bool) -> bool {
    if finite {
        d < n.distance || (d == n.distance && id < n.id)
    } else {
        match d.total_cmp(&n.distance) {
            std::cmp::Ordering::Less => true,
            std::cmp::Ordering::Equal => id < n.id,
            std::cmp::Ordering::Greater => false,
        }
    }
}

/// Inserts `c` into the sorted list `out` of at most `k`.
#[inline(always)]
fn offer_one(c: Neighbor, k: usize, out: &mut Vec<Neighbor>, finite: bool) {
    if out.len() == k {
        if !better(c.distance, c.id, &out[k - 1], finite) {
            return;
        }
        out.pop();
    }
    out.push(c);
    let mut i = out.len() - 1;
    while i > 0 && better(c.distance, c.id, &out[i - 1], finite) {
        out[i] = out[i - 1];
        i -= 1;
    }
    out[i] = c;
}

impl NearestNeighbors for KdNeighbors {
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
        self.sequential &= id as usize == self.len;
        self.len += 1;
        self.packed = false;
        let key = key_of(keys, self.key_len, id);
        if key.len() != self.key_len || !key.iter().all(|v| v.is_finite()) {
            self.unindexed.push(id);
            return;
        }
        self.in_tree += 1;
        if self.nodes.is_empty() {
            let b = self.new_bucket();
            self.nodes.push(Node::leaf(b));
        }
        let mut node = 0usize;
        let mut depth = 0u32;
        loop {
            let n = self.nodes[node];
            if n.dim == LEAF {
                break;
            }
            node = if key[n.dim as usize] < n.split {
                n.a
            } else {
                n.b
            } as usize;
            depth += 1;
        }
        let b = self.nodes[node].a;
        if (self.bucket_len[b as usize] as usize) < BUCKET {
            self.push_into(b, id, key);
            return;
        }
        match self.choose_split(keys, b as usize, key) {
            None => {
                let first = self.bucket_ids[b as usize * BUCKET];
                self.duplicates.entry(first).or_default().push(id);
            }
            Some((dim, split)) => {
                self.split_leaf(keys, node, b, dim, split);
                let n = self.nodes[node];
                let child = if key[dim] < split { n.a } else { n.b };
                let cb = self.nodes[child as usize].a;
                self.push_into(cb, id, key);
                self.depth = self.depth.max(depth + 1);
                if self.needs_rebuild() {
                    self.rebuild(keys);
                }
            }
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
        out.reserve(k + 1);
        if !self.nodes.is_empty() {
            self.tree_nearest(keys, query, k, exclude, out);
        }
        if !self.unindexed.is_empty() {
            out.extend(
                self.unindexed
                    .iter()
                    .filter(|&&id| Some(id) != exclude)
                    .map(|&id| Neighbor {
                        id,
                        distance: self.metric.distance(key_of(keys, self.key_len, id), query),
                    }),
            );
            sort_neighbors(out);
            out.truncate(k);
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
        out.clear();
        if self.len == 0 || !super::askable(query, self.key_len) || radius.is_nan() || radius < 0.0
        {
            return;
        }
        if !self.nodes.is_empty() {
            // no pruning for a query with a non-finite value (see `knn`)
            let limit = if query.iter().all(|v| v.is_finite()) {
                // a plane closer than UNDERFLOW may hold keys whose computed distance is
                // below it (squares of such coordinate differences round to 0)
                bound(radius).max(UNDERFLOW)
            } else {
                f64::NAN
            };
            self.collect_within(keys, 0, query, radius, limit, exclude, out);
        }
        out.extend(
            self.unindexed
                .iter()
                .filter(|&&id| Some(id) != exclude)
                .map(|&id| Neighbor {
                    id,
                    distance: self.metric.distance(key_of(keys, self.key_len, id), query),
                })
                .filter(|n| n.distance <= radius),
        );
        sort_neighbors(out);
    }
}

#[cfg(test)]
mod tests {
    use super::super::{KiddoNeighbors, LinearNeighbors};
    use super::*;
    use crate::Metric;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn keys_of(dim: usize, n: u32, grid: bool, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n as usize * dim)
            .map(|_| {
                if grid {
                    f64::from(rng.random_range(0..4u8))
                } else {
                    rng.random()
                }
            })
            .collect()
    }

    fn compare_keys(metric: Metric, dim: usize, group: usize, keys: &[f64]) {
        let km = KeyMetric::new(metric, group);
        let mut kd = KdNeighbors::new(km, dim).unwrap();
        let mut lin = LinearNeighbors::new(km, dim);
        let mut kiddo = KiddoNeighbors::new(km, dim).unwrap();
        let n = (keys.len() / dim) as u32;
        for id in 0..n {
            kd.insert(keys, id);
            lin.insert(keys, id);
            kiddo.insert(keys, id);
        }
        assert_eq!(kd.len(), n as usize);
        let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
        // compare bits, so that NaN distances (of non-finite keys) compare equal
        let bits = |v: &[Neighbor]| {
            v.iter()
                .map(|n| (n.id, n.distance.to_bits()))
                .collect::<Vec<_>>()
        };
        for i in (0..n).step_by((n as usize / 40).max(1)) {
            let q: Vec<f64> = keys[i as usize * dim..(i as usize + 1) * dim].to_vec();
            for k in [1, 5, 17, 40] {
                kd.nearest(keys, &q, k, Some(i), &mut a);
                lin.nearest(keys, &q, k, Some(i), &mut b);
                assert_eq!(bits(&a), bits(&b), "{metric} dim {dim} k {k}");
                if q.iter().all(|v| v.is_finite()) {
                    // (kiddo does not handle a query with a NaN)
                    kiddo.nearest(keys, &q, k, Some(i), &mut c);
                    assert_eq!(bits(&a), bits(&c), "{metric} dim {dim} k {k} (kiddo)");
                }
            }
            for r in [0.0, 0.1, 0.3] {
                kd.within(keys, &q, r, None, &mut a);
                lin.within(keys, &q, r, None, &mut b);
                assert_eq!(bits(&a), bits(&b), "{metric} dim {dim} within {r}");
            }
        }
    }

    #[test]
    fn matches_linear_scan_and_kiddo() {
        for m in Metric::ALL {
            for dim in [1, 2, 3, 6, 7] {
                let group = if dim % 2 == 0 { 2 } else { 1 };
                compare_keys(m, dim, group, &keys_of(dim, 600, false, dim as u64));
            }
            // many exact ties and identical keys (more than a bucket)
            compare_keys(m, 2, 2, &keys_of(2, 600, true, 9));
            compare_keys(m, 3, 1, &keys_of(3, 600, true, 10));
        }
    }

    #[test]
    fn sorted_insertions_rebuild_and_stay_exact() {
        // keys on a line, inserted in order: the worst case of a bucket tree
        let keys: Vec<f64> = (0..3000).flat_map(|i| [f64::from(i), 0.5]).collect();
        compare_keys(Metric::ConfigEuclidean, 2, 1, &keys);
        let km = KeyMetric::new(Metric::ConfigEuclidean, 1);
        let mut kd = KdNeighbors::new(km, 2).unwrap();
        for i in 0..keys.len() as u32 / 2 {
            kd.insert(&keys, i);
        }
        // without rebuilds the tree would be a chain of about 3000 / 16 = 190 levels
        assert!(kd.depth <= 64, "depth {}", kd.depth);
    }

    #[test]
    fn non_finite_keys_are_reported_like_the_oracle() {
        let mut keys = keys_of(2, 200, false, 3);
        keys[10] = f64::NAN;
        keys[21] = f64::INFINITY;
        keys[40] = f64::NEG_INFINITY;
        for m in Metric::ALL {
            compare_keys(m, 2, 2, &keys);
        }
        let km = KeyMetric::new(Metric::ConfigEuclidean, 1);
        let mut kd = KdNeighbors::new(km, 2).unwrap();
        let mut lin = LinearNeighbors::new(km, 2);
        for i in 0..keys.len() as u32 / 2 {
            kd.insert(&keys, i);
            lin.insert(&keys, i);
        }
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for q in [[f64::NAN, 0.5], [0.5, f64::INFINITY], [1e300, -1e300]] {
            kd.nearest(&keys, &q, 7, None, &mut a);
            lin.nearest(&keys, &q, 7, None, &mut b);
            let ids = |v: &[Neighbor]| v.iter().map(|n| n.id).collect::<Vec<_>>();
            assert_eq!(ids(&a), ids(&b), "{q:?}");
        }
    }

    /// The buckets of a packed tree of `n` random keys below `4 * SAMPLE` records a node.
    fn few_buckets(n: usize) -> usize {
        n.div_ceil(BUCKET)
    }

    /// Ids inserted out of order (or with gaps) are packed from their buckets, not taken
    /// for `0..n`: the answers stay exact.
    #[test]
    fn packing_ids_inserted_out_of_order_stays_exact() {
        let km = KeyMetric::new(Metric::ConfigEuclidean, 1);
        let keys = keys_of(2, 3000, false, 21);
        let mut tree = KdNeighbors::new(km, 2).unwrap();
        let mut lin = LinearNeighbors::new(km, 2);
        // every other id, backwards: 2998, 2996, ..., 0
        for id in (0..3000u32).rev().step_by(2).map(|i| i - 1) {
            tree.insert(&keys, id);
            lin.insert(&keys, id);
        }
        tree.pack(&keys);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for i in (0..3000u32).step_by(41) {
            let q = &keys[i as usize * 2..i as usize * 2 + 2];
            tree.nearest(&keys, q, 10, None, &mut a);
            lin.nearest(&keys, q, 10, None, &mut b);
            assert_eq!(a, b, "query {i}");
            assert!(a.iter().all(|n| n.id % 2 == 0));
        }
    }

    #[test]
    fn packed_trees_fill_their_buckets() {
        let km = KeyMetric::new(Metric::ConfigEuclidean, 1);
        for (dim, n) in [
            (2usize, 100usize),
            (2, 1000),
            (2, 20_000),
            (3, 5000),
            (7, 3000),
        ] {
            let keys = keys_of(dim, n as u32, false, 11);
            let spare = KdNeighbors::from_keys(km, dim, &keys).unwrap();
            let packed = KdNeighbors::packed_from_keys(km, dim, &keys).unwrap();
            // one partial bucket below each node split at a sampled median (more than
            // 4 * SAMPLE records), one in all for smaller trees
            let whole = n.div_ceil(BUCKET);
            let allowed = whole + 2 * n.div_ceil(4 * SAMPLE);
            let buckets = packed.bucket_len.len();
            assert!(
                (whole..=allowed).contains(&buckets),
                "dim {dim}, n {n}: {buckets} buckets for {whole} full ones"
            );
            if n <= 4 * SAMPLE {
                let partial = packed.bucket_len.iter().filter(|&&l| l as usize != BUCKET);
                assert!(partial.count() <= 1, "dim {dim}, n {n}");
            }
            assert!(
                spare.bucket_len.len() * 5 >= buckets * 7,
                "dim {dim}, n {n}"
            );
            // a grown tree packs to the same bucket count
            let mut grown = KdNeighbors::new(km, dim).unwrap();
            for id in 0..n as u32 {
                grown.insert(&keys, id);
            }
            grown.pack(&keys);
            assert_eq!(grown.bucket_len.len(), buckets, "dim {dim}, n {n}");
            // a packed tree that grew is packed again (and one that did not is left alone)
            let half = &keys[..n / 2 * dim];
            let mut regrown = KdNeighbors::packed_from_keys(km, dim, half).unwrap();
            let before = regrown.bucket_len.len();
            regrown.pack(half);
            assert_eq!(regrown.bucket_len.len(), before);
            for id in (n / 2) as u32..n as u32 {
                regrown.insert(&keys, id);
            }
            if n >= 1000 {
                // insertions split full buckets into half-full ones
                assert!(regrown.bucket_len.len() > allowed, "dim {dim}, n {n}");
            }
            regrown.pack(&keys);
            assert_eq!(regrown.bucket_len.len(), buckets, "dim {dim}, n {n}");
            // a packed tree with a few insertions (90 % of its slots still in use) is left as
            // it is (each insertion into a full bucket splits it: five are under 10 % of the
            // slots from about 5,000 keys)
            if n >= 5000 {
                let most = &keys[..(n - 5) * dim];
                let mut few = KdNeighbors::packed_from_keys(km, dim, most).unwrap();
                for id in (n - 5) as u32..n as u32 {
                    few.insert(&keys, id);
                }
                let grown_to = few.bucket_len.len();
                assert!(grown_to > few_buckets(n - 5), "dim {dim}, n {n}");
                few.pack(&keys);
                assert_eq!(few.bucket_len.len(), grown_to, "dim {dim}, n {n}");
            }
        }
    }

    #[test]
    fn bulk_build_matches_linear_scan_and_incremental_tree() {
        let bits = |v: &[Neighbor]| {
            v.iter()
                .map(|n| (n.id, n.distance.to_bits()))
                .collect::<Vec<_>>()
        };
        let mut nan_keys = keys_of(2, 500, false, 5);
        nan_keys[14] = f64::NAN;
        nan_keys[31] = f64::INFINITY;
        // random keys, grid keys (many exact ties, identical keys beyond a bucket), sorted
        // keys on a line, big enough for sampled splits, and non-finite keys
        let cases: Vec<(usize, Vec<f64>)> = vec![
            (2, keys_of(2, 3000, false, 1)),
            (3, keys_of(3, 1500, false, 2)),
            (2, keys_of(2, 3000, true, 3)),
            (3, keys_of(3, 800, true, 4)),
            (2, (0..2500).flat_map(|i| [f64::from(i), 0.5]).collect()),
            (1, vec![0.25; 200]),
            (2, nan_keys),
        ];
        for m in Metric::ALL {
            for (dim, keys) in &cases {
                let dim = *dim;
                let km = KeyMetric::new(m, if dim % 2 == 0 { 2 } else { 1 });
                let n = (keys.len() / dim) as u32;
                let bulk = KdNeighbors::from_keys(km, dim, keys).unwrap();
                let packed = KdNeighbors::packed_from_keys(km, dim, keys).unwrap();
                let mut inc = KdNeighbors::new(km, dim).unwrap();
                let mut lin = LinearNeighbors::new(km, dim);
                for id in 0..n {
                    inc.insert(keys, id);
                    lin.insert(keys, id);
                }
                // packing a grown tree: from the keys (every id in a bucket) or from its
                // buckets (identical keys hanging off one id, non-finite keys aside)
                let mut inc_packed = inc.clone();
                inc_packed.pack(keys);
                assert_eq!(bulk.len(), n as usize);
                assert!(
                    packed.memory_bytes() <= bulk.memory_bytes(),
                    "{m} dim {dim}"
                );
                assert!(
                    inc_packed.memory_bytes() <= inc.memory_bytes(),
                    "{m} dim {dim}"
                );
                let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
                for i in (0..n).step_by((n as usize / 50).max(1)) {
                    let q = &keys[i as usize * dim..(i as usize + 1) * dim];
                    for k in [1, 3, 10, 11, 40] {
                        for ex in [Some(i), None] {
                            lin.nearest(keys, q, k, ex, &mut b);
                            for (tree, what) in [
                                (&bulk, "bulk"),
                                (&inc, "incremental"),
                                (&packed, "packed"),
                                (&inc_packed, "incremental, packed"),
                            ] {
                                tree.nearest(keys, q, k, ex, &mut a);
                                assert_eq!(bits(&a), bits(&b), "{m} dim {dim} k {k} ({what})");
                            }
                        }
                    }
                    for r in [0.0, 0.2, 1.0] {
                        lin.within(keys, q, r, None, &mut b);
                        for tree in [&bulk, &packed, &inc_packed] {
                            tree.within(keys, q, r, None, &mut c);
                            assert_eq!(bits(&c), bits(&b), "{m} dim {dim} within {r}");
                        }
                    }
                }
            }
        }
        // a bulk-built tree keeps answering exactly after more insertions
        let keys = keys_of(2, 2000, false, 8);
        let km = KeyMetric::new(Metric::ConfigEuclidean, 1);
        let mut bulk = KdNeighbors::from_keys(km, 2, &keys[..2000]).unwrap();
        let mut packed = KdNeighbors::packed_from_keys(km, 2, &keys[..2000]).unwrap();
        let mut lin = LinearNeighbors::new(km, 2);
        for id in 0..2000u32 {
            if id >= 1000 {
                bulk.insert(&keys, id);
                packed.insert(&keys, id);
            }
            lin.insert(&keys, id);
        }
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for i in (0..2000u32).step_by(37) {
            let q = &keys[i as usize * 2..i as usize * 2 + 2];
            bulk.nearest(&keys, q, 10, Some(i), &mut a);
            lin.nearest(&keys, q, 10, Some(i), &mut b);
            assert_eq!(bits(&a), bits(&b));
            packed.nearest(&keys, q, 10, Some(i), &mut a);
            assert_eq!(bits(&a), bits(&b), "packed, then grown");
        }
    }

    /// A tree's nodes (split values by their bits), bucket lengths, ids and keys (by their
    /// bits), and depth.
    type Layout = (Vec<(u64, u32, u32, u32)>, Vec<u32>, Vec<u32>, Vec<u64>, u32);

    /// The tree's arrays, comparable.
    fn layout(t: &KdNeighbors) -> Layout {
        let nodes = t.nodes.iter().map(|n| (n.split.to_bits(), n.dim, n.a, n.b));
        let st = &t.store;
        let keys = st
            .approx
            .iter()
            .map(|v| u64::from(v.to_bits()))
            .chain(st.exact.iter().map(|v| v.to_bits()))
            .chain(st.origin.iter().map(|v| v.to_bits()))
            .chain(st.reach.iter().map(|v| v.to_bits()));
        let ids = (0..t.bucket_len.len())
            .flat_map(|b| &t.bucket_ids[b * BUCKET..b * BUCKET + t.bucket_len[b] as usize])
            .copied();
        (
            nodes.collect(),
            t.bucket_len.clone(),
            ids.collect(),
            keys.collect(),
            t.depth,
        )
    }

    /// The tree of `keys` built by [`Part::build_small`] alone (no upper parts).
    fn built_in_place<const K: usize>(km: KeyMetric, keys: &[f64], fill: Fill) -> KdNeighbors {
        let mut recs: Vec<(u32, [f64; K])> = keys
            .chunks_exact(K)
            .enumerate()
            .map(|(i, k)| (i as u32, k.try_into().unwrap()))
            .collect();
        let part = Part::build_small(&mut recs, fill);
        let mut tree = KdNeighbors::new(km, K).unwrap();
        tree.len = recs.len();
        tree.in_tree = recs.len();
        tree.nodes = part.nodes;
        tree.bucket_len = part.bucket_len;
        tree.bucket_ids = part.bucket_ids;
        tree.store = part.store;
        tree.depth = part.depth;
        for (first, ids) in part.duplicates {
            tree.duplicates.entry(first).or_default().extend(ids);
        }
        tree
    }

    #[test]
    fn big_bulk_builds_are_exact_and_the_same_for_any_thread_count() {
        // more keys than PAR_BUILD, so that the upper levels are built as separate parts
        let cases = [
            (2, keys_of(2, 20_000, false, 31)),
            (3, keys_of(3, 12_000, false, 32)),
            (2, keys_of(2, 20_000, true, 33)),
            // f32 offsets in the buckets (F32_FROM)
            (7, keys_of(7, 9_000, false, 34)),
        ];
        for ((dim, keys), fill) in cases
            .iter()
            .flat_map(|c| [(c, Fill::Spare), (c, Fill::Full)])
        {
            let dim = *dim;
            let km = KeyMetric::new(Metric::ConfigEuclidean, 1);
            let build = || match fill {
                Fill::Spare => KdNeighbors::from_keys(km, dim, keys).unwrap(),
                Fill::Full => KdNeighbors::packed_from_keys(km, dim, keys).unwrap(),
            };
            let tree = build();
            assert_eq!(layout(&tree), layout(&build()));
            #[cfg(feature = "rayon")]
            for threads in [1, 2, 4] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let other = pool.install(build);
                assert_eq!(layout(&tree), layout(&other), "{threads} threads");
                assert_eq!(tree.spatial_order(), other.spatial_order());
            }
            // the same tree as one built in place, without parts
            let small = match dim {
                2 => built_in_place::<2>(km, keys, fill),
                3 => built_in_place::<3>(km, keys, fill),
                _ => built_in_place::<7>(km, keys, fill),
            };
            assert_eq!(small.spatial_order(), tree.spatial_order());
            assert_eq!(small.depth, tree.depth);
            let n = (keys.len() / dim) as u32;
            let mut lin = LinearNeighbors::new(km, dim);
            for id in 0..n {
                lin.insert(keys, id);
            }
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for i in (0..n).step_by(97) {
                let q = &keys[i as usize * dim..(i as usize + 1) * dim];
                tree.nearest(keys, q, 10, Some(i), &mut a);
                lin.nearest(keys, q, 10, Some(i), &mut b);
                assert_eq!(a, b, "dim {dim}, {fill:?}");
            }
        }
    }

    #[test]
    fn f32_ranks_stay_exact_at_every_scale_and_offset() {
        // Buckets rank in f32 offsets from their origin and re-rank exactly: keys far from 0
        // with tiny spacing, tiny keys, huge keys (beyond what f32 holds: ranked exactly),
        // and buckets mixing magnitudes must all answer like the linear scan, bit for bit.
        let bits = |v: &[Neighbor]| {
            v.iter()
                .map(|n| (n.id, n.distance.to_bits()))
                .collect::<Vec<_>>()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        for (offset, scale) in [
            (0.0, 1.0),
            (1e8, 1e-3),
            (-3e15, 7.0),
            (0.0, 1e-30),
            (0.0, 1e-300),
            (1e20, 1e10),
            (0.0, 1e200),
        ] {
            for dim in [2usize, 7] {
                let n = 700u32;
                let mut keys: Vec<f64> = (0..n as usize * dim)
                    .map(|_| offset + scale * rng.random::<f64>())
                    .collect();
                // some keys of another magnitude, in buckets with the others
                for i in (0..n as usize).step_by(23) {
                    keys[i * dim] = -keys[i * dim] * 1e6 + 1.0;
                }
                let queries: Vec<Vec<f64>> = (0..n)
                    .step_by(41)
                    .map(|i| keys[i as usize * dim..(i as usize + 1) * dim].to_vec())
                    .chain([
                        vec![offset; dim],
                        vec![1e300; dim],
                        vec![-offset * 3.0; dim],
                    ])
                    .collect();
                for m in Metric::ALL {
                    let km = KeyMetric::new(m, if dim % 2 == 0 { 2 } else { 1 });
                    let bulk = KdNeighbors::from_keys(km, dim, &keys).unwrap();
                    let mut inc = KdNeighbors::new(km, dim).unwrap();
                    let mut lin = LinearNeighbors::new(km, dim);
                    for id in 0..n {
                        inc.insert(&keys, id);
                        lin.insert(&keys, id);
                    }
                    let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
                    for q in &queries {
                        for k in [1, 9, 30] {
                            bulk.nearest(&keys, q, k, None, &mut a);
                            inc.nearest(&keys, q, k, None, &mut b);
                            lin.nearest(&keys, q, k, None, &mut c);
                            let what = format!("{m} dim {dim} scale {scale} offset {offset} k {k}");
                            assert_eq!(bits(&a), bits(&c), "{what}");
                            assert_eq!(bits(&b), bits(&c), "{what} (incremental)");
                        }
                        let r = lin_radius(&lin, &keys, q);
                        bulk.within(&keys, q, r, None, &mut a);
                        lin.within(&keys, q, r, None, &mut c);
                        assert_eq!(bits(&a), bits(&c), "{m} dim {dim} within {r}");
                    }
                }
            }
        }
    }

    /// The distance of the fifth-nearest key (a radius that holds a few keys).
    fn lin_radius(lin: &LinearNeighbors, keys: &[f64], q: &[f64]) -> f64 {
        let mut out = Vec::new();
        lin.nearest(keys, q, 5, None, &mut out);
        out.last().map_or(0.0, |n| n.distance)
    }

    #[test]
    fn too_long_keys_have_no_tree() {
        assert!(KdNeighbors::new(KeyMetric::new(Metric::ConfigEuclidean, 1), 17).is_none());
        assert!(KdNeighbors::new(KeyMetric::new(Metric::ConfigEuclidean, 1), 0).is_none());
    }
}
