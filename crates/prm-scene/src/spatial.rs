//! The 3-D collision world: boxes and spheres compiled for fast queries by balls and
//! capsules (the swept volume of a ball moving along a segment).
//!
//! Balls use analytic tests against both shapes, capsules against spheres too; a capsule of
//! positive radius against a box goes to parry3d's `intersection_test` (a zero-radius one is
//! an analytic slab test).

use crate::broad::Grid;
use crate::geometry::{Aabb, dist2, point_box_dist2, point_segment_dist2, segment_hits_box};
use crate::obstacle::{Obstacle, Shape};
use parry3d::math::{Pose, Vector};
use parry3d::shape::{Capsule, Cuboid, Segment};

#[derive(Clone, Debug)]
enum Body {
    Box {
        min: [f64; 3],
        max: [f64; 3],
        cuboid: Cuboid,
        pose: Pose,
    },
    Sphere {
        center: [f64; 3],
        radius: f64,
    },
}

/// Obstacles of a 3-D scene prepared for queries.
#[derive(Clone, Debug)]
pub(crate) struct World3 {
    aabbs: Vec<Aabb<3>>,
    bodies: Vec<Body>,
    grid: Option<Grid<3>>,
}

fn v(p: &[f64; 3]) -> Vector {
    Vector::new(p[0], p[1], p[2])
}

impl World3 {
    /// Compiles validated 3-D obstacles (others are kept as empty placeholders so indices
    /// match the scene; the loader rejects them earlier).
    pub fn new(obstacles: &[Obstacle]) -> Self {
        let mut aabbs = Vec::with_capacity(obstacles.len());
        let mut bodies = Vec::with_capacity(obstacles.len());
        for o in obstacles {
            let (aabb, body) = match &o.shape {
                Shape::Box { min, max } if min.len() == 3 && max.len() == 3 => {
                    let (min, max) = ([min[0], min[1], min[2]], [max[0], max[1], max[2]]);
                    let half = [0, 1, 2].map(|i| 0.5 * (max[i] - min[i]));
                    let center = [0, 1, 2].map(|i| 0.5 * (max[i] + min[i]));
                    (
                        Aabb { min, max },
                        Body::Box {
                            min,
                            max,
                            cuboid: Cuboid::new(v(&half)),
                            pose: Pose::from_translation(v(&center)),
                        },
                    )
                }
                Shape::Sphere { center, radius } => (
                    Aabb::of_capsule(center, center, *radius),
                    Body::Sphere {
                        center: *center,
                        radius: *radius,
                    },
                ),
                _ => (
                    Aabb {
                        min: [f64::INFINITY; 3],
                        max: [f64::NEG_INFINITY; 3],
                    },
                    Body::Sphere {
                        center: [f64::INFINITY; 3],
                        radius: 0.0,
                    },
                ),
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

    /// Index of an obstacle met by the capsule of radius `r` around `[a, b]` (a ball when
    /// `a == b`): the lowest such index, except with the grid (many obstacles), where it is
    /// the first found by the broad phase.
    #[inline]
    pub fn capsule_hit(&self, a: &[f64; 3], b: &[f64; 3], r: f64) -> Option<usize> {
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
    pub fn capsule_hit_linear(&self, a: &[f64; 3], b: &[f64; 3], r: f64) -> Option<usize> {
        let bb = Aabb::of_capsule(a, b, r);
        (0..self.bodies.len()).find(|&i| self.aabbs[i].overlaps(&bb) && self.body_hit(i, a, b, r))
    }

    /// Narrow phase: whether obstacle `i` meets the capsule.
    #[inline]
    fn body_hit(&self, i: usize, a: &[f64; 3], b: &[f64; 3], r: f64) -> bool {
        let point = a == b;
        match &self.bodies[i] {
            Body::Box {
                min,
                max,
                cuboid,
                pose,
            } => {
                if point {
                    point_box_dist2(a, min, max) <= r * r
                } else if r == 0.0 {
                    segment_hits_box(a, b, min, max)
                } else {
                    let capsule = Capsule::new(v(a), v(b), r);
                    parry3d::query::intersection_test(&Pose::IDENTITY, &capsule, pose, cuboid)
                        .map(|x| x.intersecting)
                        .unwrap_or(true)
                }
            }
            Body::Sphere { center, radius } => {
                let rr = r + radius;
                if point {
                    dist2(a, center) <= rr * rr
                } else {
                    point_segment_dist2(center, a, b) <= rr * rr
                }
            }
        }
    }

    /// Smallest distance from the capsule (radius `r` around `[a, b]`) to any obstacle:
    /// 0 or negative when touching or overlapping, infinity without obstacles.
    pub fn capsule_distance(&self, a: &[f64; 3], b: &[f64; 3], r: f64) -> f64 {
        let mut best = f64::INFINITY;
        for body in &self.bodies {
            let d = match body {
                Body::Box {
                    min,
                    max,
                    cuboid,
                    pose,
                } => {
                    if a == b {
                        point_box_dist2(a, min, max).sqrt()
                    } else {
                        let seg = Segment::new(v(a), v(b));
                        parry3d::query::distance(&Pose::IDENTITY, &seg, pose, cuboid)
                            .map(|d| d.distance)
                            .unwrap_or(0.0)
                    }
                }
                Body::Sphere { center, radius } => {
                    point_segment_dist2(center, a, b).sqrt() - radius
                }
            };
            best = best.min(d - r);
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ball_and_capsule_queries() {
        let w = World3::new(&[
            Obstacle::new(Shape::Box {
                min: vec![4.0, 0.0, 0.0],
                max: vec![5.0, 10.0, 10.0],
            }),
            Obstacle::new(Shape::Sphere {
                center: [1.0, 1.0, 1.0],
                radius: 0.5,
            }),
        ]);
        assert_eq!(
            w.capsule_hit(&[4.5, 1.0, 1.0], &[4.5, 1.0, 1.0], 0.0),
            Some(0)
        );
        assert_eq!(w.capsule_hit(&[3.0, 1.0, 1.0], &[3.0, 1.0, 1.0], 0.9), None);
        assert_eq!(
            w.capsule_hit(&[3.0, 1.0, 1.0], &[3.0, 1.0, 1.0], 1.0),
            Some(0)
        );
        assert_eq!(
            w.capsule_hit(&[0.0, 0.0, 0.0], &[2.0, 2.0, 2.0], 0.0),
            Some(1)
        );
        assert_eq!(w.capsule_hit(&[3.0, 0.0, 0.0], &[3.0, 9.0, 0.0], 0.5), None);
        assert_eq!(
            w.capsule_hit(&[3.0, 0.0, 0.0], &[3.0, 9.0, 0.0], 1.01),
            Some(0)
        );
        let d = w.capsule_distance(&[3.0, 5.0, 5.0], &[3.0, 6.0, 5.0], 0.5);
        assert!((d - 0.5).abs() < 1e-9, "{d}");
    }
}
