//! Certified arm edges ([`ArmEdgeCheck::Certified`]) against the dense parry oracle at a
//! hundredth of the resolution, on the shipped arm scenes and a scene of boxes and a
//! polygon with self-collision; and the comparison with sampling at the resolution.
//!
//! Properties: a certified edge is never one the oracle finds a collision on; a certified
//! prefix (`check_motion_prefix`) is free; most free edges are certified. Edges that sampling
//! accepts and certification rejects are split by the oracle into "sampling missed a
//! collision" and "certification is conservative" (the figures are printed with
//! `--nocapture`).

use crate::common::{random_config, scene};
use prm_scene::dense::DenseMotionChecker;
use prm_scene::prm_core::{LocalPlanner, MotionCheck, ValidityChecker};
use prm_scene::{ArmEdgeCheck, CheckerOptions, Scene};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// An arm among boxes and a triangle, self-collision on, thick links.
fn boxes_scene() -> Scene {
    Scene::from_toml_str(
        r#"
[robot]
kind = "planar-arm"
links = [1.0, 0.8, 0.8, 0.6, 0.5]
link_radius = 0.1
self_collision = true
bounds = [[-3.1, 3.1], [-3.0, 3.0], [-3.0, 3.0], [-3.0, 3.0], [-3.0, 3.0]]
[[obstacles]]
shape = "box"
min = [1.5, 0.5]
max = [2.5, 1.2]
[[obstacles]]
shape = "box"
min = [-3.0, -1.0]
max = [-2.2, 2.0]
[[obstacles]]
shape = "polygon"
points = [[0.5, -3.0], [2.0, -2.2], [0.8, -1.6]]
[planner]
resolution = 0.01
"#,
        "boxes.toml",
    )
    .unwrap()
}

#[derive(Debug, Default)]
struct Tally {
    edges: usize,
    dense_free: usize,
    certified: usize,
    sampled: usize,
    /// sampled accepted, certified rejected, dense finds a collision
    sampling_missed: usize,
    /// sampled accepted, certified rejected, dense finds none
    conservative: usize,
}

/// Random edges between valid configurations, `len` apart in configuration space at most.
fn tally(s: &Scene, edges: usize, max_len: f64, seed: u64) -> Tally {
    let certified = s.checker();
    assert_eq!(certified.edge_check(), ArmEdgeCheck::Certified);
    let sampled = s
        .checkers_with(&CheckerOptions::with_edge_check(ArmEdgeCheck::Sampled))
        .unwrap();
    let sampled = sampled.checker();
    let dense = DenseMotionChecker::new(s, s.space().resolution() / 100.0);
    let bounds = s.bounds();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t = Tally::default();
    while t.edges < edges {
        let a = random_config(s, &mut rng);
        if !certified.is_valid(&a) {
            continue;
        }
        let len = rng.random_range(0.05..max_len);
        let dir: Vec<f64> = a.iter().map(|_| rng.random_range(-1.0..1.0)).collect();
        let norm = dir.iter().map(|d| d * d).sum::<f64>().sqrt().max(1e-12);
        let b: Vec<f64> = a
            .iter()
            .zip(&dir)
            .zip(&bounds)
            .map(|((x, d), bd)| (x + len * d / norm).clamp(bd[0], bd[1]))
            .collect();
        if !certified.is_valid(&b) {
            continue;
        }
        t.edges += 1;
        let c = certified.check_motion(&a, &b).is_valid();
        let smp = sampled.check_motion(&a, &b).is_valid();
        let fine = dense.check_motion(&a, &b).is_valid();
        assert!(
            !c || fine,
            "certified an edge the dense oracle rejects: {a:?} -> {b:?}"
        );
        // the one-sided proof agrees and its prefix is free
        match certified.check_motion_prefix(&a, &b) {
            MotionCheck::Valid => assert!(fine, "{a:?} -> {b:?}"),
            MotionCheck::Invalid { last_valid } => {
                assert!((0.0..1.0).contains(&last_valid));
                let mid: Vec<f64> = a
                    .iter()
                    .zip(&b)
                    .map(|(x, y)| x + last_valid * (y - x))
                    .collect();
                assert!(dense.check_motion(&a, &mid).is_valid(), "{a:?} -> {b:?}");
            }
        }
        t.dense_free += fine as usize;
        t.certified += c as usize;
        t.sampled += smp as usize;
        if smp && !c {
            if fine {
                t.conservative += 1;
            } else {
                t.sampling_missed += 1;
            }
        }
    }
    t
}

