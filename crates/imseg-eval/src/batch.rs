//! The batch engine ([`Batch`]).

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use imseg_segment::SegmentConfig;

use crate::EvalError;
use crate::discover::{Model, discover};
use crate::k_rule::KRule;
use crate::lock::{Lock, Refused};
use crate::model::{chain, process};
use crate::outputs::ExtraOutputs;
use crate::resume::{finished_line, scan};
use crate::shard::Shard;
use crate::summary::{Appender, SUMMARY, SummaryLine};

/// What every model of a batch runs with.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct BatchOptions {
    /// How k is chosen per model.
    pub k: KRule,
    /// The segmentation (its `k` is set per model from [`BatchOptions::k`]).
    pub config: SegmentConfig,
    /// Split predicted segments into face-connected pieces before scoring (the benchmark's
    /// preprocessing; default true).
    pub component_split: bool,
    /// The options that decide the results, as text (the command line stores its flags:
    /// `-k from-gt --band 40 …`). Stored in every model's `.json`: a folder made with other
    /// settings is refused, so results of different settings never mix. Whatever decides the
    /// results belongs in it.
    pub settings: String,
    /// Models processed at once (at least 1; default 1, so that `summary.jsonl` lists the models
    /// in order; [`default_jobs`] is the fastest). The results do not depend on it.
    pub jobs: usize,
}

impl Default for BatchOptions {
    fn default() -> Self {
        Self {
            k: KRule::Auto,
            config: SegmentConfig::default(),
            component_split: true,
            settings: String::new(),
            jobs: 1,
        }
    }
}

/// One model per core (`std::thread::available_parallelism`, 1 if unknown), the command line's
/// default: each model's own parallel stages leave a core idle much of the time at the
/// benchmark's sizes (5k–30k vertices), so models side by side finish sooner
/// (`scripts/ratios.sh` compares `--jobs 1` and `2`; BENCHMARKS.md §9 has the figures).
#[must_use]
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

/// What a batch tells its front end as it goes (the command line draws a progress bar and
/// logs a line per model). Called from the worker threads; every method does nothing by
/// default.
pub trait Progress: Sync {
    /// `model` was done earlier with the same settings and is skipped (while planning).
    fn skipped(&self, _model: &Model) {}
    /// Planning found `skipped` of `total` models done earlier in `out` (called only when
    /// `skipped > 0`).
    fn resumed(&self, _skipped: usize, _total: usize, _out: &Path) {}
    /// A worker starts on `model`.
    fn started(&self, _model: &Model) {}
    /// `model` is left to another process, `why` says which (it holds the model's lock, or
    /// finished it since the plan); it is the `done`-th of `total` models accounted for.
    fn passed(&self, _done: usize, _total: usize, _model: &Model, _why: &str) {}
    /// A model is finished (its outputs written, or its failure recorded in `line`); it is
    /// the `done`-th of `total` models accounted for.
    fn finished(&self, _done: usize, _total: usize, _line: &SummaryLine) {}
}

/// A [`Progress`] that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Progress for Quiet {}

/// An output folder this process runs one shard into, held for the batch (its shard lock is
/// released on drop): the engine that segments and scores every model of a list into the
/// folder, resumably, on worker threads, with any number of processes sharing it.
///
/// In stages, each a call, so that a front end can put its own checks between them (the
/// command line parses its segmentation flags after taking the folder):
///
/// 1. [`crate::discover()`] the models of a folder, and [`Shard::select`] this process's share;
/// 2. [`Batch::open`] the output folder: create it and take the shard's lock file, so that two
///    processes never run the same shard into one folder (different shards may, as a cluster
///    job array does);
/// 3. [`Batch::plan`]: skip the models done earlier with the same [`BatchOptions::settings`],
///    restore their summary lines if lost, refuse a folder made with other settings;
/// 4. [`Plan::run`]: [`BatchOptions::jobs`] threads claim the remaining models one at a time (a
///    lock file per model, `OUT/.<name>.lock`, so that no two processes ever segment the same
///    model, whatever shards they were given), process each (read, segment, score, write
///    `OUT/<name>.seg` and `OUT/<name>.json`; a model's failure is recorded, never fatal) and
///    append its summary line ([`crate::SUMMARY`]) as soon as it is done.
///
/// Each model's result depends neither on the order nor on the number of jobs or processes:
/// with one job the summary lines come in list order, with more in completion order, and
/// [`crate::merge()`] deduplicates and sorts them, so its report is the same either way.
/// [`run_batch`] does all four stages in one call. The engine prints nothing: it tells a
/// [`Progress`] what happens.
#[derive(Debug)]
pub struct Batch {
    out: PathBuf,
    shard: Shard,
    summary: PathBuf,
    _lock: Lock,
}

