//! `prm traj`: joint-space trajectories from the command line (textbook §5.6).
//!
//! Each subcommand parses its flags (comma lists, one value per joint), builds the
//! `prm-trajectory` objects, samples them and writes CSV or JSON. Bad input exits 2 with one
//! sentence naming the flag and value; a well-posed request with no answer exits 1.

pub(crate) mod emit;
mod input;
pub(crate) mod scene_path;
mod swept;

use std::path::PathBuf;

use clap::{ArgGroup, Args, Subcommand, ValueEnum};
use prm_trajectory::{
    BangBang, Cubic, Endpoint, JointTrajectory, Limits, Lspb, PathOptions, PathTiming, Piecewise,
    Profile, Quintic, SplineEnds, Synchronization, SynchronizedMotion, TrajectoryError, ViaPoints,
    Zone, path_length, time_path_with,
};

use self::emit::{OutputArgs, PlotMarks, emit, emit_marked, num};
use self::input::{exactly, groups, interval, list, per_joint, positive, scalar};
use crate::error::{CliError, CliResult};
use crate::job::{LoadedScene, load_scene};

/// Arguments of `prm traj`.
#[derive(Debug, Args)]
pub struct TrajArgs {
    #[command(subcommand)]
    command: TrajCommand,
}

#[derive(Debug, Subcommand)]
enum TrajCommand {
    /// Cubic polynomial: q0, v0 at t0 to qf, vf at tf (eq. 5.37-5.45).
    Cubic(CubicArgs),
    /// Quintic polynomial: also initial and final accelerations (eq. 5.55).
    Quintic(QuinticArgs),
    /// Linear segment with parabolic blends, from a cruise speed or an acceleration.
    Lspb(LspbArgs),
    /// Minimum time under acceleration (and velocity) limits; several joints are synchronised.
    MinTime(MinTimeArgs),
    /// Through via points: one polynomial, cubic spline, piecewise cubic/quintic, or LSPB.
    Via(ViaArgs),
    /// Time a recorded joint path (CSV of configurations) or a path of end-effector poses
    /// (inverse kinematics in a scene) under velocity/acceleration limits, with guarded zones.
    Path(PathArgs),
}

/// Start and final positions and times of a point-to-point move (cubic, quintic, LSPB).
#[derive(Debug, Args)]
struct TimedMoveArgs {
    /// Start position(s), one per joint.
    #[arg(long, allow_hyphen_values = true)]
    q0: String,
    /// Final position(s).
    #[arg(long, allow_hyphen_values = true)]
    qf: String,
    /// Start time.
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    t0: String,
    /// Final time.
    #[arg(long, allow_hyphen_values = true)]
    tf: String,
}

/// A parsed, checked [`TimedMoveArgs`].
struct TimedMove {
    q0: Vec<f64>,
    qf: Vec<f64>,
    t0: f64,
    tf: f64,
}

impl TimedMoveArgs {
    /// Parses the positions (equal lengths) and the times (`tf > t0`, with a finite
    /// duration).
    fn parse(&self) -> CliResult<TimedMove> {
        let (q0, qf) = positions(&self.q0, &self.qf)?;
        let (t0, tf) = (scalar("--t0", &self.t0)?, scalar("--tf", &self.tf)?);
        interval(t0, tf)?;
        Ok(TimedMove { q0, qf, t0, tf })
    }
}

/// The row flags, checked before anything is computed or written: `--samples` must be at
/// least 2 (the rows include both t0 and tf), `--dt` positive.
fn check_rows(out: &OutputArgs) -> CliResult<()> {
    match &out.dt {
        Some(dt) => {
            let dt = scalar("--dt", dt)?;
            positive("--dt", &[dt])
        }
        None if out.samples < 2 => Err(CliError::input(format!(
            "--samples {} must be at least 2: the rows are evenly spaced from t0 to tf, both included",
            out.samples
        ))),
        None => Ok(()),
    }
}

#[derive(Debug, Args)]
struct CubicArgs {
    #[command(flatten)]
    mv: TimedMoveArgs,
    /// Start velocity (one value or one per joint).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    v0: String,
    /// Final velocity.
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    vf: String,
    #[command(flatten)]
    out: OutputArgs,
}

#[derive(Debug, Args)]
struct QuinticArgs {
    #[command(flatten)]
    mv: TimedMoveArgs,
    /// Start velocity; one above --vmax is taken (the motion starts at it and brakes at
    /// --amax at once, as the summary says).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    v0: String,
    /// Final velocity, at most --vmax in magnitude (a motion within the limit cannot end
    /// faster than it).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    vf: String,
    /// Start acceleration.
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    a0: String,
    /// Final acceleration.
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    af: String,
    #[command(flatten)]
    out: OutputArgs,
}

