//! The resolved, validated job (ripgrep's "hiargs"): loads the scene, merges command-line flags
//! over the scene's `[planner]` table over the library defaults, and owns the glue between the
//! planner, the scene and the trajectory crates.

use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::time::Duration;

use prm_core::{
    ConnectStrategy, Connection, Metric, PlanOptions, QueryIndex, QueryIndexDeclined, SamplerKind,
    SmoothOptions,
};
use prm_scene::{ArmEdgeCheck, CheckerOptions, ConnectKind, Scene, SceneCheckers};

use crate::args::{PlannerFlags, QueryFlags, parse_numbers};
use crate::error::{CliError, CliResult};

/// A loaded scene with its checkers, ready to plan in.
pub struct LoadedScene {
    /// The scene as loaded.
    pub scene: Scene,
    /// The space and collision checkers (at the merged resolution).
    pub checkers: SceneCheckers,
    /// The file it came from, for messages.
    pub origin: String,
}

/// Parses `--edge-check`.
pub fn edge_check_of(flag: Option<&str>) -> CliResult<Option<ArmEdgeCheck>> {
    flag.map(|s| {
        s.parse::<ArmEdgeCheck>().map_err(|_| {
            CliError::input(format!(
                "--edge-check is '{s}', but it must be certified or sampled"
            ))
        })
    })
    .transpose()
}

/// Loads the scene at `path` with the checker settings of the planner flags (`--resolution`,
/// `--edge-check`) over the scene's.
pub fn load_scene_for(path: &Path, flags: &PlannerFlags) -> CliResult<LoadedScene> {
    let edge_check = edge_check_of(flags.edge_check.as_deref())?;
    load_scene_with(path, flags.resolution, edge_check)
}

/// Loads the scene at `path`; `resolution` (from a flag) overrides the scene's.
pub fn load_scene(path: &Path, resolution: Option<f64>) -> CliResult<LoadedScene> {
    load_scene_with(path, resolution, None)
}

/// Loads the scene at `path` with optional overrides of its resolution and arm edge check.
pub fn load_scene_with(
    path: &Path,
    resolution: Option<f64>,
    edge_check: Option<ArmEdgeCheck>,
) -> CliResult<LoadedScene> {
    let scene = Scene::from_path(path).map_err(|e| CliError::input(e.to_string()))?;
    crate::output::note_input(path, "the scene");
    let checkers = match (resolution, edge_check) {
        (None, None) => scene.checkers(),
        (r, c) => scene
            .checkers_with(&CheckerOptions {
                resolution: r,
                edge_check: c,
            })
            .map_err(|e| CliError::input(format!("--resolution: {e}")))?,
    };
    Ok(LoadedScene {
        scene,
        checkers,
        origin: path.display().to_string(),
    })
}

