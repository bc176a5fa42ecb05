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

use crate::SegmentError;
use imseg_halfedge::UnionFind;
pub use imseg_halfedge::topology::face_components;
use imseg_halfedge::topology::{FaceAdjacency, face_adjacency};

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
