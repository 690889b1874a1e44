//! The exact collision check of a point robot's timed motion: the curve itself, not chords
//! between samples of it.
//!
//! Between two consecutive break times of its joints' laws (and its waypoint times) every
//! joint follows one polynomial piece. For the pieces of a timed path (at most quadratic:
//! cruise, acceleration and parabolic blends) the curve over a time interval `[ta, tb]` is
//! `f(t) = L(t) + s(t) w`, where `L` runs along the chord from `pa = f(ta)` to `pb = f(tb)`,
//! `s(t) = 4 u (1 - u)` for `u = (t - ta) / (tb - ta)`, and `w = f(tm) - (pa + pb) / 2` at
//! the middle `tm`. So the curve lies in a capsule: the chord's line (over the exact range of
//! the curve's projection on it), moved by half of `w`'s part across the chord, grown by that
//! half. For pieces of higher degree the capsule is the chord grown by `A (tb - ta)² / 8`,
//! where `A` bounds the curve's second derivative (the error bound of linear interpolation).
//!
//! - A point robot's disc or ball, grown by that margin and swept along the axis
//!   ([`SceneChecker::grown_motion_free`], exact), either is free, and then so is the
//!   motion, or the interval is split at its middle.
//! - An arm's chord is certified with every link kept farther from the obstacles (and the
//!   other links) by how far each joint's deviation from the chord (`|w_j|`, or the bound)
//!   can move it ([`SceneChecker::near_motion_free`]), or the interval is split.
//!
//! Splitting goes on until the middle's configuration collides (a collision) or the margin
//! is within the contact tolerance; then the chords through the middle decide: exactly for
//! a point robot, certified for an arm (whatever the arm's edge check: a sampled edge check
//! can miss a thin obstacle). A straight stretch of the motion has no margin: one test. So
//! a collision is never missed, however coarse the scene's resolution, and a blend that
//! clears an obstacle is not said to hit it because a chord cuts the corner.

use prm_scene::SceneChecker;
use prm_trajectory::{Piecewise, TimedPath};

use super::scene_path::TimedCollision;

/// The margin, relative to `1 +` the largest coordinate involved, below which an interval is
/// not split further but decided by its two chords through the middle: the contact
/// tolerance of the scene crate's dense checker (1e-9).
const CONTACT: f64 = prm_scene::dense::CONTACT_TOLERANCE;

/// Rounding allowance added to every margin, relative to `1 +` the largest coordinate: the
/// curve's samples are polynomial evaluations, a few units in the last place off.
const ROUNDING: f64 = 1e-14;

/// The part of an interval a piece must cover to count as one of its pieces (see [`bend`]):
/// a piece reaching less far into it moves the curve there by at most the change of `|q''|`
/// times `(SLIVER (tb - ta))²`, 10⁻²⁴ of the interval's squared duration (far below the
/// contact tolerance for any motion of a length of time and acceleration a robot has). The
/// ends of consecutive pieces meet to rounding, and are not counted as overlaps.
const SLIVER: f64 = 1e-12;

/// Most splits of one interval (its smallest part is 2⁻⁴⁰ of it); deeper, its chords decide.
const MAX_DEPTH: u32 = 40;

/// How the curve may leave its chord within one interval between breaks.
#[derive(Debug, Clone, Copy)]
enum Bend {
    /// Every joint on one piece of degree at most 2: the exact capsule above.
    Quadratic,
    /// Otherwise: the chord grown by `acc (tb - ta)² / 8`, `acc` bounding `|f''|`.
    Bounded { acc: f64 },
}

/// The robot's test of a chord grown by the curve's deviation from it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum ChordTest {
    /// A point robot's exact capsule: [`SceneChecker::grown_motion_free`].
    Capsule,
    /// An arm's certificate: [`SceneChecker::near_motion_free`].
    Certified,
}

