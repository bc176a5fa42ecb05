//! Subspace (block inverse) iteration with Rayleigh–Ritz and locking, seeded by a caller-supplied
//! block — the refinement step of a multiresolution eigensolve: eigenvectors computed on a coarse
//! mesh and prolongated to the fine one are already close, so a few block solves with one
//! factorization of the fine `L − σM` finish the job.
//!
//! Iteration: `Y ← (L − σM)⁻¹ M X_solve`, M-orthogonalize `Y` against the locked vectors,
//! Rayleigh–Ritz with `L` on `Y` (or on `[X_active, P, Y]`, accelerated, P the previous update
//! directions), lock the leading pairs whose residual meets the tolerance (hard locking: a locked
//! pair is neither solved for nor rotated again, and every new direction is M-orthogonalized
//! against it). Eigenvector `i` converges like `((λ_i − σ)/(λ_{p+1} − σ))^k` for a block of `p`
//! vectors, which is why guard vectors (`p > nev`) pay off. `X_solve` is the whole active block
//! in a plain step (always the first) and only its unconverged wanted columns in an accelerated
//! one: the guard Ritz vectors stay in the search space, rotated by each Rayleigh–Ritz, but get
//! no new directions of their own (soft locking of the guards, [`SubspaceConfig::solve_guards`]).
//! The solved columns, not the steps, are the cost that counts ([`SolveStats::operator_applications`]).
//!
//! Cost per step on #V rows: one block solve, one product `L·Y` of the new directions (four
//! columns per pass over `L`), a few Gram matrices and small right-multiplications of the search
//! space, all in buffers allocated once and chunk-parallel ([`crate::kernels`]). The images
//! `L·X` of the Ritz vectors are carried through the Rayleigh–Ritz rotations (orthonormal, so
//! they stay accurate) and give the residuals; the new directions get fresh products after
//! their orthogonalization (carrying them through that subtraction would cancel to noise), and
//! the final verdict on the wanted pairs is taken on fresh products too.
//!
//! References: H. Rutishauser, "Simultaneous iteration method for symmetric matrices", Numer.
//! Math. 16 (1970); Y. Saad, *Numerical Methods for Large Eigenvalue Problems*, 2nd ed. (SIAM
//! 2011), ch. 5 (subspace iteration, locking); K.-J. Bathe, E. L. Wilson, "Large eigenvalue
//! problems in dynamic analysis", J. Eng. Mech. 98 (1972) — the generalized (`L`, `M`) form;
//! A. V. Knyazev, "Toward the optimal preconditioned eigensolver: LOBPCG", SIAM J. Sci. Comput.
//! 23 (2001) — the accelerated search space `[X, P, T X]`; A. Stathopoulos, K. Wu, "A
//! block orthogonalization procedure with constant synchronization requirements", SIAM J. Sci.
//! Comput. 23 (2002) — SVQB, the orthonormalization inside the Rayleigh–Ritz step.

use crate::factor::Factorization;
use crate::kernels::{
    apply_csr, apply_m, copy, gram, m_gram, m_norms, residual_norms, rotate_in_place, sub_mul,
};
use crate::linalg::{col_m_norms, orth_against, orthonormalize_block, random_vec, sym_eig};
use crate::mass::MassOp;
use crate::residual::{check_block, count_accepted, normalize_signs, rounding_floor};
use crate::sparse::{Csr, Mass};
use crate::{Block, EigenError, Eigenpairs, SolveStats};
use faer::prelude::{Reborrow, ReborrowMut};
use faer::{Mat, MatMut, MatRef};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sprs::CsMatView;
use std::time::Instant;

