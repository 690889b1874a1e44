//! Revalidation: bringing a roadmap up to date with a changed scene by re-checking only the
//! nodes and edges a change can touch.
//!
//! The core knows no geometry, so the caller says what a change can touch: a predicate
//! `affected(a, b)` that is true when the robot's motion from `a` to `b` may meet an added,
//! moved or removed obstacle (for a node `q`, it is asked `affected(q, q)`). A conservative
//! bounding-volume test is enough: whatever it rules out keeps its state, which is right
//! because the check of a motion depends only on the obstacles the motion can touch.

use crate::PlanningContext;
use crate::error::BuildRoadmapError;

use super::{EdgeState, NodeState, Roadmap};

/// What one [`Roadmap::revalidate`] call did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct RevalidateReport {
    /// Nodes re-checked (those the predicate marked).
    pub nodes_checked: usize,
    /// Nodes that were valid and are now in collision.
    pub nodes_invalidated: usize,
    /// Nodes that were in collision and are now valid.
    pub nodes_restored: usize,
    /// Edges re-checked with the local planner.
    pub edges_checked: usize,
    /// Edges whose state became [`EdgeState::Invalid`].
    pub edges_invalidated: usize,
    /// Edges that were invalid and are valid again.
    pub edges_restored: usize,
    /// Components before the call.
    pub components_before: usize,
    /// Components after the call.
    pub components_after: usize,
}

impl RevalidateReport {
    /// Nodes whose state changed.
    pub fn nodes_changed(&self) -> usize {
        self.nodes_invalidated + self.nodes_restored
    }

    /// Edges whose state changed.
    pub fn edges_changed(&self) -> usize {
        self.edges_invalidated + self.edges_restored
    }
}

/// Maps `f` over `0..n` (in parallel with the `rayon` feature), results in index order.
fn map_indices<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().with_min_len(256).map(f).collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        (0..n).map(f).collect()
    }
}

impl Roadmap {
    /// Re-checks, against the context's (changed) scene, the nodes `q` with `affected(q, q)`
    /// and the edges `a`-`b` with `affected(a, b)`, then recomputes the components.
    ///
    /// - A re-checked node becomes [`NodeState::Valid`] or [`NodeState::Invalid`] (invalid
    ///   also when it lies outside the context's space: bounds can shrink).
    /// - Every edge at an invalid node becomes [`EdgeState::Invalid`] without a check.
    /// - A marked edge between valid nodes is checked with the local planner and becomes
    ///   valid or invalid; on a lazy roadmap an unchecked edge stays unchecked (the query
    ///   that uses it checks it).
    /// - Everything else keeps its state. For the result to equal a check of everything from
    ///   scratch ([`revalidate_all`](Self::revalidate_all)), `affected` must be true for
    ///   every motion that can touch an added, moved or removed obstacle.
    ///
    /// # Errors
    /// [`BuildRoadmapError::DimensionMismatch`], [`BuildRoadmapError::WorkspaceRequired`] or
    /// [`BuildRoadmapError::WorkspaceMismatch`] when the context does not fit the roadmap.
    ///
    /// # Complexity
    /// `n + m` predicate calls, plus one validity check per marked node and one local-planner
    /// call per marked edge (in parallel with the `rayon` feature), plus `O(n + m)` for the
    /// components.
    pub fn revalidate(
        &mut self,
        ctx: &PlanningContext<'_>,
        affected: &(dyn Fn(&[f64], &[f64]) -> bool + Sync),
    ) -> Result<RevalidateReport, BuildRoadmapError> {
        self.check_context(ctx)?;
        let mut report = RevalidateReport {
            components_before: self.component_count(),
            ..RevalidateReport::default()
        };
        // nodes
        let node_marks: Vec<Option<bool>> = {
            let this = &*self;
            map_indices(this.node_count(), |i| {
                let q = this.node(super::NodeId(i as u32));
                // (out of the space's bounds is invalid: the scene's bounds may have shrunk)
                affected(q, q).then(|| ctx.space.contains(q) && ctx.checker.is_valid(q))
            })
        };
        let mut restored = vec![false; self.node_count()];
        for (i, mark) in node_marks.into_iter().enumerate() {
            let Some(valid) = mark else { continue };
            report.nodes_checked += 1;
            let new = if valid {
                NodeState::Valid
            } else {
                NodeState::Invalid
            };
            let old = std::mem::replace(&mut self.node_states[i], new);
            match (old, new) {
                (NodeState::Valid, NodeState::Invalid) => report.nodes_invalidated += 1,
                (NodeState::Invalid, NodeState::Valid) => {
                    report.nodes_restored += 1;
                    restored[i] = true;
                }
                _ => {}
            }
        }
        // edges: decide what to do with each, then check the marked ones
        enum Todo {
            Keep,
            Invalid,
            Check,
        }
        let todo: Vec<Todo> = {
            let this = &*self;
            map_indices(this.edge_count(), |e| {
                let Some((a, b)) = this.raw_edges().get(e).map(|x| (x.a, x.b)) else {
                    return Todo::Keep;
                };
                if this.node_invalid(a) || this.node_invalid(b) {
                    return Todo::Invalid;
                }
                let state = this.edge_states[e];
                let marked = (state == EdgeState::Invalid
                    && (restored[a as usize] || restored[b as usize]))
                    || affected(this.node(super::NodeId(a)), this.node(super::NodeId(b)));
                match (marked, state) {
                    (false, _) => Todo::Keep,
                    (true, EdgeState::Unchecked) => Todo::Keep,
                    (true, _) => Todo::Check,
                }
            })
        };
        let mut check = Vec::new();
        for (e, t) in todo.iter().enumerate() {
            match t {
                Todo::Keep => {}
                Todo::Invalid => {
                    if self.edge_states[e] != EdgeState::Invalid {
                        report.edges_invalidated += 1;
                        self.set_edge_state(e, EdgeState::Invalid);
                    }
                }
                Todo::Check => check.push(e),
            }
        }
        report.edges_checked = check.len();
        let before: Vec<EdgeState> = check.iter().map(|&e| self.edge_states[e]).collect();
        self.recheck_edges(ctx, &check);
        for (&e, &old) in check.iter().zip(&before) {
            match (old, self.edge_states[e]) {
                (EdgeState::Invalid, EdgeState::Valid) => report.edges_restored += 1,
                (EdgeState::Valid, EdgeState::Invalid) => report.edges_invalidated += 1,
                _ => {}
            }
        }
        self.rebuild_components();
        report.components_after = self.component_count();
        Ok(report)
    }

