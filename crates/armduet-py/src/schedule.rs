//! Conflict resolution between two moving robots (thesis Section 4.4) for
//! Python. Conversions only; the procedures live in `armduet_core::schedule`.
//!
//! Units: m, s, rad; world-frame points as (N, 3) arrays.

use armduet_core::collide::{Polyline, Track};
use armduet_core::pose::Pose;
use armduet_core::schedule::{
    self, Alternative, AssumedWindows, CellArm, DetourGeometry, JointSamples, MovingRobot, Occupancy, Outcome, Rules,
    WholeArmOccupancy, Window,
};
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::collide::{base_pose, joint_arrays, obstacle_list, points, PyArmGeometry};
use crate::convert::{mat3, vec3};
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::plan::PyTrajectory;
use crate::robot::PyArm;

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

pub(crate) fn window_dict<'py>(py: Python<'py>, w: &Window) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t_start", w.t_start)?;
    d.set_item("t_end", w.t_end)?;
    d.set_item("length_start", w.length_start)?;
    d.set_item("length_end", w.length_end)?;
    Ok(d)
}

pub(crate) fn geometry_dict<'py>(py: Python<'py>, g: &DetourGeometry) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("k1", v3(&g.k1))?;
    d.set_item("k2", v3(&g.k2))?;
    d.set_item("direction", v3(&g.direction))?;
    d.set_item("d1", g.d1)?;
    d.set_item("d2", g.d2)?;
    d.set_item("c2", v3(&g.c2))?;
    d.set_item("c2_bar", v3(&g.c2_bar))?;
    d.set_item("lambda_bar", g.lambda_bar)?;
    d.set_item("d_act", g.d_act)?;
    Ok(d)
}

/// One alternative; its trajectory only when `options` are given (the plan's options, kept with it).
pub(crate) fn candidate_dict<'py>(
    py: Python<'py>,
    c: &Alternative,
    options: Option<&armduet_core::plan::PlanOptions>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("strategy", c.strategy.name())?;
    match &c.outcome {
        Outcome::Rejected(e) => {
            d.set_item("ok", false)?;
            d.set_item("error", e.to_string())?;
        }
        Outcome::Planned(p) => {
            d.set_item("ok", true)?;
            if let Some(options) = options {
                d.set_item(
                    "trajectory",
                    Py::new(py, PyTrajectory { inner: p.trajectory.clone(), options: options.clone() })?,
                )?;
            }
            d.set_item("start_time", p.start_time)?;
            d.set_item("start_delay", p.start_delay)?;
            d.set_item("wait", p.wait.map(|w| w.0))?;
            d.set_item("wait_length", p.wait.map(|w| w.1))?;
            d.set_item("arrival", p.arrival)?;
            d.set_item("via", p.via.map(|v| v3(&v.0)))?;
            d.set_item("deviation", p.via.map_or(0.0, |v| v.1))?;
            d.set_item("clear", p.assessment.clear)?;
            // Infinite when no instant falls in any window's time span: None, not inf, in the dict (and JSON).
            d.set_item("margin", p.assessment.margin.is_finite().then_some(p.assessment.margin))?;
            d.set_item("first_contact", p.assessment.first_contact)?;
            d.set_item("min_distance", p.assessment.swept.as_ref().map(|s| s.min_distance))?;
            d.set_item("verified", p.trajectory.summary.verification.passed())?;
            d.set_item("admissible", p.admissible())?;
            d.set_item("inadmissible", p.inadmissible())?;
        }
    }
    Ok(d)
}

