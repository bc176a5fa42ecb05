//! Disjoint sets over `0..n`, the one union-find of the workspace (cleaning's corner fans and
//! components, the halfedge mesh's components, the segmentation's islands and merges).
//!
//! Unions attach the larger root under the smaller, so every root is the lowest element of its
//! set: roots, and every numbering derived from them, depend on the sets alone, not on the
//! order of the unions or on the compression. That is what keeps labels deterministic.

/// Union-find with path halving.
#[derive(Debug, Clone)]
pub struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    /// `n` singletons.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
        }
    }

    /// Number of elements.
    #[must_use]
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Whether there are no elements.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// The root of `x`: the lowest element of its set.
    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let grandparent = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = grandparent;
            x = grandparent;
        }
        x
    }

    /// Joins the sets of `a` and `b`; returns whether they were apart.
    pub fn union(&mut self, a: u32, b: u32) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return false;
        }
        self.parent[ra.max(rb) as usize] = ra.min(rb);
        true
    }

    /// Set ids `0..n_sets` in order of each set's lowest element, and `n_sets`.
    pub fn compact(&mut self) -> (Vec<u32>, usize) {
        let n = self.parent.len();
        let mut id = vec![u32::MAX; n];
        let mut out = vec![0u32; n];
        let mut next = 0u32;
        for x in 0..n {
            let r = self.find(x as u32) as usize;
            if id[r] == u32::MAX {
                id[r] = next;
                next += 1;
            }
            out[x] = id[r];
        }
        (out, next as usize)
    }
}

/// Union-find where every element also knows its parity (0 or 1) relative to its root: sets of
/// elements with known "same" or "opposite" relations, as orienting faces needs (two faces
/// glued along an edge are either oriented alike or opposite).
#[derive(Debug, Clone)]
pub struct ParityUnionFind {
    parent: Vec<u32>,
    parity: Vec<u8>,
}

impl ParityUnionFind {
    /// `n` singletons of parity 0.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
            parity: vec![0; n],
        }
    }

    /// The root of `x` and the parity of `x` relative to it, compressing the path.
    pub fn find(&mut self, x: u32) -> (u32, u8) {
        let mut r = x;
        let mut p = 0;
        while self.parent[r as usize] != r {
            p ^= self.parity[r as usize];
            r = self.parent[r as usize];
        }
        // Point every node on the path at the root with its parity to the root.
        let (mut y, mut py) = (x, p);
        while self.parent[y as usize] != y {
            let next = self.parent[y as usize];
            let p_next = py ^ self.parity[y as usize];
            self.parent[y as usize] = r;
            self.parity[y as usize] = py;
            y = next;
            py = p_next;
        }
        (r, p)
    }

    /// Records `parity(a) ^ parity(b) == relation`; `false` if it contradicts what is known.
    pub fn union(&mut self, a: u32, b: u32, relation: u8) -> bool {
        let (ra, pa) = self.find(a);
        let (rb, pb) = self.find(b);
        if ra == rb {
            return pa ^ pb == relation;
        }
        // The lower root wins, so every root is the lowest element of its set.
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        self.parent[hi as usize] = lo;
        self.parity[hi as usize] = pa ^ pb ^ relation;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_are_the_lowest_elements_whatever_the_union_order() {
        let mut a = UnionFind::new(6);
        let mut b = UnionFind::new(6);
        for (x, y) in [(5, 3), (3, 1), (4, 2)] {
            assert!(a.union(x, y));
        }
        for (x, y) in [(2, 4), (1, 5), (5, 3)] {
            b.union(x, y);
        }
        assert!(!a.union(1, 5), "already joined");
        assert_eq!(a.find(5), 1);
        assert_eq!(a.find(4), 2);
        assert_eq!(a.compact(), (vec![0, 1, 2, 1, 2, 1], 3));
        assert_eq!(b.compact(), a.compact());
    }

    #[test]
    fn parity_union_find_detects_odd_cycles() {
        let mut uf = ParityUnionFind::new(4);
        assert!(uf.union(0, 1, 1));
        assert!(uf.union(1, 2, 1));
        assert_eq!(uf.find(2), (0, 0));
        assert!(uf.union(3, 2, 0));
        assert_eq!(uf.find(3), (0, 0));
        // 0-1-2 with two "opposite" relations makes 0 and 2 equal; claiming otherwise fails.
        assert!(!uf.union(0, 2, 1));
        assert!(uf.union(0, 2, 0));
    }
}
