//! Cleaning a triangle soup into input that [`crate::HalfedgeMesh::from_triangles`] accepts.
//!
//! Stages, in order (each counted in the [`CleanReport`]):
//! 1. **Check** indices (out of range: error) and coordinates of referenced vertices
//!    (NaN/inf: error).
//! 2. **Weld** exactly coincident vertices (opt-in; `-0.0 == 0.0`).
//! 3. **Drop degenerate faces**: repeated indices (always, a halfedge mesh cannot hold them) and
//!    zero area below a tolerance relative to the bounding-box diagonal (optional).
//! 4. **Drop duplicate faces**: the same vertex set as an earlier face, whatever the orientation.
//! 5. **Split non-manifold edges** (more than two faces) by keeping two faces glued and
//!    detaching the rest, and **split non-manifold vertices** (several fans) by giving each fan
//!    its own copy of the vertex. Or, with [`NonManifoldPolicy::Reject`], report the first one
//!    as a named error.
//! 6. **Orient** each connected component consistently, flipping the minority of faces; a
//!    non-orientable component (Möbius strip) is an error. Closed components with negative
//!    signed volume (inside-out scans) are then reversed as a whole, so normals point out.
//! 7. **Drop unreferenced vertices** and renumber, keeping maps in both directions.
//!
//! Everything is deterministic: ties are broken by input face and vertex order, never by hash
//! order. The splitting follows the usual "cut and re-fan" repair (Guéziec, Taubin, Lazarus and
//! Horn, "Cutting and stitching: converting sets of polygons to manifold surfaces", IEEE TVCG
//! 7(2), 2001), restricted to cutting.

use crate::manifold::ManifoldMesh;
use crate::mesh::sorted_sides;
use crate::union_find::{ParityUnionFind, UnionFind};
use crate::{FaceId, MeshError, TriangleSoup, VertexId};

const NONE: u32 = u32::MAX;

/// What [`clean()`] does with edges shared by more than two faces and vertices whose faces form
/// several fans.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NonManifoldPolicy {
    /// Cut the surface so it becomes manifold: on an edge with more than two faces, the first
    /// face in input order stays glued to the first later face that traverses the edge in the
    /// opposite direction (or to the second face when none does); the other faces are detached.
    /// Then every vertex gets one copy per fan of faces around it.
    #[default]
    Split,
    /// Return [`MeshError::NonManifoldEdge`] or [`MeshError::NonManifoldVertex`] for the first
    /// offending element (lowest vertex pair, then lowest vertex).
    Reject,
}

/// Options of [`clean()`]. Construct with `CleanConfig::default()` and set fields.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct CleanConfig {
    /// Merge vertices with bit-for-bit equal coordinates (`-0.0` equals `0.0`) into the one
    /// with the lowest index. Default `false`: files with split vertices along seams (normals,
    /// texture coordinates) then stay split, which is what the file says.
    pub weld_exact: bool,
    /// Drop faces with three distinct vertices whose area is at most
    /// `area_tolerance · d²`, where `d` is the bounding-box diagonal of the referenced vertices.
    /// Default `true`. (Faces repeating a vertex are always dropped.)
    pub drop_degenerate: bool,
    /// Relative area tolerance for `drop_degenerate`, dimensionless. Default `1e-14`: on a unit
    /// mesh a triangle of area `1e-14` has sides near `1e-7`, which is where cotangent weights
    /// stop carrying information in `f64`.
    pub area_tolerance: f64,
    /// Drop faces with the same vertex set as an earlier face (either orientation). Default
    /// `true`.
    pub drop_duplicates: bool,
    /// What to do with non-manifold edges and vertices. Default [`NonManifoldPolicy::Split`].
    pub non_manifold: NonManifoldPolicy,
    /// Make the orientation consistent in each connected component by flipping the faces that
    /// disagree with the majority (ties keep the lowest-numbered face). Default `true`. When
    /// `false`, inconsistent faces are left alone and
    /// [`crate::HalfedgeMesh::from_triangles`] will reject them.
    pub orient: bool,
    /// With `orient`, also reverse every closed component whose signed volume is negative, so
    /// that normals point outwards (as in inside-out scans). Default `true`. Open components
    /// have no inside and keep the majority orientation.
    pub outward: bool,
}

impl Default for CleanConfig {
    fn default() -> Self {
        Self {
            weld_exact: false,
            drop_degenerate: true,
            area_tolerance: 1e-14,
            drop_duplicates: true,
            non_manifold: NonManifoldPolicy::Split,
            orient: true,
            outward: true,
        }
    }
}

