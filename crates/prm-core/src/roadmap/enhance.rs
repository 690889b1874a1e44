//! Enhancement (textbook §5.5.3): joining the components of a roadmap.
//!
//! Three methods, run in this order by [`Roadmap::enhance`]:
//! 1. connect each smaller component to the largest, from its nodes closest to the largest;
//! 2. pick nodes at random, biased to nodes with few neighbours (weight `1 / (1 + degree)`),
//!    and try to connect them to nearby nodes of other components;
//! 3. sample new nodes around nodes with few neighbours (Gaussian, with a standard deviation
//!    that adapts to the collision rate) and connect them like built nodes.
//!
//! Where the straight line between two components collides, methods 1 and 2 try a randomized
//! potential field planner (RPP, the chapter's "more sophisticated planner"), and keep the
//! collision-free polyline it finds as new nodes and edges.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::PlanningContext;
use crate::control::{Control, Phase, Progress, Reporter, StopReason, Termination};
use crate::error::BuildRoadmapError;
use crate::metric::Distance;
use crate::neighbors::{NearestNeighbors, Neighbor};
use crate::options::EnhanceOptions;
use crate::path::euclid;
use crate::sampling::{NearNode, Sampler, default_sigma, sample_rng, stream};
use crate::validity::check_motion_by;

use super::{NodeId, Roadmap};

/// What one [`Roadmap::enhance`] call did.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct EnhanceReport {
    /// Components before the call.
    pub components_before: usize,
    /// Components after the call.
    pub components_after: usize,
    /// Components merged into others by method 1 (smaller components to the largest).
    pub largest_merges: usize,
    /// Components merged by method 2 (degree-biased random candidates).
    pub random_merges: usize,
    /// Components merged by method 3 (near-node sampling).
    pub near_node_merges: usize,
    /// Nodes added (potential-field waypoints and near-node samples).
    pub nodes_added: usize,
    /// Edges added.
    pub edges_added: usize,
    /// Near-node samples drawn (valid or not).
    pub samples_drawn: u64,
    /// Potential-field attempts made.
    pub rpp_attempts: usize,
    /// Potential-field attempts that joined their two nodes.
    pub rpp_successes: usize,
    /// Local-planner calls made.
    pub motion_checks: u64,
    /// Why the call stopped early, if it did.
    pub stopped: Option<StopReason>,
}

impl EnhanceReport {
    /// Components merged by all three methods.
    pub fn merges(&self) -> usize {
        self.largest_merges + self.random_merges + self.near_node_merges
    }
}

/// State of one enhancement call.
struct Run<'c, 'r> {
    ctx: &'c PlanningContext<'c>,
    distance: Distance<'c>,
    opts: &'c EnhanceOptions,
    rng: ChaCha8Rng,
    report: EnhanceReport,
    termination: &'c Termination,
    reporter: Reporter<'r>,
    done: u64,
    rpp_left: usize,
}

