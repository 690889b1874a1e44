//! Glue from a planned path to a timed trajectory (`prm plan --trajectory`): parses the limit
//! flags, times the path with `prm-trajectory`, and writes CSV or JSON atomically.

use std::path::{Path as FsPath, PathBuf};

use prm_core::Path;
use prm_trajectory::{Limits, PathOptions, PathTiming, time_path_with};

use crate::args::{TimingFlags, parse_numbers};
use crate::error::{CliError, CliResult};
use crate::job::LoadedScene;
use crate::output::write_atomic;

/// Default velocity limit per joint when `--vmax` is not given.
pub const DEFAULT_VMAX: f64 = 1.0;
/// Default acceleration limit per joint when `--amax` is not given.
pub const DEFAULT_AMAX: f64 = 2.0;

/// The rows of a trajectory file.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Rows {
    /// This many, evenly spaced from the start to the end (`--traj-samples`).
    Evenly(usize),
    /// Every this many seconds, the last at the end (`--traj-dt`).
    Every(f64),
}

/// A validated request to time the planned path.
#[derive(Debug, Clone)]
pub struct TimingRequest {
    file: Option<PathBuf>,
    limits: Vec<Limits>,
    timing: PathTiming,
    rows: Rows,
}

/// What was timed and written.
#[derive(Debug, Clone)]
pub struct TimedSummary {
    /// Duration of the trajectory in seconds.
    pub duration: f64,
    /// The file written, if any.
    pub file: Option<String>,
    /// Rows written (or sampled).
    pub rows: usize,
    /// The timed path.
    pub timed: prm_trajectory::TimedPath,
    /// The blends shrunk to keep the motion collision-free, if any.
    pub shrunk: Option<Shrunk>,
}

/// Parses a per-joint limit flag: one value for all joints or one per joint, each > 0.
pub fn per_joint(flag: &str, text: Option<&str>, default: f64, dof: usize) -> CliResult<Vec<f64>> {
    let values = match text {
        None => vec![default],
        Some(t) => parse_numbers(flag, t).map_err(CliError::input)?,
    };
    for (i, v) in values.iter().enumerate() {
        if *v <= 0.0 {
            let which = if values.len() == 1 {
                flag.to_string()
            } else {
                format!("{flag} value {}", i + 1)
            };
            return Err(CliError::input(format!(
                "{which} is {v}, but a limit must be greater than 0"
            )));
        }
    }
    match values.len() {
        1 => Ok(vec![values[0]; dof]),
        n if n == dof => Ok(values),
        n => Err(CliError::input(format!(
            "{flag} has {n} values, but the robot has {dof} joints (give one value or {dof})"
        ))),
    }
}

impl TimingRequest {
    /// The request the flags describe, or `None` without `--trajectory`, `--plot` or
    /// `--html`.
    ///
    /// # Errors
    /// A [`CliError`] (exit 2) for a limit that is not positive, a limit list of the wrong
    /// length, a bad blend tolerance, row count or time step, a trajectory file that does not
    /// end in `.csv` or `.json`, and for flags that need an output not asked for.
    pub fn from_flags(flags: &TimingFlags, dof: usize) -> CliResult<Option<Self>> {
        for (given, flag) in [
            (flags.traj_samples.is_some(), "--traj-samples"),
            (flags.traj_dt.is_some(), "--traj-dt"),
        ] {
            if given && flags.trajectory.is_none() {
                return Err(CliError::input(format!(
                    "{flag} needs --trajectory, whose rows it sets"
                )));
            }
        }
        if flags.trajectory.is_none() && flags.plot.is_none() && flags.html.is_none() {
            if flags.vmax.is_some() || flags.amax.is_some() || flags.blend.is_some() {
                return Err(CliError::input(
                    "--vmax, --amax and --blend time the path and need --trajectory, --plot or --html",
                ));
            }
            return Ok(None);
        }
        if let Some(file) = &flags.trajectory {
            let ext = file.extension().and_then(|e| e.to_str()).unwrap_or("");
            if !matches!(ext, "csv" | "json") {
                return Err(CliError::input(format!(
                    "--trajectory {}: the file must end in .csv or .json",
                    file.display()
                )));
            }
        }
        let vmax = per_joint("--vmax", flags.vmax.as_deref(), DEFAULT_VMAX, dof)?;
        let amax = per_joint("--amax", flags.amax.as_deref(), DEFAULT_AMAX, dof)?;
        let limits = vmax
            .iter()
            .zip(&amax)
            .map(|(&v, &a)| Limits::new(v, a))
            .collect();
        let timing = match flags.blend {
            None => PathTiming::StopAtWaypoints,
            Some(t) if t.is_finite() && t >= 0.0 => PathTiming::Blended { tolerance: t },
            Some(t) => {
                return Err(CliError::input(format!(
                    "--blend is {t}, but the tolerance must be a number of 0 or more"
                )));
            }
        };
        let rows = match (flags.traj_dt, flags.traj_samples.unwrap_or(101)) {
            (Some(dt), _) if dt.is_finite() && dt > 0.0 => Rows::Every(dt),
            (Some(dt), _) => {
                return Err(CliError::input(format!(
                    "--traj-dt is {dt}, but it must be a positive number of seconds"
                )));
            }
            (None, n) if n < 2 => {
                return Err(CliError::input(format!(
                    "--traj-samples is {n}, but it must be at least 2"
                )));
            }
            (None, n) => Rows::Evenly(n),
        };
        Ok(Some(Self {
            file: flags.trajectory.clone(),
            limits,
            timing,
            rows,
        }))
    }

