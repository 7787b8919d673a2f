//! The order of the robots: the priority order, or a search for the
//! smallest makespan.
//!
//! Up to [`EXHAUSTIVE_UP_TO`] moving robots every order is tried. Above, a
//! local search (documented in the README's "Cells" section): the priority
//! order and the longest-task-first order are evaluated, then, from the best
//! so far, every swap of two neighbours in the order; the best improving swap
//! is taken and the search goes on, until no swap improves or
//! [`CellSettings::max_orders`] orders have been evaluated. Robots that stand
//! still come first in every order (they cannot yield). A robot's resolution
//! against the same earlier robots with the same timelines is made once and
//! shared by every order that meets it (`Search::evaluate`), and an order
//! that reaches the lower bound (every robot's nominal arrival) ends the
//! search.
//!
//! When searching, the moves of all robots interleaved first come first
//! served ([`super::interleave()`]) are tried too, ties broken by the
//! preferred order and by each of the [`INTERLEAVE_ORDERS`] shortest robot
//! orders, and the best schedule is then refined ([`REFINE_ROUNDS`]). With a given order, the interleaved
//! schedule is the last resort when no robot order can be completed. When
//! none can and these interleaved schedules fail too, the other priorities
//! are tried (every one up to [`EXHAUSTIVE_UP_TO`] moving robots; above, the
//! preferred order's rotations) until one completes: in a cell where every
//! robot order leaves a robot resting where a later one must pass, the robot
//! in the way often gets out of it when it takes its turn later.

use std::collections::HashMap;
use std::sync::Arc;

use super::interleave::{interleave_shared, MoveMemo};
use super::task::{period_of, resolve_task};
use super::timeline::Timeline;
use super::{
    CellResolution, CellRobot, CellSettings, OrderOutcome, OrderSearch, PairMargin, RobotOutcome, ScheduleKind,
};
use crate::collide::detect_swept;
use crate::error::{Error, Result};
use crate::resolve::PlanCache;

/// Every order is tried up to this many moving robots (4! = 24 orders).
pub const EXHAUSTIVE_UP_TO: usize = 4;

/// The most robots of a cell.
pub const MAX_ROBOTS: usize = 8;