#[derive(Debug, Args)]
struct LspbArgs {
    #[command(flatten)]
    mv: TimedMoveArgs,
    /// Cruise speed (positive; the direction comes from q0 and qf); this or --amax is
    /// required.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "amax")]
    v: Option<String>,
    /// Blend acceleration instead of a cruise speed.
    #[arg(long, allow_hyphen_values = true)]
    amax: Option<String>,
    #[command(flatten)]
    out: OutputArgs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SyncArg {
    /// Same blend fractions for all joints: a straight line in joint space.
    Phase,
    /// Each joint keeps its acceleration limit; all finish together.
    Time,
    /// No synchronisation: every joint in its own minimum time.
    None,
}

#[derive(Debug, Args)]
struct MinTimeArgs {
    /// Start position(s), one per joint.
    #[arg(long, allow_hyphen_values = true)]
    q0: String,
    /// Final position(s).
    #[arg(long, allow_hyphen_values = true)]
    qf: String,
    /// Acceleration limit (one value or one per joint).
    #[arg(long, allow_hyphen_values = true)]
    amax: String,
    /// Velocity limit (one value or one per joint; default: none).
    #[arg(long, allow_hyphen_values = true)]
    vmax: Option<String>,
    /// Start velocity; one above --vmax is taken (the motion starts at it and brakes at
    /// --amax at once, as the summary says).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    v0: String,
    /// Final velocity, at most --vmax in magnitude (a motion within the limit cannot end
    /// faster than it).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    vf: String,
    /// Start time.
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    t0: String,
    /// How several joints are made to finish together.
    #[arg(long, value_enum, default_value_t = SyncArg::Phase)]
    sync: SyncArg,
    #[command(flatten)]
    out: OutputArgs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ViaMethod {
    /// One polynomial through all points (v and a given at both ends).
    Poly,
    /// C2 cubic spline (clamped by --v0/--vf, or --natural).
    CubicSpline,
    /// Piecewise cubics with heuristic (or --vv) via velocities.
    Cubic,
    /// Piecewise quintics with heuristic (or --vv) via velocities and zero (or --va) accelerations.
    Quintic,
    /// Linear segments with parabolic blends of acceleration --amax.
    Lspb,
}

#[derive(Debug, Args)]
struct ViaArgs {
    /// Positions: a comma list per joint, joints separated by ';' ("0,30,10;5,5,20").
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Times of the points (shared by all joints, strictly increasing).
    #[arg(long, allow_hyphen_values = true)]
    t: String,
    /// Interpolation method.
    #[arg(long, value_enum)]
    method: ViaMethod,
    /// Start velocity, one value or one per joint (poly, cubic-spline without --natural,
    /// cubic, quintic; lspb starts at rest) [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    v0: Option<String>,
    /// Final velocity (as --v0) [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    vf: Option<String>,
    /// Start acceleration (poly, quintic) [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    a0: Option<String>,
    /// Final acceleration (poly, quintic) [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    af: Option<String>,
    /// Velocities at the interior points (cubic, quintic): a comma list per joint, ';' between joints.
    #[arg(long, allow_hyphen_values = true)]
    vv: Option<String>,
    /// Accelerations at the interior points (quintic).
    #[arg(long, allow_hyphen_values = true)]
    va: Option<String>,
    /// Blend acceleration (lspb).
    #[arg(long, allow_hyphen_values = true)]
    amax: Option<String>,
    /// Natural end conditions (zero end accelerations) for cubic-spline.
    #[arg(long)]
    natural: bool,
    #[command(flatten)]
    out: OutputArgs,
}

#[derive(Debug, Args)]
#[command(group(ArgGroup::new("source").required(true).args(["waypoints", "poses"])))]
#[command(group(ArgGroup::new("guard").args(["guard_distance", "guard_clearance"])))]
struct PathArgs {
    /// CSV file: one configuration per line, optional header line; or the JSON answer of
    /// `prm plan --json` or `prm query --json`, whose "path" is timed.
    #[arg(long, value_name = "FILE")]
    waypoints: Option<PathBuf>,
    /// CSV file of end-effector poses x,y[,theta] (one per line, optional header line),
    /// turned into joint configurations by inverse kinematics (of the collision-free
    /// solutions, the sequence whose segments collide least often, then with the least sum
    /// of squared joint steps, from the scene's query start if it has one); needs --scene.
    #[arg(long, value_name = "FILE", requires = "scene")]
    poses: Option<PathBuf>,
    /// Scene file: its planar arm for --poses, its obstacles for --check and --guard-clearance.
    #[arg(long, value_name = "SCENE")]
    scene: Option<PathBuf>,
    /// Verify every configuration and every straight segment between consecutive ones
    /// against the scene (bounds, obstacles), then the timed motion itself (exactly for a
    /// point robot, certified for an arm; blends cut the corners); exit 1 naming the first
    /// that collides.
    #[arg(long, requires = "scene")]
    check: bool,
    /// Seed of the numeric inverse kinematics restarts (arms without a closed form) [default: 0].
    #[arg(long, value_name = "S", requires = "poses", value_parser = crate::args::whole::<u64>(0))]
    seed: Option<u64>,
    /// Configuration-space step for --check and --guard-clearance sampling [default: the
    /// scene's resolution].
    #[arg(long, value_name = "R", allow_hyphen_values = true, requires = "scene")]
    resolution: Option<String>,
    /// Velocity limit (one value or one per joint).
    #[arg(long, allow_hyphen_values = true)]
    vmax: String,
    /// Acceleration limit (one value or one per joint).
    #[arg(long, allow_hyphen_values = true)]
    amax: String,
    /// Blend at the waypoints, staying within this configuration-space distance of the path
    /// (0: pass the waypoints where the path goes straight on without stopping, stop at
    /// corners); without it the motion stops at every waypoint.
    #[arg(long, allow_hyphen_values = true)]
    blend: Option<String>,
    /// Guarded zones: this path distance from the start and from the end.
    #[arg(long, allow_hyphen_values = true, requires_all = ["guard_vmax", "guard_amax"])]
    guard_distance: Option<String>,
    /// Guarded zones: wherever the robot's workspace clearance (distance to the nearest
    /// obstacle) is below C along the path; needs --scene.
    #[arg(
        long,
        value_name = "C",
        allow_hyphen_values = true,
        requires_all = ["guard_vmax", "guard_amax", "scene"]
    )]
    guard_clearance: Option<String>,
    /// Velocity limit inside the guarded zones.
    #[arg(long, allow_hyphen_values = true, requires = "guard")]
    guard_vmax: Option<String>,
    /// Acceleration limit inside the guarded zones.
    #[arg(long, allow_hyphen_values = true, requires = "guard")]
    guard_amax: Option<String>,
    #[command(flatten)]
    out: OutputArgs,
}

/// Runs `prm traj`.
pub fn run(args: TrajArgs) -> CliResult {
    check_rows(match &args.command {
        TrajCommand::Cubic(a) => &a.out,
        TrajCommand::Quintic(a) => &a.out,
        TrajCommand::Lspb(a) => &a.out,
        TrajCommand::MinTime(a) => &a.out,
        TrajCommand::Via(a) => &a.out,
        TrajCommand::Path(a) => &a.out,
    })?;
    match args.command {
        TrajCommand::Cubic(a) => cubic(a),
        TrajCommand::Quintic(a) => quintic(a),
        TrajCommand::Lspb(a) => lspb(a),
        TrajCommand::MinTime(a) => min_time(a),
        TrajCommand::Via(a) => via(a),
        TrajCommand::Path(a) => path(a),
    }
}

