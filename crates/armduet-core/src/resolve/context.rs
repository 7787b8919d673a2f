//! What every alternative shares: the mover's replanning (with a cache of
//! plans already made), the verdict against the obstacles, the search for
//! the least wait, and the judgement against the rules.

use std::collections::HashMap;
use std::sync::Mutex;

use nalgebra::Vector3;

use super::obstacles::Obstacles;
use super::occupancy::{Assessment, JointMotion, Motion};
use super::outcome::{Limit, Planned};
use super::rules::Rules;
pub(crate) use super::sampled::{insert_rest, sampled, with_rest, Sampled};
use super::Mover;
use crate::error::Result;
use crate::plan::{self, path_through, PlanOptions, Trajectory};
use crate::prelude::{Arm, Error};

/// Extra radius (m) of every geometric construction (C2, via points). The
/// constructions touch their enlarged sphere or cylinder exactly, and the
/// new plan's chord deviation, which the swept check adds, differs from the
/// original's that sized them by a fraction of this (about 0.1 mm at 10 ms).
pub(crate) const CONSTRUCTION_PAD: f64 = 1e-3;

/// The longest wait searched (periods): 20,000, i.e. 200 s at 10 ms. Each
/// candidate wait is checked at every servo instant of its span (the full
/// swept check only where that finds no contact), so the search is
/// quadratic in it.
pub const MAX_WAIT_PERIODS: usize = 20_000;

/// When the mover is judged: from `from` (s; -inf: it has always stood at
/// its start) to `hold` s after its arrival (inf: it stays there for good).
/// A move inside a task is bounded on both sides by its neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Start of the judged span (s).
    pub from: f64,
    /// Rest after the arrival still judged (s).
    pub hold: f64,
}

impl Default for Span {
    fn default() -> Self {
        Self { from: f64::NEG_INFINITY, hold: f64::INFINITY }
    }
}

/// Plans of one robot's move already made, by their waypoints: an
/// alternative met again (the same split of l_s, the same detour corner, in
/// another order of the cell's robots) is not replanned. Only for plans from
/// one arm, start joint vector and set of options.
#[derive(Debug, Default)]
pub struct PlanCache {
    plans: Mutex<HashMap<Vec<u64>, std::result::Result<Trajectory, Error>>>,
}

