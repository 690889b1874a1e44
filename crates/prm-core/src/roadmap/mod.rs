//! The probabilistic roadmap (textbook §5.5): nodes (milestones) in `Q_free` joined by
//! collision-free straight-line edges.
//!
//! - [`Roadmap::build`] samples and connects (§5.5.1, §5.5.2), [`Roadmap::grow`] adds more;
//! - [`Roadmap::enhance`] joins components (§5.5.3);
//! - [`Roadmap::query`] joins a start and a goal and searches the graph, on `&self`.
//!
//! The roadmap owns its data and borrows nothing from the scene: node configurations are stored
//! flat (`dof` values per node), the metric keys beside them (only for the workspace metrics;
//! for the configuration metrics the key is the configuration), the edges are a list in
//! insertion order with their metric lengths (`graph.rs`, measured faster and smaller than
//! petgraph's graph), the query search runs on its own layout with nodes renumbered for
//! memory locality (`search.rs`), and a union-find tracks the connected
//! components. [`Roadmap::to_parts`] / [`Roadmap::from_parts`] expose the plain data
//! so the roadmap can be saved and loaded; [`io`] is the binary file format
//! ([`Roadmap::save`], [`Roadmap::load`], [`io::read_info`]).
//!
//! # Validity states
//! Every node has a [`NodeState`] and every edge an [`EdgeState`], so that a roadmap can hold
//! what it knows to be blocked without using it (after [`Roadmap::revalidate`] against a
//! changed scene) and edges it has not checked yet (Lazy PRM, [`EdgeChecking::Lazy`]):
//! - the graph search and the components use only edges that are not
//!   [`EdgeState::Invalid`], and queries never join start or goal to an invalid node;
//! - [`EdgeState::Unchecked`] edges are checked by [`Roadmap::query_lazy`] (or
//!   [`Roadmap::query`], which forgets what it learned) when a candidate path uses them.
//!
//! A roadmap built eagerly has only valid nodes and edges, and behaves exactly as before.

mod bidir;
mod build;
mod components;
mod enhance;
mod graph;
mod hierarchy;
pub mod io;
pub mod landmarks;
mod lazy;
mod query;
mod revalidate;
mod search;

pub use build::GrowReport;
pub use components::Components;
pub use enhance::EnhanceReport;
pub use hierarchy::{QueryIndex, QueryIndexDeclined};
pub use io::{
    IgnoredCache, LoadRoadmapError, LoadedRoadmap, RoadmapInfo, SaveLandmarks, SaveRoadmapError,
    SavedIndex,
};
pub use landmarks::{
    DEFAULT_LANDMARKS, HIGH_DIMENSION_LANDMARKS, Heuristic, Landmarks, landmarks_for,
};
pub(crate) use query::validate_ends;
pub use query::{NoPathReason, QueryOutcome, Solution};
pub use revalidate::RevalidateReport;

use std::sync::OnceLock;

use crate::PlanningContext;
use crate::error::{BuildRoadmapError, RoadmapPartsError};

use crate::metric::Distance;
use crate::neighbors::{KeyMetric, NearestNeighbors, NeighborIndex, key_of};
use crate::options::RoadmapOptions;

use graph::Edge;
use search::{Adjacency, SearchIndex};

/// The id of a roadmap node (a milestone). Ids are dense: `0..node_count()`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(transparent))]
pub struct NodeId(pub u32);

impl NodeId {
    /// The id as an index.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Display for NodeId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// The largest number of nodes a roadmap may hold: 2³¹ − 1 (node ids are `u32`, and the
/// union-find of the components keeps an id or a set size in 31 bits; a roadmap this big
/// would take about 600 GB).
pub const MAX_NODES: u64 = (1 << 31) - 1;

/// What is known about an edge's motion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum EdgeState {
    /// Checked collision-free with the current scene.
    #[default]
    Valid,
    /// Checked and found in collision (kept so that a scene change can free it again).
    Invalid,
    /// Not checked yet (Lazy PRM): usable by the search, checked before it is returned.
    Unchecked,
}

impl EdgeState {
    /// The state's byte in roadmap files (0 valid, 1 invalid, 2 unchecked).
    pub fn to_byte(self) -> u8 {
        match self {
            EdgeState::Valid => 0,
            EdgeState::Invalid => 1,
            EdgeState::Unchecked => 2,
        }
    }

    /// The state of a file byte, `None` for an unknown byte.
    pub fn from_byte(b: u8) -> Option<Self> {
        match b {
            0 => Some(EdgeState::Valid),
            1 => Some(EdgeState::Invalid),
            2 => Some(EdgeState::Unchecked),
            _ => None,
        }
    }

    /// The state's name (`valid`, `invalid`, `unchecked`).
    pub fn name(self) -> &'static str {
        match self {
            EdgeState::Valid => "valid",
            EdgeState::Invalid => "invalid",
            EdgeState::Unchecked => "unchecked",
        }
    }
}

/// What is known about a node's configuration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum NodeState {
    /// Collision-free in the current scene.
    #[default]
    Valid,
    /// In collision in the current scene: never joined to a query, all its edges invalid.
    Invalid,
}

impl NodeState {
    /// The state's byte in roadmap files (0 valid, 1 invalid).
    pub fn to_byte(self) -> u8 {
        match self {
            NodeState::Valid => 0,
            NodeState::Invalid => 1,
        }
    }

    /// The state of a file byte, `None` for an unknown byte.
    pub fn from_byte(b: u8) -> Option<Self> {
        match b {
            0 => Some(NodeState::Valid),
            1 => Some(NodeState::Invalid),
            _ => None,
        }
    }
}

/// When the edges found by [`Roadmap::grow`] are checked with the local planner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum EdgeChecking {
    /// At once: only collision-free edges are added (the textbook's PRM).
    #[default]
    Eager,
    /// Never while building: every candidate edge is added as [`EdgeState::Unchecked`] and
    /// checked when a query's path uses it (Lazy PRM, Bohlin and Kavraki).
    Lazy,
}

impl EdgeChecking {
    /// The mode's name (`eager`, `lazy`).
    pub fn name(self) -> &'static str {
        match self {
            EdgeChecking::Eager => "eager",
            EdgeChecking::Lazy => "lazy",
        }
    }
}

/// What building does with a candidate edge that fails its local-planner check.
///
/// Keeping them costs memory (one edge each) but lets [`Roadmap::revalidate`] free them
/// when an obstacle is removed or moved away; discarded edges can never come back.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum RejectedEdges {
    /// Forget them (the default: the least memory).
    #[default]
    Discard,
    /// Store them as [`EdgeState::Invalid`] edges: never searched and never joining
    /// components, re-checked by [`Roadmap::revalidate`] when its predicate marks them.
    Keep,
}

impl RejectedEdges {
    /// The policy's name (`discard`, `keep`).
    pub fn name(self) -> &'static str {
        match self {
            RejectedEdges::Discard => "discard",
            RejectedEdges::Keep => "keep",
        }
    }

    /// The policy's code in roadmap files (0 discard, 1 keep).
    pub fn to_code(self) -> u32 {
        match self {
            RejectedEdges::Discard => 0,
            RejectedEdges::Keep => 1,
        }
    }

    /// The policy of a file code, `None` for an unknown code.
    pub fn from_code(code: u32) -> Option<Self> {
        match code {
            0 => Some(RejectedEdges::Discard),
            1 => Some(RejectedEdges::Keep),
            _ => None,
        }
    }
}

