//! glTF 2.0 binary output of a mesh cut into parts: one node and one mesh per part, the JSON
//! built with the `gltf-json` crate, the geometry in the GLB's binary chunk.
//!
//! glTF holds data per vertex only, so the original face index of every triangle (the
//! custom attribute `_FACE_ID`) needs vertices of its own: each part's triangles are written
//! without shared vertices (three per triangle, `_FACE_ID` equal on the three). The OBJ, PLY and
//! STL parts keep shared vertices. `_FACE_ID` is a `FLOAT` attribute (glTF allows unsigned
//! integers only for indices), exact for face indices below 2²⁴.

use std::collections::BTreeMap;
use std::io::{self, Write};

use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;

use crate::parts::Part;

/// Largest face index `_FACE_ID` (a `f32`) holds exactly.
pub const MAX_FACE_ID: u32 = 1 << 24;

/// Optional per-corner data of one part for [`write_glb`]: three entries per triangle, in
/// the part's triangle order (glTF's `TEXCOORD_0`, `NORMAL`, `COLOR_0`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CornerData {
    /// Texture coordinates.
    pub uvs: Option<Vec<[f32; 2]>>,
    /// Normals (written normalized).
    pub normals: Option<Vec<[f32; 3]>>,
    /// sRGB colours.
    pub colors: Option<Vec<[u8; 3]>>,
}

