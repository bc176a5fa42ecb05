//! Halfedge connectivity of a manifold, consistently oriented triangle mesh.
//!
//! Layout after geometry-central's `SurfaceMesh` (N. Sharp et al., "geometry-central",
//! `docs/surface/surface_mesh/internals.md`): twins are implicit (`twin(h) = h ^ 1`), every edge
//! has exactly two halfedges, and the sides of boundary edges that have no face are real
//! *boundary halfedges* (`face(h) == None`) linked by `next`/`prev` into boundary loops. The mesh
//! holds connectivity only; positions live beside it as `&[[f64; 3]]` indexed by vertex.
//!
//! # Numbering
//! - Vertices and faces keep the numbering of the input of [`HalfedgeMesh::from_triangles`];
//!   [`HalfedgeMesh::triangles`] returns the face list unchanged.
//! - Edges are numbered by their sorted endpoint pair `(a, b)`, `a < b`, in lexicographic order.
//!   Halfedge `2e` runs from `a` to `b`, halfedge `2e + 1` from `b` to `a`.
//! - The halfedge of face `f` ([`HalfedgeMesh::face_halfedge`]) runs from corner 0 to corner 1 of
//!   `triangles()[f]`; `next` walks the corners in the order they are listed.
//!
//! # Invariants (checked by [`HalfedgeMesh::validate`])
//! 1. `twin(twin(h)) == h` and `twin(h) != h` (implicit); `tail(h) == tip(twin(h))`, no edge
//!    is a loop (`tail != tip`), and no two edges join the same pair of vertices.
//! 2. `next(prev(h)) == h` and `prev(next(h)) == h` for every halfedge.
//! 3. `tail(next(h)) == tip(h)` for every halfedge.
//! 4. Every face cycle has length 3, all three halfedges name the face, the cycle starts at
//!    `face_halfedge(f)`, and its tails are `triangles()[f]` in order.
//! 5. The `next` of a boundary halfedge is a boundary halfedge; no edge has two boundary
//!    halfedges (every edge has at least one face).
//! 6. `vertex_halfedge(v)` leaves `v`; it is the boundary halfedge leaving `v` when `v` is on
//!    the boundary; it is `None` exactly for isolated vertices.
//! 7. Each vertex is one fan: rotating `h -> twin(prev(h))` from `vertex_halfedge(v)` visits
//!    every halfedge leaving `v` (so a boundary vertex has exactly one boundary halfedge leaving
//!    it).
//!
//! # Isolated vertices
//! [`HalfedgeMesh::from_triangles`] accepts vertices that no face uses: they get
//! `vertex_halfedge == None`, valence 0, and each forms its own component (χ = 1, no genus).
//! [`crate::clean()`] removes them, so cleaned meshes have none.

use crate::union_find::UnionFind;
use crate::{EdgeId, FaceId, HalfedgeId, MeshError, VertexId};

/// Internal "no element" marker; the public API uses `Option`.
const NONE: u32 = u32::MAX;

/// Connectivity of a manifold, consistently oriented triangle mesh, possibly with boundary.
///
/// Build with [`HalfedgeMesh::from_triangles`]. All queries are O(1) unless they return an
/// iterator or a vector; one-ring iterators are O(valence).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HalfedgeMesh {
    n_vertices: usize,
    triangles: Vec<[u32; 3]>,
    /// Tip vertex of each halfedge, `#H` entries.
    tip: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
    /// Face of each halfedge or `NONE` for boundary halfedges.
    face: Vec<u32>,
    /// The halfedge from corner 0 to corner 1 of each face, `#F` entries.
    face_he: Vec<u32>,
    /// An outgoing halfedge per vertex (the boundary one on the boundary) or `NONE`.
    vertex_he: Vec<u32>,
}

/// Connected components of a mesh (connected through shared vertices of faces).
///
/// Components are numbered `0..n` in order of their lowest vertex index. An isolated vertex is a
/// component of its own.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Components {
    /// Number of components.
    pub n: usize,
    /// Component of each vertex, `#V` entries in `0..n`.
    pub vertex_component: Vec<u32>,
    /// Component of each face, `#F` entries in `0..n`.
    pub face_component: Vec<u32>,
}

