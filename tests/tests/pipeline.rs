//! The segmentation pipeline end to end: parts known by construction, multiresolution
//! eigenvectors against a direct solve, determinism across thread counts, pose consistency.

mod common;

use imseg_halfedge::HalfedgeMesh;
use imseg_lanczos::{LanczosConfig, Mass, lanczos};
use imseg_laplacian::{MassKind, cotan_laplacian, mass_matrix};
use imseg_segment::matching::best_matching_agreement;
use imseg_segment::{KChoice, SegmentConfig, segment};

#[test]
fn dumbbell_is_split_at_its_neck() {
    let soup = common::dumbbell(0.2, 160, 48);
    let mesh = HalfedgeMesh::from_triangles(soup.positions.len(), &soup.triangles)
        .expect("closed manifold");
    assert_eq!(mesh.genus(), vec![Some(0)]);
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(2);
    let result = segment(&soup.positions, &soup.triangles, &config).expect("segments");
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
    let bulbs: Vec<usize> = (0..soup.triangles.len())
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
        let result = segment(&soup.positions, &soup.triangles, &config).expect("segments");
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
    let result = segment(&soup.positions, &soup.triangles, &config).expect("segments");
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
                segment(&soup.positions, &soup.triangles, &config)
                    .unwrap()
                    .levels[0]
                    .face_labels
                    .clone()
            })
        })
        .collect();
    assert_eq!(labels[0], labels[1]);
}

#[test]
fn horse_poses_get_matching_segments() {
    let Some(data) = common::shared_data() else {
        return;
    };
    let dir = data.join("sumner_deformation_transfer/horse-poses");
    let mut config = SegmentConfig::default();
    config.k = KChoice::Fixed(7); // the paper's horse (Table 1)
    let labels: Vec<Vec<u32>> = ["horse-01.obj.gz", "horse-05.obj.gz"]
        .iter()
        .map(|f| {
            let soup = common::read_clean(&dir.join(f));
            segment(&soup.positions, &soup.triangles, &config)
                .unwrap()
                .levels[0]
                .face_labels
                .clone()
        })
        .collect();
    assert_eq!(labels[0].len(), labels[1].len(), "poses share connectivity");
    let agreement = best_matching_agreement(&labels[0], &labels[1], None).unwrap();
    eprintln!(
        "horse-01 vs horse-05, k = 7: {:.1}% of faces agree after matching",
        100.0 * agreement
    );
    assert!(agreement > 0.8, "pose consistency {agreement}");
}
