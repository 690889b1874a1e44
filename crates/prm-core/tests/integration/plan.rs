use std::time::Duration;

use prm_core::*;

use crate::common::*;

#[test]
fn plans_through_a_narrow_gap() {
    let scene = Scene::wall_with_gap(4.8, 5.2);
    let space = square(0.02);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = PlanOptions::default()
        .with_samples(200)
        .with_seed(4)
        .with_timeout(None);
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &opts, &mut no_progress).unwrap();
    assert_eq!(r.outcome, PlanOutcome::Found);
    let p = r.path().unwrap();
    for w in p.waypoints().collect::<Vec<_>>().windows(2) {
        assert!(scene.dense_free(w[0], w[1], 0.002));
    }
    assert!(p.length() <= r.raw_path().unwrap().length());
    assert!(!r.enhancements.is_empty());
    assert_eq!(r.samples_drawn, r.roadmap.samples_drawn());
    assert!(r.timings.total() >= r.timings.build);
}

#[test]
fn a_free_straight_line_is_the_answer_without_a_roadmap() {
    // the diagonal (1, 1)-(9, 9) crosses the wall within the gap 4.5 < y < 5.5
    let scene = Scene::wall_with_gap(4.5, 5.5);
    let space = square(0.02);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = PlanOptions::default().with_samples(200).with_timeout(None);
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &opts, &mut no_progress).unwrap();
    assert_eq!(r.outcome, PlanOutcome::Found);
    assert_eq!(r.path().unwrap().len(), 2);
    assert_eq!((r.roadmap.node_count(), r.samples_drawn), (0, 0));
    assert!(r.growth.is_empty() && r.enhancements.is_empty());
    assert_eq!(r.motion_checks, 1);
    // unless the straight line is skipped: a roadmap then
    let mut skip = opts.clone();
    skip.query.direct = DirectLine::Skip;
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &skip, &mut no_progress).unwrap();
    assert_eq!(r.outcome, PlanOutcome::Found);
    assert!(r.roadmap.node_count() >= 200);
    assert!(!r.raw.as_ref().unwrap().nodes.is_empty());
}

#[test]
fn impossible_problem_is_no_path_within_budget() {
    let scene = Scene {
        boxes: vec![Aabb {
            min: [4.5, -1.0],
            max: [5.5, 11.0],
        }],
        discs: vec![],
    };
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut opts = PlanOptions::default().with_samples(100).with_timeout(None);
    opts.max_samples = Some(400);
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &opts, &mut no_progress).unwrap();
    match &r.outcome {
        PlanOutcome::NoPath { reason, stopped } => {
            assert!(matches!(reason, NoPathReason::DifferentComponents { .. }));
            assert_eq!(*stopped, Some(StopReason::SampleBudget));
            let msg = r.outcome.to_string();
            assert!(
                msg.starts_with("start and goal are in different components (")
                    && msg.contains("after enhancement"),
                "{msg}"
            );
        }
        _ => panic!("no path exists"),
    }
    assert!(r.samples_drawn >= 400);
    assert!(r.path().is_none());
}

#[test]
fn timeout_and_cancel_end_the_search() {
    let scene = Scene {
        boxes: vec![Aabb {
            min: [4.5, -1.0],
            max: [5.5, 11.0],
        }],
        discs: vec![],
    };
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = PlanOptions::default()
        .with_samples(100)
        .with_timeout(Some(Duration::from_millis(1)));
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &opts, &mut no_progress).unwrap();
    assert!(matches!(
        r.outcome,
        PlanOutcome::NoPath {
            stopped: Some(StopReason::Timeout),
            ..
        }
    ));
    let opts = PlanOptions::default().with_samples(100).with_timeout(None);
    let mut cancel = |_: Progress| Control::Break;
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &opts, &mut cancel).unwrap();
    assert!(matches!(
        r.outcome,
        PlanOutcome::NoPath {
            stopped: Some(StopReason::Cancelled),
            ..
        }
    ));
}

#[test]
fn bad_input_is_an_error() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let o = PlanOptions::default();
    assert_eq!(
        plan(&c, &[5.0, 1.0], &[9.0, 9.0], &o, &mut no_progress).unwrap_err(),
        PlanError::Query(QueryError::StartInCollision)
    );
    assert!(matches!(
        plan(&c, &[1.0, 1.0, 1.0], &[9.0, 9.0], &o, &mut no_progress),
        Err(PlanError::Query(QueryError::StartInvalid(_)))
    ));
    let mut bad = o.clone();
    bad.max_samples = Some(0);
    assert!(matches!(
        plan(&c, &[1.0, 1.0], &[9.0, 9.0], &bad, &mut no_progress),
        Err(PlanError::Options(OptionsError::InvalidOption {
            field: "max_samples",
            ..
        }))
    ));
    let mut no_ws = c;
    no_ws.workspace = None;
    let mut ws = o.clone();
    ws.roadmap.metric = Metric::WorkspaceEuclidean;
    assert!(matches!(
        plan(&no_ws, &[1.0, 1.0], &[9.0, 9.0], &ws, &mut no_progress),
        Err(PlanError::Build(
            BuildRoadmapError::WorkspaceRequired { .. }
        ))
    ));
}

#[test]
fn no_smooth_returns_the_raw_path() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let o = PlanOptions::default().with_samples(200).with_smooth(None);
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &o, &mut no_progress).unwrap();
    assert!(r.smoothed.is_none());
    assert_eq!(r.path(), r.raw_path());
}

