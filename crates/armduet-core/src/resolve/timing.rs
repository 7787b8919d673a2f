//! Time scheduling on the same path (Section 4.4.1, the curve families of
//! Fig. 4.12): a pure delay at the start (OM1), and speed reduction by
//! Procedure TS — the length l_s split into i segments, i = 1 .. δ4
//! (OM4/OM5) — alone, with a delay at the start (OM2) or with a wait at l_s
//! (OM3). With the thesis method the segments join without a stop, as in
//! Section 6.4 (MFW's final search point short of each cut is a DEC-ACC
//! break point from which FW goes on: 2 i + 1 break points on the line);
//! with the optimal method each is planned from rest to rest; a wait at l_s
//! (OM3) uses segments from rest to rest with either method.

use nalgebra::Vector3;

use super::beat;
use super::context::{Context, Sampled};
use super::occupancy::Window;
use super::outcome::{Alternative, Outcome, Rejection};
use super::rules::{Strategy, Wait};
use crate::collide::Polyline;
use crate::error::Result;
use crate::plan::{Method, Phase, StraightLine, Trajectory};
use crate::prelude::Arm;

/// A collision start length l_s (m) below which speed reduction on l_s and
/// a wait at l_s are not tried: a rest-to-rest segment shorter than 1 cm
/// buys no time, and the window's own padding is a few mm.
pub const L_S_ZERO: f64 = 0.01;

/// The original motion's conflict as the strategies see it.
#[derive(Debug, Clone)]
pub(crate) struct Conflict {
    /// The mover's corners (m, world).
    pub(crate) world: Vec<Vector3<f64>>,
    /// The window the original motion runs into first, and its obstacle.
    pub(crate) window: Option<(usize, Window)>,
    /// The thesis's OM1 delay from the window, k_e - k_1 (s).
    pub(crate) window_delay: Option<f64>,
    /// Where Procedure TS stops (m): 1 mm short of l_s, if l_s is not at the start.
    pub(crate) l_stop: Option<f64>,
    /// The obstacle the original motion comes closest to (its index).
    pub(crate) blocking: usize,
}

impl Conflict {
    pub(crate) fn of<A: Arm + ?Sized>(ctx: &Context<'_, '_, A>, base: &Sampled, blocking: usize) -> Result<Self> {
        let mover = ctx.mover;
        let original = mover.original;
        let world: Vec<Vector3<f64>> = waypoints_of(&original.segments)
            .iter()
            .map(|(p, _)| mover.base.rotation * p + mover.base.position)
            .collect();
        let polyline = Polyline::new(dedup(&world))?;
        // Windows that close before the mover came to its start are not its.
        let windows: Vec<(usize, Window)> = ctx
            .obstacles
            .windows(&polyline, ctx.period, base.deviation)?
            .into_iter()
            .filter(|(_, w)| w.t_end >= ctx.span.from)
            .collect();
        let window = first_window(&windows, &base.lengths, mover.start_time, ctx.period);
        let total = *original.length.last().unwrap_or(&0.0);
        let (window_delay, l_stop) = match window {
            Some((_, w)) => {
                // k_1: the last instant the original curve is short of l_s (the
                // box is closed, so reaching l_s at k_e would still touch it).
                let reach = base.lengths.iter().position(|&s| s >= w.length_start).unwrap_or(base.lengths.len() - 1);
                let t1 = mover.start_time + (reach as f64 - 1.0) * ctx.period;
                // Stop 1 mm short of l_s. Below L_S_ZERO the window starts at the
                // start of the path for practical purposes: l_s = 0 in Section 4.4.1.
                let stop = w.length_start - 1e-3;
                (
                    Some((w.t_end - t1).max(0.0)),
                    if w.length_start >= L_S_ZERO && stop < total - 1e-3 { Some(stop) } else { None },
                )
            }
            None => (None, None),
        };
        Ok(Self { world, window, window_delay, l_stop, blocking })
    }
}

