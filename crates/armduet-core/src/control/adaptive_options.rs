//! The adaptive controller's settings (Section 5.4): the arm model that
//! starts the identification (eq. 5.34), the weights of the one-step optimal
//! control (eq. 5.35), the forgetting factor and covariance of the recursive
//! least squares (eqs. 5.30-5.33), and how the input matrix follows the set
//! point.

use crate::dynamics::Payload;
use crate::error::{Error, Result};

use super::positive;
use super::state::STATE_DIM;

/// Which arm model gives F(0), G(0) of eq. (5.34).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GainModel {
    /// The arm without payload, linearised about its own Newton-Euler
    /// torques at the set point (the default).
    ///
    /// Why: for one coordinate under the default Q the one-step law is
    /// deadbeat, and it stays stable only while the plant's input gain is
    /// less than 4/3 of the model's (closed loop trace 2 - 2g, determinant
    /// 1 - g; Jury's 1 + trace + det > 0 gives g < 4/3). A payload only adds
    /// inertia (D(q, m) - D(q, 0) is positive semidefinite), so the gain
    /// ratio D_model D_plant^-1 of the unloaded model has every eigenvalue
    /// in (0, 1] for any payload the hand may hold: the law is stable for
    /// all of them, deadbeat when the hand is empty and slower, never
    /// unstable, when it is not. With the believed payload instead, a hand
    /// holding less than believed has ratios above 1: 2.6 on joint 1 and 1.4
    /// on joint 2 at the start of the thesis line for 2.5 kg believed and
    /// none held (4.24 mm, 0.51 deg on MuJoCo; 0.38 mm, 0.048 deg unloaded).
    #[default]
    Unloaded,
    /// The believed payload, as eq. (5.34) linearises the nominal model.
    Believed,
}

/// Tuning of the adaptive controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveOptions {
    /// Servo period T (s).
    pub period: f64,
    /// sigma of P(0) = sigma I (eq. 5.33).
    pub sigma: f64,
    /// Optional separate initial covariances for the three blocks of
    /// theta_i, (F row, G row, e_i): P(0) = diag(s_F I_12, s_G I_6, s_E).
    /// None: P(0) = sigma I as in eq. (5.33). The regressor mixes units
    /// (m, rad, m/s, rad/s, N m, 1), so sigma I in these units is one
    /// particular diagonal choice among many; see the sensitivity study.
    pub sigma_blocks: Option<[f64; 3]>,
    /// Forgetting factor rho of eq. (5.32), 0 < rho <= 1.
    pub rho: f64,
    /// Diagonal of Q (eq. 5.35): weights of delta p (m), e (rad), delta v (m/s), delta Omega (rad/s).
    pub q: [f64; STATE_DIM],
    /// Diagonal of R (eq. 5.35): weights of delta u (N m).
    pub r: [f64; 6],
    /// The payload the controller believes the hand holds (feedforward, and
    /// F(0), G(0) with [`GainModel::Believed`]).
    pub payload: Payload,
    /// Include the identified bias E(k) in the control law:
    /// delta u = -(R + G^T Q G)^-1 G^T Q (F delta x + E). Eq. (5.36) as
    /// printed drops E; it minimises eq. (5.35) only when E = 0. With E the
    /// law is the exact minimiser of (5.35) under (5.27), and an unknown
    /// payload's steady torque (which E absorbs) is cancelled instead of
    /// being fought by proportional action. `false` gives eq. (5.36) as printed.
    pub bias_in_control: bool,
    /// Run the identification (false: F, G stay at F(0), G(0) and E at 0,
    /// a fixed-model one-step controller, for comparison).
    pub adapt: bool,
    /// Bound on trace P (None: eq. 5.32 unbounded); see [`Rls::trace_bound`](super::rls::Rls::trace_bound).
    pub trace_bound: Option<f64>,
    /// The model F(0), G(0) come from (eq. 5.34); see [`GainModel`].
    pub gain_model: GainModel,
    /// Random-walk variance of the bias e_i per step, relative to the
    /// residual's (0: eq. 5.32 as printed); see [`Rls::drift`](super::rls::Rls::drift). The bias's
    /// regressor entry is the constant 1, so this number has no unit.
    ///
    /// Why: a payload picked up mid-move is a step in E. Under eq. (5.32)
    /// the bias direction, excited at every step, has P_EE shrunk to about
    /// (1 - rho) by then, a gain of 2 % per step, and the step is learned
    /// over tens of periods while the one-step law holds the error at
    /// about T^2 times the new acceleration. A floor of 1 keeps the gain
    /// near 1/2 and halves that time (0 -> 2.5 kg at 0.8 s on the thesis
    /// line with sensor noise: 0.126 -> 0.083 deg on MuJoCo), while F and G
    /// keep the long memory that sensor noise needs.
    pub bias_drift: f64,
    /// Let the input matrix follow the set point through the model: the
    /// identified model takes the Cartesian acceleration w(k) = M(k) delta u(k)
    /// as its input, M(k) = J(q_n(k)) D(q_n(k))^-1 of the same model as F(0),
    /// G(0) ([`GainModel`]), so that G(k) = G_w M(k) with G_w identified from
    /// G_w(0) of eq. (5.34) (false: G is identified directly in torques, G(0)
    /// held until the identification moves it, as the thesis prints).
    ///
    /// Why: M(k) carries most of G's dependence on the configuration. Two
    /// of its terms leave the one-step law no margin when G stays at G(0).
    /// When joint 1 turns by phi, the horizontal rows of J turn with it; the
    /// gain ratio G(0)^+ G(k) then has the eigenvalues exp(+-i phi). For one
    /// coordinate under the deadbeat law of [`AdaptiveOptions::for_period`]
    /// with a complex gain ratio g the closed loop has the characteristic
    /// polynomial l^2 - (2 - 2g) l + (1 - g) (as for real g, see there); its
    /// spectral radius reaches 1 at phi = 23 deg for |g| = 1 (30 deg for
    /// |g| = 0.5) and is 2.55 at 90 deg. The reach changes too: magnitudes
    /// up to 1.41 on the UR5e's move. On the
    /// `ur5e_kr6_table` scenario the KR6's joint 1 turns by 57 deg (32.5 to
    /// -24.4 deg); the fixed-model law's closed loop about the 2 kg plant's
    /// linearisation has spectral radius 0.76 at the start, 1.05 0.6 s into
    /// the move (joint 1 turned by 25 deg) and 1.83 at the end (231 mm on MuJoCo without adaptation, 20.1 mm with
    /// the defaults, the identification only partly rescuing it). With
    /// G(k) = G_w(0) M(k) and F(0) still frozen the radius stays 0.755-0.759
    /// along the whole move, as with the full linearisation redone at every
    /// set point. Unlike relinearising, M(k) costs one Jacobian, one mass
    /// matrix and a 6 x 6 Cholesky factorisation per period (the PUMA's step
    /// 1.34x the unscheduled one in one run of `benches/control.rs`). The unloaded
    /// model keeps its guarantee: the gain ratio is D(q, 0) D(q, m)^-1,
    /// eigenvalues in (0, 1], at every set point.
    pub schedule_input: bool,
}

