//! The fine-to-coarse prolongation matrix `P` (#V_fine by #V_coarse).
//!
//! Row `i` of `P` holds the barycentric coordinates of fine vertex `i`'s closest point on the
//! coarse surface, so a coarse per-vertex function `f_c` becomes the fine function `P f_c`
//! (piecewise-linear interpolation on the coarse triangles, sampled at the fine vertices).
//! This is the transfer-as-a-sparse-matrix design of geometry-central's
//! `surface/transfer_functions.h` (N. Sharp et al.).
//!
//! The search is local first: the coarse triangles around the vertex's collapse
//! representative (one ring, then two rings). A local minimum is accepted when it lies in the
//! interior of the searched patch, i.e. not on an edge or corner that borders unsearched
//! coarse triangles (only then is it a genuine closest point of the neighbourhood), and when
//! it is near: within half a mean coarse edge length of the ring. Otherwise a uniform-grid
//! search over all coarse triangles finds the global closest point. Staying local
//! matters on thin parts, where the globally closest triangle can lie on the opposite sheet.

use rayon::prelude::*;
use sprs::CsMat;

use crate::geometry::{barycentric_point, bounding_box, closest_point_barycentric, dist2};
use crate::topology::VertexFaces;

/// Diagnostics of a projection.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct ProjectionStats {
    /// Largest distance from a fine vertex to its image `(P X_c)_i` (absolute length).
    pub(crate) max_distance: f64,
    /// Fine vertices that needed the global spatial search.
    pub(crate) n_global: usize,
}

/// One row of `P`: up to three `(coarse vertex, weight)` pairs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hit {
    face: u32,
    weights: [f64; 3],
    pub(crate) dist2: f64,
}

/// The prolongation `P` (#V_fine by #V_coarse, CSR) from a fine mesh to a coarse mesh.
///
/// - `fine_positions`: #V_fine points.
/// - `coarse_positions`, `coarse_triangles`: the coarse mesh (#V_coarse points, #F_coarse
///   triangles indexing them).
/// - `representative`: #V_fine entries, each fine vertex's coarse vertex (for a decimation,
///   the vertex it was collapsed into; any nearby coarse vertex works, it only seeds the
///   local search). Coarse vertices without triangles are never used.
///
/// Every row has 1 to 3 non-zeros, all non-negative, summing to 1 (up to rounding),
/// columns in increasing order. A fine vertex at exactly the position of its representative
/// gets the row `e_rep`; a fine vertex lying on the coarse surface is reproduced exactly,
/// so `P` reproduces every linear function of position on a planar region.
///
/// # Panics
/// If `representative.len() != fine_positions.len()`, a representative is
/// `>= coarse_positions.len()`, `coarse_triangles` is empty or indexes out of range: these
/// are caller bugs.
#[must_use]
pub fn prolongation(
    fine_positions: &[[f64; 3]],
    coarse_positions: &[[f64; 3]],
    coarse_triangles: &[[u32; 3]],
    representative: &[u32],
) -> CsMat<f64> {
    prolongation_with_stats(
        fine_positions,
        coarse_positions,
        coarse_triangles,
        representative,
        true,
    )
    .0
}

/// The collapse-representative map (#V_fine by #V_coarse, CSR, one 1 per row): fine vertex
/// `i` takes the value of coarse vertex `representative[i]`. Cheaper and piecewise constant;
/// kept for comparison with [`prolongation`].
///
/// # Panics
/// If a representative is `>= n_coarse` (a caller bug).
#[must_use]
pub fn representative_prolongation(representative: &[u32], n_coarse: usize) -> CsMat<f64> {
    assert!(
        representative.iter().all(|&r| (r as usize) < n_coarse),
        "representative_prolongation: a representative is >= n_coarse = {n_coarse}"
    );
    let n = representative.len();
    CsMat::new(
        (n, n_coarse),
        (0..=n).collect(),
        representative.iter().map(|&r| r as usize).collect(),
        vec![1.0; n],
    )
}

