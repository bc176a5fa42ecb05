//! Small checks of the storage conventions, for tests and debug assertions downstream.

use sprs::CsMat;

/// The largest `|A_ij − A_ji|` over stored entries of a square CSR matrix; an entry present on
/// one side only counts against its missing twin as 0. Exactly 0 for every matrix this crate
/// builds.
///
/// # Panics
/// If `a` is not square (a caller bug).
#[must_use]
pub fn max_asymmetry(a: &CsMat<f64>) -> f64 {
    assert_eq!(a.rows(), a.cols(), "max_asymmetry expects a square matrix");
    let mut worst = 0.0_f64;
    for (i, row) in a.outer_iterator().enumerate() {
        for (j, &v) in row.iter() {
            let twin = a.get(j, i).copied().unwrap_or(0.0);
            worst = worst.max((v - twin).abs());
        }
    }
    worst
}

/// The largest `|Σ_j A_ij|` over rows, i.e. `‖A·1‖_∞`; near 0 for a Laplacian.
#[must_use]
pub fn max_row_sum(a: &CsMat<f64>) -> f64 {
    a.outer_iterator()
        .map(|row| row.data().iter().sum::<f64>().abs())
        .fold(0.0, f64::max)
}
