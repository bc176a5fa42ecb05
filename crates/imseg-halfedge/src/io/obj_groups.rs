//! One OBJ with a group per label (`g segment_<label>`): what Blender and MeshLab import as
//! separate objects.

use std::io::{self, Write};

use crate::TriangleSoup;

/// Writes `soup` as OBJ with every vertex once and the faces grouped by label, one
/// `g segment_<label>` per distinct label in increasing order (faces in file order within a
/// group). Coordinates are written in full (`{:?}` of `f64`), so they read back exactly.
///
/// # Errors
/// The writer's errors; `InvalidInput` when `face_labels` does not have one label per face.
pub fn write_obj_groups<W: Write>(
    mut writer: W,
    soup: &TriangleSoup,
    face_labels: &[u32],
) -> io::Result<()> {
    if face_labels.len() != soup.triangles.len() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "{} labels for {} faces",
                face_labels.len(),
                soup.triangles.len()
            ),
        ));
    }
    writeln!(
        writer,
        "# {} vertices, {} triangles in groups segment_<label>, written by imseg",
        soup.positions.len(),
        soup.triangles.len()
    )?;
    for p in &soup.positions {
        writeln!(writer, "v {:?} {:?} {:?}", p[0], p[1], p[2])?;
    }
    let mut order: Vec<u32> = (0..soup.triangles.len() as u32).collect();
    order.sort_by_key(|&f| (face_labels[f as usize], f));
    let mut current = None;
    for f in order {
        let l = face_labels[f as usize];
        if current != Some(l) {
            writeln!(writer, "g segment_{l}")?;
            current = Some(l);
        }
        let [a, b, c] = soup.triangles[f as usize];
        writeln!(writer, "f {} {} {}", a + 1, b + 1, c + 1)?;
    }
    writer.flush()
}
