//! The crate's integration tests, one module per concern, linked as one test binary.

mod gaps;
mod hostile;
mod kmeans;
mod labels;
