//! `prm traj path` in a scene: end-effector poses to joint configurations by inverse
//! kinematics (textbook §5.6), collision checks of the joint path, and guarded zones where
//! the robot comes near an obstacle (Fig. 5.10).

use prm_core::{LocalPlanner, MotionCheck, ValidityChecker};
use prm_scene::SceneChecker;

use crate::commands::ik::{Method, config_text, planar_arm, pose_text, solve_pose};
use crate::error::{CliError, CliResult};
use crate::job::LoadedScene;

/// Where a configuration of the joint path came from, for messages.
#[derive(Debug, Clone)]
pub struct Label {
    /// `pose` or `waypoint`.
    pub kind: &'static str,
    /// Position in the path, from 1.
    pub index: usize,
    /// Line of the CSV file it was read from (`None` for a waypoint of a JSON path, which is
    /// named by its index in the "path" array).
    pub line: Option<usize>,
}

impl Label {
    /// `pose 3`.
    pub fn short(&self) -> String {
        format!("{} {}", self.kind, self.index)
    }

    /// `pose 3 (line 4)`, or `waypoint 3 (path[2])` for a JSON path.
    pub fn long(&self) -> String {
        match self.line {
            Some(line) => format!("{} {} (line {line})", self.kind, self.index),
            None => format!("{} {} (path[{}])", self.kind, self.index, self.index - 1),
        }
    }
}

/// Labels for rows read from a CSV file.
pub fn labels(kind: &'static str, rows: &[(usize, Vec<f64>)]) -> Vec<Label> {
    rows.iter()
        .enumerate()
        .map(|(i, (line, _))| Label {
            kind,
            index: i + 1,
            line: Some(*line),
        })
        .collect()
}

/// Labels for the `n` waypoints of a JSON path (named by their index in its "path" array).
pub fn json_labels(kind: &'static str, n: usize) -> Vec<Label> {
    (0..n)
        .map(|i| Label {
            kind,
            index: i + 1,
            line: None,
        })
        .collect()
}

/// The joint path found for a pose sequence.
#[derive(Debug, Clone)]
pub struct PoseSolution {
    /// One configuration per pose.
    pub configs: Vec<Vec<f64>>,
    /// The methods used (closed form, numeric, or both).
    pub methods: String,
    /// Largest change of any joint between consecutive configurations, and the index of the
    /// first configuration of that step (`None` for a single pose).
    pub largest_step: Option<(f64, usize)>,
}

/// Candidates kept per pose by [`poses_to_configs`] (the lowest-cost ones) when the closed
/// forms solve the poses: more than their branches (two, at most four with their 2π turns
/// within the bounds).
const POSTURES_KEPT: usize = 8;

/// Candidates kept per pose when the numeric solver solves them: each costs a solve per
/// pose (about 1 ms on a 7-link arm), so fewer families go on; the first pose still tries
/// [`FIRST_POSTURES`] more starts and keeps the cheapest of them.
const NUMERIC_KEPT: usize = 3;

/// Joint values closer than this (rad) are one posture for [`poses_to_configs`]: the
/// numeric solver stops within its tolerance of a solution, so two starts that lead to the
/// same posture give values this close.
const SAME_POSTURE: f64 = 1e-6;

/// Postures the first pose's solutions are also sought near (seeded random configurations
/// within the bounds), so that a numeric solver's first posture is one of several families
/// rather than whichever the start or the middle of the bounds leads to.
const FIRST_POSTURES: usize = 7;

/// The cost of a joint path: its segments that collide (fewest first), then the sum of its
/// squared joint steps. Compared lexicographically, and added term by term, so the least
/// cost path is found pose by pose.
type Cost = (u32, f64);

fn cheaper(a: &Cost, b: &Cost) -> std::cmp::Ordering {
    a.0.cmp(&b.0).then(a.1.total_cmp(&b.1))
}

/// A solution kept for one pose: the least cost of a joint path ending at it, the solution
/// of the previous pose on that path (its index there), and the configuration. A pose's
/// kept solutions are sorted cheapest first.
struct Kept {
    cost: Cost,
    back: usize,
    config: Vec<f64>,
}

