//! The one error type of the crate.

use std::io;

use imseg_halfedge::FaceId;

/// Why a picture could not be rendered or written.
///
/// Input failures name the offending element the way the rest of imseg prints ids (`f3`);
/// [`RenderError::Io`] is the only failure that does not come from the arguments.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// A view side is outside `1..=MAX_SIDE` pixels.
    #[error("view size {width}x{height} outside 1..={max}")]
    ViewSize {
        /// [`crate::RenderOptions::width`].
        width: u32,
        /// [`crate::RenderOptions::height`].
        height: u32,
        /// The largest side allowed, 8192.
        max: u32,
    },
    /// [`crate::RenderOptions::views`] is outside `1..=max`.
    #[error("{views} views outside 1..={max}")]
    ViewCount {
        /// The number of views asked for.
        views: u32,
        /// The most views allowed, 64.
        max: u32,
    },
    /// [`crate::RenderOptions::supersample`] is outside `1..=4`.
    #[error("supersample {supersample} outside 1..=4")]
    Supersample {
        /// The supersampling factor asked for.
        supersample: u32,
    },
    /// The picture would need more samples than [`crate::MAX_SAMPLES`] (see
    /// [`crate::samples`]), refused before anything is allocated.
    #[error("{samples} samples, more than {max}")]
    TooManySamples {
        /// `width × height × views × supersample²`.
        samples: u64,
        /// [`crate::MAX_SAMPLES`].
        max: u64,
    },
    /// There are no triangles: nothing could ever be drawn.
    #[error("the mesh has no triangles")]
    NoTriangles,
    /// More triangles than the face-id buffer can tell apart (`2³¹ − 1`).
    #[error("{triangles} triangles, at most {max} supported")]
    TooManyTriangles {
        /// `#F`.
        triangles: usize,
        /// The most triangles supported.
        max: usize,
    },
    /// A triangle refers to a vertex index `>= #V`.
    #[error("face {face} refers to vertex index {index}, but there are only {n_vertices} vertices")]
    IndexOutOfRange {
        /// The first face (lowest index) holding a bad index.
        face: FaceId,
        /// The out-of-range index as written in the triangle.
        index: u32,
        /// The number of vertices `#V`.
        n_vertices: usize,
    },
    /// Every triangle is degenerate: its three corners are collinear or coincide (area exactly
    /// zero, computed at unit scale so that tiny meshes are not mistaken for it), or one of
    /// them is not finite. The picture would show the background only.
    #[error("all {triangles} triangles are degenerate (zero area or a non-finite corner)")]
    NothingToDraw {
        /// `#F`.
        triangles: usize,
    },
    /// `face_colors` does not have one entry per triangle.
    #[error("{colors} face colours for {triangles} triangles")]
    FaceColorCount {
        /// Length of `face_colors`.
        colors: usize,
        /// `#F`.
        triangles: usize,
    },
    /// `face_labels` does not have one entry per triangle.
    #[error("{labels} face labels for {triangles} triangles")]
    FaceLabelCount {
        /// Length of `face_labels`.
        labels: usize,
        /// `#F`.
        triangles: usize,
    },
    /// An [`crate::Image`] whose pixel buffer does not hold `width × height × 3` bytes, or
    /// with a zero side, cannot be encoded.
    #[error(
        "image of {width}x{height} pixels with {len} bytes (need width × height × 3, both sides ≥ 1)"
    )]
    ImageShape {
        /// [`crate::Image::width`].
        width: u32,
        /// [`crate::Image::height`].
        height: u32,
        /// Length of [`crate::Image::rgb`].
        len: usize,
    },
    /// The PNG encoder refused the image for a reason other than its shape (its message).
    #[error("PNG encoding failed: {message}")]
    Encoding {
        /// The encoder's message.
        message: String,
    },
    /// The writer failed.
    #[error(transparent)]
    Io(#[from] io::Error),
}
