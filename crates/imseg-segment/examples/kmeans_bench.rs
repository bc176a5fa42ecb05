//! Times k-means on a mesh's spectral embedding: `segment` once with a fixed k (for the
//! full-resolution eigenvectors), then REPS runs of [`kmeans`] on the paper's embedding with and
//! without Hamerly pruning; prints medians, passes, distances (in all and every tenth pass) and
//! whether both gave the same labels. The embedding's rows are in the input vertex order here
//! (the pipeline clusters in its Morton order, so its pass count can differ by a few).
//! Run: `REPS=7 cargo run --release -p imseg-segment --example kmeans_bench -- MESH [K]`
#![allow(clippy::print_stdout)]

use imseg_halfedge::{CleanConfig, clean, io};
use imseg_segment::embedding::{EmbeddingKind, embed};
use imseg_segment::kmeans::{KMeansConfig, kmeans};
use imseg_segment::{KChoice, SegmentConfig, segment};

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        println!("usage: kmeans_bench MESH [K]");
        return;
    };
    let k: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(7);
    let soup = io::read_path(path.as_ref()).expect("mesh reads");
    let mesh = clean(&soup, &CleanConfig::default()).expect("clean").mesh;
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(k);
    let r = segment(&mesh, &config).expect("segments");
    let n = r.eigenvectors.n_rows();
    let (points, d) = embed(
        r.eigenvectors.as_slice(),
        n,
        &r.eigenvalues,
        k,
        r.n_zero_eigenvalues,
        EmbeddingKind::Paper,
    );
    println!(
        "{n} points, d {d}, k {k}; pipeline's kmeans stage {:.4} s",
        r.timings.get("kmeans")
    );
    let mut labels = Vec::new();
    for prune in [true, false] {
        let mut kc = KMeansConfig::default();
        kc.prune = prune;
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..reps {
            let t = std::time::Instant::now();
            let c = kmeans(&points, d, k, &kc).expect("kmeans");
            times.push(t.elapsed().as_secs_f64());
            last = Some(c);
        }
        times.sort_by(f64::total_cmp);
        let c = last.expect("at least one rep");
        println!(
            "prune {prune}: median {:.4} s, min {:.4} s, {} passes, converged {}, {} distances",
            times[times.len() / 2],
            times[0],
            c.iterations,
            c.converged,
            c.distance_evaluations
        );
        // Every tenth pass (and the second, the first that can prune).
        let per_pass: Vec<String> = c
            .pass_evaluations
            .iter()
            .enumerate()
            .filter(|(i, _)| *i == 1 || (i + 1) % 10 == 0)
            .map(|(i, e)| format!("{}: {e}", i + 1))
            .collect();
        println!("  distances per pass: {}", per_pass.join(", "));
        labels.push(c.labels);
    }
    println!("same labels: {}", labels[0] == labels[1]);
}
