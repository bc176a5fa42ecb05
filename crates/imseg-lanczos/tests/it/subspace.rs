//! Subspace iteration from perturbed starts, factorization reuse across shifts.

use crate::common;
use common::*;
use imseg_lanczos::{
    Block, EigenError, Factorization, LanczosConfig, Mass, SubspaceConfig, Symbolic,
    lanczos_with_factorization, m_orthonormality_error, shifted, subspace_iteration,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Columns `0..p` of `x` plus noise of M-norm `eps` per column.
fn perturbed(x: &Block, mass: &[f64], p: usize, eps: f64, seed: u64) -> Block {
    let n = x.n_rows();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut cols = Vec::new();
    for j in 0..p {
        let noise: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let nn: f64 = noise
            .iter()
            .zip(mass)
            .map(|(a, m)| a * a * m)
            .sum::<f64>()
            .sqrt();
        cols.push(
            x.col(j)
                .iter()
                .zip(&noise)
                .map(|(a, b)| a + eps * b / nn)
                .collect(),
        );
    }
    Block::from_columns(n, &cols).unwrap()
}

#[test]
fn perturbed_exact_eigenvectors_converge_in_few_iterations() {
    let p = path(30);
    let l = kron_sum(&p, &path(24));
    let n = l.rows();
    let m = random_mass(n, 0.5, 2.0, 4);
    let mass = Mass::Diagonal(&m);
    let dense = imseg_lanczos::dense::generalized_eigen(l.view(), &mass).unwrap();
    let (nev, p) = (10, 20);
    let x0 = perturbed(&dense.eigenvectors, &m, p, 1e-3, 7);
    let fact = Factorization::of_shifted(l.view(), &mass, -1e-3).unwrap();
    let r =
        subspace_iteration(l.view(), &mass, &fact, &x0, nev, &SubspaceConfig::default()).unwrap();
    // From 1e-3 to 1e-10 with p = 2·nev on a 2D spectrum: 8 accelerated steps (measured), about
    // twice as many for plain subspace iteration.
    assert!(
        r.stats.iterations <= 8,
        "iterations {} history {:?}",
        r.stats.iterations,
        r.stats.residual_history
    );
    let mut plain = SubspaceConfig::default();
    plain.accelerate = false;
    let rp = subspace_iteration(l.view(), &mass, &fact, &x0, nev, &plain).unwrap();
    assert!(
        rp.stats.iterations > r.stats.iterations,
        "plain {} vs accelerated {}",
        rp.stats.iterations,
        r.stats.iterations
    );
    assert_eq!(r.stats.residual_history.len(), r.stats.iterations + 1);
    assert_eq!(r.stats.block_solves, r.stats.iterations);
    assert!(
        r.stats.solve_seconds > 0.0,
        "{} solves were timed",
        r.stats.block_solves
    );
    assert!(
        r.stats.residual_history[0] > 1e-6,
        "the start really is perturbed"
    );
    for k in 0..nev {
        assert_close(
            r.eigenvalues[k],
            dense.eigenvalues[k],
            1e-10,
            1e-9,
            &format!("λ{k}"),
        );
        assert!(r.residuals[k] <= 1e-10);
    }
    assert!(m_orthonormality_error(&r.eigenvectors, &mass).unwrap() < 1e-10);
}

#[test]
fn exact_start_needs_no_solve() {
    let l = path(200);
    let dense = imseg_lanczos::dense::generalized_eigen(l.view(), &Mass::Identity).unwrap();
    let fact = Factorization::of_shifted(l.view(), &Mass::Identity, -1e-2).unwrap();
    let x0 = dense.eigenvectors.columns(0, 6);
    let r = subspace_iteration(
        l.view(),
        &Mass::Identity,
        &fact,
        &x0,
        4,
        &SubspaceConfig::default(),
    )
    .unwrap();
    assert_eq!(r.stats.iterations, 0);
    assert_eq!(r.stats.solve_seconds, 0.0);
    assert_eq!(r.eigenvalues.len(), 4);
}

#[test]
fn random_start_converges_and_cap_reports_not_converged() {
    let l = cycle(300);
    let n = l.rows();
    let fact = Factorization::of_shifted(l.view(), &Mass::Identity, -1e-2).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let x0 = Block::from_col_major(
        n,
        12,
        (0..n * 12).map(|_| rng.gen_range(-1.0..1.0)).collect(),
    )
    .unwrap();
    let mut capped = SubspaceConfig::default();
    capped.max_iterations = 1;
    match subspace_iteration(l.view(), &Mass::Identity, &fact, &x0, 5, &capped) {
        Err(EigenError::NotConverged {
            nev: 5,
            n_converged,
            max_residual,
            partial,
        }) => {
            assert!(n_converged < 5 && max_residual > 1e-10);
            assert_eq!(partial.stats.iterations, 1);
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    let mut generous = SubspaceConfig::default();
    generous.max_iterations = 2000;
    let r = subspace_iteration(l.view(), &Mass::Identity, &fact, &x0, 5, &generous).unwrap();
    let exact = cycle_spectrum(n);
    for k in 0..5 {
        assert_close(r.eigenvalues[k], exact[k], 1e-10, 1e-8, &format!("λ{k}"));
    }
    // The history is the max wanted residual per step; it ends below the tolerance.
    assert!(*r.stats.residual_history.last().unwrap() <= 1e-10);
}

#[test]
fn symbolic_reused_for_two_shifts() {
    let l = random_spd(300, 600, 0.0, 5);
    let m = random_mass(300, 0.5, 1.5, 6);
    let mass = Mass::Diagonal(&m);
    let a1 = shifted(l.view(), &mass, -1e-3).unwrap();
    let a2 = shifted(l.view(), &mass, -0.5).unwrap();
    let sym = Symbolic::analyze(a1.view()).unwrap();
    let f1 = Factorization::new(&sym, a1.view()).unwrap();
    let f2 = Factorization::new(&sym, a2.view()).unwrap();
    let mut config = LanczosConfig::default();
    config.block_size = 4;
    let r1 = lanczos_with_factorization(l.view(), &mass, &f1, 8, &config).unwrap();
    let r2 = lanczos_with_factorization(l.view(), &mass, &f2, 8, &config).unwrap();
    assert_all_close(&r1.eigenvalues[..8], &r2.eigenvalues[..8], 1e-10, 1e-9, "λ");
    // A pattern that differs from the analyzed one is rejected, not misread.
    let other = shifted(path(300).view(), &mass, -1e-3).unwrap();
    assert!(matches!(
        Factorization::new(&sym, other.view()),
        Err(EigenError::InvalidInput(_))
    ));
}

#[test]
fn sparse_mass_pencil_matches_dense() {
    // A Galerkin-like SPD mass: I + 0.1·(path Laplacian), tridiagonal.
    let n = 220;
    let lp = path(n);
    let mut tri = sprs::TriMat::new((n, n));
    for (v, (i, j)) in lp.iter() {
        tri.add_triplet(i, j, 0.1 * v);
    }
    for i in 0..n {
        tri.add_triplet(i, i, 1.0);
    }
    let msp: sprs::CsMat<f64> = tri.to_csr();
    let l = random_spd(n, 300, 0.0, 8);
    let mass = Mass::Sparse(msp.view());
    let dense = imseg_lanczos::dense::generalized_eigen(l.view(), &mass).unwrap();
    let mut config = LanczosConfig::default();
    config.block_size = 4;
    let r = imseg_lanczos::lanczos(l.view(), &mass, 8, &config).unwrap();
    assert_all_close(
        &r.eigenvalues[..8],
        &dense.eigenvalues[..8],
        1e-10,
        1e-9,
        "λ",
    );
    assert!(m_orthonormality_error(&r.eigenvectors, &mass).unwrap() < 1e-10);
}

#[test]
fn multi_chunk_solve_is_bit_identical_on_one_and_two_threads() {
    // 110 × 100 grid: 11,000 rows, so the block kernels split every product into three row
    // chunks and two threads really share them.
    let l = kron_sum(&path(110), &path(100));
    let n = l.rows();
    let m = random_mass(n, 0.5, 1.5, 11);
    let mass = Mass::Diagonal(&m);
    let mut lc = LanczosConfig::default();
    lc.block_size = 4;
    let reference = imseg_lanczos::lanczos(l.view(), &mass, 12, &lc).unwrap();
    let x0 = perturbed(&reference.eigenvectors, &m, 12, 1e-3, 3);
    let fact = Factorization::of_shifted(l.view(), &mass, -1e-3).unwrap();
    let run =
        || subspace_iteration(l.view(), &mass, &fact, &x0, 6, &SubspaceConfig::default()).unwrap();
    let on = |t: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(run)
    };
    let (one, two) = (on(1), on(2));
    let bits = |r: &imseg_lanczos::Eigenpairs| {
        r.eigenvectors
            .as_slice()
            .iter()
            .chain(&r.eigenvalues)
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&one), bits(&two));
    for k in 0..6 {
        assert_close(
            one.eigenvalues[k],
            reference.eigenvalues[k],
            1e-10,
            1e-9,
            &format!("λ{k}"),
        );
        assert!(one.residuals[k] <= 1e-10, "residual {}", one.residuals[k]);
    }
    assert!(m_orthonormality_error(&one.eigenvectors, &mass).unwrap() < 1e-10);
}

/// `min_i |x_iᵀ M e_i|` over the columns of `x` and `e` (both M-orthonormal): 1 when each
/// computed vector is the reference eigenvector up to sign.
fn min_alignment(x: &Block, e: &Block, mass: &[f64]) -> f64 {
    (0..x.n_cols())
        .map(|i| {
            x.col(i)
                .iter()
                .zip(e.col(i))
                .zip(mass)
                .map(|((a, b), m)| a * b * m)
                .sum::<f64>()
                .abs()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn locking_solves_fewer_columns_and_matches_the_dense_pairs() {
    // A 30 × 23 grid with a random lumped mass: distinct eigenvalues (checked below), so each
    // computed eigenvector is comparable with the dense one.
    let l = kron_sum(&path(30), &path(23));
    let n = l.rows();
    let m = random_mass(n, 0.5, 2.0, 21);
    let mass = Mass::Diagonal(&m);
    let dense = imseg_lanczos::dense::generalized_eigen(l.view(), &mass).unwrap();
    let (nev, p) = (8, 12);
    for i in 1..=nev {
        let (a, b) = (dense.eigenvalues[i - 1], dense.eigenvalues[i]);
        assert!(b - a > 1e-3 * b, "λ{} and λ{i} must be distinct", i - 1);
    }
    // Equal noise on every column: the low pairs, whose rate (λ_i − σ)/(λ_{p+1} − σ) is best,
    // converge first and are locked while the rest go on.
    let x0 = perturbed(&dense.eigenvectors, &m, p, 1e-2, 5);
    let fact = Factorization::of_shifted(l.view(), &mass, -1e-3).unwrap();
    let mut config = SubspaceConfig::default();
    config.tol = 1e-9;
    let r = subspace_iteration(l.view(), &mass, &fact, &x0, nev, &config).unwrap();
    let s = &r.stats;
    // Locking and the soft-locked guards at work: fewer columns than steps × block.
    assert!(
        s.operator_applications < s.iterations * p,
        "{} column solves over {} steps of {p}",
        s.operator_applications,
        s.iterations
    );
    // The first step is plain and solves the whole block, the later ones at most the wanted.
    assert!(s.operator_applications <= p + (s.iterations - 1) * nev);
    assert_eq!(r.n_converged, nev);
    for k in 0..nev {
        // λ ≤ 8 and a residual of 1e-9·(|λ| + 1) bounds the eigenvalue error by its square over
        // the gap, far below these tolerances; the eigenvector error by residual / gap ≈ 1e-6.
        assert_close(
            r.eigenvalues[k],
            dense.eigenvalues[k],
            1e-11,
            1e-10,
            &format!("λ{k}"),
        );
        assert!(
            r.residuals[k] <= config.tol,
            "residual {k}: {}",
            r.residuals[k]
        );
    }
    let fresh = imseg_lanczos::residuals(l.view(), &mass, &r.eigenvalues, &r.eigenvectors).unwrap();
    assert!(
        fresh.iter().all(|&v| v <= config.tol),
        "fresh residuals {fresh:?}"
    );
    assert!(m_orthonormality_error(&r.eigenvectors, &mass).unwrap() < 1e-12);
    let align = min_alignment(&r.eigenvectors, &dense.eigenvectors.columns(0, nev), &m);
    assert!(
        1.0 - align < 1e-9,
        "alignment with the dense eigenvectors {align}"
    );

    // Solving the guards in every step as well: the same pairs for more columns.
    let mut every = config.clone();
    every.solve_guards = true;
    let e = subspace_iteration(l.view(), &mass, &fact, &x0, nev, &every).unwrap();
    assert!(
        e.stats.operator_applications > s.operator_applications,
        "guards every step {} vs first step only {}",
        e.stats.operator_applications,
        s.operator_applications
    );
    assert_all_close(
        &r.eigenvalues[..nev],
        &e.eigenvalues[..nev],
        1e-11,
        1e-10,
        "λ",
    );
}

#[test]
fn a_wanted_set_ending_inside_a_double_eigenvalue_converges() {
    // The 24 × 24 grid: 0, α₁ (twice), 2α₁, α₂ (twice), … with α_k = 2 − 2cos(πk/24). Five
    // wanted pairs end inside the double α₂, so the other copy is a guard vector that is not
    // solved for after the first step; the wanted copy must still converge, M-orthogonal to the
    // locked pairs below it.
    let l = kron_sum(&path(24), &path(24));
    let n = l.rows();
    let exact = grid_spectrum(24, 24);
    assert_close(exact[4], exact[5], 1e-14, 0.0, "α₂ is double");
    let dense = imseg_lanczos::dense::generalized_eigen(l.view(), &Mass::Identity).unwrap();
    let ones = vec![1.0; n];
    let (nev, p) = (5, 9);
    let x0 = perturbed(&dense.eigenvectors, &ones, p, 1e-2, 9);
    let fact = Factorization::of_shifted(l.view(), &Mass::Identity, -1e-3).unwrap();
    let r = subspace_iteration(
        l.view(),
        &Mass::Identity,
        &fact,
        &x0,
        nev,
        &SubspaceConfig::default(),
    )
    .unwrap();
    assert!(r.stats.operator_applications < r.stats.iterations * p);
    for k in 0..nev {
        assert_close(r.eigenvalues[k], exact[k], 1e-12, 1e-10, &format!("λ{k}"));
        assert!(r.residuals[k] <= 1e-10, "residual {k}: {}", r.residuals[k]);
    }
    assert!(m_orthonormality_error(&r.eigenvectors, &Mass::Identity).unwrap() < 1e-12);
}
