//! The combinatorial (graph) Laplacian `D − A`, the comparison of the seed paper's Figure 2.

use sprs::CsMat;

use crate::LaplacianError;
use crate::geometry::validate_indices;
use crate::pattern::mesh_pattern;

/// The graph Laplacian `D − A` of the mesh's edge graph, `n_vertices` by `n_vertices`.
///
/// `A_ij = 1` for every undirected edge `(i, j)` of the triangles (once, however many faces
/// share it), `D_ii` the number of distinct neighbours of `i`. Same storage and pattern as
/// [`crate::cotan_laplacian`] (CSR, sorted, both triangles, `nnz = #V + 2#E`); symmetric
/// positive semi-definite with zero row sums; dimensionless and independent of geometry.
///
/// # Errors
/// [`LaplacianError::IndexOutOfRange`] for an index `>= n_vertices`.
pub fn combinatorial_laplacian(
    n_vertices: usize,
    triangles: &[[u32; 3]],
) -> Result<CsMat<f64>, LaplacianError> {
    validate_indices(n_vertices, triangles)?;
    let pattern = mesh_pattern(n_vertices, triangles);
    let mut data = vec![-1.0; pattern.indices.len()];
    for i in 0..n_vertices {
        let degree = pattern.indptr[i + 1] - pattern.indptr[i] - 1;
        data[pattern.diag[i]] = degree as f64;
    }
    Ok(CsMat::new(
        (n_vertices, n_vertices),
        pattern.indptr,
        pattern.indices,
        data,
    ))
}
