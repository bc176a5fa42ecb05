//! Parts people would cut, from the spectral embedding: over-segment, snap the boundaries to
//! creases with a graph cut, split into connected pieces, merge by a normalized crease cost —
//! and, when asked, read `k` off the merges.
//!
//! k-means on eigenvectors makes balanced cuts; people cut small parts off at concave creases
//! (the minima rule of Hoffman and Richards, which the seed paper invokes and leaves as its
//! "boundary fitting" step). The stages here:
//!
//! 1. [`over_segment`]: k-means with many clusters on the whole band's embedding
//!    `φ_j / √λ_j` (constant modes dropped), faces by the majority of their vertices. Many
//!    small clusters put a boundary near every crease.
//! 2. [`snap_to_creases`]: Potts alpha-expansion over the faces. Data term: the negative log
//!    of a softmax over the clusters' embedding distances; pairwise term: cheap on sharp folds,
//!    cheaper still on concave ones, dear on flat ground. Boundaries slide onto creases.
//! 3. [`split_connected`]: every label becomes its face-connected pieces.
//! 4. [`merge_sequence`]: greedy merging of the adjacent pair that most lowers the boundary's
//!    crease cost per area (a normalized cut on crease costs), recorded as a hierarchy;
//!    [`labels_at`] cuts it at any `k` and [`k_from_merges`] picks `k` from its gains.
//!
//! Every stage is a named function with its diagnostics; [`parts`] runs them in order.

use std::cmp::Ordering;
use std::collections::{BTreeMap, BinaryHeap};
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::SegmentError;
use crate::expansion::{ExpansionConfig, ExpansionReport, alpha_expansion};
use crate::kmeans::{KMeansConfig, kmeans, kmeans_from, kmeans_weighted};
use crate::labels::face_labels;
use imseg_halfedge::DualGraph;
use imseg_halfedge::UnionFind;

/// How `k` is read off the merges for `-k auto` ([`k_from_merges`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct AutoK {
    /// Clusters of the over-segmentation when k is not known.
    pub over_segments: usize,
    /// Largest k the rule considers.
    pub max_k: usize,
    /// Smallest k the rule considers (below it, or when none qualifies, k = 2).
    pub min_k: usize,
    /// The merge into k must have gained this many times more than the next one.
    pub gain_ratio: f64,
    /// The next merge must remove a boundary whose mean crease cost `−ln a` is below this
    /// (a real crease: `a > e^−4`, a fold of more than 3.3°).
    pub max_crease: f64,
    /// The smaller part of the next merge must cover at least this share of the area; a
    /// segment below it is a sliver, merged before any other ([`merge_sequence`]).
    pub min_area_share: f64,
}

impl Default for AutoK {
    fn default() -> Self {
        Self {
            over_segments: 40,
            max_k: 15,
            min_k: 3,
            gain_ratio: 1.2,
            max_crease: 4.0,
            min_area_share: 0.01,
        }
    }
}

/// Options of [`parts`].
///
/// `Default`: the rules of the module docs with the constants below, stated once: over-segment
/// into `max(3k, 20)` clusters (40 when k is automatic); two expansion sweeps limited to a band
/// of [`band_rings`] steps around each label; Potts weight
/// `5 · (len / mean len) · (−ln max(a, 5e-6))`, times 0.08 on concave edges.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PartsConfig {
    /// Clusters of the over-segmentation for a fixed k: `max(factor · k, floor)`.
    pub over_factor: usize,
    /// See `over_factor`.
    pub over_floor: usize,
    /// Scale of the Potts weights against the data term.
    pub smoothness: f64,
    /// Factor on the Potts weight of a concave edge: people cut at concave creases (the
    /// minima rule), so a boundary there is cheap.
    pub concave_factor: f64,
    /// Smallest normalized angle `a` in `−ln max(a, floor)`: a flat edge's cost.
    pub angle_floor: f64,
    /// The data term's temperature is this times the mean squared distance of a face to its
    /// own cluster's centre.
    pub temperature_factor: f64,
    /// Expansion sweeps.
    pub sweeps: usize,
    /// Band of each expansion move in dual-graph steps; `None` = [`band_rings`] of the mesh.
    pub band_rings: Option<usize>,
    /// Lift the band limit: every face may take every label in every move.
    pub full_moves: bool,
    /// The automatic-k rule.
    pub auto_k: AutoK,
    /// k-means of the over-segmentation on the mesh: at most 30 Lloyd passes by default. The
    /// graph cut moves the boundaries afterwards, and the late passes move few points (dev
    /// models, `-k from-gt`: 1 − RI 0.152 with 300 passes from furthest-point seeds, 0.152
    /// with 30; 0.143 with 30 from the proxy's centres, 0.156 with 10).
    pub kmeans: KMeansConfig,
}

