//! The public API of imseg-render: determinism, errors instead of panics, PNG and SVG output.

use imseg_halfedge::generators::{cube, icosphere, torus};
use imseg_render::{
    Image, MAX_SAMPLES, Panel, RenderError, RenderOptions, Series, StudyLevel, UpAxis, band_panel,
    band_study_panels, label_colors, palette, plot_svg, render, samples, write_png,
};

fn small(views: u32) -> RenderOptions {
    let mut o = RenderOptions::default();
    (o.width, o.height, o.views) = (96, 80, views);
    o
}

fn png_bytes(image: &Image) -> Vec<u8> {
    let mut out = Vec::new();
    write_png(image, &mut out).unwrap();
    out
}

/// A torus (around z) labelled by five sectors, so that boundaries exist.
fn torus_with_labels() -> (Vec<[f64; 3]>, Vec<[u32; 3]>, Vec<u32>) {
    let t = torus(1.0, 0.35, 48, 16);
    let labels = t
        .triangles
        .iter()
        .map(|tri| {
            let p = t.positions[tri[0] as usize];
            ((p[1].atan2(p[0]) + std::f64::consts::PI) / std::f64::consts::TAU * 5.0) as u32 % 5
        })
        .collect();
    (t.positions, t.triangles, labels)
}

#[test]
fn the_same_input_gives_the_same_bytes() {
    let (pos, tris, labels) = torus_with_labels();
    let colors = label_colors(&labels);
    let o = small(3);
    let a = render(&pos, &tris, &colors, Some(&labels), &o).unwrap();
    let b = render(&pos, &tris, &colors, Some(&labels), &o).unwrap();
    assert_eq!(a, b);
    assert_eq!(png_bytes(&a), png_bytes(&b));
    // Something is drawn, in several colours, and the boundaries make a difference.
    assert!(a.rgb.chunks_exact(3).any(|p| p != [255, 255, 255]));
    let mut no_lines = o.clone();
    no_lines.boundary_lines = false;
    let c = render(&pos, &tris, &colors, Some(&labels), &no_lines).unwrap();
    assert_ne!(png_bytes(&a), png_bytes(&c));
}

#[test]
fn options_shape_the_image() {
    let s = icosphere(1);
    let colors = vec![[200, 30, 30]; s.triangles.len()];
    for (views, supersample, up_axis) in [(1, 1, UpAxis::X), (4, 3, UpAxis::Z), (2, 4, UpAxis::Y)] {
        let mut o = small(views);
        o.supersample = supersample;
        o.up_axis = up_axis;
        o.background = [1, 2, 3];
        let img = render(&s.positions, &s.triangles, &colors, None, &o).unwrap();
        assert_eq!((img.width, img.height), (96 * views, 80));
        assert_eq!(img.rgb.len(), (96 * views * 80 * 3) as usize);
        // The sphere fits with a margin: the top-left pixel of every view is background.
        for v in 0..views {
            assert_eq!(img.pixel(v * 96, 0), Some([1, 2, 3]));
            assert_ne!(img.pixel(v * 96 + 48, 40), Some([1, 2, 3]));
        }
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let c = cube();
    let colors = label_colors(&vec![0; c.triangles.len()]);
    let o = small(1);
    let mut zero_width = o.clone();
    zero_width.width = 0;
    let mut huge = o.clone();
    (huge.width, huge.height) = (8192, 8192);
    let cases: Vec<(RenderError, &str)> = vec![
        (
            render(&[], &[], &[], None, &o).unwrap_err(),
            "the mesh has no triangles",
        ),
        (
            render(&c.positions, &c.triangles, &colors[1..], None, &o).unwrap_err(),
            "11 face colours for 12 triangles",
        ),
        (
            render(&c.positions, &c.triangles, &colors, Some(&[0; 3]), &o).unwrap_err(),
            "3 face labels for 12 triangles",
        ),
        (
            render(&c.positions[..7], &c.triangles, &colors, None, &o).unwrap_err(),
            "refers to vertex index 7, but there are only 7 vertices",
        ),
        (
            // Every corner at one point.
            render(&[[0.5; 3]; 8], &c.triangles, &colors, None, &o).unwrap_err(),
            "all 12 triangles are degenerate",
        ),
        (
            render(&c.positions, &c.triangles, &colors, None, &zero_width).unwrap_err(),
            "view size 0x80 outside 1..=8192",
        ),
        (
            render(&c.positions, &c.triangles, &colors, None, &huge).unwrap_err(),
            "more than 67108864",
        ),
    ];
    for (e, text) in cases {
        assert!(e.to_string().contains(text), "{e} does not say {text:?}");
    }
    assert_eq!(samples(&huge), 4 * 8192 * 8192);
    assert!(samples(&huge) > MAX_SAMPLES);
}

#[test]
fn png_holds_the_image() {
    let s = icosphere(2);
    let labels: Vec<u32> = (0..s.triangles.len() as u32).map(|f| f % 7).collect();
    let img = render(
        &s.positions,
        &s.triangles,
        &label_colors(&labels),
        Some(&labels),
        &small(2),
    )
    .unwrap();
    let bytes = png_bytes(&img);
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR: width and height big-endian, bit depth 8, colour type 2 (RGB).
    assert_eq!(&bytes[12..16], b"IHDR");
    assert_eq!(&bytes[16..20], &192u32.to_be_bytes());
    assert_eq!(&bytes[20..24], &80u32.to_be_bytes());
    assert_eq!(&bytes[24..26], &[8, 2]);
    assert_eq!(&bytes[bytes.len() - 8..bytes.len() - 4], b"IEND");
}

#[test]
fn palette_colours_label_the_faces() {
    let p = palette(25);
    assert_eq!(p.len(), 25);
    assert_eq!(label_colors(&[24, 0, 24]), vec![p[24], p[0], p[24]]);
    let mut sorted = p.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), 25, "distinct colours");
}

