//! The linear programs of the optimal planner, solved in time linear in the
//! number of set points.
//!
//! Problem: minimise t over x in R^n and t, subject to rows
//! `sum_i a_i x[col + i] + tau t <= b` that each touch at most four
//! consecutive x (a finite difference of eqs. 3.5-3.7 involves four
//! consecutive set points) and optionally t, box bounds lo <= x <= hi and
//! t >= t_lo.
//!
//! Method: Mehrotra's predictor-corrector primal-dual interior point method
//! (S. Mehrotra, "On the implementation of a primal-dual interior point
//! method", SIAM J. Optim. 2(4), 1992; J. Nocedal and S. Wright, *Numerical
//! Optimization*, 2nd ed., Algorithm 14.3). Its normal equations
//! G^T W G dz = r are, in x, a band matrix of half-bandwidth 3 (two x in one
//! row are at most three apart), bordered by the dense t column. A band
//! Cholesky factorisation and a Schur complement on t solve them in O(n),
//! so one iteration costs O(rows + n), against a general sparse solver's
//! setup and fill-in.

// `!(x > 0.0)` is meant: it also catches NaN. Index loops mirror the
// algebra (rows and their four consecutive columns).
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

mod cholesky;

use cholesky::{factor_band, solve_band};

/// One inequality row: `sum_{i < len} a[i] x[col + i] + t_coef t <= b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BandRow {
    /// Index of the first x the row touches.
    pub(crate) col: usize,
    /// Number of consecutive x it touches (1 to 4).
    pub(crate) len: usize,
    /// Their coefficients.
    pub(crate) a: [f64; 4],
    /// Coefficient of t (0 or -1 in the planner).
    pub(crate) t_coef: f64,
    /// Right-hand side.
    pub(crate) b: f64,
}

impl BandRow {
    /// a . x + t_coef t.
    #[cfg(test)]
    pub(crate) fn value(&self, x: &[f64], t: f64) -> f64 {
        let mut v = self.t_coef * t;
        for i in 0..self.len {
            v += self.a[i] * x[self.col + i];
        }
        v
    }
}

/// What the solver returns.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum BandOutcome {
    /// An optimal point (to the tolerances) and its t.
    Optimal {
        /// Interior-point iterations used.
        iterations: usize,
    },
    /// A point (in `x`) whose t, computed from the rows themselves, is below
    /// [`BandLp::witness_below`]: an upper bound on the minimum, found
    /// before convergence.
    Witness {
        /// Interior-point iterations used.
        iterations: usize,
    },
    /// No convergence within the iteration limit, or a numerical breakdown.
    Failed(&'static str),
}

/// Reusable storage of the solver (one allocation per size).
#[derive(Debug, Default)]
pub(crate) struct BandLp {
    /// Number of x.
    pub(crate) n: usize,
    /// Inequality rows (coefficients past `len` must be zero).
    pub(crate) rows: Vec<BandRow>,
    /// Lower bounds of x.
    pub(crate) lo: Vec<f64>,
    /// Upper bounds of x.
    pub(crate) hi: Vec<f64>,
    /// Lower bound of t.
    pub(crate) t_lo: f64,
    /// The solution x after [`BandLp::solve`] (n entries, then three zeros).
    pub(crate) x: Vec<f64>,
    /// The solution t after [`BandLp::solve`].
    pub(crate) t: f64,
    /// Stop as soon as an iterate is a point of the problem (every row and
    /// box met, not just to the tolerances) whose least t is below this:
    /// for callers that only ask whether the minimum is below a threshold.
    /// `None` (the default, and after [`BandLp::reset`]): solve to optimality.
    pub(crate) witness_below: Option<f64>,
    work: Work,
}

/// Iterates and directions.
#[derive(Debug, Default)]
struct Work {
    // Rows: slack, dual, 1 / slack, primal residual, directions.
    s: Vec<f64>,
    y: Vec<f64>,
    inv_s: Vec<f64>,
    rp: Vec<f64>,
    ds: Vec<f64>,
    dy: Vec<f64>,
    // Boxes (lower, upper) per x: slacks, duals, residuals, directions.
    sl: Vec<f64>,
    zl: Vec<f64>,
    su: Vec<f64>,
    zu: Vec<f64>,
    rpl: Vec<f64>,
    rpu: Vec<f64>,
    dsl: Vec<f64>,
    dzl: Vec<f64>,
    dsu: Vec<f64>,
    dzu: Vec<f64>,
    // Normal equations: band (N[j][j-k] at band[j][k]), border N[j][t]; padded by three.
    band: Vec<[f64; 4]>,
    border: Vec<f64>,
    u: Vec<f64>,
    rhs: Vec<f64>,
    dx: Vec<f64>,
    rd: Vec<f64>,
}

