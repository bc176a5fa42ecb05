//! Pictures of segmented meshes: a software z-buffer rasterizer (no GPU, no window).
//!
//! The mesh is drawn from several orthographic cameras placed around the y axis, each view
//! flat-shaded with a headlight, and the views are placed side by side in one RGB image.
//! Segment boundaries can be drawn as dark lines that are depth-tested against the surface.
//!
//! References:
//! - J. Pineda, "A parallel algorithm for polygon rasterization", SIGGRAPH 1988 (edge
//!   functions evaluated per sample).
//! - The top-left fill rule of Direct3D 10 / OpenGL rasterization: a sample exactly on an edge
//!   belongs to the triangle only when the edge is a top or a left edge, so triangles that
//!   share an edge never both cover (or both miss) a sample on it.
//!
//! The segment colours come from `imseg_halfedge::palette`, so a label is drawn in the colour
//! the mesh outputs give it.
//!
//! Pipeline of one view, every stage a pure function of its inputs so that the picture does
//! not depend on the number of threads:
//! 1. project the vertices to fixed-point sample coordinates (1/256 sample) and a depth;
//! 2. bin the triangles into horizontal bands of rows, in chunks of triangle indices;
//! 3. rasterize each band in parallel, visiting its triangles in increasing index order, into
//!    a depth buffer (f32, smaller is nearer) and a face-id buffer;
//! 4. mark boundary-line samples in each band (depth-tested against the finished z-buffer);
//! 5. resolve: shade every sample from its face, darken marked samples, average the
//!    supersamples into one pixel.
//!
//! Views are rendered in parallel, and the bands of a view in parallel too. Memory in flight is
//! about 8 bytes per sample (depth and face id) for each view being rendered, e.g. 32 MiB per
//! 1024² view at 2×2 supersampling. The total over all views is bounded: width × height ×
//! views × supersample² ≤ [`MAX_SAMPLES`] (2²⁶ = 67,108,864 samples, about 0.6 GB at most in
//! buffers, e.g. one 4096² view or three 2364² views at 2×2); the command line refuses larger
//! pictures before allocating anything. Measured with `crates/imseg/benches/render.rs`: a
//! 1M-triangle sphere at the defaults (three 1024² views, 2×2 supersampling, boundary lines)
//! costs about 0.45 s of CPU time, i.e. roughly 0.25 s on two idle cores; without
//! supersampling about 0.25 s of CPU.

use std::fmt;
use std::io;
use std::ops::RangeInclusive;

use rayon::prelude::*;

/// Options of [`render`].
///
/// The image is `views * width` pixels wide and `height` pixels tall.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct RenderOptions {
    /// Width of one view in pixels, 1..=8192. Default 1024.
    pub width: u32,
    /// Height of one view in pixels, 1..=8192. Default 1024.
    pub height: u32,
    /// Number of views side by side, 1..=64, the cameras `360 / views` degrees apart around
    /// the y axis, the first one looking from +z. Default 3.
    pub views: u32,
    /// Draw dark lines along mesh edges whose two faces carry different labels (only when
    /// labels are given). Default true.
    pub boundary_lines: bool,
    /// Colour where no surface is drawn, RGB. Default white.
    pub background: [u8; 3],
    /// Samples per pixel along each axis, 1..=4: 2 means 2×2 samples averaged into one pixel,
    /// which smooths silhouettes and boundary lines at about twice the cost of 1. Default 2.
    pub supersample: u32,
    /// The model axis drawn upwards, the cameras circling around it. Default [`UpAxis::Y`]
    /// (most OBJ files); the Princeton Segmentation Benchmark models are mostly z-up.
    pub up_axis: UpAxis,
}

/// The model axis that points up in the pictures.
///
/// The axes are permuted cyclically, so the view stays right-handed: with y up, view 0 looks
/// from +z with x to the right; with z up, from +x with y to the right; with x up, from +y
/// with z to the right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpAxis {
    /// +x is up.
    X,
    /// +y is up.
    #[default]
    Y,
    /// +z is up.
    Z,
}

impl UpAxis {
    /// Index of the up axis in a position.
    fn index(self) -> usize {
        match self {
            UpAxis::X => 0,
            UpAxis::Y => 1,
            UpAxis::Z => 2,
        }
    }
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width: 1024,
            height: 1024,
            views: 3,
            boundary_lines: true,
            background: [255, 255, 255],
            supersample: 2,
            up_axis: UpAxis::Y,
        }
    }
}

/// An 8-bit RGB image, rows top to bottom, pixels left to right.
#[derive(Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 3` bytes: R, G, B of each pixel in row-major order.
    pub rgb: Vec<u8>,
}

impl fmt::Debug for Image {
    // The pixel bytes are megabytes; print the shape only.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Image")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("rgb_len", &self.rgb.len())
            .finish()
    }
}

