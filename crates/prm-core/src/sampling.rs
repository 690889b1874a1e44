//! Sampling the configuration space (textbook §5.5.1): uniform sampling with rejection, the
//! Gaussian and bridge-test samplers for narrow passages, and near-node sampling for
//! enhancement (§5.5.3).
//!
//! Every sample `i` of a roadmap is drawn with its own random generator derived from
//! `(seed, stream, i)` ([`sample_rng`]), so samples can be drawn in parallel and merged in
//! index order: the thread count never changes the roadmap.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::PlanningContext;
use crate::options::SamplerKind;
use crate::space::ConfigSpace;

/// Streams of [`sample_rng`]: independent sequences for independent purposes.
pub(crate) mod stream {
    /// Roadmap samples (build and grow).
    pub const BUILD: u64 = 0x5eed_0001;
    /// Enhancement rounds.
    pub const ENHANCE: u64 = 0x5eed_0002;
}

/// The SplitMix64 finaliser: a fast bijective mix of 64 bits.
pub fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The random generator of item `index` in `stream` for `seed`: independent of any other
/// `(stream, index)` and of the order in which items are drawn.
pub fn sample_rng(seed: u64, stream: u64, index: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(splitmix64(seed ^ splitmix64(stream ^ splitmix64(index))))
}

/// A way of drawing configurations (textbook §5.5.1).
///
/// One call is one *attempt*: it writes a candidate into `out` and says whether the candidate is
/// a usable node (inside the limits and collision-free). `scratch` is a reusable buffer the
/// sampler may use (so attempts do not allocate).
pub trait Sampler: Send + Sync {
    /// Makes one attempt; returns whether `out` holds a valid configuration.
    fn sample(
        &self,
        ctx: &PlanningContext<'_>,
        rng: &mut ChaCha8Rng,
        out: &mut [f64],
        scratch: &mut Vec<f64>,
    ) -> bool;
}

/// Writes a configuration drawn uniformly in the limits of `space` into `out`.
pub fn uniform_into(space: &ConfigSpace, rng: &mut ChaCha8Rng, out: &mut [f64]) {
    for (o, l) in out.iter_mut().zip(space.limits()) {
        *o = l.min + rng.random::<f64>() * l.span();
        if *o > l.max {
            *o = l.max;
        }
    }
}

/// Writes `center + N(0, sigma_i²)` per coordinate into `out`, with `sigma_i` the smaller of
/// `sigma` and the coordinate's span, leaving the space's fixed coordinates (`min == max`) at
/// `center`'s value (a draw is still made for them, so that spaces without fixed coordinates
/// see the same random stream).
///
/// The cap keeps a thin dimension sampled where the others are wide: with bounds of
/// `1e6 x 1e-3`, a `sigma` of 5% of the diagonal (5e4) put every draw outside the thin
/// span, so near-node enhancement added no node. It changes nothing while `sigma` is at most
/// every span (the default, 5% of the diagonal, is below the spans of any box whose sides
/// differ by less than a factor of about 20, in two dimensions).
fn gaussian_into(
    space: &ConfigSpace,
    center: &[f64],
    sigma: f64,
    rng: &mut ChaCha8Rng,
    out: &mut [f64],
) {
    for ((o, c), l) in out.iter_mut().zip(center).zip(space.limits()) {
        let z: f64 = rng.sample(StandardNormal);
        *o = if l.is_fixed() {
            *c
        } else {
            c + sigma.min(l.span()) * z
        };
    }
}

/// The default standard deviation of the narrow-passage samplers: 5% of the space diagonal.
pub fn default_sigma(space: &ConfigSpace) -> f64 {
    0.05 * space.extent()
}

/// Uniform sampling in the joint limits; samples in collision are discarded.
#[derive(Clone, Copy, Debug, Default)]
pub struct Uniform;

impl Sampler for Uniform {
    fn sample(
        &self,
        ctx: &PlanningContext<'_>,
        rng: &mut ChaCha8Rng,
        out: &mut [f64],
        _: &mut Vec<f64>,
    ) -> bool {
        uniform_into(ctx.space, rng, out);
        ctx.checker.is_valid(out)
    }
}

/// Gaussian sampling (Boor, Overmars and van der Stappen 1999): a uniform sample `q1` and
/// `q2 = q1 + N(0, sigma²)`; when exactly one of them is free, it is kept. Nodes land near the
/// boundary of the obstacles.
#[derive(Clone, Copy, Debug)]
pub struct Gaussian {
    /// Standard deviation of the offset.
    pub sigma: f64,
}

