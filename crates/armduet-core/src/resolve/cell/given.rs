//! Every robot order with one robot given a wait before one of its moves,
//! for the search of [`super::improve`].
//!
//! The other searches of [`super::improve`] give a wait to the first robot
//! of the best robot orders only. In a cell of the study (BENCHMARKS.md,
//! "Cells", cell 192) the optimum over waits has the robot with the shortest
//! task run unchanged first and the *second* robot of that order wait about
//! 1 s before its second move, the third after the least waits that keep it
//! clear of both; that order is not among the best robot orders (each robot
//! there takes its least waits). So here, for every robot order (up to
//! [`super::improve::KEPT_PRIORITIES_UP_TO`] robots that may wait), every
//! robot of it and every move of that robot, with the trajectories kept:
//! each robot in turn, after the robots before it, each of its moves after
//! the least wait that keeps it clear of them ([`super::retime`]), the given
//! robot's move after at least one of [`super::improve::FIRST_WAITS`] (the
//! first robot, when no robot keeps its timeline, at its nominal times but
//! for that wait). The robots before the given one are the same for every
//! wait and are placed once.
//!
//! Each schedule is as safe as an order's: every move of a robot is judged
//! against every robot before it in the order (the whole timeline of each,
//! resting for good after its last move), from its arrival at the move's
//! start until its dwell after it is over (for good after its last move);
//! the robots that keep their timelines come first.

use super::improve::FIRST_WAITS;
use super::retime::{retime, retime_after};
use super::timeline::{TimedMove, Timeline};
use super::CellRobot;
use crate::error::Result;
use crate::resolve::{Obstacles, Occupancy};

/// A schedule's score: its makespan (s) and the sum of the robots' arrivals (s).
pub(super) type Score = (f64, f64);

/// Whether `a` improves on `b`: a smaller makespan, or the same (to 1e-9 s)
/// and a smaller sum of arrivals.
pub(super) fn better(a: Score, b: Score) -> bool {
    a.0 < b.0 - 1e-9 || (a.0 <= b.0 + 1e-9 && a.1 < b.1 - 1e-9)
}

/// What the search works on: the robots, their moves as in the schedule
/// (`current`, trajectories kept), each move alone (`shapes`), and which
/// robots may wait (`free`).
pub(super) struct Kept<'r, 'a> {
    pub(super) robots: &'r [CellRobot<'a>],
    pub(super) current: &'r [Timeline],
    pub(super) shapes: &'r [Vec<Timeline>],
    pub(super) free: &'r [bool],
    pub(super) clearance: f64,
    pub(super) period: f64,
}

impl Kept<'_, '_> {
    /// The score of the timelines `lines` (one per robot).
    pub(super) fn score(&self, lines: &[Timeline]) -> Score {
        let ends = (0..self.robots.len()).filter(|&r| !self.robots[r].moves.is_empty()).map(|r| lines[r].end());
        ends.fold((f64::NEG_INFINITY, 0.0), |(m, s), e| (m.max(e), s + e))
    }

    /// The robots that may wait in `order` (the others keep their timelines
    /// and come first), from position `from` on, with the given waits
    /// `gives` (s, per robot and move); the robots before `from` as in
    /// `lines`. None when one finds no such waits or arrives after `cutoff` (s).
    fn ordered(
        &self,
        lines: &[Timeline],
        order: &[usize],
        gives: &[Vec<f64>],
        from: usize,
        cutoff: f64,
    ) -> Result<Option<Vec<Timeline>>> {
        let robots = self.robots;
        let period = self.period;
        let mut out: Vec<Timeline> = lines.to_vec();
        let mut settled: Vec<usize> = (0..robots.len()).filter(|&r| !self.free[r]).collect();
        settled.extend(order[..from].iter().copied());
        for &r in &order[from..] {
            let robot = &robots[r];
            let mut moves: Vec<TimedMove> = Vec::with_capacity(robot.moves.len());
            if settled.is_empty() {
                // Nothing to keep clear of: the nominal times but for the given waits.
                if robot.rules.max_start_delay.is_some_and(|a| gives[r].iter().any(|&w| w > a + 1e-9)) {
                    return Ok(None);
                }
                for (i, m) in self.current[r].moves.iter().enumerate() {
                    let at = moves.last().map_or(robot.start_time, |p| p.arrival + robot.moves[i - 1].dwell);
                    let earliest = robot.moves[i].earliest_start.map_or(at, |e| e.max(at));
                    moves.push(m.moved_to(earliest + gives[r][i], earliest, period));
                }
                if robot.rules.deadline.is_some_and(|d| moves.last().is_some_and(|m| m.arrival > d + 1e-9)) {
                    return Ok(None);
                }
            } else {
                let obstacles = settled
                    .iter()
                    .map(|&o| out[o].obstacle(robots[o].radius, robot.radius, self.clearance))
                    .collect::<Result<Vec<_>>>()?;
                let parts: Vec<&dyn Occupancy> = obstacles.iter().map(|o| o as &dyn Occupancy).collect();
                let ob = Obstacles::new(&parts)?;
                for (i, (m, shape)) in self.current[r].moves.iter().zip(&self.shapes[r]).enumerate() {
                    let rest = std::slice::from_ref(m);
                    let shape = std::slice::from_ref(shape);
                    let Some(next) = retime_after(robot, &moves, rest, shape, &ob, period, false, gives[r][i])? else {
                        return Ok(None);
                    };
                    if next.last().is_some_and(|m| m.arrival > cutoff + 1e-9) {
                        return Ok(None);
                    }
                    moves = next;
                }
            }
            if moves.last().is_some_and(|m| m.arrival > cutoff + 1e-9) {
                return Ok(None);
            }
            out[r] = Timeline::new(robot, moves, period)?;
            settled.push(r);
        }
        Ok(Some(out))
    }

