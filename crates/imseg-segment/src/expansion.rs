//! Potts-model labelling of faces by alpha-expansion (Boykov, Veksler, Zabih, "Fast
//! Approximate Energy Minimization via Graph Cuts", TPAMI 2001), each move a minimum cut
//! ([`crate::maxflow`]) built as Kolmogorov and Zabih show for submodular two-label energies
//! ("What Energy Functions Can Be Minimized via Graph Cuts?", TPAMI 2004).
//!
//! The energy of a labelling `l` is `E(l) = Σ_f D(f, l_f) + Σ_{(f,g)} w_fg [l_f ≠ l_g]`. One
//! expansion move on label α lets every face either keep its label or take α; the best such
//! move is one minimum cut. A move is kept only when it lowers the energy, so the energy never
//! increases.
//!
//! Moves can be limited to a band: the faces within `band_rings` dual-graph steps of α's
//! region. Faces far from α's region would pay to take α across all the faces between; the
//! band keeps each cut small (its size follows the length of the boundaries, not the mesh),
//! and a move inside the band is still the best move of its restricted set, so the energy
//! still never increases.

use rayon::prelude::*;
use serde::Serialize;

use crate::maxflow::Graph;
use imseg_halfedge::DualGraph;

/// Options of [`alpha_expansion`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ExpansionConfig {
    /// Sweeps over all labels.
    pub sweeps: usize,
    /// Limit each move to the faces within this many dual-graph steps of α's region; `None`
    /// lets every face take α.
    pub band_rings: Option<usize>,
}

impl Default for ExpansionConfig {
    fn default() -> Self {
        Self {
            sweeps: 2,
            band_rings: None,
        }
    }
}

/// What [`alpha_expansion`] did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExpansionReport {
    /// Energy of the starting labelling.
    pub energy_before: f64,
    /// Energy after the last kept move.
    pub energy_after: f64,
    /// Energy after each sweep.
    pub sweep_energies: Vec<f64>,
    /// Moves tried (one per label and sweep).
    pub moves_tried: usize,
    /// Moves kept (they lowered the energy).
    pub moves_kept: usize,
    /// Faces whose final label differs from their starting one.
    pub faces_moved: usize,
    /// Faces in the largest graph cut.
    pub largest_cut: usize,
}

/// The Potts energy of `labels`: data `data(f, l)` plus `weights[e]` for every dual edge whose
/// faces differ.
pub fn potts_energy(
    dual: &DualGraph,
    weights: &[f64],
    data: &impl Fn(usize, u32) -> f64,
    labels: &[u32],
) -> f64 {
    let unary: f64 = labels.iter().enumerate().map(|(f, &l)| data(f, l)).sum();
    let pair: f64 = dual
        .edges
        .iter()
        .zip(weights)
        .filter(|(e, _)| labels[e.faces[0] as usize] != labels[e.faces[1] as usize])
        .map(|(_, &w)| w)
        .sum();
    unary + pair
}

