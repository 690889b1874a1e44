//! The exact swept-volume checks of point, disc and ball robots agree with the independent
//! dense checker: what the exact check accepts, the dense walk accepts; what the dense walk
//! rejects, the exact check rejects; and the reported valid prefix is valid.

use crate::common::{random_config, scene};
use prm_scene::dense::DenseMotionChecker;
use prm_scene::prm_core::{LocalPlanner, MotionCheck, ValidityChecker};
use prm_scene::{Obstacle, PlannerSection, PointRobot, Robot, Scene, Shape};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A disc among every 2-D shape kind, polygons included.
const MIXED: &str = r#"
[robot]
kind = "point"
bounds = [[0.0, 10.0], [0.0, 10.0]]
radius = 0.3
[[obstacles]]
shape = "box"
min = [2.0, 2.0]
max = [3.0, 6.0]
[[obstacles]]
shape = "circle"
center = [6.0, 6.0]
radius = 1.2
[[obstacles]]
shape = "polygon"
points = [[6.0, 1.0], [9.0, 2.0], [8.0, 4.0], [6.5, 3.5]]
[[obstacles]]
shape = "polygon"
points = [[1.0, 9.0], [2.0, 7.0], [4.0, 9.5]]
"#;

fn compare(scene: &Scene, segments: usize, seed: u64) -> (usize, usize) {
    let checker = scene.checker();
    let dense = DenseMotionChecker::new(scene, 2e-3);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut valid, mut invalid) = (0, 0);
    let mut tested = 0;
    while tested < segments {
        let a = random_config(scene, &mut rng);
        if !checker.is_valid(&a) {
            continue;
        }
        // short and long segments
        let len = if rng.random_bool(0.5) { 0.5 } else { 6.0 };
        let b: Vec<f64> = a
            .iter()
            .zip(scene.bounds())
            .map(|(x, bd)| (x + rng.random_range(-len..len)).clamp(bd[0], bd[1]))
            .collect();
        tested += 1;
        let exact = checker.check_motion(&a, &b);
        let slow = dense.check_motion(&a, &b);
        if exact.is_valid() {
            valid += 1;
            assert!(
                slow.is_valid(),
                "exact accepts {a:?} -> {b:?}, dense rejects it"
            );
        } else {
            invalid += 1;
        }
        if !slow.is_valid() {
            assert!(
                !exact.is_valid(),
                "dense rejects {a:?} -> {b:?}, exact accepts it"
            );
        }
        // the valid prefix reported by the exact check is valid (for the dense checker too:
        // it ends clear of the obstacle by more than the dense contact tolerance), and a
        // little more than its margin further is not
        if let MotionCheck::Invalid { last_valid } = checker.check_motion_prefix(&a, &b) {
            assert!(!exact.is_valid());
            let mid: Vec<f64> = a
                .iter()
                .zip(&b)
                .map(|(x, y)| x + last_valid * (y - x))
                .collect();
            assert!(
                dense.check_motion(&a, &mid).is_valid(),
                "prefix {last_valid} of {a:?} -> {b:?}"
            );
            assert!(
                checker.check_motion(&a, &mid).is_valid(),
                "prefix {last_valid} of {a:?} -> {b:?}"
            );
            let length = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
                .sqrt();
            let t = (last_valid + 1e-6 + 1e-6 / length).min(1.0);
            let past: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect();
            assert!(!checker.check_motion(&a, &past).is_valid());
        } else {
            assert!(exact.is_valid());
        }
    }
    (valid, invalid)
}

#[test]
fn narrow_passage_exact_agrees_with_dense() {
    let (v, i) = compare(&scene("narrow-passage.toml"), 300, 1);
    assert!(v > 30 && i > 30, "{v} valid, {i} invalid");
}

#[test]
fn maze_exact_agrees_with_dense() {
    let (v, i) = compare(&scene("maze.toml"), 300, 2);
    assert!(v > 30 && i > 30, "{v} valid, {i} invalid");
}

#[test]
fn window3d_exact_agrees_with_dense() {
    let (v, i) = compare(&scene("window3d.toml"), 200, 3);
    assert!(v > 20 && i > 20, "{v} valid, {i} invalid");
}

#[test]
fn mixed_shapes_exact_agrees_with_dense() {
    let mixed = Scene::from_toml_str(MIXED, "mixed.toml").unwrap();
    let (v, i) = compare(&mixed, 300, 4);
    assert!(v > 30 && i > 30, "{v} valid, {i} invalid");
    let point = Scene::from_toml_str(
        &MIXED.replace("radius = 0.3", "radius = 0.0"),
        "mixed0.toml",
    )
    .unwrap();
    compare(&point, 300, 5);
}

