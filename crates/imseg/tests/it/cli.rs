//! The command line as a user meets it: exit codes, messages naming the file and line, outputs
//! that appear only on success and never over the input, byte-identical results across thread
//! counts.

use crate::common;

use common::{cat, imseg, json, run};

#[test]
fn info_reports_the_bundled_cat() {
    let (code, out, err) = run(imseg().args(["info", "--json"]).arg(cat()));
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["vertices"], 7949);
    assert_eq!(v["faces"], 15894);
    assert_eq!(v["edges"], 7949 + 15894 - 2); // closed genus 0: V − E + F = 2
    assert_eq!(v["genus"], serde_json::json!([0]));
    assert_eq!(v["closed"], true);
    assert_eq!(v["components"], 1);
}

#[test]
fn a_missing_file_is_an_input_error_naming_it() {
    let (code, _, err) = run(imseg().args(["info", "/nonexistent/mesh.off"]));
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/mesh.off"), "{err}");
}

#[test]
fn a_bad_index_names_the_face_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.off");
    std::fs::write(&path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n").unwrap();
    let (code, _, err) = run(imseg().arg("info").arg(&path));
    assert_eq!(code, 2);
    assert!(err.contains("bad.off") && err.contains("line 6"), "{err}");
}

#[test]
fn usage_errors_exit_2() {
    let (code, _, _) = run(imseg().args(["segment", "--no-such-flag"]));
    assert_eq!(code, 2);
    let (code, _, err) = run(imseg().args(["segment", "-k", "many"]).arg(cat()));
    assert_eq!(code, 2);
    assert!(err.contains("-k"), "{err}");
}

#[test]
fn spectrum_json_has_the_band() {
    let (code, out, err) = run(imseg()
        .args(["spectrum", "--json", "--band", "12"])
        .arg(cat()));
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["vertices"], 7949);
    let values: Vec<f64> = serde_json::from_value(v["eigenvalues"].clone()).unwrap();
    let residuals: Vec<f64> = serde_json::from_value(v["residuals"].clone()).unwrap();
    assert_eq!(values.len(), 12);
    assert_eq!(residuals.len(), 12);
    assert!(
        values.windows(2).all(|w| w[0] <= w[1]),
        "ascending: {values:?}"
    );
    assert!(values[0].abs() < 1e-8 * values[11]);
    assert!(v["proxy"]["vertices"].as_u64().unwrap() <= 2000);
}

#[test]
fn output_over_the_input_is_refused_and_the_input_is_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("cat.obj");
    std::fs::copy(cat(), &mesh).unwrap();
    let before = std::fs::read(&mesh).unwrap();
    let (code, _, err) = run(imseg()
        .args(["segment", "-k", "4"])
        .arg(&mesh)
        .arg("--seg")
        .arg(&mesh));
    assert_eq!(code, 2);
    assert!(err.contains("input"), "{err}");
    assert_eq!(std::fs::read(&mesh).unwrap(), before);
}

#[test]
fn an_unwritable_output_folder_is_an_input_error_and_nothing_appears() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("missing/labels.seg");
    let (code, _, err) = run(imseg()
        .args(["segment", "-k", "4"])
        .arg(cat())
        .arg("--seg")
        .arg(&out));
    assert_eq!(code, 2);
    assert!(err.contains("missing"), "{err}");
    assert!(!out.exists());
}

#[test]
fn segment_writes_seg_and_ply_and_is_identical_across_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let mut segs = Vec::new();
    for threads in ["1", "2"] {
        let seg = dir.path().join(format!("cat{threads}.seg"));
        let ply = dir.path().join(format!("cat{threads}.ply"));
        let (code, out, err) = run(imseg()
            .env("RAYON_NUM_THREADS", threads)
            .args(["segment", "-k", "6", "--json"])
            .arg(cat())
            .arg("--seg")
            .arg(&seg)
            .arg("--ply")
            .arg(&ply));
        assert_eq!(code, 0, "{err}");
        let v = json(&out);
        assert_eq!(v["chosen_k"], 6);
        let text = std::fs::read_to_string(&seg).unwrap();
        assert_eq!(text.lines().count(), 15894, "one label per input face");
        let ply_bytes = std::fs::read(&ply).unwrap();
        assert!(ply_bytes.starts_with(b"ply\nformat binary_little_endian 1.0\n"));
        segs.push(text);
        // No temporary files are left next to the outputs.
        let leftovers: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| !e.file_name().to_string_lossy().starts_with("cat"))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }
    assert_eq!(segs[0], segs[1], "labels depend on the thread count");
}

