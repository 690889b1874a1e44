//! Broad phase: a uniform grid over obstacle AABBs, used when a scene has many obstacles.
//!
//! Measured with `benches/collision.rs`: at the shipped scenes' 4–15 obstacles a linear scan
//! of a flat AABB array is fastest (no indirection), so the grid is only built from
//! [`GRID_THRESHOLD`] obstacles up; at 1000 obstacles it made configuration checks ~90x and
//! motion checks ~7x faster (100 obstacles: ~4x). Each cell lists the obstacles whose AABB
//! overlaps it (a compressed sparse row layout: no allocation per query). An obstacle
//! spanning several cells is listed in each and may be tested more than once by one query,
//! which only costs time.

use crate::geometry::Aabb;

/// Obstacle count from which the grid is built.
pub(crate) const GRID_THRESHOLD: usize = 32;

/// A uniform grid of `D` dimensions over the obstacles' bounding box.
#[derive(Clone, Debug)]
pub(crate) struct Grid<const D: usize> {
    origin: [f64; D],
    inv_cell: [f64; D],
    dims: [usize; D],
    /// `starts[c]..starts[c + 1]` indexes `items` for cell `c`.
    starts: Vec<u32>,
    items: Vec<u32>,
    /// Queries touching more cells than this scan linearly instead.
    max_cells: usize,
}

impl<const D: usize> Grid<D> {
    /// Builds a grid with about four cells per obstacle; `None` below the threshold or when
    /// the obstacles have no finite extent.
    pub fn build(aabbs: &[Aabb<D>]) -> Option<Self> {
        if aabbs.len() < GRID_THRESHOLD || aabbs.len() > u32::MAX as usize {
            return None;
        }
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for bb in aabbs
            .iter()
            .filter(|bb| bb.min.iter().chain(&bb.max).all(|v| v.is_finite()))
        {
            for i in 0..D {
                lo[i] = lo[i].min(bb.min[i]);
                hi[i] = hi[i].max(bb.max[i]);
            }
        }
        if !(0..D).all(|i| lo[i].is_finite() && hi[i] > lo[i]) {
            return None;
        }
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
            max_cells: (aabbs.len() / 4).max(8),
        };
        // count, then fill (CSR)
        let mut counts = vec![0u32; total];
        for bb in aabbs {
            if let Some((a, b)) = grid.range(bb) {
                grid.for_cells(a, b, |c| counts[c] += 1);
            }
        }
        let mut acc = 0u32;
        for (start, count) in grid.starts.iter_mut().zip(&counts) {
            *start = acc;
            acc += count;
        }
        grid.starts[total] = acc;
        grid.items = vec![0; acc as usize];
        let mut fill = grid.starts.clone();
        for (i, bb) in aabbs.iter().enumerate() {
            if let Some((a, b)) = grid.range(bb) {
                let mut cells = Vec::new();
                grid.for_cells(a, b, |c| cells.push(c));
                for c in cells {
                    grid.items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        Some(grid)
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

    fn for_cells(&self, a: [usize; D], b: [usize; D], mut f: impl FnMut(usize)) {
        let mut idx = a;
        loop {
            let mut c = 0;
            for i in (0..D).rev() {
                c = c * self.dims[i] + idx[i];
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

    /// Calls `test(i)` for the candidate obstacles of the cells `bb` overlaps until one
    /// returns true.
    pub fn query(&self, bb: &Aabb<D>, mut test: impl FnMut(usize) -> bool) -> GridAnswer {
        let Some((a, b)) = self.range(bb) else {
            return GridAnswer::Answered(None);
        };
        let cells: usize = (0..D).map(|i| b[i] - a[i] + 1).product();
        if cells > self.max_cells {
            return GridAnswer::TooLarge;
        }
        let mut hit = None;
        self.for_cells(a, b, |c| {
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
        GridAnswer::Answered(hit)
    }
}

/// The answer of [`Grid::query`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum GridAnswer {
    /// The first candidate that hit, if any.
    Answered(Option<usize>),
    /// The query covers too many cells: scan linearly instead.
    TooLarge,
}

#[cfg(test)]
mod tests {
    use super::*;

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
        for i in 0..40 {
            let p = [i as f64 + 0.5, i as f64 + 0.5];
            let q = Aabb { min: p, max: p };
            assert_eq!(grid.query(&q, |j| j == i), GridAnswer::Answered(Some(i)));
        }
        let off = Aabb {
            min: [30.5, 2.0],
            max: [30.6, 2.1],
        };
        assert_eq!(grid.query(&off, |_| true), GridAnswer::Answered(None));
        let outside = Aabb {
            min: [-5.0, -5.0],
            max: [-4.0, -4.0],
        };
        assert_eq!(grid.query(&outside, |_| true), GridAnswer::Answered(None));
        let huge = Aabb {
            min: [-5.0, -5.0],
            max: [50.0, 50.0],
        };
        assert_eq!(grid.query(&huge, |_| true), GridAnswer::TooLarge);
        assert!(Grid::build(&aabbs[..10]).is_none());
    }
}
