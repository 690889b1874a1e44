//! Helpers shared by the integration tests.

use prm_trajectory::{JointTrajectory, Limits};

/// Relative float slack allowed on limits.
pub const SLACK: f64 = 1e-9;

/// `|a - b| <= tol * max(1, scale)`.
pub fn close(a: f64, b: f64, tol: f64, scale: f64) -> bool {
    (a - b).abs() <= tol * scale.abs().max(1.0)
}

/// Samples `traj` every millisecond (and at its end) and asserts no joint ever exceeds its
/// velocity or acceleration limit beyond [`SLACK`].
pub fn assert_limits_1khz(traj: &JointTrajectory, limits: &[Limits]) {
    let n = (traj.duration() * 1000.0).ceil() as usize;
    for k in 0..=n {
        let t = (traj.start_time() + k as f64 * 1e-3).min(traj.end_time());
        let s = traj.sample(t);
        for j in 0..traj.dof() {
            let l = limits[j % limits.len()];
            assert!(
                s.velocity[j].abs() <= l.vmax * (1.0 + SLACK),
                "joint {j} velocity {} > {} at t = {t}",
                s.velocity[j],
                l.vmax
            );
            assert!(
                s.acceleration[j].abs() <= l.amax * (1.0 + SLACK),
                "joint {j} acceleration {} > {} at t = {t}",
                s.acceleration[j],
                l.amax
            );
        }
    }
    // The analytic extrema agree.
    for (j, e) in traj.extrema().iter().enumerate() {
        let l = limits[j % limits.len()];
        assert!(e.velocity.abs_max() <= l.vmax * (1.0 + SLACK));
        assert!(e.acceleration.abs_max() <= l.amax * (1.0 + SLACK));
    }
}

/// Euclidean distance from `p` to the polyline through `path`.
pub fn distance_to_polyline(p: &[f64], path: &[Vec<f64>]) -> f64 {
    if path.len() == 1 {
        return dist(p, &path[0]);
    }
    path.windows(2)
        .map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let ab: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
            let len2: f64 = ab.iter().map(|x| x * x).sum();
            let f = if len2 > 0.0 {
                (p.iter()
                    .zip(a)
                    .zip(&ab)
                    .map(|((pi, ai), d)| (pi - ai) * d)
                    .sum::<f64>()
                    / len2)
                    .clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q: Vec<f64> = a.iter().zip(&ab).map(|(ai, d)| ai + f * d).collect();
            dist(p, &q)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Euclidean distance.
pub fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}
