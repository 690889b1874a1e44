//! Low-level command-line arguments shared by several subcommands (ripgrep's "lowargs"): only
//! parsing here; merging with scene files and validation happen in `job.rs`.

use std::path::PathBuf;

use clap::Args;
use clap::builder::TypedValueParser;

/// Planner flags shared by `prm plan`, `prm build` and `prm bench`. Every flag is optional:
/// unset flags fall back to the scene file's `[planner]` table, then to the library defaults.
#[derive(Debug, Clone, Default, Args)]
pub struct PlannerFlags {
    /// Number of collision-free samples in the initial roadmap (with build --extend: this
    /// many more; bench: each run's roadmap, which does not grow further to find a path as
    /// plan's does) [default: the scene's samples, else 1000; build --extend: the roadmap's].
    #[arg(long, value_name = "N", value_parser = whole::<usize>(1))]
    pub samples: Option<usize>,

    /// Connect each node to its K nearest neighbours [default: the scene's k, else 10; build
    /// --extend: the roadmap's].
    #[arg(long, value_name = "K", value_parser = whole::<usize>(1))]
    pub k: Option<usize>,

    /// Use PRM*: k grows as (e + e/d) ln n instead of a fixed K.
    #[arg(long, conflicts_with = "k")]
    pub prm_star: bool,

    /// Seed of every random choice; the same seed gives the same roadmap and path [default:
    /// the scene's seed, else 0; build --extend: the roadmap's].
    #[arg(long, value_name = "S", value_parser = whole::<u64>(0))]
    pub seed: Option<u64>,

    /// Distance function: euclidean, max, workspace-euclidean or workspace-max [default: the
    /// scene's metric, else euclidean; build --extend: the roadmap's].
    #[arg(long, value_name = "M")]
    pub metric: Option<String>,

    /// Largest configuration-space step between collision checks of a sampled motion
    /// [default: the scene's resolution, else for an arm 0.01 (within a hundredth and a
    /// millionth of the joint bounds' diagonal), for a point, disc or ball (2-D or 3-D) the
    /// bounds' diagonal / 1000 (0.0141421 for a 10 x 10 box); build --extend: the roadmap's].
    #[arg(long, value_name = "R", allow_hyphen_values = true, value_parser = Number)]
    pub resolution: Option<f64>,

    /// Sampling strategy: uniform, gaussian or bridge [default: the scene's sampler, else
    /// uniform; build --extend: the roadmap's].
    #[arg(long, value_name = "S")]
    pub sampler: Option<String>,

    /// Neighbour connection: graph (every k nearest) or forest (skip pairs already connected)
    /// [default: the scene's connect, else graph; build --extend: the roadmap's].
    #[arg(long, value_name = "C")]
    pub connect: Option<String>,

    /// Stop growing the roadmap after drawing this many samples in all (with build --extend:
    /// this many more; bench: each run's build and enhancement stop drawing there, even
    /// short of --samples nodes) [default: the scene's max_samples, else for plan and bench 20 x
    /// samples, for build none; build --extend: none].
    #[arg(long, value_name = "N", value_parser = whole::<u64>(1))]
    pub max_samples: Option<u64>,

    /// Stop growing the roadmap after this many seconds (inf: no limit) [default: the scene's
    /// timeout, else for plan 10, for build and bench none; build --extend: none]. Any limit,
    /// even one not reached, grows more than 1024 samples in rounds: for the same seed, another
    /// roadmap than without a limit (the same for any limit not reached).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true, value_parser = Number)]
    pub timeout: Option<f64>,

    /// How arm motions are checked: certified (proved free from clearance bounds) or sampled
    /// (at the resolution) [default: the scene's, else certified]. Point robots are always exact.
    #[arg(long, value_name = "C")]
    pub edge_check: Option<String>,

    /// Worker threads [default: all cores; at most 64, or 4 per core on bigger machines]. The result does not depend on it (unless a time
    /// limit is reached: how much is built before it does).
    #[arg(long, value_name = "N", value_parser = whole::<usize>(1))]
    pub threads: Option<usize>,
}

/// Start and goal given on the command line, overriding the scene's `[query]`.
#[derive(Debug, Clone, Default, Args)]
pub struct QueryFlags {
    /// Start configuration, comma-separated (overrides the scene's query.start).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub start: Option<String>,