/// Runs alpha-expansion from `labels` (values in `0..n_labels`) and leaves the result there.
///
/// `weights[e]` (≥ 0) is the Potts weight of dual edge `e`; `data(f, l)` (finite) the cost of
/// face `f` taking label `l`.
///
/// # Panics
/// If `labels` or `weights` do not match the dual graph (a caller bug).
pub fn alpha_expansion(
    dual: &DualGraph,
    weights: &[f64],
    data: &impl Fn(usize, u32) -> f64,
    n_labels: usize,
    labels: &mut [u32],
    config: &ExpansionConfig,
) -> ExpansionReport {
    let n_f = dual.n_faces();
    assert_eq!(labels.len(), n_f, "one label per face");
    assert_eq!(weights.len(), dual.edges.len(), "one weight per dual edge");
    let start_labels = labels.to_vec();
    let energy_before = potts_energy(dual, weights, data, labels);
    let mut energy = energy_before;
    let mut report = ExpansionReport {
        energy_before,
        energy_after: energy_before,
        sweep_energies: Vec::new(),
        moves_tried: 0,
        moves_kept: 0,
        faces_moved: 0,
        largest_cut: 0,
    };
    let adjacency = Adjacency::new(dual, weights);
    // Scratch kept across moves: node of each face in the current cut (u32::MAX: none), and
    // the BFS distance marks of the band.
    let mut node = vec![u32::MAX; n_f];
    let mut ring = vec![u32::MAX; n_f];
    let mut graph = Graph::new(0);
    for _ in 0..config.sweeps {
        let mut any = false;
        for alpha in 0..n_labels as u32 {
            report.moves_tried += 1;
            let members = candidates(&adjacency, labels, alpha, config.band_rings, &mut ring);
            if members.is_empty() {
                continue;
            }
            report.largest_cut = report.largest_cut.max(members.len());
            for (i, &f) in members.iter().enumerate() {
                node[f as usize] = i as u32;
            }
            let take = expansion_move(&adjacency, data, labels, alpha, &members, &node, &mut graph);
            // The exact change of energy of the move, over the faces it touches.
            let delta = move_delta(&adjacency, data, labels, alpha, &members, &node, &take);
            for &f in &members {
                node[f as usize] = u32::MAX;
            }
            if delta < 0.0 {
                for (&f, &t) in members.iter().zip(&take) {
                    if t {
                        labels[f as usize] = alpha;
                    }
                }
                energy += delta;
                report.moves_kept += 1;
                any = true;
            }
        }
        report.sweep_energies.push(energy);
        if !any {
            break;
        }
    }
    // Re-summed rather than accumulated, so the reported energy is exact for the result.
    report.energy_after = potts_energy(dual, weights, data, labels);
    report.faces_moved = labels
        .iter()
        .zip(&start_labels)
        .filter(|(a, b)| a != b)
        .count();
    report
}

/// The dual graph's incidences laid out by face: for each face, the faces across its dual
/// edges and those edges' weights, contiguous and in the order of [`DualGraph::edges_of`].
/// The moves walk the neighbours of every face of their band; through the edge records each
/// neighbour is a random read of a 32-byte record (90 MB of them at 1M vertices), here two
/// sequential slices.
struct Adjacency<'a> {
    start: &'a [usize],
    faces: Vec<u32>,
    weights: Vec<f64>,
}

impl<'a> Adjacency<'a> {
    fn new(dual: &'a DualGraph, weights: &[f64]) -> Self {
        let n_f = dual.n_faces();
        let faces = (0..n_f)
            .into_par_iter()
            .flat_map_iter(|f| {
                dual.edges_of(f)
                    .iter()
                    .map(move |&e| dual.other(e, f as u32))
            })
            .collect();
        let weights = dual
            .incident
            .par_iter()
            .map(|&e| weights[e as usize])
            .collect();
        Self {
            start: &dual.start,
            faces,
            weights,
        }
    }

    fn faces_of(&self, f: u32) -> &[u32] {
        &self.faces[self.start[f as usize]..self.start[f as usize + 1]]
    }

    fn weights_of(&self, f: u32) -> &[f64] {
        &self.weights[self.start[f as usize]..self.start[f as usize + 1]]
    }
}

/// The faces that may take α: every face not labelled α, or those within `rings` steps of α's
/// region, in ascending order.
fn candidates(
    adjacency: &Adjacency<'_>,
    labels: &[u32],
    alpha: u32,
    rings: Option<usize>,
    mark: &mut [u32],
) -> Vec<u32> {
    let Some(rings) = rings else {
        return (0..labels.len() as u32)
            .filter(|&f| labels[f as usize] != alpha)
            .collect();
    };
    let mut frontier: Vec<u32> = (0..labels.len() as u32)
        .filter(|&f| labels[f as usize] == alpha)
        .collect();
    for &f in &frontier {
        mark[f as usize] = 0;
    }
    let mut touched = frontier.clone();
    let mut out = Vec::new();
    for r in 1..=rings as u32 {
        let mut next = Vec::new();
        for &f in &frontier {
            for &g in adjacency.faces_of(f) {
                if mark[g as usize] == u32::MAX {
                    mark[g as usize] = r;
                    next.push(g);
                }
            }
        }
        if next.is_empty() {
            break;
        }
        out.extend_from_slice(&next);
        touched.extend_from_slice(&next);
        frontier = next;
    }
    for &f in &touched {
        mark[f as usize] = u32::MAX;
    }
    out.sort_unstable();
    out
}

