//! Shards of a model list ([`Shard`]).

use std::fmt;
use std::str::FromStr;

use crate::EvalError;
use crate::discover::Model;

/// Shard `index` of `count` (0 ≤ index < count): the models whose position in the
/// natural-order list of [`crate::discover()`] is congruent to `index` mod `count`. The split
/// depends on the file names only, so every shard of a cluster job array sees the same list,
/// and the `count` shards partition it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// The whole list: shard 0 of 1.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`, or `None` unless 0 ≤ index < count.
    #[must_use]
    pub fn new(index: usize, count: usize) -> Option<Self> {
        (index < count).then_some(Self { index, count })
    }

    /// The 0-based index i.
    #[must_use]
    pub fn index(self) -> usize {
        self.index
    }

    /// The number of shards n.
    #[must_use]
    pub fn count(self) -> usize {
        self.count
    }

    /// Whether the model at `position` of the list belongs to this shard.
    #[must_use]
    pub fn takes(self, position: usize) -> bool {
        position % self.count == self.index
    }

    /// The models of this shard, in list order.
    #[must_use]
    pub fn select(self, models: &[Model]) -> Vec<Model> {
        models
            .iter()
            .enumerate()
            .filter(|(i, _)| self.takes(*i))
            .map(|(_, m)| m.clone())
            .collect()
    }
}

impl fmt::Display for Shard {
    /// `i/n`, as `--shard` takes it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = EvalError;

    /// Parses `i/n` (spaces around the numbers allowed).
    fn from_str(s: &str) -> Result<Self, EvalError> {
        let bad = || EvalError::BadShard {
            text: s.to_string(),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (i, n) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        Shard::new(i, n).ok_or_else(bad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_validate() {
        let parse = |s: &str| s.parse::<Shard>().ok().map(|s| (s.index(), s.count()));
        assert_eq!(parse("0/2"), Some((0, 2)));
        assert_eq!(parse("1/2"), Some((1, 2)));
        for bad in ["2/2", "3/2", "0/0", "1", "a/2", "-1/2", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        assert_eq!(
            Shard::new(3, 4).map(|s| s.to_string()).as_deref(),
            Some("3/4")
        );
    }
}
