use prm_core::*;
use proptest::prelude::*;

use crate::common::*;

fn build(scene: &Scene, local: &dyn LocalPlanner, opts: &RoadmapOptions) -> Roadmap {
    let space = square(0.05);
    let c = ctx(&space, scene, local);
    Roadmap::build(&c, opts, &Termination::none(), &mut no_progress).unwrap()
}

#[test]
fn nodes_are_free_and_edges_valid() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let r = build(
        &scene,
        &Exact(&scene),
        &RoadmapOptions::default().with_samples(400),
    );
    assert_eq!(r.node_count(), 400);
    assert!(r.edge_count() > 400);
    for (_, q) in r.nodes() {
        assert!(scene.free(q));
    }
    for (a, b, w) in r.edges() {
        assert!(scene.segment_free(r.node(a), r.node(b)));
        assert!((w - r.distance(a, b)).abs() < 1e-12);
    }
    let total: usize = r.components().iter().map(Vec::len).sum();
    assert_eq!(total, 400);
    assert_eq!(r.components().len(), r.component_count());
}

#[test]
fn k_nearest_graph_has_at_most_k_edges_found_per_node() {
    let scene = Scene::default();
    let opts = RoadmapOptions::default().with_samples(200).with_k(5);
    let r = build(&scene, &Exact(&scene), &opts);
    // every node is joined to its 5 nearest in free space (as source or target)
    for (id, _) in r.nodes() {
        assert!(r.degree(id) >= 5);
        for (n, _) in r.nearest_nodes(id, 5) {
            let e = r
                .find_edge(id, n)
                .expect("an edge to each of the 5 nearest");
            let (a, b, _) = r.edges().nth(e).unwrap();
            assert!((a, b) == (id, n) || (a, b) == (n, id));
        }
    }
    assert_eq!(r.component_count(), 1);
}

#[test]
fn forest_strategy_makes_a_forest() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let opts = RoadmapOptions::default()
        .with_samples(300)
        .with_strategy(ConnectStrategy::Forest);
    let r = build(&scene, &Exact(&scene), &opts);
    assert_eq!(r.edge_count(), r.node_count() - r.component_count());
}

#[test]
fn radius_and_k_star_connect() {
    let scene = Scene::default();
    let r = build(
        &scene,
        &Exact(&scene),
        &RoadmapOptions::default()
            .with_samples(200)
            .with_connection(Connection::Radius(1.5)),
    );
    for (a, b, _) in r.edges() {
        assert!(r.distance(a, b) <= 1.5);
    }
    let r = build(
        &scene,
        &Exact(&scene),
        &RoadmapOptions::default()
            .with_samples(200)
            .with_connection(Connection::KStar),
    );
    assert_eq!(r.component_count(), 1);
}

#[test]
fn samplers_work_and_grow_continues() {
    let scene = Scene::wall_with_gap(4.9, 5.1);
    for sampler in [
        SamplerKind::Uniform,
        SamplerKind::Gaussian { sigma: None },
        SamplerKind::Bridge { sigma: Some(0.8) },
    ] {
        let opts = RoadmapOptions::default()
            .with_samples(100)
            .with_sampler(sampler);
        let space = square(0.05);
        let local = Exact(&scene);
        let c = ctx(&space, &scene, &local);
        let mut r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
        assert_eq!(r.node_count(), 100, "{sampler:?}");
        let g = r
            .grow(&c, 50, &Termination::none(), &mut no_progress)
            .unwrap();
        assert_eq!(g.nodes_added, 50);
        assert_eq!(r.node_count(), 150);
        assert!(r.samples_drawn() >= 150);
        for (_, q) in r.nodes() {
            assert!(scene.free(q));
        }
    }
}

