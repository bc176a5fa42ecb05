//! Draws a torus cut into six sectors, three views side by side with the sector boundaries,
//! and writes the PNG.
//!
//! Run with `cargo run --release -p imseg-render --example torus_picture [out.png]`
//! (default `torus.png` in the system's temporary folder).
#![allow(clippy::print_stdout)] // An example shows its results.

use std::f64::consts::{PI, TAU};

use imseg_halfedge::generators::torus;
use imseg_render::{RenderOptions, UpAxis, label_colors, render, write_png};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .map_or_else(|| std::env::temp_dir().join("torus.png"), Into::into);
    let mesh = torus(1.0, 0.35, 96, 32);
    // The sector of each face's first corner, by its angle around the z axis (the torus's).
    let labels: Vec<u32> = mesh
        .triangles
        .iter()
        .map(|t| {
            let p = mesh.positions[t[0] as usize];
            ((p[1].atan2(p[0]) + PI) / TAU * 6.0) as u32 % 6
        })
        .collect();
    let mut options = RenderOptions::default();
    (options.width, options.height) = (400, 400);
    options.up_axis = UpAxis::Z;
    let image = render(
        &mesh.positions,
        &mesh.triangles,
        &label_colors(&labels),
        Some(&labels),
        &options,
    )?;
    write_png(
        &image,
        &mut std::io::BufWriter::new(std::fs::File::create(&path)?),
    )?;
    println!(
        "{} triangles drawn into {}x{} pixels: {}",
        mesh.triangles.len(),
        image.width,
        image.height,
        path.display()
    );
    Ok(())
}
