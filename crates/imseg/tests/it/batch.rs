//! `imseg eval`, `imseg batch` and `imseg batch-report` through the binary: metrics of a
//! segmentation against itself, label-count errors, a PSB-like folder segmented with
//! `-k from-gt`, resuming, sharding, merging the shards and recording failures; and the
//! cluster and big-machine scripts (`scripts/slurm-batch.sh`, `scripts/parallel-batch.sh`)
//! running four shards at once into one folder.

use crate::common;

use common::{cat, imseg, json, run};

use std::fmt::Write as _;
use std::path::Path;

fn summary(dir: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(dir.join("summary.jsonl"))
        .expect("summary.jsonl exists")
        .lines()
        .map(|l| serde_json::from_str(l).expect("each line is JSON"))
        .collect()
}

const METRICS: [&str; 7] = [
    "rand_index_error",
    "hamming",
    "hamming_rm",
    "hamming_rf",
    "gce",
    "lce",
    "cut_discrepancy",
];

#[test]
fn eval_of_a_segmentation_against_itself_is_zero_and_against_one_segment_is_not() {
    let dir = tempfile::tempdir().unwrap();
    let pred = dir.path().join("cat4.seg");
    let (code, _, err) = run(imseg()
        .args(["segment", "-k", "4", "--seg"])
        .arg(&pred)
        .arg(cat()));
    assert_eq!(code, 0, "{err}");

    let (code, out, err) = run(imseg()
        .args(["eval", "--json", "--mesh"])
        .arg(cat())
        .arg(&pred)
        .arg(&pred)
        .arg(&pred));
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["faces"], 15894);
    assert_eq!(v["truths"].as_array().unwrap().len(), 2);
    for key in METRICS {
        assert_eq!(v["mean"][key], 0.0, "{key}: {v}");
        assert_eq!(v["truths"][0][key], 0.0, "{key}: {v}");
    }

    // One segment as the truth: the 4-part prediction splits pairs the truth keeps together.
    let zero = dir.path().join("zero.seg");
    std::fs::write(&zero, "0\n".repeat(15894)).unwrap();
    let (code, out, err) = run(imseg()
        .args(["eval", "--json", "--mesh"])
        .arg(cat())
        .arg(&pred)
        .arg(&zero));
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let ri = v["mean"]["rand_index_error"].as_f64().unwrap();
    assert!(ri > 0.0 && ri < 1.0, "{v}");
    assert_eq!(v["truths"][0]["segments"], 1);
    // Every predicted segment refines the single truth segment: GCE = LCE = 0 one way.
    assert_eq!(v["mean"]["lce"], 0.0, "{v}");
    assert!(v["mean"]["cut_discrepancy"].is_null(), "no truth cut: {v}");

    // The human report has a row per truth and the mean.
    let (code, out, err) = run(imseg()
        .args(["eval", "--mesh"])
        .arg(cat())
        .arg(&pred)
        .arg(&zero));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("zero.seg") && out.contains("mean") && out.contains("1-RI"));
}

#[test]
fn eval_names_a_file_with_the_wrong_label_count() {
    let dir = tempfile::tempdir().unwrap();
    let short = dir.path().join("short.seg");
    std::fs::write(&short, "0\n1\n2\n").unwrap();
    let good = dir.path().join("good.seg");
    std::fs::write(&good, "0\n".repeat(15894)).unwrap();
    let (code, _, err) = run(imseg()
        .args(["eval", "--mesh"])
        .arg(cat())
        .arg(&good)
        .arg(&short));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("short.seg") && err.contains("15894"), "{err}");
}

