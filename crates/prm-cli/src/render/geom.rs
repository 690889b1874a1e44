//! Small 2-D geometry helpers: world-to-pixel views, clipping, and polygon approximations of
//! circles and capsules.

/// A point `[x, y]`.
pub type P = [f64; 2];

/// An axis-aligned rectangle in pixel coordinates (y grows downwards).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl Rect {
    /// A rectangle from its corners.
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Self {
        Rect { x0, y0, x1, y1 }
    }

    /// Width (never negative).
    pub fn width(&self) -> f64 {
        (self.x1 - self.x0).max(0.0)
    }

    /// Height (never negative).
    pub fn height(&self) -> f64 {
        (self.y1 - self.y0).max(0.0)
    }

    /// The rectangle shrunk by `d` on every side (never inverted).
    pub fn inset(&self, d: f64) -> Rect {
        let cx = (self.x0 + self.x1) / 2.0;
        let cy = (self.y0 + self.y1) / 2.0;
        Rect {
            x0: (self.x0 + d).min(cx),
            y0: (self.y0 + d).min(cy),
            x1: (self.x1 - d).max(cx),
            y1: (self.y1 - d).max(cy),
        }
    }

    /// Whether `p` is inside (borders included).
    pub fn contains(&self, p: P) -> bool {
        p[0] >= self.x0 && p[0] <= self.x1 && p[1] >= self.y0 && p[1] <= self.y1
    }

    /// The four corners, clockwise on screen from the top left.
    pub fn corners(&self) -> Vec<P> {
        vec![
            [self.x0, self.y0],
            [self.x1, self.y0],
            [self.x1, self.y1],
            [self.x0, self.y1],
        ]
    }
}

/// Whether both coordinates are finite.
pub fn finite(p: P) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Maps a world rectangle into a pixel rectangle, centred, with the world y axis pointing up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Pixels per world unit along x.
    pub scale: f64,
    /// Pixels per world unit along y.
    pub scale_y: f64,
    /// World x at the left of the frame.
    wx0: f64,
    /// World y at the top of the frame.
    wy1: f64,
    /// Pixel rectangle the world bounds occupy.
    pub frame: Rect,
}

impl View {
    /// A view that fits world `[min, max]` into `area` with one scale for both axes (aspect
    /// kept).
    ///
    /// Degenerate world rectangles (zero width or height) are padded to a unit extent.
    pub fn fit(min: P, max: P, area: Rect) -> View {
        Self::fit_axes(min, max, area, true)
    }

    /// Like [`View::fit`]; with `keep_aspect = false` each axis is stretched to fill `area`.
    pub fn fit_axes(min: P, max: P, area: Rect, keep_aspect: bool) -> View {
        let pad = |lo: f64, hi: f64| {
            if hi - lo > 0.0 {
                (lo, hi)
            } else {
                (lo - 0.5, hi + 0.5)
            }
        };
        let (x0, x1) = pad(min[0], max[0]);
        let (y0, y1) = pad(min[1], max[1]);
        let sx = area.width().max(1.0) / (x1 - x0);
        let sy = area.height().max(1.0) / (y1 - y0);
        let (sx, sy) = if keep_aspect {
            let s = sx.min(sy);
            (s, s)
        } else {
            (sx, sy)
        };
        let w = (x1 - x0) * sx;
        let h = (y1 - y0) * sy;
        let left = area.x0 + (area.width() - w) / 2.0;
        let top = area.y0 + (area.height() - h) / 2.0;
        View {
            scale: sx,
            scale_y: sy,
            wx0: x0,
            wy1: y1,
            frame: Rect::new(left, top, left + w, top + h),
        }
    }

    /// World point to pixel point.
    pub fn to_px(self, p: P) -> P {
        [
            self.frame.x0 + (p[0] - self.wx0) * self.scale,
            self.frame.y0 + (self.wy1 - p[1]) * self.scale_y,
        ]
    }

    /// A world length to pixels (x scale).
    pub fn len_px(self, l: f64) -> f64 {
        l * self.scale
    }
}

/// Clips segment `a`–`b` to `r` (Liang–Barsky); `None` when nothing is left.
pub fn clip_segment(a: P, b: P, r: &Rect) -> Option<(P, P)> {
    if !finite(a) || !finite(b) {
        return None;
    }
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a[0] - r.x0),
        (dx, r.x1 - a[0]),
        (-dy, a[1] - r.y0),
        (dy, r.y1 - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    Some((
        [a[0] + t0 * dx, a[1] + t0 * dy],
        [a[0] + t1 * dx, a[1] + t1 * dy],
    ))
}

