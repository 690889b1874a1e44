//! A contraction hierarchy over the usable edges, for exact query searches that explore a few
//! hundred nodes where A* with landmarks explores thousands (Geisberger, Sanders, Schultes and
//! Delling, "Contraction hierarchies: faster and simpler hierarchical routing in road
//! networks", WEA 2008).
//!
//! # Idea
//! Nodes are removed ("contracted") one at a time, least important first. Removing `v` adds a
//! *shortcut* `u`-`w` (weight `d(u, v) + d(v, w)`, remembering `v`) for every pair of its
//! remaining neighbours whose shortest connection passes through `v`, so the distances among
//! the remaining nodes do not change. Every shortest path then climbs to a highest node and
//! descends: a query runs Dijkstra's algorithm from both ends over *upward* arcs only (to nodes
//! contracted later) and meets at that highest node. The arcs of a found route are unpacked
//! into the original edges by following the shortcuts' middle nodes.
//!
//! # Construction
//! - Order: the node with the smallest `shortcuts added - arcs removed + neighbours already
//!   contracted` goes next (Geisberger et al.'s edge difference and deleted neighbours), kept
//!   in a heap with lazy updates (a popped node's priority is recomputed and it is put back
//!   if it is no longer the smallest); ties by node id. Contraction runs on search ids (a
//!   node's neighbours lie near it in memory: `prm bench --query-index` 2-6 % faster than on
//!   node ids on the 2-D scenes), but lists arcs and breaks every tie by node id, so the hierarchy depends only on the graph and its
//!   weights (not on the search numbering).
//! - Witness searches: a shortcut `u`-`w` is skipped when a bounded Dijkstra search from `u`
//!   that avoids `v` finds a path no longer than the one through `v`. The search settles at
//!   most [`WITNESS_SETTLED`] nodes; when it gives up, the shortcut is added, which is never
//!   wrong (a shortcut is a real path), only larger.
//! - Core: the last nodes to contract are the separators of the roadmap's big regions, and
//!   their remaining graph is nearly complete. Contraction stops when the node whose turn it
//!   is (its priority brought up to date) has more than [`MAX_DEGREE`] neighbours; the nodes
//!   left form a core that ranks above every contracted node, whose arcs are kept in both
//!   directions, and queries run plain bidirectional Dijkstra inside it (any shortest route
//!   still climbs, crosses the core and descends, so the search stays exact).
//! - Declined: in more than two dimensions the graph being contracted densifies everywhere
//!   (separators of a `d`-dimensional roadmap have about `n^(1 - 1/d)` nodes). The
//!   contraction gives up when the shortcuts pass [`SHORTCUT_BUDGET`] times the edges or the
//!   core would be large ([`CORE_SHARE`]), and the query search keeps using landmarks. Above
//!   [`MAX_DIMENSIONS`] no contraction is tried at all: in 4-D and 7-D it never stayed in the
//!   budget, and giving up took up to 2.8 s (arm7, 10^4 nodes).
//!
//! # Query
//! Both searches run alternately; one stops when the smallest key in its heap is at least the
//! best meeting cost found so far. Stall-on-demand: a node reached more cheaply through a
//! higher neighbour is not expanded (its distance cannot be a shortest one). The route's cost
//! is summed again along the original edges from the start, in the same order as A*'s, so a
//! route found by both searches has the same cost bit for bit.
//!
//! # Memory
//! Only the shortcuts are stored (other end, weight, middle node: 16 bytes each, by the lower
//! end, both ends in the core), with the levels and a range per node (8 bytes a node). The
//! arcs that are original edges are the search adjacency's half-edges that go up a level (or
//! stay in the core): a query reads them there, one level per half-edge, and computes their
//! weights as A* does (the metric distance of the keys, or the stored weight). Relaxing the
//! upward edges that contraction replaced by a lighter shortcut, or parallel edges heavier
//! than the lightest, changes no distance, as they are real paths no shorter than an arc
//! between the same nodes. On the 2-D scenes' 10^4-node roadmaps this is 81-114 bytes a node
//! instead of 179-196 (16 bytes for every arc), for 15-25 % more time per query (it reads a
//! level per half-edge and computes the edges' weights; figures in `docs/benchmarks.md`).
//! The roadmap file keeps every arc, edges included, as before: [`Hierarchy::to_stored`]
//! lists the edges again.
//!
//! # Why not a crate
//! `fast_paths`, the maintained Rust implementation, takes integer weights (a metric length
//! rounded to an integer cannot give the cost Dijkstra's algorithm computes on the `f64`
//! weights, nor the same choice between nearly equal routes) and stores directed arcs in both
//! directions with their unpacking references (about 40 bytes per arc and direction, against
//! 16 bytes per shortcut and none per edge here, which the roadmap's memory budget needs).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::landmarks::Entry;
use super::search::{Adjacency, SearchIndex, WithDistance, with_distance};

/// Marks an arc that is an original edge (no middle node).
const EDGE: u32 = u32::MAX;

/// Nodes a witness search settles before it gives up (and the shortcut is added), when a
/// node is contracted.
pub(crate) const WITNESS_SETTLED: usize = 64;

/// Contraction stops when the next node has more neighbours than this (each contraction
/// checks `deg^2` pairs, each estimate `deg^3`): the nodes left are the core. No hierarchy is
/// made when a node has more from the start (roadmaps with a large `k`).
pub(crate) const MAX_DEGREE: usize = 96;

/// No hierarchy is made when the core would hold more than a `1 / CORE_SHARE` of the nodes
/// (and more than [`MIN_CORE`]).
pub(crate) const CORE_SHARE: usize = 8;

/// A core this small is always accepted.
pub(crate) const MIN_CORE: usize = 256;

/// No hierarchy is made when the shortcuts exceed this many times the usable edges: the
/// graph does not contract well, as in more than two dimensions, where separators are large
/// (3-D scene, 10^4 nodes: 3.6 times the edges and 3.2 s, against 1.0 times and 0.36 s in
/// 2-D); the query search then uses landmarks.
pub(crate) const SHORTCUT_BUDGET: usize = 2;

/// Roadmaps of more dimensions than this (coordinates per node) get no hierarchy, and none is
/// tried: in 4-D and 7-D (arm4-discs, arm7; 10^3 to 10^4 nodes) the contraction always
/// passed [`SHORTCUT_BUDGET`], after 0.1-2.8 s. A 3-D roadmap is still tried: it can contract
/// at a few thousand nodes (window3d at 10^3, declined by the trial only), and 2-D ones are
/// where the hierarchy pays (`docs/benchmarks.md`, "The query index").
pub(crate) const MAX_DIMENSIONS: usize = 3;

/// Node pairs searched both ways to decide whether a hierarchy pays (see
/// [`Roadmap::prepare_queries`](super::Roadmap::prepare_queries)).
pub(crate) const TRIAL_QUERIES: usize = 32;

/// The hierarchy (see the [module docs](self)), by search id: its shortcuts, those of `s` to
/// nodes contracted after it (to all its neighbours, for a node of the core). Its arcs that
/// are original edges are not stored: a query reads them from the search adjacency, keeping
/// those that go up ([`up`](Self::up)), with the weight the adjacency gives them (see the
/// module docs, "Memory").
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Hierarchy {
    /// The shortcuts (no [`EDGE`] in `via`).
    table: ArcTable,
    /// The contraction order: every arc of a contracted node goes to a higher level, every
    /// shortcut's middle node is below both its ends; the core's nodes are the top `core`
    /// levels (in node-id order).
    level: Vec<u32>,
    shortcuts: usize,
    /// Nodes left uncontracted.
    core: usize,
    /// The first level of the core (`n - core`).
    core_from: u32,
    /// Arcs searched by queries, original edges (one per pair of nodes) included.
    arcs: usize,
}

