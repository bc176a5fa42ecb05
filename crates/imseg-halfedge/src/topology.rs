//! Face connectivity of a triangle list: the faces around each edge, the faces across each
//! face's edges, the faces around each vertex, and the connected components.
//!
//! The functions take any triangle list (indices need not be dense, faces may be non-manifold);
//! a [`crate::ManifoldMesh`] builds each of them once, on first use, and keeps it. Edges are
//! found by sorting the 3·#F keys `(min(a, b), max(a, b))`; no hash map is involved, so nothing
//! depends on hash iteration order.

use rayon::iter::ParallelIterator;
use rayon::slice::ParallelSliceMut;

use crate::union_find::UnionFind;

/// Face adjacency through shared edges, in CSR form: the neighbours of face f are
/// `nbr[start[f]..start[f+1]]`, one entry per shared edge (so a pair sharing two edges appears
/// twice), in ascending edge-key order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FaceAdjacency {
    /// CSR offsets, `#F + 1` entries.
    pub start: Vec<usize>,
    /// Neighbouring faces.
    pub nbr: Vec<u32>,
}

impl FaceAdjacency {
    /// The faces across the edges of face `f`.
    #[must_use]
    pub fn of(&self, f: usize) -> &[u32] {
        &self.nbr[self.start[f]..self.start[f + 1]]
    }
}

/// The sorted list of `(edge key, face)` for every face corner; groups of equal keys are the
/// faces around one edge. Keys are `(min, max)` vertex pairs packed into a u64.
///
/// A counting sort by the smaller vertex, then a sort of each vertex's few entries (in
/// parallel): the same list as one comparison sort of all 3·#F entries, in O(#F) for bounded
/// valence (that sort was most of the face topology's 0.4 s at a million vertices).
#[must_use]
pub fn sorted_edge_faces(triangles: &[[u32; 3]]) -> Vec<(u64, u32)> {
    let n_v = vertex_bound(triangles);
    let lo_of = |t: &[u32; 3], i: usize| t[i].min(t[(i + 1) % 3]) as usize;
    let mut start = vec![0usize; n_v + 1];
    for t in triangles {
        for i in 0..3 {
            if t[i] != t[(i + 1) % 3] {
                start[lo_of(t, i) + 1] += 1;
            }
        }
    }
    for v in 0..n_v {
        start[v + 1] += start[v];
    }
    let mut fill = start;
    let mut e = vec![(0u64, 0u32); fill[n_v]];
    for (f, t) in triangles.iter().enumerate() {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            if a == b {
                continue; // a degenerate corner is no edge
            }
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            let slot = &mut fill[lo as usize];
            e[*slot] = (((lo as u64) << 32) | hi as u64, f as u32);
            *slot += 1;
        }
    }
    // Entries are distinct tuples, so the order does not depend on the thread count.
    e.par_chunk_by_mut(|x, y| x.0 >> 32 == y.0 >> 32)
        .for_each(|run| run.sort_unstable());
    e
}

/// One more than the largest vertex index (0 without faces): the size of a per-vertex table.
fn vertex_bound(triangles: &[[u32; 3]]) -> usize {
    triangles
        .iter()
        .flatten()
        .map(|&v| v as usize + 1)
        .max()
        .unwrap_or(0)
}

/// Calls `visit(key, group)` for every run of faces sharing one edge key (runs of length >= 1)
/// of a [`sorted_edge_faces`] list.
pub fn for_each_edge_group(edges: &[(u64, u32)], mut visit: impl FnMut(u64, &[(u64, u32)])) {
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j].0 == edges[i].0 {
            j += 1;
        }
        visit(edges[i].0, &edges[i..j]);
        i = j;
    }
}

/// The faces across each face's edges (a non-manifold edge makes all its faces pairwise
/// adjacent), from [`sorted_edge_faces`].
#[must_use]
pub fn face_adjacency(triangles: &[[u32; 3]]) -> FaceAdjacency {
    let n_f = triangles.len();
    let edges = sorted_edge_faces(triangles);
    // Counting sort by face instead of sorting the 2·#E (face, neighbour) pairs: count, fill
    // in edge order, then sort each face's few neighbours, which gives the same lists.
    let mut start = vec![0usize; n_f + 1];
    let each_pair = |g: &[(u64, u32)], visit: &mut dyn FnMut(u32, u32)| {
        for x in 0..g.len() {
            for y in x + 1..g.len() {
                let (f, h) = (g[x].1, g[y].1);
                if f != h {
                    visit(f, h);
                    visit(h, f);
                }
            }
        }
    };
    for_each_edge_group(&edges, |_, g| {
        each_pair(g, &mut |f, _| start[f as usize + 1] += 1);
    });
    for f in 0..n_f {
        start[f + 1] += start[f];
    }
    let mut fill = start.clone();
    let mut nbr = vec![0u32; start[n_f]];
    for_each_edge_group(&edges, |_, g| {
        each_pair(g, &mut |f, h| {
            nbr[fill[f as usize]] = h;
            fill[f as usize] += 1;
        });
    });
    for f in 0..n_f {
        nbr[start[f]..start[f + 1]].sort_unstable();
    }
    FaceAdjacency { start, nbr }
}

