//! Building and growing a roadmap: sampling (§5.5.1) and connecting (§5.5.2).
//!
//! Every step runs in parallel with the `rayon` feature, on work split in pieces of fixed
//! sizes and merged in a fixed order, so the roadmap never depends on the thread count:
//! 1. samples are drawn in batches, each sample with its own random generator
//!    (`sampling::draw_batch`);
//! 2. the new nodes are added at once: their keys in parallel, and the k-d tree built anew
//!    from all keys when the new nodes are many (`KdNeighbors::from_keys`, which answers
//!    exactly like a tree filled one by one), otherwise inserted one by one;
//! 3. the neighbours of the new nodes are searched in blocks of [`NODE_BLOCK`] nodes, and
//!    the candidate pairs listed (each unordered pair once) block by block; with the
//!    [`ConnectStrategy::Graph`] and eager checking, the motions of one segment of
//!    [`SEGMENT`] nodes are checked while the neighbours of the next are searched;
//! 4. the checked pairs are merged, in order, into the edge list and the union-find, the one
//!    sequential step, while the motions of the last segment are checked.

use std::collections::HashSet;

use crate::PlanningContext;
use crate::control::{Control, Phase, Progress, Reporter, StopReason, Termination};
use crate::error::BuildRoadmapError;
use crate::metric::Distance;
use crate::neighbors::{KeyMetric, NearestNeighbors, Neighbor, NeighborIndex, key_of};
use crate::options::{ConnectStrategy, Connection, RoadmapOptions};
use crate::sampling::{Mixed, Sampler, draw_batch, stream};
use crate::validity::check_motion_by;

use super::components::Components;
use super::graph::Edge;
use super::{EdgeChecking, EdgeState, MAX_NODES, NodeState, RejectedEdges, Roadmap, StateCounts};

/// Pairs per chunk when connecting: progress is reported, and a stop is seen, between chunks;
/// with [`ConnectStrategy::Forest`] each chunk is checked against the components at its start
/// (fixed, so results never depend on the thread count).
const CHUNK: usize = 512;

/// Nodes per block of the parallel neighbour search and pair listing.
const NODE_BLOCK: usize = 64;

/// Nodes per segment of the connection pipeline (a multiple of [`NODE_BLOCK`]): the pairs of
/// one segment are listed and checked while the neighbours of the next are searched.
const SEGMENT: usize = 128 * NODE_BLOCK;

/// New nodes at least this share of all nodes (1 / `BULK_SHARE`) make [`Roadmap::grow`] and
/// enhancement rebuild the neighbour index from all keys at once, packed, rather than insert
/// them one by one (about 0.65 µs each, serial) and pack the tree when they finish: at 10⁵
/// nodes, the tenth more that enhancement samples took 6.5 ms to insert and 8 ms to pack on
/// one thread, against about 7 ms for the rebuild (parallel).
const BULK_SHARE: usize = 16;

/// What one [`Roadmap::grow`] call did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct GrowReport {
    /// Nodes added.
    pub nodes_added: usize,
    /// Edges added.
    pub edges_added: usize,
    /// Samples drawn (valid or not).
    pub samples_drawn: u64,
    /// Local-planner calls made for edges.
    pub edge_checks: u64,
    /// Why the call stopped early, if it did.
    pub stopped: Option<StopReason>,
}

/// Nodes drawn by the first round of a [`grow`](Roadmap::grow) with a deadline; later rounds
/// draw as many nodes as the call added before them (so rounds double what it added). A
/// growth of up to this many samples is one round, as without a deadline (the textbook's k
/// nearest among all nodes; later rounds connect their nodes to the nodes before them, and
/// the early nodes keep the neighbours they had, so the graph has more edges than one
/// round's). A first round, whose time cannot be estimated, is started whatever the
/// deadline, and the deadline ends its drawing and its connection like any other's (under
/// a deadline already past, it draws nothing: the roadmap stays empty, stopped by
/// [`StopReason::Timeout`]).
pub(crate) const FIRST_ROUND: usize = 1024;

/// The share of the time left before a deadline that the next round of a
/// [`grow`](Roadmap::grow) may take, at the time per node of the rounds before it; a round
/// that would take more is halved until it fits ([`fitting_round`]).
const ROUND_MARGIN: f64 = 0.7;

/// Whether a round of `round` nodes may start under `termination`'s deadline: always without
/// a deadline or before any round (`done == 0`, nothing to estimate from); else if, at the
/// time per node of the `done` nodes made since `began`, it fits in [`ROUND_MARGIN`] of the
/// time left. Used through [`fitting_round`] by [`Roadmap::grow`] and enhancement's near-node
/// chunks.
pub(crate) fn round_fits(
    termination: &Termination,
    began: std::time::Instant,
    done: usize,
    round: usize,
) -> bool {
    let Some(deadline) = termination.deadline.filter(|_| done > 0) else {
        return true;
    };
    let per_node = began.elapsed().as_secs_f64() / done as f64;
    let remaining = deadline
        .saturating_duration_since(std::time::Instant::now())
        .as_secs_f64();
    per_node * round as f64 <= ROUND_MARGIN * remaining
}

