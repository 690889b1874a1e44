//! `prm ik`: inverse kinematics of a scene's planar arm (textbook §5.6: paths given as
//! end-effector poses are turned into joint configurations).
//!
//! `prm ik SCENE --pose x,y[,theta]` prints every joint solution within the scene's joint
//! limits: both elbow branches in closed form for a two-link arm reaching a position and for
//! a three-link arm reaching a pose (position and orientation), one damped-least-squares
//! solution otherwise. `--near Q` keeps the solution nearest a configuration, `--check` drops
//! solutions in collision (naming the obstacle), `--json` prints
//! `{"pose": [...], "solutions": [[...]], "reachable": true}`.
//!
//! Exit codes: 0 with at least one solution, 1 when the pose is unreachable (or every
//! solution collides), 2 for bad input. The glue in this module ([`solve_pose`],
//! [`nearest`]) is shared with `prm traj path --poses`.

use std::f64::consts::{PI, TAU};
use std::fmt;
use std::path::PathBuf;

use clap::Args;
use prm_scene::robot::ik::{self, IkError, IkOptions, IkTarget};
use prm_scene::robot::{PlanarArm, SelfCollision};
use prm_scene::{Robot, Scene};

use crate::args::parse_numbers;
use crate::error::{CliError, CliResult};
use crate::job::load_scene;

/// Largest FK residual (position, and wrapped orientation) a reported solution may have.
const RESIDUAL: f64 = 1e-9;

/// Which solutions a caller of [`solve_pose`] takes (collision-free ones, say).
pub type Accept<'a> = dyn Fn(&[f64]) -> bool + 'a;

/// Restarts of the numeric solver when a solution must also be accepted by the caller
/// (collision-free): a redundant arm reaches most poses in many postures, some of them free.
pub const ACCEPTING_RESTARTS: usize = 255;

/// Arguments of `prm ik`.
#[derive(Debug, Args)]
pub struct IkArgs {
    /// Scene file (TOML or JSON) whose robot is a planar arm.
    scene: PathBuf,
    /// Target of the tip: a position x,y, or a pose x,y,theta with theta the absolute angle of
    /// the last link in radians.
    #[arg(long, value_name = "X,Y[,THETA]", allow_hyphen_values = true)]
    pose: String,
    /// Seed of the numeric solver's restarts (arms without a closed form).
    #[arg(long, value_name = "S", default_value_t = 0, value_parser = crate::args::whole::<u64>(0))]
    seed: u64,
    /// Keep only the solution nearest this configuration (one angle per joint, comma-separated).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    near: Option<String>,
    /// Check every solution against the scene's obstacles and drop those in collision,
    /// naming what they hit.
    #[arg(long)]
    check: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// How the solutions were found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The two-link closed form (both elbow branches), also used for the first two links of a
    /// three-link arm given a full pose.
    ClosedForm,
    /// Damped least squares with seeded restarts (one solution).
    Numeric,
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Method::ClosedForm => "closed form",
            Method::Numeric => "numeric",
        })
    }
}

/// Why a well-formed pose has no solution (the answer "no", exit 1).
#[derive(Debug, Clone, PartialEq)]
pub enum Unreachable {
    /// The position is farther from the base than the arm reaches.
    TooFar {
        /// Distance from the base (to the wrist for a three-link pose).
        distance: f64,
        /// Whether `distance` and `reach` are the wrist's (the pose less the last link) and
        /// the first two links', for a three-link arm given an orientation.
        wrist: bool,
        /// The largest reachable distance.
        reach: f64,
    },
    /// The position is nearer the base than the folded arm can come.
    TooNear {
        /// Distance from the base (to the wrist for a three-link pose).
        distance: f64,
        /// As for [`Unreachable::TooFar`].
        wrist: bool,
        /// The smallest reachable distance.
        inner: f64,
    },
    /// A two-link arm reaches the position only with other orientations of the last link.
    Orientation {
        /// The requested orientation.
        theta: f64,
        /// The orientations of the solutions that reach the position.
        reachable: Vec<f64>,
    },
    /// Every solution that reaches the pose breaks a joint limit.
    JointLimits {
        /// Number of solutions ignoring the limits.
        candidates: usize,
    },
    /// The closed form's solutions miss the pose by more than [`RESIDUAL`] in floating point
    /// (none breaks a limit).
    Imprecise {
        /// Number of solutions.
        candidates: usize,
    },
    /// The numeric solver found no solution within the limits.
    NotFound {
        /// Attempts made.
        attempts: usize,
        /// The restart seed.
        seed: u64,
    },
}

