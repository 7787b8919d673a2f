//! Chapter 3 as written: Algorithm FW, Algorithm BW, Procedure BR with
//! Algorithm MFW, Procedure ESLT (Sections 3.3-3.4).
//!
//! Steps FW4-FW8 are lost from the transcript; they are reconstructed as in
//! `seed/READING.md`: FW4 forms the pose on the line, FW5 solves IK on the
//! branch of the previous set point, FW6 forms the differences and torques,
//! FW7 keeps the feasible end of the bracket, FW8 stops after the bisection
//! limit or when the bracket is narrower than delta2 times the initial estimate.

use nalgebra::Vector3;

use crate::error::Result;
use crate::limits::Joints;
use crate::plan::search::{at_rest, push, History, Oracle};
use crate::pose::rotation_error;
use crate::robot::Arm;

/// The tunables of Chapter 3, with the thesis's values as defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// rho1 of Algorithm FW (Section 6.1.1: 1).
    pub rho1_fw: f64,
    /// rho2 of Algorithm FW (2).
    pub rho2_fw: f64,
    /// rho1 of Algorithm MFW (0).
    pub rho1_mfw: f64,
    /// rho2 of Algorithm MFW (1).
    pub rho2_mfw: f64,
    /// delta1, the global stopping constant (Table 6.1: 1e-6), in lambda.
    pub delta1: f64,
    /// delta2, the bisection stopping constant (Table 6.1: 1e-4), relative to the initial estimate.
    pub delta2: f64,
    /// k_d of BR1, the weight of the velocity mismatch (s). The thesis gives no
    /// value; one servo period's worth, 0.01 s, is the default.
    pub kd: f64,
    /// The bisection limit (14 in Section 3.3.3).
    pub max_bisections: u32,
    /// Declare a pass failed as soon as its bracket end (rho1 times the
    /// estimate for FW, the estimate for MFW) violates a bound, the literal
    /// reading of Section 3.4.2. When false (the default) the search first
    /// widens around the estimate by factors 1 +- 2^-13 ... 1 +- 2^-1: on the
    /// thesis line the estimate of eq. (3.74) falls a hair (1e-4 relative)
    /// below a feasible window only 0.2 % wide from k = 116 on, and the thesis
    /// reports a completed forward pass of 121 points, which the widening
    /// reproduces.
    pub strict_estimate: bool,
}

impl Default for Tuning {
    fn default() -> Self {
        Self {
            rho1_fw: 1.0,
            rho2_fw: 2.0,
            rho1_mfw: 0.0,
            rho2_mfw: 1.0,
            delta1: 1e-6,
            delta2: 1e-4,
            kd: 0.01,
            max_bisections: 14,
            strict_estimate: false,
        }
    }
}

/// One set point found by a search pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchPoint {
    /// Path ratio lambda of the pass's line.
    pub lambda: f64,
    /// Joint vector (rad).
    pub q: Joints,
    /// Bisections used (m of FW8).
    pub bisections: u32,
}

/// How a pass ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassEnd {
    /// The next step would reach or pass the end of the line ("stopped by delta1").
    Completed,
    /// The lower end of the bracket (rho1 times the estimate) violated a bound (FW failure).
    EstimateInfeasible,
    /// The deceleration pass came to rest short of the end (MFW: the smallest feasible step fell below delta1).
    Stalled,
    /// No feasible step in the bracket at all.
    NoFeasibleStep,
    /// The line left the workspace or met a singularity.
    Kinematics,
    /// The pass exceeded its step limit.
    StepLimit,
}

/// A pass: its points (after the starting point) and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Pass {
    /// The set points found, in order.
    pub points: Vec<SearchPoint>,
    /// Why it stopped.
    pub end: PassEnd,
}

/// Largest number of steps of one pass; a pass on any line the arm can
/// travel ends long before (the thesis line takes ~170 at 10 ms).
const MAX_PASS_STEPS: usize = 200_000;

