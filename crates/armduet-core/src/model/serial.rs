//! [`SerialArm`]: any six-revolute arm, as a value. Kinematics and dynamics
//! come from its [`ChainModel`]; inverse kinematics from the closed form its
//! structure admits (OPW or UR family, found on its DH form) or, failing
//! that, from the numerical solver seeded by a nearby closed form.

use nalgebra::Vector3;

use crate::chain::SerialChain;
use crate::dh::DhForm;
use crate::dynamics::{ChainModel, Drive, LinkInertia};
use crate::error::{Error, Result};
use crate::limits::{JointRanges, Joints, SmoothnessBounds, TorqueEnvelope};
use crate::numeric::{Analytic, NumericIk};
use crate::pose::Pose;
use crate::robot::{Arm, Configuration, IkSolution};

/// How an arm's inverse kinematics is solved (built once per arm, so the
/// variants' sizes do not matter).
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum IkFamily {
    /// A closed form fits the chain exactly.
    Analytic(Analytic),
    /// Damped least squares (see [`crate::numeric`]).
    Numeric(Box<NumericIk>),
}

/// A collision capsule of one link: the segment from `a` to `b` (m, in the
/// link's frame, see [`Arm::link_frames`]) swept by a sphere of `radius` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    /// Link index: 0 the base, 1..6 the moving links.
    pub link: usize,
    /// Segment start (m, link frame).
    pub a: Vector3<f64>,
    /// Segment end (m, link frame).
    pub b: Vector3<f64>,
    /// Radius (m).
    pub radius: f64,
}

/// What an arm's data say about themselves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ArmInfo {
    /// Registry name or file stem, e.g. "ur5e".
    pub key: String,
    /// Where every number comes from.
    pub sources: Vec<String>,
    /// Estimates and caveats (shown by `armduet arm NAME --info`).
    pub notes: Vec<String>,
    /// Joint names 1..6.
    pub joint_names: Vec<String>,
    /// Link names 0..6 (base first).
    pub link_names: Vec<String>,
    /// Name of the hand (tool) frame.
    pub tip_link: String,
    /// Links (by name) whose description has no inertial: kinematics work,
    /// dynamics are refused.
    pub missing_inertials: Vec<String>,
    /// Collision capsules per link, where the data give them.
    pub capsules: Vec<Capsule>,
    /// Whether the inertias are estimates rather than published values.
    pub inertia_estimated: bool,
}

/// A six-revolute arm built from data (a DH table, OPW parameters, a URDF, a registry file).
#[derive(Debug, Clone, PartialEq)]
pub struct SerialArm {
    name: String,
    model: ChainModel,
    ranges: JointRanges,
    envelope: TorqueEnvelope,
    smoothness: Option<SmoothnessBounds>,
    ik: IkFamily,
    dh: Option<DhForm>,
    /// Provenance, names, estimates, collision capsules.
    pub info: ArmInfo,
}

impl SerialArm {
    /// An arm from its parts; the inverse-kinematics family is chosen from
    /// the chain's DH form.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for invalid links, drives, ranges or
    /// envelope, or a chain with coincident consecutive axes.
    pub fn new(
        name: impl Into<String>,
        chain: SerialChain,
        links: [LinkInertia; 6],
        drives: [Drive; 6],
        ranges: JointRanges,
        envelope: TorqueEnvelope,
    ) -> Result<Self> {
        let model = ChainModel::new(chain, links, drives, Vector3::new(0.0, 0.0, -crate::puma560::GRAVITY));
        model.validate()?;
        ranges.validate()?;
        envelope.validate()?;
        let dh = DhForm::of_chain(&chain).ok();
        let ik = match dh.as_ref().and_then(Analytic::fitting) {
            Some(a) => IkFamily::Analytic(a),
            None => IkFamily::Numeric(Box::new(NumericIk::new(chain, dh.as_ref()))),
        };
        Ok(Self { name: name.into(), model, ranges, envelope, smoothness: None, ik, dh, info: ArmInfo::default() })
    }

    /// The same arm with its inverse kinematics forced to the numerical
    /// solver (for cross-checks against the closed forms).
    pub fn with_numeric_ik(mut self) -> Self {
        self.ik = IkFamily::Numeric(Box::new(NumericIk::new(*self.model.chain(), self.dh.as_ref())));
        self
    }

    /// Sets the smoothness bounds the data give.
    pub fn with_smoothness(mut self, bounds: SmoothnessBounds) -> Self {
        self.smoothness = Some(bounds);
        self
    }

    /// Replaces the torque envelope.
    ///
    /// # Errors
    /// As [`TorqueEnvelope::validate`].
    pub fn set_envelope(&mut self, envelope: TorqueEnvelope) -> Result<()> {
        envelope.validate()?;
        self.envelope = envelope;
        Ok(())
    }

    /// Rotor inertia, friction and gravity switches (gravity: magnitude along -z, m/s^2).
    pub fn set_dynamics_options(&mut self, motor_inertia: bool, friction: bool, gravity: f64) {
        self.model.motor_inertia = motor_inertia;
        self.model.friction = friction;
        self.model.gravity = Vector3::new(0.0, 0.0, -gravity);
    }

    /// The inverse-kinematics family: "opw", "ur" or "numeric".
    pub fn family(&self) -> &'static str {
        match &self.ik {
            IkFamily::Analytic(a) => a.family(),
            IkFamily::Numeric(_) => "numeric",
        }
    }

    /// The solver in use.
    pub fn ik_family(&self) -> &IkFamily {
        &self.ik
    }

    /// The chain's standard-DH form, if it has one.
    pub fn dh_form(&self) -> Option<&DhForm> {
        self.dh.as_ref()
    }

    /// Refuses dynamics when a link has no inertial.
    ///
    /// # Errors
    /// [`Error::Model`] naming the links.
    pub fn check_dynamics(&self) -> Result<()> {
        if self.info.missing_inertials.is_empty() {
            return Ok(());
        }
        Err(Error::Model {
            source_name: self.info.key.clone(),
            element: format!("link {}", self.info.missing_inertials.join(", ")),
            detail: "has no <inertial>: kinematics work, dynamics (torques, mass matrix, control) need its mass, \
                     centre of mass and inertia"
                .into(),
        })
    }
}

impl Arm for SerialArm {
    fn name(&self) -> &str {
        &self.name
    }

    fn joint_ranges(&self) -> &JointRanges {
        &self.ranges
    }

    fn torque_envelope(&self) -> &TorqueEnvelope {
        &self.envelope
    }

    fn chain_model(&self) -> &ChainModel {
        &self.model
    }

    fn smoothness_limits(&self) -> Option<&SmoothnessBounds> {
        self.smoothness.as_ref()
    }

    fn check_dynamics(&self) -> Result<()> {
        SerialArm::check_dynamics(self)
    }

    fn ik_branches(&self, target: &Pose, reference: Option<&Joints>) -> Result<Vec<IkSolution>> {
        match &self.ik {
            IkFamily::Analytic(a) => a.solve(target, reference),
            IkFamily::Numeric(n) => n.solve(target, reference),
        }
    }

    fn configuration(&self, q: &Joints) -> Configuration {
        match &self.ik {
            IkFamily::Analytic(a) => a.configuration(q),
            IkFamily::Numeric(n) => n.configuration(q),
        }
    }
}
