//! Rigid-body dynamics of a six-joint standard-DH chain by the recursive
//! Newton-Euler equations (Luh, Walker and Paul 1980), written in each link's
//! own frame, with an optional payload in the hand, motor rotor inertia
//! reflected through the gears, and friction.
//!
//! The equation of motion is eq. (3.20) of the thesis plus the drive terms:
//! tau = D(q) qddot + h(q, qdot) + c(q) + f(qdot), where D includes the
//! reflected rotor inertia G^2 J_m on its diagonal and f is joint friction
//! (zero unless enabled).

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::chain::SerialChain;
use crate::dh::DhChain;
use crate::error::{ensure_finite, Error, Result};
use crate::limits::Joints;
use crate::pose::Pose;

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

/// Everything the Newton-Euler recursion needs.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBodyModel {
    /// Kinematic chain.
    pub chain: DhChain,
    /// Links 1..6 in their DH frames.
    pub links: [LinkInertia; 6],
    /// Drives 1..6.
    pub drives: [Drive; 6],
    /// Include the reflected rotor inertia G^2 J_m in D(q).
    pub motor_inertia: bool,
    /// Include friction f(qdot) in inverse dynamics.
    pub friction: bool,
    /// Gravitational acceleration in the base frame (m/s^2), e.g. (0, 0, -9.81).
    pub gravity: Vector3<f64>,
}

/// Which terms of the equation of motion to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Terms {
    gravity: bool,
    drives: bool,
}

impl RigidBodyModel {
    /// Checks the model's parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the link or drive.
    pub fn validate(&self) -> Result<()> {
        Self::validate_parts(&self.links, &self.drives, &self.gravity)
    }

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