/// The round to start under `termination`'s deadline: `round` nodes if they fit
/// ([`round_fits`]), else `round` halved until it fits (at least one node), or `None` when
/// not even one node fits. A round too big for the time left is made smaller rather than
/// ending the growth: where nodes are rare (a free space of a millionth of the bounds, each
/// node costing hundreds of thousands of draws), a doubled round could not fit while nearly
/// all the time was left, and the growth stopped "at the time limit" after 0.5 % of it.
pub(crate) fn fitting_round(
    termination: &Termination,
    began: std::time::Instant,
    done: usize,
    mut round: usize,
) -> Option<usize> {
    while !round_fits(termination, began, done, round) {
        if round <= 1 {
            return None;
        }
        round /= 2;
    }
    Some(round)
}

impl Roadmap {
    /// Builds a roadmap: draws `options.samples` collision-free configurations with
    /// `options.sampler` and connects each to its neighbours (`options.connection`) with the
    /// context's local planner (textbook §5.5.1 and §5.5.2).
    ///
    /// Stops early, returning the nodes and edges made so far, when `termination` ends or
    /// `progress` returns [`Control::Break`] (see [`grow`](Self::grow) for what a sample
    /// budget and a deadline leave).
    ///
    /// # Errors
    /// - [`BuildRoadmapError::Options`] for invalid options;
    /// - [`BuildRoadmapError::WorkspaceRequired`] for a workspace metric without a map, and
    ///   [`BuildRoadmapError::UnusableWorkspace`] for a map without coordinates;
    /// - [`BuildRoadmapError::NoValidSamples`] when `samples * attempts_per_sample` draws give
    ///   no collision-free configuration at all.
    ///
    /// # Complexity
    /// `O(n log n)` neighbour searches plus `O(k n)` local-planner calls.
    pub fn build(
        ctx: &PlanningContext<'_>,
        options: &RoadmapOptions,
        termination: &Termination,
        progress: &mut dyn FnMut(Progress) -> Control,
    ) -> Result<Self, BuildRoadmapError> {
        Self::build_with(ctx, options, RejectedEdges::Discard, termination, progress)
    }

    /// [`build`](Self::build), choosing what happens to candidate edges that fail their
    /// check: with [`RejectedEdges::Keep`] they are stored as [`EdgeState::Invalid`], so that
    /// [`revalidate`](Self::revalidate) can free them when the scene changes. The choice is
    /// kept by the roadmap for later [`grow`](Self::grow) calls (and saved in its file).
    ///
    /// # Errors
    /// As [`build`](Self::build).
    pub fn build_with(
        ctx: &PlanningContext<'_>,
        options: &RoadmapOptions,
        rejected: RejectedEdges,
        termination: &Termination,
        progress: &mut dyn FnMut(Progress) -> Control,
    ) -> Result<Self, BuildRoadmapError> {
        Self::build_reporting(
            ctx,
            options,
            (rejected, EdgeChecking::Eager),
            termination,
            progress,
        )
        .map(|(roadmap, _)| roadmap)
    }

    /// [`build_with`](Self::build_with) (or [`build_lazy`](Self::build_lazy) with
    /// [`EdgeChecking::Lazy`]) that also returns what the growth did, in particular why it
    /// stopped early (a deadline, a sample budget, a cancellation), which the roadmap alone
    /// does not tell: a deadline that a next round was not started for has not passed yet.
    ///
    /// # Errors
    /// As [`build`](Self::build).
    pub fn build_reporting(
        ctx: &PlanningContext<'_>,
        options: &RoadmapOptions,
        (rejected, checking): (RejectedEdges, EdgeChecking),
        termination: &Termination,
        progress: &mut dyn FnMut(Progress) -> Control,
    ) -> Result<(Self, GrowReport), BuildRoadmapError> {
        let mut roadmap = Roadmap::empty(ctx, options)?;
        roadmap.set_rejected_edges(rejected);
        roadmap.set_checking(checking);
        let report = roadmap.grow(ctx, options.samples, termination, progress)?;
        if roadmap.node_count() == 0 && options.samples > 0 && report.stopped.is_none() {
            return Err(BuildRoadmapError::NoValidSamples {
                attempts: report.samples_drawn,
            });
        }
        Ok((roadmap, report))
    }

