//! Landmark distances for the query search: ALT (A*, Landmarks, Triangle inequality; Goldberg
//! and Harrelson, "Computing the shortest path: A* search meets graph theory", SODA 2005).
//!
//! For a few landmark nodes `L` per component, the table holds the graph distance `d(L, v)`
//! from `L` to every node `v` of its component, over the edges that are not
//! [`EdgeState::Invalid`](super::EdgeState::Invalid) (valid and unchecked ones). By the
//! triangle inequality `d(v, t) >= |d(L, t) - d(L, v)|` for every pair in that component, so
//!
//! `h(v) = max_L |d(L, t) - d(L, v)|`
//!
//! is an admissible and consistent A* heuristic towards `t`; the search takes the larger of it
//! and the metric distance (another consistent lower bound, because every edge is a straight
//! segment whose weight is its metric length), except with a table of
//! [`HIGH_DIMENSION_LANDMARKS`] or more, where the landmark bound alone is cheaper (the
//! metric distance rarely exceeds it there, and costs a high-dimensional distance per node).
//!
//! # Staleness
//! Removing edges (marking them invalid) only makes graph distances longer, so a table
//! computed before the removal still gives lower bounds, and stays consistent on the edges
//! that remain: the roadmap keeps it. Adding a node or an edge, or freeing an invalid edge,
//! can make distances shorter: the roadmap drops the table and computes a new one on the next
//! query (or [`Roadmap::landmarks`](super::Roadmap::landmarks)).
//!
//! # Storage
//! Distances are quantised to `u16` steps of `max / 65535` (`max` the largest distance in the
//! table; rounded to nearest), `count` values per node: 64 bytes a node for 32 landmarks, half
//! of `f32`. The heuristic subtracts 1.01 steps from each difference, which covers
//! the rounding of both values, so it stays a lower bound of the exact one. The bound is then
//! admissible but may break consistency by a step; the search reopens a node whose cost
//! improves, so it stays optimal.
//!
//! Rows are kept in the search order of the roadmap's search index (nodes near each other in
//! the metric near each other in memory, see `search.rs`); [`distance`](Landmarks::distance)
//! takes node ids and the file holds the table node-major.
//!
//! Landmarks are chosen by farthest-point selection inside each component, two at a time so
//! that their Dijkstra runs go in parallel: the first of a pair is the node whose nearest
//! landmark so far is farthest in graph distance (at the start: the node farthest from the
//! component's smallest id), the second the node whose distance to the nearest landmark so
//! far, or (by the metric, standing in for the graph distance the first's run has not given
//! yet) to the first, is largest; ties go to the smallest id. One after the other, as before
//! the tenth session, each landmark waited for the last one's run: a 10⁵-node maze table took
//! 0.55-0.57 s on two threads, 0.38-0.51 s now, and A* with the new table does the same work
//! on 200 maze queries and 10 % less on random narrow-passage queries (docs/benchmarks.md,
//! "Tenth session"). The choice and the table depend only on the graph, never on the search
//! order or the thread count.
//!
//! A table computed by the roadmap has [`DEFAULT_LANDMARKS`] per component up to three
//! dimensions and [`HIGH_DIMENSION_LANDMARKS`] above ([`landmarks_for`]); a table loaded from
//! a roadmap file keeps the count it was saved with (any count gives exact answers).
//!
//! A query uses every landmark of the table: the 16, 32 or 64 differences of a row are taken
//! in 8-lane vector steps (SSE2's `u16` lanes), which costs less than picking a few "active"
//! landmarks per query (Goldberg and Harrelson) and gives the strongest bound. Against the 8
//! active landmarks used before, with the one-integer heap entries (`Entry`): 31-49% fewer
//! instructions per A* search on random pairs of the shipped 10^4-node roadmaps
//! (`docs/benchmarks.md`, "Fifth session").

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;

use super::Components;
use super::search::{Adjacency, SearchIndex};

/// Landmarks per component of a roadmap of up to three dimensions (32 `u16` values, 64 bytes
/// per node).
pub const DEFAULT_LANDMARKS: usize = 32;