/// Options of [`subspace_iteration`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct SubspaceConfig {
    /// Residual tolerance (see [`crate::residuals`]); default `1e-10`.
    pub tol: f64,
    /// Block inverse-iteration steps before giving up with [`EigenError::NotConverged`];
    /// default `50`.
    pub max_iterations: usize,
    /// Seed of the random vectors that replace linearly dependent columns; default `0x5eed`.
    pub seed: u64,
    /// Rayleigh–Ritz over `[X, P, (L − σM)⁻¹ M X]` (P: the previous update directions; up to
    /// 3p vectors, the LOBPCG search space with the shift-invert operator as preconditioner)
    /// instead of the new block alone.
    /// Same number of solves per step, fewer steps, Gram matrices up to nine times larger;
    /// after the first step that fails to halve the residual the iteration continues with plain
    /// steps. Default `true`.
    pub accelerate: bool,
    /// Whether accelerated steps also solve for the guard columns (the `p − nev` beyond the
    /// wanted ones). Default `false`: guard columns are solved in plain steps only (always the
    /// first), and afterwards stay in the Rayleigh–Ritz space as they are — soft-locked — so an
    /// accelerated step solves only the unconverged wanted columns. What the guards do for the
    /// wanted pairs, hold the eigendirections just above them out of the wanted Ritz vectors,
    /// they do to about their own accuracy after one step; solving them again saved at most one
    /// step in the refinements measured, for 36–91 % more column solves (crate README,
    /// "Locking").
    pub solve_guards: bool,
}

impl Default for SubspaceConfig {
    fn default() -> Self {
        SubspaceConfig {
            tol: 1e-10,
            max_iterations: 50,
            seed: 0x5eed,
            accelerate: true,
            solve_guards: false,
        }
    }
}

/// Refines the `nev` smallest eigenpairs of `L x = λ M x` from a start block `x0` (#V by p,
/// `nev ≤ p ≤ #V`; the `p − nev` extra columns are guard vectors that speed convergence) by block
/// inverse iteration with `factorization` of `A = L − σM` (σ below the wanted eigenvalues; the
/// caller factors once and may reuse it).
///
/// Returns the `nev` pairs ascending; `stats.iterations` counts block solves and
/// `stats.residual_history[k]` is the largest residual among the wanted pairs after step `k`
/// (entry 0: Rayleigh–Ritz of `x0` itself, so an exact start needs zero solves). The returned
/// residuals are recomputed from fresh products `L·x`.
/// [`EigenError::NotConverged`] carries the partial result when `max_iterations` is reached.
pub fn subspace_iteration(
    l: CsMatView<'_, f64>,
    mass: &Mass<'_>,
    factorization: &Factorization,
    x0: &Block,
    nev: usize,
    config: &SubspaceConfig,
) -> Result<Eigenpairs, EigenError> {
    let l = Csr::new(l, "L")?;
    let n = l.n;
    let m = MassOp::new(mass, n)?;
    check_inputs(x0, n, nev, factorization)?;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut stats = SolveStats {
        residual_floor: rounding_floor(&l, &m),
        ..SolveStats::default()
    };
    let mut space = SearchSpace::start(&l, &m, x0, config.accelerate, &mut rng);
    stats.residual_history.push(max_wanted(&space.res, nev));
    // The enlarged search space holds nearly parallel directions; once the residual is down to
    // the accuracy of the solves (about ε·κ(L − σM)), it stops helping and its rounding can
    // stall the residual, so a step that fails to halve the residual switches to plain steps.
    let mut stalled = false;
    loop {
        let out_of_steps = stats.iterations >= config.max_iterations;
        let locked = space.locked(&l, &m, nev, config.tol, stats.residual_floor, out_of_steps);
        if locked >= nev {
            break;
        }
        if out_of_steps {
            let partial = pack(space.s, &space.vals, &space.res, nev, config.tol, stats);
            return Err(EigenError::NotConverged {
                nev,
                n_converged: partial.n_converged,
                max_residual: max_wanted(&partial.residuals, nev),
                partial: Box::new(partial),
            });
        }
        // The first step is plain: the prolongated start carries large high-frequency errors
        // that a search space containing it would mix back into the Ritz vectors.
        let accelerate = config.accelerate && !stalled && stats.iterations > 0;
        // The columns to solve: a plain step replaces the active block by the Ritz vectors of
        // the new one, so it solves them all; an accelerated step solves the unconverged wanted
        // columns only (unless told otherwise), keeping the guard Ritz vectors in the
        // Rayleigh–Ritz space without new directions of their own.
        let solve = if accelerate && !config.solve_guards {
            nev - locked
        } else {
            space.p - locked
        };
        space.inverse_step(&m, factorization, locked, solve, accelerate, &mut stats);
        let theta = if accelerate {
            space.accelerated_ritz(&l, &m, locked, solve)
        } else {
            space.plain_ritz(&l, &m, locked)
        };
        space.take_ritz(&l, &m, locked, theta, &mut rng);

        let now = max_wanted(&space.res, nev);
        let before = stats
            .residual_history
            .last()
            .copied()
            .unwrap_or(f64::INFINITY);
        if accelerate && now > 0.5 * before {
            stalled = true;
        }
        stats.residual_history.push(now);
    }
    Ok(pack(
        space.s,
        &space.vals,
        &space.res,
        nev,
        config.tol,
        stats,
    ))
}