/// [`prolongation`] plus its diagnostics. With `local_first = false` every row takes the
/// global closest point (survivors that kept their position still map exactly).
pub(crate) fn prolongation_with_stats(
    fine_positions: &[[f64; 3]],
    coarse_positions: &[[f64; 3]],
    coarse_triangles: &[[u32; 3]],
    representative: &[u32],
    local_first: bool,
) -> (CsMat<f64>, ProjectionStats) {
    assert_eq!(
        representative.len(),
        fine_positions.len(),
        "prolongation: representative must have one entry per fine vertex"
    );
    assert!(
        !coarse_triangles.is_empty(),
        "prolongation: the coarse mesh has no triangles"
    );
    let nc = coarse_positions.len();
    assert!(
        coarse_triangles
            .iter()
            .all(|t| t.iter().all(|&v| (v as usize) < nc)),
        "prolongation: a coarse triangle indexes past the {nc} coarse vertices"
    );
    assert!(
        representative.iter().all(|&r| (r as usize) < nc),
        "prolongation: a representative is >= the {nc} coarse vertices"
    );
    let adjacency = crate::topology::vertex_faces(nc, coarse_triangles);
    let local: Vec<Option<Hit>> = fine_positions
        .par_iter()
        .zip(representative.par_iter())
        .map(|(&p, &r)| {
            if local_first {
                local_hit(p, r, coarse_positions, coarse_triangles, &adjacency)
            } else {
                exact_hit(p, r, coarse_positions, coarse_triangles, &adjacency)
            }
        })
        .collect();
    let missing: Vec<usize> = (0..local.len()).filter(|&i| local[i].is_none()).collect();
    let mut hits: Vec<Hit> = Vec::with_capacity(local.len());
    if missing.is_empty() {
        hits.extend(local.into_iter().flatten());
    } else {
        let grid = TriangleGrid::new(coarse_positions, coarse_triangles);
        let global: Vec<Hit> = missing
            .par_iter()
            .map(|&i| grid.closest(fine_positions[i], coarse_positions, coarse_triangles))
            .collect();
        let mut g = global.into_iter();
        for h in local {
            hits.push(h.unwrap_or_else(|| g.next().expect("one global hit per missing row")));
        }
    }
    let mut indptr = Vec::with_capacity(hits.len() + 1);
    let mut indices = Vec::with_capacity(hits.len() * 3);
    let mut data = Vec::with_capacity(hits.len() * 3);
    indptr.push(0);
    let mut max_d2 = 0.0f64;
    for (i, h) in hits.iter().enumerate() {
        max_d2 = max_d2.max(h.dist2);
        let t = coarse_triangles[h.face as usize];
        let mut row: Vec<(usize, f64)> = (0..3)
            .filter(|&k| h.weights[k] > 0.0)
            .map(|k| (t[k] as usize, h.weights[k]))
            .collect();
        if row.is_empty() {
            row.push((representative[i] as usize, 1.0));
        }
        let s: f64 = row.iter().map(|e| e.1).sum();
        row.sort_by_key(|e| e.0);
        for (c, w) in row {
            indices.push(c);
            data.push(w / s);
        }
        indptr.push(indices.len());
    }
    let stats = ProjectionStats {
        max_distance: max_d2.sqrt(),
        n_global: missing.len(),
    };
    (
        CsMat::new((fine_positions.len(), nc), indptr, indices, data),
        stats,
    )
}

/// Closest point among `faces` (ties to the earlier face).
fn best_of(
    p: [f64; 3],
    faces: impl IntoIterator<Item = u32>,
    pos: &[[f64; 3]],
    tris: &[[u32; 3]],
) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for f in faces {
        let [a, b, c] = tris[f as usize].map(|v| pos[v as usize]);
        let w = closest_point_barycentric(p, a, b, c);
        let d2 = dist2(&p, &barycentric_point(w, a, b, c));
        if best.is_none_or(|h| d2 < h.dist2) {
            best = Some(Hit {
                face: f,
                weights: w,
                dist2: d2,
            });
        }
    }
    best
}

/// Whether the closest point `hit` lies inside the patch `faces` (sorted): on no edge or
/// corner that has coarse triangles outside the patch.
fn inside_patch(hit: &Hit, faces: &[u32], tris: &[[u32; 3]], adj: &VertexFaces) -> bool {
    let t = tris[hit.face as usize];
    let zeros = hit.weights.iter().filter(|&&w| w <= 0.0).count();
    let in_patch = |f: &u32| faces.binary_search(f).is_ok();
    match zeros {
        0 => true,
        1 => {
            // On the edge opposite the zero weight: every face on it must be in the patch.
            let k = hit.weights.iter().position(|&w| w <= 0.0).unwrap_or(0);
            let (x, y) = (t[(k + 1) % 3], t[(k + 2) % 3]);
            adj.of(x as usize)
                .iter()
                .filter(|&&f| tris[f as usize].contains(&y))
                .all(in_patch)
        }
        _ => {
            let k = hit.weights.iter().position(|&w| w > 0.0).unwrap_or(0);
            adj.of(t[k] as usize).iter().all(in_patch)
        }
    }
}

