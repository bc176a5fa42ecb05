//! The whole method (paper Algorithm 1) on the multiresolution design: band on a proxy, gaps,
//! k, full-resolution eigenvectors by prolongation + subspace refinement, embedding, k-means,
//! labels. Each stage is a named function with its diagnostics; [`segment`] runs them in order.

use std::time::Instant;

use imseg_lanczos::{Block, Eigenpairs};
use rayon::prelude::*;
use serde::Serialize;

use crate::band::{Band, BandConfig, Operator, compute_band};
use crate::embedding::{EmbeddingKind, embed};
use crate::gaps::{Candidate, GapRule, count_zero_eigenvalues, rank_gaps};
use crate::kmeans::{KMeansConfig, kmeans};
use crate::labels::{
    FaceTopology, IslandConfig, IslandReport, face_labels, merge_islands_on, relabel_compact,
    split_by_components,
};
use crate::pipeline_error::PipelineError;
use crate::refine::{FineSystem, RefineConfig, RefineReport, prepare_fine, refine};
use crate::reorder::{Reordering, morton_order};
use crate::timing::Timings;

/// How the number of segments is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KChoice {
    /// The best-ranked gap candidate in `k_range`.
    #[default]
    Auto,
    /// A fixed number of segments.
    Fixed(usize),
}

/// Options of [`segment`].
///
/// `Default`: the paper's band settings (40 eigenvalues on a 2000-vertex proxy above 3000
/// vertices), `k` automatic in [2, 20] by the [`GapRule`] default, the paper's embedding,
/// refinement to residual 1e-6, island merging on, vertex reordering on, no hierarchy.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SegmentConfig {
    /// The band (its `operator` is forced to the generalized problem: the embedding needs the
    /// eigenvectors of `L x = λ M x`).
    pub band: BandConfig,
    /// Number of segments.
    pub k: KChoice,
    /// Range of automatic `k` and of hierarchy levels, inclusive.
    pub k_range: (usize, usize),
    /// Gap ranking.
    pub gap_rule: GapRule,
    /// Segment at the best-ranked `hierarchy_levels` candidates instead of one `k`.
    pub hierarchy: bool,
    /// How many candidates make the hierarchy (in increasing k).
    pub hierarchy_levels: usize,
    /// Vertex embedding.
    pub embedding: EmbeddingKind,
    /// Refinement of the full-resolution eigenvectors.
    pub refine: RefineConfig,
    /// k-means options.
    pub kmeans: KMeansConfig,
    /// Merge small disconnected islands of a label into their best neighbour (off in the
    /// paper's exact reproduction).
    pub merge_islands: bool,
    /// Sort vertices along a Morton curve before assembling the operators (results are mapped
    /// back to the input order).
    pub reorder: bool,
}

impl Default for SegmentConfig {
    fn default() -> Self {
        Self {
            band: BandConfig::default(),
            k: KChoice::Auto,
            k_range: (2, 20),
            gap_rule: GapRule::default(),
            hierarchy: false,
            hierarchy_levels: 4,
            embedding: EmbeddingKind::Paper,
            refine: RefineConfig::default(),
            kmeans: KMeansConfig::default(),
            merge_islands: true,
            reorder: true,
        }
    }
}

/// One segmentation at one `k`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Level {
    /// Number of clusters asked of k-means.
    pub k: usize,
    /// Per-vertex labels in the input vertex order (the clean mesh's numbering).
    pub vertex_labels: Vec<u32>,
    /// Per-face labels, compact `0..n_segments` in order of first face.
    pub face_labels: Vec<u32>,
    /// Number of segments after splitting labels per component and merging islands.
    pub n_segments: usize,
    /// Faces per segment.
    pub segment_sizes: Vec<usize>,
    /// Lloyd iterations run.
    pub kmeans_iterations: usize,
    /// Whether the assignments stopped changing.
    pub kmeans_converged: bool,
    /// Faces moved by island merging (0 with merging off).
    pub faces_moved: usize,
    /// Islands merged.
    pub islands_merged: usize,
    /// Labels that spanned two mesh components and were split.
    pub labels_split_by_component: usize,
}