    /// Adds up to `extra_samples` collision-free nodes and connects them (to each other and to
    /// the existing nodes) like [`build`](Self::build). The random sequence continues where the
    /// previous call ended, so `build(n)` then `grow(m)` is reproducible.
    ///
    /// Gives up after `extra_samples * attempts_per_sample` draws. A sample budget
    /// (`termination.max_samples`) that runs out ends the drawing; the nodes drawn are still
    /// connected. With a deadline the nodes are drawn and connected in rounds (1024 nodes, then
    /// as many as this call added before; a round is started only if, at the time per node of
    /// the rounds before it, it fits in the time left), so that the deadline leaves the nodes
    /// connected. Nodes drawn by a round that the deadline interrupts while drawing are
    /// dropped, except in a roadmap's first round. A deadline that passes while a round's
    /// motions are checked ends the checks (one motion check at a fine resolution can take
    /// long): the round's nodes up to the first whose motions were not all checked keep their
    /// edges, the later ones only the edges those made to them. Up to 1024 samples this is
    /// one round, as without a deadline; a bigger growth
    /// with a deadline differs from one without (edges of its early nodes to later ones are
    /// found from the later nodes' side), and depends on the clock (and so on the thread
    /// count) only through how many rounds are started before the deadline.
    ///
    /// # Errors
    /// [`BuildRoadmapError::DimensionMismatch`], [`BuildRoadmapError::WorkspaceRequired`] or
    /// [`BuildRoadmapError::WorkspaceMismatch`] when the context does not fit the roadmap;
    /// [`BuildRoadmapError::NodeOutOfBounds`] when a usable node lies outside the space;
    /// [`BuildRoadmapError::TooManyNodes`].
    pub fn grow(
        &mut self,
        ctx: &PlanningContext<'_>,
        extra_samples: usize,
        termination: &Termination,
        progress: &mut dyn FnMut(Progress) -> Control,
    ) -> Result<GrowReport, BuildRoadmapError> {
        let distance = self.check_context_and_nodes(ctx)?;
        let total = (self.node_count() as u64).saturating_add(extra_samples as u64);
        if total > MAX_NODES {
            return Err(BuildRoadmapError::TooManyNodes {
                nodes: total,
                max: MAX_NODES,
            });
        }
        let mut reporter = Reporter::new(progress, Phase::Sampling, extra_samples as u64);
        let sampler = Mixed::new(
            self.options.sampler,
            ctx.space,
            self.options.uniform_fraction,
        );
        let first_new = self.node_count();
        let drawn_before = self.samples_drawn;
        let mut report = GrowReport::default();
        if termination.deadline.is_none() {
            self.grow_round(
                ctx,
                &sampler,
                &distance,
                extra_samples,
                termination,
                &mut reporter,
                &mut report,
                false,
            );
        } else {
            // rounds, each connected before the next is drawn, so that a deadline leaves the
            // nodes drawn before it connected (one round of all samples could leave
            // hundreds of thousands of nodes and no edge). Round sizes are fixed (FIRST_ROUND,
            // then doubling what this call added), halved while they would not fit the time
            // left (`fitting_round`), so the roadmap depends on the clock only through which
            // rounds are started before the deadline and how far they are halved.
            let mut left = extra_samples;
            let began = std::time::Instant::now();
            let mut added = 0usize;
            while left > 0 && reporter.stopped().is_none() {
                let wanted = left.min(added.max(FIRST_ROUND));
                let Some(round) = fitting_round(termination, began, added, wanted) else {
                    reporter.stop(StopReason::Timeout);
                    break;
                };
                // each round reports its share of the nodes asked for, so that the counts
                // go on from round to round instead of starting again at 0
                reporter.span(
                    (extra_samples - left) as u64,
                    round as u64,
                    extra_samples as u64,
                );
                reporter.phase(Phase::Sampling, round as u64);
                // the first nodes of a roadmap are kept even past the deadline (at most
                // FIRST_ROUND nodes, connected as far as the deadline allows); later rounds
                // that the deadline interrupts while drawing are dropped
                let keep = self.node_count() == 0;
                let before = self.node_count();
                self.grow_round(
                    ctx,
                    &sampler,
                    &distance,
                    round,
                    termination,
                    &mut reporter,
                    &mut report,
                    !keep,
                );
                added += self.node_count() - before;
                left -= round;
            }
        }
        report.nodes_added = self.node_count() - first_new;
        report.samples_drawn = self.samples_drawn - drawn_before;
        report.stopped = reporter.stopped();
        self.shrink();
        Ok(report)
    }

    /// One round of [`grow`](Self::grow): draws up to `wanted` valid nodes, adds them and
    /// connects them, adding to `report`'s edges and checks. The sample budget does not end
    /// a connection once it began (it draws nothing); the deadline and cancelling do (see
    /// [`grow`](Self::grow)). When the deadline passes or the run is cancelled while
    /// drawing, the nodes drawn are dropped if `drop_on_stop`, else added (and, after a
    /// deadline, connected as far as the checks already made allow: not at all).
    #[allow(clippy::too_many_arguments)]
    fn grow_round(
        &mut self,
        ctx: &PlanningContext<'_>,
        sampler: &dyn Sampler,
        distance: &Distance<'_>,
        wanted: usize,
        termination: &Termination,
        reporter: &mut Reporter<'_>,
        report: &mut GrowReport,
        drop_on_stop: bool,
    ) {
        let first = self.node_count() as u32;
        let configs = self.draw_valid(ctx, sampler, wanted, termination, reporter);
        let stopped = reporter.stopped();
        match stopped {
            None | Some(StopReason::SampleBudget) => {}
            Some(_) if drop_on_stop => return,
            Some(StopReason::Timeout) => {}
            // cancelled (or stopped otherwise) in a one-round grow: the nodes are kept, as
            // drawn, unconnected
            Some(_) => {
                self.push_nodes(configs, distance);
                return;
            }
        }

        self.push_nodes(configs, distance);
        let new: Vec<u32> = (first..self.node_count() as u32).collect();
        // the stop of the drawing is reported after the connection, which it did not end;
        // the deadline ends the connection (nodes whose motions it left unchecked keep only
        // the edges that the nodes before them made), the sample budget does not
        let resumed = reporter.resume();
        let (edges, checks) = self.connect_nodes(ctx, &new, &termination.deadline_only(), reporter);
        report.edges_added += edges;
        report.edge_checks += checks;
        if let Some(why) = resumed {
            reporter.stop(why);
        }
    }

