//! Reading and cleaning a mesh, and building its halfedge connectivity where a command needs
//! it, with the file named in every error.

use std::path::{Path, PathBuf};

use imseg_halfedge::io::Format;
use imseg_halfedge::{
    CleanConfig, CleanReport, HalfedgeMesh, ManifoldMesh, NonManifoldPolicy, TriangleSoup,
};

use crate::cli::CleanArgs;
use crate::failure::{Classify, CmdResult, Failure, input};

/// A mesh ready for the pipeline: the validated mesh and what cleaning did (including the maps
/// back to the file's numbering). The halfedge connectivity is [`build`] on demand; the
/// pipeline uses the mesh's own lazily built topology.
#[derive(Debug)]
pub struct Loaded {
    /// The file it came from.
    pub path: PathBuf,
    /// Vertex count as read from the file.
    pub input_vertices: usize,
    /// Face count as read (after triangulation of polygons).
    pub input_faces: usize,
    /// Face count in the file (polygons counted once, before triangulation).
    pub file_faces: usize,
    /// The triangles as read, for carrying per-face results back to the file's numbering.
    pub input: TriangleSoup,
    /// The clean mesh.
    pub mesh: ManifoldMesh,
    /// Repairs and index maps.
    pub report: CleanReport,
}

/// The cleaning configuration the flags ask for.
pub fn clean_config(args: &CleanArgs) -> CleanConfig {
    let mut config = CleanConfig::default();
    config.weld_exact = args.weld;
    config.non_manifold = if args.reject_non_manifold {
        NonManifoldPolicy::Reject
    } else {
        NonManifoldPolicy::Split
    };
    config
}

/// Reads and cleans `path`. Every failure is an input error naming the file.
pub fn load(path: &Path, args: &CleanArgs) -> CmdResult<Loaded> {
    let shown = path.display();
    let format = args.format;
    let file = if path == Path::new("-") {
        let Some(format) = format else {
            return Err(input(
                "reading the mesh from standard input (`-`) needs --format obj, off, ply or stl",
            ));
        };
        let stdin = std::io::BufReader::with_capacity(1 << 16, std::io::stdin());
        imseg_halfedge::io::read_stream(stdin, format)
            .map_err(|e| Failure::Input(e.in_file(Path::new("<standard input>")).into()))?
    } else {
        // Reader errors already start with the path.
        imseg_halfedge::io::read_path_as(path, format).map_err(|e| Failure::Input(e.into()))?
    };
    let file_faces = file.faces;
    let soup = file.soup;
    if soup.n_faces() == 0 {
        return Err(input(format!("{shown}: the file holds no faces")));
    }
    let (input_vertices, input_faces) = (soup.n_vertices(), soup.n_faces());
    let mut config = clean_config(args);
    // STL shares no vertices: without welding every triangle would be a mesh of its own.
    if format.or_else(|| Format::from_path(path)) == Some(Format::Stl) {
        config.weld_exact = true;
    }
    let cleaned = imseg_halfedge::clean(&soup, &config)
        .input_err(format!("{shown}: cannot make a valid mesh"))?;
    Ok(Loaded {
        path: path.to_path_buf(),
        input_vertices,
        input_faces,
        file_faces,
        input: soup,
        mesh: cleaned.mesh,
        report: cleaned.report,
    })
}

/// The halfedge connectivity of the clean mesh. Cleaning (always with orientation repair here)
/// promises a mesh that builds, so a failure is reported as an input error, not a panic.
pub fn build(loaded: &Loaded) -> CmdResult<HalfedgeMesh> {
    loaded.mesh.halfedge().input_err(format!(
        "{}: cannot build the halfedge mesh",
        loaded.path.display()
    ))
}