impl fmt::Display for Unreachable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unreachable::TooFar {
                distance,
                reach,
                wrist: false,
            } => write!(
                f,
                "it is {} from the base, farther than the arm's reach {}",
                short(*distance),
                short(*reach)
            ),
            Unreachable::TooFar {
                distance,
                reach,
                wrist: true,
            } => write!(
                f,
                "with the last link at that angle the wrist (the start of the last link) would be {} from the base, farther than the first two links reach ({})",
                short(*distance),
                short(*reach)
            ),
            Unreachable::TooNear {
                distance,
                inner,
                wrist: false,
            } => write!(
                f,
                "it is {} from the base, nearer than the folded arm comes ({})",
                short(*distance),
                short(*inner)
            ),
            Unreachable::TooNear {
                distance,
                inner,
                wrist: true,
            } => write!(
                f,
                "with the last link at that angle the wrist (the start of the last link) would be {} from the base, nearer than the first two links fold ({})",
                short(*distance),
                short(*inner)
            ),
            Unreachable::Orientation { theta, reachable } => write!(
                f,
                "a two-link arm reaches this position only with the last link at {} rad, not {}",
                reachable
                    .iter()
                    .map(|v| short(*v))
                    .collect::<Vec<_>>()
                    .join(" or "),
                short(*theta)
            ),
            Unreachable::JointLimits { candidates: 1 } => {
                f.write_str("its only solution breaks the scene's joint limits")
            }
            Unreachable::JointLimits { candidates: 2 } => {
                f.write_str("both elbow solutions break the scene's joint limits")
            }
            Unreachable::JointLimits { candidates } => write!(
                f,
                "all {candidates} solutions break the scene's joint limits"
            ),
            Unreachable::Imprecise { candidates } => write!(
                f,
                "the closed form's {} miss it by more than {RESIDUAL:e} in floating point",
                if *candidates == 1 {
                    "solution"
                } else {
                    "solutions"
                }
            ),
            Unreachable::NotFound { attempts, seed } => write!(
                f,
                "the numeric solver found no solution within the joint limits ({attempts} attempts, seed {seed})"
            ),
        }
    }
}

/// The solutions of one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Solutions {
    /// Joint configurations inside the bounds whose tip reaches the pose to [`RESIDUAL`].
    pub configs: Vec<Vec<f64>>,
    /// How they were found.
    pub method: Method,
}

/// Wraps an angle into `(-π, π]`.
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI { w - TAU } else { w }
}

/// A number rounded for messages (12 significant digits, trailing zeros dropped).
fn short(x: f64) -> String {
    let r = format!("{:.12}", x);
    let r = r.trim_end_matches('0').trim_end_matches('.').to_string();
    if r == "-0" { "0".into() } else { r }
}