/// Arcs by search id: `to[start[s]..start[s + 1]]` are those of `s`, sorted by search id, with
/// their weights and middle nodes ([`EDGE`] for an original edge). With every arc, original
/// edges included, it is the form the contraction makes, the roadmap file stores and the
/// checks of a stored one read; a [`Hierarchy`] keeps the shortcuts only.
#[derive(Clone, Debug, PartialEq)]
struct ArcTable {
    start: Vec<u32>,
    to: Vec<u32>,
    weight: Vec<f64>,
    via: Vec<u32>,
}

impl ArcTable {
    /// The arcs of search id `s`.
    #[inline]
    fn range(&self, s: u32) -> std::ops::Range<usize> {
        self.start[s as usize] as usize..self.start[s as usize + 1] as usize
    }

    /// The slot of the arc of `from` to `to`.
    fn arc(&self, from: u32, to: u32) -> Option<usize> {
        let r = self.range(from);
        let base = r.start;
        self.to[r].binary_search(&to).ok().map(|i| base + i)
    }

    /// The arcs for which `keep(middle node)` holds, in the same order.
    fn filtered(&self, keep: impl Fn(u32) -> bool) -> Self {
        let n = self.start.len().saturating_sub(1);
        let kept = self.via.iter().filter(|&&m| keep(m)).count();
        let mut t = ArcTable {
            start: Vec::with_capacity(n + 1),
            to: Vec::with_capacity(kept),
            weight: Vec::with_capacity(kept),
            via: Vec::with_capacity(kept),
        };
        t.start.push(0);
        for s in 0..n as u32 {
            for slot in self.range(s).filter(|&slot| keep(self.via[slot])) {
                t.to.push(self.to[slot]);
                t.weight.push(self.weight[slot]);
                t.via.push(self.via[slot]);
            }
            t.start.push(t.to.len() as u32);
        }
        t
    }

    /// Heap memory in bytes.
    fn memory_bytes(&self) -> usize {
        let u = std::mem::size_of::<u32>();
        (self.start.capacity() + self.to.capacity() + self.via.capacity()) * u
            + self.weight.capacity() * std::mem::size_of::<f64>()
    }
}

/// A hierarchy by node id, as the roadmap file stores it (see [`Hierarchy::to_stored`]).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct StoredHierarchy {
    /// The contraction level of each node.
    pub(crate) level: Vec<u32>,
    /// `start[v]..start[v + 1]` is the range of node `v`'s arcs.
    pub(crate) start: Vec<u32>,
    /// The other end of each arc.
    pub(crate) to: Vec<u32>,
    /// The middle node of each arc, `u32::MAX` for an original edge.
    pub(crate) via: Vec<u32>,
    /// The weight of each arc.
    pub(crate) weight: Vec<f64>,
    /// Shortcuts added by the contraction.
    pub(crate) shortcuts: usize,
    /// Nodes left uncontracted.
    pub(crate) core: usize,
}

/// What [`Roadmap::prepare_queries`](super::Roadmap::prepare_queries) made: the size of the
/// roadmap's contraction hierarchy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct QueryIndex {
    /// Shortcuts added to the edges.
    pub shortcuts: usize,
    /// Arcs searched by queries: every usable edge and shortcut once, those of the core twice.
    pub arcs: usize,
    /// Nodes left uncontracted at the top of the hierarchy (searched with plain Dijkstra).
    pub core: usize,
    /// Heap memory in bytes (included in [`Roadmap::memory_bytes`](super::Roadmap::memory_bytes)).
    pub memory_bytes: usize,
}

impl QueryIndex {
    pub(crate) fn of(h: &Hierarchy) -> Self {
        Self {
            shortcuts: h.shortcuts,
            arcs: h.arcs,
            core: h.core,
            memory_bytes: h.memory_bytes(),
        }
    }
}

/// Why [`Roadmap::prepare_queries`](super::Roadmap::prepare_queries) made no query index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum QueryIndexDeclined {
    /// The graph does not contract well: too many shortcuts or too dense (as in more than two
    /// dimensions, or with a large `k`).
    #[error(
        "the roadmap does not contract well: too many shortcuts or neighbours, as in more than two dimensions or with a large k"
    )]
    DoesNotContract,
    /// It contracts, but on the trial pairs its searches did more work than A* with
    /// landmarks.
    #[error("A* with landmarks does less work on this roadmap (a trial on fixed node pairs)")]
    NotFaster,
    /// The roadmap has more than three dimensions (coordinates per node), where its graph does not
    /// contract (measured in 4-D and 7-D at every size tried): no contraction is tried, which
    /// would spend about the roadmap's build time ten times over before giving up.
    #[error(
        "the roadmap has more than three dimensions, where its graph does not contract (its separators are large), so no contraction was tried"
    )]
    TooManyDimensions,
}

/// A neighbour in the graph being contracted: `(other end, weight, middle node)`.
type Arc = (u32, f64, u32);

impl Hierarchy {
    /// Contracts the usable edges of `adjacency` (weights as the search uses them); `None`
    /// when the graph is too dense for a hierarchy to pay (see [`SHORTCUT_BUDGET`] and
    /// [`MAX_DEGREE`]).
    ///
    /// # Complexity
    /// `n` contractions of `deg^2` witness checks each (most answered by two arcs, the rest by
    /// a bounded search), and a few estimates per node of `deg^3`; `O(n + m)` memory plus
    /// the shortcuts.
    pub(crate) fn build(index: &SearchIndex, adjacency: &Adjacency) -> Option<Self> {
        Self::build_limited(index, adjacency, Limits::DEFAULT)
    }

    /// [`build`](Self::build) with other limits (tests use small ones to make a core).
    fn build_limited(index: &SearchIndex, adjacency: &Adjacency, limits: Limits) -> Option<Self> {
        let job = Build {
            index,
            adjacency,
            limits,
        };
        with_distance(index.metric(), index.key_len(), job)
    }

