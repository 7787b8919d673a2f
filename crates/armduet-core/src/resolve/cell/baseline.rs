//! What a cell engineer would do without this resolver, for comparison in
//! the same run:
//!
//! - [`sequential`]: one robot at a time, each running its whole task after
//!   the previous one has finished;
//! - [`interlocks`]: interference zones from the swept volumes' overlaps
//!   (see `zones`), and a robot waits at the last set point before a
//!   zone while another robot is inside it. A robot enters only when every
//!   zone of its next set point is free, takes them all at once, and
//!   releases each when it leaves it. The waits are taken as instant stops
//!   on the planned set points, which no arm can quite do: the baseline is an
//!   optimistic one (its makespan is a lower bound for a real interlock cell).

use std::fmt;

use super::task::{nominal, period_of};
use super::timeline::Timeline;
use super::zones::zones;
use super::CellRobot;
use crate::collide::{detect_swept, Track};
use crate::error::Result;

/// A baseline's schedule.
#[derive(Debug, Clone)]
pub struct Baseline {
    /// The latest arrival (s), when the baseline completes.
    pub makespan: Option<f64>,
    /// The robots' order (sequential) or their priority at the zones (interlocks).
    pub order: Vec<usize>,
    /// Each robot's total wait (s).
    pub waits: Vec<f64>,
    /// Each robot's executed sphere track (m, world).
    pub tracks: Vec<Track>,
    /// Why it does not complete, or is not clear.
    pub failure: Option<BaselineFailure>,
}

/// Why a baseline fails.
#[derive(Debug, Clone, PartialEq)]
pub enum BaselineFailure {
    /// In every order tried, two robots collide (the one waiting, or parked,
    /// stands in the other's way): the pair and its swept margin (m).
    Collides {
        /// The pair.
        robots: (usize, usize),
        /// Swept margin beyond the clearance (m, negative).
        margin: f64,
    },
    /// Both robots of a zone are inside it from the start.
    BothStartInZone {
        /// The pair.
        robots: (usize, usize),
    },
    /// Every robot still to move waits for a zone another holds.
    Deadlock {
        /// Each waiting robot and the robot holding the zone it needs.
        waiting: Vec<(usize, usize)>,
    },
}

impl fmt::Display for BaselineFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BaselineFailure::Collides { robots, margin } => write!(
                f,
                "robots {} and {} collide in every order tried (swept margin {:.1} mm): a robot waiting or parked is in the other's way",
                robots.0,
                robots.1,
                margin * 1e3
            ),
            BaselineFailure::BothStartInZone { robots } => {
                write!(f, "robots {} and {} both start inside the zone they share", robots.0, robots.1)
            }
            BaselineFailure::Deadlock { waiting } => {
                let w: Vec<String> = waiting.iter().map(|(a, b)| format!("{a} waits for {b}")).collect();
                write!(f, "deadlock at the interlocks: {}", w.join(", "))
            }
        }
    }
}

fn deviations(lines: &[Timeline]) -> Vec<f64> {
    lines.iter().map(|l| l.deviation).collect()
}

