//! The search over the number of periods K: each trial an SLP solve
//! from the best profile so far, down while feasible, up and bisecting while not.

// Index loops over set points read as the thesis's k; iterators would hide the stencils.
#![allow(clippy::needless_range_loop)]

use super::*;

/// Violation (relative to the bounds) of a resampled start above which
/// [`Planner::restart`] also tries lambda interpolated in time. Starts from
/// a feasible neighbouring K are usually within a few per cent (at most
/// 0.08 on the thesis line at 8-30 ms, where the jerk profile's start is
/// always kept); the slow-crawl failures it catches start at 0.5-140.
const RESAMPLE_FALLBACK: f64 = 0.25;

impl<'p, 'a, A: Arm + ?Sized> Planner<'p, 'a, A> {
    /// SLP at one K from an evaluated start, recorded in the statistics.
    pub(super) fn try_iterate(&mut self, start: Iterate) -> Iterate {
        let k_total = start.lambdas.len() - 1;
        let it = self.solve_k(start, Source::Table);
        self.stats.tried.push((k_total, it.feasible));
        it
    }

    /// SLP at one K from a profile resampled to K.
    pub(super) fn try_k(&mut self, profile: &[f64], k_total: usize) -> Option<Iterate> {
        let start = self.restart(profile, k_total)?;
        Some(self.try_iterate(start))
    }

    /// The start at K from a profile of another K, evaluated on the table:
    /// [`resample`] (the jerk profile kept in time) or, where that start
    /// breaks a bound by more than [`RESAMPLE_FALLBACK`], the better of it
    /// and [`resample_in_time`] (lambda itself interpolated in time).
    ///
    /// Why: where the line passes near a singularity (the wrist's, q5 near
    /// 0, on sweep case 9416 of `tests/plan_reference.rs`), the optimal
    /// motion crawls through a short stretch of lambda (a fifth of the set
    /// points within lambda 0.216-0.222) where q4 and q6 turn fast.
    /// There the resampled jerk profile, summed three times and corrected
    /// by a smooth polynomial to end at rest at lambda = 1, moves lambda
    /// by a velocity error that is small for the motion but large for the
    /// crawl: starts 2-140 times over the acceleration bound of joints 4
    /// and 6 from a feasible neighbouring K, each then taking 20-170 LPs.
    /// Interpolating lambda in time keeps the crawl (0.01-0.06 over).
    pub(super) fn restart(&self, profile: &[f64], k_total: usize) -> Option<Iterate> {
        let jerk = self.evaluate(resample(profile, k_total), Source::Table);
        if jerk.as_ref().is_some_and(|it| it.violation <= RESAMPLE_FALLBACK) {
            return jerk;
        }
        let direct = self.evaluate(resample_in_time(profile, k_total), Source::Table);
        match (jerk, direct) {
            (Some(j), Some(d)) => Some(if d.violation < j.violation { d } else { j }),
            (j, d) => j.or(d),
        }
    }

    /// The smallest feasible K near the length of `first` (evaluated on the table; within `max_k`),
    /// each trial starting from the best profile so far: down while
    /// feasible, or up (by 1, then doubling steps and a bisection) while
    /// infeasible.
    pub(super) fn search_k(&mut self, first: Iterate, max_k: usize) -> Option<Iterate> {
        let mut k = first.lambdas.len() - 1;
        let first = self.try_iterate(first);
        if first.feasible {
            let mut best = first;
            while k > 2 {
                let it = self.try_k(&best.lambdas, k - 1)?;
                if !it.feasible {
                    break;
                }
                k -= 1;
                best = it;
            }
            return Some(best);
        }
        let mut lo = k;
        let mut last = first;
        let mut step = 1;
        let (mut hi, mut best);
        loop {
            hi = lo + step;
            if hi > max_k {
                return None;
            }
            let it = self.try_k(&last.lambdas, hi)?;
            if it.feasible {
                best = it;
                break;
            }
            lo = hi;
            last = it;
            step *= 2;
        }
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            let it = self.try_k(&best.lambdas, mid)?;
            if it.feasible {
                hi = mid;
                best = it;
            } else {
                lo = mid;
            }
        }
        Some(best)
    }
}

#[cfg(test)]
mod tests {
    use super::super::seed::{resample, resample_in_time};
    use crate::plan::{plan_line, Method, Orientation, PlanOptions, StraightLine};
    use crate::prelude::*;
    use nalgebra::Vector3;

    #[test]
    fn resampling_in_time_keeps_rest_and_order() {
        let profile = resample(&[0.0, 0.01, 0.07, 0.2, 0.4, 0.6, 0.8, 0.93, 0.99, 1.0], 9);
        // The same K gives the profile back (the source's own set points, f = 0).
        assert_eq!(resample_in_time(&profile, 9), profile);
        for k in [3, 8, 10, 17] {
            let out = resample_in_time(&profile, k);
            assert_eq!(out.len(), k + 1);
            assert_eq!((out[0], out[k]), (0.0, 1.0));
            assert!(out.windows(2).all(|w| w[0] <= w[1]), "{out:?}");
        }
    }

    /// Sweep case 9416 of `tests/plan_reference.rs` (seed 1012): a 19 cm
    /// line past the wrist singularity at T = 20.86 ms. The jerk resample's
    /// starts broke the acceleration bounds of joints 4 and 6 by 2-140
    /// times and the plan took 1,564-1,584 LP solves (about 0.5 s idle);
    /// with [`Planner::restart`] it takes 42, with the same 216 set points.
    /// The bound of 200 solves leaves room for a change of the SLP's path
    /// and still fails the old behaviour by a factor of 8.
    #[test]
    fn a_crawl_past_the_wrist_singularity_restarts_from_lambda_in_time() {
        let line = StraightLine::new(
            Vector3::new(-0.441782, -0.211833, -0.638352),
            Vector3::new(3.075821, -0.021494, -2.305525),
            Vector3::new(-0.350749, -0.075785, -0.539396),
            Vector3::new(3.291032, -0.312369, -1.788498),
            Orientation::Euler,
        )
        .expect("finite");
        let plan = plan_line(&Puma560::new(), &line, &PlanOptions::thesis(0.02086, Method::Optimal)).expect("a plan");
        assert!(plan.summary.verification.passed(), "{:?}", plan.summary.verification);
        assert_eq!(plan.q.len(), 216);
        let solves: usize = plan.summary.optimal.iter().map(|s| s.lp_solves).sum();
        assert!(solves <= 200, "{solves} LP solves");
    }
}
