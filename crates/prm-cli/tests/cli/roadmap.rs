//! Tests of `prm build`, `prm query`, `prm info` and `prm update`: saved roadmaps.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use prm_core::{LocalPlanner, Roadmap};
use serde_json::Value;

use crate::common::{build, build_output, closed_scene, prm, root, stderr, stdout};

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temp dir")
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

fn json_of(text: &str) -> Value {
    serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("one JSON object ({e}): {text}"))
}

/// `prm query FILE FLAGS...`.
fn query(file: &Path, flags: &[&str]) -> std::process::Output {
    let f = s(file);
    let mut args = vec!["query", f.as_str()];
    args.extend_from_slice(flags);
    prm(&args)
}

/// The path lengths of `prm query --json` lines.
fn path_lengths(o: &std::process::Output) -> Vec<f64> {
    stdout(o)
        .lines()
        .map(|l| json_of(l)["path_length"].as_f64().unwrap())
        .collect()
}

#[test]
fn build_then_info_then_query() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "400"],
    );
    let (_, out) = build_output(
        &dir,
        "scenes/narrow-passage.toml",
        "x.roadmap",
        &["--samples", "50"],
    );
    let summary = stdout(&out);
    assert!(
        summary.contains("nodes") && summary.contains("file"),
        "{summary}"
    );

    let info = prm(&["info", &s(&f), "--json"]);
    assert_eq!(info.status.code(), Some(0), "{}", stderr(&info));
    let v = json_of(&stdout(&info));
    assert_eq!(v["format_version"], 1);
    assert_eq!(v["scene"], "narrow-passage");
    assert_eq!(v["robot"], "point");
    // a point robot's motions are checked exactly: no arm edge-check mode
    assert!(v["edge_check"].is_null(), "{v}");
    assert_eq!(v["dof"], 2);
    assert_eq!(v["samples"], 400);
    assert_eq!(v["metric"], "euclidean");
    assert_eq!(v["file_bytes"], std::fs::metadata(&f).unwrap().len());
    // rejected candidate edges are kept as invalid; "edges" counts the usable ones, as
    // query and plan do
    let by_state = &v["edges_by_state"];
    assert!(by_state["invalid"].as_u64().unwrap() > 0, "{v}");
    assert_eq!(
        by_state["valid"].as_u64().unwrap() + by_state["unchecked"].as_u64().unwrap(),
        v["edges"].as_u64().unwrap()
    );
    let text = stdout(&prm(&["info", &s(&f)]));
    assert!(text.contains("format     version 1"), "{text}");

    // query --json has every key of plan --json, plus load_ms
    let q = query(&f, &["--json"]);
    assert_eq!(q.status.code(), Some(0), "{}", stderr(&q));
    let qv = json_of(&stdout(&q));
    let p = prm(&[
        "plan",
        "scenes/narrow-passage.toml",
        "--samples",
        "400",
        "--json",
    ]);
    let pv = json_of(&stdout(&p));
    for key in pv.as_object().unwrap().keys() {
        assert!(qv.get(key).is_some(), "query --json lacks {key}: {qv}");
    }
    assert!(qv["load_ms"].as_f64().is_some());
    assert_eq!(qv["status"], "found");
    assert_eq!(qv["roadmap"]["nodes"], v["nodes"]);
    // explicit start and goal, human output
    let h = query(&f, &["--start", "1,1", "--goal", "9,9"]);
    assert_eq!(h.status.code(), Some(0), "{}", stderr(&h));
    assert!(stdout(&h).contains("path "), "{}", stdout(&h));
    // a query through the same roadmap is deterministic
    let again = json_of(&stdout(&query(&f, &["--json"])));
    assert_eq!(again["path"], qv["path"]);
}

