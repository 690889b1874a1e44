//! Smoothing a roadmap path across the wall (default options).
#![allow(missing_docs)] // criterion_group! generates undocumented public functions

use criterion::{Criterion, criterion_group, criterion_main};
use prm_core::*;

mod common;

fn smoothing(c: &mut Criterion) {
    let space = common::space();
    let local = common::WallExact;
    let roadmap = common::build(&space, &local, 1_000);
    let ctx = PlanningContext {
        space: &space,
        checker: &common::wall_with_gap,
        local_planner: &local,
        workspace: None,
    };
    let path = roadmap
        .query(&ctx, &[1.0, 1.0], &[9.0, 1.0], &QueryOptions::default())
        .unwrap()
        .path()
        .cloned()
        .unwrap();
    let opts = SmoothOptions::default();
    c.bench_function("smooth/wall-with-gap/exact", |b| {
        b.iter(|| smooth(&ctx, &path, &opts))
    });
    let sampled = StraightLine::new(&space, &common::wall_with_gap);
    let ctx = PlanningContext {
        local_planner: &sampled,
        ..ctx
    };
    c.bench_function("smooth/wall-with-gap/sampled", |b| {
        b.iter(|| smooth(&ctx, &path, &opts))
    });
}

criterion_group!(benches, smoothing);
criterion_main!(benches);
