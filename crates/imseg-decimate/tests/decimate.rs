//! Integration tests of `imseg-decimate`: prolongation identities, topology preservation,
//! targets that cannot be met, determinism, levels, the meshopt backend (with the `meshopt`
//! feature; without it, the error that replaces it) and PSB meshes.

use std::path::Path;

use imseg_decimate::{
    DecimateConfig, DecimateError, Decimation, Decimator, Target, decimate, decimate_levels,
    decimate_triangles, prolongation, representative_prolongation,
};
use imseg_halfedge::{CleanConfig, HalfedgeMesh, ManifoldMesh, TriangleSoup, clean, generators};
use sprs::CsMat;

/// Topological signature: (components, per-component genus, per-component boundary loops).
fn topology(n_vertices: usize, triangles: &[[u32; 3]]) -> (usize, Vec<Option<u32>>, Vec<usize>) {
    let mesh = HalfedgeMesh::from_triangles(n_vertices, triangles)
        .expect("decimated mesh must be a valid manifold");
    mesh.validate().expect("halfedge invariants");
    (
        mesh.components().n,
        mesh.genus(),
        mesh.boundary_loop_counts(),
    )
}

fn mesh_of(soup: &TriangleSoup) -> ManifoldMesh {
    ManifoldMesh::try_from(soup.clone()).expect("generator output is manifold")
}

/// `P x` for a dense vector.
fn apply(p: &CsMat<f64>, x: &[f64]) -> Vec<f64> {
    p.outer_iterator()
        .map(|row| row.iter().map(|(j, &w)| w * x[j]).sum())
        .collect()
}

/// The structural properties every prolongation must have.
fn assert_prolongation_shape(p: &CsMat<f64>, n_fine: usize, n_coarse: usize) {
    assert!(p.is_csr());
    assert_eq!(p.shape(), (n_fine, n_coarse));
    for (i, row) in p.outer_iterator().enumerate() {
        assert!(
            (1..=3).contains(&row.nnz()),
            "row {i} has {} non-zeros",
            row.nnz()
        );
        let mut s = 0.0;
        for (_, &w) in row.iter() {
            assert!(w >= 0.0, "row {i} has a negative weight {w}");
            s += w;
        }
        // Rows are normalized after the barycentric solve: only rounding separates s from 1.
        assert!((s - 1.0).abs() < 1e-12, "row {i} sums to {s}");
    }
}

/// Checks everything that must hold for any decimation of a manifold.
fn assert_consistent(fine: &TriangleSoup, d: &Decimation) {
    assert_eq!(d.report.n_vertices, d.positions.len());
    assert_eq!(d.report.n_faces, d.triangles.len());
    assert_eq!(d.representative.len(), fine.positions.len());
    assert!(
        d.representative
            .iter()
            .all(|&r| (r as usize) < d.positions.len())
    );
    assert_prolongation_shape(&d.prolongation, fine.positions.len(), d.positions.len());
    assert_eq!(
        topology(d.positions.len(), &d.triangles),
        topology(fine.positions.len(), &fine.triangles),
        "decimation changed the topology"
    );
}

fn vertices(n: usize) -> DecimateConfig {
    DecimateConfig::with_target(Target::Vertices(n))
}

#[test]
fn prolongation_reproduces_linear_functions_on_a_planar_grid() {
    let fine = generators::grid(30, 20, 3.0, 2.0, 0.3, 7);
    let d = decimate(&mesh_of(&fine), &vertices(80)).unwrap();
    assert!(d.report.target_reached, "{:?}", d.report);
    assert_consistent(&fine, &d);
    let f = |p: [f64; 3]| 2.0 * p[0] - 3.0 * p[1] + 0.5;
    let coarse: Vec<f64> = d.positions.iter().map(|&p| f(p)).collect();
    let lifted = apply(&d.prolongation, &coarse);
    for (i, (&got, &p)) in lifted.iter().zip(&fine.positions).enumerate() {
        // A planar fine vertex lies on a coarse triangle: barycentrics are exact up to rounding.
        assert!((got - f(p)).abs() < 1e-9, "vertex {i}: {got} vs {}", f(p));
    }
    // The planar grid stays planar: collapses on a plane cost nothing and move nothing off it.
    assert!(d.positions.iter().all(|p| p[2].abs() < 1e-12));
    assert!(d.report.max_error_relative < 1e-12);
}

