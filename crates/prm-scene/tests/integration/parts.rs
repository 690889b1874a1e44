//! Checkers built from parts ([`SceneChecker::new`], [`DenseMotionChecker::from_parts`])
//! and scenes built from parts ([`Scene::new`]) refuse what a scene file may not hold,
//! with the same validation and errors.

use prm_scene::dense::DenseMotionChecker;
use prm_scene::prm_core::{LocalPlanner, ValidityChecker};
use prm_scene::{
    CheckerError, LoadSceneError, Obstacle, PlanarArm, PlannerSection, PointRobot, Robot, Scene,
    SceneChecker, SelfCollision, Shape,
};

fn bx(min: &[f64], max: &[f64]) -> Obstacle {
    Obstacle::new(Shape::Box {
        min: min.to_vec(),
        max: max.to_vec(),
    })
}

/// Obstacles no 2-D scene holds, each with a part of the message its refusal gives.
fn bad_planar_obstacles() -> Vec<(Obstacle, &'static str)> {
    let nan = f64::NAN;
    let circle = |center: [f64; 2], radius: f64| Obstacle::new(Shape::Circle { center, radius });
    let polygon = |points: Vec<[f64; 2]>| Obstacle::new(Shape::Polygon { points });
    vec![
        (bx(&[nan, 0.0], &[1.0, 1.0]), "obstacles[0].min[0] is NaN"),
        (
            bx(&[2.0, 2.0], &[1.0, 1.0]),
            "obstacles[0].min[0] is 2, but it must be below",
        ),
        (
            bx(&[0.0, 0.0], &[1.0, 1.0, 1.0]),
            "obstacles[0].max has 3 values",
        ),
        (bx(&[0.0], &[1.0]), "obstacles[0].min has 1 value"),
        (bx(&[], &[]), "obstacles[0].min has 0 values"),
        (bx(&[0.0, 0.0], &[1e13, 1.0]), "obstacles[0].max[0] is 1e13"),
        (circle([1.0, 1.0], -1.0), "obstacles[0].radius is -1"),
        (circle([nan, 1.0], 1.0), "obstacles[0].center[0] is NaN"),
        (
            circle([1.0, 1.0], f64::INFINITY),
            "obstacles[0].radius is inf",
        ),
        (polygon(vec![]), "has 0 points"),
        (polygon(vec![[0.0, 0.0], [1.0, 1.0]]), "has 2 points"),
        (
            polygon(vec![[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]),
            "is degenerate",
        ),
        (
            polygon(vec![[0.0, 0.0], [4.0, 0.0], [1.0, 1.0], [0.0, 4.0]]),
            "is not convex",
        ),
        (
            polygon(vec![[0.0, 0.0], [nan, 1.0], [2.0, 0.0]]),
            "obstacles[0].points[1][0] is NaN",
        ),
        (
            Obstacle::new(Shape::Sphere {
                center: [1.0, 1.0, 1.0],
                radius: 1.0,
            }),
            "is a sphere, which is 3-d, but the scene is 2-d",
        ),
        (
            bx(&[0.0, 0.0], &[1.0, 1.0]).with_name("a\nb"),
            "control character",
        ),
    ]
}

fn robots() -> [Robot; 2] {
    [
        Robot::Point(PointRobot::new(2, 0.1).unwrap()),
        Robot::PlanarArm(
            PlanarArm::new([5.0, 5.0], vec![1.0; 3], 0.1, SelfCollision::Check).unwrap(),
        ),
    ]
}

#[test]
fn checkers_refuse_the_obstacles_a_scene_refuses_with_its_error() {
    for robot in robots() {
        let bounds = vec![[-10.0, 10.0]; robot.dof()];
        for (obstacle, says) in bad_planar_obstacles() {
            let scene = Scene::new(
                robot.clone(),
                bounds.clone(),
                vec![obstacle.clone()],
                None,
                PlannerSection::default(),
                "mine",
            )
            .unwrap_err();
            let scene_message = scene.to_string();
            assert!(
                scene_message.contains(says),
                "{scene_message:?} lacks {says:?}"
            );
            let detail = scene_message.strip_prefix("mine: ").unwrap();
            let obstacles = [obstacle.clone()];
            match SceneChecker::new(robot.clone(), &obstacles, 0.01) {
                Err(e @ CheckerError::Obstacle(_)) => {
                    assert_eq!(e.to_string(), format!("SceneChecker::new: {detail}"))
                }
                other => panic!("{says}: {other:?}"),
            }
            match DenseMotionChecker::from_parts(robot.clone(), &obstacles, 1e-3) {
                Err(e @ CheckerError::Obstacle(_)) => assert_eq!(
                    e.to_string(),
                    format!("DenseMotionChecker::from_parts: {detail}")
                ),
                other => panic!("{says}: {other:?}"),
            }
        }
    }
    // and in 3-d, a circle and a polygon, and a box with two coordinates
    let ball = Robot::Point(PointRobot::new(3, 0.1).unwrap());
    for (obstacle, says) in [
        (
            Obstacle::new(Shape::Circle {
                center: [1.0, 1.0],
                radius: 1.0,
            }),
            "is a circle, which is 2-d, but the scene is 3-d",
        ),
        (
            bx(&[0.0, 0.0], &[1.0, 1.0]),
            "obstacles[0].min has 2 values",
        ),
    ] {
        let e = SceneChecker::new(ball.clone(), &[obstacle], 0.01).unwrap_err();
        assert!(e.to_string().contains(says), "{e}");
    }
}

#[test]
fn checkers_accept_what_a_scene_accepts() {
    let obstacles = vec![
        bx(&[7.0, 4.0], &[8.0, 6.0]).with_name("wall"),
        Obstacle::new(Shape::Circle {
            center: [2.0, 2.0],
            radius: 0.25,
        }),
        Obstacle::new(Shape::Polygon {
            points: vec![[0.0, 8.0], [1.0, 8.0], [0.5, 9.0]],
        }),
    ];
    for robot in robots() {
        let checker = SceneChecker::new(robot.clone(), &obstacles, 0.01).unwrap();
        let dense = DenseMotionChecker::from_parts(robot.clone(), &obstacles, 1e-3).unwrap();
        assert_eq!(checker.obstacles(), &obstacles[..]);
        let q = vec![0.0; robot.dof()];
        assert_eq!(checker.is_valid(&q), dense.is_valid(&q));
    }
}

/// The inverted box the review found answered inconsistently (a motion through it invalid,
/// yet neither end nor `first_collision` hitting it) is refused outright.
#[test]
fn an_inverted_box_is_refused_not_answered_inconsistently() {
    let robot = Robot::Point(PointRobot::new(2, 0.0).unwrap());
    let e = SceneChecker::new(robot, &[bx(&[2.0, 2.0], &[1.0, 1.0])], 0.01).unwrap_err();
    let CheckerError::Obstacle(LoadSceneError::InvertedBox {
        coordinate,
        min,
        max,
        ..
    }) = e
    else {
        panic!("{e:?}");
    };
    assert_eq!((coordinate, min, max), (0, 2.0, 1.0));
}

#[test]
fn a_dense_checker_refuses_a_step_that_is_not_positive_and_finite() {
    let arm = Robot::PlanarArm(
        PlanarArm::new([0.0, 0.0], vec![3.0], 0.05, SelfCollision::Ignore).unwrap(),
    );
    let obstacles = [bx(&[1.0, -0.2], &[2.0, 0.2])];
    for step in [0.0, -0.0, -1.0, f64::NAN, f64::INFINITY] {
        match DenseMotionChecker::from_parts(arm.clone(), &obstacles, step) {
            Err(CheckerError::NotPositive {
                what: "step",
                value,
            }) => {
                assert!(value.total_cmp(&step).is_eq())
            }
            other => panic!("step {step}: {other:?}"),
        }
    }
    let e = DenseMotionChecker::from_parts(arm.clone(), &obstacles, -1.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "step is -1, but it must be a positive finite number"
    );
    let dense = DenseMotionChecker::from_parts(arm, &obstacles, 1e-3).unwrap();
    let (a, b) = (
        [std::f64::consts::FRAC_PI_2],
        [-std::f64::consts::FRAC_PI_2],
    );
    assert!(dense.is_valid(&a) && dense.is_valid(&b));
    assert!(!dense.check_motion(&a, &b).is_valid());
}

#[test]
fn a_point_robot_keeps_its_dimension_in_a_scene_from_parts() {
    let planar = Robot::Point(PointRobot::new(2, 0.1).unwrap());
    let e = Scene::new(
        planar.clone(),
        vec![[0.0, 1.0]; 3],
        vec![],
        None,
        PlannerSection::default(),
        "mine",
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            LoadSceneError::PointDimension {
                bounds: 3,
                dim: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "mine: robot.bounds has 3 entries, but the point robot is 2-d (one bound per coordinate)"
    );
    assert_eq!(e.origin(), "mine");
    let spatial = Robot::Point(PointRobot::new(3, 0.1).unwrap());
    let e = Scene::new(
        spatial.clone(),
        vec![[0.0, 1.0]; 2],
        vec![],
        None,
        PlannerSection::default(),
        "mine",
    )
    .unwrap_err();
    assert!(matches!(
        e,
        LoadSceneError::PointDimension {
            bounds: 2,
            dim: 3,
            ..
        }
    ));
    for robot in [planar, spatial] {
        let dim = robot.dof();
        let scene = Scene::new(
            robot.clone(),
            vec![[0.0, 1.0]; dim],
            vec![],
            None,
            PlannerSection::default(),
            "mine",
        )
        .unwrap();
        assert_eq!(scene.robot(), &robot);
    }
}
