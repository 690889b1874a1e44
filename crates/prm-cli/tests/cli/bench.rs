//! Tests of `prm bench` (never of the timings themselves, only of their shape).

use crate::common::{prm, root, stderr, stdout};
use serde_json::Value;

fn bench_json(args: &[&str]) -> (Value, i32) {
    let mut all = vec!["bench"];
    all.extend_from_slice(args);
    all.push("--json");
    let out = prm(&all);
    let text = stdout(&out);
    let v: Value = serde_json::from_str(text.trim())
        .unwrap_or_else(|e| panic!("stdout is one JSON object ({e}): {text}\n{}", stderr(&out)));
    (v, out.status.code().unwrap_or(-1))
}

fn stats_ok(v: &Value) {
    let (lo, mid, hi) = (
        v["min"].as_f64().expect("min"),
        v["median"].as_f64().expect("median"),
        v["max"].as_f64().expect("max"),
    );
    assert!(0.0 <= lo && lo <= mid && mid <= hi, "{v}");
}

#[test]
fn json_has_every_phase_and_the_seeds() {
    let (v, code) = bench_json(&[
        "scenes/narrow-passage.toml",
        "--samples",
        "1000",
        "--repeat",
        "3",
        "--seed",
        "7",
    ]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["repeat"], 3);
    assert_eq!(v["seeds"], serde_json::json!([7, 8, 9]));
    for phase in ["build", "enhance", "query", "query_first", "smooth"] {
        stats_ok(&v["timings_ms"][phase]);
    }
    stats_ok(&v["roadmap"]["nodes"]);
    assert!(v["roadmap"]["build_nodes"]["min"].as_f64().unwrap() >= 1000.0);
    assert!(v["roadmap"]["edges"]["median"].as_f64().unwrap() > 0.0);
    assert!(v["collision_checks"]["build_per_second"].as_f64().unwrap() > 0.0);
    assert!(v["memory"]["roadmap_bytes"].as_f64().unwrap() > 0.0);
    let peak = &v["memory"]["peak_rss_bytes"];
    assert!(peak.is_u64() || peak == "unavailable", "{peak}");
    assert_eq!(v["runs"].as_array().unwrap().len(), 3);
    // the narrow passage is not always crossed without growing: the query may fail
    let found = v["found"].as_u64().unwrap();
    assert!((1..=3).contains(&found), "{found}");
}

