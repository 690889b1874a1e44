//! The planar-arm fast path: [`ArmKernel`] answers configuration checks, per-link clearances
//! and certified edge checks for a [`PlanarArm`] among 2-D obstacles.
//!
//! # Configuration checks
//! Forward kinematics accumulates the absolute link angles and takes one `sin_cos` per link
//! into a stack buffer (no allocation). Every link is a capsule; discs and boxes are tested
//! analytically (point-segment distance, rounded-box slab test), polygons go to parry through
//! [`World2`]. Two bounds cut the work before any narrow-phase test:
//! - **reach**: every point of link `i` is within `l₀ + … + lᵢ` of the base in every
//!   configuration, so an obstacle farther than that (plus the link radius) from the base is
//!   never tested against link `i`. Obstacles are sorted by the first link that can reach
//!   them, so link `i` scans a prefix of the array and unreachable ones are never scanned.
//!   A link that can reach more than `LIST_MAX` (32) obstacles queries the world's broad
//!   phase instead, and its clearance only measures the reachable obstacles near the link:
//!   those within what could end its certification in one step (below that the value is
//!   the lists' one, bit for bit, so both give the same certificates);
//! - **link AABBs** for self-collision: a non-adjacent pair is only measured when the link
//!   boxes are within `2 r` of each other on both axes.
//!
//! The answer is the same as the general path (`capsule_hit` per link, then every
//! non-adjacent pair), which the unit tests keep as the oracle.
//!
//! # Certified edges
//! For relative joint angles, a point `p` of link `i` moves with speed
//! `|ṗ| ≤ Σ_{j≤i} |Δq_j| |p − p_j| ≤ Σ_{j≤i} |Δq_j| L_{j,i}` along the straight edge
//! `q(t) = a + t Δq`, `L_{j,i} = l_j + … + l_i` being the longest possible distance from joint
//! `j` to a point of link `i`. So over `[t, t + s]` no point of link `i` moves more than
//! `s B_i` with `B_i = Σ_{j≤i} |Δq_j| L_{j,i}`. If the link's segment is at distance `d` from
//! every obstacle at `q(t)`, the capsule (radius `r`) is free on the whole interval as long
//! as `s B_i < d − r`. For self-collision the distance between links `i < j` is invariant
//! under rigid motions, so it is measured in link `i`'s frame, where only joints `i+1 … j`
//! move link `j`: the pair stays apart while `s S_ij < d_ij − 2 r` with
//! `S_ij = Σ_{k=i+1..j} |Δq_k| L_{k,j}` (tighter than twice the absolute bound).
//!
//! Each body (a link against the obstacles, or a link pair) keeps its own certified frontier
//! from each end; the edge is certified once the two frontiers of every body meet. Each
//! evaluation is at the lowest frontier (or the highest, from the other end), and measures
//! the bodies whose frontier is within half their last step of it: a body far ahead would
//! gain little, and measuring every pair at every evaluation cost `n³` in the link count
//! (the evaluations grow with `n`, the pairs with `n²`). See [`ArmKernel::certify`] for the
//! exact guarantee and its tolerance.

use crate::geometry::{Aabb, capsule_hits_box2, point_box_dist2, point_segment_dist2};
use crate::geometry::{dist2, segment_segment_dist2_2d};
use crate::obstacle::{Obstacle, Shape};
use crate::planar::{World2, segment_box_distance2};
use crate::robot::{MAX_LINKS, PlanarArm, SelfCollision};

/// Smallest certified step, as a fraction of the edge: a body whose step falls below it is
/// "stuck" and the edge is rejected (conservatively, unless the configuration collides).
pub(crate) const MIN_STEP: f64 = 1e-6;

/// Absolute clearance margin per unit of scene scale, absorbing rounding in forward
/// kinematics and distances (both about 1e-15 relative).
const TOLERANCE: f64 = 1e-9;

/// Configuration-space length of edge per collision pre-probe.
const PRE_PROBE_LENGTH: f64 = 0.25;

/// Most collision pre-probes per edge (a full bisection level: midpoint, quarters, eighths).
const PRE_PROBES: usize = 7;

/// Bodies handled on the stack during certification (links plus pairs; 16 links give 121).
const STACK_BODIES: usize = 128;

/// Bodies of the smaller stack scratch (7 links with self-collision give 22).
const SMALL_BODIES: usize = 32;

/// A body ahead of the evaluation point by more than this fraction of its last step is not
/// evaluated there (see [`ArmKernel::certify`]).
const LAZY: f64 = 0.5;

/// Reachable obstacles a link scans in a list; a link reaching more queries the world's
/// broad phase (when it has one: from `GRID_THRESHOLD` obstacles), which measures only the
/// obstacles near the link. The world's threshold, for the same reason.
const LIST_MAX: usize = crate::broad::GRID_THRESHOLD;

#[derive(Clone, Copy, Debug)]
struct Disc {
    center: [f64; 2],
    radius: f64,
}

#[derive(Clone, Copy, Debug)]
struct Rect {
    min: [f64; 2],
    max: [f64; 2],
}

/// Why a certified check did not accept an edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Certificate {
    /// Every body's frontiers met: the whole edge is free.
    Free,
    /// A configuration on the edge (at `t`) collides: a genuine collision.
    Collides {
        /// The certified prefix from `a` (fraction of the edge).
        last_valid: f64,
    },
    /// The proof got stuck at a configuration that is free but closer than the tolerance
    /// (or the minimum step) allows: rejected without a collision found.
    Uncertified {
        /// The certified prefix from `a` (fraction of the edge).
        last_valid: f64,
    },
}

/// A planar arm among 2-D obstacles, compiled for fast checks.
#[derive(Clone, Debug)]
pub(crate) struct ArmKernel {
    base: [f64; 2],
    lengths: Vec<f64>,
    radius: f64,
    self_check: bool,
    /// Discs sorted by the first link that can reach them; link `i` scans `discs[..disc_end[i]]`.
    discs: Vec<Disc>,
    disc_end: Vec<usize>,
    rects: Vec<Rect>,
    rect_end: Vec<usize>,
    /// Obstacles (scene indices) answered by [`World2`] (polygons), sorted the same way.
    polygons: Vec<usize>,
    polygon_end: Vec<usize>,
    /// The first link that can reach each obstacle (by scene index; the link count when
    /// none can).
    first_link: Vec<u16>,
    /// Links from this one on (those that can reach more than [`LIST_MAX`] obstacles, in a
    /// scene with the world's broad phase) query the broad phase instead of their lists.
    grid_from: usize,
    /// The link pairs `(i, j)` tested against each other, `j >= i + 2` (empty without
    /// self-collision; see [`PlanarArm::checks_pair`]).
    pairs: Vec<(u16, u16)>,
    /// The first link `j` tested against link `i` (those after it are all tested).
    first_pair: Vec<usize>,
    tolerance: f64,
}

