//! Landmark distances for the query search: ALT (A*, Landmarks, Triangle inequality; Goldberg
//! and Harrelson, "Computing the shortest path: A* search meets graph theory", SODA 2005).
//!
//! For a few landmark nodes `L` per component, the table holds the graph distance `d(L, v)`
//! from `L` to every node `v` of its component, over the edges that are not
//! [`EdgeState::Invalid`] (valid and unchecked ones). By the triangle inequality
//! `d(v, t) >= |d(L, t) - d(L, v)|` for every pair in that component, so
//!
//! `h(v) = max_L |d(L, t) - d(L, v)|`
//!
//! is an admissible and consistent A* heuristic towards `t`; the search takes the larger of it
//! and the metric distance (another consistent lower bound, because every edge is a straight
//! segment whose weight is its metric length).
//!
//! # Staleness
//! Removing edges (marking them invalid) only makes graph distances longer, so a table
//! computed before the removal still gives lower bounds, and stays consistent on the edges
//! that remain: the roadmap keeps it. Adding a node or an edge, or freeing an invalid edge,
//! can make distances shorter: the roadmap drops the table and computes a new one on the next
//! query (or [`Roadmap::landmarks`](super::Roadmap::landmarks)).
//!
//! # Storage
//! Distances are kept as `f32` (rounded to nearest) in node-major order, `count` values per
//! node. The heuristic subtracts a margin of `2^-23 (a + b)` from each `|a - b|`, which covers
//! the rounding of both values, so it stays a lower bound of the exact (`f64`) one.
//!
//! Landmarks are chosen by farthest-point selection inside each component: the first is the
//! node farthest (in graph distance) from the component's smallest id, each next one the node
//! whose nearest landmark is farthest (ties: smallest id). The choice and the table depend only
//! on the graph, never on the thread count.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use petgraph::graph::UnGraph;
use petgraph::visit::EdgeRef;

use super::{Components, EdgeState};

/// Landmarks per component used by the roadmap (8 `f32` values, 32 bytes per node).
pub const DEFAULT_LANDMARKS: usize = 8;

/// Relative margin that makes the `f32` differences lower bounds of the exact ones (2^-23).
const MARGIN: f64 = 1.0 / 8_388_608.0;

/// Which lower bound guides the query search (see [`Roadmap::search_with_heuristic`](super::Roadmap::search_with_heuristic)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum Heuristic {
    /// The metric distance to the goal only (plain A*).
    Metric,
    /// The larger of the metric distance and the landmark bound (ALT); the default.
    #[default]
    Landmarks,
    /// No heuristic (Dijkstra's algorithm), the reference.
    Zero,
}

/// Graph distances from a few landmarks per component (see the [module docs](self)).
#[derive(Clone, Debug, PartialEq)]
pub struct Landmarks {
    count: usize,
    nodes: usize,
    edges: usize,
    /// `count` distances per node, node-major.
    dist: Vec<f32>,
}

impl Landmarks {
    /// Computes the table for a graph with the given edge states and components (which must be
    /// the components of the edges that are not invalid).
    ///
    /// # Complexity
    /// `count + 1` multi-source Dijkstra runs, `O((count + 1) (n + m) log n)`.
    pub(crate) fn compute(
        graph: &UnGraph<(), f64>,
        states: &[EdgeState],
        comps: &Components,
        count: usize,
    ) -> Self {
        let n = graph.node_count();
        let count = count.max(1);
        let csr = Csr::new(graph, states);
        // dense component labels in order of smallest node id, and each component's first node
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
                first.push(v);
            }
            label[v as usize] = of_root[r];
        }
        drop(of_root);
        let mut dist = vec![0f32; n * count];
        let mut d = vec![f64::INFINITY; n];
        let mut nearest = vec![f64::INFINITY; n];
        let mut heap = BinaryHeap::new();
        csr.dijkstra(&first, &mut d, &mut heap);
        nearest.copy_from_slice(&d);
        let mut sources = first.clone();
        for j in 0..count {
            // the farthest node of each component from the landmarks chosen so far
            let mut best = vec![f64::NEG_INFINITY; first.len()];
            for v in 0..n {
                let c = label[v] as usize;
                let x = nearest[v];
                if x.is_finite() && x > best[c] {
                    best[c] = x;
                    sources[c] = v as u32;
                }
            }
            csr.dijkstra(&sources, &mut d, &mut heap);
            for v in 0..n {
                let x = if d[v].is_finite() { d[v] } else { 0.0 };
                dist[v * count + j] = x as f32;
                if j == 0 || x < nearest[v] {
                    nearest[v] = x;
                }
            }
        }
        Self {
            count,
            nodes: n,
            edges: graph.edge_count(),
            dist,
        }
    }

    /// Rebuilds a table from stored values: `count` per node, node-major, for a roadmap of
    /// `nodes` nodes and `edges` edges. `None` if the sizes do not fit or a value is negative
    /// or not finite.
    pub(crate) fn from_raw(
        count: usize,
        nodes: usize,
        edges: usize,
        dist: Vec<f32>,
    ) -> Option<Self> {
        let ok = count >= 1
            && nodes.checked_mul(count) == Some(dist.len())
            && dist.iter().all(|x| x.is_finite() && *x >= 0.0);
        ok.then_some(Self {
            count,
            nodes,
            edges,
            dist,
        })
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

    /// The stored distance from the `j`-th landmark of `node`'s component to `node` (`None`
    /// out of range).
    pub fn distance(&self, node: u32, j: usize) -> Option<f32> {
        if j >= self.count {
            return None;
        }
        self.dist.get(node as usize * self.count + j).copied()
    }

    /// The whole table, `count()` values per node, node-major.
    pub fn raw(&self) -> &[f32] {
        &self.dist
    }

    /// Heap memory of the table in bytes.
    pub fn memory_bytes(&self) -> usize {
        self.dist.capacity() * std::mem::size_of::<f32>()
    }

    /// The row of `node` (empty out of range).
    #[inline]
    pub(crate) fn row(&self, node: u32) -> &[f32] {
        let s = node as usize * self.count;
        self.dist.get(s..s + self.count).unwrap_or(&[])
    }

    /// The landmark lower bound of the distance between the nodes of rows `a` and `b`.
    #[inline]
    pub(crate) fn bound(a: &[f32], b: &[f32]) -> f64 {
        let mut h = 0.0f64;
        for (&x, &y) in a.iter().zip(b) {
            let (x, y) = (f64::from(x), f64::from(y));
            let v = (x - y).abs() - MARGIN * (x + y);
            h = h.max(v);
        }
        h
    }
}

