//! A general serial chain of six revolute joints.
//!
//! Each joint is a fixed transform (its origin, as URDF gives it: xyz and
//! roll-pitch-yaw) followed by a rotation about a fixed axis. Standard and
//! modified Denavit-Hartenberg tables are constructors of the same thing.
//!
//! Internally every axis is turned onto the z axis of its joint frame (a
//! constant rotation Q_i with Q_i e_z = axis is folded into the fixed
//! transforms), so that a joint's motion is the cheap Rz(theta). The frames
//! this produces are the *body frames* B_i: origin on axis i, z along it,
//! turning with link i. Each link also has a *link frame* L_i = B_i A_i, the
//! frame its description uses (the DH frame i for a DH table, the URDF
//! link frame for a URDF): inertias are given there and
//! [`SerialChain::link_frames`] reports those.
//!
//! Units: m, rad. All poses in the base frame unless said otherwise.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::model::fixed_rotation::FixedRotation;
use crate::pose::Pose;

/// One revolute joint as a description gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSpec {
    /// Pose of the joint frame (before its rotation) in the previous link's
    /// frame (the base frame for joint 1).
    pub origin: Pose,
    /// Rotation axis in the joint frame (any non-zero length; normalised).
    pub axis: Vector3<f64>,
    /// theta = q + offset (rad): the joint angle the description measures.
    pub offset: f64,
    /// Pose of link i's frame in the joint's moving frame (the joint frame
    /// turned by theta about the axis). Identity for URDF; S_i = Tz(d) Tx(a)
    /// Rx(alpha) for a standard DH link.
    pub link_frame: Pose,
}

/// Six revolute joints in canonical form (see the module documentation).
///
/// Build it with [`SerialChain::new`] or [`SerialChain::assemble`]: the
/// fixed rotations are specialised there, so the description is read-only
/// afterwards (the accessors below); a changed chain is a new `assemble`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SerialChain {
    /// X_i: pose of joint frame i (z along the axis) in body frame i-1 (the base for i = 1).
    joints: [Pose; 6],
    /// theta_i = q_i + offset_i (rad).
    offsets: [f64; 6],
    /// A_i: link frame i in body frame i.
    link_in_body: [Pose; 6],
    /// The hand (tool) frame in body frame 6.
    tip: Pose,
    /// X_i's rotation in the form that applies it cheapest.
    fixed: [FixedRotation; 6],
    tip_rotation: FixedRotation,
}

/// A rotation Q with Q e_z = `axis` (unit), exact for the coordinate axes.
fn align_z_to(axis: &Vector3<f64>) -> Matrix3<f64> {
    let exact = |v: Vector3<f64>| (axis - v).abs().max() == 0.0;
    if exact(Vector3::z()) {
        return Matrix3::identity();
    }
    if exact(-Vector3::z()) {
        return Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
    }
    if exact(Vector3::x()) {
        return Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);
    }
    if exact(-Vector3::x()) {
        return Matrix3::new(0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0);
    }
    if exact(Vector3::y()) {
        return Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0);
    }
    if exact(-Vector3::y()) {
        return Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    }
    // x: the coordinate axis least aligned with `axis`, made orthogonal to it.
    let pick = if axis.x.abs() <= axis.y.abs() && axis.x.abs() <= axis.z.abs() {
        Vector3::x()
    } else if axis.y.abs() <= axis.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let x = (pick - axis * axis.dot(&pick)).normalize();
    let y = axis.cross(&x);
    Matrix3::from_columns(&[x, y, *axis])
}

/// Rotation R_z(theta) applied on the right of `r` (columns 0 and 1 mix).
#[inline(always)]
pub(crate) fn turn_z(r: &mut Matrix3<f64>, s: f64, c: f64) {
    for row in 0..3 {
        let x = r[(row, 0)];
        let y = r[(row, 1)];
        r[(row, 0)] = c * x + s * y;
        r[(row, 1)] = c * y - s * x;
    }
}

impl SerialChain {
    /// X_i: the pose of joint frame i (z along its axis) in body frame i-1
    /// (the base for i = 1).
    pub fn joints(&self) -> &[Pose; 6] {
        &self.joints
    }

    /// The joint offsets: theta_i = q_i + offset_i (rad).
    pub fn offsets(&self) -> &[f64; 6] {
        &self.offsets
    }

