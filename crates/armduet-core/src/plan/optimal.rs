//! The shortest on-line trajectory: the fewest servo periods K and path
//! ratios 0 = lambda_0 <= lambda_1 <= ... <= lambda_K = 1, at rest before and
//! after, whose finite-difference velocities, accelerations and jerks (eqs.
//! 3.5-3.7), torques (eq. 3.21) and hand speeds stay within bounds.
//!
//! Method: sequential linear programming on the branch table. For a trial
//! K, each iteration linearises q(lambda_k) about the current iterate
//! (q and dq/dlambda from the `BranchTable` of the scan, no IK) and the
//! torques about the current state, and solves an LP that minimises the
//! largest bound violation t inside a trust region, with the banded
//! interior-point solver of `band_lp`; the true violation
//! is then recomputed on the table. K is feasible once the violation is
//! <= 0 (with a small margin for the table's error). The smallest feasible K
//! is searched from a lower estimate, each trial starting from the previous
//! one's profile. The final set points come from exact IK at the chosen
//! lambdas and are checked again exactly; if rounding in the table left a
//! bound broken there, the same iteration runs on exact IK until it holds.

// Index loops over set points read as the thesis's k; iterators would hide the stencils.
#![allow(clippy::needless_range_loop)]

use crate::limits::Joints;
use crate::plan::band_lp::{BandLp, BandOutcome, BandRow};
use crate::plan::differences::{Differences, REST_TAIL};
use crate::plan::search::{History, Oracle};
use crate::plan::table::BranchTable;
use crate::pose::rotation_angle_between;
use crate::robot::Arm;
use crate::verify::POSITION_NOISE;

/// Statistics of an optimal plan.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalStats {
    /// Every K tried and whether it was feasible.
    pub tried: Vec<(usize, bool)>,
    /// Linear programs solved.
    pub lp_solves: usize,
}

/// Relative margin kept from every bound while planning on the table: the
/// table's error in q (1e-14 rad, see [`BranchTable`]) changes a third
/// difference at T = 10 ms by ~1e-9 of the jerk bound; 1e-7 covers that
/// with room, and the exact check at the end decides.
const MARGIN: f64 = 1e-7;

/// Part of the verifier's position-noise allowance (2^n 1e-13 rad on an
/// n-th difference, see [`POSITION_NOISE`]) the planner uses: half, so that
/// the verifier keeps a margin. It matters only at the shortest periods,
/// where exact IK's own rounding reaches a visible fraction of JB T^3.
const NOISE_SHARE: f64 = 0.5;

/// Share of that allowance within which a sequence is accepted: the LP aims
/// at NOISE_SHARE, and the difference absorbs the rounding of the finite
/// differences (and the table's error) at the shortest periods, where it
/// would otherwise stall the iteration a hair above the bound. At T = 10 ms
/// it is 1e-8 of JB T^3; at T = 0.1 ms 2 %, still a quarter of the
/// allowance short of the verifier.
const ACCEPT_SHARE: f64 = 0.75;

/// Finite-difference stencils of eqs. (3.5)-(3.7) on q(k), q(k-1), ...
const STENCILS: [&[f64]; 3] = [&[1.0, -1.0], &[1.0, -2.0, 1.0], &[1.0, -3.0, 3.0, -1.0]];

/// Where q(lambda) comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    /// The branch table (planning).
    Table,
    /// Exact IK along the branch (the final set points).
    Exact,
}

/// The planner of one segment.
pub(crate) struct Planner<'p, 'a, A: Arm + ?Sized> {
    o: &'p Oracle<'a, A>,
    table: &'p BranchTable,
    q0: Joints,
    /// The period planned for (the segment's, or a multiple of it on a coarse level).
    period: f64,
    /// Table intervals whose interpolation error estimate (rad) exceeds this
    /// are evaluated by exact IK (see [`Planner::new`]).
    exact_above: f64,
    /// Raw bounds |stencil . q| <= bound[order][joint] (rad), margins applied, per source.
    bound_table: [[f64; 6]; 3],
    bound_exact: [[f64; 6]; 3],
    /// The same with [`ACCEPT_SHARE`] of the noise allowance: a sequence is
    /// accepted within these (the LP aims at the bounds above).
    accept_table: [[f64; 6]; 3],
    accept_exact: [[f64; 6]; 3],
    lp: BandLp,
    active: Vec<bool>,
    stats: OptimalStats,
}

