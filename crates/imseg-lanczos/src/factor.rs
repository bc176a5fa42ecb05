//! Sparse symmetric factorization of `A = L − σM` with faer's Cholesky (AMD or nested-dissection
//! ordering, automatic simplicial / supernodal choice), symbolic analysis reusable across shifts.
//!
//! References: T. A. Davis, *Direct Methods for Sparse Linear Systems* (SIAM 2006) for the
//! symbolic/numeric split; P. R. Amestoy, T. A. Davis, I. S. Duff, "An approximate minimum degree
//! ordering algorithm", SIAM J. Matrix Anal. Appl. 17 (1996). The kernels are faer's
//! (`faer::sparse::linalg::cholesky`); this file only adapts the caller's CSR arrays (a symmetric
//! CSR matrix *is* its CSC form, so faer reads them without a copy) and names the errors.

use crate::sparse::{Csr, Mass, MassMatrix};
use crate::tree_solve::TreeSolve;
use crate::{Block, EigenError};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, LltRef, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, Par, Side};
use sprs::{CsMat, CsMatView};
use std::sync::{Arc, Mutex};

/// Which fill-reducing ordering [`Symbolic::analyze_with`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FillOrdering {
    /// Nested dissection from [`ND_MIN_ROWS`] rows on, AMD below (the default).
    #[default]
    Auto,
    /// Approximate minimum degree (faer's AMD).
    Amd,
    /// Nested dissection on the matrix graph (multilevel separators for subgraphs of at least
    /// 300k rows, breadth-first level sets below, AMD on leaves of up to 500 rows). On the
    /// 933k-row pencil of the pipeline: 0.807× the fill of AMD, so a faster factorization and
    /// faster solves.
    NestedDissection,
}

/// From this many rows on, [`FillOrdering::Auto`] means nested dissection: measured on the
/// pipeline's pencils, it matched AMD at 134k rows and beat it at 537k and 933k.
pub const ND_MIN_ROWS: usize = 250_000;

/// The symbolic analysis (fill-reducing ordering, elimination tree, supernodes) of a sparsity
/// pattern, shared by every numeric [`Factorization`] of a matrix with exactly that pattern.
#[derive(Debug, Clone)]
pub struct Symbolic {
    inner: Arc<SymbolicCholesky<usize>>,
    indptr: Arc<Vec<usize>>,
    indices: Arc<Vec<usize>>,
    /// The tree-split schedule of large supernodal factors' solves.
    tree: Option<Arc<TreeSolve>>,
}

impl Symbolic {
    /// Analyzes the pattern of a square CSR matrix (sorted indices, full symmetric storage, #V by
    /// #V; the values are checked for symmetry but otherwise unused), with
    /// [`FillOrdering::Auto`].
    pub fn analyze(pattern: CsMatView<'_, f64>) -> Result<Symbolic, EigenError> {
        Symbolic::analyze_with(pattern, FillOrdering::Auto)
    }

    /// [`Symbolic::analyze`] with a chosen fill-reducing ordering. Every ordering gives the
    /// same solutions (to rounding); they differ in fill, and so in time and memory.
    pub fn analyze_with(
        pattern: CsMatView<'_, f64>,
        ordering: FillOrdering,
    ) -> Result<Symbolic, EigenError> {
        let csr = Csr::new(pattern.view(), "matrix to factorize")?;
        Symbolic::analyze_csr(&csr, ordering)
    }

    /// [`Symbolic::analyze_with`] of a validated matrix.
    fn analyze_csr(csr: &Csr<'_>, ordering: FillOrdering) -> Result<Symbolic, EigenError> {
        Symbolic::analyze_csr_params(csr, ordering, CholeskySymbolicParams::default())
    }

