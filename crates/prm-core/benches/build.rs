//! Roadmap construction: 1,000 and 10,000 nodes, k = 10, on the 2-D wall-with-gap scene, with
//! the analytic exact local planner and with the sampled straight-line planner; and the
//! thread scaling of the build at 10,000 and 100,000 nodes (1 and 2 threads, exact planner;
//! issue #6 asks for 2 threads to be at least 1.8 times as fast as 1 at 100,000).
#![allow(missing_docs)] // criterion_group! generates undocumented public functions

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use prm_core::StraightLine;

mod common;

fn build(c: &mut Criterion) {
    let space = common::space();
    let sampled = StraightLine::new(&space, &common::wall_with_gap);
    let mut g = c.benchmark_group("build");
    g.sample_size(10);
    for n in [1_000usize, 10_000] {
        g.bench_with_input(BenchmarkId::new("exact", n), &n, |b, &n| {
            b.iter(|| common::build(&space, &common::WallExact, n))
        });
        g.bench_with_input(BenchmarkId::new("sampled", n), &n, |b, &n| {
            b.iter(|| common::build(&space, &sampled, n))
        });
        #[cfg(feature = "rayon")]
        {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .unwrap();
            g.bench_with_input(BenchmarkId::new("exact-1-thread", n), &n, |b, &n| {
                b.iter(|| pool.install(|| common::build(&space, &common::WallExact, n)))
            });
        }
    }
    g.finish();
    #[cfg(feature = "rayon")]
    {
        let mut g = c.benchmark_group("build-threads");
        g.sample_size(10);
        for n in [10_000usize, 100_000] {
            for threads in [1usize, 2] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let id = BenchmarkId::new(format!("exact-{threads}-thread"), n);
                g.bench_with_input(id, &n, |b, &n| {
                    b.iter(|| pool.install(|| common::build(&space, &common::WallExact, n)))
                });
            }
        }
        g.finish();
    }
    let r = common::build(&space, &common::WallExact, 10_000);
    eprintln!(
        "10,000-node roadmap: {} edges, {} components, ~{} bytes ({:.0} per node)",
        r.edge_count(),
        r.component_count(),
        r.memory_bytes(),
        r.memory_bytes() as f64 / r.node_count() as f64
    );
}

criterion_group!(benches, build);
criterion_main!(benches);
