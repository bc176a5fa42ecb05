//! Ours (QEM) against `meshopt::simplify`, decimating to 2000 vertices.
//!
//! Run: `cargo bench -p imseg-decimate --bench decimate` (release). Environment:
//! `IMSEG_BENCH_MAX_VERTICES` (default 2,000,000) skips larger meshes, `IMSEG_BENCH_RUNS`
//! (default 3) sets the repetitions per timing (the median is printed),
//! `IMSEG_BENCH_MESHES` (comma-separated mesh files) benches those files instead of the
//! built-in cases (`scripts/ratios.sh` uses it).
//!
//! Columns: `ours` = `decimate` with the QEM backend minus the time of `prolongation` on its
//! result (the collapse alone, comparable with meshopt's call); `P` = that prolongation;
//! `meshopt` = the bare `meshopt::simplify` call on prepared f32 buffers; `meshopt+P` =
//! `decimate` with `Decimator::Meshopt` (simplify, compaction, nearest-survivor Dijkstra and
//! P). Errors are relative to the bounding-box diagonal: `H` = vertex-sampled symmetric
//! Hausdorff distance, `RMS` = root mean square of the same samples (both directions).
#![allow(clippy::print_stdout)]

use std::path::Path;
use std::time::Instant;

use imseg_decimate::{
    DecimateConfig, Decimation, Decimator, Target, decimate, point_to_surface_distances,
    prolongation,
};
use imseg_halfedge::generators::{self, Subdivision};
use imseg_halfedge::{CleanConfig, ManifoldMesh, TriangleSoup, clean};

const TARGET: usize = 2000;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let out = f();
        times.push(t.elapsed().as_secs_f64());
        last = Some(out);
    }
    (median(times), last.expect("runs >= 1"))
}

/// (Hausdorff, RMS) between the fine and coarse surfaces, sampled at both vertex sets,
/// relative to `diag`.
fn errors(
    fine: &TriangleSoup,
    coarse_p: &[[f64; 3]],
    coarse_t: &[[u32; 3]],
    diag: f64,
) -> (f64, f64) {
    let fc = point_to_surface_distances(&fine.positions, coarse_p, coarse_t);
    let cf = point_to_surface_distances(coarse_p, &fine.positions, &fine.triangles);
    let max = fc.iter().chain(&cf).fold(0.0f64, |m, &d| m.max(d));
    let ss: f64 = fc.iter().chain(&cf).map(|d| d * d).sum();
    let rms = (ss / (fc.len() + cf.len()) as f64).sqrt();
    (max / diag, rms / diag)
}

fn diagonal(p: &[[f64; 3]]) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for q in p {
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt()
}

fn bench(name: &str, fine: &TriangleSoup, runs: usize) {
    let mesh = ManifoldMesh::try_from(fine.clone()).expect("manifold");
    let diag = diagonal(&fine.positions);
    let config = DecimateConfig::with_target(Target::Vertices(TARGET));
    let (t_ours, ours): (f64, Decimation) =
        time(runs, || decimate(&mesh, &config).expect("decimates"));
    let (t_p, _) = time(runs, || {
        prolongation(
            &fine.positions,
            &ours.positions,
            &ours.triangles,
            &ours.representative,
        )
    });
    let t_collapse = t_ours - t_p;

    let flat: Vec<f32> = fine
        .positions
        .iter()
        .flat_map(|p| p.map(|x| x as f32))
        .collect();
    let indices: Vec<u32> = fine.triangles.iter().flatten().copied().collect();
    let adapter =
        meshopt::VertexDataAdapter::new(meshopt::typed_to_bytes(&flat), 12, 0).expect("adapter");
    // The backend's conversion: an interior collapse removes one vertex and two faces.
    let target_faces = fine.triangles.len() - 2 * (fine.positions.len() - TARGET);
    let (t_mo, _) = time(runs, || {
        meshopt::simplify(
            &indices,
            &adapter,
            target_faces * 3,
            f32::MAX,
            meshopt::SimplifyOptions::ErrorAbsolute,
            None,
        )
    });
    let mut mo_config = config.clone();
    mo_config.decimator = Decimator::Meshopt;
    let (t_mo_full, mo) = time(runs, || {
        decimate(&mesh, &mo_config).expect("meshopt decimates")
    });

    let (h_ours, rms_ours) = errors(fine, &ours.positions, &ours.triangles, diag);
    let (h_mo, rms_mo) = errors(fine, &mo.positions, &mo.triangles, diag);
    println!(
        "| {name} | {} | {} / {} | {:.3} | {:.3} | {:.3} | {:.3} | **{:.2}** | {:.2e} / {:.2e} | {:.2e} / {:.2e} | {} / {} / {} |",
        fine.positions.len(),
        ours.report.n_vertices,
        mo.report.n_vertices,
        t_collapse,
        t_p,
        t_mo,
        t_mo_full,
        t_collapse / t_mo,
        h_ours,
        rms_ours,
        h_mo,
        rms_mo,
        ours.report.rejected_link,
        ours.report.rejected_flip,
        ours.report.rejected_quality,
    );
}

fn main() {
    let max_vertices: usize = std::env::var("IMSEG_BENCH_MAX_VERTICES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2_000_000);
    let runs: usize = std::env::var("IMSEG_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3)
        .max(1);
    println!(
        "decimation to {TARGET} vertices, median of {runs}, {} rayon threads; times in seconds, errors relative to the bbox diagonal",
        rayon::current_num_threads()
    );
    println!(
        "| mesh | #V | #V ours / meshopt | ours | P | meshopt | meshopt+P | ours/meshopt | H / RMS ours | H / RMS meshopt | rejected link / flip / quality |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let cases = match std::env::var("IMSEG_BENCH_MESHES") {
        Ok(files) => file_cases(&files),
        Err(_) => builtin_cases(),
    };
    for (name, soup) in &cases {
        if soup.positions.len() <= max_vertices {
            bench(name, soup, runs);
        }
    }
}

/// Icospheres, the PSB armadillo and its Loop subdivisions.
fn builtin_cases() -> Vec<(String, TriangleSoup)> {
    let mut cases: Vec<(String, TriangleSoup)> = Vec::new();
    for level in [5, 7, 8] {
        cases.push((format!("icosphere({level})"), generators::icosphere(level)));
    }
    let psb = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/psb_dev/off/281.off"
    ));
    match imseg_halfedge::io::read_path(psb) {
        Ok(soup) => {
            let mut s = clean(&soup, &CleanConfig::default())
                .expect("PSB 281 cleans")
                .mesh
                .into_soup();
            cases.push(("PSB 281 armadillo".into(), s.clone()));
            for k in 1..=3 {
                s = generators::subdivide(&s, Subdivision::Loop);
                cases.push((format!("PSB 281, Loop x{k}"), s.clone()));
            }
        }
        Err(e) => eprintln!("skipping PSB 281 ({}): {e}", psb.display()),
    }
    cases
}

/// The meshes of `IMSEG_BENCH_MESHES`, cleaned; a file that fails is skipped with a message.
fn file_cases(files: &str) -> Vec<(String, TriangleSoup)> {
    let mut cases = Vec::new();
    for file in files.split(',').filter(|f| !f.is_empty()) {
        let soup = match imseg_halfedge::io::read_path(Path::new(file)) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("skipping {file}: {e}");
                continue;
            }
        };
        match clean(&soup, &CleanConfig::default()) {
            Ok(c) => cases.push((
                file.rsplit('/').next().unwrap_or(file).into(),
                c.mesh.into_soup(),
            )),
            Err(e) => eprintln!("skipping {file}: {e}"),
        }
    }
    cases
}
