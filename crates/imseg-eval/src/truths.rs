//! Label files (`.seg`, one label per line) read for a mesh and checked against it: a
//! prediction or a ground truth has one label per face of the mesh file as read.

use std::path::Path;

use crate::EvalError;

/// Reads the `.seg` file `path` and checks it has one label per face of the mesh `mesh_path`.
///
/// `triangles` is the mesh's triangle count as read, `file_faces` its face count in the file
/// (smaller when it has polygons); the error names both when they differ.
///
/// # Errors
/// [`EvalError::Read`] when the file cannot be read or parsed (the reader names the file and
/// line), [`EvalError::LabelCount`] when it holds another number of labels.
pub fn read_labels(
    path: &Path,
    mesh_path: &Path,
    triangles: usize,
    file_faces: usize,
) -> Result<Vec<u32>, EvalError> {
    let labels = imseg_halfedge::io::read_seg_path(path)?;
    if labels.len() != triangles {
        return Err(EvalError::LabelCount {
            path: path.to_path_buf(),
            labels: labels.len(),
            mesh: mesh_path.to_path_buf(),
            triangles,
            file_faces,
        });
    }
    Ok(labels)
}