/// Writes `parts` as one GLB: node `segment_<label>` per part with the part's statistics in
/// its `extras`, `POSITION` and `_FACE_ID` attributes, and a material whose base colour is
/// `colors[i]` (sRGB bytes) for part i.
///
/// `corners`, when given, has one [`CornerData`] per part with the input's texture
/// coordinates, normals and colours carried over.
///
/// # Errors
/// The writer's errors; `InvalidInput` when `colors` (or `corners`) does not have one entry per
/// part or a corner table one entry per corner, a coordinate is outside the `f32` range, a face
/// index is at least [`MAX_FACE_ID`], or the file would exceed the 4 GiB a GLB can hold.
pub fn write_glb<W: Write>(
    mut writer: W,
    parts: &[Part],
    colors: &[[u8; 3]],
    corners: Option<&[CornerData]>,
) -> io::Result<()> {
    let invalid = |m: String| io::Error::new(io::ErrorKind::InvalidInput, m);
    if colors.len() != parts.len() || corners.is_some_and(|c| c.len() != parts.len()) {
        return Err(invalid(format!(
            "{} colours for {} parts",
            colors.len(),
            parts.len()
        )));
    }
    let mut root = json::Root {
        asset: json::Asset {
            generator: Some("imseg".into()),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut bin: Vec<u8> = Vec::new();
    let buffer = json::Index::<json::Buffer>::new(0);
    let mut nodes = Vec::with_capacity(parts.len());
    for (i_part, (part, rgb)) in parts.iter().zip(colors).enumerate() {
        let n_corners = part.mesh.triangles.len() * 3;
        let extra = corners.map(|c| &c[i_part]);
        let sizes_ok = extra.is_none_or(|c| {
            c.uvs.as_ref().is_none_or(|v| v.len() == n_corners)
                && c.normals.as_ref().is_none_or(|v| v.len() == n_corners)
                && c.colors.as_ref().is_none_or(|v| v.len() == n_corners)
        });
        if !sizes_ok {
            return Err(invalid(format!(
                "part {}: a corner table does not have {n_corners} entries",
                part.label
            )));
        }
        let mut min = [f32::INFINITY; 3];
        let mut max = [f32::NEG_INFINITY; 3];
        // Positions, corner by corner.
        let pos_offset = bin.len();
        for t in &part.mesh.triangles {
            for &v in t {
                let p = part.mesh.positions[v as usize];
                for (i, &x) in p.iter().enumerate() {
                    if !x.is_finite() || x.abs() > f64::from(f32::MAX) {
                        return Err(invalid(format!(
                            "part {}: a coordinate is outside the f32 range of glTF",
                            part.label
                        )));
                    }
                    let x = x as f32;
                    min[i] = min[i].min(x);
                    max[i] = max[i].max(x);
                    bin.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
        let ids_offset = bin.len();
        for &f in &part.face_origin {
            if f >= MAX_FACE_ID {
                return Err(invalid(format!(
                    "face {f} is beyond the 2^24 faces whose index _FACE_ID holds exactly"
                )));
            }
            for _ in 0..3 {
                bin.extend_from_slice(&(f as f32).to_le_bytes());
            }
        }
        let view = |root: &mut json::Root, offset: usize, length: usize| {
            root.push(json::buffer::View {
                buffer,
                byte_length: USize64::from(length),
                byte_offset: Some(USize64::from(offset)),
                byte_stride: None,
                extensions: Default::default(),
                extras: Default::default(),
                name: None,
                target: Some(Valid(json::buffer::Target::ArrayBuffer)),
            })
        };
        let pos_view = view(&mut root, pos_offset, ids_offset - pos_offset);
        let ids_view = view(&mut root, ids_offset, bin.len() - ids_offset);
        let accessor =
            |root: &mut json::Root, view, type_, bounds: Option<([f32; 3], [f32; 3])>| {
                root.push(json::Accessor {
                    buffer_view: Some(view),
                    byte_offset: Some(USize64(0)),
                    count: USize64::from(n_corners),
                    component_type: Valid(json::accessor::GenericComponentType(
                        json::accessor::ComponentType::F32,
                    )),
                    extensions: Default::default(),
                    extras: Default::default(),
                    type_: Valid(type_),
                    min: bounds.map(|(lo, _)| json::Value::from(lo.to_vec())),
                    max: bounds.map(|(_, hi)| json::Value::from(hi.to_vec())),
                    name: None,
                    normalized: false,
                    sparse: None,
                })
            };
        let positions = accessor(
            &mut root,
            pos_view,
            json::accessor::Type::Vec3,
            Some((min, max)),
        );
        let ids = accessor(&mut root, ids_view, json::accessor::Type::Scalar, None);
        // Carried attributes, each in a view of its own after the ids.
        let mut carried: Vec<(json::mesh::Semantic, json::Index<json::Accessor>)> = Vec::new();
        if let Some(c) = extra {
            let mut add = |root: &mut json::Root,
                           bin: &mut Vec<u8>,
                           semantic,
                           type_,
                           component,
                           normalized: bool,
                           bytes: Vec<u8>| {
                let offset = bin.len();
                bin.extend_from_slice(&bytes);
                while bin.len() % 4 != 0 {
                    bin.push(0);
                }
                let v = view(root, offset, bytes.len());
                let a = root.push(json::Accessor {
                    buffer_view: Some(v),
                    byte_offset: Some(USize64(0)),
                    count: USize64::from(n_corners),
                    component_type: Valid(json::accessor::GenericComponentType(component)),
                    extensions: Default::default(),
                    extras: Default::default(),
                    type_: Valid(type_),
                    min: None,
                    max: None,
                    name: None,
                    normalized,
                    sparse: None,
                });
                carried.push((semantic, a));
            };
            use json::accessor::{ComponentType as C, Type as T};
            if let Some(uvs) = &c.uvs {
                let bytes = uvs.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
                add(
                    &mut root,
                    &mut bin,
                    json::mesh::Semantic::TexCoords(0),
                    T::Vec2,
                    C::F32,
                    false,
                    bytes,
                );
            }
            if let Some(normals) = &c.normals {
                let bytes = normals
                    .iter()
                    .flat_map(|n| {
                        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                        let n = if len > 0.0 {
                            n.map(|x| x / len)
                        } else {
                            [0.0, 0.0, 1.0]
                        };
                        n.into_iter().flat_map(f32::to_le_bytes)
                    })
                    .collect();
                add(
                    &mut root,
                    &mut bin,
                    json::mesh::Semantic::Normals,
                    T::Vec3,
                    C::F32,
                    false,
                    bytes,
                );
            }
            if let Some(colors) = &c.colors {
                // glTF's vertex colours are linear.
                let bytes = colors
                    .iter()
                    .flat_map(|c| c.map(srgb_to_linear))
                    .flat_map(f32::to_le_bytes)
                    .collect();
                add(
                    &mut root,
                    &mut bin,
                    json::mesh::Semantic::Colors(0),
                    T::Vec3,
                    C::F32,
                    false,
                    bytes,
                );
            }
        }
        let material = root.push(json::Material {
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor([
                    srgb_to_linear(rgb[0]),
                    srgb_to_linear(rgb[1]),
                    srgb_to_linear(rgb[2]),
                    1.0,
                ]),
                metallic_factor: json::material::StrengthFactor(0.0),
                ..Default::default()
            },
            name: Some(format!("segment_{}", part.label)),
            ..Default::default()
        });
        let mut attributes = BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), positions);
        attributes.insert(Valid(json::mesh::Semantic::Extras("FACE_ID".into())), ids);
        for (semantic, a) in carried {
            attributes.insert(Valid(semantic), a);
        }
        let mesh = root.push(json::Mesh {
            extensions: Default::default(),
            extras: Default::default(),
            name: Some(format!("segment_{}", part.label)),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: Default::default(),
                extras: Default::default(),
                indices: None,
                material: Some(material),
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        });
        let s = part.stats();
        let extras = serde_json::json!({
            "label": part.label,
            "faces": s.faces,
            "vertices": s.vertices,
            "area": s.area,
            "bbox_min": s.min,
            "bbox_max": s.max,
        });
        nodes.push(root.push(json::Node {
            mesh: Some(mesh),
            name: Some(format!("segment_{}", part.label)),
            extras: Some(
                serde_json::value::to_raw_value(&extras).map_err(|e| invalid(e.to_string()))?,
            ),
            ..Default::default()
        }));
    }
    // glTF wants no buffer rather than an empty one (no parts: no geometry).
    if !bin.is_empty() {
        root.push(json::Buffer {
            byte_length: USize64::from(bin.len()),
            extensions: Default::default(),
            extras: Default::default(),
            name: None,
            uri: None,
        });
    }
    let scene = root.push(json::Scene {
        extensions: Default::default(),
        extras: Default::default(),
        name: None,
        nodes,
    });
    root.scene = Some(scene);
    let mut text = json::serialize::to_vec(&root).map_err(|e| invalid(e.to_string()))?;
    // Chunks are 4-byte aligned: JSON padded with spaces, binary with zeros.
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + if bin.is_empty() { 0 } else { 8 + bin.len() };
    let total = u32::try_from(total).map_err(|_| invalid("a GLB holds at most 4 GiB".into()))?;
    writer.write_all(b"glTF")?;
    writer.write_all(&2u32.to_le_bytes())?;
    writer.write_all(&total.to_le_bytes())?;
    writer.write_all(&(text.len() as u32).to_le_bytes())?;
    writer.write_all(b"JSON")?;
    writer.write_all(&text)?;
    if !bin.is_empty() {
        writer.write_all(&(bin.len() as u32).to_le_bytes())?;
        writer.write_all(b"BIN\0")?;
        writer.write_all(&bin)?;
    }
    writer.flush()
}

/// An sRGB byte as the linear factor glTF's `baseColorFactor` takes.
fn srgb_to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}
