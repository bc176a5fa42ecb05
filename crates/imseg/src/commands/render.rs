//! `imseg render`: a segmentation as a picture.

use std::path::Path;

use imseg_halfedge::TriangleSoup;

use crate::cli::{PictureArgs, RenderArgs, UpArg};
use crate::failure::{CmdResult, Failure, input};
use crate::load::load;
use crate::output::Guard;
use crate::progress;
use crate::render::{Image, RenderOptions, UpAxis, label_colors, render, write_png};

/// Runs `imseg render`.
pub fn run(args: &RenderArgs) -> CmdResult {
    let mut inputs: Vec<&Path> = vec![&args.mesh];
    if let Some(s) = &args.seg {
        inputs.push(s);
    }
    let guard = Guard::new(&inputs);
    guard.check(&args.output)?;
    check_picture(&args.picture)?;
    let loaded = load(&args.mesh, &Default::default())?;
    let labels = match &args.seg {
        Some(path) => {
            let labels =
                imseg_halfedge::io::read_seg_path(path).map_err(|e| Failure::Input(e.into()))?;
            if labels.len() != loaded.input.n_faces() {
                return Err(input(format!(
                    "{} has {} labels but {} has {} faces",
                    path.display(),
                    labels.len(),
                    args.mesh.display(),
                    loaded.input.n_faces()
                )));
            }
            labels
        }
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
    Ok(())
}

/// Renders `soup` coloured by per-face `labels` and writes the PNG.
pub fn write_picture(
    guard: &Guard,
    path: &Path,
    soup: &TriangleSoup,
    labels: &[u32],
    p: &PictureArgs,
) -> CmdResult {
    let options = RenderOptions {
        width: p.size,
        height: p.size,
        views: p.views,
        boundary_lines: !p.no_boundaries,
        up_axis: match p.up {
            UpArg::X => UpAxis::X,
            UpArg::Y => UpAxis::Y,
            UpArg::Z => UpAxis::Z,
        },
        ..RenderOptions::default()
    };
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
    };
    guard.write(path, |w| write_png(&image, w))
}
