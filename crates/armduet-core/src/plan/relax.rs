//! Relaxation points (Section 3.4.3): from the final search point of the
//! deceleration pass to the final joint vector.

use crate::limits::{Joints, SmoothnessBounds};
use crate::plan::lp::{LinearProgram, Outcome};
use crate::plan::search::{push, History};

/// Which relaxation to use after the final search point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Relaxation {
    /// The discrete-time approach exactly as printed (eqs. 3.75-3.80): the
    /// acceleration is ramped to zero over m periods. It does not end at rest
    /// on the final pose (the thesis reports 0.274 mm / 0.040 deg left over).
    Printed,
    /// The discrete-time approach carried to its end: the fewest periods of
    /// jerk-bounded motion, per joint, that end exactly on the final joint
    /// vector at rest within VB/AB/JB (a small linear program per joint).
    #[default]
    Stop,
    /// The cubic-spline approach (Section 3.4.3, after Lin, Chang and Luh
    /// 1983): three cubic pieces matching position, velocity and acceleration
    /// at both ends, the shortest duration (in whole periods) whose samples
    /// meet VB/AB/JB.
    Spline,
}

/// Velocity and acceleration (eqs. 3.5, 3.6) at the newest set point of a history.
fn state(history: &History, t: f64) -> (Joints, Joints) {
    ((history[0] - history[1]) / t, (history[0] - history[1] * 2.0 + history[2]) / (t * t))
}

/// Whether `points`, then holding `target` for the rest tail, pass `feasible` after `history`.
fn passes(history: &History, points: &[Joints], target: &Joints, feasible: &dyn Fn(&Joints, &History) -> bool) -> bool {
    let mut h = *history;
    for q in points.iter().chain([target, target]) {
        if !feasible(q, &h) {
            return false;
        }
        h = push(&h, *q);
    }
    true
}

/// Eq. (3.76): m = max_i ceil(|w_i| / (JB_i T)), with w_i the acceleration
/// difference between the final search point and the final location (at rest).
pub fn periods_eq_3_76(history: &History, period: f64, bounds: &SmoothnessBounds) -> usize {
    let (_, qdd) = state(history, period);
    (0..6).map(|i| (qdd[i].abs() / (bounds.jerk[i] * period)).ceil() as usize).max().unwrap_or(0)
}

/// Eq. (3.79): the printed relaxation, m points.
pub fn printed(history: &History, period: f64, bounds: &SmoothnessBounds) -> Vec<Joints> {
    let t = period;
    let m = periods_eq_3_76(history, t, bounds).max(1);
    let (mut qd, qdd0) = state(history, t);
    let mut q = history[0];
    let mut out = Vec::with_capacity(m);
    for j in 1..=m {
        let qdd = qdd0 - qdd0 * (j as f64 / m as f64);
        qd += qdd * t;
        q += qd * t;
        out.push(q);
    }
    out
}

/// Relative shrink of VB/AB/JB inside the stop LP, so that the exact
/// end-point snap and rounding cannot push a bound over (1e-6 costs nothing measurable).
const LP_MARGIN: f64 = 1e-6;

/// Per joint: can the state (x0, v0, a0) reach `target` at rest in exactly `m` periods?
/// Returns the joint's positions for j = 1..m if so.
#[allow(clippy::too_many_arguments)] // one joint's state, target and bounds: a struct would only rename them
fn stop_joint(x0: f64, v0: f64, a0: f64, target: f64, m: usize, t: f64, vb: f64, ab: f64, jb: f64) -> Option<Vec<f64>> {
    let n = m + 2; // jerks at j = 1..m+2; the last two hold the target
    let (vb, ab, jb) = (vb * (1.0 - LP_MARGIN), ab * (1.0 - LP_MARGIN), jb * (1.0 - LP_MARGIN));
    let mut lp = LinearProgram::new(n);
    for j in 0..n {
        lp.bound(j, -1.0, 1.0); // |w_j| <= JB (w = JB u)
    }
    for j in 1..=n {
        // a_j = a0 + T JB sum_{i<=j} u_i, scaled by AB.
        let row: Vec<(usize, f64)> = (0..j).map(|i| (i, t * jb / ab)).collect();
        lp.range(row, (-ab - a0) / ab, (ab - a0) / ab);
        // v_j = v0 + j T a0 + T^2 JB sum_{i<=j} (j - i + 1) u_i, scaled by VB.
        let base = v0 + j as f64 * t * a0;
        let row: Vec<(usize, f64)> = (1..=j).map(|i| (i - 1, t * t * jb * (j - i + 1) as f64 / vb)).collect();
        if j > m {
            lp.eq(row, -base / vb); // at rest after the end
        } else {
            lp.range(row, (-vb - base) / vb, (vb - base) / vb);
        }
    }
    // x_m = x0 + m T v0 + T^2 a0 m (m+1)/2 + T^3 JB sum_i C(m - i + 2, 2) u_i = target.
    let scale = t * t * t * jb;
    let base = x0 + m as f64 * t * v0 + t * t * a0 * (m * (m + 1)) as f64 / 2.0;
    let row: Vec<(usize, f64)> = (1..=m).map(|i| (i - 1, ((m - i + 1) * (m - i + 2)) as f64 / 2.0)).collect();
    lp.eq(row, (target - base) / scale);
    let Outcome::Optimal { x: u, .. } = lp.solve_small() else { return None };
    let (mut x, mut v, mut a) = (x0, v0, a0);
    let mut out = Vec::with_capacity(m);
    for ui in u.iter().take(m) {
        a += t * jb * ui;
        v += t * a;
        x += t * v;
        out.push(x);
    }
    // Land exactly on the target: the LP meets it to ~1e-15 rad after scaling.
    *out.last_mut()? = target;
    Some(out)
}

