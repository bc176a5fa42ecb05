//! One model of a batch, start to finish: read and clean the mesh, read its ground truths,
//! choose k, segment, score, and write its outputs. Never fails: whatever goes wrong (a panic
//! included) is recorded in the model's summary line, and the batch goes on.
//!
//! The failure messages are the command line's for the same causes (`imseg segment`, `imseg
//! eval`): they name the file, and the stage's error with its causes.

use std::error::Error;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::time::Instant;

use imseg_halfedge::io::Format;
use imseg_halfedge::{CleanConfig, CleanReport, ManifoldMesh, TriangleSoup};
use imseg_segment::{SegmentConfig, Segmentation, input_face_labels, segment};

use crate::batch::BatchOptions;
use crate::discover::Model;
use crate::evaluation::{Evaluation, evaluation};
use crate::outputs::{ExtraOutputs, write_outputs};
use crate::report::{CandidateSummary, ModelReport, PartsSummary, StageSeconds, TruthReport};
use crate::summary::SummaryLine;
use crate::truths::read_labels;

/// A failure of one model: its message, as recorded in the summary line.
pub(crate) type Failed = String;

/// What a processed model produced: its summary line, and whether it succeeded.
pub(crate) struct Outcome {
    pub(crate) line: SummaryLine,
    pub(crate) ok: bool,
}

/// An error and its causes, `outer: inner: cause` (as the command line prints them).
pub(crate) fn chain(e: &dyn Error) -> String {
    let mut out = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        out.push_str(": ");
        out.push_str(&c.to_string());
        cause = c.source();
    }
    out
}

/// A mesh as the batch reads it: the file's triangles (for the labels and the metrics, which
/// are per face of the file) and the clean mesh the pipeline segments.
struct Loaded {
    input: TriangleSoup,
    file_faces: usize,
    mesh: ManifoldMesh,
    report: CleanReport,
}

/// Reads and cleans `path` with the default cleaning (STL welded: it shares no vertices).
fn load(path: &Path) -> Result<Loaded, Failed> {
    // Reader errors already start with the path.
    let file = imseg_halfedge::io::read_path_as(path, None).map_err(|e| chain(&e))?;
    let soup = file.soup;
    if soup.n_faces() == 0 {
        return Err(format!("{}: the file holds no faces", path.display()));
    }
    let mut config = CleanConfig::default();
    if Format::from_path(path) == Some(Format::Stl) {
        config.weld_exact = true;
    }
    let cleaned = imseg_halfedge::clean(&soup, &config).map_err(|e| {
        format!(
            "{}: cannot make a valid mesh: {}",
            path.display(),
            chain(&e)
        )
    })?;
    Ok(Loaded {
        input: soup,
        file_faces: file.faces,
        mesh: cleaned.mesh,
        report: cleaned.report,
    })
}

/// "hint: … --weld joins them" when vertices that share a position were kept apart (a
/// triangle soup whose faces do not connect), as `imseg segment` says it.
fn weld_hint(mesh: &ManifoldMesh) -> Option<String> {
    let shared = imseg_halfedge::geometry::shared_positions(mesh.positions());
    (shared > 0).then(|| {
        format!(
            "hint: {shared} of {} vertices share their position with another vertex, so the \
             faces are not connected there; --weld joins them",
            mesh.n_vertices()
        )
    })
}

/// What a segmented and scored model leaves for its outputs.
struct Scored {
    /// Labels per face of the file.
    labels: Vec<u32>,
    loaded: Loaded,
    result: Segmentation,
    /// The scores against the truths (None without truth).
    evaluation: Option<Evaluation>,
}