impl Batch {
    /// Creates the output folder `out` (with its parents) and takes the lock of `shard` in it.
    ///
    /// # Errors
    /// [`EvalError::CreateFolder`]; [`EvalError::ShardBusy`] when another running process
    /// holds the shard; [`EvalError::CreateLock`].
    pub fn open(out: &Path, shard: Shard) -> Result<Self, EvalError> {
        std::fs::create_dir_all(out).map_err(|source| EvalError::CreateFolder {
            dir: out.to_path_buf(),
            source,
        })?;
        let path = out.join(format!(
            ".batch-shard-{}-of-{}.lock",
            shard.index(),
            shard.count()
        ));
        let lock = Lock::acquire(&path).map_err(|r| match r {
            Refused::Held(pid) => EvalError::ShardBusy {
                shard,
                out: out.to_path_buf(),
                lock: path.clone(),
                pid,
            },
            Refused::Io(source) => EvalError::CreateLock {
                path: path.clone(),
                source,
            },
        })?;
        Ok(Self {
            out: out.to_path_buf(),
            shard,
            summary: out.join(SUMMARY),
            _lock: lock,
        })
    }

    /// The output folder.
    #[must_use]
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// The shard this process runs.
    #[must_use]
    pub fn shard(&self) -> Shard {
        self.shard
    }

    /// The folder's `summary.jsonl`.
    #[must_use]
    pub fn summary_path(&self) -> &Path {
        &self.summary
    }

    /// Opens the summary for appending and finds the models of `models` still to do with
    /// `options`, telling `progress` of each one skipped.
    ///
    /// A model is done when its `OUT/<name>.json` exists and parses: it is written last, after
    /// the `.seg` and any extra outputs, so its presence marks a complete model. Each `.json`
    /// stores the settings it was made with and the model's summary line. A model done with
    /// the same [`BatchOptions::settings`] is skipped, and its summary line appended again if
    /// the summary lost it (a run killed between the two writes); a model done with other
    /// settings refuses the batch, so results of different settings never mix in one folder.
    ///
    /// # Errors
    /// [`EvalError::OtherSettings`] when a model was done with other settings; the summary's
    /// errors ([`EvalError::OpenForAppending`], [`EvalError::CheckSummary`],
    /// [`EvalError::Append`], [`EvalError::Encode`]).
    pub fn plan<'a>(
        &'a self,
        options: &'a BatchOptions,
        models: &'a [Model],
        progress: &dyn Progress,
    ) -> Result<Plan<'a>, EvalError> {
        let appender = Appender::open(self.summary.clone())?;
        let (todo, skipped) = scan(
            &self.out,
            &options.settings,
            models,
            &self.summary,
            &appender,
            |m| progress.skipped(m),
        )?;
        if skipped > 0 {
            progress.resumed(skipped, models.len(), &self.out);
        }
        Ok(Plan {
            out: &self.out,
            options,
            appender,
            todo,
            skipped,
            total: models.len(),
        })
    }
}

/// The models of a batch still to do ([`Batch::plan`]).
#[derive(Debug)]
pub struct Plan<'a> {
    out: &'a Path,
    options: &'a BatchOptions,
    appender: Appender,
    todo: Vec<&'a Model>,
    skipped: usize,
    total: usize,
}