/// A compressed adjacency of the edges that are not invalid.
struct Csr {
    start: Vec<u32>,
    to: Vec<u32>,
    w: Vec<f64>,
}

impl Csr {
    fn new(graph: &UnGraph<(), f64>, states: &[EdgeState]) -> Self {
        let n = graph.node_count();
        let usable = |i: usize| states.get(i) != Some(&EdgeState::Invalid);
        let mut deg = vec![0u32; n + 1];
        for e in graph.edge_references() {
            if usable(e.id().index()) {
                deg[e.source().index()] += 1;
                deg[e.target().index()] += 1;
            }
        }
        let mut start = vec![0u32; n + 1];
        for v in 0..n {
            start[v + 1] = start[v] + deg[v];
        }
        let total = start[n] as usize;
        let mut to = vec![0u32; total];
        let mut w = vec![0f64; total];
        let mut fill: Vec<u32> = start[..n].to_vec();
        for e in graph.edge_references() {
            if !usable(e.id().index()) {
                continue;
            }
            let (a, b) = (e.source().index(), e.target().index());
            for (x, y) in [(a, b), (b, a)] {
                let slot = fill[x] as usize;
                to[slot] = y as u32;
                w[slot] = *e.weight();
                fill[x] += 1;
            }
        }
        Self { start, to, w }
    }

    /// Distances from the nearest of `sources` into `d` (infinite where unreachable).
    fn dijkstra(&self, sources: &[u32], d: &mut [f64], heap: &mut BinaryHeap<Reverse<(Key, u32)>>) {
        d.fill(f64::INFINITY);
        heap.clear();
        for &s in sources {
            if let Some(x) = d.get_mut(s as usize) {
                *x = 0.0;
                heap.push(Reverse((Key(0.0), s)));
            }
        }
        while let Some(Reverse((Key(du), u))) = heap.pop() {
            let u = u as usize;
            if du > d[u] {
                continue;
            }
            let (s, e) = (self.start[u] as usize, self.start[u + 1] as usize);
            for (&v, &w) in self.to[s..e].iter().zip(&self.w[s..e]) {
                let dv = du + w;
                if dv < d[v as usize] {
                    d[v as usize] = dv;
                    heap.push(Reverse((Key(dv), v)));
                }
            }
        }
    }
}

/// An `f64` ordered by `total_cmp`, for heaps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Key(pub(crate) f64);

impl Eq for Key {}

impl PartialOrd for Key {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Key {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use petgraph::graph::NodeIndex;

    #[test]
    fn bound_is_below_graph_distance_on_a_path() {
        // 0 - 1 - 2 - 3 with weights 1, 2, 3; and a lone node 4
        let mut g = UnGraph::<(), f64>::default();
        for _ in 0..5 {
            g.add_node(());
        }
        for (a, b, w) in [(0, 1, 1.0), (1, 2, 2.0), (2, 3, 3.0)] {
            g.add_edge(NodeIndex::new(a), NodeIndex::new(b), w);
        }
        let states = vec![EdgeState::Valid; 3];
        let mut c = Components::new(5);
        c.union(0, 1);
        c.union(1, 2);
        c.union(2, 3);
        let l = Landmarks::compute(&g, &states, &c, 2);
        // farthest from node 0 is node 3, then node 0
        assert_eq!(l.row(3)[0], 0.0);
        assert_eq!(l.row(0)[0], 6.0);
        assert_eq!(l.row(0)[1], 0.0);
        let h = Landmarks::bound(l.row(0), l.row(3));
        assert!(h <= 6.0 && h > 5.99);
        assert_eq!(l.row(4), &[0.0, 0.0]);
    }
}
