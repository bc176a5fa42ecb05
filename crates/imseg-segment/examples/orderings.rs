//! Compares the fill-reducing orderings of `imseg_lanczos` on the pipeline's full-resolution
//! pencil `L − σM` of a mesh: fill, analysis time, numeric Cholesky time and the time of a
//! 14-column solve, each ordering three times (medians), alternating.
//! Run: `cargo run --release -p imseg-segment --example orderings -- MESH [SUBDIVISIONS]`
#![allow(clippy::print_stdout)]

use std::time::Instant;

use imseg_halfedge::generators::{Subdivision, subdivide};
use imseg_halfedge::{CleanConfig, clean, io};
use imseg_lanczos::{Block, Factorization, FillOrdering, Mass, Symbolic, shifted};
use imseg_laplacian::{LaplacianConfig, MassKind, operators};
use imseg_segment::refine::weyl_shift;
use imseg_segment::reorder::morton_order;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        println!("usage: orderings MESH [SUBDIVISIONS]");
        return;
    };
    let levels: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut soup = io::read_path(path.as_ref()).expect("mesh reads");
    for _ in 0..levels {
        soup = subdivide(&soup, Subdivision::Loop);
    }
    let mesh = clean(&soup, &CleanConfig::default()).expect("clean").mesh;
    // The pipeline's vertex order and pencil.
    let order = morton_order(mesh.positions());
    let positions = order.apply_positions(mesh.positions());
    let triangles = order.apply_triangles(mesh.triangles());
    let ops = operators(
        &positions,
        &triangles,
        MassKind::Voronoi,
        &LaplacianConfig::default(),
    )
    .expect("operators");
    let n = positions.len();
    let a = shifted(
        ops.stiffness.view(),
        &Mass::Diagonal(&ops.mass),
        weyl_shift(&ops.mass),
    )
    .expect("pencil");
    println!("{n} vertices, {} stored entries", a.nnz());
    let rhs = {
        let mut b = Block::zeros(n, 14);
        for j in 0..14 {
            for (i, v) in b.col_mut(j).iter_mut().enumerate() {
                *v = ((i * (j + 3)) as f64 * 1e-3).sin();
            }
        }
        b
    };
    let kinds = [FillOrdering::Amd, FillOrdering::NestedDissection];
    let mut times = vec![(Vec::new(), Vec::new(), Vec::new()); kinds.len()];
    let mut fill = vec![0usize; kinds.len()];
    for _ in 0..3 {
        for (k, &kind) in kinds.iter().enumerate() {
            let t = Instant::now();
            let symbolic = Symbolic::analyze_with(a.view(), kind).expect("analysis");
            let t_analyze = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let factor = Factorization::new(&symbolic, a.view()).expect("Cholesky");
            let t_numeric = t.elapsed().as_secs_f64();
            let mut x = rhs.clone();
            let t = Instant::now();
            factor.solve_in_place(&mut x);
            let t_solve = t.elapsed().as_secs_f64();
            fill[k] = symbolic.factor_len();
            times[k].0.push(t_analyze);
            times[k].1.push(t_numeric);
            times[k].2.push(t_solve);
        }
    }
    for (k, kind) in kinds.iter().enumerate() {
        let (an, nu, so) = times[k].clone();
        println!(
            "{kind:?}: factor {} values ({:.3}x AMD), analysis {:.3} s, numeric {:.3} s, 14-column solve {:.3} s (medians of 3)",
            fill[k],
            fill[k] as f64 / fill[0] as f64,
            median(an),
            median(nu),
            median(so)
        );
    }
}