/// Eqs. (3.13)-(3.19): the allowable joint positions at k from the history.
fn position_bounds<A: Arm + ?Sized>(o: &Oracle<'_, A>, h: &History) -> (Joints, Joints) {
    let t = o.period;
    let b = &o.limits.smoothness;
    let qd1 = (h[0] - h[1]) / t;
    let qdd1 = (h[0] - h[1] * 2.0 + h[2]) / (t * t);
    let mut lo = Joints::zeros();
    let mut hi = Joints::zeros();
    for i in 0..6 {
        let acc_min = (-b.acceleration[i]).max(qdd1[i] - b.jerk[i] * t); // eq. (3.13)
        let acc_max = b.acceleration[i].min(qdd1[i] + b.jerk[i] * t); // eq. (3.14)
        let vel_min = (-b.velocity[i]).max(t * acc_min + qd1[i]); // eq. (3.16)
        let vel_max = b.velocity[i].min(t * acc_max + qd1[i]); // eq. (3.17)
        lo[i] = t * vel_min + h[0][i]; // eq. (3.19)
        hi[i] = t * vel_max + h[0][i];
    }
    (lo, hi)
}

/// Eqs. (3.61)-(3.67): the initial estimate of lambda(1) from rest at `q0`.
/// The orientation terms use the angular velocity and a rotation vector
/// instead of Euler rates, which are undefined at the thesis's start (beta = 90 deg).
fn first_estimate<A: Arm + ?Sized>(o: &Oracle<'_, A>, lambda0: f64, q0: &Joints) -> f64 {
    let (lo, hi) = position_bounds(o, &at_rest(*q0));
    let j = o.arm.jacobian(q0);
    let tangent = o.line.tangent(lambda0);
    let start = o.arm.fk(q0);
    let mut best = f64::INFINITY;
    for row in 0..6 {
        let dir = tangent[row];
        if dir.abs() < 1e-12 {
            continue; // "no constraint" when the line does not move along this axis
        }
        // Eqs. (3.62)-(3.66): each joint to the limit that moves this coordinate forward.
        let q_hat = Joints::from_fn(|c, _| if (j[(row, c)] >= 0.0) == (dir > 0.0) { hi[c] } else { lo[c] });
        let reached = o.arm.fk(&q_hat);
        let moved = if row < 3 {
            reached.position[row] - start.position[row]
        } else {
            rotation_error(&start.rotation, &reached.rotation)[row - 3]
        };
        let estimate = moved / dir; // eq. (3.64)
        if estimate > 0.0 && estimate.is_finite() {
            best = best.min(estimate); // eq. (3.67)
        }
    }
    if best.is_finite() {
        best
    } else {
        1e-9
    }
}

/// Eqs. (3.68)-(3.74): the initial estimate of Delta lambda(k), k >= 2.
fn next_estimate<A: Arm + ?Sized>(o: &Oracle<'_, A>, h: &History) -> f64 {
    let (lo, hi) = position_bounds(o, h);
    let q_hat = (lo + hi) * 0.5; // eq. (3.68)
    let qd_hat = (q_hat - h[0]) / o.period; // eq. (3.69)
    let j = o.arm.jacobian(&q_hat);
    let v_hat: Vector3<f64> = j.fixed_view::<3, 6>(0, 0) * qd_hat; // eq. (3.70)
    let d = o.line.p1 - o.line.p0;
    let len = d.norm();
    if len > 1e-12 {
        o.period * d.dot(&v_hat) / (len * len) // eq. (3.74), l_total = |p1 - p0|
    } else {
        // A pure rotation: project the angular velocity on the line's rotation instead.
        let w: Vector3<f64> = j.fixed_view::<3, 6>(3, 0) * qd_hat;
        let t = o.line.tangent(0.0);
        let axis = Vector3::new(t[3], t[4], t[5]);
        o.period * axis.dot(&w) / axis.norm_squared().max(1e-300)
    }
}

/// Which way the bisection moves on success.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Goal {
    /// FW: the largest feasible step (acceleration portion).
    Largest,
    /// MFW: the smallest feasible step (deceleration portion, MFW7).
    Smallest,
}

