//! Hostile input and hostile use at the command line. First every case of the shared table
//! of hostile files (`imseg_tests::hostile`, one test per concern): `imseg segment` (and
//! `imseg info` for what fails before the pipeline) exits with the case's code and a message
//! naming the file and the element, never a panic, and nothing but the input is left in the
//! folder, unchanged; repairable files succeed and `imseg info` counts the repair. The error
//! kinds are asserted where they arise, in the mesh and segment crates' `hostile.rs`. Then
//! what only the binary meets (issue 20): outputs that are devices, FIFOs, symlinks, folders or
//! the input, closed and full standard streams, all-or-nothing output sets, batch folders with
//! torn summaries and concurrent processes, bounded memory, and input edge cases (BOM, FIFOs and
//! `-`, extreme scales, labels). Every reproducer runs in a temporary folder; device nodes are
//! made there with mknod(1) (never in /dev), and the cases that need root, device nodes or a
//! tmpfs mount say on stderr when they skip.

use crate::common;

use common::{imseg, json, run};

use std::ffi::OsStr;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use imseg_halfedge::generators;
use imseg_tests::hostile::{
    self, Case, Library, REPAIRS, fan, listing, mkfifo, mknod, off_text, three_spheres, tool,
};

/// One case of the table at this layer. A repaired file: `imseg info --json` exits 0 and
/// shows the repairs, faces, components and genera. Any other: `imseg segment` with --seg and
/// --ply outputs in the file's folder exits with the case's code, its message names the file
/// and holds every fragment (and, for a read error, the reader's whole message), no panic, and
/// the folder holds only the input, unchanged; `imseg info` fails the same way unless the
/// pipeline is what refuses the case.
fn check(case: &Case) {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = case.write_in(dir.path());
    let file = case.file;
    let clean_flags: &[&str] = if case.reject_non_manifold {
        &["--reject-non-manifold"]
    } else {
        &[]
    };
    if let Library::Repaired { faces, genus, .. } = &case.library {
        let (code, out, err) = run(imseg()
            .args(["info", "--json"])
            .args(clean_flags)
            .arg(&path));
        assert_eq!(code, 0, "{file}: {err}");
        let v = json(&out);
        for name in REPAIRS {
            assert_eq!(v["cleaning"][name], case.repair(name), "{file}: {name}");
        }
        assert_eq!(v["faces"], *faces, "{file}");
        assert_eq!(v["components"], genus.len(), "{file}");
        assert_eq!(v["genus"], serde_json::json!(genus), "{file}");
        let split =
            case.repair("non_manifold_edges_split") + case.repair("non_manifold_vertices_split");
        assert_eq!(v["manifold_input"], split == 0, "{file}");
        return;
    }
    let fails = |command: &str, code: i32, err: &str| {
        assert_eq!(code, case.exit, "{command} {file}: {err}");
        assert!(
            err.contains(&path.display().to_string()),
            "{command} {file}: the message does not name the file: {err}"
        );
        for f in case.message {
            assert!(
                err.contains(f),
                "{command} {file}: the message lacks {f:?}: {err}"
            );
        }
        assert!(!err.contains("panicked"), "{command} {file}: {err}");
    };
    let (k, band) = (case.k.to_string(), case.band.to_string());
    let (code, _, err) = run(imseg()
        .arg("segment")
        .arg(&path)
        .args(["-k", &k, "--band", &band])
        .args(clean_flags)
        .arg("--seg")
        .arg(dir.path().join("out.seg"))
        .arg("--ply")
        .arg(dir.path().join("out.ply")));
    fails("segment", code, &err);
    if let Library::Read { .. } = case.library {
        let e = imseg_halfedge::io::read_path(&path).unwrap_err();
        assert!(
            err.contains(&e.to_string()),
            "{file}: not the reader's message: {err}"
        );
    }
    let input: Vec<String> = case.bytes.iter().map(|_| file.to_string()).collect();
    assert_eq!(listing(dir.path()), input, "{file}: {err}");
    if let Some(bytes) = &case.bytes {
        assert_eq!(
            &std::fs::read(&path).unwrap(),
            bytes,
            "{file}: input changed"
        );
    }
    if case.fails_before_the_pipeline() {
        let (code, _, err) = run(imseg().arg("info").args(clean_flags).arg(&path));
        fails("info", code, &err);
    }
}

