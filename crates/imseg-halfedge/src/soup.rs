//! Triangle soups: positions and index triples as they come out of a file.

/// An indexed triangle list as read from a file, before any cleaning.
///
/// Positions are `f64` in the file's own units. Triangles index into `positions`; nothing is
/// guaranteed about them (indices may be out of range, repeated or duplicated), which is what
/// [`crate::clean()`] is for. Faces keep the order of the file, so per-face labels (PSB `.seg`
/// files) line up with face numbers in the input.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleSoup {
    /// Vertex positions, `#V` entries of `[x, y, z]`.
    pub positions: Vec<[f64; 3]>,
    /// Triangles, `#F` entries of three 0-based vertex indices, counter-clockwise seen from
    /// outside when the file is consistently oriented.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleSoup {
    /// Makes a soup from positions and triangles.
    #[must_use]
    pub fn new(positions: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Self {
        Self {
            positions,
            triangles,
        }
    }

    /// Number of vertices (`#V`).
    #[must_use]
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles (`#F`).
    #[must_use]
    pub fn n_faces(&self) -> usize {
        self.triangles.len()
    }
}