#[test]
fn configurations_agree_with_dense() {
    for name in [
        "narrow-passage.toml",
        "maze.toml",
        "window3d.toml",
        "arm7.toml",
    ] {
        let s = scene(name);
        let checker = s.checker();
        let dense = DenseMotionChecker::tenth_of_resolution(&s);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..500 {
            let q = random_config(&s, &mut rng);
            assert_eq!(checker.is_valid(&q), dense.is_valid(&q), "{name}: {q:?}");
        }
    }
    let mixed = Scene::from_toml_str(MIXED, "mixed.toml").unwrap();
    let checker = mixed.checker();
    let dense = DenseMotionChecker::new(&mixed, 0.01);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for _ in 0..2000 {
        let q = random_config(&mixed, &mut rng);
        assert_eq!(checker.is_valid(&q), dense.is_valid(&q), "{q:?}");
        let c = checker.clearance(&q).unwrap();
        assert_eq!(c > 0.0, checker.is_valid(&q), "clearance {c} at {q:?}");
    }
}

/// A collision hidden between two far-apart samples: sampling at the resolution of a
/// coarse space misses a thin wall, the exact check does not.
#[test]
fn no_collision_hides_between_samples() {
    let text = MIXED.replace("[robot]", "[planner]\nresolution = 5.0\n[robot]");
    let s = Scene::from_toml_str(&text, "coarse.toml").unwrap();
    let checker = s.checker();
    // through the box [2, 3] x [2, 6], endpoints free
    assert!(!checker.check_motion(&[1.0, 4.0], &[4.0, 4.0]).is_valid());
    let sampled = prm_scene::prm_core::StraightLine::new(s.space(), &checker);
    assert!(sampled.check_motion(&[1.0, 4.0], &[4.0, 4.0]).is_valid());
}

/// A cluttered scene (enough obstacles for the grid broad phase), 2-D with polygons or 3-D.
fn clutter(dim: usize, n: usize, radius: f64, seed: u64) -> Scene {
    use prm_scene::{Obstacle, PlannerSection, PointRobot, Robot, Shape};
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let obstacles = (0..n)
        .map(|i| {
            let c: Vec<f64> = (0..dim).map(|_| rng.random_range(0.0..20.0)).collect();
            let s = rng.random_range(0.2..1.5);
            match (i % 3, dim) {
                (0, _) => Obstacle::new(Shape::Box {
                    min: c.clone(),
                    max: c.iter().map(|v| v + s).collect(),
                }),
                (1, 2) => Obstacle::new(Shape::Circle {
                    center: [c[0], c[1]],
                    radius: s / 2.0,
                }),
                (1, _) => Obstacle::new(Shape::Sphere {
                    center: [c[0], c[1], c[2]],
                    radius: s / 2.0,
                }),
                (_, 2) => Obstacle::new(Shape::Polygon {
                    points: vec![[c[0], c[1]], [c[0] + s, c[1]], [c[0] + s / 2.0, c[1] + s]],
                }),
                _ => Obstacle::new(Shape::Box {
                    min: c.clone(),
                    max: c.iter().map(|v| v + s / 3.0).collect(),
                }),
            }
        })
        .collect();
    let robot = Robot::Point(PointRobot::new(dim, radius).unwrap());
    Scene::new(
        robot,
        vec![[0.0, 20.0]; dim],
        obstacles,
        None,
        PlannerSection::default(),
        "clutter",
    )
    .unwrap()
}

#[test]
fn grid_broad_phase_agrees_with_dense() {
    for (dim, radius, seed) in [(2, 0.0, 1), (2, 0.2, 2), (3, 0.3, 3)] {
        let s = clutter(dim, 120, radius, seed);
        let checker = s.checker();
        let dense = DenseMotionChecker::new(&s, 0.01);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 10);
        for _ in 0..1000 {
            let q = random_config(&s, &mut rng);
            assert_eq!(checker.is_valid(&q), dense.is_valid(&q), "{dim}-d: {q:?}");
        }
        let (v, i) = compare(&s, 150, seed + 20);
        assert!(v > 10 && i > 10, "{v} valid, {i} invalid");
    }
}

/// Big obstacles overlapping in the middle of the scene (too big for the grid's cell lists:
/// most go to the broad phase's tree), with small ones all over it.
fn overlapping(dim: usize, n: usize, big: [f64; 2], radius: f64, seed: u64) -> Scene {
    use prm_scene::{Obstacle, PlannerSection, PointRobot, Robot, Shape};
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let obstacles = (0..2 * n)
        .map(|i| {
            let (lo, hi, s) = if i < n {
                (6.0, 14.0, rng.random_range(big[0]..big[1]))
            } else {
                (0.0, 20.0, rng.random_range(0.05..0.3))
            };
            let c: Vec<f64> = (0..dim).map(|_| rng.random_range(lo..hi)).collect();
            match (i % 2, dim) {
                (0, _) => Obstacle::new(Shape::Box {
                    min: c.clone(),
                    max: c.iter().map(|v| v + s).collect(),
                }),
                (_, 2) => Obstacle::new(Shape::Circle {
                    center: [c[0], c[1]],
                    radius: s / 2.0,
                }),
                _ => Obstacle::new(Shape::Sphere {
                    center: [c[0], c[1], c[2]],
                    radius: s / 2.0,
                }),
            }
        })
        .collect();
    let robot = Robot::Point(PointRobot::new(dim, radius).unwrap());
    Scene::new(
        robot,
        vec![[0.0, 20.0]; dim],
        obstacles,
        None,
        PlannerSection::default(),
        "overlapping",
    )
    .unwrap()
}

