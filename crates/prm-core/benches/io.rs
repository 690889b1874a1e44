//! Roadmap files: save, load (check + rebuild of the k-d tree and components), a query on the
//! loaded roadmap, and revalidation after a scene change, for 10^4, 10^5 and 10^6 nodes
//! (wall-with-gap scene, k = 10, exact local planner).
//!
//! `cargo bench -p prm-core --bench io` (`PRM_IO_MAX=100000` skips 10^6). File sizes and build
//! times are printed on stderr.
#![allow(missing_docs)] // criterion_group! generates undocumented public functions

use std::time::Instant;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use prm_core::*;

mod common;

/// The wall-with-gap scene plus a disc of radius 0.5 at (2, 7): the "changed" scene.
fn with_disc(q: &[f64]) -> bool {
    common::wall_with_gap(q) && (q[0] - 2.0).hypot(q[1] - 7.0) >= 0.5
}

struct WithDisc;

impl LocalPlanner for WithDisc {
    fn check_motion(&self, a: &[f64], b: &[f64]) -> MotionCheck {
        let base = common::WallExact.check_motion(a, b);
        if !base.is_valid() {
            return base;
        }
        // distance from the disc centre to the segment
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((2.0 - a[0]) * dx + (7.0 - a[1]) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (x, y) = (a[0] + t * dx, a[1] + t * dy);
        if (x - 2.0).hypot(y - 7.0) < 0.5 {
            MotionCheck::Invalid { last_valid: 0.0 }
        } else {
            MotionCheck::Valid
        }
    }
}

fn io(c: &mut Criterion) {
    let max: usize = std::env::var("PRM_IO_MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000);
    let space = common::space();
    let local = common::WallExact;
    let ctx = PlanningContext {
        space: &space,
        checker: &common::wall_with_gap,
        local_planner: &local,
        workspace: None,
    };
    let moved_local = WithDisc;
    let moved = PlanningContext {
        space: &space,
        checker: &with_disc,
        local_planner: &moved_local,
        workspace: None,
    };
    let dir = std::env::temp_dir().join(format!("prm-bench-io-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut group = c.benchmark_group("io");
    group.sample_size(10);
    for n in [10_000usize, 100_000, 1_000_000] {
        if n > max {
            continue;
        }
        let t = Instant::now();
        let roadmap = common::build(&space, &local, n);
        let built = t.elapsed();
        let path = dir.join(format!("{n}.roadmap"));
        let size = roadmap.save(&path, b"bench scene", b"").unwrap();
        eprintln!(
            "io/{n}: {} nodes, {} edges, built in {:.2} s, file {} bytes ({:.1} MB, {:.1} bytes/node)",
            roadmap.node_count(),
            roadmap.edge_count(),
            built.as_secs_f64(),
            size,
            size as f64 / 1e6,
            size as f64 / roadmap.node_count() as f64
        );
        group.bench_function(format!("to_bytes/{n}"), |b| {
            b.iter(|| roadmap.to_bytes(b"bench scene", b""))
        });
        group.bench_function(format!("save/{n}"), |b| {
            b.iter(|| roadmap.save(&path, b"bench scene", b"").unwrap())
        });
        let bytes = std::fs::read(&path).unwrap();
        group.bench_function(format!("from_bytes/{n}"), |b| {
            b.iter(|| Roadmap::from_bytes(&bytes).unwrap())
        });
        group.bench_function(format!("load/{n}"), |b| {
            b.iter(|| Roadmap::load(&path).unwrap())
        });
        group.bench_function(format!("info/{n}"), |b| {
            b.iter(|| roadmap::io::read_info(&path).unwrap())
        });
        let loaded = Roadmap::load(&path).unwrap().roadmap;
        let opts = QueryOptions::default();
        group.bench_function(format!("query/{n}/across-the-wall"), |b| {
            b.iter(|| loaded.query(&ctx, &[1.0, 1.0], &[9.0, 1.0], &opts).unwrap())
        });
        // the disc at (2, 7) appears: only edges whose box meets its box are re-checked
        let affected = |a: &[f64], b: &[f64]| {
            a[0].min(b[0]) <= 2.5
                && a[0].max(b[0]) >= 1.5
                && a[1].min(b[1]) <= 7.5
                && a[1].max(b[1]) >= 6.5
        };
        group.bench_function(format!("revalidate/{n}/disc-added"), |b| {
            b.iter_batched(
                || loaded.clone(),
                |mut r| r.revalidate(&moved, &affected).unwrap(),
                BatchSize::LargeInput,
            )
        });
        let mut r = loaded.clone();
        let rep = r.revalidate(&moved, &affected).unwrap();
        eprintln!(
            "io/{n}: revalidation re-checked {} of {} edges, {} changed",
            rep.edges_checked,
            r.edge_count(),
            rep.edges_changed()
        );
        let _ = std::fs::remove_file(&path);
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, io);
criterion_main!(benches);
