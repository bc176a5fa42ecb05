//! Lloyd's k-means from mutually furthest-apart seeds, deterministic on any thread count.
//!
//! References: S. Lloyd, "Least squares quantization in PCM", IEEE Trans. Inf. Theory 1982
//! (the iteration); the seed paper, Sec. 4.1 ("we use the mutually furthest apart points as
//! initial seeds"); T. Gonzalez, "Clustering to minimize the maximum intercluster distance",
//! TCS 1985 (the furthest-first traversal used for those seeds); G. Hamerly, "Making k-means
//! even faster", SDM 2010 (the bounds that skip distance computations without changing the
//! result).
//!
//! # Determinism
//!
//! The points are cut into chunks of a fixed size ([`CHUNK_POINTS`]) that does not depend on the
//! number of threads. Each chunk is assigned in parallel and accumulates its own per-cluster
//! sums in sequential order; the chunk accumulators are then merged in chunk order on one
//! thread. Floating-point sums are therefore formed in the same order on 1 or 64 threads and
//! the result is bit-identical. Arg-min/arg-max ties always go to the lowest index.

use rayon::prelude::*;

use crate::SegmentError;

/// Number of points per parallel work unit. Fixed (never derived from the thread count) so
/// that the order of floating-point reductions, and hence the result, is the same everywhere.
pub const CHUNK_POINTS: usize = 2048;

/// Options for [`kmeans`] and [`kmeans_weighted`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct KMeansConfig {
    /// Maximum number of assignment passes. Default 300. If the assignment still changes after
    /// this many passes, the result has `converged == false`.
    pub max_iter: usize,
    /// Skip distance computations that Hamerly's bounds prove unnecessary (default true). The
    /// bounds are tested with a safety margin far above floating-point rounding, so the result
    /// is bit-identical with and without pruning; only the time differs (late passes, where few
    /// points are near a boundary, read one number per settled point instead of computing k
    /// distances; [`Clustering::distance_evaluations`] counts the rest).
    pub prune: bool,
}

impl Default for KMeansConfig {
    fn default() -> Self {
        Self {
            max_iter: 300,
            prune: true,
        }
    }
}

/// The result of k-means.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Clustering {
    /// Cluster of each point, `n` entries in `0..k`.
    pub labels: Vec<u32>,
    /// Cluster centres, row-major `k × d`: the (weighted) mean of the points of each cluster
    /// (kept by incremental sums, so equal to a recomputed mean up to rounding, ~1e-15
    /// relative; a cluster re-seeded in the last update sits at its seed point instead).
    pub centroids: Vec<f64>,
    /// Number of assignment passes performed (the last one found no change when converged).
    pub iterations: usize,
    /// Whether the assignment stopped changing within `max_iter` passes.
    pub converged: bool,
    /// Weighted sum of squared Euclidean distances from each point to its centroid,
    /// `Σ_i w_i ‖x_i − c_{label(i)}‖²` (unit weights for [`kmeans`]), in squared input units.
    pub inertia: f64,
    /// How many times an empty cluster was re-seeded (see [`kmeans_weighted`]).
    pub reseeded: usize,
    /// Point-to-centroid distances computed by the assignment passes: `n·k` per pass without
    /// pruning; with it, the work the bounds did not save.
    pub distance_evaluations: usize,
    /// The same count pass by pass, summing to `distance_evaluations`: one entry per
    /// assignment pass (`iterations` of them; with `max_iter = 0` the one assignment to the
    /// seeds), showing where pruning saves and how long the tail of passes that move few points is.
    pub pass_evaluations: Vec<usize>,
}

/// k-means of `n` points in `d` dimensions with unit weights; see [`kmeans_weighted`].
///
/// `points` is row-major `n × d` (point `i` is `points[i*d..(i+1)*d]`).
///
/// # Example
/// ```
/// use imseg_segment::kmeans::{KMeansConfig, kmeans};
/// // Two groups on a line (d = 1): {0, 1} and {10, 12}. The first seed is the point furthest
/// // from the mean 5.75, i.e. 12, so that group becomes cluster 0.
/// let c = kmeans(&[0.0, 1.0, 10.0, 12.0], 1, 2, &KMeansConfig::default()).unwrap();
/// assert!(c.converged);
/// assert_eq!(c.labels, vec![1, 1, 0, 0]);
/// assert_eq!(c.centroids, vec![11.0, 0.5]);
/// ```
///
/// # Errors
/// As [`kmeans_weighted`].
pub fn kmeans(
    points: &[f64],
    d: usize,
    k: usize,
    config: &KMeansConfig,
) -> Result<Clustering, SegmentError> {
    run(points, d, k, None, None, config)
}

