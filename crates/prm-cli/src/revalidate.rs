//! Which roadmap motions a scene change can touch: the geometry behind
//! `Roadmap::revalidate` (prm-core knows no geometry, so the predicate lives here).
//!
//! A change is the obstacles of the old scene that are not in the new one (removed, or the
//! old place of a moved one) and those of the new scene that are not in the old one (added,
//! or the new place). A motion is affected when its swept bounding box overlaps the bounding
//! box of a changed obstacle:
//! - point robots move in straight lines, so the sweep is the segment's box inflated by the
//!   radius;
//! - for a planar arm, every point `P` of link `j` moves, along a straight joint-space
//!   motion, at a speed of at most `Σ_{l ≤ j} |Δq_l| · d_l` where `d_l` is the length of the
//!   chain from joint `l` to the end of link `j` (the velocity is `Σ_l Δq_l · rot90(P − J_l)`).
//!   So `P(t)` stays within `D_j / 2` of `P(0)` or `P(1)`, with `D_j` that sum, and the
//!   link's sweep lies in the box of its two joints at both ends inflated by `D_j / 2` plus
//!   the link radius.
//!
//! Both tests are conservative (they never rule out a motion that can touch a changed
//! obstacle), so revalidating only what they mark gives the same states as re-checking
//! everything; the tests in this module check exactly that.

use prm_scene::{Obstacle, Robot, Scene, Shape};

/// An axis-aligned box in up to 3 dimensions (unused axes are `[0, 0]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lowest corner.
    pub min: [f64; 3],
    /// Highest corner.
    pub max: [f64; 3],
}

/// Extra margin on every box, so touching boxes and rounding never hide a contact.
const MARGIN: f64 = 1e-6;

impl Aabb {
    fn empty() -> Self {
        Self {
            min: [f64::INFINITY; 3],
            max: [f64::NEG_INFINITY; 3],
        }
    }

    fn add(&mut self, p: &[f64]) {
        for k in 0..3 {
            let v = p.get(k).copied().unwrap_or(0.0);
            self.min[k] = self.min[k].min(v);
            self.max[k] = self.max[k].max(v);
        }
    }

    fn inflate(mut self, r: f64, dim: usize) -> Self {
        for k in 0..dim.min(3) {
            self.min[k] -= r;
            self.max[k] += r;
        }
        self
    }

    /// Whether the two boxes share a point.
    pub fn overlaps(&self, o: &Aabb) -> bool {
        (0..3).all(|k| self.min[k] <= o.max[k] && o.min[k] <= self.max[k])
    }

    /// The bounding box of an obstacle's shape.
    pub fn of_shape(shape: &Shape) -> Self {
        let mut b = Aabb::empty();
        match shape {
            Shape::Box { min, max } => {
                b.add(min);
                b.add(max);
            }
            Shape::Circle { center, radius } => {
                b.add(center);
                b = b.inflate(*radius, 2);
            }
            Shape::Sphere { center, radius } => {
                b.add(center);
                b = b.inflate(*radius, 3);
            }
            Shape::Polygon { points } => {
                for p in points {
                    b.add(p);
                }
            }
            // a shape this code does not know: it may be anywhere
            _ => {
                b.min = [f64::NEG_INFINITY; 3];
                b.max = [f64::INFINITY; 3];
            }
        }
        b.inflate(MARGIN, shape.dim())
    }
}

/// The difference between two scenes' obstacles, as boxes.
#[derive(Clone, Debug, Default)]
pub struct SceneChange {
    /// Boxes of obstacles only in the old scene (removed, or moved away).
    pub removed: Vec<Aabb>,
    /// Boxes of obstacles only in the new scene (added, or moved there).
    pub added: Vec<Aabb>,
    /// Names (or indices) of the changed obstacles, for messages.
    pub names: Vec<String>,
    /// The old and the new scene's bounds, when they differ: nodes outside either are
    /// re-checked (outside the new ones they are invalid; outside the old ones they were, and
    /// may be valid again); a straight motion between nodes inside a box stays inside.
    pub bounds: Option<[Vec<[f64; 2]>; 2]>,
}

