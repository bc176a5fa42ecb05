//! Pictures and plots of segmented triangle meshes: a deterministic software rasterizer with
//! PNG output, and hand-written SVG plots of Laplace–Beltrami bands.
//!
//! # Pictures
//!
//! [`render()`] draws a mesh given as libigl's `(V, F)` (`positions: &[[f64; 3]]`, `#V` rows;
//! `triangles: &[[u32; 3]]`, `#F` rows) with one colour per face, from several orthographic
//! cameras around the up axis, side by side in one RGB [`Image`]; [`write_png`] encodes it.
//! Each view is flat-shaded with a headlight; segment boundaries (edges between faces of
//! different labels) can be drawn as dark lines, depth-tested against the surface.
//! [`label_colors`] and [`palette()`] give the segment colours (Kelly's colours of maximum
//! contrast, then golden-angle hues).
//!
//! The picture is a pure function of the arguments: the same bytes on any machine and any
//! number of threads. Vertices are projected to fixed-point sample coordinates (1/256 sample),
//! coverage is decided by exact integer edge functions with the top-left rule (Pineda 1988),
//! and work is split into bands of rows and chunks of triangles of fixed sizes, visited in
//! index order. Memory in flight is about 8 bytes per sample (depth and face id) of each view
//! being rendered; a picture has at most [`MAX_SAMPLES`] samples over all its views, checked
//! before anything is allocated. Measured with `benches/render.rs`: a 1M-triangle sphere at
//! the defaults (three 1024² views, 2×2 supersampling, boundary lines) costs about 0.45 s of
//! CPU time, roughly 0.25 s on two idle cores.
//!
//! ```
//! use imseg_halfedge::generators::icosphere;
//! use imseg_render::{RenderOptions, label_colors, render, write_png};
//!
//! let sphere = icosphere(2);
//! // Label the faces by the side of the x = 0 plane their first corner lies on.
//! let labels: Vec<u32> = sphere
//!     .triangles
//!     .iter()
//!     .map(|t| u32::from(sphere.positions[t[0] as usize][0] > 0.0))
//!     .collect();
//! let mut options = RenderOptions::default();
//! (options.width, options.height, options.views) = (64, 48, 2);
//! let image = render(
//!     &sphere.positions,
//!     &sphere.triangles,
//!     &label_colors(&labels),
//!     Some(&labels),
//!     &options,
//! )?;
//! assert_eq!((image.width, image.height), (128, 48));
//! let mut png = Vec::new();
//! write_png(&image, &mut png)?;
//! assert_eq!(&png[1..4], b"PNG");
//! # Ok::<(), imseg_render::RenderError>(())
//! ```
//!
//! # Plots
//!
//! [`plot_svg()`] writes [`Panel`]s of [`Series`] as one SVG document; [`band_panel`] and
//! [`band_study_panels`] build the seed paper's band figures (Figure 1: the band with its
//! largest gaps; Figure 3: the band across decimation levels) from plain numbers.
//!
//! ```
//! use imseg_render::{band_panel, plot_svg};
//!
//! let svg = plot_svg(&[band_panel("cat.obj", &[0.0, 0.8, 1.1, 3.0], 2000, &[3])]);
//! assert!(svg.starts_with("<svg") && svg.contains("k=3") && svg.contains("2000 vertices"));
//! ```
#![warn(missing_docs)]

mod camera;
mod error;
mod figures;
mod image;
mod lines;
mod options;
mod palette;
mod plot;
mod png;
mod raster;
mod render;
#[cfg(test)]
mod test_meshes;

pub use crate::error::RenderError;
pub use crate::figures::{StudyLevel, band_panel, band_study_panels};
pub use crate::image::Image;
pub use crate::options::{MAX_SAMPLES, RenderOptions, UpAxis, samples};
pub use crate::palette::{label_colors, palette};
pub use crate::plot::{Panel, Series, plot_svg};
pub use crate::png::write_png;
pub use crate::render::render;
