//! Compares the two arm edge checks on roadmap-like edges: `N` random valid configurations,
//! each joined to its `k` nearest (configuration-space 2-norm), checked by sampling at the
//! scene's resolution and by certification. Prints edge checks per second of each, and
//! splits the edges that sampling accepts and certification rejects with the dense parry
//! oracle at a hundredth of the resolution: "sampling missed a collision" versus
//! "certification is conservative". The certified acceptance rate of free edges is measured
//! on the first `--oracle` edges.
//!
//! Run: `cargo run --release -p prm-scene --example 01_edge_check_comparison --
//! scenes/arm7.toml [nodes] [k] [oracle-edges]`

use prm_scene::dense::DenseMotionChecker;
use prm_scene::prm_core::{LocalPlanner, ValidityChecker};
use prm_scene::{ArmEdgeCheck, Scene};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().map_or("scenes/arm7.toml", String::as_str);
    let nodes: usize = args.get(1).map_or(Ok(1000), |s| s.parse())?;
    let k: usize = args.get(2).map_or(Ok(10), |s| s.parse())?;
    let oracle_edges: usize = args.get(3).map_or(Ok(200), |s| s.parse())?;
    let scene = Scene::from_path(path.as_ref())?;
    let certified = scene.checker().with_edge_check(ArmEdgeCheck::Certified);
    let sampled = scene.checker().with_edge_check(ArmEdgeCheck::Sampled);
    let bounds = scene.bounds();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut configs: Vec<Vec<f64>> = Vec::with_capacity(nodes);
    while configs.len() < nodes {
        let q: Vec<f64> = bounds
            .iter()
            .map(|b| rng.random_range(b[0]..b[1]))
            .collect();
        if certified.is_valid(&q) {
            configs.push(q);
        }
    }
    let dist = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    };
    let mut edges = Vec::new();
    for i in 0..nodes {
        let mut near: Vec<(f64, usize)> = (0..nodes)
            .filter(|&j| j != i)
            .map(|j| (dist(&configs[i], &configs[j]), j))
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, j) in near.iter().take(k) {
            edges.push((i.min(j), i.max(j)));
        }
    }
    edges.sort_unstable();
    edges.dedup();
    let mean_len = edges
        .iter()
        .map(|&(i, j)| dist(&configs[i], &configs[j]))
        .sum::<f64>()
        / edges.len() as f64;
    let run = |checker: &prm_scene::SceneChecker| {
        let start = Instant::now();
        let verdicts: Vec<bool> = edges
            .iter()
            .map(|&(i, j)| checker.check_motion(&configs[i], &configs[j]).is_valid())
            .collect();
        (verdicts, start.elapsed().as_secs_f64())
    };
    let (s_ok, s_time) = run(&sampled);
    let (c_ok, c_time) = run(&certified);
    let dense = DenseMotionChecker::new(&scene, scene.space().resolution() / 100.0);
    let (mut missed, mut conservative, mut certified_only) = (0, 0, 0);
    for (e, &(i, j)) in edges.iter().enumerate() {
        if s_ok[e] != c_ok[e] {
            let fine = dense.check_motion(&configs[i], &configs[j]).is_valid();
            match (s_ok[e], fine) {
                (true, false) => missed += 1,
                (true, true) => conservative += 1,
                _ => certified_only += 1,
            }
        }
    }
    let (mut free, mut free_certified) = (0, 0);
    for (e, &(i, j)) in edges.iter().enumerate().take(oracle_edges) {
        if dense.check_motion(&configs[i], &configs[j]).is_valid() {
            free += 1;
            free_certified += c_ok[e] as usize;
        }
    }
    let sc = sampled.checks();
    let cc = certified.checks();
    println!(
        "{path}: {} edges (k = {k}, {nodes} nodes, mean length {mean_len:.3} rad)",
        edges.len()
    );
    println!(
        "  sampled   (resolution {}): {:>8.0} edges/s, {} accepted, {:.1} configurations/edge",
        scene.space().resolution(),
        edges.len() as f64 / s_time,
        s_ok.iter().filter(|v| **v).count(),
        sc.configurations as f64 / edges.len() as f64
    );
    println!(
        "  certified:                {:>8.0} edges/s, {} accepted, {:.1} clearance evaluations + {:.1} probes/edge, {} uncertified",
        edges.len() as f64 / c_time,
        c_ok.iter().filter(|v| **v).count(),
        cc.clearances as f64 / edges.len() as f64,
        cc.configurations as f64 / edges.len() as f64,
        cc.uncertified
    );
    println!(
        "  sampled accepted, certified rejected: {} ({missed} sampling missed a collision, {conservative} conservative); certified-only accepted: {certified_only}",
        missed + conservative
    );
    println!(
        "  certified accepts {free_certified} of {free} dense-free edges among the first {}",
        oracle_edges.min(edges.len())
    );
    Ok(())
}
