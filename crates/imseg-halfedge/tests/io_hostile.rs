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
    let path = tmp_file(&dir, "mesh.stl", b"solid");
    let e = read_path(&path).unwrap_err();
    assert!(matches!(e.kind(), ReadError::UnsupportedFormat { name } if name == "mesh.stl"));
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