/// Runs FW (goal Largest) or MFW (goal Smallest) from `lambda` with `history`
/// (history[0] is the joint vector at `lambda`).
fn run_pass<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    tuning: &Tuning,
    mut lambda: f64,
    mut history: History,
    from_rest: bool,
    goal: Goal,
) -> Pass {
    let (rho1, rho2) = match goal {
        Goal::Largest => (tuning.rho1_fw, tuning.rho2_fw),
        Goal::Smallest => (tuning.rho1_mfw, tuning.rho2_mfw),
    };
    let mut points = Vec::new();
    let eval = |lambda: f64, reference: &Joints| -> Result<Joints> { o.ik.q_at(lambda, reference) };
    for k in 1..=MAX_PASS_STEPS {
        let first = k == 1 && from_rest;
        // FW3: the initial estimate and the bracket.
        let estimate = if first { first_estimate(o, lambda, &history[0]) } else { next_estimate(o, &history) };
        if !(estimate > 0.0) {
            return Pass { points, end: PassEnd::NoFeasibleStep };
        }
        let mut low = if first { 0.0 } else { rho1 * estimate };
        let mut high = rho2 * estimate;
        let feasible = |step: f64| -> std::result::Result<Option<Joints>, ()> {
            if step <= 0.0 {
                // Standing still: feasible if holding the last joint vector is.
                let q = history[0];
                return Ok(o.feasible(&q, &history).then_some(q));
            }
            match eval(lambda + step, &history[0]) {
                Ok(q) => Ok(o.feasible(&q, &history).then_some(q)),
                Err(_) => Err(()),
            }
        };
        let mut accepted: Option<(f64, Joints)> = None;
        let mut m = 0;
        // The widening probe around an infeasible bracket end: nearest factors first.
        let widen = |center: f64| -> Option<(f64, Joints)> {
            for j in (1..=13).rev() {
                let f = 2f64.powi(-j);
                for factor in [1.0 + f, 1.0 - f] {
                    if let Ok(Some(q)) = feasible(center * factor) {
                        return Some((center * factor, q));
                    }
                }
            }
            None
        };
        match goal {
            Goal::Largest => {
                if low > 0.0 {
                    match feasible(low) {
                        Ok(Some(q)) => accepted = Some((low, q)),
                        Ok(None) if !tuning.strict_estimate => match widen(low) {
                            Some((s, q)) => {
                                low = s;
                                high = high.max(2.0 * s);
                                accepted = Some((s, q));
                            }
                            None => return Pass { points, end: PassEnd::EstimateInfeasible },
                        },
                        Ok(None) => return Pass { points, end: PassEnd::EstimateInfeasible },
                        Err(()) => return Pass { points, end: PassEnd::Kinematics },
                    }
                }
                // FW4-FW8.
                while m < tuning.max_bisections && high - low > tuning.delta2 * estimate {
                    let mid = 0.5 * (low + high);
                    m += 1;
                    match feasible(mid) {
                        Ok(Some(q)) => {
                            low = mid;
                            accepted = Some((mid, q));
                        }
                        _ => high = mid,
                    }
                }
            }
            Goal::Smallest => {
                match feasible(high) {
                    Ok(Some(q)) => accepted = Some((high, q)),
                    _ if tuning.strict_estimate => return Pass { points, end: PassEnd::EstimateInfeasible },
                    _ => match widen(high) {
                        Some((s, q)) => {
                            high = s;
                            low = low.min(0.5 * s);
                            accepted = Some((s, q));
                        }
                        None => return Pass { points, end: PassEnd::NoFeasibleStep },
                    },
                }
                // MFW7: a feasible estimate becomes the upper end.
                while m < tuning.max_bisections && high - low > tuning.delta2 * estimate {
                    let mid = 0.5 * (low + high);
                    m += 1;
                    match feasible(mid) {
                        Ok(Some(q)) => {
                            high = mid;
                            accepted = Some((mid, q));
                        }
                        _ => low = mid,
                    }
                }
            }
        }
        let Some((step, q)) = accepted else {
            return Pass { points, end: PassEnd::NoFeasibleStep };
        };
        // "Completed": the chosen next step reaches or passes the end of the line.
        if lambda + step >= 1.0 - tuning.delta1 {
            return Pass { points, end: PassEnd::Completed };
        }
        if goal == Goal::Smallest && step < tuning.delta1 {
            return Pass { points, end: PassEnd::Stalled };
        }
        lambda += step;
        history = push(&history, q);
        points.push(SearchPoint { lambda, q, bisections: m });
    }
    Pass { points, end: PassEnd::StepLimit }
}

