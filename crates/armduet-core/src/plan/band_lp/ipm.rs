//! Mehrotra's predictor-corrector iteration of [`BandLp::solve`], with
//! three passes over the rows per iteration.
//!
//! The textbook order (Nocedal and Wright, Algorithm 14.3) passes over the
//! rows six times an iteration: residuals and normal matrix, predictor
//! right-hand side, predictor directions, corrector right-hand side,
//! corrector directions, the step. Here the predictor's right-hand side is
//! summed with the normal matrix (its complementarity target s y is known
//! there), the corrector's is the predictor's plus
//! `sum_i G_i^T (ds_i dy_i - sigma mu) / s_i`, whose two sums come from the
//! pass that forms the affine directions and from the first pass, and the
//! step is applied at the start of the next iteration's first pass. The
//! iterates are those of the textbook order up to rounding.

// `!(x > 0.0)` is meant: it also catches NaN. Index loops mirror the
// algebra (rows and their four consecutive columns).
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use super::cholesky::{factor_band, solve_band, solve_band_2};
use super::ipm_state::{dot, dot4, four, four_mut, ratio, resize};
use super::{least_t_at, BandLp, BandOutcome};

/// Relative accuracy of a solution: primal residuals against the largest
/// right-hand side, dual residuals against the largest term that cancels in
/// them, the duality gap against |t|. The planner only needs the step
/// direction; 1e-8 is far below the 1e-7 margin it keeps from each bound.
const TOLERANCE: f64 = 1e-8;

/// The most interior-point iterations of one solve.
const MAX_ITERATIONS: usize = 80;

/// The slack of the tightest row with t at the start (t is set that far
/// above the start's largest row excess). The rows of the planner are
/// normalised (bound 1): a slack of 1, as before, put the start's t a whole
/// bound above the optimum and took two to three iterations to come down;
/// 0.05 saves 12-18 % of the iterations on the thesis line (68 -> 56 at
/// 10 ms, 47 -> 40 at 20 ms, 35 -> 31 at 30 ms, the same plans' K) and
/// 0.01-0.05 all give about the same.
const START_SLACK: f64 = 0.05;

/// Slacks at the start are floored at this (relative to a box's width for
/// the boxes) so that the iterates are interior; the residual carries the
/// difference (an infeasible start).
const FLOOR: f64 = 1e-4;

