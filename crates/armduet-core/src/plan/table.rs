//! q(lambda) along one configuration branch, tabulated by the branch scan.
//!
//! The scan that checks a line (continuity, ranges, singularities) already
//! solves the inverse kinematics at lambda = j / S, j = 0..S, and
//! dq/dlambda = J^-1 tangent there. Cubic Hermite interpolation between these
//! samples gives q(lambda) anywhere on the line at the cost of a few
//! multiplications instead of an IK solution. Its error is at most
//! h^4 max |q''''| / 384 with h = 1/S (de Boor, *A Practical Guide to
//! Splines*, Ch. IV): 2.4e-15 |q''''| rad for S = 1024. Each
//! interval carries an estimate of that error, so that the planner can fall
//! back on exact IK where the table is not accurate enough for its bounds.
//! The optimal planner searches on the table and takes its final set points
//! from exact IK, which the verifier then checks.

use crate::limits::Joints;

/// Samples of q and dq/dlambda at lambda = j / S, j = 0..=S.
#[derive(Debug, Clone)]
pub(crate) struct BranchTable {
    q: Vec<Joints>,
    dq: Vec<Joints>,
    /// Per interval: an estimate of the interpolation error (rad); where it
    /// is too large for the planner, q comes from exact IK instead.
    error: Vec<f64>,
}

impl BranchTable {
    /// An empty table for `samples` intervals.
    pub(crate) fn with_capacity(samples: usize) -> Self {
        Self { q: Vec::with_capacity(samples + 1), dq: Vec::with_capacity(samples + 1), error: Vec::new() }
    }

    /// Appends the sample at the next lambda.
    pub(crate) fn push(&mut self, q: Joints, dq: Joints) {
        self.q.push(q);
        self.dq.push(dq);
    }

    /// Estimates each interval's interpolation error once every sample is in:
    /// cubic Hermite interpolation is off by at most h^4 max|q''''| / 384,
    /// and q'''' is estimated by the change of the interval cubics'
    /// (constant) third derivatives across the interval's knots, over h.
    /// Ordinary lines give 1e-15..1e-12 rad; a line starting next to the
    /// elbow singularity (q' of a few hundred rad per unit lambda falling
    /// tenfold within 1e-3) 1e-6.
    pub(crate) fn finish(&mut self) {
        let s = self.intervals();
        let h = 1.0 / s as f64;
        // Third derivative of interval j's cubic: 12 (q0 - q1) / h^3 + 6 (d0 + d1) / h^2.
        let c3: Vec<Joints> = (0..s)
            .map(|j| {
                (self.q[j] - self.q[j + 1]) * (12.0 / (h * h * h)) + (self.dq[j] + self.dq[j + 1]) * (6.0 / (h * h))
            })
            .collect();
        // The change across knot k + 1 (between intervals k and k + 1), once per knot.
        let jump: Vec<f64> = c3.windows(2).map(|w| (w[0] - w[1]).amax()).collect();
        self.error = (0..s)
            .map(|j| {
                let change = if s == 1 {
                    0.0
                } else if j == 0 {
                    jump[0]
                } else if j == s - 1 {
                    jump[s - 2]
                } else {
                    jump[j - 1].max(jump[j])
                };
                // q'''' ~ change / h; error ~ q'''' h^4 / 384 (NaN counts as unbounded).
                let e = change * h * h * h / 384.0;
                if e.is_nan() {
                    f64::INFINITY
                } else {
                    e
                }
            })
            .collect();
    }

    /// The interpolation error estimate (rad) of the interval of lambda.
    #[inline]
    pub(crate) fn error_at(&self, lambda: f64) -> f64 {
        let (j, _) = self.locate(lambda);
        self.error.get(j).copied().unwrap_or(f64::INFINITY)
    }

    /// Number of intervals whose error estimate exceeds `above` (rad).
    #[cfg(test)]
    pub(crate) fn intervals_above(&self, above: f64) -> usize {
        self.error.iter().filter(|e| **e > above).count()
    }

    fn intervals(&self) -> usize {
        self.q.len() - 1
    }