/// Merges `flags` over the scene's `[planner]` table over the library defaults (`origin`
/// names the scene's file in messages about its keys).
pub fn plan_options(
    scene: &Scene,
    origin: &str,
    flags: &PlannerFlags,
    smooth: bool,
) -> CliResult<PlanOptions> {
    let file = scene.planner();
    let mut opts = PlanOptions::default();
    let samples = flags
        .samples
        .or(file.samples)
        .unwrap_or(opts.roadmap.samples);
    // the source of the count, for messages: the flag, or the scene file's key
    let samples_source = if flags.samples.is_some() || file.samples.is_none() {
        "--samples".to_string()
    } else {
        format!("{origin}: planner.samples")
    };
    if samples == 0 {
        return Err(CliError::input(format!(
            "{samples_source} is 0, but it must be at least 1"
        )));
    }
    opts.roadmap.samples = samples;
    opts.roadmap.connection = if flags.prm_star {
        Connection::KStar
    } else {
        match flags.k.or(file.k) {
            None => opts.roadmap.connection,
            Some(k) => Connection::KNearest(
                NonZeroUsize::new(k)
                    .ok_or_else(|| CliError::input("--k is 0, but it must be at least 1"))?,
            ),
        }
    };
    fits_in_memory(
        &samples_source,
        samples,
        scene.space().dof(),
        &opts.roadmap.connection,
    )?;
    let seed = flags.seed.or(file.seed).unwrap_or(opts.roadmap.seed);
    opts.roadmap.seed = seed;
    if let Some(m) = &flags.metric {
        opts.roadmap.metric = Metric::from_name(m).ok_or_else(|| {
            CliError::input(format!(
                "--metric is '{m}', but it must be euclidean, max, workspace-euclidean or workspace-max"
            ))
        })?;
    } else if let Some(m) = file.metric {
        opts.roadmap.metric = m;
    }
    let sampler = match &flags.sampler {
        Some(s) => match s.as_str() {
            "uniform" => Some(prm_scene::SamplerKind::Uniform),
            "gaussian" => Some(prm_scene::SamplerKind::Gaussian),
            "bridge" => Some(prm_scene::SamplerKind::Bridge),
            other => {
                return Err(CliError::input(format!(
                    "--sampler is '{other}', but it must be uniform, gaussian or bridge"
                )));
            }
        },
        None => file.sampler,
    };
    if let Some(s) = sampler {
        opts.roadmap.sampler = match s {
            prm_scene::SamplerKind::Uniform => SamplerKind::Uniform,
            prm_scene::SamplerKind::Gaussian => SamplerKind::Gaussian { sigma: None },
            prm_scene::SamplerKind::Bridge => SamplerKind::Bridge { sigma: None },
        };
    }
    let connect = match &flags.connect {
        Some(c) => match c.as_str() {
            "graph" => Some(ConnectKind::Graph),
            "forest" => Some(ConnectKind::Forest),
            other => {
                return Err(CliError::input(format!(
                    "--connect is '{other}', but it must be graph or forest"
                )));
            }
        },
        None => file.connect,
    };
    if let Some(c) = connect {
        opts.roadmap.strategy = match c {
            ConnectKind::Graph => ConnectStrategy::Graph,
            ConnectKind::Forest => ConnectStrategy::Forest,
        };
    }
    if let Some(m) = flags.max_samples.or(file.max_samples) {
        if m == 0 {
            return Err(CliError::input(
                "--max-samples is 0, but it must be at least 1",
            ));
        }
        // the budget counts every sample drawn, those in collision too: one below the
        // samples asked for cannot give them (it was capped silently, ending in no path)
        if m < samples as u64 {
            let from_file = flags.max_samples.is_none();
            let budget = if from_file {
                format!("{origin}: planner.max_samples = {m}")
            } else {
                format!("--max-samples {m}")
            };
            let asked = match (flags.samples.is_some(), file.samples.is_some(), from_file) {
                (true, _, _) => format!("--samples {samples}"),
                (false, true, true) => format!("planner.samples = {samples}"),
                (false, true, false) => format!("planner.samples = {samples} of {origin}"),
                (false, false, _) => format!("the default --samples {samples}"),
            };
            return Err(CliError::input(format!(
                "{budget} is below {asked}: the budget counts every sample drawn, those in collision too, so the roadmap could not reach its {samples} collision-free samples"
            )));
        }
        opts.max_samples = Some(m);
    }
    if let Some(t) = flags.timeout.or(file.timeout) {
        // (`inf`, or a number too large for a float, is no time limit)
        if t.is_nan() || t <= 0.0 {
            return Err(CliError::input(format!(
                "--timeout is {t}, but it must be a positive number of seconds"
            )));
        }
        opts.timeout = Duration::try_from_secs_f64(t).ok();
    }
    opts.smooth = smooth.then(|| SmoothOptions::default().with_seed(seed));
    opts.validate()
        .map_err(|e| CliError::input(format!("planner settings: {e}")))?;
    Ok(opts)
}

/// Refuses a roadmap of `samples` nodes that would not fit in this machine's memory (an
/// estimate, from `MemTotal` of `/proc/meminfo`; nothing is refused where that is not known):
/// a mistyped `--samples` should be an error at once, not an out-of-memory abort minutes later.
/// A lower bound: growth beyond `samples` (plan's growing until solved, the nodes of a roadmap
/// being extended) is not counted.
fn fits_in_memory(source: &str, samples: usize, dof: usize, connection: &Connection) -> CliResult {
    let Some(total) = total_memory_bytes() else {
        return Ok(());
    };
    // measured roadmaps hold 250-420 bytes a node at k = 10 (docs/benchmarks.md) and a build
    // needs its candidate lists on top: per node, the keys and configuration, the index and
    // states, and about 24 bytes per neighbour
    let k = connection.k_for(samples, dof).unwrap_or(10).min(samples) as f64;
    let need = samples as f64 * (200.0 + 32.0 * dof as f64 + 24.0 * k);
    if need > total as f64 {
        return Err(CliError::input(format!(
            "{source} {samples} with {k} neighbours a node would need about {:.0} GB for the roadmap, more than this machine's {:.0} GB",
            need / 1e9,
            total as f64 / 1e9
        )));
    }
    Ok(())
}