    /// A_i: link frame i in body frame i.
    pub fn link_in_body(&self) -> &[Pose; 6] {
        &self.link_in_body
    }

    /// The hand (tool) frame in body frame 6.
    pub fn tip(&self) -> &Pose {
        &self.tip
    }

    /// A chain from six joint descriptions and the hand frame in link 6's frame.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `joint[i]` when an axis is zero or
    /// not finite, or a pose is not finite.
    pub fn new(specs: &[JointSpec; 6], tip_in_link6: Pose) -> Result<Self> {
        let mut joints = [Pose::identity(); 6];
        let mut link_in_body = [Pose::identity(); 6];
        let mut offsets = [0.0; 6];
        // Pose of the previous link frame in the previous body frame (identity for the base).
        let mut prev_link = Pose::identity();
        for (i, s) in specs.iter().enumerate() {
            let finite = s.axis.iter().all(|v| v.is_finite())
                && s.offset.is_finite()
                && [&s.origin, &s.link_frame]
                    .iter()
                    .all(|p| p.position.iter().chain(p.rotation.iter()).all(|v| v.is_finite()));
            let n = s.axis.norm();
            if !finite || n < 1e-12 {
                return Err(Error::InvalidParameter {
                    name: format!("joint[{}]", i + 1),
                    detail: format!("axis {:?} must be finite and non-zero, poses finite", s.axis.as_slice()),
                });
            }
            let axis = s.axis / n;
            let q = align_z_to(&axis);
            // Joint frame i (z along the axis) in body frame i-1: the origin is
            // given in link frame i-1 = B_{i-1} A_{i-1}.
            let mut x = prev_link.compose(&s.origin);
            x.rotation *= q;
            joints[i] = x;
            // The moving joint frame M_i = B_i Q^T; link frame L_i = M_i link_frame.
            let qt = Pose { position: Vector3::zeros(), rotation: q.transpose() };
            link_in_body[i] = qt.compose(&s.link_frame);
            prev_link = link_in_body[i];
            offsets[i] = s.offset;
        }
        let tip = prev_link.compose(&tip_in_link6);
        Ok(Self::assemble(joints, offsets, link_in_body, tip))
    }

    /// A chain already in canonical form.
    pub fn assemble(joints: [Pose; 6], offsets: [f64; 6], link_in_body: [Pose; 6], tip: Pose) -> Self {
        Self {
            joints,
            offsets,
            link_in_body,
            tip,
            fixed: std::array::from_fn(|i| FixedRotation::of(&joints[i].rotation)),
            tip_rotation: FixedRotation::of(&tip.rotation),
        }
    }

    /// X_i's rotation, specialised (see [`FixedRotation`]).
    #[inline(always)]
    pub(crate) fn fixed_rotation(&self, i: usize) -> &FixedRotation {
        &self.fixed[i]
    }

    /// (sin, cos) of theta_i = q_i + offset_i.
    #[inline(always)]
    pub(crate) fn joint_sin_cos(&self, q: &Joints) -> ([f64; 6], [f64; 6]) {
        crate::model::trig::sin_cos_6(&std::array::from_fn(|i| q[i] + self.offsets[i]))
    }

    /// Body frame i from body frame i-1 (rotation `r`, origin `p`), in place.
    #[inline(always)]
    fn step(&self, i: usize, r: &mut Matrix3<f64>, p: &mut Vector3<f64>, s: f64, c: f64) {
        *p += *r * self.joints[i].position;
        *r = self.fixed[i].right_of(r);
        turn_z(r, s, c);
    }

    /// Body frames B_1..B_6 in the base frame.
    #[inline]
    pub fn body_frames(&self, q: &Joints) -> [Pose; 6] {
        let (s, c) = self.joint_sin_cos(q);
        let mut out = [Pose::identity(); 6];
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        for i in 0..6 {
            self.step(i, &mut r, &mut p, s[i], c[i]);
            out[i] = Pose { position: p, rotation: r };
        }
        out
    }

    /// The hand frame from body frame 6.
    #[inline]
    fn hand_of(&self, b6: &Pose) -> Pose {
        let position = b6.position + b6.rotation * self.tip.position;
        let rotation = self.tip_rotation.right_of(&b6.rotation);
        Pose { position, rotation }
    }

