//! Dense reference solver for small pencils: every eigenpair of `L x = λ M x` through
//! `C = M^{-1/2} L M^{-1/2}` and faer's dense symmetric eigensolver. `O(#V³)` time and `O(#V²)`
//! memory: meant for tests (of this crate and others) and for tiny problems, up to a few
//! thousand vertices.

use crate::linalg::{nn, sym_eig};
use crate::mass::MassOp;
use crate::residual::finalize;
use crate::sparse::{Csr, Mass, MassMatrix};
use crate::{EigenError, Eigenpairs, SolveStats};
use faer::Mat;
use sprs::CsMatView;

/// All #V eigenpairs of `L x = λ M x` (`l` #V by #V CSR, full symmetric storage; `mass` SPD),
/// eigenvalues ascending, eigenvectors M-orthonormal, with residuals. `n_converged` counts the
/// pairs with residual ≤ `1e-10`.
pub fn generalized_eigen(l: CsMatView<'_, f64>, mass: &Mass<'_>) -> Result<Eigenpairs, EigenError> {
    let lc = Csr::new(l.view(), "L")?;
    let m = MassOp::new(mass, lc.n)?;
    let mut pairs = dense_pairs(&lc, &m, lc.n)?;
    pairs.n_converged = pairs.residuals.iter().filter(|&&r| r <= 1e-10).count();
    Ok(pairs)
}

/// The `nev` lowest pairs, densely.
pub(crate) fn dense_pairs(
    l: &Csr<'_>,
    m: &MassOp<'_>,
    nev: usize,
) -> Result<Eigenpairs, EigenError> {
    let n = l.n;
    // M^{-1/2}: diagonal for a lumped mass, through M's own eigendecomposition otherwise.
    let mut w = Mat::<f64>::zeros(n, n);
    match &m.matrix {
        MassMatrix::Identity(_) => {
            for i in 0..n {
                w[(i, i)] = 1.0;
            }
        }
        MassMatrix::Diagonal(d) => {
            for i in 0..n {
                w[(i, i)] = 1.0 / d[i].sqrt();
            }
        }
        MassMatrix::Sparse(c) => {
            let mut md = Mat::<f64>::zeros(n, n);
            for r in 0..n {
                let (cols, vals) = c.row(r);
                for (&cc, &v) in cols.iter().zip(vals) {
                    md[(r, cc)] = v;
                }
            }
            let (mu, q) = sym_eig(md.as_ref());
            if let Some(i) = mu.iter().position(|&x| x.is_nan() || x <= 0.0) {
                return Err(EigenError::InvalidInput(format!(
                    "the sparse mass is not positive definite (eigenvalue {} = {:e})",
                    i, mu[i]
                )));
            }
            let mut qs = q.clone();
            for j in 0..n {
                let s = 1.0 / mu[j].sqrt();
                for i in 0..n {
                    qs[(i, j)] *= s;
                }
            }
            w = nn(qs.as_ref(), q.as_ref().transpose());
        }
    }
    let mut ld = Mat::<f64>::zeros(n, n);
    for r in 0..n {
        let (cols, vals) = l.row(r);
        for (&cc, &v) in cols.iter().zip(vals) {
            ld[(r, cc)] = v;
        }
    }
    let c = nn(nn(w.as_ref(), ld.as_ref()).as_ref(), w.as_ref());
    let (_, y) = sym_eig(c.as_ref());
    let x = nn(w.as_ref(), y.as_ref().subcols(0, nev));
    let (vals, block, res) = finalize(l, m, x.as_ref(), nev);
    Ok(Eigenpairs {
        eigenvalues: vals,
        eigenvectors: block,
        residuals: res,
        n_converged: nev,
        stats: SolveStats::default(),
    })
}