imseg_tests::hostile_tests! {
    check, [hostile::concerns(false), hostile::concerns(true)].concat();
    empty_file,
    header_only,
    truncated_vertex_list,
    truncated_face_list,
    counts_far_larger_than_the_file,
    two_billion_count_claimed_in_a_tiny_file,
    negative_index,
    out_of_range_index,
    nan_and_inf_coordinates,
    non_numeric_tokens,
    binary_ply_with_the_wrong_endianness_declared,
    faces_with_zero_to_two_vertices,
    malformed_ply_headers,
    gzip_that_is_not_gzip_or_is_cut,
    a_long_line_inside_gzip,
    unsupported_or_missing_files,
    four_dimensional_off,
    all_faces_degenerate,
    duplicate_faces,
    three_faces_on_one_edge,
    bow_tie_vertex,
    inconsistent_orientation,
    moebius_strip,
    isolated_vertices_only,
    fewer_vertices_than_k,
    k_larger_than_the_band,
}

// ---- valid but hard meshes, and outputs that would harm the user's files ---------------------

#[test]
fn three_disconnected_components() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("three.off");
    std::fs::write(&mesh, off_text(&three_spheres())).unwrap();
    let seg = dir.path().join("three.seg");
    for k in ["3", "auto"] {
        let (code, _, err) = run(imseg()
            .arg("segment")
            .arg(&mesh)
            .args(["-k", k, "--band", "10", "--seg"])
            .arg(&seg));
        assert_eq!(code, 0, "-k {k}: {err}");
        let labels = imseg_halfedge::io::read_seg_path(&seg).unwrap();
        let per_sphere = generators::icosphere(2).triangles.len();
        assert_eq!(labels.len(), 3 * per_sphere);
        let n_labels = *labels.iter().max().unwrap() as usize + 1;
        let mut owner: Vec<Option<usize>> = vec![None; n_labels];
        for (f, &l) in labels.iter().enumerate() {
            let o = owner[l as usize].get_or_insert(f / per_sphere);
            assert_eq!(*o, f / per_sphere, "-k {k}: label {l} spans two components");
        }
        for c in 0..3 {
            assert!(owner.contains(&Some(c)), "-k {k}: component {c} unlabelled");
        }
    }
}

#[test]
fn proxy_larger_than_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("sphere.off");
    std::fs::write(&mesh, off_text(&generators::icosphere(3))).unwrap();
    let (code, out, err) = run(imseg()
        .args(["spectrum", "--json", "--band", "8"])
        .args(["--proxy-threshold", "100", "--proxy", "1000000"])
        .arg(&mesh));
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!(v["proxy"].is_null(), "solved on the mesh itself: {v}");
    assert_eq!(v["solved_vertices"], 642);
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 8);
}

#[test]
fn unwritable_output_folder() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("sphere.off");
    std::fs::write(&mesh, off_text(&generators::icosphere(1))).unwrap();
    // A "folder" that is a regular file (root can write anywhere, so permissions do not
    // make a folder unwritable in CI).
    let not_a_dir = dir.path().join("plain-file");
    std::fs::write(&not_a_dir, b"x").unwrap();
    for out in [
        not_a_dir.join("out.seg"),
        PathBuf::from("/nonexistent/imseg/out.seg"),
    ] {
        let (code, _, err) = run(imseg()
            .arg("segment")
            .arg(&mesh)
            .args(["-k", "2", "--band", "6", "--seg"])
            .arg(&out));
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(&out.display().to_string()), "{err}");
        assert!(!out.exists());
    }
    assert_eq!(listing(dir.path()), vec!["plain-file", "sphere.off"]);
}

