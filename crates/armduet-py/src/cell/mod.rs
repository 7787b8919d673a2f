//! Coordination of a cell's robots (three to eight, each with a task of
//! several moves) for Python. Conversions only; the procedures live in
//! `armduet_core::resolve::cell`.
//!
//! Units: m, s, rad; world-frame points.

use std::sync::Arc;

use armduet_core::plan::{PlanOptions, Trajectory};
use armduet_core::pose::Pose;
use armduet_core::prelude::Arm;
use armduet_core::resolve::cell::{self, Baseline, CellResolution, CellRobot, CellSettings, OrderSearch, TaskMove};
use armduet_core::resolve::Rules;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{mat3, vec3};
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::plan::PyTrajectory;
use crate::robot::PyArm;

mod output;

use output::CellOut;

struct MoveIn {
    trajectory: Trajectory,
    options: PlanOptions,
    dwell: f64,
    earliest_start: Option<f64>,
    plan: usize,
}

struct RobotIn {
    name: String,
    arm: Arc<dyn Arm>,
    base: Pose,
    radius: f64,
    start_time: f64,
    moves: Vec<MoveIn>,
    stands_at: Option<nalgebra::Vector3<f64>>,
    rules: Rules,
}

fn need<'py>(d: &Bound<'py, PyDict>, key: &str, what: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(key)?.ok_or_else(|| InvalidInputError::new_err(format!("{what}: missing key {key:?}")))
}

fn opt<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str, default: T) -> PyResult<T> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => v.extract::<T>().map_err(Into::into),
        _ => Ok(default),
    }
}

fn robot_in(d: &Bound<'_, PyDict>, index: usize) -> PyResult<RobotIn> {
    let what = format!("robots[{index}]");
    let name: String = need(d, "name", &what)?.extract()?;
    let model = need(d, "model", &what)?;
    let arm = model.extract::<PyRef<'_, PyArm>>()?.shared();
    let position = vec3("base_position", &need(d, "base_position", &what)?)?;
    let rotation = mat3("base_rotation", &need(d, "base_rotation", &what)?)?;
    armduet_core::pose::check_rotation("base_rotation", &rotation).py()?;
    let mut moves = Vec::new();
    for (j, m) in need(d, "moves", &what)?.cast::<PyList>()?.iter().enumerate() {
        let m = m.cast::<PyDict>()?;
        let t = need(m, "trajectory", &format!("{what}.moves[{j}]"))?;
        let t = t.extract::<PyRef<'_, PyTrajectory>>()?;
        moves.push(MoveIn {
            trajectory: t.inner.clone(),
            options: t.options.clone(),
            dwell: opt(m, "dwell", 0.0)?,
            earliest_start: opt(m, "earliest_start", None)?,
            plan: opt(m, "plan", j)?,
        });
    }
    let stands_at = match d.get_item("stands_at")? {
        Some(v) if !v.is_none() => Some(vec3("stands_at", &v)?),
        _ => None,
    };
    let rules = Rules {
        may_retime: opt(d, "may_retime", true)?,
        may_change_path: opt(d, "may_change_path", false)?,
        may_reduce_speed: opt(d, "may_reduce_speed", true)?,
        max_start_delay: opt(d, "max_start_delay", None)?,
        deadline: opt(d, "deadline", None)?,
        max_segments: opt(d, "max_segments", 3)?,
        bisections: opt(d, "bisections", 6)?,
        detour_allowance: opt(d, "detour_allowance", 0.02)?,
    };
    Ok(RobotIn {
        name,
        arm,
        base: Pose { position, rotation },
        radius: need(d, "radius", &what)?.extract()?,
        start_time: opt(d, "start_time", 0.0)?,
        moves,
        stands_at,
        rules,
    })
}

/// What the coordination of a cell returns: every order tried, the kept
/// one, and the baselines.
pub(crate) struct Found {
    pub(crate) cell: CellResolution,
    pub(crate) sequential: Option<Baseline>,
    pub(crate) interlocks: Option<Baseline>,
}

