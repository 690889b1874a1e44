//! Trajectories through via points (textbook §5.6.2): one polynomial, cubic splines,
//! piecewise cubics and quintics with given or heuristic via velocities, and LSPB with
//! parabolic blends at the via points.

use crate::cubic::cubic_coefficients;
use crate::error::{TrajectoryError, finite, positive};
use crate::piecewise::Piecewise;
use crate::profile::Profile;
use crate::quintic::{Endpoint, quintic_coefficients};

/// The most points accepted by [`ViaPoints::polynomial`]: beyond that a single polynomial
/// (degree points + 3) is too ill-conditioned to be useful.
pub const MAX_POLYNOMIAL_POINTS: usize = 10;

/// The piecewise polynomial of `spans` if the given end velocities and accelerations and
/// every coefficient are finite: times very close together (or huge values) make a
/// segment's coefficients overflow, which would give NaN positions.
fn finite_spans(
    velocities: &[f64],
    accelerations: &[f64],
    spans: Vec<(f64, f64, Vec<f64>)>,
) -> Result<Piecewise, TrajectoryError> {
    for &v in velocities {
        finite("velocities", v)?;
    }
    for &a in accelerations {
        finite("accelerations", a)?;
    }
    for (_, _, c) in &spans {
        if let Some(&bad) = c.iter().find(|c| !c.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                field: "coefficient",
                value: bad,
            });
        }
    }
    Ok(Piecewise::from_spans(spans))
}

/// Via points `q_0 … q_n` of one joint, reached at strictly increasing times `t_0 … t_n`.
///
/// # Examples
/// ```
/// use prm_trajectory::{Profile, SplineEnds, ViaPoints};
/// let via = ViaPoints::new(vec![0.0, 1.0, 2.5, 4.0], vec![0.0, 30.0, 10.0, 50.0])?;
/// let spline = via.cubic_spline(SplineEnds::Clamped { v0: 0.0, vf: 0.0 })?;
/// assert!((spline.sample(2.5).position - 10.0).abs() < 1e-12);
/// let poly = via.polynomial(0.0, 0.0, 0.0, 0.0)?; // the chapter's 6th-order idea, generalised
/// assert!((poly.sample(1.0).position - 30.0).abs() < 1e-9);
/// let lspb = via.lspb(400.0)?; // passes near, not through, the interior points
/// assert!(lspb.deviations().iter().all(|d| *d < 5.0));
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ViaPoints {
    times: Vec<f64>,
    positions: Vec<f64>,
}

/// End conditions of a cubic spline.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SplineEnds {
    /// Given end velocities.
    Clamped {
        /// Velocity at the first point.
        v0: f64,
        /// Velocity at the last point.
        vf: f64,
    },
    /// Zero acceleration at both ends.
    Natural,
}

impl Default for SplineEnds {
    /// Clamped at rest.
    fn default() -> Self {
        SplineEnds::Clamped { v0: 0.0, vf: 0.0 }
    }
}

/// An LSPB through via points: the profile plus how near it passes each interior point.
#[derive(Debug, Clone, PartialEq)]
pub struct ViaLspb {
    profile: Piecewise,
    deviations: Vec<f64>,
    blend_times: Vec<f64>,
}

impl ViaLspb {
    /// The time law.
    pub fn profile(&self) -> &Piecewise {
        &self.profile
    }

    /// The time law, by value.
    pub fn into_profile(self) -> Piecewise {
        self.profile
    }

    /// `|q(t_k) - q_k|` for every interior point `k = 1 … n-1` (the blend cuts the corner).
    pub fn deviations(&self) -> &[f64] {
        &self.deviations
    }

    /// The largest deviation (0 with fewer than three points).
    pub fn max_deviation(&self) -> f64 {
        self.deviations.iter().copied().fold(0.0, f64::max)
    }

    /// Blend durations at every point `0 … n` (the first and last blend start and end at rest).
    pub fn blend_times(&self) -> &[f64] {
        &self.blend_times
    }
}

/// Solves the tridiagonal system `lower[i] x[i-1] + diag[i] x[i] + upper[i] x[i+1] = rhs[i]`.
fn thomas(lower: &[f64], diag: &[f64], upper: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    c[0] = upper[0] / diag[0];
    d[0] = rhs[0] / diag[0];
    for i in 1..n {
        let m = diag[i] - lower[i] * c[i - 1];
        c[i] = upper[i] / m;
        d[i] = (rhs[i] - lower[i] * d[i - 1]) / m;
    }
    let mut x = vec![0.0; n];
    x[n - 1] = d[n - 1];
    for i in (0..n - 1).rev() {
        x[i] = d[i] - c[i] * x[i + 1];
    }
    x
}

