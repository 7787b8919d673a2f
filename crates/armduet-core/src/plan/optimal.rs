//! The shortest on-line trajectory: the fewest servo periods K and path
//! ratios 0 = lambda_0 <= lambda_1 <= ... <= lambda_K = 1, at rest before and
//! after, whose finite-difference velocities, accelerations and jerks (eqs.
//! 3.5-3.7) and torques (eq. 3.21) stay within bounds.
//!
//! Method: sequential linear programming. For a trial K, each iteration
//! linearises q(lambda_k) about the current iterate (dq/dlambda = J^-1 times
//! the line's tangent) and the torques about the current state, and solves an
//! LP that minimises the largest bound violation t inside a trust region; the
//! true violation is then recomputed with exact inverse kinematics. K is
//! feasible once the true violation is <= 0. The smallest feasible K is found
//! by bisection between a lower estimate and a feasible upper value.

use crate::limits::Joints;
use crate::plan::differences::{Differences, REST_TAIL};
use crate::plan::lp::{LinearProgram, Outcome, Row};
use crate::plan::search::{History, Oracle};
use crate::robot::Arm;

/// Statistics of an optimal plan.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalStats {
    /// Every K tried and whether it was feasible.
    pub tried: Vec<(usize, bool)>,
    /// Linear programs solved.
    pub lp_solves: usize,
}

/// The q sequence of a lambda sequence (exact IK, continuous along the branch).
fn joint_path<A: Arm + ?Sized>(o: &Oracle<'_, A>, lambdas: &[f64], q0: &Joints) -> Option<Vec<Joints>> {
    let mut out = Vec::with_capacity(lambdas.len());
    let mut reference = *q0;
    for &l in lambdas {
        let q = o.ik.q_at(l.clamp(0.0, 1.0), &reference).ok()?;
        reference = q;
        out.push(q);
    }
    Some(out)
}

/// Largest normalised violation max(|x| / bound) - 1 over every bound of the
/// sequence (with rest before and after); <= 0 means feasible.
fn violation<A: Arm + ?Sized>(o: &Oracle<'_, A>, qs: &[Joints], lambdas: &[f64]) -> f64 {
    let b = &o.limits.smoothness;
    let diffs = Differences::of_sequence(qs, o.period, REST_TAIL);
    let mut worst = f64::NEG_INFINITY;
    for (k, d) in diffs.iter().enumerate() {
        let q = &qs[k.min(qs.len() - 1)];
        for i in 0..6 {
            worst = worst
                .max(d.velocity[i].abs() / b.velocity[i])
                .max(d.acceleration[i].abs() / b.acceleration[i])
                .max(d.jerk[i].abs() / b.jerk[i]);
        }
        if o.limits.torque {
            let tau = o.arm.inverse_dynamics(q, &d.velocity, &d.acceleration, &o.limits.payload);
            let env = o.arm.torque_envelope();
            let (lo, hi) = o.arm.torque_limits(q, &d.velocity);
            for i in 0..6 {
                worst = worst.max(1.0 + (tau[i] - hi[i]) / env.peak[i]).max(1.0 + (lo[i] - tau[i]) / env.peak[i]);
            }
        }
    }
    let t = o.period;
    let len = o.line.length();
    for k in 1..lambdas.len() {
        let dl = lambdas[k] - lambdas[k - 1];
        // Monotone progress: a backward step is a violation.
        if dl < -1e-15 {
            worst = worst.max(2.0);
        }
        if let Some(v) = o.limits.hand_speed {
            worst = worst.max(len * dl.abs() / t / v);
        }
        if let Some(w) = o.limits.hand_angular_speed {
            let a = o.arm.fk(&qs[k]).rotation;
            let p = o.arm.fk(&qs[k - 1]).rotation;
            worst = worst.max(crate::pose::rotation_angle_between(&a, &p) / t / w);
        }
    }
    worst - 1.0
}

