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
use crate::robot::{Arm, Configuration};
use crate::verify::{self, Checks};

pub(crate) mod band_lp;
pub use crate::path::{differences, line};
pub(crate) mod lp;
pub mod optimal;
pub mod relax;
pub mod search;
pub(crate) mod table;
pub mod thesis;
pub mod trajectory;

pub use line::{Orientation, StraightLine};
pub use relax::Relaxation;
pub use search::PlanLimits;
pub use thesis::Tuning;
pub use trajectory::{Phase, Summary, ThesisReport, Trajectory};

use line::BranchIk;
use search::{at_rest, push, History, Oracle};
use table::BranchTable;

/// The shortest servo period accepted (s).
pub const MIN_PERIOD: f64 = 1e-4;

/// Which planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Chapter 3 as written.
    Thesis,
    /// The fewest servo periods (the default).
    #[default]
    Optimal,
}

/// How the arm configuration at the start is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Start {
    /// An in-range branch that stays in range along the whole line,
    /// preferring the fastest (by a lower estimate of its duration).
    #[default]
    Auto,
    /// The branch with these flags.
    Flags(Configuration),
    /// This joint vector (rad), which must reach the start pose.
    Joints(Joints),
}

/// Everything a plan needs besides the arm and the path.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Servo period T (s), > 0.
    pub period: f64,
    /// Bounds.
    pub limits: PlanLimits,
    /// Planner.
    pub method: Method,
    /// Chapter 3 tunables (method Thesis).
    pub tuning: Tuning,
    /// Relaxation after the final search point (method Thesis).
    pub relaxation: Relaxation,
    /// Start configuration.
    pub start: Start,
    /// Give up beyond this many periods per segment.
    pub max_periods: usize,
}

impl PlanOptions {
    /// The thesis's setting: Table 6.2 bounds, torque off, at period `period`.
    pub fn thesis(period: f64, method: Method) -> Self {
        Self {
            period,
            limits: PlanLimits::thesis(),
            method,
            tuning: Tuning::default(),
            relaxation: Relaxation::default(),
            start: Start::Auto,
            max_periods: 20_000,
        }
    }

    /// Checks the options.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the option.
    pub fn validate(&self) -> Result<()> {
        if !(self.period > 0.0 && self.period.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "period".into(),
                detail: format!("must be a positive number of seconds, got {}", self.period),
            });
        }
        // Below 0.1 ms the set-point count of any motion (and the finite
        // differences' 1/T^3) leave the range this planner is built for.
        if self.period < MIN_PERIOD {
            return Err(Error::InvalidParameter {
                name: "period".into(),
                detail: format!("{} s is below the shortest supported servo period, {MIN_PERIOD} s", self.period),
            });
        }
        self.limits.smoothness.validate()?;
        self.limits.payload.validate()?;
        for (name, v) in
            [("hand_speed", self.limits.hand_speed), ("hand_angular_speed", self.limits.hand_angular_speed)]
        {
            if let Some(v) = v {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(Error::InvalidParameter {
                        name: name.into(),
                        detail: format!("must be positive, got {v}"),
                    });
                }
            }
        }
        let t = &self.tuning;
        for (name, v) in
            [("delta1", t.delta1), ("delta2", t.delta2), ("kd", t.kd), ("rho2_fw", t.rho2_fw), ("rho2_mfw", t.rho2_mfw)]
        {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    detail: format!("must be finite and >= 0, got {v}"),
                });
            }
        }
        if t.rho1_fw >= t.rho2_fw || t.rho1_mfw >= t.rho2_mfw {
            return Err(Error::InvalidParameter {
                name: "rho1/rho2".into(),
                detail: format!(
                    "rho1 must be below rho2 (FW {} / {}, MFW {} / {})",
                    t.rho1_fw, t.rho2_fw, t.rho1_mfw, t.rho2_mfw
                ),
            });
        }
        if t.max_bisections == 0 {
            return Err(Error::InvalidParameter { name: "max_bisections".into(), detail: "must be at least 1".into() });
        }
        Ok(())
    }
}

