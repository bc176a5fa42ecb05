//! A labelled mesh cut into one mesh per label: each part keeps only the vertices it uses,
//! renumbered, with maps back to the faces and vertices of the mesh it came from.
//!
//! Vertices on a cut are copied into every part that uses them, so a part is closed wherever
//! the input was, except along the cut.

use crate::TriangleSoup;

/// One label's faces as a mesh of its own.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The label.
    pub label: u32,
    /// The part's mesh: the vertices its faces use, in order of first use.
    pub mesh: TriangleSoup,
    /// For each face of `mesh`, its index in the labelled mesh (ascending).
    pub face_origin: Vec<u32>,
    /// For each vertex of `mesh`, its index in the labelled mesh.
    pub vertex_origin: Vec<u32>,
}

/// What a part covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartStats {
    /// Faces.
    pub faces: usize,
    /// Vertices (cut vertices counted in every part that uses them).
    pub vertices: usize,
    /// Surface area.
    pub area: f64,
    /// Axis-aligned bounding box, minimum corner.
    pub min: [f64; 3],
    /// Axis-aligned bounding box, maximum corner.
    pub max: [f64; 3],
}

impl Part {
    /// The part's counts, area and bounding box.
    #[must_use]
    pub fn stats(&self) -> PartStats {
        let (min, max) = crate::geometry::bounding_box(&self.mesh.positions);
        PartStats {
            faces: self.mesh.triangles.len(),
            vertices: self.mesh.positions.len(),
            area: crate::geometry::surface_area(&self.mesh.positions, &self.mesh.triangles),
            min,
            max,
        }
    }
}

