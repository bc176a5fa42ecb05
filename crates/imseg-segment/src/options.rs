//! The options a user gives (`imseg segment`'s flags, the Python bindings' keyword arguments),
//! checked and turned into [`SegmentConfig`] and [`BandConfig`] in one place, so that every
//! front end means the same by the same option and refuses the same values with the same
//! message.
//!
//! Messages name options by their command-line spelling (`--proxy-tol`); front ends with
//! other spellings translate the names, not the rules.

use imseg_decimate::Decimator;
use imseg_laplacian::MassKind;

use crate::embedding::EmbeddingKind;
use crate::gaps::GapRule;
use crate::pipeline::Method;
use crate::{BandConfig, KChoice, PipelineError, SegmentConfig};

/// The band options: `--band`, `--mass`, `--proxy`, `--proxy-threshold`, `--full`,
/// `--decimator`, `--proxy-tol`.
///
/// `Default` is [`BandConfig::default()`]: 40 eigenvalues, mixed-Voronoi mass, a 2000-vertex QEM
/// proxy above 3000 vertices, proxy tolerance `1e-7`.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct BandOptions {
    /// Number of eigenvalues in the band (at least 1).
    pub band: usize,
    /// Mass matrix.
    pub mass: MassKind,
    /// Vertex count of the proxy.
    pub proxy: usize,
    /// Meshes with more vertices than this are decimated to the proxy.
    pub proxy_threshold: usize,
    /// Solve on the mesh itself, never on a proxy.
    pub full: bool,
    /// Decimation backend.
    pub decimator: Decimator,
    /// Residual tolerance of the band's solve on a proxy, in (0, 1).
    pub proxy_tol: f64,
}

impl Default for BandOptions {
    fn default() -> Self {
        let c = BandConfig::default();
        Self {
            band: c.n_eigen,
            mass: c.mass,
            proxy: c.proxy_vertices,
            proxy_threshold: c.proxy_threshold,
            full: c.force_full,
            decimator: c.decimator,
            proxy_tol: c.proxy_tol,
        }
    }
}

impl BandOptions {
    /// The band configuration, checked: the band holds at least one eigenvalue and the proxy
    /// tolerance lies in (0, 1). Whether the proxy can hold the band depends on the mesh:
    /// [`check_proxy`].
    ///
    /// # Errors
    /// [`PipelineError::InvalidOption`] naming the option.
    pub fn config(&self) -> Result<BandConfig, PipelineError> {
        if self.band == 0 {
            return Err(invalid("--band must be at least 1"));
        }
        if !(self.proxy_tol.is_finite() && self.proxy_tol > 0.0 && self.proxy_tol < 1.0) {
            return Err(invalid(format!(
                "--proxy-tol must be in (0, 1), not {}",
                self.proxy_tol
            )));
        }
        Ok(BandConfig {
            n_eigen: self.band,
            mass: self.mass,
            proxy_vertices: self.proxy,
            proxy_threshold: self.proxy_threshold,
            force_full: self.full,
            decimator: self.decimator,
            proxy_tol: self.proxy_tol,
            ..BandConfig::default()
        })
    }
}

/// How the eigenvectors become segments: `--method`, `--paper`, `--prolongated-band`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct MethodOptions {
    /// The method (`parts` by default).
    pub method: Method,
    /// Reproduce the paper exactly: k-means on the first k eigenvectors, no snapping, no
    /// merging, no island merging (implies [`Method::KMeans`]).
    pub paper: bool,
    /// With [`Method::Parts`]: embed with the prolongated proxy band alone.
    pub prolongated_band: bool,
}

impl MethodOptions {
    /// Sets the method fields of `c`: `paper` implies k-means and turns island merging off.
    ///
    /// # Errors
    /// [`PipelineError::InvalidOption`] for `prolongated_band` with k-means.
    pub fn apply(&self, c: &mut SegmentConfig) -> Result<(), PipelineError> {
        c.method = if self.paper {
            Method::KMeans
        } else {
            self.method
        };
        if self.prolongated_band && c.method != Method::Parts {
            return Err(invalid("--prolongated-band needs --method parts"));
        }
        c.merge_islands = !self.paper;
        c.prolongated_band = self.prolongated_band;
        Ok(())
    }
}

/// Every option of `imseg segment` that shapes the segmentation.
///
/// `Default` is `imseg segment`'s defaults, the same as [`SegmentConfig::default()`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SegmentOptions {
    /// The band.
    pub band: BandOptions,
    /// `-k`: a number of segments or automatic.
    pub k: KChoice,
    /// The method.
    pub method: MethodOptions,
    /// `--hierarchy`: segment at every gap candidate.
    pub hierarchy: bool,
    /// `--gap-rule`: the ranking of gap candidates. [`GapRule::Relative`] also narrows
    /// automatic k to [3, 20], as the Python peer does.
    pub gap_rule: GapRule,
    /// `--embedding`.
    pub embedding: EmbeddingKind,
    /// `--tol`: residual tolerance of the full-resolution refinement (positive).
    pub tol: f64,
}

