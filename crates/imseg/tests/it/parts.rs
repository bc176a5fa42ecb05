//! The segmentation as files (`--parts`, `--obj-groups`, `--glb`, `--vertex-labels`,
//! `--index-map`): each read back, by the project's readers and by an independent one, and the
//! way back to the input checked face for face. Blender and MeshLab are not available here;
//! the conventions they rely on (`g` group names, PLY property names) are what is tested.

use crate::common;

use common::{cat, imseg, run};
use imseg_halfedge::io::{read_path, read_seg};

/// A JSON array of indices (`face_origin`, `vertex_origin`).
fn indices(v: &serde_json::Value) -> Vec<usize> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_u64().expect("an index") as usize)
        .collect()
}

/// Segments the cat with `-k 6` and the given extra arguments; returns the `.seg` labels.
fn segment_cat(dir: &std::path::Path, extra: &[&std::ffi::OsStr]) -> Vec<u32> {
    let seg = dir.join("cat.seg");
    let (code, _, err) = run(imseg()
        .arg("segment")
        .arg(cat())
        .args(["-k", "6", "--seg"])
        .arg(&seg)
        .args(extra));
    assert_eq!(code, 0, "{err}");
    read_seg(std::io::BufReader::new(std::fs::File::open(&seg).unwrap())).unwrap()
}

#[test]
fn parts_index_maps_and_groups_give_the_input_back() {
    let dir = tempfile::tempdir().unwrap();
    let parts = dir.path().join("parts");
    std::fs::create_dir(&parts).unwrap();
    let (groups, glb, map, vl) = (
        dir.path().join("g.obj"),
        dir.path().join("c.glb"),
        dir.path().join("map.json"),
        dir.path().join("v.txt"),
    );
    let labels = segment_cat(
        dir.path(),
        &[
            "--parts".as_ref(),
            parts.as_os_str(),
            "--obj-groups".as_ref(),
            groups.as_os_str(),
            "--glb".as_ref(),
            glb.as_os_str(),
            "--index-map".as_ref(),
            map.as_os_str(),
            "--vertex-labels".as_ref(),
            vl.as_os_str(),
        ],
    );
    let input = read_path(&cat()).unwrap();
    let mut distinct = labels.clone();
    distinct.sort_unstable();
    distinct.dedup();
    // The index map: every input face exactly once, each part face the input face's corners.
    let map: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
    let entries = map["parts"].as_array().unwrap();
    assert_eq!(entries.len(), distinct.len());
    let mut seen = vec![0u32; input.triangles.len()];
    for e in entries {
        let label = e["label"].as_u64().unwrap() as u32;
        let file = std::path::PathBuf::from(e["file"].as_str().unwrap());
        let part = read_path(&file).unwrap();
        let faces: Vec<usize> = indices(&e["face_origin"]);
        let verts: Vec<usize> = indices(&e["vertex_origin"]);
        assert_eq!(part.triangles.len(), faces.len());
        assert_eq!(part.positions.len(), verts.len());
        for (t, &f) in part.triangles.iter().zip(&faces) {
            seen[f] += 1;
            assert_eq!(labels[f], label);
            let back = t.map(|v| verts[v as usize] as u32);
            assert_eq!(back, input.triangles[f], "face {f}");
            for (&v, &o) in t.iter().zip(&back) {
                assert_eq!(part.positions[v as usize], input.positions[o as usize]);
            }
        }
    }
    assert!(
        seen.iter().all(|&n| n == 1),
        "every input face in exactly one part"
    );
    // The summary names every file with its counts.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(parts.join("cat.parts.json")).unwrap())
            .unwrap();
    assert_eq!(summary["parts"].as_array().unwrap().len(), distinct.len());
    // OBJ groups: one `g segment_<label>` per segment, all faces.
    let text = std::fs::read_to_string(&groups).unwrap();
    let names: Vec<String> = text
        .lines()
        .filter(|l| l.starts_with("g "))
        .map(str::to_string)
        .collect();
    let want: Vec<String> = distinct.iter().map(|l| format!("g segment_{l}")).collect();
    assert_eq!(names, want);
    assert_eq!(
        read_path(&groups).unwrap().triangles.len(),
        input.triangles.len()
    );
    // GLB, read by the independent `gltf` crate: a node per segment.
    let bytes = std::fs::read(&glb).unwrap();
    let gltf = gltf::Gltf::from_slice(&bytes).unwrap();
    assert_eq!(gltf.nodes().count(), distinct.len());
    for node in gltf.nodes() {
        assert!(node.name().unwrap().starts_with("segment_"));
    }
    // Vertex labels: one per input vertex, each the label of one of its faces.
    let per_vertex: Vec<i64> = std::fs::read_to_string(&vl)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(per_vertex.len(), input.positions.len());
    let mut around: Vec<Vec<i64>> = vec![Vec::new(); input.positions.len()];
    for (t, &l) in input.triangles.iter().zip(&labels) {
        for &v in t {
            around[v as usize].push(i64::from(l));
        }
    }
    for (v, (&l, ls)) in per_vertex.iter().zip(&around).enumerate() {
        // The most common label of the vertex's faces, ties to the smallest.
        let best = ls
            .iter()
            .map(|&x| (ls.iter().filter(|&&y| y == x).count(), -x))
            .max()
            .map_or(-1, |(_, x)| -x);
        assert_eq!(l, best, "vertex {v}");
    }
}

