//! The table of hostile input files (issue 7, issue 20's input cases), defined once for every
//! layer that meets them.
//!
//! Each [`Case`] is a file as a user would hand it to `imseg`: its name (the extension picks
//! the reader), its bytes, what the library does with it ([`Library`]: the reader's error
//! kind, cleaning's error or repairs, or the pipeline refusing the options) and what the
//! command line shows (exit code, fragments of the message). Each layer asserts its part once
//! per case, in one test per [`Case::concern`] named after it:
//!
//! - `crates/imseg-halfedge/tests/it/hostile.rs`: the error kind and where it points (line,
//!   face, vertex, edge, byte offset), read from the file and from a stream of unknown size,
//!   cleaning's error or exact repairs;
//! - `crates/imseg-segment/tests/it/hostile.rs`: the pipeline's [`Library::Pipeline`] cases;
//! - `crates/imseg/tests/it/hostile.rs`: every case through `imseg segment` and `imseg info`
//!   (exit code, the message naming the file and the element, no panic, no output written, the
//!   input untouched).
//!
//! `cargo test negative_index` runs one concern in every layer.

use std::ffi::OsStr;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use imseg_halfedge::io::ReadError::{
    self, BadFace, Binary, CountTooLarge, Header, IndexOutOfRange, Io, LineTooLong, NonFinite,
    NotGzip, Syntax, Truncated, UnsupportedFormat,
};
use imseg_halfedge::{FaceId, MeshError, TriangleSoup, VertexId, generators};

/// One hostile file and what each layer must make of it.
#[derive(Debug, Clone)]
pub struct Case {
    /// The test that covers it in each layer (several cases share one).
    pub concern: &'static str,
    /// The file name, unique in the table; its extension picks the reader.
    pub file: &'static str,
    /// The file's bytes; `None` for a file that does not exist.
    pub bytes: Option<Vec<u8>>,
    /// Cleaning refuses non-manifold elements (`--reject-non-manifold`) instead of splitting.
    pub reject_non_manifold: bool,
    /// `-k` and `--band` for the pipeline (the command line's `-k 2 --band 6` unless the case
    /// is about them).
    pub k: usize,
    /// See [`Case::k`].
    pub band: usize,
    /// What the library does with the file.
    pub library: Library,
    /// Exit code of `imseg segment` (and of `imseg info` unless the pipeline refuses it): 0,
    /// or 2 for an input error.
    pub exit: i32,
    /// Fragments of the message: the library error's and, after the file name, the command
    /// line's.
    pub message: &'static [&'static str],
}

/// What the library makes of a [`Case`].
#[derive(Debug, Clone)]
pub enum Library {
    /// `read_path` fails with an error of this kind (checked on [`ReadError::kind`]);
    /// `stream` is the kind when the same bytes are read from a stream of unknown size, where
    /// that differs (the size check needs the file's size).
    Read {
        /// The kind read from the file.
        path: fn(&ReadError) -> bool,
        /// The kind read from a stream, if different.
        stream: Option<fn(&ReadError) -> bool>,
    },
    /// The file reads, with `vertices` vertices and no face; `clean` returns
    /// [`MeshError::Empty`] and the command line refuses the file before cleaning.
    NoFaces {
        /// Vertices read.
        vertices: usize,
    },
    /// The file reads; `clean` fails with this error.
    Clean(fn(&MeshError) -> bool),
    /// The file reads and cleans with exactly these repairs (`CleanReport` fields, by name,
    /// as `imseg info --json` shows them under `cleaning`) into a mesh of `faces` faces in
    /// one component per entry of `genus`, of that genus.
    Repaired {
        /// Repair counts by field name; the fields not named are 0.
        counts: &'static [(&'static str, usize)],
        /// Faces left.
        faces: usize,
        /// Genus of each connected component of the clean mesh.
        genus: &'static [u32],
    },
    /// The file reads and cleans; `segment` with [`Case::k`] and [`Case::band`] refuses the
    /// options (an input error).
    Pipeline,
}

/// The repair counts `imseg info --json` shows under `cleaning`, in its order.
pub const REPAIRS: [&str; 10] = [
    "welded_vertices",
    "repeated_index_faces",
    "zero_area_faces",
    "duplicate_faces",
    "unreferenced_vertices",
    "non_manifold_edges_split",
    "non_manifold_vertices_split",
    "faces_flipped",
    "components_reversed",
    "vertices_added",
];

impl Case {
    /// Writes the file into `dir` (unless it is the missing one) and returns its path.
    ///
    /// # Panics
    /// When the file cannot be written.
    #[must_use]
    pub fn write_in(&self, dir: &Path) -> PathBuf {
        let path = dir.join(self.file);
        if let Some(bytes) = &self.bytes {
            std::fs::write(&path, bytes).expect("write the case's file");
        }
        path
    }