/// Why no step is possible from a state: the bounds violated at the initial
/// estimate of eqs. (3.68)-(3.74) and at half of it.
pub(crate) fn blocking<A: Arm + ?Sized>(o: &Oracle<'_, A>, lambda: f64, history: &History) -> String {
    let estimate = next_estimate(o, history);
    let mut parts = Vec::new();
    for factor in [1.0, 0.5] {
        let step = (estimate * factor).max(1e-9);
        match o.ik.q_at((lambda + step).min(1.0), &history[0]) {
            Ok(q) => {
                let v = o.violations(&q, history);
                if !v.is_empty() {
                    parts.push(format!("a step of {step:.3e} in lambda violates {}", v.join(", ")));
                }
            }
            Err(e) => parts.push(format!("a step of {step:.3e} in lambda: {e}")),
        }
    }
    if parts.is_empty() {
        "every probed step is feasible but the pass could not continue".into()
    } else {
        parts.join("; ")
    }
}

/// Algorithm FW from rest at lambda0 with joint vector q0.
pub(crate) fn forward<A: Arm + ?Sized>(o: &Oracle<'_, A>, tuning: &Tuning, lambda0: f64, q0: Joints) -> Pass {
    run_pass(o, tuning, lambda0, at_rest(q0), true, Goal::Largest)
}

/// Algorithm FW continuing from a moving state (ESLT4).
pub(crate) fn forward_from<A: Arm + ?Sized>(o: &Oracle<'_, A>, tuning: &Tuning, lambda: f64, history: History) -> Pass {
    run_pass(o, tuning, lambda, history, false, Goal::Largest)
}

/// Algorithm MFW from a state on the line.
pub(crate) fn decelerate<A: Arm + ?Sized>(o: &Oracle<'_, A>, tuning: &Tuning, lambda: f64, history: History) -> Pass {
    run_pass(o, tuning, lambda, history, false, Goal::Smallest)
}

/// A decomposition of the line into the thesis's portions.
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisPlan {
    /// On-line set points after the start (lambda, q, phase is_acceleration).
    pub points: Vec<(SearchPoint, bool)>,
    /// Indices k of the break points (the last acceleration set point of each portion).
    pub break_points: Vec<usize>,
    /// Forward search points of the first FW pass (including k = 0).
    pub forward_points: usize,
    /// Backward search points of BW (including its k = 0), when it ran.
    pub backward_points: Option<usize>,
    /// Whether Procedure ESLT was needed.
    pub eslt: bool,
    /// Whether ESLT stopped without progress: no pass could move on, so the
    /// line has no trajectory within these bounds from where it stands.
    pub stalled: bool,
    /// A log of the passes (for the summary).
    pub passes: Vec<String>,
    /// Table 6.3-like rows: (break point k, MFW end, final search point k_g, its lambda, its q, the history at k_g).
    pub candidates: Vec<Candidate>,
}

/// The result of a deceleration pass from one candidate break point (Procedure BR).
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Break point set-point index s.
    pub break_point: usize,
    /// Whether MFW reached the end ("REACHABLE" in Table 6.3).
    pub reachable: bool,
    /// Final search point index k_g.
    pub final_k: usize,
    /// Final search point lambda.
    pub final_lambda: f64,
    /// Joint history at k_g (newest first).
    pub history: History,
}

