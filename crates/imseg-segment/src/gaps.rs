//! Candidate segment counts k from gaps in the Laplace–Beltrami spectrum.
//!
//! References: the seed paper, Sec. 4.1 "The number of segments" and Algorithm 1 step 3 ("we
//! identify a gap by the k_i-th eigenvalue where it starts"); M. Meilă, J. Shi, "A random walks
//! view of spectral segmentation", AISTATS 2001 (the first k piecewise-constant eigenvectors are
//! separated from the rest by a gap); H. Weyl's law for surfaces, λ_k ≈ 4πk / Area (eigenvalues
//! of a closed surface grow linearly in k, so the mean spacing is roughly constant).
//!
//! # Conventions
//!
//! The band is the ascending list λ_0 ≤ λ_1 ≤ … ≤ λ_{B−1} of the generalized problem
//! L x = λ M x with L positive semidefinite (so λ_0 ≈ 0 for a connected mesh). Candidate k means
//! "use the first k eigenfunctions and make k segments"; its gap lies between λ_{k−1} and λ_k
//! (0-based), so k ranges over 1..=B−1.
//!
//! # Several components
//!
//! A mesh with c connected components has c zero eigenvalues (one constant per component). The
//! first c eigenvalues are counted by [`count_zero_eigenvalues`]; candidates with k < c are never
//! reported because the first k < c eigenfunctions cannot even separate the components, and the
//! gap at k = c (from 0 to λ_c) is an ordinary candidate. Eigenvalues within the zero tolerance
//! are treated as exactly 0 in every score.
//!
//! For c ≥ 2 that candidate (one segment per component) has relative gap exactly 1, so under
//! [`GapRule::Relative`] and [`GapRule::Weyl`] it scores 1 and c^exponent, which usually ranks
//! it first; a caller that wants structure finer than the components passes
//! `k_range = (c + 1, _)`.
//!
//! # Adding a rule
//!
//! Add a variant to [`GapRule`] and one arm in `score`; the rules only see the band (with the
//! zeros clamped), the candidate k and the zero count.

use serde::{Deserialize, Serialize};

use crate::SegmentError;

/// Eigenvalues with |λ| ≤ `ZERO_EIGENVALUE_TOL · max_i |λ_i|` count as zero. Shift-invert
/// solvers return the zero eigenvalue of a connected mesh at ~1e-14 relative (measured on
/// spheres in `../shared/peers/RESULTS.md`); the smallest genuine eigenvalue of a thin
/// dumbbell is many orders larger, so 1e-8 separates the two with margin on both sides.
pub const ZERO_EIGENVALUE_TOL: f64 = 1e-8;

/// How candidates are scored; larger is better.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum GapRule {
    /// The paper's literal rule: the absolute gap λ_k − λ_{k−1}. Because the spacing of a
    /// discrete spectrum tends to widen with k (discretization error grows like λ²h², thin parts
    /// bend the low end), this picks k near the top of the band on most shapes.
    Absolute,
    /// The relative gap (λ_k − λ_{k−1}) / λ_k, scale-free in [0, 1] (the Python peer's default,
    /// used there with k ≥ 3; pass `k_range = (3, _)` to reproduce it). For a linearly growing
    /// spectrum it decays like 1/k, so it favours small k; at k = c (the number of zero
    /// eigenvalues) it is always exactly 1, its maximum, so that k always ranks first when in
    /// range.
    Relative,
    /// The relative gap scaled by a power of k: `(λ_k − λ_{k−1}) / λ_k · k^exponent`.
    ///
    /// Why: by Weyl's law λ_k ≈ 4πk / Area, so `λ_k / k` is the mean spacing of the band below
    /// k and `k · gap / λ_k` is the gap in units of that spacing: scale-free and, for a
    /// spectrum without structure, the same for every k (`exponent = 1`). `exponent = 0` is
    /// [`GapRule::Relative`], which prefers small k like 1/k. In between, `k^(exponent − 1)`
    /// is a mild prior towards fewer segments, which is what human segmenters show.
    ///
    /// Measured (scratch harness, not part of the crate): first 40 eigenvalues of the
    /// cotangent Laplacian with mixed-Voronoi mass at full resolution on the 38 PSB dev meshes,
    /// best candidate in k ∈ [2, 20] (resp. [3, 20]) against the range of the human segment
    /// counts of each mesh. Inside the human range: exponent 0 (Relative) 10/38 (15/38);
    /// 0.5: 15 (17); 0.7: 18 (21); **0.75: 20 (22)**; 0.8: 20 (21); 1.0: 18 (18); Absolute
    /// 15 (on [2, 20]); LocalSpacing w = 3: 14 (17). Mean |k − median human count| at 0.75: 3.58
    /// (3.39), against 4.71 (3.45) for Relative. The default exponent 0.75 sits in the middle
    /// of the 0.7–0.8 plateau rather than on a tuned peak.
    Weyl {
        /// Power of k (default 0.75); 0 gives the relative gap, 1 the Weyl-normalized gap.
        exponent: f64,
    },
    /// The gap divided by the local mean spacing of the band around it:
    /// `(λ_k − λ_{k−1}) / mean{ λ_j − λ_{j−1} : j ∈ [k−w, k+w], j ≠ k, j ≥ c }` with
    /// `w = half_width`, clipped to the band and floored at a millionth of the mean spacing of
    /// the whole band (c is the number of zero eigenvalues).
    ///
    /// Why: by Weyl's law the spacing is roughly constant, so a gap only means something
    /// relative to the spacing of its neighbourhood. Normalizing locally removes the 1/k bias of
    /// [`GapRule::Relative`] and the upward drift of [`GapRule::Absolute`] (any smooth trend in
    /// the spacing cancels), is invariant to the mesh's scale, and stays finite for exact
    /// multiplets (a cluster of near-equal eigenvalues followed by a jump, the signature of k
    /// similar protrusions, scores very high, as it should). The gap itself is excluded from
    /// its own reference so one huge gap does not hide itself. On the PSB dev meshes (see
    /// [`GapRule::Weyl`]) it picks k too high (14/38 inside the human range with w = 3), since
    /// it has no preference for few segments.
    LocalSpacing {
        /// Number of neighbouring gaps on each side in the reference mean (default 3).
        half_width: usize,
    },
}

