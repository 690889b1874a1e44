//! Tests of `prm ik`: solutions checked by an independent forward kinematics, exit codes and
//! error sentences.

use crate::common::{prm, stderr, stdout};

/// Tip pose of a planar arm: x = bx + Σ lᵢ cos(Σ_{j≤i} qⱼ), likewise y; θ = Σ qⱼ.
pub fn fk(base: [f64; 2], links: &[f64], q: &[f64]) -> [f64; 3] {
    let (mut x, mut y, mut theta) = (base[0], base[1], 0.0);
    for (l, qi) in links.iter().zip(q) {
        theta += qi;
        x += l * theta.cos();
        y += l * theta.sin();
    }
    [x, y, theta]
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

fn json(o: &std::process::Output) -> serde_json::Value {
    serde_json::from_str(&stdout(o)).unwrap_or_else(|e| panic!("{e}: {}", stdout(o)))
}

fn solutions(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|q| {
            q.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn fails(args: &[&str], code: i32, needle: &str) {
    let o = prm(args);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains(needle), "{args:?}: expected '{needle}' in '{e}'");
}

/// arm2.toml: base (0, 0), links 1 and 1, bounds [-3.14159, 3.14159] x [-3, 3].
#[allow(clippy::approx_constant)] // the file's values, not π
const ARM2_BOUNDS: [[f64; 2]; 2] = [[-3.14159, 3.14159], [-3.0, 3.0]];

#[test]
fn two_link_both_elbows_reach_the_pose() {
    for pose in [[1.2, 0.7], [-0.3, 1.1], [0.5, -1.6], [1.0, 1.0]] {
        let p = format!("{},{}", pose[0], pose[1]);
        let o = prm(&["ik", "scenes/arm2.toml", "--pose", &p, "--json"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let v = json(&o);
        assert_eq!(v["reachable"], true);
        assert_eq!(v["pose"][0].as_f64(), Some(pose[0]));
        let s = solutions(&v);
        assert_eq!(s.len(), 2, "{pose:?}: {s:?}");
        assert!(s[0][1] * s[1][1] < 0.0, "opposite elbows: {s:?}");
        for q in &s {
            let [x, y, _] = fk([0.0, 0.0], &[1.0, 1.0], q);
            assert!(
                (x - pose[0]).abs() < 1e-9 && (y - pose[1]).abs() < 1e-9,
                "{q:?}"
            );
            for (v, b) in q.iter().zip(ARM2_BOUNDS) {
                assert!(b[0] <= *v && *v <= b[1], "{q:?} outside the bounds");
            }
        }
    }
    let o = prm(&["ik", "scenes/arm2.toml", "--pose", "1,1"]);
    assert_eq!(o.status.code(), Some(0));
    let t = stdout(&o);
    assert!(
        t.starts_with("arm2: pose (1, 1), 2 solutions (closed form"),
        "{t}"
    );
    assert!(t.contains("q1") && t.contains("1.570796327"), "{t}");
}

#[test]
fn three_link_pose_with_orientation() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("arm3.toml");
    std::fs::write(
        &f,
        "[robot]\nkind = \"planar-arm\"\nbase = [0.5, -0.25]\nlinks = [1.0, 0.8, 0.4]\n\
         bounds = [[-3.2, 3.2], [-3.2, 3.2], [-3.2, 3.2]]\n",
    )
    .unwrap();
    let o = prm(&["ik", f.to_str().unwrap(), "--pose", "1.4,0.9,2.0", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = solutions(&json(&o));
    assert_eq!(s.len(), 2);
    for q in &s {
        let [x, y, th] = fk([0.5, -0.25], &[1.0, 0.8, 0.4], q);
        assert!((x - 1.4).abs() < 1e-9 && (y - 0.9).abs() < 1e-9, "{q:?}");
        assert!(angle_diff(th, 2.0) < 1e-9, "{q:?}");
    }
}

#[test]
fn many_links_numeric_within_bounds() {
    let o = prm(&[
        "ik",
        "scenes/arm7.toml",
        "--pose",
        "3,2,0.5",
        "--json",
        "--seed",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["method"], "numeric");
    let s = solutions(&v);
    assert_eq!(s.len(), 1);
    let [x, y, th] = fk([0.0, 0.0], &[1.0; 7], &s[0]);
    assert!((x - 3.0).abs() < 1e-9 && (y - 2.0).abs() < 1e-9 && angle_diff(th, 0.5) < 1e-9);
    assert!(s[0][0] >= -0.5, "joint 1 limit: {:?}", s[0]);
    assert!(s[0][1..].iter().all(|v| v.abs() <= 3.0));
}

#[test]
fn near_picks_the_nearest_solution() {
    let o = prm(&[
        "ik",
        "scenes/arm2.toml",
        "--pose",
        "1,1",
        "--near",
        "1.5,-1.4",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = solutions(&json(&o));
    assert_eq!(s.len(), 1);
    assert!(s[0][1] < 0.0, "{s:?}");
    let o = prm(&[
        "ik",
        "scenes/arm2.toml",
        "--pose",
        "1,1",
        "--near",
        "0.1,1.4",
        "--json",
    ]);
    assert!(solutions(&json(&o))[0][1] > 0.0);
    // the table lists both, and its header says how many are kept
    let o = prm(&["ik", "scenes/arm2.toml", "--pose", "1,1", "--near", "0,1"]);
    let t = stdout(&o);
    assert!(
        t.starts_with("arm2: pose (1, 1), 2 solutions, 1 kept (closed form"),
        "{t}"
    );
    assert_eq!(t.matches("(not nearest to --near)").count(), 1, "{t}");
}

#[test]
fn one_link_arm_says_why_a_pose_is_out_of_reach() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("arm1.toml");
    std::fs::write(
        &f,
        "[robot]\nkind = \"planar-arm\"\nbase = [0, 0]\nlinks = [1.0]\nbounds = [[-3.2, 3.2]]\n",
    )
    .unwrap();
    let f = f.to_str().unwrap();
    let o = prm(&["ik", f, "--pose", "0.5,0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("it is 0.5 from the base, nearer than the folded arm comes (1)"),
        "{}",
        stderr(&o)
    );
    let o = prm(&["ik", f, "--pose", "2,0"]);
    assert!(
        stderr(&o).contains("farther than the arm's reach 1"),
        "{}",
        stderr(&o)
    );
    let o = prm(&["ik", f, "--pose", "0,1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn check_drops_colliding_solutions() {
    // (1.4, -0.5): the elbow of one branch lies in the wall.
    let o = prm(&[
        "ik",
        "scenes/arm2.toml",
        "--pose",
        "1.4,-0.5",
        "--check",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(solutions(&v).len(), 1);
    let c = v["colliding"].as_array().unwrap();
    assert_eq!(c.len(), 1);
    assert_eq!(c[0]["collides_with"], "obstacle 1 'wall' (box)");
    let o = prm(&["ik", "scenes/arm2.toml", "--pose", "1.4,-0.5", "--check"]);
    assert!(
        stdout(&o).contains("obstacle 1 'wall' (box) (dropped)"),
        "{}",
        stdout(&o)
    );
    // Every solution collides: the tip inside the wall.
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "1.4,-1.0", "--check"],
        1,
        "pose (1.4, -1) has no collision-free solution: solution 1 hits obstacle 1 'wall' (box)",
    );
}

#[test]
fn unreachable_pose_exits_1() {
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "3,0"],
        1,
        "prm: pose (3, 0) is unreachable: it is 3 from the base, farther than the arm's reach 2",
    );
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "2,0,1"],
        1,
        "pose (2, 0, 1) is unreachable: a two-link arm reaches this position only with the last link at 0 rad, not 1",
    );
    // Near the base the elbow would have to fold past its limit of 3.
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "0.01,0"],
        1,
        "both elbow solutions break the scene's joint limits",
    );
    let o = prm(&["ik", "scenes/arm2.toml", "--pose", "0,2.5", "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let v = json(&o);
    assert_eq!(v["reachable"], false);
    assert!(solutions(&v).is_empty());
}

#[test]
fn bad_input_exits_2() {
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "1"],
        2,
        "--pose '1' has 1 value,",
    );
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "1,2,3,4"],
        2,
        "--pose '1,2,3,4' has 4 values",
    );
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "1,x"],
        2,
        "--pose value 2 is 'x', which is not a number",
    );
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "1,inf"],
        2,
        "not a finite number",
    );
    fails(
        &["ik", "scenes/narrow-passage.toml", "--pose", "1,1"],
        2,
        "inverse kinematics needs a planar-arm robot, but the scene's robot is a point",
    );
    fails(
        &["ik", "scenes/arm2.toml", "--pose", "1,1", "--near", "0"],
        2,
        "--near has 1 value but the arm has 2 joints",
    );
    fails(
        &["ik", "scenes/missing.toml", "--pose", "1,1"],
        2,
        "missing.toml",
    );
    fails(&["ik", "scenes/arm2.toml"], 2, "--pose");
}

