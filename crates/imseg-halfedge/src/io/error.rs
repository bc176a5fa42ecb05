//! Errors of the mesh readers and writers.
//!
//! Every [`ReadError`] says *where*: the file (when read from a path, through
//! [`ReadError::InFile`]), the line for text formats, the byte offset for binary PLY, and the
//! face and index for bad indices. Display strings are self-contained (they already contain
//! the inner message), so the errors expose no `source()` chain to walk: print them with `{}`.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

/// Why a mesh or label file could not be read.
///
/// Faces and vertices are numbered from 0 in file order (an OBJ or OFF polygon counts as one
/// face before triangulation; for a PLY `tristrips` element the "face" is the strip entry).
/// Lines are numbered from 1.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// An error inside a named file; [`read_path`](crate::io::read_path) wraps every error so.
    #[error("{}: {inner}", path.display())]
    InFile {
        /// The file being read.
        path: PathBuf,
        /// What went wrong in it.
        inner: Box<ReadError>,
    },
    /// The operating system failed to open or read the data (also: corrupt gzip streams).
    #[error("cannot read: {error}")]
    Io {
        /// The underlying error.
        error: io::Error,
    },
    /// A malformed line in a text format (non-numeric token, missing value, ...).
    #[error("line {line}: {message}")]
    Syntax {
        /// 1-based line number.
        line: usize,
        /// What was expected and what was found.
        message: String,
    },
    /// A line longer than the readers accept ([`MAX_LINE_BYTES`](crate::io::MAX_LINE_BYTES));
    /// found after buffering at most that many bytes of it.
    #[error(
        "line {line} is longer than {max} bytes (the longest line a text mesh or label file may have)"
    )]
    LineTooLong {
        /// 1-based line number.
        line: usize,
        /// The limit in bytes.
        max: usize,
    },
    /// A malformed header (OFF magic or count line, PLY header).
    #[error("line {line}: bad header: {message}")]
    Header {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A face refers to a vertex that does not exist.
    #[error("vertex index {index} out of range in face {face}{}", Where(*line, *n_vertices))]
    IndexOutOfRange {
        /// 0-based face number in file order.
        face: usize,
        /// The index as written in the file (1-based and possibly negative for OBJ).
        index: i64,
        /// Number of vertices the index had to fall within.
        n_vertices: usize,
        /// 1-based line number for text formats, `None` for binary PLY.
        line: Option<usize>,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("non-finite coordinate in vertex {vertex}{}", Where(*line, usize::MAX))]
    NonFinite {
        /// 0-based vertex number.
        vertex: usize,
        /// 1-based line number for text formats, `None` for binary PLY.
        line: Option<usize>,
    },
    /// The data ends before the number of elements the header announced.
    #[error("file ends after {found} of {expected} {what}{}", AtOffset(*offset))]
    Truncated {
        /// Which elements: `"vertices"`, `"faces"`, `"tristrips"`, ...
        what: String,
        /// How many the header announced.
        expected: u64,
        /// How many were read completely.
        found: u64,
        /// Byte offset of the end of the data, for binary PLY.
        offset: Option<u64>,
    },
    /// A header count is larger than the data could possibly hold (or than `u32` indices allow).
    /// Checked before allocating anything for it.
    #[error("header claims {count} {what} but at most {max} are possible")]
    CountTooLarge {
        /// Which elements.
        what: String,
        /// The count in the header.
        count: u64,
        /// The most the remaining bytes (or `u32` indices) allow.
        max: u64,
    },
    /// A face with fewer than three vertices.
    #[error("face {face} has {arity} vertices{}; a face needs at least 3", Where(*line, usize::MAX))]
    BadFace {
        /// 0-based face number.
        face: usize,
        /// Its number of vertices (0, 1 or 2; for PLY a negative list count reads as 0).
        arity: usize,
        /// 1-based line number for text formats, `None` for binary PLY.
        line: Option<usize>,
    },
    /// A malformed record in binary PLY data.
    #[error("{element} {index} at byte offset {offset}: {message}")]
    Binary {
        /// The PLY element name (`vertex`, `face`, ...).
        element: String,
        /// 0-based record number within the element.
        index: u64,
        /// Byte offset of the record's start from the beginning of the file.
        offset: u64,
        /// What is wrong.
        message: String,
    },
    /// The file name does not end in a known mesh extension.
    #[error(
        "unsupported mesh format {name:?}: expected .obj, .off or .ply, optionally followed by .gz"
    )]
    UnsupportedFormat {
        /// The file name (or extension) that was not recognised.
        name: String,
    },
    /// The name ends in `.gz` but the data does not start with the gzip magic bytes.
    #[error("name ends in .gz but the data is not gzip (first bytes {first:02x?})")]
    NotGzip {
        /// Up to the first two bytes of the data.
        first: Vec<u8>,
    },
}

