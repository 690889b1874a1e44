//! Answering a query: join start and goal to the roadmap and search it (textbook §5.5,
//! Figure 5.8(d)).

use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::PlanningContext;
use crate::error::QueryError;
use crate::neighbors::{NearestNeighbors, Neighbor};
use crate::options::{DirectLine, QueryOptions};
use crate::path::Path;

use super::bidir::{self, Bidirectional};
use super::hierarchy;
use super::landmarks::{Entry, HIGH_DIMENSION_LANDMARKS, Heuristic, Landmarks};
use super::search::{Adjacency, SearchIndex, WithDistance, with_distance};
use super::{Components, EdgeState, NodeId, Roadmap};

/// A path found by a query.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Solution {
    /// Start, the roadmap nodes passed, goal.
    pub path: Path,
    /// The roadmap nodes passed, in order (empty when the straight line was used).
    pub nodes: Vec<NodeId>,
    /// Length of the path under the roadmap's metric (what the graph search minimised).
    pub cost: f64,
    /// Local-planner calls made by the query.
    pub motion_checks: u64,
}

/// Why a well-posed query has no answer. `Display` gives a sentence fragment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum NoPathReason {
    /// The roadmap has no nodes and the straight line collides.
    EmptyRoadmap,
    /// No collision-free configuration could be sampled at all.
    NoValidSamples {
        /// Samples drawn.
        attempts: u64,
    },
    /// The start cannot be joined to any of its nearest nodes.
    StartUnreachable {
        /// Nodes tried.
        tried: usize,
    },
    /// The goal cannot be joined to any of its nearest nodes.
    GoalUnreachable {
        /// Nodes tried.
        tried: usize,
    },
    /// Start and goal join the roadmap, but only in different components.
    DifferentComponents {
        /// Valid nodes in the roadmap (nodes found invalid after a scene change are in no
        /// component and not counted).
        nodes: usize,
        /// Components of the roadmap (of its valid nodes).
        components: usize,
    },
    /// The deadline of [`Roadmap::query_until`] passed while start and goal were being
    /// joined to the roadmap (or a lazy path's edges checked): nothing is known about the
    /// motions it interrupted.
    OutOfTime,
}

impl std::fmt::Display for NoPathReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            NoPathReason::EmptyRoadmap => write!(
                f,
                "the roadmap has no nodes and the straight line from start to goal collides"
            ),
            NoPathReason::NoValidSamples { attempts } => write!(
                f,
                "no collision-free configuration was found in {attempts} samples"
            ),
            NoPathReason::StartUnreachable { tried } => write!(
                f,
                "the start cannot be joined to any of its {tried} nearest roadmap nodes"
            ),
            NoPathReason::GoalUnreachable { tried } => write!(
                f,
                "the goal cannot be joined to any of its {tried} nearest roadmap nodes"
            ),
            NoPathReason::DifferentComponents { nodes, components } => write!(
                f,
                "start and goal are in different components ({nodes} nodes, {components} components)"
            ),
            NoPathReason::OutOfTime => write!(
                f,
                "the time limit was reached while joining start and goal to the roadmap"
            ),
        }
    }
}

/// The answer to a well-posed query.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum QueryOutcome {
    /// A path was found.
    Found(Solution),
    /// There is no path in this roadmap.
    NoPath {
        /// Why.
        reason: NoPathReason,
    },
}

impl QueryOutcome {
    /// The path, if one was found.
    pub fn path(&self) -> Option<&Path> {
        match self {
            QueryOutcome::Found(s) => Some(&s.path),
            QueryOutcome::NoPath { .. } => None,
        }
    }

    /// The solution, if one was found.
    pub fn solution(&self) -> Option<&Solution> {
        match self {
            QueryOutcome::Found(s) => Some(s),
            QueryOutcome::NoPath { .. } => None,
        }
    }
}

/// One end of a query being joined to the roadmap.
struct End<'a> {
    is_start: bool,
    /// Whether `candidates` are all the candidates this end may get (else more can be
    /// fetched, see [`FIRST_CANDIDATES`]).
    complete: bool,
    candidates: &'a [Neighbor],
    /// Local-planner answers per candidate, kept across the rounds of a lazy query.
    links: &'a mut [Option<bool>],
    next: usize,
    /// `(component, node, metric distance)` joined so far, one per component.
    reached: Vec<(u32, u32, f64)>,
    tried: usize,
}

impl End<'_> {
    fn exhausted(&self) -> bool {
        self.next >= self.candidates.len()
    }
}

/// The candidates of both ends and their cached local-planner answers, and whether each list
/// is complete.
type Ends<'a> = (
    (&'a [Neighbor], &'a mut [Option<bool>], bool),
    (&'a [Neighbor], &'a mut [Option<bool>], bool),
);

/// Candidates fetched first per end when joining a query to the roadmap: the nearest-node
/// search for all `max_candidates` (30) costs about 1.6 times as much in 4-D and 7-D (arm
/// scenes, 10^4 nodes: 40 against 25 µs per end from the scenes' start configurations), and a
/// query usually joins within its first few. The rest are fetched only when an end runs out
/// before the ends meet, and the join then goes on exactly as it would have with all of them
/// (the first ones are a prefix of the full list, with their answers kept).
const FIRST_CANDIDATES: usize = 8;

