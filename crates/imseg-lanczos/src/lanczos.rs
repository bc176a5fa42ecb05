//! Shift-invert block Lanczos with full reorthogonalization and thick (Krylov–Schur) restart
//! for the lowest eigenpairs of `L x = λ M x`.
//!
//! The operator is `T = (L − σM)⁻¹ M`, self-adjoint in the M-inner product; its largest
//! eigenvalues `θ = 1/(λ − σ)` belong to the eigenvalues λ closest to σ from above, i.e. the
//! smallest ones when σ lies below the spectrum.
//!
//! References:
//! - G. H. Golub, R. Underwood, "The block Lanczos method for computing eigenvalues" (1977).
//! - G. W. Stewart, "A Krylov–Schur algorithm for large eigenproblems", SIAM J. Matrix Anal.
//!   Appl. 23 (2001) — the restart: keep the wanted Ritz vectors and the residual block.
//! - K. Wu, H. Simon, "Thick-restart Lanczos method for large symmetric eigenvalue problems",
//!   SIAM J. Matrix Anal. Appl. 22 (2000).
//! - R. G. Grimes, J. G. Lewis, H. D. Simon, "A shifted block Lanczos algorithm for solving
//!   sparse symmetric generalized eigenproblems", SIAM J. Matrix Anal. Appl. 15 (1994) — the
//!   M-inner product and the shift-invert transformation.
//!
//! Multiplicities: a block Krylov space started from `b` vectors contains at most `b`
//! independent eigenvectors of any one eigenvalue (in exact arithmetic). So when a converged
//! cluster of equal eigenvalues is at least as large as the block, the solver runs a deflation
//! check: it restarts from the converged vectors plus a fresh random block, fills the basis once,
//! and repeats until a round finds nothing new. Clusters smaller than the block are complete.

use crate::factor::Factorization;
use crate::linalg::{
    col_m_norms, mass_mul, nn, orth_against, orthonormalize_block, random_vec, sym_eig,
};
use crate::mass::MassOp;
use crate::residual::{count_accepted, finalize, rounding_floor};
use crate::sparse::{Csr, Mass};
use crate::{EigenError, Eigenpairs, SolveStats};
use faer::{Mat, MatRef};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sprs::CsMatView;
use std::time::Instant;

/// How the shift σ of `A = L − σM` is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shift {
    /// `σ = −10⁻² · tr(L) / (#V · tr(M))`, a small negative number on the scale of the lowest
    /// nonzero eigenvalues. Why: `tr(L)/tr(M)` is the mean eigenvalue; dividing by #V gives the
    /// mean eigenvalue spacing (for a 2D mesh with Weyl's law `λ_k ≈ 4πk/area` it is about
    /// `λ₁/4`; on the unit sphere σ ≈ −0.003), so the shift stays well below λ₂ without making
    /// `A` nearly singular. When the Cholesky factorization fails (L indefinite), σ is multiplied
    /// by 10, up to 6 times. A nonpositive trace falls back to `σ = −10⁻²`.
    Auto,
    /// A fixed shift. If `L − σM` is not positive definite, `LDLᵀ` is used and the solver
    /// returns the `nev` eigenvalues above σ closest to it.
    Value(f64),
}

/// Options of [`lanczos`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct LanczosConfig {
    /// Residual tolerance (see [`crate::residuals`]); default `1e-10`.
    pub tol: f64,
    /// Block size `b`: vectors per Krylov step; default `8`. A block Krylov method separates up to
    /// `b` copies of an eigenvalue directly; larger multiplicities are completed by the deflation
    /// check (tested with `b = 2` against multiplicity 5). 8 covers the exact multiplicities of
    /// meshes with icosahedral symmetry (irreducible representations of dimension ≤ 5) and square
    /// grids (2 or 4), and a multi-column solve of 8 costs far less than 8 single solves.
    pub block_size: usize,
    /// Maximum basis size (vectors held besides the residual block); `0` = automatic:
    /// `nev + b + max(nev, 3b)`.
    pub max_basis: usize,
    /// Thick restarts before giving up with [`EigenError::NotConverged`]; default `100`.
    pub max_restarts: usize,
    /// The shift; default [`Shift::Auto`].
    pub shift: Shift,
    /// Seed of the ChaCha8 random start block; default `0x5eed`.
    pub seed: u64,
    /// Run the multiplicity (deflation) check when a converged cluster is as large as the block;
    /// default `true`.
    pub deflation_check: bool,
}