impl ReadError {
    /// The file the error occurred in, if it was read from a path.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        match self {
            Self::InFile { path, .. } => Some(path),
            _ => None,
        }
    }

    /// The error itself with any [`ReadError::InFile`] wrapper removed (for matching on the kind).
    #[must_use]
    pub fn kind(&self) -> &ReadError {
        match self {
            Self::InFile { inner, .. } => inner.kind(),
            other => other,
        }
    }

    /// Wraps `self` with the file it came from (never twice).
    #[must_use]
    pub fn in_file(self, path: &Path) -> Self {
        match self {
            Self::InFile { .. } => self,
            other => Self::InFile {
                path: path.to_path_buf(),
                inner: Box::new(other),
            },
        }
    }
}

impl From<io::Error> for ReadError {
    fn from(error: io::Error) -> Self {
        Self::Io { error }
    }
}

/// Why a mesh or label file could not be written.
///
/// The stream writers ([`write_off`](crate::io::write_off) etc.) return plain
/// [`std::io::Error`] (a [`PlyOptions`](crate::io::PlyOptions) array of the wrong length gives
/// [`io::ErrorKind::InvalidInput`] naming the array); the path-level functions
/// ([`write_atomically`](crate::io::write_atomically), [`write_path`](crate::io::write_path))
/// add the path here.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// Creating, writing or renaming the file failed. Nothing is left at `path` in that case.
    #[error("cannot write {}: {error}", path.display())]
    Io {
        /// The destination file.
        path: PathBuf,
        /// The underlying error.
        error: io::Error,
    },
    /// The file name does not end in a known mesh extension.
    #[error(
        "unsupported mesh format {name:?}: expected .obj, .off or .ply, optionally followed by .gz"
    )]
    UnsupportedFormat {
        /// The file name that was not recognised.
        name: String,
    },
}

/// Formats " (line N)" or, without a line, " (of N vertices)" when a count is given.
struct Where(Option<usize>, usize);

impl fmt::Display for Where {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.0, self.1) {
            (Some(line), _) => write!(f, " (line {line})"),
            (None, usize::MAX) => Ok(()),
            (None, n) => write!(f, " ({n} vertices)"),
        }
    }
}

/// Formats " at byte offset N" when known.
struct AtOffset(Option<u64>);

impl fmt::Display for AtOffset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(offset) => write!(f, " at byte offset {offset}"),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_message_matches_the_issue() {
        let e = ReadError::IndexOutOfRange {
            face: 17,
            index: 9001,
            n_vertices: 9000,
            line: Some(9020),
        };
        assert_eq!(
            e.to_string(),
            "vertex index 9001 out of range in face 17 (line 9020)"
        );
        let wrapped = e.in_file(Path::new("a/b.off"));
        assert_eq!(
            wrapped.to_string(),
            "a/b.off: vertex index 9001 out of range in face 17 (line 9020)"
        );
        assert!(matches!(
            wrapped.kind(),
            ReadError::IndexOutOfRange { face: 17, .. }
        ));
        assert_eq!(wrapped.path(), Some(Path::new("a/b.off")));
    }

    #[test]
    fn binary_positions_say_vertices_or_offset() {
        let e = ReadError::IndexOutOfRange {
            face: 2,
            index: 7,
            n_vertices: 4,
            line: None,
        };
        assert_eq!(
            e.to_string(),
            "vertex index 7 out of range in face 2 (4 vertices)"
        );
        let t = ReadError::Truncated {
            what: "faces".into(),
            expected: 10,
            found: 3,
            offset: Some(120),
        };
        assert_eq!(
            t.to_string(),
            "file ends after 3 of 10 faces at byte offset 120"
        );
    }
}