/// Why a join stopped without a route.
enum JoinStop {
    /// No path, for this reason.
    NoPath(NoPathReason),
    /// An end ran out of the candidates fetched so far, and has more: which of them (start,
    /// goal) need the rest of theirs.
    NeedMore(bool, bool),
}

/// A route through the roadmap found by one round of a query.
struct Route {
    start_link: f64,
    goal_link: f64,
    cost: f64,
    nodes: Vec<NodeId>,
    edges: Vec<u32>,
}

impl Roadmap {
    /// Finds a path from `start` to `goal` through the roadmap, without changing it: start and
    /// goal links are temporary (the multi-query case).
    ///
    /// 1. Validates both ends (dimension, finite, in bounds, collision-free).
    /// 2. Tries the straight line from start to goal ([`DirectLine::Try`]).
    /// 3. Joins start and goal to their nearest valid nodes under the metric (up to
    ///    `max_candidates` each, nearest first, alternating ends), skipping nodes of a
    ///    component that end already reaches, until both reach a common component. Nodes
    ///    outside the bounds of `ctx.space` (which a roadmap from
    ///    [`from_parts`](Self::from_parts) or a file may have) are left out of the
    ///    candidates: the motion to one can be too long to check.
    /// 4. Searches that component with A*: edge weights are metric lengths, the heuristic is the
    ///    metric distance to the goal link, which is consistent (so the search is optimal)
    ///    because every metric of Table 5.1 obeys the triangle inequality. Invalid edges are
    ///    never used.
    /// 5. If the path uses [`EdgeState::Unchecked`] edges (Lazy PRM), checks them; when one is
    ///    in collision, marks it invalid and goes back to 3, until every edge of the path is
    ///    valid or there is no path. What was learned is forgotten: use
    ///    [`query_lazy`](Self::query_lazy) to keep it.
    ///
    /// # Errors
    /// [`QueryError`] for bad input: wrong dimension, non-finite, out of bounds
    /// (`StartInvalid`/`GoalInvalid`), in collision (`StartInCollision`/`GoalInCollision`), a
    /// workspace metric without a workspace map, invalid options.
    ///
    /// # Complexity
    /// Two k-nearest searches, at most `2 max_candidates` local-planner calls, and one A*
    /// (per round of step 5).
    pub fn query(
        &self,
        ctx: &PlanningContext<'_>,
        start: &[f64],
        goal: &[f64],
        options: &QueryOptions,
    ) -> Result<QueryOutcome, QueryError> {
        self.query_learning(ctx, start, goal, options, None, &mut Vec::new())
    }

    /// [`query`](Self::query) that gives up at `deadline`: its motion checks (the straight
    /// line, the joins of start and goal, a lazy path's unchecked edges) stop within
    /// [`LocalPlanner::check_motion_until`](crate::LocalPlanner::check_motion_until)'s
    /// granularity of it, and the answer is then [`NoPathReason::OutOfTime`]. A motion that
    /// finishes is never left out, so an answer found before the deadline is the one
    /// [`query`](Self::query) gives. `None`: no deadline, exactly [`query`](Self::query).
    ///
    /// # Errors
    /// As [`query`](Self::query).
    ///
    /// # Examples
    /// ```
    /// use prm_core::*;
    /// use std::time::{Duration, Instant};
    /// let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.02).unwrap();
    /// let checker = |q: &[f64]| !(q[0] > 4.5 && q[0] < 5.5 && !(q[1] > 4.0 && q[1] < 6.0));
    /// let local = StraightLine::new(&space, &checker);
    /// let ctx = PlanningContext { space: &space, checker: &checker, local_planner: &local, workspace: None };
    /// let opts = RoadmapOptions::default().with_samples(300);
    /// let roadmap = Roadmap::build(&ctx, &opts, &Termination::none(), &mut no_progress).unwrap();
    /// let later = Instant::now() + Duration::from_secs(60);
    /// let answer = roadmap
    ///     .query_until(&ctx, &[1.0, 1.0], &[9.0, 9.0], &QueryOptions::default(), Some(later))
    ///     .unwrap();
    /// assert!(answer.path().is_some());
    /// // a deadline already passed: the motion checks are not even started
    /// let past = Instant::now();
    /// let answer = roadmap
    ///     .query_until(&ctx, &[1.0, 1.0], &[9.0, 9.0], &QueryOptions::default(), Some(past))
    ///     .unwrap();
    /// assert!(answer.path().is_none());
    /// ```
    pub fn query_until(
        &self,
        ctx: &PlanningContext<'_>,
        start: &[f64],
        goal: &[f64],
        options: &QueryOptions,
        deadline: Option<std::time::Instant>,
    ) -> Result<QueryOutcome, QueryError> {
        self.query_learning(ctx, start, goal, options, deadline, &mut Vec::new())
    }

    /// The straight line from `start` to `goal` (keys `ks`, `kg`) as a solution of one
    /// motion check.
    fn straight(&self, start: &[f64], goal: &[f64], ks: &[f64], kg: &[f64]) -> Solution {
        let mut path =
            Path::from_configs(&[start, goal]).unwrap_or_else(|| unreachable_path(start));
        path.dedup();
        Solution {
            path,
            nodes: Vec::new(),
            cost: self.key_metric.distance(ks, kg),
            motion_checks: 1,
        }
    }

