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
//! The changed obstacles' boxes are indexed ([`ChangedBoxes`]: a uniform grid for small boxes
//! and small motions, a bounding-volume tree for the rest), so a motion is tested against the
//! few boxes near it, not against every changed obstacle: with thousands of changed obstacles
//! the predicate would otherwise cost more than the checks it saves.
//!
//! Both tests are conservative (they never rule out a motion that can touch a changed
//! obstacle), so revalidating only what they mark gives the same states as re-checking
//! everything; the tests in this module check exactly that.

use std::collections::{HashMap, HashSet};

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

/// A static bounding-volume tree over boxes, answering "does any box overlap this one?" in
/// about `O(log n)` for small query boxes (instead of a scan of all `n`).
#[derive(Clone, Debug, Default)]
pub struct BoxTree {
    /// The boxes, reordered so that every node's boxes are contiguous.
    boxes: Vec<Aabb>,
    /// Node 0 is the root; a node covers `boxes[start..end]`; an inner node's children are
    /// `left` and `left + 1`.
    nodes: Vec<TreeNode>,
}

#[derive(Clone, Copy, Debug)]
struct TreeNode {
    bounds: Aabb,
    start: u32,
    end: u32,
    /// First child, or `u32::MAX` for a leaf.
    left: u32,
}

/// Boxes per leaf, at most.
const LEAF: usize = 4;

impl BoxTree {
    /// The tree over `boxes` (split at the median of the longest axis).
    pub fn new(mut boxes: Vec<Aabb>) -> Self {
        let n = boxes.len().min(u32::MAX as usize);
        boxes.truncate(n);
        let mut tree = Self {
            boxes,
            nodes: Vec::with_capacity(2 * n / LEAF + 1),
        };
        if n > 0 {
            tree.nodes.push(tree.leaf(0, n));
            tree.split(0);
        }
        tree
    }

    fn leaf(&self, start: usize, end: usize) -> TreeNode {
        let mut bounds = Aabb::empty();
        for b in &self.boxes[start..end] {
            for k in 0..3 {
                bounds.min[k] = bounds.min[k].min(b.min[k]);
                bounds.max[k] = bounds.max[k].max(b.max[k]);
            }
        }
        TreeNode {
            bounds,
            start: start as u32,
            end: end as u32,
            left: u32::MAX,
        }
    }

    /// Splits node `i` and its descendants (iteratively: the depth is about `log2 n`, but a
    /// stack avoids relying on that).
    fn split(&mut self, root: usize) {
        let mut todo = vec![root];
        while let Some(i) = todo.pop() {
            let TreeNode { start, end, .. } = self.nodes[i];
            let (start, end) = (start as usize, end as usize);
            if end - start <= LEAF {
                continue;
            }
            // the longest axis of the centres' extent (infinite boxes have NaN or infinite
            // centres; `total_cmp` orders them anyway)
            let centre = |b: &Aabb, k: usize| 0.5 * (b.min[k] + b.max[k]);
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for b in &self.boxes[start..end] {
                for k in 0..3 {
                    let c = centre(b, k);
                    if c.is_finite() {
                        lo[k] = lo[k].min(c);
                        hi[k] = hi[k].max(c);
                    }
                }
            }
            let axis = (0..3)
                .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
                .unwrap_or(0);
            let mid = start + (end - start) / 2;
            self.boxes[start..end].select_nth_unstable_by(mid - start, |a, b| {
                centre(a, axis).total_cmp(&centre(b, axis))
            });
            let left = self.nodes.len();
            let (l, r) = (self.leaf(start, mid), self.leaf(mid, end));
            self.nodes.push(l);
            self.nodes.push(r);
            self.nodes[i].left = left as u32;
            todo.push(left);
            todo.push(left + 1);
        }
    }

    /// How many boxes are stored.
    pub fn box_count(&self) -> usize {
        self.boxes.len()
    }

