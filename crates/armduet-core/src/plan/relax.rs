//! Relaxation points (Section 3.4.3): from the final search point of the
//! deceleration pass to the final joint vector.

use crate::limits::{JointRanges, Joints, SmoothnessBounds};
use crate::plan::band_lp::{BandLp, BandOutcome, BandRow};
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

/// The stop in exactly `m` periods from the state (`v0`, `a0`) at
/// history[0]: each joint's simplex solution (`stop_joint`), kept when every
/// point passes `feasible` and the joint checks of [`passes`].
#[allow(clippy::too_many_arguments)]
fn stop_in(
    history: &History,
    v0: &Joints,
    a0: &Joints,
    target: &Joints,
    m: usize,
    t: f64,
    bounds: &SmoothnessBounds,
    feasible: &dyn Fn(&Joints, &History) -> bool,
) -> Option<Vec<Joints>> {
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
    stop_with(history, target, period, bounds, None, feasible, max_periods)
}

/// As [`stop`], with the same result, found with fewer simplex solves.
///
/// The search over m (grow by doubling, then bisect) asks at each m whether
/// every joint's LP is feasible and the points pass `feasible`. Most of
/// those answers are decided by the bounds alone, without the simplex: a
/// banded minimax LP per joint (positions as unknowns, `BandLp`, linear in
/// m) gives the least relative excess over VB/AB/JB of any stop in m
/// periods, and an excess clearly above zero means the simplex must find
/// its LP infeasible; clearly below zero, feasible. Feasibility is monotone
/// in m (a stop in m periods, held one more, is a stop in m + 1), so each
/// joint's answers are cached as the largest m known infeasible and the
/// smallest known feasible. A "feasible" answer also needs the points to
/// pass `feasible`, which is implied when `implied` is `Some(ranges)`: the
/// caller asserts that `feasible` checks no more than VB/AB/JB (which the LP
/// rows hold with a margin) and these joint ranges (which hold when the
/// velocity envelope of every stop in m periods lies inside them).
/// Undecided answers, and the final m, go to the simplex as in [`stop`]: the
/// points returned are the simplex's for the same m, so the result is
/// identical (the search visits the same m with the same answers). Should
/// the simplex contradict an answer at the final m, the plain search runs.
pub fn stop_with(
    history: &History,
    target: &Joints,
    period: f64,
    bounds: &SmoothnessBounds,
    implied: Option<&JointRanges>,
    feasible: &dyn Fn(&Joints, &History) -> bool,
    max_periods: usize,
) -> Option<Vec<Joints>> {
    let t = period;
    let (v0, a0) = state(history, t);
    let mut solved: Vec<(usize, Option<Vec<Joints>>)> = Vec::new();
    // The simplex at m, as in `stop` (each m solved once).
    let simplex = |m: usize, solved: &mut Vec<(usize, Option<Vec<Joints>>)>| -> Option<Vec<Joints>> {
        if let Some((_, r)) = solved.iter().find(|(k, _)| *k == m) {
            return r.clone();
        }
        let r = stop_in(history, &v0, &a0, target, m, t, bounds, feasible);
        solved.push((m, r.clone()));
        r
    };
    let lower = periods_eq_3_76(history, t, bounds).max(1);
    let mut oracle = StopOracle::new(history, target, t, bounds, implied);
    let fast = {
        let mut decided = |m: usize| oracle.decide(m);
        search_periods(lower, max_periods, &mut |m| match decided(m) {
            Some(answer) => answer,
            None => simplex(m, &mut solved).is_some(),
        })
    };
    let m = fast?;
    if let Some(points) = simplex(m, &mut solved) {
        return Some(points);
    }
    // An answer of the bounds disagreed with the simplex: the plain search.
    let m = search_periods(lower, max_periods, &mut |m| simplex(m, &mut solved).is_some())?;
    simplex(m, &mut solved)
}

