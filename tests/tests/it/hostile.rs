//! Hostile input at the library level (issue 7): one case each, asserting the exact error kind
//! and where it points (line, face, vertex, edge), or the exact repair `clean()` counts.
//! The command-line side (exit code 2, message naming the file, no output file) is in
//! `crates/imseg/tests/hostile.rs`. Meshes are built in code or written into tempdirs.

use imseg_halfedge::ManifoldMesh;
use std::path::PathBuf;

use imseg_halfedge::io::{ReadError, read_obj, read_off, read_path, read_ply, read_seg};
use imseg_halfedge::{
    CleanConfig, FaceId, HalfedgeMesh, MeshError, NonManifoldPolicy, TriangleSoup, VertexId, clean,
    generators,
};
use imseg_segment::{BandConfig, KChoice, PipelineError, SegmentConfig, compute_band, segment};

/// A file `name` with `data` in a fresh tempdir (kept alive by the returned guard).
fn file(name: &str, data: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join(name);
    std::fs::write(&path, data).expect("write");
    (dir, path)
}

fn reject() -> CleanConfig {
    let mut c = CleanConfig::default();
    c.non_manifold = NonManifoldPolicy::Reject;
    c
}

/// A PLY header with the vertex element `float x y z` and a face element `list uchar int`.
fn ply_header(format: &str, n_vertices: u64, n_faces: u64) -> Vec<u8> {
    format!(
        "ply\nformat {format} 1.0\nelement vertex {n_vertices}\nproperty float x\n\
         property float y\nproperty float z\nelement face {n_faces}\n\
         property list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes()
}

/// The tetrahedron as little-endian binary PLY.
fn tet_binary_le() -> Vec<u8> {
    let tet = generators::tetrahedron();
    let mut b = ply_header("binary_little_endian", 4, 4);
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
    b
}

// ---- readers ----------------------------------------------------------------------------

#[test]
fn empty_file() {
    assert!(matches!(
        read_off(&b""[..]),
        Err(ReadError::Header { line: 1, .. })
    ));
    assert!(matches!(
        read_ply(&b""[..]),
        Err(ReadError::Header { line: 1, .. })
    ));
    // OBJ and .seg have no header: an empty file is an empty soup / label list, and cleaning
    // an empty soup is the named error.
    let soup = read_obj(&b""[..]).unwrap();
    assert_eq!(soup, TriangleSoup::default());
    assert_eq!(clean(&soup, &CleanConfig::default()), Err(MeshError::Empty));
    assert_eq!(read_seg(&b""[..]).unwrap(), Vec::<u32>::new());
}

#[test]
fn header_only() {
    assert!(matches!(
        read_off(&b"OFF\n3 1 0\n"[..]),
        Err(ReadError::Truncated { ref what, expected: 3, found: 0, .. }) if what == "vertices"
    ));
    let header = ply_header("ascii", 3, 1);
    assert!(matches!(
        read_ply(&header[..]),
        Err(ReadError::Truncated {
            expected: 3,
            found: 0,
            ..
        })
    ));
    // "OFF" alone: no count line.
    assert!(matches!(
        read_off(&b"OFF\n"[..]),
        Err(ReadError::Header { .. })
    ));
}

#[test]
fn truncated_vertex_list() {
    let text = "OFF\n4 1 0\n0 0 0\n1 0 0\n";
    assert!(matches!(
        read_off(text.as_bytes()),
        Err(ReadError::Truncated { ref what, expected: 4, found: 2, .. }) if what == "vertices"
    ));
    // Binary: a byte offset is named.
    let full = tet_binary_le();
    let header_len = ply_header("binary_little_endian", 4, 4).len() as u64;
    let cut = &full[..header_len as usize + 12 * 2 + 5];
    match read_ply(cut) {
        Err(ReadError::Truncated {
            what,
            expected: 4,
            found: 2,
            offset: Some(offset),
        }) => {
            assert_eq!(what, "vertices");
            // The offset is where the incomplete record starts (the file ends 5 bytes later).
            assert_eq!(offset, header_len + 12 * 2);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn truncated_face_list() {
    let text = "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    assert!(matches!(
        read_off(text.as_bytes()),
        Err(ReadError::Truncated { ref what, expected: 2, found: 1, .. }) if what == "faces"
    ));
    let full = tet_binary_le();
    let cut = &full[..full.len() - 3];
    assert!(matches!(
        read_ply(cut),
        Err(ReadError::Truncated { ref what, expected: 4, found: 3, offset: Some(_) })
            if what == "faces"
    ));
    // A face line with fewer indices than it declares.
    assert!(matches!(
        read_off(&b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"[..]),
        Err(ReadError::Syntax { line: 6, .. })
    ));
}

/// Counts far larger than the file: from a path the size check refuses them before reading
/// (so nothing is allocated for them); from a stream, capacities are capped and the data runs
/// out, which is the truncation error.
#[test]
fn counts_far_larger_than_the_file() {
    let text = b"OFF\n100000 200000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let (_dir, path) = file("big.off", text);
    let e = read_path(&path).unwrap_err();
    assert_eq!(e.path(), Some(path.as_path()));
    assert!(matches!(
        e.kind(),
        ReadError::CountTooLarge { what, count: 100_000, .. } if what == "vertices"
    ));
    assert!(matches!(
        read_off(&text[..]),
        // (the face line "3 0 1 2" reads as a fourth vertex with an extra column)
        Err(ReadError::Truncated {
            expected: 100_000,
            found: 4,
            ..
        })
    ));
    // PLY, binary: counts beyond the remaining bytes.
    let mut ply = ply_header("binary_little_endian", 50_000, 1);
    ply.extend_from_slice(&[0; 64]);
    let (_dir, path) = file("big.ply", &ply);
    assert!(matches!(
        read_path(&path).unwrap_err().kind(),
        ReadError::CountTooLarge { what, count: 50_000, max: 5, .. } if what == "vertices"
    ));
    // Face count too large once the vertices are accounted for: 8 bytes (and the spare one)
    // hold at most 9 faces of one count byte each.
    let mut ply = ply_header("binary_little_endian", 1, 1_000);
    ply.extend_from_slice(&[0; 20]);
    let (_dir, path) = file("faces.ply", &ply);
    assert!(matches!(
        read_path(&path).unwrap_err().kind(),
        ReadError::CountTooLarge { what, count: 1_000, max: 9, .. } if what == "faces"
    ));
}

#[test]
fn two_billion_count_claimed_in_a_tiny_file() {
    let text = b"OFF\n2000000000 2000000000 0\n0 0 0\n";
    let (_dir, path) = file("liar.off", text);
    assert!(matches!(
        read_path(&path).unwrap_err().kind(),
        ReadError::CountTooLarge {
            count: 2_000_000_000,
            max: 1,
            ..
        }
    ));
    // Streamed, without the size: no 2-billion allocation, just the truncation.
    assert!(matches!(
        read_off(&text[..]),
        Err(ReadError::Truncated {
            expected: 2_000_000_000,
            found: 1,
            ..
        })
    ));
    let mut ply = ply_header("binary_little_endian", 2_000_000_000, 2_000_000_000);
    ply.extend_from_slice(&[0; 12]);
    let (_dir, path) = file("liar.ply", &ply);
    assert!(matches!(
        read_path(&path).unwrap_err().kind(),
        ReadError::CountTooLarge {
            count: 2_000_000_000,
            max: 1,
            ..
        }
    ));
    assert!(matches!(
        read_ply(&ply[..]),
        Err(ReadError::Truncated {
            expected: 2_000_000_000,
            found: 1,
            ..
        })
    ));
    // Beyond u32 ids: refused whatever the size.
    assert!(matches!(
        read_off(&b"OFF\n5000000000 0 0\n"[..]),
        Err(ReadError::CountTooLarge {
            count: 5_000_000_000,
            max: 4_294_967_295,
            ..
        })
    ));
}

#[test]
fn negative_index() {
    let e = read_off(&b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"[..]).unwrap_err();
    assert!(matches!(
        e,
        ReadError::IndexOutOfRange {
            face: 0,
            index: -1,
            n_vertices: 3,
            line: Some(6)
        }
    ));
    assert_eq!(
        e.to_string(),
        "vertex index -1 out of range in face 0 (line 6)"
    );
    // OBJ: -4 with three vertices read so far points before the first.
    assert!(matches!(
        read_obj(&b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n"[..]),
        Err(ReadError::IndexOutOfRange {
            face: 0,
            index: -4,
            line: Some(4),
            ..
        })
    ));
    // OBJ index 0 does not exist (1-based).
    assert!(matches!(
        read_obj(&b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"[..]),
        Err(ReadError::IndexOutOfRange { index: 0, .. })
    ));
}

#[test]
fn out_of_range_index() {
    assert!(matches!(
        read_off(&b"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"[..]),
        Err(ReadError::IndexOutOfRange {
            face: 1,
            index: 3,
            n_vertices: 3,
            line: Some(7)
        })
    ));
    let mut ply = tet_binary_le();
    let last = ply.len() - 4;
    ply[last..].copy_from_slice(&7i32.to_le_bytes());
    assert!(matches!(
        read_ply(&ply[..]),
        Err(ReadError::IndexOutOfRange {
            face: 3,
            index: 7,
            n_vertices: 4,
            line: None
        })
    ));
    // A soup built in code: clean() names the face.
    let soup = TriangleSoup::new(vec![[0.0; 3]; 3], vec![[0, 1, 5]]);
    assert_eq!(
        clean(&soup, &CleanConfig::default()),
        Err(MeshError::IndexOutOfRange {
            face: FaceId(0),
            index: 5,
            n_vertices: 3
        })
    );
}

#[test]
fn nan_and_inf_coordinates() {
    for (text, line) in [
        ("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", 4),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n", 5),
    ] {
        match read_off(text.as_bytes()) {
            Err(ReadError::NonFinite { vertex, line: l }) => {
                assert_eq!((vertex, l), (line - 3, Some(line)));
            }
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(
        read_obj(&b"v 0 0 0\nv 1 inf 0\n"[..]),
        Err(ReadError::NonFinite {
            vertex: 1,
            line: Some(2)
        })
    ));
    // Overflow to infinity counts too (1e400 parses as inf).
    assert!(matches!(
        read_obj(&b"v 1e400 0 0\n"[..]),
        Err(ReadError::NonFinite { vertex: 0, .. })
    ));
    let mut ply = tet_binary_le();
    let header_len = ply_header("binary_little_endian", 4, 4).len();
    ply[header_len + 12..header_len + 16].copy_from_slice(&f32::NAN.to_le_bytes());
    assert!(matches!(
        read_ply(&ply[..]),
        Err(ReadError::NonFinite {
            vertex: 1,
            line: None
        })
    ));
    // A soup built in code: clean() names the vertex.
    let mut soup = generators::tetrahedron();
    soup.positions[2][1] = f64::INFINITY;
    assert_eq!(
        clean(&soup, &CleanConfig::default()),
        Err(MeshError::NonFiniteCoordinate {
            vertex: VertexId(2)
        })
    );
}

#[test]
fn non_numeric_tokens() {
    assert!(matches!(
        read_off(&b"OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"[..]),
        Err(ReadError::Syntax { line: 4, .. })
    ));
    assert!(matches!(
        read_off(&b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 two\n"[..]),
        Err(ReadError::Syntax { line: 6, .. })
    ));
    assert!(matches!(
        read_off(&b"OFF\nthree 1 0\n"[..]),
        Err(ReadError::Header { line: 2, .. })
    ));
    assert!(matches!(
        read_obj(&b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 c\n"[..]),
        Err(ReadError::Syntax { line: 4, .. })
    ));
    let mut ply = ply_header("ascii", 3, 1);
    ply.extend_from_slice(b"0 0 0\n1 0 0\n0 one 0\n3 0 1 2\n");
    assert!(matches!(
        read_ply(&ply[..]),
        Err(ReadError::Syntax { line: 12, .. })
    ));
    assert!(matches!(
        read_seg(&b"0\n1\nx\n"[..]),
        Err(ReadError::Syntax { line: 3, .. })
    ));
}

/// A little-endian file declared big-endian: the counts and indices decode as garbage, which is
/// a named error, never a panic or a huge allocation.
#[test]
fn binary_ply_with_the_wrong_endianness_declared() {
    let le = tet_binary_le();
    let header_le = ply_header("binary_little_endian", 4, 4);
    let mut wrong = ply_header("binary_big_endian", 4, 4);
    wrong.extend_from_slice(&le[header_le.len()..]);
    // The coordinates ±1.0 read big-endian are ±4.6e-41 (finite), the count byte 3 has no
    // byte order, the index 0 reads as 0, and the index 1 of face 0 reads as 0x01000000.
    assert!(matches!(
        read_ply(&wrong[..]),
        Err(ReadError::IndexOutOfRange {
            face: 0,
            index: 16_777_216,
            n_vertices: 4,
            line: None
        })
    ));
}

#[test]
fn faces_with_zero_to_two_vertices() {
    for (arity, line) in [(0usize, "0"), (1, "1 0"), (2, "2 0 1")] {
        let text = format!("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n{line}\n");
        assert!(
            matches!(
                read_off(text.as_bytes()),
                Err(ReadError::BadFace { face: 0, arity: a, line: Some(6) }) if a == arity
            ),
            "{line}"
        );
    }
    assert!(matches!(
        read_obj(&b"v 0 0 0\nv 1 0 0\nf 1 2\n"[..]),
        Err(ReadError::BadFace {
            face: 0,
            arity: 2,
            line: Some(3)
        })
    ));
    assert!(matches!(
        read_obj(&b"v 0 0 0\nf\n"[..]),
        Err(ReadError::BadFace { arity: 0, .. })
    ));
    let mut ply = ply_header("ascii", 3, 1);
    ply.extend_from_slice(b"0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
    assert!(matches!(
        read_ply(&ply[..]),
        Err(ReadError::BadFace {
            face: 0,
            arity: 2,
            line: Some(13)
        })
    ));
}

// ---- cleaning and building --------------------------------------------------------------

#[test]
fn all_faces_degenerate() {
    // A repeated vertex, and three collinear points (zero area).
    let soup = TriangleSoup::new(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        vec![[0, 0, 1], [0, 1, 2]],
    );
    assert_eq!(clean(&soup, &CleanConfig::default()), Err(MeshError::Empty));
    // Building directly names the face with a repeated vertex.
    assert_eq!(
        HalfedgeMesh::from_triangles(3, &soup.triangles).unwrap_err(),
        MeshError::DegenerateFace { face: FaceId(0) }
    );
}

#[test]
fn duplicate_faces() {
    let mut soup = generators::tetrahedron();
    let first = soup.triangles[0];
    soup.triangles.push(first);
    soup.triangles.push([first[0], first[2], first[1]]);
    let c = clean(&soup, &CleanConfig::default()).unwrap();
    assert_eq!(c.report.duplicate_faces, 2);
    assert_eq!(c.mesh.triangles().len(), 4);
    assert_eq!(c.report.face_origin, vec![0, 1, 2, 3]);
    // Kept duplicates make a non-manifold edge when building directly.
    assert!(matches!(
        HalfedgeMesh::from_triangles(4, &soup.triangles),
        Err(MeshError::NonManifoldEdge { .. })
    ));
}

/// Two triangles of a square plus a third "fin" on the diagonal (v0, v2).
fn fin() -> TriangleSoup {
    TriangleSoup::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.5, 0.5, 1.0],
        ],
        vec![[0, 1, 2], [0, 2, 3], [0, 2, 4]],
    )
}

#[test]
fn three_faces_on_one_edge() {
    assert_eq!(
        clean(&fin(), &reject()),
        Err(MeshError::NonManifoldEdge {
            a: VertexId(0),
            b: VertexId(2),
            faces: vec![FaceId(0), FaceId(1), FaceId(2)]
        })
    );
    let c = clean(&fin(), &CleanConfig::default()).unwrap();
    assert_eq!(c.report.non_manifold_edges_split, 1);
    assert_eq!(c.mesh.triangles().len(), 3);
    let mesh = HalfedgeMesh::from_triangles(c.mesh.n_vertices(), c.mesh.triangles()).unwrap();
    mesh.validate().unwrap();
    assert_eq!(mesh.components().n, 2, "the fin is cut off");
}

#[test]
fn bow_tie_vertex() {
    // Two triangles touching only at v0.
    let soup = TriangleSoup::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
        ],
        vec![[0, 1, 2], [0, 3, 4]],
    );
    assert_eq!(
        clean(&soup, &reject()),
        Err(MeshError::NonManifoldVertex {
            vertex: VertexId(0),
            n_fans: 2
        })
    );
    assert!(matches!(
        HalfedgeMesh::from_triangles(5, &soup.triangles),
        Err(MeshError::NonManifoldVertex { .. })
    ));
    let c = clean(&soup, &CleanConfig::default()).unwrap();
    assert_eq!(c.report.non_manifold_vertices_split, 1);
    assert_eq!(c.report.vertices_added, 1);
    assert_eq!(
        c.report.vertex_origin.iter().filter(|&&o| o == 0).count(),
        2
    );
    let mesh = HalfedgeMesh::from_triangles(c.mesh.n_vertices(), c.mesh.triangles()).unwrap();
    mesh.validate().unwrap();
}

#[test]
fn inconsistent_orientation() {
    let mut soup = generators::icosphere(1);
    soup.triangles[7].swap(1, 2);
    assert!(matches!(
        HalfedgeMesh::from_triangles(soup.n_vertices(), &soup.triangles),
        Err(MeshError::InconsistentOrientation { .. })
    ));
    let c = clean(&soup, &CleanConfig::default()).unwrap();
    assert_eq!(c.report.faces_flipped, 1);
    assert_eq!(c.mesh.triangles(), generators::icosphere(1).triangles);
    // Without orienting, the build names the two faces.
    let mut no_orient = CleanConfig::default();
    no_orient.orient = false;
    let c = clean(&soup, &no_orient).unwrap();
    match HalfedgeMesh::from_triangles(c.mesh.n_vertices(), c.mesh.triangles()) {
        Err(MeshError::InconsistentOrientation { f0, f1 }) => {
            assert!(f0 == FaceId(7) || f1 == FaceId(7), "{f0} {f1}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn moebius_strip() {
    let soup = generators::mobius_strip(12);
    assert!(matches!(
        clean(&soup, &CleanConfig::default()),
        Err(MeshError::NonOrientable { component: 0, .. })
    ));
}

#[test]
fn isolated_vertices_only() {
    let soup = read_off(&b"OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"[..]).unwrap();
    assert_eq!(soup.positions.len(), 3);
    assert!(soup.triangles.is_empty());
    assert_eq!(clean(&soup, &CleanConfig::default()), Err(MeshError::Empty));
    assert_eq!(
        clean(
            &read_obj(&b"v 0 0 0\nv 1 1 1\n"[..]).unwrap(),
            &CleanConfig::default()
        ),
        Err(MeshError::Empty)
    );
}

// ---- the pipeline -----------------------------------------------------------------------

/// Three icospheres far apart, as one soup.
fn three_spheres() -> TriangleSoup {
    let one = generators::icosphere(2);
    let mut soup = TriangleSoup::default();
    for c in 0..3 {
        let base = soup.positions.len() as u32;
        let dx = 5.0 * c as f64;
        soup.positions
            .extend(one.positions.iter().map(|p| [p[0] + dx, p[1], p[2]]));
        soup.triangles
            .extend(one.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    soup
}

fn small_config(k: KChoice) -> SegmentConfig {
    let mut c = SegmentConfig::default();
    c.band.n_eigen = 10;
    c.k = k;
    c
}

#[test]
fn three_disconnected_components() {
    let soup = three_spheres();
    let c = clean(&soup, &CleanConfig::default()).unwrap();
    let mesh = HalfedgeMesh::from_triangles(c.mesh.n_vertices(), c.mesh.triangles()).unwrap();
    let comps = mesh.components();
    assert_eq!(comps.n, 3);
    let per_sphere = generators::icosphere(2).triangles.len();
    for k in [KChoice::Fixed(3), KChoice::Fixed(5), KChoice::Auto] {
        let s = segment(&c.mesh, &small_config(k)).unwrap();
        // Three components: three zero eigenvalues.
        assert_eq!(s.n_zero_eigenvalues, 3, "{k:?}");
        let labels = &s.levels[0].face_labels;
        assert_eq!(labels.len(), c.mesh.triangles().len());
        let mut owner: Vec<Option<usize>> = vec![None; s.levels[0].n_segments];
        for (f, &l) in labels.iter().enumerate() {
            let component = f / per_sphere;
            let o = owner[l as usize].get_or_insert(component);
            assert_eq!(*o, component, "{k:?}: label {l} spans two components");
        }
        for component in 0..3 {
            assert!(
                owner.contains(&Some(component)),
                "{k:?}: component {component} has no segment"
            );
        }
    }
}

#[test]
fn fewer_vertices_than_k() {
    let soup = generators::tetrahedron();
    match segment(
        &ManifoldMesh::try_from(&soup).expect("a valid mesh"),
        &small_config(KChoice::Fixed(5)),
    ) {
        Err(PipelineError::InvalidOption(m)) => {
            assert!(m.contains("k = 5") && m.contains("4 vertices"), "{m}");
        }
        other => panic!("{:?}", other.map(|s| s.chosen_k)),
    }
}

#[test]
fn k_larger_than_the_band() {
    let soup = generators::icosphere(2);
    let e = segment(
        &ManifoldMesh::try_from(&soup).expect("a valid mesh"),
        &small_config(KChoice::Fixed(12)),
    )
    .expect_err("k = 12 > band 10 fails");
    assert!(e.is_input_error());
    match e {
        PipelineError::InvalidOption(m) => assert!(m.contains("band of 10"), "{m}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn proxy_larger_than_the_mesh() {
    // 642 vertices, threshold below it, proxy above it: no decimation, the band is solved on
    // the mesh itself.
    let soup = generators::icosphere(3);
    let mut config = BandConfig::default();
    config.n_eigen = 8;
    config.proxy_threshold = 100;
    config.proxy_vertices = 1_000_000;
    assert!(!config.uses_proxy(soup.n_vertices()));
    let band = compute_band(&soup.positions, &soup.triangles, &config).unwrap();
    assert!(band.proxy.is_none());
    assert_eq!(band.solved_vertices, soup.n_vertices());
    assert_eq!(band.eigenvalues().len(), 8);
}

// ---- numerical faults -------------------------------------------------------------------

/// A cone: one apex with `n` triangles to a circle of `n` rim vertices.
pub fn fan(n: usize) -> TriangleSoup {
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

fn assert_band_finite_or_named(soup: &TriangleSoup, config: &BandConfig, what: &str) {
    let c = clean(soup, &CleanConfig::default()).unwrap();
    match compute_band(c.mesh.positions(), c.mesh.triangles(), config) {
        Ok(band) => {
            let values = band.eigenvalues();
            assert_eq!(values.len(), config.n_eigen, "{what}");
            assert!(
                values
                    .iter()
                    .chain(&band.pairs.residuals)
                    .all(|x| x.is_finite()),
                "{what}: {values:?}"
            );
            assert!(
                values.windows(2).all(|w| w[0] <= w[1]),
                "{what}: {values:?}"
            );
            assert!(
                band.pairs
                    .residuals
                    .iter()
                    .all(|&r| r <= config.accept_residual),
                "{what}: residuals {:?}",
                band.pairs.residuals
            );
            // Lowest eigenvalue of a connected mesh: 0 (the constants), up to round-off.
            assert!(
                values[0].abs() < 1e-6 * values[values.len() - 1].max(1.0),
                "{what}: {values:?}"
            );
        }
        Err(e) => {
            // A named error is acceptable; it must say which stage.
            let message = e.to_string();
            assert!(
                message.contains("mesh") || message.contains("decimation"),
                "{what}: {message}"
            );
        }
    }
}

#[test]
fn a_mesh_full_of_slivers() {
    let soup = generators::sliver_grid(16, 1e-7);
    let c = clean(&soup, &CleanConfig::default()).unwrap();
    // The slivers are above the area tolerance: cleaning keeps them.
    assert_eq!(c.report.zero_area_faces, 0);
    let mut config = BandConfig::default();
    config.n_eigen = 12;
    assert_band_finite_or_named(&soup, &config, "slivers");
}

#[test]
fn a_fan_of_ten_thousand_triangles() {
    let soup = fan(10_000);
    let mut config = BandConfig::default();
    config.n_eigen = 12;
    // Above the 3000-vertex threshold: decimated to the proxy first, as the CLI does.
    assert!(config.uses_proxy(soup.n_vertices()));
    assert_band_finite_or_named(&soup, &config, "fan (proxy)");
    config.force_full = true;
    assert_band_finite_or_named(&soup, &config, "fan (full)");
}

// ---- regressions of bugs found by the hostile suite ---------------------------------------

/// Never lose data: a PLY that `write_ply` produces must read back, or the writer must refuse.
/// Coordinates beyond the `f32` range (|x| > 3.4e38, finite in `f64`) used to be written as
/// `inf`, which `read_ply` then rejects as non-finite; the writer now refuses them.
#[test]
fn ply_written_from_coordinates_beyond_f32_reads_back() {
    use imseg_halfedge::io::{PlyOptions, write_ply};
    let mut soup = generators::tetrahedron();
    soup.positions[0][0] = 1e39;
    let mut out = Vec::new();
    match write_ply(&mut out, &soup, &PlyOptions::default()) {
        Err(e) => assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput, "{e}"),
        Ok(()) => {
            if let Err(e) = read_ply(&out[..]) {
                panic!("write_ply wrote a file read_ply refuses: {e}");
            }
        }
    }
}
