//! Garland–Heckbert edge collapse on a mutable triangle structure.
//!
//! References: M. Garland, P. S. Heckbert, "Surface simplification using quadric error
//! metrics", SIGGRAPH 1997 (quadrics, optimal placement, boundary constraint planes);
//! T. K. Dey, H. Edelsbrunner, S. Guha, D. V. Nekhayev, "Topology preserving edge contraction",
//! Publ. Inst. Math. 1999 (the link condition, with a virtual vertex closing each boundary).
//!
//! Stages, in the order [`Collapser::run`] executes them: face quadrics (area weighted) and
//! boundary constraint planes → one heap entry per edge → pop the cheapest edge, discard it
//! if stale (version stamps of its endpoints changed since it was pushed), check the link
//! condition, normal flips and triangle quality → collapse → re-push the edges around the
//! merged vertex. When the heap runs dry before the target, all remaining edges are pushed
//! again (a rejected edge may have become valid when its neighbourhood moved), until a full
//! pass collapses nothing.
//!
//! The structure is meshoptimizer-like rather than a halfedge: a face array with tombstones
//! and per-vertex incident-face lists, which makes a collapse a few list edits.

use rayon::prelude::*;

use crate::config::DecimateConfig;
use crate::geometry::{area_normal, cross, dot, norm2, sub, triangle_quality};
use crate::heap::{CandidateQueue, Entry};
use crate::quadric::{Placement, Quadric, place};
use crate::topology::Topology;

/// Counters of one collapse sequence.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Counters {
    pub(crate) collapses: usize,
    pub(crate) rejected_link: usize,
    pub(crate) rejected_flip: usize,
    pub(crate) rejected_quality: usize,
    pub(crate) rejected_boundary: usize,
    /// Largest `sqrt(Q/W)` of a performed collapse (absolute length units).
    pub(crate) max_error: f64,
}

impl Counters {
    /// Adds another sequence's counts (the largest error is the larger of the two).
    pub(crate) fn add(&mut self, o: &Counters) {
        self.collapses += o.collapses;
        self.rejected_link += o.rejected_link;
        self.rejected_flip += o.rejected_flip;
        self.rejected_quality += o.rejected_quality;
        self.rejected_boundary += o.rejected_boundary;
        self.max_error = self.max_error.max(o.max_error);
    }
}

/// A compacted state of the collapse sequence.
#[derive(Debug, Clone)]
pub(crate) struct Snapshot {
    pub(crate) positions: Vec<[f64; 3]>,
    pub(crate) triangles: Vec<[u32; 3]>,
    /// Fine vertex -> coarse vertex it was merged into (itself if it survived).
    pub(crate) representative: Vec<u32>,
    pub(crate) counters: Counters,
}

/// Geometry of one vertex of the mutable mesh.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Vert {
    pub(crate) pos: [f64; 3],
    pub(crate) quadric: Quadric,
}

/// The compacted state of a collapser (see [`Collapser::into_state`]).
pub(crate) struct State {
    pub(crate) verts: Vec<Vert>,
    /// The collapser's index of each alive vertex (the order of `verts`).
    pub(crate) vertex_origin: Vec<u32>,
    pub(crate) faces: Vec<[u32; 3]>,
    /// The collapser's index of each alive face.
    pub(crate) face_origin: Vec<u32>,
    pub(crate) boundary: Vec<bool>,
    pub(crate) representative: Vec<u32>,
    pub(crate) counters: Counters,
}