/// Everything [`segment`] found, stage by stage.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Segmentation {
    /// The band and, when used, the proxy with its prolongation.
    pub band: Band,
    /// Number of (near) zero eigenvalues of the band: connected components.
    pub n_zero_eigenvalues: usize,
    /// Every gap candidate in `k_range`, best first.
    pub candidates: Vec<Candidate>,
    /// The `k` of the first (or only) level.
    pub chosen_k: usize,
    /// The refinement report when the band came from a proxy.
    pub refinement: Option<RefineReport>,
    /// Eigenvalues of the full-resolution eigenvectors used for the embedding, ascending.
    pub eigenvalues: Vec<f64>,
    /// Their residuals.
    pub residuals: Vec<f64>,
    /// The full-resolution eigenvectors (#V by the largest k), M-orthonormal, rows in the
    /// input vertex order.
    pub eigenvectors: Block,
    /// One level, or one per hierarchy candidate (increasing k).
    pub levels: Vec<Level>,
    /// Wall time per stage, seconds. With a proxy, `laplacian_full` and `factorize` run on a
    /// second core at the same time as `decimate`, `laplacian` and `band`, and `face_topology`
    /// (the face adjacency and components the labelling needs) on whichever finishes first, so
    /// the stages add up to more than [`Segmentation::wall_seconds`].
    pub timings: Timings,
    /// Wall time of the whole [`segment`] call, seconds.
    pub wall_seconds: f64,
}