/// The collisions of `timed`: the first configuration found colliding in each stretch of
/// the motion that collides, in time order (only the first unless `all`). A robot kind with
/// neither an exact nor a certified motion test (one the scene crate may add) is never
/// proven free: its whole motion is one stretch of collision.
pub(super) fn timed_collisions(
    checker: &SceneChecker,
    timed: &TimedPath,
    all: bool,
) -> Vec<TimedCollision> {
    let (start, end) = (timed.start_time(), timed.end_time());
    let first = timed.sample(start).position;
    let test = match checker.robot() {
        prm_scene::Robot::Point(_) => ChordTest::Capsule,
        _ => ChordTest::Certified,
    };
    let mut walk = Walk {
        checker,
        test,
        zero: vec![0.0; first.len()],
        timed,
        all,
        colliding: false,
        found: Vec::new(),
        done: false,
    };
    if checker.first_collision(&first).is_some() {
        walk.leaf(start, &first, true);
    }
    let joints = timed.trajectory().joints();
    let mut cuts: Vec<f64> = joints
        .iter()
        .flat_map(Piecewise::breaks)
        .chain(timed.waypoint_times().iter().copied())
        .filter(|&t| t > start && t < end)
        .collect();
    cuts.push(end);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut next = vec![0usize; joints.len()];
    let (mut ta, mut pa) = (start, first);
    for tb in cuts {
        if walk.done {
            break;
        }
        let bend = bend(joints, &mut next, ta, tb);
        let pb = timed.sample(tb).position;
        walk.interval((ta, &pa), (tb, &pb), bend, 0);
        (ta, pa) = (tb, pb);
    }
    walk.found
}

/// How the joints' laws bend within `[ta, tb]`. `next[j]` is the first piece of joint `j`
/// that may still overlap the intervals to come (they are visited in time order). A piece
/// counts as overlapping when it covers more than [`SLIVER`] of the interval.
fn bend(joints: &[Piecewise], next: &mut [usize], ta: f64, tb: f64) -> Bend {
    let sliver = SLIVER * (tb - ta);
    let (mut single, mut quadratic, mut acc2) = (true, true, 0.0f64);
    for (law, first) in joints.iter().zip(next.iter_mut()) {
        let pieces = law.pieces();
        let end = |p: &prm_trajectory::Piece| law.absolute_start(p) + p.duration;
        while *first + 1 < pieces.len() && end(&pieces[*first]) <= ta {
            *first += 1;
        }
        let (mut overlapping, mut acc) = (0, 0.0f64);
        for p in &pieces[*first..] {
            let s = law.absolute_start(p);
            if s >= tb - sliver {
                break;
            }
            if p.duration == 0.0 || end(p) <= ta + sliver {
                continue;
            }
            overlapping += 1;
            // |q''(τ)| <= Σ k (k - 1) |c_k| d^(k - 2) for τ in [0, d]
            let mut bound = 0.0;
            for (k, c) in p.coefficients.iter().enumerate().skip(2) {
                quadratic &= k == 2 || *c == 0.0;
                bound += (k * (k - 1)) as f64 * c.abs() * p.duration.powi(k as i32 - 2);
            }
            acc = acc.max(bound);
        }
        single &= overlapping <= 1;
        acc2 += acc * acc;
    }
    if single && quadratic {
        Bend::Quadratic
    } else {
        Bend::Bounded { acc: acc2.sqrt() }
    }
}

/// The walk over the motion's intervals, leaf by leaf in time order.
struct Walk<'a> {
    checker: &'a SceneChecker,
    test: ChordTest,
    /// No deviation from the chord, for each joint (the certified chords' test).
    zero: Vec<f64>,
    timed: &'a TimedPath,
    all: bool,
    /// Whether the last leaf collided (a stretch of collisions is reported once).
    colliding: bool,
    found: Vec<TimedCollision>,
    /// Set once the first collision is found, unless `all`.
    done: bool,
}