impl Sampler for Gaussian {
    fn sample(
        &self,
        ctx: &PlanningContext<'_>,
        rng: &mut ChaCha8Rng,
        out: &mut [f64],
        scratch: &mut Vec<f64>,
    ) -> bool {
        scratch.resize(out.len(), 0.0);
        uniform_into(ctx.space, rng, out);
        gaussian_into(ctx.space, out, self.sigma, rng, scratch);
        let free1 = ctx.checker.is_valid(out);
        let free2 = ctx.space.contains(scratch) && ctx.checker.is_valid(scratch);
        match (free1, free2) {
            (true, false) => true,
            (false, true) => {
                out.copy_from_slice(scratch);
                true
            }
            _ => false,
        }
    }
}

/// The bridge test (Hsu, Jiang, Reif and Sun 2003): two configurations in collision (or out
/// of the limits) at normal distance `sigma` whose midpoint is free. Nodes land in narrow
/// passages.
#[derive(Clone, Copy, Debug)]
pub struct Bridge {
    /// Standard deviation of the offset.
    pub sigma: f64,
}

impl Sampler for Bridge {
    fn sample(
        &self,
        ctx: &PlanningContext<'_>,
        rng: &mut ChaCha8Rng,
        out: &mut [f64],
        scratch: &mut Vec<f64>,
    ) -> bool {
        scratch.resize(out.len(), 0.0);
        uniform_into(ctx.space, rng, scratch);
        if ctx.checker.is_valid(scratch) {
            return false;
        }
        gaussian_into(ctx.space, scratch, self.sigma, rng, out);
        if ctx.space.contains(out) && ctx.checker.is_valid(out) {
            return false;
        }
        for (o, s) in out.iter_mut().zip(scratch.iter()) {
            *o = 0.5 * (*o + s);
        }
        ctx.space.contains(out) && ctx.checker.is_valid(out)
    }
}

/// Near-node sampling for enhancement (textbook §5.5.3): `center + N(0, sigma²)`, kept when it
/// lies in the limits and is free.
#[derive(Clone, Copy, Debug)]
pub struct NearNode<'a> {
    /// The node sampled around.
    pub center: &'a [f64],
    /// Standard deviation of the offset.
    pub sigma: f64,
}

impl Sampler for NearNode<'_> {
    fn sample(
        &self,
        ctx: &PlanningContext<'_>,
        rng: &mut ChaCha8Rng,
        out: &mut [f64],
        _: &mut Vec<f64>,
    ) -> bool {
        gaussian_into(ctx.space, self.center, self.sigma, rng, out);
        ctx.space.contains(out) && ctx.checker.is_valid(out)
    }
}

/// The sampler a [`SamplerKind`] names, mixed with uniform sampling: with probability
/// `uniform_fraction` an attempt is a uniform one (only for the narrow-passage samplers).
#[derive(Clone, Copy, Debug)]
pub struct Mixed {
    kind: MixedKind,
    uniform_fraction: f64,
}

#[derive(Clone, Copy, Debug)]
enum MixedKind {
    Uniform,
    Gaussian(Gaussian),
    Bridge(Bridge),
}

impl Mixed {
    /// The sampler for `kind` over `space` (default sigma: [`default_sigma`]).
    pub fn new(kind: SamplerKind, space: &ConfigSpace, uniform_fraction: f64) -> Self {
        let sigma = kind.sigma().unwrap_or_else(|| default_sigma(space));
        let kind = match kind {
            SamplerKind::Gaussian { .. } => MixedKind::Gaussian(Gaussian { sigma }),
            SamplerKind::Bridge { .. } => MixedKind::Bridge(Bridge { sigma }),
            _ => MixedKind::Uniform,
        };
        Self {
            kind,
            uniform_fraction,
        }
    }
}

impl Sampler for Mixed {
    fn sample(
        &self,
        ctx: &PlanningContext<'_>,
        rng: &mut ChaCha8Rng,
        out: &mut [f64],
        scratch: &mut Vec<f64>,
    ) -> bool {
        match self.kind {
            MixedKind::Uniform => Uniform.sample(ctx, rng, out, scratch),
            MixedKind::Gaussian(g) => {
                if rng.random::<f64>() < self.uniform_fraction {
                    Uniform.sample(ctx, rng, out, scratch)
                } else {
                    g.sample(ctx, rng, out, scratch)
                }
            }
            MixedKind::Bridge(b) => {
                if rng.random::<f64>() < self.uniform_fraction {
                    Uniform.sample(ctx, rng, out, scratch)
                } else {
                    b.sample(ctx, rng, out, scratch)
                }
            }
        }
    }
}

