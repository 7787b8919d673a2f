//! The PUMA 560 of the thesis: Appendix A geometry, the closed-form forward
//! kinematics of Appendix B, the analytic inverse kinematics of Appendix D,
//! published inertial and drive parameters, and its torque envelope.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::dh::{DhChain, DhLink};
use crate::dynamics::{drive_torques, ChainModel, Payload, RigidBodyModel};
use crate::error::{Result, Unreachable};
use crate::limits::{JointRanges, Joints, TorqueEnvelope};
pub use crate::model::puma560_data::{cah94_drives, cah94_links, default_envelope};
use crate::pose::{wrap_angle, Pose};
use crate::robot::{Arm, Configuration, IkSolution};
use crate::tolerance::{REACH_SLACK, WRIST_SINGULAR_SIN};
use ik_geometry::ArmGeometry;

mod ik_geometry;

/// Appendix A: a2 (m).
pub const A2: f64 = 0.432;
/// Appendix A: d2, the shoulder offset (m).
pub const D2: f64 = 0.1485;
/// Appendix A: a3 (m).
pub const A3: f64 = -0.02032;
/// Appendix A: d4, the forearm length (m).
pub const D4: f64 = 0.432;
/// Appendix A: d6, wrist centre to hand-frame origin (m).
pub const D6: f64 = 0.0585;

/// Standard gravitational acceleration used by default (m/s^2).
pub const GRAVITY: f64 = 9.81;

/// Appendix A joint ranges (deg). Joint 6 spans +-268 deg as printed there.
pub const RANGE_MIN_DEG: [f64; 6] = [-180.0, -225.0, -45.0, -110.0, -100.0, -268.0];
/// Appendix A joint ranges (deg).
pub const RANGE_MAX_DEG: [f64; 6] = [160.0, 45.0, 225.0, 170.0, 100.0, 268.0];

/// The Appendix A DH table: alpha = (-90, 0, 90, -90, 90, 0) deg, zero offsets.
pub fn thesis_chain() -> DhChain {
    use std::f64::consts::FRAC_PI_2 as H;
    let l = |a: f64, alpha: f64, d: f64| DhLink { a, alpha, d, offset: 0.0 };
    DhChain { links: [l(0.0, -H, 0.0), l(A2, 0.0, D2), l(A3, H, 0.0), l(0.0, -H, D4), l(0.0, H, 0.0), l(0.0, 0.0, D6)] }
}

/// The PUMA 560 with the thesis's geometry.
///
/// Its closed forms (Appendix B forward kinematics, Appendix D inverse
/// kinematics) are fast paths; the same arm as a general chain
/// ([`Puma560::chain_model`], built from the [`RigidBodyModel`] at
/// construction and kept in step by every setter, so the two never disagree)
/// gives the Newton-Euler torques and the composite-rigid-body mass matrix;
/// the DH Newton-Euler of [`Puma560::model`] checks them in the tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Puma560 {
    /// Dynamics (chain, links, drives, gravity): read with [`Puma560::model`],
    /// changed only through the setters, which keep `general` in step.
    model: RigidBodyModel,
    /// Joint ranges.
    pub ranges: JointRanges,
    /// Torque envelope.
    pub envelope: TorqueEnvelope,
    general: ChainModel,
}

impl Default for Puma560 {
    fn default() -> Self {
        Self::new()
    }
}

impl Puma560 {
    /// The thesis's PUMA 560 with CAH94 inertias, rotor inertia included,
    /// friction off, gravity 9.81 m/s^2 along -z of the base frame.
    pub fn new() -> Self {
        Self::from_model(RigidBodyModel {
            chain: thesis_chain(),
            links: cah94_links(),
            drives: cah94_drives(),
            motor_inertia: true,
            friction: false,
            gravity: Vector3::new(0.0, 0.0, -GRAVITY),
        })
    }

    /// The PUMA with rotor inertia, friction and gravity (m/s^2 along -z) set.
    pub fn with_options(motor_inertia: bool, friction: bool, gravity: f64) -> Self {
        let mut p = Self::new();
        p.model.motor_inertia = motor_inertia;
        p.model.friction = friction;
        p.model.gravity = Vector3::new(0.0, 0.0, -gravity);
        p.general = Self::general_of(&p.model);
        p
    }

