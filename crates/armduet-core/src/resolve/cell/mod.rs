//! Three to eight robots in one cell, each with a task of several moves.
//!
//! The thesis coordinates two robots by a priority (Section 2.5): one keeps
//! its plan and the other yields. Here every robot of an order yields to all
//! before it: the first keeps its plan, the second is resolved against the
//! first's timed track, the third against both, and so on ([`task`]). A
//! robot's moves are resolved one after the other, each by every strategy of
//! [`super::resolve`] judged against all earlier robots at once, so the robot
//! may wait before any of its moves, slow down on it or change its path. The
//! order comes from the priorities, or from a search that keeps the smallest
//! makespan ([`order`]: every order up to [`EXHAUSTIVE_UP_TO`] robots, a
//! documented local search above). An order that cannot be completed is an
//! answer: the robot, its move, the robot in its way and why.
//!
//! Beside the result, the same run gives two baselines a cell engineer knows
//! ([`baseline`]): one robot at a time, and interference zones with interlocks.

pub mod baseline;
mod given;
pub mod improve;
pub mod interleave;
pub mod order;
mod retime;
pub mod task;
pub mod timeline;
mod zones;

use std::fmt;
use std::sync::Arc;

use nalgebra::Vector3;

pub use baseline::{interlocks, sequential, Baseline, BaselineFailure};
pub use interleave::interleave;
pub use order::{coordinate, EXHAUSTIVE_UP_TO};
pub use timeline::{TimedMove, Timeline};

use super::{Resolution, Rules, Span};
use crate::error::{Error, Result};
use crate::plan::{PlanOptions, Trajectory};
use crate::prelude::{Arm, Pose};

/// One move of a robot's task, as planned.
#[derive(Debug, Clone)]
pub struct TaskMove<'a> {
    /// The planned trajectory (base frame).
    pub trajectory: &'a Trajectory,
    /// The options it was planned with.
    pub options: PlanOptions,
    /// How long the robot rests after it (s, >= 0): a dwell or a gripper action.
    pub dwell: f64,
    /// It starts no earlier than this (s), if given.
    pub earliest_start: Option<f64>,
    /// Which distinct move this is: repeated cycles give the same move the
    /// same number, so that its replans are shared.
    pub plan: usize,
}

/// A robot of the cell.
#[derive(Debug, Clone)]
pub struct CellRobot<'a> {
    /// Its name, for messages.
    pub name: String,
    /// The arm.
    pub arm: &'a dyn Arm,
    /// Base pose (world).
    pub base: Pose,
    /// Wrist-sphere radius (m).
    pub radius: f64,
    /// When its first move starts (s).
    pub start_time: f64,
    /// Its moves in order (cycles repeated); none for a robot that stands still.
    pub moves: Vec<TaskMove<'a>>,
    /// Where its sphere centre stands (m, world) when it has no moves.
    pub stands_at: Option<Vector3<f64>>,
    /// What it may do when it yields.
    pub rules: Rules,
}

impl CellRobot<'_> {
    /// Its nominal arrival (s): every move at once after the previous and its dwell.
    pub fn nominal_end(&self) -> f64 {
        let mut t = self.start_time;
        for (i, m) in self.moves.iter().enumerate() {
            let start = if i == 0 { t } else { t + self.moves[i - 1].dwell };
            t = m.earliest_start.map_or(start, |e| e.max(start)) + m.trajectory.summary.duration;
        }
        t
    }

    fn validate(&self, index: usize) -> Result<()> {
        let bad = |name: String, detail: String| Err(Error::InvalidParameter { name, detail });
        if !(self.radius > 0.0 && self.radius.is_finite()) {
            return bad(
                format!("robots[{index}].radius"),
                format!("must be a positive length (m), got {}", self.radius),
            );
        }
        if !self.start_time.is_finite() {
            return bad(format!("robots[{index}].start_time"), format!("must be finite (s), got {}", self.start_time));
        }
        if self.moves.is_empty() && self.stands_at.is_none() {
            return bad(format!("robots[{index}]"), "has no moves and no standing position".into());
        }
        for (i, m) in self.moves.iter().enumerate() {
            if m.trajectory.is_empty() {
                return bad(format!("robots[{index}].moves[{i}]"), "has no set points".into());
            }
            if !(m.dwell >= 0.0 && m.dwell.is_finite()) {
                return bad(
                    format!("robots[{index}].moves[{i}].dwell"),
                    format!("must be finite and >= 0 (s), got {}", m.dwell),
                );
            }
            if (m.trajectory.period - self.moves[0].trajectory.period).abs() > 1e-12 {
                return bad(
                    format!("robots[{index}].moves[{i}]"),
                    format!(
                        "period {} s differs from the first move's {} s",
                        m.trajectory.period, self.moves[0].trajectory.period
                    ),
                );
            }
        }
        self.rules.validate()
    }
}

/// How the order of the robots is found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OrderSearch {
    /// The given order (indices of the robots; the first keeps its plan),
    /// then, if it cannot be completed, the others until one can.
    FirstSolved(Vec<usize>),
    /// The given order and the others, keeping the smallest makespan.
    Best(Vec<usize>),
}

/// Settings of [`coordinate`].
#[derive(Debug, Clone, PartialEq)]
pub struct CellSettings {
    /// Swept margin required beyond touching (m, >= 0).
    pub clearance: f64,
    /// The order.
    pub search: OrderSearch,
    /// Above [`EXHAUSTIVE_UP_TO`] robots: the most orders the local search evaluates.
    pub max_orders: usize,
}

