//! Adapters from scenes, roadmaps, paths and trajectories to the plain drawing model of
//! [`crate::render`], plus the shared `--picture`, `--plot` and `--html` writers.

use std::path::Path as FsPath;

use prm_core::{Path, Roadmap};
use prm_scene::{Robot, Scene, Shape as SceneShape};
use prm_trajectory::TimedPath;

use crate::error::{CliError, CliResult};
use crate::output::write_atomic;
use crate::render::cspace::CSpaceDrawing;
use crate::render::html::{HtmlAnimation, RobotDrawing, render_html};
use crate::render::scene::{
    ArmDrawing, Projection, RoadmapDrawing, SceneDrawing, Shape, render_scene,
};
use crate::render::traj::{TrajPlot, render_traj};
use crate::render::{Format, parse_size};

/// Largest number of roadmap nodes drawn; bigger roadmaps are drawn as their first nodes in
/// id order (with the edges among them) so that pictures stay readable and small.
pub const MAX_DRAWN_NODES: usize = 20_000;

/// Faint arm poses drawn between start and goal.
const ARM_POSES: usize = 12;

/// Parses `--projection` (`xy`, `xz` or `yz`; default `xy`) for a scene whose workspace has
/// `dim` dimensions: in 2-D only `xy` means anything, and another value is an error rather
/// than silently ignored.
pub fn projection_for(name: Option<&str>, dim: usize) -> CliResult<Projection> {
    if let (Some(p @ ("xz" | "yz")), true) = (name, dim < 3) {
        return Err(CliError::input(format!(
            "--projection is '{p}', but the scene's workspace is {dim}-D: only xy applies"
        )));
    }
    match name.unwrap_or("xy") {
        "xy" => Ok(Projection::XY),
        "xz" => Ok(Projection::XZ),
        "yz" => Ok(Projection::YZ),
        other => Err(CliError::input(format!(
            "--projection is '{other}', but it must be xy, xz or yz"
        ))),
    }
}

/// Projects a workspace or configuration point into the drawing plane.
fn plane(scene: &Scene, proj: Projection, q: &[f64]) -> [f64; 2] {
    match scene.robot() {
        Robot::Point(_) if q.len() >= 3 => proj.point([q[0], q[1], q[2]]),
        _ => [
            q.first().copied().unwrap_or(0.0),
            q.get(1).copied().unwrap_or(0.0),
        ],
    }
}

/// The drawing-plane bounds of the scene's workspace.
fn workspace_bounds(scene: &Scene, proj: Projection) -> [[f64; 2]; 2] {
    match scene.robot() {
        Robot::Point(p) if p.dim() == 3 => {
            let b = scene.bounds();
            proj.bounds([[b[0][0], b[1][0], b[2][0]], [b[0][1], b[1][1], b[2][1]]])
        }
        Robot::Point(_) => {
            let b = scene.bounds();
            [[b[0][0], b[1][0]], [b[0][1], b[1][1]]]
        }
        Robot::PlanarArm(arm) => {
            let [bx, by] = arm.base();
            let r = arm.reach() + arm.link_radius();
            let mut lo = [bx - r, by - r];
            let mut hi = [bx + r, by + r];
            for o in scene.obstacles() {
                let (a, b) = match &o.shape {
                    SceneShape::Box { min, max } => ([min[0], min[1]], [max[0], max[1]]),
                    SceneShape::Circle { center, radius } => (
                        [center[0] - radius, center[1] - radius],
                        [center[0] + radius, center[1] + radius],
                    ),
                    SceneShape::Polygon { points } => {
                        let mut a = [f64::INFINITY; 2];
                        let mut b = [f64::NEG_INFINITY; 2];
                        for p in points {
                            for i in 0..2 {
                                a[i] = a[i].min(p[i]);
                                b[i] = b[i].max(p[i]);
                            }
                        }
                        (a, b)
                    }
                    _ => continue,
                };
                for i in 0..2 {
                    lo[i] = lo[i].min(a[i]);
                    hi[i] = hi[i].max(b[i]);
                }
            }
            [lo, hi]
        }
        _ => {
            let b = scene.bounds();
            let y = b.get(1).copied().unwrap_or(b[0]);
            [[b[0][0], y[0]], [b[0][1], y[1]]]
        }
    }
}

