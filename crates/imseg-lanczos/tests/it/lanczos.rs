//! Lanczos against closed-form spectra, dense references and identities.

use crate::common;
use common::*;
use imseg_lanczos::{
    EigenError, LanczosConfig, Mass, Shift, lanczos, m_orthonormality_error, residuals,
};

fn cfg() -> LanczosConfig {
    LanczosConfig::default()
}

#[test]
fn path_graph_closed_form() {
    let n = 400;
    let l = path(n);
    let nev = 12;
    let r = lanczos(l.view(), &Mass::Identity, nev, &cfg()).unwrap();
    let exact = path_spectrum(n);
    for k in 0..nev {
        assert_close(
            r.eigenvalues[k],
            exact[k],
            1e-11,
            1e-9,
            &format!("path λ{k}"),
        );
        assert!(r.residuals[k] <= 1e-10, "residual {k}: {}", r.residuals[k]);
    }
    assert_eq!(r.n_converged, nev);
    assert!(r.stats.operator_applications > 0);
    assert!(m_orthonormality_error(&r.eigenvectors, &Mass::Identity).unwrap() < 1e-10);
}

#[test]
fn cycle_graph_double_eigenvalues() {
    let n = 300;
    let l = cycle(n);
    let nev = 15;
    let r = lanczos(l.view(), &Mass::Identity, nev, &cfg()).unwrap();
    let exact = cycle_spectrum(n);
    assert_all_close(&r.eigenvalues[..nev], &exact[..nev], 1e-11, 1e-9, "cycle λ");
}

#[test]
fn grid_graph_exact_multiplicities_with_diagonal_mass() {
    // 30 × 30 grid: λ = α_i + α_j with α the path spectrum, double for i ≠ j.
    let p = path(30);
    let l = kron_sum(&p, &p);
    let n = l.rows();
    // Constant mass 0.5 keeps the closed form (λ scales by 2) while exercising Mass::Diagonal.
    let m = vec![0.5; n];
    let nev = 20;
    let r = lanczos(l.view(), &Mass::Diagonal(&m), nev, &cfg()).unwrap();
    let exact = grid_spectrum(30, 30);
    for k in 0..nev {
        assert_close(
            r.eigenvalues[k],
            2.0 * exact[k],
            1e-11,
            1e-9,
            &format!("grid λ{k}"),
        );
    }
    assert!(m_orthonormality_error(&r.eigenvectors, &Mass::Diagonal(&m)).unwrap() < 1e-10);
    let res = residuals(
        l.view(),
        &Mass::Diagonal(&m),
        &r.eigenvalues,
        &r.eigenvectors,
    )
    .unwrap();
    assert!(res.iter().all(|&x| x <= 1e-10));
}

#[test]
fn small_block_resolves_larger_multiplicity() {
    // Diagonal pencil with each value repeated 5 times; block size 2 < 5.
    let mut d = Vec::new();
    for k in 0..60 {
        for _ in 0..5 {
            d.push(1.0 + k as f64);
        }
    }
    let l = diagonal(&d);
    let mut config = LanczosConfig::default();
    config.block_size = 2;
    config.shift = Shift::Value(0.5);
    let nev = 12;
    let r = lanczos(l.view(), &Mass::Identity, nev, &config).unwrap();
    let mut expect = d.clone();
    expect.sort_by(f64::total_cmp);
    for k in 0..nev {
        assert_close(r.eigenvalues[k], expect[k], 1e-10, 1e-10, &format!("λ{k}"));
    }
    assert!(r.stats.deflation_checks >= 1, "{:?}", r.stats);
}

#[test]
fn two_components_two_zero_eigenvalues() {
    let a = path(150);
    let b = cycle(120);
    let l = disjoint(&a, &b);
    let m = random_mass(l.rows(), 0.5, 2.0, 3);
    let r = lanczos(l.view(), &Mass::Diagonal(&m), 6, &cfg()).unwrap();
    assert!(
        r.eigenvalues[0].abs() < 1e-10 && r.eigenvalues[1].abs() < 1e-10,
        "{:?}",
        r.eigenvalues
    );
    assert!(r.eigenvalues[2] > 1e-6);
}

