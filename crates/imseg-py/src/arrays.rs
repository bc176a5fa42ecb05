//! numpy arrays in and out.
//!
//! Inputs are any array-like (`numpy.asarray` is applied, which copies nothing for an
//! ndarray): vertices `(n, 3)` float32 or float64 (integer arrays are converted), faces
//! `(m, 3)` of any integer type, labels `(m,)` of any integer type, in C or Fortran order or
//! strided. Each is read once into the library's own layout (`[f64; 3]`, `[u32; 3]`, `u32`),
//! which is the only copy: `clean()` and the pipeline own their data. Outputs are new arrays
//! that own Rust's buffers (no copy): float64 positions, int64 faces, int32 labels.

use imseg_halfedge::{FaceId, TriangleSoup};
use numpy::ndarray::{Array1, Array2, ShapeBuilder};
use numpy::{
    Element, IntoPyArray, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `numpy.asarray(obj)`.
fn asarray<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyUntypedArray>> {
    let np = obj.py().import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj,))
        .map_err(|e| PyValueError::new_err(format!("{name} cannot be read as an array: {e}")))?;
    arr.cast_into::<PyUntypedArray>()
        .map_err(|_| PyValueError::new_err(format!("{name} is not an array")))
}

/// "float64", "int32", ... of an array.
fn dtype_name(arr: &Bound<'_, PyUntypedArray>) -> String {
    arr.dtype().to_string()
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The `(n, 3)` rows of a 2-D array of element type `T`, as `f64` triples.
fn rows_f64<T: Element + Copy + Into<f64>>(
    arr: &Bound<'_, PyUntypedArray>,
) -> PyResult<Vec<[f64; 3]>> {
    let typed = arr
        .cast::<PyArray2<T>>()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let view = typed
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("vertices cannot be read: {e}")))?;
    // `as_slice` also accepts Fortran order, whose memory is not row by row.
    if let (true, Ok(flat)) = (arr.is_c_contiguous(), view.as_slice()) {
        return Ok(flat
            .chunks_exact(3)
            .map(|r| [r[0].into(), r[1].into(), r[2].into()])
            .collect());
    }
    Ok(view
        .as_array()
        .rows()
        .into_iter()
        .map(|r| [r[0].into(), r[1].into(), r[2].into()])
        .collect())
}

/// Vertex positions from an `(n, 3)` array-like: float64 and float32 are read as they are,
/// integer types converted; anything else is a `ValueError`.
pub fn vertices(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 3]>> {
    let arr = asarray(obj, "vertices")?;
    if arr.ndim() != 2 || arr.shape()[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "vertices must be an (n, 3) array, not of shape {}",
            shape_text(arr.shape())
        )));
    }
    let dtype = arr.dtype();
    let (kind, size) = (dtype.kind(), dtype.itemsize());
    match (kind, size) {
        (b'f', 8) => rows_f64::<f64>(&arr),
        (b'f', 4) => rows_f64::<f32>(&arr),
        // Integers and other float widths: one conversion to float64 by numpy.
        (b'i' | b'u', _) | (b'f', _) => {
            let converted = arr
                .call_method1("astype", ("float64",))?
                .cast_into::<PyUntypedArray>()
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            rows_f64::<f64>(&converted)
        }
        _ => Err(PyValueError::new_err(format!(
            "vertices must be a float array (float32 or float64), not {}",
            dtype_name(&arr)
        ))),
    }
}

/// Converts integer array elements to `u32` indices, naming the first that does not fit.
trait Index: Element + Copy {
    fn index(self) -> Result<u32, i128>;
}

macro_rules! index_types {
    ($($t:ty),*) => {$(
        impl Index for $t {
            fn index(self) -> Result<u32, i128> {
                u32::try_from(self).map_err(|_| self as i128)
            }
        }
    )*};
}
index_types!(i8, i16, i32, i64, u8, u16, u32, u64);

/// The elements of an integer array of type `T`, row-major, as `u32` (or the first value
/// that is negative or too large, with its position).
fn indices<T: Index>(
    arr: &Bound<'_, PyUntypedArray>,
    name: &str,
) -> PyResult<Result<Vec<u32>, (usize, i128)>> {
    let typed = arr
        .cast::<numpy::PyArrayDyn<T>>()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let view = typed
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name} cannot be read: {e}")))?;
    let convert = |(i, x): (usize, &T)| x.index().map_err(|bad| (i, bad));
    // `as_slice` also accepts Fortran order, whose memory is not row by row; `iter` walks
    // the logical (row-major) order whatever the strides.
    Ok(match (arr.is_c_contiguous(), view.as_slice()) {
        (true, Ok(flat)) => flat.iter().enumerate().map(convert).collect(),
        _ => view.as_array().iter().enumerate().map(convert).collect(),
    })
}

/// The elements of any integer array as `u32`, or the first bad value and its position.
fn integer_elements(
    arr: &Bound<'_, PyUntypedArray>,
    name: &str,
    what: &str,
) -> PyResult<Result<Vec<u32>, (usize, i128)>> {
    let dtype = arr.dtype();
    match (dtype.kind(), dtype.itemsize()) {
        (b'i', 1) => indices::<i8>(arr, name),
        (b'i', 2) => indices::<i16>(arr, name),
        (b'i', 4) => indices::<i32>(arr, name),
        (b'i', 8) => indices::<i64>(arr, name),
        (b'u', 1) => indices::<u8>(arr, name),
        (b'u', 2) => indices::<u16>(arr, name),
        (b'u', 4) => indices::<u32>(arr, name),
        (b'u', 8) => indices::<u64>(arr, name),
        _ => Err(PyValueError::new_err(format!(
            "{name} must be an integer array of {what}, not {}",
            dtype_name(arr)
        ))),
    }
}