/// Writes `image` as an 8-bit RGB PNG.
///
/// Errors come from the writer, or from the encoder for an image with a zero dimension.
pub fn write_png(image: &Image, w: &mut dyn io::Write) -> io::Result<()> {
    let mut encoder = png::Encoder::new(w, image.width, image.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    writer
        .write_image_data(&image.rgb)
        .map_err(io::Error::other)?;
    writer.finish().map_err(io::Error::other)
}

/// Renders a triangle mesh into `options.views` views side by side.
///
/// - `positions`: #V points; non-finite points are ignored (their triangles are skipped).
/// - `triangles`: #F vertex-index triples; triangles with an index ≥ #V, and triangles that
///   project to zero area, are skipped.
/// - `face_colors`: #F RGB colours, one per triangle (e.g. `imseg_halfedge::palette::label_colors`).
/// - `face_labels`: optional #F labels; with `options.boundary_lines`, edges shared by faces
///   of different labels are drawn as dark lines (25% brightness) where visible.
///
/// Geometry: `options.up_axis` (default y) is up; the mesh is centred on its bounding-box centre and scaled uniformly so
/// that its bounding sphere fits every view with a 5% margin. View `i` looks at the centre
/// from azimuth `i * 360 / views` degrees around the up axis (view 0 from +z when y is up,
/// see [`UpAxis`]) and 20° above the
/// horizon, orthographically. Shading is Lambert with a headlight and ambient 0.25, two-sided
/// (|n·l|), so meshes with inward-facing normals look the same as outward ones.
///
/// The result is deterministic: it does not depend on the number of rayon threads.
///
/// Panics (caller bugs) if `face_colors` or `face_labels` do not have one entry per triangle,
/// or if an option is out of the documented range.
pub fn render(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    face_colors: &[[u8; 3]],
    face_labels: Option<&[u32]>,
    options: &RenderOptions,
) -> Image {
    check_options(options);
    assert_eq!(
        face_colors.len(),
        triangles.len(),
        "render: {} face colours for {} triangles",
        face_colors.len(),
        triangles.len()
    );
    if let Some(labels) = face_labels {
        assert_eq!(
            labels.len(),
            triangles.len(),
            "render: {} face labels for {} triangles",
            labels.len(),
            triangles.len()
        );
    }
    assert!(
        triangles.len() < NO_FACE as usize,
        "render: {} triangles, at most {} supported",
        triangles.len(),
        NO_FACE - 1
    );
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
        line_radius: line_width_px(options) * ss as f64 / 2.0,
        background: options.background,
    };
    let views: Vec<Vec<u8>> = (0..options.views)
        .into_par_iter()
        .map(|v| render_view(&scene, &Camera::orbit(v, options.views, options.up_axis)))
        .collect();
    compose(&views, options)
}

// ---------------------------------------------------------------------------------------------
// Constants.

/// Fixed-point fraction bits of projected sample coordinates: 1/256 sample is far below what
/// is visible and keeps every edge-function product exact in i64 and every edge-function
/// value exact in f64 (coordinates are clamped to ±2^24).
const SUBPIXEL_BITS: u32 = 8;
const SUBPIXEL: i64 = 1 << SUBPIXEL_BITS;
/// Sample centres lie at half-integer sample coordinates.
const HALF: i64 = SUBPIXEL / 2;
/// Rows of samples per band: the unit of parallel work within a view.
const BAND_ROWS: usize = 64;
/// Triangles (or edges) per binning chunk; fixed so that binning never depends on threads.
const BIN_CHUNK: usize = 1 << 14;
/// Face-id buffer value where no triangle covers the sample.
const NO_FACE: u32 = LINE_BIT - 1;
/// Set in the face-id buffer where a boundary line covers the sample (saves a mask buffer
/// and a pass over it); face indices stay below it.
const LINE_BIT: u32 = 1 << 31;
/// Projected x of a vertex that has no position (non-finite input).
const INVALID: i32 = i32::MIN;
const AMBIENT: f32 = 0.25;
const LINE_BRIGHTNESS: f32 = 0.25;
/// Fraction of the smaller view side left empty on each side.
const MARGIN: f64 = 0.05;
const ELEVATION_DEG: f64 = 20.0;
/// Depth tolerance of boundary lines, in samples of depth: a visible line lies on the surface
/// but the z-buffer holds depths at sample centres up to 0.7 samples away, so on steep faces
/// the two differ; surfaces closer than this in front of a hidden line let it show through.
const LINE_DEPTH_BIAS: f32 = 2.0;
const MAX_SIDE: u32 = 8192;
/// Most samples (pixels × supersample²) of one picture over all its views.
pub const MAX_SAMPLES: u64 = 1 << 26;
const MAX_VIEWS: u32 = 64;

