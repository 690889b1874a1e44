//! The contraction hierarchy (`Heuristic::Hierarchy`, `Roadmap::prepare_queries`): searches on
//! it are optimal like Dijkstra's, routes are made of usable edges, queries answer as with
//! landmarks, it is dropped when the edges change, it is kept by `prepare_queries` where it
//! pays (a maze) and declined where it does not (dense or open roadmaps).

use prm_core::*;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::*;
use crate::landmarks::{
    PAIRS, answer, build, check_optimal, check_optimal_with, with_random_states,
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// On random roadmaps whose edges are made valid, invalid or unchecked at random, the
    /// hierarchy gives Dijkstra's cost (to rounding) from several sources to every node, over
    /// routes of usable edges (searched with `Heuristic::Hierarchy`, which makes the
    /// hierarchy on the first search, without the trial of `prepare_queries`).
    #[test]
    fn hierarchy_costs_equal_dijkstra(seed in 0u64..1_000_000, invalid in 0.0f64..0.4, unchecked in 0.0f64..0.4) {
        let scene = Scene::wall_with_gap(3.0, 4.0);
        let r = with_random_states(&build(&scene, 300, seed, EdgeChecking::Eager), seed, invalid, unchecked);
        prop_assert!(r.query_index().is_none());
        check_optimal_with(&r, &[0, 7, 123, 299], Heuristic::Hierarchy)?;
        prop_assert!(r.query_index().is_some(), "a 2-D roadmap with k = 6 contracts");
    }

    /// Weights that are not metric lengths (some below them), and parallel edges: A* and the
    /// hierarchy (which keeps the lightest of parallel edges) stay optimal.
    #[test]
    fn hierarchy_with_stored_weights_and_parallel_edges(seed in 0u64..1_000_000) {
        let scene = Scene::wall_with_gap(3.0, 4.0);
        let mut parts = build(&scene, 200, seed, EdgeChecking::Eager).to_parts();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for e in &mut parts.edges {
            e.2 *= rng.random_range(1.0..3.0);
        }
        let copies: Vec<_> = parts.edges.iter().step_by(3).map(|&(a, b, w)| (b, a, w * 0.5)).collect();
        parts.edges.extend(copies);
        parts.edge_states.clear();
        let r = Roadmap::from_parts(parts).unwrap();
        // A* first: weights below the metric lengths must not be pruned by the metric bound
        check_optimal(&r, &[0, 11, 199])?;
        check_optimal_with(&r, &[0, 11, 199], Heuristic::Hierarchy)?;
        prop_assert!(r.query_index().is_some());
    }
}

/// A query answers with the same cost and a valid path whether it searches the hierarchy or
/// runs A* with landmarks.
#[test]
fn queries_match_landmark_queries() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let plain = build(&scene, 1500, 9, EdgeChecking::Eager);
    let indexed = Roadmap::from_parts(plain.to_parts()).unwrap();
    assert!(indexed.query_index().is_none());
    let mut opts = QueryOptions::default();
    opts.heuristic = Heuristic::Hierarchy;
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut pairs: Vec<([f64; 2], [f64; 2])> = PAIRS.to_vec();
    while pairs.len() < 60 {
        let mut q = || [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)];
        let (s, g) = (q(), q());
        if scene.free(&s) && scene.free(&g) {
            pairs.push((s, g));
        }
    }
    let mut found = 0;
    for (s, g) in pairs {
        let a = answer(&plain, &scene, s, g);
        let b = indexed.query(&c, &s, &g, &opts).unwrap();
        match (a.solution(), b.solution()) {
            (Some(x), Some(y)) => {
                assert!(
                    (x.cost - y.cost).abs() <= 1e-9 * x.cost.max(1.0),
                    "{s:?} -> {g:?}: {} vs {}",
                    x.cost,
                    y.cost
                );
                let p = &y.path;
                for i in 1..p.len() {
                    assert!(scene.segment_free(p.waypoint(i - 1), p.waypoint(i)));
                }
                found += 1;
            }
            (x, y) => assert_eq!(x.is_some(), y.is_some(), "{s:?} -> {g:?}"),
        }
        // once made, the default searches it too
        assert_eq!(answer(&indexed, &scene, s, g), b);
    }
    assert!(found > 30);
    let index = indexed.query_index().expect("made by the first query");
    assert!(index.arcs >= indexed.edge_count() && index.memory_bytes > 0);
    // the hierarchy is counted in the roadmap's memory (beside the search layout a query
    // without landmarks makes too); it stores shortcuts only (16 bytes each) and 8 bytes a
    // node, original edges are read from the search adjacency
    let bare = Roadmap::from_parts(plain.to_parts()).unwrap();
    assert!(
        bare.search_with_heuristic(0, 1, Heuristic::Metric)
            .is_some()
    );
    assert_eq!(
        indexed.memory_bytes(),
        bare.memory_bytes() + index.memory_bytes
    );
    assert!(index.memory_bytes <= 16 * index.shortcuts * 11 / 10 + 8 * (indexed.node_count() + 1));
}

