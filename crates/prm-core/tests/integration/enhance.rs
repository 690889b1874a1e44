use prm_core::*;

use crate::common::*;

fn narrow() -> Scene {
    Scene::wall_with_gap(4.7, 5.3)
}

#[test]
fn enhancement_joins_components_across_a_narrow_gap() {
    let scene = narrow();
    let space = square(0.02);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(150).with_seed(2);
    let mut r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let before = r.component_count();
    let mut reports = Vec::new();
    for _ in 0..10 {
        let e = r
            .enhance(
                &c,
                &EnhanceOptions::default(),
                &Termination::none(),
                &mut no_progress,
            )
            .unwrap();
        assert!(e.components_after <= e.components_before + e.nodes_added);
        reports.push(e);
        let a = r
            .query(&c, &[1.0, 1.0], &[9.0, 1.0], &QueryOptions::default())
            .unwrap();
        if a.path().is_some() {
            break;
        }
    }
    assert!(r.component_count() < before, "{reports:#?}");
    let merged: usize = reports.iter().map(EnhanceReport::merges).sum();
    assert!(merged > 0);
    for (a, b, _) in r.edges() {
        assert!(scene.segment_free(r.node(a), r.node(b)));
    }
    for (_, q) in r.nodes() {
        assert!(scene.free(q));
    }
    let a = r
        .query(&c, &[1.0, 1.0], &[9.0, 1.0], &QueryOptions::default())
        .unwrap();
    assert!(a.path().is_some(), "{reports:#?}");
}

#[test]
fn each_method_alone_reports_its_merges() {
    let scene = narrow();
    let space = square(0.02);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default()
        .with_samples(100)
        .with_seed(5)
        .with_k(3);
    let base = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let mut only_largest = EnhanceOptions::none();
    only_largest.closest_pairs = 3;
    let mut only_random = EnhanceOptions::none();
    only_random.random_fraction = 0.5;
    let mut only_near = EnhanceOptions::none();
    only_near.near_node_fraction = 0.5;
    let mut r1 = base.clone();
    let e1 = r1
        .enhance(&c, &only_largest, &Termination::none(), &mut no_progress)
        .unwrap();
    assert_eq!((e1.random_merges, e1.near_node_merges), (0, 0));
    assert_eq!(
        e1.largest_merges,
        e1.components_before - e1.components_after
    );
    let mut r2 = base.clone();
    let e2 = r2
        .enhance(&c, &only_random, &Termination::none(), &mut no_progress)
        .unwrap();
    assert_eq!((e2.largest_merges, e2.near_node_merges), (0, 0));
    let mut r3 = base.clone();
    let e3 = r3
        .enhance(&c, &only_near, &Termination::none(), &mut no_progress)
        .unwrap();
    assert_eq!((e3.largest_merges, e3.random_merges), (0, 0));
    assert!(e3.nodes_added > 0 && e3.samples_drawn > 0);
    assert_eq!(r3.node_count(), base.node_count() + e3.nodes_added);
    let none = base
        .clone()
        .enhance(
            &c,
            &EnhanceOptions::none(),
            &Termination::none(),
            &mut no_progress,
        )
        .unwrap();
    assert_eq!(none.merges(), 0);
}

#[test]
fn potential_field_planner_goes_around_an_obstacle() {
    // a disc between two far components that the straight line crosses
    let scene = Scene {
        boxes: vec![],
        discs: vec![Disc {
            center: [5.0, 5.0],
            radius: 1.0,
        }],
    };
    let space = square(0.02);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    // two tiny clusters on both sides of the disc, connected only by radius 0.5
    let opts = RoadmapOptions::default().with_connection(Connection::Radius(0.5));
    let mut parts = Roadmap::empty(&c, &opts).unwrap().to_parts();
    parts.nodes = vec![3.0, 5.0, 3.1, 5.1, 7.0, 5.0, 7.1, 4.9];
    parts.edges = vec![(0, 1, 0.02f64.sqrt()), (2, 3, 0.02f64.sqrt())];
    let mut r = Roadmap::from_parts(parts).unwrap();
    assert_eq!(r.component_count(), 2);
    let mut o = EnhanceOptions::none();
    o.closest_pairs = 2;
    o.rpp_iterations = 400;
    let e = r
        .enhance(&c, &o, &Termination::none(), &mut no_progress)
        .unwrap();
    assert_eq!(r.component_count(), 1, "{e:#?}");
    assert_eq!(e.largest_merges, 1);
    assert!(e.rpp_successes >= 1 && e.nodes_added >= 1);
    for (a, b, _) in r.edges() {
        assert!(scene.segment_free(r.node(a), r.node(b)));
    }
}