#[test]
fn ids_that_are_not_nodes_are_said_so() {
    let scene = Scene::default();
    let r = build(
        &scene,
        &Exact(&scene),
        &RoadmapOptions::default().with_samples(20),
    );
    for id in [NodeId(20), NodeId(u32::MAX)] {
        assert_eq!(r.component_of(id), None);
        assert!(!r.same_component(id, id));
        assert!(!r.same_component(NodeId(0), id));
        assert!(r.distance(NodeId(0), id).is_nan());
        assert!(r.node(id).is_empty());
    }
    assert_eq!(r.component_of(NodeId(0)), r.component_of(NodeId(0)));
    assert!(r.same_component(NodeId(3), NodeId(3)));
    assert_eq!(r.distance(NodeId(3), NodeId(3)), 0.0);
}

#[test]
fn a_growth_too_big_to_count_is_refused() {
    let scene = Scene::default();
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(10);
    let mut r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    // node count + usize::MAX overflowed (a debug panic; in release it wrapped and passed)
    let e = r
        .grow(&c, usize::MAX, &Termination::none(), &mut no_progress)
        .unwrap_err();
    assert!(
        matches!(
            e,
            BuildRoadmapError::TooManyNodes {
                nodes: u64::MAX,
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(r.node_count(), 10);
}

/// A workspace map of `count` points of dimension `dim` (at the origin).
struct Points {
    count: usize,
    dim: usize,
}

impl Workspace for Points {
    fn point_dim(&self) -> usize {
        self.dim
    }
    fn point_count(&self) -> usize {
        self.count
    }
    fn reference_points(&self, _: &[f64], out: &mut [f64]) {
        out.fill(0.0);
    }
}

#[test]
fn workspace_maps_must_give_coordinates_of_the_roadmaps_length() {
    let scene = Scene::default();
    let space = square(0.05);
    let local = Exact(&scene);
    let opts = RoadmapOptions::default()
        .with_samples(50)
        .with_metric(Metric::WorkspaceEuclidean);
    // no coordinates (a roadmap without edges, silently) or too many (an overflow)
    for (count, dim) in [(0, 2), (3, 0), (usize::MAX, 2), (1 << 20, 1 << 20)] {
        let map = Points { count, dim };
        let mut c = ctx(&space, &scene, &local);
        c.workspace = Some(&map);
        let e = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap_err();
        assert_eq!(
            e,
            BuildRoadmapError::UnusableWorkspace { points: count, dim },
            "{count} x {dim}"
        );
        assert!(
            e.to_string().contains("reference points of dimension"),
            "{e}"
        );
    }
    // a roadmap made with one map, grown or queried with another
    let c = ctx(&space, &scene, &local);
    let mut r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let other = Points { count: 3, dim: 2 };
    let mut c = ctx(&space, &scene, &local);
    c.workspace = Some(&other);
    let e = r
        .grow(&c, 10, &Termination::none(), &mut no_progress)
        .unwrap_err();
    assert_eq!(
        e,
        BuildRoadmapError::WorkspaceMismatch { roadmap: 4, map: 6 }
    );
    assert_eq!(r.node_count(), 50);
    let e = r
        .query(&c, &[1.0, 1.0], &[9.0, 9.0], &QueryOptions::default())
        .unwrap_err();
    assert_eq!(e, QueryError::WorkspaceMismatch { roadmap: 4, map: 6 });
    assert_eq!(
        e.to_string(),
        "the roadmap's nodes have 4 workspace coordinates each, but the workspace map gives 6"
    );
}

#[test]
fn workspace_metrics_need_a_map() {
    let scene = Scene::default();
    let space = square(0.05);
    let local = Exact(&scene);
    let mut c = ctx(&space, &scene, &local);
    c.workspace = None;
    let opts = RoadmapOptions::default().with_metric(Metric::WorkspaceMax);
    let e = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap_err();
    assert!(matches!(
        e,
        BuildRoadmapError::WorkspaceRequired {
            metric: Metric::WorkspaceMax
        }
    ));
    assert!(e.to_string().starts_with("metric `workspace-max` needs"));
    for m in Metric::ALL {
        let c = ctx(&space, &scene, &local);
        let r = Roadmap::build(
            &c,
            &RoadmapOptions::default().with_samples(100).with_metric(m),
            &Termination::none(),
            &mut no_progress,
        )
        .unwrap();
        assert_eq!(r.node_count(), 100);
        assert!(r.edge_count() > 100);
    }
}

#[test]
fn no_valid_samples_is_an_error() {
    let scene = Scene {
        boxes: vec![Aabb {
            min: [-1.0, -1.0],
            max: [11.0, 11.0],
        }],
        discs: vec![],
    };
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(10);
    let e = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap_err();
    assert_eq!(e, BuildRoadmapError::NoValidSamples { attempts: 1000 });
}

#[test]
fn break_stops_the_build() {
    let scene = Scene::default();
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut calls = 0;
    let mut stop = |_: Progress| {
        calls += 1;
        if calls > 3 {
            Control::Break
        } else {
            Control::Continue
        }
    };
    let r = Roadmap::build(
        &c,
        &RoadmapOptions::default().with_samples(5000),
        &Termination::none(),
        &mut stop,
    )
    .unwrap();
    assert!(r.node_count() < 5000);
}

#[test]
fn progress_is_reported_about_every_percent() {
    let scene = Scene::default();
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut phases = Vec::new();
    let mut count = 0usize;
    let mut cb = |p: Progress| {
        count += 1;
        if phases.last() != Some(&p.phase) {
            phases.push(p.phase);
        }
        assert!(p.done <= p.total);
        Control::Continue
    };
    Roadmap::build(
        &c,
        &RoadmapOptions::default().with_samples(2000),
        &Termination::none(),
        &mut cb,
    )
    .unwrap();
    assert_eq!(phases, vec![Phase::Sampling, Phase::Connecting]);
    assert!(count <= 250, "{count} reports");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Every edge of a roadmap built with the exact local planner, and every edge of one built
    /// with the sampled straight-line planner, passes a 10x finer independent check (for the
    /// sampled planner against obstacles shrunk by the resolution, the most a sampled check
    /// can miss).
    #[test]
    fn edges_pass_a_finer_check(seed in 0u64..1000, nd in 1usize..5) {
        let mut scene = Scene::default();
        let mut rng = seed;
        let mut next = || { rng = prm_core::sampling::splitmix64(rng); (rng >> 11) as f64 / (1u64 << 53) as f64 };
        for _ in 0..nd {
            scene.discs.push(Disc { center: [10.0 * next(), 10.0 * next()], radius: 0.5 + 1.5 * next() });
            let (x, y) = (10.0 * next(), 10.0 * next());
            scene.boxes.push(Aabb { min: [x, y], max: [x + 0.3 + 2.0 * next(), y + 0.3 + 2.0 * next()] });
        }
        let res = 0.05;
        let space = square(res);
        let exact = Exact(&scene);
        let c = ctx(&space, &scene, &exact);
        let opts = RoadmapOptions::default().with_samples(150).with_seed(seed);
        let r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
        for (a, b, _) in r.edges() {
            prop_assert!(scene.dense_free(r.node(a), r.node(b), res / 10.0));
        }
        let sampled = StraightLine::new(&space, &scene);
        let c = ctx(&space, &scene, &sampled);
        let r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
        let mut shrunk = scene.clone();
        for b in &mut shrunk.boxes { for k in 0..2 { b.min[k] += res; b.max[k] -= res; } }
        for d in &mut shrunk.discs { d.radius -= res; }
        for (a, b, _) in r.edges() {
            prop_assert!(shrunk.dense_free(r.node(a), r.node(b), res / 10.0));
        }
    }
}

/// The edges (in order) that connecting the consecutive new nodes `new` of `r` must have
/// added, by the textbook's sequential procedure with a brute-force neighbour search: for
/// each new node in turn, its `k` nearest (by distance, then id), each unordered pair once
/// (from the node listed first), no pair with an edge that was there before, checked with
/// `local`, valid pairs in order (and invalid ones too with `keep`).
fn reference_edges(
    r: &Roadmap,
    new: std::ops::Range<u32>,
    k: usize,
    existing: &[(NodeId, NodeId)],
    local: &dyn LocalPlanner,
    keep: bool,
) -> Vec<(NodeId, NodeId, EdgeState)> {
    let km = r.key_metric();
    let key_len = r.node_key(NodeId(0)).len();
    let mut lin = LinearNeighbors::new(km, key_len);
    let keys: Vec<f64> = (0..r.node_count() as u32)
        .flat_map(|i| r.node_key(NodeId(i)).to_vec())
        .collect();
    for i in 0..r.node_count() as u32 {
        lin.insert(&keys, i);
    }
    let knn = |a: u32| {
        let mut out = Vec::new();
        lin.nearest(&keys, r.node_key(NodeId(a)), k, Some(a), &mut out);
        out.into_iter().map(|n| n.id).collect::<Vec<u32>>()
    };
    let lists: Vec<Vec<u32>> = new.clone().map(knn).collect();
    let had = |a: u32, b: u32| {
        existing
            .iter()
            .any(|&(x, y)| (x.0, y.0) == (a, b) || (x.0, y.0) == (b, a))
    };
    let mut out = Vec::new();
    for a in new.clone() {
        for &b in &lists[(a - new.start) as usize] {
            if new.contains(&b) {
                if b < a && lists[(b - new.start) as usize].contains(&a) {
                    continue;
                }
            } else if had(a, b) {
                continue;
            }
            let valid = local
                .check_motion(r.node(NodeId(a)), r.node(NodeId(b)))
                .is_valid();
            if valid {
                out.push((NodeId(a), NodeId(b), EdgeState::Valid));
            } else if keep {
                out.push((NodeId(a), NodeId(b), EdgeState::Invalid));
            }
        }
    }
    out
}

/// The components of the valid edges, as a canonical labelling (each node labelled with the
/// smallest id of its component).
fn component_labels(r: &Roadmap) -> Vec<u32> {
    let n = r.node_count();
    let mut label: Vec<u32> = (0..n as u32).collect();
    // relax to a fixed point: small graphs only
    loop {
        let mut changed = false;
        for ((a, b, _), s) in r.edges().zip(r.edge_states()) {
            if *s == EdgeState::Invalid {
                continue;
            }
            let m = label[a.index()].min(label[b.index()]);
            for v in [a, b] {
                if label[v.index()] != m {
                    label[v.index()] = m;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    label
}

/// Roadmaps of more nodes than one segment of the connection pipeline (8192) have exactly
/// the edges, in the same order, of the sequential procedure, with the components of those
/// edges, for a fresh build, a growth by many nodes (the neighbour index rebuilt at once)
/// and a growth by few (inserted), with rejected edges discarded or kept.
#[test]
fn big_builds_and_growths_match_the_sequential_procedure() {
    let scene = Scene::wall_with_gap(4.8, 5.2);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    for keep in [RejectedEdges::Discard, RejectedEdges::Keep] {
        let opts = RoadmapOptions::default().with_samples(9000).with_seed(5);
        let mut r =
            Roadmap::build_with(&c, &opts, keep, &Termination::none(), &mut no_progress).unwrap();
        let k = 10;
        let mut expected =
            reference_edges(&r, 0..9000, k, &[], &local, keep == RejectedEdges::Keep);
        let mut start = 0u32;
        for extra in [4000usize, 300] {
            let got: Vec<_> = r
                .edges()
                .zip(r.edge_states())
                .map(|((a, b, _), s)| (a, b, *s))
                .collect();
            assert_eq!(got, expected, "{keep:?}, nodes from {start}");
            let labels = component_labels(&r);
            for i in 0..r.node_count() as u32 {
                let same = r.same_component(NodeId(i), NodeId(labels[i as usize]));
                assert!(same, "node {i}");
            }
            let distinct = labels
                .iter()
                .enumerate()
                .filter(|&(i, &l)| i as u32 == l)
                .count();
            assert_eq!(r.component_count(), distinct);
            let existing: Vec<_> = r.edges().map(|(a, b, _)| (a, b)).collect();
            start = r.node_count() as u32;
            r.grow(&c, extra, &Termination::none(), &mut no_progress)
                .unwrap();
            let end = r.node_count() as u32;
            expected.extend(reference_edges(
                &r,
                start..end,
                k,
                &existing,
                &local,
                keep == RejectedEdges::Keep,
            ));
        }
        let got: Vec<_> = r
            .edges()
            .zip(r.edge_states())
            .map(|((a, b, _), s)| (a, b, *s))
            .collect();
        assert_eq!(got, expected, "{keep:?}, after growing");
    }
}

#[cfg(feature = "rayon")]
fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// What identifies a roadmap: its parts (nodes, edges with weights and states, counters)
/// and the representative of every node's component.
fn fingerprint(r: &Roadmap) -> (RoadmapParts, Vec<NodeId>) {
    let reps = r
        .nodes()
        .map(|(id, _)| r.component_of(id).unwrap())
        .collect();
    (r.to_parts(), reps)
}

/// Big roadmaps (several segments of the connection pipeline, bulk-built neighbour index)
/// are the same for 1, 2 and 4 threads, for k nearest and radius connections, a workspace
/// metric, kept rejected edges, and after growing.
#[cfg(feature = "rayon")]
#[test]
fn big_builds_do_not_depend_on_the_thread_count() {
    let scene = Scene::wall_with_gap(4.8, 5.2);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let cases = [
        (RoadmapOptions::default(), RejectedEdges::Discard),
        (RoadmapOptions::default(), RejectedEdges::Keep),
        (
            RoadmapOptions::default().with_connection(Connection::Radius(0.12)),
            RejectedEdges::Discard,
        ),
        (
            RoadmapOptions::default().with_metric(Metric::WorkspaceEuclidean),
            RejectedEdges::Discard,
        ),
    ];
    for (opts, keep) in cases {
        let opts = opts.with_samples(17_000).with_seed(9);
        let run = || {
            let mut r =
                Roadmap::build_with(&c, &opts, keep, &Termination::none(), &mut no_progress)
                    .unwrap();
            let built = fingerprint(&r);
            r.grow(&c, 6000, &Termination::none(), &mut no_progress)
                .unwrap();
            (built, fingerprint(&r))
        };
        let one = in_pool(1, run);
        assert_eq!(one, in_pool(2, run), "{:?} {keep:?}", opts.connection);
        assert_eq!(one, in_pool(4, run), "{:?} {keep:?}", opts.connection);
    }
}

/// A stop requested while connecting keeps the edges of the pairs merged before it: a prefix
/// of the full roadmap's edges, with their components, whatever the thread count.
#[test]
fn a_stop_while_connecting_keeps_a_prefix_of_the_edges() {
    let scene = Scene::wall_with_gap(4.8, 5.2);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(10_000).with_seed(3);
    let mut reports = 0usize;
    let mut count = |p: Progress| {
        reports += usize::from(p.phase == Phase::Connecting);
        Control::Continue
    };
    let full = Roadmap::build(&c, &opts, &Termination::none(), &mut count).unwrap();
    let all: Vec<_> = full.edges().collect();
    assert!(reports > 10, "{reports} reports");
    for stop_at in [1, 2, reports / 2, reports] {
        let stopped = |threads: usize| {
            let build = || {
                let mut calls = 0usize;
                let mut cb = |p: Progress| {
                    if p.phase == Phase::Connecting {
                        calls += 1;
                        if calls == stop_at {
                            return Control::Break;
                        }
                    }
                    Control::Continue
                };
                Roadmap::build(&c, &opts, &Termination::none(), &mut cb).unwrap()
            };
            #[cfg(feature = "rayon")]
            return in_pool(threads, build);
            #[cfg(not(feature = "rayon"))]
            {
                let _ = threads;
                build()
            }
        };
        let r = stopped(1);
        let edges: Vec<_> = r.edges().collect();
        assert!(edges.len() < all.len(), "stop at report {stop_at}");
        assert_eq!(edges[..], all[..edges.len()], "stop at report {stop_at}");
        assert_eq!(r.edge_state_counts().valid as usize, edges.len());
        let labels = component_labels(&r);
        let distinct = labels
            .iter()
            .enumerate()
            .filter(|&(i, &l)| i as u32 == l)
            .count();
        assert_eq!(r.component_count(), distinct);
        for (i, &l) in labels.iter().enumerate() {
            assert!(r.same_component(NodeId(i as u32), NodeId(l)));
        }
        assert_eq!(fingerprint(&r), fingerprint(&stopped(2)));
    }
}

/// A sample budget that runs out while the nodes are drawn ends the drawing, not the
/// connection: the nodes drawn are connected as in a build without the budget.
#[test]
fn a_sample_budget_still_connects_the_nodes_drawn() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(400).with_seed(2);
    let budget = Termination::none().with_max_samples(300);
    let mut r = Roadmap::empty(&c, &opts).unwrap();
    let g = r.grow(&c, 400, &budget, &mut no_progress).unwrap();
    assert_eq!(g.stopped, Some(StopReason::SampleBudget));
    assert_eq!(r.samples_drawn(), 300);
    assert!(r.node_count() > 0 && r.node_count() < 300);
    assert!(r.edge_count() > r.node_count(), "{} edges", r.edge_count());
    assert_eq!(g.edges_added, r.edge_count());
    // the same nodes and edges as an unbudgeted build of the nodes drawn
    let full = Roadmap::build(
        &c,
        &opts.clone().with_samples(r.node_count()),
        &Termination::none(),
        &mut no_progress,
    )
    .unwrap();
    assert_eq!(full.node_count(), r.node_count());
    assert_eq!(full.edge_count(), r.edge_count());
}

/// A `k` far above the node count (a user's typo) connects every pair, without sizing any
/// buffer by `k`.
#[test]
fn a_huge_k_is_every_other_node() {
    let scene = Scene::default();
    let opts = RoadmapOptions::default()
        .with_samples(30)
        .with_k(usize::MAX / 2);
    let r = build(&scene, &Exact(&scene), &opts);
    assert_eq!(r.node_count(), 30);
    assert_eq!(r.edge_count(), 30 * 29 / 2);
}

/// With a deadline the roadmap grows in rounds, each connected before the next: up to 1024
/// samples one round, the same roadmap as without a deadline; a bigger one with a deadline
/// far away gives every node its edges; a deadline already passed gives an empty roadmap
/// (nothing was drawn), not nodes without edges.
#[test]
fn a_deadline_grows_connected_rounds() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let far = Termination::after(std::time::Duration::from_secs(3600));
    let small = RoadmapOptions::default().with_samples(1000).with_seed(3);
    let with = Roadmap::build(&c, &small, &far, &mut no_progress).unwrap();
    let without = Roadmap::build(&c, &small, &Termination::none(), &mut no_progress).unwrap();
    assert_eq!(with.to_parts(), without.to_parts());
    let opts = RoadmapOptions::default().with_samples(3000).with_seed(3);
    let r = Roadmap::build(&c, &opts, &far, &mut no_progress).unwrap();
    assert_eq!(r.node_count(), 3000);
    for (id, _) in r.nodes() {
        assert!(r.degree(id) > 0, "node {id:?} has no edge");
    }
    for (a, b, _) in r.edges() {
        assert!(scene.segment_free(r.node(a), r.node(b)));
    }
    let past = Termination {
        deadline: Some(std::time::Instant::now()),
        max_samples: None,
    };
    let r = Roadmap::build(&c, &opts, &past, &mut no_progress).unwrap();
    assert_eq!(r.node_count(), 0);
}

/// Rounds under a deadline have fixed sizes: any count of samples is drawn in full when the
/// deadline is far (a small last round is not mistaken for a timeout), and a slow progress
/// callback does not change the roadmap.
#[test]
fn deadline_rounds_do_not_depend_on_the_clock() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let far = || Termination::after(std::time::Duration::from_secs(3600));
    for n in [260, 1030, 2100] {
        let opts = RoadmapOptions::default().with_samples(n).with_seed(4);
        let mut r = Roadmap::empty(&c, &opts).unwrap();
        let g = r.grow(&c, n, &far(), &mut no_progress).unwrap();
        assert_eq!((r.node_count(), g.stopped), (n, None), "{n} samples");
    }
    let opts = RoadmapOptions::default().with_samples(2100).with_seed(4);
    let quick = Roadmap::build(&c, &opts, &far(), &mut no_progress).unwrap();
    let mut slow = |_: Progress| {
        std::thread::sleep(std::time::Duration::from_micros(300));
        Control::Continue
    };
    let slowed = Roadmap::build(&c, &opts, &far(), &mut slow).unwrap();
    assert_eq!(quick.to_parts(), slowed.to_parts());
}

/// Growing an existing roadmap under a deadline that passes: the rounds it started are
/// connected (a round the deadline interrupts while drawing is dropped, and a round is started
/// only if it fits in the time left), so the new nodes are not left without edges; only the
/// last round's checks can be cut by the deadline, and rounds double, so at most half of the
/// new nodes can lack their own edges.
#[test]
fn a_deadline_leaves_no_node_without_its_round() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(2000).with_seed(5);
    let mut r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let before = r.node_count();
    let mut slow = |_: Progress| {
        std::thread::sleep(std::time::Duration::from_micros(200));
        Control::Continue
    };
    let soon = Termination::after(std::time::Duration::from_millis(30));
    let g = r.grow(&c, 50_000, &soon, &mut slow).unwrap();
    assert_eq!(g.stopped, Some(StopReason::Timeout));
    assert!(r.node_count() < before + 50_000);
    let edgeless = (before..r.node_count())
        .filter(|&i| r.degree(NodeId(i as u32)) == 0)
        .count();
    assert!(
        edgeless * 2 <= (r.node_count() - before).max(1),
        "{edgeless} of {} new nodes have no edge",
        r.node_count() - before
    );
    for (a, b, _) in r.edges() {
        assert!(scene.segment_free(r.node(a), r.node(b)));
    }
}

/// A local planner whose every motion check is slow (a fine resolution): the deadline ends
/// the checks of the first round too, instead of waiting for its thousands of motions.
struct Slow<'a> {
    exact: Exact<'a>,
    calls: std::sync::atomic::AtomicUsize,
}

impl LocalPlanner for Slow<'_> {
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        self.calls
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        std::thread::sleep(std::time::Duration::from_millis(1));
        self.exact.check_motion(a, b)
    }
}

