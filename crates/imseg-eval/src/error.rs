//! The error type of `imseg-eval`.
//!
//! Every variant names what it is about: the input and element of a metric (face `f3`, vertex
//! `v12`), the file and line of a label file or summary, the folder of a batch.

use std::io;
use std::path::PathBuf;

use imseg_halfedge::io::ReadError;
use imseg_segment::SegmentError;

use crate::Shard;

/// Why scoring, reading labels, or a batch failed.
///
/// Three groups: the inputs of the metrics and the matching; label files; the folders,
/// shards, locks and summaries of a batch. Failures of single models of a batch are not
/// errors: they are recorded in the model's summary line. [`EvalError::is_input_error`] tells
/// the caller's input from a failure of the machine.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EvalError {
    /// An input that must hold at least one element was empty.
    #[error("{what} is empty")]
    Empty {
        /// Which input was empty.
        what: &'static str,
    },
    /// A NaN or infinite input value.
    #[error("non-finite value in {what} at index {index}")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Index of the value in that input.
        index: usize,
    },
    /// A matching weight that is negative or not finite.
    #[error("weight of element {index} is {value}; weights must be positive and finite")]
    InvalidWeight {
        /// Element index.
        index: usize,
        /// The offending weight.
        value: f64,
    },
    /// Two inputs that must have matching lengths do not.
    #[error("{what}: expected length {expected}, got {actual}")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        actual: usize,
    },
    /// A triangle refers to a vertex beyond the vertex arrays.
    #[error("face f{face} refers to vertex v{vertex}, but there are only {n_vertices} vertices")]
    VertexOutOfRange {
        /// Face index.
        face: usize,
        /// Offending vertex index.
        vertex: u32,
        /// Number of vertices available.
        n_vertices: usize,
    },
    /// The mesh (or the matching's weights) has zero total area, so area-weighted metrics
    /// are undefined.
    #[error("the mesh has zero total area")]
    ZeroArea,
    /// The component split of a prediction failed (imseg-segment's
    /// `labels::split_edge_connected`).
    #[error(transparent)]
    Segment(#[from] SegmentError),

    /// A label file (`.seg`) could not be read; the reader's message names the file and line.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A label file with another number of labels than the mesh has faces.
    #[error("{}: {labels} labels, but {} has {}", path.display(), mesh.display(), faces_needed(*triangles, *file_faces))]
    LabelCount {
        /// The label file.
        path: PathBuf,
        /// Labels in it.
        labels: usize,
        /// The mesh file.
        mesh: PathBuf,
        /// Triangles of the mesh as read.
        triangles: usize,
        /// Faces in the mesh file (fewer than `triangles` when it has polygons).
        file_faces: usize,
    },

    /// The folder of a batch is not a folder.
    #[error("{} is not a folder", path.display())]
    NotAFolder {
        /// The path given.
        path: PathBuf,
    },
    /// A folder that cannot be listed.
    #[error("cannot list {}", dir.display())]
    ListFolder {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// Two mesh files of a batch with the same name (`a.off`, `a.obj`): they would write the
    /// same outputs.
    #[error("{} and {} would both write {name}.seg: rename one", first.display(), second.display())]
    SameName {
        /// The first file.
        first: PathBuf,
        /// The second file.
        second: PathBuf,
        /// Their model name.
        name: String,
    },
    /// A batch folder without a mesh file.
    #[error("no mesh files (.obj, .off, .ply, .stl, optionally .gz) in {}", dir.display())]
    NoMeshes {
        /// The folder searched.
        dir: PathBuf,
    },
    /// A shard that is not `i/n` with 0 ≤ i < n.
    #[error("--shard takes i/n with 0 <= i < n (0-based shard index), not `{text}`")]
    BadShard {
        /// The text given.
        text: String,
    },
    /// The output folder cannot be created.
    #[error("cannot create folder {}", dir.display())]
    CreateFolder {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// Another running process holds the lock of this shard of the output folder.
    #[error(
        "another imseg batch{} is running shard {shard} into {} (lock file {}); wait for it to \
         finish, or remove the lock file if that process is gone",
        pid.map_or_else(String::new, |p| format!(" (pid {p})")),
        out.display(),
        lock.display()
    )]
    ShardBusy {
        /// The shard.
        shard: Shard,
        /// The output folder.
        out: PathBuf,
        /// The lock file.
        lock: PathBuf,
        /// The holder's process id, when readable.
        pid: Option<u32>,
    },
    /// A lock file cannot be created.
    #[error("cannot create lock file {}", path.display())]
    CreateLock {
        /// The lock file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// A model of the output folder was made with other settings.
    #[error(
        "{} was made with other settings ({was}, now {now}); use a fresh --out folder to \
         compare settings",
        file.display()
    )]
    OtherSettings {
        /// The model's report.
        file: PathBuf,
        /// The settings it was made with.
        was: String,
        /// The settings of this run.
        now: String,
    },
    /// The summary of an output folder cannot be opened for appending.
    #[error("cannot open {} for appending", path.display())]
    OpenForAppending {
        /// The summary file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// The end of the summary cannot be read (to end a torn line).
    #[error("cannot read {}", path.display())]
    CheckSummary {
        /// The summary file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// A summary line cannot be appended.
    #[error("cannot append to {}", path.display())]
    Append {
        /// The summary file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// A record cannot be encoded as JSON.
    #[error("cannot encode {what}")]
    Encode {
        /// What.
        what: &'static str,
        /// Why.
        source: serde_json::Error,
    },
    /// A summary to merge cannot be opened.
    #[error("cannot open {}", path.display())]
    OpenSummary {
        /// The summary file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// A summary to merge cannot be read.
    #[error("cannot read {}", path.display())]
    ReadSummary {
        /// The summary file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// A complete line of a summary that is not a summary line.
    #[error("{}: line {line}: not a summary line", path.display())]
    NotASummaryLine {
        /// The summary file.
        path: PathBuf,
        /// Its 1-based line.
        line: usize,
        /// Why.
        source: serde_json::Error,
    },
}

impl EvalError {
    /// Whether the error is the caller's input (a bad label list, file, folder or setting)
    /// rather than a failure while writing a batch's summary (a full disk) or encoding it.
    #[must_use]
    pub fn is_input_error(&self) -> bool {
        !matches!(
            self,
            EvalError::CheckSummary { .. } | EvalError::Append { .. } | EvalError::Encode { .. }
        )
    }
}

/// What a label file must match: "N faces (...)" or, for a file with polygons, its faces and
/// its triangles.
fn faces_needed(triangles: usize, file_faces: usize) -> String {
    if file_faces == triangles {
        format!("{triangles} faces (one label per face of the file is needed)")
    } else {
        format!(
            "{file_faces} faces in the file, {triangles} triangles once its polygons are split \
             (one label per triangle is needed)"
        )
    }
}