impl ArmKernel {
    /// Compiles `arm` among `obstacles` (2-D ones; others are skipped).
    pub fn new(arm: &PlanarArm, obstacles: &[Obstacle], world: &World2) -> Self {
        Self::with_list_max(arm, obstacles, world, LIST_MAX)
    }

    /// [`new`](Self::new) with links reaching more than `list_max` obstacles answered by
    /// the world's broad phase (the tests compare both ways).
    fn with_list_max(
        arm: &PlanarArm,
        obstacles: &[Obstacle],
        world: &World2,
        list_max: usize,
    ) -> Self {
        let n = arm.link_count();
        let r = arm.link_radius();
        let base = arm.base();
        let mut reach = Vec::with_capacity(n);
        let mut total = 0.0;
        for &l in arm.links() {
            total += l;
            reach.push(total);
        }
        let tolerance = TOLERANCE * coordinate_scale(&base, total, r, obstacles);
        // an obstacle at surface distance d from the base is reachable by link i when
        // d <= reach_i + r (with slack, so rounding never drops a reachable one)
        let first_link = |d: f64| {
            reach
                .iter()
                .position(|&ri| d <= ri + r + tolerance + 1e-9 * ri)
                .unwrap_or(n)
        };
        let mut discs: Vec<(usize, Disc)> = Vec::new();
        let mut rects: Vec<(usize, Rect)> = Vec::new();
        let mut polygons: Vec<(usize, usize)> = Vec::new();
        let mut firsts = vec![n as u16; obstacles.len()];
        for (index, o) in obstacles.iter().enumerate() {
            let first = match &o.shape {
                Shape::Circle { center, radius } => {
                    let d = dist2(&base, center).sqrt() - radius;
                    let first = first_link(d);
                    discs.push((
                        first,
                        Disc {
                            center: *center,
                            radius: *radius,
                        },
                    ));
                    first
                }
                Shape::Box { min, max } if min.len() == 2 && max.len() == 2 => {
                    let (min, max) = ([min[0], min[1]], [max[0], max[1]]);
                    let d = point_box_dist2(&base, &min, &max).sqrt();
                    let first = first_link(d);
                    rects.push((first, Rect { min, max }));
                    first
                }
                Shape::Polygon { points } if !points.is_empty() => {
                    // the polygon is within its vertices' box: no nearer than the box
                    let (lo, hi) = points.iter().fold(
                        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
                        |(lo, hi), p| {
                            (
                                [lo[0].min(p[0]), lo[1].min(p[1])],
                                [hi[0].max(p[0]), hi[1].max(p[1])],
                            )
                        },
                    );
                    let first = first_link(point_box_dist2(&base, &lo, &hi).sqrt());
                    polygons.push((first, index));
                    first
                }
                _ => continue,
            };
            firsts[index] = first as u16;
        }
        // sorted by first link (stably: scene order within a link), link i scans a prefix
        discs.sort_by_key(|d| d.0);
        rects.sort_by_key(|d| d.0);
        polygons.sort_by_key(|d| d.0);
        let end = |firsts: &[usize]| -> Vec<usize> {
            (0..n)
                .map(|i| firsts.partition_point(|&f| f <= i))
                .collect()
        };
        let disc_end = end(&discs.iter().map(|d| d.0).collect::<Vec<_>>());
        let rect_end = end(&rects.iter().map(|d| d.0).collect::<Vec<_>>());
        let polygon_end = end(&polygons.iter().map(|d| d.0).collect::<Vec<_>>());
        // the reachable counts grow with the link: the links using the grid are a suffix
        let grid_from = if world.has_grid() {
            (0..n)
                .find(|&i| disc_end[i] + rect_end[i] + polygon_end[i] > list_max)
                .unwrap_or(n)
        } else {
            n
        };
        let self_check = arm.self_collision() == SelfCollision::Check;
        // the pairs tested with link i are a suffix: the links between grow with j
        let first_pair: Vec<usize> = (0..n)
            .map(|i| (i + 2..n).find(|&j| arm.checks_pair(i, j)).unwrap_or(n))
            .collect();
        let mut pairs = Vec::new();
        if self_check {
            for (i, &first) in first_pair.iter().enumerate() {
                for j in first..n {
                    pairs.push((i as u16, j as u16));
                }
            }
        }
        Self {
            base,
            lengths: arm.links().to_vec(),
            radius: r,
            self_check,
            discs: discs.into_iter().map(|d| d.1).collect(),
            disc_end,
            rects: rects.into_iter().map(|d| d.1).collect(),
            rect_end,
            polygons: polygons.into_iter().map(|d| d.1).collect(),
            polygon_end,
            first_link: firsts,
            grid_from,
            pairs,
            first_pair,
            tolerance,
        }
    }

    /// Number of links.
    #[inline]
    fn links(&self) -> usize {
        self.lengths.len()
    }

    /// Joint positions at `q` into `out[..=n]` (the same arithmetic as
    /// [`PlanarArm::for_each_joint`], so both give bit-identical points).
    #[inline]
    fn joints(&self, q: &[f64], out: &mut [[f64; 2]]) {
        let mut p = self.base;
        let mut theta = 0.0;
        out[0] = p;
        for (i, (&l, &qi)) in self.lengths.iter().zip(q).enumerate() {
            theta += qi;
            let (s, c) = crate::trig::sin_cos(theta);
            p = [p[0] + l * c, p[1] + l * s];
            out[i + 1] = p;
        }
    }

