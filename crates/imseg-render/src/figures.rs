//! The seed paper's band figures as [`Panel`]s for [`crate::plot_svg`]: the band with its
//! largest gaps (Figure 1) and the band across decimation levels (Figure 3).

use crate::{Panel, Series};

/// The band against its index, the chosen gaps shaded: the seed paper's Figure 1.
///
/// - `name`: the mesh's name, in the title `band of {name}`;
/// - `eigenvalues`: the band, ascending, drawn at x = 0, 1, …;
/// - `solved_vertices`: the vertices of the mesh the band was solved on, for the legend
///   (`{n} vertices`);
/// - `gaps`: the `k` of each gap to shade (the gap between eigenvalues `k − 1` and `k`,
///   labelled `k={k}`), e.g. the best-ranked candidates for the number of segments.
#[must_use]
pub fn band_panel(
    name: &str,
    eigenvalues: &[f64],
    solved_vertices: usize,
    gaps: &[usize],
) -> Panel {
    Panel {
        title: format!("band of {name}"),
        x_label: "index".into(),
        y_label: "eigenvalue".into(),
        series: vec![Series {
            label: format!("{solved_vertices} vertices"),
            points: indexed(eigenvalues, 0),
        }],
        marks: gaps
            .iter()
            .map(|&k| (k as f64 - 1.0, k as f64, format!("k={k}")))
            .collect(),
    }
}

/// One level of a band study: a band solved on one version of the mesh.
#[derive(Debug, Clone, Copy)]
pub struct StudyLevel<'a> {
    /// The legend of the level's lines, e.g. `2000 v`.
    pub label: &'a str,
    /// The level's band, ascending.
    pub eigenvalues: &'a [f64],
    /// `|λᵢ − λᵢ_ref| / λᵢ_ref` per index against the reference level (any normalization the
    /// caller chooses for the zero eigenvalues); index 0 is not drawn.
    pub deviations: &'a [f64],
}

/// How a band survives decimation, the seed paper's Figure 3: the bands of all levels in
/// one panel (`band across decimation levels: {name}`), and in a second their deviations
/// from the level called `reference` (`relative deviation from '{reference}'`), from index 1
/// on, since λ₀ = 0 has no relative deviation. Levels are drawn in the order given, one
/// colour each.
#[must_use]
pub fn band_study_panels(name: &str, reference: &str, levels: &[StudyLevel<'_>]) -> [Panel; 2] {
    let series = |points: &dyn Fn(&StudyLevel<'_>) -> Vec<(f64, f64)>| -> Vec<Series> {
        levels
            .iter()
            .map(|l| Series {
                label: l.label.to_string(),
                points: points(l),
            })
            .collect()
    };
    let bands = Panel {
        title: format!("band across decimation levels: {name}"),
        x_label: "index".into(),
        y_label: "eigenvalue".into(),
        series: series(&|l| indexed(l.eigenvalues, 0)),
        marks: Vec::new(),
    };
    let deviations = Panel {
        title: format!("relative deviation from '{reference}'"),
        x_label: "index".into(),
        y_label: "|λ − λ_ref| / λ_ref".into(),
        series: series(&|l| indexed(l.deviations, 1)),
        marks: Vec::new(),
    };
    [bands, deviations]
}

/// `(i, values[i])` for `i ≥ from`.
fn indexed(values: &[f64], from: usize) -> Vec<(f64, f64)> {
    values
        .iter()
        .enumerate()
        .skip(from)
        .map(|(i, &v)| (i as f64, v))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_panel_shades_the_gaps_before_index_k() {
        let p = band_panel("cat.obj", &[0.0, 1.0, 4.0], 2000, &[2, 1]);
        assert_eq!(p.title, "band of cat.obj");
        assert_eq!(p.series.len(), 1);
        assert_eq!(p.series[0].label, "2000 vertices");
        assert_eq!(p.series[0].points, vec![(0.0, 0.0), (1.0, 1.0), (2.0, 4.0)]);
        assert_eq!(
            p.marks,
            vec![(1.0, 2.0, "k=2".to_string()), (0.0, 1.0, "k=1".to_string())]
        );
    }

    #[test]
    fn band_study_draws_deviations_from_index_one() {
        let levels = [
            StudyLevel {
                label: "full 900",
                eigenvalues: &[0.0, 1.0, 2.0],
                deviations: &[0.0, 0.0, 0.0],
            },
            StudyLevel {
                label: "300 v",
                eigenvalues: &[1e-13, 1.1, 2.4],
                deviations: &[1e-13, 0.1, 0.2],
            },
        ];
        let [bands, dev] = band_study_panels("m.off", "full 900", &levels);
        assert_eq!(bands.title, "band across decimation levels: m.off");
        assert_eq!(dev.title, "relative deviation from 'full 900'");
        let labels: Vec<&str> = dev.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(labels, ["full 900", "300 v"]);
        assert_eq!(bands.series[1].points[2], (2.0, 2.4));
        assert_eq!(dev.series[1].points, vec![(1.0, 0.1), (2.0, 0.2)]);
    }
}