/// A closed UV ellipsoid along x (semi-axes 3, 1, 1) with `rings` latitude bands and
/// `sectors` longitudes, as OFF text, and the x coordinate of every face centroid.
fn ellipsoid(rings: usize, sectors: usize) -> (String, Vec<f64>) {
    let mut p: Vec<[f64; 3]> = vec![[3.0, 0.0, 0.0]];
    for r in 1..rings {
        let t = std::f64::consts::PI * r as f64 / rings as f64;
        for s in 0..sectors {
            let f = std::f64::consts::TAU * s as f64 / sectors as f64;
            p.push([3.0 * t.cos(), t.sin() * f.cos(), t.sin() * f.sin()]);
        }
    }
    p.push([-3.0, 0.0, 0.0]);
    let ring = |r: usize, s: usize| (1 + (r - 1) * sectors + s % sectors) as u32;
    let south = (p.len() - 1) as u32;
    let mut t: Vec<[u32; 3]> = Vec::new();
    for s in 0..sectors {
        t.push([0, ring(1, s + 1), ring(1, s)]);
        for r in 1..rings - 1 {
            t.push([ring(r, s), ring(r, s + 1), ring(r + 1, s + 1)]);
            t.push([ring(r, s), ring(r + 1, s + 1), ring(r + 1, s)]);
        }
        t.push([south, ring(rings - 1, s), ring(rings - 1, s + 1)]);
    }
    let mut off = format!("OFF\n{} {} 0\n", p.len(), t.len());
    for v in &p {
        let _ = writeln!(off, "{} {} {}", v[0], v[1], v[2]);
    }
    for f in &t {
        let _ = writeln!(off, "3 {} {} {}", f[0], f[1], f[2]);
    }
    let cx = t
        .iter()
        .map(|f| f.iter().map(|&v| p[v as usize][0]).sum::<f64>() / 3.0)
        .collect();
    (off, cx)
}

fn seg_text(labels: impl Iterator<Item = u32>) -> String {
    labels.map(|l| format!("{l}\n")).collect()
}

/// A PSB-like folder: `off/1.off` (human) with truths of 2, 2 and 3 segments (median 2) and
/// `off/21.off` (cup) with one truth of 3 segments.
fn psb_like(root: &Path) {
    std::fs::create_dir_all(root.join("off")).unwrap();
    for (id, rings, sectors, parts) in [(1, 12, 16, &[2, 2, 3][..]), (21, 10, 14, &[3][..])] {
        let (off, cx) = ellipsoid(rings, sectors);
        std::fs::write(root.join("off").join(format!("{id}.off")), off).unwrap();
        let seg = root.join("seg").join(id.to_string());
        std::fs::create_dir_all(&seg).unwrap();
        for (annotator, &n) in parts.iter().enumerate() {
            let labels = cx.iter().map(|&x| match n {
                2 => u32::from(x > 0.0),
                _ => u32::from(x > -1.0) + u32::from(x > 1.0),
            });
            std::fs::write(seg.join(format!("{id}_{annotator}.seg")), seg_text(labels)).unwrap();
        }
    }
}