/// The worst pair of `tracks` (by swept margin less `clearance`), if any is below zero.
fn worst_pair(
    robots: &[CellRobot<'_>],
    tracks: &[Track],
    devs: &[f64],
    clearance: f64,
) -> Result<Option<((usize, usize), f64)>> {
    let mut worst: Option<((usize, usize), f64)> = None;
    for a in 0..tracks.len() {
        for b in a + 1..tracks.len() {
            let s = detect_swept(&tracks[a], &tracks[b], robots[a].radius, robots[b].radius, devs[a], devs[b])?;
            let m = s.min_margin - clearance;
            if m < 0.0 && worst.is_none_or(|w| m < w.1) {
                worst = Some(((a, b), m));
            }
        }
    }
    Ok(worst)
}

/// One robot at a time, in the first of `orders` (each a list of robot
/// indices) in which no robot waiting or parked is in another's way.
///
/// # Errors
/// Invalid geometry.
pub fn sequential(robots: &[CellRobot<'_>], orders: &[Vec<usize>], clearance: f64) -> Result<Baseline> {
    let period = period_of(robots);
    let lines: Vec<Timeline> = robots.iter().map(|r| Timeline::new(r, nominal(r), period)).collect::<Result<_>>()?;
    let devs = deviations(&lines);
    let mut first: Option<Baseline> = None;
    for order in orders {
        let mut shift = vec![0.0; robots.len()];
        let mut free = f64::NEG_INFINITY;
        for &r in order {
            let start = lines[r].track.start();
            // Whole periods, as every start on the servo grid.
            shift[r] = ((free - start).max(0.0) / period).round() * period;
            if !robots[r].moves.is_empty() {
                free = start + shift[r] + (lines[r].track.end() - start);
            }
        }
        let tracks: Vec<Track> = lines
            .iter()
            .zip(&shift)
            .map(|(l, s)| Track::new(l.track.positions().to_vec(), period, l.track.start() + s))
            .collect::<Result<_>>()?;
        let makespan = tracks
            .iter()
            .zip(robots)
            .filter(|(_, r)| !r.moves.is_empty())
            .map(|(t, _)| t.end())
            .fold(f64::NEG_INFINITY, f64::max);
        let failure = worst_pair(robots, &tracks, &devs, clearance)?
            .map(|(robots, margin)| BaselineFailure::Collides { robots, margin });
        let clear = failure.is_none();
        let b = Baseline { makespan: Some(makespan), order: order.clone(), waits: shift, tracks, failure };
        if clear {
            return Ok(b);
        }
        first.get_or_insert(b);
    }
    Ok(first.unwrap_or(Baseline {
        makespan: None,
        order: Vec::new(),
        waits: Vec::new(),
        tracks: Vec::new(),
        failure: None,
    }))
}

/// Interference zones with interlocks (see the module documentation), the
/// robots' claims decided in the `priority` order at each servo instant.
///
/// # Errors
/// Invalid geometry.
pub fn interlocks(robots: &[CellRobot<'_>], priority: &[usize], clearance: f64) -> Result<Baseline> {
    let period = period_of(robots);
    let n = robots.len();
    let lines: Vec<Timeline> = robots.iter().map(|r| Timeline::new(r, nominal(r), period)).collect::<Result<_>>()?;
    let devs = deviations(&lines);
    let tracks: Vec<&Track> = lines.iter().map(|l| &l.track).collect();
    let radii: Vec<f64> = robots.iter().map(|r| r.radius).collect();
    let z = zones(&tracks, &radii, &devs, clearance);
    let t0 = tracks.iter().map(|t| t.start()).fold(f64::INFINITY, f64::min);
    let offset: Vec<usize> = tracks.iter().map(|t| ((t.start() - t0) / period).round() as usize).collect();
    let mut holder: Vec<Option<usize>> = vec![None; z.count];
    let mut pos = vec![0usize; n];
    let mut executed: Vec<Vec<nalgebra::Vector3<f64>>> = tracks.iter().map(|t| vec![t.positions()[0]]).collect();
    let mut waits = vec![0.0; n];
    let fail = |failure| Baseline {
        makespan: None,
        order: priority.to_vec(),
        waits: vec![0.0; n],
        tracks: Vec::new(),
        failure: Some(failure),
    };
    for r in 0..n {
        for &id in &z.of[r][0] {
            if let Some(other) = holder[id as usize] {
                return Ok(fail(BaselineFailure::BothStartInZone { robots: (other.min(r), other.max(r)) }));
            }
            holder[id as usize] = Some(r);
        }
    }
    let mut k = 0usize;
    let mut finished_at = vec![0usize; n];
    while (0..n).any(|r| pos[r] + 1 < tracks[r].len()) {
        let mut moved = false;
        let mut waiting = Vec::new();
        for &r in priority {
            let len = tracks[r].len();
            if pos[r] + 1 >= len {
                continue;
            }
            if k < offset[r] {
                // Not started yet: it rests at its first set point.
                moved = true;
                executed[r].push(tracks[r].positions()[0]);
                continue;
            }
            let want = &z.of[r][pos[r] + 1];
            match want.iter().find_map(|&id| holder[id as usize].filter(|&h| h != r)) {
                Some(h) => {
                    waiting.push((r, h));
                    waits[r] += period;
                    executed[r].push(tracks[r].positions()[pos[r]]);
                }
                None => {
                    for &id in want {
                        holder[id as usize] = Some(r);
                    }
                    for &id in &z.of[r][pos[r]] {
                        if !want.contains(&id) {
                            holder[id as usize] = None;
                        }
                    }
                    pos[r] += 1;
                    moved = true;
                    executed[r].push(tracks[r].positions()[pos[r]]);
                    if pos[r] + 1 == len {
                        finished_at[r] = k + 1;
                    }
                }
            }
        }
        if !moved {
            waiting.sort_unstable();
            return Ok(fail(BaselineFailure::Deadlock { waiting }));
        }
        k += 1;
    }
    let makespan = (0..n)
        .filter(|&r| !robots[r].moves.is_empty())
        .map(|r| t0 + finished_at[r].max(offset[r] + tracks[r].len() - 1) as f64 * period)
        .fold(f64::NEG_INFINITY, f64::max);
    let tracks = executed.into_iter().map(|c| Track::new(c, period, t0)).collect::<Result<Vec<_>>>()?;
    Ok(Baseline { makespan: Some(makespan), order: priority.to_vec(), waits, tracks, failure: None })
}
