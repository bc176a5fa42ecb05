//! `imseg spectrum`: the band, its gaps and residuals.

use std::fmt::Write as _;

use imseg_render::{band_panel, plot_svg};
use imseg_segment::report::{MeshCounts, SpectrumReport};
use imseg_segment::{Band, BandConfig, compute_band};

use crate::cli::SpectrumArgs;
use crate::commands::options::{band_config, check_proxy};
use crate::commands::{file_name, mesh_failure, print_json, print_text};
use crate::failure::{Classify, CmdResult};
use crate::load::load;
use crate::output::Guard;
use crate::progress;

/// Runs `imseg spectrum`.
pub fn run(args: &SpectrumArgs) -> CmdResult {
    let guard = Guard::new(&[&args.mesh]);
    if let Some(p) = &args.plot {
        guard.check(p)?;
    }
    // Checked by the library before the mesh is read.
    let mut config = band_config(&args.band)?;
    config.operator = args.operator;
    let loaded = load(&args.mesh, &args.clean)?;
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
        compute_band(&loaded.mesh, &config).map_err(|e| mesh_failure(e, &loaded))?
    };
    let counts = MeshCounts::new(
        Some(args.mesh.display().to_string()),
        (loaded.input_vertices, loaded.input_faces),
        (n, loaded.mesh.n_faces()),
    );
    let report = report(&band, &counts, &config)?;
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

/// The library's report of the band as JSON: at least `vertices`, `eigenvalues` (ascending)
/// and `residuals`.
fn report(band: &Band, counts: &MeshCounts, config: &BandConfig) -> CmdResult<serde_json::Value> {
    serde_json::to_value(SpectrumReport::new(
        band,
        counts,
        config.operator,
        config.mass,
    ))
    .runtime_err("cannot encode the report")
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
