//! Broad phase for scenes with many obstacles: a uniform grid over the AABBs of the small
//! obstacles and a bounding-volume hierarchy (BVH) over the big ones.
//!
//! Measured with `benches/collision.rs`: at the shipped scenes' 4–15 obstacles a linear scan
//! of a flat AABB array is fastest (no indirection), so the broad phase is only built from
//! [`GRID_THRESHOLD`] obstacles up; at 1000 obstacles the grid made configuration checks ~90x
//! and motion checks ~7x faster (100 obstacles: ~4x). Each cell lists the obstacles whose
//! AABB overlaps it (a compressed sparse row layout: no allocation per query). An obstacle
//! spanning several cells is listed in each and may be tested more than once by one query,
//! which only costs time.
//!
//! The grid has about four cells per obstacle, so an obstacle whose AABB spans a large part
//! of the scene would be listed in a number of cells growing with the obstacle count: a
//! scene of `N` overlapping big discs needed memory and build time quadratic in `N` (1.2 GB
//! at 16,000). So the cell lists hold at most [`BUDGET`] entries per obstacle; when more
//! would be needed, the obstacles covering the most cells go to the BVH instead (median
//! splits, a few obstacles a leaf). Memory and build time are linear (the BVH's build
//! `O(N log N)`) whatever the sizes, and scenes within the budget keep the grid they had.

use crate::geometry::Aabb;

/// Obstacle count from which the broad phase is built.
pub(crate) const GRID_THRESHOLD: usize = 32;

/// Cell-list entries per obstacle the grid may hold (its cells number about four per
/// obstacle). When the obstacles would need more, those covering the most cells go to the
/// BVH instead, so memory and build time stay linear in the obstacle count.
const BUDGET: usize = 64;

/// Obstacles per BVH leaf.
const LEAF: usize = 4;

/// The broad phase of a scene with many obstacles: a grid of the small ones, a BVH of the
/// big ones.
#[derive(Clone, Debug)]
pub(crate) struct Grid<const D: usize> {
    cells: Option<Cells<D>>,
    tree: Bvh<D>,
}

impl<const D: usize> Grid<D> {
    /// Builds the broad phase; `None` below the threshold. Obstacles whose AABB is not
    /// finite (placeholders that never hit) are left out.
    pub fn build(aabbs: &[Aabb<D>]) -> Option<Self> {
        if aabbs.len() < GRID_THRESHOLD || aabbs.len() > u32::MAX as usize {
            return None;
        }
        let finite = |bb: &Aabb<D>| bb.min.iter().chain(&bb.max).all(|v| v.is_finite());
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for bb in aabbs.iter().filter(|bb| finite(bb)) {
            for i in 0..D {
                lo[i] = lo[i].min(bb.min[i]);
                hi[i] = hi[i].max(bb.max[i]);
            }
        }
        let mut big = Vec::new();
        let cells = if (0..D).all(|i| lo[i].is_finite() && hi[i] > lo[i]) {
            let (cells, rest) = Cells::build(aabbs, lo, hi);
            big = rest;
            Some(cells)
        } else {
            // no extent on some axis: everything in the tree
            big.extend((0..aabbs.len() as u32).filter(|&i| finite(&aabbs[i as usize])));
            None
        };
        Some(Self {
            cells,
            tree: Bvh::build(aabbs, big),
        })
    }

    /// Calls `test(i)` for the candidate obstacles of `bb` (a superset of those whose AABB
    /// overlaps it, some possibly more than once) until one returns true, and returns that
    /// one.
    #[inline]
    pub fn query(&self, bb: &Aabb<D>, mut test: impl FnMut(usize) -> bool) -> Option<usize> {
        if let Some(cells) = &self.cells
            && let Some(i) = cells.query(bb, &mut test)
        {
            return Some(i);
        }
        self.tree.query(bb, &mut test)
    }

    /// How many obstacles the grid and the tree hold, for the tests.
    #[cfg(test)]
    fn split(&self) -> (usize, usize) {
        (
            self.cells.as_ref().map_or(0, |c| c.small.len()),
            self.tree.items.len(),
        )
    }
}

