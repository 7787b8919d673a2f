//! The straight line of eqs. (3.1)-(3.2) and (3.31), and IK along it.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::pose::{angular_velocity_map, rotation_error, rotation_from_euler, EulerTrig, Pose};
use crate::robot::{Arm, Configuration};

/// How the orientation moves along the line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Orientation {
    /// Euler angles interpolated linearly in lambda, eq. (3.2) (the thesis's choice).
    #[default]
    Euler,
    /// Rotation about one fixed axis at a rate proportional to lambda
    /// (spherical linear interpolation of the end rotations).
    Slerp,
}

/// A straight hand path from `start` to `end`: p(lambda) = p0 + lambda (p1 - p0)
/// and an orientation that reaches the end orientation at lambda = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLine {
    /// Start position (m).
    pub p0: Vector3<f64>,
    /// End position (m).
    pub p1: Vector3<f64>,
    /// Start Euler angles (alpha, beta, gamma) (rad), eq. (2.2).
    pub euler0: Vector3<f64>,
    /// End Euler angles (rad).
    pub euler1: Vector3<f64>,
    /// Orientation interpolation.
    pub orientation: Orientation,
    r0: Matrix3<f64>,
    axis_angle: Vector3<f64>,
}

impl StraightLine {
    /// A line between two poses given as position (m) and Euler angles (rad).
    ///
    /// The Euler angles are taken as given: with the thesis's interpolation,
    /// (0, 90, 90) deg and (10, 90, 100) deg are the same start rotation but
    /// different paths.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite input.
    pub fn new(
        p0: Vector3<f64>,
        euler0: Vector3<f64>,
        p1: Vector3<f64>,
        euler1: Vector3<f64>,
        orientation: Orientation,
    ) -> Result<Self> {
        for (name, v) in
            [("start.position", &p0), ("start.euler", &euler0), ("end.position", &p1), ("end.euler", &euler1)]
        {
            crate::error::ensure_finite(name, v.as_slice())?;
        }
        let r0 = rotation_from_euler(euler0);
        let r1 = rotation_from_euler(euler1);
        Ok(Self { p0, p1, euler0, euler1, orientation, r0, axis_angle: rotation_error(&r0, &r1) })
    }

    /// Length of the line (m).
    pub fn length(&self) -> f64 {
        (self.p1 - self.p0).norm()
    }

    /// The rotation angle between the end orientations (rad).
    pub fn rotation_angle(&self) -> f64 {
        self.axis_angle.norm()
    }

    /// The reversed line (for the backward search, Algorithm BW).
    pub fn reversed(&self) -> Self {
        Self::new(self.p1, self.euler1, self.p0, self.euler0, self.orientation).expect("finite")
    }

    /// Euler angles at lambda, eq. (3.2) (for slerp: those of the interpolated rotation, continuous in lambda).
    pub fn euler_at(&self, lambda: f64) -> Vector3<f64> {
        match self.orientation {
            Orientation::Euler => self.euler0 + (self.euler1 - self.euler0) * lambda,
            Orientation::Slerp => crate::pose::euler_from_rotation_near(
                &self.rotation_at(lambda),
                Some(self.euler0 + (self.euler1 - self.euler0) * lambda),
            ),
        }
    }

    /// Rotation at lambda.
    pub fn rotation_at(&self, lambda: f64) -> Matrix3<f64> {
        match self.orientation {
            Orientation::Euler => rotation_from_euler(self.euler_at(lambda)),
            Orientation::Slerp => nalgebra::Rotation3::new(self.axis_angle * lambda).into_inner() * self.r0,
        }
    }

    /// The pose at lambda, eq. (3.31).
    pub fn pose_at(&self, lambda: f64) -> Pose {
        Pose { position: self.p0 + (self.p1 - self.p0) * lambda, rotation: self.rotation_at(lambda) }
    }

