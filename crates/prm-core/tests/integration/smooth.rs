use prm_core::*;
use proptest::prelude::*;

use crate::common::*;

fn random_boxes(seed: u64, n: usize) -> Scene {
    let mut s = seed;
    let mut next = || {
        s = prm_core::sampling::splitmix64(s);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut scene = Scene::default();
    while scene.boxes.len() < n {
        let (x, y) = (1.0 + 7.0 * next(), 1.0 + 7.0 * next());
        let b = Aabb {
            min: [x, y],
            max: [x + 0.5 + 1.5 * next(), y + 0.5 + 1.5 * next()],
        };
        // keep start and goal corners free
        if b.min[0] < 1.0 && b.min[1] < 1.0 || b.max[0] > 9.0 && b.max[1] > 9.0 {
            continue;
        }
        scene.boxes.push(b);
    }
    scene
}

/// Quality target: for a point among boxes, the smoothed path is within 10% of the exact
/// shortest path (visibility graph over the box corners).
#[test]
fn smoothed_path_is_near_optimal_among_boxes() {
    for layout in 0..4u64 {
        let scene = random_boxes(100 + layout, 8);
        let (start, goal) = ([0.5, 0.5], [9.5, 9.5]);
        let best = visibility_shortest(&scene, start, goal).expect("layout is solvable");
        let space = square(0.02);
        let local = Exact(&scene);
        let c = ctx(&space, &scene, &local);
        let opts = PlanOptions::default()
            .with_samples(500)
            .with_seed(layout)
            .with_timeout(None);
        let report = plan(&c, &start, &goal, &opts, &mut no_progress).unwrap();
        let path = report.path().expect("path");
        let len = path.length();
        assert!(len <= report.raw_path().unwrap().length());
        assert!(
            len >= best - 1e-9,
            "layout {layout}: {len} shorter than optimum {best}"
        );
        assert!(
            len <= 1.10 * best,
            "layout {layout}: {len} vs optimum {best}"
        );
        for w in path.waypoints().collect::<Vec<_>>().windows(2) {
            assert!(scene.segment_free(w[0], w[1]));
        }
    }
}

#[test]
fn sampled_local_planner_also_gets_close() {
    let scene = random_boxes(7, 6);
    let (start, goal) = ([0.5, 0.5], [9.5, 9.5]);
    let best = visibility_shortest(&scene, start, goal).unwrap();
    let space = square(0.01);
    let local = StraightLine::new(&space, &scene);
    let c = ctx(&space, &scene, &local);
    let opts = PlanOptions::default()
        .with_samples(500)
        .with_seed(3)
        .with_timeout(None);
    let report = plan(&c, &start, &goal, &opts, &mut no_progress).unwrap();
    let len = report.path().unwrap().length();
    assert!(len <= 1.10 * best, "{len} vs optimum {best}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Smoothing never lengthens a path, keeps its ends, and keeps it collision-free.
    #[test]
    fn never_lengthens(seed in 0u64..10_000, n in 2usize..9) {
        let scene = random_boxes(seed, 3);
        let space = square(0.02);
        let local = Exact(&scene);
        let c = ctx(&space, &scene, &local);
        // a random free polyline: random waypoints joined when the segment is free
        let mut s = seed ^ 0xabc;
        let mut next = || { s = prm_core::sampling::splitmix64(s); (s >> 11) as f64 / (1u64 << 53) as f64 * 10.0 };
        let mut pts = vec![[0.5, 0.5]];
        let mut guard = 0;
        while pts.len() < n && guard < 10_000 {
            guard += 1;
            let q = [next(), next()];
            if scene.free(&q) && scene.segment_free(pts.last().unwrap(), &q) {
                pts.push(q);
            }
        }
        let path = Path::from_configs(&pts).unwrap();
        let r = smooth(&c, &path, &SmoothOptions::default().with_seed(seed));
        prop_assert!(r.final_length <= path.length() + 1e-12);
        prop_assert_eq!(r.path.start(), path.start());
        prop_assert_eq!(r.path.end(), path.end());
        for w in r.path.waypoints().collect::<Vec<_>>().windows(2) {
            prop_assert!(scene.segment_free(w[0], w[1]));
        }
    }
}

#[test]
fn a_deadline_ends_smoothing_at_any_motion_and_keeps_a_valid_shorter_path() {
    let scene = random_boxes(5, 6);
    let space = square(0.05);
    let exact = Exact(&scene);
    let c = ctx(&space, &scene, &exact);
    let opts = RoadmapOptions::default().with_samples(600).with_seed(5);
    let r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
    let found = r
        .query(&c, &[0.5, 0.5], &[9.5, 9.5], &QueryOptions::default())
        .unwrap();
    let raw = found.path().expect("a path").clone();
    assert!(raw.len() > 3);
    let until = Termination {
        deadline: Some(far_deadline()),
        max_samples: None,
    };
    let so = SmoothOptions::default();
    let calls = {
        let counting = Budgeted::new(&scene, usize::MAX);
        let c = ctx(&space, &scene, &counting);
        let whole = smooth_with(&c, &raw, &so, &until, &mut no_progress);
        assert_eq!(whole.stopped, None);
        assert_eq!(whole, smooth(&c, &raw, &so));
        counting.calls()
    };
    assert!(calls > 10, "{calls} motion checks");
    for budget in (0..calls).step_by((calls / 40).max(1)) {
        let b = Budgeted::new(&scene, budget);
        let c = ctx(&space, &scene, &b);
        let cut = smooth_with(&c, &raw, &so, &until, &mut no_progress);
        assert_eq!(cut.stopped, Some(StopReason::Timeout), "budget {budget}");
        assert_eq!(b.calls(), budget + 1, "checks after the interruption");
        assert_eq!(cut.path.start(), raw.start());
        assert_eq!(cut.path.end(), raw.end());
        assert!(cut.final_length <= raw.length() + 1e-12);
        assert!((cut.final_length - cut.path.length()).abs() < 1e-9);
        for w in cut.path.waypoints().collect::<Vec<_>>().windows(2) {
            assert!(scene.dense_free(w[0], w[1], 0.005), "budget {budget}");
        }
    }
}
