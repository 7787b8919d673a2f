//! Rigid-body dynamics: the mass properties of links and payloads, the
//! drives (rotor inertia reflected through the gears, friction), and what
//! the two models share: the general chain's [`ChainModel`] (in
//! `chain_model.rs`) and the standard-DH chain's [`RigidBodyModel`] (in
//! `dh_dynamics.rs`, the PUMA 560's fast path), both by the recursive
//! Newton-Euler equations (Luh, Walker and Paul 1980).
//!
//! The equation of motion is eq. (3.20) of the thesis plus the drive terms:
//! tau = D(q) qddot + h(q, qdot) + c(q) + f(qdot), where D includes the
//! reflected rotor inertia G^2 J_m on its diagonal and f is joint friction
//! (zero unless enabled).

use nalgebra::{Matrix3, Matrix6, Vector3};

pub use crate::model::chain_model::ChainModel;
pub use crate::model::dh_dynamics::RigidBodyModel;

use crate::error::{ensure_finite, Error, Result};
use crate::limits::Joints;

/// Mass properties of one link, in that link's DH frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, link-frame axes (kg m^2).
    pub inertia: Matrix3<f64>,
}

impl LinkInertia {
    /// A body with no mass.
    pub fn zero() -> Self {
        Self { mass: 0.0, com: Vector3::zeros(), inertia: Matrix3::zeros() }
    }

    /// Mass properties of the rigid union of `self` and `other` (same frame).
    pub fn combined(&self, other: &LinkInertia) -> LinkInertia {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return LinkInertia { mass: 0.0, com: Vector3::zeros(), inertia: self.inertia + other.inertia };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        // Parallel-axis theorem: I_c + m (|d|^2 E - d d^T), d from the new centre.
        let shift = |b: &LinkInertia| {
            let d = b.com - com;
            b.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        LinkInertia { mass, com, inertia: shift(self) + shift(other) }
    }

    /// Checks finiteness, a non-negative mass, and a symmetric inertia tensor.
    /// The triangle inequality is not required: the published PUMA 560 link 3
    /// violates it (see `puma560`), and Newton-Euler does not need it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `what` and the defect.
    pub fn validate(&self, what: &str) -> Result<()> {
        let all: Vec<f64> =
            std::iter::once(self.mass).chain(self.com.iter().copied()).chain(self.inertia.iter().copied()).collect();
        if let Some(v) = all.iter().find(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter { name: what.to_string(), detail: format!("contains {v}") });
        }
        if self.mass < 0.0 {
            return Err(Error::InvalidParameter {
                name: format!("{what}.mass"),
                detail: format!("must be >= 0 kg, got {}", self.mass),
            });
        }
        let asym = (self.inertia - self.inertia.transpose()).abs().max();
        if asym > 1e-12 * (1.0 + self.inertia.abs().max()) {
            return Err(Error::InvalidParameter {
                name: format!("{what}.inertia"),
                detail: format!("is not symmetric (max |I - I^T| = {asym:.3e} kg m^2)"),
            });
        }
        if let Some(i) = (0..3).find(|&i| self.inertia[(i, i)] < 0.0) {
            return Err(Error::InvalidParameter {
                name: format!("{what}.inertia"),
                detail: format!("diagonal element {i} is negative ({})", self.inertia[(i, i)]),
            });
        }
        Ok(())
    }
}

/// A load rigidly held by the hand, in the hand frame (the frame of link 6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the hand frame (m).
    pub com: Vector3<f64>,
    /// Inertia about its centre of mass, hand-frame axes (kg m^2).
    pub inertia: Matrix3<f64>,
}

impl Payload {
    /// No payload.
    pub fn none() -> Self {
        Self { mass: 0.0, com: Vector3::zeros(), inertia: Matrix3::zeros() }
    }

    /// A point mass (kg) at `com` (m, hand frame).
    pub fn point(mass: f64, com: Vector3<f64>) -> Self {
        Self { mass, com, inertia: Matrix3::zeros() }
    }

    /// Checks the payload like a link.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `payload` and the defect.
    pub fn validate(&self) -> Result<()> {
        self.as_link().validate("payload")
    }

    /// Whether it has neither mass nor inertia (the arm's own dynamics then apply unchanged).
    pub fn is_none(&self) -> bool {
        self.mass == 0.0 && self.inertia == Matrix3::zeros()
    }