/// Coordinates the robots of a cell: orders tried as `settings` say, each
/// robot of an order resolved against all before it.
///
/// # Errors
/// Invalid input (not the absence of a solution, which is an answer:
/// [`CellResolution::kept`] None and a failure per order).
pub fn coordinate(robots: &[CellRobot<'_>], settings: &CellSettings) -> Result<CellResolution> {
    let n = robots.len();
    if !(1..=MAX_ROBOTS).contains(&n) {
        return Err(Error::InvalidParameter {
            name: "robots".into(),
            detail: format!("a cell has 1 to {MAX_ROBOTS} robots, got {n}"),
        });
    }
    if !(settings.clearance >= 0.0 && settings.clearance.is_finite()) {
        return Err(Error::InvalidParameter {
            name: "clearance".into(),
            detail: format!("must be finite and >= 0 (m), got {}", settings.clearance),
        });
    }
    for (i, r) in robots.iter().enumerate() {
        r.validate(i)?;
    }
    let period = period_of(robots);
    if let Some((i, _)) = robots
        .iter()
        .enumerate()
        .find(|(_, r)| r.moves.first().is_some_and(|m| (m.trajectory.period - period).abs() > 1e-12))
    {
        return Err(Error::InvalidParameter {
            name: format!("robots[{i}]"),
            detail: format!("its servo period differs from the cell's {period} s"),
        });
    }
    let preferred = match &settings.search {
        OrderSearch::FirstSolved(p) | OrderSearch::Best(p) => p,
    };
    let mut sorted = preferred.clone();
    sorted.sort_unstable();
    if sorted != (0..n).collect::<Vec<_>>() {
        return Err(Error::InvalidParameter {
            name: "order".into(),
            detail: format!("must name each of the {n} robots once (indices 0..{n}), got {preferred:?}"),
        });
    }
    let standing: Vec<usize> = preferred.iter().copied().filter(|&i| robots[i].moves.is_empty()).collect();
    let moving: Vec<usize> = preferred.iter().copied().filter(|&i| !robots[i].moves.is_empty()).collect();
    let lower_bound =
        robots.iter().filter(|r| !r.moves.is_empty()).map(CellRobot::nominal_end).fold(f64::NEG_INFINITY, f64::max);
    let first_only = matches!(settings.search, OrderSearch::FirstSolved(_));
    let mut search = Search {
        robots,
        clearance: settings.clearance,
        caches: robots
            .iter()
            .map(|r| (0..=r.moves.iter().map(|m| m.plan).max().unwrap_or(0)).map(|_| PlanCache::default()).collect())
            .collect(),
        memo: HashMap::new(),
        timelines: vec![Vec::new(); n],
        orders: Vec::new(),
    };
    let full = |m: &[usize]| standing.iter().chain(m.iter()).copied().collect::<Vec<_>>();
    let done = |s: &Search<'_, '_>| {
        s.orders.last().and_then(|o: &OrderOutcome| o.makespan).is_some_and(|t| first_only || t <= lower_bound + 1e-9)
    };
    if moving.len() <= EXHAUSTIVE_UP_TO {
        for perm in permutations(moving.len()) {
            let order = full(&perm.iter().map(|&k| moving[k]).collect::<Vec<_>>());
            search.evaluate(&order)?;
            if done(&search) {
                break;
            }
        }
    } else {
        // Seeds: the preferred order, and the longest nominal task first.
        let mut longest = moving.clone();
        longest.sort_by(|&a, &b| robots[b].nominal_end().total_cmp(&robots[a].nominal_end()));
        let budget = settings.max_orders.max(2);
        let mut best: Option<(f64, Vec<usize>)> = None;
        for seed in [moving.clone(), longest] {
            if search.orders.iter().any(|o| o.order == full(&seed)) {
                continue;
            }
            let t = search.evaluate(&full(&seed))?;
            if best.as_ref().is_none_or(|b| t < b.0) {
                best = Some((t, seed));
            }
            if done(&search) {
                break;
            }
        }
        let (mut best_t, mut current) = best.expect("the first seed is evaluated");
        'climb: loop {
            if done(&search) {
                break;
            }
            let mut improved: Option<(f64, Vec<usize>)> = None;
            for k in 0..current.len() - 1 {
                if search.orders.len() >= budget {
                    break 'climb;
                }
                let mut next = current.clone();
                next.swap(k, k + 1);
                if search.orders.iter().any(|o| o.order == full(&next)) {
                    continue;
                }
                let t = search.evaluate(&full(&next))?;
                if done(&search) {
                    break 'climb;
                }
                if t < best_t - 1e-9 && improved.as_ref().is_none_or(|b| t < b.0) {
                    improved = Some((t, next));
                }
            }
            match improved {
                Some((t, next)) => {
                    best_t = t;
                    current = next;
                }
                None => break,
            }
        }
    }
    let at_bound = search.orders.iter().any(|o| o.makespan.is_some_and(|t| t <= lower_bound + 1e-9));
    let solved = search.orders.iter().any(|o| o.makespan.is_some());
    if !at_bound && (!first_only || !solved) {
        // Moves interleaved, first come first served: beside the robot orders
        // when searching, after them when none could be completed. Ties go
        // by a priority: the preferred order's, and when searching also
        // those of the INTERLEAVE_ORDERS shortest robot orders (a robot that
        // goes first in a good order often does best taking its turns first).
        let priority: Vec<usize> = standing.iter().chain(&moving).copied().collect();
        let mut priorities = vec![priority];
        if !first_only {
            let mut ranked: Vec<(f64, &Vec<usize>)> =
                search.orders.iter().filter_map(|o| o.makespan.map(|t| (t, &o.order))).collect();
            ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (_, order) in ranked {
                if priorities.len() > INTERLEAVE_ORDERS {
                    break;
                }
                if !priorities.contains(order) {
                    priorities.push(order.clone());
                }
            }
        }
        let mut moves = MoveMemo::default();
        for priority in &priorities {
            let shared = interleave_shared(robots, priority, settings.clearance, &search.caches, &mut moves)?;
            let reached = shared.makespan.is_some_and(|t| t <= lower_bound + 1e-9);
            search.orders.push(shared);
            if reached {
                break;
            }
        }
        if !search.orders.iter().any(|o| o.makespan.is_some()) {
            // Neither a robot order nor these priorities completed (in each, a
            // robot rests where a later one must pass): the other priorities
            // until one completes, where the robot in the way may take its
            // turn after the other has passed. Every priority up to
            // EXHAUSTIVE_UP_TO moving robots; above, the preferred order's
            // rotations.
            let more: Vec<Vec<usize>> = if moving.len() <= EXHAUSTIVE_UP_TO {
                permutations(moving.len())
                    .into_iter()
                    .map(|p| full(&p.iter().map(|&k| moving[k]).collect::<Vec<_>>()))
                    .collect()
            } else {
                (1..moving.len())
                    .map(|k| {
                        let mut m = moving.clone();
                        m.rotate_left(k);
                        full(&m)
                    })
                    .collect()
            };
            for priority in more.iter().filter(|p| !priorities.contains(p)) {
                let shared = interleave_shared(robots, priority, settings.clearance, &search.caches, &mut moves)?;
                let completed = shared.makespan.is_some();
                search.orders.push(shared);
                if completed {
                    break;
                }
            }
        }
        if !first_only {
            search.refine(lower_bound, REFINE_ROUNDS)?;
            search.improve(lower_bound)?;
        }
    }
    Ok(search.finish(lower_bound, first_only))
}