impl ViaPoints {
    /// Via points at `times` with `positions` (one joint).
    ///
    /// Exact repeats (same time, same position) are merged.
    ///
    /// # Errors
    /// [`TrajectoryError::DimensionMismatch`] when the lists differ in length,
    /// [`TrajectoryError::TooFewPoints`] when they are empty, [`TrajectoryError::NonFinite`],
    /// and [`TrajectoryError::TimesNotIncreasing`].
    pub fn new(times: Vec<f64>, positions: Vec<f64>) -> Result<Self, TrajectoryError> {
        if times.len() != positions.len() {
            return Err(TrajectoryError::DimensionMismatch {
                field: "positions",
                expected: times.len(),
                found: positions.len(),
            });
        }
        if times.is_empty() {
            return Err(TrajectoryError::TooFewPoints {
                found: 0,
                needed: 1,
            });
        }
        let (mut t, mut q) = (
            Vec::with_capacity(times.len()),
            Vec::with_capacity(times.len()),
        );
        for (i, (&ti, &qi)) in times.iter().zip(&positions).enumerate() {
            finite("time", ti)?;
            finite("position", qi)?;
            if let (Some(&tp), Some(&qp)) = (t.last(), q.last()) {
                if ti == tp && qi == qp {
                    continue;
                }
                if ti <= tp {
                    return Err(TrajectoryError::TimesNotIncreasing {
                        index: i,
                        previous: tp,
                        time: ti,
                    });
                }
            }
            t.push(ti);
            q.push(qi);
        }
        Ok(ViaPoints {
            times: t,
            positions: q,
        })
    }

