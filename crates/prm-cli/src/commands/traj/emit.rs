//! Sampling a trajectory into rows and writing CSV or JSON.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use prm_trajectory::{JointTrajectory, PathTiming, TimedPath};

use crate::error::{CliError, CliResult};
use crate::output::write_atomic;

/// The largest number of rows any `prm traj` command (or `prm plan --trajectory`) writes.
pub const MAX_ROWS: f64 = 10_000_000.0;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// `t,q,qd,qdd` (one joint) or `t,q1,qd1,qdd1,q2,…` (several).
    Csv,
    /// `{"duration", "t", "joints": [{"q", "qd", "qdd"}], "summary"}` (and keys of the command).
    Json,
}

/// Sampling and output options shared by every `prm traj` command.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Number of rows, evenly spaced from t0 to tf (both included; at most 10000000); a
    /// motion of zero duration (no move, a one-point path) is one row.
    #[arg(long, default_value_t = 101, conflicts_with = "dt", value_parser = crate::args::whole::<usize>(2).at_most(MAX_ROWS as u64))]
    pub samples: usize,
    /// Time step between rows instead of --samples (the last row is at tf).
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// Output format [default: from the output file's extension (.json), else csv].
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Output file (default: stdout, as with `-`), written atomically; it must end in .csv or
    /// .json unless --format is given (a device or pipe, such as /dev/null, is written in place).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also plot position, velocity and acceleration against time (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Plot size in pixels [default: 900x700].
    #[arg(long, value_name = "WxH", requires = "plot")]
    pub size: Option<String>,
}

/// What a `--plot` marks besides the curves: via-point times and the limits.
#[derive(Debug, Clone, Default)]
pub struct PlotMarks {
    /// Times of via points or waypoints.
    pub via_times: Vec<f64>,
    /// Velocity limits (one shared or one per joint).
    pub vmax: Option<Vec<f64>>,
    /// Acceleration limits (one shared or one per joint).
    pub amax: Option<Vec<f64>>,
}

/// Samples drawn in a `--plot`, independent of the rows written.
const PLOT_SAMPLES: usize = 1000;

fn rows(traj: &JointTrajectory, out: &OutputArgs) -> CliResult<Rows> {
    let times = sampled(traj, out)?;
    // times far from 0 have a coarse resolution: rows spaced finer than it would repeat a
    // time (1e16 s, 1e16 s, 1.0000000000000002e16 s)
    if let Some(w) = times.windows(2).find(|w| w[1] <= w[0]) {
        return Err(CliError::input(format!(
            "the rows would repeat the time {}: the motion starts too far from 0 ({} s) for rows this close in time; start it nearer 0, or ask for fewer rows",
            num(w[0]),
            num(traj.start_time())
        )));
    }
    Ok(Rows::sample(traj, &times))
}

/// The times of the rows `out` asks for.
fn sampled(traj: &JointTrajectory, out: &OutputArgs) -> CliResult<Vec<f64>> {
    match &out.dt {
        Some(dt) => {
            let dt = super::input::scalar("--dt", dt)?;
            if dt <= 0.0 {
                return Err(CliError::input(format!("--dt {dt} must be positive")));
            }
            let n = traj.duration() / dt;
            if n > MAX_ROWS {
                return Err(CliError::input(format!(
                    "--dt {} would write {} rows, more than {MAX_ROWS}",
                    num(dt),
                    num(n.ceil())
                )));
            }
            traj.times_every(dt).map_err(super::lib_error)
        }
        None => {
            if out.samples == 0 {
                return Err(CliError::input("--samples 0 must be at least 1"));
            }
            if out.samples as f64 > MAX_ROWS {
                return Err(CliError::input(format!(
                    "--samples {} is more than {MAX_ROWS}",
                    out.samples
                )));
            }
            traj.times_evenly(out.samples).map_err(super::lib_error)
        }
    }
}

/// The rows of a sampled trajectory, flat: each row is `t`, then `q, qd, qdd` of every joint
/// (the CSV's columns). Ten million rows of two joints take 560 MB so, against about 1.7 GB as
/// `(t, JointState)` pairs (three vectors a row).
#[derive(Debug, Clone, PartialEq)]
pub struct Rows {
    dof: usize,
    data: Vec<f64>,
}

impl Rows {
    /// `traj` sampled at `times`.
    pub fn sample(traj: &JointTrajectory, times: &[f64]) -> Self {
        let dof = traj.dof();
        let mut data = Vec::with_capacity(times.len() * (1 + 3 * dof));
        for &t in times {
            let st = traj.sample(t);
            data.push(t);
            for j in 0..dof {
                data.extend([st.position[j], st.velocity[j], st.acceleration[j]]);
            }
        }
        Rows { dof, data }
    }

