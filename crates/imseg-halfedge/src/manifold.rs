//! [`ManifoldMesh`]: the validated mesh the pipeline carries from cleaning to labels.
//!
//! What it guarantees, so that no later stage checks it again: every index is in range, every
//! position is finite, no face repeats a vertex, no two faces have the same vertex set, every
//! edge has one or two faces, the faces around every vertex form one fan, and every vertex is
//! used by a face. [`crate::clean()`] makes one (and orients it consistently unless told not
//! to); [`ManifoldMesh::new`] checks a triangle list from elsewhere.
//!
//! The topology is built once, on first use, and kept: the faces around each vertex, the faces
//! across each face's edges, the connected components, and the dual graph with each shared
//! edge's length and dihedral angle. Each is behind a [`OnceLock`], so two threads asking at
//! once build it once.

use std::sync::OnceLock;

use crate::clean::{CleanConfig, NonManifoldPolicy, clean};
use crate::dual::{DualGraph, dual_graph};
use crate::topology::{FaceAdjacency, VertexFaces, face_adjacency, face_components, vertex_faces};
use crate::{HalfedgeMesh, MeshError, TriangleSoup};

/// A manifold triangle mesh without degenerate, duplicate or unreferenced elements (see the
/// module docs), with its topology built lazily.
#[derive(Debug)]
pub struct ManifoldMesh {
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    vertex_faces: OnceLock<VertexFaces>,
    face_adjacency: OnceLock<FaceAdjacency>,
    components: OnceLock<(Vec<u32>, usize)>,
    dual: OnceLock<DualGraph>,
}

impl Clone for ManifoldMesh {
    /// The positions and triangles; the topology is rebuilt on demand.
    fn clone(&self) -> Self {
        Self::trusted(self.positions.clone(), self.triangles.clone())
    }
}

impl PartialEq for ManifoldMesh {
    fn eq(&self, other: &Self) -> bool {
        self.positions == other.positions && self.triangles == other.triangles
    }
}

impl ManifoldMesh {
    /// A mesh whose guarantees the caller has established (cleaning, or a transformation of a
    /// valid mesh that keeps them).
    pub(crate) fn trusted(positions: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Self {
        Self {
            positions,
            triangles,
            vertex_faces: OnceLock::new(),
            face_adjacency: OnceLock::new(),
            components: OnceLock::new(),
            dual: OnceLock::new(),
        }
    }

    /// Checks that `triangles` over `positions` already hold the guarantees of the module docs,
    /// and wraps them. Nothing is repaired and the orientation is not checked; for input that
    /// may need repairs, use [`crate::clean()`].
    ///
    /// # Errors
    /// [`MeshError::IndexOutOfRange`], [`MeshError::NonFiniteCoordinate`],
    /// [`MeshError::NonManifoldEdge`], [`MeshError::NonManifoldVertex`], [`MeshError::Empty`],
    /// or [`MeshError::NeedsCleaning`] naming the repair cleaning would make.
    pub fn new(positions: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        let soup = TriangleSoup::new(positions, triangles);
        let config = CleanConfig {
            drop_degenerate: false,
            non_manifold: NonManifoldPolicy::Reject,
            orient: false,
            ..CleanConfig::default()
        };
        let r = clean(&soup, &config)?.report;
        for (what, count) in [
            ("faces repeating a vertex", r.repeated_index_faces),
            ("duplicate faces", r.duplicate_faces),
            ("unreferenced vertices", r.unreferenced_vertices),
        ] {
            if count > 0 {
                return Err(MeshError::NeedsCleaning { what, count });
            }
        }
        Ok(Self::trusted(soup.positions, soup.triangles))
    }

    /// Vertex positions, `#V` entries.
    #[must_use]
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// Triangles as vertex indices, `#F` entries.
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Number of vertices.
    #[must_use]
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// Number of faces.
    #[must_use]
    pub fn n_faces(&self) -> usize {
        self.triangles.len()
    }

    /// The faces around each vertex (built on first use).
    pub fn vertex_faces(&self) -> &VertexFaces {
        self.vertex_faces
            .get_or_init(|| vertex_faces(self.positions.len(), &self.triangles))
    }

    /// The faces across each face's edges (built on first use).
    pub fn face_adjacency(&self) -> &FaceAdjacency {
        self.face_adjacency
            .get_or_init(|| face_adjacency(&self.triangles))
    }

    /// The component of each face (faces sharing a vertex are in one component), numbered in
    /// order of their first face, and the number of components (built on first use).
    pub fn face_components(&self) -> &(Vec<u32>, usize) {
        self.components
            .get_or_init(|| face_components(&self.triangles))
    }

    /// The dual graph: every pair of faces sharing an edge, with the edge's length and the
    /// dihedral angle, and the face areas (built on first use).
    pub fn dual(&self) -> &DualGraph {
        self.dual
            .get_or_init(|| dual_graph(&self.positions, &self.triangles))
    }

    /// The halfedge structure of the mesh, for navigation (next, twin, one-rings, boundary
    /// loops).
    ///
    /// # Errors
    /// [`MeshError::InconsistentOrientation`] if the mesh was cleaned without orienting and
    /// two neighbouring faces disagree.
    pub fn halfedge(&self) -> Result<HalfedgeMesh, MeshError> {
        HalfedgeMesh::from_triangles(self.positions.len(), &self.triangles)
    }

    /// The same mesh with its vertices renumbered: vertex `v` becomes `rank[v]`. `rank` must be
    /// a permutation of `0..#V` (checked).
    ///
    /// # Errors
    /// [`MeshError::InvalidConnectivity`] if `rank` is not a permutation.
    pub fn permuted(&self, rank: &[u32]) -> Result<Self, MeshError> {
        let n = self.positions.len();
        let mut positions = vec![[0.0; 3]; n];
        let mut seen = vec![false; n];
        if rank.len() != n {
            return Err(MeshError::InvalidConnectivity(format!(
                "a renumbering of {} vertices for a mesh of {n}",
                rank.len()
            )));
        }
        for (v, &r) in rank.iter().enumerate() {
            let slot = seen.get_mut(r as usize).filter(|s| !**s).ok_or_else(|| {
                MeshError::InvalidConnectivity(format!(
                    "vertex {v} renumbered to {r} twice or out of range"
                ))
            })?;
            *slot = true;
            positions[r as usize] = self.positions[v];
        }
        let triangles = self
            .triangles
            .iter()
            .map(|t| t.map(|v| rank[v as usize]))
            .collect();
        Ok(Self::trusted(positions, triangles))
    }

    /// The same mesh with every coordinate multiplied by `s` (finite and nonzero, or the mesh is
    /// returned unchanged).
    #[must_use]
    pub fn scaled(&self, s: f64) -> Self {
        if !s.is_finite() || s == 0.0 {
            return self.clone();
        }
        let positions = self.positions.iter().map(|p| p.map(|x| x * s)).collect();
        Self::trusted(positions, self.triangles.clone())
    }

    /// The positions and triangles as a plain soup.
    #[must_use]
    pub fn to_soup(&self) -> TriangleSoup {
        TriangleSoup::new(self.positions.clone(), self.triangles.clone())
    }

    /// The positions and triangles, giving the mesh up.
    #[must_use]
    pub fn into_soup(self) -> TriangleSoup {
        TriangleSoup::new(self.positions, self.triangles)
    }
}

impl TryFrom<&TriangleSoup> for ManifoldMesh {
    type Error = MeshError;