/// The obstacles in the drawing plane.
fn obstacles(scene: &Scene, proj: Projection) -> Vec<Shape> {
    scene
        .obstacles()
        .iter()
        .filter_map(|o| match &o.shape {
            SceneShape::Box { min, max } if min.len() == 3 && max.len() == 3 => {
                Some(proj.aabb([min[0], min[1], min[2]], [max[0], max[1], max[2]]))
            }
            SceneShape::Box { min, max } => Some(Shape::rect([min[0], min[1]], [max[0], max[1]])),
            SceneShape::Circle { center, radius } => Some(Shape::circle(*center, *radius)),
            SceneShape::Sphere { center, radius } => Some(proj.sphere(*center, *radius)),
            SceneShape::Polygon { points } => Some(Shape::polygon(points.clone())),
            #[allow(unreachable_patterns)]
            _ => None,
        })
        .collect()
}

/// The roadmap's nodes (at most [`MAX_DRAWN_NODES`]) and edges among them, mapped by `f`,
/// coloured by the components of the whole roadmap (not of the drawn part: a roadmap drawn
/// as its first nodes would otherwise fall apart into false components).
fn roadmap_drawing(roadmap: &Roadmap, f: impl Fn(&[f64]) -> [f64; 2]) -> RoadmapDrawing {
    use prm_core::{EdgeState, NodeState};
    let valid = |i: usize| roadmap.node_states().get(i) != Some(&NodeState::Invalid);
    // the roadmap's components as Roadmap::components ranks them (largest first; invalid
    // nodes, kept for revalidation, are in none, as prm info counts them)
    let ranked = roadmap.components();
    let mut rank = vec![usize::MAX; roadmap.node_count()];
    for (r, c) in ranked.iter().enumerate() {
        for id in c {
            rank[id.index()] = r;
        }
    }
    let component_sizes: Vec<usize> = ranked.iter().map(Vec::len).collect();

    let n = roadmap.node_count().min(MAX_DRAWN_NODES);
    // invalid nodes and edges (kept for revalidation) are not part of the roadmap a query
    // uses: they are not drawn (an invalid node would show as a component of its own)
    let mut drawn = vec![usize::MAX; n];
    let mut nodes = Vec::with_capacity(n);
    let mut component = Vec::with_capacity(n);
    for (id, q) in roadmap.nodes().take(n) {
        if valid(id.index()) {
            drawn[id.index()] = nodes.len();
            nodes.push(f(q));
            component.push(rank[id.index()]);
        }
    }
    let mut edges = Vec::new();
    let mut unchecked = Vec::new();
    for (e, (a, b, _)) in roadmap.edges().enumerate() {
        let (Some(&a), Some(&b)) = (drawn.get(a.index()), drawn.get(b.index())) else {
            continue;
        };
        if a == usize::MAX || b == usize::MAX {
            continue;
        }
        match roadmap.edge_state(e) {
            Some(EdgeState::Valid) => edges.push((a, b)),
            // not checked yet (Lazy PRM): it may cross an obstacle
            Some(EdgeState::Unchecked) => unchecked.push((a, b)),
            // in collision, kept for revalidation; or a state this version does not know
            _ => {}
        }
    }
    RoadmapDrawing {
        nodes,
        edges,
        unchecked,
        component,
        component_sizes,
    }
}

/// What to draw in a scene picture.
#[derive(Default)]
pub struct ScenePicture<'a> {
    /// The roadmap, if any.
    pub roadmap: Option<&'a Roadmap>,
    /// The raw path, if any.
    pub raw: Option<&'a Path>,
    /// The smoothed path, if any.
    pub smooth: Option<&'a Path>,
    /// Start configuration.
    pub start: Option<&'a [f64]>,
    /// Goal configuration.
    pub goal: Option<&'a [f64]>,
    /// The plane a 3-D scene is projected onto.
    pub projection: Option<Projection>,
}

