//! Benchmark: factorization, 40-pair Lanczos, 10-pair subspace iteration from a perturbed start,
//! and faer's own Krylov–Schur (`partial_self_adjoint_eigen`) on the same shift-invert operator.
//!
//! Pencil: the n×n grid graph Laplacian (a 2D Neumann Laplacian up to scale) with a lumped mass
//! `M_ii = h²·U(0.5, 1.5)`, `h = 1/side`, so the eigenvalues are O(1)–O(100) like a mesh's.
//! Run: `cargo bench -p imseg-lanczos --bench eigen -- [sides…] [--faer]` (default sides 100 316).
//! Prints medians (of 3 runs below 1M nodes, 1 run at 1M) and the process peak RSS (VmHWM).
#![allow(clippy::print_stdout)]

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::LinOp;
use faer::{MatMut, MatRef, Par};
use imseg_lanczos::{
    Block, Factorization, LanczosConfig, Mass, SubspaceConfig, Symbolic,
    lanczos_with_factorization, shifted, subspace_iteration,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sprs::{CsMat, TriMat};
use std::time::Instant;

fn grid(side: usize) -> CsMat<f64> {
    let n = side * side;
    let mut t = TriMat::with_capacity((n, n), 10 * n);
    let id = |i: usize, j: usize| i * side + j;
    for i in 0..side {
        for j in 0..side {
            let mut edge = |a: usize, b: usize| {
                t.add_triplet(a, a, 1.0);
                t.add_triplet(b, b, 1.0);
                t.add_triplet(a, b, -1.0);
                t.add_triplet(b, a, -1.0);
            };
            if i + 1 < side {
                edge(id(i, j), id(i + 1, j));
            }
            if j + 1 < side {
                edge(id(i, j), id(i, j + 1));
            }
        }
    }
    t.to_csr()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Process CPU seconds (user + system) from /proc/self/stat: robust to other tenants' load,
/// since everything here runs on one thread.
fn cpu_s() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    let tick = |i: usize| {
        f.get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (tick(11) + tick(12)) / 100.0
}

/// Wall and CPU seconds of `f`.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (t, c) = (Instant::now(), cpu_s());
    let out = f();
    (out, t.elapsed().as_secs_f64(), cpu_s() - c)
}

fn peak_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|k| k.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// `M^{1/2} (L − σM)⁻¹ M^{1/2}` for faer's Krylov–Schur.
#[derive(Debug)]
struct ShiftInvert<'a> {
    fact: &'a Factorization,
    sqrt_m: Vec<f64>,
}