    /// Whether link `i` (segment `[a, b]`) meets an obstacle.
    #[inline]
    fn link_hits(&self, world: &World2, i: usize, a: &[f64; 2], b: &[f64; 2]) -> bool {
        let r = self.radius;
        if i >= self.grid_from {
            return world.capsule_hit(a, b, r).is_some();
        }
        let point = a == b;
        for d in &self.discs[..self.disc_end[i]] {
            let rr = r + d.radius;
            if point_segment_dist2(&d.center, a, b) <= rr * rr {
                return true;
            }
        }
        let rects = &self.rects[..self.rect_end[i]];
        if !rects.is_empty() {
            let bb = Aabb::of_capsule(a, b, r);
            for rect in rects {
                let rb = Aabb {
                    min: rect.min,
                    max: rect.max,
                };
                if rb.overlaps(&bb)
                    && if point {
                        point_box_dist2(a, &rect.min, &rect.max) <= r * r
                    } else {
                        capsule_hits_box2(a, b, r, &rect.min, &rect.max)
                    }
                {
                    return true;
                }
            }
        }
        // (most arms meet no polygon: one test of the list, as before it was sorted)
        !self.polygons.is_empty()
            && self.polygons[..self.polygon_end[i]]
                .iter()
                .any(|&o| world.obstacle_hit(o, a, b, r))
    }

    /// Whether some non-adjacent pair of links meets (joints `j[..=n]`).
    #[inline]
    fn self_hits(&self, j: &[[f64; 2]]) -> bool {
        let n = self.links();
        let d = 2.0 * self.radius;
        let d2 = d * d;
        for i in 0..n {
            let (a, b) = (&j[i], &j[i + 1]);
            let (ax0, ax1) = (a[0].min(b[0]), a[0].max(b[0]));
            let (ay0, ay1) = (a[1].min(b[1]), a[1].max(b[1]));
            for k in self.first_pair[i]..n {
                let (c, e) = (&j[k], &j[k + 1]);
                // separated by more than 2r on an axis: the segments are farther than 2r
                if c[0].min(e[0]) - ax1 > d
                    || ax0 - c[0].max(e[0]) > d
                    || c[1].min(e[1]) - ay1 > d
                    || ay0 - c[1].max(e[1]) > d
                {
                    continue;
                }
                if segment_segment_dist2_2d(a, b, c, e) <= d2 {
                    return true;
                }
            }
        }
        false
    }

    /// Whether the arm at `q` collides (obstacles, then self-collision). `q` must have one
    /// finite angle per link.
    #[inline]
    pub fn collides(&self, world: &World2, q: &[f64]) -> bool {
        let mut joints = [[0.0; 2]; MAX_LINKS + 1];
        let n = self.links();
        let joints = &mut joints[..=n];
        self.joints(q, joints);
        // outer links sweep the most space, so test from the tip inwards
        for i in (0..n).rev() {
            if self.link_hits(world, i, &joints[i], &joints[i + 1]) {
                return true;
            }
        }
        self.self_check && self.self_hits(joints)
    }

    /// Distance from link `i`'s segment to the obstacles it can reach, minus the link
    /// radius (infinity when none can reach it); or any value of at least `enough` when
    /// that distance is at least `enough` (a link using the broad phase only measures the
    /// obstacles nearer than that).
    #[inline]
    fn link_clearance<const GRID: bool>(
        &self,
        world: &World2,
        i: usize,
        a: &[f64; 2],
        b: &[f64; 2],
        enough: f64,
    ) -> f64 {
        let r = self.radius;
        if GRID && i >= self.grid_from {
            // the obstacles the lists would hold (the same distances, so the same value
            // below `enough`), nearest first: within a sixteenth of `enough`, a quarter,
            // then all of it, each time up to `c` plus the tolerance (which covers the
            // rounding of the query box and of the distances), so that a value up to `c`
            // is the smallest distance of all
            let first = &self.first_link;
            let keep = |o: usize| first[o] as usize <= i;
            let full = enough + r;
            let mut c = full / 16.0;
            loop {
                let last = c >= full || c.is_nan();
                let c_now = if last { full } else { c };
                let v = world.distance_within(a, b, c_now + self.tolerance, keep);
                if v <= c_now || last {
                    return v - r;
                }
                c *= 4.0;
            }
        }
        let mut best = f64::INFINITY;
        for d in &self.discs[..self.disc_end[i]] {
            best = best.min(point_segment_dist2(&d.center, a, b).sqrt() - d.radius);
        }
        for rect in &self.rects[..self.rect_end[i]] {
            best = best.min(segment_box_distance2(a, b, &rect.min, &rect.max));
        }
        if !self.polygons.is_empty() {
            for &o in &self.polygons[..self.polygon_end[i]] {
                best = best.min(world.obstacle_distance(o, a, b));
            }
        }
        best - r
    }

    /// Clearance of the arm at `q` against every obstacle (the public
    /// [`clearance`](prm_core::ValidityChecker::clearance): all obstacles, not only the
    /// reachable ones, so the value is the true distance).
    pub fn clearance(&self, world: &World2, q: &[f64]) -> f64 {
        let mut joints = [[0.0; 2]; MAX_LINKS + 1];
        let n = self.links();
        self.joints(q, &mut joints[..=n]);
        (0..n)
            .map(|i| world.capsule_distance(&joints[i], &joints[i + 1], self.radius))
            .fold(f64::INFINITY, f64::min)
    }

    /// The motion bounds of every body for the edge direction `delta` into `bound`: links
    /// first (`B_i`), then pairs (`S_ij`) in [`pairs`](Self) order.
    pub fn bounds(&self, delta: &[f64], bound: &mut [f64]) {
        let n = self.links();
        // B_i = B_{i-1} + l_i * A_i, A_i = sum_{j<=i} |dq_j|
        let mut acc = 0.0;
        let mut b = 0.0;
        for i in 0..n {
            acc += delta[i].abs();
            b += self.lengths[i] * acc;
            bound[i] = b;
        }
        if self.self_check {
            let mut k = n;
            // pairs are ordered by i, then j: S_{i,j} = S_{i,j-1} + l_j * sum_{m=i+1..j} |dq_m|
            for i in 0..n {
                let mut acc = 0.0;
                let mut s = 0.0;
                for (j, (d, l)) in delta.iter().zip(&self.lengths).enumerate().skip(i + 1) {
                    acc += d.abs();
                    s += l * acc;
                    if j >= self.first_pair[i] {
                        bound[k] = s;
                        k += 1;
                    }
                }
            }
        }
    }