/// The start block's shape and entries and the factorization's size against the problem.
fn check_inputs(
    x0: &Block,
    n: usize,
    nev: usize,
    factorization: &Factorization,
) -> Result<(), EigenError> {
    let p = x0.n_cols();
    check_block(x0, n, p)?;
    crate::lanczos::check_nev(nev, n)?;
    if nev > p {
        return Err(EigenError::DimensionMismatch {
            what: "start block columns (must be at least nev)",
            expected: nev,
            found: p,
        });
    }
    if factorization.n() != n {
        return Err(EigenError::DimensionMismatch {
            what: "factorization dimension",
            expected: n,
            found: factorization.n(),
        });
    }
    if x0.as_slice().iter().any(|v| !v.is_finite()) {
        return Err(EigenError::InvalidInput(
            "start block has non-finite entries".into(),
        ));
    }
    Ok(())
}

/// The iteration's state: one search-space buffer `s` for the whole solve, columns
/// `[X_locked | X_active | P | Y]` — the p Ritz vectors X first, then (accelerated) the previous
/// update directions P, then the new block Y; `ls` holds L·X in the same columns and the
/// L-images of the orthogonalized new directions after them. Keeping X inside the search space
/// means the Rayleigh–Ritz rotation writes the new X (and P) in place, with no copies in or
/// out. `Block`s rather than `Mat::zeros`: a zeroed `Vec` comes from the allocator as untouched
/// pages, so the gigabyte of buffers at 1M vertices is not written twice.
struct SearchSpace {
    s: Block,
    ls: Block,
    /// Ritz vectors (block width).
    p: usize,
    /// Update directions P currently held after the Ritz vectors.
    p_cols: usize,
    /// Ritz values and residuals of the p Ritz vectors, ascending.
    vals: Vec<f64>,
    res: Vec<f64>,
}

