//! `prm render SCENE`: draw a scene, optionally with a saved roadmap and a planned path.

use std::path::PathBuf;

use clap::Args;
use prm_core::Path;

use crate::draw::{ScenePicture, write_scene_picture};
use crate::error::{CliError, CliResult};
use crate::job;

/// Arguments of `prm render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Scene file (.toml or .json); optional with --roadmap, whose file embeds its scene.
    pub scene: Option<PathBuf>,

    /// A roadmap file written by `prm build`: its nodes and edges are drawn, coloured by
    /// connected component.
    #[arg(long, value_name = "FILE")]
    pub roadmap: Option<PathBuf>,

    /// A path to draw: the JSON written by `prm plan --json` (its "path" field).
    #[arg(long, value_name = "FILE")]
    pub path: Option<PathBuf>,

    /// Output picture (.svg or .png).
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,

    /// Picture size in pixels, e.g. 1200x900 [default: 800x800; 1400x760 for a two-link arm, drawn beside its configuration space].
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,

    /// Plane a 3-D scene is drawn in: xy (top view), xz or yz [default: xy].
    #[arg(long, value_name = "P")]
    pub projection: Option<String>,
}

/// Reads the "path" array of a `prm plan --json` result.
pub fn read_path_json(file: &std::path::Path, dof: usize) -> CliResult<Option<Path>> {
    let text = prm_scene::input::read_text_file(file, "a path file (JSON)")
        .map_err(|e| CliError::input(format!("cannot read {}: {e}", file.display())))?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        CliError::input(format!(
            "{}:{}:{}: not JSON: {e}",
            file.display(),
            e.line(),
            e.column()
        ))
    })?;
    let Some(list) = value.get("path").and_then(|p| p.as_array()) else {
        return Err(CliError::input(format!(
            "{} has no \"path\" array (write it with prm plan --json)",
            file.display()
        )));
    };
    let mut flat = Vec::with_capacity(list.len() * dof);
    for (i, q) in list.iter().enumerate() {
        let coords = q.as_array().filter(|c| c.len() == dof).ok_or_else(|| {
            CliError::input(format!(
                "{}: path[{i}] is not a list of {}, one per coordinate of the scene's robot",
                file.display(),
                crate::output::count(dof as u32, "number")
            ))
        })?;
        for (j, c) in coords.iter().enumerate() {
            match c.as_f64() {
                Some(v) if v.is_finite() => flat.push(v),
                _ => {
                    return Err(CliError::input(format!(
                        "{}: path[{i}][{j}] is not a finite number",
                        file.display()
                    )));
                }
            }
        }
    }
    Ok(Path::from_flat(dof, flat))
}

/// Runs `prm render`.
pub fn run(args: RenderArgs) -> CliResult {
    let file = match &args.roadmap {
        Some(f) => Some(job::load_roadmap_file(f)?),
        None => None,
    };
    let scene = match (&args.scene, &file) {
        (Some(path), _) => job::load_scene(path, None)?.scene,
        (None, Some(f)) => f.scene.clone(),
        (None, None) => {
            return Err(CliError::input(
                "prm render needs a scene file or --roadmap FILE",
            ));
        }
    };
    if let Some(f) = &file
        && f.roadmap.dof() != scene.robot().dof()
    {
        return Err(CliError::input(format!(
            "{} has {} coordinates per node, but the scene's robot has {} degrees of freedom",
            f.origin,
            f.roadmap.dof(),
            scene.robot().dof()
        )));
    }
    if let (Some(f), Some(path)) = (&file, &args.scene)
        && f.scene.robot().kind_name() != scene.robot().kind_name()
    {
        // (a point's coordinates drawn as an arm's joint angles, or the other way round,
        // mean nothing; prm query and prm update refuse the pair too)
        return Err(CliError::input(format!(
            "{} was built for a {} robot, but {} has a {} robot: its nodes cannot be drawn there",
            f.origin,
            f.scene.robot().kind_name(),
            path.display(),
            scene.robot().kind_name()
        )));
    }
    if let (Some(f), Some(path)) = (&file, &args.scene)
        && (f.scene.robot() != scene.robot()
            || f.scene.bounds() != scene.bounds()
            || f.scene.obstacles() != scene.obstacles())
    {
        // drawing a roadmap over a changed scene is a use (see prm query --scene), but
        // should not happen unnoticed
        errln!(
            "note: {} was built for scene '{}', whose robot, bounds or obstacles differ from {}'s; its nodes and edges are drawn as saved, not revalidated",
            f.origin,
            f.scene.name().unwrap_or("unnamed"),
            path.display()
        );
    }
    let dof = scene.robot().dof();
    let path = match &args.path {
        Some(f) => read_path_json(f, dof)?,
        None => None,
    };
    if let Some(p) = &path {
        // drawn as given, but a path outside the scene's bounds was not planned in it
        let bounds = scene.bounds();
        let outside = p.waypoints().position(|q| {
            q.iter()
                .zip(&bounds)
                .any(|(v, b)| !(b[0]..=b[1]).contains(v))
        });
        if let (Some(i), Some(f)) = (outside, &args.path) {
            errln!(
                "note: waypoint {} of {} is outside the scene's bounds; the path is drawn as given",
                i + 1,
                f.display()
            );
        }
    }
    let start = path
        .as_ref()
        .map(|p| p.start().to_vec())
        .or_else(|| scene.query_start().map(<[f64]>::to_vec));
    let goal = path
        .as_ref()
        .map(|p| p.end().to_vec())
        .or_else(|| scene.query_goal().map(<[f64]>::to_vec));
    let what = ScenePicture {
        roadmap: file.as_ref().map(|f| &f.roadmap),
        raw: None,
        smooth: path.as_ref(),
        start: start.as_deref(),
        goal: goal.as_deref(),
        projection: Some(crate::draw::projection_for(
            args.projection.as_deref(),
            scene.robot().workspace_dim(),
        )?),
    };
    write_scene_picture(&args.output, &scene, &what, args.size.as_deref())
}
