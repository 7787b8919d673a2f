//! The waits of the best schedule, improved: every robot gives a little.
//!
//! A robot order keeps the first robot's plan, and the interleaved schedule
//! commits each move at its earliest arrival; the optimum over waits often
//! has an earlier robot wait a little before one of its later moves so that
//! the robot finishing last can pass sooner (BENCHMARKS.md, "Cells"). From
//! the best schedule found, with every move's trajectory kept as chosen
//! (delays, speed reductions and path changes alike), each round takes the
//! robot that arrives last (`late`) and, for every other robot (`giving`)
//! and every move `k` of it, tries:
//!
//! - `late` retimed against the others, `giving` counted only up to its
//!   move `k` (resting at that move's start for good), each move of `late`
//!   after the least wait that keeps it clear (`retime`);
//! - `giving` keeping its moves before `k` and retimed from `k` on against
//!   the others with `late`'s new timeline.
//!
//! Before that, with every trajectory kept (cheap: only waits are searched,
//! no move is planned again), four searches give the start:
//!
//! 1. the moves interleaved first come first served (`interleave_kept`), ties
//!    broken by every priority of the robots (up to [`KEPT_PRIORITIES_UP_TO`]
//!    robots; above, the best robot orders' and the latest robot first);
//! 2. the best of these with one robot given a wait of [`FIRST_WAITS`]
//!    before one of its later moves;
//! 3. the best robot orders, their first robot given such a wait, each later
//!    robot after the least waits that keep it clear of those before it
//!    (`order_kept`, in `given`);
//! 4. up to [`KEPT_PRIORITIES_UP_TO`] robots that may wait, every robot
//!    order, any one robot of it given such a wait before one of its moves,
//!    the others as in 3 (`given`).
//!
//! The best candidate (smallest makespan, then the smallest sum of the
//! robots' arrivals) is kept when it improves on both counts in that order,
//! and the rounds go on until none does, the lower bound is reached, or
//! [`IMPROVE_ROUNDS`] rounds are done. Each kept schedule is as safe as an
//! order's: `late`'s moves are each judged against every other robot (with
//! `giving` as it now runs up to its move `k`, and resting there for good),
//! `giving`'s retimed moves against every other robot with `late`'s new
//! timeline, and the pairs of robots that did not change were clear before.

use super::given::{better, order_kept, Kept};
use super::order::permutations;
use super::retime::{retime, retime_after};
use super::timeline::{TimedMove, Timeline};
use super::CellRobot;
use crate::error::Result;
use crate::resolve::{MovingRobot, Obstacles, Occupancy};

/// Rounds of [`improve`] at most.
pub const IMPROVE_ROUNDS: usize = 12;