#[test]
fn check_on_a_redundant_arm_looks_for_a_free_posture() {
    // the tip pose of a free arm7 configuration (checked free below by `plan`): the
    // solver's first posture hits the arm itself, another one is free
    let q = "0.8841762915466949,0.725360967782188,0.8855806966970898,1.327350851331151,0.7196957242197923,1.266974989996251,-1.412984315149156";
    let q: Vec<f64> = q.split(',').map(|v| v.parse().unwrap()).collect();
    let links = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    let scene = std::fs::read_to_string(crate::common::root().join("scenes/arm7.toml")).unwrap();
    assert!(
        scene.contains("links = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"),
        "{scene}"
    );
    assert!(scene.contains("base = [0.0, 0.0]"), "{scene}");
    let tip = fk([0.0, 0.0], &links, &q);
    let pose = format!("{},{}", tip[0], tip[1]);
    let o = prm(&[
        "ik",
        "scenes/arm7.toml",
        "--pose",
        &pose,
        "--check",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    let found = solutions(&v);
    assert_eq!(found.len(), 1);
    let reached = fk([0.0, 0.0], &links, &found[0]);
    assert!((reached[0] - tip[0]).hypot(reached[1] - tip[1]) < 1e-9);
    // the posture is free: a plan may start there
    let start = found[0]
        .iter()
        .map(f64::to_string)
        .collect::<Vec<_>>()
        .join(",");
    let o = prm(&[
        "plan",
        "scenes/arm7.toml",
        "--start",
        &start,
        "--samples",
        "300",
        "--json",
    ]);
    assert_ne!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!stderr(&o).contains("collides"), "{}", stderr(&o));
    // the first posture of the plain solver collides, as `plan` says of a start
    let o = prm(&["ik", "scenes/arm7.toml", "--pose", &pose, "--json"]);
    let first = solutions(&json(&o)).remove(0);
    let first = first
        .iter()
        .map(f64::to_string)
        .collect::<Vec<_>>()
        .join(",");
    let o = prm(&["plan", "scenes/arm7.toml", "--start", &first, "--json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("collides with links"), "{}", stderr(&o));
}

#[test]
fn a_folded_two_link_arm_at_its_base() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("two.toml");
    std::fs::write(
        &f,
        "[robot]\nkind = \"planar-arm\"\nbase = [0, 0]\nlinks = [1.0, 1.0]\nbounds = [[-3.2, 3.2], [-3.2, 3.2]]\n",
    )
    .unwrap();
    let f = f.to_str().unwrap();
    // a hair from the base: the closed form keeps its precision
    for pose in [[1e-8, 0.0], [1e-9, 1e-9], [0.0, 0.0], [-3e-8, 2e-8]] {
        let p = format!("{:e},{:e}", pose[0], pose[1]);
        let o = prm(&["ik", f, "--pose", &p, "--json"]);
        assert_eq!(o.status.code(), Some(0), "{p}: {}", stderr(&o));
        for q in solutions(&json(&o)) {
            let t = fk([0.0, 0.0], &[1.0, 1.0], &q);
            assert!((t[0] - pose[0]).hypot(t[1] - pose[1]) < 1e-12, "{p}: {q:?}");
        }
    }
    // at the base every orientation of the last link is reached
    for theta in [1.0, -2.5, 3.0] {
        let p = format!("0,0,{theta}");
        let o = prm(&["ik", f, "--pose", &p, "--json"]);
        assert_eq!(o.status.code(), Some(0), "{p}: {}", stderr(&o));
        let s = solutions(&json(&o));
        assert!(!s.is_empty());
        for q in s {
            let t = fk([0.0, 0.0], &[1.0, 1.0], &q);
            assert!(t[0].hypot(t[1]) < 1e-12 && angle_diff(t[2], theta) < 1e-12);
        }
    }
    // folded (links 2 and 1, tip 1 from the base): one posture, not the elbow at π and -π
    std::fs::write(
        f,
        "[robot]\nkind = \"planar-arm\"\nbase = [0, 0]\nlinks = [2.0, 1.0]\nbounds = [[-3.2, 3.2], [-3.2, 3.2]]\n",
    )
    .unwrap();
    let o = prm(&["ik", f, "--pose", "1,0", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(solutions(&json(&o)).len(), 1);
}

#[test]
fn a_three_link_pose_out_of_reach_names_the_wrist() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("three.toml");
    std::fs::write(
        &f,
        "[robot]\nkind = \"planar-arm\"\nbase = [0, 0]\nlinks = [1.0, 1.0, 1.0]\nbounds = [[-3.2, 3.2], [-3.2, 3.2], [-3.2, 3.2]]\n",
    )
    .unwrap();
    // the tip 2.9 from the base (within the reach 3), the last link pointing up: the wrist
    // is about 3 from the base, beyond the first two links' 2
    fails(
        &["ik", f.to_str().unwrap(), "--pose", "2.9,0,1.5"],
        1,
        "the wrist (the start of the last link) would be 2.999954038036 from the base, farther than the first two links reach (2)",
    );
}
