//! Analytic primitive tests (the fast paths): points, discs/balls and capsules against
//! axis-aligned boxes and circles/spheres, in any dimension `D` (2 or 3).
//!
//! Every test is closed: touching counts as intersecting, like parry's `intersection_test`.

/// Squared distance from point `p` to the closed box `[min, max]`.
#[inline]
pub(crate) fn point_box_dist2<const D: usize>(p: &[f64; D], min: &[f64; D], max: &[f64; D]) -> f64 {
    let mut d2 = 0.0;
    for i in 0..D {
        let d = (min[i] - p[i]).max(p[i] - max[i]).max(0.0);
        d2 += d * d;
    }
    d2
}

/// Squared distance between two points.
#[inline]
pub(crate) fn dist2<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let mut d2 = 0.0;
    for i in 0..D {
        let d = a[i] - b[i];
        d2 += d * d;
    }
    d2
}

/// Squared distance from point `p` to the segment `[a, b]`.
#[inline]
pub(crate) fn point_segment_dist2<const D: usize>(p: &[f64; D], a: &[f64; D], b: &[f64; D]) -> f64 {
    let mut ab2 = 0.0;
    let mut ap_ab = 0.0;
    for i in 0..D {
        let ab = b[i] - a[i];
        ab2 += ab * ab;
        ap_ab += (p[i] - a[i]) * ab;
    }
    let t = if ab2 > 0.0 {
        (ap_ab / ab2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut d2 = 0.0;
    for i in 0..D {
        let d = a[i] + t * (b[i] - a[i]) - p[i];
        d2 += d * d;
    }
    d2
}

/// Whether the segment `[a, b]` meets the closed box `[min, max]` (slab test).
#[inline]
pub(crate) fn segment_hits_box<const D: usize>(
    a: &[f64; D],
    b: &[f64; D],
    min: &[f64; D],
    max: &[f64; D],
) -> bool {
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for i in 0..D {
        let d = b[i] - a[i];
        if d == 0.0 {
            if a[i] < min[i] || a[i] > max[i] {
                return false;
            }
        } else {
            let inv = 1.0 / d;
            let mut lo = (min[i] - a[i]) * inv;
            let mut hi = (max[i] - a[i]) * inv;
            if lo > hi {
                std::mem::swap(&mut lo, &mut hi);
            }
            t0 = t0.max(lo);
            t1 = t1.min(hi);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Whether the 2-D capsule (segment `[a, b]` swept by a disc of radius `r`) meets the closed
/// box `[min, max]`: the segment must meet the box rounded by `r`, which is the union of the
/// box grown by `r` along x, the box grown by `r` along y, and the four corner discs.
#[inline]
pub(crate) fn capsule_hits_box2(
    a: &[f64; 2],
    b: &[f64; 2],
    r: f64,
    min: &[f64; 2],
    max: &[f64; 2],
) -> bool {
    if r == 0.0 {
        return segment_hits_box(a, b, min, max);
    }
    if segment_hits_box(a, b, &[min[0] - r, min[1]], &[max[0] + r, max[1]])
        || segment_hits_box(a, b, &[min[0], min[1] - r], &[max[0], max[1] + r])
    {
        return true;
    }
    let r2 = r * r;
    [
        [min[0], min[1]],
        [max[0], min[1]],
        [min[0], max[1]],
        [max[0], max[1]],
    ]
    .iter()
    .any(|c| point_segment_dist2(c, a, b) <= r2)
}

/// Squared distance between the 2-D segments `[p1, q1]` and `[p2, q2]` (0 when they cross).
pub(crate) fn segment_segment_dist2_2d(
    p1: &[f64; 2],
    q1: &[f64; 2],
    p2: &[f64; 2],
    q2: &[f64; 2],
) -> f64 {
    if segments_cross_2d(p1, q1, p2, q2) {
        return 0.0;
    }
    point_segment_dist2(p1, p2, q2)
        .min(point_segment_dist2(q1, p2, q2))
        .min(point_segment_dist2(p2, p1, q1))
        .min(point_segment_dist2(q2, p1, q1))
}

fn orient(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether two 2-D segments properly cross (touching and collinear cases are left to the
/// endpoint distances, which are then 0).
fn segments_cross_2d(p1: &[f64; 2], q1: &[f64; 2], p2: &[f64; 2], q2: &[f64; 2]) -> bool {
    let d1 = orient(p2, q2, p1);
    let d2 = orient(p2, q2, q1);
    let d3 = orient(p1, q1, p2);
    let d4 = orient(p1, q1, q2);
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

/// An axis-aligned bounding box in `D` dimensions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Aabb<const D: usize> {
    pub min: [f64; D],
    pub max: [f64; D],
}

impl<const D: usize> Aabb<D> {
    /// The box of the segment `[a, b]` grown by `r`.
    #[inline]
    pub fn of_capsule(a: &[f64; D], b: &[f64; D], r: f64) -> Self {
        let mut min = [0.0; D];
        let mut max = [0.0; D];
        for i in 0..D {
            min[i] = a[i].min(b[i]) - r;
            max[i] = a[i].max(b[i]) + r;
        }
        Self { min, max }
    }

    /// Whether the two closed boxes overlap.
    #[inline]
    pub fn overlaps(&self, other: &Self) -> bool {
        (0..D).all(|i| self.min[i] <= other.max[i] && other.min[i] <= self.max[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_and_segment_distances() {
        assert_eq!(point_box_dist2(&[3.0, 0.5], &[0.0, 0.0], &[1.0, 1.0]), 4.0);
        assert_eq!(point_box_dist2(&[0.5, 0.5], &[0.0, 0.0], &[1.0, 1.0]), 0.0);
        assert_eq!(
            point_segment_dist2(&[0.5, 1.0], &[0.0, 0.0], &[1.0, 0.0]),
            1.0
        );
        assert_eq!(
            point_segment_dist2(&[2.0, 0.0], &[0.0, 0.0], &[1.0, 0.0]),
            1.0
        );
        assert_eq!(
            point_segment_dist2(&[2.0, 0.0], &[0.0, 0.0], &[0.0, 0.0]),
            4.0
        );
    }

    #[test]
    fn slab_test() {
        let (min, max) = ([1.0, 1.0], [2.0, 2.0]);
        assert!(segment_hits_box(&[0.0, 0.0], &[3.0, 3.0], &min, &max));
        assert!(!segment_hits_box(&[0.0, 0.0], &[3.0, 0.5], &min, &max));
        assert!(segment_hits_box(&[1.5, 0.0], &[1.5, 3.0], &min, &max));
        assert!(!segment_hits_box(&[0.0, 0.0], &[0.9, 0.9], &min, &max));
        // touching a corner counts
        assert!(segment_hits_box(&[0.0, 2.0], &[1.0, 2.0], &min, &max));
    }

    #[test]
    fn rounded_box() {
        let (min, max) = ([1.0, 1.0], [2.0, 2.0]);
        // passes a corner at distance sqrt(0.5) ~ 0.707
        let (a, b) = ([0.0, 3.0], [3.0, 6.0]);
        assert!(!capsule_hits_box2(&a, &b, 0.5, &min, &max));
        let (a, b) = ([2.5, 0.0], [2.5, 3.0]);
        assert!(capsule_hits_box2(&a, &b, 0.5, &min, &max));
        assert!(!capsule_hits_box2(&a, &b, 0.49, &min, &max));
        let (a, b) = ([0.0, 3.0], [3.0, 3.0]);
        assert!(!capsule_hits_box2(
            &[2.4, 2.4],
            &[2.4, 2.4],
            0.5,
            &min,
            &max
        ));
        assert!(capsule_hits_box2(&[2.3, 2.3], &[2.3, 2.3], 0.5, &min, &max));
        assert!(!capsule_hits_box2(&a, &b, 0.9, &min, &max));
        assert!(capsule_hits_box2(&a, &b, 1.0, &min, &max));
    }

    #[test]
    fn segment_segment() {
        assert_eq!(
            segment_segment_dist2_2d(&[0.0, 0.0], &[2.0, 2.0], &[0.0, 2.0], &[2.0, 0.0]),
            0.0
        );
        assert_eq!(
            segment_segment_dist2_2d(&[0.0, 0.0], &[1.0, 0.0], &[0.0, 1.0], &[1.0, 1.0]),
            1.0
        );
        assert_eq!(
            segment_segment_dist2_2d(&[0.0, 0.0], &[1.0, 0.0], &[1.0, 0.0], &[1.0, 1.0]),
            0.0
        );
    }
}