#[test]
fn default_output_is_the_scene_name_in_the_current_folder() {
    let dir = tmp();
    let scene = root().join("scenes/narrow-passage.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_prm"))
        .args(["build", &s(&scene), "--samples", "50"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(dir.path().join("narrow-passage.roadmap").is_file());
}

#[test]
fn batch_queries_print_json_lines_and_a_summary() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "400"],
    );
    let csv = dir.path().join("q.csv");
    std::fs::write(
        &csv,
        "sx,sy,gx,gy\n1,1,9,9\n# comment\n\n1,9,9,1\n2,5,8,5\n",
    )
    .unwrap();
    let out = query(&f, &["--queries", &s(&csv), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let lines: Vec<Value> = stdout(&out).lines().map(json_of).collect();
    assert_eq!(lines.len(), 3);
    for ((i, v), line) in lines.iter().enumerate().zip([2, 5, 6]) {
        assert_eq!(v["query"], i + 1);
        // each answer names its line, as an invalid line's object does
        assert_eq!(v["line"], line);
        assert_eq!(v["status"], "found");
    }
    let summary = json_of(&stderr(&out));
    assert_eq!(summary["solved"], 3);
    assert_eq!(summary["unsolved"], 0);
    assert!(summary["median_query_ms"].as_f64().is_some());
    // human mode: the summary on stdout
    let h = query(&f, &["--queries", &s(&csv)]);
    assert!(
        stdout(&h).contains("3 queries: 3 solved, 0 unsolved"),
        "{}",
        stdout(&h)
    );
    // with the query index: the same costs, and a line saying what was made (on 400 nodes of
    // an open scene the trial may go either way; on a maze the hierarchy is kept)
    let indexed = query(&f, &["--queries", &s(&csv), "--index", "--no-smooth"]);
    assert_eq!(indexed.status.code(), Some(0), "{}", stderr(&indexed));
    let text = stdout(&indexed);
    assert!(
        text.contains("index      declined after") || text.contains("index      contraction"),
        "{text}"
    );
    let dir2 = tmp();
    let maze = build(
        &dir2,
        "scenes/maze.toml",
        "maze.roadmap",
        &["--samples", "3000"],
    );
    let m = query(&maze, &["--index", "--no-smooth"]);
    assert_eq!(m.status.code(), Some(0), "{}", stderr(&m));
    assert!(
        stdout(&m).contains("index      contraction hierarchy with"),
        "{}",
        stdout(&m)
    );
    let plain = query(&f, &["--queries", &s(&csv), "--no-smooth", "--json"]);
    let indexed = query(
        &f,
        &["--queries", &s(&csv), "--no-smooth", "--json", "--index"],
    );
    for (a, b) in path_lengths(&plain).iter().zip(path_lengths(&indexed)) {
        assert!((a - b).abs() <= 1e-9 * a, "{a} vs {b}");
    }
    assert!(json_of(&stderr(&indexed))["index_ms"].as_f64().is_some());
    // errors name the line and column
    std::fs::write(&csv, "1,1,9,9\n1,1,x,9\n").unwrap();
    let bad = query(&f, &["--queries", &s(&csv)]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        stderr(&bad).contains("line 2, column 3"),
        "{}",
        stderr(&bad)
    );
    std::fs::write(&csv, "1,1,9\n").unwrap();
    let bad = query(&f, &["--queries", &s(&csv)]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        stderr(&bad).contains("line 1: has 3 values"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn unsolved_query_exits_1() {
    let dir = tmp();
    // the goal's corner is closed off by two walls: no roadmap crosses them (a 5-node roadmap
    // of the narrow passage, relied on before, crossed it once the enhancement's random
    // stream changed)
    let scene = dir.path().join("closed.toml");
    std::fs::write(&scene, closed_scene(50, 100)).unwrap();
    let f = build(&dir, &s(&scene), "closed.roadmap", &["--k", "1"]);
    let csv = dir.path().join("q.csv");
    std::fs::write(&csv, "1,1,1.5,1.5\n1,1,9,9\n").unwrap();
    let out = query(&f, &["--queries", &s(&csv), "--json", "--no-smooth"]);
    let err = stderr(&out);
    // with --json, stderr is the summary object alone (no plain line after it)
    assert_eq!(err.lines().count(), 1, "{err}");
    let summary = json_of(&err);
    assert_eq!(summary["solved"], 1, "{err}");
    assert_eq!(summary["unsolved"], 1, "{err}");
    assert_eq!(out.status.code(), Some(1));
    let lines: Vec<Value> = stdout(&out).lines().map(json_of).collect();
    assert_eq!(lines[1]["status"], "no_path");
    let reason = lines[1]["reason"].as_str().unwrap().to_string();
    // without it, the reason once: on the query's line; stderr says how many
    let out = query(&f, &["--queries", &s(&csv), "--no-smooth"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(stdout(&out).matches(&reason).count(), 1, "{}", stdout(&out));
    assert_eq!(stderr(&out), "prm: 1 of 2 queries have no path\n");
    // a single query: the reason on stderr, or in the JSON only
    let out = query(&f, &["--start", "1,1", "--goal", "9,9", "--no-smooth"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stdout(&out).contains("\npath       none\n"),
        "{}",
        stdout(&out)
    );
    assert!(!stdout(&out).contains(&reason), "{}", stdout(&out));
    assert_eq!(stderr(&out), format!("prm: no path: {reason}\n"));
    let out = query(&f, &["--start", "1,1", "--goal", "9,9", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(json_of(&stdout(&out))["reason"], reason.as_str());
    assert_eq!(stderr(&out), "");
}

#[test]
fn extend_keeps_every_old_node_and_edge() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/maze.toml",
        "maze.roadmap",
        &["--samples", "300"],
    );
    let old = Roadmap::load(&f).unwrap().roadmap.to_parts();
    let out = prm(&["build", "--extend", &s(&f), "--samples", "200"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("every old node and edge is kept"),
        "{}",
        stdout(&out)
    );
    let new = Roadmap::load(&f).unwrap().roadmap.to_parts();
    assert!(new.nodes.len() >= old.nodes.len() + 2 * 200);
    assert_eq!(&new.nodes[..old.nodes.len()], &old.nodes[..]);
    assert_eq!(&new.edges[..old.edges.len()], &old.edges[..]);
    assert!(new.samples_drawn > old.samples_drawn);
    // no temp file is left next to it
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["maze.roadmap".to_string()]);
}

/// `--extend` keeps the roadmap's own settings: a flag that would change them is refused
/// (exit 2, the file untouched), the same value is accepted, and `--max-samples` bounds the
/// samples of this extension.
#[test]
fn extend_refuses_settings_it_cannot_change() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "300"],
    );
    let before = std::fs::read(&f).unwrap();
    let path = s(&f);
    for flag in [
        &["--k", "3"][..],
        &["--metric", "max"],
        &["--seed", "5"],
        &["--sampler", "bridge"],
        &["--prm-star"],
    ] {
        let mut args = vec!["build", "--extend", path.as_str()];
        args.extend_from_slice(flag);
        let out = prm(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{flag:?}: {err}");
        assert!(
            err.contains(flag[0]) && err.contains("k 10, seed 0"),
            "{err}"
        );
        assert_eq!(std::fs::read(&f).unwrap(), before);
    }
    let drawn = Roadmap::load(&f).unwrap().roadmap.samples_drawn();
    let out = prm(&[
        "build",
        "--extend",
        &s(&f),
        "--k",
        "10",
        "--samples",
        "40",
        "--max-samples",
        "40",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let r = Roadmap::load(&f).unwrap().roadmap;
    assert!(r.samples_drawn() > drawn && r.samples_drawn() <= drawn + 40);
    // a budget below the samples asked for could not give them: refused, naming both
    let out = prm(&[
        "build",
        "--extend",
        &s(&f),
        "--samples",
        "500",
        "--max-samples",
        "40",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).starts_with("prm: --max-samples 40 is below --samples 500: "),
        "{}",
        stderr(&out)
    );
}

/// `prm build --max-samples` bounds the samples drawn, and the summary says it stopped early.
#[test]
fn build_says_when_its_budget_stopped_it() {
    let dir = tmp();
    let (_, out) = build_output(
        &dir,
        "scenes/maze.toml",
        "m.roadmap",
        &["--samples", "3000", "--max-samples", "3000", "--json"],
    );
    let v = json_of(&stdout(&out));
    // (the maze's walls reject some of the 3000 draws)
    assert_eq!(v["samples_drawn"], 3000);
    assert_eq!(v["stopped"], "the sample budget was used up");
    // (the nodes drawn are connected: no warning that the build stopped before any edge)
    assert_eq!(v["stopped_before_connecting"], false);
    assert!(!stderr(&out).contains("warning"), "{}", stderr(&out));
    let (_, out) = build_output(&dir, "scenes/maze.toml", "n.roadmap", &["--samples", "300"]);
    assert!(!stdout(&out).contains("Stopped early"), "{}", stdout(&out));
    // the scene's [planner] max_samples is the default of the flag
    let budget = edited_scene(
        &dir,
        "scenes/maze.toml",
        "budget.toml",
        "[planner]\n",
        "[planner]\nmax_samples = 1500\n",
    );
    let (_, out) = build_output(&dir, &budget, "b.roadmap", &["--json"]);
    let v = json_of(&stdout(&out));
    assert_eq!(v["samples_drawn"], 1500);
    assert_eq!(v["stopped"], "the sample budget was used up");
    // a deadline that the next round would not fit in (10^6 samples cannot be built in
    // 10 ms) is said too, though the deadline itself may not have passed when it stopped
    let (_, out) = build_output(
        &dir,
        "scenes/narrow-passage.toml",
        "t.roadmap",
        &["--samples", "1000000", "--timeout", "0.01", "--json"],
    );
    let v = json_of(&stdout(&out));
    assert_eq!(v["stopped"], "the time limit was reached");
    // (the landmark table is left out when the limit has passed by the time of saving)
    assert!(v["landmark_table"].is_boolean(), "{v}");
    let o = prm(&[
        "plan",
        "scenes/narrow-passage.toml",
        "--samples",
        "1000000",
        "--timeout",
        "0.01",
        "--no-smooth",
    ]);
    assert!(
        stdout(&o).contains("the roadmap stopped growing early: the time limit was reached"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn changed_scene_is_revalidated_and_update_saves_it() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/arm7.toml",
        "arm7.roadmap",
        &["--samples", "300"],
    );
    let out = query(
        &f,
        &["--scene", "scenes/arm7-moved.toml", "--json", "--no-smooth"],
    );
    assert!(matches!(out.status.code(), Some(0 | 1)), "{}", stderr(&out));
    let v = json_of(&stdout(&out));
    let rv = &v["revalidation"];
    assert_eq!(rv["changed_obstacles"].as_array().unwrap().len(), 3, "{rv}");
    assert!(rv["edges_checked"].as_u64().unwrap() > 0);
    assert!(rv["ms"].as_f64().is_some());
    let human = query(&f, &["--scene", "scenes/arm7-moved.toml", "--no-smooth"]);
    assert!(
        stdout(&human).contains("changed state"),
        "{}",
        stdout(&human)
    );
    // the file is unchanged until update
    let info = json_of(&stdout(&prm(&["info", &s(&f), "--json"])));
    assert_eq!(info["scene"], "arm7");
    let rejected = info["edges_by_state"]["invalid"].as_u64().unwrap();
    let up = prm(&[
        "update",
        &s(&f),
        "--scene",
        "scenes/arm7-moved.toml",
        "--json",
    ]);
    assert_eq!(up.status.code(), Some(0), "{}", stderr(&up));
    let info = json_of(&stdout(&prm(&["info", &s(&f), "--json"])));
    assert_eq!(info["scene"], "arm7-moved");
    let changed = rv["edges_invalidated"].as_u64().unwrap();
    let freed = rv["edges_restored"].as_u64().unwrap();
    assert_eq!(
        info["edges_by_state"]["invalid"].as_u64().unwrap(),
        rejected + changed - freed
    );
    // querying the updated file in its own scene needs no revalidation, and updating back
    // to the original scene frees every edge again
    let back = prm(&["update", &s(&f), "--scene", "scenes/arm7.toml", "--json"]);
    assert_eq!(back.status.code(), Some(0), "{}", stderr(&back));
    let info = json_of(&stdout(&prm(&["info", &s(&f), "--json"])));
    assert_eq!(
        info["edges_by_state"]["invalid"].as_u64().unwrap(),
        rejected
    );
    // another robot is refused
    let other = query(&f, &["--scene", "scenes/narrow-passage.toml"]);
    assert_eq!(other.status.code(), Some(2));
    let e = stderr(&other);
    assert!(
        e.contains("the roadmap was built for a different robot"),
        "{e}"
    );
    assert_eq!(e.trim().lines().count(), 1, "{e}");
}

#[test]
fn lazy_roadmaps_answer_with_valid_paths_and_save_what_they_learned() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "lazy.roadmap",
        &["--samples", "600", "--lazy"],
    );
    let info = json_of(&stdout(&prm(&["info", &s(&f), "--json"])));
    assert_eq!(info["checking"], "lazy");
    let unchecked = info["edges_by_state"]["unchecked"].as_u64().unwrap();
    assert!(unchecked > 0);
    let out = query(&f, &["--json", "--no-smooth", "--save"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v = json_of(&stdout(&out));
    // re-check the answer with a dense checker
    let scene = prm_scene::Scene::from_path(&root().join("scenes/narrow-passage.toml")).unwrap();
    let dense = prm_scene::dense::DenseMotionChecker::tenth_of_resolution(&scene);
    let path: Vec<Vec<f64>> = serde_json::from_value(v["path"].clone()).unwrap();
    for w in path.windows(2) {
        assert!(
            dense.check_motion(&w[0], &w[1]).is_valid(),
            "{:?} -> {:?}",
            w[0],
            w[1]
        );
    }
    let after = json_of(&stdout(&prm(&["info", &s(&f), "--json"])));
    let left = after["edges_by_state"]["unchecked"].as_u64().unwrap();
    assert!(left < unchecked, "--save keeps the checked states");
    assert!(after["edges_by_state"]["valid"].as_u64().unwrap() > 0);
    // without --save the file is unchanged
    let bytes = std::fs::read(&f).unwrap();
    let again = query(&f, &["--start", "1,9", "--goal", "9,1", "--json"]);
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));
    assert_eq!(std::fs::read(&f).unwrap(), bytes);
}

#[test]
fn bad_files_exit_2_with_one_sentence_naming_the_file() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "100"],
    );
    let good = std::fs::read(&f).unwrap();
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "truncated.roadmap",
            good[..good.len() / 2].to_vec(),
            "truncated",
        ),
        (
            "garbage.roadmap",
            b"hello, this is not a roadmap at all......................................".to_vec(),
            "not a prm roadmap",
        ),
        ("empty.roadmap", Vec::new(), "too few"),
        (
            "newer.roadmap",
            {
                let mut b = good.clone();
                b[8] = 9;
                b
            },
            "newer",
        ),
        (
            "flipped.roadmap",
            {
                // a byte of the summary, the first section after the section table
                let mut b = good.clone();
                let count = u32::from_le_bytes([b[12], b[13], b[14], b[15]]) as usize;
                b[64 + 32 * count + 10] ^= 0x40;
                b
            },
            "checksum",
        ),
    ];
    for (name, bytes, words) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        for cmd in ["query", "info"] {
            let out = prm(&[cmd, &s(&p)]);
            assert_eq!(out.status.code(), Some(2), "{cmd} {name}");
            let e = stderr(&out);
            assert!(e.contains(name) && e.contains(words), "{cmd} {name}: {e}");
            assert_eq!(e.trim().lines().count(), 1, "{e}");
        }
    }
    let missing = prm(&["query", &s(&dir.path().join("missing.roadmap"))]);
    assert_eq!(missing.status.code(), Some(2));
}