    /// The PUMA's closed-form kinematics with the dynamics of `model` (its
    /// chain must keep the thesis's geometry for the closed forms to hold;
    /// [`Puma560::validate`] checks the parameters).
    pub fn from_model(model: RigidBodyModel) -> Self {
        let general = Self::general_of(&model);
        Self {
            model,
            ranges: JointRanges::from_degrees(RANGE_MIN_DEG, RANGE_MAX_DEG).expect("Appendix A ranges are ordered"),
            envelope: default_envelope(),
            general,
        }
    }

    fn general_of(model: &RigidBodyModel) -> ChainModel {
        let mut g = ChainModel::new(model.chain.to_chain(), model.links, model.drives, model.gravity);
        g.motor_inertia = model.motor_inertia;
        g.friction = model.friction;
        g
    }

    /// The dynamics parameters (DH chain, links, drives, switches, gravity).
    pub fn model(&self) -> &RigidBodyModel {
        &self.model
    }

    /// Rotor inertia on or off (the mass matrix's reflected inertias).
    pub fn set_motor_inertia(&mut self, on: bool) {
        self.model.motor_inertia = on;
        self.general.motor_inertia = on;
    }

    /// Joint friction on or off.
    pub fn set_friction(&mut self, on: bool) {
        self.model.friction = on;
        self.general.friction = on;
    }

    /// Gravity (m/s^2, base frame).
    pub fn set_gravity(&mut self, gravity: Vector3<f64>) {
        self.model.gravity = gravity;
        self.general.gravity = gravity;
    }

    /// Checks every parameter.
    ///
    /// # Errors
    /// [`crate::error::Error::InvalidParameter`] naming the offending parameter.
    pub fn validate(&self) -> Result<()> {
        self.model.validate()?;
        self.ranges.validate()?;
        self.envelope.validate()
    }

    /// The hand pose by the closed forms of Appendix B.
    pub fn fk_closed_form(q: &Joints) -> Pose {
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        let (s4, c4) = q[3].sin_cos();
        let (s5, c5) = q[4].sin_cos();
        let (s6, c6) = q[5].sin_cos();
        // Appendix B (its "S7 S6" in n_x, n_y is S4 S6, as n_z shows).
        let t_n = c4 * c5 * c6 - s4 * s6;
        let u_n = c23 * t_n - s23 * s5 * c6;
        let w_n = s4 * c5 * c6 + c4 * s6;
        let n = Vector3::new(c1 * u_n - s1 * w_n, s1 * u_n + c1 * w_n, -s23 * t_n - c23 * s5 * c6);
        let t_s = c4 * c5 * s6 + s4 * c6;
        let u_s = -c23 * t_s + s23 * s5 * s6;
        let w_s = -s4 * c5 * s6 + c4 * c6;
        let s = Vector3::new(c1 * u_s - s1 * w_s, s1 * u_s + c1 * w_s, s23 * t_s + c23 * s5 * s6);
        let u_a = c23 * c4 * s5 + s23 * c5;
        let a = Vector3::new(c1 * u_a - s1 * s4 * s5, s1 * u_a + c1 * s4 * s5, -s23 * c4 * s5 + c23 * c5);
        let reach = D6 * u_a + s23 * D4 + A3 * c23 + A2 * c2;
        let side = D6 * s4 * s5 + D2;
        let p = Vector3::new(
            c1 * reach - s1 * side,
            s1 * reach + c1 * side,
            D6 * (c23 * c5 - s23 * c4 * s5) + c23 * D4 - A3 * s23 - A2 * s2,
        );
        Pose { position: p, rotation: Matrix3::from_columns(&[n, s, a]) }
    }

    /// Signed horizontal reach of the wrist centre along x1 and its height,
    /// (X, Z) with X = a2 C2 + a3 C23 + d4 S23, Z = -a2 S2 - a3 S23 + d4 C23.
    fn arm_plane(q2: f64, q3: f64) -> (f64, f64) {
        let (s2, c2) = q2.sin_cos();
        let (s23, c23) = (q2 + q3).sin_cos();
        (A2 * c2 + A3 * c23 + D4 * s23, -A2 * s2 - A3 * s23 + D4 * c23)
    }

