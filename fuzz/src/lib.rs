//! Entry functions of the fuzz targets (issue 7: never panic, never lose data).
//!
//! Each function takes arbitrary bytes and panics only if the library breaks a promise:
//! a reader that panics, accepts a file and returns an index out of range or a non-finite
//! position, reads back something else than it wrote, or gives a different answer when it
//! knows the file size (`read_path`) than when it streams (`read`); a `clean()` that returns
//! a soup `HalfedgeMesh::from_triangles` rejects, loses track of a vertex or face in its index
//! maps, or answers differently twice. The libFuzzer binaries in `fuzz_targets/` call these
//! functions, and `tests/tests/fuzz_corpus.rs` includes this file to replay `fuzz/corpus/*` on
//! stable Rust in CI, so both check exactly the same things.
//!
//! This file must only use `imseg-halfedge` and `std` (it is compiled in both places).

use std::io::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use imseg_halfedge::io::{self, PlyOptions, ReadError};
use imseg_halfedge::{
    CleanConfig, HalfedgeMesh, MeshError, NonManifoldPolicy, TriangleSoup, clean,
};

/// Every index in range and every position finite: what every reader promises on success.
fn check_soup(soup: &TriangleSoup, what: &str) {
    let n = soup.positions.len();
    for (f, t) in soup.triangles.iter().enumerate() {
        assert!(
            t.iter().all(|&i| (i as usize) < n),
            "{what}: face {f} {t:?} indexes past {n} vertices"
        );
    }
    for (v, p) in soup.positions.iter().enumerate() {
        assert!(
            p.iter().all(|c| c.is_finite()),
            "{what}: vertex {v} {p:?} is not finite"
        );
    }
}

/// A fresh file name in the temporary folder (unique per process and call, so parallel test
/// threads do not collide).
fn temp_path(ext: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!("imseg-fuzz-{}-{n}.{ext}", std::process::id()))
}

/// Reads `data` from a real file through `read_path`, where the size is known and lying counts
/// are rejected before reading.
fn read_as_file(data: &[u8], ext: &str) -> Result<TriangleSoup, ReadError> {
    let path = temp_path(ext);
    let written = std::fs::File::create(&path).and_then(|mut f| f.write_all(data));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&path);
        panic!("cannot write the temporary file {}: {e}", path.display());
    }
    let result = io::read_path(&path);
    let _ = std::fs::remove_file(&path);
    result
}

/// The streamed and the sized read agree: a file that streams fine must not be refused by the
/// size check (that would lose data), and the error kinds may differ only when the size check
/// refuses a count that streaming would have found truncated.
fn check_sized_agrees(
    data: &[u8],
    ext: &str,
    streamed: &Result<TriangleSoup, ReadError>,
) -> Option<TriangleSoup> {
    let sized = read_as_file(data, ext);
    match (streamed, &sized) {
        (Ok(a), Ok(b)) => assert_eq!(a, b, "{ext}: read and read_path disagree"),
        (Ok(_), Err(e)) => panic!("{ext}: streams fine but read_path refuses it: {e}"),
        (Err(e), Ok(_)) => panic!("{ext}: read_path accepts what streaming refuses: {e}"),
        (Err(_), Err(e)) => assert!(
            e.path().is_some(),
            "{ext}: read_path error does not name the file: {e}"
        ),
    }
    sized.ok()
}

/// Fuzz entry: OBJ. Accepted soups are valid and survive `write_obj` → `read_obj` exactly.
///
/// (No `read_path` comparison: OBJ has no counts, so knowing the size changes nothing.)
pub fn read_obj(data: &[u8]) {
    let Ok(soup) = io::read_obj(data) else {
        return;
    };
    check_soup(&soup, "read_obj");
    let mut out = Vec::new();
    io::write_obj(&mut out, &soup).expect("writing to a Vec cannot fail");
    let back = io::read_obj(&out[..]).expect("read_obj reads what write_obj wrote");
    assert_eq!(back, soup, "OBJ round trip changed the mesh");
}

/// Fuzz entry: OFF. Accepted soups are valid and survive `write_off` → `read_off` exactly.
pub fn read_off(data: &[u8]) {
    let result = io::read_off(data);
    check_sized_agrees(data, "off", &result);
    let Ok(soup) = result else { return };
    check_soup(&soup, "read_off");
    let mut out = Vec::new();
    io::write_off(&mut out, &soup).expect("writing to a Vec cannot fail");
    let back = io::read_off(&out[..]).expect("read_off reads what write_off wrote");
    assert_eq!(back, soup, "OFF round trip changed the mesh");
}

