//! The baselines the adaptive controller is compared with on the same runs:
//! nominal feedforward alone, joint-space PD on top of the feedforward, and
//! computed torque with PD. All use the same believed payload and the same
//! saturation as the adaptive controller.

use crate::dynamics::Payload;
use crate::error::Result;
use crate::limits::Joints;
use crate::robot::Arm;

use super::{check_inputs, positive, saturate, Controller, SetPoint, StepOutput};

/// u = u_n(k), the Newton-Euler torques of the set point (eq. 5.6), open loop.
#[derive(Debug, Clone)]
pub struct Feedforward<A: Arm + Clone> {
    arm: A,
    payload: Payload,
}

impl<A: Arm + Clone> Feedforward<A> {
    /// Feedforward with the believed `payload`.
    pub fn new(arm: A, payload: Payload) -> Self {
        Self { arm, payload }
    }
}

impl<A: Arm + Clone> Controller for Feedforward<A> {
    fn name(&self) -> &'static str {
        "feedforward"
    }
    fn step(&mut self, sp: &SetPoint, q: &Joints, qd: &Joints) -> Result<StepOutput> {
        check_inputs(sp, q, qd)?;
        let un = self.arm.inverse_dynamics(&sp.q, &sp.qd, &sp.qdd, &self.payload);
        let (torque, saturated) = saturate(&self.arm, q, qd, &un);
        Ok(StepOutput { torque, nominal: un, saturated })
    }
    fn reset(&mut self) {}
}

/// u = u_n + Kp (q_n - q) + Kd (qdot_n - qdot), independent joint gains.
#[derive(Debug, Clone)]
pub struct JointPd<A: Arm + Clone> {
    arm: A,
    payload: Payload,
    /// Proportional gains (N m / rad).
    pub kp: Joints,
    /// Derivative gains (N m s / rad).
    pub kd: Joints,
}

impl<A: Arm + Clone> JointPd<A> {
    /// Gains from a bandwidth: Kp_i = D_ii(q0) omega^2, Kd_i = 2 zeta omega D_ii(q0),
    /// the critically damped (zeta = 1) second-order loop of each joint seen
    /// with the inertia of `q0` (the start of the motion).
    ///
    /// # Errors
    /// [`crate::error::Error::InvalidParameter`] if omega or zeta is not positive.
    pub fn tuned(arm: A, payload: Payload, q0: &Joints, omega: f64, zeta: f64) -> Result<Self> {
        positive("omega", omega)?;
        positive("zeta", zeta)?;
        let d = arm.mass_matrix(q0, &payload);
        let kp = Joints::from_fn(|i, _| d[(i, i)] * omega * omega);
        let kd = Joints::from_fn(|i, _| d[(i, i)] * 2.0 * zeta * omega);
        Ok(Self { arm, payload, kp, kd })
    }
}

impl<A: Arm + Clone> Controller for JointPd<A> {
    fn name(&self) -> &'static str {
        "pd"
    }
    fn step(&mut self, sp: &SetPoint, q: &Joints, qd: &Joints) -> Result<StepOutput> {
        check_inputs(sp, q, qd)?;
        let un = self.arm.inverse_dynamics(&sp.q, &sp.qd, &sp.qdd, &self.payload);
        let u = un + self.kp.component_mul(&(sp.q - q)) + self.kd.component_mul(&(sp.qd - qd));
        let (torque, saturated) = saturate(&self.arm, q, qd, &u);
        Ok(StepOutput { torque, nominal: un, saturated })
    }
    fn reset(&mut self) {}
}

/// Computed torque: u = D(q) (qddot_n + Kp e + Kd edot) + h(q, qdot) + c(q),
/// e = q_n - q, with the model's D, h, c at the measured state and the
/// believed payload.
#[derive(Debug, Clone)]
pub struct ComputedTorque<A: Arm + Clone> {
    arm: A,
    payload: Payload,
    /// omega^2 (1/s^2).
    pub kp: f64,
    /// 2 zeta omega (1/s).
    pub kd: f64,
}

impl<A: Arm + Clone> ComputedTorque<A> {
    /// Error dynamics e'' + 2 zeta omega e' + omega^2 e = 0 when the model is exact.
    ///
    /// # Errors
    /// [`crate::error::Error::InvalidParameter`] if omega or zeta is not positive.
    pub fn new(arm: A, payload: Payload, omega: f64, zeta: f64) -> Result<Self> {
        positive("omega", omega)?;
        positive("zeta", zeta)?;
        Ok(Self { arm, payload, kp: omega * omega, kd: 2.0 * zeta * omega })
    }
}

impl<A: Arm + Clone> Controller for ComputedTorque<A> {
    fn name(&self) -> &'static str {
        "computed_torque"
    }
    fn step(&mut self, sp: &SetPoint, q: &Joints, qd: &Joints) -> Result<StepOutput> {
        check_inputs(sp, q, qd)?;
        let un = self.arm.inverse_dynamics(&sp.q, &sp.qd, &sp.qdd, &self.payload);
        let a = sp.qdd + (sp.q - q) * self.kp + (sp.qd - qd) * self.kd;
        // D(q) a + h + c in one Newton-Euler pass: the inverse dynamics at the measured state.
        let u = self.arm.inverse_dynamics(q, qd, &a, &self.payload);
        let (torque, saturated) = saturate(&self.arm, q, qd, &u);
        Ok(StepOutput { torque, nominal: un, saturated })
    }
    fn reset(&mut self) {}
}
