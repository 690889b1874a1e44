//! Trajectories through via points (textbook §5.6.2): one polynomial, cubic splines,
//! piecewise cubics and quintics with given or heuristic via velocities, and LSPB with
//! parabolic blends at the via points.

use crate::cubic::cubic_coefficients;
use crate::error::{TrajectoryError, finite, positive, sound};
use crate::piecewise::Piecewise;
use crate::profile::Profile;
use crate::quintic::{Endpoint, quintic_coefficients};

/// The most points accepted by [`ViaPoints::polynomial`]: beyond that a single polynomial
/// (degree points + 3) is too ill-conditioned to be useful. Fewer points can be
/// ill-conditioned too, depending on the data ([`TrajectoryError::IllConditioned`]).
pub const MAX_POLYNOMIAL_POINTS: usize = 10;

/// The piecewise polynomial of `spans` if the given end velocities and accelerations and
/// every coefficient are finite, and if it is continuous (position and velocity) and ends
/// at `end` = `(q, v)` to rounding: times very close together (or huge values) make a
/// segment's coefficients overflow, which would give NaN positions, or lose the end
/// conditions. `scales` are the positions and velocities involved. The result ends exactly
/// at the last span's end in `end` (with acceleration `end_acceleration`, if given).
fn finite_spans(
    velocities: &[f64],
    accelerations: &[f64],
    spans: Vec<(f64, f64, Vec<f64>)>,
    end: (f64, f64),
    end_acceleration: Option<f64>,
    scales: (f64, f64),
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
    let tf = spans.last().map_or(0.0, |s| s.1);
    let law = Piecewise::from_spans(spans);
    sound(&law, end, scales)?;
    Ok(law.ending_at(tf, end.0, end.1, end_acceleration))
}

/// The largest magnitude of `values`.
fn abs_max(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |m, x| m.max(x.abs()))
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
#[cfg_attr(feature = "serde", serde(try_from = "RawViaPoints"))]
pub struct ViaPoints {
    times: Vec<f64>,
    positions: Vec<f64>,
}

