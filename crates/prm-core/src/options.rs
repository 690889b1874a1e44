//! Option structs of the planner: plain data with `Default`, `validate()` and (with the `serde`
//! feature) a TOML/JSON form, so that options can be stored and read in one flat form and
//! defaults exist once.
//!
//! A scene file's `[planner]` table is not this form: prm-scene parses it into its own,
//! stricter `PlannerSection` (`samples`, `k`, `seed`, `resolution`, `metric`, `sampler`,
//! `max_samples`, `timeout`, `connect`, `edge_check`; unknown keys refused, among them
//! `radius`, `connection`, `sigma`, `[planner.smooth]` and `[planner.enhance]`); the CLI
//! merges its flags over that table over [`PlanOptions::default`].
//!
//! # TOML form
//! The form of [`PlanOptions`] (as a table named, say, `planner` of a file of one's own):
//! ```toml
//! [planner]
//! samples = 1000          # milestones wanted (RoadmapOptions::samples)
//! k = 10                  # Connection::KNearest(k); or `radius = 0.5`; or `connection = "k-star"`
//! metric = "euclidean"    # "max" | "workspace-euclidean" | "workspace-max"
//! sampler = "uniform"     # "gaussian" | "bridge", with optional `sigma = 0.3`
//! connect = "graph"       # "forest": skip pairs already in one component
//! seed = 0
//! max_samples = 20000     # total sample budget of `plan` (default 20 x samples)
//! timeout = 10.0          # seconds (default 10)
//! smooth = false          # or a table [planner.smooth] with SmoothOptions fields
//! [planner.enhance]       # EnhanceOptions fields
//! [planner.query]         # QueryOptions fields
//! ```

use std::num::NonZeroUsize;
use std::time::Duration;

use crate::error::OptionsError;
use crate::metric::Metric;
use crate::roadmap::Heuristic;

/// How each node chooses the neighbours it tries to connect to (textbook §5.5.2).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Connection {
    /// The `k` nearest nodes under the roadmap's metric (the textbook's choice).
    KNearest(NonZeroUsize),
    /// Every node within this distance under the roadmap's metric.
    Radius(f64),
    /// PRM* (Karaman and Frazzoli): the `k = ceil(e (1 + 1/d) ln n)` nearest nodes, where `d`
    /// is the dimension and `n` the number of nodes.
    KStar,
}

/// The most collision-free samples a roadmap is built or grown with
/// ([`RoadmapOptions::samples`]), 2^31 - 1: node ids are 32-bit, with one bit kept by the
/// union-find of the components ([`RoadmapOptions::validate`] refuses more).
pub const MAX_SAMPLES: usize = u32::MAX as usize / 2;

/// The default number of neighbours, 10.
pub const DEFAULT_K: NonZeroUsize = NonZeroUsize::new(10).expect("10 is not zero");

impl Default for Connection {
    fn default() -> Self {
        Connection::KNearest(DEFAULT_K)
    }
}

impl Connection {
    /// The neighbour count for a roadmap of `n` nodes in dimension `dof`, or `None` for
    /// [`Connection::Radius`].
    pub fn k_for(&self, n: usize, dof: usize) -> Option<usize> {
        match *self {
            Connection::KNearest(k) => Some(k.get()),
            Connection::Radius(_) => None,
            Connection::KStar => {
                let d = dof.max(1) as f64;
                let e = std::f64::consts::E;
                let ln = (n.max(2) as f64).ln();
                Some(((e + e / d) * ln).ceil().max(1.0) as usize)
            }
        }
    }
}

/// Which candidate pairs are checked when connecting (textbook §5.5.2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum ConnectStrategy {
    /// Try every node with each of its neighbours (the textbook's k-nearest graph).
    #[default]
    Graph,
    /// Skip pairs that are already in the same component (a forest plus nothing else; fewer
    /// local-planner calls, no cycles).
    Forest,
}

impl ConnectStrategy {
    /// The name used on the command line and in reports: `graph` or `forest`.
    pub fn name(self) -> &'static str {
        match self {
            ConnectStrategy::Graph => "graph",
            ConnectStrategy::Forest => "forest",
        }
    }
}

