//! The segmentation as files people use: one mesh per segment, one OBJ with a group per
//! segment, one GLB with a node per segment, one label per vertex, and the index maps back to
//! the input's faces and vertices. Every file goes through the command's [`Guard`], so all of
//! them appear or none.

use std::io::Write;
use std::path::{Path, PathBuf};

use imseg_halfedge::TriangleSoup;
use imseg_halfedge::io::{
    CornerData, Format, NO_INDEX, ObjAttributes, PlyAttributes, PlyOptions,
    read_obj_attributes_path, read_ply_attributes_path, write_glb, write_obj, write_obj_groups,
    write_obj_with_attributes, write_off, write_ply, write_stl,
};
use imseg_halfedge::parts::{Part, split_parts, vertex_labels};
use imseg_render::label_colors;
use serde::Serialize;

use crate::cli::PartsFormat;
use crate::failure::{Classify, CmdResult, input};
use crate::output::Guard;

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
    /// `mesh_path` gives the parts' file names and the default format. Returns the index map
    /// (per part its file and the input face and vertex of each of its faces and vertices) for
    /// the command's `--json` report, when any per-part output was asked for.
    pub fn write(
        &self,
        guard: &Guard,
        mesh_path: &Path,
        input: &TriangleSoup,
        labels: &[u32],
    ) -> CmdResult<Option<serde_json::Value>> {
        if !self.any() {
            return Ok(None);
        }
        let parts = split_parts(input, labels)
            .ok_or_else(|| crate::failure::input("the labels do not match the mesh's faces"))?;
        let colours = label_colors(&parts.iter().map(|p| p.label).collect::<Vec<_>>());
        let ply = ply_attributes(mesh_path, input)?;
        // Per-vertex PLY attributes become per-corner OBJ ones (each corner its vertex's).
        let attributes = match &ply {
            Some(p) => Some((corner_attributes(p, input), Vec::new())),
            None => obj_attributes(mesh_path, input)?,
        };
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
            let corners: Vec<CornerData> = parts
                .iter()
                .map(|p| corner_data(p, attributes.as_ref().map(|a| &a.0), ply.as_ref()))
                .collect();
            guard.write(p, |w| write_glb(w, &parts, &colours, Some(&corners)))?;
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
                    // PLY holds texture coordinates per vertex: split the vertices where the
                    // corners' values differ.
                    (Some(a), PartsFormat::Ply) if ply.is_none() => {
                        write_ply_split(w, part, *colour, &a.0)
                    }
                    (_, PartsFormat::Glb) => {
                        let c = corner_data(part, attributes.as_ref().map(|a| &a.0), ply.as_ref());
                        write_glb(w, std::slice::from_ref(part), &[*colour], Some(&[c]))
                    }
                    _ => write_part(w, part, *colour, format, ply.as_ref()),
                })?;
                files[i] = Some(path);
            }
            let summary = PartsSummary {
                mesh: mesh_path.display().to_string(),
                format: extension(format),
                attributes: CarriedAttributes {
                    texture_coordinates: attributes.as_ref().is_some_and(|a| !a.0.uvs.is_empty()),
                    normals: attributes.as_ref().is_some_and(|a| !a.0.normals.is_empty()),
                    materials: attributes
                        .as_ref()
                        .map_or(Vec::new(), |a| a.0.materials.clone()),
                    material_libraries: attributes.as_ref().map_or(Vec::new(), |a| a.1.clone()),
                    vertex_colors: ply.as_ref().is_some_and(|p| p.colors.is_some()),
                    from: "the mesh as read (cleaning and welding do not touch them)",
                },
                parts: parts
                    .iter()
                    .zip(&files)
                    .map(|(p, f)| PartEntry::new(p, f.as_deref()))
                    .collect(),
            };
            let path = dir.join(format!("{stem}.parts.json"));
            guard.check(&path)?;
            let text = serde_json::to_value(&summary)
                .and_then(|v| serde_json::to_string_pretty(&v))
                .runtime_err("cannot encode the parts summary")?;
            guard.write(&path, |w| w.write_all(text.as_bytes()))?;
        }
        let map = IndexMap {
            mesh: mesh_path.display().to_string(),
            faces: input.triangles.len(),
            vertices: input.positions.len(),
            parts: parts
                .iter()
                .zip(&files)
                .map(|(part, f)| PartOrigin {
                    label: part.label,
                    file: f.as_ref().map(|f| f.display().to_string()),
                    face_origin: &part.face_origin,
                    vertex_origin: &part.vertex_origin,
                })
                .collect(),
        };
        // Through a `Value`, whose keys are sorted: the files' bytes stay as they were.
        let map = serde_json::to_value(&map).runtime_err("cannot encode the index map")?;
        if let Some(p) = &self.index_map {
            let text = serde_json::to_string(&map).runtime_err("cannot encode the index map")?;
            guard.write(p, |w| w.write_all(text.as_bytes()))?;
        }
        Ok(Some(map))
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