    /// [`Symbolic::analyze_csr`] with faer's parameters (tests force the supernodal kernels).
    fn analyze_csr_params(
        csr: &Csr<'_>,
        ordering: FillOrdering,
        params: CholeskySymbolicParams<'_>,
    ) -> Result<Symbolic, EigenError> {
        let n = csr.n;
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &csr.indptr[..], None, csr.indices);
        let nd = match ordering {
            FillOrdering::Amd => false,
            FillOrdering::NestedDissection => true,
            FillOrdering::Auto => n >= ND_MIN_ROWS,
        };
        // Elimination order and its inverse; `None` leaves the ordering to faer's AMD.
        let perm = nd
            .then(|| crate::ordering::nested_dissection(&csr.indptr[..], csr.indices))
            .flatten()
            .map(|order| {
                let mut inv = vec![0usize; n];
                for (k, &row) in order.iter().enumerate() {
                    inv[row] = k;
                }
                (order, inv)
            });
        let faer_ordering = match &perm {
            Some((order, inv)) => {
                SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(order, inv, n))
            }
            None => SymmetricOrdering::Amd,
        };
        let inner =
            factorize_symbolic_cholesky(sym, Side::Lower, faer_ordering, params).map_err(|e| {
                EigenError::Factorization {
                    pivot: None,
                    reason: format!("symbolic analysis failed: {e:?}"),
                }
            })?;
        let tree = match inner.raw() {
            SymbolicCholeskyRaw::Supernodal(sn) if inner.len_val() >= SPLIT_SOLVE_MIN_VALUES => {
                TreeSolve::plan(sn, inner.perm().map(|p| p.arrays().0)).map(Arc::new)
            }
            _ => None,
        };
        Ok(Symbolic {
            inner: Arc::new(inner),
            indptr: Arc::new(csr.indptr.to_vec()),
            indices: Arc::new(csr.indices.to_vec()),
            tree,
        })
    }

    /// Matrix dimension #V.
    pub fn n(&self) -> usize {
        self.inner.nrows()
    }

    /// Number of stored values of the factor (the fill, including supernodal padding).
    pub fn factor_len(&self) -> usize {
        self.inner.len_val()
    }

    /// Whether faer chose the supernodal (dense-block) kernels for this pattern.
    pub fn is_supernodal(&self) -> bool {
        matches!(self.inner.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    fn view<'a>(&'a self, data: &'a [f64]) -> SparseColMatRef<'a, usize, f64> {
        let n = self.n();
        SparseColMatRef::new(
            SymbolicSparseColMatRef::new_checked(n, n, &self.indptr[..], None, &self.indices[..]),
            data,
        )
    }

    fn same_pattern(&self, a: &Csr<'_>) -> Result<(), EigenError> {
        if a.n != self.n() {
            return Err(EigenError::DimensionMismatch {
                what: "matrix dimension against the symbolic analysis",
                expected: self.n(),
                found: a.n,
            });
        }
        if a.indptr[..] != self.indptr[..] || a.indices != &self.indices[..] {
            return Err(EigenError::InvalidInput(
                "the matrix pattern differs from the one the symbolic analysis was made for".into(),
            ));
        }
        Ok(())
    }

    /// Maps a pivot index in elimination order back to the caller's row numbering.
    fn original_row(&self, permuted: usize) -> usize {
        match self.inner.perm() {
            Some(p) => p.arrays().0.get(permuted).copied().unwrap_or(permuted),
            None => permuted,
        }
    }
}

/// Which numeric factorization a [`Factorization`] holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FactorKind {
    /// Cholesky `A = LLᵀ` (A positive definite).
    Llt,
    /// `A = LDLᵀ` without pivoting (A symmetric, possibly indefinite, no zero pivots).
    Ldlt,
}

/// A numeric factorization of a symmetric matrix `A` (#V by #V), ready for multi-column solves.
#[derive(Debug)]
pub struct Factorization {
    symbolic: Symbolic,
    values: Vec<f64>,
    kind: FactorKind,
    scratch: ScratchPool,
    /// The tree-split solve's permuted block, kept between solves like `scratch`.
    work: Mutex<Vec<f64>>,
}

/// Factor size (stored values) from which solves run as two halves in parallel (tree or column
/// halves): 1M values (8 MB), about a 25k-vertex mesh Laplacian. Below it a solve takes
/// milliseconds and the halves would mostly add synchronization.
const SPLIT_SOLVE_MIN_VALUES: usize = 1 << 20;

/// Solve workspaces kept between solves. faer's solve permutes the right-hand side into a
/// #V-row workspace; a fresh one per solve is a fresh run of page faults (about 50 MB per
/// half-solve at 933k vertices), so the buffers are reused. Their contents never leak into a
/// result: faer overwrites the workspace before reading it.
#[derive(Default)]
struct ScratchPool(Mutex<Vec<(StackReq, MemBuffer)>>);

impl std::fmt::Debug for ScratchPool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.0.lock().map_or(0, |v| v.len());
        write!(f, "ScratchPool({n} buffers)")
    }
}

impl ScratchPool {
    /// A buffer for `req`: a kept one that is large enough, or a new one.
    fn take(&self, req: StackReq) -> (StackReq, MemBuffer) {
        if let Ok(mut pool) = self.0.lock() {
            if let Some(i) = pool.iter().position(|(r, _)| {
                r.size_bytes() >= req.size_bytes() && r.align_bytes() >= req.align_bytes()
            }) {
                return pool.swap_remove(i);
            }
        }
        (req, MemBuffer::new(req))
    }

    fn give_back(&self, entry: (StackReq, MemBuffer)) {
        if let Ok(mut pool) = self.0.lock() {
            pool.push(entry);
        }
    }
}

