//! Validated views of the caller's CSR matrices and mass, and their sparse products: the bottom
//! of the crate's module graph, which `factor` and the mass operator (`mass`) build on.
//!
//! Inputs are `sprs` CSR matrices with sorted column indices and *full* symmetric storage (both
//! triangles), `usize` indices — the layout `imseg-laplacian` produces. A symmetric matrix in CSR
//! is the same arrays as its CSC form, which is what lets faer read them without copying.

use crate::EigenError;
use rayon::prelude::*;
use sprs::CsMatView;
use std::borrow::Cow;

/// The mass matrix `M` of the pencil `L x = λ M x`: symmetric positive definite, #V by #V.
#[derive(Clone, Copy, Debug)]
pub enum Mass<'a> {
    /// `M = I` (the ordinary eigenproblem `L x = λ x`).
    Identity,
    /// A lumped (diagonal) mass: entry `i` is `M_ii > 0`, length #V.
    Diagonal(&'a [f64]),
    /// A general sparse SPD mass (CSR, sorted indices, full symmetric storage), e.g. a
    /// Galerkin-projected `Pᵀ M P`.
    Sparse(CsMatView<'a, f64>),
}

/// A validated square CSR matrix with zero-based row pointers.
#[derive(Debug)]
pub(crate) struct Csr<'a> {
    pub n: usize,
    pub indptr: Cow<'a, [usize]>,
    pub indices: &'a [usize],
    pub data: &'a [f64],
}

impl<'a> Csr<'a> {
    /// Checks shape, storage order, sorted in-range indices, finite values and symmetry
    /// (pattern and values, up to `1e-12` relative to the largest entry).
    pub fn new(a: CsMatView<'a, f64>, what: &str) -> Result<Csr<'a>, EigenError> {
        let n = a.rows();
        if a.cols() != n {
            return Err(EigenError::InvalidInput(format!(
                "{what} must be square, got {} by {}",
                n,
                a.cols()
            )));
        }
        if !a.is_csr() {
            return Err(EigenError::InvalidInput(format!(
                "{what} must be stored as CSR"
            )));
        }
        let csr = Csr::unchecked(a);
        csr.check(what)?;
        Ok(csr)
    }

    /// A square CSR matrix taken as it is, for matrices this crate built itself from validated
    /// input (e.g. [`crate::shifted`]'s `L − σM`), whose checks would only repeat work.
    pub(crate) fn unchecked(a: CsMatView<'a, f64>) -> Csr<'a> {
        debug_assert!(a.is_csr() && a.rows() == a.cols());
        let n = a.rows();
        let (raw, all_indices, all_data) = a.into_raw_storage();
        let (s, e) = (raw[0], raw[n]);
        let indices: &'a [usize] = &all_indices[s..e];
        let data: &'a [f64] = &all_data[s..e];
        let indptr: Cow<'a, [usize]> = if s == 0 {
            Cow::Borrowed(raw)
        } else {
            Cow::Owned(raw.iter().map(|p| p - s).collect())
        };
        Csr {
            n,
            indptr,
            indices,
            data,
        }
    }

    /// Validates every row (indices in range and strictly increasing, finite values), then
    /// the symmetry; the error reported is the one of the first offending row.
    fn check(&self, what: &str) -> Result<(), EigenError> {
        let max_abs = self.max_over_rows(|r| self.check_row(what, r))?;
        let tol = 1e-12 * max_abs;
        self.max_over_rows(|r| self.check_mirrored(what, r, tol).map(|()| 0.0))?;
        Ok(())
    }

    /// The largest `f(r)` over all rows, in parallel over fixed blocks of rows; the first error
    /// in row order, as a sequential scan would find it.
    fn max_over_rows(
        &self,
        f: impl Fn(usize) -> Result<f64, EigenError> + Sync,
    ) -> Result<f64, EigenError> {
        const ROWS: usize = 8192;
        let per_block: Vec<Result<f64, EigenError>> = (0..self.n.div_ceil(ROWS))
            .into_par_iter()
            .map(|b| {
                (b * ROWS..((b + 1) * ROWS).min(self.n))
                    .try_fold(0.0f64, |acc, r| Ok(acc.max(f(r)?)))
            })
            .collect();
        per_block
            .into_iter()
            .try_fold(0.0f64, |acc, r| Ok(acc.max(r?)))
    }

    /// Row `r`'s indices and values; returns its largest magnitude.
    fn check_row(&self, what: &str, r: usize) -> Result<f64, EigenError> {
        let (cols, vals) = self.row(r);
        let mut max_abs = 0.0f64;
        for (k, (&c, &v)) in cols.iter().zip(vals).enumerate() {
            if c >= self.n {
                return Err(EigenError::InvalidInput(format!(
                    "{what}: column index {c} out of range in row r{r}"
                )));
            }
            if k > 0 && cols[k - 1] >= c {
                return Err(EigenError::InvalidInput(format!(
                    "{what}: column indices of row r{r} are not strictly increasing"
                )));
            }
            if !v.is_finite() {
                return Err(EigenError::InvalidInput(format!(
                    "{what}: entry (r{r}, c{c}) is not finite"
                )));
            }
            max_abs = max_abs.max(v.abs());
        }
        Ok(max_abs)
    }

    /// Every entry of row `r` right of the diagonal has its mirror, equal within `tol`.
    fn check_mirrored(&self, what: &str, r: usize, tol: f64) -> Result<(), EigenError> {
        let (cols, vals) = self.row(r);
        for (&c, &v) in cols.iter().zip(vals).filter(|(c, _)| **c > r) {
            let (ccols, cvals) = self.row(c);
            match ccols.binary_search(&r) {
                Ok(k) if (cvals[k] - v).abs() <= tol => {}
                Ok(_) => {
                    return Err(EigenError::InvalidInput(format!(
                        "{what} is not symmetric: entries (r{r}, c{c}) and (r{c}, c{r}) differ"
                    )));
                }
                Err(_) => {
                    return Err(EigenError::InvalidInput(format!(
                        "{what} must use full symmetric storage: (r{r}, c{c}) is stored but (r{c}, c{r}) is not"
                    )));
                }
            }
        }
        Ok(())
    }

    pub fn row(&self, r: usize) -> (&[usize], &[f64]) {
        let (s, e) = (self.indptr[r], self.indptr[r + 1]);
        (&self.indices[s..e], &self.data[s..e])
    }

    pub fn diag(&self, r: usize) -> f64 {
        let (cols, vals) = self.row(r);
        cols.binary_search(&r).map(|k| vals[k]).unwrap_or(0.0)
    }

    pub fn trace(&self) -> f64 {
        (0..self.n).map(|r| self.diag(r)).sum()
    }

    /// `y = A x` for one vector, rows in order (deterministic).
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        for r in 0..self.n {
            let (cols, vals) = self.row(r);
            let mut acc = 0.0;
            for (&c, &v) in cols.iter().zip(vals) {
                acc += v * x[c];
            }
            y[r] = acc;
        }
    }
}

