//! The search passes of Chapter 3: Algorithm FW (the largest feasible step,
//! Section 3.3) and Algorithm MFW (the smallest, Section 3.4.1), with the
//! initial estimates of eqs. (3.61)-(3.74) and the bisection of FW4-FW8.

use std::cell::RefCell;

use nalgebra::Vector3;

use super::certified::{Bracket, CurveBound};
use super::{Pass, PassEnd, SearchPoint, Tuning};
use crate::limits::Joints;
use crate::plan::search::{at_rest, push, Certify, History, Oracle};
use crate::pose::rotation_error;
use crate::robot::Arm;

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
pub(super) enum Goal {
    /// FW: the largest feasible step (acceleration portion).
    Largest,
    /// MFW: the smallest feasible step (deceleration portion, MFW7).
    Smallest,
}

/// Runs FW (goal Largest) or MFW (goal Smallest) from `lambda` with `history`
/// (history[0] is the joint vector at `lambda`).
pub(super) fn run_pass<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    tuning: &Tuning,
    mut lambda: f64,
    mut history: History,
    from_rest: bool,
    goal: Goal,
) -> Pass {
    let mut points = Vec::new();
    // The enclosure's constants; its samples must be exact IK results of
    // this pass, so the first search point (whose q(lambda) came from
    // elsewhere) is searched exactly.
    let bound = if o.certify == Certify::Off { None } else { CurveBound::new(o, &history[0]) };
    for k in 1..=MAX_PASS_STEPS {
        let first = k == 1 && from_rest;
        // FW3: the initial estimate and the bracket.
        let estimate = if first { first_estimate(o, lambda, &history[0]) } else { next_estimate(o, &history) };
        if !(estimate > 0.0) {
            return Pass { points, end: PassEnd::NoFeasibleStep };
        }
        let certified = bound.as_ref().filter(|_| k > 1);
        let step = match search_point(o, tuning, lambda, &history, first, goal, estimate, certified) {
            Step::Redo => {
                o.count(|s| s.redone += 1);
                search_point(o, tuning, lambda, &history, first, goal, estimate, None)
            }
            step => step,
        };
        let (step, q, m) = match step {
            Step::Accepted(step, q, m) => (step, q, m),
            Step::End(end) => return Pass { points, end },
            Step::Redo => unreachable!("the exact search is final"),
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

/// What one search point's bracket search found.
enum Step {
    /// The step in lambda, its joint vector and the bisections used.
    Accepted(f64, Joints, u32),
    /// The pass ends here.
    End(PassEnd),
    /// The certified search's final point failed its exact check: search again exactly.
    Redo,
}

/// FW3-FW8 (or MFW's) at one search point: the bracket from `estimate`, the
/// widening probes and the bisection. With `bound`, steps are decided by the
/// certified enclosure where it decides them (the same answers as the exact
/// oracle), and the exact IK runs for the others and the accepted step.
#[allow(clippy::too_many_arguments)]
fn search_point<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    tuning: &Tuning,
    lambda: f64,
    history: &History,
    first: bool,
    goal: Goal,
    estimate: f64,
    bound: Option<&CurveBound>,
) -> Step {
    let (rho1, rho2) = match goal {
        Goal::Largest => (tuning.rho1_fw, tuning.rho2_fw),
        Goal::Smallest => (tuning.rho1_mfw, tuning.rho2_mfw),
    };
    let mut low = if first { 0.0 } else { rho1 * estimate };
    let mut high = rho2 * estimate;
    // The enclosure covers the bisection's bracket and the nearest widening
    // probes (factors 1 -+ 2^-4); probes beyond it take the exact IK. It is
    // centred on q(lambda) or, where that does not close, on one of the
    // first exact samples (nearer the far end of the bracket).
    let end = 1.0625 * high.max(low);
    let start = if low > 0.0 { 0.9375 * low } else { 0.0 };
    let first = bound.map(|b| Bracket::new(o, b, lambda, history, (0.0, history[0]), (0.0, end)));
    // Where it does not close: the half-width a recentred one might close
    // over, and the attempts left (each costs a Jacobian and its inverse,
    // about two IK calls; the first exact samples are FW's lower end and the
    // bisection's first midpoint, each nearer the far end than the last).
    let (retry, attempts) = match &first {
        Some(Err(w)) => (*w, 2),
        _ => (0.0, 0),
    };
    if bound.is_some() && attempts > 0 {
        o.count(|s| s.uncertified_points += 1);
    }
    let bracket = RefCell::new(first.and_then(|b| b.ok()));
    let recentre = std::cell::Cell::new(attempts);
    // The exact samples taken before a recentred enclosure exists.
    let taken = RefCell::new(Vec::new());
    let exact = |step: f64| -> std::result::Result<Option<Joints>, ()> {
        o.count(|s| s.exact_ik += 1);
        match o.ik.q_at(lambda + step, &history[0]) {
            Ok(q) => {
                let mut b = bracket.borrow_mut();
                match b.as_mut() {
                    Some(b) => b.record(step, q),
                    None if recentre.get() > 0 && step >= start && step <= end => {
                        recentre.set(recentre.get() - 1);
                        let centre = (step, q);
                        // Only where the smaller half-width may close.
                        if (step - start).max(end - step) <= retry {
                            let bound = bound.expect("recentre needs the bound");
                            *b = Bracket::new(o, bound, lambda, history, centre, (start, end)).ok();
                        }
                        match b.as_mut() {
                            Some(b) => taken.borrow().iter().for_each(|&(s, q)| b.record(s, q)),
                            None => taken.borrow_mut().push(centre),
                        }
                    }
                    None => {}
                }
                Ok(o.feasible(&q, history).then_some(q))
            }
            Err(_) => Err(()),
        }
    };
    // Ok(Some(q)): feasible (q None when decided without IK); Ok(None):
    // infeasible; Err: the IK failed.
    let feasible = |step: f64| -> std::result::Result<Option<Option<Joints>>, ()> {
        if step <= 0.0 {
            // Standing still: feasible if holding the last joint vector is.
            let q = history[0];
            return Ok(o.feasible(&q, history).then_some(Some(q)));
        }
        let decided = bracket.borrow().as_ref().and_then(|b| b.decide(step));
        if let Some(ok) = decided {
            o.count(|s| s.certified += 1);
            if o.certify == Certify::Audit && exact(step).map(|q| q.is_some()) != Ok(ok) {
                o.count(|s| s.mismatches += 1);
            }
            return Ok(ok.then_some(None));
        }
        exact(step).map(|q| q.map(Some))
    };
    let mut accepted: Option<(f64, Option<Joints>)> = None;
    let mut m = 0;
    // The widening probe around an infeasible bracket end: nearest factors first.
    let widen = |center: f64| -> Option<(f64, Option<Joints>)> {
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
                        None => return Step::End(PassEnd::EstimateInfeasible),
                    },
                    Ok(None) => return Step::End(PassEnd::EstimateInfeasible),
                    Err(()) => return Step::End(PassEnd::Kinematics),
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
                _ if tuning.strict_estimate => return Step::End(PassEnd::EstimateInfeasible),
                _ => match widen(high) {
                    Some((s, q)) => {
                        high = s;
                        low = low.min(0.5 * s);
                        accepted = Some((s, q));
                    }
                    None => return Step::End(PassEnd::NoFeasibleStep),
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
    match accepted {
        None => Step::End(PassEnd::NoFeasibleStep),
        Some((step, Some(q))) => Step::Accepted(step, q, m),
        // Decided feasible without IK: the exact call the plain search made
        // there (the same arguments, so the same bits), checked once more.
        Some((step, None)) => match exact(step) {
            Ok(Some(q)) => Step::Accepted(step, q, m),
            _ => Step::Redo,
        },
    }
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
