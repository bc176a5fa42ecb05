//! `imseg segment`: the whole method, with files for the labels, a coloured PLY and a report.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use imseg_halfedge::io::{PlyOptions, write_ply, write_seg};
use imseg_render::{label_colors, palette};
use imseg_segment::report::{MeshCounts, SegmentReport, in_pieces, largest_residual};
use imseg_segment::{Level, SegmentConfig, Segmentation, input_face_labels, segment};

use crate::cli::SegmentArgs;
use crate::commands::options::{check_proxy, segment_options};
use crate::commands::render::{check_picture, write_picture};
use crate::commands::{mesh_failure, note, print_json, print_text, weld_hint};
use crate::failure::{Classify, CmdResult, input};
use crate::load::{Loaded, load};
use crate::output::Guard;
use crate::parts_out::PartsOutputs;
use crate::progress;

/// Where the outputs go.
struct Outputs {
    seg: Option<PathBuf>,
    ply: Option<PathBuf>,
    json_file: Option<PathBuf>,
    png: Option<PathBuf>,
    /// Folder of the hierarchy levels.
    out_dir: Option<PathBuf>,
}

/// Runs `imseg segment`.
pub fn run(args: &SegmentArgs) -> CmdResult {
    let (mesh_path, outputs, default_run) = resolve_outputs(args)?;
    let guard = Guard::new(&[&mesh_path]);
    for p in [&outputs.seg, &outputs.ply, &outputs.json_file, &outputs.png]
        .into_iter()
        .flatten()
    {
        guard.check(p)?;
    }
    let parts = PartsOutputs {
        dir: args.files.parts.clone(),
        format: args.files.parts_format,
        obj_groups: args.files.obj_groups.clone(),
        glb: args.files.glb.clone(),
        vertex_labels: args.files.vertex_labels.clone(),
        index_map: args.files.index_map.clone(),
    };
    parts.check(&guard)?;
    if outputs.png.is_some() {
        check_picture(&args.picture)?;
    }
    let config = config(args)?;
    let loaded = load(&mesh_path, &args.clean)?;
    check_proxy(&config.band, loaded.mesh.n_vertices())?;
    let result = {
        let n = loaded.mesh.n_vertices();
        let _stage = progress::stage(if config.band.uses_proxy(n) {
            format!(
                "segmenting {n} vertices (band on a {}-vertex proxy, then refinement)",
                config.band.proxy_vertices
            )
        } else {
            format!("segmenting {n} vertices")
        });
        segment(&loaded.mesh, &config).map_err(|e| mesh_failure(e, &loaded))?
    };
    // Several components may be a soup that was never welded: say how to join it.
    if in_pieces(&result) {
        if let Some(hint) = weld_hint(&loaded) {
            note(&format!(
                "imseg: {} is in several pieces; {hint}",
                mesh_path.display()
            ));
        }
    }
    let input_labels: Vec<Vec<u32>> = result
        .levels
        .iter()
        .map(|l| to_input_faces(&loaded, l))
        .collect();

    if let Some(dir) = &outputs.out_dir {
        if args.hierarchy {
            let stem = stem(&mesh_path);
            for (level, labels) in result.levels.iter().zip(&input_labels) {
                let seg = dir.join(format!("{stem}.k{}.seg", level.k));
                guard.write(&seg, |w| write_seg(w, labels))?;
                if args.ply.is_some() {
                    write_coloured_ply(
                        &guard,
                        &dir.join(format!("{stem}.k{}.ply", level.k)),
                        &loaded,
                        labels,
                    )?;
                }
            }
        }
    }
    if let Some(p) = &outputs.seg {
        guard.write(p, |w| write_seg(w, &input_labels[0]))?;
    }
    if let Some(p) = &outputs.ply {
        if !args.hierarchy || default_run {
            write_coloured_ply(&guard, p, &loaded, &input_labels[0])?;
        }
    }
    if let Some(p) = &outputs.png {
        write_picture(&guard, p, &loaded.input, &input_labels[0], &args.picture)?;
    }
    let index_map = parts.write(&guard, &mesh_path, &loaded.input, &input_labels[0])?;
    let mut report = report(&result, &loaded, &input_labels, args.segmentation.tol)?;
    if let Some(map) = index_map {
        // The way back from the per-part files to the input, as in --index-map.
        report["index_map"] = map;
    }
    // A tolerance below what f64 arithmetic reaches is not refused: the solve does its best,
    // and both the report (`tolerance_met`) and stderr say that the tolerance was not met.
    // With --prolongated-band nothing is refined and the residuals are unknown: the report
    // says null rather than claiming the tolerance, and there is nothing to warn about.
    if let Some(worst) = largest_residual(&result).filter(|&w| w > args.segmentation.tol) {
        note(&format!(
            "imseg: warning: --tol {:e} was not reached: the largest residual of the \
             eigenpairs is {worst:.1e} (f64 arithmetic rarely gets below about 1e-12)",
            args.segmentation.tol
        ));
    }
    if let Some(p) = &outputs.json_file {
        let text = serde_json::to_string_pretty(&report).runtime_err("cannot encode the report")?;
        guard.write(p, |w| w.write_all(text.as_bytes()))?;
    }
    guard.commit()?;
    if args.json {
        print_json(&report)?;
    } else {
        print_text(&human(&result, &loaded))?;
    }
    if default_run {
        if let Some(dir) = &outputs.out_dir {
            note(&format!("imseg: wrote {}", dir.display()));
        }
    }
    Ok(())
}

