//! The resolved-motion adaptive controller of Section 5.4: feedforward
//! nominal torques by Newton-Euler (eq. 5.6), the Cartesian perturbation
//! state (eq. 5.12, orientation as in [`super::state`]), recursive least
//! squares on each row of the discrete perturbation model (eqs. 5.27-5.33)
//! started from the model's Jacobians (eq. 5.34), its input matrix following
//! the set point through the model's J D^-1, and the one-step optimal
//! perturbation control (eqs. 5.35-5.36), saturated by the torque envelope.

use nalgebra::{Matrix6, SMatrix, SVector};

use crate::dynamics::Payload;
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::robot::Arm;

use super::linearize::{discretise, perturbation_jacobians, InputMatrix};
use super::rls::Rls;
use super::state::{CartesianState, STATE_DIM};
use super::{check_inputs, positive, saturate, Controller, SetPoint, StepOutput};

/// Regressor length 3n + 1 of eq. (5.29) for n = 6.
pub const REGRESSOR_DIM: usize = 19;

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
    /// Bound on trace P (None: eq. 5.32 unbounded); see [`Rls::trace_bound`].
    pub trace_bound: Option<f64>,
    /// The model F(0), G(0) come from (eq. 5.34); see [`GainModel`].
    pub gain_model: GainModel,
    /// Random-walk variance of the bias e_i per step, relative to the
    /// residual's (0: eq. 5.32 as printed); see [`Rls::drift`]. The bias's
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

/// The adaptive controller for one arm.
#[derive(Debug, Clone)]
pub struct AdaptiveController<A: Arm + Clone> {
    arm: A,
    options: AdaptiveOptions,
    rls: Rls<REGRESSOR_DIM, STATE_DIM>,
    /// phi(k-1) = (delta x(k-1), delta u(k-1), 1), once a step was taken.
    previous: Option<SVector<f64, REGRESSOR_DIM>>,
    /// delta x(k) of the latest step.
    error: SVector<f64, STATE_DIM>,
    /// A-priori prediction error x(k) - phi(k-1)^T theta(k-1) of the latest step.
    prediction_error: SVector<f64, STATE_DIM>,
    /// delta u(k) of the latest step, after saturation.
    correction: Joints,
    /// M(k) = J D^-1 of the latest set point (identity when the input is not
    /// scheduled): the identified model's input is M(k) delta u(k).
    input_map: Matrix6<f64>,
    /// Steps where R + G^T Q G was not positive definite (delta u = 0 then).
    pub ill_conditioned_steps: usize,
    /// Steps taken since the last reset.
    pub steps: usize,
}

impl<A: Arm + Clone> AdaptiveController<A> {
    /// A controller for `arm` with `options`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an invalid option.
    pub fn new(arm: A, options: AdaptiveOptions) -> Result<Self> {
        options.validate()?;
        let mut rls = Rls::new(SMatrix::zeros(), options.sigma, options.rho);
        rls.trace_bound = options.trace_bound;
        Ok(Self {
            arm,
            options,
            rls,
            previous: None,
            error: SVector::zeros(),
            prediction_error: SVector::zeros(),
            correction: Joints::zeros(),
            input_map: Matrix6::identity(),
            ill_conditioned_steps: 0,
            steps: 0,
        })
    }

    /// The options.
    pub fn options(&self) -> &AdaptiveOptions {
        &self.options
    }

    /// The arm model the controller uses.
    pub fn arm(&self) -> &A {
        &self.arm
    }

    /// Current estimates (F, G, E) of eq. (5.27), G in torques at the latest
    /// set point (G_w M(k) when the input is scheduled).
    pub fn estimates(&self) -> (SMatrix<f64, 12, 12>, SMatrix<f64, 12, 6>, SVector<f64, 12>) {
        let th = &self.rls.theta;
        let f = th.fixed_view::<12, 12>(0, 0).transpose();
        let g = th.fixed_view::<6, 12>(12, 0).transpose() * self.input_map;
        let e = th.fixed_view::<1, 12>(18, 0).transpose();
        (f, g, e)
    }