    /// The straight line from `start` to `goal` if it is free (checked until `deadline`;
    /// `None` when it collides or the deadline cut its check), for ends already validated
    /// ([`plan`](crate::plan) tries it before building: no query, no second check of the ends).
    pub(crate) fn straight_if_free(
        &self,
        ctx: &PlanningContext<'_>,
        start: &[f64],
        goal: &[f64],
        deadline: Option<std::time::Instant>,
    ) -> Result<Option<Solution>, QueryError> {
        let (ks, kg) = self.end_keys(ctx, start, goal)?;
        if motion_until(ctx, start, goal, deadline) != Some(true) {
            return Ok(None);
        }
        Ok(Some(self.straight(start, goal, &ks, &kg)))
    }

    /// The search keys of `start` and `goal` under the roadmap's metric (their workspace
    /// points for a workspace metric).
    fn end_keys(
        &self,
        ctx: &PlanningContext<'_>,
        start: &[f64],
        goal: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>), QueryError> {
        let distance = self.distance_fn(ctx).ok_or(QueryError::WorkspaceRequired {
            metric: self.options.metric,
        })?;
        if distance.key_len(ctx.space) != self.key_len() {
            return Err(QueryError::WorkspaceMismatch {
                roadmap: self.key_len(),
                map: distance.key_len(ctx.space),
            });
        }
        let mut ks = vec![0.0; self.key_len()];
        let mut kg = vec![0.0; self.key_len()];
        distance.key(start, &mut ks);
        distance.key(goal, &mut kg);
        Ok((ks, kg))
    }

    /// [`query_until`](Self::query_until), pushing the edge states it learned (`(edge index,
    /// state)`) to `learned`.
    pub(crate) fn query_learning(
        &self,
        ctx: &PlanningContext<'_>,
        start: &[f64],
        goal: &[f64],
        options: &QueryOptions,
        deadline: Option<std::time::Instant>,
        learned: &mut Vec<(u32, EdgeState)>,
    ) -> Result<QueryOutcome, QueryError> {
        options.validate()?;
        validate_ends(ctx, start, goal)?;
        if ctx.space.dof() != self.dof {
            return Err(QueryError::DimensionMismatch {
                roadmap: self.dof,
                space: ctx.space.dof(),
            });
        }
        let (ks, kg) = self.end_keys(ctx, start, goal)?;
        let mut checks = 0u64;
        if options.direct == DirectLine::Try {
            checks += 1;
            let Some(direct) = motion_until(ctx, start, goal, deadline) else {
                return Ok(QueryOutcome::NoPath {
                    reason: NoPathReason::OutOfTime,
                });
            };
            if direct {
                return Ok(QueryOutcome::Found(self.straight(start, goal, &ks, &kg)));
            }
        }
        if self.node_count() == 0 {
            return Ok(QueryOutcome::NoPath {
                reason: NoPathReason::EmptyRoadmap,
            });
        }
        let (mut cs, mut cg) = (Vec::new(), Vec::new());
        let fetch = |key: &[f64], k: usize, out: &mut Vec<Neighbor>| -> bool {
            self.index().nearest(self.keys(), key, k, None, out);
            let complete = k >= options.max_candidates || out.len() < k;
            // (a node outside the space's bounds, which a roadmap from parts or a file can
            // have, is never joined: the motion to a node at 1e15 is 10^16 samples long)
            out.retain(|c| !self.node_invalid(c.id) && ctx.space.contains(self.node(NodeId(c.id))));
            complete
        };
        let first = options.max_candidates.min(FIRST_CANDIDATES);
        let mut complete_s = fetch(&ks, first, &mut cs);
        let mut complete_g = fetch(&kg, first, &mut cg);
        let mut links_s = vec![None; cs.len()];
        let mut links_g = vec![None; cg.len()];
        // copies made only once a lazy round finds an invalid edge
        let mut states: Option<Vec<EdgeState>> = None;
        let mut comps: Option<Components> = None;
        // edges found invalid by this query, sorted (the search skips them)
        let mut blocked: Vec<u32> = Vec::new();
        let mut ok = Vec::new();
        loop {
            let st = states.as_deref().unwrap_or(&self.edge_states);
            let cp = comps.as_ref().unwrap_or(&self.components);
            let ends = (
                (&cs[..], &mut links_s[..], complete_s),
                (&cg[..], &mut links_g[..], complete_g),
            );
            let route = match self.join_and_search(
                ctx,
                start,
                goal,
                ends,
                cp,
                &blocked,
                (&mut checks, deadline),
                options.heuristic,
            ) {
                Ok(r) => r,
                Err(JoinStop::NoPath(reason)) => return Ok(QueryOutcome::NoPath { reason }),
                Err(JoinStop::NeedMore(more_s, more_g)) => {
                    // all candidates of the ends that ran out (the other end may never need
                    // its rest: a search for all of them costs about 1.6 of the first); the
                    // answers so far are kept (a prefix)
                    for (key, list, links, complete, more) in [
                        (&ks, &mut cs, &mut links_s, &mut complete_s, more_s),
                        (&kg, &mut cg, &mut links_g, &mut complete_g, more_g),
                    ] {
                        if more && !*complete {
                            *complete = fetch(key, options.max_candidates, list);
                            links.resize(list.len(), None);
                        }
                    }
                    continue;
                }
            };
            let unchecked: Vec<u32> = route
                .edges
                .iter()
                .copied()
                .filter(|&e| st.get(e as usize) == Some(&EdgeState::Unchecked))
                .collect();
            if !unchecked.is_empty() {
                let pairs: Vec<(u32, u32)> = unchecked
                    .iter()
                    .map(|&e| {
                        let x = self.edge(e);
                        (x.a, x.b)
                    })
                    .collect();
                super::build::check_pairs_until(
                    ctx,
                    &self.configs,
                    self.dof,
                    &pairs,
                    &mut ok,
                    deadline,
                );
                checks += ok.len() as u64;
                // (what was checked before the deadline is learned all the same)
                let out_of_time = ok.len() < pairs.len();
                let st = states.get_or_insert_with(|| self.edge_states.clone());
                let mut any_blocked = false;
                for (&e, &valid) in unchecked.iter().zip(&ok) {
                    let state = if valid {
                        EdgeState::Valid
                    } else {
                        EdgeState::Invalid
                    };
                    st[e as usize] = state;
                    learned.push((e, state));
                    if !valid {
                        any_blocked = true;
                        if let Err(at) = blocked.binary_search(&e) {
                            blocked.insert(at, e);
                        }
                    }
                }
                if out_of_time {
                    return Ok(QueryOutcome::NoPath {
                        reason: NoPathReason::OutOfTime,
                    });
                }
                if any_blocked {
                    comps = Some(super::components_of(
                        self.node_count(),
                        self.raw_edges(),
                        st,
                    ));
                    continue;
                }
            }
            let mut path = Path::from_configs(&[start]).unwrap_or_else(|| unreachable_path(start));
            for &n in &route.nodes {
                path.push(self.node(n));
            }
            path.push(goal);
            path.dedup();
            return Ok(QueryOutcome::Found(Solution {
                path,
                nodes: route.nodes,
                cost: route.start_link + route.cost + route.goal_link,
                motion_checks: checks,
            }));
        }
    }