/// Converts `rows` (poses `x,y[,theta]` read from the file `name`) into joint configurations:
/// of the collision-free solutions of every pose, the sequence whose straight joint-space
/// segments collide the least often (never, when that can be), then with the least sum of
/// squared joint steps (starting from the scene's query start when it has one). Each pose's
/// solutions are found near each solution kept for the previous pose (the closed forms give
/// every elbow branch; the numeric solver for longer arms the posture nearest where it
/// starts; the first pose also near [`FIRST_POSTURES`] seeded postures), and the
/// [`POSTURES_KEPT`] cheapest are kept ([`NUMERIC_KEPT`] for the numeric solver), so a
/// branch that collides later is left from the start rather than jumped away from.
///
/// # Errors
/// Exit 2 when the robot is not a planar arm or a row is not a pose; exit 1 naming the line
/// of an unreachable pose, or of a pose without a collision-free solution.
pub fn poses_to_configs(
    loaded: &LoadedScene,
    rows: &[(usize, Vec<f64>)],
    name: &str,
    seed: u64,
) -> CliResult<PoseSolution> {
    let arm = planar_arm(&loaded.scene, &loaded.origin)?;
    if let Some((_, r)) = rows.first()
        && !(r.len() == 2 || r.len() == 3)
    {
        return Err(CliError::input(format!(
            "{name} has {}, but a pose is x,y or x,y,theta",
            crate::output::count(r.len() as u32, "column")
        )));
    }
    let bounds = loaded.scene.bounds();
    let start = loaded
        .scene
        .query_start()
        .map(<[f64]>::to_vec)
        .filter(|q| q.len() == arm.link_count());
    let (mut closed, mut numeric) = (false, false);
    let checker = loaded.checkers.checker();
    let free = |q: &[f64]| checker.first_collision(q).is_none();
    let squared =
        |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum() };
    // seeded postures for the first pose (the start, if any, first)
    let mut state = prm_core::sampling::splitmix64(seed ^ 0x705e_5eed);
    let postures: Vec<Vec<f64>> = (0..FIRST_POSTURES)
        .map(|_| {
            bounds
                .iter()
                .map(|b| {
                    state = prm_core::sampling::splitmix64(state);
                    let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                    b[0] + u * (b[1] - b[0])
                })
                .collect()
        })
        .collect();
    let segment_free = |a: &[f64], b: &[f64]| checker.check_motion(a, b).is_valid();
    let mut layers: Vec<Vec<Kept>> = Vec::with_capacity(rows.len());
    for (i, (line, pose)) in rows.iter().enumerate() {
        // the solutions near each kept solution of the previous pose (near the start first)
        let nears: Vec<Option<&[f64]>> = match layers.last() {
            Some(prev) => prev.iter().map(|k| Some(k.config.as_slice())).collect(),
            None => std::iter::once(start.as_deref())
                .chain(postures.iter().map(|q| Some(q.as_slice())))
                .collect(),
        };
        let mut found: Vec<Vec<f64>> = Vec::new();
        let mut unreachable = None;
        let mut numeric_here = false;
        for near in &nears {
            match solve_pose(arm, &bounds, pose, *near, seed, Some(&free))? {
                Ok(solutions) => {
                    match solutions.method {
                        Method::ClosedForm => closed = true,
                        Method::Numeric => {
                            numeric = true;
                            numeric_here = true;
                        }
                    }
                    // (one posture once: families that met go on as one)
                    for q in solutions.configs {
                        let same = |c: &Vec<f64>| {
                            c.iter().zip(&q).all(|(a, b)| (a - b).abs() <= SAME_POSTURE)
                        };
                        if !found.iter().any(same) {
                            found.push(q);
                        }
                    }
                }
                Err(reason) => {
                    unreachable.get_or_insert(reason);
                }
            }
        }
        if found.is_empty() {
            let reason = unreachable.map_or_else(String::new, |r| r.to_string());
            return Err(CliError::no_answer(format!(
                "{name} line {line}: pose {} {} is unreachable: {reason}",
                i + 1,
                pose_text(pose)
            )));
        }
        // only collision-free solutions (another elbow branch or posture may be free where
        // the nearest is not); a pose without one has no collision-free joint path
        let (free_ones, colliding): (Vec<Vec<f64>>, Vec<Vec<f64>>) =
            found.into_iter().partition(|q| free(q));
        if free_ones.is_empty() {
            let hit = checker
                .first_collision(&colliding[0])
                .map_or_else(String::new, |c| format!(", the first with {c}"));
            return Err(CliError::no_answer(format!(
                "{name} line {line}: pose {} {} has no collision-free solution ({} found collide{hit})",
                i + 1,
                pose_text(pose),
                crate::output::count(colliding.len() as u32, "solution")
            )));
        }
        let mut kept: Vec<Kept> = free_ones
            .into_iter()
            .map(|config| {
                let (cost, back) = match layers.last() {
                    Some(prev) => prev
                        .iter()
                        .enumerate()
                        .map(|(k, p)| {
                            let hit = u32::from(!segment_free(&p.config, &config));
                            ((p.cost.0 + hit, p.cost.1 + squared(&p.config, &config)), k)
                        })
                        .min_by(|a, b| cheaper(&a.0, &b.0).then(a.1.cmp(&b.1)))
                        .unwrap_or(((0, 0.0), 0)),
                    None => (
                        (0, start.as_deref().map_or(0.0, |s| squared(s, &config))),
                        0,
                    ),
                };
                Kept { cost, back, config }
            })
            .collect();
        // the cheapest first, ties in the order found (a stable sort: deterministic)
        kept.sort_by(|a, b| cheaper(&a.cost, &b.cost));
        kept.truncate(if numeric_here {
            NUMERIC_KEPT
        } else {
            POSTURES_KEPT
        });
        layers.push(kept);
    }
    // the cheapest path: back from the last pose's first (cheapest) solution
    let mut configs: Vec<Vec<f64>> = Vec::with_capacity(layers.len());
    let mut at = 0;
    for mut layer in layers.into_iter().rev() {
        let k = layer.swap_remove(at);
        configs.push(k.config);
        at = k.back;
    }
    configs.reverse();
    let methods = match (closed, numeric) {
        (true, true) => "closed form and numeric",
        (false, true) => "numeric",
        _ => "closed form",
    }
    .to_string();
    let largest_step = configs
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let step = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            (step, i)
        })
        .max_by(|a, b| a.0.total_cmp(&b.0));
    Ok(PoseSolution {
        configs,
        methods,
        largest_step,
    })
}

