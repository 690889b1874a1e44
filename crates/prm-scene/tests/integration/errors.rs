//! Every way a scene file can be wrong gives the right error variant and a message naming
//! the file, the field and the value.

use prm_scene::{InvalidQueryError, LoadSceneError, PolygonProblem, Scene};

const BASE: &str = r#"name = "base"
[robot]
kind = "point"
bounds = [[0.0, 10.0], [0.0, 10.0]]
radius = 0.1

[[obstacles]]
shape = "box"
name = "wall"
min = [4.0, 0.0]
max = [6.0, 8.0]

[[obstacles]]
shape = "circle"
center = [2.0, 8.0]
radius = 1.0

[[obstacles]]
shape = "polygon"
points = [[7.0, 7.0], [9.0, 7.0], [8.0, 9.0]]

[query]
start = [1.0, 1.0]
goal = [9.0, 1.0]

[planner]
samples = 100
k = 5
seed = 3
resolution = 0.05
metric = "max"
sampler = "bridge"
max_samples = 1000
timeout = 2.5
connect = "forest"
"#;

const ARM: &str = r#"[robot]
kind = "planar-arm"
base = [0.0, 0.0]
links = [1.0, 1.0]
link_radius = 0.1
self_collision = true
bounds = [[-3.0, 3.0], [-3.0, 3.0]]

[[obstacles]]
shape = "circle"
center = [0.0, 1.5]
radius = 0.2
"#;

const SPATIAL: &str = r#"[robot]
kind = "point"
bounds = [[0.0, 10.0], [0.0, 10.0], [0.0, 10.0]]

[[obstacles]]
shape = "sphere"
center = [5.0, 5.0, 5.0]
radius = 1.0

[[obstacles]]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
"#;

fn load(text: &str) -> Result<Scene, LoadSceneError> {
    Scene::from_toml_str(text, "scenes/x.toml")
}

/// Loads `base` with `from` replaced by `to` (which must occur) and returns the error.
fn err_of(base: &str, from: &str, to: &str) -> LoadSceneError {
    assert!(base.contains(from), "{from:?} not in the base scene");
    let text = base.replacen(from, to, 1);
    match load(&text) {
        Ok(_) => panic!("replacing {from:?} by {to:?} should fail"),
        Err(e) => e,
    }
}

fn assert_message(e: &LoadSceneError, parts: &[&str]) {
    let msg = e.to_string();
    assert!(msg.starts_with("scenes/x.toml"), "{msg}");
    assert!(!msg.ends_with('.'), "{msg}");
    for p in parts {
        assert!(msg.contains(p), "{msg:?} lacks {p:?}");
    }
}

#[test]
fn the_bases_load() {
    let s = load(BASE).unwrap();
    assert_eq!(s.planner().k, Some(5));
    assert_eq!(s.planner().seed, Some(3));
    assert_eq!(s.space().resolution(), 0.05);
    assert_eq!(
        s.planner().metric,
        Some(prm_scene::prm_core::Metric::ConfigMax)
    );
    assert_eq!(s.planner().sampler, Some(prm_scene::SamplerKind::Bridge));
    assert_eq!(s.planner().connect, Some(prm_scene::ConnectKind::Forest));
    assert_eq!(s.planner().timeout, Some(2.5));
    load(ARM).unwrap();
    load(SPATIAL).unwrap();
    // all planner keys are optional, and so are query and obstacles
    load("[robot]\nkind = \"point\"\nbounds = [[0.0, 1.0], [0.0, 1.0]]\n").unwrap();
}