fn check_options(o: &RenderOptions) {
    assert!(
        (1..=MAX_SIDE).contains(&o.width) && (1..=MAX_SIDE).contains(&o.height),
        "render: view size {}x{} outside 1..={MAX_SIDE}",
        o.width,
        o.height
    );
    assert!(
        (1..=MAX_VIEWS).contains(&o.views),
        "render: {} views outside 1..={MAX_VIEWS}",
        o.views
    );
    assert!(
        (1..=4).contains(&o.supersample),
        "render: supersample {} outside 1..=4",
        o.supersample
    );
    assert!(
        samples(o) <= MAX_SAMPLES,
        "render: {} samples, more than {MAX_SAMPLES}",
        samples(o)
    );
}

/// Samples of all views of a picture: width × height × views × supersample².
#[must_use]
pub fn samples(o: &RenderOptions) -> u64 {
    let ss = u64::from(o.supersample);
    u64::from(o.width) * u64::from(o.height) * u64::from(o.views) * ss * ss
}

/// Boundary-line width in output pixels: 1 px up to 512 px views, growing to 2 px at 1024.
fn line_width_px(o: &RenderOptions) -> f64 {
    (o.width.min(o.height) as f64 / 512.0).clamp(1.0, 2.0)
}

// ---------------------------------------------------------------------------------------------
// Scene setup shared by all views.

struct Scene<'a> {
    positions: &'a [[f64; 3]],
    triangles: &'a [[u32; 3]],
    face_colors: &'a [[u8; 3]],
    /// #F unit normals (zero for triangles with bad indices or zero area).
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