#[test]
fn output_path_equal_to_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("sphere.off");
    let text = off_text(&generators::icosphere(1));
    std::fs::write(&mesh, &text).unwrap();
    for flag in ["--seg", "--ply"] {
        let (code, _, err) = run(imseg()
            .arg("segment")
            .arg(&mesh)
            .args(["-k", "2", "--band", "6", flag])
            .arg(&mesh));
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("refusing to write"), "{err}");
        assert!(err.contains(&mesh.display().to_string()), "{err}");
    }
    // The same file through another spelling of its path.
    let other = dir.path().join(".").join("sphere.off");
    let (code, _, err) = run(imseg()
        .arg("segment")
        .arg(&mesh)
        .args(["-k", "2", "--band", "6", "--seg"])
        .arg(&other));
    assert_eq!(code, 2, "{err}");
    assert_eq!(std::fs::read_to_string(&mesh).unwrap(), text);
    assert_eq!(listing(dir.path()), vec!["sphere.off"]);
}

/// `imseg spectrum` gives finite values and a converged band, or exits 1/2 with a message
/// naming the file and the stage.
fn spectrum_finite_or_named(name: &str, soup: &imseg_halfedge::TriangleSoup) {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join(name);
    std::fs::write(&mesh, off_text(soup)).unwrap();
    let (code, out, err) = run(imseg()
        .args(["spectrum", "--json", "--band", "10"])
        .arg(&mesh));
    if code == 0 {
        let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
        let values: Vec<f64> = v["eigenvalues"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().expect("a finite number (JSON has no NaN)"))
            .collect();
        assert_eq!(values.len(), 10, "{name}: {v}");
        assert_eq!(v["n_converged"], 10, "{name}: {v}");
        assert!(
            values.windows(2).all(|w| w[0] <= w[1]),
            "{name}: {values:?}"
        );
        for r in v["residuals"].as_array().unwrap() {
            assert!(r.as_f64().is_some_and(|r| r <= 1e-6), "{name}: {v}");
        }
    } else {
        assert!(code == 1 || code == 2, "{name}: exit {code}: {err}");
        assert!(err.contains(&mesh.display().to_string()), "{name}: {err}");
    }
}

#[test]
fn a_mesh_full_of_slivers() {
    spectrum_finite_or_named("slivers.off", &generators::sliver_grid(16, 1e-7));
}

#[test]
fn a_fan_of_ten_thousand_triangles() {
    spectrum_finite_or_named("fan.off", &fan(10_000));
}

// ---- issue 20: hostile use of files and streams ------------------------------------------

/// An n × n vertex grid in the z = 0 plane scaled by `scale`, as OBJ text.
fn grid(n: usize, scale: f64) -> String {
    rectangle(n, n, scale)
}

/// An nx × ny vertex grid in the z = 0 plane scaled by `scale`, as OBJ text.
fn rectangle(nx: usize, ny: usize, scale: f64) -> String {
    let mut s = String::new();
    for j in 0..ny {
        for i in 0..nx {
            let _ = writeln!(s, "v {:e} {:e} 0", i as f64 * scale, j as f64 * scale);
        }
    }
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let a = j * nx + i + 1;
            let _ = writeln!(s, "f {a} {} {}", a + 1, a + nx + 1);
            let _ = writeln!(s, "f {a} {} {}", a + nx + 1, a + nx);
        }
    }
    s
}

/// A fresh folder with `grid.obj` (8 × 8, 98 triangles) in it.
fn folder_with_grid() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let mesh = dir.path().join("grid.obj");
    std::fs::write(&mesh, grid(8, 1.0)).expect("write grid");
    (dir, mesh)
}

/// `imseg segment MESH -k 2 --band 6` with `extra` arguments.
fn segment(mesh: &Path, extra: &[&dyn AsRef<OsStr>]) -> (i32, String, String) {
    run(imseg()
        .arg("segment")
        .arg(mesh)
        .args(["-k", "2", "--band", "6"])
        .args(extra.iter().map(|a| a.as_ref())))
}