/// `(x, y)` or `(x, y, θ)` for messages.
pub fn pose_text(pose: &[f64]) -> String {
    format!(
        "({})",
        pose.iter()
            .map(|v| short(*v))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Parses a pose given to `flag`: two or three finite numbers.
///
/// # Errors
/// Exit 2 naming the flag and value.
pub fn parse_pose(flag: &str, text: &str) -> CliResult<Vec<f64>> {
    let v = parse_numbers(flag, text).map_err(CliError::input)?;
    if !(v.len() == 2 || v.len() == 3) {
        return Err(CliError::input(format!(
            "{flag} '{text}' has {}, but a pose is x,y or x,y,theta",
            crate::output::count(v.len() as u32, "value")
        )));
    }
    Ok(v)
}

/// The scene's planar arm, or exit 2 naming the robot kind.
///
/// # Errors
/// Exit 2 when the robot is not a planar arm.
pub fn planar_arm<'a>(scene: &'a Scene, origin: &str) -> CliResult<&'a PlanarArm> {
    match scene.robot() {
        Robot::PlanarArm(arm) => Ok(arm),
        other => Err(CliError::input(format!(
            "{origin}: inverse kinematics needs a planar-arm robot, but the scene's robot is a {}",
            other.kind_name()
        ))),
    }
}

fn ik_error(e: IkError) -> CliError {
    CliError::input(format!("inverse kinematics: {e}"))
}

/// `q` with every joint shifted by a multiple of 2π into `bounds` (the tip pose is
/// unchanged), nearest to `near` joint by joint when given, else the smallest shift; `None`
/// when some joint fits no shift.
fn fit_bounds(q: &[f64], bounds: &[[f64; 2]], near: Option<&[f64]>) -> Option<Vec<f64>> {
    const EPS: f64 = 1e-12;
    let mut out = Vec::with_capacity(q.len());
    for (j, (&v, b)) in q.iter().zip(bounds).enumerate() {
        let mut best: Option<(f64, f64)> = None;
        for k in -4i32..=4 {
            let c = v + f64::from(k) * TAU;
            if c < b[0] - EPS || c > b[1] + EPS {
                continue;
            }
            let c = c.clamp(b[0], b[1]);
            let score = match near {
                Some(n) => (c - n[j]).abs(),
                None => f64::from(k.abs()),
            };
            if best.is_none_or(|(s, _)| score < s) {
                best = Some((score, c));
            }
        }
        out.push(best?.1);
    }
    Some(out)
}

/// The FK residual of `q` against `pose` (position norm plus wrapped orientation error).
fn residual(arm: &PlanarArm, q: &[f64], pose: &[f64]) -> f64 {
    let [x, y, theta] = arm.tip_pose(q);
    let mut r = (x - pose[0]).hypot(y - pose[1]);
    if let Some(t) = pose.get(2) {
        r += wrap(theta - t).abs();
    }
    r
}