/// Samples per line in the branch scan: joint continuity is checked at
/// 1/1024 steps of lambda, the Jacobian's smallest singular value at every
/// fourth sample (1/256): a PUMA singularity crossed by a straight line
/// shows in either test over several samples.
const SCAN_SAMPLES: usize = 1024;
/// Samples of the coarse scan that ranks candidate branches (no singular values).
const RANK_SAMPLES: usize = 64;
/// Below this smallest singular value of J (m or rad per rad) a line is
/// declared to cross a singularity.
const SINGULAR_SIGMA: f64 = 1e-5;

/// What the scan found along one branch.
#[derive(Debug, Clone)]
pub(crate) struct Scan {
    /// q at lambda = 1, reached continuously from the start.
    pub(crate) q_end: Joints,
    /// Total variation of each joint along the line (rad).
    pub(crate) variation: Joints,
    /// q and dq/dlambda at every sample (full scans only).
    pub(crate) table: Option<BranchTable>,
}

/// Whether the smallest singular value of J is at least `threshold`,
/// deciding cheaply where possible: with the LU factors at hand,
/// sigma_min >= |det J| / ||J||_F^5 (every other singular value is at most
/// ||J||_2 <= ||J||_F), and sigma_min = 1 / ||J^-1||_2 >= 1 / ||J^-1||_F.
/// Only when both bounds fall short is the SVD computed. Returns the
/// smallest singular value when it was computed and is below the threshold.
fn singular_below(
    j: &nalgebra::Matrix6<f64>,
    lu: &nalgebra::LU<f64, nalgebra::U6, nalgebra::U6>,
    threshold: f64,
) -> Option<f64> {
    let det = lu.determinant().abs();
    let frob = j.norm();
    if det >= threshold * frob.powi(5) {
        return None;
    }
    if let Some(inv) = lu.try_inverse() {
        let inv_frob = inv.norm();
        if inv_frob.is_finite() && inv_frob * threshold <= 1.0 {
            return None;
        }
    }
    let sigma = j.singular_values().min();
    (sigma < threshold).then_some(sigma)
}

/// Follows the line on `config` from `q_start` at 1/`samples` steps of
/// lambda: the line must stay in the workspace, in the joint ranges, away
/// from singularities (checked at every fourth sample when
/// `singular_values`), and continuous (no branch change). With `record` the
/// samples are kept as the branch's [`BranchTable`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn scan<A: Arm + ?Sized>(
    arm: &A,
    line: &StraightLine,
    config: Configuration,
    q_start: Joints,
    segment: Option<usize>,
    samples: usize,
    singular_values: bool,
    record: bool,
) -> Result<Scan> {
    let ik = BranchIk { arm, line, config };
    let ranges = arm.joint_ranges();
    let mut q = q_start;
    let mut variation = Joints::zeros();
    let singular = |lambda: f64, q: &Joints| Error::Singular {
        what: "the Jacobian",
        detail: format!("at lambda = {lambda:.9}, q = {:?} rad", q.as_slice()),
    };
    let path_error = |lambda: f64, e: Error| Error::Path { lambda, segment, detail: e.to_string() };
    // dq/dlambda = J^-1 tangent, with the LU factors kept for the singularity test.
    let slope = |lambda: f64, q: &Joints| {
        let j = arm.jacobian(q);
        let lu = j.lu();
        let dq = lu.solve(&line.tangent(lambda)).filter(|v| v.iter().all(|x| x.is_finite()));
        (j, lu, dq)
    };
    let (_, _, dq0) = slope(0.0, &q);
    let mut dq_prev = dq0.ok_or_else(|| path_error(0.0, singular(0.0, &q)))?;
    let mut table = record.then(|| BranchTable::with_capacity(samples));
    if let Some(t) = table.as_mut() {
        t.push(q, dq_prev);
    }
    let h = 1.0 / samples as f64;
    for j in 1..=samples {
        let lambda = j as f64 / samples as f64;
        let next = ik.q_at(lambda, &q).map_err(|e| path_error(lambda, e))?;
        if let Err(e) = ranges.check(&next) {
            return Err(Error::Path {
                lambda,
                segment,
                detail: format!("the {config} branch leaves its joint range: {e}"),
            });
        }
        let (jac, lu, dq) = slope(lambda, &next);
        if singular_values && (j % 4 == 0 || j == samples) {
            if let Some(sigma) = singular_below(&jac, &lu, SINGULAR_SIGMA) {
                return Err(Error::Path { lambda, segment, detail: format!("the line crosses a singularity: smallest singular value of J is {sigma:.3e} < {SINGULAR_SIGMA:.0e}") });
            }
        }
        let dq = dq.ok_or_else(|| path_error(lambda, singular(lambda, &next)))?;
        let step = next - q;
        for i in 0..6 {
            // A smooth branch moves by about the mean slope times the step; a
            // jump several times larger (plus a floor) is a branch change.
            let expected = 0.5 * (dq[i].abs() + dq_prev[i].abs()) * h;
            if step[i].abs() > 4.0 * expected + 1e-3 {
                return Err(Error::Path {
                    lambda,
                    segment,
                    detail: format!(
                        "joint {} jumps by {:.4} rad between lambda {:.6} and {:.6}: the {config} branch changes (a singularity is crossed)",
                        i + 1,
                        step[i],
                        lambda - h,
                        lambda
                    ),
                });
            }
        }
        variation += step.abs();
        q = next;
        dq_prev = dq;
        if let Some(t) = table.as_mut() {
            t.push(q, dq);
        }
    }
    if let Some(t) = table.as_mut() {
        t.finish();
    }
    Ok(Scan { q_end: q, variation, table })
}

