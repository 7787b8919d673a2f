//! Serial chains in standard Denavit-Hartenberg form:
//! A_i = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), frame i at the end of link i.
//!
//! Kinematics here are generic (any six revolute joints); the PUMA 560 adds
//! its closed forms on top in [`crate::puma560`].

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::limits::Joints;
use crate::pose::Pose;

/// One standard-DH link (lengths in m, angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhLink {
    /// Link length a_i along x_i (m).
    pub a: f64,
    /// Link twist alpha_i about x_i (rad).
    pub alpha: f64,
    /// Link offset d_i along z_{i-1} (m).
    pub d: f64,
    /// Constant added to the joint variable: theta_i = q_i + offset_i (rad).
    pub offset: f64,
}

/// sin and cos of a link twist, exact for the usual twists 0 and +-90 deg
/// (which also saves two libm calls per use).
#[inline]
pub fn twist_sin_cos(alpha: f64) -> (f64, f64) {
    use std::f64::consts::FRAC_PI_2;
    if alpha == 0.0 {
        (0.0, 1.0)
    } else if alpha == FRAC_PI_2 {
        (1.0, 0.0)
    } else if alpha == -FRAC_PI_2 {
        (-1.0, 0.0)
    } else {
        alpha.sin_cos()
    }
}

impl DhLink {
    /// Rotation of frame i in frame i-1, Rz(theta) Rx(alpha).
    #[inline]
    pub fn rotation(&self, q: f64) -> Matrix3<f64> {
        let (st, ct) = (q + self.offset).sin_cos();
        let (sa, ca) = twist_sin_cos(self.alpha);
        Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca)
    }

    /// Origin of frame i in frame i-1.
    #[inline]
    pub fn translation(&self, q: f64) -> Vector3<f64> {
        let (st, ct) = (q + self.offset).sin_cos();
        Vector3::new(self.a * ct, self.a * st, self.d)
    }

    /// Origin of frame i seen from origin i-1, expressed in frame i:
    /// p*_i = (a_i, d_i sin alpha_i, d_i cos alpha_i). Independent of q.
    #[inline]
    pub fn offset_in_own_frame(&self) -> Vector3<f64> {
        let (sa, ca) = twist_sin_cos(self.alpha);
        Vector3::new(self.a, self.d * sa, self.d * ca)
    }
}

/// A chain of six revolute standard-DH links.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhChain {
    /// Links 1..6.
    pub links: [DhLink; 6],
}

impl DhChain {
    /// Frames 0..6 in the base frame (frame 0 is the identity).
    pub fn frames(&self, q: &Joints) -> [Pose; 7] {
        let mut frames = [Pose::identity(); 7];
        for i in 0..6 {
            let link = &self.links[i];
            let prev = frames[i];
            frames[i + 1] = Pose {
                position: prev.position + prev.rotation * link.translation(q[i]),
                rotation: prev.rotation * link.rotation(q[i]),
            };
        }
        frames
    }

    /// Pose of frame 6 in the base frame, by the product A_1 ... A_6.
    pub fn fk(&self, q: &Joints) -> Pose {
        self.frames(q)[6]
    }

    /// Geometric Jacobian at the origin of frame 6, in the base frame, eq. (2.6):
    /// column i is (z_{i-1} x (p - p_{i-1}), z_{i-1}); rows are (v, Omega).
    pub fn jacobian(&self, q: &Joints) -> Matrix6<f64> {
        let frames = self.frames(q);
        let p = frames[6].position;
        let mut j = Matrix6::zeros();
        for i in 0..6 {
            let z = frames[i].rotation.column(2).into_owned();
            let lin = z.cross(&(p - frames[i].position));
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        j
    }

    /// Jdot(q, qdot) qdot: the hand's linear and angular acceleration (base frame)
    /// when qddot = 0, eq. (2.7). Computed by propagating velocities outward
    /// rather than by differentiating J, which costs one pass.
    pub fn jdot_qdot(&self, q: &Joints, qd: &Joints) -> Vector6<f64> {
        let frames = self.frames(q);
        let mut omega = Vector3::zeros(); // angular velocity of frame i-1
        let mut omega_dot = Vector3::zeros();
        let mut acc = Vector3::zeros(); // linear acceleration of origin i-1
        for i in 0..6 {
            let z = frames[i].rotation.column(2).into_owned();
            let omega_next = omega + z * qd[i];
            // z_{i-1} turns with frame i-1: d/dt z = omega_{i-1} x z.
            let omega_dot_next = omega_dot + omega.cross(&z) * qd[i];
            let r = frames[i + 1].position - frames[i].position;
            acc += omega_dot_next.cross(&r) + omega_next.cross(&omega_next.cross(&r));
            omega = omega_next;
            omega_dot = omega_dot_next;
        }
        Vector6::new(acc.x, acc.y, acc.z, omega_dot.x, omega_dot.y, omega_dot.z)
    }
}
