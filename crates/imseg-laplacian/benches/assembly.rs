//! Assembly timings of the cotangent stiffness matrix and the mass matrix at about 10k, 100k
//! and 1M vertices, against an in-process baseline: the same weights pushed as triplets into
//! sprs's `TriMat` and converted with `to_csr()` (the libigl-style assembly).
//!
//! Run with `cargo bench -p imseg-laplacian`; prints medians of several runs. Meshes (imseg-halfedge generators): flat
//! jittered grids (jitter 0.2 cell, so no triangle folds; exact vertex counts, row-major so spatially coherent) and icospheres.
#![allow(clippy::print_stdout)] // A benchmark's job is to print its table.

use std::hint::black_box;
use std::time::Instant;

use imseg_halfedge::TriangleSoup;
use imseg_halfedge::generators::{grid, icosphere};
use imseg_laplacian::{
    LaplacianConfig, MassKind, combinatorial_laplacian, cotan_laplacian_with, mass_matrix,
};
use sprs::{CsMat, TriMat};

fn median_secs<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[runs / 2]
}

/// The triplet baseline: 12 triplets per face, duplicates summed by `to_csr`.
fn trimat_laplacian(p: &[[f64; 3]], t: &[[u32; 3]]) -> CsMat<f64> {
    let n = p.len();
    let mut tri = TriMat::with_capacity((n, n), 12 * t.len());
    for f in t {
        for k in 0..3 {
            let (a, b, c) = (
                f[k] as usize,
                f[(k + 1) % 3] as usize,
                f[(k + 2) % 3] as usize,
            );
            let u = [p[b][0] - p[a][0], p[b][1] - p[a][1], p[b][2] - p[a][2]];
            let v = [p[c][0] - p[a][0], p[c][1] - p[a][1], p[c][2] - p[a][2]];
            let d = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
            let x = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let w = 0.5 * d / (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
            tri.add_triplet(b, c, -w);
            tri.add_triplet(c, b, -w);
            tri.add_triplet(b, b, w);
            tri.add_triplet(c, c, w);
        }
    }
    tri.to_csr()
}

fn max_diff(a: &CsMat<f64>, b: &CsMat<f64>) -> f64 {
    let mut worst = 0.0_f64;
    for (i, row) in a.outer_iterator().enumerate() {
        for (j, &v) in row.iter() {
            worst = worst.max((v - b.get(i, j).copied().unwrap_or(0.0)).abs());
        }
    }
    worst
}

fn bench(name: &str, soup: &TriangleSoup, runs: usize) {
    let (p, t) = (&soup.positions[..], &soup.triangles[..]);
    let mut serial = LaplacianConfig::default();
    serial.parallel = false;
    let parallel = LaplacianConfig::default();
    let t_ser = median_secs(runs, || cotan_laplacian_with(p, t, &serial).unwrap());
    let t_par = median_secs(runs, || cotan_laplacian_with(p, t, &parallel).unwrap());
    let t_tri = median_secs(runs, || trimat_laplacian(p, t));
    let t_mass = median_secs(runs, || mass_matrix(p, t, MassKind::Voronoi).unwrap());
    let t_pattern = median_secs(runs, || combinatorial_laplacian(p.len(), t).unwrap());
    let (ours, report) = cotan_laplacian_with(p, t, &serial).unwrap();
    let base = trimat_laplacian(p, t);
    let scale = ours.data().iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    println!(
        "| {name} | {} | {} | {:.4} | {:.4} | {:.4} | {:.1}x | {:.4} | {:.4} | {:.0e} | {:.0e} / {} |",
        p.len(),
        ours.nnz(),
        t_ser,
        t_par,
        t_tri,
        t_tri / t_ser.min(t_par),
        t_mass,
        t_pattern,
        max_diff(&ours, &base) / scale,
        report.mollify_delta,
        report.n_clamped,
    );
}

fn main() {
    // `cargo bench -p imseg-laplacian -- grid` runs only the meshes whose name contains "grid".
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let wanted = |name: &str| filter.is_empty() || filter.iter().any(|f| name.contains(f.as_str()));
    println!(
        "| mesh | #V | nnz | ours serial s | ours rayon s | sprs TriMat s | TriMat / best ours | Voronoi mass s | D - A (pattern only) s | max rel diff | mollify δ / clamped |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (nx, runs) in [(100, 7), (316, 5), (1000, 3)] {
        let name = format!("grid {nx}x{nx}");
        if wanted(&name) {
            bench(&name, &grid(nx - 1, nx - 1, 1.0, 1.0, 0.2, 1), runs);
        }
    }
    for (level, runs) in [(5, 7), (7, 5), (8, 3)] {
        let name = format!("icosphere {level}");
        if wanted(&name) {
            bench(&name, &icosphere(level), runs);
        }
    }
}
