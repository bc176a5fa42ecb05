//! Running the `imseg` binary from the integration tests (included with `mod common;`).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A command for the binary under test.
pub fn imseg() -> Command {
    Command::new(env!("CARGO_BIN_EXE_imseg"))
}

/// The bundled default mesh.
pub fn cat() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/cat.obj")
}

/// Runs `cmd` to completion: (exit code, stdout, stderr).
pub fn run(cmd: &mut Command) -> (i32, String, String) {
    let Output {
        status,
        stdout,
        stderr,
    } = cmd.output().expect("imseg runs");
    (
        status.code().expect("exited, not killed"),
        String::from_utf8_lossy(&stdout).into_owned(),
        String::from_utf8_lossy(&stderr).into_owned(),
    )
}

/// Stdout parsed as the one JSON object it must be.
pub fn json(stdout: &str) -> serde_json::Value {
    serde_json::from_str(stdout.trim())
        .unwrap_or_else(|e| panic!("stdout is one JSON object ({e}): {stdout}"))
}
