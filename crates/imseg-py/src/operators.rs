//! `laplacian` and `decimate`: the operators and the proxy, as scipy.sparse matrices.

use imseg_decimate::{DecimateConfig, Decimator, Target, decimate_triangles};
use imseg_halfedge::{CleanConfig, TriangleSoup, clean};
use imseg_laplacian::{LaplacianConfig, MassKind, Operators, operators};
use imseg_segment::to_input::input_vertex_csr;
use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sprs::CsMat;

use crate::errors::{Outcome, missing_package};
use crate::{arrays, choices, threads};

/// `scipy.sparse`, or an ImportError saying what needs it.
fn scipy_sparse<'py>(py: Python<'py>, what: &str) -> PyResult<Bound<'py, PyModule>> {
    py.import("scipy.sparse")
        .map_err(|e| missing_package("scipy", what, &e))
}

/// An index array in the type scipy picks for it (int32 while the values fit).
fn index_array<'py>(py: Python<'py>, values: &[usize], fits_i32: bool) -> Bound<'py, PyAny> {
    if fits_i32 {
        let v: Vec<i32> = values.iter().map(|&x| x as i32).collect();
        Array1::from_vec(v).into_pyarray(py).into_any()
    } else {
        let v: Vec<i64> = values.iter().map(|&x| x as i64).collect();
        Array1::from_vec(v).into_pyarray(py).into_any()
    }
}

/// `m` as a `scipy.sparse.csr_matrix` (sorted indices, as the libraries build them).
fn csr<'py>(sparse: &Bound<'py, PyModule>, m: &CsMat<f64>) -> PyResult<Bound<'py, PyAny>> {
    let py = sparse.py();
    let m = if m.is_csr() { m.clone() } else { m.to_csr() };
    let shape = (m.rows(), m.cols());
    let fits = m.nnz() <= i32::MAX as usize && shape.0.max(shape.1) <= i32::MAX as usize;
    let (indptr, indices, data) = m.into_raw_storage();
    let data = Array1::from_vec(data).into_pyarray(py).into_any();
    let indices = index_array(py, &indices, fits);
    let indptr = index_array(py, &indptr, fits);
    let kwargs = PyDict::new(py);
    kwargs.set_item("shape", shape)?;
    sparse
        .getattr("csr_matrix")?
        .call(((data, indices, indptr),), Some(&kwargs))
}

/// The cotangent stiffness matrix L and the lumped mass matrix M of the mesh as given
/// (no cleaning: rows and columns are the input's vertices), both n by n
/// scipy.sparse.csr_matrix.
///
/// L is symmetric positive semi-definite with L @ 1 = 0: L_ij = -(cot a + cot b) / 2 on an
/// edge, the negated row sum on the diagonal (minus libigl's cotmatrix). M is diagonal with
/// the mixed Voronoi (mass="voronoi", libigl's MASSMATRIX_TYPE_VORONOI) or barycentric
/// areas. The band of `spectrum` solves L x = lambda M x.
///
/// Raises ImportError when scipy is missing and ValueError for bad arrays or a vertex no
/// face uses (its mass would be zero).
#[pyfunction]
#[pyo3(signature = (vertices, faces, mass = MassKind::default()), text_signature = "(vertices, faces, mass=\"voronoi\")")]
pub fn laplacian<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = choices::mass)] mass: MassKind,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let sparse = scipy_sparse(py, "imseg.laplacian")?;
    let soup = arrays::soup(vertices, faces)?;
    let ops = threads::compute(py, || -> Outcome<Operators> {
        Ok(operators(
            &soup.positions,
            &soup.triangles,
            mass,
            &LaplacianConfig::default(),
        )?)
    })?;
    let l = csr(&sparse, &ops.stiffness)?;
    let m = csr(&sparse, &imseg_laplacian::diagonal_csr(&ops.mass))?;
    Ok((l, m))
}

/// Decimates the mesh to at most `target` vertices with the proxy decimator of `segment`
/// (Garland-Heckbert quadric edge collapse, or decimator="meshopt"), after cleaning it as
/// segment does.
///
/// Returns (vertices, faces, P): the coarse (n2, 3) float64 positions, (m2, 3) int64 faces
/// and the prolongation P, an n by n2 scipy.sparse.csr_matrix whose row i holds the
/// barycentric coordinates of input vertex i's closest point on the coarse surface (an empty
/// row for a vertex cleaning dropped): a coarse function f becomes P @ f on the input.
/// A target that cannot be met is not an error: the result is as small as the mesh allows.
///
/// Raises ImportError when scipy is missing and ValueError for bad arrays or meshes.
#[pyfunction]
#[pyo3(
    signature = (vertices, faces, target, *, decimator = Decimator::default(), weld = false, reject_non_manifold = false),
    text_signature = "(vertices, faces, target, *, decimator=\"qem\", weld=False, reject_non_manifold=False)"
)]
pub fn decimate<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    target: usize,
    #[pyo3(from_py_with = choices::decimator)] decimator: Decimator,
    weld: bool,
    reject_non_manifold: bool,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let sparse = scipy_sparse(py, "imseg.decimate")?;
    let soup = arrays::soup(vertices, faces)?;
    let clean_config = choices::clean_config(weld, reject_non_manifold);
    let (coarse, p) =
        threads::compute(py, || run_decimate(&soup, &clean_config, target, decimator))?;
    let faces = arrays::triangles_array(py, &coarse.triangles);
    Ok((
        arrays::positions_array(py, coarse.positions),
        faces,
        csr(&sparse, &p)?,
    ))
}

fn run_decimate(
    input: &TriangleSoup,
    clean_config: &CleanConfig,
    target: usize,
    decimator: Decimator,
) -> Outcome<(TriangleSoup, CsMat<f64>)> {
    let cleaned = clean(input, clean_config)?;
    let mut config = DecimateConfig::with_target(Target::Vertices(target));
    config.decimator = decimator;
    let d = decimate_triangles(cleaned.mesh.triangles(), cleaned.mesh.positions(), &config)?;
    let p = input_vertex_csr(&cleaned.report.input_vertex, &d.prolongation);
    Ok((TriangleSoup::new(d.positions, d.triangles), p))
}