    /// [`build`](Self::build) with the metric's distance (unrolled, see [`with_distance`]).
    fn build_with<D: Fn(&[f64], &[f64]) -> f64 + Copy>(
        index: &SearchIndex,
        adjacency: &Adjacency,
        limits: Limits,
        distance: D,
    ) -> Option<Self> {
        let n = index.len();
        // contraction runs on search ids (neighbours lie near each other in memory), but
        // every choice and tie below is made by node id, so that the hierarchy depends only
        // on the graph and its weights, not on the search numbering (which depends on how
        // the roadmap was grown): arcs are listed in node-id order, the heap and the witness
        // searches break ties by node id, and the core is levelled in node-id order
        let node = |s: u32| index.node(s);
        // the metric distance bounds graph distances from below when every weight is at
        // least its edge's metric length (shortcuts are sums of them): witness searches
        // then skip nodes that cannot reach a target in time
        let metric = adjacency.metric_bounds();
        let lower = move |x: u32, t: u32| {
            if metric {
                distance(index.key(x), index.key(t))
            } else {
                0.0
            }
        };
        let mut graph: Vec<Vec<Arc>> = (0..n as u32)
            .map(|u| {
                let mut arcs: Vec<Arc> = adjacency
                    .range(u)
                    .filter(|&slot| adjacency.to()[slot] != u)
                    .map(|slot| (adjacency.to()[slot], adjacency.weight(index, slot, u), EDGE))
                    .collect();
                // parallel edges: the lightest one stands for all
                arcs.sort_by(|a, b| node(a.0).cmp(&node(b.0)).then(a.1.total_cmp(&b.1)));
                arcs.dedup_by_key(|a| a.0);
                arcs
            })
            .collect();
        if graph.iter().any(|a| a.len() > limits.max_degree) {
            return None;
        }
        let edges: usize = graph.iter().map(Vec::len).sum::<usize>() / 2;
        let budget = edges.saturating_mul(limits.shortcut_budget).max(n);
        let mut up: Vec<Vec<Arc>> = vec![Vec::new(); n];
        let mut deleted = vec![0u32; n];
        let mut witness = Witness::new(index.order());
        let mut found: Vec<(u32, u32, f64)> = Vec::new();
        let mut pairs: Vec<(u32, f64)> = Vec::new();
        // (priority, node id, search id): node ids are unique, so the search id never decides
        let mut heap: BinaryHeap<Reverse<(i64, u32, u32)>> = (0..n as u32)
            .map(|s| Reverse((estimate(&graph, &deleted, s, &mut witness), node(s), s)))
            .collect();
        let mut shortcuts = 0usize;
        let mut contracted = vec![false; n];
        let mut level = vec![0u32; n];
        let mut next_level = 0u32;
        let mut core = 0usize;
        let core_limit = (n / limits.core_share.max(1)).max(limits.min_core);
        while let Some(Reverse((_, v, s))) = heap.pop() {
            let si = s as usize;
            let p = estimate(&graph, &deleted, s, &mut witness);
            if heap.peek().is_some_and(|Reverse(top)| (p, v, s) > *top) {
                heap.push(Reverse((p, v, s)));
                continue;
            }
            if graph[si].len() > limits.max_degree {
                // the node whose turn it is has too many neighbours to contract: the graph
                // left is dense, and it is the core (see the module docs)
                core = heap.len() + 1;
                if core > core_limit {
                    return None;
                }
                break;
            }
            shortcuts_of(&graph, s, &mut witness, &lower, &mut pairs, &mut found);
            let mine = std::mem::take(&mut graph[si]);
            for &(u, _, _) in &mine {
                let ui = u as usize;
                graph[ui].retain(|a| a.0 != s);
                deleted[ui] += 1;
            }
            for &(a, b, w) in &found {
                if add_arc(&mut graph[a as usize], b, w, s) {
                    shortcuts += 1;
                }
                add_arc(&mut graph[b as usize], a, w, s);
            }
            if shortcuts > budget {
                return None;
            }
            up[si] = mine;
            contracted[si] = true;
            level[si] = next_level;
            next_level += 1;
        }
        // the core keeps its arcs (to other core nodes only) both ways, levelled in node-id
        // order
        for v in 0..n as u32 {
            let s = index.rank(v) as usize;
            if !contracted[s] {
                up[s] = std::mem::take(&mut graph[s]);
                level[s] = next_level;
                next_level += 1;
            }
        }
        let total: usize = up.iter().map(Vec::len).sum();
        u32::try_from(total).ok()?;
        let (start, to, weight, via) =
            renumbered(n, total, |s| up[s as usize].iter().copied(), |s| s);
        let full = ArcTable {
            start,
            to,
            weight,
            via,
        };
        Some(Self::from_full(level, full, shortcuts, core))
    }

    /// The hierarchy of `full` (levels by search id): its shortcuts, the original edges left to
    /// the adjacency.
    fn from_full(level: Vec<u32>, full: ArcTable, shortcuts: usize, core: usize) -> Self {
        let n = level.len();
        Hierarchy {
            table: full.filtered(|m| m != EDGE),
            level,
            shortcuts,
            core,
            core_from: (n - core.min(n)) as u32,
            arcs: full.to.len(),
        }
    }

    /// Whether the arc of `v` to its neighbour `t` goes up the hierarchy: to a higher level,
    /// or within the core (whose arcs are kept both ways).
    #[inline]
    fn up(&self, v: u32, t: u32) -> bool {
        let (lv, lt) = (self.level[v as usize], self.level[t as usize]);
        lt > lv || (lv >= self.core_from && lt >= self.core_from && t != v)
    }

