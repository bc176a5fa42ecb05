//! Readers and writers on small hand-written files, round trips, `.gz`, and the real meshes
//! under `../shared/data` (counts from its SOURCES.md).

use std::path::{Path, PathBuf};

use imseg_halfedge::TriangleSoup;
use imseg_halfedge::io::{
    Format, PlyOptions, WriteError, read, read_obj, read_off, read_path, read_ply, read_seg,
    read_seg_path, write_atomically, write_obj, write_off, write_path, write_ply, write_seg,
    write_seg_path,
};

/// Unit square (4 vertices) plus one apex: positions shared by most small tests.
fn five_points() -> Vec<[f64; 3]> {
    vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, 0.5, 1.0],
    ]
}

const OBJ_VERTICES: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n";

#[test]
fn obj_every_face_form() {
    let text = format!(
        "# header\n{OBJ_VERTICES}vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n\
         f 1 2 5\nf 2/1 3/2 5/3\nf 3//1 4//1 5//1\nf 4/1/1 1/2/1 5/3/1\n"
    );
    let soup = read_obj(text.as_bytes()).unwrap();
    assert_eq!(soup.positions, five_points());
    assert_eq!(
        soup.triangles,
        vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
    );
}

#[test]
fn obj_negative_indices_are_relative_to_the_vertices_so_far() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\nv 0 1 0\nf -4/1 -2/2 -1/3\n";
    let soup = read_obj(text.as_bytes()).unwrap();
    assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3]]);
}

#[test]
fn obj_quads_and_polygons_are_fans() {
    let text = format!("{OBJ_VERTICES}f 1 2 3 4\nf 1 2 3 4 5\n");
    let soup = read_obj(text.as_bytes()).unwrap();
    assert_eq!(
        soup.triangles,
        vec![[0, 1, 2], [0, 2, 3], [0, 1, 2], [0, 2, 3], [0, 3, 4]]
    );
}

#[test]
fn obj_groups_share_one_vertex_pool_and_keep_unused_vertices() {
    // Groups interleave with vertices; vertex 6 ("v 9 9 9") is used by no face.
    let text = "mtllib x.mtl\no first\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl red\nf 1 2 3\n\
                g second\nv 0 1 0\ns 1\nf 1 3 4\no third\nv 0.5 0.5 1\nv 9 9 9\nf 4 5 1\nl 1 2\n";
    let soup = read_obj(text.as_bytes()).unwrap();
    let mut expected = five_points();
    expected.push([9.0, 9.0, 9.0]);
    assert_eq!(soup.positions, expected);
    assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3], [3, 4, 0]]);

    // The same geometry as tobj sees it: per-model re-indexed pools whose union, compared by
    // position, is exactly our triangle list (tobj only loses the unused vertex).
    let (models, _) = tobj::load_obj_buf(
        &mut text.as_bytes(),
        &tobj::LoadOptions {
            triangulate: true,
            single_index: false,
            ignore_points: true,
            ignore_lines: true,
        },
        |_| Ok(Default::default()),
    )
    .unwrap();
    assert_eq!(models.len(), 3);
    assert_eq!(as_position_triples(&soup), tobj_position_triples(&models));
    let tobj_vertices: usize = models.iter().map(|m| m.mesh.positions.len() / 3).sum();
    assert_eq!(
        tobj_vertices,
        3 + 3 + 3,
        "tobj duplicates shared vertices per model"
    );
}

/// Every triangle as its three corner positions, rounded to f32 (what tobj stores).
fn as_position_triples(soup: &TriangleSoup) -> Vec<[[f32; 3]; 3]> {
    soup.triangles
        .iter()
        .map(|t| t.map(|v| soup.positions[v as usize].map(|c| c as f32)))
        .collect()
}

fn tobj_position_triples(models: &[tobj::Model]) -> Vec<[[f32; 3]; 3]> {
    let mut out = Vec::new();
    for m in models {
        let p = &m.mesh.positions;
        for t in m.mesh.indices.chunks_exact(3) {
            out.push([0, 1, 2].map(|k| {
                let v = t[k] as usize;
                [p[3 * v], p[3 * v + 1], p[3 * v + 2]]
            }));
        }
    }
    out
}

#[test]
fn off_comments_blank_lines_edge_counts_and_polygons() {
    let text = "# leading comment\n\nOFF\n# counts next\n5 2 8 # the edge count is nonzero\n\
                0 0 0\n1 0 0 # trailing comment\n\n1 1 0\n0 1 0\n0.5 0.5 1\n\
                4 0 1 2 3\n# between faces\n3 3 2 4\n";
    let soup = read_off(text.as_bytes()).unwrap();
    assert_eq!(soup.positions, five_points());
    assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3], [3, 2, 4]]);
}