    /// Appendix D, joints 4-6 from R36 = R03^T R, given the WRIST flag.
    fn solve_orientation(r36: &Matrix3<f64>, wrist: i8, q4_reference: f64) -> ([f64; 3], bool) {
        // R36 = Rz(q4) Rx(-90) Rz(q5) Rx(90) Rz(q6): third column (C4 S5, S4 S5, C5),
        // third row (-S5 C6, S5 S6, C5).
        let (ax, ay, az) = (r36[(0, 2)], r36[(1, 2)], r36[(2, 2)]);
        let s5_abs = ax.hypot(ay);
        let w = f64::from(wrist);
        if s5_abs < WRIST_SINGULAR_SIN {
            // q5 = 0 (or pi): only q4 + q6 (or q4 - q6) is determined. Hold q4 at the
            // reference so that a path through the singularity stays continuous.
            let q4 = if wrist > 0 { q4_reference } else { wrap_angle(q4_reference + std::f64::consts::PI) };
            let q5 = if az >= 0.0 { 0.0 } else { std::f64::consts::PI };
            // R36 = Rz(q4) Rz(+-q6) in its upper block when q5 = 0 / pi.
            let sum = r36[(1, 0)].atan2(r36[(0, 0)]);
            let q6 = if az >= 0.0 { sum - q4 } else { q4 - sum };
            return ([wrap_angle(q4), q5, wrap_angle(q6)], true);
        }
        let q4 = (w * ay).atan2(w * ax);
        let q5 = (w * s5_abs).atan2(az);
        let q6 = (w * r36[(2, 1)]).atan2(-w * r36[(2, 0)]);
        ([q4, q5, q6], false)
    }

    /// How far the wrist centre `w` is outside the reachable set, if it is.
    fn reach_violation(w: &Vector3<f64>) -> Option<(Unreachable, f64)> {
        let rho_xy_sq = w.x * w.x + w.y * w.y;
        if rho_xy_sq < D2 * D2 - REACH_SLACK {
            return Some((Unreachable::InsideShoulderCylinder, D2 - rho_xy_sq.sqrt()));
        }
        let l3 = A3.hypot(D4);
        let rho = ((rho_xy_sq - D2 * D2).max(0.0) + w.z * w.z).sqrt();
        if rho > A2 + l3 + REACH_SLACK {
            return Some((Unreachable::BeyondReach, rho - (A2 + l3)));
        }
        if rho < (A2 - l3).abs() - REACH_SLACK {
            return Some((Unreachable::InsideInnerReach, (A2 - l3).abs() - rho));
        }
        None
    }
}

impl Arm for Puma560 {
    fn name(&self) -> &str {
        "PUMA 560"
    }

    fn joint_ranges(&self) -> &JointRanges {
        &self.ranges
    }

    fn torque_envelope(&self) -> &TorqueEnvelope {
        &self.envelope
    }

    fn chain_model(&self) -> &ChainModel {
        &self.general
    }

    fn fk(&self, q: &Joints) -> Pose {
        Self::fk_closed_form(q)
    }

    fn link_frames(&self, q: &Joints) -> [Pose; 7] {
        self.model.chain.frames(q)
    }

    fn ik_branches(&self, target: &Pose, reference: Option<&Joints>) -> Result<Vec<IkSolution>> {
        let g = ArmGeometry::of(target)?;
        let q4_reference = reference.map_or(0.0, |r| r[3]);
        let mut out = Vec::with_capacity(8);
        for arm in [1i8, -1] {
            let side = g.arm_branch(arm);
            for elbow in [1i8, -1] {
                let (q123, r36) = g.position_branch(&side, target, elbow);
                let ([q4, q5, q6], singular) = Self::solve_orientation(&r36, 1, q4_reference);
                let flipped = if singular {
                    Self::solve_orientation(&r36, -1, q4_reference).0
                } else {
                    // The two wrist solutions of one arm branch: (q4 + pi, -q5, q6 + pi).
                    use std::f64::consts::PI;
                    [wrap_angle(q4 + PI), -q5, wrap_angle(q6 + PI)]
                };
                for (wrist, [a4, a5, a6]) in [(1i8, [q4, q5, q6]), (-1, flipped)] {
                    let q = Joints::from([q123[0], q123[1], q123[2], a4, a5, a6]);
                    out.push(IkSolution { q, config: Configuration::new(arm, elbow, wrist), wrist_singular: singular });
                }
            }
        }
        Ok(out)
    }

