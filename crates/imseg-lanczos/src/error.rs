//! The crate's one error type.

use crate::Eigenpairs;

/// Everything that can go wrong in this crate.
///
/// Input failures ([`EigenError::DimensionMismatch`], [`EigenError::InvalidInput`],
/// [`EigenError::TooManyRequested`]) are kept apart from numerical ones
/// ([`EigenError::Factorization`], [`EigenError::NotConverged`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EigenError {
    /// The iteration stopped (iteration or restart cap) before all `nev` wanted pairs reached the
    /// residual tolerance. `partial` holds the best approximations found, with their residuals.
    #[error(
        "eigensolver did not converge: {n_converged} of {nev} pairs reached the tolerance, max residual {max_residual:.3e}"
    )]
    NotConverged {
        /// Number of pairs requested.
        nev: usize,
        /// Number of leading pairs whose residual is at or below the tolerance.
        n_converged: usize,
        /// Largest residual among the `nev` returned pairs.
        max_residual: f64,
        /// The approximations at the time the iteration stopped.
        partial: Box<Eigenpairs>,
    },
    /// The sparse factorization failed, e.g. `A = L − σM` is not positive definite.
    #[error("factorization failed{}: {reason}", pivot.map(|p| format!(" at pivot r{p}")).unwrap_or_default())]
    Factorization {
        /// Row (in the caller's numbering) of the failing pivot, when the factorization reports it.
        pivot: Option<usize>,
        /// What went wrong.
        reason: String,
    },
    /// Two inputs disagree in size.
    #[error("dimension mismatch in {what}: expected {expected}, found {found}")]
    DimensionMismatch {
        /// Which quantity disagreed.
        what: &'static str,
        /// The size implied by the other inputs.
        expected: usize,
        /// The size found.
        found: usize,
    },
    /// An input violates a documented precondition (message names the offending element).
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// More eigenpairs were requested than the problem has.
    #[error("requested {nev} eigenpairs of a problem of dimension {n}")]
    TooManyRequested {
        /// Number of pairs requested.
        nev: usize,
        /// Problem dimension.
        n: usize,
    },
}
