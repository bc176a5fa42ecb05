//! The band: the lowest eigenvalues of the Laplace–Beltrami operator, on a decimated proxy for
//! large meshes (paper Sec. 2.2 and 4.2: "the initial band of the spectrum is preserved after
//! successive decimations").

use std::time::Instant;

use imseg_decimate::{DecimateConfig, Decimation, Decimator, Target, decimate};
use imseg_halfedge::ManifoldMesh;
use imseg_lanczos::{Block, EigenError, Eigenpairs, LanczosConfig, Mass, lanczos};
use imseg_laplacian::{
    LaplacianConfig, MassKind, combinatorial_laplacian, operators, paper_operator,
};
use rayon::prelude::*;

use crate::pipeline_error::PipelineError;
use crate::timing::Timings;

/// Which operator's spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Operator {
    /// The generalized problem `L x = λ M x` (cotangent stiffness, lumped mass): the pipeline's.
    #[default]
    Generalized,
    /// The paper's `0.5 (M⁻¹L + (M⁻¹L)ᵀ)` with the identity as mass: an approximation of the
    /// generalized problem, kept to reproduce the paper.
    Paper,
    /// The combinatorial graph Laplacian `D − A` with the identity as mass (paper Figure 2).
    Combinatorial,
}

impl Operator {
    /// Every operator, in the order the command line lists them.
    pub const ALL: [Operator; 3] = [
        Operator::Generalized,
        Operator::Paper,
        Operator::Combinatorial,
    ];

    /// The operator's name on the command line, in reports and in the Python bindings.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Operator::Generalized => "generalized",
            Operator::Paper => "paper",
            Operator::Combinatorial => "combinatorial",
        }
    }
}

/// `--operator generalized|paper|combinatorial` (the `clap` feature).
#[cfg(feature = "clap")]
impl clap::ValueEnum for Operator {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self {
            Operator::Generalized => {
                "The generalized problem L x = λ M x (cotangent stiffness, lumped mass). The pipeline's"
            }
            Operator::Paper => {
                "The paper's symmetrized 0.5 (M⁻¹L + (M⁻¹L)ᵀ), an approximation kept for reproduction"
            }
            Operator::Combinatorial => {
                "The combinatorial graph Laplacian D − A (the paper's Figure 2 comparison)"
            }
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

/// Options of [`compute_band`].
///
/// `Default`: 40 eigenvalues, mixed-Voronoi mass, the generalized operator, a 2000-vertex QEM
/// proxy for meshes above 3000 vertices (the paper's settings), Lanczos defaults (residual
/// tolerance `1e-10` on the mesh itself, `1e-7` on a proxy).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct BandConfig {
    /// Number of eigenvalues in the band (clamped to the vertex count of the solved mesh).
    pub n_eigen: usize,
    /// Mass matrix of the generalized operator.
    pub mass: MassKind,
    /// Which operator.
    pub operator: Operator,
    /// Vertex count of the proxy.
    pub proxy_vertices: usize,
    /// Meshes with more vertices than this are decimated to the proxy.
    pub proxy_threshold: usize,
    /// Never decimate: solve on the mesh itself.
    pub force_full: bool,
    /// Decimation backend.
    pub decimator: Decimator,
    /// Eigen-solver options. Their `tol` applies when the band is solved on the mesh itself
    /// (its eigenvectors are then the ones the segmentation uses).
    pub lanczos: LanczosConfig,
    /// Residual tolerance of the band when it is solved on a proxy (default `1e-7`). Those
    /// pairs only rank the gaps and seed the full-resolution refinement, which corrects them
    /// to its own tolerance; an eigenvalue's error is of the order of its residual squared,
    /// so the band agrees with a `1e-10` solve to about `1e-13` relative while the solver
    /// needs fewer restarts (measured when it was introduced; git history of BENCHMARKS.md).
    pub proxy_tol: f64,
    /// When the solver stops at its restart cap short of its tolerance (`lanczos.tol`, or
    /// `proxy_tol` on a proxy), its pairs are still used if every residual is at most this
    /// (default `1e-6`); above it the band fails.
    pub accept_residual: f64,
}

impl Default for BandConfig {
    fn default() -> Self {
        Self {
            n_eigen: 40,
            mass: MassKind::Voronoi,
            operator: Operator::Generalized,
            proxy_vertices: 2000,
            proxy_threshold: 3000,
            force_full: false,
            decimator: Decimator::Qem,
            lanczos: LanczosConfig::default(),
            proxy_tol: 1e-7,
            accept_residual: 1e-6,
        }
    }
}

impl BandConfig {
    /// Whether a mesh of `n_vertices` is decimated before the band is computed.
    #[must_use]
    pub fn uses_proxy(&self, n_vertices: usize) -> bool {
        !self.force_full && n_vertices > self.proxy_threshold && self.proxy_vertices < n_vertices
    }
}

/// The band with everything needed to go back to the full mesh.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Band {
    /// The eigenpairs on the solved mesh (the proxy, or the mesh itself), ascending, with the
    /// M-orthonormal eigenvectors (#V_solved by n) and per-pair residuals.
    pub pairs: Eigenpairs,
    /// The proxy with its prolongation to the full mesh, when one was used.
    pub proxy: Option<Decimation>,
    /// Vertices of the mesh the band was solved on.
    pub solved_vertices: usize,
    /// Wall time of each stage, in seconds.
    pub timings: Timings,
}

