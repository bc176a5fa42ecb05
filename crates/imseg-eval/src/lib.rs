//! Scoring segmentations, one model or a benchmark's worth: the Princeton Segmentation
//! Benchmark metrics exactly as the benchmark defines them, optimal label matching, and the
//! batch engine behind `imseg batch` and `imseg batch-report`.
//!
//! # Scoring
//!
//! - [`metrics`]: 1 − Rand Index, Hamming distance (Rm, Rf), GCE, LCE and Cut Discrepancy of a
//!   per-face labeling against a ground truth (Chen, Golovinskiy, Funkhouser 2009, and their
//!   `segEval`), on the mesh file's own faces (plain slices: a benchmark file need not be
//!   manifold). The module documents our reading of every definition and weighting.
//! - [`matching`]: the optimal one-to-one matching of two labelings (Hungarian algorithm) and
//!   their agreement after it.
//! - [`evaluation()`]: a prediction against several truths, after the benchmark's
//!   preprocessing (each predicted segment split into its face-connected pieces): what
//!   `imseg eval --json` prints and the Python `evaluate` returns.
//! - [`truths::read_labels`]: a `.seg` file checked against the mesh it labels.
//!
//! # Batches
//!
//! A batch segments every model of a folder with one [`BatchOptions`], scores it against its
//! ground truths and writes `OUT/<name>.seg`, `OUT/<name>.json` ([`ModelReport`]) and a line
//! of `OUT/summary.jsonl` ([`SummaryLine`]) per model. It is resumable (a model whose `.json`
//! exists is skipped; other settings are refused) and shardable ([`Shard`]: any number of
//! processes, on one machine or a cluster, into one folder or several), and [`merge()`] turns
//! the summaries into per-category and overall means ([`BatchReport`], [`table`]).
//!
//! ```no_run
//! use std::path::Path;
//! use imseg_eval::{BatchOptions, KRule, Quiet, Shard, merge, run_batch, table};
//!
//! let mut options = BatchOptions::default();
//! options.k = KRule::FromGt; // the benchmark's ByModel count of the ground truths
//! options.settings = "-k from-gt".into(); // whatever decides the results
//! let out = Path::new("out");
//! let done = run_batch(Path::new("psb"), out, Shard::ALL, &options, &Quiet)?;
//! println!("{} segmented, {} failed", done.segmented, done.failures.len());
//! print!("{}", table::report_table(&merge(&[out.to_path_buf()])?));
//! # Ok::<(), imseg_eval::EvalError>(())
//! ```
//!
//! The stages of [`run_batch`] are calls of their own ([`discover()`], [`Shard::select`],
//! [`Batch::open`], [`Batch::plan`], [`Plan::run`]), so that a front end can check its own
//! options between them; it reports progress through [`Progress`] and may add outputs to every
//! model with [`ExtraOutputs`]. The crate never prints.
//!
//! # Dependencies
//!
//! imseg-halfedge (readers, cleaning, the topology and areas the metrics use, atomic writes)
//! and imseg-segment (the pipeline a batch runs, and `labels::split_edge_connected` for the
//! component split). Nothing below depends on this crate: scoring is not part of segmenting.
#![warn(missing_docs)]

mod batch;
mod category;
mod discover;
mod k_rule;
mod lock;
mod merge;
mod model;
mod natural;
mod outputs;
mod report;
mod resume;
mod shard;
mod summary;

pub mod error;
pub mod evaluation;
pub mod matching;
pub mod metrics;
pub mod table;
pub mod truths;

pub use batch::{
    Batch, BatchOptions, BatchOutcome, Plan, Progress, Quiet, default_jobs, run_batch,
};
pub use category::{CATEGORIES, OTHER, category_of};
pub use discover::{Model, discover, model_name};
pub use error::EvalError;
pub use evaluation::{Evaluation, TruthScore, count_segments, evaluation};
pub use k_rule::{KRule, by_model_count};
pub use merge::{BatchReport, CategoryReport, ModelRow, merge};
pub use natural::{NaturalKey, natural_key};
pub use outputs::ExtraOutputs;
pub use report::{CandidateSummary, ModelReport, PartsSummary, StageSeconds, TruthReport};
pub use shard::Shard;
pub use summary::{SUMMARY, SummaryFile, SummaryLine, read_summary};