/// Closed-form solutions (ignoring limits) when one exists for this arm and target:
/// `Some(Ok(raw))`, `Some(Err(reason))` when unreachable, `None` when there is no closed form.
fn closed_form(
    arm: &PlanarArm,
    pose: &[f64],
) -> CliResult<Option<Result<Vec<Vec<f64>>, Unreachable>>> {
    let links = arm.links();
    let base = arm.base();
    let two = |sub: &PlanarArm,
               p: [f64; 2],
               wrist: bool|
     -> CliResult<Result<Vec<[f64; 2]>, Unreachable>> {
        match ik::two_link(sub, p).map_err(ik_error)? {
            Some([a, b]) => Ok(Ok(vec![a, b])),
            None => {
                let (l1, l2) = (sub.links()[0], sub.links()[1]);
                let distance = (p[0] - base[0]).hypot(p[1] - base[1]);
                Ok(Err(if distance > l1 + l2 {
                    Unreachable::TooFar {
                        distance,
                        reach: l1 + l2,
                        wrist,
                    }
                } else {
                    Unreachable::TooNear {
                        distance,
                        inner: (l1 - l2).abs(),
                        wrist,
                    }
                }))
            }
        }
    };
    // with a zero-length link among the first two, one joint is free (the tip stays put when
    // it turns), which the closed form's two branches do not span: the numeric solver, within
    // the limits, except for an orientation no configuration has (first link of no length:
    // the last link points from the base to the tip)
    if links.len() >= 2 && links[..2].contains(&0.0) {
        if let ([0.0, l2], [x, y, theta]) = (links, pose)
            && *l2 > 0.0
        {
            let toward = (y - base[1]).atan2(x - base[0]);
            if wrap(theta - toward).abs() > RESIDUAL {
                return Ok(Some(Err(Unreachable::Orientation {
                    theta: *theta,
                    reachable: vec![toward],
                })));
            }
        }
        return Ok(None);
    }
    // a two-link arm of equal links folds onto its base, where the first joint is free: any
    // orientation of the last link is reached there (the two branches fix the first joint)
    if let ([l1, l2], [x, y, theta]) = (links, pose) {
        let tiny = 1e-12 * (l1 + l2);
        if (l1 - l2).abs() <= tiny && (x - base[0]).hypot(y - base[1]) <= tiny {
            return Ok(Some(Ok(vec![vec![wrap(theta - PI), PI]])));
        }
    }
    match (links.len(), pose.len()) {
        (2, 2) => Ok(Some(
            two(arm, [pose[0], pose[1]], false)?
                .map(|v| v.into_iter().map(|q| q.to_vec()).collect()),
        )),
        (2, 3) => Ok(Some(two(arm, [pose[0], pose[1]], false)?.and_then(|v| {
            let all: Vec<Vec<f64>> = v.into_iter().map(|q| q.to_vec()).collect();
            let matching: Vec<Vec<f64>> = all
                .iter()
                .filter(|q| wrap(q[0] + q[1] - pose[2]).abs() <= RESIDUAL)
                .cloned()
                .collect();
            if matching.is_empty() {
                let mut reachable: Vec<f64> = Vec::new();
                for q in &all {
                    let t = wrap(q[0] + q[1]);
                    if !reachable.iter().any(|r| wrap(r - t).abs() <= RESIDUAL) {
                        reachable.push(t);
                    }
                }
                Err(Unreachable::Orientation {
                    theta: pose[2],
                    reachable,
                })
            } else {
                Ok(matching)
            }
        }))),
        (3, 3) => {
            let sub = PlanarArm::new(base, links[..2].to_vec(), 0.0, SelfCollision::Ignore)
                .ok_or_else(|| CliError::input("inverse kinematics: the arm is malformed"))?;
            let (s, c) = pose[2].sin_cos();
            let wrist = [pose[0] - links[2] * c, pose[1] - links[2] * s];
            Ok(Some(two(&sub, wrist, true)?.map(|v| {
                v.into_iter()
                    .map(|q| vec![q[0], q[1], wrap(pose[2] - q[0] - q[1])])
                    .collect()
            })))
        }
        _ => Ok(None),
    }
}

