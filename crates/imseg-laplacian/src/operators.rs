//! Both matrices of the generalized eigenproblem `L x = λ M x` from one pass over the
//! triangles, and the `ManifoldMesh` entry point.

use imseg_halfedge::ManifoldMesh;
use sprs::CsMat;

use crate::cotan::assemble;
use crate::geometry::{mesh_geometry, validate_input};
use crate::mass::lump;
use crate::{LaplacianConfig, LaplacianError, LaplacianReport, MassKind};

/// The stiffness and mass matrices of one mesh, built from the same (possibly mollified)
/// triangles.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Operators {
    /// `L`, `#V` by `#V`, as from [`crate::cotan_laplacian_with`].
    pub stiffness: CsMat<f64>,
    /// Diagonal of `M`, `#V` positive entries in units of area, as from
    /// [`crate::mass_matrix_with`].
    pub mass: Vec<f64>,
    /// What was done to degenerate triangles (shared by both matrices).
    pub report: LaplacianReport,
}

/// `L` and `M` together: evaluates every triangle once instead of twice, and guarantees both
/// matrices see the same mollified geometry.
///
/// # Errors
/// As [`crate::cotan_laplacian`] and [`crate::mass_matrix`] (including
/// [`LaplacianError::ZeroMass`]).
///
/// # Panics
/// If `config` is invalid (`cot_bound <= 0`, `mollify_factor` negative or not finite).
pub fn operators(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    kind: MassKind,
    config: &LaplacianConfig,
) -> Result<Operators, LaplacianError> {
    validate_input(positions, triangles)?;
    checked_operators(positions, triangles, kind, config)
}

/// [`operators`] of the validated mesh: its type guarantees what [`operators`] checks first
/// (every index in range, every coordinate finite), so the check is not repeated.
///
/// # Errors
/// As [`operators`] past its input check ([`LaplacianError::ZeroMass`]).
///
/// # Panics
/// If `config` is invalid.
pub fn mesh_operators(
    mesh: &ManifoldMesh,
    kind: MassKind,
    config: &LaplacianConfig,
) -> Result<Operators, LaplacianError> {
    checked_operators(mesh.positions(), mesh.triangles(), kind, config)
}

/// One pass over the triangles of input already checked.
fn checked_operators(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    kind: MassKind,
    config: &LaplacianConfig,
) -> Result<Operators, LaplacianError> {
    let geometry = mesh_geometry(positions, triangles, config);
    let mass = lump(positions.len(), triangles, &geometry.faces, kind)?;
    let (stiffness, n_negative) = assemble(positions.len(), triangles, &geometry.faces);
    let mut report = geometry.report;
    report.n_negative_weights = n_negative;
    Ok(Operators {
        stiffness,
        mass,
        report,
    })
}
