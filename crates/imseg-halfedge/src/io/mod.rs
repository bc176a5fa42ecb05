//! Mesh readers and writers: OBJ, OFF, PLY (ASCII and binary), PSB `.seg` labels, `.gz`.
//!
//! - Readers take any [`BufRead`] ([`read_obj`], [`read_off`], [`read_ply`], [`read_seg`], or
//!   [`read`] with a [`Format`]) or a path ([`read_path`], [`read_seg_path`]), which picks the
//!   format from the extension (`.obj`, `.off`, `.ply`, each optionally followed by `.gz`,
//!   case-insensitive) and decompresses gzip transparently.
//! - Every reader streams (one pass, no whole-file buffer) and never trusts a header count for
//!   an allocation: capacities are capped by what the remaining bytes could hold, and from a
//!   path (size known) a count that cannot fit fails as [`ReadError::CountTooLarge`] before
//!   any reading. Errors say where: file, line, byte offset, face and index ([`ReadError`]).
//! - Positions keep the file's vertex order, including vertices no face uses; polygons are
//!   fan-triangulated `(v0, vi, vi+1)` in file order; nothing is welded or dropped (that is
//!   [`clean()`](crate::clean())'s job, which keeps the index maps).
//! - Writers ([`write_off`], [`write_obj`], [`write_ply`], [`write_seg`]) take any [`Write`] and
//!   return [`std::io::Error`]; [`write_atomically`] and [`write_path`] create files that either
//!   appear complete or not at all, and name the path in a [`WriteError`]; [`stage`] and
//!   [`Staged::commit`] do the same for a set of files that must appear together. Symbolic
//!   links are followed, and an existing destination that is not a regular file (a device, a
//!   FIFO) is written through instead of replaced.
//! - Text readers skip a UTF-8 byte-order mark and refuse lines longer than
//!   [`MAX_LINE_BYTES`] ([`ReadError::LineTooLong`]); only regular files get the size checks,
//!   pipes and FIFOs are streamed ([`read_stream`] reads standard input).
//!
//! ```
//! use imseg_halfedge::io::{read, write_off, Format};
//!
//! let text = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
//! let soup = read(text.as_bytes(), Format::Off)?;
//! assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3]]);
//! let mut out = Vec::new();
//! write_off(&mut out, &soup)?;
//! assert_eq!(read(&out[..], Format::Off)?, soup);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod atomic;
mod error;
mod glb;
mod inflate;
mod obj;
mod obj_attributes;
mod obj_groups;
mod off;
mod ply;
mod ply_write;
mod seg;
mod stl;
mod text;

use std::fs::File;
use std::io::{self, BufRead, BufReader, Write};
use std::path::Path;

pub use atomic::{Staged, stage, write_atomically};
pub use error::{ReadError, WriteError};
pub use glb::{CornerData, MAX_FACE_ID, write_glb};
pub use obj::{read_obj, write_obj};
pub use obj_attributes::{NO_INDEX, ObjAttributes, read_obj_attributes, write_obj_with_attributes};
pub use obj_groups::write_obj_groups;
pub use off::{read_off, write_off};
pub use ply::{PlyAttributes, read_ply, read_ply_attributes};
pub use ply_write::{PlyOptions, write_ply};
pub use seg::{read_seg, write_seg};
pub use stl::write_stl;
pub use text::MAX_LINE_BYTES;

use crate::TriangleSoup;

/// The mesh file formats this module reads and writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Wavefront OBJ (`v` and `f` statements).
    Obj,
    /// Geomview OFF.
    Off,
    /// Stanford PLY; read as ASCII or binary, written as binary little-endian.
    Ply,
    /// STL, binary or ASCII; written as binary. Its triangles share no vertices.
    Stl,
}

impl Format {
    /// The format named by the file extension (`.obj`, `.off`, `.ply`, optionally followed by
    /// `.gz`; case-insensitive), or `None`.
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Self> {
        let name = path.file_name()?.to_string_lossy().to_ascii_lowercase();
        let name = name.strip_suffix(".gz").unwrap_or(&name);
        let ext = name.rsplit_once('.')?.1;
        match ext {
            "obj" => Some(Self::Obj),
            "off" => Some(Self::Off),
            "ply" => Some(Self::Ply),
            "stl" => Some(Self::Stl),
            _ => None,
        }
    }
}