#[test]
fn off_variants_with_extra_columns() {
    // NOFF carries normals; COFF colours per vertex; faces may carry colours after indices.
    let noff = "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2 0.5 0.5 0.5\n";
    let soup = read_off(noff.as_bytes()).unwrap();
    assert_eq!(soup.triangles, vec![[0, 1, 2]]);
    assert_eq!(soup.positions[1], [1.0, 0.0, 0.0]);
    let headerless = "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    assert_eq!(read_off(headerless.as_bytes()).unwrap(), soup);
    let same_line = "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2";
    assert_eq!(read_off(same_line.as_bytes()).unwrap(), soup);
}

#[test]
fn ply_ascii_with_unknown_properties_and_elements() {
    let text = "ply\nformat ascii 1.0\ncomment made by hand\nobj_info nothing\n\
        element vertex 5\nproperty uchar flags\nproperty float z\nproperty list uchar float extra\n\
        property double x\nproperty float y\nproperty float confidence\n\
        element edge 1\nproperty int vertex1\nproperty int vertex2\n\
        element face 2\nproperty list uchar float texcoord\nproperty list ushort uint vertex_index\n\
        property uchar red\nelement material 1\nproperty list int char name\nend_header\n\
        7 0 2 0.1 0.2 0 0 1\n7 0 0 1 0 1\n7 0 1 9 1 1 1\n7 0 0 0 1 1\n7 1 3 1 2 3 0.5 0.5 1\n\
        0 1\n\
        0 4 0 1 2 3 255\n2 0.5 0.5 3 3 2 4 0\n\
        3 65 66 67\n";
    let soup = read_ply(text.as_bytes()).unwrap();
    assert_eq!(soup.positions, five_points());
    assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3], [3, 2, 4]]);
}

/// PLY scalar types for building binary test files.
#[derive(Clone, Copy, Debug)]
enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    fn name(self) -> &'static str {
        match self {
            Ty::I8 => "char",
            Ty::U8 => "uchar",
            Ty::I16 => "short",
            Ty::U16 => "ushort",
            Ty::I32 => "int",
            Ty::U32 => "uint",
            Ty::F32 => "float",
            Ty::F64 => "double",
        }
    }

    fn put(self, out: &mut Vec<u8>, value: f64, big: bool) {
        macro_rules! put {
            ($t:ty) => {{
                let v = value as $t;
                out.extend_from_slice(&if big {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                });
            }};
        }
        match self {
            Ty::I8 => put!(i8),
            Ty::U8 => put!(u8),
            Ty::I16 => put!(i16),
            Ty::U16 => put!(u16),
            Ty::I32 => put!(i32),
            Ty::U32 => put!(u32),
            Ty::F32 => put!(f32),
            Ty::F64 => put!(f64),
        }
    }
}

