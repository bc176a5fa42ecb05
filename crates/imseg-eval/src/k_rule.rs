//! How a batch chooses k per model, and the benchmark's ByModel count.

use std::fmt;
use std::str::FromStr;

use imseg_segment::KChoice;

use crate::evaluation::count_segments;

/// How a batch chooses the number of segments of each model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KRule {
    /// The segmentation's own choice (`-k auto`).
    #[default]
    Auto,
    /// The benchmark's ByModel count of the model's ground truths ([`by_model_count`]).
    FromGt,
    /// The same k for every model.
    Fixed(usize),
}

impl KRule {
    /// `auto`, `from-gt` or a positive number.
    ///
    /// # Errors
    /// A message naming the value.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(Self::Auto),
            "from-gt" => Ok(Self::FromGt),
            _ => match s.parse::<usize>() {
                Ok(k) if k >= 1 => Ok(Self::Fixed(k)),
                _ => Err(format!(
                    "-k takes `auto`, `from-gt` or a positive number, not `{s}`"
                )),
            },
        }
    }

    /// The value as typed (`auto`, `from-gt`, `7`): the `k_rule` of a model's report.
    #[must_use]
    pub fn name(self) -> String {
        self.to_string()
    }

    /// The segmentation's k for a model with ground truths `truths` (label lists), or `None`
    /// for [`KRule::FromGt`] without truth.
    #[must_use]
    pub fn choice(self, truths: &[Vec<u32>]) -> Option<KChoice> {
        match self {
            Self::Auto => Some(KChoice::Auto),
            Self::Fixed(k) => Some(KChoice::Fixed(k)),
            Self::FromGt if truths.is_empty() => None,
            Self::FromGt => Some(KChoice::Fixed(by_model_count(truths))),
        }
    }
}

impl fmt::Display for KRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Auto => f.write_str("auto"),
            Self::FromGt => f.write_str("from-gt"),
            Self::Fixed(k) => write!(f, "{k}"),
        }
    }
}

impl FromStr for KRule {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::parse(s)
    }
}

/// The benchmark's ByModel count for methods that take k: the most common segment count among
/// the ground truths (label lists), ties broken toward the median (the lower middle for an
/// even number of truths), then toward the smaller count.
///
/// # Panics
/// If `truths` is empty (there is no count then; [`KRule::choice`] checks).
#[must_use]
pub fn by_model_count(truths: &[Vec<u32>]) -> usize {
    assert!(!truths.is_empty(), "by_model_count needs a ground truth");
    let mut counts: Vec<usize> = truths.iter().map(|t| count_segments(t)).collect();
    counts.sort_unstable();
    let median = counts[(counts.len() - 1) / 2];
    let mut best = (0usize, usize::MAX, 0usize); // (frequency, distance to the median, count)
    let mut i = 0;
    while i < counts.len() {
        let j = counts[i..].iter().take_while(|&&c| c == counts[i]).count();
        let c = counts[i];
        let key = (j, c.abs_diff(median));
        if key.0 > best.0 || (key.0 == best.0 && key.1 < best.1) {
            best = (key.0, key.1, c);
        }
        i += j;
    }
    best.2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_gt_takes_the_most_common_count_then_the_median() {
        let t = |k: u32| (0..k).collect::<Vec<u32>>();
        assert_eq!(by_model_count(&[t(3)]), 3);
        // No count repeats: every count ties, the median wins.
        assert_eq!(by_model_count(&[t(5), t(2), t(9)]), 5);
        assert_eq!(by_model_count(&[t(6), t(4), t(8), t(2)]), 4);
        // The most common count wins over the median.
        assert_eq!(by_model_count(&[t(2), t(2), t(5), t(7), t(9)]), 2);
        // Two modes: the one nearer the median (5) wins; equally near, the smaller.
        assert_eq!(by_model_count(&[t(2), t(2), t(6), t(6), t(5)]), 6);
        assert_eq!(by_model_count(&[t(4), t(4), t(6), t(6), t(5)]), 4);
    }

    #[test]
    fn k_rules_parse() {
        assert_eq!(KRule::parse("auto").ok(), Some(KRule::Auto));
        assert_eq!(KRule::parse("from-gt").ok(), Some(KRule::FromGt));
        assert_eq!(KRule::parse("7").ok(), Some(KRule::Fixed(7)));
        assert!(KRule::parse("0").is_err());
        assert!(KRule::parse("many").is_err());
    }

    #[test]
    fn names_read_back() {
        for rule in [KRule::Auto, KRule::FromGt, KRule::Fixed(12)] {
            assert_eq!(KRule::parse(&rule.name()), Ok(rule));
        }
    }
}