    /// Number of certification bodies: links plus non-adjacent pairs.
    #[inline]
    pub fn body_count(&self) -> usize {
        self.links() + self.pairs.len()
    }

    /// The clearance of body `k` at joints `j` (a link's: or any value of at least
    /// `enough` when it is at least that).
    #[inline]
    fn body_clearance<const GRID: bool>(
        &self,
        world: &World2,
        k: usize,
        j: &[[f64; 2]],
        enough: f64,
    ) -> f64 {
        let n = self.links();
        if k < n {
            self.link_clearance::<GRID>(world, k, &j[k], &j[k + 1], enough)
        } else {
            let (a, b) = self.pairs[k - n];
            let (a, b) = (a as usize, b as usize);
            segment_segment_dist2_2d(&j[a], &j[a + 1], &j[b], &j[b + 1]).sqrt() - 2.0 * self.radius
        }
    }

    /// Certifies the straight edge `a → b` (one finite angle per link each).
    ///
    /// `two_sided` advances from both ends alternately (for `check_motion`); otherwise only
    /// from `a` (for `check_motion_prefix`, so that `last_valid` is the certified prefix).
    /// Returns the certificate and the number of configurations evaluated (forward
    /// kinematics plus clearances).
    ///
    /// # What is proven
    /// [`Certificate::Free`] means: for every `t ∈ [0, 1]` and every link, the segment at
    /// `a + t (b − a)` is farther than `r + tol` from every obstacle, minus what the rounding
    /// of one forward-kinematics and distance evaluation can hide, and every non-adjacent
    /// pair is farther apart than `2 r + tol`; `tol` is 1e-9 times the magnitude of the
    /// coordinates involved (`|base|∞ + reach + r`, or a reachable obstacle's if larger;
    /// see `coordinate_scale`), far above that rounding. So no collision can hide between
    /// evaluations. A body whose clearance is below `tol`, or whose next step would be
    /// shorter than [`MIN_STEP`] of the edge, stops the proof: the edge is rejected, as
    /// [`Certificate::Collides`] when that configuration collides (exact test) and
    /// [`Certificate::Uncertified`] otherwise (a free edge passing within about `tol` or
    /// `MIN_STEP·B` of an obstacle; rejecting it is conservative, never wrong).
    pub fn certify(
        &self,
        world: &World2,
        a: &[f64],
        b: &[f64],
        two_sided: bool,
        probe: f64,
    ) -> (Certificate, u64, u64) {
        self.certify_near(world, a, b, None, two_sided, probe)
    }

    /// [`certify`](Self::certify) of every motion near the straight edge `a → b`: with
    /// `deviation`, one value per link, each body is proven farther from every obstacle
    /// (or pair partner) than it would need to be for the edge alone by its motion bound
    /// for that deviation (the `B_i` and `S_ij` of the module docs with `|Δq_j|` replaced
    /// by `deviation[j]`). So [`Certificate::Free`] also proves free every motion `q(t)`
    /// with `|q_j(t) - (a_j + t (b_j - a_j))| <= deviation[j]` for all `t` and joints
    /// `j` (a curve that leaves the edge by at most that much), and
    /// [`Certificate::Collides`] only says that a configuration of the edge collides.
    pub fn certify_near(
        &self,
        world: &World2,
        a: &[f64],
        b: &[f64],
        deviation: Option<&[f64]>,
        two_sided: bool,
        probe: f64,
    ) -> (Certificate, u64, u64) {
        let bodies = self.body_count();
        // scratch on the stack, no larger than needed (it is zeroed for every edge)
        if bodies <= SMALL_BODIES {
            self.certify_on_stack::<SMALL_BODIES>(world, (a, b, deviation), two_sided, probe)
        } else if bodies <= STACK_BODIES {
            self.certify_on_stack::<STACK_BODIES>(world, (a, b, deviation), two_sided, probe)
        } else {
            let mut bound = vec![0.0; bodies];
            let mut margin = vec![0.0; bodies];
            let mut fa = vec![0.0; bodies];
            let mut fb = vec![0.0; bodies];
            let mut da = vec![0.0; bodies];
            let mut db = vec![0.0; bodies];
            let mut active = vec![0u16; bodies];
            self.certify_in(
                world,
                (a, b, deviation),
                two_sided,
                probe,
                Scratch {
                    bound: &mut bound,
                    margin: &mut margin,
                    fa: &mut fa,
                    fb: &mut fb,
                    da: &mut da,
                    db: &mut db,
                    active: &mut active,
                },
            )
        }
    }

    /// [`certify_near`](Self::certify_near) with its scratch in arrays of `N >=
    /// body_count()`.
    fn certify_on_stack<const N: usize>(
        &self,
        world: &World2,
        edge: (&[f64], &[f64], Option<&[f64]>),
        two_sided: bool,
        probe: f64,
    ) -> (Certificate, u64, u64) {
        let bodies = self.body_count();
        let mut bound = [0.0; N];
        let mut margin = [0.0; N];
        let mut fa = [0.0; N];
        let mut fb = [0.0; N];
        let mut da = [0.0; N];
        let mut db = [0.0; N];
        let mut active = [0u16; N];
        self.certify_in(
            world,
            edge,
            two_sided,
            probe,
            Scratch {
                bound: &mut bound[..bodies],
                margin: &mut margin[..bodies],
                fa: &mut fa[..bodies],
                fb: &mut fb[..bodies],
                da: &mut da[..bodies],
                db: &mut db[..bodies],
                active: &mut active[..bodies],
            },
        )
    }

