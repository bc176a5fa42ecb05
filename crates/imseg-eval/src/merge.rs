//! Merging the summaries of batch folders (`imseg batch-report`): the shards of one batch, or
//! reruns of it, into per-category and overall means.
//!
//! The last line of a model wins, across folders in the order given (so a rerun's folder,
//! given last, overrides); models are sorted in natural order and the categories in the
//! benchmark's order, so the report does not depend on how the models were split into shards
//! or in which order they finished.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Serialize;

use crate::EvalError;
use crate::category::category_rank;
use crate::metrics::Metrics;
use crate::natural::natural_key;
use crate::summary::{SummaryLine, read_summary};

/// The merged report of batch folders: `imseg batch-report --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct BatchReport {
    /// The folders (or `.jsonl` files) merged, as given.
    pub dirs: Vec<String>,
    /// Per category, in the benchmark's order, then others by name, `other` last.
    pub categories: Vec<CategoryReport>,
    /// Over all models (its `category` is `overall`).
    pub overall: CategoryReport,
    /// Per model, in natural order of the names.
    pub models: Vec<ModelRow>,
    /// `FILE: line N` of every record cut short (skipped).
    pub incomplete_records: Vec<String>,
}

/// Means over a group of models in a [`BatchReport`].
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct CategoryReport {
    /// The category, or `overall`.
    pub category: String,
    /// Models in the group.
    pub models: usize,
    /// Models with metrics (segmented, with ground truth).
    pub evaluated: usize,
    /// Models that failed.
    pub failed: usize,
    /// The means of the metrics over the evaluated models (`null` when none is); Cut
    /// Discrepancy over the models where it is defined.
    pub mean: Option<Metrics>,
    /// The mean k over the segmented models (`null` when none is).
    pub mean_k: Option<f64>,
    /// Wall time over the models, seconds.
    pub seconds: f64,
    /// Its mean per model (`null` for no model).
    pub mean_seconds: Option<f64>,
}

/// One model in a [`BatchReport`].
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ModelRow {
    /// The model's name.
    pub model: String,
    /// Its category.
    pub category: String,
    /// The k used.
    pub k: Option<usize>,
    /// Segments of the result.
    pub segments: Option<usize>,
    /// 1 − Rand Index averaged over the truths.
    pub rand_index_error: Option<f64>,
    /// Why it failed.
    pub error: Option<String>,
}

/// Sums over a group of summary lines.
#[derive(Debug, Default)]
struct Group {
    models: usize,
    evaluated: usize,
    failed: usize,
    /// Sums of the six region metrics over the evaluated models.
    sums: [f64; 6],
    /// Sum and count of the Cut Discrepancy where defined.
    cd: (f64, usize),
    /// Sum and count of k over the segmented models.
    k: (f64, usize),
    seconds: f64,
}

impl Group {
    fn add(&mut self, l: &SummaryLine) {
        self.models += 1;
        self.seconds += l.seconds;
        if l.error.is_some() {
            self.failed += 1;
        }
        if let Some(k) = l.k {
            self.k.0 += k as f64;
            self.k.1 += 1;
        }
        if let Some(m) = &l.metrics {
            self.evaluated += 1;
            // The six always-defined metrics; Cut Discrepancy is averaged where defined.
            for (s, x) in self.sums.iter_mut().zip(crate::table::metric_values(m)) {
                *s += x;
            }
            if let Some(cd) = m.cut_discrepancy {
                self.cd.0 += cd;
                self.cd.1 += 1;
            }
        }
    }

    fn report(&self, name: &str) -> CategoryReport {
        let finite = |x: f64| x.is_finite().then_some(x);
        let n = self.evaluated as f64;
        let mean = (self.evaluated > 0).then(|| Metrics {
            rand_index_error: self.sums[0] / n,
            hamming: self.sums[1] / n,
            hamming_rm: self.sums[2] / n,
            hamming_rf: self.sums[3] / n,
            gce: self.sums[4] / n,
            lce: self.sums[5] / n,
            cut_discrepancy: (self.cd.1 > 0).then(|| self.cd.0 / self.cd.1 as f64),
        });
        CategoryReport {
            category: name.to_string(),
            models: self.models,
            evaluated: self.evaluated,
            failed: self.failed,
            mean,
            mean_k: finite(self.k.0 / self.k.1 as f64),
            seconds: self.seconds,
            mean_seconds: finite(self.seconds / self.models as f64),
        }
    }
}

/// Merges the summaries of `dirs` (batch folders, or `.jsonl` files named directly).
///
/// # Errors
/// The errors of [`crate::read_summary`] for each.
pub fn merge(dirs: &[PathBuf]) -> Result<BatchReport, EvalError> {
    // Last line wins per model, across folders in the order given.
    let mut merged: BTreeMap<String, SummaryLine> = BTreeMap::new();
    let mut incomplete = Vec::new();
    for dir in dirs {
        let read = read_summary(dir)?;
        for line in read.lines {
            merged.insert(line.model.clone(), line);
        }
        incomplete.extend(read.incomplete);
    }
    let mut lines: Vec<SummaryLine> = merged.into_values().collect();
    lines.sort_by_cached_key(|l| natural_key(&l.model));
    let mut groups: BTreeMap<(usize, String), (String, Group)> = BTreeMap::new();
    let mut overall = Group::default();
    for l in &lines {
        groups
            .entry(category_rank(&l.category))
            .or_insert_with(|| (l.category.clone(), Group::default()))
            .1
            .add(l);
        overall.add(l);
    }
    Ok(BatchReport {
        dirs: dirs.iter().map(|d| d.display().to_string()).collect(),
        categories: groups.values().map(|(name, g)| g.report(name)).collect(),
        overall: overall.report("overall"),
        models: lines
            .into_iter()
            .map(|l| ModelRow {
                rand_index_error: l.metrics.as_ref().map(|m| m.rand_index_error),
                model: l.model,
                category: l.category,
                k: l.k,
                segments: l.segments,
                error: l.error,
            })
            .collect(),
        incomplete_records: incomplete,
    })
}
