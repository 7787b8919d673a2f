//! q(lambda) along one configuration branch, tabulated by the branch scan.
//!
//! The scan that checks a line (continuity, ranges, singularities) already
//! solves the inverse kinematics at lambda = j / S, j = 0..S, and
//! dq/dlambda = J^-1 tangent there. Cubic Hermite interpolation between these
//! samples gives q(lambda) anywhere on the line at the cost of a few
//! multiplications instead of an IK solution. Its error is at most
//! h^4 / 384 max |q''''| with h = 1/S (de Boor, *A Practical Guide to
//! Splines*, Ch. IV): about 1e-14 rad for S = 1024 and |q''''| = 1000. The
//! optimal planner searches on the table and takes its final set points
//! from exact IK, which the verifier then checks.

use crate::limits::Joints;

/// Samples of q and dq/dlambda at lambda = j / S, j = 0..=S.
#[derive(Debug, Clone)]
pub(crate) struct BranchTable {
    q: Vec<Joints>,
    dq: Vec<Joints>,
    /// Per interval: whether the interpolation error estimate exceeds
    /// [`EXACT_ABOVE`] (there q comes from exact IK instead).
    exact: Vec<bool>,
}

/// Interpolation error (rad) above which an interval is evaluated by exact
/// IK: far above the 1e-15..1e-14 of ordinary lines, it catches the
/// stretches where q changes on a scale shorter than the samples (a line
/// starting next to the elbow singularity: q' of a few hundred rad per unit
/// lambda falling tenfold within 1e-3).
pub(crate) const EXACT_ABOVE: f64 = 1e-12;

impl BranchTable {
    /// An empty table for `samples` intervals.
    pub(crate) fn with_capacity(samples: usize) -> Self {
        Self { q: Vec::with_capacity(samples + 1), dq: Vec::with_capacity(samples + 1), exact: Vec::new() }
    }

    /// Marks the intervals whose interpolation error estimate exceeds
    /// [`EXACT_ABOVE`]: the error of cubic Hermite interpolation is at most
    /// h^4 max|q| / 384, and q is estimated by the change of the
    /// interval cubics' (constant) third derivatives across each knot over h.
    pub(crate) fn finish(&mut self) {
        let s = self.intervals();
        let h = 1.0 / s as f64;
        // Third derivative of interval j's cubic: 12 (q0 - q1) / h^3 + 6 (d0 + d1) / h^2.
        let c3: Vec<Joints> = (0..s)
            .map(|j| {
                (self.q[j] - self.q[j + 1]) * (12.0 / (h * h * h)) + (self.dq[j] + self.dq[j + 1]) * (6.0 / (h * h))
            })
            .collect();
        let jump = |a: usize, b: usize| -> f64 { (c3[a] - c3[b]).amax() };
        self.exact = (0..s)
            .map(|j| {
                let change = if s == 1 {
                    0.0
                } else if j == 0 {
                    jump(0, 1)
                } else if j == s - 1 {
                    jump(s - 2, s - 1)
                } else {
                    jump(j - 1, j).max(jump(j, j + 1))
                };
                // q ~ change / h; error ~ q h^4 / 384 (a NaN marks the interval too).
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                let marked = !(change * h * h * h / 384.0 <= EXACT_ABOVE);
                marked
            })
            .collect();
    }

    /// Whether lambda falls in an interval marked for exact IK.
    #[inline]
    pub(crate) fn needs_exact(&self, lambda: f64) -> bool {
        let (j, _) = self.locate(lambda);
        self.exact.get(j).copied().unwrap_or(false)
    }

    /// Number of intervals marked for exact IK.
    pub(crate) fn exact_intervals(&self) -> usize {
        self.exact.iter().filter(|e| **e).count()
    }

    /// Appends the sample at the next lambda.
    pub(crate) fn push(&mut self, q: Joints, dq: Joints) {
        self.q.push(q);
        self.dq.push(dq);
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
        // q_i(l) = sin(a_i l + b_i): |q''''| <= a^4.
        let f = |l: f64| Joints::from_fn(|i, _| ((i as f64 + 1.0) * l + 0.3 * i as f64).sin());
        let df = |l: f64| Joints::from_fn(|i, _| (i as f64 + 1.0) * ((i as f64 + 1.0) * l + 0.3 * i as f64).cos());
        let s = 1024;
        let mut t = BranchTable::with_capacity(s);
        for j in 0..=s {
            let l = j as f64 / s as f64;
            t.push(f(l), df(l));
        }
        t.finish();
        assert_eq!(t.exact_intervals(), 0);
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..=10_000 {
            let l = k as f64 / 10_000.0;
            let (q, dq) = t.q_dq(l);
            worst.0 = worst.0.max((q - f(l)).amax()).max((t.q(l) - f(l)).amax());
            worst.1 = worst.1.max((dq - df(l)).amax());
        }
        // h^4/384 * 6^4 = 3.1e-15 plus rounding; the slope's error is O(h^3 a^4) = 1.2e-6.
        assert!(worst.0 < 2e-14, "value error {}", worst.0);
        assert!(worst.1 < 2e-6, "slope error {}", worst.1);
    }
}