/// Weighted k-means: point `i` counts with weight `weights[i]` (e.g. its lumped vertex mass, so
/// that a densely sampled region does not pull the centroids) in the centroid means and in the
/// inertia. The assignment of a point (nearest centroid) does not depend on weights.
///
/// Algorithm:
/// 1. Seeds, mutually furthest apart: the first seed is the point furthest from the weighted
///    mean of all points; each further seed is the point whose minimum distance to the seeds
///    chosen so far is largest. Ties go to the lowest point index.
/// 2. Lloyd iterations: assign every point to its nearest centroid (ties to the lowest cluster
///    index), then move every centroid to the weighted mean of its points; stop as soon as an
///    assignment pass changes no label, or after `config.max_iter` passes.
/// 3. Empty clusters: a cluster left with no point is re-seeded at the point that is furthest
///    from its current centroid (ties to the lowest index; a point is used for at most one
///    re-seed per pass), so k clusters are always returned.
///
/// Cost: O(n·k·d) per pass at worst, parallel over fixed chunks (see the module docs); with
/// [`KMeansConfig::prune`] most points of the later passes cost one comparison (Igea's 134k
/// vertices at k = 10: 3.6 % of plain Lloyd's distances over 114 passes, 5.6M of 153M).
///
/// # Errors
/// [`SegmentError::ZeroDimension`], [`SegmentError::RaggedPoints`], [`SegmentError::Empty`],
/// [`SegmentError::InvalidK`] (k = 0 or k > n), [`SegmentError::NonFinite`] for NaN/∞
/// coordinates, [`SegmentError::LengthMismatch`] / [`SegmentError::InvalidWeight`] for bad
/// weights (they must be positive and finite), [`SegmentError::TooFewDistinctPoints`] when
/// fewer than k points are distinct.
pub fn kmeans_weighted(
    points: &[f64],
    d: usize,
    k: usize,
    weights: &[f64],
    config: &KMeansConfig,
) -> Result<Clustering, SegmentError> {
    run(points, d, k, Some(weights), None, config)
}

/// [`kmeans`] from given starting centres (`seeds`, row-major `k × d`) instead of the
/// furthest-point seeds: Lloyd iterations as in [`kmeans_weighted`] step 2 and 3. For
/// centres found on a coarser sampling of the same points, which a few passes refine.
///
/// # Errors
/// As [`kmeans`], plus [`SegmentError::RaggedPoints`] when `seeds` is not a multiple of d and
/// [`SegmentError::NonFinite`] for a NaN/∞ seed.
pub fn kmeans_from(
    points: &[f64],
    d: usize,
    seeds: &[f64],
    config: &KMeansConfig,
) -> Result<Clustering, SegmentError> {
    if d == 0 {
        return Err(SegmentError::ZeroDimension);
    }
    if seeds.len() % d != 0 {
        return Err(SegmentError::RaggedPoints {
            len: seeds.len(),
            d,
        });
    }
    if let Some(i) = seeds.iter().position(|x| !x.is_finite()) {
        return Err(SegmentError::NonFinite {
            what: "k-means seeds",
            index: i / d,
        });
    }
    run(points, d, seeds.len() / d, None, Some(seeds), config)
}

fn run(
    points: &[f64],
    d: usize,
    k: usize,
    weights: Option<&[f64]>,
    seeds: Option<&[f64]>,
    config: &KMeansConfig,
) -> Result<Clustering, SegmentError> {
    let n = validate(points, d, k, weights)?;
    let mut centroids = match seeds {
        Some(s) => s.to_vec(),
        None => furthest_point_seeds(points, d, k, weights)?,
    };
    let scale = points.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut state = State::new(n, d, k, scale);
    let mut iterations = 0;
    let mut converged = false;
    let mut reseeded = 0;
    let mut pass_evaluations = Vec::new();

    while iterations < config.max_iter {
        let first = iterations == 0;
        iterations += 1;
        let (changed, evals) = assign(
            points,
            d,
            k,
            &centroids,
            weights,
            &mut state,
            first,
            config.prune,
        );
        pass_evaluations.push(evals);
        if !first && changed == 0 {
            converged = true;
            break;
        }
        let old = centroids.clone();
        reseeded += update_centroids(points, d, k, &state, &mut centroids);
        state.schedule_loosening(&old, &centroids, d, k);
    }
    if iterations == 0 {
        // max_iter == 0: report the seeds and the assignment to them.
        pass_evaluations.push(assign(points, d, k, &centroids, weights, &mut state, true, false).1);
    }
    let labels = state.labels;
    debug_assert_eq!(labels.len(), n);
    let inertia = inertia(points, d, &centroids, &labels, weights);
    Ok(Clustering {
        labels,
        centroids,
        iterations,
        converged,
        inertia,
        reseeded,
        distance_evaluations: pass_evaluations.iter().sum(),
        pass_evaluations,
    })
}

