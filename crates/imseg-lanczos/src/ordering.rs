//! Fill-reducing orderings for the Cholesky factorization: nested dissection on the matrix
//! graph, with approximate minimum degree on the small leaves.
//!
//! Mesh Laplacians have the graph of a surface. Splitting it by a small vertex separator,
//! ordering both halves first (recursively) and the separator last confines the fill of each
//! half to itself (A. George, "Nested dissection of a regular finite element mesh", SIAM J.
//! Numer. Anal. 10, 1973). The separators of the top levels (subgraphs of at least
//! [`MULTILEVEL_MIN`] vertices) are multilevel ones ([`crate::separator`]); below, breadth-first
//! level sets from a pseudo-peripheral vertex (George & Liu, *Computer Solution of Large Sparse
//! Positive Definite Systems*, 1981, ch. 8): on a surface a level set is a closed curve of
//! O(√n) vertices, nearly as short as the best cut and several times cheaper to find. Leaves
//! of at most [`LEAF`] vertices are ordered by faer's AMD. Measured on the 933k-vertex pencil
//! of the pipeline (`examples/orderings`, the git history of BENCHMARKS.md): 0.807× the fill of
//! AMD (level sets alone with 2000-vertex leaves 0.868×, with 500-vertex leaves 0.847×), and no
//! gain at 134k, hence the size threshold of [`crate::FillOrdering::Auto`].
//!
//! Only the graph is read (no coordinates, no values). The two halves of every split are
//! ordered independently (in parallel above a size) into fixed slots of the output, so the
//! ordering does not depend on the thread count.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::SymbolicSparseColMatRef;

/// Subgraphs of at most this many vertices are ordered by AMD instead of dissected further.
pub(crate) const LEAF: usize = 500;

/// Each side of a separator keeps at least this fraction of the vertices (the separator is the
/// smallest level set that allows it).
const MIN_SIDE: f64 = 0.3;

/// Subgraphs larger than this have their two halves ordered in parallel.
const PARALLEL_MIN: usize = 20_000;

/// Subgraphs of at least this many vertices get a multilevel separator ([`crate::separator`])
/// instead of a level set: at 933k rows the top two levels (three separators) bring the fill
/// from 0.847× to 0.807× that of AMD for 0.07 s more ordering time, while multilevel
/// separators all the way down (0.76×) took 2.4 s instead of 0.6 s (BENCHMARKS.md, "Tried and
/// dropped").
pub(crate) const MULTILEVEL_MIN: usize = 300_000;

/// An undirected graph in compressed adjacency form, no self loops.
struct Graph {
    start: Vec<usize>,
    adj: Vec<u32>,
}

impl crate::separator::Weighted for Graph {
    fn n(&self) -> usize {
        Graph::n(self)
    }
    fn nbrs(&self, v: usize) -> &[u32] {
        Graph::nbrs(self, v)
    }
    fn edge_weight(&self, _v: usize, _k: usize) -> u32 {
        1
    }
    fn vertex_weight(&self, _v: usize) -> u32 {
        1
    }
}

impl Graph {
    fn n(&self) -> usize {
        self.start.len() - 1
    }

    fn nbrs(&self, v: usize) -> &[u32] {
        &self.adj[self.start[v]..self.start[v + 1]]
    }

    /// The subgraph induced by the vertices with `part[v] == which`, numbered in increasing
    /// order, with their labels `ids`.
    fn induced(&self, ids: &[u32], part: &[u8], which: u8) -> (Graph, Vec<u32>) {
        let n = self.n();
        let mut local = vec![u32::MAX; n];
        let mut sub_ids = Vec::new();
        for v in 0..n {
            if part[v] == which {
                local[v] = sub_ids.len() as u32;
                sub_ids.push(ids[v]);
            }
        }
        let mut start = Vec::with_capacity(sub_ids.len() + 1);
        let mut adj = Vec::new();
        start.push(0);
        for v in (0..n).filter(|&v| part[v] == which) {
            adj.extend(
                self.nbrs(v)
                    .iter()
                    .map(|&w| local[w as usize])
                    .filter(|&w| w != u32::MAX),
            );
            start.push(adj.len());
        }
        (Graph { start, adj }, sub_ids)
    }
}

/// A nested-dissection elimination order of the symmetric pattern `indptr`/`indices` (CSR or
/// CSC, full storage; the diagonal is ignored): `order[k]` is the row eliminated k-th. `None`
/// when the matrix is too large for 32-bit vertex ids.
pub(crate) fn nested_dissection(indptr: &[usize], indices: &[usize]) -> Option<Vec<usize>> {
    nested_dissection_with(indptr, indices, MULTILEVEL_MIN)
}

