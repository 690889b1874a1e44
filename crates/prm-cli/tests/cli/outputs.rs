//! What the outputs of `traj`, `plan` and `render` may replace, and where they go.

use crate::common::{build, prm, stderr};

/// A trajectory, a picture or a page never replaces a prm roadmap or a `.toml` file (a
/// scene): exit 2 naming the file, which is left as it was.
#[cfg(unix)]
#[test]
fn outputs_never_replace_a_roadmap_or_a_toml_file() {
    let dir = tempfile::tempdir().unwrap();
    let roadmap = build(
        &dir,
        "scenes/maze.toml",
        "maze.roadmap",
        &["--samples", "300"],
    );
    let kept = std::fs::read(&roadmap).unwrap();
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, "name = \"mine\"\n").unwrap();
    // a roadmap under a trajectory's name is still a roadmap
    let disguised = dir.path().join("r.csv");
    std::fs::copy(&roadmap, &disguised).unwrap();
    let picture = dir.path().join("r.svg");
    std::fs::copy(&roadmap, &picture).unwrap();
    // and a link to a scene, under a trajectory's name, leads to a scene
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink(&scene, &link).unwrap();
    let (r, s, d, l, p) = (
        roadmap.to_str().unwrap(),
        scene.to_str().unwrap(),
        disguised.to_str().unwrap(),
        link.to_str().unwrap(),
        picture.to_str().unwrap(),
    );
    let cubic = ["traj", "cubic", "--q0", "0", "--qf", "1", "--tf", "1"];
    let runs: Vec<(Vec<&str>, &str, &str)> = vec![
        ([&cubic[..], &["--plot", r]].concat(), r, "prm roadmap"),
        ([&cubic[..], &["-o", d]].concat(), d, "prm roadmap"),
        ([&cubic[..], &["-o", l]].concat(), l, ".toml file"),
        ([&cubic[..], &["--plot", d]].concat(), d, "prm roadmap"),
        (
            vec!["plan", "scenes/maze.toml", "--trajectory", d],
            d,
            "prm roadmap",
        ),
        (
            vec!["plan", "scenes/maze.toml", "--picture", p],
            p,
            "prm roadmap",
        ),
        (
            vec!["plan", "scenes/maze.toml", "--html", s],
            s,
            ".toml file",
        ),
        (
            vec!["render", "scenes/maze.toml", "-o", p],
            p,
            "prm roadmap",
        ),
    ];
    for (args, file, what) in runs {
        let o = prm(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains(file) && err.contains(what) && err.contains("not replaced"),
            "{args:?}: {err}"
        );
    }
    assert_eq!(std::fs::read(&roadmap).unwrap(), kept);
    assert_eq!(std::fs::read(&disguised).unwrap(), kept);
    assert_eq!(std::fs::read(&picture).unwrap(), kept);
    assert_eq!(
        std::fs::read_to_string(&scene).unwrap(),
        "name = \"mine\"\n"
    );
}

/// `prm traj -o` takes a file ending in `.csv` or `.json`, another name only with
/// `--format`, and never a `.toml` or `.roadmap` name.
#[test]
fn traj_output_names_end_in_csv_or_json_unless_a_format_is_given() {
    let dir = tempfile::tempdir().unwrap();
    let cubic = ["traj", "cubic", "--q0", "0", "--qf", "1", "--tf", "1"];
    let txt = dir.path().join("t.txt");
    let t = txt.to_str().unwrap();
    let o = prm(&[&cubic[..], &["-o", t]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(&format!(
            "-o {t}: the file must end in .csv or .json (or give --format"
        )),
        "{}",
        stderr(&o)
    );
    assert!(!txt.exists());
    let o = prm(&[&cubic[..], &["-o", t, "--format", "csv"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&txt)
            .unwrap()
            .starts_with("t,q,qd,qdd")
    );
    for name in ["new.toml", "new.roadmap"] {
        let p = dir.path().join(name);
        let o = prm(&[&cubic[..], &["-o", p.to_str().unwrap(), "--format", "csv"]].concat());
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(stderr(&o).contains("not a trajectory"), "{}", stderr(&o));
        assert!(!p.exists(), "{name}");
    }
}
