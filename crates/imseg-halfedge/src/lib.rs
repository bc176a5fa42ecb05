//! Halfedge triangle meshes for geometry processing.
//!
//! The crate takes a mesh from a file to a validated, manifold halfedge structure:
//!
//! 1. **Read** a [`TriangleSoup`] with `io` (OBJ, OFF, PLY ASCII/binary, `.gz`).
//! 2. **Clean** it with `clean()`: weld, drop degenerate and duplicate faces,
//!    drop unreferenced vertices, split or reject non-manifold elements. A `CleanReport`
//!    counts every repair and keeps the index maps back to the input numbering.
//! 3. **Build** a `HalfedgeMesh`: connectivity only, with implicit twins (`h ^ 1`) and a
//!    `validate()` that checks the written invariants. Geometry (positions) stays beside it.
//! 4. **Query**: one-rings, boundary loops, components, Euler characteristic and genus, face
//!    areas, normals, corner angles and cotangents.
//!
//! `generators` makes icospheres, tori, grids and 1-to-4 subdivisions for tests and benchmarks.
#![warn(missing_docs)]

pub mod clean;
pub mod error;
pub mod generators;
pub mod geometry;
mod ids;
pub mod io;
pub mod mesh;
mod soup;

pub use clean::{CleanConfig, CleanReport, Cleaned, NonManifoldPolicy, clean};
pub use error::MeshError;
pub use ids::{EdgeId, FaceId, HalfedgeId, VertexId};
pub use mesh::{Components, HalfedgeMesh, OutgoingHalfedges};
pub use soup::TriangleSoup;