/// Every solution of `pose` (2 or 3 values) within `bounds`: both elbow branches in closed
/// form where one exists, else one numeric solution from `near` (then seeded restarts). With
/// `accept` (collision-free, say), the numeric solver looks for a solution it takes over
/// [`ACCEPTING_RESTARTS`] restarts, and returns one it does not take only when it finds none
/// (the closed form's solutions are all returned: the caller sorts them).
/// Joint angles are shifted by multiples of 2π towards `near` where the bounds allow.
///
/// # Returns
/// `Ok(Ok(solutions))` with at least one configuration, or `Ok(Err(reason))` when the pose is
/// unreachable.
///
/// # Errors
/// Exit 2 for malformed input (bounds, `near` of the wrong length).
pub fn solve_pose(
    arm: &PlanarArm,
    bounds: &[[f64; 2]],
    pose: &[f64],
    near: Option<&[f64]>,
    seed: u64,
    accept: Option<&Accept<'_>>,
) -> CliResult<Result<Solutions, Unreachable>> {
    if let Some(n) = near
        && n.len() != arm.link_count()
    {
        return Err(CliError::input(format!(
            "the configuration to stay near has {} but the arm has {}",
            crate::output::count(n.len() as u32, "value"),
            crate::output::count(arm.link_count() as u32, "joint")
        )));
    }
    if bounds.len() != arm.link_count() {
        return Err(ik_error(IkError::BoundsCount {
            links: arm.link_count(),
            bounds: bounds.len(),
        }));
    }
    if let Some(raw) = closed_form(arm, pose)? {
        let raw = match raw {
            Ok(raw) => raw,
            Err(reason) => return Ok(Err(reason)),
        };
        // one posture once: the two branches of a stretched or folded arm are the same
        // angles modulo 2π (a folded elbow at π and at -π)
        let mut distinct: Vec<Vec<f64>> = Vec::with_capacity(raw.len());
        for q in raw {
            let same = |c: &Vec<f64>| c.iter().zip(&q).all(|(a, b)| wrap(a - b).abs() <= RESIDUAL);
            if !distinct.iter().any(same) {
                distinct.push(q);
            }
        }
        let candidates = distinct.len();
        let mut configs: Vec<Vec<f64>> = Vec::new();
        let mut imprecise = 0;
        for q in distinct {
            let Some(q) = fit_bounds(&q, bounds, near) else {
                continue;
            };
            if residual(arm, &q, pose) > RESIDUAL {
                imprecise += 1;
                continue;
            }
            configs.push(q);
        }
        if configs.is_empty() {
            return Ok(Err(if imprecise > 0 {
                Unreachable::Imprecise { candidates }
            } else {
                Unreachable::JointLimits { candidates }
            }));
        }
        return Ok(Ok(Solutions {
            configs,
            method: Method::ClosedForm,
        }));
    }
    let target = if pose.len() == 3 {
        IkTarget::Pose([pose[0], pose[1], pose[2]])
    } else {
        IkTarget::Position([pose[0], pose[1]])
    };
    let options = IkOptions::with_seed(seed);
    let distance = (pose[0] - arm.base()[0]).hypot(pose[1] - arm.base()[1]);
    let acceptable = match accept {
        Some(ok) => {
            let more = IkOptions {
                restarts: ACCEPTING_RESTARTS,
                ..options
            };
            ik::solve_accepting(arm, bounds, target, near, &more, &mut |q| {
                residual(arm, q, pose) <= RESIDUAL && ok(q)
            })
            .map_err(ik_error)?
        }
        None => None,
    };
    let found = match acceptable {
        Some(q) => Some(q),
        // (none accepted: a solution that is not, for the caller to report)
        None => ik::solve(arm, bounds, target, near, &options).map_err(ik_error)?,
    };
    match found {
        Some(q) if residual(arm, &q, pose) <= RESIDUAL => Ok(Ok(Solutions {
            configs: vec![q],
            method: Method::Numeric,
        })),
        _ if distance > arm.reach() => Ok(Err(Unreachable::TooFar {
            distance,
            reach: arm.reach(),
            wrist: false,
        })),
        _ if distance < inner_reach(arm.links()) => Ok(Err(Unreachable::TooNear {
            distance,
            inner: inner_reach(arm.links()),
            wrist: false,
        })),
        _ => Ok(Err(Unreachable::NotFound {
            attempts: options.restarts + 1,
            seed,
        })),
    }
}

/// The least distance from the base that the tip of an arm with these link lengths reaches
/// whatever its joint angles (limits ignored): the longest link less all the others, or 0.
fn inner_reach(links: &[f64]) -> f64 {
    let total: f64 = links.iter().sum();
    let longest = links.iter().copied().fold(0.0, f64::max);
    (longest - (total - longest)).max(0.0)
}

/// Index of the configuration nearest `near` (Euclidean); 0 without `near` or for an empty list.
fn nearest(configs: &[Vec<f64>], near: Option<&[f64]>) -> usize {
    let Some(n) = near else { return 0 };
    let d = |q: &Vec<f64>| -> f64 { q.iter().zip(n).map(|(a, b)| (a - b) * (a - b)).sum() };
    configs
        .iter()
        .enumerate()
        .min_by(|a, b| d(a.1).total_cmp(&d(b.1)))
        .map_or(0, |(i, _)| i)
}

