//! [`Piecewise`]: a piecewise polynomial time law, the common representation of every profile.

use crate::error::{TrajectoryError, finite};
use crate::profile::{Bounds, Extrema, JointState, Profile};

/// One polynomial piece, `q(t) = Σ c_k (τ - start)^k` for `τ = t - t0` in
/// `[start, start + duration]`, where `t0` is the law's [`start_time`](Profile::start_time).
///
/// Piece times are relative to the start of their law, so that the shape of a motion (its
/// durations, switch times and values as functions of `t - t0`) does not depend on how
/// finely `f64` resolves the absolute time `t0` (2.4e-7 s at t0 = 1.7e9).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Piece {
    /// Start of the piece, relative to the law's start time (`0` for the first piece).
    pub start: f64,
    /// Duration of the piece (`>= 0`).
    pub duration: f64,
    /// Coefficients in local time `τ - start`, lowest degree first.
    pub coefficients: Vec<f64>,
}

/// A piecewise polynomial in time: contiguous [`Piece`]s, each evaluated in its own local time
/// so that a large start time does not ruin conditioning.
///
/// The pieces are placed in time relative to the law's start `t0` (see [`Piece`]): sampling at
/// `t` evaluates the law at `t - t0`, and [`Profile::duration`] is the sum of the pieces'
/// durations, not the difference of two rounded absolute times. The end time is stored as
/// given (`tf` of the constructors), so the last sample is at exactly that time.
///
/// Every profile of this crate converts into a `Piecewise` (`From`), and a
/// [`JointTrajectory`](crate::JointTrajectory) holds one per joint.
///
/// # Examples
/// ```
/// use prm_trajectory::{Piecewise, Profile};
/// let p = Piecewise::constant(2.0, 5.0)?;
/// assert_eq!(p.duration(), 0.0);
/// assert_eq!(p.sample(7.0).position, 2.0);
/// # Ok::<(), prm_trajectory::TrajectoryError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawPiecewise"))]
pub struct Piecewise {
    /// Absolute start time `t0`.
    origin: f64,
    /// Absolute end time (`t0` plus the duration, rounded, or the `tf` asked for).
    end: f64,
    pieces: Vec<Piece>,
}

/// A [`Piecewise`] as stored, checked when read (serde): at least one piece, finite
/// values, durations of 0 or more, finite ends (start plus duration), and pieces in time
/// order (each starting no earlier than the previous one). `origin` is the absolute start
/// time and piece starts are relative to it; a law stored without `origin` (piece starts
/// in absolute time) is read with its first piece's start as the origin. Without `end`, the
/// end is the origin plus the duration; with it, the end must be there, to rounding
/// (`same_time`).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawPiecewise {
    #[serde(default)]
    origin: Option<f64>,
    #[serde(default)]
    end: Option<f64>,
    pieces: Vec<Piece>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawPiecewise> for Piecewise {
    type Error = String;

    fn try_from(raw: RawPiecewise) -> Result<Self, String> {
        let mut pieces = raw.pieces;
        if pieces.is_empty() {
            return Err("a piecewise law needs at least one piece".to_string());
        }
        for (i, p) in pieces.iter().enumerate() {
            let finite = p.start.is_finite()
                && p.duration.is_finite()
                && p.coefficients.iter().all(|c| c.is_finite());
            if !finite || p.duration < 0.0 {
                return Err(format!(
                    "piece {i} needs a finite start, a finite duration of 0 or more and finite coefficients"
                ));
            }
            let end = p.start + p.duration;
            if !end.is_finite() {
                return Err(format!(
                    "piece {i} ends at {} (its start {} plus its duration {}), which must be finite",
                    crate::error::Num(end),
                    crate::error::Num(p.start),
                    crate::error::Num(p.duration)
                ));
            }
            if let Some(next) = pieces.get(i + 1)
                && next.start < p.start
            {
                return Err(format!(
                    "piece {} starts at {}, before piece {i} ({})",
                    i + 1,
                    next.start,
                    p.start
                ));
            }
        }
        let origin = match raw.origin {
            Some(o) => {
                if !o.is_finite() || pieces[0].start != 0.0 {
                    return Err(format!(
                        "a law's origin must be finite and its first piece start at 0 (relative to it), got origin {} and first start {}",
                        crate::error::Num(o),
                        crate::error::Num(pieces[0].start)
                    ));
                }
                o
            }
            None => {
                let o = pieces[0].start;
                for p in &mut pieces {
                    p.start -= o;
                }
                o
            }
        };
        let last = &pieces[pieces.len() - 1];
        let duration = last.start + last.duration;
        let end = raw.end.unwrap_or(origin + duration);
        if !(end.is_finite() && end >= origin) {
            return Err(format!(
                "a law's end {} must be finite and no earlier than its origin {}",
                crate::error::Num(end),
                crate::error::Num(origin)
            ));
        }
        if !same_time(end, origin + duration) {
            return Err(format!(
                "a law's end {} must be where its pieces end, at {} (its origin {} plus their duration {})",
                crate::error::Num(end),
                crate::error::Num(origin + duration),
                crate::error::Num(origin),
                crate::error::Num(duration)
            ));
        }
        Ok(Piecewise {
            origin,
            end,
            pieces,
        })
    }
}

