//! The entry points: one decimation, or a hierarchy of levels from one collapse sequence.

use imseg_halfedge::ManifoldMesh;
use sprs::CsMat;

use crate::DecimateError;
use crate::collapse::{Collapser, Counters, Snapshot};
use crate::config::{DecimateConfig, Decimator, Target};
use crate::geometry::{bounding_box, dist2};
#[cfg(feature = "meshopt")]
use crate::meshopt_backend;
use crate::partition::{FirstPhase, first_phase};
use crate::prolongation::prolongation_with_stats;
use crate::topology::{Topology, validate};

/// What a decimation reached. Counts are of the coarse mesh; rejection counters count
/// rejection events (an edge rejected, re-ranked and rejected again counts twice).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DecimateReport {
    /// The simplifier that ran.
    pub decimator: Decimator,
    /// Vertices of the input.
    pub n_input_vertices: usize,
    /// Triangles of the input.
    pub n_input_faces: usize,
    /// Vertices of the coarse mesh.
    pub n_vertices: usize,
    /// Triangles of the coarse mesh.
    pub n_faces: usize,
    /// Largest collapse error relative to the input's bounding-box diagonal. For
    /// [`Decimator::Qem`] the error of a collapse is `sqrt(Q(p) / W)` (area-weighted RMS
    /// distance of the new vertex to the planes of the original triangles it stands for);
    /// for [`Decimator::Meshopt`] it is meshoptimizer's `result_error`, which measures the
    /// same kind of quadric distance.
    pub max_error_relative: f64,
    /// Largest distance from a fine vertex to its image under `P` (its closest point on the
    /// coarse surface, as `P` found it), relative to the bounding-box diagonal: a one-sided
    /// Hausdorff distance sampled at the fine vertices.
    pub max_projection_distance_relative: f64,
    /// Fine vertices whose prolongation row came from the global spatial search (for
    /// [`Decimator::Meshopt`]: every vertex that was removed, see
    /// [`Decimation::prolongation`]).
    pub n_projection_fallbacks: usize,
    /// Edge collapses performed (for meshopt: vertices removed).
    pub collapses: usize,
    /// Collapses rejected by the link condition (they would make the mesh non-manifold or
    /// change its topology; this includes "never below a tetrahedron").
    pub rejected_link: usize,
    /// Collapses rejected because a surviving triangle's normal would turn too far.
    pub rejected_flip: usize,
    /// Collapses rejected because they would create a poor triangle.
    pub rejected_quality: usize,
    /// Collapses rejected because they would pinch or close a boundary loop.
    pub rejected_boundary: usize,
    /// Whether the target was met: `n_vertices <= target` for a vertex target; always
    /// `true` for an error target (the error bound is never exceeded).
    pub target_reached: bool,
}

/// A coarse mesh with the maps back to the fine mesh.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Decimation {
    /// Coarse vertex positions, #V_coarse entries.
    pub positions: Vec<[f64; 3]>,
    /// Coarse triangles, #F_coarse entries indexing `positions`, oriented like the input.
    pub triangles: Vec<[u32; 3]>,
    /// Diagnostics.
    pub report: DecimateReport,
    /// #V_fine entries: the coarse vertex each fine vertex was collapsed into (for meshopt:
    /// its nearest surviving vertex along mesh edges). Surviving vertices map to themselves.
    pub representative: Vec<u32>,
    /// The prolongation `P`, #V_fine by #V_coarse, CSR: rows are barycentric coordinates of
    /// each fine vertex's closest point on the coarse surface (see [`crate::prolongation`]).
    /// For [`Decimator::Meshopt`] the closest point is always the global one, because the
    /// nearest survivor's neighbourhood of meshopt's sliver triangles is an unreliable seed.
    /// A coarse function `f_c` becomes the fine function `P f_c`.
    pub prolongation: CsMat<f64>,
}

/// Decimates the validated mesh (`imseg_halfedge::clean`'s result, which also meets
/// [`decimate_triangles`]' requirements: oriented, manifold, no isolated vertex).
///
/// # Errors
/// As [`decimate_triangles`].
pub fn decimate(mesh: &ManifoldMesh, config: &DecimateConfig) -> Result<Decimation, DecimateError> {
    decimate_triangles(mesh.triangles(), mesh.positions(), config)
}

/// A hierarchy of levels of the validated mesh: [`decimate_levels_triangles`] on it.
///
/// # Errors
/// As [`decimate_levels_triangles`].
pub fn decimate_levels(
    mesh: &ManifoldMesh,
    targets: &[usize],
    config: &DecimateConfig,
) -> Result<Vec<Decimation>, DecimateError> {
    decimate_levels_triangles(mesh.triangles(), mesh.positions(), targets, config)
}