impl Walk<'_> {
    /// A decided part of the motion, represented by the configuration `q` at time `t`.
    fn leaf(&mut self, t: f64, q: &[f64], colliding: bool) {
        if colliding && !self.colliding {
            let with = self.checker.first_collision(q).map(|c| c.to_string());
            self.found.push(TimedCollision {
                t,
                q: q.to_vec(),
                with,
            });
            self.done = !self.all;
        }
        self.colliding = colliding;
    }

    /// Decides the motion over `[ta, tb]` (from `pa` to `pb`), splitting it as needed.
    fn interval(
        &mut self,
        (ta, pa): (f64, &[f64]),
        (tb, pb): (f64, &[f64]),
        bend: Bend,
        depth: u32,
    ) {
        if self.done {
            return;
        }
        let tm = 0.5 * (ta + tb);
        let pm = self.timed.sample(tm).position;
        let scale = 1.0
            + pa.iter()
                .chain(pb)
                .chain(&pm)
                .fold(0.0f64, |m, v| m.max(v.abs()));
        let rounding = ROUNDING * scale;
        let (free, margin) = match self.test {
            ChordTest::Capsule => {
                let (axis_a, axis_b, margin) = match bend {
                    Bend::Quadratic => quadratic_capsule(pa, &pm, pb),
                    Bend::Bounded { acc } => (pa.to_vec(), pb.to_vec(), bounded(acc, ta, tb)),
                };
                let free = self
                    .checker
                    .grown_motion_free(&axis_a, &axis_b, margin + rounding);
                (free, margin)
            }
            ChordTest::Certified => {
                // each joint's deviation from the chord: |w_j| (the curve is the chord
                // plus s(t) w, s in [0, 1]) or the interpolation bound
                let deviation: Vec<f64> = match bend {
                    Bend::Quadratic => pm
                        .iter()
                        .zip(pa.iter().zip(pb))
                        .map(|(m, (a, b))| (m - 0.5 * (a + b)).abs())
                        .collect(),
                    Bend::Bounded { acc } => vec![bounded(acc, ta, tb); pa.len()],
                };
                let margin = deviation.iter().fold(0.0f64, |m, d| m.max(*d));
                let grown: Vec<f64> = deviation.iter().map(|d| d + rounding).collect();
                (self.checker.near_motion_free(pa, pb, &grown), margin)
            }
        };
        match free {
            Some(true) => {
                self.leaf(tb, pb, false);
                return;
            }
            // (no test for this robot: never proven free)
            None => {
                self.leaf(tm, &pm, true);
                return;
            }
            Some(false) => {}
        }
        if self.checker.first_collision(&pm).is_some() {
            self.leaf(tm, &pm, true);
            return;
        }
        if margin <= CONTACT * scale || depth >= MAX_DEPTH || tm <= ta || tm >= tb {
            // the curve is its chords here, to the contact tolerance
            if self.chord_free(pa, &pm) && self.chord_free(&pm, pb) {
                self.leaf(tb, pb, false);
            } else {
                let (t, q) = self.locate((ta, pa), tb);
                self.leaf(t, &q, true);
            }
            return;
        }
        self.interval((ta, pa), (tm, &pm), bend, depth + 1);
        self.interval((tm, &pm), (tb, pb), bend, depth + 1);
    }
}

/// How far a curve with `|f''| <= acc` leaves its chord over `[ta, tb]`: `acc (tb - ta)² / 8`.
fn bounded(acc: f64, ta: f64, tb: f64) -> f64 {
    acc * (tb - ta).powi(2) / 8.0
}

impl Walk<'_> {
    /// Whether the straight motion from `a` to `b` is free: exactly for a point robot,
    /// certified for an arm whatever its edge check (a sampled one can miss a thin obstacle
    /// on the way).
    fn chord_free(&self, a: &[f64], b: &[f64]) -> bool {
        match self.test {
            ChordTest::Capsule => self.checker.grown_motion_free(a, b, 0.0) == Some(true),
            ChordTest::Certified => self.checker.near_motion_free(a, b, &self.zero) == Some(true),
        }
    }

    /// Where in `[ta, tb]`, whose motion is its chords and collides, the collision starts
    /// (from `pa` at `ta`): the first half whose chord collides, halved again (at most
    /// [`MAX_DEPTH`] times), until a configuration collides or the part is as short as time
    /// allows; the time and the configuration there (one that collides, or the last free one
    /// before the contact).
    fn locate(&self, (ta, pa): (f64, &[f64]), tb: f64) -> (f64, Vec<f64>) {
        let (mut a, mut qa, mut b) = (ta, pa.to_vec(), tb);
        if self.checker.first_collision(pa).is_some() {
            return (ta, qa);
        }
        for _ in 0..MAX_DEPTH {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            let qm = self.timed.sample(m).position;
            if self.checker.first_collision(&qm).is_some() {
                return (m, qm);
            }
            if self.chord_free(&qa, &qm) {
                (a, qa) = (m, qm);
            } else {
                b = m;
            }
        }
        (a, qa)
    }
}