    /// Adds the nodes of `configs` (`dof` values each, not connected), like
    /// [`push_node`](Self::push_node) for each in turn: keys are computed in parallel, and
    /// when the new nodes are at least a sixteenth of all nodes ([`BULK_SHARE`]) the
    /// neighbour index is rebuilt from all keys at once, packed (in parallel; its answers do
    /// not depend on how it was filled), else they are inserted one by one.
    pub(crate) fn push_nodes(&mut self, mut configs: Vec<f64>, distance: &Distance<'_>) {
        let dof = self.dof.max(1);
        let m = configs.len() / dof;
        if m == 0 {
            return;
        }
        configs.truncate(m * dof);
        self.search.take();
        let first = self.node_count();
        if self.configs.is_empty() {
            self.configs = configs;
        } else {
            self.configs.extend_from_slice(&configs);
        }
        let configs = &self.configs[first * dof..];
        let workspace = self.key_metric.metric().needs_workspace();
        if workspace {
            let kl = self.key_len;
            let start = self.keys.len();
            self.keys.resize(start + m * kl, 0.0);
            let out = &mut self.keys[start..];
            let one = |(k, q): (&mut [f64], &[f64])| distance.key(q, k);
            #[cfg(feature = "rayon")]
            {
                use rayon::prelude::*;
                out.par_chunks_mut(kl.max(1))
                    .zip(configs.par_chunks(dof))
                    .with_min_len(64)
                    .for_each(one);
            }
            #[cfg(not(feature = "rayon"))]
            out.chunks_mut(kl.max(1))
                .zip(configs.chunks(dof))
                .for_each(one);
        }
        self.components.extend(m);
        self.node_states.resize(first + m, NodeState::Valid);
        let total = first + m;
        if m * BULK_SHARE >= total {
            let keys = if workspace { &self.keys } else { &self.configs };
            // built packed: a build's nodes all come in this round, and packing it again
            // when the build finishes is then free
            self.index = NeighborIndex::packed_from_keys(self.key_metric, self.key_len, keys);
        } else {
            let keys = if workspace { &self.keys } else { &self.configs };
            for id in first..total {
                self.index.insert(keys, id as u32);
            }
        }
    }

    /// Draws attempts until `wanted` valid configurations are found (returned flat), the
    /// attempt budget is used or the run is stopped.
    pub(crate) fn draw_valid(
        &mut self,
        ctx: &PlanningContext<'_>,
        sampler: &dyn Sampler,
        wanted: usize,
        termination: &Termination,
        reporter: &mut Reporter<'_>,
    ) -> Vec<f64> {
        let dof = self.dof;
        let max_attempts =
            (wanted as u64).saturating_mul(u64::from(self.options.attempts_per_sample));
        // (capacity for at most 2^20 nodes up front: a huge `wanted` grows as it is found)
        let mut found = Vec::with_capacity(wanted.min(1 << 20) * dof);
        let mut attempts = 0u64;
        let mut batch_q = Vec::new();
        let mut batch_valid = Vec::new();
        // at most a tenth of the wanted nodes' attempts per batch: each batch is one parallel
        // region, and on this kind of machine (a virtual one) a worker that slept between
        // regions takes up to about 0.1 ms to wake; with a fiftieth, the first build of a
        // process spent 17 ms instead of 11 drawing 10^5 maze nodes on two threads
        // (docs/benchmarks.md, "Tenth session"). A tenth still reports progress and sees a
        // stop ten times a phase.
        let cap = (wanted / 10).max(256) as u64;
        while found.len() < wanted * dof && attempts < max_attempts {
            if reporter.tick((found.len() / dof) as u64, termination) {
                break;
            }
            if termination.samples_exhausted(self.samples_drawn) {
                reporter.stop(StopReason::SampleBudget);
                break;
            }
            let have = (found.len() / dof) as u64;
            let need = wanted as u64 - have;
            // estimate the acceptance rate from this call's draws so far (deterministic)
            let rate = if attempts == 0 {
                1.0
            } else {
                (have as f64 / attempts as f64).max(0.01)
            };
            let mut batch = ((need as f64 / rate) * 1.1).ceil() as u64;
            batch = batch.clamp(16, cap.max(16)).min(max_attempts - attempts);
            if let Some(m) = termination.max_samples {
                batch = batch.min(m.saturating_sub(self.samples_drawn)).max(1);
            }
            let b = batch as usize;
            batch_q.resize(b * dof, 0.0);
            batch_valid.resize(b, false);
            draw_batch(
                ctx,
                sampler,
                self.options.seed,
                stream::BUILD,
                self.samples_drawn,
                &mut batch_q,
                &mut batch_valid,
            );
            self.add_samples_drawn(batch);
            attempts += batch;
            for (q, &v) in batch_q.chunks_exact(dof).zip(&batch_valid) {
                if v && found.len() < wanted * dof {
                    found.extend_from_slice(q);
                }
            }
        }
        found
    }