#[test]
fn stl_and_ply_parts_hold_each_segment() {
    let dir = tempfile::tempdir().unwrap();
    for format in ["stl", "ply"] {
        let parts = dir.path().join(format);
        std::fs::create_dir(&parts).unwrap();
        let labels = segment_cat(
            dir.path(),
            &[
                "--parts".as_ref(),
                parts.as_os_str(),
                "--parts-format".as_ref(),
                format.as_ref(),
            ],
        );
        let mut distinct = labels.clone();
        distinct.sort_unstable();
        distinct.dedup();
        for l in distinct {
            let path = parts.join(format!("cat.part-{l}.{format}"));
            let want = labels.iter().filter(|&&x| x == l).count();
            let bytes = std::fs::read(&path).unwrap();
            if format == "stl" {
                let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
                assert_eq!(n, want, "{}", path.display());
                assert_eq!(read_path(&path).unwrap().triangles.len(), want);
                // stl_io, independent.
                let mesh = stl_io::read_stl(&mut std::io::Cursor::new(&bytes)).unwrap();
                assert_eq!(mesh.faces.len(), want);
            } else {
                // ply-rs-bw, independent: the faces and their face_id property.
                let parser = ply_rs_bw::parser::Parser::<ply_rs_bw::ply::DefaultElement>::new();
                let ply = parser.read_ply(&mut std::io::Cursor::new(&bytes)).unwrap();
                let faces = &ply.payload["face"];
                assert_eq!(faces.len(), want);
                assert!(faces[0].contains_key("face_id"));
                let head = String::from_utf8_lossy(&bytes[..400.min(bytes.len())]).into_owned();
                assert!(head.contains("property int face_id"), "{head}");
                assert_eq!(read_path(&path).unwrap().triangles.len(), want);
            }
        }
    }
}

#[test]
fn a_missing_parts_folder_is_refused_before_the_solve() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = run(imseg()
        .arg("segment")
        .arg(cat())
        .arg("--parts")
        .arg(dir.path().join("nope")));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("nope") && err.contains("not an existing folder"),
        "{err}"
    );
    assert!(out.is_empty(), "nothing solved: {out}");
}

#[test]
fn a_part_file_that_is_the_input_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("m.obj");
    std::fs::copy(cat(), &mesh).unwrap();
    let before = std::fs::read(&mesh).unwrap();
    let parts = dir.path().join("parts");
    std::fs::create_dir(&parts).unwrap();
    // A part's file name is a link to the input.
    std::os::unix::fs::symlink(&mesh, parts.join("m.part-0.obj")).unwrap();
    let seg = dir.path().join("m.seg");
    let (code, _, err) = run(imseg()
        .arg("segment")
        .arg(&mesh)
        .args(["-k", "3", "--seg"])
        .arg(&seg)
        .arg("--parts")
        .arg(&parts));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("it is an input"), "{err}");
    assert_eq!(
        std::fs::read(&mesh).unwrap(),
        before,
        "the input is untouched"
    );
    assert!(!seg.exists(), "all or nothing: no .seg either");
}