    /// d(p, theta)/d lambda at lambda: the hand's linear velocity and angular
    /// velocity (base frame) per unit rate of lambda. For Euler interpolation
    /// the angular part is E(Phi) (Phi1 - Phi0), eq. (2.12).
    pub fn tangent(&self, lambda: f64) -> Vector6<f64> {
        let dp = self.p1 - self.p0;
        let w = match self.orientation {
            Orientation::Euler => angular_velocity_map(self.euler_at(lambda)) * (self.euler1 - self.euler0),
            Orientation::Slerp => self.axis_angle,
        };
        Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z)
    }

    /// [`Self::pose_at`] and [`Self::tangent`] at one lambda, bit for bit the
    /// same values, with the Euler angles' sines and cosines taken once (the
    /// branch scan needs both at every sample): R of eq. (2.2) as
    /// [`rotation_from_euler`] forms it and E(Phi) of eq. (2.12) as
    /// [`angular_velocity_map`] does.
    pub fn pose_and_tangent(&self, lambda: f64) -> (Pose, Vector6<f64>) {
        let Orientation::Euler = self.orientation else {
            return (self.pose_at(lambda), self.tangent(lambda));
        };
        let trig = EulerTrig::of(self.euler_at(lambda));
        let (rotation, map) = (trig.rotation(), trig.angular_velocity_map());
        let dp = self.p1 - self.p0;
        let w = map * (self.euler1 - self.euler0);
        let position = self.p0 + dp * lambda;
        (Pose { position, rotation }, Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z))
    }

    /// Distance (m) of a point from the segment, and the lambda of its
    /// projection clamped to [0, 1].
    pub fn distance(&self, p: &Vector3<f64>) -> (f64, f64) {
        let d = self.p1 - self.p0;
        let lambda = if d.norm_squared() > 0.0 { projection_fraction(&self.p0, &self.p1, p) } else { 0.0 };
        ((p - (self.p0 + d * lambda)).norm(), lambda)
    }
}

/// The fraction lambda in [0, 1] of the projection of `p` on the segment
/// `a` -> `b` (clamped to its ends; NaN for a zero-length segment).
pub fn projection_fraction(a: &Vector3<f64>, b: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
    ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0)
}

/// Inverse kinematics along a line on one configuration branch, continuous in
/// the joint angles (each joint unwrapped to the value nearest the reference).
#[derive(Debug, Clone, Copy)]
pub struct BranchIk<'a, A: Arm + ?Sized> {
    /// The arm.
    pub arm: &'a A,
    /// The line.
    pub line: &'a StraightLine,
    /// The configuration flags kept along the line.
    pub config: Configuration,
}

impl<A: Arm + ?Sized> BranchIk<'_, A> {
    /// q(lambda) on the branch, each joint within pi of `reference`.
    ///
    /// # Errors
    /// [`Error::Unreachable`] where the line leaves the workspace.
    pub fn q_at(&self, lambda: f64, reference: &Joints) -> Result<Joints> {
        self.q_at_pose(&self.line.pose_at(lambda), reference)
    }

    /// q on the branch at a pose of the line (`pose_at` of some lambda),
    /// each joint within pi of `reference`.
    ///
    /// # Errors
    /// [`Error::Unreachable`] where the pose is out of the workspace.
    pub fn q_at_pose(&self, pose: &Pose, reference: &Joints) -> Result<Joints> {
        let b = self.arm.ik_branch(pose, self.config, Some(reference))?;
        Ok(unwrap_near(&b.q, reference))
    }

    /// dq/dlambda = J^-1 tangent(lambda) at q.
    ///
    /// # Errors
    /// [`Error::Singular`] where the Jacobian is singular.
    pub fn dq_dlambda(&self, lambda: f64, q: &Joints) -> Result<Joints> {
        let j = self.arm.jacobian(q);
        j.lu().solve(&self.line.tangent(lambda)).filter(|v| v.iter().all(|x| x.is_finite())).ok_or_else(|| {
            Error::Singular {
                what: "the Jacobian",
                detail: format!("at lambda = {lambda:.9}, q = {:?} rad", q.as_slice()),
            }
        })
    }
}

/// Each joint of `q` moved by a multiple of 2 pi to lie within pi of `reference`.
pub fn unwrap_near(q: &Joints, reference: &Joints) -> Joints {
    Joints::from_fn(|i, _| reference[i] + crate::pose::wrap_angle(q[i] - reference[i]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn pose_and_tangent_equal_pose_at_and_tangent_bit_for_bit() {
        // Exact equality: the branch scan's samples must not depend on which
        // of the two ways computed them (the thesis plans are pinned bit for bit).
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        let mut v = || Vector3::from_fn(|_, _| rng.random_range(-4.0..4.0));
        for orientation in [Orientation::Euler, Orientation::Slerp] {
            for _ in 0..200 {
                let line = StraightLine::new(v(), v(), v(), v(), orientation).expect("finite");
                for k in 0..=16 {
                    let lambda = k as f64 / 16.0;
                    let (pose, tangent) = line.pose_and_tangent(lambda);
                    let want = line.pose_at(lambda);
                    let bits = |m: &[f64]| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(pose.position.as_slice()), bits(want.position.as_slice()));
                    assert_eq!(bits(pose.rotation.as_slice()), bits(want.rotation.as_slice()));
                    assert_eq!(bits(tangent.as_slice()), bits(line.tangent(lambda).as_slice()));
                }
            }
        }
    }
}
