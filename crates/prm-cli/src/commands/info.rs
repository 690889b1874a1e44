//! `prm info FILE`: what a roadmap file holds, read from its header and small sections only
//! (`--check` also loads the whole file, as a query does).

use std::path::PathBuf;

use clap::Args;
use prm_core::{Connection, SavedIndex};
use serde_json::json;

use crate::error::{CliError, CliResult};
use crate::job;

/// Arguments of `prm info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Roadmap file written by `prm build`.
    pub roadmap: PathBuf,

    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,

    /// Also load the whole file as `prm query` does (every section, checksum and
    /// consistency check), and say whether it loads: exit 2 when it does not.
    #[arg(long)]
    pub check: bool,
}

/// Runs `prm info`.
pub fn run(args: InfoArgs) -> CliResult {
    let origin = args.roadmap.display().to_string();
    let info = prm_core::roadmap::io::read_info(&args.roadmap)
        .map_err(|e| CliError::input(format!("cannot load {origin}: {e}")))?;
    let scene = job::scene_of_blob(&info.scene, &origin)?;
    let o = &info.options;
    let connection = match o.connection {
        Connection::KNearest(k) => format!("k = {k}"),
        Connection::Radius(r) => format!("radius = {r}"),
        Connection::KStar => "k-star (PRM*)".to_string(),
        _ => "other".to_string(),
    };
    let k = match o.connection {
        Connection::KNearest(k) => json!(k.get()),
        _ => json!(null),
    };
    let (resolution, edge_check) = job::meta_of(&info.meta, &scene, &origin)?;
    // how arm motions were checked (point robots' motions are checked exactly, whatever the
    // file says)
    let edge_check = edge_check
        .filter(|_| matches!(scene.robot(), prm_scene::Robot::PlanarArm(_)))
        .map(|c| c.to_string());
    // the whole file, as a query loads it: a failure is the command's error (exit 2), said
    // after the JSON object (`"loads": false` and the sentence) with --json, else at once
    let (checked, load_error) = if args.check {
        match job::load_roadmap_file(&args.roadmap) {
            Ok(file) => {
                let left_out: Vec<String> = file.ignored.iter().map(|c| c.to_string()).collect();
                (Some(left_out), None)
            }
            Err(e) if args.json => (None, Some(e)),
            Err(e) => return Err(e),
        }
    } else {
        (None, None)
    };
    let checked_json = match (&checked, &load_error) {
        (Some(left_out), _) => json!({ "loads": true, "left_out": left_out }),
        (None, Some(e)) => json!({ "loads": false, "error": e.message }),
        (None, None) => json!(null),
    };
    let check_line = checked.as_ref().map(|left_out| {
        if left_out.is_empty() {
            "the whole file loads (every section, checksum and consistency check)".to_string()
        } else {
            format!(
                "the whole file loads, without its damaged {} (made again when needed)",
                left_out.join(" and ")
            )
        }
    });
    let c = info.edge_states;
    let index = match info.query_index {
        Some(SavedIndex::Made {
            shortcuts, bytes, ..
        }) => (
            format!(
                "contraction hierarchy with {shortcuts} shortcuts ({} in the file), checked when loaded and searched by the queries",
                job::human_bytes(bytes)
            ),
            json!({ "made": true, "shortcuts": shortcuts, "bytes": bytes }),
        ),
        Some(SavedIndex::Declined(why)) => (
            format!("declined: {why}"),
            json!({ "made": false, "declined": why.to_string() }),
        ),
        _ => (
            "none (prm build --index or prm query --index --save makes one)".to_string(),
            json!(null),
        ),
    };
    if args.json {
        outln!(
            "{}",
            json!({
                "file": origin,
                "format_version": info.format_version,
                "prm_version": info.prm_version,
                "file_bytes": info.file_len,
                "scene": scene.name(),
                "robot": scene.robot().kind_name(),
                "dof": info.dof,
                "metric": o.metric.name(),
                "connection": connection,
                "connect": o.strategy.name(),
                "samples": o.samples,
                "k": k,
                "seed": o.seed,
                "sampler": o.sampler.name(),
                "resolution": resolution,
                "edge_check": edge_check,
                "checking": info.checking.name(),
                "nodes": info.nodes,
                "invalid_nodes": info.invalid_nodes,
                // as query and plan count them (valid and unchecked); every stored edge by state
                "edges": c.valid + c.unchecked,
                "edges_by_state": { "valid": c.valid, "invalid": c.invalid, "unchecked": c.unchecked },
                "components": info.components,
                "samples_drawn": info.samples_drawn,
                "enhance_rounds": info.enhance_rounds,
                "query_index": index.1,
                // null without --check; else the caches left out (empty when none), or the
                // reason the file does not load
                "checked": checked_json,
            })
        );
        return load_error.map_or(Ok(()), Err);
    }
    outln!("file       {origin} ({})", job::human_bytes(info.file_len));
    outln!(
        "format     version {}, written by prm {}",
        info.format_version,
        info.prm_version
    );
    outln!(
        "scene      {} ({}, {} dof, {})",
        job::scene_label(&scene, job::scene_file_of(&info.meta).as_deref()),
        scene.robot().kind_name(),
        info.dof,
        crate::output::count(scene.obstacles().len() as u32, "obstacle")
    );
    outln!(
        "planner    {} samples, {connection}, connect {}, seed {}, metric {}, sampler {}{}, {} edge checking{}",
        o.samples,
        o.strategy.name(),
        o.seed,
        o.metric.name(),
        o.sampler.name(),
        resolution.map_or_else(String::new, |r| format!(", resolution {r}")),
        info.checking.name(),
        edge_check
            .as_ref()
            .map_or_else(String::new, |c| format!(" ({c} arm motions)"))
    );
    outln!(
        "roadmap    {} ({} invalid), {}{}, {} component{}",
        crate::output::count(info.nodes as f64, "node"),
        info.invalid_nodes,
        crate::output::count((c.valid + c.unchecked) as f64, "edge"),
        if c.invalid > 0 {
            format!(" (+ {} invalid)", c.invalid)
        } else {
            String::new()
        },
        info.components,
        if info.components == 1 { "" } else { "s" }
    );
    outln!(
        "edges      {} valid, {} invalid, {} unchecked",
        c.valid,
        c.invalid,
        c.unchecked
    );
    outln!(
        "history    {} samples drawn, {} enhancement round{}",
        info.samples_drawn,
        info.enhance_rounds,
        if info.enhance_rounds == 1 { "" } else { "s" }
    );
    outln!("index      {}", index.0);
    match check_line {
        Some(line) => outln!("check      {line}"),
        None => outln!("check      header only (--check loads the whole file)"),
    }
    Ok(())
}