#[test]
fn missing_and_unreadable_files() {
    let e = Scene::from_path("no/such/scene.toml".as_ref()).unwrap_err();
    assert!(matches!(e, LoadSceneError::Read { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with("cannot read no/such/scene.toml: "),
        "{e}"
    );
    let e = Scene::from_path("scene.yaml".as_ref()).unwrap_err();
    assert!(matches!(e, LoadSceneError::Extension { ref extension, .. } if extension == "yaml"));
    assert!(e.to_string().contains("'yaml'"), "{e}");
    let e = Scene::from_path("scene".as_ref()).unwrap_err();
    assert!(matches!(e, LoadSceneError::Extension { .. }));
    let e = Scene::from_path(env!("CARGO_MANIFEST_DIR").as_ref()).unwrap_err();
    assert!(
        e.to_string().ends_with("it is a folder, not a scene file"),
        "{e}"
    );
    // a device is refused before it is read (a pipe would block)
    let e = Scene::from_path("/dev/null".as_ref()).unwrap_err();
    assert!(e.to_string().ends_with("it is not a regular file"), "{e}");
    // text that is not UTF-8 says where
    let dir = std::env::temp_dir().join(format!("prm-scene-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("latin1.toml");
    std::fs::write(&file, b"name = \"x\"\n# caf\xe9\n").unwrap();
    let e = Scene::from_path(&file).unwrap_err().to_string();
    assert!(
        e.ends_with("it is not UTF-8 text (line 2, column 6 holds a byte that is not)"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn syntax_errors_give_line_and_column() {
    let e = err_of(BASE, "radius = 0.1", "radius = = 0.1");
    assert!(matches!(e, LoadSceneError::Syntax { line: 5, .. }), "{e:?}");
    assert_message(&e, &["scenes/x.toml:5:"]);
    // type errors inside the tagged [robot] table point at the key, which they name
    let e = err_of(BASE, "radius = 0.1", "radius = \"big\"");
    assert!(matches!(e, LoadSceneError::Syntax { line: 5, .. }), "{e:?}");
    assert_message(&e, &["robot.radius: invalid type"]);
    let e = err_of(BASE, "k = 5", "k = \"five\"");
    assert!(
        matches!(e, LoadSceneError::Syntax { line: 28, .. }),
        "{e:?}"
    );
    let e = Scene::from_json_str(
        "{\"robot\": {\"kind\": \"point\",\n \"bounds\": [[0, 1], [0, 1]],}}",
        "x.json",
    )
    .unwrap_err();
    assert!(matches!(e, LoadSceneError::Syntax { line: 2, .. }), "{e:?}");
    assert!(e.to_string().starts_with("x.json:2:"), "{e}");
}

#[test]
fn unknown_keys_in_every_table() {
    let cases = [
        ("name = \"base\"", "nmae = \"base\""),
        ("radius = 0.1", "raduis = 0.1"),
        ("name = \"wall\"", "nam = \"wall\""),
        ("center = [2.0, 8.0]", "centre = [2.0, 8.0]"),
        ("points = [[7.0", "pts = [[7.0"),
        ("goal = [9.0, 1.0]", "goal = [9.0, 1.0]\nvia = [1.0, 2.0]"),
        ("k = 5", "kk = 5"),
    ];
    for (from, to) in cases {
        let e = err_of(BASE, from, to);
        assert!(
            matches!(e, LoadSceneError::UnknownKey { .. }),
            "{to}: {e:?}"
        );
        assert_message(&e, &["unknown key"]);
    }
    // a key of another robot kind, and of another shape, is unknown too
    let e = err_of(BASE, "radius = 0.1", "links = [1.0]");
    assert!(
        matches!(e, LoadSceneError::UnknownKey { ref key, .. } if key == "links"),
        "{e:?}"
    );
    let e = err_of(ARM, "link_radius = 0.1", "link_radius = 0.1\nradius = 0.1");
    assert!(
        matches!(e, LoadSceneError::UnknownKey { ref key, .. } if key == "radius"),
        "{e:?}"
    );
    let e = err_of(BASE, "min = [4.0, 0.0]", "min = [4.0, 0.0]\nradius = 1.0");
    assert!(
        matches!(e, LoadSceneError::UnknownKey { ref key, .. } if key == "radius"),
        "{e:?}"
    );
    let e = err_of(ARM, "self_collision = true", "self_colision = true");
    assert!(matches!(e, LoadSceneError::UnknownKey { .. }), "{e:?}");
    assert_message(&e, &["self_colision"]);
    // unknown tables
    let e = err_of(BASE, "[query]", "[qurey]");
    assert!(
        matches!(e, LoadSceneError::UnknownKey { ref key, .. } if key == "qurey"),
        "{e:?}"
    );
    // the same in JSON
    let e = Scene::from_json_str(
        r#"{"robot": {"kind": "point", "bounds": [[0, 1], [0, 1]], "radiuss": 1}}"#,
        "x.json",
    )
    .unwrap_err();
    assert!(matches!(e, LoadSceneError::UnknownKey { .. }), "{e:?}");
}

#[test]
fn unknown_kinds_shapes_and_names() {
    let e = err_of(BASE, "kind = \"point\"", "kind = \"pointt\"");
    assert!(
        matches!(e, LoadSceneError::UnknownVariant { ref value, .. } if value == "pointt"),
        "{e:?}"
    );
    assert_message(&e, &["'pointt'", "planar-arm"]);
    let e = err_of(BASE, "shape = \"circle\"", "shape = \"disc\"");
    assert!(
        matches!(e, LoadSceneError::UnknownVariant { ref value, .. } if value == "disc"),
        "{e:?}"
    );
    let e = err_of(BASE, "metric = \"max\"", "metric = \"manhattan\"");
    assert!(matches!(e, LoadSceneError::UnknownVariant { .. }), "{e:?}");
    let e = err_of(BASE, "sampler = \"bridge\"", "sampler = \"sobol\"");
    assert!(matches!(e, LoadSceneError::UnknownVariant { .. }), "{e:?}");
    let e = err_of(BASE, "connect = \"forest\"", "connect = \"tree\"");
    assert!(matches!(e, LoadSceneError::UnknownVariant { .. }), "{e:?}");
    let e = err_of(BASE, "kind = \"point\"\n", "");
    assert!(
        matches!(e, LoadSceneError::MissingKey { ref key, .. } if key == "kind"),
        "{e:?}"
    );
    // (a [query] without its goal loads: see a_query_may_give_one_end)
}

#[test]
fn wrong_dimensions() {
    let e = err_of(BASE, "min = [4.0, 0.0]", "min = [4.0, 0.0, 1.0]");
    assert!(
        matches!(e, LoadSceneError::Dimension { ref field, expected: 2, found: 3, .. } if field == "obstacles[0].min"),
        "{e:?}"
    );
    assert_message(&e, &["obstacles[0].min has 3 values, but it needs 2"]);
    let e = err_of(SPATIAL, "center = [5.0, 5.0, 5.0]", "center = [5.0, 5.0]");
    assert!(
        matches!(e, LoadSceneError::Dimension { ref field, .. } if field == "obstacles[0].center"),
        "{e:?}"
    );
    // a 2-D shape in a 3-D scene, and the other way round
    let e = err_of(SPATIAL, "shape = \"sphere\"", "shape = \"circle\"");
    assert!(
        matches!(
            e,
            LoadSceneError::ShapeDimension {
                shape: "circle",
                scene_dim: 3,
                ..
            }
        ),
        "{e:?}"
    );
    assert_message(&e, &["obstacles[0] is a circle"]);
    let e = err_of(
        BASE,
        "shape = \"circle\"\ncenter = [2.0, 8.0]",
        "shape = \"sphere\"\ncenter = [2.0, 8.0, 1.0]",
    );
    assert!(
        matches!(
            e,
            LoadSceneError::ShapeDimension {
                shape: "sphere",
                ..
            }
        ),
        "{e:?}"
    );
    let e = err_of(BASE, "start = [1.0, 1.0]", "start = [1.0, 1.0, 1.0]");
    assert!(
        matches!(
            e,
            LoadSceneError::Query {
                source: InvalidQueryError::Dimension {
                    which: "start",
                    found: 3,
                    ..
                },
                ..
            }
        ),
        "{e:?}"
    );
    assert_message(&e, &["query.start has 3 coordinates"]);
    // every coordinate fixed: said so, not "0 entries" nor "a point robot" for an arm
    for (base, from, to) in [
        (
            BASE,
            "bounds = [[0.0, 10.0], [0.0, 10.0]]",
            "bounds = [[5.0, 5.0], [5.0, 5.0]]",
        ),
        (
            ARM,
            "bounds = [[-3.0, 3.0], [-3.0, 3.0]]",
            "bounds = [[0.5, 0.5], [0.5, 0.5]]",
        ),
    ] {
        let e = err_of(base, from, to);
        assert!(matches!(e, LoadSceneError::OutOfRange { .. }), "{e:?}");
        assert_message(&e, &["robot.bounds", "every coordinate is fixed (lo = hi)"]);
        assert!(!e.to_string().contains("point robot"), "{e}");
    }
    let e = err_of(
        BASE,
        "bounds = [[0.0, 10.0], [0.0, 10.0]]",
        "bounds = [[0.0, 1e-120], [0.0, 1e-120]]",
    );
    assert_message(
        &e,
        &["the diagonal of robot.bounds is 1.414213562373", "rescale"],
    );
    let e = err_of(
        BASE,
        "bounds = [[0.0, 10.0], [0.0, 10.0]]",
        "bounds = [[0.0, 10.0]]",
    );
    assert!(
        matches!(e, LoadSceneError::RobotDimension { found: 1, .. }),
        "{e:?}"
    );
    let e = err_of(
        BASE,
        "bounds = [[0.0, 10.0], [0.0, 10.0]]",
        "bounds = [[0.0, 10.0], [0.0]]",
    );
    assert!(
        matches!(e, LoadSceneError::Dimension { ref field, .. } if field == "robot.bounds[1]"),
        "{e:?}"
    );
    let e = err_of(ARM, "base = [0.0, 0.0]", "base = [0.0, 0.0, 0.0]");
    assert!(
        matches!(e, LoadSceneError::Dimension { ref field, .. } if field == "robot.base"),
        "{e:?}"
    );
}

#[test]
fn query_outside_bounds_or_in_collision() {
    // a [query] must have the robot's dimension and finite values to load; its bounds and
    // collisions are checked where it is used (`check_query`): a scene whose obstacles moved
    // onto its old start still loads for building, revalidating or other queries
    let checked = |from: &str, to: &str| {
        let scene = load(&BASE.replacen(from, to, 1)).expect("loads");
        let q = scene.query().expect("a query");
        scene.check_query(&q.start, &q.goal).unwrap_err()
    };
    let e = checked("goal = [9.0, 1.0]", "goal = [9.0, 11.0]");
    assert!(
        matches!(
            e,
            InvalidQueryError::OutOfBounds {
                which: "goal",
                coordinate: 1,
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(e.which(), "goal");
    assert_eq!(
        e.to_string(),
        "goal coordinate 2 is 11, outside its bounds [0, 10]"
    );
    let e = checked("goal = [9.0, 1.0]", "goal = [5.0, 1.0]");
    assert!(
        matches!(e, InvalidQueryError::InCollision { which: "goal", .. }),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "goal (5, 1) collides with obstacle 1 'wall' (box)"
    );
    let e = checked("start = [1.0, 1.0]", "start = [2.0, 8.5]");
    assert_eq!(
        e.to_string(),
        "start (2, 8.5) collides with obstacle 2 (circle)"
    );
    let e = checked("goal = [9.0, 1.0]", "goal = [8.0, 8.0]");
    assert!(e.to_string().contains("obstacle 3 (polygon)"), "{e}");
    // the form is checked on loading
    let e = err_of(BASE, "goal = [9.0, 1.0]", "goal = [9.0]");
    assert!(
        matches!(
            e,
            LoadSceneError::Query {
                source: InvalidQueryError::Dimension { which: "goal", .. },
                ..
            }
        ),
        "{e:?}"
    );
    // the same check for command-line queries
    let scene = load(BASE).unwrap();
    assert!(scene.check_query(&[1.0, 1.0], &[9.0, 1.0]).is_ok());
    let e = scene
        .check_query(&[f64::NAN, 1.0], &[9.0, 1.0])
        .unwrap_err();
    assert!(matches!(
        e,
        InvalidQueryError::NonFinite {
            which: "start",
            coordinate: 0,
            ..
        }
    ));
    // an arm goal pointing straight up through the circle
    let arm = load(ARM).unwrap();
    let e = arm
        .check_query(&[0.0, 0.0], &[std::f64::consts::FRAC_PI_2, 0.0])
        .unwrap_err();
    assert!(matches!(e, InvalidQueryError::InCollision { .. }), "{e:?}");
}

#[test]
fn bad_bounds() {
    let e = err_of(
        BASE,
        "[0.0, 10.0], [0.0, 10.0]]",
        "[0.0, 10.0], [10.0, 0.0]]",
    );
    assert!(
        matches!(e, LoadSceneError::InvertedBound { ref field, min: 10.0, max: 0.0, .. } if field == "robot.bounds[1]"),
        "{e:?}"
    );
    assert_message(&e, &["robot.bounds[1] is [10, 0]"]);
    let e = err_of(
        BASE,
        "[0.0, 10.0], [0.0, 10.0]]",
        "[0.0, 10.0], [0.0, inf]]",
    );
    assert!(
        matches!(e, LoadSceneError::NonFinite { ref field, .. } if field == "robot.bounds[1][1]"),
        "{e:?}"
    );
    let e = err_of(
        BASE,
        "[0.0, 10.0], [0.0, 10.0]]",
        "[0.0, nan], [0.0, 10.0]]",
    );
    assert!(matches!(e, LoadSceneError::NonFinite { .. }), "{e:?}");
    // numbers whose squares would overflow the collision checks
    let e = err_of(
        BASE,
        "[0.0, 10.0], [0.0, 10.0]]",
        "[0.0, 10.0], [0.0, 1e155]]",
    );
    assert!(
        matches!(e, LoadSceneError::TooLarge { ref field, .. } if field == "robot.bounds[1][1]"),
        "{e:?}"
    );
    assert_message(&e, &["robot.bounds[1][1] is 1e155", "1e12"]);
    let e = err_of(BASE, "radius = 1.0", "radius = 2e12");
    assert!(matches!(e, LoadSceneError::TooLarge { .. }), "{e:?}");
}

#[test]
fn negative_radii_and_lengths() {
    // an obstacle's radius must be positive: negative and 0 alike (a disc of radius 0
    // blocked the paths through its centre, and was drawn as nothing)
    for (radius, value) in [("-1.0", -1.0), ("0.0", 0.0)] {
        let e = err_of(BASE, "radius = 1.0", &format!("radius = {radius}"));
        assert!(
            matches!(e, LoadSceneError::NotPositive { ref field, value: v, .. } if field == "obstacles[1].radius" && v == value),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            format!(
                "scenes/x.toml: obstacles[1].radius is {value}, but it must be a positive number"
            )
        );
    }
    for radius in ["0.0", "-1.0"] {
        let e = err_of(SPATIAL, "radius = 1.0", &format!("radius = {radius}"));
        assert!(
            matches!(e, LoadSceneError::NotPositive { ref field, .. } if field == "obstacles[0].radius"),
            "{e:?}"
        );
    }
    // a box of no size in some coordinate, in 2-D and 3-D, and a polygon of no area, too
    let e = err_of(BASE, "max = [6.0, 8.0]", "max = [4.0, 8.0]");
    assert!(matches!(e, LoadSceneError::InvertedBox { .. }), "{e:?}");
    let e = err_of(SPATIAL, "max = [1.0, 1.0, 1.0]", "max = [1.0, 1.0, 0.0]");
    assert!(
        matches!(e, LoadSceneError::InvertedBox { coordinate: 2, .. }),
        "{e:?}"
    );
    // a robot of radius 0 is a point, and links of radius 0 are segments: both allowed
    assert!(load(&BASE.replace("radius = 0.1", "radius = 0.0")).is_ok());
    assert!(load(&ARM.replace("link_radius = 0.1", "link_radius = 0.0")).is_ok());
    let e = err_of(BASE, "radius = 0.1", "radius = -0.1");
    assert!(
        matches!(e, LoadSceneError::Negative { ref field, .. } if field == "robot.radius"),
        "{e:?}"
    );
    let e = err_of(ARM, "links = [1.0, 1.0]", "links = [1.0, -2.0]");
    assert!(
        matches!(e, LoadSceneError::Negative { ref field, what: "link length", .. } if field == "robot.links[1]"),
        "{e:?}"
    );
    let e = err_of(ARM, "link_radius = 0.1", "link_radius = -0.1");
    assert!(
        matches!(e, LoadSceneError::Negative { ref field, .. } if field == "robot.link_radius"),
        "{e:?}"
    );
    let e = err_of(BASE, "max = [6.0, 8.0]", "max = [3.0, 8.0]");
    assert!(
        matches!(e, LoadSceneError::InvertedBox { coordinate: 0, .. }),
        "{e:?}"
    );
    assert_message(&e, &["obstacles[0].min[0] is 4"]);
}

#[test]
fn arm_links_and_bounds() {
    let e = err_of(ARM, "links = [1.0, 1.0]", "links = []");
    assert!(matches!(e, LoadSceneError::NoLinks { .. }), "{e:?}");
    assert_message(&e, &["robot.links is empty"]);
    let e = err_of(ARM, "links = [1.0, 1.0]", "links = [1.0, 1.0, 1.0]");
    assert!(
        matches!(
            e,
            LoadSceneError::LinkCount {
                bounds: 2,
                links: 3,
                ..
            }
        ),
        "{e:?}"
    );
    let many = format!("links = [{}]", vec!["0.1"; 65].join(", "));
    let e = err_of(ARM, "links = [1.0, 1.0]", &many);
    assert!(
        matches!(e, LoadSceneError::TooManyLinks { found: 65, .. }),
        "{e:?}"
    );
}

#[test]
fn planner_settings() {
    for (from, to, field) in [
        ("k = 5", "k = 0", "planner.k"),
        ("samples = 100", "samples = 0", "planner.samples"),
        (
            "max_samples = 1000",
            "max_samples = 0",
            "planner.max_samples",
        ),
    ] {
        let e = err_of(BASE, from, to);
        assert!(
            matches!(e, LoadSceneError::Zero { field: ref f, .. } if f == field),
            "{e:?}"
        );
        assert_message(&e, &[&format!("{field} is 0, but it must be at least 1")]);
    }
    for (from, to) in [
        ("resolution = 0.05", "resolution = 0.0"),
        ("resolution = 0.05", "resolution = -0.1"),
        ("resolution = 0.05", "resolution = nan"),
        ("timeout = 2.5", "timeout = 0.0"),
    ] {
        let e = err_of(BASE, from, to);
        assert!(
            matches!(e, LoadSceneError::NotPositive { .. }),
            "{to}: {e:?}"
        );
    }
    let e = err_of(BASE, "k = 5", "k = -5");
    assert!(matches!(e, LoadSceneError::Syntax { .. }), "{e:?}");
}

/// A sample count above what prm-core's roadmap options take is refused on load (at its
/// line in a file), not only when a command builds with it; the largest is accepted.
#[test]
fn planner_samples_within_the_roadmap_limit() {
    let max = prm_core::MAX_SAMPLES;
    let at_max = BASE.replacen("samples = 100", &format!("samples = {max}"), 1);
    assert_eq!(load(&at_max).unwrap().planner().samples, Some(max));
    let e = err_of(BASE, "samples = 100", &format!("samples = {}", max + 1));
    assert!(matches!(e, LoadSceneError::Syntax { .. }), "{e:?}");
    assert_message(
        &e,
        &[&format!(
            ":27:11: planner.samples: invalid value: integer `{}`, expected a whole number from 1 to {max}",
            max + 1
        )],
    );
    // a section made in code gets prm-core's own words
    let section = prm_scene::PlannerSection {
        samples: Some(max + 1),
        ..Default::default()
    };
    let scene = load(BASE).unwrap();
    let e = Scene::new(
        scene.robot().clone(),
        scene.bounds().to_vec(),
        Vec::new(),
        None,
        section,
        "mine",
    )
    .unwrap_err();
    assert!(matches!(e, LoadSceneError::OutOfRange { .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        format!(
            "mine: planner.samples is {}, but it must be below 2^31",
            max + 1
        )
    );
}

#[test]
fn polygons() {
    let e = err_of(
        BASE,
        "points = [[7.0, 7.0], [9.0, 7.0], [8.0, 9.0]]",
        "points = [[7.0, 7.0], [9.0, 7.0]]",
    );
    assert!(
        matches!(
            e,
            LoadSceneError::Polygon {
                problem: PolygonProblem::TooFewPoints(2),
                ..
            }
        ),
        "{e:?}"
    );
    assert_message(
        &e,
        &["obstacles[2].points has 2 points, but a polygon needs at least 3"],
    );
    let e = err_of(
        BASE,
        "points = [[7.0, 7.0], [9.0, 7.0], [8.0, 9.0]]",
        "points = [[7.0, 7.0], [9.0, 7.0], [8.0, 7.5], [8.0, 9.0]]",
    );
    assert!(
        matches!(
            e,
            LoadSceneError::Polygon {
                problem: PolygonProblem::NotConvex,
                ..
            }
        ),
        "{e:?}"
    );
    let e = err_of(
        BASE,
        "points = [[7.0, 7.0], [9.0, 7.0], [8.0, 9.0]]",
        "points = [[7.0, 7.0], [8.0, 7.0], [9.0, 7.0]]",
    );
    assert!(
        matches!(
            e,
            LoadSceneError::Polygon {
                problem: PolygonProblem::Degenerate,
                ..
            }
        ),
        "{e:?}"
    );
    let e = err_of(
        BASE,
        "points = [[7.0, 7.0], [9.0, 7.0], [8.0, 9.0]]",
        "points = [[7.0, 7.0], [9.0], [8.0, 9.0]]",
    );
    assert!(
        matches!(e, LoadSceneError::Dimension { ref field, .. } if field == "obstacles[2].points[1]"),
        "{e:?}"
    );
}

#[test]
fn a_query_may_give_one_end() {
    let start_only = BASE.replacen("goal = [9.0, 1.0]\n", "", 1);
    let scene = load(&start_only).unwrap();
    assert!(scene.query().is_none());
    assert_eq!(scene.query_start(), Some(&[1.0, 1.0][..]));
    assert_eq!(scene.query_goal(), None);
    // written back as it was given
    let again = Scene::from_toml_str(&scene.to_toml_string().unwrap(), "again").unwrap();
    assert_eq!(again, scene);
    let goal_only = BASE.replacen("start = [1.0, 1.0]\n", "", 1);
    let scene = load(&goal_only).unwrap();
    assert_eq!(
        (scene.query_start(), scene.query_goal()),
        (None, Some(&[9.0, 1.0][..]))
    );
    // the one end is still checked for form on loading
    let e = err_of(&start_only, "start = [1.0, 1.0]", "start = [1.0]");
    assert!(
        e.to_string().contains("query.start has 1 coordinate,"),
        "{e}"
    );
    let full = load(BASE).unwrap();
    assert_eq!(full.query_start(), Some(&[1.0, 1.0][..]));
    assert_eq!(full.query_goal(), Some(&[9.0, 1.0][..]));
}
