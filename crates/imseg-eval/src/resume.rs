//! Resuming a batch: which models of an output folder are done, with which settings.
//!
//! A model is done when its `OUT/<name>.json` exists and parses: it is written last, after the
//! `.seg` (and any extra outputs), so its presence marks a complete model. Each `.json`
//! stores the settings it was made with and the model's summary line. A model done with the
//! same settings is skipped, and its summary line appended again if `summary.jsonl` lost it (a
//! run killed between the two writes); a model done with other settings refuses the batch,
//! so that results of different settings never mix in one folder.

use std::path::{Path, PathBuf};

use crate::EvalError;
use crate::discover::Model;
use crate::summary::{Appender, SummaryLine, summarized_models};

/// The report of a finished model: `OUT/<name>.json`.
pub(crate) fn report_path(out: &Path, model: &Model) -> PathBuf {
    out.join(format!("{}.json", model.name))
}

/// The summary line stored in a finished model's `.json` and the settings it was made with,
/// or None when the model is not done (no file, or a file that does not parse).
pub(crate) fn finished_line(out: &Path, model: &Model) -> Option<(SummaryLine, String)> {
    let text = std::fs::read_to_string(report_path(out, model)).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let line = serde_json::from_value(v.get("summary")?.clone()).ok()?;
    let settings = v.get("settings")?.as_str()?.to_string();
    Some((line, settings))
}

/// The models still to do, and how many were done before. `skipped` is called for each model
/// found done.
///
/// # Errors
/// [`EvalError::OtherSettings`] for a model done with other settings; the errors of
/// appending a lost summary line.
pub(crate) fn scan<'m>(
    out: &Path,
    settings: &str,
    models: &'m [Model],
    summary_path: &Path,
    appender: &Appender,
    mut skipped: impl FnMut(&Model),
) -> Result<(Vec<&'m Model>, usize), EvalError> {
    let summarized = summarized_models(summary_path);
    let mut done = 0usize;
    let mut todo = Vec::new();
    for m in models {
        match finished_line(out, m) {
            Some((_, was)) if was != settings => {
                return Err(EvalError::OtherSettings {
                    file: report_path(out, m),
                    was,
                    now: settings.to_string(),
                });
            }
            Some((line, _)) => {
                if !summarized.contains(&m.name) {
                    appender.append(&line)?;
                }
                done += 1;
                skipped(m);
            }
            None => todo.push(m),
        }
    }
    Ok((todo, done))
}