    /// The neighbour candidates of node `id` under the roadmap's connection rule.
    pub(crate) fn candidates(&self, id: u32, out: &mut Vec<Neighbor>) {
        let key = self.key(id);
        match self.options.connection {
            Connection::Radius(r) => self.index().within(self.keys(), key, r, Some(id), out),
            c => {
                let k = c.k_for(self.node_count(), self.dof).unwrap_or(1);
                self.index().nearest(self.keys(), key, k, Some(id), out);
            }
        }
    }

    /// Connects every node of `new` to its neighbour candidates. Returns the edges added and the
    /// local-planner calls made.
    ///
    /// Candidate pairs are listed in order (node of `new`, then neighbours by distance and id),
    /// each unordered pair once. They are checked in fixed chunks (in parallel with the `rayon`
    /// feature) and merged in order, so the result does not depend on the thread count. With
    /// [`ConnectStrategy::Forest`] a pair already in one component at the start of its chunk is
    /// not checked, and one that became so within its chunk is not added.
    pub(crate) fn connect_nodes(
        &mut self,
        ctx: &PlanningContext<'_>,
        new: &[u32],
        termination: &Termination,
        reporter: &mut Reporter<'_>,
    ) -> (usize, u64) {
        let forest = self.options.strategy == ConnectStrategy::Forest;
        let fresh = new.first().is_some_and(|&a| a >= self.edgeless_from);
        if !forest && self.checking == EdgeChecking::Eager && fresh && is_contiguous(new) {
            return self.connect_pipelined(ctx, new, termination, reporter);
        }
        let pairs = self.candidate_pairs(new);
        reporter.phase(Phase::Connecting, pairs.len() as u64);
        let mut edges = 0usize;
        let mut checks = 0u64;
        let mut todo: Vec<(u32, u32)> = Vec::with_capacity(CHUNK);
        let mut ok: Vec<bool> = Vec::with_capacity(CHUNK);
        for (c, chunk) in pairs.chunks(CHUNK).enumerate() {
            if reporter.tick((c * CHUNK) as u64, termination) {
                break;
            }
            todo.clear();
            // (no pair has an invalid node: `candidate_pairs` leaves them out)
            todo.extend(
                chunk
                    .iter()
                    .filter(|&&(a, b)| !forest || !self.components_ref().same(a, b)),
            );
            if self.checking == EdgeChecking::Lazy {
                // Lazy PRM: no local-planner call now, the edge is checked when a path uses it
                for &(a, b) in &todo {
                    if !(forest && self.components_ref().same(a, b)) {
                        self.push_edge_with(a, b, EdgeState::Unchecked);
                        edges += 1;
                    }
                }
                continue;
            }
            check_pairs_until(
                ctx,
                &self.configs,
                self.dof,
                &todo,
                &mut ok,
                termination.deadline,
            );
            checks += ok.len() as u64;
            let cut = ok.len() < todo.len();
            for (&(a, b), &valid) in todo.iter().zip(&ok) {
                if valid && (!forest || !self.components_ref().same(a, b)) {
                    self.push_edge(a, b);
                    edges += 1;
                } else if !valid && self.rejected_edges() == RejectedEdges::Keep {
                    // kept so that revalidation can free it (counted as an edge added)
                    self.push_edge_with(a, b, EdgeState::Invalid);
                    edges += 1;
                }
            }
            if cut {
                reporter.stop(StopReason::Timeout);
                break;
            }
        }
        (edges, checks)
    }