/// The search of [`stop`] over m: grow from `lower` by doubling until
/// `ok(m)`, then bisect down to the fewest periods; m below `lower` is
/// known (or assumed) infeasible. Returns the m whose points are the answer.
fn search_periods(lower: usize, max_periods: usize, ok: &mut dyn FnMut(usize) -> bool) -> Option<usize> {
    let mut hi = lower;
    let mut found = None;
    while hi <= max_periods {
        if ok(hi) {
            found = Some(hi);
            break;
        }
        hi = (hi * 2).max(hi + 1);
    }
    let mut hi = found?;
    let mut lo = (hi / 2).max(lower) - 1;
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// Finite-difference stencils of eqs. (3.5)-(3.7), newest set point first,
/// before division by T, T^2, T^3.
const STENCILS: [[f64; 4]; 3] = [[1.0, -1.0, 0.0, 0.0], [1.0, -2.0, 1.0, 0.0], [1.0, -3.0, 3.0, -1.0]];

/// The relative excess over the bounds beyond which the bounds decide a
/// joint's LP without the simplex. The simplex meets its rows to ~1e-9
/// (relative, the rows are scaled by their bounds) and the interior point's
/// minimax value is accurate to ~1e-8, so an excess of 1e-5 either way is
/// unambiguous; nearer answers go to the simplex.
const DECIDED: f64 = 1e-5;

/// One joint's answer at one m.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    Feasible,
    Infeasible,
    Undecided,
}

/// The per-joint answers of [`stop_with`] and their cache.
struct StopOracle<'a> {
    history: &'a History,
    target: &'a Joints,
    t: f64,
    bounds: &'a SmoothnessBounds,
    implied: Option<&'a JointRanges>,
    /// Per joint: the largest m known infeasible (0: none), the smallest known feasible.
    infeasible_up_to: [usize; 6],
    feasible_from: [usize; 6],
    lp: BandLp,
    reference: Vec<f64>,
}

impl<'a> StopOracle<'a> {
    fn new(
        history: &'a History,
        target: &'a Joints,
        t: f64,
        bounds: &'a SmoothnessBounds,
        implied: Option<&'a JointRanges>,
    ) -> Self {
        Self {
            history,
            target,
            t,
            bounds,
            implied,
            infeasible_up_to: [0; 6],
            feasible_from: [usize::MAX; 6],
            lp: BandLp::default(),
            reference: Vec::new(),
        }
    }

    /// Whether the search's question at m (every joint's LP feasible and the
    /// points passing `feasible`) is decided by the bounds, and its answer.
    fn decide(&mut self, m: usize) -> Option<bool> {
        let cached = |s: &Self, i: usize| {
            if m >= s.feasible_from[i] {
                Verdict::Feasible
            } else if m <= s.infeasible_up_to[i] {
                Verdict::Infeasible
            } else {
                Verdict::Undecided
            }
        };
        if (0..6).any(|i| cached(self, i) == Verdict::Infeasible) {
            return Some(false);
        }
        // The joints not yet known, the most recently binding first.
        let mut open: Vec<usize> = (0..6).filter(|&i| cached(self, i) == Verdict::Undecided).collect();
        open.sort_by_key(|&i| std::cmp::Reverse(self.infeasible_up_to[i]));
        let mut all_feasible = true;
        for i in open {
            match self.joint(i, m) {
                Verdict::Infeasible => {
                    self.infeasible_up_to[i] = self.infeasible_up_to[i].max(m);
                    return Some(false);
                }
                Verdict::Feasible => self.feasible_from[i] = self.feasible_from[i].min(m),
                Verdict::Undecided => all_feasible = false,
            }
        }
        (all_feasible && self.points_pass(m)).then_some(true)
    }

