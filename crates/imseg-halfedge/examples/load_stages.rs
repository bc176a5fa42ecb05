//! Times reading, cleaning and building a mesh file.
//!
//! Run with `cargo run --release -p imseg-halfedge --example load_stages -- MESH [REPS]`.

use imseg_halfedge::{CleanConfig, HalfedgeMesh, clean};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: load_stages MESH [REPS]")?;
    let reps: usize = std::env::args().nth(2).map_or(Ok(3), |s| s.parse())?;
    for _ in 0..reps {
        let t = Instant::now();
        let soup = imseg_halfedge::io::read_path(std::path::Path::new(&path))?;
        let t_read = t.elapsed();
        let t = Instant::now();
        let cleaned = clean(&soup, &CleanConfig::default())?;
        let t_clean = t.elapsed();
        let t = Instant::now();
        let mesh =
            HalfedgeMesh::from_triangles(cleaned.mesh.n_vertices(), cleaned.mesh.triangles())?;
        let t_build = t.elapsed();
        #[allow(clippy::print_stdout)]
        {
            println!(
                "V = {}, F = {}: read {t_read:.2?}, clean {t_clean:.2?}, build {t_build:.2?}",
                mesh.n_vertices(),
                mesh.n_faces()
            );
        }
    }
    Ok(())
}