impl SearchSpace {
    /// M-orthonormalizes the start block and takes its Ritz pairs. SVQB drops dependent
    /// columns; then the Gram–Schmidt path refills them with random vectors.
    fn start(
        l: &Csr<'_>,
        m: &MassOp<'_>,
        x0: &Block,
        accelerate: bool,
        rng: &mut ChaCha8Rng,
    ) -> Self {
        let (n, p) = (x0.n_rows(), x0.n_cols());
        let width = if accelerate { 3 * p } else { 2 * p };
        let mut s = Block::zeros(n, width);
        let mut ls = Block::zeros(n, width);
        copy(s.mat_mut().subcols_mut(0, p), x0.mat());
        let norms0 = m_norms(m, x0.mat());
        let floors: Vec<f64> = norms0.iter().map(|v| 1e-10 * v).collect();
        let (rank, _) = svqb(m, s.mat_mut().subcols_mut(0, p), None, &floors, None);
        if rank < p {
            let mut w = x0.mat().to_owned();
            let empty = Mat::<f64>::zeros(n, 0);
            orthonormalize_block(m, empty.as_ref(), &mut w, &norms0, rng);
            copy(s.mat_mut().subcols_mut(0, p), w.as_ref());
        }
        apply_csr(l, s.mat().subcols(0, p), ls.mat_mut().subcols_mut(0, p));
        let vals = rayleigh_ritz_orthonormal(
            s.mat_mut().subcols_mut(0, p),
            ls.mat_mut().subcols_mut(0, p),
            p,
        );
        let res = residual_norms(m, s.mat().subcols(0, p), ls.mat().subcols(0, p), &vals);
        Self {
            s,
            ls,
            p,
            p_cols: 0,
            vals,
            res,
        }
    }

    /// How many leading pairs meet the tolerance. When that is all the wanted ones, or no step
    /// is left, the verdict comes from fresh products: the carried L-images drift by rounding
    /// over the rotations.
    fn locked(
        &mut self,
        l: &Csr<'_>,
        m: &MassOp<'_>,
        nev: usize,
        tol: f64,
        floor: f64,
        out_of_steps: bool,
    ) -> usize {
        let mut locked = count_accepted(&self.res, &self.vals, tol, floor).min(self.p);
        if locked >= nev || out_of_steps {
            refresh(l, m, &self.s, &mut self.ls, &self.vals, &mut self.res, nev);
            locked = count_accepted(&self.res, &self.vals, tol, floor).min(self.p);
        }
        locked
    }

    /// Inverse iteration on the first `active` unlocked columns only: `Y = A⁻¹ M X[locked ..
    /// locked + active]`, written after P when accelerating (P is dropped otherwise).
    fn inverse_step(
        &mut self,
        m: &MassOp<'_>,
        factorization: &Factorization,
        locked: usize,
        active: usize,
        accelerate: bool,
        stats: &mut SolveStats,
    ) {
        if !accelerate {
            self.p_cols = 0;
        }
        let y0 = self.p + self.p_cols;
        let (xs, mut rest) = self.s.mat_mut().split_at_col_mut(y0);
        let mut y = rest.rb_mut().subcols_mut(0, active);
        apply_m(m, xs.rb().subcols(locked, active), y.rb_mut());
        let t = Instant::now();
        factorization.solve_mat_in_place(y);
        stats.solve_seconds += t.elapsed().as_secs_f64();
        stats.iterations += 1;
        stats.block_solves += 1;
        stats.operator_applications += active;
    }

    /// Rayleigh–Ritz over `[X_active, P, Y]`: the Ritz vectors are at least as good as over Y
    /// alone, and the update directions P add CG-like momentum (Knyazev 2001). P is kept across
    /// locking: its locked directions are removed by the orthogonalization. Writes
    /// `X_new = [X_active, D]·U` and `P_new = D·U_D` (the part along the new directions D) in
    /// place into the X and P columns; returns the Ritz values. Y holds `solved` columns, which
    /// may be fewer than the active Ritz vectors (the guards were not solved): every active
    /// Ritz vector is still rotated within the whole space.
    fn accelerated_ritz(
        &mut self,
        l: &Csr<'_>,
        m: &MassOp<'_>,
        locked: usize,
        solved: usize,
    ) -> Vec<f64> {
        let (p, active) = (self.p, self.p - locked);
        let y0 = p + self.p_cols;
        let (s, ls) = (&mut self.s, &mut self.ls);
        let rank = orthonormalize_against(m, s.mat_mut().subcols_mut(0, y0 + solved), p);
        apply_csr(
            l,
            s.mat().subcols(p, rank),
            ls.mat_mut().subcols_mut(p, rank),
        );
        let q = active + rank;
        let (theta, u) = ritz_known_head(
            s.mat().subcols(locked, q),
            ls.mat().subcols(locked, q),
            &self.vals[locked..],
            active,
        );
        self.p_cols = active.min(rank);
        let r = theta.len();
        let w = Mat::<f64>::from_fn(q, r + self.p_cols, |i, j| {
            if j < r {
                u[(i, j)]
            } else if i >= active {
                u[(i, j - r)]
            } else {
                0.0
            }
        });
        rotate_in_place(s.mat_mut().subcols_mut(locked, q), w.as_ref());
        rotate_in_place(ls.mat_mut().subcols_mut(locked, q), u.as_ref());
        theta
    }