/// A library error as a CLI error (exit 2), joints counted from 1 as in the CSV header.
fn lib_error(e: TrajectoryError) -> CliError {
    match e {
        // (a duration too long is every joint's, not the first one's)
        TrajectoryError::Joint { source, .. }
            if matches!(*source, TrajectoryError::DurationTooLong { .. }) =>
        {
            lib_error(*source)
        }
        TrajectoryError::Joint { joint, source } => {
            let inner = lib_error(*source);
            CliError {
                message: format!("joint {}: {}", joint + 1, inner.message),
                ..inner
            }
        }
        // a combination of valid values that no motion meets with these limits or this
        // duration: infeasible, exit 1 (a cruise speed outside its range for the duration is
        // the same kind of request as an acceleration too low for it)
        TrajectoryError::DurationUnreachable { .. }
        | TrajectoryError::AccelerationTooLow { .. }
        | TrajectoryError::SpeedOutOfRange { .. } => CliError::no_answer(e.to_string()),
        // computed values, not given ones: consecutive times too close for the positions
        TrajectoryError::NonFinite {
            field: "coefficient" | "velocities" | "accelerations",
            ..
        } => CliError::input(format!(
            "the polynomial overflows ({e}): the given positions, velocities or accelerations are too large for the times between them"
        )),
        e => CliError::input(e.to_string()),
    }
}