/// Landmarks per component of a roadmap of more than three dimensions (64 `u16` values, 128
/// bytes per node). There the metric bound is weak and the contraction hierarchy does not
/// pay, so the landmarks carry the search: in an experiment with exact distance tables on
/// random pairs of the shipped 10^4-node arm7 roadmap, A* settled 107 nodes on average with
/// 64 landmarks against 232 with 32 (arm4-discs: 83 against 147); the crate's searches on
/// those roadmaps take 2.6-2.7 times fewer instructions than before both changes (figures in
/// `docs/benchmarks.md`).
pub const HIGH_DIMENSION_LANDMARKS: usize = 64;

/// The landmarks per component of a roadmap of `dof` dimensions:
/// [`DEFAULT_LANDMARKS`] up to three, [`HIGH_DIMENSION_LANDMARKS`] above.
pub fn landmarks_for(dof: usize) -> usize {
    if dof > 3 {
        HIGH_DIMENSION_LANDMARKS
    } else {
        DEFAULT_LANDMARKS
    }
}

/// Runs `a` and `b`, in parallel with the `rayon` feature.
fn join(a: impl FnOnce() + Send, b: impl FnOnce() + Send) {
    #[cfg(feature = "rayon")]
    rayon::join(a, b);
    #[cfg(not(feature = "rayon"))]
    {
        a();
        b();
    }
}

/// Quantisation steps subtracted from a difference of stored values: one for the rounding
/// of both values (half a step each), and a hundredth more for the rounding of the `f32`
/// values they may come from (relative `2^-24`, at most `0.004` steps at the largest value).
const MARGIN_STEPS: f64 = 1.01;

/// Which lower bound guides the query search (see [`Roadmap::search_with_heuristic`](super::Roadmap::search_with_heuristic)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum Heuristic {
    /// The default: [`Hierarchy`](Self::Hierarchy) when the roadmap has a current one (made
    /// by [`Roadmap::prepare_queries`](super::Roadmap::prepare_queries), or loaded with it
    /// from a roadmap file), otherwise [`Landmarks`](Self::Landmarks).
    #[default]
    Auto,
    /// A bidirectional search on the roadmap's contraction hierarchy, made first if there is
    /// none, without the trial of [`Roadmap::prepare_queries`](super::Roadmap::prepare_queries)
    /// (which it cannot overrule once made); landmarks when the roadmap does not contract
    /// well or the trial declined it. Exact like the others. A lazy query whose path meets an
    /// edge in collision goes on with [`Landmarks`](Self::Landmarks).
    Hierarchy,
    /// The metric distance to the goal only (plain A*).
    Metric,
    /// The larger of the metric distance and the landmark bound (ALT); the landmark bound
    /// alone with a table of [`HIGH_DIMENSION_LANDMARKS`] or more (roadmaps of more than three
    /// dimensions), where it measured faster. Searched from both ends at once (bidirectional
    /// A*, with the average of the bounds towards either end as its potential) when a fixed
    /// trial of a few node pairs, made with the table, finds that it does less work, as on a
    /// maze; otherwise from the start. Exact either way.
    Landmarks,
    /// No heuristic (Dijkstra's algorithm), the reference.
    Zero,
}

/// Graph distances from a few landmarks per component (see the [module docs](self)). Two
/// tables are equal when they hold the same values for the same node ids, whatever their row
/// order.
#[derive(Clone, Debug)]
pub struct Landmarks {
    count: usize,
    nodes: usize,
    edges: usize,
    /// Distance per quantisation step: a stored `q` stands for `q * step`.
    step: f64,
    /// `count` quantised distances per node, rows in search order.
    q: Vec<u16>,
    /// Row of each node id (shared with the search index).
    rank: Arc<[u32]>,
    /// Whether the query search with this table is bidirectional: decided by a trial on
    /// first use (see `Roadmap::bidirectional_pays`), dropped with the table.
    pub(crate) bidirectional: std::sync::OnceLock<bool>,
}

