//! Time to time a 100-waypoint, 7-joint path (stop at waypoints, blended).
#![allow(missing_docs)] // criterion_group! generates undocumented items

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use prm_trajectory::{Limits, PathTiming, time_path};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let path = common::path(100);
    let limits = [Limits::new(1.0, 2.0)];
    let mut g = c.benchmark_group("time_path");
    g.bench_function("100_waypoints_stop", |b| {
        b.iter(|| time_path(black_box(&path), &limits, PathTiming::StopAtWaypoints))
    });
    g.bench_function("100_waypoints_blended", |b| {
        b.iter(|| {
            time_path(
                black_box(&path),
                &limits,
                PathTiming::Blended { tolerance: 0.02 },
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
