//! Input validation and the static vertex-to-face adjacency shared by the decimators and the
//! prolongation.
//!
//! The decimator needs an oriented 2-manifold, possibly with boundary: every oriented edge in
//! at most one triangle, every vertex a single fan of triangles, no isolated vertices. These
//! checks run per vertex over its incident triangles, so they cost `O(Σ deg²)` and parallelize.

use imseg_halfedge::{FaceId, VertexId};
use rayon::prelude::*;

use crate::DecimateError;

/// Vertex-to-face incidence in compressed rows, faces ascending: the mesh crate's.
pub(crate) use imseg_halfedge::topology::{VertexFaces, vertex_faces};

/// `t` rotated so that `v` comes first: `(v, next, prev)` in the triangle's orientation.
#[inline]
pub(crate) fn rotate_to(t: [u32; 3], v: u32) -> (u32, u32, u32) {
    if t[0] == v {
        (t[0], t[1], t[2])
    } else if t[1] == v {
        (t[1], t[2], t[0])
    } else {
        (t[2], t[0], t[1])
    }
}

/// A validated mesh: adjacency plus boundary information.
#[derive(Debug, Clone)]
pub(crate) struct Topology {
    pub(crate) vertex_faces: VertexFaces,
    /// Whether each vertex lies on a boundary loop.
    pub(crate) boundary_vertex: Vec<bool>,
    /// Boundary edges as `(a, b, face)`: oriented edge `a -> b` of `face` has no twin.
    pub(crate) boundary_edges: Vec<(u32, u32, u32)>,
}

/// Checks that `triangles` over `positions.len()` vertices form an oriented manifold without
/// isolated vertices and with finite positions, and returns its adjacency. The first error in
/// vertex (then face) order is reported, independently of the thread count.
pub(crate) fn validate(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
) -> Result<Topology, DecimateError> {
    let n = positions.len();
    if n == 0 || triangles.is_empty() {
        return Err(DecimateError::EmptyMesh {
            n_vertices: n,
            n_faces: triangles.len(),
        });
    }
    if triangles.len() >= u32::MAX as usize || n >= u32::MAX as usize {
        return Err(DecimateError::InvalidInput(format!(
            "{} vertices / {} faces exceed the u32 index range",
            n,
            triangles.len()
        )));
    }
    for (f, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            if t[k] as usize >= n {
                return Err(DecimateError::VertexOutOfRange {
                    face: FaceId::new(f),
                    vertex: VertexId(t[k]),
                    n_vertices: n,
                });
            }
            if t[k] == t[(k + 1) % 3] {
                return Err(DecimateError::DegenerateFace {
                    face: FaceId::new(f),
                    vertex: VertexId(t[k]),
                });
            }
        }
    }
    if let Some(v) = positions
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        return Err(DecimateError::NonFinitePosition {
            vertex: VertexId::new(v),
        });
    }
    let vertex_faces = vertex_faces(n, triangles);
    let per_vertex: Vec<Result<VertexFan, DecimateError>> = (0..n)
        .into_par_iter()
        .map(|v| check_vertex(v as u32, vertex_faces.of(v), triangles))
        .collect();
    let mut boundary_vertex = Vec::with_capacity(n);
    let mut boundary_edges = Vec::new();
    for r in per_vertex {
        let (is_boundary, edges) = r?;
        boundary_vertex.push(is_boundary);
        boundary_edges.extend(edges);
    }
    Ok(Topology {
        vertex_faces,
        boundary_vertex,
        boundary_edges,
    })
}

/// Whether a vertex is on the boundary, and its outgoing boundary edges `(v, next, face)`.
type VertexFan = (bool, Vec<(u32, u32, u32)>);

/// Checks the fan around `v`; returns whether `v` is a boundary vertex and its outgoing
/// boundary edges.
fn check_vertex(v: u32, faces: &[u32], triangles: &[[u32; 3]]) -> Result<VertexFan, DecimateError> {
    if faces.is_empty() {
        return Err(DecimateError::IsolatedVertex {
            vertex: VertexId(v),
        });
    }
    // The link of v: one directed edge next -> prev per face.
    let link: Vec<(u32, u32)> = faces
        .iter()
        .map(|&f| {
            let (_, next, prev) = rotate_to(triangles[f as usize], v);
            (next, prev)
        })
        .collect();
    for i in 0..link.len() {
        for j in 0..i {
            if link[i].0 == link[j].0 {
                return Err(DecimateError::NonManifoldEdge {
                    a: VertexId(v),
                    b: VertexId(link[i].0),
                });
            }
            if link[i].1 == link[j].1 {
                return Err(DecimateError::NonManifoldEdge {
                    a: VertexId(link[i].1),
                    b: VertexId(v),
                });
            }
        }
    }
    // Outgoing edges v -> next without a twin next -> v are boundary edges; then the fan
    // starts at that face.
    let mut boundary_edges = Vec::new();
    let mut start = 0;
    for (i, &(next, _)) in link.iter().enumerate() {
        if !link.iter().any(|&(_, prev)| prev == next) {
            boundary_edges.push((v, next, faces[i]));
            start = i;
        }
    }
    let is_boundary = !boundary_edges.is_empty();
    // Walk the fan from `start`: face i is followed by the face whose `next` is i's `prev`.
    let mut count = 1;
    let mut i = start;
    loop {
        let prev = link[i].1;
        match link.iter().position(|&(next, _)| next == prev) {
            Some(j) if j != start => {
                i = j;
                count += 1;
                if count > link.len() {
                    break;
                }
            }
            _ => break,
        }
    }
    if count != link.len() || boundary_edges.len() > 1 {
        return Err(DecimateError::NonManifoldVertex {
            vertex: VertexId(v),
            n_faces: link.len(),
        });
    }
    Ok((is_boundary, boundary_edges))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> (Vec<[u32; 3]>, Vec<[f64; 3]>) {
        (
            vec![[0, 1, 2], [0, 2, 3]],
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
        )
    }

    #[test]
    fn square_has_four_boundary_edges() {
        let (t, p) = square();
        let topo = validate(&t, &p).unwrap();
        assert_eq!(topo.boundary_edges.len(), 4);
        assert!(topo.boundary_vertex.iter().all(|&b| b));
    }

    #[test]
    fn flipped_face_is_reported() {
        let (mut t, p) = square();
        t[1] = [0, 3, 2];
        assert!(matches!(
            validate(&t, &p),
            Err(DecimateError::NonManifoldEdge { .. })
        ));
    }

    #[test]
    fn bow_tie_is_reported() {
        let t = vec![[0, 1, 2], [0, 3, 4]];
        let p = vec![
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
        ];
        assert_eq!(
            validate(&t, &p).unwrap_err(),
            DecimateError::NonManifoldVertex {
                vertex: VertexId(0),
                n_faces: 2
            }
        );
    }

    #[test]
    fn isolated_and_out_of_range_are_reported() {
        let (t, mut p) = square();
        p.push([5.0; 3]);
        assert_eq!(
            validate(&t, &p).unwrap_err(),
            DecimateError::IsolatedVertex {
                vertex: VertexId(4)
            }
        );
        let (mut t, p) = square();
        t[0][2] = 9;
        assert!(matches!(
            validate(&t, &p),
            Err(DecimateError::VertexOutOfRange { .. })
        ));
    }
}
