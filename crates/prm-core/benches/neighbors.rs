//! Nearest neighbours: our bucket k-d tree (`KdNeighbors`) against the kiddo 5 back-end
//! (`KiddoNeighbors`), on the access pattern of a roadmap build: insert n uniform keys one by
//! one, then ask the k = 10 nearest of every key (itself excluded). 2-D (point robot) and 7-D
//! (7-link arm) keys, n = 10,000 and 100,000.
#![allow(missing_docs)] // criterion_group! generates undocumented public functions

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use prm_core::Metric;
use prm_core::neighbors::{KdNeighbors, KeyMetric, KiddoNeighbors, NearestNeighbors, Neighbor};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn keys(n: usize, dim: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..n * dim).map(|_| rng.random::<f64>()).collect()
}

/// Inserts every key, then queries k = 10 for each; returns a checksum of the ids.
fn build_and_query<I: NearestNeighbors>(mut index: I, keys: &[f64], dim: usize) -> u64 {
    for i in 0..keys.len() / dim {
        index.insert(keys, i as u32);
    }
    let mut out: Vec<Neighbor> = Vec::new();
    let mut sum = 0u64;
    for (i, key) in keys.chunks_exact(dim).enumerate() {
        index.nearest(keys, key, 10, Some(i as u32), &mut out);
        sum += out.iter().map(|n| u64::from(n.id)).sum::<u64>();
    }
    sum
}

fn neighbors(c: &mut Criterion) {
    let mut g = c.benchmark_group("knn-build-and-query");
    g.sample_size(10);
    for metric in [Metric::ConfigEuclidean, Metric::ConfigMax] {
        for (dim, n) in [(2usize, 10_000usize), (2, 100_000), (7, 10_000)] {
            let km = KeyMetric::new(metric, 1);
            let k = keys(n, dim);
            let name = format!("{metric}/{dim}d");
            g.bench_with_input(BenchmarkId::new(format!("ours/{name}"), n), &n, |b, _| {
                b.iter(|| build_and_query(KdNeighbors::new(km, dim).unwrap(), &k, dim))
            });
            g.bench_with_input(BenchmarkId::new(format!("kiddo/{name}"), n), &n, |b, _| {
                b.iter(|| build_and_query(KiddoNeighbors::new(km, dim).unwrap(), &k, dim))
            });
            assert_eq!(
                build_and_query(KdNeighbors::new(km, dim).unwrap(), &k, dim),
                build_and_query(KiddoNeighbors::new(km, dim).unwrap(), &k, dim)
            );
        }
    }
    g.finish();
}

criterion_group!(benches, neighbors);
criterion_main!(benches);