impl SceneChange {
    /// The obstacles of `old` not in `new` and those of `new` not in `old` (compared by
    /// shape, as multisets; a renamed obstacle has not changed).
    pub fn between(old: &Scene, new: &Scene) -> Self {
        let mut unmatched: Vec<Option<&Obstacle>> = new.obstacles().iter().map(Some).collect();
        let mut change = SceneChange::default();
        let label = |o: &Obstacle, i: usize| {
            o.name
                .clone()
                .unwrap_or_else(|| format!("obstacle {}", i + 1))
        };
        for (i, o) in old.obstacles().iter().enumerate() {
            match unmatched
                .iter_mut()
                .find(|slot| slot.is_some_and(|n| n.shape == o.shape))
            {
                Some(slot) => *slot = None,
                None => {
                    change.removed.push(Aabb::of_shape(&o.shape));
                    change.names.push(label(o, i));
                }
            }
        }
        for (i, o) in unmatched.iter().enumerate() {
            if let Some(o) = o {
                change.added.push(Aabb::of_shape(&o.shape));
                let name = label(o, i);
                if !change.names.contains(&name) {
                    change.names.push(name);
                }
            }
        }
        if old.bounds() != new.bounds() {
            change.bounds = Some([old.bounds(), new.bounds()]);
        }
        change
    }

    /// Whether nothing changed.
    pub fn is_empty(&self) -> bool {
        self.removed.is_empty() && self.added.is_empty() && self.bounds.is_none()
    }

    /// Whether `q` lies outside the old or the new bounds, when they changed.
    fn out_of_bounds(&self, q: &[f64]) -> bool {
        let outside = |b: &[[f64; 2]]| {
            q.len() != b.len() || q.iter().zip(b).any(|(&v, l)| !(l[0] <= v && v <= l[1]))
        };
        self.bounds
            .as_ref()
            .is_some_and(|[old, new]| outside(old) || outside(new))
    }

    fn hits(&self, b: &Aabb) -> bool {
        self.removed
            .iter()
            .chain(&self.added)
            .any(|o| o.overlaps(b))
    }