/// Area-weighted face quadrics summed at the vertices, plus the boundary constraint planes.
pub(crate) fn vertex_quadrics(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
    topo: &Topology,
    config: &DecimateConfig,
) -> Vec<Quadric> {
    let n = positions.len();
    // Area-weighted face planes: weight = area, so Q/W is an area-averaged squared distance.
    let face_quadrics: Vec<Quadric> = triangles
        .par_iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            let nrm = area_normal(a, b, c);
            let len = norm2(&nrm).sqrt();
            if len > 0.0 {
                let unit = nrm.map(|x| x / len);
                Quadric::plane(unit, a, 0.5 * len, true)
            } else {
                Quadric::default()
            }
        })
        .collect();
    let mut quadric: Vec<Quadric> = (0..n)
        .into_par_iter()
        .map(|v| {
            let mut q = Quadric::default();
            for &f in topo.vertex_faces.of(v) {
                q.add_assign(&face_quadrics[f as usize]);
            }
            q
        })
        .collect();
    // Boundary edges get a plane through the edge, perpendicular to its face, weighted
    // boundary_weight · |e|², so moving a boundary vertex off the boundary curve costs.
    if config.boundary_weight > 0.0 {
        for &(a, b, f) in &topo.boundary_edges {
            let [p0, p1, p2] = triangles[f as usize].map(|v| positions[v as usize]);
            let nf = area_normal(p0, p1, p2);
            let pa = positions[a as usize];
            let e = sub(&positions[b as usize], &pa);
            let m = cross(&e, &nf);
            let len = norm2(&m).sqrt();
            if len > 0.0 {
                let unit = m.map(|x| x / len);
                let q = Quadric::plane(unit, pa, config.boundary_weight * norm2(&e), false);
                quadric[a as usize].add_assign(&q);
                quadric[b as usize].add_assign(&q);
            }
        }
    }
    quadric
}

/// The faces around one vertex, inline up to a valence of 10: the link and flip checks read
/// these lists for every candidate, and an inline list saves the pointer chase to the heap.
type FaceList = smallvec::SmallVec<[u32; 10]>;

/// Why an edge cannot be collapsed now.
enum Reject {
    Link,
    Boundary,
    Flip,
    Quality,
}

/// The mutable mesh and the collapse queue.
pub(crate) struct Collapser<'c> {
    config: &'c DecimateConfig,
    /// Position and quadric of each vertex, side by side: an edge evaluation reads both, and
    /// keeping them in one record halves its cache misses.
    verts: Vec<Vert>,
    faces: Vec<[u32; 3]>,
    face_alive: Vec<bool>,
    vertex_faces: Vec<FaceList>,
    vertex_alive: Vec<bool>,
    boundary: Vec<bool>,
    /// Vertices that never move (empty: none); see [`Collapser::from_state`].
    locked: Vec<bool>,
    /// Collapse counter at the last change of each vertex (heap entries pushed earlier are
    /// stale).
    modified: Vec<u32>,
    /// Collapses so far in this sequence (the clock of `modified`).
    clock: u32,
    /// Vertex a removed vertex was merged into (itself while alive).
    parent: Vec<u32>,
    mark: Vec<u32>,
    stamp: u32,
    n_alive: usize,
    heap: CandidateQueue,
    counters: Counters,
}

impl<'c> Collapser<'c> {
    /// Sets up quadrics and adjacency for a mesh that passed [`crate::topology::validate`].
    pub(crate) fn new(
        triangles: &[[u32; 3]],
        positions: &[[f64; 3]],
        topo: &Topology,
        config: &'c DecimateConfig,
    ) -> Self {
        let quadrics = vertex_quadrics(triangles, positions, topo, config);
        let verts = positions
            .iter()
            .zip(quadrics)
            .map(|(&pos, quadric)| Vert { pos, quadric })
            .collect();
        Self::from_state(
            triangles.to_vec(),
            verts,
            topo.boundary_vertex.clone(),
            Vec::new(),
            config,
        )
    }

