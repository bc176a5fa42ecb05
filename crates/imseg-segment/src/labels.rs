//! From vertex clusters to a clean per-face segmentation: face labels by majority, merging of
//! small disconnected islands, compact relabelling, and mesh components.
//!
//! References: the seed paper, Algorithm 1 step 7 (k-means labels vertices; faces follow);
//! R. Tarjan, "Efficiency of a good but not linear set union algorithm", JACM 1975 (the
//! union-find used for components and islands).
//!
//! Adjacency is built once per call by sorting the 3·#F half-edge keys `(min(a, b), max(a, b))`
//! (O(F log F)); no hash map is involved, so nothing depends on hash iteration order. Two faces
//! are adjacent when they share an edge (a non-manifold edge makes all its faces pairwise
//! adjacent).

use rayon::iter::ParallelIterator;
use rayon::slice::ParallelSliceMut;

use crate::SegmentError;
use imseg_halfedge::UnionFind;

/// Checks that every vertex index of `triangles` is below `n_vertices`.
fn check_triangles(triangles: &[[u32; 3]], n_vertices: usize) -> Result<(), SegmentError> {
    for (f, t) in triangles.iter().enumerate() {
        for &v in t {
            if v as usize >= n_vertices {
                return Err(SegmentError::VertexOutOfRange {
                    face: f,
                    vertex: v,
                    n_vertices,
                });
            }
        }
    }
    Ok(())
}

fn check_len(what: &'static str, expected: usize, actual: usize) -> Result<(), SegmentError> {
    if expected != actual {
        return Err(SegmentError::LengthMismatch {
            what,
            expected,
            actual,
        });
    }
    Ok(())
}

/// Per-face labels from per-vertex labels: the label held by at least two of the face's three
/// vertices; when all three differ, the one whose centroid is nearest (squared Euclidean
/// distance in the embedding) to the face's mean embedding point
/// `(y(a) + y(b) + y(c)) / 3`, ties to the smaller label.
///
/// Shapes: `triangles` #F, `vertex_labels` #V with values in `0..k`, `embedding` row-major
/// #V × d, `centroids` row-major k × d (k = `centroids.len() / d`). Returns #F labels.
///
/// # Errors
/// [`SegmentError::ZeroDimension`], [`SegmentError::RaggedPoints`] (embedding or centroids not
/// a multiple of d), [`SegmentError::LengthMismatch`] (embedding rows ≠ #V),
/// [`SegmentError::VertexOutOfRange`], [`SegmentError::LabelOutOfRange`] (a label ≥ k).
pub fn face_labels(
    triangles: &[[u32; 3]],
    vertex_labels: &[u32],
    embedding: &[f64],
    d: usize,
    centroids: &[f64],
) -> Result<Vec<u32>, SegmentError> {
    if d == 0 {
        return Err(SegmentError::ZeroDimension);
    }
    for buf in [embedding, centroids] {
        if buf.len() % d != 0 {
            return Err(SegmentError::RaggedPoints { len: buf.len(), d });
        }
    }
    let n_v = vertex_labels.len();
    check_len("embedding rows (one per vertex)", n_v, embedding.len() / d)?;
    check_triangles(triangles, n_v)?;
    let k = centroids.len() / d;
    if let Some(v) = vertex_labels.iter().position(|&l| l as usize >= k) {
        return Err(SegmentError::LabelOutOfRange {
            vertex: v,
            label: vertex_labels[v],
            n_labels: k,
        });
    }
    let mut mean = vec![0.0; d];
    let out = triangles
        .iter()
        .map(|t| {
            let l = t.map(|v| vertex_labels[v as usize]);
            if l[0] == l[1] || l[0] == l[2] {
                return l[0];
            }
            if l[1] == l[2] {
                return l[1];
            }
            // All three differ: the face sits where three clusters meet; give it to the cluster
            // whose centre is closest to the face in the embedding, as k-means would a point.
            for (j, m) in mean.iter_mut().enumerate() {
                *m = t
                    .iter()
                    .map(|&v| embedding[v as usize * d + j])
                    .sum::<f64>()
                    / 3.0;
            }
            let mut cand = l;
            cand.sort_unstable();
            let mut best = cand[0];
            let mut best_d = f64::INFINITY;
            for c in cand {
                let cen = &centroids[c as usize * d..(c as usize + 1) * d];
                let dd: f64 = cen.iter().zip(&mean).map(|(a, b)| (a - b) * (a - b)).sum();
                if dd < best_d {
                    best_d = dd;
                    best = c;
                }
            }
            best
        })
        .collect();
    Ok(out)
}

