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

use super::adaptive_options::{AdaptiveOptions, GainModel};
use super::linearize::{discretise, perturbation_jacobians, InputMatrix};
use super::rls::Rls;
use super::state::{CartesianState, STATE_DIM};
use super::{check_inputs, saturate, Controller, SetPoint, StepOutput};

/// Regressor length 3n + 1 of eq. (5.29) for n = 6.
pub const REGRESSOR_DIM: usize = 19;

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