/// How configurations are sampled (textbook §5.5.1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[non_exhaustive]
pub enum SamplerKind {
    /// Uniform in the joint limits; samples in collision are discarded.
    #[default]
    Uniform,
    /// Gaussian sampling (Boor, Overmars, van der Stappen): a uniform sample and a second one at
    /// normal distance `sigma` from it; keep the free one when exactly one is free. Places
    /// nodes near obstacle boundaries.
    Gaussian {
        /// Standard deviation of the offset; `None` = 5% of the space's diagonal.
        sigma: Option<f64>,
    },
    /// Bridge test (Hsu et al.): two samples in collision at normal distance `sigma` whose
    /// midpoint is free. Places nodes in narrow passages.
    Bridge {
        /// Standard deviation of the offset; `None` = 5% of the space's diagonal.
        sigma: Option<f64>,
    },
}

impl SamplerKind {
    /// The name used in files (`uniform`, `gaussian`, `bridge`).
    pub fn name(&self) -> &'static str {
        match self {
            SamplerKind::Uniform => "uniform",
            SamplerKind::Gaussian { .. } => "gaussian",
            SamplerKind::Bridge { .. } => "bridge",
        }
    }

    /// The `sigma` given, if any.
    pub fn sigma(&self) -> Option<f64> {
        match *self {
            SamplerKind::Uniform => None,
            SamplerKind::Gaussian { sigma } | SamplerKind::Bridge { sigma } => sigma,
        }
    }
}

fn positive_finite(field: &'static str, v: f64) -> Result<(), OptionsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(OptionsError::invalid(
            field,
            v,
            "it must be a positive finite number",
        ))
    }
}

fn fraction(field: &'static str, v: f64) -> Result<(), OptionsError> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(OptionsError::invalid(field, v, "it must lie in [0, 1]"))
    }
}

/// Options of [`Roadmap::build`](crate::Roadmap::build) and
/// [`Roadmap::grow`](crate::Roadmap::grow).
///
/// # Examples
/// ```
/// use prm_core::RoadmapOptions;
/// let opts = RoadmapOptions::default().with_samples(500).with_seed(7);
/// assert!(opts.validate().is_ok());
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "serde_repr::RoadmapTable",
        into = "serde_repr::RoadmapTable"
    )
)]
#[non_exhaustive]
pub struct RoadmapOptions {
    /// Collision-free nodes wanted by `build` (default 1000; at most [`MAX_SAMPLES`]).
    pub samples: usize,
    /// Neighbour selection (default `KNearest(10)`).
    pub connection: Connection,
    /// Distance function (default configuration-space Euclidean).
    pub metric: Metric,
    /// Sampling scheme (default uniform).
    pub sampler: SamplerKind,
    /// Which pairs are checked (default `Graph`).
    pub strategy: ConnectStrategy,
    /// Seed of every random choice (default 0).
    pub seed: u64,
    /// With the Gaussian and bridge samplers, the fraction of samples drawn uniformly instead,
    /// so that wide-open space is covered too (default 0.1; ignored by the uniform sampler).
    pub uniform_fraction: f64,
    /// `build` gives up after `samples * attempts_per_sample` draws (default 100).
    pub attempts_per_sample: u32,
}

impl Default for RoadmapOptions {
    fn default() -> Self {
        Self {
            samples: 1000,
            connection: Connection::default(),
            metric: Metric::default(),
            sampler: SamplerKind::default(),
            strategy: ConnectStrategy::default(),
            seed: 0,
            uniform_fraction: 0.1,
            attempts_per_sample: 100,
        }
    }
}

impl RoadmapOptions {
    /// Sets [`samples`](Self::samples).
    pub fn with_samples(mut self, samples: usize) -> Self {
        self.samples = samples;
        self
    }

    /// Sets [`seed`](Self::seed).
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets [`connection`](Self::connection) to `KNearest(k)`; `k = 0` is turned into 1.
    pub fn with_k(mut self, k: usize) -> Self {
        self.connection = Connection::KNearest(NonZeroUsize::new(k).unwrap_or(NonZeroUsize::MIN));
        self
    }

    /// Sets [`metric`](Self::metric).
    pub fn with_metric(mut self, metric: Metric) -> Self {
        self.metric = metric;
        self
    }

    /// Sets [`sampler`](Self::sampler).
    pub fn with_sampler(mut self, sampler: SamplerKind) -> Self {
        self.sampler = sampler;
        self
    }