/// The capsule axis and radius that contain a quadratic curve through `pa`, `pm` (its
/// middle in time) and `pb` (see the module docs).
fn quadratic_capsule(pa: &[f64], pm: &[f64], pb: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
    let d: Vec<f64> = pb.iter().zip(pa).map(|(b, a)| b - a).collect();
    let w: Vec<f64> = pm
        .iter()
        .zip(pa.iter().zip(pb))
        .map(|(m, (a, b))| m - 0.5 * (a + b))
        .collect();
    let len = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    if len == 0.0 || !len.is_finite() {
        // no chord: the curve goes from pa towards pa + w and back, on that segment
        let tip: Vec<f64> = pa.iter().zip(&w).map(|(a, x)| a + x).collect();
        return (pa.to_vec(), tip, 0.0);
    }
    let unit: Vec<f64> = d.iter().map(|x| x / len).collect();
    let along: f64 = w.iter().zip(&unit).map(|(x, u)| x * u).sum();
    let across: Vec<f64> = w.iter().zip(&unit).map(|(x, u)| x - along * u).collect();
    // the projection on the chord, g(u) = u len + 4 along u (1 - u) for u in [0, 1]
    let (mut lo, mut hi) = (0.0f64, len);
    if along != 0.0 {
        let u = 0.5 * (1.0 + len / (4.0 * along));
        if u > 0.0 && u < 1.0 {
            let g = u * len + 4.0 * along * u * (1.0 - u);
            lo = lo.min(g);
            hi = hi.max(g);
        }
    }
    let point = |g: f64| -> Vec<f64> {
        pa.iter()
            .zip(&unit)
            .zip(&across)
            .map(|((a, u), c)| a + g * u + 0.5 * c)
            .collect()
    };
    let half = 0.5 * across.iter().map(|x| x * x).sum::<f64>().sqrt();
    (point(lo), point(hi), half)
}

#[cfg(test)]
mod tests {
    use super::*;
    use prm_core::ValidityChecker;
    use prm_scene::dense::DenseMotionChecker;
    use prm_scene::{Obstacle, PointRobot, Robot, Shape};
    use prm_trajectory::{Limits, PathTiming, time_path};
    use proptest::prelude::*;

    fn disc(center: [f64; 2], radius: f64) -> Obstacle {
        Obstacle::new(Shape::Circle { center, radius })
    }

    /// A point robot of `radius` among `obstacles`, at a resolution of 2 (far coarser than
    /// the obstacles): the exact check does not use it.
    fn checker(obstacles: &[Obstacle], radius: f64) -> SceneChecker {
        let robot = Robot::Point(PointRobot::new(2, radius).unwrap());
        SceneChecker::new(robot, obstacles, 2.0).unwrap()
    }

    /// (0, 0) → (5, 0) → (5, 5) at unit limits, blended within 1: the blend's middle is at
    /// (4.875, 0.125), 0.177 from the corner.
    fn corner() -> TimedPath {
        let path = [[0.0, 0.0], [5.0, 0.0], [5.0, 5.0]];
        time_path(
            &path,
            &[Limits::new(1.0, 1.0)],
            PathTiming::Blended { tolerance: 1.0 },
        )
        .unwrap()
    }

    #[test]
    fn a_pebble_on_the_blend_is_found_at_any_resolution() {
        let timed = corner();
        let middle = timed.sample(timed.waypoint_times()[1]).position;
        assert!((middle[0] - 4.875).abs() < 1e-9 && (middle[1] - 0.125).abs() < 1e-9);
        let hits = timed_collisions(&checker(&[disc([4.875, 0.125], 0.005)], 0.0), &timed, true);
        assert_eq!(hits.len(), 1, "{hits:?}");
        assert_eq!(hits[0].with.as_deref(), Some("obstacle 1 (circle)"));
        let q = &hits[0].q;
        assert!(((q[0] - 4.875).powi(2) + (q[1] - 0.125).powi(2)).sqrt() <= 0.005);
        // the robot's own radius counts: 0.01 beside the curve, a robot of radius 0.011 hits
        let off = 0.01 / 2f64.sqrt();
        let beside = disc([4.875 + off, 0.125 - off], 1e-6);
        let c = |r| timed_collisions(&checker(std::slice::from_ref(&beside), r), &timed, false);
        assert!(c(0.0099).is_empty());
        assert_eq!(c(0.0101).len(), 1);
    }

