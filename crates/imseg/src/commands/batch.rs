//! `imseg batch` (segment every mesh of a folder, evaluate against ground truth, resumable and
//! shardable) and `imseg batch-report` (merge the summaries of one or more output folders into
//! per-category and overall means).
//!
//! # File list
//! The Princeton Segmentation Benchmark layout (`DIR/off/<id>.off`, ground truths
//! `DIR/seg/<id>/*.seg`, Chen, Golovinskiy, Funkhouser 2009) is used when `DIR/off` is a folder;
//! otherwise every mesh file (`.obj`, `.off`, `.ply`, optionally `.gz`) directly in `DIR` is a
//! model, with ground truths in `DIR/seg/<name>/*.seg` when that folder exists. A model's name is
//! its file name without the extensions. Names are sorted in natural order (digit runs compare
//! as numbers: `2 < 10 < 21`, so PSB ids come out numerically), and `--shard i/n` keeps the
//! models whose index in that list is congruent to i mod n: the split depends on the file names
//! only, so every shard of a cluster job array sees the same list.
//!
//! # Outputs and resuming
//! Per model, `OUT/<name>.seg` (one label per face of the file as read) and `OUT/<name>.json`
//! (the segmentation report, the metrics against every truth, and the model's summary line)
//! are written atomically, the `.json` last: it marks the model as done. A model whose `.json`
//! exists is skipped (an input error when it was made with other `-k`, `--paper` or band flags,
//! so results of different settings never mix); if its summary line is missing (a run killed
//! between the two writes), the line stored in the `.json` is appended again.
//!
//! `OUT/summary.jsonl` gets one line per processed model, appended under a lock as soon as the
//! model finishes (one `write` per line on a file opened for appending), so a killed run keeps
//! the lines of everything it finished. With `--jobs 1` the lines come in list order; with more
//! jobs in completion order. Each model's result does not depend on the order or on the number
//! of jobs, and `batch-report` deduplicates (last line wins) and sorts by name, so the report is
//! deterministic either way. Failed models get a line with `error` and no `.json`, so a rerun
//! retries them.
//!
//! # k
//! `-k from-gt` uses the benchmark's ByModel rule for methods that take k: the most common
//! segment count among the model's ground truths, ties toward the median (the lower middle for
//! an even number of truths), then toward the smaller count.
//!
//! # Scoring
//! Predicted segments are split into their face-connected pieces before scoring, as the
//! benchmark's own preprocessing does (`--no-component-split` scores the labels as they are).

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use imseg_eval::metrics::{Metrics, evaluate, evaluate_many};
use imseg_halfedge::TriangleSoup;
use imseg_halfedge::io::{Format, write_seg};
use imseg_segment::labels::split_edge_connected;
use imseg_segment::{KChoice, SegmentConfig, Segmentation, input_face_labels, segment};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};
use serde_json::json;

use crate::cli::{BatchArgs, BatchReportArgs, CleanArgs, KRule, PartsFormat};
use crate::commands::eval::{METRIC_TITLES, cell, count_segments, metrics_json};
use crate::commands::options::{check_proxy, segment_options};
use crate::commands::{mesh_failure, note, print_json, print_text};
use crate::failure::{Classify, CmdResult, Failure, input};
use crate::load::{Loaded, load};
use crate::lock::{Lock, Refused};
use crate::output::Guard;
use crate::parts_out::PartsOutputs;

/// The summary file in every output folder.
const SUMMARY: &str = "summary.jsonl";

/// PSB categories by model id range (inclusive), from the benchmark's `README.txt`; 261–280
/// (spring) was excluded by the benchmark's authors.
const CATEGORIES: [(u32, u32, &str); 19] = [
    (1, 20, "human"),
    (21, 40, "cup"),
    (41, 60, "glasses"),
    (61, 80, "airplane"),
    (81, 100, "ant"),
    (101, 120, "chair"),
    (121, 140, "octopus"),
    (141, 160, "table"),
    (161, 180, "teddy"),
    (181, 200, "hand"),
    (201, 220, "plier"),
    (221, 240, "fish"),
    (241, 260, "bird"),
    (281, 300, "armadillo"),
    (301, 320, "bust"),
    (321, 340, "mech"),
    (341, 360, "bearing"),
    (361, 380, "vase"),
    (381, 400, "fourleg"),
];

/// The category of everything that is not a PSB model id.
const OTHER: &str = "other";

/// The PSB category of a model id, or `other`.
fn category_of(id: u32) -> &'static str {
    CATEGORIES
        .iter()
        .find(|(lo, hi, _)| (*lo..=*hi).contains(&id))
        .map_or(OTHER, |c| c.2)
}