impl<A: Arm + ?Sized> std::fmt::Debug for Planner<'_, '_, A> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Planner").field("q0", &self.q0).field("stats", &self.stats).finish()
    }
}

/// A point of the search: lambdas, their joint vectors, and the violation.
#[derive(Debug, Clone)]
pub(crate) struct Iterate {
    pub(crate) lambdas: Vec<f64>,
    pub(crate) qs: Vec<Joints>,
    pub(crate) violation: f64,
    /// Every bound holds (within the acceptance bounds).
    pub(crate) feasible: bool,
}

impl<'p, 'a, A: Arm + ?Sized> Planner<'p, 'a, A> {
    pub(crate) fn new(o: &'p Oracle<'a, A>, table: &'p BranchTable, q0: Joints) -> Self {
        let mut p = Self {
            o,
            table,
            q0,
            period: o.period,
            exact_above: 0.0,
            bound_table: [[0.0; 6]; 3],
            bound_exact: [[0.0; 6]; 3],
            accept_table: [[0.0; 6]; 3],
            accept_exact: [[0.0; 6]; 3],
            lp: BandLp::default(),
            active: Vec::new(),
            stats: OptimalStats { tried: Vec::new(), lp_solves: 0 },
        };
        p.set_period(o.period);
        // The table may be off by at most 1/16 of what the segment's finest
        // bounds leave: the margin and the noise allowance of the third
        // difference, whose stencil weights add to 8 (a factor 2 to spare).
        let allowance = NOISE_SHARE * 8.0 * POSITION_NOISE;
        let jerk = o.limits.smoothness.jerk.min() * o.period.powi(3);
        p.exact_above = (MARGIN * jerk + allowance) / 16.0;
        p
    }

    /// Plans for period `t` from now on (coarse levels use multiples of the segment's).
    fn set_period(&mut self, t: f64) {
        let b = &self.o.limits.smoothness;
        let raw = |margin: f64, share: f64| -> [[f64; 6]; 3] {
            std::array::from_fn(|order| {
                let limits = [b.velocity, b.acceleration, b.jerk][order];
                let p = order as i32 + 1;
                std::array::from_fn(|i| limits[i] * t.powi(p) * (1.0 - margin) + share * 2f64.powi(p) * POSITION_NOISE)
            })
        };
        self.period = t;
        self.bound_table = raw(MARGIN, NOISE_SHARE);
        self.bound_exact = raw(0.0, NOISE_SHARE);
        self.accept_table = raw(MARGIN, ACCEPT_SHARE);
        self.accept_exact = raw(0.0, ACCEPT_SHARE);
    }

    pub(crate) fn into_stats(self) -> OptimalStats {
        self.stats
    }

    /// q(lambda) from the table, or from exact IK (near the table's value)
    /// where the table marks its interpolation as not accurate enough.
    fn q_table(&self, lambda: f64) -> Option<Joints> {
        let q = self.table.q(lambda);
        if self.table.error_at(lambda) > self.exact_above {
            self.o.ik.q_at(lambda.clamp(0.0, 1.0), &q).ok()
        } else {
            Some(q)
        }
    }

    /// dq/dlambda from the table (or from J^-1 tangent where it marks exact IK).
    fn slope(&self, lambda: f64) -> Joints {
        let (q, dq) = self.table.q_dq(lambda);
        if self.table.error_at(lambda) > self.exact_above {
            if let Ok(q) = self.o.ik.q_at(lambda.clamp(0.0, 1.0), &q) {
                if let Ok(d) = self.o.ik.dq_dlambda(lambda, &q) {
                    return d;
                }
            }
        }
        dq
    }

    /// The joint vectors of a lambda sequence.
    fn joint_path(&self, lambdas: &[f64], source: Source) -> Option<Vec<Joints>> {
        match source {
            Source::Table => lambdas.iter().map(|&l| self.q_table(l)).collect(),
            Source::Exact => {
                let mut out = Vec::with_capacity(lambdas.len());
                let mut reference = self.q0;
                for &l in lambdas {
                    let q = self.o.ik.q_at(l.clamp(0.0, 1.0), &reference).ok()?;
                    reference = q;
                    out.push(q);
                }
                Some(out)
            }
        }
    }

