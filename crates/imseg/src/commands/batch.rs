//! `imseg batch` (segment every mesh of a folder, evaluate against ground truth, resumable and
//! shardable) and `imseg batch-report` (merge the summaries of one or more output folders into
//! per-category and overall means).
//!
//! The engine is imseg-eval's (`imseg_eval::{discover, Shard, Batch, merge}`): the file list
//! and its natural order, the shards, resuming and its settings, the worker threads, the
//! per-model outputs and `summary.jsonl`, the merged report and its table; its documentation
//! has the rules. Here are the flags, the `--parts` outputs of every model, the progress bar,
//! the messages and the exit codes.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

use imseg_eval::{
    Batch, BatchOptions, EvalError, ExtraOutputs, Model, Progress, Shard, SummaryLine, discover,
    merge,
};
use imseg_halfedge::TriangleSoup;
use imseg_halfedge::io::Staged;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::cli::{BatchArgs, BatchReportArgs, PartsFormat};
use crate::commands::options::{method_flags, segment_options, segmentation_flags};
use crate::commands::{note, print_json, print_text};
use crate::failure::{Classify, CmdResult, Failure, input};
use crate::output::Guard;
use crate::parts_out::PartsOutputs;

/// Runs `imseg batch`.
pub fn run(args: &BatchArgs) -> CmdResult {
    let shard = match &args.shard {
        Some(s) => s.parse::<Shard>().map_err(failure)?,
        None => Shard::ALL,
    };
    if args.jobs == 0 {
        return Err(input("--jobs must be at least 1"));
    }
    // The options are checked (by the library) before any folder is read or made.
    let options = options(args)?;
    let all = discover(&args.dir).map_err(failure)?;
    let models = shard.select(&all);
    let batch = Batch::open(&args.out, shard).map_err(failure)?;
    let bar = progress_bar(models.len());
    let progress = Bar(&bar);
    let plan = batch.plan(&options, &models, &progress).map_err(|e| {
        if matches!(e, EvalError::OtherSettings { .. }) {
            bar.finish_and_clear();
        }
        failure(e)
    })?;
    let parts = args.parts.then_some(PartsFiles(args.parts_format));
    let outcome = plan.run(&progress, parts.as_ref().map(|p| p as &dyn ExtraOutputs));
    bar.finish_and_clear();

    let summary = batch.summary_path();
    let mut text = format!(
        "{} models (shard {shard} of {}): {} segmented, {} skipped, {} failed; summary in {}\n",
        outcome.models,
        all.len(),
        outcome.segmented,
        outcome.skipped_earlier + outcome.skipped_elsewhere,
        outcome.failures.len(),
        summary.display()
    );
    for (name, e) in &outcome.failures {
        let _ = writeln!(text, "  {name}: {e}");
    }
    print_text(&text)?;
    if outcome.failures.is_empty() {
        Ok(())
    } else {
        Err(Failure::Runtime(anyhow::anyhow!(
            "{} of {} models failed (listed above and in {})",
            outcome.failures.len(),
            outcome.models,
            summary.display()
        )))
    }
}

/// Runs `imseg batch-report`.
pub fn report(args: &BatchReportArgs) -> CmdResult {
    let report = merge(&args.dirs).map_err(failure)?;
    if args.json {
        print_json(&serde_json::to_value(&report).runtime_err("cannot encode the report")?)
    } else {
        print_text(&imseg_eval::table::report_table(&report))
    }
}

/// A library error as an input (exit 2) or runtime (exit 1) failure.
fn failure(e: EvalError) -> Failure {
    if e.is_input_error() {
        Failure::Input(e.into())
    } else {
        Failure::Runtime(e.into())
    }
}

