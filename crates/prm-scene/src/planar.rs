//! The 2-D collision world: obstacles compiled for fast queries by discs and capsules.
//!
//! Boxes and circles use the analytic tests of [`crate::geometry`]; convex polygons go to
//! parry2d (`intersection_test`, `distance`). Every obstacle has an AABB that is tested
//! first (the broad phase: a flat array scanned linearly, which beats a tree at the obstacle
//! counts of the shipped scenes; see the crate's collision bench; from 32 obstacles on, the
//! grid and tree of `crate::broad`).

use crate::broad::Grid;
use crate::geometry::{
    Aabb, capsule_hits_box2, dist2, point_box_dist2, point_segment_dist2, segment_segment_dist2_2d,
};
use crate::obstacle::{Obstacle, Shape};
use parry2d::math::{Pose, Vector};
use parry2d::query::PointQuery;
use parry2d::shape::{Ball, Capsule, ConvexPolygon, Segment};

#[derive(Clone, Debug)]
enum Body {
    Box { min: [f64; 2], max: [f64; 2] },
    Circle { center: [f64; 2], radius: f64 },
    Polygon(ConvexPolygon),
}

/// Obstacles of a 2-D scene prepared for queries.
#[derive(Clone, Debug)]
pub(crate) struct World2 {
    aabbs: Vec<Aabb<2>>,
    bodies: Vec<Body>,
    grid: Option<Grid<2>>,
}

/// The box of a placeholder that no query ever reaches.
const EMPTY: Aabb<2> = Aabb {
    min: [f64::INFINITY; 2],
    max: [f64::NEG_INFINITY; 2],
};

fn v(p: &[f64; 2]) -> Vector {
    Vector::new(p[0], p[1])
}

impl World2 {
    /// Compiles validated 2-D obstacles. Obstacles of another dimension are skipped (the
    /// scene loader rejects them before this point).
    pub fn new(obstacles: &[Obstacle]) -> Self {
        let mut aabbs = Vec::with_capacity(obstacles.len());
        let mut bodies = Vec::with_capacity(obstacles.len());
        for o in obstacles {
            let (aabb, body) = match &o.shape {
                Shape::Box { min, max } if min.len() == 2 && max.len() == 2 => {
                    let (min, max) = ([min[0], min[1]], [max[0], max[1]]);
                    (Aabb { min, max }, Body::Box { min, max })
                }
                Shape::Circle { center, radius } => (
                    Aabb::of_capsule(center, center, *radius),
                    Body::Circle {
                        center: *center,
                        radius: *radius,
                    },
                ),
                Shape::Polygon { points } => {
                    let Some(poly) = convex_polygon(points) else {
                        aabbs.push(EMPTY);
                        bodies.push(Body::Circle {
                            center: [f64::INFINITY; 2],
                            radius: 0.0,
                        });
                        continue;
                    };
                    let mut aabb = Aabb::of_capsule(&points[0], &points[0], 0.0);
                    for p in points {
                        for (i, &c) in p.iter().enumerate() {
                            aabb.min[i] = aabb.min[i].min(c);
                            aabb.max[i] = aabb.max[i].max(c);
                        }
                    }
                    (aabb, Body::Polygon(poly))
                }
                _ => {
                    // keep indices aligned with the scene: an empty body that never hits
                    (
                        EMPTY,
                        Body::Circle {
                            center: [f64::INFINITY; 2],
                            radius: 0.0,
                        },
                    )
                }
            };
            aabbs.push(aabb);
            bodies.push(body);
        }
        let grid = Grid::build(&aabbs);
        Self {
            aabbs,
            bodies,
            grid,
        }
    }

    /// Index of an obstacle met by the capsule of radius `r` around segment `[a, b]` (a disc
    /// when `a == b`): the lowest such index, except with the grid (many obstacles), where it
    /// is the first found by the broad phase.
    #[inline]
    pub fn capsule_hit(&self, a: &[f64; 2], b: &[f64; 2], r: f64) -> Option<usize> {
        if let Some(grid) = &self.grid {
            let bb = Aabb::of_capsule(a, b, r);
            return grid.query(&bb, |i| {
                self.aabbs[i].overlaps(&bb) && self.body_hit(i, a, b, r)
            });
        }
        self.capsule_hit_linear(a, b, r)
    }

    /// As [`capsule_hit`](Self::capsule_hit) without the grid: the lowest-index obstacle hit.
    #[inline]
    pub fn capsule_hit_linear(&self, a: &[f64; 2], b: &[f64; 2], r: f64) -> Option<usize> {
        let bb = Aabb::of_capsule(a, b, r);
        (0..self.bodies.len()).find(|&i| self.aabbs[i].overlaps(&bb) && self.body_hit(i, a, b, r))
    }

