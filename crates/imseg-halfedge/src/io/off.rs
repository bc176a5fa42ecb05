//! OFF reader and writer (Geomview Object File Format).
//!
//! Reference: the Geomview manual, "OFF Files" (<http://www.geomview.org/docs/html/OFF.html>).
//! Tolerated: the `ST`/`C`/`N` prefixes of the magic (`COFF`, `NOFF`, ...; the extra vertex
//! columns are ignored), a missing magic line, counts on the magic line (`OFF 8 6 0`), a
//! nonzero edge count (PSB files store `3F/2` there), `#` comments and blank lines anywhere,
//! face colour columns after the indices. Polygons are fan-triangulated. Not supported: the
//! `4`/`n` (other dimension) prefixes and the binary variant, which give [`ReadError::Header`].

use std::io::{BufRead, Write};

use super::ReadError;
use super::text::{
    LineReader, Tokens, capped_capacity, parse_count, parse_f64, parse_i64, push_fan, show,
};
use crate::TriangleSoup;

/// Shortest possible vertex line (`0 0 0\n`) and face line (`3 0 0 0\n`), for count checks.
const MIN_VERTEX_BYTES: u64 = 6;
const MIN_FACE_BYTES: u64 = 8;

/// Reads an OFF mesh from any buffered reader.
///
/// Returns `#V` positions in file order and the fan triangulation of the `#F` faces in file
/// order (so a triangle-only file keeps its face numbering, as PSB `.seg` files need).
///
/// # Errors
/// [`ReadError::Header`] for a bad magic or count line, [`ReadError::Truncated`] when the data
/// ends early, [`ReadError::Syntax`] for non-numeric or missing values,
/// [`ReadError::NonFinite`], [`ReadError::BadFace`] for faces with fewer than 3 vertices,
/// [`ReadError::IndexOutOfRange`] and [`ReadError::CountTooLarge`] (counts beyond `u32`).
pub fn read_off<R: BufRead>(reader: R) -> Result<TriangleSoup, ReadError> {
    read_off_sized(reader, None).map(|(soup, _)| soup)
}

/// [`read_off`] knowing that the input holds `size` bytes, so lying counts fail before reading;
/// with the number of faces before triangulation.
pub(crate) fn read_off_sized<R: BufRead>(
    reader: R,
    size: Option<u64>,
) -> Result<(TriangleSoup, usize), ReadError> {
    let mut r = LineReader::new(reader);
    let (n_vertices, n_faces) = read_header(&mut r)?;
    check_counts(
        n_vertices,
        n_faces,
        size.map(|s| s.saturating_sub(r.consumed())),
    )?;
    let remaining = size.map(|s| s.saturating_sub(r.consumed()));

    let mut positions =
        Vec::with_capacity(capped_capacity(n_vertices, MIN_VERTEX_BYTES, remaining));
    for vertex in 0..n_vertices {
        let Some((line, text)) = r.next_data_line(b'#')? else {
            return Err(truncated("vertices", n_vertices, vertex));
        };
        let mut tokens = Tokens::new(text);
        let mut p = [0.0; 3];
        for (axis, c) in p.iter_mut().enumerate() {
            let token = tokens.next().ok_or_else(|| ReadError::Syntax {
                line,
                message: format!("vertex {vertex} has {axis} coordinates, needs 3"),
            })?;
            *c = parse_f64(token, line, "a vertex coordinate")?;
        }
        if !p.iter().all(|c| c.is_finite()) {
            return Err(ReadError::NonFinite {
                vertex: vertex as usize,
                line: Some(line),
            });
        }
        positions.push(p);
    }

    let mut triangles = Vec::with_capacity(capped_capacity(n_faces, MIN_FACE_BYTES, remaining));
    let mut polygon: Vec<u32> = Vec::new();
    for face in 0..n_faces {
        let Some((line, text)) = r.next_data_line(b'#')? else {
            return Err(truncated("faces", n_faces, face));
        };
        let face = face as usize;
        let mut tokens = Tokens::new(text);
        // A data line always has a token, so the arity exists.
        let arity_token = tokens.next().unwrap_or_default();
        let arity = parse_i64(arity_token, line, "the vertex count of a face")?;
        if arity < 3 {
            return Err(ReadError::BadFace {
                face,
                arity: arity.max(0) as usize,
                line: Some(line),
            });
        }
        polygon.clear();
        for k in 0..arity {
            let token = tokens.next().ok_or_else(|| ReadError::Syntax {
                line,
                message: format!("face {face} declares {arity} vertices but lists {k}"),
            })?;
            let index = parse_i64(token, line, "a vertex index")?;
            if index < 0 || index as u64 >= n_vertices {
                return Err(ReadError::IndexOutOfRange {
                    face,
                    index,
                    n_vertices: n_vertices as usize,
                    line: Some(line),
                });
            }
            polygon.push(index as u32);
        }
        push_fan(&polygon, &mut triangles);
    }
    Ok((TriangleSoup::new(positions, triangles), n_faces as usize))
}

