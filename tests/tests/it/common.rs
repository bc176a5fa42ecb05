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
        .mesh
        .into_soup()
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

/// The closed surface of a set of unit voxels (`filled(x, y, z)` over `0..n` on each axis):
/// one square of two triangles, oriented outwards, for every voxel face next to an empty
/// voxel, corners welded on the lattice. The shapes used here have no two voxels touching
/// along an edge alone, so the surface is a manifold.
pub fn voxel_surface(n: i32, filled: impl Fn(i32, i32, i32) -> bool) -> TriangleSoup {
    let inside = |x: i32, y: i32, z: i32| {
        (0..n).contains(&x) && (0..n).contains(&y) && (0..n).contains(&z) && filled(x, y, z)
    };
    let mut index = std::collections::BTreeMap::new();
    let mut positions = Vec::new();
    let mut vertex = |p: [i32; 3]| -> u32 {
        *index.entry(p).or_insert_with(|| {
            positions.push(p.map(f64::from));
            (positions.len() - 1) as u32
        })
    };
    let mut triangles = Vec::new();
    for x in 0..n {
        for y in 0..n {
            for z in 0..n {
                if !inside(x, y, z) {
                    continue;
                }
                for axis in 0..3 {
                    for dir in [-1, 1] {
                        let mut q = [x, y, z];
                        q[axis] += dir;
                        if inside(q[0], q[1], q[2]) {
                            continue;
                        }
                        // The face's four corners, counter-clockwise seen from outside.
                        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                        let mut base = [x, y, z];
                        if dir > 0 {
                            base[axis] += 1;
                        }
                        let corner = |du: i32, dv: i32| {
                            let mut c = base;
                            c[u] += du;
                            c[v] += dv;
                            c
                        };
                        let mut quad = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                        if dir < 0 {
                            quad.reverse();
                        }
                        let q = quad.map(&mut vertex);
                        triangles.push([q[0], q[1], q[2]]);
                        triangles.push([q[0], q[2], q[3]]);
                    }
                }
            }
        }
    }
    TriangleSoup::new(positions, triangles)
}

/// Taubin's λ|μ smoothing (λ = 0.5, μ = −0.53, uniform weights), `steps` pairs of passes:
/// removes the voxel staircase while keeping the shape's size and its large folds.
pub fn taubin(soup: &TriangleSoup, steps: usize) -> TriangleSoup {
    let n = soup.positions.len();
    let mut nbrs: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in &soup.triangles {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            nbrs[a as usize].push(b);
            nbrs[b as usize].push(a);
        }
    }
    for l in &mut nbrs {
        l.sort_unstable();
        l.dedup();
    }
    let mut p = soup.positions.clone();
    for _ in 0..steps {
        for f in [0.5, -0.53] {
            let prev = p.clone();
            for v in 0..n {
                let m = nbrs[v].len() as f64;
                for c in 0..3 {
                    let avg = nbrs[v].iter().map(|&w| prev[w as usize][c]).sum::<f64>() / m;
                    p[v][c] = prev[v][c] + f * (avg - prev[v][c]);
                }
            }
        }
    }
    TriangleSoup::new(p, soup.triangles.clone())
}