    /// Inverse dynamics tau(q, qdot, qddot) (N m) by recursive Newton-Euler,
    /// with gravity, drives as configured, and `payload` in the hand.
    pub fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints, payload: &Payload) -> Joints {
        self.rne(q, qd, qdd, payload, Terms { gravity: true, drives: true })
    }

    /// Gravity torques c(q) of eq. (3.20) (N m): the torques that hold the arm still.
    pub fn gravity_torques(&self, q: &Joints, payload: &Payload) -> Joints {
        let zero = Joints::zeros();
        self.rne(q, &zero, &zero, payload, Terms { gravity: true, drives: false })
    }

    /// Coriolis and centrifugal torques h(q, qdot) of eq. (3.20) (N m), without friction.
    pub fn coriolis_torques(&self, q: &Joints, qd: &Joints, payload: &Payload) -> Joints {
        self.rne(q, qd, &Joints::zeros(), payload, Terms { gravity: false, drives: false })
    }

    /// Friction torques f(qdot) (N m); zero when friction is off.
    pub fn friction_torques(&self, qd: &Joints) -> Joints {
        if !self.friction {
            return Joints::zeros();
        }
        Joints::from_fn(|i, _| self.drives[i].friction(qd[i]))
    }

    /// The joint-space inertia matrix D(q) of eq. (3.20) (kg m^2), symmetric
    /// positive definite, including reflected rotor inertia when enabled.
    /// Column j is the Newton-Euler torque for a unit acceleration of joint j
    /// at rest without gravity.
    pub fn mass_matrix(&self, q: &Joints, payload: &Payload) -> Matrix6<f64> {
        let zero = Joints::zeros();
        let mut d = Matrix6::zeros();
        let rot = self.rotations(q);
        let links = self.links_with(payload);
        for j in 0..6 {
            let mut e = Joints::zeros();
            e[j] = 1.0;
            let col = self.rne_with(&rot, &links, &zero, &e, Vector3::zeros());
            d.set_column(j, &col);
        }
        // Newton-Euler columns are symmetric only to rounding; make D exactly so.
        d = (d + d.transpose()) * 0.5;
        if self.motor_inertia {
            for i in 0..6 {
                d[(i, i)] += self.drives[i].reflected_inertia();
            }
        }
        d
    }

    /// Forward dynamics qddot = D^-1 (tau - h - c - f) (rad/s^2).
    ///
    /// # Errors
    /// [`Error::Singular`] if D(q) is not positive definite (only possible
    /// for user-supplied parameters without rotor inertia and with massless links);
    /// [`Error::NonFinite`] when velocities or torques so large that the
    /// Coriolis terms overflow (|qd| near 1e154 rad/s and beyond) give a
    /// non-finite acceleration: no NaN leaves the core.
    pub fn forward_dynamics(&self, q: &Joints, qd: &Joints, tau: &Joints, payload: &Payload) -> Result<Joints> {
        solve_forward(q, &self.mass_matrix(q, payload), &self.inverse_dynamics(q, qd, &Joints::zeros(), payload), tau)
    }

    /// Rotation of frame i in frame i-1 for each link.
    fn rotations(&self, q: &Joints) -> [LinkRotation; 6] {
        std::array::from_fn(|i| {
            let l = &self.chain.links[i];
            let (st, ct) = (q[i] + l.offset).sin_cos();
            let (sa, ca) = crate::dh::twist_sin_cos(l.alpha);
            LinkRotation { st, ct, sa, ca }
        })
    }

    /// Link 6 merged with the payload.
    fn links_with(&self, payload: &Payload) -> [LinkInertia; 6] {
        let mut links = self.links;
        if payload.mass != 0.0 || payload.inertia != Matrix3::zeros() {
            links[5] = links[5].combined(&payload.as_link());
        }
        links
    }

    fn rne(&self, q: &Joints, qd: &Joints, qdd: &Joints, payload: &Payload, terms: Terms) -> Joints {
        let rot = self.rotations(q);
        let merged;
        let links = if payload.mass != 0.0 || payload.inertia != Matrix3::zeros() {
            merged = self.links_with(payload);
            &merged
        } else {
            &self.links
        };
        // Gravity enters as an upward acceleration of the base (Luh-Walker-Paul).
        let base_acc = if terms.gravity { -self.gravity } else { Vector3::zeros() };
        let mut tau = self.rne_with(&rot, links, qd, qdd, base_acc);
        if terms.drives {
            if self.motor_inertia {
                for i in 0..6 {
                    tau[i] += self.drives[i].reflected_inertia() * qdd[i];
                }
            }
            tau += self.friction_torques(qd);
        }
        tau
    }

    /// The recursion itself, every vector of link i in frame i.
    fn rne_with(
        &self,
        rot: &[LinkRotation; 6],
        links: &[LinkInertia; 6],
        qd: &Joints,
        qdd: &Joints,
        base_acc: Vector3<f64>,
    ) -> Joints {
        let z0 = Vector3::z();
        let mut w = Vector3::zeros();
        let mut wd = Vector3::zeros();
        let mut vd = base_acc;
        let mut force = [Vector3::zeros(); 6];
        let mut moment = [Vector3::zeros(); 6];
        let mut pstar = [Vector3::zeros(); 6];
        // Outward: velocities and accelerations of each link frame.
        for i in 0..6 {
            let rt = &rot[i];
            let p = Vector3::new(self.chain.links[i].a, self.chain.links[i].d * rt.sa, self.chain.links[i].d * rt.ca);
            pstar[i] = p;
            let w_prev = w;
            w = rt.inv(&(w_prev + z0 * qd[i]));
            wd = rt.inv(&(wd + z0 * qdd[i] + w_prev.cross(&(z0 * qd[i]))));
            vd = wd.cross(&p) + w.cross(&w.cross(&p)) + rt.inv(&vd);
            let link = &links[i];
            let acc_com = wd.cross(&link.com) + w.cross(&w.cross(&link.com)) + vd;
            force[i] = acc_com * link.mass;
            moment[i] = link.inertia * wd + w.cross(&(link.inertia * w));
        }
        // Inward: forces f_i and moments n_i exerted on link i by link i-1,
        // n_i about origin i-1, both in frame i.
        let mut f = Vector3::zeros();
        let mut n = Vector3::zeros();
        let mut tau = Joints::zeros();
        for i in (0..6).rev() {
            let (f_next, n_next) = if i < 5 { (rot[i + 1].apply(&f), rot[i + 1].apply(&n)) } else { (f, n) };
            let p = pstar[i];
            n = n_next + p.cross(&f_next) + (p + links[i].com).cross(&force[i]) + moment[i];
            f = f_next + force[i];
            // z_{i-1} in frame i is the last row of Rz(q)Rx(alpha): (0, sin alpha, cos alpha).
            tau[i] = rot[i].sa * n.y + rot[i].ca * n.z;
        }
        tau
    }
}

