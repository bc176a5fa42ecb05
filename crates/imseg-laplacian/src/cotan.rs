//! The cotangent stiffness matrix (the weak Laplace-Beltrami operator).
//!
//! References: Pinkall & Polthier 1993, "Computing Discrete Minimal Surfaces and Their
//! Conjugates"; Meyer, Desbrun, Schröder & Barr 2003, "Discrete Differential-Geometry
//! Operators for Triangulated 2-Manifolds"; libigl `cotmatrix` (whose sign is the opposite).

use sprs::CsMat;

use crate::geometry::{FaceGeometry, MeshGeometry, mesh_geometry, validate_input};
use crate::pattern::{Pattern, mesh_pattern};
use crate::{LaplacianConfig, LaplacianError, LaplacianReport};

/// The cotangent stiffness matrix `L` of a triangle mesh, with the default
/// [`LaplacianConfig`].
///
/// * `positions`: `#V` vertex positions; `triangles`: `#F` index triples into them.
/// * Returns `L`, `#V` by `#V`, CSR with sorted column indices and both triangles stored,
///   `usize` indices (see the crate docs for the full convention): for every edge `(i, j)`
///   `L_ij = −(cot α_ij + cot β_ij)/2` (a single cotangent on boundary edges), and
///   `L_ii = −Σ_{j≠i} L_ij`. So `L` is symmetric positive semi-definite, `L·1 = 0`, and
///   `fᵀ L f = ∫|∇f|²` for the piecewise-linear `f`. This is **minus** libigl's `cotmatrix`.
/// * `L` is dimensionless (unchanged under a uniform scale of the positions).
/// * The pattern is that of the triangle list: `nnz = #V + 2#E`, every edge present even when
///   its weight is exactly 0; an unreferenced vertex has a zero row with only its diagonal.
///
/// # Errors
/// [`LaplacianError::NonFinite`] for a NaN/inf coordinate, [`LaplacianError::IndexOutOfRange`]
/// for a bad index. Degenerate triangles are not errors (see [`LaplacianConfig`]).
pub fn cotan_laplacian(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
) -> Result<CsMat<f64>, LaplacianError> {
    cotan_laplacian_with(positions, triangles, &LaplacianConfig::default()).map(|(l, _)| l)
}

/// [`cotan_laplacian`] with explicit options, also returning what was done to degenerate
/// triangles.
///
/// # Errors
/// As [`cotan_laplacian`].
///
/// # Panics
/// If `config` is invalid (`cot_bound <= 0`, `mollify_factor` negative or not finite).
pub fn cotan_laplacian_with(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    config: &LaplacianConfig,
) -> Result<(CsMat<f64>, LaplacianReport), LaplacianError> {
    validate_input(positions, triangles)?;
    let MeshGeometry { faces, mut report } = mesh_geometry(positions, triangles, config);
    let (l, n_negative) = assemble(positions.len(), triangles, &faces);
    report.n_negative_weights = n_negative;
    Ok((l, report))
}

/// Builds the pattern and scatters the weights of already evaluated faces; returns `L` and its
/// number of negative-weight edges.
pub(crate) fn assemble(
    n_vertices: usize,
    triangles: &[[u32; 3]],
    faces: &[FaceGeometry],
) -> (CsMat<f64>, usize) {
    let pattern = mesh_pattern(n_vertices, triangles);
    let data = scatter(&pattern, triangles, faces);
    let n_negative = count_negative_weights(&pattern, &data);
    let Pattern {
        n, indptr, indices, ..
    } = pattern;
    (CsMat::new((n, n), indptr, indices, data), n_negative)
}

/// Sums the half-cotangent weights into the pattern, in face order, then sets each diagonal to
/// minus its row's off-diagonal sum (so row sums vanish up to one rounding per row).
fn scatter(pattern: &Pattern, triangles: &[[u32; 3]], faces: &[FaceGeometry]) -> Vec<f64> {
    let mut data = vec![0.0; pattern.indices.len()];
    for (t, g) in triangles.iter().zip(faces) {
        for k in 0..3 {
            let i = t[(k + 1) % 3] as usize;
            let j = t[(k + 2) % 3] as usize;
            if i == j {
                continue;
            }
            let w = 0.5 * g.cot[k];
            data[pattern.position(i, j)] -= w;
            data[pattern.position(j, i)] -= w;
        }
    }
    for i in 0..pattern.n {
        let range = pattern.indptr[i]..pattern.indptr[i + 1];
        let off_sum: f64 = data[range].iter().sum();
        // The diagonal is still 0 here, so `off_sum` is the off-diagonal sum.
        data[pattern.diag[i]] = -off_sum;
    }
    data
}

/// Edges with a negative weight are off-diagonal entries above zero; count each edge once.
fn count_negative_weights(pattern: &Pattern, data: &[f64]) -> usize {
    let mut n = 0;
    for i in 0..pattern.n {
        for p in pattern.diag[i] + 1..pattern.indptr[i + 1] {
            n += usize::from(data[p] > 0.0);
        }
    }
    n
}