/// A lower estimate of the duration (s) of a line on a branch: the slowest
/// joint's rest-to-rest time over its total travel.
fn duration_estimate(scan: &Scan, limits: &PlanLimits) -> f64 {
    let b = &limits.smoothness;
    (0..6)
        .map(|i| optimal::scurve_time(scan.variation[i], b.velocity[i], b.acceleration[i], b.jerk[i]))
        .fold(0.0, f64::max)
}

/// Scans every segment of a path in turn on one branch, each from the
/// previous segment's end; returns the scans or the first failure.
fn scan_path<A: Arm + ?Sized>(
    arm: &A,
    lines: &[StraightLine],
    config: Configuration,
    q0: Joints,
    samples: usize,
    singular_values: bool,
    record: bool,
) -> Result<Vec<Scan>> {
    let mut out = Vec::with_capacity(lines.len());
    let mut q = q0;
    for (s, line) in lines.iter().enumerate() {
        let segment = (lines.len() > 1).then_some(s);
        let sc = scan(arm, line, config, q, segment, samples, singular_values, record)?;
        q = sc.q_end;
        out.push(sc);
    }
    Ok(out)
}

/// How far along a path an error got: (segment, lambda), for choosing which failure to report.
fn progress_of(e: &Error) -> (usize, f64) {
    match e {
        Error::Path { lambda, segment, .. } => (segment.unwrap_or(0), *lambda),
        _ => (0, 0.0),
    }
}