#[test]
fn everything_blocked_but_the_ends_is_no_valid_samples() {
    // only two small free pockets, around (1, 1) and (9, 9)
    let b = |x0: f64, y0: f64, x1: f64, y1: f64| Aabb {
        min: [x0, y0],
        max: [x1, y1],
    };
    let scene = Scene {
        boxes: vec![
            b(-1.0, -1.0, 11.0, 0.9),
            b(-1.0, 1.1, 11.0, 8.9),
            b(-1.0, 9.1, 11.0, 11.0),
            b(-1.0, 0.8, 0.9, 1.2),
            b(1.1, 0.8, 11.0, 1.2),
            b(-1.0, 8.8, 8.9, 9.2),
            b(9.1, 8.8, 11.0, 9.2),
        ],
        discs: vec![],
    };
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut o = PlanOptions::default().with_samples(2).with_timeout(None);
    o.roadmap.attempts_per_sample = 10;
    let r = plan(&c, &[1.0, 1.0], &[1.05, 1.05], &o, &mut no_progress).unwrap();
    assert!(r.is_found(), "the straight line needs no roadmap");
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &o, &mut no_progress).unwrap();
    assert_eq!(
        r.outcome,
        PlanOutcome::NoPath {
            reason: NoPathReason::NoValidSamples { attempts: 40 },
            stopped: Some(StopReason::SampleBudget)
        }
    );
}

#[test]
fn the_deadline_also_ends_plans_query_and_smoothing() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let (s, g) = ([1.0, 1.0], [9.0, 1.0]);
    let opts = PlanOptions::default()
        .with_samples(300)
        .with_seed(8)
        .with_timeout(Some(Duration::from_secs(3600)));
    // with a deadline every check goes through check_motion_until: the growth's and
    // enhancement's first, then the query's (from the start or to the goal), then smoothing's
    let (motions, whole) = {
        let counting = Budgeted::new(&scene, usize::MAX);
        let c = ctx(&space, &scene, &counting);
        let r = plan(&c, &s, &g, &opts, &mut no_progress).unwrap();
        (counting.motions.lock().unwrap().clone(), r)
    };
    assert_eq!(whole.outcome, PlanOutcome::Found);
    // (the first motion is plan's straight line from s to g, which collides here; the
    // query's joins come after the build)
    assert!(motions[0].0 == s && motions[0].1 == g, "{:?}", motions[0]);
    let query = motions
        .iter()
        .skip(1)
        .position(|m| m.0 == s || m.1 == g)
        .expect("a query check")
        + 1;
    // interrupted at the query's first motion: no path, for want of time
    let b = Budgeted::new(&scene, query);
    let c = ctx(&space, &scene, &b);
    let r = plan(&c, &s, &g, &opts, &mut no_progress).unwrap();
    let out_of_time = PlanOutcome::NoPath {
        reason: NoPathReason::OutOfTime,
        stopped: Some(StopReason::Timeout),
    };
    assert_eq!(r.outcome, out_of_time);
    assert_eq!(
        r.outcome.to_string(),
        "the time limit was reached while joining start and goal to the roadmap"
    );
    assert_eq!(b.calls(), query + 1);
    // interrupted in smoothing: the raw path, smoothed as far as it went
    let smoothing = whole.smoothed.as_ref().expect("smoothed").motion_checks as usize;
    assert!(smoothing > 2, "{smoothing} smoothing checks");
    let b = Budgeted::new(&scene, motions.len() - smoothing + 1);
    let c = ctx(&space, &scene, &b);
    let r = plan(&c, &s, &g, &opts, &mut no_progress).unwrap();
    assert_eq!(r.outcome, PlanOutcome::Found);
    assert_eq!(r.raw_path(), whole.raw_path());
    let cut = r.smoothed.as_ref().unwrap();
    assert_eq!(cut.stopped, Some(StopReason::Timeout));
    assert!(cut.final_length <= r.raw_path().unwrap().length());
    for w in r.path().unwrap().waypoints().collect::<Vec<_>>().windows(2) {
        assert!(scene.dense_free(w[0], w[1], 0.002));
    }
}

/// A coordinate with equal bounds is fixed: every sampler, the enhancement (its near-node
/// samples and its random walks) and the smoothing keep it at its value, and the planner
/// plans in the other coordinates.
#[test]
fn a_fixed_coordinate_keeps_its_value_everywhere() {
    // a wall with a gap in (x, y); z fixed at 2
    let space = ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0], [2.0, 2.0]], 0.05).unwrap();
    // outside the wall x in [4, 6], or in its gap y in [4.8, 5.2]
    let free =
        |q: &[f64]| q[2] == 2.0 && (!(4.0..=6.0).contains(&q[0]) || (4.8..=5.2).contains(&q[1]));
    let local = StraightLine::new(&space, &free);
    let c = plain_ctx(&space, &free, &local);
    for sampler in [
        SamplerKind::Uniform,
        SamplerKind::Gaussian { sigma: None },
        SamplerKind::Bridge { sigma: None },
    ] {
        let mut opts = PlanOptions::default()
            .with_samples(150)
            .with_seed(3)
            .with_timeout(None);
        opts.roadmap = opts.roadmap.with_sampler(sampler);
        let r = plan(
            &c,
            &[1.0, 1.0, 2.0],
            &[9.0, 9.0, 2.0],
            &opts,
            &mut no_progress,
        )
        .unwrap();
        assert_eq!(r.outcome, PlanOutcome::Found, "{sampler:?}");
        assert!(r.roadmap.node_count() > 150, "{sampler:?}");
        assert!(r.roadmap.nodes().all(|(_, q)| q[2] == 2.0), "{sampler:?}");
        for p in [r.path().unwrap(), r.raw_path().unwrap()] {
            assert!(p.waypoints().all(|q| q[2] == 2.0), "{sampler:?}");
        }
        assert!(
            r.enhancements.iter().map(|e| e.merges()).sum::<usize>() > 0
                || r.roadmap.component_count() == 1,
            "{sampler:?}"
        );
    }
}
