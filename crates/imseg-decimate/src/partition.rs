//! The partitioned first phase of a large QEM decimation.
//!
//! The collapse loop is sequential and bound by cache misses: at a million vertices its
//! working set (positions, quadrics, face lists, the queue) is far larger than the caches,
//! and the alive vertices thin out over the original arrays as it proceeds. So a large mesh is
//! first cut into parts of about [`PART_VERTICES`] vertices along a Morton (Z-order) curve of
//! the positions; each part is decimated on its own, in compact arrays and in parallel, to
//! [`PART_KEEP`] of its vertices, with every vertex on a face that crosses parts locked; then
//! the whole mesh (the parts' survivors, compacted, and the untouched crossing faces)
//! continues in one sequential run to the target. A part's unlocked vertices have all their
//! faces inside the part, so every collapse sees exactly the neighbourhood, quadrics and
//! checks it would see in the whole mesh: the topology guarantees carry over unchanged, and
//! only the order of collapses differs from one global queue. The parts and their order do
//! not depend on the thread count.

use rayon::prelude::*;

use crate::collapse::{Collapser, Counters, State, Vert, vertex_quadrics};
use crate::config::DecimateConfig;
use crate::geometry::bounding_box;
use crate::topology::Topology;

/// Vertices per part (about): small enough for a part's arrays to stay near the cache.
pub(crate) const PART_VERTICES: usize = 65_536;

/// Fraction of its vertices each part keeps in the first phase.
pub(crate) const PART_KEEP: f64 = 0.125;

/// The mesh after the first phase, ready for the sequential run.
pub(crate) struct FirstPhase {
    pub(crate) verts: Vec<Vert>,
    pub(crate) faces: Vec<[u32; 3]>,
    pub(crate) boundary: Vec<bool>,
    /// Fine vertex → the first-phase vertex it was merged into (itself, renumbered, if it
    /// survived).
    pub(crate) representative: Vec<u32>,
    pub(crate) counters: Counters,
}

/// Runs the first phase when the mesh is large enough (`config.partition_min_vertices`) and
/// keeps at least twice `floor` vertices after it; `None` otherwise.
pub(crate) fn first_phase(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
    topo: &Topology,
    config: &DecimateConfig,
    floor: usize,
) -> Option<FirstPhase> {
    let n = positions.len();
    if n < config.partition_min_vertices.max(2) {
        return None;
    }
    // The parts keep at least twice the floor, so the sequential run always has collapses
    // left to choose from; the fraction is fixed, so every target the phase runs for sees the
    // same first phase (levels stay snapshots of one sequence).
    if (PART_KEEP * n as f64) < 2.0 * floor as f64 {
        return None;
    }
    let keep = PART_KEEP;
    let n_parts = (n / PART_VERTICES).max(2);
    let part = morton_parts(positions, n_parts);

    // A face with vertices in two parts stays as it is: its vertices are locked.
    let mut locked = vec![false; n];
    let mut part_faces: Vec<Vec<u32>> = vec![Vec::new(); n_parts];
    let mut crossing = Vec::new();
    for (f, t) in triangles.iter().enumerate() {
        let p = part[t[0] as usize];
        if t.iter().all(|&v| part[v as usize] == p) {
            part_faces[p as usize].push(f as u32);
        } else {
            crossing.push(f as u32);
            for &v in t {
                locked[v as usize] = true;
            }
        }
    }
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); n_parts];
    let mut local = vec![0u32; n];
    for v in 0..n {
        let m = &mut members[part[v] as usize];
        local[v] = m.len() as u32;
        m.push(v as u32);
    }
    let quadrics = vertex_quadrics(triangles, positions, topo, config);

    let states: Vec<State> = (0..n_parts)
        .into_par_iter()
        .map(|p| {
            let ids = &members[p];
            let faces = part_faces[p]
                .iter()
                .map(|&f| triangles[f as usize].map(|v| local[v as usize]))
                .collect();
            let verts = ids
                .iter()
                .map(|&v| Vert {
                    pos: positions[v as usize],
                    quadric: quadrics[v as usize],
                })
                .collect();
            let boundary = ids
                .iter()
                .map(|&v| topo.boundary_vertex[v as usize])
                .collect();
            let lock = ids.iter().map(|&v| locked[v as usize]).collect();
            let mut c = Collapser::from_state(faces, verts, boundary, lock, config);
            let target = (ids.len() as f64 * keep).ceil() as usize;
            c.run(target, f64::INFINITY);
            c.into_state()
        })
        .collect();

    // Survivors in increasing input order (the input order of the fine mesh is kept, as in a
    // single run).
    let mut index = vec![u32::MAX; n];
    for (p, st) in states.iter().enumerate() {
        for &l in &st.vertex_origin {
            index[members[p][l as usize] as usize] = 0;
        }
    }
    let mut n_kept = 0u32;
    for x in &mut index {
        if *x == 0 {
            *x = n_kept;
            n_kept += 1;
        }
    }
    let mut verts = vec![
        Vert {
            pos: [0.0; 3],
            quadric: Default::default(),
        };
        n_kept as usize
    ];
    let mut boundary = vec![false; n_kept as usize];
    let mut representative = vec![0u32; n];
    let mut face_slot = vec![[u32::MAX; 3]; triangles.len()];
    let mut counters = Counters::default();
    for (p, st) in states.iter().enumerate() {
        let ids = &members[p];
        let global = |c: u32| index[ids[st.vertex_origin[c as usize] as usize] as usize];
        for (c, (&vert, &b)) in st.verts.iter().zip(&st.boundary).enumerate() {
            let g = global(c as u32) as usize;
            verts[g] = vert;
            boundary[g] = b;
        }
        for (l, &v) in ids.iter().enumerate() {
            representative[v as usize] = global(st.representative[l]);
        }
        for (t, &fo) in st.faces.iter().zip(&st.face_origin) {
            face_slot[part_faces[p][fo as usize] as usize] = t.map(global);
        }
        counters.add(&st.counters);
    }
    for &f in &crossing {
        face_slot[f as usize] = triangles[f as usize].map(|v| index[v as usize]);
    }
    let faces = face_slot.into_iter().filter(|t| t[0] != u32::MAX).collect();
    Some(FirstPhase {
        verts,
        faces,
        boundary,
        representative,
        counters,
    })
}

/// The part of every vertex: ranks along a Morton curve over the bounding box, cut into
/// `n_parts` equal runs (ties broken by vertex id, so the cut is deterministic).
fn morton_parts(positions: &[[f64; 3]], n_parts: usize) -> Vec<u32> {
    let n = positions.len();
    let Some((lo, hi)) = bounding_box(positions) else {
        return vec![0; n];
    };
    let scale: [f64; 3] = std::array::from_fn(|i| {
        let ext = hi[i] - lo[i];
        if ext > 0.0 {
            f64::from((1u32 << 21) - 1) / ext
        } else {
            0.0
        }
    });
    let mut keyed: Vec<(u64, u32)> = positions
        .par_iter()
        .enumerate()
        .map(|(v, p)| {
            let q: [u64; 3] =
                std::array::from_fn(|i| ((p[i] - lo[i]) * scale[i]).clamp(0.0, 2097151.0) as u64);
            (imseg_halfedge::geometry::morton_code(q), v as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    let mut part = vec![0u32; n];
    for (rank, &(_, v)) in keyed.iter().enumerate() {
        part[v as usize] = (rank * n_parts / n) as u32;
    }
    part
}
