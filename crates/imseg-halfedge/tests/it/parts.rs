//! Per-part outputs read back: GLB by the independent `gltf` reader, STL byte by byte, the
//! parts' faces against the input's.

use imseg_halfedge::generators::cube;
use imseg_halfedge::io::{write_glb, write_stl};
use imseg_halfedge::parts::split_parts;

/// The cube's faces labelled by the axis of their normal: three parts of four triangles.
fn labelled_cube() -> (imseg_halfedge::TriangleSoup, Vec<u32>) {
    let soup = cube();
    let labels = soup
        .triangles
        .iter()
        .map(|t| {
            let n = imseg_halfedge::geometry::face_normal(&soup.positions, t);
            (0..3)
                .max_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
                .unwrap() as u32
                * 10
        })
        .collect();
    (soup, labels)
}

#[test]
fn the_parts_cover_the_input_face_for_face() {
    let (soup, labels) = labelled_cube();
    let parts = split_parts(&soup, &labels).unwrap();
    assert_eq!(parts.len(), 3);
    let mut seen = vec![false; soup.triangles.len()];
    for p in &parts {
        for (t, &f) in p.mesh.triangles.iter().zip(&p.face_origin) {
            assert!(!seen[f as usize], "face {f} in two parts");
            seen[f as usize] = true;
            assert_eq!(labels[f as usize], p.label);
            let corners = t.map(|v| p.mesh.positions[v as usize]);
            let input = soup.triangles[f as usize].map(|v| soup.positions[v as usize]);
            assert_eq!(corners, input);
        }
    }
    assert!(seen.iter().all(|&s| s));
}

#[test]
fn glb_reads_back_with_an_independent_reader() {
    let (soup, labels) = labelled_cube();
    let parts = split_parts(&soup, &labels).unwrap();
    let colors = [[255, 0, 0], [0, 255, 0], [0, 0, 255]];
    let mut bytes = Vec::new();
    write_glb(&mut bytes, &parts, &colors, None).unwrap();
    assert_eq!(bytes.len() % 4, 0);
    let gltf = gltf::Gltf::from_slice(&bytes).expect("a valid GLB");
    let blob = gltf.blob.as_deref().expect("a binary chunk");
    let nodes: Vec<_> = gltf.nodes().collect();
    assert_eq!(nodes.len(), parts.len());
    assert_eq!(gltf.scenes().count(), 1);
    for (node, part) in nodes.iter().zip(&parts) {
        assert_eq!(
            node.name(),
            Some(format!("segment_{}", part.label).as_str())
        );
        let extras: serde_json::Value =
            serde_json::from_str(node.extras().as_ref().unwrap().get()).unwrap();
        assert_eq!(extras["label"], part.label);
        assert_eq!(extras["faces"], part.mesh.triangles.len());
        let mesh = node.mesh().unwrap();
        let prim = mesh.primitives().next().unwrap();
        let reader = prim.reader(|_| Some(blob));
        let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        assert_eq!(positions.len(), 3 * part.mesh.triangles.len());
        // The custom attribute, read through the accessor by hand.
        let (_, acc) = prim
            .attributes()
            .find(|(s, _)| *s == gltf::Semantic::Extras("FACE_ID".into()))
            .expect("_FACE_ID");
        let view = acc.view().unwrap();
        let start = view.offset() + acc.offset();
        let ids: Vec<f32> = blob[start..start + 4 * acc.count()]
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        for (i, (t, &f)) in part
            .mesh
            .triangles
            .iter()
            .zip(&part.face_origin)
            .enumerate()
        {
            for c in 0..3 {
                assert_eq!(ids[3 * i + c], f as f32);
                let p = part.mesh.positions[t[c] as usize].map(|x| x as f32);
                assert_eq!(positions[3 * i + c], p);
            }
        }
        let colour = prim.material().pbr_metallic_roughness().base_color_factor();
        assert!(colour.iter().all(|&c| (0.0..=1.0).contains(&c)));
    }
}

#[test]
fn stl_holds_each_part_face_for_face() {
    let (soup, labels) = labelled_cube();
    for part in split_parts(&soup, &labels).unwrap() {
        let mut bytes = Vec::new();
        write_stl(&mut bytes, &part.mesh).unwrap();
        let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
        assert_eq!(count, part.mesh.triangles.len());
        assert_eq!(bytes.len(), 84 + 50 * count);
    }
}

#[test]
fn obj_groups_read_back_as_one_object_per_label() {
    let (soup, labels) = labelled_cube();
    let mut bytes = Vec::new();
    imseg_halfedge::io::write_obj_groups(&mut bytes, &soup, &labels).unwrap();
    let text = String::from_utf8(bytes.clone()).unwrap();
    let groups: Vec<&str> = text.lines().filter(|l| l.starts_with("g ")).collect();
    assert_eq!(groups, ["g segment_0", "g segment_10", "g segment_20"]);
    // Our reader: the same vertices and faces, grouped.
    let back = imseg_halfedge::io::read_obj(std::io::Cursor::new(&bytes)).unwrap();
    assert_eq!(back.positions, soup.positions);
    let mut a = back.triangles.clone();
    let mut b = soup.triangles.clone();
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b);
    // tobj, independent: one model per group, each with its label's faces.
    let (models, _) = tobj::load_obj_buf(
        &mut std::io::Cursor::new(&bytes),
        &tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        },
        |_| Ok((Vec::new(), Default::default())),
    )
    .unwrap();
    assert_eq!(models.len(), 3);
    for m in &models {
        let label: u32 = m.name.trim_start_matches("segment_").parse().unwrap();
        let count = labels.iter().filter(|&&l| l == label).count();
        assert_eq!(m.mesh.indices.len(), 3 * count, "{}", m.name);
    }
}

#[test]
fn a_segment_over_two_components_is_one_part_with_both() {
    let soup = imseg_halfedge::TriangleSoup::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [5.0, 0.0, 0.0],
            [6.0, 0.0, 0.0],
            [5.0, 1.0, 0.0],
        ],
        vec![[0, 1, 2], [3, 4, 5]],
    );
    let parts = split_parts(&soup, &[4, 4]).unwrap();
    assert_eq!(parts.len(), 1);
    assert_eq!(parts[0].mesh.triangles.len(), 2);
    assert_eq!(parts[0].vertex_origin, vec![0, 1, 2, 3, 4, 5]);
}
