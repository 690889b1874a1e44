//! Connected components of the roadmap: a union-find (disjoint sets) over node ids, with union
//! by size and path halving (OMPL `disjointSets_`), one word per node.

/// Marks a root in [`Components::link`]: the other 31 bits are the size of its set.
const ROOT: u32 = 1 << 31;

/// Disjoint sets over node ids `0..len`, growable, in one 4-byte word per id: a parent id,
/// or for a root a flag bit with the size of its set, so at most 2³¹ − 1 ids
/// ([`MAX_NODES`](super::MAX_NODES), which every way of adding nodes to a roadmap checks);
/// more are a logic error (checked in debug builds). Half the memory of separate parent and size
/// vectors, 4 bytes a node of the roadmap's budget.
///
/// # Complexity
/// `find` and `union` in amortised `O(α(n))`.
#[derive(Clone, Debug, Default)]
pub struct Components {
    link: Vec<u32>,
    count: usize,
}

impl Components {
    /// `n` singleton sets.
    pub fn new(n: usize) -> Self {
        debug_assert!(n <= (ROOT - 1) as usize, "more than 2^31 - 1 ids");
        Self {
            link: vec![ROOT | 1; n],
            count: n,
        }
    }

    /// Adds a singleton set for the next id and returns that id.
    pub fn push(&mut self) -> u32 {
        debug_assert!(self.link.len() < ROOT as usize, "more than 2^31 - 1 ids");
        let id = self.link.len() as u32;
        self.link.push(ROOT | 1);
        self.count += 1;
        id
    }

    /// Adds `n` singleton sets for the next `n` ids.
    pub fn extend(&mut self, n: usize) {
        debug_assert!(
            self.link.len() + n <= (ROOT - 1) as usize,
            "more than 2^31 - 1 ids"
        );
        self.link.resize(self.link.len() + n, ROOT | 1);
        self.count += n;
    }

    /// Gives back the spare capacity of the sets' vector.
    pub fn shrink(&mut self) {
        self.link.shrink_to_fit();
    }

    /// Heap memory held, in bytes.
    pub fn memory_bytes(&self) -> usize {
        self.link.capacity() * std::mem::size_of::<u32>()
    }

    /// Number of ids.
    pub fn len(&self) -> usize {
        self.link.len()
    }

    /// Whether there are no ids.
    pub fn is_empty(&self) -> bool {
        self.link.is_empty()
    }

    /// Number of disjoint sets.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The representative of `x`'s set, without compressing paths (for `&self` callers); `x`
    /// itself when it is not an id.
    pub fn find(&self, mut x: u32) -> u32 {
        while let Some(&p) = self.link.get(x as usize) {
            if p & ROOT != 0 {
                return x;
            }
            x = p;
        }
        x
    }

    /// The representative of `x`'s set, halving the path on the way.
    pub fn find_mut(&mut self, mut x: u32) -> u32 {
        loop {
            let Some(&p) = self.link.get(x as usize) else {
                return x;
            };
            if p & ROOT != 0 {
                return x;
            }
            let gp = self.link[p as usize];
            if gp & ROOT != 0 {
                return p;
            }
            self.link[x as usize] = gp;
            x = gp;
        }
    }

    /// Merges the sets of `a` and `b` (the smaller set under the larger one, `a`'s on a
    /// tie); returns whether they were different.
    pub fn union(&mut self, a: u32, b: u32) -> bool {
        let (ra, rb) = (self.find_mut(a), self.find_mut(b));
        if ra == rb || ra as usize >= self.len() || rb as usize >= self.len() {
            return false;
        }
        let (sa, sb) = (self.root_size(ra), self.root_size(rb));
        let (big, small) = if sa >= sb { (ra, rb) } else { (rb, ra) };
        self.link[small as usize] = big;
        self.link[big as usize] = ROOT | (sa + sb);
        self.count -= 1;
        true
    }

    /// The size of the set of root `r`.
    fn root_size(&self, r: u32) -> u32 {
        self.link[r as usize] & !ROOT
    }

    /// Whether `a` and `b` are in the same set.
    pub fn same(&self, a: u32, b: u32) -> bool {
        self.find(a) == self.find(b)
    }

    /// Size of `x`'s set (0 when `x` is not an id).
    pub fn size_of(&self, x: u32) -> usize {
        let r = self.find(x);
        self.link
            .get(r as usize)
            .map_or(0, |&s| (s & !ROOT) as usize)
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
                groups.push(Vec::with_capacity(self.root_size(r as u32) as usize));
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
        c.extend(3);
        assert_eq!((c.len(), c.count(), c.size_of(8)), (10, 7, 1));
        assert!(c.union(8, 6) && c.same(6, 8) && !c.same(7, 8));
    }

    /// Against a plain labelling (every id carries its set's label, relabelled on a merge):
    /// counts, sizes, `same` and the groups after random unions.
    #[test]
    fn matches_a_plain_labelling() {
        let n = 300u32;
        let mut c = Components::new(n as usize);
        let mut label: Vec<u32> = (0..n).collect();
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) % u64::from(n)) as u32
        };
        for step in 0..400 {
            let (a, b) = (next(), next());
            let (la, lb) = (label[a as usize], label[b as usize]);
            assert_eq!(c.union(a, b), la != lb, "step {step}");
            for l in label.iter_mut().filter(|l| **l == lb) {
                *l = la;
            }
            if step % 40 == 0 {
                let sets = {
                    let mut l = label.clone();
                    l.sort_unstable();
                    l.dedup();
                    l.len()
                };
                assert_eq!(c.count(), sets);
                for x in 0..n {
                    let size = label.iter().filter(|&&l| l == label[x as usize]).count();
                    assert_eq!(c.size_of(x), size);
                    let y = next();
                    assert_eq!(c.same(x, y), label[x as usize] == label[y as usize]);
                }
            }
        }
        let groups = c.groups();
        assert_eq!(groups.iter().map(Vec::len).sum::<usize>(), n as usize);
        for g in &groups {
            assert!(g.iter().all(|&x| label[x as usize] == label[g[0] as usize]));
        }
        assert_eq!(c.size_of(n), 0);
        assert_eq!(c.memory_bytes(), c.link.capacity() * 4);
    }
}
