//! Quadric-error edge-collapse decimation with a fine-to-coarse prolongation matrix.
//!
//! [`decimate`] (on a [`imseg_halfedge::HalfedgeMesh`]) and [`decimate_triangles`] (on a plain
//! triangle list) simplify an oriented manifold triangle mesh with the
//! Garland–Heckbert quadric error metric (Garland & Heckbert, SIGGRAPH 1997): area-weighted
//! face quadrics, perpendicular constraint planes on boundary edges, optimal placement by a
//! 3×3 solve with endpoint/midpoint fallbacks, a lazily invalidated priority queue, the link
//! condition (so genus, components and boundary loops are kept), and rejection of collapses
//! that flip normals or create poor triangles. [`decimate_levels_triangles`] stops one collapse
//! sequence at several vertex counts ([`decimate_levels`]). [`Decimator::Meshopt`] runs `meshopt::simplify` instead
//! when the crate is built with its `meshopt` feature (on by default; it compiles meshoptimizer,
//! a C++ library); without it, asking for that backend is [`DecimateError::MeshoptUnavailable`].
//!
//! Every result carries the prolongation `P` (#V_fine by #V_coarse, ≤ 3 non-negative entries
//! per row summing to 1): the barycentric coordinates of each fine vertex's closest point on
//! the coarse surface, found near the vertex's collapse representative. [`prolongation`]
//! builds it for any pair of meshes; [`representative_prolongation`] is the piecewise-constant
//! alternative.
//!
//! ```
//! use imseg_decimate::{DecimateConfig, Target, decimate_triangles};
//! // A 5×5 planar grid (25 vertices, one boundary loop).
//! let n = 5u32;
//! let positions: Vec<[f64; 3]> = (0..n * n)
//!     .map(|v| [f64::from(v % n), f64::from(v / n), 0.0])
//!     .collect();
//! let mut triangles = Vec::new();
//! for j in 0..n - 1 {
//!     for i in 0..n - 1 {
//!         let v = j * n + i;
//!         triangles.push([v, v + 1, v + n + 1]);
//!         triangles.push([v, v + n + 1, v + n]);
//!     }
//! }
//! let d = decimate_triangles(&triangles, &positions, &DecimateConfig::with_target(Target::Vertices(12)))?;
//! assert!(d.report.n_vertices <= 12);
//! assert_eq!(d.prolongation.shape(), (25, d.report.n_vertices));
//! # Ok::<(), imseg_decimate::DecimateError>(())
//! ```
//!
//! Invariant: this crate never builds a Laplacian; it only moves geometry and connectivity.
#![warn(missing_docs)]

mod collapse;
mod config;
mod decimate;
mod distance;
mod error;
mod geometry;
mod heap;
#[cfg(feature = "meshopt")]
mod meshopt_backend;
mod partition;
mod prolongation;
mod quadric;
mod topology;

pub use config::{DecimateConfig, Decimator, Target};
pub use decimate::{
    DecimateReport, Decimation, decimate, decimate_levels, decimate_levels_triangles,
    decimate_triangles,
};
pub use distance::point_to_surface_distances;
pub use error::DecimateError;
pub use prolongation::{prolongation, representative_prolongation};
