//! Coordination of a cell's robots (three to eight, each with a task of
//! several moves) for Python. Conversions only; the procedures live in
//! `armduet_core::schedule::cell`.
//!
//! Units: m, s, rad; world-frame points.

use std::collections::HashMap;
use std::sync::Arc;

use armduet_core::plan::{PlanOptions, Trajectory};
use armduet_core::pose::Pose;
use armduet_core::prelude::Arm;
use armduet_core::schedule::cell::{
    self, Baseline, CellResolution, CellRobot, CellSettings, Failure, OrderSearch, RobotOutcome, TaskMove,
};
use armduet_core::schedule::Rules;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{mat3, vec3};
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::plan::PyTrajectory;
use crate::robot::PyArm;
use crate::schedule::resolution_dict;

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
struct Found {
    cell: CellResolution,
    sequential: Option<Baseline>,
    interlocks: Option<Baseline>,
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
) -> PyResult<Bound<'py, PyDict>> {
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
        cell_dict(py, &found, &names, &options)
    })
}

fn failure_dict<'py>(py: Python<'py>, f: &Failure, names: &[String]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("robot", &names[f.robot])?;
    d.set_item("move", f.move_index)?;
    d.set_item("blocking", f.blocking.map(|b| names[b].clone()))?;
    d.set_item("settled", f.settled)?;
    d.set_item(
        "kind",
        match f.kind {
            cell::FailureKind::Unresolved(_) => "unresolved",
            cell::FailureKind::Standing { .. } => "standing",
            cell::FailureKind::Deadline { .. } => "deadline",
        },
    )?;
    d.set_item("reason", f.kind.to_string())?;
    Ok(d)
}

fn outcome_dict<'py>(
    py: Python<'py>,
    o: &RobotOutcome,
    names: &[String],
    options: &[Vec<PlanOptions>],
    with_trajectories: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("robot", &names[o.robot])?;
    let opts = &options[o.robot];
    let list = PyList::empty(py);
    for r in &o.resolutions {
        let rd = resolution_dict(py, &r.resolution, with_trajectories.then(|| &opts[r.move_index]))?;
        rd.set_item("move", r.move_index)?;
        rd.set_item("obstacles", r.obstacles.iter().map(|&i| names[i].clone()).collect::<Vec<_>>())?;
        rd.set_item("blocking", r.obstacles.get(r.resolution.blocking).map(|&i| names[i].clone()))?;
        rd.set_item("span_from", r.span.from.is_finite().then_some(r.span.from))?;
        rd.set_item("span_hold", r.span.hold.is_finite().then_some(r.span.hold))?;
        list.append(rd)?;
    }
    d.set_item("resolutions", list)?;
    d.set_item("chunks", o.chunks.iter().map(|&(a, b, w)| (a, b, w)).collect::<Vec<_>>())?;
    match &o.timeline {
        None => d.set_item("timeline", py.None())?,
        Some(t) => {
            let moves = PyList::empty(py);
            for (i, m) in t.moves.iter().enumerate() {
                let md = PyDict::new(py);
                if with_trajectories {
                    md.set_item(
                        "trajectory",
                        Py::new(py, PyTrajectory { inner: m.trajectory.clone(), options: opts[i].clone() })?,
                    )?;
                }
                md.set_item("start", m.start)?;
                md.set_item("earliest", m.earliest)?;
                md.set_item("arrival", m.arrival)?;
                md.set_item("wait", m.wait())?;
                md.set_item("strategy", m.strategy.name())?;
                md.set_item("deviation", m.deviation)?;
                md.set_item("wait_inside", m.wait_inside.map(|w| w.0))?;
                md.set_item("wait_inside_length", m.wait_inside.map(|w| w.1))?;
                moves.append(md)?;
            }
            let td = PyDict::new(py);
            td.set_item("moves", moves)?;
            td.set_item("start", t.track.start())?;
            td.set_item("end", t.end())?;
            td.set_item("deviation", t.deviation)?;
            d.set_item("timeline", td)?;
        }
    }
    d.set_item("failure", o.failure.as_ref().map(|f| failure_dict(py, f, names)).transpose()?)?;
    Ok(d)
}

fn baseline_dict<'py>(py: Python<'py>, b: &Baseline, names: &[String]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("makespan", b.makespan)?;
    d.set_item("order", b.order.iter().map(|&i| names[i].clone()).collect::<Vec<_>>())?;
    let waits = PyDict::new(py);
    for (i, w) in b.waits.iter().enumerate() {
        waits.set_item(&names[i], w)?;
    }
    d.set_item("waits", waits)?;
    d.set_item("clear", b.failure.is_none())?;
    d.set_item("failure", b.failure.as_ref().map(|f| f.to_string()))?;
    Ok(d)
}

fn cell_dict<'py>(
    py: Python<'py>,
    found: &Found,
    names: &[String],
    options: &[Vec<PlanOptions>],
) -> PyResult<Bound<'py, PyDict>> {
    let res = &found.cell;
    // Orders share the outcomes of their first robots: each outcome once, by
    // number; trajectories only for the kept order (or the first, if none).
    let shown: Vec<*const RobotOutcome> =
        res.orders.get(res.kept.unwrap_or(0)).map_or_else(Vec::new, |o| o.robots.iter().map(Arc::as_ptr).collect());
    let mut index: HashMap<*const RobotOutcome, usize> = HashMap::new();
    let outcomes = PyList::empty(py);
    let orders = PyList::empty(py);
    for o in &res.orders {
        let mut ids = Vec::new();
        for r in &o.robots {
            let key = Arc::as_ptr(r);
            let id = match index.get(&key) {
                Some(&id) => id,
                None => {
                    let id = outcomes.len();
                    outcomes.append(outcome_dict(py, r, names, options, shown.contains(&key))?)?;
                    index.insert(key, id);
                    id
                }
            };
            ids.push(id);
        }
        let od = PyDict::new(py);
        od.set_item("order", o.order.iter().map(|&i| names[i].clone()).collect::<Vec<_>>())?;
        od.set_item("outcomes", ids)?;
        od.set_item("makespan", o.makespan)?;
        od.set_item(
            "kind",
            match o.kind {
                cell::ScheduleKind::Order => "order",
                cell::ScheduleKind::Refined => "refined",
                cell::ScheduleKind::Interleaved => "interleaved",
            },
        )?;
        od.set_item("failure", o.failure.as_ref().map(|f| failure_dict(py, f, names)).transpose()?)?;
        orders.append(od)?;
    }
    let d = PyDict::new(py);
    d.set_item("orders", orders)?;
    d.set_item("outcomes", outcomes)?;
    d.set_item("kept", res.kept)?;
    d.set_item("lower_bound", res.lower_bound)?;
    d.set_item("deadlock", res.deadlock())?;
    let pairs = PyList::empty(py);
    for p in &res.pairs {
        let pd = PyDict::new(py);
        pd.set_item("robots", [names[p.robots.0].clone(), names[p.robots.1].clone()])?;
        pd.set_item("margin", p.margin)?;
        pd.set_item("min_distance", p.min_distance)?;
        pd.set_item("at", p.at)?;
        pairs.append(pd)?;
    }
    d.set_item("pairs", pairs)?;
    d.set_item("sequential", found.sequential.as_ref().map(|b| baseline_dict(py, b, names)).transpose()?)?;
    d.set_item("interlocks", found.interlocks.as_ref().map(|b| baseline_dict(py, b, names)).transpose()?)?;
    Ok(d)
}