/// A binary PLY of `five_points()` with a quad and a triangle, surrounded by properties and
/// elements the reader must skip: a uchar before x, a list in the vertex, an edge element, a
/// float list and a colour in the face.
fn binary_ply(big: bool, position: Ty, count: Ty, index: Ty) -> Vec<u8> {
    let format = if big {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let p = position.name();
    let header = format!(
        "ply\nformat {format} 1.0\nelement vertex 5\nproperty uchar flags\nproperty {p} y\n\
         property {p} x\nproperty list uchar short junk\nproperty {p} z\n\
         element edge 2\nproperty int a\nproperty int b\n\
         element face 2\nproperty list uchar float uv\nproperty list {} {} vertex_indices\n\
         property uchar red\nend_header\n",
        count.name(),
        index.name()
    );
    let mut out = header.into_bytes();
    for (i, [x, y, z]) in five_points().into_iter().enumerate() {
        Ty::U8.put(&mut out, 200.0, big);
        position.put(&mut out, y, big);
        position.put(&mut out, x, big);
        Ty::U8.put(&mut out, i as f64, big);
        for _ in 0..i {
            Ty::I16.put(&mut out, -7.0, big);
        }
        position.put(&mut out, z, big);
    }
    for v in [0.0, 1.0, 1.0, 2.0] {
        Ty::I32.put(&mut out, v, big);
    }
    for face in [&[0.0, 1.0, 2.0, 3.0][..], &[3.0, 2.0, 4.0]] {
        Ty::U8.put(&mut out, 2.0, big);
        Ty::F32.put(&mut out, 0.25, big);
        Ty::F32.put(&mut out, 0.75, big);
        count.put(&mut out, face.len() as f64, big);
        for &v in face {
            index.put(&mut out, v, big);
        }
        Ty::U8.put(&mut out, 255.0, big);
    }
    out
}

#[test]
fn ply_binary_both_endiannesses_all_position_count_and_index_types() {
    let mut cases = 0;
    for big in [false, true] {
        for position in [Ty::F32, Ty::F64] {
            for count in [Ty::U8, Ty::I8, Ty::U16, Ty::I32, Ty::U32] {
                for index in [Ty::I32, Ty::U32, Ty::I16, Ty::U16] {
                    let bytes = binary_ply(big, position, count, index);
                    let soup = read_ply(&bytes[..]).unwrap_or_else(|e| {
                        panic!("big={big} {position:?} {count:?} {index:?}: {e}")
                    });
                    assert_eq!(soup.positions, five_points());
                    assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3], [3, 2, 4]]);
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 80);
}

#[test]
fn ply_tristrips_ascii_and_binary() {
    // Strip 0 1 2 3 gives (0,1,2) and the re-wound (2,1,3); the repeated 3 is a parity
    // degenerate; after -1 a new strip 3 2 4.
    let ascii = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n\
                 property float z\nelement tristrips 1\nproperty list int int vertex_indices\n\
                 end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n\
                 9 0 1 2 3 -1 3 2 4 4\n";
    let soup = read_ply(ascii.as_bytes()).unwrap();
    assert_eq!(soup.positions, five_points());
    assert_eq!(soup.triangles, vec![[0, 1, 2], [2, 1, 3], [3, 2, 4]]);

    let mut bin = b"ply\nformat binary_big_endian 1.0\nelement vertex 5\nproperty float x\n\
                    property float y\nproperty float z\nelement tristrips 1\n\
                    property list int int vertex_indices\nend_header\n"
        .to_vec();
    for p in five_points() {
        for c in p {
            Ty::F32.put(&mut bin, c, true);
        }
    }
    for v in [9.0, 0.0, 1.0, 2.0, 3.0, -1.0, 3.0, 2.0, 4.0, 4.0] {
        Ty::I32.put(&mut bin, v, true);
    }
    assert_eq!(read_ply(&bin[..]).unwrap(), soup);
}

/// Positions that need every digit of an f64 to survive a text round trip.
fn awkward_soup() -> TriangleSoup {
    TriangleSoup::new(
        vec![
            [0.1, -0.2, 1.0 / 3.0],
            [1e-300, -123_456.789_012_345_6, 2.0f64.sqrt()],
            [f64::MAX / 3.0, f64::MIN_POSITIVE, -0.0],
            [std::f64::consts::PI, 7.0, 1e22],
        ],
        vec![[0, 1, 2], [0, 2, 3], [3, 2, 1]],
    )
}

#[test]
fn off_and_obj_round_trips_are_exact() {
    let soup = awkward_soup();
    let mut off = Vec::new();
    write_off(&mut off, &soup).unwrap();
    assert_eq!(read_off(&off[..]).unwrap(), soup);
    let mut obj = Vec::new();
    write_obj(&mut obj, &soup).unwrap();
    assert_eq!(read_obj(&obj[..]).unwrap(), soup);
}

#[test]
fn ply_round_trip_rounds_positions_to_f32() {
    let soup = awkward_soup();
    let finite_f32 = TriangleSoup::new(
        soup.positions
            .iter()
            .map(|p| p.map(|c| if c.abs() > 1e30 { 5.0 } else { c }))
            .collect(),
        soup.triangles.clone(),
    );
    let mut ply = Vec::new();
    write_ply(&mut ply, &finite_f32, &PlyOptions::default()).unwrap();
    let back = read_ply(&ply[..]).unwrap();
    assert_eq!(back.triangles, finite_f32.triangles);
    for (a, b) in back.positions.iter().zip(&finite_f32.positions) {
        assert_eq!(*a, b.map(|c| f64::from(c as f32)));
    }
}

#[test]
fn ply_colours_and_labels_are_laid_out_as_declared() {
    let soup = TriangleSoup::new(five_points(), vec![[0, 1, 4], [1, 2, 4]]);
    let vc = [[1, 2, 3], [4, 5, 6], [7, 8, 9], [10, 11, 12], [13, 14, 15]];
    let fc = [[200, 100, 50], [0, 0, 255]];
    let labels = [7u32, 2_000_000_000];
    let options = PlyOptions::default()
        .with_vertex_colors(&vc)
        .with_face_colors(&fc)
        .with_face_labels(&labels);
    let mut ply = Vec::new();
    write_ply(&mut ply, &soup, &options).unwrap();
    // Our reader skips the extra properties and gets the geometry back.
    let back = read_ply(&ply[..]).unwrap();
    assert_eq!(back, soup);
    let end = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header = std::str::from_utf8(&ply[..end]).unwrap();
    assert!(header.contains(
        "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\n\
         element face 2\nproperty list uchar int vertex_indices\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int label\n"
    ));
    let body = &ply[end..];
    assert_eq!(body.len(), 5 * 15 + 2 * (1 + 12 + 3 + 4));
    assert_eq!(&body[12..15], &[1, 2, 3]);
    let face1 = &body[5 * 15 + 20..];
    assert_eq!(face1[0], 3);
    assert_eq!(&face1[1..13], &[1, 0, 0, 0, 2, 0, 0, 0, 4, 0, 0, 0]);
    assert_eq!(&face1[13..16], &[0, 0, 255]);
    assert_eq!(
        i32::from_le_bytes(face1[16..20].try_into().unwrap()),
        2_000_000_000
    );

    let short = [0u32];
    let err = write_ply(
        Vec::new(),
        &soup,
        &PlyOptions::default().with_face_labels(&short),
    )
    .unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);
    assert!(
        err.to_string()
            .contains("face_labels has 1 entries but the mesh has 2")
    );
}

