//! Vertex reordering for memory locality.
//!
//! Sparse matrix–vector products and triangular solves are memory bound: with the vertices of a
//! 1M-vertex mesh in random order they were measured 2.6–3.6× slower than in a spatially
//! coherent order. Files usually come in a coherent order, but not always (merged scans,
//! exported scene graphs), so the pipeline sorts vertices along a Morton (Z-order) curve before
//! assembling the operators, and maps every per-vertex result back to the input order.

/// A permutation of the vertices: `order[new] = old` and `rank[old] = new`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reordering {
    /// `order[new] = old`: the input vertex at each new position.
    pub order: Vec<u32>,
    /// `rank[old] = new`: the new position of each input vertex.
    pub rank: Vec<u32>,
}

impl Reordering {
    /// The identity permutation of `n` vertices.
    #[must_use]
    pub fn identity(n: usize) -> Self {
        let order: Vec<u32> = (0..n as u32).collect();
        Self {
            rank: order.clone(),
            order,
        }
    }

    /// Whether this is the identity.
    #[must_use]
    pub fn is_identity(&self) -> bool {
        self.order.iter().enumerate().all(|(i, &o)| i as u32 == o)
    }

    /// Positions in the new order.
    #[must_use]
    pub fn apply_positions(&self, positions: &[[f64; 3]]) -> Vec<[f64; 3]> {
        self.order.iter().map(|&o| positions[o as usize]).collect()
    }

    /// Triangles renumbered into the new vertex order (face order unchanged).
    #[must_use]
    pub fn apply_triangles(&self, triangles: &[[u32; 3]]) -> Vec<[u32; 3]> {
        triangles
            .iter()
            .map(|t| t.map(|v| self.rank[v as usize]))
            .collect()
    }

    /// A per-vertex value in the new order, taken back to the input order.
    #[must_use]
    pub fn restore<T: Copy>(&self, values_new: &[T]) -> Vec<T> {
        self.rank.iter().map(|&r| values_new[r as usize]).collect()
    }
}

/// The Morton (Z-order) permutation of `positions`: coordinates are quantized to 21 bits per
/// axis over the bounding box and vertices sorted by interleaved code, ties by input index, so
/// the result is deterministic. Non-finite coordinates sort as the box minimum.
#[must_use]
pub fn morton_order(positions: &[[f64; 3]]) -> Reordering {
    let n = positions.len();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in positions {
        for a in 0..3 {
            if p[a].is_finite() {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
    }
    let extent = (0..3)
        .map(|a| hi[a] - lo[a])
        .fold(0.0_f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let scale = f64::from((1u32 << 21) - 1) / extent;
    let mut keyed: Vec<(u64, u32)> = positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let q = |a: usize| -> u64 {
                let t = (p[a] - lo[a]) * scale;
                if t.is_finite() && t > 0.0 {
                    (t as u64).min((1 << 21) - 1)
                } else {
                    0
                }
            };
            (
                imseg_halfedge::geometry::morton_code([q(0), q(1), q(2)]),
                i as u32,
            )
        })
        .collect();
    keyed.sort_unstable();
    let order: Vec<u32> = keyed.into_iter().map(|(_, i)| i).collect();
    let mut rank = vec![0u32; n];
    for (new, &old) in order.iter().enumerate() {
        rank[old as usize] = new as u32;
    }
    Reordering { order, rank }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutation_round_trips() {
        let positions: Vec<[f64; 3]> = (0..50)
            .map(|i| {
                let t = f64::from(i * 37 % 50);
                [t.sin(), t.cos(), t * 0.1]
            })
            .collect();
        let r = morton_order(&positions);
        let mut seen = r.order.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..50).collect::<Vec<u32>>());
        let moved = r.apply_positions(&positions);
        assert_eq!(r.restore(&moved), positions);
        let tris = vec![[0u32, 1, 2], [3, 4, 5]];
        let renumbered = r.apply_triangles(&tris);
        for (t, u) in tris.iter().zip(&renumbered) {
            for c in 0..3 {
                assert_eq!(moved[u[c] as usize], positions[t[c] as usize]);
            }
        }
    }

    #[test]
    fn sorted_points_on_a_line_keep_their_order() {
        let positions: Vec<[f64; 3]> = (0..10).map(|i| [f64::from(i), 0.0, 0.0]).collect();
        assert!(morton_order(&positions).is_identity());
        let reversed: Vec<[f64; 3]> = positions.iter().rev().copied().collect();
        let r = morton_order(&reversed);
        assert_eq!(r.order, (0..10).rev().collect::<Vec<u32>>());
    }
}
