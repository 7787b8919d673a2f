//! Straight-line trajectory planning (thesis Chapter 3 and beyond).
//!
//! A move from one hand pose to another becomes set points at every servo
//! period T, each exactly on the line (eq. 3.31), within the smoothness
//! bounds of eqs. (3.9)-(3.11) applied to the finite differences of eqs.
//! (3.5)-(3.7), and optionally within the torque envelope of eq. (3.23).
//!
//! Two methods share the set-point model and the verifier:
//! [`Method::Thesis`] (Algorithms FW, BW, MFW, Procedures BR and ESLT,
//! relaxation points) and [`Method::Optimal`] (the fewest periods, by
//! sequential linear programming).

use std::time::Instant;

use nalgebra::Vector3;

use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::robot::Arm;
use crate::verify::{self, Checks};

pub(crate) mod band_lp;
mod branch_scan;
mod cuts;
mod options;
mod work_bounds;
pub use crate::path::{differences, line};
pub(crate) mod lp;
pub mod optimal;
pub mod relax;
pub mod search;
pub(crate) mod table;
pub mod thesis;
pub mod trajectory;

pub(crate) use branch_scan::*;
use cuts::{piece_bounds, sub_line, validate_cuts};
pub use line::{Orientation, StraightLine};
pub use options::{Method, PlanOptions, Start, MIN_PERIOD};
pub use relax::Relaxation;
pub use search::PlanLimits;
pub use thesis::Tuning;
pub use trajectory::{Phase, Summary, ThesisReport, Trajectory};
use work_bounds::*;
pub use work_bounds::{BYTES_PER_PERIOD, MAX_WORKING_BYTES};

use line::BranchIk;
use search::{at_rest, push, History, Oracle};
use table::BranchTable;

/// The verifier's checks for a plan of `lines` made with `options`; set
/// points flagged in `off_path` (relaxation points) are exempt from the path checks.
pub fn checks_for(options: &PlanOptions, lines: &[StraightLine], off_path: Vec<bool>) -> Checks {
    Checks {
        period: options.period,
        smoothness: options.limits.smoothness,
        torque: options.limits.torque.then_some(options.limits.payload),
        path: lines.to_vec(),
        off_path,
        rest_after: !(options.method == Method::Thesis && options.relaxation == Relaxation::Printed),
        hand_speed: options.limits.hand_speed,
        hand_angular_speed: options.limits.hand_angular_speed,
    }
}

/// Plans one straight line from rest to rest.
///
/// # Errors
/// Invalid options, unreachable end points, a line that leaves the
/// workspace or a joint range or crosses a singularity ([`Error::Path`]),
/// and no trajectory within the bounds ([`Error::Infeasible`]).
pub fn plan_line<A: Arm + ?Sized>(arm: &A, line: &StraightLine, options: &PlanOptions) -> Result<Trajectory> {
    plan_path(arm, std::slice::from_ref(line), options)
}

/// Builds the lines of a path through `poses` (position m, Euler angles rad).
///
/// # Errors
/// Fewer than two poses, or non-finite input.
pub fn path_through(poses: &[(Vector3<f64>, Vector3<f64>)], orientation: Orientation) -> Result<Vec<StraightLine>> {
    if poses.len() < 2 {
        return Err(Error::InvalidParameter {
            name: "path".into(),
            detail: format!("needs at least two poses, got {}", poses.len()),
        });
    }
    poses.windows(2).map(|w| StraightLine::new(w[0].0, w[0].1, w[1].0, w[1].1, orientation)).collect()
}

/// Plans connected straight-line segments with a stop at each corner
/// (Section 6.3): each segment from rest to rest on the same branch; at a
/// corner the arm holds still for two periods, the instants after a stop at
/// which the finite differences still see the arrival.
///
/// # Errors
/// As [`plan_line`], naming the segment.
pub fn plan_path<A: Arm + ?Sized>(arm: &A, lines: &[StraightLine], options: &PlanOptions) -> Result<Trajectory> {
    plan_path_joined(arm, lines, options, &[])
}