    /// Goal configuration, comma-separated (overrides the scene's query.goal).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub goal: Option<String>,
}

/// Flags that time the planned path (`prm plan --trajectory`, `prm query --trajectory`).
#[derive(Debug, Clone, Default, Args)]
pub struct TimingFlags {
    /// Write the timed path as CSV (or JSON with a .json extension) to this file.
    #[arg(long, value_name = "FILE")]
    pub trajectory: Option<PathBuf>,

    /// Velocity limit: one value for all joints or a comma list per joint [default: 1].
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub vmax: Option<String>,

    /// Acceleration limit: one value for all joints or a comma list per joint [default: 2].
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub amax: Option<String>,

    /// Blend at waypoints, leaving the path by at most TOL (configuration-space distance; 0
    /// passes the waypoints where the path goes straight on without stopping and stops at
    /// corners); a blend that would collide is shrunk, at its waypoint only, until the motion
    /// is free. Without it the robot stops at every waypoint.
    #[arg(long, value_name = "TOL", allow_hyphen_values = true, value_parser = Number)]
    pub blend: Option<f64>,

    /// Rows in the trajectory file, evenly spaced over the duration [default: 101; at most
    /// 10000000].
    #[arg(long, value_name = "N", value_parser = whole::<usize>(2).at_most(crate::commands::traj::emit::MAX_ROWS as u64))]
    pub traj_samples: Option<usize>,

    /// Time step in seconds between the rows of the trajectory file, instead of
    /// --traj-samples: rows at 0, dt, 2 dt, ... and the last at the end of the motion (a
    /// controller's period, such as 0.001; at most 10000000 rows).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true, value_parser = Number, conflicts_with = "traj_samples")]
    pub traj_dt: Option<f64>,

    /// Plot position, velocity and acceleration of the timed path (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,

    /// Write a self-contained HTML page animating the robot along the timed path.
    #[arg(long, value_name = "FILE")]
    pub html: Option<PathBuf>,
}

impl TimingFlags {
    /// Whether any of the flags is given.
    pub fn any(&self) -> bool {
        self.trajectory.is_some()
            || self.vmax.is_some()
            || self.amax.is_some()
            || self.blend.is_some()
            || self.traj_samples.is_some()
            || self.traj_dt.is_some()
            || self.plot.is_some()
            || self.html.is_some()
    }
}

/// Picture flags shared by commands that draw a scene.
#[derive(Debug, Clone, Default, Args)]
pub struct PictureFlags {
    /// Draw the scene, roadmap and raw and smoothed paths to this file (.svg or .png).
    #[arg(long, visible_alias = "svg", value_name = "FILE")]
    pub picture: Option<PathBuf>,

    /// Picture size in pixels, e.g. 1200x900 [default: 800x800; 1400x760 for a two-link arm, drawn beside its configuration space; 900x700 for plots].
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,

    /// Plane a 3-D scene is drawn in: xy (top view), xz or yz [default: xy].
    #[arg(long, value_name = "P")]
    pub projection: Option<String>,
}

/// The picture flag's name and its alias (`PictureFlags::picture`).
const PICTURE_NAMES: (&str, &[&str]) = ("--picture", &["--svg"]);

impl PictureFlags {
    /// The picture flag as the command line gave it, `--svg` (its alias) or `--picture`,
    /// for messages about its file.
    pub fn picture_flag(&self) -> &'static str {
        typed_flag(PICTURE_NAMES.0, PICTURE_NAMES.1)
    }
}

/// The name among `canonical` and its `aliases` that this process's command line gave last
/// (before a `--` that ends the flags), `canonical` when none: clap keeps the value of a flag
/// but not which of its names was typed, and a message should name the one the user wrote.
pub fn typed_flag(canonical: &'static str, aliases: &[&'static str]) -> &'static str {
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    typed_flag_in(&args, canonical, aliases)
}

/// [`typed_flag`] in the arguments `args` (without the program's name).
fn typed_flag_in(
    args: &[String],
    canonical: &'static str,
    aliases: &[&'static str],
) -> &'static str {
    let names = std::iter::once(canonical).chain(aliases.iter().copied());
    let is = |arg: &str, name: &str| {
        arg.strip_prefix(name)
            .is_some_and(|rest| rest.is_empty() || rest.starts_with('='))
    };
    args.iter()
        .take_while(|a| *a != "--")
        .filter_map(|a| names.clone().find(|n| is(a, n)))
        .last()
        .unwrap_or(canonical)
}

