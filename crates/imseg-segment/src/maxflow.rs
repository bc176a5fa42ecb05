//! Minimum s–t cut by the Boykov–Kolmogorov augmenting-path algorithm, for the graph cuts of
//! [`crate::expansion`].
//!
//! Reference: Y. Boykov, V. Kolmogorov, "An Experimental Comparison of Min-Cut/Max-Flow
//! Algorithms for Energy Minimization in Vision", IEEE TPAMI 26(9), 2004 (two search trees
//! grown from the terminals, reused between augmentations; orphans adopted with the distance
//! and time-stamp marks of Kolmogorov's maxflow v3). On the sparse, nearly planar graphs of
//! mesh labelling it beats push–relabel and Dinic by a wide margin in that paper's measurements,
//! and no maintained Rust crate offers it (petgraph and pathfinding have Ford–Fulkerson,
//! Edmonds–Karp and Dinic only).
//!
//! Capacities are `f64`. An augmentation subtracts the bottleneck from the arcs that define it,
//! which leaves them at exactly zero, so the loop terminates as it does with integers. The
//! order of every step is fixed by node and arc indices: the same graph gives the same cut.

use std::collections::VecDeque;

const NONE: u32 = u32::MAX;
/// `parent` of a node attached straight to its terminal.
const TERMINAL: u32 = u32::MAX - 1;
/// `parent` of a node cut off from its tree, waiting for adoption.
const ORPHAN: u32 = u32::MAX - 2;

#[derive(Debug, Clone)]
struct Node {
    /// First outgoing arc (linked through `Arc::next`).
    first: u32,
    /// Arc from this node to its parent in its tree, [`TERMINAL`], [`ORPHAN`], or [`NONE`]
    /// (a free node, in no tree).
    parent: u32,
    /// Residual capacity to the terminals: positive towards the source, negative the sink.
    tr_cap: f64,
    /// In the sink tree (meaningful only while `parent != NONE`).
    is_sink: bool,
    /// Time stamp and distance to the terminal (the "marking" heuristic of orphan adoption).
    ts: u32,
    dist: u32,
    in_active: bool,
}

/// A node with no arcs, in no tree.
const FREE_NODE: Node = Node {
    first: NONE,
    parent: NONE,
    tr_cap: 0.0,
    is_sink: false,
    ts: 0,
    dist: 0,
    in_active: false,
};

#[derive(Debug, Clone)]
struct Arc {
    head: u32,
    next: u32,
    /// Residual capacity.
    r_cap: f64,
}

/// A directed graph with terminal capacities, for one maximum-flow computation.
///
/// ```
/// use imseg_segment::maxflow::Graph;
/// let mut g = Graph::new(2);
/// g.add_terminal(0, 5.0, 0.0); // source → 0
/// g.add_terminal(1, 0.0, 4.0); // 1 → sink
/// g.add_edge(0, 1, 3.0, 0.0);
/// assert_eq!(g.max_flow(), 3.0);
/// assert!(g.is_source_side(0) && !g.is_source_side(1));
/// ```
#[derive(Debug, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    /// Arcs in sister pairs: arc `a`'s reverse is `a ^ 1`.
    arcs: Vec<Arc>,
    flow: f64,
    time: u32,
    active: VecDeque<u32>,
    orphans: VecDeque<u32>,
}

