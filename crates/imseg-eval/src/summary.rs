//! `summary.jsonl`: its lines ([`SummaryLine`]), appending them, and reading them back.

use std::collections::BTreeSet;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::EvalError;
use crate::metrics::Metrics;

/// The summary file in every batch output folder: one line per processed model, appended as
/// each model finishes, read back by resuming and by [`crate::merge()`].
///
/// Lines are appended under a lock with one `write` each on a file opened for appending, so
/// processes sharing the folder (shards of a cluster job) never interleave inside a line, and a
/// killed run keeps the lines of everything it finished. A run killed in the middle of a line
/// leaves it cut short; the next run ends it with a newline before appending, resuming writes
/// that model's line again, and reading reports the torn one as an incomplete record. A failed
/// model's line has `error` set (and no metrics).
pub const SUMMARY: &str = "summary.jsonl";

/// One line of `summary.jsonl` (the field names are the file format).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct SummaryLine {
    /// The model's name (file name without extensions).
    pub model: String,
    /// PSB category from the id, or `other`.
    pub category: String,
    /// The mesh file.
    #[serde(default)]
    pub file: String,
    /// Vertices as read (None when the file could not be read).
    pub vertices: Option<usize>,
    /// Faces as read.
    pub faces: Option<usize>,
    /// The k the segmentation used (the chosen one for `-k auto`).
    pub k: Option<usize>,
    /// Segments of the result.
    pub segments: Option<usize>,
    /// Number of ground truths the metrics average over.
    #[serde(default)]
    pub truths: usize,
    /// Wall-clock seconds for reading, segmenting and evaluating this model.
    pub seconds: f64,
    /// The benchmark metrics averaged over the truths, None without truth or on failure.
    pub metrics: Option<Metrics>,
    /// Why the model failed, None on success.
    pub error: Option<String>,
}

impl SummaryLine {
    /// The line of a model not processed yet: its name, category and file, nothing else.
    pub(crate) fn new(model: &crate::Model) -> Self {
        Self {
            model: model.name.clone(),
            category: model.category.to_string(),
            file: model.path.display().to_string(),
            vertices: None,
            faces: None,
            k: None,
            segments: None,
            truths: 0,
            seconds: 0.0,
            metrics: None,
            error: None,
        }
    }
}

/// The lines of a summary file, and the places of its incomplete records.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct SummaryFile {
    /// The complete lines, in file order.
    pub lines: Vec<SummaryLine>,
    /// `FILE: line N` of every line cut short (JSON that ends early, as a killed run leaves
    /// it).
    pub incomplete: Vec<String>,
}

/// Reads the summary lines of a batch folder (its `summary.jsonl`), or of a `.jsonl` file
/// named directly. Incomplete records are returned, not fatal.
///
/// # Errors
/// [`EvalError::OpenSummary`], [`EvalError::ReadSummary`], and
/// [`EvalError::NotASummaryLine`] for a line that is complete JSON but not a summary line.
pub fn read_summary(dir: &Path) -> Result<SummaryFile, EvalError> {
    let path = if dir.is_dir() {
        dir.join(SUMMARY)
    } else {
        dir.to_path_buf()
    };
    let file = File::open(&path).map_err(|source| EvalError::OpenSummary {
        path: path.clone(),
        source,
    })?;
    let mut out = SummaryFile::default();
    for (i, text) in BufReader::new(file).split(b'\n').enumerate() {
        let text = text.map_err(|source| EvalError::ReadSummary {
            path: path.clone(),
            source,
        })?;
        let text = String::from_utf8_lossy(&text);
        if text.trim().is_empty() {
            continue;
        }
        match serde_json::from_str::<SummaryLine>(&text) {
            Ok(line) => out.lines.push(line),
            Err(e) if e.is_eof() => {
                out.incomplete
                    .push(format!("{}: line {}", path.display(), i + 1))
            }
            Err(source) => {
                return Err(EvalError::NotASummaryLine {
                    path,
                    line: i + 1,
                    source,
                });
            }
        }
    }
    Ok(out)
}

/// Model names that already have a line in `path` (malformed lines are ignored here;
/// [`read_summary`] names them).
pub(crate) fn summarized_models(path: &Path) -> BTreeSet<String> {
    let Ok(file) = File::open(path) else {
        return BTreeSet::new();
    };
    BufReader::new(file)
        .lines()
        .map_while(Result::ok)
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(&l).ok())
        .filter_map(|v| v.get("model")?.as_str().map(str::to_string))
        .collect()
}

/// `summary.jsonl`, opened for appending; one line per call, under a lock.
#[derive(Debug)]
pub(crate) struct Appender {
    path: PathBuf,
    file: Mutex<File>,
}

impl Appender {
    /// Opens (creates) `path` for appending, ending a torn last line first.
    pub(crate) fn open(path: PathBuf) -> Result<Self, EvalError> {
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .read(true)
            .open(&path)
            .map_err(|source| EvalError::OpenForAppending {
                path: path.clone(),
                source,
            })?;
        // A run killed in the middle of a line leaves it without its newline; end it, so the
        // next line starts on a line of its own (the torn one is skipped by resuming and
        // reported as incomplete by batch-report, and its model's line is written again).
        if ends_torn(&mut file).map_err(|source| EvalError::CheckSummary {
            path: path.clone(),
            source,
        })? {
            file.write_all(b"\n").map_err(|source| EvalError::Append {
                path: path.clone(),
                source,
            })?;
        }
        Ok(Self {
            path,
            file: Mutex::new(file),
        })
    }

    /// Appends `line` with one write.
    pub(crate) fn append(&self, line: &SummaryLine) -> Result<(), EvalError> {
        let mut text = serde_json::to_string(line).map_err(|source| EvalError::Encode {
            what: "a summary line",
            source,
        })?;
        text.push('\n');
        let mut file = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        // One write per line: concurrent appenders (other shards on a shared folder) cannot
        // interleave inside it.
        file.write_all(text.as_bytes())
            .and_then(|()| file.flush())
            .map_err(|source| EvalError::Append {
                path: self.path.clone(),
                source,
            })
    }
}

/// Whether `file` is not empty and does not end with a newline.
fn ends_torn(file: &mut File) -> std::io::Result<bool> {
    use std::io::{Read, Seek, SeekFrom};
    let len = file.metadata()?.len();
    if len == 0 {
        return Ok(false);
    }
    file.seek(SeekFrom::Start(len - 1))?;
    let mut last = [0u8];
    file.read_exact(&mut last)?;
    Ok(last[0] != b'\n')
}