/// Resolves the conflict of one yielding robot (its model `robot`, its
/// planned `original` trajectory in its base frame, base pose
/// `base_position` (3,) and `base_rotation` (3, 3), start time s, sphere
/// `radius` m) with either another robot on its track (`obstacle_centres`
/// (N, 3) world, `obstacle_period`, `obstacle_start`, `obstacle_path`
/// (V, 3) corners, `obstacle_radius`, `obstacle_deviation`) or collision
/// `windows` [(t_start, t_end, length_start, length_end), ...] given
/// directly. Rules: `may_retime`, `may_change_path`, `max_start_delay` (s,
/// Δk_allow), `deadline` (s), `max_segments` (δ4), `bisections` (δ5),
/// `detour_allowance` (m), `clearance` (m of swept margin required).
/// Returns a dict with every candidate; "no solution" is an answer
/// (`chosen` None and a `reason`), not an exception.
#[pyfunction]
#[pyo3(signature = (
    robot, original, *, base_position, base_rotation, start_time = 0.0, radius,
    obstacle_centres = None, obstacle_period = None, obstacle_start = 0.0, obstacle_path = None,
    obstacle_radius = None, obstacle_deviation = 0.0, windows = None, clearance = 1e-3,
    may_retime = true, may_change_path = false, max_start_delay = None, deadline = None,
    max_segments = 3, bisections = 6, detour_allowance = 0.02,
    geometry = None, obstacle_arm = None, obstacle_geometry = None, obstacle_base = None, obstacle_q = None,
    obstacle_qd = None, obstacle_qdd = None, obstacle_jerk = None, fixed_obstacles = None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn resolve_conflict<'py>(
    py: Python<'py>,
    robot: &PyArm,
    original: &PyTrajectory,
    base_position: &Bound<'py, PyAny>,
    base_rotation: &Bound<'py, PyAny>,
    start_time: f64,
    radius: f64,
    obstacle_centres: Option<&Bound<'py, PyAny>>,
    obstacle_period: Option<f64>,
    obstacle_start: f64,
    obstacle_path: Option<&Bound<'py, PyAny>>,
    obstacle_radius: Option<f64>,
    obstacle_deviation: f64,
    windows: Option<Vec<(f64, f64, f64, f64)>>,
    clearance: f64,
    may_retime: bool,
    may_change_path: bool,
    max_start_delay: Option<f64>,
    deadline: Option<f64>,
    max_segments: usize,
    bisections: usize,
    detour_allowance: f64,
    geometry: Option<&PyArmGeometry>,
    obstacle_arm: Option<&PyArm>,
    obstacle_geometry: Option<&PyArmGeometry>,
    obstacle_base: Option<&Bound<'py, PyAny>>,
    obstacle_q: Option<&Bound<'py, PyAny>>,
    obstacle_qd: Option<&Bound<'py, PyAny>>,
    obstacle_qdd: Option<&Bound<'py, PyAny>>,
    obstacle_jerk: Option<&Bound<'py, PyAny>>,
    fixed_obstacles: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let position = vec3("base_position", base_position)?;
        let rotation = mat3("base_rotation", base_rotation)?;
        armduet_core::pose::check_rotation("base_rotation", &rotation).py()?;
        let base = Pose { position, rotation };
        if !start_time.is_finite() {
            return Err(InvalidInputError::new_err(format!("start_time must be finite, got {start_time}")));
        }
        let occupancy: Box<dyn Occupancy + Send + Sync> = match (obstacle_centres, windows) {
            (Some(_), None) if geometry.is_some() => {
                // Whole arms: the other robot's geometry on its joint track, fixed obstacles.
                let (Some(g), Some(other_arm), Some(og), Some(oq)) = (geometry, obstacle_arm, obstacle_geometry, obstacle_q)
                else {
                    return Err(InvalidInputError::new_err(
                        "with geometry (whole arms) give obstacle_arm, obstacle_geometry and obstacle_q too",
                    ));
                };
                let period = obstacle_period
                    .ok_or_else(|| InvalidInputError::new_err("obstacle_period is required with obstacle_centres"))?;
                let path = match obstacle_path {
                    Some(p) => points("obstacle_path", p)?,
                    None => return Err(InvalidInputError::new_err("obstacle_path (the other robot's corners, (V, 3)) is required")),
                };
                let other_joints =
                    joint_arrays(["obstacle_q", "obstacle_qd", "obstacle_qdd", "obstacle_jerk"], oq, obstacle_qd, obstacle_qdd, obstacle_jerk)?;
                let other =
                    CellArm { arm: other_arm.shared(), geometry: og.inner.clone(), base: base_pose(obstacle_base)? };
                let mover = CellArm { arm: robot.shared(), geometry: g.inner.clone(), base };
                let traj = &original.inner;
                let own = JointSamples { q: &traj.q, qd: &traj.qd, qdd: &traj.qdd, jerk: &traj.jerk };
                Box::new(
                    WholeArmOccupancy::new(
                        mover,
                        &own,
                        &traj.length,
                        &other,
                        &other_joints.samples(),
                        obstacle_start,
                        period,
                        Polyline::new(path).py()?,
                        obstacle_list(fixed_obstacles)?,
                        clearance,
                    )
                    .py()?,
                )
            }
            (Some(c), None) => {
                let centres = points("obstacle_centres", c)?;
                let period = obstacle_period
                    .ok_or_else(|| InvalidInputError::new_err("obstacle_period is required with obstacle_centres"))?;
                let path = match obstacle_path {
                    Some(p) => points("obstacle_path", p)?,
                    None => {
                        return Err(InvalidInputError::new_err(
                            "obstacle_path (the other robot's corners, (V, 3)) is required with obstacle_centres",
                        ))
                    }
                };
                let r1 = obstacle_radius
                    .ok_or_else(|| InvalidInputError::new_err("obstacle_radius is required with obstacle_centres"))?;
                let track = Track::new(centres, period, obstacle_start).py()?;
                Box::new(
                    MovingRobot::new(track, Polyline::new(path).py()?, r1, obstacle_deviation, radius, clearance).py()?,
                )
            }
            (None, Some(w)) => Box::new(
                AssumedWindows::new(
                    w.into_iter()
                        .map(|(t_start, t_end, length_start, length_end)| Window {
                            t_start,
                            t_end,
                            length_start,
                            length_end,
                        })
                        .collect(),
                )
                .py()?,
            ),
            _ => return Err(InvalidInputError::new_err(
                "give either obstacle_centres (another robot) or windows (assumed collision boxes), not both or neither",
            )),
        };
        let rules = Rules {
            may_retime,
            may_change_path,
            max_start_delay,
            deadline,
            max_segments,
            bisections,
            detour_allowance,
            ..Rules::default()
        };
        let arm = robot.shared();
        let traj = original.inner.clone();
        let options = original.options.clone();
        let opts = options.clone();
        let res = py
            .detach(move || {
                let mover = schedule::Mover { arm: &arm, base, original: &traj, options: opts, start_time };
                schedule::resolve(&mover, occupancy.as_ref(), &rules)
            })
            .py()?;
        resolution_dict(py, &res, Some(&options))
    })
}

/// A resolution: case, conflict, first window and its OM1 delay, every
/// candidate (with trajectories when `options` are given), the choice and why
/// nothing was chosen, the C2 construction.
pub(crate) fn resolution_dict<'py>(
    py: Python<'py>,
    res: &schedule::Resolution,
    options: Option<&armduet_core::plan::PlanOptions>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("case", res.case.number())?;
    d.set_item("conflict", res.conflict)?;
    d.set_item("window", res.window.as_ref().map(|w| window_dict(py, w)).transpose()?)?;
    d.set_item("window_delay", res.window_delay)?;
    d.set_item("chosen", res.chosen)?;
    d.set_item("reason", res.reason())?;
    d.set_item("geometry", res.geometry.as_ref().map(|g| geometry_dict(py, g)).transpose()?)?;
    let list = PyList::empty(py);
    for c in &res.candidates {
        list.append(candidate_dict(py, c, options)?)?;
    }
    d.set_item("candidates", list)?;
    Ok(d)
}
