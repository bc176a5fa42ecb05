//! Small meshes and image helpers for the unit tests.

use imseg_halfedge::geometry::{dot, vector};

use crate::camera::{Camera, Frame};
use crate::{Image, RenderOptions, UpAxis};

pub(crate) fn options(width: u32, height: u32, views: u32, supersample: u32) -> RenderOptions {
    RenderOptions {
        width,
        height,
        views,
        supersample,
        boundary_lines: true,
        // Green: a blend of the white test surfaces with it keeps a bright channel.
        background: [0, 255, 0],
        up_axis: UpAxis::Y,
    }
}

pub(crate) fn pixels(img: &Image) -> impl Iterator<Item = [u8; 3]> + '_ {
    img.rgb.chunks_exact(3).map(|p| [p[0], p[1], p[2]])
}

/// Pixels with no channel as bright as the white, nearly frontal surface (243) or the
/// green background, i.e. pixels touched by a boundary line.
pub(crate) fn dark_pixels(img: &Image) -> Vec<usize> {
    pixels(img)
        .enumerate()
        .filter(|&(_, p)| p.iter().all(|&c| c < 200))
        .map(|(i, _)| i)
        .collect()
}

/// Where `render` puts a point in view `view` of `n`, in pixels (x right, y down).
pub(crate) fn project_px(
    positions: &[[f64; 3]],
    p: [f64; 3],
    o: &RenderOptions,
    view: u32,
) -> [f64; 2] {
    let ss = o.supersample as f64;
    let f = Frame::fit(
        positions,
        (o.width * o.supersample) as usize,
        (o.height * o.supersample) as usize,
    );
    let cam = Camera::orbit(view, o.views, o.up_axis);
    let d = vector(&f.centre, &p);
    [
        (f.half_w + f.scale * dot(&d, &cam.right)) / ss,
        (f.half_h - f.scale * dot(&d, &cam.up)) / ss,
    ]
}

/// A flat n-by-n grid of quads on [x0, x1] × [y0, y1] at depth z, two triangles per quad,
/// with vertex indices starting at `first`.
pub(crate) fn grid(
    n: usize,
    x: [f64; 2],
    y: [f64; 2],
    z: f64,
    first: u32,
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut pos = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
            pos.push([x[0] + s * (x[1] - x[0]), y[0] + t * (y[1] - y[0]), z]);
        }
    }
    let id = |i: usize, j: usize| first + (j * (n + 1) + i) as u32;
    let mut tris = Vec::new();
    for j in 0..n {
        for i in 0..n {
            tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (pos, tris)
}

/// A UV sphere with `slices` around y and `stacks` from pole to pole.
pub(crate) fn uv_sphere(slices: usize, stacks: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut pos = vec![[0.0, 1.0, 0.0]];
    for s in 1..stacks {
        let phi = std::f64::consts::PI * s as f64 / stacks as f64;
        for k in 0..slices {
            let theta = std::f64::consts::TAU * k as f64 / slices as f64;
            pos.push([phi.sin() * theta.cos(), phi.cos(), phi.sin() * theta.sin()]);
        }
    }
    pos.push([0.0, -1.0, 0.0]);
    let ring = |s: usize, k: usize| (1 + (s - 1) * slices + k % slices) as u32;
    let south = (pos.len() - 1) as u32;
    let mut tris = Vec::new();
    for k in 0..slices {
        tris.push([0, ring(1, k + 1), ring(1, k)]);
        tris.push([south, ring(stacks - 1, k), ring(stacks - 1, k + 1)]);
    }
    for s in 1..stacks - 1 {
        for k in 0..slices {
            tris.push([ring(s, k), ring(s, k + 1), ring(s + 1, k + 1)]);
            tris.push([ring(s, k), ring(s + 1, k + 1), ring(s + 1, k)]);
        }
    }
    (pos, tris)
}