/// Robot orders (the shortest) whose priorities the interleaved schedule
/// also tries when searching, beside the preferred order's.
pub const INTERLEAVE_ORDERS: usize = 3;

/// Rounds of `Search::refine` after the order search.
pub const REFINE_ROUNDS: usize = 3;

/// Permutations of 0..m in lexicographic order (the identity first).
pub(crate) fn permutations(m: usize) -> Vec<Vec<usize>> {
    let mut out = vec![(0..m).collect::<Vec<_>>()];
    loop {
        let mut p = out.last().expect("one").clone();
        // The next permutation in lexicographic order.
        let Some(i) = (0..m.saturating_sub(1)).rev().find(|&i| p[i] < p[i + 1]) else { break };
        let j = (i + 1..m).rev().find(|&j| p[j] > p[i]).expect("exists");
        p.swap(i, j);
        p[i + 1..].reverse();
        out.push(p);
    }
    out
}

/// A robot resolved against the robots before it, by what it was resolved
/// against: the robot, and each earlier robot (ascending) with the number of
/// its timeline among that robot's distinct timelines ([`Search::intern`]).
type MemoKey = (usize, Vec<(usize, usize)>);

// The refinement and the improvement of the best schedule (`Search::refine`, `Search::improve`).
#[path = "refine.rs"]
mod refine;

struct Search<'r, 'a> {
    robots: &'r [CellRobot<'a>],
    clearance: f64,
    caches: Vec<Vec<PlanCache>>,
    /// Robot outcomes by what they were resolved against, with the number of
    /// the outcome's timeline.
    memo: HashMap<MemoKey, (Arc<RobotOutcome>, Option<usize>)>,
    /// Each robot's distinct timelines met so far.
    timelines: Vec<Vec<Arc<RobotOutcome>>>,
    orders: Vec<OrderOutcome>,
}

impl Search<'_, '_> {
    /// The number of `outcome`'s timeline among its robot's distinct
    /// timelines (a new one is added). Two timelines are the same when the
    /// robot's track, path and chord bound are: that is all a later robot
    /// is judged against.
    fn intern(&mut self, outcome: &Arc<RobotOutcome>) -> Option<usize> {
        let line = outcome.timeline.as_ref()?;
        let known = &mut self.timelines[outcome.robot];
        let same = |o: &Arc<RobotOutcome>| {
            o.timeline
                .as_ref()
                .is_some_and(|t| t.deviation == line.deviation && t.track == line.track && t.path == line.path)
        };
        Some(known.iter().position(same).unwrap_or_else(|| {
            known.push(outcome.clone());
            known.len() - 1
        }))
    }

