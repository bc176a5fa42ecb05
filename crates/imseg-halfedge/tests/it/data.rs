//! Every mesh of `../shared/data` cleans, builds and validates, with the vertex and face counts,
//! closedness and genus that `SOURCES.md` lists (statistics computed independently when the
//! data was collected). Skips with a message when the data folder is absent.

use imseg_halfedge::{CleanConfig, HalfedgeMesh, clean, io};
use std::path::{Path, PathBuf};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data");

/// One row of a statistics table in SOURCES.md.
#[derive(Debug)]
struct Row {
    path: PathBuf,
    vertices: usize,
    faces: usize,
    closed: bool,
    manifold: bool,
    genus: Option<u32>,
    notes: String,
}

fn rows(data: &Path) -> Vec<Row> {
    let text = std::fs::read_to_string(data.join("SOURCES.md")).expect("SOURCES.md");
    let mut rows = Vec::new();
    for line in text.lines() {
        let cols: Vec<&str> = line.split('|').map(str::trim).collect();
        if cols.len() < 8 {
            continue;
        }
        let file = cols[1];
        // PSB rows carry a category column before the counts.
        let (k, notes) = if file.starts_with("psb_dev/") {
            (3, String::new())
        } else if file.starts_with("./") {
            (2, cols[7].to_string())
        } else {
            continue;
        };
        let number = |s: &str| {
            s.split_whitespace()
                .next()
                .unwrap()
                .parse::<usize>()
                .unwrap()
        };
        rows.push(Row {
            path: data.join(file.trim_start_matches("./")),
            vertices: number(cols[k]),
            faces: number(cols[k + 1]),
            closed: cols[k + 2] == "yes",
            manifold: cols[k + 3] == "yes",
            genus: cols[k + 4].parse().ok(),
            notes,
        });
    }
    rows
}

#[test]
#[ignore = "needs ../shared/data (run with --include-ignored)"]
fn shared_meshes_match_their_statistics() {
    let data = Path::new(DATA);
    if !data.join("SOURCES.md").exists() {
        eprintln!("skipping: {} not found", data.display());
        return;
    }
    let rows = rows(data);
    assert!(rows.len() > 80, "parsed only {} rows", rows.len());
    let mut checked = 0;
    for row in &rows {
        let name = row.path.to_string_lossy();
        // Pose families share one face list; one pose per family says all about connectivity.
        if name.contains("-poses/") && !name.contains("-reference") {
            continue;
        }
        let soup = io::read_path(&row.path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(soup.n_vertices(), row.vertices, "{name}");
        assert_eq!(soup.n_faces(), row.faces, "{name}");
        let cleaned =
            clean(&soup, &CleanConfig::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = &cleaned.report;
        let mesh =
            HalfedgeMesh::from_triangles(cleaned.mesh.n_vertices(), cleaned.mesh.triangles())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
        mesh.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(mesh.genus().iter().all(Option::is_some), "{name}");

        if row.manifold {
            assert_eq!(
                r.non_manifold_edges_split + r.non_manifold_vertices_split,
                0,
                "{name}"
            );
            assert_eq!(r.degenerate_faces + r.duplicate_faces, 0, "{name}");
            assert_eq!(mesh.n_faces(), row.faces, "{name}");
        }
        if let Some(unreferenced) = row
            .notes
            .split("; ")
            .find_map(|n| n.strip_suffix(" unreferenced vertices"))
        {
            assert_eq!(
                r.unreferenced_vertices,
                unreferenced.parse::<usize>().unwrap(),
                "{name}"
            );
        }
        if row.notes.contains("oriented inward") {
            assert_eq!(r.components_reversed, 1, "{name}");
            assert_eq!(r.faces_flipped, row.faces, "{name}");
        }
        if row.closed {
            assert!(mesh.is_closed(), "{name}");
            assert_eq!(mesh.components().n, 1, "{name}");
            if row.manifold && !row.notes.contains("oriented inward") {
                assert!(r.is_clean(), "{name}: {r:?}");
            }
        }
        if let Some(g) = row.genus {
            assert_eq!(mesh.genus(), vec![Some(g)], "{name}");
        }
        if let Some(edges) = row
            .notes
            .split("; ")
            .find_map(|n| n.strip_suffix(" boundary edges"))
        {
            if row.manifold {
                let n: usize = mesh.boundary_loops().iter().map(Vec::len).sum();
                assert_eq!(n, edges.parse::<usize>().unwrap(), "{name}");
            }
        }
        if name.contains("camel") {
            // 14 duplicated triangles (SOURCES.md); the remaining non-manifold edges and
            // vertices are split.
            assert_eq!(r.duplicate_faces, 14, "{name}");
            assert!(r.non_manifold_edges_split > 0 && r.non_manifold_vertices_split > 0);
        }
        checked += 1;
    }
    eprintln!("checked {checked} meshes");
}
