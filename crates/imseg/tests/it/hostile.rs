//! Hostile input at the command line (issue 7): each bad file makes `imseg segment` exit 2
//! with a message naming the file and the line or element, and no output file appears (the
//! tempdir holds only the input afterwards). Repairable files (duplicates, non-manifold
//! elements, flipped faces) succeed and `imseg info` counts the repair; with
//! `--reject-non-manifold` they are input errors naming the edge or vertex. The exact error
//! kinds are asserted at the library level in `tests/tests/hostile.rs`.

use crate::common;

use common::{imseg, run};

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use imseg_halfedge::{TriangleSoup, generators};

/// Exact OFF text of a soup (shortest round-trip decimals).
fn off(soup: &TriangleSoup) -> String {
    let mut s = format!("OFF\n{} {} 0\n", soup.positions.len(), soup.triangles.len());
    for [x, y, z] in &soup.positions {
        let _ = writeln!(s, "{x} {y} {z}");
    }
    for [a, b, c] in &soup.triangles {
        let _ = writeln!(s, "3 {a} {b} {c}");
    }
    s
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("list tempdir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Writes `data` as `name` in a fresh tempdir, runs `imseg segment` on it with `extra` flags
/// and --seg/--ply outputs in the same folder; asserts exit 2, a message naming the file and
/// containing every fragment, and that nothing but the input is left in the folder.
fn segment_fails(name: &str, data: &[u8], extra: &[&str], fragments: &[&str]) -> String {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join(name);
    std::fs::write(&path, data).expect("write input");
    let mut defaults = Vec::new();
    if !extra.contains(&"-k") {
        defaults.extend(["-k", "2"]);
    }
    if !extra.contains(&"--band") {
        defaults.extend(["--band", "6"]);
    }
    let (code, _, err) = run(imseg()
        .arg("segment")
        .arg(&path)
        .args(defaults)
        .args(extra)
        .arg("--seg")
        .arg(dir.path().join("out.seg"))
        .arg("--ply")
        .arg(dir.path().join("out.ply")));
    assert_eq!(code, 2, "{name}: {err}");
    assert!(
        err.contains(&path.display().to_string()),
        "{name}: message does not name the file: {err}"
    );
    for f in fragments {
        assert!(err.contains(f), "{name}: message lacks {f:?}: {err}");
    }
    assert_eq!(listing(dir.path()), vec![name.to_string()], "{name}: {err}");
    assert_eq!(std::fs::read(&path).unwrap(), data, "{name}: input changed");
    err
}

/// `imseg info --json` on `data` written as `name`, with `extra` flags: (exit code, JSON or
/// stderr).
fn info(name: &str, data: &[u8], extra: &[&str]) -> (i32, serde_json::Value, String) {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join(name);
    std::fs::write(&path, data).expect("write input");
    let (code, out, err) = run(imseg().args(["info", "--json"]).args(extra).arg(&path));
    let v = serde_json::from_str(out.trim()).unwrap_or(serde_json::Value::Null);
    (code, v, err)
}

const TRIANGLE: &str = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";

/// A comment line that pads a file, so that the size check (which counts the shortest
/// possible lines) lets it through to the error the test is about.
const PAD: &str = "# padding so that the size check passes; the error is elsewhere\n";

#[test]
fn empty_file() {
    segment_fails("empty.off", b"", &[], &["line 1", "empty file"]);
    segment_fails("empty.ply", b"", &[], &["line 1", "empty file"]);
    // OBJ has no header: an empty OBJ reads as no faces.
    segment_fails("empty.obj", b"", &[], &["the file holds no faces"]);
}

#[test]
fn header_only() {
    // From a file the size is known: the count cannot fit, before anything is read.
    segment_fails(
        "header.off",
        b"OFF\n3 1 0\n",
        &[],
        &["header claims 3 vertices but at most 0 are possible"],
    );
    segment_fails(
        "header.off",
        format!("OFF\n3 1 0\n{PAD}").as_bytes(),
        &[],
        &["file ends after 0 of 3 vertices"],
    );
}

#[test]
fn truncated_vertex_list() {
    segment_fails(
        "vertices.off",
        b"OFF\n4 1 0\n0 0 0\n1 0 0\n",
        &[],
        &["header claims 4 vertices but at most 2 are possible"],
    );
    segment_fails(
        "vertices.off",
        format!("OFF\n4 1 0\n0 0 0\n1 0 0\n{PAD}").as_bytes(),
        &[],
        &["file ends after 2 of 4 vertices"],
    );
}

#[test]
fn truncated_face_list() {
    segment_fails(
        "faces.off",
        b"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        &[],
        &["header claims 2 faces but at most 1 are possible"],
    );
    segment_fails(
        "faces.off",
        format!("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n{PAD}").as_bytes(),
        &[],
        &["file ends after 1 of 2 faces"],
    );
}

#[test]
fn counts_far_larger_than_the_file() {
    segment_fails(
        "big.off",
        b"OFF\n100000 200000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        &[],
        &["header claims 100000 vertices"],
    );
}

#[test]
fn two_billion_count_claimed_in_a_tiny_file() {
    segment_fails(
        "liar.off",
        b"OFF\n2000000000 1 0\n0 0 0\n",
        &[],
        &["header claims 2000000000 vertices but at most 1"],
    );
    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n\
        property float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0\0\0\0\0\0\0\0\0";
    segment_fails("liar.ply", ply, &[], &["header claims 2000000000 vertices"]);
}

#[test]
fn negative_index() {
    segment_fails(
        "negative.off",
        format!("{TRIANGLE}3 0 -1 2\n").as_bytes(),
        &[],
        &["vertex index -1 out of range in face 0 (line 6)"],
    );
    segment_fails(
        "negative.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -1 -2 -4\n",
        &[],
        &["vertex index -4 out of range in face 1 (line 5)"],
    );
}

#[test]
fn out_of_range_index() {
    segment_fails(
        "range.off",
        format!("{TRIANGLE}3 0 1 3\n").as_bytes(),
        &[],
        &["vertex index 3 out of range in face 0 (line 6)"],
    );
}

#[test]
fn nan_and_inf_coordinates() {
    segment_fails(
        "nan.off",
        b"OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
        &[],
        &["non-finite coordinate in vertex 1 (line 4)"],
    );
    segment_fails(
        "inf.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n",
        &[],
        &["non-finite coordinate in vertex 2 (line 3)"],
    );
}

#[test]
fn non_numeric_tokens() {
    segment_fails(
        "words.off",
        b"OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
        &[],
        &["line 4", "\"zero\""],
    );
    segment_fails(
        "words.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 c\n",
        &[],
        &["line 4", "\"c\""],
    );
}

#[test]
fn binary_ply_with_the_wrong_endianness_declared() {
    let tet = generators::tetrahedron();
    let mut b = b"ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\n\
        property float y\nproperty float z\nelement face 4\n\
        property list uchar int vertex_indices\nend_header\n"
        .to_vec();
    for p in &tet.positions {
        for c in p {
            b.extend_from_slice(&(*c as f32).to_le_bytes());
        }
    }
    for t in &tet.triangles {
        b.push(3);
        for i in t {
            b.extend_from_slice(&(*i as i32).to_le_bytes());
        }
    }
    segment_fails(
        "endian.ply",
        &b,
        &[],
        &["vertex index 16777216 out of range in face 0 (4 vertices)"],
    );
}

#[test]
fn faces_with_zero_to_two_vertices() {
    for (arity, line) in [(0, "0"), (1, "1 0"), (2, "2 0 1")] {
        segment_fails(
            &format!("arity{arity}.off"),
            format!("{TRIANGLE}{line} {PAD}").as_bytes(),
            &[],
            &[&format!("face 0 has {arity} vertices (line 6)")],
        );
    }
    // Unpadded, the short face line cannot hold a face at all: the size check names the count.
    segment_fails(
        "short.off",
        format!("{TRIANGLE}2 0 1\n").as_bytes(),
        &[],
        &["header claims 1 faces but at most 0 are possible"],
    );
    segment_fails(
        "arity2.obj",
        b"v 0 0 0\nv 1 0 0\nf 1 2\n",
        &[],
        &["face 0 has 2 vertices (line 3)"],
    );
}

#[test]
fn all_faces_degenerate() {
    segment_fails(
        "flat.off",
        b"OFF\n3 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0 1\n3 0 1 2\n",
        &[],
        &["no faces left"],
    );
}

#[test]
fn duplicate_faces() {
    let mut soup = generators::tetrahedron();
    soup.triangles.push(soup.triangles[0]);
    let (code, v, err) = info("dup.off", off(&soup).as_bytes(), &[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(v["cleaning"]["duplicate_faces"], 1);
    assert_eq!(v["faces"], 4);
}

/// A square (v0 v1 v2 v3) with a third face on its diagonal (v0, v2).
const FIN: &str = "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n3 0 1 2\n3 0 2 3\n3 0 2 4\n";

#[test]
fn three_faces_on_one_edge() {
    let (code, v, err) = info("fin.off", FIN.as_bytes(), &[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(v["cleaning"]["non_manifold_edges_split"], 1);
    assert_eq!(v["manifold_input"], false);
    segment_fails(
        "fin.off",
        FIN.as_bytes(),
        &["--reject-non-manifold"],
        &["non-manifold edge (v0, v2) shared by faces f0, f1, f2"],
    );
}

/// Two triangles touching only at v0.
const BOW_TIE: &str = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n";

#[test]
fn bow_tie_vertex() {
    let (code, v, err) = info("bowtie.off", BOW_TIE.as_bytes(), &[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(v["cleaning"]["non_manifold_vertices_split"], 1);
    assert_eq!(v["components"], 2);
    segment_fails(
        "bowtie.off",
        BOW_TIE.as_bytes(),
        &["--reject-non-manifold"],
        &["non-manifold vertex v0: its faces form 2 separate fans"],
    );
}

#[test]
fn inconsistent_orientation() {
    let mut soup = generators::icosphere(1);
    soup.triangles[7].swap(1, 2);
    let (code, v, err) = info("flip.off", off(&soup).as_bytes(), &[]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(v["cleaning"]["faces_flipped"], 1);
    assert_eq!(v["genus"], serde_json::json!([0]));
}

#[test]
fn moebius_strip() {
    segment_fails(
        "moebius.off",
        off(&generators::mobius_strip(12)).as_bytes(),
        &[],
        &["component 0 is non-orientable (orientation contradiction at face f"],
    );
}

#[test]
fn isolated_vertices_only() {
    segment_fails(
        "points.off",
        b"OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n",
        &[],
        &["the file holds no faces"],
    );
}

/// Three icospheres (level 2) five units apart.
fn three_spheres() -> TriangleSoup {
    let one = generators::icosphere(2);
    let mut soup = TriangleSoup::default();
    for c in 0..3u32 {
        let base = soup.positions.len() as u32;
        let dx = 5.0 * f64::from(c);
        soup.positions
            .extend(one.positions.iter().map(|p| [p[0] + dx, p[1], p[2]]));
        soup.triangles
            .extend(one.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    soup
}

#[test]
fn three_disconnected_components() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("three.off");
    std::fs::write(&mesh, off(&three_spheres())).unwrap();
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
fn fewer_vertices_than_k() {
    let err = segment_fails(
        "tet.off",
        off(&generators::tetrahedron()).as_bytes(),
        &["-k", "5"],
        &["k = 5"],
    );
    assert!(err.contains("4 vertices"), "{err}");
}

#[test]
fn k_larger_than_the_band() {
    segment_fails(
        "sphere.off",
        off(&generators::icosphere(2)).as_bytes(),
        &["--band", "10", "-k", "12"],
        &["k = 12 is larger than the band of 10"],
    );
}

#[test]
fn proxy_larger_than_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("sphere.off");
    std::fs::write(&mesh, off(&generators::icosphere(3))).unwrap();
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
    std::fs::write(&mesh, off(&generators::icosphere(1))).unwrap();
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
    let text = off(&generators::icosphere(1));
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

#[test]
fn gz_file_that_is_not_gzip() {
    segment_fails(
        "plain.off.gz",
        off(&generators::tetrahedron()).as_bytes(),
        &[],
        &["not gzip", "[4f, 46]"],
    );
}

#[test]
fn truncated_gzip() {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full.off.gz");
    imseg_halfedge::io::write_path(&full, &generators::icosphere(2)).unwrap();
    let bytes = std::fs::read(&full).unwrap();
    let err = segment_fails("cut.off.gz", &bytes[..bytes.len() / 2], &[], &[]);
    assert!(
        err.contains("incomplete deflate stream") || err.contains("file ends after"),
        "{err}"
    );
}

// ---- numerical faults -------------------------------------------------------------------

/// A cone: an apex and `n` triangles to a circle of `n` rim vertices.
fn fan(n: usize) -> TriangleSoup {
    let mut positions = vec![[0.0, 0.0, 0.5]];
    for i in 0..n {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        positions.push([a.cos(), a.sin(), 0.0]);
    }
    let triangles = (0..n as u32)
        .map(|i| [0, 1 + i, 1 + (i + 1) % n as u32])
        .collect();
    TriangleSoup::new(positions, triangles)
}

/// `imseg spectrum` gives finite values and a converged band, or exits 1/2 with a message
/// naming the file and the stage.
fn spectrum_finite_or_named(name: &str, soup: &TriangleSoup) {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join(name);
    std::fs::write(&mesh, off(soup)).unwrap();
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

// ---- determinism ------------------------------------------------------------------------

#[test]
fn segment_is_byte_identical_across_runs_and_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("torus.off");
    std::fs::write(&mesh, off(&generators::torus(2.0, 0.6, 40, 16))).unwrap();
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