    /// Resolves `order` and records it; returns its makespan (inf when it
    /// fails). A robot is resolved against the robots before it in the
    /// ascending order of their indices, so that its outcome depends on
    /// which robots came before it and on their timelines only, not on
    /// their order: an outcome met before (in another order whose earlier
    /// robots ended with the same timelines, as when two robots that do
    /// not meet swap places) is reused.
    fn evaluate(&mut self, order: &[usize]) -> Result<f64> {
        let mut outcomes: Vec<Arc<RobotOutcome>> = Vec::with_capacity(order.len());
        let mut ids: Vec<(usize, usize)> = Vec::with_capacity(order.len());
        let mut failure = None;
        for &r in order {
            let mut earlier_ids = ids.clone();
            earlier_ids.sort_unstable();
            let key = (r, earlier_ids);
            let (outcome, id) = match self.memo.get(&key) {
                Some(found) => found.clone(),
                None => {
                    let mut earlier: Vec<(usize, &Timeline)> =
                        outcomes.iter().map(|o| (o.robot, o.timeline.as_ref().expect("solved before"))).collect();
                    earlier.sort_unstable_by_key(|e| e.0);
                    let o = Arc::new(resolve_task(self.robots, r, &earlier, self.clearance, &self.caches[r])?);
                    let id = self.intern(&o);
                    self.memo.insert(key, (o.clone(), id));
                    (o, id)
                }
            };
            let failed = outcome.failure.clone();
            outcomes.push(outcome);
            if failed.is_some() {
                failure = failed;
                break;
            }
            ids.push((r, id.expect("a solved robot has a timeline")));
        }
        let makespan = failure.is_none().then(|| {
            outcomes.iter().filter_map(|o| o.timeline.as_ref()).map(Timeline::end).fold(f64::NEG_INFINITY, f64::max)
        });
        self.orders.push(OrderOutcome {
            order: order.to_vec(),
            robots: outcomes,
            makespan,
            failure,
            kind: ScheduleKind::Order,
        });
        Ok(makespan.unwrap_or(f64::INFINITY))
    }

    fn finish(self, lower_bound: f64, first_only: bool) -> CellResolution {
        let solved = self.orders.iter().enumerate().filter_map(|(i, o)| o.makespan.map(|t| (i, t)));
        let kept = if first_only {
            solved.map(|s| s.0).next()
        } else {
            // The smallest makespan; ties go to the order tried first.
            solved
                .fold(None, |best: Option<(usize, f64)>, (i, t)| match best {
                    Some((_, bt)) if t >= bt - 1e-9 => best,
                    _ => Some((i, t)),
                })
                .map(|b| b.0)
        };
        let pairs = kept.map_or_else(Vec::new, |k| pair_margins(self.robots, &self.orders[k]));
        CellResolution { orders: self.orders, kept, lower_bound, pairs }
    }
}

/// The swept check of every pair of robots on an order's timelines.
fn pair_margins(robots: &[CellRobot<'_>], order: &OrderOutcome) -> Vec<PairMargin> {
    let lines = order.timelines(robots.len());
    let mut out = Vec::new();
    for a in 0..robots.len() {
        for b in a + 1..robots.len() {
            let (Some(ta), Some(tb)) = (lines[a], lines[b]) else { continue };
            if let Ok(s) =
                detect_swept(&ta.track, &tb.track, robots[a].radius, robots[b].radius, ta.deviation, tb.deviation)
            {
                out.push(PairMargin {
                    robots: (a, b),
                    margin: s.min_margin,
                    min_distance: s.min_distance,
                    at: s.min_distance_time,
                });
            }
        }
    }
    out
}
