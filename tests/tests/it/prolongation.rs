//! The decimation's prolongation carries the proxy's low eigenvectors onto the fine mesh's low
//! eigenspace (the premise of the multiresolution design), and does so better than the cheap
//! collapse-representative map.

use crate::common;

use imseg_decimate::{DecimateConfig, Target, decimate_triangles, representative_prolongation};
use imseg_halfedge::{TriangleSoup, generators};
use imseg_lanczos::{Block, Eigenpairs, LanczosConfig, Mass, lanczos};
use imseg_laplacian::{MassKind, cotan_laplacian, mass_matrix};
use sprs::CsMat;

fn pairs(
    soup_positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    nev: usize,
) -> (Eigenpairs, Vec<f64>) {
    let l = cotan_laplacian(soup_positions, triangles).unwrap();
    let m = mass_matrix(soup_positions, triangles, MassKind::Voronoi).unwrap();
    let p = lanczos(
        l.view(),
        &Mass::Diagonal(&m),
        nev,
        &LanczosConfig::default(),
    )
    .unwrap();
    (p, m)
}

/// `P · x`, then M-orthonormalized (modified Gram–Schmidt in the fine mass inner product).
fn prolongate_orthonormal(p: &CsMat<f64>, x: &Block, width: usize, mass: &[f64]) -> Block {
    let n = p.rows();
    let mut out = Block::zeros(n, width);
    for j in 0..width {
        let src = x.col(j);
        let mut col: Vec<f64> = p
            .outer_iterator()
            .map(|row| row.iter().map(|(c, &w)| w * src[c]).sum())
            .collect();
        for i in 0..j {
            let prev = out.col(i);
            let c: f64 = (0..n).map(|v| prev[v] * mass[v] * col[v]).sum();
            for v in 0..n {
                col[v] -= c * prev[v];
            }
        }
        let norm = (0..n)
            .map(|v| col[v] * col[v] * mass[v])
            .sum::<f64>()
            .sqrt();
        for (d, s) in out.col_mut(j).iter_mut().zip(&col) {
            *d = s / norm;
        }
    }
    out
}

/// How far the first `width` fine eigenvectors lie from the span of the first `width + guard`
/// prolongated coarse ones (the seed block of the refinement, which carries guard vectors for
/// exactly this reason): the largest sine bound over the fine vectors, for the barycentric `P`
/// and for the representative map. With `guard = 0` it bounds the largest principal angle.
fn angles(fine: &TriangleSoup, target: usize, width: usize, guard: usize) -> (f64, f64) {
    let d = decimate_triangles(
        &fine.triangles,
        &fine.positions,
        &DecimateConfig::with_target(Target::Vertices(target)),
    )
    .unwrap();
    let (coarse_pairs, _) = pairs(&d.positions, &d.triangles, width + guard);
    let (fine_pairs, m) = pairs(&fine.positions, &fine.triangles, width + 1);
    assert!(
        fine_pairs.eigenvalues[width - 1] < 0.99 * fine_pairs.eigenvalues[width],
        "choose a width at a gap: {:?}",
        fine_pairs.eigenvalues
    );
    let reference = fine_pairs.eigenvectors.columns(0, width);
    let worst = |p: &CsMat<f64>| {
        let x = prolongate_orthonormal(p, &coarse_pairs.eigenvectors, width + guard, &m);
        common::subspace_distance(&x, &reference, &m)
            .into_iter()
            .fold(0.0_f64, f64::max)
    };
    let bary = worst(&d.prolongation);
    let repr = worst(&representative_prolongation(
        &d.representative,
        d.positions.len(),
    ));
    (bary, repr)
}

#[test]
fn sphere_low_eigenspace_survives_decimation() {
    // l ≤ 2 (9 functions) and l ≤ 3 (16): complete multiplets, so the subspaces are well defined.
    let fine = generators::icosphere(5);
    for width in [9, 16] {
        let (bary, repr) = angles(&fine, 2000, width, 0);
        eprintln!(
            "sphere 10242 → 2000, first {width}: sin θ ≤ {bary:.2e} (barycentric P), {repr:.2e} (representative)"
        );
        assert!(bary < 0.05, "width {width}: {bary}");
        assert!(
            bary < repr,
            "barycentric P should beat the representative map: {bary} vs {repr}"
        );
    }
}

#[test]
fn torus_low_eigenspace_survives_decimation() {
    let fine = generators::torus(1.0, 0.4, 120, 48);
    // The torus spectrum has multiplicity 2 (cos/sin around the axis); width 5 ends at a gap:
    // 1 constant + two pairs.
    let (bary, repr) = angles(&fine, 2000, 5, 0);
    eprintln!(
        "torus 5760 → 2000, first 5: sin θ ≤ {bary:.2e} (barycentric P), {repr:.2e} (representative)"
    );
    assert!(bary < 0.05, "{bary}");
    assert!(bary <= repr);
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn psb_low_eigenspace_survives_decimation() {
    let Some(data) = common::shared_data() else {
        return;
    };
    for id in [381, 1] {
        let fine = common::read_clean(&data.join(format!("psb_dev/off/{id}.off")));
        let (fine_pairs, _) = pairs(&fine.positions, &fine.triangles, 12);
        // The widest prefix of at most 10 eigenvectors that ends at a clear gap.
        let width = (3..=10)
            .rev()
            .find(|&w| fine_pairs.eigenvalues[w - 1] < 0.95 * fine_pairs.eigenvalues[w])
            .expect("some gap among the first 10");
        // Without guard vectors a near-degenerate pair straddling the cut can swap between the
        // levels; the refinement's seed block has max(4, k/2) guards, so measure with 4.
        let (bare, _) = angles(&fine, 2000, width, 0);
        let (bary, repr) = angles(&fine, 2000, width, 4);
        eprintln!(
            "PSB {id} → 2000, first {width}: sin θ ≤ {bare:.2e} without guards, {bary:.2e} with 4 \
             guards (barycentric P), {repr:.2e} (representative, 4 guards)"
        );
        assert!(bary < 0.1, "PSB {id}: {bary}");
        assert!(
            bary <= repr + 1e-12,
            "PSB {id}: barycentric {bary} vs representative {repr}"
        );
    }
}