/// The resolution of one move of one robot against the robots before it.
#[derive(Debug, Clone)]
pub struct MoveResolution {
    /// The move (index in the robot's task).
    pub move_index: usize,
    /// The robots it was resolved against (indices in the cell).
    pub obstacles: Vec<usize>,
    /// When it judged the move (see [`Span`]).
    pub span: Span,
    /// What the resolver found.
    pub resolution: Resolution,
}

/// One robot resolved against the robots before it in an order.
#[derive(Debug, Clone)]
pub struct RobotOutcome {
    /// The robot (index in the cell).
    pub robot: usize,
    /// Every move resolution made, in order (a move retried after a failure
    /// of the next one appears twice).
    pub resolutions: Vec<MoveResolution>,
    /// Moves (first, last) that found no plan alone and went together after
    /// one wait (s) before the first, unchanged.
    pub chunks: Vec<(usize, usize, f64)>,
    /// Its timed task, when every move found a plan.
    pub timeline: Option<Timeline>,
    /// Why not, otherwise.
    pub failure: Option<Failure>,
}

/// Why an order cannot be completed.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// The robot that finds no plan (index in the cell).
    pub robot: usize,
    /// Its move, if it has moves.
    pub move_index: Option<usize>,
    /// The robot in its way (index in the cell), if one is.
    pub blocking: Option<usize>,
    /// Whether that robot is at rest for good when the move is to start, so
    /// that no wait could help.
    pub settled: bool,
    /// What happened.
    pub kind: FailureKind,
}

/// What happened to a [`Failure`].
#[derive(Debug, Clone, PartialEq)]
pub enum FailureKind {
    /// The resolver found no admissible alternative; its reason.
    Unresolved(String),
    /// A robot that stands still is in the way of an earlier robot (margin, m).
    Standing {
        /// The swept margin beyond the clearance (m, negative).
        margin: f64,
    },
    /// The move cannot start before its share of the robot's deadline (s).
    Deadline {
        /// When the move could start at the earliest (s).
        start: f64,
        /// The latest arrival of the move that still lets the task meet the deadline (s).
        latest_arrival: f64,
    },
}

impl fmt::Display for FailureKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FailureKind::Unresolved(why) => f.write_str(why),
            FailureKind::Standing { margin } => write!(
                f,
                "it stands still in the way of an earlier robot (swept margin {:.1} mm); nothing it may do helps",
                margin * 1e3
            ),
            FailureKind::Deadline { start, latest_arrival } => write!(
                f,
                "it can start the move at {start:.2} s at the earliest, but must arrive by {latest_arrival:.2} s for the task to meet its deadline"
            ),
        }
    }
}

/// One order of the robots, resolved as far as it goes.
#[derive(Debug, Clone)]
pub struct OrderOutcome {
    /// The robots in order (indices in the cell); the first keeps its plan.
    pub order: Vec<usize>,
    /// Each robot's outcome, in order, up to the first that failed.
    pub robots: Vec<Arc<RobotOutcome>>,
    /// The latest arrival (s), when every robot found a plan.
    pub makespan: Option<f64>,
    /// The first failure, otherwise.
    pub failure: Option<Failure>,
    /// How the schedule was made.
    pub kind: ScheduleKind,
}

/// How an [`OrderOutcome`] was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScheduleKind {
    /// Robot after robot in the order, each against all before it.
    Order,
    /// The best schedule found, each robot resolved again against all the
    /// others ([`order`]), or with its waits improved ([`improve`]).
    Refined,
    /// Moves interleaved first come first served, ties by the order ([`interleave()`]).
    Interleaved,
}

impl OrderOutcome {
    /// Every robot's timeline, by robot index (None for those not reached).
    pub fn timelines(&self, n: usize) -> Vec<Option<&Timeline>> {
        let mut out = vec![None; n];
        for r in &self.robots {
            out[r.robot] = r.timeline.as_ref();
        }
        out
    }
}

/// The swept check of two robots' final tracks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairMargin {
    /// The two robots (indices in the cell).
    pub robots: (usize, usize),
    /// Smallest centre distance less r1 + r2 and both chord deviations (m).
    pub margin: f64,
    /// Smallest centre distance (m).
    pub min_distance: f64,
    /// When (s).
    pub at: f64,
}

/// What [`coordinate`] found.
#[derive(Debug, Clone)]
pub struct CellResolution {
    /// Every order tried, in the order tried.
    pub orders: Vec<OrderOutcome>,
    /// The order kept (the smallest makespan, or the first solved), if any.
    pub kept: Option<usize>,
    /// No order can finish before this (s): every robot's nominal arrival.
    pub lower_bound: f64,
    /// Every pair's swept margin on the kept order's tracks.
    pub pairs: Vec<PairMargin>,
}

impl CellResolution {
    /// The kept order.
    pub fn best(&self) -> Option<&OrderOutcome> {
        self.kept.map(|i| &self.orders[i])
    }

    /// Whether every order failed with the robot in the way at rest for
    /// good: the robots block each other whatever the order.
    pub fn deadlock(&self) -> bool {
        self.kept.is_none()
            && !self.orders.is_empty()
            && self.orders.iter().all(|o| o.failure.as_ref().is_some_and(|f| f.settled))
    }
}
