//! Converts a mesh between OBJ, OFF and PLY (optionally `.gz`) and reports the read time.
//!
//! ```text
//! cargo run --release -p imseg-halfedge --example convert -- IN [OUT]
//! ```
//! Without `OUT` the mesh is only read and its counts printed.
#![allow(clippy::print_stdout)]

use std::path::PathBuf;
use std::time::Instant;

use imseg_halfedge::io::{read_path, write_path};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1).map(PathBuf::from);
    let input = args.next().ok_or("usage: convert IN [OUT]")?;
    let start = Instant::now();
    let soup = read_path(&input)?;
    let read_ms = start.elapsed().as_secs_f64() * 1e3;
    println!(
        "{}: {} vertices, {} triangles, read in {read_ms:.1} ms",
        input.display(),
        soup.n_vertices(),
        soup.n_faces()
    );
    if let Some(output) = args.next() {
        let start = Instant::now();
        write_path(&output, &soup)?;
        println!(
            "{}: written in {:.1} ms",
            output.display(),
            start.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok(())
}