#[test]
fn grid_keeps_its_single_boundary_loop_and_corners() {
    let fine = generators::grid(25, 25, 1.0, 1.0, 0.2, 3);
    let d = decimate(&mesh_of(&fine), &vertices(40)).unwrap();
    assert_consistent(&fine, &d);
    let (_, genus, loops) = topology(d.positions.len(), &d.triangles);
    assert_eq!((genus, loops), (vec![Some(0)], vec![1]));
    // The boundary constraint planes pin the four corners (any motion off them costs).
    let (lo, hi) = (0.0 - 1e-12, 1.0 + 1e-12);
    for corner in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]] {
        assert!(
            d.positions
                .iter()
                .any(|p| (p[0] - corner[0]).abs() < 1e-9 && (p[1] - corner[1]).abs() < 1e-9),
            "corner {corner:?} lost"
        );
    }
    assert!(
        d.positions
            .iter()
            .all(|p| (lo..=hi).contains(&p[0]) && (lo..=hi).contains(&p[1]))
    );
}

#[test]
fn sphere_prolongation_lands_near_the_fine_surface() {
    let fine = generators::icosphere(4);
    let d = decimate(&mesh_of(&fine), &vertices(400)).unwrap();
    assert!(d.report.target_reached);
    assert_eq!(d.report.n_vertices, 400);
    assert_consistent(&fine, &d);
    let diag = 2.0 * 3f64.sqrt();
    let mut max_d = 0.0f64;
    for k in 0..3 {
        let xc: Vec<f64> = d.positions.iter().map(|p| p[k]).collect();
        let lifted = apply(&d.prolongation, &xc);
        for (i, p) in fine.positions.iter().enumerate() {
            max_d = max_d.max((lifted[i] - p[k]).abs());
        }
    }
    // The image of every fine vertex is its projection on the coarse surface; the report
    // carries that distance, and on a unit sphere at 400 vertices (edges ≈ 0.19) the chord
    // sag is about e²/8 ≈ 0.005 of the radius.
    let reported = d.report.max_projection_distance_relative * diag;
    assert!(max_d <= reported + 1e-12, "{max_d} > reported {reported}");
    assert!(reported < 0.01, "projection distance {reported}");
    // The quadric error measures the new vertices against the original planes; the surface
    // between the vertices sags further (chords), by about 2x on a sphere. Both are bounded by
    // the same decimation scale.
    let err = d.report.max_error_relative * diag;
    assert!(err > 0.0 && err < 0.02, "quadric error {err}");
    assert!(
        reported <= 3.0 * err,
        "projection {reported} vs quadric error {err}"
    );
    // Coarse vertices stay near the sphere.
    for p in &d.positions {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!((r - 1.0).abs() < 0.01, "coarse vertex at radius {r}");
    }
}

#[test]
fn torus_stays_genus_one() {
    let fine = generators::torus(1.0, 0.35, 48, 20);
    let d = decimate(&mesh_of(&fine), &vertices(120)).unwrap();
    assert!(d.report.target_reached);
    assert_consistent(&fine, &d);
    assert_eq!(topology(d.positions.len(), &d.triangles).1, vec![Some(1)]);
    // Pushing further stops at a small torus, reported as not reached, still genus 1.
    let tiny = decimate(&mesh_of(&fine), &vertices(3)).unwrap();
    assert!(!tiny.report.target_reached);
    assert!(
        tiny.report.n_vertices >= 7,
        "a torus needs at least 7 vertices"
    );
    assert_consistent(&fine, &tiny);
}

#[test]
fn tetrahedron_cannot_be_decimated() {
    let fine = generators::tetrahedron();
    let d = decimate(&mesh_of(&fine), &vertices(1)).unwrap();
    assert!(!d.report.target_reached);
    assert_eq!(
        (d.report.n_vertices, d.report.n_faces, d.report.collapses),
        (4, 4, 0)
    );
    assert!(d.report.rejected_link > 0);
    assert_eq!(d.positions, fine.positions);
    assert_eq!(d.triangles, fine.triangles);
    assert_consistent(&fine, &d);
    // P is the identity.
    for (i, row) in d.prolongation.outer_iterator().enumerate() {
        assert_eq!(row.nnz(), 1);
        assert_eq!(row.get(i), Some(&1.0));
    }
}

