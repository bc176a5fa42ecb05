//! `imseg band`: how well the band survives decimation (the paper's Figure 3).

use std::fmt::Write as _;
use std::time::Instant;

use imseg_decimate::{DecimateConfig, decimate_levels_triangles};
use imseg_segment::band::band_on_mesh;
use imseg_segment::timing::Timings;
use serde_json::json;

use crate::cli::BandArgs;
use crate::commands::options::{decimator, mass};
use crate::commands::{pipeline_failure, print_json, print_text};
use crate::failure::{CmdResult, Failure, input};
use crate::load::load;
use crate::output::Guard;
use crate::plot::{Panel, Series, render};
use crate::progress;

/// One level of the study.
struct Level {
    name: String,
    vertices: usize,
    eigenvalues: Vec<f64>,
    seconds: f64,
    max_error_relative: Option<f64>,
}

/// Runs `imseg band`.
pub fn run(args: &BandArgs) -> CmdResult {
    let guard = Guard::new(&[&args.mesh]);
    for p in [&args.csv, &args.plot].into_iter().flatten() {
        guard.check(p)?;
    }
    if args.band == 0 {
        return Err(input("--band must be at least 1"));
    }
    let mut targets = args.levels.clone();
    targets.sort_unstable_by(|a, b| b.cmp(a));
    targets.dedup();
    if targets.is_empty() || targets.contains(&0) {
        return Err(input("--levels must list positive vertex counts"));
    }
    let loaded = load(&args.mesh, &args.clean)?;
    let n = loaded.soup.n_vertices();
    if let Some(&t) = targets.iter().find(|&&t| t >= n) {
        return Err(input(format!(
            "level {t} is not below the mesh's {n} vertices: every level must decimate"
        )));
    }
    let mut band_config = imseg_segment::BandConfig::default();
    band_config.n_eigen = args.band;
    band_config.mass = mass(args.mass);
    let mut dc = DecimateConfig::default();
    dc.decimator = decimator(args.decimator)?;

    let t = Instant::now();
    let decimations = {
        let _stage = progress::stage(format!("decimating {n} vertices to {targets:?}"));
        decimate_levels_triangles(
            &loaded.soup.triangles,
            &loaded.soup.positions,
            &targets,
            &dc,
        )
        .map_err(|e| {
            Failure::Input(
                anyhow::Error::new(e).context(format!("{}: decimation", args.mesh.display())),
            )
        })?
    };
    let decimate_seconds = t.elapsed().as_secs_f64();

    let mut levels = Vec::new();
    if args.full {
        let _stage = progress::stage(format!("band at full resolution ({n} vertices)"));
        let t = Instant::now();
        let pairs = band_on_mesh(
            &loaded.soup.positions,
            &loaded.soup.triangles,
            &band_config,
            &mut Timings::default(),
        )
        .map_err(|e| pipeline_failure(e, &args.mesh))?;
        levels.push(Level {
            name: format!("full {n}"),
            vertices: n,
            eigenvalues: pairs.eigenvalues,
            seconds: t.elapsed().as_secs_f64(),
            max_error_relative: None,
        });
    }
    for d in &decimations {
        let nv = d.positions.len();
        let _stage = progress::stage(format!("band at {nv} vertices"));
        let t = Instant::now();
        let pairs = band_on_mesh(
            &d.positions,
            &d.triangles,
            &band_config,
            &mut Timings::default(),
        )
        .map_err(|e| pipeline_failure(e, &args.mesh))?;
        levels.push(Level {
            name: format!("{nv}"),
            vertices: nv,
            eigenvalues: pairs.eigenvalues,
            seconds: t.elapsed().as_secs_f64(),
            max_error_relative: Some(d.report.max_error_relative),
        });
    }
    // The reference is the finest level: full resolution with --full, else the largest proxy.
    let reference = levels[0].eigenvalues.clone();
    let deviations: Vec<Vec<f64>> = levels
        .iter()
        .map(|l| relative_deviation(&l.eigenvalues, &reference))
        .collect();

    if let Some(p) = &args.csv {
        let mut csv = String::from("level,vertices,index,eigenvalue,relative_deviation\n");
        for (l, dev) in levels.iter().zip(&deviations) {
            for (i, v) in l.eigenvalues.iter().enumerate() {
                let _ = writeln!(csv, "{},{},{i},{v:.12e},{:.6e}", l.name, l.vertices, dev[i]);
            }
        }
        guard.write(p, |w| w.write_all(csv.as_bytes()))?;
    }
    if let Some(p) = &args.plot {
        let svg = plot(&levels, &deviations, &crate::plot::file_name(&args.mesh));
        guard.write(p, |w| w.write_all(svg.as_bytes()))?;
    }
    guard.commit()?;
    let report = json!({
        "file": args.mesh.display().to_string(),
        "vertices": n,
        "faces": loaded.soup.n_faces(),
        "reference": levels[0].name,
        "decimate_seconds": decimate_seconds,
        "levels": levels.iter().zip(&deviations).map(|(l, dev)| json!({
            "level": l.name,
            "vertices": l.vertices,
            "eigenvalues": l.eigenvalues,
            "relative_deviation": dev,
            "within_1pct": leading_within(dev, 0.01),
            "within_2pct": leading_within(dev, 0.02),
            "within_5pct": leading_within(dev, 0.05),
            "max_error_relative": l.max_error_relative,
            "band_seconds": l.seconds,
        })).collect::<Vec<_>>(),
    });
    if args.json {
        print_json(&report)?;
    } else {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{}: {n} vertices; deviations relative to level '{}'",
            args.mesh.display(),
            levels[0].name
        );
        let _ = writeln!(
            out,
            "{:>10} {:>9} {:>9} {:>9} {:>9}",
            "level", "≤1%", "≤2%", "≤5%", "band s"
        );
        for (l, dev) in levels.iter().zip(&deviations) {
            let _ = writeln!(
                out,
                "{:>10} {:>9} {:>9} {:>9} {:>9.3}",
                l.name,
                leading_within(dev, 0.01),
                leading_within(dev, 0.02),
                leading_within(dev, 0.05),
                l.seconds
            );
        }
        let _ = writeln!(
            out,
            "(counts are leading nonzero eigenvalues, from index 1, within the tolerance)"
        );
        print_text(&out)?;
    }
    Ok(())
}

