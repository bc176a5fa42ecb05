//! The crate's error type.

use imseg_halfedge::{FaceId, VertexId};

/// Why a decimation could not start. Failing to reach a target is *not* an error: it is
/// reported in [`crate::DecimateReport::target_reached`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DecimateError {
    /// The mesh has no triangles (or no vertices).
    #[error("empty mesh: {n_vertices} vertices, {n_faces} faces")]
    EmptyMesh {
        /// Number of vertices given.
        n_vertices: usize,
        /// Number of triangles given.
        n_faces: usize,
    },
    /// A triangle refers to a vertex index `>= n_vertices`.
    #[error("{face} refers to {vertex}, but the mesh has only {n_vertices} vertices")]
    VertexOutOfRange {
        /// The offending triangle.
        face: FaceId,
        /// The out-of-range vertex index.
        vertex: VertexId,
        /// Number of vertices.
        n_vertices: usize,
    },
    /// A triangle repeats a vertex.
    #[error("{face} is degenerate: it repeats {vertex}")]
    DegenerateFace {
        /// The offending triangle.
        face: FaceId,
        /// The repeated vertex.
        vertex: VertexId,
    },
    /// An oriented edge is used by two triangles: the edge is non-manifold (three or more
    /// faces) or its two faces are inconsistently oriented.
    #[error("edge ({a}, {b}) is non-manifold or inconsistently oriented (used twice as {a}->{b})")]
    NonManifoldEdge {
        /// Edge origin.
        a: VertexId,
        /// Edge target.
        b: VertexId,
    },
    /// The faces around a vertex form more than one fan (a "bow-tie" vertex).
    #[error("{vertex} is non-manifold: its {n_faces} faces form more than one fan")]
    NonManifoldVertex {
        /// The offending vertex.
        vertex: VertexId,
        /// Number of faces around it.
        n_faces: usize,
    },
    /// A vertex belongs to no triangle (it could not be given a prolongation row).
    #[error("{vertex} belongs to no triangle")]
    IsolatedVertex {
        /// The unreferenced vertex.
        vertex: VertexId,
    },
    /// A position is NaN or infinite.
    #[error("{vertex} has a non-finite position")]
    NonFinitePosition {
        /// The offending vertex.
        vertex: VertexId,
    },
    /// The meshopt backend returned a coarse mesh that is not an oriented manifold, even after
    /// dropping back-to-back duplicate triangles (meshoptimizer does not guarantee manifold
    /// output). The QEM backend never fails this way.
    #[error("meshopt output is not an oriented manifold: {detail}")]
    NonManifoldOutput {
        /// The validation error of the coarse mesh, in coarse numbering.
        detail: String,
    },
    /// [`crate::Decimator::Meshopt`] was asked for, but the crate was built without its
    /// `meshopt` feature (which compiles the C++ meshoptimizer).
    #[error(
        "the meshopt decimator is not available: imseg was built without the `meshopt` feature"
    )]
    MeshoptUnavailable,
    /// Any other inconsistent argument (lengths, parameter ranges, target order).
    #[error("invalid input: {0}")]
    InvalidInput(String),
}