fn is_char_device(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_char_device())
}

// 1. Outputs that exist and are not regular files are written through, never replaced.

#[test]
fn a_full_device_as_output_fails_and_stays_a_device() {
    let (dir, mesh) = folder_with_grid();
    let full = dir.path().join("myfull");
    if !mknod(&full, 1, 7) {
        return;
    }
    let (code, _, err) = segment(&mesh, &[&"--seg", &full]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert_eq!(err.matches("cannot write").count(), 1, "{err}");
    assert!(is_char_device(&full), "myfull was replaced");
    assert_eq!(listing(dir.path()), vec!["grid.obj", "myfull"]);
}

#[test]
fn a_null_device_fifo_and_symlink_as_outputs() {
    let (dir, mesh) = folder_with_grid();
    let null = dir.path().join("mynull");
    if mknod(&null, 1, 3) {
        let (code, _, err) = segment(&mesh, &[&"--seg", &null]);
        assert_eq!(code, 0, "{err}");
        assert!(is_char_device(&null), "mynull was replaced");
    }
    let fifo = dir.path().join("labels.fifo");
    if mkfifo(&fifo) {
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).expect("read the FIFO"))
        };
        let (code, _, err) = segment(&mesh, &[&"--seg", &fifo]);
        assert_eq!(code, 0, "{err}");
        let labels = reader.join().expect("reader");
        assert_eq!(
            labels.lines().count(),
            98,
            "one label per face through the FIFO"
        );
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }
    // A symlink is followed: the link stays, its target gets the labels.
    std::fs::create_dir(dir.path().join("real")).unwrap();
    let target = dir.path().join("real").join("g.seg");
    std::fs::write(&target, "old\n").unwrap();
    let link = dir.path().join("link.seg");
    std::os::unix::fs::symlink("real/g.seg", &link).unwrap();
    let (code, _, err) = segment(&mesh, &[&"--seg", &link]);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(&target).unwrap().lines().count(),
        98
    );
    assert_eq!(
        listing(&dir.path().join("real")),
        vec!["g.seg"],
        "no temporaries"
    );
}

// 2. Standard output and error never panic.

#[test]
fn a_closed_stdout_ends_quietly_with_exit_0() {
    let (_dir, mesh) = folder_with_grid();
    for args in [
        &["info"][..],
        &["info", "--json"],
        &["segment", "-k", "2", "--band", "6"],
    ] {
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader); // closed before imseg writes: every write gets EPIPE
        let out = imseg()
            .args(args)
            .arg(&mesh)
            .stdout(writer)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(err.is_empty(), "quiet: {err}");
    }
}

#[test]
fn a_full_stdout_is_exit_1_and_a_full_stderr_keeps_the_exit_code() {
    let (dir, mesh) = folder_with_grid();
    let full = dir.path().join("myfull");
    if !mknod(&full, 1, 7) {
        return;
    }
    let open = || std::fs::OpenOptions::new().write(true).open(&full).unwrap();
    let out = imseg()
        .args(["segment", "-k", "2", "--band", "6"])
        .arg(&mesh)
        .stdout(open())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot write to standard output: No space left on device"),
        "{err}"
    );
    let out = imseg()
        .args(["info"])
        .arg(dir.path().join("nope.off"))
        .stderr(open())
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "an input error, not a panic (101)"
    );
}

// 3. Two outputs of one command naming the same file are refused before any work.

#[test]
fn two_outputs_naming_one_file_are_refused() {
    let (dir, mesh) = folder_with_grid();
    let s = dir.path().join("s.out");
    let other = dir.path().join(".").join("s.out");
    for (a, b) in [(&s, &s), (&s, &other)] {
        let (code, _, err) = segment(&mesh, &[&"--seg", &a, &"--ply", &b]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("refusing to write"), "{err}");
        assert!(!err.contains("band of"), "refused before any work: {err}");
    }
    let x = dir.path().join("x");
    let (code, _, err) = run(imseg()
        .arg("band")
        .arg(&mesh)
        .args(["--levels", "30"])
        .arg("--csv")
        .arg(&x)
        .arg("--plot")
        .arg(&x));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("two outputs of this command name it"), "{err}");
    assert_eq!(listing(dir.path()), vec!["grid.obj"]);
}