/// Reads the magic (optional) and the count line; returns `(#V, #F)`.
fn read_header<R: BufRead>(r: &mut LineReader<R>) -> Result<(u64, u64), ReadError> {
    let Some((line, text)) = r.next_data_line(b'#')? else {
        return Err(ReadError::Header {
            line: r.line().max(1),
            message: "empty file (expected \"OFF\" and a count line)".into(),
        });
    };
    let mut tokens = Tokens::new(text);
    let first = tokens.next().unwrap_or_default();
    let mut counts: Vec<Vec<u8>> = Vec::new();
    // No magic: the first line is the count line. A digit followed by letters is a magic
    // with a dimension prefix (`4OFF`, `4nOFF`), not a count.
    if first.iter().all(u8::is_ascii_digit) && !first.is_empty() {
        counts.push(first.to_vec());
    } else {
        check_magic(first, line)?;
    }
    counts.extend(tokens.map(<[u8]>::to_vec));
    let mut count_line = line;
    if counts.is_empty() {
        let Some((line, text)) = r.next_data_line(b'#')? else {
            return Err(ReadError::Header {
                line: r.line(),
                message: "file ends before the count line \"nV nF nE\"".into(),
            });
        };
        count_line = line;
        counts.extend(Tokens::new(text).map(<[u8]>::to_vec));
    }
    if counts.len() < 2 {
        return Err(ReadError::Header {
            line: count_line,
            message: "count line needs at least \"nV nF\"".into(),
        });
    }
    let n_vertices = parse_count(&counts[0], count_line, "vertices")?;
    let n_faces = parse_count(&counts[1], count_line, "faces")?;
    if let Some(edges) = counts.get(2) {
        // Validated only for syntax: PSB files store 3F/2 here, Geomview ignores it.
        parse_count(edges, count_line, "edges")?;
    }
    Ok((n_vertices, n_faces))
}

/// Accepts `[ST][C][N]OFF` and rejects the other-dimension and binary variants by name.
fn check_magic(token: &[u8], line: usize) -> Result<(), ReadError> {
    let bad = |message: String| Err(ReadError::Header { line, message });
    let Some(prefix) = token.strip_suffix(b"OFF") else {
        return bad(format!("expected \"OFF\", found {:?}", show(token)));
    };
    let mut rest = prefix;
    for tag in [&b"ST"[..], b"C", b"N"] {
        rest = rest.strip_prefix(tag).unwrap_or(rest);
    }
    if rest.is_empty() {
        Ok(())
    } else if rest.contains(&b'4') || rest.contains(&b'n') {
        bad(format!(
            "{:?}: only 3-dimensional OFF is supported",
            show(token)
        ))
    } else {
        bad(format!("unknown OFF variant {:?}", show(token)))
    }
}

/// Rejects counts that cannot be `u32`-indexed or cannot fit in the remaining bytes.
fn check_counts(n_vertices: u64, n_faces: u64, remaining: Option<u64>) -> Result<(), ReadError> {
    let limit = u64::from(u32::MAX);
    for (what, count) in [("vertices", n_vertices), ("faces", n_faces)] {
        if count > limit {
            return Err(ReadError::CountTooLarge {
                what: what.into(),
                count,
                max: limit,
            });
        }
    }
    if let Some(remaining) = remaining {
        // The last line may lack its newline, hence the one spare byte.
        let available = remaining + 1;
        let vertex_bytes = n_vertices * MIN_VERTEX_BYTES;
        if vertex_bytes > available {
            return Err(ReadError::CountTooLarge {
                what: "vertices".into(),
                count: n_vertices,
                max: available / MIN_VERTEX_BYTES,
            });
        }
        if n_faces * MIN_FACE_BYTES > available - vertex_bytes {
            return Err(ReadError::CountTooLarge {
                what: "faces".into(),
                count: n_faces,
                max: (available - vertex_bytes) / MIN_FACE_BYTES,
            });
        }
    }
    Ok(())
}

fn truncated(what: &str, expected: u64, found: u64) -> ReadError {
    ReadError::Truncated {
        what: what.into(),
        expected,
        found,
        offset: None,
    }
}

/// Writes `OFF`, the count line `#V #F 0`, the positions (shortest round-trip decimal form,
/// so reading gives back the same `f64`) and `3 a b c` face lines with 0-based indices.
///
/// # Errors
/// Whatever the writer reports.
pub fn write_off<W: Write>(mut writer: W, soup: &TriangleSoup) -> std::io::Result<()> {
    writeln!(writer, "OFF")?;
    writeln!(
        writer,
        "{} {} 0",
        soup.positions.len(),
        soup.triangles.len()
    )?;
    for [x, y, z] in &soup.positions {
        writeln!(writer, "{x} {y} {z}")?;
    }
    for [a, b, c] in &soup.triangles {
        writeln!(writer, "3 {a} {b} {c}")?;
    }
    writer.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_on_the_magic_line_and_colour_columns() {
        let text = "COFF 4 1 0\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n1 1 0 1 0 0 1\n0 1 0 1 0 0 1\n4 0 1 2 3 255 0 0\n";
        let soup = read_off(text.as_bytes()).unwrap();
        assert_eq!(soup.positions.len(), 4);
        assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn magic_variants() {
        assert!(check_magic(b"OFF", 1).is_ok());
        assert!(check_magic(b"STCNOFF", 1).is_ok());
        assert!(check_magic(b"4OFF", 1).is_err());
        assert!(check_magic(b"nOFF", 1).is_err());
        assert!(check_magic(b"PLY", 1).is_err());
    }

    #[test]
    fn lying_counts_fail_before_reading_when_the_size_is_known() {
        let text = "OFF\n2000000000 1 0\n0 0 0\n";
        let err = read_off_sized(text.as_bytes(), Some(text.len() as u64)).unwrap_err();
        assert!(matches!(
            err,
            ReadError::CountTooLarge {
                count: 2_000_000_000,
                ..
            }
        ));
    }
}
