//! Reading, cleaning and building a mesh, with the file named in every error.

use std::path::{Path, PathBuf};

use imseg_halfedge::{CleanConfig, CleanReport, HalfedgeMesh, NonManifoldPolicy, TriangleSoup};

use crate::cli::CleanArgs;
use crate::failure::{Classify, CmdResult, Failure, input};

/// A mesh ready for the pipeline: the clean soup, its halfedge connectivity and what cleaning
/// did (including the maps back to the file's numbering).
#[derive(Debug)]
pub struct Loaded {
    /// The file it came from.
    pub path: PathBuf,
    /// Vertex count as read from the file.
    pub input_vertices: usize,
    /// Face count as read (after triangulation of polygons).
    pub input_faces: usize,
    /// The triangles as read, for carrying per-face results back to the file's numbering.
    pub input: TriangleSoup,
    /// Clean positions and triangles.
    pub soup: TriangleSoup,
    /// Repairs and index maps.
    pub report: CleanReport,
    /// Connectivity of `soup`.
    pub mesh: HalfedgeMesh,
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

/// Reads `path`, cleans and builds it. Every failure is an input error naming the file.
pub fn load(path: &Path, args: &CleanArgs) -> CmdResult<Loaded> {
    load_and(path, args, |_| Ok(())).map(|(loaded, ())| loaded)
}

/// [`load`], with `work` run on the clean soup while the halfedge mesh is built on another
/// core (the build only validates what cleaning guarantees, so the work need not wait for it).
/// A failed build is reported before anything `work` returns: it is the input's fault.
pub fn load_and<R: Send>(
    path: &Path,
    args: &CleanArgs,
    work: impl FnOnce(&TriangleSoup) -> CmdResult<R> + Send,
) -> CmdResult<(Loaded, R)> {
    let shown = path.display();
    // Reader errors already start with the path.
    let soup = imseg_halfedge::io::read_path(path).map_err(|e| Failure::Input(e.into()))?;
    if soup.n_faces() == 0 {
        return Err(input(format!("{shown}: the file holds no faces")));
    }
    let (input_vertices, input_faces) = (soup.n_vertices(), soup.n_faces());
    let cleaned = imseg_halfedge::clean(&soup, &clean_config(args))
        .input_err(format!("{shown}: cannot make a valid mesh"))?;
    let clean_soup = &cleaned.soup;
    let (mesh, result) = rayon::join(
        || HalfedgeMesh::from_triangles(clean_soup.n_vertices(), &clean_soup.triangles),
        || work(clean_soup),
    );
    let mesh = mesh.input_err(format!("{shown}: cannot build the halfedge mesh"))?;
    let result = result?;
    Ok((
        Loaded {
            path: path.to_path_buf(),
            input_vertices,
            input_faces,
            input: soup,
            soup: cleaned.soup,
            report: cleaned.report,
            mesh,
        },
        result,
    ))
}
