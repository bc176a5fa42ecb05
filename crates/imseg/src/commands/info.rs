//! `imseg info`: what the mesh is and what cleaning did to it.

use std::fmt::Write;

use imseg_halfedge::{HalfedgeMesh, geometry};
use serde::Serialize;

use crate::cli::InfoArgs;
use crate::commands::{print_json, print_text};
use crate::failure::CmdResult;
use crate::load::{Loaded, build, load};

/// Runs `imseg info`.
pub fn run(args: &InfoArgs) -> CmdResult {
    let loaded = load(&args.mesh, &args.clean)?;
    let mesh = build(&loaded)?;
    let summary = summarize(&loaded, &mesh);
    if args.json {
        print_json(&summary)?;
    } else {
        print_text(&human(&summary))?;
    }
    Ok(())
}

/// All facts as one JSON object (the human report is rendered from it, so both agree).
pub fn summarize(l: &Loaded, mesh: &HalfedgeMesh) -> serde_json::Value {
    let positions = &l.mesh.positions();
    let triangles = &l.mesh.triangles();
    let comps = mesh.components();
    let chi = mesh.euler_characteristic();
    let genus = mesh.genus();
    let loops = mesh.boundary_loops();
    let (lo, hi) = geometry::bounding_box(positions);
    // At unit scale, so that tiny and huge meshes neither underflow nor overflow; an area
    // beyond the f64 range (a mesh at 1e300) is given as its decimal logarithm.
    let (scaled_area, s) = geometry::surface_area_scaled(positions, triangles);
    let area = scaled_area / s / s;
    let area_log10 = scaled_area.log10() - 2.0 * s.log10();
    let r = &l.report;
    let report = InfoReport {
        file: l.path.display().to_string(),
        input: Counts {
            vertices: l.input_vertices,
            faces: l.input_faces,
        },
        vertices: mesh.n_vertices(),
        edges: mesh.n_edges(),
        faces: mesh.n_faces(),
        components: comps.n,
        boundary_loops: loops.len(),
        closed: mesh.is_closed(),
        euler_characteristic: chi,
        genus,
        manifold_input: r.non_manifold_edges_split == 0 && r.non_manifold_vertices_split == 0,
        bounding_box: BoundingBox { min: lo, max: hi },
        bounding_box_diagonal: geometry::bbox_diagonal(positions),
        surface_area: area,
        surface_area_log10: area_log10,
        cleaning: Cleaning {
            welded_vertices: r.welded_vertices,
            repeated_index_faces: r.repeated_index_faces,
            zero_area_faces: r.zero_area_faces,
            duplicate_faces: r.duplicate_faces,
            unreferenced_vertices: r.unreferenced_vertices,
            non_manifold_edges_split: r.non_manifold_edges_split,
            non_manifold_vertices_split: r.non_manifold_vertices_split,
            faces_flipped: r.faces_flipped,
            components_reversed: r.components_reversed,
            vertices_added: r.vertices_added,
        },
    };
    // Through a `Value`, whose keys are sorted: the field order of `--json` stays as it was.
    serde_json::to_value(report).unwrap_or_default()
}

/// `imseg info --json`.
#[derive(Serialize)]
struct InfoReport {
    file: String,
    input: Counts,
    vertices: usize,
    edges: usize,
    faces: usize,
    components: usize,
    boundary_loops: usize,
    closed: bool,
    /// Per connected component.
    euler_characteristic: Vec<i64>,
    /// Per connected component; `null` for an isolated vertex (2 − b − χ odd or negative).
    genus: Vec<Option<u32>>,
    manifold_input: bool,
    bounding_box: BoundingBox,
    bounding_box_diagonal: f64,
    surface_area: f64,
    surface_area_log10: f64,
    cleaning: Cleaning,
}

/// The mesh as read, before cleaning.
#[derive(Serialize)]
struct Counts {
    vertices: usize,
    faces: usize,
}

#[derive(Serialize)]
struct BoundingBox {
    min: [f64; 3],
    max: [f64; 3],
}

/// What cleaning repaired (the fields of [`imseg_halfedge::CleanReport`] a user acts on).
#[derive(Serialize)]
struct Cleaning {
    welded_vertices: usize,
    repeated_index_faces: usize,
    zero_area_faces: usize,
    duplicate_faces: usize,
    unreferenced_vertices: usize,
    non_manifold_edges_split: usize,
    non_manifold_vertices_split: usize,
    faces_flipped: usize,
    components_reversed: usize,
    vertices_added: usize,
}

fn human(s: &serde_json::Value) -> String {
    let mut out = String::new();
    let g = |k: &str| s[k].to_string();
    let _ = writeln!(out, "{}", s["file"].as_str().unwrap_or(""));
    let _ = writeln!(
        out,
        "  vertices {}  edges {}  faces {}   (read: {} vertices, {} faces)",
        g("vertices"),
        g("edges"),
        g("faces"),
        s["input"]["vertices"],
        s["input"]["faces"]
    );
    let _ = writeln!(
        out,
        "  components {}  boundary loops {}  closed {}  genus per component {}  χ {}",
        g("components"),
        g("boundary_loops"),
        g("closed"),
        g("genus"),
        g("euler_characteristic")
    );
    // Beyond f64 (JSON null) or subnormal (digits lost): from the logarithm.
    let area = match (s["surface_area"].as_f64(), s["surface_area_log10"].as_f64()) {
        (Some(a), _) if a.is_normal() || a == 0.0 => format!("{a:.6e}"),
        (_, Some(l)) if l.is_finite() => format!(
            "{:.6}e{} (outside the normal f64 range)",
            10f64.powf(l - l.floor()),
            l.floor()
        ),
        _ => "NaN".into(),
    };
    let _ = writeln!(
        out,
        "  manifold as read {}  surface area {area}  bbox diagonal {:.6e}",
        g("manifold_input"),
        s["bounding_box_diagonal"].as_f64().unwrap_or(f64::NAN)
    );
    let _ = writeln!(
        out,
        "  bounding box {} .. {}",
        s["bounding_box"]["min"], s["bounding_box"]["max"]
    );
    let repairs: Vec<String> = s["cleaning"]
        .as_object()
        .map(|m| {
            m.iter()
                .filter(|(_, v)| v.as_u64().unwrap_or(0) > 0)
                .map(|(k, v)| format!("{} {}", k.replace('_', " "), v))
                .collect()
        })
        .unwrap_or_default();
    if repairs.is_empty() {
        let _ = writeln!(out, "  cleaning: nothing to repair");
    } else {
        let _ = writeln!(out, "  cleaning: {}", repairs.join(", "));
    }
    out
}