/// One line of `summary.jsonl`.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct SummaryLine {
    /// The model's name (file name without extensions).
    model: String,
    /// PSB category from the id, or `other`.
    category: String,
    /// The mesh file.
    #[serde(default)]
    file: String,
    /// Vertices as read (None when the file could not be read).
    vertices: Option<usize>,
    /// Faces as read.
    faces: Option<usize>,
    /// The k the segmentation used (the chosen one for `-k auto`).
    k: Option<usize>,
    /// Segments of the result.
    segments: Option<usize>,
    /// Number of ground truths the metrics average over.
    #[serde(default)]
    truths: usize,
    /// Wall-clock seconds for reading, segmenting and evaluating this model.
    seconds: f64,
    /// The benchmark metrics averaged over the truths, None without truth or on failure.
    metrics: Option<Metrics>,
    /// Why the model failed, None on success.
    error: Option<String>,
}

/// A model of the batch.
#[derive(Debug, Clone)]
struct Model {
    name: String,
    path: PathBuf,
    /// Ground-truth `.seg` files in natural order.
    truths: Vec<PathBuf>,
    category: &'static str,
}

/// Parses `i/n` with 0 ≤ i < n.
fn parse_shard(s: &str) -> CmdResult<(usize, usize)> {
    let bad = || {
        input(format!(
            "--shard takes i/n with 0 <= i < n (0-based shard index), not `{s}`"
        ))
    };
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n) = (
        i.trim().parse::<usize>().map_err(|_| bad())?,
        n.trim().parse::<usize>().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// A piece of a name for natural ordering: digit runs compare by value (leading zeros ignored,
/// then by their text), and numbers sort before text.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Part {
    Num(usize, String),
    Text(String),
}

/// The natural-order key of a name (`"1_10"` after `"1_9"`, `"21"` after `"3"`).
fn natural_key(s: &str) -> Vec<Part> {
    let mut parts = Vec::new();
    let mut rest = s;
    while let Some(c) = rest.chars().next() {
        let digit = c.is_ascii_digit();
        let end = rest
            .find(|ch: char| ch.is_ascii_digit() != digit)
            .unwrap_or(rest.len());
        let (run, tail) = rest.split_at(end);
        parts.push(if digit {
            let trimmed = run.trim_start_matches('0');
            Part::Num(trimmed.len(), format!("{trimmed}|{run}"))
        } else {
            Part::Text(run.to_string())
        });
        rest = tail;
    }
    parts
}

/// The file name without `.gz` and the format extension.
fn model_name(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let lower = name.to_ascii_lowercase();
    let base = if lower.ends_with(".gz") {
        &name[..name.len() - 3]
    } else {
        name.as_str()
    };
    base.rsplit_once('.')
        .map_or(base, |(stem, _)| stem)
        .to_string()
}

/// Entries of a folder, sorted by natural order of their names.
fn sorted_entries(dir: &Path, keep: impl Fn(&Path) -> bool) -> CmdResult<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir).input_err(format!("cannot list {}", dir.display()))?;
    let mut out = Vec::new();
    for entry in entries {
        let path = entry
            .input_err(format!("cannot list {}", dir.display()))?
            .path();
        if path.is_file() && keep(&path) {
            out.push(path);
        }
    }
    out.sort_by_cached_key(|p| {
        natural_key(
            &p.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
        )
    });
    Ok(out)
}

/// The models of `dir` in natural order of their names, with their ground truths.
fn discover(dir: &Path) -> CmdResult<Vec<Model>> {
    if !dir.is_dir() {
        return Err(input(format!("{} is not a folder", dir.display())));
    }
    let psb = dir.join("off").is_dir();
    let mesh_dir = if psb {
        dir.join("off")
    } else {
        dir.to_path_buf()
    };
    let is_mesh = |p: &Path| Format::from_path(p).is_some();
    let files = sorted_entries(&mesh_dir, is_mesh)?;
    let mut models: Vec<Model> = Vec::with_capacity(files.len());
    for path in files {
        let name = model_name(&path);
        let truth_dir = dir.join("seg").join(&name);
        let truths = if truth_dir.is_dir() {
            sorted_entries(&truth_dir, |p| {
                let n = p
                    .file_name()
                    .map(|n| n.to_string_lossy().to_ascii_lowercase())
                    .unwrap_or_default();
                n.ends_with(".seg") || n.ends_with(".seg.gz")
            })?
        } else {
            Vec::new()
        };
        let category = match name.parse::<u32>() {
            Ok(id) if psb => category_of(id),
            _ => OTHER,
        };
        models.push(Model {
            name,
            path,
            truths,
            category,
        });
    }
    models.sort_by_cached_key(|m| natural_key(&m.name));
    for w in models.windows(2) {
        if w[0].name == w[1].name {
            return Err(input(format!(
                "{} and {} would both write {}.seg: rename one",
                w[0].path.display(),
                w[1].path.display(),
                w[0].name
            )));
        }
    }
    if models.is_empty() {
        return Err(input(format!(
            "no mesh files (.obj, .off, .ply, .stl, optionally .gz) in {}",
            mesh_dir.display()
        )));
    }
    Ok(models)
}

