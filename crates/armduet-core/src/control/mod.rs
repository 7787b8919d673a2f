//! Resolved-motion adaptive control in Cartesian space (thesis Chapter 5)
//! and the baselines it is compared with, behind one [`Controller`] trait,
//! plus a Runge-Kutta plant on the model's own forward dynamics.
//!
//! A controller is called once per servo period T with the nominal set point
//! of instant k (joint position, velocity, acceleration from the planner) and
//! the measured joint position and velocity; it returns the joint torques to
//! hold over [kT, (k+1)T), saturated by the torque envelope of eq. (3.23).
//! [`Controller::step`] does not allocate.
//!
//! Orientation. The thesis's state (eq. 5.12) carries the Euler angles Phi,
//! whose rate map M(Phi) (eq. 5.3) has sec(beta) and is singular at
//! beta = +-90 deg, exactly where the thesis line starts (Table 6.1). This
//! module keeps the state's dimension and meaning but measures the
//! orientation error as the rotation vector from the nominal to the measured
//! hand rotation (world frame), and the angular part of the velocity as
//! Omega (already in eq. 5.12). The error is then defined everywhere, equals
//! delta Phi mapped by E(Phi) to first order where Euler angles are defined
//! (eq. 2.12), and its kinematics is d/dt e = delta Omega + Omega_n x e,
//! with no sec(beta) (see [`state`]).

pub mod adaptive;
pub mod adaptive_options;
pub mod baselines;
pub mod linearize;
pub mod link_tracking;
pub mod ops;
pub mod plant;
pub mod rls;
pub mod state;
pub mod tracking;
pub mod tuning;

use crate::error::{ensure_finite, Error, Result};
use crate::limits::Joints;
use crate::robot::Arm;

pub use adaptive::AdaptiveController;
pub use adaptive_options::{AdaptiveOptions, GainModel};
pub use baselines::{ComputedTorque, Feedforward, JointPd};
pub use link_tracking::link_tracking_error;
pub use plant::{reference_from_positions, run_closed_loop, PayloadChange, Rk4Plant, RunRecord};
pub use state::{CartesianState, STATE_DIM};
pub use tracking::{tracking_error, tracking_errors};
pub use tuning::{tune_baseline, Baseline, BaselineTuning};

/// A nominal set point at servo instant k (rad, rad/s, rad/s^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetPoint {
    /// Joint positions q_n(k).
    pub q: Joints,
    /// Joint velocities qdot_n(k).
    pub qd: Joints,
    /// Joint accelerations qddot_n(k).
    pub qdd: Joints,
}

/// What one control cycle produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutput {
    /// Torques to apply over the next period, after saturation (N m).
    pub torque: Joints,
    /// Nominal (feedforward) torques u_n(k) of eq. (5.6) (N m).
    pub nominal: Joints,
    /// Torques clipped by the envelope: bit i set if joint i was saturated.
    pub saturated: u8,
}

/// A joint-torque controller stepped once per servo period.
pub trait Controller: std::fmt::Debug + Send + Sync {
    /// A short name ("adaptive", "feedforward", "pd", "computed_torque").
    fn name(&self) -> &'static str;

    /// One control cycle at servo instant k: nominal set point `sp`,
    /// measured `q` (rad) and `qd` (rad/s). Allocation-free.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if a measurement or set point is NaN/infinite.
    fn step(&mut self, sp: &SetPoint, q: &Joints, qd: &Joints) -> Result<StepOutput>;

    /// Forgets the history: the next step is a first step again.
    fn reset(&mut self);
}

/// Checks the inputs of a control cycle.
pub(crate) fn check_inputs(sp: &SetPoint, q: &Joints, qd: &Joints) -> Result<()> {
    ensure_finite("q", q.as_slice())?;
    ensure_finite("qd", qd.as_slice())?;
    ensure_finite("setpoint.q", sp.q.as_slice())?;
    ensure_finite("setpoint.qd", sp.qd.as_slice())?;
    ensure_finite("setpoint.qdd", sp.qdd.as_slice())
}

/// Clips `tau` to the arm's torque limits at (q, qdot), eq. (3.23); returns
/// the clipped torques and a bit mask of saturated joints.
pub fn saturate<A: Arm + ?Sized>(arm: &A, q: &Joints, qd: &Joints, tau: &Joints) -> (Joints, u8) {
    let (lo, hi) = arm.torque_limits(q, qd);
    let mut out = *tau;
    let mut mask = 0u8;
    for i in 0..6 {
        if out[i] > hi[i] {
            out[i] = hi[i];
            mask |= 1 << i;
        } else if out[i] < lo[i] {
            out[i] = lo[i];
            mask |= 1 << i;
        }
    }
    (out, mask)
}

/// Checks that a number is finite and positive.
pub(crate) fn positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter { name: name.to_string(), detail: format!("must be finite and > 0, got {value}") })
    }
}
