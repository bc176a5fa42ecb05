//! Small dense kernels shared by the solvers: M-inner products, block Gram–Schmidt in the
//! M-inner product with random refill of rank-deficient columns, and the small symmetric
//! eigensolve of the Rayleigh–Ritz step. Everything runs sequentially (`Par::Seq`) in a fixed
//! order, so results are bit-identical on any thread count.
//!
//! Reference: L. Giraud, J. Langou, M. Rozložník, "The loss of orthogonality in the Gram–Schmidt
//! process", Comput. Math. Appl. 50 (2005) — two passes of classical Gram–Schmidt are enough.

use crate::mass::MassOp;
use crate::sparse::MassMatrix;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{ComputeEigenvectors, self_adjoint_evd, self_adjoint_evd_scratch};
use faer::linalg::matmul::matmul;
use faer::prelude::{Reborrow, ReborrowMut};
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// `Y = M X` for a dense matrix (columns contiguous).
pub(crate) fn mass_mul(mass: &MassOp<'_>, x: MatRef<'_, f64>) -> Mat<f64> {
    let mut y = Mat::<f64>::zeros(x.nrows(), x.ncols());
    for j in 0..x.ncols() {
        let xc = x
            .col(j)
            .try_as_col_major()
            .expect("contiguous column")
            .as_slice();
        mass.mul_vec(xc, y.col_as_slice_mut(j));
    }
    y
}

/// `C = Aᵀ B`.
pub(crate) fn tn(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let mut c = Mat::<f64>::zeros(a.ncols(), b.ncols());
    matmul(c.as_mut(), Accum::Replace, a.transpose(), b, 1.0, Par::Seq);
    c
}

/// `C = A B`.
pub(crate) fn nn(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let mut c = Mat::<f64>::zeros(a.nrows(), b.ncols());
    matmul(c.as_mut(), Accum::Replace, a, b, 1.0, Par::Seq);
    c
}

/// `W ← W − V (Vᵀ M W)` twice; returns the accumulated coefficients `Vᵀ M W` (m by b).
pub(crate) fn orth_against(
    mass: &MassOp<'_>,
    v: MatRef<'_, f64>,
    mut w: MatMut<'_, f64>,
) -> Mat<f64> {
    let mut total = Mat::<f64>::zeros(v.ncols(), w.ncols());
    if v.ncols() == 0 {
        return total;
    }
    for _ in 0..2 {
        let mw = mass_mul(mass, w.rb());
        let c = tn(v, mw.as_ref());
        matmul(w.rb_mut(), Accum::Add, v, c.as_ref(), -1.0, Par::Seq);
        total += &c;
    }
    total
}

/// A random vector with entries uniform in [−1, 1].
pub(crate) fn random_vec(rng: &mut ChaCha8Rng, n: usize, out: &mut [f64]) {
    debug_assert_eq!(out.len(), n);
    for o in out.iter_mut() {
        *o = rng.gen_range(-1.0..1.0);
    }
}