/// Decimates the mesh `triangles` over `positions` as `config` says.
///
/// - `triangles`: #F triangles, an oriented 2-manifold (possibly with boundary, any number of
///   components and any genus), every vertex in some triangle.
/// - `positions`: #V points.
///
/// The result keeps the genus, the number of components and the number of boundary loops;
/// a closed genus-0 component never goes below a tetrahedron. A target that cannot be met
/// is reported in [`DecimateReport::target_reached`], not as an error.
///
/// # Errors
/// [`DecimateError`] when the input is empty, not an oriented manifold, has isolated vertices
/// or non-finite positions, or `config` is out of range.
pub fn decimate_triangles(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
    config: &DecimateConfig,
) -> Result<Decimation, DecimateError> {
    config.validate()?;
    let topo = validate(triangles, positions)?;
    let diag = diagonal(positions);
    let (target_vertices, max_error) = match config.target {
        Target::Vertices(n) => (n.max(1), f64::INFINITY),
        Target::MaxError(e) => (0, e * diag),
    };
    match config.decimator {
        Decimator::Qem => {
            // An error target needs the global queue's order (the first error above the bound
            // ends the run), so only vertex targets use the partitioned phase.
            let mut first = if max_error.is_finite() {
                None
            } else {
                first_phase(triangles, positions, &topo, config, target_vertices)
            };
            let mut c = collapser(triangles, positions, &topo, config, first.as_mut());
            let reached = c.run(target_vertices, max_error);
            Ok(finish(
                positions,
                triangles.len(),
                compose(c.snapshot(), first.as_ref()),
                reached,
                diag,
                config.decimator,
            ))
        }
        Decimator::Meshopt => run_meshopt(
            triangles,
            positions,
            &topo,
            target_vertices,
            max_error,
            diag,
        ),
    }
}

/// One collapse sequence snapshotted at several vertex counts: a hierarchy of proxies in one
/// pass, each with its own prolongation from the *fine* mesh.
///
/// `targets` must be strictly decreasing (e.g. `[5000, 4000, 3000, 2000]`); `config.target`
/// is ignored. Returns one [`Decimation`] per target, in the order given. Targets at or above
/// the input size give the input itself (with identity `P`); when the sequence stalls, the
/// remaining levels are the stalled mesh with `target_reached = false`. With
/// [`Decimator::Meshopt`] each level is a separate meshopt run from the fine mesh.
///
/// The partitioned first phase ([`DecimateConfig::partition_min_vertices`]) runs for a level
/// list when an eighth of the mesh is at least twice the *first* target, for
/// [`decimate_triangles`] when it is at least twice its own target; a level equals a single
/// decimation to the same target when both or neither take the phase (always, if the first
/// target is at most #V / 16).
///
/// # Errors
/// As [`decimate_triangles`], plus [`DecimateError::InvalidInput`] for empty or
/// non-decreasing `targets`.
pub fn decimate_levels_triangles(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
    targets: &[usize],
    config: &DecimateConfig,
) -> Result<Vec<Decimation>, DecimateError> {
    config.validate()?;
    if targets.is_empty() || targets.windows(2).any(|w| w[1] >= w[0]) || targets.contains(&0) {
        return Err(DecimateError::InvalidInput(format!(
            "level targets {targets:?} must be non-empty, positive and strictly decreasing"
        )));
    }
    let topo = validate(triangles, positions)?;
    let diag = diagonal(positions);
    match config.decimator {
        Decimator::Qem => {
            let mut first = first_phase(triangles, positions, &topo, config, targets[0]);
            let mut c = collapser(triangles, positions, &topo, config, first.as_mut());
            let mut snaps = Vec::with_capacity(targets.len());
            for &t in targets {
                let reached = c.run(t, f64::INFINITY);
                snaps.push((compose(c.snapshot(), first.as_ref()), reached));
            }
            Ok(snaps
                .into_iter()
                .map(|(s, reached)| {
                    finish(
                        positions,
                        triangles.len(),
                        s,
                        reached,
                        diag,
                        config.decimator,
                    )
                })
                .collect())
        }
        Decimator::Meshopt => targets
            .iter()
            .map(|&t| run_meshopt(triangles, positions, &topo, t, f64::INFINITY, diag))
            .collect(),
    }
}