/// Edges counted by state (see [`Roadmap::edge_state_counts`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StateCounts {
    /// Valid edges.
    pub valid: u64,
    /// Invalid edges.
    pub invalid: u64,
    /// Unchecked edges.
    pub unchecked: u64,
}

impl StateCounts {
    fn slot(&mut self, s: EdgeState) -> &mut u64 {
        match s {
            EdgeState::Valid => &mut self.valid,
            EdgeState::Invalid => &mut self.invalid,
            EdgeState::Unchecked => &mut self.unchecked,
        }
    }
}

/// A probabilistic roadmap. See the [module docs](self).
///
/// # Examples
/// ```
/// use prm_core::*;
/// let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.05).unwrap();
/// let checker = |q: &[f64]| (q[0] - 5.0).hypot(q[1] - 5.0) > 2.0; // a disc obstacle
/// let local = StraightLine::new(&space, &checker);
/// let ctx = PlanningContext { space: &space, checker: &checker, local_planner: &local, workspace: None };
/// let opts = RoadmapOptions::default().with_samples(200);
/// let roadmap = Roadmap::build(&ctx, &opts, &Termination::none(), &mut no_progress).unwrap();
/// assert_eq!(roadmap.node_count(), 200);
/// let answer = roadmap.query(&ctx, &[1.0, 5.0], &[9.0, 5.0], &QueryOptions::default()).unwrap();
/// assert!(answer.path().is_some());
/// ```
#[derive(Clone, Debug)]
pub struct Roadmap {
    dof: usize,
    options: RoadmapOptions,
    key_metric: KeyMetric,
    key_len: usize,
    configs: Vec<f64>,
    /// Workspace keys; empty for the configuration metrics (the configuration is the key).
    keys: Vec<f64>,
    /// Every edge in insertion order (the edge index is the position).
    edges: Vec<Edge>,
    /// The edge weights, by edge index, only when they are not the metric distances of the
    /// ends' keys (never for a built roadmap; checked for one made from parts): otherwise a
    /// weight is recomputed, bit for bit the same, when needed.
    weights: Option<Vec<f64>>,
    /// The search layout with the landmark table, built on first use after nodes or edges
    /// were added (see `search.rs`).
    search: OnceLock<SearchIndex>,
    /// A landmark table read from a file, fitted to the search layout by the first query.
    pending: Pending,
    /// Nodes from this id on have no edges (they were added after the last edge).
    edgeless_from: u32,
    /// One state per edge, by edge index.
    edge_states: Vec<EdgeState>,
    /// One state per node, by node id.
    node_states: Vec<NodeState>,
    checking: EdgeChecking,
    /// What eager building does with candidate edges that fail their check.
    rejected: RejectedEdges,
    /// Edges by state, kept current.
    counts: StateCounts,
    components: Components,
    /// Invalid nodes alone in their set of `components` (all of them: every edge at an
    /// invalid node is invalid), which [`component_count`](Self::component_count) leaves
    /// out; recomputed with the components.
    isolated_invalid: usize,
    index: NeighborIndex,
    samples_drawn: u64,
    enhance_rounds: u64,
}

/// The plain data of a roadmap, for saving and loading (see [`Roadmap::to_parts`]).
///
/// Edge weights are the exact `f64` metric lengths, so a roadmap rebuilt with
/// [`Roadmap::from_parts`] answers every query identically.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RoadmapParts {
    /// Coordinates per node.
    pub dof: usize,
    /// The options the roadmap was built with (metric, connection, seed, ...).
    pub options: RoadmapOptions,
    /// Values per workspace point of the keys (1 for the configuration metrics).
    pub key_group: usize,
    /// Values per key (`dof` for the configuration metrics).
    pub key_len: usize,
    /// Node configurations, `dof` values per node.
    pub nodes: Vec<f64>,
    /// Node keys, `key_len` values per node; empty for the configuration metrics.
    pub keys: Vec<f64>,
    /// Edges as `(a, b, weight)` in insertion order.
    pub edges: Vec<(u32, u32, f64)>,
    /// Samples drawn so far (so that growing continues the random sequence).
    pub samples_drawn: u64,
    /// Enhancement rounds done so far (same reason).
    pub enhance_rounds: u64,
    /// One state per edge, in the order of `edges`; empty means every edge is valid.
    #[cfg_attr(feature = "serde", serde(default))]
    pub edge_states: Vec<EdgeState>,
    /// One state per node; empty means every node is valid.
    #[cfg_attr(feature = "serde", serde(default))]
    pub node_states: Vec<NodeState>,
    /// How new edges are checked.
    #[cfg_attr(feature = "serde", serde(default))]
    pub checking: EdgeChecking,
    /// What building does with candidate edges that fail their check.
    #[cfg_attr(feature = "serde", serde(default))]
    pub rejected_edges: RejectedEdges,
}

impl Roadmap {
    /// An empty roadmap for the context's space, ready to [`grow`](Self::grow).
    ///
    /// # Errors
    /// [`BuildRoadmapError::Options`] for invalid options,
    /// [`BuildRoadmapError::WorkspaceRequired`] for a workspace metric without a workspace map,
    /// and [`BuildRoadmapError::UnusableWorkspace`] for a map without coordinates.
    pub fn empty(
        ctx: &PlanningContext<'_>,
        options: &RoadmapOptions,
    ) -> Result<Self, BuildRoadmapError> {
        options.validate()?;
        let distance = Distance::new(options.metric, ctx.workspace).ok_or(
            BuildRoadmapError::WorkspaceRequired {
                metric: options.metric,
            },
        )?;
        if let Some((points, dim)) = distance.unusable_workspace() {
            return Err(BuildRoadmapError::UnusableWorkspace { points, dim });
        }
        let key_len = distance.key_len(ctx.space);
        let key_metric = KeyMetric::new(options.metric, distance.group());
        Ok(Self {
            dof: ctx.space.dof(),
            options: options.clone(),
            key_metric,
            key_len,
            configs: Vec::new(),
            keys: Vec::new(),
            edges: Vec::new(),
            weights: None,
            search: OnceLock::new(),
            pending: Pending::default(),
            edgeless_from: 0,
            edge_states: Vec::new(),
            node_states: Vec::new(),
            checking: EdgeChecking::Eager,
            rejected: RejectedEdges::Discard,
            counts: StateCounts::default(),
            components: Components::default(),
            isolated_invalid: 0,
            index: NeighborIndex::new(key_metric, key_len),
            samples_drawn: 0,
            enhance_rounds: 0,
        })
    }

    /// How edges found by [`grow`](Self::grow) are checked (eager by default).
    pub fn checking(&self) -> EdgeChecking {
        self.checking
    }

    /// Sets how edges found by later [`grow`](Self::grow) calls (and enhancement's near-node
    /// samples) are checked; edges already in the roadmap keep their states.
    pub fn set_checking(&mut self, checking: EdgeChecking) {
        self.checking = checking;
    }

