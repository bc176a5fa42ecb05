//! Tall-skinny block kernels (#V rows, a few dozen columns): Gram matrices `AᵀB` and `AᵀMB`,
//! sparse products `L·X`, `M·X`, small right-multiplications `S ← S·W`, and residual norms.
//!
//! Every kernel works on fixed chunks of [`CHUNK`] rows in parallel (rayon). The chunks do not
//! depend on the number of threads, each output entry is computed by one chunk in a fixed order,
//! and partial Gram matrices are added in chunk order, so the results are bit-identical on any
//! rayon pool. Nothing here allocates #V-sized memory: the callers own their buffers, which is
//! what keeps an iteration on a million vertices out of the page-fault handler (a fresh
//! 100 MB buffer per step costs more in zeroing and faults than the arithmetic done in it).

use crate::mass::MassOp;
use crate::sparse::{Csr, MassMatrix};
use faer::linalg::matmul::matmul;
use faer::prelude::{Reborrow, ReborrowMut};
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;
use std::cell::RefCell;

/// Rows per chunk: large enough that a chunk's small GEMM runs at full speed, small enough
/// (4096 × 45 × 8 B ≈ 1.5 MB) that a chunk of a block stays in cache across a kernel.
pub(crate) const CHUNK: usize = 4096;

fn n_chunks(n: usize) -> usize {
    n.div_ceil(CHUNK)
}

fn chunk_rows(c: usize, n: usize) -> (usize, usize) {
    let r0 = c * CHUNK;
    (r0, CHUNK.min(n - r0))
}

fn col(x: MatRef<'_, f64>, j: usize) -> &[f64] {
    x.col(j)
        .try_as_col_major()
        .expect("contiguous column")
        .as_slice()
}

/// `Σ_chunks part(r0, len)` over the row chunks of `0..n`: the parts (each `rows` by `cols`) are
/// computed in parallel and added in chunk order, so the sum does not depend on the thread count.
fn chunk_sum(
    n: usize,
    rows: usize,
    cols: usize,
    part: impl Fn(usize, usize) -> Mat<f64> + Sync,
) -> Mat<f64> {
    let parts: Vec<Mat<f64>> = (0..n_chunks(n))
        .into_par_iter()
        .map(|c| {
            let (r0, len) = chunk_rows(c, n);
            part(r0, len)
        })
        .collect();
    let mut total = Mat::<f64>::zeros(rows, cols);
    for p in parts {
        total += &p;
    }
    total
}

