//! What an OBJ holds besides positions: texture coordinates and normals per face corner,
//! materials per face, and the material libraries, aligned with [`super::read_obj`]'s
//! triangles so that per-part outputs can carry them.
//!
//! It is a second pass over the file rather than part of `read_obj`, so the mesh reader (and
//! every command that needs positions only) stays as lean as it is.

use std::io::{BufRead, Write};

use super::ReadError;
use super::text::{LineReader, Tokens, parse_f64, show};
use crate::TriangleSoup;

/// "No index" in [`ObjAttributes`]'s per-corner and per-face tables.
pub const NO_INDEX: u32 = u32::MAX;

/// The attributes of an OBJ file, per triangle of [`super::read_obj`]'s fan triangulation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ObjAttributes {
    /// `vt` values in file order (`u v`; a third value is dropped).
    pub uvs: Vec<[f64; 2]>,
    /// `vn` values in file order.
    pub normals: Vec<[f64; 3]>,
    /// Per triangle, the `vt` index of each corner ([`NO_INDEX`]: none).
    pub corner_uv: Vec<[u32; 3]>,
    /// Per triangle, the `vn` index of each corner ([`NO_INDEX`]: none).
    pub corner_normal: Vec<[u32; 3]>,
    /// Material names in order of first `usemtl`.
    pub materials: Vec<String>,
    /// Per triangle, its material in `materials` ([`NO_INDEX`]: none).
    pub face_material: Vec<u32>,
    /// `mtllib` file names as written.
    pub mtllibs: Vec<String>,
}

impl ObjAttributes {
    /// Whether the file has any texture coordinate, normal or material.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.uvs.is_empty() && self.normals.is_empty() && self.materials.is_empty()
    }
}

/// Reads the attributes of an OBJ file. Corner and material tables have one entry per
/// triangle of [`super::read_obj`] on the same bytes (polygons fan-triangulated the same way).
///
/// # Errors
/// [`ReadError::Syntax`] for a malformed `vt`/`vn` or corner, [`ReadError::IndexOutOfRange`]
/// for a `vt`/`vn` index outside the file's values (`index` as written, `n_vertices` the count
/// of that kind).
pub fn read_obj_attributes<R: BufRead>(reader: R) -> Result<ObjAttributes, ReadError> {
    let mut r = LineReader::new(reader);
    let mut a = ObjAttributes::default();
    let mut current = NO_INDEX;
    let mut face = 0usize;
    // Indices are checked at the end: (vt index, vn index) as written with their line.
    let mut written: Vec<(i64, i64, usize, usize)> = Vec::new();
    let mut corners: Vec<(u32, u32)> = Vec::new();
    while let Some((line, text)) = r.next_data_line(b'#')? {
        let mut tokens = Tokens::new(text);
        match tokens.next().unwrap_or_default() {
            b"vt" => {
                let u = tokens.next().map_or(Ok(0.0), |t| parse_f64(t, line, "u"))?;
                let v = tokens.next().map_or(Ok(0.0), |t| parse_f64(t, line, "v"))?;
                a.uvs.push([u, v]);
            }
            b"vn" => {
                let mut n = [0.0; 3];
                for c in &mut n {
                    let t = tokens.next().ok_or_else(|| ReadError::Syntax {
                        line,
                        message: "a normal needs 3 values".into(),
                    })?;
                    *c = parse_f64(t, line, "a normal")?;
                }
                a.normals.push(n);
            }
            b"usemtl" => {
                let name = String::from_utf8_lossy(tokens.rest()).trim().to_string();
                current = match a.materials.iter().position(|m| *m == name) {
                    Some(i) => i as u32,
                    None => {
                        a.materials.push(name);
                        (a.materials.len() - 1) as u32
                    }
                };
            }
            b"mtllib" => {
                let name = String::from_utf8_lossy(tokens.rest()).trim().to_string();
                if !name.is_empty() {
                    a.mtllibs.push(name);
                }
            }
            b"f" | b"fo" => {
                corners.clear();
                for corner in tokens {
                    let (vt, vn) = parse_attribute_indices(corner, line)?;
                    let resolve = |i: i64, n: usize| -> u32 {
                        match i {
                            0 => NO_INDEX,
                            i if i > 0 => (i - 1) as u32,
                            i => (n as i64 + i).max(-1) as u32,
                        }
                    };
                    written.push((vt, vn, face, line));
                    corners.push((resolve(vt, a.uvs.len()), resolve(vn, a.normals.len())));
                }
                for w in 1..corners.len().saturating_sub(1) {
                    let tri = [corners[0], corners[w], corners[w + 1]];
                    a.corner_uv.push(tri.map(|c| c.0));
                    a.corner_normal.push(tri.map(|c| c.1));
                    a.face_material.push(current);
                }
                face += 1;
            }
            _ => {}
        }
    }
    for (vt, vn, face, line) in written {
        for (i, n) in [(vt, a.uvs.len()), (vn, a.normals.len())] {
            let bad = (i > 0 && i as usize > n) || (i < 0 && (-i) as usize > n);
            if bad {
                return Err(ReadError::IndexOutOfRange {
                    face,
                    index: i,
                    n_vertices: n,
                    line: Some(line),
                });
            }
        }
    }
    Ok(a)
}