    /// What later [`grow`](Self::grow) calls do with candidate edges that fail their check
    /// ([`RejectedEdges::Discard`] by default).
    pub fn rejected_edges(&self) -> RejectedEdges {
        self.rejected
    }

    /// Sets what later [`grow`](Self::grow) calls do with candidate edges that fail their
    /// check; see [`build_with`](Self::build_with) to choose it for a build.
    pub fn set_rejected_edges(&mut self, rejected: RejectedEdges) {
        self.rejected = rejected;
    }

    /// The state of edge `e` (edge indices follow [`edges`](Self::edges)); `None` if there is
    /// no such edge.
    pub fn edge_state(&self, e: usize) -> Option<EdgeState> {
        self.edge_states.get(e).copied()
    }

    /// Every edge's state, in the order of [`edges`](Self::edges).
    pub fn edge_states(&self) -> &[EdgeState] {
        &self.edge_states
    }

    /// The state of node `id`; `None` if there is no such node.
    pub fn node_state(&self, id: NodeId) -> Option<NodeState> {
        self.node_states.get(id.index()).copied()
    }

    /// Every node's state, in id order.
    pub fn node_states(&self) -> &[NodeState] {
        &self.node_states
    }

    /// Edges counted by state.
    pub fn edge_state_counts(&self) -> StateCounts {
        self.counts
    }

    /// Number of invalid nodes.
    pub fn invalid_node_count(&self) -> usize {
        self.node_states
            .iter()
            .filter(|&&s| s == NodeState::Invalid)
            .count()
    }