/// The input's attributes on the corners of a part, for the GLB (a corner without a value in
/// a table that has some gets zeros: glTF wants every vertex to have every attribute).
fn corner_data(part: &Part, a: Option<&ObjAttributes>, ply: Option<&PlyAttributes>) -> CornerData {
    let uvs = a.and_then(|a| per_corner(part, &a.corner_uv, &a.uvs));
    let normals = a.and_then(|a| per_corner(part, &a.corner_normal, &a.normals));
    let colors = ply.and_then(|p| p.colors.as_ref()).map(|c| {
        part.mesh
            .triangles
            .iter()
            .flat_map(|t| t.map(|v| c[part.vertex_origin[v as usize] as usize]))
            .collect()
    });
    CornerData {
        uvs,
        normals,
        colors,
    }
}

/// The values of `table` (indices into `values`, per input corner) on the part's corners, as
/// `f32`; `None` when there are no values.
fn per_corner<const N: usize>(
    part: &Part,
    table: &[[u32; 3]],
    values: &[[f64; N]],
) -> Option<Vec<[f32; N]>> {
    (!values.is_empty()).then(|| {
        part.face_origin
            .iter()
            .flat_map(|&f| table[f as usize])
            .map(|i| {
                values
                    .get(i as usize)
                    .map_or([0.0; N], |v| v.map(|x| x as f32))
            })
            .collect()
    })
}

/// The values of the part's vertices, by their input index.
fn pick<T: Copy>(values: &Option<Vec<T>>, origin: &[u32]) -> Option<Vec<T>> {
    values
        .as_ref()
        .map(|v| origin.iter().map(|&o| v[o as usize]).collect())
}

/// The per-vertex attributes of a PLY input, or `None` for other formats or a PLY without any.
fn ply_attributes(mesh_path: &Path, input: &TriangleSoup) -> CmdResult<Option<PlyAttributes>> {
    if Format::from_path(mesh_path) != Some(Format::Ply) {
        return Ok(None);
    }
    let a = read_ply_attributes_path(mesh_path)
        .map_err(|e| crate::failure::Failure::Input(e.into()))?;
    let fits = |n: Option<usize>| n.is_none_or(|n| n == input.positions.len());
    if a.is_empty()
        || !fits(a.colors.as_ref().map(Vec::len))
        || !fits(a.normals.as_ref().map(Vec::len))
        || !fits(a.uvs.as_ref().map(Vec::len))
    {
        return Ok(None);
    }
    Ok(Some(a))
}

/// PLY's per-vertex normals and texture coordinates as OBJ's per-corner tables (a corner takes
/// its vertex's values; colours have no OBJ form).
fn corner_attributes(a: &PlyAttributes, input: &TriangleSoup) -> ObjAttributes {
    let corners = |present: bool| -> Vec<[u32; 3]> {
        input
            .triangles
            .iter()
            .map(|t| if present { *t } else { [NO_INDEX; 3] })
            .collect()
    };
    ObjAttributes {
        uvs: a.uvs.clone().unwrap_or_default(),
        normals: a.normals.clone().unwrap_or_default(),
        corner_uv: corners(a.uvs.is_some()),
        corner_normal: corners(a.normals.is_some()),
        materials: Vec::new(),
        face_material: vec![NO_INDEX; input.triangles.len()],
        mtllibs: Vec::new(),
    }
}

/// `<stem>.parts.json`: the parts' files and what they carry of the input.
#[derive(Serialize)]
struct PartsSummary {
    mesh: String,
    format: &'static str,
    attributes: CarriedAttributes,
    parts: Vec<PartEntry>,
}

/// What the parts carry of the input besides positions. They are cut from the mesh as read,
/// so cleaning and welding (which only the solve sees) change none of it.
#[derive(Serialize)]
struct CarriedAttributes {
    texture_coordinates: bool,
    normals: bool,
    materials: Vec<String>,
    material_libraries: Vec<String>,
    vertex_colors: bool,
    from: &'static str,
}

/// One part in the summary: label, counts, area, bounding box and file.
#[derive(Serialize)]
struct PartEntry {
    label: u32,
    faces: usize,
    vertices: usize,
    area: f64,
    bbox_min: [f64; 3],
    bbox_max: [f64; 3],
    file: Option<String>,
}

impl PartEntry {
    fn new(p: &Part, file: Option<&Path>) -> Self {
        let s = p.stats();
        PartEntry {
            label: p.label,
            faces: s.faces,
            vertices: s.vertices,
            area: s.area,
            bbox_min: s.min,
            bbox_max: s.max,
            file: file.map(|f| f.display().to_string()),
        }
    }
}