impl Roadmap {
    /// Enhances the roadmap with the three methods of textbook §5.5.3, to join as many
    /// components as possible:
    /// 1. connect each smaller component to the largest, trying the `closest_pairs` closest
    ///    node pairs between them;
    /// 2. pick `random_fraction * n` nodes at random with weight `1 / (1 + degree)` and try
    ///    to connect each to its nearest nodes of `random_targets` other components;
    /// 3. draw `near_node_fraction * n` samples around nodes picked the same way (Gaussian,
    ///    standard deviation shrinking after collisions and growing after free samples) and
    ///    connect them like built nodes.
    ///
    /// Where the straight line between two components collides, methods 1 and 2 try a
    /// randomized potential field planner and keep the polyline it finds as nodes and edges.
    ///
    /// Deterministic: the random choices of the `r`-th call on a roadmap come from
    /// `(seed, r)`.
    ///
    /// `termination` stops the work between steps; a call made after its deadline does
    /// nothing and is not counted as a round. The samples of method 3 count against
    /// its sample budget. Under a deadline method 3 draws and connects its samples in chunks
    /// of 1024, a chunk started only if it fits the time left (one chunk up to 1024 samples,
    /// as without a deadline); the nodes of a chunk the deadline interrupts while drawing
    /// are dropped, and a deadline that passes while a chunk's motions are checked ends the
    /// checks (its later nodes keep only the edges the earlier ones made to them, as in
    /// [`grow`](Roadmap::grow)).
    ///
    /// # Errors
    /// [`BuildRoadmapError::Options`] for invalid options; `DimensionMismatch`,
    /// `WorkspaceRequired` and `WorkspaceMismatch` when the context does not fit the roadmap;
    /// `NodeOutOfBounds` when a usable node lies outside the space.
    pub fn enhance(
        &mut self,
        ctx: &PlanningContext<'_>,
        options: &EnhanceOptions,
        termination: &Termination,
        progress: &mut dyn FnMut(Progress) -> Control,
    ) -> Result<EnhanceReport, BuildRoadmapError> {
        options.validate()?;
        let distance = self.check_context_and_nodes(ctx)?;
        if termination.timed_out() {
            // nothing is done, and no round is counted (the next call draws what this one
            // would have drawn)
            let c = self.component_count();
            return Ok(EnhanceReport {
                components_before: c,
                components_after: c,
                stopped: Some(StopReason::Timeout),
                ..EnhanceReport::default()
            });
        }
        let round = self.next_enhance_round();
        let n = self.node_count();
        let random_count = (options.random_fraction * n as f64).ceil() as usize;
        let near_count = (options.near_node_fraction * n as f64).ceil() as usize;
        let most = n as u64 + near_count as u64;
        if most > super::MAX_NODES {
            return Err(BuildRoadmapError::TooManyNodes {
                nodes: most,
                max: super::MAX_NODES,
            });
        }
        let total = (self.component_count() + random_count + near_count) as u64;
        let mut run = Run {
            ctx,
            distance,
            opts: options,
            rng: sample_rng(self.options.seed, stream::ENHANCE, round),
            report: EnhanceReport {
                components_before: self.component_count(),
                ..EnhanceReport::default()
            },
            termination,
            reporter: Reporter::new(progress, Phase::Enhancing, total),
            done: 0,
            rpp_left: options.rpp_max_attempts,
        };
        if n > 0 {
            if options.closest_pairs > 0 && self.component_count() > 1 {
                let roots = self.roots();
                self.connect_to_largest(&mut run);
                run.report.largest_merges = self.merged(&roots);
            }
            if random_count > 0 && self.component_count() > 1 && run.reporter.stopped().is_none() {
                let roots = self.roots();
                self.connect_random(&mut run, random_count);
                run.report.random_merges = self.merged(&roots);
            }
            if near_count > 0 && run.reporter.stopped().is_none() {
                let roots = self.roots();
                self.near_node(&mut run, near_count);
                run.report.near_node_merges = self.merged(&roots);
            }
        }
        run.report.components_after = self.component_count();
        run.report.stopped = run.reporter.stopped();
        self.shrink();
        Ok(run.report)
    }

    /// One representative per component (invalid nodes, each alone, are in none).
    fn roots(&self) -> Vec<u32> {
        let c = self.components_ref();
        (0..self.node_count() as u32)
            .filter(|&i| c.find(i) == i && !self.node_invalid(i))
            .collect()
    }

    /// How many of the components represented by `roots` were merged into another.
    fn merged(&self, roots: &[u32]) -> usize {
        let c = self.components_ref();
        let mut now: Vec<u32> = roots.iter().map(|&r| c.find(r)).collect();
        now.sort_unstable();
        now.dedup();
        roots.len() - now.len()
    }

    fn tick(&self, run: &mut Run<'_, '_>) -> bool {
        run.done += 1;
        run.reporter.tick(run.done, run.termination)
    }