#[test]
fn same_roadmaps_and_paths_on_one_and_two_threads() {
    let run = |threads: &str| {
        let (v, code) = bench_json(&[
            "scenes/maze.toml",
            "--samples",
            "2000",
            "--repeat",
            "2",
            "--threads",
            threads,
        ]);
        assert_eq!(code, 0, "{v}");
        v["runs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                (
                    r["build_nodes"].clone(),
                    r["build_edges"].clone(),
                    r["nodes"].clone(),
                    r["edges"].clone(),
                    r["components"].clone(),
                    r["build_checks"].clone(),
                    r["raw_path_length"].clone(),
                    r["path_length"].clone(),
                )
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn plan_gives_the_same_path_on_one_and_two_threads() {
    let run = |threads: &str| {
        let out = prm(&[
            "plan",
            "scenes/arm7.toml",
            "--samples",
            "1500",
            "--threads",
            threads,
            "--json",
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let v: Value = serde_json::from_str(stdout(&out).trim()).unwrap();
        (
            v["roadmap"].clone(),
            v["path"].clone(),
            v["samples_drawn"].clone(),
        )
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn human_table_names_the_phases() {
    let out = prm(&[
        "bench",
        "scenes/window3d.toml",
        "--samples",
        "200",
        "--repeat",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    for word in [
        "build", "enhance", "query", "smooth", "roadmap", "checks", "memory",
    ] {
        assert!(text.contains(word), "{word} missing in\n{text}");
    }
}

#[test]
fn a_scene_without_query_times_build_and_enhancement_only() {
    let text = std::fs::read_to_string(root().join("scenes/narrow-passage.toml")).unwrap();
    let cut = text.find("[query]").unwrap();
    let rest = &text[cut..];
    let end = rest.find("[planner]").unwrap();
    let stripped = format!("{}{}", &text[..cut], &rest[end..]);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("no-query.toml");
    std::fs::write(&file, stripped).unwrap();
    let (v, code) = bench_json(&[file.to_str().unwrap(), "--samples", "200", "--repeat", "2"]);
    assert_eq!(code, 0, "{v}");
    stats_ok(&v["timings_ms"]["build"]);
    assert!(v["timings_ms"]["query"].is_null());
    assert!(v["timings_ms"]["smooth"].is_null());
}

#[test]
fn bad_input_exits_2() {
    for args in [
        vec!["bench", "scenes/narrow-passage.toml", "--repeat", "0"],
        vec!["bench", "scenes/narrow-passage.toml", "--samples", "0"],
        vec!["bench", "scenes/narrow-passage.toml", "--k", "0"],
        vec!["bench", "scenes/narrow-passage.toml", "--threads", "0"],
        vec!["bench", "scenes/narrow-passage.toml", "--threads", "100000"],
        vec!["bench", "scenes/narrow-passage.toml", "--repeat", "-1"],
        vec!["bench", "scenes/narrow-passage.toml", "--connect", "tree"],
        vec!["bench", "scenes/does-not-exist.toml"],
    ] {
        let out = prm(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains("prm") || stderr(&out).contains("error"));
    }
}

#[test]
fn query_index_is_timed_and_gives_the_same_paths() {
    let args = ["scenes/maze.toml", "--samples", "800", "--repeat", "2"];
    let (plain, code) = bench_json(&args);
    assert_eq!(code, 0, "{plain}");
    assert_eq!(plain["query_index"]["asked"], false);
    assert!(plain["timings_ms"]["query_index"].is_null());
    let mut with = args.to_vec();
    with.push("--query-index");
    let (indexed, code) = bench_json(&with);
    assert_eq!(code, 0, "{indexed}");
    assert_eq!(indexed["query_index"]["asked"], true);
    assert_eq!(indexed["query_index"]["made"], 2, "a 2-D maze contracts");
    stats_ok(&indexed["timings_ms"]["query_index"]);
    stats_ok(&indexed["query_index"]["shortcuts"]);
    // exact searches either way: the same raw path lengths
    for (a, b) in plain["runs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(indexed["runs"].as_array().unwrap())
    {
        let (x, y) = (
            a["raw_path_length"].as_f64().unwrap(),
            b["raw_path_length"].as_f64().unwrap(),
        );
        assert!((x - y).abs() <= 1e-9 * x, "{x} vs {y}");
    }
    // a dense roadmap (k above the hierarchy's degree limit) is declined; queries still answer
    let (dense, code) = bench_json(&[
        "scenes/narrow-passage.toml",
        "--samples",
        "300",
        "--k",
        "150",
        "--repeat",
        "1",
        "--query-index",
    ]);
    assert_eq!(code, 0, "{dense}");
    assert_eq!(dense["query_index"]["made"], 0, "{dense}");
    assert!(
        dense["timings_ms"]["query"]["median"].as_f64().is_some(),
        "{dense}"
    );
    let human = prm(&[
        "bench",
        "scenes/maze.toml",
        "--samples",
        "1000",
        "--repeat",
        "1",
        "--query-index",
    ]);
    let text = stdout(&human);
    assert!(text.contains("\nindex "), "{text}");
    assert!(
        text.contains("contraction hierarchy in every run"),
        "{text}"
    );
}

/// A benchmark record names what it measured (sampler, arm edge checks), a run stopped by
/// the time limit says so, counts are a run's own (not 1.5 components) and memory is that of
/// a roadmap ready for queries whether or not the query needed its search structures.
#[test]
fn records_name_their_settings_and_stops() {
    let (v, code) = bench_json(&[
        "scenes/arm2.toml",
        "--samples",
        "300",
        "--repeat",
        "2",
        "--sampler",
        "bridge",
        "--edge-check",
        "sampled",
        "--no-smooth",
    ]);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["sampler"], "bridge");
    assert_eq!(v["edge_check"], "sampled");
    for key in ["nodes", "edges", "components"] {
        let m = v["roadmap"][key]["median"].as_f64().unwrap();
        assert_eq!(m, m.round(), "{key}: {m}");
    }
    let (v, _) = bench_json(&["scenes/narrow-passage.toml", "--samples", "300"]);
    assert!(
        v["edge_check"].is_null(),
        "a point robot's motions are exact: {v}"
    );
    // the same roadmap, a straight-line query or one across the passage: the same memory
    let across = bench_json(&["scenes/narrow-passage.toml", "--repeat", "1"]).0;
    let near = bench_json(&[
        "scenes/narrow-passage.toml",
        "--repeat",
        "1",
        "--start",
        "1,1",
        "--goal",
        "1.5,1.5",
    ])
    .0;
    assert_eq!(
        across["memory"]["roadmap_bytes"], near["memory"]["roadmap_bytes"],
        "{across} {near}"
    );
    let (v, code) = bench_json(&[
        "scenes/narrow-passage.toml",
        "--timeout",
        "0.000001",
        "--repeat",
        "1",
    ]);
    // (the report is whole; a run cut short that found no path is no path, exit 1)
    let expected = if v["found"] == 0 { 1 } else { 0 };
    assert_eq!(code, expected, "{v}");
    assert_eq!(v["runs"][0]["stopped"], "the time limit was reached", "{v}");
}

#[test]
fn repeat_and_threads_are_bounded_and_negative_values_are_one_sentence() {
    for (args, needle) in [
        (
            vec!["--repeat", "99999999999"],
            "--repeat is 99999999999, but it must be at most 10000",
        ),
        (
            vec!["--threads", "-1"],
            "--threads is -1, but it must be a whole number of at least 1",
        ),
        (
            vec!["--k", "-1"],
            "--k is -1, but it must be a whole number of at least 1",
        ),
        (
            vec!["--repeat", "2.5"],
            "--repeat is 2.5, but it must be a whole number of at least 1",
        ),
        (vec!["--bogus"], "unexpected argument '--bogus' found"),
    ] {
        let mut all = vec!["bench", "scenes/narrow-passage.toml"];
        all.extend_from_slice(&args);
        let o = prm(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert!(e.contains(needle), "{args:?}: {e}");
        assert_eq!(e.trim().lines().count(), 1, "{args:?}: one sentence: {e}");
        assert!(e.starts_with("prm: "), "{e}");
    }
}

#[test]
fn bench_refuses_a_scene_without_free_space_as_build_does() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("cover.toml");
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0.0, 1.0], [0.0, 1.0]]\n\
         [[obstacles]]\nshape = \"box\"\nmin = [-1.0, -1.0]\nmax = [2.0, 2.0]\n",
    )
    .unwrap();
    let f = scene.to_str().unwrap();
    let o = prm(&["bench", f, "--repeat", "1", "--samples", "100"]);
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(
        stderr(&o).contains("no collision-free configuration found in"),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).is_empty(), "{}", stdout(&o));
}

/// No run finding a path is no path: exit 1, after the whole report (JSON or table); a
/// path in some run, or a scene without a query, is success.
#[test]
fn no_path_in_any_run_exits_1_after_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("closed.toml");
    std::fs::write(&file, crate::common::closed_scene(200, 4000)).unwrap();
    let f = file.to_str().unwrap();
    let (v, code) = bench_json(&[f, "--repeat", "2"]);
    assert_eq!(code, 1, "{v}");
    assert_eq!(v["found"], 0, "{v}");
    assert_eq!(v["runs"].as_array().unwrap().len(), 2, "{v}");
    let out = prm(&["bench", f, "--repeat", "2"]);
    assert_eq!(out.status.code(), Some(1));
    let text = stdout(&out);
    assert!(text.contains("path       found in 0 of 2 runs"), "{text}");
    assert!(text.contains("memory     roadmap"), "{text}");
    assert_eq!(
        stderr(&out).trim(),
        "prm: no path: none of the 2 runs found one (bench keeps each roadmap at its --samples; prm plan grows it until solved)"
    );
    let one = prm(&["bench", f, "--repeat", "1"]);
    assert_eq!(one.status.code(), Some(1));
    assert!(
        stderr(&one).contains("no path: the run found none"),
        "{}",
        stderr(&one)
    );
    // without the query: nothing asked, nothing missed
    let open = dir.path().join("open.toml");
    let text = crate::common::closed_scene(200, 4000);
    let (head, tail) = text.split_once("[query]").unwrap();
    let tail = &tail[tail.find("[planner]").unwrap()..];
    std::fs::write(&open, format!("{head}{tail}")).unwrap();
    let (v, code) = bench_json(&[open.to_str().unwrap(), "--repeat", "1"]);
    assert_eq!(code, 0, "{v}");
    // and the plan of the closed scene agrees: no path, exit 1
    assert_eq!(prm(&["plan", f]).status.code(), Some(1));
}
