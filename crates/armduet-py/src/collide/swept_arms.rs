//! The whole-arm swept check for Python: an arm on its joint samples against
//! another arm on its own and against fixed obstacles.

use armduet_core::collide::{detect_swept_arms, detect_swept_obstacles, ArmGeometry, ArmSweptDetection, ArmTrack};
use armduet_core::resolve::arm_samples;
use pyo3::prelude::*;

use super::arms::{joint_arrays, obstacle_list};
use super::geometry::{base_pose, kind_name, PyArmGeometry};
use crate::errors::{guard, to_py, InvalidInputError};
use crate::robot::PyArm;

/// One contact interval of a swept check.
#[derive(IntoPyObject)]
pub(crate) struct SweptContact {
    start: f64,
    end: f64,
    first: usize,
    second: usize,
    first_name: String,
    second_name: String,
    lower_bound: f64,
}

/// A whole-arm swept check (see `detect_swept_whole_arm`); distances None
/// where infinite (no instant in common).
#[derive(IntoPyObject)]
pub(crate) struct SweptArmCheck {
    collides: bool,
    clearance: f64,
    min_distance: Option<f64>,
    min_margin: Option<f64>,
    min_distance_time: f64,
    lower_bound: Option<f64>,
    closest: (usize, usize),
    closest_names: (String, String),
    contacts: Vec<SweptContact>,
}

/// What `detect_swept_whole_arm` returns.
#[derive(IntoPyObject)]
pub(crate) struct SweptWholeArm {
    pair: Option<SweptArmCheck>,
    obstacles: Option<SweptArmCheck>,
}

impl SweptArmCheck {
    /// The check with parts named from `names_first` and `names_second` (the index where a name is missing).
    pub(crate) fn new(d: &ArmSweptDetection, names_first: &[String], names_second: &[String]) -> Self {
        let finite = |v: f64| v.is_finite().then_some(v);
        let name = |v: &[String], i: usize| v.get(i).cloned().unwrap_or_else(|| i.to_string());
        Self {
            collides: d.collides(),
            clearance: d.clearance,
            min_distance: finite(d.min_distance),
            min_margin: finite(d.min_margin()),
            min_distance_time: d.min_distance_time,
            lower_bound: finite(d.lower_bound),
            closest: (d.closest.0, d.closest.1),
            closest_names: (name(names_first, d.closest.0), name(names_second, d.closest.1)),
            contacts: d
                .contacts
                .iter()
                .map(|c| SweptContact {
                    start: c.interval.start,
                    end: c.interval.end,
                    first: c.first,
                    second: c.second,
                    first_name: name(names_first, c.first),
                    second_name: name(names_second, c.second),
                    lower_bound: c.lower_bound,
                })
                .collect(),
        }
    }
}

pub(crate) fn part_names(g: &ArmGeometry) -> Vec<String> {
    g.parts().iter().map(|p| kind_name(p.kind)).collect()
}

/// The whole-arm swept check of arm a on its joint samples
/// against arm b on its own, and against fixed obstacles (dicts as
/// `arm_obstacle_distance`'s), with `clearance` (m) required.
///
/// Arm a: its model `arm_a` (an `Arm`), `geometry_a`, joint vectors `q_a`
/// (N, 6) rad at `start_a` + i `period` (s), base `base_a` (4, 4, world);
/// with `qd_a`, `qdd_a`, `jerk_a` (N, 6) the joints' deviation between set
/// points is bounded from them, else the joints move linearly between set
/// points. Arm b likewise (optional). Before its first sample and after its
/// last an arm rests there.
///
/// Returns {"pair": dict or None, "obstacles": dict or None}, each with
/// collides, clearance, min_distance (m, the least exact distance at the
/// instants of the common grid), min_margin, min_distance_time (s),
/// lower_bound (m, a lower bound of the true distance over the whole span),
/// closest (part indices) and closest_names ("link3", "tool", ...; for
/// obstacles the obstacle's index), and contacts [{start, end, first,
/// second, first_name, second_name, lower_bound}].
#[pyfunction]
#[pyo3(signature = (
    arm_a, geometry_a, q_a, *, period, base_a = None, start_a = 0.0, qd_a = None, qdd_a = None, jerk_a = None,
    arm_b = None, geometry_b = None, q_b = None, base_b = None, start_b = 0.0, qd_b = None, qdd_b = None,
    jerk_b = None, obstacles = None, clearance = 0.0
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn detect_swept_whole_arm<'py>(
    py: Python<'py>,
    arm_a: &PyArm,
    geometry_a: &PyArmGeometry,
    q_a: &Bound<'py, PyAny>,
    period: f64,
    base_a: Option<&Bound<'py, PyAny>>,
    start_a: f64,
    qd_a: Option<&Bound<'py, PyAny>>,
    qdd_a: Option<&Bound<'py, PyAny>>,
    jerk_a: Option<&Bound<'py, PyAny>>,
    arm_b: Option<&PyArm>,
    geometry_b: Option<&PyArmGeometry>,
    q_b: Option<&Bound<'py, PyAny>>,
    base_b: Option<&Bound<'py, PyAny>>,
    start_b: f64,
    qd_b: Option<&Bound<'py, PyAny>>,
    qdd_b: Option<&Bound<'py, PyAny>>,
    jerk_b: Option<&Bound<'py, PyAny>>,
    obstacles: Option<&Bound<'py, PyAny>>,
    clearance: f64,
) -> PyResult<SweptWholeArm> {
    guard(|| {
        let ja = joint_arrays(["q_a", "qd_a", "qdd_a", "jerk_a"], q_a, qd_a, qdd_a, jerk_a)?;
        let pa = base_pose(base_a)?;
        let shapes = obstacle_list(obstacles)?;
        let arm_a = arm_a.shared();
        let track_a = {
            let s = arm_samples(arm_a.as_ref(), &geometry_a.inner, &pa, &ja.samples(), period)
                .map_err(|e| to_py(e, None))?;
            ArmTrack::new(s, period, start_a).map_err(|e| to_py(e, None))?
        };
        let pair = match (arm_b, geometry_b, q_b) {
            (Some(arm_b), Some(gb), Some(q_b)) => {
                let jb = joint_arrays(["q_b", "qd_b", "qdd_b", "jerk_b"], q_b, qd_b, qdd_b, jerk_b)?;
                let pb = base_pose(base_b)?;
                let arm_b = arm_b.shared();
                let s =
                    arm_samples(arm_b.as_ref(), &gb.inner, &pb, &jb.samples(), period).map_err(|e| to_py(e, None))?;
                let track_b = ArmTrack::new(s, period, start_b).map_err(|e| to_py(e, None))?;
                let d = py.detach(|| detect_swept_arms(&track_a, &track_b, clearance)).map_err(|e| to_py(e, None))?;
                Some(SweptArmCheck::new(&d, &part_names(&geometry_a.inner), &part_names(&gb.inner)))
            }
            (None, None, None) => None,
            _ => return Err(InvalidInputError::new_err("give arm_b, geometry_b and q_b together, or none of them")),
        };
        let fixed = if shapes.is_empty() {
            None
        } else {
            let d = py.detach(|| detect_swept_obstacles(&track_a, &shapes, clearance)).map_err(|e| to_py(e, None))?;
            let names: Vec<String> = (0..shapes.len()).map(|i| format!("obstacle {i}")).collect();
            Some(SweptArmCheck::new(&d, &part_names(&geometry_a.inner), &names))
        };
        Ok(SweptWholeArm { pair, obstacles: fixed })
    })
}