#[test]
fn seg_round_trip() {
    let labels = vec![0, 3, 3, 1, 4_000_000_000];
    let mut out = Vec::new();
    write_seg(&mut out, &labels).unwrap();
    assert_eq!(read_seg(&out[..]).unwrap(), labels);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.seg");
    write_seg_path(&path, &labels).unwrap();
    assert_eq!(read_seg_path(&path).unwrap(), labels);
}

#[test]
fn path_round_trips_in_every_format_plain_and_gzipped() {
    let soup = awkward_soup();
    let dir = tempfile::tempdir().unwrap();
    for name in ["m.off", "m.obj", "m.OFF.gz", "m.obj.gz"] {
        let path = dir.path().join(name);
        write_path(&path, &soup).unwrap();
        assert_eq!(read_path(&path).unwrap(), soup, "{name}");
    }
    let small = TriangleSoup::new(five_points(), vec![[0, 1, 4], [3, 2, 4]]);
    for name in ["m.ply", "m.ply.gz"] {
        let path = dir.path().join(name);
        write_path(&path, &small).unwrap();
        assert_eq!(read_path(&path).unwrap(), small, "{name}");
    }
    // STL keeps the corners, each triangle on vertices of its own, as f32.
    let stl = dir.path().join("m.stl");
    write_path(&stl, &small).unwrap();
    let back = read_path(&stl).unwrap();
    assert_eq!(back.triangles.len(), small.triangles.len());
    for (t, u) in back.triangles.iter().zip(&small.triangles) {
        for c in 0..3 {
            let want = small.positions[u[c] as usize].map(|x| f64::from(x as f32));
            assert_eq!(back.positions[t[c] as usize], want);
        }
    }
    let gz = std::fs::read(dir.path().join("m.obj.gz")).unwrap();
    assert_eq!(&gz[..2], &[0x1f, 0x8b]);
    // Nothing but the outputs is left in the folder (no temporary files).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 7);
    assert!(matches!(
        write_path(&dir.path().join("m.3ds"), &soup),
        Err(WriteError::UnsupportedFormat { .. })
    ));
}

#[test]
fn read_dispatches_on_format() {
    let off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    assert_eq!(
        read(off.as_bytes(), Format::Off).unwrap(),
        read(obj.as_bytes(), Format::Obj).unwrap()
    );
}

#[test]
fn atomic_writes_leave_nothing_on_failure_and_replace_on_success() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.txt");
    write_atomically(&path, |w| w.write_all(b"first")).unwrap();
    let err = write_atomically(&path, |w| {
        w.write_all(b"partial")?;
        Err(std::io::Error::other("disk on fire"))
    })
    .unwrap_err();
    assert!(err.to_string().contains("out.txt") && err.to_string().contains("disk on fire"));
    assert_eq!(std::fs::read(&path).unwrap(), b"first");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    write_atomically(&path, |w| w.write_all(b"second")).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"second");

    let missing = dir.path().join("no/such/folder/out.off");
    let err = write_atomically(&missing, |w| w.write_all(b"x")).unwrap_err();
    assert!(matches!(&err, WriteError::Io { path, .. } if *path == missing));
    assert!(!missing.exists());
}