/// The collapser of the whole mesh: from the input, or from where the partitioned first
/// phase left it.
fn collapser<'c>(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
    topo: &Topology,
    config: &'c DecimateConfig,
    first: Option<&mut FirstPhase>,
) -> Collapser<'c> {
    match first {
        None => Collapser::new(triangles, positions, topo, config),
        // The mesh moves into the collapser; the maps stay for `compose`.
        Some(f) => Collapser::from_state(
            std::mem::take(&mut f.faces),
            std::mem::take(&mut f.verts),
            std::mem::take(&mut f.boundary),
            Vec::new(),
            config,
        ),
    }
}

/// A snapshot of the whole-mesh run in terms of the fine mesh: representatives composed with
/// the first phase's, counters added.
fn compose(mut s: Snapshot, first: Option<&FirstPhase>) -> Snapshot {
    if let Some(f) = first {
        s.representative = f
            .representative
            .iter()
            .map(|&r| s.representative[r as usize])
            .collect();
        s.counters.add(&f.counters);
    }
    s
}

/// Bounding-box diagonal (1 for a single point, so relative errors stay finite).
fn diagonal(positions: &[[f64; 3]]) -> f64 {
    let d = bounding_box(positions)
        .map(|(lo, hi)| dist2(&lo, &hi).sqrt())
        .unwrap_or(0.0);
    if d > 0.0 { d } else { 1.0 }
}

/// Builds `P` and the report for a snapshot.
fn finish(
    fine_positions: &[[f64; 3]],
    n_input_faces: usize,
    s: Snapshot,
    reached: bool,
    diag: f64,
    decimator: Decimator,
) -> Decimation {
    // meshopt keeps input vertices and makes long sliver triangles, so the neighbourhood of
    // the nearest survivor is an unreliable seed: measured on 17 meshes, the local search
    // left vertices 3-5x farther from the coarse surface than the global closest point. Its
    // rows therefore take the global closest point.
    let local_first = decimator == Decimator::Qem;
    let (p, stats) = prolongation_with_stats(
        fine_positions,
        &s.positions,
        &s.triangles,
        &s.representative,
        local_first,
    );
    let Counters {
        collapses,
        rejected_link,
        rejected_flip,
        rejected_quality,
        rejected_boundary,
        max_error,
    } = s.counters;
    Decimation {
        report: DecimateReport {
            decimator,
            n_input_vertices: fine_positions.len(),
            n_input_faces,
            n_vertices: s.positions.len(),
            n_faces: s.triangles.len(),
            max_error_relative: max_error / diag,
            max_projection_distance_relative: stats.max_distance / diag,
            n_projection_fallbacks: stats.n_global,
            collapses,
            rejected_link,
            rejected_flip,
            rejected_quality,
            rejected_boundary,
            target_reached: reached,
        },
        positions: s.positions,
        triangles: s.triangles,
        representative: s.representative,
        prolongation: p,
    }
}

#[cfg(feature = "meshopt")]
fn run_meshopt(
    triangles: &[[u32; 3]],
    positions: &[[f64; 3]],
    topo: &Topology,
    target_vertices: usize,
    max_error: f64,
    diag: f64,
) -> Result<Decimation, DecimateError> {
    let r = meshopt_backend::simplify(triangles, positions, topo, target_vertices, max_error);
    if r.triangles.is_empty() {
        return Err(DecimateError::InvalidInput(format!(
            "meshopt::simplify returned no triangles for {} vertices / {} faces",
            positions.len(),
            triangles.len()
        )));
    }
    if let Err(e) = validate(&r.triangles, &r.positions) {
        return Err(DecimateError::NonManifoldOutput {
            detail: e.to_string(),
        });
    }
    let reached = target_vertices == 0 || r.positions.len() <= target_vertices;
    let snapshot = Snapshot {
        counters: Counters {
            collapses: positions.len() - r.positions.len(),
            max_error: r.error,
            ..Counters::default()
        },
        positions: r.positions,
        triangles: r.triangles,
        representative: r.representative,
    };
    Ok(finish(
        positions,
        triangles.len(),
        snapshot,
        reached,
        diag,
        Decimator::Meshopt,
    ))
}

/// Without the `meshopt` feature there is no backend to run; `DecimateConfig::validate` has
/// already refused it, so this only keeps the decimator's `match` whole.
#[cfg(not(feature = "meshopt"))]
fn run_meshopt(
    _triangles: &[[u32; 3]],
    _positions: &[[f64; 3]],
    _topo: &Topology,
    _target_vertices: usize,
    _max_error: f64,
    _diag: f64,
) -> Result<Decimation, DecimateError> {
    Err(DecimateError::MeshoptUnavailable)
}