/// A uniform grid of `D` dimensions over the obstacles' bounding box.
#[derive(Clone, Debug)]
struct Cells<const D: usize> {
    origin: [f64; D],
    inv_cell: [f64; D],
    dims: [usize; D],
    /// `starts[c]..starts[c + 1]` indexes `items` for cell `c`.
    starts: Vec<u32>,
    items: Vec<u32>,
    /// The obstacles listed in the cells, scanned by queries touching too many cells.
    small: Vec<u32>,
    /// Queries touching more cells than this scan `small` instead.
    max_cells: usize,
}

impl<const D: usize> Cells<D> {
    /// A grid with about four cells per obstacle over the box `[lo, hi]` (of positive
    /// extent on every axis), of the obstacles that fit in the [`BUDGET`]; the others (with
    /// finite AABBs) are returned.
    fn build(aabbs: &[Aabb<D>], lo: [f64; D], hi: [f64; D]) -> (Self, Vec<u32>) {
        let per_axis = ((4 * aabbs.len()) as f64)
            .powf(1.0 / D as f64)
            .ceil()
            .clamp(1.0, 1024.0) as usize;
        let dims = [per_axis; D];
        let mut inv_cell = [0.0; D];
        for i in 0..D {
            inv_cell[i] = per_axis as f64 / (hi[i] - lo[i]);
        }
        let total: usize = dims.iter().product();
        let mut grid = Self {
            origin: lo,
            inv_cell,
            dims,
            starts: vec![0; total + 1],
            items: Vec::new(),
            small: Vec::new(),
            max_cells: 8,
        };
        // the cells each obstacle covers; the tree takes those without cells
        let mut big = Vec::new();
        let mut ranges = vec![None; aabbs.len()];
        let mut covers = Vec::with_capacity(aabbs.len());
        for (i, bb) in aabbs.iter().enumerate() {
            let Some((a, b)) = grid.range(bb) else {
                // a flat box on the grid's upper face can map past the last cell (the grid
                // used to lose it): the tree takes it
                if bb.min.iter().chain(&bb.max).all(|v| v.is_finite()) {
                    big.push(i as u32);
                }
                continue;
            };
            let covered = (0..D).fold(1usize, |n, k| n.saturating_mul(b[k] - a[k] + 1));
            ranges[i] = Some((a, b));
            covers.push((covered, i as u32));
        }
        // within the budget of entries, the cells take the obstacles covering fewest cells
        // (all of them when they fit: the grid of every scene the budget holds is the one
        // built before the tree existed)
        let budget = BUDGET.saturating_mul(aabbs.len()).min(u32::MAX as usize);
        let mut entries = covers.iter().fold(0usize, |n, c| n.saturating_add(c.0));
        if entries > budget {
            covers.sort_unstable();
            entries = 0;
            for &(covered, i) in &covers {
                if covered <= budget - entries {
                    entries += covered;
                } else {
                    ranges[i as usize] = None;
                    big.push(i);
                }
            }
        }
        let mut counts = vec![0u32; total];
        for (i, range) in ranges.iter().enumerate() {
            if let Some((a, b)) = *range {
                for_cells(dims, a, b, |c| counts[c] += 1);
                grid.small.push(i as u32);
            }
        }
        // count, then fill (CSR): at most BUDGET entries per obstacle, within u32
        let mut acc = 0u32;
        for (start, count) in grid.starts.iter_mut().zip(&counts) {
            *start = acc;
            acc += count;
        }
        grid.starts[total] = acc;
        grid.items = vec![0; acc as usize];
        let mut fill = grid.starts.clone();
        let items = &mut grid.items;
        for &i in &grid.small {
            let Some((a, b)) = ranges[i as usize] else {
                continue;
            };
            for_cells(dims, a, b, |c| {
                items[fill[c] as usize] = i;
                fill[c] += 1;
            });
        }
        grid.max_cells = (grid.small.len() / 4).max(8);
        (grid, big)
    }