impl Default for LanczosConfig {
    fn default() -> Self {
        LanczosConfig {
            tol: 1e-10,
            block_size: 8,
            max_basis: 0,
            max_restarts: 100,
            shift: Shift::Auto,
            seed: 0x5eed,
            deflation_check: true,
        }
    }
}

/// The `nev` smallest eigenpairs of `L x = λ M x` (`l` #V by #V CSR, sorted indices, full
/// symmetric storage; `mass` SPD), by shift-invert block Lanczos.
///
/// Factorizes `L − σM` once (σ from `config.shift`). Small problems, where the Krylov basis
/// would not fit (#V < basis + 2 blocks), are solved densely. Errors:
/// [`EigenError::TooManyRequested`] for `nev > #V`, [`EigenError::Factorization`] when no
/// factorization succeeds, [`EigenError::NotConverged`] (with the partial result) when
/// `max_restarts` is exhausted.
pub fn lanczos(
    l: CsMatView<'_, f64>,
    mass: &Mass<'_>,
    nev: usize,
    config: &LanczosConfig,
) -> Result<Eigenpairs, EigenError> {
    let lc = Csr::new(l.view(), "L")?;
    let n = lc.n;
    check_nev(nev, n)?;
    let m = MassOp::new(mass, n)?;
    let sizes = Sizes::new(n, nev, config);
    if sizes.is_none() {
        return dense_fallback(&lc, &m, nev, config);
    }
    let (fact, sigma) = match config.shift {
        Shift::Value(s) => (Factorization::of_shifted_csr(&lc, &m.matrix, s, true)?, s),
        Shift::Auto => {
            let tr_l = lc.trace();
            let tr_m = m.trace();
            let mut s = -1e-2 * tr_l / (n as f64 * tr_m);
            if s.is_nan() || s >= 0.0 || s.is_infinite() {
                s = -1e-2;
            }
            let mut attempt = 0;
            loop {
                match Factorization::of_shifted_csr(&lc, &m.matrix, s, false) {
                    Ok(f) => break (f, s),
                    Err(e @ EigenError::Factorization { .. }) if attempt >= 6 => return Err(e),
                    Err(EigenError::Factorization { .. }) => {
                        attempt += 1;
                        s *= 10.0;
                    }
                    Err(e) => return Err(e),
                }
            }
        }
    };
    let mut pairs = run(&lc, &m, &fact, nev, config)?;
    pairs.stats.sigma = Some(sigma);
    Ok(pairs)
}

/// [`lanczos`] with a factorization of `A = L − σM` the caller already has (`config.shift` is
/// ignored). `l`, `mass` and `factorization` must describe the same #V.
pub fn lanczos_with_factorization(
    l: CsMatView<'_, f64>,
    mass: &Mass<'_>,
    factorization: &Factorization,
    nev: usize,
    config: &LanczosConfig,
) -> Result<Eigenpairs, EigenError> {
    let lc = Csr::new(l.view(), "L")?;
    let n = lc.n;
    check_nev(nev, n)?;
    if factorization.n() != n {
        return Err(EigenError::DimensionMismatch {
            what: "factorization dimension",
            expected: n,
            found: factorization.n(),
        });
    }
    let m = MassOp::new(mass, n)?;
    if Sizes::new(n, nev, config).is_none() {
        return dense_fallback(&lc, &m, nev, config);
    }
    run(&lc, &m, factorization, nev, config)
}

