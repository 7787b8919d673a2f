//! Conflict resolution between two moving robots (thesis Section 4.4) for
//! Python. Conversions only; the procedures live in `armduet_core::resolve`.
//!
//! Units: m, s, rad; world-frame points as (N, 3) arrays.

use armduet_core::collide::{Polyline, Track};
use armduet_core::pose::Pose;
use armduet_core::resolve::{
    self, Alternative, AssumedWindows, CellArm, DetourGeometry, JointSamples, MovingRobot, Occupancy, Outcome, Rules,
    WholeArmOccupancy, Window,
};
use nalgebra::Vector3;
use pyo3::prelude::*;

use crate::collide::{base_pose, joint_arrays, obstacle_list, points, PyArmGeometry};
use crate::convert::{mat3, vec3};
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::plan::PyTrajectory;
use crate::robot::PyArm;

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// A collision window (s, m along the path).
#[derive(IntoPyObject)]
pub(crate) struct WindowOut {
    t_start: f64,
    t_end: f64,
    length_start: f64,
    length_end: f64,
}

impl From<&Window> for WindowOut {
    fn from(w: &Window) -> Self {
        Self { t_start: w.t_start, t_end: w.t_end, length_start: w.length_start, length_end: w.length_end }
    }
}

/// The C2 construction of Section 4.4.2 (m, world).
#[derive(IntoPyObject)]
pub(crate) struct GeometryOut {
    k1: [f64; 3],
    k2: [f64; 3],
    direction: [f64; 3],
    d1: f64,
    d2: f64,
    c2: [f64; 3],
    c2_bar: [f64; 3],
    lambda_bar: f64,
    d_act: f64,
}

impl From<&DetourGeometry> for GeometryOut {
    fn from(g: &DetourGeometry) -> Self {
        Self {
            k1: v3(&g.k1),
            k2: v3(&g.k2),
            direction: v3(&g.direction),
            d1: g.d1,
            d2: g.d2,
            c2: v3(&g.c2),
            c2_bar: v3(&g.c2_bar),
            lambda_bar: g.lambda_bar,
            d_act: g.d_act,
        }
    }
}

/// A planned alternative: its timing, corner, collision verdict and whether
/// the rules admit it; `trajectory` None when the plan's options are not
/// kept with it (a cell's orders other than the kept one).
#[derive(IntoPyObject)]
pub(crate) struct PlannedOut {
    strategy: String,
    ok: bool,
    trajectory: Option<Py<PyTrajectory>>,
    start_time: f64,
    start_delay: f64,
    wait: Option<f64>,
    wait_length: Option<f64>,
    arrival: f64,
    via: Option<[f64; 3]>,
    deviation: f64,
    clear: bool,
    /// None, not inf, when no instant falls in any window's time span (so JSON stays valid).
    margin: Option<f64>,
    first_contact: Option<f64>,
    min_distance: Option<f64>,
    verified: bool,
    admissible: bool,
    inadmissible: Option<String>,
}

/// One alternative of a resolution: planned, or why not (`error`, the
/// rejection's message; `ok` False).
#[derive(IntoPyObject)]
pub(crate) enum CandidateOut {
    Rejected { strategy: String, ok: bool, error: String },
    Planned(PlannedOut),
}

impl CandidateOut {
    /// One alternative; its trajectory only when `options` are given (the plan's options, kept with it).
    pub(crate) fn new(
        py: Python<'_>,
        c: &Alternative,
        options: Option<&armduet_core::plan::PlanOptions>,
    ) -> PyResult<Self> {
        let strategy = c.strategy.name();
        Ok(match &c.outcome {
            Outcome::Rejected(e) => Self::Rejected { strategy, ok: false, error: e.to_string() },
            Outcome::Planned(p) => Self::Planned(PlannedOut {
                strategy,
                ok: true,
                trajectory: options
                    .map(|o| Py::new(py, PyTrajectory { inner: p.trajectory.clone(), options: o.clone() }))
                    .transpose()?,
                start_time: p.start_time,
                start_delay: p.start_delay,
                wait: p.wait.map(|w| w.0),
                wait_length: p.wait.map(|w| w.1),
                arrival: p.arrival,
                via: p.via.map(|v| v3(&v.0)),
                deviation: p.via.map_or(0.0, |v| v.1),
                clear: p.assessment.clear,
                margin: p.assessment.margin.is_finite().then_some(p.assessment.margin),
                first_contact: p.assessment.first_contact,
                min_distance: p.assessment.swept.as_ref().map(|s| s.min_distance),
                verified: p.trajectory.summary.verification.passed(),
                admissible: p.admissible(),
                inadmissible: p.inadmissible(),
            }),
        })
    }
}

/// A resolution: case, conflict, first window and its OM1 delay, the
/// choice and why nothing was chosen, the C2 construction, every candidate.
#[derive(IntoPyObject)]
pub(crate) struct ResolutionOut {
    pub(crate) case: u8,
    pub(crate) conflict: bool,
    pub(crate) window: Option<WindowOut>,
    pub(crate) window_delay: Option<f64>,
    pub(crate) chosen: Option<usize>,
    pub(crate) reason: Option<String>,
    pub(crate) geometry: Option<GeometryOut>,
    pub(crate) candidates: Vec<CandidateOut>,
}

impl ResolutionOut {
    /// The resolution, with trajectories when `options` are given.
    pub(crate) fn new(
        py: Python<'_>,
        res: &resolve::Resolution,
        options: Option<&armduet_core::plan::PlanOptions>,
    ) -> PyResult<Self> {
        Ok(Self {
            case: res.case.number(),
            conflict: res.conflict,
            window: res.window.as_ref().map(WindowOut::from),
            window_delay: res.window_delay,
            chosen: res.chosen,
            reason: res.reason(),
            geometry: res.geometry.as_ref().map(GeometryOut::from),
            candidates: res.candidates.iter().map(|c| CandidateOut::new(py, c, options)).collect::<PyResult<_>>()?,
        })
    }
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
pub(crate) fn resolve_pair<'py>(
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
) -> PyResult<ResolutionOut> {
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
                let mover = resolve::Mover { arm: &arm, base, original: &traj, options: opts, start_time };
                resolve::resolve(&mover, occupancy.as_ref(), &rules)
            })
            .py()?;
        ResolutionOut::new(py, &res, Some(&options))
    })
}
