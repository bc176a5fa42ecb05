//! STL: binary (an 80-byte header, the triangle count, then per triangle its normal, three
//! corners, all `f32` little-endian, and a 2-byte attribute word) and ASCII (`solid`,
//! `facet normal`, `outer loop`, three `vertex x y z`, `endloop`, `endfacet`, `endsolid`).
//!
//! STL shares no vertices: every triangle has three of its own. Welding them by position is
//! cleaning's job (`CleanConfig::weld_exact`; the command line welds STL always).

use std::io::{self, BufRead, Write};

use super::ReadError;
use super::text::{LineReader, Tokens, parse_f64};
use crate::TriangleSoup;

/// Reads a binary or ASCII STL. `size`, when known, tells binary from ASCII exactly
/// (`84 + 50 · count` bytes); otherwise a file that starts with `solid` and has a `facet` in
/// its first line or the next is ASCII (binary headers sometimes start with `solid` too).
///
/// # Errors
/// [`ReadError::Truncated`] (binary, with the byte offset), [`ReadError::CountTooLarge`] for a
/// binary count the data cannot hold, [`ReadError::Syntax`] (ASCII, with the line),
/// [`ReadError::NonFinite`].
pub(crate) fn read_stl_sized<R: BufRead>(
    mut reader: R,
    size: Option<u64>,
) -> Result<(TriangleSoup, usize), ReadError> {
    let head = reader.fill_buf()?;
    let looks_ascii = head.starts_with(b"solid")
        && head
            .windows(5)
            .take(512)
            .any(|w| w == b"facet" || w == b"FACET");
    let binary_by_size = size.is_some_and(|s| {
        s >= 84 && head.len() >= 84 && {
            let count = u32::from_le_bytes([head[80], head[81], head[82], head[83]]);
            s == 84 + 50 * u64::from(count)
        }
    });
    if looks_ascii && !binary_by_size {
        read_ascii(reader)
    } else {
        read_binary(reader, size)
    }
}

fn read_binary<R: BufRead>(
    mut r: R,
    size: Option<u64>,
) -> Result<(TriangleSoup, usize), ReadError> {
    let mut header = [0u8; 84];
    r.read_exact(&mut header)
        .map_err(|e| truncated(e, 0, 0, 0))?;
    let count = u64::from(u32::from_le_bytes([
        header[80], header[81], header[82], header[83],
    ]));
    if let Some(s) = size {
        let max = s.saturating_sub(84) / 50;
        if count > max {
            return Err(ReadError::CountTooLarge {
                what: "triangles".into(),
                count,
                max,
            });
        }
    }
    if count * 3 > u64::from(u32::MAX) {
        return Err(ReadError::CountTooLarge {
            what: "triangles".into(),
            count,
            max: u64::from(u32::MAX) / 3,
        });
    }
    // Capacity capped when the size is unknown: the data runs out first.
    let cap = if size.is_some() {
        count
    } else {
        count.min(1 << 16)
    } as usize;
    let mut positions = Vec::with_capacity(3 * cap);
    let mut triangles = Vec::with_capacity(cap);
    let mut record = [0u8; 50];
    for t in 0..count {
        r.read_exact(&mut record)
            .map_err(|e| truncated(e, count, t, 84 + 50 * t))?;
        let base = positions.len() as u32;
        for c in 0..3 {
            let at = 12 + 12 * c;
            let p = [0, 1, 2].map(|k| {
                let b = &record[at + 4 * k..at + 4 * k + 4];
                f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            });
            if !p.iter().all(|x| x.is_finite()) {
                return Err(ReadError::NonFinite {
                    vertex: positions.len(),
                    line: None,
                });
            }
            positions.push(p);
        }
        triangles.push([base, base + 1, base + 2]);
    }
    Ok((TriangleSoup::new(positions, triangles), count as usize))
}

fn truncated(e: io::Error, expected: u64, found: u64, offset: u64) -> ReadError {
    if e.kind() == io::ErrorKind::UnexpectedEof {
        ReadError::Truncated {
            what: "triangles".into(),
            expected,
            found,
            offset: Some(offset),
        }
    } else {
        ReadError::Io { error: e }
    }
}

fn read_ascii<R: BufRead>(reader: R) -> Result<(TriangleSoup, usize), ReadError> {
    let mut r = LineReader::new(reader);
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut triangles = Vec::new();
    let mut corners = 0usize;
    while let Some((line, text)) = r.next_data_line(b'\0')? {
        let mut tokens = Tokens::new(text);
        let word = tokens.next().unwrap_or_default().to_ascii_lowercase();
        match word.as_slice() {
            b"vertex" => {
                let mut p = [0.0; 3];
                for c in &mut p {
                    let t = tokens.next().ok_or_else(|| ReadError::Syntax {
                        line,
                        message: "a vertex needs 3 coordinates".into(),
                    })?;
                    *c = parse_f64(t, line, "a vertex coordinate")?;
                }
                if !p.iter().all(|x| x.is_finite()) {
                    return Err(ReadError::NonFinite {
                        vertex: positions.len(),
                        line: Some(line),
                    });
                }
                positions.push(p);
                corners += 1;
            }
            b"endloop" => {
                if corners != 3 {
                    return Err(ReadError::BadFace {
                        face: triangles.len(),
                        arity: corners,
                        line: Some(line),
                    });
                }
                let base = (positions.len() - 3) as u32;
                triangles.push([base, base + 1, base + 2]);
                corners = 0;
            }
            b"outer" => corners = 0,
            _ => {}
        }
    }
    let n = triangles.len();
    Ok((TriangleSoup::new(positions, triangles), n))
}

