//! `evaluate`: the Princeton Segmentation Benchmark metrics of `imseg eval`.

use imseg_eval::evaluation;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::{Failure, Outcome};
use crate::{arrays, json, threads};

/// The Princeton Segmentation Benchmark metrics of predicted face labels against one or
/// more ground truths, as `imseg eval` computes them: 1 - Rand Index, Hamming distance (with
/// its missing and false-alarm rates Rm, Rf), GCE, LCE and Cut Discrepancy.
///
/// vertices and faces are the mesh as the labels number its faces (no cleaning: a PSB .seg
/// file has one label per face of the .off); pred is one integer label per face and truths
/// a list of such label arrays (or a 2-D array, one truth per row). With component_split
/// (the benchmark's preprocessing), each predicted segment is first split into its
/// face-connected pieces.
///
/// Returns the dict `imseg eval --json` prints, without file names: faces, pred_segments,
/// component_split, truths (per truth: the seven metrics and its segment count) and mean
/// (Cut Discrepancy None where undefined). Raises ValueError for bad arrays or labels.
#[pyfunction]
#[pyo3(
    signature = (vertices, faces, pred, truths, *, component_split = true),
    text_signature = "(vertices, faces, pred, truths, *, component_split=True)"
)]
pub fn evaluate<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    pred: &Bound<'py, PyAny>,
    truths: &Bound<'py, PyAny>,
    component_split: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let soup = arrays::soup(vertices, faces)?;
    let n = soup.n_faces();
    let pred = arrays::labels(pred, "pred", n)?;
    let truths: Vec<Vec<u32>> = truths
        .try_iter()
        .map_err(|_| PyValueError::new_err("truths must be a list of label arrays"))?
        .enumerate()
        .map(|(i, t)| arrays::labels(&t?, &format!("truths[{i}]"), n))
        .collect::<PyResult<_>>()?;
    if truths.is_empty() {
        return Err(Failure::input("truths is empty: at least one ground truth is needed").into());
    }
    let scored = threads::compute(py, || -> Outcome<serde_json::Value> {
        let e = evaluation(
            &soup.positions,
            &soup.triangles,
            &pred,
            &truths,
            component_split,
        )?;
        Ok(serde_json::to_value(e)?)
    })?;
    json::to_python(py, &scored)
}
