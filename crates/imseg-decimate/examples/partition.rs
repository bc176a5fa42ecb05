//! Times the QEM decimation of a mesh file with and without the partitioned first phase
//! (`DecimateConfig::partition_min_vertices`), alternating, and prints the errors of both.
//!
//! `cargo run --release -p imseg-decimate --example partition -- MESH [TARGET [REPS]]`
//! (run it with `RAYON_NUM_THREADS=1` too: the phase saves work, not only wall time).
#![allow(clippy::print_stdout)]

use imseg_decimate::{DecimateConfig, Target, decimate_triangles};
use imseg_halfedge::{CleanConfig, clean, io};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        println!("usage: partition MESH [TARGET [REPS]]");
        return Ok(());
    };
    let target: usize = args.next().map_or(Ok(2000), |s| s.parse())?;
    let reps: usize = args.next().map_or(Ok(3), |s| s.parse())?;
    let soup = clean(&io::read_path(path.as_ref())?, &CleanConfig::default())?
        .mesh
        .into_soup();
    println!(
        "{} vertices, {} faces, {} rayon threads",
        soup.positions.len(),
        soup.triangles.len(),
        rayon::current_num_threads()
    );
    for rep in 0..reps {
        for (name, min) in [("single queue", usize::MAX), ("partitioned", 0)] {
            let mut config = DecimateConfig::with_target(Target::Vertices(target));
            config.partition_min_vertices = min;
            let t = std::time::Instant::now();
            let d = decimate_triangles(&soup.triangles, &soup.positions, &config)?;
            let r = &d.report;
            println!(
                "run {rep} {name:12}: {:.3} s, {} vertices, max error {:.3e}, max projection \
                 distance {:.3e} (bbox diagonal), rejected link/flip/quality {}/{}/{}",
                t.elapsed().as_secs_f64(),
                r.n_vertices,
                r.max_error_relative,
                r.max_projection_distance_relative,
                r.rejected_link,
                r.rejected_flip,
                r.rejected_quality
            );
        }
    }
    Ok(())
}