    /// Coordinates per node.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.configs.len() / self.dof.max(1)
    }

    /// Number of edges, whatever their state (see [`edge_state_counts`](Self::edge_state_counts)).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Number of connected components of the valid nodes (an invalid node, in collision
    /// after a scene change, is in none: every edge at it is invalid).
    pub fn component_count(&self) -> usize {
        // (saturating: the invariant keeps them apart, a doctored file should not panic)
        self.components
            .count()
            .saturating_sub(self.isolated_invalid)
    }

    /// The configuration of node `id` (empty if there is no such node).
    pub fn node(&self, id: NodeId) -> &[f64] {
        key_of(&self.configs, self.dof, id.0)
    }

    /// All nodes with their configurations, in id order.
    pub fn nodes(&self) -> impl ExactSizeIterator<Item = (NodeId, &[f64])> + '_ {
        self.configs
            .chunks_exact(self.dof.max(1))
            .enumerate()
            .map(|(i, q)| (NodeId(i as u32), q))
    }

    /// All edges as `(a, b, weight)` in insertion order (`a` is the node the edge was found
    /// from), whatever their state; the `i`-th edge's state is
    /// [`edge_state(i)`](Self::edge_state).
    pub fn edges(&self) -> impl ExactSizeIterator<Item = (NodeId, NodeId, f64)> + '_ {
        (0..self.edges.len()).map(|i| {
            let e = self.edges[i];
            (NodeId(e.a), NodeId(e.b), self.edge_weight(i))
        })
    }

    /// A representative id of the component of `id` (equal for nodes of one component);
    /// `None` for an id that is not a node of the roadmap.
    pub fn component_of(&self, id: NodeId) -> Option<NodeId> {
        self.has_node(id)
            .then(|| NodeId(self.components.find(id.0)))
    }

    /// Whether two nodes are in the same connected component (false when either is not a
    /// node of the roadmap).
    pub fn same_component(&self, a: NodeId, b: NodeId) -> bool {
        self.has_node(a) && self.has_node(b) && self.components.same(a.0, b.0)
    }

    /// Whether `id` is a node of the roadmap.
    fn has_node(&self, id: NodeId) -> bool {
        (id.0 as usize) < self.node_count()
    }

    /// Every connected component of the valid nodes as a list of node ids (increasing),
    /// largest component first (ties: the one with the smallest id first).
    ///
    /// # Complexity
    /// `O(n α(n))`.
    pub fn components(&self) -> Vec<Vec<NodeId>> {
        self.valid_groups()
            .into_iter()
            .map(|g| g.into_iter().map(NodeId).collect())
            .collect()
    }

    /// The sets of the components as [`Components::groups`] lists them, less the invalid
    /// nodes (each alone: an invalid node is in no component, see `component_count`).
    pub(crate) fn valid_groups(&self) -> Vec<Vec<u32>> {
        let mut groups = self.components.groups();
        groups.retain(|g| !(g.len() == 1 && self.node_invalid(g[0])));
        groups
    }

    /// Number of edges at node `id` that are not known to be invalid.
    ///
    /// # Complexity
    /// `O(1)`; the first call after edges were added or changed state rebuilds the search
    /// adjacency, `O(n + m)`.
    pub fn degree(&self, id: NodeId) -> usize {
        if id.index() >= self.node_count() {
            return 0;
        }
        let index = self.search_index();
        self.adjacency().degree(index.rank(id.0))
    }

    /// Every node's [`degree`](Self::degree) (usable edges, a self-loop once), by node id,
    /// counted from the edge list without laying the graph out for the search.
    ///
    /// # Complexity
    /// `O(n + m)`.
    pub(crate) fn degrees(&self) -> Vec<u32> {
        let mut degrees = vec![0u32; self.node_count()];
        for (i, e) in self.edges.iter().enumerate() {
            // (as the search adjacency counts them: an edge without a state is usable)
            if self.edge_states.get(i) == Some(&EdgeState::Invalid) {
                continue;
            }
            for end in [e.a, e.b].iter().take(if e.a == e.b { 1 } else { 2 }) {
                if let Some(d) = degrees.get_mut(*end as usize) {
                    *d += 1;
                }
            }
        }
        degrees
    }

    /// The index of the first edge between `a` and `b` (either direction, any state);
    /// `None` if there is none.
    ///
    /// # Complexity
    /// `O(m)`: a scan of the edge list (the search adjacency holds no edge ids).
    pub fn find_edge(&self, a: NodeId, b: NodeId) -> Option<usize> {
        self.edges
            .iter()
            .position(|e| (e.a, e.b) == (a.0, b.0) || (e.a, e.b) == (b.0, a.0))
    }

    /// Whether an edge joins `a` and `b`: `O(1)` when either was added after the last edge,
    /// as the new nodes of a growth round are, else [`find_edge`](Self::find_edge).
    pub(crate) fn has_edge(&self, a: u32, b: u32) -> bool {
        if a >= self.edgeless_from || b >= self.edgeless_from {
            return false;
        }
        self.find_edge(NodeId(a), NodeId(b)).is_some()
    }

    /// The search layout, rebuilt if nodes or edges were added since it was last used.
    pub(crate) fn search_index(&self) -> &SearchIndex {
        self.search.get_or_init(|| {
            SearchIndex::new(
                self.key_metric,
                self.key_len,
                self.keys(),
                self.index.spatial_order(),
            )
        })
    }

    /// The usable edges by search id, rebuilt if edges were added or changed usability
    /// since it was last used; with edge ids when the roadmap has unchecked edges.
    pub(crate) fn adjacency(&self) -> &Adjacency {
        let index = self.search_index();
        index.adjacency.get_or_init(|| {
            Adjacency::new(
                index,
                &self.edges,
                &self.edge_states,
                self.weights.as_deref(),
                self.counts.unchecked > 0,
            )
        })
    }

    /// The edge with index `e` (callers pass indices below `edge_count()`).
    #[inline]
    pub(crate) fn edge(&self, e: u32) -> &Edge {
        &self.edges[e as usize]
    }

    /// The weight of edge `e` (below `edge_count()`): the stored one if the roadmap keeps
    /// weights, else the metric distance of its ends' keys.
    pub(crate) fn edge_weight(&self, e: usize) -> f64 {
        match &self.weights {
            Some(w) => w[e],
            None => {
                let x = self.edges[e];
                self.key_metric.distance(self.key(x.a), self.key(x.b))
            }
        }
    }

    /// Every edge, by index.
    pub(crate) fn raw_edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The options the roadmap was built with.
    pub fn options(&self) -> &RoadmapOptions {
        &self.options
    }

    /// Samples drawn so far, valid or not (by build, grow and enhancement).
    pub fn samples_drawn(&self) -> u64 {
        self.samples_drawn
    }

    /// The metric over keys used by the roadmap.
    pub fn key_metric(&self) -> KeyMetric {
        self.key_metric
    }

    /// The distance between two nodes under the roadmap's metric (NaN when either is not a
    /// node of the roadmap).
    pub fn distance(&self, a: NodeId, b: NodeId) -> f64 {
        if !(self.has_node(a) && self.has_node(b)) {
            return f64::NAN;
        }
        self.key_metric.distance(self.key(a.0), self.key(b.0))
    }

    /// The `k` nodes nearest to node `id` (itself excluded) under the roadmap's metric, sorted
    /// by distance then id.
    pub fn nearest_nodes(&self, id: NodeId, k: usize) -> Vec<(NodeId, f64)> {
        let mut out = Vec::new();
        let key = self.key(id.0).to_vec();
        self.index
            .nearest(self.keys(), &key, k, Some(id.0), &mut out);
        out.into_iter()
            .map(|n| (NodeId(n.id), n.distance))
            .collect()
    }

    /// The `k` nodes nearest to a key (a configuration for the configuration metrics, a
    /// workspace key of [`key_len`](Self::node_key) values otherwise) under the roadmap's
    /// metric, sorted by distance then id; empty if the key has the wrong length.
    pub fn nearest_to_key(&self, key: &[f64], k: usize) -> Vec<(NodeId, f64)> {
        if key.len() != self.key_len {
            return Vec::new();
        }
        let mut out = Vec::new();
        self.index.nearest(self.keys(), key, k, None, &mut out);
        out.into_iter()
            .map(|n| (NodeId(n.id), n.distance))
            .collect()
    }

    /// The metric key of node `id` (its configuration for the configuration metrics; empty
    /// if there is no such node).
    pub fn node_key(&self, id: NodeId) -> &[f64] {
        self.key(id.0)
    }

    /// Approximate heap memory held by the roadmap, in bytes (node and key storage, graph,
    /// edge and node states, components, the nearest-neighbour index, the landmark table once
    /// computed).
    pub fn memory_bytes(&self) -> usize {
        let f = std::mem::size_of::<f64>();
        let nodes = self.configs.capacity() * f + self.keys.capacity() * f;
        let graph = self.edges.capacity() * std::mem::size_of::<Edge>()
            + self.weights.as_ref().map_or(0, |w| w.capacity() * f)
            + self.search.get().map_or(0, SearchIndex::memory_bytes)
            + self.pending.memory_bytes();
        let comps = self.components.memory_bytes();
        let states = self.edge_states.capacity() + self.node_states.capacity();
        let tree = self.index.memory_bytes();
        nodes + graph + comps + states + tree
    }

    /// The landmark table of the query search ([`Landmarks`]), computed now if it is not
    /// there yet (after a change that can shorten graph distances, or for a roadmap loaded
    /// without one). Queries call this themselves; call it after building to pay the cost
    /// up front.
    ///
    /// # Complexity
    /// `O(l (n + m) log n)` the first time, for `l` one more than [`landmarks_for`] the
    /// roadmap's dimension (32, or 64 above three dimensions); `O(1)` after. A table loaded
    /// with the roadmap is used as saved, with the number of landmarks it was saved with.
    pub fn landmarks(&self) -> &Landmarks {
        let index = self.search_index();
        let adjacency = self.adjacency();
        index.landmarks.get_or_init(|| {
            self.fit_pending(index).unwrap_or_else(|| {
                Landmarks::compute(
                    index,
                    adjacency,
                    &self.components,
                    landmarks::landmarks_for(self.dof),
                    self.edge_count(),
                )
            })
        })
    }

    /// The contraction hierarchy of the query search over the usable edges (see
    /// `hierarchy.rs`), made now if there is no decision yet (after any change of the edges
    /// or their usability); `None` when the roadmap does not contract, or when
    /// [`prepare_queries`](Self::prepare_queries) found it would not pay.
    pub(crate) fn hierarchy(&self) -> Option<&hierarchy::Hierarchy> {
        let index = self.search_index();
        let adjacency = self.adjacency();
        index
            .hierarchy
            .get_or_init(|| {
                if self.dof > hierarchy::MAX_DIMENSIONS {
                    return Err(QueryIndexDeclined::TooManyDimensions);
                }
                hierarchy::Hierarchy::build(index, adjacency)
                    .ok_or(QueryIndexDeclined::DoesNotContract)
            })
            .as_ref()
            .ok()
    }

    /// [`hierarchy`](Self::hierarchy), but a new one is kept only if it pays: on
    /// [`hierarchy::TRIAL_QUERIES`] seeded node pairs its searches relax no more arcs than A*
    /// with landmarks does (an arc of the hierarchy costs about as much as an edge of A*;
    /// counts, not times, so the choice is reproducible). Otherwise the landmark table of the
    /// trial is kept for the queries.
    fn hierarchy_if_it_pays(&self) -> Result<&hierarchy::Hierarchy, QueryIndexDeclined> {
        let index = self.search_index();
        let adjacency = self.adjacency();
        let slower = QueryIndexDeclined::NotFaster;
        index
            .hierarchy
            .get_or_init(|| {
                if self.dof > hierarchy::MAX_DIMENSIONS {
                    return Err(QueryIndexDeclined::TooManyDimensions);
                }
                let h = hierarchy::Hierarchy::build(index, adjacency)
                    .ok_or(QueryIndexDeclined::DoesNotContract)?;
                // the current table, or one just for the trial (kept if the hierarchy is not)
                if self.pending.is_some() || index.landmarks.get().is_some() {
                    return if self.hierarchy_pays(&h, self.landmarks()) {
                        Ok(h)
                    } else {
                        Err(slower)
                    };
                }
                let table = Landmarks::compute(
                    index,
                    adjacency,
                    &self.components,
                    landmarks::landmarks_for(self.dof),
                    self.edge_count(),
                );
                if self.hierarchy_pays(&h, &table) {
                    Ok(h)
                } else {
                    let _ = index.landmarks.set(table);
                    Err(slower)
                }
            })
            .as_ref()
            .map_err(|e| *e)
    }

    /// The contraction hierarchy if it was prepared and is still current.
    pub(crate) fn hierarchy_if_ready(&self) -> Option<&hierarchy::Hierarchy> {
        self.search
            .get()
            .and_then(|s| s.hierarchy.get())
            .and_then(|h| h.as_ref().ok())
    }

    /// Prepares the roadmap for many queries: computes a contraction hierarchy of its graph,
    /// which the default [`Heuristic::Auto`] then searches instead of running A* with
    /// landmarks. Queries give the same costs (both searches are exact, to rounding: sums of
    /// the same weights in another order can differ in the last bit, and so can the choice
    /// between routes of equal cost) in a fraction of the
    /// time on roadmaps of 2-D scenes (10^4 nodes: tens of microseconds instead of hundreds on
    /// a maze; figures in `docs/benchmarks.md`), at a one-time cost of about ten times the
    /// roadmap's build. Returns what was made, or why it would not pay (queries then keep
    /// using A* with landmarks): the roadmap has more than three dimensions
    /// ([`QueryIndexDeclined::TooManyDimensions`], decided at once, without contracting), the
    /// graph does not contract well (3-D, or a large `k`: see `hierarchy.rs`), or searches on it
    /// do more work than A* on a fixed sample of node pairs. The decision stands until the edges change. Changing the edges (growing, enhancing, a lazy query
    /// that finds an edge in collision) drops it; call this again afterwards.
    ///
    /// # Examples
    /// ```
    /// use prm_core::*;
    /// let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.05).unwrap();
    /// let checker = |q: &[f64]| (q[0] - 5.0).hypot(q[1] - 5.0) > 2.0;
    /// let local = StraightLine::new(&space, &checker);
    /// let ctx = PlanningContext { space: &space, checker: &checker, local_planner: &local, workspace: None };
    /// let options = RoadmapOptions::default().with_samples(300);
    /// let roadmap = Roadmap::build(&ctx, &options, &Termination::none(), &mut no_progress).unwrap();
    /// // kept where it pays (mazes), declined where A* with landmarks is as fast (this
    /// // open square); queries are answered either way
    /// match roadmap.prepare_queries() {
    ///     Ok(index) => assert!(index.arcs >= roadmap.edge_count()),
    ///     Err(why) => println!("no query index: {why}"),
    /// }
    /// let found = roadmap.query(&ctx, &[1.0, 1.0], &[9.0, 9.0], &QueryOptions::default()).unwrap();
    /// assert!(found.path().is_some());
    /// ```
    ///
    /// # Complexity
    /// About `n` contractions of `deg^2` witness checks; measured: 0.3 s for 10^4 nodes with
    /// `k` = 10 in 2-D (see `docs/benchmarks.md`). `O(1)` when it is current.
    pub fn prepare_queries(&self) -> Result<QueryIndex, QueryIndexDeclined> {
        self.hierarchy_if_it_pays().map(QueryIndex::of)
    }

    /// The contraction hierarchy queries search, if there is a current one: made by
    /// [`prepare_queries`](Self::prepare_queries) or by a query with
    /// [`Heuristic::Hierarchy`], or loaded with the roadmap from a file (and kept there by
    /// its checks).
    pub fn query_index(&self) -> Option<QueryIndex> {
        self.hierarchy_if_ready().map(QueryIndex::of)
    }

    /// The current decision of [`prepare_queries`](Self::prepare_queries), without making
    /// one: `None` when there is none yet (or the edges changed since), else what
    /// `prepare_queries` would return at once. A roadmap file keeps the decision (the
    /// hierarchy, or why there is none), so a loaded roadmap has it when the saved one did,
    /// unless the saved hierarchy failed the checks made on loading (it is then dropped).
    pub fn query_index_decision(&self) -> Option<Result<QueryIndex, QueryIndexDeclined>> {
        let decision = self.search.get()?.hierarchy.get()?;
        Some(decision.as_ref().map(QueryIndex::of).map_err(|e| *e))
    }

    /// The query index decision to save in a roadmap file: the hierarchy by node id, or why
    /// there is none; `None` when no decision is current (nothing is computed here).
    pub(crate) fn stored_query_index(&self) -> Option<io::StoredIndex> {
        let index = self.search.get()?;
        let decision = match index.hierarchy.get()? {
            Ok(h) => Ok(h.to_stored(index, self.adjacency())),
            Err(why) => Err(*why),
        };
        Some(io::StoredIndex {
            nodes: self.node_count(),
            edges: self.edge_count(),
            decision,
        })
    }

    /// Adopts a query index decision read from a roadmap file, if it was made for this many
    /// nodes and edges and (a hierarchy) passes [`Hierarchy::from_stored`]'s checks against
    /// the usable edges; otherwise it is ignored and queries use A* until
    /// [`prepare_queries`](Self::prepare_queries) decides again.
    ///
    /// [`Hierarchy::from_stored`]: hierarchy::Hierarchy::from_stored
    pub(crate) fn install_query_index(&self, stored: &io::StoredIndex) {
        if stored.nodes != self.node_count() || stored.edges != self.edge_count() {
            return;
        }
        let index = self.search_index();
        let decision = match &stored.decision {
            Ok(h) => match hierarchy::Hierarchy::from_stored(h, index, self.adjacency()) {
                Some(h) => Ok(h),
                None => return,
            },
            Err(why) => Err(*why),
        };
        let _ = index.hierarchy.set(decision);
    }

    /// The landmark table if it has been computed (or loaded) and is still current.
    pub fn landmarks_if_ready(&self) -> Option<&Landmarks> {
        if self.pending.is_some() {
            // a loaded table: fitted to the search layout now
            return Some(self.landmarks());
        }
        self.search.get().and_then(|s| s.landmarks.get())
    }

    /// Keeps a loaded landmark table until the first query needs it (so that loading does
    /// not pay for the search layout); ignored unless it was made for this many nodes and
    /// edges. Returns whether it was kept.
    pub(crate) fn install_landmarks(&mut self, table: io::StoredLandmarks) -> bool {
        let fits = table.nodes == self.node_count() && table.edges == self.edge_count();
        if fits {
            self.pending.set(Some(table));
        }
        fits
    }

    /// A pending loaded table fitted to the search index (`None` if there is none or it does
    /// not fit: wrong sizes, unsound values).
    fn fit_pending(&self, index: &SearchIndex) -> Option<Landmarks> {
        let table = self.pending.take()?;
        if table.nodes != self.node_count() || table.edges != self.edge_count() {
            return None;
        }
        let sizes = (table.nodes, table.edges);
        let fitted = match &table.values {
            io::StoredValues::Quantised { step, q } => {
                Landmarks::from_node_major(table.count, sizes, *step, q, index)
            }
            io::StoredValues::F32(d) => {
                Landmarks::from_node_major_f32(table.count, sizes, d, index)
            }
        }?;
        // (the search the file's trial chose: only the speed of the answers depends on it)
        if let Some(choice) = table.bidirectional {
            let _ = fitted.bidirectional.set(choice);
        }
        Some(fitted)
    }

    /// The plain data of the roadmap (nodes, keys, edges with exact weights, options).
    pub fn to_parts(&self) -> RoadmapParts {
        RoadmapParts {
            dof: self.dof,
            options: self.options.clone(),
            key_group: self.key_metric.group(),
            key_len: self.key_len,
            nodes: self.configs.clone(),
            keys: self.keys.clone(),
            edges: self.edges().map(|(a, b, w)| (a.0, b.0, w)).collect(),
            samples_drawn: self.samples_drawn,
            enhance_rounds: self.enhance_rounds,
            edge_states: self.edge_states.clone(),
            node_states: self.node_states.clone(),
            checking: self.checking,
            rejected_edges: self.rejected,
        }
    }

    /// Rebuilds a roadmap from its parts: the nearest-neighbour index and the components are
    /// recomputed, nodes and edges (with their weights and states) are kept exactly.
    ///
    /// # Errors
    /// [`RoadmapPartsError`] when the parts do not fit together (ragged lists, edges out of
    /// range, non-finite values, invalid options, state lists of the wrong length, sizes a
    /// roadmap file cannot store).
    ///
    /// # Complexity
    /// `O(n log n + m)` for `n` nodes and `m` edges (the k-d tree is rebuilt).
    pub fn from_parts(parts: RoadmapParts) -> Result<Self, RoadmapPartsError> {
        parts.options.validate()?;
        let dof = parts.dof;
        if dof == 0 {
            return Err(RoadmapPartsError::ZeroDimension);
        }
        let workspace = parts.options.metric.needs_workspace();
        // (the key length and group of a configuration metric are not stored: `dof` and 1)
        let sizes = [
            ("dimension", dof, true),
            ("key length", parts.key_len, workspace),
            ("key group", parts.key_group, workspace),
        ];
        if let Some(&(what, value, _)) = sizes
            .iter()
            .find(|&&(_, value, stored)| stored && u32::try_from(value).is_err())
        {
            return Err(RoadmapPartsError::SizeTooLarge {
                what,
                value,
                max: u32::MAX as usize,
            });
        }
        if !parts.nodes.len().is_multiple_of(dof) {
            return Err(RoadmapPartsError::RaggedNodes {
                len: parts.nodes.len(),
                dof,
            });
        }
        let n = parts.nodes.len() / dof;
        if n as u64 > MAX_NODES {
            return Err(RoadmapPartsError::TooManyNodes {
                nodes: n as u64,
                max: MAX_NODES,
            });
        }
        let key_len = if workspace { parts.key_len } else { dof };
        let expected = if workspace { n * key_len } else { 0 };
        if parts.keys.len() != expected || (workspace && key_len == 0) {
            return Err(RoadmapPartsError::RaggedKeys {
                len: parts.keys.len(),
                nodes: n,
                key_len,
                expected,
            });
        }
        for (i, q) in parts.nodes.chunks_exact(dof).enumerate() {
            if !q.iter().all(|v| v.is_finite()) {
                return Err(RoadmapPartsError::NonFiniteNode { node: i });
            }
        }
        if workspace {
            for (i, k) in parts.keys.chunks_exact(key_len).enumerate() {
                if !k.iter().all(|v| v.is_finite()) {
                    return Err(RoadmapPartsError::NonFiniteNode { node: i });
                }
            }
        }
        let m = parts.edges.len();
        for (e, &(a, b, w)) in parts.edges.iter().enumerate() {
            if a as usize >= n || b as usize >= n {
                return Err(RoadmapPartsError::EdgeOutOfRange {
                    edge: e,
                    a,
                    b,
                    nodes: n,
                });
            }
            if !(w.is_finite() && w >= 0.0) {
                return Err(RoadmapPartsError::BadEdgeWeight { edge: e, weight: w });
            }
        }
        if !(parts.edge_states.is_empty() || parts.edge_states.len() == m) {
            return Err(RoadmapPartsError::RaggedStates {
                what: "edge",
                len: parts.edge_states.len(),
                expected: m,
            });
        }
        if !(parts.node_states.is_empty() || parts.node_states.len() == n) {
            return Err(RoadmapPartsError::RaggedStates {
                what: "node",
                len: parts.node_states.len(),
                expected: n,
            });
        }
        let edge_states = if parts.edge_states.is_empty() {
            vec![EdgeState::Valid; m]
        } else {
            parts.edge_states
        };
        let node_states = if parts.node_states.is_empty() {
            vec![NodeState::Valid; n]
        } else {
            parts.node_states
        };
        let invalid = |v: u32| node_states.get(v as usize) == Some(&NodeState::Invalid);
        if let Some((edge, node, state)) = parts
            .edges
            .iter()
            .zip(&edge_states)
            .enumerate()
            .filter(|(_, (_, s))| **s != EdgeState::Invalid)
            .find_map(|(i, (&(a, b, _), s))| {
                let state = if *s == EdgeState::Valid {
                    "valid"
                } else {
                    "unchecked"
                };
                [a, b]
                    .into_iter()
                    .find(|&v| invalid(v))
                    .map(|v| (i, v, state))
            })
        {
            return Err(RoadmapPartsError::EdgeAtInvalidNode { edge, node, state });
        }
        let key_metric = KeyMetric::new(parts.options.metric, parts.key_group);
        // three independent rebuilds (in parallel with rayon): the neighbour index, built at
        // once from all keys; whether the weights are the metric lengths of the keys; the
        // components of the edges that are not invalid (ranges and weights were checked above)
        let edges: Vec<Edge> = parts.edges.iter().map(|&(a, b, _)| Edge { a, b }).collect();
        let (index, lengths_exact, components) = {
            let index_keys: &[f64] = if workspace { &parts.keys } else { &parts.nodes };
            let (edges, states) = (&edges, &edge_states);
            let build_index = || NeighborIndex::packed_from_keys(key_metric, key_len, index_keys);
            let keys: &[f64] = index_keys;
            let given = &parts.edges;
            let check_lengths = || {
                search::with_distance(
                    key_metric,
                    key_len,
                    LengthsExact {
                        edges: given,
                        keys,
                        key_len,
                    },
                )
            };
            let build_components = || components_of(n, edges, states);
            #[cfg(feature = "rayon")]
            let (index, (lengths_exact, components)) =
                rayon::join(build_index, || rayon::join(check_lengths, build_components));
            #[cfg(not(feature = "rayon"))]
            let (index, lengths_exact, components) =
                (build_index(), check_lengths(), build_components());
            (index, lengths_exact, components)
        };
        let mut roadmap = Roadmap {
            dof,
            options: parts.options,
            key_metric,
            key_len,
            configs: parts.nodes,
            keys: parts.keys,
            weights: (!lengths_exact).then(|| parts.edges.iter().map(|e| e.2).collect()),
            edges,
            search: OnceLock::new(),
            pending: Pending::default(),
            edgeless_from: n as u32,
            edge_states,
            node_states,
            checking: parts.checking,
            rejected: parts.rejected_edges,
            counts: StateCounts::default(),
            components,
            isolated_invalid: 0,
            index,
            samples_drawn: parts.samples_drawn,
            enhance_rounds: parts.enhance_rounds,
        };
        roadmap.recount();
        roadmap.isolated_invalid = roadmap.count_isolated_invalid();
        Ok(roadmap)
    }

    /// Gives back the spare capacity of the growing vectors and packs the neighbour index
    /// (after a build or enhancement round, so that memory is what the roadmap holds, not
    /// what its vectors reserved).
    pub(crate) fn shrink(&mut self) {
        self.configs.shrink_to_fit();
        self.keys.shrink_to_fit();
        self.edges.shrink_to_fit();
        if let Some(w) = self.weights.as_mut() {
            w.shrink_to_fit();
        }
        self.edge_states.shrink_to_fit();
        self.node_states.shrink_to_fit();
        self.components.shrink();
        // the neighbour index is packed: rebuilt with full buckets where nodes were inserted
        // one by one (which leaves them half to three quarters full: about 10 bytes a 2-D
        // node); a tree built packed, or with a few insertions, is left as it is
        let keys = if self.key_metric.metric().needs_workspace() {
            &self.keys
        } else {
            &self.configs
        };
        self.index.pack(keys);
    }

    /// Recomputes the edge counts by state.
    pub(crate) fn recount(&mut self) {
        let mut c = StateCounts::default();
        for &s in &self.edge_states {
            *c.slot(s) += 1;
        }
        self.counts = c;
    }

    /// Recomputes the components from the edges that are not invalid.
    pub(crate) fn rebuild_components(&mut self) {
        self.components = components_of(self.node_count(), &self.edges, &self.edge_states);
        self.isolated_invalid = self.count_isolated_invalid();
    }

    /// Invalid nodes alone in their set of the components.
    fn count_isolated_invalid(&self) -> usize {
        self.node_states
            .iter()
            .enumerate()
            .filter(|&(i, &s)| s == NodeState::Invalid && self.components.size_of(i as u32) == 1)
            .count()
    }

    /// Connected components as the union-find counts them, invalid nodes (each alone)
    /// included: the number a roadmap file stores.
    pub(crate) fn component_sets(&self) -> usize {
        self.components.count()
    }

    /// Sets the state of edge `e`, keeping the counts (not the components) current.
    pub(crate) fn set_edge_state(&mut self, e: usize, state: EdgeState) {
        let Some(slot) = self.edge_states.get_mut(e) else {
            return;
        };
        let old = std::mem::replace(slot, state);
        *self.counts.slot(old) -= 1;
        *self.counts.slot(state) += 1;
        let (was, is) = (old == EdgeState::Invalid, state == EdgeState::Invalid);
        if let Some(index) = self.search.get_mut() {
            let needs_ids = state == EdgeState::Unchecked
                && index.adjacency.get().is_some_and(|a| a.ids().is_none());
            if was != is || needs_ids {
                index.adjacency.take();
                index.hierarchy.take();
            }
            if was && !is {
                // a freed edge can shorten distances: the landmark bounds may no longer hold
                index.landmarks.take();
            }
        }
        if was && !is {
            self.pending.set(None);
        }
    }

    // ---- internals shared by build, enhance and query ----

    /// The flat key slice (the configurations for the configuration metrics).
    pub(crate) fn keys(&self) -> &[f64] {
        if self.key_metric.metric().needs_workspace() {
            &self.keys
        } else {
            &self.configs
        }
    }

    pub(crate) fn key(&self, id: u32) -> &[f64] {
        key_of(self.keys(), self.key_len, id)
    }

    pub(crate) fn key_len(&self) -> usize {
        self.key_len
    }

    /// The distance evaluator for keys of configurations outside the roadmap.
    pub(crate) fn distance_fn<'a>(&self, ctx: &PlanningContext<'a>) -> Option<Distance<'a>> {
        Distance::new(self.options.metric, ctx.workspace)
    }

    /// Adds a node (not connected) and returns its id.
    pub(crate) fn push_node(&mut self, q: &[f64], distance: &Distance<'_>) -> u32 {
        let id = self.node_count() as u32;
        self.search.take();
        self.configs.extend_from_slice(q);
        if self.key_metric.metric().needs_workspace() {
            let start = self.keys.len();
            self.keys.resize(start + self.key_len, 0.0);
            distance.key(q, &mut self.keys[start..]);
        }
        self.components.push();
        self.node_states.push(NodeState::Valid);
        let keys = if self.key_metric.metric().needs_workspace() {
            &self.keys
        } else {
            &self.configs
        };
        self.index.insert(keys, id);
        id
    }

    /// Adds the valid edge `a`-`b` with its metric length; returns whether it merged
    /// components.
    pub(crate) fn push_edge(&mut self, a: u32, b: u32) -> bool {
        self.push_edge_with(a, b, EdgeState::Valid)
    }

    /// Adds the edge `a`-`b` in `state` with its metric length; returns whether it merged
    /// components (invalid edges never do).
    pub(crate) fn push_edge_with(&mut self, a: u32, b: u32, state: EdgeState) -> bool {
        let w = self.key_metric.distance(self.key(a), self.key(b));
        self.edges.push(Edge { a, b });
        if let Some(ws) = self.weights.as_mut() {
            ws.push(w);
        }
        if let Some(index) = self.search.get_mut() {
            index.adjacency.take();
            index.hierarchy.take();
            if state != EdgeState::Invalid {
                // a new edge can shorten distances: the landmark bounds may no longer hold
                index.landmarks.take();
            }
        }
        self.edgeless_from = self.node_count() as u32;
        self.edge_states.push(state);
        *self.counts.slot(state) += 1;
        state != EdgeState::Invalid && self.components.union(a, b)
    }

    pub(crate) fn node_invalid(&self, id: u32) -> bool {
        self.node_states.get(id as usize) == Some(&NodeState::Invalid)
    }

    pub(crate) fn components_ref(&self) -> &Components {
        &self.components
    }

    pub(crate) fn index(&self) -> &NeighborIndex {
        &self.index
    }

    pub(crate) fn add_samples_drawn(&mut self, n: u64) {
        self.samples_drawn = self.samples_drawn.saturating_add(n);
    }

    pub(crate) fn next_enhance_round(&mut self) -> u64 {
        // (a count read from a file may be anything: it saturates, never wraps)
        self.enhance_rounds = self.enhance_rounds.saturating_add(1);
        self.enhance_rounds - 1
    }

    /// The first usable node outside `space`'s bounds, if any: `(node, coordinate, value)`
    /// (a roadmap made from parts, or loaded without [`io::check_bounds`]). `O(n dof)`.
    pub(crate) fn node_out_of(&self, space: &crate::ConfigSpace) -> Option<(usize, usize, f64)> {
        let dof = self.dof.max(1);
        self.configs
            .chunks_exact(dof)
            .enumerate()
            .find(|&(node, q)| self.node_states[node] != NodeState::Invalid && !space.contains(q))
            .map(|(node, q)| match space.check(q) {
                Err(crate::error::ConfigError::OutOfBounds {
                    coordinate, value, ..
                }) => (node, coordinate, value),
                _ => (node, 0, q[0]),
            })
    }

    /// [`check_context`](Self::check_context) for work that joins nodes by new motions
    /// (growing, enhancing, checking unchecked edges): also no usable node outside the
    /// space's bounds, where a motion to it would leave the space (a node at `1e15` made one
    /// check of `10^16` samples).
    pub(crate) fn check_context_and_nodes<'a>(
        &self,
        ctx: &PlanningContext<'a>,
    ) -> Result<Distance<'a>, BuildRoadmapError> {
        let distance = self.check_context(ctx)?;
        if let Some((node, coordinate, value)) = self.node_out_of(ctx.space) {
            return Err(BuildRoadmapError::NodeOutOfBounds {
                node,
                coordinate,
                value,
            });
        }
        Ok(distance)
    }

    /// Checks that the context fits the roadmap (same dimension; a workspace map of the same key length when needed).
    pub(crate) fn check_context<'a>(
        &self,
        ctx: &PlanningContext<'a>,
    ) -> Result<Distance<'a>, BuildRoadmapError> {
        if ctx.space.dof() != self.dof {
            return Err(BuildRoadmapError::DimensionMismatch {
                roadmap: self.dof,
                space: ctx.space.dof(),
            });
        }
        let distance = self
            .distance_fn(ctx)
            .ok_or(BuildRoadmapError::WorkspaceRequired {
                metric: self.options.metric,
            })?;
        let map = distance.key_len(ctx.space);
        if map != self.key_len {
            return Err(BuildRoadmapError::WorkspaceMismatch {
                roadmap: self.key_len,
                map,
            });
        }
        Ok(distance)
    }
}

