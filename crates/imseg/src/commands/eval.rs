//! `imseg eval` (being written by the evaluation helper).

use crate::cli::EvalArgs;
use crate::failure::{CmdResult, Failure};

/// Runs `imseg eval`.
pub fn run(_args: &EvalArgs) -> CmdResult {
    Err(Failure::Runtime(anyhow::anyhow!("imseg eval is being written")))
}