/// The row of a fine vertex sitting exactly on its representative, if it does.
fn exact_hit(
    p: [f64; 3],
    r: u32,
    pos: &[[f64; 3]],
    tris: &[[u32; 3]],
    adj: &VertexFaces,
) -> Option<Hit> {
    let ring1 = adj.of(r as usize);
    if pos[r as usize] != p || ring1.is_empty() {
        return None;
    }
    let f = ring1[0];
    let k = tris[f as usize].iter().position(|&v| v == r).unwrap_or(0);
    let mut weights = [0.0; 3];
    weights[k] = 1.0;
    Some(Hit {
        face: f,
        weights,
        dist2: 0.0,
    })
}

/// The local search around representative `r`; `None` when its minimum sits on the border
/// of the two-ring patch.
fn local_hit(
    p: [f64; 3],
    r: u32,
    pos: &[[f64; 3]],
    tris: &[[u32; 3]],
    adj: &VertexFaces,
) -> Option<Hit> {
    if let Some(h) = exact_hit(p, r, pos, tris, adj) {
        // A survivor that kept its position: an exact injection.
        return Some(h);
    }
    let ring1 = adj.of(r as usize);
    // "Far" is measured against the local coarse edge length: a fine vertex of the region a
    // coarse vertex stands for lies within a fraction of an edge of the coarse surface (the
    // sag of a chord is much smaller than the chord), so a local minimum farther than
    // FAR_EDGES edges is a spurious one, e.g. behind a long sliver triangle.
    let mut edge_sum = 0.0;
    for &f in ring1 {
        let [a, b, c] = tris[f as usize].map(|v| pos[v as usize]);
        edge_sum += dist2(&a, &b).sqrt() + dist2(&b, &c).sqrt() + dist2(&c, &a).sqrt();
    }
    let far = FAR_EDGES * edge_sum / (3.0 * ring1.len().max(1) as f64);
    let near = |h: &Hit| h.dist2 <= far * far;
    // Vertex-face lists are in increasing face order, so ring1 is sorted.
    if let Some(h) = best_of(p, ring1.iter().copied(), pos, tris) {
        if near(&h) && inside_patch(&h, ring1, tris, adj) {
            return Some(h);
        }
    }
    let mut ring2: Vec<u32> = ring1
        .iter()
        .flat_map(|&f| tris[f as usize])
        .flat_map(|v| adj.of(v as usize).iter().copied())
        .collect();
    ring2.sort_unstable();
    ring2.dedup();
    let h = best_of(p, ring2.iter().copied(), pos, tris)?;
    (near(&h) && inside_patch(&h, &ring2, tris, adj)).then_some(h)
}

/// A local closest point farther than this many mean coarse edge lengths (of the
/// representative's one-ring) triggers the global search.
const FAR_EDGES: f64 = 0.5;

