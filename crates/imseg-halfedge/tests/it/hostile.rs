//! Hostile input at the library level: every case of the shared table
//! (`imseg_tests::hostile`) read from its file and from a stream of unknown size gives the
//! named error kind and where it points (line, face, vertex, byte offset), or cleaning's exact
//! error or repairs; never a panic, and no large allocation. Then what the table does not
//! hold: property tests feeding arbitrary and mutated bytes to every reader, byte-order marks,
//! line bounds, label files, FIFOs, and outputs that are not regular files (issue 20). The
//! command line's side of the same cases is in `crates/imseg/tests/it/hostile.rs`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use imseg_halfedge::io::{
    Format, ReadError, read, read_obj, read_off, read_path, read_path_as, read_ply, read_seg,
    read_seg_path,
};
use imseg_halfedge::{
    CleanConfig, CleanReport, FaceId, HalfedgeMesh, MeshError, NonManifoldPolicy, TriangleSoup,
    VertexId, clean, generators,
};
use imseg_tests::hostile::{
    self, Case, Library, REPAIRS, binary_ply, by_file, listing, mkfifo, mknod, ply_header,
};
use proptest::prelude::*;

/// Records the largest single allocation request, so tests can assert that lying headers do
/// not make the readers reserve gigabytes. Test-only: a global allocator needs `unsafe impl`.
struct LargestAllocation;

static LARGEST: AtomicUsize = AtomicUsize::new(0);

