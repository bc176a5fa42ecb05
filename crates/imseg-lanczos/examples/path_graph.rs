//! The 10 lowest eigenpairs of a 1000-vertex path graph Laplacian against the closed form
//! `λ_k = 2 − 2 cos(πk/n)`. Run: `cargo run -p imseg-lanczos --example path_graph`.
#![allow(clippy::print_stdout)]

use imseg_lanczos::{LanczosConfig, Mass, lanczos};

fn main() -> Result<(), imseg_lanczos::EigenError> {
    let n = 1000;
    let mut tri = sprs::TriMat::new((n, n));
    for i in 0..n - 1 {
        tri.add_triplet(i, i, 1.0);
        tri.add_triplet(i + 1, i + 1, 1.0);
        tri.add_triplet(i, i + 1, -1.0);
        tri.add_triplet(i + 1, i, -1.0);
    }
    let l: sprs::CsMat<f64> = tri.to_csr();
    let pairs = lanczos(l.view(), &Mass::Identity, 10, &LanczosConfig::default())?;
    for (k, (lam, res)) in pairs.eigenvalues.iter().zip(&pairs.residuals).enumerate() {
        let exact = 2.0 - 2.0 * (std::f64::consts::PI * k as f64 / n as f64).cos();
        println!("λ{k:<2} = {lam:.12e}   exact {exact:.12e}   residual {res:.1e}");
    }
    println!(
        "{} operator applications in {} block solves, {} restarts, σ = {:.3e}",
        pairs.stats.operator_applications,
        pairs.stats.block_solves,
        pairs.stats.restarts,
        pairs.stats.sigma.unwrap_or(f64::NAN)
    );
    Ok(())
}
