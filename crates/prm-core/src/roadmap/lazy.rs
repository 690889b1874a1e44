//! Lazy PRM (Bohlin and Kavraki): build without checking edges, check only the edges a
//! query's candidate path uses, and remember what was learned.

use crate::PlanningContext;
use crate::control::{Control, Progress, Termination};
use crate::error::{BuildRoadmapError, QueryError};
use crate::options::{QueryOptions, RoadmapOptions};

use super::{EdgeChecking, EdgeState, QueryOutcome, RejectedEdges, Roadmap};

impl Roadmap {
    /// Builds a Lazy PRM: like [`build`](Self::build), nodes are sampled collision-free, but
    /// every candidate edge is stored as [`EdgeState::Unchecked`] without calling the local
    /// planner. Later [`grow`](Self::grow) calls stay lazy ([`EdgeChecking::Lazy`]).
    ///
    /// Components then join nodes by edges that are not known to be invalid, so a fresh lazy
    /// roadmap usually has one large component; [`query_lazy`](Self::query_lazy) finds out
    /// which edges really exist.
    ///
    /// # Errors
    /// As [`build`](Self::build).
    ///
    /// # Complexity
    /// `O(n log n)` neighbour searches and no local-planner calls for edges.
    pub fn build_lazy(
        ctx: &PlanningContext<'_>,
        options: &RoadmapOptions,
        termination: &Termination,
        progress: &mut dyn FnMut(Progress) -> Control,
    ) -> Result<Self, BuildRoadmapError> {
        Self::build_reporting(
            ctx,
            options,
            (RejectedEdges::Discard, EdgeChecking::Lazy),
            termination,
            progress,
        )
        .map(|(roadmap, _)| roadmap)
    }

    /// Answers a query like [`query`](Self::query) and keeps what it learned: every unchecked
    /// edge the query checked is stored as [`EdgeState::Valid`] or [`EdgeState::Invalid`]
    /// (and the components are recomputed when one was invalid), so later queries do not
    /// check it again.
    ///
    /// On a roadmap without unchecked edges this is exactly [`query`](Self::query).
    ///
    /// # Errors
    /// As [`query`](Self::query).
    ///
    /// # Complexity
    /// As [`query`](Self::query), plus `O(n + m)` to recompute the components when an edge
    /// turned out invalid.
    pub fn query_lazy(
        &mut self,
        ctx: &PlanningContext<'_>,
        start: &[f64],
        goal: &[f64],
        options: &QueryOptions,
    ) -> Result<QueryOutcome, QueryError> {
        let mut learned = Vec::new();
        let outcome = self.query_learning(ctx, start, goal, options, None, &mut learned)?;
        let mut blocked = false;
        for &(e, state) in &learned {
            self.set_edge_state(e as usize, state);
            blocked |= state == EdgeState::Invalid;
        }
        if blocked {
            self.rebuild_components();
        }
        Ok(outcome)
    }

    /// Checks every unchecked edge now (in parallel with the `rayon` feature) and returns how
    /// many turned out invalid; afterwards the roadmap is an ordinary (eager) one.
    ///
    /// # Errors
    /// [`BuildRoadmapError::DimensionMismatch`], [`BuildRoadmapError::WorkspaceRequired`] or
    /// [`BuildRoadmapError::WorkspaceMismatch`] when the context does not fit the roadmap;
    /// [`BuildRoadmapError::NodeOutOfBounds`] when a usable node lies outside the space.
    pub fn check_unchecked(
        &mut self,
        ctx: &PlanningContext<'_>,
    ) -> Result<usize, BuildRoadmapError> {
        self.check_context_and_nodes(ctx)?;
        let todo: Vec<usize> = (0..self.edge_count())
            .filter(|&e| self.edge_states[e] == EdgeState::Unchecked)
            .collect();
        let invalid = self.recheck_edges(ctx, &todo);
        self.rebuild_components();
        self.checking = EdgeChecking::Eager;
        Ok(invalid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ConfigSpace, StraightLine, no_progress};

    use crate::roadmap::test_roadmaps::wall_free as wall;

    #[test]
    fn lazy_answers_are_checked_and_remembered() {
        let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], 0.02).unwrap();
        // plan with a slightly thicker wall, so that the fine re-check below cannot find a
        // corner the resolution-spaced checks skipped
        let thick = |q: &[f64]| !(q[0] > 4.4 && q[0] < 5.6 && !(q[1] > 4.1 && q[1] < 5.9));
        let local = StraightLine::new(&space, &thick);
        let ctx = PlanningContext {
            space: &space,
            checker: &thick,
            local_planner: &local,
            workspace: None,
        };
        let opts = RoadmapOptions::default().with_samples(300).with_seed(2);
        let mut r =
            Roadmap::build_lazy(&ctx, &opts, &Termination::none(), &mut no_progress).unwrap();
        assert_eq!(r.edge_state_counts().unchecked as usize, r.edge_count());
        assert!(r.edge_count() > 0);
        let q = QueryOptions::default();
        let (s, g) = ([1.0, 1.0], [9.0, 2.0]);
        let plain = r.query(&ctx, &s, &g, &q).unwrap();
        let learned = r.query_lazy(&ctx, &s, &g, &q).unwrap();
        assert_eq!(plain, learned);
        let path = learned.path().expect("a path through the gap");
        for w in path
            .as_flat()
            .chunks_exact(2)
            .collect::<Vec<_>>()
            .windows(2)
        {
            let steps = 2000;
            for i in 0..=steps {
                let t = i as f64 / steps as f64;
                let p = [
                    w[0][0] + t * (w[1][0] - w[0][0]),
                    w[0][1] + t * (w[1][1] - w[0][1]),
                ];
                assert!(wall(&p), "lazy path collides at {p:?}");
            }
        }
        let c = r.edge_state_counts();
        assert!(c.valid > 0 && c.unchecked > 0);
        // a second query learns nothing new about the edges already checked
        let again = r.query_lazy(&ctx, &s, &g, &q).unwrap();
        assert_eq!(again.path(), learned.path());
        assert_eq!(r.edge_state_counts(), c);
        r.check_unchecked(&ctx).unwrap();
        assert_eq!(r.edge_state_counts().unchecked, 0);
    }
}