/// Triangles from an `(m, 3)` integer array-like, every index checked against `n_vertices`
/// (the message is the one cleaning gives for a file).
pub fn faces(obj: &Bound<'_, PyAny>, n_vertices: usize) -> PyResult<Vec<[u32; 3]>> {
    let arr = asarray(obj, "faces")?;
    if arr.ndim() != 2 || arr.shape()[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "faces must be an (m, 3) array of vertex indices (triangles), not of shape {}",
            shape_text(arr.shape())
        )));
    }
    let out_of_range = |i: usize, index: i128| {
        PyValueError::new_err(format!(
            "vertex index {index} out of range in face {} (the mesh has {n_vertices} vertices)",
            FaceId(u32::try_from(i / 3).unwrap_or(u32::MAX))
        ))
    };
    let flat = integer_elements(&arr, "faces", "vertex indices")?
        .map_err(|(i, bad)| out_of_range(i, bad))?;
    if let Some(i) = flat.iter().position(|&v| v as usize >= n_vertices) {
        return Err(out_of_range(i, i128::from(flat[i])));
    }
    Ok(flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect())
}

/// A mesh from vertex and face array-likes.
pub fn soup(
    vertices_obj: &Bound<'_, PyAny>,
    faces_obj: &Bound<'_, PyAny>,
) -> PyResult<TriangleSoup> {
    let positions = vertices(vertices_obj)?;
    let triangles = faces(faces_obj, positions.len())?;
    Ok(TriangleSoup::new(positions, triangles))
}

/// Labels from a 1-D integer array-like with one entry per face (`n_faces`).
pub fn labels(obj: &Bound<'_, PyAny>, name: &str, n_faces: usize) -> PyResult<Vec<u32>> {
    let arr = asarray(obj, name)?;
    if arr.ndim() != 1 {
        return Err(PyValueError::new_err(format!(
            "{name} must be a 1-D array of labels, one per face, not of shape {}",
            shape_text(arr.shape())
        )));
    }
    let labels = integer_elements(&arr, name, "labels")?.map_err(|(i, bad)| {
        PyValueError::new_err(format!(
            "{name}: label {bad} of face {} is not a label (labels are 0 to 2^32 - 1)",
            FaceId(u32::try_from(i).unwrap_or(u32::MAX))
        ))
    })?;
    if labels.len() != n_faces {
        return Err(PyValueError::new_err(format!(
            "{name} has {} labels, but the mesh has {n_faces} faces (one label per face is needed)",
            labels.len()
        )));
    }
    Ok(labels)
}

/// Positions as a new `(n, 3)` float64 array.
pub fn positions_array<'py>(py: Python<'py>, positions: Vec<[f64; 3]>) -> Bound<'py, PyAny> {
    let n = positions.len();
    let flat: Vec<f64> = positions.into_iter().flatten().collect();
    Array2::from_shape_vec((n, 3), flat)
        .expect("n rows of 3")
        .into_pyarray(py)
        .into_any()
}

/// Triangles as a new `(m, 3)` int64 array.
pub fn triangles_array<'py>(py: Python<'py>, triangles: &[[u32; 3]]) -> Bound<'py, PyAny> {
    let flat: Vec<i64> = triangles.iter().flatten().map(|&v| i64::from(v)).collect();
    Array2::from_shape_vec((triangles.len(), 3), flat)
        .expect("m rows of 3")
        .into_pyarray(py)
        .into_any()
}

/// Labels as a new int32 array (`None` — a vertex no face uses — as -1).
pub fn labels_array<'py>(
    py: Python<'py>,
    labels: impl Iterator<Item = Option<u32>>,
) -> Bound<'py, PyAny> {
    let v: Vec<i32> = labels
        .map(|l| l.map_or(-1, |l| i32::try_from(l).unwrap_or(i32::MAX)))
        .collect();
    Array1::from_vec(v).into_pyarray(py).into_any()
}

/// Indices as a new int64 array (`None` as -1).
pub fn index_array<'py>(
    py: Python<'py>,
    values: impl Iterator<Item = Option<u32>>,
) -> Bound<'py, PyAny> {
    let v: Vec<i64> = values.map(|x| x.map_or(-1, i64::from)).collect();
    Array1::from_vec(v).into_pyarray(py).into_any()
}

/// A float64 vector as a new array.
pub fn float_array<'py>(py: Python<'py>, values: Vec<f64>) -> Bound<'py, PyAny> {
    Array1::from_vec(values).into_pyarray(py).into_any()
}

/// A column-major `n × k` matrix as a new Fortran-ordered float64 array (no copy).
pub fn column_major_array<'py>(
    py: Python<'py>,
    n: usize,
    k: usize,
    values: Vec<f64>,
) -> Bound<'py, PyAny> {
    Array2::from_shape_vec((n, k).f(), values)
        .expect("n × k values")
        .into_pyarray(py)
        .into_any()
}