/// What every model shares.
struct Context {
    out: PathBuf,
    k: KRule,
    config: SegmentConfig,
    /// Split predicted segments into face-connected pieces before scoring.
    component_split: bool,
    /// `--parts`: one mesh per segment into `OUT/<model>/`, in this format (`None` inside:
    /// the model's own).
    parts: Option<Option<PartsFormat>>,
    /// The options that decide the results (`-k`, `--paper`, the band flags), stored in every
    /// `.json` so that resuming never mixes results of different settings.
    settings: String,
}

/// What a processed model produced: its summary line, and whether it succeeded.
struct Outcome {
    line: SummaryLine,
    ok: bool,
}

/// The message of a failure, with its context chain.
fn message(f: &Failure) -> String {
    match f {
        Failure::Input(e) | Failure::Runtime(e) => format!("{e:#}"),
        Failure::StdoutClosed => "standard output was closed".into(),
    }
}

/// The benchmark's ByModel count: the most common segment count of the truths, ties broken
/// toward the median (the lower middle for an even count), then toward the smaller count.
fn model_segments(truths: &[Vec<u32>]) -> usize {
    let mut counts: Vec<usize> = truths.iter().map(|t| count_segments(t)).collect();
    counts.sort_unstable();
    let median = counts[(counts.len() - 1) / 2];
    let mut best = (0usize, usize::MAX, 0usize); // (frequency, distance to the median, count)
    let mut i = 0;
    while i < counts.len() {
        let j = counts[i..].iter().take_while(|&&c| c == counts[i]).count();
        let c = counts[i];
        let key = (j, c.abs_diff(median));
        if key.0 > best.0 || (key.0 == best.0 && key.1 < best.1) {
            best = (key.0, key.1, c);
        }
        i += j;
    }
    best.2
}

/// Reads a model's ground truths, checking one label per face of the file.
fn read_truths(model: &Model, loaded: &Loaded) -> CmdResult<Vec<Vec<u32>>> {
    model
        .truths
        .iter()
        .map(|t| {
            let triangles = loaded.input.n_faces();
            crate::commands::eval::read_labels(t, &model.path, triangles, loaded.file_faces)
        })
        .collect()
}

/// Segments and evaluates one model; fills `line` as far as it gets. Returns the labels per
/// input face and the report for the `.json`.
fn segment_model(
    model: &Model,
    ctx: &Context,
    line: &mut SummaryLine,
) -> CmdResult<(Vec<u32>, serde_json::Value, TriangleSoup)> {
    let loaded = load(&model.path, &CleanArgs::default())?;
    check_proxy(&ctx.config.band, loaded.mesh.n_vertices())?;
    line.vertices = Some(loaded.input_vertices);
    line.faces = Some(loaded.input_faces);
    let truths = read_truths(model, &loaded)?;
    line.truths = truths.len();
    let mut config = ctx.config.clone();
    config.k = match ctx.k {
        KRule::Auto => KChoice::Auto,
        KRule::Fixed(k) => KChoice::Fixed(k),
        KRule::FromGt => {
            if truths.is_empty() {
                return Err(input(format!(
                    "{}: -k from-gt needs ground truth, and there is no .seg in {}",
                    model.path.display(),
                    Path::new("seg").join(&model.name).display()
                )));
            }
            KChoice::Fixed(model_segments(&truths))
        }
    };
    let result = segment(&loaded.mesh, &config).map_err(|e| mesh_failure(e, &loaded))?;
    let level = &result.levels[0];
    let labels = input_face_labels(
        &loaded.input.triangles,
        &loaded.report.face_origin,
        &loaded.report.input_vertex,
        &level.vertex_labels,
        &level.face_labels,
    );
    line.k = Some(level.k);
    line.segments = Some(level.n_segments);
    let (positions, triangles) = (&loaded.input.positions, &loaded.input.triangles);
    // The benchmark scores every face-connected piece of a predicted segment as its own.
    let scored = if ctx.component_split {
        split_edge_connected(triangles, &labels)
            .map_err(|e| {
                Failure::Runtime(
                    anyhow::Error::new(e)
                        .context(format!("{}: cannot evaluate", model.path.display())),
                )
            })?
            .0
    } else {
        labels.clone()
    };
    let eval_failure = |e| {
        Failure::Runtime(
            anyhow::Error::new(e).context(format!("{}: cannot evaluate", model.path.display())),
        )
    };
    let per_truth: Vec<Metrics> = truths
        .iter()
        .map(|t| evaluate(positions, triangles, &scored, t))
        .collect::<Result<_, _>>()
        .map_err(eval_failure)?;
    line.metrics = if truths.is_empty() {
        None
    } else {
        Some(evaluate_many(positions, triangles, &scored, &truths).map_err(eval_failure)?)
    };
    let report = model_report(model, ctx, &loaded, &result, &truths, &per_truth, line);
    Ok((labels, report, loaded.input))
}

