//! The `imseg` Python package's compiled module, `imseg._imseg`: numpy arrays in and out of
//! the library crates.
//!
//! Every function converts its arrays once ([`arrays`]), parses its keywords into the
//! library's option types ([`choices`]; `imseg_segment::options` checks them), computes with
//! the GIL released on a rayon pool that survives `fork` ([`threads`]), and maps errors in
//! one place ([`errors`]). The functions are the
//! library calls `imseg`'s commands make, in the same order; what they compute, and how it
//! is reported, lives in the libraries (`imseg_segment::report`, `imseg_segment::to_input`,
//! `imseg_eval::evaluation`), so the Python results equal the command line's.
#![warn(missing_docs)]

mod arrays;
mod choices;
mod clean;
mod errors;
mod evaluate;
mod io;
mod json;
mod operators;
mod results;
mod segment;
mod spectrum;
mod threads;

use pyo3::prelude::*;

/// Segment triangle meshes into parts with Laplace-Beltrami eigenfunctions: the compiled
/// core of the imseg package.
#[pymodule]
fn _imseg(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add(
        "ConvergenceError",
        m.py().get_type::<errors::ConvergenceError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(io::read, m)?)?;
    m.add_function(wrap_pyfunction!(io::write, m)?)?;
    m.add_function(wrap_pyfunction!(segment::segment, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(operators::laplacian, m)?)?;
    m.add_function(wrap_pyfunction!(operators::decimate, m)?)?;
    m.add_function(wrap_pyfunction!(clean::clean, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(choices::defaults, m)?)?;
    Ok(())
}
