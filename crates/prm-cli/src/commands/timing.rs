//! Glue from a planned path to a timed trajectory (`prm plan --trajectory`): parses the limit
//! flags, times the path with `prm-trajectory`, and writes CSV or JSON atomically.

use std::path::PathBuf;

use prm_core::Path;
use prm_trajectory::{Limits, PathTiming, time_path};

use crate::args::{TimingFlags, parse_numbers};
use crate::error::{CliError, CliResult};
use crate::job::LoadedScene;
use crate::output::write_atomic;

/// Default velocity limit per joint when `--vmax` is not given.
pub const DEFAULT_VMAX: f64 = 1.0;
/// Default acceleration limit per joint when `--amax` is not given.
pub const DEFAULT_AMAX: f64 = 2.0;

/// A validated request to time the planned path.
#[derive(Debug, Clone)]
pub struct TimingRequest {
    file: Option<PathBuf>,
    limits: Vec<Limits>,
    timing: PathTiming,
    rows: usize,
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
    /// The request the flags describe, or `None` without `--trajectory`.
    pub fn from_flags(flags: &TimingFlags, dof: usize) -> CliResult<Option<Self>> {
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
        let rows = flags.traj_samples.unwrap_or(101);
        if rows < 2 {
            return Err(CliError::input(format!(
                "--traj-samples is {rows}, but it must be at least 2"
            )));
        }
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
    /// which leave the path's straight segments, the timed motion is first checked in `scene`
    /// (see [`check_timed`](crate::commands::traj::scene_path::check_timed)): a motion
    /// that collides is an error, and no file is written.
    pub fn time_and_write(&self, path: &Path, scene: &LoadedScene) -> CliResult<TimedSummary> {
        let waypoints: Vec<&[f64]> = path.waypoints().collect();
        let timed = time_path(&waypoints, &self.limits, self.timing)
            .map_err(|e| CliError::input(format!("timing the path: {e}")))?;
        if let PathTiming::Blended { .. } = self.timing {
            crate::commands::traj::scene_path::check_timed(
                scene,
                &timed,
                &self.vmax(),
                &self.amax(),
            )?;
        }
        let samples = timed
            .sample_evenly(self.rows)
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
        })
    }
}
