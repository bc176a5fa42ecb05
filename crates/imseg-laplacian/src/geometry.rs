//! Per-triangle geometry for the cotangent constructions: side lengths, area, corner
//! cotangents, with the mollification and clamping of [`crate::LaplacianConfig`].
//!
//! References: Pinkall & Polthier 1993 (cotangent formula); Sharp & Crane 2020, "A Laplacian
//! for Nonmanifold Triangle Meshes", Sec. 4.5 (intrinsic mollification).
//!
//! Corner `k` of a triangle is opposite the side between corners `k + 1` and `k + 2` (mod 3);
//! `sq_len[k]` is that side's squared length and `cot[k]` the cotangent of the angle at `k`.

use imseg_halfedge::geometry::{cross, dot, sub};
use imseg_halfedge::{FaceId, VertexId};
use rayon::prelude::*;

use crate::{LaplacianConfig, LaplacianError, LaplacianReport, PARALLEL_MIN_FACES};

/// The geometry of one triangle as the assemblies need it.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct FaceGeometry {
    /// Clamped cotangent of the angle at each corner.
    pub cot: [f64; 3],
    /// Squared length of the side opposite each corner (mollified when `δ > 0`).
    pub sq_len: [f64; 3],
    /// Area (mollified when `δ > 0`).
    pub area: f64,
    /// Corner with an angle above 90° (`cos < 0`), if any.
    pub obtuse: Option<u8>,
    /// Number of corner cotangents clamped in this triangle.
    pub n_clamped: u8,
}

/// All per-face geometry of a mesh plus the report of what was done to it.
#[derive(Debug)]
pub(crate) struct MeshGeometry {
    pub faces: Vec<FaceGeometry>,
    pub report: LaplacianReport,
}

/// Checks positions are finite and indices in range, the preconditions of every construction.
pub(crate) fn validate_input(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
) -> Result<(), LaplacianError> {
    if let Some(v) = positions
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        return Err(LaplacianError::NonFinite {
            vertex: VertexId::new(v),
        });
    }
    validate_indices(positions.len(), triangles)
}

/// Checks every index is below `n_vertices`.
pub(crate) fn validate_indices(
    n_vertices: usize,
    triangles: &[[u32; 3]],
) -> Result<(), LaplacianError> {
    for (f, t) in triangles.iter().enumerate() {
        for &index in t {
            if index as usize >= n_vertices {
                return Err(LaplacianError::IndexOutOfRange {
                    face: FaceId::new(f),
                    index,
                    n_vertices,
                });
            }
        }
    }
    Ok(())
}

/// `cos/sin`-style ratio `num / twice_area`, clamped to `±bound`; `0/0` gives 0.
/// Returns the value and whether it was clamped.
#[inline]
fn clamped_cot(num: f64, twice_area: f64, bound: f64) -> (f64, bool) {
    let raw = num / twice_area;
    // `!(a <= b)` also catches NaN from 0/0.
    if raw.abs() <= bound {
        (raw, false)
    } else if num > 0.0 {
        (bound, true)
    } else if num < 0.0 {
        (-bound, true)
    } else {
        (0.0, true)
    }
}

/// Side vectors' squared lengths of one triangle, opposite each corner.
#[inline]
fn side_sq_lengths(p: [[f64; 3]; 3]) -> [f64; 3] {
    let mut sq = [0.0; 3];
    for k in 0..3 {
        let e = sub(&p[(k + 2) % 3], &p[(k + 1) % 3]);
        sq[k] = dot(&e, &e);
    }
    sq
}