    /// Heap memory in bytes.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.table.memory_bytes() + self.level.capacity() * std::mem::size_of::<u32>()
    }

    /// Every arc of search id `s`, original edges included, as `(other end, weight, middle
    /// node or EDGE)` by search id: its shortcuts, and its upward usable edges to nodes
    /// without a shortcut from it, the lightest of parallel ones (as contraction keeps them).
    fn full_arcs(&self, index: &SearchIndex, adjacency: &Adjacency, s: u32) -> Vec<Arc> {
        let mut edges: Vec<(u32, f64)> = adjacency
            .range(s)
            .filter(|&x| self.up(s, adjacency.to()[x]))
            .map(|x| (adjacency.to()[x], adjacency.weight(index, x, s)))
            .collect();
        edges.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        edges.dedup_by_key(|e| e.0);
        let t = &self.table;
        let mut arcs: Vec<Arc> = t
            .range(s)
            .map(|slot| (t.to[slot], t.weight[slot], t.via[slot]))
            .collect();
        arcs.extend(
            edges
                .into_iter()
                .filter(|&(t, _)| self.table.arc(s, t).is_none())
                .map(|(t, w)| (t, w, EDGE)),
        );
        arcs
    }

    /// The hierarchy by node id, for the roadmap file (arcs of each node sorted by node id,
    /// original edges included).
    pub(crate) fn to_stored(&self, index: &SearchIndex, adjacency: &Adjacency) -> StoredHierarchy {
        let n = self.level.len();
        let (start, to, weight, via) = renumbered(
            n,
            self.arcs,
            |v| self.full_arcs(index, adjacency, index.rank(v)).into_iter(),
            |s| index.node(s),
        );
        let mut level = vec![0; n];
        for (s, &l) in self.level.iter().enumerate() {
            level[index.node(s as u32) as usize] = l;
        }
        StoredHierarchy {
            level,
            start,
            to,
            via,
            weight,
            shortcuts: self.shortcuts,
            core: self.core,
        }
    }

    /// The hierarchy of a roadmap file, by search id, if it is sound for this roadmap's
    /// usable edges (`None` otherwise, and it is not used): sizes agree; the levels are a
    /// permutation; every arc of a contracted node goes up a level, every arc of a core node
    /// stays in the core; every original edge is a usable edge of the same weight, the
    /// lightest of parallel ones; every shortcut's middle node is a contracted node below both
    /// ends, with arcs to both whose weights sum to the shortcut's; and every usable edge is an
    /// arc of its lower end (of both ends in the core) no heavier than the edge, as contraction
    /// leaves it.
    ///
    /// Then a query ends, every route is made of usable edges, and unpacking an arc ends
    /// (each step goes down a level; a route longer than any shortest one, which only a
    /// doctored file can give, is given up for A*, see [`route`](Self::route)). A hierarchy
    /// written by this code for other edge states (a file changed after saving) passes only
    /// if no usable edge is missing from it, and then still gives the shortest routes: its
    /// arcs are paths of the current edges, and every current edge is no shorter than an
    /// arc. (Checksums already exclude accidental damage; these checks exclude a file that
    /// would make the queries loop, fail or leave the roadmap's edges.) The original edges of
    /// the file are then dropped: queries read them from the adjacency, where they are the
    /// same (every edge the file lists is a usable edge, and the usable edges it does not
    /// list are heavier than a shortcut between the same nodes, so relaxing them changes no
    /// distance).
    ///
    /// # Complexity
    /// `O(n + m log d + a log d)` for `m` usable edges, `a` arcs and `d` the largest degree,
    /// in parallel with `rayon`.
    pub(crate) fn from_stored(
        stored: &StoredHierarchy,
        index: &SearchIndex,
        adjacency: &Adjacency,
    ) -> Option<Self> {
        let n = index.len();
        let arcs = stored.to.len();
        if stored.level.len() != n
            || stored.start.len() != n + 1
            || stored.via.len() != arcs
            || stored.weight.len() != arcs
            || stored.start.first() != Some(&0)
            || stored.start.last().map(|&e| e as usize) != Some(arcs)
            || stored.start.windows(2).any(|w| w[0] > w[1])
            || stored.core > n
            || stored.shortcuts > arcs
        {
            return None;
        }
        let mut seen = vec![false; n];
        for &l in &stored.level {
            let slot = seen.get_mut(l as usize)?;
            if *slot {
                return None;
            }
            *slot = true;
        }
        // in range, so that renumbering is safe; the rest is checked by search id, where the
        // ends and the middle node of an arc lie near each other in memory
        if stored.to.iter().any(|&t| t as usize >= n)
            || stored.via.iter().any(|&m| m != EDGE && m as usize >= n)
        {
            return None;
        }
        let arcs_of = |v: u32| {
            let r = stored.start[v as usize] as usize..stored.start[v as usize + 1] as usize;
            stored.to[r.clone()]
                .iter()
                .zip(&stored.via[r.clone()])
                .zip(&stored.weight[r])
                .map(|((&t, &m), &w)| (t, w, m))
        };
        let (level, full) = by_search_id(index, &stored.level, arcs, arcs_of);
        full.sound(&level, stored.core, index, adjacency)
            .then(|| Self::from_full(level, full, stored.shortcuts, stored.core))
    }

    /// A shortest route from search id `a` to `b` on the roadmap whose search layout is
    /// `index` and `adjacency` (those the hierarchy was made or checked with): the search
    /// ids passed (both ends included) and the weight of the edge into each (0 for `a`), or
    /// `None` when `b` cannot be reached.
    pub(crate) fn route(
        &self,
        index: &SearchIndex,
        adjacency: &Adjacency,
        (a, b): (u32, u32),
        s: &mut Scratch,
    ) -> Option<Vec<(u32, f64)>> {
        let job = Route {
            h: self,
            index,
            adjacency,
            ends: (a, b),
            scratch: s,
        };
        with_distance(index.metric(), index.key_len(), job)
    }

    /// [`route`](Self::route) with the metric's distance (unrolled, see [`with_distance`]).
    fn route_with<D: Fn(&[f64], &[f64]) -> f64 + Copy>(
        &self,
        index: &SearchIndex,
        adjacency: &Adjacency,
        (a, b): (u32, u32),
        s: &mut Scratch,
        distance: D,
    ) -> Option<Vec<(u32, f64)>> {
        let n = self.table.start.len().saturating_sub(1);
        if a as usize >= n || b as usize >= n {
            return None;
        }
        if a == b {
            return Some(vec![(a, 0.0)]);
        }
        s.reset(n);
        let mut best = f64::INFINITY;
        let mut meet = u32::MAX;
        for (side, end) in [(0, a), (1, b)] {
            s.side[side].reach(end, 0.0, u32::MAX, EDGE);
            s.side[side].open.push(Reverse(Entry::new(0.0, 0, end)));
        }
        let mut turn = 0usize;
        let mut s_relaxed = 0u64;
        loop {
            let live = |x: &Side| x.open.peek().is_some_and(|Reverse(k)| k.cost() < best);
            let (l0, l1) = (live(&s.side[0]), live(&s.side[1]));
            if !l0 && !l1 {
                break;
            }
            if !(if turn == 0 { l0 } else { l1 }) {
                turn = 1 - turn;
            }
            let (this, other) = if turn == 0 {
                let (x, y) = s.side.split_at_mut(1);
                (&mut x[0], &y[0])
            } else {
                let (x, y) = s.side.split_at_mut(1);
                (&mut y[0], &x[0])
            };
            turn = 1 - turn;
            let Some(Reverse(top)) = this.open.pop() else {
                continue;
            };
            let (d, v) = (top.cost(), top.id());
            let vi = v as usize;
            if d > this.at[vi].dist {
                continue;
            }
            if other.seen(vi) {
                let total = d + other.at[vi].dist;
                if total < best || (total == best && v < meet) {
                    best = total;
                    meet = v;
                }
            }
            let range = self.table.range(v);
            // stall-on-demand: reached more cheaply through a higher neighbour (through a
            // shortcut, then through an edge, whose weights are computed only then)
            let this_ref = &*this;
            let cheaper = |w: u32, weight: f64| {
                this_ref.seen(w as usize) && this_ref.at[w as usize].dist + weight < d
            };
            if range
                .clone()
                .any(|slot| cheaper(self.table.to[slot], self.table.weight[slot]))
            {
                continue;
            }
            let ups = &mut s.ups;
            self.up_edges(index, adjacency, v, distance, ups);
            if ups.iter().any(|&(t, w)| cheaper(t, w)) {
                continue;
            }
            // (the shortcuts first, then the upward edges: ties keep the first arc relaxed)
            s_relaxed += (range.len() + ups.len()) as u64;
            for slot in range {
                this.relax(
                    self.table.to[slot],
                    d + self.table.weight[slot],
                    v,
                    slot as u32,
                );
            }
            for &(t, w) in ups.iter() {
                this.relax(t, d + w, v, EDGE);
            }
        }
        s.relaxed = s_relaxed;
        if meet == u32::MAX {
            return None;
        }
        // arcs from a up to meet, then from meet down to b
        let mut climb = Vec::new();
        let mut x = meet;
        while x != a {
            let at = s.side[0].at[x as usize];
            climb.push((at.parent, x, at.slot));
            x = at.parent;
        }
        climb.reverse();
        let mut x = meet;
        while x != b {
            let at = s.side[1].at[x as usize];
            climb.push((x, at.parent, at.slot));
            x = at.parent;
        }
        let mut out = vec![(a, 0.0)];
        // a shortest route is simple (at most n nodes, with slack for ties); a longer one
        // can only come from a doctored file (shortcuts that double at every level), and is
        // given up rather than unpacked to the end (the caller then runs A*)
        let limit = 4 * n + 16;
        let unpack = Unpack {
            h: self,
            index,
            adjacency,
            distance,
            limit,
        };
        for (from, to, slot) in climb {
            if !unpack.arc(from, to, slot, &mut out) {
                return None;
            }
        }
        Some(out)
    }

    /// The upward usable edges of `v` with their weights, in adjacency order, into `out`
    /// (one pass over the half-edges, a level each, a distance for those that go up).
    #[inline]
    fn up_edges<D: Fn(&[f64], &[f64]) -> f64>(
        &self,
        index: &SearchIndex,
        adjacency: &Adjacency,
        v: u32,
        distance: D,
        out: &mut Vec<(u32, f64)>,
    ) {
        out.clear();
        let r = adjacency.range(v);
        // `up(v, t)` with `v`'s level read once: calling `up` costs 3-4 % more instructions
        // per search (callgrind, the 2-D scenes' saved roadmaps)
        let lv = self.level[v as usize];
        let in_core = lv >= self.core_from;
        let up = |t: u32| {
            let lt = self.level[t as usize];
            lt > lv || (in_core && lt >= self.core_from && t != v)
        };
        let to = &adjacency.to()[r.clone()];
        match adjacency.stored_weights() {
            Some(w) => out.extend(
                to.iter()
                    .zip(&w[r])
                    .filter(|p| up(*p.0))
                    .map(|(&t, &w)| (t, w)),
            ),
            None => {
                let kv = index.key(v);
                out.extend(
                    to.iter()
                        .filter(|&&t| up(t))
                        .map(|&t| (t, distance(kv, index.key(t)))),
                );
            }
        }
    }
}