fn check(name: &str, t: &Tally) {
    eprintln!("{name}: {t:?}");
    assert!(
        t.dense_free >= t.edges / 4,
        "{name}: too few free edges: {t:?}"
    );
    assert!(
        t.dense_free < t.edges,
        "{name}: no colliding edge to test: {t:?}"
    );
    // certification accepts at least 95% of the free edges
    assert!(t.certified * 100 >= t.dense_free * 95, "{name}: {t:?}");
    assert!(t.conservative * 50 <= t.edges, "{name}: {t:?}");
}

#[test]
fn certified_never_accepts_a_colliding_edge_arm7() {
    let s = scene("arm7.toml");
    check("arm7", &tally(&s, 150, 1.5, 1));
}

#[test]
fn certified_never_accepts_a_colliding_edge_arm4_discs() {
    let s = scene("arm4-discs.toml");
    check("arm4-discs", &tally(&s, 150, 1.5, 2));
}

#[test]
fn certified_never_accepts_a_colliding_edge_arm2() {
    let s = scene("arm2.toml");
    check("arm2", &tally(&s, 300, 2.0, 3));
}

#[test]
fn certified_never_accepts_a_colliding_edge_boxes_polygon_self_collision() {
    check("boxes", &tally(&boxes_scene(), 200, 1.5, 4));
}

/// An arm with a zero-length link (a joint offset) and self-collision: links 0 and 2, joined
/// only through it, touch in every configuration and are not tested against each other
/// (before, no configuration was free); the other pairs are, by the checker, the
/// certification and the oracle alike.
#[test]
fn links_joined_by_a_short_link_are_not_tested_against_each_other() {
    let s = Scene::from_toml_str(
        r#"
[robot]
kind = "planar-arm"
links = [1.0, 0.0, 1.0, 1.0]
link_radius = 0.05
self_collision = true
bounds = [[-3.1, 3.1], [-3.1, 3.1], [-3.1, 3.1], [-3.1, 3.1]]
[planner]
resolution = 0.01
"#,
        "offset.toml",
    )
    .unwrap();
    let prm_scene::Robot::PlanarArm(arm) = s.robot() else {
        panic!("an arm")
    };
    assert!(!arm.checks_pair(0, 2));
    assert!(arm.checks_pair(0, 3) && arm.checks_pair(1, 3));
    let checker = s.checker();
    let dense = DenseMotionChecker::new(&s, s.space().resolution() / 100.0);
    let bent = [0.0, 0.3, 0.4, -0.2];
    assert!(checker.is_valid(&bent) && dense.is_valid(&bent));
    // the last link folded back onto the first: pair (0, 3)
    let folded = [0.0, 0.0, 0.0, std::f64::consts::PI];
    assert!(!checker.is_valid(&folded) && !dense.is_valid(&folded));
    let why = s.first_collision(&folded).map(|c| c.to_string());
    assert!(
        why.as_ref().is_some_and(|w| w.contains("links 1 and 4")),
        "{why:?}"
    );
    check("offset-link", &tally(&s, 300, 1.5, 7));
}

#[test]
fn edge_check_from_scene_file_and_overrides() {
    let text = std::fs::read_to_string(crate::common::scenes_dir().join("arm2.toml")).unwrap();
    let sampled = Scene::from_toml_str(
        &text.replace("[planner]", "[planner]\nedge_check = \"sampled\""),
        "arm2.toml",
    )
    .unwrap();
    assert_eq!(sampled.planner().edge_check, Some(ArmEdgeCheck::Sampled));
    assert_eq!(sampled.checker().edge_check(), ArmEdgeCheck::Sampled);
    assert_eq!(
        sampled.checkers().checker().edge_check(),
        ArmEdgeCheck::Sampled
    );
    // a command-line override wins over the file
    let over = sampled
        .checkers_with(&CheckerOptions::with_edge_check(ArmEdgeCheck::Certified))
        .unwrap();
    assert_eq!(over.checker().edge_check(), ArmEdgeCheck::Certified);
    // round trip keeps the key
    let again = Scene::from_toml_str(&sampled.to_toml_string().unwrap(), "again").unwrap();
    assert_eq!(again, sampled);
    // unknown values are errors naming the line
    let bad = Scene::from_toml_str(
        &text.replace("[planner]", "[planner]\nedge_check = \"exact\""),
        "arm2.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(bad.contains("arm2.toml"), "{bad}");
    assert!(
        bad.contains("sampled") && bad.contains("certified"),
        "{bad}"
    );
    // parsing as the CLI flag does
    assert_eq!(
        "certified".parse::<ArmEdgeCheck>(),
        Ok(ArmEdgeCheck::Certified)
    );
    assert_eq!(ArmEdgeCheck::Sampled.to_string(), "sampled");
    assert!("Sampled".parse::<ArmEdgeCheck>().is_err());
}