    fn certify_in(
        &self,
        world: &World2,
        (a, b, deviation): (&[f64], &[f64], Option<&[f64]>),
        two_sided: bool,
        probe: f64,
        s: Scratch<'_>,
    ) -> (Certificate, u64, u64) {
        if let Some(d) = deviation {
            // (a missing or NaN value is an unbounded deviation: nothing is certified)
            let mut dev = [f64::INFINITY; MAX_LINKS];
            for (o, x) in dev.iter_mut().zip(d) {
                *o = if x.is_nan() { f64::INFINITY } else { x.abs() };
            }
            self.bounds(&dev[..self.links()], s.margin);
            for m in s.margin.iter_mut().filter(|m| m.is_nan()) {
                *m = f64::INFINITY;
            }
        }
        match (self.grid_from < self.links(), deviation.is_some()) {
            (true, false) => self.certify_with::<true, false>(world, a, b, two_sided, probe, s),
            (false, false) => self.certify_with::<false, false>(world, a, b, two_sided, probe, s),
            (true, true) => self.certify_with::<true, true>(world, a, b, two_sided, probe, s),
            (false, true) => self.certify_with::<false, true>(world, a, b, two_sided, probe, s),
        }
    }

    /// With `GRID`, the links from `grid_from` on query the broad phase (without, there are
    /// none: the loop is the one of the lists alone). With `NEAR`, each body keeps its
    /// `margin` too (see [`certify_near`](Self::certify_near); without, the edge's own
    /// loop, untouched).
    #[inline(never)] // one instance per case, as before there were two (measured faster)
    fn certify_with<const GRID: bool, const NEAR: bool>(
        &self,
        world: &World2,
        a: &[f64],
        b: &[f64],
        two_sided: bool,
        probe: f64,
        s: Scratch<'_>,
    ) -> (Certificate, u64, u64) {
        let n = self.links();
        let mut delta = [0.0; MAX_LINKS];
        for ((d, x), y) in delta.iter_mut().zip(a).zip(b) {
            *d = y - x;
        }
        self.bounds(&delta[..n], s.bound);
        let bodies = s.bound.len();
        for k in 0..bodies {
            s.fa[k] = 0.0;
            s.fb[k] = if two_sided { 1.0 } else { f64::INFINITY };
            s.da[k] = f64::NEG_INFINITY;
            s.db[k] = f64::NEG_INFINITY;
            s.active[k] = k as u16;
        }
        let mut live = bodies;
        let mut evaluated = 0u64;
        let mut probes = 0u64;
        // Colliding edges: a few samples in bisection order find most collisions far sooner
        // than certified steps shrinking towards them (one per PRE_PROBE_LENGTH of edge,
        // at most PRE_PROBES; measured on arm7 roadmaps).
        let length = delta[..n].iter().map(|d| d * d).sum::<f64>().sqrt();
        let pre = ((length / PRE_PROBE_LENGTH) as usize).min(PRE_PROBES);
        if two_sided && pre > 0 {
            let mut qq = [0.0; MAX_LINKS];
            // midpoint, then quarters, eighths: the first `pre` samples of a bisection order
            let mut done = 0;
            let mut level = 2usize;
            'outer: while done < pre {
                let mut i = 1;
                while i < level {
                    let t = i as f64 / level as f64;
                    for ((o, x), d) in qq.iter_mut().zip(a).zip(&delta[..n]) {
                        *o = x + t * d;
                    }
                    probes += 1;
                    if self.collides(world, &qq[..n]) {
                        return (Certificate::Collides { last_valid: 0.0 }, 0, probes);
                    }
                    done += 1;
                    if done >= pre {
                        break 'outer;
                    }
                    i += 2;
                }
                level *= 2;
            }
        }
        let (mut probe_a, mut probe_b) = (0.0f64, 1.0f64);
        let mut q = [0.0; MAX_LINKS];
        let mut joints = [[0.0; 2]; MAX_LINKS + 1];
        let tol = self.tolerance;
        let mut from_a = true;
        // the first evaluations are the endpoints: t = 0, then t = 1
        let mut started_b = false;
        while live > 0 {
            // the evaluation point: the lowest a-frontier or the highest b-frontier
            let t = if from_a {
                (0..live)
                    .map(|x| s.fa[s.active[x] as usize])
                    .fold(f64::INFINITY, f64::min)
            } else if !started_b {
                started_b = true;
                1.0
            } else {
                (0..live)
                    .map(|x| s.fb[s.active[x] as usize])
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let t = t.clamp(0.0, 1.0);
            for ((o, x), d) in q.iter_mut().zip(a).zip(&delta[..n]) {
                *o = x + t * d;
            }
            if t == 1.0 {
                q[..n].copy_from_slice(b);
            }
            self.joints(&q[..n], &mut joints[..=n]);
            evaluated += 1;
            let mut smallest = f64::INFINITY;
            // from when each body is due, in the direction of travel
            let (due, ts) = if from_a {
                (&mut *s.da, t)
            } else {
                (&mut *s.db, -t)
            };
            let mut x = 0;
            while x < live {
                let k = s.active[x] as usize;
                // a body far ahead of `t` waits until `t` nears its frontier (it is never
                // due beyond it: `da <= fa`, `db >= fb`)
                if ts < due[k] {
                    x += 1;
                    continue;
                }
                let at_frontier = if from_a { s.fa[k] <= t } else { s.fb[k] >= t };
                let bound = s.bound[k];
                // a clearance of `enough` or more ends the body here, whatever its exact
                // value: its step reaches the other frontier (or the end), and is neither
                // below `probe` (so `smallest` below decides the same) nor below MIN_STEP
                // (only links using the broad phase need it)
                let enough = if GRID && k >= self.grid_from && k < n {
                    let remaining = if !from_a {
                        t - s.fa[k]
                    } else if two_sided {
                        s.fb[k] - t
                    } else {
                        1.0 - t
                    };
                    let full_step = (remaining + 1e-9).max(probe).max(MIN_STEP) * (1.0 + 1e-9);
                    let margin = if NEAR { s.margin[k] } else { 0.0 };
                    2.0 * tol + margin + bound * full_step
                } else {
                    f64::INFINITY
                };
                let mut c = self.body_clearance::<GRID>(world, k, &joints[..=n], enough) - tol;
                if NEAR {
                    c -= s.margin[k];
                }
                let step = if bound > 0.0 {
                    c / bound
                } else {
                    f64::INFINITY
                };
                if c <= 0.0 || step < MIN_STEP {
                    if at_frontier {
                        return (
                            self.stuck(world, &q[..n], s.fa, s.active, live),
                            evaluated,
                            probes,
                        );
                    }
                    x += 1;
                    continue;
                }
                if at_frontier {
                    smallest = smallest.min(step);
                }
                if from_a {
                    s.fa[k] = s.fa[k].max(t + step);
                    due[k] = s.fa[k] - LAZY * step;
                } else {
                    s.fb[k] = s.fb[k].min(t - step);
                    due[k] = -s.fb[k] - LAZY * step;
                }
                if s.fa[k] >= s.fb[k] || (!two_sided && s.fa[k] >= 1.0) {
                    live -= 1;
                    s.active.swap(x, live);
                } else {
                    x += 1;
                }
            }
            // approaching something: look one probe spacing ahead for a genuine collision,
            // which ends the check far sooner than steps shrinking towards it
            if smallest < probe && live > 0 {
                let p = if from_a {
                    (from_a && t >= probe_a).then(|| (t + probe).min(1.0))
                } else {
                    (t <= probe_b).then(|| (t - probe).max(0.0))
                };
                if let Some(p) = p {
                    if from_a {
                        probe_a = p;
                    } else {
                        probe_b = p;
                    }
                    for ((o, x), d) in q.iter_mut().zip(a).zip(&delta[..n]) {
                        *o = x + p * d;
                    }
                    probes += 1;
                    if self.collides(world, &q[..n]) {
                        let last_valid = last_valid(s.fa, s.active, live);
                        return (Certificate::Collides { last_valid }, evaluated, probes);
                    }
                }
            }
            if two_sided {
                from_a = !from_a;
            }
        }
        (Certificate::Free, evaluated, probes)
    }