impl BandLp {
    /// Solves; on success the point is in `self.x`, `self.t`. `x0` (length n,
    /// inside the boxes) is the starting x.
    pub(crate) fn solve(&mut self, x0: &[f64]) -> BandOutcome {
        let n = self.n;
        let np = n + 3;
        let m = self.rows.len();
        let w = &mut self.work;
        resize(&mut w.rows, m);
        resize(&mut w.boxes, n);
        for v in [&mut w.border, &mut w.u, &mut w.rd, &mut w.rhs, &mut w.g_inv, &mut w.g_p, &mut w.dx] {
            resize(v, np);
        }
        resize(&mut w.band, np);
        resize(&mut self.x, np);
        self.x[..n].copy_from_slice(&x0[..n]);
        let rows = &self.rows;
        // Rows of at most two columns without t take a shorter path in the
        // row passes: the terms it leaves out are products with a zero
        // coefficient (+-0, which change no sum), so the iterates are the same.
        w.pair.clear();
        w.pair.extend(rows.iter().map(|r| r.t_coef == 0.0 && r.a[2] == 0.0 && r.a[3] == 0.0));
        let pair = &w.pair;
        let (lo, hi) = (&self.lo[..n], &self.hi[..n]);
        let x = &mut self.x;
        // Start: x0, t high enough that every row with t has slack >= START_SLACK.
        let mut t = self.t_lo + START_SLACK;
        for r in rows {
            if r.t_coef < 0.0 {
                t = t.max((dot4(&r.a, four(x, r.col)) - r.b + START_SLACK) / -r.t_coef);
            }
        }
        for (r, st) in rows.iter().zip(w.rows.iter_mut()) {
            st.s = (r.b - dot4(&r.a, four(x, r.col)) - r.t_coef * t).max(FLOOR);
            st.y = 1.0 / st.s.max(1.0);
        }
        for j in 0..n {
            let width = (hi[j] - lo[j]).max(FLOOR);
            let b = &mut w.boxes[j];
            b.sl = (x[j] - lo[j]).max(FLOOR * width);
            b.su = (hi[j] - x[j]).max(FLOOR * width);
            b.zl = 1.0 / width;
            b.zu = 1.0 / width;
        }
        let mut st = (t - self.t_lo).max(FLOOR);
        let mut zt = 1.0;
        let total = (m + 2 * n + 1) as f64;
        let scale_b = rows.iter().map(|r| r.b.abs()).fold(1.0, f64::max);
        // The step of the previous iteration, applied to the rows and boxes in the first pass.
        let (mut ap, mut ad) = (0.0, 0.0);
        for iteration in 0..MAX_ITERATIONS {
            // Boxes: the step, residuals, complementarity, the band's diagonal,
            // and their terms of r_d, the predictor's right-hand side and sum G^T / s.
            let rpt = -t + st + self.t_lo;
            let mut gap = st * zt;
            let mut primal_inf = rpt.abs();
            let mut dual_scale = 1.0f64;
            for j in 0..n {
                let b = &mut w.boxes[j];
                x[j] += ap * w.dx[j];
                b.sl += ap * b.dsl;
                b.su += ap * b.dsu;
                b.zl += ad * b.dzl;
                b.zu += ad * b.dzu;
                let (sl, zl, su, zu) = (b.sl, b.zl, b.su, b.zu);
                let (inv_sl, inv_su) = (1.0 / sl, 1.0 / su);
                (b.inv_sl, b.inv_su, b.inv_zl, b.inv_zu) = (inv_sl, inv_su, 1.0 / zl, 1.0 / zu);
                b.rpl = -x[j] + sl + lo[j];
                b.rpu = x[j] + su - hi[j];
                primal_inf = primal_inf.max(b.rpl.abs()).max(b.rpu.abs());
                gap += sl * zl + su * zu;
                dual_scale = dual_scale.max(zl).max(zu);
                w.rd[j] = -zl + zu;
                w.band[j] = [zl * inv_sl + zu * inv_su, 0.0, 0.0, 0.0];
                w.border[j] = 0.0;
                // Lower box: G = -e_j, r_c = s z; upper: +e_j.
                w.rhs[j] = -(sl * zl - zl * b.rpl) * inv_sl + (su * zu - zu * b.rpu) * inv_su;
                w.g_inv[j] = -inv_sl + inv_su;
            }
            for j in n..np {
                (w.rd[j], w.band[j], w.border[j], w.rhs[j], w.g_inv[j]) = (0.0, [0.0; 4], 0.0, 0.0, 0.0);
            }
            if let Some(threshold) = self.witness_below {
                let witness = least_t_at(rows, lo, hi, self.t_lo, x);
                if witness < threshold {
                    self.t = witness;
                    return BandOutcome::Witness { iterations: iteration };
                }
            }
            // Rows: the step, residuals, complementarity, the normal matrix
            // N = G^T W G, r_d, the predictor's right-hand side sum G_i^T v_i with
            // v_i = (s_i y_i - y_i r_p,i) / s_i, and sum G^T / s.
            let mut rdt = 1.0 - zt;
            let mut ntt = zt / st;
            let mut rhs_t = 0.0;
            let mut g_inv_t = -1.0 / st;
            for (i, (r, rs)) in rows.iter().zip(w.rows.iter_mut()).enumerate() {
                let (c, a, tc) = (r.col, &r.a, r.t_coef);
                rs.s += ap * rs.ds;
                rs.y += ad * rs.dy;
                let (s, y) = (rs.s, rs.y);
                let rp = dot4(a, four(x, c)) + tc * t + s - r.b;
                rs.rp = rp;
                primal_inf = primal_inf.max(rp.abs());
                gap += s * y;
                let inv = 1.0 / s;
                rs.inv_s = inv;
                rs.inv_y = 1.0 / y;
                let wi = y * inv;
                let v = (s * y - y * rp) * inv;
                if pair[i] {
                    // Two columns, no t (the monotonicity rows): the terms of
                    // the general branch that are not zeros, in its order.
                    let rd = four_mut(&mut w.rd, c);
                    let (t0, t1) = (y * a[0], y * a[1]);
                    rd[0] += t0;
                    rd[1] += t1;
                    dual_scale = dual_scale.max(t0.abs()).max(t1.abs());
                    let rhs = four_mut(&mut w.rhs, c);
                    rhs[0] += a[0] * v;
                    rhs[1] += a[1] * v;
                    let g_inv = four_mut(&mut w.g_inv, c);
                    g_inv[0] += a[0] * inv;
                    g_inv[1] += a[1] * inv;
                    let band: &mut [[f64; 4]; 2] = (&mut w.band[c..c + 2]).try_into().expect("two columns");
                    let (wa0, wa1) = (wi * a[0], wi * a[1]);
                    band[0][0] += wa0 * a[0];
                    band[1][0] += wa1 * a[1];
                    band[1][1] += wa1 * a[0];
                    continue;
                }
                let rd = four_mut(&mut w.rd, c);
                let border = four_mut(&mut w.border, c);
                let rhs = four_mut(&mut w.rhs, c);
                let g_inv = four_mut(&mut w.g_inv, c);
                for p in 0..4 {
                    let term = y * a[p];
                    rd[p] += term;
                    dual_scale = dual_scale.max(term.abs());
                    border[p] += wi * a[p] * tc;
                    rhs[p] += a[p] * v;
                    g_inv[p] += a[p] * inv;
                }
                let band: &mut [[f64; 4]; 4] = (&mut w.band[c..c + 4]).try_into().expect("four columns");
                let wa = [wi * a[0], wi * a[1], wi * a[2], wi * a[3]];
                band[0][0] += wa[0] * a[0];
                band[1][0] += wa[1] * a[1];
                band[1][1] += wa[1] * a[0];
                band[2][0] += wa[2] * a[2];
                band[2][1] += wa[2] * a[1];
                band[2][2] += wa[2] * a[0];
                band[3][0] += wa[3] * a[3];
                band[3][1] += wa[3] * a[2];
                band[3][2] += wa[3] * a[1];
                band[3][3] += wa[3] * a[0];
                rdt += y * tc;
                ntt += wi * tc * tc;
                rhs_t += tc * v;
                g_inv_t += tc * inv;
            }
            // rhs = -r_d + sum G^T v; the dual infeasibility on the way.
            let mut dual_inf = rdt.abs();
            for j in 0..n {
                dual_inf = dual_inf.max(w.rd[j].abs());
                w.rhs[j] -= w.rd[j];
            }
            rhs_t += -rdt - (st * zt - zt * rpt) / st;
            let mu = gap / total;
            if primal_inf <= TOLERANCE * scale_b
                && dual_inf <= TOLERANCE * dual_scale
                && (gap <= TOLERANCE * (1.0 + t.abs()) || mu <= 1e-15 * (1.0 + t.abs()))
            {
                self.t = t;
                return BandOutcome::Optimal { iterations: iteration };
            }
            if !factor_band(&mut w.band[..n]) {
                return BandOutcome::Failed("band Cholesky broke down");
            }
            // u = N_xx^-1 border and the predictor's N_xx^-1 rhs in one sweep.
            w.u[..n].copy_from_slice(&w.border[..n]);
            w.dx[..n].copy_from_slice(&w.rhs[..n]);
            solve_band_2(&w.band[..n], &mut w.u[..n], &mut w.dx[..n]);
            let schur = ntt - dot(&w.border[..n], &w.u[..n]);
            if !(schur > 0.0) {
                return BandOutcome::Failed("Schur complement not positive");
            }
            // Schur: dt = (rhs_t - c . B^-1 rhs_x) / (d - c . u); dx = B^-1 rhs_x - u dt.
            let dt = (rhs_t - dot(&w.border[..n], &w.dx[..n])) / schur;
            for j in 0..n {
                w.dx[j] -= w.u[j] * dt;
            }
            // Predictor (affine) directions: ds = -r_p - G dz, dy = -(s y + y ds) / s;
            // their step limits, the sums of the affine complementarity, and
            // sum G^T (ds dy / s) for the corrector's right-hand side.
            let (mut rp_aff, mut rd_aff) = (1.0f64, 1.0f64);
            let (mut s_dy, mut ds_y, mut ds_dy) = (0.0, 0.0, 0.0);
            let mut g_p_t = 0.0;
            for j in n..np {
                w.g_p[j] = 0.0;
            }
            for j in 0..n {
                let b = &mut w.boxes[j];
                let dsl = -b.rpl + w.dx[j];
                let dzl = -(b.sl * b.zl + b.zl * dsl) * b.inv_sl;
                let dsu = -b.rpu - w.dx[j];
                let dzu = -(b.su * b.zu + b.zu * dsu) * b.inv_su;
                rp_aff = ratio(ratio(rp_aff, b.inv_sl, dsl), b.inv_su, dsu);
                rd_aff = ratio(ratio(rd_aff, b.inv_zl, dzl), b.inv_zu, dzu);
                s_dy += b.sl * dzl + b.su * dzu;
                ds_y += dsl * b.zl + dsu * b.zu;
                ds_dy += dsl * dzl + dsu * dzu;
                (b.pl, b.pu) = (dsl * dzl, dsu * dzu);
                w.g_p[j] = -b.pl * b.inv_sl + b.pu * b.inv_su;
            }
            for (i, (r, rs)) in rows.iter().zip(w.rows.iter_mut()).enumerate() {
                let (s, y) = (rs.s, rs.y);
                let ds = if pair[i] {
                    -rs.rp - (r.a[0] * w.dx[r.col] + r.a[1] * w.dx[r.col + 1])
                } else {
                    -rs.rp - dot4(&r.a, four(&w.dx, r.col)) - r.t_coef * dt
                };
                let dy = -(s * y + y * ds) * rs.inv_s;
                rp_aff = ratio(rp_aff, rs.inv_s, ds);
                rd_aff = ratio(rd_aff, rs.inv_y, dy);
                s_dy += s * dy;
                ds_y += ds * y;
                ds_dy += ds * dy;
                let p = ds * dy;
                rs.p = p;
                let pv = p * rs.inv_s;
                if pair[i] {
                    w.g_p[r.col] += r.a[0] * pv;
                    w.g_p[r.col + 1] += r.a[1] * pv;
                    continue;
                }
                let g_p = four_mut(&mut w.g_p, r.col);
                for q in 0..4 {
                    g_p[q] += r.a[q] * pv;
                }
                g_p_t += r.t_coef * pv;
            }
            let dst_aff = -rpt + dt;
            let dzt_aff = -(st * zt + zt * dst_aff) / st;
            rp_aff = ratio(rp_aff, 1.0 / st, dst_aff);
            rd_aff = ratio(rd_aff, 1.0 / zt, dzt_aff);
            let (ap_aff, ad_aff) = (1.0 / rp_aff, 1.0 / rd_aff);
            s_dy += st * dzt_aff;
            ds_y += dst_aff * zt;
            ds_dy += dst_aff * dzt_aff;
            let pt = dst_aff * dzt_aff;
            g_p_t -= pt / st;
            // Mehrotra's centering from the affine step's complementarity.
            let mu_aff = (gap + ap_aff * ds_y + ad_aff * s_dy + ap_aff * ad_aff * ds_dy) / total;
            let sigma_mu = (mu_aff / mu).clamp(0.0, 1.0).powi(3) * mu;
            // Corrector: r_c = s y + ds_aff dy_aff - sigma mu, so its right-hand
            // side is the predictor's plus sum G^T (ds dy - sigma mu) / s.
            for j in 0..n {
                w.dx[j] = w.rhs[j] + w.g_p[j] - sigma_mu * w.g_inv[j];
            }
            let rhs_t = rhs_t + g_p_t - sigma_mu * g_inv_t;
            solve_band(&w.band[..n], &mut w.dx[..n]);
            let dt = (rhs_t - dot(&w.border[..n], &w.dx[..n])) / schur;
            for j in 0..n {
                w.dx[j] -= w.u[j] * dt;
            }
            let (mut rp_c, mut rd_c) = (1.0f64, 1.0f64);
            for j in 0..n {
                let b = &mut w.boxes[j];
                let dsl = -b.rpl + w.dx[j];
                let dzl = -(b.sl * b.zl + b.pl - sigma_mu + b.zl * dsl) * b.inv_sl;
                let dsu = -b.rpu - w.dx[j];
                let dzu = -(b.su * b.zu + b.pu - sigma_mu + b.zu * dsu) * b.inv_su;
                rp_c = ratio(ratio(rp_c, b.inv_sl, dsl), b.inv_su, dsu);
                rd_c = ratio(ratio(rd_c, b.inv_zl, dzl), b.inv_zu, dzu);
                (b.dsl, b.dzl, b.dsu, b.dzu) = (dsl, dzl, dsu, dzu);
            }
            for (i, (r, rs)) in rows.iter().zip(w.rows.iter_mut()).enumerate() {
                let ds = if pair[i] {
                    -rs.rp - (r.a[0] * w.dx[r.col] + r.a[1] * w.dx[r.col + 1])
                } else {
                    -rs.rp - dot4(&r.a, four(&w.dx, r.col)) - r.t_coef * dt
                };
                let dy = -(rs.s * rs.y + rs.p - sigma_mu + rs.y * ds) * rs.inv_s;
                rp_c = ratio(rp_c, rs.inv_s, ds);
                rd_c = ratio(rd_c, rs.inv_y, dy);
                (rs.ds, rs.dy) = (ds, dy);
            }
            let dst = -rpt + dt;
            let dzt = -(st * zt + pt - sigma_mu + zt * dst) / st;
            rp_c = ratio(rp_c, 1.0 / st, dst);
            rd_c = ratio(rd_c, 1.0 / zt, dzt);
            // Step to 99.5 % of the boundary; x, the boxes and the rows take it
            // at the start of the next iteration.
            (ap, ad) = ((0.995 / rp_c).min(1.0), (0.995 / rd_c).min(1.0));
            t += ap * dt;
            st += ap * dst;
            zt += ad * dzt;
            if !t.is_finite() {
                return BandOutcome::Failed("non-finite iterate");
            }
        }
        self.t = t;
        BandOutcome::Failed("no convergence within the iteration limit")
    }
}