/// `--format obj|off|ply|stl` (the `clap` feature).
#[cfg(feature = "clap")]
impl clap::ValueEnum for Format {
    fn value_variants<'a>() -> &'a [Self] {
        &[Format::Obj, Format::Off, Format::Ply, Format::Stl]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let (name, help) = match self {
            Format::Obj => ("obj", "Wavefront OBJ"),
            Format::Off => ("off", "Geomview OFF"),
            Format::Ply => ("ply", "Stanford PLY (ASCII or binary)"),
            Format::Stl => (
                "stl",
                "STL (binary or ASCII; its vertices are always welded by position)",
            ),
        };
        Some(clap::builder::PossibleValue::new(name).help(help))
    }
}

/// Whether the file name ends in `.gz` (case-insensitive).
fn is_gz(path: &Path) -> bool {
    path.file_name()
        .is_some_and(|n| n.to_string_lossy().to_ascii_lowercase().ends_with(".gz"))
}

/// Reads a mesh in `format` from any buffered reader (see [`read_obj`], [`read_off`],
/// [`read_ply`]).
///
/// # Errors
/// As the reader for `format`.
pub fn read<R: BufRead>(reader: R, format: Format) -> Result<TriangleSoup, ReadError> {
    read_sized(reader, format, None).map(|r| r.soup)
}

/// A mesh as read, with the number of faces the file holds (polygons count once, before their
/// fan triangulation into [`TriangleSoup::triangles`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MeshFile {
    /// Positions and triangles.
    pub soup: TriangleSoup,
    /// Faces in the file: `f` statements (OBJ), the face count (OFF), face records plus strip
    /// triangles (PLY).
    pub faces: usize,
}

fn read_sized<R: BufRead>(
    reader: R,
    format: Format,
    size: Option<u64>,
) -> Result<MeshFile, ReadError> {
    let (soup, faces) = match format {
        Format::Obj => obj::read_obj_counted(reader),
        Format::Off => off::read_off_sized(reader, size),
        Format::Ply => ply::read_ply_sized(reader, size),
        Format::Stl => stl::read_stl_sized(reader, size),
    }?;
    Ok(MeshFile { soup, faces })
}

/// Opens `path` for reading, decompressing it if the name ends in `.gz`; returns the reader
/// and the data size when known (uncompressed regular files only: a FIFO, a character device
/// or a socket reports a size that is not its data's, so it is streamed like a pipe).
fn open(path: &Path) -> Result<(Box<dyn BufRead>, Option<u64>), ReadError> {
    let file = File::open(path)?;
    let meta = file.metadata()?;
    let size = meta.is_file().then_some(meta.len());
    let reader = BufReader::with_capacity(1 << 16, file);
    if is_gz(path) {
        Ok((gunzip(reader, true)?, None))
    } else {
        Ok((Box::new(reader), size))
    }
}

/// The inflated data of `reader` if it starts with the gzip magic; otherwise `reader` itself,
/// or [`ReadError::NotGzip`] when `required`.
fn gunzip<R: BufRead + Send + 'static>(
    mut reader: R,
    required: bool,
) -> Result<Box<dyn BufRead>, ReadError> {
    // Peek at the magic without consuming it (a pipe may deliver fewer bytes per fill).
    let head = reader.fill_buf()?;
    let gzip = head.starts_with(&[0x1f, 0x8b]);
    if !gzip {
        if required {
            return Err(ReadError::NotGzip {
                first: head.iter().take(2).copied().collect(),
            });
        }
        return Ok(Box::new(reader));
    }
    // Inflated on a thread of its own while the caller parses (`inflate`).
    let decoder = flate2::bufread::MultiGzDecoder::new(reader);
    Ok(Box::new(inflate::ThreadedReader::new(decoder)?))
}

/// Reads a mesh in `format` from a stream of unknown size (standard input, a pipe), inflating
/// it first if it starts with the gzip magic bytes.
///
/// # Errors
/// As the reader for `format`; [`ReadError::Io`] for a corrupt gzip stream.
pub fn read_stream<R: BufRead + Send + 'static>(
    reader: R,
    format: Format,
) -> Result<MeshFile, ReadError> {
    read_sized(gunzip(reader, false)?, format, None)
}

/// Reads the mesh at `path`, choosing the format from the extension (see [`Format::from_path`])
/// and decompressing `.gz`.
///
/// # Errors
/// [`ReadError::InFile`] naming `path` around: [`ReadError::UnsupportedFormat`] for an unknown
/// extension, [`ReadError::Io`] if it cannot be opened, [`ReadError::NotGzip`] for a `.gz`
/// name without gzip data, or any error of the format's reader.
pub fn read_path(path: &Path) -> Result<TriangleSoup, ReadError> {
    read_path_as(path, None).map(|r| r.soup)
}

