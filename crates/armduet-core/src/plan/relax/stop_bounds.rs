//! The bounds' answers of the Stop relaxation's search (`relax::stop_with`):
//! per joint and number of periods m, a banded minimax LP in positions says
//! whether the simplex's LP must be feasible, must be infeasible, or is too
//! close to call.

use super::LP_MARGIN;
use crate::limits::{JointRanges, Joints, SmoothnessBounds};
use crate::plan::band_lp::{BandLp, BandOutcome, BandRow};
use crate::plan::search::History;

/// Finite-difference stencils of eqs. (3.5)-(3.7), newest set point first,
/// before division by T, T^2, T^3.
const STENCILS: [[f64; 4]; 3] = [[1.0, -1.0, 0.0, 0.0], [1.0, -2.0, 1.0, 0.0], [1.0, -3.0, 3.0, -1.0]];

/// The relative excess over the bounds beyond which the bounds decide a
/// joint's LP without the simplex. The simplex meets its rows to ~1e-9
/// (relative, the rows are scaled by their bounds) and the interior point's
/// minimax value is accurate to ~1e-8, so an excess of 1e-5 either way is
/// unambiguous; nearer answers go to the simplex.
const DECIDED: f64 = 1e-5;

/// How far below -DECIDED a witness of [`BandLp::witness_below`] must be,
/// so that the full solve, accurate to ~1e-8, would also have answered
/// "feasible" (the answers stay those of the solve to optimality).
const WITNESS_ROOM: f64 = 1e-6;

/// One joint's answer at one m.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    Feasible,
    Infeasible,
    Undecided,
}

/// The per-joint answers of [`stop_with`](super::stop_with) and their cache.
pub(super) struct StopOracle<'a> {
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
    pub(super) fn new(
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
    pub(super) fn decide(&mut self, m: usize) -> Option<bool> {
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
            // A "feasible" answer needs no optimum: an iterate that meets
            // every row with an excess below -DECIDED - WITNESS_ROOM is a
            // stop in m periods within the bounds, and the minimum (which
            // the full solve would return to ~1e-8) is below it.
            self.lp.witness_below = Some(-DECIDED - WITNESS_ROOM);
            let start = vec![0.0; n];
            match self.lp.solve(&start) {
                BandOutcome::Optimal { .. } | BandOutcome::Witness { .. } => self.lp.t,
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
