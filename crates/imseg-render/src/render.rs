//! The entry point: checks the input, sets up the scene shared by all views, runs the pipeline
//! of each view and places the views side by side.
//!
//! Pipeline of one view, every stage a pure function of its inputs so that the picture does
//! not depend on the number of threads:
//! 1. project the vertices to fixed-point sample coordinates (1/256 sample) and a depth
//!    ([`crate::camera`]);
//! 2. bin the triangles into horizontal bands of rows, in chunks of triangle indices;
//! 3. rasterize each band in parallel, visiting its triangles in increasing index order, into
//!    a depth buffer (f32, smaller is nearer) and a face-id buffer ([`crate::raster`]);
//! 4. mark boundary-line samples in each band, depth-tested against the finished z-buffer
//!    ([`crate::lines`]);
//! 5. resolve: shade every sample from its face, darken marked samples, average the
//!    supersamples into one pixel.
//!
//! Views are rendered in parallel, and the bands of a view in parallel too.

use imseg_halfedge::FaceId;
use imseg_halfedge::geometry::{
    cross, dot, power_of_two_scale, triangle_area, triangle_area_scaled, vector,
};
use rayon::prelude::*;

use crate::camera::{Camera, Frame, project_all};
use crate::lines::{boundary_edges, line_endpoints, mark_line};
use crate::raster::{
    BAND_ROWS, TriangleSetup, bin_by_rows, sample_box, sample_range, triangle_vertices,
};
use crate::{Image, RenderError, RenderOptions};

/// Face-id buffer value where no triangle covers the sample.
pub(crate) const NO_FACE: u32 = LINE_BIT - 1;
/// Set in the face-id buffer where a boundary line covers the sample (saves a mask buffer
/// and a pass over it); face indices stay below it.
pub(crate) const LINE_BIT: u32 = 1 << 31;
/// Brightness of a face seen edge-on to the headlight.
const AMBIENT: f32 = 0.25;
/// Brightness of a boundary line relative to the surface under it.
const LINE_BRIGHTNESS: f32 = 0.25;

/// Renders a triangle mesh into `options.views` views side by side.
///
/// - `positions`: `#V` points. Non-finite points are ignored, and so are the triangles that
///   use them.
/// - `triangles`: `#F` vertex-index triples, each index `< #V`. Triangles that project to zero
///   area in a view are not drawn in that view.
/// - `face_colors`: `#F` RGB colours, one per triangle (e.g. [`crate::label_colors`]).
/// - `face_labels`: optional `#F` labels; with `options.boundary_lines`, edges shared by faces
///   of different labels are drawn as dark lines (25% brightness) where visible.
///
/// Geometry: `options.up_axis` (default y) is up; the mesh is centred on the bounding-box centre
/// of its finite positions and scaled uniformly so that its bounding sphere fits every view
/// with a 5% margin. View `i` looks at the centre from azimuth `i * 360 / views` degrees around
/// the up axis (view 0 from +z when y is up, see [`crate::UpAxis`]) and 20° above the horizon,
/// orthographically. Shading is Lambert with a headlight and ambient 0.25, two-sided (|n·l|),
/// so meshes with inward-facing normals look the same as outward ones.
///
/// The result is deterministic: the same arguments give the same bytes on any machine and any
/// number of rayon threads.
///
/// # Errors
/// Checked in this order, before anything is allocated:
/// - an option out of its documented range, or more than [`crate::MAX_SAMPLES`] samples
///   ([`RenderOptions::validate`]);
/// - [`RenderError::FaceColorCount`], [`RenderError::FaceLabelCount`]: not one entry per
///   triangle;
/// - [`RenderError::TooManyTriangles`]: `#F ≥ 2³¹ − 1`;
/// - [`RenderError::NoTriangles`]: `#F = 0`;
/// - [`RenderError::IndexOutOfRange`]: the first triangle with an index `≥ #V`;
/// - [`RenderError::NothingToDraw`]: every triangle has zero area or a non-finite corner.
pub fn render(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    face_colors: &[[u8; 3]],
    face_labels: Option<&[u32]>,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    check_input(positions, triangles, face_colors, face_labels, options)?;
    let ss = options.supersample as usize;
    let view_w = options.width as usize * ss;
    let view_h = options.height as usize * ss;
    let boundary = match face_labels {
        Some(labels) if options.boundary_lines => boundary_edges(triangles, labels),
        _ => Vec::new(),
    };
    let scene = Scene {
        positions,
        triangles,
        face_colors,
        normals: face_normals(positions, triangles),
        boundary,
        frame: Frame::fit(positions, view_w, view_h),
        view_w,
        view_h,
        ss,
        line_radius: options.line_width_px() * ss as f64 / 2.0,
        background: options.background,
    };
    let views: Vec<Vec<u8>> = (0..options.views)
        .into_par_iter()
        .map(|v| render_view(&scene, &Camera::orbit(v, options.views, options.up_axis)))
        .collect();
    Ok(compose(&views, options))
}