/// Whether the absolute times `a` and `b` are the same up to rounding: within 1e-9 of the
/// larger magnitude, plus 1e-9 s (a law's stored end against its origin plus its duration,
/// a trajectory's stored interval against its joints').
pub(crate) fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// Evaluates value and the first three derivatives of `c` at `x` (Horner).
pub(crate) fn eval(c: &[f64], x: f64) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (k, slot) in out.iter_mut().enumerate() {
        // k-th derivative: Σ_{i>=k} c_i i!/(i-k)! x^(i-k)
        let mut acc = 0.0;
        for i in (k..c.len()).rev() {
            let mut f = 1.0;
            for m in 0..k {
                f *= (i - m) as f64;
            }
            acc = acc * x + c[i] * f;
        }
        *slot = acc;
    }
    out
}

/// Coefficients of the derivative.
pub(crate) fn derivative(c: &[f64]) -> Vec<f64> {
    c.iter()
        .enumerate()
        .skip(1)
        .map(|(i, v)| v * i as f64)
        .collect()
}

fn value(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, v| acc * x + v)
}

/// Real roots of the polynomial `c` strictly inside `(lo, hi)`, ascending.
///
/// Recursive: the roots of `c` are separated by the roots of its derivative, and on each
/// monotone interval a sign change is bisected to full precision.
pub(crate) fn roots_in(c: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let mut n = c.len();
    while n > 0 && c[n - 1] == 0.0 {
        n -= 1;
    }
    let c = &c[..n];
    match n {
        0 | 1 => Vec::new(),
        2 => {
            let r = -c[0] / c[1];
            if r > lo && r < hi {
                vec![r]
            } else {
                Vec::new()
            }
        }
        _ => {
            let crit = roots_in(&derivative(c), lo, hi);
            let mut pts = Vec::with_capacity(crit.len() + 2);
            pts.push(lo);
            pts.extend(crit);
            pts.push(hi);
            let mut roots = Vec::new();
            for w in pts.windows(2) {
                let (mut a, mut b) = (w[0], w[1]);
                let (mut fa, fb) = (value(c, a), value(c, b));
                if fa == 0.0 || fb == 0.0 || (fa < 0.0) == (fb < 0.0) {
                    continue;
                }
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if m <= a || m >= b {
                        break;
                    }
                    let fm = value(c, m);
                    if (fm < 0.0) == (fa < 0.0) {
                        a = m;
                        fa = fm;
                    } else {
                        b = m;
                    }
                }
                roots.push(0.5 * (a + b));
            }
            roots
        }
    }
}