    /// The per-joint velocity limits.
    pub fn vmax(&self) -> Vec<f64> {
        self.limits.iter().map(|l| l.vmax).collect()
    }

    /// The per-joint acceleration limits.
    pub fn amax(&self) -> Vec<f64> {
        self.limits.iter().map(|l| l.amax).collect()
    }

    /// Times `path` and writes the trajectory file (when one was asked for). With blends,
    /// which leave the path's straight segments, the timed motion is checked in `scene` (as
    /// [`check_timed`](crate::commands::traj::scene_path::check_timed) checks it), and
    /// the blend nearest each collision is shrunk until the motion is free (see
    /// [`time_free`](Self::time_free)).
    pub fn time_and_write(&self, path: &Path, scene: &LoadedScene) -> CliResult<TimedSummary> {
        let waypoints: Vec<&[f64]> = path.waypoints().collect();
        let (timed, shrunk) = self.time_free(&waypoints, scene)?;
        let samples = match self.rows {
            Rows::Evenly(n) => timed.sample_evenly(n),
            Rows::Every(dt) => {
                // (said with the flag: the library's error would name its `dt`)
                let rows = (timed.duration() / dt).ceil() + 1.0;
                if rows > crate::commands::traj::emit::MAX_ROWS {
                    return Err(CliError::input(format!(
                        "--traj-dt {dt} would write {} rows for the {} s motion, more than {}; give a longer step",
                        crate::commands::traj::emit::num(rows),
                        crate::commands::traj::emit::num(timed.duration()),
                        crate::commands::traj::emit::num(crate::commands::traj::emit::MAX_ROWS)
                    )));
                }
                timed.trajectory().sample_every(dt)
            }
        }
        .map_err(|e| CliError::input(format!("sampling the timed path: {e}")))?;
        if let Some(file) = &self.file {
            use crate::commands::traj::emit;
            let is_json = file.extension().is_some_and(|e| e == "json");
            let text = if is_json {
                // the shape of `prm traj path`'s JSON: its "waypoints" and "summary" too
                let summary = emit::path_summary(&timed, waypoints.len(), self.timing);
                emit::path_json(&timed, &samples, &summary, &serde_json::Map::new())
            } else {
                emit::csv(path.dof(), &samples)
            };
            write_atomic(file, text.as_bytes())?;
        }
        Ok(TimedSummary {
            duration: timed.duration(),
            file: self.file.as_ref().map(|f| f.display().to_string()),
            rows: samples.len(),
            timed,
            shrunk,
        })
    }

    /// Times `waypoints`. With blends, a motion that collides gets the blend nearest the
    /// collision (in time) halved, and is timed and checked again, until it is free: a
    /// blend is shrunk only where it needs to be, and the motion still leaves the path by at
    /// most the tolerance asked for. A blend below 1/1024 of the tolerance is dropped (the
    /// motion then stays on the path at that waypoint, whose segments were checked); after
    /// [`MAX_SHRINKS`] rounds every blend is. The blends shrunk are reported beside the
    /// motion.
    ///
    /// # Errors
    /// The timing's errors, and the collision when no blend is left to shrink (a motion on
    /// the path that collides: a path whose segments were not checked in this scene).
    fn time_free(
        &self,
        waypoints: &[&[f64]],
        scene: &LoadedScene,
    ) -> CliResult<(prm_trajectory::TimedPath, Option<Shrunk>)> {
        let time = |each: &[f64]| {
            let options = PathOptions {
                waypoint_tolerances: each.to_vec(),
                ..PathOptions::with_timing(self.timing)
            };
            time_path_with(waypoints, &self.limits, &options)
                .map_err(|e| CliError::input(format!("timing the path: {e}")))
        };
        let PathTiming::Blended { tolerance } = self.timing else {
            return Ok((time(&[])?, None));
        };
        let (vmax, amax) = (self.vmax(), self.amax());
        let mut each = vec![tolerance; waypoints.len()];
        let mut rounds = 0;
        loop {
            let timed = time(&each)?;
            let Some(hit) = crate::commands::traj::scene_path::first_timed_collision(
                scene, &timed, &vmax, &amax,
            ) else {
                let corners = waypoints.len().saturating_sub(2);
                let small: Vec<f64> = each.iter().copied().filter(|&t| t < tolerance).collect();
                let shrunk = (!small.is_empty()).then(|| Shrunk {
                    blends: small.len(),
                    corners,
                    smallest: small.iter().copied().fold(f64::INFINITY, f64::min),
                });
                return Ok((timed, shrunk));
            };
            rounds += 1;
            if rounds > MAX_SHRINKS && each.iter().any(|&t| t > 0.0) {
                each.fill(0.0);
                continue;
            }
            // the blend whose middle is nearest the collision (blends do not overlap, and
            // between them the motion is on the path), of those that can still shrink
            let times = timed.waypoint_times();
            let inner = 1..waypoints.len().saturating_sub(1);
            let Some(k) = inner.filter(|&i| each[i] > 0.0).min_by(|&a, &b| {
                (times[a] - hit.t)
                    .abs()
                    .total_cmp(&(times[b] - hit.t).abs())
            }) else {
                return Err(hit.error());
            };
            let half = each[k] / 2.0;
            each[k] = if half < tolerance / 1024.0 { 0.0 } else { half };
        }
    }
}

