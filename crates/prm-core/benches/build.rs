//! Roadmap construction: 1,000 and 10,000 nodes, k = 10, on the 2-D wall-with-gap scene, with
//! the analytic exact local planner and with the sampled straight-line planner.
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
