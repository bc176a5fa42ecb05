//! Builds an icosphere, cleans it, and prints its counts, genus and area.
//!
//! Run with `cargo run -p imseg-halfedge --example mesh_stats -- 3` (the subdivision level).

use imseg_halfedge::generators::icosphere;
use imseg_halfedge::geometry::surface_area;
use imseg_halfedge::{CleanConfig, HalfedgeMesh, clean};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let level: u32 = std::env::args().nth(1).map_or(Ok(3), |s| s.parse())?;
    let soup = icosphere(level);
    let cleaned = clean(&soup, &CleanConfig::default())?;
    let mesh = HalfedgeMesh::from_triangles(cleaned.soup.n_vertices(), &cleaned.soup.triangles)?;
    mesh.validate()?;
    let area = surface_area(&cleaned.soup.positions, mesh.triangles());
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
    }
    Ok(())
}
