//! Binary little-endian PLY writer with optional colours and face labels.
//!
//! Layout (the one MeshLab and Blender import, colours as `uchar red green blue`):
//! ```text
//! ply
//! format binary_little_endian 1.0
//! element vertex N
//! property float x / y / z
//! [property float nx / ny / nz]
//! [property float s / t]
//! [property uchar red / green / blue]
//! [property int vertex_id]
//! element face M
//! property list uchar int vertex_indices
//! [property uchar red / green / blue]
//! [property int label]
//! [property int face_id]
//! end_header
//! ```
//! Positions are stored as `float` (f32), which is what both programs expect; this rounds
//! them to about 7 significant digits. Use OFF or OBJ for exact `f64` round trips.

use std::io::{self, Write};

use crate::TriangleSoup;

/// Optional per-element data for [`write_ply`]. Each array, when given, has one entry per
/// vertex (`#V`) or per face (`#F`) of the soup.
///
/// `Default` writes positions and faces only.
#[derive(Clone, Copy, Debug, Default)]
#[non_exhaustive]
pub struct PlyOptions<'a> {
    /// `#V` RGB colours, written as `uchar red green blue` vertex properties.
    pub vertex_colors: Option<&'a [[u8; 3]]>,
    /// `#V` normals, written as `float nx ny nz` vertex properties.
    pub vertex_normals: Option<&'a [[f64; 3]]>,
    /// `#V` texture coordinates, written as `float s t` vertex properties.
    pub vertex_uvs: Option<&'a [[f64; 2]]>,
    /// `#V` indices of each vertex in the mesh it came from, written as an `int vertex_id`
    /// vertex property (for vertices split at texture seams); values above `i32::MAX` are
    /// rejected.
    pub vertex_ids: Option<&'a [u32]>,
    /// `#F` RGB colours, written as `uchar red green blue` face properties.
    pub face_colors: Option<&'a [[u8; 3]]>,
    /// `#F` labels (e.g. segment ids), written as an `int label` face property; values above
    /// `i32::MAX` are rejected.
    pub face_labels: Option<&'a [u32]>,
    /// `#F` indices of each face in the mesh it was cut from, written as an `int face_id` face
    /// property (the way back from a part to the input); values above `i32::MAX` are rejected.
    pub face_ids: Option<&'a [u32]>,
}

impl<'a> PlyOptions<'a> {
    /// Sets [`PlyOptions::vertex_colors`].
    #[must_use]
    pub fn with_vertex_colors(mut self, colors: &'a [[u8; 3]]) -> Self {
        self.vertex_colors = Some(colors);
        self
    }

    /// Sets [`PlyOptions::vertex_normals`].
    #[must_use]
    pub fn with_vertex_normals(mut self, normals: &'a [[f64; 3]]) -> Self {
        self.vertex_normals = Some(normals);
        self
    }

    /// Sets [`PlyOptions::vertex_uvs`].
    #[must_use]
    pub fn with_vertex_uvs(mut self, uvs: &'a [[f64; 2]]) -> Self {
        self.vertex_uvs = Some(uvs);
        self
    }

    /// Sets [`PlyOptions::vertex_ids`].
    #[must_use]
    pub fn with_vertex_ids(mut self, ids: &'a [u32]) -> Self {
        self.vertex_ids = Some(ids);
        self
    }

    /// Sets [`PlyOptions::face_colors`].
    #[must_use]
    pub fn with_face_colors(mut self, colors: &'a [[u8; 3]]) -> Self {
        self.face_colors = Some(colors);
        self
    }

    /// Sets [`PlyOptions::face_labels`].
    #[must_use]
    pub fn with_face_labels(mut self, labels: &'a [u32]) -> Self {
        self.face_labels = Some(labels);
        self
    }

    /// Sets [`PlyOptions::face_ids`].
    #[must_use]
    pub fn with_face_ids(mut self, ids: &'a [u32]) -> Self {
        self.face_ids = Some(ids);
        self
    }