/// M-orthonormalizes the columns of `w` (n by b) in place among themselves (classical
/// Gram–Schmidt, two passes), so that `W_in = Q R` with the returned upper-triangular `R`
/// (b by b). The caller has already orthogonalized `w` against the basis `v`; `v` is needed here
/// only for refills.
///
/// `norms0[j]` is the M-norm of column `j` before any orthogonalization. A column whose norm
/// falls below `1e-10 · norms0[j]` carries no new direction: it is replaced by a random vector
/// M-orthogonal to `v` and the previous columns, and its diagonal entry of `R` is zero (the dropped
/// remainder is below `1e-10` of the column). Returns `R` and the number of replacements.
pub(crate) fn orthonormalize_block(
    mass: &MassOp<'_>,
    v: MatRef<'_, f64>,
    w: &mut Mat<f64>,
    norms0: &[f64],
    rng: &mut ChaCha8Rng,
) -> (Mat<f64>, usize) {
    let n = w.nrows();
    let b = w.ncols();
    if let Some(r) = cholesky_qr2(mass, w, norms0) {
        return (r, 0);
    }
    let empty = Mat::<f64>::zeros(n, 0);
    let mut r = Mat::<f64>::zeros(b, b);
    let mut refills = 0;
    for j in 0..b {
        let norm0 = norms0[j];
        let mut accepted = false;
        if norm0 > 0.0 && norm0.is_finite() {
            let before = m_norm(mass, w.as_ref().subcols(j, 1));
            for _ in 0..2 {
                let (_, cq) = orth_col(mass, empty.as_ref(), w, j);
                for i in 0..j {
                    r[(i, j)] += cq[(i, 0)];
                }
            }
            let mut nrm = m_norm(mass, w.as_ref().subcols(j, 1));
            if nrm < 0.5 * before {
                // Cancellation inside the block magnified the rounding-level components along
                // `v` relative to what is left: orthogonalize against `v` (and the block) again.
                // The coefficients along `v` are rounding noise and stay out of the relation.
                for _ in 0..2 {
                    let (_, cq) = orth_col(mass, v, w, j);
                    for i in 0..j {
                        r[(i, j)] += cq[(i, 0)];
                    }
                }
                nrm = m_norm(mass, w.as_ref().subcols(j, 1));
            }
            if nrm > 1e-10 * norm0 {
                r[(j, j)] = nrm;
                scale_col(w, j, 1.0 / nrm);
                accepted = true;
            }
        }
        if !accepted {
            refills += 1;
            loop {
                random_vec(rng, n, w.col_as_slice_mut(j));
                for _ in 0..2 {
                    orth_col(mass, v, w, j);
                }
                let nrm = m_norm(mass, w.as_ref().subcols(j, 1));
                if nrm > 0.0 && nrm.is_finite() {
                    scale_col(w, j, 1.0 / nrm);
                    break;
                }
            }
        }
    }
    (r, refills)
}

/// M-norms of the columns of `w`.
pub(crate) fn col_m_norms(mass: &MassOp<'_>, w: MatRef<'_, f64>) -> Vec<f64> {
    (0..w.ncols())
        .map(|j| m_norm(mass, w.subcols(j, 1)))
        .collect()
}

fn scale_col(w: &mut Mat<f64>, j: usize, s: f64) {
    for x in w.col_as_slice_mut(j) {
        *x *= s;
    }
}

/// `‖x‖_M` of a single column.
fn m_norm(mass: &MassOp<'_>, x: MatRef<'_, f64>) -> f64 {
    let xs = x
        .col(0)
        .try_as_col_major()
        .expect("contiguous column")
        .as_slice();
    let q = match &mass.matrix {
        MassMatrix::Identity(_) => xs.iter().map(|a| a * a).sum::<f64>(),
        MassMatrix::Diagonal(d) => xs.iter().zip(d.iter()).map(|(a, m)| a * a * m).sum::<f64>(),
        MassMatrix::Sparse(_) => {
            let mut mx = vec![0.0; xs.len()];
            mass.mul_vec(xs, &mut mx);
            xs.iter().zip(&mx).map(|(a, b)| a * b).sum::<f64>()
        }
    };
    q.max(0.0).sqrt()
}

/// One classical Gram–Schmidt pass of column `j` of `w` against `v` and columns `0..j` of `w`.
fn orth_col(
    mass: &MassOp<'_>,
    v: MatRef<'_, f64>,
    w: &mut Mat<f64>,
    j: usize,
) -> (Mat<f64>, Mat<f64>) {
    let (q, rest) = w.as_mut().split_at_col_mut(j);
    let mut wj = rest.subcols_mut(0, 1);
    let mw = mass_mul(mass, wj.rb());
    let cv = tn(v, mw.as_ref());
    let cq = tn(q.rb(), mw.as_ref());
    if v.ncols() > 0 {
        matmul(wj.rb_mut(), Accum::Add, v, cv.as_ref(), -1.0, Par::Seq);
    }
    if j > 0 {
        matmul(wj.rb_mut(), Accum::Add, q.rb(), cq.as_ref(), -1.0, Par::Seq);
    }
    (cv, cq)
}

