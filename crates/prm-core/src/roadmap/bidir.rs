//! Bidirectional A* with landmarks: the query search of
//! [`Heuristic::Landmarks`](super::landmarks::Heuristic::Landmarks) (and of
//! [`Heuristic::Auto`](super::landmarks::Heuristic::Auto) without a contraction hierarchy)
//! where a trial made with the landmark table finds that it does less work than A* from the
//! start alone (`Roadmap::bidirectional_pays` in `query.rs`).
//!
//! # The search
//! Two Dijkstra searches, from the start `s` and from the goal `t`, on edge costs reduced by
//! the average potential (Ikeda et al. 1994; Goldberg and Harrelson 2005, "BLA"):
//!
//! `p(v) = (π_t(v) - π_s(v)) / 2`,
//!
//! where `π_x(v)` is the landmark bound towards `x` (without the metric distance that the
//! unidirectional search also takes: measured faster). The forward search orders its nodes by `g_f(v) +
//! p(v)`, the backward one by `g_r(v) - p(v)`; each step advances the side whose smallest key
//! is smaller, and every edge that joins a node reached from both sides offers a route of
//! cost `μ = g_f(u) + w + g_r(v)`. The search stops once the two smallest keys add up to `μ`
//! plus the potential's slack (below), and the best route offered is a shortest one.
//!
//! Both searches meet near the middle, so each explores about half of the band of nodes
//! around a shortest route that the landmarks leave open; on the maze roadmap (10⁴ samples)
//! the scene query settles 548 nodes against 1,785 for A* from the start, and relaxes 10,253
//! arcs against 23,709 (figures in `docs/benchmarks.md`, "Eighteenth session"). Where the
//! landmarks already lead A* almost straight to the goal (open scenes, 3-D, arms), the two
//! frontiers with the weaker average potential do more work, and the trial keeps A*.
//!
//! A node reached with a key that, added to the other side's smallest, already reaches the
//! stopping sum is labelled but not queued: no route through it can beat the best one (by the
//! argument below), and it saves a third of the heap's entries on the maze.
//!
//! # Why the slack
//! With exact bounds `p` is consistent (`p(x) - p(z) <= d(x, z)`), and the classic stopping
//! rule (the two keys reach `μ`) is exact. The landmark table is quantised: a stored distance
//! is within [`Landmarks::step`] times 0.504 of the graph distance, so `π_x(x') - π_x(z) <=
//! d(x', z) + 1.008 steps` and `p(x') - p(z) <= d(x', z) + 1.008 steps` for any pair of
//! nodes. Take a route `P` of cost below `μ`, `x` the first of its nodes the forward search
//! has not settled for good and `z` the last the backward one has not: both are queued with
//! keys at most `d(s, x) + p(x)` and `d(z, t) - p(z)`, whose sum is at most the cost of `P`
//! plus `p(x) - p(z) - d(x, z)`, below `μ` plus the slack. So the search only stops when no
//! route beats `μ` by more than nothing: it stops at `μ` plus [`MARGIN`] steps (and a
//! relative 10⁻⁹ for the rounding of the sums). A node whose cost improves after it was
//! settled (the reduced costs may be below zero by the same amount) is opened again, as in
//! the unidirectional search.
//!
//! # Answers
//! The route found is unpacked from the meeting node along both searches' parents, and its
//! cost summed from the start, edge by edge, as A* sums it; ties between keys go to the
//! smaller node id, so the result does not depend on the search numbering.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::NodeId;
use super::landmarks::{Entry, Landmarks};
use super::search::{Adjacency, SearchIndex, WithDistance};

/// Quantisation steps of slack in the stopping rule (see the module docs: 1.008 steps, and
/// a margin).
const MARGIN: f64 = 1.02;

