//! The symmetric CSR sparsity pattern of a triangle mesh: one entry per vertex (the diagonal)
//! and two per undirected edge, column indices sorted within each row.
//!
//! Built straight from the triangle list (per-vertex neighbour lists, sort + dedup), with no
//! triplet buffer: this was measured 4-9x faster than a `TriMat` round trip (see README).

/// CSR arrays of a pattern, plus where each row's diagonal sits.
#[derive(Debug)]
pub(crate) struct Pattern {
    pub n: usize,
    pub indptr: Vec<usize>,
    pub indices: Vec<usize>,
    /// `diag[i]` is the position of entry `(i, i)` in `indices`.
    pub diag: Vec<usize>,
}

impl Pattern {
    /// Position of entry `(i, j)`; the entry must exist (a caller bug otherwise).
    #[inline]
    pub fn position(&self, i: usize, j: usize) -> usize {
        let start = self.indptr[i];
        let row = &self.indices[start..self.indptr[i + 1]];
        match row.binary_search(&j) {
            Ok(p) => start + p,
            Err(_) => panic!("pattern has no entry ({i}, {j})"),
        }
    }

    /// Number of undirected edges: off-diagonal entries over two.
    #[cfg(test)]
    pub fn n_edges(&self) -> usize {
        (self.indices.len() - self.n) / 2
    }
}

/// Builds the pattern for `n_vertices` vertices. Indices must be validated (`< n_vertices`).
/// Vertices in no triangle get a row holding only their diagonal.
pub(crate) fn mesh_pattern(n_vertices: usize, triangles: &[[u32; 3]]) -> Pattern {
    // Upper bound per row: itself plus two neighbours per incident corner.
    let mut start = vec![0usize; n_vertices + 1];
    for t in triangles {
        for &v in t {
            start[v as usize + 1] += 2;
        }
    }
    for v in 0..n_vertices {
        start[v + 1] += start[v] + 1;
    }
    let mut scratch = vec![0u32; start[n_vertices]];
    let mut fill: Vec<usize> = start[..n_vertices].to_vec();
    for (v, f) in fill.iter_mut().enumerate() {
        scratch[*f] = v as u32;
        *f += 1;
    }
    for t in triangles {
        for k in 0..3 {
            let v = t[k] as usize;
            for &w in &[t[(k + 1) % 3], t[(k + 2) % 3]] {
                // A repeated index would make a self-edge; the diagonal is already there.
                if w as usize != v {
                    scratch[fill[v]] = w;
                    fill[v] += 1;
                }
            }
        }
    }

    let mut indptr = Vec::with_capacity(n_vertices + 1);
    let mut indices = Vec::with_capacity(scratch.len());
    let mut diag = Vec::with_capacity(n_vertices);
    indptr.push(0);
    for v in 0..n_vertices {
        let row = &mut scratch[start[v]..fill[v]];
        row.sort_unstable();
        let mut last = u32::MAX;
        for &w in row.iter() {
            if w != last {
                if w as usize == v {
                    diag.push(indices.len());
                }
                indices.push(w as usize);
                last = w;
            }
        }
        indptr.push(indices.len());
    }
    Pattern {
        n: n_vertices,
        indptr,
        indices,
        diag,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_triangles_sharing_an_edge() {
        let p = mesh_pattern(5, &[[0, 1, 2], [2, 1, 3]]);
        assert_eq!(p.indptr, vec![0, 3, 7, 11, 14, 15]);
        assert_eq!(p.indices, vec![0, 1, 2, 0, 1, 2, 3, 0, 1, 2, 3, 1, 2, 3, 4]);
        assert_eq!(p.diag, vec![0, 4, 9, 13, 14]);
        assert_eq!(p.n_edges(), 5);
        assert_eq!(p.position(2, 3), 10);
    }
}
