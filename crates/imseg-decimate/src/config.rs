//! Options of [`crate::decimate`].

/// When to stop collapsing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Stop as soon as the mesh has at most this many vertices.
    Vertices(usize),
    /// Collapse while the next collapse's error stays at most this value, relative to the
    /// bounding-box diagonal of the input (e.g. `1e-3`). The error of a collapse is the
    /// quadric error `sqrt(Q(p) / W)`: the root-mean-square distance of the placed vertex to
    /// the planes of the original triangles it replaces, area weighted (`W` = their area).
    MaxError(f64),
}

/// Which simplifier performs the collapses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Decimator {
    /// This crate's Garland–Heckbert edge collapse with optimal placement, link condition,
    /// flip and quality checks.
    #[default]
    Qem,
    /// `meshopt::simplify` (meshoptimizer's edge collapse to existing vertices, f32
    /// positions). Only `target` is honoured; the other thresholds are meshoptimizer's own.
    /// Needs the crate's `meshopt` feature (on by default): without it the variant still
    /// exists, and decimating with it fails with [`crate::DecimateError::MeshoptUnavailable`].
    Meshopt,
}

impl Decimator {
    /// Every decimator, in the order the command line lists them.
    pub const ALL: [Decimator; 2] = [Decimator::Qem, Decimator::Meshopt];

    /// The decimator's name on the command line, in reports and in the Python bindings.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Decimator::Qem => "qem",
            Decimator::Meshopt => "meshopt",
        }
    }

    /// Whether this build can run the decimator: [`Decimator::Qem`] always,
    /// [`Decimator::Meshopt`] only with the `meshopt` feature.
    ///
    /// # Errors
    /// [`crate::DecimateError::MeshoptUnavailable`] for [`Decimator::Meshopt`] in a build
    /// without the `meshopt` feature.
    pub fn check_available(self) -> Result<(), crate::DecimateError> {
        match self {
            Decimator::Meshopt if !cfg!(feature = "meshopt") => {
                Err(crate::DecimateError::MeshoptUnavailable)
            }
            Decimator::Qem | Decimator::Meshopt => Ok(()),
        }
    }
}

/// `--decimator qem|meshopt` (the `clap` feature).
#[cfg(feature = "clap")]
impl clap::ValueEnum for Decimator {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self {
            Decimator::Qem => {
                "Our Garland–Heckbert quadric edge collapse with the link condition and quality \
                 checks"
            }
            Decimator::Meshopt => {
                "meshoptimizer's simplifier; the prolongation is built by the same projection \
                 (needs the `meshopt` cargo feature, on by default)"
            }
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

/// Options of [`crate::decimate`] and [`crate::decimate_levels`].
///
/// `Default`: `target = Vertices(2000)`, `boundary_weight = 10.0`,
/// `min_triangle_quality = 0.1`, `flip_threshold = 0.2`, `optimal_placement = true`,
/// `decimator = Qem`, `partition_min_vertices = 32_000`.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DecimateConfig {
    /// When to stop. [`crate::decimate_levels`] ignores it and uses its own vertex targets.
    pub target: Target,
    /// Weight of the constraint planes through boundary edges, perpendicular to their face,
    /// relative to the face quadrics. Each such plane is weighted `boundary_weight · |e|²`
    /// (same units as the area weights of the face quadrics), added to both endpoints.
    /// Larger keeps the boundary curve more faithfully. Must be finite and `>= 0`.
    pub boundary_weight: f64,
    /// A collapse is rejected when it makes a triangle whose quality
    /// `4√3 · area / Σ|e|²` (1 = equilateral, 0 = degenerate) is below this value *and*
    /// below that triangle's quality before the collapse (so already-poor input triangles
    /// do not freeze their neighbourhood). The coarse mesh feeds a cotangent Laplacian, which
    /// inherits the triangle quality. In `[0, 1)`; `0` disables the check.
    pub min_triangle_quality: f64,
    /// A collapse is rejected when a surviving triangle's unit normal `n'` after the collapse
    /// has `n' · n < flip_threshold` with its normal `n` before (`0` rejects only turns of
    /// more than 90°; the default `0.2` rejects turns of more than about 78°). In `[-1, 1)`.
    pub flip_threshold: f64,
    /// Place the merged vertex at the quadric minimizer (3×3 solve) when it is well
    /// conditioned and near the edge; otherwise (or when `false`) at the best of the two
    /// endpoints and the midpoint.
    pub optimal_placement: bool,
    /// Which simplifier to run.
    pub decimator: Decimator,
    /// QEM to a vertex target on meshes with at least this many vertices starts with a
    /// partitioned, parallel phase: `max(2, #V / 65,536)` parts along a Morton curve, each
    /// decimated on its own to an eighth (vertices on faces between parts stay locked), then
    /// the whole mesh continues to the target (see the crate README). It runs only when an
    /// eighth of the mesh is at least twice the target (the largest target, for levels). The
    /// result is a valid decimation with the same guarantees, deterministic on any thread
    /// count, but not collapse-for-collapse the single queue's. Default `32_000`: sixteen
    /// times the default target, the smallest mesh whose eighth is twice it (on two cores the
    /// phase was 1.4–1.6× faster than the single queue from 35k to 50k vertices, on one core as
    /// fast within the spread, see the crate README); `usize::MAX` disables it.
    pub partition_min_vertices: usize,
}

impl Default for DecimateConfig {
    fn default() -> Self {
        Self {
            target: Target::Vertices(2000),
            boundary_weight: 10.0,
            min_triangle_quality: 0.1,
            flip_threshold: 0.2,
            optimal_placement: true,
            decimator: Decimator::Qem,
            partition_min_vertices: 32_000,
        }
    }
}

impl DecimateConfig {
    /// The default options with another target.
    #[must_use]
    pub fn with_target(target: Target) -> Self {
        Self {
            target,
            ..Self::default()
        }
    }

    /// Checks the parameter ranges documented on the fields, and that this build has the
    /// decimator.
    pub(crate) fn validate(&self) -> Result<(), crate::DecimateError> {
        self.decimator.check_available()?;
        let bad = |what: String| Err(crate::DecimateError::InvalidInput(what));
        if !(self.boundary_weight.is_finite() && self.boundary_weight >= 0.0) {
            return bad(format!(
                "boundary_weight = {} must be finite and >= 0",
                self.boundary_weight
            ));
        }
        if !(0.0..1.0).contains(&self.min_triangle_quality) {
            return bad(format!(
                "min_triangle_quality = {} must be in [0, 1)",
                self.min_triangle_quality
            ));
        }
        if !(-1.0..1.0).contains(&self.flip_threshold) {
            return bad(format!(
                "flip_threshold = {} must be in [-1, 1)",
                self.flip_threshold
            ));
        }
        if let Target::MaxError(e) = self.target {
            if !(e.is_finite() && e >= 0.0) {
                return bad(format!("Target::MaxError({e}) must be finite and >= 0"));
            }
        }
        Ok(())
    }
}