    /// A collapser over `faces` (every vertex in some face) with the given vertex records and
    /// boundary flags. Vertices flagged in `locked` (empty = none) never move: no edge touching
    /// one is collapsed, so a part of a larger mesh can be decimated on its own when the
    /// vertices it shares with the rest are locked.
    pub(crate) fn from_state(
        faces: Vec<[u32; 3]>,
        verts: Vec<Vert>,
        boundary: Vec<bool>,
        locked: Vec<bool>,
        config: &'c DecimateConfig,
    ) -> Self {
        let n = verts.len();
        let incidence = crate::topology::vertex_faces(n, &faces);
        let vertex_faces: Vec<FaceList> = (0..n)
            .into_par_iter()
            .map(|v| FaceList::from_slice(incidence.of(v)))
            .collect();
        let mut c = Self {
            config,
            verts,
            face_alive: vec![true; faces.len()],
            faces,
            vertex_faces,
            vertex_alive: vec![true; n],
            boundary,
            locked,
            modified: vec![0; n],
            clock: 0,
            parent: (0..n as u32).collect(),
            mark: vec![0; n],
            stamp: 0,
            n_alive: n,
            heap: CandidateQueue::default(),
            counters: Counters::default(),
        };
        c.push_all_edges();
        c
    }

    fn is_locked(&self, v: u32) -> bool {
        !self.locked.is_empty() && self.locked[v as usize]
    }

    /// The alive vertices' records, faces and boundary flags, compacted in increasing order,
    /// with each vertex's alive representative (as an index into the compacted vertices) —
    /// what a later collapser continues from.
    pub(crate) fn into_state(self) -> State {
        let (vertex_origin, faces, representative) = self.compact();
        let face_origin = (0..self.faces.len() as u32)
            .filter(|&f| self.face_alive[f as usize])
            .collect();
        State {
            verts: vertex_origin
                .iter()
                .map(|&v| self.verts[v as usize])
                .collect(),
            boundary: vertex_origin
                .iter()
                .map(|&v| self.boundary[v as usize])
                .collect(),
            vertex_origin,
            faces,
            face_origin,
            representative,
            counters: self.counters,
        }
    }

    /// Number of vertices still alive.
    #[cfg(test)]
    pub(crate) fn n_alive(&self) -> usize {
        self.n_alive
    }

    /// Counters so far.
    #[cfg(test)]
    pub(crate) fn counters(&self) -> Counters {
        self.counters
    }

    /// `Q/W` at the best placement for edge `(a, b)`, and that placement.
    fn evaluate(&self, a: u32, b: u32) -> (f64, Placement) {
        let (va, vb) = (&self.verts[a as usize], &self.verts[b as usize]);
        let q = va.quadric.sum(&vb.quadric);
        let p = place(&q, va.pos, vb.pos, self.config.optimal_placement);
        let cost = if q.w > 0.0 { p.cost / q.w } else { p.cost };
        (cost.max(0.0), p)
    }

    fn entry(&self, a: u32, b: u32) -> Entry {
        let (a, b) = if a < b { (a, b) } else { (b, a) };
        let (cost, _) = self.evaluate(a, b);
        Entry {
            // f32 keeps entries at 16 bytes; ties are broken by the ids.
            cost: (cost as f32).to_bits(),
            a,
            b,
            time: self.clock,
        }
    }

    /// Pushes every edge of the current mesh once (interior edges from their smaller endpoint,
    /// boundary edges from their origin), replacing the heap.
    fn push_all_edges(&mut self) {
        let edges: Vec<(u32, u32)> = (0..self.verts.len())
            .into_par_iter()
            .flat_map_iter(|v| {
                let v = v as u32;
                let faces = &self.vertex_faces[v as usize];
                let mut out = Vec::new();
                if self.vertex_alive[v as usize] && !self.is_locked(v) {
                    for &f in faces {
                        let (_, next, _) = crate::topology::rotate_to(self.faces[f as usize], v);
                        if self.is_locked(next) {
                            continue;
                        }
                        let twin = faces.iter().any(|&g| {
                            let (_, _, prev) =
                                crate::topology::rotate_to(self.faces[g as usize], v);
                            prev == next
                        });
                        if v < next || !twin {
                            out.push((v, next));
                        }
                    }
                }
                out
            })
            .collect();
        let entries: Vec<Entry> = edges.par_iter().map(|&(a, b)| self.entry(a, b)).collect();
        self.heap = CandidateQueue::new(entries);
    }