/// |λᵢ − λᵢ_ref| / λᵢ_ref per index; the zero eigenvalues (λ_ref ≈ 0) get the absolute
/// deviation divided by the first nonzero reference eigenvalue, so they stay comparable.
fn relative_deviation(values: &[f64], reference: &[f64]) -> Vec<f64> {
    let top = reference.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let scale = reference
        .iter()
        .copied()
        .find(|&v| v > 1e-8 * top)
        .unwrap_or(1.0);
    values
        .iter()
        .zip(reference)
        .map(|(&v, &r)| {
            let denom = if r > 1e-8 * top { r } else { scale };
            (v - r).abs() / denom
        })
        .collect()
}

/// How many leading eigenvalues from index 1 on stay within `tol`.
fn leading_within(dev: &[f64], tol: f64) -> usize {
    dev.iter().skip(1).take_while(|&&d| d <= tol).count()
}

/// The points of one level's line, from its index and data.
type PointsOf<'a> = dyn Fn(usize, &Level) -> Vec<(f64, f64)> + 'a;

fn plot(levels: &[Level], deviations: &[Vec<f64>], title: &str) -> String {
    let series = |f: &PointsOf| -> Vec<Series> {
        levels
            .iter()
            .enumerate()
            .map(|(i, l)| Series {
                label: if l.name.starts_with("full") {
                    l.name.clone()
                } else {
                    format!("{} v", l.name)
                },
                points: f(i, l),
            })
            .collect()
    };
    let top = Panel {
        title: format!("band across decimation levels: {title}"),
        x_label: "index".into(),
        y_label: "eigenvalue".into(),
        series: series(&|_, l| {
            l.eigenvalues
                .iter()
                .enumerate()
                .map(|(i, &v)| (i as f64, v))
                .collect()
        }),
        marks: Vec::new(),
    };
    let bottom = Panel {
        title: format!("relative deviation from '{}'", levels[0].name),
        x_label: "index".into(),
        y_label: "|λ − λ_ref| / λ_ref".into(),
        series: series(&|li, _| {
            deviations[li]
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, &d)| (i as f64, d))
                .collect()
        }),
        marks: Vec::new(),
    };
    render(&[top, bottom])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deviation_counts_leading_indices_only() {
        let reference = [0.0, 1.0, 2.0, 3.0, 4.0];
        let values = [1e-12, 1.005, 2.03, 3.0, 4.5];
        let dev = relative_deviation(&values, &reference);
        assert!(dev[0] < 1e-11);
        assert_eq!(leading_within(&dev, 0.01), 1);
        // Index 2 deviates by 1.5 %: it stops the 1 % count, and from 2 % on the run goes to
        // index 3; index 4 (12.5 %) ends every run below 20 %.
        assert_eq!(leading_within(&dev, 0.02), 3);
        assert_eq!(leading_within(&dev, 0.05), 3);
        assert_eq!(leading_within(&dev, 0.2), 4);
    }
}