impl Default for PartsConfig {
    fn default() -> Self {
        Self {
            over_factor: 3,
            over_floor: 20,
            smoothness: 5.0,
            concave_factor: 0.08,
            angle_floor: 5e-6,
            temperature_factor: 2.0,
            sweeps: 2,
            band_rings: None,
            full_moves: false,
            auto_k: AutoK::default(),
            kmeans: KMeansConfig {
                max_iter: 30,
                ..KMeansConfig::default()
            },
        }
    }
}

/// The band of an expansion move on a mesh of `n_faces` faces: `max(8, ⌈0.05 · √F⌉)` steps.
///
/// Why: at uniform resolution a step is `~1/√F` of the mesh's size, so the band covers the
/// same share of the surface (about a twentieth of its width on each side of a boundary) at
/// any resolution, and the cuts grow with the boundaries' length times the band, i.e. linearly
/// in F; 8 steps at least so that coarse meshes still let a boundary travel to a nearby crease.
#[must_use]
pub fn band_rings(n_faces: usize) -> usize {
    ((0.05 * (n_faces as f64).sqrt()).ceil() as usize).max(8)
}

/// Per-dual-edge weights derived from the crease angle.
#[derive(Debug, Clone, PartialEq)]
pub struct CreaseWeights {
    /// Potts weight of the snapping energy.
    pub potts: Vec<f64>,
    /// Crease cost of the merging: `len · (−ln max(a, floor))`.
    pub cut: Vec<f64>,
}

/// The weights of every dual edge under `config`.
#[must_use]
pub fn crease_weights(dual: &DualGraph, config: &PartsConfig) -> CreaseWeights {
    let mean = dual.mean_length();
    let scale = if mean > 0.0 { 1.0 / mean } else { 0.0 };
    let mut out = CreaseWeights {
        potts: Vec::with_capacity(dual.edges.len()),
        cut: Vec::with_capacity(dual.edges.len()),
    };
    for e in &dual.edges {
        let s = -e.angle.max(config.angle_floor).ln();
        let shape = if e.concave {
            config.concave_factor
        } else {
            1.0
        };
        out.potts
            .push(config.smoothness * e.length * scale * s * shape);
        out.cut.push(e.length * s);
    }
    out
}

/// What the over-segmentation did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OverSegmentReport {
    /// Clusters asked.
    pub clusters: usize,
    /// Lloyd passes.
    pub kmeans_iterations: usize,
    /// Whether k-means converged.
    pub kmeans_converged: bool,
}

/// k-means with `clusters` clusters of the vertex embedding (`n × d` row-major), then faces by
/// the majority of their vertices. Returns face labels in `0..clusters`.
///
/// # Errors
/// As [`kmeans`] and [`face_labels`].
pub fn over_segment(
    points: &[f64],
    d: usize,
    triangles: &[[u32; 3]],
    clusters: usize,
    config: &KMeansConfig,
) -> Result<(Vec<u32>, OverSegmentReport), SegmentError> {
    let c = kmeans(points, d, clusters, config)?;
    faces_of(&c, points, d, triangles, clusters)
}

/// Faces by the majority of their vertices' clusters, with the report.
fn faces_of(
    c: &crate::kmeans::Clustering,
    points: &[f64],
    d: usize,
    triangles: &[[u32; 3]],
    clusters: usize,
) -> Result<(Vec<u32>, OverSegmentReport), SegmentError> {
    let faces = face_labels(triangles, &c.labels, points, d, &c.centroids)?;
    Ok((
        faces,
        OverSegmentReport {
            clusters,
            kmeans_iterations: c.iterations,
            kmeans_converged: c.converged,
        },
    ))
}

