//! Via points around a stationary robot (thesis Section 4.2): where a line
//! crosses the pseudo-sphere, the detour by Measure (1) or (2), the
//! via-point counts and the corner angle.

use armduet_core::collide::stationary::{
    corner_angle as core_corner_angle, via_count_curve_deviation, via_count_path_deviation,
};
use armduet_core::collide::{Crossing, Detour, Measure, Plane, StationaryProblem};
use numpy::{PyArray1, PyArrayDyn};
use pyo3::prelude::*;

use super::{arr3, renamed, rows3};
use crate::convert::vec3;
use crate::errors::{guard, InvalidInputError};

/// A plane n . x = offset (see `stationary_crossing`).
#[derive(IntoPyObject)]
pub(crate) struct PlaneOut<'py> {
    normal: Bound<'py, PyArray1<f64>>,
    offset: f64,
}

impl<'py> PlaneOut<'py> {
    fn new(py: Python<'py>, p: &Plane) -> Self {
        Self { normal: arr3(py, &p.normal), offset: p.offset }
    }
}

/// What `stationary_crossing` returns (see there for the keys); every value
/// None when the line misses the sphere (in a detour).
#[derive(IntoPyObject)]
pub(crate) struct CrossingOut<'py> {
    crosses: bool,
    #[pyo3(item("A"))]
    a: Option<Bound<'py, PyArray1<f64>>>,
    #[pyo3(item("B"))]
    b: Option<Bound<'py, PyArray1<f64>>>,
    lambda_a: Option<f64>,
    lambda_b: Option<f64>,
    phi: Option<f64>,
    normal: Option<Bound<'py, PyArray1<f64>>>,
    plane_a: Option<PlaneOut<'py>>,
    plane_b: Option<PlaneOut<'py>>,
    plane_q: Option<PlaneOut<'py>>,
    tangent_meet: Option<Bound<'py, PyArray1<f64>>>,
    through_centre: Option<bool>,
}

impl<'py> CrossingOut<'py> {
    fn new(py: Python<'py>, c: Option<&Crossing>) -> Self {
        Self {
            crosses: c.is_some(),
            a: c.map(|c| arr3(py, &c.a)),
            b: c.map(|c| arr3(py, &c.b)),
            lambda_a: c.map(|c| c.lambda_a),
            lambda_b: c.map(|c| c.lambda_b),
            phi: c.map(|c| c.phi),
            normal: c.map(|c| arr3(py, &c.normal)),
            plane_a: c.map(|c| PlaneOut::new(py, &c.plane_a)),
            plane_b: c.map(|c| PlaneOut::new(py, &c.plane_b)),
            plane_q: c.map(|c| PlaneOut::new(py, &c.plane_q)),
            tangent_meet: c.and_then(|c| c.tangent_meet).map(|p| arr3(py, &p)),
            through_centre: c.map(|c| c.through_centre),
        }
    }
}

/// What `stationary_detour` returns: the `CrossingOut` keys first, then the
/// detour's (see `stationary_detour`).
#[derive(IntoPyObject)]
pub(crate) struct DetourOut<'py> {
    crosses: bool,
    #[pyo3(item("A"))]
    a: Option<Bound<'py, PyArray1<f64>>>,
    #[pyo3(item("B"))]
    b: Option<Bound<'py, PyArray1<f64>>>,
    lambda_a: Option<f64>,
    lambda_b: Option<f64>,
    phi: Option<f64>,
    normal: Option<Bound<'py, PyArray1<f64>>>,
    plane_a: Option<PlaneOut<'py>>,
    plane_b: Option<PlaneOut<'py>>,
    plane_q: Option<PlaneOut<'py>>,
    tangent_meet: Option<Bound<'py, PyArray1<f64>>>,
    through_centre: Option<bool>,
    measure: String,
    allowable: f64,
    via_count: usize,
    via_points: Bound<'py, PyArrayDyn<f64>>,
    tangent_points: Bound<'py, PyArrayDyn<f64>>,
    points: Bound<'py, PyArrayDyn<f64>>,
    departure: Option<Bound<'py, PyArray1<f64>>>,
    rejoin: Option<Bound<'py, PyArray1<f64>>>,
    arc: f64,
    deviation: f64,
}

impl<'py> DetourOut<'py> {
    fn new(py: Python<'py>, det: &Detour, measure: &str, allowable: f64) -> Self {
        let c = CrossingOut::new(py, det.crossing.as_ref());
        Self {
            crosses: c.crosses,
            a: c.a,
            b: c.b,
            lambda_a: c.lambda_a,
            lambda_b: c.lambda_b,
            phi: c.phi,
            normal: c.normal,
            plane_a: c.plane_a,
            plane_b: c.plane_b,
            plane_q: c.plane_q,
            tangent_meet: c.tangent_meet,
            through_centre: c.through_centre,
            measure: measure.to_string(),
            allowable,
            via_count: det.via_count,
            via_points: rows3(py, &det.via_points),
            tangent_points: rows3(py, &det.tangent_points),
            points: rows3(py, &det.points),
            departure: det.departure.map(|p| arr3(py, &p)),
            rejoin: det.rejoin.map(|p| arr3(py, &p)),
            arc: det.arc,
            deviation: det.deviation,
        }
    }
}

