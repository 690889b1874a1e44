//! The roadmap file: round trips answer identically, and loading never panics on any bytes.

use prm_core::*;
use proptest::prelude::*;

use crate::common::*;

fn built(metric: Metric, lazy: bool, n: usize) -> (Roadmap, Scene) {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let opts = RoadmapOptions::default()
        .with_samples(n)
        .with_metric(metric)
        .with_seed(11);
    let r = if lazy {
        Roadmap::build_lazy(&c, &opts, &Termination::none(), &mut no_progress).unwrap()
    } else {
        let mut r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
        r.enhance(
            &c,
            &EnhanceOptions::default(),
            &Termination::none(),
            &mut no_progress,
        )
        .unwrap();
        r
    };
    (r, scene)
}

#[test]
fn saved_roadmaps_answer_identically() {
    let queries = [
        ([1.0, 1.0], [9.0, 9.0]),
        ([0.2, 9.0], [9.5, 0.5]),
        ([4.0, 2.0], [6.0, 8.0]),
        ([1.0, 5.0], [9.0, 5.0]),
    ];
    for lazy in [false, true] {
        for m in Metric::ALL {
            let (mut r, scene) = built(m, lazy, 250);
            let space = square(0.05);
            let local = Exact(&scene);
            let c = ctx(&space, &scene, &local);
            if lazy {
                // learn some states first, so the file holds all three
                r.query_lazy(&c, &[1.0, 1.0], &[9.0, 2.0], &QueryOptions::default())
                    .unwrap();
            }
            let bytes = r.to_bytes(b"scene", b"meta");
            let back = Roadmap::from_bytes(&bytes).unwrap();
            assert_eq!(back.roadmap.to_parts(), r.to_parts());
            assert_eq!(back.roadmap.component_count(), r.component_count());
            assert_eq!(back.info.nodes as usize, r.node_count());
            // saving the loaded roadmap gives the same bytes
            assert_eq!(back.roadmap.to_bytes(b"scene", b"meta"), bytes);
            let mut a = r.clone();
            let mut b = back.roadmap;
            for (s, g) in queries {
                let q = QueryOptions::default();
                assert_eq!(
                    a.query(&c, &s, &g, &q).unwrap(),
                    b.query(&c, &s, &g, &q).unwrap()
                );
                assert_eq!(
                    a.query_lazy(&c, &s, &g, &q).unwrap(),
                    b.query_lazy(&c, &s, &g, &q).unwrap()
                );
            }
            assert_eq!(a.to_parts(), b.to_parts());
        }
    }
}

#[test]
fn revalidated_states_survive_a_round_trip() {
    let (mut r, _) = built(Metric::ConfigEuclidean, false, 300);
    let space = square(0.05);
    // the gap closes: a full wall
    let closed = Scene::wall_with_gap(5.0, 5.0);
    let local = Exact(&closed);
    let c = ctx(&space, &closed, &local);
    let wall = |a: &[f64], b: &[f64]| a[0].min(b[0]) <= 5.5 && a[0].max(b[0]) >= 4.5;
    let report = r.revalidate(&c, &wall).unwrap();
    assert!(report.edges_invalidated > 0);
    let mut oracle = r.clone();
    oracle.revalidate_all(&c).unwrap();
    assert_eq!(oracle.edge_states(), r.edge_states());
    let back = Roadmap::from_bytes(&r.to_bytes(b"", b"")).unwrap().roadmap;
    assert_eq!(back.edge_states(), r.edge_states());
    assert_eq!(back.component_count(), r.component_count());
    let answer = back
        .query(&c, &[1.0, 1.0], &[9.0, 9.0], &QueryOptions::default())
        .unwrap();
    assert!(answer.path().is_none(), "no path through a closed wall");
}

fn sample_bytes() -> Vec<u8> {
    let (mut r, scene) = built(Metric::WorkspaceEuclidean, true, 40);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    r.query_lazy(&c, &[1.0, 1.0], &[9.0, 2.0], &QueryOptions::default())
        .unwrap();
    r.to_bytes(b"name = \"toy\"", b"resolution=0.05\n")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let _ = Roadmap::from_bytes(&bytes);
        // with a valid magic and version, the parser gets further
        let mut b = sample_bytes()[..12].to_vec();
        b.extend_from_slice(&bytes);
        prop_assert!(Roadmap::from_bytes(&b).is_err());
    }

    #[test]
    fn mutated_files_never_panic(
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..8),
        cut in any::<prop::sample::Index>(),
        insert in proptest::collection::vec(any::<u8>(), 0..16),
        at in any::<prop::sample::Index>(),
        mode in 0..4u8,
    ) {
        let good = sample_bytes();
        let mut b = good.clone();
        match mode {
            0 => for (i, x) in &flips { let i = i.index(b.len()); b[i] ^= x | 1; },
            1 => b.truncate(cut.index(b.len())),
            2 => { let i = at.index(b.len() + 1); b.splice(i..i, insert.iter().copied()); }
            _ => {
                // flip bytes, then fix the checksums so the deeper checks are reached
                for (i, x) in &flips { let i = i.index(b.len()); b[i] ^= x; }
                reseal(&mut b);
            }
        }
        match Roadmap::from_bytes(&b) {
            Ok(l) => {
                // whatever loads is a consistent roadmap
                prop_assert_eq!(l.roadmap.edge_states().len(), l.roadmap.edge_count());
                if mode != 3 && b != good {
                    // only damage to a cache (the landmark table) is passed over: the roadmap,
                    // its scene and its metadata are the saved ones
                    let want = Roadmap::from_bytes(&good).unwrap();
                    prop_assert_eq!(l.roadmap.to_parts(), want.roadmap.to_parts());
                    prop_assert_eq!((&l.scene, &l.meta), (&want.scene, &want.meta));
                }
            }
            Err(e) => { prop_assert!(!e.to_string().is_empty()); }
        }
    }
}

/// Recomputes the section checksums and the header checksum of a (possibly damaged) file,
/// where the table still allows it.
fn reseal(b: &mut [u8]) {
    let u32_at = |b: &[u8], i: usize| u32::from_le_bytes(b[i..i + 4].try_into().unwrap());
    let u64_at = |b: &[u8], i: usize| u64::from_le_bytes(b[i..i + 8].try_into().unwrap());
    if b.len() < 64 {
        return;
    }
    let count = u32_at(b, 12) as usize;
    let table_end = 64 + count.min(64) * 32;
    if table_end > b.len() || count > 64 {
        return;
    }
    for i in 0..count {
        let at = 64 + i * 32;
        let (off, len) = (u64_at(b, at + 8), u64_at(b, at + 16));
        let Some(end) = off.checked_add(len) else {
            continue;
        };
        if end as usize > b.len() {
            continue;
        }
        let sum = prm_core::roadmap::io::xxh64(&b[off as usize..end as usize]);
        b[at + 24..at + 32].copy_from_slice(&sum.to_le_bytes());
    }
    let mut head = b[..48].to_vec();
    head.extend_from_slice(&b[64..table_end]);
    let sum = prm_core::roadmap::io::xxh64(&head);
    b[48..56].copy_from_slice(&sum.to_le_bytes());
}