/// Where the over-segmentation's clusters come from.
#[derive(Debug, Clone, Copy)]
pub enum ClusterSource<'a> {
    /// k-means of the mesh's own vertex embedding.
    Mesh,
    /// k-means of the proxy's vertices (`points`, row-major `n_c × d`, the same embedding on
    /// the proxy, each vertex weighted by its area), then one assignment of every mesh vertex
    /// to the nearest centre.
    Proxy {
        /// The proxy's embedding.
        points: &'a [f64],
        /// Area of each proxy vertex.
        weights: &'a [f64],
    },
}

/// [`over_segment`] with centres found on the proxy: weighted k-means of the proxy's
/// embedding (to convergence: the proxy has ~2000 vertices whatever the mesh), then Lloyd
/// passes on the mesh from those centres (`config.max_iter` at most) and faces by majority.
/// From furthest-point seeds the mesh's own k-means needs hundreds of passes at K = 30
/// (4 s of Igea's 134k vertices); from the proxy's centres a few dozen settle it.
///
/// # Errors
/// As [`kmeans_weighted`] and [`face_labels`].
pub fn over_segment_from_proxy(
    proxy_points: &[f64],
    proxy_weights: &[f64],
    points: &[f64],
    d: usize,
    triangles: &[[u32; 3]],
    clusters: usize,
    config: &KMeansConfig,
) -> Result<(Vec<u32>, OverSegmentReport), SegmentError> {
    let coarse = kmeans_weighted(
        proxy_points,
        d,
        clusters,
        proxy_weights,
        &KMeansConfig::default(),
    )?;
    let c = kmeans_from(points, d, &coarse.centroids, config)?;
    faces_of(&c, points, d, triangles, clusters)
}

/// What the snapping did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnapReport {
    /// The data term's temperature T.
    pub temperature: f64,
    /// Band of each move in dual-graph steps (`null`: unlimited).
    pub band_rings: Option<usize>,
    /// Seconds spent on the data term (centres, distances, temperature).
    pub data_seconds: f64,
    /// The expansion's energies and moves.
    #[serde(flatten)]
    pub expansion: ExpansionReport,
}

/// Faces in fixed-size chunks, so that sums are formed in the same order on any thread count.
const CHUNK_FACES: usize = 4096;

/// The mean embedding of each face's three vertices, written into `out` (length d).
fn face_point(points: &[f64], d: usize, t: &[u32; 3], out: &mut [f64]) {
    for (j, o) in out.iter_mut().enumerate() {
        *o = (points[t[0] as usize * d + j]
            + points[t[1] as usize * d + j]
            + points[t[2] as usize * d + j])
            / 3.0;
    }
}