/// The per-model `.json` (without the summary line, added when the model is done).
fn model_report(
    model: &Model,
    ctx: &Context,
    loaded: &Loaded,
    r: &Segmentation,
    truths: &[Vec<u32>],
    per_truth: &[Metrics],
    line: &SummaryLine,
) -> serde_json::Value {
    let level = &r.levels[0];
    json!({
        "model": model.name,
        "category": model.category,
        "file": model.path.display().to_string(),
        "input_vertices": loaded.input_vertices,
        "input_faces": loaded.input_faces,
        "vertices": loaded.mesh.n_vertices(),
        "faces": loaded.mesh.n_faces(),
        "k_rule": ctx.k.name(),
        "settings": ctx.settings,
        "k": level.k,
        "chosen_k": r.chosen_k,
        "parts": r.parts.as_ref().map(|p| json!({"pieces": p.pieces, "k_from_merges": p.k_from_merges, "snap": p.snap, "merges": p.merges.merges.len()})),
        "segments": level.n_segments,
        "segment_sizes": level.segment_sizes,
        "faces_moved": level.faces_moved,
        "proxy_vertices": r.band.proxy.as_ref().map(|d| d.positions.len()),
        "band": r.band.eigenvalues(),
        "candidates": r.candidates.iter().map(|c| json!({"k": c.k, "score": c.score, "gap": c.gap})).collect::<Vec<_>>(),
        "eigenvalues": r.eigenvalues,
        "residuals": r.residuals,
        "timings": r.timings.0.iter().map(|(s, t)| json!({"stage": s, "seconds": t})).collect::<Vec<_>>(),
        "segment_seconds": r.wall_seconds,
        "truths": model.truths.iter().zip(truths).zip(per_truth).map(|((p, t), m)| {
            let mut v = metrics_json(m);
            v["file"] = json!(p.display().to_string());
            v["segments"] = json!(count_segments(t));
            v
        }).collect::<Vec<_>>(),
        "metrics": line.metrics.as_ref().map(metrics_json),
    })
}

/// Processes one model: segment, evaluate, write `.seg` and `.json`. Never fails: a failure
/// is recorded in the line.
fn process(model: &Model, ctx: &Context) -> Outcome {
    let start = Instant::now();
    let mut line = SummaryLine {
        model: model.name.clone(),
        category: model.category.to_string(),
        file: model.path.display().to_string(),
        vertices: None,
        faces: None,
        k: None,
        segments: None,
        truths: 0,
        seconds: 0.0,
        metrics: None,
        error: None,
    };
    let done = catch_unwind(AssertUnwindSafe(|| segment_model(model, ctx, &mut line)));
    line.seconds = start.elapsed().as_secs_f64();
    let written = match done {
        Ok(Ok((labels, mut report, input))) => {
            report["summary"] = serde_json::to_value(&line).unwrap_or(serde_json::Value::Null);
            write_outputs(model, ctx, &labels, &report, &input)
        }
        Ok(Err(f)) => Err(f),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            Err(Failure::Runtime(anyhow::anyhow!(
                "{}: internal error (panic): {what}",
                model.path.display()
            )))
        }
    };
    match written {
        Ok(()) => Outcome { line, ok: true },
        Err(f) => {
            line.error = Some(message(&f));
            line.metrics = None;
            Outcome { line, ok: false }
        }
    }
}

fn write_outputs(
    model: &Model,
    ctx: &Context,
    labels: &[u32],
    report: &serde_json::Value,
    input: &TriangleSoup,
) -> CmdResult {
    let guard = Guard::new(&[&model.path]);
    guard.write(&ctx.out.join(format!("{}.seg", model.name)), |w| {
        write_seg(w, labels)
    })?;
    if let Some(format) = ctx.parts {
        let dir = ctx.out.join(&model.name);
        std::fs::create_dir_all(&dir)
            .input_err(format!("cannot create folder {}", dir.display()))?;
        let parts = PartsOutputs {
            dir: Some(dir),
            format,
            ..PartsOutputs::default()
        };
        parts.write(&guard, &model.path, input, labels)?;
    }
    let text = serde_json::to_string_pretty(report).runtime_err("cannot encode the report")?;
    // Renamed last: its presence marks the model as done.
    guard.write(&ctx.out.join(format!("{}.json", model.name)), |w| {
        w.write_all(text.as_bytes())
    })?;
    guard.commit()
}

/// The summary line stored in a finished model's `.json` and the settings it was made with,
/// or None when the model is not done (no file, or a file that does not parse).
fn finished_line(out: &Path, model: &Model) -> Option<(SummaryLine, String)> {
    let text = std::fs::read_to_string(out.join(format!("{}.json", model.name))).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let line = serde_json::from_value(v.get("summary")?.clone()).ok()?;
    let settings = v.get("settings")?.as_str()?.to_string();
    Some((line, settings))
}

/// Model names that already have a line in `path` (malformed lines are ignored here;
/// `batch-report` names them).
fn summarized_models(path: &Path) -> BTreeSet<String> {
    let Ok(file) = File::open(path) else {
        return BTreeSet::new();
    };
    BufReader::new(file)
        .lines()
        .map_while(Result::ok)
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(&l).ok())
        .filter_map(|v| v.get("model")?.as_str().map(str::to_string))
        .collect()
}

/// `summary.jsonl`, opened for appending; one line per call, under a lock.
struct Appender {
    path: PathBuf,
    file: Mutex<File>,
}

