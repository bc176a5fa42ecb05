//! The metrics as text tables: the column titles and cells `imseg eval` and `imseg
//! batch-report` share, and the whole `batch-report` table.

use std::fmt::Write as _;

use crate::merge::{BatchReport, CategoryReport};
use crate::metrics::Metrics;

/// Column titles of the metric tables, in the order of [`metric_values`].
pub const METRIC_TITLES: [&str; 7] = ["1-RI", "Hamming", "Rm", "Rf", "GCE", "LCE", "CD"];

/// The seven metric values in table order; Cut Discrepancy NaN when undefined.
#[must_use]
pub fn metric_values(m: &Metrics) -> [f64; 7] {
    [
        m.rand_index_error,
        m.hamming,
        m.hamming_rm,
        m.hamming_rf,
        m.gce,
        m.lce,
        m.cut_discrepancy.unwrap_or(f64::NAN),
    ]
}

/// One metric value in a table cell: four decimals, `-` when undefined (not finite).
#[must_use]
pub fn cell(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        "-".to_string()
    }
}

/// The `batch-report` table: a row per category and one for all models (models, evaluated,
/// failed, the seven means, mean k, seconds per model), then a line per failed model and per
/// incomplete record.
#[must_use]
pub fn report_table(report: &BatchReport) -> String {
    let mut rows: Vec<&CategoryReport> = report.categories.iter().collect();
    rows.push(&report.overall);
    let width = rows
        .iter()
        .map(|r| r.category.len())
        .max()
        .unwrap_or(0)
        .max(8);
    let mut out = String::new();
    let _ = write!(
        out,
        "{:<width$} {:>6} {:>5} {:>6}",
        "category", "models", "eval", "failed"
    );
    for t in METRIC_TITLES {
        let _ = write!(out, " {t:>8}");
    }
    let _ = writeln!(out, " {:>6} {:>9}", "mean k", "s/model");
    for g in &rows {
        let name = &g.category;
        if name == "overall" {
            let _ = writeln!(out, "{}", "-".repeat(width + 21 + 9 * 7 + 17));
        }
        let _ = write!(
            out,
            "{name:<width$} {:>6} {:>5} {:>6}",
            g.models, g.evaluated, g.failed
        );
        let means = g.mean.as_ref().map_or([f64::NAN; 7], metric_values);
        for x in means {
            let _ = write!(out, " {:>8}", cell(x));
        }
        let mean_k = g
            .mean_k
            .map_or_else(|| "-".to_string(), |k| format!("{k:.1}"));
        let _ = writeln!(
            out,
            " {mean_k:>6} {:>9.2}",
            g.seconds / g.models.max(1) as f64
        );
    }
    for m in report.models.iter().filter(|m| m.error.is_some()) {
        let _ = writeln!(
            out,
            "failed: {}: {}",
            m.model,
            m.error.as_deref().unwrap_or_default()
        );
    }
    for place in &report.incomplete_records {
        let _ = writeln!(
            out,
            "incomplete record: {place} (cut short, as by a killed run; skipped)"
        );
    }
    out
}