    /// The joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The rows.
    pub fn len(&self) -> usize {
        self.data.len() / (1 + 3 * self.dof)
    }

    /// Each row: `[t, q1, qd1, qdd1, q2, ...]`.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> + '_ {
        self.data.chunks_exact(1 + 3 * self.dof)
    }

    /// Column `c` of every row (0: the times; `1 + 3 j + k`: joint `j`'s position, velocity
    /// (`k` 1) or acceleration (`k` 2)).
    fn column(&self, c: usize) -> impl Iterator<Item = f64> + '_ {
        self.iter().map(move |r| r[c])
    }
}

/// A number as CSV text: shortest round-trip form, exponent notation for tiny and huge
/// magnitudes, never `-0` (the trajectory library's [`Num`](prm_trajectory::error::Num), which
/// its messages use too).
pub fn num(x: f64) -> String {
    prm_trajectory::error::Num(x).to_string()
}

/// CSV text of `rows`.
pub fn csv(rows: &Rows) -> String {
    let dof = rows.dof();
    let mut s = String::from("t");
    if dof == 1 {
        s.push_str(",q,qd,qdd");
    } else {
        for j in 1..=dof {
            s.push_str(&format!(",q{j},qd{j},qdd{j}"));
        }
    }
    s.push('\n');
    for row in rows.iter() {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            s.push_str(&num(*v));
        }
        s.push('\n');
    }
    s
}

/// JSON text of `rows`, with the `extra` keys added to the top-level object:
/// `{"duration", "joints": [{"q", "qd", "qdd"}], "t"}` and `extra`'s keys, in key order and
/// without spaces as `serde_json` writes an object, its arrays written here number by number
/// (built as `serde_json` values, ten million rows took 6 GB).
pub fn json_with(
    duration: f64,
    rows: &Rows,
    extra: &serde_json::Map<String, serde_json::Value>,
) -> String {
    // (`+ 0.0`: never `-0`)
    let array = |out: &mut Vec<u8>, values: &mut dyn Iterator<Item = f64>| {
        out.push(b'[');
        for (i, v) in values.enumerate() {
            if i > 0 {
                out.push(b',');
            }
            // (writing a number to a vector cannot fail)
            let _ = serde_json::to_writer(&mut *out, &(v + 0.0));
        }
        out.push(b']');
    };
    let mut joints = vec![b'['];
    for j in 0..rows.dof() {
        if j > 0 {
            joints.push(b',');
        }
        for (k, key) in ["q", "qd", "qdd"].iter().enumerate() {
            joints.extend_from_slice(if k == 0 { b"{\"" } else { b",\"" });
            joints.extend_from_slice(key.as_bytes());
            joints.extend_from_slice(b"\":");
            array(&mut joints, &mut rows.column(1 + 3 * j + k));
        }
        joints.push(b'}');
    }
    joints.push(b']');
    let mut times = Vec::new();
    array(&mut times, &mut rows.column(0));
    let mut keys: std::collections::BTreeMap<&str, Vec<u8>> = std::collections::BTreeMap::new();
    keys.insert(
        "duration",
        serde_json::to_vec(&duration).unwrap_or_default(),
    );
    keys.insert("joints", joints);
    keys.insert("t", times);
    for (k, x) in extra {
        keys.insert(k, serde_json::to_vec(x).unwrap_or_default());
    }
    let mut out = vec![b'{'];
    for (i, (k, v)) in keys.iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        let _ = serde_json::to_writer(&mut out, k);
        out.push(b':');
        out.extend_from_slice(v);
    }
    out.extend_from_slice(b"}\n");
    // (serde_json writes UTF-8)
    String::from_utf8(out).unwrap_or_default()
}

/// The first line of the summary of a timed path of `waypoints` waypoints, timed `timing`:
/// `path: 3 waypoints, 2 joints, length 3, duration 6.62 s` (and, with blends, the largest
/// deviation from the path and its tolerance). `prm traj path` and `prm plan --trajectory`
/// share it, so their JSON `"summary"` starts alike.
pub fn path_summary(timed: &TimedPath, waypoints: usize, timing: PathTiming) -> String {
    let mut line = format!(
        "path: {}, {}, length {}, duration {} s",
        crate::output::count(waypoints as u32, "waypoint"),
        crate::output::count(timed.trajectory().dof() as u32, "joint"),
        num(timed.length()),
        num(timed.duration())
    );
    if let PathTiming::Blended { tolerance } = timing {
        line.push_str(&format!(
            ", max deviation {} (tolerance {})",
            num(timed.max_deviation()),
            num(tolerance)
        ));
    }
    line
}