    /// delta x(k) of the latest step (m, rad, m/s, rad/s).
    pub fn state_error(&self) -> &SVector<f64, STATE_DIM> {
        &self.error
    }

    /// The a-priori one-step prediction error of the identification at the
    /// latest step, x(k) - phi(k-1)^T theta(k-1) (zero at the first step).
    pub fn prediction_error(&self) -> &SVector<f64, STATE_DIM> {
        &self.prediction_error
    }

    /// delta u(k) of the latest step after saturation (N m).
    pub fn correction(&self) -> &Joints {
        &self.correction
    }

    /// trace P(k).
    pub fn covariance_trace(&self) -> f64 {
        self.rls.p.trace()
    }

    /// Starts the identification at the first set point: theta(0) from
    /// F(0), G(0) of eq. (5.34) (of the model [`AdaptiveOptions::gain_model`]
    /// names), E(0) = 0, P(0) = sigma I or the blocks.
    fn start(&mut self, sp: &SetPoint, un: &Joints) -> Result<()> {
        let (a, b) = match self.options.gain_model {
            GainModel::Believed => perturbation_jacobians(&self.arm, sp, un, &self.options.payload)?,
            GainModel::Unloaded => {
                let none = Payload::none();
                let u0 = self.arm.inverse_dynamics(&sp.q, &sp.qd, &sp.qdd, &none);
                perturbation_jacobians(&self.arm, sp, &u0, &none)?
            }
        };
        // Scheduled: the input is w = M delta u and B M^-1 = [0; I], so G_w(0)
        // is eq. (5.34)'s G of that B (no inverse of J or D needed).
        let b = if self.options.schedule_input {
            let mut bw = InputMatrix::zeros();
            bw.fixed_view_mut::<6, 6>(6, 0).copy_from(&Matrix6::identity());
            bw
        } else {
            b
        };
        let (f, g) = discretise(&a, &b, self.options.period);
        let mut theta = SMatrix::<f64, REGRESSOR_DIM, STATE_DIM>::zeros();
        theta.fixed_view_mut::<12, 12>(0, 0).copy_from(&f.transpose());
        theta.fixed_view_mut::<6, 12>(12, 0).copy_from(&g.transpose());
        self.rls = Rls::new(theta, self.options.sigma, self.options.rho);
        if let Some([sf, sg, se]) = self.options.sigma_blocks {
            for i in 0..REGRESSOR_DIM {
                self.rls.p[(i, i)] = if i < 12 {
                    sf
                } else if i < 18 {
                    sg
                } else {
                    se
                };
            }
        }
        self.rls.trace_bound = self.options.trace_bound;
        // The bias is the regressor's last entry, the constant 1 of eq. (5.29).
        self.rls.drift = (self.options.bias_drift > 0.0).then_some((REGRESSOR_DIM - 1, self.options.bias_drift));
        Ok(())
    }

    /// M = J(q_n) D(q_n)^-1 of the model [`AdaptiveOptions::gain_model`] names:
    /// the hand's acceleration per unit joint torque at the set point.
    fn input_map_at(&self, q_n: &Joints) -> Result<Matrix6<f64>> {
        let payload = match self.options.gain_model {
            GainModel::Believed => self.options.payload,
            GainModel::Unloaded => Payload::none(),
        };
        let d = self.arm.mass_matrix(q_n, &payload).cholesky().ok_or_else(|| Error::Singular {
            what: "the mass matrix D(q)",
            detail: format!("not positive definite at the set point q = {:?} rad", q_n.as_slice()),
        })?;
        // D is symmetric: J D^-1 = (D^-1 J^T)^T.
        Ok(d.solve(&self.arm.jacobian(q_n).transpose()).transpose())
    }