    /// The times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The positions.
    pub fn positions(&self) -> &[f64] {
        &self.positions
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false (a `ViaPoints` has at least one point).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    fn constant(&self) -> Piecewise {
        Piecewise::constant(self.positions[0], self.times[0])
    }

    fn check_len(&self, field: &'static str, v: &[f64]) -> Result<(), TrajectoryError> {
        if v.len() != self.len() {
            return Err(TrajectoryError::DimensionMismatch {
                field,
                expected: self.len(),
                found: v.len(),
            });
        }
        for &x in v {
            finite(field, x)?;
        }
        Ok(())
    }

    /// Velocities at every point by the usual heuristic: `v0` and `vf` at the ends; at an
    /// interior point the mean of the adjacent slopes when they share a sign, else zero.
    pub fn heuristic_velocities(&self, v0: f64, vf: f64) -> Vec<f64> {
        let n = self.len();
        let mut v = vec![0.0; n];
        let slope = |i: usize| {
            (self.positions[i + 1] - self.positions[i]) / (self.times[i + 1] - self.times[i])
        };
        for (i, vi) in v.iter_mut().enumerate().take(n.saturating_sub(1)).skip(1) {
            let (a, b) = (slope(i - 1), slope(i));
            if a * b > 0.0 {
                *vi = 0.5 * (a + b);
            }
        }
        v[0] = v0;
        if n > 1 {
            v[n - 1] = vf;
        }
        v
    }

    /// One polynomial through all points, with velocity and acceleration given at both ends
    /// (degree `points + 3`; the textbook's sixth-order example for three points).
    ///
    /// # Errors
    /// [`TrajectoryError::IllConditioned`] for more than [`MAX_POLYNOMIAL_POINTS`] points (or
    /// a numerically singular system), [`TrajectoryError::NonFinite`].
    pub fn polynomial(
        &self,
        v0: f64,
        a0: f64,
        vf: f64,
        af: f64,
    ) -> Result<Piecewise, TrajectoryError> {
        for (f, v) in [("v0", v0), ("a0", a0), ("vf", vf), ("af", af)] {
            finite(f, v)?;
        }
        let m = self.len();
        if m > MAX_POLYNOMIAL_POINTS {
            return Err(TrajectoryError::IllConditioned {
                points: m,
                max: MAX_POLYNOMIAL_POINTS,
            });
        }
        if m == 1 {
            return Ok(self.constant());
        }
        let t0 = self.times[0];
        let big_t = self.times[m - 1] - t0;
        // q(u) = Σ c_k u^k in normalised time u = (t - t0) / T. The start conditions fix
        // c0, c1, c2 exactly; the other m + 1 coefficients solve the remaining conditions.
        let fixed = [self.positions[0], v0 * big_t, 0.5 * a0 * big_t * big_t];
        let n = m + 1; // unknowns c3 ..= c(m+3)
        let deriv = |u: f64, i: usize, k: usize| -> f64 {
            if i < k {
                return 0.0;
            }
            let f: f64 = (0..k).map(|j| (i - j) as f64).product();
            f * u.powi((i - k) as i32)
        };
        let known = |u: f64, k: usize| -> f64 {
            fixed
                .iter()
                .enumerate()
                .map(|(i, c)| c * deriv(u, i, k))
                .sum()
        };
        let mut rows: Vec<Vec<f64>> = Vec::with_capacity(n);
        let mut rhs = Vec::with_capacity(n);
        for (t, q) in self.times.iter().zip(&self.positions).skip(1) {
            let u = (t - t0) / big_t;
            rows.push((3..n + 3).map(|i| deriv(u, i, 0)).collect());
            rhs.push(q - known(u, 0));
        }
        for (k, v) in [(1, vf * big_t), (2, af * big_t * big_t)] {
            rows.push((3..n + 3).map(|i| deriv(1.0, i, k)).collect());
            rhs.push(v - known(1.0, k));
        }
        let ill = TrajectoryError::IllConditioned {
            points: m,
            max: MAX_POLYNOMIAL_POINTS,
        };
        // Gaussian elimination with partial pivoting.
        let scale = rows.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        for col in 0..n {
            let piv = (col..n)
                .max_by(|&a, &b| rows[a][col].abs().total_cmp(&rows[b][col].abs()))
                .unwrap_or(col);
            let pivot = rows[piv][col].abs();
            if pivot.is_nan() || pivot <= 1e-13 * scale {
                return Err(ill);
            }
            rows.swap(col, piv);
            rhs.swap(col, piv);
            for r in col + 1..n {
                let f = rows[r][col] / rows[col][col];
                if f != 0.0 {
                    let (top, bottom) = rows.split_at_mut(r);
                    for (x, p) in bottom[0][col..].iter_mut().zip(&top[col][col..]) {
                        *x -= f * p;
                    }
                    rhs[r] -= f * rhs[col];
                }
            }
        }
        let mut x = vec![0.0; n];
        for r in (0..n).rev() {
            let s: f64 = (r + 1..n).map(|c| rows[r][c] * x[c]).sum();
            x[r] = (rhs[r] - s) / rows[r][r];
        }
        let x: Vec<f64> = fixed.iter().copied().chain(x).collect();
        // Back to local time τ = t - t0.
        let coeffs: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(k, c)| c / big_t.powi(k as i32))
            .collect();
        if coeffs.iter().any(|c| !c.is_finite()) {
            return Err(ill);
        }
        let p = Piecewise::from_pieces(t0, vec![(big_t, coeffs)]);
        // Refuse when rounding has visibly spoiled the interpolation conditions.
        let scale = self.positions.iter().fold(0.0f64, |a, q| a.max(q.abs()))
            + (v0.abs() + vf.abs()) * big_t
            + (a0.abs() + af.abs()) * big_t * big_t;
        let tol = 1e-9 * scale.max(1e-300);
        let s0 = p.sample(t0);
        let sf = p.sample(t0 + big_t);
        let bad = self
            .times
            .iter()
            .zip(&self.positions)
            .any(|(t, q)| (p.sample(*t).position - q).abs() > tol)
            || (s0.velocity - v0).abs() * big_t > tol
            || (sf.velocity - vf).abs() * big_t > tol
            || (s0.acceleration - a0).abs() * big_t * big_t > tol
            || (sf.acceleration - af).abs() * big_t * big_t > tol;
        if bad {
            return Err(ill);
        }
        Ok(p)
    }

