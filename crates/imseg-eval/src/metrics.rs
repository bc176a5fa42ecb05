//! The Princeton Segmentation Benchmark metrics between a predicted per-face labeling and a
//! ground truth: Rand Index error, Hamming distance (Rm, Rf), GCE, LCE and Cut Discrepancy.
//!
//! References: X. Chen, A. Golovinskiy, T. Funkhouser, "A Benchmark for 3D Mesh Segmentation",
//! ACM TOG (SIGGRAPH) 2009, Sec. 4; its reference implementation `segEval`
//! (`EvaluationMethods.h` of MeshsegBenchmark-1.0, read in the public copy in the `cearto/zen`
//! repository, `Code/ExpFab/Benchmark/src/apps/segEval/`); W. Rand, JASA 1971; Q. Huang,
//! B. Dom, ICIP 1995 (Hamming distance); D. Martin et al., ICCV 2001 (GCE, LCE).
//!
//! # Our reading of the definitions
//!
//! S1 is the prediction, S2 the ground truth. A face f carries a weight w_f (its area or 1, see
//! [`MetricWeighting`]); W = Σ w_f; N_ij is the weight of faces with predicted label i and true
//! label j; A_i = Σ_j N_ij, B_j = Σ_i N_ij.
//!
//! - **Rand Index error** (1 − RI: the weighted fraction of face pairs on which the two
//!   segmentations disagree about "same segment"), over pairs of distinct faces weighted by
//!   w_f·w_g: `(Σ A_i² + Σ B_j² − 2 Σ N_ij²) / (W² − Σ w_f²)`. With unit weights this is exactly
//!   segEval's `[Σ C(a_i,2) + Σ C(b_j,2) − 2 Σ C(n_ij,2)] / C(n,2)`. (segEval divides by the
//!   integer `(n−1)/2`, a truncation that changes the value by at most 1/(n−1) relative; we do
//!   not reproduce it.)
//! - **Hamming distance**: `D_H(S1⇒S2) = Σ_j (B_j − max_i N_ij)` (each true segment matched to
//!   its best predicted one), `Rm = D_H(S1⇒S2) / W` (missing rate), `Rf = D_H(S2⇒S1) / W =
//!   Σ_i (A_i − max_j N_ij) / W` (false alarm rate), distance `(Rm + Rf) / 2`.
//! - **Consistency errors**: for a face in cell (i, j), `E12 = 1 − N_ij / A_i` (the part of its
//!   predicted segment outside its true one) and `E21 = 1 − N_ij / B_j`;
//!   `GCE = min(Σ_f w_f E12, Σ_f w_f E21) / W`, `LCE = Σ_f w_f min(E12, E21) / W`. Both are 0
//!   when one segmentation refines the other. The segment sizes inside E (N, A, B) and the
//!   face weights w_f outside it may be weighted differently (see below).
//! - **Cut Discrepancy**: the cut of a segmentation is the set of vertices on edges whose two
//!   faces have different labels (boundary edges are never cut). Distances are shortest paths
//!   along mesh edges (Dijkstra, Euclidean edge lengths) to the nearest vertex of the other cut.
//!   segEval pools both directions: `CD = (Σ_{v∈C1} d(v, C2) + Σ_{v∈C2} d(v, C1)) /
//!   (|C1| + |C2|) / avgRadius`, where avgRadius is the area-weighted mean distance from the
//!   face centroids to the area-weighted centroid of the surface (GAPS' `R3Mesh::AverageRadius`).
//!   CD is undefined (None) when either segmentation has no cut (segEval writes no score then).
//!   Cut vertices that cannot reach the other cut (a different mesh component without cut) are
//!   left out of the mean; PSB meshes are single components, where this never happens.
//!
//! # Weighting
//!
//! The benchmark paper defines the consistency errors per face with set sizes by area,
//! `E(S1, S2, f) = |R(S1, f) \ R(S2, f)| / |R(S1, f)|`, and averages them over faces
//! (`GCE = min(Σ_f E12, Σ_f E21) / #faces`): area inside E, face count outside. It weights the
//! Hamming distance by area and counts faces in the Rand Index. [`MetricWeighting::Benchmark`]
//! (the default) is exactly that; on the 38 PSB dev models, each human segmentation scored
//! against the model's others gives 1 − RI 0.092, GCE 0.069, LCE 0.045 (a test checks it).
//! [`MetricWeighting::Area`] weights every metric by area consistently,
//! [`MetricWeighting::FaceCount`] none.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use serde::{Deserialize, Serialize};

