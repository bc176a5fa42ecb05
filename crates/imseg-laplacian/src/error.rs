//! The one error type of the crate.

use imseg_halfedge::{FaceId, VertexId};

/// Why an operator could not be built from the given positions and triangles.
///
/// Every variant names the offending element, printed the way the rest of imseg prints ids
/// (`v12`, `f3`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LaplacianError {
    /// A vertex position has a NaN or infinite coordinate.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFinite {
        /// The vertex whose position is not finite.
        vertex: VertexId,
    },
    /// A triangle refers to a vertex index `>= #V`.
    #[error("face {face} refers to vertex index {index}, but there are only {n_vertices} vertices")]
    IndexOutOfRange {
        /// The face holding the bad index.
        face: FaceId,
        /// The out-of-range index as written in the triangle.
        index: u32,
        /// The number of vertices `#V`.
        n_vertices: usize,
    },
    /// A vertex has zero lumped mass: it is referenced by no triangle, or only by triangles of
    /// zero area. The mass matrix must be positive definite for the generalized eigenproblem
    /// `L x = λ M x`, so this is reported instead of returning a singular `M`. Remove
    /// unreferenced vertices (the halfedge crate's `clean` does) before building operators.
    #[error("vertex {vertex} has zero mass (unreferenced, or only in zero-area triangles)")]
    ZeroMass {
        /// The first vertex (lowest index) with zero mass.
        vertex: VertexId,
    },
}
