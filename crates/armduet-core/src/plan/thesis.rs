//! Chapter 3 as written: Algorithm FW, Algorithm BW, Procedure BR with
//! Algorithm MFW, Procedure ESLT (Sections 3.3-3.4).
//!
//! Steps FW4-FW8 are lost from the transcript; they are reconstructed as in
//! `seed/READING.md`: FW4 forms the pose on the line, FW5 solves IK on the
//! branch of the previous set point, FW6 forms the differences and torques,
//! FW7 keeps the feasible end of the bracket, FW8 stops after the bisection
//! limit or when the bracket is narrower than delta2 times the initial estimate.
//!
//! The passes are in `pass.rs`, Procedure BR in `break_point.rs`; this file
//! holds their types and the whole procedure (`plan_from`).

mod break_point;
mod certified;
#[cfg(test)]
mod certified_tests;
mod pass;

use break_point::{br1, br_from};
pub(crate) use pass::{blocking, decelerate, forward, forward_from};
use pass::{run_pass, Goal};

use crate::limits::Joints;
use crate::plan::search::{push, History, Oracle};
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
