//! `clean`: the repairs every other call makes first, on their own.

use imseg_halfedge::{Cleaned, TriangleSoup, clean as clean_soup};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::Outcome;
use crate::{arrays, choices, threads};

/// Cleans a triangle mesh as segment, spectrum and decimate do before they start: faces
/// that repeat a vertex or have (near) zero area and duplicate faces are dropped, edges of
/// more than two faces and vertices whose faces form several fans are split (or, with
/// reject_non_manifold=True, refused with a ValueError naming the edge or vertex), every
/// component is oriented consistently (closed ones outwards), unreferenced vertices are
/// dropped; weld=True first joins vertices with exactly equal coordinates.
///
/// Returns (vertices, faces, report): the clean (n2, 3) float64 positions and (m2, 3)
/// int64 faces, and a dict counting every repair (n_input_vertices, n_input_faces,
/// welded_vertices, degenerate_faces, repeated_index_faces, zero_area_faces,
/// duplicate_faces, unreferenced_vertices, non_manifold_edges_split,
/// non_manifold_vertices_split, vertices_added, faces_flipped, components_reversed) with
/// the index maps as int64 arrays: vertex_origin (the input vertex of each clean vertex),
/// input_vertex (the clean vertex of each input vertex, -1 when dropped) and face_origin
/// (the input face of each clean face).
///
/// Raises ValueError for bad arrays, a non-orientable component (a Moebius strip) or a mesh
/// with no face left.
#[pyfunction]
#[pyo3(
    signature = (vertices, faces, *, weld = false, reject_non_manifold = false),
    text_signature = "(vertices, faces, *, weld=False, reject_non_manifold=False)"
)]
pub fn clean<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    weld: bool,
    reject_non_manifold: bool,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let soup = arrays::soup(vertices, faces)?;
    let config = choices::clean_config(weld, reject_non_manifold);
    let Cleaned { mesh, report: r } = threads::compute(py, || -> Outcome<Cleaned> {
        Ok(clean_soup(&soup, &config)?)
    })?;
    let TriangleSoup {
        positions,
        triangles,
    } = mesh.into_soup();
    let d = PyDict::new(py);
    for (name, value) in [
        ("n_input_vertices", r.n_input_vertices),
        ("n_input_faces", r.n_input_faces),
        ("welded_vertices", r.welded_vertices),
        ("degenerate_faces", r.degenerate_faces),
        ("repeated_index_faces", r.repeated_index_faces),
        ("zero_area_faces", r.zero_area_faces),
        ("duplicate_faces", r.duplicate_faces),
        ("unreferenced_vertices", r.unreferenced_vertices),
        ("non_manifold_edges_split", r.non_manifold_edges_split),
        ("non_manifold_vertices_split", r.non_manifold_vertices_split),
        ("vertices_added", r.vertices_added),
        ("faces_flipped", r.faces_flipped),
        ("components_reversed", r.components_reversed),
    ] {
        d.set_item(name, value)?;
    }
    d.set_item(
        "vertex_origin",
        arrays::index_array(py, r.vertex_origin.iter().map(|&v| Some(v))),
    )?;
    d.set_item(
        "input_vertex",
        arrays::index_array(py, r.input_vertex.iter().copied()),
    )?;
    d.set_item(
        "face_origin",
        arrays::index_array(py, r.face_origin.iter().map(|&f| Some(f))),
    )?;
    let faces = arrays::triangles_array(py, &triangles);
    Ok((arrays::positions_array(py, positions), faces, d))
}
