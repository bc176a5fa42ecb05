//! Where the cameras stand: one frame (centre and scale) shared by all views, orthographic
//! cameras orbiting the up axis, and the projection of the vertices into fixed-point sample
//! space.

use imseg_halfedge::geometry::{cross, dot, vector};
use rayon::prelude::*;

use crate::UpAxis;
use crate::options::MAX_SIDE;
use crate::raster::{INVALID, Projected, SUBPIXEL};

/// Fraction of the smaller view side left empty on each side.
const MARGIN: f64 = 0.05;
/// Elevation of every camera above the horizon, in degrees.
const ELEVATION_DEG: f64 = 20.0;

/// Centring and scaling common to all views.
#[derive(Clone, Copy)]
pub(crate) struct Frame {
    pub centre: [f64; 3],
    /// Samples per model unit.
    pub scale: f64,
    pub half_w: f64,
    pub half_h: f64,
}

impl Frame {
    /// Fits the bounding sphere about the bounding-box centre of the finite positions into a
    /// view of `view_w × view_h` samples, so the scale is the same in every view and every
    /// rotation fits.
    pub(crate) fn fit(positions: &[[f64; 3]], view_w: usize, view_h: usize) -> Self {
        let finite = || positions.iter().filter(|p| p.iter().all(|c| c.is_finite()));
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in finite() {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let centre = if lo[0] <= hi[0] {
            [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]))
        } else {
            [0.0; 3]
        };
        let radius = finite()
            .map(|p| {
                let d = vector(&centre, p);
                dot(&d, &d)
            })
            .fold(0.0, f64::max)
            .sqrt();
        let fit = 0.5 * view_w.min(view_h) as f64 * (1.0 - 2.0 * MARGIN);
        // A single point (or an overflow for subnormal extents) gets unit scale.
        let scale = Some(fit / radius)
            .filter(|s| radius > 0.0 && s.is_finite())
            .unwrap_or(1.0);
        Self {
            centre,
            scale,
            half_w: 0.5 * view_w as f64,
            half_h: 0.5 * view_h as f64,
        }
    }
}

/// An orthographic camera: orthonormal right/up/toward-the-viewer axes.
#[derive(Clone, Copy)]
pub(crate) struct Camera {
    pub right: [f64; 3],
    pub up: [f64; 3],
    pub toward: [f64; 3],
}

impl Camera {
    /// View `i` of `n` on a circle around the up axis, elevated by [`ELEVATION_DEG`].
    pub(crate) fn orbit(i: u32, n: u32, up_axis: UpAxis) -> Self {
        let azimuth = std::f64::consts::TAU * i as f64 / n as f64;
        let elevation = ELEVATION_DEG.to_radians();
        let (sa, ca) = azimuth.sin_cos();
        let (se, ce) = elevation.sin_cos();
        // Built for y up, then the axes are permuted cyclically so that y goes to the up axis.
        let toward = [sa * ce, se, ca * ce];
        let right = [ca, 0.0, -sa];
        let up = cross(&toward, &right);
        let u = up_axis.index();
        let to_world = |c: [f64; 3]| {
            let mut w = [0.0; 3];
            w[(u + 2) % 3] = c[0];
            w[u] = c[1];
            w[(u + 1) % 3] = c[2];
            w
        };
        Self {
            right: to_world(right),
            up: to_world(up),
            toward: to_world(toward),
        }
    }
}