/// The machine's memory in bytes (`MemTotal` of `/proc/meminfo`), if known.
fn total_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// The start and goal: from the flags when given, else from the scene's `[query]`; checked
/// against the scene (dimension, bounds, collisions naming the obstacle).
pub fn query_of(loaded: &LoadedScene, flags: &QueryFlags) -> CliResult<(Vec<f64>, Vec<f64>)> {
    let pick = |flag: &Option<String>, name: &str, scene_value: Option<&[f64]>| match flag {
        Some(text) => parse_numbers(&format!("--{name}"), text).map_err(CliError::input),
        None => scene_value.map(<[f64]>::to_vec).ok_or_else(|| {
            CliError::input(format!(
                "{}: there is no [query] {name} in the scene; give --{name}",
                loaded.origin
            ))
        }),
    };
    let start = pick(&flags.start, "start", loaded.scene.query_start())?;
    let goal = pick(&flags.goal, "goal", loaded.scene.query_goal())?;
    loaded.scene.check_query(&start, &goal).map_err(|e| {
        // an end taken from the scene file is named by its key there
        let given = match e.which() {
            "start" => flags.start.is_some(),
            _ => flags.goal.is_some(),
        };
        // (one given by a flag is named by the flag, checked against the scene's bounds)
        if given {
            CliError::input(format!("--{}: {e} (scene of {})", e.which(), loaded.origin))
        } else {
            CliError::input(format!("{}: query.{e}", loaded.origin))
        }
    })?;
    Ok((start, goal))
}

/// Worker threads allowed per core: more only cost memory (a stack each) and time, and
/// thousands can exhaust what the process may map (the runtime then aborts).
const MAX_THREADS_PER_CORE: usize = 4;

/// The most worker threads `--threads` accepts: [`MAX_THREADS_PER_CORE`] per core, at least
/// 64.
fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (cores * MAX_THREADS_PER_CORE).max(64)
}

/// Runs `f` on a rayon pool of `threads` workers (all cores when `None`); more than
/// [`max_threads`] is refused.
pub fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> CliResult<T> {
    match threads {
        None => Ok(f()),
        Some(0) => Err(CliError::input("--threads is 0, but it must be at least 1")),
        Some(n) if n > max_threads() => Err(CliError::input(format!(
            "--threads {n} is more than prm runs here: at most {} (the larger of 64 and {MAX_THREADS_PER_CORE} per core; the result does not depend on the count)",
            max_threads()
        ))),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| CliError::input(format!("--threads {n}: {e}")))?;
            Ok(pool.install(f))
        }
    }
}

/// A roadmap file loaded with the scene it was built for.
pub struct RoadmapFile {
    /// The roadmap.
    pub roadmap: prm_core::Roadmap,
    /// The scene embedded in the file.
    pub scene: Scene,
    /// The file's size in bytes.
    pub file_bytes: u64,
    /// The collision-check resolution the roadmap was built with.
    pub resolution: f64,
    /// How its arm motions were checked (`None` for files that do not say).
    pub edge_check: Option<ArmEdgeCheck>,
    /// The file, for messages.
    pub origin: String,
    /// Time spent reading and rebuilding it.
    pub load_time: Duration,
    /// The caches of the file that loading left out (damaged, or not made for its roadmap).
    pub ignored: Vec<prm_core::IgnoredCache>,
    /// Whether the file held a query index that loading kept.
    pub had_index: bool,
    /// The scene file the roadmap was made for, when its metadata says (see
    /// [`roadmap_meta`]).
    pub scene_file: Option<PathBuf>,
}