/// Builds the drawing of `scene` with the given roadmap and paths.
pub fn scene_drawing(scene: &Scene, what: &ScenePicture<'_>) -> SceneDrawing {
    let proj = what.projection.unwrap_or(Projection::XY);
    let mut d = SceneDrawing::new(workspace_bounds(scene, proj));
    d.title = scene.name().unwrap_or("scene").to_string();
    d.obstacles = obstacles(scene, proj);
    let waypoints = |p: Option<&Path>| -> Vec<Vec<f64>> {
        p.map(|p| p.waypoints().map(<[f64]>::to_vec).collect())
            .unwrap_or_default()
    };
    match scene.robot() {
        Robot::Point(p) => {
            if p.dim() == 3 {
                d = d.with_projection(proj);
            }
            d.start = what.start.map(|q| plane(scene, proj, q));
            d.goal = what.goal.map(|q| plane(scene, proj, q));
            d.roadmap = what
                .roadmap
                .map(|r| roadmap_drawing(r, |q| plane(scene, proj, q)));
            d.raw_path = waypoints(what.raw)
                .iter()
                .map(|q| plane(scene, proj, q))
                .collect();
            d.smooth_path = waypoints(what.smooth)
                .iter()
                .map(|q| plane(scene, proj, q))
                .collect();
        }
        Robot::PlanarArm(arm) => {
            let path = waypoints(what.smooth.or(what.raw));
            let dense = densify(&path, ARM_POSES * 4);
            let mut poses = ArmDrawing::sample_poses(&dense, ARM_POSES);
            if poses.is_empty() {
                poses = [what.start, what.goal]
                    .into_iter()
                    .flatten()
                    .map(<[f64]>::to_vec)
                    .collect();
            }
            let drawing = ArmDrawing {
                base: arm.base(),
                link_lengths: arm.links().to_vec(),
                link_radius: arm.link_radius(),
                poses,
            };
            let tip = |q: &[f64]| *drawing.joint_positions(q).last().unwrap_or(&drawing.base);
            d.start = what.start.map(tip);
            d.goal = what.goal.map(tip);
            // an arm's roadmap is drawn at its nodes' tip positions (edges as straight lines
            // between them, a sketch of where the tip can go)
            d.roadmap = what.roadmap.map(|r| roadmap_drawing(r, tip));
            d.raw_path = densify(&waypoints(what.raw), 200)
                .iter()
                .map(|q| tip(q))
                .collect();
            d.smooth_path = dense_tip_path(&path, &tip);
            if arm.links().len() == 2 {
                d.cspace = Some(cspace_panel(scene, what));
            }
            d.arm = Some(drawing);
        }
        _ => {}
    }
    d
}

fn dense_tip_path(path: &[Vec<f64>], tip: &impl Fn(&[f64]) -> [f64; 2]) -> Vec<[f64; 2]> {
    densify(path, 200).iter().map(|q| tip(q)).collect()
}

/// The configuration-space panel of a 2-joint arm.
fn cspace_panel(scene: &Scene, what: &ScenePicture<'_>) -> CSpaceDrawing {
    let b = scene.bounds();
    let bounds = [[b[0][0], b[1][0]], [b[0][1], b[1][1]]];
    let checker = scene.checker();
    let mut c = CSpaceDrawing::sample(bounds, [200, 200], |a, b| {
        checker.first_collision(&[a, b]).is_some()
    });
    let two = |q: &[f64]| [q[0], q[1]];
    c.start = what.start.map(two);
    c.goal = what.goal.map(two);
    c.roadmap = what.roadmap.map(|r| roadmap_drawing(r, two));
    c.raw_path = what
        .raw
        .map(|p| p.waypoints().map(two).collect())
        .unwrap_or_default();
    c.smooth_path = what
        .smooth
        .map(|p| p.waypoints().map(two).collect())
        .unwrap_or_default();
    c
}

/// Splits the polyline `path` into about `n` points evenly spaced by arc length (keeping every
/// waypoint), so that joint-space segments draw as the curves the tip really follows.
fn densify(path: &[Vec<f64>], n: usize) -> Vec<Vec<f64>> {
    if path.len() < 2 {
        return path.to_vec();
    }
    let seg = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let total: f64 = path.windows(2).map(|w| seg(&w[0], &w[1])).sum();
    let step = if total > 0.0 {
        total / n.max(1) as f64
    } else {
        1.0
    };
    let mut out = vec![path[0].clone()];
    for w in path.windows(2) {
        let k = ((seg(&w[0], &w[1]) / step).ceil() as usize).max(1);
        for i in 1..=k {
            let t = i as f64 / k as f64;
            out.push(
                w[0].iter()
                    .zip(&w[1])
                    .map(|(a, b)| a + t * (b - a))
                    .collect(),
            );
        }
    }
    out
}

/// Resolves `--size` (or the default of the drawing).
pub fn size_of(size: Option<&str>, default: (u32, u32)) -> CliResult<(u32, u32)> {
    match size {
        None => Ok(default),
        Some(s) => parse_size(s).map_err(|e| CliError::input(format!("--size: {e}"))),
    }
}