/// A message of clap's naming a flag that has an alias (`'--picture <FILE>'`) with the name
/// the command line gave it instead (`'--svg <FILE>'`).
pub fn as_typed(message: &str) -> String {
    let (canonical, aliases) = PICTURE_NAMES;
    let typed = typed_flag(canonical, aliases);
    if typed == canonical {
        return message.to_string();
    }
    message.replace(
        &format!("'{canonical} <FILE>'"),
        &format!("'{typed} <FILE>'"),
    )
}

/// The value parser of a flag that takes a whole number of at least `min` (a count, a seed):
/// what clap would refuse as "invalid digit found in string" (a negative number, a
/// fraction, a word) is refused in one sentence naming the flag and its range, e.g.
/// `--samples is -1, but it must be a whole number of at least 1`. Values from 0 up are
/// parsed as `T` (those below `min` are left to the command's own check, which can name where
/// a value came from); one too large for `T` is refused with `T`'s largest value.
pub fn whole<T>(min: u64) -> WholeNumber<T> {
    WholeNumber {
        min,
        most: None,
        kind: std::marker::PhantomData,
    }
}

impl<T> WholeNumber<T> {
    /// The same parser refusing values above `most` (a flag whose command has a limit below
    /// `T`'s largest value, which the message then names instead).
    pub fn at_most(self, most: u64) -> Self {
        Self {
            most: Some(most),
            ..self
        }
    }
}

/// A whole-number flag's value parser, made by [`whole`].
#[derive(Debug)]
pub struct WholeNumber<T> {
    /// The flag's least value, for the message.
    min: u64,
    /// The flag's largest value, when below the type's.
    most: Option<u64>,
    kind: std::marker::PhantomData<fn() -> T>,
}

impl<T> Clone for WholeNumber<T> {
    fn clone(&self) -> Self {
        Self {
            min: self.min,
            most: self.most,
            kind: std::marker::PhantomData,
        }
    }
}

/// The range a whole-number flag takes, in words: `of at least 1`, or `from 0 to MAX`.
fn whole_range(min: u64, max: u64) -> String {
    if min == 0 {
        format!("from 0 to {max}")
    } else {
        format!("of at least {min}")
    }
}

/// The sentence refusing `text` as the value of `flag`, a whole number from `min` to `max`.
fn whole_error(flag: &str, text: &str, min: u64, max: u64) -> String {
    let digits = text.strip_prefix('+').unwrap_or(text);
    if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
        // a whole number above the type's largest (a negative one has its sign)
        return format!("{flag} is {text}, but it must be at most {max}");
    }
    // a number is shown as typed, anything else in quotes (as the other flags' messages do)
    let shown = if text.parse::<f64>().is_ok() {
        text.to_string()
    } else {
        format!("'{text}'")
    };
    format!(
        "{flag} is {shown}, but it must be a whole number {}",
        whole_range(min, max)
    )
}

/// The types of whole-number flags, with their largest value.
pub trait WholeType: TryFrom<u64> + Clone + Send + Sync + 'static {
    /// The largest value, as a `u64`.
    const MAX: u64;
}

impl WholeType for u64 {
    const MAX: u64 = u64::MAX;
}

impl WholeType for usize {
    // (usize is at most 64 bits wide on every platform Rust supports)
    const MAX: u64 = usize::MAX as u64;
}

impl<T: WholeType> TypedValueParser for WholeNumber<T> {
    type Value = T;

    fn parse_ref(
        &self,
        _cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        let (flag, text) = flag_and_text(arg, value);
        let max = self.most.map_or(T::MAX, |m| m.min(T::MAX));
        text.parse::<u64>()
            .ok()
            .filter(|&v| v <= max)
            .and_then(|v| T::try_from(v).ok())
            .ok_or_else(|| refused(whole_error(&flag, &text, self.min, max)))
    }
}

/// The long name of a flag being parsed (`--samples`; `the value` without one) and its value,
/// trimmed.
fn flag_and_text(arg: Option<&clap::Arg>, value: &std::ffi::OsStr) -> (String, String) {
    let flag = arg
        .and_then(|a| a.get_long())
        .map_or_else(|| "the value".to_string(), |l| format!("--{l}"));
    (flag, value.to_string_lossy().trim().to_string())
}