fn validate(
    points: &[f64],
    d: usize,
    k: usize,
    weights: Option<&[f64]>,
) -> Result<usize, SegmentError> {
    if d == 0 {
        return Err(SegmentError::ZeroDimension);
    }
    if points.len() % d != 0 {
        return Err(SegmentError::RaggedPoints {
            len: points.len(),
            d,
        });
    }
    let n = points.len() / d;
    if n == 0 {
        return Err(SegmentError::Empty { what: "points" });
    }
    if k == 0 || k > n {
        return Err(SegmentError::InvalidK { k, n_points: n });
    }
    if let Some(i) = points.iter().position(|x| !x.is_finite()) {
        return Err(SegmentError::NonFinite {
            what: "points",
            index: i / d,
        });
    }
    if let Some(w) = weights {
        if w.len() != n {
            return Err(SegmentError::LengthMismatch {
                what: "k-means weights",
                expected: n,
                actual: w.len(),
            });
        }
        if let Some(i) = w.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
            return Err(SegmentError::InvalidWeight {
                index: i,
                value: w[i],
            });
        }
    }
    Ok(n)
}

#[inline]
fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// The (largest value, lowest index) of `values`, computed over fixed chunks. Max with
/// lowest-index ties is associative and exact, so the chunked reduction is deterministic.
fn argmax_lowest(values: &[f64], exclude: &[bool]) -> Option<(usize, f64)> {
    let best = |a: Option<(usize, f64)>, b: Option<(usize, f64)>| match (a, b) {
        (Some(x), Some(y)) => {
            if y.1 > x.1 || (y.1 == x.1 && y.0 < x.0) {
                Some(y)
            } else {
                Some(x)
            }
        }
        (x, None) => x,
        (None, y) => y,
    };
    values
        .par_chunks(CHUNK_POINTS)
        .enumerate()
        .map(|(c, chunk)| {
            let mut local: Option<(usize, f64)> = None;
            for (j, &v) in chunk.iter().enumerate() {
                let i = c * CHUNK_POINTS + j;
                if exclude[i] {
                    continue;
                }
                if local.is_none_or(|(_, lv)| v > lv) {
                    local = Some((i, v));
                }
            }
            local
        })
        .collect::<Vec<_>>()
        .into_iter()
        .fold(None, best)
}

/// Mutually furthest-apart seeds (furthest-first traversal), row-major `k × d`.
fn furthest_point_seeds(
    points: &[f64],
    d: usize,
    k: usize,
    weights: Option<&[f64]>,
) -> Result<Vec<f64>, SegmentError> {
    let n = points.len() / d;
    // Weighted mean, summed sequentially over fixed chunks in chunk order.
    let mut mean = vec![0.0; d];
    let mut total = 0.0;
    for i in 0..n {
        let w = weights.map_or(1.0, |w| w[i]);
        total += w;
        for (m, x) in mean.iter_mut().zip(&points[i * d..(i + 1) * d]) {
            *m += w * x;
        }
    }
    for m in &mut mean {
        *m /= total;
    }

    let mut chosen = vec![false; n];
    let mut min_d2: Vec<f64> = points.par_chunks(d).map(|p| dist2(p, &mean)).collect();
    let mut seeds = Vec::with_capacity(k * d);
    for s in 0..k {
        let (i, far) = argmax_lowest(&min_d2, &chosen).expect("k <= n leaves a candidate");
        if s > 0 && far == 0.0 {
            // Every remaining point coincides with a seed.
            return Err(SegmentError::TooFewDistinctPoints { k, distinct: s });
        }
        chosen[i] = true;
        let seed = &points[i * d..(i + 1) * d];
        seeds.extend_from_slice(seed);
        if s == 0 {
            min_d2 = points.par_chunks(d).map(|p| dist2(p, seed)).collect();
        } else {
            min_d2
                .par_iter_mut()
                .zip(points.par_chunks(d))
                .for_each(|(m, p)| *m = m.min(dist2(p, seed)));
        }
    }
    Ok(seeds)
}

