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

    /// A path to draw: the JSON written by `prm plan --json` (its "path" field). It is
    /// checked against the scene as `prm traj path --check` checks a path: a waypoint or a
    /// segment outside the bounds or in collision is named in a warning on stderr.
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

/// The waypoints of the "path" array of a `prm plan --json` or `prm query --json` answer, its
/// text `text` read from the file `name` (for messages): each a list of finite numbers, all of
/// one length; and the answer's "reason", if it has one. An answer of no path has an empty
/// "path", and its "reason" says why.
///
/// # Errors
/// Exit 2 naming the file: text that is not JSON, several JSON objects (the lines of a
/// `prm query --queries --json` batch), an object without a "path" array, a waypoint that is
/// not a list of finite numbers, or waypoints of different lengths.
pub fn parse_path_json(text: &str, name: &str) -> CliResult<(Vec<Vec<f64>>, Option<String>)> {
    // (a byte-order mark, which some editors write, is not part of the JSON)
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let not_json = |e: serde_json::Error| {
        CliError::input(format!("{name}:{}:{}: not JSON: {e}", e.line(), e.column()))
    };
    let mut objects = serde_json::Deserializer::from_str(text).into_iter::<serde_json::Value>();
    let value = match objects.next() {
        Some(v) => v.map_err(not_json)?,
        None => return Err(CliError::input(format!("{name} is empty, not JSON"))),
    };
    // the lines of a batch: one object per query, of which one path is wanted
    let mut count = 1;
    for v in objects {
        v.map_err(not_json)?;
        count += 1;
    }
    if count > 1 {
        return Err(CliError::input(format!(
            "{name} holds {count} JSON objects (prm query --queries --json writes one per query), but a path is one: keep the line of the query whose path to use"
        )));
    }
    let Some(list) = value.get("path").and_then(|p| p.as_array()) else {
        // (the line of a query refused as invalid, from prm query --queries --json, has a
        // status and a reason but no path)
        if let (Some(status), Some(reason)) = (
            value.get("status").and_then(|s| s.as_str()),
            value.get("reason").and_then(|s| s.as_str()),
        ) {
            return Err(CliError::input(format!(
                "{name} is an answer of status '{status}', with no path: {reason}"
            )));
        }
        return Err(CliError::input(format!(
            "{name} has no \"path\" array (write it with prm plan --json or prm query --json)"
        )));
    };
    let mut path = Vec::with_capacity(list.len());
    for (i, q) in list.iter().enumerate() {
        let Some(coords) = q.as_array() else {
            return Err(CliError::input(format!(
                "{name}: path[{i}] is not a list of numbers"
            )));
        };
        let mut row = Vec::with_capacity(coords.len());
        for (j, c) in coords.iter().enumerate() {
            match c.as_f64() {
                Some(v) if v.is_finite() => row.push(v),
                _ => {
                    return Err(CliError::input(format!(
                        "{name}: path[{i}][{j}] is not a finite number"
                    )));
                }
            }
        }
        if let Some(first) = path.first().map(Vec::len)
            && first != row.len()
        {
            return Err(CliError::input(format!(
                "{name}: path[{i}] has {} but path[0] has {first}",
                crate::output::count(row.len() as u32, "number")
            )));
        }
        path.push(row);
    }
    let reason = value
        .get("reason")
        .and_then(|r| r.as_str())
        .map(str::to_string);
    Ok((path, reason))
}

/// Reads the "path" array of a `prm plan --json` result (see [`parse_path_json`]) for a robot
/// with `dof` coordinates; `None` for an empty path (an answer of no path, which is warned of:
/// the scene is drawn without it).
pub fn read_path_json(file: &std::path::Path, dof: usize) -> CliResult<Option<Path>> {
    let text = prm_scene::input::read_text_file(file, "a path file (JSON)")
        .map_err(|e| CliError::input(format!("cannot read {}: {e}", file.display())))?;
    let name = file.display().to_string();
    let (rows, reason) = parse_path_json(&text, &name)?;
    if rows.is_empty() {
        errln!(
            "prm: warning: {name} holds no path{}; the scene is drawn without one",
            reason.map_or_else(String::new, |r| format!(" ({r})"))
        );
    }
    if let Some(first) = rows.first()
        && first.len() != dof
    {
        return Err(CliError::input(format!(
            "{name}: path[0] is not a list of {}, one per coordinate of the scene's robot",
            crate::output::count(dof as u32, "number")
        )));
    }
    Ok(Path::from_flat(dof, rows.concat()))
}