    /// Largest normalised violation max(|x| / bound) - 1 over every bound of
    /// the sequence (with rest before and after), and whether every bound
    /// holds within the acceptance bounds.
    fn violation(&self, qs: &[Joints], lambdas: &[f64], source: Source) -> (f64, bool) {
        let o = self.o;
        let bound = if source == Source::Table { &self.bound_table } else { &self.bound_exact };
        let accept = if source == Source::Table { &self.accept_table } else { &self.accept_exact };
        let mut accepted = true;
        let margin = if source == Source::Table { MARGIN } else { 0.0 };
        let k_total = qs.len() - 1;
        let at = |j: isize| -> &Joints { &qs[j.clamp(0, k_total as isize) as usize] };
        let mut worst = f64::NEG_INFINITY;
        for kk in 0..=(k_total + REST_TAIL) as isize {
            let (q, q1, q2, q3) = (at(kk), at(kk - 1), at(kk - 2), at(kk - 3));
            let v0 = q - q1;
            let v1 = q1 - q2;
            let a0 = v0 - v1;
            let jerk = a0 - (v1 - (q2 - q3));
            for i in 0..6 {
                worst = worst
                    .max(v0[i].abs() / bound[0][i])
                    .max(a0[i].abs() / bound[1][i])
                    .max(jerk[i].abs() / bound[2][i]);
                accepted &= v0[i].abs() <= accept[0][i] && a0[i].abs() <= accept[1][i] && jerk[i].abs() <= accept[2][i];
            }
        }
        // The remaining bounds have no rounding allowance: accepted up to the bound itself.
        let mut rest = f64::NEG_INFINITY;
        if o.limits.torque {
            let env = o.arm.torque_envelope();
            let diffs = Differences::of_sequence(qs, self.period, REST_TAIL);
            for (k, d) in diffs.iter().enumerate() {
                let q = &qs[k.min(k_total)];
                let tau = o.arm.inverse_dynamics(q, &d.velocity, &d.acceleration, &o.limits.payload);
                let (lo, hi) = o.arm.torque_limits(q, &d.velocity);
                for i in 0..6 {
                    let p = env.peak[i];
                    rest = rest
                        .max(1.0 + (tau[i] - hi[i] * (1.0 - margin)) / p)
                        .max(1.0 + (lo[i] * (1.0 - margin) - tau[i]) / p);
                }
            }
        }
        let t = self.period;
        let len = o.line.length();
        for k in 1..lambdas.len() {
            let dl = lambdas[k] - lambdas[k - 1];
            // Monotone progress: a backward step is a violation.
            if dl < -1e-15 {
                rest = rest.max(2.0);
            }
            if let Some(v) = o.limits.hand_speed {
                rest = rest.max(len * dl.abs() / (t * v * (1.0 - margin)));
            }
            if let Some(w) = o.limits.hand_angular_speed {
                let angle = if source == Source::Exact {
                    rotation_angle_between(&o.arm.fk(&qs[k]).rotation, &o.arm.fk(&qs[k - 1]).rotation)
                } else {
                    rotation_angle_between(&o.line.rotation_at(lambdas[k]), &o.line.rotation_at(lambdas[k - 1]))
                };
                rest = rest.max(angle / (t * w * (1.0 - margin)));
            }
        }
        (worst.max(rest) - 1.0, accepted && rest <= 1.0)
    }

    fn evaluate(&self, lambdas: Vec<f64>, source: Source) -> Option<Iterate> {
        let qs = self.joint_path(&lambdas, source)?;
        let (violation, feasible) = self.violation(&qs, &lambdas, source);
        Some(Iterate { lambdas, qs, violation, feasible })
    }

