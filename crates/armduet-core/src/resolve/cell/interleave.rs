//! Moves of all robots interleaved, first come first served: the robot whose
//! next move can start earliest (ties: the priority order) resolves that move
//! against every other robot's timeline as committed so far, each resting at
//! its last pose until its next move is committed.
//!
//! This is the order search at the level of moves instead of robots, and what
//! a cycle of shared work needs: three robots placing in turn at one spot
//! take turns there each cycle, where a robot order lets the first finish all
//! its cycles before the last may come. It is as safe as a robot order: two
//! robots' states at any instant are judged by whichever of the two was
//! committed later, against the other's state then (a robot resting at its
//! last pose is that state, until its next move, which is judged in turn).
//! A move is judged with its rest at the end for good (against the moves
//! committed so far), so that no robot comes to rest in the way of one
//! already committed. A move that finds no plan (another robot rests in its
//! way) is put off until another robot has moved. When no robot can move (a robot came to
//! rest where it traps another, as at an interlock deadlock), the last move
//! committed is taken back and put off until another robot has moved, up to
//! [`MAX_TAKEN_BACK`] times; then the schedule fails.

use std::collections::hash_map::DefaultHasher;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use super::task::period_of;
use super::timeline::{TimedMove, Timeline};
use super::{CellRobot, Failure, FailureKind, MoveResolution, OrderOutcome, RobotOutcome, ScheduleKind};
use crate::error::Result;
use crate::resolve::{resolve_pruned, Mover, Obstacles, Occupancy, PlanCache, Resolution, Span};

/// Moves taken back at most, per move of the cell.
pub const MAX_TAKEN_BACK: usize = 8;

