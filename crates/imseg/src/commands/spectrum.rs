//! `imseg spectrum`: the band, its gaps and residuals.

use std::fmt::Write as _;

use imseg_render::{band_panel, plot_svg};
use imseg_segment::gaps::{GapRule, rank_gaps};
use imseg_segment::{Band, compute_band};
use serde_json::json;

use crate::cli::SpectrumArgs;
use crate::commands::options::{band_config, check_proxy, operator};
use crate::commands::{file_name, mesh_failure, print_json, print_text};
use crate::failure::{CmdResult, input};
use crate::load::load;
use crate::output::Guard;
use crate::progress;

/// Runs `imseg spectrum`.
pub fn run(args: &SpectrumArgs) -> CmdResult {
    let guard = Guard::new(&[&args.mesh]);
    if let Some(p) = &args.plot {
        guard.check(p)?;
    }
    if args.band.band == 0 {
        return Err(input("--band must be at least 1"));
    }
    let loaded = load(&args.mesh, &args.clean)?;
    let mut config = band_config(&args.band)?;
    config.operator = operator(args.operator);
    let n = loaded.mesh.n_vertices();
    check_proxy(&config, n)?;
    let message = if config.uses_proxy(n) {
        format!(
            "decimating {n} vertices to {} and solving the band",
            config.proxy_vertices
        )
    } else {
        format!("solving the band on {n} vertices")
    };
    let band = {
        let _stage = progress::stage(message);
        compute_band(loaded.mesh.positions(), loaded.mesh.triangles(), &config)
            .map_err(|e| mesh_failure(e, &loaded))?
    };
    let report = report(&band, n, loaded.mesh.n_faces(), args);
    if let Some(p) = &args.plot {
        let svg = plot(&band, &report, &file_name(&args.mesh));
        guard.write(p, |w| w.write_all(svg.as_bytes()))?;
    }
    guard.commit()?;
    if args.json {
        print_json(&report)?;
    } else {
        print_text(&human(&report))?;
    }
    Ok(())
}

/// The JSON report: at least `vertices`, `eigenvalues` (ascending) and `residuals`.
fn report(
    band: &Band,
    n_vertices: usize,
    n_faces: usize,
    args: &SpectrumArgs,
) -> serde_json::Value {
    let values = band.eigenvalues();
    let gaps: Vec<f64> = values.windows(2).map(|w| w[1] - w[0]).collect();
    let candidates = rank_gaps(values, GapRule::default(), (2, 20)).unwrap_or_default();
    let proxy = band.proxy.as_ref().map(|d| {
        json!({
            "vertices": d.positions.len(),
            "faces": d.triangles.len(),
            "max_error_relative": d.report.max_error_relative,
            "target_reached": d.report.target_reached,
        })
    });
    json!({
        "file": args.mesh.display().to_string(),
        "vertices": n_vertices,
        "faces": n_faces,
        "operator": format!("{:?}", args.operator).to_lowercase(),
        "mass": format!("{:?}", args.band.mass).to_lowercase(),
        "solved_vertices": band.solved_vertices,
        "proxy": proxy,
        "eigenvalues": values,
        "residuals": band.pairs.residuals,
        "n_converged": band.pairs.n_converged,
        "gaps": gaps,
        "candidates": candidates.iter().take(10).map(|c| json!({"k": c.k, "score": c.score, "gap": c.gap})).collect::<Vec<_>>(),
        "solver": {
            "sigma": band.pairs.stats.sigma,
            "operator_applications": band.pairs.stats.operator_applications,
            "restarts": band.pairs.stats.restarts,
        },
        "timings": band.timings.0.iter().map(|(s, t)| json!({"stage": s, "seconds": t})).collect::<Vec<_>>(),
    })
}

fn human(r: &serde_json::Value) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} vertices, {} faces",
        r["file"].as_str().unwrap_or(""),
        r["vertices"],
        r["faces"]
    );
    if r["proxy"].is_null() {
        let _ = writeln!(out, "band solved on the mesh itself");
    } else {
        let _ = writeln!(
            out,
            "band solved on a {}-vertex proxy (max decimation error {:.2e} of the bbox diagonal)",
            r["proxy"]["vertices"],
            r["proxy"]["max_error_relative"]
                .as_f64()
                .unwrap_or(f64::NAN)
        );
    }
    let _ = writeln!(
        out,
        "{:>5} {:>14} {:>12} {:>10}",
        "index", "eigenvalue", "gap", "residual"
    );
    let values = r["eigenvalues"].as_array().cloned().unwrap_or_default();
    let residuals = r["residuals"].as_array().cloned().unwrap_or_default();
    for (i, v) in values.iter().enumerate() {
        let v = v.as_f64().unwrap_or(f64::NAN);
        let gap = if i == 0 {
            f64::NAN
        } else {
            v - values[i - 1].as_f64().unwrap_or(f64::NAN)
        };
        let res = residuals
            .get(i)
            .and_then(serde_json::Value::as_f64)
            .unwrap_or(f64::NAN);
        let gap = if gap.is_nan() {
            String::from("-")
        } else {
            format!("{gap:.6e}")
        };
        let _ = writeln!(out, "{i:>5} {v:>14.6e} {gap:>12} {res:>10.1e}");
    }
    let cands: Vec<String> = r["candidates"]
        .as_array()
        .map(|a| a.iter().take(5).map(|c| c["k"].to_string()).collect())
        .unwrap_or_default();
    let _ = writeln!(
        out,
        "best gap candidates for k (best first): {}",
        cands.join(", ")
    );
    let times: Vec<String> = r["timings"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|t| {
                    format!(
                        "{} {:.3} s",
                        t["stage"].as_str().unwrap_or(""),
                        t["seconds"].as_f64().unwrap_or(0.0)
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let _ = writeln!(out, "time: {}", times.join(", "));
    out
}

/// The band against its index with the three best gaps shaded (the paper's Figure 1).
fn plot(band: &Band, report: &serde_json::Value, title: &str) -> String {
    let gaps: Vec<usize> = report["candidates"]
        .as_array()
        .map(|a| {
            a.iter()
                .take(3)
                .filter_map(|c| c["k"].as_u64())
                .map(|k| k as usize)
                .collect()
        })
        .unwrap_or_default();
    plot_svg(&[band_panel(
        title,
        band.eigenvalues(),
        band.solved_vertices,
        &gaps,
    )])
}
