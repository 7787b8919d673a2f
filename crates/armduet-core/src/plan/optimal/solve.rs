//! One sequential-LP solve at a fixed number of periods K: linearise on
//! the table, solve the banded LP in a trust region with a working set of
//! rows, re-evaluate the step, and adapt the trust region.

// Index loops over set points read as the thesis's k; iterators would hide the stencils.
#![allow(clippy::needless_range_loop)]

use super::*;

impl<'p, 'a, A: Arm + ?Sized> Planner<'p, 'a, A> {
    /// One SLP solve at fixed K from `start`. Returns the best iterate found.
    pub(super) fn solve_k(&mut self, start: Iterate, source: Source) -> Iterate {
        let mut it = start;
        let k_total = it.lambdas.len() - 1;
        if k_total < 2 {
            return it;
        }
        let n = k_total - 1;
        // Trust region in local steps: lambda_k may move by at most `trust`
        // times its mean step (half of lambda_(k+1) - lambda_(k-1)), i.e. by
        // `trust` periods' worth of progress, and never by more than 0.2. Near
        // rest the steps are tiny and the rows' coefficients huge (a third
        // difference over JB T^3): a trust region in absolute lambda lets the LP
        // throw such rows far past their bounds where its working set left them out.
        let mut trust = 1.0f64;
        let mut radius = vec![0.0f64; k_total + 1];
        let mut grads = vec![Joints::zeros(); k_total + 1];
        let mut torque_rows = Vec::new();
        let mut x0 = vec![0.0; n];
        // Consecutive LP solves that failed numerically (iteration limit).
        let mut lp_failures = 0u32;
        for _iter in 0..60 {
            if it.feasible {
                break;
            }
            for k in 1..k_total {
                // On the table, the iterate's q is q_table's: exact IK where the table marks it.
                let exact_q = (source == Source::Table).then(|| &it.qs[k]);
                grads[k] = self.slope_with(it.lambdas[k], exact_q);
            }
            self.torque_rows(&it, &grads, &mut torque_rows);
            // The LP, with a working set of rows: those above 0.6 of their bound
            // or within 0.25 of the largest value, then any the LP's step breaks.
            let current = it.violation;
            let mut lp = std::mem::take(&mut self.lp);
            let mut active = std::mem::take(&mut self.active);
            active.clear();
            let floor = (0.75 + current).min(0.6);
            self.visit_rows(
                &it,
                &grads,
                &torque_rows,
                source,
                |id, v| {
                    if id >= active.len() {
                        active.resize(id + 1, false);
                    }
                    active[id] = v >= floor;
                    false
                },
                |_| {},
            );
            let mut solved = None;
            let mut lp_failed = false;
            for _round in 0..8 {
                lp.reset(n, -1.0);
                for k in 1..k_total {
                    let l = it.lambdas[k];
                    let local = (0.5 * (it.lambdas[k + 1] - it.lambdas[k - 1])).max(1e-3 / k_total as f64);
                    radius[k] = (trust * local).min(0.2);
                    lp.lo[k - 1] = (-radius[k]).max(-l);
                    lp.hi[k - 1] = radius[k].min(1.0 - l);
                }
                let rows = &mut lp.rows;
                self.visit_rows(&it, &grads, &torque_rows, source, |id, _| active[id], |r| rows.push(r));
                // Monotone progress: lambda_{k-1} <= lambda_k, as delta_{k-1} - delta_k <= step_k.
                for k in 1..=k_total {
                    let step = it.lambdas[k] - it.lambdas[k - 1];
                    let (first, last) = ((k - 1).max(1), k.min(k_total - 1));
                    if first > last {
                        continue;
                    }
                    let mut a = [0.0; 4];
                    for j in first..=last {
                        a[j - first] = if j == k { -1.0 } else { 1.0 };
                    }
                    lp.rows.push(BandRow { col: first - 1, len: last - first + 1, a, t_coef: 0.0, b: step.max(0.0) });
                }
                self.stats.lp_solves += 1;
                x0.iter_mut().for_each(|v| *v = 0.0);
                let out = lp.solve(&x0);
                if let BandOutcome::Failed(_) = out {
                    lp_failed = true;
                    break;
                }
                // The step's true row values: a row left out that the step pushes
                // above the LP's level joins the working set, and the LP is solved again.
                let mut trial = it.lambdas.clone();
                for k in 1..k_total {
                    trial[k] = (trial[k] + lp.x[k - 1]).clamp(0.0, 1.0);
                }
                // Keep the sequence exactly monotone.
                for k in 1..=k_total {
                    if trial[k] < trial[k - 1] {
                        trial[k] = trial[k - 1];
                    }
                }
                let Some(next) = self.evaluate(trial, source) else {
                    break;
                };
                let level = 1.0 + lp.t;
                let mut missed = false;
                self.visit_rows(
                    &next,
                    &grads,
                    &torque_rows,
                    source,
                    |id, v| {
                        if !active[id] && v >= level - 0.05 {
                            active[id] = true;
                            missed |= v > level + 1e-6;
                        }
                        false
                    },
                    |_| {},
                );
                // The step stands if it made progress (the rows it missed join the next
                // LP) or if the LP saw every row it breaks; otherwise solve again.
                if !missed || next.violation < current {
                    solved = Some((lp.t, next));
                    break;
                }
            }
            self.lp = lp;
            self.active = active;
            if lp_failed {
                // An LP that does not converge within its iteration limit seldom
                // converges in a smaller trust region at the same point, and each
                // attempt costs MAX_ITERATIONS passes over every row: at T = 0.1 ms
                // (16,000 set points, 43,000 rows) retrying to the end of the trust
                // schedule took 30 s. Two in a row end this K (the search then
                // treats it as infeasible, or takes the point reached).
                lp_failures += 1;
                if lp_failures >= MAX_LP_FAILURES {
                    break;
                }
            } else {
                lp_failures = 0;
            }
            let Some((objective, next)) = solved else {
                trust *= 0.25;
                if trust < 1e-9 {
                    break;
                }
                continue;
            };
            if next.violation < current {
                // The share of the trust region the step used.
                let step =
                    (1..k_total).map(|k| (next.lambdas[k] - it.lambdas[k]).abs() / radius[k]).fold(0.0, f64::max);
                let predicted_gain = current - objective.max(-1.0);
                let actual_gain = current - next.violation;
                it = next;
                if actual_gain > 0.5 * predicted_gain && step > 0.5 {
                    trust = (trust * 2.0).min(8.0);
                }
                if objective > 1e-4 && step < 1e-9 {
                    break; // converged to an infeasible point
                }
                // The model predicts the true violation well and still cannot reach
                // zero inside the trust region: this K is infeasible. Or, from a point
                // already near feasible, its optimum lay inside the trust region and
                // matched the true violation: the next linearisation would find
                // about the same point.
                if objective > 0.02 && actual_gain > 0.8 * predicted_gain && step < 0.5
                    || current < 0.1
                        && objective > 1e-5
                        && (it.violation - objective).abs() <= 0.1 * objective
                        && step < 0.5
                {
                    break;
                }
            } else {
                // The model sees (almost) no gain left: a local minimum of the violation above zero.
                if objective > 0.0 && current - objective < 0.05 * current {
                    break;
                }
                trust *= 0.25;
                if trust < 1e-9 || objective > 1e-3 && trust < 1e-4 {
                    break;
                }
            }
        }
        it
    }
}