    /// The interval j and the local coordinate u in [0, 1] of lambda (clamped to [0, 1]).
    #[inline]
    fn locate(&self, lambda: f64) -> (usize, f64) {
        let s = self.intervals();
        let x = lambda.clamp(0.0, 1.0) * s as f64;
        let j = (x as usize).min(s - 1);
        (j, x - j as f64)
    }

    /// q(lambda).
    #[inline]
    pub(crate) fn q(&self, lambda: f64) -> Joints {
        let (j, u) = self.locate(lambda);
        let h = 1.0 / self.intervals() as f64;
        let u2 = u * u;
        let u3 = u2 * u;
        let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
        let h10 = (u3 - 2.0 * u2 + u) * h;
        let h01 = -2.0 * u3 + 3.0 * u2;
        let h11 = (u3 - u2) * h;
        self.q[j] * h00 + self.dq[j] * h10 + self.q[j + 1] * h01 + self.dq[j + 1] * h11
    }

    /// q(lambda) and dq/dlambda(lambda).
    #[inline]
    pub(crate) fn q_dq(&self, lambda: f64) -> (Joints, Joints) {
        let (j, u) = self.locate(lambda);
        let s = self.intervals() as f64;
        let h = 1.0 / s;
        let u2 = u * u;
        let u3 = u2 * u;
        let q = self.q[j] * (2.0 * u3 - 3.0 * u2 + 1.0)
            + self.dq[j] * ((u3 - 2.0 * u2 + u) * h)
            + self.q[j + 1] * (-2.0 * u3 + 3.0 * u2)
            + self.dq[j + 1] * ((u3 - u2) * h);
        let dq = (self.q[j] - self.q[j + 1]) * ((6.0 * u2 - 6.0 * u) * s)
            + self.dq[j] * (3.0 * u2 - 4.0 * u + 1.0)
            + self.dq[j + 1] * (3.0 * u2 - 2.0 * u);
        (q, dq)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_a_smooth_function_and_its_slope() {
        // q_i(l) = sin(a_i l + b_i): |q''''| <= a^4 with a up to 6.
        let f = |l: f64| Joints::from_fn(|i, _| ((i as f64 + 1.0) * l + 0.3 * i as f64).sin());
        let df = |l: f64| Joints::from_fn(|i, _| (i as f64 + 1.0) * ((i as f64 + 1.0) * l + 0.3 * i as f64).cos());
        let s = 1024;
        let mut t = BranchTable::with_capacity(s);
        for j in 0..=s {
            let l = j as f64 / s as f64;
            t.push(f(l), df(l));
        }
        t.finish();
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..=10_000 {
            let l = k as f64 / 10_000.0;
            let (q, dq) = t.q_dq(l);
            worst.0 = worst.0.max((q - f(l)).amax()).max((t.q(l) - f(l)).amax());
            worst.1 = worst.1.max((dq - df(l)).amax());
        }
        // h^4/384 * 6^4 = 3.1e-12 (h = 1/1024); the slope's error is O(h^3 a^4) = 1.2e-6.
        assert!(worst.0 < 3.2e-12, "value error {}", worst.0);
        assert!(worst.1 < 2e-6, "slope error {}", worst.1);
        // The per-interval estimates give the error's order: none is above 1e-11.
        assert_eq!(t.intervals_above(1e-11), 0);
        assert!(t.intervals_above(0.0) > 0);
    }

    #[test]
    fn a_sharp_feature_is_flagged() {
        // sqrt(l + 1e-4): q'''' = -15/16 (l + 1e-4)^-3.5, 1e13 at l = 0.
        let f = |l: f64| Joints::repeat((l + 1e-4).sqrt());
        let df = |l: f64| Joints::repeat(0.5 / (l + 1e-4).sqrt());
        let s = 1024;
        let mut t = BranchTable::with_capacity(s);
        for j in 0..=s {
            let l = j as f64 / s as f64;
            t.push(f(l), df(l));
        }
        t.finish();
        assert!(t.error_at(0.0) > 1e-9, "{}", t.error_at(0.0));
        // q'''' = 10.6 at l = 0.5: 2.4e-15 * 10.6 = 2.5e-14.
        assert!(t.error_at(0.5) < 5e-14, "{}", t.error_at(0.5));
    }
}