    /// The inclusive cell index range covered by `bb`, clipped to the grid; `None` when it
    /// misses the grid or is not finite.
    fn range(&self, bb: &Aabb<D>) -> Option<([usize; D], [usize; D])> {
        let mut a = [0; D];
        let mut b = [0; D];
        for i in 0..D {
            let lo = (bb.min[i] - self.origin[i]) * self.inv_cell[i];
            let hi = (bb.max[i] - self.origin[i]) * self.inv_cell[i];
            // placeholders have empty, infinite boxes; queries are finite
            if !(lo.is_finite() && hi.is_finite()) || hi < 0.0 || lo >= self.dims[i] as f64 {
                return None;
            }
            a[i] = lo.max(0.0) as usize;
            b[i] = (hi as usize).min(self.dims[i] - 1);
        }
        Some((a, b))
    }

    /// Calls `test(i)` for the candidate obstacles of the cells `bb` overlaps (or, when it
    /// covers too many cells, for every obstacle of the grid) until one returns true.
    #[inline]
    fn query(&self, bb: &Aabb<D>, test: &mut impl FnMut(usize) -> bool) -> Option<usize> {
        let (a, b) = self.range(bb)?;
        let cells: usize = (0..D).map(|i| b[i] - a[i] + 1).product();
        if cells > self.max_cells {
            return self.small.iter().map(|&i| i as usize).find(|&i| test(i));
        }
        let mut hit = None;
        for_cells(self.dims, a, b, |c| {
            if hit.is_some() {
                return;
            }
            let (s, e) = (self.starts[c] as usize, self.starts[c + 1] as usize);
            for &i in &self.items[s..e] {
                if test(i as usize) {
                    hit = Some(i as usize);
                    return;
                }
            }
        });
        hit
    }
}

/// Calls `f` with the index of every cell of the inclusive range `a..=b` of a grid of
/// `dims` cells.
fn for_cells<const D: usize>(
    dims: [usize; D],
    a: [usize; D],
    b: [usize; D],
    mut f: impl FnMut(usize),
) {
    let mut idx = a;
    loop {
        let mut c = 0;
        for i in (0..D).rev() {
            c = c * dims[i] + idx[i];
        }
        f(c);
        let mut i = 0;
        loop {
            if i == D {
                return;
            }
            if idx[i] < b[i] {
                idx[i] += 1;
                break;
            }
            idx[i] = a[i];
            i += 1;
        }
    }
}

/// A bounding-volume hierarchy of AABBs: binary, split at the median centre along the axis
/// of largest centre spread, so its depth is `⌈log₂(N / LEAF)⌉` at most.
#[derive(Clone, Debug, Default)]
struct Bvh<const D: usize> {
    /// The root first; children of a node are adjacent.
    nodes: Vec<Node<D>>,
    /// Obstacle indices, each leaf's a contiguous run.
    items: Vec<u32>,
}

#[derive(Clone, Copy, Debug)]
struct Node<const D: usize> {
    bb: Aabb<D>,
    /// A leaf's first item, or an inner node's first child.
    first: u32,
    /// A leaf's item count; 0 for an inner node.
    count: u32,
}

/// Deepest tree [`Bvh::query`] can walk (a tree of `u32::MAX` obstacles is 31 deep).
const STACK: usize = 64;