/// One bidirectional search on the search index (`a` and `b` are search ids), skipping the
/// `blocked` edge ids, with a landmark `table`.
pub(crate) struct Bidirectional<'a> {
    pub(crate) index: &'a SearchIndex,
    pub(crate) adjacency: &'a Adjacency,
    pub(crate) a: u32,
    pub(crate) b: u32,
    pub(crate) blocked: &'a [u32],
    pub(crate) table: &'a Landmarks,
    pub(crate) scratch: &'a mut Scratch,
}

/// The search state of one node for both directions, valid when `stamp` equals the
/// search's generation.
#[derive(Clone, Copy, Default)]
struct Node {
    /// Cost from the start (`[0]`) and to the goal (`[1]`); infinite when not reached.
    g: [f64; 2],
    /// The potential `p(v)` (see the module docs).
    p: f64,
    stamp: u32,
    /// The neighbour each side reached it from, and the half-edge (slot) used.
    parent: [u32; 2],
    slot: [u32; 2],
    /// Settled (and not reopened since) by each side.
    closed: [bool; 2],
}

/// Arrays reused between searches (results never depend on them).
#[derive(Default)]
pub(crate) struct Scratch {
    generation: u32,
    at: Vec<Node>,
    open: [BinaryHeap<Reverse<Entry>>; 2],
    /// Edges relaxed by the last search (how much work it was).
    pub(crate) relaxed: u64,
}

impl Scratch {
    fn reset(&mut self, n: usize) {
        self.open.iter_mut().for_each(BinaryHeap::clear);
        self.relaxed = 0;
        if self.at.len() < n {
            self.at.resize(n, Node::default());
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.at.iter_mut().for_each(|x| x.stamp = 0);
            self.generation = 1;
        }
    }
}