fn measure_of(measure: &str) -> PyResult<Measure> {
    match measure {
        "curve" => Ok(Measure::CurveDeviation),
        "path" => Ok(Measure::PathDeviation),
        other => Err(InvalidInputError::new_err(format!(
            "measure must be 'curve' (Measure 1, eqs. 4.12-4.20) or 'path' (Measure 2, eqs. 4.21-4.25), got {other:?}"
        ))),
    }
}

fn problem(
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    centre: &Bound<'_, PyAny>,
    radius_sum: f64,
    side: Option<&Bound<'_, PyAny>>,
) -> PyResult<StationaryProblem> {
    Ok(StationaryProblem {
        start: vec3("start", start)?,
        end: vec3("end", end)?,
        centre: vec3("centre", centre)?,
        radius_sum,
        side: side.map(|s| vec3("side", s)).transpose()?,
    })
}

/// Where robot 2's line start -> end (m, (3,) each, both outside the
/// pseudo-sphere) crosses the pseudo-sphere of radius `radius_sum` (m, > 0)
/// about robot 1's resting centre `centre` (m): eqs. (4.5)-(4.11). `side`
/// (3,) picks the plane for a line through the centre (default +z).
///
/// Returns None when the line stays outside (touching allowed), else a dict:
/// crosses (True); A, B (3,) m, collision start and end; lambda_a, lambda_b
/// (line parameters in [0, 1]); phi (rad, the arc A-B); normal (3,), unit
/// normal of TP_Q (eq. 4.12); plane_a, plane_b, plane_q (dicts normal (3,),
/// offset m: n . x = offset; TP_A, TP_B, TP_Q, eqs. 4.7-4.11); tangent_meet
/// (3,) m, where the line SS' meets TP_Q, or None for a line through the
/// centre; through_centre (bool).
#[pyfunction]
#[pyo3(signature = (start, end, centre, radius_sum, side = None))]
pub(crate) fn stationary_crossing<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    centre: &Bound<'py, PyAny>,
    radius_sum: f64,
    side: Option<&Bound<'py, PyAny>>,
) -> PyResult<Option<CrossingOut<'py>>> {
    guard(|| {
        let p = problem(start, end, centre, radius_sum, side)?;
        let Some(c) = p.crossing().map_err(|e| renamed(e, &[]))? else {
            return Ok(None);
        };
        Ok(Some(CrossingOut::new(py, Some(&c))))
    })
}

/// Via points taking robot 2's straight line start -> end (m, (3,)) around
/// robot 1's resting sphere (centre (3,) m, radius_sum = r1 + r2 m) within
/// the deviation `allowable` (m, > 0), by `measure`: "curve" = Measure (1),
/// deviation from the collision-free arc, leaving the line at A and
/// rejoining at B (eqs. 4.12-4.20); "path" = Measure (2), cutting the
/// corners at A and B too (eqs. 4.21-4.25). `side` (3,) picks the detour's
/// plane for a line through the centre (Section 4.2.2; default +z).
///
/// Returns a dict with the `stationary_crossing` keys (None values when the
/// line misses the sphere) and: measure, allowable (m); via_count (c of eq.
/// 4.20 or 4.25; 0 without a crossing); via_points (c, 3) m; tangent_points
/// (c+1, 3) m on the sphere; points (P, 3) m, the full connected-segment path
/// start, departure, via points, rejoin, end; departure, rejoin (3,) m (A/B,
/// or C/D for Measure 2) or None; arc (rad) covered by the via points;
/// deviation (m), the largest deviation the construction allows.
#[pyfunction]
#[pyo3(signature = (start, end, centre, radius_sum, measure, allowable, side = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn stationary_detour<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    centre: &Bound<'py, PyAny>,
    radius_sum: f64,
    measure: &str,
    allowable: f64,
    side: Option<&Bound<'py, PyAny>>,
) -> PyResult<DetourOut<'py>> {
    guard(|| {
        let m = measure_of(measure)?;
        let p = problem(start, end, centre, radius_sum, side)?;
        let det = p.detour(m, allowable).map_err(|e| renamed(e, &[]))?;
        Ok(DetourOut::new(py, &det, measure, allowable))
    })
}

/// Number of via points for an arc and an allowable deviation (m, > 0) on
/// the radius sum (m, > 0): measure "curve", eq. (4.20) with phi the arc
/// A-B (rad); measure "path", eq. (4.25) with phi the reduced arc phi'
/// (rad, eq. 4.23). c = max(1, ceil((phi / 2) / arccos(R / (R + d)))).
#[pyfunction]
pub(crate) fn via_count(measure: &str, phi: f64, radius_sum: f64, allowable: f64) -> PyResult<usize> {
    guard(|| {
        match measure_of(measure)? {
            Measure::CurveDeviation => via_count_curve_deviation(phi, radius_sum, allowable),
            Measure::PathDeviation => via_count_path_deviation(phi, radius_sum, allowable),
        }
        .map_err(|e| renamed(e, &[("phi_prime", "phi")]))
    })
}

/// The corner angle delta of Measure (2), eq. (4.22):
/// arccos((R - d) / R) (rad; pi for d >= 2 R), R = radius_sum (m),
/// d = allowable (m).
#[pyfunction]
pub(crate) fn corner_angle(radius_sum: f64, allowable: f64) -> PyResult<f64> {
    guard(|| core_corner_angle(radius_sum, allowable).map_err(|e| renamed(e, &[])))
}