    pub(crate) fn as_link(&self) -> LinkInertia {
        LinkInertia { mass: self.mass, com: self.com, inertia: self.inertia }
    }
}

impl Default for Payload {
    fn default() -> Self {
        Self::none()
    }
}

/// A joint drive: rotor inertia and gear ratio, plus friction on the joint side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Rotor inertia on the motor side (kg m^2).
    pub motor_inertia: f64,
    /// Gear ratio G (motor angle / joint angle); its sign does not matter here.
    pub gear_ratio: f64,
    /// Viscous friction on the joint side (N m s / rad).
    pub viscous: f64,
    /// Coulomb friction on the joint side for positive velocity (N m, >= 0).
    pub coulomb_positive: f64,
    /// Coulomb friction on the joint side for negative velocity (N m, >= 0, applied as -value).
    pub coulomb_negative: f64,
}

impl Drive {
    /// Rotor inertia seen at the joint, G^2 J_m (kg m^2).
    pub fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.motor_inertia
    }

    /// Friction torque (N m) at joint velocity `qd` (rad/s).
    pub fn friction(&self, qd: f64) -> f64 {
        let coulomb = if qd > 0.0 {
            self.coulomb_positive
        } else if qd < 0.0 {
            -self.coulomb_negative
        } else {
            0.0
        };
        self.viscous * qd + coulomb
    }
}

/// Checks links, drives and gravity, naming the offending part: the
/// validation both models share.
///
/// # Errors
/// [`Error::InvalidParameter`] naming the link or drive.
pub(crate) fn validate_parts(links: &[LinkInertia; 6], drives: &[Drive; 6], gravity: &Vector3<f64>) -> Result<()> {
    for (i, l) in links.iter().enumerate() {
        l.validate(&format!("links[{}]", i + 1))?;
    }
    ensure_finite("gravity", gravity.as_slice())?;
    for (i, d) in drives.iter().enumerate() {
        let non_negative = [d.motor_inertia, d.viscous, d.coulomb_positive, d.coulomb_negative];
        if !d.gear_ratio.is_finite() || non_negative.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return Err(Error::InvalidParameter {
                name: format!("drives[{}]", i + 1),
                detail: format!("gear ratio must be finite, rotor inertia and friction finite and >= 0; got {d:?}"),
            });
        }
    }
    Ok(())
}

/// Friction torques f(qdot) (N m) of `drives`; zero when `friction` is off.
pub(crate) fn friction_torques(drives: &[Drive; 6], friction: bool, qd: &Joints) -> Joints {
    if !friction {
        return Joints::zeros();
    }
    Joints::from_fn(|i, _| drives[i].friction(qd[i]))
}

/// The drives' share of the joint torques: reflected rotor inertia G^2 J_m
/// times qddot when `motor_inertia`, plus friction when `friction`.
pub(crate) fn drive_torques(
    drives: &[Drive; 6],
    motor_inertia: bool,
    friction: bool,
    qd: &Joints,
    qdd: &Joints,
) -> Joints {
    let mut tau = friction_torques(drives, friction, qd);
    if motor_inertia {
        for i in 0..6 {
            tau[i] += drives[i].reflected_inertia() * qdd[i];
        }
    }
    tau
}

/// qddot = D^-1 (tau - bias) for the inertia matrix `d` and the bias torques
/// (Coriolis, gravity, friction) at (q, qd): the one forward-dynamics solve
/// every model shares.
///
/// # Errors
/// [`Error::Singular`] if D is not positive definite; [`Error::NonFinite`]
/// when velocities or torques so large that the arithmetic overflows
/// (|qd| near 1e154 rad/s and beyond square past f64's range) would give a
/// NaN or infinite acceleration: no NaN leaves the core.
pub fn solve_forward(q: &Joints, d: &Matrix6<f64>, bias: &Joints, tau: &Joints) -> Result<Joints> {
    let chol = d.cholesky().ok_or_else(|| Error::Singular {
        what: "the mass matrix D(q)",
        detail: format!("D is not positive definite at q = {:?} rad", q.as_slice()),
    })?;
    let qdd = chol.solve(&(tau - bias));
    crate::error::ensure_finite("forward dynamics qdd (from qd and tau)", qdd.as_slice())?;
    Ok(qdd)
}