/// The mesh to read and the files to write; the default run uses the bundled cat and a fresh
/// folder.
fn resolve_outputs(args: &SegmentArgs) -> CmdResult<(PathBuf, Outputs, bool)> {
    if args.hierarchy && args.out.is_none() {
        return Err(input("--hierarchy needs --out DIR for the per-level files"));
    }
    if let Some(dir) = &args.out {
        if !dir.is_dir() {
            std::fs::create_dir_all(dir)
                .input_err(format!("cannot create folder {}", dir.display()))?;
        }
    }
    match &args.mesh {
        Some(mesh) => Ok((
            mesh.clone(),
            Outputs {
                seg: args.seg.clone(),
                ply: args.ply.clone(),
                json_file: None,
                png: args.png.clone(),
                out_dir: args.out.clone(),
            },
            false,
        )),
        None => {
            let mesh = bundled_mesh()?;
            let dir = match &args.out {
                Some(d) => d.clone(),
                None => fresh_folder("imseg-out-cat")?,
            };
            Ok((
                mesh,
                Outputs {
                    seg: Some(args.seg.clone().unwrap_or_else(|| dir.join("cat.seg"))),
                    ply: Some(args.ply.clone().unwrap_or_else(|| dir.join("cat.ply"))),
                    json_file: Some(dir.join("cat.json")),
                    png: Some(args.png.clone().unwrap_or_else(|| dir.join("cat.png"))),
                    out_dir: Some(dir),
                },
                true,
            ))
        }
    }
}

/// `data/cat.obj` from the current folder, else from the source tree this binary was built in.
fn bundled_mesh() -> CmdResult<PathBuf> {
    let here = PathBuf::from("data/cat.obj");
    if here.is_file() {
        return Ok(here);
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/cat.obj");
    if built.is_file() {
        return Ok(built);
    }
    Err(input(
        "no mesh given and the bundled data/cat.obj was not found (run from the repository root)",
    ))
}

/// A new folder `base`, `base-2`, `base-3`, … that did not exist before.
fn fresh_folder(base: &str) -> CmdResult<PathBuf> {
    for i in 1..10_000 {
        let p = if i == 1 {
            PathBuf::from(base)
        } else {
            PathBuf::from(format!("{base}-{i}"))
        };
        match std::fs::create_dir(&p) {
            Ok(()) => return Ok(p),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e).runtime_err(format!("cannot create folder {}", p.display())),
        }
    }
    Err(input(format!("too many {base}-N folders exist already")))
}

fn stem(path: &Path) -> String {
    crate::parts_out::file_stem(path)
}

