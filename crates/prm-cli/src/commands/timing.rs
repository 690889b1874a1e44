//! Glue from a planned path to a timed trajectory (`prm plan --trajectory`): parses the limit
//! flags, times the path with `prm-trajectory`, and writes CSV or JSON atomically.

use std::path::{Path as FsPath, PathBuf};

use prm_core::{Path, Termination};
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
            let given: Vec<&str> = [
                (flags.vmax.is_some(), "--vmax"),
                (flags.amax.is_some(), "--amax"),
                (flags.blend.is_some(), "--blend"),
            ]
            .into_iter()
            .filter_map(|(g, f)| g.then_some(f))
            .collect();
            if let Some((last, rest)) = given.split_last() {
                let named = if rest.is_empty() {
                    format!("{last} times")
                } else {
                    format!("{} and {last} time", rest.join(", "))
                };
                return Err(CliError::input(format!(
                    "{named} the path and need{} --trajectory, --plot or --html",
                    if rest.is_empty() { "s" } else { "" }
                )));
            }
            return Ok(None);
        }
        if let Some(file) = &flags.trajectory {
            check_trajectory_file(file)?;
        }
        if let Some(file) = &flags.html {
            check_page_file(file)?;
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

    /// Times `path` and writes the trajectory file (when one was asked for). The timed motion
    /// is checked in `scene` (see
    /// [`timed_collisions`](crate::commands::traj::scene_path::timed_collisions)); with
    /// blends, which leave the path's straight segments, the blend nearest each collision is
    /// shrunk until the motion is free, or until the deadline of `until` has passed (see
    /// [`time_free`](Self::time_free)).
    pub fn time_and_write(
        &self,
        path: &Path,
        scene: &LoadedScene,
        until: &Termination,
    ) -> CliResult<TimedSummary> {
        let waypoints: Vec<&[f64]> = path.waypoints().collect();
        let (timed, shrunk) = self.time_free(&waypoints, scene, until)?;
        let times = match self.rows {
            Rows::Evenly(n) => timed.trajectory().times_evenly(n),
            Rows::Every(dt) => {
                // (said with the flag: the library's error would name its `dt`)
                let rows = (timed.duration() / dt).ceil() + 1.0;
                if rows > crate::commands::traj::emit::MAX_ROWS {
                    return Err(CliError::input(format!(
                        "--traj-dt {} would write {} rows for the {} s motion, more than {}; give a longer step",
                        crate::commands::traj::emit::num(dt),
                        crate::commands::traj::emit::num(rows),
                        crate::commands::traj::emit::num(timed.duration()),
                        crate::commands::traj::emit::num(crate::commands::traj::emit::MAX_ROWS)
                    )));
                }
                timed.trajectory().times_every(dt)
            }
        }
        .map_err(|e| CliError::input(format!("sampling the timed path: {e}")))?;
        let samples = crate::commands::traj::emit::Rows::sample(timed.trajectory(), &times);
        drop(times);
        if let Some(file) = &self.file {
            use crate::commands::traj::emit;
            let text = if is_json(file) {
                // the shape of `prm traj path`'s JSON: its "waypoints" and "summary" too, and
                // the blends shrunk
                let mut summary = emit::path_summary(&timed, waypoints.len(), self.timing);
                // (only when a blend was shrunk: else the file is `prm traj path`'s, key for key)
                let mut extra = serde_json::Map::new();
                if let Some(s) = &shrunk {
                    summary.push_str(&format!("; {}", s.sentence()));
                    extra.insert("shrunk_waypoints".into(), s.waypoints.clone().into());
                    extra.insert("dropped_waypoints".into(), s.dropped.clone().into());
                    extra.insert(
                        "shrinking_stopped_by_timeout".into(),
                        s.stopped_by_timeout.is_some().into(),
                    );
                }
                emit::path_json(&timed, &samples, &summary, &extra)
            } else {
                emit::csv(&samples)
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

    /// Times `waypoints`. Without blends, the motion (on the path, stopping at every waypoint)
    /// is checked and refused should it collide. With blends, every stretch of the motion that
    /// collides on the path's own segments refuses it at once (no blend can help), and every
    /// other gets the blend whose middle is nearest it (in time) shrunk to half of how near it
    /// passes its waypoint, and the motion is timed and checked again, until it is free: a blend is
    /// shrunk only where it needs to be, and the motion still leaves the path by at most the
    /// tolerance asked for. A blend halved [`MAX_HALVINGS`] times is dropped (the motion then
    /// stays on the path at that waypoint, whose segments were checked).
    ///
    /// Halving overshoots (a blend that collided at 0.3 may have been free at 0.29, not only
    /// at 0.15), so the blends shrunk, not those dropped, then grow back by bisection between
    /// the last size found free and the last found to collide, [`GROWTH_ROUNDS`] rounds of
    /// all of them at once: each is set to its midpoint and the motion timed and checked; a
    /// blend whose stretch then collides goes back to its free size (the midpoint is its new
    /// colliding size), the others keep the midpoint. The motion returned is always one that
    /// was checked and found free: the last such. The blends shrunk are reported beside it.
    ///
    /// The deadline of `until` (`prm plan --timeout`) bounds the shrinking, checked before
    /// each round (a check under way is not interrupted): when it has passed while a motion
    /// still collides, the blends colliding are dropped at once, and the motion is timed and
    /// checked once more; should it collide still (a blend dropped can make its neighbours
    /// smaller, and a smaller blend cut into what a larger one passed), every blend is dropped,
    /// and the motion is the path itself, checked too. When it passes while
    /// the blends grow back, they keep the sizes of the last motion found free. Either is said
    /// in the report ([`Shrunk::stopped_by_timeout`]).
    ///
    /// # Errors
    /// The timing's errors, and a collision on the path itself (which the planning's own
    /// checks missed), with or without blends.
    fn time_free(
        &self,
        waypoints: &[&[f64]],
        scene: &LoadedScene,
        until: &Termination,
    ) -> CliResult<(prm_trajectory::TimedPath, Option<Shrunk>)> {
        let time = |each: &[f64]| {
            let options = PathOptions {
                waypoint_tolerances: each.to_vec(),
                ..PathOptions::with_timing(self.timing)
            };
            time_path_with(waypoints, &self.limits, &options).map_err(|e| {
                CliError::input(format!("timing the path under --vmax and --amax: {e}"))
            })
        };
        let collisions = |timed: &prm_trajectory::TimedPath| {
            crate::commands::traj::scene_path::timed_collisions(scene, timed, true)
        };
        let PathTiming::Blended { tolerance } = self.timing else {
            // on the path, stopping at every waypoint: checked all the same (a path planned
            // with sampled arm edges, or at a coarse resolution, can collide between samples)
            let timed = time(&[])?;
            return match collisions(&timed).first() {
                Some(hit) => Err(hit.on_path_error()),
                None => Ok((timed, None)),
            };
        };
        let n = waypoints.len();
        let mut each = vec![tolerance; n];
        let mut halved = vec![0u32; n];
        // per blend, the last size at which its stretch collided
        let mut colliding = vec![tolerance; n];
        let mut stopped = None;
        let mut timed = loop {
            let timed = time(&each)?;
            let hits = collisions(&timed);
            let Some(first) = hits.first() else {
                break timed;
            };
            // a stretch that starts on the path's own segments collides whatever the blends
            // (shrinking them only lengthens the straight stretches): no rounds for it
            if let Some(on_path) = hits.iter().find(|h| on_polyline(&h.q, waypoints)) {
                return Err(on_path.on_path_error());
            }
            // each stretch's blend, of those that can still shrink (blends do not overlap,
            // and between them the motion is on the path)
            let picked = nearest_blends(&hits, timed.waypoint_times(), |i| each[i] > 0.0);
            if picked.is_empty() {
                return Err(first.on_path_error());
            }
            if until.timed_out() {
                // no more rounds: the blends colliding dropped (their waypoints then on the
                // path), the motion checked once more, else the path itself
                stopped = Some(StoppedAt::Shrinking);
                for k in picked {
                    each[k] = 0.0;
                }
                let t = time(&each)?;
                if collisions(&t).is_empty() {
                    break t;
                }
                each.fill(0.0);
                let path = time(&each)?;
                if let Some(hit) = collisions(&path).first() {
                    return Err(hit.on_path_error());
                }
                break path;
            }
            let times = timed.waypoint_times();
            for k in picked {
                // half of how near the motion passes the waypoint (a blend its segments
                // keep below the tolerance shrinks at once), or of the tolerance
                let q = timed.sample(times[k]).position;
                let near = q
                    .iter()
                    .zip(waypoints[k])
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    .sqrt();
                colliding[k] = each[k].min(near);
                halved[k] += 1;
                each[k] = if halved[k] > MAX_HALVINGS {
                    0.0
                } else {
                    0.5 * colliding[k]
                };
            }
        };
        // the blends shrunk (not dropped) grow back towards the sizes that collided
        let growing: Vec<usize> = (1..n.saturating_sub(1))
            .filter(|&i| each[i] > 0.0 && each[i] < tolerance)
            .collect();
        if !growing.is_empty() && stopped.is_none() {
            let mut free = each.clone();
            for _ in 0..GROWTH_ROUNDS {
                if until.timed_out() {
                    stopped = Some(StoppedAt::Growing);
                    break;
                }
                let mut trial = free.clone();
                for &k in &growing {
                    trial[k] = 0.5 * (free[k] + colliding[k]);
                }
                let t = time(&trial)?;
                let hits = collisions(&t);
                if hits.is_empty() {
                    (timed, each) = (t, trial.clone());
                    free = trial;
                    continue;
                }
                let back = nearest_blends(&hits, t.waypoint_times(), |i| {
                    growing.binary_search(&i).is_ok()
                });
                for &k in &growing {
                    if back.binary_search(&k).is_ok() {
                        colliding[k] = trial[k];
                    } else {
                        free[k] = trial[k];
                    }
                }
            }
            // the sizes the last round left, unless they are those of the motion kept
            if free != each && stopped.is_none() {
                if until.timed_out() {
                    stopped = Some(StoppedAt::Growing);
                } else {
                    let t = time(&free)?;
                    if collisions(&t).is_empty() {
                        (timed, each) = (t, free);
                    }
                }
            }
        }
        let shrunk: Vec<usize> = (1..n.saturating_sub(1))
            .filter(|&i| each[i] < tolerance)
            .collect();
        let report = (!shrunk.is_empty()).then(|| Shrunk {
            smallest: shrunk
                .iter()
                .map(|&i| each[i])
                .fold(f64::INFINITY, f64::min),
            dropped: shrunk.iter().copied().filter(|&i| each[i] == 0.0).collect(),
            waypoints: shrunk,
            inner: n.saturating_sub(2),
            stopped_by_timeout: stopped,
        });
        Ok((timed, report))
    }
}

/// Whether `q` lies on the polyline through `waypoints` (to a relative 1e-9 of the
/// coordinates' size, far above the rounding of the timed motion's straight stretches, far
/// below any blend that could be shrunk).
pub(crate) fn on_polyline(q: &[f64], waypoints: &[&[f64]]) -> bool {
    let scale = 1.0 + q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let near = 1e-9 * scale;
    let dist2 = |a: &[f64], b: &[f64]| -> f64 {
        // the distance from q to the segment a-b, squared
        let ab: f64 = a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum();
        let t = if ab > 0.0 {
            let along: f64 = q
                .iter()
                .zip(a.iter().zip(b))
                .map(|(p, (x, y))| (p - x) * (y - x))
                .sum();
            (along / ab).clamp(0.0, 1.0)
        } else {
            0.0
        };
        q.iter()
            .zip(a.iter().zip(b))
            .map(|(p, (x, y))| (p - (x + t * (y - x))).powi(2))
            .sum()
    };
    match waypoints {
        [] => false,
        [only] => dist2(only, only) <= near * near,
        _ => waypoints
            .windows(2)
            .any(|w| dist2(w[0], w[1]) <= near * near),
    }
}

/// For each collision of `hits`, the blend whose middle is nearest it in time: the inner
/// waypoint (of the path timed at `times`) nearest it of those that `open` says can change.
/// Each blend once, in increasing order.
fn nearest_blends(
    hits: &[crate::commands::traj::scene_path::TimedCollision],
    times: &[f64],
    open: impl Fn(usize) -> bool,
) -> Vec<usize> {
    let mut picked: Vec<usize> = hits
        .iter()
        .filter_map(|hit| {
            (1..times.len().saturating_sub(1))
                .filter(|&i| open(i))
                .min_by(|&a, &b| {
                    (times[a] - hit.t)
                        .abs()
                        .total_cmp(&(times[b] - hit.t).abs())
                })
        })
        .collect();
    picked.sort_unstable();
    picked.dedup();
    picked
}

/// Rounds of bisection in which [`TimingRequest::time_free`] grows the blends it shrank
/// back towards the sizes that collided: each round halves the interval between the size
/// found free and the one found to collide of every such blend, from half of the latter, so
/// that a blend ends less than 1/64 of the size that last collided below the boundary between
/// them.
const GROWTH_ROUNDS: u32 = 5;

/// Halvings of one blend before [`TimingRequest::time_free`] drops it (1/4096 of how near
/// the blend passed its waypoint at first).
const MAX_HALVINGS: u32 = 12;

/// Blends [`TimingRequest::time_free`] shrank so that the timed motion is collision-free.
#[derive(Debug, Clone, PartialEq)]
pub struct Shrunk {
    /// The waypoints (indices into the path) whose blend is smaller than the tolerance asked
    /// for.
    pub waypoints: Vec<usize>,
    /// Waypoints that can have a blend (all but the two ends).
    pub inner: usize,
    /// The smallest blend tolerance left (0 when one was dropped: the motion is on the path
    /// there).
    pub smallest: f64,
    /// The waypoints (of `waypoints`) whose blend was dropped.
    pub dropped: Vec<usize>,
    /// Where the deadline (`prm plan --timeout`) stopped the shrinking, if it did.
    pub stopped_by_timeout: Option<StoppedAt>,
}

/// Where the deadline stopped [`TimingRequest::time_free`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StoppedAt {
    /// While the motion still collided: the blends colliding were dropped.
    Shrinking,
    /// While the blends shrunk grew back: they are smaller than they could be.
    Growing,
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

/// The `trajectory` object of `prm plan --json` and `prm query --json`: the duration, the
/// file and its rows when one was written, and the blends shrunk (`shrunk_waypoints`:
/// indices into `path`).
pub fn summary_json(t: &TimedSummary) -> serde_json::Value {
    serde_json::json!({
        "duration_s": t.duration,
        "file": t.file,
        "rows": t.file.as_ref().map(|_| t.rows),
        "blends_shrunk": t.shrunk.as_ref().map_or(0, |s| s.waypoints.len()),
        "shrunk_waypoints": t.shrunk.as_ref().map_or(&[][..], |s| &s.waypoints[..]),
        "dropped_waypoints": t.shrunk.as_ref().map_or(&[][..], |s| &s.dropped[..]),
        "smallest_blend": t.shrunk.as_ref().map(|s| s.smallest),
        "shrinking_stopped_by_timeout": t.shrunk.as_ref().is_some_and(|s| s.stopped_by_timeout.is_some()),
    })
}

/// The `trajectory` entry of `prm plan --json` and `prm query --json` for a path that was to
/// be timed: why the timing or its drawings `failed`, else the [`summary_json`] of `timed`
/// (`None` when there is neither: nothing was timed).
pub fn trajectory_entry(
    failed: Option<&CliError>,
    timed: Option<&TimedSummary>,
) -> Option<serde_json::Value> {
    match (failed, timed) {
        (Some(e), _) => Some(serde_json::json!({ "error": e.message })),
        (None, Some(t)) => Some(summary_json(t)),
        (None, None) => None,
    }
}

/// Waypoints a sentence names before it counts the rest.
const NAMED_WAYPOINTS: usize = 5;

impl Shrunk {
    /// `blends shrunk at 2 of 24 inner waypoints (waypoints 4 and 17; the smallest to 0.0125)
    /// to keep the motion collision-free`, waypoints counted from 1 as in other messages; one
    /// blend is `blend shrunk at 1 of 24 inner waypoints (waypoint 4, to 0.0125)`, and all of
    /// them `at the one inner waypoint`, `at both inner waypoints`, `at all 5 inner waypoints`.
    pub fn sentence(&self) -> String {
        let names: Vec<String> = self
            .waypoints
            .iter()
            .take(NAMED_WAYPOINTS)
            .map(|i| (i + 1).to_string())
            .collect();
        let more = self.waypoints.len().saturating_sub(NAMED_WAYPOINTS);
        let listed = match (names.len(), more) {
            (1, _) => format!("waypoint {}", names[0]),
            (_, 0) => format!(
                "waypoints {} and {}",
                names[..names.len() - 1].join(", "),
                names[names.len() - 1]
            ),
            _ => format!("waypoints {} and {more} more", names.join(", ")),
        };
        let dropped = self.dropped.len();
        let smallest = match (self.waypoints.len(), dropped) {
            (1, 0) => format!(", to {}", short(self.smallest)),
            (1, _) => ", dropped: the motion keeps to the path there".to_string(),
            (_, 0) => format!("; the smallest to {}", short(self.smallest)),
            (_, 1) => "; one dropped: the motion keeps to the path there".to_string(),
            (_, k) => format!("; {k} dropped: the motion keeps to the path there"),
        };
        let (k, n) = (self.waypoints.len(), self.inner);
        let (blends, at) = match (k, n) {
            (_, 1) => ("blend", "at the one inner waypoint".to_string()),
            (2, 2) => ("blends", "at both inner waypoints".to_string()),
            (1, n) => ("blend", format!("at 1 of {n} inner waypoints")),
            (k, n) if k == n => ("blends", format!("at all {n} inner waypoints")),
            (k, n) => ("blends", format!("at {k} of {n} inner waypoints")),
        };
        let stopped = match self.stopped_by_timeout {
            None => "",
            Some(StoppedAt::Shrinking) => {
                "; the time limit stopped the shrinking: the blends still colliding were dropped"
            }
            Some(StoppedAt::Growing) => {
                "; the time limit stopped the growth back towards the sizes that collide"
            }
        };
        format!(
            "{blends} shrunk {at} ({listed}{smallest}) to keep the motion collision-free{stopped}"
        )
    }
}

/// A duration in seconds for a summary line: 4 decimals, or its shortest exact form where
/// those would say too little or too much (`1e-7`, `3.2e12`).
pub(crate) fn seconds(x: f64) -> String {
    if x == 0.0 || (1e-3..1e9).contains(&x.abs()) {
        format!("{x:.4}")
    } else {
        crate::commands::traj::emit::num(x)
    }
}

/// The `trajectory` line of `prm plan`'s and `prm query`'s summaries.
pub fn summary_line(t: &TimedSummary) -> String {
    let shrunk = t
        .shrunk
        .as_ref()
        .map_or_else(String::new, |s| format!("; {}", s.sentence()));
    match &t.file {
        Some(f) => format!(
            "trajectory {} s, written to {} ({}){shrunk}",
            seconds(t.duration),
            f,
            crate::output::count(t.rows as u32, "row")
        ),
        None => format!("trajectory {} s{shrunk}", seconds(t.duration)),
    }
}

/// Whether a trajectory file is written as JSON: its name ends in `.json` (in any case).
fn is_json(file: &FsPath) -> bool {
    file.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

/// A `--trajectory` file must end in `.csv` or `.json` (in any case), which sets its format;
/// a device or pipe (`/dev/null`) takes CSV.
fn check_trajectory_file(file: &FsPath) -> CliResult {
    check_named_output("--trajectory", file, "the file", &["csv", "json"])
}

/// An `--html` file must end in `.html` or `.htm` (in any case), or be a device or pipe.
fn check_page_file(file: &FsPath) -> CliResult {
    check_named_output("--html", file, "the page", &["html", "htm"])
}

/// An output of `flag` must end in one of `extensions` (in any case) or be a device or pipe
/// (written in place); standard output is refused, since the summary or the JSON answer is
/// written there, and so is a name that cannot be an output, saying why (a folder).
fn check_named_output(flag: &str, file: &FsPath, what: &str, extensions: &[&str]) -> CliResult {
    use crate::output::{Target, target_of};
    match target_of(file) {
        Ok(Target::Stdout) => Err(CliError::input(format!(
            "{flag} {}: standard output takes the summary (or the JSON answer); write {what} to a file{}",
            file.display(),
            if flag == "--trajectory" {
                ", or time the answer with `prm traj path --waypoints ANSWER.json -o -`"
            } else {
                ""
            }
        ))),
        Ok(Target::Direct | Target::Stderr) => Ok(()),
        // (a folder, a new file in /dev: why, not what its name should end in)
        Err(why) => Err(CliError::input(format!("{flag} {}: {why}", file.display()))),
        Ok(Target::File) => {
            let ext = file.extension().and_then(|e| e.to_str()).unwrap_or("");
            if extensions.iter().any(|e| ext.eq_ignore_ascii_case(e)) {
                return Ok(());
            }
            let names: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
            Err(CliError::input(format!(
                "{flag} {}: {what} must end in {}, or be a device such as /dev/null",
                file.display(),
                names.join(" or ")
            )))
        }
    }
}

/// A tolerance for a sentence: four decimals without trailing zeros (`0.0125`, `0.5`), or
/// four significant digits in exponent form outside `[0.001, 10^6)` (`1.693e-4`).
fn short(x: f64) -> String {
    if (1e-3..1e6).contains(&x) {
        let s = format!("{x:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{x:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scene of `text` written in `dir`, and a request timing into `dir/t.csv` with
    /// `blend` (and a `vmax`, else the default).
    fn setup(
        dir: &tempfile::TempDir,
        text: &str,
        blend: Option<f64>,
        vmax: Option<&str>,
    ) -> (LoadedScene, TimingRequest) {
        let scene = dir.path().join("s.toml");
        std::fs::write(&scene, text).unwrap();
        let loaded = crate::job::load_scene(&scene, None).unwrap();
        let flags = TimingFlags {
            trajectory: Some(dir.path().join("t.csv")),
            blend,
            vmax: vmax.map(str::to_string),
            ..Default::default()
        };
        (
            loaded,
            TimingRequest::from_flags(&flags, 2).unwrap().unwrap(),
        )
    }

    /// (0, 0) → (1, 0) → (1, 1) → (2, 1) → (2, 2).
    const ZIGZAG: [[f64; 2]; 5] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.0], [2.0, 2.0]];

    /// A corner (0, 0) → (2, 0) → (2, 2) with a disc of radius 0.1 inside it, its centre 0.2
    /// from the corner on the bisector (0.04 clear of both segments): a blend larger than 0.1
    /// collides. Halving from 0.25 left 0.0625 (0.25 and 0.125 collide); growing it back ends
    /// less than 0.125 / 64 below 0.1, in a motion checked free.
    #[test]
    fn shrunk_blends_grow_back_to_near_what_collides() {
        let dir = tempfile::tempdir().unwrap();
        let c = 0.2 / 2f64.sqrt();
        let text = format!(
            "[robot]\nkind = \"point\"\nradius = 0\nbounds = [[-1.0, 3.0], [-1.0, 3.0]]\n[[obstacles]]\nshape = \"circle\"\ncenter = [{}, {c}]\nradius = 0.1\n",
            2.0 - c
        );
        let (loaded, request) = setup(&dir, &text, Some(0.25), Some("10"));
        let path = Path::from_configs(&[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]).unwrap();
        let timed = request
            .time_and_write(&path, &loaded, &Termination::none())
            .unwrap();
        let shrunk = timed.shrunk.clone().unwrap();
        assert_eq!((shrunk.waypoints, shrunk.dropped), (vec![1], vec![]));
        assert!(
            shrunk.smallest > 0.1 - 0.125 / 64.0 && shrunk.smallest <= 0.1,
            "{}",
            shrunk.smallest
        );
        // the motion kept is free, and passes the corner as near as that blend allows
        let hits = crate::commands::traj::scene_path::timed_collisions(&loaded, &timed.timed, true);
        assert!(hits.is_empty(), "{hits:?}");
        let middle = timed.timed.sample(timed.timed.waypoint_times()[1]).position;
        let near = ((middle[0] - 2.0).powi(2) + middle[1].powi(2)).sqrt();
        assert!((near - shrunk.smallest).abs() < 1e-9, "{near}");
    }

    /// The zigzag (0, 0) → (1, 0) → (1, 1) → (2, 1) → (2, 2) with a box inside its first two
    /// turns, 0.05 from both segments: their blends collide and are shrunk (not dropped);
    /// with a deadline already past they are dropped at once, the third keeps its blend, the
    /// motion is free, and the sentence and the JSON say that the time limit stopped it.
    #[test]
    fn a_deadline_passed_while_shrinking_drops_the_blends_colliding() {
        let dir = tempfile::tempdir().unwrap();
        let d = 0.05;
        let text = format!(
            "[robot]\nkind = \"point\"\nbounds = [[-1.0, 3.0], [-1.0, 3.0]]\n[[obstacles]]\nshape = \"box\"\nmin = [0.0, {d}]\nmax = [{}, 0.9]\n[[obstacles]]\nshape = \"box\"\nmin = [{}, 0.1]\nmax = [1.9, {}]\n",
            1.0 - d,
            1.0 + d,
            1.0 - d
        );
        let (loaded, request) = setup(&dir, &text, Some(0.3), None);
        let path = Path::from_configs(&ZIGZAG).unwrap();
        let unbounded = request
            .time_and_write(&path, &loaded, &Termination::none())
            .unwrap();
        let shrunk = unbounded.shrunk.clone().unwrap();
        assert_eq!(shrunk.waypoints, [1, 2]);
        assert!(
            shrunk.dropped.is_empty() && shrunk.smallest > 0.0,
            "{shrunk:?}"
        );
        assert_eq!(shrunk.stopped_by_timeout, None);
        assert_eq!(
            summary_json(&unbounded)["shrinking_stopped_by_timeout"],
            false
        );

        let past = Termination::after(std::time::Duration::ZERO);
        let timed = request.time_and_write(&path, &loaded, &past).unwrap();
        let shrunk = timed.shrunk.clone().unwrap();
        assert_eq!(
            (&shrunk.waypoints[..], &shrunk.dropped[..]),
            (&[1, 2][..], &[1, 2][..])
        );
        assert_eq!(shrunk.stopped_by_timeout, Some(StoppedAt::Shrinking));
        assert!(
            shrunk.sentence().ends_with(
                "to keep the motion collision-free; the time limit stopped the shrinking: the blends still colliding were dropped"
            ),
            "{}",
            shrunk.sentence()
        );
        assert_eq!(summary_json(&timed)["shrinking_stopped_by_timeout"], true);
        let hits = crate::commands::traj::scene_path::timed_collisions(&loaded, &timed.timed, true);
        assert!(hits.is_empty(), "{hits:?}");
        // stopped at the first two turns, blended at the third
        let at = |k: usize| timed.timed.sample(timed.timed.waypoint_times()[k]).position;
        let off = |k: usize| {
            let q = at(k);
            ((q[0] - ZIGZAG[k][0]).powi(2) + (q[1] - ZIGZAG[k][1]).powi(2)).sqrt()
        };
        assert!(off(1) < 1e-12 && off(2) < 1e-12, "{} {}", off(1), off(2));
        assert!(off(3) > 0.05, "{}", off(3));
    }

    /// The sentence counts in words what a count would say badly: one blend, the one inner
    /// waypoint, both, all.
    #[test]
    fn the_sentence_says_one_both_and_all() {
        let shrunk = |waypoints: &[usize], inner: usize, smallest: f64, dropped: &[usize]| {
            Shrunk {
                waypoints: waypoints.to_vec(),
                inner,
                smallest,
                dropped: dropped.to_vec(),
                stopped_by_timeout: None,
            }
            .sentence()
        };
        let end = "to keep the motion collision-free";
        for (said, expected) in [
            (
                shrunk(&[1], 1, 0.0059, &[]),
                "blend shrunk at the one inner waypoint (waypoint 2, to 0.0059)",
            ),
            (
                shrunk(&[22], 26, 0.0435, &[]),
                "blend shrunk at 1 of 26 inner waypoints (waypoint 23, to 0.0435)",
            ),
            (
                shrunk(&[1], 3, 0.0, &[1]),
                "blend shrunk at 1 of 3 inner waypoints (waypoint 2, dropped: the motion keeps to the path there)",
            ),
            (
                shrunk(&[1, 2], 2, 0.12, &[]),
                "blends shrunk at both inner waypoints (waypoints 2 and 3; the smallest to 0.12)",
            ),
            (
                shrunk(&[3, 16], 24, 0.0, &[16]),
                "blends shrunk at 2 of 24 inner waypoints (waypoints 4 and 17; one dropped: the motion keeps to the path there)",
            ),
            (
                shrunk(&[1, 2, 3, 4, 5, 6, 7], 7, 1.693e-4, &[]),
                "blends shrunk at all 7 inner waypoints (waypoints 2, 3, 4, 5, 6 and 2 more; the smallest to 1.693e-4)",
            ),
        ] {
            assert_eq!(said, format!("{expected} {end}"));
        }
    }

    /// A path whose straight segment crosses a pebble far from its corners collides
    /// whatever its blends: refused at once as on the path (no rounds of shrinking), with or
    /// without blends.
    #[test]
    fn a_collision_on_the_path_itself_is_refused_at_once() {
        let dir = tempfile::tempdir().unwrap();
        let text = "[robot]\nkind = \"point\"\nbounds = [[-1.0, 11.0], [-1.0, 11.0]]\n[[obstacles]]\nshape = \"circle\"\ncenter = [5.0, 0.0]\nradius = 0.01\n[planner]\nresolution = 2.0\n";
        let path = Path::from_configs(&[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]).unwrap();
        for blend in [Some(0.3), None] {
            let (loaded, request) = setup(&dir, text, blend, None);
            let e = request
                .time_and_write(&path, &loaded, &Termination::none())
                .unwrap_err();
            assert_eq!(e.code, crate::error::EXIT_NO_ANSWER, "{blend:?}");
            assert!(
                e.message
                    .starts_with("the timed motion collides with obstacle 1 (circle) at t = 5.")
                    && e.message.contains("it is on the path itself there"),
                "{blend:?}: {}",
                e.message
            );
        }
        // only the configuration counts: within the contact tolerance of an obstacle, the
        // message says it touches, and where
        let touch = crate::commands::traj::scene_path::TimedCollision {
            t: 3.2e150,
            q: vec![1.0, 2.0],
            with: None,
        };
        assert_eq!(
            touch.error().message,
            "the timed motion touches an obstacle near t = 3.2e150 s, configuration (1, 2) (within the contact tolerance, or too near to be proven clear): its parabolic blends leave the path's straight segments there; use a smaller --blend"
        );
    }

    /// A zigzag (0, 0) → (1, 0) → (1, 1) → (2, 1) → (2, 2) with a box inside each of its
    /// three turns, 1e-6 from both segments: a blend of any size cuts into the box, and is
    /// dropped.
    #[test]
    fn blends_that_collide_at_any_size_are_dropped_and_counted() {
        let dir = tempfile::tempdir().unwrap();
        let d = 1e-6;
        let boxes = [
            ([0.0, d], [1.0 - d, 0.9]),
            ([1.0 + d, 0.1], [1.9, 1.0 - d]),
            ([1.1, 1.0 + d], [2.0 - d, 1.9]),
        ];
        let mut text = String::from(
            "[robot]\nkind = \"point\"\nbounds = [[-1.0, 3.0], [-1.0, 3.0]]\n[planner]\nresolution = 0.5\n",
        );
        for (min, max) in boxes {
            text.push_str(&format!(
                "[[obstacles]]\nshape = \"box\"\nmin = {min:?}\nmax = {max:?}\n"
            ));
        }
        let (loaded, request) = setup(&dir, &text, Some(0.3), None);
        let path = Path::from_configs(&ZIGZAG).unwrap();
        let timed = request
            .time_and_write(&path, &loaded, &Termination::none())
            .unwrap();
        let shrunk = timed.shrunk.clone().unwrap();
        assert_eq!(shrunk.waypoints, [1, 2, 3]);
        assert_eq!(shrunk.dropped, [1, 2, 3]);
        assert_eq!(shrunk.smallest, 0.0);
        assert_eq!(
            shrunk.sentence(),
            "blends shrunk at all 3 inner waypoints (waypoints 2, 3 and 4; 3 dropped: the motion keeps to the path there) to keep the motion collision-free"
        );
        // the motion stops at the corners: on the path, free
        let hits = crate::commands::traj::scene_path::timed_collisions(&loaded, &timed.timed, true);
        assert!(hits.is_empty(), "{hits:?}");
        // without the boxes nothing is shrunk
        let open = "[robot]\nkind = \"point\"\nbounds = [[-1.0, 3.0], [-1.0, 3.0]]\n";
        let (open, _) = setup(&dir, open, Some(0.3), None);
        assert!(
            request
                .time_and_write(&path, &open, &Termination::none())
                .unwrap()
                .shrunk
                .is_none()
        );
    }
}