/// Snaps the labels' boundaries to creases: Potts alpha-expansion with data term
/// `D(f, l) = −ln softmax_l(−‖Y_f − μ_l‖² / T)` (`Y_f` the mean embedding of f's vertices,
/// `μ_l` the area-weighted centre of label l, `T` = `temperature_factor` × the mean over faces
/// of `‖Y_f − μ_{l_f}‖²`) and the Potts weights `weights`. The softmax's normalizer is the
/// same for every label of a face, so no move depends on it; it is left out of the energies
/// reported.
///
/// `labels` (values in `0..n_labels`) are changed in place.
pub fn snap_to_creases(
    dual: &DualGraph,
    points: &[f64],
    d: usize,
    triangles: &[[u32; 3]],
    labels: &mut [u32],
    n_labels: usize,
    weights: &[f64],
    config: &PartsConfig,
) -> SnapReport {
    let n_f = triangles.len();
    let t = Instant::now();
    // The mean embedding of every face, formed once: the moves read them again and again.
    let mut face_points = vec![0.0; n_f * d];
    if d > 0 {
        face_points
            .par_chunks_mut(d)
            .zip(triangles.par_iter())
            .for_each(|(y, t)| face_point(points, d, t, y));
    }
    let face_points = &face_points;
    // Area-weighted centres, summed chunk by chunk in a fixed order.
    let partial: Vec<(Vec<f64>, Vec<f64>)> = (0..n_f.div_ceil(CHUNK_FACES))
        .into_par_iter()
        .map(|c| {
            let mut sum = vec![0.0; n_labels * d];
            let mut area = vec![0.0; n_labels];
            for f in c * CHUNK_FACES..((c + 1) * CHUNK_FACES).min(n_f) {
                let y = &face_points[f * d..(f + 1) * d];
                let l = labels[f] as usize;
                let a = dual.areas[f];
                area[l] += a;
                for j in 0..d {
                    sum[l * d + j] += a * y[j];
                }
            }
            (sum, area)
        })
        .collect();
    let mut centres = vec![0.0; n_labels * d];
    let mut area = vec![0.0; n_labels];
    for (s, a) in &partial {
        for (x, y) in centres.iter_mut().zip(s) {
            *x += y;
        }
        for (x, y) in area.iter_mut().zip(a) {
            *x += y;
        }
    }
    for l in 0..n_labels {
        if area[l] > 0.0 {
            for j in 0..d {
                centres[l * d + j] /= area[l];
            }
        }
    }
    // ‖Y_f − μ_l‖², from the face points: a move reads only its band's faces, so an F × K
    // table of distances would cost more than it saves.
    let dist = |f: usize, l: u32| -> f64 {
        let y = &face_points[f * d..(f + 1) * d];
        let mu = &centres[l as usize * d..(l as usize + 1) * d];
        y.iter()
            .zip(mu)
            .map(|(a, b)| {
                let e = a - b;
                e * e
            })
            .sum()
    };
    // Summed over fixed chunks in order, so the same on any thread count.
    let own: f64 = (0..n_f.div_ceil(CHUNK_FACES))
        .into_par_iter()
        .map(|c| {
            (c * CHUNK_FACES..((c + 1) * CHUNK_FACES).min(n_f))
                .map(|f| dist(f, labels[f]))
                .sum::<f64>()
        })
        .collect::<Vec<f64>>()
        .iter()
        .sum::<f64>()
        / n_f.max(1) as f64;
    let temperature = (config.temperature_factor * own).max(f64::MIN_POSITIVE);
    // D(f, l) = d_fl / T + ln Σ_m exp(−d_fm / T). The log-sum-exp is the same for every label
    // of a face, so no move depends on it: it is left out, and the energies reported are the
    // Potts energy less the constant Σ_f ln Σ_m exp(−d_fm / T).
    let data = |f: usize, l: u32| dist(f, l) / temperature;
    let data_seconds = t.elapsed().as_secs_f64();
    let rings = if config.full_moves {
        None
    } else {
        Some(config.band_rings.unwrap_or_else(|| band_rings(n_f)))
    };
    let expansion = alpha_expansion(
        dual,
        weights,
        &data,
        n_labels,
        labels,
        &ExpansionConfig {
            sweeps: config.sweeps,
            band_rings: rings,
        },
    );
    SnapReport {
        temperature,
        band_rings: rings,
        data_seconds,
        expansion,
    }
}

/// Splits every label into its face-connected pieces (through shared edges). Returns labels
/// numbered `0..n` in order of first face, and n.
#[must_use]
pub fn split_connected(dual: &DualGraph, labels: &[u32]) -> (Vec<u32>, usize) {
    let mut uf = UnionFind::new(labels.len());
    for e in &dual.edges {
        let [f, g] = e.faces;
        if labels[f as usize] == labels[g as usize] {
            uf.union(f, g);
        }
    }
    uf.compact()
}

/// One merge of the hierarchy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Merge {
    /// The segment kept (smaller id) and the one merged into it, as numbered by
    /// [`split_connected`].
    pub into: u32,
    /// See `into`.
    pub from: u32,
    /// `B_S/A_S + B_T/A_T − (B_S + B_T − 2 W_ST)/(A_S + A_T)`.
    pub gain: f64,
    /// Length-weighted mean of `−ln max(a, floor)` over the removed boundary (`W_ST / L_ST`).
    pub crease: f64,
    /// Area of the smaller of the two parts over the whole area.
    pub area_share: f64,
}

/// The greedy merge hierarchy of a segmentation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MergeSequence {
    /// Segments before the first merge.
    pub n_initial: usize,
    /// Merges in order; merge `i` goes from `n_initial − i` to `n_initial − i − 1` segments.
    pub merges: Vec<Merge>,
}

impl MergeSequence {
    /// The merge that goes from `m` to `m − 1` segments, if there is one.
    #[must_use]
    pub fn merge_from(&self, m: usize) -> Option<&Merge> {
        self.n_initial
            .checked_sub(m)
            .and_then(|i| self.merges.get(i))
    }
}