#[allow(unsafe_code)]
// SAFETY: forwards every call unchanged to the system allocator; only records sizes.
unsafe impl GlobalAlloc for LargestAllocation {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: LargestAllocation = LargestAllocation;

/// No test in this binary legitimately allocates more than this in one piece.
const ALLOCATION_LIMIT: usize = 64 << 20;

fn assert_no_huge_allocation() {
    let largest = LARGEST.load(Ordering::Relaxed);
    assert!(
        largest < ALLOCATION_LIMIT,
        "an allocation of {largest} bytes was made"
    );
}

/// The table's ASCII PLY header of three vertices and one face (`ply_header("ascii", 3, 1)`).
const PLY_ASCII_HEAD: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
    property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
    end_header\n";

/// A valid little-endian binary PLY triangle.
fn binary_triangle() -> Vec<u8> {
    binary_ply(&TriangleSoup::new(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        vec![[0, 1, 2]],
    ))
}

fn tmp_file(dir: &tempfile::TempDir, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// The cleaning configuration of a case (`--reject-non-manifold` or the default split).
fn config(case: &Case) -> CleanConfig {
    let mut config = CleanConfig::default();
    if case.reject_non_manifold {
        config.non_manifold = NonManifoldPolicy::Reject;
    }
    config
}

/// A repair count of the report, by the name `imseg info --json` gives it.
fn repairs(report: &CleanReport, name: &str) -> usize {
    match name {
        "welded_vertices" => report.welded_vertices,
        "repeated_index_faces" => report.repeated_index_faces,
        "zero_area_faces" => report.zero_area_faces,
        "duplicate_faces" => report.duplicate_faces,
        "unreferenced_vertices" => report.unreferenced_vertices,
        "non_manifold_edges_split" => report.non_manifold_edges_split,
        "non_manifold_vertices_split" => report.non_manifold_vertices_split,
        "faces_flipped" => report.faces_flipped,
        "components_reversed" => report.components_reversed,
        "vertices_added" => report.vertices_added,
        _ => panic!("no repair {name}"),
    }
}

/// One case of the table at this layer: the reader's error kind from the file (naming it) and
/// from a stream, with the message's fragments; or what cleaning makes of what was read.
fn check(case: &Case) {
    let dir = tempfile::tempdir().unwrap();
    let path = case.write_in(dir.path());
    let file = case.file;
    let read_file = read_path_as(&path, None);
    if let Library::Read { path: kind, stream } = &case.library {
        let e = read_file.expect_err(file);
        assert_eq!(e.path(), Some(path.as_path()), "{file}: {e}");
        assert!(kind(e.kind()), "{file}: {:?}", e.kind());
        let message = e.to_string();
        assert!(
            message.starts_with(&format!("{}: ", path.display())),
            "{file}: {message}"
        );
        for f in case.message {
            assert!(message.contains(f), "{file}: {message:?} lacks {f:?}");
        }
        let format = Format::from_path(&path).filter(|_| !file.ends_with(".gz"));
        if let (Some(bytes), Some(format)) = (&case.bytes, format) {
            let e = read(&bytes[..], format).expect_err(file);
            assert!(stream.unwrap_or(*kind)(&e), "{file} from a stream: {e:?}");
        }
        assert_no_huge_allocation();
        return;
    }
    let soup = read_file.unwrap_or_else(|e| panic!("{file}: {e}")).soup;
    let cleaned = clean(&soup, &config(case));
    match &case.library {
        Library::NoFaces { vertices } => {
            assert_eq!(
                (soup.n_vertices(), soup.n_faces()),
                (*vertices, 0),
                "{file}"
            );
            assert_eq!(cleaned.err(), Some(MeshError::Empty), "{file}");
        }
        Library::Clean(kind) => {
            let e = cleaned.expect_err(file);
            assert!(kind(&e), "{file}: {e:?}");
            for f in case.message {
                assert!(e.to_string().contains(f), "{file}: {e} lacks {f:?}");
            }
        }
        Library::Repaired { faces, genus, .. } => {
            let c = cleaned.unwrap_or_else(|e| panic!("{file}: {e}"));
            for name in REPAIRS {
                assert_eq!(
                    repairs(&c.report, name),
                    case.repair(name),
                    "{file}: {name}"
                );
            }
            assert_eq!(c.mesh.triangles().len(), *faces, "{file}");
            let mesh = c.mesh.halfedge().unwrap();
            mesh.validate().unwrap();
            assert_eq!(mesh.components().n, genus.len(), "{file}");
            let genus: Vec<Option<u32>> = genus.iter().map(|&g| Some(g)).collect();
            assert_eq!(mesh.genus(), genus, "{file}");
        }
        Library::Read { .. } | Library::Pipeline => unreachable!("{file}: not this layer's"),
    }
}

imseg_tests::hostile_tests! {
    check, hostile::concerns(false);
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
}

/// The table's files as triangle soups (they read without error).
fn soup_of(file: &str) -> TriangleSoup {
    let bytes = by_file(file).bytes.expect("a file");
    read(
        &bytes[..],
        Format::from_path(Path::new(file)).expect("a mesh file"),
    )
    .unwrap()
}

/// What cleaning repairs, building the halfedge mesh directly refuses, naming the element;
/// and the repairs give back the mesh as it should have been.
#[test]
fn building_directly_names_what_cleaning_repairs() {
    let flat = soup_of("flat.off");
    assert_eq!(
        HalfedgeMesh::from_triangles(3, &flat.triangles).unwrap_err(),
        MeshError::DegenerateFace { face: FaceId(0) }
    );
    // Kept duplicates make a non-manifold edge; cleaning keeps the first of each.
    let duplicates = soup_of("duplicates.off");
    assert!(matches!(
        HalfedgeMesh::from_triangles(4, &duplicates.triangles),
        Err(MeshError::NonManifoldEdge { .. })
    ));
    let c = clean(&duplicates, &CleanConfig::default()).unwrap();
    assert_eq!(c.report.face_origin, vec![0, 1, 2, 3]);
    // The bow tie's centre is split in two, one copy per fan.
    let bow_tie = soup_of("bowtie.off");
    assert!(matches!(
        HalfedgeMesh::from_triangles(5, &bow_tie.triangles),
        Err(MeshError::NonManifoldVertex { .. })
    ));
    let c = clean(&bow_tie, &CleanConfig::default()).unwrap();
    assert_eq!(
        c.report.vertex_origin.iter().filter(|&&o| o == 0).count(),
        2
    );
    // The flipped face is flipped back; without orienting, the build names it.
    let flipped = soup_of("flipped.off");
    assert!(matches!(
        HalfedgeMesh::from_triangles(flipped.n_vertices(), &flipped.triangles),
        Err(MeshError::InconsistentOrientation { .. })
    ));
    let c = clean(&flipped, &CleanConfig::default()).unwrap();
    assert_eq!(c.mesh.triangles(), generators::icosphere(1).triangles);
    let mut no_orient = CleanConfig::default();
    no_orient.orient = false;
    let c = clean(&flipped, &no_orient).unwrap();
    match HalfedgeMesh::from_triangles(c.mesh.n_vertices(), c.mesh.triangles()) {
        Err(MeshError::InconsistentOrientation { f0, f1 }) => {
            assert!(f0 == FaceId(7) || f1 == FaceId(7), "{f0} {f1}");
        }
        other => panic!("{other:?}"),
    }
}

/// A soup built in code, not read: `clean()` names the face or the vertex.
#[test]
fn a_soup_built_in_code_is_checked_by_clean() {
    let soup = TriangleSoup::new(vec![[0.0; 3]; 3], vec![[0, 1, 5]]);
    assert_eq!(
        clean(&soup, &CleanConfig::default()),
        Err(MeshError::IndexOutOfRange {
            face: FaceId(0),
            index: 5,
            n_vertices: 3
        })
    );
    let mut soup = generators::tetrahedron();
    soup.positions[2][1] = f64::INFINITY;
    assert_eq!(
        clean(&soup, &CleanConfig::default()),
        Err(MeshError::NonFiniteCoordinate {
            vertex: VertexId(2)
        })
    );
}

/// Non-UTF-8 in a number is a syntax error (a case of the table); in an ignored statement it
/// is fine.
#[test]
fn non_utf8_in_an_ignored_statement_is_fine() {
    assert_eq!(
        read_obj(&b"o caf\xe9\nv 0 0 0\n"[..]).unwrap().n_vertices(),
        1
    );
}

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

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn real_binary_files_with_flipped_endianness_fail_cleanly() {
    let data = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"));
    if !data.is_dir() {
        eprintln!("skipping: {} is absent", data.display());
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for name in ["horse.ply", "igea.ply"] {
        let mut bytes = std::fs::read(data.join("common_3d_test_models").join(name)).unwrap();
        let at = bytes
            .windows(20)
            .position(|w| w == b"binary_little_endian")
            .unwrap();
        bytes.splice(at..at + 20, b"binary_big_endian   ".iter().copied());
        // The header line now reads "binary_big_endian    1.0"; same length, so offsets hold.
        let e = read_ply(&bytes[..]).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::IndexOutOfRange { .. }
                    | ReadError::NonFinite { .. }
                    | ReadError::Binary { .. }
                    | ReadError::Truncated { .. }
            ),
            "{name}: {e}"
        );
        let path = tmp_file(&dir, name, &bytes);
        assert!(read_path(&path).is_err());
    }
    assert_no_huge_allocation();
}

/// Any input must give `Ok` or `Err`, never a panic, for every reader.
fn read_all(bytes: &[u8]) {
    for format in [Format::Obj, Format::Off, Format::Ply] {
        let _ = read(bytes, format);
    }
    let _ = read_seg(bytes);
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        read_all(&bytes);
    }

