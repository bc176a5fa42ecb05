//! Meshes far from unit size are solved at unit size.
//!
//! The operators are scale-covariant: scaling the positions by `s` multiplies the mass matrix
//! by `s²`, leaves the cotangent stiffness alone, so the eigenvalues are divided by `s²` and the
//! M-orthonormal eigenvectors by `s`. A mesh whose bounding-box diagonal is outside
//! [`SAFE_DIAGONAL`] (about 1e-6 to 1e6 in its own units) is scaled by a power of two (exact in
//! floating point) to a diagonal in `[1, 2)` before anything is built, and the results are
//! scaled back, so that any finite input works: at 1e-160 the triangle areas would underflow
//! to zero, at 1e154 they overflow. Inside the range nothing is scaled, because the solver's
//! residual `‖Lx − λMx‖ / ((|λ| + 1) ‖x‖)` is not scale-free, so results of ordinary meshes stay
//! exactly what they were.

use imseg_halfedge::geometry::unit_scale;
use imseg_lanczos::Eigenpairs;

use crate::band::Band;
use crate::gaps::GapRule;
use crate::pipeline::Segmentation;

/// Diagonals (in the mesh's units) solved without scaling: `[2⁻²⁰, 2²⁰]`.
pub const SAFE_DIAGONAL: (f64, f64) = (1.0 / 1_048_576.0, 1_048_576.0);

/// The power of two to multiply positions by before solving (1 inside [`SAFE_DIAGONAL`]).
pub(crate) fn solve_scale(positions: &[[f64; 3]]) -> f64 {
    let s = unit_scale(positions);
    // s brings the diagonal to [1, 2): the diagonal lies in [1/s, 2/s).
    let (lo, hi) = SAFE_DIAGONAL;
    if 1.0 / s >= lo && 2.0 / s <= hi {
        1.0
    } else {
        s
    }
}

/// `positions` multiplied by `s`.
pub(crate) fn scaled(positions: &[[f64; 3]], s: f64) -> Vec<[f64; 3]> {
    positions.iter().map(|p| p.map(|c| c * s)).collect()
}

/// Eigenpairs of the mesh scaled by `s`, taken back to the mesh's units.
pub(crate) fn unscale_pairs(pairs: &mut Eigenpairs, s: f64) {
    for l in &mut pairs.eigenvalues {
        *l *= s * s;
    }
    for x in pairs.eigenvectors.as_mut_slice() {
        *x *= s;
    }
}

/// A band of the mesh scaled by `s`, taken back to the mesh's units (the proxy too).
pub(crate) fn unscale_band(band: &mut Band, s: f64) {
    unscale_pairs(&mut band.pairs, s);
    if let Some(d) = &mut band.proxy {
        for p in &mut d.positions {
            *p = p.map(|c| c / s);
        }
    }
}

/// A segmentation of the mesh scaled by `s`, taken back to the mesh's units.
pub(crate) fn unscale_segmentation(r: &mut Segmentation, s: f64, rule: GapRule) {
    let s2 = s * s;
    unscale_band(&mut r.band, s);
    for c in &mut r.candidates {
        c.gap *= s2;
        if rule == GapRule::Absolute {
            c.score *= s2;
        }
    }
    if let Some(f) = &mut r.refinement {
        f.sigma *= s2;
    }
    for l in &mut r.eigenvalues {
        *l *= s2;
    }
    for x in r.eigenvectors.as_mut_slice() {
        *x *= s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_meshes_are_not_scaled_extreme_ones_are() {
        let box_of = |d: f64| vec![[0.0, 0.0, 0.0], [d, 0.0, 0.0]];
        for d in [1e-6, 1e-3, 1.0, 7.5, 1e3, 1e6] {
            assert_eq!(solve_scale(&box_of(d)), 1.0, "{d}");
        }
        for d in [1e-160, 1e-7, 1e7, 1e154, 1e300] {
            let s = solve_scale(&box_of(d));
            let scaled = d * s;
            assert!((1.0..2.0).contains(&scaled), "{d}: {scaled}");
            assert_eq!(s.log2().fract(), 0.0, "a power of two");
        }
    }
}