    /// The C² cubic spline through all points (continuous position, velocity and
    /// acceleration), clamped or natural at the ends.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] for non-finite end velocities.
    ///
    /// # Complexity
    /// O(n) (a tridiagonal solve).
    pub fn cubic_spline(&self, ends: SplineEnds) -> Result<Piecewise, TrajectoryError> {
        if let SplineEnds::Clamped { v0, vf } = ends {
            finite("v0", v0)?;
            finite("vf", vf)?;
        }
        let n = self.len();
        if n == 1 {
            return Ok(self.constant());
        }
        let h: Vec<f64> = self.times.windows(2).map(|w| w[1] - w[0]).collect();
        let d: Vec<f64> = self.positions.windows(2).map(|w| w[1] - w[0]).collect();
        let (mut lo, mut di, mut up, mut rhs) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in 1..n - 1 {
            lo[i] = 1.0 / h[i - 1];
            di[i] = 2.0 * (1.0 / h[i - 1] + 1.0 / h[i]);
            up[i] = 1.0 / h[i];
            rhs[i] = 3.0 * (d[i - 1] / (h[i - 1] * h[i - 1]) + d[i] / (h[i] * h[i]));
        }
        match ends {
            SplineEnds::Clamped { v0, vf } => {
                di[0] = 1.0;
                rhs[0] = v0;
                di[n - 1] = 1.0;
                rhs[n - 1] = vf;
            }
            SplineEnds::Natural => {
                di[0] = 2.0;
                up[0] = 1.0;
                rhs[0] = 3.0 * d[0] / h[0];
                lo[n - 1] = 1.0;
                di[n - 1] = 2.0;
                rhs[n - 1] = 3.0 * d[n - 2] / h[n - 2];
            }
        }
        let v = thomas(&lo, &di, &up, &rhs);
        self.cubic(&v)
    }

    /// Piecewise cubics (Hermite segments) with the given velocity at every point
    /// (C¹: continuous position and velocity). See [`ViaPoints::heuristic_velocities`].
    ///
    /// # Errors
    /// [`TrajectoryError::DimensionMismatch`] unless there is one velocity per point,
    /// [`TrajectoryError::NonFinite`].
    pub fn cubic(&self, velocities: &[f64]) -> Result<Piecewise, TrajectoryError> {
        self.check_len("velocities", velocities)?;
        if self.len() == 1 {
            return Ok(self.constant());
        }
        let pieces = (0..self.len() - 1)
            .map(|i| {
                let h = self.times[i + 1] - self.times[i];
                let c = cubic_coefficients(
                    self.positions[i],
                    velocities[i],
                    self.positions[i + 1],
                    velocities[i + 1],
                    h,
                );
                (self.times[i], self.times[i + 1], c.to_vec())
            })
            .collect();
        finite_spans(velocities, &[], pieces)
    }

    /// Piecewise quintics with the given velocity and acceleration at every point
    /// (C²: continuous position, velocity and acceleration).
    ///
    /// # Errors
    /// As [`ViaPoints::cubic`], for both lists.
    pub fn quintic(
        &self,
        velocities: &[f64],
        accelerations: &[f64],
    ) -> Result<Piecewise, TrajectoryError> {
        self.check_len("velocities", velocities)?;
        self.check_len("accelerations", accelerations)?;
        if self.len() == 1 {
            return Ok(self.constant());
        }
        let pieces = (0..self.len() - 1)
            .map(|i| {
                let h = self.times[i + 1] - self.times[i];
                let s = Endpoint::new(self.positions[i], velocities[i], accelerations[i]);
                let e = Endpoint::new(
                    self.positions[i + 1],
                    velocities[i + 1],
                    accelerations[i + 1],
                );
                (
                    self.times[i],
                    self.times[i + 1],
                    quintic_coefficients(&s, &e, h).to_vec(),
                )
            })
            .collect();
        finite_spans(velocities, accelerations, pieces)
    }

