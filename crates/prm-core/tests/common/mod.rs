//! Toy scenes for the integration tests: a point robot among open axis-aligned boxes and open
//! discs, with an exact local planner, an independent dense checker, and a toy workspace map.
#![allow(dead_code)]

use prm_core::{
    ConfigSpace, LocalPlanner, MotionCheck, PlanningContext, ValidityChecker, Workspace,
};

/// An open axis-aligned box `(min, max)` in the plane.
#[derive(Clone, Copy, Debug)]
pub struct Aabb {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

/// An open disc.
#[derive(Clone, Copy, Debug)]
pub struct Disc {
    pub center: [f64; 2],
    pub radius: f64,
}

/// Obstacles for a 2-D point robot.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    pub boxes: Vec<Aabb>,
    pub discs: Vec<Disc>,
}

impl Scene {
    /// A vertical wall at `4.5 < x < 5.5` with a gap `gap_lo < y < gap_hi`, in `[0, 10]²`.
    pub fn wall_with_gap(gap_lo: f64, gap_hi: f64) -> Self {
        Scene {
            boxes: vec![
                Aabb {
                    min: [4.5, -1.0],
                    max: [5.5, gap_lo],
                },
                Aabb {
                    min: [4.5, gap_hi],
                    max: [5.5, 11.0],
                },
            ],
            discs: vec![],
        }
    }

    /// Whether the point is free.
    pub fn free(&self, q: &[f64]) -> bool {
        let (x, y) = (q[0], q[1]);
        !self
            .boxes
            .iter()
            .any(|b| x > b.min[0] && x < b.max[0] && y > b.min[1] && y < b.max[1])
            && !self
                .discs
                .iter()
                .any(|d| (x - d.center[0]).hypot(y - d.center[1]) < d.radius)
    }

    /// Exact: whether the open segment `a`-`b` avoids every obstacle.
    pub fn segment_free(&self, a: &[f64], b: &[f64]) -> bool {
        self.boxes.iter().all(|bx| !segment_hits_box(a, b, bx))
            && self.discs.iter().all(|d| !segment_hits_disc(a, b, d))
    }

    /// Independent dense check: uniform steps of at most `step`.
    pub fn dense_free(&self, a: &[f64], b: &[f64], step: f64) -> bool {
        let d = (a[0] - b[0]).hypot(a[1] - b[1]);
        let n = ((d / step).ceil() as usize).max(1);
        (0..=n).all(|i| {
            let t = i as f64 / n as f64;
            self.free(&[a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])])
        })
    }
}

pub fn segment_hits_box(a: &[f64], b: &[f64], bx: &Aabb) -> bool {
    // Liang-Barsky clip against the closed box, then test the chord's midpoint for the
    // open interior (a chord through an interior point has an interior midpoint).
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..2 {
        let d = b[k] - a[k];
        if d.abs() < 1e-300 {
            if a[k] < bx.min[k] || a[k] > bx.max[k] {
                return false;
            }
        } else {
            let (mut lo, mut hi) = ((bx.min[k] - a[k]) / d, (bx.max[k] - a[k]) / d);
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
    let t = 0.5 * (t0 + t1);
    let (x, y) = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
    x > bx.min[0] && x < bx.max[0] && y > bx.min[1] && y < bx.max[1]
}

pub fn segment_hits_disc(a: &[f64], b: &[f64], d: &Disc) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((d.center[0] - a[0]) * dx + (d.center[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (x, y) = (a[0] + t * dx, a[1] + t * dy);
    (x - d.center[0]).hypot(y - d.center[1]) < d.radius
}

impl ValidityChecker for Scene {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.free(q)
    }
}

/// The exact local planner of a [`Scene`].
pub struct Exact<'a>(pub &'a Scene);

impl LocalPlanner for Exact<'_> {
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        if self.0.free(b) && self.0.segment_free(a, b) {
            MotionCheck::Valid
        } else {
            MotionCheck::Invalid { last_valid: 0.0 }
        }
    }
}

