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
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod cholesky;
mod ipm;
mod ipm_state;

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
    work: ipm_state::Work,
}

impl BandLp {
    /// Starts a problem with `n` variables, no rows, boxes to be filled in.
    pub(crate) fn reset(&mut self, n: usize, t_lo: f64) {
        self.n = n;
        self.rows.clear();
        self.lo.clear();
        self.lo.resize(n, 0.0);
        self.hi.clear();
        self.hi.resize(n, 0.0);
        self.t_lo = t_lo;
        self.witness_below = None;
    }
}

/// The least t of the point `x` (first `lo.len()` entries) in the problem:
/// the largest row excess over its t coefficient, at least `t_lo`;
/// infinite when x leaves a box or misses a row without t.
pub(super) fn least_t_at(rows: &[BandRow], lo: &[f64], hi: &[f64], t_lo: f64, x: &[f64]) -> f64 {
    if (0..lo.len()).any(|j| !(x[j] >= lo[j] && x[j] <= hi[j])) {
        return f64::INFINITY;
    }
    let mut t = t_lo;
    for r in rows {
        let excess = r.a[0] * x[r.col] + r.a[1] * x[r.col + 1] + r.a[2] * x[r.col + 2] + r.a[3] * x[r.col + 3] - r.b;
        if r.t_coef < 0.0 {
            t = t.max(excess / -r.t_coef);
        } else if !(excess <= 0.0) || r.t_coef > 0.0 {
            return f64::INFINITY; // a row without t violated (none has t > 0 in the planner)
        }
    }
    t
}

#[cfg(test)]
mod tests;
