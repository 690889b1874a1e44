//! Samples evaluated per second for a 7-joint trajectory (a timed 100-waypoint path).
#![allow(missing_docs)] // criterion_group! generates undocumented items

mod common;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use prm_trajectory::{Limits, PathTiming, time_path};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let tp = time_path(
        &common::path(100),
        &[Limits::new(1.0, 2.0)],
        PathTiming::Blended { tolerance: 0.02 },
    )
    .expect("valid path");
    let traj = tp.into_trajectory();
    let n = 1000;
    let times = traj.times_evenly(n).expect("1000 rows are allowed");
    let mut g = c.benchmark_group("sample");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("7_joints_1000_samples", |b| {
        b.iter(|| {
            for &t in &times {
                black_box(traj.sample(black_box(t)));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