impl Piecewise {
    /// A profile that stays at `position` (zero duration, starting at `t0`).
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] when `position` or `t0` is not finite.
    pub fn constant(position: f64, t0: f64) -> Result<Self, TrajectoryError> {
        finite("position", position)?;
        finite("t0", t0)?;
        Ok(Piecewise::held(position, t0))
    }

    /// [`Piecewise::constant`] for values already checked to be finite.
    pub(crate) fn held(position: f64, t0: f64) -> Self {
        Piecewise {
            origin: t0,
            end: t0,
            pieces: vec![Piece {
                start: 0.0,
                duration: 0.0,
                coefficients: vec![position],
            }],
        }
    }

    /// Builds from `(duration, coefficients)` pairs placed end to end from `t0` (in time
    /// relative to `t0`: the durations are kept as given).
    ///
    /// Pieces of zero duration are dropped (unless all are, then the first is kept).
    pub(crate) fn from_pieces(t0: f64, pieces: Vec<(f64, Vec<f64>)>) -> Self {
        let mut out = Vec::with_capacity(pieces.len());
        let mut first = None;
        let mut t = 0.0;
        for (d, c) in pieces {
            if d > 0.0 {
                out.push(Piece {
                    start: t,
                    duration: d,
                    coefficients: c,
                });
                t += d;
            } else if first.is_none() {
                first = Some(c);
            }
        }
        if out.is_empty() {
            out.push(Piece {
                start: 0.0,
                duration: 0.0,
                coefficients: first.unwrap_or_else(|| vec![0.0]),
            });
        }
        Piecewise {
            origin: t0,
            end: t0 + t,
            pieces: out,
        }
    }

    /// Builds from `(start, end, coefficients)` spans with exact absolute break times
    /// (consecutive spans should share their boundary). Empty spans are dropped. The law
    /// starts at the first span's start and ends at exactly the last span's end.
    pub(crate) fn from_spans(spans: Vec<(f64, f64, Vec<f64>)>) -> Self {
        let t0 = spans.first().map_or(0.0, |s| s.0);
        let end = spans.iter().map(|s| s.1).fold(t0, f64::max);
        let mut out = Vec::with_capacity(spans.len());
        let mut first = None;
        for (a, b, c) in spans {
            if b > a {
                let (ra, rb) = (a - t0, b - t0);
                out.push(Piece {
                    start: ra,
                    duration: rb - ra,
                    coefficients: c,
                });
            } else if first.is_none() {
                first = Some(c);
            }
        }
        if out.is_empty() {
            out.push(Piece {
                start: 0.0,
                duration: 0.0,
                coefficients: first.unwrap_or_else(|| vec![0.0]),
            });
        }
        Piecewise {
            origin: t0,
            end,
            pieces: out,
        }
    }

    /// Builds a piecewise parabola from a start state and `(duration, acceleration)` phases.
    pub(crate) fn from_phases(t0: f64, q0: f64, v0: f64, phases: &[(f64, f64)]) -> Self {
        let (mut q, mut v) = (q0, v0);
        let mut pieces = Vec::with_capacity(phases.len());
        for &(d, a) in phases {
            pieces.push((d, vec![q, v, 0.5 * a]));
            if d > 0.0 {
                q += v * d + 0.5 * a * d * d;
                v += a * d;
            }
        }
        if pieces.iter().all(|p| p.0 <= 0.0) {
            return Piecewise::from_pieces(t0, vec![(0.0, vec![q0, v0])]);
        }
        Piecewise::from_pieces(t0, pieces)
    }

    /// The pieces, in time order (their starts relative to [`Profile::start_time`]).
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// The absolute start time of `piece` (one of [`Piecewise::pieces`]): the law's start
    /// time plus the piece's relative start.
    pub fn absolute_start(&self, piece: &Piece) -> f64 {
        self.origin + piece.start
    }

    /// The absolute times where one piece ends and the next begins (the zero-length piece
    /// that holds an exact final state is not a break).
    pub fn breaks(&self) -> Vec<f64> {
        self.pieces
            .iter()
            .skip(1)
            .filter(|p| p.duration > 0.0)
            .map(|p| self.origin + p.start)
            .collect()
    }

    /// The same law ending exactly at time `tf` in position `q` and velocity `v` (and
    /// acceleration `a`, else the last piece's own): the last piece is cut or stretched to
    /// end at `tf`, and a zero-length piece at `tf` holds the exact final state, so that
    /// sampling at or after `tf` returns the requested end rather than the rounded value of a
    /// polynomial. A law of zero duration is returned unchanged.
    ///
    /// When `tf` is the law's own end time, the law keeps its (relative) duration: nothing
    /// is stretched by the rounding of the absolute end time.
    ///
    /// Meant for laws already checked to meet `(q, v)` at `tf` to rounding.
    pub(crate) fn ending_at(mut self, tf: f64, q: f64, v: f64, a: Option<f64>) -> Self {
        if self.duration() <= 0.0 || tf.is_nan() || tf <= self.start_time() {
            return self;
        }
        let rel = if tf == self.end {
            self.duration()
        } else {
            tf - self.origin
        };
        while self.pieces.len() > 1 && self.pieces[self.pieces.len() - 1].duration == 0.0 {
            self.pieces.pop();
        }
        while self.pieces.len() > 1 && self.pieces[self.pieces.len() - 1].start >= rel {
            self.pieces.pop();
        }
        let n = self.pieces.len();
        let last = &mut self.pieces[n - 1];
        // (a piece that already ends there keeps its own duration: `rel - start` can differ
        // from it by the rounding of `start`, which matters for a short, hard piece)
        if last.start + last.duration != rel {
            last.duration = (rel - last.start).max(0.0);
        }
        let [_, _, left_a, left_j] = eval(&last.coefficients, last.duration);
        self.pieces.push(Piece {
            start: rel,
            duration: 0.0,
            coefficients: vec![q, v, 0.5 * a.unwrap_or(left_a), left_j / 6.0],
        });
        self.end = tf;
        self
    }

    /// The same law shifted by `dt` in time (its shape unchanged). It ends at its end time
    /// shifted, or where its pieces end when that carries the rounding of a larger time (a
    /// law from t = 1e12 shifted to 0 would otherwise end 5e-6 s after its pieces).
    ///
    /// # Errors
    /// [`TrajectoryError::NonFinite`] when `dt` is not finite, or when the shifted start or
    /// end time is not (a shift beyond the range of `f64`).
    ///
    /// # Examples
    /// ```
    /// use prm_trajectory::{Cubic, Piecewise, Profile};
    /// let p = Piecewise::from(Cubic::rest_to_rest(0.0, 1.0, 0.0, 2.0)?).shifted(3.0)?;
    /// assert_eq!((p.start_time(), p.end_time()), (3.0, 5.0));
    /// assert!(p.shifted(f64::NAN).is_err());
    /// # Ok::<(), prm_trajectory::TrajectoryError>(())
    /// ```
    pub fn shifted(mut self, dt: f64) -> Result<Self, TrajectoryError> {
        finite("dt", dt)?;
        let d = self.duration();
        self.origin = finite("the shifted start time", self.origin + dt)?;
        let end = self.end + dt;
        let end = if same_time(end, self.origin + d) {
            end
        } else {
            self.origin + d
        };
        self.end = finite("the shifted end time", end)?;
        Ok(self)
    }

    /// `offset + scale * self` (positions scaled and offset, derivatives scaled).
    pub(crate) fn affine(&self, offset: f64, scale: f64) -> Self {
        let mut out = self.clone();
        for p in &mut out.pieces {
            for c in &mut p.coefficients {
                *c *= scale;
            }
            if let Some(c0) = p.coefficients.first_mut() {
                *c0 += offset;
            }
        }
        out
    }

    /// The same law held constant (at its final state) until `end`, if `end` is later.
    pub(crate) fn extended_to(mut self, end: f64) -> Self {
        let tf = self.end_time();
        let rel = end - self.origin;
        if end > tf && end - tf <= 1e-9 * (1.0 + tf.abs()) {
            // A rounding gap: stretch the last piece rather than hold a different state.
            let n = self.pieces.len();
            if n > 1 && self.pieces[n - 1].duration == 0.0 {
                // keep the exact final state at the new end
                let prev_start = self.pieces[n - 2].start;
                let rel = rel.max(self.pieces[n - 1].start);
                self.pieces[n - 1].start = rel;
                self.pieces[n - 2].duration = rel - prev_start;
            } else {
                let last = &mut self.pieces[n - 1];
                last.duration = (rel - last.start).max(last.duration);
            }
            self.end = end;
        } else if end > tf {
            let s = self.sample(tf);
            let d = self.duration();
            self.pieces.push(Piece {
                start: d,
                duration: (rel - d).max(0.0),
                coefficients: vec![s.position],
            });
            if self.pieces[0].duration == 0.0 && self.pieces.len() > 1 {
                self.pieces.remove(0);
                let o = self.pieces[0].start;
                for p in &mut self.pieces {
                    p.start -= o;
                }
                self.origin += o;
            }
            self.end = end;
        }
        self
    }
}