#[test]
fn glb_passes_the_khronos_validator() {
    // `.ci/run` installs the validator from npm and names it in IMSEG_GLTF_VALIDATOR.
    let Some(validator) = std::env::var_os("IMSEG_GLTF_VALIDATOR") else {
        eprintln!("skipping: IMSEG_GLTF_VALIDATOR is not set (npm install gltf-validator)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("cat.glb");
    let parts = dir.path().join("parts");
    std::fs::create_dir(&parts).unwrap();
    segment_cat(
        dir.path(),
        &[
            "--glb".as_ref(),
            glb.as_os_str(),
            "--parts".as_ref(),
            parts.as_os_str(),
            "--parts-format".as_ref(),
            "glb".as_ref(),
        ],
    );
    let mut files = vec![glb];
    for e in std::fs::read_dir(&parts).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "glb") {
            files.push(p);
        }
    }
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scripts/validate_gltf.js"
    );
    let out = std::process::Command::new("node")
        .arg(script)
        .args(&files)
        .env("IMSEG_GLTF_VALIDATOR", validator)
        .output()
        .expect("node runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(text.lines().count(), files.len(), "{text}");
    for line in text.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(v["errors"], 0, "{line}");
        assert_eq!(v["warnings"], 0, "{line}");
    }
}

#[test]
fn texture_coordinates_normals_and_materials_survive_per_corner() {
    use imseg_halfedge::io::{NO_INDEX, read_obj_attributes_path};
    let dir = tempfile::tempdir().unwrap();
    // The cat with a texture coordinate of its own on every corner (seams everywhere, as after
    // UV unwrapping), one normal, and two materials.
    let cat_mesh = read_path(&cat()).unwrap();
    let mut obj = String::from("mtllib cat.mtl\n");
    for p in &cat_mesh.positions {
        obj.push_str(&format!("v {:?} {:?} {:?}\n", p[0], p[1], p[2]));
    }
    obj.push_str("vn 0 0 1\n");
    for (f, t) in cat_mesh.triangles.iter().enumerate() {
        for (c, &v) in t.iter().enumerate() {
            let p = cat_mesh.positions[v as usize];
            obj.push_str(&format!("vt {:?} {:?}\n", p[0] + c as f64, p[1] + f as f64));
        }
    }
    for (f, t) in cat_mesh.triangles.iter().enumerate() {
        if f % 5000 == 0 {
            obj.push_str(if f % 10000 == 0 {
                "usemtl fur\n"
            } else {
                "usemtl spots\n"
            });
        }
        let uv = 3 * f + 1;
        obj.push_str(&format!(
            "f {}/{}/1 {}/{}/1 {}/{}/1\n",
            t[0] + 1,
            uv,
            t[1] + 1,
            uv + 1,
            t[2] + 1,
            uv + 2
        ));
    }
    let mesh = dir.path().join("cat.obj");
    std::fs::write(&mesh, obj).unwrap();
    std::fs::write(dir.path().join("cat.mtl"), "newmtl fur\nnewmtl spots\n").unwrap();
    let input = read_obj_attributes_path(&mesh).unwrap();
    let parts = dir.path().join("parts");
    std::fs::create_dir(&parts).unwrap();
    let (map, groups) = (dir.path().join("map.json"), dir.path().join("groups.obj"));
    let glb = dir.path().join("cat.glb");
    let (code, _, err) = run(imseg()
        .arg("segment")
        .arg(&mesh)
        .args(["-k", "4", "--parts"])
        .arg(&parts)
        .arg("--index-map")
        .arg(&map)
        .arg("--obj-groups")
        .arg(&groups)
        .arg("--glb")
        .arg(&glb));
    assert_eq!(code, 0, "{err}");
    // The GLB carries the corners' texture coordinates and normals, with _FACE_ID the way back.
    let bytes = std::fs::read(&glb).unwrap();
    let gltf = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = gltf.blob.as_deref().unwrap();
    for mesh in gltf.meshes() {
        let prim = mesh.primitives().next().unwrap();
        let reader = prim.reader(|_| Some(blob));
        let uvs: Vec<[f32; 2]> = reader.read_tex_coords(0).unwrap().into_f32().collect();
        let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
        let (_, acc) = prim
            .attributes()
            .find(|(s, _)| *s == gltf::Semantic::Extras("FACE_ID".into()))
            .unwrap();
        let start = acc.view().unwrap().offset() + acc.offset();
        let ids: Vec<usize> = blob[start..start + 4 * acc.count()]
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()) as usize)
            .collect();
        for (k, &f) in ids.iter().enumerate() {
            let want = input.uvs[input.corner_uv[f][k % 3] as usize].map(|x| x as f32);
            assert_eq!(uvs[k], want, "face {f}");
            assert_eq!(normals[k], [0.0, 0.0, 1.0]);
        }
    }
    let map: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
    let mut covered = 0;
    for e in map["parts"].as_array().unwrap() {
        let file = std::path::PathBuf::from(e["file"].as_str().unwrap());
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(
            text.lines()
                .any(|l| l.starts_with("mtllib ") && l.ends_with("cat.mtl"))
        );
        let part = read_obj_attributes_path(&file).unwrap();
        let faces: Vec<usize> = indices(&e["face_origin"]);
        for (i, &f) in faces.iter().enumerate() {
            for c in 0..3 {
                let (a, b) = (part.corner_uv[i][c], input.corner_uv[f][c]);
                assert!(a != NO_INDEX && b != NO_INDEX);
                assert_eq!(
                    part.uvs[a as usize], input.uvs[b as usize],
                    "face {f} corner {c}"
                );
                assert_eq!(
                    part.normals[part.corner_normal[i][c] as usize],
                    [0.0, 0.0, 1.0]
                );
            }
            let (m, n) = (part.face_material[i], input.face_material[f]);
            assert_eq!(
                part.materials[m as usize], input.materials[n as usize],
                "face {f}"
            );
        }
        covered += faces.len();
    }
    assert_eq!(covered, input.corner_uv.len());
    // PLY parts split their vertices at seams and keep every corner's texture coordinates.
    let plys = dir.path().join("ply");
    std::fs::create_dir(&plys).unwrap();
    let (code, _, err) = run(imseg()
        .arg("segment")
        .arg(&mesh)
        .args(["-k", "4", "--parts-format", "ply", "--parts"])
        .arg(&plys));
    assert_eq!(code, 0, "{err}");
    let mut ply_faces = 0;
    for e in std::fs::read_dir(&plys).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_none_or(|x| x != "ply") {
            continue;
        }
        use ply_rs_bw::ply::Property as P;
        let parser = ply_rs_bw::parser::Parser::<ply_rs_bw::ply::DefaultElement>::new();
        let ply = parser
            .read_ply(
                &mut std::fs::File::open(&path)
                    .map(std::io::BufReader::new)
                    .unwrap(),
            )
            .unwrap();
        let float = |p: &P| match p {
            P::Float(x) => *x,
            other => panic!("{other:?}"),
        };
        let verts = &ply.payload["vertex"];
        for face in &ply.payload["face"] {
            let P::Int(f) = face["face_id"] else {
                panic!("face_id")
            };
            let corners: Vec<usize> = match &face["vertex_indices"] {
                P::ListInt(l) => l.iter().map(|&i| i as usize).collect(),
                other => panic!("{other:?}"),
            };
            for (c, &v) in corners.iter().enumerate() {
                let uv = [float(&verts[v]["s"]), float(&verts[v]["t"])];
                let want = input.uvs[input.corner_uv[f as usize][c] as usize].map(|x| x as f32);
                assert_eq!(uv, want, "face {f} corner {c}");
            }
            ply_faces += 1;
        }
    }
    assert_eq!(ply_faces, input.corner_uv.len());
    // The groups file: the same corners, grouped, with materials stated per group.
    let g = read_obj_attributes_path(&groups).unwrap();
    assert_eq!(g.corner_uv.len(), input.corner_uv.len());
    assert_eq!(g.materials.len(), 2);
    let text = std::fs::read_to_string(&groups).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("g segment_")).count(),
        map["parts"].as_array().unwrap().len()
    );
}

