//! Every roadmap edge and every returned path, planned on the shipped scenes with the scene's
//! own checkers, is re-checked by the independent dense checker (a tenth of the resolution,
//! naive per-obstacle tests, no broad phase, no fast paths, no certification).

use crate::common::shipped_scenes;
use prm_scene::Scene;
use prm_scene::dense::DenseMotionChecker;
use prm_scene::prm_core::{EdgeState, LocalPlanner, PlanOptions, no_progress, plan};
use proptest::prelude::*;

fn recheck(scene: &Scene, seed: u64, samples: usize) {
    let checkers = scene.checkers();
    let ctx = checkers.context();
    let q = scene.query().expect("shipped scenes have a query");
    let opts = PlanOptions::default().with_samples(samples).with_seed(seed);
    let report = plan(&ctx, &q.start, &q.goal, &opts, &mut no_progress).expect("well-posed");
    let dense = DenseMotionChecker::tenth_of_resolution(scene);
    let r = &report.roadmap;
    for (e, (a, b, _)) in r.edges().enumerate() {
        if r.edge_state(e) != Some(EdgeState::Valid) {
            continue;
        }
        assert!(
            dense.check_motion(r.node(a), r.node(b)).is_valid(),
            "{}: edge {a:?}-{b:?} accepted by the planner collides (seed {seed})",
            scene.name().unwrap_or("scene")
        );
    }
    for path in [report.raw_path(), report.path()].into_iter().flatten() {
        assert_eq!(path.start(), q.start.as_slice());
        assert_eq!(path.end(), q.goal.as_slice());
        let points: Vec<&[f64]> = path.waypoints().collect();
        for w in points.windows(2) {
            assert!(
                dense.check_motion(w[0], w[1]).is_valid(),
                "{}: path segment collides (seed {seed})",
                scene.name().unwrap_or("scene")
            );
        }
    }
}

fn scenes(arms: bool) -> Vec<Scene> {
    shipped_scenes()
        .iter()
        .map(|f| Scene::from_path(f).unwrap())
        .filter(|s| (s.robot().dof() > 3) == arms)
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4, .. ProptestConfig::default() })]

    #[test]
    fn every_edge_and_path_is_collision_free_for_point_robots(seed in 0u64..1_000_000) {
        for scene in scenes(false) {
            recheck(&scene, seed, 400);
        }
    }
}

#[test]
fn every_edge_and_path_is_collision_free_for_arms() {
    // dense re-checks of arm motions are slow: one seeded roadmap per arm scene
    for scene in scenes(true) {
        recheck(&scene, 11, 200);
    }
}