impl Landmarks {
    /// Computes the table over the usable edges of `adjacency` with the given components
    /// (which must be theirs), for a roadmap of `edges` edges.
    ///
    /// # Complexity
    /// `count + 1` multi-source Dijkstra runs, `O((count + 1) (n + m) log n)`.
    pub(crate) fn compute(
        index: &SearchIndex,
        adjacency: &Adjacency,
        comps: &Components,
        count: usize,
        edges: usize,
    ) -> Self {
        let n = index.len();
        let count = count.max(1);
        let graph = Usable {
            adjacency,
            weights: (0..n as u32)
                .flat_map(|u| adjacency.range(u).map(move |slot| (u, slot)))
                .map(|(u, slot)| adjacency.weight(index, slot, u))
                .collect(),
        };
        // dense component labels by node id in order of smallest id, and each component's
        // smallest id (as a search id)
        let mut label = vec![0u32; n];
        let mut first: Vec<u32> = Vec::new();
        let mut of_root = vec![u32::MAX; n];
        for v in 0..n as u32 {
            let r = comps.find(v) as usize;
            if r >= n {
                continue;
            }
            if of_root[r] == u32::MAX {
                of_root[r] = first.len() as u32;
                first.push(index.rank(v));
            }
            label[v as usize] = of_root[r];
        }
        drop(of_root);
        let mut dist = vec![0f32; n * count];
        let mut d = vec![f64::INFINITY; n];
        let mut d2 = vec![f64::INFINITY; n];
        let mut nearest = vec![f64::INFINITY; n];
        let mut heap = BinaryHeap::new();
        let mut heap2 = BinaryHeap::new();
        graph.dijkstra(&first, &mut d, &mut heap);
        nearest.copy_from_slice(&d);
        let mut sources = first.clone();
        let mut partners = first.clone();
        let mut j = 0;
        while j < count {
            // the farthest node of each component from the landmarks chosen so far
            let mut best = vec![f64::NEG_INFINITY; first.len()];
            for v in 0..n as u32 {
                let c = label[v as usize] as usize;
                let s = index.rank(v);
                let x = nearest[s as usize];
                if x.is_finite() && x > best[c] {
                    best[c] = x;
                    sources[c] = s;
                }
            }
            let paired = j + 1 < count;
            if paired {
                // and a partner run at the same time: the farthest from the landmarks so far
                // and, by the metric (a cheap stand-in for the graph distance that the run
                // from `sources` will give), from the one just chosen
                let mut far = vec![f64::NEG_INFINITY; first.len()];
                let metric = index.metric();
                for v in 0..n as u32 {
                    let c = label[v as usize] as usize;
                    let s = index.rank(v);
                    let x = nearest[s as usize];
                    if !x.is_finite() {
                        continue;
                    }
                    let y = x.min(metric.distance(index.key(s), index.key(sources[c])));
                    if y > far[c] {
                        far[c] = y;
                        partners[c] = s;
                    }
                }
                join(
                    || graph.dijkstra(&sources, &mut d, &mut heap),
                    || graph.dijkstra(&partners, &mut d2, &mut heap2),
                );
            } else {
                graph.dijkstra(&sources, &mut d, &mut heap);
            }
            let runs: &[&[f64]] = if paired { &[&d, &d2] } else { &[&d] };
            for (i, run) in runs.iter().enumerate() {
                for v in 0..n {
                    let x = if run[v].is_finite() { run[v] } else { 0.0 };
                    dist[v * count + j + i] = x as f32;
                    if j + i == 0 || x < nearest[v] {
                        nearest[v] = x;
                    }
                }
            }
            j += runs.len();
        }
        let (step, q) = quantise(&dist);
        Self {
            count,
            nodes: n,
            edges,
            step,
            q,
            rank: index.shared_ranks(),
            bidirectional: std::sync::OnceLock::new(),
        }
    }

    /// Rebuilds a table from stored quantised values: `count` per node, node-major, with
    /// their step, for a roadmap of `nodes` nodes and `edges` edges, rows reordered for
    /// `index`. `None` if the sizes do not fit or the step is negative or not finite.
    pub(crate) fn from_node_major(
        count: usize,
        (nodes, edges): (usize, usize),
        step: f64,
        q: &[u16],
        index: &SearchIndex,
    ) -> Option<Self> {
        let ok = count >= 1
            && nodes == index.len()
            && nodes.checked_mul(count) == Some(q.len())
            && step.is_finite()
            && step >= 0.0;
        if !ok {
            return None;
        }
        let mut rows = Vec::with_capacity(q.len());
        for &v in index.order() {
            let s = v as usize * count;
            rows.extend_from_slice(&q[s..s + count]);
        }
        Some(Self {
            count,
            nodes,
            edges,
            step,
            q: rows,
            rank: index.shared_ranks(),
            bidirectional: std::sync::OnceLock::new(),
        })
    }