/// The exact local planner of a [`Scene`] whose deadline-aware checks give out after a
/// budget: the first `budget` calls of `check_motion_until` answer, the later ones act as if
/// their deadline had interrupted them (`None`), so a test can stop a query or smoothing at a
/// chosen motion without timing anything.
pub struct Budgeted<'a> {
    pub exact: Exact<'a>,
    pub budget: usize,
    pub calls: std::sync::atomic::AtomicUsize,
    /// The motions asked for, in the order asked.
    pub motions: std::sync::Mutex<Vec<(Vec<f64>, Vec<f64>)>>,
}

impl<'a> Budgeted<'a> {
    pub fn new(scene: &'a Scene, budget: usize) -> Self {
        Self {
            exact: Exact(scene),
            budget,
            calls: Default::default(),
            motions: Default::default(),
        }
    }

    /// Calls of `check_motion_until` so far (answered or not).
    pub fn calls(&self) -> usize {
        self.calls.load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl LocalPlanner for Budgeted<'_> {
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        self.exact.check_motion(a, b)
    }

    fn check_motion_until(
        &self,
        a: &[f64],
        b: &[f64],
        _deadline: std::time::Instant,
    ) -> Option<MotionCheck> {
        let n = self
            .calls
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if let Ok(mut m) = self.motions.lock() {
            m.push((a.to_vec(), b.to_vec()));
        }
        (n < self.budget).then(|| self.exact.check_motion(a, b))
    }
}

/// A deadline that never comes during a test (for [`Budgeted`]).
pub fn far_deadline() -> std::time::Instant {
    std::time::Instant::now() + std::time::Duration::from_secs(3600)
}

/// Reference points of a planar two-link arm with unit links: the elbow and the tip.
pub struct TwoLink;

impl Workspace for TwoLink {
    fn point_dim(&self) -> usize {
        2
    }
    fn point_count(&self) -> usize {
        2
    }
    fn reference_points(&self, q: &[f64], out: &mut [f64]) {
        let (a, b) = (q[0], q[0] + q[1]);
        out[0] = a.cos();
        out[1] = a.sin();
        out[2] = out[0] + b.cos();
        out[3] = out[1] + b.sin();
    }
}

/// The square `[0, 10]²` at resolution `res`.
pub fn square(res: f64) -> ConfigSpace {
    ConfigSpace::new(vec![[0.0, 10.0], [0.0, 10.0]], res).unwrap()
}

pub fn ctx<'a>(
    space: &'a ConfigSpace,
    scene: &'a Scene,
    local: &'a dyn LocalPlanner,
) -> PlanningContext<'a> {
    PlanningContext {
        space,
        checker: scene,
        local_planner: local,
        workspace: Some(&TwoLink),
    }
}

/// A context of `checker` and `local` without a workspace.
pub fn plain_ctx<'a>(
    space: &'a ConfigSpace,
    checker: &'a dyn ValidityChecker,
    local: &'a dyn LocalPlanner,
) -> PlanningContext<'a> {
    PlanningContext {
        space,
        checker,
        local_planner: local,
        workspace: None,
    }
}

/// Exact shortest path length for a point among open axis-aligned boxes (no discs), by a
/// visibility graph over the box corners and Dijkstra.
pub fn visibility_shortest(scene: &Scene, start: [f64; 2], goal: [f64; 2]) -> Option<f64> {
    let mut pts = vec![start, goal];
    for b in &scene.boxes {
        for c in [
            [b.min[0], b.min[1]],
            [b.min[0], b.max[1]],
            [b.max[0], b.min[1]],
            [b.max[0], b.max[1]],
        ] {
            if scene.free(&c) {
                pts.push(c);
            }
        }
    }
    let n = pts.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    for _ in 0..n {
        let u = (0..n)
            .filter(|&i| !done[i])
            .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))?;
        if dist[u].is_infinite() {
            return None;
        }
        if u == 1 {
            return Some(dist[1]);
        }
        done[u] = true;
        for v in 0..n {
            if !done[v] && scene.segment_free(&pts[u], &pts[v]) {
                let d = dist[u] + (pts[u][0] - pts[v][0]).hypot(pts[u][1] - pts[v][1]);
                if d < dist[v] {
                    dist[v] = d;
                }
            }
        }
    }
    None
}
