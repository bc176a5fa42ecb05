//! The shifted matrix `A = L − σM` of shift-invert eigensolvers, in place on `L`'s pattern.

use sprs::CsMat;

/// `L − σM` for a lumped (diagonal) `M`, with exactly the pattern of `l`: only the diagonal
/// changes, which is why every matrix of this crate stores its whole diagonal.
///
/// * `l`: `#V` by `#V` CSR with every diagonal entry stored (true of [`crate::cotan_laplacian`]
///   and [`crate::combinatorial_laplacian`]); `mass`: `#V` diagonal entries of `M`; `sigma` in
///   eigenvalue units (1/area for the cotangent pair). With `σ` below the smallest eigenvalue
///   of `L x = λ M x` (for example slightly negative) the result is symmetric positive
///   definite.
///
/// # Panics
/// If `l` is not square CSR, `mass.len()` differs from its size, or a row has no stored
/// diagonal (caller bugs).
#[must_use]
pub fn shifted_stiffness(l: &CsMat<f64>, mass: &[f64], sigma: f64) -> CsMat<f64> {
    assert!(l.is_csr(), "shifted_stiffness expects a CSR matrix");
    assert_eq!(
        l.rows(),
        l.cols(),
        "shifted_stiffness expects a square matrix"
    );
    assert_eq!(
        mass.len(),
        l.rows(),
        "shifted_stiffness: mass has {} entries for a {}-row matrix",
        mass.len(),
        l.rows()
    );
    let mut a = l.clone();
    for (i, mut row) in a.outer_iterator_mut().enumerate() {
        let d = row
            .get_mut(i)
            .unwrap_or_else(|| panic!("shifted_stiffness: row {i} has no stored diagonal"));
        *d -= sigma * mass[i];
    }
    a
}