#[derive(Debug, PartialEq)]
struct Candidate {
    /// One of the two is a sliver (below the area share): such merges come first.
    sliver: bool,
    gain: f64,
    s: u32,
    t: u32,
    stamp: (u32, u32),
}
impl Eq for Candidate {}
impl Ord for Candidate {
    fn cmp(&self, o: &Self) -> Ordering {
        // Slivers first, then the largest gain; ties to the smaller pair.
        self.sliver
            .cmp(&o.sliver)
            .then_with(|| self.gain.total_cmp(&o.gain))
            .then_with(|| o.s.cmp(&self.s))
            .then_with(|| o.t.cmp(&self.t))
    }
}
impl PartialOrd for Candidate {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Merges adjacent segments greedily, the pair with the largest gain
/// `B_S/A_S + B_T/A_T − (B_S + B_T − 2 W_ST)/(A_S + A_T)` first (B: the crease cost `cut` summed
/// over a segment's boundary, W_ST over the boundary S and T share, A: area), until no two
/// segments touch. Pairs where one segment covers less than `sliver_share` of the area come
/// before all others (by gain among themselves): a sliver is no part, whatever its boundary
/// costs — a folded-over triangle has a boundary of zero crease cost, which no gain would
/// ever remove.
///
/// `labels` must be numbered `0..n` (as [`split_connected`] gives them).
#[must_use]
pub fn merge_sequence(
    dual: &DualGraph,
    labels: &[u32],
    n: usize,
    cut: &[f64],
    sliver_share: f64,
) -> MergeSequence {
    let mut area = vec![0.0; n];
    for (f, &l) in labels.iter().enumerate() {
        area[l as usize] += dual.areas[f];
    }
    let total: f64 = area.iter().sum();
    let mut boundary = vec![0.0; n];
    // Shared boundary of each adjacent pair: (crease cost W, length L).
    let mut shared: Vec<BTreeMap<u32, (f64, f64)>> = vec![BTreeMap::new(); n];
    for (i, e) in dual.edges.iter().enumerate() {
        let (a, b) = (labels[e.faces[0] as usize], labels[e.faces[1] as usize]);
        if a == b {
            continue;
        }
        boundary[a as usize] += cut[i];
        boundary[b as usize] += cut[i];
        for (x, y) in [(a, b), (b, a)] {
            let w = shared[x as usize].entry(y).or_insert((0.0, 0.0));
            w.0 += cut[i];
            w.1 += e.length;
        }
    }
    let gain = |area: &[f64], boundary: &[f64], s: u32, t: u32, w: f64| -> f64 {
        let (s, t) = (s as usize, t as usize);
        let (a_s, a_t) = (
            area[s].max(f64::MIN_POSITIVE),
            area[t].max(f64::MIN_POSITIVE),
        );
        boundary[s] / a_s + boundary[t] / a_t - (boundary[s] + boundary[t] - 2.0 * w) / (a_s + a_t)
    };
    let is_sliver = |area: &[f64], s: u32, t: u32| {
        area[s as usize].min(area[t as usize]) < sliver_share * total
    };
    let mut version = vec![0u32; n];
    let mut heap = BinaryHeap::new();
    for s in 0..n as u32 {
        for (&t, &(w, _)) in &shared[s as usize] {
            if s < t {
                heap.push(Candidate {
                    sliver: is_sliver(&area, s, t),
                    gain: gain(&area, &boundary, s, t, w),
                    s,
                    t,
                    stamp: (0, 0),
                });
            }
        }
    }
    let mut merges = Vec::new();
    while let Some(c) = heap.pop() {
        if c.stamp != (version[c.s as usize], version[c.t as usize]) {
            continue; // one of the two has changed since
        }
        let (s, t) = (c.s, c.t);
        let (w, len) = shared[s as usize][&t];
        merges.push(Merge {
            into: s,
            from: t,
            gain: c.gain,
            crease: if len > 0.0 { w / len } else { 0.0 },
            area_share: area[s as usize].min(area[t as usize]) / total.max(f64::MIN_POSITIVE),
        });
        // t joins s: areas and boundaries add, less the boundary they shared.
        area[s as usize] += area[t as usize];
        boundary[s as usize] += boundary[t as usize] - 2.0 * w;
        let t_nbrs = std::mem::take(&mut shared[t as usize]);
        shared[s as usize].remove(&t);
        for (u, (wu, lu)) in t_nbrs {
            if u == s {
                continue;
            }
            let e = shared[s as usize].entry(u).or_insert((0.0, 0.0));
            e.0 += wu;
            e.1 += lu;
            let back = shared[u as usize].remove(&t).unwrap_or((0.0, 0.0));
            let e = shared[u as usize].entry(s).or_insert((0.0, 0.0));
            e.0 += back.0;
            e.1 += back.1;
        }
        version[s as usize] += 1;
        version[t as usize] += 1;
        for (&u, &(wu, _)) in &shared[s as usize] {
            let (a, b) = if s < u { (s, u) } else { (u, s) };
            heap.push(Candidate {
                sliver: is_sliver(&area, a, b),
                gain: gain(&area, &boundary, a, b, wu),
                s: a,
                t: b,
                stamp: (version[a as usize], version[b as usize]),
            });
        }
    }
    MergeSequence {
        n_initial: n,
        merges,
    }
}

/// The labels after merging down to `k` segments (or as far as the merges go), numbered
/// `0..m` in order of first face. Returns them and m.
#[must_use]
pub fn labels_at(labels: &[u32], seq: &MergeSequence, k: usize) -> (Vec<u32>, usize) {
    let n = seq.n_initial;
    let steps = n.saturating_sub(k).min(seq.merges.len());
    let mut uf = UnionFind::new(n);
    for m in &seq.merges[..steps] {
        uf.union(m.into, m.from);
    }
    let (root, _) = uf.compact();
    let merged: Vec<u32> = labels.iter().map(|&l| root[l as usize]).collect();
    crate::labels::relabel_compact(&merged)
}

/// `k` read off the merges: for k from `min(max_k, n₀)` down to `min_k`, the first k where
/// the merge into k gained at least `gain_ratio` times the next one (`g_{k+1} ≥ ratio · g_k`;
/// true at k = n₀, where there was no merge into k), the next merge would remove a real crease
/// (`f_k < max_crease`) and its smaller part is not a sliver (`a_k ≥ min_area_share`); else 2.
/// (`g_m`, `f_m`, `a_m`: gain, crease and area share of the merge from m to m − 1 segments.)
#[must_use]
pub fn k_from_merges(seq: &MergeSequence, rule: &AutoK) -> usize {
    let n0 = seq.n_initial;
    let top = rule.max_k.min(n0);
    for k in (rule.min_k..=top).rev() {
        let Some(next) = seq.merge_from(k) else {
            // Nothing merges below k (separate components): k is where merging ends.
            return k;
        };
        let ratio_ok = match seq.merge_from(k + 1) {
            Some(into) => into.gain >= rule.gain_ratio * next.gain,
            None => true,
        };
        if ratio_ok && next.crease < rule.max_crease && next.area_share >= rule.min_area_share {
            return k;
        }
    }
    2
}

/// Everything [`parts`] found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartsReport {
    /// The over-segmentation.
    pub over_segmentation: OverSegmentReport,
    /// The snapping.
    pub snap: SnapReport,
    /// Labels of the over-segmentation that vanished in the snapping.
    pub labels_emptied: usize,
    /// Pieces after the connected split (n₀).
    pub pieces: usize,
    /// The merge hierarchy.
    pub merges: MergeSequence,
    /// The k the merges gave (under `-k auto`), or the k asked.
    pub k: usize,
    /// Whether k was read off the merges.
    pub k_from_merges: bool,
    /// Wall time of each sub-stage, seconds.
    pub seconds: PartsSeconds,
}