thread_local! {
    /// Per-thread chunk temporaries of [`m_gram`] (the weighted chunk of `B`) and of
    /// [`rotate_in_place`] (the chunk's product), kept between calls: a fresh zeroed chunk
    /// (up to 4096 × 42 values, 1.4 MB) per chunk and call was memset work (1.6 % of the CPU
    /// samples of `imseg segment` on the 134k-vertex Igea) for values overwritten anyway.
    /// Each stays allocated for its thread's life, at most [`CHUNK`] rows by the widest block.
    static WEIGHTED: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
    static PRODUCT: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on the first `len` entries of this thread's `scratch` buffer, grown if needed.
/// Their values are left over from earlier calls: `f` must overwrite what it reads. Nothing in
/// `f` may enter rayon (a task stolen meanwhile could ask for the same buffer).
fn with_scratch<R>(
    scratch: &'static std::thread::LocalKey<RefCell<Vec<f64>>>,
    len: usize,
    f: impl FnOnce(&mut [f64]) -> R,
) -> R {
    scratch.with_borrow_mut(|buf| {
        if buf.len() < len {
            buf.resize(len, 0.0);
        }
        f(&mut buf[..len])
    })
}

/// `A[r0..r0+len]ᵀ · B` for a chunk `b` of `len` rows, `p` by `q`.
fn chunk_gram(a: MatRef<'_, f64>, r0: usize, b: MatRef<'_, f64>) -> Mat<f64> {
    let mut g = Mat::<f64>::zeros(a.ncols(), b.ncols());
    matmul(
        g.as_mut(),
        Accum::Replace,
        a.subrows(r0, b.nrows()).transpose(),
        b,
        1.0,
        Par::Seq,
    );
    g
}

/// `AᵀB` for `a` (n by p) and `b` (n by q).
pub(crate) fn gram(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    debug_assert_eq!(b.nrows(), n);
    chunk_sum(n, a.ncols(), b.ncols(), |r0, len| {
        chunk_gram(a, r0, b.subrows(r0, len))
    })
}

/// `AᵀMB`. For a diagonal mass the weights are applied chunk by chunk; a sparse mass is
/// applied to all of `b` first (one #V by q temporary: the sparse mass is the rare case).
pub(crate) fn m_gram(m: &MassOp<'_>, a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    let q = b.ncols();
    match &m.matrix {
        MassMatrix::Identity(_) => gram(a, b),
        MassMatrix::Diagonal(d) => chunk_sum(n, a.ncols(), q, |r0, len| {
            with_scratch(&WEIGHTED, len * q, |buf| {
                for (j, out) in buf.chunks_exact_mut(len).enumerate() {
                    let src = &col(b, j)[r0..r0 + len];
                    for ((o, s), w) in out.iter_mut().zip(src).zip(&d[r0..]) {
                        *o = s * w;
                    }
                }
                chunk_gram(a, r0, MatRef::from_column_major_slice(buf, len, q))
            })
        }),
        MassMatrix::Sparse(_) => {
            let mut mb = Mat::<f64>::zeros(n, q);
            apply_m(m, b, mb.as_mut());
            gram(a, mb.as_ref())
        }
    }
}

/// `out = A·X` for a validated CSR matrix, four columns per pass over the matrix (so `A` is read
/// once per four vectors).
pub(crate) fn apply_csr(a: &Csr<'_>, x: MatRef<'_, f64>, out: MatMut<'_, f64>) {
    let q = x.ncols();
    debug_assert_eq!(out.ncols(), q);
    debug_assert_eq!(x.nrows(), a.n);
    if q == 0 || a.n == 0 {
        return;
    }
    out.par_row_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(c, mut o)| {
            let r0 = c * CHUNK;
            let mut j = 0;
            while j < q {
                let w = (q - j).min(4);
                let xs: [&[f64]; 4] = std::array::from_fn(|t| col(x, j + t.min(w - 1)));
                for i in 0..o.nrows() {
                    let (cols, vals) = a.row(r0 + i);
                    let mut acc = [0.0f64; 4];
                    for (&cidx, &v) in cols.iter().zip(vals) {
                        for t in 0..4 {
                            acc[t] += v * xs[t][cidx];
                        }
                    }
                    for (t, &s) in acc.iter().enumerate().take(w) {
                        o[(i, j + t)] = s;
                    }
                }
                j += w;
            }
        });
}

/// `out = M·X`.
pub(crate) fn apply_m(m: &MassOp<'_>, x: MatRef<'_, f64>, out: MatMut<'_, f64>) {
    match &m.matrix {
        MassMatrix::Sparse(c) => apply_csr(c, x, out),
        MassMatrix::Identity(_) | MassMatrix::Diagonal(_) => {
            let d = m.diagonal();
            out.par_row_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, mut o)| {
                    let r0 = c * CHUNK;
                    for j in 0..x.ncols() {
                        let src = &col(x, j)[r0..r0 + o.nrows()];
                        for (i, &s) in src.iter().enumerate() {
                            o[(i, j)] = match d {
                                Some(d) => d[r0 + i] * s,
                                None => s,
                            };
                        }
                    }
                });
        }
    }
}

/// `S[:, 0..w.ncols()] ← S·W` in place for `s` (n by q) and `w` (q by keep, keep ≤ q): each
/// chunk of rows is multiplied into a small temporary and copied back, which is safe because a
/// row of the product depends only on the same row of `S`.
pub(crate) fn rotate_in_place(s: MatMut<'_, f64>, w: MatRef<'_, f64>) {
    let keep = w.ncols();
    debug_assert!(keep <= s.ncols());
    debug_assert_eq!(w.nrows(), s.ncols());
    if keep == 0 || s.nrows() == 0 {
        return;
    }
    s.par_row_chunks_mut(CHUNK).for_each(|sc| {
        let len = sc.nrows();
        with_scratch(&PRODUCT, len * keep, |buf| {
            let mut tmp = MatMut::from_column_major_slice_mut(buf, len, keep);
            matmul(tmp.rb_mut(), Accum::Replace, sc.rb(), w, 1.0, Par::Seq);
            sc.subcols_mut(0, keep).copy_from(tmp.rb());
        });
    });
}

/// `S ← S − V·C` for `s` (n by q), `v` (n by m), `c` (m by q).
pub(crate) fn sub_mul(s: MatMut<'_, f64>, v: MatRef<'_, f64>, c: MatRef<'_, f64>) {
    if v.ncols() == 0 || s.ncols() == 0 || s.nrows() == 0 {
        return;
    }
    s.par_row_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(ci, sc)| {
            let r0 = ci * CHUNK;
            let len = sc.nrows();
            matmul(sc, Accum::Add, v.subrows(r0, len), c, -1.0, Par::Seq);
        });
}