/// Safety margin of the pruning tests: a distance computation is skipped only if the bound
/// decides the nearest centroid with room to spare for floating-point rounding in the bounds
/// and in the distances themselves, so pruning never changes a label (see
/// [`KMeansConfig::prune`]).
#[derive(Clone, Copy)]
struct Margin {
    /// Absolute slack: rounding of `x − c` is relative to the coordinates, not the distance.
    eta: f64,
}

impl Margin {
    fn new(scale: f64) -> Self {
        Self { eta: 1e-10 * scale }
    }
    /// Whether `u` (an upper bound on the distance to the assigned centroid) is certainly below
    /// `m` (a lower bound on the distance to every other centroid).
    #[inline]
    fn certainly_below(self, u: f64, m: f64) -> bool {
        u * (1.0 + 1e-9) + self.eta < m * (1.0 - 1e-9)
    }
    /// `(key, lo_shift)` of a point whose own distance is `u` and whose other distances are at
    /// least `m`, when its cluster's clock (see [`State`]) reads `clock` and the drift is
    /// `drift`: the key is the clock reading at which `certainly_below` would stop holding for
    /// the loosened bounds, less `eta` for the rounding of these sums.
    #[inline]
    fn schedule(self, clock: f64, drift: f64, u: f64, m: f64) -> (f64, f64) {
        let slack = m * (1.0 - 1e-9) - (u * (1.0 + 1e-9) + self.eta);
        (clock + slack - self.eta, m + drift)
    }
}

/// Per-point assignment state: Hamerly's bounds (G. Hamerly, "Making k-means even faster",
/// SDM 2010) in a lazy form. After a point's distances are looked at, `u` (its distance to its
/// own centroid) and `l` (a lower bound on its distance to every other centroid) are known.
/// Later, when the point's own centroid has moved by `D_c` in all and every centroid by at most
/// `D` (the sum of each update's largest move), its own distance is at most `u + D_c` and the
/// others' at least `l − D`, so its label cannot change while `D_c + D < l − u`. Each cluster
/// therefore keeps a clock, its own summed moves plus the `drift` (the summed largest moves),
/// and a point needs no look until its cluster's clock passes its `key = clock_then + l − u`:
/// a pass reads one number per settled point and one clock per cluster, and late passes, where
/// few points are near a boundary and most centroids barely move, touch only those few
/// (Hamerly's form updates two bounds per point and pass).
/// The per-cluster sums are kept up to date incrementally: only points that change cluster
/// touch them, so a pass in which few points move does not stream the whole point array.
struct State {
    labels: Vec<u32>,
    /// The reading of its cluster's clock at which the point must be looked at again (−∞: at
    /// the next pass).
    key: Vec<f64>,
    /// The point's lower bound on the distances to the other centroids plus the `drift` when
    /// it was set: the bound now is `lo_shift − drift`.
    lo_shift: Vec<f64>,
    /// The runner-up centroid of the point's last full search.
    runner_up: Vec<u32>,
    /// Like `lo_shift`, for the centroids other than the point's own and its runner-up: with
    /// it a point between two clusters is decided by two distances instead of k.
    lo3_shift: Vec<f64>,
    /// Sum over the centroid updates so far of the largest centroid move.
    drift: f64,
    /// Per cluster, the sum of its centroid's moves so far.
    own_drift: Vec<f64>,
    margin: Margin,
    /// Per-cluster weighted coordinate sums, `k × d`.
    sums: Vec<f64>,
    /// Per-cluster total weight.
    mass: Vec<f64>,
    /// Per-cluster point count (emptiness is decided on counts, never on rounded masses).
    count: Vec<usize>,
}

impl State {
    fn new(n: usize, d: usize, k: usize, scale: f64) -> Self {
        Self {
            labels: vec![0; n],
            key: vec![f64::NEG_INFINITY; n],
            lo_shift: vec![0.0; n],
            runner_up: vec![0; n],
            lo3_shift: vec![0.0; n],
            drift: 0.0,
            own_drift: vec![0.0; k],
            margin: Margin::new(scale),
            sums: vec![0.0; k * d],
            mass: vec![0.0; k],
            count: vec![0; k],
        }
    }

    /// After centroids moved from `old` to `new`: adds each move to its cluster's drift and the
    /// largest to the drift (see the type's docs), each with the margin's slack for the
    /// rounding of the moves and of the sums.
    fn schedule_loosening(&mut self, old: &[f64], new: &[f64], d: usize, k: usize) {
        let mut largest = 0.0f64;
        for c in 0..k {
            let moved = dist2(&old[c * d..(c + 1) * d], &new[c * d..(c + 1) * d]).sqrt();
            self.own_drift[c] += moved * (1.0 + 1e-9) + self.margin.eta;
            largest = largest.max(moved);
        }
        self.drift += largest * (1.0 + 1e-9) + self.margin.eta;
    }