    /// Rayleigh–Ritz over the new block alone, after classical Gram–Schmidt twice against the
    /// locked vectors (Giraud et al. 2005); the Ritz vectors replace the active ones. Returns
    /// the Ritz values.
    fn plain_ritz(&mut self, l: &Csr<'_>, m: &MassOp<'_>, locked: usize) -> Vec<f64> {
        let (p, active) = (self.p, self.p - locked);
        let (mut xs, mut ys) = self.s.mat_mut().split_at_col_mut(p);
        let (mut lxs, mut lys) = self.ls.mat_mut().split_at_col_mut(p);
        let mut sy = ys.rb_mut().subcols_mut(0, active);
        orth_against_passes(m, xs.rb().subcols(0, locked), sy.rb_mut(), 2);
        apply_csr(l, sy.rb(), lys.rb_mut().subcols_mut(0, active));
        let (rank, _) = svqb(
            m,
            sy.rb_mut(),
            Some(lys.rb_mut().subcols_mut(0, active)),
            &vec![0.0; active],
            None,
        );
        let theta = rayleigh_ritz_orthonormal(
            ys.rb_mut().subcols_mut(0, rank),
            lys.rb_mut().subcols_mut(0, rank),
            active,
        );
        let r = theta.len();
        copy(xs.rb_mut().subcols_mut(locked, r), ys.rb().subcols(0, r));
        copy(lxs.rb_mut().subcols_mut(locked, r), lys.rb().subcols(0, r));
        theta
    }

    /// Takes the active block's new Ritz values `theta` with their residuals, sorted in with
    /// the locked pairs. If the search space lost rank (a degenerate start or a solve at
    /// rounding level), random columns M-orthogonal to the rest fill it first, then
    /// Rayleigh–Ritz of the active block.
    fn take_ritz(
        &mut self,
        l: &Csr<'_>,
        m: &MassOp<'_>,
        locked: usize,
        mut theta: Vec<f64>,
        rng: &mut ChaCha8Rng,
    ) {
        let (p, active) = (self.p, self.p - locked);
        if theta.len() < active {
            refill(
                l,
                m,
                &mut self.s,
                &mut self.ls,
                p,
                locked + theta.len(),
                rng,
            );
            self.p_cols = 0;
            theta = rayleigh_ritz_orthonormal(
                self.s.mat_mut().subcols_mut(locked, active),
                self.ls.mat_mut().subcols_mut(locked, active),
                active,
            );
        }
        let res_a = residual_norms(
            m,
            self.s.mat().subcols(locked, theta.len()),
            self.ls.mat().subcols(locked, theta.len()),
            &theta,
        );
        self.vals.truncate(locked);
        self.vals.extend_from_slice(&theta);
        self.res.truncate(locked);
        self.res.extend_from_slice(&res_a);
        sort_pairs(&mut self.vals, &mut self.res, &mut self.s, &mut self.ls);
    }
}