    /// Sets [`strategy`](Self::strategy).
    pub fn with_strategy(mut self, strategy: ConnectStrategy) -> Self {
        self.strategy = strategy;
        self
    }

    /// Sets [`connection`](Self::connection).
    pub fn with_connection(mut self, connection: Connection) -> Self {
        self.connection = connection;
        self
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`OptionsError::InvalidOption`] naming the first bad field.
    pub fn validate(&self) -> Result<(), OptionsError> {
        if self.samples > MAX_SAMPLES {
            return Err(OptionsError::invalid(
                "samples",
                self.samples,
                "it must be below 2^31",
            ));
        }
        if let Connection::Radius(r) = self.connection {
            positive_finite("radius", r)?;
        }
        if let Some(s) = self.sampler.sigma() {
            positive_finite("sigma", s)?;
        }
        fraction("uniform_fraction", self.uniform_fraction)?;
        if self.attempts_per_sample == 0 {
            return Err(OptionsError::invalid(
                "attempts_per_sample",
                0,
                "it must be at least 1",
            ));
        }
        Ok(())
    }
}

/// Options of [`Roadmap::enhance`](crate::Roadmap::enhance): the three methods of textbook
/// §5.5.3. Setting a method's count to 0 disables it.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
#[non_exhaustive]
pub struct EnhanceOptions {
    /// Method 1: closest node pairs tried between each smaller component and the largest
    /// (default 3; 0 disables).
    pub closest_pairs: usize,
    /// Method 1: at most this many smaller components are tried per call, smallest distance
    /// first (default 200).
    pub max_components: usize,
    /// Method 2: degree-biased random candidates, as a fraction of the node count (default
    /// 0.05; 0 disables).
    pub random_fraction: f64,
    /// Method 2: nodes of other components tried per candidate, nearest first (default 5).
    pub random_targets: usize,
    /// Method 3: new samples around few-neighbour nodes, as a fraction of the node count
    /// (default 0.1; 0 disables).
    pub near_node_fraction: f64,
    /// Method 3: initial standard deviation of the near-node samples; `None` = 5% of the space's
    /// diagonal. It adapts: it shrinks after samples in collision and grows after free ones.
    pub near_node_sigma: Option<f64>,
    /// Randomized potential field planner used where a straight line between components fails:
    /// iterations per attempt (default 150; 0 disables it).
    pub rpp_iterations: usize,
    /// Step length of the potential field planner; `None` = 2 x the space's resolution.
    pub rpp_step: Option<f64>,
    /// Steps of the first random walk out of a local minimum, each further walk twice as long
    /// (default 20). Walk steps count as iterations, and a walk is at most `rpp_iterations`
    /// long.
    pub rpp_walk: usize,
    /// At most this many potential-field attempts per call (default 50).
    pub rpp_max_attempts: usize,
}

impl Default for EnhanceOptions {
    fn default() -> Self {
        Self {
            closest_pairs: 3,
            max_components: 200,
            random_fraction: 0.05,
            random_targets: 5,
            near_node_fraction: 0.1,
            near_node_sigma: None,
            rpp_iterations: 150,
            rpp_step: None,
            rpp_walk: 20,
            rpp_max_attempts: 50,
        }
    }
}

