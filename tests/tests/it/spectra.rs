//! The generalized eigenproblem `L x = λ M x` (imseg-laplacian + imseg-lanczos) against analytic
//! spectra: the unit sphere (`l(l+1)` with multiplicity `2l+1`), flat rectangles with Neumann
//! boundary (`π²(m²/a² + n²/b²)`), and disjoint components (one zero per component).

use imseg_halfedge::{TriangleSoup, generators};
use imseg_lanczos::{LanczosConfig, Mass, lanczos, m_orthonormality_error};
use imseg_laplacian::{MassKind, cotan_laplacian, mass_matrix};

/// The `nev` lowest eigenpairs of a soup's cotangent pencil with the default solver settings.
fn band(soup: &TriangleSoup, nev: usize, kind: MassKind) -> imseg_lanczos::Eigenpairs {
    let l = cotan_laplacian(&soup.positions, &soup.triangles).expect("valid mesh");
    let m = mass_matrix(&soup.positions, &soup.triangles, kind).expect("valid mesh");
    let pairs = lanczos(
        l.view(),
        &Mass::Diagonal(&m),
        nev,
        &LanczosConfig::default(),
    )
    .expect("the solver converges on clean meshes");
    assert_eq!(pairs.n_converged, nev, "every requested pair converges");
    // Residuals are the solver's own claim; M-orthonormality is checked independently.
    let tol = LanczosConfig::default().tol;
    assert!(
        pairs.residuals.iter().all(|&r| r <= tol),
        "residuals {:?} above {tol}",
        pairs.residuals
    );
    let orth = m_orthonormality_error(&pairs.eigenvectors, &Mass::Diagonal(&m)).unwrap();
    assert!(orth < 1e-10, "|XᵀMX − I| = {orth:e}");
    pairs
}

/// Largest relative error of the first 36 sphere eigenvalues (l = 1..5, complete multiplets)
/// against l(l+1); also checks that the constant mode is zero.
fn sphere_error(values: &[f64]) -> f64 {
    assert!(values[0].abs() < 1e-9, "λ₀ = {} should be 0", values[0]);
    let mut worst = 0.0_f64;
    for l in 1..=5usize {
        let exact = (l * (l + 1)) as f64;
        // Multiplet l occupies indices l² .. (l+1)² − 1: exactly 2l + 1 eigenvalues.
        for &v in &values[l * l..(l + 1) * (l + 1)] {
            worst = worst.max((v - exact).abs() / exact);
        }
    }
    worst
}

#[test]
fn unit_sphere_band_converges_to_l_l_plus_1_with_multiplicity_2l_plus_1() {
    let mut errors = Vec::new();
    for level in 3..=5 {
        let pairs = band(&generators::icosphere(level), 40, MassKind::Voronoi);
        let err = sphere_error(&pairs.eigenvalues);
        // Each multiplet is separated from the next: the gap between multiplets is far larger
        // than the spread inside one, so the multiplicities are resolved, not merged.
        for l in 1..5usize {
            let last_of_l = pairs.eigenvalues[(l + 1) * (l + 1) - 1];
            let first_of_next = pairs.eigenvalues[(l + 1) * (l + 1)];
            let exact_gap = (2 * l + 2) as f64;
            assert!(
                first_of_next - last_of_l > 0.5 * exact_gap,
                "level {level}: multiplet {l} and {} not separated",
                l + 1
            );
        }
        errors.push(err);
    }
    // Mixed-Voronoi cotangent Laplacians converge as O(h²): each 1-to-4 subdivision halves h,
    // so the error falls by about 4 (3 to 5 leaves room for the pre-asymptotic regime).
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (3.0..5.5).contains(&ratio),
            "errors {errors:?}: ratio {ratio}"
        );
    }
    assert!(errors[2] < 5e-3, "level 5 error {}", errors[2]);
}

#[test]
fn barycentric_mass_also_converges_on_the_sphere() {
    let coarse =
        sphere_error(&band(&generators::icosphere(3), 36, MassKind::Barycentric).eigenvalues);
    let fine =
        sphere_error(&band(&generators::icosphere(4), 36, MassKind::Barycentric).eigenvalues);
    assert!(fine < coarse / 3.0, "coarse {coarse}, fine {fine}");
}

/// Sorted Neumann eigenvalues π²(m²/a² + n²/b²) of an a × b rectangle.
fn rectangle_spectrum(a: f64, b: f64, count: usize) -> Vec<f64> {
    let pi2 = std::f64::consts::PI.powi(2);
    let mut v: Vec<f64> = (0..20)
        .flat_map(|m| {
            (0..20).map(move |n| pi2 * (f64::from(m * m) / (a * a) + f64::from(n * n) / (b * b)))
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v.truncate(count);
    v
}

#[test]
fn flat_rectangle_with_neumann_boundary_matches_pi_squared_formula() {
    let (a, b) = (2.0, 1.0);
    let exact = rectangle_spectrum(a, b, 16);
    for (jitter, tol) in [(0.0, 4e-3), (0.25, 1e-2)] {
        let soup = generators::grid(96, 48, a, b, jitter, 7);
        let pairs = band(&soup, 16, MassKind::Voronoi);
        assert!(pairs.eigenvalues[0].abs() < 1e-9);
        for (i, (&got, &want)) in pairs.eigenvalues.iter().zip(&exact).enumerate().skip(1) {
            let rel = (got - want).abs() / want;
            assert!(
                rel < tol,
                "jitter {jitter}: λ_{i} = {got}, exact {want}, rel {rel:e}"
            );
        }
    }
}

#[test]
fn two_disjoint_spheres_give_two_zero_eigenvalues() {
    let one = generators::icosphere(3);
    let n = one.positions.len() as u32;
    let mut two = one.clone();
    two.positions
        .extend(one.positions.iter().map(|p| [p[0] + 5.0, p[1], p[2]]));
    two.triangles
        .extend(one.triangles.iter().map(|t| t.map(|v| v + n)));
    let pairs = band(&two, 8, MassKind::Voronoi);
    assert!(pairs.eigenvalues[0].abs() < 1e-9 && pairs.eigenvalues[1].abs() < 1e-9);
    // Then λ = 2 with multiplicity 3 on each sphere: six values near 2.
    for &v in &pairs.eigenvalues[2..8] {
        assert!((v - 2.0).abs() < 0.05, "{:?}", pairs.eigenvalues);
    }
    // The null space is spanned by the two component indicators: each zero mode is constant
    // on each sphere.
    for j in 0..2 {
        let col = pairs.eigenvectors.col(j);
        let (first, second) = col.split_at(n as usize);
        for part in [first, second] {
            let spread = part.iter().fold(f64::MIN, |a, &b| a.max(b))
                - part.iter().fold(f64::MAX, |a, &b| a.min(b));
            assert!(
                spread < 1e-8,
                "zero mode {j} not constant on a component: spread {spread:e}"
            );
        }
    }
}
