//! Recursive least squares for the rows of the discrete perturbation model,
//! eqs. (5.28)-(5.33).
//!
//! Each row i of x(k+1) = F x(k) + G u(k) + E (eq. 5.27) is
//! x_i(k+1) = phi(k)^T theta_i with theta_i = (f_i1..f_ip, g_i1..g_in, e_i)
//! (eq. 5.28) and phi(k) = (x(k), u(k), 1) (eq. 5.29). All rows share the
//! regressor, so one covariance P serves them all: as the thesis notes after
//! eq. (5.36), P(k+1) is computed once per sampling time with one rho.
//!
//! Eq. (5.32) as transcribed updates P without dividing by rho; the text
//! around it describes rho as exponential forgetting ("weighing out
//! previous samples", 0.90 <= rho < 1) and states P(k) = rho (Psi Psi^T)^-1,
//! which is the standard forgetting-factor update
//! P(k+1) = [P - P phi (phi^T P phi + rho)^-1 phi^T P] / rho. The bracket
//! printed around the update is where the 1/rho was lost; this module
//! divides by rho. With rho = 1 the two readings coincide.

use nalgebra::{SMatrix, SVector};

/// Recursive least squares with R regressors and K outputs sharing one P.
#[derive(Debug, Clone, PartialEq)]
pub struct Rls<const R: usize, const K: usize> {
    /// Estimates, one column theta_i per output.
    pub theta: SMatrix<f64, R, K>,
    /// Covariance-like matrix P(k) (symmetric positive definite).
    pub p: SMatrix<f64, R, R>,
    /// Forgetting factor rho, 0 < rho <= 1.
    pub rho: f64,
    /// Upper bound on trace(P); when a step would exceed it P is scaled
    /// down to it (None: no bound, the thesis's form). With rho < 1 and a
    /// regressor that does not excite every direction (a closed loop), P
    /// grows as rho^-k in the unexcited directions; the bound stops that
    /// "covariance wind-up" without touching the excited directions' gains
    /// by more than the scale.
    pub trace_bound: Option<f64>,
    /// Random-walk variance added to P's diagonal entry i after each update,
    /// after the trace bound (None: the thesis's form). This is the Kalman
    /// filter of a parameter theta_i that drifts by a random walk of that
    /// variance per step, relative to the residual's: P_ii never falls below
    /// it, so theta_i keeps a gain of at least q / (q + rho) against its
    /// share of the residual however long it has been excited.
    pub drift: Option<(usize, f64)>,
}

impl<const R: usize, const K: usize> Rls<R, K> {
    /// P(0) = sigma I (eq. 5.33), theta(0) given.
    pub fn new(theta: SMatrix<f64, R, K>, sigma: f64, rho: f64) -> Self {
        Self { theta, p: SMatrix::<f64, R, R>::identity() * sigma, rho, trace_bound: None, drift: None }
    }

    /// The prediction phi^T theta_i for every output (the a-priori estimate of x(k+1)).
    pub fn predict(&self, phi: &SVector<f64, R>) -> SVector<f64, K> {
        self.theta.tr_mul(phi)
    }

    /// One step of eq. (5.32) with measured outputs `y` = x(k+1); returns
    /// the a-priori prediction error y - phi^T theta(k).
    pub fn update(&mut self, phi: &SVector<f64, R>, y: &SVector<f64, K>) -> SVector<f64, K> {
        let residual = y - self.predict(phi);
        let p_phi = self.p * phi;
        let denom = phi.dot(&p_phi) + self.rho;
        let gain = p_phi / denom;
        // theta_i += gain * residual_i, every row at once.
        self.theta += gain * residual.transpose();
        // P <- (P - gain (P phi)^T) / rho; symmetrised so rounding does not
        // make it drift away from symmetry over thousands of steps.
        let mut p = (self.p - gain * p_phi.transpose()) / self.rho;
        p = (p + p.transpose()) * 0.5;
        if let Some(bound) = self.trace_bound {
            let tr = p.trace();
            if tr > bound {
                p *= bound / tr;
            }
        }
        if let Some((i, q)) = self.drift {
            p[(i, i)] += q;
        }
        self.p = p;
        residual
    }
}
