//! Multi-column solves with a supernodal Cholesky factor `A = LLᵀ`, split along the elimination
//! tree into two halves that run side by side.
//!
//! A solve with a large factor is bound by reading the factor from memory. Splitting the
//! right-hand side's columns between two threads (the earlier scheme) makes each thread read the
//! whole factor; splitting the *tree* makes each read half of it: two disjoint sets of subtrees
//! (the bins) are eliminated in parallel, their updates to the rows of the remaining ancestors
//! (the top) collected in two private buffers and added afterwards, and the top, which ends in
//! the nested-dissection separators and is small, is solved on one thread. The backward sweep
//! runs the other way round: the top first, then both bins reading it.
//!
//! The plan is a function of the factor's structure alone, and both halves run the same
//! arithmetic whether rayon runs them on one thread or two, so results are bit-identical on any
//! pool (they differ from faer's sequential solve only in the order in which the updates to the
//! top rows are added).
//!
//! For the work layout the columns are relabelled once: bin 0's subtrees, then bin 1's, then the
//! top, each in the factor's (post)order. Every supernode's pattern still lists only later
//! rows (a subtree's ancestors lie in the subtree or in the top), so the factor's dense blocks are
//! used as they are, with remapped row indices.
//!
//! References: A. George, J. W. H. Liu, E. Ng, "Communication results for parallel sparse
//! Cholesky factorization on a hypercube", Parallel Comput. 10 (1989) — subtree-to-processor
//! mapping; T. A. Davis, *Direct Methods for Sparse Linear Systems* (SIAM 2006), ch. 4.

use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::prelude::{Reborrow, ReborrowMut};
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use faer::{Accum, MatMut, MatRef, Par};
use rayon::prelude::*;

/// Rows per task of the permutations in and out of the work layout.
const PERMUTE_CHUNK: usize = 8192;

/// Column `j` of a column-major block as a slice.
fn col(m: MatRef<'_, f64>, j: usize) -> &[f64] {
    m.col(j)
        .try_as_col_major()
        .expect("blocks are column-major")
        .as_slice()
}

/// The schedule of a tree-split solve (see the module documentation).
#[derive(Debug)]
pub(crate) struct TreeSolve {
    n: usize,
    /// Work row of each original (caller's) row, and the original row of each work row.
    to_work: Vec<u32>,
    from_work: Vec<u32>,
    /// Supernodes of each bin and of the top, in elimination order.
    bins: [Vec<u32>; 2],
    top: Vec<u32>,
    /// First work row of bin 1 and of the top (bin 0 starts at 0).
    bin1_start: usize,
    top_start: usize,
    /// First work row of each supernode.
    start: Vec<usize>,
    /// Remapped pattern rows, laid out like faer's `row_idx`.
    pattern: Vec<u32>,
    /// How many of each supernode's pattern rows lie in its own bin (the rest are top rows).
    local: Vec<u32>,
    /// Longest pattern, for the update buffer.
    max_pattern: usize,
}

/// Work of a supernode in the solve: its stored values (each read once per sweep) plus its
/// pattern (each row gathered or scattered once).
fn weight(nrows: usize, ncols: usize) -> u64 {
    (nrows * ncols + nrows) as u64
}

