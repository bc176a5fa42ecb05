//! `imseg band`: how well the band survives decimation (the paper's Figure 3).

use std::fmt::Write as _;
use std::time::Instant;

use imseg_decimate::{DecimateConfig, decimate_levels_triangles};
use imseg_halfedge::ManifoldMesh;
use imseg_render::{StudyLevel, band_study_panels, plot_svg};
use imseg_segment::BandConfig;
use imseg_segment::band::band_on_mesh;
use imseg_segment::band_study::{BandStudy, SolvedLevel};
use imseg_segment::timing::Timings;
use serde::Serialize;

use crate::cli::BandArgs;
use crate::commands::options::base_options;
use crate::commands::{file_name, pipeline_failure, print_json, print_text};
use crate::failure::{Classify, CmdResult, Failure, input};
use crate::load::load;
use crate::output::Guard;
use crate::progress;

/// Runs `imseg band`: check the options, decimate to every level, solve each level's band,
/// then write the files and the report.
pub fn run(args: &BandArgs) -> CmdResult {
    let guard = Guard::new(&[&args.mesh]);
    for p in [&args.csv, &args.plot].into_iter().flatten() {
        guard.check(p)?;
    }
    // Checked by the library before the mesh is read (`--band 0`, a decimator this build lacks).
    let band_config = base_options(&args.base)?.config().map_err(input)?;
    let targets = level_targets(&args.levels)?;
    let loaded = load(&args.mesh, &args.clean)?;
    let n = loaded.mesh.n_vertices();
    if let Some(&t) = targets.iter().find(|&&t| t >= n) {
        return Err(input(format!(
            "level {t} is not below the mesh's {n} vertices: every level must decimate"
        )));
    }
    let study = solve_levels(args, &band_config, &loaded.mesh, &targets)?;
    write_files(args, &guard, &study)?;
    guard.commit()?;
    if args.json {
        let report = StudyReport {
            file: args.mesh.display().to_string(),
            vertices: n,
            faces: loaded.mesh.n_faces(),
            study: &study,
        };
        print_json(&serde_json::to_value(report).runtime_err("cannot encode the report")?)
    } else {
        print_text(&human(args, n, &study))
    }
}

/// `imseg band --json`: the library's study with the mesh it was run on.
#[derive(Serialize)]
struct StudyReport<'a> {
    file: String,
    vertices: usize,
    faces: usize,
    #[serde(flatten)]
    study: &'a BandStudy,
}

/// The levels' vertex counts, largest first, each once.
fn level_targets(levels: &[usize]) -> CmdResult<Vec<usize>> {
    let mut targets = levels.to_vec();
    targets.sort_unstable_by(|a, b| b.cmp(a));
    targets.dedup();
    if targets.is_empty() || targets.contains(&0) {
        return Err(input("--levels must list positive vertex counts"));
    }
    Ok(targets)
}

/// Decimates to every level and solves each band (the mesh itself first with `--full`),
/// showing progress between them.
fn solve_levels(
    args: &BandArgs,
    band_config: &BandConfig,
    mesh: &ManifoldMesh,
    targets: &[usize],
) -> CmdResult<BandStudy> {
    let n = mesh.n_vertices();
    let mut dc = DecimateConfig::default();
    dc.decimator = band_config.decimator;

    let t = Instant::now();
    let decimations = {
        let _stage = progress::stage(format!("decimating {n} vertices to {targets:?}"));
        decimate_levels_triangles(mesh.triangles(), mesh.positions(), targets, &dc).map_err(
            |e| {
                Failure::Input(
                    anyhow::Error::new(e).context(format!("{}: decimation", args.mesh.display())),
                )
            },
        )?
    };
    let decimate_seconds = t.elapsed().as_secs_f64();

    let solve = |positions: &[[f64; 3]], triangles: &[[u32; 3]]| {
        let t = Instant::now();
        band_on_mesh(positions, triangles, band_config, &mut Timings::default())
            .map(|pairs| (pairs.eigenvalues, t.elapsed().as_secs_f64()))
            .map_err(|e| pipeline_failure(e, &args.mesh))
    };
    let mut levels = Vec::new();
    if args.base.full {
        let _stage = progress::stage(format!("band at full resolution ({n} vertices)"));
        let (eigenvalues, seconds) = solve(mesh.positions(), mesh.triangles())?;
        levels.push(SolvedLevel {
            name: format!("full {n}"),
            vertices: n,
            eigenvalues,
            seconds,
            max_error_relative: None,
        });
    }
    for d in &decimations {
        let nv = d.positions.len();
        let _stage = progress::stage(format!("band at {nv} vertices"));
        let (eigenvalues, seconds) = solve(&d.positions, &d.triangles)?;
        levels.push(SolvedLevel {
            name: format!("{nv}"),
            vertices: nv,
            eigenvalues,
            seconds,
            max_error_relative: Some(d.report.max_error_relative),
        });
    }
    // The reference is the finest level: full resolution with --full, else the largest proxy.
    BandStudy::new(levels, decimate_seconds).ok_or_else(|| input("no level to study"))
}

/// `--csv` and `--plot`.
fn write_files(args: &BandArgs, guard: &Guard, study: &BandStudy) -> CmdResult {
    if let Some(p) = &args.csv {
        let mut csv = String::from("level,vertices,index,eigenvalue,relative_deviation\n");
        for l in &study.levels {
            for (i, v) in l.eigenvalues.iter().enumerate() {
                let _ = writeln!(
                    csv,
                    "{},{},{i},{v:.12e},{:.6e}",
                    l.level, l.vertices, l.relative_deviation[i]
                );
            }
        }
        guard.write(p, |w| w.write_all(csv.as_bytes()))?;
    }
    if let Some(p) = &args.plot {
        let svg = plot(study, &file_name(&args.mesh));
        guard.write(p, |w| w.write_all(svg.as_bytes()))?;
    }
    Ok(())
}

/// The report as text: one line per level with its counts within 1, 2 and 5 %.
fn human(args: &BandArgs, n: usize, study: &BandStudy) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {n} vertices; deviations relative to level '{}'",
        args.mesh.display(),
        study.reference
    );
    let _ = writeln!(
        out,
        "{:>10} {:>9} {:>9} {:>9} {:>9}",
        "level", "≤1%", "≤2%", "≤5%", "band s"
    );
    for l in &study.levels {
        let _ = writeln!(
            out,
            "{:>10} {:>9} {:>9} {:>9} {:>9.3}",
            l.level, l.within_1pct, l.within_2pct, l.within_5pct, l.band_seconds
        );
    }
    let _ = writeln!(
        out,
        "(counts are leading nonzero eigenvalues, from index 1, within the tolerance)"
    );
    out
}

/// The bands of all levels and their deviations from the first (the paper's Figure 3).
fn plot(study: &BandStudy, title: &str) -> String {
    let labels: Vec<String> = study
        .levels
        .iter()
        .map(|l| {
            if l.level.starts_with("full") {
                l.level.clone()
            } else {
                format!("{} v", l.level)
            }
        })
        .collect();
    let levels: Vec<StudyLevel<'_>> = study
        .levels
        .iter()
        .zip(&labels)
        .map(|(l, label)| StudyLevel {
            label,
            eigenvalues: &l.eigenvalues,
            deviations: &l.relative_deviation,
        })
        .collect();
    plot_svg(&band_study_panels(title, &study.reference, &levels))
}
