//! [`ChainModel`]: the rigid-body dynamics of any [`SerialChain`], by
//! recursive Newton-Euler (inverse dynamics, gravity, Coriolis) and the
//! composite-rigid-body algorithm (the mass matrix), every vector of link i
//! in its body frame B_i (origin on axis i, z along it; see
//! [`crate::chain`]).
//!
//! Speed: the six sines and cosines come from [`crate::model::trig`]; in
//! Newton-Euler each joint's fixed rotation X_i is applied in its
//! specialised form (most are the identity or a quarter turn, a move of
//! coordinates, see `FixedRotation`) and the joint's own Rz(theta) by its
//! sine and cosine, so no 3x3 product is formed for an axis-aligned chain.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::chain::SerialChain;
use crate::dynamics::{drive_torques, solve_forward, validate_parts, Drive, LinkInertia, Payload};
use crate::error::Result;
use crate::limits::Joints;
use crate::pose::Pose;

/// Mass properties of one body in its body frame.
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

/// Rz(theta) v from sin and cos of theta.
#[inline(always)]
fn rz(s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}

/// Rz(theta)^T v.
#[inline(always)]
fn rz_t(s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(c * v.x + s * v.y, c * v.y - s * v.x, v.z)
}

/// The general rigid-body model of a [`SerialChain`]: link inertias, drives
/// and gravity, with recursive Newton-Euler inverse dynamics and the
/// composite-rigid-body mass matrix. Every arm family uses it (the PUMA 560
/// keeps its DH-specialised [`crate::dynamics::RigidBodyModel`] as a fast
/// path for inverse dynamics, checked against this one).
///
/// The chain and the links are fixed at construction (the body-frame
/// inertias are derived from them once); the switches and gravity may change.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainModel {
    chain: SerialChain,
    links: [LinkInertia; 6],
    body: [BodyInertia; 6],
    /// Joint i's origin coincides with joint i-1's (p_i = 0, as at a
    /// spherical wrist): Newton-Euler skips that link's transport terms.
    origin_shared: [bool; 6],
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
        let body = std::array::from_fn(|i| BodyInertia::of(&to_body(&links[i], &chain.link_in_body()[i])));
        let origin_shared = std::array::from_fn(|i| chain.joints()[i].position == Vector3::zeros());
        Self { chain, links, body, origin_shared, drives, motor_inertia: true, friction: false, gravity }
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
    /// [`crate::error::Error::InvalidParameter`] naming the link or drive.
    pub fn validate(&self) -> Result<()> {
        validate_parts(&self.links, &self.drives, &self.gravity)
    }

    /// Runs `f` on the body inertias with `payload` merged into link 6; on
    /// the model's own (borrowed, not copied) when there is none.
    #[inline(always)]
    fn with_bodies<R>(&self, payload: &Payload, f: impl FnOnce(&[BodyInertia; 6]) -> R) -> R {
        if payload.is_none() {
            return f(&self.body);
        }
        let mut merged = self.body;
        let load = to_body(&payload.as_link(), self.chain.tip());
        merged[5] = BodyInertia::of(&self.link_in_body_frame(5).combined(&load));
        f(&merged)
    }

    /// Newton-Euler torques of the links alone, without the drives' terms,
    /// with `payload` in the hand and the base accelerating by `base_acc`
    /// (minus gravity, for gravity). The PUMA 560 calls it with the
    /// switches and gravity of its DH model and adds the drives itself.
    pub(crate) fn link_torques(
        &self,
        q: &Joints,
        qd: &Joints,
        qdd: &Joints,
        payload: &Payload,
        base_acc: Vector3<f64>,
    ) -> Joints {
        self.with_bodies(payload, |body| self.rne(body, q, qd, qdd, base_acc))
    }

    /// Inverse dynamics tau(q, qdot, qddot) (N m) with gravity, drives as configured, `payload` in the hand.
    pub fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints, payload: &Payload) -> Joints {
        let tau = self.link_torques(q, qd, qdd, payload, -self.gravity);
        tau + drive_torques(&self.drives, self.motor_inertia, self.friction, qd, qdd)
    }

    /// Gravity torques c(q) (N m).
    pub fn gravity_torques(&self, q: &Joints, payload: &Payload) -> Joints {
        let z = Joints::zeros();
        self.link_torques(q, &z, &z, payload, -self.gravity)
    }

    /// Coriolis and centrifugal torques h(q, qdot) (N m), without friction.
    pub fn coriolis_torques(&self, q: &Joints, qd: &Joints, payload: &Payload) -> Joints {
        self.link_torques(q, qd, &Joints::zeros(), payload, Vector3::zeros())
    }

    /// Friction torques f(qdot) (N m); zero when friction is off.
    pub fn friction_torques(&self, qd: &Joints) -> Joints {
        crate::dynamics::friction_torques(&self.drives, self.friction, qd)
    }

    /// D(q) (kg m^2) by the composite-rigid-body algorithm: composite
    /// inertias of the subtrees from the hand inward, then D_ji = z_j . n_j,
    /// n_j the moment about origin j of the spatial force that a unit
    /// acceleration of joint i needs (Featherstone, *Rigid Body Dynamics
    /// Algorithms*, 2008, Sec. 6.2). Rotor inertia on the diagonal when enabled.
    pub fn mass_matrix(&self, q: &Joints, payload: &Payload) -> Matrix6<f64> {
        self.with_bodies(payload, |body| self.crba(body, q))
    }

    /// The composite-rigid-body recursion of [`ChainModel::mass_matrix`] on `body`.
    fn crba(&self, body: &[BodyInertia; 6], q: &Joints) -> Matrix6<f64> {
        let (s, c) = self.chain.joint_sin_cos(q);
        // R_i = X_i Rz(theta_i): body frame i in body frame i-1.
        let rot: [Matrix3<f64>; 6] = std::array::from_fn(|i| {
            let mut r = self.chain.joints()[i].rotation;
            crate::chain::turn_z(&mut r, s[i], c[i]);
            r
        });
        // Composite (m, h = m c, I about the origin) of bodies i..6 in body frame i.
        let mut m = [0.0; 6];
        let mut h = [Vector3::zeros(); 6];
        let mut io = [Matrix3::zeros(); 6];
        for i in (0..6).rev() {
            m[i] += body[i].mass;
            h[i] += body[i].first_moment;
            io[i] += body[i].inertia_origin;
            if i > 0 {
                // Shift to body i-1: rotate by R_i, move the origin by p_i:
                // I' = R I R^T - m [p]x[p]x - [p]x[rh]x - [rh]x[p]x, and
                // [a]x[b]x = b a^T - (a . b) E.
                let r = &rot[i];
                let p = self.chain.joints()[i].position;
                let rh = r * h[i];
                let outer = p * (p * m[i] + rh * 2.0).transpose();
                let sym = (outer + outer.transpose()) * 0.5;
                let shifted = r * io[i] * r.transpose() - sym
                    + Matrix3::identity() * (m[i] * p.norm_squared() + 2.0 * p.dot(&rh));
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
                let p = self.chain.joints()[j + 1].position;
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

    /// Newton-Euler in body frames (Luh, Walker and Paul 1980): velocities
    /// and accelerations outward, forces and moments inward; `base_acc` is
    /// the base's linear acceleration (minus gravity for gravity). Link i's
    /// force and moment about its origin come from its first moment h and
    /// its inertia about the origin: f = m a + wd x h + w x (w x h),
    /// n = I_o wd + w x (I_o w) + h x a (a the origin's acceleration).
    fn rne(&self, body: &[BodyInertia; 6], q: &Joints, qd: &Joints, qdd: &Joints, base_acc: Vector3<f64>) -> Joints {
        let (s, c) = self.chain.joint_sin_cos(q);
        let mut force = [Vector3::zeros(); 6];
        let mut moment = [Vector3::zeros(); 6];
        // Link 1: the base is at rest (w = wd = 0), so w and wd are joint 1's
        // own rates about z, and of its force and moment only the moment's z
        // component enters a torque (tau_1; no link before it takes its
        // force): (I_o wd + w x (I_o w) + h x a).z = I_o,zz qdd_1 + (h x a).z.
        let mut vd = rz_t(s[0], c[0], &self.chain.fixed_rotation(0).apply_t(&base_acc));
        let mut w = Vector3::new(0.0, 0.0, qd[0]);
        let mut wd = Vector3::new(0.0, 0.0, qdd[0]);
        let h0 = &body[0].first_moment;
        let moment0_z = body[0].inertia_origin[(2, 2)] * qdd[0] + (h0.x * vd.y - h0.y * vd.x);
        for i in 1..6 {
            let x = self.chain.fixed_rotation(i);
            // Acceleration of origin i, in frame i-1, then in frame i
            // (no transport term where origin i is origin i-1).
            let a = if self.origin_shared[i] {
                vd
            } else {
                let p = &self.chain.joints()[i].position;
                vd + wd.cross(p) + w.cross(&w.cross(p))
            };
            vd = rz_t(s[i], c[i], &x.apply_t(&a));
            let w_in = rz_t(s[i], c[i], &x.apply_t(&w));
            let wd_in = rz_t(s[i], c[i], &x.apply_t(&wd));
            w = Vector3::new(w_in.x, w_in.y, w_in.z + qd[i]);
            // w_in x (z qd) = (w_in.y qd, -w_in.x qd, 0).
            wd = Vector3::new(wd_in.x + w_in.y * qd[i], wd_in.y - w_in.x * qd[i], wd_in.z + qdd[i]);
            let b = &body[i];
            let h = &b.first_moment;
            force[i] = vd * b.mass + wd.cross(h) + w.cross(&w.cross(h));
            moment[i] = b.inertia_origin * wd + w.cross(&(b.inertia_origin * w)) + h.cross(&vd);
        }
        let mut f = force[5];
        let mut n = moment[5];
        let mut tau = Joints::zeros();
        tau[5] = n.z;
        for i in (1..5).rev() {
            let x = self.chain.fixed_rotation(i + 1);
            let f_next = x.apply(&rz(s[i + 1], c[i + 1], &f));
            n = moment[i] + x.apply(&rz(s[i + 1], c[i + 1], &n));
            if !self.origin_shared[i + 1] {
                n += self.chain.joints()[i + 1].position.cross(&f_next);
            }
            f = force[i] + f_next;
            tau[i] = n.z;
        }
        // Joint 1: the z component alone.
        let x = self.chain.fixed_rotation(1);
        let mut n_z = moment0_z + x.apply(&rz(s[1], c[1], &n)).z;
        if !self.origin_shared[1] {
            let f_next = x.apply(&rz(s[1], c[1], &f));
            n_z += self.chain.joints()[1].position.cross(&f_next).z;
        }
        tau[0] = n_z;
        tau
    }
}