#[test]
fn cube_and_sphere_stop_at_a_tetrahedron() {
    for fine in [generators::cube(), generators::icosphere(2)] {
        let mut config = vertices(0);
        config.min_triangle_quality = 0.0;
        config.flip_threshold = -0.999;
        let d = decimate(&mesh_of(&fine), &config).unwrap();
        assert!(!d.report.target_reached);
        assert_eq!((d.report.n_vertices, d.report.n_faces), (4, 4));
        assert_consistent(&fine, &d);
    }
}

#[test]
fn two_components_both_survive() {
    let a = generators::icosphere(3);
    let b = generators::torus(1.0, 0.3, 30, 12);
    let offset = a.positions.len() as u32;
    let mut soup = a.clone();
    soup.positions
        .extend(b.positions.iter().map(|p| [p[0] + 5.0, p[1], p[2]]));
    soup.triangles
        .extend(b.triangles.iter().map(|t| t.map(|v| v + offset)));
    let d = decimate(&mesh_of(&soup), &vertices(150)).unwrap();
    assert_consistent(&soup, &d);
    let (n, genus, _) = topology(d.positions.len(), &d.triangles);
    assert_eq!((n, genus), (2, vec![Some(0), Some(1)]));
}

#[test]
fn decimation_is_deterministic_across_runs_and_thread_counts() {
    let fine = generators::torus(1.0, 0.4, 40, 24);
    let mesh = mesh_of(&fine);
    let run = || decimate(&mesh, &vertices(200)).unwrap();
    let a = run();
    let b = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    let c = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(run);
    for other in [&b, &c] {
        assert_eq!(a.positions, other.positions);
        assert_eq!(a.triangles, other.triangles);
        assert_eq!(a.representative, other.representative);
        assert_eq!(a.prolongation, other.prolongation);
        assert_eq!(a.report, other.report);
    }
}

#[test]
fn levels_are_one_collapse_sequence() {
    let fine = generators::icosphere(4);
    let mesh = mesh_of(&fine);
    let targets = [2000, 1200, 600, 300];
    let levels = decimate_levels(&mesh, &targets, &DecimateConfig::default()).unwrap();
    assert_eq!(levels.len(), targets.len());
    for (d, &t) in levels.iter().zip(&targets) {
        assert!(d.report.target_reached);
        assert_eq!(d.report.n_vertices, t);
        assert_consistent(&fine, d);
    }
    for w in levels.windows(2) {
        assert!(w[1].report.collapses > w[0].report.collapses);
    }
    // The last level is exactly what a single run to the same target gives.
    let single = decimate(&mesh, &vertices(300)).unwrap();
    assert_eq!(single.positions, levels[3].positions);
    assert_eq!(single.triangles, levels[3].triangles);
    assert_eq!(single.prolongation, levels[3].prolongation);
    // Bad target lists are rejected.
    for bad in [&[][..], &[300, 600][..], &[500, 500][..]] {
        assert!(matches!(
            decimate_levels(&mesh, bad, &DecimateConfig::default()),
            Err(DecimateError::InvalidInput(_))
        ));
    }
}

#[test]
fn levels_above_the_input_size_are_the_input() {
    let fine = generators::icosphere(1);
    let levels = decimate_levels(&mesh_of(&fine), &[1000, 30], &DecimateConfig::default()).unwrap();
    assert_eq!(levels[0].positions, fine.positions);
    assert_eq!(levels[0].report.collapses, 0);
    assert_eq!(levels[1].report.n_vertices, 30);
}

#[test]
fn error_target_bounds_the_reported_error() {
    let fine = generators::icosphere(4);
    let mesh = mesh_of(&fine);
    let loose = decimate(&mesh, &DecimateConfig::with_target(Target::MaxError(2e-3))).unwrap();
    let tight = decimate(&mesh, &DecimateConfig::with_target(Target::MaxError(5e-4))).unwrap();
    for d in [&loose, &tight] {
        assert!(d.report.target_reached);
        assert_consistent(&fine, d);
    }
    assert!(loose.report.max_error_relative <= 2e-3);
    assert!(tight.report.max_error_relative <= 5e-4);
    assert!(loose.report.n_vertices < tight.report.n_vertices);
    assert!(tight.report.n_vertices < fine.positions.len());
}

