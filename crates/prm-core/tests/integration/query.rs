use prm_core::*;
use proptest::prelude::*;

use crate::common::*;

fn setup(scene: &Scene, samples: usize, seed: u64) -> Roadmap {
    let space = square(0.05);
    let local = Exact(scene);
    let c = ctx(&space, scene, &local);
    let opts = RoadmapOptions::default()
        .with_samples(samples)
        .with_seed(seed);
    Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap()
}

#[test]
fn finds_a_valid_path_through_the_gap() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let r = setup(&scene, 500, 1);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let out = r
        .query(&c, &[1.0, 1.0], &[9.0, 1.0], &QueryOptions::default())
        .unwrap();
    let s = out.solution().expect("a path");
    assert_eq!(s.path.start(), &[1.0, 1.0]);
    assert_eq!(s.path.end(), &[9.0, 1.0]);
    assert!(!s.nodes.is_empty());
    for w in s.path.waypoints().collect::<Vec<_>>().windows(2) {
        assert!(scene.dense_free(w[0], w[1], 0.005));
    }
    // A* cost equals the metric length of the path (ConfigEuclidean: its length)
    assert!((s.cost - s.path.length()).abs() < 1e-9);
}

#[test]
fn direct_line_first() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let r = setup(&scene, 100, 1);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let out = r
        .query(&c, &[1.0, 1.0], &[3.0, 8.0], &QueryOptions::default())
        .unwrap();
    let s = out.solution().unwrap();
    assert!(s.nodes.is_empty());
    assert_eq!(s.path.len(), 2);
}

#[test]
fn blocked_wall_answers_no_path() {
    let scene = Scene {
        boxes: vec![Aabb {
            min: [4.5, -1.0],
            max: [5.5, 11.0],
        }],
        discs: vec![],
    };
    let r = setup(&scene, 300, 2);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let out = r
        .query(&c, &[1.0, 1.0], &[9.0, 1.0], &QueryOptions::default())
        .unwrap();
    assert_eq!(
        out,
        QueryOutcome::NoPath {
            reason: NoPathReason::DifferentComponents {
                nodes: 300,
                components: r.component_count()
            }
        }
    );
    // the start boxed in
    let mut boxed = scene.clone();
    boxed.boxes.push(Aabb {
        min: [0.5, 0.5],
        max: [0.9, 3.0],
    });
    boxed.boxes.push(Aabb {
        min: [1.1, 0.5],
        max: [1.5, 3.0],
    });
    boxed.boxes.push(Aabb {
        min: [0.5, 0.5],
        max: [1.5, 0.9],
    });
    boxed.boxes.push(Aabb {
        min: [0.5, 1.1],
        max: [1.5, 3.0],
    });
    let local = Exact(&boxed);
    let c = ctx(&space, &boxed, &local);
    let out = r
        .query(&c, &[1.0, 1.0], &[9.0, 1.0], &QueryOptions::default())
        .unwrap();
    assert!(matches!(
        out,
        QueryOutcome::NoPath {
            reason: NoPathReason::StartUnreachable { .. }
        }
    ));
}

#[test]
fn bad_input_is_an_error_naming_the_end() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let r = setup(&scene, 50, 1);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let q = QueryOptions::default();
    let e = r.query(&c, &[1.0], &[9.0, 1.0], &q).unwrap_err();
    assert_eq!(
        e,
        QueryError::StartInvalid(ConfigError::DimensionMismatch {
            expected: 2,
            found: 1
        })
    );
    assert_eq!(e.endpoint(), Some(Endpoint::Start));
    assert!(matches!(
        r.query(&c, &[1.0, 1.0], &[f64::NAN, 1.0], &q),
        Err(QueryError::GoalInvalid(ConfigError::NonFinite {
            coordinate: 0,
            ..
        }))
    ));
    assert!(matches!(
        r.query(&c, &[1.0, 11.0], &[9.0, 1.0], &q),
        Err(QueryError::StartInvalid(ConfigError::OutOfBounds {
            coordinate: 1,
            ..
        }))
    ));
    assert_eq!(
        r.query(&c, &[5.0, 1.0], &[9.0, 1.0], &q),
        Err(QueryError::StartInCollision)
    );
    let e = r.query(&c, &[1.0, 1.0], &[5.0, 9.0], &q).unwrap_err();
    assert_eq!(e, QueryError::GoalInCollision);
    assert_eq!(e.to_string(), "goal configuration is in collision");
    let mut bad = QueryOptions::default();
    bad.max_candidates = 0;
    assert!(matches!(
        r.query(&c, &[1.0, 1.0], &[9.0, 1.0], &bad),
        Err(QueryError::Options(OptionsError::InvalidOption {
            field: "max_candidates",
            ..
        }))
    ));
}