/// Problems too small for the Krylov basis: the dense solve, with convergence counted as the
/// iterative path counts it.
fn dense_fallback(
    lc: &Csr<'_>,
    m: &MassOp<'_>,
    nev: usize,
    config: &LanczosConfig,
) -> Result<Eigenpairs, EigenError> {
    let mut pairs = crate::dense::dense_pairs(lc, m, nev)?;
    pairs.stats.residual_floor = rounding_floor(lc, m);
    pairs.n_converged = count_accepted(
        &pairs.residuals,
        &pairs.eigenvalues,
        config.tol,
        pairs.stats.residual_floor,
    );
    Ok(pairs)
}

pub(crate) fn check_nev(nev: usize, n: usize) -> Result<(), EigenError> {
    if nev == 0 {
        return Err(EigenError::InvalidInput("nev must be at least 1".into()));
    }
    if nev > n {
        return Err(EigenError::TooManyRequested { nev, n });
    }
    Ok(())
}

#[derive(Clone, Copy, Debug)]
struct Sizes {
    b: usize,
    keep: usize,
    max_basis: usize,
}

impl Sizes {
    fn new(n: usize, nev: usize, c: &LanczosConfig) -> Option<Sizes> {
        let b = c.block_size.max(1);
        let keep = nev + b;
        let auto = keep + nev.max(3 * b);
        let max_basis = if c.max_basis == 0 {
            auto
        } else {
            c.max_basis.max(keep + b)
        };
        if max_basis + 2 * b > n {
            return None;
        }
        Some(Sizes { b, keep, max_basis })
    }
}

struct Deflation {
    restarts_at_start: usize,
    before: Vec<f64>,
}

