//! The whole method (paper Algorithm 1) on the multiresolution design: band on a proxy, gaps,
//! k, full-resolution eigenvectors by prolongation + subspace refinement, embedding, k-means,
//! labels. Each stage is a named function with its diagnostics; [`segment`] runs them in order.

use std::time::Instant;

use imseg_halfedge::ManifoldMesh;
use imseg_lanczos::{Block, Eigenpairs};
use imseg_laplacian::{MassKind, mass_matrix};
use rayon::prelude::*;
use serde::Serialize;

use crate::band::{Band, BandConfig, Operator, compute_band};
use crate::embedding::{EmbeddingKind, embed};
use crate::gaps::{Candidate, GapRule, count_zero_eigenvalues, rank_gaps};
use crate::kmeans::{KMeansConfig, kmeans};
use crate::labels::{
    IslandConfig, IslandReport, face_labels, merge_islands_on, relabel_compact, split_by_components,
};
use crate::parts::{ClusterSource, Parts, PartsConfig, PartsReport, parts};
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

/// How the eigenvectors become segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// [`crate::parts`]: over-segmentation of the whole band's embedding, graph-cut snapping
    /// to creases, connected split and merging by crease cost; `-k auto` reads k off the
    /// merges.
    #[default]
    Parts,
    /// The paper's step: k-means on the first k eigenvectors (with island merging unless
    /// [`SegmentConfig::merge_islands`] is off); `-k auto` takes the best spectral gap.
    KMeans,
}

impl Method {
    /// Every method, in the order the command line lists them.
    pub const ALL: [Method; 2] = [Method::Parts, Method::KMeans];

    /// The method's name on the command line, in reports and in the Python bindings.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Method::Parts => "parts",
            Method::KMeans => "kmeans",
        }
    }
}

/// `--method parts|kmeans` (the `clap` feature).
#[cfg(feature = "clap")]
impl clap::ValueEnum for Method {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self {
            Method::Parts => {
                "Over-segment the whole band's embedding, snap the boundaries to creases with a \
                 graph cut, split into connected pieces and merge by crease cost; `-k auto` \
                 reads k off the merges"
            }
            Method::KMeans => {
                "k-means on the first k eigenvectors, then island merging; `-k auto` takes the \
                 best spectral gap"
            }
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

/// Options of [`segment`].
///
/// `Default`: the paper's band settings (40 eigenvalues on a 2000-vertex proxy above 3000
/// vertices), the [`Method::Parts`] stages, `k` automatic (read off the merges; the
/// refinement uses the best gap candidate in [2, 20] by the [`GapRule`] default), refinement
/// to residual 1e-6, island merging on for [`Method::KMeans`], vertex reordering on, no
/// hierarchy.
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
    /// How the eigenvectors become segments.
    pub method: Method,
    /// Options of [`Method::Parts`].
    pub parts: PartsConfig,
    /// [`Method::Parts`] only: embed with the prolongated proxy band alone, without refining
    /// the first k eigenvectors at full resolution (no fine factorization: faster, and on the
    /// PSB dev models within the noise of the refined embedding; see BENCHMARKS.md).
    pub prolongated_band: bool,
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
            method: Method::default(),
            parts: PartsConfig::default(),
            prolongated_band: false,
        }
    }
}