/// A uniform grid over the coarse triangles' bounding boxes, for exact closest-point queries.
pub(crate) struct TriangleGrid {
    lo: [f64; 3],
    cell: f64,
    dims: [usize; 3],
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleGrid {
    pub(crate) fn new(pos: &[[f64; 3]], tris: &[[u32; 3]]) -> Self {
        let (lo, hi) = bounding_box(pos).unwrap_or(([0.0; 3], [0.0; 3]));
        let ext = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        let diag = (ext[0] * ext[0] + ext[1] * ext[1] + ext[2] * ext[2]).sqrt();
        let n = tris.len() as f64;
        // A surface of F triangles spread over a box of size L: cells of L/√F hold about one
        // triangle each; cap the cell count at 8F for volumetric clutter.
        let max_ext = ext.iter().fold(0.0f64, |m, &e| m.max(e));
        let mut cell = max_ext / n.sqrt().max(1.0);
        let volume_cell =
            ((ext[0].max(cell) * ext[1].max(cell) * ext[2].max(cell)) / (8.0 * n)).cbrt();
        cell = cell
            .max(volume_cell)
            .max(diag * 1e-9)
            .max(f64::MIN_POSITIVE);
        let dims = ext.map(|e| ((e / cell).floor() as usize + 1).max(1));
        let n_cells = dims[0] * dims[1] * dims[2];
        let cell_range = |t: &[u32; 3]| {
            let mut a = [usize::MAX; 3];
            let mut b = [0usize; 3];
            for &v in t {
                let c = Self::cell_of_raw(pos[v as usize], lo, cell, dims);
                for k in 0..3 {
                    a[k] = a[k].min(c[k]);
                    b[k] = b[k].max(c[k]);
                }
            }
            (a, b)
        };
        let mut counts = vec![0u32; n_cells + 1];
        for t in tris {
            let (a, b) = cell_range(t);
            for z in a[2]..=b[2] {
                for y in a[1]..=b[1] {
                    for x in a[0]..=b[0] {
                        counts[(z * dims[1] + y) * dims[0] + x + 1] += 1;
                    }
                }
            }
        }
        for i in 0..n_cells {
            counts[i + 1] += counts[i];
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; counts[n_cells] as usize];
        for (f, t) in tris.iter().enumerate() {
            let (a, b) = cell_range(t);
            for z in a[2]..=b[2] {
                for y in a[1]..=b[1] {
                    for x in a[0]..=b[0] {
                        let c = (z * dims[1] + y) * dims[0] + x;
                        items[fill[c] as usize] = f as u32;
                        fill[c] += 1;
                    }
                }
            }
        }
        Self {
            lo,
            cell,
            dims,
            offsets: counts,
            items,
        }
    }

    fn cell_of_raw(p: [f64; 3], lo: [f64; 3], cell: f64, dims: [usize; 3]) -> [usize; 3] {
        [0, 1, 2].map(|k| {
            let x = ((p[k] - lo[k]) / cell).floor();
            if x <= 0.0 {
                0
            } else {
                (x as usize).min(dims[k] - 1)
            }
        })
    }

    /// The closest coarse triangle point to `p`: rings of cells around `p`'s cell until the
    /// best distance is below the distance to any unvisited cell.
    pub(crate) fn closest(&self, p: [f64; 3], pos: &[[f64; 3]], tris: &[[u32; 3]]) -> Hit {
        let c = Self::cell_of_raw(p, self.lo, self.cell, self.dims);
        let max_ring = self.dims.iter().copied().max().unwrap_or(1);
        // Distance from p to the faces of its own cell (0 if p lies outside the grid): after
        // ring k every unvisited cell is at least k cells plus this margin away.
        let margin = (0..3)
            .map(|k| {
                let lo = self.lo[k] + c[k] as f64 * self.cell;
                (p[k] - lo).min(lo + self.cell - p[k]).max(0.0)
            })
            .fold(f64::INFINITY, f64::min);
        let mut best: Option<Hit> = None;
        for ring in 0..=max_ring {
            let lo = c.map(|x| x.saturating_sub(ring));
            let hi = [0, 1, 2].map(|k| (c[k] + ring).min(self.dims[k] - 1));
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    for x in lo[0]..=hi[0] {
                        let cheb = [x.abs_diff(c[0]), y.abs_diff(c[1]), z.abs_diff(c[2])]
                            .into_iter()
                            .max()
                            .unwrap_or(0);
                        if cheb != ring {
                            continue;
                        }
                        let cell = (z * self.dims[1] + y) * self.dims[0] + x;
                        let items = &self.items
                            [self.offsets[cell] as usize..self.offsets[cell + 1] as usize];
                        if let Some(h) = best_of(p, items.iter().copied(), pos, tris) {
                            if best.is_none_or(|b| {
                                h.dist2 < b.dist2 || (h.dist2 == b.dist2 && h.face < b.face)
                            }) {
                                best = Some(h);
                            }
                        }
                    }
                }
            }
            if let Some(b) = best {
                let reach = ring as f64 * self.cell + margin;
                if b.dist2 <= reach * reach {
                    return b;
                }
            }
        }
        best.unwrap_or_else(|| {
            best_of(p, 0..tris.len() as u32, pos, tris).expect("coarse mesh has triangles")
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_agrees_with_brute_force() {
        // A bumpy 6x6 sheet; queries around it.
        let n = 6u32;
        let mut pos = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (x, y) = (f64::from(i), f64::from(j));
                pos.push([x, y, 0.3 * (x * 1.3).sin() * (y * 0.7).cos()]);
            }
        }
        let mut tris = Vec::new();
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let v = j * n + i;
                tris.push([v, v + 1, v + n + 1]);
                tris.push([v, v + n + 1, v + n]);
            }
        }
        let grid = TriangleGrid::new(&pos, &tris);
        for q in 0..50 {
            let t = f64::from(q);
            let p = [
                (t * 0.37).rem_euclid(7.0) - 1.0,
                (t * 0.71).rem_euclid(7.0) - 1.0,
                (t * 0.13).sin(),
            ];
            let g = grid.closest(p, &pos, &tris);
            let b = best_of(p, 0..tris.len() as u32, &pos, &tris).unwrap();
            assert!(
                (g.dist2 - b.dist2).abs() < 1e-12,
                "query {q}: {} vs {}",
                g.dist2,
                b.dist2
            );
        }
    }

    #[test]
    fn representative_map_is_one_per_row() {
        let p = representative_prolongation(&[0, 0, 1, 2], 3);
        assert_eq!(p.shape(), (4, 3));
        assert_eq!(p.nnz(), 4);
        assert_eq!(p.get(2, 1), Some(&1.0));
    }
}
