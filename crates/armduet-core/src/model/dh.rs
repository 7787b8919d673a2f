//! Serial chains in standard Denavit-Hartenberg form:
//! A_i = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), frame i at the end of link i.
//!
//! Kinematics here are generic (any six revolute joints); the PUMA 560 adds
//! its closed forms on top in [`crate::puma560`]. [`DhChain::to_chain`] and
//! [`modified_dh_chain`] build the general [`SerialChain`]; [`DhForm`] finds
//! the standard-DH description of any six-revolute chain, on which the
//! analytic inverse kinematics of the OPW and UR families work.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::chain::{JointSpec, SerialChain};
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::pose::Pose;

/// One standard-DH link (lengths in m, angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhLink {
    /// Link length a_i along x_i (m).
    pub a: f64,
    /// Link twist alpha_i about x_i (rad).
    pub alpha: f64,
    /// Link offset d_i along z_{i-1} (m).
    pub d: f64,
    /// Constant added to the joint variable: theta_i = q_i + offset_i (rad).
    pub offset: f64,
}

/// sin and cos of a link twist, exact for the usual twists 0 and +-90 deg
/// (which also saves two libm calls per use).
#[inline]
pub fn twist_sin_cos(alpha: f64) -> (f64, f64) {
    use std::f64::consts::FRAC_PI_2;
    if alpha == 0.0 {
        (0.0, 1.0)
    } else if alpha == FRAC_PI_2 {
        (1.0, 0.0)
    } else if alpha == -FRAC_PI_2 {
        (-1.0, 0.0)
    } else {
        alpha.sin_cos()
    }
}

impl DhLink {
    /// Rotation of frame i in frame i-1, Rz(theta) Rx(alpha).
    #[inline]
    pub fn rotation(&self, q: f64) -> Matrix3<f64> {
        let (st, ct) = (q + self.offset).sin_cos();
        let (sa, ca) = twist_sin_cos(self.alpha);
        Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca)
    }

    /// Origin of frame i in frame i-1.
    #[inline]
    pub fn translation(&self, q: f64) -> Vector3<f64> {
        let (st, ct) = (q + self.offset).sin_cos();
        Vector3::new(self.a * ct, self.a * st, self.d)
    }

    /// Origin of frame i seen from origin i-1, expressed in frame i:
    /// p*_i = (a_i, d_i sin alpha_i, d_i cos alpha_i). Independent of q.
    #[inline]
    pub fn offset_in_own_frame(&self) -> Vector3<f64> {
        let (sa, ca) = twist_sin_cos(self.alpha);
        Vector3::new(self.a, self.d * sa, self.d * ca)
    }
}

/// A chain of six revolute standard-DH links.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhChain {
    /// Links 1..6.
    pub links: [DhLink; 6],
}

impl DhChain {
    /// Frames 0..6 in the base frame (frame 0 is the identity).
    pub fn frames(&self, q: &Joints) -> [Pose; 7] {
        let mut frames = [Pose::identity(); 7];
        for i in 0..6 {
            let link = &self.links[i];
            let prev = frames[i];
            frames[i + 1] = Pose {
                position: prev.position + prev.rotation * link.translation(q[i]),
                rotation: prev.rotation * link.rotation(q[i]),
            };
        }
        frames
    }

    /// Pose of frame 6 in the base frame, by the product A_1 ... A_6.
    pub fn fk(&self, q: &Joints) -> Pose {
        self.frames(q)[6]
    }

