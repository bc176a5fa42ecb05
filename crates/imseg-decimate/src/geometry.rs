//! Small fixed-size vector kernels on `[f64; 3]`: triangle normals, areas, the shape quality
//! measure and the closest point on a triangle.
//!
//! Closest point on a triangle: C. Ericson, *Real-Time Collision Detection*, Morgan Kaufmann
//! 2005, Sec. 5.1.5 (Voronoi-region classification, returning barycentric coordinates).
//!
//! The basic vector operations are the mesh crate's, re-exported for this crate.

pub(crate) use imseg_halfedge::geometry::{add, cross, dist2, dot, norm2, scale, sub};

/// Twice-area normal `(b − a) × (c − a)` of a counter-clockwise triangle (not normalized).
#[inline]
pub(crate) fn area_normal(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    cross(&sub(&b, &a), &sub(&c, &a))
}

/// Shape quality `4√3 · area / (|ab|² + |bc|² + |ca|²)`: 1 for an equilateral triangle, 0 for a
/// degenerate one, scale invariant.
#[inline]
pub(crate) fn triangle_quality(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let e2 = dist2(&a, &b) + dist2(&b, &c) + dist2(&c, &a);
    if e2 <= 0.0 {
        return 0.0;
    }
    // 4√3 · (|n| / 2) / Σ|e|² = 2√3 · |n| / Σ|e|².
    2.0 * 3f64.sqrt() * norm2(&area_normal(a, b, c)).sqrt() / e2
}

/// Barycentric coordinates `[α, β, γ]` (non-negative, summing to 1) of the point of triangle
/// `abc` closest to `p`, so that the closest point is `α a + β b + γ c`.
///
/// Degenerate triangles fall back to the closest of the three corners or edges that Ericson's
/// classification reaches, which is still a point of the (degenerate) triangle.
pub(crate) fn closest_point_barycentric(
    p: [f64; 3],
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
) -> [f64; 3] {
    let ab = sub(&b, &a);
    let ac = sub(&c, &a);
    let ap = sub(&p, &a);
    let d1 = dot(&ab, &ap);
    let d2 = dot(&ac, &ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    let bp = sub(&p, &b);
    let d3 = dot(&ab, &bp);
    let d4 = dot(&ac, &bp);
    if d3 >= 0.0 && d4 <= d3 {
        return [0.0, 1.0, 0.0];
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return [1.0 - v, v, 0.0];
    }
    let cp = sub(&p, &c);
    let d5 = dot(&ab, &cp);
    let d6 = dot(&ac, &cp);
    if d6 >= 0.0 && d5 <= d6 {
        return [0.0, 0.0, 1.0];
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return [1.0 - w, 0.0, w];
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return [0.0, 1.0 - w, w];
    }
    let denom = va + vb + vc;
    if denom <= 0.0 || !denom.is_finite() {
        // A degenerate (zero-area) triangle that no region test caught: take the nearest corner.
        let da = dist2(&p, &a);
        let db = dist2(&p, &b);
        let dc = dist2(&p, &c);
        return if da <= db && da <= dc {
            [1.0, 0.0, 0.0]
        } else if db <= dc {
            [0.0, 1.0, 0.0]
        } else {
            [0.0, 0.0, 1.0]
        };
    }
    let v = vb / denom;
    let w = vc / denom;
    [1.0 - v - w, v, w]
}

/// The point `α a + β b + γ c`.
#[inline]
pub(crate) fn barycentric_point(w: [f64; 3], a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    add(&add(&scale(&a, w[0]), &scale(&b, w[1])), &scale(&c, w[2]))
}

/// Axis-aligned bounding box `(min, max)` of a point set; `None` when empty.
pub(crate) fn bounding_box(points: &[[f64; 3]]) -> Option<([f64; 3], [f64; 3])> {
    let first = *points.first()?;
    let mut lo = first;
    let mut hi = first;
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    Some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilateral_quality_is_one_and_degenerate_is_zero() {
        let q = triangle_quality(
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 3f64.sqrt() / 2.0, 0.0],
        );
        assert!((q - 1.0).abs() < 1e-12);
        let z = triangle_quality([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]);
        assert_eq!(z, 0.0);
    }

    #[test]
    fn closest_point_regions() {
        let a = [0.0, 0.0, 0.0];
        let b = [1.0, 0.0, 0.0];
        let c = [0.0, 1.0, 0.0];
        // Interior point above the plane: exact barycentrics of its foot.
        let w = closest_point_barycentric([0.25, 0.5, 3.0], a, b, c);
        assert!((w[0] - 0.25).abs() < 1e-15 && (w[1] - 0.25).abs() < 1e-15);
        assert!((w[2] - 0.5).abs() < 1e-15);
        // Beyond corner b.
        assert_eq!(
            closest_point_barycentric([2.0, -1.0, 0.0], a, b, c),
            [0.0, 1.0, 0.0]
        );
        // Beyond edge bc: foot at the midpoint of bc.
        let w = closest_point_barycentric([1.0, 1.0, 0.0], a, b, c);
        assert!(w[0].abs() < 1e-15 && (w[1] - 0.5).abs() < 1e-15 && (w[2] - 0.5).abs() < 1e-15);
        // Beyond edge ab.
        let w = closest_point_barycentric([0.3, -2.0, 1.0], a, b, c);
        assert!((w[1] - 0.3).abs() < 1e-15 && w[2] == 0.0);
    }
}