/// Lazy roadmaps: the hierarchy is searched over unchecked edges, a route's unchecked edges
/// are checked, and a blocked one sends the query on with landmarks; learning that an edge
/// is invalid drops the hierarchy (distances changed).
#[test]
fn lazy_queries_with_the_hierarchy() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let mut r = build(&scene, 800, 4, EdgeChecking::Lazy);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut opts = QueryOptions::default();
    opts.heuristic = Heuristic::Hierarchy;
    for &(s, g) in &PAIRS {
        let Some(sol) = r.query(&c, &s, &g, &opts).unwrap().solution().cloned() else {
            continue;
        };
        for i in 1..sol.path.len() {
            assert!(scene.segment_free(sol.path.waypoint(i - 1), sol.path.waypoint(i)));
        }
    }
    assert!(
        r.query_index().is_some(),
        "query() does not change the roadmap"
    );
    // learning that edges are valid keeps the hierarchy (distances are the same); learning
    // that one is in collision drops it
    for &(s, g) in &PAIRS {
        let before = r.edge_state_counts().invalid;
        r.query_lazy(&c, &s, &g, &opts).unwrap();
        if r.edge_state_counts().invalid > before {
            assert!(
                r.query_index().is_none(),
                "an edge found invalid drops the hierarchy"
            );
            break;
        }
        assert!(r.query_index().is_some(), "valid edges keep it");
    }
    assert!(
        r.edge_state_counts().invalid > 0,
        "the wall blocks some lazy edges"
    );
    check_optimal_with(&r, &[0, 99], Heuristic::Hierarchy).unwrap();
    assert!(r.query_index().is_some());
}

/// Growing adds nodes and edges: the hierarchy is dropped, and a new one can be made.
#[test]
fn growing_drops_the_hierarchy() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let mut r = build(&scene, 300, 2, EdgeChecking::Eager);
    r.search_with_heuristic(0, 1, Heuristic::Hierarchy);
    assert!(r.query_index().is_some());
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    r.grow(&c, 100, &Termination::none(), &mut no_progress)
        .unwrap();
    assert!(r.query_index().is_none());
    check_optimal_with(&r, &[0, 350], Heuristic::Hierarchy).unwrap();
    assert!(r.query_index().is_some());
}

/// A roadmap around a wall with a gap with k = 150, far above the hierarchy's degree limit.
fn dense() -> (Scene, Roadmap) {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default()
        .with_samples(400)
        .with_seed(1)
        .with_k(150);
    let r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    (scene, r)
}

/// A dense roadmap (k far above the hierarchy's degree limit) is declined, and queries keep
/// working with landmarks.
#[test]
fn dense_roadmaps_are_declined() {
    let (scene, r) = dense();
    assert_eq!(
        r.prepare_queries(),
        Err(QueryIndexDeclined::DoesNotContract)
    );
    assert_eq!(r.query_index(), None);
    let (s, g) = PAIRS[0];
    assert!(answer(&r, &scene, s, g).path().is_some());
    check_optimal_with(&r, &[0], Heuristic::Hierarchy).unwrap();
    assert_eq!(r.query_index(), None, "the decision stands");
}

/// The same roadmap gives the same hierarchy and the same answers, twice.
#[test]
fn hierarchy_is_deterministic() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let a = build(&scene, 1000, 5, EdgeChecking::Eager);
    let b = Roadmap::from_parts(a.to_parts()).unwrap();
    assert_eq!(a.prepare_queries(), b.prepare_queries());
    for &(s, g) in &PAIRS {
        assert_eq!(answer(&a, &scene, s, g), answer(&b, &scene, s, g));
    }
}

