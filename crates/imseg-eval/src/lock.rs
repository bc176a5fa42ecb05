//! Lock files: a file created exclusively (`O_EXCL`) that holds the pid of its holder and is
//! removed when the holder's [`Lock`] is dropped. A batch takes one per shard of an output
//! folder and one per model it segments, so that processes sharing a folder never run the same
//! shard, nor segment the same model.
//!
//! A lock left by a process that is gone (killed with `SIGKILL`, a crashed machine) is stale:
//! on Linux the holder's pid is looked up in `/proc`, and a lock whose holder does not run is
//! taken over. Elsewhere, or when the pid cannot be read, a lock counts as held.

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// A held lock file; released (removed) on drop.
#[derive(Debug)]
pub(crate) struct Lock {
    path: PathBuf,
}

/// Why a lock could not be taken.
#[derive(Debug)]
pub(crate) enum Refused {
    /// Another running process holds it (its pid, when readable).
    Held(Option<u32>),
    /// The lock file could not be created or read.
    Io(io::Error),
}

impl Lock {
    /// Takes the lock file `path`, taking over a stale one.
    pub(crate) fn acquire(path: &Path) -> Result<Self, Refused> {
        // Two rounds: the second after removing a stale lock (another process may win it).
        for _ in 0..2 {
            match OpenOptions::new().write(true).create_new(true).open(path) {
                Ok(mut file) => {
                    let lock = Self {
                        path: path.to_path_buf(),
                    };
                    writeln!(file, "{}", std::process::id()).map_err(Refused::Io)?;
                    return Ok(lock);
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    let holder = holder(path);
                    if holder.is_some_and(|pid| !running(pid)) {
                        // Stale: its holder is gone. Removing it races only with other
                        // processes doing the same; `create_new` decides who gets it.
                        match fs::remove_file(path) {
                            Ok(()) => continue,
                            Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
                            Err(e) => return Err(Refused::Io(e)),
                        }
                    }
                    return Err(Refused::Held(holder));
                }
                Err(e) => return Err(Refused::Io(e)),
            }
        }
        Err(Refused::Held(holder(path)))
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

/// The pid written in a lock file (None while it is being written, or if unreadable).
fn holder(path: &Path) -> Option<u32> {
    fs::read_to_string(path).ok()?.trim().parse().ok()
}

/// Whether process `pid` runs (Linux: `/proc/<pid>` exists; elsewhere always assumed).
fn running(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return true;
    }
    proc.join(pid.to_string()).exists()
}