#[test]
fn a_deadline_ends_slow_motion_checks() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let slow = Slow {
        exact: Exact(&scene),
        calls: Default::default(),
    };
    let c = ctx(&space, &scene, &slow);
    // one round of 1000 nodes: about 6,000 motions, 3 s or more on two threads
    let opts = RoadmapOptions::default().with_samples(1000).with_seed(6);
    let soon = Termination::after(std::time::Duration::from_millis(20));
    let (r, g) = Roadmap::build_reporting(
        &c,
        &opts,
        (RejectedEdges::Discard, EdgeChecking::Eager),
        &soon,
        &mut no_progress,
    )
    .unwrap();
    assert_eq!(g.stopped, Some(StopReason::Timeout));
    let calls = slow.calls.load(std::sync::atomic::Ordering::Relaxed);
    assert!(calls < 1000, "{calls} motion checks after the deadline");
    assert_eq!(r.node_count(), 1000);
    assert!(r.edge_count() as u64 <= g.edge_checks && g.edge_checks <= calls as u64);
    for (a, b, _) in r.edges() {
        assert!(scene.segment_free(r.node(a), r.node(b)));
    }
    // the same build without a deadline checks every motion of the nodes
    let cheap = Exact(&scene);
    let c = ctx(&space, &scene, &cheap);
    let full = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    assert!(
        full.edge_count() > 4 * calls.max(1),
        "{} edges",
        full.edge_count()
    );
}
