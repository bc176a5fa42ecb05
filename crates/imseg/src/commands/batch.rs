//! `imseg batch` and `imseg batch-report` (being written by the evaluation helper).

use crate::cli::{BatchArgs, BatchReportArgs};
use crate::failure::{CmdResult, Failure};

/// Runs `imseg batch`.
pub fn run(_args: &BatchArgs) -> CmdResult {
    Err(Failure::Runtime(anyhow::anyhow!("imseg batch is being written")))
}

/// Runs `imseg batch-report`.
pub fn report(_args: &BatchReportArgs) -> CmdResult {
    Err(Failure::Runtime(anyhow::anyhow!("imseg batch-report is being written")))
}
