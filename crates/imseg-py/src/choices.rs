//! Keyword values as the library's types: the command line's value names (`"parts"`,
//! `"voronoi"`, …) parsed once, refused with a `ValueError` that lists the choices; and the
//! library's defaults under the Python names, for the signature check in the tests.

use imseg_decimate::Decimator;
use imseg_halfedge::{CleanConfig, NonManifoldPolicy};
use imseg_laplacian::MassKind;
use imseg_segment::KChoice;
use imseg_segment::band::Operator;
use imseg_segment::embedding::EmbeddingKind;
use imseg_segment::gaps::GapRule;
use imseg_segment::options::SegmentOptions;
use imseg_segment::pipeline::Method;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyInt, PyString};

use crate::errors::Failure;

/// One of `table`'s names.
fn choice<T: Copy>(obj: &Bound<'_, PyAny>, name: &str, table: &[(&str, T)]) -> PyResult<T> {
    let names = || {
        table
            .iter()
            .map(|(n, _)| format!("'{n}'"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let text: String = obj
        .cast::<PyString>()
        .map_err(|_| {
            PyValueError::new_err(format!("{name} must be one of {}, not {obj}", names()))
        })?
        .extract()?;
    table
        .iter()
        .find(|(n, _)| *n == text)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            PyValueError::new_err(format!("{name} must be one of {}, not '{text}'", names()))
        })
}

/// A choice's values by their library names (the command line's).
fn named<T: Copy, const N: usize>(
    all: [T; N],
    name: fn(T) -> &'static str,
) -> [(&'static str, T); N] {
    all.map(|v| (name(v), v))
}

/// The gap rules by their command-line names; `"default"` is the library's default rule.
fn gap_rules() -> [(&'static str, GapRule); 3] {
    // Every rule of `NAMED` has a name.
    named(GapRule::NAMED, |r| r.name().unwrap_or("default"))
}

/// `method=`.
pub fn method(obj: &Bound<'_, PyAny>) -> PyResult<Method> {
    choice(obj, "method", &named(Method::ALL, Method::name))
}

/// `mass=`.
pub fn mass(obj: &Bound<'_, PyAny>) -> PyResult<MassKind> {
    choice(obj, "mass", &named(MassKind::ALL, MassKind::name))
}

/// `decimator=`, refused when this build lacks it (`"meshopt"` without the `meshopt`
/// feature).
pub fn decimator(obj: &Bound<'_, PyAny>) -> PyResult<Decimator> {
    let d = choice(obj, "decimator", &named(Decimator::ALL, Decimator::name))?;
    d.check_available()
        .map_err(|e| PyValueError::new_err(format!("decimator=\"meshopt\": {e}")))?;
    Ok(d)
}

/// `operator=`.
pub fn operator(obj: &Bound<'_, PyAny>) -> PyResult<Operator> {
    choice(obj, "operator", &named(Operator::ALL, Operator::name))
}

/// `embedding=`.
pub fn embedding(obj: &Bound<'_, PyAny>) -> PyResult<EmbeddingKind> {
    choice(
        obj,
        "embedding",
        &named(EmbeddingKind::ALL, EmbeddingKind::name),
    )
}

/// `gap_rule=`.
pub fn gap_rule(obj: &Bound<'_, PyAny>) -> PyResult<GapRule> {
    choice(obj, "gap_rule", &gap_rules())
}

/// `k=`: `"auto"` or a positive int, with the library's message otherwise.
pub fn k(obj: &Bound<'_, PyAny>) -> PyResult<KChoice> {
    let text = if obj.is_instance_of::<PyBool>() {
        obj.to_string()
    } else if obj.is_instance_of::<PyInt>() {
        obj.extract::<i128>()?.to_string()
    } else if let Ok(s) = obj.cast::<PyString>() {
        s.extract()?
    } else {
        obj.to_string()
    };
    text.parse::<KChoice>()
        .map_err(|e| PyErr::from(Failure::from(e)))
}

/// Cleaning as `weld` and `reject_non_manifold` ask (the command line's `--weld` and
/// `--reject-non-manifold`); the rest is the library's default.
pub fn clean_config(weld: bool, reject_non_manifold: bool) -> CleanConfig {
    let mut config = CleanConfig::default();
    config.weld_exact = weld;
    config.non_manifold = if reject_non_manifold {
        NonManifoldPolicy::Reject
    } else {
        NonManifoldPolicy::Split
    };
    config
}

/// The library's defaults of every keyword, by its Python name (what the signatures say;
/// the tests compare them).
#[pyfunction]
#[pyo3(name = "_defaults")]
pub fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let o = SegmentOptions::default();
    let clean = CleanConfig::default();
    let d = PyDict::new(py);
    d.set_item(
        "k",
        match o.k {
            KChoice::Auto => "auto".into_pyobject(py)?.into_any(),
            KChoice::Fixed(k) => k.into_pyobject(py)?.into_any(),
        },
    )?;
    d.set_item("method", o.method.method.name())?;
    d.set_item("paper", o.method.paper)?;
    d.set_item("prolongated_band", o.method.prolongated_band)?;
    d.set_item("hierarchy", o.hierarchy)?;
    d.set_item("band", o.band.band)?;
    d.set_item("mass", o.band.mass.name())?;
    d.set_item("proxy", o.band.proxy)?;
    d.set_item("proxy_threshold", o.band.proxy_threshold)?;
    d.set_item("full", o.band.full)?;
    d.set_item("decimator", o.band.decimator.name())?;
    d.set_item("proxy_tol", o.band.proxy_tol)?;
    d.set_item("gap_rule", o.gap_rule.name().unwrap_or("?"))?;
    d.set_item("embedding", o.embedding.name())?;
    d.set_item("tol", o.tol)?;
    d.set_item("weld", clean.weld_exact)?;
    d.set_item(
        "reject_non_manifold",
        clean.non_manifold == NonManifoldPolicy::Reject,
    )?;
    d.set_item("operator", Operator::default().name())?;
    d.set_item("component_split", true)?;
    Ok(d)
}