/// The interleaved schedule of `robots`, ties broken by `priority` (robot
/// indices), with `clearance` (m) of swept margin and each robot's replans in
/// `caches[r]`.
///
/// # Errors
/// Invalid input; no schedule is an answer (the outcome's failure).
pub fn interleave(
    robots: &[CellRobot<'_>],
    priority: &[usize],
    clearance: f64,
    caches: &[Vec<PlanCache>],
) -> Result<OrderOutcome> {
    interleave_shared(robots, priority, clearance, caches, &mut MoveMemo::default())
}

/// Move resolutions of interleaved schedules by everything they depend on:
/// the robot, its move, when it may start, when it came to that move's start,
/// and every other robot's timeline as committed (its sphere centres, their
/// start, its path and chord bound; the radii, rules, clearance and plans are
/// the cell's). Schedules of the same cell tried with other priorities often
/// meet the same state again (two robots that do not meet committed in the
/// other order, or the schedules joining after their first moves); the
/// resolution found then is the one that would be found again. The inputs
/// are kept as two 64-bit hashes of them with different salts (the
/// timelines of eight robots would take hundreds of kB per move): two
/// different states share both with a probability of about 2^-128.
#[derive(Debug, Default)]
pub(crate) struct MoveMemo {
    found: HashMap<(u64, u64), Resolution>,
}

impl MoveMemo {
    fn key(r: usize, i: usize, start: f64, from: f64, lines: &[Timeline]) -> (u64, u64) {
        let hash = |salt: u64| {
            let mut h = DefaultHasher::new();
            (salt, r, i, start.to_bits(), from.to_bits()).hash(&mut h);
            for (o, line) in lines.iter().enumerate().filter(|(o, _)| *o != r) {
                let track = &line.track;
                (o, track.len(), track.start().to_bits(), line.deviation.to_bits()).hash(&mut h);
                line.path.vertices().len().hash(&mut h);
                for p in track.positions().iter().chain(line.path.vertices()) {
                    (p.x.to_bits(), p.y.to_bits(), p.z.to_bits()).hash(&mut h);
                }
            }
            h.finish()
        };
        (hash(0), hash(1))
    }
}

/// [`interleave`], its move resolutions kept in (and taken from) `memo`.
///
/// # Errors
/// As [`interleave`].
pub(crate) fn interleave_shared(
    robots: &[CellRobot<'_>],
    priority: &[usize],
    clearance: f64,
    caches: &[Vec<PlanCache>],
    memo: &mut MoveMemo,
) -> Result<OrderOutcome> {
    let n = robots.len();
    // Alternatives that cannot be chosen are left out in cells of three
    // robots or more (two-robot outputs list every alternative).
    let prune = robots.len() > 2;
    let period = period_of(robots);
    let rank: Vec<usize> = (0..n).map(|r| priority.iter().position(|&p| p == r).unwrap_or(n)).collect();
    let mut committed: Vec<Vec<TimedMove>> = vec![Vec::new(); n];
    let mut resolutions: Vec<Vec<MoveResolution>> = vec![Vec::new(); n];
    let line = |r: usize, moves: &[TimedMove]| -> Result<Timeline> {
        let robot = &robots[r];
        match (moves.is_empty(), robot.moves.first()) {
            (true, Some(m)) => {
                // Not yet moved: it stands at its start pose.
                let at = robot.base.rotation * m.trajectory.position[0] + robot.base.position;
                Timeline::new(
                    &CellRobot { moves: Vec::new(), stands_at: Some(at), ..robot.clone() },
                    Vec::new(),
                    period,
                )
            }
            _ => Timeline::new(robot, moves.to_vec(), period),
        }
    };
    let mut lines: Vec<Timeline> = (0..n).map(|r| line(r, &[])).collect::<Result<_>>()?;
    let mut failure: Option<Failure> = None;
    // Commits in order (robot), and each robot put off until the commit count passes a value.
    let mut stack: Vec<usize> = Vec::new();
    let mut put_off: Vec<Option<usize>> = vec![None; n];
    let mut taken_back = 0;
    let budget = MAX_TAKEN_BACK * robots.iter().map(|r| r.moves.len()).sum::<usize>().max(1);
    loop {
        // Robots with moves left, by the time their next move can start.
        let ready_at = |r: usize| -> f64 {
            let robot = &robots[r];
            let i = committed[r].len();
            let free = committed[r].last().map_or(robot.start_time, |p| p.arrival + robot.moves[i - 1].dwell);
            robot.moves[i].earliest_start.map_or(free, |e| e.max(free))
        };
        let left: Vec<usize> = (0..n).filter(|&r| committed[r].len() < robots[r].moves.len()).collect();
        if left.is_empty() {
            break;
        }
        let mut ready: Vec<usize> =
            left.iter().copied().filter(|&r| put_off[r].is_none_or(|c| stack.len() > c)).collect();
        ready.sort_by(|&a, &b| ready_at(a).total_cmp(&ready_at(b)).then(rank[a].cmp(&rank[b])));
        let mut progressed = false;
        for &r in &ready {
            let robot = &robots[r];
            let i = committed[r].len();
            let m = &robot.moves[i];
            let others: Vec<usize> = (0..n).filter(|&o| o != r).collect();
            let obstacles = others
                .iter()
                .map(|&o| lines[o].obstacle(robots[o].radius, robot.radius, clearance))
                .collect::<Result<Vec<_>>>()?;
            let parts: Vec<&dyn Occupancy> = obstacles.iter().map(|o| o as &dyn Occupancy).collect();
            let ob = Obstacles::new(&parts)?;
            let start = ready_at(r);
            let from = committed[r].last().map_or(f64::NEG_INFINITY, |p| p.arrival);
            let key = MoveMemo::key(r, i, start, from, &lines);
            // Its rest at the end, until its next move, must keep clear of every
            // move committed so far (the moves committed later keep clear of it):
            // judged for good, or a robot could come to rest in another's way.
            let span = Span { from, hold: f64::INFINITY };
            let mover = Mover {
                arm: robot.arm,
                base: robot.base,
                original: m.trajectory,
                options: m.options.clone(),
                start_time: start,
            };
            let res = match memo.found.get(&key) {
                Some(known) => known.clone(),
                None => {
                    let res = resolve_pruned(&mover, ob, &robot.rules, span, caches[r].get(m.plan), prune)?;
                    memo.found.insert(key, res.clone());
                    res
                }
            };
            let chosen = res.chosen().map(|p| (res.candidates[res.chosen.unwrap_or(0)].strategy, p.clone()));
            let blocking = others[res.blocking];
            let settled = ob.part(res.blocking).settles_at() <= start;
            let reason = res.reason();
            resolutions[r].push(MoveResolution { move_index: i, obstacles: others.clone(), span, resolution: res });
            match chosen {
                Some((strategy, p)) => {
                    committed[r].push(TimedMove::chosen(strategy, p, start));
                    lines[r] = line(r, &committed[r])?;
                    stack.push(r);
                    put_off[r] = None;
                    progressed = true;
                    break;
                }
                None if failure.is_none() => {
                    failure = Some(Failure {
                        robot: r,
                        move_index: Some(i),
                        blocking: Some(blocking),
                        settled,
                        kind: FailureKind::Unresolved(reason.unwrap_or_default()),
                    });
                }
                None => {}
            }
        }
        if !progressed {
            // Take the last move back and put its robot off, if the budget allows.
            let Some(last) = stack.pop().filter(|_| taken_back < budget) else { break };
            taken_back += 1;
            committed[last].pop();
            lines[last] = line(last, &committed[last])?;
            put_off[last] = Some(stack.len());
            continue;
        }
        failure = None;
    }
    let done = (0..n).all(|r| committed[r].len() == robots[r].moves.len());
    let outcomes: Vec<Arc<RobotOutcome>> = priority
        .iter()
        .map(|&r| {
            Arc::new(RobotOutcome {
                robot: r,
                resolutions: std::mem::take(&mut resolutions[r]),
                chunks: Vec::new(),
                timeline: done.then(|| lines[r].clone()),
                failure: if done { None } else { failure.clone().filter(|f| f.robot == r) },
            })
        })
        .collect();
    let makespan = done.then(|| {
        (0..n).filter(|&r| !robots[r].moves.is_empty()).map(|r| lines[r].end()).fold(f64::NEG_INFINITY, f64::max)
    });
    Ok(OrderOutcome {
        order: priority.to_vec(),
        robots: outcomes,
        makespan,
        failure: if done { None } else { failure },
        kind: ScheduleKind::Interleaved,
    })
}