    /// Steps 3 and 4 of [`query`](Self::query) with the given components, skipping the
    /// `blocked` edges (sorted ids).
    #[allow(clippy::too_many_arguments)]
    fn join_and_search(
        &self,
        ctx: &PlanningContext<'_>,
        start: &[f64],
        goal: &[f64],
        ((cs, links_s, complete_s), (cg, links_g, complete_g)): Ends<'_>,
        comps: &Components,
        blocked: &[u32],
        (checks, deadline): (&mut u64, Option<std::time::Instant>),
        heuristic: Heuristic,
    ) -> Result<Route, JoinStop> {
        let mut s = End {
            is_start: true,
            complete: complete_s,
            candidates: cs,
            links: links_s,
            next: 0,
            reached: Vec::new(),
            tried: 0,
        };
        let mut g = End {
            is_start: false,
            complete: complete_g,
            candidates: cg,
            links: links_g,
            next: 0,
            reached: Vec::new(),
            tried: 0,
        };
        let mut meet: Option<((u32, f64), (u32, f64))> = None;
        let mut start_side = true;
        while meet.is_none() && !(s.exhausted() && g.exhausted()) {
            let more_s = s.exhausted() && !s.complete;
            let more_g = g.exhausted() && !g.complete;
            if more_s || more_g {
                return Err(JoinStop::NeedMore(more_s, more_g));
            }
            let (this, other) = if start_side {
                (&mut s, &g)
            } else {
                (&mut g, &s)
            };
            start_side = !start_side;
            // next candidate of a component this end does not reach yet
            while let Some(c) = this.candidates.get(this.next) {
                let slot = this.next;
                this.next += 1;
                let comp = comps.find(c.id);
                if this.reached.iter().any(|r| r.0 == comp) {
                    continue;
                }
                this.tried += 1;
                let ok = match this.links[slot] {
                    Some(ok) => ok,
                    None => {
                        *checks += 1;
                        let q = self.node(NodeId(c.id));
                        let (a, b) = if this.is_start { (start, q) } else { (q, goal) };
                        let Some(ok) = motion_until(ctx, a, b, deadline) else {
                            return Err(JoinStop::NoPath(NoPathReason::OutOfTime));
                        };
                        this.links[slot] = Some(ok);
                        ok
                    }
                };
                if ok {
                    this.reached.push((comp, c.id, c.distance));
                    if let Some(o) = other.reached.iter().find(|r| r.0 == comp) {
                        let mine = (c.id, c.distance);
                        let theirs = (o.1, o.2);
                        meet = Some(if this.is_start {
                            (mine, theirs)
                        } else {
                            (theirs, mine)
                        });
                    }
                    break;
                }
            }
        }
        let Some(((sn, sd), (gn, gd))) = meet else {
            return Err(JoinStop::NoPath(if s.reached.is_empty() {
                NoPathReason::StartUnreachable { tried: s.tried }
            } else if g.reached.is_empty() {
                NoPathReason::GoalUnreachable { tried: g.tried }
            } else {
                NoPathReason::DifferentComponents {
                    // (an invalid node has no usable edge: a component of its own)
                    nodes: self.node_count() - self.invalid_node_count(),
                    components: comps.count().saturating_sub(self.invalid_node_count()),
                }
            }));
        };
        // sn and gn share a component, so the search finds a route; answer honestly anyway
        let (cost, nodes, edges) =
            self.search_with(sn, gn, comps, blocked, heuristic)
                .ok_or(JoinStop::NoPath(NoPathReason::DifferentComponents {
                    nodes: self.node_count(),
                    components: comps.count(),
                }))?;
        Ok(Route {
            start_link: sd,
            goal_link: gd,
            cost,
            nodes,
            edges,
        })
    }