/// Unpacking the arcs of a route into original edges (see [`Hierarchy::route_with`]).
struct Unpack<'a, D> {
    h: &'a Hierarchy,
    index: &'a SearchIndex,
    adjacency: &'a Adjacency,
    /// The metric's distance (see [`with_distance`]).
    distance: D,
    /// The most nodes a route may have.
    limit: usize,
}

impl<D: Fn(&[f64], &[f64]) -> f64> Unpack<'_, D> {
    /// Pushes the nodes after `from` up to `to` (with the weight of the edge into each) for
    /// the arc at `slot` (a shortcut of `from` or of `to`, or [`EDGE`] for an edge); `false`,
    /// with `out` unfinished, when `out` would grow past the limit or an arc cannot be
    /// unpacked (neither happens in a hierarchy made or checked here).
    fn arc(&self, from: u32, to: u32, slot: u32, out: &mut Vec<(u32, f64)>) -> bool {
        let h = self.h;
        // arcs still to unpack, the next one on top; each pushes its far end once unpacked
        let mut stack = vec![(from, to, slot)];
        while let Some((p, q, slot)) = stack.pop() {
            if out.len() + stack.len() > self.limit {
                return false;
            }
            if slot == EDGE {
                match self.lightest_edge(p, q) {
                    Some(w) => out.push((q, w)),
                    None => return false,
                }
                continue;
            }
            // both halves of a shortcut are arcs of its middle node, contracted before p and q
            let m = h.table.via[slot as usize];
            match (self.half(m, p), self.half(m, q)) {
                (Some(sp), Some(sq)) => {
                    stack.push((m, q, sq));
                    stack.push((p, m, sp));
                }
                _ => return false,
            }
        }
        true
    }

    /// The arc of `m` to `x`: its shortcut if it has one (contraction keeps the lighter of a
    /// shortcut and an edge), else [`EDGE`] if they share an edge.
    fn half(&self, m: u32, x: u32) -> Option<u32> {
        match self.h.table.arc(m, x) {
            Some(slot) => Some(slot as u32),
            None => self
                .adjacency
                .range(m)
                .any(|y| self.adjacency.to()[y] == x)
                .then_some(EDGE),
        }
    }

    /// The weight of the lightest usable edge from `p` to `q`, which the caller knows to
    /// exist: the metric distance of their keys, unless the weights are stored (then the
    /// lightest of parallel edges; `None` if there is none after all).
    fn lightest_edge(&self, p: u32, q: u32) -> Option<f64> {
        let a = self.adjacency;
        match a.stored_weights() {
            None => Some((self.distance)(self.index.key(p), self.index.key(q))),
            Some(w) => a
                .range(p)
                .filter(|&y| a.to()[y] == q)
                .map(|y| w[y])
                .min_by(f64::total_cmp),
        }
    }
}

impl ArcTable {
    /// Whether every arc is sound and every usable edge is represented (see
    /// [`Hierarchy::from_stored`]), for levels `level` by search id and a core of `core`
    /// nodes; checked in parallel with `rayon`.
    fn sound(
        &self,
        level: &[u32],
        core: usize,
        index: &SearchIndex,
        adjacency: &Adjacency,
    ) -> bool {
        let n = level.len();
        let core_from = (n - core.min(n)) as u32;
        let lv = |s: u32| level.get(s as usize).copied().unwrap_or(u32::MAX);
        // `edges`: the usable edges of `s` as (other end, weight), sorted (reused buffer)
        let node_ok = |edges: &mut Vec<(u32, f64)>, s: u32| -> bool {
            let r = self.range(s);
            // sorted by `by_search_id`: equal neighbours mean a target listed twice
            if self.to[r.clone()].windows(2).any(|p| p[0] >= p[1]) {
                return false;
            }
            edges.clear();
            edges.extend(
                adjacency
                    .range(s)
                    .map(|x| (adjacency.to()[x], adjacency.weight(index, x, s))),
            );
            edges.sort_by(|p, q| p.0.cmp(&q.0).then(p.1.total_cmp(&q.1)));
            let in_core = lv(s) >= core_from;
            // complete: every usable edge s-t is an arc of its lower end (of both ends in the
            // core) no heavier than the edge, as contraction keeps it (or a lighter shortcut)
            let complete = edges.iter().all(|&(t, w)| {
                let below = if in_core {
                    lv(t) >= core_from
                } else {
                    lv(s) < lv(t)
                };
                t == s || !below || self.arc(s, t).is_some_and(|a| self.weight[a] <= w)
            });
            if !complete {
                return false;
            }
            r.into_iter().all(|slot| {
                let (t, m, w) = (self.to[slot], self.via[slot], self.weight[slot]);
                if t as usize >= n || t == s || !(w >= 0.0 && w.is_finite()) {
                    return false;
                }
                let upward = if in_core {
                    lv(t) >= core_from
                } else {
                    lv(t) > lv(s)
                };
                if !upward {
                    return false;
                }
                if m == EDGE {
                    // the lightest usable edge s-t, of exactly this weight
                    let first = edges.partition_point(|e| e.0 < t);
                    edges
                        .get(first)
                        .is_some_and(|e| e.0 == t && e.1.to_bits() == w.to_bits())
                } else {
                    (m as usize) < n
                        && lv(m) < core_from
                        && lv(m) < lv(s)
                        && lv(m) < lv(t)
                        && matches!(
                            (self.arc(m, s), self.arc(m, t)),
                            (Some(a), Some(b))
                                if (self.weight[a] + self.weight[b]).to_bits() == w.to_bits()
                        )
                }
            })
        };
        #[cfg(feature = "rayon")]
        {
            use rayon::prelude::*;
            (0..n as u32)
                .into_par_iter()
                .with_min_len(1024)
                .map_init(Vec::new, node_ok)
                .all(|ok| ok)
        }
        #[cfg(not(feature = "rayon"))]
        {
            let mut edges = Vec::new();
            (0..n as u32).all(|s| node_ok(&mut edges, s))
        }
    }
}

