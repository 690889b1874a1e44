//! Connected components of the roadmap: a union-find (disjoint sets) over node ids, with union
//! by size and path halving (OMPL `disjointSets_`).

/// Disjoint sets over node ids `0..len`, growable.
///
/// # Complexity
/// `find` and `union` in amortised `O(α(n))`.
#[derive(Clone, Debug, Default)]
pub struct Components {
    parent: Vec<u32>,
    size: Vec<u32>,
    count: usize,
}

impl Components {
    /// `n` singleton sets.
    pub fn new(n: usize) -> Self {
        let mut c = Self::default();
        for _ in 0..n {
            c.push();
        }
        c
    }

    /// Adds a singleton set for the next id and returns that id.
    pub fn push(&mut self) -> u32 {
        let id = self.parent.len() as u32;
        self.parent.push(id);
        self.size.push(1);
        self.count += 1;
        id
    }

    /// Gives back the spare capacity of the sets' vectors.
    pub fn shrink(&mut self) {
        self.parent.shrink_to_fit();
        self.size.shrink_to_fit();
    }

    /// Number of ids.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Whether there are no ids.
    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// Number of disjoint sets.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The representative of `x`'s set, without compressing paths (for `&self` callers).
    pub fn find(&self, mut x: u32) -> u32 {
        while let Some(&p) = self.parent.get(x as usize) {
            if p == x {
                return x;
            }
            x = p;
        }
        x
    }

    /// The representative of `x`'s set, halving the path on the way.
    pub fn find_mut(&mut self, mut x: u32) -> u32 {
        loop {
            let Some(&p) = self.parent.get(x as usize) else {
                return x;
            };
            if p == x {
                return x;
            }
            let gp = self.parent[p as usize];
            self.parent[x as usize] = gp;
            x = gp;
        }
    }

    /// Merges the sets of `a` and `b`; returns whether they were different.
    pub fn union(&mut self, a: u32, b: u32) -> bool {
        let (ra, rb) = (self.find_mut(a), self.find_mut(b));
        if ra == rb || ra as usize >= self.len() || rb as usize >= self.len() {
            return false;
        }
        let (big, small) = if self.size[ra as usize] >= self.size[rb as usize] {
            (ra, rb)
        } else {
            (rb, ra)
        };
        self.parent[small as usize] = big;
        self.size[big as usize] += self.size[small as usize];
        self.count -= 1;
        true
    }

    /// Whether `a` and `b` are in the same set.
    pub fn same(&self, a: u32, b: u32) -> bool {
        self.find(a) == self.find(b)
    }

    /// Size of `x`'s set.
    pub fn size_of(&self, x: u32) -> usize {
        let r = self.find(x);
        self.size.get(r as usize).map_or(0, |&s| s as usize)
    }

    /// Every set as a list of ids in increasing order; sets sorted largest first, ties by
    /// smallest id.
    pub fn groups(&self) -> Vec<Vec<u32>> {
        let mut slot = vec![u32::MAX; self.len()];
        let mut groups: Vec<Vec<u32>> = Vec::with_capacity(self.count);
        for id in 0..self.len() as u32 {
            let r = self.find(id) as usize;
            if slot[r] == u32::MAX {
                slot[r] = groups.len() as u32;
                groups.push(Vec::with_capacity(self.size[r] as usize));
            }
            groups[slot[r] as usize].push(id);
        }
        // groups were created in order of their smallest id; a stable sort keeps that for ties
        groups.sort_by_key(|g| std::cmp::Reverse(g.len()));
        groups
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unions_and_groups() {
        let mut c = Components::new(6);
        assert_eq!(c.count(), 6);
        assert!(c.union(0, 3));
        assert!(c.union(3, 5));
        assert!(!c.union(5, 0));
        assert!(c.union(1, 4));
        assert_eq!(c.count(), 3);
        assert!(c.same(0, 5) && !c.same(0, 1));
        assert_eq!(c.size_of(5), 3);
        assert_eq!(c.groups(), vec![vec![0, 3, 5], vec![1, 4], vec![2]]);
        let id = c.push();
        assert_eq!((id, c.count()), (6, 4));
    }
}
