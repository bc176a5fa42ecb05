//! Optimal one-to-one matching between two labelings of the same elements, and the fraction of
//! elements on which they agree after it.
//!
//! References: H. W. Kuhn, "The Hungarian method for the assignment problem", Naval Research
//! Logistics Quarterly 1955; J. Munkres, "Algorithms for the assignment and transportation
//! problems", SIAM J. 1957 (the O(n³) shortest-augmenting-path form with potentials used here).
//!
//! Label numbers of two segmentations are arbitrary, so comparing "part membership" needs a
//! matching: the contingency table `W[i][j]` = weight of elements with label i in `a` and label
//! j in `b` is built in O(n log n), and the one-to-one matching of maximum total overlap is
//! found on it in O(m³), m = max(#labels of a, #labels of b).

use crate::EvalError;

/// The optimal matching of the labels of `a` to the labels of `b`.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LabelMatching {
    /// Matched pairs `(label in a, label in b)`, ascending by the `a` label. Pairs with zero
    /// overlap are left out (such an `a` label is effectively unmatched), so with different
    /// label counts some labels of the larger side stay unmatched.
    pub pairs: Vec<(u32, u32)>,
    /// Weighted fraction of elements whose labels correspond under `pairs`, in [0, 1].
    pub agreement: f64,
    /// Total weight of those elements (`agreement · total_weight`).
    pub matched_weight: f64,
    /// Total weight of all elements (the element count for unit weights).
    pub total_weight: f64,
}

impl LabelMatching {
    /// The `b` label matched to the `a` label `label_a`, if any. O(log #pairs).
    pub fn map(&self, label_a: u32) -> Option<u32> {
        self.pairs
            .binary_search_by_key(&label_a, |p| p.0)
            .ok()
            .map(|i| self.pairs[i].1)
    }
}

