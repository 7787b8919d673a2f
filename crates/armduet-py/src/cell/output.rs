//! What the coordination of a cell returns to Python: every order tried (its
//! robots' outcomes each once, by number), the kept one, the pair margins and
//! the baselines. Robots appear by name.

use std::collections::HashMap;
use std::sync::Arc;

use armduet_core::plan::PlanOptions;
use armduet_core::resolve::cell::{self, Baseline, Failure, RobotOutcome};
use pyo3::prelude::*;

use super::Found;
use crate::convert::NamedValues;
use crate::plan::PyTrajectory;
use crate::resolve::{CandidateOut, GeometryOut, ResolutionOut, WindowOut};

/// Why a robot's task (or an order) could not be completed.
#[derive(IntoPyObject)]
pub(crate) struct FailureOut {
    robot: String,
    #[pyo3(item("move"))]
    move_index: Option<usize>,
    blocking: Option<String>,
    settled: bool,
    kind: &'static str,
    reason: String,
}

impl FailureOut {
    fn new(f: &Failure, names: &[String]) -> Self {
        Self {
            robot: names[f.robot].clone(),
            move_index: f.move_index,
            blocking: f.blocking.map(|b| names[b].clone()),
            settled: f.settled,
            kind: match f.kind {
                cell::FailureKind::Unresolved(_) => "unresolved",
                cell::FailureKind::Standing { .. } => "standing",
                cell::FailureKind::Deadline { .. } => "deadline",
            },
            reason: f.kind.to_string(),
        }
    }
}

/// One move's resolution against the robots before it: the keys of
/// `ResolutionOut`, then which move, against whom, and the span it holds.
#[derive(IntoPyObject)]
pub(crate) struct MoveResolutionOut {
    case: u8,
    conflict: bool,
    window: Option<WindowOut>,
    window_delay: Option<f64>,
    chosen: Option<usize>,
    reason: Option<String>,
    geometry: Option<GeometryOut>,
    candidates: Vec<CandidateOut>,
    #[pyo3(item("move"))]
    move_index: usize,
    obstacles: Vec<String>,
    blocking: Option<String>,
    span_from: Option<f64>,
    span_hold: Option<f64>,
}

/// One move of a resolved timeline; `trajectory` None outside the kept order.
#[derive(IntoPyObject)]
pub(crate) struct TimedMoveOut {
    trajectory: Option<Py<PyTrajectory>>,
    start: f64,
    earliest: f64,
    arrival: f64,
    wait: f64,
    strategy: String,
    deviation: f64,
    wait_inside: Option<f64>,
    wait_inside_length: Option<f64>,
}

/// A robot's resolved timeline.
#[derive(IntoPyObject)]
pub(crate) struct TimelineOut {
    moves: Vec<TimedMoveOut>,
    start: f64,
    end: f64,
    deviation: f64,
}

/// One robot's outcome within an order.
#[derive(IntoPyObject)]
pub(crate) struct OutcomeOut {
    robot: String,
    resolutions: Vec<MoveResolutionOut>,
    chunks: Vec<(usize, usize, f64)>,
    timeline: Option<TimelineOut>,
    failure: Option<FailureOut>,
}

impl OutcomeOut {
    fn new(
        py: Python<'_>,
        o: &RobotOutcome,
        names: &[String],
        options: &[Vec<PlanOptions>],
        with_trajectories: bool,
    ) -> PyResult<Self> {
        let opts = &options[o.robot];
        let resolutions = o
            .resolutions
            .iter()
            .map(|r| {
                let res = ResolutionOut::new(py, &r.resolution, with_trajectories.then(|| &opts[r.move_index]))?;
                Ok(MoveResolutionOut {
                    case: res.case,
                    conflict: res.conflict,
                    window: res.window,
                    window_delay: res.window_delay,
                    chosen: res.chosen,
                    reason: res.reason,
                    geometry: res.geometry,
                    candidates: res.candidates,
                    move_index: r.move_index,
                    obstacles: r.obstacles.iter().map(|&i| names[i].clone()).collect(),
                    blocking: r.obstacles.get(r.resolution.blocking).map(|&i| names[i].clone()),
                    span_from: r.span.from.is_finite().then_some(r.span.from),
                    span_hold: r.span.hold.is_finite().then_some(r.span.hold),
                })
            })
            .collect::<PyResult<_>>()?;
        let timeline = match &o.timeline {
            None => None,
            Some(t) => {
                let moves = t
                    .moves
                    .iter()
                    .enumerate()
                    .map(|(i, m)| {
                        Ok(TimedMoveOut {
                            trajectory: with_trajectories
                                .then(|| {
                                    Py::new(py, PyTrajectory { inner: m.trajectory.clone(), options: opts[i].clone() })
                                })
                                .transpose()?,
                            start: m.start,
                            earliest: m.earliest,
                            arrival: m.arrival,
                            wait: m.wait(),
                            strategy: m.strategy.name(),
                            deviation: m.deviation,
                            wait_inside: m.wait_inside.map(|w| w.0),
                            wait_inside_length: m.wait_inside.map(|w| w.1),
                        })
                    })
                    .collect::<PyResult<_>>()?;
                Some(TimelineOut { moves, start: t.track.start(), end: t.end(), deviation: t.deviation })
            }
        };
        Ok(Self {
            robot: names[o.robot].clone(),
            resolutions,
            chunks: o.chunks.clone(),
            timeline,
            failure: o.failure.as_ref().map(|f| FailureOut::new(f, names)),
        })
    }
}

