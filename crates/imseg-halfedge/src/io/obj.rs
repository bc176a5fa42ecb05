//! Wavefront OBJ reader (positions and faces only) and writer.
//!
//! Reference: "B1. Object Files (.obj)", Wavefront Advanced Visualizer manual, the `v`, `f`
//! and relative-index rules. Handled: `v x y z [w]` (homogeneous `w` divides) and `v x y z r g
//! b` (colours ignored); face corners `v`, `v/vt`, `v//vn`, `v/vt/vn`; negative indices
//! relative to the vertices read so far; polygons fan-triangulated; every `o`/`g` group, `s`,
//! `usemtl`, `mtllib`, `vt`, `vn`, `l`, `p` and unknown statements are ignored, so all groups
//! share the file's single vertex pool exactly.
//!
//! Why not `tobj` (measured on tobj 4.0.5, kept as a cross-check in the tests): with
//! `single_index: false` each group becomes a model whose positions are re-indexed by first
//! use, so vertices referenced by no face are dropped (the Stanford bunny's 1,113) and the
//! file order is lost; joining models back exactly is impossible without welding by value.
//! Its errors also carry no line number or index. This reader keeps every vertex in file order
//! and names the line.

use std::io::{BufRead, Write};

use super::ReadError;
use super::text::{LineReader, Tokens, parse_f64, push_fan, show};
use crate::TriangleSoup;

/// Reads an OBJ mesh from any buffered reader.
///
/// Returns all `v` positions in file order (including vertices no face uses) and the fan
/// triangulation of every `f` statement, in file order, across all groups.
///
/// # Errors
/// [`ReadError::Syntax`] for malformed `v`/`f` statements, [`ReadError::NonFinite`],
/// [`ReadError::BadFace`] (fewer than 3 corners), [`ReadError::IndexOutOfRange`] (index 0, a
/// relative index before the first vertex, or an index past the last vertex of the file;
/// `index` is the value as written, `face` counts `f` statements from 0).
pub fn read_obj<R: BufRead>(reader: R) -> Result<TriangleSoup, ReadError> {
    read_obj_counted(reader).map(|(soup, _)| soup)
}

/// [`read_obj`] with the number of `f` statements (faces before triangulation).
pub(crate) fn read_obj_counted<R: BufRead>(reader: R) -> Result<(TriangleSoup, usize), ReadError> {
    let mut r = LineReader::new(reader);
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut polygon: Vec<u32> = Vec::new();
    let mut n_faces = 0usize;
    // Positive indices may point forward (some exporters write faces first); the largest one is
    // checked once all vertices are known: (resolved index, face, index as written, line).
    let mut largest: Option<(u32, usize, i64, usize)> = None;

    while let Some((line, text)) = r.next_data_line(b'#')? {
        let mut tokens = Tokens::new(text);
        match tokens.next().unwrap_or_default() {
            b"v" => {
                let vertex = positions.len();
                let mut p = [0.0; 3];
                for (axis, c) in p.iter_mut().enumerate() {
                    let token = tokens.next().ok_or_else(|| ReadError::Syntax {
                        line,
                        message: format!("vertex {vertex} has {axis} coordinates, needs 3"),
                    })?;
                    *c = parse_f64(token, line, "a vertex coordinate")?;
                }
                // Exactly one more value is a homogeneous weight; three more are a colour.
                if let (Some(w), None) = (tokens.next(), tokens.next()) {
                    let w = parse_f64(w, line, "the vertex weight w")?;
                    if w == 0.0 || !w.is_finite() {
                        return Err(ReadError::Syntax {
                            line,
                            message: format!("vertex {vertex} has weight w = {w}"),
                        });
                    }
                    p = p.map(|c| c / w);
                }
                if !p.iter().all(|c| c.is_finite()) {
                    return Err(ReadError::NonFinite {
                        vertex,
                        line: Some(line),
                    });
                }
                positions.push(p);
            }
            b"f" | b"fo" => {
                let face = n_faces;
                n_faces += 1;
                polygon.clear();
                for corner in tokens {
                    let written = parse_corner(corner, line)?;
                    let n = positions.len() as i64;
                    let resolved = match written {
                        i if i > 0 => i - 1,
                        i if i < 0 => n + i,
                        _ => -1,
                    };
                    if resolved < 0 || resolved > i64::from(u32::MAX - 1) {
                        return Err(ReadError::IndexOutOfRange {
                            face,
                            index: written,
                            n_vertices: positions.len(),
                            line: Some(line),
                        });
                    }
                    let resolved = resolved as u32;
                    if largest.is_none_or(|(m, ..)| resolved > m) {
                        largest = Some((resolved, face, written, line));
                    }
                    polygon.push(resolved);
                }
                if polygon.len() < 3 {
                    return Err(ReadError::BadFace {
                        face,
                        arity: polygon.len(),
                        line: Some(line),
                    });
                }
                push_fan(&polygon, &mut triangles);
            }
            _ => {}
        }
    }
    if let Some((m, face, index, line)) = largest {
        if m as usize >= positions.len() {
            return Err(ReadError::IndexOutOfRange {
                face,
                index,
                n_vertices: positions.len(),
                line: Some(line),
            });
        }
    }
    Ok((TriangleSoup::new(positions, triangles), n_faces))
}

/// The position index of a face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, as written.
fn parse_corner(corner: &[u8], line: usize) -> Result<i64, ReadError> {
    let head = corner.split(|&b| b == b'/').next().unwrap_or_default();
    std::str::from_utf8(head)
        .ok()
        .and_then(|s| s.parse::<i64>().ok())
        .ok_or_else(|| ReadError::Syntax {
            line,
            message: format!(
                "bad face corner {:?} (expected v, v/vt, v//vn or v/vt/vn)",
                show(corner)
            ),
        })
}

/// Writes `v x y z` lines (shortest round-trip decimal form) and `f a b c` lines with 1-based
/// indices.
///
/// # Errors
/// Whatever the writer reports.
pub fn write_obj<W: Write>(mut writer: W, soup: &TriangleSoup) -> std::io::Result<()> {
    writeln!(
        writer,
        "# {} vertices, {} triangles",
        soup.positions.len(),
        soup.triangles.len()
    )?;
    for [x, y, z] in &soup.positions {
        writeln!(writer, "v {x} {y} {z}")?;
    }
    for [a, b, c] in &soup.triangles {
        writeln!(writer, "f {} {} {}", a + 1, b + 1, c + 1)?;
    }
    writer.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_forms() {
        for (c, v) in [
            (&b"7"[..], 7),
            (b"7/2", 7),
            (b"7//3", 7),
            (b"7/2/3", 7),
            (b"-2/1", -2),
        ] {
            assert_eq!(parse_corner(c, 1).unwrap(), v);
        }
        assert!(parse_corner(b"/2", 1).is_err());
        assert!(parse_corner(b"x", 1).is_err());
    }

    #[test]
    fn forward_references_are_checked_at_the_end() {
        let ok = read_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n".as_bytes()).unwrap();
        assert_eq!(ok.triangles, vec![[0, 1, 2]]);
        let err = read_obj("f 1 2 4\nv 0 0 0\nv 1 0 0\nv 0 1 0\n".as_bytes()).unwrap_err();
        assert!(matches!(
            err,
            ReadError::IndexOutOfRange {
                face: 0,
                index: 4,
                n_vertices: 3,
                line: Some(1)
            }
        ));
    }

    #[test]
    fn homogeneous_weight_divides() {
        let soup = read_obj("v 2 4 6 2\n".as_bytes()).unwrap();
        assert_eq!(soup.positions, vec![[1.0, 2.0, 3.0]]);
    }
}