    /// A shortest route from node `a` to node `b`: the cost and the nodes passed (both ends
    /// included), over the edges that are not [`EdgeState::Invalid`] (unchecked edges are
    /// used as if valid), with the default [`Heuristic::Auto`]: a bidirectional search on the
    /// roadmap's contraction hierarchy if [`prepare_queries`](Self::prepare_queries) made one
    /// (its cost summed along the route's edges from `a`, as A* sums it), else A* with
    /// landmarks, from one end or from both (see [`Heuristic::Landmarks`]; the cost summed
    /// the same way).
    ///
    /// With [`search_with_heuristic`](Self::search_with_heuristic) and the A* heuristics:
    /// edge costs are the stored metric lengths. The heuristic is the larger of the metric
    /// distance to `b` (consistent by the triangle inequality, as edges are straight segments)
    /// and the landmark bound (ALT, see [`landmarks`](super::landmarks); the landmark bound
    /// alone with 64 landmarks or more, above three dimensions), so the first time `b`
    /// is settled its cost is optimal: the same cost as Dijkstra's algorithm. Dense arrays
    /// indexed by node id (kept per thread between searches) and a binary heap with ties
    /// broken by node id, so the result is deterministic.
    ///
    /// With landmarks, the first search after a change that can shorten graph distances
    /// computes the landmark table ([`landmarks`](Self::landmarks)).
    ///
    /// # Complexity
    /// `O((V + E) log V)` in the nodes and edges explored: a few hundred for the hierarchy on
    /// the roadmaps of 2-D and 3-D scenes; the landmarks keep A* close to the nodes near a
    /// shortest path.
    pub fn search(&self, a: u32, b: u32) -> Option<(f64, Vec<NodeId>)> {
        self.search_with_heuristic(a, b, Heuristic::Auto)
    }

    /// [`search`](Self::search) with the given heuristic (for comparisons: every heuristic
    /// gives the optimal cost; [`Heuristic::Landmarks`] explores the fewest nodes).
    pub fn search_with_heuristic(
        &self,
        a: u32,
        b: u32,
        heuristic: Heuristic,
    ) -> Option<(f64, Vec<NodeId>)> {
        self.search_with(a, b, &self.components, &[], heuristic)
            .map(|(c, n, _)| (c, n))
    }

    /// [`search`](Self::search) with the given components, skipping the `blocked` edges
    /// (sorted ids; a lazy query's edges found invalid); also returns the edge indices
    /// passed when the roadmap has unchecked edges (an empty list otherwise).
    ///
    /// Blocking edges only lengthens distances, so the landmark table stays a lower bound.
    pub(crate) fn search_with(
        &self,
        a: u32,
        b: u32,
        comps: &Components,
        blocked: &[u32],
        heuristic: Heuristic,
    ) -> Option<(f64, Vec<NodeId>, Vec<u32>)> {
        let n = self.node_count();
        if a as usize >= n || b as usize >= n || !comps.same(a, b) {
            return None;
        }
        let index = self.search_index();
        let adjacency = self.adjacency();
        // the hierarchy holds the distances of all usable edges: a lazy round that blocked
        // some goes on with landmarks (blocking only lengthens distances, so they still bound)
        let hierarchy = match heuristic {
            Heuristic::Auto => self.hierarchy_if_ready(),
            Heuristic::Hierarchy => self.hierarchy(),
            _ => None,
        };
        if let Some(h) = hierarchy.filter(|_| blocked.is_empty())
            && let Some(found) = self.search_hierarchy(h, index, adjacency, a, b)
        {
            return Some(found);
        }
        // (a and b share a component: a hierarchy that finds no route, which only a doctored
        // file can give, is passed over for A*)
        let heuristic = match heuristic {
            Heuristic::Auto | Heuristic::Hierarchy => Heuristic::Landmarks,
            h => h,
        };
        let table = match heuristic {
            Heuristic::Landmarks => Some(self.landmarks()),
            _ => None,
        };
        if let (Heuristic::Landmarks, Some(table)) = (heuristic, table)
            && *table
                .bidirectional
                .get_or_init(|| self.bidirectional_pays(table))
        {
            let run = |s: &mut bidir::Scratch| {
                let job = Bidirectional {
                    index,
                    adjacency,
                    a: index.rank(a),
                    b: index.rank(b),
                    blocked,
                    table,
                    scratch: s,
                };
                with_distance(self.key_metric, self.key_len, job)
            };
            return BIDIR_SCRATCH
                .try_with(|cell| match cell.try_borrow_mut() {
                    Ok(mut s) => run(&mut s),
                    Err(_) => run(&mut bidir::Scratch::default()),
                })
                .unwrap_or_else(|_| run(&mut bidir::Scratch::default()));
        }
        let run = |s: &mut Scratch| {
            let job = Astar {
                index,
                adjacency,
                a: index.rank(a),
                b: index.rank(b),
                blocked,
                heuristic,
                table,
                scratch: s,
            };
            with_distance(self.key_metric, self.key_len, job)
        };
        SCRATCH
            .try_with(|cell| match cell.try_borrow_mut() {
                Ok(mut s) => run(&mut s),
                Err(_) => run(&mut Scratch::default()),
            })
            .unwrap_or_else(|_| run(&mut Scratch::default()))
    }
}

