//! Helpers shared by the integration tests: paths of the shipped scenes, a grid flood fill
//! for point robots and a tiny probabilistic roadmap for arms (connectivity oracles).
#![allow(dead_code)]

use prm_scene::Scene;
use prm_scene::prm_core::{LocalPlanner, ValidityChecker};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

/// The repository's `scenes/` directory.
pub fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// Every shipped scene file, sorted.
pub fn shipped_scenes() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .expect("scenes/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// Loads a shipped scene by file name.
pub fn scene(name: &str) -> Scene {
    let path = scenes_dir().join(name);
    Scene::from_path(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A configuration drawn uniformly from the scene's bounds.
pub fn random_config(scene: &Scene, rng: &mut ChaCha8Rng) -> Vec<f64> {
    scene
        .bounds()
        .iter()
        .map(|b| rng.random_range(b[0]..b[1]))
        .collect()
}

/// Whether start and goal of a point-robot scene are connected through a grid of cells of
/// side `h`: grid points are nodes when valid, neighbours (axis steps) are joined when the
/// straight motion between them is valid, and start and goal join their nearest valid grid
/// point with a valid straight motion.
pub fn grid_connected(scene: &Scene, h: f64) -> bool {
    let checkers = scene.checkers();
    let checker = checkers.checker();
    let bounds = scene.bounds();
    let dim = bounds.len();
    let counts: Vec<usize> = bounds
        .iter()
        .map(|b| ((b[1] - b[0]) / h).floor() as usize + 1)
        .collect();
    let total: usize = counts.iter().product();
    let point = |mut idx: usize| -> Vec<f64> {
        let mut q = vec![0.0; dim];
        for d in 0..dim {
            q[d] = bounds[d][0] + (idx % counts[d]) as f64 * h;
            idx /= counts[d];
        }
        q
    };
    let valid: Vec<bool> = (0..total).map(|i| checker.is_valid(&point(i))).collect();
    let nearest_valid = |q: &[f64]| -> Option<usize> {
        (0..total)
            .filter(|&i| valid[i])
            .map(|i| {
                let p = point(i);
                let d: f64 = p.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum();
                (d, i)
            })
            .filter(|&(_, i)| checker.check_motion(q, &point(i)).is_valid())
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, i)| i)
    };
    let query = scene.query().expect("scene has a query");
    let (Some(s), Some(g)) = (nearest_valid(&query.start), nearest_valid(&query.goal)) else {
        return false;
    };
    let mut seen = vec![false; total];
    let mut stack = vec![s];
    seen[s] = true;
    while let Some(i) = stack.pop() {
        if i == g {
            return true;
        }
        let p = point(i);
        let mut stride = 1;
        for &count in &counts {
            let c = (i / stride) % count;
            let mut nbrs = Vec::with_capacity(2);
            if c > 0 {
                nbrs.push(i - stride);
            }
            if c + 1 < count {
                nbrs.push(i + stride);
            }
            for j in nbrs {
                if valid[j] && !seen[j] && checker.check_motion(&p, &point(j)).is_valid() {
                    seen[j] = true;
                    stack.push(j);
                }
            }
            stride *= count;
        }
    }
    false
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// A minimal PRM (uniform samples, k nearest by brute force, union-find) with the scene's
/// own checker: whether the query's start and goal end up in one component.
pub fn tiny_prm_connects(scene: &Scene, samples: usize, k: usize, seed: u64) -> bool {
    let checkers = scene.checkers();
    let checker = checkers.checker();
    let query = scene.query().expect("scene has a query");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut nodes = vec![query.start.clone(), query.goal.clone()];
    while nodes.len() < samples + 2 {
        let q = random_config(scene, &mut rng);
        if checker.is_valid(&q) {
            nodes.push(q);
        }
    }
    let n = nodes.len();
    let mut parent: Vec<usize> = (0..n).collect();
    for i in 0..n {
        let mut by_distance: Vec<(f64, usize)> = (0..n)
            .filter(|&j| j != i)
            .map(|j| (checkers.space().distance(&nodes[i], &nodes[j]), j))
            .collect();
        by_distance.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, j) in by_distance.iter().take(k) {
            if find(&mut parent, i) != find(&mut parent, j)
                && checker.check_motion(&nodes[i], &nodes[j]).is_valid()
            {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                parent[a] = b;
            }
        }
        if find(&mut parent, 0) == find(&mut parent, 1) {
            return true;
        }
    }
    find(&mut parent, 0) == find(&mut parent, 1)
}
