//! Builds an icosphere, cleans it, and prints its counts, genus, area and how long each stage
//! took.
//!
//! Run with `cargo run --release -p imseg-halfedge --example mesh_stats -- 6` (the subdivision
//! level; default 3).

use imseg_halfedge::generators::icosphere;
use imseg_halfedge::geometry::surface_area;
use imseg_halfedge::{CleanConfig, HalfedgeMesh, clean};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let level: u32 = std::env::args().nth(1).map_or(Ok(3), |s| s.parse())?;
    let t = Instant::now();
    let soup = icosphere(level);
    let t_generate = t.elapsed();
    let t = Instant::now();
    let cleaned = clean(&soup, &CleanConfig::default())?;
    let t_clean = t.elapsed();
    let t = Instant::now();
    let mesh = HalfedgeMesh::from_triangles(cleaned.mesh.n_vertices(), cleaned.mesh.triangles())?;
    let t_build = t.elapsed();
    let t = Instant::now();
    mesh.validate()?;
    let t_validate = t.elapsed();
    let area = surface_area(cleaned.mesh.positions(), mesh.triangles());
    #[allow(clippy::print_stdout)]
    {
        println!("icosphere level {level}");
        println!(
            "  V = {}, E = {}, F = {}",
            mesh.n_vertices(),
            mesh.n_edges(),
            mesh.n_faces()
        );
        println!("  components = {}", mesh.components().n);
        println!("  Euler characteristic = {:?}", mesh.euler_characteristic());
        println!("  genus = {:?}", mesh.genus());
        println!("  closed = {}", mesh.is_closed());
        println!("  repairs by clean() = {}", cleaned.report.n_repairs());
        println!(
            "  area = {area:.6} (sphere: {:.6})",
            4.0 * std::f64::consts::PI
        );
        println!(
            "  time: generate {t_generate:.2?}, clean {t_clean:.2?}, build {t_build:.2?}, validate {t_validate:.2?}"
        );
    }
    Ok(())
}