/// One segmentation at one `k`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Level {
    /// The k asked: k-means clusters ([`Method::KMeans`]) or the merge level
    /// ([`Method::Parts`]).
    pub k: usize,
    /// Per-vertex labels in the input vertex order (the clean mesh's numbering).
    pub vertex_labels: Vec<u32>,
    /// Per-face labels, compact `0..n_segments` in order of first face.
    pub face_labels: Vec<u32>,
    /// Number of segments after splitting labels per component and merging islands.
    pub n_segments: usize,
    /// Faces per segment.
    pub segment_sizes: Vec<usize>,
    /// Lloyd iterations run (of the over-segmentation, for [`Method::Parts`]).
    pub kmeans_iterations: usize,
    /// Whether the assignments stopped changing.
    pub kmeans_converged: bool,
    /// Faces moved by island merging (0 with merging off), or by the snapping to creases
    /// ([`Method::Parts`]).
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
    /// Number of (near) zero eigenvalues of the band: connected components, as far as the
    /// band can tell (a mesh of more components than the band has values shows fewer).
    pub n_zero_eigenvalues: usize,
    /// Connected components of the mesh (faces sharing a vertex), counted on the faces.
    pub n_components: usize,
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
    /// What the [`Method::Parts`] stages did (None for [`Method::KMeans`]).
    pub parts: Option<PartsReport>,
    /// Wall time per stage, seconds. With a proxy, `laplacian_full` and `factorize` run on a
    /// second core at the same time as `decimate`, `laplacian` and `band`, and `face_topology`
    /// (the face adjacency and components the labelling needs) on whichever finishes first, so
    /// the stages add up to more than [`Segmentation::wall_seconds`].
    pub timings: Timings,
    /// Wall time of the whole [`segment`] call, seconds.
    pub wall_seconds: f64,
}