impl Roadmap {
    /// [`search_with`](Self::search_with) on the contraction hierarchy (no blocked edges).
    fn search_hierarchy(
        &self,
        hierarchy: &hierarchy::Hierarchy,
        index: &SearchIndex,
        adjacency: &Adjacency,
        a: u32,
        b: u32,
    ) -> Option<(f64, Vec<NodeId>, Vec<u32>)> {
        let ends = (index.rank(a), index.rank(b));
        let route = |s: &mut hierarchy::Scratch| hierarchy.route(index, adjacency, ends, s);
        let route = HIERARCHY_SCRATCH
            .try_with(|cell| match cell.try_borrow_mut() {
                Ok(mut s) => route(&mut s),
                Err(_) => route(&mut Default::default()),
            })
            .unwrap_or_else(|_| route(&mut Default::default()))?;
        // the cost summed from the start, as A* sums it
        let cost = route.iter().fold(0.0, |c, &(_, w)| c + w);
        let nodes = route.iter().map(|&(s, _)| NodeId(index.node(s))).collect();
        let edges = match adjacency.ids() {
            Some(ids) => route
                .windows(2)
                .map(|p| {
                    let (u, v) = (p[0].0, p[1].0);
                    // the lightest usable edge u-v (the one the hierarchy kept), lowest id;
                    // every route step is one, as the hierarchy is made of them
                    adjacency
                        .range(u)
                        .filter(|&slot| adjacency.to()[slot] == v)
                        .map(|slot| (adjacency.weight(index, slot, u), ids[slot]))
                        .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)))
                        .map_or(u32::MAX, |(_, id)| id)
                })
                .collect(),
            None => Vec::new(),
        };
        Some((cost, nodes, edges))
    }
}

impl Roadmap {
    /// Whether searches on `h` do less work than A* with the landmarks `table`: the arcs
    /// both relax over [`hierarchy::TRIAL_QUERIES`] seeded pairs of nodes of one component
    /// (deterministic counts, whatever the machine), the hierarchy's no more than A*'s.
    pub(crate) fn hierarchy_pays(&self, h: &hierarchy::Hierarchy, table: &Landmarks) -> bool {
        let index = self.search_index();
        let adjacency = self.adjacency();
        if index.len() < 2 {
            return true;
        }
        let (mut ch, mut alt) = (0u64, 0u64);
        let mut hs = hierarchy::Scratch::default();
        let mut s = Scratch::default();
        for (ra, rb) in self.trial_pairs(0x0c0a_11ed, hierarchy::TRIAL_QUERIES) {
            h.route(index, adjacency, (ra, rb), &mut hs);
            ch += hs.relaxed;
            alt += self.trial_astar(table, (ra, rb), &mut s);
        }
        // kept only if its searches relax no more arcs than A*: since the hierarchy reads its
        // edges from the adjacency (a level and a distance each), an arc of it costs about as
        // much as an edge of A*, or more. Measured (thirteenth session, 2,000 random queries
        // of the narrow passage's 10^4-node roadmap, seed 0): with 1.3-1.6 times A*'s arcs in
        // the trial, kept by the factor 2 used before, the median query took 62 µs on the
        // hierarchy against 30 µs with A* (its worst 0.35 against 1.4-2.8 ms); the maze's
        // trial relaxes 0.15 times A*'s arcs, and its queries are 5-15 times faster on it
        ch <= alt
    }
}

impl Roadmap {
    /// Whether the bidirectional search (`bidir.rs`) does less work than A* with the
    /// landmarks `table`, over [`BIDIRECTIONAL_TRIAL_QUERIES`] seeded pairs of nodes of one
    /// component (deterministic counts, whatever the machine): the arcs it relaxes, weighed
    /// by [`BIDIRECTIONAL_ARC_COST`], fewer than A*'s. Made once per landmark table, by the
    /// first search that uses it.
    pub(crate) fn bidirectional_pays(&self, table: &Landmarks) -> bool {
        let index = self.search_index();
        let adjacency = self.adjacency();
        if index.len() < 2 {
            return false;
        }
        let (mut both, mut one) = (0u64, 0u64);
        let mut bs = bidir::Scratch::default();
        let mut s = Scratch::default();
        for (a, b) in self.trial_pairs(0x0b1d_1e57, BIDIRECTIONAL_TRIAL_QUERIES) {
            let job = Bidirectional {
                index,
                adjacency,
                a,
                b,
                blocked: &[],
                table,
                scratch: &mut bs,
            };
            with_distance(self.key_metric, self.key_len, job);
            both += bs.relaxed;
            one += self.trial_astar(table, (a, b), &mut s);
        }
        (both as f64) * BIDIRECTIONAL_ARC_COST < one as f64
    }

    /// Up to `count` pairs of distinct nodes of one component (search ids), drawn with the
    /// given `seed` (at most `8 count` draws), for the trials of the query searches.
    fn trial_pairs(&self, seed: u64, count: usize) -> Vec<(u32, u32)> {
        use rand::{Rng, SeedableRng};
        let index = self.search_index();
        let n = index.len() as u32;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut pairs = Vec::with_capacity(count);
        for _ in 0..count * 8 {
            if pairs.len() == count || n < 2 {
                break;
            }
            let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
            if a != b && self.components.same(a, b) {
                pairs.push((index.rank(a), index.rank(b)));
            }
        }
        pairs
    }

