//! The crate's integration tests, one module per concern, linked as one test binary.

mod common;
// The fuzz targets' entry functions, replayed over the corpus by `fuzz_corpus`.
mod fuzz_corpus;
#[path = "../../../fuzz/src/lib.rs"]
mod fuzz_entries;
mod kmeans;
mod pipeline;
mod prolongation;
mod spectra;