    /// [`connect_nodes`](Self::connect_nodes) for new nodes `new` (consecutive ids, none
    /// with an edge yet), the [`ConnectStrategy::Graph`] and eager checking, where no motion
    /// check depends on an earlier result, so checks can run ahead of the merge.
    ///
    /// The nodes are taken in segments of [`SEGMENT`], in a pipeline: while the neighbours
    /// of one segment are searched, the pairs of the segment before are listed and their
    /// motions checked (in parallel with `rayon`), and this thread merges the pairs of the
    /// segment before that into the edge list and the components, in order. Progress is
    /// reported in new nodes, before the pairs of a node are merged (about every 1%), and a
    /// stop there keeps the edges of the nodes before it; checks made ahead are discarded.
    fn connect_pipelined(
        &mut self,
        ctx: &PlanningContext<'_>,
        new: &[u32],
        termination: &Termination,
        reporter: &mut Reporter<'_>,
    ) -> (usize, u64) {
        reporter.phase(Phase::Connecting, new.len() as u64);
        // the deadline bounds the checks (which then leave pairs unchecked, where the merge
        // stops); the merge of what was checked is quick and not cut by it
        let deadline = termination.deadline;
        let merging = Termination {
            deadline: None,
            ..*termination
        };
        let segments: Vec<&[u32]> = new.chunks(SEGMENT).collect();
        let count = segments.len();
        let before = self.edges.len();
        // what the merge writes is moved out of the roadmap, which the workers read, onto
        // cache lines of its own (no line the merge writes is read by a worker)
        let mut merger = Box::new(CacheLine(Merger {
            edges: std::mem::take(&mut self.edges),
            weights: self.weights.take(),
            states: std::mem::take(&mut self.edge_states),
            counts: self.counts,
            components: std::mem::take(&mut self.components),
            key_metric: self.key_metric,
            key_len: self.key_len,
            keep: self.rejected == RejectedEdges::Keep,
            merged: 0,
        }));
        let roadmap = &*self;
        let keys = roadmap.keys();
        let mut lists = NeighborLists::default();
        let mut checked: Vec<Option<Checked>> = Vec::with_capacity(count);
        for step in 0..count + 2 {
            // step: search segment `step`, list and check segment `step - 1`, merge `step - 2`
            let search = segments.get(step).copied();
            let check = step.checked_sub(1).filter(|&s| s < count);
            let merge = step.checked_sub(2).filter(|&s| s < count);
            let (mut found, mut made) = (None, None);
            let aside = {
                let (lists, found, made) = (&lists, &mut found, &mut made);
                move || {
                    let (m, f) = join(
                        || {
                            check.map(|s| {
                                let pairs = roadmap.segment_pairs(lists, new, s);
                                let mut ok = Vec::new();
                                let (configs, dof) = (&roadmap.configs, roadmap.dof);
                                check_pairs_until(ctx, configs, dof, &pairs, &mut ok, deadline);
                                (pairs, ok)
                            })
                        },
                        || search.map(|nodes| roadmap.neighbor_blocks(nodes)),
                    );
                    (*made, *found) = (m, f);
                }
            };
            let done = merge
                .and_then(|s| checked.get_mut(s))
                .and_then(Option::take);
            let merger = &mut merger.0;
            let stop = in_scope(aside, || {
                let (s, pairs) = (merge?, done?);
                let nodes = segments.get(s)?;
                merger.merge(nodes, &pairs, s * SEGMENT, keys, reporter, &merging)
            });
            if stop.is_some() {
                break;
            }
            lists.blocks.extend(found.into_iter().flatten());
            if check.is_some() {
                checked.push(made);
            }
        }
        let CacheLine(merged) = *merger;
        let checks = merged.merged;
        self.components = merged.components;
        self.edges = merged.edges;
        self.weights = merged.weights;
        self.edge_states = merged.states;
        self.counts = merged.counts;
        let edges = self.edges.len() - before;
        if edges > 0 {
            // what `push_edge_with` does for each edge
            let usable = self.edge_states[before..]
                .iter()
                .any(|&s| s != EdgeState::Invalid);
            if let Some(index) = self.search.get_mut() {
                index.adjacency.take();
                index.hierarchy.take();
                if usable {
                    // a new edge can shorten distances: the landmark bounds may no longer hold
                    index.landmarks.take();
                }
            }
            self.edgeless_from = self.node_count() as u32;
        }
        (edges, checks)
    }

    /// The neighbour candidates of `nodes`, in blocks of [`NODE_BLOCK`] nodes (searched in
    /// parallel with `rayon`).
    fn neighbor_blocks(&self, nodes: &[u32]) -> Vec<ListBlock> {
        map_blocks(nodes, NODE_BLOCK, |_, block| {
            let mut out = Vec::new();
            let mut list = ListBlock {
                ids: Vec::with_capacity(block.len() * 12),
                ends: Vec::with_capacity(block.len()),
            };
            for &id in block {
                self.candidates(id, &mut out);
                list.ids.extend(out.iter().map(|n| n.id));
                list.ends.push(list.ids.len() as u32);
            }
            list
        })
    }

    /// The candidate pairs of segment `s` of the consecutive ids `new` ([`SEGMENT`] nodes
    /// each), in order, each unordered pair of new nodes once (the occurrence from the node
    /// listed first), without existing edges. `lists` holds the candidates of `new` up to the
    /// end of the segment at least.
    fn segment_pairs(&self, lists: &NeighborLists, new: &[u32], s: usize) -> Vec<(u32, u32)> {
        let Some(&first) = new.first() else {
            return Vec::new();
        };
        let end = u64::from(first) + new.len() as u64;
        let lo = (s * SEGMENT).min(new.len());
        let hi = (lo + SEGMENT).min(new.len());
        let blocks = map_blocks(&new[lo..hi], NODE_BLOCK, |bi, block| {
            let base = lo + bi * NODE_BLOCK;
            let mut pairs = Vec::with_capacity(lists.get_block_len(base / NODE_BLOCK));
            for (j, &a) in block.iter().enumerate() {
                for &b in lists.get(base + j) {
                    if b >= first && u64::from(b) < end {
                        // found from both ends: keep the occurrence of the node listed first
                        if b < a && lists.get((b - first) as usize).contains(&a) {
                            continue;
                        }
                    } else if self.has_edge(a, b) || self.node_invalid(b) {
                        // (an invalid node, after a scene change, gets no edge)
                        continue;
                    }
                    pairs.push((a, b));
                }
            }
            pairs
        });
        concat(blocks)
    }

    /// Candidate pairs of `new` in order, each unordered pair once, excluding existing edges.
    fn candidate_pairs(&self, new: &[u32]) -> Vec<(u32, u32)> {
        if new.is_empty() {
            return Vec::new();
        }
        let lists = NeighborLists {
            blocks: self.neighbor_blocks(new),
        };
        if is_contiguous(new) {
            let segments = new.len().div_ceil(SEGMENT);
            return concat(
                (0..segments)
                    .map(|s| self.segment_pairs(&lists, new, s))
                    .collect(),
            );
        }
        // found from both ends: keep the first occurrence
        let mut seen: HashSet<u64> = HashSet::new();
        let key = |a: u32, b: u32| (u64::from(a.min(b)) << 32) | u64::from(a.max(b));
        let mut pairs = Vec::new();
        for (i, &a) in new.iter().enumerate() {
            for &b in lists.get(i) {
                let dup = if new.contains(&b) {
                    !seen.insert(key(a, b))
                } else {
                    // (an invalid node, after a scene change, gets no edge)
                    self.has_edge(a, b) || self.node_invalid(b)
                };
                if !dup {
                    pairs.push((a, b));
                }
            }
        }
        pairs
    }
}