impl Appender {
    fn open(path: PathBuf) -> CmdResult<Self> {
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .read(true)
            .open(&path)
            .input_err(format!("cannot open {} for appending", path.display()))?;
        // A run killed in the middle of a line leaves it without its newline; end it, so the
        // next line starts on a line of its own (the torn one is skipped by resuming and
        // reported as incomplete by batch-report, and its model's line is written again).
        if ends_torn(&mut file).runtime_err(format!("cannot read {}", path.display()))? {
            file.write_all(b"\n")
                .runtime_err(format!("cannot append to {}", path.display()))?;
        }
        Ok(Self {
            path,
            file: Mutex::new(file),
        })
    }

    fn append(&self, line: &SummaryLine) -> CmdResult {
        let mut text = serde_json::to_string(line).runtime_err("cannot encode a summary line")?;
        text.push('\n');
        let mut file = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        // One write per line: concurrent appenders (other shards on a shared folder) cannot
        // interleave inside it.
        file.write_all(text.as_bytes())
            .and_then(|()| file.flush())
            .runtime_err(format!("cannot append to {}", self.path.display()))
    }
}

/// Whether `file` is not empty and does not end with a newline.
fn ends_torn(file: &mut File) -> std::io::Result<bool> {
    use std::io::{Read, Seek, SeekFrom};
    let len = file.metadata()?.len();
    if len == 0 {
        return Ok(false);
    }
    file.seek(SeekFrom::Start(len - 1))?;
    let mut last = [0u8];
    file.read_exact(&mut last)?;
    Ok(last[0] != b'\n')
}

/// The lock file of shard `i/n` in the output folder.
fn shard_lock_path(out: &Path, shard: usize, shards: usize) -> PathBuf {
    out.join(format!(".batch-shard-{shard}-of-{shards}.lock"))
}

/// Takes the lock of shard `i/n` on `out`: two processes never run the same shard into one
/// folder (different shards may, as a cluster job array does).
fn lock_shard(out: &Path, shard: usize, shards: usize) -> CmdResult<Lock> {
    let path = shard_lock_path(out, shard, shards);
    Lock::acquire(&path).map_err(|r| match r {
        Refused::Held(pid) => input(format!(
            "another imseg batch{} is running shard {shard}/{shards} into {} (lock file {}); \
             wait for it to finish, or remove the lock file if that process is gone",
            pid.map_or_else(String::new, |p| format!(" (pid {p})")),
            out.display(),
            path.display()
        )),
        Refused::Io(e) => Failure::Input(
            anyhow::Error::new(e).context(format!("cannot create lock file {}", path.display())),
        ),
    })
}

/// Claims one model for this process (`OUT/.<name>.lock`), so that no two processes ever
/// segment the same model, whatever shards they were given; `Err` says why it is skipped
/// (another process has it, or it was finished since the folder was scanned).
fn claim_model(ctx: &Context, model: &Model) -> Result<Lock, String> {
    let path = ctx.out.join(format!(".{}.lock", model.name));
    let lock = Lock::acquire(&path).map_err(|r| match r {
        Refused::Held(pid) => format!(
            "being segmented by another process{}, skipped",
            pid.map_or_else(String::new, |p| format!(" (pid {p})"))
        ),
        Refused::Io(e) => format!("cannot create lock file {}: {e}", path.display()),
    })?;
    if finished_line(&ctx.out, model).is_some() {
        return Err("finished by another process meanwhile, skipped".into());
    }
    Ok(lock)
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

/// One stderr log line per model (through the bar, so it is not torn by redraws).
fn log(bar: &ProgressBar, done: usize, total: usize, line: &SummaryLine) {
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
    bar.suspend(|| note(&format!("imseg: [{done}/{total}] {text}")));
}

/// Runs `imseg batch`.
pub fn run(args: &BatchArgs) -> CmdResult {
    let (shard, shards) = match &args.shard {
        Some(s) => parse_shard(s)?,
        None => (0, 1),
    };
    if args.jobs == 0 {
        return Err(input("--jobs must be at least 1"));
    }
    if args.band.band == 0 {
        return Err(input("--band must be at least 1"));
    }
    let all = discover(&args.dir)?;
    let models: Vec<Model> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| i % shards == shard)
        .map(|(_, m)| m.clone())
        .collect();
    std::fs::create_dir_all(&args.out)
        .input_err(format!("cannot create folder {}", args.out.display()))?;
    let _shard_lock = lock_shard(&args.out, shard, shards)?;
    let ctx = context(args)?;
    let summary_path = args.out.join(SUMMARY);
    let appender = Appender::open(summary_path.clone())?;
    let bar = progress_bar(models.len());
    let (todo, skipped) = scan_finished(&ctx, &models, &summary_path, &appender, &bar)?;
    let (failures, elsewhere) = segment_all(
        &ctx,
        &todo,
        skipped,
        models.len(),
        args.jobs,
        &appender,
        &bar,
    );
    bar.finish_and_clear();

    let total = models.len();
    let processed = todo.len() - elsewhere;
    let mut text = format!(
        "{total} models (shard {shard}/{shards} of {}): {} segmented, {} skipped, {} failed; summary in {}\n",
        all.len(),
        processed - failures.len(),
        skipped + elsewhere,
        failures.len(),
        summary_path.display()
    );
    for (i, e) in &failures {
        let _ = writeln!(text, "  {}: {e}", todo[*i].name);
    }
    print_text(&text)?;
    if failures.is_empty() {
        Ok(())
    } else {
        Err(Failure::Runtime(anyhow::anyhow!(
            "{} of {total} models failed (listed above and in {})",
            failures.len(),
            summary_path.display()
        )))
    }
}

