//! The band study (the seed paper's Figure 3): how far the low eigenvalues move when the mesh is
//! decimated. Each level's band is compared index by index with the finest level's.
//!
//! The levels are solved by the caller (with [`crate::band::band_on_mesh`] on each mesh of
//! `imseg_decimate::decimate_levels_triangles`), so that it can show progress between them;
//! [`BandStudy::new`] turns them into the report.

use serde::Serialize;

/// One solved level: its name, size, band and what solving it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct SolvedLevel {
    /// "full 7949" for the mesh itself, else the vertex count.
    pub name: String,
    /// Vertices of the level.
    pub vertices: usize,
    /// The band, ascending.
    pub eigenvalues: Vec<f64>,
    /// Seconds of the band solve.
    pub seconds: f64,
    /// The decimation's largest projection distance over the bounding-box diagonal (`None`
    /// for the mesh itself).
    pub max_error_relative: Option<f64>,
}

/// One level of the report, against the reference (the first level).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyLevel {
    /// The level's name.
    pub level: String,
    /// Vertices.
    pub vertices: usize,
    /// The band.
    pub eigenvalues: Vec<f64>,
    /// [`relative_deviation`] from the reference's band.
    pub relative_deviation: Vec<f64>,
    /// Leading nonzero eigenvalues (from index 1) within 1 %.
    pub within_1pct: usize,
    /// … within 2 %.
    pub within_2pct: usize,
    /// … within 5 %.
    pub within_5pct: usize,
    /// See [`SolvedLevel::max_error_relative`].
    pub max_error_relative: Option<f64>,
    /// Seconds of the band solve.
    pub band_seconds: f64,
}

/// The study: every level against the first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandStudy {
    /// Name of the reference level (the finest).
    pub reference: String,
    /// Seconds of the decimation to all levels.
    pub decimate_seconds: f64,
    /// The levels, finest first.
    pub levels: Vec<StudyLevel>,
}

impl BandStudy {
    /// The report of `levels` (finest first; the first is the reference). `None` without
    /// levels.
    #[must_use]
    pub fn new(levels: Vec<SolvedLevel>, decimate_seconds: f64) -> Option<Self> {
        let reference = levels.first()?.eigenvalues.clone();
        let reference_name = levels[0].name.clone();
        let levels = levels
            .into_iter()
            .map(|l| {
                let dev = relative_deviation(&l.eigenvalues, &reference);
                StudyLevel {
                    within_1pct: leading_within(&dev, 0.01),
                    within_2pct: leading_within(&dev, 0.02),
                    within_5pct: leading_within(&dev, 0.05),
                    level: l.name,
                    vertices: l.vertices,
                    eigenvalues: l.eigenvalues,
                    relative_deviation: dev,
                    max_error_relative: l.max_error_relative,
                    band_seconds: l.seconds,
                }
            })
            .collect();
        Some(Self {
            reference: reference_name,
            decimate_seconds,
            levels,
        })
    }
}

/// `|λᵢ − λᵢ_ref| / λᵢ_ref` per index; the zero eigenvalues (`λ_ref ≈ 0`) get the absolute
/// deviation divided by the first nonzero reference eigenvalue, so they stay comparable.
#[must_use]
pub fn relative_deviation(values: &[f64], reference: &[f64]) -> Vec<f64> {
    let top = reference.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let scale = reference
        .iter()
        .copied()
        .find(|&v| v > 1e-8 * top)
        .unwrap_or(1.0);
    values
        .iter()
        .zip(reference)
        .map(|(&v, &r)| {
            let denom = if r > 1e-8 * top { r } else { scale };
            (v - r).abs() / denom
        })
        .collect()
}

/// How many leading eigenvalues from index 1 on stay within `tol`.
#[must_use]
pub fn leading_within(dev: &[f64], tol: f64) -> usize {
    dev.iter().skip(1).take_while(|&&d| d <= tol).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deviation_counts_leading_indices_only() {
        let reference = [0.0, 1.0, 2.0, 3.0, 4.0];
        let values = [1e-12, 1.005, 2.03, 3.0, 4.5];
        let dev = relative_deviation(&values, &reference);
        assert!(dev[0] < 1e-11);
        assert_eq!(leading_within(&dev, 0.01), 1);
        // Index 2 deviates by 1.5 %: it stops the 1 % count, and from 2 % on the run goes to
        // index 3; index 4 (12.5 %) ends every run below 20 %.
        assert_eq!(leading_within(&dev, 0.02), 3);
        assert_eq!(leading_within(&dev, 0.05), 3);
        assert_eq!(leading_within(&dev, 0.2), 4);
    }

    #[test]
    fn the_first_level_is_the_reference() {
        let level = |name: &str, eigenvalues: Vec<f64>| SolvedLevel {
            name: name.into(),
            vertices: 10,
            eigenvalues,
            seconds: 0.5,
            max_error_relative: None,
        };
        let study = BandStudy::new(
            vec![
                level("full 10", vec![0.0, 1.0, 2.0]),
                level("5", vec![0.0, 1.1, 2.0]),
            ],
            0.25,
        )
        .expect("two levels");
        assert_eq!(study.reference, "full 10");
        assert_eq!(study.levels[0].within_1pct, 2);
        assert_eq!(study.levels[1].within_5pct, 0);
        assert_eq!(study.levels[1].within_2pct, 0);
        assert!((study.levels[1].relative_deviation[1] - 0.1).abs() < 1e-12);
        assert!(BandStudy::new(Vec::new(), 0.0).is_none());
    }
}
