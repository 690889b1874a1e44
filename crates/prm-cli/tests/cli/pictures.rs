//! Tests of the pictures: `prm plan --picture/--plot/--html` and `prm render`.

use crate::common::{closed_scene, prm, stderr};

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!("{name}=\"");
    let i = tag.find(&key)? + key.len();
    Some(&tag[i..i + tag[i..].find('"')?])
}

#[test]
fn scene_svg_has_markers_edges_and_component_colours() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("closed.toml");
    std::fs::write(&scene, crate::common::closed_scene(150, 300)).unwrap();
    let svg = dir.path().join("closed.svg");
    let out = prm(&[
        "plan",
        scene.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") || text.starts_with("<?xml"));
    assert_eq!(text.matches("class=\"start\"").count(), 1);
    assert_eq!(text.matches("class=\"goal\"").count(), 1);
    assert_eq!(text.matches("class=\"obstacle\"").count(), 2);
    // one node marker per roadmap node; components drawn in distinct colours
    let nodes = v["roadmap"]["nodes"].as_u64().unwrap() as usize;
    assert_eq!(text.matches("class=\"node\"").count(), nodes);
    let groups: Vec<&str> = text
        .match_indices("<g class=\"component\"")
        .map(|(i, _)| &text[i..i + text[i..].find('>').unwrap()])
        .collect();
    let components = v["roadmap"]["components"].as_u64().unwrap() as usize;
    assert!(components >= 2, "the closed scene has two regions");
    assert_eq!(groups.len(), components);
    let mut colours: Vec<&str> = groups
        .iter()
        .map(|g| attr(g, "data-color").unwrap())
        .collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() >= 2.min(components), "{colours:?}");
    // every edge is one "M ... L ..." move in the component paths
    let edges = v["roadmap"]["edges"].as_u64().unwrap() as usize;
    let drawn: usize = text
        .match_indices("class=\"edges\"")
        .map(|(i, _)| {
            let open = text[..i].rfind("<path").unwrap();
            let tag = &text[open..i + text[i..].find("/>").unwrap()];
            attr(tag, "d").map_or(0, |d| d.matches('M').count())
        })
        .sum();
    assert_eq!(drawn, edges);
}