/// The full Chapter 3 procedure on one line, from the state `start` (joint
/// history, newest first; at rest when `from_rest`) at `lambda0` to rest at
/// q1 (lambda = 1): FW and BW, then BR and MFW, or ESLT when a pass fails.
/// From a moving state it is the second segment of Section 6.4,
/// "planned by applying the algorithms FW and MFW with the initial estimate
/// of Delta lambda(k) obtained from the last trajectory set point of the first
/// segment": FW's first estimate comes from eqs. (3.68)-(3.74) on `start`,
/// and BR and ESLT see `start` as the set points before the pass.
pub(crate) fn plan_from<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    backward: &Oracle<'_, A>,
    tuning: &Tuning,
    lambda0: f64,
    start: History,
    from_rest: bool,
    q1: Joints,
) -> ThesisPlan {
    let fw = run_pass(o, tuning, lambda0, start, from_rest, Goal::Largest);
    let mut passes = vec![format!("FW from lambda {lambda0}: {} points, {:?}", fw.points.len(), fw.end)];
    let forward_points = fw.points.len() + 1;
    let mut out = ThesisPlan {
        points: Vec::new(),
        break_points: Vec::new(),
        forward_points,
        backward_points: None,
        eslt: false,
        stalled: false,
        passes: Vec::new(),
        candidates: Vec::new(),
    };
    if fw.end == PassEnd::Completed {
        let bw = forward(backward, tuning, 0.0, q1);
        passes.push(format!("BW from lambda 1: {} points, {:?}", bw.points.len(), bw.end));
        out.backward_points = Some(bw.points.len() + 1);
        if bw.end == PassEnd::Completed {
            let all: Vec<SearchPoint> = std::iter::once(SearchPoint { lambda: lambda0, q: start[0], bisections: 0 })
                .chain(fw.points.iter().copied())
                .collect();
            let back: Vec<SearchPoint> = std::iter::once(SearchPoint { lambda: 0.0, q: q1, bisections: 0 })
                .chain(bw.points.iter().copied())
                .collect();
            let s0 = br1(o, tuning, &all, &back);
            let (best, candidates) = br_from(o, tuning, &all, s0, 0, &start);
            out.candidates = candidates;
            if let Some((s, pass)) = best {
                passes.push(format!("BR: best break point at set point {s}; MFW {} points", pass.points.len()));
                out.points.extend(all[1..=s].iter().map(|p| (*p, true)));
                out.break_points.push(s);
                out.points.extend(pass.points.iter().map(|p| (*p, false)));
                out.passes = passes;
                return out;
            }
            passes.push("BR: no break point reaches the end; falling back to ESLT".into());
        }
    }
    // Procedure ESLT (Section 3.4.2), starting from the first FW pass.
    out.eslt = true;
    let mut pass = fw;
    let mut lambda = lambda0;
    let mut history = start;
    for _round in 0..1000 {
        // ESLT1 / ESLT2: a completed FW gets a break point from BR.
        let base_len = out.points.len();
        let all: Vec<SearchPoint> = std::iter::once(SearchPoint { lambda, q: history[0], bisections: 0 })
            .chain(pass.points.iter().copied())
            .collect();
        let hist_at = |idx: usize, prior: &History| -> History {
            // History at all[idx] with the points before this pass in `prior`.
            let mut h = *prior;
            for p in &all[1..=idx] {
                h = push(&h, p.q);
            }
            h
        };
        let prior = history;
        let start_s = all.len() - 1;
        let (best, cands) = br_from(o, tuning, &all, start_s, base_len, &prior);
        if out.candidates.is_empty() {
            out.candidates = cands;
        }
        if let Some((s, dec)) = best {
            passes.push(format!(
                "ESLT: FW portion to set point {}, MFW completes ({} points)",
                base_len + s,
                dec.points.len()
            ));
            out.points.extend(all[1..=s].iter().map(|p| (*p, true)));
            out.break_points.push(base_len + s);
            out.points.extend(dec.points.iter().map(|p| (*p, false)));
            out.passes = passes;
            return out;
        }
        // ESLT3 failed: MFW from the final FW point stalls; ESLT4 restarts FW there.
        // If the final FW point is a dead end (no step of MFW is feasible from
        // it), the deceleration starts from the latest earlier FW point that
        // has one: a step back the thesis does not spell out.
        let mut start_s = start_s;
        let mut h_end = hist_at(start_s, &prior);
        let mut dec = decelerate(o, tuning, all[start_s].lambda, h_end);
        while dec.points.is_empty() && dec.end != PassEnd::Completed && dec.end != PassEnd::Stalled && start_s > 1 {
            start_s -= 1;
            h_end = hist_at(start_s, &prior);
            dec = decelerate(o, tuning, all[start_s].lambda, h_end);
        }
        passes.push(format!(
            "ESLT3: MFW from set point {} ends {:?} after {} points",
            base_len + start_s,
            dec.end,
            dec.points.len()
        ));
        out.points.extend(all[1..=start_s].iter().map(|p| (*p, true)));
        out.break_points.push(base_len + start_s);
        out.points.extend(dec.points.iter().map(|p| (*p, false)));
        let mut h = h_end;
        for p in &dec.points {
            h = push(&h, p.q);
        }
        history = h;
        lambda = dec.points.last().map_or(all[start_s].lambda, |p| p.lambda);
        if !matches!(dec.end, PassEnd::Stalled | PassEnd::Completed) || dec.points.is_empty() && pass.points.is_empty()
        {
            passes.push("ESLT: no progress possible; the line has no trajectory within these bounds".into());
            out.stalled = true;
            break;
        }
        pass = forward_from(o, tuning, lambda, history);
        passes.push(format!("ESLT4: FW from lambda {lambda:.6}: {} points, {:?}", pass.points.len(), pass.end));
    }
    out.passes = passes;
    out
}

