//! Tests-only package: the cross-crate tests in `tests/`, and the table of hostile input
//! files that the library crates' and the binary's tests share ([`hostile`]).
//!
//! The library crates take this package as a dev-dependency although it depends on
//! `imseg-halfedge` itself (a dev-dependency cycle, which Cargo allows: their integration tests
//! link the one `imseg-halfedge` library that this package links too).
#![warn(missing_docs)]

pub mod hostile;