/// Improves the waits of the schedule `lines` (one timeline per robot, by
/// index) of `robots`, with `clearance` (m) of swept margin, until the
/// makespan reaches `lower_bound` (s). Returns the new timelines when the
/// makespan or, at the same makespan, the sum of the arrivals fell.
///
/// # Errors
/// Invalid input (as [`Timeline::new`]).
pub fn improve(
    robots: &[CellRobot<'_>],
    lines: &[Timeline],
    clearance: f64,
    lower_bound: f64,
    period: f64,
    orders: &[Vec<usize>],
) -> Result<Option<Vec<Timeline>>> {
    let n = robots.len();
    // Robots that may wait (a robot that may not retime keeps its timeline).
    let free: Vec<bool> = robots.iter().map(|r| !r.moves.is_empty() && r.rules.may_retime).collect();
    // Each move alone, as planned in the schedule: its sphere centres and chord bound.
    let shapes: Vec<Vec<Timeline>> = (0..n)
        .map(|r| {
            if !free[r] {
                return Ok(Vec::new());
            }
            lines[r].moves.iter().map(|m| Timeline::new(&robots[r], vec![m.clone()], period)).collect()
        })
        .collect::<Result<_>>()?;
    let score = |ls: &[Timeline]| -> (f64, f64) {
        let ends = (0..n).filter(|&r| !robots[r].moves.is_empty()).map(|r| ls[r].end());
        ends.fold((f64::NEG_INFINITY, 0.0), |(m, s), e| (m.max(e), s + e))
    };
    let mut current: Vec<Timeline> = lines.to_vec();
    let mut now = score(&current);
    let start = now;
    // The moves interleaved first come first served with their trajectories
    // as they are, ties by every priority (up to EXHAUSTIVE_UP_TO robots
    // that may wait; above, the robots by their arrivals, latest first).
    let movers: Vec<usize> = (0..n).filter(|&r| free[r]).collect();
    let priorities: Vec<Vec<usize>> = if movers.len() <= KEPT_PRIORITIES_UP_TO {
        permutations(movers.len()).into_iter().map(|p| p.iter().map(|&k| movers[k]).collect()).collect()
    } else {
        let mut latest = movers.clone();
        latest.sort_by(|&a, &b| current[b].end().total_cmp(&current[a].end()));
        let mut out: Vec<Vec<usize>> =
            orders.iter().map(|o| o.iter().copied().filter(|&r| free[r]).collect()).collect();
        out.push(latest);
        out
    };
    let mut best_priority: Option<Vec<usize>> = None;
    for priority in &priorities {
        if now.0 <= lower_bound + 1e-9 {
            break;
        }
        if let Some(next) = interleave_kept(robots, &current, &shapes, &free, priority, None, clearance, period, now.0)?
        {
            let s = score(&next);
            if better(s, now) {
                now = s;
                current = next;
                best_priority = Some(priority.clone());
            }
        }
    }
    // The best of these with one robot waiting a little before one of its later moves.
    if let Some(priority) = best_priority {
        let base = current.clone();
        for &g in &movers {
            for k in 1..robots[g].moves.len() {
                for &w in FIRST_WAITS {
                    if now.0 <= lower_bound + 1e-9 {
                        break;
                    }
                    let give = Some((g, k, (w / period).round() * period));
                    if let Some(next) =
                        interleave_kept(robots, &base, &shapes, &free, &priority, give, clearance, period, now.0)?
                    {
                        let s = score(&next);
                        if better(s, now) {
                            now = s;
                            current = next;
                        }
                    }
                }
            }
        }
    }
    // The best robot orders again, their first robot waiting a little before
    // one of its later moves (FIRST_WAITS), the others each after the least
    // waits that keep clear of the robots before them.
    let base = current.clone();
    for order in orders {
        let order: Vec<usize> = order.iter().copied().filter(|&r| free[r]).collect();
        let Some(&first) = order.first() else { continue };
        for k in 1..robots[first].moves.len() {
            for &w in FIRST_WAITS {
                if now.0 <= lower_bound + 1e-9 {
                    break;
                }
                let wait = (w / period).round() * period;
                if let Some(next) =
                    order_kept(robots, &base, &shapes, &free, &order, (k, wait), clearance, period, now.0)?
                {
                    let s = score(&next);
                    if better(s, now) {
                        now = s;
                        current = next;
                    }
                }
            }
        }
    }
    // Every robot order, one robot of it (not only the first) waiting a
    // little before one of its moves (given.rs), up to KEPT_PRIORITIES_UP_TO
    // robots that may wait.
    if movers.len() <= KEPT_PRIORITIES_UP_TO {
        let base = current.clone();
        let kept = Kept { robots, current: &base, shapes: &shapes, free: &free, clearance, period };
        for p in permutations(movers.len()) {
            if now.0 <= lower_bound + 1e-9 {
                break;
            }
            let order: Vec<usize> = p.iter().map(|&k| movers[k]).collect();
            if let Some((s, next)) = kept.give_one(&order, now)? {
                now = s;
                current = next;
            }
        }
    }
    for _ in 0..IMPROVE_ROUNDS {
        if now.0 <= lower_bound + 1e-9 {
            break;
        }
        // The robots arriving last first; a robot that may not wait cannot be helped this way.
        let mut late_order: Vec<usize> = (0..n).filter(|&r| free[r]).collect();
        late_order.sort_by(|&a, &b| current[b].end().total_cmp(&current[a].end()));
        let mut best: Option<((f64, f64), Vec<Timeline>)> = None;
        for &late in late_order.iter().take(2) {
            for giving in (0..n).filter(|&g| g != late && free[g]) {
                for k in 0..robots[giving].moves.len() {
                    let Some(next) = candidate(robots, &current, &shapes, late, giving, k, clearance, period)? else {
                        continue;
                    };
                    let s = score(&next);
                    if better(s, best.as_ref().map_or(now, |b| b.0)) {
                        best = Some((s, next));
                    }
                }
            }
            if best.is_some() {
                break;
            }
        }
        match best {
            Some((s, next)) => {
                now = s;
                current = next;
            }
            None => break,
        }
    }
    Ok(better(now, start).then_some(current))
}

/// Every priority of the robots is tried by `interleave_kept` up to this
/// many robots that may wait (3! = 6); above, the best robot orders'.
pub const KEPT_PRIORITIES_UP_TO: usize = 3;

/// Waits (s) before one later move of an order's first robot that the
/// search tries (see [`improve`]): the optimum's gives of BENCHMARKS.md's
/// delays-only cells are 0.2 s to 2 s.
pub const FIRST_WAITS: &[f64] = &[0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5];

/// The moves of the robots that may wait (`free`) interleaved first come first
/// served, each with its trajectory as in `current`, ties by `priority`
/// (the others keep their timelines): as [`super::interleave()`], each move
/// after the least wait that keeps it clear of every other robot as
/// committed so far, its rest at the end judged for good. None when a robot
/// finds no such wait (a robot resting in its way) or a robot would arrive
/// after `cutoff` (s).
#[allow(clippy::too_many_arguments)]
fn interleave_kept(
    robots: &[CellRobot<'_>],
    current: &[Timeline],
    shapes: &[Vec<Timeline>],
    free: &[bool],
    priority: &[usize],
    give: Option<(usize, usize, f64)>,
    clearance: f64,
    period: f64,
    cutoff: f64,
) -> Result<Option<Vec<Timeline>>> {
    let n = robots.len();
    let rank = |r: usize| priority.iter().position(|&p| p == r).unwrap_or(n);
    let standing = |r: usize| -> Result<Timeline> {
        let g = &robots[r];
        let at = g.base.rotation * g.moves[0].trajectory.position[0] + g.base.position;
        Timeline::new(&CellRobot { moves: Vec::new(), stands_at: Some(at), ..g.clone() }, Vec::new(), period)
    };
    let mut committed: Vec<Vec<TimedMove>> = vec![Vec::new(); n];
    let mut lines: Vec<Timeline> =
        (0..n).map(|r| if free[r] { standing(r) } else { Ok(current[r].clone()) }).collect::<Result<_>>()?;
    loop {
        let ready_at = |r: usize| -> f64 {
            let robot = &robots[r];
            let i = committed[r].len();
            let at = committed[r].last().map_or(robot.start_time, |p| p.arrival + robot.moves[i - 1].dwell);
            let given = give.filter(|g| g.0 == r && g.1 == i).map_or(0.0, |g| g.2);
            robot.moves[i].earliest_start.map_or(at, |e| e.max(at)) + given
        };
        let mut ready: Vec<usize> = (0..n).filter(|&r| free[r] && committed[r].len() < robots[r].moves.len()).collect();
        if ready.is_empty() {
            break;
        }
        ready.sort_by(|&a, &b| ready_at(a).total_cmp(&ready_at(b)).then(rank(a).cmp(&rank(b))));
        // The first robot whose next move finds a wait; when one finds none
        // (another robot rests in its way), the next.
        let mut found = None;
        for r in ready {
            let i = committed[r].len();
            let obstacles = (0..n)
                .filter(|&o| o != r)
                .map(|o| lines[o].obstacle(robots[o].radius, robots[r].radius, clearance))
                .collect::<Result<Vec<_>>>()?;
            let parts: Vec<&dyn Occupancy> = obstacles.iter().map(|o| o as &dyn Occupancy).collect();
            let ob = Obstacles::new(&parts)?;
            let rest = std::slice::from_ref(&current[r].moves[i]);
            let shape = std::slice::from_ref(&shapes[r][i]);
            let given = give.filter(|g| g.0 == r && g.1 == i).map_or(0.0, |g| g.2);
            if let Some(moves) = retime_after(&robots[r], &committed[r], rest, shape, &ob, period, true, given)? {
                found = Some((r, moves));
                break;
            }
        }
        let Some((r, moves)) = found else { return Ok(None) };
        if moves.last().is_some_and(|m| m.arrival > cutoff + 1e-9) {
            return Ok(None);
        }
        committed[r] = moves;
        lines[r] = Timeline::new(&robots[r], committed[r].clone(), period)?;
    }
    Ok(Some(lines))
}

/// The schedule with `giving` yielding to `late` from its move `k` on (see
/// the module doc), or None when either finds no waits that keep it clear.
#[allow(clippy::too_many_arguments)]
fn candidate(
    robots: &[CellRobot<'_>],
    current: &[Timeline],
    shapes: &[Vec<Timeline>],
    late: usize,
    giving: usize,
    k: usize,
    clearance: f64,
    period: f64,
) -> Result<Option<Vec<Timeline>>> {
    let n = robots.len();
    let g = &robots[giving];
    // `giving` up to its move k, resting at that move's start for good.
    let prefix = if k == 0 {
        let at = g.base.rotation * g.moves[0].trajectory.position[0] + g.base.position;
        Timeline::new(&CellRobot { moves: Vec::new(), stands_at: Some(at), ..g.clone() }, Vec::new(), period)?
    } else {
        Timeline::new(g, current[giving].moves[..k].to_vec(), period)?
    };
    let against = |mover: usize, lines: &[(usize, &Timeline)]| -> Result<Vec<MovingRobot>> {
        lines.iter().map(|(o, t)| t.obstacle(robots[*o].radius, robots[mover].radius, clearance)).collect()
    };
    let mut others: Vec<(usize, &Timeline)> =
        (0..n).filter(|&o| o != late && o != giving).map(|o| (o, &current[o])).collect();
    others.push((giving, &prefix));
    let late_moves = {
        let obstacles = against(late, &others)?;
        let parts: Vec<&dyn Occupancy> = obstacles.iter().map(|o| o as &dyn Occupancy).collect();
        let ob = Obstacles::new(&parts)?;
        retime(&robots[late], &[], &current[late].moves, &shapes[late], &ob, period, false)?
    };
    let Some(late_moves) = late_moves else { return Ok(None) };
    if late_moves.last().map_or(f64::INFINITY, |m| m.arrival) >= current[late].end() - 1e-9 {
        // `late` must arrive earlier, or nothing is gained.
        return Ok(None);
    }
    let late_line = Timeline::new(&robots[late], late_moves, period)?;
    others.pop();
    others.push((late, &late_line));
    let giving_moves = {
        let obstacles = against(giving, &others)?;
        let parts: Vec<&dyn Occupancy> = obstacles.iter().map(|o| o as &dyn Occupancy).collect();
        let ob = Obstacles::new(&parts)?;
        retime(g, &current[giving].moves[..k], &current[giving].moves[k..], &shapes[giving][k..], &ob, period, false)?
    };
    let Some(giving_moves) = giving_moves else { return Ok(None) };
    let mut next = current.to_vec();
    next[giving] = Timeline::new(g, giving_moves, period)?;
    next[late] = late_line;
    Ok(Some(next))
}
