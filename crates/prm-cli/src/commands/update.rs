//! `prm update FILE --scene NEW.toml`: revalidate a saved roadmap against a changed scene and
//! save it with the new scene embedded.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use crate::commands::query;
use crate::error::CliResult;
use crate::job;

/// Arguments of `prm update`.
#[derive(Debug, Args)]
pub struct UpdateArgs {
    /// Roadmap file written by `prm build`.
    pub roadmap: PathBuf,

    /// The changed scene (same robot; added, moved and removed obstacles).
    #[arg(long, value_name = "SCENE")]
    pub scene: PathBuf,

    /// Write the updated roadmap here instead of over FILE.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Print one JSON object instead of the sentence.
    #[arg(long)]
    pub json: bool,

    /// Worker threads [default: all cores; at most 64, or 4 per core on bigger machines].
    #[arg(long, value_name = "N", value_parser = crate::args::whole::<usize>(1))]
    pub threads: Option<usize>,
}

/// Runs `prm update`.
pub fn run(args: UpdateArgs) -> CliResult {
    // before the work: an output that cannot be written, or a file there that is not a
    // roadmap (without -o, FILE itself is written back)
    if let Some(o) = &args.output {
        crate::output::check_roadmap_output("-o", o)?;
    }
    let ready = query::prepare(&args.roadmap, Some(&args.scene), args.threads)?;
    let output = args.output.clone().unwrap_or_else(|| args.roadmap.clone());
    let size = job::save_roadmap(
        &output,
        &ready.file.roadmap,
        (&ready.scene.scene, Some(&args.scene)),
        &ready.scene.checkers,
    )?;
    let r = &ready.file.roadmap;
    let c = r.edge_state_counts();
    if args.json {
        let mut v = json!({
            "file": output.display().to_string(),
            "scene": ready.scene.origin,
            "nodes": r.node_count(),
            // as query and plan count them (valid and unchecked); every stored edge by state
            "edges": c.valid + c.unchecked,
            "edges_by_state": { "valid": c.valid, "invalid": c.invalid, "unchecked": c.unchecked },
            "components": r.component_count(),
            "file_bytes": size,
            "load_ms": crate::commands::plan::ms(ready.file.load_time),
        });
        if let Some(rv) = &ready.revalidation {
            v["revalidation"] = rv.json();
        }
        outln!("{v}");
    } else {
        if let Some(rv) = &ready.revalidation {
            outln!("{}", rv.sentence());
        }
        // (the unchecked edges of a lazy roadmap are usable ones: said with them, not after
        // the invalid ones, where they read as a part of those)
        let usable = crate::output::count((c.valid + c.unchecked) as f64, "edge");
        let usable = if c.unchecked > 0 {
            format!("{usable} ({} of them unchecked)", c.unchecked)
        } else {
            usable
        };
        outln!(
            "saved {} for {}: {} ({} invalid), {usable} (+ {} invalid), {} component{}; file {}",
            output.display(),
            ready.scene.origin,
            crate::output::count(r.node_count() as f64, "node"),
            r.invalid_node_count(),
            c.invalid,
            r.component_count(),
            if r.component_count() == 1 { "" } else { "s" },
            job::human_bytes(size)
        );
    }
    Ok(())
}
