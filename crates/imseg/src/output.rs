//! Output files: never over an input, never two outputs on one file, never a folder, and all
//! of a command's outputs or none.
//!
//! A command checks every output path before any work ([`Guard::check`]), then [`Guard::write`]s
//! each output: the data goes to a temporary file next to the (symlink-resolved) destination, or
//! is held in memory for a destination that exists and is not a regular file (a device, a
//! FIFO), which is written through and never replaced. Nothing is in place until
//! [`Guard::commit`]: it writes the through-destinations first, then renames the temporary
//! files. When any output fails, the temporary files of all of them are removed (also when the
//! guard is dropped without a commit), so a command that fails leaves none of its outputs.

use std::cell::RefCell;
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

use imseg_halfedge::io::{Staged, WriteError};

use crate::failure::{CmdResult, Failure, input};

/// An output path claimed by this command.
#[derive(Debug)]
struct Claim {
    /// Canonical form, for comparing spellings.
    canonical: PathBuf,
    /// As given, for messages.
    shown: PathBuf,
    /// Whether it was written already.
    written: bool,
}

/// The inputs of the current command (never overwritten) and its outputs.
#[derive(Debug, Default)]
pub struct Guard {
    inputs: Vec<PathBuf>,
    claims: RefCell<Vec<Claim>>,
    staged: RefCell<Vec<Staged>>,
}

impl Guard {
    /// Protects `inputs` from being used as outputs.
    pub fn new(inputs: &[&Path]) -> Self {
        Self {
            inputs: inputs.iter().map(|p| canonical(p)).collect(),
            ..Self::default()
        }
    }

    /// Checks an output path before any work is done: not an input, not a folder, its folder
    /// exists, and no other output of this command names the same file (in any spelling).
    pub fn check(&self, out: &Path) -> CmdResult<()> {
        let c = self.check_target(out)?;
        let mut claims = self.claims.borrow_mut();
        if let Some(other) = claims.iter().find(|k| k.canonical == c) {
            return Err(same_file(out, &other.shown));
        }
        claims.push(Claim {
            canonical: c,
            shown: out.to_path_buf(),
            written: false,
        });
        Ok(())
    }

    /// The canonical path of `out` if it may be written.
    fn check_target(&self, out: &Path) -> CmdResult<PathBuf> {
        let c = canonical(out);
        if self.inputs.contains(&c) {
            return Err(input(format!(
                "refusing to write {}: it is an input of this command",
                out.display()
            )));
        }
        if out.is_dir() {
            return Err(input(format!(
                "cannot write {}: it is a folder",
                out.display()
            )));
        }
        let parent = match out.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if !parent.is_dir() {
            return Err(input(format!(
                "cannot write {}: folder {} does not exist",
                out.display(),
                parent.display()
            )));
        }
        Ok(c)
    }

    /// Writes `out` (checked as by [`Guard::check`]) to its temporary file; it appears with
    /// [`Guard::commit`].
    pub fn write(
        &self,
        out: &Path,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> CmdResult<()> {
        let c = self.check_target(out)?;
        {
            let mut claims = self.claims.borrow_mut();
            match claims.iter_mut().find(|k| k.canonical == c) {
                Some(k) if k.written => return Err(same_file(out, &k.shown)),
                Some(k) => k.written = true,
                None => claims.push(Claim {
                    canonical: c,
                    shown: out.to_path_buf(),
                    written: true,
                }),
            }
        }
        let staged = imseg_halfedge::io::stage(out, write).map_err(write_failure)?;
        self.staged.borrow_mut().push(staged);
        Ok(())
    }

    /// The outputs written so far, not yet in place, for a caller that commits them with its
    /// own (a batch puts a model's `--parts` files in place between its `.seg` and its
    /// `.json`).
    pub fn into_staged(self) -> Vec<Staged> {
        self.staged.into_inner()
    }

    /// Puts every output written so far in place: destinations that are not regular files
    /// first (written through; they cannot be taken back), then the renames. On the first
    /// failure the remaining temporary files are removed.
    pub fn commit(&self) -> CmdResult<()> {
        let mut staged = std::mem::take(&mut *self.staged.borrow_mut());
        staged.sort_by_key(|s| !s.writes_through());
        // Dropping what is left of the iterator on an error removes those temporaries.
        for s in staged {
            s.commit().map_err(write_failure)?;
        }
        Ok(())
    }
}

/// Two outputs of one command naming one file.
fn same_file(out: &Path, other: &Path) -> Failure {
    if out == other {
        input(format!(
            "refusing to write {}: two outputs of this command name it",
            out.display()
        ))
    } else {
        input(format!(
            "refusing to write {}: it is the same file as {}, another output of this command",
            out.display(),
            other.display()
        ))
    }
}

/// A write failure: the path's fault (cannot be created there) is an input error, anything
/// else (a full disk or device, an I/O error) a runtime failure. The message already names the
/// path once.
fn write_failure(e: WriteError) -> Failure {
    let user = match &e {
        WriteError::Io { error, .. } => matches!(
            error.kind(),
            ErrorKind::NotFound
                | ErrorKind::PermissionDenied
                | ErrorKind::IsADirectory
                | ErrorKind::NotADirectory
                | ErrorKind::InvalidInput
                | ErrorKind::ReadOnlyFilesystem
        ),
        _ => true,
    };
    if user {
        Failure::Input(e.into())
    } else {
        Failure::Runtime(e.into())
    }
}

/// The canonical form of a path that may not exist yet (its folder is canonicalized).
fn canonical(p: &Path) -> PathBuf {
    if let Ok(c) = p.canonicalize() {
        return c;
    }
    match (p.parent(), p.file_name()) {
        (Some(parent), Some(name)) => {
            let parent = if parent.as_os_str().is_empty() {
                Path::new(".")
            } else {
                parent
            };
            parent
                .canonicalize()
                .map(|c| c.join(name))
                .unwrap_or_else(|_| p.to_path_buf())
        }
        _ => p.to_path_buf(),
    }
}
