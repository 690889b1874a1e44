//! Query time on a 10,000-node roadmap (wall-with-gap scene, k = 10).
#![allow(missing_docs)] // criterion_group! generates undocumented public functions

use criterion::{Criterion, criterion_group, criterion_main};
use prm_core::*;

mod common;

fn query(c: &mut Criterion) {
    let space = common::space();
    let local = common::WallExact;
    let roadmap = common::build(&space, &local, 10_000);
    let ctx = PlanningContext {
        space: &space,
        checker: &common::wall_with_gap,
        local_planner: &local,
        workspace: None,
    };
    let opts = QueryOptions::default();
    c.bench_function("query/10000/across-the-wall", |b| {
        b.iter(|| {
            roadmap
                .query(&ctx, &[1.0, 1.0], &[9.0, 1.0], &opts)
                .unwrap()
        })
    });
    c.bench_function("query/10000/direct-line", |b| {
        b.iter(|| {
            roadmap
                .query(&ctx, &[1.0, 1.0], &[3.0, 9.0], &opts)
                .unwrap()
        })
    });
}

criterion_group!(benches, query);
criterion_main!(benches);