/// The keys a timed path adds to the trajectory JSON (besides `"summary"`): `"waypoints"`,
/// where and when the motion reaches each waypoint (`[{"t", "q"}]`). Shared by `prm traj
/// path` and `prm plan --trajectory`.
pub fn path_keys(timed: &TimedPath) -> serde_json::Map<String, serde_json::Value> {
    let reached: Vec<serde_json::Value> = timed
        .waypoint_times()
        .iter()
        .map(|&t| serde_json::json!({"t": t, "q": timed.sample(t).position}))
        .collect();
    let mut keys = serde_json::Map::new();
    keys.insert("waypoints".into(), reached.into());
    keys
}

/// The JSON text of a timed path's `rows` for `dof` joints: the keys of every trajectory
/// (`"duration"`, `"t"`, `"joints"`), those of [`path_keys`] and `extra`, and `"summary"`,
/// the lines other outputs print on stderr.
pub fn path_json(
    timed: &TimedPath,
    rows: &Rows,
    summary: &str,
    extra: &serde_json::Map<String, serde_json::Value>,
) -> String {
    let mut keys = path_keys(timed);
    keys.extend(extra.clone());
    keys.insert("summary".into(), summary.into());
    json_with(timed.duration(), rows, &keys)
}

/// Samples `traj`, writes it as asked, and prints `summary` to stderr unless the output is
/// JSON on stdout; JSON carries it as its `"summary"` key.
pub fn emit(traj: &JointTrajectory, out: &OutputArgs, summary: &str) -> CliResult {
    emit_with(traj, out, summary, &serde_json::Map::new())
}

/// As [`emit`], adding the `extra` keys to the JSON object (CSV is unchanged).
pub fn emit_with(
    traj: &JointTrajectory,
    out: &OutputArgs,
    summary: &str,
    extra: &serde_json::Map<String, serde_json::Value>,
) -> CliResult {
    emit_marked(traj, out, summary, extra, &PlotMarks::default())
}

/// The format to write: `--format`, else the output file's extension (`.json`), else CSV; a
/// `--format` that contradicts a `.csv` or `.json` extension is an error. A file `-o` names
/// must end in `.csv` or `.json` unless `--format` is given, and never in `.toml` or
/// `.roadmap` (the names of scenes and roadmaps, which a trajectory must not take); `-`
/// (standard output) and a device or pipe need neither.
fn format_of(out: &OutputArgs) -> CliResult<Format> {
    let extension = out.output.as_ref().map(|p| {
        p.extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase()
    });
    let by_extension = match extension.as_deref() {
        Some("json") => Some(Format::Json),
        Some("csv") => Some(Format::Csv),
        _ => None,
    };
    // (`-`, a terminal, /dev/null, a pipe: no name to keep, CSV unless --format says)
    let named_file = out.output.as_deref().is_some_and(|p| {
        !matches!(
            crate::output::target_of(p),
            Ok(crate::output::Target::Stdout
                | crate::output::Target::Stderr
                | crate::output::Target::Direct)
        )
    });
    if let (Some(p), Some(ext), true) = (&out.output, extension.as_deref(), named_file)
        && by_extension.is_none()
    {
        if matches!(ext, "toml" | "roadmap") {
            return Err(CliError::input(format!(
                "-o {}: a .{ext} name is for a {}, not a trajectory; give a file ending in .csv or .json",
                p.display(),
                if ext == "toml" { "scene" } else { "roadmap" }
            )));
        }
        if out.format.is_none() {
            return Err(CliError::input(format!(
                "-o {}: the file must end in .csv or .json (or give --format csv or --format json)",
                p.display()
            )));
        }
    }
    match (out.format, by_extension) {
        (Some(f), Some(e)) if f != e => Err(CliError::input(format!(
            "--format {} contradicts the extension of -o {}",
            if f == Format::Json { "json" } else { "csv" },
            out.output
                .as_ref()
                .map_or(String::new(), |p| p.display().to_string())
        ))),
        (Some(f), _) => Ok(f),
        (None, e) => Ok(e.unwrap_or(Format::Csv)),
    }
}