impl EnhanceOptions {
    /// Options that disable every method (a starting point for enabling one).
    pub fn none() -> Self {
        Self {
            closest_pairs: 0,
            random_fraction: 0.0,
            near_node_fraction: 0.0,
            rpp_iterations: 0,
            ..Self::default()
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`OptionsError::InvalidOption`] naming the first bad field.
    pub fn validate(&self) -> Result<(), OptionsError> {
        if !(self.random_fraction.is_finite() && (0.0..=10.0).contains(&self.random_fraction)) {
            return Err(OptionsError::invalid(
                "random_fraction",
                self.random_fraction,
                "it must lie in [0, 10]",
            ));
        }
        if !(self.near_node_fraction.is_finite() && (0.0..=10.0).contains(&self.near_node_fraction))
        {
            return Err(OptionsError::invalid(
                "near_node_fraction",
                self.near_node_fraction,
                "it must lie in [0, 10]",
            ));
        }
        if let Some(s) = self.near_node_sigma {
            positive_finite("near_node_sigma", s)?;
        }
        if let Some(s) = self.rpp_step {
            positive_finite("rpp_step", s)?;
        }
        Ok(())
    }
}

/// Whether a query first tries to join start and goal directly.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
#[non_exhaustive]
pub enum DirectLine {
    /// Try the straight line from start to goal first (OMPL `isStraightLinePathValid`).
    #[default]
    Try,
    /// Always go through the roadmap.
    Skip,
}

/// Options of [`Roadmap::query`](crate::Roadmap::query).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
#[non_exhaustive]
pub struct QueryOptions {
    /// Nearest roadmap nodes tried, per end, when joining start and goal to the roadmap
    /// (default 30).
    pub max_candidates: usize,
    /// Whether to try the straight line first (default `Try`).
    pub direct: DirectLine,
    /// The graph search (default `Auto`: the contraction hierarchy if the roadmap has one,
    /// see [`Roadmap::prepare_queries`](crate::Roadmap::prepare_queries), otherwise A* with
    /// landmarks, whose table is computed on the first query; [`plan`](crate::plan()), which
    /// answers one query on a roadmap that keeps changing, uses `Metric`).
    pub heuristic: Heuristic,
}

impl Default for QueryOptions {
    fn default() -> Self {
        Self {
            max_candidates: 30,
            direct: DirectLine::Try,
            heuristic: Heuristic::Auto,
        }
    }
}

impl QueryOptions {
    /// Checks every field.
    ///
    /// # Errors
    /// [`OptionsError::InvalidOption`] when `max_candidates` is 0.
    pub fn validate(&self) -> Result<(), OptionsError> {
        if self.max_candidates == 0 {
            return Err(OptionsError::invalid(
                "max_candidates",
                0,
                "it must be at least 1",
            ));
        }
        Ok(())
    }
}

/// Options of [`smooth`](crate::smooth()).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
#[non_exhaustive]
pub struct SmoothOptions {
    /// Stop after this many consecutive random shortcuts without significant progress (OMPL
    /// `maxEmptySteps`; default 100).
    pub max_idle_steps: usize,
    /// A shortcut is significant progress when it shortens the path by at least this fraction of
    /// its length (default 1e-3). Smaller gains are kept but count as idle.
    pub min_improvement: f64,
    /// Hard cap on random shortcut attempts (default 5000).
    pub max_steps: usize,
    /// Seed of the random shortcuts (default 0).
    pub seed: u64,
}

impl Default for SmoothOptions {
    fn default() -> Self {
        Self {
            max_idle_steps: 100,
            min_improvement: 1e-3,
            max_steps: 5000,
            seed: 0,
        }
    }
}

impl SmoothOptions {
    /// Sets [`seed`](Self::seed).
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`OptionsError::InvalidOption`] naming the first bad field.
    pub fn validate(&self) -> Result<(), OptionsError> {
        if !(self.min_improvement.is_finite() && (0.0..1.0).contains(&self.min_improvement)) {
            return Err(OptionsError::invalid(
                "min_improvement",
                self.min_improvement,
                "it must lie in [0, 1)",
            ));
        }
        Ok(())
    }
}

/// Options of [`plan`](crate::plan()): build, enhance, query and smooth until solved or out of
/// budget.
///
/// With the `serde` feature it has a flat TOML/JSON form (see the module docs): the roadmap
/// keys sit at the top level next to `max_samples`, `timeout` and `resolution`; `enhance`,
/// `query` and `smooth` are sub-tables (`smooth = false` disables smoothing). A scene
/// file's `[planner]` table is not read into it directly: prm-scene reads a stricter subset
/// of its keys (see the module docs).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "serde_repr::PlanTable", into = "serde_repr::PlanTable")
)]
#[non_exhaustive]
pub struct PlanOptions {
    /// Roadmap construction.
    pub roadmap: RoadmapOptions,
    /// Enhancement after each build or growth step.
    pub enhance: EnhanceOptions,
    /// Joining start and goal.
    pub query: QueryOptions,
    /// Smoothing of the found path; `None` returns the raw path (`--no-smooth`).
    pub smooth: Option<SmoothOptions>,
    /// Total samples (valid or not) `plan` may draw; `None` = 20 x `roadmap.samples`.
    pub max_samples: Option<u64>,
    /// Wall-clock budget; `None` = no deadline (default 10 s).
    pub timeout: Option<Duration>,
    /// The collision-checking resolution given with the options. The planner itself uses the
    /// context's [`ConfigSpace::resolution`](crate::ConfigSpace::resolution); this field only
    /// carries the value to whoever makes the space.
    pub resolution: Option<f64>,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            roadmap: RoadmapOptions::default(),
            enhance: EnhanceOptions::default(),
            query: QueryOptions::default(),
            smooth: Some(SmoothOptions::default()),
            max_samples: None,
            timeout: Some(Duration::from_secs(10)),
            resolution: None,
        }
    }
}