    #[test]
    fn a_pebble_inside_the_curve_is_not_hit_by_a_chord() {
        // between the blend and its chord (4, 0) → (5, 1), 0.035 from the curve: a chord
        // across the blend passes through it
        let timed = corner();
        let hits = timed_collisions(&checker(&[disc([4.85, 0.15], 0.01)], 0.0), &timed, true);
        assert!(hits.is_empty(), "{hits:?}");
        // 0.025 from the curve: a robot of radius 0.02 clears it, one of 0.04 hits it
        let c = |r| timed_collisions(&checker(&[disc([4.85, 0.15], 0.01)], r), &timed, true);
        assert!(c(0.02).is_empty());
        assert_eq!(c(0.04).len(), 1);
    }

    /// A 3-link arm (links of 1, radius 0.05, no self-collision) among `obstacles`, at a
    /// resolution of 2.
    fn arm(obstacles: &[Obstacle]) -> SceneChecker {
        let arm = prm_scene::PlanarArm::new(
            [0.0, 0.0],
            vec![1.0; 3],
            0.05,
            prm_scene::SelfCollision::Ignore,
        )
        .unwrap();
        SceneChecker::new(Robot::PlanarArm(arm), obstacles, 2.0).unwrap()
    }

    /// The tip of the 3-link arm at `q` (relative joint angles).
    fn tip(q: &[f64]) -> [f64; 2] {
        let (mut angle, mut p) = (0.0, [0.0, 0.0]);
        for a in q {
            angle += a;
            p = [p[0] + angle.cos(), p[1] + angle.sin()];
        }
        p
    }

    /// The piece of the first joint's law around time `t` (a blend at a waypoint's time).
    fn blend_of(timed: &TimedPath, t: f64) -> (f64, f64) {
        let law = &timed.trajectory().joints()[0];
        let piece = law
            .pieces()
            .iter()
            .filter(|p| p.duration > 0.0)
            .find(|p| law.absolute_start(p) <= t && t <= law.absolute_start(p) + p.duration)
            .unwrap();
        let start = law.absolute_start(piece);
        (start, start + piece.duration)
    }

