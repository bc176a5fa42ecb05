//! Summaries read back and merged without the binary: the last line of a model wins across
//! folders, records cut short are reported and skipped, and a line that is not a summary line
//! is an error naming its place.

use imseg_eval::{EvalError, Quiet, Shard, merge, read_summary, run_batch};

use crate::common::flat;

#[test]
fn torn_records_are_reported_and_the_next_run_starts_a_fresh_line() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("flat");
    flat(&data, &["a", "b"]);
    let out = tmp.path().join("out");
    let mut options = imseg_eval::BatchOptions::default();
    options.k = imseg_eval::KRule::Fixed(2);
    run_batch(&data, &out, Shard::ALL, &options, &Quiet).unwrap();
    // A run killed in the middle of b's line: its .json is gone, its line cut short.
    let path = out.join("summary.jsonl");
    let text = std::fs::read_to_string(&path).unwrap();
    let first = text.lines().next().unwrap();
    std::fs::write(&path, format!("{first}\n{{\"model\":\"b\",\"cat")).unwrap();
    std::fs::remove_file(out.join("b.json")).unwrap();

    let read = read_summary(&out).unwrap();
    assert_eq!(read.lines.len(), 1);
    assert_eq!(read.incomplete, [format!("{}: line 2", path.display())]);

    let done = run_batch(&data, &out, Shard::ALL, &options, &Quiet).unwrap();
    assert_eq!((done.segmented, done.skipped_earlier), (1, 1));
    let read = read_summary(&out).unwrap();
    let names: Vec<&str> = read.lines.iter().map(|l| l.model.as_str()).collect();
    assert_eq!(names, ["a", "b"], "b's line on a line of its own");
    assert_eq!(read.incomplete.len(), 1, "the torn record stays, reported");
    let report = merge(&[out]).unwrap();
    assert_eq!(report.overall.models, 2);
    assert_eq!(report.incomplete_records, read.incomplete);
    let table = imseg_eval::table::report_table(&report);
    assert!(table.contains("incomplete record: "), "{table}");
}

#[test]
fn the_last_line_of_a_model_wins_across_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let line = |model: &str, k: usize, error: Option<&str>| {
        serde_json::json!({
            "model": model, "category": "other", "file": "", "vertices": null, "faces": null,
            "k": k, "segments": k, "truths": 0, "seconds": 1.0, "metrics": null, "error": error,
        })
        .to_string()
    };
    let first = tmp.path().join("first.jsonl");
    let second = tmp.path().join("second.jsonl");
    std::fs::write(
        &first,
        format!(
            "{}\n{}\n",
            line("m10", 3, Some("boom")),
            line("m9", 4, None)
        ),
    )
    .unwrap();
    std::fs::write(&second, format!("{}\n", line("m10", 5, None))).unwrap();
    let report = merge(&[first.clone(), second.clone()]).unwrap();
    let rows: Vec<(&str, Option<usize>)> = report
        .models
        .iter()
        .map(|m| (m.model.as_str(), m.k))
        .collect();
    assert_eq!(rows, [("m9", Some(4)), ("m10", Some(5))], "natural order");
    assert_eq!(
        report.overall.failed, 0,
        "the rerun's line replaced the failure"
    );
    assert_eq!(report.overall.mean_k, Some(4.5));
    assert_eq!(report.overall.evaluated, 0);
    assert!(report.overall.mean.is_none());
    // The other order: the failure is the last word.
    let report = merge(&[second, first]).unwrap();
    assert_eq!(report.overall.failed, 1);
    assert!(imseg_eval::table::report_table(&report).contains("failed: m10: boom"));
}

#[test]
fn a_line_that_is_not_a_summary_line_is_an_input_error() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("s.jsonl");
    std::fs::write(&path, "{\"a\":1}\n").unwrap();
    let e = read_summary(&path).unwrap_err();
    assert!(
        matches!(&e, EvalError::NotASummaryLine { line: 1, .. }),
        "{e}"
    );
    assert!(e.is_input_error());
    let e = merge(&[tmp.path().join("missing")]).unwrap_err();
    assert!(matches!(e, EvalError::OpenSummary { .. }), "{e}");
}