impl TreeSolve {
    /// The plan for `sym`, whose columns are the original rows permuted by `perm_fwd`
    /// (`perm_fwd[c]` = original row of factor column `c`; `None` for the identity). `None`
    /// when the tree does not split into two halves that save at least a quarter of the
    /// sequential work (a chain-like tree, or one dominated by its top).
    pub(crate) fn plan(
        sym: &SymbolicSupernodalCholesky<usize>,
        perm_fwd: Option<&[usize]>,
    ) -> Option<TreeSolve> {
        let n = sym.nrows();
        let ns = sym.n_supernodes();
        if ns < 2 || n > u32::MAX as usize {
            return None;
        }
        let begin = sym.supernode_begin();
        let end = sym.supernode_end();
        let rptr = sym.col_ptr_for_row_idx();
        let rows = sym.row_idx();
        let pat = |s: usize| &rows[rptr[s]..rptr[s + 1]];

        let mut col_sn = vec![0u32; n];
        for s in 0..ns {
            col_sn[begin[s]..end[s]].fill(s as u32);
        }
        // Parent: the supernode of the first off-diagonal row, always a later one (faer orders
        // supernodes topologically, though not always in postorder: a subtree need not be a
        // contiguous range, so the bins collect their subtrees explicitly below).
        let mut tree_w = vec![0u64; ns];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); ns];
        let mut roots = Vec::new();
        for s in 0..ns {
            let p = pat(s);
            tree_w[s] += weight(p.len() + end[s] - begin[s], end[s] - begin[s]);
            match p.first() {
                Some(&r) => {
                    let q = col_sn[r] as usize;
                    if q <= s {
                        return None;
                    }
                    tree_w[q] += tree_w[s];
                    children[q].push(s);
                }
                None => roots.push(s),
            }
        }
        let total: u64 = roots.iter().map(|&r| tree_w[r]).sum();

        // Expand the heaviest subtree into its root (to the top) and its children until the two
        // bins balance; keep the cheapest split seen, cost = heavier bin + top.
        let mut candidates = roots.clone();
        let mut top_w = 0u64;
        let mut top: Vec<usize> = Vec::new();
        let mut best: Option<(u64, Vec<usize>, [Vec<usize>; 2])> = None;
        for _ in 0..256 {
            candidates.sort_by(|&a, &b| tree_w[b].cmp(&tree_w[a]).then(a.cmp(&b)));
            let mut bins: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
            let mut load = [0u64; 2];
            for &c in &candidates {
                let b = usize::from(load[1] < load[0]);
                bins[b].push(c);
                load[b] += tree_w[c];
            }
            let cost = load[0].max(load[1]) + top_w;
            if best.as_ref().is_none_or(|(c, ..)| cost < *c) {
                best = Some((cost, top.clone(), bins));
            }
            let Some(&heavy) = candidates.first() else {
                break;
            };
            if children[heavy].is_empty() || 8 * top_w > total {
                break;
            }
            candidates.remove(0);
            top.push(heavy);
            top_w += tree_w[heavy] - children[heavy].iter().map(|&c| tree_w[c]).sum::<u64>();
            candidates.extend_from_slice(&children[heavy]);
        }
        let (cost, mut top, mut bin_roots) = best?;
        if bin_roots.iter().any(Vec::is_empty) || 4 * cost > 3 * total {
            return None;
        }

        // Supernodes of each bin in elimination order (subtrees in the factor's order).
        let mut bins: [Vec<u32>; 2] = [Vec::new(), Vec::new()];
        for (b, roots) in bin_roots.iter_mut().enumerate() {
            let mut stack = std::mem::take(roots);
            while let Some(s) = stack.pop() {
                bins[b].push(s as u32);
                stack.extend_from_slice(&children[s]);
            }
            // Ascending is an elimination order: children come before their parents.
            bins[b].sort_unstable();
        }
        top.sort_unstable();
        let top: Vec<u32> = top.iter().map(|&s| s as u32).collect();

        // Work rows: bin 0, bin 1, top.
        let mut start = vec![0usize; ns];
        let mut col_new = vec![0u32; n];
        let mut next = 0usize;
        let mut place = |list: &[u32], next: &mut usize| {
            for &s in list {
                let s = s as usize;
                start[s] = *next;
                for (i, c) in (begin[s]..end[s]).enumerate() {
                    col_new[c] = (*next + i) as u32;
                }
                *next += end[s] - begin[s];
            }
        };
        place(&bins[0], &mut next);
        let bin1_start = next;
        place(&bins[1], &mut next);
        let top_start = next;
        place(&top, &mut next);
        if next != n {
            return None;
        }
        let pattern: Vec<u32> = rows.iter().map(|&r| col_new[r]).collect();
        let mut local = vec![0u32; ns];
        let mut max_pattern = 0;
        // What the parallel sweeps rely on, checked rather than assumed: every pattern row lies
        // after the supernode's own rows and either in its own bin or in the top; the rows inside
        // the bin come first, each part ascending (the top's rows lie in the top).
        let ranges = [(0, bin1_start), (bin1_start, top_start), (top_start, n)];
        let parts = [&bins[0], &bins[1], &top];
        for (part, &(lo, hi)) in parts.iter().zip(&ranges) {
            for &s in part.iter() {
                let s = s as usize;
                let p = &pattern[rptr[s]..rptr[s + 1]];
                let in_bin = p.partition_point(|&r| (r as usize) < hi);
                let own_end = start[s] + end[s] - begin[s];
                let sorted = p.windows(2).all(|w| w[0] < w[1]);
                let after = p.first().is_none_or(|&r| r as usize >= own_end.max(lo));
                let rest_in_top = p[in_bin..].iter().all(|&r| r as usize >= top_start);
                if !(sorted && after && rest_in_top) {
                    return None;
                }
                local[s] = in_bin as u32;
                max_pattern = max_pattern.max(p.len());
            }
        }
        let to_work = match perm_fwd {
            Some(fwd) => {
                let mut t = vec![0u32; n];
                for (c, &orig) in fwd.iter().enumerate() {
                    t[orig] = col_new[c];
                }
                t
            }
            None => col_new,
        };
        let mut from_work = vec![0u32; n];
        for (i, &t) in to_work.iter().enumerate() {
            from_work[t as usize] = i as u32;
        }
        Some(TreeSolve {
            n,
            to_work,
            from_work,
            bins,
            top,
            bin1_start,
            top_start,
            start,
            pattern,
            local,
            max_pattern,
        })
    }

    /// Rows of the top (solved on one thread).
    pub(crate) fn top_rows(&self) -> usize {
        self.n - self.top_start
    }

    /// Overwrites each column of `rhs` (caller's row order) with `A⁻¹` of it; `work` (at least
    /// #V·k values, contents ignored) holds the permuted block, row-major so that the gathers and
    /// scatters of a pattern row touch one contiguous run of k values instead of k columns.
    pub(crate) fn solve(
        &self,
        sym: &SymbolicSupernodalCholesky<usize>,
        values: &[f64],
        rhs: MatMut<'_, f64>,
        work: &mut [f64],
    ) {
        let (n, k) = (self.n, rhs.ncols());
        let work = &mut work[..n * k];
        self.permute_in(rhs.rb(), work);
        let top_n = self.top_rows();
        {
            let (bins, x_top) = work.split_at_mut(self.top_start * k);
            let (x0, x1) = bins.split_at_mut(self.bin1_start * k);
            let mut buf0 = vec![0.0; top_n * k];
            let mut buf1 = vec![0.0; top_n * k];
            let (b0, b1) = (&self.bins[0][..], &self.bins[1][..]);
            let b1_start = self.bin1_start;
            rayon::join(
                || self.forward(sym, values, b0, 0, x0, &mut buf0, k),
                || self.forward(sym, values, b1, b1_start, x1, &mut buf1, k),
            );
            for ((x, a), b) in x_top.iter_mut().zip(&buf0).zip(&buf1) {
                *x = (*x + a) + b;
            }
            // The top's pattern rows all lie in the top: no buffer, nothing read outside it.
            let top = &self.top[..];
            self.forward(sym, values, top, self.top_start, x_top, &mut [], k);
            self.backward(sym, values, top, self.top_start, x_top, &[], k);
            let x_top = &*x_top;
            rayon::join(
                || self.backward(sym, values, b0, 0, x0, x_top, k),
                || self.backward(sym, values, b1, b1_start, x1, x_top, k),
            );
        }
        self.permute_out(work, rhs);
    }

    /// `work[to_work[i]] = rhs[i]` row by row, in parallel over fixed chunks of work rows (each
    /// gathers its rows, so the writes stay sequential).
    fn permute_in(&self, rhs: MatRef<'_, f64>, work: &mut [f64]) {
        let k = rhs.ncols();
        let cols: Vec<&[f64]> = (0..k).map(|j| col(rhs, j)).collect();
        let from = &self.from_work;
        work.par_chunks_mut(PERMUTE_CHUNK * k)
            .enumerate()
            .for_each(|(c, w)| {
                let rows = &from[c * PERMUTE_CHUNK..];
                for (row, &i) in w.chunks_exact_mut(k).zip(rows) {
                    for (v, col) in row.iter_mut().zip(&cols) {
                        *v = col[i as usize];
                    }
                }
            });
    }

    /// `rhs[i] = work[to_work[i]]`, in parallel over fixed chunks of the caller's rows.
    fn permute_out(&self, work: &[f64], mut rhs: MatMut<'_, f64>) {
        let k = rhs.ncols();
        let n_chunks = self.n.div_ceil(PERMUTE_CHUNK);
        let mut tasks: Vec<Vec<&mut [f64]>> =
            (0..n_chunks).map(|_| Vec::with_capacity(k)).collect();
        for c in rhs.rb_mut().col_iter_mut() {
            let c = c
                .try_as_col_major_mut()
                .expect("blocks are column-major")
                .as_slice_mut();
            for (task, chunk) in tasks.iter_mut().zip(c.chunks_mut(PERMUTE_CHUNK)) {
                task.push(chunk);
            }
        }
        let to = &self.to_work;
        tasks.into_par_iter().enumerate().for_each(|(c, mut cols)| {
            let rows = &to[c * PERMUTE_CHUNK..];
            for (i, &t) in rows.iter().take(cols[0].len()).enumerate() {
                let row = &work[t as usize * k..(t as usize + 1) * k];
                for (col, &v) in cols.iter_mut().zip(row) {
                    col[i] = v;
                }
            }
        });
    }

    /// The dense block of supernode `s` (pattern rows + columns by columns), its pattern and how
    /// many pattern rows lie in its own bin.
    fn block<'a>(
        &'a self,
        sym: &SymbolicSupernodalCholesky<usize>,
        values: &'a [f64],
        s: usize,
    ) -> (MatRef<'a, f64>, &'a [u32], usize) {
        let ncols = sym.supernode_end()[s] - sym.supernode_begin()[s];
        let rptr = sym.col_ptr_for_row_idx();
        let vptr = sym.col_ptr_for_val();
        let p = &self.pattern[rptr[s]..rptr[s + 1]];
        let ls =
            MatRef::from_column_major_slice(&values[vptr[s]..vptr[s + 1]], p.len() + ncols, ncols);
        (ls, p, self.local[s] as usize)
    }

    /// Forward elimination of the supernodes `part` on their rows `x` (row-major, k per row,
    /// from work row `off`); updates of top rows outside `x` are subtracted into `buf` (top rows
    /// by k). For the top itself every pattern row is local and `buf` stays untouched.
    fn forward(
        &self,
        sym: &SymbolicSupernodalCholesky<usize>,
        values: &[f64],
        part: &[u32],
        off: usize,
        x: &mut [f64],
        buf: &mut [f64],
        k: usize,
    ) {
        let mut tmp = vec![0.0; self.max_pattern * k];
        for &s in part {
            let s = s as usize;
            let (ls, p, local) = self.block(sym, values, s);
            let r0 = self.start[s] - off;
            eliminate(ls, &mut x[r0 * k..], &mut tmp, k);
            let t = &tmp[..p.len() * k];
            for (&r, u) in p[..local].iter().zip(t.chunks_exact(k)) {
                let r = r as usize - off;
                sub(&mut x[r * k..(r + 1) * k], u);
            }
            for (&r, u) in p[local..].iter().zip(t[local * k..].chunks_exact(k)) {
                let r = r as usize - self.top_start;
                sub(&mut buf[r * k..(r + 1) * k], u);
            }
        }
    }

    /// Backward substitution of the supernodes `part` on their rows `x` (from work row `off`),
    /// reading pattern rows outside `x` from the solved top rows `x_top`.
    fn backward(
        &self,
        sym: &SymbolicSupernodalCholesky<usize>,
        values: &[f64],
        part: &[u32],
        off: usize,
        x: &mut [f64],
        x_top: &[f64],
        k: usize,
    ) {
        let mut tmp = vec![0.0; self.max_pattern * k];
        for &s in part.iter().rev() {
            let s = s as usize;
            let (ls, p, local) = self.block(sym, values, s);
            let t = &mut tmp[..p.len() * k];
            for (&r, g) in p[..local].iter().zip(t.chunks_exact_mut(k)) {
                let r = r as usize - off;
                g.copy_from_slice(&x[r * k..(r + 1) * k]);
            }
            for (&r, g) in p[local..].iter().zip(t[local * k..].chunks_exact_mut(k)) {
                let r = r as usize - self.top_start;
                g.copy_from_slice(&x_top[r * k..(r + 1) * k]);
            }
            let r0 = self.start[s] - off;
            substitute(ls, &mut x[r0 * k..], t, k);
        }
    }
}

