//! Conversions between Python objects and the library's types: array-likes in, NumPy arrays
//! and plain Python values out.

use cloudcurve::{Point, Real};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyString, PyTuple};
use serde_json::Value;

/// `obj` as a C-contiguous `float64` NumPy array: anything `numpy.asarray` accepts (lists,
/// integer arrays, Fortran-ordered or strided arrays, scalars), copied only when needed.
///
/// # Errors
/// The conversion's `TypeError` or `ValueError`, re-raised as the same type with a message
/// that names `what`.
pub fn float_array<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    kwargs.set_item("order", "C")?;
    let arr = np
        .call_method("asarray", (obj,), Some(&kwargs))
        .map_err(|e| {
            let message = format!(
                "{what} must be numbers convertible to float64: {}",
                e.value(py)
            );
            let wrapped = if e.is_instance_of::<PyTypeError>(py) {
                PyTypeError::new_err(message)
            } else {
                PyValueError::new_err(message)
            };
            wrapped.set_cause(py, Some(e));
            wrapped
        })?;
    Ok(arr.cast_into::<PyArrayDyn<f64>>()?)
}

/// The values of a C-contiguous array, copied.
pub fn values(arr: &Bound<'_, PyArrayDyn<f64>>) -> PyResult<Vec<f64>> {
    let ro = arr
        .try_readonly()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(ro
        .as_slice()
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .to_vec())
}

/// A point cloud of either dimension.
pub enum Cloud {
    /// Planar points.
    D2(Vec<Point<2>>),
    /// Space points.
    D3(Vec<Point<3>>),
}

/// Points from consecutive runs of `D` coordinates.
pub fn chunk_points<const D: usize>(flat: &[f64]) -> Vec<Point<D>> {
    flat.chunks_exact(D)
        .map(|c| std::array::from_fn(|k| c[k]))
        .collect()
}

/// A shape as Python prints it: `(5, 4)`, `(7,)`, `()`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `obj` as the flat values of an `(N, D)` array with `D` one of `dims`, and that `D`.
///
/// NaN and infinite coordinates pass through: the library refuses them with the index of the
/// point (the same message as the command line).
///
/// # Errors
/// `ValueError` naming `what` for any other shape.
fn rows(obj: &Bound<'_, PyAny>, what: &str, dims: &[usize]) -> PyResult<(Vec<f64>, usize)> {
    let arr = float_array(obj, what)?;
    let shape = arr.shape().to_vec();
    if shape.len() != 2 || !dims.contains(&shape[1]) {
        let expected = dims
            .iter()
            .map(|d| format!("(N, {d})"))
            .collect::<Vec<_>>()
            .join(" or ");
        return Err(PyValueError::new_err(format!(
            "{what} must be an array of shape {expected}, got {}-dimensional shape {}",
            shape.len(),
            shape_text(&shape)
        )));
    }
    Ok((values(&arr)?, shape[1]))
}

/// `obj` as an `(N, 2)` or `(N, 3)` cloud. Non-finite coordinates pass through (the library
/// refuses them, naming the point).
///
/// # Errors
/// `ValueError` naming `what` for any other shape.
pub fn cloud(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Cloud> {
    let (flat, d) = rows(obj, what, &[2, 3])?;
    Ok(if d == 2 {
        Cloud::D2(chunk_points(&flat))
    } else {
        Cloud::D3(chunk_points(&flat))
    })
}

/// `obj` as an `(N, 3)` cloud, as [`cloud`] checks it.
///
/// # Errors
/// `ValueError` naming `what` for any other shape.
pub fn cloud3(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Point<3>>> {
    let (flat, _) = rows(obj, what, &[3])?;
    Ok(chunk_points(&flat))
}

/// Points as an `(N, D)` float64 array.
pub fn points_array<'py, const D: usize>(
    py: Python<'py>,
    pts: &[Point<D>],
) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = pts.iter().flatten().copied().collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([pts.len(), D])?
        .into_any())
}

/// Values as a 1-D float64 array.
pub fn reals_array<'py>(py: Python<'py>, v: &[Real]) -> Bound<'py, PyAny> {
    PyArray1::from_slice(py, v).into_any()
}

/// Values as an array of the given shape (`shape`'s product must be `flat.len()`).
pub fn shaped_array<'py>(
    py: Python<'py>,
    flat: Vec<f64>,
    shape: Vec<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, flat).reshape(shape)?.into_any())
}

/// Indices as a 1-D int64 array (NumPy's default integer: safe to subtract and index with).
pub fn index_array<'py>(py: Python<'py>, v: impl Iterator<Item = u32>) -> Bound<'py, PyAny> {
    PyArray1::from_vec(py, v.map(i64::from).collect()).into_any()
}

/// A JSON value as plain Python objects: `dict` (key order kept), `list`, `str`, `int`,
/// `float`, `bool` and `None`.
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(json_to_py(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(m) => {
            let dict = PyDict::new(py);
            for (k, x) in m {
                dict.set_item(k, json_to_py(py, x)?)?;
            }
            dict.into_any()
        }
    })
}

/// A triangle mesh as the tuple ``(vertices (V, 3) float64, faces (F, 3) int64)``.
pub fn mesh_tuple<'py>(
    py: Python<'py>,
    mesh: &cloudcurve::pipe::TubeMesh,
) -> PyResult<Bound<'py, PyTuple>> {
    let faces: Vec<i64> = mesh
        .triangles
        .iter()
        .flatten()
        .map(|&i| i64::from(i))
        .collect();
    let faces = PyArray1::from_vec(py, faces).reshape([mesh.triangles.len(), 3])?;
    PyTuple::new(py, [points_array(py, &mesh.vertices)?, faces.into_any()])
}
