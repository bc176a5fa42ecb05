//! The seed paper's symmetrized operator (Sec. 2.2, eq. 4, with the symmetrization it applies
//! before calling ARPACK).

use sprs::CsMat;

/// `0.5 (L̃ + L̃ᵀ)` with `L̃ = M⁻¹ L`, the operator the seed paper hands to ARPACK.
///
/// * `l`: a `#V` by `#V` symmetric CSR matrix such as [`crate::cotan_laplacian`]'s, with a
///   symmetric pattern; `mass`: the `#V` diagonal entries of `M`, all positive (as
///   [`crate::mass_matrix`] guarantees).
/// * Entry-wise `(0.5 (L̃ + L̃ᵀ))_ij = 0.5 L_ij (1/M_ii + 1/M_jj)`; same pattern as `l`, units
///   of 1/area.
///
/// **For reproduction only.** `M⁻¹L` is not symmetric, and symmetrizing it changes its
/// spectrum: the eigenvalues of this matrix only approximate those of the generalized problem
/// `L x = λ M x` (exactly equal when `M` is a multiple of the identity). The imseg pipeline
/// solves the generalized problem.
///
/// # Panics
/// If `l` is not square CSR, `mass.len()` differs from its size, or an entry of `mass` is not
/// positive and finite (caller bugs).
#[must_use]
pub fn paper_operator(l: &CsMat<f64>, mass: &[f64]) -> CsMat<f64> {
    assert!(l.is_csr(), "paper_operator expects a CSR matrix");
    assert_eq!(l.rows(), l.cols(), "paper_operator expects a square matrix");
    assert_eq!(
        mass.len(),
        l.rows(),
        "paper_operator: mass has {} entries for a {}-row matrix",
        mass.len(),
        l.rows()
    );
    if let Some(i) = mass.iter().position(|m| !(m.is_finite() && *m > 0.0)) {
        panic!("paper_operator: mass[{i}] = {} is not positive", mass[i]);
    }
    let inv: Vec<f64> = mass.iter().map(|m| 1.0 / m).collect();
    let mut out = l.clone();
    for (i, mut row) in out.outer_iterator_mut().enumerate() {
        for (j, v) in row.iter_mut() {
            *v *= 0.5 * (inv[i] + inv[j]);
        }
    }
    out
}