// 4. All or nothing; a folder as output is refused before the solve.

#[test]
fn a_folder_as_output_is_refused_before_the_solve_with_one_message() {
    let (dir, mesh) = folder_with_grid();
    let folder = dir.path().join("d");
    std::fs::create_dir(&folder).unwrap();
    let (code, out, err) = segment(&mesh, &[&"--seg", &folder]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "no report: the solve did not run");
    assert_eq!(
        err.trim(),
        format!(
            "imseg: error: cannot write {}: it is a folder",
            folder.display()
        )
    );
}

#[test]
fn when_one_output_fails_none_appears() {
    let (dir, mesh) = folder_with_grid();
    let full = dir.path().join("myfull");
    if mknod(&full, 1, 7) {
        let seg = dir.path().join("g.seg");
        let (code, _, err) = segment(&mesh, &[&"--seg", &seg, &"--ply", &full]);
        assert_eq!(code, 1, "{err}");
        assert!(!seg.exists(), "g.seg appeared although the PLY failed");
        assert_eq!(listing(dir.path()), vec!["grid.obj", "myfull"]);
    }
    // The reproducer: a 12 KB tmpfs that holds the labels but not the PLY.
    let small = dir.path().join("small");
    std::fs::create_dir(&small).unwrap();
    let mount: [&dyn AsRef<OsStr>; 6] = [&"-t", &"tmpfs", &"-o", &"size=12k", &"tmpfs", &small];
    if !tool("mount", &mount, "the 12 KB tmpfs case") {
        return;
    }
    let big = dir.path().join("big.obj");
    std::fs::write(&big, grid(24, 1.0)).unwrap();
    let (seg, ply) = (small.join("g.seg"), small.join("g.ply"));
    let (code, _, err) = segment(&big, &[&"--seg", &seg, &"--ply", &ply]);
    let left = listing(&small);
    let _ = Command::new("umount").arg(&small).status();
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert!(left.is_empty(), "left on the tmpfs: {left:?}");
}

// 5. Batch: torn summary lines, shard locks, no model done twice.

/// A batch input folder with two grid models.
fn batch_folder(root: &Path) -> PathBuf {
    let input = root.join("in");
    std::fs::create_dir(&input).unwrap();
    std::fs::write(input.join("a.obj"), grid(6, 1.0)).unwrap();
    std::fs::write(input.join("b.obj"), grid(7, 1.0)).unwrap();
    input
}

fn batch(input: &Path, out: &Path, extra: &[&str]) -> (i32, String, String) {
    run(imseg()
        .arg("batch")
        .arg(input)
        .arg("--out")
        .arg(out)
        .args(["-k", "2", "--band", "6"])
        .args(extra))
}

#[test]
fn a_torn_summary_line_is_one_incomplete_record_and_resume_repairs_it() {
    let dir = tempfile::tempdir().unwrap();
    let input = batch_folder(dir.path());
    let out = dir.path().join("out");
    let (code, _, err) = batch(&input, &out, &[]);
    assert_eq!(code, 0, "{err}");
    // Killed in the middle of the second line: it has no newline and ends early.
    let summary = out.join("summary.jsonl");
    let text = std::fs::read_to_string(&summary).unwrap();
    let first = text.find('\n').unwrap() + 1;
    std::fs::write(&summary, &text[..first + 30]).unwrap();
    let (code, report, err) = run(imseg().arg("batch-report").arg(&out).arg("--json"));
    assert_eq!(code, 0, "{err}");
    let v = json(&report);
    assert_eq!(v["incomplete_records"].as_array().unwrap().len(), 1, "{v}");
    assert_eq!(v["overall"]["models"], 1);
    let (code, human, _) = run(imseg().arg("batch-report").arg(&out));
    assert_eq!(code, 0);
    assert!(human.contains("incomplete record"), "{human}");
    // Resume: the torn line is ended, its model's line written again from its .json, and
    // no model is segmented again.
    let (code, text, err) = batch(&input, &out, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("0 segmented, 2 skipped"), "{text}");
    let (code, report, err) = run(imseg().arg("batch-report").arg(&out).arg("--json"));
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&report)["overall"]["models"], 2);
    let lines = std::fs::read_to_string(&summary).unwrap();
    assert!(lines.ends_with('\n'));
    assert_eq!(
        lines.lines().count(),
        3,
        "two good lines and the ended torn one"
    );
}