use crate::EvalError;
use imseg_halfedge::geometry::face_areas;
use imseg_halfedge::topology::{for_each_edge_group, sorted_edge_faces};

/// How faces are weighted in the region-based metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub enum MetricWeighting {
    /// As the benchmark defines them: Hamming by face area; Rand Index by face count; GCE and
    /// LCE with segment sizes by area, averaged over faces.
    #[default]
    Benchmark,
    /// Every metric by face area (a face counts as much as the surface it covers).
    Area,
    /// Every metric by face count.
    FaceCount,
}

/// How the two directions of the Cut Discrepancy are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub enum CutAverage {
    /// segEval: one mean over the cut vertices of both segmentations.
    #[default]
    Pooled,
    /// The average of the two directed means, `(mean_{C1} d(·, C2) + mean_{C2} d(·, C1)) / 2`;
    /// equal to `Pooled` when both cuts have the same number of vertices.
    MeanOfDirections,
}

/// Options for [`evaluate_with`] and [`evaluate_many_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub struct MetricsConfig {
    /// Face weighting; default [`MetricWeighting::Benchmark`].
    pub weighting: MetricWeighting,
    /// Cut Discrepancy combination; default [`CutAverage::Pooled`].
    pub cut_average: CutAverage,
}

/// The benchmark metrics of one prediction (against one truth, or averaged over several).
/// All are errors: 0 is perfect.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Metrics {
    /// 1 − Rand Index, in [0, 1].
    pub rand_index_error: f64,
    /// Hamming distance `(Rm + Rf) / 2`, in [0, 1].
    pub hamming: f64,
    /// Missing rate Rm = D_H(pred ⇒ truth) / W, in [0, 1].
    pub hamming_rm: f64,
    /// False alarm rate Rf = D_H(truth ⇒ pred) / W, in [0, 1].
    pub hamming_rf: f64,
    /// Global Consistency Error, in [0, 1].
    pub gce: f64,
    /// Local Consistency Error, in [0, 1], ≤ GCE.
    pub lce: f64,
    /// Cut Discrepancy in units of avgRadius, ≥ 0; None when undefined (a segmentation without
    /// cut, or, averaged, no truth where it is defined).
    pub cut_discrepancy: Option<f64>,
}