    /// Whether some box overlaps `q` (shares a point with it, as [`Aabb::overlaps`]).
    pub fn any_overlaps(&self, q: &Aabb) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let mut stack = [0u32; 64];
        let mut spilled = Vec::new();
        let mut len = 1;
        loop {
            let i = if len > 0 {
                len -= 1;
                stack[len]
            } else if let Some(i) = spilled.pop() {
                i
            } else {
                return false;
            };
            let node = &self.nodes[i as usize];
            if !node.bounds.overlaps(q) {
                continue;
            }
            if node.left == u32::MAX {
                if self.boxes[node.start as usize..node.end as usize]
                    .iter()
                    .any(|b| b.overlaps(q))
                {
                    return true;
                }
                continue;
            }
            for child in [node.left, node.left + 1] {
                if len < stack.len() {
                    stack[len] = child;
                    len += 1;
                } else {
                    spilled.push(child);
                }
            }
        }
    }
}

/// The changed obstacles' boxes, indexed for [`SceneChange::affected`]: a uniform grid for
/// the small boxes and small query boxes (a few cells to look at, the common case of short
/// roadmap edges among many small obstacles), and a [`BoxTree`] of all of them for the rest.
#[derive(Clone, Debug, Default)]
pub struct ChangedBoxes {
    tree: BoxTree,
    grid: Option<BoxGrid>,
}

impl ChangedBoxes {
    /// The index of `boxes`.
    pub fn new(boxes: Vec<Aabb>) -> Self {
        let grid = BoxGrid::new(&boxes);
        Self {
            tree: BoxTree::new(boxes),
            grid,
        }
    }

    /// How many boxes are stored.
    pub fn box_count(&self) -> usize {
        self.tree.box_count()
    }

    /// Whether some box overlaps `q` (as [`Aabb::overlaps`]).
    pub fn any_overlaps(&self, q: &Aabb) -> bool {
        match self.grid.as_ref().and_then(|g| g.any_overlaps(q)) {
            Some(hit) => hit,
            None => self.tree.any_overlaps(q),
        }
    }
}

/// Boxes from which the grid is made (below, the tree alone is as fast).
const GRID_FROM: usize = 64;
/// A box over more cells than this goes into the grid's tree of big boxes instead.
const MAX_BOX_CELLS: usize = 16;
/// A query box over more cells than this asks the tree instead.
const MAX_QUERY_CELLS: usize = 64;

/// A uniform grid of about four cells per box over the boxes' extent (the axes along which
/// they extend; the others have one cell). Each cell lists (a copy of) every box that
/// overlaps it, in a compressed sparse row layout. Cell indices are clamped to the grid, so a
/// box or a query outside the extent maps to the border cells: since the map from a
/// coordinate to its cell is monotone, a box that overlaps a query shares a cell with it.
#[derive(Clone, Debug)]
struct BoxGrid {
    origin: [f64; 3],
    inv_cell: [f64; 3],
    dims: [usize; 3],
    /// `starts[c]..starts[c + 1]` indexes `items` for cell `c` (`x` fastest).
    starts: Vec<u32>,
    items: Vec<Aabb>,
    /// Boxes over more than [`MAX_BOX_CELLS`] cells, or unbounded.
    big: BoxTree,
}