#[cfg(feature = "meshopt")]
#[test]
fn meshopt_backend_keeps_a_subset_of_the_vertices() {
    let fine = generators::icosphere(4);
    let mut config = vertices(500);
    config.decimator = Decimator::Meshopt;
    let d = decimate(&mesh_of(&fine), &config).unwrap();
    assert_eq!(d.report.decimator, Decimator::Meshopt);
    assert!(
        d.report.n_vertices <= 600 && d.report.n_vertices >= 400,
        "{:?}",
        d.report
    );
    assert_consistent(&fine, &d);
    // Survivors are input vertices, mapped exactly by P.
    let mut survivors = 0;
    for (i, p) in fine.positions.iter().enumerate() {
        let r = d.representative[i] as usize;
        if d.positions[r] == *p {
            survivors += 1;
            let row = d.prolongation.outer_view(i).unwrap();
            assert_eq!((row.nnz(), row.get(r)), (1, Some(&1.0)));
        }
    }
    assert_eq!(survivors, d.report.n_vertices);
    assert!(d.report.max_error_relative > 0.0 && d.report.max_error_relative < 0.01);
}

#[cfg(feature = "meshopt")]
#[test]
fn meshopt_backend_locks_a_grid_border() {
    let fine = generators::grid(20, 20, 1.0, 1.0, 0.2, 5);
    let mut config = vertices(100);
    config.decimator = Decimator::Meshopt;
    let d = decimate(&mesh_of(&fine), &config).unwrap();
    assert_consistent(&fine, &d);
    let f = |p: [f64; 3]| p[0] - 0.25 * p[1];
    let lifted = apply(
        &d.prolongation,
        &d.positions.iter().map(|&p| f(p)).collect::<Vec<_>>(),
    );
    for (got, &p) in lifted.iter().zip(&fine.positions) {
        assert!((got - f(p)).abs() < 1e-9);
    }
}

#[test]
fn meshopt_is_available_exactly_with_the_feature() {
    assert_eq!(Decimator::Qem.check_available(), Ok(()));
    let expected = if cfg!(feature = "meshopt") {
        Ok(())
    } else {
        Err(DecimateError::MeshoptUnavailable)
    };
    assert_eq!(Decimator::Meshopt.check_available(), expected);
}

/// Without the `meshopt` feature, asking for that backend is an error (named in its message),
/// before the mesh is looked at, from every entry point; QEM still works.
#[cfg(not(feature = "meshopt"))]
#[test]
fn meshopt_without_the_feature_is_an_error_not_a_panic() {
    let fine = generators::icosphere(2);
    let mut config = vertices(50);
    config.decimator = Decimator::Meshopt;
    let err = decimate(&mesh_of(&fine), &config).unwrap_err();
    assert_eq!(err, DecimateError::MeshoptUnavailable);
    assert!(
        err.to_string()
            .contains("built without the `meshopt` feature"),
        "{err}"
    );
    assert_eq!(
        decimate_triangles(&[], &[], &config).unwrap_err(),
        DecimateError::MeshoptUnavailable
    );
    assert_eq!(
        decimate_levels(&mesh_of(&fine), &[80, 40], &config).unwrap_err(),
        DecimateError::MeshoptUnavailable
    );
    config.decimator = Decimator::Qem;
    assert!(decimate(&mesh_of(&fine), &config).is_ok());
}

#[test]
fn public_prolongation_matches_the_decimation_and_the_representative_map_is_coarser() {
    let fine = generators::icosphere(3);
    let d = decimate(&mesh_of(&fine), &vertices(100)).unwrap();
    let p = prolongation(
        &fine.positions,
        &d.positions,
        &d.triangles,
        &d.representative,
    );
    assert_eq!(p, d.prolongation);
    let r = representative_prolongation(&d.representative, d.positions.len());
    assert_eq!(r.nnz(), fine.positions.len());
    // Piecewise-constant transfer of the coordinates is farther from the fine positions than
    // the barycentric one.
    let err = |m: &CsMat<f64>| {
        (0..3)
            .map(|k| {
                let lifted = apply(m, &d.positions.iter().map(|q| q[k]).collect::<Vec<_>>());
                lifted
                    .iter()
                    .zip(&fine.positions)
                    .map(|(a, q)| (a - q[k]).powi(2))
                    .sum::<f64>()
            })
            .sum::<f64>()
    };
    assert!(err(&p) < 0.25 * err(&r), "{} vs {}", err(&p), err(&r));
}