/// What [`clean()`] changed, with index maps between the input and the clean numbering.
///
/// Vertex accounting: every input vertex is exactly one of kept, welded or unreferenced, so
/// `n_input_vertices = kept + welded_vertices + unreferenced_vertices`, and the clean mesh has
/// `kept + vertices_added` vertices.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct CleanReport {
    /// Vertices of the input soup.
    pub n_input_vertices: usize,
    /// Faces of the input soup.
    pub n_input_faces: usize,
    /// Input vertices merged into an earlier coincident vertex (only with `weld_exact`), whose
    /// group survives.
    pub welded_vertices: usize,
    /// Faces dropped as degenerate: `repeated_index_faces + zero_area_faces`.
    pub degenerate_faces: usize,
    /// Faces dropped because they repeat a vertex (after welding).
    pub repeated_index_faces: usize,
    /// Faces dropped because their area is below the tolerance.
    pub zero_area_faces: usize,
    /// Faces dropped because an earlier face has the same vertex set.
    pub duplicate_faces: usize,
    /// Input vertices used by no surviving face (they map to `None` in `input_vertex`).
    pub unreferenced_vertices: usize,
    /// Edges that had more than two faces and were cut.
    pub non_manifold_edges_split: usize,
    /// Vertices whose faces formed more than one fan even before any edge was cut (bow-ties),
    /// and were split.
    pub non_manifold_vertices_split: usize,
    /// Vertex copies created by all splitting (edge cuts and bow-ties).
    pub vertices_added: usize,
    /// Faces whose orientation was reversed (corners 1 and 2 swapped), including those of
    /// reversed components.
    pub faces_flipped: usize,
    /// Closed components that were inside out (negative signed volume) and were reversed as a
    /// whole (with `outward`).
    pub components_reversed: usize,
    /// Input vertex of each clean vertex, `#V_clean` entries. Copies made by splitting map to
    /// the same input vertex as the original; welded vertices map to the lowest index of the
    /// group.
    pub vertex_origin: Vec<u32>,
    /// A clean vertex for each input vertex, `#V_input` entries; welded vertices point to their
    /// group's clean vertex, split vertices to the copy that kept the first fan, and dropped
    /// vertices are `None`. Use it to carry per-vertex results back to the input numbering.
    pub input_vertex: Vec<Option<u32>>,
    /// Input face of each clean face, `#F_clean` entries, increasing (faces keep file order).
    pub face_origin: Vec<u32>,
}

impl CleanReport {
    /// Number of repairs of every kind (welds, dropped faces and vertices, splits, flips).
    #[must_use]
    pub fn n_repairs(&self) -> usize {
        self.welded_vertices
            + self.degenerate_faces
            + self.duplicate_faces
            + self.unreferenced_vertices
            + self.non_manifold_edges_split
            + self.non_manifold_vertices_split
            + self.faces_flipped
    }

    /// Whether the input was already clean (no repair at all).
    #[must_use]
    pub fn is_clean(&self) -> bool {
        self.n_repairs() == 0
    }
}

/// The result of [`clean()`]: the validated mesh, and what was done to get it.
#[derive(Clone, Debug, PartialEq)]
pub struct Cleaned {
    /// The clean mesh: manifold, without degenerate, duplicate or unreferenced elements, and
    /// consistently oriented when `orient` was set (which
    /// [`crate::HalfedgeMesh::from_triangles`] then accepts).
    pub mesh: ManifoldMesh,
    /// Counts of every repair and the index maps.
    pub report: CleanReport,
}

/// Cleans `soup` into a manifold, consistently oriented triangle list (see the module docs for
/// the stages). Runs in O(#F log #F + #V log #V).
///
/// # Errors
/// Errors name elements in the input numbering (welded vertices by their group's lowest index):
/// - [`MeshError::IndexOutOfRange`], [`MeshError::NonFiniteCoordinate`]: bad input;
/// - [`MeshError::NonManifoldEdge`], [`MeshError::NonManifoldVertex`]: only with
///   [`NonManifoldPolicy::Reject`];
/// - [`MeshError::NonOrientable`]: a component cannot be oriented (only with `orient`);
/// - [`MeshError::Empty`]: no face survives.
///
/// # Panics
/// If `3 · #F` does not fit in `u32` (over 1.4 billion faces; ids are `u32`).
pub fn clean(soup: &TriangleSoup, config: &CleanConfig) -> Result<Cleaned, MeshError> {
    clean_with(soup, config, true)
}