/// Writes `soup` as binary STL. Coordinates are rounded to `f32`; a degenerate triangle gets
/// the zero normal (readers recompute normals from the corners anyway).
///
/// # Errors
/// The writer's errors; `InvalidInput` when a coordinate is outside the `f32` range, a face
/// indexes a missing vertex, or there are more than `u32::MAX` triangles.
pub fn write_stl<W: Write>(mut writer: W, soup: &TriangleSoup) -> io::Result<()> {
    let invalid = |m: String| io::Error::new(io::ErrorKind::InvalidInput, m);
    let count = u32::try_from(soup.triangles.len())
        .map_err(|_| invalid("more than u32::MAX triangles for STL".into()))?;
    if let Some(v) = soup.positions.iter().position(|p| {
        p.iter()
            .any(|x| !x.is_finite() || x.abs() > f64::from(f32::MAX))
    }) {
        return Err(invalid(format!(
            "vertex {v} has a coordinate outside the f32 range of STL"
        )));
    }
    let mut header = [b' '; 80];
    let text = b"binary STL written by imseg";
    header[..text.len()].copy_from_slice(text);
    writer.write_all(&header)?;
    writer.write_all(&count.to_le_bytes())?;
    let mut record = [0u8; 50];
    for (f, t) in soup.triangles.iter().enumerate() {
        let mut corners = [[0.0f64; 3]; 3];
        for (c, &v) in corners.iter_mut().zip(t) {
            *c = *soup
                .positions
                .get(v as usize)
                .ok_or_else(|| invalid(format!("face {f} indexes missing vertex {v}")))?;
        }
        let n = crate::geometry::face_normal(&soup.positions, t);
        let values = n.iter().chain(corners.iter().flatten());
        for (chunk, &x) in record[..48].chunks_exact_mut(4).zip(values) {
            chunk.copy_from_slice(&(x as f32).to_le_bytes());
        }
        writer.write_all(&record)?;
    }
    writer.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_and_ascii_read_back() {
        let soup = TriangleSoup::new(
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            vec![[0, 1, 2], [0, 3, 1]],
        );
        let mut out = Vec::new();
        write_stl(&mut out, &soup).unwrap();
        let (back, n) = read_stl_sized(out.as_slice(), Some(out.len() as u64)).unwrap();
        assert_eq!(n, 2);
        let corners = |s: &TriangleSoup| -> Vec<[[f64; 3]; 3]> {
            s.triangles
                .iter()
                .map(|t| t.map(|v| s.positions[v as usize]))
                .collect()
        };
        assert_eq!(corners(&back), corners(&soup));
        // A lying count is refused before reading.
        let mut lie = out.clone();
        lie[80] = 99;
        assert!(matches!(
            read_stl_sized(lie.as_slice(), Some(lie.len() as u64)),
            Err(ReadError::CountTooLarge { .. })
        ));
        assert!(matches!(
            read_stl_sized(&out[..120], None),
            Err(ReadError::Truncated { found: 0, .. })
        ));
        let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        let (a, n) = read_stl_sized(ascii.as_bytes(), None).unwrap();
        assert_eq!((n, a.positions.len()), (1, 3));
        let bad = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n";
        assert!(matches!(
            read_stl_sized(bad.as_bytes(), None),
            Err(ReadError::BadFace { arity: 2, .. })
        ));
    }

    #[test]
    fn layout_and_values() {
        let soup = TriangleSoup::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        );
        let mut out = Vec::new();
        write_stl(&mut out, &soup).unwrap();
        assert_eq!(out.len(), 80 + 4 + 50);
        assert_eq!(&out[80..84], &1u32.to_le_bytes());
        let f = |i: usize| f32::from_le_bytes(out[84 + 4 * i..88 + 4 * i].try_into().unwrap());
        // Normal +z, then the corners.
        assert_eq!([f(0), f(1), f(2)], [0.0, 0.0, 1.0]);
        assert_eq!(
            [f(3), f(4), f(5), f(6), f(7), f(8)],
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
        );
        assert_eq!(&out[132..134], &[0, 0]);
        let far = TriangleSoup::new(vec![[1e300, 0.0, 0.0]; 3], vec![[0, 1, 2]]);
        assert!(write_stl(Vec::new(), &far).is_err());
    }
}