/// M-orthonormalizes the new directions `D = s[:, p..]` against the M-orthonormal `X =
/// s[:, ..p]` and among themselves, in place; returns their rank r (the first r columns of D
/// are the result).
///
/// Gram–Schmidt against `X`, then SVQB. Near convergence the new directions are tiny remainders
/// of nearly parallel vectors: removing the parallel part by Gram–Schmidt keeps them accurate,
/// whereas an eigendecomposition of the raw Gram matrix would square their condition and drop
/// them (for the same reason the caller computes their L-images afresh). One Gram–Schmidt pass
/// leaves about ε·‖d‖/‖remainder‖ along `X`, below 1e-12 unless a remainder shrank past 1e-4
/// of its norm; SVQB scales that rounding up with the remainder, so then a second pass follows,
/// and the two passes with SVQB's normalization between them are classical Gram–Schmidt twice
/// ("twice is enough", Giraud et al. 2005). The second pass moves the columns by ~1e-12 only,
/// so they stay M-orthonormal among themselves unless the first SVQB was ill conditioned, in
/// which case SVQB runs once more. `[X D]ᵀ M D` comes from one pass over the block (X's
/// coefficients and D's norms), and D's Gram matrix after the subtraction serves both the
/// shrink test and the first SVQB.
fn orthonormalize_against(m: &MassOp<'_>, s: MatMut<'_, f64>, p: usize) -> usize {
    let w = s.ncols() - p;
    let g = m_gram(m, s.rb(), s.rb().subcols(p, w));
    let norms0: Vec<f64> = (0..w).map(|j| g[(p + j, j)].max(0.0).sqrt()).collect();
    let (x, mut d) = s.split_at_col_mut(p);
    sub_mul(d.rb_mut(), x.rb(), g.as_ref().subrows(0, p));
    let g2 = m_gram(m, d.rb(), d.rb());
    let shrunk = norms0.iter().enumerate().any(|(j, &before)| {
        let now = g2[(j, j)].max(0.0).sqrt();
        now > 1e-10 * before && now < 1e-4 * before
    });
    let floors: Vec<f64> = norms0.iter().map(|v| 1e-10 * v).collect();
    let (rank, well_conditioned) = svqb(m, d.rb_mut(), None, &floors, Some(g2));
    if well_conditioned && !shrunk {
        return rank;
    }
    let mut d = d.subcols_mut(0, rank);
    orth_against_passes(m, x.rb(), d.rb_mut(), 1);
    if well_conditioned {
        return rank;
    }
    svqb(m, d, None, &vec![0.0; rank], None).0
}

/// `passes` rounds of `S ← S − V (VᵀMS)`.
fn orth_against_passes(m: &MassOp<'_>, v: MatRef<'_, f64>, mut s: MatMut<'_, f64>, passes: usize) {
    if v.ncols() == 0 || s.ncols() == 0 {
        return;
    }
    for _ in 0..passes {
        let c = m_gram(m, v, s.rb());
        sub_mul(s.rb_mut(), v, c.as_ref());
    }
}