impl Default for GapRule {
    /// `Weyl { exponent: 0.75 }` (see there for why and what was measured).
    fn default() -> Self {
        GapRule::DEFAULT
    }
}

impl GapRule {
    /// The default rule, `Weyl { exponent: 0.75 }`.
    pub const DEFAULT: GapRule = GapRule::Weyl { exponent: 0.75 };

    /// The rules with a name, in the order the command line lists them: the default, the
    /// paper's absolute gap and the relative gap.
    pub const NAMED: [GapRule; 3] = [GapRule::DEFAULT, GapRule::Absolute, GapRule::Relative];

    /// The rule's name on the command line and in the Python bindings (`default`, `absolute`,
    /// `relative`); `None` for a rule built with other parameters.
    #[must_use]
    pub fn name(self) -> Option<&'static str> {
        match self {
            GapRule::Absolute => Some("absolute"),
            GapRule::Relative => Some("relative"),
            rule if rule == GapRule::DEFAULT => Some("default"),
            GapRule::Weyl { .. } | GapRule::LocalSpacing { .. } => None,
        }
    }
}

/// `--gap-rule default|absolute|relative` (the `clap` feature); the parameterized rules are
/// reachable from the library only.
#[cfg(feature = "clap")]
impl clap::ValueEnum for GapRule {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::NAMED
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self {
            GapRule::Absolute => "The paper's literal rule: the largest absolute gap λ_k − λ_{k−1}",
            GapRule::Relative => {
                "The largest relative gap (λ_k − λ_{k−1}) / λ_k with k ≥ 3 (the Python peer's \
                 default)"
            }
            _ => "Our default ranking (documented in the imseg-segment README)",
        };
        Some(clap::builder::PossibleValue::new(self.name()?).help(help))
    }
}

/// One candidate number of segments.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Candidate {
    /// Number of segments (and of eigenfunctions used): the gap lies between λ_{k−1} and λ_k.
    pub k: usize,
    /// The rule's score, larger is better (units depend on the rule; see [`GapRule`]).
    pub score: f64,
    /// The absolute gap λ_k − λ_{k−1} in eigenvalue units (1 / length²), zeros clamped.
    pub gap: f64,
}

/// Number of leading eigenvalues of `band` that are zero within [`ZERO_EIGENVALUE_TOL`]
/// relative to the largest |λ|: the number of connected components, for a Laplacian band.
/// An all-zero band returns its length.
pub fn count_zero_eigenvalues(band: &[f64]) -> usize {
    let scale = band.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    band.iter()
        .take_while(|x| x.abs() <= ZERO_EIGENVALUE_TOL * scale)
        .count()
}

