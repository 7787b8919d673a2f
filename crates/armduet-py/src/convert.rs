//! numpy <-> core conversions with shape and finiteness checks.

use armduet_core::error::{ensure_finite, Error};
use armduet_core::limits::Joints;
use armduet_core::pose::Pose;
use nalgebra::{Matrix3, Vector3};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::errors::{IntoPyResult, InvalidInputError};

/// Any array-like as a float64 array (lists and integer arrays are converted).
pub(crate) fn array<'py>(obj: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'py, f64>>() {
        return Ok(a);
    }
    let np = obj.py().import("numpy")?;
    let converted = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| InvalidInputError::new_err(format!("cannot read as a float array: {e}")))?;
    converted.extract::<PyReadonlyArrayDyn<'py, f64>>()
}

/// Rows of an array of shape (k,) or (N, k), with the batch flag.
pub(crate) struct Rows {
    pub(crate) data: Vec<f64>,
    pub(crate) k: usize,
    pub(crate) batch: bool,
}

impl Rows {
    pub(crate) fn len(&self) -> usize {
        self.data.len() / self.k
    }

    pub(crate) fn joints(&self, i: usize) -> Joints {
        Joints::from_column_slice(&self.data[i * self.k..(i + 1) * self.k])
    }
}

/// Reads `obj` as (k,) or (N, k), checking finiteness; `name` appears in errors.
pub(crate) fn rows(name: &'static str, obj: &Bound<'_, PyAny>, k: usize) -> PyResult<Rows> {
    let a = array(obj)?;
    let view = a.as_array();
    let shape = view.shape().to_vec();
    let batch = match shape.as_slice() {
        [n] if *n == k => false,
        [_, m] if *m == k => true,
        _ => {
            return Err(InvalidInputError::new_err(format!("{name} has shape {shape:?}; expected ({k},) or (N, {k})")))
        }
    };
    // A C-contiguous array is copied in one go; others element by element.
    let data: Vec<f64> = match view.as_slice() {
        Some(slice) => slice.to_vec(),
        None => view.iter().copied().collect(),
    };
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        let err = Error::NonFinite { name, index: i % k, value: data[i] };
        let ctx = if batch { Some(format!("row {}", i / k)) } else { None };
        return Err(crate::errors::to_py(err, ctx));
    }
    Ok(Rows { data, k, batch })
}

/// Checks that several row sets have the same batch layout.
pub(crate) fn same_layout(names: &[&str], sets: &[&Rows]) -> PyResult<()> {
    let first = sets[0];
    for (name, s) in names.iter().zip(sets).skip(1) {
        if s.batch != first.batch || s.len() != first.len() {
            return Err(InvalidInputError::new_err(format!(
                "{name} has {} row(s){}, but {} has {} row(s){}",
                s.len(),
                if s.batch { "" } else { " (1-D)" },
                names[0],
                first.len(),
                if first.batch { "" } else { " (1-D)" }
            )));
        }
    }
    Ok(())
}

/// Builds an output of shape (item...) or (N, item...).
pub(crate) fn output<'py>(
    py: Python<'py>,
    batch: bool,
    n: usize,
    item: &[usize],
    data: Vec<f64>,
) -> Bound<'py, PyArrayDyn<f64>> {
    let mut shape = Vec::with_capacity(item.len() + 1);
    if batch {
        shape.push(n);
    }
    shape.extend_from_slice(item);
    ArrayD::from_shape_vec(IxDyn(&shape), data).expect("shape matches data").into_pyarray(py)
}

/// [`output`] for a model map's results (torques, inertias, frames): refuses a
/// NaN or infinite entry, which only inputs so large that the arithmetic
/// overflows produce (velocities of ~1e154 rad/s square past f64's range),
/// naming the quantity and the row instead of handing Python a NaN.
pub(crate) fn finite_output<'py>(
    py: Python<'py>,
    quantity: &str,
    batch: bool,
    n: usize,
    item: &[usize],
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Some(at) = data.iter().position(|v| !v.is_finite()) {
        let per_row = item.iter().product::<usize>().max(1);
        let row = if batch { format!(" row {}", at / per_row) } else { String::new() };
        return Err(InvalidInputError::new_err(format!(
            "{quantity}{row}: entry {} is {} (the inputs are so large that the arithmetic overflows)",
            at % per_row,
            data[at]
        )));
    }
    Ok(output(py, batch, n, item, data))
}

/// Reads a 3-vector.
pub(crate) fn vec3(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    let r = rows(name, obj, 3)?;
    if r.batch {
        return Err(InvalidInputError::new_err(format!("{name} must have shape (3,)")));
    }
    Ok(Vector3::from_column_slice(&r.data))
}

/// Reads a 3x3 matrix.
pub(crate) fn mat3(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Matrix3<f64>> {
    let a = array(obj)?;
    let v = a.as_array();
    if v.shape() != [3, 3] {
        return Err(InvalidInputError::new_err(format!("{name} has shape {:?}; expected (3, 3)", v.shape())));
    }
    let data: Vec<f64> = v.iter().copied().collect();
    ensure_finite(name, &data).py()?;
    Ok(Matrix3::from_row_slice(&data))
}

/// Reads (4, 4) or (N, 4, 4) homogeneous transforms.
pub(crate) fn poses(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<Pose>, bool)> {
    let a = array(obj)?;
    let v = a.as_array();
    let shape = v.shape().to_vec();
    let batch = match shape.as_slice() {
        [4, 4] => false,
        [_, 4, 4] => true,
        _ => {
            return Err(InvalidInputError::new_err(format!("{name} has shape {shape:?}; expected (4, 4) or (N, 4, 4)")))
        }
    };
    let data: Vec<f64> = v.iter().copied().collect();
    let mut out = Vec::with_capacity(data.len() / 16);
    for (i, chunk) in data.chunks_exact(16).enumerate() {
        let m: [[f64; 4]; 4] = std::array::from_fn(|r| std::array::from_fn(|c| chunk[r * 4 + c]));
        let pose =
            Pose::from_homogeneous(name, &m).map_err(|e| crate::errors::to_py(e, batch.then(|| format!("row {i}"))))?;
        out.push(pose);
    }
    Ok((out, batch))
}

pub(crate) fn pose_to_vec(p: &Pose, out: &mut Vec<f64>) {
    for row in p.to_homogeneous() {
        out.extend_from_slice(&row);
    }
}

/// A row of mixed values (a tuple) handed to Python as a list, so that JSON
/// and equality with lists see what the hand-built lists gave before:
/// `[k, lo, hi, region]` keeps its integers as integers.
pub(crate) struct ListRow<T>(pub(crate) T);

impl<'py, T> IntoPyObject<'py> for ListRow<T>
where
    T: IntoPyObject<'py, Target = PyTuple, Output = Bound<'py, PyTuple>>,
    T::Error: Into<PyErr>,
{
    type Target = PyList;
    type Output = Bound<'py, PyList>;
    type Error = PyErr;

    fn into_pyobject(self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        Ok(self.0.into_pyobject(py).map_err(Into::into)?.to_list())
    }
}

/// Values keyed by name, handed to Python as a dict in the given order.
pub(crate) struct NamedValues(pub(crate) Vec<(String, f64)>);

impl<'py> IntoPyObject<'py> for NamedValues {
    type Target = PyDict;
    type Output = Bound<'py, PyDict>;
    type Error = PyErr;

    fn into_pyobject(self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, value) in self.0 {
            d.set_item(name, value)?;
        }
        Ok(d)
    }
}