/// A damaged cache (here the landmark table, section kind 12) is left out with a warning on
/// stderr, not silently, and the query is still answered as with the whole file.
#[test]
fn a_damaged_landmark_table_is_left_out_with_a_warning() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "200"],
    );
    let mut b = std::fs::read(&f).unwrap();
    let u32_at = |b: &[u8], i: usize| u32::from_le_bytes(b[i..i + 4].try_into().unwrap());
    let count = u32_at(&b, 12) as usize;
    let entry = (0..count)
        .map(|i| 64 + 32 * i)
        .find(|&e| u32_at(&b, e) == 12)
        .expect("the file holds a landmark table");
    let offset = u64::from_le_bytes(b[entry + 8..entry + 16].try_into().unwrap()) as usize;
    b[offset + 40] ^= 0x10;
    let bad = dir.path().join("bad.roadmap");
    std::fs::write(&bad, &b).unwrap();
    let ends = ["--start", "1,1", "--goal", "9,9", "--no-smooth"];
    let whole = prm(&[&["query", &s(&f)], &ends[..]].concat());
    assert!(!stderr(&whole).contains("warning"), "{}", stderr(&whole));
    let out = prm(&[&["query", &s(&bad)], &ends[..]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let e = stderr(&out);
    assert!(
        e.starts_with("prm: warning: ") && e.contains("bad.roadmap: the saved landmark table"),
        "{e}"
    );
    let path = |o: &std::process::Output| {
        stdout(o)
            .lines()
            .find(|l| l.starts_with("path"))
            .map(str::to_owned)
    };
    assert_eq!(path(&out), path(&whole));
    let json = prm(&[&["query", &s(&bad), "--json"], &ends[..]].concat());
    let warning = json_of(stderr(&json).trim());
    assert!(
        warning["warning"]
            .as_str()
            .unwrap()
            .contains("landmark table")
    );
}

/// Killing `prm build` at any moment leaves the old file or the new one, never a broken one,
/// and no leftover that looks like a roadmap.
#[test]
fn killed_build_leaves_the_old_or_the_new_file() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "big.roadmap",
        &["--samples", "50"],
    );
    let old_nodes = Roadmap::load(&f).unwrap().roadmap.node_count();
    let mut saw_new = false;
    for delay in [30u64, 150, 400, 800, 1100, 1250, 1400, 1600] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_prm"))
            .args([
                "build",
                "scenes/narrow-passage.toml",
                "--samples",
                "100000",
                "-o",
                &s(&f),
            ])
            .current_dir(root())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(delay));
        let _ = child.kill();
        let _ = child.wait();
        let loaded = Roadmap::load(&f).unwrap_or_else(|e| panic!("after {delay} ms: {e}"));
        let n = loaded.roadmap.node_count();
        assert!(
            n == old_nodes || n >= 100_000,
            "after {delay} ms: {n} nodes"
        );
        saw_new |= n >= 100_000;
        for e in std::fs::read_dir(dir.path()).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(
                name == "big.roadmap" || (name.starts_with('.') && name.ends_with(".tmp")),
                "leftover {name}"
            );
        }
    }
    let _ = saw_new;
}

/// Issue 4: "removed obstacles free previously invalid edges again" — the candidate edges a
/// wall rejected at build time are kept, and freed when the wall is removed.
#[test]
fn issue_4_removing_an_obstacle_frees_rejected_edges() {
    let dir = tmp();
    let walled = dir.path().join("walled.toml");
    let open = dir.path().join("open.toml");
    let scene = |wall: &str| {
        format!(
            "name = \"wall\"\n[robot]\nkind = \"point\"\nbounds = [[0.0, 10.0], [0.0, 10.0]]\n{wall}[query]\nstart = [1.0, 5.0]\ngoal = [9.0, 5.0]\n"
        )
    };
    std::fs::write(
        &walled,
        scene("[[obstacles]]\nshape = \"box\"\nmin = [4.9, 0.0]\nmax = [5.1, 10.0]\n"),
    )
    .unwrap();
    std::fs::write(&open, scene("")).unwrap();
    let f = dir.path().join("wall.roadmap");
    let out = prm(&["build", &s(&walled), "--samples", "300", "-o", &s(&f)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let before = json_of(&stdout(&prm(&["info", &s(&f), "--json"])));
    assert!(
        before["components"].as_u64().unwrap() >= 2,
        "the wall splits the roadmap"
    );
    assert!(before["edges_by_state"]["invalid"].as_u64().unwrap() > 0);
    let up = prm(&["update", &s(&f), "--scene", &s(&open), "--json"]);
    assert_eq!(up.status.code(), Some(0), "{}", stderr(&up));
    let after = json_of(&stdout(&prm(&["info", &s(&f), "--json"])));
    assert_eq!(
        after["edges_by_state"]["invalid"], 0,
        "every edge is free now"
    );
    assert_eq!(after["components"], 1);
    let q = query(&f, &["--json"]);
    assert_eq!(q.status.code(), Some(0), "{}", stderr(&q));
}

/// `prm build --index` saves the query index with the roadmap: `prm query` searches it from
/// the first query (same paths as without) and says it was saved; a declined index is saved
/// as a decision too; `--extend` drops it unless asked again.
#[test]
fn build_index_is_saved_and_used() {
    let dir = tmp();
    let (f, built) = build_output(
        &dir,
        "scenes/maze.toml",
        "maze.roadmap",
        &["--samples", "3000", "--index"],
    );
    assert!(
        stdout(&built).contains("index      contraction hierarchy with"),
        "{}",
        stdout(&built)
    );
    let q = query(&f, &["--no-smooth"]);
    assert_eq!(q.status.code(), Some(0), "{}", stderr(&q));
    assert!(
        stdout(&q).contains("saved with the roadmap; queries search it"),
        "{}",
        stdout(&q)
    );
    let plain = build(
        &dir,
        "scenes/maze.toml",
        "plain.roadmap",
        &["--samples", "3000"],
    );
    let csv = "scenes/maze-queries.csv";
    let batch = |file: &PathBuf| query(file, &["--queries", csv, "--no-smooth", "--json"]);
    let (a, b) = (batch(&plain), batch(&f));
    let (la, lb) = (path_lengths(&a), path_lengths(&b));
    assert_eq!(la.len(), 200);
    for (x, y) in la.iter().zip(&lb) {
        assert!((x - y).abs() <= 1e-9 * x, "{x} vs {y}");
    }
    let summary = json_of(&stderr(&b));
    assert_eq!(summary["index_loaded"], true);
    assert!(summary["index_shortcuts"].as_u64().unwrap() > 0);
    assert!(summary["index_ms"].is_null());
    assert!(json_of(&stderr(&a))["index_shortcuts"].is_null());
    let info = |file: &PathBuf| {
        json_of(&stdout(&prm(&["info", &s(file), "--json"])))["query_index"].clone()
    };
    assert_eq!(info(&f)["made"], true);
    assert_eq!(info(&f)["shortcuts"], summary["index_shortcuts"]);
    assert!(info(&plain).is_null());

    // a small 7-D arm roadmap: the index does not pay; the decision is saved and reported
    let (arm, built) = build_output(
        &dir,
        "scenes/arm7.toml",
        "arm7.roadmap",
        &["--samples", "300", "--index", "--json"],
    );
    let v = json_of(&stdout(&built));
    assert!(v["index_declined"].is_string(), "{v}");
    assert_eq!(info(&arm)["made"], false);
    let q = query(&arm, &["--index", "--no-smooth"]);
    assert!(
        stdout(&q).contains("index      declined when the roadmap was saved"),
        "{}",
        stdout(&q)
    );

    // growing drops the saved index
    let grown = prm(&["build", "--extend", &s(&f), "--samples", "200"]);
    assert_eq!(grown.status.code(), Some(0), "{}", stderr(&grown));
    let q = query(&f, &["--no-smooth"]);
    assert!(!stdout(&q).contains("index "), "{}", stdout(&q));
}

/// Runs `prm` with its standard output closed before it prints (`| head -0`) or on a full
/// device: it must neither panic nor lose the file it saves.
fn with_stdout(args: &[&str], stdout: std::process::Stdio) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_prm"))
        .args(args)
        .current_dir(root())
        .stdout(stdout)
        .stderr(std::process::Stdio::piped())
        .output()
        .expect("the prm binary runs")
}

#[test]
fn closed_or_full_standard_output_is_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let r = build(
        &dir,
        "scenes/maze.toml",
        "np.roadmap",
        &["--samples", "2000"],
    );
    let r = r.to_str().unwrap();
    // a pipe whose reader is gone: the output is dropped, the save still happens
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = with_stdout(&["query", r, "--index", "--save"], writer.into());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert!(stdout(&prm(&["info", r])).contains("contraction hierarchy"));
    // a full device: one sentence, exit 2
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let o = with_stdout(&["info", r], full.into());
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains("cannot write to standard output"),
            "{}",
            stderr(&o)
        );
    }
}