/// A loaded landmark table waiting for the first query, behind a lock so that the query (on
/// `&Roadmap`) can take it.
#[derive(Default)]
struct Pending(std::sync::Mutex<Option<io::StoredLandmarks>>);

impl Pending {
    fn set(&mut self, table: Option<io::StoredLandmarks>) {
        if let Ok(slot) = self.0.get_mut() {
            *slot = table;
        }
    }

    fn take(&self) -> Option<io::StoredLandmarks> {
        self.0.lock().ok().and_then(|mut slot| slot.take())
    }

    fn is_some(&self) -> bool {
        self.0.lock().is_ok_and(|slot| slot.is_some())
    }

    fn memory_bytes(&self) -> usize {
        self.0
            .lock()
            .ok()
            .and_then(|slot| slot.as_ref().map(io::StoredLandmarks::memory_bytes))
            .unwrap_or(0)
    }
}

impl Clone for Pending {
    fn clone(&self) -> Self {
        Pending(std::sync::Mutex::new(
            self.0.lock().ok().and_then(|slot| slot.clone()),
        ))
    }
}

impl std::fmt::Debug for Pending {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.is_some() {
            "Pending(table)"
        } else {
            "Pending(none)"
        })
    }
}

/// Whether every edge weight is bit for bit the distance of its ends' keys (a job for
/// [`search::with_distance`], so that the check runs the unrolled distances).
struct LengthsExact<'a> {
    edges: &'a [(u32, u32, f64)],
    keys: &'a [f64],
    key_len: usize,
}