    #[test]
    fn arbitrary_tokens_after_real_headers_never_panic(
        head in prop::sample::select(vec![
            "OFF\n", "OFF\n3 1 0\n", "v 0 0 0\nf ", "ply\nformat ascii 1.0\n",
            PLY_ASCII_HEAD,
        ]),
        body in proptest::collection::vec(
            prop::sample::select(vec![
                "0", "1", "2", "3", "-1", "4294967296", "nan", "1e400", "x", "/", "//", " ",
                "\n", "#", "\r\n", "f", "v", "element", "property", "list", "end_header",
            ]),
            0..64,
        ),
    ) {
        let mut text = head.to_string();
        for t in body {
            text.push_str(t);
            text.push(' ');
        }
        read_all(text.as_bytes());
    }

    #[test]
    fn mutated_binary_ply_never_panics(
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8),
        cut in any::<prop::sample::Index>(),
    ) {
        let mut bytes = binary_triangle();
        let head = ply_header("binary_little_endian", 3, 1).len();
        for (at, value) in flips {
            let i = head + at.index(bytes.len() - head);
            bytes[i] = value;
        }
        let end = head + cut.index(bytes.len() - head + 1);
        let _ = read_ply(&bytes[..end]);
        let _ = read_ply(&bytes[..]);
    }
}

#[test]
fn no_test_allocated_hugely() {
    // Runs alongside the others; the limit is checked once more at the end of each big case.
    assert_no_huge_allocation();
}

// Issue 20: byte-order marks, line bounds, pipes and outputs that are not regular files.

/// A tetrahedron in OBJ, and the extra vertex after it.
const TET_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
const BOM: &[u8] = b"\xEF\xBB\xBF";

fn with_bom(text: &str) -> Vec<u8> {
    [BOM, text.as_bytes()].concat()
}