/// `../shared/data` relative to the workspace root, if present.
fn shared_data() -> Option<PathBuf> {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"));
    if dir.is_dir() {
        Some(dir.to_path_buf())
    } else {
        eprintln!("skipping: {} is absent", dir.display());
        None
    }
}

/// Every `| file | vertices | faces |` row of the tables in SOURCES.md.
fn listed_counts(data: &Path) -> Vec<(PathBuf, usize, usize)> {
    let sources = std::fs::read_to_string(data.join("SOURCES.md")).unwrap();
    let mut rows = Vec::new();
    for line in sources.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 5 || !cells[1].contains('/') || cells[1].starts_with("---") {
            continue;
        }
        let file = cells[1].trim_start_matches("./");
        if Format::from_path(Path::new(file)).is_none() {
            continue;
        }
        // psb rows have a category column before the counts.
        let (v, f) = if file.starts_with("psb_dev") {
            (cells[3], cells[4])
        } else {
            (cells[2], cells[3])
        };
        let f = f.split_whitespace().next().unwrap();
        rows.push((
            data.join(file),
            v.replace(',', "").parse().unwrap(),
            f.replace(',', "").parse().unwrap(),
        ));
    }
    rows
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn every_shared_mesh_reads_with_the_listed_counts() {
    let Some(data) = shared_data() else { return };
    let rows = listed_counts(&data);
    // 38 PSB + 42 Sumner + 2 Crane + 4 common + 9 odedstein meshes.
    assert_eq!(rows.len(), 95, "rows parsed from SOURCES.md");
    for (path, v, f) in rows {
        let soup = read_path(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (soup.n_vertices(), soup.n_faces()),
            (v, f),
            "{}",
            path.display()
        );
        // Every index is in range (the readers check it; this guards the check).
        assert!(soup.triangles.iter().flatten().all(|&i| (i as usize) < v));
    }
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn igea_strips_decode_to_the_derived_triangle_file() {
    let Some(data) = shared_data() else { return };
    let dir = data.join("common_3d_test_models");
    let strips = read_path(&dir.join("igea.ply")).unwrap();
    let triangles = read_path(&dir.join("igea_triangles.off.gz")).unwrap();
    assert_eq!(strips.n_faces(), 268_686);
    // Same winding, same order: the derived file was made by the same decoding rule.
    assert_eq!(strips.triangles, triangles.triangles);
    for (a, b) in strips.positions.iter().zip(&triangles.positions) {
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() <= 1e-7 * a[k].abs().max(1e-3));
        }
    }
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn psb_labels_have_one_line_per_face() {
    let Some(data) = shared_data() else { return };
    let soup = read_path(&data.join("psb_dev/off/1.off")).unwrap();
    let seg_dir = data.join("psb_dev/seg/1");
    let mut n = 0;
    for entry in std::fs::read_dir(&seg_dir).unwrap() {
        let labels = read_seg_path(&entry.unwrap().path()).unwrap();
        assert_eq!(labels.len(), soup.n_faces());
        assert_eq!(labels.iter().min(), Some(&0));
        n += 1;
    }
    assert_eq!(n, 16);
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn obj_readers_agree_with_tobj_on_real_files() {
    let Some(data) = shared_data() else { return };
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    // Bob has two groups and v/vt/vn corners; the bunny has 1,113 unreferenced vertices.
    for (file, tobj_vertices) in [
        ("keenan_crane/bob/bob_tri.obj", None),
        (
            "common_3d_test_models/stanford-bunny.obj.gz",
            Some(35_947 - 1_113),
        ),
    ] {
        let path = data.join(file);
        let soup = read_path(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let text = if file.ends_with(".gz") {
            let mut s = Vec::new();
            std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(&bytes[..]), &mut s)
                .unwrap();
            s
        } else {
            bytes
        };
        let (models, _) =
            tobj::load_obj_buf(&mut &text[..], &options, |_| Ok(Default::default())).unwrap();
        assert_eq!(
            as_position_triples(&soup),
            tobj_position_triples(&models),
            "{file}"
        );
        if let Some(n) = tobj_vertices {
            let got: usize = models.iter().map(|m| m.mesh.positions.len() / 3).sum();
            assert_eq!(got, n, "tobj drops unreferenced vertices");
        }
    }
}