impl Factorization {
    /// Cholesky factorization of the SPD matrix `a`, whose pattern must be the one `symbolic` was
    /// analyzed for.
    ///
    /// Fails with [`EigenError::Factorization`] naming the pivot row when `a` is not positive
    /// definite.
    pub fn new(symbolic: &Symbolic, a: CsMatView<'_, f64>) -> Result<Factorization, EigenError> {
        let csr = Csr::new(a.view(), "matrix to factorize")?;
        Factorization::llt_csr(symbolic, &csr)
    }

    /// [`Factorization::new`] of a validated matrix.
    fn llt_csr(symbolic: &Symbolic, csr: &Csr<'_>) -> Result<Factorization, EigenError> {
        symbolic.same_pattern(csr)?;
        let mut values = vec![0.0; symbolic.inner.len_val()];
        let req = symbolic
            .inner
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        let mut buf = MemBuffer::new(req);
        let res = symbolic.inner.factorize_numeric_llt(
            &mut values,
            symbolic.view(csr.data),
            Side::Lower,
            LltRegularization::default(),
            Par::Seq,
            MemStack::new(&mut buf),
            Default::default(),
        );
        match res {
            Ok(_) => Ok(Factorization {
                symbolic: symbolic.clone(),
                values,
                kind: FactorKind::Llt,
                scratch: ScratchPool::default(),
                work: Mutex::default(),
            }),
            Err(faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index }) => {
                let row = symbolic.original_row(index);
                Err(EigenError::Factorization {
                    pivot: Some(row),
                    reason: format!(
                        "matrix is not positive definite (non-positive pivot at elimination step {index})"
                    ),
                })
            }
        }
    }

    /// `LDLᵀ` factorization without pivoting of a symmetric, possibly indefinite `a` (same pattern
    /// as `symbolic`). Fails with [`EigenError::Factorization`] on an exactly zero pivot. Without
    /// pivoting this is only stable when `a` is not too indefinite (e.g. a shift inside the
    /// spectrum but away from every eigenvalue).
    pub fn new_ldlt(
        symbolic: &Symbolic,
        a: CsMatView<'_, f64>,
    ) -> Result<Factorization, EigenError> {
        let csr = Csr::new(a.view(), "matrix to factorize")?;
        Factorization::ldlt_csr(symbolic, &csr)
    }

    /// [`Factorization::new_ldlt`] of a validated matrix.
    fn ldlt_csr(symbolic: &Symbolic, csr: &Csr<'_>) -> Result<Factorization, EigenError> {
        symbolic.same_pattern(csr)?;
        let mut values = vec![0.0; symbolic.inner.len_val()];
        let req = symbolic
            .inner
            .factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default());
        let mut buf = MemBuffer::new(req);
        let res = symbolic.inner.factorize_numeric_ldlt(
            &mut values,
            symbolic.view(csr.data),
            Side::Lower,
            LdltRegularization::default(),
            Par::Seq,
            MemStack::new(&mut buf),
            Default::default(),
        );
        match res {
            Ok(_) => {}
            Err(faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index }) => {
                return Err(EigenError::Factorization {
                    pivot: Some(symbolic.original_row(index)),
                    reason: format!("zero pivot at elimination step {index}"),
                });
            }
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(EigenError::Factorization {
                pivot: None,
                reason: "LDLᵀ produced non-finite values (matrix too close to singular)".into(),
            });
        }
        Ok(Factorization {
            symbolic: symbolic.clone(),
            values,
            kind: FactorKind::Ldlt,
            scratch: ScratchPool::default(),
            work: Mutex::default(),
        })
    }

    /// Cholesky when `a` is positive definite, otherwise `LDLᵀ` ([`Factorization::new_ldlt`]).
    pub fn new_with_fallback(
        symbolic: &Symbolic,
        a: CsMatView<'_, f64>,
    ) -> Result<Factorization, EigenError> {
        let csr = Csr::new(a.view(), "matrix to factorize")?;
        Factorization::csr_with_fallback(symbolic, &csr)
    }

    /// [`Factorization::new_with_fallback`] of a validated matrix.
    fn csr_with_fallback(symbolic: &Symbolic, csr: &Csr<'_>) -> Result<Factorization, EigenError> {
        match Factorization::llt_csr(symbolic, csr) {
            Ok(f) => Ok(f),
            Err(EigenError::Factorization { .. }) => Factorization::ldlt_csr(symbolic, csr),
            Err(e) => Err(e),
        }
    }

    /// The Cholesky factorization of a validated sparse mass, which is what proves it positive
    /// definite; a failure says it is the mass that is not.
    pub(crate) fn of_mass(m: &Csr<'_>) -> Result<Factorization, EigenError> {
        let symbolic = Symbolic::analyze_csr(m, FillOrdering::Auto)?;
        Factorization::llt_csr(&symbolic, m).map_err(|e| match e {
            EigenError::Factorization { pivot, reason } => EigenError::Factorization {
                pivot,
                reason: format!("the sparse mass is not positive definite ({reason})"),
            },
            other => other,
        })
    }

    /// The factorization of `L − σM` in one call: [`shifted`], [`Symbolic::analyze`] and
    /// [`Factorization::new_with_fallback`], with `L` and the mass validated once. The shifted
    /// matrix is symmetric by construction, so checking it again in the analysis and in the
    /// factorization would only repeat work (each check of a 7M-entry matrix takes about 0.08 s
    /// on one core at a million vertices).
    ///
    /// # Errors
    /// [`EigenError::InvalidInput`] for an invalid `L`, mass or non-finite `sigma`; as
    /// [`Factorization::new_with_fallback`] otherwise.
    pub fn of_shifted(
        l: CsMatView<'_, f64>,
        mass: &Mass<'_>,
        sigma: f64,
    ) -> Result<Factorization, EigenError> {
        let l = Csr::new(l.view(), "L")?;
        let m = definite_mass(mass, l.n)?;
        Factorization::of_shifted_csr(&l, &m, sigma, true)
    }

    /// [`Factorization::of_shifted`] of a validated `L` and mass: Cholesky, then LDLᵀ when
    /// `fallback` and the shifted matrix is not positive definite.
    pub(crate) fn of_shifted_csr(
        l: &Csr<'_>,
        m: &MassMatrix<'_>,
        sigma: f64,
        fallback: bool,
    ) -> Result<Factorization, EigenError> {
        if !sigma.is_finite() {
            return Err(EigenError::InvalidInput(format!(
                "the shift must be finite, got {sigma}"
            )));
        }
        let a = shifted_csr(l, m, sigma);
        let csr = Csr::unchecked(a.view());
        let symbolic = Symbolic::analyze_csr(&csr, FillOrdering::Auto)?;
        if fallback {
            Factorization::csr_with_fallback(&symbolic, &csr)
        } else {
            Factorization::llt_csr(&symbolic, &csr)
        }
    }

    /// Which factorization this is.
    pub fn kind(&self) -> FactorKind {
        self.kind
    }

    /// Matrix dimension #V.
    pub fn n(&self) -> usize {
        self.symbolic.n()
    }

    /// The symbolic analysis this factorization uses.
    pub fn symbolic(&self) -> &Symbolic {
        &self.symbolic
    }

    pub(crate) fn solve_mat_in_place(&self, rhs: faer::MatMut<'_, f64>) {
        assert_eq!(
            rhs.nrows(),
            self.n(),
            "right-hand side has the wrong number of rows"
        );
        if rhs.ncols() == 0 {
            return;
        }
        // Large Cholesky factors solve along a split elimination tree (`tree_solve`): each core
        // eliminates half the tree on a row-major copy of the block, 28–30 % faster than the
        // column halves below for 14 columns at 134k and 933k vertices (9.4M and 78M values).
        // The column halves (each core solving half the columns with the whole factor; 1.3–1.5×
        // a sequential solve) remain for LDLᵀ factors and trees that do not split. Both splits
        // depend on the factor and the block, never on the thread count, so results are
        // bit-identical on any pool.
        if let (FactorKind::Llt, Some(tree), SymbolicCholeskyRaw::Supernodal(sn)) =
            (self.kind, &self.symbolic.tree, self.symbolic.inner.raw())
        {
            let need = rhs.nrows() * rhs.ncols();
            let mut work = self
                .work
                .lock()
                .map(|mut w| std::mem::take(&mut *w))
                .unwrap_or_default();
            if work.len() < need {
                work.resize(need, 0.0);
            }
            tree.solve(sn, &self.values, rhs, &mut work);
            if let Ok(mut w) = self.work.lock() {
                *w = work;
            }
            return;
        }
        self.solve_blocks(rhs, self.values.len() >= SPLIT_SOLVE_MIN_VALUES);
    }

    /// Solves in two parallel halves when `split` and the block has four or more columns.
    fn solve_blocks(&self, rhs: faer::MatMut<'_, f64>, split: bool) {
        if split && rhs.ncols() >= 4 {
            let half = rhs.ncols().div_ceil(2);
            let (a, b) = rhs.split_at_col_mut(half);
            rayon::join(|| self.solve_group(a), || self.solve_group(b));
            return;
        }
        self.solve_group(rhs);
    }

    /// One sequential multi-column solve.
    fn solve_group(&self, rhs: faer::MatMut<'_, f64>) {
        let sym = &*self.symbolic.inner;
        let req = sym.solve_in_place_scratch::<f64>(rhs.ncols(), Par::Seq);
        let (kept, mut buf) = self.scratch.take(req);
        let stack = MemStack::new(&mut buf);
        match self.kind {
            FactorKind::Llt => LltRef::new(sym, &self.values).solve_in_place_with_conj(
                Conj::No,
                rhs,
                Par::Seq,
                stack,
            ),
            FactorKind::Ldlt => LdltRef::new(sym, &self.values).solve_in_place_with_conj(
                Conj::No,
                rhs,
                Par::Seq,
                stack,
            ),
        }
        self.scratch.give_back((kept, buf));
    }

    /// Overwrites every column `b` of `rhs` (#V by k) with `A⁻¹ b`. From 1M factor values a
    /// Cholesky factor is solved in two halves of its elimination tree side by side (other
    /// factors: a block of four or more columns in two column halves); the halves depend only on
    /// the factor and the block, so the result is bit-identical on any thread count.
    /// Panics if `rhs.n_rows() != n` (a caller bug).
    pub fn solve_in_place(&self, rhs: &mut Block) {
        assert_eq!(
            rhs.n_rows(),
            self.n(),
            "right-hand side has {} rows, the factorization {}",
            rhs.n_rows(),
            self.n()
        );
        self.solve_mat_in_place(rhs.mat_mut());
    }
}