    fn ik_branch(&self, target: &Pose, config: Configuration, reference: Option<&Joints>) -> Result<IkSolution> {
        let g = ArmGeometry::of(target)?;
        let (q123, r36) = g.position_branch(&g.arm_branch(config.arm), target, config.elbow);
        let q4_reference = reference.map_or(0.0, |r| r[3]);
        // Derived exactly as in ik_branches, so that both give the same bits.
        let ([mut q4, mut q5, mut q6], singular) = Self::solve_orientation(&r36, 1, q4_reference);
        if config.wrist < 0 {
            [q4, q5, q6] = if singular {
                Self::solve_orientation(&r36, -1, q4_reference).0
            } else {
                use std::f64::consts::PI;
                [wrap_angle(q4 + PI), -q5, wrap_angle(q6 + PI)]
            };
        }
        Ok(IkSolution { q: Joints::from([q123[0], q123[1], q123[2], q4, q5, q6]), config, wrist_singular: singular })
    }

    fn configuration(&self, q: &Joints) -> Configuration {
        let (x, z) = Self::arm_plane(q[1], q[2]);
        let arm: i8 = if x <= 0.0 { 1 } else { -1 };
        // Elbow in the arm plane: (a2 C2, -a2 S2); above the shoulder-wrist line
        // when its cross product with the wrist, oriented by the reach direction, is positive.
        let (s2, c2) = q[1].sin_cos();
        let cross = x * (-A2 * s2) - z * (A2 * c2);
        let elbow: i8 = if cross * -f64::from(arm) >= 0.0 { 1 } else { -1 };
        let wrist: i8 = if q[4].sin() >= 0.0 { 1 } else { -1 };
        Configuration { arm, elbow, wrist }
    }

    fn jacobian(&self, q: &Joints) -> Matrix6<f64> {
        self.model.chain.jacobian(q)
    }

    fn jdot_qdot(&self, q: &Joints, qd: &Joints) -> Vector6<f64> {
        self.model.chain.jdot_qdot(q, qd)
    }

    fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints, payload: &Payload) -> Joints {
        // The general chain's Newton-Euler (body frames, first moments, no
        // transport terms at the wrist's shared origins) is faster than the
        // DH recursion of `model`, which stays as its check.
        let m = &self.model;
        self.general.link_torques(q, qd, qdd, payload, -m.gravity)
            + drive_torques(&m.drives, m.motor_inertia, m.friction, qd, qdd)
    }

    fn mass_matrix(&self, q: &Joints, payload: &Payload) -> Matrix6<f64> {
        // The composite-rigid-body algorithm on the general chain (its
        // rotor-inertia switch follows `model`'s through the setters).
        self.general.mass_matrix(q, payload)
    }

    fn gravity(&self, q: &Joints, payload: &Payload) -> Joints {
        let zero = Joints::zeros();
        self.general.link_torques(q, &zero, &zero, payload, -self.model.gravity)
    }

    fn coriolis(&self, q: &Joints, qd: &Joints, payload: &Payload) -> Joints {
        self.general.link_torques(q, qd, &Joints::zeros(), payload, Vector3::zeros())
    }

    fn forward_dynamics(&self, q: &Joints, qd: &Joints, tau: &Joints, payload: &Payload) -> Result<Joints> {
        let bias = self.inverse_dynamics(q, qd, &Joints::zeros(), payload);
        super::dynamics::solve_forward(q, &self.mass_matrix(q, payload), &bias, tau)
    }
}
