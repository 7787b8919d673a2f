//! [`RigidBodyModel`]: the dynamics of a six-joint standard-DH chain by the
//! recursive Newton-Euler equations (Luh, Walker and Paul 1980), every
//! vector of link i in its DH frame i, with an optional payload in the hand,
//! motor rotor inertia reflected through the gears, and friction. The PUMA
//! 560's inverse dynamics; its mass matrix by Newton-Euler columns stays as
//! the check of the composite-rigid-body algorithm of [`crate::dynamics::ChainModel`].
//!
//! The equation of motion is eq. (3.20) of the thesis plus the drive terms:
//! tau = D(q) qddot + h(q, qdot) + c(q) + f(qdot), where D includes the
//! reflected rotor inertia G^2 J_m on its diagonal and f is joint friction
//! (zero unless enabled).

use nalgebra::{Matrix6, Vector3};

use crate::dh::DhChain;
use crate::dynamics::{friction_torques, solve_forward, validate_parts, Drive, LinkInertia, Payload};
use crate::error::Result;
use crate::limits::Joints;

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
        validate_parts(&self.links, &self.drives, &self.gravity)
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
        friction_torques(&self.drives, self.friction, qd)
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
        let (st, ct) = crate::model::trig::sin_cos_6(&std::array::from_fn(|i| q[i] + self.chain.links[i].offset));
        std::array::from_fn(|i| {
            let (sa, ca) = crate::dh::twist_sin_cos(self.chain.links[i].alpha);
            LinkRotation { st: st[i], ct: ct[i], sa, ca }
        })
    }

    /// Link 6 merged with the payload.
    fn links_with(&self, payload: &Payload) -> [LinkInertia; 6] {
        let mut links = self.links;
        if !payload.is_none() {
            links[5] = links[5].combined(&payload.as_link());
        }
        links
    }

    fn rne(&self, q: &Joints, qd: &Joints, qdd: &Joints, payload: &Payload, terms: Terms) -> Joints {
        let rot = self.rotations(q);
        let merged;
        let links = if payload.is_none() {
            &self.links
        } else {
            merged = self.links_with(payload);
            &merged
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