impl BoxGrid {
    fn new(boxes: &[Aabb]) -> Option<Self> {
        if boxes.len() < GRID_FROM || boxes.len() > (u32::MAX as usize) / MAX_BOX_CELLS {
            return None;
        }
        let finite = |b: &Aabb| b.min.iter().chain(&b.max).all(|v| v.is_finite());
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for b in boxes.iter().filter(|b| finite(b)) {
            for k in 0..3 {
                lo[k] = lo[k].min(b.min[k]);
                hi[k] = hi[k].max(b.max[k]);
            }
        }
        let axes: Vec<usize> = (0..3).filter(|&k| hi[k] > lo[k]).collect();
        if axes.is_empty() {
            return None;
        }
        let per_axis = ((4 * boxes.len()) as f64)
            .powf(1.0 / axes.len() as f64)
            .ceil()
            .clamp(1.0, 1024.0) as usize;
        let mut grid = Self {
            origin: [0.0; 3],
            inv_cell: [0.0; 3],
            dims: [1; 3],
            starts: Vec::new(),
            items: Vec::new(),
            big: BoxTree::default(),
        };
        for &k in &axes {
            grid.origin[k] = lo[k];
            grid.dims[k] = per_axis;
            grid.inv_cell[k] = per_axis as f64 / (hi[k] - lo[k]);
        }
        let total: usize = grid.dims.iter().product();
        let mut counts = vec![0u32; total + 1];
        let mut big = Vec::new();
        let mut small = Vec::new();
        for b in boxes {
            let (a, z) = grid.range(b);
            if !finite(b) || Self::cells(a, z) > MAX_BOX_CELLS {
                big.push(*b);
            } else {
                Self::cells_in(grid.dims, a, z, |c| counts[c] += 1);
                small.push(*b);
            }
        }
        let mut acc = 0u32;
        for c in counts.iter_mut() {
            let n = *c;
            *c = acc;
            acc += n;
        }
        grid.items = vec![
            Aabb {
                min: [0.0; 3],
                max: [0.0; 3]
            };
            acc as usize
        ];
        let mut next = counts.clone();
        for b in &small {
            let (a, z) = grid.range(b);
            let items = &mut grid.items;
            Self::cells_in(grid.dims, a, z, |c| {
                items[next[c] as usize] = *b;
                next[c] += 1;
            });
        }
        grid.starts = counts;
        grid.big = BoxTree::new(big);
        Some(grid)
    }

    /// The cell of coordinate `v` along axis `k`, clamped to the grid (`NaN` to cell 0).
    fn cell(&self, k: usize, v: f64) -> usize {
        let c = (v - self.origin[k]) * self.inv_cell[k];
        let last = self.dims[k] - 1;
        if c >= last as f64 {
            last
        } else if c > 0.0 {
            // (truncation is the floor of a positive number)
            c as usize
        } else {
            0
        }
    }

    /// The lowest and the highest cell (per axis) that `b` overlaps.
    fn range(&self, b: &Aabb) -> ([usize; 3], [usize; 3]) {
        let a = [0, 1, 2].map(|k| self.cell(k, b.min[k]));
        let z = [0, 1, 2].map(|k| self.cell(k, b.max[k]).max(a[k]));
        (a, z)
    }

    fn cells(a: [usize; 3], z: [usize; 3]) -> usize {
        (0..3).map(|k| z[k] - a[k] + 1).product()
    }

    fn cells_in(dims: [usize; 3], a: [usize; 3], z: [usize; 3], mut f: impl FnMut(usize)) {
        for w in a[2]..=z[2] {
            for y in a[1]..=z[1] {
                let row = dims[0] * (y + dims[1] * w);
                for x in a[0]..=z[0] {
                    f(row + x);
                }
            }
        }
    }

    /// Whether some box overlaps `q`; `None` when `q` spans too many cells.
    fn any_overlaps(&self, q: &Aabb) -> Option<bool> {
        let (a, z) = self.range(q);
        if Self::cells(a, z) > MAX_QUERY_CELLS {
            return None;
        }
        if self.big.any_overlaps(q) {
            return Some(true);
        }
        for w in a[2]..=z[2] {
            for y in a[1]..=z[1] {
                let row = self.dims[0] * (y + self.dims[1] * w);
                for c in row + a[0]..=row + z[0] {
                    let cell = &self.items[self.starts[c] as usize..self.starts[c + 1] as usize];
                    if cell.iter().any(|b| b.overlaps(q)) {
                        return Some(true);
                    }
                }
            }
        }
        Some(false)
    }
}

/// A key equal for equal shapes: their bounding boxes' bits (`-0` counted as `+0`).
fn shape_key(shape: &Shape) -> [u64; 6] {
    let b = Aabb::of_shape(shape);
    let bits = |v: f64| (v + 0.0).to_bits();
    [
        bits(b.min[0]),
        bits(b.min[1]),
        bits(b.min[2]),
        bits(b.max[0]),
        bits(b.max[1]),
        bits(b.max[2]),
    ]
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
    /// `removed` and `added`, indexed for [`affected`](Self::affected).
    index: ChangedBoxes,
}