impl<const D: usize> Bvh<D> {
    /// The tree of `members` (indices into `aabbs`, all finite).
    fn build(aabbs: &[Aabb<D>], members: Vec<u32>) -> Self {
        let mut items = members;
        let mut nodes = Vec::new();
        if items.is_empty() {
            return Self { nodes, items };
        }
        let empty = Node {
            bb: Aabb {
                min: [0.0; D],
                max: [0.0; D],
            },
            first: 0,
            count: 0,
        };
        nodes.reserve(4 * items.len().div_ceil(LEAF));
        nodes.push(empty);
        let centre = |i: u32, k: usize| {
            let bb = &aabbs[i as usize];
            0.5 * bb.min[k] + 0.5 * bb.max[k]
        };
        let mut todo = vec![(0usize, 0usize, items.len())];
        while let Some((node, s, e)) = todo.pop() {
            let mut bb = aabbs[items[s] as usize];
            let mut clo = [f64::INFINITY; D];
            let mut chi = [f64::NEG_INFINITY; D];
            for &i in &items[s..e] {
                let b = &aabbs[i as usize];
                for k in 0..D {
                    bb.min[k] = bb.min[k].min(b.min[k]);
                    bb.max[k] = bb.max[k].max(b.max[k]);
                    let c = centre(i, k);
                    clo[k] = clo[k].min(c);
                    chi[k] = chi[k].max(c);
                }
            }
            if e - s <= LEAF {
                nodes[node] = Node {
                    bb,
                    first: s as u32,
                    count: (e - s) as u32,
                };
                continue;
            }
            let axis = (0..D)
                .max_by(|&x, &y| (chi[x] - clo[x]).total_cmp(&(chi[y] - clo[y])))
                .unwrap_or(0);
            let mid = (e - s) / 2;
            items[s..e]
                .select_nth_unstable_by(mid, |&x, &y| centre(x, axis).total_cmp(&centre(y, axis)));
            let left = nodes.len();
            nodes.push(empty);
            nodes.push(empty);
            nodes[node] = Node {
                bb,
                first: left as u32,
                count: 0,
            };
            todo.push((left, s, s + mid));
            todo.push((left + 1, s + mid, e));
        }
        Self { nodes, items }
    }