impl Profile for Piecewise {
    fn start_time(&self) -> f64 {
        self.origin
    }

    /// The sum of the pieces' durations (in time relative to the start, not the difference
    /// of the rounded absolute end and start times).
    fn duration(&self) -> f64 {
        let last = &self.pieces[self.pieces.len() - 1];
        last.start + last.duration
    }

    fn end_time(&self) -> f64 {
        self.end
    }

    /// The state at `t`: the law at `t - t0`, the start state before `t0`, the final state
    /// from the end time on, and NaN in every field for a NaN time.
    fn sample(&self, t: f64) -> JointState<f64> {
        if t.is_nan() {
            return JointState {
                position: f64::NAN,
                velocity: f64::NAN,
                acceleration: f64::NAN,
                jerk: f64::NAN,
            };
        }
        let d = self.duration();
        let (piece, tau) = if t <= self.origin {
            (&self.pieces[0], 0.0)
        } else if t >= self.end {
            let p = &self.pieces[self.pieces.len() - 1];
            (p, p.duration)
        } else {
            let r = (t - self.origin).min(d);
            let i = self
                .pieces
                .partition_point(|p| p.start <= r)
                .saturating_sub(1);
            let p = &self.pieces[i];
            (p, (r - p.start).clamp(0.0, p.duration))
        };
        let [position, velocity, acceleration, jerk] = eval(&piece.coefficients, tau);
        JointState {
            position,
            velocity,
            acceleration,
            jerk,
        }
    }

