use prm_core::*;

use crate::common::*;

#[test]
fn round_trip_answers_identically() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    for m in Metric::ALL {
        let opts = RoadmapOptions::default()
            .with_samples(300)
            .with_metric(m)
            .with_seed(3);
        let r = Roadmap::build(&c, &opts, &Termination::none(), &mut no_progress).unwrap();
        let parts = r.to_parts();
        let back = Roadmap::from_parts(parts.clone()).unwrap();
        assert_eq!(back.to_parts(), parts);
        assert_eq!(back.component_count(), r.component_count());
        for (s, g) in [([1.0, 1.0], [9.0, 9.0]), ([0.2, 9.0], [9.5, 0.5])] {
            let q = QueryOptions::default();
            assert_eq!(
                r.query(&c, &s, &g, &q).unwrap(),
                back.query(&c, &s, &g, &q).unwrap()
            );
        }
        // growing the reloaded roadmap continues the same random sequence
        let mut a = r.clone();
        let mut b = back;
        a.grow(&c, 20, &Termination::none(), &mut no_progress)
            .unwrap();
        b.grow(&c, 20, &Termination::none(), &mut no_progress)
            .unwrap();
        assert_eq!(a.to_parts(), b.to_parts());
    }
}

#[test]
fn bad_parts_are_errors() {
    let scene = Scene::default();
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let good = Roadmap::build(
        &c,
        &RoadmapOptions::default().with_samples(10),
        &Termination::none(),
        &mut no_progress,
    )
    .unwrap()
    .to_parts();
    let mut p = good.clone();
    p.nodes.pop();
    assert!(matches!(
        Roadmap::from_parts(p),
        Err(RoadmapPartsError::RaggedNodes { .. })
    ));
    let mut p = good.clone();
    p.edges.push((0, 99, 1.0));
    assert!(matches!(
        Roadmap::from_parts(p),
        Err(RoadmapPartsError::EdgeOutOfRange {
            edge: _,
            a: 0,
            b: 99,
            nodes: 10
        })
    ));
    let mut p = good.clone();
    p.edges.push((0, 1, f64::NAN));
    assert!(matches!(
        Roadmap::from_parts(p),
        Err(RoadmapPartsError::BadEdgeWeight { .. })
    ));
    let mut p = good.clone();
    p.nodes[3] = f64::INFINITY;
    assert!(matches!(
        Roadmap::from_parts(p),
        Err(RoadmapPartsError::NonFiniteNode { node: 1 })
    ));
    // an edge that is not invalid at an invalid node (a query would pass through it)
    let mut p = good.clone();
    let (a, _, _) = p.edges[0];
    p.node_states = vec![NodeState::Valid; 10];
    p.node_states[a as usize] = NodeState::Invalid;
    let e = Roadmap::from_parts(p.clone()).unwrap_err();
    assert!(
        matches!(e, RoadmapPartsError::EdgeAtInvalidNode { node, state: "valid", .. } if node == a),
        "{e}"
    );
    // with every edge there invalid (as revalidation leaves them) it is accepted
    p.edge_states = p
        .edges
        .iter()
        .map(|&(x, y, _)| {
            if x == a || y == a {
                EdgeState::Invalid
            } else {
                EdgeState::Valid
            }
        })
        .collect();
    let r = Roadmap::from_parts(p).unwrap();
    assert_eq!(r.node_state(NodeId(a)), Some(NodeState::Invalid));
    let mut p = good;
    p.dof = 0;
    assert!(matches!(
        Roadmap::from_parts(p),
        Err(RoadmapPartsError::ZeroDimension)
    ));
}

/// A roadmap whose sample count saturated at `u64::MAX` (counts read from a file saturate)
/// grows: the attempt indices wrap (`first + i` overflowed in debug builds, a panic).
#[test]
fn a_saturated_sample_count_grows() {
    let scene = Scene::wall_with_gap(4.0, 6.0);
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut p = Roadmap::build(
        &c,
        &RoadmapOptions::default().with_samples(10),
        &Termination::none(),
        &mut no_progress,
    )
    .unwrap()
    .to_parts();
    p.samples_drawn = u64::MAX;
    let mut r = Roadmap::from_parts(p).unwrap();
    r.grow(&c, 20, &Termination::none(), &mut no_progress)
        .unwrap();
    assert_eq!(r.node_count(), 30);
    assert_eq!(r.samples_drawn(), u64::MAX);
    for (_, q) in r.nodes() {
        assert!(scene.free(q));
    }
    // and enhances (the near-node budget test added to the saturated count overflowed), with
    // a huge random_targets too (8 times it overflowed)
    let mut options = EnhanceOptions::default();
    options.random_targets = usize::MAX;
    options.closest_pairs = 0;
    r.enhance(&c, &options, &Termination::none(), &mut no_progress)
        .unwrap();
    assert_eq!(r.samples_drawn(), u64::MAX);
}

/// Sizes a roadmap file cannot store are refused: `to_bytes` wrote the dimension, key length
/// and key group as `u32`, so a dimension of `2^32 + 2` came back as 2.
#[cfg(target_pointer_width = "64")]
#[test]
fn sizes_above_u32_are_refused() {
    let scene = Scene::default();
    let space = square(0.05);
    let local = Exact(&scene);
    let c = ctx(&space, &scene, &local);
    let mut empty = Roadmap::empty(&c, &RoadmapOptions::default())
        .unwrap()
        .to_parts();
    let big = (1usize << 32) + 2;
    let mut p = empty.clone();
    p.dof = big;
    let e = Roadmap::from_parts(p).unwrap_err();
    assert_eq!(
        e,
        RoadmapPartsError::SizeTooLarge {
            what: "dimension",
            value: big,
            max: u32::MAX as usize
        }
    );
    assert_eq!(
        e.to_string(),
        "the dimension is 4294967298, more than the 4294967295 a roadmap file can store"
    );
    // the largest stored size is accepted
    p = empty.clone();
    p.dof = u32::MAX as usize;
    assert!(Roadmap::from_parts(p).is_ok());
    // a configuration metric's key length and group are not stored: ignored as before
    p = empty.clone();
    (p.key_len, p.key_group) = (big, big);
    assert!(Roadmap::from_parts(p).is_ok());
    // a workspace metric's are
    empty.options.metric = Metric::WorkspaceEuclidean;
    for (what, key_len, key_group) in [("key length", big, 2), ("key group", 4, big)] {
        p = empty.clone();
        (p.key_len, p.key_group) = (key_len, key_group);
        assert!(
            matches!(
                Roadmap::from_parts(p),
                Err(RoadmapPartsError::SizeTooLarge { what: w, value, .. })
                    if w == what && value == big
            ),
            "{what}"
        );
    }
}