/// The options every model runs with, and their settings line (stored with each model, so
/// that resuming never mixes results of different settings).
fn options(args: &BatchArgs) -> CmdResult<BatchOptions> {
    // The same options as `segment`; k is set per model.
    let config = segment_options(&args.band, &args.method, &args.segmentation)?
        .config()
        .map_err(input)?;
    let b = &args.band;
    let mut options = BatchOptions::default();
    options.k = args.k;
    options.config = config;
    options.component_split = !args.no_component_split;
    options.jobs = args.jobs;
    options.settings = format!(
        "-k {} --band {} --mass {:?} --proxy {} --proxy-threshold {}{} --decimator {:?}{}{}{}",
        args.k.name(),
        b.base.band,
        b.base.mass,
        b.proxy,
        b.proxy_threshold,
        if b.base.full { " --full" } else { "" },
        b.base.decimator,
        method_flags(&args.method),
        segmentation_flags(&args.segmentation),
        if args.no_component_split {
            " --no-component-split"
        } else {
            ""
        }
    );
    Ok(options)
}

/// `--parts`: one mesh per segment of every model into `OUT/<model>/`, in this format (`None`:
/// the model's own), put in place with the model's outputs.
struct PartsFiles(Option<PartsFormat>);

impl ExtraOutputs for PartsFiles {
    fn stage(
        &self,
        model: &Model,
        out: &Path,
        input: &TriangleSoup,
        labels: &[u32],
    ) -> Result<Vec<Staged>, String> {
        let staged = || -> CmdResult<Vec<Staged>> {
            let dir = out.join(&model.name);
            std::fs::create_dir_all(&dir)
                .input_err(format!("cannot create folder {}", dir.display()))?;
            let guard = Guard::new(&[&model.path]);
            let parts = PartsOutputs {
                dir: Some(dir),
                format: self.0,
                ..PartsOutputs::default()
            };
            parts.write(&guard, &model.path, input, labels)?;
            Ok(guard.into_staged())
        };
        staged().map_err(|f| message(&f))
    }
}

/// The message of a failure, with its context chain.
fn message(f: &Failure) -> String {
    match f {
        Failure::Input(e) | Failure::Runtime(e) => format!("{e:#}"),
        Failure::StdoutClosed => "standard output was closed".into(),
    }
}

/// The progress bar over the models of this shard (drawn only when stderr is a terminal).
fn progress_bar(n: usize) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(n as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} {pos}/{len} models [{elapsed_precise}, eta {eta}] {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.enable_steady_tick(Duration::from_millis(250));
    bar
}

/// The engine's progress on the bar: one step per model, one stderr line per model (through
/// the bar, so it is not torn by redraws).
struct Bar<'a>(&'a ProgressBar);

impl Progress for Bar<'_> {
    fn skipped(&self, _model: &Model) {
        self.0.inc(1);
    }

    fn resumed(&self, skipped: usize, total: usize, out: &Path) {
        self.0.suspend(|| {
            note(&format!(
                "imseg: {skipped} of {total} models already done in {}, skipped",
                out.display()
            ));
        });
    }

    fn started(&self, model: &Model) {
        self.0.set_message(model.name.clone());
    }

    fn passed(&self, done: usize, total: usize, model: &Model, why: &str) {
        self.0
            .suspend(|| note(&format!("imseg: [{done}/{total}] {}: {why}", model.name)));
        self.0.inc(1);
    }

    fn finished(&self, done: usize, total: usize, line: &SummaryLine) {
        let text = match (&line.error, &line.metrics) {
            (Some(e), _) => format!("{}: FAILED: {e}", line.model),
            (None, Some(m)) => format!(
                "{}: k {}, {} segments, 1-RI {:.4}, {:.1} s",
                line.model,
                line.k.unwrap_or(0),
                line.segments.unwrap_or(0),
                m.rand_index_error,
                line.seconds
            ),
            (None, None) => format!(
                "{}: k {}, {} segments, no ground truth, {:.1} s",
                line.model,
                line.k.unwrap_or(0),
                line.segments.unwrap_or(0),
                line.seconds
            ),
        };
        self.0
            .suspend(|| note(&format!("imseg: [{done}/{total}] {text}")));
        self.0.inc(1);
    }
}