#[test]
fn the_same_shard_twice_is_refused_other_shards_and_stale_locks_work() {
    let dir = tempfile::tempdir().unwrap();
    let input = batch_folder(dir.path());
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    // A live holder (this test process) of shard 0/2.
    let me = std::process::id();
    std::fs::write(out.join(".batch-shard-0-of-2.lock"), format!("{me}\n")).unwrap();
    let (code, _, err) = batch(&input, &out, &["--shard", "0/2"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&format!("pid {me}")), "{err}");
    assert!(err.contains("shard 0/2"), "{err}");
    // Shard 1/2 into the same folder works meanwhile (a cluster job array).
    let (code, text, err) = batch(&input, &out, &["--shard", "1/2"]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("1 segmented"), "{text}");
    // A model held by another live process is not done twice.
    std::fs::write(out.join(".batch-shard-0-of-2.lock"), "4000000000\n").unwrap();
    std::fs::write(out.join(".a.lock"), format!("{me}\n")).unwrap();
    let (code, text, err) = batch(&input, &out, &["--shard", "0/2"]);
    assert_eq!(code, 0, "stale shard lock taken over: {err}");
    assert!(err.contains("being segmented by another process"), "{err}");
    assert!(text.contains("0 segmented, 1 skipped"), "{text}");
    assert!(!out.join("a.json").exists());
    // Released: the model is done on the next run, and no lock file is left behind.
    std::fs::remove_file(out.join(".a.lock")).unwrap();
    let (code, text, err) = batch(&input, &out, &["--shard", "0/2"]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("1 segmented"), "{text}");
    assert!(
        !listing(&out).iter().any(|n| n.ends_with(".lock")),
        "{:?}",
        listing(&out)
    );
}

// 6. and 7. Memory bounded by the input (7., a gzip with one huge line, is in the table).

#[test]
fn pictures_beyond_the_framebuffer_cap_are_refused_before_allocating() {
    let (dir, mesh) = folder_with_grid();
    let png = dir.path().join("b.png");
    for (size, views) in [("8192", "1"), ("1024", "64")] {
        let (code, _, err) = run(imseg()
            .arg("render")
            .arg(&mesh)
            .arg("-o")
            .arg(&png)
            .args(["--size", size, "--views", views]));
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("more than the 67108864 a picture may have"),
            "{err}"
        );
    }
    assert!(!png.exists());
}

// 8. to 10. Input edge cases.

#[test]
fn a_byte_order_mark_does_not_drop_the_first_vertex() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("b.obj");
    let tet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    std::fs::write(
        &path,
        [&b"\xEF\xBB\xBF"[..], tet.as_bytes(), b"v 5 5 5\n"].concat(),
    )
    .unwrap();
    let (code, out, err) = run(imseg().arg("info").arg("--json").arg(&path));
    assert_eq!(code, 0, "{err}");
    let area = json(&out)["surface_area"].as_f64().unwrap();
    assert!((area - (1.5 + 0.75f64.sqrt())).abs() < 1e-12, "area {area}");
}