/// The benchmark's normalization length for Cut Discrepancy: the area-weighted mean distance
/// from the face centroids to the area-weighted centroid of the surface (GAPS'
/// `R3Mesh::AverageRadius`), in length units. 0 for a mesh of zero area.
///
/// # Errors
/// [`EvalError::VertexOutOfRange`] for a bad index, [`EvalError::NonFinite`] for a NaN/∞
/// coordinate.
pub fn average_radius(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<f64, EvalError> {
    check_mesh(positions, triangles)?;
    Ok(average_radius_unchecked(
        positions,
        triangles,
        &face_areas(positions, triangles),
    ))
}

fn average_radius_unchecked(positions: &[[f64; 3]], triangles: &[[u32; 3]], area: &[f64]) -> f64 {
    let centroid = |t: &[u32; 3]| -> [f64; 3] {
        let mut c = [0.0; 3];
        for &v in t {
            for (ci, pi) in c.iter_mut().zip(positions[v as usize]) {
                *ci += pi / 3.0;
            }
        }
        c
    };
    let total: f64 = area.iter().sum();
    if total <= 0.0 {
        return 0.0;
    }
    let mut center = [0.0; 3];
    for (t, &a) in triangles.iter().zip(area) {
        let c = centroid(t);
        for i in 0..3 {
            center[i] += a * c[i];
        }
    }
    for x in &mut center {
        *x /= total;
    }
    let mut dist = 0.0;
    for (t, &a) in triangles.iter().zip(area) {
        let c = centroid(t);
        let d2: f64 = (0..3)
            .map(|i| (c[i] - center[i]) * (c[i] - center[i]))
            .sum();
        dist += a * d2.sqrt();
    }
    dist / total
}

fn check_mesh(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<(), EvalError> {
    if let Some(i) = positions
        .iter()
        .position(|p| p.iter().any(|x| !x.is_finite()))
    {
        return Err(EvalError::NonFinite {
            what: "positions",
            index: i,
        });
    }
    for (f, t) in triangles.iter().enumerate() {
        for &v in t {
            if v as usize >= positions.len() {
                return Err(EvalError::VertexOutOfRange {
                    face: f,
                    vertex: v,
                    n_vertices: positions.len(),
                });
            }
        }
    }
    Ok(())
}

fn check_labels(
    triangles: &[[u32; 3]],
    labels: &[u32],
    what: &'static str,
) -> Result<(), EvalError> {
    if labels.len() != triangles.len() {
        return Err(EvalError::LengthMismatch {
            what,
            expected: triangles.len(),
            actual: labels.len(),
        });
    }
    Ok(())
}

/// The benchmark metrics of `pred` against one ground truth `truth`, with the default
/// [`MetricsConfig`] (segEval's weighting and pooled Cut Discrepancy).
///
/// Shapes: `positions` #V, `triangles` #F, `pred` and `truth` #F labels (any u32 values; only
/// equality matters).
///
/// # Example
/// ```
/// use imseg_eval::metrics::evaluate;
/// // Two triangles of a unit square, split along the diagonal in the truth.
/// let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
/// let t = [[0, 1, 2], [0, 2, 3]];
/// let same = evaluate(&p, &t, &[7, 3], &[0, 1]).unwrap();
/// assert_eq!((same.rand_index_error, same.cut_discrepancy), (0.0, Some(0.0)));
/// let one = evaluate(&p, &t, &[0, 0], &[0, 1]).unwrap();
/// assert_eq!(one.rand_index_error, 1.0); // the only pair disagrees
/// assert_eq!(one.cut_discrepancy, None); // no predicted cut
/// ```
///
/// # Errors
/// See [`evaluate_with`].
pub fn evaluate(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    pred: &[u32],
    truth: &[u32],
) -> Result<Metrics, EvalError> {
    evaluate_with(positions, triangles, pred, truth, &MetricsConfig::default())
}

/// The benchmark metrics of `pred` against `truth` with explicit options; see the module docs
/// for the definitions. Cost O(F log F + V log V).
///
/// # Errors
/// [`EvalError::Empty`] (no faces), [`EvalError::LengthMismatch`] (labels ≠ #F),
/// [`EvalError::VertexOutOfRange`], [`EvalError::NonFinite`] (coordinates),
/// [`EvalError::ZeroArea`] (area weighting on a mesh of zero area).
pub fn evaluate_with(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    pred: &[u32],
    truth: &[u32],
    config: &MetricsConfig,
) -> Result<Metrics, EvalError> {
    let prep = Prepared::new(positions, triangles, config)?;
    check_labels(triangles, pred, "predicted face labels")?;
    let cut = prep.cut_field(pred);
    prep.evaluate(pred, &cut, truth)
}

/// The metrics of `pred` averaged over several ground truths (as the benchmark averages over the
/// human segmentations of a model), with the default [`MetricsConfig`]. Cut Discrepancy is
/// averaged over the truths where it is defined.
///
/// # Errors
/// [`EvalError::Empty`] when `truths` is empty; otherwise as [`evaluate_with`].
pub fn evaluate_many(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    pred: &[u32],
    truths: &[Vec<u32>],
) -> Result<Metrics, EvalError> {
    evaluate_many_with(
        positions,
        triangles,
        pred,
        truths,
        &MetricsConfig::default(),
    )
}

/// [`evaluate_many`] with explicit options. The mesh-dependent parts (areas, edge graph, the
/// prediction's cut distances) are computed once for all truths.
///
/// # Errors
/// As [`evaluate_many`].
pub fn evaluate_many_with(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    pred: &[u32],
    truths: &[Vec<u32>],
    config: &MetricsConfig,
) -> Result<Metrics, EvalError> {
    Ok(mean_of(&evaluate_each_with(
        positions, triangles, pred, truths, config,
    )?))
}

/// The metrics of `pred` against each of `truths` (in their order), with explicit options; the
/// mesh-dependent parts (areas, edge graph, the prediction's cut distances) are computed once
/// for all truths.
///
/// # Errors
/// [`EvalError::Empty`] when `truths` is empty; otherwise as [`evaluate_with`].
pub fn evaluate_each_with(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    pred: &[u32],
    truths: &[Vec<u32>],
    config: &MetricsConfig,
) -> Result<Vec<Metrics>, EvalError> {
    if truths.is_empty() {
        return Err(EvalError::Empty {
            what: "ground truths",
        });
    }
    let prep = Prepared::new(positions, triangles, config)?;
    check_labels(triangles, pred, "predicted face labels")?;
    let cut = prep.cut_field(pred);
    truths
        .iter()
        .map(|t| prep.evaluate(pred, &cut, t))
        .collect()
}

/// The mean of per-truth metrics, as [`evaluate_many`] reports it: Cut Discrepancy over the
/// truths where it is defined (`None` when it is defined for none, or `all` is empty).
#[must_use]
pub fn mean_of(all: &[Metrics]) -> Metrics {
    let n = all.len() as f64;
    let mean = |f: fn(&Metrics) -> f64| all.iter().map(f).sum::<f64>() / n;
    let cds: Vec<f64> = all.iter().filter_map(|m| m.cut_discrepancy).collect();
    Metrics {
        rand_index_error: mean(|m| m.rand_index_error),
        hamming: mean(|m| m.hamming),
        hamming_rm: mean(|m| m.hamming_rm),
        hamming_rf: mean(|m| m.hamming_rf),
        gce: mean(|m| m.gce),
        lce: mean(|m| m.lce),
        cut_discrepancy: if cds.is_empty() {
            None
        } else {
            Some(cds.iter().sum::<f64>() / cds.len() as f64)
        },
    }
}

/// Mesh data shared by all evaluations on one mesh.
struct Prepared<'a> {
    triangles: &'a [[u32; 3]],
    config: MetricsConfig,
    area: Vec<f64>,
    /// Sorted (edge key, face) list: the faces around every edge.
    edge_faces: Vec<(u64, u32)>,
    /// Vertex graph in CSR form with Euclidean edge lengths.
    vstart: Vec<usize>,
    vnbr: Vec<(u32, f64)>,
    avg_radius: f64,
}

impl<'a> Prepared<'a> {
    fn new(
        positions: &[[f64; 3]],
        triangles: &'a [[u32; 3]],
        config: &MetricsConfig,
    ) -> Result<Self, EvalError> {
        if triangles.is_empty() {
            return Err(EvalError::Empty { what: "triangles" });
        }
        check_mesh(positions, triangles)?;
        let area = face_areas(positions, triangles);
        let total: f64 = area.iter().sum();
        let uses_area = config.weighting != MetricWeighting::FaceCount;
        if uses_area && total <= 0.0 {
            return Err(EvalError::ZeroArea);
        }
        let edge_faces = sorted_edge_faces(triangles);
        let n_v = positions.len();
        let mut half: Vec<(u32, u32, f64)> = Vec::new();
        for_each_edge_group(&edge_faces, |key, _| {
            let (a, b) = ((key >> 32) as u32, key as u32);
            let (pa, pb) = (positions[a as usize], positions[b as usize]);
            let len = ((pa[0] - pb[0]).powi(2) + (pa[1] - pb[1]).powi(2) + (pa[2] - pb[2]).powi(2))
                .sqrt();
            half.push((a, b, len));
            half.push((b, a, len));
        });
        half.sort_unstable_by_key(|x| (x.0, x.1));
        let mut vstart = vec![0usize; n_v + 1];
        for &(a, _, _) in &half {
            vstart[a as usize + 1] += 1;
        }
        for v in 0..n_v {
            vstart[v + 1] += vstart[v];
        }
        let vnbr = half.into_iter().map(|(_, b, l)| (b, l)).collect();
        let avg_radius = average_radius_unchecked(positions, triangles, &area);
        Ok(Self {
            triangles,
            config: *config,
            area,
            edge_faces,
            vstart,
            vnbr,
            avg_radius,
        })
    }

    /// The cut of `pred` and the mesh-edge distance of every vertex to it (empty when there is
    /// no cut), computed once per prediction.
    fn cut_field(&self, pred: &[u32]) -> CutField {
        let vertices = self.cut_vertices(pred);
        let dist = if vertices.is_empty() {
            Vec::new()
        } else {
            self.distances_from(&vertices)
        };
        CutField { vertices, dist }
    }

    fn evaluate(
        &self,
        pred: &[u32],
        pred_cut: &CutField,
        truth: &[u32],
    ) -> Result<Metrics, EvalError> {
        check_labels(self.triangles, truth, "ground-truth face labels")?;
        let table = Contingency::new(pred, truth, &self.area);
        // (Rand Index, Hamming, consistency segment sizes, consistency face frequency).
        let (ri_w, ham_w, ce_sizes, ce_freq) = match self.config.weighting {
            MetricWeighting::Benchmark => {
                (Weight::Count, Weight::Area, Weight::Area, Weight::Count)
            }
            MetricWeighting::Area => (Weight::Area, Weight::Area, Weight::Area, Weight::Area),
            MetricWeighting::FaceCount => {
                (Weight::Count, Weight::Count, Weight::Count, Weight::Count)
            }
        };
        let rand_index_error = table.rand_index_error(ri_w, &self.area);
        let (hamming_rm, hamming_rf) = table.hamming(ham_w);
        let (gce, lce) = table.consistency(ce_sizes, ce_freq);
        Ok(Metrics {
            rand_index_error,
            hamming: 0.5 * (hamming_rm + hamming_rf),
            hamming_rm,
            hamming_rf,
            gce,
            lce,
            cut_discrepancy: self.cut_discrepancy(pred_cut, truth),
        })
    }

    /// Vertices on edges whose faces carry different labels, ascending.
    fn cut_vertices(&self, labels: &[u32]) -> Vec<u32> {
        let mut cut = Vec::new();
        for_each_edge_group(&self.edge_faces, |key, g| {
            let l0 = labels[g[0].1 as usize];
            if g.iter().any(|&(_, f)| labels[f as usize] != l0) {
                cut.push((key >> 32) as u32);
                cut.push(key as u32);
            }
        });
        cut.sort_unstable();
        cut.dedup();
        cut
    }

    /// Multi-source Dijkstra along mesh edges; unreachable vertices get +∞.
    fn distances_from(&self, sources: &[u32]) -> Vec<f64> {
        let n_v = self.vstart.len() - 1;
        let mut dist = vec![f64::INFINITY; n_v];
        let mut heap = BinaryHeap::new();
        for &s in sources {
            dist[s as usize] = 0.0;
            heap.push(HeapItem(0.0, s));
        }
        while let Some(HeapItem(d, v)) = heap.pop() {
            if d > dist[v as usize] {
                continue;
            }
            for &(w, len) in &self.vnbr[self.vstart[v as usize]..self.vstart[v as usize + 1]] {
                let nd = d + len;
                if nd < dist[w as usize] {
                    dist[w as usize] = nd;
                    heap.push(HeapItem(nd, w));
                }
            }
        }
        dist
    }

    fn cut_discrepancy(&self, pred_cut: &CutField, truth: &[u32]) -> Option<f64> {
        let c1 = &pred_cut.vertices;
        let c2 = self.cut_vertices(truth);
        if c1.is_empty() || c2.is_empty() || self.avg_radius <= 0.0 {
            return None;
        }
        let d_to_c1 = &pred_cut.dist;
        let d_to_c2 = self.distances_from(&c2);
        let directed = |from: &[u32], dist: &[f64]| -> (f64, usize) {
            from.iter()
                .map(|&v| dist[v as usize])
                .filter(|d| d.is_finite())
                .fold((0.0, 0), |(s, n), d| (s + d, n + 1))
        };
        let (s12, n12) = directed(c1, &d_to_c2);
        let (s21, n21) = directed(&c2, d_to_c1);
        let cd = match self.config.cut_average {
            CutAverage::Pooled => {
                if n12 + n21 == 0 {
                    return None;
                }
                (s12 + s21) / (n12 + n21) as f64
            }
            CutAverage::MeanOfDirections => {
                if n12 == 0 || n21 == 0 {
                    return None;
                }
                0.5 * (s12 / n12 as f64 + s21 / n21 as f64)
            }
        };
        Some(cd / self.avg_radius)
    }
}

/// A segmentation's cut vertices and every vertex's distance to them along mesh edges.
struct CutField {
    vertices: Vec<u32>,
    dist: Vec<f64>,
}

/// Min-heap entry for Dijkstra: ordered by distance (smallest first), then vertex.
#[derive(PartialEq)]
struct HeapItem(f64, u32);
impl Eq for HeapItem {}
impl Ord for HeapItem {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}
impl PartialOrd for HeapItem {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Weight {
    Count,
    Area,
}

/// Sparse contingency table of two labelings, with both face counts and areas per cell.
struct Contingency {
    /// Cells (i, j, count, area) with dense label indices, sorted by (i, j).
    cells: Vec<(usize, usize, f64, f64)>,
    /// Marginals of the prediction: (count, area) per predicted label.
    rows: Vec<(f64, f64)>,
    /// Marginals of the truth.
    cols: Vec<(f64, f64)>,
}

impl Contingency {
    fn new(pred: &[u32], truth: &[u32], area: &[f64]) -> Self {
        let dense = |labels: &[u32]| -> (Vec<usize>, usize) {
            let mut d = labels.to_vec();
            d.sort_unstable();
            d.dedup();
            let idx = labels
                .iter()
                .map(|l| d.binary_search(l).expect("label is in its own set"))
                .collect();
            (idx, d.len())
        };
        let (pi, np) = dense(pred);
        let (ti, nt) = dense(truth);
        let mut order: Vec<(usize, usize, usize)> =
            (0..pred.len()).map(|f| (pi[f], ti[f], f)).collect();
        order.sort_unstable();
        let mut cells: Vec<(usize, usize, f64, f64)> = Vec::new();
        let mut rows = vec![(0.0, 0.0); np];
        let mut cols = vec![(0.0, 0.0); nt];
        for (i, j, f) in order {
            match cells.last_mut() {
                Some(c) if c.0 == i && c.1 == j => {
                    c.2 += 1.0;
                    c.3 += area[f];
                }
                _ => cells.push((i, j, 1.0, area[f])),
            }
            rows[i].0 += 1.0;
            rows[i].1 += area[f];
            cols[j].0 += 1.0;
            cols[j].1 += area[f];
        }
        Self { cells, rows, cols }
    }

    fn pick(w: Weight, m: (f64, f64)) -> f64 {
        match w {
            Weight::Count => m.0,
            Weight::Area => m.1,
        }
    }

    fn total(&self, w: Weight) -> f64 {
        self.rows.iter().map(|&r| Self::pick(w, r)).sum()
    }

    fn rand_index_error(&self, w: Weight, area: &[f64]) -> f64 {
        let sq = |x: f64| x * x;
        let total = self.total(w);
        let self_pairs: f64 = match w {
            Weight::Count => area.len() as f64,
            Weight::Area => area.iter().map(|a| a * a).sum(),
        };
        let denom = total * total - self_pairs;
        if denom <= 0.0 {
            return 0.0; // a single face: no pairs, no disagreement
        }
        let a: f64 = self.rows.iter().map(|&r| sq(Self::pick(w, r))).sum();
        let b: f64 = self.cols.iter().map(|&c| sq(Self::pick(w, c))).sum();
        let n: f64 = self
            .cells
            .iter()
            .map(|c| sq(Self::pick(w, (c.2, c.3))))
            .sum();
        ((a + b - 2.0 * n) / denom).clamp(0.0, 1.0)
    }

    fn hamming(&self, w: Weight) -> (f64, f64) {
        let total = self.total(w);
        let mut best_row = vec![0.0f64; self.rows.len()];
        let mut best_col = vec![0.0f64; self.cols.len()];
        for c in &self.cells {
            let x = Self::pick(w, (c.2, c.3));
            best_row[c.0] = best_row[c.0].max(x);
            best_col[c.1] = best_col[c.1].max(x);
        }
        // Rm: each true segment j keeps its best predicted overlap; Rf symmetric. Summing the
        // per-segment differences (not total − Σ best) keeps a refinement exactly at 0.
        let rm: f64 = self
            .cols
            .iter()
            .zip(&best_col)
            .map(|(&c, b)| Self::pick(w, c) - b)
            .sum::<f64>()
            / total;
        let rf: f64 = self
            .rows
            .iter()
            .zip(&best_row)
            .map(|(&r, b)| Self::pick(w, r) - b)
            .sum::<f64>()
            / total;
        (rm.clamp(0.0, 1.0), rf.clamp(0.0, 1.0))
    }

    /// GCE and LCE with segment sizes measured by `sizes` and faces counted by `freq`.
    fn consistency(&self, sizes: Weight, freq: Weight) -> (f64, f64) {
        let total = self.total(freq);
        let (mut e12, mut e21, mut emin) = (0.0, 0.0, 0.0);
        for c in &self.cells {
            let x = Self::pick(sizes, (c.2, c.3));
            let a = Self::pick(sizes, self.rows[c.0]);
            let b = Self::pick(sizes, self.cols[c.1]);
            let r12 = if a > 0.0 { 1.0 - x / a } else { 0.0 };
            let r21 = if b > 0.0 { 1.0 - x / b } else { 0.0 };
            let n = Self::pick(freq, (c.2, c.3));
            e12 += n * r12;
            e21 += n * r21;
            emin += n * r12.min(r21);
        }
        (
            (e12.min(e21) / total).clamp(0.0, 1.0),
            (emin / total).clamp(0.0, 1.0),
        )
    }
}