/// Every arc by search id, arcs sorted by the other end's search id (for `arc`), and the
/// levels by search id, from the levels by node id and `arcs(v)`, the `(other end, weight,
/// middle node or EDGE)` arcs of node `v` by node id; `total` is the number of arcs.
fn by_search_id<I: Iterator<Item = Arc>>(
    index: &SearchIndex,
    level: &[u32],
    total: usize,
    arcs: impl Fn(u32) -> I,
) -> (Vec<u32>, ArcTable) {
    let n = index.len();
    let (start, to, weight, via) = renumbered(n, total, |s| arcs(index.node(s)), |v| index.rank(v));
    let level = (0..n as u32)
        .map(|s| level[index.node(s) as usize])
        .collect();
    (
        level,
        ArcTable {
            start,
            to,
            weight,
            via,
        },
    )
}

/// Arcs in another numbering, as arrays `(start, to, weight, via)`: the arcs of new id `v`
/// (`0..n`) are `arcs(v)`, whose other ends and middle nodes ([`EDGE`] kept) are renumbered by
/// `new` and sorted by other end; `total` is the number of arcs.
fn renumbered<I: Iterator<Item = Arc>>(
    n: usize,
    total: usize,
    arcs: impl Fn(u32) -> I,
    new: impl Fn(u32) -> u32,
) -> (Vec<u32>, Vec<u32>, Vec<f64>, Vec<u32>) {
    let mut start = Vec::with_capacity(n + 1);
    let (mut to, mut weight, mut via) = (
        Vec::with_capacity(total),
        Vec::with_capacity(total),
        Vec::with_capacity(total),
    );
    start.push(0);
    let mut list: Vec<Arc> = Vec::new();
    for v in 0..n as u32 {
        list.clear();
        list.extend(arcs(v).map(|(t, w, m)| {
            let m = if m == EDGE { EDGE } else { new(m) };
            (new(t), w, m)
        }));
        list.sort_by_key(|a| a.0);
        for &(t, w, m) in &list {
            to.push(t);
            weight.push(w);
            via.push(m);
        }
        start.push(to.len() as u32);
    }
    (start, to, weight, via)
}

/// [`Hierarchy::build`] as a job of [`with_distance`].
struct Build<'a> {
    index: &'a SearchIndex,
    adjacency: &'a Adjacency,
    limits: Limits,
}

/// Where contraction stops or gives up (see the constants).
#[derive(Clone, Copy, Debug)]
struct Limits {
    max_degree: usize,
    core_share: usize,
    min_core: usize,
    shortcut_budget: usize,
}

impl Limits {
    const DEFAULT: Self = Self {
        max_degree: MAX_DEGREE,
        core_share: CORE_SHARE,
        min_core: MIN_CORE,
        shortcut_budget: SHORTCUT_BUDGET,
    };
}

impl WithDistance for Build<'_> {
    type Output = Option<Hierarchy>;

    fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy + Sync>(self, distance: D) -> Self::Output {
        Hierarchy::build_with(self.index, self.adjacency, self.limits, distance)
    }
}

/// [`Hierarchy::route`] as a job of [`with_distance`].
struct Route<'a> {
    h: &'a Hierarchy,
    index: &'a SearchIndex,
    adjacency: &'a Adjacency,
    ends: (u32, u32),
    scratch: &'a mut Scratch,
}

impl WithDistance for Route<'_> {
    type Output = Option<Vec<(u32, f64)>>;

    fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy + Sync>(self, distance: D) -> Self::Output {
        self.h.route_with(
            self.index,
            self.adjacency,
            self.ends,
            self.scratch,
            distance,
        )
    }
}

/// Adds (or lightens) the arc to `to` in `arcs`; returns whether it is new.
fn add_arc(arcs: &mut Vec<Arc>, to: u32, w: f64, via: u32) -> bool {
    match arcs.iter_mut().find(|a| a.0 == to) {
        Some(a) => {
            if w < a.1 {
                a.1 = w;
                a.2 = via;
            }
            false
        }
        None => {
            arcs.push((to, w, via));
            true
        }
    }
}

/// The contraction priority of `v`: shortcuts its contraction may add (pairs of neighbours
/// without a witness of one or two arcs, counted generously) minus its arcs, plus its
/// neighbours already contracted.
fn estimate(graph: &[Vec<Arc>], deleted: &[u32], v: u32, marks: &mut Witness<'_>) -> i64 {
    let arcs = &graph[v as usize];
    let mut need = 0i64;
    for i in 0..arcs.len().saturating_sub(1) {
        need += unwitnessed(graph, v, i, marks).count() as i64;
    }
    need - arcs.len() as i64 + i64::from(deleted[v as usize])
}

/// The neighbours `w` after the `i`-th neighbour `u` of `v` (with the weight through `v`)
/// that have no witness of one or two arcs avoiding `v` no longer than the path through `v`.
/// Leaves the neighbours of `u` marked in `marks`.
fn unwitnessed<'a>(
    graph: &'a [Vec<Arc>],
    v: u32,
    i: usize,
    marks: &'a mut Witness<'_>,
) -> impl Iterator<Item = (u32, f64)> + 'a {
    let arcs = &graph[v as usize];
    let (u, wu, _) = arcs[i];
    marks.mark_neighbours(graph, u);
    let marks = &*marks;
    arcs[i + 1..].iter().filter_map(move |&(w, ww, _)| {
        let through = wu + ww;
        let witnessed = marks.distance(w) <= through
            || graph[w as usize]
                .iter()
                .any(|&(x, wx, _)| x != v && marks.distance(x) + wx <= through);
        (!witnessed).then_some((w, through))
    })
}

/// The shortcuts the contraction of `v` needs, as `(u, w, weight)` in `found`: the pairs of
/// its neighbours without a short witness path (two arcs, then a bounded search, see
/// [`WITNESS_SETTLED`]).
fn shortcuts_of(
    graph: &[Vec<Arc>],
    v: u32,
    witness: &mut Witness<'_>,
    lower: &impl Fn(u32, u32) -> f64,
    pairs: &mut Vec<(u32, f64)>,
    found: &mut Vec<(u32, u32, f64)>,
) {
    found.clear();
    let arcs = &graph[v as usize];
    let pairs_from = arcs.len().saturating_sub(1);
    for (i, &(u, _, _)) in arcs.iter().enumerate().take(pairs_from) {
        pairs.clear();
        pairs.extend(unwitnessed(graph, v, i, witness));
        let Some(limit) = pairs.iter().map(|p| p.1).reduce(f64::max) else {
            continue;
        };
        witness.run(graph, (u, v), limit, WITNESS_SETTLED, pairs, lower);
        for &(w, through) in pairs.iter() {
            if witness.distance(w) > through {
                found.push((u, w, through));
            }
        }
    }
}

/// Bounded Dijkstra searches that avoid one node, with reusable arrays.
struct Witness<'t> {
    /// The node id of each search id (ties between equal distances go to the lower one).
    tie: &'t [u32],
    stamp: Vec<u32>,
    dist: Vec<f64>,
    generation: u32,
    open: BinaryHeap<Reverse<Entry>>,
}

impl<'t> Witness<'t> {
    fn new(tie: &'t [u32]) -> Self {
        let n = tie.len();
        Self {
            tie,
            stamp: vec![0; n],
            dist: vec![0.0; n],
            generation: 0,
            open: BinaryHeap::new(),
        }
    }