impl RoadmapFile {
    /// Tells the user, on stderr, of the caches loading left out (as a JSON object with
    /// `json`), so that a damaged file does not pass unnoticed: the roadmap is whole, but the
    /// first query computes them again.
    pub fn warn_ignored(&self, json: bool) {
        for cache in &self.ignored {
            let again = match cache {
                prm_core::IgnoredCache::QueryIndex => {
                    "queries use A* with landmarks (give --index to make a new one)"
                }
                _ => "it is made again when the first query needs it",
            };
            let note = format!(
                "{}: the saved {cache} is damaged or was not made for this roadmap; it was left out, and {again}",
                self.origin
            );
            if json {
                errln!("{}", serde_json::json!({ "warning": note }));
            } else {
                errln!("prm: warning: {note}");
            }
        }
    }
}

/// The metadata blob of roadmap files written by the CLI: `key=value` lines; `scene_file`,
/// the absolute path of the scene file the roadmap was built or revalidated for, when known
/// (and on one line), so that a later query can tell when that file has changed.
pub fn roadmap_meta(
    resolution: f64,
    edge_check: ArmEdgeCheck,
    scene_file: Option<&Path>,
) -> String {
    let mut meta = format!(
        "resolution={resolution}\nedge_check={edge_check}\nwriter=prm {}\n",
        env!("CARGO_PKG_VERSION")
    );
    if let Some(f) = scene_file
        .and_then(|f| std::fs::canonicalize(f).ok())
        .and_then(|f| f.to_str().map(str::to_string))
        .filter(|f| !f.contains(['\n', '\r']))
    {
        meta.push_str(&format!("scene_file={f}\n"));
    }
    meta
}

/// How a scene is named in summaries and messages: its `name`, else the file it was loaded
/// from (as `prm plan` names it by the path it was given; for a roadmap, the scene file its
/// metadata records), else `unnamed`.
pub fn scene_label(scene: &Scene, file: Option<&Path>) -> String {
    match (scene.name(), file) {
        (Some(name), _) => name.to_string(),
        (None, Some(file)) => file.display().to_string(),
        (None, None) => "unnamed".to_string(),
    }
}

/// The scene file a roadmap's metadata names (see [`roadmap_meta`]), if any.
pub fn scene_file_of(meta: &[u8]) -> Option<PathBuf> {
    meta_value(meta, "scene_file")
        .filter(|f| !f.is_empty())
        .map(PathBuf::from)
}

/// A warning when the scene file `file` was built for has changed since (its robot, bounds
/// or obstacles differ from the roadmap's own copy): a query without `--scene` then answers
/// in the saved scene, which should not happen unnoticed. Nothing is said when the file is
/// not known, gone or unreadable (a roadmap moved to another machine).
pub fn scene_file_changed(file: &RoadmapFile) -> Option<String> {
    let path = file.scene_file.as_ref()?;
    let now = Scene::from_path(path).ok()?;
    let origin = path.display().to_string();
    let saved = &file.scene;
    (now.robot() != saved.robot()
        || now.bounds() != saved.bounds()
        || now.obstacles() != saved.obstacles())
    .then(|| {
        format!(
            "{origin} has changed since {} was made for it (its robot, bounds or obstacles differ); the roadmap's own copy of the scene is used: give --scene {origin} to revalidate the roadmap against the file",
            file.origin
        )
    })
}

/// The value of `key=` in a metadata blob (the first such line), if any.
fn meta_value<'a>(meta: &'a [u8], key: &str) -> Option<&'a str> {
    std::str::from_utf8(meta)
        .ok()?
        .lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix('=').map(str::trim))
}

/// What a roadmap file's metadata blob says, checked: the collision-check resolution (when
/// given, a positive number the scene's space accepts) and the arm edge check (when given,
/// `sampled` or `certified`). Both keys are optional (files that lack them use the scene's
/// resolution and the default check); a value that is there but wrong is refused, naming the
/// file (`origin`), not ignored.
///
/// # Errors
/// A [`CliError`] (exit 2) naming the file, the key and the value.
pub fn meta_of(
    meta: &[u8],
    scene: &Scene,
    origin: &str,
) -> CliResult<(Option<f64>, Option<ArmEdgeCheck>)> {
    let resolution = match meta_value(meta, "resolution") {
        None => None,
        Some(v) => {
            let r = v.parse::<f64>().ok().filter(|r| r.is_finite() && *r > 0.0);
            let Some(r) = r else {
                return Err(CliError::input(format!(
                    "cannot load {origin}: its metadata says resolution={}, which is not a positive number",
                    v.chars().take(40).collect::<String>()
                )));
            };
            if let Err(e) = scene.space().with_resolution(r) {
                return Err(CliError::input(format!(
                    "cannot load {origin}: its metadata says resolution={}, which its scene does not accept: {e}",
                    prm_trajectory::error::Num(r)
                )));
            }
            Some(r)
        }
    };
    let edge_check = match meta_value(meta, "edge_check") {
        None => None,
        Some(v) => Some(v.parse::<ArmEdgeCheck>().map_err(|e| {
            CliError::input(format!(
                "cannot load {origin}: its metadata says edge_check={}: {e}",
                v.chars().take(40).collect::<String>()
            ))
        })?),
    };
    Ok((resolution, edge_check))
}