/// Time scheduling: in cases 1 and 2, and in case 3 when its deadline
/// leaves slack beyond the original arrival (judged against the deadline).
/// Against obstacles that no longer move, no timing can help.
pub(crate) fn family<A: Arm + ?Sized>(ctx: &Context<'_, '_, A>, conflict: &Conflict) -> Result<Vec<Alternative>> {
    let (rules, mover) = (ctx.rules, ctx.mover);
    let original = mover.original;
    let original_arrival = mover.start_time + original.summary.duration;
    let settle = ctx.obstacles.settles_at();
    let mut out = Vec::new();
    let timing = rules.may_retime || rules.deadline.is_some_and(|d| d > original_arrival + 1e-9);
    if !timing {
        return Ok(out);
    }
    if settle <= mover.start_time {
        let why = Rejection::SettledBeforeStart { settle, start: mover.start_time };
        out.push(Alternative { strategy: Strategy::DelayAtStart, outcome: Outcome::Rejected(why) });
        return Ok(out);
    }
    // OM1: the original plan, later.
    out.push(Alternative { strategy: Strategy::DelayAtStart, outcome: ctx.timed(original, Wait::Start, None, None)? });
    if !rules.may_reduce_speed {
        return Ok(out);
    }
    // Procedure TS (and OM2, OM3): l_s in i segments, i = 1 .. δ4.
    let Some(stop) = conflict.l_stop else {
        let why = match conflict.window {
            Some((_, w)) => Rejection::LsAtStart { length_start: w.length_start },
            None => Rejection::NoWindow,
        };
        let strategy = Strategy::SpeedReduction { segments: 1, wait: Wait::None };
        out.push(Alternative { strategy, outcome: Outcome::Rejected(why) });
        return Ok(out);
    };
    // TS3-TS6: stop at the first i whose curve is clear; until then each i
    // also gets the delays of OM2 and OM3.
    for i in 1..=rules.max_segments {
        let cuts: Vec<f64> = (1..=i).map(|j| stop * j as f64 / i as f64).collect();
        let (waypoints, cut_index) = split_at(&original.segments, &cuts);
        // The corner at l_s starts the segment of the last cut (corners of
        // the original path before l_s count too).
        let ls_segment = *cut_index.last().expect("one cut at least");
        // With the thesis method the segments join without a stop (Section
        // 6.4: Table 6.7's point C is a DEC-ACC break), so the curve can gain
        // time back; a wait at l_s (OM3) needs the segments from rest to
        // rest, planned only then. The optimal method plans rest to rest
        // throughout.
        let joined = (ctx.options.method == Method::Thesis).then(|| ctx.replan_joined(&cuts));
        let at_rest = std::cell::OnceCell::new();
        let mut cleared = false;
        let mut failed = false;
        for wait in [Wait::None, Wait::Start, Wait::CollisionStart] {
            if cleared {
                break;
            }
            let strategy = Strategy::SpeedReduction { segments: i, wait };
            let plan = match (&joined, wait) {
                (Some(p), Wait::None | Wait::Start) => p,
                _ => at_rest.get_or_init(|| ctx.replan(&waypoints)),
            };
            // In a cell of three robots or more, an alternative that surely
            // arrives no earlier than the one chosen so far is left out
            // (`beat`): every alternative of this family is on the original
            // path (no deviation) and on the mover's servo grid.
            let beat = if ctx.prune { beat::to_beat(&out, mover.start_time, ctx.period) } else { None };
            let outcome = match (plan, beat) {
                (Err(e), _) => Some(Outcome::Rejected(Rejection::NoPlan(e.clone()))),
                (Ok(traj), None) => Some(ctx.timed(traj, wait, corner_rest(traj, ls_segment), None)?),
                (Ok(traj), Some(beat)) => ctx.timed_to_beat(traj, wait, corner_rest(traj, ls_segment), beat)?,
            };
            failed |= wait == Wait::None && plan.is_err();
            cleared = wait == Wait::None && matches!(outcome, Some(Outcome::Planned(_)));
            if let Some(outcome) = outcome {
                out.push(Alternative { strategy, outcome });
            }
        }
        if cleared || failed {
            break;
        }
    }
    Ok(out)
}

/// Corners of a path: position (m) and Euler angles (rad), base frame.
pub(crate) type Waypoints = Vec<(Vector3<f64>, Vector3<f64>)>;

/// The last rest set point at the corner that starts segment `segment` (>= 1).
fn corner_rest(traj: &Trajectory, segment: usize) -> Option<usize> {
    (1..traj.len()).rev().find(|&k| traj.segment[k] == segment && traj.phase[k] == Phase::Dwell)
}

/// The waypoints (position, Euler angles; base frame) of `lines` with extra
/// collinear corners at the traveled lengths `at` (m, increasing, inside the
/// path), and the waypoint index of each cut (the segment that starts there);
/// a cut on an existing corner reuses it.
pub(crate) fn split_at(lines: &[StraightLine], at: &[f64]) -> (Waypoints, Vec<usize>) {
    let mut out = vec![(lines[0].p0, lines[0].euler0)];
    let mut cut_index = Vec::with_capacity(at.len());
    let mut offset = 0.0;
    let mut cuts = at.iter().copied().peekable();
    for line in lines {
        let len = line.length();
        while let Some(&s) = cuts.peek() {
            if s >= offset + len - 1e-9 {
                break;
            }
            cuts.next();
            if s > offset + 1e-9 {
                let lam = (s - offset) / len;
                out.push((line.p0 + (line.p1 - line.p0) * lam, line.euler_at(lam)));
            }
            cut_index.push(out.len() - 1);
        }
        out.push((line.p1, line.euler1));
        offset += len;
        if cuts.peek().is_some_and(|&s| (s - offset).abs() <= 1e-9) {
            cuts.next();
            cut_index.push(out.len() - 1);
        }
    }
    (out, cut_index)
}

/// The corners (position, Euler angles; base frame) of `lines`.
pub(crate) fn waypoints_of(lines: &[StraightLine]) -> Waypoints {
    split_at(lines, &[]).0
}

fn dedup(points: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let mut out: Vec<Vector3<f64>> = Vec::with_capacity(points.len());
    for p in points {
        if out.last().is_none_or(|q| (p - q).norm() > 1e-12) {
            out.push(*p);
        }
    }
    out
}

/// The window whose box the curve (lengths from `start`, period T) enters
/// first; else the earliest window.
fn first_window(windows: &[(usize, Window)], lengths: &[f64], start: f64, period: f64) -> Option<(usize, Window)> {
    let mut best: Option<(f64, (usize, Window))> = None;
    for &(i, w) in windows {
        let hit = lengths
            .iter()
            .enumerate()
            .map(|(k, &s)| (start + k as f64 * period, s))
            .find(|&(t, s)| w.contains(t, s))
            .map(|(t, _)| t);
        if let Some(t) = hit {
            if best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, (i, w)));
            }
        }
    }
    best.map(|b| b.1).or_else(|| windows.iter().copied().min_by(|a, b| a.1.t_start.total_cmp(&b.1.t_start)))
}