/// Checks that `svg` is well-formed XML of the shapes plot_svg writes (elements, quoted
/// attributes, text without raw `<` or `&`) and returns the element names in order.
fn elements(svg: &str) -> Vec<String> {
    let mut open: Vec<String> = Vec::new();
    let mut names = Vec::new();
    let mut rest = svg;
    while let Some(lt) = rest.find('<') {
        let text = &rest[..lt];
        assert!(!text.contains('>'), "stray > in {text:?}");
        for (i, _) in text.match_indices('&') {
            let entity = &text[i..];
            assert!(
                ["&amp;", "&lt;", "&gt;"]
                    .iter()
                    .any(|e| entity.starts_with(e)),
                "bare & in {text:?}"
            );
        }
        let gt = rest[lt..].find('>').expect("unclosed tag") + lt;
        let tag = &rest[lt + 1..gt];
        assert_eq!(
            tag.matches('"').count() % 2,
            0,
            "unbalanced quotes in <{tag}>"
        );
        assert!(!tag.contains('<'), "< inside <{tag}>");
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(open.pop().as_deref(), Some(name), "mismatched </{name}>");
        } else {
            let name: String = tag
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric())
                .collect();
            assert!(!name.is_empty(), "tag without a name: <{tag}>");
            names.push(name.clone());
            if !tag.ends_with('/') {
                open.push(name);
            }
        }
        rest = &rest[gt + 1..];
    }
    assert!(rest.trim().is_empty(), "text after the root: {rest:?}");
    assert!(open.is_empty(), "unclosed: {open:?}");
    names
}

#[test]
fn svg_plots_are_well_formed_and_hold_every_series() {
    let panel = Panel {
        title: "spectrum of <a & b>".into(),
        x_label: "index".into(),
        y_label: "λ".into(),
        series: vec![
            Series {
                label: "first".into(),
                points: vec![(0.0, 0.0), (1.0, 2.5), (2.0, 3.0)],
            },
            Series {
                label: "second".into(),
                points: vec![
                    (0.0, 1.0),
                    (1.0, f64::NAN),
                    (2.0, f64::INFINITY),
                    (3.0, 4.0),
                ],
            },
        ],
        marks: vec![(1.0, 2.0, "k=2".into())],
    };
    let svg = plot_svg(&[panel.clone(), panel]);
    let names = elements(&svg);
    assert_eq!(names[0], "svg");
    assert_eq!(names.iter().filter(|n| *n == "polyline").count(), 4);
    // Three finite points, then two: one dot each, per panel.
    assert_eq!(names.iter().filter(|n| *n == "circle").count(), 10);
    assert!(svg.contains(r#"height="720""#), "two panels of 360 px");
    assert!(svg.contains("spectrum of &lt;a &amp; b&gt;"));
    assert!(svg.contains(">first</text>") && svg.contains(">second</text>"));
    assert!(svg.contains(">k=2</text>"));
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    // The second series' line skips the non-finite points: two coordinate pairs.
    let second = svg
        .lines()
        .filter(|l| l.starts_with("<polyline"))
        .nth(1)
        .unwrap();
    assert_eq!(second.matches(',').count(), 2, "{second}");
}

#[test]
fn band_figures_plot_as_svg() {
    let band = [-1e-13, 0.9, 1.0, 1.1, 3.2, 3.3];
    let svg = plot_svg(&[band_panel("cat.obj", &band, 2000, &[4, 1])]);
    elements(&svg);
    assert!(svg.contains(">band of cat.obj</text>"));
    assert!(svg.contains(">2000 vertices</text>"));
    assert!(svg.contains(">k=4</text>") && svg.contains(">k=1</text>"));
    assert_eq!(svg.matches("<circle").count(), band.len());

    let levels = [
        StudyLevel {
            label: "full 5000",
            eigenvalues: &band,
            deviations: &[0.0; 6],
        },
        StudyLevel {
            label: "1000 v",
            eigenvalues: &[0.0, 0.95, 1.02, 1.2, 3.1, 3.6],
            deviations: &[0.0, 0.05, 0.02, 0.09, 0.03, 0.09],
        },
    ];
    let svg = plot_svg(&band_study_panels("cat.obj", "full 5000", &levels));
    let names = elements(&svg);
    assert_eq!(names.iter().filter(|n| *n == "polyline").count(), 4);
    assert!(svg.contains("relative deviation from 'full 5000'"));
    // Bands: 6 points per level; deviations from index 1: 5 per level.
    assert_eq!(svg.matches("<circle").count(), 2 * 6 + 2 * 5);
}