/// The options every model runs with, and their settings line (stored with each model, so
/// that resuming never mixes results of different settings).
fn context(args: &BatchArgs) -> CmdResult<Context> {
    // The same options as `segment`; k is set per model.
    let config = segment_options(&args.band, &args.method, &args.segmentation)?
        .config()
        .map_err(input)?;
    let b = &args.band;
    Ok(Context {
        out: args.out.clone(),
        k: args.k,
        config,
        component_split: !args.no_component_split,
        parts: args.parts.then_some(args.parts_format),
        settings: format!(
            "-k {} --band {} --mass {:?} --proxy {} --proxy-threshold {}{} --decimator {:?}{}{}{}",
            args.k.name(),
            b.band,
            b.mass,
            b.proxy,
            b.proxy_threshold,
            if b.full { " --full" } else { "" },
            b.decimator,
            crate::commands::options::method_flags(&args.method),
            crate::commands::options::segmentation_flags(&args.segmentation),
            if args.no_component_split {
                " --no-component-split"
            } else {
                ""
            }
        ),
    })
}

/// The models still to do. A model finished earlier with the same settings is skipped (and
/// its summary line restored if a killed run lost it); with other settings the batch is
/// refused.
fn scan_finished<'m>(
    ctx: &Context,
    models: &'m [Model],
    summary_path: &Path,
    appender: &Appender,
    bar: &ProgressBar,
) -> CmdResult<(Vec<&'m Model>, usize)> {
    let summarized = summarized_models(summary_path);
    let mut skipped = 0usize;
    let mut todo = Vec::new();
    for m in models {
        match finished_line(&ctx.out, m) {
            Some((_, settings)) if settings != ctx.settings => {
                bar.finish_and_clear();
                return Err(input(format!(
                    "{} was made with other settings ({settings}, now {}); use a fresh --out \
                     folder to compare settings",
                    ctx.out.join(format!("{}.json", m.name)).display(),
                    ctx.settings
                )));
            }
            Some((line, _)) => {
                if !summarized.contains(&m.name) {
                    appender.append(&line)?;
                }
                skipped += 1;
                bar.inc(1);
            }
            None => todo.push(m),
        }
    }
    if skipped > 0 {
        bar.suspend(|| {
            note(&format!(
                "imseg: {skipped} of {} models already done in {}, skipped",
                models.len(),
                ctx.out.display()
            ));
        });
    }
    Ok((todo, skipped))
}

/// Segments `todo` on `jobs` threads, each claiming the next model; returns the failures (by
/// position in `todo`, in that order) and how many models another process claimed or
/// finished after the scan.
fn segment_all(
    ctx: &Context,
    todo: &[&Model],
    skipped: usize,
    total: usize,
    jobs: usize,
    appender: &Appender,
    bar: &ProgressBar,
) -> (Vec<(usize, String)>, usize) {
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(skipped);
    let elsewhere = AtomicUsize::new(0);
    let failures: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
    let work = || {
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(model) = todo.get(i) else { break };
            let _claim = match claim_model(ctx, model) {
                Ok(lock) => lock,
                Err(why) => {
                    elsewhere.fetch_add(1, Ordering::Relaxed);
                    let done = finished.fetch_add(1, Ordering::Relaxed) + 1;
                    bar.suspend(|| note(&format!("imseg: [{done}/{total}] {}: {why}", model.name)));
                    bar.inc(1);
                    continue;
                }
            };
            bar.set_message(model.name.clone());
            let mut outcome = process(model, ctx);
            if let Err(f) = appender.append(&outcome.line) {
                outcome.ok = false;
                outcome.line.error.get_or_insert_with(|| message(&f));
            }
            let done = finished.fetch_add(1, Ordering::Relaxed) + 1;
            log(bar, done, total, &outcome.line);
            if !outcome.ok {
                failures
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .push((i, outcome.line.error.clone().unwrap_or_default()));
            }
            bar.inc(1);
        }
    };
    std::thread::scope(|s| {
        for _ in 1..jobs.min(todo.len()) {
            s.spawn(work);
        }
        work();
    });
    let mut failures = failures
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    failures.sort_by_key(|f| f.0);
    (failures, elsewhere.into_inner())
}

