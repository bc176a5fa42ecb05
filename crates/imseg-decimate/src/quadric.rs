//! Error quadrics (Garland & Heckbert 1997).
//!
//! M. Garland, P. S. Heckbert, "Surface simplification using quadric error metrics",
//! SIGGRAPH 1997. A plane `n·x + d = 0` (unit `n`) with weight `w` contributes
//! `w (n·x + d)²` = `xᵀ (w n nᵀ) x + 2 (w d n)·x + w d²`; a vertex quadric is the sum over the
//! planes of its incident triangles (area weighted) and of the boundary constraint planes.

use crate::geometry::{add, dist2, dot, scale};

/// A symmetric quadric `Q(x) = xᵀ A x + 2 bᵀ x + c` plus the total area weight `w` of the
/// face planes it sums (used to turn `Q` into a squared distance, `Q / w`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Quadric {
    /// Upper triangle of `A`: a00, a01, a02, a11, a12, a22.
    a: [f64; 6],
    b: [f64; 3],
    c: f64,
    /// Total area weight of face planes (boundary planes do not count).
    pub(crate) w: f64,
}

impl Quadric {
    /// The quadric of the plane through `point` with unit normal `n`, weighted `weight`.
    /// `counts_area` adds `weight` to the normalizing area `w`.
    pub(crate) fn plane(n: [f64; 3], point: [f64; 3], weight: f64, counts_area: bool) -> Self {
        let d = -dot(&n, &point);
        let [x, y, z] = n;
        Self {
            a: [
                weight * x * x,
                weight * x * y,
                weight * x * z,
                weight * y * y,
                weight * y * z,
                weight * z * z,
            ],
            b: scale(&n, weight * d),
            c: weight * d * d,
            w: if counts_area { weight } else { 0.0 },
        }
    }

    /// `self += other`.
    #[inline]
    pub(crate) fn add_assign(&mut self, o: &Self) {
        for k in 0..6 {
            self.a[k] += o.a[k];
        }
        for k in 0..3 {
            self.b[k] += o.b[k];
        }
        self.c += o.c;
        self.w += o.w;
    }

    /// `self + other`.
    #[inline]
    pub(crate) fn sum(&self, o: &Self) -> Self {
        let mut s = *self;
        s.add_assign(o);
        s
    }

    /// `Q(x)`, clamped at 0 (rounding can make it slightly negative).
    #[inline]
    pub(crate) fn eval(&self, x: [f64; 3]) -> f64 {
        let [a00, a01, a02, a11, a12, a22] = self.a;
        let [p, q, r] = x;
        let ax = [
            a00 * p + a01 * q + a02 * r,
            a01 * p + a11 * q + a12 * r,
            a02 * p + a12 * q + a22 * r,
        ];
        (dot(&x, &ax) + 2.0 * dot(&self.b, &x) + self.c).max(0.0)
    }

    /// The minimizer of `Q`, solving `A x = −b`, when `A` is well conditioned: `|det A|`
    /// at least `1e-9 · ‖A‖³` (max-entry norm), i.e. the two smaller eigenvalues are not
    /// negligible against the largest. `None` otherwise (flat or crease neighbourhoods).
    pub(crate) fn minimizer(&self) -> Option<[f64; 3]> {
        let [a00, a01, a02, a11, a12, a22] = self.a;
        // Cofactors of the symmetric matrix.
        let c00 = a11 * a22 - a12 * a12;
        let c01 = a02 * a12 - a01 * a22;
        let c02 = a01 * a12 - a02 * a11;
        let c11 = a00 * a22 - a02 * a02;
        let c12 = a01 * a02 - a00 * a12;
        let c22 = a00 * a11 - a01 * a01;
        let det = a00 * c00 + a01 * c01 + a02 * c02;
        let s = self.a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if s == 0.0 || det.is_nan() || det.abs() <= 1e-9 * s * s * s {
            return None;
        }
        let inv = 1.0 / det;
        let [b0, b1, b2] = self.b;
        let x = [
            -(c00 * b0 + c01 * b1 + c02 * b2) * inv,
            -(c01 * b0 + c11 * b1 + c12 * b2) * inv,
            -(c02 * b0 + c12 * b1 + c22 * b2) * inv,
        ];
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

/// Where a collapse of edge `(a, b)` puts the merged vertex, and which endpoint id survives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Placement {
    /// New position.
    pub(crate) position: [f64; 3],
    /// Quadric cost `Q(position)` (squared length times area units).
    pub(crate) cost: f64,
    /// Whether the surviving id is `a` (else `b`).
    pub(crate) keep_a: bool,
}

/// Best placement for merging vertices `a` and `b` (positions `pa`, `pb`, quadric `q` =
/// their sum). The optimal point is used only if it lies within one edge length of the
/// midpoint (farther means the system was nearly singular in a way the determinant test
/// missed); otherwise the cheapest of `pa`, `pb`, midpoint, ties in that order. The
/// surviving id is the endpoint whose position is kept, else the nearer endpoint, ties to `a`.
pub(crate) fn place(q: &Quadric, pa: [f64; 3], pb: [f64; 3], optimal: bool) -> Placement {
    let mid = scale(&add(&pa, &pb), 0.5);
    if optimal {
        if let Some(x) = q.minimizer() {
            if dist2(&x, &mid) <= dist2(&pa, &pb) {
                return Placement {
                    position: x,
                    cost: q.eval(x),
                    keep_a: dist2(&x, &pa) <= dist2(&x, &pb),
                };
            }
        }
    }
    let ca = q.eval(pa);
    let cb = q.eval(pb);
    let cm = q.eval(mid);
    if ca <= cb && ca <= cm {
        Placement {
            position: pa,
            cost: ca,
            keep_a: true,
        }
    } else if cb <= cm {
        Placement {
            position: pb,
            cost: cb,
            keep_a: false,
        }
    } else {
        Placement {
            position: mid,
            cost: cm,
            keep_a: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_quadric_is_squared_distance() {
        let q = Quadric::plane([0.0, 0.0, 1.0], [0.0, 0.0, 2.0], 3.0, true);
        assert!((q.eval([5.0, -1.0, 5.0]) - 3.0 * 9.0).abs() < 1e-12);
        assert_eq!(q.w, 3.0);
    }

    #[test]
    fn three_planes_meet_at_their_corner() {
        let mut q = Quadric::plane([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 1.0, true);
        q.add_assign(&Quadric::plane([0.0, 1.0, 0.0], [0.0, 2.0, 0.0], 1.0, true));
        q.add_assign(&Quadric::plane([0.0, 0.0, 1.0], [0.0, 0.0, 3.0], 1.0, true));
        let x = q.minimizer().expect("well conditioned");
        for (got, want) in x.iter().zip([1.0, 2.0, 3.0]) {
            assert!((got - want).abs() < 1e-12);
        }
        assert!(q.eval(x) < 1e-20);
    }

    #[test]
    fn single_plane_is_singular_and_falls_back_to_an_endpoint() {
        let q = Quadric::plane([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], 1.0, true);
        assert!(q.minimizer().is_none());
        let p = place(&q, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], true);
        assert_eq!(p.position, [0.0, 0.0, 0.0]);
        assert!(p.keep_a);
    }
}
