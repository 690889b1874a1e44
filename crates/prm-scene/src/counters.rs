//! Check counters that many threads bump at once without sharing a cache line.
//!
//! A [`SceneChecker`](crate::SceneChecker) counts every check it makes, from every thread
//! of a parallel build. One `AtomicU64` per counter would be one cache line written by both
//! cores for every check (tens of millions in a build): each `fetch_add` then waits for the
//! line to come back from the other core, and the line also held the checker's read-only
//! fields. Measured on the 2-core machine of `docs/benchmarks.md` (window3d, 10^5 samples):
//! drawing the samples took 17.7 ms on one thread, 14.4 ms on two with one shared counter
//! and 11.3 ms on two with this one (medians of 3). So each thread counts in a shard of its
//! own (a slot chosen once per thread), alone on its cache lines, and a total sums the
//! shards.
//!
//! This is our own ~60 lines rather than a dependency (the `thread_local` crate, or
//! crossbeam's `CachePadded`) for one struct.

use std::cell::Cell;
use std::fmt;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

use crate::checker::CheckCounts;

/// Shards: more than the threads that usually share a checker, so two threads rarely
/// share one (they may: every shard is atomic, so counts stay exact).
const SHARDS: usize = 16;

/// The counters of one shard, alone on two cache lines (128 bytes: the adjacent-line
/// prefetcher of x86 cores pairs lines).
#[derive(Default)]
#[repr(align(128))]
struct Shard {
    configurations: AtomicU64,
    motions: AtomicU64,
    clearances: AtomicU64,
    uncertified: AtomicU64,
}

/// Check counters split in per-thread shards (see the module documentation).
pub(crate) struct Counters {
    shards: Box<[Shard]>,
}

/// Which counter to add to.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Count {
    /// Configuration tests.
    Configurations,
    /// Motion checks.
    Motions,
    /// Certified-edge clearance evaluations.
    Clearances,
    /// Conservatively rejected certified edges.
    Uncertified,
}

/// The next shard handed to a thread that counts for the first time.
static NEXT_SHARD: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// This thread's shard (`usize::MAX` until it first counts).
    static SHARD: Cell<usize> = const { Cell::new(usize::MAX) };
}

/// This thread's shard index, chosen when it first counts (round robin over the threads).
#[inline]
fn shard_index() -> usize {
    SHARD.with(|s| {
        let i = s.get();
        if i != usize::MAX {
            return i;
        }
        let i = NEXT_SHARD.fetch_add(1, Ordering::Relaxed) % SHARDS;
        s.set(i);
        i
    })
}

impl Default for Counters {
    fn default() -> Self {
        Self {
            shards: (0..SHARDS).map(|_| Shard::default()).collect(),
        }
    }
}

impl Counters {
    /// Adds `n` to counter `c` (in this thread's shard).
    #[inline]
    pub(crate) fn add(&self, c: Count, n: u64) {
        let s = &self.shards[shard_index()];
        let counter = match c {
            Count::Configurations => &s.configurations,
            Count::Motions => &s.motions,
            Count::Clearances => &s.clearances,
            Count::Uncertified => &s.uncertified,
        };
        counter.fetch_add(n, Ordering::Relaxed);
    }

    /// The sums over all shards.
    pub(crate) fn total(&self) -> CheckCounts {
        let mut t = CheckCounts::default();
        for s in self.shards.iter() {
            t.configurations += s.configurations.load(Ordering::Relaxed);
            t.motions += s.motions.load(Ordering::Relaxed);
            t.clearances += s.clearances.load(Ordering::Relaxed);
            t.uncertified += s.uncertified.load(Ordering::Relaxed);
        }
        t
    }

    /// Sets every counter back to zero.
    pub(crate) fn reset(&self) {
        for s in self.shards.iter() {
            s.configurations.store(0, Ordering::Relaxed);
            s.motions.store(0, Ordering::Relaxed);
            s.clearances.store(0, Ordering::Relaxed);
            s.uncertified.store(0, Ordering::Relaxed);
        }
    }
}

impl fmt::Debug for Counters {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&self.total(), f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_from_many_threads_add_up_exactly() {
        let c = Counters::default();
        std::thread::scope(|s| {
            for t in 0..(SHARDS + 3) {
                let c = &c;
                s.spawn(move || {
                    for _ in 0..1000 {
                        c.add(Count::Configurations, 1);
                        c.add(Count::Motions, 2);
                    }
                    c.add(Count::Clearances, t as u64);
                    c.add(Count::Uncertified, 1);
                });
            }
        });
        let n = (SHARDS + 3) as u64;
        let t = c.total();
        assert_eq!(t.configurations, 1000 * n);
        assert_eq!(t.motions, 2000 * n);
        assert_eq!(t.clearances, n * (n - 1) / 2);
        assert_eq!(t.uncertified, n);
        c.reset();
        assert_eq!(c.total(), CheckCounts::default());
    }

    #[test]
    fn shards_do_not_share_cache_lines() {
        assert!(std::mem::align_of::<Shard>() >= 128);
        assert_eq!(std::mem::size_of::<Shard>() % 128, 0);
    }
}