/// The best expansion move on the faces `members` (the others keep their labels): for each
/// member, whether it takes α.
fn expansion_move(
    adjacency: &Adjacency<'_>,
    data: &impl Fn(usize, u32) -> f64,
    labels: &[u32],
    alpha: u32,
    members: &[u32],
    node: &[u32],
    g: &mut Graph,
) -> Vec<bool> {
    g.reset(members.len());
    // Unary costs of keeping (y = 0) and taking α (y = 1). A node on the source side keeps
    // its label and pays its sink arc; on the sink side it takes α and pays its source arc.
    let mut keep: Vec<f64> = members
        .iter()
        .map(|&f| data(f as usize, labels[f as usize]))
        .collect();
    let mut take: Vec<f64> = members.iter().map(|&f| data(f as usize, alpha)).collect();
    for (i, &f) in members.iter().enumerate() {
        let lf = labels[f as usize];
        for (&h, &w) in adjacency.faces_of(f).iter().zip(adjacency.weights_of(f)) {
            let lh = labels[h as usize];
            let j = node[h as usize];
            if j == u32::MAX {
                // A fixed neighbour: its term depends on f alone.
                keep[i] += if lf != lh { w } else { 0.0 };
                take[i] += if alpha != lh { w } else { 0.0 };
                continue;
            }
            if f > h {
                continue; // each pair of members once
            }
            // V(0,0) = A, V(0,1) = B, V(1,0) = C, V(1,1) = D (first index: f).
            let a = if lf != lh { w } else { 0.0 };
            let (b, c, d) = (w, w, 0.0); // neither f nor h is labelled α
            // E = A + (C − A) y_f + (D − C) y_h + (B + C − A − D)(1 − y_f) y_h.
            let j = j as usize;
            add_linear(&mut keep[i], &mut take[i], c - a);
            add_linear(&mut keep[j], &mut take[j], d - c);
            let cross = b + c - a - d;
            if cross > 0.0 {
                g.add_edge(i, j, cross, 0.0);
            }
        }
    }
    for i in 0..members.len() {
        let m = keep[i].min(take[i]);
        g.add_terminal(i, take[i] - m, keep[i] - m);
    }
    g.max_flow();
    (0..members.len()).map(|i| !g.is_source_side(i)).collect()
}

/// Adds `c · y` to a node's (keep, take) costs, keeping both non-negative in difference.
fn add_linear(keep: &mut f64, take: &mut f64, c: f64) {
    if c >= 0.0 {
        *take += c;
    } else {
        *keep -= c;
    }
}

/// The energy change of giving α to the members with `take[i]`.
fn move_delta(
    adjacency: &Adjacency<'_>,
    data: &impl Fn(usize, u32) -> f64,
    labels: &[u32],
    alpha: u32,
    members: &[u32],
    node: &[u32],
    take: &[bool],
) -> f64 {
    let new_label = |f: u32, pos: Option<usize>| -> u32 {
        match pos {
            Some(i) if take[i] => alpha,
            _ => labels[f as usize],
        }
    };
    let mut delta = 0.0;
    for (i, &f) in members.iter().enumerate() {
        if !take[i] {
            continue;
        }
        delta += data(f as usize, alpha) - data(f as usize, labels[f as usize]);
        for (&h, &w) in adjacency.faces_of(f).iter().zip(adjacency.weights_of(f)) {
            let hi = (node[h as usize] != u32::MAX).then(|| node[h as usize] as usize);
            // A pair of two moved faces is counted once, from its smaller face.
            if hi.is_some_and(|j| take[j]) && h < f {
                continue;
            }
            let (old_f, old_h) = (labels[f as usize], labels[h as usize]);
            let (nf, nh) = (alpha, new_label(h, hi));
            delta += w * (f64::from(u8::from(nf != nh)) - f64::from(u8::from(old_f != old_h)));
        }
    }
    delta
}

#[cfg(test)]
mod tests {
    use super::*;
    use imseg_halfedge::dual_graph;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A strip of 2n triangles.
    fn strip(n: usize) -> DualGraph {
        let mut p = Vec::new();
        for i in 0..=n {
            p.push([i as f64, 0.0, 0.0]);
            p.push([i as f64, 1.0, 0.0]);
        }
        let mut t = Vec::new();
        for i in 0..n as u32 {
            let (a, b, c, d) = (2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1);
            t.push([a, b, c]);
            t.push([a, c, d]);
        }
        dual_graph(&p, &t)
    }