    /// Whether the robot's straight joint-space motion from `a` to `b` may touch a changed
    /// obstacle (for a node `q`, ask `affected(robot, q, q)`).
    pub fn affected(&self, robot: &Robot, a: &[f64], b: &[f64]) -> bool {
        if self.is_empty() {
            return false;
        }
        // (a box is convex: only an end can leave it)
        if self.out_of_bounds(a) || self.out_of_bounds(b) {
            return true;
        }
        if self.removed.is_empty() && self.added.is_empty() {
            return false;
        }
        match robot {
            Robot::Point(p) => {
                let mut bx = Aabb::empty();
                bx.add(a);
                bx.add(b);
                self.hits(&bx.inflate(p.radius() + MARGIN, p.dim()))
            }
            Robot::PlanarArm(arm) => {
                let ja = arm.joint_positions(a);
                let jb = arm.joint_positions(b);
                let links = arm.links();
                let n = links
                    .len()
                    .min(ja.len().saturating_sub(1))
                    .min(jb.len().saturating_sub(1));
                // sweep[l] accumulates |Δq_l| times the chain length from joint l to the end of
                // the current link
                let dq: Vec<f64> = a.iter().zip(b).map(|(x, y)| (y - x).abs()).collect();
                let mut chain = vec![0.0f64; n];
                for j in 0..n {
                    let mut d = 0.0;
                    for (l, c) in chain.iter_mut().enumerate().take(j + 1) {
                        *c += links[j];
                        d += dq.get(l).copied().unwrap_or(0.0) * *c;
                    }
                    let mut bx = Aabb::empty();
                    for p in [ja[j], ja[j + 1], jb[j], jb[j + 1]] {
                        bx.add(&p);
                    }
                    if self.hits(&bx.inflate(0.5 * d + arm.link_radius() + MARGIN, 2)) {
                        return true;
                    }
                }
                false
            }
            // a robot kind this code does not know: re-check everything
            _ => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use prm_core::{QueryOptions, Roadmap, RoadmapOptions, Termination, no_progress};

    fn scene(name: &str) -> Scene {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        Scene::from_path(&root.join(name)).unwrap()
    }

    /// Revalidating what the boxes mark equals re-checking everything from scratch.
    fn same_as_from_scratch(old: &Scene, new: &Scene, samples: usize) {
        let checkers = old.checkers();
        let ctx = checkers.context();
        let opts = RoadmapOptions::default().with_samples(samples).with_seed(5);
        let built = Roadmap::build(&ctx, &opts, &Termination::none(), &mut no_progress).unwrap();
        let change = SceneChange::between(old, new);
        assert!(!change.is_empty());
        let new_checkers = new.checkers();
        let new_ctx = new_checkers.context();
        let robot = new.robot().clone();
        let mut fast = built.clone();
        let report = fast
            .revalidate(&new_ctx, &|a, b| change.affected(&robot, a, b))
            .unwrap();
        let mut slow = built.clone();
        slow.revalidate_all(&new_ctx).unwrap();
        assert_eq!(fast.node_states(), slow.node_states());
        assert_eq!(fast.edge_states(), slow.edge_states());
        assert_eq!(fast.component_count(), slow.component_count());
        assert!(report.edges_checked < built.edge_count(), "{report:?}");
        // the revalidated roadmap answers like the from-scratch one
        if let Some(q) = new.query() {
            let qo = QueryOptions::default();
            assert_eq!(
                fast.query(&new_ctx, &q.start, &q.goal, &qo).ok(),
                slow.query(&new_ctx, &q.start, &q.goal, &qo).ok()
            );
        }
        // and back again: the removed obstacles free their edges
        let back_checkers = old.checkers();
        let back_ctx = back_checkers.context();
        let undo = SceneChange::between(new, old);
        fast.revalidate(&back_ctx, &|a, b| undo.affected(&robot, a, b))
            .unwrap();
        assert_eq!(fast.edge_states(), built.edge_states());
        assert_eq!(fast.component_count(), built.component_count());
    }

    #[test]
    fn arm_revalidation_equals_from_scratch() {
        same_as_from_scratch(&scene("arm7.toml"), &scene("arm7-moved.toml"), 250);
    }

    #[test]
    fn point_revalidation_equals_from_scratch() {
        let old = scene("narrow-passage.toml");
        // move the lower wall up by 1, remove the west rock, add a box in the east
        let text = old
            .to_toml_string()
            .unwrap()
            .replace("max = [5.1, 4.85]", "max = [5.1, 3.85]");
        let mut new = Scene::from_toml_str(&text, "moved").unwrap();
        let obstacles: Vec<Obstacle> = new
            .obstacles()
            .iter()
            .filter(|o| o.name.as_deref() != Some("rock-west"))
            .cloned()
            .chain([Obstacle::new(Shape::Box {
                min: vec![7.0, 2.0],
                max: vec![8.0, 3.0],
            })])
            .collect();
        new = Scene::new(
            new.robot().clone(),
            new.bounds(),
            obstacles,
            None,
            new.planner().clone(),
            "moved",
        )
        .unwrap();
        same_as_from_scratch(&old, &new, 400);
    }

    /// Narrower bounds: the nodes outside them become invalid (with their edges), as a check
    /// of everything from scratch finds, and a query never passes outside them.
    #[test]
    fn shrunk_bounds_invalidate_the_nodes_outside() {
        for (file, joint, limit) in [
            ("arm2.toml", 0, [0.0, 3.0]),
            ("narrow-passage.toml", 0, [0.0, 9.5]),
        ] {
            let old = scene(file);
            let mut bounds = old.bounds();
            bounds[joint] = limit;
            let new = Scene::new(
                old.robot().clone(),
                bounds,
                old.obstacles().to_vec(),
                None,
                old.planner().clone(),
                "shrunk",
            )
            .unwrap();
            assert_ne!(old.bounds(), new.bounds(), "{file}");
            let change = SceneChange::between(&old, &new);
            assert!(change.bounds.is_some() && change.names.is_empty());
            same_as_from_scratch(&old, &new, 400);
            // every valid node lies inside the new bounds
            let checkers = old.checkers();
            let ctx = checkers.context();
            let opts = RoadmapOptions::default().with_samples(400).with_seed(5);
            let mut r =
                Roadmap::build(&ctx, &opts, &Termination::none(), &mut no_progress).unwrap();
            let new_checkers = new.checkers();
            let robot = new.robot().clone();
            r.revalidate(&new_checkers.context(), &|a, b| {
                change.affected(&robot, a, b)
            })
            .unwrap();
            let limits = new.bounds();
            let mut outside = 0;
            for ((_, q), state) in r.nodes().zip(r.node_states()) {
                let inside = q.iter().zip(&limits).all(|(&v, l)| l[0] <= v && v <= l[1]);
                assert!(
                    inside || *state == prm_core::NodeState::Invalid,
                    "{file}: {q:?}"
                );
                outside += usize::from(!inside);
            }
            assert!(outside > 0, "{file}: the test shrinks nothing");
        }
    }

    #[test]
    fn boxes() {
        let c = Aabb::of_shape(&Shape::Circle {
            center: [1.0, 2.0],
            radius: 0.5,
        });
        assert!(c.overlaps(&Aabb {
            min: [1.4, 2.4, 0.0],
            max: [3.0, 3.0, 0.0]
        }));
        assert!(!c.overlaps(&Aabb {
            min: [1.6, 2.4, 0.0],
            max: [3.0, 3.0, 0.0]
        }));
    }
}