    /// Distances from `from` avoiding `skip`, up to `limit` and `settle` settled nodes, or
    /// until every node of `targets` is settled.
    ///
    /// `lower(x, t)` is a lower bound of the distance from `x` to `t` (0 when nothing better
    /// is known): a node is not reached when it cannot reach any target within its weight
    /// through the contracted node.
    fn run(
        &mut self,
        graph: &[Vec<Arc>],
        (from, skip): (u32, u32),
        limit: f64,
        settle: usize,
        targets: &[(u32, f64)],
        lower: &impl Fn(u32, u32) -> f64,
    ) {
        self.next_generation();
        self.open.clear();
        self.set(from, 0.0);
        self.open.push(Reverse(Entry::new(0.0, 0, from)));
        let mut settled = 0;
        let mut left = targets.len();
        while let Some(Reverse(top)) = self.open.pop() {
            let (d, u) = (top.cost(), top.id());
            if d > self.dist[u as usize] {
                continue;
            }
            if d > limit || settled >= settle {
                break;
            }
            settled += 1;
            if targets.iter().any(|t| t.0 == u) {
                left -= 1;
                if left == 0 {
                    break;
                }
            }
            for &(w, c, _) in &graph[u as usize] {
                if w == skip {
                    continue;
                }
                let nd = d + c;
                if nd <= limit
                    && nd < self.distance(w)
                    && targets
                        .iter()
                        .any(|&(t, through)| nd + lower(w, t) <= through)
                {
                    self.set(w, nd);
                    self.open
                        .push(Reverse(Entry::new(nd, self.tie[w as usize], w)));
                }
            }
        }
    }

    /// Marks the neighbours of `u` with their arc weights (read by [`distance`](Self::distance)).
    fn mark_neighbours(&mut self, graph: &[Vec<Arc>], u: u32) {
        self.next_generation();
        for &(x, w, _) in &graph[u as usize] {
            self.set(x, w);
        }
    }

    fn next_generation(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
    }

    fn set(&mut self, v: u32, d: f64) {
        self.stamp[v as usize] = self.generation;
        self.dist[v as usize] = d;
    }

    fn distance(&self, v: u32) -> f64 {
        if self.stamp[v as usize] == self.generation {
            self.dist[v as usize]
        } else {
            f64::INFINITY
        }
    }
}

/// The search state of one node on one side of a hierarchy query.
#[derive(Clone, Copy, Default)]
struct NodeState {
    dist: f64,
    stamp: u32,
    parent: u32,
    /// The arc from the parent: a shortcut's slot, or [`EDGE`] for an edge.
    slot: u32,
}

/// One side (forward or backward) of a hierarchy query.
#[derive(Default)]
struct Side {
    generation: u32,
    at: Vec<NodeState>,
    open: BinaryHeap<Reverse<Entry>>,
}

impl Side {
    #[inline]
    fn seen(&self, v: usize) -> bool {
        self.at[v].stamp == self.generation
    }

    #[inline]
    fn reach(&mut self, v: u32, dist: f64, parent: u32, slot: u32) {
        self.at[v as usize] = NodeState {
            dist,
            stamp: self.generation,
            parent,
            slot,
        };
    }

    /// Reaches `w` at `dist` from `parent` through the arc `slot` (a shortcut, or [`EDGE`])
    /// if that is shorter than it was reached before.
    #[inline]
    fn relax(&mut self, w: u32, dist: f64, parent: u32, slot: u32) {
        let wi = w as usize;
        if !self.seen(wi) || dist < self.at[wi].dist {
            self.reach(w, dist, parent, slot);
            self.open.push(Reverse(Entry::new(dist, 0, w)));
        }
    }
}

/// Reusable arrays of hierarchy queries (results never depend on them).
#[derive(Default)]
pub(crate) struct Scratch {
    side: [Side; 2],
    /// The upward edges of the node being expanded, with their weights.
    ups: Vec<(u32, f64)>,
    /// Arcs relaxed by the last route (how much work it was).
    pub(crate) relaxed: u64,
}

