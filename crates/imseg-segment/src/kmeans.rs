//! Lloyd's k-means from mutually furthest-apart seeds, deterministic on any thread count.
//!
//! References: S. Lloyd, "Least squares quantization in PCM", IEEE Trans. Inf. Theory 1982
//! (the iteration); the seed paper, Sec. 4.1 ("we use the mutually furthest apart points as
//! initial seeds"); T. Gonzalez, "Clustering to minimize the maximum intercluster distance",
//! TCS 1985 (the furthest-first traversal used for those seeds).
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
}

impl Default for KMeansConfig {
    fn default() -> Self {
        Self { max_iter: 300 }
    }
}

/// The result of k-means.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Clustering {
    /// Cluster of each point, `n` entries in `0..k`.
    pub labels: Vec<u32>,
    /// Cluster centres, row-major `k × d`: the (weighted) mean of the points of each cluster.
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
}

/// k-means of `n` points in `d` dimensions with unit weights; see [`kmeans_weighted`].
///
/// `points` is row-major `n × d` (point `i` is `points[i*d..(i+1)*d]`).
///
/// # Errors
/// As [`kmeans_weighted`].
pub fn kmeans(
    points: &[f64],
    d: usize,
    k: usize,
    config: &KMeansConfig,
) -> Result<Clustering, SegmentError> {
    run(points, d, k, None, config)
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
/// Cost: O(n·k·d) per pass, parallel over fixed chunks (see the module docs).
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
    run(points, d, k, Some(weights), config)
}

fn run(
    points: &[f64],
    d: usize,
    k: usize,
    weights: Option<&[f64]>,
    config: &KMeansConfig,
) -> Result<Clustering, SegmentError> {
    let n = validate(points, d, k, weights)?;
    let mut centroids = furthest_point_seeds(points, d, k, weights)?;
    let mut labels: Vec<u32> = Vec::new();
    let mut iterations = 0;
    let mut converged = false;
    let mut reseeded = 0;

    while iterations < config.max_iter {
        iterations += 1;
        let pass = assign(points, d, k, &centroids, weights, &labels);
        let first = labels.is_empty();
        labels = pass.labels;
        if !first && pass.changed == 0 {
            converged = true;
            break;
        }
        reseeded += update_centroids(
            points,
            d,
            k,
            &labels,
            &pass.dist,
            &pass.sums,
            &pass.mass,
            &mut centroids,
        );
    }
    if labels.is_empty() {
        // max_iter == 0: report the seeds and the assignment to them.
        labels = assign(points, d, k, &centroids, weights, &labels).labels;
    }
    debug_assert_eq!(labels.len(), n);
    let inertia = inertia(points, d, &centroids, &labels, weights);
    Ok(Clustering {
        labels,
        centroids,
        iterations,
        converged,
        inertia,
        reseeded,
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

struct Pass {
    labels: Vec<u32>,
    /// Squared distance of each point to its assigned centroid.
    dist: Vec<f64>,
    /// Per-cluster weighted coordinate sums, `k × d`.
    sums: Vec<f64>,
    /// Per-cluster total weight.
    mass: Vec<f64>,
    changed: usize,
}

/// One assignment pass with per-chunk accumulators merged in chunk order.
fn assign(
    points: &[f64],
    d: usize,
    k: usize,
    centroids: &[f64],
    weights: Option<&[f64]>,
    previous: &[u32],
) -> Pass {
    let n = points.len() / d;
    let mut labels = vec![0u32; n];
    let mut dist = vec![0.0; n];
    let partials: Vec<(Vec<f64>, Vec<f64>, usize)> = points
        .par_chunks(CHUNK_POINTS * d)
        .zip(labels.par_chunks_mut(CHUNK_POINTS))
        .zip(dist.par_chunks_mut(CHUNK_POINTS))
        .enumerate()
        .map(|(c, ((chunk, lab), dst))| {
            let mut sums = vec![0.0; k * d];
            let mut mass = vec![0.0; k];
            let mut changed = 0;
            for (j, p) in chunk.chunks_exact(d).enumerate() {
                let i = c * CHUNK_POINTS + j;
                let mut best = 0usize;
                let mut best_d = f64::INFINITY;
                for (cl, cen) in centroids.chunks_exact(d).enumerate() {
                    let dd = dist2(p, cen);
                    if dd < best_d {
                        best_d = dd;
                        best = cl;
                    }
                }
                lab[j] = best as u32;
                dst[j] = best_d;
                if previous.get(i).is_some_and(|&l| l != best as u32) {
                    changed += 1;
                }
                let w = weights.map_or(1.0, |w| w[i]);
                mass[best] += w;
                for (s, x) in sums[best * d..(best + 1) * d].iter_mut().zip(p) {
                    *s += w * x;
                }
            }
            (sums, mass, changed)
        })
        .collect();
    let mut sums = vec![0.0; k * d];
    let mut mass = vec![0.0; k];
    let mut changed = 0;
    for (s, m, c) in partials {
        for (a, b) in sums.iter_mut().zip(&s) {
            *a += b;
        }
        for (a, b) in mass.iter_mut().zip(&m) {
            *a += b;
        }
        changed += c;
    }
    Pass {
        labels,
        dist,
        sums,
        mass,
        changed,
    }
}

/// Moves centroids to their cluster means; re-seeds empty clusters. Returns the re-seed count.
fn update_centroids(
    points: &[f64],
    d: usize,
    k: usize,
    labels: &[u32],
    dist: &[f64],
    sums: &[f64],
    mass: &[f64],
    centroids: &mut [f64],
) -> usize {
    let mut reseeded = 0;
    let mut used = vec![false; labels.len()];
    for c in 0..k {
        let row = &mut centroids[c * d..(c + 1) * d];
        if mass[c] > 0.0 {
            for (x, s) in row.iter_mut().zip(&sums[c * d..(c + 1) * d]) {
                *x = s / mass[c];
            }
        } else if let Some((i, _)) = argmax_lowest(dist, &used) {
            // The point worst served by its centroid becomes the new centre: this splits the
            // loosest cluster and is the usual deterministic repair of an empty cluster.
            used[i] = true;
            row.copy_from_slice(&points[i * d..(i + 1) * d]);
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
    fn seeds_are_furthest_first() {
        // 1-D points 0, 1, 2, 10: mean 3.25, furthest is 10; then 0 (distance 10); then 2
        // (min distance 2 to {10, 0}) before 1 (min distance 1).
        let p = [0.0, 1.0, 2.0, 10.0];
        let s = furthest_point_seeds(&p, 1, 3, None).unwrap();
        assert_eq!(s, vec![10.0, 0.0, 2.0]);
    }
}
