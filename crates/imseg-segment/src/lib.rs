//! Intrinsic mesh segmentation (F. de Goes, S. Goldenstein, L. Velho, "Intrinsic Mesh
//! Segmentation", Algorithm 1) with multiresolution Laplace–Beltrami eigenvectors.
//!
//! The crate depends on the four library crates below it: imseg-halfedge (the validated
//! [`imseg_halfedge::ManifoldMesh`] that [`segment`] takes, its topology and dual graph, the
//! union-find and the geometry helpers), imseg-decimate (the proxy and its prolongation),
//! imseg-laplacian (the operators) and imseg-lanczos (the eigen-solves). Everything below the
//! pipeline takes plain slices (row-major `n × d` embeddings, `[u32; 3]` triangles, per-element
//! labels), so that it also serves meshes that are not manifold (a benchmark file's own faces).
//! Which module uses which crate:
//!
//! Building blocks that use none of the other imseg crates, or only imseg-halfedge's topology,
//! union-find and geometry helpers on slices:
//!
//! - [`kmeans`]: Lloyd's k-means from mutually furthest-apart seeds, deterministic on any
//!   thread count.
//! - [`gaps`]: candidate segment counts k from gaps in the Laplace–Beltrami spectrum.
//! - [`labels`]: vertex → face labels, island merging, compact relabelling, mesh components
//!   (imseg-halfedge's face adjacency and union-find).
//! - [`maxflow`]: minimum s–t cuts (Boykov–Kolmogorov) on a general graph.
//! - [`embedding`]: the spectral embedding of eigenvectors given as slices.
//! - [`band_study`]: the band of several decimation levels compared with the finest.
//! - [`timing`]: wall time per stage.
//!
//! The crease-aware stages and the vertex order, none of which uses the decimation, operator or
//! solver crates: `expansion` and `parts` work on imseg-halfedge's face dual graph, `reorder`
//! uses its Morton codes.
//!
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

pub mod band;
pub mod band_study;
pub mod embedding;
pub mod expansion;
pub mod maxflow;
pub mod options;
pub mod parts;
pub mod pipeline;
mod pipeline_error;
pub mod refine;
pub mod reorder;
pub mod report;
pub mod scale;
pub mod timing;
pub mod to_input;

pub use band::{Band, BandConfig, Operator, compute_band};
pub use error::SegmentError;
pub use pipeline::{KChoice, Level, SegmentConfig, Segmentation, input_face_labels, segment};
pub use pipeline_error::PipelineError;