    /// Each cluster's clock: its own summed moves plus the drift.
    fn clocks(&self) -> Vec<f64> {
        self.own_drift.iter().map(|&o| o + self.drift).collect()
    }
}

/// Per-chunk changes to the cluster accumulators (allocated only if a point of the chunk moved).
struct Delta {
    sums: Vec<f64>,
    mass: Vec<f64>,
    count: Vec<i64>,
}

impl Delta {
    fn new(k: usize, d: usize) -> Self {
        Self {
            sums: vec![0.0; k * d],
            mass: vec![0.0; k],
            count: vec![0; k],
        }
    }
    fn add(&mut self, c: usize, p: &[f64], w: f64, sign: f64) {
        let d = p.len();
        self.mass[c] += sign * w;
        self.count[c] += sign as i64;
        for (s, x) in self.sums[c * d..(c + 1) * d].iter_mut().zip(p) {
            *s += sign * w * x;
        }
    }
}

/// Centroids transposed for [`nearest_three`]: coordinate-major, `d` rows of `k` rounded up to
/// a multiple of [`LANES`] entries, the padding at +∞ (never nearer than a real centroid).
struct Transposed {
    values: Vec<f64>,
    width: usize,
    k: usize,
}

/// Centroids per group in [`nearest_three`]: eight, two vector registers of running sums, so
/// two chains of additions overlap (faster than four on the over-segmentation, no slower at
/// k = 10; sixteen gained nothing more: BENCHMARKS.md §9).
const LANES: usize = 8;

impl Transposed {
    fn new(centroids: &[f64], d: usize, k: usize) -> Self {
        let width = k.div_ceil(LANES) * LANES;
        let mut values = vec![f64::INFINITY; d * width];
        for (c, cen) in centroids.chunks_exact(d).enumerate() {
            for (j, &x) in cen.iter().enumerate() {
                values[j * width + c] = x;
            }
        }
        Self { values, width, k }
    }
}

/// Nearest centroid of `p` by squared distance (ties to the lowest index), its distance, the
/// runner-up and its distance, and the third-smallest distance. [`LANES`] centroids at a time
/// from the transposed table, so the sums of a group are independent (they vectorize and hide
/// the additions' latency); each distance is still summed over the coordinates in order, so the
/// values are those of [`dist2`].
///
/// Called through [`pulp::Arch::dispatch`], which compiles it (inlined) for the widest vector
/// instructions the machine has instead of the baseline x86-64 build's two-lane SSE2: the same
/// additions and multiplications in wider registers, so the same values (Rust never fuses them
/// into FMAs).
#[inline(always)]
fn nearest_three(p: &[f64], t: &Transposed) -> Nearest {
    let (mut best, mut best_d, mut second, mut second_d, mut third_d) =
        (0usize, f64::INFINITY, 0usize, f64::INFINITY, f64::INFINITY);
    for g in (0..t.width).step_by(LANES) {
        let mut s = [0.0f64; LANES];
        for (j, &x) in p.iter().enumerate() {
            let c: &[f64; LANES] = t.values[j * t.width + g..][..LANES]
                .try_into()
                .expect("LANES entries");
            for (a, &y) in s.iter_mut().zip(c) {
                *a += (x - y) * (x - y);
            }
        }
        for (i, dd) in s.into_iter().enumerate().take(t.k.saturating_sub(g)) {
            if dd < best_d {
                (third_d, second_d, second) = (second_d, best_d, best);
                best_d = dd;
                best = g + i;
            } else if dd < second_d {
                (third_d, second_d, second) = (second_d, dd, g + i);
            } else if dd < third_d {
                third_d = dd;
            }
        }
    }
    Nearest {
        best,
        best_d,
        second,
        second_d,
        third_d,
    }
}

/// [`nearest_three`] as a [`pulp::WithSimd`] operation: a struct rather than a closure, so that
/// it is inlined into the dispatcher's function compiled for the instruction set (a closure
/// stayed a separate baseline function).
struct NearestThree<'a> {
    p: &'a [f64],
    table: &'a Transposed,
}

impl pulp::WithSimd for NearestThree<'_> {
    type Output = Nearest;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Nearest {
        nearest_three(self.p, self.table)
    }
}