    /// LSPB through the via points: linear segments joined by parabolic blends of
    /// acceleration magnitude `acceleration`, starting and ending at rest. The first and last
    /// points are reached exactly; interior points are passed near, not through (see
    /// [`ViaLspb::deviations`]).
    ///
    /// # Errors
    /// [`TrajectoryError::NotPositive`], and [`TrajectoryError::AccelerationTooLow`] (with the
    /// smallest acceleration that works) when the blends do not fit in the segments.
    pub fn lspb(&self, acceleration: f64) -> Result<ViaLspb, TrajectoryError> {
        positive("acceleration", acceleration)?;
        let n = self.len();
        if n == 1 {
            return Ok(ViaLspb {
                profile: self.constant(),
                deviations: Vec::new(),
                blend_times: vec![0.0],
            });
        }
        if let Some(r) = self.lspb_with(acceleration) {
            return Ok(r);
        }
        // Find the smallest acceleration that works (feasibility is monotone in it).
        let mut hi = acceleration;
        let mut found = false;
        for _ in 0..200 {
            hi *= 2.0;
            if !hi.is_finite() {
                break;
            }
            if self.lspb_with(hi).is_some() {
                found = true;
                break;
            }
        }
        let min = if found {
            let mut lo = acceleration;
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if self.lspb_with(mid).is_some() {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            hi
        } else {
            f64::INFINITY
        };
        Err(TrajectoryError::AccelerationTooLow { acceleration, min })
    }

    fn lspb_with(&self, a: f64) -> Option<ViaLspb> {
        let n = self.len() - 1; // segments
        let (t, q) = (&self.times, &self.positions);
        let td: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        if n == 1 {
            let l = crate::Lspb::with_acceleration(q[0], q[1], t[0], t[1], a).ok()?;
            let tb = l.blend_time();
            return Some(ViaLspb {
                profile: l.into(),
                deviations: Vec::new(),
                blend_times: vec![tb, tb],
            });
        }
        let sgn = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        let mut v = vec![0.0; n]; // linear segment velocities
        let mut tb = vec![0.0; n + 1];
        let mut acc = vec![0.0; n + 1];
        // First segment.
        let d0 = q[1] - q[0];
        acc[0] = sgn(d0) * a;
        let disc0 = td[0] * td[0] - 2.0 * d0.abs() / a;
        if disc0 < 0.0 {
            return None;
        }
        tb[0] = td[0] - disc0.sqrt();
        v[0] = d0 / (td[0] - 0.5 * tb[0]);
        // Last segment.
        let dn = q[n] - q[n - 1];
        acc[n] = -sgn(dn) * a;
        let discn = td[n - 1] * td[n - 1] - 2.0 * dn.abs() / a;
        if discn < 0.0 {
            return None;
        }
        tb[n] = td[n - 1] - discn.sqrt();
        v[n - 1] = dn / (td[n - 1] - 0.5 * tb[n]);
        for i in 1..n - 1 {
            v[i] = (q[i + 1] - q[i]) / td[i];
        }
        for k in 1..n {
            let dv = v[k] - v[k - 1];
            acc[k] = sgn(dv) * a;
            tb[k] = dv.abs() / a;
        }
        // Linear durations must not be negative.
        for i in 0..n {
            let first = if i == 0 { tb[0] } else { 0.5 * tb[i] };
            let last = if i == n - 1 { tb[n] } else { 0.5 * tb[i + 1] };
            if td[i] - first - last < -1e-12 * td[i] {
                return None;
            }
        }
        // Line i passes through (t_i, q_i) for i >= 1 and through (t_1, q_1) for i = 0.
        let line = |i: usize, time: f64| {
            if i == 0 {
                q[1] + v[0] * (time - t[1])
            } else {
                q[i] + v[i] * (time - t[i])
            }
        };
        let mut spans = vec![(t[0], t[0] + tb[0], vec![q[0], 0.0, 0.5 * acc[0]])];
        for i in 0..n {
            let start = if i == 0 {
                t[0] + tb[0]
            } else {
                t[i] + 0.5 * tb[i]
            };
            let end = if i + 1 < n {
                t[i + 1] - 0.5 * tb[i + 1]
            } else {
                t[n] - tb[n]
            };
            spans.push((start, end.max(start), vec![line(i, start), v[i]]));
            if i + 1 < n {
                let bs = t[i + 1] - 0.5 * tb[i + 1];
                let be = t[i + 1] + 0.5 * tb[i + 1];
                spans.push((bs, be, vec![line(i, bs), v[i], 0.5 * acc[i + 1]]));
            }
        }
        let fs = t[n] - tb[n];
        spans.push((fs, t[n], vec![line(n - 1, fs), v[n - 1], 0.5 * acc[n]]));
        let profile = Piecewise::from_spans(spans);
        let deviations = (1..n)
            .map(|k| (profile.sample(t[k]).position - q[k]).abs())
            .collect();
        Some(ViaLspb {
            profile,
            deviations,
            blend_times: tb,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn via() -> ViaPoints {
        ViaPoints::new(vec![0.0, 1.0, 2.5, 4.0], vec![0.0, 30.0, 10.0, 50.0]).unwrap()
    }

    #[test]
    fn sixth_order_example() {
        let v = ViaPoints::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 3.0]).unwrap();
        let p = v.polynomial(0.0, 0.0, 0.0, 0.0).unwrap();
        assert_eq!(p.pieces()[0].coefficients.len(), 7);
        for (t, q) in [(0.0, 0.0), (1.0, 1.0), (2.0, 3.0)] {
            assert!((p.sample(t).position - q).abs() < 1e-12);
        }
        let s = p.sample(2.0);
        assert!(s.velocity.abs() < 1e-12 && s.acceleration.abs() < 1e-11);
        let many = ViaPoints::new((0..12).map(f64::from).collect(), vec![0.0; 12]).unwrap();
        assert!(matches!(
            many.polynomial(0.0, 0.0, 0.0, 0.0),
            Err(TrajectoryError::IllConditioned { points: 12, .. })
        ));
    }

    #[test]
    fn spline_is_c2() {
        for ends in [
            SplineEnds::Natural,
            SplineEnds::Clamped { v0: 1.0, vf: -2.0 },
        ] {
            let s = via().cubic_spline(ends).unwrap();
            for k in 1..3 {
                let t = via().times()[k];
                let (a, b) = (s.sample(t - 1e-9), s.sample(t + 1e-9));
                assert!((a.acceleration - b.acceleration).abs() < 1e-5);
                assert!((s.sample(t).position - via().positions()[k]).abs() < 1e-12);
            }
        }
        let n = via().cubic_spline(SplineEnds::Natural).unwrap();
        assert!(n.sample(0.0).acceleration.abs() < 1e-12);
        assert!(n.sample(4.0).acceleration.abs() < 1e-9);
    }

    #[test]
    fn heuristic() {
        let v = via().heuristic_velocities(0.0, 0.0);
        assert_eq!(v, vec![0.0, 0.0, 0.0, 0.0]);
        let m = ViaPoints::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 3.0]).unwrap();
        assert_eq!(m.heuristic_velocities(0.0, 0.0), vec![0.0, 1.5, 0.0]);
    }

