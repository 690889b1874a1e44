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
    let page = dir.path().join("link.html");
    std::os::unix::fs::symlink(&scene, &page).unwrap();
    let page = page.to_str().unwrap();
    let (r, d, l, p) = (
        roadmap.to_str().unwrap(),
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
            vec!["plan", "scenes/maze.toml", "--html", page],
            page,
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

/// Runs `script` with `sh` in the workspace root, `$PRM` the binary.
#[cfg(unix)]
fn sh(script: &str) -> std::process::Output {
    std::process::Command::new("sh")
        .arg("-c")
        .arg(script)
        .env("PRM", env!("CARGO_BIN_EXE_prm"))
        .current_dir(crate::common::root())
        .output()
        .expect("sh runs")
}

/// `-o -`, `-o /dev/stdout` and `-o /dev/fd/1` write to standard output where the shell sent
/// it: a file redirected to keeps what was written before and after (the atomic rename
/// replaced it); `-o /dev/stderr` writes to standard error, `-o /dev/null` is written (it was
/// refused), and no new file is made in /dev.
#[cfg(unix)]
#[test]
fn standard_output_and_devices_are_written_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let cubic = "\"$PRM\" traj cubic --q0 0 --qf 1 --tf 1 --samples 3";
    let alone = prm(&[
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
    ]);
    let csv = String::from_utf8(alone.stdout).unwrap();
    assert!(csv.starts_with("t,q,qd,qdd\n"), "{csv}");
    for name in ["-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"] {
        let f = dir.path().join("log.txt");
        let o = sh(&format!(
            "{{ echo before; {cubic} -o {name}; echo after; }} > '{}'",
            f.display()
        ));
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        assert_eq!(
            std::fs::read_to_string(&f).unwrap(),
            format!("before\n{csv}after\n"),
            "{name}"
        );
        // (the summary still goes to stderr)
        assert!(stderr(&o).contains("cubic"), "{name}: {}", stderr(&o));
    }
    // appended to with >>, as the shell does
    let f = dir.path().join("append.txt");
    std::fs::write(&f, "old\n").unwrap();
    let o = sh(&format!("{cubic} -o /dev/stdout >> '{}'", f.display()));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&f).unwrap(), format!("old\n{csv}"));
    // JSON to standard output keeps its summary inside, as without -o
    let o = sh(&format!("{cubic} -o - --format json"));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["summary"].is_string());
    assert!(!stderr(&o).contains("cubic"), "{}", stderr(&o));
    // standard error, /dev/null
    let o = sh(&format!("{cubic} -o /dev/stderr 2>&1 >/dev/null"));
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).starts_with(&csv));
    let o = sh(&format!("{cubic} -o /dev/null"));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    // a new file in /dev is refused before the work
    for name in ["/dev/prm-no-such-file.csv", "/dev/null.csv"] {
        let o = prm(&["plan", "scenes/maze.toml", "--trajectory", name]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(
            stderr(&o).contains(&format!(
                "--trajectory {name}: nothing is there, and a new file is not made in /dev"
            )),
            "{}",
            stderr(&o)
        );
        assert!(!std::path::Path::new(name).exists(), "{name}");
    }
    let o = sh(&format!("{cubic} --plot /dev/null.svg"));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!std::path::Path::new("/dev/null.svg").exists());
}