/// [`nested_dissection`] with multilevel separators for subgraphs of at least
/// `multilevel_min` vertices (tests lower it to reach the multilevel path on small graphs).
pub(crate) fn nested_dissection_with(
    indptr: &[usize],
    indices: &[usize],
    multilevel_min: usize,
) -> Option<Vec<usize>> {
    let n = indptr.len().checked_sub(1)?;
    if n >= u32::MAX as usize {
        return None;
    }
    let mut start = Vec::with_capacity(n + 1);
    let mut adj = Vec::with_capacity(indices.len());
    start.push(0);
    for i in 0..n {
        adj.extend(
            indices[indptr[i]..indptr[i + 1]]
                .iter()
                .filter(|&&j| j != i)
                .map(|&j| j as u32),
        );
        start.push(adj.len());
    }
    let graph = Graph { start, adj };
    let ids: Vec<u32> = (0..n as u32).collect();
    let mut order = vec![0u32; n];
    dissect(&graph, &ids, &mut order, multilevel_min);
    Some(order.into_iter().map(|v| v as usize).collect())
}

/// Writes the elimination order of `g` (vertex labels `ids`) into `out`.
fn dissect(g: &Graph, ids: &[u32], out: &mut [u32], multilevel_min: usize) {
    let n = g.n();
    if n <= LEAF {
        leaf_order(g, ids, out);
        return;
    }
    let mut level = vec![u32::MAX; n];
    let mut queue = Vec::with_capacity(n);
    if bfs(g, 0, &mut level, &mut queue) < n {
        // Several components need no separator: each is ordered on its own, in order of its
        // lowest vertex.
        components(g, ids, level, queue, out, multilevel_min);
        return;
    }
    // Multilevel separators where they pay: the top levels, whose separators become the
    // largest dense blocks of the factor; level sets below, where they are nearly as good and
    // several times cheaper.
    let part = if n >= multilevel_min {
        crate::separator::separate(g)
    } else {
        level_set_separator(g, level, queue)
    };
    let n_sep = part.iter().filter(|&&p| p == 2).count();
    let n_low = part.iter().filter(|&&p| p == 0).count();
    if n_sep == 0 || n_low == 0 || n_low + n_sep == n {
        // No useful split (e.g. a star): order the whole subgraph as a leaf.
        leaf_order(g, ids, out);
        return;
    }
    let (halves, separator) = out.split_at_mut(n - n_sep);
    for (slot, v) in separator.iter_mut().zip((0..n).filter(|&v| part[v] == 2)) {
        *slot = ids[v];
    }
    split(g, ids, &part, halves, multilevel_min);
}

/// The breadth-first level-set separator: parts 0 (below), 1 (above), 2 (the level).
fn level_set_separator(g: &Graph, mut level: Vec<u32>, mut queue: Vec<u32>) -> Vec<u8> {
    let n = g.n();
    // Pseudo-peripheral start: restart from a minimum-degree vertex of the last level while
    // the eccentricity grows.
    let mut ecc = level[queue[n - 1] as usize];
    for _ in 0..4 {
        let last = level[queue[n - 1] as usize];
        let far = queue
            .iter()
            .rev()
            .take_while(|&&v| level[v as usize] == last)
            .map(|&v| v as usize)
            .min_by_key(|&v| (g.nbrs(v).len(), v))
            .unwrap_or(0);
        level.fill(u32::MAX);
        bfs(g, far, &mut level, &mut queue);
        let e = level[queue[n - 1] as usize];
        if e <= ecc {
            break;
        }
        ecc = e;
    }
    let depth = ecc as usize + 1;
    let mut count = vec![0usize; depth];
    for &l in &level {
        count[l as usize] += 1;
    }
    // The smallest level with at least MIN_SIDE of the vertices on each side; the median level
    // if none qualifies.
    let min_side = (MIN_SIDE * n as f64) as usize;
    let (mut before, mut best, mut median) = (0usize, None::<(usize, usize)>, None);
    for (l, &c) in count.iter().enumerate() {
        let after = n - before - c;
        if median.is_none() && before + c >= n / 2 {
            median = Some(l);
        }
        if l > 0
            && l + 1 < depth
            && before >= min_side
            && after >= min_side
            && best.is_none_or(|(_, bc)| c < bc)
        {
            best = Some((l, c));
        }
        before += c;
    }
    let sep = best.map_or(median.unwrap_or(0), |(l, _)| l) as u32;
    // Part 0 below the separator level, 1 above, 2 the separator; a separator vertex with no
    // neighbour above is not needed to separate and joins the lower part.
    let mut part: Vec<u8> = level
        .iter()
        .map(|&l| match l.cmp(&sep) {
            std::cmp::Ordering::Less => 0,
            std::cmp::Ordering::Greater => 1,
            std::cmp::Ordering::Equal => 2,
        })
        .collect();
    for v in 0..n {
        if part[v] == 2 && !g.nbrs(v).iter().any(|&w| level[w as usize] == sep + 1) {
            part[v] = 0;
        }
    }
    part
}