    /// [`ManifoldMesh::new`] on a copy of the soup.
    fn try_from(soup: &TriangleSoup) -> Result<Self, MeshError> {
        Self::new(soup.positions.clone(), soup.triangles.clone())
    }
}

impl TryFrom<TriangleSoup> for ManifoldMesh {
    type Error = MeshError;

    /// [`ManifoldMesh::new`].
    fn try_from(soup: TriangleSoup) -> Result<Self, MeshError> {
        Self::new(soup.positions, soup.triangles)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generators;

    #[test]
    fn new_accepts_a_clean_mesh_and_names_what_is_not() {
        let soup = generators::icosphere(1);
        let mesh = ManifoldMesh::new(soup.positions.clone(), soup.triangles.clone()).unwrap();
        assert_eq!(mesh.n_faces(), soup.n_faces());
        assert_eq!(mesh.face_components().1, 1);
        // Every face of a closed mesh has three neighbours across its edges.
        assert!((0..mesh.n_faces()).all(|f| mesh.face_adjacency().of(f).len() == 3));
        assert_eq!(mesh.dual().edges.len(), 3 * mesh.n_faces() / 2);
        assert_eq!(mesh.vertex_faces().faces.len(), 3 * mesh.n_faces());

        let mut twice = soup.triangles.clone();
        twice.push(soup.triangles[0]);
        let e = ManifoldMesh::new(soup.positions.clone(), twice).unwrap_err();
        assert!(
            matches!(e, MeshError::NeedsCleaning { count: 1, .. }),
            "{e}"
        );
        let mut extra = soup.positions.clone();
        extra.push([9.0, 9.0, 9.0]);
        let e = ManifoldMesh::new(extra, soup.triangles.clone()).unwrap_err();
        assert!(e.to_string().contains("1 unreferenced vertices"), "{e}");
        let mut bad = soup.triangles.clone();
        bad[3][1] = 10_000;
        let e = ManifoldMesh::new(soup.positions.clone(), bad).unwrap_err();
        assert!(matches!(e, MeshError::IndexOutOfRange { .. }), "{e}");
    }

    #[test]
    fn permuted_and_scaled_keep_the_surface() {
        let soup = generators::icosphere(1);
        let mesh = ManifoldMesh::new(soup.positions.clone(), soup.triangles.clone()).unwrap();
        let n = mesh.n_vertices() as u32;
        let rank: Vec<u32> = (0..n).map(|v| (v + 5) % n).collect();
        let p = mesh.permuted(&rank).unwrap();
        for (t, u) in mesh.triangles().iter().zip(p.triangles()) {
            for i in 0..3 {
                assert_eq!(
                    mesh.positions()[t[i] as usize],
                    p.positions()[u[i] as usize]
                );
            }
        }
        assert!(mesh.permuted(&vec![0; n as usize]).is_err());
        let s = mesh.scaled(2.0);
        assert_eq!(s.positions()[7], mesh.positions()[7].map(|x| 2.0 * x));
        assert_eq!(s.dual().edges.len(), mesh.dual().edges.len());
    }
}
