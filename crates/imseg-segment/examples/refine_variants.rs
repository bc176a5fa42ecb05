//! Runs the full-resolution refinement under several guard/acceleration settings and prints
//! each one's steps and column solves (the cost that does not depend on the machine) and times.
//! Run: `cargo run --release -p imseg-segment --example refine_variants -- MESH [SUBDIVISIONS [VARIANT [K [GUARD]]]]`
//! (K: segments, default 10; GUARD: the guard count of two extra variants, indices 7 and 9;
//! variants 8 and 9 solve the guard columns in every step)
#![allow(clippy::print_stdout)]

use imseg_halfedge::generators::{Subdivision, subdivide};
use imseg_halfedge::{CleanConfig, clean, io};
use imseg_segment::{KChoice, SegmentConfig, segment};

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        println!("usage: refine_variants MESH [SUBDIVISIONS]");
        return;
    };
    let levels: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(0);
    // Optional third argument: run only the variant with this index (0-based, in the order below).
    let only: Option<usize> = args.next().and_then(|s| s.parse().ok());
    let k: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    let extra_guard: Option<usize> = args.next().and_then(|s| s.parse().ok());
    let mut soup = io::read_path(path.as_ref()).expect("mesh reads");
    for _ in 0..levels {
        soup = subdivide(&soup, Subdivision::Loop);
    }
    let mesh = clean(&soup, &CleanConfig::default()).expect("clean").mesh;
    println!("{} vertices", mesh.positions().len());
    for (guard, accelerate, solve_guards) in [
        (None, true, false),
        (None, false, false),
        (Some(10), false, false),
        (Some(10), true, false),
        (Some(20), false, false),
        (Some(4), true, false),
        (Some(7), true, false),
        (extra_guard, true, false),
        (None, true, true),
        (extra_guard, true, true),
    ]
    .into_iter()
    .enumerate()
    .filter(|(i, _)| only.is_none_or(|o| o == *i))
    .map(|(_, v)| v)
    {
        let mut config = SegmentConfig::default();
        config.k = KChoice::Fixed(k);
        config.refine.guard = guard;
        config.refine.accelerate = accelerate;
        config.refine.solve_guards = solve_guards;
        let t = std::time::Instant::now();
        let r = segment(&mesh, &config).expect("segments");
        let f = r.refinement.as_ref().expect("proxy path");
        println!(
            "k {k} guard {guard:?} (block {}) accelerate {accelerate} solve guards {solve_guards}: total {:.2} s, factorize {:.2} s, refine {:.2} s, {} iterations, {} column solves, fell back {}, residuals {}",
            f.block,
            t.elapsed().as_secs_f64(),
            r.timings.get("factorize"),
            r.timings.get("refine"),
            f.iterations,
            f.column_solves,
            f.fell_back_to_lanczos,
            f.residual_history
                .iter()
                .map(|r| format!("{r:.1e}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
}
