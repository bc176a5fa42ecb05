//! `spectrum`: the band as `imseg spectrum` computes it, with its eigenvectors on request.

use imseg_decimate::Decimator;
use imseg_halfedge::{CleanConfig, TriangleSoup, clean};
use imseg_laplacian::MassKind;
use imseg_segment::band::Operator;
use imseg_segment::options::{BandOptions, check_proxy};
use imseg_segment::report::{MeshCounts, SpectrumReport};
use imseg_segment::to_input::input_vertex_rows;
use imseg_segment::{BandConfig, compute_band};
use pyo3::prelude::*;

use crate::errors::{Failure, Outcome};
use crate::results::make;
use crate::{arrays, choices, json, threads};

fn d() -> BandOptions {
    BandOptions::default()
}

/// The lowest eigenvalues of the Laplace-Beltrami operator, L x = lambda M x, as
/// `imseg spectrum` computes them: on a proxy decimated to `proxy` vertices for meshes of
/// more than `proxy_threshold` vertices (full=True: on the mesh itself). The mesh is
/// cleaned first, as for segment.
///
/// band is the number of eigenvalues; mass is "voronoi" or "barycentric"; operator is
/// "generalized" (L x = lambda M x), "paper" (the paper's symmetrized M^-1 L) or
/// "combinatorial" (D - A); proxy_tol, decimator, weld and reject_non_manifold are as for
/// segment.
///
/// Returns a Spectrum: eigenvalues and residuals (float64, ascending), candidates (a list
/// of (k, gap, score)), report (the dict `imseg spectrum --json` prints) and, with
/// vectors=True, eigenvectors: an (n, band) float64 array at full resolution in the input's
/// vertex order (carried from the proxy by the prolongation when one was used; NaN rows for
/// vertices cleaning dropped), else None.
#[pyfunction]
#[pyo3(
    signature = (
        vertices, faces, band = d().band, *, full = d().full,
        mass = d().mass, operator = Operator::default(), vectors = false,
        proxy = d().proxy, proxy_threshold = d().proxy_threshold, proxy_tol = d().proxy_tol,
        decimator = d().decimator, weld = false, reject_non_manifold = false
    ),
    text_signature = "(vertices, faces, band=40, *, full=False, mass=\"voronoi\", operator=\"generalized\", vectors=False, proxy=2000, proxy_threshold=3000, proxy_tol=1e-07, decimator=\"qem\", weld=False, reject_non_manifold=False)"
)]
pub fn spectrum<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    band: usize,
    full: bool,
    #[pyo3(from_py_with = choices::mass)] mass: MassKind,
    #[pyo3(from_py_with = choices::operator)] operator: Operator,
    vectors: bool,
    proxy: usize,
    proxy_threshold: usize,
    proxy_tol: f64,
    #[pyo3(from_py_with = choices::decimator)] decimator: Decimator,
    weld: bool,
    reject_non_manifold: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let soup = arrays::soup(vertices, faces)?;
    let mut o = BandOptions::default();
    o.band = band;
    o.full = full;
    o.mass = mass;
    o.proxy = proxy;
    o.proxy_threshold = proxy_threshold;
    o.proxy_tol = proxy_tol;
    o.decimator = decimator;
    let mut config = o.config().map_err(Failure::from)?;
    config.operator = operator;
    let clean_config = choices::clean_config(weld, reject_non_manifold);
    let done = threads::compute(py, || run(&soup, &clean_config, &config, vectors))?;
    let eigenvectors = match done.vectors {
        Some((n, k, values)) => arrays::column_major_array(py, n, k, values),
        None => py.None().into_bound(py),
    };
    make(
        py,
        "Spectrum",
        vec![
            ("eigenvalues", arrays::float_array(py, done.eigenvalues)),
            ("residuals", arrays::float_array(py, done.residuals)),
            ("candidates", done.candidates.into_pyobject(py)?.into_any()),
            ("report", json::to_python(py, &done.report)?),
            ("eigenvectors", eigenvectors),
        ],
    )
}

struct Done {
    eigenvalues: Vec<f64>,
    residuals: Vec<f64>,
    candidates: Vec<(usize, f64, f64)>,
    report: serde_json::Value,
    /// Rows, columns and the column-major values.
    vectors: Option<(usize, usize, Vec<f64>)>,
}

fn run(
    input: &TriangleSoup,
    clean_config: &CleanConfig,
    config: &BandConfig,
    vectors: bool,
) -> Outcome<Done> {
    let cleaned = clean(input, clean_config)?;
    let mesh = &cleaned.mesh;
    check_proxy(config, mesh.n_vertices())?;
    let band = compute_band(mesh, config)?;
    let counts = MeshCounts::new(
        None,
        (input.n_vertices(), input.n_faces()),
        (mesh.n_vertices(), mesh.n_faces()),
    );
    let report = SpectrumReport::new(&band, &counts, config.operator, config.mass);
    let candidates = report
        .candidates
        .iter()
        .map(|c| (c.k, c.gap, c.score))
        .collect();
    let report = serde_json::to_value(report)?;
    let vectors = vectors.then(|| {
        let k = band.eigenvalues().len();
        let fine = band.full_resolution_vectors(k);
        let values = input_vertex_rows(
            &cleaned.report.input_vertex,
            fine.as_slice(),
            mesh.n_vertices(),
            fine.n_cols(),
            f64::NAN,
        );
        (input.n_vertices(), fine.n_cols(), values)
    });
    Ok(Done {
        eigenvalues: band.eigenvalues().to_vec(),
        residuals: band.pairs.residuals.clone(),
        candidates,
        report,
        vectors,
    })
}
