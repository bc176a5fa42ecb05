//! Full-resolution eigenvectors from the proxy's: prolongate, then refine by subspace iteration
//! (the design's "inverse-iteration solve seeded by coarse eigenvectors prolongated to the fine
//! mesh"; a two-level form of Nasikun & Hildebrandt's hierarchical subspace iteration, 2022).
//!
//! The coarse eigenvectors, carried to the fine mesh by the decimation's prolongation `P`, span
//! nearly the fine low eigenspace, so a few block inverse iterations `X ← (L − σM)⁻¹ M X` with
//! Rayleigh–Ritz converge where a cold start would need a full Krylov solve. One Cholesky
//! factorization of `L − σM` serves every iteration and, when refinement fails, the fallback.

use std::time::Instant;

use imseg_halfedge::ManifoldMesh;
use imseg_lanczos::{
    Block, EigenError, Eigenpairs, Factorization, LanczosConfig, Mass, SubspaceConfig,
    lanczos_with_factorization, subspace_iteration,
};
use imseg_laplacian::{LaplacianConfig, MassKind, mesh_operators};
use rayon::prelude::*;
use serde::Serialize;
use sprs::CsMat;

use crate::pipeline_error::PipelineError;
use crate::timing::Timings;

/// Options of [`refine`].
///
/// `Default`: tolerance `1e-6`, at most 50 iterations, guard vectors by [`default_guard`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RefineConfig {
    /// Residual tolerance of every wanted pair (see `imseg_lanczos::residuals`).
    pub tol: f64,
    /// Iteration cap of the subspace iteration before falling back to Lanczos.
    pub max_iterations: usize,
    /// Extra vectors beyond the `k` wanted ones; `None` = [`default_guard`]. More guard vectors
    /// make the convergence rate `λ_k / λ_{p+1}` better at a higher cost per iteration.
    pub guard: Option<usize>,
    /// Use the accelerated (LOBPCG-style) search space of `imseg_lanczos::subspace_iteration`:
    /// fewer iterations, each about three times wider.
    pub accelerate: bool,
    /// Solve the guard columns in every step, as the wanted ones (`imseg_lanczos::
    /// SubspaceConfig::solve_guards`); by default only the first, plain step solves them, which
    /// took 31 % and 27 % fewer column solves on Igea (134k) and the 933k armadillo at k = 10.
    pub solve_guards: bool,
}

impl Default for RefineConfig {
    fn default() -> Self {
        Self {
            tol: 1e-6,
            max_iterations: 50,
            guard: None,
            accelerate: true,
            solve_guards: false,
        }
    }
}

/// What the refinement did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefineReport {
    /// Wanted pairs.
    pub k: usize,
    /// Block width `p = k + guard` (limited by the proxy band).
    pub block: usize,
    /// The shift σ of the factorization.
    pub sigma: f64,
    /// Subspace iterations run.
    pub iterations: usize,
    /// Right-hand-side columns solved with the factorization over the whole refinement
    /// (`SolveStats::operator_applications`): `iterations × block` without locking, less when
    /// converged pairs are locked and later steps solve only the active columns. The cost
    /// measure of the refinement that does not depend on the machine.
    pub column_solves: usize,
    /// Largest residual among the wanted pairs after each iteration (entry 0: the prolongated
    /// start block).
    pub residual_history: Vec<f64>,
    /// Whether refinement failed and the result comes from shift-invert Lanczos on the full mesh.
    pub fell_back_to_lanczos: bool,
    /// Wall time of the subspace iteration's block solves, seconds (`SolveStats::
    /// solve_seconds`; the rest of the stage is the dense block work around them).
    pub solve_seconds: f64,
}

/// The fine eigenpairs with their report.
#[derive(Debug, Clone)]
pub struct Refined {
    /// The `k` lowest eigenpairs of the fine pencil, ascending, M-orthonormal.
    pub pairs: Eigenpairs,
    /// Diagnostics.
    pub report: RefineReport,
}

/// The full-resolution pencil, factorized: what [`refine`] needs besides the proxy.
///
/// It depends only on the fine mesh (not on the band), so the pipeline builds it on a second
/// core while the first decimates and solves the proxy.
#[derive(Debug)]
pub struct FineSystem {
    /// Cotangent stiffness `L`, #V by #V.
    pub stiffness: CsMat<f64>,
    /// Lumped mass, #V entries.
    pub mass: Vec<f64>,
    /// The shift σ of the factorization (see [`weyl_shift`]).
    pub sigma: f64,
    /// Cholesky (or LDLᵀ fallback) of `L − σM`.
    pub factorization: Factorization,
}