fn lerp(a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = x + t * (y - x);
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (y - x) * (y - x))
        .sum::<f64>()
        .sqrt()
}

/// Number of equal steps of at most `step` along a segment of length `d` (at least 1).
fn steps(d: f64, step: f64) -> usize {
    let n = (d / step).ceil();
    if n.is_finite() && n >= 1.0 {
        n.min(1e7) as usize
    } else {
        1
    }
}

/// Verifies every configuration (joint limits, obstacles) and every straight segment between
/// consecutive ones (the scene's local planner), in path order.
///
/// # Errors
/// Exit 2 (bad input, as a start or goal outside the bounds is for `plan`) naming the first
/// configuration outside the bounds; exit 1 naming the first configuration in collision, or
/// the first colliding segment with the obstacle it hits (found with
/// `first_collision` on points sampled along the segment when the local planner only says
/// invalid).
pub fn check_path(loaded: &LoadedScene, configs: &[Vec<f64>], labels: &[Label]) -> CliResult {
    let checker: &SceneChecker = loaded.checkers.checker();
    let bounds = loaded.scene.bounds();
    let resolution = loaded.checkers.space().resolution();
    let word = match loaded.scene.robot() {
        prm_scene::Robot::PlanarArm(_) => "joint",
        _ => "coordinate",
    };
    for (q, label) in configs.iter().zip(labels) {
        for (j, (v, b)) in q.iter().zip(&bounds).enumerate() {
            if !(b[0]..=b[1]).contains(v) {
                return Err(CliError::input(format!(
                    "{} is outside the scene's bounds: {word} {} is {v}, not in [{}, {}]",
                    label.long(),
                    j + 1,
                    b[0],
                    b[1]
                )));
            }
        }
    }
    let config_hit = |q: &[f64], label: &Label| -> CliResult {
        match checker.first_collision(q) {
            Some(c) => Err(CliError::no_answer(format!(
                "{} collides with {c} at configuration {}",
                label.long(),
                config_text(q)
            ))),
            None => Ok(()),
        }
    };
    if let (Some(q), Some(label)) = (configs.first(), labels.first()) {
        config_hit(q, label)?;
    }
    let mut buf = vec![0.0; configs.first().map_or(0, Vec::len)];
    for (i, w) in configs.windows(2).enumerate() {
        let (a, b) = (&w[0], &w[1]);
        if let MotionCheck::Valid = checker.check_motion(a, b) {
            continue;
        }
        // The local planner says invalid: find the first colliding point, 4x finer than the
        // resolution and at least 65,536 steps (a certified motion can be refused for an
        // obstacle far thinner than the resolution; only this error path pays for it)
        let n = steps(dist(a, b), resolution / 4.0).max(FIND_STEPS);
        let mut found = None;
        for k in 1..=n {
            lerp(a, b, k as f64 / n as f64, &mut buf);
            if let Some(c) = checker.first_collision(&buf) {
                found = Some((k, c));
                break;
            }
        }
        let segment = format!(
            "segment {} ({} to {})",
            i + 1,
            labels[i].short(),
            labels[i + 1].short()
        );
        return Err(match found {
            Some((k, _)) if k == n => config_hit(b, &labels[i + 1])
                .err()
                .unwrap_or_else(|| CliError::no_answer(format!("{segment} ends in collision"))),
            Some((_, c)) => CliError::no_answer(format!("{segment} collides with {c}")),
            // (certified arm motions: the certificate failed, so the motion touches or
            // passes within the check's margin of an obstacle between two of these samples)
            None => CliError::no_answer(format!(
                "{segment} is refused by the scene's motion check: it collides with, or passes too close to, an obstacle between configurations {} apart, none of which collides",
                crate::commands::traj::emit::num(dist(a, b) / n as f64)
            )),
        });
    }
    Ok(())
}

