use prm_core::*;
use proptest::prelude::*;

use crate::common::*;

fn run(scene: &Scene, opts: &PlanOptions) -> (RoadmapParts, Option<Path>) {
    let space = square(0.05);
    let local = Exact(scene);
    let c = ctx(&space, scene, &local);
    // through the roadmap: the straight line (1, 1)-(9, 9) passes the gap, and plan would
    // answer it without building anything
    let mut opts = opts.clone();
    opts.query.direct = DirectLine::Skip;
    let r = plan(&c, &[1.0, 1.0], &[9.0, 9.0], &opts, &mut no_progress).unwrap();
    assert!(r.roadmap.node_count() > 0);
    (r.roadmap.to_parts(), r.path().cloned())
}

#[cfg(feature = "rayon")]
fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[cfg(feature = "rayon")]
#[test]
fn thread_count_does_not_change_the_roadmap() {
    let scene = Scene::wall_with_gap(4.8, 5.2);
    for strategy in [ConnectStrategy::Graph, ConnectStrategy::Forest] {
        for sampler in [SamplerKind::Uniform, SamplerKind::Bridge { sigma: None }] {
            let mut opts = PlanOptions::default()
                .with_samples(700)
                .with_seed(11)
                .with_timeout(None);
            opts.roadmap.strategy = strategy;
            opts.roadmap.sampler = sampler;
            let one = in_pool(1, || run(&scene, &opts));
            let two = in_pool(2, || run(&scene, &opts));
            let four = in_pool(4, || run(&scene, &opts));
            assert_eq!(one.0.nodes, two.0.nodes);
            assert_eq!(one.0.edges, two.0.edges);
            assert_eq!(one, two);
            assert_eq!(one, four);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// The same seed twice gives the same roadmap and path; another seed another roadmap.
    #[test]
    fn same_seed_same_result(seed in 0u64..1_000_000) {
        let scene = Scene::wall_with_gap(4.5, 5.5);
        let opts = PlanOptions::default().with_samples(150).with_seed(seed).with_timeout(None);
        let a = run(&scene, &opts);
        let b = run(&scene, &opts);
        prop_assert_eq!(&a, &b);
        let c = run(&scene, &opts.clone().with_seed(seed + 1));
        prop_assert_ne!(a.0.nodes, c.0.nodes);
    }
}
