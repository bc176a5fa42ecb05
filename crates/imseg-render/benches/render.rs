//! Render time of a ~1M-triangle mesh to three 1024² views (the `imseg render` defaults):
//! `cargo bench -p imseg-render --bench render`. Prints the median wall time of several runs.

use std::time::Instant;

use imseg_render::{RenderOptions, label_colors, render};

/// A UV sphere with `slices` around y and `stacks` from pole to pole, radius 1, with a ripple
/// so that shading varies; labels: 8 longitude sectors times 2 hemispheres.
fn rippled_sphere(slices: usize, stacks: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>, Vec<u32>) {
    let mut pos = vec![[0.0, 1.0, 0.0]];
    for s in 1..stacks {
        let phi = std::f64::consts::PI * s as f64 / stacks as f64;
        for k in 0..slices {
            let theta = std::f64::consts::TAU * k as f64 / slices as f64;
            let r = 1.0 + 0.05 * (7.0 * theta).sin() * (5.0 * phi).sin();
            pos.push([
                r * phi.sin() * theta.cos(),
                r * phi.cos(),
                r * phi.sin() * theta.sin(),
            ]);
        }
    }
    pos.push([0.0, -1.0, 0.0]);
    let ring = |s: usize, k: usize| (1 + (s - 1) * slices + k % slices) as u32;
    let south = (pos.len() - 1) as u32;
    let mut tris = Vec::new();
    let mut labels = Vec::new();
    let label = |s: usize, k: usize| (8 * k / slices + 8 * (2 * s / stacks)) as u32;
    for k in 0..slices {
        tris.push([0, ring(1, k + 1), ring(1, k)]);
        labels.push(label(0, k));
        tris.push([south, ring(stacks - 1, k), ring(stacks - 1, k + 1)]);
        labels.push(label(stacks - 1, k));
    }
    for s in 1..stacks - 1 {
        for k in 0..slices {
            tris.push([ring(s, k), ring(s, k + 1), ring(s + 1, k + 1)]);
            tris.push([ring(s, k), ring(s + 1, k + 1), ring(s + 1, k)]);
            labels.extend([label(s, k); 2]);
        }
    }
    (pos, tris, labels)
}

fn median_seconds(runs: usize, mut f: impl FnMut()) -> f64 {
    f(); // warm-up: page faults of the first buffers, rayon pool start.
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[runs / 2]
}

#[allow(clippy::print_stdout)] // A bench reports on stdout.
fn main() {
    let (pos, tris, labels) = rippled_sphere(1000, 500);
    let colors = label_colors(&labels);
    let options = RenderOptions::default();
    let threads = rayon::current_num_threads();
    println!(
        "render bench: {} vertices, {} triangles, {} views of {}x{}, supersample {}, {threads} threads",
        pos.len(),
        tris.len(),
        options.views,
        options.width,
        options.height,
        options.supersample
    );
    let mut pixels = 0;
    let labelled = median_seconds(7, || {
        pixels = render(&pos, &tris, &colors, Some(&labels), &options)
            .unwrap()
            .rgb
            .len()
            / 3;
    });
    println!("with labels and boundary lines: median {labelled:.3} s ({pixels} pixels)");
    let plain = median_seconds(7, || {
        pixels = render(&pos, &tris, &colors, None, &options)
            .unwrap()
            .rgb
            .len()
            / 3;
    });
    println!("without labels: median {plain:.3} s");
    let mut ss1 = options.clone();
    ss1.supersample = 1;
    let single = median_seconds(7, || {
        pixels = render(&pos, &tris, &colors, Some(&labels), &ss1)
            .unwrap()
            .rgb
            .len()
            / 3;
    });
    println!("with labels, supersample 1: median {single:.3} s");
}