fn run(
    l: &Csr<'_>,
    m: &MassOp<'_>,
    fact: &Factorization,
    nev: usize,
    config: &LanczosConfig,
) -> Result<Eigenpairs, EigenError> {
    let n = l.n;
    let Sizes { b, keep, max_basis } = Sizes::new(n, nev, config).expect("checked by the caller");
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut stats = SolveStats::default();

    let mut v = Mat::<f64>::zeros(n, max_basis + b);
    let mut h = Mat::<f64>::zeros(max_basis + b, max_basis + b);
    let mut nb = 0usize; // columns of v in use
    let mut p = random_block(&mut rng, m, v.as_ref().subcols(0, 0), n, b);
    let mut tol_int = config.tol;
    stats.residual_floor = rounding_floor(l, m);
    let floor = stats.residual_floor;
    // Explicit checks that failed without halving the worst excess over the tolerance.
    let mut stagnant_checks = 0usize;
    let mut best_excess = f64::INFINITY;
    let mut deflation: Option<Deflation> = None;
    // The eigendecomposition of H from the last convergence check, while H is unchanged.
    let mut last_eig: Option<(Vec<f64>, Mat<f64>)> = None;

    loop {
        let w = p.ncols();
        if nb + w > max_basis {
            // Thick restart: keep the `keep` Ritz vectors of largest θ.
            if stats.restarts >= config.max_restarts {
                return not_converged(l, m, &v, &h, nb, nev, config, stats);
            }
            stats.restarts += 1;
            let (theta, s) = match last_eig.take() {
                Some(eig) => eig,
                None => sym_eig(h.as_ref().submatrix(0, 0, nb, nb)),
            };
            let k = keep.min(nb);
            let sk = top_columns(&s, k);
            let vk = nn(v.as_ref().subcols(0, nb), sk.as_ref());
            v.as_mut().subcols_mut(0, k).copy_from(vk.as_ref());
            h.fill(0.0);
            for i in 0..k {
                h[(i, i)] = theta[nb - 1 - i];
            }
            // The old coupling Pᵀ M T V is not needed: expanding P computes its column of H
            // explicitly, and the next coupling involves only the new residual block.
            nb = k;
        }

        // Expansion: W = T P, orthogonalized against [V, P]. It changes H, so a kept
        // eigendecomposition no longer applies.
        last_eig = None;
        v.as_mut().subcols_mut(nb, w).copy_from(p.as_ref());
        let mut wblk = mass_mul(m, p.as_ref());
        let t = Instant::now();
        fact.solve_mat_in_place(wblk.as_mut());
        stats.solve_seconds += t.elapsed().as_secs_f64();
        stats.operator_applications += w;
        stats.block_solves += 1;
        stats.iterations += 1;
        let norms0 = col_m_norms(m, wblk.as_ref());
        let basis = v.as_ref().subcols(0, nb + w);
        let c = orth_against(m, basis, wblk.as_mut());
        for j in 0..w {
            for i in 0..nb + w {
                h[(i, nb + j)] = c[(i, j)];
                h[(nb + j, i)] = c[(i, j)];
            }
        }
        let (r, _) = orthonormalize_block(m, basis, &mut wblk, &norms0, &mut rng);
        nb += w;
        let mut g = Mat::<f64>::zeros(w, nb); // coupling Pᵀ M T V
        g.as_mut()
            .submatrix_mut(0, nb - w, w, w)
            .copy_from(r.as_ref());
        p = wblk;

        // Convergence is checked once per restart cycle, when the basis is full (as ARPACK
        // does), and the restart reuses that check's eigendecomposition of H.
        if nb < nev || nb + p.ncols() <= max_basis {
            continue;
        }
        // Convergence estimates for the nev largest θ: ‖T y − θ y‖_M = ‖G s‖.
        let (theta, s) = sym_eig(h.as_ref().submatrix(0, 0, nb, nb));
        last_eig = Some((theta.clone(), s.clone()));
        let sk = top_columns(&s, nev);
        let gs = nn(g.as_ref(), sk.as_ref());
        let mut worst = 0.0f64;
        for j in 0..nev {
            let t = theta[nb - 1 - j];
            let est = (0..gs.nrows())
                .map(|i| gs[(i, j)] * gs[(i, j)])
                .sum::<f64>()
                .sqrt()
                / t.abs().max(f64::MIN_POSITIVE);
            worst = worst.max(est);
        }
        stats.residual_history.push(worst);
        if worst > tol_int {
            continue;
        }
        if let Some(d) = &deflation {
            if stats.restarts <= d.restarts_at_start {
                continue; // The check round has not filled its basis yet.
            }
        }
        let x = nn(v.as_ref().subcols(0, nb), sk.as_ref());
        let (vals, block, res) = finalize(l, m, x.as_ref(), x.ncols());
        let excess = res
            .iter()
            .zip(&vals)
            .map(|(&r, &lam)| r / config.tol.max(floor / (lam.abs() + 1.0)))
            .fold(0.0f64, f64::max);
        if excess > 1.0 {
            if excess < 0.5 * best_excess {
                best_excess = excess;
                stagnant_checks = 0;
            } else {
                stagnant_checks += 1;
                if stagnant_checks >= 4 {
                    // The residuals stopped improving: report instead of spinning to the cap.
                    return not_converged(l, m, &v, &h, nb, nev, config, stats);
                }
            }
            // The estimate is optimistic (it measures T's residual, not L's): tighten it.
            tol_int = (tol_int * 0.1).max(1e-15);
            continue;
        }
        let needs_check = config.deflation_check && largest_cluster(&vals) >= b;
        let unchanged = deflation
            .as_ref()
            .is_some_and(|d| same_values(&d.before, &vals, config.tol));
        if !needs_check || unchanged {
            let n_converged = res.len();
            return Ok(Eigenpairs {
                eigenvalues: vals,
                eigenvectors: block,
                residuals: res,
                n_converged,
                stats,
            });
        }
        // Deflation check: keep the converged vectors, drop the (negligible) coupling, and
        // continue from a fresh random block M-orthogonal to them.
        stats.deflation_checks += 1;
        last_eig = None;
        v.as_mut().subcols_mut(0, nev).copy_from(x.as_ref());
        h.fill(0.0);
        for i in 0..nev {
            h[(i, i)] = theta[nb - 1 - i];
        }
        nb = nev;
        p = random_block(&mut rng, m, v.as_ref().subcols(0, nb), n, b);
        deflation = Some(Deflation {
            restarts_at_start: stats.restarts,
            before: vals,
        });
    }
}

