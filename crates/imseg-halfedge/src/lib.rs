//! Halfedge triangle meshes for geometry processing.
//!
//! The crate takes a mesh from a file to a validated, manifold halfedge structure:
//!
//! 1. **Read** a [`TriangleSoup`] with [`io`] (OBJ, OFF, PLY ASCII/binary, `.gz`).
//! 2. **Clean** it with [`clean()`]: weld (opt-in), drop degenerate and duplicate faces, split or
//!    reject non-manifold edges and vertices, orient every component consistently (and closed
//!    ones outwards), drop unreferenced vertices. The result is a [`ManifoldMesh`], the type
//!    the rest of the workspace takes: it carries those guarantees and builds its topology
//!    once, on first use ([`topology`]: faces around vertices, faces across edges,
//!    components; [`dual`]: the dual graph with edge lengths and dihedral angles). The
//!    [`CleanReport`] counts every repair and keeps the index maps back to the input numbering.
//! 3. **Build** a [`HalfedgeMesh`] with [`ManifoldMesh::halfedge`] or
//!    [`HalfedgeMesh::from_triangles`] when halfedge navigation is wanted: connectivity only,
//!    with implicit twins (`h ^ 1`), boundary halfedges, and a [`HalfedgeMesh::validate`] that
//!    checks the invariants written in [`mesh`]. Positions stay beside it as `&[[f64; 3]]`.
//! 4. **Query**: next / prev / twin / tail / tip / face, one-ring iterators, boundary loops,
//!    components, Euler characteristic and genus per component; [`geometry`] has face areas,
//!    normals, corner angles and cotangents over plain `(positions, triangles)`.
//!
//! [`generators`] makes icospheres, tori, grids, a tetrahedron, a cube, a Möbius strip and 1-to-4
//! subdivisions (midpoint or Loop) for tests and benchmarks.
//!
//! ```
//! use imseg_halfedge::{clean, generators, CleanConfig};
//!
//! let soup = generators::torus(2.0, 0.5, 32, 16);
//! let cleaned = clean(&soup, &CleanConfig::default())?;
//! assert!(cleaned.report.is_clean());
//! let mesh = cleaned.mesh.halfedge()?;
//! mesh.validate()?;
//! assert_eq!(mesh.genus(), vec![Some(1)]);
//! # Ok::<(), imseg_halfedge::MeshError>(())
//! ```
#![warn(missing_docs)]

pub mod clean;
pub mod dual;
pub mod error;
pub mod generators;
pub mod geometry;
mod ids;
pub mod io;
pub mod manifold;
pub mod mesh;
pub mod parts;
mod soup;
pub mod topology;
pub mod union_find;

pub use clean::{CleanConfig, CleanReport, Cleaned, NonManifoldPolicy, clean};
pub use dual::{DualEdge, DualGraph, dual_graph};
pub use error::MeshError;
pub use ids::{EdgeId, FaceId, HalfedgeId, VertexId};
pub use manifold::ManifoldMesh;
pub use mesh::{Components, HalfedgeMesh, OutgoingHalfedges};
pub use soup::TriangleSoup;
pub use union_find::{ParityUnionFind, UnionFind};