    /// The expected count of repair `name` for a [`Library::Repaired`] case (0 if not named).
    #[must_use]
    pub fn repair(&self, name: &str) -> usize {
        match &self.library {
            Library::Repaired { counts, .. } => counts
                .iter()
                .find(|(n, _)| *n == name)
                .map_or(0, |&(_, c)| c),
            _ => 0,
        }
    }

    /// Whether the command line fails before the pipeline (so `imseg info` fails the same way).
    #[must_use]
    pub fn fails_before_the_pipeline(&self) -> bool {
        !matches!(self.library, Library::Repaired { .. } | Library::Pipeline)
    }
}

/// The table as it is written: rows added under the current concern.
#[derive(Default)]
struct Table {
    concern: &'static str,
    cases: Vec<Case>,
}

impl Table {
    fn concern(&mut self, name: &'static str) {
        self.concern = name;
    }

    fn case(
        &mut self,
        file: &'static str,
        bytes: impl Into<Vec<u8>>,
        library: Library,
        message: &'static [&'static str],
    ) -> &mut Case {
        let exit = if matches!(library, Library::Repaired { .. }) {
            0
        } else {
            2
        };
        self.cases.push(Case {
            concern: self.concern,
            file,
            bytes: Some(bytes.into()),
            reject_non_manifold: false,
            k: 2,
            band: 6,
            library,
            exit,
            message,
        });
        self.cases.last_mut().expect("just pushed")
    }

    /// A file that fails to read with an error of kind `path`.
    fn read(
        &mut self,
        file: &'static str,
        bytes: impl Into<Vec<u8>>,
        path: fn(&ReadError) -> bool,
        message: &'static [&'static str],
    ) -> &mut Case {
        self.case(file, bytes, Library::Read { path, stream: None }, message)
    }

    /// A file that reads and that cleaning refuses with `error`.
    fn clean(
        &mut self,
        file: &'static str,
        bytes: impl Into<Vec<u8>>,
        error: fn(&MeshError) -> bool,
        message: &'static [&'static str],
    ) -> &mut Case {
        self.case(file, bytes, Library::Clean(error), message)
    }

    /// A file that reads and cleans with these repairs, into `faces` faces in components of
    /// these genera.
    fn repaired(
        &mut self,
        file: &'static str,
        bytes: impl Into<Vec<u8>>,
        counts: &'static [(&'static str, usize)],
        faces: usize,
        genus: &'static [u32],
    ) {
        let library = Library::Repaired {
            counts,
            faces,
            genus,
        };
        self.case(file, bytes, library, &[]);
    }
}

impl Case {
    /// The kind when the bytes are read from a stream instead of the file.
    fn stream(&mut self, kind: fn(&ReadError) -> bool) -> &mut Self {
        if let Library::Read { stream, .. } = &mut self.library {
            *stream = Some(kind);
        }
        self
    }
}

