//! The core's numerics on arrays, for the Python layer (which keeps none of
//! its own beyond plotting): traveled lengths and points along a polyline,
//! a traveled-length curve resampled onto another servo grid, the
//! chord-deviation bound of sampled hand accelerations, hand and link
//! tracking errors of an executed motion, and the condition number of a
//! Jacobian.
//! Conversions and error mapping only; every algorithm lives in
//! `armduet_core`.
//!
//! Units: m, s, rad. Point sets are numpy arrays of shape (N, 3).

use armduet_core::collide::{
    chord_deviation_of_accelerations as core_chord_deviation, resample_lengths as core_resample, Polyline,
};
use armduet_core::control::{link_tracking_error as core_link_tracking_error, tracking_errors as core_tracking_errors};
use armduet_core::limits::Joints;
use armduet_core::model::conditioning::condition_number;
use armduet_core::path::{via_orientations, Orientation, StraightLine, ViaOrientation};
use nalgebra::{Matrix6, Vector3};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;

use crate::collide::{base_pose, PyArmGeometry};
use crate::convert::{rows, same_layout};
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::robot::PyArm;

/// Points of an (N, 3) array (a single (3,) point is one row).
fn point_rows(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<Vector3<f64>>> {
    let r = rows(name, obj, 3)?;
    Ok(r.data.chunks_exact(3).map(Vector3::from_column_slice).collect())
}

/// The polyline through `vertices` (V, 3), V >= 1.
fn polyline(vertices: &Bound<'_, PyAny>) -> PyResult<Polyline> {
    Polyline::new(point_rows("vertices", vertices)?).py()
}

/// Cumulative traveled length (m) at each vertex of the polyline `vertices`
/// (V, 3) (m): 0 at the first vertex; the length coordinate of a collision map.
#[pyfunction]
pub(crate) fn path_lengths<'py>(py: Python<'py>, vertices: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    guard(|| Ok(polyline(vertices)?.cumulative_lengths().to_vec().into_pyarray(py)))
}

/// Points (m), (L, 3), at the traveled lengths `lengths` (m, (L,), clamped to
/// the path) of the polyline `vertices` (V, 3).
#[pyfunction]
pub(crate) fn points_at_lengths<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    lengths: Vec<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    guard(|| {
        let line = polyline(vertices)?;
        let mut out = Vec::with_capacity(3 * lengths.len());
        for &s in &lengths {
            out.extend(line.point_at(s).iter());
        }
        Ok(out.into_pyarray(py))
    })
}

/// A traveled-length curve (m, one value per servo instant start + i period)
/// resampled onto the grid grid_start + k grid_period, k = 0..count-1: linear
/// between samples, at rest before the first and after the last.
#[pyfunction]
pub(crate) fn resample_lengths<'py>(
    py: Python<'py>,
    lengths: Vec<f64>,
    period: f64,
    start: f64,
    grid_period: f64,
    grid_start: f64,
    count: usize,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    guard(|| Ok(core_resample(&lengths, period, start, grid_period, grid_start, count).py()?.into_pyarray(py)))
}

/// Bound (m) on the hand's distance from the chord between servo instants,
/// from its sampled accelerations (N, 3) (m/s^2, one per instant) and their
/// largest finite-difference jerk.
#[pyfunction]
pub(crate) fn chord_deviation_of_accelerations(period: f64, accelerations: &Bound<'_, PyAny>) -> PyResult<f64> {
    guard(|| core_chord_deviation(period, &point_rows("accelerations", accelerations)?).py())
}

/// Hand tracking errors of executed joint vectors `q` (N, 6) (rad) against
/// the planned `q_ref` (N, 6), by `arm`'s forward kinematics (no range
/// check): (position errors (N,) in m, orientation errors (N,) in rad, the
/// angle of the rotation between the two hand frames).
#[pyfunction]
#[allow(clippy::type_complexity)]
pub(crate) fn tracking_errors<'py>(
    py: Python<'py>,
    arm: &PyArm,
    q: &Bound<'py, PyAny>,
    q_ref: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
    guard(|| {
        let q = rows("q", q, 6)?;
        let q_ref = rows("q_ref", q_ref, 6)?;
        same_layout(&["q", "q_ref"], &[&q, &q_ref])?;
        let a: Vec<Joints> = (0..q.len()).map(|i| q.joints(i)).collect();
        let b: Vec<Joints> = (0..q_ref.len()).map(|i| q_ref.joints(i)).collect();
        let shared = arm.shared();
        let (position, orientation) = py.detach(|| core_tracking_errors(shared.as_ref(), &a, &b)).py()?;
        Ok((position.into_pyarray(py), orientation.into_pyarray(py)))
    })
}