#[test]
fn batch_segments_a_psb_folder_resumes_shards_and_reports() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("psb");
    psb_like(&data);
    let out = tmp.path().join("all");
    let (code, stdout, err) = batch(&data, &out, &["-k", "from-gt", "--jobs", "2"]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("2 segmented"), "{stdout}");
    for name in ["1", "21"] {
        assert!(out.join(format!("{name}.seg")).is_file());
        let report = json(&std::fs::read_to_string(out.join(format!("{name}.json"))).unwrap());
        assert_eq!(report["k_rule"], "from-gt");
        assert!(report["metrics"].is_object(), "{report}");
    }
    let mut lines = summary(&out);
    lines.sort_by_key(|l| l["model"].as_str().unwrap().len());
    assert_eq!(lines.len(), 2);
    let (human, cup) = (&lines[0], &lines[1]);
    assert_eq!(
        (&human["model"], &human["category"]),
        (&"1".into(), &"human".into())
    );
    assert_eq!(
        (&cup["model"], &cup["category"]),
        (&"21".into(), &"cup".into())
    );
    assert_eq!(human["k"], 2, "median of 2, 2, 3: {human}");
    assert_eq!(cup["k"], 3);
    assert_eq!(human["truths"], 3);
    assert_eq!(human["faces"], 2 * 16 * 11);
    for l in &lines {
        assert!(l["error"].is_null(), "{l}");
        let ri = l["metrics"]["rand_index_error"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&ri), "{l}");
    }
    // The .seg has one label per face of the file.
    let labels = std::fs::read_to_string(out.join("1.seg")).unwrap();
    assert_eq!(labels.lines().count(), 2 * 16 * 11);

    // Resuming: both are done, nothing is redone, the summary keeps its two lines.
    let before = std::fs::read(out.join("1.json")).unwrap();
    let (code, stdout, err) = batch(&data, &out, &["-k", "from-gt"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("2 skipped") && stdout.contains("0 segmented"),
        "{stdout}"
    );
    assert_eq!(summary(&out).len(), 2);
    assert_eq!(std::fs::read(out.join("1.json")).unwrap(), before);
    // Resuming with other settings would mix results: refused, naming the file.
    let (code, _, err) = batch(&data, &out, &["-k", "3"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("1.json") && err.contains("other settings"),
        "{err}"
    );

    // Shards partition the list, and their results equal the unsharded ones.
    let shard = |i: usize| {
        let dir = tmp.path().join(format!("shard{i}"));
        let (code, _, err) = batch(
            &data,
            &dir,
            &["-k", "from-gt", "--shard", &format!("{i}/2")],
        );
        assert_eq!(code, 0, "{err}");
        dir
    };
    let (s0, s1) = (shard(0), shard(1));
    let models = |d: &Path| -> Vec<String> {
        summary(d)
            .iter()
            .map(|l| l["model"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(models(&s0), ["1"]);
    assert_eq!(models(&s1), ["21"]);
    assert_eq!(
        std::fs::read(s0.join("1.seg")).unwrap(),
        std::fs::read(out.join("1.seg")).unwrap()
    );
    assert_eq!(
        std::fs::read(s1.join("21.seg")).unwrap(),
        std::fs::read(out.join("21.seg")).unwrap()
    );

    // The report merges the shards.
    let (code, stdout, err) = run(imseg().arg("batch-report").arg(&s0).arg(&s1));
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("human") && stdout.contains("cup") && stdout.contains("overall"),
        "{stdout}"
    );
    let (code, stdout, err) = run(imseg().args(["batch-report", "--json"]).arg(&s0).arg(&s1));
    assert_eq!(code, 0, "{err}");
    let v = json(&stdout);
    assert_eq!(v["overall"]["models"], 2);
    assert_eq!(v["overall"]["evaluated"], 2);
    let cats: Vec<&str> = v["categories"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["category"].as_str().unwrap())
        .collect();
    assert_eq!(cats, ["human", "cup"]);
    let mean = |l: &serde_json::Value| l["metrics"]["rand_index_error"].as_f64().unwrap();
    let overall = v["overall"]["mean"]["rand_index_error"].as_f64().unwrap();
    assert!((overall - (mean(human) + mean(cup)) / 2.0).abs() < 1e-12);
}

/// A PSB-like folder of eight ellipsoids of different resolutions (two per category of ids
/// 1, 21, 41, 61), each with truths of 2 and 3 segments along x.
fn psb_eight(root: &Path) {
    std::fs::create_dir_all(root.join("off")).unwrap();
    for (i, id) in [1, 2, 21, 22, 41, 42, 61, 62].into_iter().enumerate() {
        let (off, cx) = ellipsoid(8 + i, 10 + i);
        std::fs::write(root.join("off").join(format!("{id}.off")), off).unwrap();
        let seg = root.join("seg").join(id.to_string());
        std::fs::create_dir_all(&seg).unwrap();
        let two = cx.iter().map(|&x| u32::from(x > 0.0));
        let three = cx.iter().map(|&x| u32::from(x > -1.0) + u32::from(x > 1.0));
        std::fs::write(seg.join(format!("{id}_0.seg")), seg_text(two)).unwrap();
        std::fs::write(seg.join(format!("{id}_1.seg")), seg_text(three)).unwrap();
    }
}

/// `imseg batch DATA --out OUT ARGS…`: exit code, stdout, stderr.
fn batch(data: &Path, out: &Path, args: &[&str]) -> (i32, String, String) {
    run(imseg()
        .arg("batch")
        .arg(data)
        .arg("--out")
        .arg(out)
        .args(args))
}

/// `batch-report --json` of `dir` less what differs between runs: the folder names and the
/// wall times.
fn report_without_times(dir: &Path) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.retain(|k, _| k != "dirs" && !k.contains("seconds"));
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let (code, stdout, err) = run(imseg().args(["batch-report", "--json"]).arg(dir));
    assert_eq!(code, 0, "{err}");
    let mut v = json(&stdout);
    strip(&mut v);
    v
}

fn script(name: &str) -> std::process::Command {
    let mut c = std::process::Command::new("bash");
    c.arg(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scripts")
            .join(name),
    )
    .env("IMSEG", env!("CARGO_BIN_EXE_imseg"))
    .env("RAYON_NUM_THREADS", "1");
    c
}

#[test]
fn four_concurrent_shards_into_one_folder_report_as_one_process() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("psb");
    psb_eight(&data);
    let one = tmp.path().join("one");
    let (code, _, err) = batch(&data, &one, &["-k", "from-gt"]);
    assert_eq!(code, 0, "{err}");
    let expected = report_without_times(&one);
    assert_eq!(expected["overall"]["models"], 8, "{expected}");
    let same_outputs = |dir: &Path, how: &str| {
        assert_eq!(report_without_times(dir), expected, "{how}");
        for id in [1, 2, 21, 22, 41, 42, 61, 62] {
            let seg = format!("{id}.seg");
            assert_eq!(
                std::fs::read(dir.join(&seg)).unwrap(),
                std::fs::read(one.join(&seg)).unwrap(),
                "{how}: {seg}"
            );
        }
    };

    // Four Slurm array tasks at once (as the scheduler starts them), then the report job.
    let slurm = tmp.path().join("slurm");
    let tasks: Vec<_> = (0..4)
        .map(|i| {
            script("slurm-batch.sh")
                .args(["shard"])
                .arg(&data)
                .arg(&slurm)
                .args(["--", "-k", "from-gt"])
                .env("SLURM_ARRAY_TASK_ID", i.to_string())
                .env("SLURM_ARRAY_TASK_COUNT", "4")
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .expect("bash runs")
        })
        .collect();
    for t in tasks {
        let out = t.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let (code, stdout, err) = run(script("slurm-batch.sh").arg("report").arg(&slurm));
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("overall") && slurm.join("report.json").is_file());
    same_outputs(&slurm, "slurm array");

    // One big machine: GNU parallel when installed, and the xargs fallback in any case.
    let runners: &[&str] = if std::process::Command::new("parallel")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
    {
        &["parallel", "xargs"]
    } else {
        eprintln!(
            "GNU parallel is not installed: only the xargs -P runner of parallel-batch.sh is tested"
        );
        &["xargs"]
    };
    for runner in runners {
        let dir = tmp.path().join(runner);
        let (code, _, err) = run(script("parallel-batch.sh")
            .arg(&data)
            .arg(&dir)
            .args(["4", "--", "-k", "from-gt"])
            .env("RUNNER", runner));
        assert_eq!(code, 0, "{runner}: {err}");
        assert!(
            err.contains(if *runner == "parallel" {
                "GNU parallel"
            } else {
                "xargs -P"
            }),
            "{err}"
        );
        same_outputs(&dir, runner);
    }
}

#[test]
fn bad_shards_and_k_are_usage_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("psb");
    psb_like(&data);
    for args in [
        ["--shard", "3/2"],
        ["--shard", "two"],
        ["-k", "from-the-moon"],
    ] {
        let (code, _, err) = run(imseg()
            .arg("batch")
            .arg(&data)
            .arg("--out")
            .arg(tmp.path().join("out"))
            .args(args));
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(args[0]), "{err}");
    }
}