fn resize(v: &mut Vec<f64>, n: usize) {
    v.clear();
    v.resize(n, 0.0);
}

/// Relative accuracy of a solution: primal residuals against the largest
/// right-hand side, dual residuals against the largest term that cancels in
/// them, the duality gap against |t|. The planner only needs the step
/// direction; 1e-8 is far below the 1e-7 margin it keeps from each bound.
const TOLERANCE: f64 = 1e-8;

/// The most interior-point iterations of one solve.
const MAX_ITERATIONS: usize = 80;

#[inline]
fn dot4(a: &[f64; 4], x: &[f64], c: usize) -> f64 {
    a[0] * x[c] + a[1] * x[c + 1] + a[2] * x[c + 2] + a[3] * x[c + 3]
}

/// Step limit: the largest alpha with v + alpha dv >= 0 (or `alpha`); the
/// division only where the limit binds.
#[inline]
fn limit(alpha: f64, v: f64, dv: f64) -> f64 {
    if v + alpha * dv < 0.0 {
        -v / dv
    } else {
        alpha
    }
}

impl BandLp {
    /// Starts a problem with `n` variables, no rows, boxes to be filled in.
    pub(crate) fn reset(&mut self, n: usize, t_lo: f64) {
        self.n = n;
        self.rows.clear();
        resize(&mut self.lo, n);
        resize(&mut self.hi, n);
        self.t_lo = t_lo;
        self.witness_below = None;
    }

