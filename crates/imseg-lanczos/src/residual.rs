//! Public checks of eigenpairs: residuals and M-orthonormality.

use crate::kernels::{apply_csr, copy, gram, residual_norms, rotate_in_place};
use crate::linalg::{mass_mul, tn};
use crate::mass::MassOp;
use crate::sparse::{Csr, Mass, MassMatrix};
use crate::{Block, EigenError};
use faer::{Mat, MatRef};
use rayon::prelude::*;
use sprs::CsMatView;

/// Residuals `r_i = ‖L x_i − λ_i M x_i‖_{M⁻¹} / ((|λ_i| + 1) ‖x_i‖_M)` of the pairs
/// (`values[i]`, column `i` of `vectors`), `vectors` #V by k.
///
/// The `M⁻¹`-norm is the natural dual norm of the pencil (for a lumped mass it weights each
/// vertex by `1/M_ii`), so the residual does not depend on the mesh resolution or scale of `M`;
/// the `|λ| + 1` makes it relative for large eigenvalues and absolute near `λ = 0`.
/// A [`Mass::Sparse`] mass is factorized once for the `M⁻¹`-norm.
pub fn residuals(
    l: CsMatView<'_, f64>,
    mass: &Mass<'_>,
    values: &[f64],
    vectors: &Block,
) -> Result<Vec<f64>, EigenError> {
    let l = Csr::new(l.view(), "L")?;
    let m = MassOp::new(mass, l.n)?;
    check_block(vectors, l.n, values.len())?;
    let mut lx = Block::zeros(l.n, vectors.n_cols());
    apply_csr(&l, vectors.mat(), lx.mat_mut());
    Ok(residual_norms(&m, vectors.mat(), lx.mat(), values))
}

pub(crate) fn check_block(x: &Block, n: usize, k: usize) -> Result<(), EigenError> {
    if x.n_rows() != n {
        return Err(EigenError::DimensionMismatch {
            what: "rows of the vector block",
            expected: n,
            found: x.n_rows(),
        });
    }
    if x.n_cols() != k {
        return Err(EigenError::DimensionMismatch {
            what: "columns of the vector block (one per eigenvalue)",
            expected: k,
            found: x.n_cols(),
        });
    }
    Ok(())
}

/// `max_ij |(XᵀMX − I)_ij|` for `x` #V by k: zero for an exactly M-orthonormal block.
pub fn m_orthonormality_error(x: &Block, mass: &Mass<'_>) -> Result<f64, EigenError> {
    let m = MassOp::new(mass, x.n_rows())?;
    Ok(m_orth_error_mat(&m, x.mat()))
}

pub(crate) fn m_orth_error_mat(m: &MassOp<'_>, x: MatRef<'_, f64>) -> f64 {
    let mx = mass_mul(m, x);
    let g: Mat<f64> = tn(x, mx.as_ref());
    let mut err = 0.0f64;
    for j in 0..g.ncols() {
        for i in 0..g.nrows() {
            let e = if i == j { 1.0 } else { 0.0 };
            err = err.max((g[(i, j)] - e).abs());
        }
    }
    err
}

/// Final Rayleigh–Ritz of an M-orthonormal block `x` (#V by k) with `L`: returns eigenvalues
/// ascending, the rotated block (sign-normalized: largest-magnitude entry positive) and residuals,
/// all for the `keep` lowest Ritz pairs only.
pub(crate) fn finalize(
    l: &Csr<'_>,
    m: &MassOp<'_>,
    x: MatRef<'_, f64>,
    keep: usize,
) -> (Vec<f64>, Block, Vec<f64>) {
    let n = l.n;
    let k = x.ncols();
    // L·x once (four columns per pass over L); the Ritz vectors' images are its rotation, so
    // the residuals need no second product.
    let mut lx = Block::zeros(n, k);
    apply_csr(l, x, lx.mat_mut());
    let g = gram(x, lx.mat());
    let (mut vals, s) = crate::linalg::sym_eig(g.as_ref());
    vals.truncate(keep);
    let w = s.as_ref().subcols(0, keep);
    let mut block = Block::zeros(n, k);
    copy(block.mat_mut(), x);
    rotate_in_place(block.mat_mut(), w);
    rotate_in_place(lx.mat_mut(), w);
    block.truncate_cols(keep);
    lx.truncate_cols(keep);
    let res = residual_norms(m, block.mat(), lx.mat(), &vals);
    normalize_signs(&mut block);
    (vals, block, res)
}

/// Flips every column whose entry of largest magnitude is negative (the eigenvector sign
/// convention of [`crate::Eigenpairs`]).
pub(crate) fn normalize_signs(block: &mut Block) {
    let n = block.n_rows();
    if n == 0 {
        return;
    }
    // Columns are independent, so one per task; each is scanned in a fixed order.
    block.as_mut_slice().par_chunks_mut(n).for_each(|c| {
        let best = c
            .iter()
            .fold(0.0f64, |b, &v| if v.abs() > b.abs() { v } else { b });
        if best < 0.0 {
            for v in c.iter_mut() {
                *v = -*v;
            }
        }
    });
}

/// The rounding floor of the residual: `16 ε · g` with `g = max_i Σ_j |L_ij| / sqrt(M_ii M_jj)`,
/// a Gershgorin bound on `‖M^{-1/2} |L| M^{-1/2}‖` (with the diagonal of a sparse M). Forming
/// `Lx − λMx` in floating point already errs by about `ε · g · ‖x‖_M`, so no solver can certify a
/// smaller absolute residual; `g` grows like #V for mesh Laplacians (`M_ii ~ h²`).
pub(crate) fn rounding_floor(l: &Csr<'_>, m: &MassOp<'_>) -> f64 {
    let diag = |i: usize| -> f64 {
        match &m.matrix {
            MassMatrix::Identity(_) => 1.0,
            MassMatrix::Diagonal(d) => d[i],
            MassMatrix::Sparse(c) => c.diag(i),
        }
    };
    let mut g = 0.0f64;
    for r in 0..l.n {
        let (cols, vals) = l.row(r);
        let mr = diag(r);
        let s: f64 = cols
            .iter()
            .zip(vals)
            .map(|(&c, v)| v.abs() / (mr * diag(c)).abs().sqrt())
            .sum();
        g = g.max(s);
    }
    16.0 * f64::EPSILON * g
}

/// Whether a pair with eigenvalue `lam` and residual `res` meets `tol`, or lies at the rounding
/// floor `floor` (absolute, see [`rounding_floor`]).
pub(crate) fn accepted(res: f64, lam: f64, tol: f64, floor: f64) -> bool {
    res <= tol.max(floor / (lam.abs() + 1.0))
}

/// Leading pairs (in order) that are accepted.
pub(crate) fn count_accepted(res: &[f64], vals: &[f64], tol: f64, floor: f64) -> usize {
    res.iter()
        .zip(vals)
        .take_while(|(r, l)| accepted(**r, **l, tol, floor))
        .count()
}