/// Configurations at least a refused segment is sampled at to find where it collides.
const FIND_STEPS: usize = 1 << 16;

/// The path-distance intervals where the robot's clearance (workspace distance to the nearest
/// obstacle) is below `clearance`, sampling every segment at most `step` apart and merging
/// neighbours. An interval between two samples is guarded when either end is, so the zones
/// cover every sampled crossing; a configuration without a clearance counts as guarded.
pub fn clearance_zones(
    checker: &SceneChecker,
    configs: &[Vec<f64>],
    step: f64,
    clearance: f64,
) -> Vec<(f64, f64)> {
    let inside = |q: &[f64]| checker.clearance(q).is_none_or(|c| c < clearance);
    let mut zones: Vec<(f64, f64)> = Vec::new();
    let mut push = |s0: f64, s1: f64| match zones.last_mut() {
        Some(last) if last.1 >= s0 => last.1 = last.1.max(s1),
        _ => zones.push((s0, s1)),
    };
    let mut buf = vec![0.0; configs.first().map_or(0, Vec::len)];
    let mut s = 0.0;
    for w in configs.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let len = dist(a, b);
        if len == 0.0 {
            continue;
        }
        let n = steps(len, step);
        let mut prev_inside = inside(a);
        let mut prev_s = s;
        for k in 1..=n {
            let t = k as f64 / n as f64;
            lerp(a, b, t, &mut buf);
            let here = if k == n { inside(b) } else { inside(&buf) };
            let sk = if k == n { s + len } else { s + t * len };
            if prev_inside || here {
                push(prev_s, sk);
            }
            prev_inside = here;
            prev_s = sk;
        }
        s += len;
    }
    zones
}

/// Where a timed motion collides (see [`timed_collisions`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TimedCollision {
    /// When the stretch of collision starts, as found: the time of a configuration in
    /// collision, or the middle of the shortest interval of the motion found to touch an
    /// obstacle (within the contact tolerance, or too near to be proven clear).
    pub t: f64,
    /// The configuration at that time.
    pub q: Vec<f64>,
    /// The obstacle (or link pair) hit there, when the configuration itself collides
    /// (`None`: the motion touches an obstacle near it).
    pub with: Option<String>,
}

impl TimedCollision {
    /// The error of a motion that collides (no answer, exit 1), naming the time, the
    /// configuration and the obstacle.
    pub fn error(&self) -> CliError {
        self.error_because(
            "its parabolic blends leave the path's straight segments there; use a smaller --blend",
        )
    }

    /// The error of a motion that collides on the path itself (no blend would help): the
    /// planning's own checks missed it, as a sampled arm check can.
    pub fn on_path_error(&self) -> CliError {
        self.error_because(
            "it is on the path itself there, which the planning's checks let through (a sampled arm check can miss a thin obstacle between its samples; --edge-check certified proves motions free)",
        )
    }

    /// The error of a motion that collides on the path's own straight segments, which the
    /// path's check let through (`prm traj path --check`: a sampled arm edge check at the
    /// resolution can miss a thin obstacle; the motion's check does not).
    pub fn segment_error(&self) -> CliError {
        self.error_because(
            "it is on the path's own segments there, which the check at the resolution let through (a sampled arm check can miss a thin obstacle between its samples)",
        )
    }

    fn error_because(&self, why: &str) -> CliError {
        let t = crate::commands::timing::seconds(self.t);
        CliError::no_answer(match &self.with {
            Some(c) => format!(
                "the timed motion collides with {c} at t = {t} s, configuration {}: {why}",
                config_text(&self.q)
            ),
            // (no configuration there collides: the motion passes within the contact
            // tolerance of an obstacle, or cannot be proven clear of it)
            None => format!(
                "the timed motion touches an obstacle near t = {t} s, configuration {} (within the contact tolerance, or too near to be proven clear): {why}",
                config_text(&self.q)
            ),
        })
    }
}

