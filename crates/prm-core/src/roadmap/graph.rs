//! The roadmap's edge storage: one record per edge in insertion order.
//!
//! Until 0.1 the roadmap kept its edges in a petgraph `UnGraph<(), f64>`. Its adjacency is a
//! linked list threaded through a 24-byte edge record, so walking a node's edges is a chain of
//! dependent loads over nodes scattered in memory, and the graph search of a query was memory
//! bound. The roadmap now keeps a plain edge list (8 bytes an edge: both ends; the weight is
//! the metric distance of the ends' keys, recomputed bit for bit when needed, and stored only
//! for a roadmap made from parts whose weights are something else) and, for the search, a compressed adjacency over nodes renumbered for
//! locality (`search.rs`); figures in `docs/benchmarks.md`. petgraph stays a dev-dependency,
//! as the Dijkstra oracle of the tests.

/// One edge of the roadmap: ends `a` (the node it was found from) and `b`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Edge {
    pub(crate) a: u32,
    pub(crate) b: u32,
}