/// Orders each connected component of `g` into consecutive slots of `out`. `level` and
/// `queue` hold a breadth-first search from vertex 0 (reused for the others). One pass builds
/// every component's subgraph, so many small components cost O(n), not O(n) each.
fn components(
    g: &Graph,
    ids: &[u32],
    mut level: Vec<u32>,
    mut queue: Vec<u32>,
    out: &mut [u32],
    multilevel_min: usize,
) {
    let n = g.n();
    let mut comp = vec![u32::MAX; n];
    let mut sizes = Vec::new();
    for v in 0..n {
        if comp[v] != u32::MAX {
            continue;
        }
        if level[v] == u32::MAX {
            bfs(g, v, &mut level, &mut queue);
        }
        let c = sizes.len() as u32;
        for &w in &queue {
            comp[w as usize] = c;
        }
        sizes.push(queue.len());
        queue.clear();
    }
    let mut local = vec![0u32; n];
    let mut parts: Vec<(Graph, Vec<u32>)> = sizes
        .iter()
        .map(|&m| {
            let mut start = Vec::with_capacity(m + 1);
            start.push(0);
            (
                Graph {
                    start,
                    adj: Vec::new(),
                },
                Vec::with_capacity(m),
            )
        })
        .collect();
    for v in 0..n {
        let (_, sub_ids) = &mut parts[comp[v] as usize];
        local[v] = sub_ids.len() as u32;
        sub_ids.push(ids[v]);
    }
    for v in 0..n {
        let (sub, _) = &mut parts[comp[v] as usize];
        sub.adj.extend(g.nbrs(v).iter().map(|&w| local[w as usize]));
        sub.start.push(sub.adj.len());
    }
    let mut rest = out;
    for (sub, sub_ids) in &parts {
        let (here, later) = rest.split_at_mut(sub.n());
        dissect(sub, sub_ids, here, multilevel_min);
        rest = later;
    }
}

/// Orders parts 0 and 1 of `g` into consecutive slots of `out` (part 0 first).
fn split(g: &Graph, ids: &[u32], part: &[u8], out: &mut [u32], multilevel_min: usize) {
    let (ga, ia) = g.induced(ids, part, 0);
    let (gb, ib) = g.induced(ids, part, 1);
    let (oa, ob) = out.split_at_mut(ga.n());
    if g.n() > PARALLEL_MIN {
        rayon::join(
            || dissect(&ga, &ia, oa, multilevel_min),
            || dissect(&gb, &ib, ob, multilevel_min),
        );
    } else {
        dissect(&ga, &ia, oa, multilevel_min);
        dissect(&gb, &ib, ob, multilevel_min);
    }
}

/// Breadth-first levels from `source` (unvisited vertices keep `u32::MAX`); `queue` ends in
/// visiting order. Returns the number of vertices reached.
fn bfs(g: &Graph, source: usize, level: &mut [u32], queue: &mut Vec<u32>) -> usize {
    queue.clear();
    level[source] = 0;
    queue.push(source as u32);
    let mut head = 0;
    while head < queue.len() {
        let v = queue[head] as usize;
        head += 1;
        let next = level[v] + 1;
        for &w in g.nbrs(v) {
            if level[w as usize] == u32::MAX {
                level[w as usize] = next;
                queue.push(w);
            }
        }
    }
    queue.len()
}