/// Link tracking error (m) of executed joint vectors `q` (N, 6) (rad)
/// against the planned `q_ref` (N, 6): the largest distance between an
/// executed and a planned end point of any part of `geometry`, posed from
/// `arm`'s link frames (no range check) with the base at `base` ((4, 4) in
/// the world; identity by default), over every instant.
#[pyfunction]
#[pyo3(signature = (arm, geometry, q, q_ref, base = None))]
pub(crate) fn link_tracking_error<'py>(
    py: Python<'py>,
    arm: &PyArm,
    geometry: &PyArmGeometry,
    q: &Bound<'py, PyAny>,
    q_ref: &Bound<'py, PyAny>,
    base: Option<&Bound<'py, PyAny>>,
) -> PyResult<f64> {
    guard(|| {
        let q = rows("q", q, 6)?;
        let q_ref = rows("q_ref", q_ref, 6)?;
        same_layout(&["q", "q_ref"], &[&q, &q_ref])?;
        let base = base_pose(base)?;
        let a: Vec<Joints> = (0..q.len()).map(|i| q.joints(i)).collect();
        let b: Vec<Joints> = (0..q_ref.len()).map(|i| q_ref.joints(i)).collect();
        let (shared, parts) = (arm.shared(), &geometry.inner);
        py.detach(|| core_link_tracking_error(shared.as_ref(), parts, &base, &a, &b)).py()
    })
}

/// Euler angles (rad), flattened (3 N,), of the N points (m) of a detour
/// (N, 3) of the line from pose `start` to pose `end` (position m, Euler
/// angles rad, eq. 2.2), by `rule`: "length" (the orientation at the fraction
/// of the detour's length travelled; the polyline runs from the line's start
/// to its end) or "projection" (at each point's projection on the line).
#[pyfunction]
pub(crate) fn detour_orientations<'py>(
    py: Python<'py>,
    start: [f64; 6],
    end: [f64; 6],
    points: &Bound<'py, PyAny>,
    rule: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    guard(|| {
        let rule = match rule {
            "length" => ViaOrientation::ByLength,
            "projection" => ViaOrientation::ByProjection,
            other => {
                return Err(InvalidInputError::new_err(format!(
                    "rule must be \"length\" or \"projection\", got {other:?}"
                )))
            }
        };
        let pts = point_rows("points", points)?;
        let v = |a: &[f64]| Vector3::new(a[0], a[1], a[2]);
        let line =
            StraightLine::new(v(&start[..3]), v(&start[3..]), v(&end[..3]), v(&end[3..]), Orientation::Euler).py()?;
        let eulers = via_orientations(&line, &line.p0, &line.p1, &pts, rule);
        Ok(eulers.iter().flat_map(|e| e.iter().copied()).collect::<Vec<f64>>().into_pyarray(py))
    })
}

/// The 2-norm condition number of a (6, 6) Jacobian: its largest over its
/// smallest singular value (infinite at a singularity).
#[pyfunction]
pub(crate) fn jacobian_condition(jacobian: &Bound<'_, PyAny>) -> PyResult<f64> {
    guard(|| {
        let r = rows("jacobian", jacobian, 6)?;
        if !r.batch || r.len() != 6 {
            return Err(InvalidInputError::new_err(format!(
                "jacobian has {} row(s) of 6; expected shape (6, 6)",
                r.len()
            )));
        }
        Ok(condition_number(&Matrix6::from_row_slice(&r.data)))
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(path_lengths, m)?)?;
    m.add_function(wrap_pyfunction!(points_at_lengths, m)?)?;
    m.add_function(wrap_pyfunction!(resample_lengths, m)?)?;
    m.add_function(wrap_pyfunction!(chord_deviation_of_accelerations, m)?)?;
    m.add_function(wrap_pyfunction!(tracking_errors, m)?)?;
    m.add_function(wrap_pyfunction!(link_tracking_error, m)?)?;
    m.add_function(wrap_pyfunction!(jacobian_condition, m)?)?;
    m.add_function(wrap_pyfunction!(detour_orientations, m)?)?;
    Ok(())
}