    /// Every row of the LP at `it`, in a fixed order (its index is the row's
    /// id at this K): `select(id, v)` sees the row's normalised value v
    /// (the row is v + a . delta <= 1 + t) and decides whether `emit` gets it
    /// with its coefficients (linearised with the slopes `grads`; none are
    /// computed for rows not selected).
    fn visit_rows(
        &self,
        it: &Iterate,
        grads: &[Joints],
        torque_rows: &[BandRow],
        source: Source,
        mut select: impl FnMut(usize, f64) -> bool,
        mut emit: impl FnMut(BandRow),
    ) {
        let o = self.o;
        let qs = &it.qs;
        let lambdas = &it.lambdas;
        let k_total = qs.len() - 1;
        let bound = if source == Source::Table { &self.bound_table } else { &self.bound_exact };
        let margin = if source == Source::Table { MARGIN } else { 0.0 };
        let at = |j: isize| -> &Joints { &qs[j.clamp(0, k_total as isize) as usize] };
        let mut id = 0;
        for kk in 1..=(k_total + REST_TAIL) {
            let (q, q1, q2, q3) = (at(kk as isize), at(kk as isize - 1), at(kk as isize - 2), at(kk as isize - 3));
            let v0 = q - q1;
            let v1 = q1 - q2;
            let a0 = v0 - v1;
            let jerk = a0 - (v1 - (q2 - q3));
            let d = [v0, a0, jerk];
            for (order, w) in STENCILS.iter().enumerate() {
                // Set points kk - order - 1 ..= kk; the free ones are 1..=K-1.
                let first = (kk as isize - order as isize - 1).max(1) as usize;
                let last = kk.min(k_total - 1);
                for i in 0..6 {
                    let scale = 1.0 / bound[order][i];
                    let c = d[order][i] * scale;
                    let (up, down) = (first <= last && select(id, c), first <= last && select(id + 1, -c));
                    id += 2;
                    if !(up || down) {
                        continue;
                    }
                    let mut a = [0.0; 4];
                    for j in first..=last {
                        a[j - first] = w[kk - j] * grads[j][i] * scale;
                    }
                    let len = last - first + 1;
                    if up {
                        emit(BandRow { col: first - 1, len, a, t_coef: -1.0, b: 1.0 - c });
                    }
                    if down {
                        emit(BandRow { col: first - 1, len, a: a.map(|v| -v), t_coef: -1.0, b: 1.0 + c });
                    }
                }
            }
        }
        for r in torque_rows {
            if select(id, 1.0 - r.b) {
                emit(*r);
            }
            id += 1;
        }
        let t = self.period;
        let len = o.line.length();
        for k in 1..=k_total {
            let dl = lambdas[k] - lambdas[k - 1];
            let (first, last) = ((k - 1).max(1), k.min(k_total - 1));
            // d(lambda_k - lambda_{k-1}) / d x_j: +1 for j = k, -1 for j = k - 1.
            let row = |per_lambda: f64, value: f64| {
                let mut a = [0.0; 4];
                for j in first..=last {
                    a[j - first] = if j == k { per_lambda } else { -per_lambda };
                }
                BandRow { col: first - 1, len: last - first + 1, a, t_coef: -1.0, b: 1.0 - value }
            };
            if let Some(v) = o.limits.hand_speed {
                let s = len / (t * v * (1.0 - margin));
                if first <= last && select(id, dl * s) {
                    emit(row(s, dl * s));
                }
                id += 1;
            }
            if let Some(w) = o.limits.hand_angular_speed {
                let s = 1.0 / (t * w * (1.0 - margin));
                let angle =
                    rotation_angle_between(&o.line.rotation_at(lambdas[k]), &o.line.rotation_at(lambdas[k - 1]));
                if first <= last && select(id, angle * s) {
                    let tangent = o.line.tangent(0.5 * (lambdas[k] + lambdas[k - 1]));
                    let rate = nalgebra::Vector3::new(tangent[3], tangent[4], tangent[5]).norm();
                    emit(row(rate * s, angle * s));
                }
                id += 1;
            }
        }
    }

