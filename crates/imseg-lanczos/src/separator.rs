//! Multilevel vertex separators for the nested-dissection ordering.
//!
//! G. Karypis, V. Kumar, "A fast and high quality multilevel scheme for partitioning irregular
//! graphs", SIAM J. Sci. Comput. 20(1), 1998: the graph is coarsened by heavy-edge matching
//! until it is small, the coarsest graph is bisected by breadth-first growing from a few
//! starts, and the cut is improved on the way back up by Fiduccia–Mattheyses passes
//! (C. M. Fiduccia, R. M. Mattheyses, DAC 1982) at every level. The vertex separator is then a
//! minimum vertex cover of the cut edges (König's theorem on the bipartite graph they form),
//! which is never larger than either side's boundary.
//!
//! Everything here is sequential and deterministic: visiting orders and ties go by vertex id.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// No vertex (an unmatched mate, an unmatched matching partner).
const NONE: u32 = u32::MAX;

/// Coarsening stops at this many vertices.
const COARSEST: usize = 120;

/// Coarsening stops when a level keeps more than this fraction of the vertices (the matching
/// stalls, e.g. on a star).
const MIN_SHRINK: f64 = 0.9;

/// Each side of the bisection holds at most this fraction of the total vertex weight.
const MAX_SIDE: f64 = 0.6;

/// Fiduccia–Mattheyses passes per level (a pass that does not lower the cut ends early).
const FM_PASSES: usize = 4;

/// A pass gives up after this many moves without a new best cut.
const FM_PATIENCE: usize = 64;

/// Starts tried for the bisection of the coarsest graph.
const STARTS: usize = 4;

/// A graph with vertex and edge weights, read by the multilevel steps.
pub(crate) trait Weighted {
    /// Number of vertices.
    fn n(&self) -> usize;
    /// Neighbours of `v` (no self loops, no repeats).
    fn nbrs(&self, v: usize) -> &[u32];
    /// Weight of the `k`-th edge of `v` (in the order of [`Weighted::nbrs`]).
    fn edge_weight(&self, v: usize, k: usize) -> u32;
    /// Weight of vertex `v`.
    fn vertex_weight(&self, v: usize) -> u32;
    /// Neighbours of `v` with the weights of the edges to them.
    fn edges(&self, v: usize) -> impl Iterator<Item = (u32, u32)> + '_ {
        let nbrs = self.nbrs(v);
        nbrs.iter()
            .enumerate()
            .map(move |(k, &w)| (w, self.edge_weight(v, k)))
    }
}

/// A coarse graph: vertex weights count fine vertices, edge weights fine edges.
struct Coarse {
    start: Vec<usize>,
    adj: Vec<u32>,
    ew: Vec<u32>,
    vw: Vec<u32>,
}

impl Weighted for Coarse {
    fn n(&self) -> usize {
        self.vw.len()
    }
    fn nbrs(&self, v: usize) -> &[u32] {
        &self.adj[self.start[v]..self.start[v + 1]]
    }
    fn edge_weight(&self, v: usize, k: usize) -> u32 {
        self.ew[self.start[v] + k]
    }
    fn vertex_weight(&self, v: usize) -> u32 {
        self.vw[v]
    }
    fn edges(&self, v: usize) -> impl Iterator<Item = (u32, u32)> + '_ {
        let r = self.start[v]..self.start[v + 1];
        self.adj[r.clone()]
            .iter()
            .copied()
            .zip(self.ew[r].iter().copied())
    }
}

/// A vertex separator of the connected graph `g`: `part[v]` is 0 or 1 for the two sides and 2
/// for the separator; no edge joins side 0 and side 1.
///
/// Multilevel: the coarsest graph gets an edge bisection whose minimum vertex cover is its
/// separator; each finer level inherits its coarse vertices' labels (a thick separator) and a
/// node-based Fiduccia–Mattheyses refinement thins and moves it.
pub(crate) fn separate<G: Weighted>(g: &G) -> Vec<u8> {
    let n = g.n();
    let total: u64 = (0..n).map(|v| u64::from(g.vertex_weight(v))).sum();
    let max_side = ((MAX_SIDE * total as f64).ceil() as u64).max(total.div_ceil(2));
    let coarse = (n > COARSEST).then(|| coarsen(g));
    let mut part = match coarse {
        Some((c, cmap)) if (c.n() as f64) <= MIN_SHRINK * n as f64 => {
            let part_c = separate(&c);
            cmap.iter().map(|&x| part_c[x as usize]).collect()
        }
        _ => {
            let mut part = initial_bisection(g, total, max_side);
            vertex_cover(g, &mut part);
            part
        }
    };
    node_refine(g, &mut part, max_side);
    part
}