/// `--index-map` (and `index_map` in `--json`): the way back from every part to the input.
#[derive(Serialize)]
struct IndexMap<'a> {
    mesh: String,
    faces: usize,
    vertices: usize,
    parts: Vec<PartOrigin<'a>>,
}

/// A part's file and the input face and vertex of each of its faces and vertices.
#[derive(Serialize)]
struct PartOrigin<'a> {
    label: u32,
    file: Option<String>,
    face_origin: &'a [u32],
    vertex_origin: &'a [u32],
}

/// Writes one part: PLY with its colour, a `face_id` property (its faces' input indices) and
/// the input's per-vertex colours, normals and texture coordinates when it is a PLY that has
/// them; the other formats as plain meshes (the index map gives their way back).
fn write_part(
    w: &mut dyn Write,
    part: &Part,
    colour: [u8; 3],
    format: PartsFormat,
    ply: Option<&PlyAttributes>,
) -> std::io::Result<()> {
    match format {
        PartsFormat::Obj => write_obj(w, &part.mesh),
        PartsFormat::Off => write_off(w, &part.mesh),
        PartsFormat::Stl => write_stl(w, &part.mesh),
        PartsFormat::Ply => {
            let colours = vec![colour; part.mesh.triangles.len()];
            let (vc, vn, vt) = match ply {
                Some(a) => (
                    pick(&a.colors, &part.vertex_origin),
                    pick(&a.normals, &part.vertex_origin),
                    pick(&a.uvs, &part.vertex_origin),
                ),
                None => (None, None, None),
            };
            let mut options = PlyOptions::default()
                .with_face_colors(&colours)
                .with_face_ids(&part.face_origin);
            if let Some(c) = &vc {
                options = options.with_vertex_colors(c);
            }
            if let Some(n) = &vn {
                options = options.with_vertex_normals(n);
            }
            if let Some(t) = &vt {
                options = options.with_vertex_uvs(t);
            }
            write_ply(w, &part.mesh, &options)
        }
        PartsFormat::Glb => write_glb(w, std::slice::from_ref(part), &[colour], None),
    }
}

/// A part as PLY with an OBJ input's per-corner texture coordinates and normals: one PLY vertex
/// per distinct (vertex, `vt`, `vn`) of the part's corners, so seams stay seams, each with an
/// `int vertex_id` naming its vertex in the input.
fn write_ply_split(
    w: &mut dyn Write,
    part: &Part,
    colour: [u8; 3],
    a: &ObjAttributes,
) -> std::io::Result<()> {
    let mut index: std::collections::BTreeMap<(u32, u32, u32), u32> = Default::default();
    let (mut positions, mut ids, mut uvs, mut normals) = (vec![], vec![], vec![], vec![]);
    let mut triangles = Vec::with_capacity(part.mesh.triangles.len());
    for (t, &f) in part.mesh.triangles.iter().zip(&part.face_origin) {
        let mut tri = [0u32; 3];
        for c in 0..3 {
            let (uv, n) = (a.corner_uv[f as usize][c], a.corner_normal[f as usize][c]);
            let key = (t[c], uv, n);
            let next = positions.len() as u32;
            let v = *index.entry(key).or_insert_with(|| {
                positions.push(part.mesh.positions[t[c] as usize]);
                ids.push(part.vertex_origin[t[c] as usize]);
                uvs.push(a.uvs.get(uv as usize).copied().unwrap_or([0.0; 2]));
                normals.push(a.normals.get(n as usize).copied().unwrap_or([0.0; 3]));
                next
            });
            tri[c] = v;
        }
        triangles.push(tri);
    }
    let mesh = TriangleSoup::new(positions, triangles);
    let colours = vec![colour; mesh.triangles.len()];
    let mut options = PlyOptions::default()
        .with_face_colors(&colours)
        .with_face_ids(&part.face_origin)
        .with_vertex_ids(&ids);
    if !a.uvs.is_empty() {
        options = options.with_vertex_uvs(&uvs);
    }
    if !a.normals.is_empty() {
        options = options.with_vertex_normals(&normals);
    }
    write_ply(w, &mesh, &options)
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
    match Format::from_path(path) {
        Some(Format::Off) => PartsFormat::Off,
        Some(Format::Ply) => PartsFormat::Ply,
        Some(Format::Stl) => PartsFormat::Stl,
        Some(Format::Obj) | None => PartsFormat::Obj,
    }
}

/// The file name without its format extensions (`cat.obj.gz` → `cat`).
pub(crate) fn file_stem(path: &Path) -> String {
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
