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
