//! The optimal planner's bounds on a lambda sequence: the true violation
//! of every bound, and the linearised rows of the LP (finite differences,
//! torques, hand speeds) in the banded form of `band_lp`.

// Index loops over set points read as the thesis's k; iterators would hide the stencils.
#![allow(clippy::needless_range_loop)]

use super::*;

impl<'p, 'a, A: Arm + ?Sized> Planner<'p, 'a, A> {
    /// Largest normalised violation max(|x| / bound) - 1 over every bound of
    /// the sequence (with rest before and after), and whether every bound
    /// holds within the acceptance bounds.
    pub(super) fn violation(&self, qs: &[Joints], lambdas: &[f64], source: Source) -> (f64, bool) {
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

    /// Every row of the LP at `it`, in a fixed order (its index is the row's
    /// id at this K): `select(id, v)` sees the row's normalised value v
    /// (the row is v + a . delta <= 1 + t) and decides whether `emit` gets it
    /// with its coefficients (linearised with the slopes `grads`; none are
    /// computed for rows not selected).
    pub(super) fn visit_rows(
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
    pub(super) fn torque_rows(&self, it: &Iterate, grads: &[Joints], out: &mut Vec<BandRow>) {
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
}
