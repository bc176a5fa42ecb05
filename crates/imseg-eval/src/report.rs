//! The per-model report of a batch, `OUT/<name>.json`: the segmentation's diagnostics, the
//! metrics against every truth, the settings the model was made with and its summary line.
//!
//! Written through `serde_json::to_value`, so its objects come out with their keys sorted
//! (serde_json without `preserve_order`), as they always have: the field order below does not
//! matter, the field names are the file format.

use imseg_segment::parts::SnapReport;
use serde::Serialize;

use crate::evaluation::TruthScore;
use crate::metrics::Metrics;
use crate::summary::SummaryLine;

/// `OUT/<name>.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ModelReport<'a> {
    /// The model's name.
    pub model: &'a str,
    /// Its category.
    pub category: &'a str,
    /// The mesh file.
    pub file: String,
    /// Vertices as read.
    pub input_vertices: usize,
    /// Faces as read.
    pub input_faces: usize,
    /// Vertices of the clean mesh.
    pub vertices: usize,
    /// Faces of the clean mesh.
    pub faces: usize,
    /// The batch's k rule as typed (`auto`, `from-gt`, a number).
    pub k_rule: String,
    /// The settings the model was made with ([`crate::BatchOptions::settings`]).
    pub settings: &'a str,
    /// The k of the segmentation.
    pub k: usize,
    /// The k chosen before the levels (the candidate ranking's or the merges').
    pub chosen_k: usize,
    /// What the parts stages did (`null` with k-means).
    pub parts: Option<PartsSummary<'a>>,
    /// Segments of the result.
    pub segments: usize,
    /// Faces per segment (clean mesh).
    pub segment_sizes: &'a [usize],
    /// Faces moved by island merging or by the snapping to creases.
    pub faces_moved: usize,
    /// Vertices of the proxy, when the band was solved on one.
    pub proxy_vertices: Option<usize>,
    /// The band's eigenvalues, ascending.
    pub band: &'a [f64],
    /// The gap candidates, best first.
    pub candidates: Vec<CandidateSummary>,
    /// Full-resolution eigenvalues of the embedding.
    pub eigenvalues: &'a [f64],
    /// Their residuals (`null` where not refined).
    pub residuals: &'a [f64],
    /// Wall time per stage.
    pub timings: Vec<StageSeconds<'a>>,
    /// Wall time of the segmentation.
    pub segment_seconds: f64,
    /// The metrics against each ground truth, with its file and segment count.
    pub truths: Vec<TruthReport>,
    /// Their mean (`null` without truth).
    pub metrics: Option<Metrics>,
    /// The model's summary line.
    pub summary: &'a SummaryLine,
}

/// The parts stages in a [`ModelReport`].
#[derive(Debug, Clone, Serialize)]
pub struct PartsSummary<'a> {
    /// Pieces after the connected split.
    pub pieces: usize,
    /// Whether k was read off the merges.
    pub k_from_merges: bool,
    /// What the snapping did.
    pub snap: &'a SnapReport,
    /// Merges in the hierarchy.
    pub merges: usize,
}

/// A gap candidate in a [`ModelReport`].
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CandidateSummary {
    /// Number of segments.
    pub k: usize,
    /// The rule's score.
    pub score: f64,
    /// The absolute gap.
    pub gap: f64,
}

/// One stage's wall time in a [`ModelReport`].
#[derive(Debug, Clone, Copy, Serialize)]
pub struct StageSeconds<'a> {
    /// Stage name.
    pub stage: &'a str,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// The metrics against one ground truth in a [`ModelReport`].
#[derive(Debug, Clone, Serialize)]
pub struct TruthReport {
    /// The ground-truth file.
    pub file: String,
    /// The metrics against it and its segment count.
    #[serde(flatten)]
    pub score: TruthScore,
}
