//! The crate's integration tests, one module per concern, linked as one test binary.

mod batch;
mod common;
mod folders;
mod merge;
mod metrics;