/// The scene stored in a roadmap file's scene blob (`origin` names the file).
pub fn scene_of_blob(blob: &[u8], origin: &str) -> CliResult<Scene> {
    let text = std::str::from_utf8(blob).map_err(|_| {
        CliError::input(format!(
            "cannot load {origin}: the embedded scene is not UTF-8 text"
        ))
    })?;
    Scene::from_toml_str(text, &format!("the scene embedded in {origin}"))
        .map_err(|e| CliError::input(format!("cannot load {origin}: {e}")))
}

/// Loads a roadmap file and its embedded scene; every failure is one sentence naming the
/// file (exit 2).
pub fn load_roadmap_file(path: &Path) -> CliResult<RoadmapFile> {
    let origin = path.display().to_string();
    let t = std::time::Instant::now();
    let loaded = prm_core::Roadmap::load(path)
        .map_err(|e| CliError::input(format!("cannot load {origin}: {e}")))?;
    let load_time = t.elapsed();
    let scene = scene_of_blob(&loaded.scene, &origin)?;
    let (resolution, edge_check) = meta_of(&loaded.meta, &scene, &origin)?;
    let resolution = resolution.unwrap_or_else(|| scene.space().resolution());
    if loaded.roadmap.dof() != scene.robot().dof() {
        return Err(CliError::input(format!(
            "cannot load {origin}: its roadmap has {} coordinates per node but its scene's robot has {}",
            loaded.roadmap.dof(),
            scene.robot().dof()
        )));
    }
    // usable nodes lie in the bounds of the scene the roadmap was built for
    prm_core::roadmap::io::check_bounds(&loaded.roadmap, scene.space())
        .map_err(|e| CliError::input(format!("cannot load {origin}: {e}")))?;
    Ok(RoadmapFile {
        roadmap: loaded.roadmap,
        scene,
        file_bytes: loaded.info.file_len,
        resolution,
        edge_check,
        origin,
        load_time,
        had_index: matches!(
            loaded.info.query_index,
            Some(prm_core::SavedIndex::Made { .. })
        ),
        scene_file: scene_file_of(&loaded.meta),
        ignored: loaded.ignored,
    })
}

/// The checkers of `scene` at `resolution`, checking arm motions with `edge_check` (the
/// scene's setting when `None`).
pub fn checkers_at(
    scene: &Scene,
    resolution: f64,
    edge_check: Option<ArmEdgeCheck>,
) -> CliResult<SceneCheckers> {
    scene
        .checkers_with(&CheckerOptions {
            resolution: Some(resolution),
            edge_check,
        })
        .map_err(|e| {
            CliError::input(format!(
                "resolution {}: {e}",
                prm_trajectory::error::Num(resolution)
            ))
        })
}

/// Saves `roadmap` with `scene` embedded at `path`, atomically, with its landmark table
/// (computed now if it is not there yet), and the scene file it is for, when known, in its
/// metadata (see [`roadmap_meta`]); returns the file size.
pub fn save_roadmap(
    path: &Path,
    roadmap: &prm_core::Roadmap,
    scene: (&Scene, Option<&Path>),
    checkers: &SceneCheckers,
) -> CliResult<u64> {
    save_roadmap_with(
        path,
        roadmap,
        scene,
        checkers,
        prm_core::SaveLandmarks::Compute,
    )
}

