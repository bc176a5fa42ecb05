//! Scoring segmentations, one model or a benchmark's worth: the Princeton Segmentation
//! Benchmark metrics exactly as the benchmark defines them, optimal label matching, and the
//! batch engine behind `imseg batch` and `imseg batch-report`.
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

pub use batch::{Batch, BatchOptions, BatchOutcome, Plan, Progress, Quiet, run_batch};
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
