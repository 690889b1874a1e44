//! The ALT query search (landmark bounds): optimal like Dijkstra, deterministic, saved in the
//! roadmap file and recomputed when a file has no landmark section.

use prm_core::*;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::*;

pub fn build(scene: &Scene, samples: usize, seed: u64, checking: EdgeChecking) -> Roadmap {
    let space = square(0.05);
    let local = Exact(scene);
    let c = ctx(&space, scene, &local);
    let opts = RoadmapOptions::default()
        .with_samples(samples)
        .with_seed(seed)
        .with_k(6);
    let mut r = Roadmap::empty(&c, &opts).unwrap();
    r.set_checking(checking);
    r.grow(&c, samples, &Termination::none(), &mut no_progress)
        .unwrap();
    r
}

/// The usable edges at every node, from the public edge list (independent of the crate's
/// search layout): `(other end, weight)`.
fn usable_adjacency(r: &Roadmap) -> Vec<Vec<(usize, f64)>> {
    let mut adj = vec![Vec::new(); r.node_count()];
    for (i, (a, b, w)) in r.edges().enumerate() {
        if r.edge_state(i) != Some(EdgeState::Invalid) {
            adj[a.index()].push((b.index(), w));
            adj[b.index()].push((a.index(), w));
        }
    }
    adj
}

/// `r` with its edges made valid, invalid or unchecked at random.
pub fn with_random_states(r: &Roadmap, seed: u64, invalid: f64, unchecked: f64) -> Roadmap {
    let mut parts = r.to_parts();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    parts.edge_states = (0..parts.edges.len())
        .map(|_| {
            let x: f64 = rng.random();
            if x < invalid {
                EdgeState::Invalid
            } else if x < invalid + unchecked {
                EdgeState::Unchecked
            } else {
                EdgeState::Valid
            }
        })
        .collect();
    Roadmap::from_parts(parts).unwrap()
}

/// Dijkstra's distances from `a` over the edges that are not invalid (the oracle).
fn dijkstra(r: &Roadmap, a: u32) -> Vec<f64> {
    let adj = usable_adjacency(r);
    let mut d = vec![f64::INFINITY; r.node_count()];
    let mut done = vec![false; r.node_count()];
    d[a as usize] = 0.0;
    // O(n^2) on purpose: independent of the crate's heaps and tie rules
    loop {
        let mut u = usize::MAX;
        for v in 0..d.len() {
            if !done[v] && d[v].is_finite() && (u == usize::MAX || d[v] < d[u]) {
                u = v;
            }
        }
        if u == usize::MAX {
            return d;
        }
        done[u] = true;
        for &(v, w) in &adj[u] {
            d[v] = d[v].min(d[u] + w);
        }
    }
}

/// Checks `search` against Dijkstra from a few sources to every node.
pub fn check_optimal(r: &Roadmap, sources: &[u32]) -> Result<(), TestCaseError> {
    check_optimal_with(r, sources, Heuristic::Auto)
}