/// Node-based Fiduccia–Mattheyses passes on a vertex separator (part 2): a separator vertex
/// moves into side `x` and pulls its neighbours on the other side into the separator, for a
/// gain of its weight minus theirs. The move of largest gain that keeps side `x` within
/// `max_side` goes first; moved vertices are locked for the pass; each pass keeps its best
/// prefix (smallest separator, then the better balance) and undoes the rest.
fn node_refine<G: Weighted>(g: &G, part: &mut [u8], max_side: u64) {
    let n = g.n();
    let mut w = [0u64; 3];
    for v in 0..n {
        w[part[v] as usize] += u64::from(g.vertex_weight(v));
    }
    let gain_into = |part: &[u8], v: usize, x: u8| -> i64 {
        let other = 1 - x;
        let pulled: u64 = g
            .nbrs(v)
            .iter()
            .filter(|&&u| part[u as usize] == other)
            .map(|&u| u64::from(g.vertex_weight(u as usize)))
            .sum();
        i64::from(g.vertex_weight(v)) - pulled as i64
    };
    let imbalance = |w: &[u64; 3]| w[0].abs_diff(w[1]);
    let mut locked = vec![false; n];
    let mut gain = vec![[0i64; 2]; n];
    let mut log: Vec<(u32, u8)> = Vec::new();
    let mut moved: Vec<u32> = Vec::new();
    let mut touched: Vec<usize> = Vec::new();
    for _ in 0..FM_PASSES {
        let mut heaps: [BinaryHeap<(i64, Reverse<u32>)>; 2] =
            [BinaryHeap::new(), BinaryHeap::new()];
        for v in 0..n {
            if part[v] == 2 {
                for x in 0..2u8 {
                    gain[v][x as usize] = gain_into(part, v, x);
                    heaps[x as usize].push((gain[v][x as usize], Reverse(v as u32)));
                }
            }
        }
        log.clear();
        moved.clear();
        let start_sep = w[2];
        let (mut best_sep, mut best_imb, mut best_len, mut since_best) =
            (w[2], imbalance(&w), 0usize, 0usize);
        loop {
            // The valid top of each queue.
            let mut top: [Option<(i64, usize)>; 2] = [None, None];
            for x in 0..2 {
                while let Some(&(gv, Reverse(v))) = heaps[x].peek() {
                    let v = v as usize;
                    let wv = u64::from(g.vertex_weight(v));
                    if part[v] != 2 || locked[v] || gv != gain[v][x] || w[x] + wv > max_side {
                        heaps[x].pop();
                        continue;
                    }
                    top[x] = Some((gv, v));
                    break;
                }
            }
            // The larger gain; on a tie, into the lighter side.
            let (x, v) = match (top[0], top[1]) {
                (None, None) => break,
                (Some(a), None) => (0u8, a.1),
                (None, Some(b)) => (1u8, b.1),
                (Some(a), Some(b)) => {
                    if a.0 > b.0 || (a.0 == b.0 && w[0] <= w[1]) {
                        (0, a.1)
                    } else {
                        (1, b.1)
                    }
                }
            };
            heaps[x as usize].pop();
            let other = 1 - x;
            log.push((v as u32, 2));
            part[v] = x;
            locked[v] = true;
            moved.push(v as u32);
            let wv = u64::from(g.vertex_weight(v));
            w[2] -= wv;
            w[x as usize] += wv;
            touched.clear();
            for &u in g.nbrs(v) {
                let u = u as usize;
                if part[u] == other {
                    log.push((u as u32, other));
                    part[u] = 2;
                    let wu = u64::from(g.vertex_weight(u));
                    w[other as usize] -= wu;
                    w[2] += wu;
                    touched.push(u);
                    touched.extend(g.nbrs(u).iter().map(|&y| y as usize));
                } else if part[u] == 2 {
                    touched.push(u);
                }
            }
            for &u in &touched {
                if part[u] == 2 && !locked[u] {
                    for y in 0..2u8 {
                        let gy = gain_into(part, u, y);
                        if gy != gain[u][y as usize] {
                            gain[u][y as usize] = gy;
                            heaps[y as usize].push((gy, Reverse(u as u32)));
                        }
                    }
                }
            }
            let imb = imbalance(&w);
            if w[2] < best_sep || (w[2] == best_sep && imb < best_imb) {
                (best_sep, best_imb, best_len, since_best) = (w[2], imb, log.len(), 0);
            } else {
                since_best += 1;
                if since_best > FM_PATIENCE {
                    break;
                }
            }
        }
        for &(v, old) in log[best_len..].iter().rev() {
            let v = v as usize;
            let wv = u64::from(g.vertex_weight(v));
            w[part[v] as usize] -= wv;
            w[old as usize] += wv;
            part[v] = old;
        }
        for &v in &moved {
            locked[v as usize] = false;
        }
        if best_sep >= start_sep {
            break;
        }
    }
}