#[test]
fn bad_input_is_reported() {
    let cfg = DecimateConfig::default();
    assert!(matches!(
        decimate_triangles(&[], &[], &cfg),
        Err(DecimateError::EmptyMesh { .. })
    ));
    let fine = generators::tetrahedron();
    let mut t = fine.triangles.clone();
    t[0].swap(1, 2);
    assert!(matches!(
        decimate_triangles(&t, &fine.positions, &cfg),
        Err(DecimateError::NonManifoldEdge { .. })
    ));
    let mut p = fine.positions.clone();
    p[2][1] = f64::NAN;
    assert!(matches!(
        decimate_triangles(&fine.triangles, &p, &cfg),
        Err(DecimateError::NonFinitePosition { .. })
    ));
    let mut bad = cfg.clone();
    bad.min_triangle_quality = 1.5;
    assert!(matches!(
        decimate_triangles(&fine.triangles, &fine.positions, &bad),
        Err(DecimateError::InvalidInput(_))
    ));
    // Positions that do not cover the triangles' indices (the validated mesh cannot be built
    // so; the slice entry point refuses them).
    let short = decimate_triangles(&fine.triangles, &fine.positions[..3], &cfg);
    assert!(short.is_err(), "{short:?}");
}

#[test]
fn psb_dev_meshes_decimate_to_2000_with_their_topology() {
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/psb_dev/off"
    ));
    let Ok(entries) = std::fs::read_dir(dir) else {
        eprintln!("skipping: PSB dev meshes not found at {}", dir.display());
        return;
    };
    let mut paths: Vec<_> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.retain(|p| p.extension().is_some_and(|x| x == "off"));
    paths.sort();
    for path in &paths {
        let soup = imseg_halfedge::io::read_path(path).expect("PSB OFF reads");
        let fine = clean(&soup, &CleanConfig::default())
            .expect("PSB mesh cleans")
            .mesh
            .into_soup();
        let d = decimate(&mesh_of(&fine), &vertices(2000)).unwrap();
        if fine.positions.len() > 2000 {
            assert!(
                d.report.target_reached,
                "{}: {:?}",
                path.display(),
                d.report
            );
            assert_eq!(d.report.n_vertices, 2000);
        }
        assert_consistent(&fine, &d);
        assert!(
            d.report.max_projection_distance_relative < 0.02,
            "{}: {:?}",
            path.display(),
            d.report
        );
    }
}

/// Every fine vertex stays near the coarse vertex it was merged into: within two of the
/// longest coarse edges, a small fraction of the mesh (a wrong representative map sends
/// vertices across it).
fn assert_representatives_nearby(fine: &TriangleSoup, d: &Decimation) {
    let dist = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let longest = d
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .map(|(a, b)| dist(d.positions[a as usize], d.positions[b as usize]))
        .fold(0.0f64, f64::max);
    for (v, &r) in d.representative.iter().enumerate() {
        let e = dist(fine.positions[v], d.positions[r as usize]);
        assert!(
            e <= 2.0 * longest,
            "vertex {v}: {e} from its representative (longest edge {longest})"
        );
    }
    assert_eq!(d.report.n_projection_fallbacks, 0);
}

/// The partitioned first phase forced on (it is off below 32k vertices by default).
fn partitioned(n: usize) -> DecimateConfig {
    let mut c = vertices(n);
    c.partition_min_vertices = 0;
    c
}

#[test]
fn partitioned_phase_keeps_topology_boundary_and_components() {
    // Closed genus 0, genus 1 and a mesh with one boundary loop and corners, each cut into
    // parts (two here: about 65k vertices per part), plus two components that may share a part.
    let sphere = generators::icosphere(5);
    let torus = generators::torus(1.0, 0.35, 160, 64);
    let grid = generators::grid(120, 90, 1.2, 0.9, 0.2, 7);
    let mut pair = generators::icosphere(4);
    let offset = pair.positions.len() as u32;
    pair.positions
        .extend(torus.positions.iter().map(|p| [p[0] + 1.5, p[1], p[2]]));
    pair.triangles
        .extend(torus.triangles.iter().map(|t| t.map(|v| v + offset)));
    for (fine, target) in [(&sphere, 500), (&torus, 400), (&grid, 400), (&pair, 600)] {
        let d = decimate(&mesh_of(fine), &partitioned(target)).unwrap();
        let single = decimate(&mesh_of(fine), &vertices(target)).unwrap();
        assert_ne!(d.positions, single.positions, "the phase ran");
        assert!(d.report.target_reached, "{target}");
        assert_eq!(d.report.n_vertices, target);
        assert_consistent(fine, &d);
        assert_representatives_nearby(fine, &d);
        assert_eq!(
            d.report.collapses,
            fine.positions.len() - target,
            "every collapse removes one vertex"
        );
        // The coarse surface stays close to the fine one.
        assert!(d.report.max_projection_distance_relative < 0.05);
    }
}

