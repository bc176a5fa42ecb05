//! `segment`: clean, segment, carry the labels back to the input and report, each step the
//! library call the command line makes.

use imseg_decimate::Decimator;
use std::ffi::CString;

use imseg_halfedge::geometry::shared_positions;
use imseg_halfedge::parts::vertex_labels;
use imseg_halfedge::{CleanConfig, TriangleSoup, clean};
use imseg_laplacian::MassKind;
use imseg_render::palette;
use imseg_segment::embedding::EmbeddingKind;
use imseg_segment::gaps::GapRule;
use imseg_segment::options::{SegmentOptions, check_proxy};
use imseg_segment::pipeline::Method;
use imseg_segment::report::{MeshCounts, SegmentReport, in_pieces};
use imseg_segment::{KChoice, SegmentConfig, input_face_labels};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::errors::{Failure, Outcome};
use crate::results::make;
use crate::{arrays, choices, json, threads};

fn d() -> SegmentOptions {
    SegmentOptions::default()
}

/// Segments a triangle mesh into parts, as `imseg segment` does.
///
/// vertices: (n, 3) float array; faces: (m, 3) integer array (any array-like, e.g. a
/// trimesh Trimesh's .vertices and .faces). The mesh is cleaned first as the command line
/// cleans a file (degenerate and duplicate faces dropped, non-manifold edges and vertices
/// split unless reject_non_manifold, orientation made consistent; weld=True also joins
/// vertices with equal coordinates), and the labels come back in the input's numbering.
///
/// k is "auto" or the number of segments. The other keywords are the options of
/// `imseg segment` under the same names (underscores for dashes): method ("parts" or
/// "kmeans"), paper, prolongated_band, hierarchy, band, mass ("voronoi" or "barycentric"),
/// proxy, proxy_threshold, full, decimator ("qem" or "meshopt"), proxy_tol, gap_rule
/// ("default", "absolute" or "relative"), embedding ("paper" or "scaled"), tol, weld and
/// reject_non_manifold.
///
/// Returns a Segmentation: face_labels and vertex_labels (int32, one per input face and
/// vertex; -1 for a vertex no face uses), k, n_segments, eigenvalues, band, candidates
/// (a list of (k, gap, score)), report (the dict `imseg segment --json` prints) and levels
/// (one Level per hierarchy level, the first being face_labels').
///
/// Raises ValueError for bad arrays, options or meshes (naming the face, vertex or edge)
/// and ConvergenceError when an eigen-solve fails. The GIL is released while it runs.
#[pyfunction]
#[pyo3(
    signature = (
        vertices, faces, k = KChoice::Auto, *,
        proxy = d().band.proxy, proxy_threshold = d().band.proxy_threshold,
        band = d().band.band, mass = d().band.mass,
        paper = d().method.paper, hierarchy = d().hierarchy,
        method = d().method.method, prolongated_band = d().method.prolongated_band,
        full = d().band.full, decimator = d().band.decimator, proxy_tol = d().band.proxy_tol,
        gap_rule = d().gap_rule, embedding = d().embedding, tol = d().tol,
        weld = false, reject_non_manifold = false
    ),
    text_signature = "(vertices, faces, k=\"auto\", *, proxy=2000, proxy_threshold=3000, band=40, mass=\"voronoi\", paper=False, hierarchy=False, method=\"parts\", prolongated_band=False, full=False, decimator=\"qem\", proxy_tol=1e-07, gap_rule=\"default\", embedding=\"paper\", tol=1e-06, weld=False, reject_non_manifold=False)"
)]
pub fn segment<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = choices::k)] k: KChoice,
    proxy: usize,
    proxy_threshold: usize,
    band: usize,
    #[pyo3(from_py_with = choices::mass)] mass: MassKind,
    paper: bool,
    hierarchy: bool,
    #[pyo3(from_py_with = choices::method)] method: Method,
    prolongated_band: bool,
    full: bool,
    #[pyo3(from_py_with = choices::decimator)] decimator: Decimator,
    proxy_tol: f64,
    #[pyo3(from_py_with = choices::gap_rule)] gap_rule: GapRule,
    #[pyo3(from_py_with = choices::embedding)] embedding: EmbeddingKind,
    tol: f64,
    weld: bool,
    reject_non_manifold: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let soup = arrays::soup(vertices, faces)?;
    let mut o = SegmentOptions::default();
    o.k = k;
    o.band.proxy = proxy;
    o.band.proxy_threshold = proxy_threshold;
    o.band.band = band;
    o.band.mass = mass;
    o.band.full = full;
    o.band.decimator = decimator;
    o.band.proxy_tol = proxy_tol;
    o.method.method = method;
    o.method.paper = paper;
    o.method.prolongated_band = prolongated_band;
    o.hierarchy = hierarchy;
    o.gap_rule = gap_rule;
    o.embedding = embedding;
    o.tol = tol;
    let config = o.config().map_err(Failure::from)?;
    let clean_config = choices::clean_config(weld, reject_non_manifold);
    let done = threads::compute(py, || run(&soup, &clean_config, &config))?;
    done.into_python(py)
}