/// The maximum-weight one-to-one assignment of rows to columns of the dense row-major
/// `n_rows × n_cols` matrix `weights` (rectangular allowed; missing rows/columns are padded with
/// zero weight). Returns, for each row, its column or `None` when the row is left over (more rows
/// than columns). Ties between equally good assignments are broken deterministically by the
/// algorithm's fixed scan order. O(m³) with m = max(n_rows, n_cols).
///
/// # Panics
/// If `weights.len() != n_rows * n_cols` or a weight is not finite (caller bug).
pub fn max_weight_assignment(weights: &[f64], n_rows: usize, n_cols: usize) -> Vec<Option<usize>> {
    assert_eq!(
        weights.len(),
        n_rows * n_cols,
        "max_weight_assignment: matrix must be n_rows * n_cols"
    );
    assert!(
        weights.iter().all(|w| w.is_finite()),
        "max_weight_assignment: weights must be finite"
    );
    let m = n_rows.max(n_cols);
    if m == 0 {
        return Vec::new();
    }
    let wmax = weights.iter().fold(0.0f64, |a, &b| a.max(b));
    // Minimize cost = wmax - w over the padded square matrix (padding has w = 0).
    let cost = |i: usize, j: usize| -> f64 {
        if i < n_rows && j < n_cols {
            wmax - weights[i * n_cols + j]
        } else {
            wmax
        }
    };
    // Shortest augmenting paths with potentials (1-based; column 0 is the virtual start).
    let inf = f64::INFINITY;
    let mut u = vec![0.0; m + 1];
    let mut v = vec![0.0; m + 1];
    let mut p = vec![0usize; m + 1]; // p[j] = row matched to column j
    let mut way = vec![0usize; m + 1];
    for i in 1..=m {
        p[0] = i;
        let mut j0 = 0usize;
        let mut minv = vec![inf; m + 1];
        let mut used = vec![false; m + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0usize;
            for j in 1..=m {
                if !used[j] {
                    let cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=m {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut row_to_col = vec![None; n_rows];
    for j in 1..=m {
        let i = p[j];
        if i >= 1 && i <= n_rows && j <= n_cols {
            row_to_col[i - 1] = Some(j - 1);
        }
    }
    row_to_col
}

/// Distinct sorted labels and the index of each element's label in that list.
fn dense_labels(labels: &[u32]) -> (Vec<u32>, Vec<usize>) {
    let mut distinct = labels.to_vec();
    distinct.sort_unstable();
    distinct.dedup();
    let idx = labels
        .iter()
        .map(|l| distinct.binary_search(l).expect("label is in its own set"))
        .collect();
    (distinct, idx)
}

/// The optimal one-to-one matching between the labels of `a` and `b` (same elements, same
/// order), maximizing the total weight of elements whose labels are matched, and the resulting
/// agreement. `weights` (one per element, e.g. face areas) defaults to 1 per element.
///
/// # Errors
/// [`EvalError::Empty`] for no elements, [`EvalError::LengthMismatch`] when `b` or
/// `weights` differ in length from `a`, [`EvalError::InvalidWeight`] for a weight that is
/// negative or not finite (zero is allowed), [`EvalError::ZeroArea`] when all weights are 0.
pub fn best_matching(
    a: &[u32],
    b: &[u32],
    weights: Option<&[f64]>,
) -> Result<LabelMatching, EvalError> {
    if a.is_empty() {
        return Err(EvalError::Empty { what: "labels" });
    }
    if b.len() != a.len() {
        return Err(EvalError::LengthMismatch {
            what: "second labeling",
            expected: a.len(),
            actual: b.len(),
        });
    }
    if let Some(w) = weights {
        if w.len() != a.len() {
            return Err(EvalError::LengthMismatch {
                what: "matching weights",
                expected: a.len(),
                actual: w.len(),
            });
        }
        if let Some(i) = w.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
            return Err(EvalError::InvalidWeight {
                index: i,
                value: w[i],
            });
        }
    }
    let (la, ia) = dense_labels(a);
    let (lb, ib) = dense_labels(b);
    let (na, nb) = (la.len(), lb.len());
    let mut table = vec![0.0; na * nb];
    let mut total = 0.0;
    for e in 0..a.len() {
        let w = weights.map_or(1.0, |w| w[e]);
        table[ia[e] * nb + ib[e]] += w;
        total += w;
    }
    if total <= 0.0 {
        return Err(EvalError::ZeroArea);
    }
    let assignment = max_weight_assignment(&table, na, nb);
    let mut pairs = Vec::new();
    let mut matched = 0.0;
    for (i, col) in assignment.iter().enumerate() {
        if let Some(j) = *col {
            let w = table[i * nb + j];
            if w > 0.0 {
                pairs.push((la[i], lb[j]));
                matched += w;
            }
        }
    }
    Ok(LabelMatching {
        pairs,
        agreement: matched / total,
        matched_weight: matched,
        total_weight: total,
    })
}

/// The agreement of [`best_matching`]: the weighted fraction of elements whose labels agree
/// after the optimal one-to-one matching of `a`'s labels to `b`'s, in [0, 1] (1 for two
/// labelings that differ only by a permutation of label numbers).
///
/// # Example
/// ```
/// use imseg_eval::matching::best_matching_agreement;
/// // The same parts under other numbers agree fully; one moved element costs 1/4.
/// assert_eq!(best_matching_agreement(&[0, 0, 1, 1], &[5, 5, 2, 2], None).unwrap(), 1.0);
/// assert_eq!(best_matching_agreement(&[0, 0, 1, 1], &[5, 2, 2, 2], None).unwrap(), 0.75);
/// ```
///
/// # Errors
/// As [`best_matching`].
pub fn best_matching_agreement(
    a: &[u32],
    b: &[u32],
    weights: Option<&[f64]>,
) -> Result<f64, EvalError> {
    best_matching(a, b, weights).map(|m| m.agreement)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Best total over all injective row→column maps, by brute force (small sizes only).
    fn brute(w: &[f64], r: usize, c: usize) -> f64 {
        fn go(w: &[f64], r: usize, c: usize, row: usize, used: &mut Vec<bool>) -> f64 {
            if row == r {
                return 0.0;
            }
            // Leaving the row unmatched is allowed (weight 0) — needed when r > c.
            let mut best = go(w, r, c, row + 1, used);
            for j in 0..c {
                if !used[j] {
                    used[j] = true;
                    best = best.max(w[row * c + j] + go(w, r, c, row + 1, used));
                    used[j] = false;
                }
            }
            best
        }
        go(w, r, c, 0, &mut vec![false; c])
    }

    #[test]
    fn hungarian_matches_brute_force() {
        let mut s = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for (r, c) in [(1, 1), (2, 3), (3, 2), (4, 4), (5, 3), (3, 6), (6, 6)] {
            for _ in 0..20 {
                let w: Vec<f64> = (0..r * c).map(|_| (next() * 10.0).floor()).collect();
                let a = max_weight_assignment(&w, r, c);
                let mut used = vec![false; c];
                let mut total = 0.0;
                for (i, col) in a.iter().enumerate() {
                    if let Some(j) = *col {
                        assert!(!used[j], "column used twice");
                        used[j] = true;
                        total += w[i * c + j];
                    }
                }
                assert_eq!(a.iter().flatten().count(), r.min(c));
                assert_eq!(total, brute(&w, r, c), "{r}x{c} {w:?}");
            }
        }
    }
}
