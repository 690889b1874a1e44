//! Query time on 10,000- and 100,000-node roadmaps (wall-with-gap scene, k = 10).
//!
//! - `query/N/across-the-wall`: a whole query (join start and goal, search), landmarks ready;
//! - `query/N/connect`: only joining start and goal: two nearest-node look-ups and the two
//!   local-planner calls a query makes here;
//! - `search/N/{zero,metric,landmarks}`: the graph search alone between the nodes the query
//!   joins, with each heuristic (zero = Dijkstra, metric = the former A*, landmarks = ALT);
//! - `search/N/hierarchy`: the same on the contraction hierarchy (made once beforehand; its
//!   time and the decision of `prepare_queries`' trial are printed to stderr);
//! - `query/N/random-100`: 100 random start/goal pairs on both sides of the wall per
//!   iteration (divide by 100; the median per pair is printed to stderr);
//! - `landmarks/N/compute`: computing the landmark table.
#![allow(missing_docs)] // criterion_group! generates undocumented public functions

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use prm_core::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;

fn query(c: &mut Criterion) {
    let space = common::space();
    let local = common::WallExact;
    let ctx = PlanningContext {
        space: &space,
        checker: &common::wall_with_gap,
        local_planner: &local,
        workspace: None,
    };
    let opts = QueryOptions::default();
    for n in [10_000usize, 100_000] {
        let roadmap = common::build(&space, &local, n);
        let t = std::time::Instant::now();
        let table = roadmap.landmarks();
        eprintln!(
            "{n} nodes, {} edges: landmarks ({} per component) in {:.1} ms, {} bytes ({:.1} per node); roadmap {} bytes",
            roadmap.edge_count(),
            table.count(),
            t.elapsed().as_secs_f64() * 1e3,
            table.memory_bytes(),
            table.memory_bytes() as f64 / n as f64,
            roadmap.memory_bytes(),
        );
        let (s, g) = ([1.0, 1.0], [9.0, 1.0]);
        c.bench_function(&format!("query/{n}/across-the-wall"), |b| {
            b.iter(|| roadmap.query(&ctx, &s, &g, &opts).unwrap())
        });
        // the nodes the query joins (nearest valid links), for the search-only figures
        let sol = roadmap.query(&ctx, &s, &g, &opts).unwrap();
        let nodes = &sol.solution().unwrap().nodes;
        let (a, z) = (nodes[0].0, nodes[nodes.len() - 1].0);
        c.bench_function(&format!("query/{n}/connect"), |b| {
            b.iter(|| {
                let sa = roadmap.nearest_to_key(&s, 1);
                let ga = roadmap.nearest_to_key(&g, 1);
                let ok1 = local.check_motion(&s, roadmap.node(sa[0].0)).is_valid();
                let ok2 = local.check_motion(roadmap.node(ga[0].0), &g).is_valid();
                (ok1, ok2)
            })
        });
        for (name, h) in [
            ("zero", Heuristic::Zero),
            ("metric", Heuristic::Metric),
            ("landmarks", Heuristic::Landmarks),
        ] {
            if n > 10_000 && h == Heuristic::Zero {
                continue;
            }
            c.bench_function(&format!("search/{n}/{name}"), |b| {
                b.iter(|| roadmap.search_with_heuristic(a, z, h).unwrap())
            });
        }
        // the contraction hierarchy, on a copy (the default queries above and below use it
        // once it exists)
        let indexed = Roadmap::from_parts(roadmap.to_parts()).unwrap();
        let t = std::time::Instant::now();
        let made = indexed
            .search_with_heuristic(a, z, Heuristic::Hierarchy)
            .is_some()
            && indexed.query_index().is_some();
        eprintln!(
            "{n} nodes: hierarchy {:?} in {:.1} ms; prepare_queries' trial: {:?}",
            indexed.query_index(),
            t.elapsed().as_secs_f64() * 1e3,
            Roadmap::from_parts(roadmap.to_parts())
                .unwrap()
                .prepare_queries()
                .map(|i| i.shortcuts),
        );
        if made {
            c.bench_function(&format!("search/{n}/hierarchy"), |b| {
                b.iter(|| {
                    indexed
                        .search_with_heuristic(a, z, Heuristic::Hierarchy)
                        .unwrap()
                })
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let pairs: Vec<([f64; 2], [f64; 2])> = (0..100)
            .map(|_| {
                loop {
                    let p = [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)];
                    let q = [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)];
                    if common::wall_with_gap(&p) && common::wall_with_gap(&q) {
                        break (p, q);
                    }
                }
            })
            .collect();
        let mut times: Vec<f64> = pairs
            .iter()
            .map(|(p, q)| {
                let t = std::time::Instant::now();
                for _ in 0..20 {
                    std::hint::black_box(roadmap.query(&ctx, p, q, &opts).unwrap());
                }
                t.elapsed().as_secs_f64() / 20.0
            })
            .collect();
        times.sort_by(f64::total_cmp);
        eprintln!(
            "{n} nodes: 100 random queries: median {:.1} us, p90 {:.1} us, max {:.1} us",
            times[50] * 1e6,
            times[90] * 1e6,
            times[99] * 1e6
        );
        c.bench_function(&format!("query/{n}/random-100"), |b| {
            b.iter(|| {
                for (p, q) in &pairs {
                    std::hint::black_box(roadmap.query(&ctx, p, q, &opts).unwrap());
                }
            })
        });
        c.bench_function(&format!("landmarks/{n}/compute"), |b| {
            b.iter_batched(
                || Roadmap::from_parts(roadmap.to_parts()).unwrap(),
                |r| r.landmarks().count(),
                BatchSize::LargeInput,
            )
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = query
}
criterion_main!(benches);