/// Heavy-edge matching and contraction: every vertex, in id order, is matched with its
/// unmatched neighbour of heaviest edge (ties: lighter vertex, then lower id), or stays single.
/// Coarse vertices are numbered in order of their lower fine vertex.
fn coarsen<G: Weighted>(g: &G) -> (Coarse, Vec<u32>) {
    let n = g.n();
    let mut mate = vec![NONE; n];
    // Blocks of consecutive vertices are visited along a fixed stride coprime to their count
    // (about a golden-ratio step), which scatters the matching over the graph instead of
    // sweeping the id order, while each block stays local in memory.
    const BLOCK: usize = 256;
    let n_blocks = n.div_ceil(BLOCK);
    let mut stride = ((n_blocks as f64 * 0.618_033_988_75) as usize).max(1);
    while gcd(stride, n_blocks) != 1 {
        stride += 1;
    }
    let mut b = 0usize;
    let order = (0..n_blocks).flat_map(|_| {
        b = (b + stride) % n_blocks;
        b * BLOCK..((b + 1) * BLOCK).min(n)
    });
    for v in order {
        if mate[v] != NONE {
            continue;
        }
        let mut best: Option<(u32, Reverse<u32>, Reverse<u32>)> = None;
        for (w, e) in g.edges(v) {
            if mate[w as usize] == NONE && w as usize != v {
                let key = (e, Reverse(g.vertex_weight(w as usize)), Reverse(w));
                if best.is_none_or(|b| key > b) {
                    best = Some(key);
                }
            }
        }
        match best {
            Some((_, _, Reverse(w))) => {
                mate[v] = w;
                mate[w as usize] = v as u32;
            }
            None => mate[v] = v as u32,
        }
    }
    let mut cmap = vec![0u32; n];
    let mut nc = 0u32;
    for v in 0..n {
        let m = mate[v] as usize;
        if m >= v {
            cmap[v] = nc;
            cmap[m] = nc;
            nc += 1;
        }
    }
    let nc = nc as usize;
    let mut start = Vec::with_capacity(nc + 1);
    // The fine edge count bounds the coarse one; capacity that is never written costs no pages.
    let fine_edges: usize = (0..n).map(|v| g.nbrs(v).len()).sum();
    let mut adj = Vec::with_capacity(fine_edges);
    let mut ew = Vec::with_capacity(fine_edges);
    let mut vw = Vec::with_capacity(nc);
    // Where each coarse neighbour sits in the row being built (positions only grow, so an
    // entry from an earlier row is recognised by being below the row's start).
    let mut slot = vec![usize::MAX; nc];
    start.push(0);
    for v in 0..n {
        let m = mate[v] as usize;
        if m < v {
            continue;
        }
        let c = cmap[v];
        let row = adj.len();
        let members: &[usize] = if m == v { &[v][..] } else { &[v, m][..] };
        let mut weight = 0u32;
        for &u in members {
            weight += g.vertex_weight(u);
            for (w, e) in g.edges(u) {
                let cw = cmap[w as usize];
                if cw == c {
                    continue;
                }
                let s = slot[cw as usize];
                if s != usize::MAX && s >= row {
                    ew[s] += e;
                } else {
                    slot[cw as usize] = adj.len();
                    adj.push(cw);
                    ew.push(e);
                }
            }
        }
        vw.push(weight);
        start.push(adj.len());
    }
    (Coarse { start, adj, ew, vw }, cmap)
}

