//! The Cartesian state of the hand, eq. (5.12), measured from joint
//! positions and velocities (eqs. 2.4b, 2.15), and its perturbation about
//! the nominal state.
//!
//! The perturbation is delta x = (p - p_n, e, v - v_n, Omega - Omega_n)
//! with e the rotation vector that takes the nominal hand rotation R_n to
//! the measured R (R = exp(\[e\]x) R_n, world frame). Where Euler angles are
//! defined, e = E(Phi_n) delta Phi to first order (eq. 2.12); unlike
//! delta Phi it stays defined at beta = +-90 deg, where M(Phi) of eq. (5.3)
//! divides by cos(beta). Differentiating R = exp(\[e\]x) R_n to first order
//! gives de/dt = delta Omega + Omega_n x e (used by [`super::linearize`]).

use nalgebra::{Matrix3, SVector, Vector3};

use crate::limits::Joints;
use crate::pose::rotation_error;
use crate::robot::Arm;

/// Dimension of the state, 2n for n = 6 joints.
pub const STATE_DIM: usize = 12;

/// Hand position (m), rotation, linear velocity (m/s), angular velocity (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianState {
    /// Hand position p, base frame (m).
    pub p: Vector3<f64>,
    /// Hand rotation R, base frame.
    pub r: Matrix3<f64>,
    /// Linear velocity v = J_v qdot (m/s).
    pub v: Vector3<f64>,
    /// Angular velocity Omega = J_w qdot (rad/s).
    pub w: Vector3<f64>,
}

impl CartesianState {
    /// Measures the state from joint positions and velocities: forward
    /// kinematics and V = J(q) qdot (eq. 2.15, the thesis's stage 1 of Table 5.1).
    pub fn measure<A: Arm + ?Sized>(arm: &A, q: &Joints, qd: &Joints) -> Self {
        let pose = arm.fk(q);
        let vel = arm.jacobian(q) * qd;
        Self {
            p: pose.position,
            r: pose.rotation,
            v: Vector3::new(vel[0], vel[1], vel[2]),
            w: Vector3::new(vel[3], vel[4], vel[5]),
        }
    }

    /// delta x = self - nominal, orientation as the rotation vector from
    /// `nominal.r` to `self.r` (rad).
    pub fn minus(&self, nominal: &CartesianState) -> SVector<f64, STATE_DIM> {
        let e = rotation_error(&nominal.r, &self.r);
        let dp = self.p - nominal.p;
        let dv = self.v - nominal.v;
        let dw = self.w - nominal.w;
        SVector::<f64, STATE_DIM>::from_column_slice(&[
            dp.x, dp.y, dp.z, e.x, e.y, e.z, dv.x, dv.y, dv.z, dw.x, dw.y, dw.z,
        ])
    }
}