/// The flags as the library's options, checked by the library.
fn config(args: &SegmentArgs) -> CmdResult<SegmentConfig> {
    let mut o = segment_options(&args.band, &args.method, &args.segmentation)?;
    o.k = args.k;
    o.hierarchy = args.hierarchy;
    o.config().map_err(input)
}

/// Face labels of one level in the numbering of the input file.
fn to_input_faces(loaded: &Loaded, level: &Level) -> Vec<u32> {
    input_face_labels(
        &loaded.input.triangles,
        &loaded.report.face_origin,
        &loaded.report.input_vertex,
        &level.vertex_labels,
        &level.face_labels,
    )
}

fn write_coloured_ply(guard: &Guard, path: &Path, loaded: &Loaded, labels: &[u32]) -> CmdResult {
    let colours = label_colors(labels);
    let options = PlyOptions::default()
        .with_face_colors(&colours)
        .with_face_labels(labels);
    guard.write(path, |w| write_ply(w, &loaded.input, &options))
}

/// The library's report of `r` as JSON.
fn report(
    r: &Segmentation,
    loaded: &Loaded,
    input_labels: &[Vec<u32>],
    tol: f64,
) -> CmdResult<serde_json::Value> {
    let counts = MeshCounts::new(
        Some(loaded.path.display().to_string()),
        (loaded.input_vertices, loaded.input_faces),
        (loaded.mesh.n_vertices(), loaded.mesh.n_faces()),
    );
    serde_json::to_value(SegmentReport::new(r, &counts, input_labels, tol, palette))
        .runtime_err("cannot encode the report")
}

fn human(r: &Segmentation, loaded: &Loaded) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} vertices, {} faces",
        loaded.path.display(),
        loaded.mesh.n_vertices(),
        loaded.mesh.n_faces()
    );
    match &r.band.proxy {
        Some(d) => {
            let _ = writeln!(
                out,
                "band of {} on a {}-vertex proxy",
                r.band.eigenvalues().len(),
                d.positions.len()
            );
        }
        None => {
            let _ = writeln!(
                out,
                "band of {} on the mesh itself",
                r.band.eigenvalues().len()
            );
        }
    }
    let cands: Vec<String> = r
        .candidates
        .iter()
        .take(5)
        .map(|c| c.k.to_string())
        .collect();
    let _ = writeln!(out, "gap candidates (best first): {}", cands.join(", "));
    if let Some(p) = &r.parts {
        let _ = writeln!(
            out,
            "parts: {} clusters snapped to creases (energy {:.4e} → {:.4e}), {} pieces merged to {}{}",
            p.over_segmentation.clusters,
            p.snap.expansion.energy_before,
            p.snap.expansion.energy_after,
            p.pieces,
            r.levels[0].n_segments,
            if p.k_from_merges {
                " (k read off the merges)"
            } else {
                ""
            }
        );
    }
    if let Some(f) = &r.refinement {
        let last = f.residual_history.last().copied().unwrap_or(f64::NAN);
        let _ = writeln!(
            out,
            "refinement: {} subspace iterations on {} vectors, final residual {last:.1e}{}",
            f.iterations,
            f.block,
            if f.fell_back_to_lanczos {
                " (fell back to Lanczos)"
            } else {
                ""
            }
        );
    }
    for l in &r.levels {
        let _ = writeln!(
            out,
            "k = {}: {} segments, sizes {:?}{}",
            l.k,
            l.n_segments,
            l.segment_sizes,
            match (l.faces_moved, r.parts.is_some()) {
                (0, _) => String::new(),
                (n, true) => format!(", {n} faces moved by the snapping to creases"),
                (n, false) => format!(", {n} faces moved by island merging"),
            }
        );
    }
    let times: Vec<String> = r
        .timings
        .0
        .iter()
        .map(|(s, t)| format!("{s} {t:.3}"))
        .collect();
    let _ = writeln!(
        out,
        "time (s): {} | total {:.3}",
        times.join(", "),
        r.wall_seconds
    );
    out
}