/// Bisection of a small graph: breadth-first growing of side 0 from a few starts until half
/// the weight, each refined, the smallest cut kept (ties: the earlier start).
fn initial_bisection<G: Weighted>(g: &G, total: u64, max_side: u64) -> Vec<u8> {
    let n = g.n();
    let mut best: Option<(u64, Vec<u8>)> = None;
    let mut seeds = vec![peripheral(g, 0)];
    for s in 1..STARTS {
        seeds.push(s * n / STARTS);
    }
    for &s in &seeds {
        let mut part = vec![1u8; n];
        let mut seen = vec![false; n];
        let mut queue = std::collections::VecDeque::from([s]);
        seen[s] = true;
        let mut weight = 0u64;
        while let Some(v) = queue.pop_front() {
            if 2 * (weight + u64::from(g.vertex_weight(v))) > total + u64::from(g.vertex_weight(v))
            {
                break;
            }
            part[v] = 0;
            weight += u64::from(g.vertex_weight(v));
            for &w in g.nbrs(v) {
                if !seen[w as usize] {
                    seen[w as usize] = true;
                    queue.push_back(w as usize);
                }
            }
        }
        refine(g, &mut part, max_side);
        let c = cut(g, &part);
        if best.as_ref().is_none_or(|(bc, _)| c < *bc) {
            best = Some((c, part));
        }
    }
    best.map(|(_, p)| p).unwrap_or_else(|| vec![0; n])
}

