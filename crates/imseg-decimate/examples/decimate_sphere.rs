//! Decimates an icosphere to 500 vertices and prints the report and how well the
//! prolongation carries the coarse coordinates back to the fine vertices.
//!
//! `cargo run --release -p imseg-decimate --example decimate_sphere [LEVEL] [TARGET]`
#![allow(clippy::print_stdout)]

use imseg_decimate::{DecimateConfig, Target, decimate};
use imseg_halfedge::{ManifoldMesh, generators};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let level: u32 = args.next().map_or(Ok(5), |s| s.parse())?;
    let target: usize = args.next().map_or(Ok(500), |s| s.parse())?;
    let fine = generators::icosphere(level);
    let mesh = ManifoldMesh::try_from(fine.clone())?;
    let t = std::time::Instant::now();
    let d = decimate(
        &mesh,
        &DecimateConfig::with_target(Target::Vertices(target)),
    )?;
    println!(
        "decimated in {:.3} s: {:#?}",
        t.elapsed().as_secs_f64(),
        d.report
    );
    // Lift the coarse coordinates with P and compare with the fine ones.
    let mut worst = 0.0f64;
    for k in 0..3 {
        let coarse: Vec<f64> = d.positions.iter().map(|p| p[k]).collect();
        for (i, row) in d.prolongation.outer_iterator().enumerate() {
            let lifted: f64 = row.iter().map(|(j, &w)| w * coarse[j]).sum();
            worst = worst.max((lifted - fine.positions[i][k]).abs());
        }
    }
    println!("max |P x_coarse - x_fine| per coordinate: {worst:.2e} (unit sphere)");
    Ok(())
}
