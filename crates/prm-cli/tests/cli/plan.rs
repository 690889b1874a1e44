//! Tests of `prm plan` on the shipped scenes.

use crate::common::{prm, stderr, stdout};
use serde_json::Value;

fn plan_json(args: &[&str]) -> (Value, i32) {
    let mut all = vec!["plan"];
    all.extend_from_slice(args);
    all.push("--json");
    let out = prm(&all);
    let text = stdout(&out);
    let v: Value = serde_json::from_str(text.trim())
        .unwrap_or_else(|e| panic!("stdout is one JSON object ({e}): {text}\n{}", stderr(&out)));
    (v, out.status.code().unwrap_or(-1))
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn path_of(v: &Value) -> Vec<Vec<f64>> {
    v["path"]
        .as_array()
        .expect("path is an array")
        .iter()
        .map(|q| {
            q.as_array()
                .expect("a waypoint is an array")
                .iter()
                .map(|x| x.as_f64().expect("a coordinate is a number"))
                .collect()
        })
        .collect()
}

#[test]
fn every_shipped_scene_is_solved_with_defaults() {
    for scene in ["narrow-passage", "maze", "window3d", "arm7"] {
        let file = format!("scenes/{scene}.toml");
        let (v, code) = plan_json(&[&file]);
        assert_eq!(code, 0, "{scene}: {v}");
        assert_eq!(v["status"], "found", "{scene}");
        let path = path_of(&v);
        assert!(path.len() >= 2, "{scene}");
        let length: f64 = path.windows(2).map(|w| dist(&w[0], &w[1])).sum();
        let reported = v["path_length"].as_f64().unwrap();
        assert!((length - reported).abs() < 1e-9 * (1.0 + length), "{scene}");
        assert!(
            reported <= v["raw_path_length"].as_f64().unwrap() + 1e-9,
            "{scene}"
        );
        for key in ["nodes", "edges", "components"] {
            assert!(v["roadmap"][key].as_u64().is_some(), "{scene}: {key}");
        }
        for key in ["build", "query", "smooth"] {
            assert!(v["timings_ms"][key].as_f64().is_some(), "{scene}: {key}");
        }
    }
}

#[test]
fn json_path_joins_the_scene_query() {
    let (v, code) = plan_json(&["scenes/narrow-passage.toml", "--seed", "3"]);
    assert_eq!(code, 0);
    let path = path_of(&v);
    assert_eq!(path.first().unwrap(), &vec![1.0, 1.0]);
    assert_eq!(path.last().unwrap(), &vec![9.0, 9.0]);
    assert_eq!(v["seed"], 3);
}

#[test]
fn same_seed_same_answer() {
    let strip = |mut v: Value| {
        v.as_object_mut().unwrap().remove("timings_ms");
        v
    };
    let (a, _) = plan_json(&["scenes/maze.toml", "--seed", "7"]);
    let (b, _) = plan_json(&["scenes/maze.toml", "--seed", "7", "--threads", "1"]);
    assert_eq!(strip(a), strip(b));
}

#[test]
fn arm_edges_can_be_sampled_or_certified() {
    for mode in ["sampled", "certified"] {
        let (v, code) = plan_json(&["scenes/arm7.toml", "--edge-check", mode]);
        assert_eq!(code, 0, "{mode}: {v}");
        assert_eq!(v["status"], "found", "{mode}");
    }
}

#[test]
fn no_smooth_returns_the_raw_path() {
    let (v, code) = plan_json(&["scenes/narrow-passage.toml", "--no-smooth"]);
    assert_eq!(code, 0);
    assert_eq!(v["path_length"], v["raw_path_length"]);
    assert!(v["smoothing_stopped"].is_null(), "{v}");
}

#[test]
fn a_timeout_bounds_the_query_of_a_fine_resolution_too() {
    // each arm motion at this resolution is about a million configurations: the query's
    // joins used to run on for seconds after the deadline; the answer now names the time
    let (v, code) = plan_json(&[
        "scenes/arm7.toml",
        "--edge-check",
        "sampled",
        "--resolution",
        "2e-6",
        "--timeout",
        "0.2",
    ]);
    assert_eq!(code, 1, "{v}");
    assert_eq!(v["status"], "no_path");
    assert_eq!(v["stopped"], "the time limit was reached", "{v}");
    let reason = v["reason"].as_str().unwrap();
    assert!(reason.contains("the time limit was reached"), "{reason}");
}

#[test]
fn human_summary_names_the_parts() {
    let out = prm(&["plan", "scenes/narrow-passage.toml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    for word in ["scene", "roadmap", "path", "time"] {
        assert!(text.contains(word), "{text}");
    }
}

#[test]
fn no_path_exits_1_with_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("closed.toml");
    std::fs::write(&scene, crate::common::closed_scene(200, 2000)).unwrap();
    let out = prm(&["plan", scene.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let v: Value = serde_json::from_str(stdout(&out).trim()).unwrap();
    assert_eq!(v["status"], "no_path");
    assert_eq!(v["path"].as_array().unwrap().len(), 0);
    // with --json the reason is the JSON's, and stderr says nothing more
    let reason = v["reason"].as_str().unwrap();
    assert!(reason.contains("different components"), "{reason}");
    assert_eq!(stderr(&out), "", "JSON only");
    // without it, once: on stderr, the summary's path line saying none
    let out = prm(&["plan", scene.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(stderr(&out), format!("prm: no path: {reason}\n"));
    let text = stdout(&out);
    assert!(text.contains("\npath       none\n"), "{text}");
    assert!(!text.contains(reason), "the reason once: {text}");
}

/// A resolution, time limit or blend tolerance that is not a number is refused naming the
/// flag, not with clap's "invalid float literal"; a number out of range keeps the command's
/// own sentence.
#[test]
fn number_flags_name_themselves() {
    for (flag, value) in [
        ("--timeout", "ten"),
        ("--resolution", "1e"),
        ("--blend", "0,1"),
    ] {
        let out = prm(&["plan", "scenes/narrow-passage.toml", flag, value]);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let e = stderr(&out);
        assert!(
            e.starts_with(&format!(
                "prm: {flag} is '{value}', but it must be a number (such as 2.5 or 1e-3)"
            )),
            "{flag} {value}: {e}"
        );
        assert!(!e.contains("invalid float literal"), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    let out = prm(&["plan", "scenes/narrow-passage.toml", "--resolution", "-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--resolution"), "{}", stderr(&out));
}

/// A count or a seed that is not a whole number in its range (negative, a fraction, a word)
/// is refused naming the flag and the range, not with clap's "invalid digit found in string".
#[test]
fn whole_number_flags_say_their_range() {
    for (flag, value, says) in [
        (
            "--samples",
            "-1",
            "--samples is -1, but it must be a whole number of at least 1",
        ),
        (
            "--k",
            "-3",
            "--k is -3, but it must be a whole number of at least 1",
        ),
        (
            "--seed",
            "-1",
            "--seed is -1, but it must be a whole number from 0 to 18446744073709551615",
        ),
        (
            "--max-samples",
            "1.5",
            "--max-samples is 1.5, but it must be a whole number of at least 1",
        ),
        (
            "--threads",
            "many",
            "--threads is 'many', but it must be a whole number of at least 1",
        ),
    ] {
        let out = prm(&["plan", "scenes/narrow-passage.toml", flag, value]);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let e = stderr(&out);
        assert!(
            e.starts_with(&format!("prm: {says}")),
            "{flag} {value}: {e}"
        );
        assert!(!e.contains("invalid digit"), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    // 0, a whole number below the range, keeps the command's own sentence
    let out = prm(&["plan", "scenes/narrow-passage.toml", "--k", "0"]);
    assert_eq!(stderr(&out), "prm: --k is 0, but it must be at least 1\n");
    // and the other commands' counts and seeds too
    for (args, says) in [
        (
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
                "-5",
            ][..],
            "--samples is -5, but it must be a whole number of at least 2",
        ),
        (
            &["ik", "scenes/arm2.toml", "--pose", "1,1", "--seed", "-1"][..],
            "--seed is -1, but it must be a whole number from 0",
        ),
        (
            &[
                "plan",
                "scenes/narrow-passage.toml",
                "--trajectory",
                "t.csv",
                "--traj-samples",
                "-1",
            ][..],
            "--traj-samples is -1, but it must be a whole number of at least 2",
        ),
    ] {
        let out = prm(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(says), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn bad_input_exits_2_with_one_sentence() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["plan", "scenes/does-not-exist.toml"],
            "does-not-exist.toml",
        ),
        (&["plan", "scenes/narrow-passage.toml", "--k", "0"], "--k"),
        (
            &["plan", "scenes/narrow-passage.toml", "--samples", "0"],
            "--samples",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--samples", "abc"],
            "abc",
        ),
        (
            &[
                "plan",
                "scenes/narrow-passage.toml",
                "--metric",
                "manhattan",
            ],
            "manhattan",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--sampler", "sobol"],
            "sobol",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--start", "5,1"],
            "collides",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--goal", "1,2,3"],
            "goal",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--goal", "11,1"],
            "goal",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--goal", "1,x"],
            "'x'",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--timeout", "-1"],
            "--timeout",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--resolution", "0"],
            "resolution",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--threads", "0"],
            "--threads",
        ),
        (
            &["plan", "scenes/narrow-passage.toml", "--vmax", "1"],
            "--trajectory",
        ),
    ];
    for (args, needle) in cases {
        let out = prm(args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(stdout(&out).is_empty(), "{args:?}");
    }
}

#[test]
fn bad_scene_files_exit_2_naming_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "typo.toml",
            "[robot]\nkind = \"point\"\nbounds = [[0.0, 1.0], [0.0, 1.0]]\nradiuss = 0.1\n",
            "radiuss",
        ),
        (
            "syntax.toml",
            "[robot\nkind = \"point\"\n",
            "syntax.toml:1:",
        ),
        (
            "kind.toml",
            "[robot]\nkind = \"hexapod\"\nbounds = [[0.0, 1.0]]\n",
            "hexapod",
        ),
        (
            "bounds.toml",
            "[robot]\nkind = \"point\"\nbounds = [[1.0, 0.0], [0.0, 1.0]]\n",
            "bounds",
        ),
        ("scene.yaml", "robot: {}\n", "yaml"),
    ];
    for (name, text, needle) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let out = prm(&["plan", p.to_str().unwrap()]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
        assert!(err.contains(name), "{name} must be named: {err}");
    }
}

#[test]
fn trajectory_of_the_planned_path_respects_limits() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("traj.csv");
    let out = prm(&[
        "plan",
        "scenes/narrow-passage.toml",
        "--trajectory",
        csv.to_str().unwrap(),
        "--vmax",
        "1.0",
        "--amax",
        "2.0,3.0",
        "--traj-samples",
        "501",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,q1,qd1,qdd1,q2,qd2,qdd2"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 501);
    for r in &rows {
        assert!(
            r[2].abs() <= 1.0 + 1e-9 && r[5].abs() <= 1.0 + 1e-9,
            "{r:?}"
        );
        assert!(
            r[3].abs() <= 2.0 + 1e-9 && r[6].abs() <= 3.0 + 1e-9,
            "{r:?}"
        );
    }
    assert_eq!((rows[0][1], rows[0][4]), (1.0, 1.0));
    let last = rows.last().unwrap();
    assert!((last[1] - 9.0).abs() < 1e-9 && (last[4] - 9.0).abs() < 1e-9);
}

/// `prm plan` of the narrow passage with `flags` exits 2 saying `said`.
fn refused_by_plan(flags: &[&str], said: &str) {
    let out = prm(&[&["plan", "scenes/narrow-passage.toml"], flags].concat());
    assert_eq!(out.status.code(), Some(2), "{flags:?}");
    assert!(stderr(&out).contains(said), "{flags:?}: {}", stderr(&out));
}

/// `--traj-dt` writes a row every step from 0 and the last at the end of the motion (the
/// limits held), and is refused without `--trajectory`, with `--traj-samples`, when not
/// positive and when it would write more than 10^7 rows.
#[test]
fn trajectory_rows_every_time_step() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("traj.csv");
    let out = prm(&[
        "plan",
        "scenes/narrow-passage.toml",
        "--trajectory",
        csv.to_str().unwrap(),
        "--traj-dt",
        "0.125",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_str(stdout(&out).trim()).unwrap();
    let duration = v["trajectory"]["duration_s"].as_f64().unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows = crate::common::csv_rows(&text);
    assert_eq!(rows.len() as u64, v["trajectory"]["rows"].as_u64().unwrap());
    assert_eq!(rows.len(), (duration / 0.125).ceil() as usize + 1);
    for (i, r) in rows[..rows.len() - 1].iter().enumerate() {
        assert_eq!(r[0], 0.125 * i as f64);
        assert!(
            r[2].abs() <= 1.0 + 1e-9 && r[3].abs() <= 2.0 + 1e-9,
            "{r:?}"
        );
    }
    let last = rows.last().unwrap();
    assert_eq!(last[0], duration);
    assert!((last[1] - 9.0).abs() < 1e-9 && (last[4] - 9.0).abs() < 1e-9);

    let t = csv.to_str().unwrap();
    for (flags, needle) in [
        (&["--traj-dt", "0.1"][..], "--traj-dt needs --trajectory"),
        (
            &["--trajectory", t, "--traj-dt", "0.1", "--traj-samples", "5"][..],
            "cannot be used with",
        ),
        (
            &["--trajectory", t, "--traj-dt", "0"][..],
            "--traj-dt is 0, but it must be a positive number of seconds",
        ),
        (
            &["--trajectory", t, "--traj-dt", "-1"][..],
            "--traj-dt is -1, but it must be a positive number of seconds",
        ),
        (
            &["--trajectory", t, "--traj-dt", "1e-9"][..],
            "more than 10000000; give a longer step",
        ),
    ] {
        refused_by_plan(flags, needle);
    }
}

/// The timing's outputs and flags, judged before the planning: a flag that needs an
/// output names itself (not flags that were not given); a trajectory file's extension is
/// read in any case, a device takes CSV (and a plot SVG), standard output is refused (the
/// summary is written there); an HTML page must end in .html or .htm; a folder is said to be
/// one; a picture's errors name their flag; numbers are said in their short form.
#[test]
fn timing_outputs_and_flags_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let (upper, page) = (dir.path().join("t.CSV"), dir.path().join("p.HTML"));
    let (upper, page) = (upper.to_str().unwrap(), page.to_str().unwrap());
    let ok = prm(&[
        "plan",
        "scenes/narrow-passage.toml",
        "--trajectory",
        upper,
        "--html",
        page,
    ]);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    assert!(std::fs::read_to_string(upper).unwrap().starts_with("t,q1,"));
    assert!(std::fs::read_to_string(page).unwrap().contains("<html"));
    // a device takes CSV, and a plot of the motion SVG
    for flag in ["--trajectory", "--plot"] {
        let null = prm(&["plan", "scenes/narrow-passage.toml", flag, "/dev/null"]);
        assert_eq!(null.status.code(), Some(0), "{flag}: {}", stderr(&null));
    }
    let txt = dir.path().join("p.txt");
    for (flags, said) in [
        (
            &["--vmax", "1"][..],
            "--vmax times the path and needs --trajectory, --plot or --html",
        ),
        (
            &["--vmax", "1", "--blend", "0.1"][..],
            "--vmax and --blend time the path and need --trajectory, --plot or --html",
        ),
        (
            &["--trajectory", "-"][..],
            "--trajectory -: standard output takes the summary",
        ),
        (
            &["--trajectory", "t.txt"][..],
            "--trajectory t.txt: the file must end in .csv or .json",
        ),
        (
            &["--html", txt.to_str().unwrap()][..],
            "the page must end in .html or .htm",
        ),
        (
            &["--trajectory", upper, "--traj-dt", "1e-300"][..],
            "--traj-dt 1e-300 would write",
        ),
        // a folder is said to be one, not to lack an extension
        (
            &["--trajectory", "scenes"][..],
            "--trajectory scenes: it is a folder, not a file",
        ),
        (&["--html", "scenes"][..], "--html scenes: it is a folder"),
        (&["--plot", "scenes"][..], "--plot scenes: it is a folder"),
        // a picture's errors name their flag
        (
            &["--plot", "p.txt"][..],
            "--plot p.txt: unsupported picture extension `txt` (expected `.svg` or `.png`)",
        ),
        (
            &["--plot", "-"][..],
            "--plot -: a picture is not written to standard output",
        ),
        (
            &["--picture", "p.jpg"][..],
            "--picture p.jpg: unsupported picture extension `jpg`",
        ),
        (
            &["--svg", "p"][..],
            "--svg p: a picture's file name must end in",
        ),
    ] {
        refused_by_plan(flags, said);
    }
    assert!(!txt.exists());
}

/// Values far outside what a run can use: a sample count that cannot fit in memory is an
/// error at once (exit 2, naming the flag), a timeout beyond what a `Duration` holds is no
/// deadline, and a `k` above the node count connects every pair.
#[test]
fn extreme_values_are_refused_or_bounded() {
    if std::fs::read_to_string("/proc/meminfo").is_ok() {
        let out = prm(&[
            "plan",
            "scenes/narrow-passage.toml",
            "--samples",
            "2147483647",
        ]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("--samples 2147483647") && err.contains("GB"),
            "{err}"
        );
    }
    // (`build` asserts exit 0)
    let dir = tempfile::tempdir().unwrap();
    crate::common::build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "200", "--timeout", "1e300"],
    );
    let (v, code) = plan_json(&[
        "scenes/narrow-passage.toml",
        "--samples",
        "60",
        "--k",
        "4294967296",
    ]);
    assert_eq!(code, 0, "{v}");
    let nodes = v["roadmap"]["nodes"].as_u64().unwrap();
    assert!(v["roadmap"]["edges"].as_u64().unwrap() <= nodes * (nodes - 1) / 2);
}

#[test]
fn a_scene_query_may_give_one_end() {
    let dir = tempfile::tempdir().unwrap();
    let text =
        std::fs::read_to_string(crate::common::root().join("scenes/narrow-passage.toml")).unwrap();
    let goal_line = text
        .lines()
        .find(|l| l.starts_with("goal"))
        .expect("the scene has a goal");
    let scene = dir.path().join("start-only.toml");
    std::fs::write(&scene, text.replacen(goal_line, "", 1)).unwrap();
    let s = scene.to_str().unwrap();
    // the command line gives the other end
    let (v, code) = plan_json(&[s, "--goal", "9,9", "--samples", "500"]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(path_of(&v).last().unwrap(), &vec![9.0, 9.0]);
    let o = prm(&["plan", s, "--samples", "500"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("there is no [query] goal in the scene; give --goal"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn flags_that_shape_an_output_need_it() {
    let scene = crate::common::root().join("scenes/narrow-passage.toml");
    let s = scene.to_str().unwrap();
    for (flags, needle) in [
        (
            &["--size", "300x300"][..],
            "--size needs --picture or --plot",
        ),
        (
            &["--traj-samples", "5"][..],
            "--traj-samples needs --trajectory",
        ),
        (
            &["--projection", "xz"][..],
            "--projection needs --picture or --html",
        ),
    ] {
        let mut args = vec!["plan", s, "--samples", "300"];
        args.extend_from_slice(flags);
        let o = prm(&args);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{flags:?}: {}", stderr(&o));
    }
    // with the output they shape, and the trajectory's duration in the JSON
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.csv");
    let (v, code) = plan_json(&[
        s,
        "--trajectory",
        t.to_str().unwrap(),
        "--traj-samples",
        "5",
    ]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["trajectory"]["rows"], 5);
    assert!(v["trajectory"]["duration_s"].as_f64().unwrap() > 0.0, "{v}");
    assert_eq!(std::fs::read_to_string(&t).unwrap().lines().count(), 6);
    // a bad drawing flag is found before the work: no trajectory file is written
    let t2 = dir.path().join("t2.csv");
    let p = dir.path().join("p.svg");
    let o = prm(&[
        "plan",
        s,
        "--trajectory",
        t2.to_str().unwrap(),
        "--picture",
        p.to_str().unwrap(),
        "--size",
        "bogus",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        !t2.exists() && !p.exists(),
        "outputs written before a bad --size"
    );
}

/// `--timeout inf` (or a number too large for a float, such as 1e400) is no time limit; NaN
/// and non-positive values are refused.
#[test]
fn an_infinite_timeout_is_no_limit() {
    for t in ["inf", "1e400"] {
        let o = prm(&["plan", "scenes/narrow-passage.toml", "--timeout", t]);
        assert_eq!(o.status.code(), Some(0), "{t}: {}", stderr(&o));
        assert!(stdout(&o).contains("1100 nodes"), "{t}: {}", stdout(&o));
    }
    for t in ["nan", "0", "-2"] {
        let o = prm(&["plan", "scenes/narrow-passage.toml", "--timeout", t]);
        assert_eq!(o.status.code(), Some(2), "{t}");
        assert!(
            stderr(&o).contains("must be a positive number of seconds"),
            "{t}"
        );
    }
}

/// The wall scene of the blend tests: a box between start and goal, which blends of 0.5
/// around its corners cut into.
fn wall_scene(dir: &tempfile::TempDir) -> std::path::PathBuf {
    let scene = dir.path().join("wall.toml");
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n\n[[obstacles]]\nshape = \"box\"\nname = \"wall\"\nmin = [4.0, 0.0]\nmax = [6.0, 8.0]\n\n[query]\nstart = [1.0, 1.0]\ngoal = [9.0, 1.0]\n",
    )
    .unwrap();
    scene
}

/// `prm plan` of the wall scene in `dir` (500 samples) writing its trajectory to `out`, with
/// more `flags`.
fn plan_wall(
    dir: &tempfile::TempDir,
    out: &std::path::Path,
    flags: &[&str],
) -> std::process::Output {
    let scene = dir.path().join("wall.toml");
    let (scene, out) = (scene.to_str().unwrap(), out.to_str().unwrap());
    let args = [
        &["plan", scene, "--samples", "500", "--trajectory", out][..],
        flags,
    ]
    .concat();
    prm(&args)
}

/// A path found whose timing fails (exit 2) is said all the same: in the JSON object, or in
/// the summary before the reason.
#[test]
fn plan_json_prints_its_object_when_timing_fails() {
    // a time step that would write too many rows: the path is found, the timing refused
    // (exit 2), and --json still prints one object saying why
    let dir = tempfile::tempdir().unwrap();
    wall_scene(&dir);
    let out = dir.path().join("t.csv");
    let o = plan_wall(&dir, &out, &["--traj-dt", "1e-9", "--json"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["status"], "found");
    let why = v["trajectory"]["error"].as_str().unwrap();
    assert!(why.contains("--traj-dt"), "{why}");
    // (which stderr does not say again)
    assert_eq!(stderr(&o), "");
    assert!(!out.exists());
    // without --json the summary says the path found, and stderr why it was not timed: too
    // many rows, or limits the timing cannot compute with (both known only once the path is)
    for (flags, why) in [
        (
            &["--traj-dt", "1e-9"][..],
            "prm: --traj-dt 1e-9 would write ",
        ),
        (
            &["--amax", "1e-320"][..],
            "prm: timing the path under --vmax and --amax: ",
        ),
    ] {
        let o = plan_wall(&dir, &out, flags);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {}", stderr(&o));
        let text = stdout(&o);
        assert!(text.starts_with("scene      "), "{text}");
        let path = text.lines().find(|l| l.starts_with("path       ")).unwrap();
        assert!(path.contains(" waypoints, length "), "{text}");
        assert!(!text.contains("trajectory"), "{text}");
        assert!(stderr(&o).starts_with(why), "{flags:?}: {}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
        assert!(!out.exists());
    }
}

/// Blends that would cut into an obstacle are shrunk where they do, and only there: the
/// motion written is collision-free (checked again by `prm traj path --check` on its
/// positions every millisecond, whose segments are checked at the scene's resolution), keeps
/// the limits, and leaves the path by at most the tolerance asked for; the summary and the
/// JSON say how many blends were shrunk.
#[test]
fn blends_that_collide_are_shrunk_where_they_do() {
    let dir = tempfile::tempdir().unwrap();
    let scene = wall_scene(&dir);
    let out = dir.path().join("t.csv");
    let blend = ["--blend", "0.5", "--vmax", "10"];
    let o = plan_wall(
        &dir,
        &out,
        &[&blend[..], &["--traj-dt", "0.001", "--json"]].concat(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let t = &v["trajectory"];
    let shrunk = t["blends_shrunk"].as_u64().unwrap();
    let corners = v["path"].as_array().unwrap().len() as u64 - 2;
    assert!(shrunk >= 1 && shrunk <= corners, "{t}");
    let smallest = t["smallest_blend"].as_f64().unwrap();
    assert!(smallest < 0.5, "{t}");
    // (no deadline passed: the default --timeout of 10 s; `timing::tests` has one passed)
    assert_eq!(t["shrinking_stopped_by_timeout"], false, "{t}");
    // the positions, checked again as a dense path
    let text = std::fs::read_to_string(&out).unwrap();
    let rows = crate::common::csv_rows(&text);
    let positions: String = rows
        .iter()
        .map(|r| format!("{},{}\n", r[1], r[4]))
        .collect();
    let dense = dir.path().join("dense.csv");
    std::fs::write(&dense, positions).unwrap();
    let check = prm(&[
        "traj",
        "path",
        "--waypoints",
        dense.to_str().unwrap(),
        "--scene",
        scene.to_str().unwrap(),
        "--check",
        "--vmax",
        "10",
        "--amax",
        "2",
        "-o",
        dir.path().join("again.csv").to_str().unwrap(),
    ]);
    assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));
    for r in &rows {
        assert!(
            r[2].abs() <= 10.0 + 1e-9 && r[5].abs() <= 10.0 + 1e-9,
            "{r:?}"
        );
        assert!(
            r[3].abs() <= 2.0 + 1e-9 && r[6].abs() <= 2.0 + 1e-9,
            "{r:?}"
        );
    }
    // within 0.5 of the path (distance to the nearest of its segments)
    let path: Vec<[f64; 2]> = v["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    let off = |q: [f64; 2]| {
        path.windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let d = [b[0] - a[0], b[1] - a[1]];
                let len2 = d[0] * d[0] + d[1] * d[1];
                let f = if len2 == 0.0 {
                    0.0
                } else {
                    (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
                };
                ((q[0] - a[0] - f * d[0]).powi(2) + (q[1] - a[1] - f * d[1]).powi(2)).sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    };
    assert!(rows.iter().all(|r| off([r[1], r[4]]) <= 0.5 + 1e-9));
    // the same run without --json says it in the summary
    let human = plan_wall(&dir, &out, &blend);
    assert_eq!(human.status.code(), Some(0), "{}", stderr(&human));
    // (in words for one blend and all of them: `timing::tests`)
    let said = stdout(&human);
    let counted = match (shrunk, corners) {
        (1, 1) => "blend shrunk at the one inner waypoint (".to_string(),
        (2, 2) => "blends shrunk at both inner waypoints (".to_string(),
        (1, n) => format!("blend shrunk at 1 of {n} inner waypoints ("),
        (k, n) if k == n => format!("blends shrunk at all {n} inner waypoints ("),
        (k, n) => format!("blends shrunk at {k} of {n} inner waypoints ("),
    };
    assert!(
        said.contains(&counted) && said.contains(") to keep the motion collision-free"),
        "{said}"
    );
    // the waypoints shrunk, by index into the path: inner ones only
    let listed: Vec<u64> = t["shrunk_waypoints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i.as_u64().unwrap())
        .collect();
    assert_eq!(listed.len() as u64, shrunk);
    assert!(listed.iter().all(|&i| i >= 1 && i <= corners), "{listed:?}");
    // and the trajectory JSON file says it too
    let json = dir.path().join("t.json");
    let o = plan_wall(&dir, &json, &blend);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let file: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(file["shrunk_waypoints"], t["shrunk_waypoints"]);
    assert_eq!(file["shrinking_stopped_by_timeout"], false);
    assert!(
        file["summary"].as_str().unwrap().contains(&counted),
        "{}",
        file["summary"]
    );
}

/// A comb of 40 thin teeth, alternately from the bottom and the top of a 20.5 x 2 box, that
/// a path winds through, planned at `resolution`.
fn comb_scene(dir: &tempfile::TempDir, resolution: f64) -> std::path::PathBuf {
    let mut text =
        String::from("[robot]\nkind = \"point\"\nbounds = [[0.0, 20.5], [0.0, 2.0]]\nradius = 0\n");
    for i in 0..40 {
        let x = 0.5 * (i + 1) as f64;
        let (y0, y1) = if i % 2 == 0 { (0.0, 1.5) } else { (0.5, 2.0) };
        text.push_str(&format!(
            "[[obstacles]]\nshape = \"box\"\nmin = [{}, {y0}]\nmax = [{}, {y1}]\n",
            x - 0.01,
            x + 0.01
        ));
    }
    text.push_str(&format!(
        "[query]\nstart = [0.25, 0.25]\ngoal = [20.25, 1.0]\n[planner]\nsamples = 4000\nseed = 0\nresolution = {resolution}\n"
    ));
    let scene = dir.path().join("comb.toml");
    std::fs::write(&scene, text).unwrap();
    scene
}

/// On a path that winds through many corners: a motion that stops at its corners is
/// checked along the path's own segments there (at a coarse resolution a step across a
/// corner cut a tooth, and `--blend 0` failed with exit 1); the blends shrunk are reported
/// (dropped ones: `timing::tests`); a larger tolerance is no slower (beyond 0.03 %), since
/// each blend shrinks from how near it passes its waypoint and grows back to near what
/// collides; and the JSON's collision checks are the planning's, whatever the timing checked.
#[test]
fn blends_on_a_winding_path() {
    let dir = tempfile::tempdir().unwrap();
    let scene = comb_scene(&dir, 1.0);
    let out = dir.path().join("t.csv");
    let run = |flags: &[&str]| {
        let o = prm(&[&["plan", scene.to_str().unwrap(), "--json"], flags].concat());
        assert_eq!(o.status.code(), Some(0), "{flags:?}: {}", stderr(&o));
        let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
        v
    };
    let t = out.to_str().unwrap();
    let stop = run(&["--trajectory", t, "--blend", "0"]);
    assert_eq!(
        stop["trajectory"]["blends_shrunk"], 0,
        "{}",
        stop["trajectory"]
    );
    let plain = run(&[]);
    assert_eq!(stop["collision_checks"], plain["collision_checks"]);
    // the blends shrunk are listed and counted in the sentence (the motion is checked
    // exactly: at this coarse resolution no chord cuts a tooth, and none is dropped)
    let blended = run(&["--trajectory", t, "--blend", "0.3"]);
    let list = |key: &str| -> Vec<u64> {
        blended["trajectory"][key]
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i.as_u64().unwrap())
            .collect()
    };
    let (shrunk, dropped) = (list("shrunk_waypoints"), list("dropped_waypoints"));
    assert!(!shrunk.is_empty(), "{}", blended["trajectory"]);
    assert!(dropped.iter().all(|i| shrunk.contains(i)));
    let human = prm(&[
        "plan",
        scene.to_str().unwrap(),
        "--trajectory",
        t,
        "--blend",
        "0.3",
    ]);
    assert!(
        stdout(&human).contains(&format!("blends shrunk at {} of ", shrunk.len())),
        "{}",
        stdout(&human)
    );
    let scene = comb_scene(&dir, 0.01);
    let duration = |blend: &str| {
        let o = prm(&[
            "plan",
            scene.to_str().unwrap(),
            "--json",
            "--trajectory",
            t,
            "--blend",
            blend,
            "--vmax",
            "2",
            "--amax",
            "1",
        ]);
        assert_eq!(o.status.code(), Some(0), "{blend}: {}", stderr(&o));
        let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert!(
            v["trajectory"]["blends_shrunk"].as_u64().unwrap() > 0,
            "{v}"
        );
        v["trajectory"]["duration_s"].as_f64().unwrap()
    };
    // (halving alone left blends far below what was free: 0.2 gave 86.62 s, 0.1 86.56 s)
    let blends = ["0.1", "0.2", "0.3", "1000"];
    let durations: Vec<f64> = blends.iter().map(|b| duration(b)).collect();
    for (b, d) in blends.windows(2).zip(durations.windows(2)) {
        assert!(d[1] <= d[0] * 1.0003, "{d:?} s at --blend {b:?}");
    }
}

#[test]
fn zero_limits_are_named_as_given() {
    // one value is named by its flag; a list's values are counted
    for (vmax, said) in [
        ("0", "--vmax is 0, but a limit must be greater than 0"),
        (
            "1,0",
            "--vmax value 2 is 0, but a limit must be greater than 0",
        ),
    ] {
        let out = prm(&[
            "plan",
            "scenes/narrow-passage.toml",
            "--trajectory",
            "never-written.csv",
            "--vmax",
            vmax,
        ]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains(said), "{}", stderr(&out));
        assert!(!std::path::Path::new("never-written.csv").exists());
    }
}

#[test]
fn blend_zero_times_the_path_without_leaving_it() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv");
    let run = |blend: &str| {
        prm(&[
            "plan",
            "scenes/narrow-passage.toml",
            "--trajectory",
            csv.to_str().unwrap(),
            "--blend",
            blend,
        ])
    };
    let out = run("0");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(csv.exists());
    let out = run("-1");
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("--blend is -1, but the tolerance must be a number of 0 or more"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn micrometre_paths_keep_their_digits() {
    // four decimals printed a path 1.7e-5 long as "length 0.0000"
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("tiny.toml");
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0.0, 1e-5], [0.0, 1e-5]]\n\
         [[obstacles]]\nshape = \"box\"\nmin = [4e-6, 0.0]\nmax = [6e-6, 8e-6]\n\
         [query]\nstart = [1e-6, 1e-6]\ngoal = [9e-6, 1e-6]\n\
         [planner]\nsamples = 300\nresolution = 1e-7\n",
    )
    .unwrap();
    let out = prm(&["plan", scene.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    let line = text.lines().find(|l| l.starts_with("path ")).unwrap();
    assert!(
        line.contains("e-5 (raw ") && !line.contains("0.0000"),
        "{line}"
    );
}

#[test]
fn sampled_arm_motions_are_said_to_promise_less() {
    let note = "an obstacle thinner than the arm moves between two of them can be missed";
    let sampled = prm(&["plan", "scenes/arm2.toml", "--edge-check", "sampled"]);
    assert_eq!(sampled.status.code(), Some(0), "{}", stderr(&sampled));
    assert!(stdout(&sampled).contains(note), "{}", stdout(&sampled));
    for args in [
        &["plan", "scenes/arm2.toml"][..],
        &[
            "plan",
            "scenes/narrow-passage.toml",
            "--edge-check",
            "sampled",
        ][..],
    ] {
        let out = prm(args);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        assert!(!stdout(&out).contains(note), "{args:?}");
    }
}

#[test]
fn a_joint_with_equal_bounds_is_fixed() {
    // arm2 with its elbow locked at 1 rad: planned in the shoulder alone (it was refused:
    // "the lower bound must be below the upper")
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("fixed.toml");
    let arm2 = std::fs::read_to_string(crate::common::root().join("scenes/arm2.toml")).unwrap();
    let text = arm2.replace("[-3.0, 3.0]]", "[1.0, 1.0]]");
    assert!(text.contains("[1.0, 1.0]]"));
    std::fs::write(&scene, text).unwrap();
    let s = scene.to_str().unwrap();
    for sampler in ["uniform", "gaussian", "bridge"] {
        let (v, code) = plan_json(&[s, "--start", "0,1", "--goal", "1.3,1", "--sampler", sampler]);
        assert_eq!(code, 0, "{sampler}: {v}");
        let path = path_of(&v);
        assert!(path.iter().all(|q| q[1] == 1.0), "{sampler}: {path:?}");
    }
    // inverted bounds are still refused
    std::fs::write(&scene, arm2.replace("[-3.0, 3.0]]", "[1.0, 0.0]]")).unwrap();
    let out = prm(&["plan", s]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("must not be above the upper"),
        "{}",
        stderr(&out)
    );
}

/// The help line of `flag` in `prm CMD --help` (clap prints each flag's help on one line).
fn help_line(cmd: &str, flag: &str) -> String {
    let out = prm(&[cmd, "--help"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    stdout(&out)
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{flag} ")))
        .unwrap_or_else(|| panic!("prm {cmd} --help has no {flag}"))
        .to_string()
}

#[test]
fn help_says_the_scene_planner_table_comes_before_the_library_defaults() {
    for cmd in ["plan", "build", "bench"] {
        for (flag, fallback) in [
            ("--samples", "1000"),
            ("--k", "10"),
            ("--seed", "0"),
            ("--metric", "euclidean"),
            ("--sampler", "uniform"),
            ("--connect", "graph"),
        ] {
            let line = help_line(cmd, flag);
            let key = flag.trim_start_matches("--");
            assert!(
                line.contains(&format!("[default: the scene's {key}, else {fallback}")),
                "prm {cmd} {flag}: {line}"
            );
        }
    }
    // and it does: the scene's [planner] values are used when the flags are not given
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("keys.toml");
    let text =
        std::fs::read_to_string(crate::common::root().join("scenes/narrow-passage.toml")).unwrap();
    // (the shipped scene's own [planner] table replaced)
    let text = format!(
        "{}\n[planner]\nsamples = 200\nk = 4\nseed = 5\nmetric = \"max\"\nsampler = \"gaussian\"\nconnect = \"forest\"\n",
        text.split("[planner]").next().unwrap()
    );
    std::fs::write(&scene, text).unwrap();
    let out = prm(&["bench", scene.to_str().unwrap(), "--repeat", "1", "--json"]);
    let v: Value = serde_json::from_str(stdout(&out).trim()).unwrap();
    assert_eq!(v["samples"], 200, "{v}");
    assert_eq!(v["connection"], "k 4", "{v}");
    assert_eq!(v["seeds"], serde_json::json!([5]), "{v}");
    assert_eq!(v["metric"], "max", "{v}");
    assert_eq!(v["sampler"], "gaussian", "{v}");
    assert_eq!(v["connect"], "forest", "{v}");
}

#[test]
fn the_default_resolution_is_said_in_the_help_and_is_what_a_scene_without_one_gets() {
    for cmd in ["plan", "build", "bench"] {
        let line = help_line(cmd, "--resolution");
        assert!(
            line.contains("else for an arm 0.01") && line.contains("the bounds' diagonal / 1000"),
            "prm {cmd}: {line}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let resolution_of = |name: &str, text: &str| {
        let scene = dir.path().join(name);
        std::fs::write(&scene, text).unwrap();
        let out = prm(&[
            "bench",
            scene.to_str().unwrap(),
            "--samples",
            "50",
            "--repeat",
            "1",
            "--json",
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let v: Value = serde_json::from_str(stdout(&out).trim()).unwrap();
        v["resolution"].as_f64().unwrap()
    };
    // points (2-D, 3-D, a disc): a thousandth of the bounds' diagonal
    let r = resolution_of(
        "p2.toml",
        "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n",
    );
    assert!((r - 200f64.sqrt() / 1000.0).abs() < 1e-15, "{r}");
    let r = resolution_of(
        "p3.toml",
        "[robot]\nkind = \"point\"\nradius = 0.1\nbounds = [[0.0, 10.0], [0.0, 10.0], [0.0, 20.0]]\n",
    );
    assert!((r - 600f64.sqrt() / 1000.0).abs() < 1e-15, "{r}");
    // arms: 0.01, whatever their joint ranges' diagonal (here 2 pi)
    let r = resolution_of(
        "arm.toml",
        "[robot]\nkind = \"planar-arm\"\nlinks = [1.0, 1.0]\nbounds = [[-3.14159, 3.14159], [-3.14159, 3.14159]]\n",
    );
    assert_eq!(r, 0.01);
}

#[test]
fn json_has_the_notes_of_the_summary() {
    // sampled arm motions: the summary's note line is in `notes`
    let (v, code) = plan_json(&["scenes/arm2.toml", "--edge-check", "sampled"]);
    assert_eq!(code, 0, "{v}");
    let notes = v["notes"].as_array().expect("notes is an array");
    assert_eq!(notes.len(), 1, "{v}");
    let note = notes[0].as_str().unwrap();
    let text = stdout(&prm(&[
        "plan",
        "scenes/arm2.toml",
        "--edge-check",
        "sampled",
    ]));
    assert!(text.contains(&format!("note       {note}\n")), "{text}");
    assert!(note.contains("can be missed"), "{note}");
    // none otherwise: the key is there, empty
    for args in [
        &["scenes/arm2.toml", "--edge-check", "certified"][..],
        &["scenes/narrow-passage.toml", "--edge-check", "sampled"][..],
    ] {
        let (v, code) = plan_json(args);
        assert_eq!(code, 0, "{v}");
        assert_eq!(v["notes"], serde_json::json!([]), "{args:?}: {v}");
    }
    // and a query on a roadmap of sampled arm motions says it too
    let dir = tempfile::tempdir().unwrap();
    let f = crate::common::build(
        &dir,
        "scenes/arm2.toml",
        "arm2.roadmap",
        &["--edge-check", "sampled", "--samples", "300"],
    );
    let out = prm(&["query", f.to_str().unwrap(), "--json"]);
    let q: Value = serde_json::from_str(stdout(&out).trim()).unwrap();
    assert_eq!(q["notes"], serde_json::json!([note]), "{q}");
}

#[test]
fn a_free_straight_line_is_planned_without_a_roadmap() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("open.toml");
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n\n[[obstacles]]\nshape = \"circle\"\ncenter = [2.0, 8.0]\nradius = 1.0\n\n[query]\nstart = [1.0, 1.0]\ngoal = [9.0, 9.0]\n",
    )
    .unwrap();
    let scene = scene.to_str().unwrap();
    let out = prm(&["plan", scene]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.contains("roadmap    none needed: the straight line from start to goal is free"),
        "{text}"
    );
    assert!(
        text.contains("path       2 waypoints, length 11.3137"),
        "{text}"
    );
    let (v, code) = plan_json(&[scene]);
    assert_eq!(code, 0);
    assert_eq!(v["roadmap"]["nodes"], 0);
    assert_eq!(v["samples_drawn"], 0);
    assert_eq!(path_of(&v), vec![vec![1.0, 1.0], vec![9.0, 9.0]]);
}

/// A truncated JSON scene is refused with serde_json's words, its acronym kept: "EOF while
/// parsing an object", not "eOF while parsing an object".
#[test]
fn truncated_json_scene_keeps_eof_in_capitals() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("j2.json");
    std::fs::write(
        &scene,
        r#"{"robot": {"kind": "point", "bounds": [[0, 1], [0, 1]]}, "obstacles": [{"shape""#,
    )
    .unwrap();
    let out = prm(&["plan", scene.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.ends_with(": EOF while parsing an object\n"), "{e}");
    assert!(e.starts_with("prm: ") && e.contains("j2.json:1:"), "{e}");
}

/// A trailing comma in `--start` is an empty value after the last number, not a third value
/// that is ''.
#[test]
fn an_empty_start_value_is_said_as_such() {
    for (value, says) in [
        (
            "1,1,",
            "prm: --start has an empty value after its 2nd number\n",
        ),
        (
            "1,,1",
            "prm: --start has an empty value after its 1st number\n",
        ),
    ] {
        let out = prm(&["plan", "scenes/narrow-passage.toml", "--start", value]);
        assert_eq!(out.status.code(), Some(2));
        assert_eq!(stderr(&out), says);
    }
}

/// An obstacle of no size is refused as a degenerate polygon is: a circle or sphere of radius
/// 0 (which blocked paths through its centre and was drawn as nothing), or a box flat in a
/// coordinate, naming the field.
#[test]
fn obstacles_of_no_size_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    for (obstacle, dim, says) in [
        (
            "shape = \"circle\"\ncenter = [5.0, 5.0]\nradius = 0.0",
            2,
            "obstacles[0].radius is 0, but it must be a positive number",
        ),
        (
            "shape = \"sphere\"\ncenter = [5.0, 5.0, 5.0]\nradius = 0",
            3,
            "obstacles[0].radius is 0, but it must be a positive number",
        ),
        (
            "shape = \"box\"\nmin = [1.0, 1.0, 1.0]\nmax = [2.0, 1.0, 2.0]",
            3,
            "obstacles[0].min[1] is 1, but it must be below max[1] = 1",
        ),
    ] {
        let bounds = vec!["[0.0, 10.0]"; dim].join(", ");
        std::fs::write(
            &scene,
            format!("[robot]\nkind = \"point\"\nbounds = [{bounds}]\n[[obstacles]]\n{obstacle}\n"),
        )
        .unwrap();
        let out = prm(&[
            "plan",
            scene.to_str().unwrap(),
            "--start",
            "1,1",
            "--goal",
            "9,9",
        ]);
        assert_eq!(out.status.code(), Some(2), "{obstacle}");
        assert_eq!(
            stderr(&out),
            format!("prm: {}: {says}\n", scene.display()),
            "{obstacle}"
        );
    }
}

/// A sample budget below the samples asked for could not give them (it counts every sample
/// drawn): refused naming both and where each came from, not capped into "no path".
#[test]
fn a_budget_below_the_samples_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("closed.toml");
    std::fs::write(&scene, crate::common::closed_scene(100, 200)).unwrap();
    let sc = scene.to_str().unwrap();
    let tail = "the budget counts every sample drawn, those in collision too, so the roadmap could not reach its";
    for (args, says) in [
        (
            vec![
                "plan",
                "scenes/narrow-passage.toml",
                "--samples",
                "1000",
                "--max-samples",
                "10",
            ],
            format!("--max-samples 10 is below --samples 1000: {tail} 1000 collision-free samples"),
        ),
        (
            vec!["plan", "scenes/narrow-passage.toml", "--max-samples", "10"],
            format!(
                "--max-samples 10 is below planner.samples = 1000 of scenes/narrow-passage.toml: {tail} 1000 collision-free samples"
            ),
        ),
        (
            vec!["plan", sc, "--samples", "300"],
            format!(
                "{sc}: planner.max_samples = 200 is below --samples 300: {tail} 300 collision-free samples"
            ),
        ),
        (
            vec!["build", sc, "--samples", "300", "-o", "never.roadmap"],
            format!(
                "{sc}: planner.max_samples = 200 is below --samples 300: {tail} 300 collision-free samples"
            ),
        ),
        (
            vec![
                "bench",
                "scenes/maze.toml",
                "--samples",
                "100",
                "--max-samples",
                "99",
            ],
            format!("--max-samples 99 is below --samples 100: {tail} 100 collision-free samples"),
        ),
    ] {
        let out = prm(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(stderr(&out), format!("prm: {says}\n"), "{args:?}");
    }
    std::fs::write(&scene, crate::common::closed_scene(100, 50)).unwrap();
    let out = prm(&["plan", sc]);
    assert_eq!(
        stderr(&out),
        format!(
            "prm: {sc}: planner.max_samples = 50 is below planner.samples = 100: {tail} 100 collision-free samples\n"
        )
    );
    // a budget of the samples themselves is allowed
    let out = prm(&[
        "plan",
        "scenes/narrow-passage.toml",
        "--max-samples",
        "1000",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

/// `plan --trajectory FILE.json` writes the JSON `traj path -o FILE.json` writes for the same
/// path and limits: the same keys (its "waypoints" and "summary" too) and the same values.
#[test]
fn trajectory_json_has_the_shape_of_traj_path() {
    let dir = tempfile::tempdir().unwrap();
    let planned = dir.path().join("t.json");
    let answer = dir.path().join("plan.json");
    let timed = dir.path().join("x.json");
    for blend in [None, Some("0.05")] {
        let mut args = vec![
            "plan",
            "scenes/narrow-passage.toml",
            "--json",
            "--trajectory",
            planned.to_str().unwrap(),
            "--vmax",
            "1",
            "--amax",
            "2",
            "--traj-samples",
            "11",
        ];
        args.extend(blend.iter().flat_map(|b| ["--blend", *b]));
        let out = prm(&args);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        std::fs::write(&answer, &out.stdout).unwrap();
        let mut args = vec![
            "traj",
            "path",
            "--waypoints",
            answer.to_str().unwrap(),
            "--vmax",
            "1",
            "--amax",
            "2",
            "--samples",
            "11",
            "-o",
            timed.to_str().unwrap(),
        ];
        args.extend(blend.iter().flat_map(|b| ["--blend", *b]));
        let out = prm(&args);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let read = |p: &std::path::Path| -> Value {
            serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
        };
        let (a, b) = (read(&planned), read(&timed));
        let keys = |v: &Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        assert_eq!(
            keys(&a),
            ["duration", "joints", "summary", "t", "waypoints"]
        );
        assert_eq!(a, b, "{blend:?}");
        let summary = a["summary"].as_str().unwrap();
        assert!(summary.starts_with("path: "), "{summary}");
        assert_eq!(
            blend.is_some(),
            summary.contains("max deviation"),
            "{summary}"
        );
    }
}