/// Candidate pairs in order, with their check results.
type Checked = (Vec<(u32, u32)>, Vec<bool>);

/// Whether `ids` are consecutive (`a, a + 1, ...`).
fn is_contiguous(ids: &[u32]) -> bool {
    let first = ids.first().copied().unwrap_or(0);
    ids.iter()
        .enumerate()
        .all(|(i, &id)| u64::from(id) == u64::from(first) + i as u64)
}

/// The lists in order, as one.
fn concat<T: Copy>(parts: Vec<Vec<T>>) -> Vec<T> {
    if parts.len() == 1 {
        return parts.into_iter().next().unwrap_or_default();
    }
    let mut out = Vec::with_capacity(parts.iter().map(Vec::len).sum());
    for p in &parts {
        out.extend_from_slice(p);
    }
    out
}

/// The neighbour candidates (ids only) of [`NODE_BLOCK`] consecutive nodes of a list.
#[derive(Debug, Default)]
struct ListBlock {
    /// The candidates of the nodes, one after the other.
    ids: Vec<u32>,
    /// Where each node's candidates end in `ids`.
    ends: Vec<u32>,
}

/// The neighbour candidates of a list of nodes, by position in the list, in blocks of
/// [`NODE_BLOCK`] nodes.
#[derive(Debug, Default)]
struct NeighborLists {
    blocks: Vec<ListBlock>,
}

impl NeighborLists {
    /// The candidates of the node at position `i` (empty if not listed).
    fn get(&self, i: usize) -> &[u32] {
        let Some(b) = self.blocks.get(i / NODE_BLOCK) else {
            return &[];
        };
        let j = i % NODE_BLOCK;
        let Some(&end) = b.ends.get(j) else {
            return &[];
        };
        let start = if j == 0 { 0 } else { b.ends[j - 1] };
        b.ids.get(start as usize..end as usize).unwrap_or(&[])
    }

    /// Number of candidates in block `b`.
    fn get_block_len(&self, b: usize) -> usize {
        self.blocks.get(b).map_or(0, |l| l.ids.len())
    }
}

/// `f(block index, block)` for the blocks of `size` items of `items`, results in block
/// order; in parallel with the `rayon` feature.
fn map_blocks<T: Sync, R: Send>(
    items: &[T],
    size: usize,
    f: impl Fn(usize, &[T]) -> R + Sync + Send,
) -> Vec<R> {
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        items
            .par_chunks(size)
            .enumerate()
            .with_max_len(1)
            .map(|(i, b)| f(i, b))
            .collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        items
            .chunks(size)
            .enumerate()
            .map(|(i, b)| f(i, b))
            .collect()
    }
}

/// Both results, `a` on this thread and `b` where a free thread takes it (with `rayon`;
/// without, one after the other).
fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    #[cfg(feature = "rayon")]
    {
        rayon::join(a, b)
    }
    #[cfg(not(feature = "rayon"))]
    {
        (a(), b())
    }
}

/// Runs `here` on this thread (it need not be `Send`) while `aside` runs as a task another
/// thread may take; returns when both are done, with `here`'s result. With one thread (or
/// without the `rayon` feature) `aside` runs after `here`.
fn in_scope<R>(aside: impl FnOnce() + Send, here: impl FnOnce() -> R) -> R {
    #[cfg(feature = "rayon")]
    {
        rayon::in_place_scope(|s| {
            s.spawn(move |_| aside());
            here()
        })
    }
    #[cfg(not(feature = "rayon"))]
    {
        let r = here();
        aside();
        r
    }
}

/// A value alone on its cache line(s) (our own two-line wrapper rather than a dependency
/// on crossbeam's `CachePadded` for one use).
#[repr(align(64))]
struct CacheLine<T>(T);

/// The edge list and the components of a roadmap, taken out of it while edges are merged.
struct Merger {
    edges: Vec<Edge>,
    weights: Option<Vec<f64>>,
    states: Vec<EdgeState>,
    counts: StateCounts,
    components: Components,
    key_metric: KeyMetric,
    key_len: usize,
    /// Whether pairs that failed their check are kept as invalid edges.
    keep: bool,
    /// Pairs merged (the local-planner calls counted).
    merged: u64,
}

