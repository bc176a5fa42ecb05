//! A prediction scored against several ground truths: the [`metrics`](crate::metrics) against
//! each and their mean, after the benchmark's preprocessing. What `imseg eval --json` prints
//! (less the file names), what the Python bindings' `evaluate` returns, and the scores of every
//! model of a batch.

use imseg_segment::labels::split_edge_connected;
use serde::Serialize;

use crate::EvalError;
use crate::metrics::{Metrics, MetricsConfig, evaluate_each_with, mean_of};

/// The metrics against one ground truth in [`Evaluation`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TruthScore {
    /// The metrics of the prediction against this truth.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// Segments of the truth.
    pub segments: usize,
}

/// The Princeton benchmark metrics of a prediction against several truths: `imseg eval
/// --json` (less the file names).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// Faces of the mesh.
    pub faces: usize,
    /// Segments of the prediction as scored (after the component split, when done).
    pub pred_segments: usize,
    /// Whether each predicted segment was split into its face-connected pieces first.
    pub component_split: bool,
    /// The metrics against each truth, in the order given.
    pub truths: Vec<TruthScore>,
    /// Their mean (Cut Discrepancy over the truths where it is defined).
    pub mean: Metrics,
}

/// Scores `pred` against every one of `truths` on the mesh as read (`positions`,
/// `triangles`: labels are per face of the file, so no cleaning), splitting each predicted
/// segment into its face-connected pieces first when `component_split` (the benchmark's
/// preprocessing).
///
/// # Example
/// ```
/// use imseg_eval::evaluation;
/// // Two triangles of a unit square; the prediction is the truth under other numbers.
/// let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
/// let t = [[0, 1, 2], [0, 2, 3]];
/// let e = evaluation(&p, &t, &[7, 3], &[vec![0, 1], vec![0, 0]], true).unwrap();
/// assert_eq!((e.pred_segments, e.truths[1].segments), (2, 1));
/// assert_eq!(e.truths[0].metrics.rand_index_error, 0.0);
/// ```
///
/// # Errors
/// [`EvalError`] when a label list does not have one label per face, `truths` is empty, or
/// the mesh has a bad index or coordinate.
pub fn evaluation(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    pred: &[u32],
    truths: &[Vec<u32>],
    component_split: bool,
) -> Result<Evaluation, EvalError> {
    let split;
    let pred = if component_split {
        split = split_edge_connected(triangles, pred)?.0;
        &split[..]
    } else {
        pred
    };
    // One preparation of the mesh and the prediction's cut for every truth and the mean.
    let each = evaluate_each_with(
        positions,
        triangles,
        pred,
        truths,
        &MetricsConfig::default(),
    )?;
    let mean = mean_of(&each);
    let scores = each
        .into_iter()
        .zip(truths)
        .map(|(metrics, t)| TruthScore {
            metrics,
            segments: count_segments(t),
        })
        .collect();
    Ok(Evaluation {
        faces: triangles.len(),
        pred_segments: count_segments(pred),
        component_split,
        truths: scores,
        mean,
    })
}

/// The number of distinct labels.
#[must_use]
pub fn count_segments(labels: &[u32]) -> usize {
    let mut sorted = labels.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    sorted.len()
}