    /// Whether every stop of every joint in m periods passes `feasible`:
    /// within VB/AB/JB by the LP's rows (met with the margin `LP_MARGIN`),
    /// and within the joint ranges because each position lies in the
    /// envelope that VB and AB allow between the start and the rest at the
    /// target: |v_j| <= VB, |v_j - v0| <= j T AB, |v_j| <= (m + 1 - j) T AB
    /// (the velocity after the end is zero), summed from either end.
    fn points_pass(&self, m: usize) -> bool {
        let Some(ranges) = self.implied else { return false };
        let t = self.t;
        // The bounds as `feasible` checks them (the LP's rows are 1e-6 inside).
        (0..6).all(|i| {
            let (vb, ab) = (self.bounds.velocity[i], self.bounds.acceleration[i]);
            let (x0, target) = (self.history[0][i], self.target[i]);
            let v0 = (self.history[0][i] - self.history[1][i]) / t;
            let speed = |j: usize| -> (f64, f64) {
                let jf = j as f64;
                let rest = (m + 1 - j) as f64 * t * ab;
                ((-vb).max(v0 - jf * t * ab).max(-rest), vb.min(v0 + jf * t * ab).min(rest))
            };
            // Sums of the lowest and highest velocities after j = 1..k (forward) and k+1..m (backward).
            let (mut total_low, mut total_high) = (0.0, 0.0);
            for j in 1..=m {
                let (lo, hi) = speed(j);
                if lo > hi {
                    return false;
                }
                total_low += lo;
                total_high += hi;
            }
            let (mut fwd_low, mut fwd_high) = (0.0, 0.0);
            let (mut lowest, mut highest) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 1..=m {
                let (lo, hi) = speed(k);
                fwd_low += lo;
                fwd_high += hi;
                let upper = (x0 + t * fwd_high).min(target - t * (total_low - fwd_low));
                let lower = (x0 + t * fwd_low).max(target - t * (total_high - fwd_high));
                lowest = lowest.min(lower);
                highest = highest.max(upper);
            }
            // Rounding room for the simplex's points (its rows hold to ~1e-9).
            lowest - 1e-7 >= ranges.min[i] && highest + 1e-7 <= ranges.max[i]
        })
    }

    /// Joint i's LP at m: the least relative excess over its (margin-shrunk)
    /// bounds of any positions x_1..x_{m-1} with x_m = x_{m+1} = x_{m+2} =
    /// target after the history, as a banded minimax LP.
    fn joint(&mut self, i: usize, m: usize) -> Verdict {
        let t = self.t;
        let shrink = 1.0 - LP_MARGIN;
        let limit = [
            self.bounds.velocity[i] * shrink * t,
            self.bounds.acceleration[i] * shrink * t * t,
            self.bounds.jerk[i] * shrink * t * t * t,
        ];
        let h = [self.history[0][i], self.history[1][i], self.history[2][i]];
        let target = self.target[i];
        let reach = m as f64 * limit[0];
        // The velocity rows alone: |target - x0| <= m T VB.
        let excess = (target - h[0]).abs() / reach - 1.0;
        if excess > DECIDED {
            return Verdict::Infeasible;
        }
        // Unknowns x_1..x_{m-1} as deviations from a reference inside the
        // velocity envelope, widened by DECIDED m T VB: the boxes hold every
        // point whose excess is at most DECIDED, so they change no answer.
        let n = m - 1;
        let pad = DECIDED * reach;
        self.lp.reset(n, -1.0);
        self.reference.clear();
        for k in 1..m {
            let kf = k as f64;
            let lo = (h[0] - kf * limit[0]).max(target - (m - k) as f64 * limit[0]) - pad;
            let hi = (h[0] + kf * limit[0]).min(target + (m - k) as f64 * limit[0]) + pad;
            let r = (h[0] + (target - h[0]) * kf / m as f64).clamp(lo, hi);
            self.reference.push(r);
            self.lp.lo[k - 1] = lo - r;
            self.lp.hi[k - 1] = hi - r;
        }
        let position = |k: isize, reference: &[f64]| -> f64 {
            if k <= 0 {
                h[(-k) as usize]
            } else if k as usize >= m {
                target
            } else {
                reference[k as usize - 1]
            }
        };
        let mut t_lo = -1.0f64;
        for j in 1..=(m + 2) {
            for (order, stencil) in STENCILS.iter().enumerate() {
                if order == 0 && j > m {
                    continue; // at rest after the end: zero velocity by construction
                }
                let scale = 1.0 / limit[order];
                let mut c = 0.0;
                for (d, w) in stencil.iter().enumerate().take(order + 2) {
                    c += w * position(j as isize - d as isize, &self.reference);
                }
                c *= scale;
                let first = (j as isize - order as isize - 1).max(1) as usize;
                let last = j.min(m - 1);
                if first > last {
                    t_lo = t_lo.max(c.abs() - 1.0);
                    continue;
                }
                let mut a = [0.0; 4];
                for k in first..=last {
                    a[k - first] = stencil[j - k] * scale;
                }
                let len = last - first + 1;
                self.lp.rows.push(BandRow { col: first - 1, len, a, t_coef: -1.0, b: 1.0 - c });
                self.lp.rows.push(BandRow { col: first - 1, len, a: a.map(|v| -v), t_coef: -1.0, b: 1.0 + c });
            }
        }
        let least = if n == 0 {
            t_lo
        } else {
            self.lp.t_lo = t_lo;
            let start = vec![0.0; n];
            match self.lp.solve(&start) {
                BandOutcome::Optimal { .. } => self.lp.t,
                BandOutcome::Failed(_) => return Verdict::Undecided,
            }
        };
        if least > DECIDED {
            Verdict::Infeasible
        } else if least < -DECIDED {
            Verdict::Feasible
        } else {
            Verdict::Undecided
        }
    }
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
    use crate::plan::differences::Differences;
    use crate::robot::Arm;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The search of [`stop`] before the bounds decided any answer: the simplex at every m.
    fn stop_plain(
        history: &History,
        target: &Joints,
        t: f64,
        bounds: &SmoothnessBounds,
        feasible: &dyn Fn(&Joints, &History) -> bool,
        max_periods: usize,
    ) -> Option<Vec<Joints>> {
        let (v0, a0) = state(history, t);
        let try_m = |m: usize| stop_in(history, &v0, &a0, target, m, t, bounds, feasible);
        let lower = periods_eq_3_76(history, t, bounds).max(1);
        let m = search_periods(lower, max_periods, &mut |m| try_m(m).is_some())?;
        try_m(m)
    }