#[test]
fn the_default_run_writes_into_a_fresh_folder() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("data")).unwrap();
    std::fs::copy(cat(), dir.path().join("data/cat.obj")).unwrap();
    let (code, out, err) = run(imseg().current_dir(dir.path()).arg("segment"));
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("imseg-out-cat"), "{err}");
    assert!(out.contains("segments"), "{out}");
    for f in ["cat.seg", "cat.ply", "cat.json"] {
        assert!(
            dir.path().join("imseg-out-cat").join(f).is_file(),
            "{f} missing"
        );
    }
    // A second run does not overwrite the first.
    let (code, _, err) = run(imseg().current_dir(dir.path()).arg("segment"));
    assert_eq!(code, 0, "{err}");
    assert!(dir.path().join("imseg-out-cat-2/cat.seg").is_file());
}

#[test]
fn a_proxy_too_small_for_the_band_is_refused() {
    let (code, _, err) = run(imseg().args(["spectrum", "--proxy", "3"]).arg(cat()));
    assert_eq!(code, 2);
    assert!(err.contains("--proxy 3") && err.contains("band"), "{err}");
}

/// A binary built without the `meshopt` feature refuses `--decimator meshopt` as an input error
/// that says why, on every command that takes the flag, before anything is decimated.
#[cfg(not(feature = "meshopt"))]
#[test]
fn decimator_meshopt_without_the_feature_is_an_input_error() {
    // In a fresh folder: `segment` without outputs would write into the working directory.
    let dir = tempfile::tempdir().unwrap();
    for command in ["spectrum", "segment", "band"] {
        let (code, _, err) = run(imseg()
            .current_dir(dir.path())
            .args([command, "--decimator", "meshopt"])
            .arg(cat()));
        assert_eq!(code, 2, "{command}: {err}");
        assert!(
            err.contains("--decimator meshopt") && err.contains("without the `meshopt` feature"),
            "{command}: {err}"
        );
        assert!(!err.contains("panicked"), "{command}: {err}");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no outputs"
    );
}

#[test]
fn proxy_tol_sets_the_proxy_band_tolerance() {
    let band = |tol: &str| {
        let (code, out, err) = run(imseg()
            .args(["spectrum", "--json", "--proxy-tol", tol])
            .arg(cat()));
        assert_eq!(code, 0, "{err}");
        json(&out)
    };
    let (strict, loose) = (band("1e-10"), band("1e-7"));
    let applications = |v: &serde_json::Value| {
        v["solver"]["operator_applications"]
            .as_u64()
            .expect("the report counts operator applications")
    };
    assert!(
        applications(&loose) < applications(&strict),
        "{loose} against {strict}"
    );
    let values = |v: &serde_json::Value| -> Vec<f64> {
        serde_json::from_value(v["eigenvalues"].clone()).unwrap()
    };
    assert_eq!(values(&loose).len(), 40, "{loose}");
    assert_eq!(values(&loose).len(), values(&strict).len());
    for (x, y) in values(&loose).iter().zip(values(&strict)) {
        assert!(
            (x - y).abs() <= 1e-10 * y.abs().max(1e-3),
            "{x} against {y}"
        );
    }
    let (code, _, err) = run(imseg().args(["spectrum", "--proxy-tol", "0"]).arg(cat()));
    assert_eq!(code, 2);
    assert!(err.contains("--proxy-tol"), "{err}");
}

#[test]
fn segment_is_byte_identical_across_runs_and_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("torus.off");
    std::fs::write(
        &mesh,
        imseg_tests::hostile::off_text(&imseg_halfedge::generators::torus(2.0, 0.6, 40, 16)),
    )
    .unwrap();
    let mut outputs = Vec::new();
    for (i, threads) in ["2", "1", "2"].into_iter().enumerate() {
        let seg = dir.path().join(format!("run{i}.seg"));
        let ply = dir.path().join(format!("run{i}.ply"));
        let (code, _, err) = run(imseg()
            .env("RAYON_NUM_THREADS", threads)
            .arg("segment")
            .arg(&mesh)
            .args(["-k", "4", "--band", "12", "--seg"])
            .arg(&seg)
            .arg("--ply")
            .arg(&ply));
        assert_eq!(code, 0, "{err}");
        outputs.push((std::fs::read(&seg).unwrap(), std::fs::read(&ply).unwrap()));
    }
    assert!(!outputs[0].0.is_empty());
    assert_eq!(outputs[0], outputs[1], "1 thread vs 2 threads");
    assert_eq!(outputs[0], outputs[2], "two runs on 2 threads");
}
