//! Intrinsic mesh segmentation (F. de Goes, S. Goldenstein, L. Velho, "Intrinsic Mesh
//! Segmentation", Algorithm 1) with multiresolution Laplace–Beltrami eigenvectors.
//!
//! The crate depends on the four library crates below it: imseg-halfedge (geometry helpers),
//! imseg-decimate (the proxy and its prolongation), imseg-laplacian (the operators) and
//! imseg-lanczos (the eigen-solves). No module takes a mesh type: a mesh comes in as a clean
//! soup, `&[[f64; 3]]` positions and `&[[u32; 3]]` triangles, and everything else as plain slices
//! (row-major `n × d` embeddings, per-element labels). Which module uses which crate:
//!
//! Mesh-free building blocks, which use none of the other imseg crates:
//!
//! - [`kmeans`]: Lloyd's k-means from mutually furthest-apart seeds, deterministic on any
//!   thread count.
//! - [`gaps`]: candidate segment counts k from gaps in the Laplace–Beltrami spectrum.
//! - [`labels`]: vertex → face labels, island merging, compact relabelling, mesh components.
//! - [`matching`]: optimal one-to-one label matching (Hungarian algorithm) and agreement.
//! - [`metrics`]: the Princeton Segmentation Benchmark metrics (Chen, Golovinskiy, Funkhouser
//!   2009).
//! - [`maxflow`]: minimum s–t cuts (Boykov–Kolmogorov) on a general graph.
//! - [`embedding`]: the spectral embedding of eigenvectors given as slices.
//! - [`timing`]: wall time per stage.
//!
//! The crease-aware stages and the vertex order, none of which uses the decimation, operator or
//! solver crates: `dual` and `reorder` call imseg-halfedge's geometry functions (face normals
//! and areas, Morton codes) on the soup, `expansion` and `parts` work on the dual graph.
//!
//! - [`dual`]: the face dual graph with edge lengths, dihedral angles and concavity.
//! - [`expansion`]: Potts alpha-expansion over that graph, each move a [`maxflow`] cut.
//! - [`parts`]: over-segment, snap to creases, split into pieces, merge, read k off the merges.
//! - [`reorder`]: the Morton vertex order the operators are assembled in.
//!
//! The pipeline, on the decimation, operator and solver crates:
//!
//! - [`band`]: decimation to the proxy (imseg-decimate), `L` and `M` (imseg-laplacian) and the
//!   band's eigen-solve (imseg-lanczos).
//! - [`refine`]: the fine pencil and its factorization, prolongation and subspace refinement
//!   (imseg-laplacian, imseg-lanczos).
//! - [`scale`]: solving far-from-unit-size meshes at unit size (imseg-halfedge's
//!   `unit_scale`, imseg-lanczos' `Eigenpairs`).
//! - [`pipeline`]: [`segment`], every stage in order; its [`PipelineError`] wraps the errors of
//!   imseg-decimate, imseg-laplacian and imseg-lanczos with the stage that met them.
//!
//! The building blocks validate their input and return [`SegmentError`] instead of panicking.
#![warn(missing_docs)]

pub mod error;
pub mod gaps;
pub mod kmeans;
pub mod labels;
pub mod matching;
pub mod metrics;

pub mod band;
pub mod dual;
pub mod embedding;
pub mod expansion;
pub mod maxflow;
pub mod parts;
pub mod pipeline;
mod pipeline_error;
pub mod refine;
pub mod reorder;
pub mod scale;
pub mod timing;

pub use band::{Band, BandConfig, Operator, compute_band};
pub use error::SegmentError;
pub use pipeline::{KChoice, Level, SegmentConfig, Segmentation, input_face_labels, segment};
pub use pipeline_error::PipelineError;