/// The start joint vector and configuration, and the scans along the path.
fn choose_start<A: Arm + ?Sized>(
    arm: &A,
    lines: &[StraightLine],
    options: &PlanOptions,
) -> Result<(Joints, Configuration, Vec<Scan>)> {
    let start_pose = lines[0].pose_at(0.0);
    let candidates: Vec<(Joints, Configuration)> = match options.start {
        Start::Joints(q) => {
            arm.joint_ranges().check(&q)?;
            let pose = arm.fk(&q);
            let dp = (pose.position - start_pose.position).norm();
            let dr = crate::pose::rotation_angle_between(&pose.rotation, &start_pose.rotation);
            if dp > 1e-9 || dr > 1e-9 {
                return Err(Error::InvalidParameter {
                    name: "start joint vector".into(),
                    detail: format!("its hand pose is {dp:.3e} m and {dr:.3e} rad from the line's start"),
                });
            }
            vec![(q, arm.configuration(&q))]
        }
        Start::Flags(config) => arm
            .ik(&start_pose, &crate::robot::IkQuery { config: Some(config), ..Default::default() })?
            .into_iter()
            .map(|s| (s.q, config))
            .collect(),
        Start::Auto => {
            arm.ik(&start_pose, &crate::robot::IkQuery::default())?.into_iter().map(|s| (s.q, s.config)).collect()
        }
    };
    // Rank the candidates by a coarse scan, then scan the best fully (falling
    // back to the next if the full scan finds a singularity the coarse one missed).
    let mut ranked: Vec<(f64, f64, Joints, Configuration)> = Vec::new();
    let mut failures: Vec<(Configuration, Error)> = Vec::new();
    for (q, config) in candidates {
        match scan_path(arm, lines, config, q, RANK_SAMPLES, false, false) {
            Ok(scans) => {
                let estimate: f64 = scans.iter().map(|sc| duration_estimate(sc, &options.limits)).sum();
                ranked.push((estimate, q.norm(), q, config));
            }
            Err(e) => failures.push((config, e)),
        }
    }
    // Prefer the fastest; among equals (q6 differing by a turn), the smaller |q|.
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    for (_, _, q, config) in ranked {
        match scan_path(arm, lines, config, q, SCAN_SAMPLES, true, options.method == Method::Optimal) {
            Ok(scans) => return Ok((q, config, scans)),
            Err(e) => failures.push((config, e)),
        }
    }
    // Report the branch that got farthest, and list the others.
    failures.sort_by(|a, b| {
        let (sa, la) = progress_of(&a.1);
        let (sb, lb) = progress_of(&b.1);
        sb.cmp(&sa).then(lb.total_cmp(&la))
    });
    let mut failures = failures.into_iter();
    let Some((config, farthest)) = failures.next() else {
        return Err(Error::NoSolution { detail: "no start configuration".into() });
    };
    if options.start != Start::Auto && failures.len() == 0 {
        return Err(farthest);
    }
    let (segment, lambda) = progress_of(&farthest);
    let others: Vec<String> = failures.map(|(c, e)| format!("[{c}] {e}")).collect();
    Err(Error::Path {
        lambda,
        segment: (lines.len() > 1).then_some(segment),
        detail: format!(
            "no configuration branch follows the whole path; the farthest, {config}, fails: {farthest}{}",
            if others.is_empty() { String::new() } else { format!(" (other branches: {})", others.join("; ")) }
        ),
    })
}

/// The most working memory one plan may use (bytes): 8 GiB, a third of a
/// 24 GiB machine. With [`BYTES_PER_PERIOD`] it caps the periods of a segment
/// beside [`PlanOptions::max_periods`].
pub const MAX_WORKING_BYTES: usize = 8 << 30;

/// An upper estimate of the planners' working memory per period (bytes),
/// measured by `benches/plan.rs` (about 2-3 kB for "optimal", torque bounds off).
pub const BYTES_PER_PERIOD: usize = 4096;

/// The most periods a segment may take: `max_periods`, and no more than
/// [`MAX_WORKING_BYTES`] of working memory.
fn period_cap(options: &PlanOptions) -> usize {
    options.max_periods.clamp(1, MAX_WORKING_BYTES / BYTES_PER_PERIOD)
}

/// A lower bound on a segment's number of periods, and what sets it.
#[derive(Debug, Clone)]
struct LeastPeriods {
    periods: f64,
    reason: String,
}