impl Merger {
    /// Merges the checked pairs `(pairs, valid)` of `nodes`, whose first sits at `at` in
    /// the new nodes: for each node in turn, progress is reported, then its pairs are added,
    /// the valid ones as valid edges joining components, with `keep` the others as invalid
    /// edges (as `push_edge_with` does one by one). Returns the position of a stop, if any.
    fn merge(
        &mut self,
        nodes: &[u32],
        (pairs, valid): &Checked,
        at: usize,
        keys: &[f64],
        reporter: &mut Reporter<'_>,
        termination: &Termination,
    ) -> Option<usize> {
        let mut i = 0usize;
        for (j, &a) in nodes.iter().enumerate() {
            if reporter.tick((at + j) as u64, termination) {
                return Some(at + j);
            }
            let start = i;
            while pairs.get(i).is_some_and(|p| p.0 == a) {
                i += 1;
            }
            if i > valid.len() {
                // the deadline passed before this node's motions were all checked: the
                // nodes before it keep their edges
                reporter.stop(StopReason::Timeout);
                return Some(at + j);
            }
            let flags = &valid[start..i];
            for (&(a, b), &ok) in pairs[start..i].iter().zip(flags) {
                let state = if ok {
                    EdgeState::Valid
                } else if self.keep {
                    EdgeState::Invalid
                } else {
                    continue;
                };
                self.edges.push(Edge { a, b });
                if let Some(ws) = self.weights.as_mut() {
                    let key = |v: u32| key_of(keys, self.key_len, v);
                    ws.push(self.key_metric.distance(key(a), key(b)));
                }
                self.states.push(state);
                *self.counts.slot(state) += 1;
                if ok {
                    self.components.union(a, b);
                }
            }
            self.merged += (i - start) as u64;
        }
        None
    }
}

/// Checks the motions of `pairs` (node ids into `configs`) with the local planner, writing one
/// flag per pair into `ok`; in parallel with the `rayon` feature, results in pair order.
pub(crate) fn check_pairs(
    ctx: &PlanningContext<'_>,
    configs: &[f64],
    dof: usize,
    pairs: &[(u32, u32)],
    ok: &mut Vec<bool>,
) {
    check_pairs_until(ctx, configs, dof, pairs, ok, None);
}

/// Pairs checked between two looks at the clock in [`check_pairs_until`] (a look costs about
/// 25 ns, an exact point-robot motion check about 100 ns).
const CLOCK_EVERY: usize = 8;

/// [`check_pairs`] that stops checking once `deadline` has passed (looked at every
/// [`CLOCK_EVERY`] pairs): `ok` then holds the flags of the pairs up to the first one left
/// unchecked, fewer than `pairs`, so that a motion check at a fine resolution cannot hold
/// a run long past its time limit. Which pairs are checked depends on the clock, and so on
/// the thread count; without a deadline every pair is.
pub(crate) fn check_pairs_until(
    ctx: &PlanningContext<'_>,
    configs: &[f64],
    dof: usize,
    pairs: &[(u32, u32)],
    ok: &mut Vec<bool>,
    deadline: Option<std::time::Instant>,
) {
    let node = |i: u32| {
        let s = i as usize * dof;
        &configs[s..s + dof]
    };
    ok.clear();
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering::Relaxed};
    // once a look at the clock finds the deadline passed, no pair is checked any more; the
    // flags are kept up to the first pair left unchecked
    let expired = AtomicBool::new(false);
    let unchecked = AtomicUsize::new(usize::MAX);
    let timed = |(i, p): (usize, &(u32, u32))| {
        if let Some(deadline) = deadline
            && i.is_multiple_of(CLOCK_EVERY)
            && !expired.load(Relaxed)
            && std::time::Instant::now() >= deadline
        {
            expired.store(true, Relaxed);
        }
        if expired.load(Relaxed) {
            unchecked.fetch_min(i, Relaxed);
            return false;
        }
        match check_motion_by(ctx.local_planner, node(p.0), node(p.1), deadline) {
            Some(m) => m.is_valid(),
            // a motion check the deadline interrupted is left unchecked
            None => {
                expired.store(true, Relaxed);
                unchecked.fetch_min(i, Relaxed);
                false
            }
        }
    };
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        pairs
            .par_iter()
            .enumerate()
            .with_min_len(8)
            .with_max_len(64)
            .map(timed)
            .collect_into_vec(ok);
    }
    #[cfg(not(feature = "rayon"))]
    {
        ok.extend(pairs.iter().enumerate().map(timed));
    }
    ok.truncate(unchecked.into_inner());
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    #[test]
    fn a_round_too_big_for_the_time_left_is_halved_not_dropped() {
        // one node made in the last 100 s, 1,000 s left: at most 7 nodes fit in ROUND_MARGIN
        // of them, so 1,024 is halved to 4 (whatever the test's own pace, by far)
        let Some(began) = Instant::now().checked_sub(Duration::from_secs(100)) else {
            return; // a clock that started less than 100 s ago
        };
        let ten = Termination::after(Duration::from_secs(1000));
        assert!(!round_fits(&ten, began, 1, 1024));
        assert_eq!(fitting_round(&ten, began, 1, 1024), Some(4));
        assert_eq!(fitting_round(&ten, began, 1, 3), Some(3));
        // nothing made yet: nothing to estimate from, the round starts whole
        assert_eq!(fitting_round(&ten, began, 0, 1024), Some(1024));
        // no deadline: whole
        assert_eq!(
            fitting_round(&Termination::none(), began, 1, 1024),
            Some(1024)
        );
        // a deadline already past: not even one node
        let past = Termination {
            deadline: Some(began),
            max_samples: None,
        };
        assert_eq!(fitting_round(&past, began, 1, 1024), None);
    }
}