    /// Pose of the hand frame in the base frame.
    #[inline]
    pub fn fk(&self, q: &Joints) -> Pose {
        let (s, c) = self.joint_sin_cos(q);
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        for i in 0..6 {
            self.step(i, &mut r, &mut p, s[i], c[i]);
        }
        self.hand_of(&Pose { position: p, rotation: r })
    }

    /// Frame 0 (the base) and link frames 1..6 in the base frame.
    pub fn link_frames(&self, q: &Joints) -> [Pose; 7] {
        let b = self.body_frames(q);
        let mut out = [Pose::identity(); 7];
        for (i, body) in b.iter().enumerate() {
            out[i + 1] = body.compose(&self.link_in_body[i]);
        }
        out
    }

    /// Points of the arm's drawing at q, base frame (m): the base origin,
    /// then for each joint i its axis point A_i (body origin i), the foot of
    /// the next point on axis i, and so on, ending at the hand origin:
    /// [P0, A1, foot1, A2, foot2, ..., A6, foot6, hand]. For a standard-DH
    /// chain these are frame i-1's origin, the point d_i along z_{i-1}, and
    /// frame i's origin: the links as the DH table draws them.
    pub fn skeleton(&self, q: &Joints) -> [Vector3<f64>; 14] {
        let b = self.body_frames(q);
        let hand = self.hand_of(&b[5]).position;
        let mut out = [Vector3::zeros(); 14];
        for i in 0..6 {
            let a = b[i].position;
            let z = b[i].rotation.column(2).into_owned();
            let next = if i < 5 { b[i + 1].position } else { hand };
            out[1 + 2 * i] = a;
            out[2 + 2 * i] = a + z * (next - a).dot(&z);
        }
        out[13] = hand;
        out
    }

    /// Joint axes at q: (point on the axis, unit direction) in the base frame.
    pub fn axes(&self, q: &Joints) -> [(Vector3<f64>, Vector3<f64>); 6] {
        let b = self.body_frames(q);
        std::array::from_fn(|i| (b[i].position, b[i].rotation.column(2).into_owned()))
    }

    /// Geometric Jacobian (v; Omega) at the hand origin, base frame, eq. (2.6).
    pub fn jacobian(&self, q: &Joints) -> Matrix6<f64> {
        let b = self.body_frames(q);
        let p = self.hand_of(&b[5]).position;
        let mut j = Matrix6::zeros();
        for (i, body) in b.iter().enumerate() {
            let z = body.rotation.column(2).into_owned();
            let lin = z.cross(&(p - body.position));
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        j
    }

    /// Jdot(q, qdot) qdot at the hand origin (m/s^2; rad/s^2), eq. (2.7), by
    /// propagating accelerations from axis point to axis point: a point on
    /// axis i has the same acceleration in link i-1 and link i.
    pub fn jdot_qdot(&self, q: &Joints, qd: &Joints) -> Vector6<f64> {
        let b = self.body_frames(q);
        let hand = self.hand_of(&b[5]).position;
        let mut omega = Vector3::zeros();
        let mut omega_dot = Vector3::zeros();
        let mut acc = Vector3::zeros();
        for i in 0..6 {
            let z = b[i].rotation.column(2).into_owned();
            let omega_next = omega + z * qd[i];
            let omega_dot_next = omega_dot + omega.cross(&z) * qd[i];
            let next = if i < 5 { b[i + 1].position } else { hand };
            let r = next - b[i].position;
            acc += omega_dot_next.cross(&r) + omega_next.cross(&omega_next.cross(&r));
            omega = omega_next;
            omega_dot = omega_dot_next;
        }
        Vector6::new(acc.x, acc.y, acc.z, omega_dot.x, omega_dot.y, omega_dot.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aligned_axes_are_exact_rotations() {
        for a in [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()] {
            let q = align_z_to(&a);
            assert_eq!(q * Vector3::z(), a);
            assert_eq!(q.transpose() * q, Matrix3::identity());
        }
        let a = Vector3::new(0.3, -0.4, 0.5).normalize();
        let q = align_z_to(&a);
        // 1e-15: one normalisation and a cross product of unit vectors.
        assert!((q * Vector3::z() - a).norm() < 1e-15);
        assert!((q.determinant() - 1.0).abs() < 1e-15);
    }
}