    /// Checks every node and every checked edge from scratch: `revalidate` with a predicate
    /// that marks everything. The oracle that [`revalidate`](Self::revalidate) is tested
    /// against.
    ///
    /// # Errors
    /// As [`revalidate`](Self::revalidate).
    pub fn revalidate_all(
        &mut self,
        ctx: &PlanningContext<'_>,
    ) -> Result<RevalidateReport, BuildRoadmapError> {
        self.revalidate(ctx, &|_, _| true)
    }

    /// Re-checks only the nodes `q` with `affected(q)`, and marks the edges at nodes now in
    /// collision invalid (without re-checking other edges). Use
    /// [`revalidate`](Self::revalidate) to bring edges up to date too.
    ///
    /// # Errors
    /// As [`revalidate`](Self::revalidate).
    pub fn revalidate_nodes(
        &mut self,
        ctx: &PlanningContext<'_>,
        affected: &(dyn Fn(&[f64]) -> bool + Sync),
    ) -> Result<RevalidateReport, BuildRoadmapError> {
        // nodes are asked as (q, q); no edge is a point motion unless both ends are equal,
        // and such an edge touches exactly what its node touches
        self.revalidate(ctx, &|a, b| a == b && affected(a))
    }

    /// Checks the edges `edges` with the local planner (in parallel with the `rayon`
    /// feature) and stores their states; returns how many are invalid. Components are not
    /// recomputed.
    pub(crate) fn recheck_edges(&mut self, ctx: &PlanningContext<'_>, edges: &[usize]) -> usize {
        let pairs: Vec<(u32, u32)> = edges
            .iter()
            .map(|&e| self.raw_edges().get(e).map_or((0, 0), |x| (x.a, x.b)))
            .collect();
        let mut ok = Vec::new();
        super::build::check_pairs(ctx, &self.configs, self.dof, &pairs, &mut ok);
        let mut invalid = 0;
        for (&e, &valid) in edges.iter().zip(&ok) {
            let state = if valid {
                EdgeState::Valid
            } else {
                invalid += 1;
                EdgeState::Invalid
            };
            self.set_edge_state(e, state);
        }
        invalid
    }
}