/// Coordinates the robots of a cell (thesis Sections 2.5 and 4.4, extended to
/// N robots with tasks): each robot of an order is resolved against all before
/// it, move by move. `robots`: dicts with `name`, `model`, `base_position`
/// (3,), `base_rotation` (3, 3), `radius` (m), `start_time` (s), `moves` (a
/// list of dicts with `trajectory`, `dwell` s, `earliest_start` s or None,
/// `plan`: the distinct move's number), `stands_at` (3,) for a robot without
/// moves, and its rules (`may_retime`, `may_change_path`, `may_reduce_speed`,
/// `max_start_delay`, `deadline`, `max_segments`, `bisections`,
/// `detour_allowance`). `order`: robot indices, the first keeps its plan;
/// `search`: "first_solved" (that order, then others until one is
/// complete) or "best" (the smallest makespan); `max_orders`: the local
/// search's budget above four robots; `baselines`: also run one robot at a
/// time and interference zones with interlocks. "No order works" is an answer
/// (`kept` None, a failure per order), not an exception.
#[pyfunction]
#[pyo3(signature = (robots, *, order, search = "first_solved", clearance = 1e-3, max_orders = 32, baselines = true))]
pub(crate) fn resolve_cell<'py>(
    py: Python<'py>,
    robots: Vec<Bound<'py, PyDict>>,
    order: Vec<usize>,
    search: &str,
    clearance: f64,
    max_orders: usize,
    baselines: bool,
) -> PyResult<CellOut> {
    guard(|| {
        let inputs: Vec<RobotIn> = robots.iter().enumerate().map(|(i, d)| robot_in(d, i)).collect::<PyResult<_>>()?;
        let search = match search {
            "first_solved" => OrderSearch::FirstSolved(order),
            "best" => OrderSearch::Best(order),
            other => {
                return Err(InvalidInputError::new_err(format!(
                    "search must be \"first_solved\" or \"best\", got {other:?}"
                )))
            }
        };
        let settings = CellSettings { clearance, search, max_orders };
        let found = py
            .detach(|| -> armduet_core::error::Result<Found> {
                let cell_robots: Vec<CellRobot<'_>> = inputs
                    .iter()
                    .map(|r| CellRobot {
                        name: r.name.clone(),
                        arm: r.arm.as_ref(),
                        base: r.base,
                        radius: r.radius,
                        start_time: r.start_time,
                        moves: r
                            .moves
                            .iter()
                            .map(|m| TaskMove {
                                trajectory: &m.trajectory,
                                options: m.options.clone(),
                                dwell: m.dwell,
                                earliest_start: m.earliest_start,
                                plan: m.plan,
                            })
                            .collect(),
                        stands_at: r.stands_at,
                        rules: r.rules.clone(),
                    })
                    .collect();
                let res = cell::coordinate(&cell_robots, &settings)?;
                let (sequential, interlocks) = if baselines {
                    let preferred = match &settings.search {
                        OrderSearch::FirstSolved(p) | OrderSearch::Best(p) => p.clone(),
                    };
                    let mut orders: Vec<Vec<usize>> = res.best().map(|o| vec![o.order.clone()]).unwrap_or_default();
                    for o in std::iter::once(&preferred).chain(res.orders.iter().map(|o| &o.order)) {
                        if !orders.contains(o) {
                            orders.push(o.clone());
                        }
                    }
                    (
                        Some(cell::sequential(&cell_robots, &orders, clearance)?),
                        Some(cell::interlocks(&cell_robots, &preferred, clearance)?),
                    )
                } else {
                    (None, None)
                };
                Ok(Found { cell: res, sequential, interlocks })
            })
            .py()?;
        let names: Vec<String> = inputs.iter().map(|r| r.name.clone()).collect();
        let options: Vec<Vec<PlanOptions>> =
            inputs.iter().map(|r| r.moves.iter().map(|m| m.options.clone()).collect()).collect();
        CellOut::new(py, &found, &names, &options)
    })
}