    fn next_stamp(&mut self) -> u32 {
        if self.stamp >= u32::MAX - 4 {
            self.mark.fill(0);
            self.stamp = 0;
        }
        self.stamp += 2;
        self.stamp
    }

    fn face_has(&self, f: u32, v: u32) -> bool {
        self.faces[f as usize].contains(&v)
    }

    /// Number of faces around `a` that contain `b`.
    fn shared_faces(&self, a: u32, b: u32) -> usize {
        self.vertex_faces[a as usize]
            .iter()
            .filter(|&&f| self.face_has(f, b))
            .count()
    }

    /// Whether a face `{a, c, d}` exists.
    fn has_face(&self, a: u32, c: u32, d: u32) -> bool {
        self.vertex_faces[a as usize]
            .iter()
            .any(|&f| self.face_has(f, c) && self.face_has(f, d))
    }

    /// The link condition of edge `(a, b)` with a virtual vertex coning off each boundary:
    /// the common neighbours of `a` and `b` are exactly the vertices opposite the edge, and
    /// no triangle `(x, c, d)` of the link of both exists.
    fn check_link(&mut self, a: u32, b: u32) -> Result<(), Reject> {
        let s = self.next_stamp();
        let mut opposite = [u32::MAX; 2];
        let mut n_opposite = 0;
        for &f in &self.vertex_faces[a as usize] {
            let t = self.faces[f as usize];
            for x in t {
                if x != a {
                    self.mark[x as usize] = s;
                }
            }
            if t.contains(&b) {
                if n_opposite == 2 {
                    return Err(Reject::Link);
                }
                opposite[n_opposite] = t.into_iter().find(|&x| x != a && x != b).unwrap_or(a);
                n_opposite += 1;
            }
        }
        let mut common = 0;
        for &f in &self.vertex_faces[b as usize] {
            for x in self.faces[f as usize] {
                if x != a && x != b && self.mark[x as usize] == s {
                    self.mark[x as usize] = s + 1;
                    common += 1;
                }
            }
        }
        match n_opposite {
            2 => {
                // Both ends on a boundary but the edge is interior: the virtual vertex is a
                // common neighbour, and the collapse would pinch the surface.
                if self.boundary[a as usize] && self.boundary[b as usize] {
                    return Err(Reject::Boundary);
                }
                if common != 2 {
                    return Err(Reject::Link);
                }
                let [c, d] = opposite;
                if self.has_face(a, c, d) && self.has_face(b, c, d) {
                    // A tetrahedron: collapsing it would leave a doubled triangle.
                    return Err(Reject::Link);
                }
            }
            1 => {
                if common != 1 {
                    return Err(Reject::Link);
                }
                let c = opposite[0];
                if self.shared_faces(a, c) == 1 && self.shared_faces(b, c) == 1 {
                    // The boundary loop is the triangle (a, b, c): it would vanish.
                    return Err(Reject::Boundary);
                }
            }
            _ => return Err(Reject::Link),
        }
        Ok(())
    }

    /// Normal flip and triangle quality of the faces that survive the collapse of `(a, b)`
    /// to position `p`.
    fn check_geometry(&self, a: u32, b: u32, p: [f64; 3]) -> Result<(), Reject> {
        let min_q = self.config.min_triangle_quality;
        let flip = self.config.flip_threshold;
        for (moving, other) in [(a, b), (b, a)] {
            for &f in &self.vertex_faces[moving as usize] {
                let t = self.faces[f as usize];
                if t.contains(&other) {
                    continue;
                }
                let old = t.map(|v| self.verts[v as usize].pos);
                let new = t.map(|v| {
                    if v == moving {
                        p
                    } else {
                        self.verts[v as usize].pos
                    }
                });
                let n0 = area_normal(old[0], old[1], old[2]);
                let n1 = area_normal(new[0], new[1], new[2]);
                let l0 = norm2(&n0).sqrt();
                let l1 = norm2(&n1).sqrt();
                if l1 == 0.0 {
                    return Err(Reject::Quality);
                }
                if l0 > 0.0 && dot(&n0, &n1) < flip * l0 * l1 {
                    return Err(Reject::Flip);
                }
                if min_q > 0.0 {
                    let q1 = triangle_quality(new[0], new[1], new[2]);
                    if q1 < min_q && q1 < triangle_quality(old[0], old[1], old[2]) {
                        return Err(Reject::Quality);
                    }
                }
            }
        }
        Ok(())
    }