#[test]
fn random_spd_pencil_matches_dense_reference() {
    for (n, seed) in [(120usize, 1u64), (250, 2)] {
        let l = random_spd(n, 2 * n, 0.0, seed);
        let m = random_mass(n, 0.2, 3.0, seed + 10);
        let dense = imseg_lanczos::dense::generalized_eigen(l.view(), &Mass::Diagonal(&m)).unwrap();
        let nev = 10;
        let mut config = LanczosConfig::default();
        config.block_size = 4;
        let r = lanczos(l.view(), &Mass::Diagonal(&m), nev, &config).unwrap();
        assert!(r.stats.operator_applications > 0, "the Krylov path ran");
        assert_all_close(
            &r.eigenvalues[..nev],
            &dense.eigenvalues[..nev],
            1e-10,
            1e-9,
            "n={n} λ",
        );
        assert!(m_orthonormality_error(&r.eigenvectors, &Mass::Diagonal(&m)).unwrap() < 1e-10);
    }
}

#[test]
fn not_converged_is_reported() {
    let l = path(2000);
    let mut config = LanczosConfig::default();
    config.max_restarts = 0;
    config.block_size = 1;
    config.max_basis = 12;
    match lanczos(l.view(), &Mass::Identity, 10, &config) {
        Err(EigenError::NotConverged {
            nev,
            n_converged,
            max_residual,
            partial,
        }) => {
            assert_eq!(nev, 10);
            assert!(n_converged < 10);
            assert!(max_residual > 1e-10);
            assert_eq!(partial.eigenvalues.len(), 10);
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn too_many_requested() {
    let l = path(10);
    assert!(matches!(
        lanczos(l.view(), &Mass::Identity, 11, &cfg()),
        Err(EigenError::TooManyRequested { nev: 11, n: 10 })
    ));
}

#[test]
fn deterministic_across_runs_and_thread_pools() {
    let p = path(25);
    let l = kron_sum(&p, &path(20));
    let m = random_mass(l.rows(), 0.5, 1.5, 9);
    let run = || lanczos(l.view(), &Mass::Diagonal(&m), 10, &cfg()).unwrap();
    let a = run();
    let b = run();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(run);
    for other in [&b, &one, &two] {
        assert_eq!(
            a.eigenvalues
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>(),
            other
                .eigenvalues
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        );
        assert_eq!(
            a.eigenvectors
                .as_slice()
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>(),
            other
                .eigenvectors
                .as_slice()
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        );
    }
}

#[test]
fn cube_grid_sixfold_multiplicities() {
    // 9 × 9 × 9 grid (path ⊕ path ⊕ path): α_i + α_j + α_k with distinct i, j, k has
    // multiplicity 6, e.g. λ = α₀ + α₁ + α₂ is the 11th–16th eigenvalue.
    let p = path(9);
    let l = kron_sum(&kron_sum(&p, &p), &p);
    let a = path_spectrum(9);
    let mut exact: Vec<f64> = Vec::new();
    for i in 0..9 {
        for j in 0..9 {
            for k in 0..9 {
                exact.push(a[i] + a[j] + a[k]);
            }
        }
    }
    exact.sort_by(f64::total_cmp);
    let nev = 20;
    let r = lanczos(l.view(), &Mass::Identity, nev, &cfg()).unwrap();
    assert_all_close(&r.eigenvalues[..nev], &exact[..nev], 1e-11, 1e-9, "cube λ");
    // Six equal values among the wanted ones: the multiplicity is resolved, not approximated.
    let six = r
        .eigenvalues
        .iter()
        .filter(|&&x| (x - (a[0] + a[1] + a[2])).abs() < 1e-9)
        .count();
    assert_eq!(six, 6);
}