    /// Method 1: each smaller component to the largest.
    fn connect_to_largest(&mut self, run: &mut Run<'_, '_>) {
        let groups = self.valid_groups();
        let Some(largest) = groups.first() else {
            return;
        };
        let root = largest[0];
        let mut hits = Vec::new();
        let mut pairs: Vec<(f64, u32, u32)> = Vec::new();
        for small in groups.iter().skip(1).take(run.opts.max_components) {
            if self.tick(run) {
                return;
            }
            if self.components_ref().same(small[0], root) {
                continue;
            }
            // closest pairs (u in small, v in the largest), found with growing k-nearest searches
            pairs.clear();
            let stride = small.len().div_ceil(32).max(1);
            for &u in small.iter().step_by(stride) {
                let key = self.key(u).to_vec();
                let mut k = 16usize;
                loop {
                    self.index()
                        .nearest(self.keys(), &key, k, Some(u), &mut hits);
                    let before = pairs.len();
                    pairs.extend(
                        hits.iter()
                            .filter(|h| self.components_ref().same(h.id, root))
                            .take(run.opts.closest_pairs)
                            .map(|h| (h.distance, u, h.id)),
                    );
                    if pairs.len() > before || hits.len() < k || k >= 1024 {
                        break;
                    }
                    k *= 4;
                }
            }
            if pairs.is_empty() {
                // the largest component is far away: scan it
                for &u in small.iter().step_by(stride) {
                    let ku = self.key(u);
                    for &v in largest {
                        pairs.push((self.key_metric.distance(ku, self.key(v)), u, v));
                    }
                }
            }
            pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
            pairs.dedup_by(|a, b| a.1 == b.1 && a.2 == b.2);
            let tries: Vec<(u32, u32)> = pairs
                .iter()
                .take(run.opts.closest_pairs)
                .map(|p| (p.1, p.2))
                .collect();
            self.try_join(run, &tries);
        }
    }

    /// Tries the pairs in order, straight line first then the potential field planner, until
    /// one joins its two components. Returns whether one did.
    fn try_join(&mut self, run: &mut Run<'_, '_>, pairs: &[(u32, u32)]) -> bool {
        // (no pair has an invalid node: methods 1 and 2 leave them out of their picks)
        for &(u, v) in pairs {
            if self.components_ref().same(u, v) {
                return true;
            }
            run.report.motion_checks += 1;
            let (a, b) = (self.node(NodeId(u)), self.node(NodeId(v)));
            let Some(free) = motion_free(run, a, b) else {
                // the deadline passed (the caller's next step sees it and stops)
                return false;
            };
            if free {
                self.push_edge(u, v);
                run.report.edges_added += 1;
                return true;
            }
        }
        // the straight lines failed: randomized potential field, nearest pair first
        for &(u, v) in pairs.iter().take(2) {
            if run.opts.rpp_iterations == 0 || run.rpp_left == 0 {
                break;
            }
            run.rpp_left -= 1;
            run.report.rpp_attempts += 1;
            let from = self.node(NodeId(u)).to_vec();
            let to = self.node(NodeId(v)).to_vec();
            if let Some(poly) = rpp(run, &from, &to).filter(|p| {
                (self.node_count() + p.len() / self.dof.max(1)) as u64 <= super::MAX_NODES
            }) {
                // (a polyline whose nodes would pass MAX_NODES is not kept)
                run.report.rpp_successes += 1;
                let dof = self.dof;
                let mut prev = u;
                let inner = poly.len() / dof - 1;
                for q in poly.chunks_exact(dof).skip(1).take(inner.saturating_sub(1)) {
                    let id = self.push_node(q, &run.distance);
                    run.report.nodes_added += 1;
                    self.push_edge(prev, id);
                    run.report.edges_added += 1;
                    prev = id;
                }
                self.push_edge(prev, v);
                run.report.edges_added += 1;
                return true;
            }
        }
        false
    }