/// Face adjacency through shared edges, in CSR form: the neighbours of face f are
/// `nbr[start[f]..start[f+1]]`, one entry per shared edge (so a pair sharing two edges appears
/// twice), in ascending edge-key order.
pub(crate) struct FaceAdjacency {
    pub(crate) start: Vec<usize>,
    pub(crate) nbr: Vec<u32>,
}

/// What the labelling stages need to know about the faces, independent of any labels: the
/// edge adjacency (islands) and the vertex-connected components. The pipeline builds it once,
/// beside the factorization, and reuses it for every hierarchy level.
pub(crate) struct FaceTopology {
    pub(crate) adjacency: FaceAdjacency,
    pub(crate) components: (Vec<u32>, usize),
}

impl FaceTopology {
    pub(crate) fn new(triangles: &[[u32; 3]]) -> Self {
        let (adjacency, components) =
            rayon::join(|| face_adjacency(triangles), || face_components(triangles));
        Self {
            adjacency,
            components,
        }
    }
}

/// The sorted list of `(edge key, face)` for every face corner; groups of equal keys are the
/// faces around one edge. Keys are `(min, max)` vertex pairs packed into a u64.
///
/// A counting sort by the smaller vertex, then a sort of each vertex's few entries (in
/// parallel): the same list as one comparison sort of all 3·#F entries, in O(#F) for bounded
/// valence (that sort was most of the face topology's 0.4 s at a million vertices).
pub(crate) fn sorted_edge_faces(triangles: &[[u32; 3]]) -> Vec<(u64, u32)> {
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

/// Calls `visit(group)` for every run of faces sharing one edge key (runs of length >= 1).
pub(crate) fn for_each_edge_group(edges: &[(u64, u32)], mut visit: impl FnMut(u64, &[(u64, u32)])) {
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

pub(crate) fn face_adjacency(triangles: &[[u32; 3]]) -> FaceAdjacency {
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

/// Renumbers labels to 0..n−1 in order of first appearance (the first face's label becomes 0,
/// the next new label 1, …), so that `.seg` output does not depend on cluster numbering.
/// Returns the new labels and n. O(n log n).
pub fn relabel_compact(labels: &[u32]) -> (Vec<u32>, usize) {
    let mut distinct: Vec<u32> = labels.to_vec();
    distinct.sort_unstable();
    distinct.dedup();
    let mut new_id = vec![u32::MAX; distinct.len()];
    let mut next = 0u32;
    let out = labels
        .iter()
        .map(|l| {
            let slot = distinct.binary_search(l).expect("label is in its own set");
            if new_id[slot] == u32::MAX {
                new_id[slot] = next;
                next += 1;
            }
            new_id[slot]
        })
        .collect();
    (out, next as usize)
}

/// The result of [`split_labels_by_component`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ComponentSplit {
    /// New per-face labels, compact 0..n_labels in order of first appearance.
    pub labels: Vec<u32>,
    /// Number of labels after the split.
    pub n_labels: usize,
    /// Number of mesh components ([`face_components`]).
    pub n_components: usize,
    /// How many input labels spanned more than one component (and were split).
    pub labels_split: usize,
}

/// Guarantees that no label spans two mesh components: every (component, label) pair becomes
/// its own label. Every component keeps at least one label because every face has one.
/// Labels are then compacted as by [`relabel_compact`].
///
/// # Errors
/// [`SegmentError::LengthMismatch`] when `labels.len() != triangles.len()`.
pub fn split_labels_by_component(
    triangles: &[[u32; 3]],
    labels: &[u32],
) -> Result<ComponentSplit, SegmentError> {
    check_len("face labels", triangles.len(), labels.len())?;
    Ok(split_by_components(&face_components(triangles), labels))
}

/// [`split_labels_by_component`] with the components already computed (`components` as
/// [`face_components`] returns them, for the same faces as `labels`).
pub(crate) fn split_by_components(
    components: &(Vec<u32>, usize),
    labels: &[u32],
) -> ComponentSplit {
    let (comp, n_components) = (&components.0, components.1);
    let keyed: Vec<u64> = comp
        .iter()
        .zip(labels)
        .map(|(&c, &l)| ((l as u64) << 32) | c as u64)
        .collect();
    // Count labels present in more than one component: sort distinct (label, component) pairs.
    let mut pairs = keyed.clone();
    pairs.sort_unstable();
    pairs.dedup();
    let mut labels_split = 0;
    let mut i = 0;
    while i < pairs.len() {
        let mut j = i + 1;
        while j < pairs.len() && pairs[j] >> 32 == pairs[i] >> 32 {
            j += 1;
        }
        if j - i > 1 {
            labels_split += 1;
        }
        i = j;
    }
    // Relabel by the combined key, in first-appearance order.
    let mut new_id = vec![u32::MAX; pairs.len()];
    let mut next = 0u32;
    let out = keyed
        .iter()
        .map(|key| {
            let slot = pairs.binary_search(key).expect("key is in its own set");
            if new_id[slot] == u32::MAX {
                new_id[slot] = next;
                next += 1;
            }
            new_id[slot]
        })
        .collect();
    ComponentSplit {
        labels: out,
        n_labels: next as usize,
        n_components,
        labels_split,
    }
}

/// Splits every label into its edge-connected pieces (faces sharing an edge), as the
/// Princeton benchmark does to a prediction before scoring it. Returns labels numbered
/// `0..n` in order of first face, and n.
///
/// # Errors
/// [`SegmentError::LengthMismatch`] when `labels.len() != triangles.len()`.
pub fn split_edge_connected(
    triangles: &[[u32; 3]],
    labels: &[u32],
) -> Result<(Vec<u32>, usize), SegmentError> {
    check_len("face labels", triangles.len(), labels.len())?;
    let adjacency = face_adjacency(triangles);
    let mut uf = UnionFind::new(labels.len());
    for f in 0..labels.len() {
        for &g in &adjacency.nbr[adjacency.start[f]..adjacency.start[f + 1]] {
            if labels[f] == labels[g as usize] {
                uf.union(f as u32, g);
            }
        }
    }
    Ok(uf.compact())
}

/// Options for [`merge_islands`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct IslandConfig {
    /// An island (connected set of faces with one label, other than the largest island of that
    /// label) is merged only if it has at most `max_fraction` times as many faces as the
    /// largest island of its label. Default 1.0: every island but the largest is merged. Lower
    /// values keep large secondary islands (e.g. two symmetric limbs that k-means put in one
    /// cluster) as they are.
    pub max_fraction: f64,
    /// Upper bound on the number of merge passes. Default 64. Each pass removes at least one
    /// island, and typically one or two passes reach the fixed point.
    pub max_passes: usize,
}

impl Default for IslandConfig {
    fn default() -> Self {
        Self {
            max_fraction: 1.0,
            max_passes: 64,
        }
    }
}

/// What [`merge_islands`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct IslandReport {
    /// Number of faces whose final label differs from their input label.
    pub faces_moved: usize,
    /// Number of islands merged into a neighbouring label.
    pub islands_merged: usize,
    /// Number of passes run (the last one merged nothing unless `max_passes` was hit).
    pub passes: usize,
    /// Whether the fixed point was reached (false only if `max_passes` ran out).
    pub stable: bool,
}