    fn extrema(&self) -> Extrema {
        let mut bounds = [Bounds::EMPTY; 3];
        for p in &self.pieces {
            let mut c = p.coefficients.clone();
            for b in &mut bounds {
                let d = derivative(&c);
                b.include(value(&c, 0.0));
                b.include(value(&c, p.duration));
                for r in roots_in(&d, 0.0, p.duration) {
                    b.include(value(&c, r));
                }
                c = d;
            }
        }
        Extrema {
            position: bounds[0],
            velocity: bounds[1],
            acceleration: bounds[2],
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(feature = "serde")]
    #[test]
    fn stored_laws_are_checked_when_read() {
        use crate::{JointTrajectory, Limits, Synchronization, ViaPoints};
        let t = JointTrajectory::minimum_time(
            &[0.0, 1.0],
            &[2.0, -1.0],
            &[Limits::new(1.0, 2.0), Limits::new(2.0, 1.0)],
            Synchronization::Time,
        )
        .unwrap();
        let text = serde_json::to_string(&t).unwrap();
        assert_eq!(serde_json::from_str::<JointTrajectory>(&text).unwrap(), t);
        let law = t.joints()[0].clone();
        let text = serde_json::to_string(&law).unwrap();
        assert_eq!(
            serde_json::from_str::<super::Piecewise>(&text).unwrap(),
            law
        );
        for (bad, says) in [
            (r#"{"pieces":[]}"#, "at least one piece"),
            (
                r#"{"pieces":[{"start":0.0,"duration":-1.0,"coefficients":[1.0]}]}"#,
                "piece 0 needs",
            ),
            (
                r#"{"pieces":[{"start":2.0,"duration":1.0,"coefficients":[1.0]},{"start":0.0,"duration":1.0,"coefficients":[1.0]}]}"#,
                "piece 1 starts at 0, before piece 0",
            ),
            // every end is finite, also where start and duration are
            (
                r#"{"pieces":[{"start":0.0,"duration":1e308,"coefficients":[1.0]},{"start":1e308,"duration":1e308,"coefficients":[1.0]}]}"#,
                "piece 1 ends at inf (its start 1e308 plus its duration 1e308), which must be finite",
            ),
            (
                r#"{"pieces":[{"start":1.7e308,"duration":1.7e308,"coefficients":[1.0]}]}"#,
                "piece 0 ends at inf",
            ),
        ] {
            let e = serde_json::from_str::<super::Piecewise>(bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{bad}: {e}");
        }
        let joint = format!(r#"{{"joints":[{text}],"t0":0.0,"tf":99.0}}"#);
        let e = serde_json::from_str::<JointTrajectory>(&joint)
            .unwrap_err()
            .to_string();
        assert!(e.contains("not the stored [0, 99]"), "{e}");
        let e = serde_json::from_str::<JointTrajectory>(r#"{"joints":[],"t0":0.0,"tf":0.0}"#);
        assert!(e.is_err());
        for bad in [
            r#"{"times":[],"positions":[]}"#,
            r#"{"times":[0.0,1.0,2.0],"positions":[0.0]}"#,
            r#"{"times":[1.0,0.0],"positions":[0.0,1.0]}"#,
        ] {
            assert!(serde_json::from_str::<ViaPoints>(bad).is_err(), "{bad}");
        }
        let v = ViaPoints::new(vec![0.0, 1.0], vec![2.0, 3.0]).unwrap();
        let text = serde_json::to_string(&v).unwrap();
        assert_eq!(serde_json::from_str::<ViaPoints>(&text).unwrap(), v);
        // laws of the public constructors come back equal: a held joint whose last piece
        // ends a rounding away from the interval, joints on different spans, a law shifted
        // from a large time (its pieces relative to its start, unchanged by the shift)
        let held = JointTrajectory::minimum_time(
            &[0.0, 0.0],
            &[2.82, 0.77],
            &[Limits::new(1.0, 1.0), Limits::new(2.0, 3.0)],
            Synchronization::None,
        )
        .unwrap();
        let spans = JointTrajectory::new(vec![
            crate::Cubic::rest_to_rest(0.0, 1.0, -1e6, -1e6 + 1.0)
                .unwrap()
                .into(),
            crate::Cubic::rest_to_rest(0.0, 1.0, 0.0, 1.3)
                .unwrap()
                .into(),
        ])
        .unwrap();
        for t in [held, spans] {
            let text = serde_json::to_string(&t).unwrap();
            assert_eq!(serde_json::from_str::<JointTrajectory>(&text).unwrap(), t);
        }
        let shifted = super::Piecewise::from(
            crate::BangBang::new(0.0, 1.0, 1e12, &Limits::new(f64::INFINITY, 0.3)).unwrap(),
        )
        .shifted(-1e12)
        .unwrap();
        let text = serde_json::to_string(&shifted).unwrap();
        assert_eq!(
            serde_json::from_str::<super::Piecewise>(&text).unwrap(),
            shifted
        );
    }

    /// A stored end must be where the pieces end: a cubic on [0, 1] stored with end 2 was
    /// read as ending at 2 (its pieces covering only [0, 1]); the ends of laws made by the
    /// constructors, a rounding away from their pieces' ends, are still read back.
    #[cfg(feature = "serde")]
    #[test]
    fn a_stored_end_is_where_the_pieces_end() {
        use crate::{BangBang, Cubic, JointTrajectory, Limits, Lspb, PathTiming, ViaPoints};
        let law = Piecewise::from(Cubic::rest_to_rest(0.0, 1.0, 0.0, 1.0).unwrap());
        let text = serde_json::to_string(&law).unwrap();
        assert!(text.contains(r#""end":1.0"#), "{text}");
        for (end, ok) in [
            ("2.0", false),
            ("1.000001", false),
            ("0.5", false),
            ("1.0", true),
        ] {
            let edited = text.replace(r#""end":1.0"#, &format!(r#""end":{end}"#));
            let read = serde_json::from_str::<Piecewise>(&edited);
            assert_eq!(read.is_ok(), ok, "{edited}: {read:?}");
            if !ok {
                let e = read.unwrap_err().to_string();
                assert!(
                    e.contains(
                        "must be where its pieces end, at 1 (its origin 0 plus their duration 1)"
                    ),
                    "{e}"
                );
            }
        }
        // inside a trajectory too
        let joint = format!(
            r#"{{"joints":[{}],"t0":0.0,"tf":2.0}}"#,
            text.replace(r#""end":1.0"#, r#""end":2.0"#)
        );
        assert!(serde_json::from_str::<JointTrajectory>(&joint).is_err());
        // laws of the constructors at large times, whose ends are rounded absolute times
        let via =
            ViaPoints::new(vec![1.7e9, 1.7e9 + 0.3, 1.7e9 + 1.1], vec![0.0, 1.0, -2.0]).unwrap();
        let timed = crate::time_path(
            &[vec![0.0, 0.0], vec![1.0, 0.5], vec![2.0, 0.0]],
            &[Limits::new(1.0, 2.0)],
            PathTiming::Blended { tolerance: 0.05 },
        )
        .unwrap();
        let mut laws = vec![
            Piecewise::from(BangBang::new(0.0, 1.0, 1.7e9, &Limits::new(0.7, 0.3)).unwrap()),
            Piecewise::from(Lspb::new(0.0, 40.0, 1e12, 1e12 + 1.0, 60.0).unwrap()),
            via.cubic_spline(crate::SplineEnds::Natural).unwrap(),
            law.clone().shifted(1e15 + 0.1).unwrap(),
        ];
        laws.extend(timed.trajectory().joints().iter().cloned());
        // a law shifted from a large time to a small one ends where its pieces end, not a
        // rounding of the large time away (5e-6 s here)
        let back = Piecewise::from(
            BangBang::new(0.0, 1.0, 1e12, &Limits::new(f64::INFINITY, 0.3)).unwrap(),
        )
        .shifted(-1e12)
        .unwrap();
        assert_eq!((back.start_time(), back.end_time()), (0.0, back.duration()));
        laws.push(back);
        for law in laws {
            let text = serde_json::to_string(&law).unwrap();
            assert_eq!(
                serde_json::from_str::<Piecewise>(&text).unwrap(),
                law,
                "{text}"
            );
        }
    }

    use super::*;

    #[test]
    fn eval_derivatives() {
        // 1 + 2x + 3x^2 + 4x^3 at x = 2
        let [p, v, a, j] = eval(&[1.0, 2.0, 3.0, 4.0], 2.0);
        assert_eq!(p, 1.0 + 4.0 + 12.0 + 32.0);
        assert_eq!(v, 2.0 + 12.0 + 48.0);
        assert_eq!(a, 6.0 + 48.0);
        assert_eq!(j, 24.0);
    }

    #[test]
    fn roots() {
        // (x-1)(x-2)(x-3)
        let r = roots_in(&[-6.0, 11.0, -6.0, 1.0], 0.0, 4.0);
        assert_eq!(r.len(), 3);
        for (r, e) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((r - e).abs() < 1e-12);
        }
        assert!(roots_in(&[1.0, 0.0, 1.0], -5.0, 5.0).is_empty());
    }

    #[test]
    fn phases_and_clamping() {
        let p = Piecewise::from_phases(1.0, 0.0, 0.0, &[(1.0, 2.0), (1.0, -2.0)]);
        assert_eq!(p.duration(), 2.0);
        assert_eq!(p.sample(3.0).position, 2.0);
        assert_eq!(p.sample(10.0).position, 2.0);
        assert_eq!(p.sample(-10.0).position, 0.0);
        assert_eq!(p.sample(2.0).velocity, 2.0);
        let e = p.extrema();
        assert_eq!(e.velocity.max, 2.0);
        assert_eq!(e.acceleration.min, -2.0);
        assert_eq!(p.breaks(), vec![2.0]);
    }
}