    /// Geometric Jacobian at the origin of frame 6, in the base frame, eq. (2.6):
    /// column i is (z_{i-1} x (p - p_{i-1}), z_{i-1}); rows are (v, Omega).
    pub fn jacobian(&self, q: &Joints) -> Matrix6<f64> {
        let frames = self.frames(q);
        let p = frames[6].position;
        let mut j = Matrix6::zeros();
        for i in 0..6 {
            let z = frames[i].rotation.column(2).into_owned();
            let lin = z.cross(&(p - frames[i].position));
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        j
    }

    /// Jdot(q, qdot) qdot: the hand's linear and angular acceleration (base frame)
    /// when qddot = 0, eq. (2.7). Computed by propagating velocities outward
    /// rather than by differentiating J, which costs one pass.
    pub fn jdot_qdot(&self, q: &Joints, qd: &Joints) -> Vector6<f64> {
        let frames = self.frames(q);
        let mut omega = Vector3::zeros(); // angular velocity of frame i-1
        let mut omega_dot = Vector3::zeros();
        let mut acc = Vector3::zeros(); // linear acceleration of origin i-1
        for i in 0..6 {
            let z = frames[i].rotation.column(2).into_owned();
            let omega_next = omega + z * qd[i];
            // z_{i-1} turns with frame i-1: d/dt z = omega_{i-1} x z.
            let omega_dot_next = omega_dot + omega.cross(&z) * qd[i];
            let r = frames[i + 1].position - frames[i].position;
            acc += omega_dot_next.cross(&r) + omega_next.cross(&omega_next.cross(&r));
            omega = omega_next;
            omega_dot = omega_dot_next;
        }
        Vector6::new(acc.x, acc.y, acc.z, omega_dot.x, omega_dot.y, omega_dot.z)
    }
}

impl DhChain {
    /// The same chain as a general [`SerialChain`]: joint i's origin is the
    /// identity in DH frame i-1 (whose z is axis i), link frame i is
    /// S_i = Tz(d_i) Tx(a_i) Rx(alpha_i) in the joint's moving frame, and the
    /// hand is DH frame 6.
    pub fn to_chain(&self) -> SerialChain {
        let specs = self.links.map(|l| JointSpec {
            origin: Pose::identity(),
            axis: Vector3::z(),
            offset: l.offset,
            link_frame: l.screw(),
        });
        SerialChain::new(&specs, Pose::identity()).expect("a DH table gives finite unit axes")
    }
}

impl DhLink {
    /// S = Tz(d) Tx(a) Rx(alpha), the constant part of A_i.
    pub fn screw(&self) -> Pose {
        let (sa, ca) = twist_sin_cos(self.alpha);
        Pose {
            position: Vector3::new(self.a, 0.0, self.d),
            rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca),
        }
    }
}

/// A chain from a modified (Craig) DH table: frame i = Rx(alpha_{i-1})
/// Tx(a_{i-1}) Rz(theta_i) Tz(d_i) in frame i-1, with `links[i]` holding
/// (a_{i-1}, alpha_{i-1}, d_i, offset_i); the hand is frame 6 followed by `tool`.
pub fn modified_dh_chain(links: &[DhLink; 6], tool: Pose) -> SerialChain {
    let specs = links.map(|l| {
        let (sa, ca) = twist_sin_cos(l.alpha);
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca);
        // Rx(alpha) Tx(a) Tz(d): Tz(d) commutes with Rz(theta).
        JointSpec {
            origin: Pose { position: Vector3::new(l.a, 0.0, 0.0) + rx * Vector3::new(0.0, 0.0, l.d), rotation: rx },
            axis: Vector3::z(),
            offset: l.offset,
            link_frame: Pose::identity(),
        }
    });
    SerialChain::new(&specs, tool).expect("a DH table gives finite unit axes")
}

/// The standard-DH description of any six-revolute chain: DH frame 0 in the
/// chain's base frame, the six links (theta_i = sign_i q_i + offset_i), and
/// the hand in DH frame 6. The analytic solvers work on this form.
///
/// Frames follow the axis lines at q = 0: z_{i-1} along axis i (its sign
/// chosen along the description's axis, or along the previous z for
/// parallel axes, so that parallel axes have alpha = 0), x_i along the
/// common normal of axes i and i+1 (through the previous origin when they
/// are parallel), frame 6 at frame 5's origin with alpha_6 = a_6 = d_6 = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhForm {
    /// DH frame 0 in the chain's base frame.
    pub base: Pose,
    /// Links 1..6 (offset_i as in theta_i = sign_i q_i + offset_i).
    pub links: [DhLink; 6],
    /// +1 when z_{i-1} points along the description's axis i, -1 when against it.
    pub sign: [f64; 6],
    /// The hand frame in DH frame 6.
    pub tool: Pose,
}

/// Lengths below this (m) are taken as zero in the DH form, and twists
/// within this (rad) of a multiple of 90 deg as exactly that: it lets the
/// structural tests of the analytic families see a URDF's printed 1.5708
/// or its 1e-17 residues as what they mean.
pub const DH_SNAP: f64 = 1e-9;

fn snap_angle(a: f64) -> f64 {
    use std::f64::consts::FRAC_PI_2;
    let k = (a / FRAC_PI_2).round();
    if (a - k * FRAC_PI_2).abs() < DH_SNAP {
        crate::pose::wrap_angle(k * FRAC_PI_2)
    } else {
        a
    }
}

fn snap_length(v: f64) -> f64 {
    if v.abs() < DH_SNAP {
        0.0
    } else {
        v
    }
}

fn signed_angle(from: &Vector3<f64>, to: &Vector3<f64>, about: &Vector3<f64>) -> f64 {
    from.cross(to).dot(about).atan2(from.dot(to))
}