impl PlanCache {
    /// How many plans it holds.
    pub fn len(&self) -> usize {
        self.plans.lock().map_or(0, |m| m.len())
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

fn key(waypoints: &[(Vector3<f64>, Vector3<f64>)]) -> Vec<u64> {
    waypoints.iter().flat_map(|(p, e)| p.iter().chain(e.iter()).map(|v| v.to_bits())).collect()
}

/// Everything the resolver reuses while it tries alternatives.
pub(crate) struct Context<'m, 'a, A: Arm + ?Sized> {
    pub(crate) mover: &'m Mover<'a, A>,
    pub(crate) obstacles: Obstacles<'m>,
    pub(crate) rules: &'m Rules,
    /// The options of every new plan: the original's, from its start joint
    /// vector, with a relaxation that ends at rest on the path.
    pub(crate) options: PlanOptions,
    pub(crate) period: f64,
    pub(crate) deadline: Option<f64>,
    /// The most periods of delay worth trying: beyond it the obstacles have settled.
    pub(crate) max_delay: usize,
    pub(crate) span: Span,
    pub(crate) cache: Option<&'m PlanCache>,
    /// Whether alternatives that cannot be chosen may be left out (see
    /// `timing::family`); the choice is the same either way.
    pub(crate) prune: bool,
}

impl<'m, 'a, A: Arm + ?Sized> Context<'m, 'a, A> {
    /// The context of one resolution: the rules checked, the deadline they
    /// imply, how long a wait is worth searching, and the options of new plans.
    pub(crate) fn new(
        mover: &'m Mover<'a, A>,
        obstacles: Obstacles<'m>,
        rules: &'m Rules,
        span: Span,
        cache: Option<&'m PlanCache>,
    ) -> Result<Self> {
        rules.validate()?;
        let original = mover.original;
        if original.is_empty() {
            return Err(Error::InvalidParameter { name: "original".into(), detail: "has no set points".into() });
        }
        if span.from.is_nan() || span.from > mover.start_time || span.hold.is_nan() || span.hold < 0.0 {
            return Err(Error::InvalidParameter {
                name: "span".into(),
                detail: format!(
                    "must start at or before the move's start {} s and hold >= 0 s after it, got from {} s, hold {} s",
                    mover.start_time, span.from, span.hold
                ),
            });
        }
        let period = original.period;
        let original_arrival = mover.start_time + original.summary.duration;
        let deadline = rules.deadline.or(if rules.may_retime { None } else { Some(original_arrival) });
        if let Some(d) = rules.deadline {
            if d <= mover.start_time {
                return Err(Error::InvalidParameter {
                    name: "deadline".into(),
                    detail: format!("{d} s is not after the robot's start at {} s", mover.start_time),
                });
            }
        }
        // Waits are searched period by period up to the obstacles' settling
        // time, and never beyond MAX_WAIT_PERIODS (a typed "no wait of up to
        // ..." answer then, not an endless search).
        let settle = obstacles.settles_at();
        let max_delay =
            (((settle - mover.start_time) / period).ceil().max(0.0) + 2.0).min(MAX_WAIT_PERIODS as f64) as usize;
        let mut options = mover.options.clone();
        // The robot stands at its original start: keep its joint vector.
        options.start = plan::Start::Joints(original.q[0]);
        if options.relaxation == plan::Relaxation::Printed {
            // Corners need a relaxation that ends at rest on the path.
            options.relaxation = plan::Relaxation::Stop;
        }
        Ok(Self { mover, obstacles, rules, options, period, deadline, max_delay, span, cache, prune: false })
    }

    pub(crate) fn replan(&self, waypoints: &[(Vector3<f64>, Vector3<f64>)]) -> std::result::Result<Trajectory, Error> {
        let plan = || {
            let orientation = self.mover.original.segments[0].orientation;
            let lines = path_through(waypoints, orientation)?;
            plan::plan_path(self.mover.arm, &lines, &self.options)
        };
        let Some(cache) = self.cache else { return plan() };
        let k = key(waypoints);
        if let Some(found) = cache.plans.lock().ok().and_then(|m| m.get(&k).cloned()) {
            return found;
        }
        let made = plan();
        if let Ok(mut m) = cache.plans.lock() {
            m.insert(k, made.clone());
        }
        made
    }

    /// Procedure TS as printed: the original path cut at the traveled
    /// lengths `cuts`, its pieces joined without a stop (thesis method).
    pub(crate) fn replan_joined(&self, cuts: &[f64]) -> std::result::Result<Trajectory, Error> {
        plan::plan_path_joined(self.mover.arm, &self.mover.original.segments, &self.options, cuts)
    }

    pub(crate) fn motion<'s>(&self, s: &'s Sampled, start: f64) -> Motion<'s> {
        Motion {
            centres: &s.centres,
            lengths: &s.lengths,
            start,
            period: self.period,
            deviation: s.deviation,
            from: self.span.from,
            hold: self.span.hold,
            joints: Some(JointMotion { q: &s.q, qd: &s.qd, qdd: &s.qdd, jerk: &s.jerk }),
        }
    }

    pub(crate) fn assess(&self, s: &Sampled, start: f64) -> Result<Assessment> {
        Ok(self.obstacles.assess(&self.motion(s, start))?.0)
    }

    /// A planned alternative with its waits, judged against the rules.
    pub(crate) fn finish(
        &self,
        traj: Trajectory,
        start_periods: usize,
        rest: Option<(usize, usize)>,
        via: Option<(Vector3<f64>, f64)>,
        assessment: Assessment,
    ) -> Planned {
        let t = self.period;
        let (trajectory, wait) = match rest {
            Some((at, n)) if n > 0 => {
                let length = traj.length[at];
                (insert_rest(self.mover.arm, &traj, &self.options, at, n), Some((n as f64 * t, length)))
            }
            _ => (traj, None),
        };
        let start_delay = start_periods as f64 * t;
        let start_time = self.mover.start_time + start_delay;
        let arrival = start_time + trajectory.summary.duration;
        let mut limits = Vec::new();
        if !trajectory.summary.verification.passed() {
            limits.push(Limit::Unverified { violations: trajectory.summary.verification.violations.len() });
        }
        if let Some(allowed) = self.rules.max_start_delay {
            if start_delay > allowed + 1e-9 {
                limits.push(Limit::StartDelay { delay: start_delay, allowed });
            }
        }
        if let Some(deadline) = self.deadline {
            if arrival > deadline + 1e-9 {
                limits.push(Limit::Deadline { arrival, deadline });
            }
        }
        Planned { trajectory, start_time, start_delay, wait, arrival, via, assessment, limits }
    }
}
