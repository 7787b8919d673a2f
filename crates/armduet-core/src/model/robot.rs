//! The arm abstraction used by planning, collision and control code.
//!
//! Planning, collision and control depend only on [`Arm`]; a new family of
//! six-joint arms implements its kinematics (`ik_branches`, `configuration`)
//! and hands over its [`ChainModel`]: forward kinematics, Jacobians and every
//! dynamic quantity are default methods over that model.

use std::fmt;
use std::sync::Arc;

use nalgebra::{Matrix6, Vector6};

use crate::dynamics::{ChainModel, Payload};
use crate::error::{Error, Result};
use crate::limits::{JointRanges, Joints, SmoothnessBounds, TorqueEnvelope};
use crate::pose::Pose;

/// Branch flags of a six-axis arm, each +1 or -1: the thesis's ARM, ELBOW
/// and WRIST indicators (Appendix D) for the PUMA 560, and their
/// generalisation, shoulder / elbow / wrist, for the other families:
/// `arm` (shoulder) +1 when the wrist point lies in front of the joint-1
/// axis (along link 1's x axis), `elbow` +1 when the elbow is above the
/// shoulder-wrist line seen in the reach direction, `wrist` +1 when the
/// middle wrist angle has a non-negative sine (the two wrist solutions
/// differ by (q4 + pi, -q5, q6 + pi)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Configuration {
    /// ARM (shoulder): +1 right arm (front), -1 left arm (back).
    pub arm: i8,
    /// ELBOW: +1 elbow above the wrist, -1 below.
    pub elbow: i8,
    /// WRIST: +1 when sin q5 >= 0, -1 when sin q5 < 0 (the two wrist
    /// solutions differ by q4 + pi, -q5, q6 + pi).
    pub wrist: i8,
}

impl Configuration {
    /// Flags from three signs; anything non-negative counts as +1.
    pub fn new(arm: i8, elbow: i8, wrist: i8) -> Self {
        let s = |v: i8| if v < 0 { -1 } else { 1 };
        Self { arm: s(arm), elbow: s(elbow), wrist: s(wrist) }
    }

    /// All eight combinations, in a fixed order.
    pub fn all() -> [Configuration; 8] {
        let mut out = [Configuration::new(1, 1, 1); 8];
        let mut k = 0;
        for arm in [1, -1] {
            for elbow in [1, -1] {
                for wrist in [1, -1] {
                    out[k] = Configuration::new(arm, elbow, wrist);
                    k += 1;
                }
            }
        }
        out
    }
}

impl fmt::Display for Configuration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "ARM={:+} ({}), ELBOW={:+} ({}), WRIST={:+}",
            self.arm,
            if self.arm > 0 { "right" } else { "left" },
            self.elbow,
            if self.elbow > 0 { "above" } else { "below" },
            self.wrist
        )
    }
}

/// One inverse-kinematics solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Joint vector (rad).
    pub q: Joints,
    /// Its configuration flags.
    pub config: Configuration,
    /// True when the wrist was singular (sin q5 ~ 0) and q4 was chosen, not solved.
    pub wrist_singular: bool,
}

/// Which inverse-kinematics solutions to return.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IkQuery {
    /// Keep only solutions with these flags.
    pub config: Option<Configuration>,
    /// Sort by distance to this joint vector (rad), nearest first; it is also
    /// the reference for q4 at a singular wrist.
    pub nearest: Option<Joints>,
    /// Also return solutions outside the joint ranges (angles then in (-pi, pi]).
    pub ignore_ranges: bool,
}

/// A six-joint arm: kinematics, dynamics and limits.
///
/// Units: m, rad, kg, N m, s. Poses are in the arm's base frame. Methods take
/// finite inputs; the checked entry points of the bindings and of the planner
/// validate before calling.
pub trait Arm: fmt::Debug + Send + Sync {
    /// A short name, e.g. "PUMA 560".
    fn name(&self) -> &str;

    /// Joint ranges (rad).
    fn joint_ranges(&self) -> &JointRanges;

    /// The torque envelope of eq. (3.23).
    fn torque_envelope(&self) -> &TorqueEnvelope;

    /// The general serial-chain model (kinematics, inertias, drives,
    /// gravity) that the default methods use.
    fn chain_model(&self) -> &ChainModel;

    /// Whether the dynamics can be evaluated: an arm described without some
    /// link's inertial serves kinematics only.
    ///
    /// # Errors
    /// [`Error::Model`] naming the links without inertial.
    fn check_dynamics(&self) -> Result<()> {
        Ok(())
    }

    /// Smoothness bounds (VB, AB, JB) the arm's data give, if any.
    fn smoothness_limits(&self) -> Option<&SmoothnessBounds> {
        None
    }

    /// Pose of the hand frame in the base frame.
    fn fk(&self, q: &Joints) -> Pose {
        self.chain_model().chain().fk(q)
    }

