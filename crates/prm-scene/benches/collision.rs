//! Collision-checking throughput on every shipped scene: configuration checks per second
//! and motion (edge) checks per second, on configurations drawn from a seeded RNG. Arm
//! scenes bench both edge checks: `motion` (the default, certified) and `motion-sampled`.
//!
//! Run: `cargo bench -p prm-scene --bench collision -- --warm-up-time 1 --measurement-time 3`

#![allow(missing_docs)] // criterion_group! generates an undocumented function

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use prm_scene::prm_core::{LocalPlanner, ValidityChecker};
use prm_scene::{ArmEdgeCheck, Scene, SceneChecker};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::path::PathBuf;

const BATCH: usize = 1024;

fn scenes() -> Vec<(String, Scene)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenes/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            let scene = Scene::from_path(&p).unwrap_or_else(|e| panic!("{e}"));
            (name, scene)
        })
        .collect()
}

/// A synthetic 2-D scene of `n` random boxes and circles (no query), to see how the
/// linear AABB broad phase scales with the obstacle count.
fn clutter(n: usize) -> Scene {
    use prm_scene::{Obstacle, PlannerSection, PointRobot, Robot, Shape};
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let obstacles = (0..n)
        .map(|i| {
            let c = [rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)];
            let s = rng.random_range(0.2..1.5);
            if i % 2 == 0 {
                Obstacle::new(Shape::Box {
                    min: vec![c[0], c[1]],
                    max: vec![c[0] + s, c[1] + s],
                })
            } else {
                Obstacle::new(Shape::Circle {
                    center: c,
                    radius: s / 2.0,
                })
            }
        })
        .collect();
    let robot = Robot::Point(PointRobot::new(2, 0.1).unwrap());
    Scene::new(
        robot,
        vec![[0.0, 100.0]; 2],
        obstacles,
        None,
        PlannerSection::default(),
        "clutter",
    )
    .unwrap()
}

fn random_configs(scene: &Scene, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let bounds = scene.bounds();
    (0..n)
        .map(|_| {
            bounds
                .iter()
                .map(|b| rng.random_range(b[0]..b[1]))
                .collect()
        })
        .collect()
}

/// Valid configurations, and for each a valid neighbour at a typical roadmap edge length
/// (10% of the bounds' diagonal for point robots, 0.5 rad for arms).
fn edges(scene: &Scene, n: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let checker = scene.checker();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let bounds = scene.bounds();
    let len = match scene.robot() {
        prm_scene::Robot::PlanarArm(_) => 0.5,
        _ => 0.1 * scene.space().extent(),
    };
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let a: Vec<f64> = bounds
            .iter()
            .map(|b| rng.random_range(b[0]..b[1]))
            .collect();
        if !checker.is_valid(&a) {
            continue;
        }
        let dir: Vec<f64> = a.iter().map(|_| rng.random_range(-1.0..1.0)).collect();
        let norm = dir.iter().map(|d| d * d).sum::<f64>().sqrt().max(1e-12);
        let b: Vec<f64> = a
            .iter()
            .zip(&dir)
            .zip(&bounds)
            .map(|((x, d), bd)| (x + len * d / norm).clamp(bd[0], bd[1]))
            .collect();
        if checker.is_valid(&b) {
            out.push((a, b));
        }
    }
    out
}

fn collision(c: &mut Criterion) {
    let mut all = scenes();
    all.push(("clutter-100".into(), clutter(100)));
    all.push(("clutter-1000".into(), clutter(1000)));
    for (name, scene) in all {
        let checker = scene.checker();
        let configs = random_configs(&scene, BATCH, 1);
        let mut group = c.benchmark_group(format!("collision/{name}"));
        group.throughput(Throughput::Elements(BATCH as u64));
        group.bench_function("configuration", |bch| {
            bch.iter(|| {
                let mut free = 0usize;
                for q in &configs {
                    free += checker.is_valid(black_box(q)) as usize;
                }
                free
            })
        });
        let pairs = edges(&scene, BATCH, 2);
        let is_arm = matches!(scene.robot(), prm_scene::Robot::PlanarArm(_));
        // arms: "motion" is the default (certified); "motion-sampled" samples at the resolution
        let variants: Vec<(&str, SceneChecker)> = if is_arm {
            vec![
                ("motion", scene.checker()),
                (
                    "motion-sampled",
                    scene.checker().with_edge_check(ArmEdgeCheck::Sampled),
                ),
            ]
        } else {
            vec![("motion", scene.checker())]
        };
        for (label, checker) in &variants {
            group.bench_function(*label, |bch| {
                bch.iter_batched(
                    || (),
                    |()| {
                        let mut ok = 0usize;
                        for (a, b) in &pairs {
                            ok += checker.check_motion(black_box(a), black_box(b)).is_valid()
                                as usize;
                        }
                        ok
                    },
                    BatchSize::SmallInput,
                )
            });
        }
        group.finish();
    }
}

criterion_group!(benches, collision);
criterion_main!(benches);