/// One order tried: its robots, their outcomes (indices into `outcomes`), the makespan.
#[derive(IntoPyObject)]
pub(crate) struct OrderOut {
    order: Vec<String>,
    outcomes: Vec<usize>,
    makespan: Option<f64>,
    kind: &'static str,
    failure: Option<FailureOut>,
}

/// The least margin between two robots of the kept schedule.
#[derive(IntoPyObject)]
pub(crate) struct PairOut {
    robots: [String; 2],
    margin: f64,
    min_distance: f64,
    at: f64,
}

/// A baseline schedule (one robot at a time, or interlocks): waits by robot name.
#[derive(IntoPyObject)]
pub(crate) struct BaselineOut {
    makespan: Option<f64>,
    order: Vec<String>,
    waits: NamedValues,
    clear: bool,
    failure: Option<String>,
}

impl BaselineOut {
    fn new(b: &Baseline, names: &[String]) -> Self {
        Self {
            makespan: b.makespan,
            order: b.order.iter().map(|&i| names[i].clone()).collect(),
            waits: NamedValues(b.waits.iter().enumerate().map(|(i, &w)| (names[i].clone(), w)).collect()),
            clear: b.failure.is_none(),
            failure: b.failure.as_ref().map(|f| f.to_string()),
        }
    }
}

/// What `resolve_cell` returns.
#[derive(IntoPyObject)]
pub(crate) struct CellOut {
    orders: Vec<OrderOut>,
    outcomes: Vec<OutcomeOut>,
    kept: Option<usize>,
    lower_bound: f64,
    deadlock: bool,
    pairs: Vec<PairOut>,
    sequential: Option<BaselineOut>,
    interlocks: Option<BaselineOut>,
}

impl CellOut {
    pub(super) fn new(py: Python<'_>, found: &Found, names: &[String], options: &[Vec<PlanOptions>]) -> PyResult<Self> {
        let res = &found.cell;
        // Orders share the outcomes of their first robots: each outcome once, by
        // number; trajectories only for the kept order (or the first, if none).
        let shown: Vec<*const RobotOutcome> =
            res.orders.get(res.kept.unwrap_or(0)).map_or_else(Vec::new, |o| o.robots.iter().map(Arc::as_ptr).collect());
        let mut index: HashMap<*const RobotOutcome, usize> = HashMap::new();
        let mut outcomes = Vec::new();
        let mut orders = Vec::new();
        for o in &res.orders {
            let mut ids = Vec::new();
            for r in &o.robots {
                let key = Arc::as_ptr(r);
                let id = match index.get(&key) {
                    Some(&id) => id,
                    None => {
                        let id = outcomes.len();
                        outcomes.push(OutcomeOut::new(py, r, names, options, shown.contains(&key))?);
                        index.insert(key, id);
                        id
                    }
                };
                ids.push(id);
            }
            orders.push(OrderOut {
                order: o.order.iter().map(|&i| names[i].clone()).collect(),
                outcomes: ids,
                makespan: o.makespan,
                kind: match o.kind {
                    cell::ScheduleKind::Order => "order",
                    cell::ScheduleKind::Refined => "refined",
                    cell::ScheduleKind::Interleaved => "interleaved",
                },
                failure: o.failure.as_ref().map(|f| FailureOut::new(f, names)),
            });
        }
        Ok(Self {
            orders,
            outcomes,
            kept: res.kept,
            lower_bound: res.lower_bound,
            deadlock: res.deadlock(),
            pairs: res
                .pairs
                .iter()
                .map(|p| PairOut {
                    robots: [names[p.robots.0].clone(), names[p.robots.1].clone()],
                    margin: p.margin,
                    min_distance: p.min_distance,
                    at: p.at,
                })
                .collect(),
            sequential: found.sequential.as_ref().map(|b| BaselineOut::new(b, names)),
            interlocks: found.interlocks.as_ref().map(|b| BaselineOut::new(b, names)),
        })
    }
}