/// As [`plan_path`], with the thesis method, and each line also cut at the
/// traveled lengths `cuts` (m from the start of the path), where the pieces
/// join without a stop: the hand-over of Section 6.4 (Procedure TS, Table
/// 6.7). Each piece is planned by FW, BW, BR and MFW towards rest at its end;
/// MFW's final search point, just short of the cut (a DEC-ACC break point),
/// is not relaxed but starts the next piece, whose FW takes its first
/// estimate from that state (eqs. 3.68-3.74). Only the last piece of a line
/// is relaxed to rest. The trajectory keeps the path's lines as its segments
/// (the cuts are on them, so every set point stays on its line).
///
/// # Errors
/// As [`plan_path`]; [`Error::InvalidParameter`] for cuts that are not
/// finite, increasing, strictly inside the path and off its corners, or with
/// the optimal method (which plans rest to rest).
pub fn plan_path_joined<A: Arm + ?Sized>(
    arm: &A,
    lines: &[StraightLine],
    options: &PlanOptions,
    cuts: &[f64],
) -> Result<Trajectory> {
    match plan_path_once(arm, lines, options, cuts) {
        Err(Error::Infeasible { detail, .. }) => {
            Err(Error::Infeasible { speed_scale: largest_speed_scale(arm, lines, options, cuts), detail })
        }
        other => other,
    }
}