/// The sample budget bounds the samples enhancement draws near nodes; the nodes it drew are
/// connected, and the stop is reported.
#[test]
fn enhancement_keeps_to_the_sample_budget() {
    let scene = narrow();
    let space = square(0.02);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(300).with_seed(2);
    let mut r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let drawn = r.samples_drawn();
    let nodes = r.node_count();
    let budget = Termination::none().with_max_samples(drawn + 5);
    let e = r
        .enhance(&c, &EnhanceOptions::default(), &budget, &mut no_progress)
        .unwrap();
    assert_eq!(r.samples_drawn(), drawn + 5);
    assert_eq!(e.stopped, Some(StopReason::SampleBudget));
    assert!(e.nodes_added > 0 && e.nodes_added <= 5);
    for id in nodes..r.node_count() {
        assert!(r.degree(NodeId(id as u32)) > 0, "new node {id} has no edge");
    }
}

/// Under a deadline that does not pass, enhancement of a roadmap whose near-node samples fit
/// one chunk (up to 1024) is the same as without a deadline, whatever the clock.
#[test]
fn enhancement_with_a_far_deadline_is_the_same() {
    let scene = narrow();
    let space = square(0.02);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(2000).with_seed(6);
    let built = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let far = Termination::after(std::time::Duration::from_secs(3600));
    let (mut a, mut b) = (built.clone(), built);
    let mut slow = |_: Progress| {
        std::thread::sleep(std::time::Duration::from_micros(100));
        Control::Continue
    };
    let ea = a
        .enhance(&c, &EnhanceOptions::default(), &far, &mut slow)
        .unwrap();
    let eb = b
        .enhance(
            &c,
            &EnhanceOptions::default(),
            &Termination::none(),
            &mut no_progress,
        )
        .unwrap();
    assert!(ea.nodes_added > 0);
    assert_eq!(ea.stopped, None);
    assert_eq!(
        (ea.nodes_added, ea.edges_added),
        (eb.nodes_added, eb.edges_added)
    );
    assert_eq!(a.to_parts(), b.to_parts());
}

#[test]
fn an_enhancement_called_after_its_deadline_does_nothing_and_counts_no_round() {
    let scene = narrow();
    let space = square(0.02);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default().with_samples(150).with_seed(2);
    let base = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let past = Termination {
        deadline: Some(std::time::Instant::now()),
        max_samples: None,
    };
    let mut late = base.clone();
    let e = late
        .enhance(&c, &EnhanceOptions::default(), &past, &mut no_progress)
        .unwrap();
    assert_eq!(e.stopped, Some(StopReason::Timeout));
    assert_eq!(e.components_before, base.component_count());
    assert_eq!(e.components_after, base.component_count());
    assert_eq!((e.nodes_added, e.edges_added, e.motion_checks), (0, 0, 0));
    assert_eq!(late.to_parts(), base.clone().to_parts());
    // the next call draws what the first call on the unchanged roadmap draws
    let mut fresh = base.clone();
    for r in [&mut late, &mut fresh] {
        r.enhance(
            &c,
            &EnhanceOptions::default(),
            &Termination::none(),
            &mut no_progress,
        )
        .unwrap();
    }
    assert_eq!(late.to_parts(), fresh.to_parts());
    assert_eq!(late.to_parts().enhance_rounds, 1);
}