/// A zigzag maze in `[0, 10]²`: four walls, with gaps at alternating ends.
fn maze() -> Scene {
    let wall = |y: f64, from: f64, to: f64| Aabb {
        min: [from, y - 0.15],
        max: [to, y + 0.15],
    };
    Scene {
        boxes: vec![
            wall(2.0, -1.0, 8.8),
            wall(4.0, 1.2, 11.0),
            wall(6.0, -1.0, 8.8),
            wall(8.0, 1.2, 11.0),
        ],
        discs: vec![],
    }
}

/// In a maze, where A* with landmarks explores most of the roadmap, `prepare_queries` keeps
/// the hierarchy, and the default queries search it with the same costs.
#[test]
fn prepare_queries_keeps_the_hierarchy_where_it_pays() {
    let scene = maze();
    let plain = build(&scene, 3000, 1, EdgeChecking::Eager);
    let indexed = Roadmap::from_parts(plain.to_parts()).unwrap();
    let index = indexed.prepare_queries().expect("a maze pays");
    assert_eq!(indexed.query_index(), Some(index));
    assert_eq!(indexed.prepare_queries(), Ok(index), "prepared once");
    let mut found = 0;
    for (s, g) in [
        ([1.0, 1.0], [9.0, 9.0]),
        ([9.5, 1.0], [0.5, 9.0]),
        ([5.0, 3.0], [5.0, 7.0]),
    ] {
        let (a, b) = (answer(&plain, &scene, s, g), answer(&indexed, &scene, s, g));
        if let (Some(x), Some(y)) = (a.solution(), b.solution()) {
            assert!(
                (x.cost - y.cost).abs() <= 1e-9 * x.cost,
                "{} vs {}",
                x.cost,
                y.cost
            );
            found += 1;
        }
    }
    assert_eq!(found, 3);
    check_optimal(&indexed, &[0, 1500]).unwrap();
}

/// The hierarchy depends on the graph only: a roadmap grown in steps and its copy rebuilt from
/// parts (whose search numbering differs) get the same one, and the same answers.
#[test]
fn hierarchy_does_not_depend_on_the_search_numbering() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut grown = build(&scene, 300, 8, EdgeChecking::Eager);
    for _ in 0..3 {
        grown
            .grow(&c, 150, &Termination::none(), &mut no_progress)
            .unwrap();
    }
    let copy = Roadmap::from_parts(grown.to_parts()).unwrap();
    let mut opts = QueryOptions::default();
    opts.heuristic = Heuristic::Hierarchy;
    for &(s, g) in &PAIRS {
        let a = grown.query(&c, &s, &g, &opts).unwrap();
        let b = copy.query(&c, &s, &g, &opts).unwrap();
        assert_eq!(a, b, "{s:?} -> {g:?}");
    }
    assert!(grown.query_index().is_some());
    assert_eq!(grown.query_index(), copy.query_index());
}

/// A roadmap file keeps the query index: the loaded roadmap searches the saved hierarchy
/// (checked, not recomputed) with the same answers, and saves the same bytes again.
#[test]
fn saved_query_index_is_loaded() {
    let scene = maze();
    let r = build(&scene, 3000, 1, EdgeChecking::Eager);
    let plain_bytes = r.to_bytes(b"scene", b"");
    let index = r.prepare_queries().expect("a maze pays");
    let bytes = r.to_bytes(b"scene", b"");
    assert!(bytes.len() > plain_bytes.len() + 16 * index.arcs);
    let loaded = Roadmap::from_bytes(&bytes).unwrap().roadmap;
    let again = loaded.query_index().expect("loaded with its index");
    assert_eq!(
        (again.shortcuts, again.arcs, again.core),
        (index.shortcuts, index.arcs, index.core)
    );
    assert_eq!(loaded.prepare_queries(), Ok(again), "not made again");
    for (s, g) in [
        ([1.0, 1.0], [9.0, 9.0]),
        ([9.5, 1.0], [0.5, 9.0]),
        ([5.0, 3.0], [5.0, 7.0]),
    ] {
        let a = answer(&r, &scene, s, g);
        assert!(a.path().is_some());
        assert_eq!(a, answer(&loaded, &scene, s, g));
    }
    check_optimal(&loaded, &[0, 1500]).unwrap();
    assert_eq!(loaded.to_bytes(b"scene", b""), bytes);
    // a roadmap without a decision writes no index section
    let fresh = Roadmap::from_bytes(&plain_bytes).unwrap().roadmap;
    assert_eq!(fresh.query_index(), None);
    assert_eq!(fresh.to_bytes(b"scene", b""), plain_bytes);
}

