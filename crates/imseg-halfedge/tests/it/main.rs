//! The crate's integration tests, one module per concern, linked as one test binary.

mod data;
mod halfedge;
mod io;
mod io_hostile;
mod parts;