/// Runs `prm render`.
pub fn run(args: RenderArgs) -> CliResult {
    let file = match &args.roadmap {
        Some(f) => Some(job::load_roadmap_file(f)?),
        None => None,
    };
    let loaded = match (&args.scene, &file) {
        (Some(path), _) => job::load_scene(path, None)?,
        (None, Some(f)) => job::LoadedScene {
            scene: f.scene.clone(),
            checkers: job::checkers_at(&f.scene, f.resolution, f.edge_check)?,
            origin: f.origin.clone(),
        },
        (None, None) => {
            return Err(CliError::input(
                "prm render needs a scene file or --roadmap FILE",
            ));
        }
    };
    let scene = &loaded.scene;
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
            job::scene_label(&f.scene, f.scene_file.as_deref()),
            path.display()
        );
    }
    let dof = scene.robot().dof();
    if let Some(f) = &args.path {
        crate::output::note_input(f, "the path file");
    }
    // (before the path is read: an output that would replace it is refused before any work)
    crate::output::not_an_input(&args.output)?;
    let path = match &args.path {
        Some(f) => read_path_json(f, dof)?,
        None => None,
    };
    if let (Some(p), Some(f)) = (&path, &args.path) {
        // drawn as given, but a path that leaves the bounds or collides (planned in another
        // scene, say) is said to: its waypoints and segments checked as `prm traj path
        // --check` checks them, the first at fault named
        let configs: Vec<Vec<f64>> = p.waypoints().map(<[f64]>::to_vec).collect();
        let labels = crate::commands::traj::scene_path::json_labels("waypoint", configs.len());
        if let Err(e) = crate::commands::traj::scene_path::check_path(&loaded, &configs, &labels) {
            errln!(
                "prm: warning: {}: {}; the path is drawn as given",
                f.display(),
                e.message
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
    write_scene_picture("-o", &args.output, scene, &what, args.size.as_deref())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_json_is_one_answer_with_a_path_of_numbers() {
        let (rows, reason) = parse_path_json(r#" {"path": [[0, 1], [2.5, 3]]}"#, "p.json").unwrap();
        assert_eq!(rows, vec![vec![0.0, 1.0], vec![2.5, 3.0]]);
        assert_eq!(reason, None);
        let (rows, reason) =
            parse_path_json(r#"{"path": [], "reason": "no luck"}"#, "p.json").unwrap();
        assert!(rows.is_empty());
        assert_eq!(reason.as_deref(), Some("no luck"));
        for (text, says) in [
            (
                r#"{"path": [[0, 1], [2]]}"#,
                "p.json: path[1] has 1 number but path[0] has 2",
            ),
            (
                r#"{"path": [[0, "x"]]}"#,
                "p.json: path[0][1] is not a finite number",
            ),
            (
                r#"{"path": [3]}"#,
                "p.json: path[0] is not a list of numbers",
            ),
            (
                r#"{"waypoints": []}"#,
                "p.json has no \"path\" array (write it with prm plan --json or prm query --json)",
            ),
            (
                "{\"path\": []}\n{\"path\": []}\n",
                "p.json holds 2 JSON objects (prm query --queries --json writes one per query), but a path is one: keep the line of the query whose path to use",
            ),
            ("", "p.json is empty, not JSON"),
        ] {
            assert_eq!(parse_path_json(text, "p.json").unwrap_err().message, says);
        }
        // text after the object is not a second answer
        let e = parse_path_json(r#"{"path": []} x"#, "p.json").unwrap_err();
        assert!(
            e.message.starts_with("p.json:1:14: not JSON"),
            "{}",
            e.message
        );
    }
}