impl LinOp<f64> for ShiftInvert<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.sqrt_m.len()
    }
    fn ncols(&self) -> usize {
        self.sqrt_m.len()
    }
    fn apply(
        &self,
        mut out: MatMut<'_, f64>,
        rhs: MatRef<'_, f64>,
        _par: Par,
        _stack: &mut MemStack,
    ) {
        let n = self.sqrt_m.len();
        let mut b = Block::zeros(n, rhs.ncols());
        for j in 0..rhs.ncols() {
            let c = b.col_mut(j);
            for i in 0..n {
                c[i] = rhs[(i, j)] * self.sqrt_m[i];
            }
        }
        self.fact.solve_in_place(&mut b);
        for j in 0..rhs.ncols() {
            let c = b.col(j);
            for i in 0..n {
                out[(i, j)] = c[i] * self.sqrt_m[i];
            }
        }
    }
    fn conj_apply(
        &self,
        out: MatMut<'_, f64>,
        rhs: MatRef<'_, f64>,
        par: Par,
        stack: &mut MemStack,
    ) {
        self.apply(out, rhs, par, stack)
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let with_faer = args.iter().any(|a| a == "--faer");
    let mut sides: Vec<usize> = args.iter().filter_map(|a| a.parse().ok()).collect();
    if sides.is_empty() {
        sides = vec![100, 316];
    }
    for side in sides {
        let n = side * side;
        let reps = if n >= 500_000 { 1 } else { 3 };
        let l = grid(side);
        let h2 = 1.0 / (side * side) as f64;
        let mut rng = ChaCha8Rng::seed_from_u64(side as u64);
        let m: Vec<f64> = (0..n).map(|_| h2 * rng.gen_range(0.5..1.5)).collect();
        let mass = Mass::Diagonal(&m);
        let sigma =
            -1e-2 * (l.diag().data().iter().sum::<f64>()) / (n as f64 * m.iter().sum::<f64>());
        let a = shifted(l.view(), &mass, sigma).unwrap();
        println!(
            "== grid {side}x{side}: n = {n}, nnz(L) = {}, sigma = {sigma:.4e}",
            l.nnz()
        );

        let (mut t_sym, mut t_num, mut c_fac) = (Vec::new(), Vec::new(), Vec::new());
        let mut fact = None;
        for _ in 0..reps {
            let (t0, c0) = (Instant::now(), cpu_s());
            let sym = Symbolic::analyze(a.view()).unwrap();
            t_sym.push(t0.elapsed().as_secs_f64());
            let t1 = Instant::now();
            let f = Factorization::new(&sym, a.view()).unwrap();
            t_num.push(t1.elapsed().as_secs_f64());
            c_fac.push(cpu_s() - c0);
            fact = Some((sym, f));
        }
        let (sym, fact) = fact.unwrap();
        println!(
            "factorization: symbolic {:.4} s, numeric {:.4} s wall ({:.2} s CPU together), factor values {} (supernodal: {})",
            median(t_sym),
            median(t_num),
            median(c_fac),
            sym.factor_len(),
            sym.is_supernodal()
        );
        let mut rhs = Block::zeros(n, 40);
        for v in rhs.as_mut_slice() {
            *v = rng.gen_range(-1.0..1.0);
        }
        let t = Instant::now();
        fact.solve_in_place(&mut rhs);
        println!("40-column solve: {:.4} s", t.elapsed().as_secs_f64());

        let config = LanczosConfig::default();
        let (mut times, mut cpus) = (Vec::new(), Vec::new());
        let mut last = None;
        for _ in 0..reps {
            let (r, w, c) =
                timed(|| lanczos_with_factorization(l.view(), &mass, &fact, 40, &config).unwrap());
            times.push(w);
            cpus.push(c);
            last = Some(r);
        }
        let r = last.unwrap();
        let lanczos_time = median(times);
        let lanczos_cpu = median(cpus);
        println!(
            "lanczos 40 pairs (b = {}): {:.4} s wall, {lanczos_cpu:.2} s CPU (+ factorization), {} operator applications in {} block solves, {} restarts, {} deflation checks, max residual {:.2e}, λ₁..λ₄ = {:.5?}, λ₄₀ = {:.5}",
            config.block_size,
            lanczos_time,
            r.stats.operator_applications,
            r.stats.block_solves,
            r.stats.restarts,
            r.stats.deflation_checks,
            r.residuals.iter().fold(0.0f64, |a, &b| a.max(b)),
            &r.eigenvalues[..4],
            r.eigenvalues[39]
        );

        // Subspace iteration: 10 wanted + 10 guard vectors, perturbed by 1e-3 (M-norm) noise.
        let p = 20;
        let mut cols = Vec::new();
        for j in 0..p {
            let noise: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let nn = noise
                .iter()
                .zip(&m)
                .map(|(a, w)| a * a * w)
                .sum::<f64>()
                .sqrt();
            cols.push(
                r.eigenvectors
                    .col(j)
                    .iter()
                    .zip(&noise)
                    .map(|(x, e)| x + 1e-3 * e / nn)
                    .collect(),
            );
        }
        let x0 = Block::from_columns(n, &cols).unwrap();
        let (mut times, mut cpus) = (Vec::new(), Vec::new());
        let mut last = None;
        for _ in 0..reps {
            let (s, w, c) = timed(|| {
                subspace_iteration(l.view(), &mass, &fact, &x0, 10, &SubspaceConfig::default())
                    .unwrap()
            });
            times.push(w);
            cpus.push(c);
            last = Some(s);
        }
        let s = last.unwrap();
        println!(
            "subspace 10 pairs (p = 20) from 1e-3 perturbation: {:.4} s wall, {:.2} s CPU, {} iterations, {} operator applications, max residual {:.2e}",
            median(times),
            median(cpus),
            s.stats.iterations,
            s.stats.operator_applications,
            s.residuals.iter().fold(0.0f64, |a, &b| a.max(b))
        );

        if with_faer && n <= 20_000 {
            let op = ShiftInvert {
                fact: &fact,
                sqrt_m: m.iter().map(|x| x.sqrt()).collect(),
            };
            let params = faer::matrix_free::eigen::PartialEigenParams {
                min_dim: 80,
                max_dim: 160,
                ..Default::default()
            };
            let v0 = faer::Col::<f64>::from_fn(n, |i| 1.0 + (i % 7) as f64 * 0.1);
            let mut vecs = faer::Mat::<f64>::zeros(n, 40);
            let mut vals = vec![0.0; 40];
            let req = faer::matrix_free::eigen::partial_self_adjoint_eigen_scratch(
                &op,
                40,
                Par::Seq,
                params,
            );
            let mut buf = MemBuffer::new(req);
            let (t, c) = (Instant::now(), cpu_s());
            let info = faer::matrix_free::eigen::partial_self_adjoint_eigen(
                vecs.as_mut(),
                &mut vals,
                &op,
                v0.as_ref(),
                1e-10,
                Par::Seq,
                MemStack::new(&mut buf),
                params,
            );
            let tf = t.elapsed().as_secs_f64();
            let cf = cpu_s() - c;
            let mut lam: Vec<f64> = vals.iter().map(|mu| sigma + 1.0 / mu).collect();
            lam.sort_by(f64::total_cmp);
            let err = lam
                .iter()
                .zip(&r.eigenvalues)
                .map(|(a, b)| (a - b).abs() / (b.abs() + 1.0))
                .fold(0.0f64, f64::max);
            println!(
                "faer partial_self_adjoint_eigen 40 pairs (min 80 / max 160): {tf:.4} s wall, {cf:.2} s CPU, {} converged, max |Δλ|/(|λ|+1) vs ours {err:.1e}; ours is {:.1}x faster (wall), {:.1}x (CPU)",
                info.n_converged_eigen,
                tf / lanczos_time,
                cf / lanczos_cpu
            );
        }
        println!("peak RSS so far: {:.0} MiB", peak_mib());
    }
}
