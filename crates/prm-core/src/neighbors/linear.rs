//! Brute-force nearest neighbours: the test oracle and the fallback for long keys.

use super::{KeyMetric, NearestNeighbors, Neighbor, key_of, sort_neighbors};

/// Brute-force search over every stored id.
///
/// # Complexity
/// `O(n)` distance evaluations per query, `O(1)` per insertion.
#[derive(Clone, Debug)]
pub struct LinearNeighbors {
    metric: KeyMetric,
    key_len: usize,
    ids: Vec<u32>,
}

impl LinearNeighbors {
    /// An empty index for keys of `key_len` values under `metric`.
    pub fn new(metric: KeyMetric, key_len: usize) -> Self {
        Self {
            metric,
            key_len,
            ids: Vec::new(),
        }
    }

    /// Heap memory held by the index, in bytes.
    pub fn memory_bytes(&self) -> usize {
        self.ids.capacity() * std::mem::size_of::<u32>()
    }

    /// Gives back the spare capacity of the id list.
    pub fn shrink(&mut self) {
        self.ids.shrink_to_fit();
    }

    fn scan(&self, keys: &[f64], query: &[f64], exclude: Option<u32>, out: &mut Vec<Neighbor>) {
        out.clear();
        out.extend(
            self.ids
                .iter()
                .filter(|&&id| Some(id) != exclude)
                .map(|&id| Neighbor {
                    id,
                    distance: self.metric.distance(key_of(keys, self.key_len, id), query),
                }),
        );
    }
}

impl NearestNeighbors for LinearNeighbors {
    fn metric(&self) -> KeyMetric {
        self.metric
    }
    fn key_len(&self) -> usize {
        self.key_len
    }
    fn len(&self) -> usize {
        self.ids.len()
    }
    fn insert(&mut self, _keys: &[f64], id: u32) {
        self.ids.push(id);
    }
    fn nearest(
        &self,
        keys: &[f64],
        query: &[f64],
        k: usize,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    ) {
        if k == 0 || !super::askable(query, self.key_len) {
            out.clear();
            return;
        }
        self.scan(keys, query, exclude, out);
        let cmp =
            |a: &Neighbor, b: &Neighbor| a.distance.total_cmp(&b.distance).then(a.id.cmp(&b.id));
        if out.len() > k {
            out.select_nth_unstable_by(k - 1, cmp);
            out.truncate(k);
        }
        sort_neighbors(out);
    }
    fn within(
        &self,
        keys: &[f64],
        query: &[f64],
        radius: f64,
        exclude: Option<u32>,
        out: &mut Vec<Neighbor>,
    ) {
        if !super::askable(query, self.key_len) {
            out.clear();
            return;
        }
        self.scan(keys, query, exclude, out);
        out.retain(|n| n.distance <= radius);
        sort_neighbors(out);
    }
}