#[test]
fn ply_vertex_colours_normals_and_uvs_survive_into_ply_and_obj_parts() {
    use imseg_halfedge::io::read_ply_attributes_path;
    let dir = tempfile::tempdir().unwrap();
    let cat_mesh = read_path(&cat()).unwrap();
    let n = cat_mesh.positions.len();
    let mut ply = format!(
        "ply\nformat ascii 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        cat_mesh.triangles.len()
    );
    for (v, p) in cat_mesh.positions.iter().enumerate() {
        ply.push_str(&format!(
            "{} {} {} 0 0 1 {} {} {} {} {}\n",
            p[0] as f32,
            p[1] as f32,
            p[2] as f32,
            (v % 100) as f32 / 100.0,
            (v / 100) as f32 / 100.0,
            v % 256,
            (v / 256) % 256,
            7
        ));
    }
    for t in &cat_mesh.triangles {
        ply.push_str(&format!("3 {} {} {}\n", t[0], t[1], t[2]));
    }
    let mesh = dir.path().join("cat.ply");
    std::fs::write(&mesh, ply).unwrap();
    let input = read_ply_attributes_path(&mesh).unwrap();
    let (input_uvs, input_colors) = (input.uvs.clone().unwrap(), input.colors.clone().unwrap());
    for format in ["ply", "obj"] {
        let parts = dir.path().join(format);
        std::fs::create_dir(&parts).unwrap();
        let map = dir.path().join(format!("{format}.json"));
        let (code, _, err) = run(imseg()
            .arg("segment")
            .arg(&mesh)
            .args(["-k", "3", "--parts-format", format, "--parts"])
            .arg(&parts)
            .arg("--index-map")
            .arg(&map));
        assert_eq!(code, 0, "{err}");
        let map: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
        for e in map["parts"].as_array().unwrap() {
            let file = std::path::PathBuf::from(e["file"].as_str().unwrap());
            let origin: Vec<usize> = indices(&e["vertex_origin"]);
            if format == "ply" {
                let a = read_ply_attributes_path(&file).unwrap();
                let (uvs, colors) = (a.uvs.unwrap(), a.colors.unwrap());
                assert_eq!(a.normals.unwrap()[0], [0.0, 0.0, 1.0]);
                for (v, &o) in origin.iter().enumerate() {
                    assert_eq!(colors[v], input_colors[o], "vertex {o}");
                    // PLY stores them as float.
                    let want = input_uvs[o].map(|x| f64::from(x as f32));
                    assert_eq!(uvs[v], want, "vertex {o}");
                }
            } else {
                let a = imseg_halfedge::io::read_obj_attributes_path(&file).unwrap();
                let part = read_path(&file).unwrap();
                for (t, uv) in part.triangles.iter().zip(&a.corner_uv) {
                    for c in 0..3 {
                        let o = origin[t[c] as usize];
                        assert_eq!(a.uvs[uv[c] as usize], input_uvs[o], "vertex {o}");
                    }
                }
            }
        }
    }
}