/// [`check_optimal`] for searches with `heuristic`.
pub fn check_optimal_with(
    r: &Roadmap,
    sources: &[u32],
    heuristic: Heuristic,
) -> Result<(), TestCaseError> {
    let adj = usable_adjacency(r);
    for &a in sources {
        let d = dijkstra(r, a);
        for b in 0..r.node_count() as u32 {
            let found = r.search_with_heuristic(a, b, heuristic);
            match found {
                None => prop_assert!(d[b as usize].is_infinite(), "{a}->{b}: no route"),
                Some((cost, route)) => {
                    let want = d[b as usize];
                    prop_assert!(
                        (cost - want).abs() <= 1e-9 * want.max(1.0),
                        "{a}->{b}: {cost} vs dijkstra {want}"
                    );
                    // the route is made of usable edges and costs what it says
                    let mut along = 0.0;
                    for w in route.windows(2) {
                        let e = adj[w[0].index()]
                            .iter()
                            .filter(|&&(v, _)| v == w[1].index())
                            .map(|&(_, x)| x)
                            .fold(f64::INFINITY, f64::min);
                        prop_assert!(e.is_finite(), "{a}->{b}: route uses a missing edge");
                        along += e;
                    }
                    prop_assert!((along - cost).abs() <= 1e-9 * cost.max(1.0));
                }
            }
            for h in [Heuristic::Metric, Heuristic::Zero] {
                let (x, y) = (a.min(b), a.max(b));
                let other = r.search_with_heuristic(x, y, h).map(|x| x.0);
                let alt = r.search_with_heuristic(x, y, heuristic).map(|x| x.0);
                match (other, alt) {
                    (Some(p), Some(q)) => prop_assert!((p - q).abs() <= 1e-9 * p.max(1.0)),
                    (p, q) => prop_assert_eq!(p.is_some(), q.is_some()),
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// On random roadmaps whose edges are made valid, invalid or unchecked at random, ALT
    /// gives exactly Dijkstra's cost (to rounding), from several sources to every node.
    #[test]
    fn alt_costs_equal_dijkstra(seed in 0u64..1_000_000, invalid in 0.0f64..0.4, unchecked in 0.0f64..0.4) {
        let scene = Scene::wall_with_gap(3.0, 4.0);
        let r = with_random_states(&build(&scene, 300, seed, EdgeChecking::Eager), seed, invalid, unchecked);
        check_optimal(&r, &[0, 7, 123, 299])?;
    }
}

/// A roadmap of more than three dimensions gets 64 landmarks per component (32 up to three),
/// and its searches stay exact, on random edge states too.
#[test]
fn high_dimensional_roadmaps_use_more_landmarks_and_stay_optimal() {
    // a ball of radius 0.3 in the middle of the unit cube of 2, 3, 4 and 6 dimensions
    let free = |q: &[f64]| q.iter().map(|x| (x - 0.5) * (x - 0.5)).sum::<f64>() > 0.09;
    for (dof, landmarks) in [(2, 32), (3, 32), (4, 64), (6, 64)] {
        let space = ConfigSpace::new(vec![[0.0, 1.0]; dof], 0.02).unwrap();
        let local = StraightLine::new(&space, &free);
        let c = plain_ctx(&space, &free, &local);
        let opts = RoadmapOptions::default()
            .with_samples(400)
            .with_seed(dof as u64)
            .with_k(8);
        let r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
        assert_eq!(landmarks_for(dof), landmarks);
        assert_eq!(r.landmarks().count(), landmarks, "{dof} dimensions");
        check_optimal(&r, &[0, 11, 222, 399]).unwrap();
        let r = with_random_states(&r, 5, 0.2, 0.2);
        check_optimal(&r, &[3, 99]).unwrap();
    }
}

/// A lazy roadmap keeps its landmark table when queries mark edges invalid (distances only
/// grow, so the old bounds still hold): answers stay optimal on the changed graph.
#[test]
fn stale_landmarks_after_lazy_invalidation_stay_optimal() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let mut r = build(&scene, 400, 3, EdgeChecking::Lazy);
    let before = r.landmarks().clone();
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = QueryOptions::default();
    let mut invalid = 0;
    for (s, g) in [
        ([1.0, 1.0], [9.0, 1.0]),
        ([1.0, 9.0], [9.0, 9.0]),
        ([2.0, 5.0], [8.0, 2.0]),
    ] {
        r.query_lazy(&c, &s, &g, &opts).unwrap();
        invalid = r.edge_state_counts().invalid;
    }
    assert!(invalid > 0, "the wall should block some lazy edges");
    assert_eq!(r.landmarks_if_ready(), Some(&before));
    check_optimal(&r, &[0, 50, 399]).unwrap();
}

pub fn answer(r: &Roadmap, scene: &Scene, s: [f64; 2], g: [f64; 2]) -> QueryOutcome {
    let space = square(0.05);
    let local = Exact(scene);
    let c = ctx(&space, scene, &local);
    r.query(&c, &s, &g, &QueryOptions::default()).unwrap()
}

pub const PAIRS: [([f64; 2], [f64; 2]); 4] = [
    ([1.0, 1.0], [9.0, 1.0]),
    ([1.0, 9.0], [9.0, 8.0]),
    ([0.5, 2.0], [9.5, 3.0]),
    ([2.0, 8.0], [8.0, 8.5]),
];

/// The same roadmap and query give the same path, twice, with the table computed lazily in a
/// one-thread and a two-thread pool.
#[test]
fn answers_are_deterministic() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let r = build(&scene, 1500, 9, EdgeChecking::Eager);
    let once: Vec<_> = PAIRS
        .iter()
        .map(|&(s, g)| answer(&r, &scene, s, g))
        .collect();
    let twice: Vec<_> = PAIRS
        .iter()
        .map(|&(s, g)| answer(&r, &scene, s, g))
        .collect();
    assert_eq!(once, twice);
    assert!(
        once.iter()
            .all(|o| o.solution().is_some_and(|s| !s.nodes.is_empty()))
    );
    #[cfg(feature = "rayon")]
    for threads in [1, 2] {
        let fresh = Roadmap::from_parts(r.to_parts()).unwrap();
        assert!(fresh.landmarks_if_ready().is_none());
        let got: Vec<_> = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                PAIRS
                    .iter()
                    .map(|&(s, g)| answer(&fresh, &scene, s, g))
                    .collect()
            });
        assert_eq!(got, once, "{threads} threads");
        assert_eq!(fresh.landmarks_if_ready(), r.landmarks_if_ready());
    }
}