impl PlanOptions {
    /// Sets `roadmap.samples`.
    pub fn with_samples(mut self, samples: usize) -> Self {
        self.roadmap.samples = samples;
        self
    }

    /// Sets `roadmap.seed` and the smoothing seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.roadmap.seed = seed;
        if let Some(s) = &mut self.smooth {
            s.seed = seed;
        }
        self
    }

    /// Sets [`timeout`](Self::timeout).
    pub fn with_timeout(mut self, timeout: Option<Duration>) -> Self {
        self.timeout = timeout;
        self
    }

    /// Sets [`smooth`](Self::smooth).
    pub fn with_smooth(mut self, smooth: Option<SmoothOptions>) -> Self {
        self.smooth = smooth;
        self
    }

    /// The sample budget: [`max_samples`](Self::max_samples) or 20 x `roadmap.samples`.
    pub fn sample_budget(&self) -> u64 {
        self.max_samples
            .unwrap_or_else(|| (self.roadmap.samples as u64).saturating_mul(20).max(1))
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`OptionsError::InvalidOption`] naming the first bad field.
    pub fn validate(&self) -> Result<(), OptionsError> {
        self.roadmap.validate()?;
        self.enhance.validate()?;
        self.query.validate()?;
        if let Some(s) = &self.smooth {
            s.validate()?;
        }
        if self.max_samples == Some(0) {
            return Err(OptionsError::invalid(
                "max_samples",
                0,
                "it must be at least 1",
            ));
        }
        if let Some(r) = self.resolution {
            positive_finite("resolution", r)?;
        }
        Ok(())
    }
}

/// Serde helpers (`#[serde(with = "prm_core::options::seconds")]`) for an `Option<f64>` of
/// seconds that may be infinite (no limit): a number, or the string `"inf"` (`"infinity"` is
/// read too, in any case), since JSON has no infinity and serde_json writes it as null, which
/// would read back as no value.
#[cfg(feature = "serde")]
pub mod seconds {
    use serde::{Deserialize, Deserializer, Serializer};

    /// Writes `v`: infinity as `"inf"`, a number as itself, `None` as none.
    ///
    /// # Errors
    /// The serializer's.
    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(x) if *x == f64::INFINITY => s.serialize_str("inf"),
            Some(x) => s.serialize_f64(*x),
            None => s.serialize_none(),
        }
    }

    /// Reads a number, `"inf"` or `"infinity"` (any case), or none.
    ///
    /// # Errors
    /// Any other string or type.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Value {
            Number(f64),
            Text(String),
        }
        match Option::<Value>::deserialize(d)? {
            None => Ok(None),
            Some(Value::Number(x)) => Ok(Some(x)),
            Some(Value::Text(t))
                if ["inf", "infinity"].contains(&t.to_ascii_lowercase().as_str()) =>
            {
                Ok(Some(f64::INFINITY))
            }
            Some(Value::Text(t)) => Err(serde::de::Error::custom(format!(
                "invalid value: the string {t:?} for a timeout, expected a number of seconds, or \"inf\" for no limit"
            ))),
        }
    }
}

#[cfg(feature = "serde")]
pub(crate) mod serde_repr {
    //! The flat TOML/JSON forms of the option structs.
    use super::*;

    #[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
    #[serde(rename_all = "kebab-case")]
    pub enum ConnectionName {
        KNearest,
        Radius,
        KStar,
    }

    #[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
    #[serde(rename_all = "kebab-case")]
    pub enum SamplerName {
        Uniform,
        Gaussian,
        Bridge,
    }