    /// The arcs A* with the landmarks `table` relaxes from search id `a` to `b`.
    fn trial_astar(&self, table: &Landmarks, (a, b): (u32, u32), s: &mut Scratch) -> u64 {
        let job = Astar {
            index: self.search_index(),
            adjacency: self.adjacency(),
            a,
            b,
            blocked: &[],
            heuristic: Heuristic::Landmarks,
            table: Some(table),
            scratch: s,
        };
        with_distance(self.key_metric, self.key_len, job);
        s.relaxed
    }
}

/// What an arc relaxed by the bidirectional search costs against one relaxed by A*: it
/// computes two bounds for each node it reaches, and keeps two heaps. Measured on the scene
/// query of the 10⁴-sample maze roadmap (20 against 15.6 ns an arc; `docs/benchmarks.md`,
/// "Eighteenth session"); on the shipped scenes the trial then picks the faster search.
const BIDIRECTIONAL_ARC_COST: f64 = 1.3;

/// Node pairs of [`Roadmap::bidirectional_pays`]: few, since the first search with a new
/// landmark table pays for them (about 2.5 ms on the 10⁴-sample maze roadmap, up to 80 ms on
/// 5·10⁴-node serpentine mazes, whose random pairs are long), but not fewer: with 4, the
/// maze's pairs happened to favour A* (short pairs do) and the maze lost its faster search.
/// Where it matters the two searches' work differs by far more than 8 pairs vary (half the
/// arcs on the maze, more than 1.15 times on the other shipped scenes).
const BIDIRECTIONAL_TRIAL_QUERIES: usize = 8;

/// One A* search of [`Roadmap::search_with`] on the search index (`a` and `b` are search
/// ids) with reusable scratch arrays.
struct Astar<'a> {
    index: &'a SearchIndex,
    adjacency: &'a Adjacency,
    a: u32,
    b: u32,
    blocked: &'a [u32],
    heuristic: Heuristic,
    table: Option<&'a Landmarks>,
    scratch: &'a mut Scratch,
}

impl WithDistance for Astar<'_> {
    type Output = Option<(f64, Vec<NodeId>, Vec<u32>)>;

    fn run<D: Fn(&[f64], &[f64]) -> f64 + Copy + Sync>(self, distance: D) -> Self::Output {
        let Astar {
            index,
            adjacency,
            a,
            b,
            blocked,
            heuristic,
            table,
            scratch: s,
        } = self;
        s.reset(index.len());
        let goal_key = index.key(b);
        let goal_row = table.map_or(&[][..], |t| t.row(b));
        // stored weights below the metric lengths: the metric distance is no bound
        let metric = adjacency.metric_bounds();
        // A table of HIGH_DIMENSION_LANDMARKS or more (made for more than three dimensions)
        // bounds almost every node above the metric distance, which then costs a high-
        // dimensional distance per reached node for little: 8-9 % fewer instructions per search
        // without it on the 7-D roadmaps (docs/benchmarks.md, "Sixth session"); with fewer
        // landmarks (2-D, 3-D) the two bounds are kept, their maximum (measured neutral there).
        let landmarks_only = table.is_some_and(|t| t.count() >= HIGH_DIMENSION_LANDMARKS);
        let h = |v: u32| -> f64 {
            match heuristic {
                Heuristic::Zero => 0.0,
                Heuristic::Metric if !metric => 0.0,
                Heuristic::Metric => distance(index.key(v), goal_key),
                Heuristic::Landmarks | Heuristic::Auto | Heuristic::Hierarchy if !metric => {
                    table.map_or(0.0, |t| t.bound(t.row(v), goal_row))
                }
                // (the hierarchy is searched before A*; treated as landmarks if it gets here)
                Heuristic::Landmarks | Heuristic::Auto | Heuristic::Hierarchy => {
                    if let (true, Some(t)) = (landmarks_only, table) {
                        return t.bound(t.row(v), goal_row);
                    }
                    let m = distance(index.key(v), goal_key);
                    table.map_or(m, |t| m.max(t.bound(t.row(v), goal_row)))
                }
            }
        };
        let to = adjacency.to();
        let ids = adjacency.ids();
        s.visit(a as usize, 0.0, u32::MAX, u32::MAX);
        // ties are broken by node id, so the answer does not depend on the search order
        s.open.push(Reverse(Entry::new(h(a), index.node(a), a)));
        while let Some(Reverse(top)) = s.open.pop() {
            let u = top.id();
            let ui = u as usize;
            if s.at[ui].closed {
                continue;
            }
            if u == b {
                let mut route = vec![NodeId(index.node(b))];
                let mut edges = Vec::new();
                let mut x = b;
                while x != a {
                    if let Some(ids) = ids {
                        edges.push(ids[s.at[x as usize].parent_slot as usize]);
                    }
                    x = s.at[x as usize].parent;
                    route.push(NodeId(index.node(x)));
                }
                route.reverse();
                edges.reverse();
                return Some((s.at[ui].g, route, edges));
            }
            s.at[ui].closed = true;
            let gu = s.at[ui].g;
            s.relaxed += adjacency.range(u).len() as u64;
            for slot in adjacency.range(u) {
                if let (false, Some(ids)) = (blocked.is_empty(), ids)
                    && blocked.binary_search(&ids[slot]).is_ok()
                {
                    continue;
                }
                let to_s = to[slot];
                let v = to_s as usize;
                let gv = gu + adjacency.weight_with(index, slot, u, distance);
                let seen = s.seen(v);
                if !seen || gv < s.at[v].g {
                    // a closed node is reopened if it improves (never with a consistent
                    // heuristic, kept so that rounding in the bounds cannot cost optimality)
                    let hv = if seen { s.at[v].h } else { h(to_s) };
                    s.visit(v, gv, u, slot as u32);
                    s.at[v].h = hv;
                    s.open
                        .push(Reverse(Entry::new(gv + hv, index.node(to_s), to_s)));
                }
            }
        }
        None
    }
}

