//! Subspace (block inverse) iteration with Rayleigh–Ritz and locking, seeded by a caller-supplied
//! block — the refinement step of a multiresolution eigensolve: eigenvectors computed on a coarse
//! mesh and prolongated to the fine one are already close, so a few block solves with one
//! factorization of the fine `L − σM` finish the job.
//!
//! Iteration: `Y ← (L − σM)⁻¹ M X_active`, M-orthonormalize `Y` against the locked vectors and
//! itself, Rayleigh–Ritz with `L` on `Y`, lock the leading pairs whose residual meets the
//! tolerance. Eigenvector `i` converges like `((λ_i − σ)/(λ_{p+1} − σ))^k` for a block of `p`
//! vectors, which is why guard vectors (`p > nev`) pay off.
//!
//! References: H. Rutishauser, "Simultaneous iteration method for symmetric matrices", Numer.
//! Math. 16 (1970); Y. Saad, *Numerical Methods for Large Eigenvalue Problems*, 2nd ed. (SIAM
//! 2011), ch. 5 (subspace iteration, locking); K.-J. Bathe, E. L. Wilson, "Large eigenvalue
//! problems in dynamic analysis", J. Eng. Mech. 98 (1972) — the generalized (`L`, `M`) form;
//! A. V. Knyazev, "Toward the optimal preconditioned eigensolver: LOBPCG", SIAM J. Sci. Comput.
//! 23 (2001) — the accelerated search space `[X, T X, X_previous]`.

use crate::factor::Factorization;
use crate::linalg::{col_m_norms, mass_mul, orth_against, orthonormalize_block, svqb_against};
use crate::residual::{check_block, count_accepted, finalize, rounding_floor};
use crate::sparse::{Csr, Mass, MassOp};
use crate::{Block, EigenError, Eigenpairs, SolveStats};
use faer::Mat;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sprs::CsMatView;

/// Options of [`subspace_iteration`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct SubspaceConfig {
    /// Residual tolerance (see [`crate::residuals`]); default `1e-10`.
    pub tol: f64,
    /// Block inverse-iteration steps before giving up with [`EigenError::NotConverged`];
    /// default `50`.
    pub max_iterations: usize,
    /// Seed of the random vectors that replace linearly dependent columns; default `0x5eed`.
    pub seed: u64,
    /// Rayleigh–Ritz over `[X, (L − σM)⁻¹ M X, X_previous]` (3p vectors, the LOBPCG search space
    /// with the shift-invert operator as preconditioner) instead of the new block alone. Same
    /// number of solves per step, fewer steps; after the first step that fails to halve the
    /// residual the iteration continues with plain steps. Default `true`.
    pub accelerate: bool,
}

impl Default for SubspaceConfig {
    fn default() -> Self {
        SubspaceConfig {
            tol: 1e-10,
            max_iterations: 50,
            seed: 0x5eed,
            accelerate: true,
        }
    }
}

