//! The segmentation pipeline end to end: parts known by construction, multiresolution
//! eigenvectors against a direct solve, determinism across thread counts, pose consistency.

use crate::common;

use imseg_eval::matching::best_matching_agreement;
use imseg_halfedge::HalfedgeMesh;
use imseg_halfedge::ManifoldMesh;
use imseg_lanczos::{LanczosConfig, Mass, lanczos};
use imseg_laplacian::{MassKind, cotan_laplacian, mass_matrix};
use imseg_segment::pipeline::Method;
use imseg_segment::{KChoice, SegmentConfig, segment};

#[test]
fn dumbbell_is_split_at_its_neck() {
    let soup = common::dumbbell(0.2, 160, 48);
    let mesh = HalfedgeMesh::from_triangles(soup.positions.len(), &soup.triangles)
        .expect("closed manifold");
    assert_eq!(mesh.genus(), vec![Some(0)]);
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(2);
    let result = segment(
        &ManifoldMesh::try_from(&soup).expect("a valid mesh"),
        &config,
    )
    .expect("segments");
    let level = &result.levels[0];
    assert_eq!(level.n_segments, 2);
    // Truth by construction: the side of the neck. Faces of the neck itself (|x| < 1.2) may go
    // either way; every bulb face must be on its bulb's side.
    let truth: Vec<u32> = soup
        .triangles
        .iter()
        .map(|t| {
            u32::from(
                t.iter()
                    .map(|&v| soup.positions[v as usize][0])
                    .sum::<f64>()
                    > 0.0,
            )
        })
        .collect();
    let bulbs: Vec<usize> = (0..mesh.triangles().len())
        .filter(|&f| {
            soup.triangles[f]
                .iter()
                .all(|&v| soup.positions[v as usize][0].abs() > 1.2)
        })
        .collect();
    let pred: Vec<u32> = bulbs.iter().map(|&f| level.face_labels[f]).collect();
    let want: Vec<u32> = bulbs.iter().map(|&f| truth[f]).collect();
    let agreement = best_matching_agreement(&pred, &want, None).unwrap();
    assert_eq!(agreement, 1.0, "bulb faces split across the neck");
    // The neck is a Cheeger bottleneck: the first nonzero eigenvalue (the mode that is +/- on
    // the two bulbs) is far below the next one, which lives on a single bulb (≈ 2 for a unit
    // sphere).
    let band = result.band.eigenvalues();
    assert!(
        band[1] < 0.25 * band[2],
        "λ₁ = {}, λ₂ = {}",
        band[1],
        band[2]
    );
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn multiresolution_eigenvectors_match_a_direct_solve() {
    let Some(data) = common::shared_data() else {
        return;
    };
    for id in [1, 381] {
        let soup = common::read_clean(&data.join(format!("psb_dev/off/{id}.off")));
        let k = 8;
        let mut config = SegmentConfig::default();
        config.k = KChoice::Fixed(k);
        config.refine.tol = 1e-7;
        config.reorder = false; // compare vertex by vertex with the direct solve
        let result = segment(
            &ManifoldMesh::try_from(&soup).expect("a valid mesh"),
            &config,
        )
        .expect("segments");
        let refinement = result
            .refinement
            .as_ref()
            .expect("PSB meshes above 3000 vertices use the proxy");
        assert!(!refinement.fell_back_to_lanczos);

        let worst = assert_matches_direct(&format!("mesh {id}"), &soup, &result, k);
        eprintln!(
            "mesh {id}: {} refinement iterations, largest principal-angle sine ≤ {worst:.2e}",
            refinement.iterations
        );
    }
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn multiresolution_eigenvectors_match_a_direct_solve_through_the_partitioned_decimation() {
    // PSB 1 after two Loop subdivisions (75k vertices): large enough for the decimation's
    // partitioned first phase, whose proxy must serve the refinement as well as a single
    // queue's.
    let Some(data) = common::shared_data() else {
        return;
    };
    let mut soup = common::read_clean(&data.join("psb_dev/off/1.off"));
    for _ in 0..2 {
        soup = imseg_halfedge::generators::subdivide(
            &soup,
            imseg_halfedge::generators::Subdivision::Loop,
        );
    }
    let n = soup.positions.len();
    let defaults = imseg_decimate::DecimateConfig::default();
    assert!(
        n >= defaults.partition_min_vertices && n >= 16 * 2000,
        "{n} vertices no longer take the partitioned phase"
    );
    let k = 6;
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(k);
    config.refine.tol = 1e-7;
    config.reorder = false;
    let result = segment(
        &ManifoldMesh::try_from(&soup).expect("a valid mesh"),
        &config,
    )
    .expect("segments");
    let refinement = result.refinement.as_ref().expect("proxy path");
    assert!(!refinement.fell_back_to_lanczos);
    // A proxy whose low band is off (bad quadrics, a broken representative map) still converges
    // to 1e-7, but from a worse start and in more steps.
    eprintln!(
        "75k mesh: {} refinement iterations, residuals {:?}",
        refinement.iterations, refinement.residual_history
    );
    assert!(
        refinement.iterations <= 8 && refinement.residual_history[1] < 2e-2,
        "refinement from the proxy: {} iterations, residuals {:?}",
        refinement.iterations,
        refinement.residual_history
    );
    assert_matches_direct("75k mesh", &soup, &result, k);
}

/// Asserts that the segmentation's first `k` eigenpairs match a direct shift-invert Lanczos
/// solve of the same pencil: eigenvalues 1..k to 1e-6 relative, the subspace of the first k
/// pairs (k − 1 when λ_{k−1} and λ_k are not separated) to principal-angle sines below 1e-3.
/// Returns the largest sine.
fn assert_matches_direct(
    what: &str,
    soup: &imseg_halfedge::TriangleSoup,
    result: &imseg_segment::Segmentation,
    k: usize,
) -> f64 {
    let l = cotan_laplacian(&soup.positions, &soup.triangles).unwrap();
    let m = mass_matrix(&soup.positions, &soup.triangles, MassKind::Voronoi).unwrap();
    let direct = lanczos(
        l.view(),
        &Mass::Diagonal(&m),
        k + 1,
        &LanczosConfig::default(),
    )
    .unwrap();
    for i in 1..k {
        let rel = (result.eigenvalues[i] - direct.eigenvalues[i]).abs() / direct.eigenvalues[i];
        assert!(
            rel < 1e-6,
            "{what}: λ_{i} {} vs direct {} (rel {rel:e})",
            result.eigenvalues[i],
            direct.eigenvalues[i]
        );
    }
    // Compare the subspaces of the first k − 1 pairs (a gap after them is not guaranteed at k;
    // λ_{k−1} < λ_k strictly on these meshes, checked above through the values).
    let gap_ok = direct.eigenvalues[k - 1] < direct.eigenvalues[k] * (1.0 - 1e-3);
    let width = if gap_ok { k } else { k - 1 };
    let dist = common::subspace_distance(
        &direct.eigenvectors.columns(0, width),
        &result_vectors(result, width),
        &m,
    );
    let worst = dist.iter().fold(0.0_f64, |a, &b| a.max(b));
    assert!(worst < 1e-3, "{what}: subspace distance {dist:?}");
    worst
}

fn result_vectors(r: &imseg_segment::Segmentation, width: usize) -> imseg_lanczos::Block {
    r.eigenvectors.columns(0, width)
}

#[test]
fn labels_do_not_depend_on_the_thread_count() {
    let soup = common::dumbbell(0.3, 120, 40);
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(5);
    config.band.proxy_threshold = 1000; // exercise the proxy + refinement path
    config.band.proxy_vertices = 800;
    let labels: Vec<Vec<u32>> = [1, 2]
        .iter()
        .map(|&t| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap();
            pool.install(|| {
                segment(
                    &ManifoldMesh::try_from(&soup).expect("a valid mesh"),
                    &config,
                )
                .unwrap()
                .levels[0]
                    .face_labels
                    .clone()
            })
        })
        .collect();
    assert_eq!(labels[0], labels[1]);
}

/// The worst agreement, after optimal label matching, of poses 01, 04, 07 and 10 of a Sumner
/// family with its reference pose, segmented with `config`.
fn worst_pose_agreement(data: &std::path::Path, animal: &str, config: &SegmentConfig) -> f64 {
    let dir = data.join(format!("sumner_deformation_transfer/{animal}-poses"));
    let labels_of = |f: &str| {
        let soup = common::read_clean(&dir.join(f));
        segment(
            &ManifoldMesh::try_from(&soup).expect("a valid mesh"),
            config,
        )
        .unwrap()
        .levels[0]
            .face_labels
            .clone()
    };
    let reference = labels_of(&format!("{animal}-reference.obj.gz"));
    let mut worst = 1.0f64;
    for pose in ["01", "04", "07", "10"] {
        let labels = labels_of(&format!("{animal}-{pose}.obj.gz"));
        assert_eq!(labels.len(), reference.len(), "poses share connectivity");
        let agreement = best_matching_agreement(&labels, &reference, None).unwrap();
        eprintln!(
            "{animal}-{pose} vs the reference pose, {:?}, k = 7: {:.1} % of faces agree",
            config.method,
            100.0 * agreement
        );
        worst = worst.min(agreement);
    }
    worst
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn horse_and_camel_poses_get_matching_segments() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(7); // the paper's horse (Table 1)
    // The paper's k-means on eigenvectors is intrinsic, so it hardly moves with the pose.
    config.method = Method::KMeans;
    for animal in ["horse", "camel"] {
        let worst = worst_pose_agreement(&data, animal, &config);
        assert!(worst >= 0.95, "{animal}, k-means: pose consistency {worst}");
    }
    // The parts stages weigh creases, which joints make and unmake as they bend: which small
    // parts (hooves, head, legs) survive the merging to 7 changes with the pose. Measured worst
    // pose: 68 % of the faces on the horse, 88 % on the camel (BENCHMARKS.md); the floors
    // below keep that from getting worse unnoticed.
    config.method = Method::Parts;
    for (animal, floor) in [("horse", 0.65), ("camel", 0.85)] {
        let worst = worst_pose_agreement(&data, animal, &config);
        assert!(worst >= floor, "{animal}, parts: pose consistency {worst}");
    }
}

/// The share of faces whose label matches `truth` after the best one-to-one label matching.
fn agreement_with(labels: &[u32], truth: &[u32]) -> f64 {
    best_matching_agreement(labels, truth, None).expect("same length")
}

/// Segments a voxel shape (smoothed) with k = 2 and returns the agreement with `part`, the
/// per-face truth computed from the face centroid of the voxel (unsmoothed) surface.
fn two_parts_of(
    voxels: &imseg_halfedge::TriangleSoup,
    part: impl Fn([f64; 3]) -> bool,
    config: &SegmentConfig,
) -> f64 {
    let smooth = common::taubin(voxels, 10);
    let truth: Vec<u32> = voxels
        .triangles
        .iter()
        .map(|t| {
            let c = [0, 1, 2].map(|i| {
                t.iter()
                    .map(|&v| voxels.positions[v as usize][i])
                    .sum::<f64>()
                    / 3.0
            });
            u32::from(part(c))
        })
        .collect();
    let result = segment(
        &ManifoldMesh::try_from(&smooth).expect("a valid mesh"),
        config,
    )
    .expect("segments");
    let level = &result.levels[0];
    assert_eq!(level.n_segments, 2, "{:?}", level.segment_sizes);
    agreement_with(&level.face_labels, &truth)
}

#[test]
fn a_cube_with_an_attached_box_is_cut_at_the_crease() {
    // A 12³ cube with a 5 × 4 × 4 box on its +x face: people cut the box off where it meets
    // the cube (a concave crease), not the cube in half.
    let voxels = common::voxel_surface(22, |x, y, z| {
        let cube = (2..14).contains(&x) && (2..14).contains(&y) && (2..14).contains(&z);
        let boxed = (14..19).contains(&x) && (6..10).contains(&y) && (6..10).contains(&z);
        cube || boxed
    });
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(2);
    let a = two_parts_of(&voxels, |c| c[0] > 14.0 + 1e-9, &config);
    eprintln!(
        "cube with box: {:.1} % of the faces as people cut it",
        100.0 * a
    );
    assert!(a >= 0.97, "agreement {a}");
}

#[test]
fn a_cup_loses_its_handle_as_one_part() {
    // A thick-walled cylindrical cup (outer radius 8, inner 6, open at the top) with a loop
    // handle on its side.
    let c = 11.0;
    let voxels = common::voxel_surface(30, |x, y, z| {
        let (dx, dy) = (f64::from(x) + 0.5 - c, f64::from(y) + 0.5 - c);
        let r2 = dx * dx + dy * dy;
        let cup = r2 <= 64.0 && (2..18).contains(&z) && (r2 >= 36.0 || z < 4);
        let handle_box = (18..24).contains(&x) && (10..12).contains(&y) && (5..15).contains(&z);
        let hole = (18..22).contains(&x) && (7..13).contains(&z);
        cup || (handle_box && !hole && r2 > 49.0)
    });
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(2);
    let a = two_parts_of(&voxels, |p| p[0] > c + 8.0 + 0.3, &config);
    eprintln!("cup: {:.1} % of the faces as people cut it", 100.0 * a);
    assert!(a >= 0.95, "agreement {a}");
}