/// The format of the picture that `flag` (`--plot`, `--picture`, `-o`) writes to `file`: its
/// name's extension's (`.svg` or `.png`, in any case), or SVG for a device or a pipe, written
/// in place (`/dev/null`, where a `--trajectory` is CSV).
///
/// # Errors
/// A [`CliError`] (exit 2) naming `flag` and `file`: another extension or none, standard
/// output (which takes the command's own output), or a name that cannot be an output (a
/// folder, a new file in `/dev`).
pub fn picture_format(flag: &str, file: &FsPath) -> CliResult<Format> {
    use crate::output::{Target, target_of};
    let refused = |why: String| CliError::input(format!("{flag} {}: {why}", file.display()));
    match target_of(file) {
        Ok(Target::File) => Format::from_path(file).map_err(|e| refused(e.to_string())),
        Ok(Target::Direct | Target::Stderr) => Ok(Format::Svg),
        Ok(Target::Stdout) => Err(refused(
            "a picture is not written to standard output; name a file ending in .svg or .png, or a device such as /dev/null".to_string(),
        )),
        Err(why) => Err(refused(why)),
    }
}

/// Renders and writes a scene picture (format by [`picture_format`]; `flag` names the file
/// in its errors).
pub fn write_scene_picture(
    flag: &str,
    file: &FsPath,
    scene: &Scene,
    what: &ScenePicture<'_>,
    size: Option<&str>,
) -> CliResult {
    let format = picture_format(flag, file)?;
    let drawing = scene_drawing(scene, what);
    let size = size_of(size, drawing.default_size())?;
    let bytes = render_scene(&drawing, format, size)
        .map_err(|e| CliError::input(format!("drawing {}: {e}", file.display())))?;
    write_atomic(file, &bytes)
}

/// The trajectory plot of `samples` (times and joint states).
pub fn traj_plot(
    samples: &[(f64, prm_trajectory::JointState)],
    via_times: &[f64],
    vmax: Option<Vec<f64>>,
    amax: Option<Vec<f64>>,
    unit: &str,
) -> TrajPlot {
    let mut plot = TrajPlot::new();
    for (t, s) in samples {
        plot.push_sample(*t, &s.position, &s.velocity, &s.acceleration);
    }
    plot.via_times = via_times.to_vec();
    plot.vmax = vmax;
    plot.amax = amax;
    plot.unit = unit.to_string();
    plot
}

/// Renders and writes a trajectory plot, the file of `--plot` (format by [`picture_format`]).
pub fn write_traj_plot(file: &FsPath, plot: &TrajPlot, size: Option<&str>) -> CliResult {
    let format = picture_format("--plot", file)?;
    let size = size_of(size, crate::render::DEFAULT_TRAJ_SIZE)?;
    let bytes = render_traj(plot, format, size)
        .map_err(|e| CliError::input(format!("drawing {}: {e}", file.display())))?;
    write_atomic(file, &bytes)
}

/// The unit of a scene's configuration coordinates.
pub fn unit_of(scene: &Scene) -> &'static str {
    match scene.robot() {
        Robot::Point(_) => "m",
        _ => "rad",
    }
}