impl DhForm {
    /// The DH form of `chain`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when two consecutive axes coincide (the
    /// chain then has fewer than six independent joints).
    pub fn of_chain(chain: &SerialChain) -> Result<Self> {
        let zero = Joints::zeros();
        let axes = chain.axes(&zero);
        let hand = chain.fk(&zero);
        let mut sign = [1.0; 6];
        let mut z = [Vector3::zeros(); 6];
        let mut x = [Vector3::zeros(); 6];
        let mut o = [Vector3::zeros(); 6];
        let mut a = [0.0; 6];
        let mut d = [0.0; 6];
        let mut alpha = [0.0; 6];
        let (p0, z0) = axes[0];
        z[0] = z0;
        o[0] = p0 + z0 * (-p0).dot(&z0);
        for k in 1..6 {
            let (pk, zk_raw) = axes[k];
            let za = z[k - 1];
            let cross = za.cross(&zk_raw);
            let (foot_a, foot_b, zk);
            if cross.norm() < DH_SNAP {
                let s = za.dot(&zk_raw).signum();
                sign[k] = s;
                zk = zk_raw * s;
                foot_a = o[k - 1];
                foot_b = pk + zk * (o[k - 1] - pk).dot(&zk);
            } else {
                zk = zk_raw;
                let w0 = o[k - 1] - pk;
                let b = za.dot(&zk);
                let (dd, e) = (za.dot(&w0), zk.dot(&w0));
                let denom = 1.0 - b * b;
                foot_a = o[k - 1] + za * ((b * e - dd) / denom);
                foot_b = pk + zk * ((e - b * dd) / denom);
            }
            let v = foot_b - foot_a;
            x[k] = if v.norm() > DH_SNAP {
                v.normalize()
            } else if cross.norm() >= DH_SNAP {
                cross.normalize()
            } else if k > 1 {
                x[k - 1]
            } else {
                return Err(Error::InvalidParameter {
                    name: "joint[2]".into(),
                    detail: "its axis coincides with joint 1's: the chain has fewer than six independent joints".into(),
                });
            };
            if k > 1 && cross.norm() < DH_SNAP && v.norm() <= DH_SNAP {
                return Err(Error::InvalidParameter {
                    name: format!("joint[{}]", k + 1),
                    detail: format!(
                        "its axis coincides with joint {}'s: the chain has fewer than six independent joints",
                        k
                    ),
                });
            }
            z[k] = zk;
            o[k] = foot_b;
            d[k - 1] = snap_length((foot_a - o[k - 1]).dot(&za));
            a[k - 1] = snap_length(v.dot(&x[k]));
            alpha[k - 1] = snap_angle(signed_angle(&za, &zk, &x[k]));
        }
        x[0] = x[1];
        let mut links = [DhLink { a: 0.0, alpha: 0.0, d: 0.0, offset: 0.0 }; 6];
        for k in 1..6 {
            links[k - 1] = DhLink {
                a: a[k - 1],
                alpha: alpha[k - 1],
                d: d[k - 1],
                offset: signed_angle(&x[k - 1], &x[k], &z[k - 1]),
            };
        }
        // Link 6: frame 6 = frame 5 turned by theta_6 (zero at q = 0).
        let frame =
            |k: usize| Pose { position: o[k], rotation: Matrix3::from_columns(&[x[k], z[k].cross(&x[k]), z[k]]) };
        let base = frame(0);
        let tool = frame(5).inverse().compose(&hand);
        Ok(Self { base, links, sign, tool })
    }

    /// theta (the DH joint angles) of joint vector q.
    #[inline]
    pub fn theta(&self, q: &Joints) -> [f64; 6] {
        std::array::from_fn(|i| self.sign[i] * q[i] + self.links[i].offset)
    }

    /// q of DH angles theta, each wrapped into (-pi, pi].
    #[inline]
    pub fn joints_of(&self, theta: &[f64; 6]) -> Joints {
        Joints::from_fn(|i, _| crate::pose::wrap_angle(self.sign[i] * (theta[i] - self.links[i].offset)))
    }

    /// DH frame 6 in DH frame 0 for a hand pose given in the chain's base frame.
    #[inline]
    pub fn frame6_of_hand(&self, hand: &Pose) -> Pose {
        self.base.inverse().compose(hand).compose(&self.tool.inverse())
    }

    /// The hand pose (chain base frame) by the DH product; equal to the chain's FK.
    pub fn fk(&self, q: &Joints) -> Pose {
        let th = self.theta(q);
        let mut t = self.base;
        for (i, l) in self.links.iter().enumerate() {
            t = t.compose(&Pose { position: l.translation(th[i] - l.offset), rotation: l.rotation(th[i] - l.offset) });
        }
        t.compose(&self.tool)
    }
}