/// Extrinsic evaluation: dot and cross products of the embedded side vectors, which is more
/// accurate than going through lengths when the triangle is well shaped.
fn extrinsic_face(p: [[f64; 3]; 3], bound: f64) -> FaceGeometry {
    let c = cross(&sub(&p[1], &p[0]), &sub(&p[2], &p[0]));
    let twice_area = dot(&c, &c).sqrt();
    let mut g = FaceGeometry {
        sq_len: side_sq_lengths(p),
        area: 0.5 * twice_area,
        ..FaceGeometry::default()
    };
    for k in 0..3 {
        let num = dot(&sub(&p[(k + 1) % 3], &p[k]), &sub(&p[(k + 2) % 3], &p[k]));
        finish_corner(&mut g, k, num, twice_area, bound);
    }
    keep_degenerate_face_psd(&mut g);
    g
}

/// Intrinsic evaluation from side lengths `l` (already mollified).
fn intrinsic_face(l: [f64; 3], bound: f64) -> FaceGeometry {
    let sq = [l[0] * l[0], l[1] * l[1], l[2] * l[2]];
    let twice_area = 2.0 * heron_area(l);
    let mut g = FaceGeometry {
        sq_len: sq,
        area: 0.5 * twice_area,
        ..FaceGeometry::default()
    };
    for k in 0..3 {
        // Law of cosines: the dot product of the two sides at corner k.
        let num = 0.5 * (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]);
        finish_corner(&mut g, k, num, twice_area, bound);
    }
    keep_degenerate_face_psd(&mut g);
    g
}

#[inline]
fn finish_corner(g: &mut FaceGeometry, k: usize, num: f64, twice_area: f64, bound: f64) {
    let (cot, clamped) = clamped_cot(num, twice_area, bound);
    g.cot[k] = cot;
    g.n_clamped += u8::from(clamped);
    if num < 0.0 {
        g.obtuse = Some(k as u8);
    }
}

/// In a triangle where a cotangent was clamped the three cotangents no longer satisfy
/// `cot a cot b + cot b cot c + cot c cot a = 1`, and the face's energy
/// `½ Σ cot_k (f_i − f_j)²` can become indefinite (the clamped collinear triangle `(B, −B, B)`
/// is). Dropping its negative cotangents makes every weight non-negative, so the face stays
/// positive semi-definite.
#[inline]
fn keep_degenerate_face_psd(g: &mut FaceGeometry) {
    if g.n_clamped > 0 {
        for c in &mut g.cot {
            *c = c.max(0.0);
        }
    }
}

/// Area from side lengths by Kahan's numerically stable form of Heron's formula
/// ("Miscalculating Area and Angles of a Needle-like Triangle", 2014). Returns 0 when rounding
/// makes the lengths violate the triangle inequality.
pub(crate) fn heron_area(l: [f64; 3]) -> f64 {
    let mut s = l;
    // Kahan's form needs a >= b >= c.
    s.sort_by(|x, y| y.total_cmp(x));
    let [a, b, c] = s;
    let prod = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    if prod > 0.0 { 0.25 * prod.sqrt() } else { 0.0 }
}

/// Evaluates every triangle of the mesh under `config`. Input must already be validated.
pub(crate) fn mesh_geometry(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    config: &LaplacianConfig,
) -> MeshGeometry {
    assert!(
        config.cot_bound > 0.0,
        "LaplacianConfig::cot_bound must be positive, got {}",
        config.cot_bound
    );
    assert!(
        config.mollify_factor >= 0.0 && config.mollify_factor.is_finite(),
        "LaplacianConfig::mollify_factor must be finite and >= 0, got {}",
        config.mollify_factor
    );
    let parallel = config.parallel && triangles.len() >= PARALLEL_MIN_FACES;
    let corners = |t: &[u32; 3]| {
        [
            positions[t[0] as usize],
            positions[t[1] as usize],
            positions[t[2] as usize],
        ]
    };

    // First pass: the extrinsic geometry of every face, which is final unless mollification
    // finds a triangle without the margin (rare on real meshes).
    let bound = config.cot_bound;
    let extrinsic = |t: &[u32; 3]| extrinsic_face(corners(t), bound);
    let mut faces: Vec<FaceGeometry> = if parallel {
        triangles.par_iter().map(extrinsic).collect()
    } else {
        triangles.iter().map(extrinsic).collect()
    };

    let (epsilon, delta) = if config.mollify_factor > 0.0 && !faces.is_empty() {
        mollify_delta(&faces, config.mollify_factor)
    } else {
        (0.0, 0.0)
    };
    if delta > 0.0 {
        let intrinsic = |g: &mut FaceGeometry| {
            let l = g.sq_len.map(|sq| sq.sqrt() + delta);
            *g = intrinsic_face(l, bound);
        };
        if parallel {
            faces.par_iter_mut().for_each(intrinsic);
        } else {
            faces.iter_mut().for_each(intrinsic);
        }
    }

    let mut report = LaplacianReport {
        mollify_delta: delta,
        mollify_epsilon: epsilon,
        ..LaplacianReport::default()
    };
    for (g, t) in faces.iter().zip(triangles) {
        report.n_clamped += usize::from(g.n_clamped);
        report.n_zero_area_faces += usize::from(g.area == 0.0);
        report.n_repeated_index_faces += usize::from(t[0] == t[1] || t[1] == t[2] || t[0] == t[2]);
    }
    MeshGeometry { faces, report }
}

