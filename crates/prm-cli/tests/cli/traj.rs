//! Tests of `prm traj`: stdout format, exit codes and error sentences.

use crate::common::{prm, stderr, stdout};

fn rows(out: &str) -> Vec<Vec<f64>> {
    out.lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect()
}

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
    fails(
        &[
            "traj", "lspb", "--q0", "0", "--qf", "40", "--tf", "1", "--v", "90",
        ],
        2,
        "--v 90 is outside the allowed range (40, 80]",
    );
    fails(
        &[
            "traj", "lspb", "--q0", "40", "--qf", "0", "--tf", "1", "--v", "30",
        ],
        2,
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
        "--vf 2 exceeds --vmax 1",
    );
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
        2,
        "--amax 10 is too low",
    );
    let q: Vec<String> = (0..12).map(|i| i.to_string()).collect();
    let (q, t) = (q.join(","), q.join(","));
    fails(
        &["traj", "via", "--q", &q, "--t", &t, "--method", "poly"],
        2,
        "ill-conditioned",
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
        "--qf has 1 values but --q0 has 2",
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
        "--blend -1 must not be negative",
    );
}