/// [`clean()`], with the orientation shortcut of stage 6 on or off (off: the parity union-find
/// decides everything; the tests check that both give the same result).
fn clean_with(
    soup: &TriangleSoup,
    config: &CleanConfig,
    shortcut: bool,
) -> Result<Cleaned, MeshError> {
    let n_in = soup.positions.len();
    let mut report = CleanReport {
        n_input_vertices: n_in,
        n_input_faces: soup.triangles.len(),
        ..CleanReport::default()
    };

    let referenced = check_input(soup)?;
    let rep = if config.weld_exact {
        weld_exact(&soup.positions, &referenced)
    } else {
        (0..n_in as u32).collect()
    };

    let (mut faces, mut origin) = drop_degenerate(soup, &rep, &referenced, config, &mut report);
    if config.drop_duplicates {
        drop_duplicates(&mut faces, &mut origin, n_in, &mut report);
    }
    if faces.is_empty() {
        return Err(MeshError::Empty);
    }

    // Working vertex ids: input ids, then copies appended; `work_origin` maps back.
    let mut work_origin: Vec<u32> = (0..n_in as u32).collect();
    let sides = make_manifold(
        &mut faces,
        &origin,
        &mut work_origin,
        config.non_manifold,
        &mut report,
    )?;
    if config.orient {
        let position = |w: u32| soup.positions[work_origin[w as usize] as usize];
        orient(
            &mut faces,
            &sides,
            &origin,
            work_origin.len(),
            shortcut,
            config.outward,
            position,
            &mut report,
        )?;
    }

    // Renumber the referenced working vertices in increasing working order.
    let mut new_id = vec![NONE; work_origin.len()];
    for t in &faces {
        for &v in t {
            new_id[v as usize] = 0;
        }
    }
    let mut vertex_origin = Vec::new();
    for (w, id) in new_id.iter_mut().enumerate() {
        if *id == 0 {
            *id = vertex_origin.len() as u32;
            vertex_origin.push(work_origin[w]);
        }
    }
    for t in &mut faces {
        for v in t.iter_mut() {
            *v = new_id[*v as usize];
        }
    }
    let mut first_clean = vec![None; n_in];
    for (k, &o) in vertex_origin.iter().enumerate() {
        first_clean[o as usize].get_or_insert(k as u32);
    }
    let input_vertex: Vec<Option<u32>> = (0..n_in).map(|i| first_clean[rep[i] as usize]).collect();
    report.welded_vertices = (0..n_in)
        .filter(|&i| rep[i] as usize != i && input_vertex[i].is_some())
        .count();
    report.unreferenced_vertices = input_vertex.iter().filter(|x| x.is_none()).count();
    let n_kept = n_in - report.welded_vertices - report.unreferenced_vertices;
    report.vertices_added = vertex_origin.len() - n_kept;

    let positions = vertex_origin
        .iter()
        .map(|&o| soup.positions[o as usize])
        .collect();
    report.vertex_origin = vertex_origin;
    report.input_vertex = input_vertex;
    report.face_origin = origin;
    Ok(Cleaned {
        mesh: ManifoldMesh::trusted(positions, faces),
        report,
    })
}

/// Stage 1: range check of every index and finiteness of every referenced vertex. Returns
/// which vertices are referenced.
fn check_input(soup: &TriangleSoup) -> Result<Vec<bool>, MeshError> {
    let n = soup.positions.len();
    let mut referenced = vec![false; n];
    for (f, t) in soup.triangles.iter().enumerate() {
        for &index in t {
            if index as usize >= n {
                return Err(MeshError::IndexOutOfRange {
                    face: FaceId::new(f),
                    index,
                    n_vertices: n,
                });
            }
            referenced[index as usize] = true;
        }
    }
    for (v, p) in soup.positions.iter().enumerate() {
        if referenced[v] && !p.iter().all(|x| x.is_finite()) {
            return Err(MeshError::NonFiniteCoordinate {
                vertex: VertexId::new(v),
            });
        }
    }
    Ok(referenced)
}

/// Stage 2: the representative (lowest index among exactly equal referenced positions) of
/// every vertex; unreferenced vertices represent themselves.
fn weld_exact(positions: &[[f64; 3]], referenced: &[bool]) -> Vec<u32> {
    let mut rep: Vec<u32> = (0..positions.len() as u32).collect();
    let mut order: Vec<u32> = (0..positions.len() as u32)
        .filter(|&v| referenced[v as usize])
        .collect();
    // Coordinates are finite here, so `partial_cmp` is total; -0.0 and 0.0 compare equal.
    let cmp = |a: &[f64; 3], b: &[f64; 3]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| x.partial_cmp(y).expect("finite coordinates"))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    };
    order.sort_by(|&a, &b| cmp(&positions[a as usize], &positions[b as usize]).then(a.cmp(&b)));
    let mut i = 0;
    while i < order.len() {
        let first = order[i];
        let mut j = i + 1;
        while j < order.len()
            && cmp(&positions[order[j] as usize], &positions[first as usize]).is_eq()
        {
            rep[order[j] as usize] = first;
            j += 1;
        }
        i = j;
    }
    rep
}

