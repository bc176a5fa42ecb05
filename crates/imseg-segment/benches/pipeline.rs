//! Whole-pipeline benchmark: `segment` with k = 10 on the multiresolution path (band on a
//! 2000-vertex QEM proxy, prolongation + subspace refinement at full resolution) against the
//! direct full-resolution solve (`force_full`: shift-invert Lanczos on the full mesh, for the
//! 40-pair band and for 10 pairs), stage by stage; and SpMV `L·x` in natural, shuffled and
//! Morton vertex order at about 1M vertices.
//!
//! Run: `cargo bench -p imseg-segment --bench pipeline -- [CASE…] [--write DIR]`, cases
//! `psb1` (PSB 1, 4706 vertices), `koala` (49,999), `igea` (134,345), `igea-x4` (one Loop
//! subdivision of Igea, 537,374), `armadillo-x64` (three Loop subdivisions of the odedstein
//! armadillo, 933,442), `spmv` (the reordering study on `armadillo-x64`); no case = all.
//! `scripts/bench.sh` runs each case in its own process under `/usr/bin/time -v`, so the peak
//! memory of one case does not hide another's. `--write DIR` also writes each mesh as binary
//! PLY (`DIR/CASE.ply`) for the command-line and Python-peer comparison.
//!
//! Environment: `IMSEG_BENCH_DIRECT40_MAX` (default 600,000) and `IMSEG_BENCH_DIRECT10_MAX`
//! (default 2,000,000) cap the vertex count of the direct solves (they take minutes above).
//! Every timing is a median: 5 runs when one run takes under 1 s, 3 under 10 s, otherwise 1.
//! `VmHWM` (the process's peak resident set) is printed after the multiresolution runs, before
//! any direct solve, so it is the multiresolution path's peak (loading included).
#![allow(clippy::print_stdout, clippy::print_stderr)] // A benchmark's job is to print its table.

use imseg_halfedge::ManifoldMesh;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use imseg_halfedge::generators::{Subdivision, subdivide};
use imseg_halfedge::{CleanConfig, TriangleSoup, clean};
use imseg_laplacian::cotan_laplacian;
use imseg_segment::reorder::{Reordering, morton_order};
use imseg_segment::{KChoice, SegmentConfig, Segmentation, segment};
use sprs::CsMat;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data");

/// Stage names in pipeline order (those a run did not have print as `-`).
const STAGES: [&str; 15] = [
    "reorder",
    "decimate",
    "laplacian",
    "band",
    "laplacian_full",
    "prolongate",
    "factorize",
    "face_topology",
    "refine",
    "lanczos_fallback",
    "embedding",
    "kmeans",
    "labels",
    "total",
    "cpu",
];

/// Index of the wall-clock total in `STAGES` (the CPU seconds follow it).
const TOTAL: usize = 13;

/// A benchmark mesh: a file under `DATA` and how many Loop subdivisions to apply.
struct Case {
    name: &'static str,
    file: &'static str,
    subdivisions: usize,
}

const CASES: [Case; 5] = [
    Case {
        name: "psb1",
        file: "psb_dev/off/1.off",
        subdivisions: 0,
    },
    Case {
        name: "koala",
        file: "odedstein_meshes/koala/koala.obj.gz",
        subdivisions: 0,
    },
    Case {
        name: "igea",
        file: "common_3d_test_models/igea_triangles.off.gz",
        subdivisions: 0,
    },
    Case {
        name: "igea-x4",
        file: "common_3d_test_models/igea_triangles.off.gz",
        subdivisions: 1,
    },
    Case {
        name: "armadillo-x64",
        file: "odedstein_meshes/armadillo/armadillo.obj",
        subdivisions: 3,
    },
];

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Peak resident set of this process so far, MiB.
fn peak_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|k| k.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// CPU seconds (user + system, all threads) of this process so far, from `/proc/self/stat`
/// (clock ticks of 10 ms).
fn cpu_secs() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = s.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| {
        f.get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (tick(11) + tick(12)) / 100.0
}

fn load_avg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

/// Reads, cleans and subdivides a case's mesh, or `None` (with a message) when the file is
/// absent or unreadable.
fn load(case: &Case) -> Option<TriangleSoup> {
    let path = Path::new(DATA).join(case.file);
    let t = Instant::now();
    let soup = match imseg_halfedge::io::read_path(&path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("skipping {} ({}): {e}", case.name, path.display());
            return None;
        }
    };
    let mut soup = match clean(&soup, &CleanConfig::default()) {
        Ok(c) => c.mesh.into_soup(),
        Err(e) => {
            eprintln!("skipping {}: clean failed: {e}", case.name);
            return None;
        }
    };
    let read = t.elapsed().as_secs_f64();
    let t = Instant::now();
    for _ in 0..case.subdivisions {
        soup = subdivide(&soup, Subdivision::Loop);
    }
    println!(
        "{}: {} vertices, {} faces; read+clean {read:.3} s, {} Loop subdivisions {:.3} s; load average {}",
        case.name,
        soup.positions.len(),
        soup.triangles.len(),
        case.subdivisions,
        t.elapsed().as_secs_f64(),
        load_avg()
    );
    Some(soup)
}

