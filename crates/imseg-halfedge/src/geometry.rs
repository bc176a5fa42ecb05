//! Per-face and per-corner geometry of triangle lists.
//!
//! Every function takes `positions: &[[f64; 3]]` (`#V` entries) and `triangles: &[[u32; 3]]`
//! (`#F` entries, e.g. [`crate::HalfedgeMesh::triangles`]), so callers without a halfedge mesh
//! can use them. Lengths and areas are in the units of the positions. Indices must be in range
//! (a caller bug otherwise: the functions panic on out-of-range indices).
//!
//! Cotangents are computed as `dot / |cross|` of the two edge vectors leaving the corner, which
//! is exact up to rounding for every angle and needs no trigonometry (Meyer, Desbrun, Schröder
//! and Barr, "Discrete differential-geometry operators for triangulated 2-manifolds", 2003).

/// The vector from point `from` to point `to`: `to − from`.
#[inline]
#[must_use]
pub fn vector(from: &[f64; 3], to: &[f64; 3]) -> [f64; 3] {
    [to[0] - from[0], to[1] - from[1], to[2] - from[2]]
}

/// Difference `a − b`.
#[inline]
#[must_use]
pub fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Sum `a + b`.
#[inline]
#[must_use]
pub fn add(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Multiple `s · a`.
#[inline]
#[must_use]
pub fn scale(a: &[f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Cross product `u × v`.
#[inline]
#[must_use]
pub fn cross(u: &[f64; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

/// Dot product `u · v`.
#[inline]
#[must_use]
pub fn dot(u: &[f64; 3], v: &[f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// Euclidean length `|u|`.
#[inline]
#[must_use]
pub fn norm(u: &[f64; 3]) -> f64 {
    dot(u, u).sqrt()
}

/// Squared length `|u|²`.
#[inline]
#[must_use]
pub fn norm2(u: &[f64; 3]) -> f64 {
    dot(u, u)
}

/// Squared distance `|a − b|²`.
#[inline]
#[must_use]
pub fn dist2(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    norm2(&sub(a, b))
}

/// Area of the triangle `(a, b, c)`: `|(b − a) × (c − a)| / 2`.
#[inline]
#[must_use]
pub fn triangle_area(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> f64 {
    0.5 * norm(&cross(&vector(a, b), &vector(a, c)))
}

fn corners(positions: &[[f64; 3]], t: &[u32; 3]) -> [[f64; 3]; 3] {
    t.map(|v| positions[v as usize])
}

/// Area of one triangle.
#[must_use]
pub fn face_area(positions: &[[f64; 3]], triangle: &[u32; 3]) -> f64 {
    let [a, b, c] = corners(positions, triangle);
    triangle_area(&a, &b, &c)
}

/// Area of every triangle, `#F` entries.
#[must_use]
pub fn face_areas(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<f64> {
    triangles.iter().map(|t| face_area(positions, t)).collect()
}

/// Unit normal of one triangle, pointing to the side from which its corners run
/// counter-clockwise (right-hand rule). A zero-area triangle gives `[0, 0, 0]`.
#[must_use]
pub fn face_normal(positions: &[[f64; 3]], triangle: &[u32; 3]) -> [f64; 3] {
    let [a, b, c] = corners(positions, triangle);
    let n = cross(&vector(&a, &b), &vector(&a, &c));
    let len = norm(&n);
    if len > 0.0 {
        n.map(|x| x / len)
    } else {
        [0.0; 3]
    }
}

/// Unit normal of every triangle (see [`face_normal`]), `#F` entries.
#[must_use]
pub fn face_normals(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<[f64; 3]> {
    triangles
        .iter()
        .map(|t| face_normal(positions, t))
        .collect()
}

/// Total area of the triangles, summed in face order. Computed at unit scale ([`unit_scale`],
/// exact) and scaled back, so that it neither underflows nor overflows where the true value
/// fits in `f64` (it is `+∞` only when the area itself exceeds `f64::MAX`).
#[must_use]
pub fn surface_area(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> f64 {
    let (area, s) = surface_area_scaled(positions, triangles);
    area / s / s
}

/// The surface area of the mesh scaled by `s = unit_scale(positions)`, and `s`: the area is
/// `area / s²`, also when that exceeds the `f64` range.
#[must_use]
pub fn surface_area_scaled(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> (f64, f64) {
    let s = unit_scale(positions);
    let area = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = corners(positions, t);
            triangle_area_scaled(&a, &b, &c, s)
        })
        .sum();
    (area, s)
}

/// Area of the triangle `(a, b, c)` scaled by `s²`: its edge vectors are multiplied by `s`
/// before the cross product, so for a power of two `s` the result is exactly `s²` times
/// [`triangle_area`] wherever that neither underflows nor overflows.
#[inline]
#[must_use]
pub fn triangle_area_scaled(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], s: f64) -> f64 {
    let u = vector(a, b).map(|x| x * s);
    let v = vector(a, c).map(|x| x * s);
    0.5 * norm(&cross(&u, &v))
}

/// The power of two `s` that brings the box `lo..hi` to a diagonal in `[1, 2)`; `1` for an
/// empty, flat-to-a-point or non-finite box. Multiplying by a power of two is exact in floating
/// point, so scaled computations round exactly as unscaled ones would, without their
/// underflow (coordinates near 1e-160) or overflow (near 1e154 and beyond). The exponent is
/// clamped to ±1000 so that `s` itself is finite and normal.
#[must_use]
pub fn power_of_two_scale(lo: &[f64; 3], hi: &[f64; 3]) -> f64 {
    // Half extents cannot overflow; the hypot-style sum divides by the largest one first.
    let half: [f64; 3] = std::array::from_fn(|k| hi[k] * 0.5 - lo[k] * 0.5);
    let m = half.iter().fold(0.0f64, |m, &e| m.max(e));
    if !(m.is_finite() && m > 0.0) {
        return 1.0;
    }
    let half_diagonal = m * half.iter().map(|e| (e / m) * (e / m)).sum::<f64>().sqrt();
    // half_diagonal · 2^-(e+1) lies in [0.5, 1), so the diagonal in [1, 2).
    let e = half_diagonal.log2().floor() as i32;
    let mut n = -(e + 1);
    // log2 may round across a power of two; correct by one step either way.
    let scaled = |n: i32| half_diagonal * 2f64.powi(n.clamp(-1000, 1000));
    if scaled(n) >= 1.0 {
        n -= 1;
    } else if scaled(n) < 0.5 {
        n += 1;
    }
    2f64.powi(n.clamp(-1000, 1000))
}

/// [`power_of_two_scale`] of the bounding box of `positions`.
#[must_use]
pub fn unit_scale(positions: &[[f64; 3]]) -> f64 {
    let (lo, hi) = bounding_box(positions);
    power_of_two_scale(&lo, &hi)
}

/// Axis-aligned bounding box `(min, max)` of all positions. For no positions, `min` is `+∞`
/// and `max` is `−∞` in every coordinate.
#[must_use]
pub fn bounding_box(positions: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// Vertices whose position another vertex has too, bit for bit (`-0.0` and `0.0` apart): how
/// many vertices exact welding could join, e.g. the corners of an STL file or a soup split
/// along its seams. O(#V log #V).
#[must_use]
pub fn shared_positions(positions: &[[f64; 3]]) -> usize {
    let mut keys: Vec<[u64; 3]> = positions.iter().map(|p| p.map(f64::to_bits)).collect();
    keys.sort_unstable();
    let mut shared = 0;
    let mut i = 0;
    while i < keys.len() {
        let run = keys[i..].iter().take_while(|k| **k == keys[i]).count();
        if run > 1 {
            shared += run;
        }
        i += run;
    }
    shared
}

/// Length of the bounding-box diagonal; `0` for no positions.
#[must_use]
pub fn bbox_diagonal(positions: &[[f64; 3]]) -> f64 {
    if positions.is_empty() {
        return 0.0;
    }
    let (lo, hi) = bounding_box(positions);
    // hypot-style: the half extents cannot overflow, and the largest is divided out first, so
    // the result is finite whenever the diagonal is.
    let half: [f64; 3] = std::array::from_fn(|k| hi[k] * 0.5 - lo[k] * 0.5);
    let m = half.iter().fold(0.0f64, |m, &e| m.max(e));
    if !(m.is_finite() && m > 0.0) {
        return 2.0 * m;
    }
    2.0 * (m * half.iter().map(|e| (e / m) * (e / m)).sum::<f64>().sqrt())
}

/// The interior angle in radians at each corner, `#F` entries of `[θ0, θ1, θ2]` where `θi` is
/// the angle at `triangles[f][i]`. Computed as `atan2(|u × v|, u · v)`, accurate for angles
/// near 0 and π. A corner whose two edges include a zero-length one gets angle 0 (and an
/// exactly collinear triangle has angles 0, 0 and π).
#[must_use]
pub fn corner_angles(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<[f64; 3]> {
    triangles
        .iter()
        .map(|t| {
            let p = corners(positions, t);
            std::array::from_fn(|i| {
                let u = vector(&p[i], &p[(i + 1) % 3]);
                let v = vector(&p[i], &p[(i + 2) % 3]);
                norm(&cross(&u, &v)).atan2(dot(&u, &v))
            })
        })
        .collect()
}

/// Cotangent of the angle at each corner, `#F` entries of `[c0, c1, c2]`; `ci` belongs to the
/// angle at corner `i`, which is opposite the edge from corner `i + 1` to corner `i + 2`
/// (indices mod 3), the edge it weights in the cotangent Laplacian.
///
/// Computed as `(u · v) / |u × v|` with `u`, `v` the edges leaving the corner. For a
/// zero-area triangle (`|u × v| = 0`) all three entries are `0`: such a face contributes no
/// stiffness, which is the limit that keeps the Laplacian finite (clean meshes with
/// [`crate::clean()`] to drop them instead).
#[must_use]
pub fn corner_cotangents(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<[f64; 3]> {
    triangles
        .iter()
        .map(|t| {
            let p = corners(positions, t);
            let twice_area = norm(&cross(&vector(&p[0], &p[1]), &vector(&p[0], &p[2])));
            if twice_area == 0.0 {
                return [0.0; 3];
            }
            std::array::from_fn(|i| {
                let u = vector(&p[i], &p[(i + 1) % 3]);
                let v = vector(&p[i], &p[(i + 2) % 3]);
                // |u × v| is twice the area from every corner; using the common value keeps
                // the three cotangents consistent (they satisfy c0c1 + c1c2 + c2c0 = 1).
                dot(&u, &v) / twice_area
            })
        })
        .collect()
}

/// The Morton (Z-order) code of a point quantized to 21 bits per axis: the bits of `q[0]`,
/// `q[1]`, `q[2]` interleaved (bit `i` of axis `a` at bit `3i + a`). Sorting points by it keeps
/// neighbours in space close in the order, which is what vertex reorderings for cache
/// locality and spatial partitions need. Bits above the 21st are ignored.
#[must_use]
pub fn morton_code(q: [u64; 3]) -> u64 {
    spread_bits(q[0]) | (spread_bits(q[1]) << 1) | (spread_bits(q[2]) << 2)
}

/// The low 21 bits of `x` spread so that bit `i` lands at bit `3i`.
fn spread_bits(mut x: u64) -> u64 {
    x &= 0x1f_ffff;
    x = (x | (x << 32)) & 0x001f_0000_0000_ffff;
    x = (x | (x << 16)) & 0x001f_0000_ff00_00ff;
    x = (x | (x << 8)) & 0x100f_00f0_0f00_f00f;
    x = (x | (x << 4)) & 0x10c3_0c30_c30c_30c3;
    x = (x | (x << 2)) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morton_code_interleaves_the_axes() {
        assert_eq!(spread_bits(0b1), 0b1);
        assert_eq!(spread_bits(0b11), 0b1001);
        assert_eq!(spread_bits(0x1f_ffff).count_ones(), 21);
        assert_eq!(spread_bits(1 << 20), 1 << 60);
        assert_eq!(morton_code([1, 0, 0]), 0b001);
        assert_eq!(morton_code([0, 1, 0]), 0b010);
        assert_eq!(morton_code([0, 0, 1]), 0b100);
        assert_eq!(morton_code([3, 0, 1]), 0b001_101);
        // Bits above 21 are ignored.
        assert_eq!(morton_code([1 << 21, 0, 0]), 0);
    }

    const RIGHT: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    #[test]
    fn shared_positions_count_every_vertex_of_a_repeated_position() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [2.0; 3],
        ];
        assert_eq!(shared_positions(&p), 3);
        assert_eq!(shared_positions(&RIGHT), 0);
    }

    #[test]
    fn right_triangle() {
        let t = [[0u32, 1, 2]];
        assert_eq!(face_areas(&RIGHT, &t), vec![0.5]);
        assert_eq!(face_normals(&RIGHT, &t), vec![[0.0, 0.0, 1.0]]);
        let a = corner_angles(&RIGHT, &t)[0];
        let q = std::f64::consts::FRAC_PI_4;
        assert!((a[0] - 2.0 * q).abs() < 1e-15 && (a[1] - q).abs() < 1e-15);
        let c = corner_cotangents(&RIGHT, &t)[0];
        assert!(c[0].abs() < 1e-15 && (c[1] - 1.0).abs() < 1e-15 && (c[2] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn degenerate_triangle_is_finite() {
        let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        let t = [[0u32, 1, 2]];
        assert_eq!(face_normals(&p, &t), vec![[0.0; 3]]);
        assert_eq!(corner_cotangents(&p, &t), vec![[0.0; 3]]);
        let a = corner_angles(&p, &t)[0];
        assert_eq!(a[0], 0.0);
        assert!((a[1] - std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn bbox_of_nothing() {
        assert_eq!(bbox_diagonal(&[]), 0.0);
        assert_eq!(bbox_diagonal(&RIGHT), 2f64.sqrt());
    }
}