fn gcd(mut a: usize, mut b: usize) -> usize {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The last vertex reached by a breadth-first search from `s` (a far vertex).
fn peripheral<G: Weighted>(g: &G, s: usize) -> usize {
    let n = g.n();
    let mut seen = vec![false; n];
    let mut queue = std::collections::VecDeque::from([s]);
    seen[s] = true;
    let mut last = s;
    while let Some(v) = queue.pop_front() {
        last = v;
        for &w in g.nbrs(v) {
            if !seen[w as usize] {
                seen[w as usize] = true;
                queue.push_back(w as usize);
            }
        }
    }
    last
}

/// Total weight of the edges between the parts.
fn cut<G: Weighted>(g: &G, part: &[u8]) -> u64 {
    let mut c = 0u64;
    for v in 0..g.n() {
        for (k, &w) in g.nbrs(v).iter().enumerate() {
            if part[w as usize] != part[v] {
                c += u64::from(g.edge_weight(v, k));
            }
        }
    }
    c / 2
}

/// Fiduccia–Mattheyses passes: move the vertex of largest gain (cut reduction) whose side may
/// shrink without the other exceeding `max_side`, lock it, update its neighbours; keep the best
/// prefix of each pass and undo the rest.
fn refine<G: Weighted>(g: &G, part: &mut [u8], max_side: u64) {
    let n = g.n();
    let mut side = [0u64; 2];
    for v in 0..n {
        side[part[v] as usize] += u64::from(g.vertex_weight(v));
    }
    let mut gain = vec![0i64; n];
    let mut locked = vec![false; n];
    let mut heap: BinaryHeap<(i64, Reverse<u32>)> = BinaryHeap::new();
    let mut moves: Vec<u32> = Vec::new();
    for _ in 0..FM_PASSES {
        heap.clear();
        for v in 0..n {
            let (mut ext, mut int) = (0i64, 0i64);
            for (k, &w) in g.nbrs(v).iter().enumerate() {
                let e = i64::from(g.edge_weight(v, k));
                if part[w as usize] == part[v] {
                    int += e;
                } else {
                    ext += e;
                }
            }
            gain[v] = ext - int;
            if ext > 0 {
                heap.push((gain[v], Reverse(v as u32)));
            }
        }
        moves.clear();
        let (mut delta, mut best_delta, mut best_len) = (0i64, 0i64, 0usize);
        while let Some((gv, Reverse(v))) = heap.pop() {
            let v = v as usize;
            if locked[v] || gv != gain[v] {
                continue;
            }
            let from = part[v] as usize;
            let to = 1 - from;
            let wv = u64::from(g.vertex_weight(v));
            if side[to] + wv > max_side {
                continue;
            }
            part[v] = to as u8;
            side[from] -= wv;
            side[to] += wv;
            locked[v] = true;
            moves.push(v as u32);
            delta -= gv;
            for (k, &w) in g.nbrs(v).iter().enumerate() {
                let w = w as usize;
                if locked[w] {
                    continue;
                }
                let e = 2 * i64::from(g.edge_weight(v, k));
                gain[w] += if part[w] as usize == to { -e } else { e };
                heap.push((gain[w], Reverse(w as u32)));
            }
            if delta < best_delta {
                best_delta = delta;
                best_len = moves.len();
            } else if moves.len() - best_len > FM_PATIENCE {
                break;
            }
        }
        for &v in moves[best_len..].iter().rev() {
            let v = v as usize;
            let from = part[v] as usize;
            let wv = u64::from(g.vertex_weight(v));
            part[v] = (1 - from) as u8;
            side[from] -= wv;
            side[1 - from] += wv;
        }
        for &v in &moves {
            locked[v as usize] = false;
        }
        if best_delta == 0 {
            break;
        }
    }
}

/// Turns the edge bisection `part` into a vertex separator: a minimum vertex cover of the cut
/// edges (maximum matching by augmenting paths, then König's construction) becomes part 2.
fn vertex_cover<G: Weighted>(g: &G, part: &mut [u8]) {
    let n = g.n();
    // Side-0 endpoints of cut edges, in id order.
    let left: Vec<u32> = (0..n as u32)
        .filter(|&v| {
            part[v as usize] == 0 && g.nbrs(v as usize).iter().any(|&w| part[w as usize] == 1)
        })
        .collect();
    let mut match_of = vec![NONE; n];
    let mut visited = vec![0u32; n];
    let mut stamp = 0u32;
    let mut matched = 0usize;
    for &u in &left {
        stamp += 1;
        if augment(g, part, u, &mut match_of, &mut visited, stamp) {
            matched += 1;
        }
    }
    // Z: reachable from unmatched left vertices by alternating paths.
    let mut in_z = vec![false; n];
    let mut stack: Vec<u32> = left
        .iter()
        .copied()
        .filter(|&u| match_of[u as usize] == NONE)
        .collect();
    for &u in &stack {
        in_z[u as usize] = true;
    }
    while let Some(u) = stack.pop() {
        for &w in g.nbrs(u as usize) {
            if part[w as usize] != 1 || in_z[w as usize] {
                continue;
            }
            in_z[w as usize] = true;
            let m = match_of[w as usize];
            if m != NONE && !in_z[m as usize] {
                in_z[m as usize] = true;
                stack.push(m);
            }
        }
    }
    // Cover: left vertices outside Z, right vertices inside Z.
    let mut cover = 0usize;
    for &u in &left {
        if !in_z[u as usize] {
            part[u as usize] = 2;
            cover += 1;
        }
    }
    for v in 0..n {
        if part[v] == 1 && in_z[v] {
            part[v] = 2;
            cover += 1;
        }
    }
    // König: the cover of a maximum matching has exactly its size (Kuhn's one search per left
    // vertex finds a maximum matching); a larger cover would mean a broken search.
    debug_assert_eq!(cover, matched, "vertex cover larger than the matching");
}

/// One augmenting-path search (depth first, iterative) from the left vertex `u`; `visited`
/// marks right vertices seen in this search (`stamp`). Returns whether it augmented the
/// matching.
fn augment<G: Weighted>(
    g: &G,
    part: &[u8],
    u: u32,
    match_of: &mut [u32],
    visited: &mut [u32],
    stamp: u32,
) -> bool {
    // Left vertices with their next neighbour index; `path[i]` is the right vertex leading
    // from `stack[i]` to `stack[i + 1]`.
    let mut stack: Vec<(u32, usize)> = vec![(u, 0)];
    let mut path: Vec<u32> = Vec::new();
    while let Some(top) = stack.len().checked_sub(1) {
        let (x, mut k) = stack[top];
        let nb = g.nbrs(x as usize);
        let mut next = None;
        while k < nb.len() {
            let w = nb[k];
            k += 1;
            if part[w as usize] == 1 && visited[w as usize] != stamp {
                visited[w as usize] = stamp;
                next = Some(w);
                break;
            }
        }
        stack[top].1 = k;
        let Some(w) = next else {
            stack.pop();
            path.pop();
            continue;
        };
        path.push(w);
        let m = match_of[w as usize];
        if m == NONE {
            // Flip the path: every left vertex on the stack takes its chosen right vertex.
            for (&(l, _), &r) in stack.iter().zip(&path) {
                match_of[l as usize] = r;
                match_of[r as usize] = l;
            }
            return true;
        }
        stack.push((m, 0));
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plain adjacency-list graph for the tests (unit weights).
    struct Adj(Vec<Vec<u32>>);

    impl Weighted for Adj {
        fn n(&self) -> usize {
            self.0.len()
        }
        fn nbrs(&self, v: usize) -> &[u32] {
            &self.0[v]
        }
        fn edge_weight(&self, _v: usize, _k: usize) -> u32 {
            1
        }
        fn vertex_weight(&self, _v: usize) -> u32 {
            1
        }
    }

    /// An `nx` by `ny` grid triangulated like a mesh (each square split along a diagonal whose
    /// direction alternates pseudo-randomly), so vertex degrees vary as on a surface.
    fn mesh_grid(nx: usize, ny: usize) -> Adj {
        let id = |x: usize, y: usize| (y * nx + x) as u32;
        let mut adj = vec![Vec::new(); nx * ny];
        let mut edge = |a: u32, b: u32| {
            adj[a as usize].push(b);
            adj[b as usize].push(a);
        };
        for y in 0..ny {
            for x in 0..nx {
                if x + 1 < nx {
                    edge(id(x, y), id(x + 1, y));
                }
                if y + 1 < ny {
                    edge(id(x, y), id(x, y + 1));
                }
                if x + 1 < nx && y + 1 < ny {
                    if (x * 7 + y * 13) % 5 < 2 {
                        edge(id(x, y), id(x + 1, y + 1));
                    } else {
                        edge(id(x + 1, y), id(x, y + 1));
                    }
                }
            }
        }
        Adj(adj)
    }

    /// Checks the separator contract and returns (side 0, side 1, separator) sizes.
    fn check(g: &Adj, part: &[u8]) -> (usize, usize, usize) {
        assert_eq!(part.len(), g.n());
        let mut count = [0usize; 3];
        for (v, &p) in part.iter().enumerate() {
            assert!(p <= 2, "part {p}");
            count[p as usize] += 1;
            if p < 2 {
                for &w in g.nbrs(v) {
                    let q = part[w as usize];
                    assert!(q == p || q == 2, "edge ({v}, {w}) joins sides {p} and {q}");
                }
            }
        }
        (count[0], count[1], count[2])
    }

    #[test]
    fn separates_a_mesh_like_grid_with_a_short_balanced_cut() {
        for (nx, ny) in [(200, 150), (90, 300), (31, 29)] {
            let g = mesh_grid(nx, ny);
            let part = separate(&g);
            let (a, b, s) = check(&g, &part);
            let n = nx * ny;
            assert!(a > 0 && b > 0, "{nx}x{ny}: empty side ({a}, {b})");
            let max_side = (MAX_SIDE * n as f64).ceil() as usize;
            assert!(
                a.max(b) <= max_side,
                "{nx}x{ny}: sides {a}, {b} over {max_side}"
            );
            // A straight cut across the short direction has min(nx, ny) vertices; level sets
            // on such grids run diagonally and are longer.
            assert!(
                s <= nx.min(ny) + nx.min(ny) / 4,
                "{nx}x{ny}: separator of {s}"
            );
            // Deterministic: the same graph gives the same labels.
            assert_eq!(separate(&g), part);
        }
    }

    #[test]
    fn separates_paths_stars_and_tiny_graphs_within_the_contract() {
        // A path: one vertex suffices.
        let n = 1000;
        let path = Adj((0..n)
            .map(|v| {
                let mut nb = Vec::new();
                if v > 0 {
                    nb.push(v as u32 - 1);
                }
                if v + 1 < n {
                    nb.push(v as u32 + 1);
                }
                nb
            })
            .collect());
        let part = separate(&path);
        let (a, b, s) = check(&path, &part);
        assert!(a > 0 && b > 0 && s <= 2, "path: {a} / {b} / {s}");
        // A star cannot be split in balance: whatever comes back must still be a separator.
        let star = Adj(std::iter::once((1..500).collect())
            .chain((1..500).map(|_| vec![0]))
            .collect());
        check(&star, &separate(&star));
        // Two vertices and one edge.
        let pair = Adj(vec![vec![1], vec![0]]);
        check(&pair, &separate(&pair));
    }
}