/// Means over a group of summary lines.
#[derive(Debug, Default)]
struct Group {
    models: usize,
    evaluated: usize,
    failed: usize,
    /// Sums of the six region metrics over the evaluated models.
    sums: [f64; 6],
    /// Sum and count of the Cut Discrepancy where defined.
    cd: (f64, usize),
    /// Sum and count of k over the segmented models.
    k: (f64, usize),
    seconds: f64,
}

impl Group {
    fn add(&mut self, l: &SummaryLine) {
        self.models += 1;
        self.seconds += l.seconds;
        if l.error.is_some() {
            self.failed += 1;
        }
        if let Some(k) = l.k {
            self.k.0 += k as f64;
            self.k.1 += 1;
        }
        if let Some(m) = &l.metrics {
            self.evaluated += 1;
            let v = [
                m.rand_index_error,
                m.hamming,
                m.hamming_rm,
                m.hamming_rf,
                m.gce,
                m.lce,
            ];
            for (s, x) in self.sums.iter_mut().zip(v) {
                *s += x;
            }
            if let Some(cd) = m.cut_discrepancy {
                self.cd.0 += cd;
                self.cd.1 += 1;
            }
        }
    }

    /// The seven means in table order (NaN when undefined).
    fn means(&self) -> [f64; 7] {
        let n = self.evaluated as f64;
        let mut out = [f64::NAN; 7];
        if self.evaluated > 0 {
            for (o, s) in out.iter_mut().zip(self.sums) {
                *o = s / n;
            }
        }
        if self.cd.1 > 0 {
            out[6] = self.cd.0 / self.cd.1 as f64;
        }
        out
    }

    fn json(&self, name: &str) -> serde_json::Value {
        let m = self.means();
        let v = |x: f64| if x.is_finite() { json!(x) } else { json!(null) };
        json!({
            "category": name,
            "models": self.models,
            "evaluated": self.evaluated,
            "failed": self.failed,
            "mean": if self.evaluated > 0 { json!({
                "rand_index_error": m[0],
                "hamming": m[1],
                "hamming_rm": m[2],
                "hamming_rf": m[3],
                "gce": m[4],
                "lce": m[5],
                "cut_discrepancy": v(m[6]),
            }) } else { json!(null) },
            "mean_k": v(self.k.0 / self.k.1 as f64),
            "seconds": self.seconds,
            "mean_seconds": v(self.seconds / self.models as f64),
        })
    }
}

/// Reads the summary lines of one folder (or of a `.jsonl` file named directly); with the
/// places of incomplete records (lines cut short, as a killed run leaves them: JSON that ends
/// early), which are reported, not fatal. Any other malformed line is an input error.
fn read_summary(dir: &Path) -> CmdResult<(Vec<SummaryLine>, Vec<String>)> {
    let path = if dir.is_dir() {
        dir.join(SUMMARY)
    } else {
        dir.to_path_buf()
    };
    let file = File::open(&path).input_err(format!("cannot open {}", path.display()))?;
    let mut lines = Vec::new();
    let mut incomplete = Vec::new();
    for (i, text) in BufReader::new(file).split(b'\n').enumerate() {
        let text = text.input_err(format!("cannot read {}", path.display()))?;
        let text = String::from_utf8_lossy(&text);
        if text.trim().is_empty() {
            continue;
        }
        match serde_json::from_str::<SummaryLine>(&text) {
            Ok(line) => lines.push(line),
            Err(e) if e.is_eof() => incomplete.push(format!("{}: line {}", path.display(), i + 1)),
            Err(e) => {
                return Err(e).input_err(format!(
                    "{}: line {}: not a summary line",
                    path.display(),
                    i + 1
                ));
            }
        }
    }
    Ok((lines, incomplete))
}

/// The order of categories in the report: the benchmark's, then others by name, `other` last.
fn category_rank(name: &str) -> (usize, String) {
    match CATEGORIES.iter().position(|c| c.2 == name) {
        Some(i) => (i, String::new()),
        None if name == OTHER => (CATEGORIES.len() + 1, String::new()),
        None => (CATEGORIES.len(), name.to_string()),
    }
}