/// Builds `A = L − σM` (#V by #V CSR, sorted, full symmetric storage) on the union of the
/// patterns of `L` and `M`; the diagonal is always stored, so two shifts give the same pattern and
/// can share one [`Symbolic`].
pub fn shifted(
    l: CsMatView<'_, f64>,
    mass: &Mass<'_>,
    sigma: f64,
) -> Result<CsMat<f64>, EigenError> {
    let l = Csr::new(l.view(), "L")?;
    let m = definite_mass(mass, l.n)?;
    Ok(shifted_csr(&l, &m, sigma))
}

/// The validated mass for [`shifted`] and [`Factorization::of_shifted`], a sparse one checked
/// positive definite as the solvers check it: by its Cholesky factorization, whose factor is not
/// needed here (only the solvers' `M⁻¹`-norm uses it), so it is dropped.
fn definite_mass<'a>(mass: &Mass<'a>, n: usize) -> Result<MassMatrix<'a>, EigenError> {
    let m = MassMatrix::new(mass, n)?;
    if let MassMatrix::Sparse(c) = &m {
        Factorization::of_mass(c)?;
    }
    Ok(m)
}

/// [`shifted`] of a validated `L` and mass.
fn shifted_csr(l: &Csr<'_>, m: &MassMatrix<'_>, sigma: f64) -> CsMat<f64> {
    let n = l.n;
    let mut indptr = Vec::with_capacity(n + 1);
    let mut indices = Vec::with_capacity(l.indices.len() + n);
    let mut data = Vec::with_capacity(l.indices.len() + n);
    indptr.push(0);
    for r in 0..n {
        let (lc, lv) = l.row(r);
        let (mc, mv, scale): (&[usize], &[f64], f64) = match m {
            MassMatrix::Identity(_) | MassMatrix::Diagonal(_) => (&[], &[], 0.0),
            MassMatrix::Sparse(c) => {
                let (c, v) = c.row(r);
                (c, v, 1.0)
            }
        };
        let diag_m = match m {
            MassMatrix::Identity(_) => 1.0,
            MassMatrix::Diagonal(d) => d[r],
            MassMatrix::Sparse(_) => 0.0,
        };
        // Merge the two sorted rows plus the diagonal position.
        let (mut i, mut j) = (0, 0);
        let mut diag_done = false;
        loop {
            let next_l = lc.get(i).copied().unwrap_or(usize::MAX);
            let next_m = mc.get(j).copied().unwrap_or(usize::MAX);
            let mut c = next_l.min(next_m);
            if !diag_done && r <= c {
                c = r;
            }
            if c == usize::MAX {
                break;
            }
            let mut v = 0.0;
            if next_l == c {
                v += lv[i];
                i += 1;
            }
            if next_m == c {
                v -= sigma * scale * mv[j];
                j += 1;
            }
            if c == r {
                v -= sigma * diag_m;
                diag_done = true;
            }
            indices.push(c);
            data.push(v);
        }
        indptr.push(indices.len());
    }
    CsMat::new((n, n), indptr, indices, data)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(n: usize) -> CsMat<f64> {
        let mut tri = sprs::TriMat::new((n, n));
        for i in 0..n - 1 {
            tri.add_triplet(i, i + 1, -1.0);
            tri.add_triplet(i + 1, i, -1.0);
            tri.add_triplet(i, i, 1.0);
            tri.add_triplet(i + 1, i + 1, 1.0);
        }
        tri.to_csr()
    }

    #[test]
    fn shifted_adds_diagonal_and_solves() {
        let l = path(6);
        let m = vec![2.0; 6];
        let a = shifted(l.view(), &Mass::Diagonal(&m), -0.5).unwrap();
        assert_eq!(a.nnz(), l.nnz());
        for i in 0..6 {
            assert_eq!(
                a.get(i, i).copied().unwrap(),
                l.get(i, i).copied().unwrap() + 1.0
            );
        }
        let sym = Symbolic::analyze(a.view()).unwrap();
        let f = Factorization::new(&sym, a.view()).unwrap();
        let x: Vec<f64> = (0..6).map(|i| (i as f64).sin() + 0.3).collect();
        let mut b = Block::zeros(6, 1);
        Csr::new(a.view(), "a").unwrap().mul_vec(&x, b.col_mut(0));
        f.solve_in_place(&mut b);
        for i in 0..6 {
            assert!((b.col(0)[i] - x[i]).abs() < 1e-13);
        }
    }

    #[test]
    fn of_shifted_is_the_three_step_factorization() {
        let l = path(30);
        let m: Vec<f64> = (0..30).map(|i| 1.0 + 0.1 * i as f64).collect();
        for sigma in [-0.4, 0.7] {
            let mass = Mass::Diagonal(&m);
            let a = shifted(l.view(), &mass, sigma).unwrap();
            let sym = Symbolic::analyze(a.view()).unwrap();
            let three = Factorization::new_with_fallback(&sym, a.view()).unwrap();
            let one = Factorization::of_shifted(l.view(), &mass, sigma).unwrap();
            assert_eq!(one.kind(), three.kind());
            assert_eq!(one.values, three.values);
        }
        // L is still checked: an asymmetric entry and a non-finite shift are refused.
        let mut bad = path(4);
        *bad.get_mut(0, 1).unwrap() = -2.0;
        assert!(matches!(
            Factorization::of_shifted(bad.view(), &Mass::Identity, -0.1),
            Err(EigenError::InvalidInput(_))
        ));
        assert!(matches!(
            Factorization::of_shifted(path(4).view(), &Mass::Identity, f64::NAN),
            Err(EigenError::InvalidInput(_))
        ));
    }

    #[test]
    fn an_indefinite_sparse_mass_is_refused_by_shifted_and_the_solvers() {
        // The path Laplacian is singular, so as a mass it is not positive definite; `shifted`
        // and the solvers must say so, whichever module holds the check.
        let l = path(5);
        let not_definite = path(5);
        let mass = Mass::Sparse(not_definite.view());
        let is_mass_error = |r: Result<(), EigenError>| {
            matches!(r, Err(EigenError::Factorization { ref reason, .. })
                if reason.starts_with("the sparse mass is not positive definite"))
        };
        assert!(is_mass_error(shifted(l.view(), &mass, -0.1).map(drop)));
        assert!(is_mass_error(
            Factorization::of_shifted(l.view(), &mass, -0.1).map(drop)
        ));
        assert!(is_mass_error(
            crate::lanczos(l.view(), &mass, 2, &crate::LanczosConfig::default()).map(drop)
        ));
    }

    #[test]
    fn indefinite_reports_pivot_and_ldlt_works() {
        let l = path(5);
        let a = shifted(l.view(), &Mass::Identity, 0.7).unwrap();
        let sym = Symbolic::analyze(a.view()).unwrap();
        match Factorization::new(&sym, a.view()) {
            Err(EigenError::Factorization { pivot: Some(p), .. }) => assert!(p < 5),
            other => panic!("expected a factorization error with a pivot, got {other:?}"),
        }
        let f = Factorization::new_with_fallback(&sym, a.view()).unwrap();
        assert_eq!(f.kind(), FactorKind::Ldlt);
        let x = vec![1.0, -2.0, 0.5, 3.0, 1.5];
        let mut b = Block::zeros(5, 1);
        Csr::new(a.view(), "a").unwrap().mul_vec(&x, b.col_mut(0));
        f.solve_in_place(&mut b);
        for i in 0..5 {
            assert!((b.col(0)[i] - x[i]).abs() < 1e-10);
        }
    }

    #[test]
    fn block_solve_in_two_halves_is_exact_and_reuses_workspaces() {
        let n = 40;
        let l = path(n);
        let m: Vec<f64> = (0..n).map(|i| 1.0 + (i % 3) as f64).collect();
        let a = shifted(l.view(), &Mass::Diagonal(&m), -0.25).unwrap();
        let sym = Symbolic::analyze(a.view()).unwrap();
        let f = Factorization::new(&sym, a.view()).unwrap();
        let csr = Csr::new(a.view(), "a").unwrap();
        // Seven columns: split 4 + 3; solving twice must reuse the kept workspaces.
        for round in 0..2 {
            let xs: Vec<Vec<f64>> = (0..7)
                .map(|j| {
                    (0..n)
                        .map(|i| ((i * (j + 2) + round) as f64).cos())
                        .collect()
                })
                .collect();
            let mut b = Block::zeros(n, 7);
            for (j, x) in xs.iter().enumerate() {
                csr.mul_vec(x, b.col_mut(j));
            }
            // The halves are used for large factors only; force them here.
            f.solve_blocks(b.mat_mut(), true);
            for (j, x) in xs.iter().enumerate() {
                for i in 0..n {
                    assert!((b.col(j)[i] - x[i]).abs() < 1e-12, "column {j}, row {i}");
                }
            }
        }
        let kept = f.scratch.0.lock().map(|v| v.len()).unwrap_or(0);
        assert!((1..=2).contains(&kept), "{kept} workspaces kept");
    }

    #[test]
    fn nested_dissection_solves_exactly_with_fill_close_to_amd() {
        // A 160 x 150 grid Laplacian + 0.1 I: large enough for several dissection levels.
        let (nx, ny) = (160usize, 150usize);
        let n = nx * ny;
        let mut tri = sprs::TriMat::new((n, n));
        for y in 0..ny {
            for x in 0..nx {
                let i = y * nx + x;
                tri.add_triplet(i, i, 0.1);
                for (dx, dy) in [(1usize, 0usize), (0, 1)] {
                    if x + dx < nx && y + dy < ny {
                        let j = (y + dy) * nx + x + dx;
                        tri.add_triplet(i, j, -1.0);
                        tri.add_triplet(j, i, -1.0);
                        tri.add_triplet(i, i, 1.0);
                        tri.add_triplet(j, j, 1.0);
                    }
                }
            }
        }
        let a: CsMat<f64> = tri.to_csr();
        let amd = Symbolic::analyze_with(a.view(), FillOrdering::Amd).unwrap();
        let nd = Symbolic::analyze_with(a.view(), FillOrdering::NestedDissection).unwrap();
        // A broken dissection (e.g. the natural order, fill ~ n * nx = 3.8M) would be far off.
        let (fa, fnd) = (amd.factor_len() as f64, nd.factor_len() as f64);
        assert!(fnd < 1.3 * fa, "fill: nested dissection {fnd}, AMD {fa}");
        let f = Factorization::new(&nd, a.view()).unwrap();
        let csr = Csr::new(a.view(), "a").unwrap();
        let x: Vec<f64> = (0..n).map(|i| ((i * 7) as f64).sin()).collect();
        let mut b = Block::zeros(n, 1);
        csr.mul_vec(&x, b.col_mut(0));
        f.solve_in_place(&mut b);
        let err = b
            .col(0)
            .iter()
            .zip(&x)
            .map(|(u, v)| (u - v).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-10, "solve error {err}");
        // Auto keeps AMD at this size.
        let auto = Symbolic::analyze(a.view()).unwrap();
        assert_eq!(auto.factor_len(), amd.factor_len());
    }

    /// The analysis of `a` with faer's supernodal kernels forced (small test matrices would
    /// otherwise get the simplicial ones, which the tree split does not apply to).
    fn analyze_supernodal(a: &CsMat<f64>, ordering: FillOrdering) -> Symbolic {
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold:
                faer::sparse::linalg::SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let csr = Csr::new(a.view(), "a").unwrap();
        Symbolic::analyze_csr_params(&csr, ordering, params).unwrap()
    }

    /// `nx` by `ny` grid Laplacian plus `0.1 I`, as a triplet list offset by `base` rows.
    fn grid_into(tri: &mut sprs::TriMat<f64>, base: usize, nx: usize, ny: usize) {
        for y in 0..ny {
            for x in 0..nx {
                let i = base + y * nx + x;
                tri.add_triplet(i, i, 0.1);
                for (dx, dy) in [(1usize, 0usize), (0, 1)] {
                    if x + dx < nx && y + dy < ny {
                        let j = base + (y + dy) * nx + x + dx;
                        tri.add_triplet(i, j, -1.0);
                        tri.add_triplet(j, i, -1.0);
                        tri.add_triplet(i, i, 1.0);
                        tri.add_triplet(j, j, 1.0);
                    }
                }
            }
        }
    }

    #[test]
    fn tree_split_solve_matches_the_sequential_solve_on_any_pool() {
        // One grid (a tree) and two disjoint grids (a forest), under both orderings.
        let one = {
            let mut tri = sprs::TriMat::new((120 * 110, 120 * 110));
            grid_into(&mut tri, 0, 120, 110);
            tri.to_csr::<usize>()
        };
        let two = {
            let n = 90 * 80 + 70 * 100;
            let mut tri = sprs::TriMat::new((n, n));
            grid_into(&mut tri, 0, 90, 80);
            grid_into(&mut tri, 90 * 80, 70, 100);
            tri.to_csr::<usize>()
        };
        for (name, a) in [("grid", &one), ("two grids", &two)] {
            for ordering in [FillOrdering::Amd, FillOrdering::NestedDissection] {
                let mut sym = analyze_supernodal(a, ordering);
                let SymbolicCholeskyRaw::Supernodal(sn) = sym.inner.raw() else {
                    panic!("{name}: expected a supernodal factor");
                };
                let plan = TreeSolve::plan(sn, sym.inner.perm().map(|p| p.arrays().0))
                    .unwrap_or_else(|| panic!("{name} {ordering:?}: no tree split"));
                assert!(
                    plan.top_rows() < a.rows() / 4,
                    "{name}: top {}",
                    plan.top_rows()
                );
                let plain = Factorization::new(&sym, a.view()).unwrap();
                sym.tree = Some(Arc::new(plan));
                let split = Factorization::new(&sym, a.view()).unwrap();
                let n = a.rows();
                let csr = Csr::new(a.view(), "a").unwrap();
                let xs: Vec<Vec<f64>> = (0..5)
                    .map(|j| {
                        (0..n)
                            .map(|i| ((i * (j + 3)) as f64 * 0.37).sin())
                            .collect()
                    })
                    .collect();
                let mut b = Block::zeros(n, 5);
                for (j, x) in xs.iter().enumerate() {
                    csr.mul_vec(x, b.col_mut(j));
                }
                let mut reference = b.clone();
                plain.solve_group(reference.mat_mut());
                let on = |threads: usize| {
                    let pool = rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .unwrap();
                    let mut x = b.clone();
                    pool.install(|| split.solve_in_place(&mut x));
                    x
                };
                let (x1, x2) = (on(1), on(2));
                for j in 0..5 {
                    assert_eq!(x1.col(j), x2.col(j), "{name}: thread counts differ");
                    for i in 0..n {
                        let (u, r) = (x2.col(j)[i], reference.col(j)[i]);
                        assert!(
                            (u - r).abs() < 1e-10,
                            "{name} {ordering:?}: col {j} row {i}: {u} vs {r}"
                        );
                        assert!((u - xs[j][i]).abs() < 1e-8, "{name}: solution off at {i}");
                    }
                }
                // A second solve reuses the kept block; one column works alike.
                let again = on(2);
                assert_eq!(again.col(4), x2.col(4));
                let mut single = Block::zeros(n, 1);
                single.col_mut(0).copy_from_slice(b.col(2));
                split.solve_in_place(&mut single);
                for (u, r) in single.col(0).iter().zip(reference.col(2)) {
                    assert!((u - r).abs() < 1e-10, "{name}: one-column solve");
                }
            }
        }
    }

    #[test]
    fn a_chain_has_no_tree_split() {
        // The path's elimination tree under the natural order is one chain of supernodes.
        let a = path(3000);
        let sym = analyze_supernodal(&a, FillOrdering::Amd);
        let SymbolicCholeskyRaw::Supernodal(sn) = sym.inner.raw() else {
            panic!("expected a supernodal factor");
        };
        assert!(TreeSolve::plan(sn, sym.inner.perm().map(|p| p.arrays().0)).is_none());
    }

    #[test]
    fn large_factors_get_a_tree_split_plan() {
        // The plan is an optimization that may decline (returning None), so a bug that makes it
        // decline everywhere would only show as lost speed: check that default analyses of a
        // mesh-like matrix above the threshold get one, under both orderings.
        let (nx, ny) = (330, 300);
        let mut tri = sprs::TriMat::new((nx * ny, nx * ny));
        grid_into(&mut tri, 0, nx, ny);
        let a: CsMat<f64> = tri.to_csr();
        for ordering in [FillOrdering::Amd, FillOrdering::NestedDissection] {
            let sym = Symbolic::analyze_with(a.view(), ordering).unwrap();
            assert!(sym.is_supernodal() && sym.factor_len() >= SPLIT_SOLVE_MIN_VALUES);
            let plan = sym.tree.as_ref().expect("a tree-split plan");
            assert!(
                plan.top_rows() < nx * ny / 20,
                "{ordering:?}: top {}",
                plan.top_rows()
            );
        }
    }
}