impl HalfedgeMesh {
    /// Builds the halfedge structure of `triangles` over `n_vertices` vertices.
    ///
    /// `triangles` is `#F` entries of 0-based vertex indices; a consistently oriented input
    /// lists every shared edge in opposite directions in its two faces. Runs in
    /// O(#F log #F). Vertices used by no face are accepted (see the module docs).
    ///
    /// # Errors
    /// The input must already be clean (see [`crate::clean()`]); otherwise, in this order of
    /// checks:
    /// - [`MeshError::IndexOutOfRange`] for an index `>= n_vertices`,
    /// - [`MeshError::DegenerateFace`] for a face repeating a vertex,
    /// - [`MeshError::NonManifoldEdge`] for an edge with more than two faces,
    /// - [`MeshError::InconsistentOrientation`] for two faces traversing an edge the same way
    ///   (this includes duplicated faces),
    /// - [`MeshError::NonManifoldVertex`] for a vertex whose faces form several fans.
    ///
    /// # Panics
    /// If `3 · #F` does not fit in `u32` (face corners and halfedges are `u32` ids; a caller
    /// bug at over 1.4 billion faces).
    pub fn from_triangles(
        n_vertices: usize,
        triangles: &[[u32; 3]],
    ) -> Result<HalfedgeMesh, MeshError> {
        let n_faces = triangles.len();
        for (f, t) in triangles.iter().enumerate() {
            for &index in t {
                if index as usize >= n_vertices {
                    return Err(MeshError::IndexOutOfRange {
                        face: FaceId::new(f),
                        index,
                        n_vertices,
                    });
                }
            }
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                return Err(MeshError::DegenerateFace {
                    face: FaceId::new(f),
                });
            }
        }

        // Group the 3·#F corner sides by undirected edge; sorting makes edge numbers
        // deterministic and independent of face order.
        let sides = sorted_sides(triangles, n_vertices);

        let mut groups: Vec<(usize, usize)> = Vec::new();
        let mut start = 0;
        while start < sides.len() {
            let mut end = start + 1;
            while end < sides.len()
                && sides[end].0 == sides[start].0
                && sides[end].1 == sides[start].1
            {
                end += 1;
            }
            groups.push((start, end));
            start = end;
        }
        for &(s, e) in &groups {
            if e - s > 2 {
                let mut faces: Vec<FaceId> = sides[s..e].iter().map(|x| FaceId(x.2 / 3)).collect();
                faces.sort_unstable();
                return Err(MeshError::NonManifoldEdge {
                    a: VertexId(sides[s].0),
                    b: VertexId(sides[s].1),
                    faces,
                });
            }
        }

        let n_edges = groups.len();
        let n_he = 2 * n_edges;
        assert!(n_he < NONE as usize, "too many edges for u32 halfedge ids");
        let mut tip = vec![NONE; n_he];
        let mut face = vec![NONE; n_he];
        let mut next = vec![NONE; n_he];
        let mut prev = vec![NONE; n_he];
        let mut corner_he = vec![NONE; 3 * n_faces];
        for (e, &(s, end)) in groups.iter().enumerate() {
            let (a, b) = (sides[s].0, sides[s].1);
            tip[2 * e] = b;
            tip[2 * e + 1] = a;
            for &(_, _, corner) in &sides[s..end] {
                let f = corner / 3;
                let t = triangles[f as usize];
                let tail = t[(corner % 3) as usize];
                let h = 2 * e + usize::from(tail != a);
                if face[h] != NONE {
                    let (f0, f1) = (face[h].min(f), face[h].max(f));
                    return Err(MeshError::InconsistentOrientation {
                        f0: FaceId(f0),
                        f1: FaceId(f1),
                    });
                }
                face[h] = f;
                corner_he[corner as usize] = h as u32;
            }
        }
        let mut face_he = vec![NONE; n_faces];
        for f in 0..n_faces {
            for i in 0..3 {
                let h = corner_he[3 * f + i] as usize;
                next[h] = corner_he[3 * f + (i + 1) % 3];
                prev[h] = corner_he[3 * f + (i + 2) % 3];
            }
            face_he[f] = corner_he[3 * f];
        }

