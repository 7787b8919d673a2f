//! The search over the number of periods K: each trial an SLP solve
//! from the best profile so far, down while feasible, up and bisecting while not.

// Index loops over set points read as the thesis's k; iterators would hide the stencils.
#![allow(clippy::needless_range_loop)]

use super::*;

impl<'p, 'a, A: Arm + ?Sized> Planner<'p, 'a, A> {
    /// SLP at one K from a starting lambda sequence of that K, recorded in the statistics.
    pub(super) fn try_start(&mut self, start: Vec<f64>) -> Option<Iterate> {
        let k_total = start.len() - 1;
        let start = self.evaluate(start, Source::Table)?;
        let it = self.solve_k(start, Source::Table);
        self.stats.tried.push((k_total, it.feasible));
        Some(it)
    }

    /// SLP at one K from a profile resampled to K.
    pub(super) fn try_k(&mut self, profile: &[f64], k_total: usize) -> Option<Iterate> {
        self.try_start(resample(profile, k_total))
    }

    /// The smallest feasible K near the length of `first` (within `max_k`),
    /// each trial starting from the best profile so far: down while
    /// feasible, or up (by 1, then doubling steps and a bisection) while
    /// infeasible.
    pub(super) fn search_k(&mut self, first: Vec<f64>, max_k: usize) -> Option<Iterate> {
        let mut k = first.len() - 1;
        let first = self.try_start(first)?;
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