thread_local! {
    /// Arrays of the hierarchy searches of one thread (results never depend on them).
    static HIERARCHY_SCRATCH: RefCell<hierarchy::Scratch> = RefCell::new(Default::default());
}

thread_local! {
    /// Search arrays reused by the queries of one thread (results never depend on them).
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

thread_local! {
    /// Arrays of the bidirectional searches of one thread (results never depend on them).
    static BIDIR_SCRATCH: RefCell<bidir::Scratch> = RefCell::new(Default::default());
}

/// The search state of one node, valid when `stamp` equals the search's generation. One
/// record per node (not one array per field), so that reaching a node touches one cache line.
#[derive(Clone, Copy, Default)]
struct NodeSearch {
    g: f64,
    h: f64,
    stamp: u32,
    parent: u32,
    parent_slot: u32,
    closed: bool,
}

/// Dense per-node search state (by search id), so that a search costs nothing for the nodes
/// it does not reach.
#[derive(Default)]
struct Scratch {
    generation: u32,
    at: Vec<NodeSearch>,
    /// `f`, then node id, then search id.
    open: BinaryHeap<Reverse<Entry>>,
    /// Edges relaxed by the last search (how much work it was).
    relaxed: u64,
}

impl Scratch {
    fn reset(&mut self, n: usize) {
        self.open.clear();
        self.relaxed = 0;
        if self.at.len() < n {
            self.at.resize(n, NodeSearch::default());
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.at.iter_mut().for_each(|x| x.stamp = 0);
            self.generation = 1;
        }
    }

    #[inline]
    fn seen(&self, v: usize) -> bool {
        self.at[v].stamp == self.generation
    }

    /// Records `v` as reached with cost `g` from `parent` over the half-edge at `slot` of the
    /// adjacency (open, not closed).
    #[inline]
    fn visit(&mut self, v: usize, g: f64, parent: u32, slot: u32) {
        let x = &mut self.at[v];
        x.stamp = self.generation;
        x.g = g;
        x.parent = parent;
        x.parent_slot = slot;
        x.closed = false;
    }
}

/// A one-point path for `q`; only reached if `q` is empty, which validation excludes.
/// Whether the local planner accepts the motion from `a` to `b`; `None` when `deadline` had
/// passed before the check (which is then not started) or interrupted it.
fn motion_until(
    ctx: &PlanningContext<'_>,
    a: &[f64],
    b: &[f64],
    deadline: Option<std::time::Instant>,
) -> Option<bool> {
    if deadline.is_some_and(|d| std::time::Instant::now() >= d) {
        return None;
    }
    crate::validity::check_motion_by(ctx.local_planner, a, b, deadline).map(|m| m.is_valid())
}

fn unreachable_path(q: &[f64]) -> Path {
    Path::from_flat(q.len().max(1), vec![0.0; q.len().max(1)]).unwrap_or_else(|| {
        // dof >= 1 and one point: from_flat cannot fail
        Path::from_flat(1, vec![0.0]).expect("a one-point path is valid")
    })
}

/// Checks start and goal: shape, bounds, collision.
pub(crate) fn validate_ends(
    ctx: &PlanningContext<'_>,
    start: &[f64],
    goal: &[f64],
) -> Result<(), QueryError> {
    ctx.space.check(start).map_err(QueryError::StartInvalid)?;
    ctx.space.check(goal).map_err(QueryError::GoalInvalid)?;
    if !ctx.checker.is_valid(start) {
        return Err(QueryError::StartInCollision);
    }
    if !ctx.checker.is_valid(goal) {
        return Err(QueryError::GoalInCollision);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn search_is_optimal_like_dijkstra() {
        let r = super::super::test_roadmaps::wall(400, 6);
        use petgraph::graph::{NodeIndex, UnGraph};
        let mut g = UnGraph::<(), f64>::with_capacity(r.node_count(), r.edge_count());
        for _ in 0..r.node_count() {
            g.add_node(());
        }
        for (a, b, w) in r.edges() {
            g.add_edge(NodeIndex::new(a.index()), NodeIndex::new(b.index()), w);
        }
        let dist = petgraph::algo::dijkstra(&g, NodeIndex::new(0), None, |e| *e.weight());
        for b in (0..400u32).step_by(7) {
            match (r.search(0, b), dist.get(&NodeIndex::new(b as usize))) {
                (Some((c, route)), Some(&d)) => {
                    assert!((c - d).abs() < 1e-9, "{c} vs {d}");
                    let along: f64 = route.windows(2).map(|w| r.distance(w[0], w[1])).sum();
                    assert!((along - c).abs() < 1e-9);
                    assert_eq!((route[0], *route.last().unwrap()), (NodeId(0), NodeId(b)));
                }
                (None, None) => {}
                (x, y) => panic!("search {x:?} vs dijkstra {y:?}"),
            }
        }
    }
}