    macro_rules! roadmap_fields {
        ($(#[$m:meta])* pub struct $name:ident { $($extra:tt)* }) => {
            $(#[$m])*
            #[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
            #[serde(deny_unknown_fields, default)]
            pub struct $name {
                #[serde(skip_serializing_if = "Option::is_none")]
                pub samples: Option<usize>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub k: Option<usize>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub radius: Option<f64>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub connection: Option<ConnectionName>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub metric: Option<Metric>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub sampler: Option<SamplerName>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub sigma: Option<f64>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub connect: Option<ConnectStrategy>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub seed: Option<u64>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub uniform_fraction: Option<f64>,
                #[serde(skip_serializing_if = "Option::is_none")]
                pub attempts_per_sample: Option<u32>,
                $($extra)*
            }
        };
    }

    roadmap_fields! {
        /// The flat form of [`RoadmapOptions`].
        pub struct RoadmapTable {}
    }

    roadmap_fields! {
        /// The flat form of [`PlanOptions`]: the roadmap keys plus the plan keys.
        pub struct PlanTable {
            #[serde(skip_serializing_if = "Option::is_none")]
            pub max_samples: Option<u64>,
            /// Seconds; no limit is infinite, written `"inf"` (JSON has no infinity, and
            /// serde_json would write null, which reads back as the default).
            #[serde(skip_serializing_if = "Option::is_none", with = "seconds")]
            pub timeout: Option<f64>,
            #[serde(skip_serializing_if = "Option::is_none")]
            pub resolution: Option<f64>,
            #[serde(skip_serializing_if = "Option::is_none")]
            pub enhance: Option<EnhanceOptions>,
            #[serde(skip_serializing_if = "Option::is_none")]
            pub query: Option<QueryOptions>,
            #[serde(skip_serializing_if = "Option::is_none")]
            pub smooth: Option<SmoothRepr>,
        }
    }

    /// `smooth = false`, `smooth = true` or a table of [`SmoothOptions`].
    #[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
    #[serde(untagged)]
    pub enum SmoothRepr {
        Flag(bool),
        Options(SmoothOptions),
    }

    impl TryFrom<RoadmapTable> for RoadmapOptions {
        type Error = OptionsError;
        fn try_from(t: RoadmapTable) -> Result<Self, OptionsError> {
            let d = RoadmapOptions::default();
            let k_nearest = |k: Option<usize>| -> Result<Connection, OptionsError> {
                match k {
                    None => Ok(Connection::default()),
                    Some(k) => NonZeroUsize::new(k)
                        .map(Connection::KNearest)
                        .ok_or_else(|| OptionsError::invalid("k", 0, "it must be at least 1")),
                }
            };
            let conflict = |first, second| OptionsError::Conflict { first, second };
            let connection = match t.connection {
                None => match (t.k, t.radius) {
                    (Some(_), Some(_)) => return Err(conflict("k", "radius")),
                    (None, Some(r)) => Connection::Radius(r),
                    (k, None) => k_nearest(k)?,
                },
                Some(ConnectionName::KNearest) => {
                    if t.radius.is_some() {
                        return Err(conflict("connection", "radius"));
                    }
                    k_nearest(t.k)?
                }
                Some(ConnectionName::Radius) => {
                    if t.k.is_some() {
                        return Err(conflict("connection", "k"));
                    }
                    match t.radius {
                        Some(r) => Connection::Radius(r),
                        None => {
                            return Err(OptionsError::invalid(
                                "radius",
                                "missing",
                                "`connection = \"radius\"` needs a `radius`",
                            ));
                        }
                    }
                }
                Some(ConnectionName::KStar) => {
                    if t.k.is_some() {
                        return Err(conflict("connection", "k"));
                    }
                    if t.radius.is_some() {
                        return Err(conflict("connection", "radius"));
                    }
                    Connection::KStar
                }
            };
            let sampler = match (t.sampler, t.sigma) {
                (None | Some(SamplerName::Uniform), None) => SamplerKind::Uniform,
                (None | Some(SamplerName::Uniform), Some(_)) => {
                    return Err(OptionsError::invalid(
                        "sigma",
                        "given",
                        "it is only used by the gaussian and bridge samplers",
                    ));
                }
                (Some(SamplerName::Gaussian), sigma) => SamplerKind::Gaussian { sigma },
                (Some(SamplerName::Bridge), sigma) => SamplerKind::Bridge { sigma },
            };
            let opts = RoadmapOptions {
                samples: t.samples.unwrap_or(d.samples),
                connection,
                metric: t.metric.unwrap_or(d.metric),
                sampler,
                strategy: t.connect.unwrap_or(d.strategy),
                seed: t.seed.unwrap_or(d.seed),
                uniform_fraction: t.uniform_fraction.unwrap_or(d.uniform_fraction),
                attempts_per_sample: t.attempts_per_sample.unwrap_or(d.attempts_per_sample),
            };
            opts.validate()?;
            Ok(opts)
        }
    }

    impl From<RoadmapOptions> for RoadmapTable {
        fn from(o: RoadmapOptions) -> Self {
            let (connection, k, radius) = match o.connection {
                Connection::KNearest(k) => (None, Some(k.get()), None),
                Connection::Radius(r) => (None, None, Some(r)),
                Connection::KStar => (Some(ConnectionName::KStar), None, None),
            };
            let sampler = match o.sampler {
                SamplerKind::Uniform => SamplerName::Uniform,
                SamplerKind::Gaussian { .. } => SamplerName::Gaussian,
                SamplerKind::Bridge { .. } => SamplerName::Bridge,
            };
            RoadmapTable {
                samples: Some(o.samples),
                k,
                radius,
                connection,
                metric: Some(o.metric),
                sampler: Some(sampler),
                sigma: o.sampler.sigma(),
                connect: Some(o.strategy),
                seed: Some(o.seed),
                uniform_fraction: Some(o.uniform_fraction),
                attempts_per_sample: Some(o.attempts_per_sample),
            }
        }
    }

    impl TryFrom<PlanTable> for PlanOptions {
        type Error = OptionsError;
        fn try_from(t: PlanTable) -> Result<Self, OptionsError> {
            let roadmap = RoadmapOptions::try_from(RoadmapTable {
                samples: t.samples,
                k: t.k,
                radius: t.radius,
                connection: t.connection,
                metric: t.metric,
                sampler: t.sampler,
                sigma: t.sigma,
                connect: t.connect,
                seed: t.seed,
                uniform_fraction: t.uniform_fraction,
                attempts_per_sample: t.attempts_per_sample,
            })?;
            let d = PlanOptions::default();
            let timeout = match t.timeout {
                None => d.timeout,
                Some(s) if s.is_finite() && s > 0.0 => Duration::try_from_secs_f64(s).ok(),
                Some(s) if s == f64::INFINITY => None,
                Some(s) => {
                    return Err(OptionsError::invalid(
                        "timeout",
                        s,
                        "it must be a positive number of seconds",
                    ));
                }
            };
            let smooth = match t.smooth {
                None | Some(SmoothRepr::Flag(true)) => Some(SmoothOptions {
                    seed: roadmap.seed,
                    ..SmoothOptions::default()
                }),
                Some(SmoothRepr::Flag(false)) => None,
                Some(SmoothRepr::Options(s)) => Some(s),
            };
            let opts = PlanOptions {
                roadmap,
                enhance: t.enhance.unwrap_or_default(),
                query: t.query.unwrap_or_default(),
                smooth,
                max_samples: t.max_samples,
                timeout,
                resolution: t.resolution,
            };
            opts.validate()?;
            Ok(opts)
        }
    }

    impl From<PlanOptions> for PlanTable {
        fn from(o: PlanOptions) -> Self {
            let r = RoadmapTable::from(o.roadmap);
            PlanTable {
                samples: r.samples,
                k: r.k,
                radius: r.radius,
                connection: r.connection,
                metric: r.metric,
                sampler: r.sampler,
                sigma: r.sigma,
                connect: r.connect,
                seed: r.seed,
                uniform_fraction: r.uniform_fraction,
                attempts_per_sample: r.attempts_per_sample,
                max_samples: o.max_samples,
                timeout: Some(o.timeout.map_or(f64::INFINITY, |d| d.as_secs_f64())),
                resolution: o.resolution,
                enhance: Some(o.enhance),
                query: Some(o.query),
                smooth: Some(match o.smooth {
                    None => SmoothRepr::Flag(false),
                    Some(s) => SmoothRepr::Options(s),
                }),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate() {
        assert!(RoadmapOptions::default().validate().is_ok());
        assert!(EnhanceOptions::default().validate().is_ok());
        assert!(QueryOptions::default().validate().is_ok());
        assert!(SmoothOptions::default().validate().is_ok());
        assert!(PlanOptions::default().validate().is_ok());
        assert_eq!(PlanOptions::default().sample_budget(), 20_000);
    }

    #[test]
    fn bad_values_name_the_field() {
        let o = RoadmapOptions::default().with_connection(Connection::Radius(-1.0));
        let e = o.validate().unwrap_err();
        assert!(matches!(
            e,
            OptionsError::InvalidOption {
                field: "radius",
                ..
            }
        ));
        assert_eq!(
            e.to_string(),
            "option `radius` is -1, but it must be a positive finite number"
        );
    }

    #[test]
    fn samples_up_to_the_maximum() {
        let at = RoadmapOptions::default().with_samples(MAX_SAMPLES);
        assert!(at.validate().is_ok());
        let e = at.with_samples(MAX_SAMPLES + 1).validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            "option `samples` is 2147483648, but it must be below 2^31"
        );
    }

    #[test]
    fn k_star() {
        let k = Connection::KStar.k_for(1000, 2).unwrap();
        // (e + e/2) ln 1000 = 4.077 * 6.908 = 28.2
        assert_eq!(k, 29);
    }

    #[cfg(feature = "serde")]
    #[test]
    fn json_round_trip_and_errors() {
        let json = r#"{"samples": 50, "k": 5, "sampler": "gaussian", "sigma": 0.5,
                       "connect": "forest", "metric": "max", "max_samples": 400,
                       "timeout": 2.5, "smooth": false, "resolution": 0.01}"#;
        let o: PlanOptions = serde_json::from_str(json).unwrap();
        assert_eq!(o.roadmap.samples, 50);
        assert_eq!(
            o.roadmap.connection,
            Connection::KNearest(NonZeroUsize::new(5).unwrap())
        );
        assert_eq!(
            o.roadmap.sampler,
            SamplerKind::Gaussian { sigma: Some(0.5) }
        );
        assert_eq!(o.roadmap.strategy, ConnectStrategy::Forest);
        assert_eq!(o.roadmap.metric, Metric::ConfigMax);
        assert_eq!(o.max_samples, Some(400));
        assert_eq!(o.timeout, Some(Duration::from_millis(2500)));
        assert_eq!(o.smooth, None);
        let back: PlanOptions = serde_json::from_str(&serde_json::to_string(&o).unwrap()).unwrap();
        assert_eq!(back, o);
        let d: PlanOptions = serde_json::from_str("{}").unwrap();
        assert_eq!(d, PlanOptions::default());
        assert!(serde_json::from_str::<PlanOptions>(r#"{"k": 0}"#).is_err());
        assert!(serde_json::from_str::<PlanOptions>(r#"{"bogus": 1}"#).is_err());
        assert!(serde_json::from_str::<PlanOptions>(r#"{"k": 3, "radius": 1.0}"#).is_err());
        let r: RoadmapOptions =
            serde_json::from_str(r#"{"connection": "k-star", "sampler": "bridge"}"#).unwrap();
        assert_eq!(r.connection, Connection::KStar);
        assert_eq!(r.sampler, SamplerKind::Bridge { sigma: None });
    }

    /// No time limit survives JSON, which has no infinity (it came back as the default 10 s);
    /// a limit written `"inf"` or `"Infinity"` reads as none too.
    #[test]
    fn no_timeout_round_trips() {
        let o = PlanOptions::default().with_timeout(None);
        let json = serde_json::to_string(&o).unwrap();
        assert!(json.contains(r#""timeout":"inf""#), "{json}");
        let back: PlanOptions = serde_json::from_str(&json).unwrap();
        assert_eq!(back.timeout, None);
        for text in [r#"{"timeout": "Infinity"}"#, r#"{"timeout": "inf"}"#] {
            let o: PlanOptions = serde_json::from_str(text).unwrap();
            assert_eq!(o.timeout, None, "{text}");
        }
        let e = serde_json::from_str::<PlanOptions>(r#"{"timeout": "soon"}"#).unwrap_err();
        assert!(
            e.to_string()
                .contains(r#"invalid value: the string "soon" for a timeout"#),
            "{e}"
        );
    }
}
