//! Scoring segmentations: the Princeton Segmentation Benchmark metrics exactly as the
//! benchmark defines them, and optimal label matching.
#![warn(missing_docs)]

pub mod error;
pub mod evaluation;
pub mod matching;
pub mod metrics;
pub mod truths;

pub use error::EvalError;
pub use evaluation::{Evaluation, TruthScore, count_segments, evaluation};
