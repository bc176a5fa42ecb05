//! The `imseg` command line: segment triangle meshes into parts with Laplace–Beltrami
//! eigenfunctions (de Goes, Goldenstein, Velho, "Intrinsic Mesh Segmentation").
//!
//! Only this crate prints, draws progress bars and decides exit codes:
//! 0 success, 1 runtime failure, 2 usage or input error.

mod cli;
mod commands;
mod failure;
mod load;
mod output;
mod parts_out;
mod progress;

use std::io::Write as _;
use std::process::ExitCode;

use clap::Parser;

use crate::failure::Failure;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    // Never `eprintln!`: it panics when stderr cannot be written (`2>/dev/full`); the exit code
    // still tells what happened then.
    let report = |text: String| {
        let _ = writeln!(std::io::stderr().lock(), "{text}");
    };
    match commands::run(cli) {
        Ok(()) | Err(Failure::StdoutClosed) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            report(format!("imseg: error: {e:#}"));
            ExitCode::from(2)
        }
        Err(Failure::Runtime(e)) => {
            report(format!("imseg: failed: {e:#}"));
            ExitCode::from(1)
        }
    }
}