/// AMD on a small subgraph (falls back to the given order if faer declines).
fn leaf_order(g: &Graph, ids: &[u32], out: &mut [u32]) {
    let n = g.n();
    if n < 3 || g.adj.len() >= u32::MAX as usize {
        // Too small to matter, or (a degenerate split of a huge dense graph) beyond 32-bit
        // offsets: keep the given order.
        out.copy_from_slice(ids);
        return;
    }
    let start: Vec<u32> = g.start.iter().map(|&s| s as u32).collect();
    let pattern = SymbolicSparseColMatRef::new_checked(n, n, &start, None, &g.adj);
    let mut perm = vec![0u32; n];
    let mut perm_inv = vec![0u32; n];
    let mut buf = MemBuffer::new(
        faer::sparse::linalg::amd::order_maybe_unsorted_scratch::<u32>(n, g.adj.len()),
    );
    let ordered = faer::sparse::linalg::amd::order_maybe_unsorted(
        &mut perm,
        &mut perm_inv,
        pattern,
        Default::default(),
        MemStack::new(&mut buf),
    );
    if ordered.is_ok() {
        for (o, &p) in out.iter_mut().zip(&perm) {
            *o = ids[p as usize];
        }
    } else {
        out.copy_from_slice(ids);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 5-point pattern of an `nx` by `ny` grid (with diagonal), CSR.
    fn grid(nx: usize, ny: usize) -> (Vec<usize>, Vec<usize>) {
        let mut indptr = vec![0];
        let mut indices = Vec::new();
        for y in 0..ny {
            for x in 0..nx {
                let i = y * nx + x;
                let mut row = vec![i];
                if x > 0 {
                    row.push(i - 1);
                }
                if x + 1 < nx {
                    row.push(i + 1);
                }
                if y > 0 {
                    row.push(i - nx);
                }
                if y + 1 < ny {
                    row.push(i + nx);
                }
                row.sort_unstable();
                indices.extend(row);
                indptr.push(indices.len());
            }
        }
        (indptr, indices)
    }

    fn is_permutation(order: &[usize]) -> bool {
        let mut seen = vec![false; order.len()];
        order
            .iter()
            .all(|&v| v < seen.len() && !std::mem::replace(&mut seen[v], true))
    }

    /// The pipeline's threshold (level sets at these sizes) and one that puts multilevel
    /// separators at every level above 1000 vertices.
    const THRESHOLDS: [usize; 2] = [MULTILEVEL_MIN, 1000];

    #[test]
    fn orders_every_vertex_once_and_puts_a_separator_last() {
        for t in THRESHOLDS {
            top_separator_is_small(t);
        }
    }

    fn top_separator_is_small(multilevel_min: usize) {
        let (ip, ix) = grid(120, 100);
        let order = nested_dissection_with(&ip, &ix, multilevel_min).unwrap();
        assert_eq!(order.len(), 12_000);
        assert!(is_permutation(&order));
        // The last vertices eliminated form the top separator: removing them disconnects the
        // grid. Their count is about one grid line, far below a leaf.
        let n = order.len();
        let mut removed = vec![false; n];
        let mut k = n;
        // Walk back while the remaining graph stays connected.
        let connected = |removed: &[bool]| {
            let first = (0..n).find(|&v| !removed[v]).unwrap();
            let mut seen = vec![false; n];
            let mut stack = vec![first];
            seen[first] = true;
            let mut count = 1;
            while let Some(v) = stack.pop() {
                for &w in &ix[ip[v]..ip[v + 1]] {
                    if !removed[w] && !seen[w] {
                        seen[w] = true;
                        count += 1;
                        stack.push(w);
                    }
                }
            }
            count == removed.iter().filter(|r| !**r).count()
        };
        while connected(&removed) {
            k -= 1;
            removed[order[k]] = true;
        }
        let separator = n - k;
        assert!(separator <= 130, "top separator of {separator} vertices");
    }

    #[test]
    fn handles_components_paths_and_tiny_graphs() {
        // Two grids side by side (no edges between them), a path, one vertex, nothing.
        let (ip1, ix1) = grid(70, 40);
        let m = ip1.len() - 1;
        let mut ip = ip1.clone();
        let mut ix = ix1.clone();
        for i in 0..m {
            ix.extend(ix1[ip1[i]..ip1[i + 1]].iter().map(|&j| j + m));
            ip.push(ix.len());
        }
        for t in THRESHOLDS {
            let order = nested_dissection_with(&ip, &ix, t).unwrap();
            assert_eq!(order.len(), 2 * m);
            assert!(is_permutation(&order));
        }

        let n = 5000;
        let mut ip = vec![0];
        let mut ix = Vec::new();
        for i in 0..n {
            if i > 0 {
                ix.push(i - 1);
            }
            ix.push(i);
            if i + 1 < n {
                ix.push(i + 1);
            }
            ip.push(ix.len());
        }
        for t in THRESHOLDS {
            assert!(is_permutation(
                &nested_dissection_with(&ip, &ix, t).unwrap()
            ));
        }
        assert_eq!(nested_dissection(&[0, 1], &[0]).unwrap(), vec![0]);
        assert_eq!(nested_dissection(&[0], &[]).unwrap(), Vec::<usize>::new());
        assert_eq!(nested_dissection(&[], &[]), None);
    }

    #[test]
    fn same_order_on_one_and_two_threads() {
        let (ip, ix) = grid(300, 200);
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| THRESHOLDS.map(|t| nested_dissection_with(&ip, &ix, t).unwrap()))
        };
        assert_eq!(run(1), run(2));
    }
}