/// What [`nearest_three`] finds (squared distances).
struct Nearest {
    best: usize,
    best_d: f64,
    second: usize,
    second_d: f64,
    third_d: f64,
}

/// One assignment pass; returns the number of points that changed cluster and the number of
/// point-to-centroid distances computed. With `prune`, a point is looked at only when its key
/// (see [`State`]) no longer certifies its centroid; then its exact distance to its own
/// centroid, then to its runner-up, and its distances to all centroids only when neither
/// decides. Accumulator changes are collected per fixed chunk and merged in chunk order.
#[allow(clippy::too_many_arguments)]
fn assign(
    points: &[f64],
    d: usize,
    k: usize,
    centroids: &[f64],
    weights: Option<&[f64]>,
    state: &mut State,
    first: bool,
    prune: bool,
) -> (usize, usize) {
    // Half the distance from each centroid to its nearest other centroid: for a point at
    // distance u from its centroid, every other centroid is at least 2·half_sep − u away
    // (triangle inequality).
    let half_sep: Vec<f64> = (0..k)
        .map(|a| {
            let ca = &centroids[a * d..(a + 1) * d];
            (0..k)
                .filter(|&b| b != a)
                .map(|b| dist2(ca, &centroids[b * d..(b + 1) * d]))
                .fold(f64::INFINITY, f64::min)
                .sqrt()
                * 0.5
        })
        .collect();
    let table = Transposed::new(centroids, d, k);
    let arch = pulp::Arch::new();
    let margin = state.margin;
    let drift = state.drift;
    let clock = state.clocks();
    let check = prune && !first;
    let deltas: Vec<(Option<Delta>, usize, usize)> = points
        .par_chunks(CHUNK_POINTS * d)
        .zip(state.labels.par_chunks_mut(CHUNK_POINTS))
        .zip(state.key.par_chunks_mut(CHUNK_POINTS))
        .zip(state.lo_shift.par_chunks_mut(CHUNK_POINTS))
        .zip(state.runner_up.par_chunks_mut(CHUNK_POINTS))
        .zip(state.lo3_shift.par_chunks_mut(CHUNK_POINTS))
        .enumerate()
        .map(
            |(c, (((((chunk, lab), key), lo_shift), runner_up), lo3_shift))| {
                let mut delta: Option<Delta> = None;
                let mut changed = 0;
                let mut evals = 0;
                // The points to look at, gathered without branches: which points a pass
                // skips is data-dependent, so a skip test per point mispredicts often (it was
                // the hottest line of the stage on Igea).
                let mut look = [0u16; CHUNK_POINTS];
                let mut n_look = 0;
                for j in 0..lab.len() {
                    look[n_look] = j as u16;
                    n_look += usize::from(!(check && key[j] > clock[lab[j] as usize]));
                }
                for &j in &look[..n_look] {
                    let j = usize::from(j);
                    let p = &chunk[j * d..(j + 1) * d];
                    let old = lab[j] as usize;
                    let mut decided = None;
                    if check {
                        evals += 1;
                        let own = &centroids[old * d..(old + 1) * d];
                        let up2 = dist2(p, own);
                        let up = up2.sqrt();
                        let lo = (lo_shift[j] - drift).max(2.0 * half_sep[old] - up);
                        if margin.certainly_below(up, lo) {
                            (key[j], lo_shift[j]) = margin.schedule(clock[old], drift, up, lo);
                            continue;
                        }
                        // The runner-up of the last search and a bound on the rest: if the nearer
                        // of the two is certainly nearer than every other centroid, it is the label
                        // plain Lloyd would give (ties between the two to the lower index).
                        evals += 1;
                        let b = runner_up[j] as usize;
                        let ub2 = dist2(p, &centroids[b * d..(b + 1) * d]);
                        let lo3 = lo3_shift[j] - drift;
                        let ((w, w2), (o, o2)) = if ub2 < up2 || (ub2 == up2 && b < old) {
                            ((b, ub2), (old, up2))
                        } else {
                            ((old, up2), (b, ub2))
                        };
                        if margin.certainly_below(w2.sqrt(), lo3) {
                            let lo_w = o2.sqrt().min(lo3);
                            (key[j], lo_shift[j]) =
                                margin.schedule(clock[w], drift, w2.sqrt(), lo_w);
                            runner_up[j] = o as u32;
                            decided = Some(w);
                        }
                    }
                    let best = match decided {
                        Some(w) => w,
                        None => {
                            evals += k;
                            let f = arch.dispatch(NearestThree { p, table: &table });
                            (key[j], lo_shift[j]) = margin.schedule(
                                clock[f.best],
                                drift,
                                f.best_d.sqrt(),
                                f.second_d.sqrt(),
                            );
                            runner_up[j] = f.second as u32;
                            lo3_shift[j] = f.third_d.sqrt() + drift;
                            f.best
                        }
                    };
                    if first || best != old {
                        let i = c * CHUNK_POINTS + j;
                        let w = weights.map_or(1.0, |w| w[i]);
                        let dl = delta.get_or_insert_with(|| Delta::new(k, d));
                        if !first {
                            dl.add(old, p, w, -1.0);
                            changed += 1;
                        }
                        dl.add(best, p, w, 1.0);
                        lab[j] = best as u32;
                    }
                }
                (delta, changed, evals)
            },
        )
        .collect();
    let (mut changed, mut evaluations) = (0, 0);
    for (delta, c, e) in deltas {
        changed += c;
        evaluations += e;
        if let Some(dl) = delta {
            for (a, b) in state.sums.iter_mut().zip(&dl.sums) {
                *a += b;
            }
            for (a, b) in state.mass.iter_mut().zip(&dl.mass) {
                *a += b;
            }
            for (a, b) in state.count.iter_mut().zip(&dl.count) {
                *a = (*a as i64 + b) as usize;
            }
        }
    }
    (changed, evaluations)
}