    /// Frame 0 (the base, identity) and link frames 1..6 in the base frame
    /// (frame i moves with link i); the whole-arm collision geometry is built on them.
    fn link_frames(&self, q: &Joints) -> [Pose; 7] {
        self.chain_model().chain().link_frames(q)
    }

    /// The points that draw the arm (see [`crate::chain::SerialChain::skeleton`]), base frame (m).
    fn skeleton(&self, q: &Joints) -> [nalgebra::Vector3<f64>; 14] {
        self.chain_model().chain().skeleton(q)
    }

    /// Every inverse-kinematics branch of `target`, angles in (-pi, pi],
    /// with no range filtering. `reference` fixes q4 where the wrist is singular.
    ///
    /// # Errors
    /// [`Error::Unreachable`] saying how far outside the workspace the pose is.
    fn ik_branches(&self, target: &Pose, reference: Option<&Joints>) -> Result<Vec<IkSolution>>;

    /// One branch of [`Arm::ik_branches`]; arms with a cheaper single-branch
    /// solution override it (the planners call it at every candidate set point).
    ///
    /// # Errors
    /// As [`Arm::ik_branches`], and [`Error::NoSolution`] if no branch has `config`.
    fn ik_branch(&self, target: &Pose, config: Configuration, reference: Option<&Joints>) -> Result<IkSolution> {
        self.ik_branches(target, reference)?
            .into_iter()
            .find(|s| s.config == config)
            .ok_or_else(|| Error::NoSolution { detail: format!("no branch with {config}") })
    }

    /// The configuration flags of a joint vector.
    fn configuration(&self, q: &Joints) -> Configuration;

    /// Geometric Jacobian (v; Omega) at the hand origin, base frame, eq. (2.6).
    fn jacobian(&self, q: &Joints) -> Matrix6<f64> {
        self.chain_model().chain().jacobian(q)
    }

    /// Jdot(q, qdot) qdot (m/s^2; rad/s^2), eq. (2.7).
    fn jdot_qdot(&self, q: &Joints, qd: &Joints) -> Vector6<f64> {
        self.chain_model().chain().jdot_qdot(q, qd)
    }