/// Median stage times (and total) of repeated `segment` runs, with the last run's result.
struct Timed {
    runs: usize,
    stages: Vec<f64>,
    last: Segmentation,
}

fn run(soup: &TriangleSoup, config: &SegmentConfig) -> Result<Timed, String> {
    let mut per_stage: Vec<Vec<f64>> = vec![Vec::new(); STAGES.len()];
    let mut runs = 0;
    let mut last;
    loop {
        let t = Instant::now();
        let c = cpu_secs();
        let s = segment(&ManifoldMesh::try_from(soup).expect("a valid mesh"), config)
            .map_err(|e| e.to_string())?;
        let wall = t.elapsed().as_secs_f64();
        let cpu = cpu_secs() - c;
        for (i, stage) in STAGES.iter().enumerate() {
            let v = if *stage == "total" {
                wall
            } else if *stage == "cpu" {
                cpu
            } else if s.timings.0.iter().any(|(n, _)| n == stage) {
                s.timings.get(stage)
            } else {
                f64::NAN
            };
            per_stage[i].push(v);
        }
        runs += 1;
        last = s;
        let first = per_stage[TOTAL][0];
        let wanted = if first < 1.0 {
            5
        } else if first < 10.0 {
            3
        } else {
            1
        };
        if runs >= wanted {
            break;
        }
    }
    Ok(Timed {
        runs,
        stages: per_stage.into_iter().map(median).collect(),
        last,
    })
}

fn fmt_secs(s: f64) -> String {
    if s.is_nan() {
        "-".into()
    } else if s < 0.01 {
        format!("{s:.4}")
    } else {
        format!("{s:.3}")
    }
}

fn print_row(case: &str, n: usize, mode: &str, t: &Timed) {
    let cells: Vec<String> = t.stages.iter().map(|&s| fmt_secs(s)).collect();
    let iters = t.last.refinement.as_ref().map_or("-".to_string(), |r| {
        format!(
            "{}{}",
            r.iterations,
            if r.fell_back_to_lanczos {
                " (fallback)"
            } else {
                ""
            }
        )
    });
    println!(
        "| {case} | {n} | {mode} | {} | {} | {iters} | {:.2e} |",
        t.runs,
        cells.join(" | "),
        t.last.residuals.iter().copied().fold(0.0, f64::max)
    );
}

fn pipeline_case(case: &Case, write: Option<&Path>) {
    let Some(soup) = load(case) else { return };
    if let Some(dir) = write {
        let path = dir.join(format!("{}.ply", case.name));
        match imseg_halfedge::io::write_path(&path, &soup) {
            Ok(()) => println!("wrote {}", path.display()),
            Err(e) => eprintln!("could not write {}: {e}", path.display()),
        }
    }
    let n = soup.positions.len();
    println!(
        "| case | #V | mode | runs | {} | refine its | max residual |",
        STAGES.join(" | ")
    );
    println!(
        "|---|---:|---|---:|{}---:|---:|",
        "---:|".repeat(STAGES.len())
    );

    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(10);
    let multires = match run(&soup, &config) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("{}: multiresolution segment failed: {e}", case.name);
            return;
        }
    };
    print_row(case.name, n, "multires", &multires);
    let multires_peak = peak_mib();
    let multires_total = multires.stages[TOTAL];
    let multires_cpu = multires.stages[TOTAL + 1];

    let mut ratios = Vec::new();
    for (mode, nev, cap) in [
        (
            "direct40",
            40,
            env_usize("IMSEG_BENCH_DIRECT40_MAX", 600_000),
        ),
        (
            "direct10",
            10,
            env_usize("IMSEG_BENCH_DIRECT10_MAX", 2_000_000),
        ),
    ] {
        if n <= config.band.proxy_threshold {
            // Below the threshold the pipeline already solves on the mesh itself.
            continue;
        }
        if n > cap {
            println!(
                "| {} | {n} | {mode} | skipped (above {cap} vertices) |",
                case.name
            );
            continue;
        }
        let mut direct = config.clone();
        direct.band.force_full = true;
        direct.band.n_eigen = nev;
        match run(&soup, &direct) {
            Ok(t) => {
                print_row(case.name, n, mode, &t);
                ratios.push(format!(
                    "{mode}/multires={:.2}x(cpu:{:.2}x)",
                    t.stages[TOTAL] / multires_total,
                    t.stages[TOTAL + 1] / multires_cpu
                ));
            }
            Err(e) => eprintln!("{}: {mode} segment failed: {e}", case.name),
        }
    }
    println!(
        "RESULT {} vertices={n} multires_total={multires_total:.4} multires_cpu={multires_cpu:.2} multires_peak_mib={multires_peak:.0} process_peak_mib={:.0} {} load={}",
        case.name,
        peak_mib(),
        ratios.join(" "),
        load_avg().replace(' ', "/")
    );
}