/// Rz(theta) Rx(alpha) by its sines and cosines.
#[derive(Debug, Clone, Copy)]
struct LinkRotation {
    st: f64,
    ct: f64,
    sa: f64,
    ca: f64,
}

impl LinkRotation {
    /// R v = Rz(theta) (Rx(alpha) v).
    #[inline(always)]
    fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let y = self.ca * v.y - self.sa * v.z;
        let z = self.sa * v.y + self.ca * v.z;
        Vector3::new(self.ct * v.x - self.st * y, self.st * v.x + self.ct * y, z)
    }
    /// R^T v = Rx(-alpha) (Rz(-theta) v).
    #[inline(always)]
    fn inv(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let x = self.ct * v.x + self.st * v.y;
        let y = -self.st * v.x + self.ct * v.y;
        Vector3::new(x, self.ca * y + self.sa * v.z, -self.sa * y + self.ca * v.z)
    }
}

/// Mass properties of one body in its body frame (see [`crate::chain`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct BodyInertia {
    mass: f64,
    /// Centre of mass (m).
    com: Vector3<f64>,
    /// m * com (kg m).
    first_moment: Vector3<f64>,
    /// Inertia about the centre of mass (kg m^2).
    inertia: Matrix3<f64>,
    /// Inertia about the body-frame origin (kg m^2).
    inertia_origin: Matrix3<f64>,
}

impl BodyInertia {
    fn of(l: &LinkInertia) -> Self {
        let c = l.com;
        let origin = l.inertia + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * l.mass;
        Self { mass: l.mass, com: c, first_moment: c * l.mass, inertia: l.inertia, inertia_origin: origin }
    }
}

/// `link` (given in the frame `frame` is in the body frame) expressed in the body frame.
fn to_body(link: &LinkInertia, frame: &Pose) -> LinkInertia {
    let r = frame.rotation;
    LinkInertia { mass: link.mass, com: frame.position + r * link.com, inertia: r * link.inertia * r.transpose() }
}

/// The general rigid-body model of a [`SerialChain`]: link inertias, drives
/// and gravity, with recursive Newton-Euler inverse dynamics and the
/// composite-rigid-body mass matrix. Every arm family uses it (the PUMA 560
/// keeps its DH-specialised [`RigidBodyModel`] as a fast path, checked
/// against this one).
///
/// The chain and the links are fixed at construction (the body-frame
/// inertias are derived from them once); the switches and gravity may change.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainModel {
    chain: SerialChain,
    links: [LinkInertia; 6],
    body: [BodyInertia; 6],
    /// Drives 1..6.
    pub drives: [Drive; 6],
    /// Include the reflected rotor inertia G^2 J_m in D(q).
    pub motor_inertia: bool,
    /// Include friction f(qdot) in inverse dynamics.
    pub friction: bool,
    /// Gravitational acceleration in the base frame (m/s^2).
    pub gravity: Vector3<f64>,
}

impl ChainModel {
    /// A model from a chain, the links' mass properties in their link frames
    /// (see [`SerialChain::link_frames`]), drives and gravity (m/s^2, base frame).
    pub fn new(chain: SerialChain, links: [LinkInertia; 6], drives: [Drive; 6], gravity: Vector3<f64>) -> Self {
        let body = std::array::from_fn(|i| BodyInertia::of(&to_body(&links[i], &chain.link_in_body[i])));
        Self { chain, links, body, drives, motor_inertia: true, friction: false, gravity }
    }

    /// The kinematic chain.
    pub fn chain(&self) -> &SerialChain {
        &self.chain
    }