/// Moves centroids to their cluster means; re-seeds empty clusters. Returns the re-seed count.
fn update_centroids(
    points: &[f64],
    d: usize,
    k: usize,
    state: &State,
    centroids: &mut [f64],
) -> usize {
    let mean = |c: usize, centroids: &mut [f64]| {
        for (x, s) in centroids[c * d..(c + 1) * d]
            .iter_mut()
            .zip(&state.sums[c * d..(c + 1) * d])
        {
            *x = s / state.mass[c];
        }
    };
    if state.count.iter().all(|&n| n > 0) {
        for c in 0..k {
            mean(c, centroids);
        }
        return 0;
    }
    // Rare: exact distances of every point to its (old) centroid, for the re-seed choice.
    let dist: Vec<f64> = points
        .par_chunks(d)
        .zip(state.labels.par_iter())
        .map(|(p, &l)| dist2(p, &centroids[l as usize * d..(l as usize + 1) * d]))
        .collect();
    let mut reseeded = 0;
    let mut used = vec![false; state.labels.len()];
    for c in 0..k {
        if state.count[c] > 0 {
            mean(c, centroids);
        } else if let Some((i, _)) = argmax_lowest(&dist, &used) {
            // The point worst served by its centroid becomes the new centre: this splits the
            // loosest cluster and is the usual deterministic repair of an empty cluster.
            used[i] = true;
            centroids[c * d..(c + 1) * d].copy_from_slice(&points[i * d..(i + 1) * d]);
            reseeded += 1;
        }
    }
    reseeded
}

