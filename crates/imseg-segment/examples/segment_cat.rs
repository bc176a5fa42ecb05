//! Segments the bundled cat into six parts and prints what every stage did.
//!
//! Run: `cargo run --release -p imseg-segment --example segment_cat`

#![allow(clippy::print_stdout)]

use imseg_halfedge::{CleanConfig, clean, io};
use imseg_segment::{KChoice, SegmentConfig, segment};

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/cat.obj");
    let soup = io::read_path(path.as_ref()).expect("the bundled cat reads");
    let mesh = clean(&soup, &CleanConfig::default())
        .expect("the cat is a clean mesh")
        .mesh;

    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(6);
    let result = segment(&mesh, &config).expect("segmentation runs");

    let proxy = result.band.proxy.as_ref().map_or(0, |d| d.positions.len());
    println!(
        "{} vertices, band of {} on a {proxy}-vertex proxy",
        mesh.positions().len(),
        result.band.eigenvalues().len()
    );
    let best: Vec<usize> = result.candidates.iter().take(5).map(|c| c.k).collect();
    println!("best gap candidates: {best:?}");
    if let Some(r) = &result.refinement {
        println!(
            "refined {} eigenvectors in {} subspace iterations",
            r.k, r.iterations
        );
    }
    let level = &result.levels[0];
    println!(
        "k = {}: segment sizes (faces) {:?}",
        level.k, level.segment_sizes
    );
    for (stage, seconds) in &result.timings.0 {
        println!("  {stage:<16} {seconds:.3} s");
    }
}