/// A configuration as `(a, b, …)` for messages.
pub fn config_text(q: &[f64]) -> String {
    format!(
        "({})",
        q.iter().map(|v| short(*v)).collect::<Vec<_>>().join(", ")
    )
}

/// Runs `prm ik`.
pub fn run(args: IkArgs) -> CliResult {
    let loaded = load_scene(&args.scene, None)?;
    let arm = planar_arm(&loaded.scene, &loaded.origin)?;
    let pose = parse_pose("--pose", &args.pose)?;
    let dof = arm.link_count();
    let near = match &args.near {
        Some(text) => {
            let q = parse_numbers("--near", text).map_err(CliError::input)?;
            if q.len() != dof {
                return Err(CliError::input(format!(
                    "--near has {} but the arm has {}",
                    crate::output::count(q.len() as u32, "value"),
                    crate::output::count(dof as u32, "joint")
                )));
            }
            Some(q)
        }
        None => None,
    };
    let bounds = loaded.scene.bounds();
    let name = loaded
        .scene
        .name()
        .map_or_else(|| loaded.origin.clone(), str::to_string);
    let checker = args.check.then(|| loaded.checkers.checker());
    let collision_free = |q: &[f64]| checker.is_none_or(|c| c.first_collision(q).is_none());
    let accept: Option<&Accept<'_>> = args.check.then_some(&collision_free);
    let solutions = match solve_pose(arm, &bounds, &pose, near.as_deref(), args.seed, accept)? {
        Ok(s) => s,
        Err(reason) => {
            let message = format!("pose {} is unreachable: {reason}", pose_text(&pose));
            if args.json {
                let v = serde_json::json!({
                    "pose": pose,
                    "solutions": Vec::<Vec<f64>>::new(),
                    "reachable": false,
                    "reason": reason.to_string(),
                });
                outln!("{v}");
            }
            return Err(CliError::no_answer(message));
        }
    };
    // (configuration, what it hits) for every solution
    let marked: Vec<(Vec<f64>, Option<String>)> = solutions
        .configs
        .iter()
        .map(|q| {
            let hit = checker
                .and_then(|c| c.first_collision(q))
                .map(|c| c.to_string());
            (q.clone(), hit)
        })
        .collect();
    let free: Vec<Vec<f64>> = marked
        .iter()
        .filter(|(_, hit)| hit.is_none())
        .map(|(q, _)| q.clone())
        .collect();
    let kept: Vec<Vec<f64>> = match &near {
        Some(n) if !free.is_empty() => vec![free[nearest(&free, Some(n))].clone()],
        _ => free.clone(),
    };
    if args.json {
        let mut v = serde_json::json!({
            "pose": pose,
            "solutions": kept,
            "reachable": true,
            "method": solutions.method.to_string(),
        });
        if args.check {
            v["colliding"] = marked
                .iter()
                .filter_map(|(q, hit)| {
                    hit.as_ref()
                        .map(|h| serde_json::json!({"q": q, "collides_with": h}))
                })
                .collect();
        }
        outln!("{v}");
    } else {
        out!(
            "{}",
            table(&name, &pose, &solutions, &marked, &kept, args.check)
        );
    }
    if kept.is_empty() {
        let hits: Vec<String> = marked
            .iter()
            .enumerate()
            .filter_map(|(i, (_, h))| h.as_ref().map(|h| format!("solution {} hits {h}", i + 1)))
            .collect();
        return Err(CliError::no_answer(match solutions.method {
            Method::ClosedForm => format!(
                "pose {} has no collision-free solution: {}",
                pose_text(&pose),
                hits.join(", ")
            ),
            // the numeric solver samples postures: none free among those it found
            Method::Numeric => format!(
                "found no collision-free solution of pose {} in {} attempts (seed {}; another --seed may find one): {}",
                pose_text(&pose),
                ACCEPTING_RESTARTS + 1,
                args.seed,
                hits.join(", ")
            ),
        }));
    }
    Ok(())
}

