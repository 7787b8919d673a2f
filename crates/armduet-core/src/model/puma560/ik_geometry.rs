//! The position part of the PUMA's inverse kinematics (Appendix D):
//! what all branches of one target pose share, then joints 1-3 and R36 per
//! (ARM, ELBOW) branch.

use nalgebra::{Matrix3, Vector3};

use super::{Puma560, A2, A3, D2, D4, D6};
use crate::error::{Error, Result};
use crate::model::trig::sin_cos;
use crate::pose::{wrap_angle, Pose};

/// The parts of Appendix D shared by all branches of one pose: the elbow
/// angle's cosine is the same for all four (ARM, ELBOW) pairs (ARM only flips
/// the sign of X), q3 and q2 differ by the sign of one angle, and R03 needs
/// only q1 and q2 + q3.
#[derive(Debug, Clone, Copy)]
pub(super) struct ArmGeometry {
    w: Vector3<f64>,
    r_xy: f64,
    phi: f64,
    rel_angle: f64,
    shoulder: f64,
}

impl ArmGeometry {
    pub(super) fn of(target: &Pose) -> Result<Self> {
        let a = target.rotation.column(2).into_owned();
        let w = target.position - a * D6;
        if let Some((reason, distance)) = Puma560::reach_violation(&w) {
            return Err(Error::Unreachable { reason, distance });
        }
        let l3 = A3.hypot(D4);
        let r_xy = (w.x * w.x + w.y * w.y - D2 * D2).max(0.0).sqrt();
        let cos_rel = ((r_xy * r_xy + w.z * w.z - A2 * A2 - l3 * l3) / (2.0 * A2 * l3)).clamp(-1.0, 1.0);
        let sin_rel_abs = (1.0 - cos_rel * cos_rel).max(0.0).sqrt();
        Ok(Self {
            w,
            r_xy,
            phi: D4.atan2(A3),
            rel_angle: sin_rel_abs.atan2(cos_rel),
            shoulder: (l3 * sin_rel_abs).atan2(A2 + l3 * cos_rel),
        })
    }

    /// The parts of one ARM branch that both ELBOW branches share: X = -ARM
    /// r, q1 and its (sin, cos), and the direction atan2(-Z, X) of the wrist
    /// in the arm plane.
    pub(super) fn arm_branch(&self, arm: i8) -> ArmSide {
        let w = &self.w;
        // Joint 1: C1 wx + S1 wy = X and -S1 wx + C1 wy = d2, with X = -ARM r.
        let x = -f64::from(arm) * self.r_xy;
        let q1 = (x * w.y - D2 * w.x).atan2(x * w.x + D2 * w.y);
        let (s1, c1) = sin_cos(q1);
        ArmSide { arm, q1, s1, c1, direction: (-w.z).atan2(x) }
    }

    /// Joints 1-3 of one (ARM, ELBOW) branch and R36 = R03^T R.
    pub(super) fn position_branch(&self, side: &ArmSide, target: &Pose, elbow: i8) -> ([f64; 3], Matrix3<f64>) {
        let (q1, s1, c1) = (side.q1, side.s1, side.c1);
        // Joints 2, 3: the planar two-link problem in (X, -Z) with links a2 and
        // L3 = |(a3, d4)|; ELBOW above (+1) for a right arm is the negative relative angle.
        let sign = -f64::from(side.arm) * f64::from(elbow);
        let q3 = sign * self.rel_angle + self.phi;
        let q2 = side.direction - sign * self.shoulder;
        let (s23, c23) = sin_cos(q2 + q3);
        // R03 = Rz(q1) Rx(-90) Rz(q2 + q3) Rx(90).
        let r03 = Matrix3::new(c1 * c23, -s1, c1 * s23, s1 * c23, c1, s1 * s23, -s23, 0.0, c23);
        ([wrap_angle(q1), wrap_angle(q2), wrap_angle(q3)], r03.transpose() * target.rotation)
    }
}

/// What both ELBOW branches of one ARM branch share (see `ArmGeometry::arm_branch`).
#[derive(Debug, Clone, Copy)]
pub(super) struct ArmSide {
    arm: i8,
    q1: f64,
    s1: f64,
    c1: f64,
    direction: f64,
}