/// The landmark table survives a save and load bit for bit, and the loaded roadmap answers
/// identically without recomputing it.
#[test]
fn landmark_section_round_trips() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let r = build(&scene, 800, 5, EdgeChecking::Eager);
    let bytes = r.to_bytes(b"scene", b"");
    let loaded = Roadmap::from_bytes(&bytes).unwrap().roadmap;
    assert_eq!(loaded.landmarks_if_ready(), r.landmarks_if_ready());
    assert!(loaded.landmarks_if_ready().is_some());
    for &(s, g) in &PAIRS {
        assert_eq!(answer(&loaded, &scene, s, g), answer(&r, &scene, s, g));
    }
}

/// Rewrites a roadmap file keeping only the sections of kinds `1..=11` (a file written before
/// the landmark and settings sections existed).
fn without_new_sections(bytes: &[u8]) -> Vec<u8> {
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    let u64_at = |i: usize| u64::from_le_bytes(bytes[i..i + 8].try_into().unwrap());
    let count = u32_at(12) as usize;
    let mut kept = Vec::new();
    for i in 0..count {
        let at = 64 + i * 32;
        let (kind, off, len) = (
            u32_at(at),
            u64_at(at + 8) as usize,
            u64_at(at + 16) as usize,
        );
        if (1..=11).contains(&kind) {
            kept.push((kind, &bytes[off..off + len]));
        }
    }
    let table_end = 64 + kept.len() * 32;
    let total = table_end + kept.iter().map(|k| k.1.len()).sum::<usize>();
    let mut out = bytes[..64].to_vec();
    out[12..16].copy_from_slice(&(kept.len() as u32).to_le_bytes());
    out[16..24].copy_from_slice(&(total as u64).to_le_bytes());
    let mut offset = table_end;
    for (kind, data) in &kept {
        out.extend_from_slice(&kind.to_le_bytes());
        out.extend_from_slice(&0u32.to_le_bytes());
        out.extend_from_slice(&(offset as u64).to_le_bytes());
        out.extend_from_slice(&(data.len() as u64).to_le_bytes());
        out.extend_from_slice(&roadmap::io::xxh64(data).to_le_bytes());
        offset += data.len();
    }
    for (_, data) in &kept {
        out.extend_from_slice(data);
    }
    let mut head = out[..48].to_vec();
    head.extend_from_slice(&out[64..table_end]);
    let sum = roadmap::io::xxh64(&head);
    out[48..56].copy_from_slice(&sum.to_le_bytes());
    out
}

/// A file without the landmark section (an older writer) loads, and the table is recomputed
/// on the first query, giving the same answers.
#[test]
fn file_without_landmark_section_loads_and_recomputes() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let r = build(&scene, 600, 8, EdgeChecking::Eager);
    let old = without_new_sections(&r.to_bytes(b"", b""));
    let loaded = Roadmap::from_bytes(&old).unwrap().roadmap;
    assert!(loaded.landmarks_if_ready().is_none());
    assert_eq!(loaded.rejected_edges(), RejectedEdges::Discard);
    assert_eq!(loaded.to_parts(), r.to_parts());
    for &(s, g) in &PAIRS {
        assert_eq!(answer(&loaded, &scene, s, g), answer(&r, &scene, s, g));
    }
    assert_eq!(loaded.landmarks_if_ready(), r.landmarks_if_ready());
}

/// Growing the roadmap drops the table (new edges can shorten distances); the next query
/// computes one that fits the new graph.
#[test]
fn growing_recomputes_the_table() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let mut r = build(&scene, 300, 2, EdgeChecking::Eager);
    let n = r.landmarks().node_count();
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    r.grow(&c, 100, &Termination::none(), &mut no_progress)
        .unwrap();
    assert!(r.landmarks_if_ready().is_none());
    assert_eq!(r.landmarks().node_count(), n + 100);
    check_optimal(&r, &[0, 350]).unwrap();
}

/// A roadmap made from parts whose weights are not the metric lengths keeps them: `edges`
/// returns them and the search runs on them (here every weight doubled, which keeps the
/// metric a lower bound), still optimal like Dijkstra.
#[test]
fn stored_weights_that_are_not_metric_lengths_are_used() {
    let scene = Scene::wall_with_gap(3.0, 4.0);
    let r = build(&scene, 300, 11, EdgeChecking::Eager);
    let mut parts = r.to_parts();
    for e in &mut parts.edges {
        e.2 *= 2.0;
    }
    let doubled = Roadmap::from_parts(parts.clone()).unwrap();
    for ((_, _, w), (_, _, w2)) in r.edges().zip(doubled.edges()) {
        assert_eq!(w2, 2.0 * w);
    }
    assert_eq!(doubled.to_parts().edges, parts.edges);
    check_optimal(&doubled, &[0, 99, 250]).unwrap();
    let (c, _) = r.search(0, 250).unwrap();
    let (c2, _) = doubled.search(0, 250).unwrap();
    assert!((c2 - 2.0 * c).abs() < 1e-9 * c.max(1.0));
}