    /// [`from_node_major`](Self::from_node_major) from `f32` distances (the encoding of
    /// files written before the quantised one); `None` also for a negative or non-finite
    /// value.
    pub(crate) fn from_node_major_f32(
        count: usize,
        sizes: (usize, usize),
        dist: &[f32],
        index: &SearchIndex,
    ) -> Option<Self> {
        if !dist.iter().all(|x| x.is_finite() && *x >= 0.0) {
            return None;
        }
        let (step, q) = quantise(dist);
        Self::from_node_major(count, sizes, step, &q, index)
    }

    /// The quantised table node-major (`count()` values per node id) and its step, as the
    /// file stores it.
    ///
    /// # Complexity
    /// `O(n count)`, a new vector.
    pub fn to_node_major(&self) -> (f64, Vec<u16>) {
        let mut out = Vec::with_capacity(self.q.len());
        for v in 0..self.nodes as u32 {
            out.extend_from_slice(self.node_row(v));
        }
        (self.step, out)
    }

    /// Landmarks per component.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Nodes of the roadmap the table was computed for.
    pub fn node_count(&self) -> usize {
        self.nodes
    }

    /// Edges of the roadmap the table was computed for.
    pub fn edge_count(&self) -> usize {
        self.edges
    }

    /// The distance one quantisation step stands for: a stored distance is within half a
    /// step (plus `f32` rounding) of the graph distance.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// The stored distance from the `j`-th landmark of `node`'s component to `node` (`None`
    /// out of range).
    pub fn distance(&self, node: u32, j: usize) -> Option<f64> {
        self.node_row(node)
            .get(j)
            .map(|&q| f64::from(q) * self.step)
    }

    /// Heap memory of the table in bytes (the row map is the search index's).
    pub fn memory_bytes(&self) -> usize {
        self.q.capacity() * std::mem::size_of::<u16>()
    }

    /// The row of node id `node` (empty out of range).
    fn node_row(&self, node: u32) -> &[u16] {
        self.rank.get(node as usize).map_or(&[], |&s| self.row(s))
    }

    /// The row of search id `s` (empty out of range).
    #[inline]
    pub(crate) fn row(&self, s: u32) -> &[u16] {
        let s = s as usize * self.count;
        self.q.get(s..s + self.count).unwrap_or(&[])
    }

    /// The landmark lower bound of the graph distance between the nodes of rows `v` and
    /// `t`: the largest difference of stored values over every landmark, less the rounding
    /// margin, in distance units (0 when negative). For 16, 32 and 64 landmarks it compiles
    /// to a few vector instructions.
    #[inline]
    pub(crate) fn bound(&self, v: &[u16], t: &[u16]) -> f64 {
        let h = largest_difference(v, t);
        ((f64::from(h) - MARGIN_STEPS) * self.step).max(0.0)
    }
}

/// The largest `|v[i] - t[i]|` of two rows, in vector steps for the table's row lengths
/// (16, 32 and 64 landmarks); also the stored table's check in `io.rs`.
#[inline]
pub(crate) fn largest_difference(v: &[u16], t: &[u16]) -> u16 {
    match (v.len(), t.len()) {
        (64, 64) => (0..4)
            .map(|c| max_diff::<16>(&v[c * 16..], &t[c * 16..]))
            .fold(0, u16::max),
        (32, 32) => max_diff::<16>(v, t).max(max_diff::<16>(&v[16..], &t[16..])),
        (16, 16) => max_diff::<16>(v, t),
        _ => v
            .iter()
            .zip(t)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0),
    }
}

/// The largest difference of the first `N` values of `v` and `t` (both at least that long),
/// written with a constant length so that it compiles to vector instructions.
#[inline]
fn max_diff<const N: usize>(v: &[u16], t: &[u16]) -> u16 {
    let (Some(v), Some(t)) = (v.first_chunk::<N>(), t.first_chunk::<N>()) else {
        return 0;
    };
    let (v, _) = v.as_chunks::<8>();
    let (t, _) = t.as_chunks::<8>();
    let mut lanes = [0u16; 8];
    for (x, y) in v.iter().zip(t) {
        lanes = std::array::from_fn(|i| {
            lanes[i].max(x[i].saturating_sub(y[i]) | y[i].saturating_sub(x[i]))
        });
    }
    lanes.into_iter().max().unwrap_or(0)
}