        // Outgoing halfedges per vertex (CSR, increasing halfedge id), for the fan check.
        let mut out_start = vec![0usize; n_vertices + 1];
        for h in 0..n_he {
            out_start[tip[h ^ 1] as usize + 1] += 1;
        }
        for v in 0..n_vertices {
            out_start[v + 1] += out_start[v];
        }
        let mut fill = out_start.clone();
        let mut out = vec![0u32; n_he];
        for h in 0..n_he {
            let v = tip[h ^ 1] as usize;
            out[fill[v]] = h as u32;
            fill[v] += 1;
        }

        // Each vertex must be a single fan. Rotating h -> next(twin(h)) moves to the next
        // outgoing halfedge through the face on twin(h); an open fan starts at the boundary
        // halfedge leaving the vertex and ends where twin(h) has no face.
        let mut visited = vec![false; n_he];
        let mut vertex_he = vec![NONE; n_vertices];
        for v in 0..n_vertices {
            let outs = &out[out_start[v]..out_start[v + 1]];
            let mut n_fans = 0;
            let mut boundary_out = NONE;
            let walk = |h0: u32, visited: &mut Vec<bool>| {
                let mut h = h0 as usize;
                loop {
                    visited[h] = true;
                    let t = h ^ 1;
                    if face[t] == NONE {
                        break;
                    }
                    h = next[t] as usize;
                    if visited[h] {
                        break;
                    }
                }
            };
            for &h in outs {
                if face[h as usize] == NONE {
                    if boundary_out == NONE {
                        boundary_out = h;
                    }
                    n_fans += 1;
                    walk(h, &mut visited);
                }
            }
            for &h in outs {
                if !visited[h as usize] {
                    n_fans += 1;
                    walk(h, &mut visited);
                }
            }
            if n_fans > 1 {
                return Err(MeshError::NonManifoldVertex {
                    vertex: VertexId::new(v),
                    n_fans,
                });
            }
            vertex_he[v] = if boundary_out != NONE {
                boundary_out
            } else {
                outs.first().copied().unwrap_or(NONE)
            };
        }

        // Link boundary halfedges: the boundary halfedge arriving at w continues with the unique
        // boundary halfedge leaving w.
        for h in 0..n_he {
            if face[h] == NONE {
                let n = vertex_he[tip[h] as usize];
                next[h] = n;
                prev[n as usize] = h as u32;
            }
        }

