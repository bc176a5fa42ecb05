//! Lumped (diagonal) mass matrices: mixed Voronoi and barycentric areas.
//!
//! References: Meyer, Desbrun, Schröder & Barr 2003, "Discrete Differential-Geometry Operators
//! for Triangulated 2-Manifolds", Sec. 3.3 and Fig. 4 (mixed Voronoi area); libigl
//! `massmatrix` with `MASSMATRIX_TYPE_VORONOI`, which this matches.

use imseg_halfedge::VertexId;
use sprs::CsMat;

use crate::geometry::{FaceGeometry, mesh_geometry, validate_input};
use crate::{LaplacianConfig, LaplacianError, LaplacianReport};

/// Which area each vertex is given in the lumped mass matrix.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MassKind {
    /// Mixed Voronoi area (Meyer et al. 2003), the same as libigl's `MASSMATRIX_TYPE_VORONOI`:
    /// in a non-obtuse triangle each corner gets its Voronoi area
    /// `(|e_ij|² cot γ_k + |e_ik|² cot γ_j)/8`; in an obtuse triangle the obtuse corner gets
    /// `area/2` and the other two `area/4`. A right angle counts as non-obtuse (both rules agree
    /// there). A triangle in which a cotangent was clamped gets `area/3` per corner, since its
    /// Voronoi split is meaningless.
    #[default]
    Voronoi,
    /// Barycentric lumping: `area/3` to each corner.
    Barycentric,
}

impl MassKind {
    /// Every kind, in the order the command line lists them.
    pub const ALL: [MassKind; 2] = [MassKind::Voronoi, MassKind::Barycentric];

    /// The kind's name on the command line, in reports and in the Python bindings.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            MassKind::Voronoi => "voronoi",
            MassKind::Barycentric => "barycentric",
        }
    }
}

/// `--mass voronoi|barycentric` (the `clap` feature).
#[cfg(feature = "clap")]
impl clap::ValueEnum for MassKind {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self {
            MassKind::Voronoi => {
                "Mixed Voronoi areas (Meyer et al. 2003), as libigl's MASSMATRIX_TYPE_VORONOI"
            }
            MassKind::Barycentric => "Barycentric lumped areas (area / 3 per corner)",
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

/// The lumped mass matrix `M` as its diagonal, with the default [`LaplacianConfig`].
///
/// * Returns `#V` entries `M_ii > 0`, in units of area (length²): `M` scales by `s²` under a
///   uniform scale `s`, and `Σ_i M_ii` is the total surface area for both kinds (up to
///   mollification, which only acts on degenerate input).
///
/// # Errors
/// [`LaplacianError::NonFinite`], [`LaplacianError::IndexOutOfRange`] as for
/// [`crate::cotan_laplacian`], and [`LaplacianError::ZeroMass`] for the first vertex with zero
/// mass (unreferenced, or only in zero-area triangles): the generalized eigenproblem needs `M`
/// positive definite.
pub fn mass_matrix(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    kind: MassKind,
) -> Result<Vec<f64>, LaplacianError> {
    mass_matrix_with(positions, triangles, kind, &LaplacianConfig::default()).map(|(m, _)| m)
}

/// [`mass_matrix`] with explicit options. Use the same `config` as for the stiffness matrix so
/// both see the same (possibly mollified) triangles.
///
/// # Errors
/// As [`mass_matrix`].
///
/// # Panics
/// If `config` is invalid (`cot_bound <= 0`, `mollify_factor` negative or not finite).
pub fn mass_matrix_with(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    kind: MassKind,
    config: &LaplacianConfig,
) -> Result<(Vec<f64>, LaplacianReport), LaplacianError> {
    validate_input(positions, triangles)?;
    let geometry = mesh_geometry(positions, triangles, config);
    let mass = lump(positions.len(), triangles, &geometry.faces, kind)?;
    Ok((mass, geometry.report))
}

/// Sums the corner areas of already evaluated faces; fails on the first zero-mass vertex.
pub(crate) fn lump(
    n_vertices: usize,
    triangles: &[[u32; 3]],
    faces: &[FaceGeometry],
    kind: MassKind,
) -> Result<Vec<f64>, LaplacianError> {
    let mut mass = vec![0.0; n_vertices];
    for (t, g) in triangles.iter().zip(faces) {
        let share = corner_areas(g, kind);
        for k in 0..3 {
            mass[t[k] as usize] += share[k];
        }
    }
    match mass.iter().position(|&m| m <= 0.0) {
        Some(v) => Err(LaplacianError::ZeroMass {
            vertex: VertexId::new(v),
        }),
        None => Ok(mass),
    }
}

/// [`mass_matrix`] as a `#V` by `#V` diagonal CSR matrix.
///
/// # Errors
/// As [`mass_matrix`].
pub fn mass_matrix_csr(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    kind: MassKind,
) -> Result<CsMat<f64>, LaplacianError> {
    mass_matrix(positions, triangles, kind).map(|m| diagonal_csr(&m))
}

/// A diagonal matrix `diag(d)` in CSR, `d.len()` by `d.len()`, one stored entry per row.
#[must_use]
pub fn diagonal_csr(d: &[f64]) -> CsMat<f64> {
    let n = d.len();
    CsMat::new((n, n), (0..=n).collect(), (0..n).collect(), d.to_vec())
}

/// The area each corner of one triangle receives.
fn corner_areas(g: &FaceGeometry, kind: MassKind) -> [f64; 3] {
    let third = g.area / 3.0;
    match kind {
        MassKind::Barycentric => [third; 3],
        MassKind::Voronoi if g.n_clamped > 0 => [third; 3],
        MassKind::Voronoi => match g.obtuse {
            Some(o) => {
                let mut a = [0.25 * g.area; 3];
                a[o as usize] = 0.5 * g.area;
                a
            }
            None => {
                let mut a = [0.0; 3];
                for i in 0..3 {
                    let j = (i + 1) % 3;
                    let k = (i + 2) % 3;
                    // Side (i, j) is opposite k, side (i, k) is opposite j.
                    a[i] = (g.sq_len[k] * g.cot[k] + g.sq_len[j] * g.cot[j]) / 8.0;
                }
                a
            }
        },
    }
}
