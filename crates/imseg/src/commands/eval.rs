//! `imseg eval`: the Princeton Segmentation Benchmark metrics of a predicted `.seg` against one
//! or more ground truths.
//!
//! The labels refer to the faces of the mesh file *as read* (PSB `.seg` files have one line per
//! face of the `.off`), so the metrics are computed on the uncleaned input soup: its face areas
//! weight the Hamming distance, its edges carry the cut distances. The definitions and the
//! benchmark's weighting are documented in `imseg_eval::metrics`; the scores against each
//! truth and their mean (Cut Discrepancy averaged over the truths where it is defined) are
//! `imseg_eval::evaluation`'s.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use imseg_eval::evaluation;
use imseg_eval::evaluation::TruthScore;
use imseg_eval::metrics::Metrics;
use imseg_eval::table::{METRIC_TITLES, cell, metric_values};
use imseg_halfedge::TriangleSoup;
use serde::Serialize;

use crate::cli::EvalArgs;
use crate::commands::{print_json, print_text};
use crate::failure::{Classify, CmdResult, Failure};

/// `imseg eval --json`: the library's evaluation with the files it scored.
#[derive(Serialize)]
struct EvalReport<'a> {
    mesh: String,
    pred: String,
    faces: usize,
    pred_segments: usize,
    component_split: bool,
    truths: Vec<TruthRow<'a>>,
    mean: &'a Metrics,
}

/// One truth's scores with its file.
#[derive(Serialize)]
struct TruthRow<'a> {
    file: String,
    #[serde(flatten)]
    score: &'a TruthScore,
}

/// Runs `imseg eval`.
pub fn run(args: &EvalArgs) -> CmdResult {
    // Reader errors already start with the path.
    let file =
        imseg_halfedge::io::read_path_as(&args.mesh, None).map_err(|e| Failure::Input(e.into()))?;
    let mesh = &file.soup;
    let pred = read_labels(&args.pred, &args.mesh, mesh.n_faces(), file.faces)?;
    let truths: Vec<Vec<u32>> = args
        .truths
        .iter()
        .map(|t| read_labels(t, &args.mesh, mesh.n_faces(), file.faces))
        .collect::<CmdResult<_>>()?;
    let scored = evaluation(
        &mesh.positions,
        &mesh.triangles,
        &pred,
        &truths,
        !args.no_component_split,
    )
    .input_err(format!("{}: cannot evaluate", args.mesh.display()))?;
    if args.json {
        let report = EvalReport {
            mesh: args.mesh.display().to_string(),
            pred: args.pred.display().to_string(),
            faces: scored.faces,
            pred_segments: scored.pred_segments,
            component_split: scored.component_split,
            truths: args
                .truths
                .iter()
                .zip(&scored.truths)
                .map(|(path, score)| TruthRow {
                    file: path.display().to_string(),
                    score,
                })
                .collect(),
            mean: &scored.mean,
        };
        // Through a `Value`, whose keys are sorted: the output stays as it was.
        let report = serde_json::to_value(report).runtime_err("cannot encode the report")?;
        print_json(&report)?;
    } else {
        let rows: Vec<Row> = args
            .truths
            .iter()
            .zip(&scored.truths)
            .map(|(path, t)| Row {
                path: path.clone(),
                segments: t.segments,
                metrics: t.metrics,
            })
            .collect();
        print_text(&human(
            args,
            mesh,
            scored.pred_segments,
            &rows,
            &scored.mean,
        ))?;
    }
    Ok(())
}

/// One ground truth and the metrics of the prediction against it.
struct Row {
    path: PathBuf,
    segments: usize,
    metrics: Metrics,
}

/// Reads a `.seg` file and checks it has one label per face of the mesh (an input error naming
/// both files otherwise; `imseg_eval::truths::read_labels`).
pub fn read_labels(
    path: &Path,
    mesh_path: &Path,
    triangles: usize,
    file_faces: usize,
) -> CmdResult<Vec<u32>> {
    imseg_eval::truths::read_labels(path, mesh_path, triangles, file_faces)
        .map_err(|e| Failure::Input(e.into()))
}

fn human(
    args: &EvalArgs,
    mesh: &TriangleSoup,
    pred_segments: usize,
    rows: &[Row],
    mean: &Metrics,
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} faces; prediction {} with {pred_segments} segments",
        args.mesh.display(),
        mesh.n_faces(),
        args.pred.display()
    );
    let names: Vec<String> = rows
        .iter()
        .map(|r| {
            r.path.file_name().map_or_else(
                || r.path.display().to_string(),
                |n| n.to_string_lossy().into(),
            )
        })
        .collect();
    let width = names.iter().map(|n| n.len()).max().unwrap_or(0).max(5);
    let _ = write!(out, "{:<width$} {:>5}", "truth", "segs");
    for t in METRIC_TITLES {
        let _ = write!(out, " {t:>8}");
    }
    out.push('\n');
    for (name, r) in names.iter().zip(rows) {
        let _ = write!(out, "{name:<width$} {:>5}", r.segments);
        for x in metric_values(&r.metrics) {
            let _ = write!(out, " {:>8}", cell(x));
        }
        out.push('\n');
    }
    let _ = write!(out, "{:<width$} {:>5}", "mean", "");
    for x in metric_values(mean) {
        let _ = write!(out, " {:>8}", cell(x));
    }
    out.push('\n');
    out
}