    /// delta u* minimising eq. (5.35) under eq. (5.27) with the current estimates.
    fn optimal_correction(&mut self, dx: &SVector<f64, STATE_DIM>) -> Joints {
        let th = &self.rls.theta;
        // Columns of theta are rows of [F G E]; F dx + E and G are read from it directly.
        let mut fx = th.fixed_view::<12, 12>(0, 0).tr_mul(dx);
        if self.options.bias_in_control {
            fx += th.fixed_view::<1, 12>(18, 0).transpose();
        }
        // G^T, 6 x 12: (G_w M)^T = M^T G_w^T when scheduled.
        let g_t: SMatrix<f64, 6, 12> = if self.options.schedule_input {
            self.input_map.tr_mul(&th.fixed_view::<6, 12>(12, 0))
        } else {
            th.fixed_view::<6, 12>(12, 0).into_owned()
        };
        let mut w = SMatrix::<f64, 6, 12>::zeros(); // G^T Q, Q diagonal
        for c in 0..12 {
            let qc = self.options.q[c];
            for r in 0..6 {
                w[(r, c)] = g_t[(r, c)] * qc;
            }
        }
        let mut h = w * g_t.transpose();
        for i in 0..6 {
            h[(i, i)] += self.options.r[i];
        }
        let rhs = w * fx;
        match h.cholesky() {
            Some(ch) => -ch.solve(&rhs),
            None => {
                self.ill_conditioned_steps += 1;
                Joints::zeros()
            }
        }
    }
}

impl<A: Arm + Clone> Controller for AdaptiveController<A> {
    fn name(&self) -> &'static str {
        "adaptive"
    }

    fn step(&mut self, sp: &SetPoint, q: &Joints, qd: &Joints) -> Result<StepOutput> {
        check_inputs(sp, q, qd)?;
        // Feedforward, eq. (5.6) by Newton-Euler with the believed payload.
        let un = self.arm.inverse_dynamics(&sp.q, &sp.qd, &sp.qdd, &self.options.payload);
        // Stage 1 of Table 5.1: measured and nominal hand states, their difference.
        let measured = CartesianState::measure(&self.arm, q, qd);
        let nominal = CartesianState::measure(&self.arm, &sp.q, &sp.qd);
        let dx = measured.minus(&nominal);
        // Stage 2: identification with the new measurement x(k) as the output of phi(k-1).
        match self.previous {
            Some(phi) if self.options.adapt => {
                self.prediction_error = self.rls.update(&phi, &dx);
            }
            Some(phi) => {
                self.prediction_error = dx - self.rls.predict(&phi);
            }
            None => {
                self.start(sp, &un)?;
                self.prediction_error = SVector::zeros();
            }
        }
        // Stage 3: one-step optimal perturbation control, then saturation.
        if self.options.schedule_input {
            self.input_map = self.input_map_at(&sp.q)?;
        }
        let du = self.optimal_correction(&dx);
        let (torque, saturated) = saturate(&self.arm, q, qd, &(un + du));
        let applied = torque - un;
        let mut phi = SVector::<f64, REGRESSOR_DIM>::zeros();
        phi.fixed_rows_mut::<12>(0).copy_from(&dx);
        phi.fixed_rows_mut::<6>(12).copy_from(&(self.input_map * applied));
        phi[18] = 1.0;
        self.previous = Some(phi);
        self.error = dx;
        self.correction = applied;
        self.steps += 1;
        if torque.iter().any(|v| !v.is_finite()) {
            return Err(Error::Singular {
                what: "the adaptive control law",
                detail: format!("non-finite torque at step {}; the estimates diverged", self.steps),
            });
        }
        Ok(StepOutput { torque, nominal: un, saturated })
    }

    fn reset(&mut self) {
        self.previous = None;
        self.error = SVector::zeros();
        self.prediction_error = SVector::zeros();
        self.correction = Joints::zeros();
        self.input_map = Matrix6::identity();
        self.ill_conditioned_steps = 0;
        self.steps = 0;
    }
}