/// Columns of `s` (eigenvectors in ascending order) for the `k` largest eigenvalues, largest first.
fn top_columns(s: &Mat<f64>, k: usize) -> Mat<f64> {
    let nb = s.ncols();
    let mut out = Mat::<f64>::zeros(s.nrows(), k);
    for j in 0..k {
        out.col_mut(j).copy_from(s.col(nb - 1 - j));
    }
    out
}

fn random_block(
    rng: &mut ChaCha8Rng,
    m: &MassOp<'_>,
    v: MatRef<'_, f64>,
    n: usize,
    b: usize,
) -> Mat<f64> {
    let mut p = Mat::<f64>::zeros(n, b);
    for j in 0..b {
        random_vec(rng, n, p.col_as_slice_mut(j));
    }
    let norms0 = col_m_norms(m, p.as_ref());
    orth_against(m, v, p.as_mut());
    orthonormalize_block(m, v, &mut p, &norms0, rng);
    p
}

/// Size of the largest run of eigenvalues (ascending) equal to within `1e-6` relative.
fn largest_cluster(vals: &[f64]) -> usize {
    let scale = vals.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut best = 1;
    let mut run = 1;
    for i in 1..vals.len() {
        let gap = (vals[i] - vals[i - 1]).abs();
        if gap <= 1e-6 * (vals[i].abs() + vals[i - 1].abs()) * 0.5 + 1e-9 * scale {
            run += 1;
        } else {
            run = 1;
        }
        best = best.max(run);
    }
    best
}

fn same_values(a: &[f64], b: &[f64], tol: f64) -> bool {
    let tol = tol.max(1e-12) * 100.0;
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * (x.abs() + 1.0))
}

#[allow(clippy::too_many_arguments)]
fn not_converged(
    l: &Csr<'_>,
    m: &MassOp<'_>,
    v: &Mat<f64>,
    h: &Mat<f64>,
    nb: usize,
    nev: usize,
    config: &LanczosConfig,
    stats: SolveStats,
) -> Result<Eigenpairs, EigenError> {
    let (_, s) = sym_eig(h.as_ref().submatrix(0, 0, nb, nb));
    let k = nev.min(nb);
    let sk = top_columns(&s, k);
    let x = nn(v.as_ref().subcols(0, nb), sk.as_ref());
    let (vals, block, res) = finalize(l, m, x.as_ref(), x.ncols());
    let n_converged = count_accepted(&res, &vals, config.tol, stats.residual_floor);
    let max_residual = res.iter().fold(0.0f64, |a, &r| a.max(r));
    Err(EigenError::NotConverged {
        nev,
        n_converged,
        max_residual,
        partial: Box::new(Eigenpairs {
            eigenvalues: vals,
            eigenvectors: block,
            residuals: res,
            n_converged,
            stats,
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clusters_are_counted() {
        assert_eq!(largest_cluster(&[0.0, 1e-16, 2.0, 2.0, 2.0, 3.0]), 3);
        assert_eq!(largest_cluster(&[1.0, 2.0, 3.0]), 1);
        assert_eq!(largest_cluster(&[0.0, 0.0]), 2);
    }

    #[test]
    fn default_sizes_fit() {
        let c = LanczosConfig::default();
        let s = Sizes::new(10_000, 40, &c).unwrap();
        assert_eq!((s.b, s.keep, s.max_basis), (8, 48, 88));
        assert!(
            Sizes::new(50, 40, &c).is_none(),
            "too small for Krylov: dense path"
        );
    }
}