    /// The verdict when the proof is stuck at `q`.
    fn stuck(
        &self,
        world: &World2,
        q: &[f64],
        fa: &[f64],
        active: &[u16],
        live: usize,
    ) -> Certificate {
        let last_valid = last_valid(fa, active, live);
        if self.collides(world, q) {
            Certificate::Collides { last_valid }
        } else {
            Certificate::Uncertified { last_valid }
        }
    }
}

/// The magnitude of the coordinates whose rounding a certified check must absorb: those of
/// the arm's points (`|base|∞ + reach + r`) and of the obstacles within its reach (a disc's
/// centre and radius, a polygon's vertices; a box's distance only involves its nearest face,
/// whose coordinates are within the arm's). Relative to it, so that an arm of any size (a
/// reach of 1e-4 or 1e6) is certified to the same relative tolerance; an absolute floor
/// (a `1 +` before) refused every motion of a small arm passing within about 2e-9 of an
/// obstacle, 2e-5 of a 1e-4 reach.
fn coordinate_scale(base: &[f64; 2], reach: f64, r: f64, obstacles: &[Obstacle]) -> f64 {
    let arm = base[0].abs().max(base[1].abs()) + reach + r;
    // "within reach" with a slack far above the rounding of the distances below
    let near = |d: f64, magnitude: f64| d <= reach + r + 1e-6 * (arm + magnitude);
    let mut scale = arm;
    for o in obstacles {
        match &o.shape {
            Shape::Circle { center, radius } => {
                let magnitude = center[0].abs().max(center[1].abs()) + radius;
                if near(dist2(base, center).sqrt() - radius, magnitude) {
                    scale = scale.max(magnitude);
                }
            }
            Shape::Polygon { points } => {
                let magnitude = points
                    .iter()
                    .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
                let (lo, hi) = points.iter().fold(
                    ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
                    |(lo, hi), p| {
                        (
                            [lo[0].min(p[0]), lo[1].min(p[1])],
                            [hi[0].max(p[0]), hi[1].max(p[1])],
                        )
                    },
                );
                if near(point_box_dist2(base, &lo, &hi).sqrt(), magnitude) {
                    scale = scale.max(magnitude);
                }
            }
            _ => {}
        }
    }
    scale
}

/// The certified prefix from `a`: the lowest a-frontier of the unfinished bodies, in `[0, 1)`.
fn last_valid(fa: &[f64], active: &[u16], live: usize) -> f64 {
    let t = (0..live)
        .map(|x| fa[active[x] as usize])
        .fold(1.0, f64::min)
        .clamp(0.0, 1.0);
    if t >= 1.0 { 0.0 } else { t }
}