/// Eigen-decomposition of a small symmetric matrix: eigenvalues ascending, eigenvectors as the
/// columns of the returned matrix.
pub(crate) fn sym_eig(h: MatRef<'_, f64>) -> (Vec<f64>, Mat<f64>) {
    let k = h.nrows();
    if k == 0 {
        return (Vec::new(), Mat::zeros(0, 0));
    }
    // Symmetrize explicitly: the solvers fill both triangles from rounded inner products.
    let mut hs = Mat::<f64>::zeros(k, k);
    for j in 0..k {
        for i in 0..k {
            hs[(i, j)] = 0.5 * (h[(i, j)] + h[(j, i)]);
        }
    }
    let mut s = Diag::<f64>::zeros(k);
    let mut u = Mat::<f64>::zeros(k, k);
    let req =
        self_adjoint_evd_scratch::<f64>(k, ComputeEigenvectors::Yes, Par::Seq, Default::default());
    let mut buf = MemBuffer::new(req);
    let ok = self_adjoint_evd(
        hs.as_ref(),
        s.as_mut(),
        Some(u.as_mut()),
        Par::Seq,
        MemStack::new(&mut buf),
        Default::default(),
    );
    assert!(
        ok.is_ok(),
        "dense symmetric eigensolve of a finite matrix failed"
    );
    let vals: Vec<f64> = (0..k).map(|i| s[i]).collect();
    // Sort ascending explicitly (stable), so the order never depends on the kernel.
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| vals[a].total_cmp(&vals[b]));
    let mut sorted_u = Mat::<f64>::zeros(k, k);
    let mut sorted_v = Vec::with_capacity(k);
    for (dst, &src) in order.iter().enumerate() {
        sorted_v.push(vals[src]);
        sorted_u.col_mut(dst).copy_from(u.col(src));
    }
    (sorted_v, sorted_u)
}

/// Cholesky QR twice in the M-inner product (Yamamoto et al., "Roundoff error analysis of the
/// CholeskyQR2 algorithm", ETNA 44, 2015): two Gram matrices and two triangular updates, all
/// level-3. Applies only when the block is well conditioned: every pivot must keep at least half of
/// its column's norm (no cancellation, so no rounding along the basis gets magnified) and
/// `1e-10` of its norm before orthogonalization. Otherwise `w` is left untouched and `None`
/// returned; the column-by-column path then deals with dependence and refills.
fn cholesky_qr2(mass: &MassOp<'_>, w: &mut Mat<f64>, norms0: &[f64]) -> Option<Mat<f64>> {
    let b = w.ncols();
    let mut total = Mat::<f64>::identity(b, b);
    for pass in 0..2 {
        let mw = mass_mul(mass, w.as_ref());
        let g = tn(w.as_ref(), mw.as_ref());
        let r = small_cholesky(&g)?;
        for j in 0..b {
            let col_norm = g[(j, j)].max(0.0).sqrt();
            if pass == 0 && (r[(j, j)] < 0.5 * col_norm || r[(j, j)] <= 1e-10 * norms0[j]) {
                return None;
            }
        }
        // W ← W R⁻¹ (R upper triangular), R_total ← R R_total.
        let rinv = upper_inverse(&r);
        let updated = nn(w.as_ref(), rinv.as_ref());
        w.as_mut().copy_from(updated.as_ref());
        total = nn(r.as_ref(), total.as_ref());
    }
    Some(total)
}

/// Upper-triangular `R` with `RᵀR = G`, or `None` when a pivot is not positive.
fn small_cholesky(g: &Mat<f64>) -> Option<Mat<f64>> {
    let b = g.nrows();
    let mut r = Mat::<f64>::zeros(b, b);
    for j in 0..b {
        let mut d = g[(j, j)];
        for k in 0..j {
            d -= r[(k, j)] * r[(k, j)];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let rjj = d.sqrt();
        r[(j, j)] = rjj;
        for i in j + 1..b {
            let mut s = g[(j, i)];
            for k in 0..j {
                s -= r[(k, j)] * r[(k, i)];
            }
            r[(j, i)] = s / rjj;
        }
    }
    Some(r)
}

fn upper_inverse(r: &Mat<f64>) -> Mat<f64> {
    let b = r.nrows();
    let mut inv = Mat::<f64>::zeros(b, b);
    for j in 0..b {
        inv[(j, j)] = 1.0 / r[(j, j)];
        for i in (0..j).rev() {
            let mut s = 0.0;
            for k in i + 1..=j {
                s += r[(i, k)] * inv[(k, j)];
            }
            inv[(i, j)] = -s / r[(i, i)];
        }
    }
    inv
}