/// Fuzz entry: PLY (ASCII and binary, both endiannesses, any element layout). Accepted soups
/// are valid, and `write_ply` (binary, `float` positions) → `read_ply` gives the same triangles
/// and the positions rounded to `f32` (when they fit in `f32`).
pub fn read_ply(data: &[u8]) {
    let result = io::read_ply(data);
    check_sized_agrees(data, "ply", &result);
    let Ok(soup) = result else { return };
    check_soup(&soup, "read_ply");
    let rounded: Vec<[f64; 3]> = soup
        .positions
        .iter()
        .map(|p| p.map(|c| f64::from(c as f32)))
        .collect();
    if rounded.iter().flatten().any(|c| !c.is_finite()) {
        // Beyond f32: the binary writer documents float positions; OFF/OBJ keep these exactly.
        return;
    }
    let mut out = Vec::new();
    io::write_ply(&mut out, &soup, &PlyOptions::default()).expect("writing to a Vec cannot fail");
    let back = io::read_ply(&out[..]).expect("read_ply reads what write_ply wrote");
    assert_eq!(
        back.triangles, soup.triangles,
        "PLY round trip changed faces"
    );
    assert_eq!(back.positions, rounded, "PLY round trip changed positions");
}

/// Fuzz entry: PSB `.seg`. Accepted label lists survive `write_seg` → `read_seg`.
pub fn read_seg(data: &[u8]) {
    let Ok(labels) = io::read_seg(data) else {
        return;
    };
    let mut out = Vec::new();
    io::write_seg(&mut out, &labels).expect("writing to a Vec cannot fail");
    let back = io::read_seg(&out[..]).expect("read_seg reads what write_seg wrote");
    assert_eq!(back, labels, "SEG round trip changed the labels");
}

/// Coordinates drawn from a small table so that coincident vertices, collinear corners and zero
/// areas are common; a few codes give the hostile values.
fn coordinate(b: u8) -> f64 {
    match b {
        255 => f64::NAN,
        254 => f64::INFINITY,
        253 => 1e300,
        252 => 1e-300,
        251 => -0.0,
        250 => 1.0 + f64::EPSILON,
        _ => f64::from(b % 8) * 0.5 - 1.0,
    }
}

/// A triangle soup and a cleaning configuration decoded from bytes: byte 0 the options, byte 1
/// the vertex count (0..=23), three bytes per vertex, then three bytes per triangle (indices
/// modulo the vertex count; bytes from 250 up point past the last vertex).
pub fn decode_soup(data: &[u8]) -> (TriangleSoup, CleanConfig) {
    let mut config = CleanConfig::default();
    let flags = data.first().copied().unwrap_or(0);
    config.weld_exact = flags & 1 != 0;
    config.drop_degenerate = flags & 2 == 0;
    config.drop_duplicates = flags & 4 == 0;
    config.non_manifold = if flags & 8 != 0 {
        NonManifoldPolicy::Reject
    } else {
        NonManifoldPolicy::Split
    };
    config.orient = flags & 16 == 0;
    config.outward = flags & 32 == 0;
    let n = usize::from(data.get(1).copied().unwrap_or(0) % 24);
    let rest = data.get(2..).unwrap_or_default();
    let positions: Vec<[f64; 3]> = (0..n)
        .map(|v| {
            let c = |k: usize| coordinate(rest.get(3 * v + k).copied().unwrap_or(0));
            [c(0), c(1), c(2)]
        })
        .collect();
    let rest = rest.get(3 * n..).unwrap_or_default();
    let index = |b: u8| -> u32 {
        if b >= 250 || n == 0 {
            (n + usize::from(b)) as u32
        } else {
            u32::from(b) % n as u32
        }
    };
    let triangles = rest
        .chunks_exact(3)
        .map(|t| [index(t[0]), index(t[1]), index(t[2])])
        .collect();
    (TriangleSoup::new(positions, triangles), config)
}

