//! Kept rejected edges ([`RejectedEdges::Keep`]): an obstacle removed later frees them
//! (issue 4, "removed obstacles free previously invalid edges again").

use prm_core::*;

use crate::common::*;

/// A full wall `4.5 < x < 5.5`: no way across (k = 15 on 400 nodes gives candidates across).
fn full_wall() -> Scene {
    Scene {
        boxes: vec![Aabb {
            min: [4.5, -1.0],
            max: [5.5, 11.0],
        }],
        discs: vec![],
    }
}

fn build(scene: &Scene, rejected: RejectedEdges) -> Roadmap {
    let space = square(0.05);
    let local = Exact(scene);
    let c = ctx(&space, scene, &local);
    let opts = RoadmapOptions::default()
        .with_samples(400)
        .with_seed(4)
        .with_k(15);
    Roadmap::build_with(&c, &opts, rejected, &Termination::none(), &mut no_progress).unwrap()
}

/// Components of the valid edges, by an independent union-find: the number of sets.
fn valid_components(r: &Roadmap) -> usize {
    let mut parent: Vec<usize> = (0..r.node_count()).collect();
    fn root(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for (i, (a, b, _)) in r.edges().enumerate() {
        if r.edge_state(i) == Some(EdgeState::Valid) {
            let (x, y) = (root(&mut parent, a.index()), root(&mut parent, b.index()));
            parent[x] = y;
        }
    }
    (0..r.node_count())
        .filter(|&i| root(&mut parent, i) == i)
        .count()
}

#[test]
fn issue_4_removed_obstacle_frees_kept_edges() {
    let wall = full_wall();
    let gap = Scene::wall_with_gap(4.0, 6.0);
    let kept = build(&wall, RejectedEdges::Keep);
    let discarded = build(&wall, RejectedEdges::Discard);
    // same nodes; Keep adds the rejected candidates as invalid edges, the valid ones agree
    assert_eq!(kept.to_parts().nodes, discarded.to_parts().nodes);
    let counts = kept.edge_state_counts();
    assert!(counts.invalid > 0);
    assert_eq!(counts.valid as usize, discarded.edge_count());
    assert_eq!(kept.component_count(), discarded.component_count());
    assert_eq!(kept.rejected_edges(), RejectedEdges::Keep);
    let wall_local = Exact(&wall);
    for (i, (a, b, _)) in kept.edges().enumerate() {
        let direct = wall_local
            .check_motion(kept.node(a), kept.node(b))
            .is_valid();
        assert_eq!(
            kept.edge_state(i) == Some(EdgeState::Valid),
            direct,
            "edge {i}"
        );
    }
    // the option and the invalid edges survive a save and load
    let loaded = Roadmap::from_bytes(&kept.to_bytes(b"", b""))
        .unwrap()
        .roadmap;
    assert_eq!(loaded.rejected_edges(), RejectedEdges::Keep);
    assert_eq!(loaded.to_parts(), kept.to_parts());

    // open a gap in the wall and re-check everything
    let space = square(0.05);
    let local = Exact(&gap);
    let c = ctx(&space, &gap, &local);
    let across = ([1.0, 5.0], [9.0, 5.0]);
    let before = kept.component_count();
    let mut kept = loaded;
    let report = kept.revalidate(&c, &|_, _| true).unwrap();
    assert!(report.edges_restored > 0);
    assert_eq!(report.edges_invalidated, 0);
    // every kept edge now has the state a direct check in the new scene gives
    for (i, (a, b, _)) in kept.edges().enumerate() {
        let direct = local.check_motion(kept.node(a), kept.node(b)).is_valid();
        let want = if direct {
            EdgeState::Valid
        } else {
            EdgeState::Invalid
        };
        assert_eq!(kept.edge_state(i), Some(want), "edge {i}");
    }
    assert!(kept.component_count() < before);
    assert_eq!(kept.component_count(), valid_components(&kept));
    let left = kept.nearest_to_key(&across.0, 1)[0].0;
    let right = kept.nearest_to_key(&across.1, 1)[0].0;
    assert!(kept.same_component(left, right));
    let opts = QueryOptions::default();
    let out = kept.query(&c, &across.0, &across.1, &opts).unwrap();
    assert!(out.path().is_some(), "{out:?}");

    // without kept edges nothing can cross: the gap opens no edge
    let mut discarded = discarded;
    discarded.revalidate(&c, &|_, _| true).unwrap();
    assert_eq!(discarded.edge_state_counts().invalid, 0);
    let l = discarded.nearest_to_key(&across.0, 1)[0].0;
    let r = discarded.nearest_to_key(&across.1, 1)[0].0;
    assert!(!discarded.same_component(l, r));
}