/// One level in the input's numbering.
struct LevelLabels {
    k: usize,
    n_segments: usize,
    faces: Vec<u32>,
    /// `None` for a vertex no face uses.
    vertices: Vec<Option<u32>>,
    segment_sizes: Vec<usize>,
}

/// Everything `segment` returns, computed without the interpreter.
struct Done {
    levels: Vec<LevelLabels>,
    eigenvalues: Vec<f64>,
    band: Vec<f64>,
    candidates: Vec<(usize, f64, f64)>,
    report: serde_json::Value,
    /// Vertices of the clean mesh that share their position with another, when the mesh came
    /// out in several pieces (else 0), and the clean vertex count.
    unwelded: (usize, usize),
}

fn run(input: &TriangleSoup, clean_config: &CleanConfig, config: &SegmentConfig) -> Outcome<Done> {
    let cleaned = clean(input, clean_config)?;
    let mesh = &cleaned.mesh;
    check_proxy(&config.band, mesh.n_vertices())?;
    let result = imseg_segment::segment(mesh, config)?;
    let map = &cleaned.report;
    let input_labels: Vec<Vec<u32>> = result
        .levels
        .iter()
        .map(|l| {
            input_face_labels(
                &input.triangles,
                &map.face_origin,
                &map.input_vertex,
                &l.vertex_labels,
                &l.face_labels,
            )
        })
        .collect();
    let counts = MeshCounts::new(
        None,
        (input.n_vertices(), input.n_faces()),
        (mesh.n_vertices(), mesh.n_faces()),
    );
    let report = serde_json::to_value(SegmentReport::new(
        &result,
        &counts,
        &input_labels,
        config.refine.tol,
        palette,
    ))?;
    let unwelded = if in_pieces(&result) {
        (shared_positions(mesh.positions()), mesh.n_vertices())
    } else {
        (0, mesh.n_vertices())
    };
    let levels = result
        .levels
        .iter()
        .zip(input_labels)
        .map(|(l, faces)| {
            let vertices = vertex_labels(input.n_vertices(), &input.triangles, &faces);
            LevelLabels {
                k: l.k,
                n_segments: l.n_segments,
                faces,
                vertices,
                segment_sizes: l.segment_sizes.clone(),
            }
        })
        .collect();
    Ok(Done {
        levels,
        eigenvalues: result.eigenvalues.clone(),
        band: result.band.eigenvalues().to_vec(),
        candidates: result
            .candidates
            .iter()
            .map(|c| (c.k, c.gap, c.score))
            .collect(),
        report,
        unwelded,
    })
}

impl Done {
    fn into_python(self, py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
        if let (shared @ 1.., n) = self.unwelded {
            // As the command line's hint: a soup never welded segments piece by piece.
            let message = CString::new(format!(
                "the mesh is in several pieces; {shared} of {n} vertices share their position \
                 with another vertex, so the faces are not connected there; weld=True joins them"
            ))?;
            PyErr::warn(py, &py.get_type::<PyUserWarning>(), &message, 1)?;
        }
        let mut levels = Vec::with_capacity(self.levels.len());
        for l in self.levels {
            levels.push(make(
                py,
                "Level",
                vec![
                    ("k", l.k.into_pyobject(py)?.into_any()),
                    ("n_segments", l.n_segments.into_pyobject(py)?.into_any()),
                    (
                        "face_labels",
                        arrays::labels_array(py, l.faces.into_iter().map(Some)),
                    ),
                    (
                        "vertex_labels",
                        arrays::labels_array(py, l.vertices.into_iter()),
                    ),
                    (
                        "segment_sizes",
                        l.segment_sizes.into_pyobject(py)?.into_any(),
                    ),
                ],
            )?);
        }
        let first = levels
            .first()
            .cloned()
            .ok_or_else(|| Failure::Internal("the segmentation has no level".into()))?;
        make(
            py,
            "Segmentation",
            vec![
                ("face_labels", first.getattr("face_labels")?),
                ("vertex_labels", first.getattr("vertex_labels")?),
                ("k", first.getattr("k")?),
                ("n_segments", first.getattr("n_segments")?),
                ("eigenvalues", arrays::float_array(py, self.eigenvalues)),
                ("band", arrays::float_array(py, self.band)),
                ("candidates", self.candidates.into_pyobject(py)?.into_any()),
                ("report", json::to_python(py, &self.report)?),
                ("levels", PyList::new(py, levels)?.into_any()),
            ],
        )
    }
}
