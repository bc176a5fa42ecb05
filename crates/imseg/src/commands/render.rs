//! `imseg render`: a segmentation as a picture.

use std::io;
use std::path::Path;

use imseg_halfedge::TriangleSoup;
use imseg_render::{Image, MAX_SAMPLES, RenderOptions, label_colors, render, samples, write_png};

use crate::cli::{CleanArgs, PictureArgs, RenderArgs};
use crate::commands::eval::read_labels;
use crate::failure::{Classify, CmdResult, input};
use crate::load::load;
use crate::output::Guard;
use crate::progress;

/// Runs `imseg render`.
pub fn run(args: &RenderArgs) -> CmdResult {
    let mut inputs: Vec<&Path> = vec![&args.mesh];
    if let Some(s) = &args.seg {
        inputs.push(s);
    }
    let guard = Guard::new(&inputs);
    guard.check(&args.output)?;
    check_picture(&args.picture)?;
    let clean = CleanArgs {
        format: args.format,
        ..CleanArgs::default()
    };
    let loaded = load(&args.mesh, &clean)?;
    let labels = match &args.seg {
        Some(path) => read_labels(path, &args.mesh, loaded.input.n_faces(), loaded.file_faces)?,
        None => vec![0; loaded.input.n_faces()],
    };
    write_picture(&guard, &args.output, &loaded.input, &labels, &args.picture)?;
    guard.commit()
}

/// Checks the picture options before any work is done.
pub fn check_picture(p: &PictureArgs) -> CmdResult {
    if !(1..=64).contains(&p.views) {
        return Err(input(format!("--views must be in 1..=64, not {}", p.views)));
    }
    if !(16..=8192).contains(&p.size) {
        return Err(input(format!(
            "--size must be in 16..=8192, not {}",
            p.size
        )));
    }
    // The framebuffer of all views is bounded before anything is allocated.
    let o = options(p);
    let need = samples(&o);
    if need > MAX_SAMPLES {
        let ss = u64::from(o.supersample);
        let per_view = MAX_SAMPLES / (u64::from(p.views) * ss * ss);
        let largest = (1..=u64::from(p.size))
            .rev()
            .find(|s| s * s <= per_view)
            .unwrap_or(0);
        return Err(input(format!(
            "--size {} with --views {} needs {need} samples ({}² pixels × {} views × {ss}×{ss} \
             supersampling), more than the {MAX_SAMPLES} a picture may have; use --size {largest} \
             or fewer views",
            p.size, p.views, p.size, p.views
        )));
    }
    Ok(())
}

/// The renderer's options for the picture flags.
fn options(p: &PictureArgs) -> RenderOptions {
    let mut o = RenderOptions::default();
    o.width = p.size;
    o.height = p.size;
    o.views = p.views;
    o.boundary_lines = !p.no_boundaries;
    o.up_axis = p.up;
    o
}

/// Renders `soup` coloured by per-face `labels` and writes the PNG.
pub fn write_picture(
    guard: &Guard,
    path: &Path,
    soup: &TriangleSoup,
    labels: &[u32],
    p: &PictureArgs,
) -> CmdResult {
    let options = options(p);
    let image: Image = {
        let _stage = progress::stage(format!("rendering {} triangles", soup.n_faces()));
        let colours = label_colors(labels);
        render(
            &soup.positions,
            &soup.triangles,
            &colours,
            Some(labels),
            &options,
        )
        // The options were checked and the mesh loaded and cleaned, so this is not expected;
        // the error names what is wrong with the input.
        .input_err(format!("cannot render {}", path.display()))?
    };
    // The writer's errors as I/O errors of the output, as the guard expects.
    guard.write(path, |w| write_png(&image, w).map_err(io::Error::other))
}
