//! The two kinds of failure the command line distinguishes, mapped to exit codes in `main`.

use std::fmt::Display;

/// Why a command failed.
#[derive(Debug)]
pub enum Failure {
    /// Bad input or usage: the file, line or element is named. Exit code 2.
    Input(anyhow::Error),
    /// Anything else (a solver that did not converge, a full disk). Exit code 1.
    Runtime(anyhow::Error),
    /// Standard output was closed by its reader (`imseg info m.off | head -1`): the process
    /// ends quietly with exit code 0, as the reader asked for no more.
    StdoutClosed,
}

/// Command result.
pub type CmdResult<T = ()> = Result<T, Failure>;

/// Attaches a failure kind to results from libraries and the standard library.
pub trait Classify<T> {
    /// The error is the user's input (exit 2), with `context` in front of it.
    fn input_err(self, context: impl Display) -> CmdResult<T>;
    /// The error is a runtime failure (exit 1), with `context` in front of it.
    fn runtime_err(self, context: impl Display) -> CmdResult<T>;
}

impl<T, E> Classify<T> for Result<T, E>
where
    E: Into<anyhow::Error>,
{
    fn input_err(self, context: impl Display) -> CmdResult<T> {
        self.map_err(|e| Failure::Input(e.into().context(context.to_string())))
    }

    fn runtime_err(self, context: impl Display) -> CmdResult<T> {
        self.map_err(|e| Failure::Runtime(e.into().context(context.to_string())))
    }
}

/// An input error with a message.
pub fn input(message: impl Display) -> Failure {
    Failure::Input(anyhow::anyhow!("{message}"))
}
