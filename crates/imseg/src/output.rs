//! Output files: never over the input, always through a temporary file and a rename.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::failure::{CmdResult, Failure, input};

/// Paths that must not be overwritten (the inputs of the current command).
#[derive(Debug, Default)]
pub struct Guard {
    inputs: Vec<PathBuf>,
}

impl Guard {
    /// Protects `inputs` from being used as outputs.
    pub fn new(inputs: &[&Path]) -> Self {
        Self {
            inputs: inputs.iter().map(|p| canonical(p)).collect(),
        }
    }

    /// Checks an output path before any work is done: not an input, and its folder exists.
    pub fn check(&self, out: &Path) -> CmdResult<()> {
        let c = canonical(out);
        if self.inputs.contains(&c) {
            return Err(input(format!(
                "refusing to write {}: it is an input of this command",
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
        Ok(())
    }

    /// Writes `out` atomically (temporary file in the same folder, then rename).
    pub fn write(
        &self,
        out: &Path,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> CmdResult<()> {
        self.check(out)?;
        imseg_halfedge::io::write_atomically(out, write).map_err(|e| {
            Failure::Input(anyhow::Error::new(e).context(format!("cannot write {}", out.display())))
        })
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