/// `dst ← src`, chunk-parallel (a plain copy of a few hundred MB is worth two cores).
pub(crate) fn copy(dst: MatMut<'_, f64>, src: MatRef<'_, f64>) {
    dst.par_row_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(ci, mut dc)| {
            let r0 = ci * CHUNK;
            let len = dc.nrows();
            dc.copy_from(src.subrows(r0, len));
        });
}

/// `‖x_j‖_M` of every column (chunked sums, added in chunk order).
pub(crate) fn m_norms(m: &MassOp<'_>, x: MatRef<'_, f64>) -> Vec<f64> {
    let n = x.nrows();
    let q = x.ncols();
    if let MassMatrix::Sparse(_) = &m.matrix {
        let g = m_gram(m, x, x);
        return (0..q).map(|j| g[(j, j)].max(0.0).sqrt()).collect();
    }
    let d = m.diagonal();
    let tot = chunk_sum(n, 1, q, |r0, len| {
        Mat::<f64>::from_fn(1, q, |_, j| {
            let xs = &col(x, j)[r0..r0 + len];
            match d {
                Some(d) => xs.iter().zip(&d[r0..]).map(|(v, w)| v * v * w).sum(),
                None => xs.iter().map(|v| v * v).sum(),
            }
        })
    });
    (0..q).map(|j| tot[(0, j)].max(0.0).sqrt()).collect()
}

/// Partial sums per column in [`residual_sums`]: one running sum per lane breaks the
/// dependency chain of the additions (and of the divisions), so the loop vectorizes; the lanes
/// are added in a fixed order, so the result does not depend on the thread count.
const LANES: usize = 4;

/// `(Σ r_i²/m_i, Σ m_i x_i²)` with `r_i = l_i − θ m_i x_i`, over equally long slices.
fn residual_sums(xs: &[f64], ls: &[f64], ms: &[f64], theta: f64) -> (f64, f64) {
    let (mut num, mut den) = ([0.0f64; LANES], [0.0f64; LANES]);
    let mut step = |lane: usize, x: f64, l: f64, m: f64| {
        let r = l - theta * m * x;
        num[lane] += r * r / m;
        den[lane] += m * x * x;
    };
    let full = xs.len() / LANES * LANES;
    for ((x4, l4), m4) in xs[..full]
        .chunks_exact(LANES)
        .zip(ls[..full].chunks_exact(LANES))
        .zip(ms[..full].chunks_exact(LANES))
    {
        for t in 0..LANES {
            step(t, x4[t], l4[t], m4[t]);
        }
    }
    for i in full..xs.len() {
        step(i - full, xs[i], ls[i], ms[i]);
    }
    let sum = |a: [f64; LANES]| (a[0] + a[1]) + (a[2] + a[3]);
    (sum(num), sum(den))
}