/// One SLP solve at fixed K from `lambdas` (length K+1). Returns the improved
/// sequence, its joint path, and its true violation.
fn solve_k<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    q0: &Joints,
    mut lambdas: Vec<f64>,
    lp_solves: &mut usize,
) -> Option<(Vec<f64>, Vec<Joints>, f64)> {
    let k_total = lambdas.len() - 1;
    let n = k_total - 1; // free lambdas 1..K-1
    let t = o.period;
    let b = o.limits.smoothness;
    let mut qs = joint_path(o, &lambdas, q0)?;
    let mut current = violation(o, &qs, &lambdas);
    if n == 0 {
        return Some((lambdas, qs, current));
    }
    let mut trust = 0.05f64;
    for _iter in 0..60 {
        if current <= 0.0 {
            break;
        }
        // Linearisation: q_k = qbar_k + g_k (lambda_k - lambdabar_k).
        let mut grads = vec![Joints::zeros(); k_total + 1];
        for k in 1..k_total {
            grads[k] = o.ik.dq_dlambda(lambdas[k], &qs[k]).ok()?;
        }
        let tv = n; // index of t
        let mut lp = LinearProgram::new(n + 1);
        lp.set_objective(tv, 1.0);
        lp.bound(tv, -1.0, 1e3);
        // Index helper: q at extended index j (rest before 0 and after K).
        let clamp = |j: isize| -> usize { j.clamp(0, k_total as isize) as usize };
        let var = |k: usize| -> Option<usize> { (k >= 1 && k < k_total).then(|| k - 1) };
        // Affine q_i(ext j) = c + coef * x_var.
        let coeffs: [&[f64]; 3] = [&[1.0, -1.0], &[1.0, -2.0, 1.0], &[1.0, -3.0, 3.0, -1.0]];
        for kk in 1..=(k_total + REST_TAIL) {
            for (order, w) in coeffs.iter().enumerate() {
                let scale = t.powi(order as i32 + 1);
                for i in 0..6 {
                    let bound = [b.velocity[i], b.acceleration[i], b.jerk[i]][order] * scale;
                    let mut constant = 0.0;
                    let mut row: Row = Vec::with_capacity(5);
                    for (m, &c) in w.iter().enumerate() {
                        let idx = clamp(kk as isize - m as isize);
                        constant += c * qs[idx][i];
                        if let Some(v) = var(idx) {
                            // c * g * (x - xbar): x enters with c g; -c g xbar joins the constant.
                            row.push((v, c * grads[idx][i] / bound));
                            constant -= c * grads[idx][i] * lambdas[idx];
                        }
                    }
                    if row.is_empty() {
                        continue;
                    }
                    let cst = constant / bound;
                    // |row + cst| <= 1 + t
                    let mut up = row.clone();
                    up.push((tv, -1.0));
                    lp.le(up, 1.0 - cst);
                    let mut dn: Row = row.iter().map(|&(j, c)| (j, -c)).collect();
                    dn.push((tv, -1.0));
                    lp.le(dn, 1.0 + cst);
                }
            }
        }
        if o.limits.torque {
            add_torque_rows(o, &mut lp, &lambdas, &qs, &grads, tv);
        }
        // Monotone progress, [0, 1], trust region.
        for k in 1..=k_total {
            let mut row: Row = Vec::new();
            let mut rhs = 0.0;
            if let Some(v) = var(k) {
                row.push((v, -1.0));
            } else {
                rhs += lambdas[k];
            }
            if let Some(v) = var(k - 1) {
                row.push((v, 1.0));
            } else {
                rhs -= lambdas[k - 1];
            }
            // lambda_{k-1} - lambda_k <= 0
            if !row.is_empty() {
                lp.le(row, rhs);
            }
            if let Some(v) = o.limits.hand_speed {
                let cap = v * t / o.line.length().max(1e-300);
                let mut r2: Row = Vec::new();
                let mut rhs2 = cap;
                if let Some(a) = var(k) {
                    r2.push((a, 1.0));
                } else {
                    rhs2 -= lambdas[k];
                }
                if let Some(a) = var(k - 1) {
                    r2.push((a, -1.0));
                } else {
                    rhs2 += lambdas[k - 1];
                }
                if !r2.is_empty() {
                    lp.le(r2, rhs2);
                }
            }
        }
        for k in 1..k_total {
            lp.bound(k - 1, (lambdas[k] - trust).max(0.0), (lambdas[k] + trust).min(1.0));
        }
        *lp_solves += 1;
        let mut x0: Vec<f64> = lambdas[1..k_total].to_vec();
        x0.push(current);
        let Outcome::Optimal { x, objective } = lp.solve_lazy(&x0, 0.5) else {
            trust *= 0.25;
            if trust < 1e-12 {
                break;
            }
            continue;
        };
        let mut trial = lambdas.clone();
        for k in 1..k_total {
            trial[k] = x[k - 1].clamp(0.0, 1.0);
        }
        // Keep the sequence exactly monotone.
        for k in 1..=k_total {
            if trial[k] < trial[k - 1] {
                trial[k] = trial[k - 1];
            }
        }
        let Some(trial_q) = joint_path(o, &trial, q0) else {
            trust *= 0.25;
            continue;
        };
        let trial_v = violation(o, &trial_q, &trial);
        if trial_v < current {
            let step = trial.iter().zip(&lambdas).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            lambdas = trial;
            qs = trial_q;
            let predicted_gain = current - objective.max(-1.0);
            let actual_gain = current - trial_v;
            current = trial_v;
            if actual_gain > 0.5 * predicted_gain && step > 0.5 * trust {
                trust = (trust * 2.0).min(0.2);
            }
            if objective > 1e-4 && step < 1e-9 {
                break; // converged to an infeasible point
            }
            // The model predicts the true violation well and still cannot reach
            // zero inside the trust region: this K is infeasible.
            if objective > 0.02 && actual_gain > 0.8 * predicted_gain && step < 0.5 * trust {
                break;
            }
        } else {
            trust *= 0.25;
            if trust < 1e-12 || objective > 1e-3 && trust < 1e-6 {
                break;
            }
        }
    }
    Some((lambdas, qs, current))
}