/// Fuzz entry: clean an arbitrary soup and build it. Checks the promises of `clean()`: its
/// output builds (when orienting) and validates, its index maps account for every input vertex
/// and face and carry positions exactly, each clean face is its input face (as a vertex set,
/// welding aside), and a second run gives the same answer.
pub fn clean_and_build(data: &[u8]) {
    let (soup, config) = decode_soup(data);
    let result = clean(&soup, &config);
    assert_eq!(
        result,
        clean(&soup, &config),
        "clean() is not deterministic"
    );
    let cleaned = match result {
        Ok(c) => c,
        Err(e) => {
            let allowed = match &e {
                MeshError::IndexOutOfRange { .. }
                | MeshError::NonFiniteCoordinate { .. }
                | MeshError::Empty => true,
                MeshError::NonManifoldEdge { .. } | MeshError::NonManifoldVertex { .. } => {
                    config.non_manifold == NonManifoldPolicy::Reject
                }
                MeshError::NonOrientable { .. } => config.orient,
                _ => false,
            };
            assert!(
                allowed,
                "clean() gave an unexpected error: {e:?} ({config:?})"
            );
            return;
        }
    };
    let out = &cleaned.mesh.to_soup();
    let r = &cleaned.report;
    check_soup(out, "clean");
    let (nv, nf) = (out.positions.len(), out.triangles.len());
    assert!(nf > 0, "clean() returned no faces without MeshError::Empty");

    // Face accounting and maps.
    assert_eq!(r.n_input_faces, soup.triangles.len());
    assert_eq!(r.face_origin.len(), nf);
    assert!(
        r.face_origin.windows(2).all(|w| w[0] < w[1]),
        "face_origin is not increasing: {:?}",
        r.face_origin
    );
    assert_eq!(
        r.degenerate_faces,
        r.repeated_index_faces + r.zero_area_faces
    );
    assert_eq!(
        r.n_input_faces,
        nf + r.degenerate_faces + r.duplicate_faces,
        "faces lost without being counted: {r:?}"
    );
    // Vertex accounting and maps.
    assert_eq!(r.n_input_vertices, soup.positions.len());
    assert_eq!(r.vertex_origin.len(), nv);
    assert_eq!(r.input_vertex.len(), soup.positions.len());
    let kept = nv - r.vertices_added;
    assert_eq!(
        r.n_input_vertices,
        kept + r.welded_vertices + r.unreferenced_vertices,
        "vertex accounting: {r:?}"
    );
    for (v, &o) in r.vertex_origin.iter().enumerate() {
        assert_eq!(
            out.positions[v].map(f64::to_bits),
            soup.positions[o as usize].map(f64::to_bits),
            "clean vertex {v} does not carry the position of input vertex {o}"
        );
    }
    for (i, c) in r.input_vertex.iter().enumerate() {
        if let Some(c) = *c {
            assert_eq!(
                out.positions[c as usize], soup.positions[i],
                "input vertex {i} maps to clean vertex {c} elsewhere"
            );
        }
    }
    // Each clean face has the corners of its input face (positions compared with ==, which is
    // what welding merges; orientation may be flipped).
    for (f, t) in out.triangles.iter().enumerate() {
        let input = soup.triangles[r.face_origin[f] as usize];
        for &c in t {
            let p = out.positions[c as usize];
            assert!(
                input.iter().any(|&i| soup.positions[i as usize] == p),
                "clean face {f} {t:?} is not input face {} {input:?}",
                r.face_origin[f]
            );
        }
    }
    if config.non_manifold == NonManifoldPolicy::Reject {
        assert_eq!(
            r.non_manifold_edges_split + r.non_manifold_vertices_split,
            0
        );
        assert_eq!(r.vertices_added, 0);
    }

    match HalfedgeMesh::from_triangles(nv, &out.triangles) {
        Ok(mesh) => {
            mesh.validate()
                .unwrap_or_else(|e| panic!("built mesh does not validate: {e}"));
            assert_eq!(mesh.n_faces(), nf);
            // Queries must not panic on any valid mesh.
            let comps = mesh.components();
            assert_eq!(mesh.euler_characteristic().len(), comps.n);
            assert_eq!(mesh.genus().len(), comps.n);
            let _ = mesh.boundary_loops();
        }
        Err(e) => {
            assert!(
                !config.orient && matches!(e, MeshError::InconsistentOrientation { .. }),
                "clean() output is refused by from_triangles: {e} ({config:?}, {r:?})"
            );
        }
    }
}

/// The entry function of a target by its name (the folder name under `fuzz/corpus/`).
#[must_use]
pub fn entry(target: &str) -> Option<fn(&[u8])> {
    Some(match target {
        "read_obj" => read_obj,
        "read_off" => read_off,
        "read_ply" => read_ply,
        "read_seg" => read_seg,
        "clean_and_build" => clean_and_build,
        _ => return None,
    })
}
