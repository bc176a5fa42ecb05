//! Writing a file so that it either appears complete or not at all, and never replacing what is
//! not a regular file.
//!
//! - The destination is resolved first: a symbolic link is followed (to its final target, which
//!   may not exist yet), so the link stays a link and the file it points to is written.
//! - A destination that exists and is not a regular file (a character device such as a null or
//!   full device, a FIFO, a socket) is written *through*: opened and written in place, never
//!   replaced. Its write errors ("No space left on device") are reported like any other.
//! - Anything else goes to a temporary file in the (resolved) destination's folder (same file
//!   system, so the final `rename` is atomic on POSIX and replaces an existing file on Windows
//!   too), which is flushed, synced and renamed over the destination. On any failure the
//!   temporary file is removed and the destination is untouched.
//!
//! [`Staged`] splits this in two so that a set of outputs can be all or nothing: every output
//! is [`stage`]d (written to its temporary file, or kept in memory for a destination that is
//! not a regular file), and only when all of them succeeded are they
//! [`commit`](Staged::commit)ted. A `Staged` dropped without a commit removes its temporary file.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::WriteError;

/// Distinguishes temporary files of concurrent writers within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Symbolic links followed before giving up (as the kernel's `ELOOP` limit).
const MAX_LINKS: usize = 40;

/// Creates `path` atomically from what `write` produces (buffered); see the module notes for
/// symbolic links and destinations that are not regular files.
///
/// # Errors
/// [`WriteError::Io`] naming `path` if the folder is not writable, `write` fails, or the
/// rename fails; no file is left behind in that case.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), WriteError> {
    stage(path, write)?.commit()
}

/// One output written but not yet in place: a temporary file next to the destination, or the
/// bytes for a destination that is not a regular file.
#[derive(Debug)]
#[must_use = "a staged output appears only when committed"]
pub struct Staged {
    /// The path as given (for messages).
    path: PathBuf,
    /// The destination after following symbolic links.
    target: PathBuf,
    how: How,
}

#[derive(Debug)]
enum How {
    /// A temporary file to rename over `target`; `None` once renamed or removed.
    Rename(Option<PathBuf>),
    /// The bytes to write through to `target`, which exists and is not a regular file.
    Through(Vec<u8>),
}

/// Writes what `write` produces for `path`, without putting it in place yet (see [`Staged`]).
///
/// # Errors
/// [`WriteError::Io`] naming `path` if the temporary file cannot be created or written; the
/// temporary file is removed then.
pub fn stage(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<Staged, WriteError> {
    let fail = |error: io::Error| WriteError::Io {
        path: path.to_path_buf(),
        error,
    };
    let target = resolve(path).map_err(fail)?;
    if let Ok(meta) = fs::metadata(&target) {
        if meta.is_dir() {
            return Err(fail(io::Error::new(
                io::ErrorKind::IsADirectory,
                "it is a folder",
            )));
        }
        if !meta.is_file() {
            let mut bytes = Vec::new();
            write(&mut bytes).map_err(fail)?;
            return Ok(Staged {
                path: path.to_path_buf(),
                target,
                how: How::Through(bytes),
            });
        }
    }
    let (tmp, file) = create_temporary(&target).map_err(fail)?;
    let mut staged = Staged {
        path: path.to_path_buf(),
        target,
        how: How::Rename(Some(tmp)),
    };
    let result = (|| {
        let mut w = BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(io::IntoInnerError::into_error)?;
        file.sync_all()
    })();
    match result {
        Ok(()) => Ok(staged),
        Err(e) => {
            staged.discard();
            Err(fail(e))
        }
    }
}

impl Staged {
    /// The path the output was asked for.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file that will be written: the path with symbolic links followed.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Whether the destination is not a regular file and is written through on commit (then a
    /// failure of the commit cannot be undone by the caller's other outputs).
    #[must_use]
    pub fn writes_through(&self) -> bool {
        matches!(self.how, How::Through(_))
    }

    /// Puts the output in place: renames the temporary file over the destination, or writes
    /// the bytes through to it.
    ///
    /// # Errors
    /// [`WriteError::Io`] naming the path; a temporary file is removed then.
    pub fn commit(mut self) -> Result<(), WriteError> {
        let result = match &mut self.how {
            How::Rename(tmp) => match tmp.take() {
                Some(t) => fs::rename(&t, &self.target).inspect_err(|_| {
                    // Best effort: the rename error is the one worth reporting.
                    let _ = fs::remove_file(&t);
                }),
                None => Ok(()),
            },
            How::Through(bytes) => write_through(&self.target, bytes),
        };
        result.map_err(|error| WriteError::Io {
            path: self.path.clone(),
            error,
        })
    }

    /// Removes the temporary file (nothing happens to the destination).
    pub fn discard(&mut self) {
        if let How::Rename(tmp) = &mut self.how {
            if let Some(t) = tmp.take() {
                let _ = fs::remove_file(t);
            }
        }
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        self.discard();
    }
}

/// Opens the existing non-regular file `target` for writing (never creating or truncating a
/// regular file in its place) and writes `bytes`.
fn write_through(target: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = OpenOptions::new().write(true).open(target)?;
    file.write_all(bytes)?;
    file.flush()
}

/// `path` with symbolic links followed, the last component included, even when the final
/// target does not exist yet (a dangling link names the file to create).
fn resolve(path: &Path) -> io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = fs::read_link(&current)?;
                current = if link.is_absolute() {
                    link
                } else {
                    match current.parent() {
                        Some(p) => p.join(link),
                        None => link,
                    }
                };
            }
            _ => return Ok(current),
        }
    }
    Err(io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links to follow"
    )))
}

/// Opens a new, unique `.<name>.<pid>.<n>.tmp` next to `path`.
fn create_temporary(path: &Path) -> io::Result<(PathBuf, File)> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(io::ErrorKind::InvalidInput, "output path has no file name")
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".{}.{n}.tmp", std::process::id()));
        let tmp = dir.join(tmp_name);
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
}