/// The error of a flag's value refused with `sentence`.
fn refused(sentence: String) -> clap::Error {
    clap::Error::raw(clap::error::ErrorKind::ValueValidation, sentence)
}

/// The value parser of a flag that takes a number (a resolution, a time limit, a
/// tolerance): what clap would refuse as "invalid float literal" is refused in one sentence
/// naming the flag, e.g. `--timeout is 'ten', but it must be a number (such as 2.5 or 1e-3)`.
/// Any value `f64` parses is taken (`inf` and `nan` included), leaving its range to the
/// command's own check, which can name where a value came from.
#[derive(Clone, Copy, Debug, Default)]
pub struct Number;

/// The sentence refusing `text` as the value of `flag`, which must be a number.
fn number_error(flag: &str, text: &str) -> String {
    if text.is_empty() {
        format!("{flag} is empty, but it must be a number (such as 2.5 or 1e-3)")
    } else {
        format!("{flag} is '{text}', but it must be a number (such as 2.5 or 1e-3)")
    }
}

impl TypedValueParser for Number {
    type Value = f64;

    fn parse_ref(
        &self,
        _cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<f64, clap::Error> {
        let (flag, text) = flag_and_text(arg, value);
        text.parse::<f64>()
            .map_err(|_| refused(number_error(&flag, &text)))
    }
}

/// The lines of a CSV file whose lines end in `\n`, `\r\n` or a lone `\r` (as old Mac
/// editors and some exporters write them): [`str::lines`], with a lone carriage return also
/// ending a line.
pub fn csv_lines(text: &str) -> impl Iterator<Item = &str> {
    text.lines().flat_map(|l| l.split('\r'))
}

/// The cells of a CSV line, each [`unquoted`]: split at the commas outside double quotes, so
/// that a quoted cell with a comma in it (`"1,5"`, as spreadsheets with a decimal comma write
/// it) stays one cell, refused as one that is not a number.
pub fn csv_cells(line: &str) -> Vec<&str> {
    let mut cells = Vec::new();
    let (mut start, mut quoted) = (0, false);
    for (i, c) in line.char_indices() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => {
                cells.push(unquoted(&line[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    cells.push(unquoted(&line[start..]));
    cells
}

/// A CSV cell without its surrounding spaces and double quotes (a cell in quotes, as
/// spreadsheets write them, is its content).
pub fn unquoted(cell: &str) -> &str {
    let c = cell.trim();
    match c.strip_prefix('"').and_then(|c| c.strip_suffix('"')) {
        Some(inner) => inner.trim(),
        None => c,
    }
}

/// Whether a CSV line's cells hold a number (finite or not: `inf` and `nan` count, so that a
/// first line of them is refused as a row instead of skipped as a header). A first line
/// without one is a header; the queries and the waypoint files share this rule.
pub fn has_number(cells: &[&str]) -> bool {
    cells.iter().any(|c| c.parse::<f64>().is_ok())
}

/// `1st`, `2nd`, `3rd`, `4th`, … `11th`, `12th`, `13th`, `21st`, …
pub fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// The sentence for an empty cell of a comma list given to `what`, at `index` (from 0): the
/// values before it are numbers (`--start has an empty value after its 2nd number`, for
/// `1,1,`).
pub fn empty_value(what: &str, index: usize) -> String {
    if index == 0 {
        format!("{what} has an empty value before its first number")
    } else {
        format!(
            "{what} has an empty value after its {} number",
            ordinal(index)
        )
    }
}

/// Parses a comma-separated list of finite numbers, naming `what` in the error.
pub fn parse_numbers(what: &str, text: &str) -> Result<Vec<f64>, String> {
    let text = text.trim();
    if text.is_empty() {
        return Err(format!(
            "{what} is empty, but it needs comma-separated numbers"
        ));
    }
    let single = !text.contains(',');
    text.split(',')
        .enumerate()
        .map(|(i, cell)| {
            let cell = cell.trim();
            if cell.is_empty() {
                // (`1,1,`: a trailing comma, or two in a row, not a value that is '')
                return Err(empty_value(what, i));
            }
            // "value 1" only where there is a list to count in
            let which = if single {
                what.to_string()
            } else {
                format!("{what} value {}", i + 1)
            };
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(v) => Err(format!("{which} is {v}, which is not a finite number")),
                Err(_) => Err(format!("{which} is '{cell}', which is not a number")),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_are_named_as_typed() {
        let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let svg = ["--svg"];
        let typed = |a: &[&str]| typed_flag_in(&args(a), "--picture", &svg);
        assert_eq!(typed(&["plan", "s.toml", "--svg", "x.svg"]), "--svg");
        assert_eq!(typed(&["plan", "s.toml", "--svg=x.svg"]), "--svg");
        assert_eq!(
            typed(&["plan", "s.toml", "--picture", "x.svg"]),
            "--picture"
        );
        assert_eq!(typed(&["plan", "s.toml"]), "--picture");
        // the last one given; not a longer flag, nor a value after `--`
        assert_eq!(typed(&["--svg", "a", "--picture", "b"]), "--picture");
        assert_eq!(typed(&["--svgs", "a"]), "--picture");
        assert_eq!(typed(&["--picture", "a", "--", "--svg"]), "--picture");
    }

    #[test]
    fn numbers_name_the_flag() {
        assert_eq!(
            number_error("--timeout", "ten"),
            "--timeout is 'ten', but it must be a number (such as 2.5 or 1e-3)"
        );
        assert_eq!(
            number_error("--blend", ""),
            "--blend is empty, but it must be a number (such as 2.5 or 1e-3)"
        );
    }

    #[test]
    fn whole_numbers_name_the_flag_and_its_range() {
        let max = u64::MAX;
        assert_eq!(
            whole_error("--samples", "-1", 1, max),
            "--samples is -1, but it must be a whole number of at least 1"
        );
        assert_eq!(
            whole_error("--seed", "-1", 0, max),
            format!("--seed is -1, but it must be a whole number from 0 to {max}")
        );
        assert_eq!(
            whole_error("--k", "two", 1, max),
            "--k is 'two', but it must be a whole number of at least 1"
        );
        assert_eq!(
            whole_error("--k", "1e3", 1, max),
            "--k is 1e3, but it must be a whole number of at least 1"
        );
        assert_eq!(
            whole_error("--seed", "99999999999999999999", 0, max),
            format!("--seed is 99999999999999999999, but it must be at most {max}")
        );
    }

    #[test]
    fn parses_lists() {
        assert_eq!(
            parse_numbers("--start", "1, 2.5,-3").unwrap(),
            vec![1.0, 2.5, -3.0]
        );
        assert!(parse_numbers("--start", "1,x").unwrap_err().contains("'x'"));
        // commas in quotes do not split a CSV cell
        assert_eq!(csv_cells(r#""1,5", 2 ,"x""#), vec!["1,5", "2", "x"]);
        assert_eq!(csv_cells("1,,2"), vec!["1", "", "2"]);
        assert_eq!(csv_cells(""), vec![""]);
        assert!(parse_numbers("--start", "").unwrap_err().contains("empty"));
        assert!(
            parse_numbers("--start", "1,inf")
                .unwrap_err()
                .contains("finite")
        );
        // a list's values are counted; a single value is not
        assert_eq!(
            parse_numbers("--start", "1,x").unwrap_err(),
            "--start value 2 is 'x', which is not a number"
        );
        assert_eq!(
            parse_numbers("--vmax", "x").unwrap_err(),
            "--vmax is 'x', which is not a number"
        );
        // an empty value (a trailing comma, two in a row) is said as such
        assert_eq!(
            parse_numbers("--start", "1,1,").unwrap_err(),
            "--start has an empty value after its 2nd number"
        );
        assert_eq!(
            parse_numbers("--start", "1,,2").unwrap_err(),
            "--start has an empty value after its 1st number"
        );
        assert_eq!(
            parse_numbers("--goal", ",1").unwrap_err(),
            "--goal has an empty value before its first number"
        );
        let th: Vec<String> = [1, 2, 3, 4, 11, 12, 13, 21, 22, 101, 111]
            .into_iter()
            .map(ordinal)
            .collect();
        assert_eq!(
            th,
            [
                "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "101st",
                "111th"
            ]
        );
    }
}