/// Every case, grouped by concern in the order of issue 7's list (then issue 20's inputs).
#[must_use]
#[rustfmt::skip]
pub fn cases() -> Vec<Case> {
    let off3 = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
    let obj3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    let ply3 = format!("{}0 0 0\n1 0 0\n0 1 0\n", ply_header("ascii", 3, 1));
    let tet = binary_ply(&generators::tetrahedron());
    let tet_head = ply_header("binary_little_endian", 4, 4).len();
    let triangle = binary_ply(&TriangleSoup::new(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        vec![[0, 1, 2]],
    ));
    let le = |n_vertices, n_faces| ply_header("binary_little_endian", n_vertices, n_faces).into_bytes();
    let mut t = Table::default();

    // ---- readers: from a file the size is known, and a count that cannot fit is refused
    // before anything is read (or allocated); from a stream, capacities are capped and the
    // data runs out. Files padded with a comment (PAD) get past the size check.
    t.concern("empty_file");
    t.read("empty.off", "", |e| matches!(e, Header { line: 1, .. }), &["line 1", "empty file"]);
    t.read("empty.ply", "", |e| matches!(e, Header { line: 1, .. }), &["line 1", "empty file"]);
    // OBJ has no header: an empty OBJ is an empty soup.
    t.case("empty.obj", "", Library::NoFaces { vertices: 0 }, &["the file holds no faces"]);

    t.concern("header_only");
    t.read("header.off", "OFF\n3 1 0\n",
        |e| matches!(e, CountTooLarge { what, count: 3, max: 0 } if what == "vertices"),
        &["header claims 3 vertices but at most 0 are possible"])
        .stream(|e| matches!(e, Truncated { what, expected: 3, found: 0, offset: None } if what == "vertices"));
    t.read("padded-header.off", format!("OFF\n3 1 0\n{PAD}"),
        |e| matches!(e, Truncated { what, expected: 3, found: 0, offset: None } if what == "vertices"),
        &["file ends after 0 of 3 vertices"]);
    t.read("magic-only.off", "OFF\n", |e| matches!(e, Header { line: 1, .. }), &["line 1"]);
    t.read("header.ply", ply_header("ascii", 3, 1),
        |e| matches!(e, CountTooLarge { what, count: 3, max: 0 } if what == "vertices"),
        &["header claims 3 vertices but at most 0 are possible"])
        .stream(|e| matches!(e, Truncated { expected: 3, found: 0, offset: None, .. }));
    t.read("binary-header.ply", le(3, 1),
        |e| matches!(e, CountTooLarge { what, count: 3, max: 0 } if what == "vertices"),
        &["header claims 3 vertices but at most 0 are possible"])
        .stream(|e| {
            let head = ply_header("binary_little_endian", 3, 1).len() as u64;
            matches!(e, Truncated { expected: 3, found: 0, offset: Some(o), .. } if *o == head)
        });
    t.read("unended-header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n",
        |e| matches!(e, Header { .. }), &["bad header"]);

    t.concern("truncated_vertex_list");
    t.read("vertices.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n",
        |e| matches!(e, CountTooLarge { what, count: 4, max: 2 } if what == "vertices"),
        &["header claims 4 vertices but at most 2 are possible"])
        .stream(|e| {
            matches!(e, Truncated { what, expected: 4, found: 2, .. } if what == "vertices")
                && e.to_string() == "file ends after 2 of 4 vertices"
        });
    t.read("padded-vertices.off", format!("OFF\n4 1 0\n0 0 0\n1 0 0\n{PAD}"),
        |e| matches!(e, Truncated { what, expected: 4, found: 2, offset: None } if what == "vertices"),
        &["file ends after 2 of 4 vertices"]);
    // Binary, cut inside the third vertex: the offset is where the incomplete record starts.
    t.read("vertices.ply", &tet[..tet_head + 12 * 2 + 5],
        |e| matches!(e, CountTooLarge { what, count: 4, max: 2 } if what == "vertices"),
        &["header claims 4 vertices but at most 2 are possible"])
        .stream(|e| {
            let at = ply_header("binary_little_endian", 4, 4).len() as u64 + 12 * 2;
            matches!(e, Truncated { what, expected: 4, found: 2, offset: Some(o) } if what == "vertices" && *o == at)
        });

    t.concern("truncated_face_list");
    t.read("faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        |e| matches!(e, CountTooLarge { what, count: 2, max: 1 } if what == "faces"),
        &["header claims 2 faces but at most 1 are possible"])
        .stream(|e| matches!(e, Truncated { what, expected: 2, found: 1, .. } if what == "faces"));
    t.read("padded-faces.off", format!("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n{PAD}"),
        |e| matches!(e, Truncated { what, expected: 2, found: 1, offset: None } if what == "faces"),
        &["file ends after 1 of 2 faces"]);
    t.read("faces-ascii.ply", format!("{ply3}3 0 1"),
        |e| matches!(e, Truncated { what, expected: 1, found: 0, .. } if what == "faces"),
        &["file ends after 0 of 1 faces"]);
    // Binary, cut inside the last face's last index, which the offset names.
    t.read("faces.ply", &tet[..tet.len() - 3],
        |e| {
            let last = binary_ply(&generators::tetrahedron()).len() as u64 - 4;
            matches!(e, Truncated { what, expected: 4, found: 3, offset: Some(o) } if what == "faces" && *o == last)
        },
        &["file ends after 3 of 4 faces at byte offset 265"]);
    // A face line with fewer indices than it declares.
    t.read("short-face.off", format!("{off3}4 0 1 2\n"), |e| matches!(e, Syntax { line: 6, .. }), &["line 6"]);

    t.concern("counts_far_larger_than_the_file");
    t.read("big.off", "OFF\n100000 200000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        |e| matches!(e, CountTooLarge { what, count: 100_000, .. } if what == "vertices"),
        &["header claims 100000 vertices"])
        // (the face line "3 0 1 2" reads as a fourth vertex with an extra column)
        .stream(|e| matches!(e, Truncated { expected: 100_000, found: 4, .. }));
    t.read("big.ply", [le(50_000, 1), vec![0; 64]].concat(),
        |e| matches!(e, CountTooLarge { what, count: 50_000, max: 5 } if what == "vertices"),
        &["header claims 50000 vertices but at most 5 are possible"])
        .stream(|e| matches!(e, Truncated { what, expected: 50_000, found: 5, .. } if what == "vertices"));
    // The face count too large once the vertices are accounted for: 8 bytes (and the spare
    // one) hold at most 9 faces of one count byte each.
    t.read("many-faces.ply", [le(1, 1_000), vec![0; 20]].concat(),
        |e| matches!(e, CountTooLarge { what, count: 1_000, max: 9 } if what == "faces"),
        &["header claims 1000 faces but at most 9 are possible"])
        // (from a stream the zeros read as a face of no vertices)
        .stream(|e| matches!(e, BadFace { face: 0, arity: 0, line: None }));
    t.read("ids.ply", le(1 << 40, 0), |e| matches!(e, CountTooLarge { count, .. } if *count == 1 << 40),
        &["header claims 1099511627776 vertices"]);

    t.concern("two_billion_count_claimed_in_a_tiny_file");
    t.read("liar.off", "OFF\n2000000000 2000000000 0\n0 0 0\n",
        |e| matches!(e, CountTooLarge { count: 2_000_000_000, max: 1, .. }),
        &["header claims 2000000000 vertices but at most 1 are possible"])
        .stream(|e| matches!(e, Truncated { expected: 2_000_000_000, found: 1, .. }));
    t.read("liar.ply", [le(2_000_000_000, 2_000_000_000), vec![0; 12]].concat(),
        |e| matches!(e, CountTooLarge { count: 2_000_000_000, max: 1, .. }),
        &["header claims 2000000000 vertices but at most 1 are possible"])
        .stream(|e| matches!(e, Truncated { expected: 2_000_000_000, found: 1, .. }));
    // Beyond u32 ids: refused whatever the size.
    t.read("ids.off", "OFF\n5000000000 0 0\n",
        |e| matches!(e, CountTooLarge { count: 5_000_000_000, max: 4_294_967_295, .. }),
        &["header claims 5000000000 vertices but at most 4294967295 are possible"]);

    t.concern("negative_index");
    t.read("negative.off", format!("{off3}3 0 -1 2\n"),
        |e| matches!(e, IndexOutOfRange { face: 0, index: -1, n_vertices: 3, line: Some(6) })
            && e.to_string() == "vertex index -1 out of range in face 0 (line 6)",
        &["vertex index -1 out of range in face 0 (line 6)"]);
    // OBJ: -4 with three vertices read so far points before the first; blank lines count.
    t.read("negative.obj", format!("{obj3}f 1 2 3\n\nf -1 -2 -4\n"),
        |e| matches!(e, IndexOutOfRange { face: 1, index: -4, n_vertices: 3, line: Some(6) }),
        &["vertex index -4 out of range in face 1 (line 6)"]);
    // OBJ index 0 does not exist (1-based).
    t.read("zero.obj", format!("{obj3}f 0 1 2\n"),
        |e| matches!(e, IndexOutOfRange { face: 0, index: 0, n_vertices: 3, line: Some(4) }),
        &["vertex index 0 out of range in face 0 (line 4)"]);
    t.read("negative.ply", with_last_index(&triangle, -5),
        |e| matches!(e, IndexOutOfRange { face: 0, index: -5, n_vertices: 3, line: None }),
        &["vertex index -5 out of range in face 0 (3 vertices)"]);

    t.concern("out_of_range_index");
    t.read("range.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
        |e| matches!(e, IndexOutOfRange { face: 1, index: 3, n_vertices: 3, line: Some(7) })
            && e.to_string() == "vertex index 3 out of range in face 1 (line 7)",
        &["vertex index 3 out of range in face 1 (line 7)"]);
    t.read("range.obj", format!("{obj3}f 1 2 3\nf 1 2 4\n"),
        |e| matches!(e, IndexOutOfRange { face: 1, index: 4, n_vertices: 3, line: Some(5) }),
        &["vertex index 4 out of range in face 1 (line 5)"]);
    t.read("range-ascii.ply", format!("{ply3}3 0 3 1\n"),
        |e| matches!(e, IndexOutOfRange { face: 0, index: 3, n_vertices: 3, line: Some(13) }),
        &["vertex index 3 out of range in face 0 (line 13)"]);
    t.read("range.ply", with_last_index(&tet, 7),
        |e| matches!(e, IndexOutOfRange { face: 3, index: 7, n_vertices: 4, line: None }),
        &["vertex index 7 out of range in face 3 (4 vertices)"]);

    t.concern("nan_and_inf_coordinates");
    t.read("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
        |e| matches!(e, NonFinite { vertex: 1, line: Some(4) }), &["non-finite coordinate in vertex 1 (line 4)"]);
    t.read("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n",
        |e| matches!(e, NonFinite { vertex: 2, line: Some(5) }), &["non-finite coordinate in vertex 2 (line 5)"]);
    t.read("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n",
        |e| matches!(e, NonFinite { vertex: 2, line: Some(3) }), &["non-finite coordinate in vertex 2 (line 3)"]);
    // Overflow to infinity counts too (1e999 parses as inf).
    t.read("overflow.obj", "v 0 0 0\nv 1e999 0 0\n",
        |e| matches!(e, NonFinite { vertex: 1, line: Some(2) }), &["non-finite coordinate in vertex 1 (line 2)"]);
    t.read("nan-ascii.ply", format!("{}0 0 0\n1 0 NaN\n0 1 0\n3 0 1 2\n", ply_header("ascii", 3, 1)),
        |e| matches!(e, NonFinite { vertex: 1, line: Some(11) }), &["non-finite coordinate in vertex 1 (line 11)"]);
    t.read("nan.ply", with_coordinate(&tet, 1, 0, f32::NAN),
        |e| matches!(e, NonFinite { vertex: 1, line: None }), &["non-finite coordinate in vertex 1"]);

    t.concern("non_numeric_tokens");
    t.read("words.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n",
        |e| matches!(e, Syntax { line: 4, .. }), &["line 4", "\"zero\""]);
    t.read("count-word.off", "OFF\nthree 1 0\n", |e| matches!(e, Header { line: 2, .. }), &["line 2", "\"three\""]);
    t.read("face-word.off", format!("{off3}3 0 1 two\n"), |e| matches!(e, Syntax { line: 6, .. }), &["line 6", "\"two\""]);
    t.read("words.obj", format!("{obj3}f 1 2 c\n"), |e| matches!(e, Syntax { line: 4, .. }), &["line 4", "\"c\""]);
    t.read("slash.obj", format!("{obj3}f 1 2 x/3\n"), |e| matches!(e, Syntax { line: 4, .. }), &["line 4"]);
    t.read("short-vertex.obj", "v 0 0\n", |e| matches!(e, Syntax { line: 1, .. }), &["line 1"]);
    t.read("vertex-word.ply", format!("{}0 0 0\n1 0 0\n0 one 0\n3 0 1 2\n", ply_header("ascii", 3, 1)),
        |e| matches!(e, Syntax { line: 12, .. }), &["line 12", "\"one\""]);
    t.read("face-word.ply", format!("{ply3}3 0 1 two\n"), |e| matches!(e, Syntax { line: 13, .. }), &["line 13", "\"two\""]);
    // Non-UTF-8 in a number is a syntax error.
    t.read("latin1.off", &b"OFF\n1 0 0\n0 \xff 0\n"[..], |e| matches!(e, Syntax { line: 3, .. }), &["line 3"]);

    // A little-endian file declared big-endian: the coordinates ±1.0 read big-endian are
    // ±4.6e-41 (finite), the count byte 3 has no byte order, the index 0 reads as 0 and the
    // index 1 of face 0 as 0x01000000: a named error, never a panic or a huge allocation.
    t.concern("binary_ply_with_the_wrong_endianness_declared");
    t.read("endian.ply", [ply_header("binary_big_endian", 4, 4).as_bytes(), &tet[tet_head..]].concat(),
        |e| matches!(e, IndexOutOfRange { face: 0, index: 16_777_216, n_vertices: 4, line: None }),
        &["vertex index 16777216 out of range in face 0 (4 vertices)"]);

    t.concern("faces_with_zero_to_two_vertices");
    // Padded after the face on its line, so that the size check passes.
    for (file, face, arity) in [("arity0.off", "0", 0), ("arity1.off", "1 0", 1), ("arity2.off", "2 0 1", 2)] {
        let message: &'static [&'static str] = match arity {
            0 => &["face 0 has 0 vertices (line 6)"],
            1 => &["face 0 has 1 vertices (line 6)"],
            _ => &["face 0 has 2 vertices (line 6); a face needs at least 3"],
        };
        let kind: fn(&ReadError) -> bool = match arity {
            0 => |e| matches!(e, BadFace { face: 0, arity: 0, line: Some(6) }),
            1 => |e| matches!(e, BadFace { face: 0, arity: 1, line: Some(6) }),
            _ => |e| {
                matches!(e, BadFace { face: 0, arity: 2, line: Some(6) })
                    && e.to_string() == "face 0 has 2 vertices (line 6); a face needs at least 3"
            },
        };
        t.read(file, format!("{off3}{face} {PAD}"), kind, message);
    }
    t.read("negative-arity.off", format!("{off3}-3 0 1 2\n"),
        |e| matches!(e, BadFace { face: 0, arity: 0, line: Some(6) }), &["face 0 has 0 vertices (line 6)"]);
    // Unpadded, the short face line cannot hold a face at all: the size check names the count.
    t.read("short.off", format!("{off3}2 0 1\n"),
        |e| matches!(e, CountTooLarge { what, count: 1, max: 0 } if what == "faces"),
        &["header claims 1 faces but at most 0 are possible"])
        .stream(|e| matches!(e, BadFace { face: 0, arity: 2, line: Some(6) }));
    t.read("arity0.obj", format!("{obj3}f\n"),
        |e| matches!(e, BadFace { face: 0, arity: 0, line: Some(4) }), &["face 0 has 0 vertices (line 4)"]);
    t.read("arity2.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n",
        |e| matches!(e, BadFace { face: 0, arity: 2, line: Some(3) }), &["face 0 has 2 vertices (line 3)"]);
    t.read("arity2-ascii.ply", format!("{ply3}2 0 1\n"),
        |e| matches!(e, BadFace { face: 0, arity: 2, line: Some(13) }), &["face 0 has 2 vertices (line 13)"]);
    t.read("arity1.ply", [le(3, 1), vec![0; 36], vec![1], 0i32.to_le_bytes().to_vec()].concat(),
        |e| matches!(e, BadFace { face: 0, arity: 1, line: None }), &["face 0 has 1 vertices; a face needs at least 3"]);
    // A negative binary list count is its own error, with the record's byte offset.
    t.read("negative-count.ply", [replace_first(le(3, 1), b"uchar", b"char "), vec![0; 36], vec![0xfe]].concat(),
        |e| {
            let at = ply_header("binary_little_endian", 3, 1).len() as u64 + 36;
            matches!(e, Binary { index: 0, offset, .. } if *offset == at)
        },
        &["face 0 at byte offset"]);

    t.concern("malformed_ply_headers");
    for (file, text) in [
        ("bad-magic.ply", "plyx\n".to_string()),
        ("bad-format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n".into()),
        ("property-first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n".into()),
        ("no-x.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n".into()),
        ("float-count.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n".into()),
        ("scalar-indices.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty int vertex_indices\nend_header\n".into()),
        ("no-format.ply", "ply\nelement vertex 0\nend_header\n".into()),
        ("bad-type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n".into()),
        // A megabyte of header without end_header stops there.
        ("endless-header.ply", format!("ply\n{}", "comment padding padding padding\n".repeat(40_000))),
    ] {
        t.read(file, text, |e| matches!(e, Header { .. }), &["bad header"]);
    }

    t.concern("gzip_that_is_not_gzip_or_is_cut");
    t.read("plain.off.gz", off_text(&generators::tetrahedron()),
        |e| matches!(e, NotGzip { first } if first == b"OF"), &["not gzip", "[4f, 46]"]);
    t.read("empty.obj.gz", "", |e| matches!(e, NotGzip { first } if first.is_empty()), &["not gzip"]);
    t.read("corrupt.ply.gz", [0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3, 0xff, 0xff, 0xff],
        |e| matches!(e, Io { .. }), &["cannot read"]);
    let sphere = gzip(off_text(&generators::icosphere(2)).as_bytes());
    t.read("cut.off.gz", &sphere[..sphere.len() / 2], |e| matches!(e, Io { .. }), &["incomplete deflate stream"]);

    t.concern("a_long_line_inside_gzip");
    let hashes = vec![b'#'; 3 * imseg_halfedge::io::MAX_LINE_BYTES];
    t.read("long.obj.gz", gzip(&[&b"v 0 0 0\n"[..], &hashes, b"\nv 1 0 0\n"].concat()),
        |e| matches!(e, LineTooLong { line: 2, .. }), &["line 2 is longer than 1048576 bytes"]);

    t.concern("unsupported_or_missing_files");
    t.read("mesh.3ds", "MM", |e| matches!(e, UnsupportedFormat { name } if name == "mesh.3ds"),
        &["unsupported mesh format \"mesh.3ds\""]);
    t.read("missing.obj", "", |e| matches!(e, Io { .. }), &["cannot read"]).bytes = None;

    t.concern("four_dimensional_off");
    for (file, magic, message) in [
        ("4d.off", "4OFF", &["\"4OFF\": only 3-dimensional OFF is supported"]),
        ("4n.off", "4nOFF", &["\"4nOFF\": only 3-dimensional OFF is supported"]),
        ("c4.off", "C4OFF", &["\"C4OFF\": only 3-dimensional OFF is supported"]),
    ] {
        t.read(file, format!("{magic}\n3 1 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n"),
            |e| matches!(e, Header { line: 1, message } if message.contains("only 3-dimensional OFF")),
            message);
    }

    // ---- cleaning: refusals, and the repairs `imseg info` counts ------------------------------
    t.concern("all_faces_degenerate");
    // A repeated vertex, and three collinear points (zero area).
    t.clean("flat.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0 1\n3 0 1 2\n",
        |e| *e == MeshError::Empty, &["no faces left"]);

    t.concern("duplicate_faces");
    // The first face twice more, once reversed.
    let mut duplicates = generators::tetrahedron();
    let first = duplicates.triangles[0];
    duplicates.triangles.extend([first, [first[0], first[2], first[1]]]);
    t.repaired("duplicates.off", off_text(&duplicates), &[("duplicate_faces", 2)], 4, &[0]);

    t.concern("three_faces_on_one_edge");
    t.repaired("fin.off", FIN, &[("non_manifold_edges_split", 1), ("vertices_added", 2)], 3, &[0, 0]);
    t.clean("fin-rejected.off", FIN,
        |e| *e == MeshError::NonManifoldEdge { a: VertexId(0), b: VertexId(2), faces: vec![FaceId(0), FaceId(1), FaceId(2)] },
        &["non-manifold edge (v0, v2) shared by faces f0, f1, f2"])
        .reject_non_manifold = true;

    t.concern("bow_tie_vertex");
    t.repaired("bowtie.off", BOW_TIE, &[("non_manifold_vertices_split", 1), ("vertices_added", 1)], 2, &[0, 0]);
    t.clean("bowtie-rejected.off", BOW_TIE,
        |e| *e == MeshError::NonManifoldVertex { vertex: VertexId(0), n_fans: 2 },
        &["non-manifold vertex v0: its faces form 2 separate fans"])
        .reject_non_manifold = true;

    t.concern("inconsistent_orientation");
    t.repaired("flipped.off", off_text(&flipped_icosphere()), &[("faces_flipped", 1)], 80, &[0]);

    t.concern("moebius_strip");
    t.clean("moebius.off", off_text(&generators::mobius_strip(12)),
        |e| matches!(e, MeshError::NonOrientable { component: 0, .. }),
        &["component 0 is non-orientable (orientation contradiction at face f"]);

    t.concern("isolated_vertices_only");
    t.case("points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", Library::NoFaces { vertices: 3 }, &["the file holds no faces"]);
    t.case("points.obj", "v 0 0 0\nv 1 1 1\n", Library::NoFaces { vertices: 2 }, &["the file holds no faces"]);

    // ---- the pipeline refusing the options ---------------------------------------------------
    t.concern("fewer_vertices_than_k");
    t.case("tetrahedron.off", off_text(&generators::tetrahedron()), Library::Pipeline, &["k = 5", "4 vertices"]).k = 5;

    t.concern("k_larger_than_the_band");
    let c = t.case("sphere.off", off_text(&generators::icosphere(2)), Library::Pipeline,
        &["k = 12 is larger than the band of 10"]);
    (c.k, c.band) = (12, 10);

    t.cases
}

