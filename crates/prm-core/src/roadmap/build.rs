//! Building and growing a roadmap: sampling (§5.5.1) and connecting (§5.5.2).

use std::collections::HashSet;

use crate::PlanningContext;
use crate::control::{Control, Phase, Progress, Reporter, StopReason, Termination};
use crate::error::BuildRoadmapError;
use crate::neighbors::{NearestNeighbors, Neighbor};
use crate::options::{ConnectStrategy, Connection, RoadmapOptions};
use crate::sampling::{Mixed, Sampler, draw_batch, stream};

use super::{EdgeChecking, EdgeState, MAX_NODES, RejectedEdges, Roadmap};

/// Pairs checked per parallel chunk when connecting (fixed, so results never depend on the
/// thread count).
const CHUNK: usize = 512;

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

impl Roadmap {
    /// Builds a roadmap: draws `options.samples` collision-free configurations with
    /// `options.sampler` and connects each to its neighbours (`options.connection`) with the
    /// context's local planner (textbook §5.5.1 and §5.5.2).
    ///
    /// Stops early, returning the nodes and edges made so far, when `termination` ends or
    /// `progress` returns [`Control::Break`].
    ///
    /// # Errors
    /// - [`BuildRoadmapError::Options`] for invalid options;
    /// - [`BuildRoadmapError::WorkspaceRequired`] for a workspace metric without a map;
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
        let mut roadmap = Roadmap::empty(ctx, options)?;
        roadmap.set_rejected_edges(rejected);
        let report = roadmap.grow(ctx, options.samples, termination, progress)?;
        if roadmap.node_count() == 0 && options.samples > 0 && report.stopped.is_none() {
            return Err(BuildRoadmapError::NoValidSamples {
                attempts: report.samples_drawn,
            });
        }
        Ok(roadmap)
    }

    /// Adds up to `extra_samples` collision-free nodes and connects them (to each other and to
    /// the existing nodes) like [`build`](Self::build). The random sequence continues where the
    /// previous call ended, so `build(n)` then `grow(m)` is reproducible.
    ///
    /// Gives up after `extra_samples * attempts_per_sample` draws.
    ///
    /// # Errors
    /// [`BuildRoadmapError::DimensionMismatch`] or [`BuildRoadmapError::WorkspaceRequired`] when
    /// the context does not fit the roadmap; [`BuildRoadmapError::TooManyNodes`].
    pub fn grow(
        &mut self,
        ctx: &PlanningContext<'_>,
        extra_samples: usize,
        termination: &Termination,
        progress: &mut dyn FnMut(Progress) -> Control,
    ) -> Result<GrowReport, BuildRoadmapError> {
        let distance = self.check_context(ctx)?;
        let total = self.node_count() as u64 + extra_samples as u64;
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
        let first_new = self.node_count() as u32;
        let drawn_before = self.samples_drawn;
        let configs = self.draw_valid(ctx, &sampler, extra_samples, termination, &mut reporter);
        for q in configs.chunks_exact(self.dof) {
            self.push_node(q, &distance);
        }
        let mut report = GrowReport {
            nodes_added: self.node_count() - first_new as usize,
            samples_drawn: self.samples_drawn - drawn_before,
            ..GrowReport::default()
        };
        if reporter.stopped().is_none() {
            let new: Vec<u32> = (first_new..self.node_count() as u32).collect();
            let (edges, checks) = self.connect_nodes(ctx, &new, termination, &mut reporter);
            report.edges_added = edges;
            report.edge_checks = checks;
        }
        report.stopped = reporter.stopped();
        self.shrink();
        Ok(report)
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
        let mut found = Vec::with_capacity(wanted * dof);
        let mut attempts = 0u64;
        let mut batch_q = Vec::new();
        let mut batch_valid = Vec::new();
        let cap = (wanted / 50).max(256) as u64;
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
        let pairs = self.candidate_pairs(new);
        reporter.phase(Phase::Connecting, pairs.len() as u64);
        let forest = self.options.strategy == ConnectStrategy::Forest;
        let mut edges = 0usize;
        let mut checks = 0u64;
        let mut todo: Vec<(u32, u32)> = Vec::with_capacity(CHUNK);
        let mut ok: Vec<bool> = Vec::with_capacity(CHUNK);
        for (c, chunk) in pairs.chunks(CHUNK).enumerate() {
            if reporter.tick((c * CHUNK) as u64, termination) {
                break;
            }
            todo.clear();
            todo.extend(
                chunk
                    .iter()
                    .filter(|&&(a, b)| !forest || !self.components_ref().same(a, b)),
            );
            if self.checking == EdgeChecking::Lazy {
                // Lazy PRM: no local-planner call now, the edge is checked when a path uses it
                for &(a, b) in &todo {
                    let skip = (forest && self.components_ref().same(a, b))
                        || self.node_invalid(a)
                        || self.node_invalid(b);
                    if !skip {
                        self.push_edge_with(a, b, EdgeState::Unchecked);
                        edges += 1;
                    }
                }
                continue;
            }
            check_pairs(ctx, &self.configs, self.dof, &todo, &mut ok);
            checks += todo.len() as u64;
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
        }
        (edges, checks)
    }

    /// Candidate pairs of `new` in order, each unordered pair once, excluding existing edges.
    fn candidate_pairs(&self, new: &[u32]) -> Vec<(u32, u32)> {
        let lists: Vec<Vec<Neighbor>> = {
            #[cfg(feature = "rayon")]
            {
                use rayon::prelude::*;
                new.par_iter()
                    .with_min_len(64)
                    .map(|&id| {
                        let mut out = Vec::new();
                        self.candidates(id, &mut out);
                        out
                    })
                    .collect()
            }
            #[cfg(not(feature = "rayon"))]
            {
                new.iter()
                    .map(|&id| {
                        let mut out = Vec::new();
                        self.candidates(id, &mut out);
                        out
                    })
                    .collect()
            }
        };
        let first_new = new.first().copied().unwrap_or(u32::MAX);
        let contiguous = new
            .iter()
            .enumerate()
            .all(|(i, &id)| id == first_new.wrapping_add(i as u32));
        let total: usize = lists.iter().map(Vec::len).sum();
        let mut seen: HashSet<u64> = HashSet::new();
        let mut pairs = Vec::with_capacity(total);
        let key = |a: u32, b: u32| (u64::from(a.min(b)) << 32) | u64::from(a.max(b));
        for (&a, list) in new.iter().zip(&lists) {
            for n in list {
                let b = n.id;
                let both_new = if contiguous {
                    b >= first_new
                } else {
                    new.contains(&b)
                };
                if both_new {
                    // found from both ends: keep the occurrence of the node listed first
                    let dup = if contiguous {
                        b < a && lists[(b - first_new) as usize].iter().any(|m| m.id == a)
                    } else {
                        !seen.insert(key(a, b))
                    };
                    if dup {
                        continue;
                    }
                } else if self.has_edge(a, b) {
                    continue;
                }
                pairs.push((a, b));
            }
        }
        pairs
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
    let node = |i: u32| {
        let s = i as usize * dof;
        &configs[s..s + dof]
    };
    let one = |&(a, b): &(u32, u32)| ctx.local_planner.check_motion(node(a), node(b)).is_valid();
    ok.clear();
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        pairs
            .par_iter()
            .with_min_len(8)
            .map(one)
            .collect_into_vec(ok);
    }
    #[cfg(not(feature = "rayon"))]
    {
        ok.extend(pairs.iter().map(one));
    }
}