#[test]
fn a_model_without_truth_fails_from_gt_and_the_batch_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("flat");
    std::fs::create_dir_all(data.join("seg").join("a")).unwrap();
    let (off, cx) = ellipsoid(10, 12);
    std::fs::write(data.join("a.off"), &off).unwrap();
    std::fs::write(data.join("b.off"), &off).unwrap();
    std::fs::write(
        data.join("seg").join("a").join("a_0.seg"),
        seg_text(cx.iter().map(|&x| u32::from(x > 0.0))),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let (code, stdout, err) = batch(&data, &out, &["-k", "from-gt"]);
    assert_eq!(code, 1, "{stdout}{err}");
    let lines = summary(&out);
    assert_eq!(lines.len(), 2);
    let (a, b) = if lines[0]["model"] == "a" {
        (&lines[0], &lines[1])
    } else {
        (&lines[1], &lines[0])
    };
    assert!(a["error"].is_null() && a["metrics"].is_object(), "{a}");
    assert_eq!(a["category"], "other");
    assert!(b["error"].as_str().unwrap().contains("from-gt"), "{b}");
    assert!(b["metrics"].is_null());
    assert!(out.join("a.json").is_file() && !out.join("b.json").exists());
}

#[test]
fn batch_writes_the_parts_of_every_model_into_its_folder() {
    let dir = tempfile::tempdir().unwrap();
    let meshes = dir.path().join("meshes");
    std::fs::create_dir(&meshes).unwrap();
    std::fs::copy(cat(), meshes.join("a.obj")).unwrap();
    std::fs::copy(cat(), meshes.join("b.obj")).unwrap();
    let out = dir.path().join("out");
    let (code, _, err) = batch(
        &meshes,
        &out,
        &["-k", "3", "--parts", "--parts-format", "stl"],
    );
    assert_eq!(code, 0, "{err}");
    for model in ["a", "b"] {
        let folder = out.join(model);
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(folder.join(format!("{model}.parts.json"))).unwrap(),
        )
        .unwrap();
        let parts = summary["parts"].as_array().unwrap();
        assert!(!parts.is_empty());
        let mut faces = 0;
        for p in parts {
            let file = std::path::PathBuf::from(p["file"].as_str().unwrap());
            assert!(file.starts_with(&folder) && file.extension().unwrap() == "stl");
            let bytes = std::fs::read(&file).unwrap();
            let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as u64;
            assert_eq!(n, p["faces"].as_u64().unwrap());
            faces += n;
        }
        assert_eq!(faces, 15894, "every face of {model} in one part");
    }
}

#[test]
fn batch_takes_the_segmentation_flags_of_segment_and_records_them() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("psb");
    psb_eight(&data);
    let out = tmp.path().join("out");
    let flags = [
        "--method",
        "kmeans",
        "--gap-rule",
        "relative",
        "--embedding",
        "scaled",
        "--tol",
        "1e-7",
    ];
    let (code, _, err) = run(imseg()
        .arg("batch")
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .args(["-k", "auto"])
        .args(flags));
    assert_eq!(code, 0, "{err}");
    let first = summary(&out).into_iter().next().expect("a model");
    let model = first["model"].as_str().expect("model name").to_string();
    let record = json(&std::fs::read_to_string(out.join(format!("{model}.json"))).unwrap());
    let settings = record["settings"].as_str().expect("settings");
    for f in [
        "--method kmeans",
        "--gap-rule relative",
        "--embedding scaled",
        "--tol 1e-7",
    ] {
        assert!(settings.contains(f), "{settings}");
    }
    // A bad value is refused by the library's check, before any model runs.
    let (code, _, err) = run(imseg()
        .arg("batch")
        .arg(&data)
        .arg("--out")
        .arg(tmp.path().join("bad"))
        .arg("--tol=-1"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--tol must be positive"), "{err}");
}