/// What a batch did.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct BatchOutcome {
    /// Models of this shard.
    pub models: usize,
    /// Models segmented and scored by this process.
    pub segmented: usize,
    /// Models done earlier, skipped.
    pub skipped_earlier: usize,
    /// Models another process claimed or finished while this one ran, skipped.
    pub skipped_elsewhere: usize,
    /// The models that failed, `(name, message)` in list order.
    pub failures: Vec<(String, String)>,
}

impl<'a> Plan<'a> {
    /// The models still to do, in list order.
    #[must_use]
    pub fn todo(&self) -> &[&'a Model] {
        &self.todo
    }

    /// How many models were done earlier.
    #[must_use]
    pub fn skipped(&self) -> usize {
        self.skipped
    }

    /// Segments the models still to do on [`BatchOptions::jobs`] threads, each claiming the
    /// next model; `extra` adds outputs to each model's own.
    #[must_use]
    pub fn run(self, progress: &dyn Progress, extra: Option<&dyn ExtraOutputs>) -> BatchOutcome {
        let todo = &self.todo;
        let total = self.total;
        let next = AtomicUsize::new(0);
        let finished = AtomicUsize::new(self.skipped);
        let elsewhere = AtomicUsize::new(0);
        let failures: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
        let work = || {
            loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(model) = todo.get(i) else { break };
                let _claim = match claim_model(self.out, model) {
                    Ok(lock) => lock,
                    Err(why) => {
                        elsewhere.fetch_add(1, Ordering::Relaxed);
                        let done = finished.fetch_add(1, Ordering::Relaxed) + 1;
                        progress.passed(done, total, model, &why);
                        continue;
                    }
                };
                progress.started(model);
                let mut outcome = process(model, self.options, self.out, extra);
                if let Err(e) = self.appender.append(&outcome.line) {
                    outcome.ok = false;
                    outcome.line.error.get_or_insert_with(|| chain(&e));
                }
                let done = finished.fetch_add(1, Ordering::Relaxed) + 1;
                if !outcome.ok {
                    failures
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner)
                        .push((i, outcome.line.error.clone().unwrap_or_default()));
                }
                progress.finished(done, total, &outcome.line);
            }
        };
        std::thread::scope(|s| {
            for _ in 1..self.options.jobs.min(todo.len()) {
                s.spawn(work);
            }
            work();
        });
        let mut failures = failures
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        failures.sort_by_key(|f| f.0);
        let elsewhere = elsewhere.into_inner();
        BatchOutcome {
            models: total,
            segmented: todo.len() - elsewhere - failures.len(),
            skipped_earlier: self.skipped,
            skipped_elsewhere: elsewhere,
            failures: failures
                .into_iter()
                .map(|(i, e)| (todo[i].name.clone(), e))
                .collect(),
        }
    }
}

/// Claims one model for this process (`OUT/.<name>.lock`); `Err` says why it is skipped
/// (another process has it, or it was finished since the folder was scanned).
fn claim_model(out: &Path, model: &Model) -> Result<Lock, String> {
    let path = out.join(format!(".{}.lock", model.name));
    let lock = Lock::acquire(&path).map_err(|r| match r {
        Refused::Held(pid) => format!(
            "being segmented by another process{}, skipped",
            pid.map_or_else(String::new, |p| format!(" (pid {p})"))
        ),
        Refused::Io(e) => format!("cannot create lock file {}: {e}", path.display()),
    })?;
    if finished_line(out, model).is_some() {
        return Err("finished by another process meanwhile, skipped".into());
    }
    Ok(lock)
}

/// The whole batch in one call: the models of `dir`, shard `shard` of them, into `out` with
/// `options`.
///
/// # Errors
/// As [`crate::discover()`], [`Batch::open`] and [`Batch::plan`]. Failures of single models are
/// not errors: they are in the outcome and the summary.
pub fn run_batch(
    dir: &Path,
    out: &Path,
    shard: Shard,
    options: &BatchOptions,
    progress: &dyn Progress,
) -> Result<BatchOutcome, EvalError> {
    let models = shard.select(&discover(dir)?);
    let batch = Batch::open(out, shard)?;
    let plan = batch.plan(options, &models, progress)?;
    Ok(plan.run(progress, None))
}