/// The shift of the full-resolution factorization: `σ = −0.05 · 4π / area`, a twentieth of
/// Weyl's estimate of the first nonzero eigenvalue of a closed surface (λ₁ ≈ 4π / area; 1 on
/// the unit sphere against the exact 2), computed from the mass alone so the factorization
/// need not wait for the band. The convergence rate of pair i is (λ_i − σ)/(λ_{p+1} − σ), so a
/// σ near 0 costs nothing, and staying a fraction of λ₁ away from the zero eigenvalue keeps
/// `L − σM` well conditioned (κ ≈ λ_max/|σ|).
#[must_use]
pub fn weyl_shift(mass: &[f64]) -> f64 {
    let area: f64 = mass.iter().sum();
    if area.is_finite() && area > 0.0 {
        -0.05 * 4.0 * std::f64::consts::PI / area
    } else {
        -1e-2
    }
}

/// The guard vectors [`refine`] adds to `k` wanted pairs when [`RefineConfig::guard`] is `None`,
/// from the proxy band `values` (ascending): `max(4, k/3)`, grown (up to `max(4, k/2)`) while
/// the block would end inside a near-degenerate cluster of the band, i.e. while
/// `(λ_{p+1} − λ_p)/λ_{p+1} < 1e-3` for `p = k + guard`.
///
/// Why: each step costs about `p` solve columns plus `p²` dense work per vertex, and measured
/// over k = 5, 10, 20 on Igea (134k), the 933k armadillo and a 164k sphere, `k/3` guard vectors
/// (at least 4) beat `k/2` by 8–15 % except on the sphere, whose multiplets the block must not
/// split (3 guard vectors at k = 10 stalled there); its proxy band shows them as clusters
/// with relative gaps near 1e-4, against 5e-3 and more between real shapes' eigenvalues.
#[must_use]
pub fn default_guard(k: usize, values: &[f64]) -> usize {
    let (lo, hi) = ((k / 3).max(4), (k / 2).max(4));
    let mut guard = lo;
    while guard < hi {
        let p = k + guard;
        match (values.get(p - 1), values.get(p)) {
            (Some(&a), Some(&b)) if b > 0.0 && (b - a) < 1e-3 * b => guard += 1,
            _ => break,
        }
    }
    guard
}

/// Builds and factorizes the full-resolution pencil: `L` and `M` in one pass, σ by
/// [`weyl_shift`], one Cholesky of `L − σM` (stages `laplacian_full` and `factorize`).
///
/// # Errors
/// [`PipelineError::Laplacian`] for degenerate input, [`PipelineError::Eigen`] when the
/// factorization fails.
pub fn prepare_fine(
    mesh: &ManifoldMesh,
    mass_kind: MassKind,
    timings: &mut Timings,
) -> Result<FineSystem, PipelineError> {
    let eig = |source| PipelineError::Eigen {
        mesh: "full",
        source,
    };
    let t = Instant::now();
    let ops = mesh_operators(mesh, mass_kind, &LaplacianConfig::default()).map_err(|source| {
        PipelineError::Laplacian {
            mesh: "full",
            source,
        }
    })?;
    timings.push("laplacian_full", t);
    let t = Instant::now();
    let sigma = weyl_shift(&ops.mass);
    let mass_op = Mass::Diagonal(&ops.mass);
    let factorization =
        Factorization::of_shifted(ops.stiffness.view(), &mass_op, sigma).map_err(eig)?;
    timings.push("factorize", t);
    Ok(FineSystem {
        stiffness: ops.stiffness,
        mass: ops.mass,
        sigma,
        factorization,
    })
}