/// Every position in sample space of the view of `cam` (`#V` entries); a non-finite position
/// becomes [`INVALID`].
pub(crate) fn project_all(positions: &[[f64; 3]], f: &Frame, cam: &Camera) -> Vec<Projected> {
    positions
        .par_iter()
        .map(|p| {
            if !p.iter().all(|c| c.is_finite()) {
                return Projected {
                    x: INVALID,
                    y: INVALID,
                    z: 0.0,
                };
            }
            let d = vector(&f.centre, p);
            let sx = f.half_w + f.scale * dot(&d, &cam.right);
            let sy = f.half_h - f.scale * dot(&d, &cam.up);
            // Every finite vertex lies inside the view by construction of the frame; the clamp
            // only guards the fixed-point range against rounding.
            let limit = (MAX_SIDE as f64) * 8.0;
            let fx = |s: f64| (s.clamp(-limit, limit) * SUBPIXEL as f64).round() as i32;
            Projected {
                x: fx(sx),
                y: fx(sy),
                z: (-f.scale * dot(&d, &cam.toward)) as f32,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::{options, pixels, uv_sphere};
    use crate::{RenderOptions, label_colors, render};

    #[test]
    fn cameras_are_orthonormal_and_right_handed() {
        for up_axis in [UpAxis::X, UpAxis::Y, UpAxis::Z] {
            for i in 0..5 {
                let c = Camera::orbit(i, 5, up_axis);
                for (a, b) in [(c.right, c.up), (c.up, c.toward), (c.toward, c.right)] {
                    assert!(dot(&a, &b).abs() < 1e-15);
                    assert!((dot(&a, &a) - 1.0).abs() < 1e-15);
                }
                // right × up = toward the viewer.
                let t = cross(&c.right, &c.up);
                assert!(vector(&t, &c.toward).iter().all(|d| d.abs() < 1e-15));
            }
        }
        // View 0 with y up looks from +z, 20° above the horizon.
        let c = Camera::orbit(0, 3, UpAxis::Y);
        assert_eq!(c.right, [1.0, 0.0, 0.0]);
        assert!((c.toward[1] - 20f64.to_radians().sin()).abs() < 1e-15);
    }

    #[test]
    fn frame_fits_the_finite_positions_only() {
        let pos = [[-1.0, 0.0, 0.0], [3.0, 0.0, 0.0], [f64::NAN, 9e9, 0.0]];
        let f = Frame::fit(&pos, 200, 100);
        assert_eq!(f.centre, [1.0, 0.0, 0.0]);
        // Radius 2 fits half the smaller side (50) less the 5% margins.
        assert!((f.scale - 45.0 / 2.0).abs() < 1e-12);
        assert_eq!((f.half_w, f.half_h), (100.0, 50.0));
        // A single point gets unit scale.
        assert_eq!(Frame::fit(&[[2.0; 3]], 10, 10).scale, 1.0);
    }

    #[test]
    fn up_axis_permutes_the_model_axes() {
        let (pos, tris) = uv_sphere(24, 12);
        // Squash the sphere along y so the views show which way is up.
        let pos_y: Vec<[f64; 3]> = pos
            .iter()
            .map(|p| [p[0], 0.3 * p[1] + 0.1 * p[2], p[2]])
            .collect();
        let labels: Vec<u32> = (0..tris.len()).map(|f| (f % 4) as u32).collect();
        let colors = label_colors(&labels);
        let o = options(64, 48, 3, 2);
        let y_up = render(&pos_y, &tris, &colors, Some(&labels), &o).unwrap();
        for (up_axis, u) in [(UpAxis::Z, 2), (UpAxis::X, 0)] {
            // Model coordinates (x, y, z) with y up become (.., up = u, ..) cyclically.
            let permuted: Vec<[f64; 3]> = pos_y
                .iter()
                .map(|p| {
                    let mut w = [0.0; 3];
                    w[(u + 2) % 3] = p[0];
                    w[u] = p[1];
                    w[(u + 1) % 3] = p[2];
                    w
                })
                .collect();
            let img = render(
                &permuted,
                &tris,
                &colors,
                Some(&labels),
                &RenderOptions {
                    up_axis,
                    ..o.clone()
                },
            )
            .unwrap();
            // Dot products summed in another order may round differently at a few edges.
            let differ = pixels(&img)
                .zip(pixels(&y_up))
                .filter(|(a, b)| a != b)
                .count();
            assert!(
                differ * 100 < pixels(&img).count(),
                "{up_axis:?}: {differ} pixels differ"
            );
            assert_ne!(
                img,
                render(&permuted, &tris, &colors, Some(&labels), &o).unwrap()
            );
        }
    }
}
