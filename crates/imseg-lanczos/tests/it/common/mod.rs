//! Test matrices with known spectra, built here (this crate knows no meshes).
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sprs::{CsMat, TriMat};

/// Laplacian of the path graph on `n` vertices: eigenvalues `2 − 2 cos(πk/n)`, k = 0..n.
pub fn path(n: usize) -> CsMat<f64> {
    let mut t = TriMat::new((n, n));
    for i in 0..n - 1 {
        t.add_triplet(i, i, 1.0);
        t.add_triplet(i + 1, i + 1, 1.0);
        t.add_triplet(i, i + 1, -1.0);
        t.add_triplet(i + 1, i, -1.0);
    }
    t.to_csr()
}

/// Laplacian of the cycle graph: eigenvalues `2 − 2 cos(2πk/n)` (doubly degenerate for 0 < k < n/2).
pub fn cycle(n: usize) -> CsMat<f64> {
    let mut t = TriMat::new((n, n));
    for i in 0..n {
        let j = (i + 1) % n;
        t.add_triplet(i, i, 1.0);
        t.add_triplet(j, j, 1.0);
        t.add_triplet(i, j, -1.0);
        t.add_triplet(j, i, -1.0);
    }
    t.to_csr()
}

fn eye(n: usize) -> CsMat<f64> {
    CsMat::eye(n)
}

/// Kronecker sum `A ⊕ B = A ⊗ I + I ⊗ B`: its eigenvalues are all sums `α_i + β_j`.
pub fn kron_sum(a: &CsMat<f64>, b: &CsMat<f64>) -> CsMat<f64> {
    let ia = eye(a.rows());
    let ib = eye(b.rows());
    let k1 = sprs::kronecker_product(a.view(), ib.view());
    let k2 = sprs::kronecker_product(ia.view(), b.view());
    (&k1 + &k2).to_csr()
}

/// Sorted exact spectrum of the path graph.
pub fn path_spectrum(n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| 2.0 - 2.0 * (std::f64::consts::PI * k as f64 / n as f64).cos())
        .collect()
}

/// Sorted exact spectrum of the cycle graph.
pub fn cycle_spectrum(n: usize) -> Vec<f64> {
    let mut v: Vec<f64> = (0..n)
        .map(|k| 2.0 - 2.0 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos())
        .collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Sorted spectrum of the a × b grid graph (path ⊕ path).
pub fn grid_spectrum(a: usize, b: usize) -> Vec<f64> {
    let pa = path_spectrum(a);
    let pb = path_spectrum(b);
    let mut v: Vec<f64> = pa
        .iter()
        .flat_map(|x| pb.iter().map(move |y| x + y))
        .collect();
    v.sort_by(f64::total_cmp);
    v
}

/// A random sparse SPD matrix: a weighted random graph Laplacian (connected through a path)
/// plus `shift` on the diagonal.
pub fn random_spd(n: usize, extra_edges: usize, shift: f64, seed: u64) -> CsMat<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t = TriMat::new((n, n));
    let add = |t: &mut TriMat<f64>, i: usize, j: usize, w: f64| {
        t.add_triplet(i, i, w);
        t.add_triplet(j, j, w);
        t.add_triplet(i, j, -w);
        t.add_triplet(j, i, -w);
    };
    for i in 0..n - 1 {
        let w = rng.gen_range(0.5..2.0);
        add(&mut t, i, i + 1, w);
    }
    for _ in 0..extra_edges {
        let i = rng.gen_range(0..n);
        let j = rng.gen_range(0..n);
        if i != j {
            let w = rng.gen_range(0.1..1.0);
            add(&mut t, i, j, w);
        }
    }
    for i in 0..n {
        t.add_triplet(i, i, shift);
    }
    t.to_csr()
}

/// Random positive diagonal mass in [lo, hi].
pub fn random_mass(n: usize, lo: f64, hi: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| rng.gen_range(lo..hi)).collect()
}

/// Diagonal matrix with the given entries.
pub fn diagonal(d: &[f64]) -> CsMat<f64> {
    let n = d.len();
    CsMat::new((n, n), (0..=n).collect(), (0..n).collect(), d.to_vec())
}

/// Block-diagonal union of two matrices (two disjoint components).
pub fn disjoint(a: &CsMat<f64>, b: &CsMat<f64>) -> CsMat<f64> {
    let (na, nb) = (a.rows(), b.rows());
    let mut t = TriMat::new((na + nb, na + nb));
    for (v, (i, j)) in a.iter() {
        t.add_triplet(i, j, *v);
    }
    for (v, (i, j)) in b.iter() {
        t.add_triplet(na + i, na + j, *v);
    }
    t.to_csr()
}

pub use imseg_testkit::{assert_all_close, assert_close};
