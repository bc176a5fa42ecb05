//! The priority queue of collapse candidates: a small 4-ary min-heap of 16-byte entries in
//! front of an unsorted overflow.
//!
//! The collapse loop pops about ten entries per collapse (most of them stale: lazy
//! invalidation leaves old entries in place), so the queue dominates the run time, and a heap
//! over all ~3·#V edges misses the cache on every level below the top few. Here only entries
//! with key ≤ a threshold `T` live in the heap; the rest sit in an unsorted vector. When the
//! heap runs empty, stale entries are dropped from the overflow, the cheapest slice of it is
//! selected in linear time, and `T` becomes the largest selected key. Every heap key is ≤ `T`
//! < every overflow key, so pops come out in exact key order, while the heap stays small
//! enough for the cache. Four children of 16 bytes share one 64-byte cache line.

/// A candidate collapse of edge `(a, b)`, `a < b`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Entry {
    /// `f32::to_bits` of a non-negative cost (orders like the value).
    pub(crate) cost: u32,
    pub(crate) a: u32,
    pub(crate) b: u32,
    /// Collapse counter when pushed: the entry is stale once either endpoint was modified
    /// after this time.
    pub(crate) time: u32,
}

impl Entry {
    /// Ordering key: cost, then the vertex ids (deterministic tie-breaking).
    #[inline]
    fn key(&self) -> u128 {
        (u128::from(self.cost) << 64) | (u128::from(self.a) << 32) | u128::from(self.b)
    }
}

/// Children per node.
const ARITY: usize = 4;

/// Smallest number of entries moved from the overflow into the heap at a refill.
const MIN_REFILL: usize = 4096;

/// Min-queue on [`Entry::key`] (see the module docs).
#[derive(Debug, Default)]
pub(crate) struct CandidateQueue {
    /// Heap of entries with key <= `threshold`.
    data: Vec<Entry>,
    /// Entries with key > `threshold`, unordered.
    overflow: Vec<Entry>,
    threshold: u128,
}

impl CandidateQueue {
    /// A queue holding `entries` (all in the overflow until the first pop).
    pub(crate) fn new(entries: Vec<Entry>) -> Self {
        Self {
            data: Vec::new(),
            overflow: entries,
            threshold: 0,
        }
    }

    /// Inserts an entry.
    pub(crate) fn push(&mut self, e: Entry) {
        if e.key() > self.threshold {
            self.overflow.push(e);
        } else {
            self.heap_push(e);
        }
    }

    /// Removes and returns the entry with the smallest key. `is_stale` is consulted only to
    /// drop dead entries from the overflow at a refill; a returned entry may still be stale.
    pub(crate) fn pop(&mut self, is_stale: impl Fn(&Entry) -> bool) -> Option<Entry> {
        if self.data.is_empty() {
            self.refill(is_stale);
        }
        self.heap_pop()
    }

    fn refill(&mut self, is_stale: impl Fn(&Entry) -> bool) {
        self.overflow.retain(|e| !is_stale(e));
        let m = self.overflow.len();
        if m == 0 {
            return;
        }
        let k = (m / 16).max(MIN_REFILL).min(m);
        if k < m {
            self.overflow.select_nth_unstable_by_key(k - 1, Entry::key);
        }
        self.data = self.overflow.drain(..k).collect();
        self.threshold = self.data.iter().map(Entry::key).max().unwrap_or(0);
        let n = self.data.len();
        if n > 1 {
            for i in (0..=(n - 2) / ARITY).rev() {
                self.sift_down(i);
            }
        }
    }

    fn heap_push(&mut self, e: Entry) {
        self.data.push(e);
        let mut i = self.data.len() - 1;
        let k = e.key();
        while i > 0 {
            let parent = (i - 1) / ARITY;
            if self.data[parent].key() <= k {
                break;
            }
            self.data[i] = self.data[parent];
            i = parent;
        }
        self.data[i] = e;
    }

    fn heap_pop(&mut self) -> Option<Entry> {
        let last = self.data.pop()?;
        if self.data.is_empty() {
            return Some(last);
        }
        let top = std::mem::replace(&mut self.data[0], last);
        self.sift_down(0);
        Some(top)
    }

    fn sift_down(&mut self, mut i: usize) {
        let n = self.data.len();
        let e = self.data[i];
        let k = e.key();
        loop {
            let first = ARITY * i + 1;
            if first >= n {
                break;
            }
            let end = (first + ARITY).min(n);
            let mut best = first;
            let mut best_key = self.data[first].key();
            for c in first + 1..end {
                let ck = self.data[c].key();
                if ck < best_key {
                    best = c;
                    best_key = ck;
                }
            }
            if best_key >= k {
                break;
            }
            self.data[i] = self.data[best];
            i = best;
        }
        self.data[i] = e;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaved_pushes_keep_exact_order() {
        // Push keys below and above the threshold between pops; compare with a sorted model.
        let mut q = CandidateQueue::new(
            (0..20_000u32)
                .map(|i| Entry {
                    cost: (i * 7919) % 10_007,
                    a: i,
                    b: i + 1,
                    time: 0,
                })
                .collect(),
        );
        let mut model: std::collections::BinaryHeap<std::cmp::Reverse<u128>> = (0..20_000u32)
            .map(|i| {
                Entry {
                    cost: (i * 7919) % 10_007,
                    a: i,
                    b: i + 1,
                    time: 0,
                }
                .key()
            })
            .map(std::cmp::Reverse)
            .collect();
        let mut out = Vec::new();
        let mut expect = Vec::new();
        for step in 0..30_000u32 {
            if step % 3 == 0 {
                let e = Entry {
                    cost: (step * 31) % 12_000,
                    a: 100_000 + step,
                    b: 0,
                    time: 0,
                };
                model.push(std::cmp::Reverse(e.key()));
                q.push(e);
            } else {
                if let Some(std::cmp::Reverse(m)) = model.pop() {
                    expect.push(m);
                }
                if let Some(e) = q.pop(|_| false) {
                    out.push(e.key());
                }
            }
        }
        assert_eq!(out, expect);
    }

    #[test]
    fn pops_in_key_order() {
        let mut state = 12345u64;
        let mut rand = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as u32
        };
        let entries: Vec<Entry> = (0..500)
            .map(|_| Entry {
                cost: rand() % 50,
                a: rand() % 7,
                b: rand() % 7,
                time: 0,
            })
            .collect();
        let mut keys: Vec<u128> = entries.iter().map(Entry::key).collect();
        keys.sort_unstable();
        // Few entries: one refill takes them all. Many: several refills, pushes in between.
        for min_refill_split in [250, 10] {
            let mut h = CandidateQueue::new(entries[..min_refill_split].to_vec());
            let mut popped = Vec::new();
            for &e in &entries[min_refill_split..] {
                h.push(e);
            }
            while let Some(e) = h.pop(|_| false) {
                popped.push(e.key());
            }
            assert_eq!(popped, keys);
        }
    }
}
