//! Hostile input at the pipeline: the shared table's cases that read and clean but whose
//! options the pipeline refuses (`imseg_tests::hostile`, one test per concern), then meshes
//! that are valid but hard: disconnected, smaller than the proxy, full of slivers, a fan. The
//! command line's side of the same cases is in `crates/imseg/tests/it/hostile.rs`.

use std::path::Path;

use imseg_halfedge::io::{Format, read};
use imseg_halfedge::{CleanConfig, HalfedgeMesh, ManifoldMesh, TriangleSoup, clean, generators};
use imseg_segment::{BandConfig, KChoice, PipelineError, SegmentConfig, compute_band, segment};
use imseg_tests::hostile::{self, Case, fan, three_spheres};

fn small_config(k: KChoice) -> SegmentConfig {
    let mut c = SegmentConfig::default();
    c.band.n_eigen = 10;
    c.k = k;
    c
}

/// One case of the table at this layer: its file reads and cleans, and `segment` with its `k`
/// and band refuses the options as an input error whose message holds the fragments.
fn check(case: &Case) {
    let bytes = case.bytes.as_ref().expect("a file");
    let format = Format::from_path(Path::new(case.file)).expect("a mesh file");
    let soup = read(&bytes[..], format).unwrap();
    let mesh = clean(&soup, &CleanConfig::default()).unwrap().mesh;
    let mut config = small_config(KChoice::Fixed(case.k));
    config.band.n_eigen = case.band;
    let e = segment(&mesh, &config).expect_err(case.file);
    assert!(e.is_input_error(), "{}: {e}", case.file);
    assert!(
        matches!(e, PipelineError::InvalidOption(_)),
        "{}: {e:?}",
        case.file
    );
    for f in case.message {
        assert!(e.to_string().contains(f), "{}: {e} lacks {f:?}", case.file);
    }
}

imseg_tests::hostile_tests! {
    check, hostile::concerns(true);
    fewer_vertices_than_k,
    k_larger_than_the_band,
}

#[test]
fn three_disconnected_components() {
    let soup = three_spheres();
    let c = clean(&soup, &CleanConfig::default()).unwrap();
    let mesh = HalfedgeMesh::from_triangles(c.mesh.n_vertices(), c.mesh.triangles()).unwrap();
    assert_eq!(mesh.components().n, 3);
    let per_sphere = generators::icosphere(2).triangles.len();
    for k in [KChoice::Fixed(3), KChoice::Fixed(5), KChoice::Auto] {
        let s = segment(&c.mesh, &small_config(k)).unwrap();
        // Three components: three zero eigenvalues.
        assert_eq!(s.n_zero_eigenvalues, 3, "{k:?}");
        let labels = &s.levels[0].face_labels;
        assert_eq!(labels.len(), c.mesh.triangles().len());
        let mut owner: Vec<Option<usize>> = vec![None; s.levels[0].n_segments];
        for (f, &l) in labels.iter().enumerate() {
            let component = f / per_sphere;
            let o = owner[l as usize].get_or_insert(component);
            assert_eq!(*o, component, "{k:?}: label {l} spans two components");
        }
        for component in 0..3 {
            assert!(
                owner.contains(&Some(component)),
                "{k:?}: component {component} has no segment"
            );
        }
    }
}

#[test]
fn proxy_larger_than_the_mesh() {
    // 642 vertices, threshold below it, proxy above it: no decimation, the band is solved on
    // the mesh itself.
    let soup = generators::icosphere(3);
    let mut config = BandConfig::default();
    config.n_eigen = 8;
    config.proxy_threshold = 100;
    config.proxy_vertices = 1_000_000;
    assert!(!config.uses_proxy(soup.n_vertices()));
    let band = compute_band(&ManifoldMesh::try_from(soup.clone()).unwrap(), &config).unwrap();
    assert!(band.proxy.is_none());
    assert_eq!(band.solved_vertices, soup.n_vertices());
    assert_eq!(band.eigenvalues().len(), 8);
}

/// The band of `soup` is finite, sorted and converged with a zero first eigenvalue, or a
/// named error that says which stage.
fn assert_band_finite_or_named(soup: &TriangleSoup, config: &BandConfig, what: &str) {
    let c = clean(soup, &CleanConfig::default()).unwrap();
    match compute_band(&c.mesh, config) {
        Ok(band) => {
            let values = band.eigenvalues();
            assert_eq!(values.len(), config.n_eigen, "{what}");
            assert!(
                values
                    .iter()
                    .chain(&band.pairs.residuals)
                    .all(|x| x.is_finite()),
                "{what}: {values:?}"
            );
            assert!(
                values.windows(2).all(|w| w[0] <= w[1]),
                "{what}: {values:?}"
            );
            assert!(
                band.pairs
                    .residuals
                    .iter()
                    .all(|&r| r <= config.accept_residual),
                "{what}: residuals {:?}",
                band.pairs.residuals
            );
            // Lowest eigenvalue of a connected mesh: 0 (the constants), up to round-off.
            assert!(
                values[0].abs() < 1e-6 * values[values.len() - 1].max(1.0),
                "{what}: {values:?}"
            );
        }
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.contains("mesh") || message.contains("decimation"),
                "{what}: {message}"
            );
        }
    }
}

#[test]
fn a_mesh_full_of_slivers() {
    let soup = generators::sliver_grid(16, 1e-7);
    let c = clean(&soup, &CleanConfig::default()).unwrap();
    // The slivers are above the area tolerance: cleaning keeps them.
    assert_eq!(c.report.zero_area_faces, 0);
    let mut config = BandConfig::default();
    config.n_eigen = 12;
    assert_band_finite_or_named(&soup, &config, "slivers");
}

#[test]
fn a_fan_of_ten_thousand_triangles() {
    let soup = fan(10_000);
    let mut config = BandConfig::default();
    config.n_eigen = 12;
    // Above the 3000-vertex threshold: decimated to the proxy first, as the CLI does.
    assert!(config.uses_proxy(soup.n_vertices()));
    assert_band_finite_or_named(&soup, &config, "fan (proxy)");
    config.force_full = true;
    assert_band_finite_or_named(&soup, &config, "fan (full)");
}