/// All candidates k in `k_range = (k_min, k_max)` (inclusive) ranked by `rule`, best first; ties
/// in score go to the smaller k.
///
/// The range is clipped to `max(k_min, c, 1) ..= min(k_max, B − 1)` where c =
/// [`count_zero_eigenvalues`] (k must be at least the number of components) and B the band
/// length (λ_k must exist). An empty clipped range gives an empty list.
///
/// # Example
/// ```
/// use imseg_segment::gaps::{GapRule, rank_gaps};
/// // A connected mesh (λ_0 = 0) whose first four eigenvalues cluster before a jump: k = 4.
/// let band = [0.0, 1.0, 1.1, 1.2, 5.0, 5.5, 6.0, 6.4, 7.0];
/// let best = rank_gaps(&band, GapRule::default(), (2, 8)).unwrap();
/// assert_eq!(best[0].k, 4);
/// assert!((best[0].gap - 3.8).abs() < 1e-12);
/// ```
///
/// # Errors
/// [`SegmentError::Empty`] for an empty band, [`SegmentError::NonFinite`] for NaN/∞ entries,
/// [`SegmentError::UnsortedBand`] if an eigenvalue is below its predecessor by more than
/// 1e-12 of the band's scale (round-off below that is tolerated).
pub fn rank_gaps(
    band: &[f64],
    rule: GapRule,
    k_range: (usize, usize),
) -> Result<Vec<Candidate>, SegmentError> {
    if band.is_empty() {
        return Err(SegmentError::Empty { what: "band" });
    }
    if let Some(i) = band.iter().position(|x| !x.is_finite()) {
        return Err(SegmentError::NonFinite {
            what: "band",
            index: i,
        });
    }
    let scale = band.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for i in 1..band.len() {
        if band[i] < band[i - 1] - 1e-12 * scale {
            return Err(SegmentError::UnsortedBand {
                index: i,
                value: band[i],
                prev_index: i - 1,
            });
        }
    }
    let c = count_zero_eigenvalues(band);
    // Clamp the zeros (and round-off negatives) to exactly 0 and make the band monotone so that
    // every gap is >= 0.
    let mut lam: Vec<f64> = band
        .iter()
        .enumerate()
        .map(|(i, &x)| if i < c { 0.0 } else { x.max(0.0) })
        .collect();
    for i in 1..lam.len() {
        lam[i] = lam[i].max(lam[i - 1]);
    }
    let b = lam.len();
    let lo = k_range.0.max(c).max(1);
    let hi = k_range.1.min(b.saturating_sub(1));
    let mut out: Vec<Candidate> = (lo..=hi)
        .map(|k| Candidate {
            k,
            score: score(&lam, c, k, rule),
            gap: lam[k] - lam[k - 1],
        })
        .collect();
    out.sort_by(|a, b| b.score.total_cmp(&a.score).then(a.k.cmp(&b.k)));
    Ok(out)
}

/// Score of candidate `k` (1 <= k <= B−1, k >= c) on the clamped monotone band `lam`.
fn score(lam: &[f64], c: usize, k: usize, rule: GapRule) -> f64 {
    let gap = lam[k] - lam[k - 1];
    match rule {
        GapRule::Absolute => gap,
        GapRule::Relative => {
            if lam[k] > 0.0 {
                gap / lam[k]
            } else {
                0.0
            }
        }
        GapRule::Weyl { exponent } => {
            if lam[k] > 0.0 {
                gap / lam[k] * (k as f64).powf(exponent)
            } else {
                0.0
            }
        }
        GapRule::LocalSpacing { half_width } => {
            let b = lam.len();
            // Gaps are indexed by j = 1..B-1 (gap j between λ_{j-1} and λ_j); only j >= max(c,1)
            // are real spacings (below c both ends are zero eigenvalues).
            let first = c.max(1);
            let global = if b - 1 > first {
                (lam[b - 1] - lam[first - 1]) / (b - first) as f64
            } else {
                gap
            };
            let lo = k.saturating_sub(half_width).max(first);
            let hi = (k + half_width).min(b - 1);
            let (mut sum, mut count) = (0.0, 0usize);
            for j in lo..=hi {
                if j != k {
                    sum += lam[j] - lam[j - 1];
                    count += 1;
                }
            }
            let local = if count > 0 {
                sum / count as f64
            } else {
                global
            };
            let reference = local.max(1e-6 * global);
            if reference > 0.0 {
                gap / reference
            } else {
                0.0
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_count_uses_relative_tolerance() {
        assert_eq!(count_zero_eigenvalues(&[1e-15, -2e-15, 0.5, 1.0]), 2);
        assert_eq!(count_zero_eigenvalues(&[1e-3, 0.5, 1.0]), 0);
        assert_eq!(count_zero_eigenvalues(&[0.0, 0.0]), 2);
    }

    #[test]
    fn local_spacing_excludes_the_gap_itself() {
        // Band 0,1,2,3,13,14,15,16: gap at k=4 is 10, its neighbours (w=3: j=1..7 without 4)
        // are all 1, so the score is exactly 10.
        let lam = [0.0, 1.0, 2.0, 3.0, 13.0, 14.0, 15.0, 16.0];
        let s = score(&lam, 1, 4, GapRule::LocalSpacing { half_width: 3 });
        assert_eq!(s, 10.0);
    }
}