/// Stage 3: remaps faces through `rep` and drops degenerate ones. Returns the surviving faces
/// and their input face indices.
fn drop_degenerate(
    soup: &TriangleSoup,
    rep: &[u32],
    referenced: &[bool],
    config: &CleanConfig,
    report: &mut CleanReport,
) -> (Vec<[u32; 3]>, Vec<u32>) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (p, _) in soup.positions.iter().zip(referenced).filter(|(_, r)| **r) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    // Both sides of the area test at unit scale (a power of two, exact), so that the test
    // decides the same for a mesh at any scale: no underflow to zero near 1e-160, no overflow.
    let s = crate::geometry::power_of_two_scale(&lo, &hi);
    let diag2: f64 = (0..3).map(|k| ((hi[k] - lo[k]) * s).powi(2)).sum();
    let min_area = config.area_tolerance * if diag2.is_finite() { diag2 } else { 0.0 };

    let mut faces = Vec::with_capacity(soup.triangles.len());
    let mut origin = Vec::with_capacity(soup.triangles.len());
    for (f, t) in soup.triangles.iter().enumerate() {
        let t = t.map(|v| rep[v as usize]);
        if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
            report.repeated_index_faces += 1;
            continue;
        }
        if config.drop_degenerate {
            let p = t.map(|v| soup.positions[v as usize]);
            if crate::geometry::triangle_area_scaled(&p[0], &p[1], &p[2], s) <= min_area {
                report.zero_area_faces += 1;
                continue;
            }
        }
        faces.push(t);
        origin.push(f as u32);
    }
    report.degenerate_faces = report.repeated_index_faces + report.zero_area_faces;
    (faces, origin)
}

/// Stage 4: keeps the first face of every vertex set.
///
/// Faces are bucketed by their smallest vertex (a counting sort) and only the few faces of a
/// bucket are compared: O(#F) for bounded valence, where one comparison sort of all faces
/// was the slowest step of cleaning a million-vertex mesh.
fn drop_duplicates(
    faces: &mut Vec<[u32; 3]>,
    origin: &mut Vec<u32>,
    n_vertices: usize,
    report: &mut CleanReport,
) {
    let keys: Vec<[u32; 3]> = faces
        .iter()
        .map(|t| {
            let mut s = *t;
            s.sort_unstable();
            s
        })
        .collect();
    let mut start = vec![0usize; n_vertices + 1];
    for k in &keys {
        start[k[0] as usize + 1] += 1;
    }
    for v in 0..n_vertices {
        start[v + 1] += start[v];
    }
    // Filled in increasing face order, so each bucket lists its faces in input order.
    let mut fill = start.clone();
    let mut bucket = vec![0u32; keys.len()];
    for (f, k) in keys.iter().enumerate() {
        bucket[fill[k[0] as usize]] = f as u32;
        fill[k[0] as usize] += 1;
    }
    let mut keep = vec![true; faces.len()];
    for v in 0..n_vertices {
        let b = &mut bucket[start[v]..start[v + 1]];
        if b.len() < 2 {
            continue;
        }
        // Stable: equal vertex sets stay in input order, and the first one is kept.
        b.sort_by_key(|&f| keys[f as usize]);
        for w in b.windows(2) {
            if keys[w[0] as usize] == keys[w[1] as usize] {
                keep[w[1] as usize] = false;
            }
        }
    }
    let mut i = 0;
    faces.retain(|_| {
        i += 1;
        keep[i - 1]
    });
    let mut i = 0;
    origin.retain(|_| {
        i += 1;
        keep[i - 1]
    });
    report.duplicate_faces = keep.iter().filter(|k| !**k).count();
}

/// Ranges of `sides` that share an undirected edge.
fn edge_groups(sides: &[(u32, u32, u32)]) -> Vec<std::ops::Range<usize>> {
    let mut groups = Vec::new();
    let mut s = 0;
    while s < sides.len() {
        let mut e = s + 1;
        while e < sides.len() && sides[e].0 == sides[s].0 && sides[e].1 == sides[s].1 {
            e += 1;
        }
        groups.push(s..e);
        s = e;
    }
    groups
}

/// Tail vertex of side `3f + i`.
fn side_tail(faces: &[[u32; 3]], side: u32) -> u32 {
    faces[(side / 3) as usize][(side % 3) as usize]
}

/// The two sides of a group that stay glued: the first side, and the first later side running
/// the other way (or the second side when none does).
fn glued_pair(faces: &[[u32; 3]], group: &[(u32, u32, u32)]) -> (u32, u32) {
    let first = group[0].2;
    let t0 = side_tail(faces, first);
    let partner = group[1..]
        .iter()
        .map(|s| s.2)
        .find(|&s| side_tail(faces, s) != t0)
        .unwrap_or(group[1].2);
    (first, partner)
}

/// Union-find over face corners `3f + i`.
struct Corners(UnionFind);

