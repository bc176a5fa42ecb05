//! Binary STL output: an 80-byte header, the triangle count, then per triangle its unit
//! normal, three corners (all `f32`, little-endian) and a zero attribute word.

use std::io::{self, Write};

use crate::TriangleSoup;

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