/// Draws attempts `first .. first + count` of `stream` into `out` (`count * dof` values) and
/// `valid` (`count` flags), in parallel with the `rayon` feature. The result depends only on
/// `(seed, stream, first, count)`, never on the thread count. Attempt indices wrap past
/// `u64::MAX` (a count read from a file saturates there, and growing such a roadmap
/// overflowed `first + i` in debug builds).
pub(crate) fn draw_batch(
    ctx: &PlanningContext<'_>,
    sampler: &dyn Sampler,
    seed: u64,
    stream: u64,
    first: u64,
    out: &mut [f64],
    valid: &mut [bool],
) {
    let dof = ctx.space.dof();
    let one = |i: usize, o: &mut [f64], v: &mut bool, scratch: &mut Vec<f64>| {
        let mut rng = sample_rng(seed, stream, first.wrapping_add(i as u64));
        *v = sampler.sample(ctx, &mut rng, o, scratch);
    };
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(dof)
            .zip(valid.par_iter_mut())
            .enumerate()
            .with_min_len(16)
            .with_max_len(128)
            .for_each_init(Vec::new, |scratch, (i, (o, v))| one(i, o, v, scratch));
    }
    #[cfg(not(feature = "rayon"))]
    {
        let mut scratch = Vec::new();
        for (i, (o, v)) in out.chunks_mut(dof).zip(valid.iter_mut()).enumerate() {
            one(i, o, v, &mut scratch);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::StraightLine;

    fn ctx_with<'a>(
        space: &'a ConfigSpace,
        checker: &'a dyn crate::ValidityChecker,
        local: &'a dyn crate::LocalPlanner,
    ) -> PlanningContext<'a> {
        PlanningContext {
            space,
            checker,
            local_planner: local,
            workspace: None,
        }
    }

    #[test]
    fn uniform_stays_in_bounds_and_rejects_collisions() {
        let space = ConfigSpace::new(vec![[-1.0, 1.0], [2.0, 3.0]], 0.01).unwrap();
        let checker = |q: &[f64]| q[0] > 0.0;
        let local = StraightLine::new(&space, &checker);
        let ctx = ctx_with(&space, &checker, &local);
        let mut out = [0.0; 2];
        let mut scratch = Vec::new();
        let mut valid = 0;
        for i in 0..1000 {
            let mut rng = sample_rng(1, stream::BUILD, i);
            let ok = Uniform.sample(&ctx, &mut rng, &mut out, &mut scratch);
            assert!(space.contains(&out));
            assert_eq!(ok, out[0] > 0.0);
            valid += usize::from(ok);
        }
        assert!((400..600).contains(&valid));
    }

    #[test]
    fn offsets_leave_fixed_coordinates_alone() {
        // y is fixed at 0.5: offsets along it would leave the space (and every Gaussian,
        // bridge and near-node sample with them)
        let space = ConfigSpace::new(vec![[0.0, 1.0], [0.5, 0.5]], 0.01).unwrap();
        let checker = |q: &[f64]| q[0] > 0.45 && q[0] < 0.55;
        let local = StraightLine::new(&space, &checker);
        let ctx = ctx_with(&space, &checker, &local);
        let (mut out, mut scratch) = ([0.0; 2], Vec::new());
        let near = NearNode {
            center: &[0.5, 0.5],
            sigma: 0.02,
        };
        let samplers: [&dyn Sampler; 3] =
            [&Gaussian { sigma: 0.05 }, &Bridge { sigma: 0.2 }, &near];
        for (k, sampler) in samplers.into_iter().enumerate() {
            let mut found = 0;
            for i in 0..2000 {
                let mut rng = sample_rng(2, stream::BUILD, i);
                if sampler.sample(&ctx, &mut rng, &mut out, &mut scratch) {
                    assert_eq!(out[1], 0.5, "sampler {k}");
                    found += 1;
                }
            }
            assert!(found > 20, "sampler {k}: {found}");
        }
    }

    #[test]
    fn bridge_finds_the_passage_only() {
        // free only in a thin horizontal corridor 0.45 < y < 0.55
        let space = ConfigSpace::new(vec![[0.0, 1.0], [0.0, 1.0]], 0.01).unwrap();
        let checker = |q: &[f64]| q[1] > 0.45 && q[1] < 0.55;
        let local = StraightLine::new(&space, &checker);
        let ctx = ctx_with(&space, &checker, &local);
        let b = Bridge { sigma: 0.2 };
        let g = Gaussian { sigma: 0.05 };
        let mut out = [0.0; 2];
        let mut scratch = Vec::new();
        let (mut nb, mut ng) = (0, 0);
        for i in 0..2000 {
            let mut rng = sample_rng(3, stream::BUILD, i);
            if b.sample(&ctx, &mut rng, &mut out, &mut scratch) {
                assert!(checker(&out));
                nb += 1;
            }
            if g.sample(&ctx, &mut rng, &mut out, &mut scratch) {
                assert!(checker(&out));
                ng += 1;
            }
        }
        assert!(nb > 20 && ng > 20, "bridge {nb}, gaussian {ng}");
    }

    #[test]
    fn rngs_are_independent_of_order() {
        let a: f64 = sample_rng(5, stream::BUILD, 10).random();
        let _: f64 = sample_rng(5, stream::BUILD, 11).random();
        let b: f64 = sample_rng(5, stream::BUILD, 10).random();
        assert_eq!(a, b);
        let c: f64 = sample_rng(5, stream::ENHANCE, 10).random();
        assert_ne!(a, c);
    }
}
