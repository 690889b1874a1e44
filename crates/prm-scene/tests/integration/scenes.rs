//! Every shipped scene loads, round-trips, and has a solvable but non-trivial query.

use crate::common::{grid_connected, scene, shipped_scenes, tiny_prm_connects};
use prm_scene::prm_core::{ValidityChecker, Workspace};
use prm_scene::{Robot, Scene};

#[test]
fn every_shipped_scene_loads_with_a_valid_query() {
    let files = shipped_scenes();
    assert!(files.len() >= 4, "{files:?}");
    for path in files {
        let scene = Scene::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
        let query = scene.query().expect("every shipped scene has a query");
        scene.check_query(&query.start, &query.goal).unwrap();
        let checkers = scene.checkers();
        let ctx = checkers.context();
        assert!(ctx.checker.is_valid(&query.start));
        assert!(ctx.checker.is_valid(&query.goal));
        assert!(ctx.workspace.is_some());
        // none is solved by the straight line
        assert!(
            !ctx.local_planner
                .check_motion(&query.start, &query.goal)
                .is_valid(),
            "{}: the straight line already solves the query",
            path.display()
        );
        assert!(scene.name().is_some());
    }
}

#[test]
fn shipped_scenes_round_trip_through_toml_and_json() {
    for path in shipped_scenes() {
        let scene = Scene::from_path(&path).unwrap();
        let toml = scene.to_toml_string().unwrap();
        let back = Scene::from_toml_str(&toml, "round-trip.toml")
            .unwrap_or_else(|e| panic!("{e}\n{toml}"));
        assert_eq!(back, scene, "{toml}");
        let json = scene.to_json_string().unwrap();
        let back = Scene::from_json_str(&json, "round-trip.json").unwrap();
        assert_eq!(back, scene);
    }
}

/// JSON has no infinity: a timeout of no limit is written and read as `"inf"` (serde_json
/// would write null, which reads back as no timeout given); other strings are refused.
#[test]
fn an_infinite_timeout_round_trips_through_json() {
    let toml = "[robot]\nkind = \"point\"\nbounds = [[0, 1], [0, 1]]\n[planner]\ntimeout = inf\n";
    let scene = Scene::from_toml_str(toml, "t.toml").unwrap();
    assert_eq!(scene.planner().timeout, Some(f64::INFINITY));
    let json = scene.to_json_string().unwrap();
    assert!(json.contains("\"timeout\": \"inf\""), "{json}");
    assert_eq!(Scene::from_json_str(&json, "t.json").unwrap(), scene);
    let text = |t: &str| {
        format!(
            r#"{{"robot":{{"kind":"point","bounds":[[0,1],[0,1]]}},"planner":{{"timeout":{t}}}}}"#
        )
    };
    for (t, want) in [
        ("\"Infinity\"", Some(f64::INFINITY)),
        ("2.5", Some(2.5)),
        ("null", None),
    ] {
        let s = Scene::from_json_str(&text(t), "t.json").unwrap();
        assert_eq!(s.planner().timeout, want, "{t}");
    }
    let e = Scene::from_json_str(&text("\"soon\""), "t.json").unwrap_err();
    assert!(
        e.to_string()
            .contains(r#"planner.timeout: invalid value: the string "soon" for a timeout"#),
        "{e}"
    );
    // the same in TOML, named by its table too
    let toml = "[robot]\nkind = \"point\"\nbounds = [[0.0, 1.0], [0.0, 1.0]]\n[planner]\ntimeout = \"nan\"\n";
    let e = Scene::from_toml_str(toml, "t.toml").unwrap_err();
    assert!(
        e.to_string()
            .contains(r#"planner.timeout: invalid value: the string "nan" for a timeout"#),
        "{e}"
    );
}

#[test]
fn json_files_load_by_extension() {
    let scene = scene("narrow-passage.toml");
    let dir = std::env::temp_dir().join(format!("prm-scene-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("np.json");
    std::fs::write(&path, scene.to_json_string().unwrap()).unwrap();
    assert_eq!(Scene::from_path(&path).unwrap(), scene);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn narrow_passage_is_connected_in_free_space() {
    assert!(grid_connected(&scene("narrow-passage.toml"), 0.05));
}

#[test]
fn maze_is_connected_in_free_space() {
    let maze = scene("maze.toml");
    assert!(grid_connected(&maze, 0.05));
    assert!(maze.obstacles().len() >= 10);
}

#[test]
fn window3d_is_connected_in_free_space() {
    assert!(grid_connected(&scene("window3d.toml"), 0.2));
}

#[test]
fn arm7_is_solvable() {
    let arm = scene("arm7.toml");
    assert_eq!(arm.robot().dof(), 7);
    assert!(tiny_prm_connects(&arm, 1500, 10, 1));
}

#[test]
fn workspace_point_counts() {
    let arm = scene("arm7.toml");
    assert_eq!((arm.robot().point_count(), arm.robot().point_dim()), (7, 2));
    let mut out = vec![0.0; 14];
    arm.robot().reference_points(&[0.0; 7], &mut out);
    // every joint after the base, then the tip, on the x axis
    let expected: Vec<f64> = (1..=7).flat_map(|i| [i as f64, 0.0]).collect();
    assert_eq!(out, expected);
    let window = scene("window3d.toml");
    assert_eq!(
        (window.robot().point_count(), window.robot().point_dim()),
        (1, 3)
    );
    let np = scene("narrow-passage.toml");
    assert_eq!((np.robot().point_count(), np.robot().point_dim()), (1, 2));
}

#[test]
fn drawing_accessors() {
    let arm = scene("arm7.toml");
    let Robot::PlanarArm(a) = arm.robot() else {
        panic!("arm7 has an arm")
    };
    assert_eq!(a.links().len(), 7);
    let geometry = arm.robot().geometry(&[0.0; 7]);
    let segments = geometry.link_segments();
    assert_eq!(segments.len(), 7);
    assert_eq!(segments[6].1, [7.0, 0.0]);
    assert_eq!(arm.bounds().len(), 7);
    let np = scene("narrow-passage.toml");
    assert_eq!(np.obstacles()[0].shape.kind_name(), "box");
    assert_eq!(np.obstacles()[0].name.as_deref(), Some("wall-lower"));
}

#[test]
fn first_collision_names_the_obstacle() {
    let np = scene("narrow-passage.toml");
    let err = np.check_query(&[1.0, 1.0], &[5.0, 2.0]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "goal (5, 2) collides with obstacle 1 'wall-lower' (box)"
    );
    assert!(np.first_collision(&[3.0, 3.0]).is_some());
    assert!(np.first_collision(&[1.0, 1.0]).is_none());
    let c = np.checker();
    assert!(c.clearance(&[1.0, 1.0]).unwrap() > 0.0);
    assert!(c.clearance(&[3.0, 3.0]).unwrap() <= 0.0);
}