impl Corners {
    fn new(n: usize) -> Self {
        Self(UnionFind::new(n))
    }

    fn find(&mut self, x: u32) -> u32 {
        self.0.find(x)
    }

    fn union(&mut self, a: u32, b: u32) {
        self.0.union(a, b);
    }

    /// Joins the corners of two faces glued along sides `s` and `p` (same undirected edge).
    /// Side `3f + i` runs from corner `3f + i` to the next corner of its face, so the corners
    /// follow from the side ids and one comparison of the tails (faces hold three distinct
    /// vertices after stage 3).
    fn glue(&mut self, faces: &[[u32; 3]], s: u32, p: u32) {
        let next = |c: u32| c - c % 3 + (c % 3 + 1) % 3;
        let (s_head, p_head) = (next(s), next(p));
        if side_tail(faces, s) == side_tail(faces, p) {
            self.union(s, p);
            self.union(s_head, p_head);
        } else {
            self.union(s, p_head);
            self.union(s_head, p);
        }
    }
}

/// The corner id of vertex `v` in face `f`.
fn corner_of(faces: &[[u32; 3]], f: usize, v: u32) -> u32 {
    let i = faces[f]
        .iter()
        .position(|&x| x == v)
        .expect("vertex of face");
    (3 * f + i) as u32
}

/// The edges of the faces after stage 5.
struct Sides {
    /// Sorted sides (see [`sorted_sides`]).
    sides: Vec<(u32, u32, u32)>,
    /// Ranges of `sides` on one undirected edge (see [`edge_groups`]).
    groups: Vec<std::ops::Range<usize>>,
    /// Whether the faces were manifold already (nothing cut or split).
    untouched: bool,
}

/// Stage 5: cuts non-manifold edges and splits multi-fan vertices (or rejects them). Returns
/// the sides of the resulting faces.
fn make_manifold(
    faces: &mut [[u32; 3]],
    origin: &[u32],
    work_origin: &mut Vec<u32>,
    policy: NonManifoldPolicy,
    report: &mut CleanReport,
) -> Result<Sides, MeshError> {
    let sides = sorted_sides(faces, work_origin.len());
    let groups = edge_groups(&sides);
    // Bow-ties are counted against the uncut surface: all faces on an edge joined.
    let mut joined = Corners::new(3 * faces.len());
    for g in &groups {
        for s in &sides[g.start + 1..g.end] {
            joined.glue(faces, sides[g.start].2, s.2);
        }
    }
    let fans_before = count_fans(faces, &mut joined, work_origin.len());
    let n_nm_edges = groups.iter().filter(|g| g.len() > 2).count();
    let n_nm_vertices = fans_before.iter().filter(|&&n| n > 1).count();

    if policy == NonManifoldPolicy::Reject {
        if let Some(g) = groups.iter().find(|g| g.len() > 2) {
            let mut fs: Vec<FaceId> = sides[g.clone()]
                .iter()
                .map(|s| FaceId(origin[(s.2 / 3) as usize]))
                .collect();
            fs.sort_unstable();
            return Err(MeshError::NonManifoldEdge {
                a: VertexId(sides[g.start].0),
                b: VertexId(sides[g.start].1),
                faces: fs,
            });
        }
        if let Some(v) = fans_before.iter().position(|&n| n > 1) {
            return Err(MeshError::NonManifoldVertex {
                vertex: VertexId::new(v),
                n_fans: fans_before[v],
            });
        }
        return Ok(Sides {
            sides,
            groups,
            untouched: true,
        });
    }
    report.non_manifold_edges_split = n_nm_edges;
    report.non_manifold_vertices_split = n_nm_vertices;
    if n_nm_edges == 0 && n_nm_vertices == 0 {
        return Ok(Sides {
            sides,
            groups,
            untouched: true,
        });
    }

    let mut sides = sides;
    let mut groups = groups;
    loop {
        let mut cut = Corners::new(3 * faces.len());
        for g in groups.iter().filter(|g| g.len() > 1) {
            let (s, p) = glued_pair(faces, &sides[g.clone()]);
            cut.glue(faces, s, p);
        }
        split_fans(faces, &mut cut, work_origin);

        sides = sorted_sides(faces, work_origin.len());
        groups = edge_groups(&sides);
        if groups.iter().all(|g| g.len() <= 2) {
            return Ok(Sides {
                sides,
                groups,
                untouched: false,
            });
        }
        // A detached face can still be in the glued pair's fan at both ends when the fans wrap
        // around; give such faces a private copy of the lower endpoint and re-fan.
        for g in groups.iter().filter(|g| g.len() > 2) {
            let (s, p) = glued_pair(faces, &sides[g.clone()]);
            let a = sides[g.start].0;
            for side in &sides[g.clone()] {
                if side.2 != s && side.2 != p {
                    let f = (side.2 / 3) as usize;
                    let c = corner_of(faces, f, a) as usize;
                    faces[f][c % 3] = work_origin.len() as u32;
                    work_origin.push(work_origin[a as usize]);
                }
            }
        }
        sides = sorted_sides(faces, work_origin.len());
        groups = edge_groups(&sides);
    }
}

