//! The reports of a segmentation and of a band as serializable structs: what the command line
//! prints with `--json` (`segment`, `spectrum`) and the Python bindings return as a dict, built
//! in one place so that both say the same. (The report of an evaluation is imseg-eval's.)
//!
//! Serialized through `serde_json::to_value`, objects come out with their keys sorted (no
//! `preserve_order`), which is the order the command line has always printed.

use imseg_laplacian::MassKind;
use serde::Serialize;

use crate::band::{Band, Operator};
use crate::gaps::{Candidate, GapRule, rank_gaps};
use crate::parts::PartsReport;
use crate::pipeline::{Method, Segmentation};
use crate::refine::RefineReport;
use crate::timing::Timings;

/// The mesh a report is about: its name and its counts before and after cleaning.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct MeshCounts {
    /// The file it was read from (`None` for a mesh given as arrays).
    pub file: Option<String>,
    /// Vertices of the clean mesh.
    pub vertices: usize,
    /// Faces of the clean mesh.
    pub faces: usize,
    /// Vertices as read.
    pub input_vertices: usize,
    /// Faces as read (after triangulation of polygons).
    pub input_faces: usize,
}

impl MeshCounts {
    /// Counts of a mesh named `file`, `input` as read and `clean` after cleaning, each
    /// `(vertices, faces)`.
    #[must_use]
    pub fn new(file: Option<String>, input: (usize, usize), clean: (usize, usize)) -> Self {
        Self {
            file,
            vertices: clean.0,
            faces: clean.1,
            input_vertices: input.0,
            input_faces: input.1,
        }
    }
}

/// The decimated proxy of a segmentation.
#[derive(Debug, Clone, Serialize)]
pub struct ProxySummary {
    /// Proxy vertices.
    pub vertices: usize,
    /// Proxy faces.
    pub faces: usize,
    /// Largest decimation error relative to the bounding-box diagonal.
    pub max_error_relative: f64,
}

/// One stage's wall time.
#[derive(Debug, Clone, Serialize)]
pub struct StageTime<'a> {
    /// Stage name.
    pub stage: &'a str,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// One level of a segmentation in the report.
#[derive(Debug, Clone, Serialize)]
pub struct LevelReport<'a> {
    /// The k asked.
    pub k: usize,
    /// Segments found.
    pub segments: usize,
    /// Faces per segment (clean mesh).
    pub segment_sizes: &'a [usize],
    /// The RGB colour of each segment in the coloured outputs (the front end's palette).
    pub segment_colors: Vec<[u8; 3]>,
    /// Faces of the input that carry a label (all of them).
    pub input_faces_labelled: usize,
    /// Lloyd iterations run.
    pub kmeans_iterations: usize,
    /// Whether the k-means assignments stopped changing.
    pub kmeans_converged: bool,
    /// Faces moved by island merging or by the snapping to creases.
    pub faces_moved: usize,
    /// Islands merged.
    pub islands_merged: usize,
    /// Labels split because they spanned two components.
    pub labels_split_by_component: usize,
}

/// The report of [`crate::segment`]: `imseg segment --json` (less `index_map`, which only
/// the per-part outputs have).
#[derive(Debug, Clone, Serialize)]
pub struct SegmentReport<'a> {
    /// The file, or `None` for arrays.
    pub file: Option<&'a str>,
    /// Vertices of the clean mesh.
    pub vertices: usize,
    /// Faces of the clean mesh.
    pub faces: usize,
    /// Vertices as read.
    pub input_vertices: usize,
    /// Faces as read.
    pub input_faces: usize,
    /// The proxy, when the band was solved on one.
    pub proxy: Option<ProxySummary>,
    /// Its vertex count.
    pub proxy_vertices: Option<usize>,
    /// The band's eigenvalues, ascending.
    pub band: &'a [f64],
    /// Their residuals on the mesh they were solved on.
    pub band_residuals: &'a [f64],
    /// Differences of consecutive band eigenvalues.
    pub gaps: Vec<f64>,
    /// Zero eigenvalues of the band.
    pub zero_eigenvalues: usize,
    /// Gap candidates, best first.
    pub candidates: &'a [Candidate],
    /// The k chosen.
    pub chosen_k: usize,
    /// `"parts"` or `"kmeans"`.
    pub method: &'static str,
    /// What the parts stages did.
    pub parts: Option<&'a PartsReport>,
    /// The full-resolution refinement.
    pub refinement: Option<&'a RefineReport>,
    /// Full-resolution eigenvalues of the embedding.
    pub eigenvalues: &'a [f64],
    /// Their residuals (NaN, printed `null`, when nothing was refined).
    pub residuals: &'a [f64],
    /// Every level.
    pub levels: Vec<LevelReport<'a>>,
    /// Faces per segment of the first level.
    pub segment_sizes: &'a [usize],
    /// Wall time per stage.
    pub timings: Vec<StageTime<'a>>,
    /// Wall time of the whole segmentation.
    pub total_seconds: f64,
    /// Whether every refined pair reached the tolerance; `None` when nothing was refined
    /// (`prolongated_band`: the residuals are unknown).
    pub tolerance_met: Option<bool>,
}