fn face_normals(positions: &[[f64; 3]], triangles: &[[u32; 3]]) -> Vec<[f32; 3]> {
    triangles
        .par_iter()
        .map(|t| {
            let p = |k: usize| positions.get(t[k] as usize).copied();
            let (Some(a), Some(b), Some(c)) = (p(0), p(1), p(2)) else {
                return [0.0; 3];
            };
            let n = cross(sub(b, a), sub(c, a));
            let len = dot(n, n).sqrt();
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

/// Edges (a < b) shared by two faces with different labels, sorted by (a, b). An edge with
/// more than two faces counts when any two of them differ.
///
/// The edge sides are grouped by their smaller vertex with a counting sort (linear, and
/// several times faster than sorting all 3 #F sides), then each vertex's few sides are sorted.
fn boundary_edges(triangles: &[[u32; 3]], labels: &[u32]) -> Vec<[u32; 2]> {
    let sides = || {
        triangles.iter().zip(labels).flat_map(|(t, &l)| {
            (0..3).filter_map(move |k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                (a != b).then_some((a.min(b), a.max(b), l))
            })
        })
    };
    let n_vertices = triangles
        .iter()
        .flatten()
        .max()
        .map_or(0, |&v| v as usize + 1);
    let mut start = vec![0usize; n_vertices + 1];
    for (a, _, _) in sides() {
        start[a as usize + 1] += 1;
    }
    for v in 0..n_vertices {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut other = vec![(0u32, 0u32); start[n_vertices]];
    for (a, b, l) in sides() {
        other[fill[a as usize]] = (b, l);
        fill[a as usize] += 1;
    }
    let mut out = Vec::new();
    for a in 0..n_vertices {
        let around = &mut other[start[a]..start[a + 1]];
        around.sort_unstable();
        for group in around.chunk_by(|x, y| x.0 == y.0) {
            if group[0].1 != group[group.len() - 1].1 {
                out.push([a as u32, group[0].0]);
            }
        }
    }
    out
}

/// Centring and scaling common to all views.
#[derive(Clone, Copy)]
struct Frame {
    centre: [f64; 3],
    /// Samples per model unit.
    scale: f64,
    half_w: f64,
    half_h: f64,
}

impl Frame {
    /// Fits the bounding sphere about the bounding-box centre into the view, so the scale is
    /// the same in every view and every rotation fits.
    fn fit(positions: &[[f64; 3]], view_w: usize, view_h: usize) -> Self {
        let finite = || positions.iter().filter(|p| p.iter().all(|c| c.is_finite()));
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in finite() {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let centre = if lo[0] <= hi[0] {
            [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]))
        } else {
            [0.0; 3]
        };
        let radius = finite()
            .map(|p| {
                let d = sub(*p, centre);
                dot(d, d)
            })
            .fold(0.0, f64::max)
            .sqrt();
        let fit = 0.5 * view_w.min(view_h) as f64 * (1.0 - 2.0 * MARGIN);
        // A single point (or an overflow for subnormal extents) gets unit scale.
        let scale = Some(fit / radius)
            .filter(|s| radius > 0.0 && s.is_finite())
            .unwrap_or(1.0);
        Self {
            centre,
            scale,
            half_w: 0.5 * view_w as f64,
            half_h: 0.5 * view_h as f64,
        }
    }
}

/// An orthographic camera: orthonormal right/up/toward-the-viewer axes.
#[derive(Clone, Copy)]
struct Camera {
    right: [f64; 3],
    up: [f64; 3],
    toward: [f64; 3],
}

impl Camera {
    /// View `i` of `n` on a circle around the up axis, elevated by [`ELEVATION_DEG`].
    fn orbit(i: u32, n: u32, up_axis: UpAxis) -> Self {
        let azimuth = std::f64::consts::TAU * i as f64 / n as f64;
        let elevation = ELEVATION_DEG.to_radians();
        let (sa, ca) = azimuth.sin_cos();
        let (se, ce) = elevation.sin_cos();
        // Built for y up, then the axes are permuted cyclically so that y goes to the up axis.
        let toward = [sa * ce, se, ca * ce];
        let right = [ca, 0.0, -sa];
        let up = cross(toward, right);
        let u = up_axis.index();
        let to_world = |c: [f64; 3]| {
            let mut w = [0.0; 3];
            w[(u + 2) % 3] = c[0];
            w[u] = c[1];
            w[(u + 1) % 3] = c[2];
            w
        };
        Self {
            right: to_world(right),
            up: to_world(up),
            toward: to_world(toward),
        }
    }
}

/// A vertex in sample space: fixed-point x, y (y down) and depth (smaller is nearer).
#[derive(Clone, Copy)]
struct Projected {
    x: i32,
    y: i32,
    z: f32,
}

fn project_all(scene: &Scene<'_>, cam: &Camera) -> Vec<Projected> {
    let f = scene.frame;
    scene
        .positions
        .par_iter()
        .map(|&p| {
            if !p.iter().all(|c| c.is_finite()) {
                return Projected {
                    x: INVALID,
                    y: INVALID,
                    z: 0.0,
                };
            }
            let d = sub(p, f.centre);
            let sx = f.half_w + f.scale * dot(d, cam.right);
            let sy = f.half_h - f.scale * dot(d, cam.up);
            // Every finite vertex lies inside the view by construction of the frame; the clamp
            // only guards the fixed-point range against rounding.
            let limit = (MAX_SIDE as f64) * 8.0;
            let fx = |s: f64| (s.clamp(-limit, limit) * SUBPIXEL as f64).round() as i32;
            Projected {
                x: fx(sx),
                y: fx(sy),
                z: (-f.scale * dot(d, cam.toward)) as f32,
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// One view.

fn render_view(scene: &Scene<'_>, cam: &Camera) -> Vec<u8> {
    let (vw, vh) = (scene.view_w, scene.view_h);
    let proj = project_all(scene, cam);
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

/// For items `0..n`, the indices whose sample-row range touches each band:
/// `bins[chunk][band]` lists, in increasing order, the items of that chunk in that band.
fn bin_by_rows(
    n: usize,
    n_bands: usize,
    rows_of: impl Fn(usize) -> Option<RangeInclusive<usize>> + Sync,
) -> Vec<Vec<Vec<u32>>> {
    (0..n.div_ceil(BIN_CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut lists = vec![Vec::new(); n_bands];
            for i in c * BIN_CHUNK..n.min((c + 1) * BIN_CHUNK) {
                if let Some(rows) = rows_of(i) {
                    for list in &mut lists[rows.start() / BAND_ROWS..=rows.end() / BAND_ROWS] {
                        list.push(i as u32);
                    }
                }
            }
            lists
        })
        .collect()
}

fn triangle_vertices(t: [u32; 3], proj: &[Projected]) -> Option<[Projected; 3]> {
    let get = |k: usize| proj.get(t[k] as usize).filter(|p| p.x != INVALID).copied();
    Some([get(0)?, get(1)?, get(2)?])
}

/// Smallest sample index whose centre is at or after fixed-point coordinate `v`.
fn first_sample(v: i64) -> i64 {
    (v - HALF + SUBPIXEL - 1).div_euclid(SUBPIXEL)
}

/// Largest sample index whose centre is at or before fixed-point coordinate `v`.
fn last_sample(v: i64) -> i64 {
    (v - HALF).div_euclid(SUBPIXEL)
}

/// The columns and rows of the samples whose centres lie in the bounding box of `v`,
/// clipped to the view; None when there are none.
fn sample_box(
    v: &[Projected; 3],
    vw: usize,
    vh: usize,
) -> Option<(RangeInclusive<usize>, RangeInclusive<usize>)> {
    let (x, y) = (v.map(|p| p.x as i64), v.map(|p| p.y as i64));
    let c0 = first_sample(x[0].min(x[1]).min(x[2])).max(0);
    let c1 = last_sample(x[0].max(x[1]).max(x[2])).min(vw as i64 - 1);
    let r0 = first_sample(y[0].min(y[1]).min(y[2])).max(0);
    let r1 = last_sample(y[0].max(y[1]).max(y[2])).min(vh as i64 - 1);
    (c0 <= c1 && r0 <= r1).then_some((c0 as usize..=c1 as usize, r0 as usize..=r1 as usize))
}

/// One edge function `E(x, y) = a x + b y + c` (fixed-point coordinates), non-negative inside.
#[derive(Clone, Copy)]
struct EdgeFn {
    a: i64,
    b: i64,
    c: i64,
    /// 0 for top and left edges, -1 otherwise: `E + bias >= 0` is the top-left rule.
    bias: i64,
}

impl EdgeFn {
    /// The edge from `p` to `q`; inside is where `(q - p) × (s - p) >= 0` with y down.
    fn new(p: (i64, i64), q: (i64, i64)) -> Self {
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        // In this winding (clockwise on the y-down screen) left edges run upwards and top
        // edges run horizontally in +x.
        let top_left = dy < 0 || (dy == 0 && dx > 0);
        Self {
            a: -dy,
            b: dx,
            c: dy * p.0 - dx * p.1,
            bias: if top_left { 0 } else { -1 },
        }
    }

    fn at(&self, x: i64, y: i64) -> i64 {
        self.a * x + self.b * y + self.c
    }
}

/// A triangle ready to rasterize: edge functions, depth plane, covered sample box.
struct TriangleSetup {
    /// Edge opposite vertex k, so its value is the (unnormalized) barycentric weight of k.
    edges: [EdgeFn; 3],
    z0: f64,
    /// Depth change per unit of the weights of vertices 1 and 2.
    k1: f64,
    k2: f64,
    cols: RangeInclusive<usize>,
    rows: RangeInclusive<usize>,
}

impl TriangleSetup {
    /// None for zero-area triangles and triangles that cover no sample centre of the view.
    fn new(v: [Projected; 3], vw: usize, vh: usize) -> Option<Self> {
        // Many triangles of a fine mesh fall between sample centres: reject them first.
        let (cols, rows) = sample_box(&v, vw, vh)?;
        let p = v.map(|p| (p.x as i64, p.y as i64));
        let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
        if area == 0 {
            return None;
        }
        // Two-sided: reorder clockwise-on-screen triangles so the interior is positive.
        let (v1, v2) = if area > 0 { (1, 2) } else { (2, 1) };
        let (q0, q1, q2) = (p[0], p[v1], p[v2]);
        let inv_area = 1.0 / area.abs() as f64;
        let (z0, z1, z2) = (v[0].z as f64, v[v1].z as f64, v[v2].z as f64);
        Some(Self {
            edges: [
                EdgeFn::new(q1, q2),
                EdgeFn::new(q2, q0),
                EdgeFn::new(q0, q1),
            ],
            z0,
            k1: (z1 - z0) * inv_area,
            k2: (z2 - z0) * inv_area,
            cols,
            rows,
        })
    }

    /// Calls `visit(index in band buffer, depth)` for every covered sample in `band` rows.
    fn rasterize(
        &self,
        band: &RangeInclusive<usize>,
        row0: usize,
        vw: usize,
        mut visit: impl FnMut(usize, f32),
    ) {
        let r0 = *self.rows.start().max(band.start());
        let r1 = *self.rows.end().min(band.end());
        let (c0, c1) = (*self.cols.start(), *self.cols.end());
        let [e0, e1, e2] = self.edges;
        let x0 = c0 as i64 * SUBPIXEL + HALF;
        for row in r0..=r1 {
            let y = row as i64 * SUBPIXEL + HALF;
            // Exact integer stepping: identical to evaluating each sample on its own.
            let (mut w0, mut w1, mut w2) = (e0.at(x0, y), e1.at(x0, y), e2.at(x0, y));
            let base = (row - row0) * vw;
            for col in c0..=c1 {
                if ((w0 + e0.bias) | (w1 + e1.bias) | (w2 + e2.bias)) >= 0 {
                    let z = self.z0 + w1 as f64 * self.k1 + w2 as f64 * self.k2;
                    visit(base + col, z as f32);
                }
                w0 += e0.a * SUBPIXEL;
                w1 += e1.a * SUBPIXEL;
                w2 += e2.a * SUBPIXEL;
            }
        }
    }
}

/// Sample indices `i` in `0..n` whose centre `i + 0.5` lies in `[lo, hi]` (sample units).
fn sample_range(lo: f64, hi: f64, n: usize) -> Option<RangeInclusive<usize>> {
    let first = (lo - 0.5).ceil().max(0.0);
    let last = (hi - 0.5).floor().min(n as f64 - 1.0);
    (first <= last).then_some(first as usize..=last as usize)
}

/// Endpoints of an edge in sample units: [x, y, depth] each.
fn line_endpoints(e: [u32; 2], proj: &[Projected]) -> Option<[[f64; 3]; 2]> {
    let get = |v: u32| {
        let p = proj.get(v as usize).filter(|p| p.x != INVALID)?;
        let s = SUBPIXEL as f64;
        Some([p.x as f64 / s, p.y as f64 / s, p.z as f64])
    };
    Some([get(e[0])?, get(e[1])?])
}

/// Marks (with [`LINE_BIT`]) the samples of band `rows` within `radius` of the segment `ends` where the segment
/// is visible. Visibility is judged at the closest point on the segment, not at the marked
/// sample, so a hidden edge never leaks past a silhouette onto the background.
fn mark_line(
    ends: [[f64; 3]; 2],
    radius: f64,
    band: &RangeInclusive<usize>,
    row0: usize,
    vw: usize,
    vh: usize,
    depth: &[f32],
    ids: &mut [u32],
) {
    let [a, b] = ends;
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let Some(rows) = sample_range(a[1].min(b[1]) - radius, a[1].max(b[1]) + radius, vh) else {
        return;
    };
    let Some(cols) = sample_range(a[0].min(b[0]) - radius, a[0].max(b[0]) + radius, vw) else {
        return;
    };
    let (r0, r1) = (*rows.start().max(band.start()), *rows.end().min(band.end()));
    for row in r0..=r1 {
        let py = row as f64 + 0.5;
        for col in cols.clone() {
            let px = col as f64 + 0.5;
            let t = if len2 > 0.0 {
                (((px - a[0]) * dx + (py - a[1]) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (qx, qy) = (a[0] + t * dx, a[1] + t * dy);
            if (px - qx).powi(2) + (py - qy).powi(2) > radius * radius {
                continue;
            }
            let qc = (qx.floor().max(0.0) as usize).min(vw - 1);
            let qr = (qy.floor().max(0.0) as usize).min(vh - 1);
            let z = (a[2] + t * (b[2] - a[2])) as f32;
            if z <= depth[qr * vw + qc] + LINE_DEPTH_BIAS {
                ids[(row - row0) * vw + col] |= LINE_BIT;
            }
        }
    }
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

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(width: u32, height: u32, views: u32, supersample: u32) -> RenderOptions {
        RenderOptions {
            width,
            height,
            views,
            supersample,
            boundary_lines: true,
            // Green: a blend of the white test surfaces with it keeps a bright channel.
            background: [0, 255, 0],
            up_axis: UpAxis::Y,
        }
    }

    fn pixels(img: &Image) -> impl Iterator<Item = [u8; 3]> + '_ {
        img.rgb.chunks_exact(3).map(|p| [p[0], p[1], p[2]])
    }

    /// Where `render` puts a point in view `view` of `n`, in pixels (x right, y down).
    fn project_px(positions: &[[f64; 3]], p: [f64; 3], o: &RenderOptions, view: u32) -> [f64; 2] {
        let ss = o.supersample as f64;
        let f = Frame::fit(
            positions,
            (o.width * o.supersample) as usize,
            (o.height * o.supersample) as usize,
        );
        let cam = Camera::orbit(view, o.views, o.up_axis);
        let d = sub(p, f.centre);
        [
            (f.half_w + f.scale * dot(d, cam.right)) / ss,
            (f.half_h - f.scale * dot(d, cam.up)) / ss,
        ]
    }

    /// A flat n-by-n grid of quads on [x0, x1] × [y0, y1] at depth z, two triangles per quad,
    /// with vertex indices starting at `first`.
    fn grid(
        n: usize,
        x: [f64; 2],
        y: [f64; 2],
        z: f64,
        first: u32,
    ) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let mut pos = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
                pos.push([x[0] + s * (x[1] - x[0]), y[0] + t * (y[1] - y[0]), z]);
            }
        }
        let id = |i: usize, j: usize| first + (j * (n + 1) + i) as u32;
        let mut tris = Vec::new();
        for j in 0..n {
            for i in 0..n {
                tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        (pos, tris)
    }

    /// A UV sphere with `slices` around y and `stacks` from pole to pole.
    fn uv_sphere(slices: usize, stacks: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let mut pos = vec![[0.0, 1.0, 0.0]];
        for s in 1..stacks {
            let phi = std::f64::consts::PI * s as f64 / stacks as f64;
            for k in 0..slices {
                let theta = std::f64::consts::TAU * k as f64 / slices as f64;
                pos.push([phi.sin() * theta.cos(), phi.cos(), phi.sin() * theta.sin()]);
            }
        }
        pos.push([0.0, -1.0, 0.0]);
        let ring = |s: usize, k: usize| (1 + (s - 1) * slices + k % slices) as u32;
        let south = (pos.len() - 1) as u32;
        let mut tris = Vec::new();
        for k in 0..slices {
            tris.push([0, ring(1, k + 1), ring(1, k)]);
            tris.push([south, ring(stacks - 1, k), ring(stacks - 1, k + 1)]);
        }
        for s in 1..stacks - 1 {
            for k in 0..slices {
                tris.push([ring(s, k), ring(s, k + 1), ring(s + 1, k + 1)]);
                tris.push([ring(s, k), ring(s + 1, k + 1), ring(s + 1, k)]);
            }
        }
        (pos, tris)
    }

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
        let img = render(&pos, &[[0, 1, 2]], &[[255, 255, 255]], None, &o);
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
        let img = render(&pos, &[[0, 1, 2]], &[[255, 255, 255]], None, &o);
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
    fn shared_edges_are_covered_exactly_once() {
        // A 6x6 lattice of cells 4 samples wide, every vertex on a sample centre so that many
        // samples lie exactly on edges; alternate diagonals and windings.
        let (cells, step) = (6i32, 4 * SUBPIXEL as i32);
        let (vw, vh) = (40usize, 40usize);
        let at = |i: i32, j: i32| Projected {
            x: 3 * SUBPIXEL as i32 + HALF as i32 + i * step,
            y: 2 * SUBPIXEL as i32 + HALF as i32 + j * step,
            z: 0.0,
        };
        let mut count = vec![0u32; vw * vh];
        for j in 0..cells {
            for i in 0..cells {
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                let tris = if (i + j) % 2 == 0 {
                    [[a, b, c], [a, d, c]]
                } else {
                    [[a, b, d], [b, c, d]]
                };
                for t in tris {
                    let s = TriangleSetup::new(t, vw, vh).unwrap();
                    s.rasterize(&(0..=vh - 1), 0, vw, |k, _| count[k] += 1);
                }
            }
        }
        let side = (cells * 4) as usize;
        for r in 0..vh {
            for c in 0..vw {
                let inside = (3..3 + side).contains(&c) && (2..2 + side).contains(&r);
                assert_eq!(count[r * vw + c], inside as u32, "sample ({c}, {r})");
            }
        }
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
        let a = render(&pos, &tris, &[blue, blue, red, red], None, &o);
        far.splice(0..0, near);
        let b = render(&pos, &far, &[red, red, blue, blue], None, &o);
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
        let empty = render(&[], &[], &[], None, &o);
        assert_eq!((empty.width, empty.height), (150, 40));
        assert!(pixels(&empty).all(|p| p == o.background));
        // Degenerate and out-of-range triangles are skipped.
        let pos = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]];
        let img = render(
            &pos,
            &[[0, 1, 2], [0, 1, 7], [1, 1, 2]],
            &[[9, 9, 9]; 3],
            None,
            &o,
        );
        assert!(pixels(&img).all(|p| p == o.background));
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
        );
        assert!(pixels(&img).all(|p| p == o.background || (p[1] == 0 && p[2] == 0)));
        assert!(pixels(&img).any(|p| p[0] > 100));
        // A sphere leaves the corners of every view empty.
        let (pos, tris) = uv_sphere(24, 12);
        let img = render(&pos, &tris, &vec![[255, 0, 0]; tris.len()], None, &o);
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

    /// Pixels with no channel as bright as the white, nearly frontal surface (243) or the
    /// green background, i.e. pixels touched by a boundary line.
    fn dark_pixels(img: &Image) -> Vec<usize> {
        pixels(img)
            .enumerate()
            .filter(|&(_, p)| p.iter().all(|&c| c < 200))
            .map(|(i, _)| i)
            .collect()
    }

    #[test]
    fn boundary_lines_only_between_different_labels() {
        let n = 8;
        let (pos, tris) = grid(n, [-1.0, 1.0], [-1.0, 1.0], 0.0, 0);
        let colors = vec![[255, 255, 255]; tris.len()];
        // Face 2(i + j n) and its pair lie in column i: label the right half 1.
        let split: Vec<u32> = (0..tris.len())
            .map(|f| ((f / 2) % n >= n / 2) as u32)
            .collect();
        let same = vec![3u32; tris.len()];
        let o = options(128, 128, 1, 2);
        let plain = render(&pos, &tris, &colors, None, &o);
        assert!(dark_pixels(&plain).is_empty());
        assert_eq!(render(&pos, &tris, &colors, Some(&same), &o), plain);
        let off = RenderOptions {
            boundary_lines: false,
            ..o.clone()
        };
        assert_eq!(render(&pos, &tris, &colors, Some(&split), &off), plain);

        let lined = render(&pos, &tris, &colors, Some(&split), &o);
        let dark = dark_pixels(&lined);
        let x_mid = project_px(&pos, [0.0, 0.0, 0.0], &o, 0)[0];
        let top = project_px(&pos, [0.0, 1.0, 0.0], &o, 0)[1];
        let bottom = project_px(&pos, [0.0, -1.0, 0.0], &o, 0)[1];
        // The line runs the whole height of the grid, one column or two wide.
        assert!(
            dark.len() as f64 > 0.9 * (bottom - top),
            "{} dark pixels",
            dark.len()
        );
        for i in dark {
            let (x, y) = ((i % 128) as f64 + 0.5, (i / 128) as f64 + 0.5);
            assert!(
                (x - x_mid).abs() < 2.0,
                "dark pixel at x {x}, boundary at {x_mid}"
            );
            assert!(y > top - 2.0 && y < bottom + 2.0, "dark pixel at y {y}");
        }
    }

    #[test]
    fn hidden_boundary_lines_are_not_drawn() {
        let (mut pos, mut tris) = grid(8, [-0.5, 0.5], [-0.5, 0.5], -0.5, 0);
        let behind = tris.len();
        let mut labels: Vec<u32> = (0..behind).map(|f| (f % 3) as u32).collect();
        let (front_pos, front) = grid(1, [-2.0, 2.0], [-2.0, 2.0], 0.5, pos.len() as u32);
        pos.extend(front_pos);
        tris.extend(front);
        labels.extend([7, 7]);
        let colors = vec![[255, 255, 255]; tris.len()];
        let o = options(128, 128, 1, 2);
        let img = render(&pos, &tris, &colors, Some(&labels), &o);
        assert!(dark_pixels(&img).is_empty());
        // The same boundaries without the occluder are drawn.
        let img = render(
            &pos,
            &tris[..behind],
            &colors[..behind],
            Some(&labels[..behind]),
            &o,
        );
        assert!(!dark_pixels(&img).is_empty());
    }

    #[test]
    fn identical_on_one_and_two_threads() {
        // More triangles than one binning chunk and more rows than one band.
        let (pos, tris) = uv_sphere(160, 80);
        assert!(tris.len() > BIN_CHUNK);
        let labels: Vec<u32> = (0..tris.len())
            .map(|f| (f * 7 / 1000 % 11) as u32)
            .collect();
        let colors = imseg_halfedge::palette::label_colors(&labels);
        let o = options(100, 90, 3, 2);
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| render(&pos, &tris, &colors, Some(&labels), &o))
        };
        let one = run(1);
        assert_eq!(one, run(2));
        assert!(!dark_pixels(&one).is_empty());
    }

    #[test]
    fn png_round_trip() {
        let (pos, tris) = uv_sphere(20, 10);
        let labels: Vec<u32> = (0..tris.len()).map(|f| (f % 5) as u32).collect();
        let img = render(
            &pos,
            &tris,
            &imseg_halfedge::palette::label_colors(&labels),
            Some(&labels),
            &options(37, 23, 2, 2),
        );
        let mut bytes = Vec::new();
        write_png(&img, &mut bytes).unwrap();
        let mut reader = png::Decoder::new(io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (74, 23));
        assert_eq!(
            (info.color_type, info.bit_depth),
            (png::ColorType::Rgb, png::BitDepth::Eight)
        );
        assert_eq!(&buf[..info.buffer_size()], &img.rgb[..]);
    }

    #[test]
    fn up_axis_permutes_the_model_axes() {
        let (pos, tris) = uv_sphere(24, 12);
        // Squash the sphere along y so the views show which way is up.
        let pos_y: Vec<[f64; 3]> = pos
            .iter()
            .map(|p| [p[0], 0.3 * p[1] + 0.1 * p[2], p[2]])
            .collect();
        let labels: Vec<u32> = (0..tris.len()).map(|f| (f % 4) as u32).collect();
        let colors = imseg_halfedge::palette::label_colors(&labels);
        let o = options(64, 48, 3, 2);
        let y_up = render(&pos_y, &tris, &colors, Some(&labels), &o);
        for (up_axis, u) in [(UpAxis::Z, 2), (UpAxis::X, 0)] {
            // Model coordinates (x, y, z) with y up become (.., up = u, ..) cyclically.
            let permuted: Vec<[f64; 3]> = pos_y
                .iter()
                .map(|p| {
                    let mut w = [0.0; 3];
                    w[(u + 2) % 3] = p[0];
                    w[u] = p[1];
                    w[(u + 1) % 3] = p[2];
                    w
                })
                .collect();
            let img = render(
                &permuted,
                &tris,
                &colors,
                Some(&labels),
                &RenderOptions {
                    up_axis,
                    ..o.clone()
                },
            );
            // Dot products summed in another order may round differently at a few edges.
            let differ = pixels(&img)
                .zip(pixels(&y_up))
                .filter(|(a, b)| a != b)
                .count();
            assert!(
                differ * 100 < pixels(&img).count(),
                "{up_axis:?}: {differ} pixels differ"
            );
            assert_ne!(img, render(&permuted, &tris, &colors, Some(&labels), &o));
        }
    }
}