/// SVQB M-orthonormalization of `s` (n by q) in place, with `ls` (its L-images, when given)
/// following: columns whose M-norm is at most `floors[j]` are left out, as are directions of the
/// scaled Gram matrix below `1e-12` of its largest eigenvalue. Returns the rank r; the first r
/// columns of `s` are then M-orthonormal. An ill-conditioned Gram matrix gets a second pass over
/// the rotated block (then well conditioned), so the result is orthonormal to rounding. The flag
/// says whether the first Gram matrix was well conditioned (smallest kept eigenvalue above
/// `1e-8` of the largest). `gram`, when given, is the caller's `sᵀMs` for the first pass.
fn svqb(
    m: &MassOp<'_>,
    mut s: MatMut<'_, f64>,
    mut ls: Option<MatMut<'_, f64>>,
    floors: &[f64],
    mut gram: Option<Mat<f64>>,
) -> (usize, bool) {
    let mut rank = s.ncols();
    let mut first_well_conditioned = true;
    for pass in 0..2 {
        let q = rank;
        let mut sv = s.rb_mut().subcols_mut(0, q);
        let g = gram.take().unwrap_or_else(|| m_gram(m, sv.rb(), sv.rb()));
        let d: Vec<f64> = (0..q)
            .map(|j| {
                let gjj = g[(j, j)];
                let floor = if pass == 0 { floors[j] } else { 0.0 };
                if gjj.is_finite() && gjj > 0.0 && gjj.sqrt() > floor {
                    1.0 / gjj.sqrt()
                } else {
                    0.0
                }
            })
            .collect();
        let gs = Mat::<f64>::from_fn(q, q, |i, j| g[(i, j)] * d[i] * d[j]);
        let (lam, qv) = sym_eig(gs.as_ref());
        let top = lam.last().copied().unwrap_or(0.0);
        // Largest eigenvalues first, so the best-determined directions lead.
        let kept: Vec<usize> = (0..q)
            .rev()
            .filter(|&j| top > 0.0 && lam[j] > 1e-12 * top)
            .collect();
        let t = Mat::<f64>::from_fn(q, kept.len(), |i, c| {
            d[i] * qv[(i, kept[c])] / lam[kept[c]].sqrt()
        });
        rotate_in_place(sv.rb_mut(), t.as_ref());
        if let Some(l) = ls.as_mut() {
            rotate_in_place(l.rb_mut().subcols_mut(0, q), t.as_ref());
        }
        rank = kept.len();
        let well_conditioned = kept.last().is_none_or(|&j| lam[j] > 1e-8 * top);
        if pass == 0 {
            first_well_conditioned = well_conditioned;
        }
        if well_conditioned {
            break;
        }
    }
    (rank, first_well_conditioned)
}

/// Rayleigh–Ritz on an M-orthonormal search space `s` (n by q) with `ls = L·s`: overwrites the
/// first `min(keep, q)` columns of `s` and `ls` with the lowest Ritz vectors and their L-images
/// and returns their Ritz values, ascending.
fn rayleigh_ritz_orthonormal(s: MatMut<'_, f64>, ls: MatMut<'_, f64>, keep: usize) -> Vec<f64> {
    let k = gram(s.rb(), ls.rb());
    ritz_rotate(k.as_ref(), s, ls, keep)
}

/// The Rayleigh–Ritz of an M-orthonormal `s = [X_a, R]` with `ls = L·s`, whose first
/// `theta.len()` columns are Ritz vectors with values `theta`: that block of `sᵀ L s` is
/// `diag(theta)` (to rounding), so only the columns against `R` are formed, a third less work
/// than the full Gram matrix. Returns the lowest `min(keep, q)` Ritz values and their
/// coefficients `U` (q by that many), for the caller to rotate with.
fn ritz_known_head(
    s: MatRef<'_, f64>,
    ls: MatRef<'_, f64>,
    theta: &[f64],
    keep: usize,
) -> (Vec<f64>, Mat<f64>) {
    let (q, a) = (s.ncols(), theta.len());
    let tail = gram(s, ls.subcols(a, q - a));
    let k = Mat::<f64>::from_fn(q, q, |i, j| match (i < a, j < a) {
        (true, true) => {
            if i == j {
                theta[i]
            } else {
                0.0
            }
        }
        (_, false) => tail[(i, j - a)],
        (false, true) => tail[(j, i - a)],
    });
    let (vals, u) = sym_eig(k.as_ref());
    let r = keep.min(q);
    (vals[..r].to_vec(), u.as_ref().subcols(0, r).to_owned())
}

/// Eigen-decomposes the projected `k = sᵀ L s` and rotates `s` and `ls` onto its lowest
/// `min(keep, q)` eigenvectors; returns their values.
fn ritz_rotate(
    k: MatRef<'_, f64>,
    mut s: MatMut<'_, f64>,
    mut ls: MatMut<'_, f64>,
    keep: usize,
) -> Vec<f64> {
    let (vals, u) = sym_eig(k);
    let r = keep.min(s.ncols());
    let w = u.as_ref().subcols(0, r);
    rotate_in_place(s.rb_mut(), w);
    rotate_in_place(ls.rb_mut(), w);
    vals[..r].to_vec()
}