impl search::WithDistance for LengthsExact<'_> {
    type Output = bool;

    fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy + Sync>(self, distance: D) -> bool {
        let key = |v: u32| key_of(self.keys, self.key_len, v);
        let exact =
            |&(a, b, w): &(u32, u32, f64)| distance(key(a), key(b)).to_bits() == w.to_bits();
        #[cfg(feature = "rayon")]
        {
            use rayon::prelude::*;
            self.edges.par_iter().with_min_len(4096).all(exact)
        }
        #[cfg(not(feature = "rayon"))]
        {
            self.edges.iter().all(exact)
        }
    }
}

/// The components of `n` nodes joined by the `edges` that are not invalid.
pub(crate) fn components_of(n: usize, edges: &[Edge], states: &[EdgeState]) -> Components {
    let mut c = Components::new(n);
    for (i, e) in edges.iter().enumerate() {
        if states.get(i) != Some(&EdgeState::Invalid) {
            c.union(e.a, e.b);
        }
    }
    c
}

/// Roadmaps for the unit tests of the roadmap's modules.
#[cfg(test)]
pub(crate) mod test_roadmaps {
    use crate::{
        ConfigSpace, PlanningContext, RejectedEdges, Roadmap, RoadmapOptions, StraightLine,
        Termination, no_progress,
    };