    /// Narrow phase: whether obstacle `i` meets the capsule.
    #[inline]
    fn body_hit(&self, i: usize, a: &[f64; 2], b: &[f64; 2], r: f64) -> bool {
        let point = a == b;
        match &self.bodies[i] {
            Body::Box { min, max } => {
                if point {
                    point_box_dist2(a, min, max) <= r * r
                } else {
                    capsule_hits_box2(a, b, r, min, max)
                }
            }
            Body::Circle { center, radius } => {
                let rr = r + radius;
                if point {
                    dist2(a, center) <= rr * rr
                } else {
                    point_segment_dist2(center, a, b) <= rr * rr
                }
            }
            Body::Polygon(poly) => polygon_hit(poly, a, b, r),
        }
    }

    /// Smallest distance from the capsule (radius `r` around `[a, b]`) to any obstacle, minus
    /// nothing: negative or 0 when touching or overlapping; infinity without obstacles.
    pub fn capsule_distance(&self, a: &[f64; 2], b: &[f64; 2], r: f64) -> f64 {
        let mut best = f64::INFINITY;
        for body in &self.bodies {
            let d = match body {
                Body::Box { min, max } => segment_box_distance2(a, b, min, max),
                Body::Circle { center, radius } => {
                    point_segment_dist2(center, a, b).sqrt() - radius
                }
                Body::Polygon(poly) => {
                    let seg = Segment::new(v(a), v(b));
                    parry2d::query::distance(&Pose::IDENTITY, &seg, &Pose::IDENTITY, poly)
                        .map(|d| d.distance)
                        .unwrap_or(0.0)
                }
            };
            best = best.min(d - r);
        }
        best
    }

    /// `min(cap, d)`, `d` being the smallest [`obstacle_distance`](Self::obstacle_distance)
    /// from the segment `[a, b]` to an obstacle `i` with `keep(i)`: only the obstacles near
    /// the segment are measured, through the broad phase when it is built. (An obstacle
    /// within rounding of `cap` may be left out, giving `cap`: callers keep a margin.)
    pub fn distance_within(
        &self,
        a: &[f64; 2],
        b: &[f64; 2],
        cap: f64,
        keep: impl Fn(usize) -> bool,
    ) -> f64 {
        let bb = Aabb::of_capsule(a, b, cap);
        let mut best = cap;
        let grid = self.grid.as_ref().filter(|_| cap.is_finite());
        let mut measure = |i: usize| {
            if keep(i) && self.aabbs[i].overlaps(&bb) {
                best = best.min(self.obstacle_distance(i, a, b));
            }
            false
        };
        match grid {
            Some(grid) => {
                grid.query(&bb, measure);
            }
            None => (0..self.bodies.len()).for_each(|i| {
                measure(i);
            }),
        }
        best
    }

    /// Whether the grid broad phase is built (many obstacles).
    pub fn has_grid(&self) -> bool {
        self.grid.is_some()
    }

    /// Whether obstacle `i` (AABB first) meets the capsule of radius `r` around `[a, b]`
    /// (false for an index out of range).
    #[inline]
    pub fn obstacle_hit(&self, i: usize, a: &[f64; 2], b: &[f64; 2], r: f64) -> bool {
        i < self.bodies.len()
            && self.aabbs[i].overlaps(&Aabb::of_capsule(a, b, r))
            && self.body_hit(i, a, b, r)
    }

    /// Distance from the segment `[a, b]` to obstacle `i` (0 when they meet; infinity for
    /// an index out of range).
    pub fn obstacle_distance(&self, i: usize, a: &[f64; 2], b: &[f64; 2]) -> f64 {
        match self.bodies.get(i) {
            Some(Body::Box { min, max }) => segment_box_distance2(a, b, min, max),
            Some(Body::Circle { center, radius }) => {
                point_segment_dist2(center, a, b).sqrt() - radius
            }
            Some(Body::Polygon(poly)) => {
                let seg = Segment::new(v(a), v(b));
                parry2d::query::distance(&Pose::IDENTITY, &seg, &Pose::IDENTITY, poly)
                    .map(|d| d.distance)
                    .unwrap_or(0.0)
            }
            None => f64::INFINITY,
        }
    }

    /// Number of obstacles.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.bodies.len()
    }
}

/// Segment-to-box distance in 2-D: 0 when they meet, else the smallest of the endpoint-to-box
/// and corner-to-segment distances (exact for a convex box in the plane).
pub(crate) fn segment_box_distance2(
    a: &[f64; 2],
    b: &[f64; 2],
    min: &[f64; 2],
    max: &[f64; 2],
) -> f64 {
    if crate::geometry::segment_hits_box(a, b, min, max) {
        return 0.0;
    }
    let corners = [
        [min[0], min[1]],
        [max[0], min[1]],
        [min[0], max[1]],
        [max[0], max[1]],
    ];
    let mut d2 = point_box_dist2(a, min, max).min(point_box_dist2(b, min, max));
    for c in &corners {
        d2 = d2.min(point_segment_dist2(c, a, b));
    }
    d2.sqrt()
}