/// The cases of one concern, in table order.
///
/// # Panics
/// When the table has none (a misspelt concern).
#[must_use]
pub fn concern(name: &str) -> Vec<Case> {
    let found: Vec<Case> = cases().into_iter().filter(|c| c.concern == name).collect();
    assert!(!found.is_empty(), "no hostile case of concern {name:?}");
    found
}

/// The case written as `file`.
///
/// # Panics
/// When there is none.
#[must_use]
pub fn by_file(file: &str) -> Case {
    cases()
        .into_iter()
        .find(|c| c.file == file)
        .unwrap_or_else(|| panic!("no hostile case {file:?}"))
}

/// The concerns of the table, each once, in table order; with `pipeline` only those whose
/// cases are [`Library::Pipeline`], else only the others.
#[must_use]
pub fn concerns(pipeline: bool) -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Vec::new();
    for c in cases() {
        if matches!(c.library, Library::Pipeline) == pipeline && !names.contains(&c.concern) {
            names.push(c.concern);
        }
    }
    names
}

/// Declares one `#[test]` per concern named, each running `$check(&case)` on every case of
/// the concern, and a test that the names are exactly `$expected` (all of the table's
/// concerns of the layer), so that no case goes untested in the layer.
#[macro_export]
macro_rules! hostile_tests {
    ($check:path, $expected:expr; $($concern:ident),+ $(,)?) => {
        $(
            #[test]
            fn $concern() {
                for case in $crate::hostile::concern(stringify!($concern)) {
                    $check(&case);
                }
            }
        )+

        #[test]
        fn every_concern_of_the_table_has_a_test() {
            let mut tested = vec![$(stringify!($concern)),+];
            let mut expected: Vec<&str> = $expected;
            tested.sort_unstable();
            expected.sort_unstable();
            assert_eq!(tested, expected);
        }
    };
}