/// Segments the clean mesh `triangles` over `positions`.
///
/// # Errors
/// [`PipelineError`] naming the stage that failed; options that cannot hold for this mesh
/// (k larger than the band or the vertex count) are [`PipelineError::InvalidOption`].
pub fn segment(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    config: &SegmentConfig,
) -> Result<Segmentation, PipelineError> {
    // Far from unit size, solve at unit size and scale back (see `scale`).
    let s = crate::scale::solve_scale(positions);
    if s != 1.0 {
        let mut r = segment(&crate::scale::scaled(positions, s), triangles, config)?;
        crate::scale::unscale_segmentation(&mut r, s, config.gap_rule);
        return Ok(r);
    }
    let mut timings = Timings::default();
    let start = Instant::now();
    let t = Instant::now();
    let order = if config.reorder {
        morton_order(positions)
    } else {
        Reordering::identity(positions.len())
    };
    let work_positions = order.apply_positions(positions);
    let work_triangles = order.apply_triangles(triangles);
    timings.push("reorder", t);

    let mut band_config = config.band.clone();
    band_config.operator = Operator::Generalized;
    // With a proxy, the full-resolution pencil (assembly, symbolic analysis, Cholesky) does not
    // depend on the band: it is built on a second core while the first decimates and solves the
    // proxy. Both branches are deterministic, so the result does not depend on the thread count.
    // The face topology of the labelling stages depends on the triangles alone: whichever
    // branch finishes first builds it (the other waits for it, as it would for the join).
    // Which one that is depends on the mesh and the machine, but the result does not.
    let topology_cell = std::sync::OnceLock::new();
    let topology_time = std::sync::OnceLock::new();
    let face_topology = || {
        topology_cell.get_or_init(|| {
            let t = Instant::now();
            let topology = FaceTopology::new(&work_triangles);
            let _ = topology_time.set(t.elapsed().as_secs_f64());
            topology
        });
    };
    let (band, fine_system) = if band_config.uses_proxy(work_positions.len()) {
        let mut fine_timings = Timings::default();
        let (band, fine) = rayon::join(
            || {
                let band = compute_band(&work_positions, &work_triangles, &band_config);
                if band.is_ok() {
                    face_topology();
                }
                band
            },
            || {
                let fine = prepare_fine(
                    &work_positions,
                    &work_triangles,
                    band_config.mass,
                    &mut fine_timings,
                );
                if fine.is_ok() {
                    face_topology();
                }
                fine
            },
        );
        let band = band?;
        let fine = fine?;
        timings.extend(&band.timings);
        timings.extend(&fine_timings);
        (band, Some(fine))
    } else {
        let band = compute_band(&work_positions, &work_triangles, &band_config)?;
        timings.extend(&band.timings);
        face_topology();
        (band, None)
    };
    timings.record("face_topology", topology_time.get().copied().unwrap_or(0.0));
    // Both branches succeeded, so one of them built it; the fallback is never taken.
    let topology = topology_cell
        .into_inner()
        .unwrap_or_else(|| FaceTopology::new(&work_triangles));

    let n_zero = count_zero_eigenvalues(band.eigenvalues());
    let candidates = rank_gaps(band.eigenvalues(), config.gap_rule, config.k_range)?;
    let ks = choose_ks(
        config,
        &candidates,
        band.eigenvalues().len(),
        positions.len(),
    )?;
    let k_max = ks.iter().copied().max().unwrap_or(1);

    let (fine, refinement) =
        full_resolution_pairs(fine_system.as_ref(), &band, k_max, config, &mut timings)?;
    // The factorization is the largest allocation of the run; clustering does not need it.
    drop(fine_system);
    drop(work_positions);

    let mut levels = Vec::with_capacity(ks.len());
    for &k in &ks {
        levels.push(cluster_level(
            &fine,
            k,
            n_zero,
            &work_triangles,
            &topology,
            &order,
            config,
            &mut timings,
        )?);
    }
    Ok(Segmentation {
        n_zero_eigenvalues: n_zero,
        candidates,
        chosen_k: ks[0],
        refinement,
        eigenvalues: fine.eigenvalues.clone(),
        residuals: fine.residuals.clone(),
        eigenvectors: restore_rows(&fine.eigenvectors, &order),
        band,
        levels,
        timings,
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}

/// The rows of `x` taken back to the input vertex order.
fn restore_rows(x: &Block, order: &Reordering) -> Block {
    if order.is_identity() {
        return x.clone();
    }
    let n = x.n_rows();
    let mut out = Block::zeros(n, x.n_cols());
    if n == 0 {
        return out;
    }
    out.as_mut_slice()
        .par_chunks_mut(n)
        .enumerate()
        .for_each(|(j, col)| {
            let src = x.col(j);
            for (o, &r) in col.iter_mut().zip(&order.rank) {
                *o = src[r as usize];
            }
        });
    out
}

/// The `k` values to segment at: the fixed one, the best candidate, or the hierarchy.
fn choose_ks(
    config: &SegmentConfig,
    candidates: &[Candidate],
    band_len: usize,
    n_vertices: usize,
) -> Result<Vec<usize>, PipelineError> {
    let check = |k: usize| {
        if k == 0 {
            Err(PipelineError::InvalidOption("k must be at least 1".into()))
        } else if k > n_vertices {
            Err(PipelineError::InvalidOption(format!(
                "k = {k} segments asked of a mesh with only {n_vertices} vertices"
            )))
        } else if k > band_len {
            Err(PipelineError::InvalidOption(format!(
                "k = {k} is larger than the band of {band_len} eigenvalues (raise --band)"
            )))
        } else {
            Ok(k)
        }
    };
    if config.hierarchy {
        let mut ks: Vec<usize> = candidates
            .iter()
            .take(config.hierarchy_levels.max(1))
            .map(|c| c.k)
            .collect();
        if let KChoice::Fixed(k) = config.k {
            ks.push(check(k)?);
        }
        ks.sort_unstable();
        ks.dedup();
        if ks.is_empty() {
            return Err(PipelineError::InvalidOption(format!(
                "no gap candidate in k range {:?} for a band of {band_len}",
                config.k_range
            )));
        }
        return ks.into_iter().map(check).collect();
    }
    match config.k {
        KChoice::Fixed(k) => Ok(vec![check(k)?]),
        KChoice::Auto => match candidates.first() {
            Some(c) => Ok(vec![check(c.k)?]),
            None => Err(PipelineError::InvalidOption(format!(
                "no gap candidate in k range {:?} for a band of {band_len} eigenvalues",
                config.k_range
            ))),
        },
    }
}

/// The first `k` eigenpairs at full resolution: refined from the proxy, or the band itself.
fn full_resolution_pairs(
    fine: Option<&FineSystem>,
    band: &Band,
    k: usize,
    config: &SegmentConfig,
    timings: &mut Timings,
) -> Result<(Eigenpairs, Option<RefineReport>), PipelineError> {
    let (Some(proxy), Some(fine)) = (&band.proxy, fine) else {
        let mut pairs = band.pairs.clone();
        pairs.eigenvalues.truncate(k);
        pairs.residuals.truncate(k);
        pairs.eigenvectors = pairs.eigenvectors.columns(0, k);
        return Ok((pairs, None));
    };
    let refined = refine(
        fine,
        &proxy.prolongation,
        &band.pairs.eigenvectors,
        band.eigenvalues(),
        k,
        &config.refine,
        timings,
    )?;
    Ok((refined.pairs, Some(refined.report)))
}

/// Embedding, k-means and labels at one `k`.
fn cluster_level(
    fine: &Eigenpairs,
    k: usize,
    n_zero: usize,
    triangles: &[[u32; 3]],
    topology: &FaceTopology,
    order: &Reordering,
    config: &SegmentConfig,
    timings: &mut Timings,
) -> Result<Level, PipelineError> {
    let n = fine.eigenvectors.n_rows();
    let t = Instant::now();
    let (points, d) = embed(
        fine.eigenvectors.as_slice(),
        n,
        &fine.eigenvalues,
        k,
        n_zero,
        config.embedding,
    );
    timings.push("embedding", t);
    let t = Instant::now();
    let clustering = kmeans(&points, d, k, &config.kmeans)?;
    timings.push("kmeans", t);
    let t = Instant::now();
    let faces = face_labels(
        triangles,
        &clustering.labels,
        &points,
        d,
        &clustering.centroids,
    )?;
    let split = split_by_components(&topology.components, &faces);
    let mut faces = split.labels;
    let islands = if config.merge_islands {
        merge_islands_on(&topology.adjacency, &mut faces, &IslandConfig::default())
    } else {
        IslandReport::default()
    };
    let (faces, n_segments) = relabel_compact(&faces);
    let mut segment_sizes = vec![0usize; n_segments];
    for &l in &faces {
        segment_sizes[l as usize] += 1;
    }
    timings.push("labels", t);
    Ok(Level {
        k,
        vertex_labels: order.restore(&clustering.labels),
        face_labels: faces,
        n_segments,
        segment_sizes,
        kmeans_iterations: clustering.iterations,
        kmeans_converged: clustering.converged,
        faces_moved: islands.faces_moved,
        islands_merged: islands.islands_merged,
        labels_split_by_component: split.labels_split,
    })
}

/// Labels for every face of the *input* file from labels of the clean mesh.
///
/// `face_origin[f]` is the input face of clean face `f` (increasing), `input_vertex[v]` the
/// clean vertex of input vertex `v` (`None` when cleaning dropped it). Faces cleaning dropped
/// (degenerate or duplicate) take the most common label of their vertices (ties to the smaller
/// label), or 0 when none of their vertices survived, so a `.seg` file has one line per face
/// of the input, as the Princeton benchmark expects.
#[must_use]
pub fn input_face_labels(
    input_triangles: &[[u32; 3]],
    face_origin: &[u32],
    input_vertex: &[Option<u32>],
    clean_vertex_labels: &[u32],
    clean_face_labels: &[u32],
) -> Vec<u32> {
    let mut out = vec![u32::MAX; input_triangles.len()];
    for (f, &origin) in face_origin.iter().enumerate() {
        out[origin as usize] = clean_face_labels[f];
    }
    for (f, slot) in out.iter_mut().enumerate() {
        if *slot != u32::MAX {
            continue;
        }
        let mut labels: Vec<u32> = input_triangles[f]
            .iter()
            .filter_map(|&v| input_vertex.get(v as usize).copied().flatten())
            .map(|c| clean_vertex_labels[c as usize])
            .collect();
        labels.sort_unstable();
        let mut best = (0usize, 0u32);
        let mut i = 0;
        while i < labels.len() {
            let j = labels[i..].iter().take_while(|&&l| l == labels[i]).count();
            if j > best.0 {
                best = (j, labels[i]);
            }
            i += j;
        }
        *slot = best.1;
    }
    out
}