/// Merges disconnected islands of a label into the neighbouring label with which they share the
/// most boundary edges (ties to the smaller label), until nothing changes.
///
/// An island is a connected set of faces (adjacent through shared edges) carrying one label.
/// Per pass: islands are found; for each label the largest island (most faces; ties to the one
/// containing the lowest face index) is kept; every other island within
/// [`IslandConfig::max_fraction`] is merged, smallest first (ties by lowest face index), using
/// the labels as they are at that moment. An island with no neighbouring face (a whole mesh
/// component, or an isolated piece) keeps its label, so merges never cross mesh components.
/// Each merge removes at least one island, so the loop terminates.
///
/// Shapes: `triangles` #F, `face_labels` #F (modified in place). Cost O(F log F) for the
/// adjacency, then O(F α(F)) per pass.
///
/// # Example
/// ```
/// use imseg_segment::labels::{IslandConfig, merge_islands};
/// // A fan of four triangles around vertex 0; face 3 repeats label 0 away from faces 0-1.
/// let t = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]];
/// let mut labels = vec![0, 0, 1, 0];
/// let r = merge_islands(&t, &mut labels, &IslandConfig::default()).unwrap();
/// assert_eq!(labels, vec![0, 0, 1, 1]);
/// assert_eq!((r.faces_moved, r.islands_merged), (1, 1));
/// ```
///
/// # Errors
/// [`SegmentError::LengthMismatch`] when `face_labels.len() != triangles.len()`.
pub fn merge_islands(
    triangles: &[[u32; 3]],
    face_labels: &mut [u32],
    config: &IslandConfig,
) -> Result<IslandReport, SegmentError> {
    check_len("face labels", triangles.len(), face_labels.len())?;
    Ok(merge_islands_on(
        &face_adjacency(triangles),
        face_labels,
        config,
    ))
}