/// [`ViaPoints`] as stored, checked by [`ViaPoints::new`] when read (serde).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawViaPoints {
    times: Vec<f64>,
    positions: Vec<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawViaPoints> for ViaPoints {
    type Error = TrajectoryError;

    fn try_from(raw: RawViaPoints) -> Result<Self, TrajectoryError> {
        ViaPoints::new(raw.times, raw.positions)
    }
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
        Piecewise::held(self.positions[0], self.times[0])
    }

    /// The law of a single point, held at rest: every end condition given must be 0.
    fn at_rest(&self, given: &[(&'static str, f64)]) -> Result<Piecewise, TrajectoryError> {
        match given.iter().find(|(_, v)| *v != 0.0) {
            Some(&(field, value)) => Err(TrajectoryError::SinglePointMoving { field, value }),
            None => Ok(self.constant()),
        }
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
    /// Solved as a Hermite interpolation in Newton form (divided differences) for the
    /// displacement from the first point, so that the result does not depend on a constant
    /// offset of the positions and is not spoiled by the conditioning of the monomial
    /// system. The law has one piece per interval between points, each the same polynomial
    /// expanded at the interval's start.
    ///
    /// # Errors
    /// [`TrajectoryError::TooManyPoints`] for more than [`MAX_POLYNOMIAL_POINTS`] points,
    /// [`TrajectoryError::IllConditioned`] when rounding would miss a point or an end
    /// condition by more than 1e-9 of the values,
    /// [`TrajectoryError::NonFinite`] (also for coefficients that overflow),
    /// [`TrajectoryError::SinglePointMoving`] for one point with an end condition not 0.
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
            return Err(TrajectoryError::TooManyPoints {
                points: m,
                max: MAX_POLYNOMIAL_POINTS,
            });
        }
        if m == 1 {
            return self.at_rest(&[("v0", v0), ("a0", a0), ("vf", vf), ("af", af)]);
        }
        let t0 = self.times[0];
        let tf = self.times[m - 1];
        let big_t = tf - t0;
        // Hermite interpolation in Newton form, solved for the displacement from the first
        // position (so a constant offset changes nothing but the positions' rounding): the
        // nodes are the times, with the first and the last taken three times (position,
        // velocity, acceleration). Divided differences need only differences of nearby
        // times, exact in f64, where the monomial system in normalised time lost 4e-9 of the
        // velocity and 2e-8 of the acceleration to its conditioning.
        let q0 = self.positions[0];
        let mut nodes = vec![t0, t0];
        nodes.extend(self.times.iter().copied());
        nodes.extend([tf, tf]);
        let value = |i: usize| -> f64 {
            match i {
                0 | 1 => 0.0,
                _ if i >= m + 2 => self.positions[m - 1] - q0,
                _ => self.positions[i - 2] - q0,
            }
        };
        let big_n = nodes.len();
        let mut dd: Vec<f64> = (0..big_n).map(value).collect();
        let mut newton = vec![dd[0]];
        for k in 1..big_n {
            // dd[i] holds f[z_i, ..., z_{i+k-1}]; replace it by f[z_i, ..., z_{i+k}]
            for i in 0..big_n - k {
                let (za, zb) = (nodes[i], nodes[i + k]);
                dd[i] = if za == zb {
                    // confluent: the derivative of order k over k! (only at the ends)
                    match (k, za == t0) {
                        (1, true) => v0,
                        (2, true) => 0.5 * a0,
                        (1, false) => vf,
                        (2, false) => 0.5 * af,
                        _ => f64::NAN,
                    }
                } else {
                    (dd[i + 1] - dd[i]) / (zb - za)
                };
            }
            newton.push(dd[0]);
        }
        // One piece per interval, each the Taylor expansion of the polynomial at its start
        // (the same polynomial, evaluated in a short local time): nested multiplication of
        // the Newton form, p = c0 + (x - z0)(c1 + (x - z1)(c2 + ...)), in powers of x - s.
        let taylor = |s: f64| -> Vec<f64> {
            let mut poly = vec![newton[big_n - 1]];
            for k in (0..big_n - 1).rev() {
                let shift = s - nodes[k];
                let mut next = vec![0.0; poly.len() + 1];
                for (i, c) in poly.iter().enumerate() {
                    next[i + 1] += c;
                    next[i] += shift * c;
                }
                next[0] += newton[k];
                poly = next;
            }
            poly[0] += q0;
            poly
        };
        let spans: Vec<(f64, f64, Vec<f64>)> = self
            .times
            .windows(2)
            .map(|w| (w[0], w[1], taylor(w[0])))
            .collect();
        if let Some(&bad) = spans.iter().flat_map(|s| &s.2).find(|c| !c.is_finite()) {
            return Err(TrajectoryError::NonFinite {
                field: "coefficient",
                value: bad,
            });
        }
        let p = Piecewise::from_spans(spans);
        // Refuse when rounding has visibly spoiled the interpolation conditions: each kind
        // of value against its own scale (at least 1), as every law of the crate meets its
        // conditions; a scale mixing them let a huge end acceleration hide missed points
        let q_scale = self.positions.iter().fold(1.0f64, |a, q| a.max(q.abs()));
        // the motion's own velocity and acceleration scales count too (positions over the
        // duration and its square): millisecond spacing or large positions give large
        // velocities whose rounding is not a miss
        let v_scale = v0.abs().max(vf.abs()).max(q_scale / big_t);
        let a_scale = a0.abs().max(af.abs()).max(q_scale / (big_t * big_t));
        let s0 = p.sample(t0);
        let sf = p.sample(tf);
        let miss = self
            .times
            .iter()
            .zip(&self.positions)
            .map(|(t, q)| (p.sample(*t).position - q).abs() / q_scale)
            .chain([
                (s0.velocity - v0).abs() / v_scale,
                (sf.velocity - vf).abs() / v_scale,
                (s0.acceleration - a0).abs() / a_scale,
                (sf.acceleration - af).abs() / a_scale,
            ])
            .fold(0.0, f64::max);
        if miss.is_nan() || miss > 1e-9 {
            return Err(TrajectoryError::IllConditioned { points: m, miss });
        }
        // the last point is met exactly, with the given end velocity and acceleration
        Ok(p.ending_at(tf, self.positions[m - 1], vf, Some(af)))
    }

    /// The C² cubic spline through all points (continuous position, velocity and
    /// acceleration), clamped or natural at the ends.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] for non-finite end velocities,
    /// [`TrajectoryError::SinglePointMoving`] for one point with a clamped velocity not 0,
    /// [`TrajectoryError::DurationTooLong`] for a segment whose cube overflows.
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
            return match ends {
                SplineEnds::Clamped { v0, vf } => self.at_rest(&[("v0", v0), ("vf", vf)]),
                SplineEnds::Natural => Ok(self.constant()),
            };
        }
        self.polynomial_spans(3)?;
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
    /// [`TrajectoryError::NonFinite`], [`TrajectoryError::SinglePointMoving`] for one point
    /// with a velocity not 0, [`TrajectoryError::DurationTooLong`] for a segment whose cube
    /// overflows.
    pub fn cubic(&self, velocities: &[f64]) -> Result<Piecewise, TrajectoryError> {
        self.check_len("velocities", velocities)?;
        if self.len() == 1 {
            return self.at_rest(&[("velocities[0]", velocities[0])]);
        }
        self.polynomial_spans(3)?;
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
        let n = self.len();
        finite_spans(
            velocities,
            &[],
            pieces,
            (self.positions[n - 1], velocities[n - 1]),
            None,
            self.scales(velocities, &[]),
        )
    }

    /// Checks that every segment between consecutive points is short enough for a
    /// polynomial whose coefficients divide by the `power`-th power of its duration.
    fn polynomial_spans(&self, power: i32) -> Result<(), TrajectoryError> {
        self.times
            .windows(2)
            .try_for_each(|w| crate::error::polynomial_duration(w[1] - w[0], power))
    }

    /// The positions and the velocities involved in the segments through these points with
    /// `velocities` and `accelerations` at the points, for the rounding checks: the largest
    /// position, and the largest velocity, slope or velocity change by an acceleration over a
    /// segment. (A segment whose own rounding exceeds 1e-9 of these, such as a huge velocity
    /// over a long segment, is refused rather than returned.)
    fn scales(&self, velocities: &[f64], accelerations: &[f64]) -> (f64, f64) {
        let h: Vec<f64> = self.times.windows(2).map(|w| w[1] - w[0]).collect();
        let slope = abs_max(
            self.positions
                .windows(2)
                .zip(&h)
                .map(|(w, d)| (w[1] - w[0]) / d),
        );
        let a_reach = abs_max(accelerations.iter().zip(&h).map(|(a, d)| a * d)).max(abs_max(
            accelerations.iter().skip(1).zip(&h).map(|(a, d)| a * d),
        ));
        (
            abs_max(self.positions.iter().copied()),
            abs_max(velocities.iter().copied()).max(slope).max(a_reach),
        )
    }

    /// Piecewise quintics with the given velocity and acceleration at every point
    /// (C²: continuous position, velocity and acceleration).
    ///
    /// # Errors
    /// As [`ViaPoints::cubic`], for both lists (the fifth power of a segment's duration for
    /// [`TrajectoryError::DurationTooLong`]).
    pub fn quintic(
        &self,
        velocities: &[f64],
        accelerations: &[f64],
    ) -> Result<Piecewise, TrajectoryError> {
        self.check_len("velocities", velocities)?;
        self.check_len("accelerations", accelerations)?;
        if self.len() == 1 {
            return self.at_rest(&[
                ("velocities[0]", velocities[0]),
                ("accelerations[0]", accelerations[0]),
            ]);
        }
        self.polynomial_spans(5)?;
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
        let n = self.len();
        finite_spans(
            velocities,
            accelerations,
            pieces,
            (self.positions[n - 1], velocities[n - 1]),
            Some(accelerations[n - 1]),
            self.scales(velocities, accelerations),
        )
    }

    /// LSPB through the via points: linear segments joined by parabolic blends of
    /// acceleration magnitude `acceleration`, starting and ending at rest. The first and last
    /// points are reached exactly; interior points are passed near, not through (see
    /// [`ViaLspb::deviations`]).
    ///
    /// # Errors
    /// [`TrajectoryError::NotPositive`]; [`TrajectoryError::AccelerationTooLow`] (with the
    /// smallest acceleration that works, always finite) when the blends do not fit in the
    /// segments; [`TrajectoryError::NoFeasibleAcceleration`] when not even the largest finite
    /// acceleration fits them (times too close together for the positions); and
    /// [`TrajectoryError::Discontinuity`] or [`TrajectoryError::Precision`] when the blends
    /// are too short for `f64` to represent them at these times.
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
        if n == 2 {
            // one segment: the point-to-point LSPB
            let (t, q) = (&self.times, &self.positions);
            let l = crate::Lspb::with_acceleration(q[0], q[1], t[0], t[1], acceleration)?;
            let tb = l.blend_time();
            return Ok(ViaLspb {
                profile: l.into(),
                deviations: Vec::new(),
                blend_times: vec![tb, tb],
            });
        }
        // the blends fit: the law, unless f64 cannot represent it at these times
        let finish = |r: ViaLspb| -> Result<ViaLspb, TrajectoryError> {
            let q_scale = abs_max(self.positions.iter().copied());
            let v_scale = abs_max(
                r.profile
                    .pieces()
                    .iter()
                    .map(|p| p.coefficients.get(1).copied().unwrap_or(0.0)),
            );
            sound(&r.profile, (self.positions[n - 1], 0.0), (q_scale, v_scale))?;
            let tf = self.times[n - 1];
            Ok(ViaLspb {
                profile: r.profile.ending_at(tf, self.positions[n - 1], 0.0, None),
                ..r
            })
        };
        if let Some(r) = self.lspb_with(acceleration) {
            return finish(r);
        }
        // The smallest acceleration that works (feasibility is monotone in it): double until
        // one works (at most ~2100 doublings span all of f64), then bisect.
        let mut lo = acceleration;
        let mut hi = acceleration;
        // the law at `hi`, the least acceleration found to fit so far
        let mut at_hi = loop {
            hi = (hi * 2.0).min(f64::MAX);
            if let Some(r) = self.lspb_with(hi) {
                break r;
            }
            if hi == f64::MAX {
                return Err(TrajectoryError::NoFeasibleAcceleration { acceleration });
            }
            lo = hi;
        };
        for _ in 0..200 {
            let mid = lo + 0.5 * (hi - lo);
            if mid <= lo || mid >= hi {
                break;
            }
            match self.lspb_with(mid) {
                Some(r) => (hi, at_hi) = (mid, r),
                None => lo = mid,
            }
        }
        // the least acceleration whose blends fit must also give a sound law, or the
        // answer is why it does not (larger accelerations only shorten the blends, which
        // f64 represents worse): a `min` that then fails is not offered
        finish(at_hi)?;
        Err(TrajectoryError::AccelerationTooLow {
            acceleration,
            min: hi,
        })
    }

    /// The LSPB through three or more points with blends of acceleration `a`, if the blends
    /// fit in the segments.
    fn lspb_with(&self, a: f64) -> Option<ViaLspb> {
        let n = self.len() - 1; // segments, at least 2
        let (t, q) = (&self.times, &self.positions);
        let td: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let sgn = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        let mut v = vec![0.0; n]; // linear segment velocities
        let mut tb = vec![0.0; n + 1];
        let mut acc = vec![0.0; n + 1];
        // First segment.
        let d0 = q[1] - q[0];
        acc[0] = sgn(d0) * a;
        let disc0 = td[0] * td[0] - 2.0 * d0.abs() / a;
        if disc0.is_nan() || disc0 < 0.0 {
            return None;
        }
        // td - sqrt(td² - 2|d|/a), without the cancellation for large accelerations
        tb[0] = 2.0 * d0.abs() / a / (td[0] + disc0.sqrt());
        v[0] = d0 / (td[0] - 0.5 * tb[0]);
        // Last segment.
        let dn = q[n] - q[n - 1];
        acc[n] = -sgn(dn) * a;
        let discn = td[n - 1] * td[n - 1] - 2.0 * dn.abs() / a;
        if discn.is_nan() || discn < 0.0 {
            return None;
        }
        tb[n] = 2.0 * dn.abs() / a / (td[n - 1] + discn.sqrt());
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
            let linear = td[i] - first - last;
            if linear.is_nan() || linear < -1e-12 * td[i] {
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
        // Blend k spans [bs_k, be_k] around t_k (from t_0, up to t_n at the ends), rounded
        // outwards so that it lasts at least tb_k: its acceleration dv / (be - bs) then
        // reaches the next velocity exactly at its end without exceeding `a`, even where
        // tb_k is below the rounding of t_k.
        let mut win: Vec<(f64, f64)> = (0..=n)
            .map(|k| {
                let (mut bs, mut be) = if k == 0 {
                    (t[0], t[0] + tb[0])
                } else if k == n {
                    (t[n] - tb[n], t[n])
                } else {
                    (t[k] - 0.5 * tb[k], t[k] + 0.5 * tb[k])
                };
                while be - bs < tb[k] {
                    if k > 0 {
                        bs = bs.next_down();
                    }
                    if k < n {
                        be = be.next_up();
                    }
                }
                (bs, be)
            })
            .collect();
        for k in 1..=n {
            win[k].0 = win[k].0.max(win[k - 1].1);
        }
        let blend_acc = |k: usize| {
            let dv = if k == 0 {
                v[0]
            } else if k == n {
                -v[n - 1]
            } else {
                v[k] - v[k - 1]
            };
            let d = win[k].1 - win[k].0;
            if d > 0.0 {
                (dv / d).clamp(-a, a)
            } else {
                acc[k]
            }
        };
        let mut spans = vec![(win[0].0, win[0].1, vec![q[0], 0.0, 0.5 * blend_acc(0)])];
        for i in 0..n {
            let (start, end) = (win[i].1, win[i + 1].0);
            spans.push((start, end.max(start), vec![line(i, start), v[i]]));
            let (bs, be) = win[i + 1];
            let acc = blend_acc(i + 1);
            if i + 1 == n {
                // the last blend is the parabola that arrives at rest at (t_n, q_n): where
                // its start moved by the rounding of t_n - tb_n (a large t_n), it meets the
                // line within what the velocity gives over that rounding, and the law
                // still arrives
                let d = be - bs;
                spans.push((bs, be, vec![q[n] + 0.5 * acc * d * d, -acc * d, 0.5 * acc]));
            } else {
                spans.push((bs, be, vec![line(i, bs), v[i], 0.5 * acc]));
            }
        }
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
        assert_eq!(
            many.polynomial(0.0, 0.0, 0.0, 0.0),
            Err(TrajectoryError::TooManyPoints {
                points: 12,
                max: MAX_POLYNOMIAL_POINTS
            })
        );
    }

    /// Fewer than the most points can be ill-conditioned too: the error says why (the
    /// rounding miss), not "use at most 10 points" to a user who gave 7.
    #[test]
    fn ill_conditioned_says_why() {
        // (seven points a second apart used to be refused here; the Newton form meets them)
        let v = ViaPoints::new(
            vec![0.0, 1e-3, 2e-3, 3e-3, 1.0],
            vec![0.0, 1.0, -1.0, 1.0, 0.0],
        )
        .unwrap();
        let e = v.polynomial(0.0, 0.0, 0.0, 0.0).unwrap_err();
        match e {
            TrajectoryError::IllConditioned { points: 5, miss } => {
                assert!(miss > 1e-9 && miss.is_finite(), "{miss}");
            }
            ref other => panic!("{other}"),
        }
        let text = e.to_string();
        assert!(text.contains("these 5 points") && text.contains("rounding would miss"));
        assert!(!text.contains("at most"), "{text}");
        assert!(
            TrajectoryError::IllConditioned {
                points: 3,
                miss: f64::INFINITY
            }
            .to_string()
            .contains("numerically singular")
        );
    }

    /// The least acceleration offered by `AccelerationTooLow` works; where none can (the
    /// blends would be too short for f64 at these times) the error says so instead.
    #[test]
    fn the_acceleration_offered_works() {
        let cases = [
            ViaPoints::new(
                vec![
                    -1.0948236238986233,
                    -0.53868198042151,
                    -0.5377894051522085,
                    3.899912440888891,
                    3.89991244652666,
                ],
                vec![
                    3.702793261099748,
                    0.6762284412957307,
                    -2.4602266810946443,
                    -9.931644460604865,
                    9349.734016877524,
                ],
            )
            .unwrap(),
            ViaPoints::new(vec![0.0, 1.0, 1.0 + 1e-9, 2.0], vec![0.0, 1.0, 2.0, 3.0]).unwrap(),
            ViaPoints::new(vec![0.0, 1.0, 2.0, 3.0], vec![0.0, 5.0, -5.0, 0.0]).unwrap(),
        ];
        for v in &cases {
            match v.lspb(1.0) {
                Ok(_) => {}
                Err(TrajectoryError::AccelerationTooLow { min, .. }) => {
                    assert!(v.lspb(min).is_ok(), "{v:?}: min {min}")
                }
                Err(e) => assert!(
                    matches!(
                        e,
                        TrajectoryError::Discontinuity { .. }
                            | TrajectoryError::Precision { .. }
                            | TrajectoryError::NoFeasibleAcceleration { .. }
                    ),
                    "{v:?}: {e}"
                ),
            }
        }
        assert!(matches!(
            cases[2].lspb(1.0),
            Err(TrajectoryError::AccelerationTooLow { .. })
        ));
    }

    /// A single point is held at rest: end conditions other than 0 are refused by every
    /// method, not dropped.
    #[test]
    fn a_single_point_stays_at_rest() {
        let v = ViaPoints::new(vec![1.0], vec![2.0]).unwrap();
        let moving = |r: Result<Piecewise, TrajectoryError>, field: &str| match r {
            Err(TrajectoryError::SinglePointMoving { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        };
        moving(v.polynomial(1.0, 0.0, 0.0, 0.0), "v0");
        moving(v.polynomial(0.0, 0.0, 0.0, -2.0), "af");
        moving(
            v.cubic_spline(SplineEnds::Clamped { v0: 0.0, vf: 3.0 }),
            "vf",
        );
        moving(v.cubic(&[0.5]), "velocities[0]");
        moving(v.quintic(&[0.0], &[1.0]), "accelerations[0]");
        for p in [
            v.polynomial(0.0, 0.0, 0.0, 0.0).unwrap(),
            v.cubic_spline(SplineEnds::Clamped { v0: 0.0, vf: 0.0 })
                .unwrap(),
            v.cubic_spline(SplineEnds::Natural).unwrap(),
            v.cubic(&[0.0]).unwrap(),
            v.quintic(&[0.0], &[0.0]).unwrap(),
        ] {
            assert_eq!(p.sample(1.0).position, 2.0);
            assert_eq!(p.sample(1.0).velocity, 0.0);
        }
    }

    /// A huge end acceleration or velocity does not loosen the check of the points: the
    /// polynomial meets every point to 1e-9, or is refused.
    #[test]
    fn large_end_conditions_do_not_hide_missed_points() {
        let v = ViaPoints::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 0.0]).unwrap();
        for big in [1e6, 1e10, 1e100, 1e300] {
            for (v0, a0, vf, af) in [
                (0.0, big, 0.0, 0.0),
                (big, 0.0, 0.0, 0.0),
                (0.0, 0.0, 0.0, -big),
            ] {
                match v.polynomial(v0, a0, vf, af) {
                    Ok(p) => {
                        for (t, q) in [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)] {
                            let at = p.sample(t).position;
                            assert!((at - q).abs() <= 1e-9, "{big}: q({t}) = {at}");
                        }
                    }
                    Err(e) => assert!(
                        matches!(
                            e,
                            TrajectoryError::IllConditioned { .. }
                                | TrajectoryError::NonFinite { .. }
                        ),
                        "{big}: {e}"
                    ),
                }
            }
        }
        // moderate ones are still met
        assert!(v.polynomial(0.0, 10.0, 0.0, -10.0).is_ok());
        // short times and large positions, whose velocities and accelerations are large
        // themselves, are not refused
        for (t, q) in [
            (vec![0.0, 0.01, 0.02, 0.03], vec![0.0, 1.0, 0.5, 0.0]),
            (vec![0.0, 1.0, 2.0, 3.0], vec![0.0, 1e5, 5e4, 0.0]),
            (vec![0.0, 1.0, 2.0], vec![0.0, 1e9, 0.0]),
        ] {
            let v = ViaPoints::new(t.clone(), q.clone()).unwrap();
            let p = v.polynomial(0.0, 0.0, 0.0, 0.0).unwrap();
            for (t, q) in t.iter().zip(&q) {
                assert!((p.sample(*t).position - q).abs() <= 1e-9 * q.abs().max(1.0));
            }
        }
    }

    /// Every via method ends exactly at the last point and time, with the given end velocity.
    #[test]
    fn ends_exactly() {
        let v = ViaPoints::new(vec![0.1, 0.2, 0.3], vec![0.1, 0.3, 0.7]).unwrap();
        let vel = v.heuristic_velocities(0.0, 0.25);
        let acc = [0.0, 0.0, -0.5];
        for (p, a) in [
            (v.polynomial(0.0, 0.0, 0.25, -0.5).unwrap(), Some(-0.5)),
            (
                v.cubic_spline(SplineEnds::Clamped { v0: 0.0, vf: 0.25 })
                    .unwrap(),
                None,
            ),
            (v.cubic(&vel).unwrap(), None),
            (v.quintic(&vel, &acc).unwrap(), Some(-0.5)),
        ] {
            assert_eq!(p.end_time(), 0.3);
            let s = p.sample(0.3);
            assert_eq!((s.position, s.velocity), (0.7, 0.25));
            if let Some(a) = a {
                assert_eq!(s.acceleration, a);
            }
        }
        let l = v.lspb(300.0).unwrap().into_profile();
        let s = l.sample(0.3);
        assert_eq!((l.end_time(), s.position, s.velocity), (0.3, 0.7, 0.0));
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

    /// The smallest acceleration reported is finite and works, also far below it; when no
    /// finite acceleration works the error says so instead of "at least inf".
    #[test]
    fn lspb_minimum_acceleration_is_finite() {
        for a in [1e-300, 1e-10, 10.0] {
            match via().lspb(a).unwrap_err() {
                TrajectoryError::AccelerationTooLow { min, .. } => {
                    assert!(min.is_finite() && min > a);
                    assert!(via().lspb(min).is_ok());
                    assert!(via().lspb(min * (1.0 - 1e-9)).is_err());
                }
                other => panic!("{other}"),
            }
        }
        let close = ViaPoints::new(vec![0.0, 1e-160, 2.5, 4.0], vec![0.0, 30.0, 10.0, 50.0]);
        assert_eq!(
            close.unwrap().lspb(1e308).unwrap_err(),
            TrajectoryError::NoFeasibleAcceleration {
                acceleration: 1e308
            }
        );
        let two = ViaPoints::new(vec![0.0, 1.0], vec![0.0, 1e308]).unwrap();
        assert_eq!(
            two.lspb(1.0).unwrap_err(),
            TrajectoryError::NoFeasibleAcceleration { acceleration: 1.0 }
        );
    }

    /// Blends shorter than the rounding of their times (`a = 1e308`, or `1e9` at t = 2.5)
    /// last at least their ideal time, so the law still starts and ends at rest, is
    /// continuous, and never exceeds `a` (it used to start at 30 and jump in velocity).
    #[test]
    fn lspb_blends_shorter_than_rounding() {
        for a in [1e308, 1e9] {
            let l = via().lspb(a).unwrap();
            let p = l.profile();
            assert_eq!(p.sample(0.0).velocity, 0.0);
            assert_eq!(
                (p.sample(4.0).position, p.sample(4.0).velocity),
                (50.0, 0.0)
            );
            assert!(p.extrema().acceleration.abs_max() <= a);
            sound(p, (50.0, 0.0), (50.0, 30.0)).unwrap();
        }
    }

    /// Realistic absolute times round the blend windows by up to a step of `f64` there: the
    /// law still starts and ends at rest at the end points, never accelerates harder than
    /// asked, and is the motion it is at t = 0 (it used to be refused at t0 = 1.7e9).
    #[test]
    fn lspb_at_large_start_times() {
        let at = |t0: f64| {
            ViaPoints::new(vec![t0, t0 + 1.0, t0 + 3.0], vec![0.0, 1.0, 0.5])
                .unwrap()
                .lspb(10.0)
        };
        let reference = at(0.0).unwrap();
        let vmax = reference.profile().extrema().velocity.abs_max();
        for t0 in [0.0, 1e6, 1.7e9, 1e12] {
            let l = at(t0).unwrap_or_else(|e| panic!("t0 = {t0}: {e}"));
            let p = l.profile();
            assert_eq!((p.start_time(), p.end_time()), (t0, t0 + 3.0));
            let (s, e) = (p.sample(t0), p.sample(t0 + 3.0));
            assert!(
                s.position.abs() <= 1e-9 && s.velocity.abs() <= 1e-9,
                "{s:?}"
            );
            assert!((e.position - 0.5).abs() <= 1e-9 && e.velocity.abs() <= 1e-9);
            let x = p.extrema();
            assert!(x.acceleration.abs_max() <= 10.0, "{t0}: {x:?}");
            let tick = (t0 + 3.0).next_up() - (t0 + 3.0);
            assert!(
                x.velocity.abs_max() <= vmax + 2e-9 + 20.0 * tick,
                "{t0}: {x:?}"
            );
            for (d, r) in l.deviations().iter().zip(reference.deviations()) {
                assert!((d - r).abs() <= 1e-9 + 2.0 * vmax * tick, "{d} against {r}");
            }
            for k in 0..=3000 {
                let t = t0 + 3.0 * f64::from(k) / 3000.0;
                let (got, want) = (p.sample(t), reference.profile().sample(t - t0));
                assert!(got.acceleration.abs() <= 10.0, "{t}: {got:?}");
                assert!(
                    (got.position - want.position).abs() <= 1e-9 + 2.0 * vmax * tick,
                    "{t}: {got:?} against {want:?}"
                );
            }
        }
    }

    /// Times and values so far apart that rounding ruins a segment (finite but wrong
    /// coefficients): an error, never a law that misses the via points.
    #[test]
    fn lost_conditions_are_errors() {
        let v = ViaPoints::new(vec![0.0, 1e-100, 1e100], vec![0.0, 1.0, 2.0]).unwrap();
        let vel = v.heuristic_velocities(0.0, 0.0);
        assert!(v.cubic(&vel).is_err());
        assert!(v.quintic(&vel, &[0.0; 3]).is_err());
        assert!(v.cubic_spline(SplineEnds::Natural).is_err());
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