/// The `vt` and `vn` indices of a corner as written (0: absent).
fn parse_attribute_indices(corner: &[u8], line: usize) -> Result<(i64, i64), ReadError> {
    let mut parts = corner.split(|&b| b == b'/');
    let _v = parts.next();
    let index = |p: Option<&[u8]>| -> Result<i64, ReadError> {
        match p {
            None | Some(b"") => Ok(0),
            Some(t) => std::str::from_utf8(t)
                .ok()
                .and_then(|s| s.parse::<i64>().ok())
                .ok_or_else(|| ReadError::Syntax {
                    line,
                    message: format!("bad face corner {:?}", show(corner)),
                }),
        }
    };
    let vt = index(parts.next())?;
    let vn = index(parts.next())?;
    Ok((vt, vn))
}

/// Writes the faces `faces` (indices into `attributes`' tables, i.e. triangles of the input)
/// of a part whose mesh is `mesh` as OBJ with their texture coordinates, normals and
/// materials: `mtllib` lines as given, `vt`/`vn` renumbered to the values the part uses, a
/// `usemtl` wherever the material changes, `f v/vt/vn` corners. With `groups` (a label per
/// face of `mesh`), a `g segment_<label>` line wherever the label changes.
///
/// # Errors
/// The writer's errors; `InvalidInput` when `faces` or `groups` do not match the mesh.
pub fn write_obj_with_attributes<W: Write>(
    mut w: W,
    mesh: &TriangleSoup,
    faces: &[u32],
    attributes: &ObjAttributes,
    mtllibs: &[String],
    groups: Option<&[u32]>,
) -> std::io::Result<()> {
    if faces.len() != mesh.triangles.len()
        || groups.is_some_and(|g| g.len() != faces.len())
        || faces
            .iter()
            .any(|&f| f as usize >= attributes.corner_uv.len())
    {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the part's faces do not match the attribute tables",
        ));
    }
    writeln!(
        w,
        "# {} vertices, {} triangles, written by imseg",
        mesh.positions.len(),
        mesh.triangles.len()
    )?;
    for lib in mtllibs {
        writeln!(w, "mtllib {lib}")?;
    }
    for p in &mesh.positions {
        writeln!(w, "v {:?} {:?} {:?}", p[0], p[1], p[2])?;
    }
    // Renumber the values the part uses, in order of first use.
    let renumber = |table: &[[u32; 3]], n: usize| -> (Vec<u32>, Vec<u32>) {
        let mut local = vec![NO_INDEX; n];
        let mut used = Vec::new();
        for &f in faces {
            for &i in &table[f as usize] {
                if i != NO_INDEX && (i as usize) < n && local[i as usize] == NO_INDEX {
                    local[i as usize] = used.len() as u32;
                    used.push(i);
                }
            }
        }
        (local, used)
    };
    let (uv_local, uv_used) = renumber(&attributes.corner_uv, attributes.uvs.len());
    let (n_local, n_used) = renumber(&attributes.corner_normal, attributes.normals.len());
    for &i in &uv_used {
        let t = attributes.uvs[i as usize];
        writeln!(w, "vt {:?} {:?}", t[0], t[1])?;
    }
    for &i in &n_used {
        let n = attributes.normals[i as usize];
        writeln!(w, "vn {:?} {:?} {:?}", n[0], n[1], n[2])?;
    }
    let mut material = NO_INDEX;
    let mut group = None;
    for (i, (t, &f)) in mesh.triangles.iter().zip(faces).enumerate() {
        if let Some(g) = groups {
            if group != Some(g[i]) {
                writeln!(w, "g segment_{}", g[i])?;
                group = Some(g[i]);
                material = NO_INDEX; // a new group states its material again
            }
        }
        let m = attributes.face_material[f as usize];
        if m != material && m != NO_INDEX {
            writeln!(w, "usemtl {}", attributes.materials[m as usize])?;
        }
        material = m;
        write!(w, "f")?;
        for c in 0..3 {
            let uv = attributes.corner_uv[f as usize][c];
            let n = attributes.corner_normal[f as usize][c];
            let local = |table: &[u32], i: u32| {
                (i != NO_INDEX && (i as usize) < table.len())
                    .then(|| table[i as usize])
                    .filter(|&x| x != NO_INDEX)
            };
            match (local(&uv_local, uv), local(&n_local, n)) {
                (Some(a), Some(b)) => write!(w, " {}/{}/{}", t[c] + 1, a + 1, b + 1)?,
                (Some(a), None) => write!(w, " {}/{}", t[c] + 1, a + 1)?,
                (None, Some(b)) => write!(w, " {}//{}", t[c] + 1, b + 1)?,
                (None, None) => write!(w, " {}", t[c] + 1)?,
            }
        }
        writeln!(w)?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXTURED: &str = "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nusemtl red\nf 1/1/1 2/2/1 3/3/1 4/4/1\nusemtl blue\nf 1/1/1 3/3/1 -1/-1/1\n";

    #[test]
    fn corners_follow_the_fan_triangulation() {
        let a = read_obj_attributes(TEXTURED.as_bytes()).unwrap();
        let soup = super::super::read_obj(TEXTURED.as_bytes()).unwrap();
        assert_eq!(a.corner_uv.len(), soup.triangles.len());
        assert_eq!(a.corner_uv, vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]);
        assert_eq!(a.corner_normal[0], [0, 0, 0]);
        assert_eq!(a.materials, vec!["red", "blue"]);
        assert_eq!(a.face_material, vec![0, 0, 1]);
        assert_eq!(a.mtllibs, vec!["box.mtl"]);
    }

    #[test]
    fn a_part_keeps_its_corners_uvs() {
        let a = read_obj_attributes(TEXTURED.as_bytes()).unwrap();
        let soup = super::super::read_obj(TEXTURED.as_bytes()).unwrap();
        let parts = crate::parts::split_parts(&soup, &[0, 1, 1]).unwrap();
        let mut out = Vec::new();
        let p = &parts[1];
        write_obj_with_attributes(&mut out, &p.mesh, &p.face_origin, &a, &a.mtllibs, None).unwrap();
        let text = String::from_utf8(out.clone()).unwrap();
        assert!(text.contains("mtllib box.mtl") && text.contains("usemtl red"));
        assert!(text.contains("usemtl blue"));
        let back = read_obj_attributes(out.as_slice()).unwrap();
        let mesh = super::super::read_obj(out.as_slice()).unwrap();
        for (i, &f) in p.face_origin.iter().enumerate() {
            for c in 0..3 {
                let want = a.uvs[a.corner_uv[f as usize][c] as usize];
                let got = back.uvs[back.corner_uv[i][c] as usize];
                assert_eq!(got, want);
                let pos = mesh.positions[mesh.triangles[i][c] as usize];
                assert_eq!(pos, soup.positions[soup.triangles[f as usize][c] as usize]);
            }
        }
        assert!(read_obj_attributes("vt 0 0\nf 1/5 1/1 1/1\n".as_bytes()).is_err());
    }
}