/// The human table of `prm ik`.
fn table(
    name: &str,
    pose: &[f64],
    solutions: &Solutions,
    marked: &[(Vec<f64>, Option<String>)],
    kept: &[Vec<f64>],
    check: bool,
) -> String {
    let dof = marked.first().map_or(0, |(q, _)| q.len());
    // every row is listed; when some are not kept (in collision, or not the nearest to
    // --near), the header says how many are
    let count = |n: usize| format!("{n} solution{}", if n == 1 { "" } else { "s" });
    let counted = if kept.len() == marked.len() {
        count(kept.len())
    } else {
        format!("{}, {} kept", count(marked.len()), kept.len())
    };
    let mut s = format!(
        "{name}: pose {}, {counted} ({}, {dof} joint{})\n",
        pose_text(pose),
        solutions.method,
        if dof == 1 { "" } else { "s" }
    );
    s.push_str("   #");
    for j in 1..=dof {
        s.push_str(&format!(" {:>14}", format!("q{j}")));
    }
    if check {
        s.push_str("  collision");
    }
    s.push('\n');
    for (i, (q, hit)) in marked.iter().enumerate() {
        let is_kept = kept.iter().any(|k| k == q);
        s.push_str(&format!("{:>4}", i + 1));
        for v in q {
            s.push_str(&format!(" {:>14.9}", v + 0.0));
        }
        match (check, hit) {
            (true, Some(h)) => s.push_str(&format!("  {h} (dropped)")),
            (true, None) if is_kept => s.push_str("  free"),
            (true, None) => s.push_str("  free (not nearest to --near)"),
            (false, _) if !is_kept => s.push_str("  (not nearest to --near)"),
            (false, _) => {}
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm(links: Vec<f64>) -> PlanarArm {
        PlanarArm::new([0.0, 0.0], links, 0.0, SelfCollision::Ignore).unwrap()
    }

    #[test]
    fn two_link_both_elbows_and_limits() {
        let a = arm(vec![1.0, 1.0]);
        let b = [[-PI, PI], [-3.0, 3.0]];
        let s = solve_pose(&a, &b, &[1.0, 1.0], None, 0, None)
            .unwrap()
            .unwrap();
        assert_eq!(s.configs.len(), 2);
        assert_eq!(s.method, Method::ClosedForm);
        // elbow limited to one sign: only one branch is left
        let one = solve_pose(&a, &[[-PI, PI], [0.0, 3.0]], &[1.0, 1.0], None, 0, None)
            .unwrap()
            .unwrap();
        assert_eq!(one.configs.len(), 1);
        assert!(one.configs[0][1] > 0.0);
        let far = solve_pose(&a, &b, &[3.0, 0.0], None, 0, None)
            .unwrap()
            .unwrap_err();
        assert!(matches!(far, Unreachable::TooFar { .. }), "{far:?}");
        assert!(far.to_string().contains("farther than the arm's reach 2"));
    }

    #[test]
    fn shifts_by_two_pi_towards_near() {
        let a = arm(vec![1.0, 1.0]);
        let b = [[-7.0, 7.0], [-3.0, 3.0]];
        let s = solve_pose(&a, &b, &[-1.0, 0.0], Some(&[6.0, 0.5]), 0, None)
            .unwrap()
            .unwrap();
        let i = nearest(&s.configs, Some(&[6.0, 0.5]));
        assert!(s.configs[i][0] > 3.0, "{:?}", s.configs);
        assert!(residual(&a, &s.configs[i], &[-1.0, 0.0]) < 1e-12);
    }

    #[test]
    fn three_link_pose_and_orientation() {
        let a = arm(vec![1.0, 1.0, 0.5]);
        let b = [[-PI, PI]; 3];
        let s = solve_pose(&a, &b, &[1.2, 0.8, 0.3], None, 0, None)
            .unwrap()
            .unwrap();
        assert_eq!(s.configs.len(), 2);
        for q in &s.configs {
            assert!(residual(&a, q, &[1.2, 0.8, 0.3]) < 1e-12);
        }
        let two = arm(vec![1.0, 1.0]);
        let e = solve_pose(&two, &[[-PI, PI]; 2], &[2.0, 0.0, 1.0], None, 0, None)
            .unwrap()
            .unwrap_err();
        assert!(matches!(e, Unreachable::Orientation { .. }));
        let ok = solve_pose(&two, &[[-PI, PI]; 2], &[2.0, 0.0, 0.0], None, 0, None)
            .unwrap()
            .unwrap();
        assert_eq!(ok.configs.len(), 1, "stretched: the branches coincide");
    }

    #[test]
    fn zero_length_links_leave_a_joint_free() {
        let b = [[-3.1, 3.1]; 2];
        // the last link has no length: any elbow keeps the tip, the orientation picks it
        let short = arm(vec![1.0, 0.0]);
        let s = solve_pose(&short, &b, &[1.0, 0.0, 0.5], None, 0, None)
            .unwrap()
            .unwrap();
        assert!(residual(&short, &s.configs[0], &[1.0, 0.0, 0.5]) < 1e-9);
        // no length at all: the tip is the base, any orientation is reached
        let none = arm(vec![0.0, 0.0]);
        let s = solve_pose(&none, &b, &[0.0, 0.0, 1.0], None, 0, None)
            .unwrap()
            .unwrap();
        assert!(residual(&none, &s.configs[0], &[0.0, 0.0, 1.0]) < 1e-9);
        // the first link has no length: the tip's direction is the last link's
        let first = arm(vec![0.0, 1.0]);
        let e = solve_pose(&first, &b, &[0.0, 1.0, 0.3], None, 0, None)
            .unwrap()
            .unwrap_err();
        assert!(
            matches!(e, Unreachable::Orientation { ref reachable, .. } if (reachable[0] - PI / 2.0).abs() < 1e-12),
            "the last link must point at the tip: {e:?}"
        );
        // position only, the free joint limited: a solution inside the limits is found
        let limited = [[-3.1, 3.1], [0.5, 1.0]];
        let s = solve_pose(&short, &limited, &[1.0, 0.0], None, 0, None)
            .unwrap()
            .unwrap();
        assert!((0.5..=1.0).contains(&s.configs[0][1]), "{:?}", s.configs);
        let s = solve_pose(&first, &b, &[0.0, 1.0, PI / 2.0], None, 0, None)
            .unwrap()
            .unwrap();
        assert!(residual(&first, &s.configs[0], &[0.0, 1.0, PI / 2.0]) < 1e-9);
    }

    #[test]
    fn numeric_for_many_links() {
        let a = arm(vec![1.0; 4]);
        let b = [[-3.0, 3.0]; 4];
        let s = solve_pose(&a, &b, &[2.0, 1.0], None, 0, None)
            .unwrap()
            .unwrap();
        assert_eq!(s.method, Method::Numeric);
        assert!(residual(&a, &s.configs[0], &[2.0, 1.0]) < 1e-9);
        assert!(solve_pose(&a, &b, &[1.0], Some(&[0.0]), 0, None).is_err());
    }

    #[test]
    fn pose_parsing() {
        assert_eq!(parse_pose("--pose", "1, 2").unwrap(), vec![1.0, 2.0]);
        assert!(
            parse_pose("--pose", "1")
                .unwrap_err()
                .message
                .contains("has 1 value,")
        );
        assert!(
            parse_pose("--pose", "1,x")
                .unwrap_err()
                .message
                .contains("'x'")
        );
        assert_eq!(pose_text(&[1.0, -0.5]), "(1, -0.5)");
    }
}
