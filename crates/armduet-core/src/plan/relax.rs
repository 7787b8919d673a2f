//! Relaxation points (Section 3.4.3): from the final search point of the
//! deceleration pass to the final joint vector.
//!
//! The bounds that decide most of the Stop relaxation's search are in
//! `stop_bounds.rs`, the Spline relaxation in `spline.rs`.

mod spline;
mod stop_bounds;

pub use spline::spline;
use stop_bounds::StopOracle;

use crate::limits::{JointRanges, Joints, SmoothnessBounds};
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
}