// ---- building the files ---------------------------------------------------------------------

/// A comment line that pads a file, so that the size check (which counts the shortest
/// possible lines) lets it through to the error the case is about.
pub const PAD: &str = "# padding so that the size check passes; the error is elsewhere\n";

/// A square (v0 v1 v2 v3) with a third face on its diagonal (v0, v2).
pub const FIN: &str =
    "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n3 0 1 2\n3 0 2 3\n3 0 2 4\n";

/// Two triangles touching only at v0.
pub const BOW_TIE: &str = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n";

/// Exact OFF text of a soup (shortest round-trip decimals).
#[must_use]
pub fn off_text(soup: &TriangleSoup) -> String {
    let mut s = format!("OFF\n{} {} 0\n", soup.positions.len(), soup.triangles.len());
    for [x, y, z] in &soup.positions {
        let _ = writeln!(s, "{x} {y} {z}");
    }
    for [a, b, c] in &soup.triangles {
        let _ = writeln!(s, "3 {a} {b} {c}");
    }
    s
}

/// A PLY header with the vertex element `float x y z` and a face element `list uchar int`.
#[must_use]
pub fn ply_header(format: &str, n_vertices: u64, n_faces: u64) -> String {
    format!(
        "ply\nformat {format} 1.0\nelement vertex {n_vertices}\nproperty float x\n\
         property float y\nproperty float z\nelement face {n_faces}\n\
         property list uchar int vertex_indices\nend_header\n"
    )
}