/// `y = L x` with a plain CSR loop (one thread).
fn spmv(l: &CsMat<f64>, x: &[f64], y: &mut [f64]) {
    let (indptr, indices, data) = (l.indptr(), l.indices(), l.data());
    let indptr = indptr.raw_storage();
    for (i, yi) in y.iter_mut().enumerate() {
        let mut acc = 0.0;
        for k in indptr[i]..indptr[i + 1] {
            acc += data[k] * x[indices[k]];
        }
        *yi = acc;
    }
}

/// A uniformly random permutation (Fisher–Yates with SplitMix64, fixed seed).
fn shuffled(n: usize, seed: u64) -> Reordering {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let mut order: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        let j = (next() % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
    let mut rank = vec![0u32; n];
    for (new, &old) in order.iter().enumerate() {
        rank[old as usize] = new as u32;
    }
    Reordering { order, rank }
}

/// Median seconds of one SpMV over `reps` products (after one warm-up).
fn time_spmv(l: &CsMat<f64>, reps: usize) -> f64 {
    let n = l.rows();
    let x: Vec<f64> = (0..n).map(|i| ((i % 97) as f64).sin()).collect();
    let mut y = vec![0.0; n];
    spmv(l, &x, &mut y);
    let times: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            spmv(l, black_box(&x), &mut y);
            black_box(&y);
            t.elapsed().as_secs_f64()
        })
        .collect();
    median(times)
}

/// Mean |i − j| over the off-diagonal entries of `l`, relative to n: a bandwidth measure.
fn mean_offset(l: &CsMat<f64>) -> f64 {
    let n = l.rows();
    let mut sum = 0.0;
    let mut count = 0usize;
    for (row, vec) in l.outer_iterator().enumerate() {
        for (col, _) in vec.iter() {
            if col != row {
                sum += row.abs_diff(col) as f64;
                count += 1;
            }
        }
    }
    sum / count.max(1) as f64 / n as f64
}

fn spmv_case() {
    let case = &CASES[4];
    let Some(soup) = load(case) else { return };
    let reps = 21;
    let n = soup.positions.len();
    println!(
        "SpMV L·x (plain CSR loop, one thread), {} mesh, median of {reps}",
        case.name
    );
    println!(
        "| order | #V | nnz(L) | reorder s | assemble L s | SpMV s | vs natural | mean abs(i-j)/n |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    let shuffle = shuffled(n, 0x5eed);
    let shuffled_positions = shuffle.apply_positions(&soup.positions);
    let shuffled_triangles = shuffle.apply_triangles(&soup.triangles);
    // Morton from the shuffled order: the sort must undo the shuffle by itself.
    let t = Instant::now();
    let morton = morton_order(&shuffled_positions);
    let morton_secs = t.elapsed().as_secs_f64();
    let variants = [
        (
            "natural",
            soup.positions.clone(),
            soup.triangles.clone(),
            f64::NAN,
        ),
        (
            "shuffled",
            shuffled_positions.clone(),
            shuffled_triangles.clone(),
            f64::NAN,
        ),
        (
            "shuffled, then Morton",
            morton.apply_positions(&shuffled_positions),
            morton.apply_triangles(&shuffled_triangles),
            morton_secs,
        ),
    ];
    let mut natural = f64::NAN;
    for (name, positions, triangles, reorder_secs) in &variants {
        let t = Instant::now();
        let l = match cotan_laplacian(positions, triangles) {
            Ok(l) => l,
            Err(e) => {
                eprintln!("spmv: assembly failed: {e}");
                return;
            }
        };
        let assemble = t.elapsed().as_secs_f64();
        let secs = time_spmv(&l, reps);
        if *name == "natural" {
            natural = secs;
        }
        println!(
            "| {name} | {n} | {} | {} | {assemble:.3} | {secs:.5} | {:.2}x | {:.2e} |",
            l.nnz(),
            fmt_secs(*reorder_secs),
            secs / natural,
            mean_offset(&l)
        );
    }
    println!("RESULT spmv load={}", load_avg().replace(' ', "/"));
}

fn main() {
    let mut names = Vec::new();
    let mut write: Option<PathBuf> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--bench" => {}
            "--write" => write = args.next().map(PathBuf::from),
            _ => names.push(a),
        }
    }
    if names.is_empty() {
        names = CASES.iter().map(|c| c.name.to_string()).collect();
        names.push("spmv".into());
    }
    println!(
        "imseg-segment pipeline bench, k = 10, {} rayon threads, load average {}",
        rayon::current_num_threads(),
        load_avg()
    );
    if let Some(dir) = &write
        && let Err(e) = std::fs::create_dir_all(dir)
    {
        eprintln!("cannot create {}: {e}", dir.display());
    }
    for name in &names {
        if name == "spmv" {
            spmv_case();
        } else if let Some(case) = CASES.iter().find(|c| c.name == name) {
            pipeline_case(case, write.as_deref());
        } else {
            eprintln!(
                "unknown case {name}; cases: {} spmv",
                CASES.iter().map(|c| c.name).collect::<Vec<_>>().join(" ")
            );
        }
    }
}