#[test]
fn fifos_and_standard_input_are_streamed() {
    let (dir, mesh) = folder_with_grid();
    let text = std::fs::read_to_string(&mesh).unwrap();
    let fifo = dir.path().join("p.obj");
    if mkfifo(&fifo) {
        let writer = {
            let (fifo, text) = (fifo.clone(), text.clone());
            std::thread::spawn(move || std::fs::write(fifo, text).unwrap())
        };
        let (code, out, err) = run(imseg().arg("info").arg("--json").arg(&fifo));
        writer.join().unwrap();
        assert_eq!(code, 0, "{err}");
        assert_eq!(json(&out)["faces"], 98);
    }
    let from_stdin = |extra: &[&str]| {
        let mut child = imseg()
            .args(["info", "--json", "-"])
            .args(extra)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        let text = text.clone();
        let feeder = std::thread::spawn(move || {
            use std::io::Write;
            let _ = stdin.write_all(text.as_bytes());
        });
        let out = child.wait_with_output().unwrap();
        feeder.join().unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, out, err) = from_stdin(&["--format", "obj"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out)["faces"], 98);
    let (code, _, err) = from_stdin(&[]);
    assert_eq!(code, 2);
    assert!(err.contains("needs --format"), "{err}");
}

#[test]
fn the_proxy_is_checked_only_when_it_is_used() {
    let (_dir, mesh) = folder_with_grid();
    // 64 vertices: below the proxy threshold, and with --full; a proxy of 4 is never built.
    for extra in [&[][..], &["--full"]] {
        let (code, out, err) = run(imseg()
            .args(["spectrum", "--json", "--band", "8", "--proxy", "4"])
            .args(extra)
            .arg(&mesh));
        assert_eq!(code, 0, "{extra:?}: {err}");
        assert_eq!(json(&out)["eigenvalues"].as_array().unwrap().len(), 8);
    }
    // Above the threshold the proxy is used, and a proxy of 4 cannot hold 8.
    let (code, _, err) = run(imseg()
        .args([
            "spectrum",
            "--band",
            "8",
            "--proxy",
            "4",
            "--proxy-threshold",
            "10",
        ])
        .arg(&mesh));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--proxy 4 cannot hold a band of 8"), "{err}");
}

// 11. Extreme coordinate scales.

#[test]
fn extreme_scales_segment_like_the_unit_grid() {
    let dir = tempfile::tempdir().unwrap();
    let labels = |scale: f64, method: &str| {
        // Not a square: the first nonzero eigenvalue is simple, so the 2-split is well defined.
        let mesh = dir.path().join(format!("g{scale:e}.obj"));
        std::fs::write(&mesh, rectangle(10, 5, scale)).unwrap();
        let seg = dir.path().join(format!("g{scale:e}-{method}.seg"));
        let (code, _, err) = segment(&mesh, &[&"--seg", &seg, &"--method", &method]);
        assert_eq!(code, 0, "scale {scale:e}: {err}");
        std::fs::read_to_string(seg).unwrap()
    };
    for method in ["kmeans", "parts"] {
        let unit = labels(1.0, method);
        if method == "kmeans" {
            assert_eq!(unit.lines().filter(|l| *l == "0").count(), 36, "{unit}");
        }
        for scale in [1e-160, 1e154, 1e300] {
            assert_eq!(labels(scale, method), unit, "{method}, scale {scale:e}");
        }
    }
}

#[test]
fn info_of_a_huge_mesh_has_a_finite_diagonal_and_the_area_logarithm() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("huge.obj");
    std::fs::write(&mesh, grid(8, 1e300)).unwrap();
    let (code, out, err) = run(imseg().arg("info").arg("--json").arg(&mesh));
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let diagonal = v["bounding_box_diagonal"].as_f64().unwrap();
    assert!(
        (diagonal / (7e300 * 2f64.sqrt()) - 1.0).abs() < 1e-12,
        "{diagonal}"
    );
    // 49e600 is beyond f64: no number, but its logarithm.
    assert!(v["surface_area"].is_null(), "{v}");
    let log = v["surface_area_log10"].as_f64().unwrap();
    assert!((log - (49f64.log10() + 600.0)).abs() < 1e-9, "{log}");
    let (code, human, _) = run(imseg().arg("info").arg(&mesh));
    assert_eq!(code, 0);
    assert!(
        human.contains("surface area 4.900000e601 (outside the normal f64 range)"),
        "{human}"
    );
    let tiny = dir.path().join("tiny.obj");
    std::fs::write(&tiny, grid(8, 1e-160)).unwrap();
    let (code, out, err) = run(imseg().arg("info").arg("--json").arg(&tiny));
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out)["faces"], 98, "no face dropped as degenerate");
}