    /// Calls `test(i)` for the obstacles of the leaves whose box overlaps `bb` until one
    /// returns true.
    #[inline]
    fn query(&self, bb: &Aabb<D>, test: &mut impl FnMut(usize) -> bool) -> Option<usize> {
        if self.nodes.is_empty() {
            return None;
        }
        let mut stack = [0u32; STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if !node.bb.overlaps(bb) {
                continue;
            }
            let first = node.first as usize;
            if node.count > 0 {
                for &i in &self.items[first..first + node.count as usize] {
                    if test(i as usize) {
                        return Some(i as usize);
                    }
                }
            } else {
                stack[top] = node.first + 1;
                stack[top + 1] = node.first;
                top += 2;
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn grid_finds_every_overlapping_box() {
        // 40 unit boxes on a diagonal
        let aabbs: Vec<Aabb<2>> = (0..40)
            .map(|i| Aabb {
                min: [i as f64, i as f64],
                max: [i as f64 + 1.0, i as f64 + 1.0],
            })
            .collect();
        let grid = Grid::build(&aabbs).unwrap();
        assert_eq!(grid.split(), (40, 0));
        for i in 0..40 {
            let p = [i as f64 + 0.5, i as f64 + 0.5];
            let q = Aabb { min: p, max: p };
            assert_eq!(grid.query(&q, |j| j == i), Some(i));
        }
        let off = Aabb {
            min: [30.5, 2.0],
            max: [30.6, 2.1],
        };
        assert_eq!(grid.query(&off, |_| true), None);
        let outside = Aabb {
            min: [-5.0, -5.0],
            max: [-4.0, -4.0],
        };
        assert_eq!(grid.query(&outside, |_| true), None);
        // a query covering too many cells scans every obstacle
        let huge = Aabb {
            min: [-5.0, -5.0],
            max: [50.0, 50.0],
        };
        assert_eq!(grid.query(&huge, |j| j == 17), Some(17));
        assert!(Grid::build(&aabbs[..10]).is_none());
        // a flat box on the upper face of the grid: in the tree, found
        let mut flat = aabbs.clone();
        flat.push(Aabb {
            min: [40.0, 40.0],
            max: [40.0, 40.0],
        });
        let grid = Grid::build(&flat).unwrap();
        let near = Aabb {
            min: [39.95, 39.95],
            max: [40.05, 40.05],
        };
        assert_eq!(grid.query(&near, |j| j == 40), Some(40));
    }

    /// Random boxes, small and big, overlapping or not, with placeholders.
    fn random_boxes<const D: usize>(rng: &mut ChaCha8Rng, n: usize, big: f64) -> Vec<Aabb<D>> {
        (0..n)
            .map(|_| {
                if rng.random_bool(0.02) {
                    return Aabb {
                        min: [f64::INFINITY; D],
                        max: [f64::NEG_INFINITY; D],
                    };
                }
                let size = if rng.random_bool(big) {
                    rng.random_range(4.0..16.0)
                } else {
                    rng.random_range(0.0..0.5)
                };
                let mut min = [0.0; D];
                let mut max = [0.0; D];
                for k in 0..D {
                    min[k] = rng.random_range(0.0..10.0);
                    max[k] = min[k] + size * rng.random_range(0.2..1.0);
                }
                Aabb { min, max }
            })
            .collect()
    }

    /// Every box overlapping a query is offered to `test`, in the grid or the tree, and a
    /// first-hit query finds one exactly when brute force does.
    fn agrees_with_brute_force<const D: usize>(seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (mut in_tree, mut in_cells) = (0, 0);
        for case in 0..60 {
            let n = rng.random_range(GRID_THRESHOLD..600);
            let big = [0.0, 0.05, 0.5, 1.0][case % 4];
            let aabbs = random_boxes::<D>(&mut rng, n, big);
            let grid = Grid::build(&aabbs).unwrap();
            let (small, tree) = grid.split();
            let finite = aabbs.iter().filter(|b| b.min[0].is_finite()).count();
            assert_eq!(small + tree, finite, "case {case}");
            in_tree += tree;
            in_cells += small;
            for _ in 0..200 {
                let q = random_boxes::<D>(&mut rng, 1, 0.1)[0];
                if !q.min[0].is_finite() {
                    continue;
                }
                let truth: Vec<usize> = (0..n).filter(|&i| aabbs[i].overlaps(&q)).collect();
                let mut seen = vec![false; n];
                assert_eq!(
                    grid.query(&q, |i| {
                        seen[i] = true;
                        false
                    }),
                    None
                );
                for &i in &truth {
                    assert!(
                        seen[i],
                        "case {case}: box {i} overlaps {q:?} but was not offered"
                    );
                }
                // a first-hit query with a selective test
                let want = |i: usize| aabbs[i].overlaps(&q) && i.is_multiple_of(3);
                let hit = grid.query(&q, want);
                assert_eq!(
                    hit.is_some(),
                    truth.iter().any(|&i| i.is_multiple_of(3)),
                    "case {case}"
                );
                if let Some(i) = hit {
                    assert!(want(i));
                }
            }
        }
        // both parts were exercised
        assert!(
            in_tree > 200 && in_cells > 5000,
            "{in_tree} in trees, {in_cells} in cells"
        );
    }

    #[test]
    fn grid_and_tree_agree_with_brute_force_2d() {
        agrees_with_brute_force::<2>(7);
    }

    #[test]
    fn grid_and_tree_agree_with_brute_force_3d() {
        agrees_with_brute_force::<3>(8);
    }

    #[test]
    fn big_overlapping_boxes_are_stored_linearly() {
        // 4,000 boxes of a third of the scene each: the grid listed each in about 2,000 cells;
        // now nearly all are in the tree, and the cell lists stay within the budget
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let aabbs: Vec<Aabb<2>> = (0..4000)
            .map(|_| {
                let c = [rng.random_range(3.0..7.0), rng.random_range(3.0..7.0)];
                Aabb::of_capsule(&c, &c, rng.random_range(1.0..2.0))
            })
            .collect();
        let grid = Grid::build(&aabbs).unwrap();
        let (small, tree) = grid.split();
        assert_eq!(small + tree, 4000);
        assert!(small < 400, "{small}");
        // leaves hold more than LEAF / 2 obstacles each
        assert!(grid.tree.nodes.len() < 4 * 4000 / LEAF);
        assert!(grid.cells.as_ref().unwrap().items.len() <= 4000 * BUDGET);
        // a mixture: the small ones in the cells, the big ones in the tree
        let mut mixed = aabbs[..1000].to_vec();
        mixed.extend((0..4000).map(|_| {
            let c = [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)];
            Aabb::of_capsule(&c, &c, 0.01)
        }));
        let grid = Grid::build(&mixed).unwrap();
        let (small, tree) = grid.split();
        assert_eq!(small + tree, 5000);
        assert!(tree > 600, "{small} {tree}");
        let cells = grid.cells.as_ref().unwrap();
        assert_eq!(cells.small.iter().filter(|&&i| i >= 1000).count(), 4000);
        assert!(cells.items.len() <= 5000 * BUDGET);
    }
}