#[test]
fn workspace_metric_queries() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    for m in Metric::ALL {
        let opts = RoadmapOptions::default().with_samples(400).with_metric(m);
        let r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
        let out = r
            .query(&c, &[1.0, 1.0], &[9.0, 1.0], &QueryOptions::default())
            .unwrap();
        let s = out.solution().expect("path");
        for w in s.path.waypoints().collect::<Vec<_>>().windows(2) {
            assert!(scene.segment_free(w[0], w[1]));
        }
        let mut no_ws = c;
        no_ws.workspace = None;
        let res = r.query(&no_ws, &[1.0, 1.0], &[9.0, 1.0], &QueryOptions::default());
        assert_eq!(res.is_err(), m.needs_workspace(), "{m}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// The query never changes the roadmap, and its path passes a finer independent check.
    #[test]
    fn query_does_not_mutate(sx in 0.0f64..4.4, sy in 0.0f64..10.0, gx in 5.6f64..10.0, gy in 0.0f64..10.0) {
        let scene = Scene::wall_with_gap(4.0, 6.0);
        let r = setup(&scene, 300, 9);
        let before = r.to_parts();
        let space = square(0.05);
        let local = Exact(&scene);
        let c = ctx(&space, &scene, &local);
        let out = r.query(&c, &[sx, sy], &[gx, gy], &QueryOptions::default()).unwrap();
        prop_assert_eq!(r.to_parts(), before);
        if let Some(p) = out.path() {
            for w in p.waypoints().collect::<Vec<_>>().windows(2) {
                prop_assert!(scene.dense_free(w[0], w[1], 0.005));
            }
        }
    }
}

/// A start whose nearest roadmap nodes all lie behind a wall: the join runs past the first
/// candidates it fetched, fetches the rest and joins a farther node on its own side, as with
/// all of them from the start; with `max_candidates` 8 it gives up.
#[test]
fn joins_past_the_first_candidates() {
    let scene = Scene::wall_with_gap(8.0, 9.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let empty = Roadmap::empty(&c, &RoadmapOptions::default()).unwrap();
    let mut parts = empty.to_parts();
    // 12 nodes just behind the wall (x = 5.6), then a line of nodes on the start's side
    // (x = 2.5) up through the gap and back down on the far side
    let mut nodes: Vec<[f64; 2]> = (0..12).map(|i| [5.6, 0.5 + 0.1 * i as f64]).collect();
    let left: Vec<[f64; 2]> = (0..=17).map(|i| [2.5, 0.5 * i as f64]).collect();
    nodes.extend(&left);
    nodes.push([5.0, 8.5]);
    nodes.extend((0..=17).rev().map(|i| [7.5, 0.5 * i as f64]));
    parts.nodes = nodes.iter().flatten().copied().collect();
    let mut edges = Vec::new();
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    for i in 12..nodes.len() - 1 {
        edges.push((i as u32, i as u32 + 1, dist(nodes[i], nodes[i + 1])));
    }
    // the nodes behind the wall hang off the far side's line
    for i in 0..12 {
        let j = nodes.len() - 1 - (i / 2);
        edges.push((i as u32, j as u32, dist(nodes[i], nodes[j])));
    }
    for &(a, b, _) in &edges {
        assert!(scene.segment_free(&nodes[a as usize], &nodes[b as usize]));
    }
    parts.edges = edges;
    let r = Roadmap::from_parts(parts).unwrap();
    let (s, g) = ([4.3, 1.0], [7.0, 1.0]);
    let mut opts = QueryOptions::default();
    opts.direct = DirectLine::Skip;
    let found = r.query(&c, &s, &g, &opts).unwrap();
    let sol = found.solution().expect("joined past the first 8");
    assert!(
        sol.nodes.first().is_some_and(|n| n.index() >= 12),
        "{:?}",
        sol.nodes
    );
    for i in 1..sol.path.len() {
        assert!(scene.segment_free(sol.path.waypoint(i - 1), sol.path.waypoint(i)));
    }
    // the same with the ends swapped: the goal is the end that fetches the rest
    let back = r.query(&c, &g, &s, &opts).unwrap();
    let back = back.solution().expect("joined past the first 8");
    assert!(
        back.nodes.last().is_some_and(|n| n.index() >= 12),
        "{:?}",
        back.nodes
    );
    assert!(
        (back.cost - sol.cost).abs() < 1e-9,
        "{} {}",
        back.cost,
        sol.cost
    );
    opts.max_candidates = 8;
    assert!(matches!(
        r.query(&c, &s, &g, &opts).unwrap(),
        QueryOutcome::NoPath {
            reason: NoPathReason::StartUnreachable { .. }
        }
    ));
}

#[test]
fn query_until_stops_at_its_deadline_and_otherwise_answers_as_query() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let r = setup(&scene, 500, 3);
    let space = square(0.05);
    let (s, g) = ([1.0, 1.0], [9.0, 1.0]);
    let exact = Exact(&scene);
    let c = ctx(&space, &scene, &exact);
    let plain = r.query(&c, &s, &g, &QueryOptions::default()).unwrap();
    assert!(plain.path().is_some());
    // a deadline that does not come: the same answer
    let until = r
        .query_until(&c, &s, &g, &QueryOptions::default(), Some(far_deadline()))
        .unwrap();
    assert_eq!(until, plain);
    // a deadline already passed: no motion is checked at all
    let budgeted = Budgeted::new(&scene, usize::MAX);
    let c = ctx(&space, &scene, &budgeted);
    let past = std::time::Instant::now();
    let out = r
        .query_until(&c, &s, &g, &QueryOptions::default(), Some(past))
        .unwrap();
    assert_eq!(
        out,
        QueryOutcome::NoPath {
            reason: NoPathReason::OutOfTime
        }
    );
    assert_eq!(budgeted.calls(), 0);
    // interrupted at the straight line, or at any join of start or goal
    let joins = {
        let counting = Budgeted::new(&scene, usize::MAX);
        let c = ctx(&space, &scene, &counting);
        let again = r
            .query_until(&c, &s, &g, &QueryOptions::default(), Some(far_deadline()))
            .unwrap();
        assert_eq!(again, plain);
        counting.calls()
    };
    assert!(joins >= 3, "{joins} motion checks");
    for budget in 0..joins {
        let b = Budgeted::new(&scene, budget);
        let c = ctx(&space, &scene, &b);
        let out = r
            .query_until(&c, &s, &g, &QueryOptions::default(), Some(far_deadline()))
            .unwrap();
        assert_eq!(
            out,
            QueryOutcome::NoPath {
                reason: NoPathReason::OutOfTime
            },
            "budget {budget}"
        );
        assert_eq!(b.calls(), budget + 1, "checks after the interruption");
    }
}

#[test]
fn a_lazy_query_interrupted_while_checking_its_path_is_out_of_time() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let exact = Exact(&scene);
    let c = ctx(&space, &scene, &exact);
    let opts = RoadmapOptions::default().with_samples(400).with_seed(2);
    let lazy = Roadmap::build_lazy(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let (s, g) = ([1.0, 1.0], [9.0, 1.0]);
    let mut q = QueryOptions::default();
    q.direct = DirectLine::Skip;
    // the joins come first (a motion from the start or to the goal), then the path's edges
    let joins = {
        let counting = Budgeted::new(&scene, usize::MAX);
        let c = ctx(&space, &scene, &counting);
        let full = lazy
            .query_until(&c, &s, &g, &q, Some(far_deadline()))
            .unwrap();
        assert_eq!(full, lazy.query(&c, &s, &g, &q).unwrap());
        assert!(full.path().is_some());
        let motions = counting.motions.lock().unwrap().clone();
        let join = |m: &(Vec<f64>, Vec<f64>)| m.0 == s || m.1 == g;
        let joins = motions.iter().take_while(|m| join(m)).count();
        assert!(joins < motions.len(), "no edge of the path was checked");
        joins
    };
    let b = Budgeted::new(&scene, joins);
    let c = ctx(&space, &scene, &b);
    let out = lazy
        .query_until(&c, &s, &g, &q, Some(far_deadline()))
        .unwrap();
    assert_eq!(
        out,
        QueryOutcome::NoPath {
            reason: NoPathReason::OutOfTime
        }
    );
    let motions = b.motions.lock().unwrap().clone();
    assert!(motions.len() > joins && !(motions[joins].0 == s || motions[joins].1 == g));
}

/// A node outside the space's bounds (a roadmap from parts or a file may have one) is not
/// joined to a query's ends: the join of `[1, 1]` to a node at `[1e15, 1e15]` is 2.8e16
/// samples at resolution 0.05, a check without end (the checker below gives up after 10^5
/// calls so that the old behaviour failed instead of hanging).
#[test]
fn nodes_outside_the_bounds_are_not_joined() {
    let space = square(0.05);
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let checker = |q: &[f64]| {
        let n = calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        n < 100_000 && !(q[0] > 4.0 && q[0] < 6.0)
    };
    let local = StraightLine::new(&space, &checker);
    let c = PlanningContext {
        space: &space,
        checker: &checker,
        local_planner: &local,
        workspace: None,
    };
    let opts = RoadmapOptions::default();
    let mut parts = Roadmap::empty(&c, &opts).unwrap().to_parts();
    parts.nodes = vec![9.0, 1.0, 1e15, 1e15, 9.2, 1.3e102];
    let r = Roadmap::from_parts(parts).unwrap();
    let out = r
        .query(&c, &[1.0, 1.0], &[9.0, 2.0], &QueryOptions::default())
        .unwrap();
    // [9, 1] is behind the wall; the two far nodes are not tried
    assert_eq!(
        out,
        QueryOutcome::NoPath {
            reason: NoPathReason::StartUnreachable { tried: 1 }
        }
    );
    assert!(calls.load(std::sync::atomic::Ordering::Relaxed) < 1000);
}

/// Growing, enhancing or checking the unchecked edges of a roadmap with a usable node
/// outside the space is refused, naming the node (a motion to it would leave the space: one
/// to a node at 1e15 is a check of 10^16 samples); revalidating makes the node invalid, and
/// the roadmap grows again.
#[test]
fn work_that_joins_nodes_refuses_nodes_outside_the_space() {
    let space = square(0.05);
    let checker = |q: &[f64]| !(q[0] > 4.0 && q[0] < 6.0);
    let local = StraightLine::new(&space, &checker);
    let c = PlanningContext {
        space: &space,
        checker: &checker,
        local_planner: &local,
        workspace: None,
    };
    let opts = RoadmapOptions::default();
    let mut parts = Roadmap::empty(&c, &opts).unwrap().to_parts();
    parts.nodes = vec![9.0, 1.0, 1e15, 2.0];
    let mut r = Roadmap::from_parts(parts).unwrap();
    let out = BuildRoadmapError::NodeOutOfBounds {
        node: 1,
        coordinate: 0,
        value: 1e15,
    };
    let grown = r.grow(&c, 10, &Termination::none(), &mut no_progress);
    assert_eq!(grown.unwrap_err(), out);
    let enhanced = r.enhance(
        &c,
        &EnhanceOptions::default(),
        &Termination::none(),
        &mut no_progress,
    );
    assert_eq!(enhanced.unwrap_err(), out);
    assert_eq!(r.check_unchecked(&c).unwrap_err(), out);
    assert_eq!(
        out.to_string(),
        "node 1 lies outside the space: its coordinate 0 is 1000000000000000, out of the bounds; revalidate the roadmap against this space first"
    );
    assert_eq!(r.node_count(), 2, "nothing was added");
    r.revalidate_all(&c).unwrap();
    assert_eq!(r.invalid_node_count(), 1);
    r.grow(&c, 10, &Termination::none(), &mut no_progress)
        .unwrap();
    assert!(r.node_count() > 2);
}
