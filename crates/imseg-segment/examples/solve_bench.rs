//! Times multi-column block solves with the factorization the refinement uses (`L − σM`, σ the
//! Weyl shift): median and minimum over REPS solves (default 7). The pencil is built on the
//! file's vertex order; the pipeline reorders vertices along a Morton curve first, which
//! `examples/orderings` reproduces (one solve per ordering and repetition there).
//! Run: `REPS=9 cargo run --release -p imseg-segment --example solve_bench -- MESH [COLUMNS]`
#![allow(clippy::print_stdout)]
use imseg_halfedge::{CleanConfig, clean, io};
use imseg_lanczos::{Block, Factorization, Mass};
use imseg_laplacian::{LaplacianConfig, MassKind, operators};
fn main() {
    let Some(path) = std::env::args().nth(1) else {
        println!("usage: solve_bench MESH [COLUMNS]");
        return;
    };
    let cols: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(14);
    let soup = io::read_path(path.as_ref()).unwrap();
    let mesh = clean(&soup, &CleanConfig::default()).unwrap().mesh;
    let ops = operators(
        mesh.positions(),
        mesh.triangles(),
        MassKind::Voronoi,
        &LaplacianConfig::default(),
    )
    .unwrap();
    let sigma = imseg_segment::refine::weyl_shift(&ops.mass);
    let t = std::time::Instant::now();
    let f =
        Factorization::of_shifted(ops.stiffness.view(), &Mass::Diagonal(&ops.mass), sigma).unwrap();
    println!(
        "n {} factor {} values, {:.3} s",
        mesh.positions().len(),
        f.symbolic().factor_len(),
        t.elapsed().as_secs_f64()
    );
    let n = mesh.positions().len();
    let mut b = Block::zeros(n, cols);
    for j in 0..cols {
        for (i, v) in b.col_mut(j).iter_mut().enumerate() {
            *v = ((i * (j + 1)) as f64 * 0.01).sin();
        }
    }
    let mut times = Vec::new();
    for _ in 0..std::env::var("REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7)
    {
        let mut x = b.clone();
        let t = std::time::Instant::now();
        f.solve_in_place(&mut x);
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    println!(
        "solve {cols} cols: median {:.4} s min {:.4}",
        times[times.len() / 2],
        times[0]
    );
}
