//! The batch engine without the binary: outputs and summary of a run, resuming (skip, restore
//! a lost line, refuse other settings), shards into one folder and into several, the number of
//! jobs, failures recorded per model, and the shard lock.

use std::path::Path;

use imseg_eval::{
    Batch, BatchOptions, EvalError, KRule, Quiet, Shard, discover, merge, read_summary, run_batch,
};

use crate::common::{Recorder, flat, psb, without_times};

fn from_gt() -> BatchOptions {
    let mut o = BatchOptions::default();
    o.k = KRule::FromGt;
    o.settings = "-k from-gt".into();
    o
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn a_batch_writes_every_model_and_its_summary_line() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("psb");
    psb(&data, &[1, 21]);
    let out = tmp.path().join("out");
    let progress = Recorder::default();
    let done = run_batch(&data, &out, Shard::ALL, &from_gt(), &progress).unwrap();
    assert_eq!((done.models, done.segmented), (2, 2));
    assert_eq!((done.skipped_earlier, done.skipped_elsewhere), (0, 0));
    assert!(done.failures.is_empty(), "{:?}", done.failures);
    assert_eq!(
        progress.sorted(),
        ["finished 1", "finished 21", "started 1", "started 21"]
    );
    let summary = read_summary(&out).unwrap();
    assert!(summary.incomplete.is_empty());
    let names: Vec<&str> = summary.lines.iter().map(|l| l.model.as_str()).collect();
    assert_eq!(names, ["1", "21"], "one job: list order");
    for line in &summary.lines {
        assert_eq!(line.k, Some(2), "{line:?}");
        assert_eq!((line.truths, line.faces), (2, Some(320)), "{line:?}");
        assert!(line.error.is_none(), "{line:?}");
        let m = line.metrics.expect("scored");
        assert!((0.0..=1.0).contains(&m.rand_index_error), "{m:?}");
        let seg = String::from_utf8(read(&out.join(format!("{}.seg", line.model)))).unwrap();
        assert_eq!(seg.lines().count(), 320);
        let report: serde_json::Value =
            serde_json::from_slice(&read(&out.join(format!("{}.json", line.model)))).unwrap();
        assert_eq!(report["settings"], "-k from-gt");
        assert_eq!(report["k_rule"], "from-gt");
        assert_eq!(report["truths"].as_array().unwrap().len(), 2);
        assert_eq!(report["summary"], serde_json::to_value(line).unwrap());
    }
    // The shard lock is gone with the batch; the model locks with their models.
    let hidden: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
}

#[test]
fn resuming_skips_finished_models_restores_lost_lines_and_refuses_other_settings() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("psb");
    psb(&data, &[1, 2, 3]);
    let out = tmp.path().join("out");
    run_batch(&data, &out, Shard::ALL, &from_gt(), &Quiet).unwrap();
    let before: Vec<Vec<u8>> = ["1", "2", "3"]
        .iter()
        .map(|n| read(&out.join(format!("{n}.json"))))
        .collect();

    // A run killed between a model's .json and its summary line: the line is restored.
    let summary_path = out.join("summary.jsonl");
    let text = String::from_utf8(read(&summary_path)).unwrap();
    let kept: String = text.lines().take(2).map(|l| format!("{l}\n")).collect();
    std::fs::write(&summary_path, kept).unwrap();

    let progress = Recorder::default();
    let again = run_batch(&data, &out, Shard::ALL, &from_gt(), &progress).unwrap();
    assert_eq!((again.segmented, again.skipped_earlier), (0, 3));
    assert_eq!(
        progress.sorted(),
        ["resumed 3/3", "skipped 1", "skipped 2", "skipped 3"]
    );
    let lines = read_summary(&out).unwrap().lines;
    let names: Vec<&str> = lines.iter().map(|l| l.model.as_str()).collect();
    assert_eq!(names, ["1", "2", "3"], "the lost line of 3 is back");
    for (n, b) in ["1", "2", "3"].iter().zip(&before) {
        assert_eq!(
            &read(&out.join(format!("{n}.json"))),
            b,
            "{n} is not redone"
        );
    }

    // A model removed is redone, the others skipped.
    std::fs::remove_file(out.join("2.json")).unwrap();
    let redo = run_batch(&data, &out, Shard::ALL, &from_gt(), &Quiet).unwrap();
    assert_eq!((redo.segmented, redo.skipped_earlier), (1, 2));
    assert_eq!(
        read(&out.join("2.seg")).len(),
        read(&out.join("1.seg")).len()
    );

    // Other settings would mix results: refused before any model runs, naming the file.
    let mut fixed = from_gt();
    fixed.k = KRule::Fixed(3);
    fixed.settings = "-k 3".into();
    let e = run_batch(&data, &out, Shard::ALL, &fixed, &Quiet).unwrap_err();
    assert!(
        matches!(&e, EvalError::OtherSettings { was, now, .. } if was == "-k from-gt" && now == "-k 3"),
        "{e}"
    );
    assert!(e.is_input_error());
    assert!(
        e.to_string()
            .contains("1.json was made with other settings"),
        "{e}"
    );
}

