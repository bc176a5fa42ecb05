//! The error type of cleaning and building: every variant names the offending elements.
//!
//! Element ids are printed as `v12`, `f3` (see [`crate::VertexId`]). Errors raised by
//! [`crate::clean()`] use the numbering of the **input** soup (after exact welding, a vertex is
//! named by the lowest input index of its welded group); errors raised by
//! [`crate::HalfedgeMesh::from_triangles`] use the numbering of the triangles it was given.
//! Reading files has its own error type in [`crate::io`].

use crate::{FaceId, VertexId};
use std::fmt;

/// Why a triangle soup could not be cleaned or a halfedge mesh could not be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// A face refers to a vertex index `>= n_vertices`.
    #[error(
        "vertex index {index} out of range in face {face} (the mesh has {n_vertices} vertices)"
    )]
    IndexOutOfRange {
        /// The face holding the bad index.
        face: FaceId,
        /// The bad index as written.
        index: u32,
        /// Number of vertices available.
        n_vertices: usize,
    },

    /// A vertex used by some face has a NaN or infinite coordinate.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFiniteCoordinate {
        /// The vertex with the bad coordinate.
        vertex: VertexId,
    },

    /// A face repeats a vertex (`[a, a, b]`), which no halfedge mesh can hold.
    /// [`crate::clean()`] always drops such faces; only
    /// [`crate::HalfedgeMesh::from_triangles`] reports it.
    #[error("face {face} repeats a vertex")]
    DegenerateFace {
        /// The face with a repeated vertex.
        face: FaceId,
    },

    /// An undirected edge `(a, b)` (with `a < b`) is shared by more than two faces.
    #[error("non-manifold edge ({a}, {b}) shared by faces {}", FaceList(faces))]
    NonManifoldEdge {
        /// The lower endpoint.
        a: VertexId,
        /// The higher endpoint.
        b: VertexId,
        /// Every face on the edge, in increasing order.
        faces: Vec<FaceId>,
    },

    /// The faces around a vertex form more than one fan (a "bow-tie": two cones touching at
    /// their apex). Each edge at the vertex may still be manifold.
    #[error("non-manifold vertex {vertex}: its faces form {n_fans} separate fans")]
    NonManifoldVertex {
        /// The vertex.
        vertex: VertexId,
        /// How many edge-connected fans of faces meet at it (at least 2).
        n_fans: usize,
    },

    /// Two faces share an edge and traverse it in the same direction, so their normals point to
    /// opposite sides. [`crate::clean()`] with `orient: true` repairs this by flipping faces.
    #[error("faces {f0} and {f1} have inconsistent orientation")]
    InconsistentOrientation {
        /// The first face on the edge.
        f0: FaceId,
        /// The second face on the edge.
        f1: FaceId,
    },

    /// A connected component cannot be oriented consistently (a Möbius strip, a Klein bottle):
    /// flipping faces to agree with their neighbours runs into a contradiction at `face`.
    #[error("component {component} is non-orientable (orientation contradiction at face {face})")]
    NonOrientable {
        /// Index of the component (components are numbered by their lowest face).
        component: usize,
        /// The input face where the contradiction showed up.
        face: FaceId,
    },

    /// No faces are left (the input had none, or every face was degenerate or a duplicate).
    #[error("the mesh has no faces left after cleaning")]
    Empty,

    /// [`crate::HalfedgeMesh::validate`] found a broken invariant; the message names it and the
    /// elements involved.
    #[error("invalid halfedge connectivity: {0}")]
    InvalidConnectivity(String),

    /// [`crate::ManifoldMesh::new`] was given triangles that need cleaning first; `what` names
    /// the first kind of repair [`crate::clean()`] would make and `count` how many.
    #[error("the mesh needs cleaning: {count} {what} (run clean() first)")]
    NeedsCleaning {
        /// The kind of repair, e.g. "duplicate faces".
        what: &'static str,
        /// How many.
        count: usize,
    },
}

/// Displays faces as `f3, f9, f17`.
struct FaceList<'a>(&'a [FaceId]);

impl fmt::Display for FaceList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, face) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{face}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_elements() {
        let e = MeshError::NonManifoldEdge {
            a: VertexId(12),
            b: VertexId(40),
            faces: vec![FaceId(3), FaceId(9), FaceId(17)],
        };
        assert_eq!(
            e.to_string(),
            "non-manifold edge (v12, v40) shared by faces f3, f9, f17"
        );
        let e = MeshError::InconsistentOrientation {
            f0: FaceId(0),
            f1: FaceId(1),
        };
        assert_eq!(
            e.to_string(),
            "faces f0 and f1 have inconsistent orientation"
        );
        let e = MeshError::IndexOutOfRange {
            face: FaceId(17),
            index: 9001,
            n_vertices: 10,
        };
        assert!(e.to_string().contains("9001") && e.to_string().contains("f17"));
    }
}