impl Band {
    /// The eigenvalues, ascending.
    #[must_use]
    pub fn eigenvalues(&self) -> &[f64] {
        &self.pairs.eigenvalues
    }

    /// The first `k` eigenvectors (at most the band) on the full mesh: carried from the proxy
    /// by its prolongation (`P Φ`, #V_full by k; neither refined nor re-orthonormalized, so
    /// only approximately M-orthonormal), or the band's own vectors when it was solved on the
    /// mesh itself.
    #[must_use]
    pub fn full_resolution_vectors(&self, k: usize) -> Block {
        let k = k.min(self.pairs.eigenvectors.n_cols());
        let Some(proxy) = &self.proxy else {
            return self.pairs.eigenvectors.columns(0, k);
        };
        let p = &proxy.prolongation;
        let n = p.rows();
        let mut out = Block::zeros(n, k);
        out.as_mut_slice()
            .par_chunks_mut(n.max(1))
            .enumerate()
            .for_each(|(j, col)| {
                let coarse = self.pairs.eigenvectors.col(j);
                for (i, row) in p.outer_iterator().enumerate() {
                    col[i] = row.iter().map(|(c, &w)| w * coarse[c]).sum();
                }
            });
        out
    }
}

/// Computes the band of the mesh `triangles` over `positions` (a clean, oriented manifold; see
/// `imseg_halfedge::clean`).
///
/// # Errors
/// [`PipelineError`] naming the stage: decimation, Laplacian assembly (degenerate input) or
/// the eigen-solve. A decimator this build lacks (`Decimator::Meshopt` without the `meshopt`
/// feature) is [`PipelineError::Decimate`] whatever the mesh size.
pub fn compute_band(mesh: &ManifoldMesh, config: &BandConfig) -> Result<Band, PipelineError> {
    // Checked up front, so that the answer does not depend on whether this mesh is large
    // enough to be decimated.
    config.decimator.check_available()?;
    // Far from unit size, solve at unit size and scale back (see `scale`).
    let s = crate::scale::solve_scale(mesh.positions());
    if s != 1.0 {
        let mut band = compute_band(&mesh.scaled(s), config)?;
        crate::scale::unscale_band(&mut band, s);
        return Ok(band);
    }
    let (positions, triangles) = (mesh.positions(), mesh.triangles());
    let mut timings = Timings::default();
    let proxy = if config.uses_proxy(positions.len()) {
        let t = Instant::now();
        let mut dc = DecimateConfig::with_target(Target::Vertices(config.proxy_vertices));
        dc.decimator = config.decimator;
        let d = decimate(mesh, &dc)?;
        timings.push("decimate", t);
        Some(d)
    } else {
        None
    };
    let (p, t, which, tol) = match &proxy {
        Some(d) => (
            &d.positions[..],
            &d.triangles[..],
            "proxy",
            config.proxy_tol,
        ),
        None => (positions, triangles, "full", config.lanczos.tol),
    };
    let pairs = solve_band(p, t, config, tol, which, &mut timings)?;
    Ok(Band {
        pairs,
        solved_vertices: p.len(),
        proxy,
        timings,
    })
}

/// The band of one mesh as it is (no decimation, whatever `config` says about proxies):
/// assembles the operator of `config.operator` and solves for the lowest eigenpairs. Stage
/// times are appended to `timings`. Used by the band-preservation study, which decimates
/// itself to several levels.
///
/// # Errors
/// As [`compute_band`], without decimation.
pub fn band_on_mesh(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    config: &BandConfig,
    timings: &mut Timings,
) -> Result<Eigenpairs, PipelineError> {
    // Far from unit size, solve at unit size and scale back (see `scale`).
    let s = crate::scale::solve_scale(positions);
    if s != 1.0 {
        let scaled = crate::scale::scaled(positions, s);
        let mut pairs = band_on_mesh(&scaled, triangles, config, timings)?;
        crate::scale::unscale_pairs(&mut pairs, s);
        return Ok(pairs);
    }
    solve_band(
        positions,
        triangles,
        config,
        config.lanczos.tol,
        "full",
        timings,
    )
}