#[test]
fn partitioned_phase_matches_the_single_queue_in_quality() {
    // 40,962 vertices: above the default threshold, so the single queue is asked for.
    let fine = generators::icosphere(6);
    let mesh = mesh_of(&fine);
    let mut single_queue = vertices(1000);
    single_queue.partition_min_vertices = usize::MAX;
    let single = decimate(&mesh, &single_queue).unwrap();
    let parts = decimate(&mesh, &partitioned(1000)).unwrap();
    assert_ne!(single.positions, parts.positions, "the phase ran");
    let (s, p) = (&single.report, &parts.report);
    assert!(
        p.max_error_relative < 1.5 * s.max_error_relative,
        "{} vs {}",
        p.max_error_relative,
        s.max_error_relative
    );
    assert!(p.max_projection_distance_relative < 1.5 * s.max_projection_distance_relative);
    // Every coarse vertex stays on the unit sphere up to the decimation error.
    for q in &parts.positions {
        let r = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
        assert!((r - 1.0).abs() < 0.02, "radius {r}");
    }
}

#[test]
fn partitioned_phase_is_deterministic_and_levels_stay_one_sequence() {
    let fine = generators::torus(1.0, 0.4, 200, 80);
    let mesh = mesh_of(&fine);
    let run = || decimate(&mesh, &partitioned(300)).unwrap();
    let a = run();
    for threads in [1, 3] {
        let b = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(run);
        assert_eq!(a.positions, b.positions);
        assert_eq!(a.triangles, b.triangles);
        assert_eq!(a.representative, b.representative);
        assert_eq!(a.prolongation, b.prolongation);
        assert_eq!(a.report, b.report);
    }
    let mut config = DecimateConfig::default();
    config.partition_min_vertices = 0;
    let levels = decimate_levels(&mesh, &[1000, 600, 300], &config).unwrap();
    assert_eq!(levels[2].positions, a.positions);
    assert_eq!(levels[2].triangles, a.triangles);
    assert_eq!(levels[2].prolongation, a.prolongation);
    for d in &levels {
        assert_consistent(&fine, d);
    }
}

#[test]
fn large_mesh_takes_the_partitioned_phase_by_default_with_three_parts() {
    // 208,000 vertices: above the default threshold, three parts of about 69k.
    let fine = generators::torus(1.0, 0.3, 520, 400);
    let d = decimate(&mesh_of(&fine), &vertices(2000)).unwrap();
    assert!(d.report.target_reached);
    assert_consistent(&fine, &d);
    assert_eq!(topology(d.positions.len(), &d.triangles).1, vec![Some(1)]);
    assert_eq!(d.report.n_projection_fallbacks, 0);
    let mut off = vertices(2000);
    off.partition_min_vertices = usize::MAX;
    let single = decimate(&mesh_of(&fine), &off).unwrap();
    assert_ne!(d.positions, single.positions, "the phase ran");
    assert!(d.report.max_error_relative < 1.5 * single.report.max_error_relative);
}

#[test]
fn partitioned_phase_keeps_a_thin_strip_from_pinching() {
    // Three rows of vertices: almost every interior edge joins two boundary vertices, which the
    // sequential run must refuse to collapse (it would pinch the strip) from the boundary flags
    // the parts hand over.
    let strip = generators::grid(700, 2, 7.0, 0.02, 0.1, 3);
    let target = 80;
    let d = decimate(&mesh_of(&strip), &partitioned(target)).unwrap();
    let single = decimate(&mesh_of(&strip), &vertices(target)).unwrap();
    assert_ne!(d.positions, single.positions, "the phase ran");
    assert_consistent(&strip, &d);
    assert_representatives_nearby(&strip, &d);
    assert!(
        d.report.rejected_boundary > 0,
        "the boundary rule was exercised"
    );
}