/// Returns `(ε, δ)`: the requested margin and the smallest shift of all lengths achieving it,
/// `δ = max(0, ε − min over faces and corners of (l_i + l_j − l_k))`. Serial, in face order, so
/// `ε` (a sum) does not depend on the thread count.
fn mollify_delta(faces: &[FaceGeometry], factor: f64) -> (f64, f64) {
    let mut sum = 0.0;
    let mut min_margin = f64::INFINITY;
    for g in faces {
        let l = g.sq_len.map(f64::sqrt);
        sum += l[0] + l[1] + l[2];
        for k in 0..3 {
            min_margin = min_margin.min(l[(k + 1) % 3] + l[(k + 2) % 3] - l[k]);
        }
    }
    let epsilon = factor * sum / (3.0 * faces.len() as f64);
    (epsilon, (epsilon - min_margin).max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilateral_cotangents_are_one_over_sqrt3() {
        let s = 3.0_f64.sqrt();
        let p = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, s, 0.0]];
        let g = extrinsic_face(p, 1e5);
        for k in 0..3 {
            assert!((g.cot[k] - 1.0 / s).abs() < 1e-15);
            assert!((g.sq_len[k] - 4.0).abs() < 1e-14);
        }
        assert!((g.area - s).abs() < 1e-15);
        assert_eq!(g.obtuse, None);
        // The intrinsic path must agree on a good triangle.
        let h = intrinsic_face([2.0, 2.0, 2.0], 1e5);
        for k in 0..3 {
            assert!((h.cot[k] - g.cot[k]).abs() < 1e-14);
        }
        assert!((h.area - g.area).abs() < 1e-14);
    }

    #[test]
    fn degenerate_corners_clamp_without_nan() {
        // Two coincident vertices: corner 2 sees a zero angle, corners 0 and 1 are 0/0.
        let p = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
        let g = extrinsic_face(p, 1e5);
        assert_eq!(g.cot[2], 1e5);
        assert!(g.cot.iter().all(|c| c.is_finite()));
        assert_eq!(g.area, 0.0);
        // Collinear, distinct: the middle corner is 180 degrees.
        let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [3.0, 0.0, 0.0]];
        let g = extrinsic_face(p, 1e5);
        // The 180° corner's −1e5 is dropped to keep the face positive semi-definite.
        assert_eq!(g.cot, [1e5, 0.0, 1e5]);
        assert_eq!(g.n_clamped, 3);
    }

    #[test]
    fn heron_matches_cross_product() {
        assert!((heron_area([3.0, 4.0, 5.0]) - 6.0).abs() < 1e-14);
        assert_eq!(heron_area([1.0, 1.0, 2.0]), 0.0);
        assert_eq!(heron_area([1.0, 1.0, 3.0]), 0.0);
    }
}