    #[test]
    fn lspb_via() {
        let l = via().lspb(400.0).unwrap();
        let p = l.profile();
        assert!((p.sample(4.0).position - 50.0).abs() < 1e-9);
        assert!(p.sample(4.0).velocity.abs() < 1e-9);
        assert_eq!(l.deviations().len(), 2);
        assert!(l.max_deviation() > 0.0);
        let e = via().lspb(10.0).unwrap_err();
        match e {
            TrajectoryError::AccelerationTooLow { min, .. } => {
                assert!(min > 10.0);
                assert!(via().lspb(min).is_ok());
            }
            other => panic!("{other}"),
        }
    }

    #[test]
    fn degenerate() {
        let one = ViaPoints::new(vec![1.0], vec![2.0]).unwrap();
        assert_eq!(one.lspb(1.0).unwrap().profile().sample(5.0).position, 2.0);
        assert_eq!(
            one.cubic_spline(SplineEnds::Natural).unwrap().duration(),
            0.0
        );
        let rep = ViaPoints::new(vec![0.0, 1.0, 1.0, 2.0], vec![0.0, 1.0, 1.0, 1.0]).unwrap();
        assert_eq!(rep.len(), 3);
        assert!(rep.lspb(100.0).is_ok());
        assert!(ViaPoints::new(vec![0.0, 1.0, 1.0], vec![0.0, 1.0, 2.0]).is_err());
    }

    /// Times so close that a segment's coefficients overflow: an error, never NaN positions.
    #[test]
    fn overflowing_segments_are_errors() {
        let v = ViaPoints::new(vec![0.0, 1e-200, 1.0], vec![0.0, 1.0, 2.0]).unwrap();
        let vel = v.heuristic_velocities(0.0, 0.0);
        assert!(matches!(
            v.cubic(&vel),
            Err(TrajectoryError::NonFinite { .. })
        ));
        let acc = vec![0.0; 3];
        assert!(matches!(
            v.quintic(&vel, &acc),
            Err(TrajectoryError::NonFinite { .. })
        ));
        assert!(v.cubic_spline(SplineEnds::Natural).is_err());
        // close but representable: fine, and exact at the points
        let ok = ViaPoints::new(vec![0.0, 1e-3, 1.0], vec![0.0, 1.0, 2.0]).unwrap();
        let p = ok.cubic(&ok.heuristic_velocities(0.0, 0.0)).unwrap();
        assert!((p.sample(1e-3).position - 1.0).abs() < 1e-9);
    }
}