/// Number of fans (corner sets) at each vertex under the gluing in `uf`.
fn count_fans(faces: &[[u32; 3]], uf: &mut Corners, n_vertices: usize) -> Vec<usize> {
    let mut fans = vec![0usize; n_vertices];
    for c in 0..3 * faces.len() as u32 {
        if uf.find(c) == c {
            fans[faces[(c / 3) as usize][(c % 3) as usize] as usize] += 1;
        }
    }
    fans
}

/// Gives every fan but the first (by lowest corner) of each vertex a new vertex copy.
fn split_fans(faces: &mut [[u32; 3]], uf: &mut Corners, work_origin: &mut Vec<u32>) {
    let n_corners = 3 * faces.len();
    let mut fan_vertex = vec![NONE; n_corners];
    let mut vertex_taken = vec![false; work_origin.len()];
    for c in 0..n_corners {
        let root = uf.find(c as u32) as usize;
        let (f, i) = (c / 3, c % 3);
        let v = faces[f][i];
        if fan_vertex[root] == NONE {
            fan_vertex[root] = if vertex_taken[v as usize] {
                work_origin.push(work_origin[v as usize]);
                (work_origin.len() - 1) as u32
            } else {
                vertex_taken[v as usize] = true;
                v
            };
        }
        faces[f][i] = fan_vertex[root];
    }
}

/// Stage 6: flips the minority orientation of each face-connected component, then (with
/// `outward`) reverses closed components of negative signed volume.
///
/// Components and relative orientations come from one union-find with parities over the
/// edges with two faces (all edges have at most two after stage 5): a face's parity says
/// whether it must be flipped relative to its component's lowest face. No adjacency lists or
/// queues are built, which keeps this stage memory-light on meshes with millions of faces.
/// When stage 5 found the faces manifold and every edge with two faces runs both ways (the
/// usual input), no face needs flipping, and the components come from a union-find over the
/// vertices instead (every vertex is a single fan, so faces sharing a vertex are connected
/// through edges): half the elements, visited in face order.
fn orient(
    faces: &mut [[u32; 3]],
    sides: &Sides,
    origin: &[u32],
    n_vertices: usize,
    shortcut: bool,
    outward: bool,
    position: impl Fn(u32) -> [f64; 3],
    report: &mut CleanReport,
) -> Result<(), MeshError> {
    let n = faces.len();
    let (groups, sides_list) = (&sides.groups, &sides.sides);
    let consistent = shortcut
        && sides.untouched
        && groups.iter().all(|g| {
            g.len() != 2
                || side_tail(faces, sides_list[g.start].2)
                    != side_tail(faces, sides_list[g.start + 1].2)
        });
    if consistent && !outward {
        return Ok(());
    }
    let (root, flip) = if consistent {
        (vertex_components(faces, n_vertices), vec![false; n])
    } else {
        majority_flips(faces, sides_list, groups, origin)?
    };
    let mut closed = vec![true; n];
    for g in groups.iter().filter(|g| g.len() == 1) {
        let f = (sides_list[g.start].2 / 3) as usize;
        closed[root[f] as usize] = false;
    }
    let mut reverse = vec![false; n];
    if outward {
        let mut six_v = vec![0.0f64; n];
        for f in 0..n {
            let r = root[f] as usize;
            if !closed[r] {
                continue;
            }
            // Measured from a vertex of the component to limit cancellation far from the origin.
            let o = position(faces[r][0]);
            let mut t = faces[f];
            if flip[f] {
                t.swap(1, 2);
            }
            let [a, b, c] = t.map(|v| crate::geometry::vector(&o, &position(v)));
            six_v[r] += crate::geometry::dot(&a, &crate::geometry::cross(&b, &c));
        }
        for r in 0..n {
            if root[r] as usize == r && closed[r] && six_v[r] < 0.0 {
                reverse[r] = true;
                report.components_reversed += 1;
            }
        }
    }
    for (f, t) in faces.iter_mut().enumerate() {
        if flip[f] != reverse[root[f] as usize] {
            t.swap(1, 2);
            report.faces_flipped += 1;
        }
    }
    Ok(())
}

/// The lowest face of each face's component, for faces in which every vertex is one fan.
fn vertex_components(faces: &[[u32; 3]], n_vertices: usize) -> Vec<u32> {
    let mut uf = UnionFind::new(n_vertices);
    for t in faces {
        uf.union(t[0], t[1]);
        uf.union(t[0], t[2]);
    }
    let mut lowest = vec![NONE; n_vertices];
    faces
        .iter()
        .enumerate()
        .map(|(f, t)| {
            let r = uf.find(t[0]) as usize;
            if lowest[r] == NONE {
                lowest[r] = f as u32;
            }
            lowest[r]
        })
        .collect()
}