/// Runs `imseg batch-report`.
pub fn report(args: &BatchReportArgs) -> CmdResult {
    // Last line wins per model, across folders in the order given.
    let mut merged: BTreeMap<String, SummaryLine> = BTreeMap::new();
    let mut incomplete = Vec::new();
    for dir in &args.dirs {
        let (read, torn) = read_summary(dir)?;
        for line in read {
            merged.insert(line.model.clone(), line);
        }
        incomplete.extend(torn);
    }
    let mut lines: Vec<SummaryLine> = merged.into_values().collect();
    lines.sort_by_cached_key(|l| natural_key(&l.model));
    let mut groups: BTreeMap<(usize, String), (String, Group)> = BTreeMap::new();
    let mut overall = Group::default();
    for l in &lines {
        groups
            .entry(category_rank(&l.category))
            .or_insert_with(|| (l.category.clone(), Group::default()))
            .1
            .add(l);
        overall.add(l);
    }
    if args.json {
        print_json(&json!({
            "dirs": args.dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>(),
            "categories": groups.values().map(|(name, g)| g.json(name)).collect::<Vec<_>>(),
            "overall": overall.json("overall"),
            "models": lines.iter().map(|l| json!({
                "model": l.model,
                "category": l.category,
                "k": l.k,
                "segments": l.segments,
                "rand_index_error": l.metrics.as_ref().map(|m| m.rand_index_error),
                "error": l.error,
            })).collect::<Vec<_>>(),
            "incomplete_records": incomplete,
        }))?;
        return Ok(());
    }
    let mut rows: Vec<(String, &Group)> = groups.values().map(|(n, g)| (n.clone(), g)).collect();
    rows.push(("overall".to_string(), &overall));
    let width = rows.iter().map(|r| r.0.len()).max().unwrap_or(0).max(8);
    let mut out = String::new();
    let _ = write!(
        out,
        "{:<width$} {:>6} {:>5} {:>6}",
        "category", "models", "eval", "failed"
    );
    for t in METRIC_TITLES {
        let _ = write!(out, " {t:>8}");
    }
    let _ = writeln!(out, " {:>6} {:>9}", "mean k", "s/model");
    for (name, g) in &rows {
        if name == "overall" {
            let _ = writeln!(out, "{}", "-".repeat(width + 21 + 9 * 7 + 17));
        }
        let _ = write!(
            out,
            "{name:<width$} {:>6} {:>5} {:>6}",
            g.models, g.evaluated, g.failed
        );
        for x in g.means() {
            let _ = write!(out, " {:>8}", cell(x));
        }
        let mean_k = if g.k.1 > 0 {
            format!("{:.1}", g.k.0 / g.k.1 as f64)
        } else {
            "-".to_string()
        };
        let _ = writeln!(
            out,
            " {mean_k:>6} {:>9.2}",
            g.seconds / g.models.max(1) as f64
        );
    }
    let failed: Vec<&SummaryLine> = lines.iter().filter(|l| l.error.is_some()).collect();
    for l in failed {
        let _ = writeln!(
            out,
            "failed: {}: {}",
            l.model,
            l.error.as_deref().unwrap_or_default()
        );
    }
    for place in &incomplete {
        let _ = writeln!(
            out,
            "incomplete record: {place} (cut short, as by a killed run; skipped)"
        );
    }
    print_text(&out)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_validate() {
        assert_eq!(parse_shard("0/2").ok(), Some((0, 2)));
        assert_eq!(parse_shard("1/2").ok(), Some((1, 2)));
        for bad in ["2/2", "3/2", "0/0", "1", "a/2", "-1/2", "1/2/3"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn natural_order_sorts_ids_numerically() {
        let mut names = vec!["21", "3", "100", "1_10", "1_9", "b", "a2", "a10", "007"];
        names.sort_by_cached_key(|n| natural_key(n));
        assert_eq!(
            names,
            ["1_9", "1_10", "3", "007", "21", "100", "a2", "a10", "b"]
        );
    }

    #[test]
    fn categories_follow_the_benchmark_ranges() {
        assert_eq!(category_of(1), "human");
        assert_eq!(category_of(20), "human");
        assert_eq!(category_of(21), "cup");
        assert_eq!(category_of(260), "bird");
        assert_eq!(category_of(270), OTHER);
        assert_eq!(category_of(281), "armadillo");
        assert_eq!(category_of(400), "fourleg");
        assert_eq!(category_of(401), OTHER);
        assert_eq!(category_of(0), OTHER);
    }

    #[test]
    fn from_gt_takes_the_most_common_count_then_the_median() {
        let t = |k: u32| (0..k).collect::<Vec<u32>>();
        assert_eq!(model_segments(&[t(3)]), 3);
        // No count repeats: every count ties, the median wins.
        assert_eq!(model_segments(&[t(5), t(2), t(9)]), 5);
        assert_eq!(model_segments(&[t(6), t(4), t(8), t(2)]), 4);
        // The most common count wins over the median.
        assert_eq!(model_segments(&[t(2), t(2), t(5), t(7), t(9)]), 2);
        // Two modes: the one nearer the median (5) wins; equally near, the smaller.
        assert_eq!(model_segments(&[t(2), t(2), t(6), t(6), t(5)]), 6);
        assert_eq!(model_segments(&[t(4), t(4), t(6), t(6), t(5)]), 4);
    }

    #[test]
    fn model_names_drop_format_and_gz() {
        assert_eq!(model_name(Path::new("d/12.off")), "12");
        assert_eq!(model_name(Path::new("d/horse-01.obj.gz")), "horse-01");
        assert_eq!(model_name(Path::new("d/a.b.PLY")), "a.b");
    }

    #[test]
    fn k_rules_parse() {
        assert_eq!(KRule::parse("auto").ok(), Some(KRule::Auto));
        assert_eq!(KRule::parse("from-gt").ok(), Some(KRule::FromGt));
        assert_eq!(KRule::parse("7").ok(), Some(KRule::Fixed(7)));
        assert!(KRule::parse("0").is_err());
        assert!(KRule::parse("many").is_err());
    }
}