// 13. and 14. Messages (12., 4OFF, is in the table).

#[test]
fn out_of_range_labels_and_quad_counts() {
    // (A 4OFF file is a case of the table: `four_dimensional_off`.)
    let (dir, mesh) = folder_with_grid();
    let seg = dir.path().join("big.seg");
    std::fs::write(&seg, "0\n4294967296\n").unwrap();
    let png = dir.path().join("r.png");
    let (code, _, err) = run(imseg()
        .arg("render")
        .arg(&mesh)
        .arg("--seg")
        .arg(&seg)
        .arg("-o")
        .arg(&png)
        .args(["--size", "16"]));
    assert_eq!(code, 2);
    assert!(
        err.contains("line 2: label 4294967296 out of range"),
        "{err}"
    );
    assert_eq!(
        err.matches(&seg.display().to_string()).count(),
        1,
        "not doubled: {err}"
    );

    // Six quads (a cube): twelve triangles.
    let cube = dir.path().join("cube.obj");
    std::fs::write(
        &cube,
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
         f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n",
    )
    .unwrap();
    let six = dir.path().join("six.seg");
    std::fs::write(&six, "0\n0\n1\n1\n2\n2\n").unwrap();
    let (code, _, err) = run(imseg()
        .arg("eval")
        .arg("--mesh")
        .arg(&cube)
        .arg(&six)
        .arg(&six));
    assert_eq!(code, 2);
    assert!(
        err.contains("6 labels, but") && err.contains("has 6 faces in the file, 12 triangles"),
        "{err}"
    );
}

#[test]
fn an_unreachable_tolerance_warns_and_says_so_in_json() {
    let (_dir, mesh) = folder_with_grid();
    let (code, out, err) = segment(&mesh, &[&"--json", &"--tol", &"1e-300"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out)["tolerance_met"], false);
    assert!(
        err.contains("warning: --tol 1e-300 was not reached"),
        "{err}"
    );
    let (code, out, err) = segment(&mesh, &[&"--json"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out)["tolerance_met"], true);
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn an_unwelded_soup_gets_the_weld_hint() {
    let dir = tempfile::tempdir().unwrap();
    // The 8 × 8 grid with every triangle on vertices of its own.
    let text = grid(8, 1.0);
    let positions: Vec<&str> = text.lines().filter(|l| l.starts_with("v ")).collect();
    let mut soup = String::new();
    let mut n = 0;
    for face in text.lines().filter(|l| l.starts_with("f ")) {
        for corner in face.split_whitespace().skip(1) {
            soup.push_str(positions[corner.parse::<usize>().unwrap() - 1]);
            soup.push('\n');
        }
        let _ = writeln!(soup, "f {} {} {}", n + 1, n + 2, n + 3);
        n += 3;
    }
    let mesh = dir.path().join("soup.obj");
    std::fs::write(&mesh, soup).unwrap();
    // A failure gets the hint after its message.
    let (code, _, err) = run(imseg()
        .arg("segment")
        .arg(&mesh)
        .args(["-k", "50", "--band", "6"]));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("larger than the band"), "{err}");
    assert!(
        err.contains("vertices share their position") && err.contains("--weld"),
        "{err}"
    );
    // A result in pieces gets it on stderr.
    let (code, _, err) = segment(&mesh, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("--weld joins them"), "{err}");
    let (code, _, err) = segment(&mesh, &[&"--weld"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("--weld"), "welded: no hint: {err}");
}
