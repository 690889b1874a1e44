//! Obstacles as they appear in a scene file, and the [`Collision`] that names one.

use std::fmt;

/// The geometry of one obstacle, in workspace coordinates.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Shape {
    /// An axis-aligned box (2-D rectangle or 3-D cuboid) from `min` to `max` (2 or 3
    /// coordinates each, `min < max` componentwise).
    Box {
        /// Lowest corner.
        min: Vec<f64>,
        /// Highest corner.
        max: Vec<f64>,
    },
    /// A 2-D disc.
    Circle {
        /// Centre.
        center: [f64; 2],
        /// Radius (`> 0`).
        radius: f64,
    },
    /// A 3-D ball.
    Sphere {
        /// Centre.
        center: [f64; 3],
        /// Radius (`> 0`).
        radius: f64,
    },
    /// A convex 2-D polygon, vertices in order (either orientation), as given in the file.
    Polygon {
        /// Vertices (at least 3, strictly convex, no repeated points).
        points: Vec<[f64; 2]>,
    },
}

impl Shape {
    /// The shape's name in scene files (`box`, `circle`, `sphere`, `polygon`).
    pub fn kind_name(&self) -> &'static str {
        match self {
            Shape::Box { .. } => "box",
            Shape::Circle { .. } => "circle",
            Shape::Sphere { .. } => "sphere",
            Shape::Polygon { .. } => "polygon",
        }
    }

    /// The workspace dimension the shape lives in (2 or 3; a box has as many as its corners).
    pub fn dim(&self) -> usize {
        match self {
            Shape::Box { min, .. } => min.len(),
            Shape::Circle { .. } | Shape::Polygon { .. } => 2,
            Shape::Sphere { .. } => 3,
        }
    }
}

/// An obstacle: a shape and an optional name used in messages.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Name given in the scene file, if any.
    pub name: Option<String>,
    /// The geometry.
    pub shape: Shape,
}

impl Obstacle {
    /// An unnamed obstacle.
    pub fn new(shape: Shape) -> Self {
        Self { name: None, shape }
    }

    /// The same obstacle with a name.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }
}

/// What a configuration collides with, as reported by
/// [`SceneChecker::first_collision`](crate::SceneChecker::first_collision).
///
/// Displays as `obstacle 3 'wall' (box)`, `obstacle 1 (circle)`,
/// `links 1 and 4 of the arm (self-collision)` or, for a slice that is no configuration of
/// the robot, `no configuration of the robot: 5 coordinates, but the robot has 3 degrees of
/// freedom`: obstacles, links and coordinates numbered from 1 in file order (the fields hold
/// 0-based indices, as in `obstacles[0]`).
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Collision {
    /// The robot meets an obstacle.
    Obstacle {
        /// Index of the obstacle in the scene (0-based, file order).
        index: usize,
        /// Its name, if the file gave one.
        name: Option<String>,
        /// Its shape kind (`box`, `circle`, `sphere`, `polygon`).
        shape: &'static str,
    },
    /// Two non-adjacent links of an arm meet.
    SelfCollision {
        /// The lower link index (0-based).
        link_a: usize,
        /// The higher link index (0-based).
        link_b: usize,
    },
    /// The slice checked is no configuration of the robot: it has another number of
    /// coordinates than the robot has degrees of freedom, or a coordinate that is NaN or
    /// infinite. Such a slice counts as colliding (it is never valid), but with nothing in
    /// the scene; check configurations against the space (or
    /// [`Scene::check_query`](crate::Scene::check_query)) first.
    NotAConfiguration {
        /// The robot's degrees of freedom.
        dof: usize,
        /// The number of coordinates given.
        found: usize,
        /// The first coordinate that is NaN or infinite (0-based), when the number of
        /// coordinates is right.
        non_finite: Option<usize>,
    },
}

impl fmt::Display for Collision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // (numbered from 1 in u128, so that no index overflows)
        let nth = |i: usize| i as u128 + 1;
        match self {
            Collision::Obstacle {
                index,
                name: Some(name),
                shape,
            } => write!(f, "obstacle {} '{name}' ({shape})", nth(*index)),
            Collision::Obstacle {
                index,
                name: None,
                shape,
            } => write!(f, "obstacle {} ({shape})", nth(*index)),
            Collision::SelfCollision { link_a, link_b } => {
                write!(
                    f,
                    "links {} and {} of the arm (self-collision)",
                    nth(*link_a),
                    nth(*link_b)
                )
            }
            Collision::NotAConfiguration {
                dof,
                found,
                non_finite,
            } => {
                if found != dof {
                    write!(
                        f,
                        "no configuration of the robot: {}, but the robot has {}",
                        crate::error::count(*found, "coordinate", "coordinates"),
                        crate::error::count(*dof, "degree of freedom", "degrees of freedom")
                    )
                } else if let Some(c) = non_finite {
                    write!(
                        f,
                        "no configuration of the robot: coordinate {} is not a finite number",
                        nth(*c)
                    )
                } else {
                    write!(f, "no configuration of the robot")
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_collision_displays_without_overflow() {
        let far = Collision::Obstacle {
            index: usize::MAX,
            name: None,
            shape: "box",
        };
        assert_eq!(
            far.to_string(),
            format!("obstacle {} (box)", usize::MAX as u128 + 1)
        );
        let links = Collision::SelfCollision {
            link_a: usize::MAX - 1,
            link_b: usize::MAX,
        };
        assert!(links.to_string().ends_with("of the arm (self-collision)"));
        let short = Collision::NotAConfiguration {
            dof: 3,
            found: 1,
            non_finite: None,
        };
        assert_eq!(
            short.to_string(),
            "no configuration of the robot: 1 coordinate, but the robot has 3 degrees of freedom"
        );
        let nan = Collision::NotAConfiguration {
            dof: 1,
            found: 1,
            non_finite: Some(0),
        };
        assert_eq!(
            nan.to_string(),
            "no configuration of the robot: coordinate 1 is not a finite number"
        );
    }
}
