//! Sparse symmetric generalized eigensolvers for `L x = λ M x` (L symmetric positive
//! semi-definite, M symmetric positive definite, both #V by #V): the lowest band of a
//! Laplace–Beltrami pencil, as needed by spectral mesh segmentation (Sections 2.2 and 4.2 of the
//! seed paper).
//!
//! - [`factor`]: sparse Cholesky of `A = L − σM` (faer, AMD ordering, supernodal), with the
//!   symbolic analysis reusable across shifts and multi-column solves.
//! - [`lanczos()`]: shift-invert block Lanczos with full reorthogonalization and thick
//!   (Krylov–Schur) restart, returning the `nev` smallest eigenpairs; it resolves exact
//!   multiplicities (block Krylov plus a deflation check with fresh random blocks).
//! - [`subspace_iteration()`]: block inverse iteration with Rayleigh–Ritz and locking, seeded by a
//!   caller-supplied block (e.g. eigenvectors prolongated from a coarse mesh).
//! - [`dense`]: a dense reference solver for small problems and tests.
//!
//! This crate knows no mesh types: inputs are `sprs` CSR matrices (sorted indices, full
//! symmetric storage, `usize` indices) and a [`Mass`]; dense blocks are [`Block`]s.
//!
//! Conventions: eigenvalues ascending; eigenvectors M-orthonormal (`XᵀMX = I`); the residual of
//! a pair is `‖Lx − λMx‖_{M⁻¹} / ((|λ| + 1) ‖x‖_M)` (see [`residuals`]); a pair is converged when
//! it meets the tolerance or lies at the rounding floor of that residual
//! ([`SolveStats::residual_floor`]). Parallel work is split independently of the thread count
//! (fixed row chunks of the block kernels with partial sums added in chunk order, fixed halves of
//! the elimination tree or of the columns in large block solves) and random vectors are seeded, so output is bit-identical on any rayon
//! pool.
//!
//! ```
//! use imseg_lanczos::{lanczos, LanczosConfig, Mass};
//! // Path graph with 50 vertices: eigenvalues 2 − 2 cos(πk/50).
//! let n = 50;
//! let mut tri = sprs::TriMat::new((n, n));
//! for i in 0..n - 1 {
//!     tri.add_triplet(i, i, 1.0);
//!     tri.add_triplet(i + 1, i + 1, 1.0);
//!     tri.add_triplet(i, i + 1, -1.0);
//!     tri.add_triplet(i + 1, i, -1.0);
//! }
//! let l: sprs::CsMat<f64> = tri.to_csr();
//! let pairs = lanczos(l.view(), &Mass::Identity, 4, &LanczosConfig::default()).unwrap();
//! let exact = 2.0 - 2.0 * (std::f64::consts::PI * 3.0 / n as f64).cos();
//! assert!((pairs.eigenvalues[3] - exact).abs() < 1e-10);
//! ```
#![warn(missing_docs)]

// Modules depend one way, bottom to top: `sparse` (validated CSR and mass entries) ← `factor`
// (Cholesky / LDLᵀ of a validated matrix, `L − σM`; with `ordering`, `separator`, `tree_solve`
// below it) ← `mass` (the solvers' mass operator: the entries plus, for a sparse mass, its factor
// for `M⁻¹`) ← `kernels`, `linalg` ← `residual` ← `dense` ← `lanczos` ← `subspace`. The mass
// operator sits above the factorization rather than inside `sparse` because only it needs `M⁻¹`;
// `factor` builds `L − σM` from the entries alone.
mod block;
pub mod dense;
mod error;
pub mod factor;
mod kernels;
mod lanczos;
mod linalg;
mod mass;
mod ordering;
mod residual;
mod separator;
mod sparse;
mod subspace;
mod tree_solve;

pub use block::Block;
pub use error::EigenError;
pub use factor::{FactorKind, Factorization, FillOrdering, Symbolic, shifted};
pub use lanczos::{LanczosConfig, Shift, lanczos, lanczos_with_factorization};
pub use residual::{m_orthonormality_error, residuals};
pub use sparse::Mass;
pub use subspace::{SubspaceConfig, subspace_iteration};

/// Counters and diagnostics of one solve.
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct SolveStats {
    /// Lanczos: block expansion steps; subspace iteration: block inverse-iteration steps.
    pub iterations: usize,
    /// Number of operator applications `(L − σM)⁻¹ M x`, counted per column (= vectors solved).
    pub operator_applications: usize,
    /// Number of multi-column solves with the factorization.
    pub block_solves: usize,
    /// Wall time spent in those solves (the factorization's triangular sweeps), seconds: how
    /// the eigensolve's time splits between the factor and the dense block work around it. A
    /// measurement, so it differs from run to run (and between otherwise equal results).
    pub solve_seconds: f64,
    /// Thick restarts (Lanczos only).
    pub restarts: usize,
    /// Rounds of the multiplicity (deflation) check with fresh random blocks (Lanczos only).
    pub deflation_checks: usize,
    /// The shift σ of the factorization, when this solve chose or was told it.
    pub sigma: Option<f64>,
    /// Absolute rounding floor of the residual numerator, `16 ε · max_i Σ_j |L_ij| /
    /// sqrt(M_ii M_jj)`: a pair counts as converged when its residual is at most
    /// `max(tol, residual_floor / (|λ| + 1))`, because forming `Lx − λMx` in floating point errs
    /// by about this much (it grows like #V on meshes: about 5e-9 at 100k vertices).
    pub residual_floor: f64,
    /// Subspace iteration: the largest residual among the wanted pairs after each iteration
    /// (entry 0 is the Rayleigh–Ritz of the start block). Lanczos: the largest estimated
    /// residual among the wanted pairs at each convergence check (once per restart cycle,
    /// when the basis is full).
    pub residual_history: Vec<f64>,
}

/// Eigenpairs of `L x = λ M x` with their diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct Eigenpairs {
    /// Eigenvalues, ascending, in the units of the pencil (no rescaling).
    pub eigenvalues: Vec<f64>,
    /// #V by nev; column `i` is the eigenvector of `eigenvalues[i]`, M-orthonormal (`XᵀMX = I`).
    /// The sign of each column is normalized so that its entry of largest magnitude is positive.
    pub eigenvectors: Block,
    /// Per-pair residual `‖Lx − λMx‖_{M⁻¹} / ((|λ| + 1) ‖x‖_M)`.
    pub residuals: Vec<f64>,
    /// Number of leading pairs whose residual is at or below the requested tolerance (or at the
    /// rounding floor, see [`SolveStats::residual_floor`]).
    pub n_converged: usize,
    /// Counters of the solve.
    pub stats: SolveStats,
}