/// A declined index is saved as a decision too, so that a loaded roadmap does not spend the
/// contraction again to decline it; changing the edges drops a loaded index as a made one.
#[test]
fn saved_decisions_stand_until_the_edges_change() {
    let (_, dense) = dense();
    let before = dense.to_bytes(b"", b"").len();
    assert_eq!(
        dense.prepare_queries(),
        Err(QueryIndexDeclined::DoesNotContract)
    );
    let bytes = dense.to_bytes(b"", b"");
    assert!(bytes.len() > before, "the decision is saved");
    let loaded = Roadmap::from_bytes(&bytes).unwrap().roadmap;
    assert_eq!(loaded.query_index(), None);
    assert_eq!(loaded.to_bytes(b"", b""), bytes, "and kept");

    let maze = maze();
    let space = square(0.05);
    let local = Exact(&maze);
    let c = ctx(&space, &maze, &local);
    let r = build(&maze, 1500, 3, EdgeChecking::Eager);
    r.prepare_queries().expect("a maze pays");
    let mut loaded = Roadmap::from_bytes(&r.to_bytes(b"", b"")).unwrap().roadmap;
    assert!(loaded.query_index().is_some());
    loaded
        .grow(&c, 50, &Termination::none(), &mut no_progress)
        .unwrap();
    assert_eq!(loaded.query_index(), None, "growing drops it");
    check_optimal_with(&loaded, &[0, 1520], Heuristic::Hierarchy).unwrap();
}

/// The open cube `[0, 10]^dims` (every configuration free), a roadmap of `samples` nodes.
fn open_roadmap(dims: usize, samples: usize) -> Roadmap {
    let space = ConfigSpace::new(vec![[0.0, 10.0]; dims], 0.05).unwrap();
    let free = |_: &[f64]| true;
    let local = StraightLine::new(&space, &free);
    let c = plain_ctx(&space, &free, &local);
    let opts = RoadmapOptions::default().with_samples(samples).with_seed(2);
    Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap()
}

/// Above three dimensions the query index is declined at once, saying why, without a
/// contraction, and the decision is saved; 2-D and 3-D roadmaps are still tried.
#[test]
fn roadmaps_of_more_than_three_dimensions_are_declined_without_contracting() {
    for dims in [4, 7] {
        let r = open_roadmap(dims, 300);
        assert_eq!(
            r.prepare_queries(),
            Err(QueryIndexDeclined::TooManyDimensions),
            "{dims}-D"
        );
        let why = QueryIndexDeclined::TooManyDimensions.to_string();
        assert!(why.contains("more than three dimensions"), "{why}");
        assert!(why.contains("no contraction was tried"), "{why}");
        // saved with the roadmap, and read back as such
        let loaded = Roadmap::from_bytes(&r.to_bytes(b"", b"")).unwrap().roadmap;
        assert_eq!(
            loaded.query_index_decision(),
            Some(Err(QueryIndexDeclined::TooManyDimensions))
        );
        // a query that asks for the hierarchy still answers
        let r = open_roadmap(dims, 300);
        let (a, b) = (r.node(NodeId(0)).to_vec(), r.node(NodeId(1)).to_vec());
        let space = ConfigSpace::new(vec![[0.0, 10.0]; dims], 0.05).unwrap();
        let free = |_: &[f64]| true;
        let local = StraightLine::new(&space, &free);
        let c = plain_ctx(&space, &free, &local);
        let mut q = QueryOptions::default();
        q.heuristic = Heuristic::Hierarchy;
        assert!(r.query(&c, &a, &b, &q).unwrap().path().is_some());
    }
    for dims in [2, 3] {
        let decision = open_roadmap(dims, 300).prepare_queries();
        assert_ne!(
            decision.err(),
            Some(QueryIndexDeclined::TooManyDimensions),
            "{dims}-D"
        );
    }
}
