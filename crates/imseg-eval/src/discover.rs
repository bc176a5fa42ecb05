//! The models of a folder and their ground truths ([`discover()`]).

use std::path::{Path, PathBuf};

use imseg_halfedge::io::Format;

use crate::EvalError;
use crate::category::{OTHER, category_of};
use crate::natural::natural_key;

/// A model of a batch: a mesh file and its ground truths.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Model {
    /// The file name without `.gz` and the format extension; the stem of its outputs.
    pub name: String,
    /// The mesh file.
    pub path: PathBuf,
    /// Ground-truth `.seg` files in natural order (empty without truth).
    pub truths: Vec<PathBuf>,
    /// The PSB category from the id in the PSB layout ([`crate::category_of`]), otherwise
    /// [`crate::OTHER`].
    pub category: &'static str,
}

/// The models of `dir` in natural order of their names, with their ground truths.
///
/// The Princeton Segmentation Benchmark layout (`DIR/off/<id>.off`, ground truths
/// `DIR/seg/<id>/*.seg`, Chen, Golovinskiy, Funkhouser 2009) is used when `DIR/off` is a
/// folder; otherwise every mesh file (`.obj`, `.off`, `.ply`, `.stl`, optionally `.gz`)
/// directly in `DIR` is a model, with ground truths in `DIR/seg/<name>/*.seg` (or `.seg.gz`)
/// when that folder exists. A model's name is its file name without the extensions
/// ([`model_name`]); names and truths are sorted in natural order ([`crate::natural_key`]:
/// PSB ids numerically), so the list, and with it every [`crate::Shard`], depends on the file
/// names only.
///
/// # Errors
/// [`EvalError::NotAFolder`], [`EvalError::ListFolder`] (a folder that cannot be listed),
/// [`EvalError::SameName`] (two files that would write the same outputs, `a.off` and
/// `a.obj`), [`EvalError::NoMeshes`].
pub fn discover(dir: &Path) -> Result<Vec<Model>, EvalError> {
    if !dir.is_dir() {
        return Err(EvalError::NotAFolder {
            path: dir.to_path_buf(),
        });
    }
    let psb = dir.join("off").is_dir();
    let mesh_dir = if psb {
        dir.join("off")
    } else {
        dir.to_path_buf()
    };
    let is_mesh = |p: &Path| Format::from_path(p).is_some();
    let files = sorted_entries(&mesh_dir, is_mesh)?;
    let mut models: Vec<Model> = Vec::with_capacity(files.len());
    for path in files {
        let name = model_name(&path);
        let truth_dir = dir.join("seg").join(&name);
        let truths = if truth_dir.is_dir() {
            sorted_entries(&truth_dir, |p| {
                let n = p
                    .file_name()
                    .map(|n| n.to_string_lossy().to_ascii_lowercase())
                    .unwrap_or_default();
                n.ends_with(".seg") || n.ends_with(".seg.gz")
            })?
        } else {
            Vec::new()
        };
        let category = match name.parse::<u32>() {
            Ok(id) if psb => category_of(id),
            _ => OTHER,
        };
        models.push(Model {
            name,
            path,
            truths,
            category,
        });
    }
    models.sort_by_cached_key(|m| natural_key(&m.name));
    for w in models.windows(2) {
        if w[0].name == w[1].name {
            return Err(EvalError::SameName {
                first: w[0].path.clone(),
                second: w[1].path.clone(),
                name: w[0].name.clone(),
            });
        }
    }
    if models.is_empty() {
        return Err(EvalError::NoMeshes { dir: mesh_dir });
    }
    Ok(models)
}

/// A model's name: the file name of `path` without `.gz` and the format extension
/// (`horse-01.obj.gz` → `horse-01`).
#[must_use]
pub fn model_name(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let lower = name.to_ascii_lowercase();
    let base = if lower.ends_with(".gz") {
        &name[..name.len() - 3]
    } else {
        name.as_str()
    };
    base.rsplit_once('.')
        .map_or(base, |(stem, _)| stem)
        .to_string()
}

/// The files of a folder that `keep` accepts, sorted by natural order of their names.
fn sorted_entries(dir: &Path, keep: impl Fn(&Path) -> bool) -> Result<Vec<PathBuf>, EvalError> {
    let list_error = |source| EvalError::ListFolder {
        dir: dir.to_path_buf(),
        source,
    };
    let entries = std::fs::read_dir(dir).map_err(list_error)?;
    let mut out = Vec::new();
    for entry in entries {
        let path = entry.map_err(list_error)?.path();
        if path.is_file() && keep(&path) {
            out.push(path);
        }
    }
    out.sort_by_cached_key(|p| {
        natural_key(
            &p.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
        )
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_names_drop_format_and_gz() {
        assert_eq!(model_name(Path::new("d/12.off")), "12");
        assert_eq!(model_name(Path::new("d/horse-01.obj.gz")), "horse-01");
        assert_eq!(model_name(Path::new("d/a.b.PLY")), "a.b");
    }
}