    #[test]
    fn an_arm_blend_is_certified_with_its_deviation() {
        // the arm stretched east swings its first joint to 1 and back to 0 while the others
        // go to 0.5: the blend at the middle waypoint cuts the corner in joint space
        let path = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.5, 0.5]];
        let timed = time_path(
            &path,
            &[Limits::new(1.0, 1.0)],
            PathTiming::Blended { tolerance: 0.5 },
        )
        .unwrap();
        let middle = timed.sample(timed.waypoint_times()[1]).position;
        // a pebble at the tip in the blend's middle is hit
        let at_middle = disc(tip(&middle), 0.01);
        let hits = timed_collisions(&arm(&[at_middle]), &timed, true);
        assert_eq!(hits.len(), 1, "{hits:?}");
        assert_eq!(hits[0].with.as_deref(), Some("obstacle 1 (circle)"));
        // the pebble is hit in the blend, where the motion leaves the chord of the blend
        // (the blend from ta to tb: one piece of each joint's law), and only there
        let t = timed.waypoint_times()[1];
        let law = &timed.trajectory().joints()[0];
        let piece = law
            .pieces()
            .iter()
            .find(|p| law.absolute_start(p) <= t && t < law.absolute_start(p) + p.duration)
            .unwrap();
        let (ta, tb) = (
            law.absolute_start(piece),
            law.absolute_start(piece) + piece.duration,
        );
        assert!(ta < hits[0].t && hits[0].t < tb, "{ta} {tb} {hits:?}");
        // a pebble just outside the swept arm: the blend's middle tip moved outwards by
        // 0.05 (the link radius) and 0.02 more, radius 0.01, is cleared
        let outwards = tip(&middle);
        let r = outwards[0].hypot(outwards[1]);
        let out = disc(
            [outwards[0] * (r + 0.08) / r, outwards[1] * (r + 0.08) / r],
            0.01,
        );
        let free = timed_collisions(&arm(&[out]), &timed, true);
        assert!(free.is_empty(), "{free:?}");
    }

    #[test]
    fn every_stretch_is_reported_once_in_time_order() {
        // pebbles on the two blends of a zigzag, and one on a straight segment
        let path = [[0.0, 0.0], [5.0, 0.0], [5.0, 5.0], [10.0, 5.0]];
        let timed = time_path(
            &path,
            &[Limits::new(1.0, 1.0)],
            PathTiming::Blended { tolerance: 1.0 },
        )
        .unwrap();
        let at = |i: usize| timed.sample(timed.waypoint_times()[i]).position;
        let (b1, b2) = (at(1), at(2));
        let obstacles = [
            disc([b2[0], b2[1]], 0.01),
            disc([b1[0], b1[1]], 0.01),
            disc([5.0, 2.5], 0.01),
        ];
        let hits = timed_collisions(&checker(&obstacles, 0.0), &timed, true);
        let names: Vec<_> = hits.iter().map(|h| h.with.clone().unwrap()).collect();
        assert_eq!(
            names,
            [
                "obstacle 2 (circle)",
                "obstacle 3 (circle)",
                "obstacle 1 (circle)"
            ]
        );
        assert!(hits.windows(2).all(|w| w[0].t < w[1].t));
        let first = timed_collisions(&checker(&obstacles, 0.0), &timed, false);
        assert_eq!(first, hits[..1]);
    }

    #[test]
    fn pieces_above_degree_two_are_bounded() {
        // the corner's laws: quadratic pieces, one per interval between the cuts
        let timed = corner();
        let joints = timed.trajectory().joints();
        let mut next = vec![0; joints.len()];
        let t = timed.waypoint_times()[1];
        assert!(matches!(
            bend(joints, &mut next, t - 0.01, t + 0.01),
            Bend::Quadratic
        ));
        // across a break: two pieces, bounded by the larger acceleration (1 on each joint)
        let mut next = vec![0; joints.len()];
        let Bend::Bounded { acc } = bend(joints, &mut next, 0.5, t) else {
            panic!("one piece across a break");
        };
        assert!((acc - 2f64.sqrt()).abs() < 1e-12, "{acc}");
        // a cubic from rest to rest, 0 → 1 in 2 s: q = 0.75 t² - 0.25 t³, so |q''| =
        // |1.5 - 1.5 t| <= 1.5, bounded by 2 |a2| + 6 |a3| d = 1.5 + 3
        let cubic = prm_trajectory::Cubic::rest_to_rest(0.0, 1.0, 0.0, 2.0).unwrap();
        let law = [Piecewise::from(cubic)];
        let Bend::Bounded { acc } = bend(&law, &mut [0], 0.0, 2.0) else {
            panic!("a cubic is not quadratic");
        };
        assert!((acc - 4.5).abs() < 1e-12, "{acc}");
    }

    #[test]
    fn the_bounded_capsule_decides_as_the_exact_one() {
        // the corner's blend walked with the interpolation bound (|f''| <= sqrt(2))
        let timed = corner();
        let t = timed.waypoint_times()[1];
        let walk = |obstacle: Obstacle| {
            let checker = checker(&[obstacle], 0.0);
            let mut walk = Walk {
                checker: &checker,
                test: ChordTest::Capsule,
                zero: vec![0.0; 2],
                timed: &timed,
                all: true,
                colliding: false,
                found: Vec::new(),
                done: false,
            };
            let (pa, pb) = (
                timed.sample(t - 1.0).position,
                timed.sample(t + 1.0).position,
            );
            let bend = Bend::Bounded { acc: 2f64.sqrt() };
            walk.interval((t - 1.0, &pa), (t + 1.0, &pb), bend, 0);
            walk.found
        };
        assert_eq!(walk(disc([4.875, 0.125], 0.005)).len(), 1);
        assert!(walk(disc([4.85, 0.15], 0.01)).is_empty());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// An arm's certified walk against the dense oracle: a collision the oracle sees
        /// is never missed, and a motion said to collide comes within the oracle's step of
        /// an obstacle (by the arm's clearance at the samples).
        #[test]
        fn an_arm_agrees_with_a_dense_oracle(
            moves in prop::collection::vec(prop::array::uniform3(-1.5f64..1.5), 1..4),
            // pebbles beyond the tip in a blend: which waypoint's, where in it (a fraction
            // of its time), a gap between the pebble and the tip's link (negative:
            // overlapping), a radius; placed on the side away from the blend's chord
            discs in prop::collection::vec((0usize..8, 0.05f64..0.95, -0.003f64..0.02, 0.005f64..0.2), 1..3),
            blend in 0.05f64..1.0,
        ) {
            let mut path = vec![[0.3, -0.4, 0.5]];
            for m in moves {
                let last = *path.last().unwrap();
                path.push([last[0] + m[0], last[1] + m[1], last[2] + m[2]]);
            }
            let timed = time_path(&path, &[Limits::new(1.0, 2.0)], PathTiming::Blended { tolerance: blend }).unwrap();
            let obstacles: Vec<Obstacle> = discs
                .iter()
                .map(|&(k, u, gap, r)| {
                    let times = timed.waypoint_times();
                    let (ta, tb) = blend_of(&timed, times[k % times.len()]);
                    let q = timed.sample(ta + u * (tb - ta)).position;
                    let (pa, pb) = (timed.sample(ta).position, timed.sample(tb).position);
                    let chord: Vec<f64> = pa.iter().zip(&pb).map(|(a, b)| a + u * (b - a)).collect();
                    let (p, c) = (tip(&q), tip(&chord));
                    let (mut dx, mut dy) = (p[0] - c[0], p[1] - c[1]);
                    if dx.hypot(dy) < 1e-9 {
                        (dx, dy) = (p[0], p[1]);
                    }
                    let (len, d) = (dx.hypot(dy), r + 0.05 + gap);
                    disc([p[0] + d * dx / len, p[1] + d * dy / len], r)
                })
                .collect();
            let checker = arm(&obstacles);
            let found = timed_collisions(&checker, &timed, false);
            let robot = checker.robot().clone();
            let oracle = DenseMotionChecker::from_parts(robot, &obstacles, 1.0).unwrap();
            let n = 10_000;
            let (mut dense_hit, mut closest) = (false, f64::INFINITY);
            for i in 0..=n {
                let q = timed.sample(timed.start_time() + timed.duration() * i as f64 / n as f64).position;
                dense_hit |= !oracle.is_valid(&q);
                closest = closest.min(checker.clearance(&q).unwrap());
            }
            if dense_hit {
                prop_assert!(!found.is_empty(), "the oracle sees a collision the walk missed");
            }
            if !found.is_empty() {
                // (a point of the arm moves at most 3 + 2 + 1 times the largest joint speed, 1)
                let step = 6.0 * timed.duration() / n as f64;
                prop_assert!(closest <= step + 1e-6, "said to collide, but {closest} clear");
            }
        }

        /// Against a dense oracle (the scene crate's naive checker, every 10⁻⁴ of the
        /// motion's duration): a motion the oracle sees collide is never said free, and one
        /// said to collide comes within the oracle's step of an obstacle.
        #[test]
        fn agrees_with_a_dense_oracle(
            turns in prop::collection::vec((0.5f64..4.0, -2.5f64..2.5), 1..5),
            // discs placed beside the motion, across its direction at a time (near a
            // waypoint's blend: which one, and how long before or after its middle), on
            // one side, with a gap between the disc and the robot there (negative:
            // overlapping), and a radius
            discs in prop::collection::vec((0usize..8, -0.6f64..0.6, any::<bool>(), -0.002f64..0.01, 0.001f64..0.3), 1..4),
            blend in 0.05f64..1.5,
            radius in 0.0f64..0.1,
        ) {
            let mut path = vec![[0.0, 0.0]];
            let mut heading = 0.0f64;
            for (len, turn) in turns {
                heading += turn;
                let [x, y] = *path.last().unwrap();
                path.push([x + len * heading.cos(), y + len * heading.sin()]);
            }
            let timed = time_path(&path, &[Limits::new(1.0, 2.0)], PathTiming::Blended { tolerance: blend }).unwrap();
            let obstacles: Vec<Obstacle> = discs
                .iter()
                .map(|&(k, dt, left, gap, r)| {
                    let times = timed.waypoint_times();
                    let state = timed.sample(times[k % times.len()] + dt);
                    let (q, v) = (state.position, state.velocity);
                    let speed = v[0].hypot(v[1]).max(1e-300);
                    let side = if left { 1.0 } else { -1.0 };
                    let across = [-side * v[1] / speed, side * v[0] / speed];
                    let d = r + radius + gap;
                    disc([q[0] + d * across[0], q[1] + d * across[1]], r)
                })
                .collect();
            let exact = timed_collisions(&checker(&obstacles, radius), &timed, false);
            let robot = Robot::Point(PointRobot::new(2, radius).unwrap());
            let oracle = DenseMotionChecker::from_parts(robot, &obstacles, 1.0).unwrap();
            let n = 10_000;
            let step = 2f64.sqrt() * timed.duration() / n as f64;
            let mut closest = f64::INFINITY;
            let mut dense_hit = false;
            for i in 0..=n {
                let t = timed.start_time() + timed.duration() * i as f64 / n as f64;
                let q = timed.sample(t).position;
                dense_hit |= !oracle.is_valid(&q);
                let clearance = obstacles.iter().map(|o| match &o.shape {
                    Shape::Circle { center, radius: r } =>
                        ((q[0] - center[0]).powi(2) + (q[1] - center[1]).powi(2)).sqrt() - r - radius,
                    _ => unreachable!(),
                }).fold(f64::INFINITY, f64::min);
                closest = closest.min(clearance);
            }
            if dense_hit {
                prop_assert!(!exact.is_empty(), "the oracle sees a collision the exact check missed");
            }
            if !exact.is_empty() {
                // (the speed is at most sqrt(2): samples are at most `step` apart)
                prop_assert!(closest <= step + 1e-9, "said to collide, but {closest} clear");
            }
        }
    }

    #[test]
    fn the_capsule_contains_the_curve() {
        // f(t) = p0 + v t + a t² / 2 on [0, 1], for a few accelerations and velocities
        let cases: [([f64; 2], [f64; 2]); 5] = [
            ([1.0, 0.0], [0.0, 3.0]),
            ([1.0, 0.0], [-4.0, 0.0]), // along the chord, reversing
            ([0.0, 0.0], [2.0, 2.0]),  // from rest, straight
            ([2.0, -1.0], [-1.0, 5.0]),
            ([0.0, 1.0], [0.0, -2.0]), // back to the start: no chord
        ];
        for (v, a) in cases {
            let f = |t: f64| [v[0] * t + 0.5 * a[0] * t * t, v[1] * t + 0.5 * a[1] * t * t];
            let (axis_a, axis_b, r) = quadratic_capsule(&f(0.0), &f(0.5), &f(1.0));
            for i in 0..=1000 {
                let p = f(i as f64 / 1000.0);
                let dist = segment_distance(&p, &axis_a, &axis_b);
                assert!(dist <= r + 1e-12, "{v:?} {a:?} at {i}: {dist} > {r}");
            }
            // and it is tight across the chord: the curve reaches half the width from the axis
            let widest = (0..=1000)
                .map(|i| segment_distance(&f(i as f64 / 1000.0), &axis_a, &axis_b))
                .fold(0.0f64, f64::max);
            assert!(widest >= r - 1e-9, "{v:?} {a:?}: {widest} < {r}");
        }
    }

    fn segment_distance(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
        let ab: Vec<f64> = b.iter().zip(a).map(|(b, a)| b - a).collect();
        let ap: Vec<f64> = p.iter().zip(a).map(|(p, a)| p - a).collect();
        let l2: f64 = ab.iter().map(|x| x * x).sum();
        let t = if l2 > 0.0 {
            (ap.iter().zip(&ab).map(|(x, y)| x * y).sum::<f64>() / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        ap.iter()
            .zip(&ab)
            .map(|(x, y)| (x - t * y).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}
