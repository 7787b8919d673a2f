//! A robot's moves with their trajectories kept, each after the least wait
//! that keeps it clear of the other robots: the wait search of the
//! resolver (`Context::smallest_wait`: the quick test at the servo instants
//! first, the full swept check only where it finds no contact), for the
//! searches of [`super::improve`].

use super::timeline::{TimedMove, Timeline};
use super::CellRobot;
use crate::error::Result;
use crate::resolve::{Obstacles, Scan, MAX_WAIT_PERIODS};

/// The moves `rest` of `robot` after the moves `kept` (unchanged), each with
/// its trajectory as it is, after the least wait (on the servo grid, within
/// the robot's Δk_allow) that keeps it clear of `obstacles`: judged from the
/// robot's arrival at its start until its dwell after it is over (for good
/// after the last move, or after every move with `for_good`), as the
/// resolver judges a move of a task. `shapes`
/// are the moves of `rest` alone. None when a move finds no such wait before
/// the obstacles settle, or the task misses the robot's deadline.
pub(crate) fn retime(
    robot: &CellRobot<'_>,
    kept: &[TimedMove],
    rest: &[TimedMove],
    shapes: &[Timeline],
    obstacles: &Obstacles<'_>,
    period: f64,
    for_good: bool,
) -> Result<Option<Vec<TimedMove>>> {
    retime_after(robot, kept, rest, shapes, obstacles, period, for_good, 0.0)
}

/// As [`retime`], the first move of `rest` waiting at least `given` (s, a
/// whole number of periods) beyond its earliest start.
#[allow(clippy::too_many_arguments)]
pub(crate) fn retime_after(
    robot: &CellRobot<'_>,
    kept: &[TimedMove],
    rest: &[TimedMove],
    shapes: &[Timeline],
    obstacles: &Obstacles<'_>,
    period: f64,
    for_good: bool,
    given: f64,
) -> Result<Option<Vec<TimedMove>>> {
    let mut out: Vec<TimedMove> = kept.to_vec();
    let settle = obstacles.settles_at();
    let count = robot.moves.len();
    let mut scan = Scan::default();
    for (m, shape) in rest.iter().zip(shapes) {
        let i = out.len();
        let (free, from) = match out.last() {
            None => (robot.start_time, f64::NEG_INFINITY),
            Some(p) => (p.arrival + robot.moves[i - 1].dwell, p.arrival),
        };
        let earliest = robot.moves[i].earliest_start.map_or(free, |e| e.max(free));
        let hold = if for_good || i + 1 == count { f64::INFINITY } else { robot.moves[i].dwell };
        let centres = shape.track.positions();
        let lengths = vec![0.0; centres.len()];
        let span = shape.track.end() - shape.track.start();
        let mut most = (((settle - earliest) / period).ceil().max(0.0) + 2.0).min(MAX_WAIT_PERIODS as f64);
        if let Some(allow) = robot.rules.max_start_delay {
            most = most.min((allow / period + 1e-9).floor());
        }
        let first = if out.len() == kept.len() { (given / period).round() as usize } else { 0 };
        let motion = crate::resolve::Motion {
            centres,
            lengths: &lengths,
            start: earliest,
            period,
            deviation: shape.deviation,
            from,
            hold,
            joints: None,
        };
        let found = obstacles.earliest_clear_departure(motion, earliest, span, first, most, &mut scan)?;
        let Some(departs) = found else { return Ok(None) };
        out.push(m.moved_to(departs, earliest, period));
    }
    let end = out.last().map_or(robot.start_time, |m| m.arrival);
    if robot.rules.deadline.is_some_and(|d| end > d + 1e-9) {
        return Ok(None);
    }
    Ok(Some(out))
}
