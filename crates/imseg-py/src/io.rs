//! `read` and `write`: the command line's readers and writers on paths.

use std::path::PathBuf;

use imseg_halfedge::TriangleSoup;
use imseg_halfedge::io::{
    Format, PlyOptions, WriteError, write_atomically, write_obj_groups, write_ply,
};
use imseg_render::label_colors;
use pyo3::prelude::*;

use crate::errors::{Failure, Outcome};
use crate::{arrays, threads};

/// Reads a triangle mesh: OBJ, OFF, PLY (ASCII or binary) or STL, optionally gzip-compressed
/// (`.gz`), the format told by the file name as `imseg` does.
///
/// Returns `(vertices, faces)`: an `(n, 3)` float64 array of positions and an `(m, 3)` int64
/// array of vertex indices, polygons fan-triangulated, everything in file order and nothing
/// cleaned (STL files repeat every corner: pass `weld=True` to `segment`, as the command
/// line does for STL). Raises `FileNotFoundError` or `OSError` when the file cannot be read,
/// `ValueError` naming the file and line (or byte offset) when it is not a valid mesh.
#[pyfunction]
#[pyo3(signature = (path))]
pub fn read<'py>(
    py: Python<'py>,
    path: PathBuf,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let soup = threads::compute(py, || -> Outcome<TriangleSoup> {
        Ok(imseg_halfedge::io::read_path_as(&path, None)?.soup)
    })?;
    let faces = arrays::triangles_array(py, &soup.triangles);
    Ok((arrays::positions_array(py, soup.positions), faces))
}

/// Writes a triangle mesh in the format its file name says (`.obj`, `.off`, `.ply`, `.stl`,
/// optionally followed by `.gz`), atomically: the file appears complete or not at all.
///
/// With `face_labels` (one integer per face), a `.ply` file gets per-face colours and an
/// integer `label` property (as `imseg segment --ply` writes) and an `.obj` file one group
/// `segment_<label>` per label (as `--obj-groups`); OFF and STL hold no labels. Raises
/// `ValueError` for bad arrays or an unknown extension, `OSError` when the file cannot be
/// written.
#[pyfunction]
#[pyo3(signature = (path, vertices, faces, face_labels = None))]
pub fn write(
    py: Python<'_>,
    path: PathBuf,
    vertices: &Bound<'_, PyAny>,
    faces: &Bound<'_, PyAny>,
    face_labels: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    let soup = arrays::soup(vertices, faces)?;
    if let Some(v) = soup
        .positions
        .iter()
        .position(|p| p.iter().any(|c| !c.is_finite()))
    {
        return Err(Failure::input(format!("vertex v{v} has a non-finite coordinate")).into());
    }
    let labels = face_labels
        .map(|l| arrays::labels(l, "face_labels", soup.n_faces()))
        .transpose()?;
    threads::compute(py, || write_file(&path, &soup, labels.as_deref()))?;
    Ok(())
}

fn write_file(path: &std::path::Path, soup: &TriangleSoup, labels: Option<&[u32]>) -> Outcome<()> {
    let Some(labels) = labels else {
        return Ok(imseg_halfedge::io::write_path(path, soup)?);
    };
    let format = Format::from_path(path).ok_or_else(|| WriteError::UnsupportedFormat {
        name: path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
    })?;
    let gz = path
        .file_name()
        .is_some_and(|n| n.to_string_lossy().to_ascii_lowercase().ends_with(".gz"));
    let body = |w: &mut dyn std::io::Write| -> std::io::Result<()> {
        match format {
            Format::Ply => {
                let colours = label_colors(labels);
                let options = PlyOptions::default()
                    .with_face_colors(&colours)
                    .with_face_labels(labels);
                write_ply(w, soup, &options)
            }
            _ => write_obj_groups(w, soup, labels),
        }
    };
    if !matches!(format, Format::Ply | Format::Obj) {
        return Err(Failure::input(format!(
            "{}: face labels can be written to .ply and .obj files only",
            path.display()
        )));
    }
    Ok(write_atomically(path, |w| {
        if gz {
            let mut encoder = flate2::write::GzEncoder::new(w, flate2::Compression::default());
            body(&mut encoder)?;
            encoder.finish()?.flush()
        } else {
            body(w)
        }
    })?)
}