/// Wall time of the sub-stages of [`parts`], seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PartsSeconds {
    /// [`over_segment`].
    pub over_segment: f64,
    /// [`snap_to_creases`].
    pub snap: f64,
    /// [`split_connected`] and [`merge_sequence`].
    pub merge: f64,
}

/// The pieces after snapping and splitting, with the hierarchy over them.
#[derive(Debug, Clone)]
pub struct Parts {
    /// Face labels after the connected split, `0..n₀`.
    pub pieces: Vec<u32>,
    /// Diagnostics, including the merges.
    pub report: PartsReport,
}

impl Parts {
    /// Face labels at `k` segments (numbered in order of first face) and their count.
    #[must_use]
    pub fn at(&self, k: usize) -> (Vec<u32>, usize) {
        labels_at(&self.pieces, &self.report.merges, k)
    }
}

/// The whole stage: over-segmentation of the embedding (`points`, `n × d`; centres from
/// `source`), snapping, split and the merge hierarchy. `k`: the wanted count, or `None` to
/// read it off the merges.
///
/// # Errors
/// As [`over_segment`].
pub fn parts(
    dual: &DualGraph,
    points: &[f64],
    d: usize,
    triangles: &[[u32; 3]],
    source: ClusterSource<'_>,
    k: Option<usize>,
    config: &PartsConfig,
) -> Result<Parts, SegmentError> {
    let n_vertices = points.len() / d.max(1);
    let clusters = match k {
        Some(k) => (config.over_factor * k).max(config.over_floor),
        None => config.auto_k.over_segments,
    }
    .min(n_vertices)
    .max(1);
    let mut seconds = PartsSeconds::default();
    let t = Instant::now();
    let config_kmeans = &config.kmeans;
    let (mut labels, over) = match source {
        ClusterSource::Mesh => over_segment(points, d, triangles, clusters, config_kmeans)?,
        ClusterSource::Proxy {
            points: proxy,
            weights,
        } => {
            let n_proxy = proxy.len() / d.max(1);
            over_segment_from_proxy(
                proxy,
                weights,
                points,
                d,
                triangles,
                clusters.min(n_proxy).max(1),
                config_kmeans,
            )?
        }
    };
    seconds.over_segment = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let weights = crease_weights(dual, config);
    let snap = snap_to_creases(
        dual,
        points,
        d,
        triangles,
        &mut labels,
        clusters,
        &weights.potts,
        config,
    );
    let mut used = vec![false; clusters];
    for &l in &labels {
        used[l as usize] = true;
    }
    let labels_emptied = used.iter().filter(|&&u| !u).count();
    seconds.snap = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (pieces, n0) = split_connected(dual, &labels);
    let merges = merge_sequence(
        dual,
        &pieces,
        n0,
        &weights.cut,
        config.auto_k.min_area_share,
    );
    seconds.merge = t.elapsed().as_secs_f64();
    let (k, from_merges) = match k {
        Some(k) => (k, false),
        None => (k_from_merges(&merges, &config.auto_k), true),
    };
    Ok(Parts {
        pieces,
        report: PartsReport {
            over_segmentation: over,
            snap,
            labels_emptied,
            pieces: n0,
            merges,
            k,
            k_from_merges: from_merges,
            seconds,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use imseg_halfedge::{DualEdge, dual_graph};

    /// A 2 × n strip of unit squares in the plane, folded upwards (a valley) at column `fold`.
    fn valley(n: usize, fold: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let mut p = Vec::new();
        for i in 0..=n {
            let z = if i > fold { (i - fold) as f64 } else { 0.0 };
            let x = i.min(fold) as f64;
            for j in 0..=2 {
                p.push([x, j as f64, z]);
            }
        }
        let mut t = Vec::new();
        for i in 0..n as u32 {
            for j in 0..2u32 {
                let a = i * 3 + j;
                let (b, c, d) = (a + 3, a + 4, a + 1);
                t.push([a, b, c]);
                t.push([a, c, d]);
            }
        }
        (p, t)
    }

    #[test]
    fn weights_are_cheap_on_concave_folds_and_dear_on_flat_ground() {
        let (p, t) = valley(6, 3);
        let dual = dual_graph(&p, &t);
        let config = PartsConfig::default();
        let w = crease_weights(&dual, &config);
        // Edges of length 1: the right-angled concave fold against flat ground.
        let of = |fold: bool| {
            dual.edges
                .iter()
                .zip(&w.potts)
                .find(|(e, _)| (e.angle > 0.1) == fold && (e.length - 1.0).abs() < 1e-12)
                .map(|(e, &x)| (*e, x))
                .expect("such an edge")
        };
        let (fold, w_fold) = of(true);
        let (flat, w_flat) = of(false);
        assert!(fold.concave && !flat.concave);
        let mean = dual.mean_length();
        assert!(
            (w_fold - 5.0 / mean * 2f64.ln() * 0.08).abs() < 1e-12,
            "{w_fold}"
        );
        assert!((w_flat - 5.0 / mean * -(5e-6f64.ln())).abs() < 1e-12);
        assert!(w_fold * 100.0 < w_flat);
        // The crease cost of merging ignores convexity: flat ground is dear.
        let cut = |e: &DualEdge| w.cut[dual.edges.iter().position(|x| x == e).unwrap()];
        assert!(cut(&fold) * 10.0 < cut(&flat));
    }

    #[test]
    fn merging_removes_flat_boundaries_before_creases() {
        let (p, t) = valley(6, 3);
        let dual = dual_graph(&p, &t);
        let w = crease_weights(&dual, &PartsConfig::default());
        // Three pieces: columns 0–1, 2 (both flat), 3–5 (the raised part).
        let labels: Vec<u32> = t
            .iter()
            .map(|tri| {
                let x = tri.iter().map(|&v| (v / 3) as usize).min().unwrap_or(0);
                match x {
                    0 | 1 => 0,
                    2 => 1,
                    _ => 2,
                }
            })
            .collect();
        let seq = merge_sequence(&dual, &labels, 3, &w.cut, 0.0);
        assert_eq!(seq.merges.len(), 2);
        assert_eq!((seq.merges[0].into, seq.merges[0].from), (0, 1), "{seq:?}");
        assert!(seq.merges[0].crease > seq.merges[1].crease);
        let (two, n) = labels_at(&labels, &seq, 2);
        assert_eq!(n, 2);
        assert!(two.iter().zip(&labels).all(|(&a, &b)| (a == 1) == (b == 2)));
    }

    #[test]
    fn slivers_merge_first() {
        let (p, t) = valley(6, 3);
        let dual = dual_graph(&p, &t);
        let w = crease_weights(&dual, &PartsConfig::default());
        // Left flat half, the raised half, and one triangle of the raised half on its own
        // (0.5 of the area 12: a 4 % share) along the crease, where its boundary is cheapest.
        let mut labels: Vec<u32> = (0..t.len()).map(|f| u32::from(f >= 12)).collect();
        labels[12] = 2;
        let by_gain = merge_sequence(&dual, &labels, 3, &w.cut, 0.0);
        let sliver_first = merge_sequence(&dual, &labels, 3, &w.cut, 0.05);
        let first = sliver_first.merges[0];
        assert!(first.from == 2 || first.into == 2, "{sliver_first:?}");
        assert!(first.area_share < 0.05);
        assert_eq!(by_gain.merges.len(), 2);
        // At two segments the sliver rule leaves the two halves.
        let (two, n) = labels_at(&labels, &sliver_first, 2);
        assert_eq!(n, 2);
        assert_eq!(two.iter().filter(|&&l| l == two[0]).count(), 12);
    }

    #[test]
    fn split_gives_connected_pieces() {
        let (p, t) = valley(4, 2);
        let dual = dual_graph(&p, &t);
        // Label 0 on the first and last column, 1 between: label 0 has two pieces.
        let labels: Vec<u32> = (0..t.len())
            .map(|f| u32::from(f / 4 == 1 || f / 4 == 2))
            .collect();
        let (pieces, n) = split_connected(&dual, &labels);
        assert_eq!(n, 3);
        assert_ne!(pieces[0], pieces[t.len() - 1]);
    }

    #[test]
    fn k_rule_reads_the_gain_drop() {
        let m = |gain: f64, crease: f64| Merge {
            into: 0,
            from: 1,
            gain,
            crease,
            area_share: 0.2,
        };
        // 6 pieces; merges 6→5, 5→4 gain a lot, 4→3 little and across a crease.
        let seq = MergeSequence {
            n_initial: 6,
            merges: vec![
                m(10.0, 9.0),
                m(8.0, 9.0),
                m(2.0, 1.0),
                m(1.9, 1.0),
                m(1.8, 1.0),
            ],
        };
        assert_eq!(k_from_merges(&seq, &AutoK::default()), 4);
        // No gain drop anywhere, flat boundaries only: k = 2.
        let flat = MergeSequence {
            n_initial: 4,
            merges: vec![m(1.0, 9.0), m(1.0, 9.0), m(1.0, 9.0)],
        };
        assert_eq!(k_from_merges(&flat, &AutoK::default()), 2);
    }
}