/// A scene change that puts an obstacle on the scene's `[query]` start: the scene still loads
/// for building, revalidating and queries with other ends (the `[query]` is checked where it
/// is used), and the nodes it invalidates are in no component.
#[test]
fn obstacle_on_the_old_start_and_invalid_nodes() {
    let dir = tmp();
    let moved = edited_scene(
        &dir,
        "scenes/narrow-passage.toml",
        "onto-start.toml",
        "center = [3.0, 3.0]",
        "center = [1.0, 1.5]",
    );
    let moved = moved.as_str();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "300"],
    );
    let f = f.to_str().unwrap();
    let u = dir.path().join("u.roadmap");
    let o = prm(&["update", f, "--scene", moved, "-o", u.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("1 -> 1 component,"), "{}", stdout(&o));
    let r = Roadmap::load(&u).unwrap().roadmap;
    assert!(r.invalid_node_count() > 0);
    assert_eq!(r.component_count(), 1);
    assert_eq!(r.components().len(), 1);
    let info = stdout(&prm(&["info", u.to_str().unwrap()]));
    assert!(info.contains("1 component"), "{info}");
    // the scene's own start is refused where it is used, named by its key
    let o = prm(&["plan", moved]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("query.start (1, 1) collides with obstacle 3 'rock-west'"),
        "{}",
        stderr(&o)
    );
    let o = prm(&["plan", moved, "--start", "2,8", "--goal", "9,9"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = prm(&[
        "query", f, "--scene", moved, "--start", "2,8", "--goal", "9,9", "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // the JSON counts the usable edges, as the text does
    let v = json_of(&stdout(&o));
    let c = r.edge_state_counts();
    assert_eq!(v["roadmap"]["edges"], c.valid + c.unchecked);
    assert_eq!(v["roadmap"]["components"], 1);
    // every node, and the invalid ones apart (the text says "N nodes (M invalid)")
    assert_eq!(v["roadmap"]["nodes"], r.node_count());
    assert_eq!(v["roadmap"]["invalid_nodes"], r.invalid_node_count());
    // in a batch, a query whose start is now in the obstacle does not stop the others
    let q = dir.path().join("q.csv");
    std::fs::write(&q, "1,1,9,9\n\"2\",\"8\",\"9\",\"9\"\n").unwrap();
    let o = prm(&[
        "query",
        f,
        "--scene",
        moved,
        "--queries",
        q.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let out = stdout(&o);
    assert!(
        out.contains("line 1: invalid: start (1, 1) collides"),
        "{out}"
    );
    assert!(out.contains("line 2: found"), "{out}");
    assert!(
        out.contains("2 queries: 1 solved, 0 unsolved, 1 invalid"),
        "{out}"
    );
    // the reason once, on its line: stderr names the line
    assert_eq!(
        stderr(&o),
        format!(
            "prm: {}: 1 of 2 queries could not be answered (the others were asked), the first on line 1\n",
            q.display()
        )
    );
    // with --json, the lines' objects and the summary's counts say it all
    let o = prm(&[
        "query",
        f,
        "--scene",
        moved,
        "--queries",
        q.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert_eq!(json_of(&err)["invalid"], 1, "{err}");
    assert!(
        stdout(&o).contains("\"status\":\"invalid\""),
        "{}",
        stdout(&o)
    );
}

/// `-o` naming the command's own scene is refused and the scene is left as it was.
#[test]
fn output_over_the_input_scene_is_refused() {
    let dir = tmp();
    let scene = dir.path().join("s.toml");
    std::fs::copy(root().join("scenes/narrow-passage.toml"), &scene).unwrap();
    let before = std::fs::read(&scene).unwrap();
    let s = scene.to_str().unwrap();
    let o = prm(&["build", s, "--samples", "100", "-o", s]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("it is an input of this command"),
        "{}",
        stderr(&o)
    );
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "r.roadmap",
        &["--samples", "100"],
    );
    let o = prm(&["update", f.to_str().unwrap(), "--scene", s, "-o", s]);
    assert_eq!(o.status.code(), Some(2));
    let o = prm(&["plan", s, "--samples", "100", "-o", s]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(&scene).unwrap(), before);
}

/// Nodes left outside tighter bounds are invalid though collision-free: growing the roadmap
/// afterwards gives them no edge (every edge at an invalid node stays invalid), so they stay
/// out of every component and the counts agree everywhere.
#[test]
fn invalid_nodes_get_no_edges_when_the_roadmap_grows() {
    let dir = tmp();
    let tight = edited_scene(
        &dir,
        "scenes/narrow-passage.toml",
        "tight.toml",
        "bounds = [[0.0, 10.0], [0.0, 10.0]]",
        "bounds = [[0.0, 10.0], [0.0, 8.0]]",
    );
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "400"],
    );
    let f = f.to_str().unwrap();
    let o = prm(&["update", f, "--scene", &tight]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = prm(&["build", "--extend", f, "--samples", "400", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let said = json_of(&stdout(&o))["components"].as_u64().unwrap();
    let r = Roadmap::load(Path::new(f)).unwrap().roadmap;
    assert!(r.invalid_node_count() > 10, "{}", r.invalid_node_count());
    for (e, (a, b, _)) in r.edges().enumerate() {
        let at_invalid = [a, b]
            .iter()
            .any(|&v| r.node_state(v) == Some(prm_core::NodeState::Invalid));
        if at_invalid {
            assert_eq!(
                r.edge_state(e),
                Some(prm_core::EdgeState::Invalid),
                "edge {e}"
            );
        }
    }
    assert_eq!(r.component_count(), r.components().len());
    assert_eq!(said as usize, r.component_count());
    let info = stdout(&prm(&["info", f]));
    assert!(
        info.contains(&format!(" {} component", r.component_count())),
        "{info}"
    );
}

/// A copy of shipped scene `scene` in `dir` (as `name`) with `from` replaced by `to` (which
/// must occur), for a changed scene.
fn edited_scene(dir: &tempfile::TempDir, scene: &str, name: &str, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(root().join(scene)).unwrap();
    assert!(text.contains(from), "{from:?} not in {scene}");
    let path = dir.path().join(name);
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path.display().to_string()
}

/// A build stopped before its first node writes nothing (a good file stays) and exits 1; an
/// output folder where no file can be made is refused before the work.
#[test]
fn an_empty_build_keeps_the_old_file_and_unwritable_folders_are_found_first() {
    let dir = tempfile::tempdir().unwrap();
    let good = build(
        &dir,
        "scenes/maze.toml",
        "good.roadmap",
        &["--samples", "300"],
    );
    let before = std::fs::read(&good).unwrap();
    let g = good.display().to_string();
    let o = prm(&[
        "build",
        "scenes/maze.toml",
        "--samples",
        "10000",
        "--timeout",
        "0.000001",
        "-o",
        &g,
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the build stopped before its first node (the time limit was reached)"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(&good).unwrap(), before);
    if Path::new("/proc").is_dir() {
        let o = prm(&[
            "build",
            "scenes/maze.toml",
            "--samples",
            "300",
            "-o",
            "/proc/x.roadmap",
        ]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("-o /proc/x.roadmap: no file can be made in the folder /proc"),
            "{}",
            stderr(&o)
        );
    }
}

/// From the eleventh-session black-box review of the planning commands.
#[test]
fn review_eleven_planning_inputs() {
    let dir = tmp();
    let fails = |args: &[&str], needle: &str| {
        let o = prm(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(needle), "{args:?}: expected '{needle}' in '{e}'");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    };
    // a resolution as large as the space checks nothing between the ends; one too fine
    // would take years per motion
    fails(
        &[
            "plan",
            "scenes/arm2.toml",
            "--resolution",
            "100",
            "--edge-check",
            "sampled",
        ],
        "--resolution: resolution is 100, but it must be below the space's diagonal",
    );
    fails(
        &["plan", "scenes/arm2.toml", "--resolution", "1e-300"],
        "resolution is 1e-300",
    );
    let scene = dir.path().join("coarse.toml");
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0, 1], [0, 1]]\n[planner]\nresolution = 2\n",
    )
    .unwrap();
    fails(
        &[
            "plan",
            &s(&scene),
            "--start",
            "0.1,0.1",
            "--goal",
            "0.9,0.9",
        ],
        "planner.resolution is 2, but it must be below the diagonal of robot.bounds",
    );
    // names are shown in one-line messages
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0, 10], [0, 10]]\n[[obstacles]]\nshape = \"circle\"\nname = \"two\\nlines\\u001b[31m\"\ncenter = [5, 5]\nradius = 1\n",
    )
    .unwrap();
    fails(
        &["plan", &s(&scene), "--start", "5,5", "--goal", "9,9"],
        "obstacles[0].name contains a control character",
    );
    // a scene's timeout of inf is no limit, as --timeout inf is
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0, 10], [0, 10]]\n[planner]\nsamples = 200\ntimeout = inf\n",
    )
    .unwrap();
    let o = prm(&["plan", &s(&scene), "--start", "1,1", "--goal", "9,9"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // a scene's sample count is named as the scene file's key, not as a flag (the most a
    // roadmap takes, 2^31 - 1, fits no machine's memory)
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0, 10], [0, 10]]\n[planner]\nsamples = 2147483647\n",
    )
    .unwrap();
    if std::fs::read_to_string("/proc/meminfo").is_ok() {
        fails(
            &["plan", &s(&scene), "--start", "1,1", "--goal", "9,9"],
            &format!("{}: planner.samples 2147483647 with", s(&scene)),
        );
    }
    // and one above that is refused when the scene is loaded, by any command, at its line
    std::fs::write(
        &scene,
        "[robot]\nkind = \"point\"\nbounds = [[0, 10], [0, 10]]\n[planner]\nsamples = 1000000000000\n",
    )
    .unwrap();
    let too_many = format!(
        "{}:5:11: planner.samples: invalid value: integer `1000000000000`, expected a whole number from 1 to 2147483647",
        s(&scene)
    );
    let picture = dir.path().join("scene.svg");
    for args in [
        vec!["plan", &s(&scene), "--start", "1,1", "--goal", "9,9"],
        vec!["render", &s(&scene), "-o", &s(&picture)],
    ] {
        fails(&args, &too_many);
    }
    assert!(!picture.exists());
    // --extend keeps the resolution and edge check its edges were made with
    let f = build(&dir, "scenes/arm2.toml", "a.roadmap", &["--samples", "200"]);
    for (flag, value, needle) in [
        (
            "--resolution",
            "0.3",
            "--resolution 0.3 differs from the roadmap's 0.01",
        ),
        (
            "--edge-check",
            "sampled",
            "--edge-check sampled differs from the roadmap's certified",
        ),
    ] {
        fails(
            &["build", "--extend", &s(&f), flag, value, "--samples", "100"],
            needle,
        );
    }
    let same = prm(&[
        "build",
        "--extend",
        &s(&f),
        "--resolution",
        "0.01",
        "--edge-check",
        "certified",
        "--samples",
        "100",
    ]);
    assert_eq!(same.status.code(), Some(0), "{}", stderr(&same));
    // a corrupted length field is corruption, not truncation
    let mut bytes = std::fs::read(&f).unwrap();
    bytes[20] = 0x7f;
    let bad = dir.path().join("bad.roadmap");
    std::fs::write(&bad, &bytes).unwrap();
    fails(&["info", &s(&bad)], "the header checksum does not match");
    // an end given by a flag is named by the flag
    fails(
        &["plan", "scenes/narrow-passage.toml", "--start", "1e13,1"],
        "--start: start coordinate 1 is 10000000000000, outside its bounds [0, 10] (scene of scenes/narrow-passage.toml)",
    );
    // the thread cap, said once
    let o = prm(&["plan", "scenes/narrow-passage.toml", "--threads", "100000"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("(the larger of 64 and 4 per core;"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_changed_scene_counts_the_valid_nodes_and_their_components() {
    // a block over the start region: nodes under it become invalid, and the no-path reason
    // counts components as the roadmap line does (not one per invalid node)
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "n.roadmap",
        &["--samples", "600"],
    );
    let scene = std::fs::read_to_string(root().join("scenes/narrow-passage.toml")).unwrap();
    let changed = dir.path().join("changed.toml");
    let blocked = scene.replacen(
        "[[obstacles]]",
        "[[obstacles]]\nshape = \"box\"\nname = \"block\"\nmin = [4.0, 0.0]\nmax = [6.0, 10.0]\n\n[[obstacles]]",
        1,
    );
    std::fs::write(&changed, blocked).unwrap();
    let o = query(&f, &["--scene", &s(&changed), "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json_of(&stdout(&o));
    let reason = v["reason"].as_str().unwrap();
    let components = v["roadmap"]["components"].as_u64().unwrap();
    assert!(
        reason.contains(&format!(", {components} components)")),
        "{reason} against {v}"
    );
}

/// From the re-review of the eleventh session's fixes.
#[test]
fn review_eleven_second_round() {
    let dir = tmp();
    // an arm whose joint ranges are far from radians' scale gets a default resolution in range
    let tiny = dir.path().join("tiny.toml");
    std::fs::write(
        &tiny,
        "[robot]\nkind = \"planar-arm\"\nlinks = [0.001]\nbounds = [[0.0, 0.005]]\n",
    )
    .unwrap();
    let o = prm(&["ik", &s(&tiny), "--pose", "0.001,0"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // a roadmap's resolution that does not fit a new scene is named as the roadmap's
    let coarse = build(
        &dir,
        "scenes/arm2.toml",
        "coarse.roadmap",
        &[
            "--samples",
            "100",
            "--resolution",
            "5",
            "--edge-check",
            "sampled",
        ],
    );
    let arm2 = std::fs::read_to_string(root().join("scenes/arm2.toml")).unwrap();
    let small = dir.path().join("small.toml");
    let bounds_line = arm2
        .lines()
        .find(|l| l.trim_start().starts_with("bounds"))
        .unwrap()
        .to_string();
    std::fs::write(
        &small,
        arm2.replace(&bounds_line, "bounds = [[-1.0, 1.0], [-1.0, 1.0]]"),
    )
    .unwrap();
    let o = query(
        &coarse,
        &[
            "--scene",
            &s(&small),
            "--start",
            "0,0.5",
            "--goal",
            "0.5,0.5",
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the roadmap's resolution 5 does not fit the scene"),
        "{}",
        stderr(&o)
    );
    // --extend of a point-robot roadmap: the edge check does not apply to it
    let np = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "100"],
    );
    let o = prm(&[
        "build",
        "--extend",
        &s(&np),
        "--samples",
        "10",
        "--edge-check",
        "sampled",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // update's text counts edges as info does
    let out = dir.path().join("u.roadmap");
    let o = prm(&[
        "update",
        &s(&coarse),
        "--scene",
        "scenes/arm2.toml",
        "-o",
        &s(&out),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let info = json_of(&stdout(&prm(&["info", &s(&out), "--json"])));
    let text = stdout(&o);
    assert!(
        text.contains(&format!("{} edges (+ ", info["edges"])),
        "{text} against {info}"
    );
}

#[test]
fn query_save_leaves_the_file_alone_when_a_query_cannot_be_asked() {
    let dir = tempfile::tempdir().unwrap();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "300"],
    );
    let before = std::fs::read(&f).unwrap();
    // line 2's start lies in the wall: exit 2, and --save (with --index, which would
    // change the file) writes nothing
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "1,1,9,9\n5,1,9,9\n").unwrap();
    let o = query(&f, &["--queries", &s(&bad), "--index", "--save"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("; the roadmap was not saved"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(&f).unwrap(), before);
    // a single query that cannot be asked: the same
    let o = query(&f, &["--start", "5,1", "--index", "--save"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(std::fs::read(&f).unwrap(), before);
    // every query asked: saved, and said so in text and JSON
    let good = dir.path().join("good.csv");
    std::fs::write(&good, "1,1,9,9\n2,2,8,8\n").unwrap();
    let o = query(&f, &["--queries", &s(&good), "--index", "--save"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains(&format!("saved      {}", f.display())),
        "{}",
        stdout(&o)
    );
    assert_ne!(std::fs::read(&f).unwrap(), before);
    let o = query(&f, &["--queries", &s(&good), "--save", "--json"]);
    let summary = json_of(&stderr(&o));
    assert_eq!(summary["saved"], s(&f).as_str());
    assert_eq!(summary["index_loaded"], true);
    let o = query(&f, &["--json"]);
    assert!(json_of(&stdout(&o))["saved"].is_null());
    let o = query(&f, &["--start", "5,1", "--save"]);
    assert!(
        stderr(&o).ends_with("; the roadmap was not saved\n"),
        "{}",
        stderr(&o)
    );
    // a lazy roadmap whose queries check edges makes the index stale: saved without it,
    // and said so
    let lazy = build(
        &dir,
        "scenes/maze.toml",
        "lz.roadmap",
        &["--samples", "2000", "--lazy"],
    );
    let o = query(
        &lazy,
        &[
            "--queries",
            "scenes/maze-queries.csv",
            "--index",
            "--save",
            "--no-smooth",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("without the query index, which no longer fits its edges")
            && out.contains("index      dropped: the edges these queries checked"),
        "{out}"
    );
    let info = stdout(&prm(&["info", &s(&lazy)]));
    assert!(info.contains("index      none"), "{info}");
    // the same with the index saved by build: loaded, then dropped (it said loaded and not
    // dropped before)
    let lazy = build(
        &dir,
        "scenes/maze.toml",
        "lzi.roadmap",
        &["--samples", "2000", "--lazy", "--index"],
    );
    let o = query(
        &lazy,
        &[
            "--queries",
            "scenes/maze-queries.csv",
            "--save",
            "--no-smooth",
            "--json",
        ],
    );
    let summary = json_of(stderr(&o).trim());
    assert_eq!(summary["index_loaded"], true, "{summary}");
    assert_eq!(summary["index_dropped"], true, "{summary}");
    // a revalidation that changes edges leaves a saved index out, and says so
    let indexed = build(
        &dir,
        "scenes/maze.toml",
        "npi.roadmap",
        &["--samples", "1000", "--index"],
    );
    let moved = dir.path().join("moved.toml");
    let text = std::fs::read_to_string(root().join("scenes/maze.toml")).unwrap();
    std::fs::write(&moved, text.replace("min = [1.4, 3.9]", "min = [1.2, 3.9]")).unwrap();
    assert_ne!(std::fs::read_to_string(&moved).unwrap(), text);
    let o = query(&indexed, &["--scene", &s(&moved), "--no-smooth"]);
    assert!(
        stdout(&o).contains("the saved index no longer fits the revalidated edges"),
        "{}",
        stdout(&o)
    );
}

/// Counts of one are singular in the summaries (`1 edge`, `1 motion`; they said `1 edges`).
#[test]
fn counts_of_one_are_singular() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "two.roadmap",
        &["--samples", "2", "--k", "1"],
    );
    let info = stdout(&prm(&["info", &s(&f)]));
    assert!(info.contains(", 1 edge (+ 1 invalid)"), "{info}");
    // the connection strategy is shown (a forest could not be told from a graph)
    assert!(info.contains(", connect graph, "), "{info}");
    let forest = build(
        &dir,
        "scenes/narrow-passage.toml",
        "forest.roadmap",
        &["--samples", "50", "--connect", "forest"],
    );
    let j = json_of(&stdout(&prm(&["info", &s(&forest), "--json"])));
    assert_eq!(j["connect"], "forest");
    let o = query(&f, &["--start", "1,1", "--goal", "1.1,1"]);
    let out = stdout(&o);
    assert!(
        out.contains(", 1 edge (+ 1 invalid)") && out.contains(", 1 motion"),
        "{out}"
    );
}

/// A batch where no query could be answered reports no query time (it said 0.000 ms), and an
/// output name ending with a separator is refused before the work (it failed after it).
#[test]
fn no_time_without_answers_and_folder_names_refused() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "100"],
    );
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "5,1,9,9\n5.05,2,9,9\n").unwrap();
    let o = query(&f, &["--queries", &s(&bad)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stdout(&o).contains("no query time (none answered)"),
        "{}",
        stdout(&o)
    );
    let o = query(&f, &["--queries", &s(&bad), "--json"]);
    let summary = json_of(stderr(&o).lines().next().unwrap());
    assert!(summary["median_query_ms"].is_null(), "{summary}");
    assert!(summary["worst_query_ms"].is_null(), "{summary}");
    let sub = format!(
        "{}{}",
        dir.path().join("nosuch").display(),
        std::path::MAIN_SEPARATOR
    );
    let o = prm(&[
        "build",
        "scenes/narrow-passage.toml",
        "--samples",
        "100",
        "-o",
        &sub,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("it names a folder"), "{}", stderr(&o));
}

/// A roadmap input that is not a regular file is refused before it is read, in one sentence
/// naming it: a pipe blocked `query`, `info`, `render --roadmap` and `build --extend`, and
/// `/dev/zero` was read without end. A large file that is not a roadmap is refused after its
/// first bytes (a sparse 3 GB file was read whole first, 15 s and 3 GB of memory).
#[cfg(unix)]
#[test]
fn roadmap_inputs_that_are_not_regular_files_are_refused_before_reading() {
    let dir = tmp();
    let fifo = dir.path().join("ff");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|st| st.success());
    let svg = s(&dir.path().join("r.svg"));
    let mut inputs = vec![
        std::path::PathBuf::from("/dev/zero"),
        dir.path().to_path_buf(),
    ];
    if made {
        inputs.push(fifo);
    }
    for input in &inputs {
        let f = s(input);
        let runs: [Vec<&str>; 4] = [
            vec!["query", &f],
            vec!["info", &f],
            vec!["render", "--roadmap", &f, "-o", &svg],
            vec!["build", "--extend", &f, "--samples", "10"],
        ];
        for args in &runs {
            // (a test that hangs is a failure too: the pipe has no writer)
            let out = prm(args);
            assert_eq!(out.status.code(), Some(2), "{args:?}");
            let e = stderr(&out);
            assert!(
                e.contains(&f) && e.contains("it exists and is not a regular file"),
                "{args:?}: {e}"
            );
            assert_eq!(e.trim().lines().count(), 1, "{e}");
        }
    }
    let sparse = dir.path().join("sparse.rm");
    let file = std::fs::File::create(&sparse).unwrap();
    if file.set_len(3 << 30).is_ok() {
        let t = std::time::Instant::now();
        let out = prm(&["query", &s(&sparse)]);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            stderr(&out).contains("not a prm roadmap"),
            "{}",
            stderr(&out)
        );
        assert!(t.elapsed().as_secs() < 5, "{:?}", t.elapsed());
    }
}

/// A roadmap output never replaces a file that is not a prm roadmap (`prm build s.toml -o
/// other.toml` overwrote other.toml with binary data): `build -o`, `--extend -o` and `update
/// -o` refuse it in one sentence, exit 2, before the work; a roadmap or an empty file is
/// replaced.
#[test]
fn roadmap_outputs_replace_only_roadmaps() {
    let dir = tmp();
    let scene = "scenes/narrow-passage.toml";
    let rm = build(&dir, scene, "np.roadmap", &["--samples", "100"]);
    let other = dir.path().join("other.toml");
    let text = std::fs::read_to_string(root().join(scene)).unwrap();
    std::fs::write(&other, &text).unwrap();
    let o = s(&other);
    let r = s(&rm);
    let runs: [Vec<&str>; 3] = [
        // (a budget that would take long: refused before the work)
        vec!["build", scene, "--samples", "2000000", "-o", &o],
        vec!["build", "--extend", &r, "--samples", "2000000", "-o", &o],
        vec!["update", &r, "--scene", scene, "-o", &o],
    ];
    for args in &runs {
        let t = std::time::Instant::now();
        let out = prm(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let e = stderr(&out);
        assert!(
            e.contains(&o) && e.contains("is not a prm roadmap") && e.contains("not replaced"),
            "{args:?}: {e}"
        );
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(t.elapsed().as_secs() < 20, "{args:?}: {:?}", t.elapsed());
        assert_eq!(std::fs::read_to_string(&other).unwrap(), text);
    }
    // a roadmap and an empty file are replaced
    let empty = dir.path().join("empty.roadmap");
    std::fs::write(&empty, b"").unwrap();
    for target in [&rm, &empty] {
        let out = prm(&["build", scene, "--samples", "50", "-o", &s(target)]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    }
    let out = prm(&["update", &s(&rm), "--scene", scene, "-o", &s(&empty)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

/// A roadmap file with the sections of the given kinds replaced, its layout and checksums
/// made right again (a forged file, as the black-box review's scripts make them).
fn with_sections(bytes: &[u8], replace: &[(u32, Vec<u8>)]) -> Vec<u8> {
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    let u64_at = |i: usize| u64::from_le_bytes(bytes[i..i + 8].try_into().unwrap());
    let count = u32_at(12) as usize;
    let sections: Vec<(u32, Vec<u8>)> = (0..count)
        .map(|i| {
            let at = 64 + i * 32;
            let (kind, off, len) = (
                u32_at(at),
                u64_at(at + 8) as usize,
                u64_at(at + 16) as usize,
            );
            let data = replace
                .iter()
                .find(|(k, _)| *k == kind)
                .map_or_else(|| bytes[off..off + len].to_vec(), |(_, d)| d.clone());
            (kind, data)
        })
        .collect();
    let table_end = 64 + count * 32;
    let total = table_end + sections.iter().map(|s| s.1.len()).sum::<usize>();
    let mut out = bytes[..64].to_vec();
    out[16..24].copy_from_slice(&(total as u64).to_le_bytes());
    let mut offset = table_end;
    for (kind, data) in &sections {
        out.extend_from_slice(&kind.to_le_bytes());
        out.extend_from_slice(&0u32.to_le_bytes());
        out.extend_from_slice(&(offset as u64).to_le_bytes());
        out.extend_from_slice(&(data.len() as u64).to_le_bytes());
        out.extend_from_slice(&prm_core::roadmap::io::xxh64(data).to_le_bytes());
        offset += data.len();
    }
    for (_, data) in &sections {
        out.extend_from_slice(data);
    }
    let mut head = out[..48].to_vec();
    head.extend_from_slice(&out[64..table_end]);
    let sum = prm_core::roadmap::io::xxh64(&head);
    out[48..56].copy_from_slice(&sum.to_le_bytes());
    out
}

/// The bytes of the section of `kind` in a roadmap file.
fn section_of(bytes: &[u8], kind: u32) -> Vec<u8> {
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    let u64_at = |i: usize| u64::from_le_bytes(bytes[i..i + 8].try_into().unwrap());
    let at = (0..u32_at(12) as usize)
        .map(|i| 64 + i * 32)
        .find(|&at| u32_at(at) == kind)
        .unwrap();
    let (off, len) = (u64_at(at + 8) as usize, u64_at(at + 16) as usize);
    bytes[off..off + len].to_vec()
}

/// Forged files with valid checksums that loading can tell are inconsistent: usable nodes
/// outside the embedded scene's bounds and edge weights that are not the edges' lengths are
/// refused naming the node or edge (they were used: paths outside the bounds, longer paths);
/// a landmark table with a scaled step is left out with the warning of a damaged cache (it
/// gave a path longer than the shortest).
#[test]
fn forged_files_that_are_inconsistent_are_caught() {
    let dir = tmp();
    let rm = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "300"],
    );
    let good = std::fs::read(&rm).unwrap();
    let want = query(&rm, &["--json", "--no-smooth"]);
    assert_eq!(want.status.code(), Some(0), "{}", stderr(&want));
    let want = json_of(&stdout(&want));
    let scene = String::from_utf8(section_of(&good, 3)).unwrap();
    let shrunk = scene.replacen("10.0]]", "6.0]]", 1);
    assert_ne!(shrunk, scene);
    let weights = section_of(&good, 9);
    let landmarks = {
        let mut l = section_of(&good, 12);
        let step = f64::from_le_bytes(l[24..32].try_into().unwrap());
        l[24..32].copy_from_slice(&(step * 50.0).to_le_bytes());
        l
    };
    let cases = [
        (
            "bounds.roadmap",
            (3, shrunk.into_bytes()),
            "lies outside the bounds",
        ),
        (
            "zero.roadmap",
            (9, vec![0; weights.len()]),
            "edge 0 has weight 0",
        ),
    ];
    for (name, section, words) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, with_sections(&good, &[section])).unwrap();
        for args in [
            vec!["query", &s(&p)[..]],
            vec!["build", "--extend", &s(&p)[..], "--samples", "10"],
        ] {
            let out = prm(&args);
            assert_eq!(out.status.code(), Some(2), "{args:?}");
            let e = stderr(&out);
            assert!(e.contains(name) && e.contains(words), "{args:?}: {e}");
            assert_eq!(e.trim().lines().count(), 1, "{e}");
        }
    }
    let p = dir.path().join("landmarks.roadmap");
    std::fs::write(&p, with_sections(&good, &[(12, landmarks)])).unwrap();
    let out = query(&p, &["--json", "--no-smooth"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("landmark table is damaged"),
        "{}",
        stderr(&out)
    );
    assert_eq!(json_of(&stdout(&out))["path_length"], want["path_length"]);
}

/// Metadata values that are there but wrong are refused in one sentence naming the file and
/// the value in its shortest form (`resolution=1e-300` gave a 500-character message with
/// about 300 zeros, without the file; `resolution=abc` and `edge_check=bogus` were ignored).
#[test]
fn wrong_metadata_values_are_refused_naming_the_file() {
    let dir = tmp();
    let rm = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "100"],
    );
    let good = std::fs::read(&rm).unwrap();
    let cases = [
        ("tiny.roadmap", "resolution=1e-300\n", "resolution=1e-300"),
        (
            "abc.roadmap",
            "resolution=abc\n",
            "resolution=abc, which is not a positive number",
        ),
        (
            "bogus.roadmap",
            "resolution=0.01\nedge_check=bogus\n",
            "edge_check=bogus",
        ),
    ];
    for (name, meta, words) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, with_sections(&good, &[(4, meta.as_bytes().to_vec())])).unwrap();
        for cmd in ["query", "info"] {
            let out = prm(&[cmd, &s(&p)]);
            assert_eq!(out.status.code(), Some(2), "{cmd} {name}");
            let e = stderr(&out);
            assert!(e.contains(&s(&p)) && e.contains(words), "{cmd} {name}: {e}");
            assert!(e.len() < 400 && !e.contains("00000"), "{e}");
            assert_eq!(e.trim().lines().count(), 1, "{e}");
        }
    }
    // the keys are optional: a file without them loads
    let p = dir.path().join("none.roadmap");
    std::fs::write(&p, with_sections(&good, &[(4, Vec::new())])).unwrap();
    let out = prm(&["info", &s(&p)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn info_check_loads_the_whole_file() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "300"],
    );
    let path = f.to_str().unwrap();
    let out = prm(&["info", path, "--check"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("check      the whole file loads"),
        "{}",
        stdout(&out)
    );
    let out = prm(&["info", path, "--json", "--check"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["checked"]["loads"], true);
    // a flipped byte in the edges (past the header): info alone reads the header and says
    // it checked only that; --check refuses the file, as a query does
    let mut bytes = std::fs::read(&f).unwrap();
    let at = bytes.len() / 2;
    bytes[at] ^= 0x55;
    std::fs::write(&f, &bytes).unwrap();
    let out = prm(&["info", path]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("check      header only"),
        "{}",
        stdout(&out)
    );
    let query = prm(&["query", path]);
    let out = prm(&["info", path, "--check"]);
    assert_eq!(out.status.code(), Some(2), "{}", stdout(&out));
    assert_eq!(query.status.code(), Some(2), "{}", stderr(&query));
    assert!(
        stderr(&out).starts_with("prm: cannot load "),
        "{}",
        stderr(&out)
    );
    assert!(stdout(&out).is_empty());
    // with --json: the object says it does not load and why, the sentence is said too
    let out = prm(&["info", path, "--json", "--check"]);
    assert_eq!(out.status.code(), Some(2));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["checked"]["loads"], false);
    let why = v["checked"]["error"].as_str().unwrap();
    assert!(why.starts_with("cannot load "), "{why}");
    assert_eq!(stderr(&out), format!("prm: {why}\n"));
}

/// Many changed obstacles: the sentence of `prm update` and `prm query --scene` names the
/// first five and counts the others; `--json` lists every name.
#[test]
fn many_changed_obstacles_are_named_five_and_counted() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "300"],
    );
    let mut text = std::fs::read_to_string(root().join("scenes/narrow-passage.toml")).unwrap();
    for i in 0..40 {
        let (x, y) = (0.5 + 0.2 * f64::from(i), 1.0 + 0.1 * f64::from(i % 7));
        text += &format!(
            "\n[[obstacles]]\nshape = \"circle\"\nname = \"dot-{i}\"\ncenter = [{x}, {y}]\nradius = 0.01\n"
        );
    }
    let cluttered = dir.path().join("cluttered.toml");
    std::fs::write(&cluttered, text).unwrap();
    let named = "(dot-0, dot-1, dot-2, dot-3, dot-4 and 35 more)";
    let human = query(&f, &["--scene", &s(&cluttered), "--no-smooth"]);
    let line = stdout(&human);
    assert!(
        line.contains(&format!(
            "revalidated against 40 changed obstacles {named}: "
        )),
        "{line}"
    );
    assert!(!line.contains("dot-5"), "{line}");
    let v = json_of(&stdout(&query(
        &f,
        &["--scene", &s(&cluttered), "--json", "--no-smooth"],
    )));
    let names = v["revalidation"]["changed_obstacles"].as_array().unwrap();
    assert_eq!(names.len(), 40, "{v}");
    assert_eq!(names[39], "dot-39");
    let out = dir.path().join("u.roadmap");
    let up = prm(&["update", &s(&f), "--scene", &s(&cluttered), "-o", &s(&out)]);
    assert_eq!(up.status.code(), Some(0), "{}", stderr(&up));
    assert!(stdout(&up).contains(named), "{}", stdout(&up));
    // removing them again names the same five
    let back = prm(&[
        "update",
        &s(&out),
        "--scene",
        "scenes/narrow-passage.toml",
        "-o",
        &s(&out),
    ]);
    assert!(stdout(&back).contains(named), "{}", stdout(&back));
}

/// `prm update` of a lazy roadmap says its unchecked edges with the usable ones they are a
/// part of, not after the invalid ones.
#[test]
fn update_summary_counts_unchecked_edges_among_the_usable() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "lazy.roadmap",
        &["--samples", "300", "--lazy"],
    );
    let f = f.to_str().unwrap();
    let u = dir.path().join("u.roadmap");
    let o = prm(&[
        "update",
        f,
        "--scene",
        "scenes/narrow-passage.toml",
        "-o",
        u.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let c = Roadmap::load(&u).unwrap().roadmap.edge_state_counts();
    assert!(c.unchecked > 0);
    let usable = c.valid + c.unchecked;
    let text = stdout(&o);
    assert!(
        text.contains(&format!(
            "{usable} edges ({} of them unchecked) (+ {} invalid), ",
            c.unchecked, c.invalid
        )),
        "{text}"
    );
}

/// A query without `--scene` warns when the scene file the roadmap was made for has
/// changed since (it answers in the roadmap's own copy); not after `prm update` against the
/// changed file, nor with `--scene`.
#[test]
fn query_warns_when_the_scene_file_changed() {
    let dir = tmp();
    let scene = dir.path().join("np.toml");
    let text = std::fs::read_to_string(root().join("scenes/narrow-passage.toml")).unwrap();
    std::fs::write(&scene, &text).unwrap();
    let f = build(&dir, &s(&scene), "np.roadmap", &["--samples", "300"]);
    let ask = |extra: &[&str]| {
        let mut a = vec!["query", f.to_str().unwrap(), "--no-smooth"];
        a.extend_from_slice(extra);
        prm(&a)
    };
    let out = ask(&[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(stderr(&out), "");
    // a comment or the query changed: the robot, bounds and obstacles are the same
    std::fs::write(&scene, format!("# edited\n{text}")).unwrap();
    assert_eq!(stderr(&ask(&[])), "");
    let moved = text.replacen("center = [3.0, 3.0]", "center = [3.5, 3.0]", 1);
    assert_ne!(moved, text);
    std::fs::write(&scene, &moved).unwrap();
    let canonical = std::fs::canonicalize(&scene).unwrap();
    let c = canonical.display();
    let says = format!(
        "{c} has changed since {} was made for it (its robot, bounds or obstacles differ); the roadmap's own copy of the scene is used: give --scene {c} to revalidate the roadmap against the file",
        f.display()
    );
    let out = ask(&[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(stderr(&out), format!("prm: warning: {says}\n"));
    let out = ask(&["--json"]);
    let warning: Value = serde_json::from_str(stderr(&out).trim()).unwrap();
    assert_eq!(warning["warning"], says.as_str());
    assert_eq!(stderr(&ask(&["--scene", &s(&scene)])), "");
    let up = prm(&["update", f.to_str().unwrap(), "--scene", &s(&scene)]);
    assert_eq!(up.status.code(), Some(0), "{}", stderr(&up));
    assert_eq!(stderr(&ask(&[])), "");
    // a scene file gone says nothing (a roadmap moved to another machine)
    std::fs::write(&scene, &text).unwrap();
    assert!(!stderr(&ask(&[])).is_empty());
    std::fs::remove_file(&scene).unwrap();
    assert_eq!(stderr(&ask(&[])), "");
}

/// A time limit that is not reached grows in rounds: any two such limits give the same
/// file, and no limit another roadmap (as the README's "Reproducible" says).
#[test]
fn limits_not_reached_give_one_roadmap() {
    let dir = tmp();
    let flags = |t: &'static str| -> Vec<&'static str> {
        if t.is_empty() {
            vec!["--samples", "3000"]
        } else {
            vec!["--samples", "3000", "--timeout", t]
        }
    };
    let a = build(
        &dir,
        "scenes/narrow-passage.toml",
        "a.roadmap",
        &flags("1000"),
    );
    let b = build(
        &dir,
        "scenes/narrow-passage.toml",
        "b.roadmap",
        &flags("600"),
    );
    let c = build(&dir, "scenes/narrow-passage.toml", "c.roadmap", &flags(""));
    let (a, b, c) = (
        std::fs::read(a).unwrap(),
        std::fs::read(b).unwrap(),
        std::fs::read(c).unwrap(),
    );
    assert!(a == b, "two limits not reached");
    assert!(a != c, "a limit against none");
}

/// `prm build --json` says what the enhancement did: its own nodes, edges and draws (among
/// the totals), and the components before and after it.
#[test]
fn build_json_reports_the_enhancement() {
    let dir = tmp();
    let (f, out) = build_output(
        &dir,
        "scenes/narrow-passage.toml",
        "e.roadmap",
        &["--samples", "300", "--json"],
    );
    let v = json_of(&stdout(&out));
    let e = &v["enhancement"];
    let added = e["nodes_added"].as_u64().unwrap();
    assert!(added > 0, "{v}");
    assert_eq!(v["nodes"].as_u64().unwrap(), 300 + added, "{v}");
    let drawn = e["samples_drawn"].as_u64().unwrap();
    assert!(
        drawn >= added && drawn < v["samples_drawn"].as_u64().unwrap(),
        "{v}"
    );
    assert!(e["edges_added"].as_u64().unwrap() > 0, "{v}");
    assert_eq!(e["components_after"], v["components"], "{v}");
    assert!(
        e["merges"].is_u64() && e["components_before"].is_u64(),
        "{v}"
    );
    // and so does --extend
    let out = prm(&["build", "--extend", &s(&f), "--samples", "100", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v = json_of(&stdout(&out));
    assert!(v["enhancement"]["nodes_added"].is_u64(), "{v}");
}

/// `prm query --trajectory` times the answer's path as `prm traj path` times the same path
/// (the same file, byte for byte), and writes its plot and page; with `--queries` the
/// timing flags are refused before any work.
#[test]
fn query_times_its_answer_like_traj_path() {
    let dir = tmp();
    let f = build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "400"],
    );
    let (csv, plot, page) = (
        dir.path().join("q.csv"),
        dir.path().join("q.svg"),
        dir.path().join("q.html"),
    );
    let out = query(
        &f,
        &[
            "--trajectory",
            &s(&csv),
            "--vmax",
            "0.5",
            "--amax",
            "1,2",
            "--plot",
            &s(&plot),
            "--html",
            &s(&page),
            "--json",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v = json_of(&stdout(&out));
    assert_eq!(v["status"], "found");
    assert_eq!(v["trajectory"]["rows"], 101);
    assert_eq!(v["trajectory"]["file"], s(&csv));
    assert!(v["trajectory"]["duration_s"].as_f64().unwrap() > 0.0);
    assert!(std::fs::read_to_string(&plot).unwrap().starts_with("<svg"));
    assert!(std::fs::read_to_string(&page).unwrap().contains("<html"));
    // the same path timed by `prm traj path`, from the answer's JSON
    let answer = dir.path().join("answer.json");
    std::fs::write(&answer, stdout(&out)).unwrap();
    let again = dir.path().join("again.csv");
    let t = prm(&[
        "traj",
        "path",
        "--waypoints",
        &s(&answer),
        "--vmax",
        "0.5",
        "--amax",
        "1,2",
        "-o",
        &s(&again),
    ]);
    assert_eq!(t.status.code(), Some(0), "{}", stderr(&t));
    let ours = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(ours, std::fs::read_to_string(&again).unwrap());
    // limits held; from the scene's start to its goal
    let rows = crate::common::csv_rows(&ours);
    for r in &rows {
        assert!(
            r[2].abs() <= 0.5 + 1e-9 && r[5].abs() <= 0.5 + 1e-9,
            "{r:?}"
        );
        assert!(
            r[3].abs() <= 1.0 + 1e-9 && r[6].abs() <= 2.0 + 1e-9,
            "{r:?}"
        );
    }
    assert_eq!((rows[0][1], rows[0][4]), (1.0, 1.0));
    let last = rows.last().unwrap();
    assert!((last[1] - 9.0).abs() < 1e-9 && (last[4] - 9.0).abs() < 1e-9);

    // the human summary says it too
    let human = query(&f, &["--trajectory", &s(&csv), "--traj-dt", "0.25"]);
    assert_eq!(human.status.code(), Some(0), "{}", stderr(&human));
    let text = stdout(&human);
    let line = text.lines().find(|l| l.starts_with("trajectory ")).unwrap();
    assert!(line.contains(&format!("written to {}", s(&csv))), "{text}");
    // and the answer found, when its timing fails (too many rows: known once it is timed),
    // before the reason; with --json in the object
    let none = dir.path().join("none.csv");
    let failed = query(&f, &["--trajectory", &s(&none), "--traj-dt", "1e-9"]);
    assert_eq!(failed.status.code(), Some(2), "{}", stderr(&failed));
    let text = stdout(&failed);
    assert!(
        text.lines()
            .any(|l| l.starts_with("path       ") && l.contains(" waypoints, length ")),
        "{text}"
    );
    assert!(!text.contains("trajectory"), "{text}");
    assert!(
        stderr(&failed).starts_with("prm: --traj-dt 1e-9 would write "),
        "{}",
        stderr(&failed)
    );
    let failed = query(
        &f,
        &["--trajectory", &s(&none), "--traj-dt", "1e-9", "--json"],
    );
    assert_eq!(failed.status.code(), Some(2));
    let v = json_of(&stdout(&failed));
    assert_eq!(v["status"], "found");
    assert!(
        v["trajectory"]["error"]
            .as_str()
            .unwrap()
            .starts_with("--traj-dt 1e-9 would write "),
        "{v}"
    );
    assert_eq!(stderr(&failed), "");
    assert!(!none.exists());

    // a batch: refused at once, naming the flags and the way to time an answer
    let batch = dir.path().join("q.csv.in");
    std::fs::write(&batch, "1,1,9,9\n").unwrap();
    let refused = query(&f, &["--queries", &s(&batch), "--vmax", "2"]);
    assert_eq!(refused.status.code(), Some(2));
    let err = stderr(&refused);
    assert!(
        err.contains("--queries batch") && err.contains("prm traj path --waypoints"),
        "{err}"
    );
    for (flags, needle) in [
        (&["--size", "600x400"][..], "--size needs --plot"),
        (&["--projection", "xy"][..], "--projection needs --html"),
    ] {
        let out = query(&f, flags);
        assert_eq!(out.status.code(), Some(2), "{flags:?}");
        assert!(stderr(&out).contains(needle), "{flags:?}: {}", stderr(&out));
    }
    // and a bad value before any query: no file written
    let none = dir.path().join("none.csv");
    let bad = query(&f, &["--trajectory", &s(&none), "--vmax", "0"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("--vmax is 0"), "{}", stderr(&bad));
    assert!(!none.exists());
}

/// A scene without a name is called by its file, as `prm plan` calls it: in `prm info`'s
/// table (the scene file the roadmap records) and in `prm render`'s note of a changed scene.
#[test]
fn an_unnamed_scene_is_called_by_its_file() {
    let dir = tmp();
    let unnamed = dir.path().join("unnamed.toml");
    let text = std::fs::read_to_string(root().join("scenes/narrow-passage.toml")).unwrap();
    let text = text.replace("name = \"narrow-passage\"", "");
    assert!(!text.contains("name = \"narrow-passage\""));
    std::fs::write(&unnamed, &text).unwrap();
    let plan = prm(&["plan", &s(&unnamed), "--samples", "100"]);
    assert!(
        stdout(&plan).starts_with(&format!("scene      {} (point", s(&unnamed))),
        "{}",
        stdout(&plan)
    );
    let f = build(&dir, &s(&unnamed), "u.roadmap", &["--samples", "100"]);
    let recorded = std::fs::canonicalize(&unnamed).unwrap();
    let info = stdout(&prm(&["info", &s(&f)]));
    assert!(
        info.contains(&format!("\nscene      {} (point, 2 dof, ", s(&recorded))),
        "{info}"
    );
    // (--json keeps null: the scene has no name)
    assert!(json_of(&stdout(&prm(&["info", &s(&f), "--json"])))["scene"].is_null());
    let picture = dir.path().join("u.svg");
    let o = prm(&[
        "render",
        "scenes/maze.toml",
        "--roadmap",
        &s(&f),
        "-o",
        &s(&picture),
    ]);
    assert!(
        stderr(&o).contains(&format!("was built for scene '{}', whose", s(&recorded))),
        "{}",
        stderr(&o)
    );
}