    /// Checks the array lengths against the soup; the message names the array.
    fn check(&self, soup: &TriangleSoup) -> io::Result<()> {
        let check = |what: &str, len: Option<usize>, expected: usize| match len {
            Some(len) if len != expected => Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{what} has {len} entries but the mesh has {expected}"),
            )),
            _ => Ok(()),
        };
        let (nv, nf) = (soup.positions.len(), soup.triangles.len());
        check("vertex_colors", self.vertex_colors.map(<[_]>::len), nv)?;
        check("vertex_normals", self.vertex_normals.map(<[_]>::len), nv)?;
        check("vertex_uvs", self.vertex_uvs.map(<[_]>::len), nv)?;
        check("vertex_ids", self.vertex_ids.map(<[_]>::len), nv)?;
        check("face_colors", self.face_colors.map(<[_]>::len), nf)?;
        check("face_labels", self.face_labels.map(<[_]>::len), nf)?;
        check("face_ids", self.face_ids.map(<[_]>::len), nf)?;
        for (what, values) in [
            ("face_labels", self.face_labels),
            ("face_ids", self.face_ids),
        ] {
            if let Some(f) = values.and_then(|l| l.iter().position(|&x| x > i32::MAX as u32)) {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!("{what}[{f}] does not fit the PLY int property"),
                ));
            }
        }
        // Positions are written as f32 (what MeshLab and Blender read); a finite f64 beyond the
        // f32 range would become inf and the file could not be read back, so refuse it here.
        if let Some(v) = soup
            .positions
            .iter()
            .position(|p| p.iter().any(|&c| !(c as f32).is_finite()))
        {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("vertex {v} has a coordinate outside the f32 range of binary PLY"),
            ));
        }
        Ok(())
    }
}

/// Writes `soup` as binary little-endian PLY with the optional data in `options`.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] when an array in `options` does not have one entry per
/// vertex or face (checked before anything is written), otherwise whatever the writer reports.
pub fn write_ply<W: Write>(
    mut writer: W,
    soup: &TriangleSoup,
    options: &PlyOptions<'_>,
) -> io::Result<()> {
    options.check(soup)?;
    let mut header = String::from("ply\nformat binary_little_endian 1.0\n");
    header.push_str("comment written by imseg-halfedge\n");
    header.push_str(&format!("element vertex {}\n", soup.positions.len()));
    header.push_str("property float x\nproperty float y\nproperty float z\n");
    let rgb = "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if options.vertex_normals.is_some() {
        header.push_str("property float nx\nproperty float ny\nproperty float nz\n");
    }
    if options.vertex_uvs.is_some() {
        header.push_str("property float s\nproperty float t\n");
    }
    if options.vertex_colors.is_some() {
        header.push_str(rgb);
    }
    if options.vertex_ids.is_some() {
        header.push_str("property int vertex_id\n");
    }
    header.push_str(&format!("element face {}\n", soup.triangles.len()));
    header.push_str("property list uchar int vertex_indices\n");
    if options.face_colors.is_some() {
        header.push_str(rgb);
    }
    if options.face_labels.is_some() {
        header.push_str("property int label\n");
    }
    if options.face_ids.is_some() {
        header.push_str("property int face_id\n");
    }
    header.push_str("end_header\n");
    writer.write_all(header.as_bytes())?;

    // Records are assembled in a small buffer so the writer sees few large writes.
    let mut record = Vec::with_capacity(64);
    for (v, p) in soup.positions.iter().enumerate() {
        record.clear();
        for c in p {
            record.extend_from_slice(&(*c as f32).to_le_bytes());
        }
        if let Some(normals) = options.vertex_normals {
            for c in normals[v] {
                record.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        if let Some(uvs) = options.vertex_uvs {
            for c in uvs[v] {
                record.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        if let Some(colors) = options.vertex_colors {
            record.extend_from_slice(&colors[v]);
        }
        if let Some(ids) = options.vertex_ids {
            record.extend_from_slice(&(ids[v] as i32).to_le_bytes());
        }
        writer.write_all(&record)?;
    }
    for (f, t) in soup.triangles.iter().enumerate() {
        record.clear();
        record.push(3);
        for &i in t {
            // Indices beyond i32 cannot be expressed in the `int` list; a soup that large
            // (2^31 vertices) does not fit this layout.
            let i = i32::try_from(i).map_err(|_| {
                io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!("vertex index {i} in face {f} does not fit the PLY int list"),
                )
            })?;
            record.extend_from_slice(&i.to_le_bytes());
        }
        if let Some(colors) = options.face_colors {
            record.extend_from_slice(&colors[f]);
        }
        if let Some(labels) = options.face_labels {
            record.extend_from_slice(&(labels[f] as i32).to_le_bytes());
        }
        if let Some(ids) = options.face_ids {
            record.extend_from_slice(&(ids[f] as i32).to_le_bytes());
        }
        writer.write_all(&record)?;
    }
    writer.flush()
}
