//! Tests of `prm traj`: stdout format, exit codes and error sentences.

use crate::common::{csv_rows as rows, prm, stderr, stdout};

fn fails(args: &[&str], code: i32, needle: &str) {
    let o = prm(args);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains(needle), "{args:?}: expected '{needle}' in '{e}'");
    assert!(stdout(&o).is_empty(), "no output on error");
}

#[test]
fn cubic_textbook_example_csv() {
    let o = prm(&[
        "traj",
        "cubic",
        "--q0",
        "10",
        "--qf",
        "20",
        "--t0",
        "0",
        "--tf",
        "1",
        "--samples",
        "5",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = stdout(&o);
    assert_eq!(s.lines().next(), Some("t,q,qd,qdd"));
    let r = rows(&s);
    assert_eq!(r.len(), 5);
    for row in &r {
        let t = row[0];
        assert!((row[1] - (10.0 + 30.0 * t * t - 20.0 * t * t * t)).abs() < 1e-12);
    }
    assert_eq!(r[4], vec![1.0, 20.0, 0.0, -60.0]);
    assert!(stderr(&o).contains("duration 1 s"));
}

#[test]
fn quintic_two_joints_header_and_json() {
    let o = prm(&[
        "traj",
        "quintic",
        "--q0",
        "0,1",
        "--qf",
        "40,-2",
        "--tf",
        "2",
        "--samples",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(stdout(&o).lines().next(), Some("t,q1,qd1,qdd1,q2,qd2,qdd2"));
    let o = prm(&[
        "traj",
        "quintic",
        "--q0",
        "0",
        "--qf",
        "40",
        "--tf",
        "2",
        "--samples",
        "3",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stderr(&o).is_empty(), "no summary with JSON on stdout");
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["duration"], 2.0);
    assert_eq!(v["t"].as_array().unwrap().len(), 3);
    assert_eq!(v["joints"][0]["q"][1], 20.0);
    assert_eq!(v["joints"][0]["qd"].as_array().unwrap().len(), 3);
    assert_eq!(v["joints"][0]["qdd"][2], 0.0);
}

#[test]
fn lspb_blend_time_and_range_error() {
    let o = prm(&[
        "traj", "lspb", "--q0", "0", "--qf", "40", "--t0", "0", "--tf", "1", "--v", "60",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        stderr(&o).contains("blend time 0.333333333333333"),
        "{}",
        stderr(&o)
    );
    let r = rows(&stdout(&o));
    assert_eq!(r.len(), 101);
    assert_eq!(r[100][1], 40.0);
    // a speed outside the range for the duration is infeasible, exit 1 as for --amax
    fails(
        &[
            "traj", "lspb", "--q0", "0", "--qf", "40", "--tf", "1", "--v", "90",
        ],
        1,
        "--v 90 is outside the allowed range (40, 80]",
    );
    fails(
        &[
            "traj", "lspb", "--q0", "40", "--qf", "0", "--tf", "1", "--v", "30",
        ],
        1,
        "allowed range (40, 80]",
    );
    fails(
        &[
            "traj", "lspb", "--q0", "0", "--qf", "40", "--tf", "1", "--v", "-60",
        ],
        2,
        "--v -60 must be positive",
    );
    // A zero move is a constant profile.
    let o = prm(&[
        "traj",
        "lspb",
        "--q0",
        "5",
        "--qf",
        "5",
        "--tf",
        "1",
        "--v",
        "1",
        "--samples",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(rows(&stdout(&o))[1], vec![1.0, 5.0, 0.0, 0.0]);
}

#[test]
fn min_time_bang_bang_and_sync() {
    let o = prm(&[
        "traj",
        "min-time",
        "--q0",
        "0",
        "--qf",
        "40",
        "--amax",
        "160",
        "--samples",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("switch times 0.5 s"), "{}", stderr(&o));
    assert_eq!(rows(&stdout(&o))[2], vec![1.0, 40.0, 0.0, -160.0]);
    for sync in ["phase", "time", "none"] {
        let o = prm(&[
            "traj", "min-time", "--q0", "0,10", "--qf", "40,-20", "--amax", "160", "--vmax",
            "60,50", "--sync", sync, "--dt", "0.01",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let r = rows(&stdout(&o));
        let last = r.last().unwrap();
        assert!((last[1] - 40.0).abs() < 1e-9 && (last[4] + 20.0).abs() < 1e-9);
        for row in &r {
            assert!(row[2].abs() <= 60.0 * (1.0 + 1e-9) && row[5].abs() <= 50.0 * (1.0 + 1e-9));
            assert!(row[3].abs() <= 160.0 * (1.0 + 1e-9) && row[6].abs() <= 160.0 * (1.0 + 1e-9));
        }
    }
    fails(
        &[
            "traj", "min-time", "--q0", "0", "--qf", "1", "--amax", "1", "--vmax", "1", "--vf", "2",
        ],
        2,
        "--vf 2 exceeds --vmax 1: a motion that keeps within --vmax cannot end faster than it (a --v0 above --vmax is taken, since the motion starts at that speed and brakes, but an end speed above it is never reached)",
    );
    fails(
        &[
            "traj", "min-time", "--q0", "0,0", "--qf", "1,1", "--amax", "1", "--vmax", "1", "--vf",
            "0,-3",
        ],
        2,
        "joint 2: --vf -3 exceeds --vmax 1: a motion that keeps within --vmax cannot end faster",
    );
    // a start above --vmax is slowed down at once, and the summary says so
    let o = prm(&[
        "traj",
        "min-time",
        "--q0",
        "0",
        "--qf",
        "10",
        "--v0",
        "3",
        "--vmax",
        "1",
        "--amax",
        "1",
        "--samples",
        "5",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--v0 3 exceeds --vmax 1: the motion brakes at --amax from the start"),
        "{}",
        stderr(&o)
    );
    assert_eq!(rows(&stdout(&o))[0][3], -1.0);
    let o = prm(&[
        "traj", "min-time", "--q0", "0", "--qf", "10", "--vmax", "1", "--amax", "1",
    ]);
    assert!(!stderr(&o).contains("exceeds"), "{}", stderr(&o));
    fails(
        &["traj", "min-time", "--q0", "0", "--qf", "1", "--amax", "0"],
        2,
        "--amax 0 must be positive",
    );
    fails(
        &[
            "traj", "min-time", "--q0", "0,1", "--qf", "1,2", "--amax", "1,2,3",
        ],
        2,
        "--amax has 3 values but --q0 has 2",
    );
}

#[test]
fn via_methods() {
    for method in ["poly", "cubic-spline", "cubic", "quintic", "lspb"] {
        let mut args = vec![
            "traj",
            "via",
            "--q",
            "0,30,10,50",
            "--t",
            "0,1,2.5,4",
            "--method",
            method,
            "--samples",
            "9",
        ];
        if method == "lspb" {
            args.extend(["--amax", "400"]);
        }
        let o = prm(&args);
        assert_eq!(o.status.code(), Some(0), "{method}: {}", stderr(&o));
        let r = rows(&stdout(&o));
        assert_eq!(r.len(), 9);
        assert!((r[8][1] - 50.0).abs() < 1e-9, "{method}");
        assert!((r[0][1]).abs() < 1e-12);
    }
    let o = prm(&[
        "traj",
        "via",
        "--q",
        "0,30,10,50",
        "--t",
        "0,1,2.5,4",
        "--method",
        "lspb",
        "--amax",
        "400",
    ]);
    assert!(stderr(&o).contains("max deviation from interior via points"));
    let o = prm(&[
        "traj",
        "via",
        "--q",
        "0,30,10;5,5,20",
        "--t",
        "0,1,2",
        "--method",
        "cubic",
        "--vv",
        "1;0",
        "--samples",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().next(), Some("t,q1,qd1,qdd1,q2,qd2,qdd2"));
    assert_eq!(rows(&stdout(&o))[1][2], 1.0);
    let o = prm(&[
        "traj",
        "via",
        "--q",
        "0,30,10",
        "--t",
        "0,1,2",
        "--method",
        "cubic-spline",
        "--natural",
        "--samples",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(rows(&stdout(&o))[0][3].abs() < 1e-12);
    // A single point is a constant.
    let o = prm(&[
        "traj", "via", "--q", "3", "--t", "1", "--method", "lspb", "--amax", "1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(rows(&stdout(&o)), vec![vec![1.0, 3.0, 0.0, 0.0]]);
}

#[test]
fn via_errors() {
    fails(
        &[
            "traj",
            "via",
            "--q",
            "0,30,10,50",
            "--t",
            "0,1,1,4",
            "--method",
            "cubic",
        ],
        2,
        "--t 1 is not greater than the previous time 1",
    );
    fails(
        &[
            "traj", "via", "--q", "0,30,10", "--t", "0,1,2,4", "--method", "cubic",
        ],
        2,
        "--q has 3 points but --t has 4",
    );
    fails(
        &[
            "traj", "via", "--q", "0,30,10", "--t", "0,1,2", "--method", "spline",
        ],
        2,
        "invalid value 'spline'",
    );
    fails(
        &[
            "traj", "via", "--q", "0,30,10", "--t", "0,1,2", "--method", "lspb",
        ],
        2,
        "--method lspb needs --amax",
    );
    fails(
        &[
            "traj",
            "via",
            "--q",
            "0,30,10,50",
            "--t",
            "0,1,2.5,4",
            "--method",
            "lspb",
            "--amax",
            "10",
        ],
        1,
        "--amax 10 is too low",
    );
    let q: Vec<String> = (0..12).map(|i| i.to_string()).collect();
    let (q, t) = (q.join(","), q.join(","));
    fails(
        &["traj", "via", "--q", &q, "--t", &t, "--method", "poly"],
        2,
        "--method poly takes at most 10 points, got 12",
    );
}

#[test]
fn bad_input_sentences() {
    fails(
        &[
            "traj", "cubic", "--q0", "10", "--qf", "20", "--t0", "1", "--tf", "1",
        ],
        2,
        "--tf 1 must be greater than --t0 1",
    );
    fails(
        &["traj", "cubic", "--q0", "10,1", "--qf", "20", "--tf", "1"],
        2,
        "--qf has 1 value but --q0 has 2",
    );
    fails(
        &["traj", "cubic", "--q0", "nan", "--qf", "20", "--tf", "1"],
        2,
        "--q0 value nan is not finite",
    );
    fails(
        &["traj", "cubic", "--q0", "abc", "--qf", "20", "--tf", "1"],
        2,
        "--q0: 'abc' is not a number",
    );
    fails(
        &["traj", "cubic", "--q0", "1", "--qf", "20", "--tf", "1e400"],
        2,
        "--tf value 1e400 is not finite",
    );
    fails(
        &[
            "traj",
            "cubic",
            "--q0",
            "1",
            "--qf",
            "2",
            "--tf",
            "1",
            "--samples",
            "0",
        ],
        2,
        "--samples 0",
    );
    fails(
        &[
            "traj", "cubic", "--q0", "1", "--qf", "2", "--tf", "1", "--dt", "-1",
        ],
        2,
        "--dt -1 must be positive",
    );
    fails(
        &[
            "traj", "cubic", "--q0", "1", "--qf", "2", "--tf", "1", "--dt", "1e-12",
        ],
        2,
        "rows",
    );
    // Negative numbers are values, not flags.
    let o = prm(&[
        "traj",
        "cubic",
        "--q0",
        "-10",
        "--qf",
        "-20",
        "--t0",
        "-1",
        "--tf",
        "0",
        "--samples",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(rows(&stdout(&o))[1], vec![0.0, -20.0, 0.0, 60.0]);
}

#[test]
fn output_file_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("out.csv");
    let o = prm(&[
        "traj",
        "cubic",
        "--q0",
        "0",
        "--qf",
        "1",
        "--tf",
        "1",
        "--dt",
        "0.25",
        "-o",
        f.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).is_empty());
    assert!(stderr(&o).contains("cubic"));
    let text = std::fs::read_to_string(&f).unwrap();
    assert_eq!(text.lines().count(), 6);
    assert!(text.lines().last().unwrap().starts_with("1,1,"));

    // a bad -o is refused before the plot is written (nothing is left half done)
    let plot = dir.path().join("p.svg");
    let missing = dir.path().join("nodir").join("out.csv");
    let o = prm(&[
        "traj",
        "cubic",
        "--q0",
        "0",
        "--qf",
        "1",
        "--tf",
        "1",
        "--plot",
        plot.to_str().unwrap(),
        "-o",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
    assert!(
        !plot.exists(),
        "the plot was written before the bad -o was found"
    );
}

#[test]
fn path_recorded_waypoints() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("wp.csv");
    std::fs::write(&f, "q1,q2\n0,0\n1,0\n1,0\n\n1,1\n").unwrap();
    let fp = f.to_str().unwrap();
    for extra in [
        &[][..],
        &["--blend", "0.05"][..],
        &[
            "--guard-distance",
            "0.2",
            "--guard-vmax",
            "0.2",
            "--guard-amax",
            "0.5",
        ][..],
    ] {
        let mut args = vec![
            "traj",
            "path",
            "--waypoints",
            fp,
            "--vmax",
            "1",
            "--amax",
            "2",
            "--dt",
            "0.001",
        ];
        args.extend_from_slice(extra);
        let o = prm(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let s = stdout(&o);
        assert_eq!(s.lines().next(), Some("t,q1,qd1,qdd1,q2,qd2,qdd2"));
        let r = rows(&s);
        let last = r.last().unwrap();
        assert!((last[1] - 1.0).abs() < 1e-9 && (last[4] - 1.0).abs() < 1e-9);
        for row in &r {
            for j in 0..2 {
                assert!(row[2 + 3 * j].abs() <= 1.0 * (1.0 + 1e-9));
                assert!(row[3 + 3 * j].abs() <= 2.0 * (1.0 + 1e-9));
            }
        }
        let e = stderr(&o);
        assert!(e.contains("duration"), "{e}");
        if extra.len() > 2 {
            assert!(
                e.contains("guarded start") && e.contains("free") && e.contains("guarded end"),
                "{e}"
            );
            // Within 0.2 of path distance from the start (first segment along q1), slow.
            for row in &r {
                if row[1] < 0.2 - 1e-9 && row[4] == 0.0 {
                    assert!(row[2].abs() <= 0.2 * (1.0 + 1e-9), "{row:?}");
                }
            }
        }
    }
    // One waypoint: zero duration.
    std::fs::write(&f, "0.5,0.5\n").unwrap();
    let o = prm(&[
        "traj",
        "path",
        "--waypoints",
        fp,
        "--vmax",
        "1",
        "--amax",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(rows(&stdout(&o)).len(), 1);
    // Non-numeric cell: line and column.
    std::fs::write(&f, "q1,q2\n0,0\n1,zz\n").unwrap();
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            fp,
            "--vmax",
            "1",
            "--amax",
            "2",
        ],
        2,
        "line 3, column 2: 'zz' is not a number",
    );
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            "/nonexistent/wp.csv",
            "--vmax",
            "1",
            "--amax",
            "2",
        ],
        2,
        "cannot read /nonexistent/wp.csv",
    );
    std::fs::write(&f, "0,0\n1,1\n").unwrap();
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            fp,
            "--vmax",
            "1,2,3",
            "--amax",
            "2",
        ],
        2,
        "--vmax has 3 values",
    );
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            fp,
            "--vmax",
            "1",
            "--amax",
            "2",
            "--blend",
            "-1",
        ],
        2,
        "--blend -1 must be 0 or more",
    );
    // --blend 0 never leaves the path: it runs through the collinear second waypoint at
    // full speed and stops at the corner
    let dir = tempfile::tempdir().unwrap();
    let w = dir.path().join("w.csv");
    std::fs::write(&w, "x,y\n0,0\n1,0\n2,0\n2,1\n").unwrap();
    let stop = run_json(&[
        "traj",
        "path",
        "--waypoints",
        w.to_str().unwrap(),
        "--vmax",
        "1",
        "--amax",
        "2",
        "--format",
        "json",
        "--samples",
        "3",
    ]);
    let straight = run_json(&[
        "traj",
        "path",
        "--waypoints",
        w.to_str().unwrap(),
        "--vmax",
        "1",
        "--amax",
        "2",
        "--blend",
        "0",
        "--format",
        "json",
        "--samples",
        "3",
    ]);
    // stops: 3 unit segments of 1/1 + 1/2 s each; straight on: 2 units (2.5 s) and 1 (1.5 s)
    assert!(
        (stop["duration"].as_f64().unwrap() - 4.5).abs() < 1e-9,
        "{stop}"
    );
    assert!(
        (straight["duration"].as_f64().unwrap() - 4.0).abs() < 1e-9,
        "{straight}"
    );
    let at_middle = &reached(&straight)[1];
    // 0.5 s to reach vmax over 0.25, then 0.75 at vmax
    assert!((at_middle.0 - 1.25).abs() < 1e-9, "{at_middle:?}");
}

// ---- `prm traj path --scene`: poses by inverse kinematics, --check, guarded zones ----

use crate::ik::fk;

fn run_json(args: &[&str]) -> serde_json::Value {
    let o = prm(args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

/// `(t, q)` of every waypoint in a `traj path` JSON answer.
fn reached(v: &serde_json::Value) -> Vec<(f64, Vec<f64>)> {
    v["waypoints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| {
            let q = w["q"].as_array().unwrap();
            (
                w["t"].as_f64().unwrap(),
                q.iter().map(|x| x.as_f64().unwrap()).collect(),
            )
        })
        .collect()
}

const ARM2_POSES: [[f64; 2]; 6] = [
    [1.5, 0.5],
    [1.3, 0.9],
    [1.0, 1.2],
    [0.5, 1.4],
    [0.0, 1.5],
    [-0.5, 1.4],
];

fn pose_path(extra: &[&str]) -> Vec<&'static str> {
    let mut a = vec![
        "traj",
        "path",
        "--scene",
        "scenes/arm2.toml",
        "--poses",
        "scenes/arm2-poses.csv",
        "--vmax",
        "1",
        "--amax",
        "2",
    ];
    for e in extra {
        a.push(Box::leak(e.to_string().into_boxed_str()));
    }
    a
}

#[test]
fn poses_are_reached_continuously_within_limits() {
    for timing in [&[][..], &["--blend", "0.05"][..]] {
        let mut args = pose_path(&["--format", "json", "--samples", "5"]);
        args.extend_from_slice(timing);
        let v = run_json(&args);
        let w = reached(&v);
        assert_eq!(w.len(), ARM2_POSES.len());
        if timing.is_empty() {
            // stop mode: the motion is at the pose at its waypoint time
            for ((_, q), p) in w.iter().zip(ARM2_POSES) {
                let [x, y, _] = fk([0.0, 0.0], &[1.0, 1.0], q);
                assert!(
                    (x - p[0]).abs() < 1e-9 && (y - p[1]).abs() < 1e-9,
                    "{q:?} {p:?}"
                );
            }
        }
        // continuous: one elbow branch all along, small steps
        for pair in w.windows(2) {
            assert!(pair[1].0 > pair[0].0, "waypoint times increase");
            for j in 0..2 {
                assert!((pair[1].1[j] - pair[0].1[j]).abs() < 0.5, "{pair:?}");
            }
        }
        // the first is the solution nearest the scene's query start [0, 1]: elbow q2 > 0
        assert!(w.iter().all(|(_, q)| q[1] > 0.0));
        assert_eq!(v["poses"].as_array().unwrap().len(), 6);
    }
    // 1 kHz sampling meets the limits; the end is the last pose
    let o = prm(&pose_path(&["--dt", "0.001", "--check"]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r = rows(&stdout(&o));
    assert!(r.len() > 1000);
    for row in &r {
        for j in 0..2 {
            assert!(row[2 + 3 * j].abs() <= 1.0 * (1.0 + 1e-9), "{row:?}");
            assert!(row[3 + 3 * j].abs() <= 2.0 * (1.0 + 1e-9), "{row:?}");
        }
    }
    let last = r.last().unwrap();
    let [x, y, _] = fk([0.0, 0.0], &[1.0, 1.0], &[last[1], last[4]]);
    assert!((x + 0.5).abs() < 1e-9 && (y - 1.4).abs() < 1e-9);
    let e = stderr(&o);
    assert!(e.contains("poses: 6 from scenes/arm2-poses.csv"), "{e}");
    assert!(e.contains("closed form"), "{e}");
    assert!(
        e.contains("check: 6 configurations and 5 segments are collision-free"),
        "{e}"
    );
}

#[test]
fn first_pose_follows_the_query_start() {
    // The same arm with its query start on the other elbow branch.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("arm2-down.toml");
    let text = std::fs::read_to_string(crate::common::root().join("scenes/arm2.toml"))
        .unwrap()
        .replace("start = [0.0, 1.0]", "start = [1.0, -1.0]");
    std::fs::write(&f, text).unwrap();
    let fp = f.to_str().unwrap();
    let v = run_json(&[
        "traj",
        "path",
        "--scene",
        fp,
        "--poses",
        "scenes/arm2-poses.csv",
        "--vmax",
        "1",
        "--amax",
        "2",
        "--format",
        "json",
        "--samples",
        "2",
    ]);
    assert!(reached(&v).iter().all(|(_, q)| q[1] < 0.0), "{v}");
}

#[test]
fn poses_keep_the_elbow_branch_that_stays_free() {
    // A disc blocks the elbow-down branch near the end of the tip's path only: choosing
    // each pose's nearest free solution started on that branch and jumped to the other
    // (2.98 rad in one step); the least-squared-steps choice takes the free branch from the
    // start. Mirrored, the other branch: the same.
    for (y, name) in [(-0.98, "down"), (0.98, "up")] {
        let scene = format!(
            "[robot]\nkind = \"planar-arm\"\nlinks = [1.0, 1.0]\nlink_radius = 0.02\n\
             bounds = [[-3.2, 3.2], [-3.0, 3.0]]\n\
             [[obstacles]]\nshape = \"circle\"\ncenter = [0.42, {y}]\nradius = 0.1\n"
        );
        for down in [true, false] {
            let mut poses = String::from("x,y\n");
            for k in 0..13 {
                let t = if down {
                    0.6 - 0.1 * k as f64
                } else {
                    -0.6 + 0.1 * k as f64
                };
                poses.push_str(&format!("1.4,{t:.2}\n"));
            }
            let (code, err, w) = scene_pose_path(&scene, &poses, "0");
            assert_eq!(code, Some(0), "{name} {down}: {err}");
            assert_eq!(w.len(), 13);
            for pair in w.windows(2) {
                let step = (0..2)
                    .map(|j| (pair[1].1[j] - pair[0].1[j]).abs())
                    .fold(0.0, f64::max);
                assert!(step < 0.2, "{name} {down}: {pair:?}");
            }
        }
    }
}

/// `(t, q)` of the waypoints of a `traj path` answer.
type Waypoints = Vec<(f64, Vec<f64>)>;

/// `traj path --scene SCENE --poses POSES --check --format json` in a temporary folder:
/// the exit code, stderr and the reached waypoints (empty unless it succeeded).
fn scene_pose_path(scene: &str, poses: &str, seed: &str) -> (Option<i32>, String, Waypoints) {
    let dir = tempfile::tempdir().unwrap();
    let (sf, pf) = (dir.path().join("s.toml"), dir.path().join("p.csv"));
    std::fs::write(&sf, scene).unwrap();
    std::fs::write(&pf, poses).unwrap();
    let o = prm(&[
        "traj",
        "path",
        "--scene",
        sf.to_str().unwrap(),
        "--poses",
        pf.to_str().unwrap(),
        "--vmax",
        "1",
        "--amax",
        "1",
        "--check",
        "--seed",
        seed,
        "--format",
        "json",
        "--samples",
        "2",
    ]);
    let w = if o.status.success() {
        reached(&serde_json::from_str(&stdout(&o)).unwrap())
    } else {
        Vec::new()
    };
    (o.status.code(), stderr(&o), w)
}

#[test]
fn a_pose_without_a_free_solution_is_refused_by_name() {
    // both elbow branches of pose 2 put the arm into the post
    let scene = std::fs::read_to_string(crate::common::root().join("scenes/arm2.toml")).unwrap();
    let (code, err, _) = scene_pose_path(&scene, "x,y\n-0.6,1.2\n-0.9,1.4\n-0.9,1.5\n", "0");
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("line 3: pose 2 (-0.9, 1.4) has no collision-free solution (2 solutions found collide, the first with obstacle 2 'post'"),
        "{err}"
    );
}

#[test]
fn scene_pose_paths_take_segments_that_are_free_too() {
    // the least squared steps would sweep the arm through the disc between poses 2 and 3;
    // the other elbow at pose 3 does not
    let scene = "[robot]\nkind = \"planar-arm\"\nbase = [-0.395, 0.86]\nlinks = [1.01, 1.097]\n\
                 link_radius = 0.03\nbounds = [[-3.109, 2.866], [-3.168, 3.087]]\n\
                 [[obstacles]]\nshape = \"circle\"\ncenter = [0.48, 1.548]\nradius = 0.391\n";
    let poses = "-0.6344739077666679,-0.7468560762199584\n1.012979188306337,1.6255257083979755\n\
                 -1.833833717560466,1.514414712403071\n";
    let (code, err, w) = scene_pose_path(scene, poses, "0");
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(w.len(), 3);
}

#[test]
fn a_redundant_arm_keeps_a_smooth_posture_family() {
    // poses made by forward kinematics from a joint path of steps of 0.05 rad at most,
    // collision-free; the numeric solver's first posture used to lead into a 0.73 rad
    // jump through an obstacle, whatever the seed
    let mut scene = String::from(
        "[robot]\nkind = \"planar-arm\"\nlinks = [0.576, 0.585, 0.67, 1.02, 0.648]\n\
         link_radius = 0.03\nbounds = [[-3.1, 3.1], [-3.1, 3.1], [-3.1, 3.1], [-3.1, 3.1], [-3.1, 3.1]]\n",
    );
    for (c, r) in [
        (
            [-1.012652766148182, 1.4587591423328354],
            0.17437139681717095,
        ),
        ([-2.033319638753329, 1.6463548986193772], 0.154368206230973),
        ([0.6576483959722892, 1.0494851960719838], 0.4369902494140955),
        ([1.2867969975076332, 1.501858583892059], 0.34111284101768224),
        ([-2.065231966306715, 3.188973667315055], 0.2050047145853665),
        ([1.8120201287555786, -0.29223764398429], 0.1632080163669766),
    ] {
        scene.push_str(&format!(
            "[[obstacles]]\nshape = \"circle\"\ncenter = [{}, {}]\nradius = {r}\n",
            c[0], c[1]
        ));
    }
    let poses = "2.9541644481520546,-0.9249549173130073\n2.8671546616113357,-1.1680816025502452\n\
                 2.757821585371527,-1.4007707907553035\n2.6274703888306083,-1.6208807153645224\n\
                 2.4776164213987104,-1.8264331672367742\n2.3099647457811145,-2.0156344059831577\n";
    for seed in ["0", "1", "2", "3"] {
        let (code, err, w) = scene_pose_path(&scene, poses, seed);
        assert_eq!(code, Some(0), "seed {seed}: {err}");
        for pair in w.windows(2) {
            let step = (0..5)
                .map(|j| (pair[1].1[j] - pair[0].1[j]).abs())
                .fold(0.0, f64::max);
            assert!(step < 0.2, "seed {seed}: {pair:?}");
        }
    }
}

#[test]
fn poses_with_orientation_on_three_links() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("arm3.toml");
    std::fs::write(
        &scene,
        "[robot]\nkind = \"planar-arm\"\nlinks = [1.0, 1.0, 0.5]\n\
         bounds = [[-3.2, 3.2], [-3.2, 3.2], [-3.2, 3.2]]\n",
    )
    .unwrap();
    let poses = dir.path().join("p.csv");
    std::fs::write(
        &poses,
        "# x, y, theta\n1.8,0.4,0.2\n1.5,0.9,0.6\n1.1,1.3,1.0\n0.6,1.6,1.4\n",
    )
    .unwrap();
    let v = run_json(&[
        "traj",
        "path",
        "--scene",
        scene.to_str().unwrap(),
        "--poses",
        poses.to_str().unwrap(),
        "--vmax",
        "1,1,2",
        "--amax",
        "2",
        "--format",
        "json",
        "--samples",
        "3",
    ]);
    let expected = [
        [1.8, 0.4, 0.2],
        [1.5, 0.9, 0.6],
        [1.1, 1.3, 1.0],
        [0.6, 1.6, 1.4],
    ];
    let w = reached(&v);
    for ((_, q), p) in w.iter().zip(expected) {
        let [x, y, th] = fk([0.0, 0.0], &[1.0, 1.0, 0.5], q);
        assert!((x - p[0]).abs() < 1e-9 && (y - p[1]).abs() < 1e-9, "{q:?}");
        assert!((th - p[2]).abs() < 1e-9, "{q:?}");
    }
    for pair in w.windows(2) {
        assert!(
            (0..3).all(|j| (pair[1].1[j] - pair[0].1[j]).abs() < 0.8),
            "{pair:?}"
        );
    }
}

#[test]
fn check_reports_the_colliding_segment() {
    // Without obstacles, the straight joint-space segment from pose 2 to pose 3 is found;
    // a small disc at its middle's tip blocks that segment and nothing else.
    let dir = tempfile::tempdir().unwrap();
    let free = dir.path().join("free.toml");
    let head = "[robot]\nkind = \"planar-arm\"\nlinks = [1.0, 1.0]\nlink_radius = 0.02\n\
                bounds = [[-3.2, 3.2], [-3.0, 3.0]]\n";
    std::fs::write(&free, head).unwrap();
    let poses = dir.path().join("p.csv");
    std::fs::write(&poses, "x,y\n1.9,0.2\n1.6,0.9\n-0.6,1.5\n-1.2,1.0\n").unwrap();
    let args = |scene: &str| {
        vec![
            "traj".to_string(),
            "path".into(),
            "--scene".into(),
            scene.into(),
            "--poses".into(),
            poses.to_str().unwrap().into(),
            "--vmax".into(),
            "1".into(),
            "--amax".into(),
            "2".into(),
            "--check".into(),
            "--format".into(),
            "json".into(),
            "--samples".into(),
            "2".into(),
        ]
    };
    let a: Vec<String> = args(free.to_str().unwrap());
    let v = run_json(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let w = reached(&v);
    let mid: Vec<f64> = (0..2).map(|j| 0.5 * (w[1].1[j] + w[2].1[j])).collect();
    let tip = fk([0.0, 0.0], &[1.0, 1.0], &mid);
    let blocked = dir.path().join("blocked.toml");
    std::fs::write(
        &blocked,
        format!(
            "{head}[[obstacles]]\nshape = \"circle\"\nname = \"blocker\"\ncenter = [{}, {}]\nradius = 0.05\n",
            tip[0], tip[1]
        ),
    )
    .unwrap();
    let a = args(blocked.to_str().unwrap());
    fails(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        1,
        "prm: segment 2 (pose 2 to pose 3) collides with obstacle 1 'blocker' (circle)",
    );
    // Without --check the path is timed anyway.
    let a: Vec<String> = args(blocked.to_str().unwrap())
        .into_iter()
        .filter(|s| s != "--check")
        .collect();
    assert_eq!(
        prm(&a.iter().map(String::as_str).collect::<Vec<_>>())
            .status
            .code(),
        Some(0)
    );
    // A pose whose arm is in collision is named with its line.
    std::fs::write(
        &poses,
        "x,y\n# the first one touches the blocker\n1.9,0.2\n1.6,0.9\n",
    )
    .unwrap();
    let p1 = fk([0.0, 0.0], &[1.0, 1.0], &w[0].1);
    std::fs::write(
        &blocked,
        format!(
            "{head}[[obstacles]]\nshape = \"circle\"\nname = \"blocker\"\ncenter = [{}, {}]\nradius = 0.05\n",
            p1[0], p1[1]
        ),
    )
    .unwrap();
    let a = args(blocked.to_str().unwrap());
    fails(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        1,
        // (both elbow branches touch it: no collision-free solution, said at the pose)
        "line 3: pose 1 (1.9, 0.2) has no collision-free solution (2 solutions found collide, the first with obstacle 1 'blocker' (circle))",
    );
}

#[test]
fn waypoints_checked_in_a_scene() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("wp.csv");
    std::fs::write(&f, "q1,q2\n1,1\n3,1\n8,1\n").unwrap();
    let fp = f.to_str().unwrap();
    let base = [
        "traj",
        "path",
        "--scene",
        "scenes/narrow-passage.toml",
        "--waypoints",
        fp,
        "--vmax",
        "1",
        "--amax",
        "2",
    ];
    let mut a = base.to_vec();
    a.push("--check");
    fails(
        &a,
        1,
        "segment 2 (waypoint 2 to waypoint 3) collides with obstacle 1 'wall-lower' (box)",
    );
    std::fs::write(&f, "1,1\n11,1\n").unwrap();
    // bad input, as a start outside the bounds is for plan
    fails(
        &a,
        2,
        "waypoint 2 (line 2) is outside the scene's bounds: coordinate 1 is 11, not in [0, 10]",
    );
    std::fs::write(&f, "1,1,1\n2,2,2\n").unwrap();
    fails(
        &base,
        2,
        "has 3 columns but the robot of scenes/narrow-passage.toml has 2",
    );
}

#[test]
fn guard_clearance_limits_the_speed_near_obstacles() {
    let scene =
        prm_scene::Scene::from_path(&crate::common::root().join("scenes/arm2.toml")).unwrap();
    let checker = scene.checker();
    use prm_scene::prm_core::ValidityChecker;
    let c = 0.4;
    let o = prm(&pose_path(&[
        "--dt",
        "0.001",
        "--guard-clearance",
        "0.4",
        "--guard-vmax",
        "0.2",
        "--guard-amax",
        "0.5",
    ]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r = rows(&stdout(&o));
    let (mut inside, mut fast_outside) = (0, 0);
    for row in &r {
        let q = [row[1], row[4]];
        let speed = row[2].abs().max(row[5].abs());
        for j in 0..2 {
            assert!(row[2 + 3 * j].abs() <= 1.0 * (1.0 + 1e-9), "{row:?}");
            assert!(row[3 + 3 * j].abs() <= 2.0 * (1.0 + 1e-9), "{row:?}");
        }
        if checker.clearance(&q).unwrap() < c {
            inside += 1;
            assert!(
                speed <= 0.2 * (1.0 + 1e-9),
                "too fast near an obstacle: {row:?}"
            );
            for j in 0..2 {
                assert!(row[3 + 3 * j].abs() <= 0.5 * (1.0 + 1e-9), "{row:?}");
            }
        } else if speed > 0.2 * 1.01 {
            fast_outside += 1;
        }
    }
    assert!(
        inside > 100 && fast_outside > 100,
        "{inside} {fast_outside}"
    );
    let e = stderr(&o);
    assert!(
        e.contains("in 2 zones (clearance below 0.4 at path distance [0, "),
        "{e}"
    );
    assert!(e.contains(", free "), "{e}");
    // Guarded and free time add up to the duration.
    let v = run_json(&pose_path(&[
        "--format",
        "json",
        "--guard-clearance",
        "0.4",
        "--guard-vmax",
        "0.2",
        "--guard-amax",
        "0.5",
    ]));
    let zones = v["zones"].as_array().unwrap();
    assert_eq!(zones.len(), 2);
    assert_eq!(zones[0][0].as_f64(), Some(0.0));
    // A clearance no configuration comes below: no zone.
    let o = prm(&pose_path(&[
        "--guard-clearance",
        "0.01",
        "--guard-vmax",
        "0.2",
        "--guard-amax",
        "0.5",
    ]));
    assert!(stderr(&o).contains("guarded 0 s (the clearance never falls below 0.01)"));
}

#[test]
fn guard_distance_with_poses() {
    let o = prm(&pose_path(&[
        "--dt",
        "0.001",
        "--guard-distance",
        "0.3",
        "--guard-vmax",
        "0.1",
        "--guard-amax",
        "0.5",
    ]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r = rows(&stdout(&o));
    // path distance travelled so far, from the 1 kHz samples (slightly under the true one)
    let mut s = 0.0;
    let mut prev = [r[0][1], r[0][4]];
    for row in &r {
        let q = [row[1], row[4]];
        s += ((q[0] - prev[0]).powi(2) + (q[1] - prev[1]).powi(2)).sqrt();
        prev = q;
        if s < 0.3 - 1e-3 {
            let speed = (row[2] * row[2] + row[5] * row[5]).sqrt();
            assert!(row[2].abs() <= 0.1 * (1.0 + 1e-9), "{row:?}");
            assert!(row[5].abs() <= 0.1 * (1.0 + 1e-9), "{row:?}");
            assert!(speed.is_finite());
        }
    }
    assert!(stderr(&o).contains("guarded start"), "{}", stderr(&o));
}

#[test]
fn pose_path_errors() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.csv");
    let fp = f.to_str().unwrap().to_string();
    let with = |file: &str| {
        vec![
            "traj".to_string(),
            "path".into(),
            "--scene".into(),
            "scenes/arm2.toml".into(),
            "--poses".into(),
            file.into(),
            "--vmax".into(),
            "1".into(),
            "--amax".into(),
            "2".into(),
        ]
    };
    let a = with(&fp);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    std::fs::write(&f, "x,y\n1.5,0.5\n3,0\n").unwrap();
    fails(
        &a,
        1,
        "p.csv line 3: pose 2 (3, 0) is unreachable: it is 3 from the base, farther than the arm's reach 2",
    );
    std::fs::write(&f, "x,y\n1.5,0.5\n1,zz\n").unwrap();
    fails(&a, 2, "p.csv line 3, column 2: 'zz' is not a number");
    std::fs::write(&f, "1,2,3,4\n").unwrap();
    fails(&a, 2, "has 4 columns, but a pose is x,y or x,y,theta");
    std::fs::write(&f, "x,y\n").unwrap();
    fails(&a, 2, "p.csv has no poses");
    std::fs::write(&f, "1,1\n").unwrap();
    let mut point = a.clone();
    point[3] = "scenes/narrow-passage.toml";
    fails(
        &point,
        2,
        "needs a planar-arm robot, but the scene's robot is a point",
    );
    // --poses, --check and --guard-clearance need --scene
    for extra in [
        &["--poses", "x.csv"][..],
        &["--waypoints", "x.csv", "--check"][..],
        &[
            "--waypoints",
            "x.csv",
            "--guard-clearance",
            "0.1",
            "--guard-vmax",
            "1",
            "--guard-amax",
            "1",
        ][..],
    ] {
        let mut b = vec!["traj", "path", "--vmax", "1", "--amax", "2"];
        b.extend_from_slice(extra);
        fails(&b, 2, "--scene");
    }
    let mut b = a.clone();
    b.extend_from_slice(&[
        "--guard-clearance",
        "0",
        "--guard-vmax",
        "1",
        "--guard-amax",
        "1",
    ]);
    fails(&b, 2, "--guard-clearance 0 must be positive");
    let mut b = a.clone();
    b.extend_from_slice(&[
        "--guard-clearance",
        "0.1",
        "--guard-distance",
        "1",
        "--guard-vmax",
        "1",
        "--guard-amax",
        "1",
    ]);
    fails(&b, 2, "cannot be used with");
    let mut b = a.clone();
    b.extend_from_slice(&["--resolution", "-1"]);
    fails(&b, 2, "--resolution");
}

#[test]
fn pose_path_output_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("arm2.json");
    let o = prm(&pose_path(&[
        "--format",
        "json",
        "-o",
        out.to_str().unwrap(),
    ]));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
    assert!(stderr(&o).contains("path: 6 waypoints"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["joints"].as_array().unwrap().len(), 2);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temp file left"
    );
}

#[test]
fn plot_writes_svg_and_png_of_the_profiles() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("quintic.svg");
    let out = crate::common::prm(&[
        "traj",
        "quintic",
        "--q0",
        "0",
        "--qf",
        "40",
        "--t0",
        "0",
        "--tf",
        "2",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        crate::common::stderr(&out)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg"));
    for label in ["position", "velocity", "acceleration"] {
        assert!(text.contains(label), "{label}");
    }
    let png = dir.path().join("via.png");
    let out = crate::common::prm(&[
        "traj",
        "via",
        "--q",
        "0,30,10,50",
        "--t",
        "0,1,2.5,4",
        "--method",
        "cubic",
        "--plot",
        png.to_str().unwrap(),
        "--size",
        "600x500",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        crate::common::stderr(&out)
    );
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (600, 500));
    let out = crate::common::prm(&[
        "traj", "cubic", "--q0", "0", "--qf", "1", "--t0", "0", "--tf", "1", "--plot", "x.bmp",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(crate::common::stderr(&out).contains("bmp"));
}

/// Parabolic blends cut the path's corners: `traj path --check` refuses a blended motion
/// that leaves the free space (exit 1, naming the obstacle and the flag) and writes no
/// trajectory file (`plan --trajectory` shrinks such blends instead: see the plan tests).
#[test]
fn traj_path_check_refuses_blends_that_collide() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("wall.toml");
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n\n[[obstacles]]\nshape = \"box\"\nname = \"wall\"\nmin = [4.0, 0.0]\nmax = [6.0, 8.0]\n\n[query]\nstart = [1.0, 1.0]\ngoal = [9.0, 1.0]\n",
    )
    .unwrap();
    let out_csv = dir.path().join("t.csv");
    let s = scene.to_str().unwrap();
    let o = out_csv.to_str().unwrap();
    let wp = dir.path().join("wp.csv");
    std::fs::write(&wp, "x,y\n1,1\n3.99,8.01\n6.01,8.01\n9,1\n").unwrap();
    let args = [
        "traj",
        "path",
        "--scene",
        s,
        "--waypoints",
        wp.to_str().unwrap(),
        "--vmax",
        "10",
        "--amax",
        "2",
        "--blend",
        "1",
        "--check",
        "-o",
        o,
    ];
    let traj = prm(&args);
    let err = stderr(&traj);
    assert_eq!(traj.status.code(), Some(1), "{err}");
    assert!(err.contains("'wall'") && err.contains("--blend"), "{err}");
    assert!(!out_csv.exists());
    // without blends the same waypoints pass the check (they go round the wall)
    let plain: Vec<&str> = args
        .iter()
        .copied()
        .filter(|a| *a != "--blend" && *a != "1")
        .collect();
    let ok = prm(&plain);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    assert!(out_csv.exists());
}

/// From the second black-box review: values too far apart in magnitude are refused instead of
/// NaN rows or a motion that never arrives; flags that a method cannot honour are refused;
/// infeasible combinations of valid values exit 1.
#[test]
fn extreme_and_unhonoured_inputs_are_refused() {
    let cases: &[(&[&str], i32, &str)] = &[
        (
            &[
                "traj", "min-time", "--q0", "0", "--qf", "1", "--amax", "1", "--v0", "1e200",
            ],
            2,
            "too far apart",
        ),
        (
            &[
                "traj", "cubic", "--q0", "0", "--qf", "1", "--tf", "1", "--v0", "1e300",
            ],
            2,
            "too far apart",
        ),
        (
            &["traj", "cubic", "--q0", "0", "--qf", "1", "--tf", "1e300"],
            2,
            "the duration 1e300 s is too long",
        ),
        (
            &[
                "traj",
                "via",
                "--q",
                "0,30,10,50",
                "--t",
                "0,1,2.5,4",
                "--method",
                "lspb",
                "--amax",
                "400",
                "--v0",
                "5",
            ],
            2,
            "--v0",
        ),
        (
            &[
                "traj", "min-time", "--q0", "0,0", "--qf", "1,2", "--amax", "2", "--vmax", "1",
                "--vf", "0.8,0", "--sync", "none",
            ],
            2,
            "--sync",
        ),
        (
            &[
                "traj", "lspb", "--q0", "0", "--qf", "40", "--tf", "1", "--v", "40",
            ],
            1,
            "outside the allowed range",
        ),
        (
            &[
                "traj",
                "via",
                "--q",
                "0,30,10,50",
                "--t",
                "0,1,2.5,4",
                "--method",
                "lspb",
                "--amax",
                "50",
            ],
            1,
            "is needed",
        ),
    ];
    // (`fails` also asserts that nothing, so no NaN row, reaches stdout)
    for (args, code, needle) in cases {
        fails(args, *code, needle);
    }
}

/// The output format follows the file's extension unless `--format` says otherwise, and a
/// `--format` that contradicts the extension is an error.
#[test]
fn output_format_follows_the_extension() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("out.json");
    let base = [
        "traj",
        "cubic",
        "--q0",
        "0",
        "--qf",
        "1",
        "--tf",
        "1",
        "--samples",
        "3",
    ];
    let mut args: Vec<&str> = base.to_vec();
    let j = json.to_str().unwrap();
    args.extend(["-o", j]);
    assert_eq!(prm(&args).status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["duration"], 1.0);
    let csv = dir.path().join("out.csv");
    let c = csv.to_str().unwrap();
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["-o", c, "--format", "json"]);
    let out = prm(&args);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--format json"), "{}", stderr(&out));
    assert!(!csv.exists());
}

/// Stderr of a successful run.
fn ok_stderr(args: &[&str]) -> (Vec<Vec<f64>>, String) {
    let o = prm(args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    (rows(&stdout(&o)), stderr(&o))
}

/// LSPB whose blend acceleration overflows is refused (it printed NaN and inf rows, JSON
/// nulls, with exit 0), like cubic and quintic.
#[test]
fn lspb_overflow_is_refused() {
    for (qf, tf, v) in [("1", "1e-300", "1.5e300"), ("1e308", "1", "1.5e308")] {
        for format in ["csv", "json"] {
            fails(
                &[
                    "traj",
                    "lspb",
                    "--q0",
                    "0",
                    "--qf",
                    qf,
                    "--tf",
                    tf,
                    "--v",
                    v,
                    "--samples",
                    "5",
                    "--format",
                    format,
                ],
                2,
                &format!("at --v {v} needs a blend acceleration that overflows"),
            );
        }
    }
    fails(
        &[
            "traj", "lspb", "--q0", "0", "--qf", "1e-300", "--tf", "1", "--amax", "1e300",
        ],
        2,
        "their duration underflows",
    );
    fails(
        &[
            "traj", "lspb", "--q0", "0", "--qf", "1e308", "--tf", "1", "--amax", "1",
        ],
        2,
        "--amax 1 is too low for a move of 1e308 in 1 s, and no finite acceleration is enough",
    );
    // the other laws: refused too, never a NaN row
    fails(
        &[
            "traj", "min-time", "--q0", "0", "--qf", "1e308", "--amax", "1e-308",
        ],
        2,
        "too far apart",
    );
    fails(
        &[
            "traj",
            "via",
            "--q",
            "0,1,2",
            "--t",
            "0,1e-100,1e100",
            "--method",
            "cubic",
        ],
        2,
        "too far apart",
    );
}

/// `--sync phase` that is impossible (start velocities not proportional to the
/// displacement) says it fell back to time synchronisation instead of claiming a straight
/// line.
#[test]
fn impossible_phase_sync_is_not_claimed() {
    let base = [
        "traj",
        "min-time",
        "--q0",
        "0,10",
        "--qf",
        "40,-20",
        "--amax",
        "160,100",
        "--vmax",
        "60,50",
        "--samples",
        "11",
    ];
    let with = |extra: &[&'static str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        a
    };
    let (phase, e) = ok_stderr(&with(&["--v0", "10,-5", "--sync", "phase"]));
    assert!(!e.contains("phase synchronisation,"), "{e}");
    assert!(
        e.contains("2 joints, time synchronisation, duration"),
        "{e}"
    );
    assert!(
        e.contains(
            "note: --sync phase is impossible (--v0 10, -5 is not proportional to the displacement --qf - --q0 = 40, -30), so the joints are time-synchronised instead"
        ),
        "{e}"
    );
    let (time, _) = ok_stderr(&with(&["--v0", "10,-5", "--sync", "time"]));
    assert_eq!(phase, time);
    // JSON on stdout carries the synchronisation used and the note
    let o = prm(&with(&["--v0", "10,-5", "--format", "json"]));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["sync"], "time");
    assert!(
        v["note"]
            .as_str()
            .unwrap()
            .contains("--sync phase is impossible")
    );
    // proportional start velocities: a real straight line, and said so
    let (r, e) = ok_stderr(&with(&["--v0", "8,-6"]));
    assert!(
        e.contains("phase synchronisation") && !e.contains("note"),
        "{e}"
    );
    for row in &r {
        let (f1, f2) = (row[1] / 40.0, (row[4] - 10.0) / -30.0);
        assert!((f1 - f2).abs() < 1e-9, "{row:?}");
    }
}

/// The polynomial's refusal states the real reason: rounding for 5 or 10 points (it said
/// "use at most 10 points" to both), the limit only beyond 10. (Seven and ten points a
/// second apart were refused here until the polynomial was solved in Newton form; they are
/// met now, and these clustered times are what is still too ill-conditioned.)
#[test]
fn poly_refusal_is_true() {
    for (q, t) in [
        ("0,1,-1,1,0", "0,0.001,0.002,0.003,1"),
        (
            "0,3,-1,4,2,5,0,3,-4,1",
            "0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,10",
        ),
    ] {
        let o = prm(&["traj", "via", "--q", q, "--t", t, "--method", "poly"]);
        assert_eq!(o.status.code(), Some(2));
        let e = stderr(&o);
        let n = q.split(',').count();
        assert!(
            e.contains(&format!(
                "--method poly through these {n} points is too ill-conditioned: rounding would miss a point or an end condition by "
            )),
            "{e}"
        );
        assert!(
            e.contains("more than the 1e-9 allowed; use --method cubic-spline"),
            "{e}"
        );
        assert!(!e.contains("at most"), "{e}");
    }
    // seven points a second apart are met (they were refused)
    let (r, _) = ok_stderr(&[
        "traj",
        "via",
        "--q",
        "0,3,-1,4,2,5,0",
        "--t",
        "0,1,2,3,4,5,6",
        "--method",
        "poly",
        "--samples",
        "7",
    ]);
    for (row, q) in r.iter().zip([0.0, 3.0, -1.0, 4.0, 2.0, 5.0, 0.0]) {
        assert!((row[1] - q).abs() <= 1e-9 * 5.0, "{row:?}");
    }
    // a well-conditioned set of 7 points is fine
    let (r, _) = ok_stderr(&[
        "traj",
        "via",
        "--q",
        "0,1,2,3,4,5,6",
        "--t",
        "0,1,2,3,4,5,6",
        "--method",
        "poly",
        "--samples",
        "2",
    ]);
    assert_eq!(r[1][..2], [6.0, 6.0]);
}

/// An overflowing duration is named as such (it said "--tf 1000…(309 digits) must be
/// greater than --t0 -1000…"), extreme numbers are written compactly, and no limit of
/// "inf" is ever said to be needed.
#[test]
fn extreme_numbers_in_messages() {
    fails(
        &[
            "traj", "cubic", "--q0", "0", "--qf", "1", "--t0", "-1e308", "--tf", "1e308",
        ],
        2,
        "prm: the duration --tf 1e308 minus --t0 -1e308 overflows: it must be a finite number of seconds",
    );
    fails(
        &[
            "traj", "cubic", "--q0", "0", "--qf", "1", "--t0", "2e300", "--tf", "1e300",
        ],
        2,
        "--tf 1e300 must be greater than --t0 2e300",
    );
    fails(
        &[
            "traj", "min-time", "--q0", "0", "--qf", "1", "--amax", "-1e300",
        ],
        2,
        "--amax -1e300 must be positive",
    );
    fails(
        &[
            "traj", "cubic", "--q0", "0", "--qf", "1", "--tf", "1", "--dt", "-1e300",
        ],
        2,
        "--dt -1e300 must be positive",
    );
    let via = |t: &'static str, amax: &'static str| {
        vec![
            "traj",
            "via",
            "--q",
            "0,30,10,50",
            "--t",
            t,
            "--method",
            "lspb",
            "--amax",
            amax,
        ]
    };
    fails(
        &via("0,1e-160,2.5,4", "1e308"),
        2,
        "--amax 1e308 is too low for these via points, and no finite acceleration is enough: the times are too close together for the positions",
    );
    fails(
        &via("0,1,2.5,4", "1e-300"),
        1,
        "--amax 1e-300 is too low for these via points, at least 71.1",
    );
    for args in [
        via("0,1e-160,2.5,4", "1e308"),
        via("0,1,2.5,4", "1e-300"),
        vec![
            "traj", "cubic", "--q0", "0", "--qf", "1", "--t0", "-1e308", "--tf", "1e308",
        ],
    ] {
        let e = stderr(&prm(&args));
        assert!(e.len() < 200 && !e.contains("inf"), "{e}");
    }
    // a huge acceleration at ordinary via points is fine: the blends are as short as f64
    // allows, and the motion still starts and ends at rest
    let (r, _) = ok_stderr(&via("0,1,2.5,4", "1e308"));
    assert_eq!(r[0][2], 0.0);
    assert_eq!(r.last().unwrap()[..3], [4.0, 50.0, 0.0]);
}

/// The summary's peak velocity is the largest |qd| of the motion (it said 1 while the
/// motion starts at 2 and brakes).
#[test]
fn min_time_reports_the_true_peak() {
    let (r, e) = ok_stderr(&[
        "traj",
        "min-time",
        "--v0",
        "2",
        "--vmax",
        "1",
        "--amax",
        "2",
        "--q0",
        "0",
        "--qf",
        "1",
        "--samples",
        "5",
    ]);
    let peak = r.iter().map(|row| row[2].abs()).fold(0.0, f64::max);
    assert_eq!(peak, 2.0);
    assert!(e.contains("peak velocity 2;"), "{e}");
}

/// Flags a via method does not use are refused, naming the flag and the method (--a0 was
/// silently ignored by cubic-spline, cubic and lspb, --v0 by a natural spline).
#[test]
fn via_refuses_flags_it_does_not_use() {
    let base = ["traj", "via", "--q", "0,30,10,50", "--t", "0,1,2.5,4"];
    let with = |extra: &[&'static str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        a
    };
    for method in ["cubic-spline", "cubic", "lspb"] {
        for flag in ["--a0", "--af"] {
            fails(
                &with(&["--method", method, "--amax", "400", flag, "2"]),
                2,
                &format!("{flag} only applies to --method poly or quintic, not {method}"),
            );
        }
    }
    for flag in ["--v0", "--vf"] {
        fails(
            &with(&["--method", "cubic-spline", "--natural", flag, "3"]),
            2,
            &format!("{flag} does not apply to --method cubic-spline with --natural"),
        );
    }
    fails(
        &with(&["--method", "poly", "--vv", "1,2"]),
        2,
        "--vv only applies to --method cubic or quintic, not poly",
    );
    // where they apply they are honoured
    for method in ["poly", "quintic"] {
        let (r, _) = ok_stderr(&with(&["--method", method, "--a0", "2", "--samples", "2"]));
        assert!((r[0][3] - 2.0).abs() < 1e-9, "{method}: {r:?}");
    }
    let (r, _) = ok_stderr(&with(&[
        "--method",
        "cubic-spline",
        "--v0",
        "3",
        "--samples",
        "2",
    ]));
    assert_eq!(r[0][2], 3.0);
    ok_stderr(&with(&["--method", "lspb", "--amax", "400", "--v0", "0"]));
}

/// A cruise speed outside its range for the duration is the same kind of infeasible request
/// as an acceleration too low for it: both exit 1; malformed values exit 2.
#[test]
fn lspb_infeasible_timing_exits_1() {
    let lspb = |flag: &'static str, v: &'static str| {
        vec![
            "traj", "lspb", "--q0", "0", "--qf", "40", "--tf", "1", flag, v,
        ]
    };
    fails(
        &lspb("--v", "40"),
        1,
        "--v 40 is outside the allowed range (40, 80] for a move of 40 in 1 s",
    );
    fails(
        &lspb("--amax", "159.99"),
        1,
        "--amax 159.99 is too low for a move of 40 in 1 s, at least 160 is needed",
    );
    fails(&lspb("--v", "-60"), 2, "--v -60 must be positive");
    fails(&lspb("--v", "nan"), 2, "--v value nan is not finite");
    fails(&lspb("--amax", "0"), 2, "--amax 0 must be positive");
}

/// `--samples` must be at least 2, since the rows include both t0 and tf (1 printed only the
/// t0 row).
#[test]
fn samples_at_least_two() {
    for args in [
        vec!["traj", "cubic", "--q0", "0", "--qf", "1", "--tf", "1"],
        vec!["traj", "min-time", "--q0", "0", "--qf", "1", "--amax", "1"],
        vec![
            "traj", "via", "--q", "0,1", "--t", "0,1", "--method", "cubic",
        ],
    ] {
        for n in ["0", "1"] {
            let mut a = args.clone();
            a.extend(["--samples", n]);
            fails(
                &a,
                2,
                &format!(
                    "--samples {n} must be at least 2: the rows are evenly spaced from t0 to tf, both included"
                ),
            );
        }
        let mut a = args.clone();
        a.extend(["--samples", "2"]);
        let (r, _) = ok_stderr(&a);
        // t0 and tf, at q0 and qf
        assert_eq!((r.len(), r[0][0], r[0][1], r[1][1]), (2, 0.0, 0.0, 1.0));
    }
}

/// The last row is exactly (tf, qf) for every law (LSPB ended at 5.999999999999999; a cubic
/// from 0.1 to 0.7 at 0.6999999999999997).
#[test]
fn last_row_is_exactly_the_end() {
    let (r, _) = ok_stderr(&[
        "traj", "lspb", "--q0", "0", "--qf", "1", "--t0", "5", "--tf", "6", "--v", "1.5", "--dt",
        "0.1",
    ]);
    assert_eq!(r.last().unwrap()[..3], [6.0, 1.0, 0.0]);
    let cases: Vec<Vec<&str>> = vec![
        vec![
            "lspb", "--q0", "0.1", "--qf", "0.7", "--t0", "0.1", "--tf", "0.3", "--v", "4",
        ],
        vec![
            "lspb", "--q0", "0.1", "--qf", "0.7", "--t0", "0.1", "--tf", "0.3", "--amax", "100",
        ],
        vec![
            "cubic", "--q0", "0.1", "--qf", "0.7", "--t0", "0.1", "--tf", "0.3",
        ],
        vec![
            "quintic", "--q0", "0.1", "--qf", "0.7", "--t0", "0.1", "--tf", "0.3",
        ],
    ];
    let via = |m: &'static str| {
        vec![
            "via",
            "--q",
            "0.1,0.3,0.7",
            "--t",
            "0.1,0.2,0.3",
            "--method",
            m,
        ]
    };
    let mut all = cases;
    for m in ["poly", "cubic-spline", "cubic", "quintic"] {
        all.push(via(m));
    }
    let mut l = via("lspb");
    l.extend(["--amax", "300"]);
    all.push(l);
    for c in all {
        for rows_flag in [["--dt", "0.03"], ["--samples", "7"]] {
            let mut a = vec!["traj"];
            a.extend(&c);
            a.extend(rows_flag);
            let (r, _) = ok_stderr(&a);
            assert_eq!(r.last().unwrap()[..3], [0.3, 0.7, 0.0], "{a:?}");
        }
    }
    let (r, _) = ok_stderr(&[
        "traj", "min-time", "--q0", "0.1,0.2", "--qf", "0.7,-0.1", "--amax", "3", "--t0", "5",
        "--dt", "0.1",
    ]);
    let last = r.last().unwrap();
    assert_eq!((last[1], last[2], last[4], last[5]), (0.7, 0.0, -0.1, 0.0));
}

/// A recorded path whose squared distances overflow is timed, ending at its last waypoint
/// (it "took 0 s" and jumped there at t = 0); one whose length itself overflows, or whose
/// ramps are lost in the rounding of its times, is refused.
#[test]
fn path_with_extreme_waypoints() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let f = dir.path().join(name);
        std::fs::write(&f, text).unwrap();
        f.display().to_string()
    };
    let long = file("long.csv", "0\n1e200\n");
    let (r, e) = ok_stderr(&[
        "traj",
        "path",
        "--waypoints",
        &long,
        "--vmax",
        "1e190",
        "--amax",
        "1e185",
        "--samples",
        "3",
    ]);
    assert_eq!(r[0][..3], [0.0, 0.0, 0.0]);
    assert_eq!(r[2][1..3], [1e200, 0.0]);
    assert!(e.contains("length 1e200, duration 10000099999.99"), "{e}");
    let huge = file("huge.csv", "0\n1e308\n-1e308\n");
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            &huge,
            "--vmax",
            "1",
            "--amax",
            "1",
        ],
        2,
        "huge.csv: the path is too long to time: its length passes the largest number (about 1.8e308) at waypoint 3 (line 3)",
    );
    // its last ramp of 1 s is below the time resolution at 1e308 s: at rest there, within
    // the limits (the velocity drops by 1 in one step of the time, 2e292 s)
    let lost = file("lost.csv", "0,0\n1e308,1\n");
    let (r, _) = ok_stderr(&[
        "traj",
        "path",
        "--waypoints",
        &lost,
        "--vmax",
        "1",
        "--amax",
        "1",
        "--samples",
        "5",
    ]);
    assert_eq!(r.len(), 5);
    assert!(r.windows(2).all(|w| w[0][0] < w[1][0]), "{r:?}");
    assert_eq!(r[4][1..], [1e308, 0.0, 0.0, 1.0, 0.0, 0.0]);
}

/// From the eleventh-session black-box review of `traj` and `ik`.
#[test]
fn review_eleven_traj_inputs() {
    // time synchronisation past a gap of durations joint 2 cannot make (2 + sqrt 3.6 s)
    let (r, err) = ok_stderr(&[
        "traj", "min-time", "--q0", "0,0", "--qf", "1,0.1", "--amax", "1", "--v0", "0,1", "--vf",
        "0,1", "--sync", "time",
    ]);
    assert!(err.contains("duration 3.897366596"), "{err}");
    let last = r.last().unwrap();
    assert!((last[0] - (2.0 + 3.6f64.sqrt())).abs() < 1e-9);
    assert!(
        (last[4] - 0.1).abs() < 1e-9 && (last[5] - 1.0).abs() < 1e-9,
        "{last:?}"
    );
    // --sync none: the joint that arrives last may end moving, an earlier one may not
    let (_, err) = ok_stderr(&[
        "traj", "min-time", "--q0", "0,0", "--qf", "10,0.1", "--amax", "1", "--vf", "1,0",
        "--sync", "none",
    ]);
    assert!(err.contains("no synchronisation"), "{err}");
    fails(
        &[
            "traj", "min-time", "--q0", "0,0", "--qf", "10,0.1", "--amax", "1", "--vf", "0,1",
            "--sync", "none",
        ],
        2,
        "--vf 1 for joint 2: with --sync none a joint that arrives before the others",
    );
    // one via point is held at rest
    fails(
        &[
            "traj", "via", "--q", "5", "--t", "0", "--method", "cubic", "--v0", "1",
        ],
        2,
        "--v0 1: a single via point is a configuration held at rest",
    );
    fails(
        &[
            "traj", "via", "--q", "5", "--t", "0", "--method", "quintic", "--af", "2",
        ],
        2,
        "--af 2: a single via point",
    );
    // a move too large for a float is bad input, named
    fails(
        &[
            "traj", "lspb", "--q0", "-1e308", "--qf", "1e308", "--tf", "1", "--v", "1e308",
        ],
        2,
        "the move from --q0 -1e308 to --qf 1e308 is too large for a float",
    );
    fails(
        &["traj", "cubic", "--q0", "0", "--qf", "1e308", "--tf", "1"],
        2,
        "too large for the times between them",
    );
    // rows closer in time than the resolution of times that far from 0
    fails(
        &[
            "traj",
            "cubic",
            "--q0",
            "0",
            "--qf",
            "1",
            "--t0",
            "1e16",
            "--tf",
            "1.0000000000000002e16",
            "--samples",
            "3",
        ],
        2,
        "the rows would repeat the time 1e16",
    );
    let (r, _) = ok_stderr(&[
        "traj",
        "cubic",
        "--q0",
        "0",
        "--qf",
        "1",
        "--t0",
        "1.7e9",
        "--tf",
        "1.700000001e9",
        "--dt",
        "0.001",
    ]);
    assert_eq!(r.len(), 1001);
    // a header names the columns the rows must have
    let dir = tempfile::tempdir().unwrap();
    let wp = dir.path().join("wp.csv");
    std::fs::write(&wp, "q1,q2,q3\n0,0\n1,1\n").unwrap();
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            wp.to_str().unwrap(),
            "--vmax",
            "1",
            "--amax",
            "1",
        ],
        2,
        "line 2 has 2 columns but its header (line 1) names 3",
    );
    // an output whose folder is a file, a picture without an extension
    let file = dir.path().join("keep.csv");
    std::fs::write(&file, "x").unwrap();
    let inside = file.join("x.csv");
    fails(
        &[
            "traj",
            "cubic",
            "--q0",
            "0",
            "--qf",
            "1",
            "--tf",
            "1",
            "-o",
            inside.to_str().unwrap(),
        ],
        2,
        "is not a folder",
    );
    let plot = dir.path().join("plot");
    fails(
        &[
            "traj",
            "cubic",
            "--q0",
            "0",
            "--qf",
            "1",
            "--tf",
            "1",
            "--plot",
            plot.to_str().unwrap(),
        ],
        2,
        &format!(
            "--plot {}: a picture's file name must end in `.svg` or `.png`, and this one has no extension",
            plot.display()
        ),
    );
    // (a device takes SVG)
    let o = prm(&[
        "traj",
        "cubic",
        "--q0",
        "0",
        "--qf",
        "1",
        "--tf",
        "1",
        "--plot",
        "/dev/null",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn poses_take_the_free_elbow() {
    // (1.6, -0.4) on arm2: the elbow nearest the start lies in the wall, the other is free
    let dir = tempfile::tempdir().unwrap();
    let poses = dir.path().join("p.csv");
    std::fs::write(&poses, "x,y\n1.6,-0.4\n1.7,-0.3\n").unwrap();
    let (r, err) = ok_stderr(&[
        "traj",
        "path",
        "--scene",
        "scenes/arm2.toml",
        "--poses",
        poses.to_str().unwrap(),
        "--vmax",
        "1",
        "--amax",
        "1",
        "--check",
    ]);
    assert!(err.contains("collision-free"), "{err}");
    // the elbow bends clockwise (q2 < 0), and the first row reaches the first pose
    let first = &r[0];
    assert!(first[4] < 0.0, "{first:?}");
    let tip = crate::ik::fk([0.0, 0.0], &[1.0, 1.0], &[first[1], first[4]]);
    assert!(
        (tip[0] - 1.6).abs() < 1e-9 && (tip[1] + 0.4).abs() < 1e-9,
        "{tip:?}"
    );
}

#[test]
fn json_on_stdout_keeps_the_summary_and_its_warnings() {
    // the summary is not printed with JSON on stdout: its warnings and figures must be in
    // the object
    let v = run_json(&[
        "traj",
        "min-time",
        "--q0",
        "0",
        "--qf",
        "1",
        "--amax",
        "1",
        "--v0",
        "5",
        "--vmax",
        "1",
        "--samples",
        "2",
        "--format",
        "json",
    ]);
    let summary = v["summary"].as_str().unwrap();
    assert!(summary.contains("--v0 5 exceeds --vmax 1"), "{summary}");
    assert!(summary.contains("switch times 6, 16.5 s"), "{summary}");
    let v = run_json(&[
        "traj",
        "lspb",
        "--q0",
        "0",
        "--qf",
        "40",
        "--tf",
        "1",
        "--v",
        "60",
        "--samples",
        "2",
        "--format",
        "json",
    ]);
    let summary = v["summary"].as_str().unwrap();
    assert!(summary.contains("blend time"), "{summary}");
}

#[test]
fn rows_too_close_for_the_start_time_name_no_missing_flag() {
    // `traj via` has no --t0: its times are the --t list
    let o = prm(&[
        "traj",
        "via",
        "--q",
        "0,1",
        "--t",
        "1e15,1000000000000001",
        "--method",
        "cubic",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("start it nearer 0") && !e.contains("--t0"),
        "{e}"
    );
}

#[test]
fn a_quoted_decimal_comma_is_one_cell_that_is_not_a_number() {
    let dir = tempfile::tempdir().unwrap();
    let w = dir.path().join("w.csv");
    std::fs::write(&w, "x,y\n0,0\n\"1,5\",2\n").unwrap();
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            w.to_str().unwrap(),
            "--vmax",
            "1",
            "--amax",
            "1",
        ],
        2,
        "line 3, column 1: '1,5' is not a number",
    );
}

#[test]
fn a_motion_of_zero_duration_is_one_row() {
    // as the --samples help says: no move is one row, whatever --samples asks
    let o = prm(&[
        "traj",
        "min-time",
        "--q0",
        "0",
        "--qf",
        "0",
        "--vmax",
        "1",
        "--amax",
        "1",
        "--samples",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(rows(&stdout(&o)), vec![vec![0.0, 0.0, 0.0, 0.0]]);
    assert!(stderr(&o).contains("duration 0 s"), "{}", stderr(&o));
}

/// One `--amax` for several joints of `--method lspb`: the refusal gives the least that is
/// enough for every joint, so one retry succeeds (it said joint 1 needs 71.1..., and the
/// retry with that said joint 2 needs 133.3...).
#[test]
fn via_lspb_shared_amax_reports_the_largest_minimum() {
    let via = |amax: &str| {
        prm(&[
            "traj",
            "via",
            "--q",
            "0,30,10,50;0,50,-50,0",
            "--t",
            "0,1,2.5,4",
            "--method",
            "lspb",
            "--amax",
            amax,
            "--samples",
            "3",
        ])
    };
    let o = via("50");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("--amax 50 is too low for these via points, at least 133.3")
            && e.contains("joint 1 needs 71.1")
            && e.contains("joint 2 needs 133.3"),
        "{e}"
    );
    let least = e
        .split("at least ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .unwrap();
    assert!(least.parse::<f64>().unwrap() > 133.0, "{least}");
    let o = via(least);
    assert_eq!(o.status.code(), Some(0), "{least}: {}", stderr(&o));
    // only one joint too slow: its own minimum, named by joint, as before
    let o = via("100");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("joint 2: --amax 100 is too low for these via points, at least 133.3"),
        "{e}"
    );
    // one limit per joint: each too-slow joint with its own
    let o = prm(&[
        "traj",
        "via",
        "--q",
        "0,30,10,50;0,50,-50,0",
        "--t",
        "0,1,2.5,4",
        "--method",
        "lspb",
        "--amax",
        "50,60",
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("joint 1: --amax 50 is too low for these via points, at least 71.1")
            && e.contains("; joint 2: --amax 60 is too low for these via points, at least 133.3"),
        "{e}"
    );
}

#[test]
fn a_thin_obstacle_a_refused_segment_crosses_is_named() {
    // a wall 1e-4 thick across the tip's sweep: the certified check refuses the segment, and
    // sampling at a quarter of the resolution (0.5) passed over the wall without naming it
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("thin.toml");
    std::fs::write(
        &scene,
        "[robot]\nkind = \"planar-arm\"\nlinks = [1.0, 1.0]\nlink_radius = 0.0\n\
         bounds = [[-0.2, 1.8], [-0.3, 0.3]]\n[[obstacles]]\nshape = \"polygon\"\n\
         points = [[0.348353355, 0.358678045], [1.532754761, 1.578183400], [1.532683025, 1.578253071], [0.348281619, 0.358747716]]\n\
         [planner]\nresolution = 0.5\n",
    )
    .unwrap();
    let w = dir.path().join("w.csv");
    std::fs::write(&w, "q1,q2\n0,0\n1.6,0\n").unwrap();
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            w.to_str().unwrap(),
            "--scene",
            scene.to_str().unwrap(),
            "--check",
            "--vmax",
            "1",
            "--amax",
            "1",
        ],
        1,
        "segment 1 (waypoint 1 to waypoint 2) collides with obstacle 1 (polygon)",
    );
}

/// Every text input (waypoints, poses, queries, a path to draw) is refused as the scene
/// loader refuses a scene: a folder is "a folder", a binary file "not UTF-8 text" with where
/// (not "Is a directory (os error 21)" or "stream did not contain valid UTF-8").
#[test]
fn text_inputs_share_the_scene_loaders_checks() {
    let dir = tempfile::tempdir().unwrap();
    let bin = dir.path().join("arm.roadmap");
    let b = bin.to_str().unwrap();
    let made = prm(&["build", "scenes/arm2.toml", "--samples", "50", "-o", b]);
    assert_eq!(made.status.code(), Some(0), "{}", stderr(&made));
    let not_text = "it is not UTF-8 text (line 1, column 1 holds a byte that is not)";
    let svg = dir.path().join("x.svg");
    let svg = svg.to_str().unwrap();
    for (args, says) in [
        (
            vec![
                "traj",
                "path",
                "--waypoints",
                b,
                "--vmax",
                "1",
                "--amax",
                "1",
            ],
            format!("prm: cannot read {b}: {not_text}"),
        ),
        (
            vec![
                "traj",
                "path",
                "--waypoints",
                "scenes/",
                "--vmax",
                "1",
                "--amax",
                "1",
            ],
            "prm: cannot read scenes/: it is a folder, not a waypoints file".to_string(),
        ),
        (
            vec![
                "traj",
                "path",
                "--scene",
                "scenes/arm2.toml",
                "--poses",
                b,
                "--vmax",
                "1",
                "--amax",
                "1",
            ],
            format!("prm: cannot read {b}: {not_text}"),
        ),
        (
            vec!["query", b, "--queries", b],
            format!("prm: cannot read the queries file {b}: {not_text}"),
        ),
        (
            vec!["query", b, "--queries", "scenes"],
            "prm: cannot read the queries file scenes: it is a folder, not a queries file"
                .to_string(),
        ),
        (
            vec!["render", "scenes/arm2.toml", "--path", b, "-o", svg],
            format!("prm: cannot read {b}: {not_text}"),
        ),
        (
            vec!["render", "scenes/arm2.toml", "--path", "scenes", "-o", svg],
            "prm: cannot read scenes: it is a folder, not a path file (JSON)".to_string(),
        ),
        (
            vec!["plan", "scenes/"],
            "prm: cannot read scenes/: it is a folder, not a scene file".to_string(),
        ),
    ] {
        let o = prm(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), format!("{says}\n"), "{args:?}");
    }
}

/// An empty joint of `--q` (`0,30;`) is named with where it is, and an empty value of a list
/// (`0,`) as such, not as "needs at least one number" or "'' is not a number".
#[test]
fn empty_joints_and_values_are_named() {
    fails(
        &[
            "traj", "via", "--q", "0,30;", "--t", "0,1", "--method", "cubic",
        ],
        2,
        "prm: --q has no numbers for joint 2 (after the last ';'): every joint needs its comma list",
    );
    fails(
        &[
            "traj", "via", "--q", "0,30;0,x", "--t", "0,1", "--method", "cubic",
        ],
        2,
        "prm: --q joint 2: 'x' is not a number",
    );
    fails(
        &["traj", "cubic", "--q0", "0,1,", "--qf", "1", "--tf", "1"],
        2,
        "prm: --q0 has an empty value after its 2nd number",
    );
}

/// A duration whose cube (fifth power for a quintic) overflows is said to be too long, with
/// the longest one that works, not as a motion that "would end at q = 0e0, qd = 0e0".
#[test]
fn a_duration_too_long_for_a_polynomial_is_said_so() {
    for (args, says) in [
        (
            &["traj", "cubic", "--q0", "0", "--qf", "1", "--tf", "1e300"][..],
            "prm: the duration 1e300 s is too long to compute this polynomial: its cube, which the coefficients divide by, overflows above 5.643803094122361e102 s\n",
        ),
        (
            &[
                "traj", "quintic", "--q0", "0,1", "--qf", "1,2", "--tf", "1e62",
            ][..],
            "prm: the duration 1e62 s is too long to compute this polynomial: its fifth power, which the coefficients divide by, overflows above 4.476546622757235e61 s\n",
        ),
        (
            &[
                "traj",
                "via",
                "--q",
                "0,1,2",
                "--t",
                "0,1,1e300",
                "--method",
                "cubic-spline",
            ][..],
            "prm: the duration 1e300 s is too long to compute this polynomial: its cube, which the coefficients divide by, overflows above 5.643803094122361e102 s\n",
        ),
    ] {
        let o = prm(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert_eq!(stderr(&o), says, "{args:?}");
    }
    // the longest duration works
    let o = prm(&[
        "traj",
        "cubic",
        "--q0",
        "0",
        "--qf",
        "1",
        "--tf",
        "5.643803094122361e102",
        "--samples",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// `prm traj lspb` without `--v` or `--amax` names both, not only `--v`.
#[test]
fn lspb_needs_v_or_amax() {
    fails(
        &["traj", "lspb", "--q0", "0", "--qf", "1", "--tf", "1"],
        2,
        "prm: prm traj lspb needs --v (a cruise speed) or --amax (a blend acceleration)\n",
    );
    fails(
        &[
            "traj", "lspb", "--q0", "0", "--qf", "1", "--tf", "1", "--v", "1.5", "--amax", "8",
        ],
        2,
        "cannot be used with",
    );
}

/// `--waypoints` takes prm's own answers too: the JSON of `prm plan --json` or `prm query
/// --json`, whose "path" is timed (a batch's lines, or an answer of no path, are refused).
#[test]
fn path_times_a_plan_json_answer() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("plan.json");
    let o = prm(&["plan", "scenes/narrow-passage.toml", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(&plan, &o.stdout).unwrap();
    let answer: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let path = answer["path"].as_array().unwrap();
    let p = plan.to_str().unwrap();
    let o = prm(&[
        "traj",
        "path",
        "--waypoints",
        p,
        "--vmax",
        "1",
        "--amax",
        "2",
        "--scene",
        "scenes/narrow-passage.toml",
        "--check",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let timed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let summary = timed["summary"].as_str().unwrap();
    assert!(
        summary.contains(&format!("path: {} waypoints, 2 joints", path.len())),
        "{summary}"
    );
    assert!(summary.contains("are collision-free"), "{summary}");
    // the waypoints are reached as planned
    let reached = timed["waypoints"].as_array().unwrap();
    assert_eq!(reached.len(), path.len());
    for (r, q) in reached.iter().zip(path) {
        for (a, b) in r["q"].as_array().unwrap().iter().zip(q.as_array().unwrap()) {
            assert!((a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-9);
        }
    }
    // a robot of another dimension is refused naming the coordinates
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            p,
            "--vmax",
            "1",
            "--amax",
            "2",
            "--scene",
            "scenes/window3d.toml",
        ],
        2,
        "plan.json has waypoints of 2 coordinates but the robot of scenes/window3d.toml has 3 degrees of freedom",
    );
    // a query's answer too, but not a batch of them, nor an answer of no path
    let roadmap = dir.path().join("np.roadmap");
    let r = roadmap.to_str().unwrap();
    let o = prm(&[
        "build",
        "scenes/narrow-passage.toml",
        "--samples",
        "300",
        "-o",
        r,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let one = dir.path().join("one.json");
    let o = prm(&["query", r, "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(&one, &o.stdout).unwrap();
    let o = prm(&[
        "traj",
        "path",
        "--waypoints",
        one.to_str().unwrap(),
        "--vmax",
        "1",
        "--amax",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let queries = dir.path().join("q.csv");
    std::fs::write(&queries, "1,1,9,9\n1,1,2,2\n").unwrap();
    let batch = dir.path().join("batch.json");
    let o = prm(&["query", r, "--queries", queries.to_str().unwrap(), "--json"]);
    std::fs::write(&batch, &o.stdout).unwrap();
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            batch.to_str().unwrap(),
            "--vmax",
            "1",
            "--amax",
            "2",
        ],
        2,
        "batch.json holds 2 JSON objects (prm query --queries --json writes one per query), but a path is one",
    );
    let none = dir.path().join("none.json");
    std::fs::write(
        &none,
        r#"{"status":"no_path","path":[],"reason":"start and goal are in different components"}"#,
    )
    .unwrap();
    fails(
        &[
            "traj",
            "path",
            "--waypoints",
            none.to_str().unwrap(),
            "--vmax",
            "1",
            "--amax",
            "2",
        ],
        2,
        "none.json holds no path (no path: start and goal are in different components): there are no waypoints to time",
    );
}

/// A cruise speed at a bound of the LSPB range in decimal is at it although `|qf - q0| / T`
/// rounds (2 x 0.3 / 0.1 = 5.999999999999999): the upper bound is the triangle profile, the
/// lower one is refused (exit 1), and the message says the bounds as typed.
#[test]
fn lspb_speed_at_a_decimal_bound() {
    let o = prm(&[
        "traj", "lspb", "--q0", "0", "--qf", "0.3", "--tf", "0.1", "--v", "6",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("blend time 0.05 s"), "{}", stderr(&o));
    fails(
        &[
            "traj", "lspb", "--q0", "0", "--qf", "0.3", "--tf", "0.1", "--v", "3",
        ],
        1,
        "--v 3 is outside the allowed range (3, 6] for a move of 0.3 in 0.1 s",
    );
}

/// Row counts name the commands' own limit, and a huge one is refused before anything is
/// planned or allocated (`plan --traj-samples 99999999999` aborted on allocation).
#[test]
fn row_counts_say_the_row_limit() {
    fails(
        &[
            "traj",
            "cubic",
            "--q0",
            "0",
            "--qf",
            "1",
            "--tf",
            "1",
            "--samples",
            "99999999999999999999999",
        ],
        2,
        "--samples is 99999999999999999999999, but it must be at most 10000000",
    );
    let out = prm(&[
        "plan",
        "scenes/narrow-passage.toml",
        "--trajectory",
        "never-written.csv",
        "--traj-samples",
        "99999999999",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out)
            .starts_with("prm: --traj-samples is 99999999999, but it must be at most 10000000"),
        "{}",
        stderr(&out)
    );
    assert!(!std::path::Path::new("never-written.csv").exists());
}

/// A 3-link arm checked by samples at a coarse resolution (0.5) sweeps through a pebble of
/// radius 0.004 that its samples miss: the path's own check lets it through, but the timed
/// motion is certified whatever the edge check, and refused, naming the contact (a review's
/// case).
#[test]
fn a_sampled_arm_motion_is_certified_all_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    let text = "[robot]\nkind = \"planar-arm\"\nlinks = [1.0, 1.0, 1.0]\nlink_radius = 0.01\nbounds = [[-3.14159, 3.14159], [-3.14159, 3.14159], [-3.14159, 3.14159]]\n[[obstacles]]\nshape = \"circle\"\ncenter = [0.0, 2.5]\nradius = 0.004\n[planner]\nresolution = 0.5\nedge_check = \"EDGE\"\n";
    let waypoints = dir.path().join("w.csv");
    std::fs::write(&waypoints, "q1,q2,q3\n0,0,0\n1.5,0.001,0\n3,0,0\n").unwrap();
    let out = dir.path().join("t.csv");
    let run = |edge: &str, blend: &str| {
        std::fs::write(&scene, text.replace("EDGE", edge)).unwrap();
        prm(&[
            "traj",
            "path",
            "--waypoints",
            waypoints.to_str().unwrap(),
            "--vmax",
            "1",
            "--amax",
            "2",
            "--blend",
            blend,
            "--scene",
            scene.to_str().unwrap(),
            "--check",
            "-o",
            out.to_str().unwrap(),
        ])
    };
    // certified edges: the path itself is refused
    let o = run("certified", "0.3");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("segment 2 (waypoint 2 to waypoint 3) collides"),
        "{}",
        stderr(&o)
    );
    // sampled edges: the path passes its sampled check, the motion does not
    let o = run("sampled", "0.3");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("the timed motion collides with obstacle 1 (circle) at t = "),
        "{e}"
    );
    assert!(!out.exists(), "nothing written");
}