/// Per-edge bookkeeping of [`ArmKernel::certify`], on the stack for small arms.
struct Scratch<'a> {
    bound: &'a mut [f64],
    /// How much farther than the tolerance each body must stay clear (0 for an edge alone;
    /// see [`ArmKernel::certify_near`]).
    margin: &'a mut [f64],
    fa: &'a mut [f64],
    fb: &'a mut [f64],
    /// From when (`t >= da`, `-t >= db`) each body is evaluated again from each end.
    da: &'a mut [f64],
    db: &'a mut [f64],
    active: &'a mut [u16],
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::broad::GRID_THRESHOLD;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_arm(rng: &mut ChaCha8Rng) -> PlanarArm {
        let n = rng.random_range(1..=10);
        let links = (0..n).map(|_| rng.random_range(0.0..2.0)).collect();
        let base = [rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)];
        PlanarArm::new(base, links, 0.1, SelfCollision::Check).unwrap()
    }

    /// A point at fraction `s` along link `i` at `q`, and the link's absolute angle.
    fn material_point(arm: &PlanarArm, q: &[f64], i: usize, s: f64) -> ([f64; 2], f64) {
        let j = arm.joint_positions(q);
        let theta: f64 = q[..=i].iter().sum();
        (
            [
                j[i][0] + s * (j[i + 1][0] - j[i][0]),
                j[i][1] + s * (j[i + 1][1] - j[i][1]),
            ],
            theta,
        )
    }

    #[test]
    fn motion_bounds_hold() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..300 {
            let arm = random_arm(&mut rng);
            let kernel = ArmKernel::new(&arm, &[], &World2::new(&[]));
            let n = arm.link_count();
            let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.2..3.2)).collect();
            let scale = rng.random_range(0.01..3.0);
            let delta: Vec<f64> = (0..n)
                .map(|_| scale * rng.random_range(-1.0..1.0))
                .collect();
            let mut bound = vec![0.0; kernel.body_count()];
            kernel.bounds(&delta, &mut bound);
            for step in 1..=20 {
                let t = step as f64 / 20.0;
                let qt: Vec<f64> = q.iter().zip(&delta).map(|(x, d)| x + t * d).collect();
                for (i, &bi) in bound.iter().enumerate().take(n) {
                    for s in [0.0, 0.3, 0.7, 1.0] {
                        let (p0, _) = material_point(&arm, &q, i, s);
                        let (p1, _) = material_point(&arm, &qt, i, s);
                        let moved = dist2(&p0, &p1).sqrt();
                        assert!(moved <= t * bi + 1e-12, "link {i}: {moved} > {t} * {bi}");
                    }
                }
                // pairs: link j relative to link i's frame moves at most t * S_ij
                for (k, &(i, j)) in kernel.pairs.iter().enumerate() {
                    let (i, j) = (i as usize, j as usize);
                    let frame = |q: &[f64], p: [f64; 2]| {
                        let (o, th) = material_point(&arm, q, i, 0.0);
                        let (sn, cs) = th.sin_cos();
                        let d = [p[0] - o[0], p[1] - o[1]];
                        [cs * d[0] + sn * d[1], -sn * d[0] + cs * d[1]]
                    };
                    for s in [0.0, 0.5, 1.0] {
                        let a = frame(&q, material_point(&arm, &q, j, s).0);
                        let b = frame(&qt, material_point(&arm, &qt, j, s).0);
                        let moved = dist2(&a, &b).sqrt();
                        let sij = bound[n + k];
                        assert!(
                            moved <= t * sij + 1e-12,
                            "pair ({i}, {j}): {moved} > {t} * {sij}"
                        );
                        // and the relative bound is never looser than the sum of the absolute ones
                        assert!(sij <= bound[i] + bound[j] + 1e-12);
                    }
                }
            }
        }
    }

    /// Random scenes of discs, boxes and triangles (many of them, for the grid, every tenth).
    fn random_world(rng: &mut ChaCha8Rng, arm: &PlanarArm, many: bool) -> Vec<Obstacle> {
        let span = arm.reach() + 1.0;
        let count = if many { 40 } else { rng.random_range(1..7) };
        (0..count)
            .map(|_| {
                let c = [
                    arm.base()[0] + rng.random_range(-span..span),
                    arm.base()[1] + rng.random_range(-span..span),
                ];
                let s = rng.random_range(0.1..0.8);
                match rng.random_range(0..3) {
                    0 => Obstacle::new(Shape::Circle {
                        center: c,
                        radius: s,
                    }),
                    1 => Obstacle::new(Shape::Box {
                        min: vec![c[0], c[1]],
                        max: vec![c[0] + s, c[1] + s],
                    }),
                    _ => Obstacle::new(Shape::Polygon {
                        points: vec![c, [c[0] + s, c[1]], [c[0], c[1] + s]],
                    }),
                }
            })
            .collect()
    }

    #[test]
    fn certified_edges_are_free_at_fine_steps() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let (mut free, mut certified, mut found, mut uncertified) = (0, 0, 0, 0);
        for case in 0..1500 {
            let mut arm = random_arm(&mut rng);
            if case % 3 == 0 {
                arm = PlanarArm::new(arm.base(), arm.links().to_vec(), 0.0, SelfCollision::Ignore)
                    .unwrap();
            }
            let obstacles = random_world(&mut rng, &arm, case % 10 == 0);
            let world = World2::new(&obstacles);
            let kernel = ArmKernel::new(&arm, &obstacles, &world);
            let n = arm.link_count();
            let pick = |rng: &mut ChaCha8Rng| -> Option<Vec<f64>> {
                (0..50).find_map(|_| {
                    let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
                    (!kernel.collides(&world, &q)).then_some(q)
                })
            };
            let Some(a) = pick(&mut rng) else { continue };
            let len = rng.random_range(0.05..2.5);
            let dir: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let norm = dir.iter().map(|d| d * d).sum::<f64>().sqrt().max(1e-12);
            let b: Vec<f64> = a
                .iter()
                .zip(&dir)
                .map(|(x, d)| x + len * d / norm)
                .collect();
            if kernel.collides(&world, &b) {
                continue;
            }
            // the fine oracle: every 1e-4 of configuration-space length
            let steps = ((len / 1e-4).ceil() as usize).max(1);
            let fine_free = (0..=steps).all(|i| {
                let t = i as f64 / steps as f64;
                let q: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect();
                !kernel.collides(&world, &q)
            });
            free += fine_free as usize;
            for two_sided in [true, false] {
                let (cert, _, _) = kernel.certify(&world, &a, &b, two_sided, 0.02 / len);
                match cert {
                    Certificate::Free => {
                        assert!(fine_free, "case {case}: certified a colliding edge");
                        certified += two_sided as usize;
                    }
                    Certificate::Collides { last_valid } => {
                        found += two_sided as usize;
                        // the prefix is certified free
                        let q: Vec<f64> = a
                            .iter()
                            .zip(&b)
                            .map(|(x, y)| x + last_valid * (y - x))
                            .collect();
                        assert!(!kernel.collides(&world, &q), "case {case}");
                    }
                    Certificate::Uncertified { .. } => uncertified += two_sided as usize,
                }
            }
        }
        // most free edges are certified; found collisions are real
        eprintln!(
            "free {free}, certified {certified}, collides {found}, uncertified {uncertified}"
        );
        assert!(free > 100, "{free}");
        assert!(
            certified * 100 >= free * 97,
            "certified {certified} of {free} free edges"
        );
        assert!(uncertified <= free / 50, "{uncertified}");
        assert!(found > 50, "{found}");
    }

    /// Many obstacles around the arm, some out of its reach: links reaching more than a
    /// few query the broad phase; the answers are those of the per-link lists, bit for bit
    /// (certificates, evaluation and probe counts included).
    #[test]
    fn broad_phase_links_answer_as_the_lists_do() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut compared = [0usize; 3];
        for case in 0..120 {
            let mut arm = random_arm(&mut rng);
            if case % 3 == 0 {
                arm = PlanarArm::new(arm.base(), arm.links().to_vec(), 0.0, SelfCollision::Ignore)
                    .unwrap();
            }
            let count = rng.random_range(GRID_THRESHOLD..300);
            let mut obstacles = random_world(&mut rng, &arm, false);
            while obstacles.len() < count {
                obstacles.extend(random_world(&mut rng, &arm, true));
            }
            // small ones, so that the tips reach many and the base few
            for o in &mut obstacles {
                match &mut o.shape {
                    Shape::Circle { radius, .. } => *radius *= 0.2,
                    Shape::Box { min, max } => {
                        max[0] = min[0] + 0.2 * (max[0] - min[0]);
                        max[1] = min[1] + 0.2 * (max[1] - min[1]);
                    }
                    _ => {}
                }
            }
            let world = World2::new(&obstacles);
            assert!(world.has_grid());
            let lists = ArmKernel::with_list_max(&arm, &obstacles, &world, usize::MAX);
            let some = ArmKernel::with_list_max(&arm, &obstacles, &world, 8);
            let grid = ArmKernel::with_list_max(&arm, &obstacles, &world, 0);
            let n = arm.link_count();
            assert_eq!(lists.grid_from, n);
            // the links that reach an obstacle at all
            assert!(grid.grid_from < n, "case {case}");
            for _ in 0..40 {
                let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
                let want = lists.collides(&world, &q);
                assert_eq!(grid.collides(&world, &q), want, "case {case}");
                assert_eq!(some.collides(&world, &q), want, "case {case}");
                let len = rng.random_range(0.01..2.5);
                let b: Vec<f64> = q
                    .iter()
                    .map(|x| x + len * rng.random_range(-1.0..1.0))
                    .collect();
                for two_sided in [true, false] {
                    for probe in [0.01, 0.5, 3.0] {
                        let want = lists.certify(&world, &q, &b, two_sided, probe);
                        assert_eq!(grid.certify(&world, &q, &b, two_sided, probe), want);
                        assert_eq!(some.certify(&world, &q, &b, two_sided, probe), want);
                        compared[match want.0 {
                            Certificate::Free => 0,
                            Certificate::Collides { .. } => 1,
                            Certificate::Uncertified { .. } => 2,
                        }] += 1;
                    }
                }
            }
        }
        eprintln!("free, colliding, uncertified: {compared:?}");
        assert!(compared[0] > 500 && compared[1] > 500, "{compared:?}");
    }

    #[test]
    fn obstacles_out_of_reach_are_never_scanned() {
        // 16 links of 0.5 (reach 8) and 600 discs on a ring of radius 9: in no list, and no
        // link queries the broad phase
        let arm = PlanarArm::new([0.0, 0.0], vec![0.5; 16], 0.02, SelfCollision::Ignore).unwrap();
        let mut obstacles: Vec<Obstacle> = (0..600)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 600.0;
                Obstacle::new(Shape::Circle {
                    center: [9.0 * a.cos(), 9.0 * a.sin()],
                    radius: 0.05,
                })
            })
            .collect();
        obstacles.push(Obstacle::new(Shape::Polygon {
            points: vec![[20.0, 0.0], [21.0, 0.0], [20.0, 1.0]],
        }));
        let world = World2::new(&obstacles);
        let kernel = ArmKernel::new(&arm, &obstacles, &world);
        assert_eq!(kernel.grid_from, 16);
        assert!(kernel.disc_end.iter().all(|&e| e == 0));
        assert!(kernel.polygon_end.iter().all(|&e| e == 0));
        let (cert, evaluated, _) = kernel.certify(&world, &[0.0; 16], &[0.5; 16], true, 0.01);
        assert!(
            cert == Certificate::Free && evaluated < 50,
            "{cert:?} {evaluated}"
        );
        // a disc within reach of the last link only
        obstacles.push(Obstacle::new(Shape::Circle {
            center: [7.9, 0.0],
            radius: 0.05,
        }));
        let world = World2::new(&obstacles);
        let kernel = ArmKernel::new(&arm, &obstacles, &world);
        assert_eq!(kernel.disc_end[14], 0);
        assert_eq!(kernel.disc_end[15], 1);
        assert!(kernel.collides(&world, &[0.0; 16]));
    }

    #[test]
    fn endpoints_in_collision_are_rejected() {
        let arm = PlanarArm::new([0.0, 0.0], vec![1.0, 1.0], 0.1, SelfCollision::Check).unwrap();
        let obstacles = [Obstacle::new(Shape::Circle {
            center: [2.0, 0.0],
            radius: 0.3,
        })];
        let world = World2::new(&obstacles);
        let kernel = ArmKernel::new(&arm, &obstacles, &world);
        let (free, hit) = ([1.5, 0.0], [0.0, 0.0]);
        for (a, b) in [(free, hit), (hit, free)] {
            for two_sided in [true, false] {
                let (cert, _, _) = kernel.certify(&world, &a, &b, two_sided, 0.01);
                assert!(
                    matches!(cert, Certificate::Collides { .. }),
                    "{a:?} -> {b:?}: {cert:?}"
                );
            }
        }
        // a zero-length edge at a free configuration is free
        let (cert, evaluated, _) = kernel.certify(&world, &free, &free, true, 0.01);
        assert_eq!((cert, evaluated), (Certificate::Free, 1));
    }

    #[test]
    fn the_tolerance_is_relative_to_the_scene_scale() {
        // one link sweeping past a disc beyond its tip with a clearance of 1e-5 of its length,
        // at every scale: certified free (a 1e-9 absolute floor refused it at a 1e-4 reach),
        // and with the disc 2e-5 of the length nearer the edge is rejected
        let quarter = std::f64::consts::FRAC_PI_4;
        for s in [1e-4, 1e-2, 1.0, 1e2, 1e4] {
            for (clearance, free) in [(1e-5, true), (-1e-5, false)] {
                let arm =
                    PlanarArm::new([0.0, 0.0], vec![s], 0.05 * s, SelfCollision::Ignore).unwrap();
                let at = s * (1.06 + clearance);
                let obstacles = [Obstacle::new(Shape::Circle {
                    center: [at * quarter.cos(), at * quarter.sin()],
                    radius: 0.01 * s,
                })];
                let world = World2::new(&obstacles);
                let kernel = ArmKernel::new(&arm, &obstacles, &world);
                for two_sided in [true, false] {
                    let (cert, _, _) =
                        kernel.certify(&world, &[0.0], &[2.0 * quarter], two_sided, 0.01);
                    assert_eq!(cert == Certificate::Free, free, "scale {s}: {cert:?}");
                }
            }
        }
    }
}
