//! The error type of `imseg-segment`.
//!
//! Every variant names the offending element (`v12`, `f3`, point 7, eigenvalue 4) so a failure
//! can be traced back to the input without a debugger.

/// Input failures of the segmentation building blocks (k-means, gaps, labels, the parts
/// stages). Numerical non-convergence is not an error here: k-means reports it in its result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SegmentError {
    /// An input that must hold at least one element was empty.
    #[error("{what} is empty")]
    Empty {
        /// Which input was empty.
        what: &'static str,
    },
    /// The embedding dimension `d` was 0.
    #[error("the point dimension d must be at least 1")]
    ZeroDimension,
    /// A row-major point buffer whose length is not a multiple of the dimension.
    #[error("point buffer of length {len} is not a multiple of the dimension {d}")]
    RaggedPoints {
        /// Length of the buffer.
        len: usize,
        /// Requested dimension.
        d: usize,
    },
    /// The number of clusters is 0 or larger than the number of points.
    #[error("k = {k} clusters is invalid for {n_points} points (need 1 <= k <= n)")]
    InvalidK {
        /// Requested number of clusters.
        k: usize,
        /// Number of points.
        n_points: usize,
    },
    /// Fewer distinct points than clusters: furthest-point seeding cannot place k seeds.
    #[error("only {distinct} distinct points for k = {k} clusters")]
    TooFewDistinctPoints {
        /// Requested number of clusters.
        k: usize,
        /// Number of distinct points found by the seeding.
        distinct: usize,
    },
    /// A NaN or infinite input value.
    #[error("non-finite value in {what} at index {index}")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Index of the value in that input.
        index: usize,
    },
    /// A weight that is not strictly positive and finite.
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
    /// A vertex label with no corresponding centroid.
    #[error("vertex v{vertex} has label {label}, but there are only {n_labels} centroids")]
    LabelOutOfRange {
        /// Vertex index.
        vertex: usize,
        /// Offending label.
        label: u32,
        /// Number of centroids.
        n_labels: usize,
    },
    /// An eigenvalue band that is not in ascending order.
    #[error("band is not ascending: eigenvalue {index} ({value}) is below eigenvalue {prev_index}")]
    UnsortedBand {
        /// Index of the eigenvalue that decreases.
        index: usize,
        /// Its value.
        value: f64,
        /// Index of the previous eigenvalue.
        prev_index: usize,
    },
}