/// A lower bound on the periods of one segment from rest to rest. For a
/// joint that moves by D (net, along the branch), K periods with
/// |first difference| <= VB T cover at most K VB T; with |second difference|
/// <= AB T^2 the velocity grows and shrinks by AB T^2 a step, so at most
/// AB T^2 (K + 1)^2 / 4; with |third difference| <= JB T^3 the continuous
/// bound J tau^3 / 32 (four jerk phases of tau / 4) taken with a factor 2 to
/// spare for the discrete sequence. The hand's path length and turning angle
/// give the same for the hand speed limits. Used to refuse impossible work
/// before it starts; a refusal never depends on the planner itself.
fn periods_lower_bound<A: Arm + ?Sized>(
    arm: &A,
    line: &StraightLine,
    q_start: &Joints,
    scan: &Scan,
    options: &PlanOptions,
) -> LeastPeriods {
    let t = options.period;
    let b = &options.limits.smoothness;
    let mut best = LeastPeriods { periods: 0.0, reason: "no motion".into() };
    let mut consider = |periods: f64, reason: &dyn Fn() -> String| {
        // NaN or infinity counts as unbounded.
        let periods = if periods.is_nan() { f64::INFINITY } else { periods };
        if periods > best.periods {
            best = LeastPeriods { periods, reason: reason() };
        }
    };
    for i in 0..6 {
        let d = (scan.q_end[i] - q_start[i]).abs();
        if d == 0.0 {
            continue;
        }
        consider(d / (b.velocity[i] * t), &|| {
            format!("joint {} moves {d:.4} rad within VB = {:.4e} rad/s", i + 1, b.velocity[i])
        });
        consider(2.0 * (d / (b.acceleration[i] * t * t)).sqrt() - 1.0, &|| {
            format!("joint {} moves {d:.4} rad within AB = {:.4e} rad/s^2", i + 1, b.acceleration[i])
        });
        consider((16.0 * d / (b.jerk[i] * t * t * t)).cbrt() - 2.0, &|| {
            format!("joint {} moves {d:.4} rad within JB = {:.4e} rad/s^3", i + 1, b.jerk[i])
        });
    }
    if let Some(v) = options.limits.hand_speed {
        let len = line.length();
        consider(len / (v * t), &|| format!("the hand travels {len:.4} m within {v:.4e} m/s"));
    }
    if let Some(w) = options.limits.hand_angular_speed {
        let a = arm.fk(q_start).rotation;
        let angle = crate::pose::rotation_angle_between(&a, &line.rotation_at(1.0));
        consider(angle / (w * t), &|| format!("the hand turns {angle:.4} rad within {w:.4e} rad/s"));
    }
    best
}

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

/// The part of `line` between path ratios `a` and `b` (the same line, so
/// that set points on the part are on the line).
fn sub_line(line: &StraightLine, a: f64, b: f64) -> StraightLine {
    if a == 0.0 && b == 1.0 {
        return *line;
    }
    let d = line.p1 - line.p0;
    StraightLine::new(line.p0 + d * a, line.euler_at(a), line.p0 + d * b, line.euler_at(b), line.orientation)
        .expect("finite")
}

/// The path ratios [0, ..., 1] of line `s` (starting `offset` m along the
/// path) at which the cuts fall inside it.
fn piece_bounds(line: &StraightLine, offset: f64, cuts: &[f64]) -> Vec<f64> {
    let len = line.length();
    let mut bounds = vec![0.0];
    bounds.extend(cuts.iter().filter(|&&c| c > offset && c < offset + len).map(|&c| (c - offset) / len));
    bounds.push(1.0);
    bounds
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

/// Checks the cuts of [`plan_path_joined`].
fn validate_cuts(lines: &[StraightLine], offsets: &[f64], options: &PlanOptions, cuts: &[f64]) -> Result<()> {
    if cuts.is_empty() {
        return Ok(());
    }
    if options.method != Method::Thesis {
        return Err(Error::InvalidParameter {
            name: "cuts".into(),
            detail: "pieces joined without a stop need the thesis method (FW/MFW hand-over); the optimal method plans rest to rest".into(),
        });
    }
    let total: f64 = lines.iter().map(StraightLine::length).sum();
    // 0.1 mm: a cut closer than that to a corner or another cut would leave
    // a piece no servo step fits (the thesis line moves ~1 mm per period at speed).
    const MIN_PIECE: f64 = 1e-4;
    let mut previous = 0.0;
    for (i, &c) in cuts.iter().enumerate() {
        let near_corner = offsets.iter().chain(std::iter::once(&total)).any(|&o| (c - o).abs() < MIN_PIECE);
        if !c.is_finite() || c < previous + MIN_PIECE || c > total - MIN_PIECE || near_corner {
            return Err(Error::InvalidParameter {
                name: format!("cuts[{i}]"),
                detail: format!(
                    "{c} m must be finite, increasing by at least {MIN_PIECE} m, and at least {MIN_PIECE} m from the path's corners and ends (0 to {total} m)"
                ),
            });
        }
        previous = c;
    }
    Ok(())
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