fn polygon_hit(poly: &ConvexPolygon, a: &[f64; 2], b: &[f64; 2], r: f64) -> bool {
    let id = Pose::IDENTITY;
    if a == b {
        return if r == 0.0 {
            poly.contains_point(&id, v(a))
        } else {
            parry2d::query::intersection_test(
                &Pose::from_translation(v(a)),
                &Ball::new(r),
                &id,
                poly,
            )
            .map(|x| x.intersecting)
            .unwrap_or(true)
        };
    }
    let result = if r == 0.0 {
        parry2d::query::intersection_test(&id, &Segment::new(v(a), v(b)), &id, poly)
    } else {
        parry2d::query::intersection_test(&id, &Capsule::new(v(a), v(b), r), &id, poly)
    };
    // an unsupported pair cannot happen for these shapes; count it as a collision to be safe
    result.map(|x| x.intersecting).unwrap_or(true)
}

/// Builds the parry polygon of validated convex vertices (in either orientation).
pub(crate) fn convex_polygon(points: &[[f64; 2]]) -> Option<ConvexPolygon> {
    let mut pts: Vec<Vector> = points.iter().map(v).collect();
    if signed_area(points) < 0.0 {
        pts.reverse();
    }
    ConvexPolygon::from_convex_polyline(pts)
}

/// Twice the signed area of a polygon (positive for counter-clockwise vertices).
pub(crate) fn signed_area(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (p, q) = (points[i], points[(i + 1) % n]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum()
}

/// Whether links `i < j` (non-adjacent, and tested: `checks(i, j)`, see
/// [`PlanarArm::checks_pair`](crate::PlanarArm::checks_pair)) of an arm with joints `joints`
/// and link radius `r` meet; returns the first such pair.
pub(crate) fn self_collision(
    joints: &[[f64; 2]],
    r: f64,
    checks: impl Fn(usize, usize) -> bool,
) -> Option<(usize, usize)> {
    let links = joints.len().saturating_sub(1);
    let d = 2.0 * r;
    for i in 0..links {
        for j in i + 2..links {
            if checks(i, j)
                && segment_segment_dist2_2d(&joints[i], &joints[i + 1], &joints[j], &joints[j + 1])
                    <= d * d
            {
                return Some((i, j));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_queries() {
        let tri = Obstacle::new(Shape::Polygon {
            points: vec![[0.0, 0.0], [0.0, 2.0], [2.0, 0.0]], // clockwise
        });
        let w = World2::new(&[tri]);
        assert_eq!(w.len(), 1);
        assert_eq!(w.capsule_hit(&[0.5, 0.5], &[0.5, 0.5], 0.0), Some(0));
        assert_eq!(w.capsule_hit(&[1.5, 1.5], &[1.5, 1.5], 0.0), None);
        assert_eq!(w.capsule_hit(&[1.5, 1.5], &[1.5, 1.5], 0.75), Some(0));
        assert_eq!(w.capsule_hit(&[-1.0, 1.0], &[3.0, 1.0], 0.0), Some(0));
        assert_eq!(w.capsule_hit(&[-1.0, 3.0], &[3.0, 3.0], 0.5), None);
        let d = w.capsule_distance(&[-1.0, 3.0], &[3.0, 3.0], 0.5);
        assert!((d - 0.5).abs() < 1e-9, "{d}");
    }

    #[test]
    fn box_and_circle_distances() {
        let w = World2::new(&[
            Obstacle::new(Shape::Box {
                min: vec![0.0, 0.0],
                max: vec![1.0, 1.0],
            }),
            Obstacle::new(Shape::Circle {
                center: [5.0, 0.0],
                radius: 1.0,
            }),
        ]);
        let d = w.capsule_distance(&[2.0, 0.5], &[2.0, 0.5], 0.25);
        assert!((d - 0.75).abs() < 1e-12);
        let d = w.capsule_distance(&[2.5, -3.0], &[2.5, 3.0], 0.0);
        assert!((d - 1.5).abs() < 1e-12);
        assert_eq!(w.capsule_hit(&[2.5, -3.0], &[2.5, 3.0], 1.5), Some(0));
        assert_eq!(w.capsule_hit(&[3.5, -3.0], &[3.5, 3.0], 0.6), Some(1));
    }

    #[test]
    fn self_collision_pairs() {
        // a Z folded so that link 2 crosses link 0
        let joints = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, -1.0]];
        assert_eq!(self_collision(&joints, 0.0, |_, _| true), Some((0, 2)));
        let straight = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]];
        assert_eq!(self_collision(&straight, 0.0, |_, _| true), None);
        // with thick links, link 0 and link 2 of a tight U meet
        let u = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.3], [0.0, 0.3]];
        assert_eq!(self_collision(&u, 0.1, |_, _| true), None);
        assert_eq!(self_collision(&u, 0.16, |_, _| true), Some((0, 2)));
    }
}