/// [`save_roadmap`] with a choice of whether to compute the landmark table for the file
/// (`prm build` leaves it to the first query when its time limit has passed: at 10⁶ nodes
/// the table took 5.7 s after a 2 s `--timeout`).
pub fn save_roadmap_with(
    path: &Path,
    roadmap: &prm_core::Roadmap,
    (scene, scene_file): (&Scene, Option<&Path>),
    checkers: &SceneCheckers,
    landmarks: prm_core::SaveLandmarks,
) -> CliResult<u64> {
    crate::output::not_an_input(path)?;
    let resolution = checkers.space().resolution();
    let edge_check = checkers.checker().edge_check();
    let text = scene.to_toml_string().map_err(|e| {
        CliError::input(format!(
            "cannot write {}: the scene cannot be stored: {e}",
            path.display()
        ))
    })?;
    roadmap
        .save_with(
            path,
            text.as_bytes(),
            roadmap_meta(resolution, edge_check, scene_file).as_bytes(),
            landmarks,
        )
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))
}

/// What a roadmap's query index is (see `prm query --index`): made or declined, with how
/// long that took, or `None` for a decision saved with the roadmap.
pub type IndexDecision = (Result<QueryIndex, QueryIndexDeclined>, Option<Duration>);

/// Prepares `roadmap` for many queries (`prm build --index`, `prm query --index`); a
/// decision it already has (loaded with it) is kept and reported as saved.
pub fn prepare_index(roadmap: &prm_core::Roadmap) -> IndexDecision {
    if let Some(saved) = roadmap.query_index_decision() {
        return (saved, None);
    }
    let t = std::time::Instant::now();
    let made = roadmap.prepare_queries();
    (made, Some(t.elapsed()))
}

/// The `index` line of `prm build` and `prm query`: what the query index is and where it
/// came from.
pub fn index_sentence((made, time): &IndexDecision) -> String {
    use crate::commands::plan::ms;
    match (made, time) {
        (Ok(i), Some(t)) => format!(
            "index      contraction hierarchy with {} shortcuts ({:.1} MB) in {:.1} ms; queries search it",
            i.shortcuts,
            i.memory_bytes as f64 / 1e6,
            ms(*t)
        ),
        (Ok(i), None) => format!(
            "index      contraction hierarchy with {} shortcuts ({:.1} MB), saved with the roadmap; queries search it",
            i.shortcuts,
            i.memory_bytes as f64 / 1e6
        ),
        (Err(why), Some(t)) => format!(
            "index      declined after {:.1} ms: {why}; queries use A* with landmarks",
            ms(*t)
        ),
        (Err(why), None) => format!(
            "index      declined when the roadmap was saved: {why}; queries use A* with landmarks"
        ),
    }
}

/// The JSON fields of an index decision: `index_ms` (null when saved with the roadmap),
/// `index_shortcuts` (null when declined), `index_declined` (the reason, or null).
pub fn index_json(decision: Option<&IndexDecision>) -> serde_json::Value {
    let ms = decision.and_then(|d| d.1).map(crate::commands::plan::ms);
    let made = decision.and_then(|d| d.0.ok());
    let declined = decision.and_then(|d| d.0.err()).map(|e| e.to_string());
    serde_json::json!({
        "index_ms": ms,
        "index_shortcuts": made.map(|i| i.shortcuts),
        "index_declined": declined,
        // (read with the roadmap from its file, not made by this run)
        "index_loaded": decision.is_some_and(|d| d.1.is_none()),
    })
}

/// `a` with the fields of the JSON object `b` added (both objects).
pub fn merged(mut a: serde_json::Value, b: serde_json::Value) -> serde_json::Value {
    if let (Some(a), serde_json::Value::Object(b)) = (a.as_object_mut(), b) {
        a.extend(b);
    }
    a
}

/// Bytes as `12.3 MB`.
pub fn human_bytes(n: u64) -> String {
    // decimal units, as `prm bench` and the index sizes print them (a kB is 1000 bytes)
    let x = n as f64;
    match n {
        n if n >= 1_000_000_000 => format!("{:.2} GB", x / 1e9),
        n if n >= 1_000_000 => format!("{:.1} MB", x / 1e6),
        n if n >= 1_000 => format!("{:.1} kB", x / 1e3),
        n => format!("{n} B"),
    }
}

#[cfg(test)]
mod tests {
    use super::human_bytes;

    #[test]
    fn sizes_are_in_decimal_units() {
        assert_eq!(human_bytes(999), "999 B");
        assert_eq!(human_bytes(197_187), "197.2 kB");
        assert_eq!(human_bytes(7_738_333), "7.7 MB");
        assert_eq!(human_bytes(2_500_000_000), "2.50 GB");
    }
}