/// Replaces columns `keep .. p` of `x` by random vectors M-orthonormal to columns `0 .. keep`
/// and among themselves, with fresh L-images in `lx`.
fn refill(
    l: &Csr<'_>,
    m: &MassOp<'_>,
    x: &mut Block,
    lx: &mut Block,
    p: usize,
    keep: usize,
    rng: &mut ChaCha8Rng,
) {
    let n = x.n_rows();
    let missing = p - keep;
    if missing == 0 {
        return;
    }
    let mut w = Mat::<f64>::zeros(n, missing);
    for j in 0..missing {
        random_vec(rng, n, w.col_as_slice_mut(j));
    }
    let basis = x.mat().subcols(0, keep).to_owned();
    let norms0 = col_m_norms(m, w.as_ref());
    orth_against(m, basis.as_ref(), w.as_mut());
    orthonormalize_block(m, basis.as_ref(), &mut w, &norms0, rng);
    x.mat_mut().subcols_mut(keep, missing).copy_from(w.as_ref());
    apply_csr(
        l,
        x.mat().subcols(keep, missing),
        lx.mat_mut().subcols_mut(keep, missing),
    );
}

/// Sorts the pairs ascending by value (stable), permuting the leading `vals.len()` columns of
/// `x` and `lx` alike. Locked pairs usually stay first, so this is almost always the identity
/// and copies nothing.
fn sort_pairs(vals: &mut Vec<f64>, res: &mut Vec<f64>, x: &mut Block, lx: &mut Block) {
    let mut order: Vec<usize> = (0..vals.len()).collect();
    order.sort_by(|&a, &b| vals[a].total_cmp(&vals[b]));
    if order.iter().enumerate().all(|(i, &o)| i == o) {
        return;
    }
    *vals = order.iter().map(|&o| vals[o]).collect();
    *res = order.iter().map(|&o| res[o]).collect();
    let xs = x.columns(0, order.len());
    let lxs = lx.columns(0, order.len());
    for (dst, &src) in order.iter().enumerate() {
        x.col_mut(dst).copy_from_slice(xs.col(src));
        lx.col_mut(dst).copy_from_slice(lxs.col(src));
    }
}

fn max_wanted(res: &[f64], nev: usize) -> f64 {
    res.iter().take(nev).fold(0.0f64, |a, &r| a.max(r))
}

/// Recomputes `L·x` and the residuals of the first `nev` pairs.
fn refresh(
    l: &Csr<'_>,
    m: &MassOp<'_>,
    x: &Block,
    lx: &mut Block,
    vals: &[f64],
    res: &mut [f64],
    nev: usize,
) {
    apply_csr(l, x.mat().subcols(0, nev), lx.mat_mut().subcols_mut(0, nev));
    let fresh = residual_norms(
        m,
        x.mat().subcols(0, nev),
        lx.mat().subcols(0, nev),
        &vals[..nev],
    );
    res[..nev].copy_from_slice(&fresh);
}

/// The first `nev` pairs, eigenvectors sign-normalized (largest-magnitude entry positive). The
/// Ritz block is consumed: its first `nev` columns become the eigenvectors without a copy.
fn pack(
    mut x: Block,
    vals: &[f64],
    res: &[f64],
    nev: usize,
    tol: f64,
    stats: SolveStats,
) -> Eigenpairs {
    x.truncate_cols(nev);
    let mut eigenvectors = x;
    normalize_signs(&mut eigenvectors);
    Eigenpairs {
        eigenvalues: vals[..nev].to_vec(),
        eigenvectors,
        residuals: res[..nev].to_vec(),
        n_converged: count_accepted(&res[..nev], &vals[..nev], tol, stats.residual_floor),
        stats,
    }
}
