//! A model's output files, all or none: `OUT/<name>.seg`, any extra outputs the front end
//! asks for (the command line's `--parts`), and `OUT/<name>.json` last, whose presence marks
//! the model as done (the `resume` module).
//!
//! Every file is staged to a temporary file next to its destination
//! (`imseg_halfedge::io::stage`) and put in place only when all are staged: destinations that
//! are not regular files (written through) first, then the renames in order, the `.json`
//! last. A failure before that leaves none of them.

use std::path::Path;

use imseg_halfedge::TriangleSoup;
use imseg_halfedge::io::{Staged, stage, write_seg};

use crate::discover::Model;
use crate::model::{Failed, chain};
use crate::report::ModelReport;
use crate::resume::report_path;

/// Outputs a front end adds to every model of a batch, put in place with the model's own (the
/// command line's `--parts`: one mesh per segment into `OUT/<name>/`).
pub trait ExtraOutputs: Sync {
    /// Stages the extra outputs of `model` (mesh as read `input`, one label per face of it
    /// `labels`) for the output folder `out`, without putting them in place: the batch commits
    /// them after the `.seg` and before the `.json`, or drops them (which removes the
    /// temporary files) when anything fails.
    ///
    /// # Errors
    /// The message recorded as the model's failure.
    fn stage(
        &self,
        model: &Model,
        out: &Path,
        input: &TriangleSoup,
        labels: &[u32],
    ) -> Result<Vec<Staged>, String>;
}

/// Checks that `path` may be written: not a folder, in a folder that exists (the messages of
/// the command line's output guard).
fn check_target(path: &Path) -> Result<(), Failed> {
    if path.is_dir() {
        return Err(format!("cannot write {}: it is a folder", path.display()));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(format!(
            "cannot write {}: folder {} does not exist",
            path.display(),
            parent.display()
        ));
    }
    Ok(())
}

/// Stages `path` written by `write`.
fn staged(
    path: &Path,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<Staged, Failed> {
    check_target(path)?;
    stage(path, write).map_err(|e| chain(&e))
}

/// Writes the outputs of one model into `out`: the `.seg`, the extras, the `.json` last.
pub(crate) fn write_outputs(
    model: &Model,
    out: &Path,
    labels: &[u32],
    report: &ModelReport<'_>,
    input: &TriangleSoup,
    extra: Option<&dyn ExtraOutputs>,
) -> Result<(), Failed> {
    let mut files = vec![staged(&out.join(format!("{}.seg", model.name)), |w| {
        write_seg(w, labels)
    })?];
    if let Some(extra) = extra {
        files.extend(extra.stage(model, out, input, labels)?);
    }
    // Through a `Value`, so that the keys come out sorted.
    let text = serde_json::to_value(report)
        .and_then(|v| serde_json::to_string_pretty(&v))
        .map_err(|e| format!("cannot encode the report: {e}"))?;
    files.push(staged(&report_path(out, model), |w| {
        w.write_all(text.as_bytes())
    })?);
    // Destinations written through cannot be taken back: first. The sort is stable, so the
    // renames keep their order and the `.json` comes last.
    files.sort_by_key(|s| !s.writes_through());
    for file in files {
        file.commit().map_err(|e| chain(&e))?;
    }
    Ok(())
}