/// The largest residual of the full-resolution pairs, or `None` when they were not refined
/// (their residuals are unknown, NaN).
#[must_use]
pub fn largest_residual(r: &Segmentation) -> Option<f64> {
    let refined = r.residuals.iter().all(|x| !x.is_nan());
    refined.then(|| r.residuals.iter().copied().fold(0.0, f64::max))
}

/// Whether the mesh came out in several pieces: more than one component or zero eigenvalue,
/// or a label split across components. With vertices that share positions, that is a soup
/// never welded, and the front ends say how to join it.
#[must_use]
pub fn in_pieces(r: &Segmentation) -> bool {
    r.levels.iter().any(|l| l.labels_split_by_component > 0)
        || r.n_zero_eigenvalues > 1
        || r.n_components > 1
}

impl<'a> SegmentReport<'a> {
    /// The report of `r` on the mesh `mesh`; `input_labels` are the face labels of each level
    /// in the input's numbering ([`crate::input_face_labels`]), `tol` the refinement's
    /// residual tolerance and `palette(n)` the colours of n segments in the coloured outputs
    /// (`imseg_render::palette`: the pipeline does not draw).
    #[must_use]
    pub fn new(
        r: &'a Segmentation,
        mesh: &'a MeshCounts,
        input_labels: &[Vec<u32>],
        tol: f64,
        palette: impl Fn(usize) -> Vec<[u8; 3]>,
    ) -> Self {
        let values = r.band.eigenvalues();
        Self {
            file: mesh.file.as_deref(),
            vertices: mesh.vertices,
            faces: mesh.faces,
            input_vertices: mesh.input_vertices,
            input_faces: mesh.input_faces,
            proxy: r.band.proxy.as_ref().map(|d| ProxySummary {
                vertices: d.positions.len(),
                faces: d.triangles.len(),
                max_error_relative: d.report.max_error_relative,
            }),
            proxy_vertices: r.band.proxy.as_ref().map(|d| d.positions.len()),
            band: values,
            band_residuals: &r.band.pairs.residuals,
            gaps: gaps(values),
            zero_eigenvalues: r.n_zero_eigenvalues,
            candidates: &r.candidates,
            chosen_k: r.chosen_k,
            method: if r.parts.is_some() {
                Method::Parts.name()
            } else {
                Method::KMeans.name()
            },
            parts: r.parts.as_ref(),
            refinement: r.refinement.as_ref(),
            eigenvalues: &r.eigenvalues,
            residuals: &r.residuals,
            levels: r
                .levels
                .iter()
                .zip(input_labels)
                .map(|(l, labels)| LevelReport {
                    k: l.k,
                    segments: l.n_segments,
                    segment_sizes: &l.segment_sizes,
                    segment_colors: palette(l.n_segments),
                    input_faces_labelled: labels.len(),
                    kmeans_iterations: l.kmeans_iterations,
                    kmeans_converged: l.kmeans_converged,
                    faces_moved: l.faces_moved,
                    islands_merged: l.islands_merged,
                    labels_split_by_component: l.labels_split_by_component,
                })
                .collect(),
            segment_sizes: r.levels.first().map_or(&[], |l| &l.segment_sizes),
            timings: stage_times(&r.timings),
            total_seconds: r.wall_seconds,
            tolerance_met: largest_residual(r).map(|worst| worst <= tol),
        }
    }
}