    /// Merges `remove` into `keep` at `p`.
    fn collapse(&mut self, keep: u32, remove: u32, p: [f64; 3]) {
        let faces_r = std::mem::take(&mut self.vertex_faces[remove as usize]);
        for &f in &faces_r {
            let t = self.faces[f as usize];
            if t.contains(&keep) {
                self.face_alive[f as usize] = false;
                for x in t {
                    if x != remove {
                        let list = &mut self.vertex_faces[x as usize];
                        if let Some(i) = list.iter().position(|&g| g == f) {
                            list.swap_remove(i);
                        }
                    }
                }
            }
        }
        for &f in &faces_r {
            if self.face_alive[f as usize] {
                for x in &mut self.faces[f as usize] {
                    if *x == remove {
                        *x = keep;
                    }
                }
                self.vertex_faces[keep as usize].push(f);
            }
        }
        let (k, r) = (keep as usize, remove as usize);
        let qr = self.verts[r].quadric;
        self.verts[k].pos = p;
        self.verts[k].quadric.add_assign(&qr);
        self.boundary[k] |= self.boundary[r];
        self.clock += 1;
        self.modified[k] = self.clock;
        self.vertex_alive[r] = false;
        self.parent[r] = keep;
        self.n_alive -= 1;
        self.counters.collapses += 1;
        // Re-rank the edges around the merged vertex.
        let s = self.next_stamp();
        self.mark[k] = s;
        let mut neighbours = Vec::with_capacity(12);
        for &f in &self.vertex_faces[k] {
            for x in self.faces[f as usize] {
                if self.mark[x as usize] != s {
                    self.mark[x as usize] = s;
                    neighbours.push(x);
                }
            }
        }
        for w in neighbours {
            if !self.is_locked(w) {
                let e = self.entry(keep, w);
                self.heap.push(e);
            }
        }
    }

    /// Collapses until `n_alive <= target_vertices` or the next error exceeds `max_error`
    /// (absolute length), or no valid collapse is left. Returns whether the vertex target was
    /// met (always `true` for a pure error target, `target_vertices = 0`, that stopped on the
    /// error bound).
    pub(crate) fn run(&mut self, target_vertices: usize, max_error: f64) -> bool {
        let max_cost = max_error * max_error;
        loop {
            let mut collapsed_this_pass = 0usize;
            while self.n_alive > target_vertices {
                let (alive, modified) = (&self.vertex_alive, &self.modified);
                let Some(e) = self.heap.pop(|e| {
                    !alive[e.a as usize]
                        || !alive[e.b as usize]
                        || modified[e.a as usize] > e.time
                        || modified[e.b as usize] > e.time
                }) else {
                    break;
                };
                let (a, b) = (e.a, e.b);
                if !self.vertex_alive[a as usize]
                    || !self.vertex_alive[b as usize]
                    || self.modified[a as usize] > e.time
                    || self.modified[b as usize] > e.time
                {
                    continue;
                }
                let (cost, placement) = self.evaluate(a, b);
                if cost > max_cost {
                    // Everything left costs more: the error target is met.
                    self.heap.push(e);
                    return target_vertices == 0;
                }
                let verdict = self
                    .check_link(a, b)
                    .and_then(|()| self.check_geometry(a, b, placement.position));
                match verdict {
                    Ok(()) => {
                        let (keep, remove) = if placement.keep_a { (a, b) } else { (b, a) };
                        self.counters.max_error = self.counters.max_error.max(cost.sqrt());
                        self.collapse(keep, remove, placement.position);
                        collapsed_this_pass += 1;
                    }
                    Err(Reject::Link) => self.counters.rejected_link += 1,
                    Err(Reject::Boundary) => self.counters.rejected_boundary += 1,
                    Err(Reject::Flip) => self.counters.rejected_flip += 1,
                    Err(Reject::Quality) => self.counters.rejected_quality += 1,
                }
            }
            if self.n_alive <= target_vertices {
                return true;
            }
            if collapsed_this_pass == 0 {
                return target_vertices == 0 && max_error.is_finite();
            }
            // Some rejected edges may be valid now that their neighbourhood moved.
            self.push_all_edges();
        }
    }