/// [`merge_islands`] on a face adjacency already built (by [`face_adjacency`], for the same
/// faces as `face_labels`).
pub(crate) fn merge_islands_on(
    adj: &FaceAdjacency,
    face_labels: &mut [u32],
    config: &IslandConfig,
) -> IslandReport {
    let n_f = face_labels.len();
    let mut report = IslandReport::default();
    let original = face_labels.to_vec();

    while report.passes < config.max_passes {
        report.passes += 1;
        // Islands: union faces with equal labels across shared edges.
        let mut uf = UnionFind::new(n_f);
        for f in 0..n_f {
            for &h in &adj.nbr[adj.start[f]..adj.start[f + 1]] {
                if face_labels[f] == face_labels[h as usize] {
                    uf.union(f as u32, h);
                }
            }
        }
        let (island, n_islands) = uf.compact();
        // Faces of each island (CSR), its size and first face.
        let mut size = vec![0usize; n_islands];
        for &i in &island {
            size[i as usize] += 1;
        }
        let mut first = vec![usize::MAX; n_islands];
        for (f, &i) in island.iter().enumerate() {
            if first[i as usize] == usize::MAX {
                first[i as usize] = f;
            }
        }
        let mut start = vec![0usize; n_islands + 1];
        for i in 0..n_islands {
            start[i + 1] = start[i] + size[i];
        }
        let mut fill = start.clone();
        let mut faces = vec![0u32; n_f];
        for (f, &i) in island.iter().enumerate() {
            faces[fill[i as usize]] = f as u32;
            fill[i as usize] += 1;
        }
        // Largest island per label: sort island ids by (label, -size, first face).
        let mut by_label: Vec<usize> = (0..n_islands).collect();
        by_label.sort_unstable_by_key(|&i| {
            (face_labels[first[i]], std::cmp::Reverse(size[i]), first[i])
        });
        let mut largest_size = vec![0usize; n_islands];
        let mut is_largest = vec![false; n_islands];
        let mut g = 0;
        while g < by_label.len() {
            let lab = face_labels[first[by_label[g]]];
            let top = by_label[g];
            is_largest[top] = true;
            let mut h = g;
            while h < by_label.len() && face_labels[first[by_label[h]]] == lab {
                largest_size[by_label[h]] = size[top];
                h += 1;
            }
            g = h;
        }
        let mut candidates: Vec<usize> = (0..n_islands)
            .filter(|&i| {
                !is_largest[i] && size[i] as f64 <= config.max_fraction * largest_size[i] as f64
            })
            .collect();
        candidates.sort_unstable_by_key(|&i| (size[i], first[i]));

        let mut merged_this_pass = 0;
        let mut nbr_labels: Vec<u32> = Vec::new();
        for i in candidates {
            let own = face_labels[first[i]];
            nbr_labels.clear();
            for &f in &faces[start[i]..start[i + 1]] {
                let f = f as usize;
                for &h in &adj.nbr[adj.start[f]..adj.start[f + 1]] {
                    let l = face_labels[h as usize];
                    if l != own {
                        nbr_labels.push(l);
                    }
                }
            }
            if nbr_labels.is_empty() {
                continue; // a whole component (or enclosed only by itself): keep it
            }
            nbr_labels.sort_unstable();
            // Most shared boundary edges; ties to the smaller label (first run wins).
            let (mut best, mut best_n) = (nbr_labels[0], 0usize);
            let mut r = 0;
            while r < nbr_labels.len() {
                let mut s = r + 1;
                while s < nbr_labels.len() && nbr_labels[s] == nbr_labels[r] {
                    s += 1;
                }
                if s - r > best_n {
                    best_n = s - r;
                    best = nbr_labels[r];
                }
                r = s;
            }
            for &f in &faces[start[i]..start[i + 1]] {
                face_labels[f as usize] = best;
            }
            merged_this_pass += 1;
        }
        report.islands_merged += merged_this_pass;
        if merged_this_pass == 0 {
            report.stable = true;
            break;
        }
    }
    report.faces_moved = original
        .iter()
        .zip(face_labels.iter())
        .filter(|(a, b)| a != b)
        .count();
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_find_roots_are_smallest_index() {
        let mut uf = UnionFind::new(5);
        uf.union(4, 2);
        uf.union(2, 3);
        assert_eq!(uf.find(4), 2);
        assert_eq!(uf.compact(), (vec![0, 1, 2, 2, 2], 3));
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