/// Torque rows: tau_k linearised in lambda_k, lambda_{k-1}, lambda_{k-2}
/// through q = qbar + g dlambda, by forward differences of inverse dynamics.
fn add_torque_rows<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    lp: &mut LinearProgram,
    lambdas: &[f64],
    qs: &[Joints],
    grads: &[Joints],
    tv: usize,
) {
    let t = o.period;
    let k_total = lambdas.len() - 1;
    let env = *o.arm.torque_envelope();
    let q_ext = |j: isize, delta: &[(usize, f64)]| -> Joints {
        let idx = j.clamp(0, k_total as isize) as usize;
        let mut q = qs[idx];
        for &(d_idx, d) in delta {
            if d_idx == idx {
                q += grads[idx] * d;
            }
        }
        q
    };
    let state = |k: usize, delta: &[(usize, f64)]| -> (Joints, Joints, Joints, Joints) {
        let h: History = [q_ext(k as isize - 1, delta), q_ext(k as isize - 2, delta), q_ext(k as isize - 3, delta)];
        let q = q_ext(k as isize, delta);
        let d = Differences::from_history(&q, &h[0], &h[1], &h[2], t);
        let tau = o.arm.inverse_dynamics(&q, &d.velocity, &d.acceleration, &o.limits.payload);
        (q, d.velocity, d.acceleration, tau)
    };
    let eps = 1e-7;
    for k in 1..=(k_total + REST_TAIL) {
        let (_, qd, _, tau) = state(k, &[]);
        let mut dtau: Vec<(usize, Joints, Joints)> = Vec::new(); // (var, dtau/dx, dqd/dx)
        for m in 0..3 {
            let idx = (k as isize - m as isize).clamp(0, k_total as isize) as usize;
            if idx == 0 || idx == k_total {
                continue;
            }
            if dtau.iter().any(|(v, _, _)| *v == idx - 1) {
                continue;
            }
            let (_, qd2, _, tau2) = state(k, &[(idx, eps)]);
            dtau.push((idx - 1, (tau2 - tau) / eps, (qd2 - qd) / eps));
        }
        if dtau.is_empty() {
            continue;
        }
        for i in 0..6 {
            let p = env.peak[i];
            let s = env.stall[i] / env.no_load_speed[i];
            // tau <= peak; tau <= stall - s qd; tau >= -peak; tau >= -stall - s qd (normalised by peak).
            // sign tau + c_v qd <= cap:
            // tau <= peak; tau + s qd <= stall; -tau <= peak; -tau - s qd <= stall.
            let lines: [(f64, f64, f64); 4] =
                [(1.0, 0.0, p), (1.0, s, env.stall[i]), (-1.0, 0.0, p), (-1.0, -s, env.stall[i])];
            for &(sign, c_v, cap) in &lines {
                let value = sign * tau[i] + c_v * qd[i];
                let mut row: Row = dtau.iter().map(|(v, dt, dq)| (*v, (sign * dt[i] + c_v * dq[i]) / p)).collect();
                let mut constant = value;
                for (v, dt, dq) in &dtau {
                    constant -= (sign * dt[i] + c_v * dq[i]) * lambdas[v + 1];
                }
                row.push((tv, -1.0));
                // (row x + constant - cap) / p <= t
                lp.le(row, (cap - constant) / p);
            }
        }
    }
}

