//! Per-vertex results of the clean mesh carried back to the vertices of the input, for
//! callers that hand in a mesh and expect answers in its own numbering (the Python bindings).
//!
//! `input_vertex[v]` is cleaning's map (`imseg_halfedge::CleanReport::input_vertex`): the
//! clean vertex of input vertex `v`, or `None` when cleaning dropped it (unreferenced, or
//! only in dropped faces). Per-face labels go back with [`crate::input_face_labels`].

use sprs::{CsMat, TriMat};

/// The rows of a column-major `n_clean × n_cols` matrix taken to the input's vertices:
/// `#V_input × n_cols`, column-major, row `v` the clean row of `input_vertex[v]` and `missing`
/// for a vertex cleaning dropped.
///
/// # Panics
/// If `values.len() != n_clean · n_cols` or a map entry is not below `n_clean` (caller bugs:
/// both come from one cleaning).
#[must_use]
pub fn input_vertex_rows(
    input_vertex: &[Option<u32>],
    values: &[f64],
    n_clean: usize,
    n_cols: usize,
    missing: f64,
) -> Vec<f64> {
    assert_eq!(
        values.len(),
        n_clean * n_cols,
        "values are not n_clean × n_cols"
    );
    let n = input_vertex.len();
    let mut out = vec![missing; n * n_cols];
    for j in 0..n_cols {
        let src = &values[j * n_clean..(j + 1) * n_clean];
        let dst = &mut out[j * n..(j + 1) * n];
        for (slot, v) in dst.iter_mut().zip(input_vertex) {
            if let Some(c) = v {
                *slot = src[*c as usize];
            }
        }
    }
    out
}

/// The rows of a CSR matrix over the clean vertices (such as a prolongation, #V_clean by
/// #V_coarse) taken to the input's vertices: #V_input rows, row `v` the clean row of
/// `input_vertex[v]` and empty for a vertex cleaning dropped. Columns are unchanged.
///
/// # Panics
/// If a map entry is not a row of `m` (a caller bug).
#[must_use]
pub fn input_vertex_csr(input_vertex: &[Option<u32>], m: &CsMat<f64>) -> CsMat<f64> {
    let mut t = TriMat::new((input_vertex.len(), m.cols()));
    for (v, c) in input_vertex.iter().enumerate() {
        let Some(c) = c else { continue };
        let row = m
            .outer_view(*c as usize)
            .expect("the clean vertex is a row of the matrix");
        for (j, &x) in row.iter() {
            t.add_triplet(v, j, x);
        }
    }
    t.to_csr()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropped_vertices_get_the_missing_value_or_an_empty_row() {
        // Input vertices 0..4; vertex 1 was dropped, 3 and 0 swapped places.
        let map = [Some(2), None, Some(1), Some(0)];
        let values = [10.0, 11.0, 12.0, 20.0, 21.0, 22.0]; // 3 clean rows × 2 columns
        let out = input_vertex_rows(&map, &values, 3, 2, f64::NAN);
        assert_eq!(out[0], 12.0);
        assert!(out[1].is_nan());
        assert_eq!(&out[2..4], &[11.0, 10.0]);
        assert_eq!(out[4], 22.0);
        assert!(out[5].is_nan());
        assert_eq!(&out[6..8], &[21.0, 20.0]);

        let mut t = TriMat::new((3, 2));
        t.add_triplet(0, 0, 1.0);
        t.add_triplet(1, 1, 1.0);
        t.add_triplet(2, 0, 0.25);
        t.add_triplet(2, 1, 0.75);
        let p = input_vertex_csr(&map, &t.to_csr());
        assert_eq!(p.rows(), 4);
        assert_eq!(p.get(0, 1), Some(&0.75));
        assert_eq!(p.outer_view(1).map(|r| r.nnz()), Some(0));
        assert_eq!(p.get(2, 1), Some(&1.0));
        assert_eq!(p.get(3, 0), Some(&1.0));
    }
}
