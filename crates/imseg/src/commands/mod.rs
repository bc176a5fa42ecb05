//! One file per subcommand; `run` dispatches.

mod band;
mod batch;
mod eval;
mod info;
mod options;
mod render;
mod segment;
mod spectrum;

use std::io::Write as _;
use std::path::Path;

use imseg_segment::PipelineError;

use crate::cli::{Cli, Command};
use crate::failure::{CmdResult, Failure};
use crate::load::Loaded;

/// Runs the parsed command line.
pub fn run(cli: Cli) -> CmdResult {
    match cli.command {
        Command::Info(args) => info::run(&args),
        Command::Spectrum(args) => spectrum::run(&args),
        Command::Band(args) => band::run(&args),
        Command::Segment(args) => segment::run(&args),
        Command::Render(args) => render::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Batch(args) => batch::run(&args),
        Command::BatchReport(args) => batch::report(&args),
    }
}

/// A pipeline error as an input or runtime failure, naming the mesh file.
pub fn pipeline_failure(e: PipelineError, mesh: &Path) -> Failure {
    let input = e.is_input_error();
    let e = anyhow::Error::new(e).context(mesh.display().to_string());
    if input {
        Failure::Input(e)
    } else {
        Failure::Runtime(e)
    }
}

/// [`pipeline_failure`] for a loaded mesh, with a hint to `--weld` when vertices that share a
/// position were kept apart (a triangle soup whose faces do not connect).
pub fn mesh_failure(e: PipelineError, loaded: &Loaded) -> Failure {
    let failure = pipeline_failure(e, &loaded.path);
    let Some(hint) = weld_hint(loaded) else {
        return failure;
    };
    match failure {
        Failure::Input(e) => Failure::Input(anyhow::anyhow!("{e:#}\n{hint}")),
        Failure::Runtime(e) => Failure::Runtime(anyhow::anyhow!("{e:#}\n{hint}")),
        other => other,
    }
}

/// "hint: … --weld joins them" when vertices that share a position were kept apart.
pub fn weld_hint(loaded: &Loaded) -> Option<String> {
    let shared = imseg_halfedge::geometry::shared_positions(loaded.mesh.positions());
    (shared > 0).then(|| {
        format!(
            "hint: {shared} of {} vertices share their position with another vertex, so the \
             faces are not connected there; --weld joins them",
            loaded.mesh.n_vertices()
        )
    })
}

/// The file name of `path` without folders, for plot titles.
pub fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Prints a JSON value as one line on stdout.
pub fn print_json(value: &serde_json::Value) -> CmdResult {
    print_text(&format!("{value}\n"))
}

/// Prints human report text on stdout. A closed pipe is [`Failure::StdoutClosed`] (a quiet
/// exit 0); any other write error (a full device) is a runtime failure (exit 1).
pub fn print_text(text: &str) -> CmdResult {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(Failure::StdoutClosed),
        Err(e) => Err(Failure::Runtime(
            anyhow::Error::new(e).context("cannot write to standard output"),
        )),
    }
}

/// Writes a note on stderr. Errors are ignored: stderr is where errors would be reported, and
/// a note is not worth failing a command for.
pub fn note(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{text}");
}