    /// The robot order `order` with one move of one robot given each wait of
    /// [`FIRST_WAITS`] in turn (see the module doc): the best schedule that
    /// improves on `now`, and its score.
    pub(super) fn give_one(&self, order: &[usize], now: Score) -> Result<Option<(Score, Vec<Timeline>)>> {
        let robots = self.robots;
        let period = self.period;
        let order: Vec<usize> = order.iter().copied().filter(|&r| self.free[r]).collect();
        if order.is_empty() {
            return Ok(None);
        }
        let zero: Vec<Vec<f64>> = robots.iter().map(|r| vec![0.0; r.moves.len()]).collect();
        // The robots before each position with no given wait. A wait given
        // to a robot after the first that finds no waits cannot help it.
        let mut before: Vec<Vec<Timeline>> = vec![self.current.to_vec()];
        for pos in 0..order.len() - 1 {
            match self.ordered(&before[pos], &order[..=pos], &zero, pos, f64::INFINITY)? {
                Some(lines) => before.push(lines),
                None => break,
            }
        }
        let mut best: Option<(Score, Vec<Timeline>)> = None;
        for (pos, lines) in before.iter().enumerate() {
            let r = order[pos];
            for k in 0..robots[r].moves.len() {
                for &w in FIRST_WAITS {
                    let mut gives = zero.clone();
                    gives[r][k] = (w / period).round() * period;
                    let bar = best.as_ref().map_or(now, |b| b.0);
                    let Some(next) = self.ordered(lines, &order, &gives, pos, bar.0)? else { continue };
                    let s = self.score(&next);
                    if better(s, bar) {
                        best = Some((s, next));
                    }
                }
            }
        }
        Ok(best)
    }
}

/// The robots that may wait (`free`) in `order`, with their trajectories as
/// in `current` (the others keep their timelines): the first at its nominal
/// times but for a wait `give.1` (s) before its move `give.0`, each later one
/// after the least waits that keep it clear of those before it (as
/// [`super::task`] judges a task). None when one finds no such waits or
/// arrives after `cutoff` (s), and when a robot keeps its timeline (stands
/// still or may not retime).
#[allow(clippy::too_many_arguments)]
pub(super) fn order_kept(
    robots: &[CellRobot<'_>],
    current: &[Timeline],
    shapes: &[Vec<Timeline>],
    free: &[bool],
    order: &[usize],
    give: (usize, f64),
    clearance: f64,
    period: f64,
    cutoff: f64,
) -> Result<Option<Vec<Timeline>>> {
    let n = robots.len();
    let mut lines: Vec<Timeline> = current.to_vec();
    let mut settled: Vec<usize> = (0..n).filter(|&r| !free[r]).collect();
    if !settled.is_empty() {
        // The first robot's given waits would have to be checked against
        // the robots that keep their timelines too: not tried.
        return Ok(None);
    }
    for (pos, &r) in order.iter().enumerate() {
        let robot = &robots[r];
        let moves = if pos == 0 {
            let mut out: Vec<TimedMove> = Vec::with_capacity(robot.moves.len());
            for (i, m) in current[r].moves.iter().enumerate() {
                let at = out.last().map_or(robot.start_time, |p| p.arrival + robot.moves[i - 1].dwell);
                let earliest = robot.moves[i].earliest_start.map_or(at, |e| e.max(at));
                let start = if i == give.0 { earliest + give.1 } else { earliest };
                out.push(m.moved_to(start, earliest, period));
            }
            Some(out)
        } else {
            let obstacles = settled
                .iter()
                .map(|&o| lines[o].obstacle(robots[o].radius, robot.radius, clearance))
                .collect::<Result<Vec<_>>>()?;
            let parts: Vec<&dyn Occupancy> = obstacles.iter().map(|o| o as &dyn Occupancy).collect();
            let ob = Obstacles::new(&parts)?;
            retime(robot, &[], &current[r].moves, &shapes[r], &ob, period, false)?
        };
        let Some(moves) = moves else { return Ok(None) };
        if moves.last().is_some_and(|m| m.arrival > cutoff + 1e-9) {
            return Ok(None);
        }
        lines[r] = Timeline::new(robot, moves, period)?;
        settled.push(r);
    }
    Ok(Some(lines))
}