    /// Inverse dynamics (N m).
    fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints, payload: &Payload) -> Joints {
        self.chain_model().inverse_dynamics(q, qd, qdd, payload)
    }

    /// Inertia matrix D(q) (kg m^2).
    fn mass_matrix(&self, q: &Joints, payload: &Payload) -> Matrix6<f64> {
        self.chain_model().mass_matrix(q, payload)
    }

    /// Gravity torques c(q) (N m).
    fn gravity(&self, q: &Joints, payload: &Payload) -> Joints {
        self.chain_model().gravity_torques(q, payload)
    }

    /// Coriolis and centrifugal torques h(q, qdot) (N m).
    fn coriolis(&self, q: &Joints, qd: &Joints, payload: &Payload) -> Joints {
        self.chain_model().coriolis_torques(q, qd, payload)
    }

    /// Forward dynamics (rad/s^2).
    ///
    /// # Errors
    /// [`Error::Singular`] if the inertia matrix is not positive definite;
    /// [`Error::NonFinite`] when velocities or torques so large that the
    /// arithmetic overflows would give NaN or infinite accelerations.
    fn forward_dynamics(&self, q: &Joints, qd: &Joints, tau: &Joints, payload: &Payload) -> Result<Joints> {
        self.chain_model().forward_dynamics(q, qd, tau, payload)
    }

    /// (tau_min, tau_max) at (q, qdot), eq. (3.23).
    fn torque_limits(&self, _q: &Joints, qd: &Joints) -> (Joints, Joints) {
        self.torque_envelope().limits(qd)
    }

    /// Inverse kinematics with joint-range filtering and selection.
    ///
    /// Each branch is mapped into the joint ranges by adding multiples of
    /// 2 pi; a joint whose range spans more than 2 pi (PUMA q6) can give one
    /// branch two solutions. Results are ordered by `query.nearest` when
    /// given, otherwise by flags and then q6.
    ///
    /// # Errors
    /// [`Error::Unreachable`] for a pose outside the workspace, and
    /// [`Error::NoSolution`] when the pose is reachable but no solution
    /// satisfies the flags or the ranges (the message lists what was found).
    fn ik(&self, target: &Pose, query: &IkQuery) -> Result<Vec<IkSolution>> {
        let branches = self.ik_branches(target, query.nearest.as_ref())?;
        let ranges = self.joint_ranges();
        let mut out = Vec::with_capacity(2 * branches.len());
        // (branch, joint) pairs outside the ranges; formatted only if nothing is left.
        let mut rejected: Vec<(usize, usize)> = Vec::new();
        for (k, b) in branches.iter().enumerate() {
            if query.config.is_some_and(|c| c != b.config) {
                continue;
            }
            if query.ignore_ranges {
                out.push(*b);
                continue;
            }
            let mut reps = [[0.0f64; 4]; 6];
            let mut count = [0usize; 6];
            for i in 0..6 {
                for v in ranges.representatives(i, b.q[i]) {
                    if count[i] < 4 {
                        reps[i][count[i]] = v;
                    }
                    count[i] += 1;
                }
                count[i] = count[i].min(4);
                if count[i] == 0 {
                    rejected.push((k, i));
                }
            }
            if count.contains(&0) {
                continue;
            }
            let total: usize = count.iter().product();
            for mut n in 0..total {
                let mut q = Joints::zeros();
                for i in (0..6).rev() {
                    q[i] = reps[i][n % count[i]];
                    n /= count[i];
                }
                out.push(IkSolution { q, ..*b });
            }
        }
        if out.is_empty() {
            let wanted = query.config.map_or("any configuration".to_string(), |c| c.to_string());
            let why = if rejected.is_empty() {
                "no branch has these flags".to_string()
            } else {
                rejected
                    .iter()
                    .map(|&(k, i)| {
                        let b = &branches[k];
                        format!(
                            "[{}] joint {} at {:.3} deg is outside [{:.1}, {:.1}] deg",
                            b.config,
                            i + 1,
                            b.q[i].to_degrees(),
                            ranges.min[i].to_degrees(),
                            ranges.max[i].to_degrees()
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            return Err(Error::NoSolution { detail: format!("asked for {wanted}; {why}") });
        }
        match query.nearest {
            Some(reference) => out.sort_by(|a, b| (a.q - reference).norm().total_cmp(&(b.q - reference).norm())),
            None => out.sort_by(|a, b| b.config.cmp(&a.config).then(a.q[5].total_cmp(&b.q[5]))),
        }
        Ok(out)
    }
}

/// A shared arm is an arm: the bindings hold `Arc<dyn Arm>` and hand clones
/// of it to the planners and controllers. Every method forwards, so an
/// arm's own fast paths are kept.
impl Arm for Arc<dyn Arm> {
    fn name(&self) -> &str {
        (**self).name()
    }
    fn joint_ranges(&self) -> &JointRanges {
        (**self).joint_ranges()
    }
    fn torque_envelope(&self) -> &TorqueEnvelope {
        (**self).torque_envelope()
    }
    fn chain_model(&self) -> &ChainModel {
        (**self).chain_model()
    }
    fn smoothness_limits(&self) -> Option<&SmoothnessBounds> {
        (**self).smoothness_limits()
    }
    fn check_dynamics(&self) -> Result<()> {
        (**self).check_dynamics()
    }
    fn fk(&self, q: &Joints) -> Pose {
        (**self).fk(q)
    }
    fn link_frames(&self, q: &Joints) -> [Pose; 7] {
        (**self).link_frames(q)
    }
    fn skeleton(&self, q: &Joints) -> [nalgebra::Vector3<f64>; 14] {
        (**self).skeleton(q)
    }
    fn ik_branches(&self, target: &Pose, reference: Option<&Joints>) -> Result<Vec<IkSolution>> {
        (**self).ik_branches(target, reference)
    }
    fn ik_branch(&self, target: &Pose, config: Configuration, reference: Option<&Joints>) -> Result<IkSolution> {
        (**self).ik_branch(target, config, reference)
    }
    fn configuration(&self, q: &Joints) -> Configuration {
        (**self).configuration(q)
    }
    fn jacobian(&self, q: &Joints) -> Matrix6<f64> {
        (**self).jacobian(q)
    }
    fn jdot_qdot(&self, q: &Joints, qd: &Joints) -> Vector6<f64> {
        (**self).jdot_qdot(q, qd)
    }
    fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints, payload: &Payload) -> Joints {
        (**self).inverse_dynamics(q, qd, qdd, payload)
    }
    fn mass_matrix(&self, q: &Joints, payload: &Payload) -> Matrix6<f64> {
        (**self).mass_matrix(q, payload)
    }
    fn gravity(&self, q: &Joints, payload: &Payload) -> Joints {
        (**self).gravity(q, payload)
    }
    fn coriolis(&self, q: &Joints, qd: &Joints, payload: &Payload) -> Joints {
        (**self).coriolis(q, qd, payload)
    }
    fn forward_dynamics(&self, q: &Joints, qd: &Joints, tau: &Joints, payload: &Payload) -> Result<Joints> {
        (**self).forward_dynamics(q, qd, tau, payload)
    }
    fn torque_limits(&self, q: &Joints, qd: &Joints) -> (Joints, Joints) {
        (**self).torque_limits(q, qd)
    }
    fn ik(&self, target: &Pose, query: &IkQuery) -> Result<Vec<IkSolution>> {
        (**self).ik(target, query)
    }
}
