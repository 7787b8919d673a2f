//! Wrist-sphere collision geometry for Python (thesis Sections 2.4-2.5 and
//! 4.2-4.3): detection on the common time grid, the swept check, chord
//! deviation bounds, the collision map, and via points around a stationary
//! robot; and whole arms: exact capsule distances on arrays, arm
//! geometries posed from frames, whole-arm distances to another arm and to
//! fixed obstacles. Conversions and error mapping only; every algorithm
//! lives in `armduet_core::collide`.
//!
//! Units: m, s, rad. Point sets are numpy arrays of shape (N, 3).

mod arms;
mod capsules;
mod geometry;
mod map;
mod spheres;
mod stationary;
mod swept_arms;

pub(crate) use arms::{joint_arrays, obstacle_list};
pub(crate) use geometry::{base_pose, PyArmGeometry};

use armduet_core::error::Error;
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyArray1, PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;

use crate::convert::{array, output};
use crate::errors::{to_py, InvalidInputError};

pub(super) type V3 = Vector3<f64>;

/// Core errors with the core's argument names replaced by the binding's
/// (`positions` -> `centres_a`, `r_a` -> `radius_a`, ...); names with an
/// index suffix (`positions[3][1]`) keep the suffix.
pub(super) fn renamed(err: Error, names: &[(&str, &'static str)]) -> PyErr {
    let err = match err {
        Error::NonFinite { name, index, value } => {
            let name = names.iter().find(|(from, _)| *from == name).map_or(name, |(_, to)| *to);
            Error::NonFinite { name, index, value }
        }
        Error::InvalidParameter { name, detail } => {
            let name = names
                .iter()
                .find_map(|(from, to)| {
                    let rest = name.strip_prefix(from)?;
                    (rest.is_empty() || rest.starts_with('[')).then(|| format!("{to}{rest}"))
                })
                .unwrap_or(name);
            Error::InvalidParameter { name, detail }
        }
        other => other,
    };
    to_py(err, None)
}

/// Reads an (N, 3) array of points (m), N >= 0; NaN or infinity is named by row.
pub(crate) fn points(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<V3>> {
    let a = array(obj)?;
    let view = a.as_array();
    let shape = view.shape().to_vec();
    if !matches!(shape.as_slice(), [_, 3]) {
        return Err(InvalidInputError::new_err(format!("{name} has shape {shape:?}; expected (N, 3)")));
    }
    let data = flat(&a);
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        let err = Error::NonFinite { name, index: i % 3, value: data[i] };
        return Err(to_py(err, Some(format!("row {}", i / 3))));
    }
    Ok(data.chunks_exact(3).map(V3::from_column_slice).collect())
}

/// Reads a 1-D array of values (m).
pub(super) fn values(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let a = array(obj)?;
    let view = a.as_array();
    if view.ndim() != 1 {
        return Err(InvalidInputError::new_err(format!("{name} has shape {:?}; expected (N,)", view.shape())));
    }
    Ok(flat(&a))
}

/// The elements in C order; a straight copy for a contiguous array (iterating
/// a dynamic-dimension view costs ~10 ns per element).
pub(super) fn flat(a: &PyReadonlyArrayDyn<'_, f64>) -> Vec<f64> {
    match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    }
}

pub(super) fn rows3<'py>(py: Python<'py>, v: &[V3]) -> Bound<'py, PyArrayDyn<f64>> {
    output(py, true, v.len(), &[3], v.iter().flat_map(|x| [x.x, x.y, x.z]).collect())
}

pub(super) fn arr3<'py>(py: Python<'py>, v: &V3) -> Bound<'py, PyArray1<f64>> {
    vec![v.x, v.y, v.z].into_pyarray(py)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(swept_arms::detect_swept_whole_arm, m)?)?;
    m.add_class::<map::PyCollisionMap>()?;
    m.add_function(wrap_pyfunction!(spheres::detect_spheres, m)?)?;
    m.add_function(wrap_pyfunction!(spheres::detect_swept, m)?)?;
    m.add_function(wrap_pyfunction!(spheres::chord_deviation, m)?)?;
    m.add_function(wrap_pyfunction!(spheres::chord_deviation_from_samples, m)?)?;
    m.add_function(wrap_pyfunction!(map::collision_map, m)?)?;
    m.add_function(wrap_pyfunction!(stationary::stationary_crossing, m)?)?;
    m.add_function(wrap_pyfunction!(stationary::stationary_detour, m)?)?;
    m.add_function(wrap_pyfunction!(stationary::via_count, m)?)?;
    m.add_function(wrap_pyfunction!(stationary::corner_angle, m)?)?;
    // whole arms
    m.add_class::<PyArmGeometry>()?;
    m.add_function(wrap_pyfunction!(capsules::capsule_distance, m)?)?;
    m.add_function(wrap_pyfunction!(capsules::capsule_sphere_distance, m)?)?;
    m.add_function(wrap_pyfunction!(capsules::capsule_box_distance, m)?)?;
    m.add_function(wrap_pyfunction!(capsules::capsule_half_space_distance, m)?)?;
    m.add_function(wrap_pyfunction!(arms::arm_distance, m)?)?;
    m.add_function(wrap_pyfunction!(arms::arm_obstacle_distance, m)?)?;
    Ok(())
}
