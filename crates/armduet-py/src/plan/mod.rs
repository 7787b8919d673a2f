//! The planner and the verifier for Python: `plan_path`, `verify` and the
//! `Trajectory` they return.

use armduet_core::dynamics::Payload as CorePayload;
use armduet_core::limits::{Joints, SmoothnessBounds};
use armduet_core::plan::{self, Method, Orientation, PlanLimits, PlanOptions, Relaxation, Start, StraightLine, Tuning};
use armduet_core::prelude::*;
use armduet_core::verify::{self, Checks};
use nalgebra::Vector3;
use pyo3::prelude::*;

use crate::convert::rows;
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::robot::{PyArm, PyPayload};

mod summary;
mod trajectory;
use summary::ReportOut;
pub(crate) use trajectory::PyTrajectory;

fn joints6(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Joints> {
    let r = rows(name, obj, 6)?;
    if r.batch {
        return Err(InvalidInputError::new_err(format!("{name} must have shape (6,)")));
    }
    Ok(r.joints(0))
}

fn bounds(
    velocity: &Bound<'_, PyAny>,
    acceleration: &Bound<'_, PyAny>,
    jerk: &Bound<'_, PyAny>,
) -> PyResult<SmoothnessBounds> {
    let b = SmoothnessBounds {
        velocity: joints6("velocity", velocity)?,
        acceleration: joints6("acceleration", acceleration)?,
        jerk: joints6("jerk", jerk)?,
    };
    b.validate().py()?;
    Ok(b)
}

/// Lines through waypoints given as rows (x, y, z, alpha, beta, gamma) in m and rad.
fn lines_of(waypoints: &Bound<'_, PyAny>, orientation: &str) -> PyResult<Vec<StraightLine>> {
    let w = rows("waypoints", waypoints, 6)?;
    if !w.batch || w.len() < 2 {
        return Err(InvalidInputError::new_err(
            "waypoints must have shape (N, 6) with N >= 2: rows (x, y, z, alpha, beta, gamma) in m and rad",
        ));
    }
    let orientation = match orientation {
        "euler" => Orientation::Euler,
        "slerp" => Orientation::Slerp,
        other => {
            return Err(InvalidInputError::new_err(format!("orientation must be 'euler' or 'slerp', got {other:?}")))
        }
    };
    let poses: Vec<(Vector3<f64>, Vector3<f64>)> = (0..w.len())
        .map(|i| {
            let r = w.joints(i);
            (Vector3::new(r[0], r[1], r[2]), Vector3::new(r[3], r[4], r[5]))
        })
        .collect();
    plan::path_through(&poses, orientation).py()
}

fn payload_of(p: Option<&PyPayload>) -> CorePayload {
    p.map_or_else(CorePayload::none, |p| p.inner)
}

/// Plans connected straight lines through `waypoints` (rows x, y, z, alpha,
/// beta, gamma in m and rad), stopping at each corner. Bounds in rad/s,
/// rad/s^2, rad/s^3; `torque` applies the robot's torque envelope.
#[pyfunction]
#[pyo3(signature = (
    robot, waypoints, *, period, velocity, acceleration, jerk, torque = false, payload = None,
    method = "optimal", relaxation = "stop", orientation = "euler", flags = None, q_start = None,
    hand_speed = None, hand_angular_speed = None, rho1_fw = 1.0, rho2_fw = 2.0, rho1_mfw = 0.0,
    rho2_mfw = 1.0, delta1 = 1e-6, delta2 = 1e-4, kd = 0.01, max_bisections = 14, strict_estimate = false,
    max_periods = 20000
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan_path(
    py: Python<'_>,
    robot: &PyArm,
    waypoints: &Bound<'_, PyAny>,
    period: f64,
    velocity: &Bound<'_, PyAny>,
    acceleration: &Bound<'_, PyAny>,
    jerk: &Bound<'_, PyAny>,
    torque: bool,
    payload: Option<PyPayload>,
    method: &str,
    relaxation: &str,
    orientation: &str,
    flags: Option<(i8, i8, i8)>,
    q_start: Option<&Bound<'_, PyAny>>,
    hand_speed: Option<f64>,
    hand_angular_speed: Option<f64>,
    rho1_fw: f64,
    rho2_fw: f64,
    rho1_mfw: f64,
    rho2_mfw: f64,
    delta1: f64,
    delta2: f64,
    kd: f64,
    max_bisections: u32,
    strict_estimate: bool,
    max_periods: usize,
) -> PyResult<PyTrajectory> {
    guard(|| {
        let lines = lines_of(waypoints, orientation)?;
        let method = match method {
            "optimal" => Method::Optimal,
            "thesis" => Method::Thesis,
            other => {
                return Err(InvalidInputError::new_err(format!("method must be 'optimal' or 'thesis', got {other:?}")))
            }
        };
        let relaxation = match relaxation {
            "stop" => Relaxation::Stop,
            "spline" => Relaxation::Spline,
            "printed" => Relaxation::Printed,
            other => {
                return Err(InvalidInputError::new_err(format!(
                    "relaxation must be 'stop', 'spline' or 'printed', got {other:?}"
                )))
            }
        };
        let start = match (flags, q_start) {
            (Some(_), Some(_)) => return Err(InvalidInputError::new_err("give flags or q_start, not both")),
            (Some((a, e, w)), None) => {
                for (name, f) in [("arm", a), ("elbow", e), ("wrist", w)] {
                    if f != 1 && f != -1 {
                        return Err(InvalidInputError::new_err(format!("flags: {name} must be +1 or -1, got {f}")));
                    }
                }
                Start::Flags(Configuration::new(a, e, w))
            }
            (None, Some(q)) => Start::Joints(joints6("q_start", q)?),
            (None, None) => Start::Auto,
        };
        let options = PlanOptions {
            period,
            limits: PlanLimits {
                smoothness: bounds(velocity, acceleration, jerk)?,
                torque,
                payload: payload_of(payload.as_ref()),
                hand_speed,
                hand_angular_speed,
            },
            method,
            tuning: Tuning {
                rho1_fw,
                rho2_fw,
                rho1_mfw,
                rho2_mfw,
                delta1,
                delta2,
                kd,
                max_bisections,
                strict_estimate,
            },
            relaxation,
            start,
            max_periods,
        };
        if torque {
            robot.check_dynamics()?;
        }
        let arm = robot.shared();
        let kept = options.clone();
        let traj = py.detach(move || plan::plan_path(&arm, &lines, &options)).py()?;
        Ok(PyTrajectory { inner: traj, options: kept })
    })
}

/// Checks a joint trajectory `q` (N, 6) independently: finite differences
/// against the bounds, torques (when `torque`), distance from the path and
/// orientation error (set points with `off_path` True are exempt), progress
/// and end points. Returns the report as a dict.
#[pyfunction]
#[pyo3(signature = (robot, q, *, period, velocity, acceleration, jerk, waypoints = None, orientation = "euler",
    torque = false, payload = None, off_path = None, rest_after = true, hand_speed = None, hand_angular_speed = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn verify_trajectory<'py>(
    py: Python<'py>,
    robot: &PyArm,
    q: &Bound<'py, PyAny>,
    period: f64,
    velocity: &Bound<'py, PyAny>,
    acceleration: &Bound<'py, PyAny>,
    jerk: &Bound<'py, PyAny>,
    waypoints: Option<&Bound<'py, PyAny>>,
    orientation: &str,
    torque: bool,
    payload: Option<PyPayload>,
    off_path: Option<Vec<bool>>,
    rest_after: bool,
    hand_speed: Option<f64>,
    hand_angular_speed: Option<f64>,
) -> PyResult<ReportOut> {
    guard(|| {
        if !(period > 0.0 && period.is_finite()) {
            return Err(InvalidInputError::new_err(format!("period must be positive, got {period}")));
        }
        let qr = rows("q", q, 6)?;
        if !qr.batch || qr.len() == 0 {
            return Err(InvalidInputError::new_err("q must have shape (N, 6) with N >= 1"));
        }
        let qs: Vec<Joints> = (0..qr.len()).map(|i| qr.joints(i)).collect();
        let path = match waypoints {
            Some(w) => lines_of(w, orientation)?,
            None => Vec::new(),
        };
        let off = off_path.unwrap_or_default();
        if !off.is_empty() && off.len() != qs.len() {
            return Err(InvalidInputError::new_err(format!(
                "off_path has {} entries for {} set points",
                off.len(),
                qs.len()
            )));
        }
        let checks = Checks {
            period,
            smoothness: bounds(velocity, acceleration, jerk)?,
            torque: torque.then(|| payload_of(payload.as_ref())),
            path,
            off_path: off,
            rest_after,
            hand_speed,
            hand_angular_speed,
        };
        if torque {
            robot.check_dynamics()?;
        }
        let arm = robot.shared();
        let report = py.detach(move || verify::verify(&arm, &qs, &checks));
        Ok(ReportOut::new(&report, torque))
    })
}

/// Table 6.2's bounds (rad/s, rad/s^2, rad/s^3) as three (6,) lists.
#[pyfunction]
pub(crate) fn table_6_2() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let b = SmoothnessBounds::table_6_2();
    (b.velocity.as_slice().to_vec(), b.acceleration.as_slice().to_vec(), b.jerk.as_slice().to_vec())
}