        Ok(HalfedgeMesh {
            n_vertices,
            triangles: triangles.to_vec(),
            tip,
            next,
            prev,
            face,
            face_he,
            vertex_he,
        })
    }

    /// Number of vertices `#V` (including isolated ones).
    #[must_use]
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }

    /// Number of halfedges `#H = 2 #E` (boundary halfedges included).
    #[must_use]
    pub fn n_halfedges(&self) -> usize {
        self.tip.len()
    }

    /// Number of undirected edges `#E`.
    #[must_use]
    pub fn n_edges(&self) -> usize {
        self.tip.len() / 2
    }

    /// Number of faces `#F`.
    #[must_use]
    pub fn n_faces(&self) -> usize {
        self.triangles.len()
    }

    /// The face list, `#F` entries in face-id order, exactly as given to
    /// [`HalfedgeMesh::from_triangles`].
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The next halfedge around the face of `h` (or along the boundary loop when `h` is a
    /// boundary halfedge).
    #[inline]
    #[must_use]
    pub fn next(&self, h: HalfedgeId) -> HalfedgeId {
        HalfedgeId(self.next[h.idx()])
    }

    /// The previous halfedge around the face (or boundary loop) of `h`.
    #[inline]
    #[must_use]
    pub fn prev(&self, h: HalfedgeId) -> HalfedgeId {
        HalfedgeId(self.prev[h.idx()])
    }

    /// The opposite halfedge of the same edge (`h ^ 1`).
    #[inline]
    #[must_use]
    pub fn twin(&self, h: HalfedgeId) -> HalfedgeId {
        h.twin()
    }

    /// The vertex `h` leaves.
    #[inline]
    #[must_use]
    pub fn tail(&self, h: HalfedgeId) -> VertexId {
        VertexId(self.tip[h.twin().idx()])
    }

    /// The vertex `h` points to.
    #[inline]
    #[must_use]
    pub fn tip(&self, h: HalfedgeId) -> VertexId {
        VertexId(self.tip[h.idx()])
    }

    /// The face to the left of `h`, or `None` for a boundary halfedge.
    #[inline]
    #[must_use]
    pub fn face(&self, h: HalfedgeId) -> Option<FaceId> {
        let f = self.face[h.idx()];
        (f != NONE).then_some(FaceId(f))
    }

    /// Whether `h` has no face (it lies outside the surface along a boundary loop).
    #[inline]
    #[must_use]
    pub fn is_boundary_halfedge(&self, h: HalfedgeId) -> bool {
        self.face[h.idx()] == NONE
    }

    /// Whether edge `e` has only one face.
    #[inline]
    #[must_use]
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        let h = e.halfedge();
        self.is_boundary_halfedge(h) || self.is_boundary_halfedge(h.twin())
    }

    /// Whether `v` lies on a boundary loop (isolated vertices are not boundary vertices).
    #[inline]
    #[must_use]
    pub fn is_boundary_vertex(&self, v: VertexId) -> bool {
        self.vertex_halfedge(v)
            .is_some_and(|h| self.is_boundary_halfedge(h))
    }

    /// An outgoing halfedge of `v`: for a boundary vertex the boundary halfedge leaving it
    /// (`face == None`), otherwise the lowest-numbered outgoing halfedge; `None` for an isolated
    /// vertex. [`HalfedgeMesh::outgoing_halfedges`] starts here.
    #[inline]
    #[must_use]
    pub fn vertex_halfedge(&self, v: VertexId) -> Option<HalfedgeId> {
        let h = self.vertex_he[v.idx()];
        (h != NONE).then_some(HalfedgeId(h))
    }

    /// The halfedge of face `f` from corner 0 to corner 1 of `triangles()[f]`.
    #[inline]
    #[must_use]
    pub fn face_halfedge(&self, f: FaceId) -> HalfedgeId {
        HalfedgeId(self.face_he[f.idx()])
    }

    /// The three halfedges of face `f`: element `i` runs from corner `i` to corner `i + 1`
    /// (mod 3) of `triangles()[f]`, so it is opposite corner `i + 2`.
    #[inline]
    #[must_use]
    pub fn face_halfedges(&self, f: FaceId) -> [HalfedgeId; 3] {
        let h0 = self.face_halfedge(f);
        let h1 = self.next(h0);
        [h0, h1, self.next(h1)]
    }

    /// The faces on the two sides of edge `e`: of halfedge `2e` (from the lower to the higher
    /// vertex) and of `2e + 1`; one is `None` on a boundary edge.
    #[inline]
    #[must_use]
    pub fn edge_faces(&self, e: EdgeId) -> [Option<FaceId>; 2] {
        let h = e.halfedge();
        [self.face(h), self.face(h.twin())]
    }

    /// The corner of `face(h)` opposite `h`, or `None` for a boundary halfedge.
    #[inline]
    #[must_use]
    pub fn opposite_vertex(&self, h: HalfedgeId) -> Option<VertexId> {
        self.face(h).map(|_| self.tip(self.next(h)))
    }

    /// The halfedge from `a` to `b`, if they are joined by an edge. O(valence of `a`).
    #[must_use]
    pub fn find_halfedge(&self, a: VertexId, b: VertexId) -> Option<HalfedgeId> {
        self.outgoing_halfedges(a).find(|&h| self.tip(h) == b)
    }

    /// The three corners of face `f` in their listed (counter-clockwise) order.
    #[inline]
    #[must_use]
    pub fn face_vertices(&self, f: FaceId) -> [VertexId; 3] {
        let t = self.triangles[f.idx()];
        [VertexId(t[0]), VertexId(t[1]), VertexId(t[2])]
    }

    /// The endpoints `[a, b]` of edge `e`, with `a < b` (halfedge `2e` runs from `a` to `b`).
    #[inline]
    #[must_use]
    pub fn edge_vertices(&self, e: EdgeId) -> [VertexId; 2] {
        let h = e.halfedge();
        [self.tail(h), self.tip(h)]
    }

    /// The halfedges leaving `v`, counter-clockwise seen from the side the face normals point
    /// to, starting at [`HalfedgeMesh::vertex_halfedge`] (so a boundary vertex yields its
    /// boundary halfedge first). Empty for an isolated vertex. Length = valence.
    #[must_use]
    pub fn outgoing_halfedges(&self, v: VertexId) -> OutgoingHalfedges<'_> {
        let start = self.vertex_halfedge(v);
        OutgoingHalfedges {
            mesh: self,
            start,
            current: start,
        }
    }

    /// The neighbours of `v` (tips of [`HalfedgeMesh::outgoing_halfedges`]), in the same
    /// counter-clockwise order.
    pub fn vertex_neighbors(&self, v: VertexId) -> impl Iterator<Item = VertexId> + '_ {
        self.outgoing_halfedges(v).map(|h| self.tip(h))
    }

    /// The faces around `v`, counter-clockwise; a boundary vertex has one fewer face than
    /// neighbours.
    pub fn vertex_faces(&self, v: VertexId) -> impl Iterator<Item = FaceId> + '_ {
        self.outgoing_halfedges(v).filter_map(|h| self.face(h))
    }

    /// Number of edges at `v` (0 for an isolated vertex). O(valence).
    #[must_use]
    pub fn valence(&self, v: VertexId) -> usize {
        self.outgoing_halfedges(v).count()
    }

    /// Whether the mesh has no boundary halfedges.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.face.iter().all(|&f| f != NONE)
    }

    /// Every boundary loop as its boundary halfedges in `next` order. Loops are listed by their
    /// lowest halfedge id, and each loop starts at that halfedge. Boundary halfedges run
    /// clockwise around the holes seen from the front (the faces run counter-clockwise).
    #[must_use]
    pub fn boundary_loops(&self) -> Vec<Vec<HalfedgeId>> {
        let mut seen = vec![false; self.n_halfedges()];
        let mut loops = Vec::new();
        for h0 in 0..self.n_halfedges() {
            if self.face[h0] != NONE || seen[h0] {
                continue;
            }
            let mut lp = Vec::new();
            let mut h = h0;
            while !seen[h] {
                seen[h] = true;
                lp.push(HalfedgeId::new(h));
                h = self.next[h] as usize;
            }
            loops.push(lp);
        }
        loops
    }

    /// Connected components (see [`Components`]).
    #[must_use]
    pub fn components(&self) -> Components {
        let mut uf = UnionFind::new(self.n_vertices);
        for t in &self.triangles {
            // The lower root wins, so labels follow vertex order.
            uf.union(t[0], t[1]);
            uf.union(t[0], t[2]);
        }
        let mut label = vec![NONE; self.n_vertices];
        let mut vertex_component = vec![0u32; self.n_vertices];
        let mut n = 0u32;
        for v in 0..self.n_vertices {
            let r = uf.find(v as u32) as usize;
            if label[r] == NONE {
                label[r] = n;
                n += 1;
            }
            vertex_component[v] = label[r];
        }
        let face_component = self
            .triangles
            .iter()
            .map(|t| vertex_component[t[0] as usize])
            .collect();
        Components {
            n: n as usize,
            vertex_component,
            face_component,
        }
    }

    /// Euler characteristic χ = V − E + F of each component, indexed like
    /// [`HalfedgeMesh::components`].
    #[must_use]
    pub fn euler_characteristic(&self) -> Vec<i64> {
        let c = self.components();
        self.euler_with(&c)
    }

    fn euler_with(&self, c: &Components) -> Vec<i64> {
        let mut chi = vec![0i64; c.n];
        for &k in &c.vertex_component {
            chi[k as usize] += 1;
        }
        for e in 0..self.n_edges() {
            chi[c.vertex_component[self.tip[2 * e] as usize] as usize] -= 1;
        }
        for &k in &c.face_component {
            chi[k as usize] += 1;
        }
        chi
    }

    /// Number of boundary loops of each component, indexed like [`HalfedgeMesh::components`].
    #[must_use]
    pub fn boundary_loop_counts(&self) -> Vec<usize> {
        let c = self.components();
        self.loops_with(&c)
    }

    fn loops_with(&self, c: &Components) -> Vec<usize> {
        let mut b = vec![0usize; c.n];
        for lp in self.boundary_loops() {
            b[c.vertex_component[self.tip(lp[0]).idx()] as usize] += 1;
        }
        b
    }

    /// Genus g of each component from χ = 2 − 2g − b (b = boundary loops), indexed like
    /// [`HalfedgeMesh::components`]. `None` where 2 − b − χ is odd or negative, which happens
    /// only for isolated vertices (χ = 1, b = 0).
    #[must_use]
    pub fn genus(&self) -> Vec<Option<u32>> {
        let c = self.components();
        let chi = self.euler_with(&c);
        let b = self.loops_with(&c);
        chi.iter()
            .zip(&b)
            .map(|(&chi, &b)| {
                let twice = 2 - b as i64 - chi;
                (twice >= 0 && twice % 2 == 0).then_some((twice / 2) as u32)
            })
            .collect()
    }

    /// Checks every invariant listed in the module docs. O(#H + #V).
    ///
    /// # Errors
    /// [`MeshError::InvalidConnectivity`] naming the first broken invariant and its elements.
    pub fn validate(&self) -> Result<(), MeshError> {
        let bad = |msg: String| Err(MeshError::InvalidConnectivity(msg));
        let n_he = self.n_halfedges();
        let nv = self.n_vertices;
        let nf = self.n_faces();
        if n_he % 2 != 0
            || self.next.len() != n_he
            || self.prev.len() != n_he
            || self.face.len() != n_he
            || self.face_he.len() != nf
            || self.vertex_he.len() != nv
        {
            return bad("element arrays have inconsistent lengths".into());
        }
        for h in 0..n_he {
            let hid = HalfedgeId::new(h);
            if self.tip[h] as usize >= nv {
                return bad(format!("{hid} points to a vertex out of range"));
            }
            if self.next[h] as usize >= n_he || self.prev[h] as usize >= n_he {
                return bad(format!("{hid} has next or prev out of range"));
            }
            if self.face[h] != NONE && self.face[h] as usize >= nf {
                return bad(format!("{hid} names a face out of range"));
            }
        }
        for h in 0..n_he {
            let hid = HalfedgeId::new(h);
            if self.tail(hid) == self.tip(hid) {
                return bad(format!("{hid} is a loop at {}", self.tip(hid)));
            }
            if self.next(self.prev(hid)) != hid || self.prev(self.next(hid)) != hid {
                return bad(format!("next and prev are not inverse at {hid}"));
            }
            if self.tail(self.next(hid)) != self.tip(hid) {
                return bad(format!(
                    "{} does not start where {hid} ends",
                    self.next(hid)
                ));
            }
            if self.is_boundary_halfedge(hid) {
                if !self.is_boundary_halfedge(self.next(hid)) {
                    return bad(format!("boundary {hid} continues into a face"));
                }
                if self.is_boundary_halfedge(hid.twin()) {
                    return bad(format!("edge {} has no face", hid.edge()));
                }
            }
        }
        let mut keys: Vec<(u32, u32)> = (0..self.n_edges())
            .map(|e| {
                let [a, b] = self.edge_vertices(EdgeId::new(e));
                (a.0.min(b.0), a.0.max(b.0))
            })
            .collect();
        keys.sort_unstable();
        if let Some(w) = keys.windows(2).find(|w| w[0] == w[1]) {
            return bad(format!("two edges join v{} and v{}", w[0].0, w[0].1));
        }
        for f in 0..nf {
            let fid = FaceId::new(f);
            let t = self.triangles[f];
            let h0 = self.face_halfedge(fid);
            let mut h = h0;
            for (i, &corner) in t.iter().enumerate() {
                if self.face(h) != Some(fid) {
                    return bad(format!("{h} in the cycle of {fid} names another face"));
                }
                if self.tail(h).0 != corner {
                    return bad(format!("corner {i} of {fid} is not the tail of {h}"));
                }
                h = self.next(h);
            }
            if h != h0 {
                return bad(format!(
                    "the cycle of {fid} does not close after 3 halfedges"
                ));
            }
        }
        let mut n_out = vec![0usize; nv];
        let mut n_boundary_out = vec![0usize; nv];
        for h in 0..n_he {
            let v = self.tail(HalfedgeId::new(h)).idx();
            n_out[v] += 1;
            if self.face[h] == NONE {
                n_boundary_out[v] += 1;
            }
        }
        for v in 0..nv {
            let vid = VertexId::new(v);
            match self.vertex_halfedge(vid) {
                None => {
                    if n_out[v] != 0 {
                        return bad(format!("{vid} has edges but no vertex halfedge"));
                    }
                }
                Some(h) => {
                    if h.idx() >= n_he || self.tail(h) != vid {
                        return bad(format!("vertex halfedge {h} does not leave {vid}"));
                    }
                    if n_boundary_out[v] > 0 && !self.is_boundary_halfedge(h) {
                        return bad(format!("boundary {vid} has an interior vertex halfedge"));
                    }
                    let mut count = 0;
                    let mut g = h;
                    loop {
                        count += 1;
                        g = self.prev(g).twin();
                        if g == h || count > n_out[v] {
                            break;
                        }
                    }
                    if count != n_out[v] {
                        return bad(format!(
                            "{vid} is not one fan: rotation visits {count} of {} outgoing halfedges",
                            n_out[v]
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

/// The sides of all faces as `(lo, hi, side)`, where side `3f + i` runs from corner `i` to
/// corner `i + 1` of face `f` and `lo < hi` are its endpoints, sorted lexicographically.
///
/// A counting sort by `lo` followed by sorts of the (valence-sized) buckets: O(#F) for bounded
/// valence, several times faster than one comparison sort of all 3·#F sides on large meshes.
/// Precondition: every index is `< n_vertices`, and `3 · #F` fits in `u32`.
pub(crate) fn sorted_sides(triangles: &[[u32; 3]], n_vertices: usize) -> Vec<(u32, u32, u32)> {
    assert!(
        3 * triangles.len() < u32::MAX as usize,
        "too many faces for u32 side ids"
    );
    let mut start = vec![0usize; n_vertices + 1];
    for t in triangles {
        for i in 0..3 {
            start[t[i].min(t[(i + 1) % 3]) as usize + 1] += 1;
        }
    }
    for v in 0..n_vertices {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut sides = vec![(0u32, 0u32, 0u32); 3 * triangles.len()];
    for (f, t) in triangles.iter().enumerate() {
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            let lo = a.min(b) as usize;
            sides[fill[lo]] = (a.min(b), a.max(b), (3 * f + i) as u32);
            fill[lo] += 1;
        }
    }
    for v in 0..n_vertices {
        sides[start[v]..start[v + 1]].sort_unstable();
    }
    sides
}

/// Iterator over the halfedges leaving a vertex, from [`HalfedgeMesh::outgoing_halfedges`].
#[derive(Clone, Debug)]
pub struct OutgoingHalfedges<'a> {
    mesh: &'a HalfedgeMesh,
    start: Option<HalfedgeId>,
    current: Option<HalfedgeId>,
}

impl Iterator for OutgoingHalfedges<'_> {
    type Item = HalfedgeId;

    fn next(&mut self) -> Option<HalfedgeId> {
        let h = self.current?;
        // Counter-clockwise: the previous halfedge of h's face (or boundary loop) arrives at the
        // vertex; its twin leaves it.
        let n = self.mesh.prev(h).twin();
        self.current = (Some(n) != self.start).then_some(n);
        Some(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles forming a square: 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1).
    fn square() -> HalfedgeMesh {
        HalfedgeMesh::from_triangles(4, &[[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    #[test]
    fn square_connectivity() {
        let m = square();
        m.validate().unwrap();
        assert_eq!(m.n_edges(), 5);
        assert_eq!(m.n_halfedges(), 10);
        assert_eq!(m.boundary_loops().len(), 1);
        assert_eq!(m.boundary_loops()[0].len(), 4);
        assert_eq!(m.euler_characteristic(), vec![1]);
        assert_eq!(m.genus(), vec![Some(0)]);
        assert!(!m.is_closed());
        assert_eq!(m.valence(VertexId(0)), 3);
        assert_eq!(m.valence(VertexId(1)), 2);
        // Counter-clockwise around v0 (seen from +z) starting at the boundary halfedge to v3:
        // v3 (90°) -> v1 (0°, wrapping through the outside) -> v2 (45°).
        let nb: Vec<_> = m.vertex_neighbors(VertexId(0)).collect();
        assert_eq!(nb, vec![VertexId(3), VertexId(1), VertexId(2)]);
        let faces: Vec<_> = m.vertex_faces(VertexId(0)).collect();
        assert_eq!(faces, vec![FaceId(0), FaceId(1)]);
        // Edges are numbered by sorted endpoints: (0,1), (0,2), (0,3), (1,2), (2,3).
        assert_eq!(m.edge_vertices(EdgeId(2)), [VertexId(0), VertexId(3)]);
        assert!(!m.is_boundary_edge(EdgeId(1)));
        assert!(m.is_boundary_edge(EdgeId(0)));
    }

    #[test]
    fn face_and_edge_accessors() {
        let m = square();
        let hs = m.face_halfedges(FaceId(1));
        assert_eq!(
            hs.map(|h| m.tail(h)),
            [VertexId(0), VertexId(2), VertexId(3)]
        );
        assert_eq!(m.opposite_vertex(hs[0]), Some(VertexId(3)));
        let h02 = m.find_halfedge(VertexId(0), VertexId(2)).unwrap();
        assert_eq!(h02.edge(), EdgeId(1));
        assert_eq!(m.edge_faces(EdgeId(1)), [Some(FaceId(1)), Some(FaceId(0))]);
        assert_eq!(m.find_halfedge(VertexId(1), VertexId(3)), None);
        let h10 = m.find_halfedge(VertexId(1), VertexId(0)).unwrap();
        assert_eq!(m.opposite_vertex(h10), None);
        assert_eq!(m.edge_faces(EdgeId(0)), [Some(FaceId(0)), None]);
    }

    #[test]
    fn isolated_vertex_is_its_own_component() {
        let m = HalfedgeMesh::from_triangles(5, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        m.validate().unwrap();
        assert_eq!(m.vertex_halfedge(VertexId(4)), None);
        let c = m.components();
        assert_eq!(c.n, 2);
        assert_eq!(c.vertex_component, vec![0, 0, 0, 0, 1]);
        assert_eq!(m.genus(), vec![Some(0), None]);
    }

    #[test]
    fn broken_invariants_are_found() {
        let mut m = square();
        m.next.swap(0, 1);
        assert!(matches!(
            m.validate(),
            Err(MeshError::InvalidConnectivity(_))
        ));
        let mut m = square();
        m.vertex_he[0] = m.vertex_he[1];
        assert!(m.validate().is_err());
    }

    #[test]
    fn errors_name_elements() {
        assert_eq!(
            HalfedgeMesh::from_triangles(3, &[[0, 1, 2], [0, 1, 2]]),
            Err(MeshError::InconsistentOrientation {
                f0: FaceId(0),
                f1: FaceId(1)
            })
        );
        assert_eq!(
            HalfedgeMesh::from_triangles(3, &[[0, 1, 3]]),
            Err(MeshError::IndexOutOfRange {
                face: FaceId(0),
                index: 3,
                n_vertices: 3
            })
        );
        assert_eq!(
            HalfedgeMesh::from_triangles(3, &[[0, 1, 1]]),
            Err(MeshError::DegenerateFace { face: FaceId(0) })
        );
    }
}
