//! The result types are plain Python dataclasses (`imseg/_types.py`), so that they print,
//! compare and pickle (a `ProcessPoolExecutor` sends them between processes) like any
//! Python value; this builds them.

use pyo3::prelude::*;
use pyo3::types::PyDict;

/// An instance of `imseg._types.<class>` with the given fields.
pub fn make<'py>(
    py: Python<'py>,
    class: &str,
    fields: Vec<(&str, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, PyAny>> {
    let kwargs = PyDict::new(py);
    for (name, value) in fields {
        kwargs.set_item(name, value)?;
    }
    py.import("imseg._types")?
        .getattr(class)?
        .call((), Some(&kwargs))
}
