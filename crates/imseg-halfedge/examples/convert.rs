//! Converts a mesh between OBJ, OFF and PLY (optionally `.gz`) and reports the read time;
//! optionally Loop-subdivides it first, or writes a generated torus instead of reading a file.
//!
//! ```text
//! cargo run --release -p imseg-halfedge --example convert -- [--loop N] IN [OUT]
//! cargo run --release -p imseg-halfedge --example convert -- --torus N OUT
//! ```
//! Without `OUT` the mesh is only read and its counts printed. `--loop N` applies N Loop
//! subdivisions (each about quadruples the vertex count: the benchmarks' large meshes);
//! `--torus N` is an N × N torus (radii 1 and 0.35), N² vertices.
#![allow(clippy::print_stdout)]

use std::path::PathBuf;
use std::time::Instant;

use imseg_halfedge::generators::{Subdivision, subdivide, torus};
use imseg_halfedge::io::{read_path, write_path};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let usage = "usage: convert [--loop N] IN [OUT] | convert --torus N OUT";
    let mut args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let mut number = |flag: &str| -> Result<Option<usize>, String> {
        let Some(i) = args.iter().position(|a| a.as_os_str() == flag) else {
            return Ok(None);
        };
        let value = args.get(i + 1).and_then(|v| v.to_str()?.parse().ok());
        let value = value.ok_or_else(|| format!("{flag} takes a number; {usage}"))?;
        args.drain(i..i + 2);
        Ok(Some(value))
    };
    let loops = number("--loop")?.unwrap_or(0);
    let torus_n = number("--torus")?;
    let mut args = args.into_iter();
    let start = Instant::now();
    let (mut soup, name) = match torus_n {
        Some(n) => (torus(1.0, 0.35, n, n), format!("torus {n} x {n}")),
        None => {
            let input = args.next().ok_or(usage)?;
            (read_path(&input)?, input.display().to_string())
        }
    };
    let read_ms = start.elapsed().as_secs_f64() * 1e3;
    println!(
        "{name}: {} vertices, {} triangles, read in {read_ms:.1} ms",
        soup.n_vertices(),
        soup.n_faces()
    );
    if loops > 0 {
        let start = Instant::now();
        for _ in 0..loops {
            soup = subdivide(&soup, Subdivision::Loop);
        }
        println!(
            "{loops} Loop subdivisions: {} vertices, {} triangles, in {:.1} ms",
            soup.n_vertices(),
            soup.n_faces(),
            start.elapsed().as_secs_f64() * 1e3
        );
    }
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
