//! Errors of the pipeline stages (band, refinement, segmentation), wrapping the errors of the
//! crates below with the stage that met them.

use imseg_decimate::DecimateError;
use imseg_lanczos::EigenError;
use imseg_laplacian::LaplacianError;

use crate::SegmentError;

/// A pipeline stage failed.
///
/// Input problems ([`PipelineError::Laplacian`], [`PipelineError::Decimate`],
/// [`PipelineError::InvalidOption`], most of [`PipelineError::Segment`]) are apart from
/// numerical failures ([`PipelineError::Eigen`] with a factorization or convergence failure).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// Building the Laplace–Beltrami operator of the named mesh failed.
    #[error("Laplacian of the {mesh} mesh")]
    Laplacian {
        /// "proxy" or "full".
        mesh: &'static str,
        /// The cause.
        source: LaplacianError,
    },
    /// Decimating to the proxy failed.
    #[error("decimation to the proxy")]
    Decimate(#[from] DecimateError),
    /// An eigen-solve failed (factorization, or no convergence even after the fallback).
    #[error("eigen-solve on the {mesh} mesh")]
    Eigen {
        /// "proxy" or "full".
        mesh: &'static str,
        /// The cause.
        source: EigenError,
    },
    /// A building block (k-means, gaps, labels) rejected its input.
    #[error(transparent)]
    Segment(#[from] SegmentError),
    /// Options that cannot work together or for this mesh (e.g. k larger than the band).
    #[error("{0}")]
    InvalidOption(String),
    /// The mesh crate refused a transformation of the mesh (a vertex renumbering).
    #[error(transparent)]
    Mesh(#[from] imseg_halfedge::MeshError),
}

impl PipelineError {
    /// Whether the failure lies in the input or options (exit code 2 in the command line)
    /// rather than in a numerical computation (exit code 1).
    #[must_use]
    pub fn is_input_error(&self) -> bool {
        match self {
            PipelineError::Eigen { source, .. } => matches!(
                source,
                EigenError::TooManyRequested { .. } | EigenError::InvalidInput(_)
            ),
            _ => true,
        }
    }
}