/// Writes the self-contained HTML animation of `timed` in `scene`.
pub fn write_html(
    file: &FsPath,
    scene: &Scene,
    timed: &TimedPath,
    plot: Option<TrajPlot>,
    frames: usize,
    proj: Projection,
) -> CliResult {
    let robot = match scene.robot() {
        Robot::Point(p) => RobotDrawing::Point { radius: p.radius() },
        Robot::PlanarArm(a) => RobotDrawing::Arm {
            base: a.base(),
            link_lengths: a.links().to_vec(),
            link_radius: a.link_radius(),
        },
        other => {
            return Err(CliError::input(format!(
                "{}: cannot animate a {} robot",
                file.display(),
                other.kind_name()
            )));
        }
    };
    let mut anim = HtmlAnimation::new(workspace_bounds(scene, proj), robot);
    anim.title = format!("{} — prm", scene.name().unwrap_or("scene"));
    anim.obstacles = obstacles(scene, proj);
    let is_3d = matches!(scene.robot(), Robot::Point(p) if p.dim() == 3);
    if is_3d {
        anim.note = Some(proj.note());
    }
    let samples = timed
        .sample_evenly(frames.max(2))
        .map_err(|e| CliError::input(format!("{}: {e}", file.display())))?;
    for (t, s) in samples {
        let q = if is_3d {
            plane(scene, proj, &s.position).to_vec()
        } else {
            s.position
        };
        anim.push(t, q);
    }
    let first = timed.sample(timed.trajectory().start_time()).position;
    let last = timed.sample(timed.trajectory().end_time()).position;
    if let Robot::Point(_) = scene.robot() {
        anim.start = Some(plane(scene, proj, &first));
        anim.goal = Some(plane(scene, proj, &last));
    }
    anim.traj = plot;
    let html =
        render_html(&anim).map_err(|e| CliError::input(format!("{}: {e}", file.display())))?;
    write_atomic(file, html.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    use prm_core::{EdgeState, NodeState, RoadmapOptions, RoadmapParts};

    /// A roadmap of nodes on a line from its parts, with the given edges and states.
    fn roadmap_of(
        n: usize,
        edges: &[(u32, u32)],
        edge_states: Vec<EdgeState>,
        node_states: Vec<NodeState>,
    ) -> Roadmap {
        let nodes: Vec<f64> = (0..n).flat_map(|i| [i as f64, 0.0]).collect();
        Roadmap::from_parts(RoadmapParts {
            dof: 2,
            options: RoadmapOptions::default(),
            key_group: 1,
            key_len: 2,
            nodes,
            keys: Vec::new(),
            edges: edges
                .iter()
                .map(|&(a, b)| (a, b, (f64::from(a) - f64::from(b)).abs()))
                .collect(),
            samples_drawn: n as u64,
            enhance_rounds: 0,
            edge_states,
            node_states,
            checking: Default::default(),
            rejected_edges: Default::default(),
        })
        .unwrap()
    }

    #[test]
    fn a_thinned_roadmap_keeps_its_real_components() {
        // one component: a chain 1 - 2 - ... - (N - 1), and node 0 joined to it only through
        // node N, which is past the drawn nodes; plus one isolated node N + 1
        let big = MAX_DRAWN_NODES as u32;
        let mut edges: Vec<(u32, u32)> = (1..big - 1).map(|i| (i, i + 1)).collect();
        edges.extend([(0, big), (big, 1)]);
        let r = roadmap_of(MAX_DRAWN_NODES + 2, &edges, Vec::new(), Vec::new());
        assert_eq!(r.component_count(), 2);
        let d = roadmap_drawing(&r, |q| [q[0], q[1]]);
        assert_eq!(d.nodes.len(), MAX_DRAWN_NODES);
        // drawn: the chain's edges only (node 0 has none among the drawn nodes) ...
        assert_eq!(d.edges.len(), MAX_DRAWN_NODES - 2);
        // ... but node 0 is in the chain's component, the largest
        assert_eq!(d.component[0], 0);
        assert!(d.component.iter().all(|&c| c == 0));
        let ranked = d.ranked_components();
        assert_eq!(ranked, vec![(0, MAX_DRAWN_NODES + 1), (1, 1)]);
        assert_eq!(ranked.len(), r.component_count());
        // the drawn part alone would have shown two components among the drawn nodes
        let part = RoadmapDrawing::from_edges(d.nodes.clone(), d.edges.clone());
        assert_eq!(part.ranked_components().len(), 2);
    }

    #[test]
    fn components_rank_as_the_roadmaps_do() {
        // components {0, 3}, {1, 2, 4}, {5}; node 6 invalid (in no component)
        let r = roadmap_of(
            7,
            &[(0, 3), (1, 2), (2, 4), (5, 6)],
            vec![
                EdgeState::Valid,
                EdgeState::Unchecked,
                EdgeState::Valid,
                EdgeState::Invalid,
            ],
            vec![
                NodeState::Valid,
                NodeState::Valid,
                NodeState::Valid,
                NodeState::Valid,
                NodeState::Valid,
                NodeState::Valid,
                NodeState::Invalid,
            ],
        );
        assert_eq!(r.component_count(), 3);
        let d = roadmap_drawing(&r, |q| [q[0], q[1]]);
        assert_eq!(d.nodes.len(), 6, "the invalid node is not drawn");
        assert_eq!(d.component, vec![1, 0, 0, 1, 0, 2]);
        assert_eq!(d.component_sizes, vec![3, 2, 1]);
        // the unchecked edge apart from the checked ones, the invalid one nowhere
        assert_eq!(d.edges, vec![(0, 3), (2, 4)]);
        assert_eq!(d.unchecked, vec![(1, 2)]);
    }

    #[test]
    fn densify_keeps_ends_and_waypoints() {
        let p = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
        let d = densify(&p, 10);
        assert_eq!(d.first(), p.first());
        assert_eq!(d.last(), p.last());
        assert!(d.contains(&p[1]));
        assert!(d.len() >= 10);
    }
}