    /// Picks a node with probability proportional to `1 / (1 + degree)`.
    fn biased_pick(&self, cumulative: &[f64], rng: &mut ChaCha8Rng) -> u32 {
        let total = cumulative.last().copied().unwrap_or(0.0);
        let x = rng.random::<f64>() * total;
        cumulative
            .partition_point(|&c| c <= x)
            .min(cumulative.len() - 1) as u32
    }

    /// Cumulative weights `1 / (1 + degree)` of the nodes, 0 for an invalid node (in
    /// collision, or outside the bounds, after a scene change: nothing to connect).
    fn degree_weights(&self) -> Vec<f64> {
        // (counted from the edge list: `degree` would lay the graph out for the search,
        // 10-20 ms at 10^5 nodes, only for the nodes added next to undo it)
        let degrees = self.degrees();
        let mut acc = 0.0;
        (0..self.node_count() as u32)
            .map(|i| {
                if !self.node_invalid(i) {
                    acc += 1.0 / (1.0 + f64::from(degrees[i as usize]));
                }
                acc
            })
            .collect()
    }

    /// Method 2: degree-biased random candidates to nodes of other components.
    fn connect_random(&mut self, run: &mut Run<'_, '_>, count: usize) {
        let weights = self.degree_weights();
        let mut hits: Vec<Neighbor> = Vec::new();
        let want = run.opts.random_targets.max(1);
        for _ in 0..count {
            if self.tick(run) || self.component_count() <= 1 {
                return;
            }
            let c = self.biased_pick(&weights, &mut run.rng);
            if self.node_invalid(c) {
                return; // every node is invalid
            }
            let key = self.key(c).to_vec();
            // (at most every node: a huge `random_targets` asked for more than exist, and
            // `8 * want` overflowed)
            let k = want.saturating_mul(8).max(32).min(self.node_count());
            self.index()
                .nearest(self.keys(), &key, k, Some(c), &mut hits);
            let mut targets: Vec<(u32, u32)> = Vec::new();
            for h in &hits {
                if targets.len() >= want {
                    break;
                }
                let comp = self.components_ref().find(h.id);
                if self.components_ref().same(c, h.id)
                    || self.node_invalid(h.id)
                    || targets
                        .iter()
                        .any(|&(_, t)| self.components_ref().find(t) == comp)
                {
                    continue;
                }
                targets.push((c, h.id));
            }
            for t in targets {
                self.try_join(run, &[t]);
            }
        }
    }