#[test]
fn shards_into_separate_folders_merge_to_the_one_process_report() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("psb");
    psb(&data, &[1, 2, 21, 22, 41]);
    let one = tmp.path().join("one");
    run_batch(&data, &one, Shard::ALL, &from_gt(), &Quiet).unwrap();
    let expected =
        without_times(serde_json::to_value(merge(std::slice::from_ref(&one)).unwrap()).unwrap());
    assert_eq!(expected["overall"]["models"], 5, "{expected}");

    let shards: Vec<_> = (0..3)
        .map(|i| {
            let dir = tmp.path().join(format!("shard{i}"));
            let done =
                run_batch(&data, &dir, Shard::new(i, 3).unwrap(), &from_gt(), &Quiet).unwrap();
            assert_eq!(done.segmented, [2, 2, 1][i]);
            dir
        })
        .collect();
    let merged = merge(&shards).unwrap();
    assert_eq!(
        without_times(serde_json::to_value(&merged).unwrap()),
        expected
    );
    // Each model's labels are the one-process run's.
    for m in discover(&data).unwrap() {
        let seg = format!("{}.seg", m.name);
        let dir = shards
            .iter()
            .find(|d| d.join(&seg).exists())
            .expect("a shard has it");
        assert_eq!(read(&dir.join(&seg)), read(&one.join(&seg)), "{seg}");
    }
    // The table has a row per category and the overall one.
    let table = imseg_eval::table::report_table(&merged);
    for row in ["human", "cup", "glasses", "overall"] {
        assert!(table.lines().any(|l| l.starts_with(row)), "{table}");
    }
}

#[test]
fn shards_sharing_a_folder_and_more_jobs_give_the_same_results() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("psb");
    psb(&data, &[1, 2, 21, 22]);
    let one = tmp.path().join("one");
    run_batch(&data, &one, Shard::ALL, &from_gt(), &Quiet).unwrap();
    let expected =
        without_times(serde_json::to_value(merge(std::slice::from_ref(&one)).unwrap()).unwrap());

    // Two shards, one after the other, into one folder; then a rerun of everything with two
    // jobs, which finds every model done.
    let shared = tmp.path().join("shared");
    for i in 0..2 {
        run_batch(
            &data,
            &shared,
            Shard::new(i, 2).unwrap(),
            &from_gt(),
            &Quiet,
        )
        .unwrap();
    }
    let mut two_jobs = from_gt();
    two_jobs.jobs = 2;
    let rerun = run_batch(&data, &shared, Shard::ALL, &two_jobs, &Quiet).unwrap();
    assert_eq!((rerun.segmented, rerun.skipped_earlier), (0, 4));
    let merged = merge(std::slice::from_ref(&shared)).unwrap();
    assert_eq!(
        without_times(serde_json::to_value(&merged).unwrap()),
        expected
    );

    // Two jobs from scratch: the same labels.
    let jobs = tmp.path().join("jobs");
    let done = run_batch(&data, &jobs, Shard::ALL, &two_jobs, &Quiet).unwrap();
    assert_eq!(done.segmented, 4);
    for name in ["1", "2", "21", "22"] {
        let seg = format!("{name}.seg");
        assert_eq!(read(&jobs.join(&seg)), read(&one.join(&seg)), "{seg}");
    }
}

#[test]
fn a_failing_model_is_recorded_and_the_batch_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("flat");
    flat(&data, &["a", "b"]);
    // a has a truth, b none: -k from-gt cannot run b.
    std::fs::create_dir_all(data.join("seg").join("a")).unwrap();
    let faces = 320;
    let truth: String = (0..faces)
        .map(|f| format!("{}\n", u32::from(f < 160)))
        .collect();
    std::fs::write(data.join("seg").join("a").join("a_0.seg"), truth).unwrap();
    let out = tmp.path().join("out");
    let done = run_batch(&data, &out, Shard::ALL, &from_gt(), &Quiet).unwrap();
    assert_eq!(done.segmented, 1);
    assert_eq!(done.failures.len(), 1);
    let (name, why) = &done.failures[0];
    assert_eq!(name, "b");
    assert!(
        why.ends_with("b.off: -k from-gt needs ground truth, and there is no .seg in seg/b"),
        "{why}"
    );
    let lines = read_summary(&out).unwrap().lines;
    let b = lines.iter().find(|l| l.model == "b").unwrap();
    assert_eq!(b.error.as_deref(), Some(why.as_str()));
    assert!(b.metrics.is_none());
    assert!(out.join("a.json").is_file() && !out.join("b.json").exists());
    // A rerun retries the failed model only.
    let again = run_batch(&data, &out, Shard::ALL, &from_gt(), &Quiet).unwrap();
    assert_eq!((again.skipped_earlier, again.failures.len()), (1, 1));
}

#[test]
fn one_shard_of_a_folder_runs_in_one_process_at_a_time() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let held = Batch::open(&out, Shard::ALL).unwrap();
    let e = Batch::open(&out, Shard::ALL).unwrap_err();
    assert!(matches!(e, EvalError::ShardBusy { .. }), "{e}");
    assert!(
        e.to_string().contains(&format!(
            "(pid {}) is running shard 0/1",
            std::process::id()
        )),
        "{e}"
    );
    // Another shard of the same folder may run beside it.
    let other = Batch::open(&out, Shard::new(1, 2).unwrap()).unwrap();
    drop((held, other));
    Batch::open(&out, Shard::ALL).expect("released on drop");
}

#[test]
fn a_model_claimed_by_another_process_is_passed_over() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("flat");
    flat(&data, &["a", "b"]);
    let out = tmp.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    // A lock held by a running process (this one) on model a.
    std::fs::write(out.join(".a.lock"), format!("{}\n", std::process::id())).unwrap();
    let progress = Recorder::default();
    let mut options = BatchOptions::default();
    options.k = KRule::Fixed(2);
    let done = run_batch(&data, &out, Shard::ALL, &options, &progress).unwrap();
    assert_eq!((done.segmented, done.skipped_elsewhere), (1, 1));
    assert!(
        progress.sorted().contains(&format!(
            "passed a: being segmented by another process (pid {}), skipped",
            std::process::id()
        )),
        "{:?}",
        progress.sorted()
    );
    assert!(!out.join("a.json").exists() && out.join("b.json").exists());
}