/// The Stop relaxation: the fewest periods m (>= eq. 3.76's) after which every
/// joint is exactly at `target` and at rest. `feasible` re-checks each
/// candidate with the planner's own oracle (the LP works joint by joint).
pub fn stop(
    history: &History,
    target: &Joints,
    period: f64,
    bounds: &SmoothnessBounds,
    feasible: &dyn Fn(&Joints, &History) -> bool,
    max_periods: usize,
) -> Option<Vec<Joints>> {
    let t = period;
    let (v0, a0) = state(history, t);
    let try_m = |m: usize| -> Option<Vec<Joints>> {
        let mut cols = Vec::with_capacity(6);
        for i in 0..6 {
            cols.push(stop_joint(
                history[0][i],
                v0[i],
                a0[i],
                target[i],
                m,
                t,
                bounds.velocity[i],
                bounds.acceleration[i],
                bounds.jerk[i],
            )?);
        }
        let points: Vec<Joints> = (0..m).map(|j| Joints::from_fn(|i, _| cols[i][j])).collect();
        passes(history, &points, target, feasible).then_some(points)
    };
    let lower = periods_eq_3_76(history, t, bounds).max(1);
    // Grow until feasible, then bisect down to the fewest periods.
    let mut hi = lower;
    let mut found = None;
    while hi <= max_periods {
        if let Some(p) = try_m(hi) {
            found = Some((hi, p));
            break;
        }
        hi = (hi * 2).max(hi + 1);
    }
    let (mut hi, mut best) = found?;
    let mut lo = (hi / 2).max(lower) - 1; // known (or assumed) infeasible below lower
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        match try_m(mid) {
            Some(p) => {
                hi = mid;
                best = p;
            }
            None => lo = mid,
        }
    }
    Some(best)
}

/// The Spline relaxation: three cubic pieces of equal length h on [0, 3h]
/// matching q, qdot, qddot at both ends (qdot = qddot = 0 at the end);
/// positions at the two interior knots are free (the extra knots of Lin,
/// Chang and Luh). The duration grows by whole periods until the sampled
/// set points pass `feasible`.
///
/// The spline starts with the velocity and acceleration at the final
/// search point of the parabola through the last three set points,
/// qdot = v + a T / 2 and qddot = a, with v and a the backward differences
/// of eqs. (3.5)-(3.6). Starting it with v itself (the mean velocity of the
/// period before, half a period late) leaves a third difference of
/// -a T^2 / 2 at the first relaxation point, a jerk of -a / (2T) that no
/// duration removes: on the thesis line at 10 ms joint 1 brakes at
/// a = 27.8 deg/s^2 at the final search point, 1388 deg/s^3 against its
/// bound of 700, so no spline was feasible within 20000 periods. With the
/// parabola's slope the first two third differences are j T^3 / 6 and
/// 5 j T^3 / 6, j the spline's own jerk, which shrinks as the duration grows.
pub fn spline(
    history: &History,
    target: &Joints,
    period: f64,
    bounds: &SmoothnessBounds,
    feasible: &dyn Fn(&Joints, &History) -> bool,
    max_periods: usize,
) -> Option<Vec<Joints>> {
    let t = period;
    let (v_mean, a0) = state(history, t);
    let v0 = v_mean + a0 * (t / 2.0);
    let lower = periods_eq_3_76(history, t, bounds).max(3);
    for n in lower..=max_periods {
        let h = n as f64 * t / 3.0;
        let mut ok = true;
        let mut samples: Vec<Joints> = vec![Joints::zeros(); n];
        for i in 0..6 {
            let Some(coef) = spline_joint(history[0][i], v0[i], a0[i], target[i], h) else {
                ok = false;
                break;
            };
            for (j, s) in samples.iter_mut().enumerate() {
                s[i] = coef.eval((j + 1) as f64 * t);
            }
        }
        if !ok {
            continue;
        }
        samples[n - 1] = *target;
        if passes(history, &samples, target, feasible) {
            return Some(samples);
        }
    }
    None
}