    /// Solves; on success the point is in `self.x`, `self.t`. `x0` (length n,
    /// inside the boxes) is the starting x.
    pub(crate) fn solve(&mut self, x0: &[f64]) -> BandOutcome {
        let n = self.n;
        let np = n + 3;
        let m = self.rows.len();
        let w = &mut self.work;
        for v in [&mut w.s, &mut w.y, &mut w.inv_s, &mut w.rp, &mut w.ds, &mut w.dy] {
            resize(v, m);
        }
        for v in [
            &mut w.sl, &mut w.zl, &mut w.su, &mut w.zu, &mut w.rpl, &mut w.rpu, &mut w.dsl, &mut w.dzl, &mut w.dsu,
            &mut w.dzu,
        ] {
            resize(v, n);
        }
        for v in [&mut w.border, &mut w.u, &mut w.rhs, &mut w.dx, &mut w.rd] {
            resize(v, np);
        }
        w.band.clear();
        w.band.resize(np, [0.0; 4]);
        resize(&mut self.x, np);
        self.x[..n].copy_from_slice(&x0[..n]);
        let rows = &self.rows;
        let (lo, hi) = (&self.lo, &self.hi);
        let x = &mut self.x;
        // Start: x0, t high enough that every row with t has slack >= 1.
        let mut t = self.t_lo + 1.0;
        for r in rows {
            if r.t_coef < 0.0 {
                t = t.max((dot4(&r.a, x, r.col) - r.b + 1.0) / -r.t_coef);
            }
        }
        // Slacks at the start, floored so that the iterates are interior
        // (the residual then carries the difference: an infeasible start).
        const FLOOR: f64 = 1e-4;
        for (i, r) in rows.iter().enumerate() {
            w.s[i] = (r.b - dot4(&r.a, x, r.col) - r.t_coef * t).max(FLOOR);
            w.y[i] = 1.0 / w.s[i].max(1.0);
        }
        for j in 0..n {
            let width = (hi[j] - lo[j]).max(FLOOR);
            w.sl[j] = (x[j] - lo[j]).max(FLOOR * width);
            w.su[j] = (hi[j] - x[j]).max(FLOOR * width);
            w.zl[j] = 1.0 / width;
            w.zu[j] = 1.0 / width;
        }
        let mut st = (t - self.t_lo).max(FLOOR);
        let mut zt = 1.0;
        let total = (m + 2 * n + 1) as f64;
        let scale_b = rows.iter().map(|r| r.b.abs()).fold(1.0, f64::max);
        for iteration in 0..MAX_ITERATIONS {
            if let Some(threshold) = self.witness_below {
                let witness = least_t_at(rows, lo, hi, self.t_lo, x);
                if witness < threshold {
                    self.t = witness;
                    return BandOutcome::Witness { iterations: iteration };
                }
            }
            // Residuals, complementarity and the normal matrix N = G^T W G, in one pass over the rows.
            let rpt = -t + st + self.t_lo;
            let mut gap = st * zt;
            let mut primal_inf = rpt.abs();
            let mut rdt = 1.0 - zt;
            let mut dual_scale = 1.0f64;
            let mut ntt = zt / st;
            w.rd.iter_mut().for_each(|v| *v = 0.0);
            w.border.iter_mut().for_each(|v| *v = 0.0);
            w.band.iter_mut().for_each(|v| *v = [0.0; 4]);
            for (i, r) in rows.iter().enumerate() {
                let (c, a, tc) = (r.col, &r.a, r.t_coef);
                let (s, y) = (w.s[i], w.y[i]);
                let rp = dot4(a, x, c) + tc * t + s - r.b;
                w.rp[i] = rp;
                primal_inf = primal_inf.max(rp.abs());
                gap += s * y;
                let inv = 1.0 / s;
                w.inv_s[i] = inv;
                let wi = y * inv;
                let rd = &mut w.rd[c..c + 4];
                let border = &mut w.border[c..c + 4];
                let band = &mut w.band[c..c + 4];
                for p in 0..4 {
                    let term = y * a[p];
                    rd[p] += term;
                    dual_scale = dual_scale.max(term.abs());
                    let wp = wi * a[p];
                    border[p] += wp * tc;
                }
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
            }
            for j in 0..n {
                w.rpl[j] = -x[j] + w.sl[j] + lo[j];
                w.rpu[j] = x[j] + w.su[j] - hi[j];
                primal_inf = primal_inf.max(w.rpl[j].abs()).max(w.rpu[j].abs());
                gap += w.sl[j] * w.zl[j] + w.su[j] * w.zu[j];
                w.rd[j] += -w.zl[j] + w.zu[j];
                dual_scale = dual_scale.max(w.zl[j]).max(w.zu[j]);
                w.band[j][0] += w.zl[j] / w.sl[j] + w.zu[j] / w.su[j];
            }
            let dual_inf = w.rd[..n].iter().fold(rdt.abs(), |a, v| a.max(v.abs()));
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
            w.u[..n].copy_from_slice(&w.border[..n]);
            solve_band(&w.band[..n], &mut w.u[..n]);
            let schur = ntt - dot(&w.border[..n], &w.u[..n]);
            if !(schur > 0.0) {
                return BandOutcome::Failed("Schur complement not positive");
            }
            // Predictor (r_c = s y), then corrector (r_c = s y + ds_aff dy_aff - sigma mu).
            let mut sigma_mu = 0.0;
            let mut alpha = (1.0, 1.0);
            let mut dt = 0.0;
            let mut dst = 0.0;
            let mut dzt = 0.0;
            for corrector in [false, true] {
                // rhs = -r_d + sum_i G_i^T v_i, v_i = (r_c,i - y_i r_p,i) / s_i.
                for j in 0..n {
                    w.rhs[j] = -w.rd[j];
                }
                let mut rhs_t = -rdt;
                let rc = |s: f64, y: f64, ds: f64, dy: f64| s * y + if corrector { ds * dy - sigma_mu } else { 0.0 };
                for (i, r) in rows.iter().enumerate() {
                    let (s, y) = (w.s[i], w.y[i]);
                    let v = (rc(s, y, w.ds[i], w.dy[i]) - y * w.rp[i]) * w.inv_s[i];
                    let rhs = &mut w.rhs[r.col..r.col + 4];
                    for p in 0..4 {
                        rhs[p] += r.a[p] * v;
                    }
                    rhs_t += r.t_coef * v;
                }
                for j in 0..n {
                    // Lower box: G = -e_j; upper: +e_j.
                    let (sl, zl, su, zu) = (w.sl[j], w.zl[j], w.su[j], w.zu[j]);
                    w.rhs[j] -= (rc(sl, zl, w.dsl[j], w.dzl[j]) - zl * w.rpl[j]) / sl;
                    w.rhs[j] += (rc(su, zu, w.dsu[j], w.dzu[j]) - zu * w.rpu[j]) / su;
                }
                let rct = rc(st, zt, dst, dzt);
                rhs_t -= (rct - zt * rpt) / st;
                // Schur: dt = (rhs_t - c . B^-1 rhs_x) / (d - c . u); dx = B^-1 rhs_x - u dt.
                w.dx[..n].copy_from_slice(&w.rhs[..n]);
                solve_band(&w.band[..n], &mut w.dx[..n]);
                dt = (rhs_t - dot(&w.border[..n], &w.dx[..n])) / schur;
                for j in 0..n {
                    w.dx[j] -= w.u[j] * dt;
                }
                // Slack and dual directions: ds = -r_p - G dz; dy = -(r_c + y ds) / s;
                // the step limits and the sums for the affine complementarity on the way.
                let (mut ap, mut ad) = (1.0f64, 1.0f64);
                let (mut s_dy, mut ds_y, mut ds_dy) = (0.0, 0.0, 0.0);
                for (i, r) in rows.iter().enumerate() {
                    let (s, y) = (w.s[i], w.y[i]);
                    let c = rc(s, y, w.ds[i], w.dy[i]);
                    let ds = -w.rp[i] - dot4(&r.a, &w.dx, r.col) - r.t_coef * dt;
                    let dy = -(c + y * ds) * w.inv_s[i];
                    w.ds[i] = ds;
                    w.dy[i] = dy;
                    ap = limit(ap, s, ds);
                    ad = limit(ad, y, dy);
                    s_dy += s * dy;
                    ds_y += ds * y;
                    ds_dy += ds * dy;
                }
                for j in 0..n {
                    let c = rc(w.sl[j], w.zl[j], w.dsl[j], w.dzl[j]);
                    let dsl = -w.rpl[j] + w.dx[j];
                    let dzl = -(c + w.zl[j] * dsl) / w.sl[j];
                    let c = rc(w.su[j], w.zu[j], w.dsu[j], w.dzu[j]);
                    let dsu = -w.rpu[j] - w.dx[j];
                    let dzu = -(c + w.zu[j] * dsu) / w.su[j];
                    ap = limit(limit(ap, w.sl[j], dsl), w.su[j], dsu);
                    ad = limit(limit(ad, w.zl[j], dzl), w.zu[j], dzu);
                    s_dy += w.sl[j] * dzl + w.su[j] * dzu;
                    ds_y += dsl * w.zl[j] + dsu * w.zu[j];
                    ds_dy += dsl * dzl + dsu * dzu;
                    (w.dsl[j], w.dzl[j], w.dsu[j], w.dzu[j]) = (dsl, dzl, dsu, dzu);
                }
                let new_dst = -rpt + dt;
                let new_dzt = -(rct + zt * new_dst) / st;
                ap = limit(ap, st, new_dst);
                ad = limit(ad, zt, new_dzt);
                s_dy += st * new_dzt;
                ds_y += new_dst * zt;
                ds_dy += new_dst * new_dzt;
                (dst, dzt) = (new_dst, new_dzt);
                alpha = (ap, ad);
                if !corrector {
                    // Mehrotra's centering from the affine step's complementarity.
                    let mu_aff = (gap + ap * ds_y + ad * s_dy + ap * ad * ds_dy) / total;
                    sigma_mu = (mu_aff / mu).clamp(0.0, 1.0).powi(3) * mu;
                }
            }
            // Step to 99.5 % of the boundary.
            let (ap, ad) = ((0.995 * alpha.0).min(1.0), (0.995 * alpha.1).min(1.0));
            for j in 0..n {
                x[j] += ap * w.dx[j];
                w.sl[j] += ap * w.dsl[j];
                w.su[j] += ap * w.dsu[j];
                w.zl[j] += ad * w.dzl[j];
                w.zu[j] += ad * w.dzu[j];
            }
            t += ap * dt;
            st += ap * dst;
            zt += ad * dzt;
            for i in 0..m {
                w.s[i] += ap * w.ds[i];
                w.y[i] += ad * w.dy[i];
            }
            if !t.is_finite() {
                return BandOutcome::Failed("non-finite iterate");
            }
        }
        self.t = t;
        BandOutcome::Failed("no convergence within the iteration limit")
    }
}

/// The least t of the point `x` (first `lo.len()` entries) in the problem:
/// the largest row excess over its t coefficient, at least `t_lo`;
/// infinite when x leaves a box or misses a row without t.
fn least_t_at(rows: &[BandRow], lo: &[f64], hi: &[f64], t_lo: f64, x: &[f64]) -> f64 {
    if (0..lo.len()).any(|j| !(x[j] >= lo[j] && x[j] <= hi[j])) {
        return f64::INFINITY;
    }
    let mut t = t_lo;
    for r in rows {
        let excess = dot4(&r.a, x, r.col) - r.b;
        if r.t_coef < 0.0 {
            t = t.max(excess / -r.t_coef);
        } else if !(excess <= 0.0) || r.t_coef > 0.0 {
            return f64::INFINITY; // a row without t violated (none has t > 0 in the planner)
        }
    }
    t
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests;
