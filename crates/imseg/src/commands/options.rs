//! Translating command-line options into the library's configuration structs.

use imseg_decimate::Decimator;
use imseg_laplacian::MassKind;
use imseg_segment::band::Operator;
use imseg_segment::pipeline::Method;
use imseg_segment::{BandConfig, SegmentConfig};

use crate::cli::{BandOptions, DecimatorArg, MassArg, MethodArg, MethodArgs, OperatorArg};
use crate::failure::{Classify, CmdResult, input};

/// The mass kind a flag names.
pub fn mass(m: MassArg) -> MassKind {
    match m {
        MassArg::Voronoi => MassKind::Voronoi,
        MassArg::Barycentric => MassKind::Barycentric,
    }
}

/// The decimator a flag names, refused (an input error, exit code 2) when this build lacks it:
/// `meshopt` without the `meshopt` feature.
pub fn decimator(d: DecimatorArg) -> CmdResult<Decimator> {
    let decimator = match d {
        DecimatorArg::Qem => Decimator::Qem,
        DecimatorArg::Meshopt => Decimator::Meshopt,
    };
    decimator
        .check_available()
        .input_err("--decimator meshopt")?;
    Ok(decimator)
}

/// The operator a flag names.
pub fn operator(o: OperatorArg) -> Operator {
    match o {
        OperatorArg::Generalized => Operator::Generalized,
        OperatorArg::Paper => Operator::Paper,
        OperatorArg::Combinatorial => Operator::Combinatorial,
    }
}

/// The band configuration of the shared band flags, checked: the band holds at least one
/// eigenvalue. Whether the proxy can hold the band depends on the mesh: [`check_proxy`].
pub fn band_config(b: &BandOptions) -> CmdResult<BandConfig> {
    if b.band == 0 {
        return Err(input("--band must be at least 1"));
    }
    if !(b.proxy_tol.is_finite() && b.proxy_tol > 0.0 && b.proxy_tol < 1.0) {
        return Err(input(format!(
            "--proxy-tol must be in (0, 1), not {}",
            b.proxy_tol
        )));
    }
    let mut c = BandConfig::default();
    c.n_eigen = b.band;
    c.mass = mass(b.mass);
    c.proxy_vertices = b.proxy;
    c.proxy_threshold = b.proxy_threshold;
    c.force_full = b.full;
    c.decimator = decimator(b.decimator)?;
    c.proxy_tol = b.proxy_tol;
    Ok(c)
}

/// Applies the method flags to a segmentation configuration.
pub fn apply_method(m: &MethodArgs, c: &mut SegmentConfig) -> CmdResult {
    c.method = if m.paper || m.method == MethodArg::Kmeans {
        Method::KMeans
    } else {
        Method::Parts
    };
    if m.prolongated_band && c.method != Method::Parts {
        return Err(input("--prolongated-band needs --method parts"));
    }
    c.merge_islands = !m.paper;
    c.prolongated_band = m.prolongated_band;
    Ok(())
}

/// The method flags as they would be typed, for batch settings.
#[must_use]
pub fn method_flags(m: &MethodArgs) -> String {
    let mut out = String::new();
    if m.paper {
        out.push_str(" --paper");
    } else if m.method == MethodArg::Kmeans {
        out.push_str(" --method kmeans");
    }
    if m.prolongated_band {
        out.push_str(" --prolongated-band");
    }
    out
}

/// Checks that the proxy can hold the band (a proxy smaller than the band would silently
/// shorten it) when a mesh of `n_vertices` is actually solved on a proxy: not with `--full`,
/// not for meshes at or below the proxy threshold.
pub fn check_proxy(c: &BandConfig, n_vertices: usize) -> CmdResult {
    let need = c.n_eigen.max(4);
    if c.uses_proxy(n_vertices) && c.proxy_vertices < need {
        return Err(input(format!(
            "--proxy {} cannot hold a band of {} eigenvalues (use at least {})",
            c.proxy_vertices, c.n_eigen, need
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    /// The band flags alone, as every command that takes them parses them.
    #[derive(Parser)]
    struct Band {
        #[command(flatten)]
        band: BandOptions,
    }

    #[test]
    fn band_flags_default_to_the_library_defaults() {
        // The flags repeat the library's defaults as literals (for `--help`); this keeps the
        // two from drifting apart.
        let parsed = Band::try_parse_from(["imseg"]).expect("no flags parse");
        let config = band_config(&parsed.band).expect("the defaults are valid");
        assert_eq!(config, BandConfig::default());
    }

    #[test]
    fn the_proxy_is_checked_only_when_it_is_used() {
        let parsed = Band::try_parse_from(["imseg", "--band", "5000"]).expect("parses");
        let config = band_config(&parsed.band).expect("valid without a mesh");
        assert!(check_proxy(&config, 100).is_ok(), "below the threshold");
        assert!(check_proxy(&config, 10_000).is_err(), "decimated to 2000");
        let full = Band::try_parse_from(["imseg", "--band", "5000", "--full"]).expect("parses");
        let config = band_config(&full.band).expect("valid");
        assert!(
            check_proxy(&config, 10_000).is_ok(),
            "--full never decimates"
        );
    }
}