/// Assembles the operator of `config.operator` on one mesh and solves for the band to the
/// residual tolerance `tol`.
fn solve_band(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    config: &BandConfig,
    tol: f64,
    which: &'static str,
    timings: &mut Timings,
) -> Result<Eigenpairs, PipelineError> {
    let t = Instant::now();
    let lap = |source| PipelineError::Laplacian {
        mesh: which,
        source,
    };
    let nev = config.n_eigen.min(positions.len());
    if nev == 0 {
        return Err(PipelineError::InvalidOption(
            "the band must hold at least one eigenvalue".into(),
        ));
    }
    let mut lanczos_config = config.lanczos.clone();
    lanczos_config.tol = tol;
    let solve =
        |l: &sprs::CsMat<f64>, mass: Mass<'_>| match lanczos(l.view(), &mass, nev, &lanczos_config)
        {
            // The band only ranks gaps and seeds the refinement: pairs that stopped a little short
            // of the (strict) solver tolerance are still accurate to many digits, so they are
            // accepted up to `accept_residual`; the shortfall shows in the residuals reported.
            Err(EigenError::NotConverged {
                partial,
                max_residual,
                ..
            }) if max_residual <= config.accept_residual => Ok(*partial),
            other => other.map_err(|source| PipelineError::Eigen {
                mesh: which,
                source,
            }),
        };
    // The matrix to solve with its mass; the cotangent operators come from one pass over the
    // triangles (both on the same mollified geometry).
    let cotan = || {
        operators(
            positions,
            triangles,
            config.mass,
            &LaplacianConfig::default(),
        )
        .map_err(lap)
    };
    let (matrix, mass) = match config.operator {
        Operator::Generalized => {
            let ops = cotan()?;
            (ops.stiffness, Some(ops.mass))
        }
        Operator::Paper => {
            let ops = cotan()?;
            (paper_operator(&ops.stiffness, &ops.mass), None)
        }
        Operator::Combinatorial => (
            combinatorial_laplacian(positions.len(), triangles).map_err(lap)?,
            None,
        ),
    };
    timings.push("laplacian", t);
    let t = Instant::now();
    let pairs = match &mass {
        Some(m) => solve(&matrix, Mass::Diagonal(m))?,
        None => solve(&matrix, Mass::Identity)?,
    };
    timings.push("band", t);
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unavailable_decimator_is_an_input_error_whatever_the_mesh_size() {
        // 162 vertices, below the proxy threshold: nothing is decimated, yet the decimator a
        // build without the `meshopt` feature lacks is refused.
        let soup = imseg_halfedge::generators::icosphere(2);
        let config = BandConfig {
            n_eigen: 10,
            decimator: Decimator::Meshopt,
            ..BandConfig::default()
        };
        assert!(!config.uses_proxy(soup.n_vertices()));
        let result = compute_band(&ManifoldMesh::try_from(soup).unwrap(), &config);
        if cfg!(feature = "meshopt") {
            assert!(result.is_ok());
        } else {
            match result {
                Err(
                    e @ PipelineError::Decimate(imseg_decimate::DecimateError::MeshoptUnavailable),
                ) => {
                    assert!(e.is_input_error());
                }
                other => panic!("expected MeshoptUnavailable, got {other:?}"),
            }
        }
    }

    #[test]
    fn proxy_band_at_its_looser_tolerance_keeps_the_eigenvalues() {
        // 5000 vertices: decimated to the 2000-vertex proxy.
        let soup = imseg_halfedge::generators::torus(1.0, 0.35, 100, 50);
        let loose = BandConfig::default();
        assert!(loose.uses_proxy(soup.n_vertices()));
        assert!(loose.proxy_tol > loose.lanczos.tol);
        let mut strict = loose.clone();
        strict.proxy_tol = strict.lanczos.tol;
        let mesh = ManifoldMesh::try_from(soup).unwrap();
        let a = compute_band(&mesh, &loose).unwrap();
        let b = compute_band(&mesh, &strict).unwrap();
        assert_eq!(a.solved_vertices, b.solved_vertices);
        assert!(
            a.pairs
                .residuals
                .iter()
                .all(|&r| r <= loose.accept_residual)
        );
        // An eigenvalue's error goes with its residual squared: the looser solve changes the
        // band far below anything a gap ranking could notice.
        for (i, (x, y)) in a.eigenvalues().iter().zip(b.eigenvalues()).enumerate() {
            assert!(
                (x - y).abs() <= 1e-10 * y.abs().max(1e-3),
                "λ_{i}: {x} at {:e} against {y} at {:e}",
                loose.proxy_tol,
                strict.proxy_tol
            );
        }
        assert!(
            a.pairs.stats.operator_applications < b.pairs.stats.operator_applications,
            "the looser tolerance saves solves: {} against {}",
            a.pairs.stats.operator_applications,
            b.pairs.stats.operator_applications
        );
    }
}