impl Graph {
    /// A graph of `n` nodes and no edges.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            nodes: vec![FREE_NODE; n],
            arcs: Vec::new(),
            flow: 0.0,
            time: 0,
            active: VecDeque::new(),
            orphans: VecDeque::new(),
        }
    }

    /// Empties the graph into one of `n` nodes and no edges, keeping its buffers: a caller
    /// that cuts many graphs in turn (one per expansion move) allocates them once.
    pub fn reset(&mut self, n: usize) {
        self.nodes.clear();
        self.nodes.resize(n, FREE_NODE);
        self.arcs.clear();
        self.flow = 0.0;
        self.time = 0;
        self.active.clear();
        self.orphans.clear();
    }

    /// Number of nodes.
    #[must_use]
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Adds capacity `source` on the arc source → `node` and `sink` on `node` → sink (both
    /// ≥ 0). Repeated calls add up; the part both share is flow already, counted at once.
    ///
    /// # Panics
    /// If `node` is out of range (a caller bug).
    pub fn add_terminal(&mut self, node: usize, source: f64, sink: f64) {
        let n = &mut self.nodes[node];
        let (old_s, old_t) = (n.tr_cap.max(0.0), (-n.tr_cap).max(0.0));
        let (s, t) = (old_s + source, old_t + sink);
        self.flow += s.min(t) - old_s.min(old_t);
        n.tr_cap = s - t;
    }

    /// Adds an edge with capacity `cap` from `a` to `b` and `rev_cap` from `b` to `a` (both ≥ 0).
    ///
    /// # Panics
    /// If a node is out of range (a caller bug).
    pub fn add_edge(&mut self, a: usize, b: usize, cap: f64, rev_cap: f64) {
        assert!(a < self.nodes.len() && b < self.nodes.len());
        let ia = self.arcs.len() as u32;
        self.arcs.push(Arc {
            head: b as u32,
            next: self.nodes[a].first,
            r_cap: cap,
        });
        self.nodes[a].first = ia;
        self.arcs.push(Arc {
            head: a as u32,
            next: self.nodes[b].first,
            r_cap: rev_cap,
        });
        self.nodes[b].first = ia + 1;
    }

    /// Whether `node` is on the source side of the minimum cut found by [`Graph::max_flow`]
    /// (free nodes, reachable from neither terminal, count as the sink side).
    #[must_use]
    pub fn is_source_side(&self, node: usize) -> bool {
        let n = &self.nodes[node];
        n.parent != NONE && !n.is_sink
    }

    fn set_active(&mut self, i: u32) {
        let n = &mut self.nodes[i as usize];
        if !n.in_active {
            n.in_active = true;
            self.active.push_back(i);
        }
    }

    fn next_active(&mut self) -> Option<u32> {
        while let Some(i) = self.active.pop_front() {
            self.nodes[i as usize].in_active = false;
            if self.nodes[i as usize].parent != NONE {
                return Some(i);
            }
        }
        None
    }

    /// Computes the maximum flow (the cost of the minimum cut) and leaves the cut readable by
    /// [`Graph::is_source_side`]. Call once.
    pub fn max_flow(&mut self) -> f64 {
        for i in 0..self.nodes.len() {
            let n = &mut self.nodes[i];
            if n.tr_cap != 0.0 {
                n.is_sink = n.tr_cap < 0.0;
                n.parent = TERMINAL;
                n.ts = 0;
                n.dist = 1;
                self.set_active(i as u32);
            }
        }
        let mut current: Option<u32> = None;
        loop {
            let i = match current.filter(|&c| self.nodes[c as usize].parent != NONE) {
                Some(c) => c,
                None => match self.next_active() {
                    Some(i) => i,
                    None => break,
                },
            };
            current = None;
            let bridge = self.grow(i);
            self.time += 1;
            if let Some(a) = bridge {
                // Keep growing from i after the augmentation: its tree is mostly intact.
                current = Some(i);
                self.augment(a);
                self.adopt();
            }
        }
        self.flow
    }

    /// Grows i's tree by one layer; returns an arc from the source tree to the sink tree if
    /// the trees touch.
    fn grow(&mut self, i: u32) -> Option<u32> {
        let is_sink = self.nodes[i as usize].is_sink;
        let mut a = self.nodes[i as usize].first;
        while a != NONE {
            let arc = &self.arcs[a as usize];
            let (j, next) = (arc.head, arc.next);
            // The residual capacity in the direction the tree's flow would take.
            let cap = if is_sink {
                self.arcs[(a ^ 1) as usize].r_cap
            } else {
                arc.r_cap
            };
            if cap > 0.0 {
                let (it, id) = (self.nodes[i as usize].ts, self.nodes[i as usize].dist);
                let nj = &mut self.nodes[j as usize];
                if nj.parent == NONE {
                    nj.is_sink = is_sink;
                    nj.parent = a ^ 1;
                    nj.ts = it;
                    nj.dist = id + 1;
                    self.set_active(j);
                } else if nj.is_sink != is_sink {
                    return Some(if is_sink { a ^ 1 } else { a });
                } else if nj.ts <= it && nj.dist > id {
                    // A shorter path to the terminal: re-hang j under i.
                    nj.parent = a ^ 1;
                    nj.ts = it;
                    nj.dist = id + 1;
                }
            }
            a = next;
        }
        None
    }

    /// Pushes the bottleneck flow along source → … → tail(a) → head(a) → … → sink.
    fn augment(&mut self, middle: u32) {
        let tail = self.arcs[(middle ^ 1) as usize].head;
        let head = self.arcs[middle as usize].head;
        let mut b = self.arcs[middle as usize].r_cap;
        // Source side: flow runs parent → child, along the sister of the parent arc.
        let mut i = tail;
        loop {
            let pa = self.nodes[i as usize].parent;
            if pa == TERMINAL {
                break;
            }
            b = b.min(self.arcs[(pa ^ 1) as usize].r_cap);
            i = self.arcs[pa as usize].head;
        }
        b = b.min(self.nodes[i as usize].tr_cap);
        // Sink side: flow runs child → parent, along the parent arc.
        let mut i = head;
        loop {
            let pa = self.nodes[i as usize].parent;
            if pa == TERMINAL {
                break;
            }
            b = b.min(self.arcs[pa as usize].r_cap);
            i = self.arcs[pa as usize].head;
        }
        b = b.min(-self.nodes[i as usize].tr_cap);

        self.arcs[(middle ^ 1) as usize].r_cap += b;
        self.arcs[middle as usize].r_cap -= b;
        let mut i = tail;
        loop {
            let pa = self.nodes[i as usize].parent;
            if pa == TERMINAL {
                break;
            }
            self.arcs[pa as usize].r_cap += b;
            self.arcs[(pa ^ 1) as usize].r_cap -= b;
            if self.arcs[(pa ^ 1) as usize].r_cap <= 0.0 {
                self.make_orphan_front(i);
            }
            i = self.arcs[pa as usize].head;
        }
        self.nodes[i as usize].tr_cap -= b;
        if self.nodes[i as usize].tr_cap <= 0.0 {
            self.make_orphan_front(i);
        }
        let mut i = head;
        loop {
            let pa = self.nodes[i as usize].parent;
            if pa == TERMINAL {
                break;
            }
            self.arcs[(pa ^ 1) as usize].r_cap += b;
            self.arcs[pa as usize].r_cap -= b;
            if self.arcs[pa as usize].r_cap <= 0.0 {
                self.make_orphan_front(i);
            }
            i = self.arcs[pa as usize].head;
        }
        self.nodes[i as usize].tr_cap += b;
        if self.nodes[i as usize].tr_cap >= 0.0 {
            self.make_orphan_front(i);
        }
        self.flow += b;
    }

    fn make_orphan_front(&mut self, i: u32) {
        self.nodes[i as usize].parent = ORPHAN;
        self.orphans.push_front(i);
    }

    fn make_orphan_back(&mut self, i: u32) {
        self.nodes[i as usize].parent = ORPHAN;
        self.orphans.push_back(i);
    }

    /// Finds new parents for the orphans, or frees them (and orphans their children).
    fn adopt(&mut self) {
        while let Some(i) = self.orphans.pop_front() {
            self.process_orphan(i);
        }
    }

    /// Whether the arc from `j` toward the orphan's tree direction can carry the tree's flow:
    /// for the source tree flow enters the orphan along `a0 ^ 1`, for the sink tree it leaves
    /// along `a0`.
    fn tree_cap(&self, a0: u32, is_sink: bool) -> f64 {
        if is_sink {
            self.arcs[a0 as usize].r_cap
        } else {
            self.arcs[(a0 ^ 1) as usize].r_cap
        }
    }

    fn process_orphan(&mut self, i: u32) {
        let is_sink = self.nodes[i as usize].is_sink;
        let time = self.time;
        let mut best: Option<(u32, u32)> = None; // (arc, distance)
        let mut a0 = self.nodes[i as usize].first;
        while a0 != NONE {
            if self.tree_cap(a0, is_sink) > 0.0 {
                let j = self.arcs[a0 as usize].head;
                let nj = &self.nodes[j as usize];
                if nj.is_sink == is_sink && nj.parent != NONE {
                    // Follow j's parents to a terminal, or to a node marked this round.
                    let mut d: u32 = 0;
                    let mut k = j;
                    let origin_ok = loop {
                        let nk = &self.nodes[k as usize];
                        if nk.ts == time {
                            d += nk.dist;
                            break true;
                        }
                        let pa = nk.parent;
                        d += 1;
                        if pa == TERMINAL {
                            let nk = &mut self.nodes[k as usize];
                            nk.ts = time;
                            nk.dist = 1;
                            break true;
                        }
                        if pa == ORPHAN || pa == NONE {
                            break false;
                        }
                        k = self.arcs[pa as usize].head;
                    };
                    if origin_ok {
                        if best.is_none_or(|(_, bd)| d < bd) {
                            best = Some((a0, d));
                        }
                        // Mark the path so later searches stop early.
                        let mut k = j;
                        while self.nodes[k as usize].ts != time {
                            let nk = &mut self.nodes[k as usize];
                            nk.ts = time;
                            nk.dist = d;
                            d -= 1;
                            k = self.arcs[nk.parent as usize].head;
                        }
                    }
                }
            }
            a0 = self.arcs[a0 as usize].next;
        }
        if let Some((a, d)) = best {
            let ni = &mut self.nodes[i as usize];
            ni.parent = a;
            ni.ts = time;
            ni.dist = d + 1;
            return;
        }
        // No parent: i becomes free; its neighbours in the tree may grow into it again, and
        // its children are orphans now.
        let mut a0 = self.nodes[i as usize].first;
        while a0 != NONE {
            let j = self.arcs[a0 as usize].head;
            let (j_sink, pj) = (
                self.nodes[j as usize].is_sink,
                self.nodes[j as usize].parent,
            );
            if j_sink == is_sink && pj != NONE {
                if self.tree_cap(a0, is_sink) > 0.0 {
                    self.set_active(j);
                }
                if pj != TERMINAL && pj != ORPHAN && self.arcs[pj as usize].head == i {
                    self.make_orphan_back(j);
                }
            }
            a0 = self.arcs[a0 as usize].next;
        }
        self.nodes[i as usize].parent = NONE;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random graph: terminal capacities and edges (a, b, cap, rev).
    type Instance = (Vec<(f64, f64)>, Vec<(usize, usize, f64, f64)>);

    fn random_instance(rng: &mut ChaCha8Rng, n: usize) -> Instance {
        fn cap(rng: &mut ChaCha8Rng) -> f64 {
            if rng.gen_bool(0.3) {
                0.0
            } else {
                f64::from(rng.gen_range(1u32..10))
            }
        }
        let terminals = (0..n).map(|_| (cap(rng), cap(rng))).collect();
        let mut edges = Vec::new();
        let m = rng.gen_range(0..3 * n);
        for _ in 0..m {
            let a = rng.gen_range(0..n);
            let b = rng.gen_range(0..n);
            if a != b {
                edges.push((a, b, cap(rng), cap(rng)));
            }
        }
        (terminals, edges)
    }

    /// The cost of the cut with `source[i]` the side of node i.
    fn cut_cost(inst: &Instance, source: &[bool]) -> f64 {
        let (terminals, edges) = inst;
        let mut c = 0.0;
        for (i, &(s, t)) in terminals.iter().enumerate() {
            c += if source[i] { t } else { s };
        }
        for &(a, b, ab, ba) in edges {
            if source[a] && !source[b] {
                c += ab;
            }
            if source[b] && !source[a] {
                c += ba;
            }
        }
        c
    }

    #[test]
    fn max_flow_equals_the_brute_force_minimum_cut() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for trial in 0..400 {
            let n = 1 + trial % 10;
            let inst = random_instance(&mut rng, n);
            let mut g = Graph::new(n);
            for (i, &(s, t)) in inst.0.iter().enumerate() {
                g.add_terminal(i, s, t);
            }
            for &(a, b, ab, ba) in &inst.1 {
                g.add_edge(a, b, ab, ba);
            }
            let flow = g.max_flow();
            let best = (0..1u32 << n)
                .map(|mask| {
                    let side: Vec<bool> = (0..n).map(|i| mask >> i & 1 == 1).collect();
                    cut_cost(&inst, &side)
                })
                .fold(f64::INFINITY, f64::min);
            assert_eq!(flow, best, "trial {trial}: {inst:?}");
            // The cut the graph reports is a minimum cut.
            let side: Vec<bool> = (0..n).map(|i| g.is_source_side(i)).collect();
            assert_eq!(cut_cost(&inst, &side), best, "trial {trial}");
        }
    }

    #[test]
    fn a_reset_graph_cuts_as_a_fresh_one() {
        // One graph reused over instances of growing and shrinking size (its buffers, the
        // nodes' tree marks and the queues left by the previous cut) against a new graph each.
        let mut rng = ChaCha8Rng::seed_from_u64(19);
        let mut reused = Graph::new(0);
        for trial in 0..200 {
            let n = 1 + (trial * 7) % 12;
            let inst = random_instance(&mut rng, n);
            let mut fresh = Graph::new(n);
            reused.reset(n);
            for g in [&mut fresh, &mut reused] {
                for (i, &(s, t)) in inst.0.iter().enumerate() {
                    g.add_terminal(i, s, t);
                }
                for &(a, b, ab, ba) in &inst.1 {
                    g.add_edge(a, b, ab, ba);
                }
            }
            assert_eq!(reused.max_flow(), fresh.max_flow(), "trial {trial}");
            for i in 0..n {
                assert_eq!(
                    reused.is_source_side(i),
                    fresh.is_source_side(i),
                    "trial {trial}"
                );
            }
        }
    }

    #[test]
    fn a_chain_is_cut_at_its_weakest_link() {
        let mut g = Graph::new(4);
        g.add_terminal(0, 100.0, 0.0);
        g.add_terminal(3, 0.0, 100.0);
        g.add_edge(0, 1, 5.0, 5.0);
        g.add_edge(1, 2, 2.0, 2.0);
        g.add_edge(2, 3, 7.0, 7.0);
        assert_eq!(g.max_flow(), 2.0);
        let side: Vec<bool> = (0..4).map(|i| g.is_source_side(i)).collect();
        assert_eq!(side, [true, true, false, false]);
    }

    #[test]
    fn terminal_capacities_on_one_node_cancel_into_flow() {
        let mut g = Graph::new(1);
        g.add_terminal(0, 3.0, 1.0);
        g.add_terminal(0, 0.0, 4.0);
        assert_eq!(g.max_flow(), 3.0);
        assert!(!g.is_source_side(0));
    }
}