#[test]
fn a_byte_order_mark_is_skipped_in_every_text_format() {
    let obj = format!("{TET_OBJ}v 5 5 5\n");
    let plain = read_obj(obj.as_bytes()).unwrap();
    let soup = read_obj(&with_bom(&obj)[..]).unwrap();
    assert_eq!(soup, plain, "the first vertex is kept");
    assert_eq!(soup.positions.len(), 5);
    assert_eq!(soup.positions[0], [0.0, 0.0, 0.0]);

    let off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    assert_eq!(
        read_off(&with_bom(off)[..]).unwrap(),
        read_off(off.as_bytes()).unwrap()
    );
    // Also without the magic line: the count line comes first.
    let bare = "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    assert_eq!(read_off(&with_bom(bare)[..]).unwrap().triangles.len(), 1);

    let ply = format!("{PLY_ASCII_HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    assert_eq!(
        read_ply(&with_bom(&ply)[..]).unwrap(),
        read_ply(ply.as_bytes()).unwrap()
    );
    assert_eq!(read_seg(&with_bom("3\n1\n")[..]).unwrap(), vec![3, 1]);

    // From a path, the size checks count the mark as bytes of the file.
    let dir = tempfile::tempdir().unwrap();
    let path = tmp_file(&dir, "b.off", &with_bom(off));
    assert_eq!(read_path(&path).unwrap().triangles.len(), 1);
    // A mark anywhere but at the start is data (and not a number).
    let e = read_off(&[b"OFF\n".as_slice(), BOM, b"3 1 0\n"].concat()[..]).unwrap_err();
    assert!(matches!(e, ReadError::Header { line: 2, .. }), "{e}");
}

#[test]
fn lines_longer_than_the_bound_are_refused_with_their_number() {
    use std::io::{BufReader, Read};
    let max = imseg_halfedge::io::MAX_LINE_BYTES;
    // 200 MiB of one comment line, produced on the fly: the reader must stop after the bound.
    let long = || std::io::repeat(b'#').take(200 << 20);
    for format in [Format::Obj, Format::Off, Format::Ply, Format::Stl] {
        let head: &[u8] = match format {
            Format::Obj => b"v 0 0 0\n",
            Format::Off => b"OFF\n",
            Format::Ply => b"ply\n",
            // ASCII STL (a `facet` near the start tells it from binary).
            Format::Stl => b"solid facet\n",
        };
        let e = read(BufReader::new(head.chain(long())), format).unwrap_err();
        assert!(
            matches!(e, ReadError::LineTooLong { line: 2, max: m } if m == max),
            "{format:?}: {e}"
        );
        assert!(e.to_string().contains("line 2 is longer than"), "{e}");
    }
    // The ASCII PLY body has its own tokenizer; it is bounded too.
    let head = format!("{PLY_ASCII_HEAD}0 0 0\n");
    let e = read_ply(BufReader::new(head.as_bytes().chain(long()))).unwrap_err();
    let body_line = PLY_ASCII_HEAD.lines().count() + 2;
    assert!(
        matches!(e, ReadError::LineTooLong { line, .. } if line == body_line),
        "{e}"
    );
    let e = read_seg(BufReader::new(b"1\n2\n".chain(long()))).unwrap_err();
    assert!(matches!(e, ReadError::LineTooLong { line: 3, .. }), "{e}");
    // A line of exactly the bound is fine.
    let mut exact = vec![b'#'; max];
    exact.push(b'\n');
    exact.extend_from_slice(TET_OBJ.as_bytes());
    assert_eq!(read_obj(&exact[..]).unwrap().triangles.len(), 4);
    assert_no_huge_allocation();
}