/// Segments and evaluates one model; fills `line` as far as it gets.
fn segment_model(
    model: &Model,
    options: &BatchOptions,
    line: &mut SummaryLine,
) -> Result<Scored, Failed> {
    let loaded = load(&model.path)?;
    imseg_segment::options::check_proxy(&options.config.band, loaded.mesh.n_vertices())
        .map_err(|e| e.to_string())?;
    line.vertices = Some(loaded.input.n_vertices());
    line.faces = Some(loaded.input.n_faces());
    let triangles = loaded.input.n_faces();
    let truths: Vec<Vec<u32>> = model
        .truths
        .iter()
        .map(|t| read_labels(t, &model.path, triangles, loaded.file_faces).map_err(|e| chain(&e)))
        .collect::<Result<_, _>>()?;
    line.truths = truths.len();
    let mut config: SegmentConfig = options.config.clone();
    config.k = options.k.choice(&truths).ok_or_else(|| {
        format!(
            "{}: -k from-gt needs ground truth, and there is no .seg in {}",
            model.path.display(),
            Path::new("seg").join(&model.name).display()
        )
    })?;
    let result = segment(&loaded.mesh, &config).map_err(|e| {
        let message = format!("{}: {}", model.path.display(), chain(&e));
        match weld_hint(&loaded.mesh) {
            Some(hint) => format!("{message}\n{hint}"),
            None => message,
        }
    })?;
    let level = &result.levels[0];
    let labels = input_face_labels(
        &loaded.input.triangles,
        &loaded.report.face_origin,
        &loaded.report.input_vertex,
        &level.vertex_labels,
        &level.face_labels,
    );
    line.k = Some(level.k);
    line.segments = Some(level.n_segments);
    // The benchmark scores every face-connected piece of a predicted segment as its own.
    let scores = if truths.is_empty() {
        None
    } else {
        let (positions, triangles) = (&loaded.input.positions, &loaded.input.triangles);
        let scored = evaluation(
            positions,
            triangles,
            &labels,
            &truths,
            options.component_split,
        )
        .map_err(|e| format!("{}: cannot evaluate: {}", model.path.display(), chain(&e)))?;
        Some(scored)
    };
    line.metrics = scores.as_ref().map(|e| e.mean);
    Ok(Scored {
        labels,
        loaded,
        result,
        evaluation: scores,
    })
}

/// The per-model `.json` of a scored model.
fn model_report<'a>(
    model: &'a Model,
    options: &'a BatchOptions,
    s: &'a Scored,
    line: &'a SummaryLine,
) -> ModelReport<'a> {
    let (loaded, r) = (&s.loaded, &s.result);
    let level = &r.levels[0];
    let scores = s.evaluation.as_ref().map_or(&[][..], |e| &e.truths[..]);
    ModelReport {
        model: &model.name,
        category: model.category,
        file: model.path.display().to_string(),
        input_vertices: loaded.input.n_vertices(),
        input_faces: loaded.input.n_faces(),
        vertices: loaded.mesh.n_vertices(),
        faces: loaded.mesh.n_faces(),
        k_rule: options.k.name(),
        settings: &options.settings,
        k: level.k,
        chosen_k: r.chosen_k,
        parts: r.parts.as_ref().map(|p| PartsSummary {
            pieces: p.pieces,
            k_from_merges: p.k_from_merges,
            snap: &p.snap,
            merges: p.merges.merges.len(),
        }),
        segments: level.n_segments,
        segment_sizes: &level.segment_sizes,
        faces_moved: level.faces_moved,
        proxy_vertices: r.band.proxy.as_ref().map(|d| d.positions.len()),
        band: r.band.eigenvalues(),
        candidates: r
            .candidates
            .iter()
            .map(|c| CandidateSummary {
                k: c.k,
                score: c.score,
                gap: c.gap,
            })
            .collect(),
        eigenvalues: &r.eigenvalues,
        residuals: &r.residuals,
        timings: r
            .timings
            .0
            .iter()
            .map(|(stage, seconds)| StageSeconds {
                stage,
                seconds: *seconds,
            })
            .collect(),
        segment_seconds: r.wall_seconds,
        truths: model
            .truths
            .iter()
            .zip(scores)
            .map(|(p, score)| TruthReport {
                file: p.display().to_string(),
                score: *score,
            })
            .collect(),
        metrics: line.metrics,
        summary: line,
    }
}

/// Processes one model: segment, evaluate, write the `.seg`, the extra outputs and the
/// `.json` into `out`. A failure is recorded in the line.
pub(crate) fn process(
    model: &Model,
    options: &BatchOptions,
    out: &Path,
    extra: Option<&dyn ExtraOutputs>,
) -> Outcome {
    let start = Instant::now();
    let mut line = SummaryLine::new(model);
    let done = catch_unwind(AssertUnwindSafe(|| {
        segment_model(model, options, &mut line)
    }));
    line.seconds = start.elapsed().as_secs_f64();
    let written = match done {
        Ok(Ok(scored)) => {
            let report = model_report(model, options, &scored, &line);
            write_outputs(
                model,
                out,
                &scored.labels,
                &report,
                &scored.loaded.input,
                extra,
            )
        }
        Ok(Err(f)) => Err(f),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(format!(
                "{}: internal error (panic): {what}",
                model.path.display()
            ))
        }
    };
    match written {
        Ok(()) => Outcome { line, ok: true },
        Err(f) => {
            line.error = Some(f);
            line.metrics = None;
            Outcome { line, ok: false }
        }
    }
}
