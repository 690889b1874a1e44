//! Helpers shared by the CLI tests.

use std::path::PathBuf;
use std::process::{Command, Output};

/// The workspace root (where `scenes/` lives).
#[allow(dead_code)]
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `prm` with `args` from the workspace root.
#[allow(dead_code)]
pub fn prm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prm"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the prm binary runs")
}

/// Stdout as a string.
#[allow(dead_code)]
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Stderr as a string.
#[allow(dead_code)]
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A 2-D point scene whose goal lies in a corner closed off by two walls: a well-posed problem
/// with no path (the roadmap has at least two components), with the given sample budgets.
#[allow(dead_code)]
pub fn closed_scene(samples: usize, max_samples: usize) -> String {
    format!(
        r#"
name = "closed"
[robot]
kind = "point"
bounds = [[0.0, 10.0], [0.0, 10.0]]
[[obstacles]]
shape = "box"
min = [6.0, 6.0]
max = [10.0, 6.5]
[[obstacles]]
shape = "box"
min = [6.0, 6.0]
max = [6.5, 10.0]
[query]
start = [1.0, 1.0]
goal = [9.0, 9.0]
[planner]
samples = {samples}
max_samples = {max_samples}
timeout = 5
"#
    )
}

/// Builds `scene` with extra flags into `dir/name`.
pub fn build(dir: &tempfile::TempDir, scene: &str, name: &str, flags: &[&str]) -> PathBuf {
    build_output(dir, scene, name, flags).0
}

/// [`build`], with what `prm build` printed.
pub fn build_output(
    dir: &tempfile::TempDir,
    scene: &str,
    name: &str,
    flags: &[&str],
) -> (PathBuf, std::process::Output) {
    let out = dir.path().join(name);
    let mut args = vec!["build", scene, "-o"];
    let o = out.display().to_string();
    args.push(&o);
    args.extend_from_slice(flags);
    let r = prm(&args);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    (out, r)
}

/// The numbers of a CSV text's rows, after its header line (a trajectory file).
#[allow(dead_code)]
pub fn csv_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect()
}
