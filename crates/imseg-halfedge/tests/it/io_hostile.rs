//! Hostile inputs: every case gives a named error (asserted by variant and position), no
//! panic, and no large allocation. A property test feeds arbitrary and mutated bytes to every
//! reader.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use imseg_halfedge::io::{
    Format, ReadError, read, read_obj, read_off, read_path, read_ply, read_seg, read_seg_path,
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

fn tmp_file(dir: &tempfile::TempDir, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn off(text: &str) -> ReadError {
    read_off(text.as_bytes()).unwrap_err()
}

fn obj(text: &str) -> ReadError {
    read_obj(text.as_bytes()).unwrap_err()
}

fn ply(bytes: &[u8]) -> ReadError {
    read_ply(bytes).unwrap_err()
}

const PLY_ASCII_HEAD: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
    property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
    end_header\n";

/// Header of a binary PLY with 3 float vertices and `faces` faces (`list uchar int`).
fn binary_head(big: bool, vertices: u64, faces: u64) -> Vec<u8> {
    let format = if big {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    format!(
        "ply\nformat {format} 1.0\nelement vertex {vertices}\nproperty float x\n\
         property float y\nproperty float z\nelement face {faces}\n\
         property list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes()
}

/// A valid little-endian binary PLY triangle.
fn binary_triangle() -> Vec<u8> {
    let mut b = binary_head(false, 3, 1);
    for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in p {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    b.push(3);
    for i in [0i32, 1, 2] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

#[test]
fn empty_file() {
    assert!(matches!(off(""), ReadError::Header { line: 1, .. }));
    assert!(matches!(ply(b""), ReadError::Header { line: 1, .. }));
    // An empty OBJ or .seg is a valid empty list; the CLI rejects meshes without faces.
    assert_eq!(read_obj(&b""[..]).unwrap().n_faces(), 0);
    assert_eq!(read_seg(&b""[..]).unwrap(), Vec::<u32>::new());
}

#[test]
fn header_only() {
    assert!(matches!(off("OFF\n"), ReadError::Header { line: 1, .. }));
    assert!(matches!(
        off("OFF\n3 1 0\n"),
        ReadError::Truncated {
            expected: 3,
            found: 0,
            ..
        }
    ));
    assert!(matches!(
        ply(PLY_ASCII_HEAD.as_bytes()),
        ReadError::Truncated {
            expected: 3,
            found: 0,
            offset: None,
            ..
        }
    ));
    let head = binary_head(false, 3, 1);
    assert!(matches!(
        ply(&head),
        ReadError::Truncated { expected: 3, found: 0, offset: Some(o), .. } if o == head.len() as u64
    ));
    assert!(matches!(
        ply(b"ply\nformat ascii 1.0\nelement vertex 3\n"),
        ReadError::Header { .. }
    ));
}

#[test]
fn truncated_vertex_and_face_lists() {
    let e = off("OFF\n3 1 0\n0 0 0\n1 0 0\n");
    assert!(
        matches!(&e, ReadError::Truncated { what, expected: 3, found: 2, .. } if what == "vertices")
    );
    assert_eq!(e.to_string(), "file ends after 2 of 3 vertices");
    let e = off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    assert!(
        matches!(&e, ReadError::Truncated { what, expected: 2, found: 1, .. } if what == "faces")
    );
    let e = ply(format!("{PLY_ASCII_HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 1").as_bytes());
    assert!(
        matches!(&e, ReadError::Truncated { what, expected: 1, found: 0, .. } if what == "faces")
    );

    let full = binary_triangle();
    // Cut inside the second vertex, then inside the face's index list.
    let head = binary_head(false, 3, 1).len();
    let e = ply(&full[..head + 12 + 5]);
    assert!(matches!(&e, ReadError::Truncated { what, found: 1, .. } if what == "vertices"));
    let e = ply(&full[..full.len() - 2]);
    assert!(matches!(
        &e,
        ReadError::Truncated { what, found: 0, offset: Some(o), .. }
            if what == "faces" && *o == (full.len() - 4) as u64
    ));
}

#[test]
fn counts_far_larger_than_the_file() {
    let dir = tempfile::tempdir().unwrap();
    // From a path the size is known: refused before reading any vertex.
    let path = tmp_file(&dir, "big.off", b"OFF\n2000000000 1 0\n0 0 0\n");
    let e = read_path(&path).unwrap_err();
    assert_eq!(e.path(), Some(path.as_path()));
    assert!(matches!(
        e.kind(),
        ReadError::CountTooLarge {
            count: 2_000_000_000,
            max: 1,
            ..
        }
    ));
    let mut bytes = binary_head(false, 2_000_000_000, 1);
    bytes.extend_from_slice(&[0; 64]);
    let path = tmp_file(&dir, "big.ply", &bytes);
    assert!(matches!(
        read_path(&path).unwrap_err().kind(),
        ReadError::CountTooLarge {
            count: 2_000_000_000,
            max: 5,
            ..
        }
    ));
    let mut bytes = binary_triangle();
    let at = bytes
        .windows(12)
        .position(|w| w == b"element face")
        .unwrap();
    bytes.splice(at..at + 14, b"element face 2000000000".iter().copied());
    let path = tmp_file(&dir, "faces.ply", &bytes);
    assert!(matches!(
        read_path(&path).unwrap_err().kind(),
        ReadError::CountTooLarge {
            count: 2_000_000_000,
            ..
        }
    ));

    // From a stream the size is unknown: the data runs out, nothing big was reserved.
    assert!(matches!(
        off("OFF\n2000000000 2000000000 0\n0 0 0\n"),
        ReadError::Truncated {
            expected: 2_000_000_000,
            found: 1,
            ..
        }
    ));
    let mut bytes = binary_head(true, 2_000_000_000, 2_000_000_000);
    bytes.extend_from_slice(&[0; 64]);
    assert!(matches!(
        ply(&bytes),
        ReadError::Truncated {
            expected: 2_000_000_000,
            found: 5,
            ..
        }
    ));
    // Counts beyond u32 indices are refused outright.
    assert!(matches!(
        off("OFF\n99999999999 0 0\n"),
        ReadError::CountTooLarge {
            count: 99_999_999_999,
            ..
        }
    ));
    assert!(matches!(
        ply(&binary_head(false, 1 << 40, 0)),
        ReadError::CountTooLarge { .. }
    ));
    assert_no_huge_allocation();
}

#[test]
fn negative_and_out_of_range_indices_name_face_index_and_line() {
    let e = off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 9001\n");
    assert_eq!(
        e.to_string(),
        "vertex index 9001 out of range in face 1 (line 7)"
    );
    assert!(matches!(
        off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
        ReadError::IndexOutOfRange {
            face: 0,
            index: -1,
            n_vertices: 3,
            line: Some(6)
        }
    ));
    assert!(matches!(
        obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\nf 1 -4 2\n"),
        ReadError::IndexOutOfRange {
            face: 1,
            index: -4,
            line: Some(6),
            ..
        }
    ));
    assert!(matches!(
        obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
        ReadError::IndexOutOfRange {
            face: 0,
            index: 0,
            line: Some(4),
            ..
        }
    ));
    assert!(matches!(
        obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n"),
        ReadError::IndexOutOfRange {
            face: 1,
            index: 4,
            n_vertices: 3,
            line: Some(5)
        }
    ));
    assert!(matches!(
        ply(format!("{PLY_ASCII_HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 3 1\n").as_bytes()),
        ReadError::IndexOutOfRange {
            face: 0,
            index: 3,
            line: Some(13),
            ..
        }
    ));
    let mut b = binary_triangle();
    let n = b.len();
    b[n - 4..].copy_from_slice(&(-5i32).to_le_bytes());
    assert!(matches!(
        ply(&b),
        ReadError::IndexOutOfRange {
            face: 0,
            index: -5,
            n_vertices: 3,
            line: None
        }
    ));
}

#[test]
fn nan_and_infinite_coordinates() {
    assert!(matches!(
        off("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"),
        ReadError::NonFinite {
            vertex: 1,
            line: Some(4)
        }
    ));
    assert!(matches!(
        obj("v 0 0 0\nv 1 0 0\nv 0 -inf 0\n"),
        ReadError::NonFinite {
            vertex: 2,
            line: Some(3)
        }
    ));
    assert!(matches!(
        obj("v 0 0 0\nv 1e999 0 0\n"),
        ReadError::NonFinite {
            vertex: 1,
            line: Some(2)
        }
    ));
    assert!(matches!(
        ply(format!("{PLY_ASCII_HEAD}0 0 0\n1 0 NaN\n0 1 0\n3 0 1 2\n").as_bytes()),
        ReadError::NonFinite {
            vertex: 1,
            line: Some(11)
        }
    ));
    let mut b = binary_triangle();
    let head = binary_head(false, 3, 1).len();
    b[head + 24..head + 28].copy_from_slice(&f32::INFINITY.to_le_bytes());
    assert!(matches!(
        ply(&b),
        ReadError::NonFinite {
            vertex: 2,
            line: None
        }
    ));
}

#[test]
fn non_numeric_tokens() {
    assert!(matches!(
        off("OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
        ReadError::Syntax { line: 4, .. }
    ));
    assert!(matches!(
        off("OFF\nthree 1 0\n"),
        ReadError::Header { line: 2, .. }
    ));
    assert!(matches!(
        off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 one 2\n"),
        ReadError::Syntax { line: 6, .. }
    ));
    assert!(matches!(
        obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/3\n"),
        ReadError::Syntax { line: 4, .. }
    ));
    assert!(matches!(obj("v 0 0\n"), ReadError::Syntax { line: 1, .. }));
    assert!(matches!(
        ply(format!("{PLY_ASCII_HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 1 two\n").as_bytes()),
        ReadError::Syntax { line: 13, .. }
    ));
    assert!(matches!(
        read_seg("0\n1\nleg\n".as_bytes()).unwrap_err(),
        ReadError::Syntax { line: 3, .. }
    ));
    assert!(matches!(
        read_seg("0\n-2\n".as_bytes()).unwrap_err(),
        ReadError::Syntax { line: 2, .. }
    ));
    // Non-UTF-8 in a number is a syntax error, in an ignored statement it is fine.
    assert!(matches!(
        read_off(&b"OFF\n1 0 0\n0 \xff 0\n"[..]).unwrap_err(),
        ReadError::Syntax { line: 3, .. }
    ));
    assert_eq!(
        read_obj(&b"o caf\xe9\nv 0 0 0\n"[..]).unwrap().n_vertices(),
        1
    );
}

#[test]
fn binary_ply_with_the_wrong_endianness_declared() {
    let le = binary_triangle();
    let text = String::from_utf8_lossy(&le[..40]).into_owned();
    assert!(text.contains("binary_little_endian"));
    let mut be = le.clone();
    let at = be
        .windows(20)
        .position(|w| w == b"binary_little_endian")
        .unwrap();
    be.splice(at..at + 20, b"binary_big_endian".iter().copied());
    // The indices 0, 1, 2 read big-endian are 0, 2^24, 2^25.
    assert!(matches!(
        ply(&be),
        ReadError::IndexOutOfRange {
            face: 0,
            index: 16_777_216,
            line: None,
            ..
        }
    ));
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

#[test]
fn faces_with_zero_to_two_vertices() {
    let verts = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
    for (face, arity) in [("0", 0), ("1 0", 1), ("2 0 1", 2), ("-3 0 1 2", 0)] {
        let e = off(&format!("{verts}{face}\n"));
        assert!(
            matches!(e, ReadError::BadFace { face: 0, arity: a, line: Some(6) } if a == arity),
            "{face}: {e}"
        );
    }
    assert_eq!(
        off(&format!("{verts}2 0 1\n")).to_string(),
        "face 0 has 2 vertices (line 6); a face needs at least 3"
    );
    let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    assert!(matches!(
        obj(&format!("{v}f\n")),
        ReadError::BadFace {
            face: 0,
            arity: 0,
            line: Some(4)
        }
    ));
    assert!(matches!(
        obj(&format!("{v}f 1 2 3\nf 1 2\n")),
        ReadError::BadFace {
            face: 1,
            arity: 2,
            line: Some(5)
        }
    ));
    assert!(matches!(
        ply(format!("{PLY_ASCII_HEAD}0 0 0\n1 0 0\n0 1 0\n2 0 1\n").as_bytes()),
        ReadError::BadFace {
            face: 0,
            arity: 2,
            line: Some(13)
        }
    ));
    let mut b = binary_head(false, 3, 1);
    b.extend_from_slice(&[0; 36]);
    b.push(1);
    b.extend_from_slice(&0i32.to_le_bytes());
    assert!(matches!(
        ply(&b),
        ReadError::BadFace {
            face: 0,
            arity: 1,
            line: None
        }
    ));
    // A negative binary list count is its own error, with the record's byte offset.
    let mut b = binary_head(false, 3, 1);
    let at = b.windows(5).position(|w| w == b"uchar").unwrap();
    b.splice(at..at + 5, b"char ".iter().copied());
    let head = b.len();
    b.extend_from_slice(&[0; 36]);
    b.push(0xfe);
    assert!(matches!(
        ply(&b),
        ReadError::Binary { index: 0, offset, .. } if offset == head as u64 + 36
    ));
}

#[test]
fn gz_that_is_not_gzip_and_corrupt_gzip() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp_file(&dir, "plain.off.gz", b"OFF\n0 0 0\n");
    let e = read_path(&path).unwrap_err();
    assert!(matches!(e.kind(), ReadError::NotGzip { first } if first == b"OF"));
    assert!(e.to_string().starts_with(&path.display().to_string()));
    assert!(matches!(
        read_seg_path(&tmp_file(&dir, "l.seg.gz", b"1\n"))
            .unwrap_err()
            .kind(),
        ReadError::NotGzip { .. }
    ));
    let path = tmp_file(&dir, "empty.obj.gz", b"");
    assert!(
        matches!(read_path(&path).unwrap_err().kind(), ReadError::NotGzip { first } if first.is_empty())
    );
    let path = tmp_file(
        &dir,
        "corrupt.ply.gz",
        &[0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3, 0xff, 0xff, 0xff],
    );
    assert!(matches!(
        read_path(&path).unwrap_err().kind(),
        ReadError::Io { .. }
    ));
}

#[test]
fn unsupported_or_missing_files_name_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = tmp_file(&dir, "mesh.3ds", b"MM");
    let e = read_path(&path).unwrap_err();
    assert!(matches!(e.kind(), ReadError::UnsupportedFormat { name } if name == "mesh.3ds"));
    let missing = dir.path().join("missing.obj");
    let e = read_path(&missing).unwrap_err();
    assert!(matches!(e.kind(), ReadError::Io { .. }));
    assert!(e.to_string().contains("missing.obj"));
}

#[test]
fn malformed_ply_headers() {
    let cases: [&[u8]; 8] = [
        b"plyx\n",
        b"ply\nformat binary_middle_endian 1.0\nend_header\n",
        b"ply\nformat ascii 1.0\nproperty float x\nend_header\n",
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n",
        b"ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n",
        b"ply\nformat ascii 1.0\nelement face 1\nproperty int vertex_indices\nend_header\n",
        b"ply\nelement vertex 0\nend_header\n",
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
    ];
    for bytes in cases {
        let e = ply(bytes);
        assert!(
            matches!(e, ReadError::Header { .. }),
            "{}: {e}",
            String::from_utf8_lossy(bytes)
        );
    }
    // A megabyte of header without end_header stops there.
    let mut long = b"ply\n".to_vec();
    long.extend(std::iter::repeat_n(b"comment padding padding padding\n", 40_000).flatten());
    assert!(matches!(ply(&long), ReadError::Header { .. }));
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
        let head = binary_head(false, 3, 1).len();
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
fn a_long_line_inside_gzip_is_refused_too() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.obj.gz");
    let mut gz = flate2::write::GzEncoder::new(
        std::fs::File::create(&path).unwrap(),
        flate2::Compression::fast(),
    );
    gz.write_all(b"v 0 0 0\n").unwrap();
    let chunk = vec![b'#'; 1 << 16];
    for _ in 0..(3 * imseg_halfedge::io::MAX_LINE_BYTES / chunk.len()) {
        gz.write_all(&chunk).unwrap();
    }
    gz.write_all(b"\nv 1 0 0\n").unwrap();
    gz.finish().unwrap();
    let e = read_path(&path).unwrap_err();
    assert!(
        matches!(e.kind(), ReadError::LineTooLong { line: 2, .. }),
        "{e}"
    );
    assert!(
        e.to_string().starts_with(&path.display().to_string()),
        "{e}"
    );
}

#[test]
fn seg_labels_beyond_u32_are_out_of_range() {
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
}

#[test]
fn four_dimensional_off_is_named_as_such() {
    for magic in ["4OFF", "4nOFF", "C4OFF"] {
        let text = format!("{magic}\n3 1 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n");
        let e = read_off(text.as_bytes()).unwrap_err();
        assert!(
            matches!(&e, ReadError::Header { line: 1, message } if message.contains("only 3-dimensional OFF")),
            "{magic}: {e}"
        );
    }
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

/// Makes a FIFO at `path` with mkfifo(1); false (with a note on stderr) where that fails.
#[cfg(unix)]
fn mkfifo(path: &Path) -> bool {
    let ok = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        eprintln!("skipping: mkfifo {} failed", path.display());
    }
    ok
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
    let listing = || {
        let mut n: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        n.sort();
        n
    };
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

/// Makes a character device node (`mknod -m666 PATH c MAJOR MINOR`); false with a note on
/// stderr where that is not possible (not root, or a file system without device nodes).
#[cfg(unix)]
fn mknod(path: &Path, major: u32, minor: u32) -> bool {
    let ok = std::process::Command::new("mknod")
        .args(["-m666"])
        .arg(path)
        .args(["c", &major.to_string(), &minor.to_string()])
        .status()
        .is_ok_and(|s| s.success())
        && std::fs::OpenOptions::new().write(true).open(path).is_ok();
    if !ok {
        eprintln!(
            "skipping: cannot make the device node {} {major},{minor} (needs root and a file system that allows devices)",
            path.display()
        );
    }
    ok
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