/// Clips a polyline to `r`, splitting it where it leaves the rectangle or has a non-finite
/// point. Pieces have at least two points.
pub fn clip_polyline(points: &[P], r: &Rect) -> Vec<Vec<P>> {
    let mut pieces: Vec<Vec<P>> = Vec::new();
    let mut current: Vec<P> = Vec::new();
    for w in points.windows(2) {
        match clip_segment(w[0], w[1], r) {
            Some((a, b)) => {
                let joined = current.last().is_some_and(|&l| l == a);
                if !joined {
                    if current.len() >= 2 {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.clear();
                    current.push(a);
                }
                current.push(b);
            }
            None => {
                if current.len() >= 2 {
                    pieces.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() >= 2 {
        pieces.push(current);
    }
    pieces
}

/// Clips a polygon to `r` (Sutherland–Hodgman); fewer than three points means nothing is left.
pub fn clip_polygon(points: &[P], r: &Rect) -> Vec<P> {
    if points.iter().any(|&p| !finite(p)) {
        return Vec::new();
    }
    let mut poly: Vec<P> = points.to_vec();
    // Each edge: inside test and intersection with the boundary line.
    type Inside = fn(P, &Rect) -> bool;
    type Cut = fn(P, P, &Rect) -> P;
    let edges: [(Inside, Cut); 4] = [
        (|p, r| p[0] >= r.x0, |a, b, r| lerp_x(a, b, r.x0)),
        (|p, r| p[0] <= r.x1, |a, b, r| lerp_x(a, b, r.x1)),
        (|p, r| p[1] >= r.y0, |a, b, r| lerp_y(a, b, r.y0)),
        (|p, r| p[1] <= r.y1, |a, b, r| lerp_y(a, b, r.y1)),
    ];
    for (inside, cut) in edges {
        if poly.is_empty() {
            break;
        }
        let input = std::mem::take(&mut poly);
        let mut prev = input[input.len() - 1];
        for &cur in &input {
            let (ci, pi) = (inside(cur, r), inside(prev, r));
            if ci {
                if !pi {
                    poly.push(cut(prev, cur, r));
                }
                poly.push(cur);
            } else if pi {
                poly.push(cut(prev, cur, r));
            }
            prev = cur;
        }
    }
    if poly.len() < 3 { Vec::new() } else { poly }
}

fn lerp_x(a: P, b: P, x: f64) -> P {
    let t = if b[0] != a[0] {
        (x - a[0]) / (b[0] - a[0])
    } else {
        0.0
    };
    [x, a[1] + t * (b[1] - a[1])]
}

fn lerp_y(a: P, b: P, y: f64) -> P {
    let t = if b[1] != a[1] {
        (y - a[1]) / (b[1] - a[1])
    } else {
        0.0
    };
    [a[0] + t * (b[0] - a[0]), y]
}

/// A regular polygon approximating a circle.
pub fn circle_polygon(c: P, r: f64, n: usize) -> Vec<P> {
    let n = n.max(8);
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

/// A polygon approximating the capsule (stadium) of radius `r` around segment `a`–`b`.
pub fn capsule_polygon(a: P, b: P, r: f64) -> Vec<P> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    let base = if len > 0.0 { dy.atan2(dx) } else { 0.0 };
    let half = std::f64::consts::FRAC_PI_2;
    let steps = 10;
    let mut out = Vec::with_capacity(2 * (steps + 1));
    // Around b from -90° to +90°, then around a from +90° to +270°.
    for (c, start) in [(b, base - half), (a, base + half)] {
        for i in 0..=steps {
            let ang = start + std::f64::consts::PI * i as f64 / steps as f64;
            out.push([c[0] + r * ang.cos(), c[1] + r * ang.sin()]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_keeps_aspect_and_flips_y() {
        let v = View::fit([0.0, 0.0], [2.0, 1.0], Rect::new(0.0, 0.0, 200.0, 200.0));
        assert_eq!(v.scale, 100.0);
        assert_eq!(v.to_px([0.0, 1.0]), [0.0, 50.0]);
        assert_eq!(v.to_px([2.0, 0.0]), [200.0, 150.0]);
        assert_eq!(v.frame, Rect::new(0.0, 50.0, 200.0, 150.0));
    }

    #[test]
    fn view_stretches_when_asked() {
        let v = View::fit_axes(
            [0.0, 0.0],
            [2.0, 1.0],
            Rect::new(0.0, 0.0, 200.0, 100.0 * 4.0),
            false,
        );
        assert_eq!(v.to_px([2.0, 0.0]), [200.0, 400.0]);
        assert_eq!(v.to_px([0.0, 1.0]), [0.0, 0.0]);
    }

    #[test]
    fn view_pads_degenerate_world() {
        let v = View::fit([1.0, 1.0], [1.0, 1.0], Rect::new(0.0, 0.0, 100.0, 100.0));
        assert!(v.scale.is_finite() && v.scale > 0.0);
        assert_eq!(v.to_px([1.0, 1.0]), [50.0, 50.0]);
    }

    #[test]
    fn segment_clipping() {
        let r = Rect::new(0.0, 0.0, 10.0, 10.0);
        assert_eq!(
            clip_segment([-5.0, 5.0], [15.0, 5.0], &r),
            Some(([0.0, 5.0], [10.0, 5.0]))
        );
        assert_eq!(clip_segment([-5.0, -5.0], [-1.0, 20.0], &r), None);
        assert_eq!(clip_segment([f64::NAN, 0.0], [1.0, 1.0], &r), None);
    }

    #[test]
    fn polyline_clipping_splits() {
        let r = Rect::new(0.0, 0.0, 10.0, 10.0);
        let pieces = clip_polyline(
            &[[1.0, 1.0], [5.0, 1.0], [5.0, 20.0], [6.0, 20.0], [6.0, 1.0]],
            &r,
        );
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0], vec![[1.0, 1.0], [5.0, 1.0], [5.0, 10.0]]);
    }

    #[test]
    fn polygon_clipping() {
        let r = Rect::new(0.0, 0.0, 10.0, 10.0);
        let clipped = clip_polygon(&[[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]], &r);
        assert_eq!(clipped.len(), 4);
        for p in clipped {
            assert!(r.contains(p));
        }
        assert!(clip_polygon(&[[20.0, 20.0], [30.0, 20.0], [30.0, 30.0]], &r).is_empty());
    }

    #[test]
    fn capsule_has_expected_extent() {
        let poly = capsule_polygon([0.0, 0.0], [2.0, 0.0], 0.5);
        let max_x = poly.iter().map(|p| p[0]).fold(f64::MIN, f64::max);
        let min_x = poly.iter().map(|p| p[0]).fold(f64::MAX, f64::min);
        assert!((max_x - 2.5).abs() < 1e-9 && (min_x + 0.5).abs() < 1e-9);
    }
}