/// Rounds of [`TimingRequest::time_free`] before every blend is dropped.
const MAX_SHRINKS: usize = 256;

/// Blends [`TimingRequest::time_free`] shrank so that the timed motion is collision-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shrunk {
    /// Waypoints whose blend is smaller than the tolerance asked for (0 for none).
    pub blends: usize,
    /// Waypoints that can have a blend (all but the ends).
    pub corners: usize,
    /// The smallest blend tolerance left (0 when one was dropped).
    pub smallest: f64,
}

/// Samples per trajectory plot and HTML animation (independent of the trajectory file's
/// rows).
const PLOT_SAMPLES: usize = 1000;

/// The drawings of a timed path: `--plot` (position, velocity and acceleration against
/// time, at `size`) and `--html` (the robot moving in its scene, drawn in `projection`), as
/// `prm plan` and `prm query` write them.
pub struct Drawings<'a> {
    /// The `--plot` file.
    pub plot: Option<&'a FsPath>,
    /// The `--html` file.
    pub html: Option<&'a FsPath>,
    /// The plot's `--size` (`WxH`).
    pub size: Option<&'a str>,
    /// The plane a 3-D scene is drawn in.
    pub projection: crate::render::scene::Projection,
}

impl Drawings<'_> {
    /// Writes the drawings asked for of `timed` (timed by `request`) in `loaded`'s scene.
    ///
    /// # Errors
    /// A [`CliError`] when a drawing cannot be made or written.
    pub fn write(
        &self,
        timed: &TimedSummary,
        request: &TimingRequest,
        loaded: &LoadedScene,
    ) -> CliResult {
        if self.plot.is_none() && self.html.is_none() {
            return Ok(());
        }
        let unit = crate::draw::unit_of(&loaded.scene);
        let plot = crate::draw::traj_plot(
            &timed
                .timed
                .sample_evenly(PLOT_SAMPLES)
                .map_err(|e| CliError::input(format!("sampling the timed path: {e}")))?,
            timed.timed.waypoint_times(),
            Some(request.vmax()),
            Some(request.amax()),
            unit,
        );
        if let Some(file) = self.plot {
            crate::draw::write_traj_plot(file, &plot, self.size)?;
        }
        if let Some(file) = self.html {
            crate::draw::write_html(
                file,
                &loaded.scene,
                &timed.timed,
                Some(plot),
                PLOT_SAMPLES / 2,
                self.projection,
            )?;
        }
        Ok(())
    }
}

/// The `trajectory` object of `prm plan --json` and `prm query --json`: the duration, and
/// the file and its rows when one was written.
pub fn summary_json(t: &TimedSummary) -> serde_json::Value {
    serde_json::json!({
        "duration_s": t.duration,
        "file": t.file,
        "rows": t.file.as_ref().map(|_| t.rows),
        "blends_shrunk": t.shrunk.map_or(0, |s| s.blends),
        "smallest_blend": t.shrunk.map(|s| s.smallest),
    })
}

/// The `trajectory` line of `prm plan`'s and `prm query`'s summaries.
pub fn summary_line(t: &TimedSummary) -> String {
    let shrunk = t.shrunk.map_or_else(String::new, |s| {
        format!(
            "; blends shrunk at {} of {} waypoints to keep the motion collision-free (the smallest {})",
            s.blends,
            s.corners,
            crate::commands::traj::emit::num(s.smallest)
        )
    });
    match &t.file {
        Some(f) => format!(
            "trajectory {:.4} s, written to {} ({}){shrunk}",
            t.duration,
            f,
            crate::output::count(t.rows as u32, "row")
        ),
        None => format!("trajectory {:.4} s{shrunk}", t.duration),
    }
}