/// `joint N: ` for several joints, nothing for one.
/// The refusal of `--method lspb` when `--amax` is too low for the joints in `low`
/// (`(joint, acceleration, least needed)`, at least one): with one limit shared by every
/// joint (`shared`) and several joints too slow, the least that is enough for all of them.
fn via_acceleration_too_low(n: usize, low: &[(usize, f64, f64)], shared: bool) -> CliError {
    if let [(j, acceleration, min)] = low {
        return CliError::no_answer(format!(
            "{}--amax {} is too low for these via points, at least {} is needed",
            joint_prefix(n, *j),
            num(*acceleration),
            num(*min)
        ));
    }
    let each = low
        .iter()
        .map(|(j, _, min)| format!("joint {} needs {}", j + 1, num(*min)))
        .collect::<Vec<_>>()
        .join(", ");
    if shared {
        let most = low.iter().map(|l| l.2).fold(0.0, f64::max);
        CliError::no_answer(format!(
            "--amax {} is too low for these via points, at least {} is needed ({each})",
            num(low[0].1),
            num(most)
        ))
    } else {
        let each = low
            .iter()
            .map(|(j, a, min)| {
                format!(
                    "joint {}: --amax {} is too low for these via points, at least {} is needed",
                    j + 1,
                    num(*a),
                    num(*min)
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        CliError::no_answer(each)
    }
}

fn joint_prefix(n: usize, j: usize) -> String {
    if n > 1 {
        format!("joint {}: ", j + 1)
    } else {
        String::new()
    }
}

fn fmt_list(v: &[f64]) -> String {
    v.iter()
        .map(|&x| emit::num(x))
        .collect::<Vec<_>>()
        .join(", ")
}

fn positions(q0: &str, qf: &str) -> CliResult<(Vec<f64>, Vec<f64>)> {
    let q0 = list("--q0", q0)?;
    let n = q0.len();
    let qf = exactly("--qf", list("--qf", qf)?, n, "--q0")?;
    if let Some(j) = (0..n).find(|&j| !(qf[j] - q0[j]).is_finite()) {
        return Err(CliError::input(format!(
            "{}the move from --q0 {} to --qf {} is too large for a float (it overflows)",
            joint_prefix(n, j),
            num(q0[j]),
            num(qf[j])
        )));
    }
    Ok((q0, qf))
}

fn joints_word(n: usize) -> String {
    crate::output::count(n as u32, "joint")
}

fn cubic(a: CubicArgs) -> CliResult {
    let TimedMove { q0, qf, t0, tf } = a.mv.parse()?;
    let n = q0.len();
    let v0 = per_joint("--v0", list("--v0", &a.v0)?, n, "--q0")?;
    let vf = per_joint("--vf", list("--vf", &a.vf)?, n, "--q0")?;
    let profiles = (0..n)
        .map(|j| Cubic::new(q0[j], v0[j], qf[j], vf[j], t0, tf).map_err(|e| e.for_joint(j)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(lib_error)?;
    let traj = JointTrajectory::from_profiles(profiles).map_err(lib_error)?;
    let summary = format!(
        "cubic: {}, duration {} s",
        joints_word(n),
        emit::num(traj.duration())
    );
    emit(&traj, &a.out, &summary)
}

fn quintic(a: QuinticArgs) -> CliResult {
    let TimedMove { q0, qf, t0, tf } = a.mv.parse()?;
    let n = q0.len();
    let v0 = per_joint("--v0", list("--v0", &a.v0)?, n, "--q0")?;
    let vf = per_joint("--vf", list("--vf", &a.vf)?, n, "--q0")?;
    let a0 = per_joint("--a0", list("--a0", &a.a0)?, n, "--q0")?;
    let af = per_joint("--af", list("--af", &a.af)?, n, "--q0")?;
    let profiles = (0..n)
        .map(|j| {
            Quintic::new(
                Endpoint::new(q0[j], v0[j], a0[j]),
                Endpoint::new(qf[j], vf[j], af[j]),
                t0,
                tf,
            )
            .map_err(|e| e.for_joint(j))
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(lib_error)?;
    let traj = JointTrajectory::from_profiles(profiles).map_err(lib_error)?;
    let summary = format!(
        "quintic: {}, duration {} s",
        joints_word(n),
        emit::num(traj.duration())
    );
    emit(&traj, &a.out, &summary)
}

fn lspb(a: LspbArgs) -> CliResult {
    if a.v.is_none() && a.amax.is_none() {
        // (either defines the blends: one of them is required, not --v alone)
        return Err(CliError::input(
            "prm traj lspb needs --v (a cruise speed) or --amax (a blend acceleration)",
        ));
    }
    let TimedMove { q0, qf, t0, tf } = a.mv.parse()?;
    let n = q0.len();
    let mut profiles = Vec::with_capacity(n);
    // what a move of joint j is, in messages
    let mv = |j: usize| format!("a move of {} in {} s", num(qf[j] - q0[j]), num(tf - t0));
    // values too far apart in magnitude for f64: bad input, exit 2, as for cubic and quintic
    let overflow = |j: usize, flag: &str, x: f64, what: &str| {
        CliError::input(format!(
            "{}{} at {flag} {} needs {what}: the values are too far apart in magnitude",
            joint_prefix(n, j),
            mv(j),
            num(x)
        ))
    };
    if let Some(v) = &a.v {
        let v = per_joint("--v", list("--v", v)?, n, "--q0")?;
        positive("--v", &v)?;
        for j in 0..n {
            let p = Lspb::new(q0[j], qf[j], t0, tf, v[j]).map_err(|e| match e {
                // (infeasible for this duration, not malformed: exit 1, as for --amax)
                TrajectoryError::SpeedOutOfRange { speed, min, max } => {
                    CliError::no_answer(format!(
                        "{}--v {} is outside the allowed range ({}, {}] for {}",
                        joint_prefix(n, j),
                        num(speed),
                        num(min),
                        num(max),
                        mv(j)
                    ))
                }
                TrajectoryError::NonFinite {
                    field: "coefficient",
                    ..
                } => overflow(j, "--v", v[j], "a blend acceleration that overflows"),
                e => lib_error(e.for_joint(j)),
            })?;
            profiles.push(p);
        }
    } else if let Some(acc) = &a.amax {
        let acc = per_joint("--amax", list("--amax", acc)?, n, "--q0")?;
        positive("--amax", &acc)?;
        for j in 0..n {
            let p = Lspb::with_acceleration(q0[j], qf[j], t0, tf, acc[j]).map_err(|e| match e {
                // (infeasible with these limits, not malformed: exit 1)
                TrajectoryError::AccelerationTooLow { acceleration, min } => {
                    CliError::no_answer(format!(
                        "{}--amax {} is too low for {}, at least {} is needed",
                        joint_prefix(n, j),
                        num(acceleration),
                        mv(j),
                        num(min)
                    ))
                }
                TrajectoryError::NoFeasibleAcceleration { acceleration } => {
                    CliError::input(format!(
                        "{}--amax {} is too low for {}, and no finite acceleration is enough: the values are too far apart in magnitude",
                        joint_prefix(n, j),
                        num(acceleration),
                        mv(j)
                    ))
                }
                TrajectoryError::NonFinite {
                    field: "coefficient",
                    ..
                } => overflow(
                    j,
                    "--amax",
                    acc[j],
                    "blends too short to represent (their duration underflows)",
                ),
                e => lib_error(e.for_joint(j)),
            })?;
            profiles.push(p);
        }
    }
    let blends: Vec<f64> = profiles.iter().map(|p| p.blend_time()).collect();
    let speeds: Vec<f64> = profiles.iter().map(|p| p.velocity()).collect();
    let summary = format!(
        "lspb: {}, duration {} s, blend time {} s, cruise velocity {}",
        joints_word(n),
        num(tf - t0),
        fmt_list(&blends),
        fmt_list(&speeds)
    );
    let traj = JointTrajectory::from_profiles(profiles).map_err(lib_error)?;
    emit(&traj, &a.out, &summary)
}

fn limits(vmax: Option<&str>, amax: &str, n: usize, reference: &str) -> CliResult<Vec<Limits>> {
    let am = per_joint("--amax", list("--amax", amax)?, n, reference)?;
    positive("--amax", &am)?;
    let vm = match vmax {
        Some(v) => {
            let v = per_joint("--vmax", list("--vmax", v)?, n, reference)?;
            positive("--vmax", &v)?;
            v
        }
        None => vec![f64::INFINITY; n],
    };
    Ok(vm
        .into_iter()
        .zip(am)
        .map(|(v, a)| Limits::new(v, a))
        .collect())
}

fn min_time(a: MinTimeArgs) -> CliResult {
    let (q0, qf) = positions(&a.q0, &a.qf)?;
    let n = q0.len();
    let t0 = scalar("--t0", &a.t0)?;
    let lim = limits(a.vmax.as_deref(), &a.amax, n, "--q0")?;
    let v0 = per_joint("--v0", list("--v0", &a.v0)?, n, "--q0")?;
    let vf = per_joint("--vf", list("--vf", &a.vf)?, n, "--q0")?;
    // the limits bound the motion, not the state it starts from: a start faster than the
    // limit is braked (below), but an end faster than it could only be reached by breaking
    // the limit, so it is refused, saying why the two differ
    for j in 0..n {
        if vf[j].abs() > lim[j].vmax {
            return Err(CliError::input(format!(
                "{}--vf {} exceeds --vmax {}: a motion that keeps within --vmax cannot end faster than it (a --v0 above --vmax is taken, since the motion starts at that speed and brakes, but an end speed above it is never reached)",
                joint_prefix(n, j),
                num(vf[j]),
                num(lim[j].vmax)
            )));
        }
    }
    // a start faster than the limit is slowed down at once (the library's documented rule):
    // said in the summary, as the motion exceeds --vmax until it has braked
    let too_fast: Vec<String> = (0..n)
        .filter(|&j| v0[j].abs() > lim[j].vmax)
        .map(|j| {
            format!(
                "{}--v0 {} exceeds --vmax {}",
                joint_prefix(n, j),
                num(v0[j]),
                num(lim[j].vmax)
            )
        })
        .collect();
    let braking = if too_fast.is_empty() {
        String::new()
    } else {
        format!(
            "; {}: the motion brakes at --amax from the start until it is within the limit",
            too_fast.join(", ")
        )
    };
    if n == 1 {
        let b = BangBang::with_velocities(q0[0], v0[0], qf[0], vf[0], t0, &lim[0])
            .map_err(lib_error)?;
        let switches = b.switch_times();
        // (the largest |qd| of the whole motion: the start when it brakes from above --vmax)
        let summary = format!(
            "min-time: duration {} s, {}, peak velocity {}",
            emit::num(b.duration()),
            if switches.is_empty() {
                "no switch".to_string()
            } else {
                format!("switch times {} s", fmt_list(&switches))
            },
            emit::num(b.peak_velocity())
        ) + &braking;
        let traj = JointTrajectory::from_profiles([b]).map_err(lib_error)?;
        let marks = PlotMarks {
            via_times: Vec::new(),
            vmax: Some(vec![lim[0].vmax]),
            amax: Some(vec![lim[0].amax]),
        };
        return emit_marked(&traj, &a.out, &summary, &Default::default(), &marks);
    }
    let sync = match a.sync {
        SyncArg::Phase => Synchronization::Phase,
        SyncArg::Time => Synchronization::Time,
        SyncArg::None => Synchronization::None,
    };
    let own: Vec<f64> = (0..n)
        .map(|j| {
            BangBang::with_velocities(q0[j], v0[j], qf[j], vf[j], t0, &lim[j])
                .map(|b| b.duration())
                .unwrap_or(f64::NAN)
        })
        .collect();
    let last = own.iter().copied().fold(0.0, f64::max);
    if matches!(sync, Synchronization::None)
        && let Some(j) = (0..n).find(|&j| vf[j] != 0.0 && own[j] < last * (1.0 - 1e-12))
    {
        // unsynchronised joints that arrive early wait at their goal, at rest (the last to
        // arrive may end moving)
        return Err(CliError::input(format!(
            "--vf {} for joint {}: with --sync none a joint that arrives before the others ({} s, against {} s) waits at rest, so its final velocity must be 0; use --sync phase or time",
            num(vf[j]),
            j + 1,
            emit::num(own[j]),
            emit::num(last)
        )));
    }
    let SynchronizedMotion {
        trajectory: traj,
        synchronization: used,
        fallback,
    } = JointTrajectory::minimum_time_synchronized(&q0, &v0, &qf, &vf, &lim, sync, t0)
        .map_err(lib_error)?;
    // the synchronisation actually used: phase falls back to time when it is impossible,
    // and the summary (and the JSON) say so rather than claim a straight line
    let (how, key) = match used {
        Synchronization::Phase => ("phase synchronisation", "phase"),
        Synchronization::Time => ("time synchronisation", "time"),
        _ => ("no synchronisation", "none"),
    };
    let mut summary = format!(
        "min-time: {}, {how}, duration {} s (own minimum times {} s)",
        joints_word(n),
        emit::num(traj.duration()),
        fmt_list(&own)
    ) + &braking;
    let mut extra = serde_json::Map::new();
    extra.insert("sync".into(), key.into());
    if let Some(e) = &fallback {
        let note = format!(
            "--sync phase is impossible ({}), so the joints are time-synchronised instead: they finish together but leave the straight line in joint space",
            phase_reason(e, &q0, &qf, &v0, &vf)
        );
        summary.push_str(&format!("\nnote: {note}"));
        extra.insert("note".into(), note.into());
    }
    let marks = PlotMarks {
        via_times: Vec::new(),
        vmax: Some(lim.iter().map(|l| l.vmax).collect()),
        amax: Some(lim.iter().map(|l| l.amax).collect()),
    };
    emit_marked(&traj, &a.out, &summary, &extra, &marks)
}

/// Why phase synchronisation was impossible, in the flags' terms.
fn phase_reason(e: &TrajectoryError, q0: &[f64], qf: &[f64], v0: &[f64], vf: &[f64]) -> String {
    let h: Vec<f64> = q0.iter().zip(qf).map(|(a, b)| b - a).collect();
    match e.root() {
        TrajectoryError::NotPhaseSynchronizable { field } => {
            let (flag, v) = if *field == "goal velocity" {
                ("--vf", vf)
            } else {
                ("--v0", v0)
            };
            format!(
                "{flag} {} is not proportional to the displacement --qf - --q0 = {}",
                fmt_list(v),
                fmt_list(&h)
            )
        }
        other => other.to_string(),
    }
}

fn via(a: ViaArgs) -> CliResult {
    let t = list("--t", &a.t)?;
    let qs = groups("--q", &a.q)?;
    let n = qs.len();
    for (j, q) in qs.iter().enumerate() {
        if q.len() != t.len() {
            return Err(CliError::input(format!(
                "--q {}has {} but --t has {}",
                if n > 1 {
                    format!("joint {} ", j + 1)
                } else {
                    String::new()
                },
                crate::output::count(q.len() as u32, "point"),
                t.len()
            )));
        }
    }
    for w in t.windows(2) {
        if w[1] <= w[0] {
            return Err(CliError::input(format!(
                "--t {} is not greater than the previous time {}",
                num(w[1]),
                num(w[0])
            )));
        }
    }
    let method = method_name(a.method);
    // flags the method does not use are refused, not silently ignored
    for (flag, given) in [("--a0", &a.a0), ("--af", &a.af)] {
        if given.is_some() && !matches!(a.method, ViaMethod::Poly | ViaMethod::Quintic) {
            return Err(CliError::input(format!(
                "{flag} only applies to --method poly or quintic, not {method}, which does not take end accelerations"
            )));
        }
    }
    if a.natural
        && a.method == ViaMethod::CubicSpline
        && let Some(flag) = [("--v0", &a.v0), ("--vf", &a.vf)]
            .into_iter()
            .find_map(|(f, v)| v.as_ref().map(|_| f))
    {
        return Err(CliError::input(format!(
            "{flag} does not apply to --method cubic-spline with --natural, whose end velocities follow from its zero end accelerations"
        )));
    }
    let per = |flag: &str, v: &Option<String>| -> CliResult<Vec<f64>> {
        per_joint(flag, list(flag, v.as_deref().unwrap_or("0"))?, n, "--q")
    };
    let v0 = per("--v0", &a.v0)?;
    let vf = per("--vf", &a.vf)?;
    let a0 = per("--a0", &a.a0)?;
    let af = per("--af", &a.af)?;
    if t.len() == 1
        && let Some((flag, v)) = [("--v0", &v0), ("--vf", &vf), ("--a0", &a0), ("--af", &af)]
            .into_iter()
            .find_map(|(f, v)| v.iter().find(|&&x| x != 0.0).map(|&x| (f, x)))
    {
        return Err(CliError::input(format!(
            "{flag} {}: a single via point is a configuration held at rest, so its end velocities and accelerations are 0",
            num(v)
        )));
    }
    let interior = t.len().saturating_sub(2);
    let parse_interior = |flag: &str, s: &Option<String>| -> CliResult<Option<Vec<Vec<f64>>>> {
        let Some(s) = s else { return Ok(None) };
        let g = groups(flag, s)?;
        if g.len() != n {
            return Err(CliError::input(format!(
                "{flag} has {} joint lists but --q has {n}",
                g.len()
            )));
        }
        for v in &g {
            if v.len() != interior {
                return Err(CliError::input(format!(
                    "{flag} has {} but there {} {}",
                    crate::output::count(v.len() as u32, "value"),
                    if interior == 1 { "is" } else { "are" },
                    crate::output::count(interior as u32, "interior point")
                )));
            }
        }
        Ok(Some(g))
    };
    let vv = parse_interior("--vv", &a.vv)?;
    let va = parse_interior("--va", &a.va)?;
    if vv.is_some() && !matches!(a.method, ViaMethod::Cubic | ViaMethod::Quintic) {
        return Err(CliError::input(format!(
            "--vv only applies to --method cubic or quintic, not {method}"
        )));
    }
    if va.is_some() && a.method != ViaMethod::Quintic {
        return Err(CliError::input(format!(
            "--va only applies to --method quintic, not {method}"
        )));
    }
    if a.natural && a.method != ViaMethod::CubicSpline {
        return Err(CliError::input(format!(
            "--natural only applies to --method cubic-spline, not {method}"
        )));
    }
    if a.method == ViaMethod::Lspb
        && let Some((flag, _)) = [("--v0", &v0), ("--vf", &vf)]
            .into_iter()
            .find(|(_, v)| v.iter().any(|&x| x != 0.0))
    {
        return Err(CliError::input(format!(
            "{flag} does not apply to --method lspb, which starts and ends at rest"
        )));
    }
    let amax = match (&a.amax, a.method) {
        (Some(s), ViaMethod::Lspb) => {
            let v = per_joint("--amax", list("--amax", s)?, n, "--q")?;
            positive("--amax", &v)?;
            v
        }
        (None, ViaMethod::Lspb) => {
            return Err(CliError::input("--method lspb needs --amax"));
        }
        (Some(_), _) => {
            return Err(CliError::input(format!(
                "--amax only applies to --method lspb, not {method}"
            )));
        }
        (None, _) => Vec::new(),
    };
    let with_ends = |inner: &[f64], s: f64, e: f64| {
        let mut v = Vec::with_capacity(inner.len() + 2);
        v.push(s);
        v.extend_from_slice(inner);
        if t.len() > 1 {
            v.push(e);
        }
        v
    };
    let mut profiles: Vec<Piecewise> = Vec::with_capacity(n);
    let mut deviations = Vec::new();
    for j in 0..n {
        let pts =
            ViaPoints::new(t.clone(), qs[j].clone()).map_err(|e| lib_error(e.for_joint(j)))?;
        let wrap = |e: TrajectoryError| {
            if n > 1 {
                lib_error(e.for_joint(j))
            } else {
                lib_error(e)
            }
        };
        // Velocities at every point: given interior ones, or the heuristic.
        let vel = match &vv {
            Some(g) => with_ends(&g[j], v0[j], vf[j]),
            None => pts.heuristic_velocities(v0[j], vf[j]),
        };
        let p = match a.method {
            ViaMethod::Poly => pts.polynomial(v0[j], a0[j], vf[j], af[j]).map_err(|e| match e {
                TrajectoryError::TooManyPoints { points, max } => CliError::input(format!(
                    "--method poly takes at most {max} points, got {points}: use --method cubic-spline"
                )),
                TrajectoryError::IllConditioned { points, miss } if miss.is_finite() => {
                    CliError::input(format!(
                        "{}--method poly through these {points} points is too ill-conditioned: rounding would miss a point or an end condition by {:.1e} of the values, more than the 1e-9 allowed; use --method cubic-spline",
                        joint_prefix(n, j),
                        miss
                    ))
                }
                TrajectoryError::IllConditioned { points, .. } => CliError::input(format!(
                    "{}--method poly through these {points} points is too ill-conditioned: its linear system is numerically singular for these times; use --method cubic-spline",
                    joint_prefix(n, j)
                )),
                e => wrap(e),
            })?,
            ViaMethod::CubicSpline => {
                let ends = if a.natural {
                    SplineEnds::Natural
                } else {
                    SplineEnds::Clamped { v0: v0[j], vf: vf[j] }
                };
                pts.cubic_spline(ends).map_err(wrap)?
            }
            ViaMethod::Cubic => pts.cubic(&vel).map_err(wrap)?,
            ViaMethod::Quintic => {
                let acc = match &va {
                    Some(g) => with_ends(&g[j], a0[j], af[j]),
                    None => {
                        let mut z = vec![0.0; t.len()];
                        z[0] = a0[j];
                        if t.len() > 1 {
                            z[t.len() - 1] = af[j];
                        }
                        z
                    }
                };
                pts.quintic(&vel, &acc).map_err(wrap)?
            }
            ViaMethod::Lspb => {
                let l = pts.lspb(amax[j]).map_err(|e| match e {
                    TrajectoryError::AccelerationTooLow { acceleration, min } => {
                        // the later joints too: one retry with the largest minimum (or each
                        // joint's own) then fits every joint, not only the first that failed
                        let mut low = vec![(j, acceleration, min)];
                        for k in j + 1..n {
                            if let Err(TrajectoryError::AccelerationTooLow { acceleration, min }) =
                                ViaPoints::new(t.clone(), qs[k].clone())
                                    .and_then(|p| p.lspb(amax[k]))
                            {
                                low.push((k, acceleration, min));
                            }
                        }
                        via_acceleration_too_low(n, &low, amax.iter().all(|&x| x == amax[0]))
                    }
                    TrajectoryError::NoFeasibleAcceleration { acceleration } => {
                        CliError::input(format!(
                            "{}--amax {} is too low for these via points, and no finite acceleration is enough: the times are too close together for the positions",
                            joint_prefix(n, j),
                            num(acceleration)
                        ))
                    }
                    e => wrap(e),
                })?;
                deviations.push(l.max_deviation());
                l.into_profile()
            }
        };
        profiles.push(p);
    }
    let traj = JointTrajectory::new(profiles).map_err(lib_error)?;
    let mut summary = format!(
        "via {method}: {}, {}, duration {} s",
        joints_word(n),
        crate::output::count(t.len() as u32, "point"),
        emit::num(traj.duration())
    );
    if a.method == ViaMethod::Lspb {
        summary.push_str(&format!(
            ", max deviation from interior via points {}",
            fmt_list(&deviations)
        ));
    }
    let marks = PlotMarks {
        via_times: t.clone(),
        ..PlotMarks::default()
    };
    emit_marked(&traj, &a.out, &summary, &Default::default(), &marks)
}

/// The `--method` value as typed.
fn method_name(m: ViaMethod) -> &'static str {
    match m {
        ViaMethod::Poly => "poly",
        ViaMethod::CubicSpline => "cubic-spline",
        ViaMethod::Cubic => "cubic",
        ViaMethod::Quintic => "quintic",
        ViaMethod::Lspb => "lspb",
    }
}

/// Limits for `n` joints from the `--guard-vmax` / `--guard-amax` flags.
fn guard_limits(a: &PathArgs, n: usize) -> CliResult<Vec<Limits>> {
    let gv = per_joint(
        "--guard-vmax",
        list("--guard-vmax", a.guard_vmax.as_deref().unwrap_or("1"))?,
        n,
        "each waypoint",
    )?;
    positive("--guard-vmax", &gv)?;
    let ga = per_joint(
        "--guard-amax",
        list("--guard-amax", a.guard_amax.as_deref().unwrap_or("1"))?,
        n,
        "each waypoint",
    )?;
    positive("--guard-amax", &ga)?;
    Ok(gv
        .into_iter()
        .zip(ga)
        .map(|(v, a)| Limits::new(v, a))
        .collect())
}

/// A note when a guarded-zone limit is above the free limit of its joint, which then holds
/// in the zone as well (a zone only slows the motion down).
fn guard_note(guard: &[Limits], free: &[Limits]) -> Option<String> {
    let (j, flag, g, f) = guard.iter().zip(free).enumerate().find_map(|(j, (g, f))| {
        if g.vmax > f.vmax {
            Some((j, "--guard-vmax", g.vmax, f.vmax))
        } else if g.amax > f.amax {
            Some((j, "--guard-amax", g.amax, f.amax))
        } else {
            None
        }
    })?;
    let free_flag = if flag == "--guard-vmax" {
        "--vmax"
    } else {
        "--amax"
    };
    let joint = if guard.len() > 1 {
        format!(" for joint {}", j + 1)
    } else {
        String::new()
    };
    Some(format!(
        "note: {flag} {} is above {free_flag} {}{joint}: the guarded zones keep the lower {free_flag} there",
        num(g),
        num(f)
    ))
}

/// `[a, b], [c, d]` of at most `max` intervals (then `, …`).
fn intervals_text(zones: &[(f64, f64)], max: usize) -> String {
    let mut parts: Vec<String> = zones
        .iter()
        .take(max)
        .map(|(a, b)| format!("[{}, {}]", emit::num(*a), emit::num(*b)))
        .collect();
    if zones.len() > max {
        parts.push("…".into());
    }
    parts.join(", ")
}

fn path(a: PathArgs) -> CliResult {
    if a.resolution.is_some() && !a.check && a.guard_clearance.is_none() {
        return Err(CliError::input(
            "--resolution needs --check or --guard-clearance, whose sampling step it sets",
        ));
    }
    let loaded: Option<LoadedScene> = match &a.scene {
        Some(p) => {
            let resolution = a
                .resolution
                .as_deref()
                .map(|r| scalar("--resolution", r))
                .transpose()?;
            Some(load_scene(p, resolution)?)
        }
        None => None,
    };
    let mut lines: Vec<String> = Vec::new();
    let mut extra = serde_json::Map::new();
    let (waypoints, labels) = match (&a.waypoints, &a.poses, &loaded) {
        (Some(file), _, _) => {
            let (rows, labels) = input::waypoints(file)?;
            if let Some(l) = &loaded {
                let dof = l.scene.robot().dof();
                if rows[0].len() != dof {
                    let n = rows[0].len() as u32;
                    // (a CSV's columns, a JSON path's coordinates)
                    let has = match labels[0].line {
                        Some(_) => crate::output::count(n, "column"),
                        None => format!("waypoints of {}", crate::output::count(n, "coordinate")),
                    };
                    return Err(CliError::input(format!(
                        "{} has {has} but the robot of {} has {dof} degrees of freedom",
                        file.display(),
                        l.origin
                    )));
                }
            }
            (rows, labels)
        }
        (None, Some(file), Some(l)) => {
            let rows = input::rows_csv(file, "poses")?;
            let name = file.display().to_string();
            let sol = scene_path::poses_to_configs(l, &rows, &name, a.seed.unwrap_or(0))?;
            let mut line = format!(
                "poses: {} from {name} to joint configurations ({} inverse kinematics)",
                rows.len(),
                sol.methods
            );
            if let Some((step, i)) = sol.largest_step {
                line.push_str(&format!(
                    ", largest joint step {} (pose {} to pose {})",
                    emit::num(step),
                    i + 1,
                    i + 2
                ));
            }
            lines.push(line);
            extra.insert(
                "poses".into(),
                rows.iter().map(|r| r.1.clone()).collect::<Vec<_>>().into(),
            );
            (sol.configs, scene_path::labels("pose", &rows))
        }
        _ => {
            return Err(CliError::input(
                "prm traj path needs --waypoints FILE, or --poses FILE with --scene SCENE",
            ));
        }
    };
    let dof = waypoints[0].len();
    let lim = limits(Some(&a.vmax), &a.amax, dof, "each waypoint")?;
    let timing = match &a.blend {
        Some(b) => {
            let tol = scalar("--blend", b)?;
            if tol < 0.0 {
                return Err(CliError::input(format!(
                    "--blend {} must be 0 or more: it is how far the blends may leave the path (0: never, passing only the waypoints where the path goes straight on without stopping)",
                    num(tol)
                )));
            }
            PathTiming::Blended { tolerance: tol }
        }
        None => PathTiming::StopAtWaypoints,
    };
    if a.check
        && let Some(l) = &loaded
    {
        scene_path::check_path(l, &waypoints, &labels)?;
        lines.push(format!(
            "check: {} and {} are collision-free (resolution {})",
            crate::output::count(waypoints.len() as u32, "configuration"),
            crate::output::count((waypoints.len() - 1) as u32, "segment"),
            emit::num(l.checkers.space().resolution())
        ));
    }
    let length = path_length(&waypoints);
    if !length.is_finite() {
        // (each coordinate is finite: the sum of the segments' lengths overflows)
        let source = a.waypoints.as_ref().or(a.poses.as_ref());
        let mut run = 0.0f64;
        let at = waypoints
            .windows(2)
            .position(|w| {
                run += path_length(w);
                !run.is_finite()
            })
            .map_or(waypoints.len() - 1, |i| i + 1);
        return Err(CliError::input(format!(
            "{}: the path is too long to time: its length passes the largest number (about 1.8e308) at {}",
            source.map_or_else(|| "the path".to_string(), |f| f.display().to_string()),
            labels
                .get(at)
                .map_or_else(|| format!("point {}", at + 1), |l| l.long())
        )));
    }
    let mut zones = Vec::new();
    let mut clearance_zones: Option<(f64, Vec<(f64, f64)>)> = None;
    if let Some(d) = &a.guard_distance {
        let d = scalar("--guard-distance", d)?;
        if d < 0.0 {
            return Err(CliError::input(format!(
                "--guard-distance {} must not be negative",
                num(d)
            )));
        }
        let gl = guard_limits(&a, dof)?;
        lines.extend(guard_note(&gl, &lim));
        if 2.0 * d >= length {
            zones.push(Zone::new(0.0, length, gl));
        } else {
            zones = Zone::guarded_ends(length, d, gl);
        }
    } else if let (Some(c), Some(l)) = (&a.guard_clearance, &loaded) {
        let c = scalar("--guard-clearance", c)?;
        if c <= 0.0 {
            return Err(CliError::input(format!(
                "--guard-clearance {} must be positive",
                num(c)
            )));
        }
        let gl = guard_limits(&a, dof)?;
        lines.extend(guard_note(&gl, &lim));
        let step = l.checkers.space().resolution();
        let found = scene_path::clearance_zones(l.checkers.checker(), &waypoints, step, c);
        zones = found
            .iter()
            .map(|(s0, s1)| Zone::new(*s0, s1.min(length), gl.clone()))
            .collect();
        clearance_zones = Some((c, found));
    }
    let opts = PathOptions {
        timing,
        zones,
        ..PathOptions::default()
    };
    let timed = time_path_with(&waypoints, &lim, &opts).map_err(lib_error)?;
    if a.check
        && let Some(l) = &loaded
    {
        // the motion itself: blends leave the checked segments, and the segments' own check
        // samples an arm with sampled edges at the resolution
        if let Some(hit) = scene_path::first_timed_collision(l, &timed) {
            let path: Vec<&[f64]> = waypoints.iter().map(|w| w.as_slice()).collect();
            return Err(if crate::commands::timing::on_polyline(&hit.q, &path) {
                hit.segment_error()
            } else {
                hit.error()
            });
        }
        if let PathTiming::Blended { .. } = timing {
            lines.push("check: the blended motion is collision-free too".into());
        }
    }
    let mut summary = emit::path_summary(&timed, waypoints.len(), timing);
    match (&clearance_zones, timed.zone_times()) {
        (Some((c, found)), times) => {
            let guarded: f64 = times.iter().sum();
            if found.is_empty() {
                summary.push_str(&format!(
                    ", guarded 0 s (the clearance never falls below {}), free {} s",
                    num(*c),
                    num(timed.free_time())
                ));
            } else {
                summary.push_str(&format!(
                    ", guarded {} s in {} zone{} (clearance below {} at path distance {}), free {} s",
                    num(guarded),
                    found.len(),
                    if found.len() == 1 { "" } else { "s" },
                    num(*c),
                    intervals_text(found, 6),
                    num(timed.free_time())
                ));
            }
        }
        (None, [whole]) => summary.push_str(&format!(", guarded {} s (whole path)", num(*whole))),
        (None, [start, end]) => summary.push_str(&format!(
            ", guarded start {} s, free {} s, guarded end {} s",
            num(*start),
            num(timed.free_time()),
            num(*end)
        )),
        _ => {}
    }
    lines.push(summary);
    extra.extend(emit::path_keys(&timed));
    if let Some((_, found)) = &clearance_zones {
        extra.insert(
            "zones".into(),
            found
                .iter()
                .map(|(s0, s1)| serde_json::json!([s0, s1.min(length)]))
                .collect::<Vec<_>>()
                .into(),
        );
    }
    let marks = PlotMarks {
        via_times: timed.waypoint_times().to_vec(),
        vmax: Some(lim.iter().map(|l| l.vmax).collect()),
        amax: Some(lim.iter().map(|l| l.amax).collect()),
    };
    emit_marked(
        timed.trajectory(),
        &a.out,
        &lines.join("\n"),
        &extra,
        &marks,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_errors_count_from_one() {
        let e = lib_error(
            TrajectoryError::NonFinite {
                field: "q0",
                value: f64::NAN,
            }
            .for_joint(0),
        );
        assert_eq!(e.message, "joint 1: q0 must be finite, got NaN");
        assert_eq!(e.code, crate::error::EXIT_BAD_INPUT);
        let u = lib_error(TrajectoryError::DurationUnreachable { duration: 1.0 }.for_joint(1));
        assert_eq!(u.code, crate::error::EXIT_NO_ANSWER);
    }
}
