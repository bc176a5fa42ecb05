//! The segmentation as files people use: one mesh per segment, one OBJ with a group per
//! segment, one GLB with a node per segment, one label per vertex, and the index maps back to
//! the input's faces and vertices. Every file goes through the command's [`Guard`], so all of
//! them appear or none.

use std::io::Write;
use std::path::{Path, PathBuf};

use imseg_halfedge::TriangleSoup;
use imseg_halfedge::io::{
    Format, ObjAttributes, PlyOptions, read_obj_attributes_path, write_glb, write_obj,
    write_obj_groups, write_obj_with_attributes, write_off, write_ply, write_stl,
};
use imseg_halfedge::parts::{Part, split_parts, vertex_labels};
use serde_json::json;

use crate::cli::PartsFormat;
use crate::failure::{Classify, CmdResult, input};
use crate::output::Guard;
use crate::render::label_colors;

/// Which per-part outputs a command writes.
#[derive(Debug, Clone, Default)]
pub struct PartsOutputs {
    /// `--parts DIR`: one mesh per segment and `<stem>.parts.json`.
    pub dir: Option<PathBuf>,
    /// `--parts-format`; `None`: the input's format.
    pub format: Option<PartsFormat>,
    /// `--obj-groups FILE.obj`.
    pub obj_groups: Option<PathBuf>,
    /// `--glb FILE.glb`.
    pub glb: Option<PathBuf>,
    /// `--vertex-labels FILE`.
    pub vertex_labels: Option<PathBuf>,
    /// `--index-map FILE.json`.
    pub index_map: Option<PathBuf>,
}

impl PartsOutputs {
    /// Checks the single-file outputs and that the parts folder exists, before any work.
    pub fn check(&self, guard: &Guard) -> CmdResult {
        for p in [
            &self.obj_groups,
            &self.glb,
            &self.vertex_labels,
            &self.index_map,
        ]
        .into_iter()
        .flatten()
        {
            guard.check(p)?;
        }
        if let Some(dir) = &self.dir {
            if !dir.is_dir() {
                return Err(input(format!(
                    "cannot write parts into {}: it is not an existing folder",
                    dir.display()
                )));
            }
        }
        Ok(())
    }

    /// Whether any per-part output is asked for.
    pub fn any(&self) -> bool {
        self.dir.is_some()
            || self.obj_groups.is_some()
            || self.glb.is_some()
            || self.vertex_labels.is_some()
            || self.index_map.is_some()
    }

    /// Writes every asked output of `input` (the mesh as read) labelled per face by `labels`.
    /// `mesh_path` gives the parts' file names and the default format.
    pub fn write(
        &self,
        guard: &Guard,
        mesh_path: &Path,
        input: &TriangleSoup,
        labels: &[u32],
    ) -> CmdResult {
        if !self.any() {
            return Ok(());
        }
        let parts = split_parts(input, labels)
            .ok_or_else(|| crate::failure::input("the labels do not match the mesh's faces"))?;
        let colours = label_colors(&parts.iter().map(|p| p.label).collect::<Vec<_>>());
        let attributes = obj_attributes(mesh_path, input)?;
        if let Some(p) = &self.obj_groups {
            match &attributes {
                Some(a) => {
                    // Faces grouped by label (file order within a group), vertices as read.
                    let mut order: Vec<u32> = (0..labels.len() as u32).collect();
                    order.sort_by_key(|&f| (labels[f as usize], f));
                    let grouped = TriangleSoup::new(
                        input.positions.clone(),
                        order.iter().map(|&f| input.triangles[f as usize]).collect(),
                    );
                    let groups: Vec<u32> = order.iter().map(|&f| labels[f as usize]).collect();
                    guard.write(p, |w| {
                        write_obj_with_attributes(w, &grouped, &order, &a.0, &a.1, Some(&groups))
                    })?;
                }
                None => guard.write(p, |w| write_obj_groups(w, input, labels))?,
            }
        }
        if let Some(p) = &self.glb {
            guard.write(p, |w| write_glb(w, &parts, &colours))?;
        }
        if let Some(p) = &self.vertex_labels {
            let per_vertex = vertex_labels(input.positions.len(), &input.triangles, labels);
            guard.write(p, |w| {
                for l in &per_vertex {
                    match l {
                        Some(l) => writeln!(w, "{l}")?,
                        None => writeln!(w, "-1")?,
                    }
                }
                Ok(())
            })?;
        }
        let stem = file_stem(mesh_path);
        let mut files = vec![None; parts.len()];
        if let Some(dir) = &self.dir {
            let format = self.format.unwrap_or_else(|| format_of(mesh_path));
            for (i, (part, colour)) in parts.iter().zip(&colours).enumerate() {
                let path = dir.join(format!("{stem}.part-{}.{}", part.label, extension(format)));
                guard.check(&path)?;
                guard.write(&path, |w| match (&attributes, format) {
                    (Some(a), PartsFormat::Obj) => write_obj_with_attributes(
                        w,
                        &part.mesh,
                        &part.face_origin,
                        &a.0,
                        &a.1,
                        None,
                    ),
                    _ => write_part(w, part, *colour, format),
                })?;
                files[i] = Some(path);
            }
            let summary = json!({
                "mesh": mesh_path.display().to_string(),
                "format": extension(format),
                "parts": parts.iter().zip(&files).map(|(p, f)| part_json(p, f.as_deref())).collect::<Vec<_>>(),
            });
            let path = dir.join(format!("{stem}.parts.json"));
            guard.check(&path)?;
            let text = serde_json::to_string_pretty(&summary)
                .runtime_err("cannot encode the parts summary")?;
            guard.write(&path, |w| w.write_all(text.as_bytes()))?;
        }
        if let Some(p) = &self.index_map {
            let map = json!({
                "mesh": mesh_path.display().to_string(),
                "faces": input.triangles.len(),
                "vertices": input.positions.len(),
                "parts": parts.iter().zip(&files).map(|(part, f)| json!({
                    "label": part.label,
                    "file": f.as_ref().map(|f| f.display().to_string()),
                    "face_origin": part.face_origin,
                    "vertex_origin": part.vertex_origin,
                })).collect::<Vec<_>>(),
            });
            let text = serde_json::to_string(&map).runtime_err("cannot encode the index map")?;
            guard.write(p, |w| w.write_all(text.as_bytes()))?;
        }
        Ok(())
    }
}