/// As [`emit_with`], marking `marks` in the `--plot`.
pub fn emit_marked(
    traj: &JointTrajectory,
    out: &OutputArgs,
    summary: &str,
    extra: &serde_json::Map<String, serde_json::Value>,
    marks: &PlotMarks,
) -> CliResult {
    let format = format_of(out)?;
    let rows = rows(traj, out)?;
    // both outputs checked before either is written, so a bad one does not leave the other
    crate::output::check_outputs(&[
        ("--plot", out.plot.as_deref()),
        ("-o", out.output.as_deref()),
    ])?;
    if let Some(file) = &out.plot {
        let samples = traj.sample_evenly(PLOT_SAMPLES).map_err(super::lib_error)?;
        let finite = |v: &Option<Vec<f64>>| {
            v.as_ref()
                .filter(|l| l.iter().all(|x| x.is_finite()))
                .cloned()
        };
        let plot = crate::draw::traj_plot(
            &samples,
            &marks.via_times,
            finite(&marks.vmax),
            finite(&marks.amax),
            "rad",
        );
        crate::draw::write_traj_plot(file, &plot, out.size.as_deref())?;
    }
    let text = match format {
        Format::Csv => csv(&rows),
        Format::Json => {
            // the summary goes into the object too (it is not printed with JSON on stdout):
            // its warnings and figures (blend and switch times, deviations) are not lost
            let mut extra = extra.clone();
            extra.insert("summary".into(), summary.into());
            json_with(traj.duration(), &rows, &extra)
        }
    };
    // `-o -` (or /dev/stdout) is standard output, as without -o
    let to_stdout = out
        .output
        .as_deref()
        .is_none_or(|p| crate::output::target_of(p) == Ok(crate::output::Target::Stdout));
    match &out.output {
        Some(path) if !to_stdout => write_atomic(path, text.as_bytes())?,
        _ => crate::output::write_stdout(text.as_bytes()),
    }
    if !(format == Format::Json && to_stdout) {
        errln!("{summary}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use prm_trajectory::{Limits, Synchronization};

    /// The JSON written number by number is the text `serde_json` writes for the same object
    /// built as values (keys in order, no spaces, `-0` written as `0`, extra keys merged
    /// in order), and the CSV has one line a row.
    #[test]
    fn json_and_csv_of_rows() {
        let traj = JointTrajectory::minimum_time(
            &[0.0, 1.0],
            &[1.0, -2.0],
            &[Limits::new(1.0, 2.0)],
            Synchronization::Phase,
        )
        .unwrap();
        let times = traj.times_every(0.25).unwrap();
        let rows = Rows::sample(&traj, &times);
        assert_eq!(rows.len(), times.len());
        let states: Vec<_> = times.iter().map(|&t| traj.sample(t)).collect();
        let mut extra = serde_json::Map::new();
        extra.insert("summary".into(), "a \"quoted\" line".into());
        extra.insert("alpha".into(), serde_json::json!([1, -0.0, 2.5]));
        extra.insert("zeta".into(), serde_json::json!({"b": 1, "a": null}));
        let joints: Vec<serde_json::Value> = (0..2)
            .map(|j| {
                serde_json::json!({
                    "q": states.iter().map(|s| s.position[j] + 0.0).collect::<Vec<_>>(),
                    "qd": states.iter().map(|s| s.velocity[j] + 0.0).collect::<Vec<_>>(),
                    "qdd": states.iter().map(|s| s.acceleration[j] + 0.0).collect::<Vec<_>>(),
                })
            })
            .collect();
        let mut expected = serde_json::json!({
            "duration": traj.duration(),
            "t": times.iter().map(|t| t + 0.0).collect::<Vec<_>>(),
            "joints": joints,
        });
        for (k, v) in &extra {
            expected[k] = v.clone();
        }
        assert_eq!(
            json_with(traj.duration(), &rows, &extra),
            format!("{expected}\n")
        );
        // a -0 in a row is written as 0
        let zero = Rows {
            dof: 1,
            data: vec![-0.0, -0.0, 0.0, -0.0],
        };
        assert_eq!(
            json_with(0.0, &zero, &serde_json::Map::new()),
            "{\"duration\":0.0,\"joints\":[{\"q\":[0.0],\"qd\":[0.0],\"qdd\":[0.0]}],\"t\":[0.0]}\n"
        );
        let text = csv(&rows);
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("t,q1,qd1,qdd1,q2,qd2,qdd2"));
        assert_eq!(lines.count(), times.len());
        assert!(text.lines().nth(1).unwrap().starts_with("0,0,0,"));
    }
}
