//! The face dual graph with the geometry the crease-aware stages weigh: one edge per pair of
//! faces sharing a mesh edge, with that edge's length, the angle between the two face normals
//! and whether the fold is concave.

use crate::geometry::{dot, face_area, face_normal, norm, vector};

use crate::topology::{for_each_edge_group, sorted_edge_faces};

/// One edge of the dual graph: two faces sharing a mesh edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DualEdge {
    /// The two faces, smaller index first.
    pub faces: [u32; 2],
    /// Length of the shared mesh edge.
    pub length: f64,
    /// `acos(n_f · n_g) / π` in [0, 1]: 0 where the surface is flat across the edge, 0.5 at a
    /// right-angled fold (a face of zero area has no normal and counts as 0.5).
    pub angle: f64,
    /// Whether the fold is concave: `(c_g − c_f) · (n_f − n_g) > 0` with `c` the face
    /// centroids (the normals turn towards each other).
    pub concave: bool,
}

/// The dual graph of a triangle mesh, with per-face areas.
#[derive(Debug, Clone)]
pub struct DualGraph {
    /// Every pair of faces sharing a mesh edge (a non-manifold edge gives one entry per pair),
    /// in ascending order of the mesh edge.
    pub edges: Vec<DualEdge>,
    /// CSR offsets: the dual edges of face f are `incident[start[f]..start[f + 1]]`.
    pub start: Vec<usize>,
    /// Indices into `edges`, grouped by face, ascending within a face.
    pub incident: Vec<u32>,
    /// Face areas.
    pub areas: Vec<f64>,
}

impl DualGraph {
    /// Number of faces.
    #[must_use]
    pub fn n_faces(&self) -> usize {
        self.areas.len()
    }

    /// The dual edges of face `f`.
    #[must_use]
    pub fn edges_of(&self, f: usize) -> &[u32] {
        &self.incident[self.start[f]..self.start[f + 1]]
    }

    /// The face across dual edge `e` from face `f`.
    #[must_use]
    pub fn other(&self, e: u32, f: u32) -> u32 {
        let [a, b] = self.edges[e as usize].faces;
        if a == f { b } else { a }
    }

    /// Mean length of the dual edges (0 without edges).
    #[must_use]
    pub fn mean_length(&self) -> f64 {
        if self.edges.is_empty() {
            return 0.0;
        }
        self.edges.iter().map(|e| e.length).sum::<f64>() / self.edges.len() as f64
    }
}

/// Builds the dual graph of `triangles` over `positions` (indices must be valid).
#[must_use]
pub fn dual_graph(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> DualGraph {
    let n_f = triangles.len();
    let normals: Vec<[f64; 3]> = triangles
        .iter()
        .map(|t| face_normal(positions, t))
        .collect();
    let areas: Vec<f64> = triangles.iter().map(|t| face_area(positions, t)).collect();
    let centroids: Vec<[f64; 3]> = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            [0, 1, 2].map(|i| (a[i] + b[i] + c[i]) / 3.0)
        })
        .collect();
    let mut edges = Vec::new();
    let sorted = sorted_edge_faces(triangles);
    for_each_edge_group(&sorted, |key, group| {
        let (va, vb) = ((key >> 32) as usize, (key & 0xffff_ffff) as usize);
        let length = norm(&vector(&positions[vb], &positions[va]));
        for x in 0..group.len() {
            for y in x + 1..group.len() {
                let (f, g) = (group[x].1.min(group[y].1), group[x].1.max(group[y].1));
                if f == g {
                    continue;
                }
                let (nf, ng) = (normals[f as usize], normals[g as usize]);
                let angle = dot(&nf, &ng).clamp(-1.0, 1.0).acos() / std::f64::consts::PI;
                let step = vector(&centroids[f as usize], &centroids[g as usize]);
                let concave = dot(&step, &vector(&ng, &nf)) > 0.0;
                edges.push(DualEdge {
                    faces: [f, g],
                    length,
                    angle,
                    concave,
                });
            }
        }
    });
    let mut start = vec![0usize; n_f + 1];
    for e in &edges {
        start[e.faces[0] as usize + 1] += 1;
        start[e.faces[1] as usize + 1] += 1;
    }
    for f in 0..n_f {
        start[f + 1] += start[f];
    }
    let mut fill = start.clone();
    let mut incident = vec![0u32; start[n_f]];
    for (i, e) in edges.iter().enumerate() {
        for f in e.faces {
            incident[fill[f as usize]] = i as u32;
            fill[f as usize] += 1;
        }
    }
    DualGraph {
        edges,
        start,
        incident,
        areas,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles folded along the x axis: `z` of the far vertices sets the fold.
    fn fold(z: f64) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 1.0, z],
            [0.5, -1.0, z],
        ];
        (p, vec![[0, 1, 2], [1, 0, 3]])
    }

    #[test]
    fn flat_pair_has_angle_zero_and_shares_one_edge() {
        let (p, t) = fold(0.0);
        let g = dual_graph(&p, &t);
        assert_eq!(g.edges.len(), 1);
        let e = g.edges[0];
        assert_eq!(e.faces, [0, 1]);
        assert!((e.length - 1.0).abs() < 1e-15);
        assert!(e.angle.abs() < 1e-9, "{e:?}");
        assert_eq!(g.edges_of(0), &[0]);
        assert_eq!(g.other(0, 0), 1);
        assert!((g.areas[0] - 0.5).abs() < 1e-15);
    }

    #[test]
    fn folds_up_and_down_are_told_apart() {
        // Normals of [0, 1, 2] and [1, 0, 3] point up (+z) when flat; lifting the far
        // vertices makes a valley (concave), lowering them a ridge (convex).
        let (p, t) = fold(1.0);
        let up = dual_graph(&p, &t).edges[0];
        assert!(up.concave, "{up:?}");
        assert!((up.angle - 0.5).abs() < 1e-9, "a right-angled fold: {up:?}");
        let (p, t) = fold(-1.0);
        let down = dual_graph(&p, &t).edges[0];
        assert!(!down.concave, "{down:?}");
        assert!((down.angle - 0.5).abs() < 1e-9);
    }
}
