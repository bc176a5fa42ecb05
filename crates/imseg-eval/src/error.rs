//! The error type of `imseg-eval`.
//!
//! Every variant names what it is about: the input and element of a metric (face `f3`, vertex
//! `v12`), the file and line of a label file or summary, the folder of a batch.

use std::path::PathBuf;

use imseg_halfedge::io::ReadError;
use imseg_segment::SegmentError;

/// Why scoring, reading labels, or a batch failed.
///
/// Two groups: the inputs of the metrics and the matching; label files.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EvalError {
    /// An input that must hold at least one element was empty.
    #[error("{what} is empty")]
    Empty {
        /// Which input was empty.
        what: &'static str,
    },
    /// A NaN or infinite input value.
    #[error("non-finite value in {what} at index {index}")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Index of the value in that input.
        index: usize,
    },
    /// A matching weight that is negative or not finite.
    #[error("weight of element {index} is {value}; weights must be positive and finite")]
    InvalidWeight {
        /// Element index.
        index: usize,
        /// The offending weight.
        value: f64,
    },
    /// Two inputs that must have matching lengths do not.
    #[error("{what}: expected length {expected}, got {actual}")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        actual: usize,
    },
    /// A triangle refers to a vertex beyond the vertex arrays.
    #[error("face f{face} refers to vertex v{vertex}, but there are only {n_vertices} vertices")]
    VertexOutOfRange {
        /// Face index.
        face: usize,
        /// Offending vertex index.
        vertex: u32,
        /// Number of vertices available.
        n_vertices: usize,
    },
    /// The mesh (or the matching's weights) has zero total area, so area-weighted metrics
    /// are undefined.
    #[error("the mesh has zero total area")]
    ZeroArea,
    /// The component split of a prediction failed (imseg-segment's
    /// `labels::split_edge_connected`).
    #[error(transparent)]
    Segment(#[from] SegmentError),

    /// A label file (`.seg`) could not be read; the reader's message names the file and line.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A label file with another number of labels than the mesh has faces.
    #[error("{}: {labels} labels, but {} has {}", path.display(), mesh.display(), faces_needed(*triangles, *file_faces))]
    LabelCount {
        /// The label file.
        path: PathBuf,
        /// Labels in it.
        labels: usize,
        /// The mesh file.
        mesh: PathBuf,
        /// Triangles of the mesh as read.
        triangles: usize,
        /// Faces in the mesh file (fewer than `triangles` when it has polygons).
        file_faces: usize,
    },
}

/// What a label file must match: "N faces (...)" or, for a file with polygons, its faces and
/// its triangles.
fn faces_needed(triangles: usize, file_faces: usize) -> String {
    if file_faces == triangles {
        format!("{triangles} faces (one label per face of the file is needed)")
    } else {
        format!(
            "{file_faces} faces in the file, {triangles} triangles once its polygons are split \
             (one label per triangle is needed)"
        )
    }
}