impl SceneChange {
    /// The obstacles of `old` not in `new` and those of `new` not in `old` (compared by
    /// shape, as multisets; a renamed obstacle has not changed).
    pub fn between(old: &Scene, new: &Scene) -> Self {
        // the new obstacles not matched yet, by shape key, in index order (a linear scan for
        // each old obstacle would make this quadratic in the obstacles)
        let mut unmatched: HashMap<[u64; 6], Vec<usize>> = HashMap::new();
        for (i, o) in new.obstacles().iter().enumerate().rev() {
            unmatched.entry(shape_key(&o.shape)).or_default().push(i);
        }
        let mut matched = vec![false; new.obstacles().len()];
        let mut change = SceneChange::default();
        let mut named = HashSet::new();
        let label = |o: &Obstacle, i: usize| {
            o.name
                .clone()
                .unwrap_or_else(|| format!("obstacle {}", i + 1))
        };
        for (i, o) in old.obstacles().iter().enumerate() {
            // the first unmatched new obstacle of the same shape (each list is in reverse
            // index order, so its last equal entry)
            let slot = unmatched.get_mut(&shape_key(&o.shape)).and_then(|list| {
                let at = list
                    .iter()
                    .rposition(|&j| new.obstacles()[j].shape == o.shape)?;
                Some(list.remove(at))
            });
            match slot {
                Some(j) => matched[j] = true,
                None => {
                    change.removed.push(Aabb::of_shape(&o.shape));
                    let name = label(o, i);
                    named.insert(name.clone());
                    change.names.push(name);
                }
            }
        }
        for (i, o) in new.obstacles().iter().enumerate() {
            if !matched[i] {
                change.added.push(Aabb::of_shape(&o.shape));
                let name = label(o, i);
                if named.insert(name.clone()) {
                    change.names.push(name);
                }
            }
        }
        if old.bounds() != new.bounds() {
            change.bounds = Some([old.bounds(), new.bounds()]);
        }
        change.index = ChangedBoxes::new(
            change
                .removed
                .iter()
                .chain(&change.added)
                .copied()
                .collect(),
        );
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
        if self.index.box_count() == self.removed.len() + self.added.len() {
            self.index.any_overlaps(b)
        } else {
            // boxes pushed by hand, not by `between`: no index for them
            self.removed
                .iter()
                .chain(&self.added)
                .any(|o| o.overlaps(b))
        }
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

    /// A small deterministic generator (xorshift64*), uniform in `[0, 1)`.
    fn uniform(state: &mut u64) -> f64 {
        *state ^= *state >> 12;
        *state ^= *state << 25;
        *state ^= *state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// `scene` with `n` small discs added (radius 0.005 to 0.02 times `scale`) at uniform
    /// places in `[lo, hi]`², a few of them named, and every fifth one a square instead.
    fn with_clutter(scene: &Scene, n: usize, lo: [f64; 2], hi: [f64; 2], scale: f64) -> Scene {
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        let mut obstacles = scene.obstacles().to_vec();
        for i in 0..n {
            let x = lo[0] + (hi[0] - lo[0]) * uniform(&mut rng);
            let y = lo[1] + (hi[1] - lo[1]) * uniform(&mut rng);
            let r = scale * (0.005 + 0.015 * uniform(&mut rng));
            let shape = if i % 5 == 4 {
                Shape::Box {
                    min: vec![x - r, y - r],
                    max: vec![x + r, y + r],
                }
            } else {
                Shape::Circle {
                    center: [x, y],
                    radius: r,
                }
            };
            let o = Obstacle::new(shape);
            obstacles.push(if i % 97 == 0 {
                o.with_name(format!("clutter-{i}"))
            } else {
                o
            });
        }
        Scene::new(
            scene.robot().clone(),
            scene.bounds(),
            obstacles,
            None,
            scene.planner().clone(),
            "cluttered",
        )
        .unwrap()
    }

    /// Hundreds of changed obstacles (enough for a deep tree of boxes): revalidating what
    /// the boxes mark still gives every node and edge the state a check of everything from
    /// scratch gives, adding them and removing them again.
    #[test]
    fn many_changed_obstacles_equal_from_scratch() {
        let old = scene("narrow-passage.toml");
        let new = with_clutter(&old, 800, [0.0, 0.0], [10.0, 10.0], 1.0);
        let change = SceneChange::between(&old, &new);
        assert_eq!(change.added.len(), 800);
        assert_eq!(change.index.box_count(), 800);
        assert!(change.index.grid.is_some());
        same_as_from_scratch(&old, &new, 1500);
        // and from one cluttered scene to another (most obstacles moved)
        let other = with_clutter(&old, 300, [2.0, 2.0], [8.0, 8.0], 2.0);
        same_as_from_scratch(&new, &other, 1500);
        // an arm among many small discs
        let arm = scene("arm7.toml");
        let cluttered = with_clutter(&arm, 300, [4.0, -3.0], [7.0, 3.0], 3.0);
        same_as_from_scratch(&arm, &cluttered, 250);
    }

    /// The tree and the grid find an overlap exactly when a scan of every box does, for
    /// boxes of all sizes (unbounded ones too) and query boxes of all sizes, inside and
    /// outside the boxes' extent.
    #[test]
    fn box_tree_agrees_with_a_scan() {
        let mut rng = 7u64;
        for n in [0, 1, 3, 4, 5, 17, 200, 1000] {
            let mut boxes = Vec::new();
            for i in 0..n {
                let mut b = Aabb::empty();
                let size = if i % 50 == 7 { 5.0 } else { 0.05 };
                let dim = if i % 3 == 0 { 3 } else { 2 };
                let p: Vec<f64> = (0..dim).map(|_| 10.0 * uniform(&mut rng)).collect();
                b.add(&p);
                boxes.push(b.inflate(size * uniform(&mut rng), dim));
            }
            if n == 200 {
                // a shape of unknown extent
                boxes.push(Aabb {
                    min: [f64::NEG_INFINITY; 3],
                    max: [f64::INFINITY; 3],
                });
            }
            let tree = BoxTree::new(boxes.clone());
            assert_eq!(tree.box_count(), boxes.len());
            let index = ChangedBoxes::new(boxes.clone());
            assert_eq!(index.grid.is_some(), n >= GRID_FROM, "n {n}");
            for i in 0..2000 {
                let mut q = Aabb::empty();
                let dim = if i % 2 == 0 { 3 } else { 2 };
                let p: Vec<f64> = (0..dim).map(|_| 11.0 * uniform(&mut rng) - 0.5).collect();
                q.add(&p);
                let q = q.inflate([0.0, 0.02, 0.3, 3.0][i % 4] * uniform(&mut rng), dim);
                let scan = boxes.iter().any(|b| b.overlaps(&q));
                assert_eq!(tree.any_overlaps(&q), scan, "n {n}, query {q:?}");
                assert_eq!(index.any_overlaps(&q), scan, "n {n}, query {q:?}");
            }
        }
    }

    /// Obstacles are matched as multisets of shapes: a duplicate removed is one change, a
    /// reordered scene is none, and `-0` equals `0`.
    #[test]
    fn obstacles_are_matched_as_a_multiset() {
        let old = scene("narrow-passage.toml");
        let disc = |x: f64| {
            Obstacle::new(Shape::Circle {
                center: [x, 1.0],
                radius: 0.1,
            })
        };
        let make = |obstacles: Vec<Obstacle>| {
            Scene::new(
                old.robot().clone(),
                old.bounds(),
                obstacles,
                None,
                old.planner().clone(),
                "discs",
            )
            .unwrap()
        };
        let a = make(vec![disc(1.0), disc(1.0), disc(2.0), disc(0.0)]);
        let b = make(vec![disc(-0.0), disc(2.0), disc(1.0)]);
        let change = SceneChange::between(&a, &b);
        assert_eq!((change.removed.len(), change.added.len()), (1, 0));
        assert_eq!(change.names, ["obstacle 2"]);
        let change = SceneChange::between(&b, &a);
        assert_eq!((change.removed.len(), change.added.len()), (0, 1));
        assert_eq!(change.names, ["obstacle 2"]);
        assert!(SceneChange::between(&a, &a).is_empty());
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