/// Cuts `soup` into one [`Part`] per distinct label of `face_labels`, in increasing label
/// order. Returns `None` when `face_labels` does not have one label per face or a face
/// indexes a missing vertex.
#[must_use]
pub fn split_parts(soup: &TriangleSoup, face_labels: &[u32]) -> Option<Vec<Part>> {
    let n_v = soup.positions.len();
    if face_labels.len() != soup.triangles.len()
        || soup.triangles.iter().flatten().any(|&v| v as usize >= n_v)
    {
        return None;
    }
    let mut labels: Vec<u32> = face_labels.to_vec();
    labels.sort_unstable();
    labels.dedup();
    // Faces grouped by label, in face order within each (a counting sort).
    let slot = |l: u32| labels.binary_search(&l).unwrap_or(0);
    let mut start = vec![0usize; labels.len() + 1];
    for &l in face_labels {
        start[slot(l) + 1] += 1;
    }
    for i in 0..labels.len() {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut order = vec![0u32; face_labels.len()];
    for (f, &l) in face_labels.iter().enumerate() {
        let s = slot(l);
        order[fill[s]] = f as u32;
        fill[s] += 1;
    }
    // One renumbering table, reset after each part, so the cost is O(F + V) overall.
    let mut local = vec![u32::MAX; n_v];
    let parts = labels
        .iter()
        .enumerate()
        .map(|(i, &label)| {
            let faces = &order[start[i]..start[i + 1]];
            let mut vertex_origin = Vec::new();
            let mut triangles = Vec::with_capacity(faces.len());
            for &f in faces {
                let t = soup.triangles[f as usize].map(|v| {
                    let slot = &mut local[v as usize];
                    if *slot == u32::MAX {
                        *slot = vertex_origin.len() as u32;
                        vertex_origin.push(v);
                    }
                    *slot
                });
                triangles.push(t);
            }
            for &v in &vertex_origin {
                local[v as usize] = u32::MAX;
            }
            let positions = vertex_origin
                .iter()
                .map(|&v| soup.positions[v as usize])
                .collect();
            Part {
                label,
                mesh: TriangleSoup::new(positions, triangles),
                face_origin: faces.to_vec(),
                vertex_origin,
            }
        })
        .collect();
    Some(parts)
}

/// One label per vertex from labels per face: the label most of the vertex's faces carry,
/// ties to the smallest; `None` for a vertex no face uses. Faces must index valid vertices.
#[must_use]
pub fn vertex_labels(
    n_vertices: usize,
    triangles: &[[u32; 3]],
    face_labels: &[u32],
) -> Vec<Option<u32>> {
    // (vertex, label) pairs sorted, then the longest run per vertex.
    let mut pairs: Vec<(u32, u32)> = triangles
        .iter()
        .zip(face_labels)
        .flat_map(|(t, &l)| t.iter().map(move |&v| (v, l)))
        .collect();
    pairs.sort_unstable();
    let mut out = vec![None; n_vertices];
    let mut best: Vec<usize> = vec![0; n_vertices];
    let mut i = 0;
    while i < pairs.len() {
        let j = i + pairs[i..].iter().take_while(|p| **p == pairs[i]).count();
        let (v, l) = pairs[i];
        // Runs of one vertex come in increasing label order: a tie keeps the smaller label.
        if j - i > best[v as usize] {
            best[v as usize] = j - i;
            out[v as usize] = Some(l);
        }
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_squares() -> TriangleSoup {
        // Two unit squares side by side sharing the edge x = 1.
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [2.0, 1.0, 0.0],
        ];
        let t = vec![[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]];
        TriangleSoup::new(p, t)
    }

    #[test]
    fn parts_copy_the_cut_and_map_back() {
        let soup = two_squares();
        let parts = split_parts(&soup, &[7, 7, 3, 3]).unwrap();
        assert_eq!(parts.len(), 2);
        let (a, b) = (&parts[0], &parts[1]);
        assert_eq!((a.label, b.label), (3, 7));
        assert_eq!(a.face_origin, vec![2, 3]);
        assert_eq!(b.face_origin, vec![0, 1]);
        // The shared edge (vertices 1 and 4) is in both parts.
        assert!(a.vertex_origin.contains(&1) && b.vertex_origin.contains(&1));
        assert_eq!(a.mesh.positions.len() + b.mesh.positions.len(), 8);
        // Every face maps back to its input corners and positions.
        for part in &parts {
            for (t, &f) in part.mesh.triangles.iter().zip(&part.face_origin) {
                let back = t.map(|v| part.vertex_origin[v as usize]);
                assert_eq!(back, soup.triangles[f as usize]);
                for (&v, &o) in t.iter().zip(&back) {
                    assert_eq!(part.mesh.positions[v as usize], soup.positions[o as usize]);
                }
            }
        }
        let s = a.stats();
        assert_eq!((s.faces, s.vertices), (2, 4));
        assert!((s.area - 1.0).abs() < 1e-12);
        assert_eq!((s.min, s.max), ([1.0, 0.0, 0.0], [2.0, 1.0, 0.0]));
    }

    #[test]
    fn a_single_face_part_and_bad_input() {
        let soup = two_squares();
        let parts = split_parts(&soup, &[0, 0, 0, 1]).unwrap();
        assert_eq!(parts[1].mesh.triangles, vec![[0, 1, 2]]);
        assert_eq!(parts[1].vertex_origin, vec![1, 5, 4]);
        assert!(split_parts(&soup, &[0, 0, 0]).is_none());
    }

    #[test]
    fn vertex_labels_take_the_majority_and_ties_go_low() {
        let soup = two_squares();
        let v = vertex_labels(7, &soup.triangles, &[5, 5, 2, 2]);
        // Vertex 1 has faces 0 (5), 2 (2), 3 (2): label 2. Vertex 4 has 0, 1 (5) and 3 (2): 5.
        assert_eq!(v[1], Some(2));
        assert_eq!(v[4], Some(5));
        assert_eq!(v[0], Some(5));
        assert_eq!(v[6], None);
        // A tie between labels 2 and 5 goes to 2.
        let tie = vertex_labels(6, &soup.triangles, &[5, 9, 2, 9]);
        assert_eq!(tie[0], Some(5)); // faces 0 (5) and 1 (9): tie, smaller
    }
}