/// For a request with no plan: the largest s in (0, 1) for which the same
/// request with bounds VB s, AB s^2, JB s^3 (the same motion played s times
/// as fast) has one, to 1 %, or None if even s = 1/64 has none. Torque
/// bounds then have the dynamic torques' headroom to work with.
fn largest_speed_scale<A: Arm + ?Sized>(
    arm: &A,
    lines: &[StraightLine],
    options: &PlanOptions,
    cuts: &[f64],
) -> Option<f64> {
    let feasible = |s: f64| {
        let mut o = options.clone();
        o.limits.smoothness = options.limits.smoothness.time_scaled(s);
        plan_path_once(arm, lines, &o, cuts).is_ok()
    };
    let mut lo = 1.0 / 64.0;
    if !feasible(lo) {
        return None;
    }
    let mut hi = 1.0;
    while hi - lo > 0.01 {
        let mid = 0.5 * (lo + hi);
        if feasible(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

fn plan_path_once<A: Arm + ?Sized>(
    arm: &A,
    lines: &[StraightLine],
    options: &PlanOptions,
    cuts: &[f64],
) -> Result<Trajectory> {
    options.validate()?;
    if lines.is_empty() {
        return Err(Error::InvalidParameter { name: "path".into(), detail: "has no segment".into() });
    }
    // Where each line starts along the path (m).
    let offsets: Vec<f64> = lines
        .iter()
        .scan(0.0, |acc, l| {
            let start = *acc;
            *acc += l.length();
            Some(start)
        })
        .collect();
    validate_cuts(lines, &offsets, options, cuts)?;
    if options.method == Method::Thesis && options.relaxation == Relaxation::Printed && lines.len() > 1 {
        return Err(Error::InvalidParameter {
            name: "relaxation".into(),
            detail: "the printed relaxation (eq. 3.79) does not end at the corner, so it cannot start the next segment; use stop or spline".into(),
        });
    }
    let clock = Instant::now();
    // Every corner and the end must be reachable at all before any branch is followed.
    for line in lines {
        arm.ik_branches(&line.pose_at(1.0), None)?;
    }
    let (q0, config, scans) = choose_start(arm, lines, options)?;
    // Bounded work before work starts: every segment's least number of
    // periods, from its joints' net motion and the bounds, against the caps.
    let cap = period_cap(options);
    let mut q_from = q0;
    for (s, (line, sc)) in lines.iter().zip(&scans).enumerate() {
        let least = periods_lower_bound(arm, line, &q_from, sc, options);
        if least.periods > cap as f64 {
            return Err(Error::Infeasible {
                detail: format!(
                    "segment {}: needs at least {:.4e} periods of {} s ({}), more than the {cap} allowed (max_periods = {}, and at most {} MiB of working memory at ~{} bytes per period)",
                    s + 1,
                    least.periods,
                    options.period,
                    least.reason,
                    options.max_periods,
                    MAX_WORKING_BYTES >> 20,
                    BYTES_PER_PERIOD
                ),
                speed_scale: None,
            });
        }
        q_from = sc.q_end;
    }
    let mut traj = trajectory::Builder::new(options.period, config, lines.to_vec());
    let mut q_start = q0;
    let mut thesis_reports = Vec::new();
    let mut corner_errors = Vec::new();
    let mut optimal_stats = Vec::new();
    for (s, line) in lines.iter().enumerate() {
        let sc = &scans[s];
        let oracle = Oracle::new(arm, line, config, options.period, &options.limits);
        if s > 0 {
            for _ in 0..differences::REST_TAIL {
                traj.push(q_start, s, 0.0, Phase::Dwell);
            }
        } else {
            traj.push(q_start, 0, 0.0, Phase::Dwell);
        }
        // The planners see the arm at rest at q_start.
        match options.method {
            Method::Thesis => {
                // The pieces of this line between the cuts (one piece without cuts),
                // and the joint vector at each piece's end, continuous on the branch.
                let bounds = piece_bounds(line, offsets[s], cuts);
                let pieces: Vec<StraightLine> = bounds.windows(2).map(|w| sub_line(line, w[0], w[1])).collect();
                let mut q_ends = Vec::with_capacity(pieces.len());
                let mut q_cut = q_start;
                for (p, piece) in pieces.iter().enumerate() {
                    if p + 1 == pieces.len() {
                        q_ends.push(sc.q_end);
                    } else {
                        q_cut = scan(arm, piece, config, q_cut, Some(s), SCAN_SAMPLES, false, false)?.q_end;
                        q_ends.push(q_cut);
                    }
                }
                let mut history: History = at_rest(q_start);
                // The path ratio reached on the whole line.
                let mut lambda = 0.0;
                for (p, piece) in pieces.iter().enumerate() {
                    let (a, b) = (bounds[p], bounds[p + 1]);
                    let last_piece = p + 1 == pieces.len();
                    let what = if pieces.len() > 1 {
                        format!("segment {}, piece {} of {}", s + 1, p + 1, pieces.len())
                    } else {
                        format!("segment {}", s + 1)
                    };
                    let oracle = Oracle::new(arm, piece, config, options.period, &options.limits);
                    let reversed = piece.reversed();
                    let back = Oracle::new(arm, &reversed, config, options.period, &options.limits);
                    // The piece starts at the set point the previous one ended on (at
                    // rest for the first): its ratio on this piece is <= 0.
                    let piece_base = traj.len() - 1;
                    let start_lambda = (lambda - a) / (b - a);
                    let tp =
                        thesis::plan_from(&oracle, &back, &options.tuning, start_lambda, history, p == 0, q_ends[p]);
                    for (pt, accel) in &tp.points {
                        let phase = if *accel { Phase::Acceleration } else { Phase::Deceleration };
                        traj.push(pt.q, s, a + pt.lambda * (b - a), phase);
                        history = push(&history, pt.q);
                    }
                    let last_lambda = tp.points.last().map_or(start_lambda, |p| p.0.lambda);
                    lambda = a + last_lambda * (b - a);
                    let k_last = piece_base + tp.points.len();
                    if tp.stalled {
                        return Err(Error::Infeasible {
                            detail: format!(
                                "{what}: Procedure ESLT stalled at lambda = {last_lambda:.6} (k = {k_last}): {}; passes: {}",
                                thesis::blocking(&oracle, last_lambda, &history),
                                tp.passes.join("; ")
                            ),
                            speed_scale: None,
                        });
                    }
                    // Relaxation joins the vicinity of the end (Section 3.4.3), not a
                    // pass that stopped far from it; nor does a hand-over.
                    let gap = (arm.fk(&history[0]).position - piece.p1).norm();
                    if gap > 0.05 * piece.length().max(1e-3) {
                        return Err(Error::Infeasible {
                            detail: format!(
                                "{what}: the deceleration pass stopped at lambda = {last_lambda:.6} (k = {k_last}), {gap:.4} m from the end: {}",
                                thesis::blocking(&oracle, last_lambda, &history)
                            ),
                            speed_scale: None,
                        });
                    }
                    if !last_piece {
                        // The hand-over: no relaxation; the next piece starts here.
                        thesis_reports.push(trajectory::thesis_report(
                            arm,
                            piece,
                            &tp,
                            &history,
                            &[],
                            options,
                            piece_base,
                        ));
                        continue;
                    }
                    let feasible = |q: &Joints, h: &History| {
                        oracle.differences_feasible(
                            q,
                            &differences::Differences::from_history(q, &h[0], &h[1], &h[2], options.period),
                        )
                    };
                    let relaxation_points = match options.relaxation {
                        Relaxation::Printed => {
                            Some(relax::printed(&history, options.period, &options.limits.smoothness))
                        }
                        // `feasible` checks VB/AB/JB, the joint ranges and, when on, the torques.
                        Relaxation::Stop => relax::stop_with(
                            &history,
                            &sc.q_end,
                            options.period,
                            &options.limits.smoothness,
                            (!options.limits.torque).then(|| arm.joint_ranges()),
                            &feasible,
                            options.max_periods,
                        ),
                        Relaxation::Spline => relax::spline(
                            &history,
                            &sc.q_end,
                            options.period,
                            &options.limits.smoothness,
                            &feasible,
                            options.max_periods,
                        ),
                    };
                    let Some(relaxation_points) = relaxation_points else {
                        return Err(Error::Infeasible {
                            detail: format!("{what}: no {:?} relaxation from the final search point (lambda = {last_lambda:.6}) within {} periods", options.relaxation, options.max_periods),
                            speed_scale: None,
                        });
                    };
                    let report =
                        trajectory::thesis_report(arm, piece, &tp, &history, &relaxation_points, options, piece_base);
                    for q in &relaxation_points {
                        let (_, lambda) = line.distance(&arm.fk(q).position);
                        traj.push(*q, s, lambda, Phase::Relaxation);
                    }
                    thesis_reports.push(report);
                }
            }
            Method::Optimal => {
                let table = sc.table.as_ref().expect("the optimal method's full scans keep their samples");
                let estimate = duration_estimate(sc, &options.limits) / options.period;
                let estimate = if estimate.is_finite() { estimate.clamp(1.0, cap as f64) } else { cap as f64 };
                let mut planner = optimal::Planner::new(&oracle, table, q_start);
                let planned = planner.plan(estimate, cap);
                let stats = planner.into_stats();
                let Some((lambdas, qs)) = planned else {
                    return Err(Error::Infeasible {
                        detail: format!("segment {}: no on-line trajectory within {cap} periods", s + 1),
                        speed_scale: None,
                    });
                };
                for k in 1..lambdas.len() {
                    let dd = lambdas[k] - lambdas[k - 1] - if k >= 2 { lambdas[k - 1] - lambdas[k - 2] } else { 0.0 };
                    let phase = if dd >= 0.0 { Phase::Acceleration } else { Phase::Deceleration };
                    traj.push(qs[k], s, lambdas[k], phase);
                }
                optimal_stats.push(stats);
            }
        }
        let end = traj.last_q();
        let corner = line.pose_at(1.0);
        let reached = arm.fk(&end);
        corner_errors.push((
            (reached.position - corner.position).norm(),
            crate::pose::rotation_angle_between(&reached.rotation, &corner.rotation),
        ));
        q_start = sc.q_end;
        if (end - sc.q_end).norm() > 1e-9 && options.relaxation != Relaxation::Printed {
            return Err(Error::Infeasible {
                detail: format!(
                    "segment {} ended {:.3e} rad from its final joint vector",
                    s + 1,
                    (end - sc.q_end).norm()
                ),
                speed_scale: None,
            });
        }
    }
    let checks = checks_for(options, lines, traj.off_path());
    let elapsed = clock.elapsed().as_secs_f64();
    let report = verify::verify(arm, traj.qs(), &checks);
    Ok(traj.finish(arm, options, report, thesis_reports, optimal_stats, corner_errors, elapsed))
}
