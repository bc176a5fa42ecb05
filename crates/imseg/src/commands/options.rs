//! Translating command-line options into the library's configuration structs.

use imseg_segment::BandConfig;
use imseg_segment::embedding::EmbeddingKind;
use imseg_segment::gaps::GapRule;
use imseg_segment::options::{MethodOptions, SegmentOptions};
use imseg_segment::pipeline::Method;

use crate::cli::{BandBase, BandOptions, MethodArgs, SegmentationArgs};
use crate::failure::{Classify, CmdResult, input};

/// The library's band options of the flags every band command shares, `--decimator meshopt`
/// refused (an input error, exit code 2) when this build lacks it; the proxy's flags are
/// [`band_options`]'.
pub fn base_options(b: &BandBase) -> CmdResult<imseg_segment::options::BandOptions> {
    b.decimator
        .check_available()
        .input_err("--decimator meshopt")?;
    let mut o = imseg_segment::options::BandOptions::default();
    o.band = b.band;
    o.mass = b.mass;
    o.full = b.full;
    o.decimator = b.decimator;
    Ok(o)
}

/// The library's band options of the shared band flags (`--decimator meshopt` refused when
/// this build lacks it).
pub fn band_options(b: &BandOptions) -> CmdResult<imseg_segment::options::BandOptions> {
    let mut o = base_options(&b.base)?;
    o.proxy = b.proxy;
    o.proxy_threshold = b.proxy_threshold;
    o.proxy_tol = b.proxy_tol;
    Ok(o)
}
/// The band configuration of the shared band flags, checked by the library (the band holds at
/// least one eigenvalue). Whether the proxy can hold the band depends on the mesh:
/// [`check_proxy`].
pub fn band_config(b: &BandOptions) -> CmdResult<BandConfig> {
    band_options(b)?.config().map_err(input)
}

/// The library's segmentation options of the flags `segment` and `batch` share (k and the
/// hierarchy are the caller's).
pub fn segment_options(
    band: &BandOptions,
    method: &MethodArgs,
    seg: &SegmentationArgs,
) -> CmdResult<SegmentOptions> {
    let mut o = SegmentOptions::default();
    o.band = band_options(band)?;
    o.method = method_options(method);
    o.gap_rule = seg.gap_rule;
    o.embedding = seg.embedding;
    o.tol = seg.tol;
    Ok(o)
}

/// The segmentation flags as they would be typed, for batch settings: only those away from
/// their defaults, so that the settings of a default run stay what they were.
#[must_use]
pub fn segmentation_flags(seg: &SegmentationArgs) -> String {
    let mut out = String::new();
    if seg.gap_rule != GapRule::DEFAULT
        && let Some(name) = seg.gap_rule.name()
    {
        out.push_str(&format!(" --gap-rule {name}"));
    }
    if seg.embedding == EmbeddingKind::Scaled {
        out.push_str(" --embedding scaled");
    }
    if seg.tol != SegmentOptions::default().tol {
        out.push_str(&format!(" --tol {:e}", seg.tol));
    }
    out
}

/// The library's method options of the method flags.
pub fn method_options(m: &MethodArgs) -> MethodOptions {
    let mut o = MethodOptions::default();
    o.method = m.method;
    o.paper = m.paper;
    o.prolongated_band = m.prolongated_band;
    o
}

/// The method flags as they would be typed, for batch settings.
#[must_use]
pub fn method_flags(m: &MethodArgs) -> String {
    let mut out = String::new();
    if m.paper {
        out.push_str(" --paper");
    } else if m.method == Method::KMeans {
        out.push_str(" --method kmeans");
    }
    if m.prolongated_band {
        out.push_str(" --prolongated-band");
    }
    out
}

/// Checks that the proxy can hold the band when a mesh of `n_vertices` is solved on a proxy
/// (`imseg_segment::options::check_proxy`).
pub fn check_proxy(c: &BandConfig, n_vertices: usize) -> CmdResult {
    imseg_segment::options::check_proxy(c, n_vertices).map_err(input)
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
