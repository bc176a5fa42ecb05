//! Intrinsic mesh segmentation (F. de Goes, S. Goldenstein, L. Velho, "Intrinsic Mesh
//! Segmentation", Algorithm 1) with multiresolution Laplace–Beltrami eigenvectors.
//!
//! The modules here are the pure-data building blocks of the pipeline; they take plain slices
//! (row-major `n × d` embeddings, `[u32; 3]` triangles, per-element labels) and know nothing about
//! the mesh or solver crates:
//!
//! - [`kmeans`]: Lloyd's k-means from mutually furthest-apart seeds, deterministic on any
//!   thread count.
//! - [`gaps`]: candidate segment counts k from gaps in the Laplace–Beltrami spectrum.
//! - [`labels`]: vertex → face labels, island merging, compact relabelling, mesh components.
//! - [`matching`]: optimal one-to-one label matching (Hungarian algorithm) and agreement.
//! - [`metrics`]: the Princeton Segmentation Benchmark metrics (Chen, Golovinskiy, Funkhouser
//!   2009).
//!
//! Every function validates its input and returns [`SegmentError`] instead of panicking.
#![warn(missing_docs)]

pub mod error;
pub mod gaps;
pub mod kmeans;
pub mod labels;
pub mod matching;
pub mod metrics;

pub mod band;
pub mod band_study;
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