/// The texture coordinates, normals and materials of an OBJ input, with its material
/// libraries as absolute paths (the parts are written elsewhere); `None` for other formats or
/// an OBJ with none of them.
fn obj_attributes(
    mesh_path: &Path,
    input: &TriangleSoup,
) -> CmdResult<Option<(ObjAttributes, Vec<String>)>> {
    if Format::from_path(mesh_path) != Some(Format::Obj) {
        return Ok(None);
    }
    let a = read_obj_attributes_path(mesh_path)
        .map_err(|e| crate::failure::Failure::Input(e.into()))?;
    if a.is_empty() || a.corner_uv.len() != input.triangles.len() {
        return Ok(None);
    }
    let folder = mesh_path.parent().unwrap_or(Path::new("."));
    let folder = std::fs::canonicalize(folder).unwrap_or_else(|_| folder.to_path_buf());
    let libs = a
        .mtllibs
        .iter()
        .map(|l| folder.join(l).display().to_string())
        .collect();
    Ok(Some((a, libs)))
}

/// One part in the summary: label, counts, area, bounding box and file.
fn part_json(p: &Part, file: Option<&Path>) -> serde_json::Value {
    let s = p.stats();
    json!({
        "label": p.label,
        "faces": s.faces,
        "vertices": s.vertices,
        "area": s.area,
        "bbox_min": s.min,
        "bbox_max": s.max,
        "file": file.map(|f| f.display().to_string()),
    })
}

/// Writes one part: PLY with its colour and a `face_id` property (its faces' input indices),
/// the other formats as plain meshes (the index map gives their way back).
fn write_part(
    w: &mut dyn Write,
    part: &Part,
    colour: [u8; 3],
    format: PartsFormat,
) -> std::io::Result<()> {
    match format {
        PartsFormat::Obj => write_obj(w, &part.mesh),
        PartsFormat::Off => write_off(w, &part.mesh),
        PartsFormat::Stl => write_stl(w, &part.mesh),
        PartsFormat::Ply => {
            let colours = vec![colour; part.mesh.triangles.len()];
            let options = PlyOptions::default()
                .with_face_colors(&colours)
                .with_face_ids(&part.face_origin);
            write_ply(w, &part.mesh, &options)
        }
        PartsFormat::Glb => write_glb(w, std::slice::from_ref(part), &[colour]),
    }
}

fn extension(f: PartsFormat) -> &'static str {
    match f {
        PartsFormat::Obj => "obj",
        PartsFormat::Off => "off",
        PartsFormat::Ply => "ply",
        PartsFormat::Stl => "stl",
        PartsFormat::Glb => "glb",
    }
}

/// The format of the input file by its name (`.gz` looked through); OBJ when unknown.
fn format_of(path: &Path) -> PartsFormat {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let name = name.strip_suffix(".gz").unwrap_or(&name);
    if name.ends_with(".off") {
        PartsFormat::Off
    } else if name.ends_with(".ply") {
        PartsFormat::Ply
    } else {
        PartsFormat::Obj
    }
}

/// The file name without its format extensions (`cat.obj.gz` → `cat`).
fn file_stem(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mesh".into());
    let name = name.strip_suffix(".gz").unwrap_or(&name).to_string();
    match name.rsplit_once('.') {
        Some((stem, _)) if !stem.is_empty() => stem.to_string(),
        _ => name,
    }
}
