//! Small SVG line plots: panels of lines with axes, ticks, a legend and shaded intervals,
//! stacked vertically. Hand-written SVG: no plotting dependency, no fonts to ship, opens in
//! any browser. The text is a pure function of the panels (numbers printed with fixed
//! precision), so the same data give the same bytes.

use std::fmt::Write;

/// One line of a plot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y), joined in this order; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
}

/// A panel: axes, several series, optional vertical markers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Label of the x axis.
    pub x_label: String,
    /// Label of the y axis.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Marked intervals `(from, to, label)` on the x axis (e.g. the large gaps), drawn as
    /// shaded bands with the label on top.
    pub marks: Vec<(f64, f64, String)>,
}

const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];
const PANEL_W: f64 = 640.0;
const PANEL_H: f64 = 360.0;
const MARGIN_L: f64 = 70.0;
const MARGIN_R: f64 = 150.0;
const MARGIN_T: f64 = 36.0;
const MARGIN_B: f64 = 48.0;

/// The SVG document of `panels` stacked vertically, each 640 × 360 px: a white page, per
/// panel a title, the marks as shaded bands, a framed plot area with about six round ticks on
/// each axis, one polyline with dots per series (non-finite points are left out) and a legend.
/// The y axis starts at zero when the data nearly do (a band starts at λ₀ ≈ 0). Text is
/// escaped (`&`, `<`, `>`), so any label is safe.
#[must_use]
pub fn plot_svg(panels: &[Panel]) -> String {
    let height = PANEL_H * panels.len() as f64;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{PANEL_W}" height="{height}" viewBox="0 0 {PANEL_W} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="{PANEL_W}" height="{height}" fill="white"/>"#
    );
    for (i, p) in panels.iter().enumerate() {
        draw_panel(&mut s, p, i as f64 * PANEL_H);
    }
    s.push_str("</svg>\n");
    s
}