/// The checks of [`render()`], in its documented order.
fn check_input(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    face_colors: &[[u8; 3]],
    face_labels: Option<&[u32]>,
    options: &RenderOptions,
) -> Result<(), RenderError> {
    options.validate()?;
    let n_faces = triangles.len();
    if face_colors.len() != n_faces {
        return Err(RenderError::FaceColorCount {
            colors: face_colors.len(),
            triangles: n_faces,
        });
    }
    if let Some(labels) = face_labels {
        if labels.len() != n_faces {
            return Err(RenderError::FaceLabelCount {
                labels: labels.len(),
                triangles: n_faces,
            });
        }
    }
    if n_faces >= NO_FACE as usize {
        return Err(RenderError::TooManyTriangles {
            triangles: n_faces,
            max: NO_FACE as usize - 1,
        });
    }
    if n_faces == 0 {
        return Err(RenderError::NoTriangles);
    }
    let n = positions.len();
    for (f, t) in triangles.iter().enumerate() {
        if let Some(&index) = t.iter().find(|&&v| v as usize >= n) {
            return Err(RenderError::IndexOutOfRange {
                face: FaceId::new(f),
                index,
                n_vertices: n,
            });
        }
    }
    if !any_drawable(positions, triangles) {
        return Err(RenderError::NothingToDraw { triangles: n_faces });
    }
    Ok(())
}