impl Scratch {
    fn reset(&mut self, n: usize) {
        self.relaxed = 0;
        for s in &mut self.side {
            s.open.clear();
            if s.at.len() < n {
                s.at.resize(n, NodeState::default());
            }
            s.generation = s.generation.wrapping_add(1);
            if s.generation == 0 {
                s.at.iter_mut().for_each(|x| x.stamp = 0);
                s.generation = 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::roadmap::{NodeId, Roadmap};

    /// A roadmap of 600 nodes, k = 8, around a wall with a gap.
    fn roadmap() -> Roadmap {
        crate::roadmap::test_roadmaps::wall(600, 8)
    }

    /// Dijkstra's distances by search id from `a` (petgraph, the reference).
    fn reference(r: &Roadmap, a: u32) -> Vec<Option<f64>> {
        use petgraph::graph::{NodeIndex, UnGraph};
        let index = r.search_index();
        let mut g = UnGraph::<(), f64>::with_capacity(r.node_count(), r.edge_count());
        for _ in 0..r.node_count() {
            g.add_node(());
        }
        for (x, y, w) in r.edges() {
            let (x, y) = (index.rank(x.0), index.rank(y.0));
            g.add_edge(NodeIndex::new(x as usize), NodeIndex::new(y as usize), w);
        }
        let d = petgraph::algo::dijkstra(&g, NodeIndex::new(a as usize), None, |e| *e.weight());
        (0..r.node_count())
            .map(|v| d.get(&NodeIndex::new(v)).copied())
            .collect()
    }

    /// Every route of `h` from a few sources costs Dijkstra's distance and is made of edges.
    fn check(r: &Roadmap, h: &Hierarchy) {
        let index = r.search_index();
        let mut s = Scratch::default();
        for a in [0u32, 17, 301, 599] {
            let want = reference(r, a);
            for b in 0..r.node_count() as u32 {
                let got = h.route(index, r.adjacency(), (a, b), &mut s);
                match (&got, want[b as usize]) {
                    (Some(route), Some(d)) => {
                        let cost: f64 = route.iter().map(|x| x.1).sum();
                        assert!(
                            (cost - d).abs() <= 1e-9 * d.max(1.0),
                            "{a}->{b}: {cost} vs {d}"
                        );
                        assert_eq!((route[0].0, route[route.len() - 1].0), (a, b));
                        for w in route.windows(2) {
                            let (x, y) = (NodeId(index.node(w[0].0)), NodeId(index.node(w[1].0)));
                            let e = r.find_edge(x, y).expect("route steps are edges");
                            assert_eq!(r.edge_weight(e).to_bits(), w[1].1.to_bits());
                        }
                    }
                    (None, None) => {}
                    (x, y) => panic!("{a}->{b}: {x:?} vs {y:?}"),
                }
            }
        }
    }

    #[test]
    fn routes_equal_dijkstra() {
        let r = roadmap();
        let h = Hierarchy::build(r.search_index(), r.adjacency()).expect("contracts");
        assert_eq!(h.core, 0);
        check(&r, &h);
    }

    /// The hierarchy depends on the graph only: the same roadmap numbered otherwise for its
    /// searches gives the same hierarchy by node id (contraction runs on search ids but breaks
    /// every tie by node id).
    #[test]
    fn the_hierarchy_does_not_depend_on_the_search_numbering() {
        let r = roadmap();
        let index = r.search_index();
        let n = r.node_count() as u32;
        let keys: Vec<f64> = (0..n)
            .flat_map(|v| index.key(index.rank(v)).to_vec())
            .collect();
        // the search order reversed: every neighbour list and heap tie comes the other way
        let order: Vec<u32> = index.order().iter().rev().copied().collect();
        let other = SearchIndex::new(index.metric(), index.key_len(), &keys, Some(order));
        assert_eq!(other.rank(index.node(0)), n - 1);
        let weights = r.weights.as_deref();
        let adjacency = Adjacency::new(&other, &r.edges, &r.edge_states, weights, false);
        let a = Hierarchy::build(index, r.adjacency()).expect("contracts");
        let b = Hierarchy::build(&other, &adjacency).expect("contracts");
        assert_eq!(
            a.to_stored(index, r.adjacency()),
            b.to_stored(&other, &adjacency)
        );
        check(&r, &a);
    }

    /// The largest degree of `r` before contraction: with it as the limit, nodes whose
    /// degree grows past it are left over as a core.
    fn largest_degree(r: &Roadmap) -> usize {
        (0..r.node_count() as u32)
            .map(|s| r.adjacency().degree(s))
            .max()
            .unwrap_or(0)
    }

    #[test]
    fn routes_through_a_core_equal_dijkstra() {
        let r = roadmap();
        let (h, _) = with_core(&r);
        check(&r, &h);
        let degree = largest_degree(&r);
        // no hierarchy when the core would be too big, or a node has too many neighbours
        let small = Limits {
            max_degree: degree,
            min_core: 0,
            core_share: usize::MAX,
            ..Limits::DEFAULT
        };
        assert!(Hierarchy::build_limited(r.search_index(), r.adjacency(), small).is_none());
        let dense = Limits {
            max_degree: 2,
            ..Limits::DEFAULT
        };
        assert!(Hierarchy::build_limited(r.search_index(), r.adjacency(), dense).is_none());
    }

    /// The hierarchy with a core of `roadmap()`, and its stored form.
    fn with_core(r: &Roadmap) -> (Hierarchy, StoredHierarchy) {
        let limits = Limits {
            max_degree: largest_degree(r),
            min_core: 600,
            ..Limits::DEFAULT
        };
        let h = Hierarchy::build_limited(r.search_index(), r.adjacency(), limits).expect("a core");
        assert!(h.core > 0, "core {}", h.core);
        let stored = h.to_stored(r.search_index(), r.adjacency());
        (h, stored)
    }

    #[test]
    fn stored_hierarchies_come_back_equal() {
        let r = roadmap();
        let (index, adjacency) = (r.search_index(), r.adjacency());
        let plain = Hierarchy::build(index, adjacency).expect("contracts");
        let (cored, _) = with_core(&r);
        for h in [plain, cored] {
            let stored = h.to_stored(index, adjacency);
            assert_eq!(stored.level.len(), r.node_count());
            assert!(stored.via.iter().any(|&m| m != EDGE), "has shortcuts");
            // the file lists every arc; the hierarchy itself keeps only the shortcuts (its
            // edges are the adjacency's upward half-edges)
            let edges = stored.via.iter().filter(|&&m| m == EDGE).count();
            assert_eq!(h.table.to.len() + edges, stored.to.len());
            assert!(h.table.via.iter().all(|&m| m != EDGE));
            assert_eq!(h.arcs, stored.to.len());
            assert_eq!(Hierarchy::from_stored(&stored, index, adjacency), Some(h));
        }
    }

    /// Every kind of unsound stored hierarchy is refused (so no query or unpacking can loop,
    /// and no route can use a pair of nodes that is not a usable edge).
    #[test]
    fn unsound_stored_hierarchies_are_refused() {
        let r = roadmap();
        let (index, adjacency) = (r.search_index(), r.adjacency());
        let (_, good) = with_core(&r);
        let n = r.node_count();
        let core_from = (n - good.core) as u32;
        let arcs_of = |s: &StoredHierarchy, v: usize| s.start[v] as usize..s.start[v + 1] as usize;
        // an arc of a contracted node, a shortcut, and an edge
        let contracted = (0..n)
            .find(|&v| good.level[v] < core_from && arcs_of(&good, v).len() >= 2)
            .unwrap();
        let shortcut = (0..good.to.len()).find(|&i| good.via[i] != EDGE).unwrap();
        let edge = (0..good.to.len()).find(|&i| good.via[i] == EDGE).unwrap();
        let core_node = (0..n).find(|&v| good.level[v] >= core_from).unwrap();
        let mut cases: Vec<(&str, StoredHierarchy)> = Vec::new();
        let mut case = |name, f: &dyn Fn(&mut StoredHierarchy)| {
            let mut s = good.clone();
            f(&mut s);
            cases.push((name, s));
        };
        case("levels repeat", &|s| s.level[1] = s.level[0]);
        case("a level out of range", &|s| s.level[0] = n as u32);
        case("an arc goes down", &|s| {
            let i = s.start[contracted] as usize;
            let t = s.to[i] as usize;
            s.level.swap(contracted, t);
        });
        case("a core arc leaves the core", &|s| {
            let i = s.start[core_node] as usize;
            s.to[i] = contracted as u32;
        });
        case("an edge that is not one", &|s| s.weight[edge] *= 1.5);
        case("a shortcut that does not add up", &|s| {
            s.weight[shortcut] = f64::from_bits(s.weight[shortcut].to_bits() + 1);
        });
        case("a shortcut through a higher node", &|s| {
            s.via[shortcut] = core_node as u32;
        });
        case("a shortcut through no node", &|s| {
            s.via[shortcut] = n as u32
        });
        case("a negative weight", &|s| s.weight[edge] = -1.0);
        case("NaN", &|s| s.weight[edge] = f64::NAN);
        case("an arc to itself", &|s| {
            let i = s.start[contracted] as usize;
            s.to[i] = contracted as u32;
        });
        case("an arc to no node", &|s| {
            let last = s.to.len() - 1;
            s.to[last] = n as u32 + 5;
        });
        case("ranges backwards", &|s| s.start[3] = s.start[4] + 1);
        case("ranges past the arcs", &|s| {
            let last = s.start.len() - 1;
            s.start[last] += 1;
        });
        case("too few levels", &|s| {
            s.level.pop();
        });
        case("a core larger than the roadmap", &|s| s.core = n + 1);
        case("a target listed twice", &|s| {
            let r = arcs_of(s, contracted);
            assert!(r.len() >= 2);
            s.to[r.start + 1] = s.to[r.start];
            s.via[r.start + 1] = s.via[r.start];
            s.weight[r.start + 1] = s.weight[r.start];
        });
        for (name, s) in &cases {
            assert_ne!(s, &good, "{name}: changed");
            assert_eq!(Hierarchy::from_stored(s, index, adjacency), None, "{name}");
        }
        // the order of a node's arcs in the file does not matter
        let mut reordered = good.clone();
        let r = arcs_of(&reordered, contracted);
        reordered.to[r.clone()].reverse();
        reordered.via[r.clone()].reverse();
        reordered.weight[r].reverse();
        assert_eq!(
            Hierarchy::from_stored(&reordered, index, adjacency),
            Hierarchy::from_stored(&good, index, adjacency)
        );
    }
}