#[test]
fn seg_files_name_the_bad_line() {
    // No header: an empty file is an empty label list.
    assert_eq!(read_seg(&b""[..]).unwrap(), Vec::<u32>::new());
    for (text, line) in [("0\n1\nleg\n", 3), ("0\n-2\n", 2), ("0\n4294967296\n", 2)] {
        let e = read_seg(text.as_bytes()).unwrap_err();
        assert!(
            matches!(e, ReadError::Syntax { line: l, .. } if l == line),
            "{text:?}: {e}"
        );
    }
    let e = read_seg("0\n4294967296\n".as_bytes()).unwrap_err();
    assert!(
        matches!(&e, ReadError::Syntax { line: 2, message } if message.contains("out of range")),
        "{e}"
    );
    let e = read_seg("0\n-3\n".as_bytes()).unwrap_err();
    assert!(
        e.to_string()
            .contains("expected a non-negative integer label"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("l.seg.gz");
    std::fs::write(&path, b"1\n").unwrap();
    assert!(matches!(
        read_seg_path(&path).unwrap_err().kind(),
        ReadError::NotGzip { .. }
    ));
}

#[test]
fn the_file_face_count_counts_polygons_once() {
    let dir = tempfile::tempdir().unwrap();
    let quads = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf 1 2 5\n";
    let read =
        imseg_halfedge::io::read_path_as(&tmp_file(&dir, "q.obj", quads.as_bytes()), None).unwrap();
    assert_eq!((read.faces, read.soup.triangles.len()), (2, 3));
    let off = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
    let read = imseg_halfedge::io::read_path_as(
        &tmp_file(&dir, "q.dat", off.as_bytes()),
        Some(Format::Off),
    )
    .unwrap();
    assert_eq!((read.faces, read.soup.triangles.len()), (1, 2));
}

#[cfg(unix)]
#[test]
fn a_fifo_is_streamed_not_size_checked() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.off");
    if !mkfifo(&path) {
        return;
    }
    let writer = {
        let path = path.clone();
        std::thread::spawn(move || {
            std::fs::write(&path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
        })
    };
    // The FIFO's size is 0; a size check would refuse "3 vertices, at most 0 are possible".
    let soup = read_path(&path).unwrap();
    writer.join().unwrap();
    assert_eq!(soup.triangles, vec![[0, 1, 2]]);
}

#[test]
fn staged_outputs_appear_only_when_committed() {
    use imseg_halfedge::io::stage;
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.txt"), dir.path().join("b.txt"));
    let listing = || listing(dir.path());
    {
        let sa = stage(&a, |w| w.write_all(b"a")).unwrap();
        let _sb = stage(&b, |w| w.write_all(b"b")).unwrap();
        assert_eq!(listing().len(), 2, "two temporaries");
        assert!(!a.exists() && !b.exists());
        drop(sa);
    }
    assert!(
        listing().is_empty(),
        "dropped without a commit: nothing left"
    );
    // A failing writer leaves nothing either.
    let e = stage(&a, |_| Err(std::io::Error::other("boom"))).unwrap_err();
    assert!(
        e.to_string()
            .starts_with(&format!("cannot write {}: boom", a.display())),
        "{e}"
    );
    assert!(listing().is_empty());
    let sa = stage(&a, |w| w.write_all(b"a")).unwrap();
    let sb = stage(&b, |w| w.write_all(b"b")).unwrap();
    sa.commit().unwrap();
    sb.commit().unwrap();
    assert_eq!(listing(), vec!["a.txt", "b.txt"]);
    assert_eq!(std::fs::read(&b).unwrap(), b"b");
    // A folder is never a destination.
    let e = stage(dir.path(), |w| w.write_all(b"x")).unwrap_err();
    assert!(e.to_string().contains("it is a folder"), "{e}");
}

#[cfg(unix)]
#[test]
fn a_symlink_is_followed_and_stays_a_link() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("sub").join("real.seg");
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    std::fs::write(&real, "old\n").unwrap();
    let link = dir.path().join("link.seg");
    std::os::unix::fs::symlink("sub/real.seg", &link).unwrap();
    imseg_halfedge::io::write_seg_path(&link, &[1, 2]).unwrap();
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read_to_string(&real).unwrap(), "1\n2\n");
    // A dangling link names the file to create, in the target's folder.
    let dangling = dir.path().join("dangling.seg");
    std::os::unix::fs::symlink("sub/new.seg", &dangling).unwrap();
    imseg_halfedge::io::write_seg_path(&dangling, &[7]).unwrap();
    assert!(
        std::fs::symlink_metadata(&dangling)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("sub/new.seg")).unwrap(),
        "7\n"
    );
    assert_eq!(
        std::fs::read_dir(dir.path().join("sub")).unwrap().count(),
        2,
        "no temporaries"
    );
}

#[cfg(unix)]
#[test]
fn devices_and_fifos_are_written_through_not_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    // A FIFO: the bytes arrive at its reader, and it stays a FIFO.
    let fifo = dir.path().join("out.fifo");
    if mkfifo(&fifo) {
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(&fifo).unwrap())
        };
        imseg_halfedge::io::write_seg_path(&fifo, &[4, 5]).unwrap();
        assert_eq!(reader.join().unwrap(), b"4\n5\n");
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }
    let null = dir.path().join("mynull");
    if mknod(&null, 1, 3) {
        imseg_halfedge::io::write_seg_path(&null, &[1]).unwrap();
        assert!(
            std::fs::metadata(&null)
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }
    let full = dir.path().join("myfull");
    if mknod(&full, 1, 7) {
        let e = imseg_halfedge::io::write_seg_path(&full, &[1]).unwrap_err();
        assert!(e.to_string().contains("No space left on device"), "{e}");
        assert!(
            std::fs::metadata(&full)
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }
    // Nothing else appeared next to them.
    let names = std::fs::read_dir(dir.path()).unwrap().count();
    assert!(names <= 3, "temporaries left: {names}");
}