    /// The current mesh, compacted: alive vertices in increasing input order, alive faces in
    /// increasing input order.
    pub(crate) fn snapshot(&self) -> Snapshot {
        let (vertex_origin, triangles, representative) = self.compact();
        Snapshot {
            positions: vertex_origin
                .iter()
                .map(|&v| self.verts[v as usize].pos)
                .collect(),
            triangles,
            representative,
            counters: self.counters,
        }
    }

    /// The alive vertices (their collapser indices, increasing), the alive faces over the
    /// compacted numbering (in increasing face order), and every vertex's alive root in that
    /// numbering.
    fn compact(&self) -> (Vec<u32>, Vec<[u32; 3]>, Vec<u32>) {
        let n = self.verts.len();
        let mut new_index = vec![u32::MAX; n];
        let mut vertex_origin = Vec::with_capacity(self.n_alive);
        for v in 0..n {
            if self.vertex_alive[v] {
                new_index[v] = vertex_origin.len() as u32;
                vertex_origin.push(v as u32);
            }
        }
        let triangles: Vec<[u32; 3]> = self
            .faces
            .iter()
            .zip(&self.face_alive)
            .filter(|&(_, &alive)| alive)
            .map(|(t, _)| t.map(|v| new_index[v as usize]))
            .collect();
        // Follow parent chains to the alive root; chains are short on average, and each
        // vertex's root is memoized as the chain is resolved in increasing vertex order.
        let mut root = vec![u32::MAX; n];
        for v in 0..n {
            let mut r = v;
            let mut path = Vec::new();
            while !self.vertex_alive[r] && root[r] == u32::MAX {
                path.push(r);
                r = self.parent[r] as usize;
            }
            let top = if self.vertex_alive[r] {
                r as u32
            } else {
                root[r]
            };
            for x in path {
                root[x] = top;
            }
            root[v] = top;
        }
        let representative = root.iter().map(|&r| new_index[r as usize]).collect();
        (vertex_origin, triangles, representative)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::topology::validate;

    /// Octahedron: 6 vertices, 8 faces, closed genus 0.
    fn octahedron() -> (Vec<[u32; 3]>, Vec<[f64; 3]>) {
        let o = imseg_halfedge::generators::octahedron();
        (o.triangles, o.positions)
    }

    #[test]
    fn octahedron_stops_at_a_tetrahedron() {
        let (t, p) = octahedron();
        let topo = validate(&t, &p).unwrap();
        let config = DecimateConfig {
            min_triangle_quality: 0.0,
            flip_threshold: -1.0 + 1e-9,
            ..DecimateConfig::default()
        };
        let mut c = Collapser::new(&t, &p, &topo, &config);
        let reached = c.run(1, f64::INFINITY);
        assert!(!reached);
        assert_eq!(c.n_alive(), 4);
        let s = c.snapshot();
        assert_eq!(s.triangles.len(), 4);
        assert!(c.counters().rejected_link > 0);
    }
}