#[test]
fn tree_broad_phase_agrees_with_dense() {
    // sizes for which the cell lists' budget leaves about 100 big ones
    // to the tree
    let cases = [
        (2, 300, [4.0, 10.0], 0.0, 31),
        (2, 300, [4.0, 10.0], 0.2, 32),
        (3, 400, [5.0, 10.0], 0.3, 33),
    ];
    for (dim, n, big, radius, seed) in cases {
        let s = overlapping(dim, n, big, radius, seed);
        let checker = s.checker();
        let dense = DenseMotionChecker::new(&s, 0.01);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 10);
        let mut hits = 0;
        for _ in 0..1000 {
            let q = random_config(&s, &mut rng);
            let valid = checker.is_valid(&q);
            assert_eq!(valid, dense.is_valid(&q), "{dim}-d: {q:?}");
            hits += !valid as usize;
        }
        assert!(hits > 100, "{hits}");
        let (v, i) = compare(&s, 150, seed + 20);
        assert!(v > 10 && i > 10, "{v} valid, {i} invalid");
    }
}

/// A point robot of radius 0 or 0.3, 2-d or 3-d, among six random boxes, discs, triangles
/// and balls in `[0, 10]^dim` (the scenes the API review drew its prefixes from).
fn random_point_scene(rng: &mut ChaCha8Rng, dim: usize, radius: f64) -> Scene {
    let obstacles = (0..6)
        .map(|_| {
            let c: Vec<f64> = (0..dim).map(|_| rng.random_range(1.0..9.0)).collect();
            let h: Vec<f64> = (0..dim).map(|_| rng.random_range(0.2..1.2)).collect();
            match (dim, rng.random_range(0..3)) {
                (2, 0) => Obstacle::new(Shape::Circle {
                    center: [c[0], c[1]],
                    radius: h[0],
                }),
                (2, 1) => Obstacle::new(Shape::Polygon {
                    points: vec![[c[0], c[1]], [c[0] + h[0], c[1]], [c[0], c[1] + h[1]]],
                }),
                (3, 0) => Obstacle::new(Shape::Sphere {
                    center: [c[0], c[1], c[2]],
                    radius: h[0],
                }),
                _ => Obstacle::new(Shape::Box {
                    min: c.iter().zip(&h).map(|(c, h)| c - h).collect(),
                    max: c.iter().zip(&h).map(|(c, h)| c + h).collect(),
                }),
            }
        })
        .collect();
    let robot = Robot::Point(PointRobot::new(dim, radius).unwrap());
    Scene::new(
        robot,
        vec![[0.0, 10.0]; dim],
        obstacles,
        None,
        PlannerSection::default(),
        "random",
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// Every valid prefix the exact check reports (radius 0 included, where the prefix used
    /// to end on the obstacle's surface) is accepted by the dense oracle, whose contact
    /// tolerance is 1e-9: a planner keeping the prefix makes no node touching an obstacle.
    #[test]
    fn the_dense_oracle_accepts_every_point_prefix(
        seed in any::<u64>(),
        dim in 2usize..=3,
        thick in any::<bool>(),
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let scene = random_point_scene(&mut rng, dim, if thick { 0.3 } else { 0.0 });
        let checker = scene.checker();
        let dense = DenseMotionChecker::new(&scene, 2e-3);
        let mut prefixes = 0;
        for _ in 0..200 {
            let a = random_config(&scene, &mut rng);
            let b = random_config(&scene, &mut rng);
            if !checker.is_valid(&a) {
                continue;
            }
            let MotionCheck::Invalid { last_valid } = checker.check_motion_prefix(&a, &b) else {
                continue;
            };
            prefixes += 1;
            let end: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + last_valid * (y - x)).collect();
            prop_assert!(dense.is_valid(&end), "prefix {} of {:?} -> {:?} ends at {:?}", last_valid, a, b, end);
            prop_assert!(
                dense.check_motion(&a, &end).is_valid(),
                "prefix {} of {:?} -> {:?}", last_valid, a, b
            );
            prop_assert!(checker.check_motion(&a, &end).is_valid());
        }
        prop_assert!(prefixes > 0, "no prefix in 200 motions");
    }
}