#[test]
fn an_stl_input_is_welded_and_segments() {
    let dir = tempfile::tempdir().unwrap();
    let stl = dir.path().join("cat.stl");
    let soup = read_path(&cat()).unwrap();
    let mut bytes = Vec::new();
    imseg_halfedge::io::write_stl(&mut bytes, &soup).unwrap();
    std::fs::write(&stl, bytes).unwrap();
    let seg = dir.path().join("cat.seg");
    let (code, out, err) = run(imseg()
        .arg("segment")
        .arg(&stl)
        .args(["-k", "6", "--json", "--seg"])
        .arg(&seg));
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // Welded back to the cat's own vertex count.
    assert_eq!(v["vertices"], 7949);
    assert_eq!(v["input_vertices"], 3 * 15894);
    assert!(!err.contains("--weld"), "{err}");
    let labels = std::fs::read_to_string(&seg).unwrap();
    assert_eq!(labels.lines().count(), 15894);
}

#[test]
fn the_json_report_gives_the_way_back_too() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = run(imseg()
        .arg("segment")
        .arg(cat())
        .args(["-k", "3", "--json", "--parts"])
        .arg(dir.path()));
    assert_eq!(code, 0, "{err}");
    let v = common::json(&out);
    let parts = v["index_map"]["parts"].as_array().unwrap();
    assert_eq!(
        parts.len(),
        v["levels"][0]["segments"].as_u64().unwrap() as usize
    );
    let faces: usize = parts
        .iter()
        .map(|p| p["face_origin"].as_array().unwrap().len())
        .sum();
    assert_eq!(faces, 15894);
}

#[test]
fn the_prolongated_band_claims_no_tolerance() {
    let (code, out, err) =
        run(imseg()
            .arg("segment")
            .arg(cat())
            .args(["-k", "3", "--json", "--prolongated-band"]));
    assert_eq!(code, 0, "{err}");
    let v = common::json(&out);
    assert_eq!(
        v["tolerance_met"],
        serde_json::Value::Null,
        "nothing refined"
    );
    assert_eq!(v["refinement"], serde_json::Value::Null);
    assert!(!err.contains("was not reached"), "{err}");
    let (_, out, _) = run(imseg()
        .arg("segment")
        .arg(cat())
        .args(["-k", "3", "--json"]));
    assert_eq!(common::json(&out)["tolerance_met"], true);
}