/// Refines the first `k` eigenvectors of the factorized fine pencil `fine` from coarse
/// eigenvectors `coarse` (#V_coarse by ≥ k, ascending, with eigenvalues `coarse_values`, which
/// only choose the default guard) and the prolongation `p` (#V_fine by #V_coarse).
///
/// # Errors
/// [`PipelineError::Eigen`] when neither the subspace iteration nor the Lanczos fallback
/// converges; [`PipelineError::InvalidOption`] for `k` above the coarse band.
pub fn refine(
    fine: &FineSystem,
    p: &CsMat<f64>,
    coarse: &Block,
    coarse_values: &[f64],
    k: usize,
    config: &RefineConfig,
    timings: &mut Timings,
) -> Result<Refined, PipelineError> {
    let eig = |source| PipelineError::Eigen {
        mesh: "full",
        source,
    };
    if k == 0 || k > coarse.n_cols() {
        return Err(PipelineError::InvalidOption(format!(
            "cannot refine {k} eigenvectors from a band of {}",
            coarse.n_cols()
        )));
    }
    let l = &fine.stiffness;
    let n_fine = l.rows();
    let guard = config
        .guard
        .unwrap_or_else(|| default_guard(k, coarse_values));
    let width = (k + guard).min(coarse.n_cols()).min(n_fine);

    let t = Instant::now();
    let x0 = prolongate(p, coarse, width);
    timings.push("prolongate", t);

    let sigma = fine.sigma;
    let mass_op = Mass::Diagonal(&fine.mass);
    let factor = &fine.factorization;
    let t = Instant::now();
    let mut sc = SubspaceConfig::default();
    sc.tol = config.tol;
    sc.accelerate = config.accelerate;
    sc.max_iterations = config.max_iterations;
    sc.solve_guards = config.solve_guards;
    let result = subspace_iteration(l.view(), &mass_op, factor, &x0, k, &sc);
    timings.push("refine", t);
    match result {
        Ok(pairs) => {
            let report = RefineReport {
                k,
                block: width,
                sigma,
                iterations: pairs.stats.iterations,
                column_solves: pairs.stats.operator_applications,
                residual_history: pairs.stats.residual_history.clone(),
                fell_back_to_lanczos: false,
                solve_seconds: pairs.stats.solve_seconds,
            };
            Ok(Refined {
                pairs: truncate(pairs, k),
                report,
            })
        }
        Err(EigenError::NotConverged { partial, .. }) => {
            let t = Instant::now();
            let mut lc = LanczosConfig::default();
            lc.tol = config.tol;
            let pairs =
                lanczos_with_factorization(l.view(), &mass_op, factor, k, &lc).map_err(eig)?;
            timings.push("lanczos_fallback", t);
            let report = RefineReport {
                k,
                block: width,
                sigma,
                iterations: partial.stats.iterations,
                column_solves: partial.stats.operator_applications,
                residual_history: partial.stats.residual_history.clone(),
                fell_back_to_lanczos: true,
                solve_seconds: partial.stats.solve_seconds,
            };
            Ok(Refined {
                pairs: truncate(pairs, k),
                report,
            })
        }
        Err(e) => Err(eig(e)),
    }
}

/// `P · coarse[:, 0..width]`, #V_fine by width (one column per task, each row summed in a
/// fixed order, so the result does not depend on the thread count).
#[must_use]
pub fn prolongate(p: &CsMat<f64>, coarse: &Block, width: usize) -> Block {
    let n_fine = p.rows();
    let mut x = Block::zeros(n_fine, width);
    if n_fine == 0 {
        return x;
    }
    let indptr = p.indptr();
    let (indices, data) = (p.indices(), p.data());
    x.as_mut_slice()
        .par_chunks_mut(n_fine)
        .enumerate()
        .for_each(|(j, out)| {
            let src = coarse.col(j);
            for (i, o) in out.iter_mut().enumerate() {
                let range = indptr.outer_inds_sz(i);
                *o = indices[range.clone()]
                    .iter()
                    .zip(&data[range])
                    .map(|(&c, &w)| w * src[c])
                    .sum();
            }
        });
    x
}

/// Keeps the first `k` pairs.
fn truncate(mut pairs: Eigenpairs, k: usize) -> Eigenpairs {
    if pairs.eigenvalues.len() > k {
        pairs.eigenvalues.truncate(k);
        pairs.residuals.truncate(k);
        pairs.eigenvectors = pairs.eigenvectors.columns(0, k);
        pairs.n_converged = pairs.n_converged.min(k);
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_guard_is_a_third_of_k_and_does_not_split_clusters() {
        // Distinct eigenvalues: max(4, k/3).
        let distinct: Vec<f64> = (0..40).map(|i| i as f64).collect();
        assert_eq!(default_guard(5, &distinct), 4);
        assert_eq!(default_guard(10, &distinct), 4);
        assert_eq!(default_guard(20, &distinct), 6);
        // Unit-sphere multiplets l(l+1) (2l+1 copies, 1-based indices l² + 1 ..= (l + 1)²),
        // split by 1e-5: at k = 10 a block of 14 ends inside the l = 3 multiplet (10..=16), so
        // the guard grows to the cap max(4, k/2) = 5; at k = 20 a block of 26 ends just inside
        // l = 5 (26..=36), so it grows to the cap 10.
        let mut sphere = Vec::new();
        for l in 0..7usize {
            for m in 0..2 * l + 1 {
                sphere.push((l * (l + 1)) as f64 * (1.0 + 1e-5 * m as f64));
            }
        }
        assert_eq!(default_guard(10, &sphere), 5);
        assert_eq!(default_guard(20, &sphere), 10);
        // A short band never reads past its end.
        assert_eq!(default_guard(10, &distinct[..12]), 4);
        assert_eq!(default_guard(3, &[]), 4);
    }
}
