//! The `meshopt::simplify` backend.
//!
//! meshoptimizer (A. Kapoulkine, <https://github.com/zeux/meshoptimizer>) collapses edges onto
//! existing vertices, so its output indexes a subset of the input vertices and says nothing
//! about where removed vertices went. The survivors are compacted in increasing input order;
//! every removed vertex is assigned the nearest survivor along mesh edges (multi-source
//! Dijkstra), which seeds the same projection [`crate::prolongation`] uses.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::geometry::dist2;
use crate::topology::{Topology, rotate_to};

/// The output of one meshopt run, compacted.
#[derive(Debug, Clone)]
pub(crate) struct MeshoptResult {
    pub(crate) positions: Vec<[f64; 3]>,
    pub(crate) triangles: Vec<[u32; 3]>,
    pub(crate) representative: Vec<u32>,
    /// meshopt's `result_error` (absolute length; ErrorAbsolute mode).
    pub(crate) error: f64,
}

/// Runs `meshopt::simplify` towards `target_vertices` (converted to an index count by
/// Euler's formula) or, when `target_vertices == 0`, towards `max_error`
/// (absolute length).
pub(crate) fn simplify(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
    topo: &Topology,
    target_vertices: usize,
    max_error: f64,
) -> MeshoptResult {
    let n = positions.len();
    let flat: Vec<f32> = positions.iter().flat_map(|p| p.map(|x| x as f32)).collect();
    let indices: Vec<u32> = triangles.iter().flatten().copied().collect();
    let adapter = meshopt::VertexDataAdapter::new(meshopt::typed_to_bytes(&flat), 12, 0)
        .expect("12-byte stride over a flat f32 xyz buffer is always valid");
    let mut options = meshopt::SimplifyOptions::ErrorAbsolute;
    if !topo.boundary_edges.is_empty() {
        options |= meshopt::SimplifyOptions::LockBorder;
    }
    let (mut target_index_count, target_error) = if target_vertices > 0 {
        // An interior collapse removes one vertex and two faces (Euler), so this face count
        // corresponds to exactly `target_vertices` on a closed mesh, and to at most that many
        // with boundary (a boundary collapse removes only one face).
        let faces = triangles
            .len()
            .saturating_sub(2 * n.saturating_sub(target_vertices));
        (faces * 3, f32::MAX)
    } else {
        (0, max_error as f32)
    };
    // meshopt's target is an index count, so the vertex count lands a few vertices off the
    // vertex target; when above it, retry with the index target lowered by the excess.
    let mut result_error = 0.0f32;
    let mut out;
    let mut attempts = 0;
    loop {
        out = meshopt::simplify(
            &indices,
            &adapter,
            target_index_count,
            target_error,
            options,
            Some(&mut result_error),
        );
        out = drop_back_to_back(out);
        attempts += 1;
        let n_used = count_used(&out, n);
        if target_vertices == 0 || n_used <= target_vertices || attempts == 3 || out.is_empty() {
            break;
        }
        let excess = n_used - target_vertices;
        target_index_count = target_index_count.saturating_sub(6 * excess + 6);
    }
    let mut new_index = vec![u32::MAX; n];
    for &v in &out {
        new_index[v as usize] = 0;
    }
    let mut coarse_positions = Vec::new();
    for v in 0..n {
        if new_index[v] == 0 {
            new_index[v] = coarse_positions.len() as u32;
            coarse_positions.push(positions[v]);
        }
    }
    let coarse_triangles: Vec<[u32; 3]> = out
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]].map(|v| new_index[v as usize]))
        .collect();
    let representative = nearest_survivor(triangles, positions, topo, &new_index);
    MeshoptResult {
        positions: coarse_positions,
        triangles: coarse_triangles,
        representative,
        error: f64::from(result_error),
    }
}

/// Number of distinct vertices referenced by `indices` (all `< n`).
fn count_used(indices: &[u32], n: usize) -> usize {
    let mut used = vec![false; n];
    let mut count = 0;
    for &v in indices {
        if !used[v as usize] {
            used[v as usize] = true;
            count += 1;
        }
    }
    count
}

/// Removes pairs of triangles on the same three vertices ("fins": meshoptimizer can fold a
/// thin region into two back-to-back copies of one triangle, which makes their edges
/// non-manifold). Every copy of a repeated vertex set is dropped; the rest keep their order.
fn drop_back_to_back(indices: Vec<u32>) -> Vec<u32> {
    let n_tri = indices.len() / 3;
    let mut keyed: Vec<([u32; 3], usize)> = (0..n_tri)
        .map(|f| {
            let mut k = [indices[3 * f], indices[3 * f + 1], indices[3 * f + 2]];
            k.sort_unstable();
            (k, f)
        })
        .collect();
    keyed.sort_unstable();
    let mut drop = vec![false; n_tri];
    for w in keyed.windows(2) {
        if w[0].0 == w[1].0 {
            drop[w[0].1] = true;
            drop[w[1].1] = true;
        }
    }
    if !drop.contains(&true) {
        return indices;
    }
    indices
        .chunks_exact(3)
        .zip(&drop)
        .filter(|&(_, &d)| !d)
        .flat_map(|(t, _)| t.iter().copied())
        .collect()
}

/// Multi-source Dijkstra over the fine mesh edges (Euclidean edge lengths) from every
/// survivor (`coarse_index[v] != u32::MAX`): each vertex gets the coarse index of its nearest
/// survivor, ties to the survivor settled first (smaller distance, then smaller vertex id).
fn nearest_survivor(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
    topo: &Topology,
    coarse_index: &[u32],
) -> Vec<u32> {
    let n = positions.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut owner = vec![u32::MAX; n];
    let mut heap = BinaryHeap::new();
    for v in 0..n {
        if coarse_index[v] != u32::MAX {
            dist[v] = 0.0;
            owner[v] = coarse_index[v];
            heap.push(Reverse((0u64, v as u32)));
        }
    }
    while let Some(Reverse((d_bits, v))) = heap.pop() {
        let d = f64::from_bits(d_bits);
        if d > dist[v as usize] {
            continue;
        }
        for &f in topo.vertex_faces.of(v as usize) {
            let (_, next, prev) = rotate_to(triangles[f as usize], v);
            for w in [next, prev] {
                let nd = d + dist2(&positions[v as usize], &positions[w as usize]).sqrt();
                if nd < dist[w as usize] {
                    dist[w as usize] = nd;
                    owner[w as usize] = owner[v as usize];
                    heap.push(Reverse((nd.to_bits(), w)));
                }
            }
        }
    }
    // A component without survivors (meshopt never drops one without Prune) would keep
    // u32::MAX; map it to survivor 0 so the projection still finds its closest point.
    owner
        .into_iter()
        .map(|o| if o == u32::MAX { 0 } else { o })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn back_to_back_pairs_are_dropped_and_the_rest_keeps_its_order() {
        let indices = vec![0, 1, 2, 3, 4, 5, 2, 1, 0, 6, 7, 8];
        assert_eq!(drop_back_to_back(indices), vec![3, 4, 5, 6, 7, 8]);
        assert_eq!(count_used(&[0, 1, 2, 2, 1, 3], 5), 4);
    }
}
