//! Operation counts of one control cycle, beside the thesis's Table 5.1.
//!
//! Counted analytically from this module's code (multiplications and
//! additions of f64, divisions counted as multiplications, square roots
//! and trigonometric calls listed apart as the thesis neglects them). The
//! counts for the model routines (forward kinematics, Jacobian, Newton-Euler)
//! are not derived here; they are the thesis's own figures for the same
//! computations, cited, because this crate's versions were written for
//! clarity and are not operation-minimal. The benchmark times the real code.

/// Multiplications and additions of one stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Count {
    /// Stage name.
    pub stage: &'static str,
    /// Multiplications (and divisions).
    pub mul: usize,
    /// Additions (and subtractions).
    pub add: usize,
}

/// Counts for n = 6 joints, state 2n = 12, regressor 3n + 1 = 19, of the
/// identification (eq. 5.32 with one shared P) and the control law
/// (eq. 5.36 with E, Q and R diagonal), as coded in [`super::rls`] and
/// [`super::adaptive`].
pub fn feedback_counts() -> [Count; 4] {
    let (n, s, r) = (6usize, 12usize, 19usize);
    // Hand errors: 12 subtractions; the rotation vector: R_n^T R (27 mul, 18 add)
    // plus axis/trace (2 mul, 6 add) and a scale (3 mul + atan2, sqrt).
    let error = Count { stage: "hand errors x(k) - x_n(k)", mul: 27 + 2 + 3 + 3, add: 12 + 18 + 6 + 2 };
    // RLS: prediction theta^T phi (s r mul, s (r-1) add), residual (s add),
    // P phi (r^2, r(r-1)), phi^T P phi (r, r-1) + rho (1), gain (r mul),
    // theta += gain residual^T (r s, r s), P - gain (P phi)^T (r^2, r^2), / rho (r^2),
    // symmetrise (r^2 mul, r^2 add), trace bound (r add, 1 cmp).
    let ident = Count {
        stage: "identification, eq. (5.32)",
        mul: s * r + r * r + r + r + r * s + r * r + r * r + r * r,
        add: s * (r - 1) + s + r * (r - 1) + (r - 1) + 1 + r * s + r * r + r * r + r,
    };
    // Control: F dx + E (s^2 mul, s(s-1) + s add), G^T Q (n s mul),
    // (G^T Q) G (n^2 s mul, n^2 (s-1) add), + R (n add), (G^T Q)(F dx + E) (n s, n (s-1)),
    // Cholesky of n x n (n^3/6 + n^2/2 mul approx, same add) and two triangular solves (n^2, n^2).
    let chol_mul = n * n * n / 6 + n * n / 2 + n;
    let chol_add = n * n * n / 6 + n * n / 2;
    let control = Count {
        stage: "one-step optimal control, eq. (5.36)",
        mul: s * s + n * s + n * n * s + n * s + chol_mul + n * n,
        add: s * (s - 1) + s + n * n * (s - 1) + n + n * (s - 1) + chol_add + n * n + n,
    };
    // Scheduled input (AdaptiveOptions::schedule_input): M = J D^-1 by a
    // Cholesky factorisation of D (n^3/6 + n^2/2 + n mul, n^3/6 + n^2/2 add)
    // and n forward and back substitutions (2 n^2 mul and add each); the law's
    // G^T = M^T G_w^T (n^2 s mul, n (n-1) s add); the regressor's M delta u
    // (n^2 mul, n (n-1) add). D itself is a model routine like Newton-Euler
    // and the Jacobian at q_n is stage 1's, so neither is counted.
    let input = Count {
        stage: "input map M = J D^-1 (scheduled input)",
        mul: chol_mul + n * 2 * n * n + n * n * s + n * n,
        add: chol_add + n * 2 * n * n + n * (n - 1) * s + n * (n - 1),
    };
    [error, ident, control, input]
}

/// The thesis's Table 5.1 for n = 6: (stage, multiplications, additions).
/// Source: thesis Section 5.5, Table 5.1 (parenthesised n = 6 figures).
pub const TABLE_5_1: [(&str, usize, usize); 5] = [
    ("feedforward tau, Newton-Euler", 678, 597),
    ("stage 1: (p, Phi) and (v, Omega)", 48 + 177, 22 + 129),
    ("stage 2: hand errors and identification", 1244, 12 + 1233),
    ("stage 3: adaptive controller", 1879, 1722),
    ("total feedback", 3348, 3118),
];