/// Near-node samples on elongated bounds (1e6 by 1e-3): the offset in each coordinate is at
/// most its span, so samples land inside the thin dimension (with 5 % of the diagonal in
/// every coordinate, all of them fell outside and no node was added).
#[test]
fn near_node_samples_fit_a_thin_dimension() {
    let space = ConfigSpace::new(vec![[0.0, 1e6], [0.0, 1e-3]], 1e3).unwrap();
    let checker = |q: &[f64]| !(q[0] > 4e5 && q[0] < 6e5 && q[1] < 9.7e-4);
    let local = StraightLine::new(&space, &checker);
    let c = PlanningContext {
        space: &space,
        checker: &checker,
        local_planner: &local,
        workspace: None,
    };
    let opts = RoadmapOptions::default().with_samples(100).with_seed(1);
    let base = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let mut only_near = EnhanceOptions::none();
    only_near.near_node_fraction = 0.5;
    let mut r = base.clone();
    let e = r
        .enhance(&c, &only_near, &Termination::none(), &mut no_progress)
        .unwrap();
    // most draws land inside: the thin offset has the span as its deviation at most
    assert!(e.nodes_added as u64 * 4 >= e.samples_drawn, "{e:#?}");
    assert!(e.nodes_added >= 25, "{e:#?}");
    for (_, q) in r.nodes() {
        assert!(space.contains(q) && checker(q), "{q:?}");
    }
}

/// The reviewer's scene for the potential-field walks: a disc of radius 2 at the centre of
/// `[0, 10]²`, resolution 0.05, a 40-sample roadmap with `k = 1` (components on both sides
/// of the disc, whose straight joins fail, so that the potential field planner gets stuck
/// at the disc and walks). The checker counts its calls, panics past `limit` (the walks
/// that did not end ran 10^9 steps), and at call `trap` waits until `deadline` has passed.
struct Walks {
    space: ConfigSpace,
    calls: std::sync::atomic::AtomicUsize,
    limit: usize,
    trap: Option<(usize, std::time::Instant)>,
}

impl Walks {
    fn new(limit: usize, trap: Option<(usize, std::time::Instant)>) -> Self {
        Walks {
            space: square(0.05),
            calls: std::sync::atomic::AtomicUsize::new(0),
            limit,
            trap,
        }
    }

    fn calls(&self) -> usize {
        self.calls.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// A roadmap of the scene, then the enhancement with `options` and `termination`.
    fn enhance(&self, options: &EnhanceOptions, termination: &Termination) -> EnhanceReport {
        let local = StraightLine::new(&self.space, self);
        let c = PlanningContext {
            space: &self.space,
            checker: self,
            local_planner: &local,
            workspace: None,
        };
        let opts = RoadmapOptions::default().with_samples(40).with_k(1);
        let mut r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
        r.enhance(&c, options, termination, &mut no_progress)
            .unwrap()
    }
}

impl ValidityChecker for Walks {
    fn is_valid(&self, q: &[f64]) -> bool {
        let n = self
            .calls
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed)
            + 1;
        assert!(n <= self.limit, "{n} checks: a walk did not end");
        if let Some((at, deadline)) = self.trap
            && n == at
        {
            while std::time::Instant::now() < deadline {
                std::hint::spin_loop();
            }
        }
        (q[0] - 5.0).hypot(q[1] - 5.0) > 2.0
    }
}

/// A walk is at most `rpp_iterations` long, whatever `rpp_walk` (the first walk ran all of
/// its 10^9 steps, and `walk * 2` could overflow).
#[test]
fn a_long_walk_ends_at_the_iteration_cap() {
    let walks = Walks::new(2_000_000, None);
    let mut options = EnhanceOptions::default();
    options.rpp_walk = 1_000_000_000;
    let e = walks.enhance(&options, &Termination::none());
    assert!(e.motion_checks > 0, "{e:?}");
    // (1797 checker calls, against 1347 with the default walk of 20 steps)
    assert!(walks.calls() < 100_000, "{}", walks.calls());
}

/// A walk ends at the deadline: with caps of 10^9 iterations and walk steps, once the
/// deadline has passed (the checker waits for it at its 20 000th call) the enhancement stops
/// within a few checks (a walk looked at the clock only when it ended).
#[test]
fn a_long_walk_ends_at_the_deadline() {
    let termination = Termination::after(std::time::Duration::from_millis(300));
    let Some(deadline) = termination.deadline else {
        return;
    };
    let trap = 20_000;
    let walks = Walks::new(2_000_000, Some((trap, deadline)));
    let mut options = EnhanceOptions::default();
    options.rpp_walk = 1_000_000_000;
    options.rpp_iterations = 1_000_000_000;
    walks.enhance(&options, &termination);
    // (a machine so slow that the deadline passed before the trap leaves nothing to see)
    if walks.calls() >= trap {
        assert!(walks.calls() < trap + 10_000, "{}", walks.calls());
    }
}