/// The proxy of a band in [`SpectrumReport`].
#[derive(Debug, Clone, Serialize)]
pub struct ProxyReport {
    /// Proxy vertices.
    pub vertices: usize,
    /// Proxy faces.
    pub faces: usize,
    /// Largest decimation error relative to the bounding-box diagonal.
    pub max_error_relative: f64,
    /// Whether the decimation reached its vertex target.
    pub target_reached: bool,
}

/// The eigen-solver's work in [`SpectrumReport`].
#[derive(Debug, Clone, Serialize)]
pub struct SolverReport {
    /// The shift of shift-invert, when one was used.
    pub sigma: Option<f64>,
    /// Operator applications.
    pub operator_applications: usize,
    /// Thick restarts.
    pub restarts: usize,
}

/// The report of [`crate::compute_band`]: `imseg spectrum --json`.
#[derive(Debug, Clone, Serialize)]
pub struct SpectrumReport<'a> {
    /// The file, or `None` for arrays.
    pub file: Option<&'a str>,
    /// Vertices of the clean mesh.
    pub vertices: usize,
    /// Faces of the clean mesh.
    pub faces: usize,
    /// `"generalized"`, `"paper"` or `"combinatorial"`.
    pub operator: &'static str,
    /// `"voronoi"` or `"barycentric"`.
    pub mass: &'static str,
    /// Vertices of the mesh the band was solved on.
    pub solved_vertices: usize,
    /// The proxy, when the band was solved on one.
    pub proxy: Option<ProxyReport>,
    /// The eigenvalues, ascending.
    pub eigenvalues: &'a [f64],
    /// Their residuals.
    pub residuals: &'a [f64],
    /// Leading pairs that reached the tolerance.
    pub n_converged: usize,
    /// Differences of consecutive eigenvalues.
    pub gaps: Vec<f64>,
    /// The ten best gap candidates for k in [2, 20] by the default rule.
    pub candidates: Vec<Candidate>,
    /// The solver's work.
    pub solver: SolverReport,
    /// Wall time per stage.
    pub timings: Vec<StageTime<'a>>,
}

impl<'a> SpectrumReport<'a> {
    /// The report of `band` on the mesh `mesh` (its `vertices` and `faces` are the clean
    /// mesh's), solved for `operator` with `mass`.
    #[must_use]
    pub fn new(band: &'a Band, mesh: &'a MeshCounts, operator: Operator, mass: MassKind) -> Self {
        let values = band.eigenvalues();
        let mut candidates = rank_gaps(values, GapRule::default(), (2, 20)).unwrap_or_default();
        candidates.truncate(10);
        Self {
            file: mesh.file.as_deref(),
            vertices: mesh.vertices,
            faces: mesh.faces,
            operator: operator.name(),
            mass: mass.name(),
            solved_vertices: band.solved_vertices,
            proxy: band.proxy.as_ref().map(|d| ProxyReport {
                vertices: d.positions.len(),
                faces: d.triangles.len(),
                max_error_relative: d.report.max_error_relative,
                target_reached: d.report.target_reached,
            }),
            eigenvalues: values,
            residuals: &band.pairs.residuals,
            n_converged: band.pairs.n_converged,
            gaps: gaps(values),
            candidates,
            solver: SolverReport {
                sigma: band.pairs.stats.sigma,
                operator_applications: band.pairs.stats.operator_applications,
                restarts: band.pairs.stats.restarts,
            },
            timings: stage_times(&band.timings),
        }
    }
}

fn gaps(values: &[f64]) -> Vec<f64> {
    values.windows(2).map(|w| w[1] - w[0]).collect()
}

fn stage_times(t: &Timings) -> Vec<StageTime<'_>> {
    t.0.iter()
        .map(|(stage, seconds)| StageTime {
            stage,
            seconds: *seconds,
        })
        .collect()
}
