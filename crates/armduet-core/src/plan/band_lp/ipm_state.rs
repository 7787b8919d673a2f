//! The storage of [`BandLp::solve`](super::BandLp)'s iteration (per-row and
//! per-box state, the normal matrix's band and its vectors) and the small
//! vector helpers of its row passes.

// Index loops mirror the algebra (rows and their four consecutive columns).
#![allow(clippy::needless_range_loop)]

/// Per-row state of the iteration.
#[derive(Debug, Default, Clone, Copy)]
pub(super) struct RowState {
    /// Slack s = b - a . x - t_coef t and dual y.
    pub(super) s: f64,
    pub(super) y: f64,
    /// 1 / s and 1 / y at the current iterate.
    pub(super) inv_s: f64,
    pub(super) inv_y: f64,
    /// Primal residual a . x + t_coef t + s - b.
    pub(super) rp: f64,
    /// Product of the affine (predictor) directions ds dy.
    pub(super) p: f64,
    /// The step's (corrector) directions, applied at the next iteration's start.
    pub(super) ds: f64,
    pub(super) dy: f64,
}

/// Per-x state of the box bounds lo <= x <= hi.
#[derive(Debug, Default, Clone, Copy)]
pub(super) struct BoxState {
    // Lower: -x + sl = -lo; upper: x + su = hi. Slacks, duals, residuals,
    // the affine directions' products, the step's directions.
    pub(super) sl: f64,
    pub(super) zl: f64,
    pub(super) su: f64,
    pub(super) zu: f64,
    pub(super) inv_sl: f64,
    pub(super) inv_zl: f64,
    pub(super) inv_su: f64,
    pub(super) inv_zu: f64,
    pub(super) rpl: f64,
    pub(super) rpu: f64,
    pub(super) pl: f64,
    pub(super) pu: f64,
    pub(super) dsl: f64,
    pub(super) dzl: f64,
    pub(super) dsu: f64,
    pub(super) dzu: f64,
}

/// Storage of the iteration (one allocation per size).
#[derive(Debug, Default)]
pub(super) struct Work {
    pub(super) rows: Vec<RowState>,
    pub(super) boxes: Vec<BoxState>,
    // Per x, padded by three (a row's four columns may reach past n):
    // the normal matrix's band (N[j][j-k] at band[j][k]) and border N[j][t],
    // N^-1 border, the dual residual, the predictor's right-hand side,
    // sum G^T (1 / s) and sum G^T (ds dy / s) for the corrector's, the direction.
    pub(super) band: Vec<[f64; 4]>,
    pub(super) border: Vec<f64>,
    pub(super) u: Vec<f64>,
    pub(super) rd: Vec<f64>,
    pub(super) rhs: Vec<f64>,
    pub(super) g_inv: Vec<f64>,
    pub(super) g_p: Vec<f64>,
    pub(super) dx: Vec<f64>,
    /// Per row: at most two columns and no t (see [`BandLp::solve`]).
    pub(super) pair: Vec<bool>,
}

#[inline]
pub(super) fn four(v: &[f64], c: usize) -> &[f64; 4] {
    (&v[c..c + 4]).try_into().expect("four columns")
}

#[inline]
pub(super) fn four_mut(v: &mut [f64], c: usize) -> &mut [f64; 4] {
    (&mut v[c..c + 4]).try_into().expect("four columns")
}

#[inline]
pub(super) fn dot4(a: &[f64; 4], x: &[f64; 4]) -> f64 {
    a[0] * x[0] + a[1] * x[1] + a[2] * x[2] + a[3] * x[3]
}

/// Step limits: the largest alpha <= 1 with v + alpha dv >= 0 for every
/// v > 0 is 1 / max(1, max(-dv / v)); `ratio` keeps that maximum, from 1 /
/// v computed once an iteration (no division per direction).
#[inline]
pub(super) fn ratio(r: f64, inv_v: f64, dv: f64) -> f64 {
    r.max(-dv * inv_v)
}

pub(super) fn resize<T: Default + Clone>(v: &mut Vec<T>, n: usize) {
    v.clear();
    v.resize(n, T::default());
}

#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