/// Refines the `nev` smallest eigenpairs of `L x = λ M x` from a start block `x0` (#V by p,
/// `nev ≤ p ≤ #V`; the `p − nev` extra columns are guard vectors that speed convergence) by block
/// inverse iteration with `factorization` of `A = L − σM` (σ below the wanted eigenvalues; the
/// caller factors once and may reuse it).
///
/// Returns the `nev` pairs ascending; `stats.iterations` counts block solves and
/// `stats.residual_history[k]` is the largest residual among the wanted pairs after step `k`
/// (entry 0: Rayleigh–Ritz of `x0` itself, so an exact start needs zero solves).
/// [`EigenError::NotConverged`] carries the partial result when `max_iterations` is reached.
pub fn subspace_iteration(
    l: CsMatView<'_, f64>,
    mass: &Mass<'_>,
    factorization: &Factorization,
    x0: &Block,
    nev: usize,
    config: &SubspaceConfig,
) -> Result<Eigenpairs, EigenError> {
    let l = Csr::new(l, "L")?;
    let n = l.n;
    let m = MassOp::new(mass, n)?;
    let p = x0.n_cols();
    check_block(x0, n, p)?;
    crate::lanczos::check_nev(nev, n)?;
    if nev > p {
        return Err(EigenError::DimensionMismatch {
            what: "start block columns (must be at least nev)",
            expected: nev,
            found: p,
        });
    }
    if factorization.n() != n {
        return Err(EigenError::DimensionMismatch {
            what: "factorization dimension",
            expected: n,
            found: factorization.n(),
        });
    }
    if x0.as_slice().iter().any(|v| !v.is_finite()) {
        return Err(EigenError::InvalidInput(
            "start block has non-finite entries".into(),
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut stats = SolveStats {
        residual_floor: rounding_floor(&l, &m),
        ..SolveStats::default()
    };
    let floor = stats.residual_floor;

    // M-orthonormalize the start block and take its Ritz pairs.
    let mut q = Mat::<f64>::zeros(n, p);
    q.as_mut().copy_from(x0.mat());
    let empty = Mat::<f64>::zeros(n, 0);
    let norms0 = col_m_norms(&m, q.as_ref());
    orthonormalize_block(&m, empty.as_ref(), &mut q, &norms0, &mut rng);
    let (mut vals, mut x, mut res) = finalize(&l, &m, q.as_ref(), p);
    stats.residual_history.push(max_wanted(&res, nev));
    let mut prev: Option<Mat<f64>> = None;
    let mut prev_locked = 0;
    // The enlarged search space holds nearly parallel directions; once the residual is down to
    // the accuracy of the solves (about ε·κ(L − σM)), it stops helping and its rounding can
    // stall the residual, so a step that fails to halve the residual switches to plain steps.
    let mut stalled = false;

    loop {
        let locked = count_accepted(&res, &vals, config.tol, floor);
        if locked >= nev {
            break;
        }
        if stats.iterations >= config.max_iterations {
            let partial = pack(&vals, &x, &res, nev, config.tol, stats);
            return Err(EigenError::NotConverged {
                nev,
                n_converged: partial.n_converged,
                max_residual: max_wanted(&partial.residuals, nev),
                partial: Box::new(partial),
            });
        }
        if locked != prev_locked {
            // Newly locked columns: the previous iterate no longer matches the active set.
            prev = None;
            prev_locked = locked;
        }
        // Inverse iteration on the active (unlocked) columns only.
        let xl = x.mat();
        let locked_part = xl.subcols(0, locked);
        let mut y = mass_mul(&m, xl.subcols(locked, p - locked));
        factorization.solve_mat_in_place(y.as_mut());
        stats.iterations += 1;
        stats.block_solves += 1;
        stats.operator_applications += p - locked;
        let active = p - locked;
        let accelerate = config.accelerate && !stalled;
        let search = if accelerate {
            // [X_active, Y, X_previous]: the Ritz vectors over this space are at least as good
            // as over Y alone, and the previous iterate adds CG-like momentum (Knyazev 2001).
            // X_active is already M-orthonormal (and orthogonal to the locked vectors), so only
            // the new part [Y, X_previous] is orthogonalized, as one block.
            let extra = prev.as_ref().map_or(0, |b| b.ncols());
            let mut rest = Mat::<f64>::zeros(n, active + extra);
            rest.as_mut().subcols_mut(0, active).copy_from(y.as_ref());
            if let Some(pb) = &prev {
                rest.as_mut()
                    .subcols_mut(active, extra)
                    .copy_from(pb.as_ref());
            }
            let against = xl.subcols(0, p);
            let norms0 = col_m_norms(&m, rest.as_ref());
            let rest = svqb_against(&m, against, rest, &norms0);
            let mut s = Mat::<f64>::zeros(n, active + rest.ncols());
            s.as_mut()
                .subcols_mut(0, active)
                .copy_from(xl.subcols(locked, active));
            s.as_mut()
                .subcols_mut(active, rest.ncols())
                .copy_from(rest.as_ref());
            s
        } else {
            let norms0 = col_m_norms(&m, y.as_ref());
            orth_against(&m, locked_part, y.as_mut());
            orthonormalize_block(&m, locked_part, &mut y, &norms0, &mut rng);
            y
        };
        let (av, ax, ar) = finalize(&l, &m, search.as_ref(), active);
        if accelerate {
            prev = Some(xl.subcols(locked, active).to_owned());
        }

        // Merge locked and new active pairs, ascending by eigenvalue.
        let mut all: Vec<(f64, f64, Vec<f64>)> = Vec::with_capacity(p);
        for j in 0..locked {
            all.push((vals[j], res[j], x.col(j).to_vec()));
        }
        for j in 0..ax.n_cols() {
            all.push((av[j], ar[j], ax.col(j).to_vec()));
        }
        all.sort_by(|a, b| a.0.total_cmp(&b.0));
        vals = all.iter().map(|t| t.0).collect();
        res = all.iter().map(|t| t.1).collect();
        let cols: Vec<Vec<f64>> = all.into_iter().map(|t| t.2).collect();
        x = Block::from_columns(n, &cols).expect("columns of length n");
        let now = max_wanted(&res, nev);
        let before = stats
            .residual_history
            .last()
            .copied()
            .unwrap_or(f64::INFINITY);
        if accelerate && now > 0.5 * before {
            stalled = true;
        }
        stats.residual_history.push(now);
    }
    Ok(pack(&vals, &x, &res, nev, config.tol, stats))
}

fn max_wanted(res: &[f64], nev: usize) -> f64 {
    res.iter().take(nev).fold(0.0f64, |a, &r| a.max(r))
}

fn pack(
    vals: &[f64],
    x: &Block,
    res: &[f64],
    nev: usize,
    tol: f64,
    stats: SolveStats,
) -> Eigenpairs {
    Eigenpairs {
        eigenvalues: vals[..nev].to_vec(),
        eigenvectors: x.columns(0, nev),
        residuals: res[..nev].to_vec(),
        n_converged: count_accepted(&res[..nev], &vals[..nev], tol, stats.residual_floor),
        stats,
    }
}