fn draw_panel(s: &mut String, p: &Panel, y0: f64) {
    let pts = p.series.iter().flat_map(|r| r.points.iter());
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        xmin = xmin.min(x);
        xmax = xmax.max(x);
        ymin = ymin.min(y);
        ymax = ymax.max(y);
    }
    if xmin > xmax {
        (xmin, xmax, ymin, ymax) = (0.0, 1.0, 0.0, 1.0);
    }
    // Start at zero when the data nearly does (a band starts at λ₀ ≈ 0, often -1e-13).
    if ymin.abs() <= 1e-6 * (ymax - ymin).abs() || (ymin > 0.0 && ymin < 0.3 * ymax) {
        ymin = 0.0;
    }
    if xmax - xmin < 1e-300 {
        xmax = xmin + 1.0;
    }
    if ymax - ymin < 1e-300 {
        ymax = ymin + 1.0;
    }
    let (yt_step, yt0) = nice_ticks(ymin, ymax);
    ymin = ymin.min(yt0);
    let w = PANEL_W - MARGIN_L - MARGIN_R;
    let h = PANEL_H - MARGIN_T - MARGIN_B;
    let sx = |x: f64| MARGIN_L + (x - xmin) / (xmax - xmin) * w;
    let sy = |y: f64| y0 + MARGIN_T + h - (y - ymin) / (ymax - ymin) * h;

    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle" font-size="14">{}</text>"#,
        MARGIN_L + w / 2.0,
        y0 + 22.0,
        esc(&p.title)
    );
    for (a, b, label) in &p.marks {
        let (xa, xb) = (sx(*a), sx(*b));
        let _ = writeln!(
            s,
            r##"<rect x="{xa:.1}" y="{:.1}" width="{:.1}" height="{h:.1}" fill="#4a90d9" fill-opacity="0.15"/><text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#2a60a9" font-size="10">{}</text>"##,
            y0 + MARGIN_T,
            (xb - xa).max(1.0),
            (xa + xb) / 2.0,
            y0 + MARGIN_T + 12.0,
            esc(label)
        );
    }
    // Axes and ticks.
    let _ = writeln!(
        s,
        r#"<rect x="{MARGIN_L}" y="{:.1}" width="{w:.1}" height="{h:.1}" fill="none" stroke="black"/>"#,
        y0 + MARGIN_T
    );
    let (xt_step, xt0) = nice_ticks(xmin, xmax);
    let mut t = xt0;
    while t <= xmax + 1e-9 * xt_step {
        if t >= xmin - 1e-9 * xt_step {
            let x = sx(t);
            let yb = y0 + MARGIN_T + h;
            let _ = writeln!(
                s,
                r#"<line x1="{x:.1}" y1="{yb:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                yb + 4.0,
                yb + 16.0,
                fmt_tick(t)
            );
        }
        t += xt_step;
    }
    let mut t = yt0;
    while t <= ymax + 1e-9 * yt_step {
        if t >= ymin - 1e-9 * yt_step {
            let y = sy(t);
            let _ = writeln!(
                s,
                r##"<line x1="{:.1}" y1="{y:.1}" x2="{MARGIN_L}" y2="{y:.1}" stroke="black"/><line x1="{MARGIN_L}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#dddddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
                MARGIN_L - 4.0,
                MARGIN_L + w,
                MARGIN_L - 6.0,
                y + 4.0,
                fmt_tick(t)
            );
        }
        t += yt_step;
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        MARGIN_L + w / 2.0,
        y0 + PANEL_H - 10.0,
        esc(&p.x_label)
    );
    let _ = writeln!(
        s,
        r#"<text transform="translate(16 {:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
        y0 + MARGIN_T + h / 2.0,
        esc(&p.y_label)
    );
    // Series and legend.
    for (i, r) in p.series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let mut d = String::new();
        for &(x, y) in r
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
        {
            let _ = write!(d, "{:.1},{:.1} ", sx(x), sy(y));
        }
        let _ = writeln!(
            s,
            r#"<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="1.5"/>"#
        );
        for &(x, y) in r
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
        {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{:.1}" r="2" fill="{colour}"/>"#,
                sx(x),
                sy(y)
            );
        }
        let ly = y0 + MARGIN_T + 14.0 + 16.0 * i as f64;
        let lx = MARGIN_L + w + 12.0;
        let _ = writeln!(
            s,
            r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            lx + 18.0,
            lx + 24.0,
            ly + 4.0,
            esc(&r.label)
        );
    }
}

/// A tick step of 1, 2 or 5 times a power of ten giving about six ticks, and the first tick.
fn nice_ticks(lo: f64, hi: f64) -> (f64, f64) {
    let raw = (hi - lo) / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    (step, (lo / step).floor() * step)
}

fn fmt_tick(t: f64) -> String {
    let a = t.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{t:.1e}")
    } else if (t - t.round()).abs() < 1e-9 {
        format!("{}", t.round())
    } else {
        let s = format!("{t:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let (step, first) = nice_ticks(0.0, 37.0);
        assert_eq!(step, 10.0);
        assert_eq!(first, 0.0);
        let (step, first) = nice_ticks(0.13, 0.91);
        assert!((step - 0.2).abs() < 1e-12);
        assert!((first - 0.0).abs() < 1e-12);
    }

    #[test]
    fn svg_has_one_polyline_per_series_and_escapes_text() {
        let panel = Panel {
            title: "a < b".into(),
            series: vec![
                Series {
                    label: "x".into(),
                    points: vec![(0.0, 0.0), (1.0, 2.0)],
                },
                Series {
                    label: "y".into(),
                    points: vec![(0.0, 1.0), (1.0, f64::NAN)],
                },
            ],
            marks: vec![(0.2, 0.4, "k=3".into())],
            ..Panel::default()
        };
        let svg = plot_svg(&[panel]);
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains("a &lt; b"));
        assert!(!svg.contains("NaN"));
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
    }
}
