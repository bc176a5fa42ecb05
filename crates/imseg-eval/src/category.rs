//! The Princeton Segmentation Benchmark's categories: twenty models each, by id range, from
//! the benchmark's `README.txt` (Chen, Golovinskiy, Funkhouser 2009).

/// PSB categories by model id range (inclusive). 261–280 (spring) was excluded by the
/// benchmark's authors.
pub const CATEGORIES: [(u32, u32, &str); 19] = [
    (1, 20, "human"),
    (21, 40, "cup"),
    (41, 60, "glasses"),
    (61, 80, "airplane"),
    (81, 100, "ant"),
    (101, 120, "chair"),
    (121, 140, "octopus"),
    (141, 160, "table"),
    (161, 180, "teddy"),
    (181, 200, "hand"),
    (201, 220, "plier"),
    (221, 240, "fish"),
    (241, 260, "bird"),
    (281, 300, "armadillo"),
    (301, 320, "bust"),
    (321, 340, "mech"),
    (341, 360, "bearing"),
    (361, 380, "vase"),
    (381, 400, "fourleg"),
];

/// The category of everything that is not a PSB model id.
pub const OTHER: &str = "other";

/// The PSB category of a model id, or [`OTHER`].
#[must_use]
pub fn category_of(id: u32) -> &'static str {
    CATEGORIES
        .iter()
        .find(|(lo, hi, _)| (*lo..=*hi).contains(&id))
        .map_or(OTHER, |c| c.2)
}

/// The order of categories in a report: the benchmark's, then others by name, [`OTHER`] last.
pub(crate) fn category_rank(name: &str) -> (usize, String) {
    match CATEGORIES.iter().position(|c| c.2 == name) {
        Some(i) => (i, String::new()),
        None if name == OTHER => (CATEGORIES.len() + 1, String::new()),
        None => (CATEGORIES.len(), name.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn categories_follow_the_benchmark_ranges() {
        assert_eq!(category_of(1), "human");
        assert_eq!(category_of(20), "human");
        assert_eq!(category_of(21), "cup");
        assert_eq!(category_of(260), "bird");
        assert_eq!(category_of(270), OTHER);
        assert_eq!(category_of(281), "armadillo");
        assert_eq!(category_of(400), "fourleg");
        assert_eq!(category_of(401), OTHER);
        assert_eq!(category_of(0), OTHER);
    }

    #[test]
    fn reports_list_the_benchmark_categories_first_and_other_last() {
        let mut names = ["other", "zoo", "cup", "human", "apes"];
        names.sort_by_key(|n| category_rank(n));
        assert_eq!(names, ["human", "cup", "apes", "zoo", "other"]);
    }
}
