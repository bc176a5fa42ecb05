//! Options shared by the stiffness and mass constructions, and the diagnostics they report.

/// How the cotangent constructions treat degenerate and near-degenerate triangles.
///
/// Two safeguards, applied in this order (both are on by default):
///
/// 1. **Intrinsic mollification** (Sharp & Crane 2020, "A Laplacian for Nonmanifold Triangle
///    Meshes", Sec. 4.5): with `ε = mollify_factor × mean edge length`, the smallest `δ ≥ 0` is
///    added to *every* edge length so that each triangle inequality holds with margin `ε`
///    (`l_i + l_j − l_k ≥ ε`). On a mesh whose triangles all satisfy that margin `δ = 0` and
///    nothing changes; otherwise every triangle is evaluated from its mollified lengths
///    (Heron's formula for the area), so the operator stays a valid intrinsic Laplacian.
/// 2. **Clamping**: every corner cotangent is clamped to `[−cot_bound, cot_bound]`. A
///    cotangent that is `0/0` (a corner with a zero-length side) becomes 0. In a triangle where
///    any cotangent was clamped, negative cotangents are then set to 0, so that triangle's
///    contribution stays positive semi-definite. This bounds the weights even with
///    mollification off, and is what guarantees "never NaN or inf".
///
/// With both on, `L` is positive semi-definite for any finite input. The mass of a triangle
/// with a clamped cotangent is split area/3 per corner (see [`crate::MassKind`]).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct LaplacianConfig {
    /// Bound on `|cot|` of any corner angle. Default `1e5` (an angle of about 1e-5 rad, or
    /// within 1e-5 rad of π). Must be positive.
    pub cot_bound: f64,
    /// Mollification margin as a fraction of the mean edge length (the mean over the three
    /// sides of every triangle, so interior edges count twice). Default `1e-5`, the value
    /// suggested by Sharp & Crane. `0.0` turns mollification off.
    pub mollify_factor: f64,
    /// Evaluate the per-triangle geometry with rayon when the mesh has at least
    /// [`PARALLEL_MIN_FACES`] triangles. The scatter into the matrix stays serial, in face
    /// order, so the result is bitwise the same either way. Default `true`.
    pub parallel: bool,
}

/// Below this many triangles the per-face geometry is evaluated serially even when
/// [`LaplacianConfig::parallel`] is set: splitting the work costs more than it saves.
pub const PARALLEL_MIN_FACES: usize = 20_000;

impl Default for LaplacianConfig {
    fn default() -> Self {
        Self {
            cot_bound: 1e5,
            mollify_factor: 1e-5,
            parallel: true,
        }
    }
}

/// What a construction did to degenerate input, returned beside the operator.
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct LaplacianReport {
    /// Number of corner cotangents that hit [`LaplacianConfig::cot_bound`] (or were `0/0`).
    pub n_clamped: usize,
    /// The `δ` added to every edge length by mollification, in length units; `0.0` when no
    /// triangle violated the margin or mollification was off.
    pub mollify_delta: f64,
    /// The margin `ε` mollification asked for, in length units.
    pub mollify_epsilon: f64,
    /// Number of triangles whose (possibly mollified) area is zero.
    pub n_zero_area_faces: usize,
    /// Number of triangles that repeat a vertex index, such as `[4, 4, 7]`. They contribute
    /// nothing to `L` (a self-edge cancels on the diagonal) and nothing to `M` (zero area).
    pub n_repeated_index_faces: usize,
    /// Number of undirected edges whose cotangent weight `(cot α + cot β)/2` is negative, so
    /// `L_ij > 0` (non-Delaunay edges). `L` stays positive semi-definite regardless. Counted
    /// only by the stiffness construction; 0 from the mass construction.
    pub n_negative_weights: usize,
}
