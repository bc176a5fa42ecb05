//! The one place where library errors become Python exceptions: bad input or options are
//! `ValueError`, a numerical failure is `imseg.ConvergenceError`, a file that cannot be
//! opened or written is `OSError` (`FileNotFoundError` when it does not exist), a missing
//! optional package is `ImportError`. Messages are the libraries' own, which name the file,
//! line, face or vertex as the command line does.

use std::error::Error as StdError;
use std::fmt::Write as _;

use imseg_decimate::DecimateError;
use imseg_eval::EvalError;
use imseg_halfedge::MeshError;
use imseg_halfedge::io::{ReadError, WriteError};
use imseg_laplacian::LaplacianError;
use imseg_segment::{PipelineError, SegmentError};
use pyo3::PyErr;
use pyo3::exceptions::{
    PyFileNotFoundError, PyImportError, PyOSError, PyRuntimeError, PyValueError,
};

pyo3::create_exception!(
    imseg,
    ConvergenceError,
    PyRuntimeError,
    "A numerical computation failed: an eigen-solve did not converge or a factorization\n\
     broke down. The input was valid; the message names the stage and the mesh (proxy or\n\
     full)."
);

/// Why a call failed, without the interpreter: computations return it from inside
/// `Python::detach` (it is `Send`), and it becomes a [`PyErr`] on the way out.
#[derive(Debug)]
pub enum Failure {
    /// Bad input or options: `ValueError`.
    Input(String),
    /// A numerical failure: `ConvergenceError`.
    Numerical(String),
    /// A file that does not exist: `FileNotFoundError`.
    NotFound(String),
    /// Any other failure to read or write a file: `OSError`.
    Os(String),
    /// Something that cannot happen with any input (a report that does not encode):
    /// `RuntimeError`.
    Internal(String),
}

/// `Result` with a [`Failure`].
pub type Outcome<T> = Result<T, Failure>;

impl Failure {
    /// An input error with a message.
    pub fn input(message: impl Into<String>) -> Self {
        Failure::Input(message.into())
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        match f {
            Failure::Input(m) => PyValueError::new_err(m),
            Failure::Numerical(m) => ConvergenceError::new_err(m),
            Failure::NotFound(m) => PyFileNotFoundError::new_err(m),
            Failure::Os(m) => PyOSError::new_err(m),
            Failure::Internal(m) => PyRuntimeError::new_err(m),
        }
    }
}

/// The message of `e` and of every error it wraps, as "outer: inner: cause".
fn chain(e: &dyn StdError) -> String {
    let mut out = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let _ = write!(out, ": {c}");
        cause = c.source();
    }
    out
}

/// The command line names options `--proxy-tol` and `-k`; Python spells them `proxy_tol`
/// and `k`. Only option messages are respelled.
fn python_spelling(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(i) = rest.find('-') {
        let (before, from) = rest.split_at(i);
        out.push_str(before);
        let at_word_start = out.is_empty() || out.ends_with([' ', '(', '`']);
        let dashes = if from.starts_with("--") { 2 } else { 1 };
        let name_len = from[dashes..]
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .unwrap_or(from.len() - dashes);
        if at_word_start
            && name_len > 0
            && from[dashes..].starts_with(|c: char| c.is_ascii_lowercase())
        {
            out.push_str(&from[dashes..dashes + name_len].replace('-', "_"));
            rest = &from[dashes + name_len..];
        } else {
            out.push('-');
            rest = &from[1..];
        }
    }
    out.push_str(rest);
    out
}

impl From<PipelineError> for Failure {
    fn from(e: PipelineError) -> Self {
        match &e {
            PipelineError::InvalidOption(m) => Failure::Input(python_spelling(m)),
            _ if e.is_input_error() => Failure::Input(chain(&e)),
            _ => Failure::Numerical(chain(&e)),
        }
    }
}

impl From<MeshError> for Failure {
    fn from(e: MeshError) -> Self {
        Failure::Input(format!("cannot make a valid mesh: {}", chain(&e)))
    }
}

impl From<SegmentError> for Failure {
    fn from(e: SegmentError) -> Self {
        Failure::Input(chain(&e))
    }
}

impl From<EvalError> for Failure {
    fn from(e: EvalError) -> Self {
        Failure::Input(chain(&e))
    }
}

impl From<LaplacianError> for Failure {
    fn from(e: LaplacianError) -> Self {
        Failure::Input(chain(&e))
    }
}

impl From<DecimateError> for Failure {
    fn from(e: DecimateError) -> Self {
        Failure::Input(format!("decimation: {}", chain(&e)))
    }
}

impl From<ReadError> for Failure {
    fn from(e: ReadError) -> Self {
        // Reader messages are self-contained and start with the path.
        match e.kind() {
            ReadError::Io { error } if error.kind() == std::io::ErrorKind::NotFound => {
                Failure::NotFound(e.to_string())
            }
            ReadError::Io { .. } => Failure::Os(e.to_string()),
            _ => Failure::Input(e.to_string()),
        }
    }
}

impl From<WriteError> for Failure {
    fn from(e: WriteError) -> Self {
        match &e {
            WriteError::UnsupportedFormat { .. } => Failure::Input(e.to_string()),
            WriteError::Io { error, .. } if error.kind() == std::io::ErrorKind::InvalidInput => {
                Failure::Input(e.to_string())
            }
            WriteError::Io { error, .. } if error.kind() == std::io::ErrorKind::NotFound => {
                Failure::NotFound(e.to_string())
            }
            _ => Failure::Os(e.to_string()),
        }
    }
}

impl From<serde_json::Error> for Failure {
    fn from(e: serde_json::Error) -> Self {
        Failure::Internal(format!("cannot encode the report: {e}"))
    }
}

/// The `ImportError` of an optional package, saying what needs it and how to install it.
pub fn missing_package(package: &str, what: &str, cause: &PyErr) -> PyErr {
    PyImportError::new_err(format!(
        "{what} needs {package}, which cannot be imported ({cause}); install it with \
         `pip install {package}` (or `pip install imseg[{package}]`)"
    ))
}
