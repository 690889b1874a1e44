//! Time to compute a synchronised 7-joint minimum-time trajectory.
#![allow(missing_docs)] // criterion_group! generates undocumented items

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use prm_trajectory::{JointTrajectory, Synchronization};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let (s, g, l) = common::seven_joints();
    let v0 = vec![0.1; 7];
    let vf = vec![-0.1; 7];
    let mut grp = c.benchmark_group("min_time");
    for (name, sync) in [
        ("phase", Synchronization::Phase),
        ("time", Synchronization::Time),
    ] {
        grp.bench_function(format!("7_joints_{name}"), |b| {
            b.iter(|| JointTrajectory::minimum_time(black_box(&s), black_box(&g), &l, sync))
        });
    }
    grp.bench_function("7_joints_time_nonzero_velocities", |b| {
        b.iter(|| {
            JointTrajectory::minimum_time_between(
                black_box(&s),
                &v0,
                black_box(&g),
                &vf,
                &l,
                Synchronization::Time,
                0.0,
            )
        })
    });
    grp.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