/// Segments `mesh`.
///
/// # Errors
/// [`PipelineError`] naming the stage that failed; options that cannot hold for this mesh
/// (k larger than the band or the vertex count) are [`PipelineError::InvalidOption`].
pub fn segment(mesh: &ManifoldMesh, config: &SegmentConfig) -> Result<Segmentation, PipelineError> {
    // Far from unit size, solve at unit size and scale back (see `scale`).
    let s = crate::scale::solve_scale(mesh.positions());
    if s != 1.0 {
        let mut r = segment(&mesh.scaled(s), config)?;
        crate::scale::unscale_segmentation(&mut r, s, config.gap_rule);
        return Ok(r);
    }
    let mut timings = Timings::default();
    let start = Instant::now();
    let t = Instant::now();
    let order = if config.reorder {
        morton_order(mesh.positions())
    } else {
        Reordering::identity(mesh.n_vertices())
    };
    let permuted;
    let work = if order.is_identity() {
        mesh
    } else {
        permuted = mesh.permuted(&order.rank)?;
        &permuted
    };
    let (work_positions, work_triangles) = (work.positions(), work.triangles());
    timings.push("reorder", t);

    let mut band_config = config.band.clone();
    band_config.operator = Operator::Generalized;
    // With a proxy, the full-resolution pencil (assembly, symbolic analysis, Cholesky) does not
    // depend on the band: it is built on a second core while the first decimates and solves the
    // proxy. Both branches are deterministic, so the result does not depend on the thread count.
    // The face topology of the labelling stages (the mesh's lazily built adjacency, components
    // and, for the parts, dual graph) depends on the mesh alone: whichever branch finishes
    // first builds it (the other waits for it, as it would for the join). Which one that is
    // depends on the mesh and the machine, but the result does not.
    let uses_parts = config.method == Method::Parts;
    // The prolongated band alone needs no fine pencil.
    let needs_fine = !(uses_parts && config.prolongated_band);
    let topology_time = std::sync::OnceLock::new();
    let face_topology = || {
        topology_time.get_or_init(|| {
            let t = Instant::now();
            rayon::join(
                || rayon::join(|| work.face_adjacency(), || work.face_components()),
                || uses_parts.then(|| work.dual()),
            );
            t.elapsed().as_secs_f64()
        });
    };
    let (band, fine_system) = if band_config.uses_proxy(work_positions.len()) && needs_fine {
        let mut fine_timings = Timings::default();
        let (band, fine) = rayon::join(
            || {
                let band = compute_band(work, &band_config);
                if band.is_ok() {
                    face_topology();
                }
                band
            },
            || {
                let fine = prepare_fine(work, band_config.mass, &mut fine_timings);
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
        let (band, ()) = rayon::join(|| compute_band(work, &band_config), face_topology);
        let band = band?;
        timings.extend(&band.timings);
        (band, None)
    };
    timings.record("face_topology", topology_time.get().copied().unwrap_or(0.0));

    let n_zero = count_zero_eigenvalues(band.eigenvalues());
    let candidates = rank_gaps(band.eigenvalues(), config.gap_rule, config.k_range)?;
    let ks = choose_ks(
        config,
        &candidates,
        band.eigenvalues().len(),
        mesh.n_vertices(),
    )?;
    let k_max = ks.iter().copied().max().unwrap_or(1);

    let (fine, refinement) = if needs_fine {
        full_resolution_pairs(fine_system.as_ref(), &band, k_max, config, &mut timings)?
    } else {
        (prolongated_pairs(&band, k_max), None)
    };
    // The factorization is the largest allocation of the run; clustering does not need it.
    drop(fine_system);

    let mut levels = Vec::with_capacity(ks.len());
    let mut parts_report = None;
    let mut chosen_k = ks[0];
    if uses_parts {
        let dual = work.dual();
        let t = Instant::now();
        let refined = refinement.is_some().then_some(&fine);
        let (points, d) = band_embedding(&band, refined, n_zero, work_positions.len());
        let proxy = proxy_embedding(&band, n_zero);
        timings.push("embedding", t);
        let t = Instant::now();
        let wanted = match config.k {
            KChoice::Auto => None,
            KChoice::Fixed(_) => Some(k_max),
        };
        let source = match &proxy {
            Some((p, w)) => ClusterSource::Proxy {
                points: p,
                weights: w,
            },
            None => ClusterSource::Mesh,
        };
        let found = parts(
            dual,
            &points,
            d,
            work_triangles,
            source,
            wanted,
            &config.parts,
        )?;
        timings.push("parts", t);
        chosen_k = found.report.k;
        let level_ks = if config.hierarchy {
            let mut all = ks.clone();
            all.push(chosen_k);
            all.sort_unstable();
            all.dedup();
            all
        } else {
            vec![chosen_k]
        };
        for k in level_ks {
            levels.push(parts_level(&found, k, work_triangles, &order));
        }
        parts_report = Some(found.report);
    } else {
        for &k in &ks {
            levels.push(cluster_level(
                &fine,
                k,
                n_zero,
                work,
                &order,
                config,
                &mut timings,
            )?);
        }
    }
    Ok(Segmentation {
        n_zero_eigenvalues: n_zero,
        n_components: work.face_components().1,
        candidates,
        chosen_k,
        refinement,
        eigenvalues: fine.eigenvalues.clone(),
        residuals: fine.residuals.clone(),
        eigenvectors: restore_rows(&fine.eigenvectors, &order),
        band,
        levels,
        parts: parts_report,
        timings,
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}

/// The first `k` band vectors carried to the fine mesh by the prolongation, with the proxy's
/// eigenvalues (residuals unknown: NaN). Without a proxy, the band itself.
fn prolongated_pairs(band: &Band, k: usize) -> Eigenpairs {
    let mut pairs = band.pairs.clone();
    pairs.eigenvalues.truncate(k);
    pairs.residuals.truncate(k);
    pairs.eigenvectors = band.full_resolution_vectors(k);
    if band.proxy.is_some() {
        pairs.residuals = vec![f64::NAN; pairs.residuals.len()];
    }
    pairs
}

/// The embedding of [`Method::Parts`]: every vertex by `φ_j / √λ_j` over the whole band, the
/// `n_zero` constant modes dropped (at least one column kept). With a proxy the band's vectors
/// are prolongated (`P Φ`, the proxy's λ) and the first columns replaced by the `refined`
/// full-resolution pairs where given. Row-major `n × d`; returns the points and d.
fn band_embedding(
    band: &Band,
    refined: Option<&Eigenpairs>,
    n_zero: usize,
    n: usize,
) -> (Vec<f64>, usize) {
    let values = band.eigenvalues();
    let p_total = values.len();
    let Some(proxy) = &band.proxy else {
        return embed(
            band.pairs.eigenvectors.as_slice(),
            n,
            values,
            p_total,
            n_zero,
            EmbeddingKind::Scaled,
        );
    };
    let first = n_zero.min(p_total.saturating_sub(1));
    let d = p_total - first;
    let k_ref = refined.map_or(0, |r| r.eigenvalues.len());
    let lambda = |j: usize| match refined {
        Some(r) if j < k_ref => r.eigenvalues[j],
        _ => values[j],
    };
    let scale: Vec<f64> = (first..p_total)
        .map(|j| 1.0 / lambda(j).max(f64::MIN_POSITIVE).sqrt())
        .collect();
    let coarse = &band.pairs.eigenvectors;
    let p = &proxy.prolongation;
    let mut points = vec![0.0; n * d];
    if d == 0 {
        return (points, d);
    }
    points.par_chunks_mut(d).enumerate().for_each(|(i, row)| {
        let prow = p.outer_view(i);
        for (slot, (j, s)) in row.iter_mut().zip((first..p_total).zip(&scale)) {
            let v = match refined {
                Some(r) if j < k_ref => r.eigenvectors.col(j)[i],
                _ => prow
                    .as_ref()
                    .map_or(0.0, |r| r.iter().map(|(c, &w)| w * coarse.col(j)[c]).sum()),
            };
            *slot = v * s;
        }
    });
    (points, d)
}

/// The band's embedding on the proxy itself (the same columns and scales as
/// [`band_embedding`]) with each proxy vertex's area (a third of its faces'), or `None`
/// without a proxy.
fn proxy_embedding(band: &Band, n_zero: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let proxy = band.proxy.as_ref()?;
    let values = band.eigenvalues();
    let n_c = proxy.positions.len();
    let (points, _) = embed(
        band.pairs.eigenvectors.as_slice(),
        n_c,
        values,
        values.len(),
        n_zero,
        EmbeddingKind::Scaled,
    );
    // A third of each face's area per corner: the barycentric lumped mass. The proxy's band
    // was solved with a mass of its own, so a failure here cannot happen for a proxy that
    // reached this point; without weights the mesh's own k-means is used instead.
    let weights = mass_matrix(&proxy.positions, &proxy.triangles, MassKind::Barycentric).ok()?;
    Some((points, weights))
}

/// One level of [`Method::Parts`]: the merge hierarchy cut at `k`.
fn parts_level(found: &Parts, k: usize, triangles: &[[u32; 3]], order: &Reordering) -> Level {
    let (faces, n_segments) = found.at(k);
    let mut segment_sizes = vec![0usize; n_segments];
    for &l in &faces {
        segment_sizes[l as usize] += 1;
    }
    // A vertex takes the label of its first face (the input-face mapping needs vertex labels
    // only for faces cleaning dropped).
    let n_v = order.rank.len();
    let mut vertex = vec![u32::MAX; n_v];
    for (t, &l) in triangles.iter().zip(&faces) {
        for &v in t {
            if vertex[v as usize] == u32::MAX {
                vertex[v as usize] = l;
            }
        }
    }
    for l in &mut vertex {
        if *l == u32::MAX {
            *l = 0;
        }
    }
    let r = &found.report;
    Level {
        k,
        vertex_labels: order.restore(&vertex),
        face_labels: faces,
        n_segments,
        segment_sizes,
        kmeans_iterations: r.over_segmentation.kmeans_iterations,
        kmeans_converged: r.over_segmentation.kmeans_converged,
        faces_moved: r.snap.expansion.faces_moved,
        islands_merged: 0,
        labels_split_by_component: 0,
    }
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
    mesh: &ManifoldMesh,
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
        mesh.triangles(),
        &clustering.labels,
        &points,
        d,
        &clustering.centroids,
    )?;
    let split = split_by_components(mesh.face_components(), &faces);
    let mut faces = split.labels;
    let islands = if config.merge_islands {
        merge_islands_on(mesh.face_adjacency(), &mut faces, &IslandConfig::default())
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