    /// The bounds' answers change nothing: on seeded random moving states
    /// (`ARMDUET_STOP_CASES`, default 6; the plain search's simplex solves
    /// make each case cost ~0.1-1 s) the stop found with them is the plain
    /// search's, bit for bit, with and without the implied checks.
    #[test]
    fn stop_with_matches_the_plain_search() {
        let cases: usize = std::env::var("ARMDUET_STOP_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(6);
        let puma = crate::model::puma560::Puma560::new();
        let ranges = *puma.joint_ranges();
        let bounds = SmoothnessBounds::table_6_2();
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut stops = 0;
        for case in 0..cases {
            let t = [0.01, 0.02][case % 2];
            let q = Joints::from_fn(|i, _| {
                let (lo, hi) = (ranges.min[i], ranges.max[i]);
                lo + (hi - lo) * rng.random_range(0.2..0.8)
            });
            let v = Joints::from_fn(|i, _| bounds.velocity[i] * rng.random_range(-0.3..0.3));
            let a = Joints::from_fn(|i, _| bounds.acceleration[i] * rng.random_range(-0.3..0.3));
            let h1 = q - v * t;
            let h2 = h1 - (v - a * t) * t;
            let history = [q, h1, h2];
            let target = q + Joints::from_fn(|_, _| rng.random_range(-0.15..0.15));
            let feasible = |x: &Joints, h: &History| {
                let d = Differences::from_history(x, &h[0], &h[1], &h[2], t);
                (0..6).all(|i| {
                    d.velocity[i].abs() <= bounds.velocity[i]
                        && d.acceleration[i].abs() <= bounds.acceleration[i]
                        && d.jerk[i].abs() <= bounds.jerk[i]
                        && x[i] >= ranges.min[i]
                        && x[i] <= ranges.max[i]
                })
            };
            let plain = stop_plain(&history, &target, t, &bounds, &feasible, 300);
            stops += usize::from(plain.is_some());
            let fast = stop_with(&history, &target, t, &bounds, Some(&ranges), &feasible, 300);
            assert_eq!(fast, plain, "case {case}");
            assert_eq!(
                stop(&history, &target, t, &bounds, &feasible, 300),
                plain,
                "case {case} without implied checks"
            );
        }
        // The comparison is about stops, not refusals: most states have one.
        assert!(2 * stops >= cases, "only {stops} of {cases} states have a stop");
    }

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