    /// Brute-force minimum over all labellings.
    fn brute_min(dual: &DualGraph, w: &[f64], data: &impl Fn(usize, u32) -> f64, k: u32) -> f64 {
        let n = dual.n_faces();
        let mut labels = vec![0u32; n];
        let mut best = f64::INFINITY;
        loop {
            best = best.min(potts_energy(dual, w, data, &labels));
            let mut i = 0;
            while i < n {
                labels[i] += 1;
                if labels[i] < k {
                    break;
                }
                labels[i] = 0;
                i += 1;
            }
            if i == n {
                return best;
            }
        }
    }

    #[test]
    fn energy_never_increases_and_lands_within_twice_the_optimum() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for trial in 0..60 {
            let dual = strip(2 + trial % 3); // 4 to 8 faces
            let k = 3u32;
            let n = dual.n_faces();
            let table: Vec<f64> = (0..n * k as usize)
                .map(|_| rng.gen_range(0.0..4.0))
                .collect();
            let data = |f: usize, l: u32| table[f * k as usize + l as usize];
            let w: Vec<f64> = dual.edges.iter().map(|_| rng.gen_range(0.0..3.0)).collect();
            let mut labels: Vec<u32> = (0..n).map(|_| rng.gen_range(0..k)).collect();
            let config = ExpansionConfig {
                sweeps: 5,
                band_rings: if trial % 2 == 0 { None } else { Some(1) },
            };
            let r = alpha_expansion(&dual, &w, &data, k as usize, &mut labels, &config);
            assert!(r.energy_after <= r.energy_before + 1e-12, "{r:?}");
            for pair in r.sweep_energies.windows(2) {
                assert!(pair[1] <= pair[0] + 1e-12, "{r:?}");
            }
            let exact = potts_energy(&dual, &w, &data, &labels);
            assert!((exact - r.energy_after).abs() < 1e-9);
            // Alpha-expansion's guarantee for Potts: within 2× the global minimum (for the
            // unrestricted moves, run to convergence).
            if config.band_rings.is_none() {
                let best = brute_min(&dual, &w, &data, k);
                assert!(
                    exact <= 2.0 * best + 1e-9,
                    "trial {trial}: {exact} vs {best}"
                );
            }
        }
    }

    #[test]
    fn one_move_finds_the_best_expansion() {
        // With two labels, one expansion move from all-0 on label 1 is the global optimum.
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..40 {
            let dual = strip(4);
            let n = dual.n_faces();
            let table: Vec<f64> = (0..2 * n).map(|_| rng.gen_range(0.0..4.0)).collect();
            let data = |f: usize, l: u32| table[f * 2 + l as usize];
            let w: Vec<f64> = dual.edges.iter().map(|_| rng.gen_range(0.0..3.0)).collect();
            let mut labels = vec![0u32; n];
            let config = ExpansionConfig {
                sweeps: 1,
                band_rings: None,
            };
            let r = alpha_expansion(&dual, &w, &data, 2, &mut labels, &config);
            let best = brute_min(&dual, &w, &data, 2);
            assert!((r.energy_after - best).abs() < 1e-9, "{r:?} vs {best}");
        }
    }

    #[test]
    fn smoothness_snaps_a_noisy_labelling() {
        // Data says label 1 on the right half, with two faces flipped; strong edges clean it.
        let dual = strip(6);
        let n = dual.n_faces();
        let data = |f: usize, l: u32| {
            let right = f >= n / 2;
            let noisy = f == 2 || f == 9;
            let want = u32::from(right != noisy);
            if l == want { 0.0 } else { 1.0 }
        };
        let w = vec![1.5; dual.edges.len()];
        let mut labels: Vec<u32> = (0..n).map(|f| u32::from(f >= n / 2)).collect();
        labels[2] = 1;
        let r = alpha_expansion(
            &dual,
            &w,
            &data,
            2,
            &mut labels,
            &ExpansionConfig::default(),
        );
        let want: Vec<u32> = (0..n).map(|f| u32::from(f >= n / 2)).collect();
        assert_eq!(labels, want, "{r:?}");
    }
}