/// [`read_path`] in `format` when given (whatever the extension; `.gz` still decompresses),
/// else in the format of the extension; with the file's face count.
///
/// # Errors
/// As [`read_path`].
pub fn read_path_as(path: &Path, format: Option<Format>) -> Result<MeshFile, ReadError> {
    let inner = || {
        let format = format.or_else(|| Format::from_path(path)).ok_or_else(|| {
            ReadError::UnsupportedFormat {
                name: path
                    .file_name()
                    .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
            }
        })?;
        let (reader, size) = open(path)?;
        read_sized(reader, format, size)
    };
    inner().map_err(|e| e.in_file(path))
}

/// The texture coordinates, normals and materials of the OBJ file at `path` (optionally
/// `.gz`), see [`read_obj_attributes`].
///
/// # Errors
/// As [`read_obj_attributes`], wrapped in [`ReadError::InFile`] naming `path`.
pub fn read_obj_attributes_path(path: &Path) -> Result<ObjAttributes, ReadError> {
    let inner = || {
        let (reader, _) = open(path)?;
        read_obj_attributes(reader)
    };
    inner().map_err(|e| e.in_file(path))
}

/// The per-vertex colours, normals and texture coordinates of the PLY file at `path`
/// (optionally `.gz`), see [`read_ply_attributes`].
///
/// # Errors
/// As [`read_ply_attributes`], wrapped in [`ReadError::InFile`] naming `path`.
pub fn read_ply_attributes_path(path: &Path) -> Result<PlyAttributes, ReadError> {
    let inner = || {
        let (reader, _) = open(path)?;
        read_ply_attributes(reader)
    };
    inner().map_err(|e| e.in_file(path))
}

/// Reads a PSB `.seg` label file (optionally `.gz`), see [`read_seg`].
///
/// # Errors
/// As [`read_seg`], wrapped in [`ReadError::InFile`] naming `path`.
pub fn read_seg_path(path: &Path) -> Result<Vec<u32>, ReadError> {
    let inner = || {
        let (reader, _) = open(path)?;
        read_seg(reader)
    };
    inner().map_err(|e| e.in_file(path))
}

/// Writes `soup` in `format` (PLY as binary little-endian without extra properties).
///
/// # Errors
/// Whatever the writer reports.
pub fn write<W: Write>(writer: W, soup: &TriangleSoup, format: Format) -> io::Result<()> {
    match format {
        Format::Obj => write_obj(writer, soup),
        Format::Off => write_off(writer, soup),
        Format::Ply => write_ply(writer, soup, &PlyOptions::default()),
        Format::Stl => write_stl(writer, soup),
    }
}

/// Writes `soup` to `path` atomically (see [`write_atomically`]) in the format of its
/// extension, gzip-compressed if the name ends in `.gz`.
///
/// # Errors
/// [`WriteError::UnsupportedFormat`] for an unknown extension, [`WriteError::Io`] otherwise.
pub fn write_path(path: &Path, soup: &TriangleSoup) -> Result<(), WriteError> {
    let format = Format::from_path(path).ok_or_else(|| WriteError::UnsupportedFormat {
        name: path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
    })?;
    write_atomically(path, |w| {
        if is_gz(path) {
            let mut gz = flate2::write::GzEncoder::new(w, flate2::Compression::default());
            write(&mut gz, soup, format)?;
            gz.finish()?.flush()
        } else {
            write(w, soup, format)
        }
    })
}

/// Writes PSB labels to `path` atomically, one per line (see [`write_seg`]).
///
/// # Errors
/// [`WriteError::Io`] naming `path`.
pub fn write_seg_path(path: &Path, labels: &[u32]) -> Result<(), WriteError> {
    write_atomically(path, |w| write_seg(w, labels))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        let f = |p: &str| Format::from_path(Path::new(p));
        assert_eq!(f("a/b.OBJ"), Some(Format::Obj));
        assert_eq!(f("b.off.gz"), Some(Format::Off));
        assert_eq!(f("b.ply"), Some(Format::Ply));
        assert_eq!(f("b.STL"), Some(Format::Stl));
        assert_eq!(f("b.3ds"), None);
        assert_eq!(f("off"), None);
        assert_eq!(f("b.gz"), None);
    }
}
