//! Natural order of names: digit runs compare as numbers (`2 < 10 < 21`), so PSB model ids
//! come out numerically and `1_9` comes before `1_10`.

/// A piece of a name for natural ordering: digit runs compare by value (leading zeros ignored,
/// then by their text), and numbers sort before text.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Part {
    Num(usize, String),
    Text(String),
}

/// The natural-order key of a name: compare keys to sort names in natural order.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct NaturalKey(Vec<Part>);

/// The natural-order key of `s` (`"1_10"` after `"1_9"`, `"21"` after `"3"`, `"007"` after
/// `"3"` and before `"21"`).
///
/// ```
/// use imseg_eval::natural_key;
/// let mut names = vec!["21", "3", "100", "a10", "a2"];
/// names.sort_by_cached_key(|n| natural_key(n));
/// assert_eq!(names, ["3", "21", "100", "a2", "a10"]);
/// ```
#[must_use]
pub fn natural_key(s: &str) -> NaturalKey {
    let mut parts = Vec::new();
    let mut rest = s;
    while let Some(c) = rest.chars().next() {
        let digit = c.is_ascii_digit();
        let end = rest
            .find(|ch: char| ch.is_ascii_digit() != digit)
            .unwrap_or(rest.len());
        let (run, tail) = rest.split_at(end);
        parts.push(if digit {
            let trimmed = run.trim_start_matches('0');
            Part::Num(trimmed.len(), format!("{trimmed}|{run}"))
        } else {
            Part::Text(run.to_string())
        });
        rest = tail;
    }
    NaturalKey(parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn natural_order_sorts_ids_numerically() {
        let mut names = vec!["21", "3", "100", "1_10", "1_9", "b", "a2", "a10", "007"];
        names.sort_by_cached_key(|n| natural_key(n));
        assert_eq!(
            names,
            ["1_9", "1_10", "3", "007", "21", "100", "a2", "a10", "b"]
        );
    }
}
