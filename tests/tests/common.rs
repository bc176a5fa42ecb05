//! Helpers shared by the cross-crate tests (included with `mod common;`).
#![allow(dead_code)]

use std::path::PathBuf;

use imseg_halfedge::TriangleSoup;
use imseg_lanczos::Block;

/// `../shared/data` next to the workspace, or `None` (and a message) when it is absent.
pub fn shared_data() -> Option<PathBuf> {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/data"));
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!("skipping: {} is absent", p.display());
        None
    }
}

/// Reads and cleans a mesh file.
pub fn read_clean(path: &std::path::Path) -> TriangleSoup {
    let soup = imseg_halfedge::io::read_path(path).expect("mesh reads");
    imseg_halfedge::clean(&soup, &imseg_halfedge::CleanConfig::default())
        .expect("mesh cleans")
        .soup
}

/// Sines of the principal angles' upper bounds between span(a) and span(b) in the M-inner
/// product, one per column of `b`: `‖(I − Π_a) b_j‖_M` where `Π_a` is the M-orthogonal
/// projector onto span(a). Both blocks must be M-orthonormal. The largest entry bounds the sine
/// of the largest principal angle from above, so asserting it small is conservative.
pub fn subspace_distance(a: &Block, b: &Block, mass: &[f64]) -> Vec<f64> {
    let n = a.n_rows();
    (0..b.n_cols())
        .map(|j| {
            let bj = b.col(j);
            let mut r = bj.to_vec();
            for i in 0..a.n_cols() {
                let ai = a.col(i);
                let c: f64 = (0..n).map(|v| ai[v] * mass[v] * bj[v]).sum();
                for v in 0..n {
                    r[v] -= c * ai[v];
                }
            }
            (0..n).map(|v| r[v] * r[v] * mass[v]).sum::<f64>().sqrt()
        })
        .collect()
}

/// A dumbbell: two unit spheres centred at x = ±2.2 joined by a neck of radius `neck`, as a
/// closed surface of revolution about the x axis, rings resampled at equal arc length so the
/// triangles stay well shaped. Returns the soup and, per vertex, its x coordinate.
pub fn dumbbell(neck: f64, n_rings: usize, n_around: usize) -> TriangleSoup {
    let profile = |x: f64| -> f64 {
        let bulb = (1.0 - (x.abs() - 2.2).powi(2)).max(0.0).sqrt();
        if x.abs() < 2.2 { bulb.max(neck) } else { bulb }
    };
    // Fine polyline of the profile from pole to pole, then equal arc-length stations.
    let fine: Vec<(f64, f64)> = (0..=20_000)
        .map(|i| {
            let x = -3.2 + 6.4 * f64::from(i) / 20_000.0;
            (x, profile(x))
        })
        .collect();
    let mut arc = vec![0.0];
    for w in fine.windows(2) {
        let d = ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt();
        arc.push(arc.last().unwrap() + d);
    }
    let total = *arc.last().unwrap();
    let mut stations = Vec::new();
    let mut j = 0;
    for i in 1..n_rings {
        let s = total * i as f64 / n_rings as f64;
        while arc[j + 1] < s {
            j += 1;
        }
        stations.push(fine[j]);
    }
    let mut positions = vec![[-3.2, 0.0, 0.0]];
    for (i, &(x, r)) in stations.iter().enumerate() {
        // Stagger alternate rings by half a step: near-equilateral triangles.
        let offset = if i % 2 == 0 { 0.0 } else { 0.5 };
        for k in 0..n_around {
            let a = std::f64::consts::TAU * (k as f64 + offset) / n_around as f64;
            positions.push([x, r * a.cos(), r * a.sin()]);
        }
    }
    positions.push([3.2, 0.0, 0.0]);
    let ring = |i: usize, k: usize| (1 + i * n_around + k % n_around) as u32;
    let last = (positions.len() - 1) as u32;
    let mut triangles = Vec::new();
    let m = stations.len();
    for k in 0..n_around {
        triangles.push([0, ring(0, k + 1), ring(0, k)]);
        triangles.push([last, ring(m - 1, k), ring(m - 1, k + 1)]);
    }
    for i in 0..m - 1 {
        for k in 0..n_around {
            let (a, b, c, d) = (
                ring(i, k),
                ring(i, k + 1),
                ring(i + 1, k),
                ring(i + 1, k + 1),
            );
            if i % 2 == 0 {
                triangles.push([a, b, c]);
                triangles.push([b, d, c]);
            } else {
                triangles.push([a, d, c]);
                triangles.push([a, b, d]);
            }
        }
    }
    TriangleSoup::new(positions, triangles)
}
