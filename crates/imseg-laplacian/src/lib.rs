//! Discrete Laplace–Beltrami operators on triangle meshes: the cotangent stiffness matrix,
//! lumped mass matrices, the combinatorial graph Laplacian and the seed paper's symmetrized
//! operator.
//!
//! Every function takes libigl's `(V, F)`: `positions: &[[f64; 3]]` (`#V` rows) and
//! `triangles: &[[u32; 3]]` (`#F` rows of 0-based indices). No mesh type is required; for an
//! `imseg_halfedge::HalfedgeMesh`, [`mesh_operators`] builds `L` and `M` in one pass.
//!
//! # Conventions
//!
//! | quantity | shape | sign | units under a uniform scale `s` |
//! |---|---|---|---|
//! | `L` = [`cotan_laplacian`] | `#V` by `#V` | `L_ij = −(cot α_ij + cot β_ij)/2` (one cotangent on boundary edges), `L_ii = −Σ_{j≠i} L_ij`; symmetric PSD, `L·1 = 0`; **minus** libigl's `cotmatrix` | dimensionless: unchanged |
//! | `M` = [`mass_matrix`] | `#V` diagonal entries | `M_ii > 0`, `Σ M_ii` = surface area | area: `× s²` |
//! | eigenvalues of `L x = λ M x` | — | `0 = λ_0 ≤ λ_1 ≤ …` (one 0 per component) | `× 1/s²` |
//! | `D − A` = [`combinatorial_laplacian`] | `#V` by `#V` | `−1` per edge, degree on the diagonal | no geometry |
//! | [`paper_operator`] | `#V` by `#V` | `0.5 L_ij (1/M_ii + 1/M_jj)` | `× 1/s²` |
//!
//! With these signs `fᵀ L f = ∫_S |∇f|² dA ≥ 0` for the piecewise-linear interpolant `f` of
//! vertex values (the Dirichlet energy, without a ½), and the unit sphere's spectrum tends to
//! `l(l+1)` with multiplicity `2l + 1`.
//!
//! # Sparse storage: the interchange type
//!
//! Matrices are `sprs::CsMat<f64>` in **CSR** with `usize` indices, column indices **sorted**
//! within each row and **full symmetric storage** (both triangles stored, not just one). This
//! is what `imseg-lanczos` consumes; because the matrices are symmetric, the same three arrays
//! read as CSC describe the same matrix. The pattern is the mesh's: `nnz = #V + 2#E` on every
//! mesh (closed or not), each edge stored even when its weight is exactly zero, so `L`, `D − A`
//! and [`paper_operator`] share one pattern and can be combined array-wise
//! ([`shifted_stiffness`], `L − σM`, only touches the diagonal).
//!
//! # Degenerate triangles
//!
//! Nothing here returns NaN or inf for finite input. Triangles are first *intrinsically
//! mollified* (Sharp & Crane 2020) when some triangle inequality holds with less than a small
//! margin, then every cotangent is clamped to a bound; [`LaplacianConfig`] sets both and
//! [`LaplacianReport`] says what happened. Non-finite coordinates and out-of-range indices are
//! errors, as is a vertex of zero mass ([`LaplacianError`]).
//!
//! # Example
//!
//! ```
//! use imseg_laplacian::{MassKind, cotan_laplacian, mass_matrix};
//!
//! // A regular tetrahedron.
//! let positions = [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]];
//! let triangles = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]];
//! let l = cotan_laplacian(&positions, &triangles)?;
//! let m = mass_matrix(&positions, &triangles, MassKind::Voronoi)?;
//! assert_eq!(l.nnz(), 4 + 2 * 6);
//! // Every equilateral corner has cot 60° = 1/√3, two per edge, halved.
//! let w = 1.0 / 3f64.sqrt();
//! assert!((l.get(0, 1).unwrap() + w).abs() < 1e-12);
//! assert!((l.get(0, 0).unwrap() - 3.0 * w).abs() < 1e-12);
//! let area: f64 = m.iter().sum();
//! assert!((area - 4.0 * 3f64.sqrt() * 8.0 / 4.0).abs() < 1e-12);
//! # Ok::<(), imseg_laplacian::LaplacianError>(())
//! ```
#![warn(missing_docs)]

mod combinatorial;
mod config;
mod cotan;
mod error;
mod geometry;
mod mass;
mod operators;
mod paper;
mod pattern;
mod shift;
mod validate;

pub use combinatorial::combinatorial_laplacian;
pub use config::{LaplacianConfig, LaplacianReport, PARALLEL_MIN_FACES};
pub use cotan::{cotan_laplacian, cotan_laplacian_with};
pub use error::LaplacianError;
pub use mass::{MassKind, diagonal_csr, mass_matrix, mass_matrix_csr, mass_matrix_with};
pub use operators::{Operators, mesh_operators, operators};
pub use paper::paper_operator;
pub use shift::shifted_stiffness;
pub use validate::{max_asymmetry, max_row_sum};

// Compile and run the README's example with the doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