/// `soup` as little-endian binary PLY under [`ply_header`].
#[must_use]
pub fn binary_ply(soup: &TriangleSoup) -> Vec<u8> {
    let mut b = ply_header(
        "binary_little_endian",
        soup.positions.len() as u64,
        soup.triangles.len() as u64,
    )
    .into_bytes();
    for p in &soup.positions {
        for &c in p {
            b.extend_from_slice(&(c as f32).to_le_bytes());
        }
    }
    for t in &soup.triangles {
        b.push(3);
        for &i in t {
            b.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    b
}

/// A [`binary_ply`] with its last index replaced.
fn with_last_index(ply: &[u8], index: i32) -> Vec<u8> {
    let mut b = ply.to_vec();
    let n = b.len();
    b[n - 4..].copy_from_slice(&index.to_le_bytes());
    b
}

/// A [`binary_ply`] of the tetrahedron with coordinate `axis` of `vertex` replaced.
fn with_coordinate(ply: &[u8], vertex: usize, axis: usize, value: f32) -> Vec<u8> {
    let mut b = ply.to_vec();
    let at = ply_header("binary_little_endian", 4, 4).len() + 12 * vertex + 4 * axis;
    b[at..at + 4].copy_from_slice(&value.to_le_bytes());
    b
}

/// `data` gzip-compressed.
#[must_use]
pub fn gzip(data: &[u8]) -> Vec<u8> {
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(data).expect("compress in memory");
    gz.finish().expect("compress in memory")
}

/// The level-1 icosphere with face 7 flipped.
#[must_use]
pub fn flipped_icosphere() -> TriangleSoup {
    let mut soup = generators::icosphere(1);
    soup.triangles[7].swap(1, 2);
    soup
}

/// Three level-2 icospheres five units apart, as one soup.
#[must_use]
pub fn three_spheres() -> TriangleSoup {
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

/// A cone: one apex with `n` triangles to a circle of `n` rim vertices.
#[must_use]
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

/// `bytes` with the first occurrence of `from` replaced by `to`.
fn replace_first(mut bytes: Vec<u8>, from: &[u8], to: &[u8]) -> Vec<u8> {
    let at = bytes
        .windows(from.len())
        .position(|w| w == from)
        .expect("the pattern occurs");
    bytes.splice(at..at + from.len(), to.iter().copied());
    bytes
}

// ---- the file system of the reproducers ------------------------------------------------------

/// The names in `dir`, sorted.
///
/// # Panics
/// When `dir` cannot be listed.
#[must_use]
pub fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("list the folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Runs `program` (mkfifo, mknod, mount: what needs rights or a file system a test host may
/// lack); false, with a note on stderr that the case `why` skips, when it fails.
pub fn tool(program: &str, args: &[&dyn AsRef<OsStr>], why: &str) -> bool {
    let ok = Command::new(program)
        .args(args.iter().map(|a| a.as_ref()))
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        eprintln!("skipping {why}: `{program}` failed (needs root / a file system that allows it)");
    }
    ok
}

/// A FIFO at `path` (mkfifo(1)); false, with a note on stderr, where that fails.
#[must_use]
pub fn mkfifo(path: &Path) -> bool {
    tool("mkfifo", &[&path], "the FIFO case")
}

/// A character device node `major,minor` at `path` (mknod(1)), usable for writing; false, with
/// a note on stderr, where that is not possible (not root, or a file system without devices).
#[must_use]
pub fn mknod(path: &Path, major: u32, minor: u32) -> bool {
    let (ma, mi) = (major.to_string(), minor.to_string());
    let why = format!("the device case {}", path.display());
    tool("mknod", &[&"-m666", &path, &"c", &ma, &mi], &why)
        && std::fs::OpenOptions::new().write(true).open(path).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_are_unique_and_every_case_fails_or_is_repaired() {
        let all = cases();
        let mut names: Vec<&str> = all.iter().map(|c| c.file).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), all.len(), "a file name repeats");
        for c in &all {
            assert_eq!(
                c.exit == 0,
                matches!(c.library, Library::Repaired { .. }),
                "{}",
                c.file
            );
            assert!(
                c.exit == 0 || !c.message.is_empty(),
                "{}: no message",
                c.file
            );
            for (name, _) in match &c.library {
                Library::Repaired { counts, .. } => *counts,
                _ => &[],
            } {
                assert!(REPAIRS.contains(name), "{}: {name}", c.file);
            }
        }
    }
}
