//! One robot's task resolved against the timed tasks of the robots before it.
//!
//! Its moves are resolved in turn, each against every earlier robot at once
//! (as [`resolve_among`](crate::resolve::resolve_among), with the speed
//! reductions that cannot be chosen left out). A move is judged from the
//! robot's arrival at its start (the end of the previous move) until its
//! dwell after the move is over; the next move is judged from there. When a
//! move finds no plan because the robot cannot leave the previous move's end
//! in time, the moves before it (up to [`CHUNK_MOVES`] in all) go with it, unchanged, after the
//! least wait before the first that keeps them all clear; failing that, the
//! previous move is resolved again so that its end stays clear for good (a
//! robot can then wait there as long as it needs), and the task goes on.

use super::timeline::{TimedMove, Timeline};
use super::{CellRobot, Failure, FailureKind, MoveResolution, RobotOutcome};
use crate::error::Result;
use crate::plan::Trajectory;
use crate::resolve::{resolve_pruned, Mover, Obstacles, Occupancy, PlanCache, Scan, Span, Strategy};

/// The robot `index` of `robots` against the `earlier` robots' timelines
/// (index, timeline), with `clearance` (m) of swept margin, its replans kept in
/// `caches` (one per distinct move of the robot).
///
/// # Errors
/// Invalid input; a robot that finds no plan is an answer (its failure).
pub fn resolve_task(
    robots: &[CellRobot<'_>],
    index: usize,
    earlier: &[(usize, &Timeline)],
    clearance: f64,
    caches: &[PlanCache],
) -> Result<RobotOutcome> {
    let robot = &robots[index];
    // Alternatives that cannot be chosen are left out in cells of three
    // robots or more (two-robot outputs list every alternative).
    let prune = robots.len() > 2;
    let period = period_of(robots);
    let obstacles: Vec<_> =
        earlier.iter().map(|(i, t)| t.obstacle(robots[*i].radius, robot.radius, clearance)).collect::<Result<_>>()?;
    let parts: Vec<&dyn Occupancy> = obstacles.iter().map(|o| o as &dyn Occupancy).collect();
    let mut outcome =
        RobotOutcome { robot: index, resolutions: Vec::new(), chunks: Vec::new(), timeline: None, failure: None };
    if robot.moves.is_empty() || parts.is_empty() {
        // The first robot keeps its plan; a robot that stands still can only be checked.
        let timeline = Timeline::new(robot, nominal(robot), period)?;
        if !parts.is_empty() {
            let ob = Obstacles::new(&parts)?;
            let sample = timeline.track.positions();
            let lengths = vec![0.0];
            let motion = crate::resolve::Motion {
                centres: sample,
                lengths: &lengths,
                start: timeline.track.start(),
                period,
                deviation: 0.0,
                from: f64::NEG_INFINITY,
                hold: f64::INFINITY,
                joints: None,
            };
            let (a, worst) = ob.assess(&motion)?;
            if !a.clear {
                outcome.failure = Some(Failure {
                    robot: index,
                    move_index: None,
                    blocking: Some(earlier[worst].0),
                    settled: false,
                    kind: FailureKind::Standing { margin: a.margin },
                });
                return Ok(outcome);
            }
        }
        outcome.timeline = Some(timeline);
        return Ok(outcome);
    }
    let ob = Obstacles::new(&parts)?;
    let count = robot.moves.len();
    // Nominal time the rest of the task takes after each move: its dwell and the later moves.
    let mut after = vec![0.0; count];
    for i in (0..count - 1).rev() {
        after[i] = after[i + 1] + robot.moves[i].dwell + robot.moves[i + 1].trajectory.summary.duration;
    }
    let deadline = robot.rules.deadline.or((!robot.rules.may_retime).then(|| robot.nominal_end()));
    let mut committed: Vec<TimedMove> = Vec::with_capacity(count);
    // Moves whose end must stay clear for good (after a failure of the next move).
    let mut for_good = vec![false; count];
    while committed.len() < count {
        let i = committed.len();
        let m = &robot.moves[i];
        let (earliest, from) = match committed.last() {
            None => (robot.start_time, f64::NEG_INFINITY),
            Some(prev) => (prev.arrival + robot.moves[i - 1].dwell, prev.arrival),
        };
        let start = m.earliest_start.map_or(earliest, |e| e.max(earliest));
        let hold = if i + 1 == count || for_good[i] { f64::INFINITY } else { m.dwell };
        let mut rules = robot.rules.clone();
        if count > 1 {
            // The task's deadline, less the nominal time of what follows the move.
            rules.deadline = deadline.map(|d| d - after[i]);
            if let Some(latest) = rules.deadline {
                if latest <= start + 1e-9 {
                    outcome.failure = Some(Failure {
                        robot: index,
                        move_index: Some(i),
                        blocking: None,
                        settled: false,
                        kind: FailureKind::Deadline { start, latest_arrival: latest },
                    });
                    return Ok(outcome);
                }
            }
        }
        let mover = Mover {
            arm: robot.arm,
            base: robot.base,
            original: m.trajectory,
            options: m.options.clone(),
            start_time: start,
        };
        let span = Span { from, hold };
        let res = resolve_pruned(&mover, ob, &rules, span, caches.get(m.plan), prune)?;
        let chosen = res.chosen().map(|p| (res.candidates[res.chosen.unwrap_or(0)].strategy, p.clone()));
        let blocking = res.blocking;
        outcome.resolutions.push(MoveResolution {
            move_index: i,
            obstacles: earlier.iter().map(|e| e.0).collect(),
            span,
            resolution: res,
        });
        match chosen {
            Some((strategy, p)) => committed.push(TimedMove::chosen(strategy, p, start)),
            None if i > 0 => {
                // The robot cannot leave the previous move's end in time. First
                // the moves before this one with it, unchanged, after one
                // wait (up to `CHUNK_MOVES` of them); then the previous move
                // again, its end to stay clear for good.
                let chunk = (i.saturating_sub(CHUNK_MOVES - 1)..i).rev().find_map(|first| {
                    let before = committed[..first].last().map(|p| p.arrival);
                    let earliest = committed[first].earliest;
                    let hold = if i + 1 == count || for_good[i] { f64::INFINITY } else { m.dwell };
                    let latest = deadline.map(|d| d - after[i]);
                    chunk_delay(robot, first..=i, earliest, before, hold, &rules, latest, &ob, period)
                        .transpose()
                        .map(|r| r.map(|moves| (first, moves)))
                });
                match chunk.transpose()? {
                    Some((first, moves)) => {
                        committed.truncate(first);
                        outcome.chunks.push((first, i, moves[0].wait()));
                        committed.extend(moves);
                    }
                    None if !for_good[i - 1] => {
                        for_good[i - 1] = true;
                        committed.pop();
                    }
                    None => {
                        outcome.failure = Some(unresolved(
                            &outcome,
                            index,
                            i,
                            earlier,
                            ob.part(blocking).settles_at() <= start,
                            blocking,
                        ));
                        return Ok(outcome);
                    }
                }
            }
            None => {
                outcome.failure =
                    Some(unresolved(&outcome, index, i, earlier, ob.part(blocking).settles_at() <= start, blocking));
                return Ok(outcome);
            }
        }
    }
    outcome.timeline = Some(Timeline::new(robot, committed, period)?);
    Ok(outcome)
}

/// Most moves resolved together by one wait before them (see [`resolve_task`]).
pub const CHUNK_MOVES: usize = 4;

fn unresolved(
    outcome: &RobotOutcome,
    robot: usize,
    move_index: usize,
    earlier: &[(usize, &Timeline)],
    settled: bool,
    blocking: usize,
) -> Failure {
    let last = outcome.resolutions.last().expect("a resolution was made");
    Failure {
        robot,
        move_index: Some(move_index),
        blocking: Some(earlier[blocking].0),
        settled,
        kind: FailureKind::Unresolved(last.resolution.reason().unwrap_or_default()),
    }
}

/// The moves `moves` of `robot` as planned, one after the other with their
/// dwells, after the least wait before the first (from `earliest`, s) that
/// keeps them clear of `obstacles`: judged from the arrival `before` at the
/// first move's start (None: always there) until `hold` s after the last
/// arrival. None when no wait up to the obstacles' settling, Δk_allow or
/// the `latest` arrival (s) does.
#[allow(clippy::too_many_arguments)]
fn chunk_delay(
    robot: &CellRobot<'_>,
    moves: std::ops::RangeInclusive<usize>,
    earliest: f64,
    before: Option<f64>,
    hold: f64,
    rules: &crate::resolve::Rules,
    latest: Option<f64>,
    obstacles: &Obstacles<'_>,
    period: f64,
) -> Result<Option<Vec<TimedMove>>> {
    if !robot.rules.may_retime && latest.is_none() {
        return Ok(None);
    }
    let planned = |start: f64| {
        let mut out: Vec<TimedMove> = Vec::new();
        for i in moves.clone() {
            let m = &robot.moves[i];
            let s = match out.last() {
                None => start,
                Some(p) => {
                    let e = p.arrival + robot.moves[i - 1].dwell;
                    m.earliest_start.map_or(e, |x| x.max(e))
                }
            };
            out.push(unchanged(m.trajectory, s, if out.is_empty() { earliest } else { s }));
        }
        out
    };
    let shape = Timeline::new(robot, planned(earliest), period)?;
    let span = shape.track.end() - shape.track.start();
    let lengths = vec![0.0; shape.track.len()];
    let settle = obstacles.settles_at();
    let mut most = (((settle - earliest) / period).ceil().max(0.0) + 2.0).min(crate::resolve::MAX_WAIT_PERIODS as f64);
    if let Some(allow) = rules.max_start_delay {
        most = most.min((allow / period + 1e-9).floor());
    }
    if let Some(latest) = latest {
        most = most.min(((latest - earliest - span) / period + 1e-9).floor());
    }
    if most < 0.0 {
        return Ok(None);
    }
    // The least wait that keeps the chunk's shape clear of every obstacle.
    let motion = crate::resolve::Motion {
        centres: shape.track.positions(),
        lengths: &lengths,
        start: earliest,
        period,
        deviation: shape.deviation,
        from: before.unwrap_or(f64::NEG_INFINITY),
        hold,
        joints: None,
    };
    let Some(departs) = obstacles.earliest_clear_departure(motion, earliest, span, 0, most, &mut Scan::default())?
    else {
        return Ok(None);
    };
    let wait = departs - earliest;
    let plan = planned(departs);
    // The checked motion is the shape shifted by the wait. When a
    // later move's earliest start binds, `planned(departs)` would
    // start it before its shifted time (the gap to its earliest
    // start shrinks), which is not what was checked: then the
    // shifted shape itself is the answer (every move later by the
    // wait, each still after its earliest start).
    let rigid = plan.iter().zip(&shape.moves).all(|(p, s)| (p.start - s.start - wait).abs() < 0.5 * period);
    if rigid {
        return Ok(Some(plan));
    }
    let mut out: Vec<TimedMove> = Vec::with_capacity(shape.moves.len());
    for (k, s) in shape.moves.iter().enumerate() {
        let i = *moves.start() + k;
        let could = match out.last() {
            None => earliest,
            Some(p) => {
                let e = p.arrival + robot.moves[i - 1].dwell;
                robot.moves[i].earliest_start.map_or(e, |x| x.max(e))
            }
        };
        out.push(TimedMove { start: s.start + wait, arrival: s.arrival + wait, earliest: could, ..s.clone() });
    }
    Ok(Some(out))
}

/// The servo period of the cell (every move of every robot shares it).
pub(crate) fn period_of(robots: &[CellRobot<'_>]) -> f64 {
    robots.iter().find_map(|r| r.moves.first().map(|m| m.trajectory.period)).unwrap_or(0.01)
}

/// The robot's moves at their nominal times: each as soon as the previous
/// move and its dwell are over (or at its own earliest start).
pub(crate) fn nominal(robot: &CellRobot<'_>) -> Vec<TimedMove> {
    let mut out: Vec<TimedMove> = Vec::with_capacity(robot.moves.len());
    for (i, m) in robot.moves.iter().enumerate() {
        let earliest = match out.last() {
            None => robot.start_time,
            Some(prev) => prev.arrival + robot.moves[i - 1].dwell,
        };
        let start = m.earliest_start.map_or(earliest, |e| e.max(earliest));
        out.push(unchanged(m.trajectory, start, start));
    }
    out
}

fn unchanged(trajectory: &Trajectory, start: f64, earliest: f64) -> TimedMove {
    TimedMove {
        trajectory: trajectory.clone(),
        start,
        earliest,
        arrival: start + trajectory.summary.duration,
        strategy: Strategy::Original,
        deviation: 0.0,
        wait_inside: None,
    }
}