/// The first collision of the timed motion `timed` (see [`timed_collisions`]), or `None`
/// when the motion is free.
pub fn first_timed_collision(
    loaded: &LoadedScene,
    timed: &prm_trajectory::TimedPath,
) -> Option<TimedCollision> {
    timed_collisions(loaded, timed, false).into_iter().next()
}

/// The collisions of the timed motion `timed`, which its parabolic blends make leave the
/// straight segments of its path (they cut the corners): the first of each stretch of the
/// motion in collision, in time order; only the first one unless `all`. The curve itself is
/// checked (see the `swept` module): a point robot's by capsules that contain it, an arm's by
/// its chords certified with the links grown by how far the curve leaves them, split until
/// free or until a configuration collides, and at the time of every waypoint, so that a
/// motion that stops at a corner is checked along the path's own segments there.
pub fn timed_collisions(
    loaded: &LoadedScene,
    timed: &prm_trajectory::TimedPath,
    all: bool,
) -> Vec<TimedCollision> {
    super::swept::timed_collisions(loaded.checkers.checker(), timed, all)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::job::load_scene;

    fn scene(text: &str) -> (tempfile::TempDir, LoadedScene) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.toml");
        std::fs::write(&p, text).unwrap();
        let loaded = load_scene(&p, None).unwrap();
        (dir, loaded)
    }

    const POINT: &str = r#"
[robot]
kind = "point"
bounds = [[0.0, 10.0], [0.0, 10.0]]
[[obstacles]]
shape = "box"
name = "wall"
min = [4.0, 0.0]
max = [6.0, 5.0]
[planner]
resolution = 0.01
"#;

    #[test]
    fn zones_merge_and_cover_the_near_part() {
        let (_d, l) = scene(POINT);
        // along y = 6: clearance 1 above the wall for x in [4, 6], more elsewhere
        let path = vec![vec![0.0, 6.0], vec![10.0, 6.0]];
        let z = clearance_zones(l.checkers.checker(), &path, 0.01, 1.5);
        assert_eq!(z.len(), 1, "{z:?}");
        // clearance < 1.5 where the distance to the corner (4, 5) or (6, 5) is < 1.5:
        // x > 4 - sqrt(1.5² - 1) = 2.882
        let edge = 4.0 - (1.5f64 * 1.5 - 1.0).sqrt();
        assert!(z[0].0 <= edge && z[0].0 > edge - 0.011, "{z:?}");
        assert!(
            z[0].1 >= 10.0 - edge && z[0].1 < 10.0 - edge + 0.011,
            "{z:?}"
        );
        assert!(clearance_zones(l.checkers.checker(), &path, 0.01, 0.5).is_empty());
        // repeated waypoints add nothing
        let rep = vec![vec![0.0, 6.0], vec![0.0, 6.0], vec![10.0, 6.0]];
        assert_eq!(clearance_zones(l.checkers.checker(), &rep, 0.01, 1.5), z);
    }

    #[test]
    fn check_names_segment_and_config() {
        let (_d, l) = scene(POINT);
        let rows = vec![
            (2, vec![1.0, 1.0]),
            (3, vec![3.0, 1.0]),
            (4, vec![8.0, 1.0]),
        ];
        let labels = labels("waypoint", &rows);
        let configs: Vec<Vec<f64>> = rows.iter().map(|r| r.1.clone()).collect();
        let e = check_path(&l, &configs, &labels).unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_NO_ANSWER);
        assert_eq!(
            e.message,
            "segment 2 (waypoint 2 to waypoint 3) collides with obstacle 1 'wall' (box)"
        );
        // the segment into the wall is reported before its end, the start by itself
        let e = check_path(&l, &[vec![5.0, 1.0], vec![1.0, 1.0]], &labels).unwrap_err();
        assert!(
            e.message.starts_with(
                "waypoint 1 (line 2) collides with obstacle 1 'wall' (box) at configuration (5, 1)"
            ),
            "{}",
            e.message
        );
        let e = check_path(&l, &[vec![11.0, 1.0]], &labels).unwrap_err();
        assert!(
            e.message
                .contains("outside the scene's bounds: coordinate 1 is 11, not in [0, 10]"),
            "{}",
            e.message
        );
        assert!(check_path(&l, &configs[..2], &labels).is_ok());
    }
}
