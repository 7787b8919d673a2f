//! The search passes of Chapter 3: Algorithm FW (the largest feasible step,
//! Section 3.3) and Algorithm MFW (the smallest, Section 3.4.1), with the
//! initial estimates of eqs. (3.61)-(3.74) and the bisection of FW4-FW8.

use nalgebra::Vector3;

use super::{Pass, PassEnd, SearchPoint, Tuning};
use crate::error::Result;
use crate::limits::Joints;
use crate::plan::search::{at_rest, push, History, Oracle};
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