/// Connected components of the mesh: faces sharing a vertex are in the same component (so two
/// parts touching at a single vertex are one component). Returns the component of each face,
/// numbered 0..n in order of their first face, and n. O(F α(F)).
///
/// # Panics
/// Never; vertex indices may be any u32 (the vertex table is sized by the largest index).
#[must_use]
pub fn face_components(triangles: &[[u32; 3]]) -> (Vec<u32>, usize) {
    let n_v = vertex_bound(triangles);
    let mut first_face = vec![u32::MAX; n_v];
    let mut uf = UnionFind::new(triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        for &v in t {
            let slot = &mut first_face[v as usize];
            if *slot == u32::MAX {
                *slot = f as u32;
            } else {
                uf.union(*slot, f as u32);
            }
        }
    }
    uf.compact()
}

/// The faces around each vertex, in CSR form: the faces of vertex v are
/// `faces[start[v]..start[v + 1]]`, ascending.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VertexFaces {
    /// CSR offsets, `n_vertices + 1` entries.
    pub start: Vec<usize>,
    /// Face indices.
    pub faces: Vec<u32>,
}

impl VertexFaces {
    /// The faces around vertex `v`, ascending.
    #[must_use]
    pub fn of(&self, v: usize) -> &[u32] {
        &self.faces[self.start[v]..self.start[v + 1]]
    }
}

/// The faces around each of `n_vertices` vertices (a counting sort: faces come out ascending).
/// Indices must be below `n_vertices`.
#[must_use]
pub fn vertex_faces(n_vertices: usize, triangles: &[[u32; 3]]) -> VertexFaces {
    let mut start = vec![0usize; n_vertices + 1];
    for t in triangles {
        for &v in t {
            start[v as usize + 1] += 1;
        }
    }
    for v in 0..n_vertices {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut faces = vec![0u32; start[n_vertices]];
    for (f, t) in triangles.iter().enumerate() {
        for &v in t {
            faces[fill[v as usize]] = f as u32;
            fill[v as usize] += 1;
        }
    }
    VertexFaces { start, faces }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles sharing edge (1, 2), and a third touching them at vertex 3 only.
    fn strip() -> Vec<[u32; 3]> {
        vec![[0, 1, 2], [2, 1, 3], [3, 4, 5]]
    }

    #[test]
    fn adjacency_is_through_edges_and_components_through_vertices() {
        let t = strip();
        let adj = face_adjacency(&t);
        assert_eq!(adj.of(0), &[1]);
        assert_eq!(adj.of(1), &[0]);
        assert!(adj.of(2).is_empty());
        assert_eq!(face_components(&t), (vec![0, 0, 0], 1));
        let edges = sorted_edge_faces(&t);
        let mut groups = Vec::new();
        for_each_edge_group(&edges, |key, g| groups.push((key, g.len())));
        assert_eq!(groups.len(), 8, "9 corners, one edge shared");
        assert!(groups.contains(&((1u64 << 32) | 2, 2)));
    }

    #[test]
    fn vertex_faces_lists_every_corner_in_face_order() {
        let vf = vertex_faces(6, &strip());
        assert_eq!(vf.of(1), &[0, 1]);
        assert_eq!(vf.of(3), &[1, 2]);
        assert_eq!(vf.of(5), &[2]);
        assert_eq!(vf.faces.len(), 9);
    }

    #[test]
    fn edge_faces_are_the_fully_sorted_list() {
        // Shared, non-manifold (three faces on 0-1), duplicate and degenerate faces, with
        // vertex ids that skip numbers.
        let mut triangles = vec![
            [0, 1, 2],
            [1, 0, 3],
            [0, 1, 7],
            [2, 1, 3],
            [3, 1, 2],
            [4, 4, 5],
            [9, 2, 0],
        ];
        let mut x = 12345u32;
        for _ in 0..300 {
            let mut t = [0u32; 3];
            for v in &mut t {
                x = x.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                *v = (x >> 16) % 40;
            }
            triangles.push(t);
        }
        let mut naive = Vec::new();
        for (f, t) in triangles.iter().enumerate() {
            for i in 0..3 {
                let (a, b) = (t[i], t[(i + 1) % 3]);
                if a != b {
                    let (lo, hi) = (a.min(b) as u64, a.max(b) as u64);
                    naive.push(((lo << 32) | hi, f as u32));
                }
            }
        }
        naive.sort_unstable();
        assert_eq!(sorted_edge_faces(&triangles), naive);
    }

    #[test]
    fn adjacency_counts_shared_edges() {
        // Two triangles sharing edge (1, 2), a third touching only at vertex 2.
        let t = [[0, 1, 2], [2, 1, 3], [2, 4, 5]];
        let a = face_adjacency(&t);
        assert_eq!(a.start, vec![0, 1, 2, 2]);
        assert_eq!(a.nbr, vec![1, 0]);
    }
}