    /// Torque rows: tau_k linearised in lambda_k, lambda_{k-1}, lambda_{k-2}
    /// through q = qbar + g dlambda, by forward differences of inverse dynamics.
    fn torque_rows(&self, it: &Iterate, grads: &[Joints], out: &mut Vec<BandRow>) {
        out.clear();
        let o = self.o;
        if !o.limits.torque {
            return;
        }
        let t = self.period;
        let qs = &it.qs;
        let k_total = qs.len() - 1;
        let env = *o.arm.torque_envelope();
        let q_ext = |j: isize, delta: Option<(usize, f64)>| -> Joints {
            let idx = j.clamp(0, k_total as isize) as usize;
            match delta {
                Some((d_idx, d)) if d_idx == idx => qs[idx] + grads[idx] * d,
                _ => qs[idx],
            }
        };
        let state = |k: usize, delta: Option<(usize, f64)>| -> (Joints, Joints) {
            let h: History = [q_ext(k as isize - 1, delta), q_ext(k as isize - 2, delta), q_ext(k as isize - 3, delta)];
            let q = q_ext(k as isize, delta);
            let d = Differences::from_history(&q, &h[0], &h[1], &h[2], t);
            (d.velocity, o.arm.inverse_dynamics(&q, &d.velocity, &d.acceleration, &o.limits.payload))
        };
        let eps = 1e-7;
        for k in 1..=(k_total + REST_TAIL) {
            let (qd, tau) = state(k, None);
            // Free set points k-2 ..= k: (index, dtau/dx, dqd/dx).
            let first = (k as isize - 2).max(1) as usize;
            let last = k.min(k_total - 1);
            if first > last {
                continue;
            }
            let mut dtau = [(Joints::zeros(), Joints::zeros()); 3];
            for j in first..=last {
                let (qd2, tau2) = state(k, Some((j, eps)));
                dtau[j - first] = ((tau2 - tau) / eps, (qd2 - qd) / eps);
            }
            for i in 0..6 {
                let p = env.peak[i];
                let s = env.stall[i] / env.no_load_speed[i];
                // tau <= peak; tau + s qd <= stall; -tau <= peak; -tau - s qd <= stall (normalised by peak).
                for (sign, c_v, cap) in
                    [(1.0, 0.0, p), (1.0, s, env.stall[i]), (-1.0, 0.0, p), (-1.0, -s, env.stall[i])]
                {
                    let value = sign * tau[i] + c_v * qd[i];
                    let mut a = [0.0; 4];
                    for j in first..=last {
                        let (dt, dq) = &dtau[j - first];
                        a[j - first] = (sign * dt[i] + c_v * dq[i]) / p;
                    }
                    // (value + a . delta - cap) / p <= t.
                    out.push(BandRow { col: first - 1, len: last - first + 1, a, t_coef: -1.0, b: (cap - value) / p });
                }
            }
        }
    }