    /// Whether `q` is free of a wall at `4.5 < x < 5.5` with a gap at `4 < y < 6`.
    pub(crate) fn wall_free(q: &[f64]) -> bool {
        !(q[0] > 4.5 && q[0] < 5.5 && !(q[1] > 4.0 && q[1] < 6.0))
    }

    /// A roadmap built with `opts` in `[0, 10]²` (resolution 0.05) where `free` holds.
    pub(crate) fn square<F>(free: F, opts: &RoadmapOptions) -> Roadmap
    where
        F: Fn(&[f64]) -> bool + Send + Sync,
    {
        square_with(free, opts, RejectedEdges::Discard)
    }

    /// [`square`], keeping or discarding the rejected candidate edges.
    pub(crate) fn square_with<F>(free: F, opts: &RoadmapOptions, rejected: RejectedEdges) -> Roadmap
    where
        F: Fn(&[f64]) -> bool + Send + Sync,
    {
        let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.05).unwrap();
        let local = StraightLine::new(&space, &free);
        let ctx = PlanningContext {
            space: &space,
            checker: &free,
            local_planner: &local,
            workspace: None,
        };
        Roadmap::build_with(&ctx, opts, rejected, &Termination::none(), &mut no_progress).unwrap()
    }

    /// `samples` nodes with `k` neighbours in `[0, 10]²` around the wall of [`wall_free`],
    /// seed 0.
    pub(crate) fn wall(samples: usize, k: usize) -> Roadmap {
        square(
            wall_free,
            &RoadmapOptions::default().with_samples(samples).with_k(k),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `degrees` (from the edge list) agrees with `degree` (from the search adjacency) on a
    /// roadmap that keeps its rejected edges as invalid ones, which neither counts.
    #[test]
    fn degrees_count_what_the_search_adjacency_holds() {
        let opts = RoadmapOptions::default().with_samples(400).with_k(8);
        let r = test_roadmaps::square_with(test_roadmaps::wall_free, &opts, RejectedEdges::Keep);
        assert!(r.edge_states().contains(&EdgeState::Invalid));
        let degrees = r.degrees();
        assert_eq!(degrees.len(), r.node_count());
        for (i, &d) in degrees.iter().enumerate() {
            assert_eq!(d as usize, r.degree(NodeId(i as u32)), "node {i}");
        }
        assert!(degrees.iter().any(|&d| d > 0));
        // a self-loop counts once, as in the adjacency
        let mut parts = r.to_parts();
        parts.edges.push((3, 3, 0.0));
        parts.edge_states.push(EdgeState::Valid);
        let looped = Roadmap::from_parts(parts).unwrap();
        assert_eq!(looped.degrees()[3], degrees[3] + 1);
        assert_eq!(looped.degree(NodeId(3)), degrees[3] as usize + 1);
    }
}