/// A three-piece cubic spline in moment form.
#[derive(Debug, Clone, Copy)]
struct Spline3 {
    y: [f64; 4],
    m: [f64; 4],
    h: f64,
}

impl Spline3 {
    fn eval(&self, time: f64) -> f64 {
        let j = ((time / self.h).floor() as usize).min(2);
        let s = time - j as f64 * self.h;
        let h = self.h;
        let (y0, y1, m0, m1) = (self.y[j], self.y[j + 1], self.m[j], self.m[j + 1]);
        let u = h - s;
        m0 * u * u * u / (6.0 * h)
            + m1 * s * s * s / (6.0 * h)
            + (y0 / h - m0 * h / 6.0) * u
            + (y1 / h - m1 * h / 6.0) * s
    }
}

fn spline_joint(y0: f64, v0: f64, a0: f64, y3: f64, h: f64) -> Option<Spline3> {
    // Unknowns (y1, y2, M1, M2); M0 = a0, M3 = 0, end slope 0.
    let (m0, m3, v3) = (a0, 0.0, 0.0);
    let mut a = nalgebra::Matrix4::zeros();
    let mut b = nalgebra::Vector4::zeros();
    // Slope at the start: (y1 - y0)/h - h (2 M0 + M1)/6 = v0.
    a[(0, 0)] = 1.0 / h;
    a[(0, 2)] = -h / 6.0;
    b[0] = v0 + y0 / h + h * 2.0 * m0 / 6.0;
    // Knot 1: (y1 - y0)/h + h (M0 + 2 M1)/6 = (y2 - y1)/h - h (2 M1 + M2)/6.
    a[(1, 0)] = 2.0 / h;
    a[(1, 1)] = -1.0 / h;
    a[(1, 2)] = 4.0 * h / 6.0;
    a[(1, 3)] = h / 6.0;
    b[1] = y0 / h - h * m0 / 6.0;
    // Knot 2: (y2 - y1)/h + h (M1 + 2 M2)/6 = (y3 - y2)/h - h (2 M2 + M3)/6.
    a[(2, 0)] = -1.0 / h;
    a[(2, 1)] = 2.0 / h;
    a[(2, 2)] = h / 6.0;
    a[(2, 3)] = 4.0 * h / 6.0;
    b[2] = y3 / h - h * m3 / 6.0;
    // Slope at the end: (y3 - y2)/h + h (M2 + 2 M3)/6 = v3.
    a[(3, 1)] = -1.0 / h;
    a[(3, 3)] = h / 6.0;
    b[3] = v3 - y3 / h - h * 2.0 * m3 / 6.0;
    let x = a.lu().solve(&b)?;
    Some(Spline3 { y: [y0, x[0], x[1], y3], m: [m0, x[2], x[3], m3], h })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_meets_its_boundary_conditions() {
        let (y0, v0, a0, y3, h) = (0.3, -0.2, 1.5, 0.1, 0.05);
        let s = spline_joint(y0, v0, a0, y3, h).unwrap();
        let e = 1e-7;
        assert!((s.eval(0.0) - y0).abs() < 1e-12);
        assert!((s.eval(3.0 * h) - y3).abs() < 1e-12);
        assert!(((s.eval(e) - s.eval(0.0)) / e - v0).abs() < 1e-5);
        assert!(((s.eval(3.0 * h) - s.eval(3.0 * h - e)) / e).abs() < 1e-5);
        // C1 at the knots.
        for knot in [h, 2.0 * h] {
            let left = (s.eval(knot) - s.eval(knot - e)) / e;
            let right = (s.eval(knot + e) - s.eval(knot)) / e;
            assert!((left - right).abs() < 1e-4, "{left} {right}");
        }
    }
}