    /// One SLP solve at fixed K from `start`. Returns the best iterate found.
    fn solve_k(&mut self, start: Iterate, source: Source) -> Iterate {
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
                grads[k] = self.slope(it.lambdas[k]);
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

    /// A time-optimal parametrisation of the path under the velocity and
    /// acceleration bounds alone (and the hand speed limits), in continuous
    /// time: the phase-plane method of Bobrow, Dubowsky and Gibson (IJRR 4(3),
    /// 1985) and Shin and McKay (IEEE TAC 30(6), 1985) on a grid of lambda,
    /// with u = dlambda/dt squared: the largest u the bounds allow at each
    /// lambda, a forward pass at the largest acceleration and a backward pass
    /// at the largest deceleration. Jerk is left out, so the motion is a
    /// little faster than any feasible one; its shape (slow where the joints
    /// move fast per unit lambda) and duration seed the search. Returns the
    /// grid's lambda values and arrival times.
    fn phase_plane_seed(&self) -> (Vec<f64>, Vec<f64>) {
        const GRID: usize = 256;
        let o = self.o;
        let b = &o.limits.smoothness;
        let h = 1.0 / GRID as f64;
        let lambdas: Vec<f64> = (0..=GRID).map(|g| g as f64 * h).collect();
        let slopes: Vec<Joints> = lambdas.iter().map(|&l| self.slope(l)).collect();
        // Curvature d2q/dlambda2 by differences of the slopes.
        let curv: Vec<Joints> = (0..=GRID)
            .map(|g| {
                let (a, c) = (g.saturating_sub(1), (g + 1).min(GRID));
                (slopes[c] - slopes[a]) / ((c - a) as f64 * h)
            })
            .collect();
        // At (g, u), joint i allows s'' in [-w_i - beta_i u, w_i - beta_i u] with
        // w_i = AB_i / |q'_i| and beta_i = q''_i / q'_i (from |q' s'' + q'' u| <= AB).
        let weights: Vec<([f64; 6], [f64; 6], [bool; 6])> = (0..=GRID)
            .map(|g| {
                let (mut w, mut beta, mut moving) = ([0.0; 6], [0.0; 6], [false; 6]);
                for i in 0..6 {
                    let d1 = slopes[g][i];
                    if d1.abs() > 1e-12 {
                        w[i] = b.acceleration[i] / d1.abs();
                        beta[i] = curv[g][i] / d1;
                        moving[i] = true;
                    }
                }
                (w, beta, moving)
            })
            .collect();
        let interval = |g: usize, u: f64| -> (f64, f64) {
            let (w, beta, moving) = &weights[g];
            let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
            for i in 0..6 {
                if moving[i] {
                    lo = lo.max(-w[i] - beta[i] * u);
                    hi = hi.min(w[i] - beta[i] * u);
                }
            }
            (lo, hi)
        };
        let len = o.line.length();
        let mut u_max = vec![0.0; GRID + 1];
        for g in 0..=GRID {
            let (w, beta, moving) = &weights[g];
            let mut u = 1e12f64;
            for i in 0..6 {
                if moving[i] {
                    u = u.min((b.velocity[i] / slopes[g][i]).powi(2));
                } else if curv[g][i].abs() > 1e-12 {
                    // No first-order motion: |q'' u| <= AB.
                    u = u.min(b.acceleration[i] / curv[g][i].abs());
                }
                // The interval is empty beyond -w_i - beta_i u = w_j - beta_j u.
                for j in 0..6 {
                    if moving[i] && moving[j] && beta[i] < beta[j] {
                        u = u.min((w[i] + w[j]) / (beta[j] - beta[i]));
                    }
                }
            }
            if let Some(v) = o.limits.hand_speed {
                if len > 0.0 {
                    u = u.min((v / len).powi(2));
                }
            }
            if let Some(wl) = o.limits.hand_angular_speed {
                let t = o.line.tangent(lambdas[g]);
                let rate = nalgebra::Vector3::new(t[3], t[4], t[5]).norm();
                if rate > 0.0 {
                    u = u.min((wl / rate).powi(2));
                }
            }
            u_max[g] = u;
        }
        let mut u = vec![0.0; GRID + 1];
        for g in 0..GRID {
            let (_, hi) = interval(g, u[g]);
            u[g + 1] = (u[g] + 2.0 * h * hi.max(0.0)).min(u_max[g + 1]);
        }
        u[GRID] = 0.0;
        for g in (0..GRID).rev() {
            let (lo, _) = interval(g + 1, u[g + 1]);
            u[g] = u[g].min(u[g + 1] - 2.0 * h * lo.min(0.0));
        }
        let mut times = vec![0.0; GRID + 1];
        for g in 0..GRID {
            let speed = u[g].max(0.0).sqrt() + u[g + 1].max(0.0).sqrt();
            let dt = if speed > 0.0 { 2.0 * h / speed } else { f64::INFINITY };
            times[g + 1] = times[g] + dt;
        }
        (lambdas, times)
    }

    /// SLP at one K from a starting lambda sequence of that K, recorded in the statistics.
    fn try_start(&mut self, start: Vec<f64>) -> Option<Iterate> {
        let k_total = start.len() - 1;
        let start = self.evaluate(start, Source::Table)?;
        let it = self.solve_k(start, Source::Table);
        self.stats.tried.push((k_total, it.feasible));
        Some(it)
    }

    /// SLP at one K from a profile resampled to K.
    fn try_k(&mut self, profile: &[f64], k_total: usize) -> Option<Iterate> {
        self.try_start(resample(profile, k_total))
    }

    /// The smallest feasible K near the length of `first` (within `max_k`),
    /// each trial starting from the best profile so far: down while
    /// feasible, or up (by 1, then doubling steps and a bisection) while
    /// infeasible.
    fn search_k(&mut self, first: Vec<f64>, max_k: usize) -> Option<Iterate> {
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

    /// The minimum-time plan. `estimate` is an estimate of K (periods, at
    /// the segment's period); no K above `max_periods` is tried.
    ///
    /// Coarse to fine: the problem is first solved at period 2^L T (about
    /// [`COARSE_PERIODS`] periods), where the LPs are small and the quintic
    /// seed's poor first linearisation is cheap to correct; each finer level
    /// starts from the coarser profile (same shape in time) and its duration,
    /// so that its first trial is nearly feasible and close to the optimal K.
    pub(crate) fn plan(&mut self, estimate: f64, max_periods: usize) -> Option<(Vec<f64>, Vec<Joints>)> {
        let t_final = self.o.period;
        // The phase-plane seed (velocity and acceleration bounds only) gives the
        // shape and a duration; the quintic and the S-curve estimate stand in
        // where it has none.
        let (grid, times) = self.phase_plane_seed();
        let seed_duration = *times.last().expect("grid");
        let seeded = seed_duration.is_finite() && seed_duration > 0.0;
        // The seed's lambda at time t (piecewise linear between its grid points).
        let seed_at = |t: f64| -> f64 {
            let g = times.partition_point(|&x| x <= t).clamp(1, grid.len() - 1);
            let f = ((t - times[g - 1]) / (times[g] - times[g - 1])).clamp(0.0, 1.0);
            grid[g - 1] + f * (grid[g] - grid[g - 1])
        };
        let estimate = if seeded { seed_duration / t_final } else { estimate };
        let mut levels = 0u32;
        while levels < 8
            && estimate / f64::from(2u32 << levels) >= COARSE_PERIODS as f64
            && std::env::var("ARMDUET_NO_LEVELS").is_err()
        {
            levels += 1;
        }
        let mut profile: Vec<f64> = Vec::new();
        let mut duration = estimate * t_final;
        let mut best = None;
        for level in (0..=levels).rev() {
            let factor = f64::from(1u32 << level);
            self.set_period(t_final * factor);
            let max_k = (max_periods / (1usize << level)).max(2);
            let first = if level == levels {
                // The coarsest level starts from the better of the seed and a
                // quintic rest-to-rest shape at the seed's duration.
                let k = ((duration / self.period).round() as usize).clamp(2, max_k);
                let quintic = quintic(k);
                if seeded {
                    let sampled: Vec<f64> = (0..=k)
                        .map(|i| if i == k { 1.0 } else { seed_at(seed_duration * i as f64 / k as f64) })
                        .collect();
                    let v_seed = self.evaluate(sampled.clone(), Source::Table).map_or(f64::INFINITY, |it| it.violation);
                    let v_quintic =
                        self.evaluate(quintic.clone(), Source::Table).map_or(f64::INFINITY, |it| it.violation);
                    if v_seed < v_quintic {
                        sampled
                    } else {
                        quintic
                    }
                } else {
                    quintic
                }
            } else {
                // A motion of K periods spans (K + 2) T (see `resample`). The first
                // trial is one period shorter than the coarser level's duration: the
                // search then needs that trial and one more whether or not it holds.
                let k = (((duration / self.period).round() as usize).saturating_sub(3)).clamp(2, max_k);
                resample(&profile, k)
            };
            let it = self.search_k(first, max_k)?;
            duration = (it.lambdas.len() + 1) as f64 * self.period;
            profile = it.lambdas.clone();
            best = Some(it);
        }
        let best = best?;
        // Exact IK at the chosen lambdas, checked exactly; where the table's
        // rounding left a bound broken, iterate on exact IK, then one more period.
        let mut lambdas = best.lambdas;
        for _ in 0..4 {
            let exact = self.evaluate(lambdas.clone(), Source::Exact)?;
            if exact.feasible {
                return Some((exact.lambdas, exact.qs));
            }
            let polished = self.solve_k(exact, Source::Exact);
            if polished.feasible {
                return Some((polished.lambdas, polished.qs));
            }
            let k_total = polished.lambdas.len() - 1;
            if k_total + 1 > max_periods {
                return None;
            }
            let it = self.try_k(&polished.lambdas, k_total + 1)?;
            lambdas = it.lambdas;
        }
        None
    }
}

/// Consecutive numerically failed LPs after which [`Planner::solve_k`] gives up on a K.
const MAX_LP_FAILURES: u32 = 2;

/// Periods of the coarsest level of [`Planner::plan`].
const COARSE_PERIODS: usize = 24;

/// A quintic rest-to-rest shape, 10 x^3 - 15 x^4 + 6 x^5: smooth at both
/// ends, so that the first linearisation starts near feasibility.
fn quintic(k_total: usize) -> Vec<f64> {
    (0..=k_total)
        .map(|k| {
            let x = k as f64 / k_total as f64;
            x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
        })
        .collect()
}

/// A profile (lambda at equal time steps, 0 to 1, at rest before and
/// after) carried over to `k_total` steps by its jerk.
///
/// With the arm at rest before k = 0 and after k = K, a sequence of K steps
/// behaves like a motion over (K + 2) periods: from rest under constant jerk
/// the finite differences give lambda_k = J k (k+1) (k+2) / 6 (J the third
/// difference), the cubic J ((t+T)^3 - T^2 (t+T)) / 6 at t = k T, which
/// starts at t = -T, and symmetrically at the end. So the third difference
/// at k, centred at (k - 1.5) T, sits at u = (k - 0.5) / (K + 2) of the
/// motion. The profile's third differences, as a function of u, are
/// interpolated at the new steps and summed three times; a smooth
/// correction (1, u, u^2 terms) then makes the new sequence end exactly at
/// lambda = 1 with zero velocity and acceleration. The jerk profile, and so
/// the motion's shape in time, is kept: the same motion at a finer period
/// (K + 2 twice as many steps at half the period) meets the same bounds,
/// and a shorter K plays it faster. Interpolating lambda itself instead
/// breaks the first and last steps, whose size the period sets.
fn resample(from: &[f64], k_total: usize) -> Vec<f64> {
    let src = from.len() - 1;
    if src == k_total {
        return from.to_vec();
    }
    let lam = |k: isize| -> f64 {
        if k <= 0 {
            0.0
        } else if k as usize >= src {
            1.0
        } else {
            from[k as usize]
        }
    };
    // Source jerk per unit normalised time^3 at u = (k - 0.5) / (K + 2), k = 1 ..= K + 2.
    let scale_src = ((src + 2) as f64).powi(3);
    let jerk_src: Vec<f64> = (1..=(src + 2) as isize)
        .map(|k| (lam(k) - 3.0 * lam(k - 1) + 3.0 * lam(k - 2) - lam(k - 3)) * scale_src)
        .collect();
    let m = k_total + 2;
    let scale_dst = 1.0 / (m as f64).powi(3);
    let mut jerk: Vec<f64> = (1..=m)
        .map(|k| {
            // Fractional source index (0-based into jerk_src) of u = (k - 0.5) / m.
            let x = ((k as f64 - 0.5) / m as f64 * (src + 2) as f64 - 0.5).clamp(0.0, (src + 1) as f64);
            let i = (x.floor() as usize).min(src);
            let f = x - i as f64;
            (jerk_src[i] * (1.0 - f) + jerk_src[i + 1] * f) * scale_dst
        })
        .collect();
    // End state (acceleration, velocity, position at k = K + 2) of a jerk sequence.
    let end = |j: &dyn Fn(usize) -> f64| -> [f64; 3] {
        let (mut a, mut v, mut l) = (0.0, 0.0, 0.0);
        for k in 0..m {
            a += j(k);
            v += a;
            l += v;
        }
        [a, v, l]
    };
    let basis = |b: usize, k: usize| -> f64 {
        let u = (k as f64 + 0.5) / m as f64;
        match b {
            0 => 1.0,
            1 => 2.0 * u - 1.0,
            _ => 6.0 * u * u - 6.0 * u + 1.0,
        }
    };
    let have = end(&|k| jerk[k]);
    let columns = [end(&|k| basis(0, k)), end(&|k| basis(1, k)), end(&|k| basis(2, k))];
    let a = nalgebra::Matrix3::from_fn(|r, c| columns[c][r]);
    let want = nalgebra::Vector3::new(-have[0], -have[1], 1.0 - have[2]);
    if let Some(c) = a.lu().solve(&want) {
        for (k, j) in jerk.iter_mut().enumerate() {
            *j += c[0] * basis(0, k) + c[1] * basis(1, k) + c[2] * basis(2, k);
        }
    }
    let mut out = Vec::with_capacity(k_total + 1);
    let (mut acc, mut vel, mut pos) = (0.0, 0.0, 0.0);
    out.push(0.0);
    for j in jerk.iter().take(k_total) {
        acc += j;
        vel += acc;
        pos += vel;
        out.push(pos);
    }
    out[k_total] = 1.0;
    for k in 1..=k_total {
        out[k] = out[k].clamp(out[k - 1], 1.0);
    }
    out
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