impl AdaptiveOptions {
    /// Defaults for period T: the input matrix scheduled by the model's
    /// J D^-1 at every set point ([`AdaptiveOptions::schedule_input`]),
    /// P(0) = diag(1e3 I_12, 1e-3 I_6, 1e3) (the F
    /// rows and the bias free to move, the input matrix G(0) of the model
    /// trusted; on the thesis line with an unknown 2.5 kg payload this halves
    /// the start-up transient of P(0) = 1e3 I, see the sensitivity study),
    /// rho = 0.98, trace P bounded by 1e4 (P(0) has trace 1.3e4, so the
    /// bound is active from the start; it stops the wind-up of the
    /// never-excited directions), bias drift 1, F(0) and G(0) from the
    /// unloaded arm, Q weighting positions by 4 / T^2 against velocities by 1,
    /// R = 1e-9.
    ///
    /// Why these weights: for one coordinate with x(k+1) = (p + T v + T^2 a/2,
    /// v + T a), minimising q_p p(k+1)^2 + q_v v(k+1)^2 over the acceleration a
    /// gives a closed loop with eigenvalues 0 and (1 - r)/(1 + r), r = q_p T^2 / (4 q_v);
    /// q_p / q_v = 4 / T^2 makes r = 1, both eigenvalues 0 (deadbeat in two
    /// periods). The price is robustness to a wrong input matrix: with the
    /// true G equal to g times the model's, that loop is stable only for
    /// g < 4/3 (1.50 at half the position weight, 1.67 at a quarter);
    /// [`GainModel::Unloaded`] keeps every payload's g at or below 1. R only
    /// has to keep G^T Q G + R well conditioned: the entries of G^T Q G are
    /// 4e-6 to 7e-3 here.
    pub fn for_period(period: f64) -> Self {
        let qp = 4.0 / (period * period);
        Self {
            period,
            sigma: 1e3,
            sigma_blocks: Some([1e3, 1e-3, 1e3]),
            rho: 0.98,
            q: [qp, qp, qp, qp, qp, qp, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
            r: [1e-9; 6],
            payload: Payload::none(),
            bias_in_control: true,
            adapt: true,
            trace_bound: Some(1e4),
            gain_model: GainModel::Unloaded,
            bias_drift: 1.0,
            schedule_input: true,
        }
    }

    /// The law and identification as the thesis prints them, with the
    /// defaults' Q, R and rho: P(0) = sigma I (eq. 5.33, sigma = 1e3),
    /// eq. (5.32) with no trace bound and no drift, F(0), G(0) of the
    /// believed model (eq. 5.34) and the bias left out of the law
    /// (eq. 5.36). The two corrections of transcription slips, the 1/rho
    /// of (5.32) and the Taylor terms of (5.34), stay. The input matrix is
    /// identified in torques from G(0), not scheduled.
    pub fn printed(period: f64) -> Self {
        Self {
            sigma_blocks: None,
            bias_in_control: false,
            trace_bound: None,
            gain_model: GainModel::Believed,
            bias_drift: 0.0,
            schedule_input: false,
            ..Self::for_period(period)
        }
    }

    /// Checks every option.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the option and its value.
    pub fn validate(&self) -> Result<()> {
        positive("period", self.period)?;
        positive("sigma", self.sigma)?;
        if !(self.rho > 0.0 && self.rho <= 1.0) {
            return Err(Error::InvalidParameter {
                name: "rho".into(),
                detail: format!("must be in (0, 1], got {}", self.rho),
            });
        }
        for (i, v) in self.q.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(Error::InvalidParameter {
                    name: format!("q[{i}]"),
                    detail: format!("must be finite and >= 0, got {v}"),
                });
            }
        }
        for (i, v) in self.r.iter().enumerate() {
            positive(&format!("r[{i}]"), *v)?;
        }
        if let Some(blocks) = self.sigma_blocks {
            for (i, v) in blocks.iter().enumerate() {
                positive(&format!("sigma_blocks[{i}]"), *v)?;
            }
        }
        if let Some(b) = self.trace_bound {
            positive("trace_bound", b)?;
        }
        if !(self.bias_drift.is_finite() && self.bias_drift >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "bias_drift".into(),
                detail: format!("must be finite and >= 0, got {}", self.bias_drift),
            });
        }
        self.payload.validate()
    }
}