fn inertia(
    points: &[f64],
    d: usize,
    centroids: &[f64],
    labels: &[u32],
    weights: Option<&[f64]>,
) -> f64 {
    let partial: Vec<f64> = points
        .par_chunks(CHUNK_POINTS * d)
        .enumerate()
        .map(|(c, chunk)| {
            let mut acc = 0.0;
            for (j, p) in chunk.chunks_exact(d).enumerate() {
                let i = c * CHUNK_POINTS + j;
                let l = labels[i] as usize;
                let w = weights.map_or(1.0, |w| w[i]);
                acc += w * dist2(p, &centroids[l * d..(l + 1) * d]);
            }
            acc
        })
        .collect();
    partial.into_iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn argmax_ties_go_to_lowest_index() {
        let v = vec![1.0, 3.0, 2.0, 3.0];
        assert_eq!(argmax_lowest(&v, &[false; 4]), Some((1, 3.0)));
        assert_eq!(
            argmax_lowest(&v, &[false, true, false, false]),
            Some((3, 3.0))
        );
        assert_eq!(argmax_lowest(&v, &[true; 4]), None);
    }

    #[test]
    fn empty_cluster_is_reseeded_at_the_worst_served_point() {
        // 1-D points 0, 1, 10 all in cluster 0 (centre 0); cluster 1 is empty. Cluster 0 moves
        // to its mean 11/3; cluster 1 restarts at 10, the point furthest from its old centre.
        let pts = [0.0, 1.0, 10.0];
        let mut state = State::new(3, 1, 2, 10.0);
        state.sums = vec![11.0, 0.0];
        state.mass = vec![3.0, 0.0];
        state.count = vec![3, 0];
        let mut centroids = vec![0.0, 99.0];
        assert_eq!(update_centroids(&pts, 1, 2, &state, &mut centroids), 1);
        assert_eq!(centroids, vec![11.0 / 3.0, 10.0]);
    }

    #[test]
    fn nearest_three_matches_a_sort_of_dist2_for_every_k() {
        // k = 1..=9 covers full groups, partial groups and the +∞ padding; the points include
        // exact ties (a point halfway between two centroids, and duplicated centroids).
        let d = 3;
        let all: Vec<f64> = (0..9 * d)
            .map(|i| ((i * 37) % 11) as f64 * 0.5 - 2.0)
            .collect();
        for k in 1..=9 {
            let mut centroids = all[..k * d].to_vec();
            if k >= 3 {
                let first: Vec<f64> = centroids[..d].to_vec();
                centroids[2 * d..3 * d].copy_from_slice(&first);
            }
            let table = Transposed::new(&centroids, d, k);
            let mut pts: Vec<f64> = (0..20 * d)
                .map(|i| ((i * 13) % 17) as f64 * 0.3 - 2.5)
                .collect();
            if k >= 2 {
                let mid: Vec<f64> = (0..d)
                    .map(|j| 0.5 * (centroids[j] + centroids[d + j]))
                    .collect();
                pts.extend_from_slice(&mid);
            }
            for p in pts.chunks_exact(d) {
                // Stable sort by distance: ties keep the lower index first.
                let mut by: Vec<(f64, usize)> = centroids
                    .chunks_exact(d)
                    .enumerate()
                    .map(|(c, cen)| (dist2(p, cen), c))
                    .collect();
                by.sort_by(|a, b| a.0.total_cmp(&b.0));
                let at = |i: usize| by.get(i).map_or(f64::INFINITY, |e| e.0);
                for arch in [pulp::Arch::new(), pulp::Arch::Scalar] {
                    let got = arch.dispatch(NearestThree { p, table: &table });
                    assert_eq!(got.best, by[0].1, "k = {k}");
                    assert_eq!(got.best_d.to_bits(), at(0).to_bits(), "k = {k}");
                    assert_eq!(got.second_d.to_bits(), at(1).to_bits(), "k = {k}");
                    if k >= 2 {
                        assert_eq!(got.second, by[1].1, "k = {k}");
                    }
                    assert_eq!(got.third_d.to_bits(), at(2).to_bits(), "k = {k}");
                }
            }
        }
    }

    #[test]
    fn dispatched_distances_are_those_of_dist2_bit_for_bit() {
        // Random coordinates in the over-segmentation's shape (39 dimensions, up to 33
        // centres): the distances the vector build of `nearest_three` finds are exactly
        // `dist2`'s, so no fused multiply-add or reordered sum crept in.
        let mut rng = imseg_testkit::Rng(0x9e37_79b9_7f4a_7c15);
        let mut coord = || 2.0 * rng.uniform() - 1.0;
        let d = 39;
        for k in [1, 7, 8, 9, 30, 33] {
            let centroids: Vec<f64> = (0..k * d).map(|_| coord()).collect();
            let table = Transposed::new(&centroids, d, k);
            for _ in 0..50 {
                let p: Vec<f64> = (0..d).map(|_| coord()).collect();
                let mut dists: Vec<f64> = centroids.chunks_exact(d).map(|c| dist2(&p, c)).collect();
                let got = pulp::Arch::new().dispatch(NearestThree {
                    p: &p,
                    table: &table,
                });
                assert_eq!(got.best_d.to_bits(), dists[got.best].to_bits(), "k = {k}");
                dists.sort_by(f64::total_cmp);
                assert_eq!(got.best_d.to_bits(), dists[0].to_bits(), "k = {k}");
                if k >= 3 {
                    assert_eq!(got.second_d.to_bits(), dists[1].to_bits(), "k = {k}");
                    assert_eq!(got.third_d.to_bits(), dists[2].to_bits(), "k = {k}");
                }
            }
        }
    }

    #[test]
    fn seeds_are_furthest_first() {
        // 1-D points 0, 1, 2, 10: mean 3.25, furthest is 10; then 0 (distance 10); then 2
        // (min distance 2 to {10, 0}) before 1 (min distance 1).
        let p = [0.0, 1.0, 2.0, 10.0];
        let s = furthest_point_seeds(&p, 1, 3, None).unwrap();
        assert_eq!(s, vec![10.0, 0.0, 2.0]);
    }
}