/// BR1: the forward set point s (and backward r) minimising the position
/// mismatch plus k_d times the velocity mismatch. The backward pass runs the
/// other way, so its velocity is negated before the comparison.
fn br1<A: Arm + ?Sized>(o: &Oracle<'_, A>, tuning: &Tuning, fw: &[SearchPoint], bw: &[SearchPoint]) -> usize {
    let t = o.period;
    let pos = |lambda: f64| o.line.p0 + (o.line.p1 - o.line.p0) * lambda;
    let mut best = (f64::INFINITY, 1);
    for s in 1..fw.len().saturating_sub(1) {
        let ps = pos(fw[s].lambda);
        let vf = (pos(fw[s + 1].lambda) - ps) / t;
        for r in 1..bw.len() {
            let pb = pos(1.0 - bw[r].lambda);
            let pb_prev = pos(1.0 - bw[r - 1].lambda);
            let vb = (pb - pb_prev) / t;
            let cost = (ps - pb).norm() + tuning.kd * (vf + vb).norm();
            if cost < best.0 {
                best = (cost, s);
            }
        }
    }
    best.1
}

/// BR2-BR4 from s0 on a pass whose set points before `all[1]` are `prior`
/// (newest first); returns the best break point and its MFW pass, and every
/// candidate tried.
fn br_from<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    tuning: &Tuning,
    all: &[SearchPoint],
    s0: usize,
    base: usize,
    prior: &History,
) -> (Option<(usize, Pass)>, Vec<Candidate>) {
    let history_at = |s: usize| {
        let mut h = *prior;
        for p in &all[1..=s] {
            h = push(&h, p.q);
        }
        h
    };
    let mut cache: std::collections::BTreeMap<usize, (Pass, History)> = Default::default();
    let mut run = |s: usize| -> bool {
        let (pass, _) = cache.entry(s).or_insert_with(|| {
            let h = history_at(s);
            (decelerate(o, tuning, all[s].lambda, h), h)
        });
        pass.end == PassEnd::Completed
    };
    let last = all.len() - 1;
    let mut s = s0.clamp(1, last.max(1));
    if last == 0 {
        return (None, Vec::new());
    }
    let mut c = 0;
    let mut best = None;
    // BR2-BR4, bounded by the number of points (each s is tried at most twice).
    for _ in 0..(4 * all.len() + 8) {
        c += 1;
        if run(s) {
            // BR3: stopped by delta1, so try an earlier break point.
            if s == 1 {
                best = Some(1);
                break;
            }
            s -= 1;
        } else if c >= 2 {
            // BR4: the previous (later) point was the earliest that reaches.
            best = Some(s + 1);
            break;
        } else {
            c = 0;
            if s >= last {
                break;
            }
            s += 1;
        }
    }
    // Candidates: Table 6.3 covers the best break point and a few after it.
    if let Some(b) = best {
        for s in b..(b + 5).min(last + 1) {
            run(s);
        }
        if b > 1 {
            run(b - 1);
        }
    }
    let candidates = cache
        .iter()
        .map(|(&s, (pass, h))| {
            let mut hist = *h;
            for p in &pass.points {
                hist = push(&hist, p.q);
            }
            Candidate {
                break_point: base + s,
                reachable: pass.end == PassEnd::Completed,
                final_k: base + s + pass.points.len(),
                final_lambda: pass.points.last().map_or(all[s].lambda, |p| p.lambda),
                history: hist,
            }
        })
        .collect();
    let chosen = best.and_then(|b| cache.remove(&b).map(|(p, _)| (b, p)));
    (chosen, candidates)
}