/// The lowest face of each face's component and whether the face is flipped (the minority
/// orientation of its component; on a tie the lowest face keeps its own).
fn majority_flips(
    faces: &[[u32; 3]],
    sides: &[(u32, u32, u32)],
    groups: &[std::ops::Range<usize>],
    origin: &[u32],
) -> Result<(Vec<u32>, Vec<bool>), MeshError> {
    let n = faces.len();
    let mut uf = ParityUnionFind::new(n);
    for g in groups {
        match g.len() {
            1 => {}
            2 => {
                let (s, p) = (sides[g.start].2, sides[g.start + 1].2);
                // Two faces traversing the edge the same way need opposite parities.
                let same = u8::from(side_tail(faces, s) == side_tail(faces, p));
                let (f, q) = (s / 3, p / 3);
                if !uf.union(f, q, same) {
                    return Err(non_orientable(n, sides, groups, origin, q));
                }
            }
            _ => unreachable!("stage 5 leaves at most two faces per edge"),
        }
    }
    // Roots are the lowest face of their component, so per-root tallies index components.
    let mut parity = vec![0u8; n];
    let mut root = vec![0u32; n];
    let mut ones = vec![0usize; n];
    let mut size = vec![0usize; n];
    for f in 0..n {
        let (r, p) = uf.find(f as u32);
        root[f] = r;
        parity[f] = p;
        ones[r as usize] += usize::from(p);
        size[r as usize] += 1;
    }
    let flip = (0..n)
        .map(|f| {
            let r = root[f] as usize;
            let flip_parity = u8::from(2 * ones[r] <= size[r]);
            parity[f] == flip_parity
        })
        .collect();
    Ok((root, flip))
}