/// The step and the quantised values of distances: `step = max / 65535`, each value rounded
/// to the nearest step.
fn quantise(dist: &[f32]) -> (f64, Vec<u16>) {
    let max = dist.iter().fold(0.0f64, |m, &x| m.max(f64::from(x)));
    let step = max / f64::from(u16::MAX);
    let q = dist
        .iter()
        .map(|&x| {
            if step > 0.0 {
                (f64::from(x) / step)
                    .round()
                    .clamp(0.0, f64::from(u16::MAX)) as u16
            } else {
                0
            }
        })
        .collect();
    (step, q)
}

impl PartialEq for Landmarks {
    fn eq(&self, o: &Self) -> bool {
        self.count == o.count
            && self.nodes == o.nodes
            && self.edges == o.edges
            && (0..self.nodes as u32).all(|v| self.node_row(v) == o.node_row(v))
    }
}

/// The usable edges (not invalid) for the landmark runs.
struct Usable<'a> {
    adjacency: &'a Adjacency,
    /// The weight of every half-edge, computed once for all the runs (a square root per edge
    /// and run otherwise: about a fifth of the table's time).
    weights: Vec<f64>,
}

impl Usable<'_> {
    /// Distances from the nearest of `sources` (search ids) into `d` (infinite where
    /// unreachable).
    fn dijkstra(&self, sources: &[u32], d: &mut [f64], heap: &mut BinaryHeap<Reverse<Entry>>) {
        d.fill(f64::INFINITY);
        heap.clear();
        for &s in sources {
            if let Some(x) = d.get_mut(s as usize) {
                *x = 0.0;
                heap.push(Reverse(Entry::new(0.0, 0, s)));
            }
        }
        let to = self.adjacency.to();
        while let Some(Reverse(top)) = heap.pop() {
            let (du, u) = (top.cost(), top.id());
            if du > d[u as usize] {
                continue;
            }
            for slot in self.adjacency.range(u) {
                let v = to[slot];
                let dv = du + self.weights[slot];
                if dv < d[v as usize] {
                    d[v as usize] = dv;
                    heap.push(Reverse(Entry::new(dv, 0, v)));
                }
            }
        }
    }
}

/// A heap entry ordered by a cost (as [`f64::total_cmp`] orders it), then by two ids, held
/// as one integer so that a step of the heap is one comparison instead of three (part of the
/// gain in the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct Entry(u128);

impl Entry {
    /// The entry of `cost`, ordered among equal costs by `tie`, then by `id`.
    #[inline]
    pub(crate) fn new(cost: f64, tie: u32, id: u32) -> Self {
        let ordered = flip(cost.to_bits() as i64) ^ (1 << 63);
        Self((u128::from(ordered) << 64) | (u128::from(tie) << 32) | u128::from(id))
    }

    /// The cost, exactly as given.
    #[inline]
    pub(crate) fn cost(self) -> f64 {
        f64::from_bits(flip(((self.0 >> 64) as u64 ^ (1 << 63)) as i64))
    }

    /// The last id.
    #[inline]
    pub(crate) fn id(self) -> u32 {
        self.0 as u32
    }
}

