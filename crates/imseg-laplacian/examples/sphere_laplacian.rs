//! Builds `L` and `M` on a unit icosphere and prints facts a reader can check by hand: the total
//! mass approaches the sphere's area 4π, the coordinate functions (l = 1 spherical harmonics)
//! have Rayleigh quotient `xᵀLx / xᵀMx` near l(l+1) = 2, and `f = xy` (l = 2) near 6.
//!
//! Run with `cargo run --release -p imseg-laplacian --example sphere_laplacian [level]`.
#![allow(clippy::print_stdout)] // An example shows its results.

use imseg_halfedge::generators::icosphere;
use imseg_laplacian::{LaplacianConfig, LaplacianError, MassKind, operators};

fn main() -> Result<(), LaplacianError> {
    let level = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(4);
    let sphere = icosphere(level);
    let ops = operators(
        &sphere.positions,
        &sphere.triangles,
        MassKind::Voronoi,
        &LaplacianConfig::default(),
    )?;
    let (l, m) = (&ops.stiffness, &ops.mass);
    println!(
        "icosphere level {level}: {} vertices, L has {} nonzeros, {:?}",
        sphere.positions.len(),
        l.nnz(),
        ops.report
    );
    let area: f64 = m.iter().sum();
    println!(
        "total mass {area:.6} vs 4π = {:.6}",
        4.0 * std::f64::consts::PI
    );
    for (d, name) in ["x", "y", "z"].iter().enumerate() {
        let x: Vec<f64> = sphere.positions.iter().map(|p| p[d]).collect();
        let mut lx = vec![0.0; x.len()];
        sprs::prod::mul_acc_mat_vec_csr(l.view(), &x[..], &mut lx[..]);
        let num: f64 = x.iter().zip(&lx).map(|(a, b)| a * b).sum();
        let den: f64 = x.iter().zip(m).map(|(a, w)| a * a * w).sum();
        println!("Rayleigh quotient of {name}: {:.6} (l(l+1) = 2)", num / den);
    }
    let f: Vec<f64> = sphere.positions.iter().map(|p| p[0] * p[1]).collect();
    let mut lf = vec![0.0; f.len()];
    sprs::prod::mul_acc_mat_vec_csr(l.view(), &f[..], &mut lf[..]);
    let num: f64 = f.iter().zip(&lf).map(|(a, b)| a * b).sum();
    let den: f64 = f.iter().zip(m).map(|(a, w)| a * a * w).sum();
    println!("Rayleigh quotient of xy: {:.6} (l(l+1) = 6)", num / den);
    Ok(())
}