/// Whether some triangle has finite corners and a nonzero area. Indices are in range.
///
/// Usually the first triangle answers. Otherwise the areas are computed again at unit scale
/// (exact powers of two, the scale of the finite corners' bounding box), so that the triangles
/// of a mesh near 1e-160 or 1e160 are not taken for degenerate through underflow or overflow:
/// a triangle that `imseg_halfedge::clean` keeps has a nonzero area there.
fn any_drawable(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> bool {
    let corners = |t: &[u32; 3]| {
        let c = t.map(|v| positions[v as usize]);
        c.iter().flatten().all(|x| x.is_finite()).then_some(c)
    };
    let plain = |[a, b, c]: [[f64; 3]; 3]| {
        let area = triangle_area(&a, &b, &c);
        area > 0.0 && area.is_finite()
    };
    if triangles.iter().filter_map(corners).any(plain) {
        return true;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in triangles.iter().filter_map(corners).flatten() {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let s = power_of_two_scale(&lo, &hi);
    triangles
        .iter()
        .filter_map(corners)
        .any(|[a, b, c]| triangle_area_scaled(&a, &b, &c, s) > 0.0)
}

/// Everything the views share.
struct Scene<'a> {
    positions: &'a [[f64; 3]],
    triangles: &'a [[u32; 3]],
    face_colors: &'a [[u8; 3]],
    /// #F unit normals (zero for triangles with non-finite corners or zero area).
    normals: Vec<[f32; 3]>,
    /// Vertex pairs (a < b) of edges between differently labelled faces, sorted.
    boundary: Vec<[u32; 2]>,
    frame: Frame,
    /// View size in samples.
    view_w: usize,
    view_h: usize,
    ss: usize,
    /// Half the boundary-line width, in samples.
    line_radius: f64,
    background: [u8; 3],
}

/// Unit normals in f32 for shading; zero where the normal is undefined or overflows.
fn face_normals(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<[f32; 3]> {
    triangles
        .par_iter()
        .map(|t| {
            let p = |k: usize| positions.get(t[k] as usize).copied();
            let (Some(a), Some(b), Some(c)) = (p(0), p(1), p(2)) else {
                return [0.0; 3];
            };
            let n = cross(&vector(&a, &b), &vector(&a, &c));
            let len = dot(&n, &n).sqrt();
            if len > 0.0 && len.is_finite() {
                [
                    (n[0] / len) as f32,
                    (n[1] / len) as f32,
                    (n[2] / len) as f32,
                ]
            } else {
                [0.0; 3]
            }
        })
        .collect()
}

/// One view as `width × height` RGB pixels.
fn render_view(scene: &Scene<'_>, cam: &Camera) -> Vec<u8> {
    let (vw, vh) = (scene.view_w, scene.view_h);
    let proj = project_all(scene.positions, &scene.frame, cam);
    let n_bands = vh.div_ceil(BAND_ROWS);

    let tri_bins = bin_by_rows(scene.triangles.len(), n_bands, |t| {
        let v = triangle_vertices(scene.triangles[t], &proj)?;
        let (_, rows) = sample_box(&v, vw, vh)?;
        Some(rows)
    });
    let mut depth = vec![f32::INFINITY; vw * vh];
    let mut ids = vec![NO_FACE; vw * vh];
    depth
        .par_chunks_mut(BAND_ROWS * vw)
        .zip(ids.par_chunks_mut(BAND_ROWS * vw))
        .enumerate()
        .for_each(|(band, (depth, ids))| {
            let row0 = band * BAND_ROWS;
            let rows = row0..=(row0 + BAND_ROWS).min(vh) - 1;
            // Chunks in order, indices in order within a chunk: triangles are visited in
            // increasing index, so ties in depth go to the lower index, as sequentially.
            for t in tri_bins.iter().flat_map(|chunk| &chunk[band]) {
                let t = *t as usize;
                let Some(v) = triangle_vertices(scene.triangles[t], &proj) else {
                    continue;
                };
                if let Some(setup) = TriangleSetup::new(v, vw, vh) {
                    setup.rasterize(&rows, row0, vw, |i, z| {
                        if z < depth[i] {
                            depth[i] = z;
                            ids[i] = t as u32;
                        }
                    });
                }
            }
        });

    if !scene.boundary.is_empty() {
        let r = scene.line_radius;
        let edge_bins = bin_by_rows(scene.boundary.len(), n_bands, |e| {
            let [a, b] = line_endpoints(scene.boundary[e], &proj)?;
            sample_range(a[1].min(b[1]) - r, a[1].max(b[1]) + r, vh)
        });
        let depth = &depth;
        ids.par_chunks_mut(BAND_ROWS * vw)
            .enumerate()
            .for_each(|(band, ids)| {
                let row0 = band * BAND_ROWS;
                let rows = row0..=(row0 + BAND_ROWS).min(vh) - 1;
                for &e in edge_bins.iter().flat_map(|chunk| &chunk[band]) {
                    if let Some(ends) = line_endpoints(scene.boundary[e as usize], &proj) {
                        mark_line(ends, r, &rows, row0, vw, vh, depth, ids);
                    }
                }
            });
    }
    resolve(scene, cam, &ids)
}

/// Shades the samples and averages each `ss × ss` block into one RGB pixel.
fn resolve(scene: &Scene<'_>, cam: &Camera, ids: &[u32]) -> Vec<u8> {
    let ss = scene.ss;
    let (vw, w, h) = (scene.view_w, scene.view_w / ss, scene.view_h / ss);
    let l = cam.toward.map(|c| c as f32);
    let bg = scene.background.map(|c| c as f32);
    let colour = |id: u32| {
        let mut c = match id & !LINE_BIT {
            NO_FACE => bg,
            face => {
                let n = scene.normals[face as usize];
                let lambert = (n[0] * l[0] + n[1] * l[1] + n[2] * l[2]).abs();
                let shade = AMBIENT + (1.0 - AMBIENT) * lambert;
                scene.face_colors[face as usize].map(|c| c as f32 * shade)
            }
        };
        if id & LINE_BIT != 0 {
            c = c.map(|c| c * LINE_BRIGHTNESS);
        }
        c
    };
    // Colours are at most 255 (shade ≤ 1), so adding 0.5 and truncating rounds.
    let to8 = |c: f32| (c + 0.5) as u8;
    let weight = 1.0 / (ss * ss) as f32;
    let mut out = vec![0u8; w * h * 3];
    out.par_chunks_mut(w * 3).enumerate().for_each(|(y, row)| {
        let block = &ids[y * ss * vw..(y + 1) * ss * vw];
        for x in 0..w {
            let first = block[x * ss];
            let uniform = (0..ss).all(|sy| {
                block[sy * vw + x * ss..sy * vw + (x + 1) * ss]
                    .iter()
                    .all(|&id| id == first)
            });
            let c = if uniform {
                // Most pixels lie inside one face: shade once.
                colour(first)
            } else {
                let mut acc = [0.0f32; 3];
                for sy in 0..ss {
                    for &id in &block[sy * vw + x * ss..sy * vw + (x + 1) * ss] {
                        let c = colour(id);
                        for k in 0..3 {
                            acc[k] += c[k];
                        }
                    }
                }
                acc.map(|a| a * weight)
            };
            row[x * 3..x * 3 + 3].copy_from_slice(&c.map(to8));
        }
    });
    out
}

/// Places the views side by side.
fn compose(views: &[Vec<u8>], o: &RenderOptions) -> Image {
    let (w, h) = (o.width as usize, o.height as usize);
    let total_w = w * views.len();
    let mut rgb = vec![0u8; total_w * h * 3];
    for (v, view) in views.iter().enumerate() {
        for y in 0..h {
            let dst = (y * total_w + v * w) * 3;
            rgb[dst..dst + w * 3].copy_from_slice(&view[y * w * 3..(y + 1) * w * 3]);
        }
    }
    Image {
        width: total_w as u32,
        height: o.height,
        rgb,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::label_colors;
    use crate::raster::{BIN_CHUNK, SUBPIXEL};
    use crate::test_meshes::{dark_pixels, grid, options, pixels, project_px, uv_sphere};

    /// Signed distance of `p` from the line through `a`, `b`, positive on the side of `c`.
    fn side(a: [f64; 2], b: [f64; 2], c: [f64; 2], p: [f64; 2]) -> f64 {
        let e = |q: [f64; 2]| (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        e(p) * e(c).signum() / len
    }

    #[test]
    fn single_triangle_covers_its_projected_area() {
        let pos = [[-1.0, -1.0, 0.0], [1.0, -0.5, 0.0], [0.2, 1.0, 0.3]];
        let o = options(160, 120, 1, 1);
        let img = render(&pos, &[[0, 1, 2]], &[[255, 255, 255]], None, &o).unwrap();
        assert_eq!(
            (img.width, img.height, img.rgb.len()),
            (160, 120, 160 * 120 * 3)
        );
        let q = pos.map(|p| project_px(&pos, p, &o, 0));
        let area = 0.5
            * ((q[1][0] - q[0][0]) * (q[2][1] - q[0][1])
                - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]))
                .abs();
        let mut covered = 0usize;
        for (i, px) in pixels(&img).enumerate() {
            let c = [(i % 160) as f64 + 0.5, (i / 160) as f64 + 0.5];
            let d = [
                side(q[0], q[1], q[2], c),
                side(q[1], q[2], q[0], c),
                side(q[2], q[0], q[1], c),
            ];
            let min = d.iter().copied().fold(f64::INFINITY, f64::min);
            let drawn = px != o.background;
            covered += drawn as usize;
            // Only centres within rounding distance of an edge (1/256 px snapping) may go
            // either way; everything else must match the exact point-in-triangle test.
            if min.abs() > 0.01 {
                assert_eq!(drawn, min > 0.0, "pixel {i} at {c:?}: distance {min}");
            }
        }
        // Pixel count against area: the discrepancy is bounded by the pixels the edges cross.
        let perimeter: f64 = (0..3)
            .map(|k| {
                let (a, b) = (q[k], q[(k + 1) % 3]);
                ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
            })
            .sum();
        assert!(area > 2000.0, "the triangle should be large, area {area}");
        assert!(
            (covered as f64 - area).abs() < 0.5 * perimeter,
            "covered {covered} vs area {area} (perimeter {perimeter})"
        );
    }

    #[test]
    fn supersampled_coverage_matches_area() {
        let pos = [[-1.0, -1.0, 0.0], [1.0, -0.5, 0.0], [0.2, 1.0, 0.3]];
        let o = RenderOptions {
            background: [0, 0, 0],
            ..options(160, 120, 1, 2)
        };
        let img = render(&pos, &[[0, 1, 2]], &[[255, 255, 255]], None, &o).unwrap();
        let q = pos.map(|p| project_px(&pos, p, &o, 0));
        let area = 0.5
            * ((q[1][0] - q[0][0]) * (q[2][1] - q[0][1])
                - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]))
                .abs();
        // The face is flat, so every covered sample has the same shaded grey; partial pixels
        // are fractions of it.
        let full = pixels(&img).map(|p| p[0]).max().unwrap() as f64;
        let coverage: f64 = pixels(&img).map(|p| p[0] as f64 / full).sum();
        assert!(
            (coverage - area).abs() < 0.01 * area,
            "coverage {coverage} vs area {area}"
        );
    }

    #[test]
    fn nearer_triangle_hides_farther_in_any_order() {
        let (mut pos, mut far) = grid(1, [-1.0, 1.0], [-1.0, 1.0], -0.5, 0);
        let (near_pos, near) = grid(1, [-0.5, 0.5], [-0.5, 0.5], 0.5, 4);
        pos.extend(near_pos);
        let (red, blue) = ([255, 0, 0], [0, 0, 255]);
        let o = options(64, 64, 1, 2);
        let mut tris = far.clone();
        tris.extend(&near);
        let a = render(&pos, &tris, &[blue, blue, red, red], None, &o).unwrap();
        far.splice(0..0, near);
        let b = render(&pos, &far, &[red, red, blue, blue], None, &o).unwrap();
        assert_eq!(a, b);
        let centre = &a.rgb[(32 * 64 + 32) * 3..][..3];
        assert!(centre[0] > 150 && centre[2] == 0, "centre {centre:?}");
        assert!(
            pixels(&a).any(|p| p[2] > 150 && p[0] == 0),
            "the far quad shows around"
        );
    }

    #[test]
    fn background_stays_where_nothing_is_drawn() {
        let o = options(50, 40, 3, 2);
        // Degenerate triangles beside a drawn one change nothing.
        let pos = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 2.0, 0.0],
        ];
        let one = render(&pos, &[[0, 1, 2]], &[[200, 0, 0]], None, &o).unwrap();
        let with_degenerate = render(
            &pos,
            &[[0, 0, 1], [0, 1, 2], [0, 2, 2], [0, 2, 0]],
            &[[9, 9, 9], [200, 0, 0], [9, 9, 9], [9, 9, 9]],
            None,
            &o,
        )
        .unwrap();
        assert_eq!(one, with_degenerate);
        // A triangle with a non-finite vertex is skipped, the others are drawn.
        let pos = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [f64::NAN, 0.0, 0.0],
        ];
        // One sample per pixel: every pixel is background or exactly one face's colour.
        let o1 = options(50, 40, 1, 1);
        let img = render(
            &pos,
            &[[0, 1, 3], [0, 1, 2]],
            &[[9, 9, 9], [200, 0, 0]],
            None,
            &o1,
        )
        .unwrap();
        assert!(pixels(&img).all(|p| p == o.background || (p[1] == 0 && p[2] == 0)));
        assert!(pixels(&img).any(|p| p[0] > 100));
        // A sphere leaves the corners of every view empty.
        let (pos, tris) = uv_sphere(24, 12);
        let img = render(&pos, &tris, &vec![[255, 0, 0]; tris.len()], None, &o).unwrap();
        for v in 0..3 {
            for (x, y) in [(0, 0), (49, 0), (0, 39), (49, 39)] {
                let i = (y * 150 + v * 50 + x) * 3;
                assert_eq!(
                    img.rgb[i..i + 3],
                    o.background,
                    "view {v} corner ({x}, {y})"
                );
            }
            let c = (20 * 150 + v * 50 + 25) * 3;
            assert_ne!(img.rgb[c..c + 3], o.background, "view {v} centre");
        }
    }

    #[test]
    fn bad_input_is_an_error_naming_what_is_wrong() {
        let o = options(50, 40, 1, 1);
        let pos = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let tri = [[0, 1, 2]];
        let red = [[255, 0, 0]];
        assert!(matches!(
            render(&[], &[], &[], None, &o),
            Err(RenderError::NoTriangles)
        ));
        assert!(matches!(
            render(&pos, &tri, &[], None, &o),
            Err(RenderError::FaceColorCount {
                colors: 0,
                triangles: 1
            })
        ));
        assert!(matches!(
            render(&pos, &tri, &red, Some(&[1, 2]), &o),
            Err(RenderError::FaceLabelCount {
                labels: 2,
                triangles: 1
            })
        ));
        let e = render(&pos, &[[0, 1, 2], [0, 1, 7]], &[[0; 3]; 2], None, &o).unwrap_err();
        assert!(
            matches!(e, RenderError::IndexOutOfRange { face, index: 7, n_vertices: 3 } if face == FaceId::new(1))
        );
        assert_eq!(
            e.to_string(),
            "face f1 refers to vertex index 7, but there are only 3 vertices"
        );
        // Collinear, repeated and non-finite corners: nothing could be drawn.
        let flat = [
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
            [2.0, 2.0, 2.0],
            [f64::NAN; 3],
        ];
        assert!(matches!(
            render(
                &flat,
                &[[0, 1, 2], [1, 1, 2], [0, 1, 3]],
                &[[0; 3]; 3],
                None,
                &o
            ),
            Err(RenderError::NothingToDraw { triangles: 3 })
        ));
        // Options are checked first.
        let bad = RenderOptions {
            supersample: 0,
            ..o.clone()
        };
        assert!(matches!(
            render(&[], &[], &[], None, &bad),
            Err(RenderError::Supersample { supersample: 0 })
        ));
    }

    #[test]
    fn tiny_and_huge_meshes_are_not_taken_for_degenerate() {
        // Areas near 1e-325 underflow to zero and near 1e325 overflow; the drawability check
        // works at unit scale, so these triangles are not refused as degenerate. (Their
        // pictures are blank: the frame's radius under- or overflows in the same way; see the
        // crate README.)
        let unit = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let o = options(40, 40, 1, 1);
        for s in [2f64.powi(-540), 2f64.powi(540)] {
            let scaled = unit.map(|p| p.map(|x| x * s));
            assert!(!triangle_area(&scaled[0], &scaled[1], &scaled[2]).is_normal());
            let img = render(&scaled, &[[0, 1, 2]], &[[255, 255, 255]], None, &o);
            assert_eq!(img.map(|i| i.width).ok(), Some(40), "scale {s:e}");
        }
    }

    #[test]
    fn identical_on_one_and_two_threads() {
        // More triangles than one binning chunk and more rows than one band.
        let (pos, tris) = uv_sphere(160, 80);
        assert!(tris.len() > BIN_CHUNK);
        let labels: Vec<u32> = (0..tris.len())
            .map(|f| (f * 7 / 1000 % 11) as u32)
            .collect();
        let colors = label_colors(&labels);
        let o = options(100, 90, 3, 2);
        assert!(o.height as usize * 2 > BAND_ROWS);
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| render(&pos, &tris, &colors, Some(&labels), &o).unwrap())
        };
        let one = run(1);
        assert_eq!(one, run(2));
        assert!(!dark_pixels(&one).is_empty());
        // The fixed-point grid is what makes this exact.
        assert_eq!(SUBPIXEL, 256);
    }
}
