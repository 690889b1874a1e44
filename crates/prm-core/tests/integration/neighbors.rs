use prm_core::neighbors::{KdNeighbors, KeyMetric, LinearNeighbors, NearestNeighbors};
use prm_core::*;
use proptest::prelude::*;

use crate::common::*;

fn metric_of(i: usize) -> Metric {
    Metric::ALL[i % 4]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The k-d tree returns exactly what the linear scan returns, for all four metrics, with
    /// workspace keys from a toy two-link arm.
    #[test]
    fn kd_equals_linear(
        m in 0usize..4,
        configs in prop::collection::vec((-3.2f64..3.2, -3.2f64..3.2), 1..120),
        query in (-3.2f64..3.2, -3.2f64..3.2),
        k in 1usize..20,
        radius in 0.0f64..2.0,
        grid in any::<bool>(),
    ) {
        let metric = metric_of(m);
        let snap = |v: f64| if grid { (v * 2.0).round() / 2.0 } else { v };
        let key_of = |q: [f64; 2]| -> Vec<f64> {
            if metric.needs_workspace() {
                let mut out = vec![0.0; 4];
                TwoLink.reference_points(&q, &mut out);
                out
            } else {
                q.to_vec()
            }
        };
        let key_len = if metric.needs_workspace() { 4 } else { 2 };
        let km = KeyMetric::new(metric, 2);
        let mut kd = KdNeighbors::new(km, key_len).unwrap();
        let mut lin = LinearNeighbors::new(km, key_len);
        let mut keys = Vec::new();
        for (i, &(a, b)) in configs.iter().enumerate() {
            let key = key_of([snap(a), snap(b)]);
            keys.extend_from_slice(&key);
            kd.insert(&keys, i as u32);
            lin.insert(&keys, i as u32);
        }
        let q = key_of([snap(query.0), snap(query.1)]);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        kd.nearest(&keys, &q, k, None, &mut a);
        lin.nearest(&keys, &q, k, None, &mut b);
        prop_assert_eq!(&a, &b);
        kd.nearest(&keys, &keys[..key_len], k, Some(0), &mut a);
        lin.nearest(&keys, &keys[..key_len], k, Some(0), &mut b);
        prop_assert_eq!(&a, &b);
        kd.within(&keys, &q, radius, None, &mut a);
        lin.within(&keys, &q, radius, None, &mut b);
        prop_assert_eq!(&a, &b);
    }

    /// Symmetry, identity and the triangle inequality for the four metrics.
    #[test]
    fn metric_axioms(
        m in 0usize..4,
        a in (-3.2f64..3.2, -3.2f64..3.2),
        b in (-3.2f64..3.2, -3.2f64..3.2),
        c in (-3.2f64..3.2, -3.2f64..3.2),
    ) {
        let metric = metric_of(m);
        let space = ConfigSpace::new(vec![[-3.2, 3.2]; 2], 0.01).unwrap();
        let d = Distance::new(metric, Some(&TwoLink)).unwrap();
        let (a, b, c) = ([a.0, a.1], [b.0, b.1], [c.0, c.1]);
        let ab = d.between(&space, &a, &b);
        prop_assert!(ab >= 0.0);
        prop_assert_eq!(ab, d.between(&space, &b, &a));
        prop_assert_eq!(d.between(&space, &a, &a), 0.0);
        let (ac, cb) = (d.between(&space, &a, &c), d.between(&space, &c, &b));
        prop_assert!(ab <= ac + cb + 1e-12);
        // the key metric agrees with Distance
        let n = d.key_len(&space);
        let (mut ka, mut kb) = (vec![0.0; n], vec![0.0; n]);
        d.key(&a, &mut ka);
        d.key(&b, &mut kb);
        let km = KeyMetric::new(metric, d.group());
        prop_assert!((km.distance(&ka, &kb) - ab).abs() <= 1e-12);
        // the Euclidean lower bound used by the k-d tree holds
        let e = ka.iter().zip(&kb).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
        prop_assert!(ab >= km.euclid_lower_factor(n) * e - 1e-12);
        prop_assert!(ab <= e + 1e-12);
    }
}

#[test]
fn long_keys_fall_back_to_linear() {
    // 20-dimensional configurations: no k-d tree, same answers
    let space = ConfigSpace::new(vec![[0.0, 1.0]; 20], 0.1).unwrap();
    let free = |_: &[f64]| true;
    let local = StraightLine::new(&space, &free);
    let c = plain_ctx(&space, &free, &local);
    let r = Roadmap::build(
        &c,
        &RoadmapOptions::default().with_samples(100),
        &Termination::none(),
        &mut no_progress,
    )
    .unwrap();
    assert_eq!(r.node_count(), 100);
    assert_eq!(r.dof(), 20);
    let near = r.nearest_nodes(NodeId(0), 3);
    assert_eq!(near.len(), 3);
    assert!(near.windows(2).all(|w| w[0].1 <= w[1].1));
}