    /// Links 1..6 in their link frames, as given.
    pub fn links(&self) -> &[LinkInertia; 6] {
        &self.links
    }

    /// Link i (0-based) expressed in its body frame (origin on joint axis i, z along it).
    pub fn link_in_body_frame(&self, i: usize) -> LinkInertia {
        let b = &self.body[i];
        LinkInertia { mass: b.mass, com: b.com, inertia: b.inertia }
    }

    /// Checks the model's parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the link or drive.
    pub fn validate(&self) -> Result<()> {
        RigidBodyModel::validate_parts(&self.links, &self.drives, &self.gravity)
    }

    fn bodies_with(&self, payload: &Payload) -> [BodyInertia; 6] {
        let mut body = self.body;
        if payload.mass != 0.0 || payload.inertia != Matrix3::zeros() {
            let tip = self.chain.tip;
            let load = to_body(&payload.as_link(), &tip);
            let merged = self.link_in_body_frame(5).combined(&load);
            body[5] = BodyInertia::of(&merged);
        }
        body
    }

    /// Inverse dynamics tau(q, qdot, qddot) (N m) with gravity, drives as configured, `payload` in the hand.
    pub fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints, payload: &Payload) -> Joints {
        let body = self.bodies_with(payload);
        let mut tau = self.rne(&body, q, qd, qdd, -self.gravity);
        if self.motor_inertia {
            for i in 0..6 {
                tau[i] += self.drives[i].reflected_inertia() * qdd[i];
            }
        }
        tau + self.friction_torques(qd)
    }

    /// Gravity torques c(q) (N m).
    pub fn gravity_torques(&self, q: &Joints, payload: &Payload) -> Joints {
        let z = Joints::zeros();
        self.rne(&self.bodies_with(payload), q, &z, &z, -self.gravity)
    }

    /// Coriolis and centrifugal torques h(q, qdot) (N m), without friction.
    pub fn coriolis_torques(&self, q: &Joints, qd: &Joints, payload: &Payload) -> Joints {
        self.rne(&self.bodies_with(payload), q, qd, &Joints::zeros(), Vector3::zeros())
    }

    /// Friction torques f(qdot) (N m); zero when friction is off.
    pub fn friction_torques(&self, qd: &Joints) -> Joints {
        if !self.friction {
            return Joints::zeros();
        }
        Joints::from_fn(|i, _| self.drives[i].friction(qd[i]))
    }

    /// D(q) (kg m^2) by the composite-rigid-body algorithm: composite
    /// inertias of the subtrees from the hand inward, then D_ji = z_j . n_j,
    /// n_j the moment about origin j of the spatial force that a unit
    /// acceleration of joint i needs (Featherstone, *Rigid Body Dynamics
    /// Algorithms*, 2008, Sec. 6.2). Rotor inertia on the diagonal when enabled.
    pub fn mass_matrix(&self, q: &Joints, payload: &Payload) -> Matrix6<f64> {
        let body = self.bodies_with(payload);
        let rot = self.joint_rotations(q);
        // Composite (m, h = m c, I about the origin) of bodies i..6 in body frame i.
        let mut m = [0.0; 6];
        let mut h = [Vector3::zeros(); 6];
        let mut io = [Matrix3::zeros(); 6];
        for i in (0..6).rev() {
            m[i] += body[i].mass;
            h[i] += body[i].first_moment;
            io[i] += body[i].inertia_origin;
            if i > 0 {
                // Shift to body i-1: rotate by R_i, move the origin by p_i.
                let r = &rot[i];
                let p = self.chain.joints[i].position;
                let rh = r * h[i];
                let ir = r * io[i] * r.transpose();
                let shifted = ir - skew2(&p) * m[i] - skew(&p) * skew(&rh) - skew(&rh) * skew(&p);
                m[i - 1] += m[i];
                h[i - 1] += rh + p * m[i];
                io[i - 1] += shifted;
            }
        }
        let mut d = Matrix6::zeros();
        for i in 0..6 {
            // Unit acceleration about z_i through origin i.
            let mut n = io[i].column(2).into_owned();
            let mut f = Vector3::new(-h[i].y, h[i].x, 0.0); // e_z x h
            d[(i, i)] = n.z;
            for j in (0..i).rev() {
                // Force at origin j+1 in frame j+1 -> origin j in frame j.
                let r = &rot[j + 1];
                let p = self.chain.joints[j + 1].position;
                let rf = r * f;
                n = r * n + p.cross(&rf);
                f = rf;
                d[(j, i)] = n.z;
                d[(i, j)] = n.z;
            }
        }
        if self.motor_inertia {
            for i in 0..6 {
                d[(i, i)] += self.drives[i].reflected_inertia();
            }
        }
        d
    }

    /// Forward dynamics qddot = D^-1 (tau - h - c - f) (rad/s^2).
    ///
    /// # Errors
    /// As [`solve_forward`].
    pub fn forward_dynamics(&self, q: &Joints, qd: &Joints, tau: &Joints, payload: &Payload) -> Result<Joints> {
        solve_forward(q, &self.mass_matrix(q, payload), &self.inverse_dynamics(q, qd, &Joints::zeros(), payload), tau)
    }

    /// R_i = X_i.rotation Rz(theta_i): body frame i in body frame i-1.
    #[inline]
    fn joint_rotations(&self, q: &Joints) -> [Matrix3<f64>; 6] {
        std::array::from_fn(|i| {
            let mut r = self.chain.joints[i].rotation;
            let (s, c) = (q[i] + self.chain.offsets[i]).sin_cos();
            crate::chain::turn_z(&mut r, s, c);
            r
        })
    }

    /// Newton-Euler in body frames (Luh, Walker and Paul 1980): velocities
    /// and accelerations outward, forces and moments inward; `base_acc` is
    /// the base's linear acceleration (minus gravity for gravity).
    fn rne(&self, body: &[BodyInertia; 6], q: &Joints, qd: &Joints, qdd: &Joints, base_acc: Vector3<f64>) -> Joints {
        let rot = self.joint_rotations(q);
        let mut w = Vector3::zeros();
        let mut wd = Vector3::zeros();
        let mut vd = base_acc;
        let mut force = [Vector3::zeros(); 6];
        let mut moment = [Vector3::zeros(); 6];
        for i in 0..6 {
            let r = &rot[i];
            let p = &self.chain.joints[i].position;
            // Acceleration of origin i, in frame i-1, then in frame i.
            let a = vd + wd.cross(p) + w.cross(&w.cross(p));
            vd = r.tr_mul(&a);
            let w_in = r.tr_mul(&w);
            let wd_in = r.tr_mul(&wd);
            w = Vector3::new(w_in.x, w_in.y, w_in.z + qd[i]);
            // w_in x (z qd) = (w_in.y qd, -w_in.x qd, 0).
            wd = Vector3::new(wd_in.x + w_in.y * qd[i], wd_in.y - w_in.x * qd[i], wd_in.z + qdd[i]);
            let b = &body[i];
            let acc_com = vd + wd.cross(&b.com) + w.cross(&w.cross(&b.com));
            force[i] = acc_com * b.mass;
            moment[i] = b.inertia * wd + w.cross(&(b.inertia * w));
        }
        let mut f = Vector3::zeros();
        let mut n = Vector3::zeros();
        let mut tau = Joints::zeros();
        for i in (0..6).rev() {
            let (f_next, n_next, p_next) = if i < 5 {
                let r = &rot[i + 1];
                (r * f, r * n, self.chain.joints[i + 1].position)
            } else {
                (Vector3::zeros(), Vector3::zeros(), Vector3::zeros())
            };
            n = moment[i] + n_next + body[i].com.cross(&force[i]) + p_next.cross(&f_next);
            f = force[i] + f_next;
            tau[i] = n.z;
        }
        tau
    }
}

/// [v]x, the cross-product matrix.
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// [v]x [v]x = v v^T - |v|^2 E.
fn skew2(v: &Vector3<f64>) -> Matrix3<f64> {
    v * v.transpose() - Matrix3::identity() * v.norm_squared()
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