/// Residuals `‖L x_j − θ_j M x_j‖_{M⁻¹} / ((|θ_j| + 1) ‖x_j‖_M)` from the columns of `x` and of
/// `lx = L·x` (see [`crate::residuals`]).
pub(crate) fn residual_norms(
    m: &MassOp<'_>,
    x: MatRef<'_, f64>,
    lx: MatRef<'_, f64>,
    theta: &[f64],
) -> Vec<f64> {
    let n = x.nrows();
    let q = x.ncols();
    let finish = |num2: f64, den2: f64, t: f64| {
        let den = (t.abs() + 1.0) * den2.max(0.0).sqrt();
        if den > 0.0 {
            num2.max(0.0).sqrt() / den
        } else {
            f64::INFINITY
        }
    };
    match &m.matrix {
        MassMatrix::Identity(_) | MassMatrix::Diagonal(_) => {
            let d = m.diagonal();
            // Per chunk: Σ r²/m (row 0) and Σ m x² (row 1) for every column.
            let ones = [1.0; CHUNK];
            let tot = chunk_sum(n, 2, q, |r0, len| {
                let mut part = Mat::<f64>::zeros(2, q);
                let ms = d.map_or(&ones[..len], |d| &d[r0..r0 + len]);
                for j in 0..q {
                    let (num, den) = residual_sums(
                        &col(x, j)[r0..r0 + len],
                        &col(lx, j)[r0..r0 + len],
                        ms,
                        theta[j],
                    );
                    part[(0, j)] = num;
                    part[(1, j)] = den;
                }
                part
            });
            (0..q)
                .map(|j| finish(tot[(0, j)], tot[(1, j)], theta[j]))
                .collect()
        }
        MassMatrix::Sparse(_) => {
            let mut mx = Mat::<f64>::zeros(n, q);
            apply_m(m, x, mx.as_mut());
            (0..q)
                .map(|j| {
                    let r: Vec<f64> = col(lx, j)
                        .iter()
                        .zip(col(mx.as_ref(), j))
                        .map(|(a, b)| a - theta[j] * b)
                        .collect();
                    let den2: f64 = col(x, j)
                        .iter()
                        .zip(col(mx.as_ref(), j))
                        .map(|(a, b)| a * b)
                        .sum();
                    let num = m.inv_norm(&r);
                    finish(num * num, den2, theta[j])
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::Mass;

    fn test_mat(n: usize, q: usize, seed: usize) -> Mat<f64> {
        Mat::from_fn(n, q, |i, j| {
            (((i * 31 + j * 17 + seed * 7) % 97) as f64 / 97.0) - 0.5
        })
    }

    #[test]
    fn gram_matches_dense_product_across_chunks() {
        let n = 3 * CHUNK + 17;
        let a = test_mat(n, 5, 1);
        let b = test_mat(n, 3, 2);
        let g = gram(a.as_ref(), b.as_ref());
        let reference = a.transpose() * &b;
        for i in 0..5 {
            for j in 0..3 {
                assert!((g[(i, j)] - reference[(i, j)]).abs() < 1e-9);
            }
        }
        let d: Vec<f64> = (0..n).map(|i| 1.0 + (i % 5) as f64).collect();
        let gm = m_gram(
            &MassOp::new(&Mass::Diagonal(&d), n).unwrap(),
            a.as_ref(),
            b.as_ref(),
        );
        let db = Mat::from_fn(n, 3, |i, j| d[i] * b[(i, j)]);
        let reference = a.transpose() * &db;
        for i in 0..5 {
            for j in 0..3 {
                assert!((gm[(i, j)] - reference[(i, j)]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn residual_norms_match_the_formula_across_chunks_and_lanes() {
        // Three chunks and a tail that is not a multiple of the lanes.
        let n = 3 * CHUNK + 7;
        let x = test_mat(n, 3, 7);
        let lx = test_mat(n, 3, 8);
        let theta = [0.5, -2.0, 30.0];
        let d: Vec<f64> = (0..n).map(|i| 0.25 + (i % 7) as f64).collect();
        for (m, w) in [
            (MassOp::new(&Mass::Diagonal(&d), n).unwrap(), d.clone()),
            (MassOp::new(&Mass::Identity, n).unwrap(), vec![1.0; n]),
        ] {
            let got = residual_norms(&m, x.as_ref(), lx.as_ref(), &theta);
            for (j, &t) in theta.iter().enumerate() {
                let (mut num, mut den) = (0.0, 0.0);
                for i in 0..n {
                    let r = lx[(i, j)] - t * w[i] * x[(i, j)];
                    num += r * r / w[i];
                    den += w[i] * x[(i, j)] * x[(i, j)];
                }
                let want = num.sqrt() / ((t.abs() + 1.0) * den.sqrt());
                assert!(
                    (got[j] - want).abs() <= 1e-12 * want,
                    "column {j}: {} against {want}",
                    got[j]
                );
            }
        }
    }

    #[test]
    fn rotate_and_sub_mul_match_dense() {
        let n = 2 * CHUNK + 5;
        let s0 = test_mat(n, 4, 3);
        let w = test_mat(4, 3, 4);
        let mut s = s0.clone();
        rotate_in_place(s.as_mut(), w.as_ref());
        let reference = &s0 * &w;
        for i in (0..n).step_by(97) {
            for j in 0..3 {
                assert!((s[(i, j)] - reference[(i, j)]).abs() < 1e-12);
            }
            assert_eq!(s[(i, 3)], s0[(i, 3)], "column beyond keep untouched");
        }
        let v = test_mat(n, 2, 5);
        let c = test_mat(2, 4, 6);
        let mut t = s0.clone();
        sub_mul(t.as_mut(), v.as_ref(), c.as_ref());
        let reference = &s0 - &v * &c;
        for i in (0..n).step_by(89) {
            for j in 0..4 {
                assert!((t[(i, j)] - reference[(i, j)]).abs() < 1e-12);
            }
        }
    }
}