impl Default for SegmentOptions {
    fn default() -> Self {
        let c = SegmentConfig::default();
        Self {
            band: BandOptions::default(),
            k: c.k,
            method: MethodOptions::default(),
            hierarchy: c.hierarchy,
            gap_rule: c.gap_rule,
            embedding: c.embedding,
            tol: c.refine.tol,
        }
    }
}

impl SegmentOptions {
    /// The configuration of [`crate::segment`], checked.
    ///
    /// # Errors
    /// [`PipelineError::InvalidOption`] naming the option: a band of 0, a proxy tolerance
    /// outside (0, 1), `k = 0`, a tolerance that is not positive, `prolongated_band` with
    /// k-means.
    pub fn config(&self) -> Result<SegmentConfig, PipelineError> {
        let mut c = SegmentConfig {
            band: self.band.config()?,
            ..SegmentConfig::default()
        };
        if self.k == KChoice::Fixed(0) {
            return Err(invalid(k_message("0")));
        }
        c.k = self.k;
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return Err(invalid(format!("--tol must be positive, not {}", self.tol)));
        }
        c.gap_rule = self.gap_rule;
        if self.gap_rule == GapRule::Relative {
            c.k_range = (3, 20);
        }
        c.embedding = self.embedding;
        c.hierarchy = self.hierarchy;
        self.method.apply(&mut c)?;
        c.refine.tol = self.tol;
        Ok(c)
    }
}

impl std::str::FromStr for KChoice {
    type Err = PipelineError;

    /// `auto` or a positive number.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "auto" => Ok(KChoice::Auto),
            s => match s.parse::<usize>() {
                Ok(k) if k >= 1 => Ok(KChoice::Fixed(k)),
                _ => Err(invalid(k_message(s))),
            },
        }
    }
}

fn k_message(s: &str) -> String {
    format!("-k takes `auto` or a positive number, not `{s}`")
}

/// Checks that the proxy can hold the band (a proxy smaller than the band would silently
/// shorten it) when a mesh of `n_vertices` is actually solved on a proxy: not with `--full`,
/// not for meshes at or below the proxy threshold.
///
/// # Errors
/// [`PipelineError::InvalidOption`] naming `--proxy`.
pub fn check_proxy(c: &BandConfig, n_vertices: usize) -> Result<(), PipelineError> {
    let need = c.n_eigen.max(4);
    if c.uses_proxy(n_vertices) && c.proxy_vertices < need {
        return Err(invalid(format!(
            "--proxy {} cannot hold a band of {} eigenvalues (use at least {})",
            c.proxy_vertices, c.n_eigen, need
        )));
    }
    Ok(())
}

fn invalid(message: impl Into<String>) -> PipelineError {
    PipelineError::InvalidOption(message.into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_library_defaults() {
        assert_eq!(
            BandOptions::default().config().expect("valid"),
            BandConfig::default()
        );
        assert_eq!(
            SegmentOptions::default().config().expect("valid"),
            SegmentConfig::default()
        );
    }

    #[test]
    fn the_proxy_is_checked_only_when_it_is_used() {
        let mut o = BandOptions {
            band: 5000,
            ..BandOptions::default()
        };
        let config = o.config().expect("valid without a mesh");
        assert!(check_proxy(&config, 100).is_ok(), "below the threshold");
        assert!(check_proxy(&config, 10_000).is_err(), "decimated to 2000");
        o.full = true;
        let config = o.config().expect("valid");
        assert!(check_proxy(&config, 10_000).is_ok(), "full never decimates");
    }

    #[test]
    fn bad_values_are_refused_with_the_option_named() {
        let message = |o: &SegmentOptions| o.config().expect_err("refused").to_string();
        let mut o = SegmentOptions::default();
        o.band.band = 0;
        assert_eq!(message(&o), "--band must be at least 1");
        let mut o = SegmentOptions::default();
        o.band.proxy_tol = 2.0;
        assert_eq!(message(&o), "--proxy-tol must be in (0, 1), not 2");
        let o = SegmentOptions {
            tol: f64::NAN,
            ..SegmentOptions::default()
        };
        assert_eq!(message(&o), "--tol must be positive, not NaN");
        let o = SegmentOptions {
            k: KChoice::Fixed(0),
            ..SegmentOptions::default()
        };
        assert_eq!(message(&o), "-k takes `auto` or a positive number, not `0`");
        let mut o = SegmentOptions::default();
        o.method.method = Method::KMeans;
        o.method.prolongated_band = true;
        assert_eq!(message(&o), "--prolongated-band needs --method parts");
        assert!("-3".parse::<KChoice>().is_err());
        assert_eq!("auto".parse::<KChoice>().ok(), Some(KChoice::Auto));
        assert_eq!("7".parse::<KChoice>().ok(), Some(KChoice::Fixed(7)));
    }

    #[test]
    fn paper_means_kmeans_without_island_merging_and_relative_narrows_k() {
        let mut o = SegmentOptions {
            gap_rule: GapRule::Relative,
            ..SegmentOptions::default()
        };
        o.method.paper = true;
        let c = o.config().expect("valid");
        assert_eq!(c.method, Method::KMeans);
        assert!(!c.merge_islands);
        assert_eq!(c.k_range, (3, 20));
    }
}
