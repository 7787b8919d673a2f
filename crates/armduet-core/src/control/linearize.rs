//! The model's perturbation Jacobians A = df/dx, B = df/du about a nominal
//! set point (eqs. 5.17-5.21) and their discretisation F(0), G(0) (eq. 5.34).
//!
//! The Cartesian equations of motion (5.16) are the joint-space ones,
//! z = (q, qdot), dz/dt = (qdot, D^-1 (u - h - c)) (eq. 5.6), seen through the
//! measurement map x = h(z) of [`super::state`]. To first order
//! delta x = T delta z with T = dh/dz, so A = (T A_z + dT/dt) T^-1 and
//! B = T B_z. A_z comes from central differences of the model's forward
//! dynamics, T and dT/dt from central differences of the measurement map
//! (dT/dt along the nominal motion). This is done once, when the
//! identification starts; the per-cycle step never calls it.

use nalgebra::{Matrix6, SMatrix};

use crate::dynamics::Payload;
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::robot::Arm;

use super::SetPoint;

/// 12 x 12 state matrix.
pub type StateMatrix = SMatrix<f64, 12, 12>;
/// 12 x 6 input matrix.
pub type InputMatrix = SMatrix<f64, 12, 6>;

/// Central-difference step (rad, rad/s): the truncation error h^2 f''' and
/// the rounding error eps/h balance near 1e-5 for O(1) derivatives.
const STEP: f64 = 1e-5;

/// T = dh/dz at (q, qdot): [[J, 0], [d(J qdot)/dq, J]] with J the geometric
/// Jacobian (its angular rows are the derivative of the rotation vector).
fn measurement_jacobian<A: Arm + ?Sized>(arm: &A, q: &Joints, qd: &Joints) -> StateMatrix {
    let j = arm.jacobian(q);
    let mut t = StateMatrix::zeros();
    t.fixed_view_mut::<6, 6>(0, 0).copy_from(&j);
    t.fixed_view_mut::<6, 6>(6, 6).copy_from(&j);
    for c in 0..6 {
        let mut qp = *q;
        let mut qm = *q;
        qp[c] += STEP;
        qm[c] -= STEP;
        let col = (arm.jacobian(&qp) * qd - arm.jacobian(&qm) * qd) / (2.0 * STEP);
        t.fixed_view_mut::<6, 1>(6, c).copy_from(&col);
    }
    // The rotation rows: d/dq of the rotation vector from R(q_n) to R(q) at
    // q_n is J_w, since R(q_n + dq) = exp([J_w dq]x) R(q_n) to first order.
    t
}

/// A = df/dx and B = df/du at the set point with torques `u` (eqs. 5.18-5.21).
///
/// # Errors
/// [`Error::Singular`] if the Jacobian is singular at `sp.q`, or the mass
/// matrix is not positive definite.
pub fn perturbation_jacobians<A: Arm + ?Sized>(
    arm: &A,
    sp: &SetPoint,
    u: &Joints,
    payload: &Payload,
) -> Result<(StateMatrix, InputMatrix)> {
    // A_z = [[0, I], [dqdd/dq, dqdd/dqd]], B_z = [[0], [D^-1]].
    let mut az = StateMatrix::zeros();
    az.fixed_view_mut::<6, 6>(0, 6).copy_from(&Matrix6::identity());
    for c in 0..12 {
        let (mut qp, mut qm, mut vp, mut vm) = (sp.q, sp.q, sp.qd, sp.qd);
        if c < 6 {
            qp[c] += STEP;
            qm[c] -= STEP;
        } else {
            vp[c - 6] += STEP;
            vm[c - 6] -= STEP;
        }
        let col =
            (arm.forward_dynamics(&qp, &vp, u, payload)? - arm.forward_dynamics(&qm, &vm, u, payload)?) / (2.0 * STEP);
        az.fixed_view_mut::<6, 1>(6, c).copy_from(&col);
    }
    let d = arm.mass_matrix(&sp.q, payload);
    let dinv = d.cholesky().ok_or_else(|| Error::Singular {
        what: "the mass matrix D(q)",
        detail: format!("not positive definite at q = {:?} rad", sp.q.as_slice()),
    })?;
    let mut bz = InputMatrix::zeros();
    bz.fixed_view_mut::<6, 6>(6, 0).copy_from(&dinv.inverse());

    let t = measurement_jacobian(arm, &sp.q, &sp.qd);
    let tdot = (measurement_jacobian(arm, &(sp.q + sp.qd * STEP), &(sp.qd + sp.qdd * STEP))
        - measurement_jacobian(arm, &(sp.q - sp.qd * STEP), &(sp.qd - sp.qdd * STEP)))
        / (2.0 * STEP);
    let tinv = t.try_inverse().ok_or_else(|| Error::Singular {
        what: "the hand Jacobian J(q)",
        detail: format!(
            "J is singular at q = {:?} rad; the Cartesian state does not determine the joints",
            sp.q.as_slice()
        ),
    })?;
    Ok(((t * az + tdot) * tinv, t * bz))
}

/// F(0), G(0) of eq. (5.34) from A, B and the period T (s).
///
/// F = I + A T + A^2 T^2 / 2 as printed (5.34a). For G the transcript
/// prints B T + A B T^2 + A^2 B T^3 / 2; the Taylor series of
/// int_0^T exp(A s) ds B, which eq. (5.25) defines, is
/// B T + A B T^2 / 2 + A^2 B T^3 / 6, used here.
pub fn discretise(a: &StateMatrix, b: &InputMatrix, period: f64) -> (StateMatrix, InputMatrix) {
    let a2 = a * a;
    let f = StateMatrix::identity() + a * period + a2 * (period * period / 2.0);
    let g = b * period + a * b * (period * period / 2.0) + a2 * b * (period.powi(3) / 6.0);
    (f, g)
}