/// A validated mass matrix: the entries of `M` checked once (the length and the positive finite
/// entries of a lumped mass; the CSR checks and the size of a sparse one) and its products. Whether
/// a sparse mass is positive definite takes a factorization, so that is checked above this module
/// (by `mass::MassOp::new`, and by `factor`'s `shifted`).
#[derive(Debug)]
pub(crate) enum MassMatrix<'a> {
    Identity(usize),
    Diagonal(&'a [f64]),
    Sparse(Csr<'a>),
}

impl<'a> MassMatrix<'a> {
    /// The diagonal of a diagonal mass; `None` for the identity and for a sparse mass.
    pub(crate) fn diagonal(&self) -> Option<&'a [f64]> {
        match self {
            MassMatrix::Diagonal(d) => Some(d),
            MassMatrix::Identity(_) | MassMatrix::Sparse(_) => None,
        }
    }

    pub fn new(mass: &Mass<'a>, n: usize) -> Result<MassMatrix<'a>, EigenError> {
        match mass {
            Mass::Identity => Ok(MassMatrix::Identity(n)),
            Mass::Diagonal(d) => {
                if d.len() != n {
                    return Err(EigenError::DimensionMismatch {
                        what: "diagonal mass length",
                        expected: n,
                        found: d.len(),
                    });
                }
                if let Some(i) = d
                    .iter()
                    .position(|&m| m.is_nan() || m <= 0.0 || m.is_infinite())
                {
                    return Err(EigenError::InvalidInput(format!(
                        "mass entry v{i} = {} is not positive and finite",
                        d[i]
                    )));
                }
                Ok(MassMatrix::Diagonal(d))
            }
            Mass::Sparse(m) => {
                let csr = Csr::new(*m, "sparse mass")?;
                if csr.n != n {
                    return Err(EigenError::DimensionMismatch {
                        what: "sparse mass dimension",
                        expected: n,
                        found: csr.n,
                    });
                }
                Ok(MassMatrix::Sparse(csr))
            }
        }
    }

    pub fn trace(&self) -> f64 {
        match self {
            MassMatrix::Identity(n) => *n as f64,
            MassMatrix::Diagonal(d) => d.iter().sum(),
            MassMatrix::Sparse(c) => c.trace(),
        }
    }

    /// `y = M x`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        match self {
            MassMatrix::Identity(_) => y.copy_from_slice(x),
            MassMatrix::Diagonal(d) => {
                for ((yi, xi), di) in y.iter_mut().zip(x).zip(d.iter()) {
                    *yi = di * xi;
                }
            }
            MassMatrix::Sparse(c) => c.mul_vec(x, y),
        }
    }
}