/// `a -= b`, elementwise.
fn sub(a: &mut [f64], b: &[f64]) {
    for (a, b) in a.iter_mut().zip(b) {
        *a -= b;
    }
}

/// One supernode's forward step: `x_s ← L_ssˉ¹ x_s` on its rows (the first `ncols` rows of `x`,
/// row-major, k per row) and `tmp ← L_bs x_s`, the update its pattern rows receive.
fn eliminate(ls: MatRef<'_, f64>, x: &mut [f64], tmp: &mut [f64], k: usize) {
    let ncols = ls.ncols();
    let (l_top, l_bot) = ls.split_at_row(ncols);
    let mut xs = MatMut::from_row_major_slice_mut(&mut x[..ncols * k], ncols, k);
    solve_lower_triangular_in_place(l_top, xs.rb_mut(), Par::Seq);
    let m = l_bot.nrows();
    if m > 0 {
        let t = MatMut::from_row_major_slice_mut(&mut tmp[..m * k], m, k);
        matmul(t, Accum::Replace, l_bot, xs.rb(), 1.0, Par::Seq);
    }
}

/// One supernode's backward step: `x_s ← L_ssˉᵀ (x_s − L_bsᵀ g)` with `g` its pattern rows'
/// solved values (row-major).
fn substitute(ls: MatRef<'_, f64>, x: &mut [f64], g: &[f64], k: usize) {
    let ncols = ls.ncols();
    let (l_top, l_bot) = ls.split_at_row(ncols);
    let mut xs = MatMut::from_row_major_slice_mut(&mut x[..ncols * k], ncols, k);
    let m = l_bot.nrows();
    if m > 0 {
        let g = MatRef::from_row_major_slice(g, m, k);
        matmul(
            xs.rb_mut(),
            Accum::Add,
            l_bot.transpose(),
            g,
            -1.0,
            Par::Seq,
        );
    }
    solve_upper_triangular_in_place(l_top.transpose(), xs, Par::Seq);
}