/// The error for an orientation contradiction found at face `face`: numbers the components
/// (by lowest face, over all two-face edges) to name the one holding it.
fn non_orientable(
    n: usize,
    sides: &[(u32, u32, u32)],
    groups: &[std::ops::Range<usize>],
    origin: &[u32],
    face: u32,
) -> MeshError {
    let mut uf = UnionFind::new(n);
    for g in groups.iter().filter(|g| g.len() == 2) {
        // Plain merging, ignoring parities: only the partition into components matters here.
        uf.union(sides[g.start].2 / 3, sides[g.start + 1].2 / 3);
    }
    let target = uf.find(face);
    let component = (0..n as u32)
        .filter(|&f| uf.find(f) == f && f < target)
        .count();
    MeshError::NonOrientable {
        component,
        face: FaceId(origin[face as usize]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weld_picks_lowest_index_and_merges_signed_zero() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [-0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
        ];
        let rep = weld_exact(&p, &[true, true, true, true]);
        assert_eq!(rep, vec![0, 1, 0, 1]);
        let rep = weld_exact(&p, &[true, true, false, true]);
        assert_eq!(rep, vec![0, 1, 2, 1]);
    }

    #[test]
    fn glued_pair_prefers_opposite_direction() {
        // Edge (0, 1) in faces 0 (0->1), 1 (0->1), 2 (1->0).
        let faces = [[0, 1, 2], [0, 1, 3], [1, 0, 4]];
        let sides = sorted_sides(&faces, 5);
        let g = edge_groups(&sides)
            .into_iter()
            .find(|g| g.len() == 3)
            .unwrap();
        assert_eq!(glued_pair(&faces, &sides[g]), (0, 6));
    }

    /// `soup` with `other` appended as more faces (its vertices renumbered after `soup`'s).
    fn join(mut soup: TriangleSoup, other: &TriangleSoup) -> TriangleSoup {
        let base = soup.positions.len() as u32;
        soup.positions.extend_from_slice(&other.positions);
        soup.triangles
            .extend(other.triangles.iter().map(|t| t.map(|v| v + base)));
        soup
    }

    /// Manifold and nearly manifold inputs, where the shortcut runs or stops just short of it.
    fn structured_soups() -> Vec<TriangleSoup> {
        use crate::generators::{cube, grid, icosphere, mobius_strip, octahedron, torus};
        let sphere = icosphere(2);
        let mut out = vec![
            sphere.clone(),
            torus(1.0, 0.3, 8, 5),
            grid(4, 3, 1.0, 1.0, 0.1, 3),
            mobius_strip(9),
            join(cube(), &octahedron()),
        ];
        // Inside-out second component.
        let mut inverted = torus(2.0, 0.5, 7, 4);
        for t in &mut inverted.triangles {
            t.swap(1, 2);
        }
        out.push(join(sphere.clone(), &inverted));
        // Scattered flipped faces (majority repair), and a flipped majority.
        for (step, phase) in [(7, 0), (3, 1), (2, 0)] {
            let mut s = sphere.clone();
            for (f, t) in s.triangles.iter_mut().enumerate() {
                if f % step == phase {
                    t.swap(1, 2);
                }
            }
            out.push(s);
        }
        // Duplicate faces, either orientation.
        let mut s = sphere.clone();
        let (a, mut b) = (s.triangles[3], s.triangles[10]);
        b.swap(0, 2);
        s.triangles.extend([a, b]);
        out.push(s);
        // Two closed components touching at one vertex (a bow-tie), and a third face on an edge.
        let mut s = join(octahedron(), &octahedron());
        let n = octahedron().positions.len() as u32;
        for t in &mut s.triangles {
            for v in t.iter_mut() {
                if *v == n {
                    *v = 0;
                }
            }
        }
        out.push(s);
        let mut s = sphere;
        let [a, b, _] = s.triangles[0];
        s.positions.push([5.0, 5.0, 5.0]);
        s.triangles.push([a, b, s.positions.len() as u32 - 1]);
        out.push(s);
        out
    }

    #[test]
    fn orientation_shortcut_gives_the_union_find_result() {
        for (i, soup) in structured_soups().iter().enumerate() {
            for (orient, outward, dups, reject) in [
                (true, true, true, false),
                (true, false, true, false),
                (false, false, true, false),
                (true, true, false, false),
                (true, true, true, true),
            ] {
                let config = CleanConfig {
                    orient,
                    outward,
                    drop_duplicates: dups,
                    non_manifold: if reject {
                        NonManifoldPolicy::Reject
                    } else {
                        NonManifoldPolicy::Split
                    },
                    ..CleanConfig::default()
                };
                assert_eq!(
                    clean_with(soup, &config, true),
                    clean_with(soup, &config, false),
                    "soup {i}, {config:?}"
                );
            }
        }
    }

    #[test]
    fn duplicates_keep_the_first_face_of_each_vertex_set() {
        let mut faces = vec![
            [0, 1, 2],
            [2, 3, 0],
            [1, 2, 0],
            [0, 2, 1],
            [4, 1, 0],
            [3, 0, 2],
        ];
        let mut origin: Vec<u32> = (10..16).collect();
        let mut report = CleanReport::default();
        drop_duplicates(&mut faces, &mut origin, 5, &mut report);
        assert_eq!(faces, vec![[0, 1, 2], [2, 3, 0], [4, 1, 0]]);
        assert_eq!(origin, vec![10, 11, 14]);
        assert_eq!(report.duplicate_faces, 3);
    }

    #[test]
    fn fans_of_a_bow_tie() {
        // Two triangles touching at vertex 0.
        let mut faces = [[0, 1, 2], [0, 3, 4]];
        let sides = sorted_sides(&faces, 5);
        let mut uf = Corners::new(6);
        for g in edge_groups(&sides) {
            if g.len() == 2 {
                uf.glue(&faces, sides[g.start].2, sides[g.start + 1].2);
            }
        }
        assert_eq!(count_fans(&faces, &mut uf, 5), vec![2, 1, 1, 1, 1]);
        let mut origin: Vec<u32> = (0..5).collect();
        split_fans(&mut faces, &mut uf, &mut origin);
        assert_eq!(faces, [[0, 1, 2], [5, 3, 4]]);
        assert_eq!(origin, vec![0, 1, 2, 3, 4, 0]);
    }

    #[test]
    fn glue_joins_the_corners_of_the_shared_vertices() {
        // Every pair of sides on one edge, same or opposite direction, non-manifold fans
        // included: the corners joined are those holding the edge's two vertices.
        for soup in structured_soups() {
            let faces = &soup.triangles;
            let sides = sorted_sides(faces, soup.positions.len());
            for g in edge_groups(&sides) {
                for a in g.clone() {
                    for b in g.clone() {
                        let (s, p) = (sides[a].2, sides[b].2);
                        let mut uf = Corners::new(3 * faces.len());
                        uf.glue(faces, s, p);
                        let (f, h) = ((s / 3) as usize, (p / 3) as usize);
                        for v in [sides[a].0, sides[a].1] {
                            let (cf, ch) = (corner_of(faces, f, v), corner_of(faces, h, v));
                            assert_eq!(uf.find(cf), uf.find(ch), "sides {s} {p}, vertex {v}");
                        }
                        let joined = (0..3 * faces.len() as u32)
                            .filter(|&c| uf.find(c) != c)
                            .count();
                        assert_eq!(joined, if f == h { 0 } else { 2 }, "sides {s} {p}");
                    }
                }
            }
        }
    }
}