    /// Method 3: near-node samples around few-neighbour nodes.
    fn near_node(&mut self, run: &mut Run<'_, '_>, count: usize) {
        let weights = self.degree_weights();
        let space = run.ctx.space;
        let mut sigma = run
            .opts
            .near_node_sigma
            .unwrap_or_else(|| default_sigma(space));
        let lo = space.resolution();
        let hi = (space.extent() / 4.0).max(lo);
        let dof = self.dof;
        let mut q = vec![0.0; dof];
        let mut scratch = Vec::new();
        let drawn_before = self.samples_drawn();
        let mut out_of_budget = false;
        // under a deadline, chunks of FIRST_ROUND drawn and connected in turn, a chunk
        // halved until it fits the time left (as `grow`'s rounds); else one chunk
        let chunk = if run.termination.deadline.is_some() {
            super::build::FIRST_ROUND
        } else {
            count.max(1)
        };
        let began = std::time::Instant::now();
        let (mut left, mut done) = (count, 0usize);
        while left > 0 && !out_of_budget {
            let Some(this) =
                super::build::fitting_round(run.termination, began, done, left.min(chunk))
            else {
                run.reporter.stop(StopReason::Timeout);
                return;
            };
            let drawn_at = run.report.samples_drawn;
            let mut fresh = Vec::new();
            'nodes: for _ in 0..this {
                if self.tick(run) {
                    break;
                }
                let c = self.biased_pick(&weights, &mut run.rng);
                if self.node_invalid(c) {
                    break 'nodes; // every node is invalid
                }
                let center = self.node(NodeId(c)).to_vec();
                for _ in 0..4 {
                    if run
                        .termination
                        .samples_exhausted(drawn_before.saturating_add(run.report.samples_drawn))
                    {
                        out_of_budget = true;
                        break 'nodes;
                    }
                    run.report.samples_drawn += 1;
                    let s = NearNode {
                        center: &center,
                        sigma,
                    };
                    if s.sample(run.ctx, &mut run.rng, &mut q, &mut scratch) {
                        sigma = (sigma * 1.1).min(hi);
                        fresh.extend_from_slice(&q);
                        break;
                    }
                    sigma = (sigma * 0.8).max(lo);
                }
            }
            self.add_samples_drawn(run.report.samples_drawn - drawn_at);
            if run.reporter.stopped().is_some() {
                // the deadline passed or the run was cancelled while drawing: the chunk's
                // nodes are dropped, so that no node is left without its connections
                return;
            }
            let first = self.node_count() as u32;
            self.push_nodes(fresh, &run.distance);
            let ids: Vec<u32> = (first..self.node_count() as u32).collect();
            run.report.nodes_added += ids.len();
            if !ids.is_empty() {
                // the sample budget does not end the connection of nodes once added (it
                // draws nothing); the deadline ends its motion checks (a chunk was sized to
                // fit, but the first is started whatever its time, and one check at a fine
                // resolution can be slow), as in `grow`; cancelling ends it
                let connecting = run.termination.deadline_only();
                // (reported as enhancing, at the enhancement's count: the connection's own
                // phase and total are not the enhancement's)
                let held = run.reporter.hold(run.done);
                let (edges, checks) =
                    self.connect_nodes(run.ctx, &ids, &connecting, &mut run.reporter);
                run.reporter.release(held);
                run.report.edges_added += edges;
                run.report.motion_checks += checks;
            }
            done += this;
            left -= this;
        }
        if out_of_budget {
            run.reporter.stop(StopReason::SampleBudget);
        }
    }
}

/// Whether the motion from `a` to `b` is free, or `None` when the run's deadline passed
/// before or while it was checked (a motion at a fine resolution can take long).
fn motion_free(run: &Run<'_, '_>, a: &[f64], b: &[f64]) -> Option<bool> {
    if run.termination.timed_out() {
        return None;
    }
    check_motion_by(run.ctx.local_planner, a, b, run.termination.deadline).map(|m| m.is_valid())
}