/// The bits of a float turned into an integer of the same order as `total_cmp` (negative
/// values have their magnitude bits reversed); its own inverse.
#[inline]
fn flip(bits: i64) -> u64 {
    (bits ^ (((bits >> 63) as u64) >> 1) as i64) as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Entries order exactly as `(cost by total_cmp, tie, id)` and give back their cost.
        #[test]
        fn entries_order_like_the_tuple(
            a in (cost(), 0u32..4, 0u32..4),
            b in (cost(), 0u32..4, 0u32..4),
        ) {
            let (x, y) = (Entry::new(a.0, a.1, a.2), Entry::new(b.0, b.1, b.2));
            let tuple = a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2));
            prop_assert_eq!(x.cmp(&y), tuple);
            prop_assert_eq!(x.cost().to_bits(), a.0.to_bits());
            prop_assert_eq!(x.id(), a.2);
        }

        /// The vector bound is the scalar one, whatever the row length.
        #[test]
        fn bound_is_the_largest_difference(
            rows in prop_oneof![Just(16usize), Just(32), Just(64), 0usize..70].prop_flat_map(|n| (
                proptest::collection::vec(any::<u16>(), n),
                proptest::collection::vec(any::<u16>(), n),
            )),
        ) {
            let (v, t) = rows;
            let table = Landmarks {
                count: v.len(),
                nodes: 0,
                edges: 0,
                step: 0.5,
                q: Vec::new(),
                rank: Arc::from(Vec::new()),
                bidirectional: std::sync::OnceLock::new(),
            };
            let h = v.iter().zip(&t).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
            let want = ((f64::from(h) - MARGIN_STEPS) * 0.5).max(0.0);
            prop_assert_eq!(table.bound(&v, &t).to_bits(), want.to_bits());
        }
    }

    /// Costs for the entry tests: a few that tie often (and the special values), or any
    /// bit pattern (NaNs and infinities included).
    fn cost() -> impl Strategy<Value = f64> {
        prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(1.0),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(f64::NAN),
            proptest::num::f64::ANY,
        ]
    }

    #[test]
    fn entries_of_the_signed_zeros_and_infinity() {
        assert!(Entry::new(-0.0, 0, 0) < Entry::new(0.0, 0, 0));
        assert!(Entry::new(f64::MAX, 9, 9) < Entry::new(f64::INFINITY, 0, 0));
        assert!(Entry::new(f64::NEG_INFINITY, 9, 9) < Entry::new(f64::MIN, 0, 0));
        assert!(Entry::new(-1.0, 0, 0) < Entry::new(-0.5, 0, 0));
        // the tie before the id
        assert!(Entry::new(1.0, 0, 9) < Entry::new(1.0, 1, 0));
        assert_eq!(Entry::new(f64::INFINITY, 1, 2).cost(), f64::INFINITY);
        let nan = f64::from_bits(0x7ff8_0000_0000_0123);
        assert_eq!(Entry::new(nan, 0, 0).cost().to_bits(), nan.to_bits());
    }

    #[test]
    fn bound_is_below_graph_distance_on_a_path() {
        // 0 - 1 - 2 - 3 with weights 1, 2, 3 (points on a line); and a lone node 4
        use super::super::graph::Edge;
        use crate::{Metric, neighbors::KeyMetric};
        let xs: [f64; 5] = [3.0, 0.0, 100.0, 6.0, 1.0];
        let ids = [1u32, 4, 0, 3];
        let edges: Vec<Edge> = ids.windows(2).map(|w| Edge { a: w[0], b: w[1] }).collect();
        let metric = KeyMetric::new(Metric::ConfigEuclidean, 1);
        let index = SearchIndex::new(metric, 1, &xs, None);
        let states = vec![super::super::EdgeState::Valid; 3];
        let adjacency = Adjacency::new(&index, &edges, &states, None, false);
        let mut c = Components::new(5);
        for w in ids.windows(2) {
            c.union(w[0], w[1]);
        }
        let l = Landmarks::compute(&index, &adjacency, &c, 2, 3);
        // farthest from node 0 (x = 3) are nodes 1 and 3 (x = 0 and 6), the tie goes to the
        // smaller id; then node 3, farthest from node 1
        let near = |x: Option<f64>, want: f64| x.is_some_and(|x| (x - want).abs() <= l.step());
        assert!(near(l.distance(1, 0), 0.0));
        assert!(near(l.distance(3, 0), 6.0));
        assert!(near(l.distance(3, 1), 0.0));
        assert!(near(l.distance(0, 0), 3.0));
        assert_eq!(l.distance(2, 0), Some(0.0));
        assert_eq!(l.distance(2, 2), None);
        assert!((l.step() - 6.0 / 65535.0).abs() < 1e-15);
        let h = l.bound(l.node_row(1), l.node_row(3));
        assert!(h <= 6.0 && h > 5.999);
        // a bound is never above the true distance: 0 to 4 (x = 3 and 1) is 2 apart
        let b04 = l.bound(l.node_row(0), l.node_row(4));
        assert!(b04 <= 2.0 && b04 > 1.999, "{b04}");
        // node-major round trips, quantised and from f32
        let (step, q) = l.to_node_major();
        let again = Landmarks::from_node_major(2, (5, 3), step, &q, &index).unwrap();
        assert_eq!(again, l);
        let f: Vec<f32> = q.iter().map(|&x| (f64::from(x) * step) as f32).collect();
        let from_f32 = Landmarks::from_node_major_f32(2, (5, 3), &f, &index).unwrap();
        assert_eq!(from_f32, l);
        assert!(Landmarks::from_node_major_f32(2, (5, 3), &[-1.0; 10], &index).is_none());
        assert!(Landmarks::from_node_major(2, (5, 3), f64::NAN, &q, &index).is_none());
        assert!(Landmarks::from_node_major(3, (5, 3), step, &q, &index).is_none());
    }
}