#[test]
fn png_pictures_decode_at_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("plan.png");
    let plot = dir.path().join("traj.png");
    let out = prm(&[
        "plan",
        "scenes/narrow-passage.toml",
        "--picture",
        png.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "--size",
        "640x480",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    for file in [&png, &plot] {
        let img = image::open(file).unwrap();
        assert_eq!(
            (img.width(), img.height()),
            (640, 480),
            "{}",
            file.display()
        );
    }
}

#[test]
fn html_embeds_the_animated_data() {
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("motion.html");
    let csv = dir.path().join("traj.csv");
    let out = prm(&[
        "plan",
        "scenes/arm7.toml",
        "--html",
        html.to_str().unwrap(),
        "--trajectory",
        csv.to_str().unwrap(),
        "--vmax",
        "1",
        "--amax",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let page = std::fs::read_to_string(&html).unwrap();
    for remote in ["src=\"http", "href=\"http", "url(http", "import(", "fetch("] {
        assert!(
            !page.contains(remote),
            "the page must load nothing: {remote}"
        );
    }
    let open = "<script type=\"application/json\" id=\"prm-data\">";
    let start = page.find(open).expect("data tag") + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&page[start..end]).unwrap();
    let times = data["times"].as_array().unwrap();
    let configs = data["configs"].as_array().unwrap();
    assert!(times.len() >= 2);
    assert_eq!(times.len(), configs.len());
    assert_eq!(configs[0].as_array().unwrap().len(), 7);
    assert_eq!(data["robot"]["kind"], "arm");
    // the animation ends where the trajectory file ends
    let last_row: Vec<f64> = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    let t_end = times.last().unwrap().as_f64().unwrap();
    assert!((t_end - last_row[0]).abs() < 1e-9);
    let q_end = configs.last().unwrap().as_array().unwrap();
    for j in 0..7 {
        assert!((q_end[j].as_f64().unwrap() - last_row[1 + 3 * j]).abs() < 1e-9);
    }
}

#[test]
fn render_draws_a_saved_path() {
    let dir = tempfile::tempdir().unwrap();
    let result = dir.path().join("result.json");
    let out = prm(&["plan", "scenes/maze.toml", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    std::fs::write(&result, &out.stdout).unwrap();
    let svg = dir.path().join("maze.svg");
    let out = prm(&[
        "render",
        "scenes/maze.toml",
        "--path",
        result.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text.matches("class=\"smooth-path\"").count(), 1);
    assert!(!stderr(&out).contains("outside"), "{}", stderr(&out));
    // a path that leaves the bounds is drawn, with a note
    let far = dir.path().join("far.json");
    std::fs::write(&far, r#"{"path": [[1, 1], [50, 50]]}"#).unwrap();
    let out = prm(&[
        "render",
        "scenes/maze.toml",
        "--path",
        far.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(
        stderr(&out),
        format!(
            "prm: warning: {}: waypoint 2 (path[1]) is outside the scene's bounds: coordinate 1 is 50, not in [0, 10]; the path is drawn as given\n",
            far.display()
        )
    );
    // a waypoint of the wrong length, counted in words
    let arm1 = dir.path().join("arm1.toml");
    std::fs::write(
        &arm1,
        "[robot]\nkind = \"planar-arm\"\nlinks = [1.0]\nbounds = [[-3.0, 3.0]]\n",
    )
    .unwrap();
    let out = prm(&[
        "render",
        arm1.to_str().unwrap(),
        "--path",
        far.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("path[0] is not a list of 1 number, one per coordinate"),
        "{}",
        stderr(&out)
    );
}

/// A path planned in another scene is drawn, with a warning naming the first segment (or
/// waypoint) in collision, from the scene file or from the one a roadmap embeds.
#[test]
fn render_warns_of_a_path_that_collides_in_its_scene() {
    let dir = tempfile::tempdir().unwrap();
    let result = dir.path().join("np.json");
    let out = prm(&["plan", "scenes/narrow-passage.toml", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    std::fs::write(&result, &out.stdout).unwrap();
    let svg = dir.path().join("maze.svg");
    let (r, o) = (result.to_str().unwrap(), svg.to_str().unwrap());
    let warning = format!(
        "prm: warning: {r}: segment 1 (waypoint 1 to waypoint 2) collides with obstacle 1 'wall-1' (box); the path is drawn as given\n"
    );
    let out = prm(&["render", "scenes/maze.toml", "--path", r, "-o", o]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(stderr(&out), warning);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text.matches("class=\"smooth-path\"").count(), 1);
    let roadmap = dir.path().join("maze.roadmap");
    let m = roadmap.to_str().unwrap();
    let built = prm(&["build", "scenes/maze.toml", "--samples", "200", "-o", m]);
    assert_eq!(built.status.code(), Some(0), "{}", stderr(&built));
    let out = prm(&["render", "--roadmap", m, "--path", r, "-o", o]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(stderr(&out), warning);
    // in its own scene, nothing is said
    let out = prm(&["render", "scenes/narrow-passage.toml", "--path", r, "-o", o]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(stderr(&out), "");
    // a waypoint in an obstacle is named as such
    let inside = dir.path().join("inside.json");
    std::fs::write(&inside, r#"{"path": [[5, 1], [9, 9]]}"#).unwrap();
    let i = inside.to_str().unwrap();
    let out = prm(&["render", "scenes/narrow-passage.toml", "--path", i, "-o", o]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(
        stderr(&out).starts_with(&format!(
            "prm: warning: {i}: waypoint 1 (path[0]) collides with obstacle 1 'wall-lower' (box)"
        )),
        "{}",
        stderr(&out)
    );
}

#[test]
fn bad_picture_requests_exit_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["plan", "scenes/maze.toml", "--svg", "/tmp/x.gif"], "gif"),
        (
            &[
                "plan",
                "scenes/maze.toml",
                "--svg",
                "/tmp/x.svg",
                "--size",
                "10x10",
            ],
            "--size",
        ),
        (
            &[
                "plan",
                "scenes/maze.toml",
                "--svg",
                "/tmp/x.svg",
                "--size",
                "big",
            ],
            "--size",
        ),
        (
            &[
                "plan",
                "scenes/window3d.toml",
                "--svg",
                "/tmp/x.svg",
                "--projection",
                "zz",
            ],
            "--projection",
        ),
        (
            &[
                "render",
                "scenes/maze.toml",
                "--path",
                "/nonexistent.json",
                "-o",
                "/tmp/x.svg",
            ],
            "nonexistent",
        ),
    ];
    for (args, needle) in cases {
        let out = prm(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
    }
}

/// The picture flag is named in messages as it was typed, `--svg` or `--picture` (clap
/// keeps only its canonical name), in prm's own refusals and in clap's.
#[test]
fn the_picture_flag_is_named_as_typed() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.svg");
    let x = x.to_str().unwrap();
    let missing = dir.path().join("nodir/y.svg");
    let missing = missing.to_str().unwrap();
    let np = "scenes/narrow-passage.toml";
    let svg_is = format!("--svg={x}");
    let cases: Vec<(Vec<&str>, String)> = vec![
        (
            vec!["plan", np, "--plot", x, "--svg", x],
            format!("prm: --plot and --svg both name {x}: one would replace the other"),
        ),
        (
            vec!["plan", np, "--plot", x, "--picture", x],
            format!("prm: --plot and --picture both name {x}: one would replace the other"),
        ),
        (
            vec!["plan", np, &svg_is, "--plot", x],
            format!("prm: --plot and --svg both name {x}: one would replace the other"),
        ),
        (
            vec!["plan", np, "--svg", missing],
            format!("prm: --svg {missing}: the folder"),
        ),
        (
            vec!["plan", np, "--svg", x, "--svg", x],
            "prm: the argument '--svg <FILE>' cannot be used multiple times".to_string(),
        ),
        (
            vec!["plan", np, "--picture", x, "--picture", x],
            "prm: the argument '--picture <FILE>' cannot be used multiple times".to_string(),
        ),
    ];
    for (args, needle) in cases {
        let out = prm(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(
            stderr(&out).starts_with(&needle),
            "{args:?}: {}",
            stderr(&out)
        );
        assert!(!std::path::Path::new(x).exists(), "{args:?}");
    }
}

#[test]
fn render_draws_a_saved_roadmap_from_its_embedded_scene() {
    let dir = tempfile::tempdir().unwrap();
    let file = crate::common::build(
        &dir,
        "scenes/narrow-passage.toml",
        "np.roadmap",
        &["--samples", "200"],
    );
    let info = prm(&["info", file.to_str().unwrap(), "--json"]);
    let info: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    let svg = dir.path().join("np.svg");
    let out = prm(&[
        "render",
        "--roadmap",
        file.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).unwrap();
    let nodes = text.matches("class=\"node\"").count() as u64;
    let expected = info["nodes"]
        .as_u64()
        .or_else(|| info["roadmap"]["nodes"].as_u64())
        .expect("prm info --json names the node count");
    assert_eq!(nodes, expected);
    // a scene of another robot is refused
    let out = prm(&[
        "render",
        "scenes/window3d.toml",
        "--roadmap",
        file.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn render_refuses_a_roadmap_of_another_kind_of_robot() {
    // a point's two coordinates and a two-link arm's two joint angles have the same count,
    // not the same meaning
    let dir = tempfile::tempdir().unwrap();
    let rm = dir.path().join("np.roadmap");
    let rms = rm.to_str().unwrap();
    let b = prm(&[
        "build",
        "scenes/narrow-passage.toml",
        "--samples",
        "100",
        "-o",
        rms,
    ]);
    assert_eq!(b.status.code(), Some(0), "{}", stderr(&b));
    let png = dir.path().join("x.png");
    let o = prm(&[
        "render",
        "scenes/arm2.toml",
        "--roadmap",
        rms,
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o)
            .contains("was built for a point robot, but scenes/arm2.toml has a planar-arm robot"),
        "{}",
        stderr(&o)
    );
    assert!(!png.exists());
}

/// The opening tags of the elements of `class` in an SVG text.
fn tags_of<'a>(text: &'a str, class: &str) -> Vec<&'a str> {
    let key = format!("class=\"{class}\"");
    text.match_indices(&key)
        .map(|(i, _)| {
            let open = text[..i].rfind('<').unwrap();
            &text[open..i + text[i..].find('>').unwrap()]
        })
        .collect()
}

/// The number of segments ("M" moves) in the paths of `class`.
fn segments_of(text: &str, class: &str) -> usize {
    tags_of(text, class)
        .iter()
        .map(|tag| attr(tag, "d").map_or(0, |d| d.matches('M').count()))
        .sum()
}

/// `prm info --json` of a roadmap file.
fn info_json(file: &std::path::Path) -> serde_json::Value {
    let out = prm(&["info", file.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Renders a roadmap file into an SVG text.
fn render_roadmap(dir: &tempfile::TempDir, file: &std::path::Path) -> String {
    let svg = dir.path().join("roadmap.svg");
    let out = prm(&[
        "render",
        "--roadmap",
        file.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    std::fs::read_to_string(&svg).unwrap()
}

#[test]
fn render_counts_and_colours_the_real_components_of_a_roadmap_too_big_to_draw_whole() {
    // drawn as its first 20 000 nodes, whose edges among them alone fall apart into hundreds
    // of pieces: the legend and the colours follow the roadmap's own components
    let dir = tempfile::tempdir().unwrap();
    let file = crate::common::build(
        &dir,
        "scenes/narrow-passage.toml",
        "big.roadmap",
        &["--samples", "50000", "--threads", "1"],
    );
    let info = info_json(&file);
    assert_eq!(info["components"], 1, "{info}");
    let text = render_roadmap(&dir, &file);
    let roadmap = tags_of(&text, "roadmap");
    assert_eq!(roadmap.len(), 1);
    assert_eq!(attr(roadmap[0], "data-nodes"), Some("20000"));
    assert_eq!(attr(roadmap[0], "data-components"), Some("1"));
    assert!(
        !text.contains("other components"),
        "{}",
        &text[text.len() - 3000..]
    );
    assert_eq!(tags_of(&text, "component").len(), 1);
    assert_eq!(text.matches("class=\"node\"").count(), 20_000);
}

#[test]
fn render_draws_a_lazy_roadmaps_unchecked_edges_apart_and_never_its_invalid_ones() {
    let dir = tempfile::tempdir().unwrap();
    let file = crate::common::build(
        &dir,
        "scenes/narrow-passage.toml",
        "lazy.roadmap",
        &["--samples", "300", "--lazy"],
    );
    let info = info_json(&file);
    let unchecked = info["edges_by_state"]["unchecked"].as_u64().unwrap() as usize;
    assert!(
        unchecked > 0 && info["edges_by_state"]["valid"] == 0,
        "{info}"
    );
    let text = render_roadmap(&dir, &file);
    // every edge is unchecked: none drawn as a roadmap edge, all dashed apart
    assert_eq!(segments_of(&text, "edges"), 0);
    assert_eq!(segments_of(&text, "unchecked-edges"), unchecked);
    let tag = tags_of(&text, "unchecked-edges");
    assert_eq!(tag.len(), 1);
    assert!(attr(tag[0], "stroke-dasharray").is_some(), "{}", tag[0]);
    assert!(text.contains(">unchecked edges (lazy roadmap)</text>"));
    assert!(
        text.contains(">roadmap, largest component (joined by checked or unchecked edges)</text>")
    );

    // a query checks the edges of its path and saves what it learned: some valid, some
    // invalid (kept for revalidation), the rest still unchecked
    let out = prm(&["query", file.to_str().unwrap(), "--save"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let info = info_json(&file);
    let by_state = &info["edges_by_state"];
    let count = |s: &str| by_state[s].as_u64().unwrap() as usize;
    assert!(count("valid") > 0 && count("invalid") > 0, "{info}");
    let text = render_roadmap(&dir, &file);
    assert_eq!(segments_of(&text, "edges"), count("valid"));
    assert_eq!(segments_of(&text, "unchecked-edges"), count("unchecked"));
    let roadmap = tags_of(&text, "roadmap");
    assert_eq!(
        attr(roadmap[0], "data-components").map(str::to_string),
        Some(info["components"].to_string())
    );

    // an eager roadmap has no unchecked edges: no entry, the plain legend
    let eager = crate::common::build(
        &dir,
        "scenes/narrow-passage.toml",
        "eager.roadmap",
        &["--samples", "300"],
    );
    let text = render_roadmap(&dir, &eager);
    assert!(tags_of(&text, "unchecked-edges").is_empty());
    assert!(!text.contains("unchecked edges"));
    assert!(text.contains(">roadmap, largest component</text>"));
}

/// `render --path`: an answer of no path is warned of (the scene is drawn without it), the
/// line of an invalid query is refused saying so, and an output that would replace the path
/// file (by name or through a link) is refused before anything is written.
#[test]
fn render_path_of_no_answer_and_over_its_own_input() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("closed.toml");
    std::fs::write(&scene, closed_scene(200, 400)).unwrap();
    let s = scene.to_str().unwrap();
    let none = dir.path().join("none.json");
    let out = prm(&["plan", s, "--json"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    std::fs::write(&none, &out.stdout).unwrap();
    let png = dir.path().join("none.png");
    let (n, p) = (none.to_str().unwrap(), png.to_str().unwrap());
    let out = prm(&["render", s, "--path", n, "-o", p]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let e = stderr(&out);
    assert!(
        e.starts_with(&format!(
            "prm: warning: {n} holds no path (start and goal are in different components"
        )) && e.ends_with("; the scene is drawn without one\n"),
        "{e}"
    );
    assert!(png.exists());
    let invalid = dir.path().join("invalid.json");
    std::fs::write(
        &invalid,
        r#"{"status": "invalid", "query": 1, "line": 3, "reason": "start is in collision"}"#,
    )
    .unwrap();
    let i = invalid.to_str().unwrap();
    let out = prm(&["render", s, "--path", i, "-o", p]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        stderr(&out),
        format!("prm: {i} is an answer of status 'invalid', with no path: start is in collision\n")
    );
    // the path file as the output, by name or through a link
    let answer = dir.path().join("answer.json");
    let planned = prm(&["plan", "scenes/narrow-passage.toml", "--json"]);
    std::fs::write(&answer, &planned.stdout).unwrap();
    let link = dir.path().join("answer.svg");
    std::os::unix::fs::symlink(&answer, &link).unwrap();
    let a = answer.to_str().unwrap();
    for target in [a, link.to_str().unwrap()] {
        let out = prm(&[
            "render",
            "scenes/narrow-passage.toml",
            "--path",
            a,
            "-o",
            target,
        ]);
        assert_eq!(out.status.code(), Some(2), "{target}");
        assert!(
            stderr(&out).contains("it is an input of this command (the path file)"),
            "{}",
            stderr(&out)
        );
    }
    assert_eq!(std::fs::read(&answer).unwrap(), planned.stdout);
}