/// The randomized potential field planner from `from` to `to` (Barraquand and Latombe):
/// descends the attractive potential `|q - to|` in steps of fixed length, each checked with the
/// local planner. When the straight step is blocked it slides: of a few random steps, the valid
/// one with the lowest potential is taken if it descends. At a local minimum (no descending
/// step) it makes a random walk, twice as long at each further minimum. The straight line to
/// `to` is tried regularly. Returns the collision-free polyline (flat, both ends included),
/// shortened greedily, or `None` after `rpp_iterations` steps (the steps of the walks
/// included; a walk is at most `rpp_iterations` long and is not cut at the cap, so that the
/// polyline holds at most `2 rpp_iterations + 2` points) or at the deadline.
fn rpp(run: &mut Run<'_, '_>, from: &[f64], to: &[f64]) -> Option<Vec<f64>> {
    let ctx = run.ctx;
    let space = ctx.space;
    let dof = from.len();
    let total = euclid(from, to);
    let step = run
        .opts
        .rpp_step
        .unwrap_or_else(|| (2.0 * space.resolution()).max(total / 40.0));
    let mut q = from.to_vec();
    let mut next = vec![0.0; dof];
    let mut best = vec![0.0; dof];
    let mut poly = from.to_vec();
    let mut iterations = 0usize;
    // (a walk longer than the cap could only be cut by it: at most the cap, as the doubled
    // walks are)
    let mut walk = run.opts.rpp_walk.clamp(1, run.opts.rpp_iterations.max(1));
    let deadline = run.termination.deadline;
    // (a motion the deadline interrupts counts as blocked; the next iteration stops)
    let check = |a: &[f64], b: &[f64], checks: &mut u64| {
        *checks += 1;
        space.contains(b)
            && check_motion_by(ctx.local_planner, a, b, deadline).is_some_and(|m| m.is_valid())
    };
    // (fixed coordinates, `min == max`, do not move: their draws are made and dropped, so
    // that spaces without them see the same random stream; a coordinate moves at most its
    // span, so that a thin dimension of elongated bounds is not left at every step)
    let random_step = |q: &[f64], out: &mut [f64], rng: &mut ChaCha8Rng| {
        let mut norm = 0.0;
        for (o, l) in out.iter_mut().zip(space.limits()) {
            let z: f64 = rng.sample(StandardNormal);
            *o = if l.is_fixed() { 0.0 } else { z };
            norm += *o * *o;
        }
        let norm = norm.sqrt().max(f64::MIN_POSITIVE);
        for ((o, a), l) in out.iter_mut().zip(q).zip(space.limits()) {
            *o = a + *o / norm * step.min(l.span());
        }
    };
    while iterations < run.opts.rpp_iterations {
        iterations += 1;
        if run.termination.timed_out() {
            // (the caller's next step sees the deadline and stops)
            return None;
        }
        let d = euclid(&q, to);
        if (iterations % 4 == 1 || d <= step) && check(&q, to, &mut run.report.motion_checks) {
            poly.extend_from_slice(to);
            return Some(shorten(run, poly, dof));
        }
        if d > step {
            for ((n, a), b) in next.iter_mut().zip(&q).zip(to) {
                *n = a + (b - a) * step / d;
            }
            if check(&q, &next, &mut run.report.motion_checks) {
                q.copy_from_slice(&next);
                poly.extend_from_slice(&q);
                continue;
            }
        }
        // blocked: slide (best descending random step)
        let mut best_d = d;
        for _ in 0..8 {
            random_step(&q, &mut next, &mut run.rng);
            let nd = euclid(&next, to);
            if nd < best_d && check(&q, &next, &mut run.report.motion_checks) {
                best_d = nd;
                best.copy_from_slice(&next);
            }
        }
        if best_d < d {
            q.copy_from_slice(&best);
            poly.extend_from_slice(&q);
            continue;
        }
        // local minimum: random walk, longer each time, ended by the deadline (one of
        // `rpp_walk = 10^9` steps ran on more than 20 s past a 2 s deadline). A walk that
        // passes the cap is finished before the loop gives up, as it always was: cutting it
        // would change the round's later random draws, and so every enhancement with
        // `rpp_walk <= rpp_iterations` (the defaults among them) is unchanged
        for _ in 0..walk {
            if run.termination.timed_out() {
                return None;
            }
            iterations += 1;
            random_step(&q, &mut next, &mut run.rng);
            if check(&q, &next, &mut run.report.motion_checks) {
                q.copy_from_slice(&next);
                poly.extend_from_slice(&q);
            }
        }
        walk = walk.saturating_mul(2).min(run.opts.rpp_iterations.max(1));
    }
    None
}

/// Greedy shortcutting of a valid polyline: from each kept point, jump to the farthest later
/// point (of a few tried) the local planner accepts.
fn shorten(run: &mut Run<'_, '_>, poly: Vec<f64>, dof: usize) -> Vec<f64> {
    let pts: Vec<&[f64]> = poly.chunks_exact(dof).collect();
    let last = pts.len() - 1;
    let mut out = pts[0].to_vec();
    let mut i = 0;
    while i < last {
        let mut j = i + 1;
        let span = last - i;
        for tries in 0..8usize {
            let cand = last - (span * tries) / 8;
            if cand <= i + 1 {
                break;
            }
            run.report.motion_checks += 1;
            if run
                .ctx
                .local_planner
                .check_motion(pts[i], pts[cand])
                .is_valid()
            {
                j = cand;
                break;
            }
        }
        out.extend_from_slice(pts[j]);
        i = j;
    }
    out
}