/// Per-joint rest-to-rest minimum time (s) for a move of `distance` under
/// velocity, acceleration and jerk bounds (continuous time, the usual
/// seven-phase profile). A lower estimate for the discrete problem.
pub fn scurve_time(distance: f64, vb: f64, ab: f64, jb: f64) -> f64 {
    let d = distance.abs();
    if d == 0.0 {
        return 0.0;
    }
    // Time to reach peak velocity v with jerk-limited acceleration.
    let accel_phase = |v: f64| -> (f64, f64) {
        if v * jb >= ab * ab {
            let t = v / ab + ab / jb;
            (t, v * t / 2.0)
        } else {
            let tj = (v / jb).sqrt();
            (2.0 * tj, v * tj)
        }
    };
    let (ta, da) = accel_phase(vb);
    if 2.0 * da <= d {
        return 2.0 * ta + (d - 2.0 * da) / vb;
    }
    // Velocity limit not reached: bisect the peak velocity.
    let (mut lo, mut hi) = (0.0, vb);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if 2.0 * accel_phase(mid).1 <= d {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    2.0 * accel_phase(lo).0
}

/// The minimum-time plan. `lower` is a lower estimate of K (periods);
/// `shape` gives a starting profile (0 to 1) for a K.
pub(crate) fn plan<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    q0: &Joints,
    lower: usize,
    max_periods: usize,
    shape: &dyn Fn(usize) -> Vec<f64>,
) -> Option<(Vec<f64>, Vec<Joints>, OptimalStats)> {
    let mut stats = OptimalStats { tried: Vec::new(), lp_solves: 0 };
    let profile = shape;
    let resample = |from: &[f64], k_total: usize| -> Vec<f64> {
        let src = from.len() - 1;
        (0..=k_total)
            .map(|k| {
                let x = k as f64 * src as f64 / k_total as f64;
                let i = (x.floor() as usize).min(src - 1);
                let f = x - i as f64;
                from[i] * (1.0 - f) + from[i + 1] * f
            })
            .collect()
    };
    // Start at the lower estimate; walk down while feasible, or grow (then
    // bisect) while infeasible. The estimate is usually within a period or two.
    let mut k = lower.max(2);
    let (l0, q0s, v0) = solve_k(o, q0, profile(k), &mut stats.lp_solves)?;
    stats.tried.push((k, v0 <= 0.0));
    let mut best;
    if v0 <= 0.0 {
        best = Some((l0, q0s));
        while k > 2 {
            let from = &best.as_ref().expect("feasible").0;
            let (l, q, v) = solve_k(o, q0, resample(from, k - 1), &mut stats.lp_solves)?;
            stats.tried.push((k - 1, v <= 0.0));
            if v > 0.0 {
                break;
            }
            k -= 1;
            best = Some((l, q));
        }
    } else {
        let mut lo = k;
        let mut last = l0;
        let mut step = 1;
        let mut hi;
        loop {
            hi = lo + step;
            if hi > max_periods {
                return None;
            }
            let (l, q, v) = solve_k(o, q0, resample(&last, hi), &mut stats.lp_solves)?;
            stats.tried.push((hi, v <= 0.0));
            if v <= 0.0 {
                best = Some((l, q));
                break;
            }
            lo = hi;
            last = l;
            step *= 2;
        }
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            let from = &best.as_ref().expect("feasible").0;
            let (l, q, v) = solve_k(o, q0, resample(from, mid), &mut stats.lp_solves)?;
            stats.tried.push((mid, v <= 0.0));
            if v <= 0.0 {
                hi = mid;
                best = Some((l, q));
            } else {
                lo = mid;
            }
        }
    }
    let (l, q) = best?;
    Some((l, q, stats))
}