impl WithDistance for Bidirectional<'_> {
    /// The cost, the route (node ids, both ends) and the edge ids passed (when the
    /// adjacency keeps them).
    type Output = Option<(f64, Vec<NodeId>, Vec<u32>)>;

    fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy + Sync>(self, distance: D) -> Self::Output {
        let Bidirectional {
            index,
            adjacency,
            a,
            b,
            blocked,
            table,
            scratch: s,
        } = self;
        s.reset(index.len());
        let ends = [a, b];
        let rows = [table.row(a), table.row(b)];
        // the landmark bound alone: with the metric distance as well, as A* takes it, the
        // maze's scene query was 4 % slower (`docs/benchmarks.md`, "Eighteenth session")
        let bound = |v: u32, side: usize| table.bound(table.row(v), rows[side]);
        // p(v) = (π_t(v) - π_s(v)) / 2: forward keys g + p, backward keys g - p
        let potential = |v: u32| 0.5 * (bound(v, 1) - bound(v, 0));
        let slack = MARGIN * table.step();
        // the sum of the two sides' smallest keys at which no route can beat `best`
        let stop = |best: f64| best + slack + 1e-9 * (1.0 + best.abs());
        let generation = s.generation;
        for (side, &x) in ends.iter().enumerate() {
            let p = potential(x);
            let at = &mut s.at[x as usize];
            if at.stamp != generation {
                *at = Node {
                    g: [f64::INFINITY; 2],
                    p,
                    stamp: generation,
                    parent: [u32::MAX; 2],
                    slot: [u32::MAX; 2],
                    closed: [false; 2],
                };
            }
            at.g[side] = 0.0;
            let key = if side == 0 { p } else { -p };
            s.open[side].push(Reverse(Entry::new(key, index.node(x), x)));
        }
        let (mut best, mut meet) = if a == b {
            (0.0, a)
        } else {
            (f64::INFINITY, u32::MAX)
        };
        let to = adjacency.to();
        let ids = adjacency.ids();
        loop {
            // the smallest key of each side, past entries of nodes settled since
            let mut top = [f64::INFINITY; 2];
            for (side, t) in top.iter_mut().enumerate() {
                while let Some(&Reverse(e)) = s.open[side].peek() {
                    if s.at[e.id() as usize].closed[side] {
                        s.open[side].pop();
                    } else {
                        *t = e.cost();
                        break;
                    }
                }
            }
            if top[0] + top[1] >= stop(best) || (top[0].is_infinite() && top[1].is_infinite()) {
                break;
            }
            let side = if top[0] <= top[1] { 0 } else { 1 };
            let other = 1 - side;
            let Some(Reverse(e)) = s.open[side].pop() else {
                break;
            };
            let u = e.id();
            let ui = u as usize;
            s.at[ui].closed[side] = true;
            let gu = s.at[ui].g[side];
            s.relaxed += adjacency.range(u).len() as u64;
            for slot in adjacency.range(u) {
                if let (false, Some(ids)) = (blocked.is_empty(), ids)
                    && blocked.binary_search(&ids[slot]).is_ok()
                {
                    continue;
                }
                let v = to[slot];
                let vi = v as usize;
                let gv = gu + adjacency.weight_with(index, slot, u, distance);
                if s.at[vi].stamp != generation {
                    s.at[vi] = Node {
                        g: [f64::INFINITY; 2],
                        p: potential(v),
                        stamp: generation,
                        parent: [u32::MAX; 2],
                        slot: [u32::MAX; 2],
                        closed: [false; 2],
                    };
                }
                let at = &mut s.at[vi];
                if gv < at.g[side] {
                    // a settled node is opened again if it improves (see the module docs)
                    at.g[side] = gv;
                    at.parent[side] = u;
                    at.slot[side] = slot as u32;
                    at.closed[side] = false;
                    let key = if side == 0 { gv + at.p } else { gv - at.p };
                    let through = gv + at.g[other];
                    if through < best {
                        best = through;
                        meet = v;
                    }
                    // a node whose key and the other side's smallest add up to the stopping
                    // sum is not queued: no route through it can beat `best` (module docs)
                    if key + top[other] < stop(best) {
                        s.open[side].push(Reverse(Entry::new(key, index.node(v), v)));
                    }
                }
            }
        }
        if meet == u32::MAX {
            return None;
        }
        // the route: back from the meeting node to the start, then on to the goal
        let (mut route, mut slots) = (vec![meet], Vec::new());
        let follow = |side: usize, end: u32, route: &mut Vec<u32>, slots: &mut Vec<u32>| {
            let mut x = meet;
            while x != end {
                let at = &s.at[x as usize];
                slots.push(at.slot[side]);
                x = at.parent[side];
                route.push(x);
            }
        };
        follow(0, a, &mut route, &mut slots);
        route.reverse();
        slots.reverse();
        let ahead = slots.len();
        follow(1, b, &mut route, &mut slots);
        // the cost summed from the start, edge by edge, as A* sums it (a forward slot is a
        // half-edge of the node before it on the route, a backward one of the node after)
        let mut cost = 0.0;
        for (i, (pair, &slot)) in route.windows(2).zip(&slots).enumerate() {
            let from = if i < ahead { pair[0] } else { pair[1] };
            cost += adjacency.weight_with(index, slot as usize, from, distance);
        }
        let edges = ids.map_or(Vec::new(), |ids| {
            slots.iter().map(|&slot| ids[slot as usize]).collect()
        });
        let nodes = route.iter().map(|&v| NodeId(index.node(v))).collect();
        Some((cost, nodes, edges))
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_roadmaps::{square, wall};
    use super::*;
    use crate::RoadmapOptions;
    use crate::roadmap::Roadmap;
    use crate::roadmap::landmarks::Heuristic;
    use rand::{Rng, SeedableRng};

    /// The bidirectional search between node ids `a` and `b`, skipping `blocked` edge ids.
    fn search(
        r: &Roadmap,
        a: u32,
        b: u32,
        blocked: &[u32],
    ) -> Option<(f64, Vec<NodeId>, Vec<u32>)> {
        let index = r.search_index();
        let job = Bidirectional {
            index,
            adjacency: r.adjacency(),
            a: index.rank(a),
            b: index.rank(b),
            blocked,
            table: r.landmarks(),
            scratch: &mut Scratch::default(),
        };
        super::super::search::with_distance(r.key_metric, r.key_len, job)
    }

    /// A maze of walls across `[0, 10]²`, alternately open at the top and the bottom.
    fn maze_free(q: &[f64]) -> bool {
        let walls = [2.0, 4.0, 6.0, 8.0];
        !walls.iter().enumerate().any(|(i, x)| {
            (q[0] - x).abs() < 0.15 && if i % 2 == 0 { q[1] < 8.5 } else { q[1] > 1.5 }
        })
    }

    #[test]
    fn costs_are_dijkstras_and_routes_are_walks() {
        let opts = RoadmapOptions::default().with_samples(1500).with_k(8);
        for r in [wall(600, 6), square(maze_free, &opts)] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            let n = r.node_count() as u32;
            let mut compared = 0;
            for _ in 0..300 {
                let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
                let want = r.search_with_heuristic(a, b, Heuristic::Zero);
                let got = search(&r, a, b, &[]);
                match (&want, &got) {
                    (Some((dw, _)), Some((dg, route, _))) => {
                        assert!(
                            (dw - dg).abs() <= 1e-9 * dw.max(1.0),
                            "{a}-{b}: {dg} vs {dw}"
                        );
                        assert_eq!((route[0], *route.last().unwrap()), (NodeId(a), NodeId(b)));
                        // a walk along edges, its cost summed from the start
                        let along = route
                            .windows(2)
                            .fold(0.0, |c, w| c + r.distance(w[0], w[1]));
                        assert_eq!(along.to_bits(), dg.to_bits(), "{a}-{b}");
                        compared += 1;
                    }
                    (None, None) => {}
                    _ => panic!("{a}-{b}: {got:?} against Dijkstra's {want:?}"),
                }
            }
            assert!(compared > 200, "{compared}");
            // from a node to itself
            assert_eq!(
                search(&r, 5, 5, &[]).map(|(c, route, _)| (c, route)),
                Some((0.0, vec![NodeId(5)]))
            );
        }
    }

    #[test]
    fn blocked_edges_are_not_passed() {
        // a lazy roadmap (edges unchecked), whose searches keep edge ids and can block them
        use super::super::test_roadmaps::wall_free;
        use crate::{ConfigSpace, PlanningContext, StraightLine, Termination, no_progress};
        let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.05).unwrap();
        let local = StraightLine::new(&space, &wall_free);
        let ctx = PlanningContext {
            space: &space,
            checker: &wall_free,
            local_planner: &local,
            workspace: None,
        };
        let opts = RoadmapOptions::default().with_samples(500).with_k(6);
        let r = Roadmap::build_lazy(&ctx, &opts, &Termination::none(), &mut no_progress).unwrap();
        let (a, b) = (0u32, 250u32);
        let (free, _, edges) = search(&r, a, b, &[]).unwrap();
        assert!(!edges.is_empty());
        // block the route's edges one by one, then all: the cost never falls, is Dijkstra's,
        // and the new route passes none of the blocked edges
        let mut all: Vec<u32> = edges.clone();
        all.sort_unstable();
        let sets: Vec<Vec<u32>> = edges.iter().map(|&e| vec![e]).chain([all]).collect();
        for blocked in sets {
            let want = r.search_with(a, b, &r.components, &blocked, Heuristic::Zero);
            match (want, search(&r, a, b, &blocked)) {
                (Some((dw, _, _)), Some((dg, _, passed))) => {
                    assert!((dw - dg).abs() <= 1e-9 * dw.max(1.0), "{dg} vs {dw}");
                    assert!(dg >= free);
                    assert!(passed.iter().all(|e| blocked.binary_search(e).is_err()));
                }
                (None, None) => {}
                (x, y) => panic!("{x:?} vs {y:?}"),
            }
        }
    }

    #[test]
    fn the_trial_is_deterministic() {
        let r = wall(800, 8);
        let first = r.bidirectional_pays(r.landmarks());
        let again = wall(800, 8);
        assert_eq!(again.bidirectional_pays(again.landmarks()), first);
    }
}
