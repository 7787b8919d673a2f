//! The OPW family: an ortho-parallel basis (axis 1 perpendicular to axes 2
//! and 3, which are parallel) and a spherical wrist (axes 4, 5, 6 meet in
//! one point), after M. Brandstötter, A. Angerer and M. Hofbaur, "An
//! analytical solution of the inverse kinematics problem of industrial
//! serial manipulators with an ortho-parallel basis and a spherical wrist",
//! Austrian Robotics Workshop 2014. Most six-axis industrial arms (KUKA,
//! ABB, Fanuc, Staubli) and the PUMA 560 have this structure.
//!
//! [`OpwParameters`] holds the paper's seven lengths plus the ROS-Industrial
//! `opw_kinematics` joint offsets and sign corrections, and builds the chain.
//! [`SphericalWristIk`] solves any chain of this structure in its standard-DH
//! form ([`DhForm`]), so that a URDF of such an arm gets the closed form
//! without its OPW parameters being known: Pieper's decoupling, the wrist
//! centre from joints 1-3 (two shoulder and two elbow solutions), then
//! joints 4-6 from R36 (two wrist solutions).

use nalgebra::{Matrix3, Vector3};

use crate::chain::{JointSpec, SerialChain};
use crate::dh::{DhForm, DhLink};
use crate::error::{Error, Result, Unreachable};
use crate::limits::Joints;
use crate::model::trig::sin_cos;
use crate::pose::{wrap_angle, Pose};
use crate::robot::{Configuration, IkSolution};
use crate::tolerance::{REACH_SLACK, WRIST_SINGULAR_SIN};

/// The seven OPW lengths (m) and the joint conventions of ROS-Industrial's
/// `opw_kinematics` parameter files: theta_i = sign_i q_i - offset_i, with
/// theta the paper's angles and q the robot's (see [`OpwParameters::chain`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpwParameters {
    /// Shoulder offset along x from axis 1 to axis 2 (m).
    pub a1: f64,
    /// Elbow offset along x, between the forearm axis and axis 3 (m).
    pub a2: f64,
    /// Lateral offset along y (m).
    pub b: f64,
    /// Height of axis 2 above the base (m).
    pub c1: f64,
    /// Upper-arm length, axis 2 to axis 3 (m).
    pub c2: f64,
    /// Forearm length, axis 3 to the wrist centre (m).
    pub c3: f64,
    /// Wrist centre to the flange (m).
    pub c4: f64,
    /// Joint offsets (rad): minus the OPW model's angle at robot angle 0.
    pub offsets: [f64; 6],
    /// Direction of each robot joint relative to the OPW model's (+1 or -1).
    pub sign_corrections: [i8; 6],
}

impl OpwParameters {
    /// The chain the parameters describe. At OPW angles zero the arm stands
    /// upright: axis 1 is the base z axis, axes 2 and 3 point along y at
    /// (a1, 0, c1) and (a1, 0, c1 + c2), the forearm axis 4 along z at x =
    /// a1 + a2, the wrist centre at (a1 + a2, b, c1 + c2 + c3), axis 5 along
    /// y, axis 6 along z, and the flange c4 above the wrist centre with the
    /// base's orientation (the paper's Fig. 1). Robot angle q_i turns OPW
    /// angle theta_i = sign_i q_i - offset_i (the convention of
    /// `opw_kinematics`: a KUKA's offset -90 deg on joint 2 puts its upper
    /// arm horizontal at q = 0), i.e. joint i's axis is sign_i times the OPW
    /// axis and its zero is turned by -offset_i.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite length or offset, or a
    /// sign correction other than +1 / -1.
    pub fn chain(&self) -> Result<SerialChain> {
        let lengths = [self.a1, self.a2, self.b, self.c1, self.c2, self.c3, self.c4];
        if lengths.iter().chain(self.offsets.iter()).any(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "opw".into(),
                detail: format!("lengths {lengths:?} and offsets {:?} must be finite", self.offsets),
            });
        }
        if let Some(i) = self.sign_corrections.iter().position(|s| *s != 1 && *s != -1) {
            return Err(Error::InvalidParameter {
                name: format!("opw.sign_corrections[{}]", i + 1),
                detail: format!("must be +1 or -1, got {}", self.sign_corrections[i]),
            });
        }
        let at = |x: f64, y: f64, z: f64| Pose { position: Vector3::new(x, y, z), rotation: Matrix3::identity() };
        let origins = [
            at(0.0, 0.0, 0.0),
            at(self.a1, 0.0, self.c1),
            at(0.0, 0.0, self.c2),
            at(self.a2, self.b, 0.0),
            at(0.0, 0.0, self.c3),
            at(0.0, 0.0, self.c4),
        ];
        let axes = [Vector3::z(), Vector3::y(), Vector3::y(), Vector3::z(), Vector3::y(), Vector3::z()];
        let specs: [JointSpec; 6] = std::array::from_fn(|i| {
            let s = f64::from(self.sign_corrections[i]);
            // theta = s q - offset about the OPW axis = q about s * axis, after a
            // fixed turn by -offset about the OPW axis.
            let turn = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axes[i]), -self.offsets[i]);
            let origin = Pose { position: origins[i].position, rotation: *turn.matrix() };
            JointSpec { origin, axis: axes[i] * s, offset: 0.0, link_frame: Pose::identity() }
        });
        // Rot(axis, -offset) Rot(s axis, q) = Rot(axis, theta): every moving
        // frame is the OPW model's, so the flange needs no correction.
        SerialChain::new(&specs, Pose::identity())
    }
}

/// Which DH structure a chain must have for [`SphericalWristIk`], and its constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalWristIk {
    dh: DhForm,
    sigma1: f64,
    sigma3: f64,
    sigma4: f64,
    sigma5: f64,
    /// Lateral offset b = d2 + d3 (m).
    lateral: f64,
    /// Forearm as one link: length |(a3, d4)| and its angle phi.
    l3: f64,
    phi: f64,
    base_inv: Pose,
    tool_inv: Pose,
}

/// Twists within this of +-90 deg count as perpendicular axes (rad); the DH
/// form has already snapped them exactly.
fn is_right(alpha: f64) -> bool {
    (alpha.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-12
}

/// The planar two-link problem shared by the OPW and UR solvers: link 2 of
/// signed length `a2`, the forearm of length `l3` at angle `phi` to joint
/// 3's x axis; the wrist point at (x, y) in the arm plane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TwoLink {
    pub(crate) cos_beta: f64,
    pub(crate) sin_beta_abs: f64,
    pub(crate) angle: f64,
}

impl TwoLink {
    pub(crate) fn solve(x: f64, y: f64, a2: f64, l3: f64) -> Result<Self> {
        let r2 = x * x + y * y;
        let r = r2.sqrt();
        let outer = a2.abs() + l3;
        let inner = (a2.abs() - l3).abs();
        if r > outer + REACH_SLACK {
            return Err(Error::Unreachable { reason: Unreachable::BeyondReach, distance: r - outer });
        }
        if r < inner - REACH_SLACK {
            return Err(Error::Unreachable { reason: Unreachable::InsideInnerReach, distance: inner - r });
        }
        let cos_beta = ((r2 - a2 * a2 - l3 * l3) / (2.0 * a2 * l3)).clamp(-1.0, 1.0);
        Ok(Self { cos_beta, sin_beta_abs: (1.0 - cos_beta * cos_beta).max(0.0).sqrt(), angle: y.atan2(x) })
    }

    /// (theta2, beta) of both elbow branches (beta = theta3 + phi): for
    /// elbow sign e, beta = atan2(e |sin beta|, cos beta) and theta2 =
    /// angle - atan2(l3 e |sin beta|, a2 + l3 cos beta), so the second's two
    /// angles are the first's negated (atan2 is odd in y): two atan2, not four.
    pub(crate) fn branches(&self, a2: f64, l3: f64) -> [(f64, f64); 2] {
        let beta = self.sin_beta_abs.atan2(self.cos_beta);
        let shoulder = (l3 * self.sin_beta_abs).atan2(a2 + l3 * self.cos_beta);
        [(self.angle - shoulder, beta), (self.angle + shoulder, -beta)]
    }
}

/// The elbow flag: +1 when the elbow is above the shoulder-wrist line seen
/// in the reach direction (see [`Configuration`]); `x` the wrist point's
/// horizontal offset from the shoulder in the arm plane.
pub(crate) fn elbow_flag(sigma1: f64, a2: f64, sin_beta: f64, x: f64) -> i8 {
    // The cross product of (wrist - shoulder) and (elbow - shoulder) in the
    // vertical arm plane is sigma1 a2 (x s2 - y c2) = -sigma1 a2 l3 sin(beta).
    let up = -sigma1 * a2.signum() * sin_beta * if x < 0.0 { -1.0 } else { 1.0 };
    if up >= 0.0 {
        1
    } else {
        -1
    }
}

pub(crate) fn flag(v: f64) -> i8 {
    if v < 0.0 {
        -1
    } else {
        1
    }
}

/// Index of a configuration in [`Configuration::all`]'s order.
pub(crate) fn branch_index(c: Configuration) -> usize {
    (usize::from(c.arm < 0) << 2) | (usize::from(c.elbow < 0) << 1) | usize::from(c.wrist < 0)
}

/// Joints 4-6 of a spherical wrist R36 = Rz(t4) Rx(alpha4) Rz(t5) Rx(alpha5) Rz(t6),
/// alpha4, alpha5 = +-90 deg: (t4, t5, t6) for wrist sign `w`, and whether it is singular.
pub(crate) fn wrist_angles(r36: &Matrix3<f64>, s4: f64, s5: f64, w: f64, t4_ref: f64) -> ([f64; 3], bool) {
    // Third column (s5' c4, s5' s4, -s4 s5 c5') with s5' = sigma5 sin t5 ...;
    // third row (sigma4 sin t5 c6, -sigma4 sin t5 s6, -sigma4 sigma5 cos t5).
    let c5 = -s4 * s5 * r36[(2, 2)];
    let s5_abs = r36[(0, 2)].hypot(r36[(1, 2)]);
    if s5_abs < WRIST_SINGULAR_SIN {
        let t4 = if w > 0.0 { t4_ref } else { wrap_angle(t4_ref + std::f64::consts::PI) };
        let t5 = if c5 >= 0.0 { 0.0 } else { std::f64::consts::PI };
        // Rz(t6) = K^T Rz(t4)^T R36 with K = Rx(alpha4) Rz(t5) Rx(alpha5).
        let rx = |s: f64| Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -s, 0.0, s, 0.0);
        let (st5, ct5) = (0.0, if t5 == 0.0 { 1.0 } else { -1.0 });
        let rz5 = Matrix3::new(ct5, -st5, 0.0, st5, ct5, 0.0, 0.0, 0.0, 1.0);
        let k = rx(s4) * rz5 * rx(s5);
        let (st4, ct4) = t4.sin_cos();
        let rz4 = Matrix3::new(ct4, -st4, 0.0, st4, ct4, 0.0, 0.0, 0.0, 1.0);
        let n = k.transpose() * rz4.transpose() * r36;
        return ([wrap_angle(t4), t5, n[(1, 0)].atan2(n[(0, 0)])], true);
    }
    let t4 = (w * s5 * r36[(1, 2)]).atan2(w * s5 * r36[(0, 2)]);
    let t5 = (w * s5_abs).atan2(c5);
    let t6 = (-w * s4 * r36[(2, 1)]).atan2(w * s4 * r36[(2, 0)]);
    ([t4, t5, t6], false)
}

/// Rz(t1) Rx(alpha1) Rz(t23) Rx(alpha3) for alpha = sigma 90 deg, in closed
/// form from (sin, cos) of t1 and t23: each entry is a signed product of one
/// sine or cosine of each angle (or zero).
fn r03(st1: f64, ct1: f64, st: f64, ct: f64, s1: f64, s3: f64) -> Matrix3<f64> {
    let s13 = s1 * s3;
    Matrix3::new(ct1 * ct, s13 * st1, ct1 * s3 * st, st1 * ct, -s13 * ct1, st1 * s3 * st, s1 * st, 0.0, -s13 * ct)
}

impl SphericalWristIk {
    /// The solver for `dh`, or None when the chain lacks the structure
    /// (|alpha1| = |alpha3| = |alpha4| = |alpha5| = 90 deg, alpha2 = 0,
    /// a4 = a5 = d5 = 0).
    pub fn new(dh: &DhForm) -> Option<Self> {
        let l = &dh.links;
        let ok = is_right(l[0].alpha)
            && l[1].alpha == 0.0
            && is_right(l[2].alpha)
            && is_right(l[3].alpha)
            && is_right(l[4].alpha)
            && l[3].a == 0.0
            && l[4].a == 0.0
            && l[4].d == 0.0
            && l[1].a != 0.0;
        if !ok {
            return None;
        }
        let (a3, d4) = (l[2].a, l[3].d);
        let sigma3 = l[2].alpha.signum();
        Some(Self {
            dh: *dh,
            sigma1: l[0].alpha.signum(),
            sigma3,
            sigma4: l[3].alpha.signum(),
            sigma5: l[4].alpha.signum(),
            lateral: l[1].d + l[2].d,
            l3: a3.hypot(d4),
            phi: (-d4 * sigma3).atan2(a3),
            base_inv: dh.base.inverse(),
            tool_inv: dh.tool.inverse(),
        })
    }

    /// The DH form it solves.
    pub fn dh(&self) -> &DhForm {
        &self.dh
    }

    fn links(&self) -> &[DhLink; 6] {
        &self.dh.links
    }

    /// Every branch of `target` (hand pose, base frame), in
    /// [`Configuration::all`] order; branches whose shoulder side cannot
    /// reach are left out (possible when a1 != 0).
    ///
    /// # Errors
    /// [`Error::Unreachable`] when no branch reaches.
    pub fn solve(&self, target: &Pose, reference: Option<&Joints>) -> Result<Vec<IkSolution>> {
        let t6 = self.base_inv.compose(target).compose(&self.tool_inv);
        let w = t6.position;
        let l = self.links();
        let (a1, d1, a2) = (l[0].a, l[0].d, l[1].a);
        let b = self.lateral;
        let rho2 = w.x * w.x + w.y * w.y - b * b;
        if rho2 < -REACH_SLACK {
            return Err(Error::Unreachable {
                reason: Unreachable::InsideShoulderCylinder,
                distance: b.abs() - w.x.hypot(w.y),
            });
        }
        let rho = rho2.max(0.0).sqrt();
        let t4_ref = reference.map_or(l[3].offset, |r| self.dh.sign[3] * r[3] + l[3].offset);
        let mut slots: [Option<IkSolution>; 8] = [None; 8];
        let mut last_err = None;
        let psi = w.y.atan2(w.x);
        for shoulder in [1.0, -1.0] {
            let r = shoulder * rho;
            let t1 = psi - (-b * self.sigma1).atan2(r);
            let x = r - a1;
            let y = self.sigma1 * (w.z - d1);
            let two = match TwoLink::solve(x, y, a2, self.l3) {
                Ok(t) => t,
                Err(e) => {
                    last_err = Some(e);
                    continue;
                }
            };
            let (st1, ct1) = sin_cos(t1);
            let [(t2, beta), mirror] = two.branches(a2, self.l3);
            // The mirror solution has the other flag, even where sin(beta) = 0.
            let elbow_plus = elbow_flag(self.sigma1, a2, sin_cos(beta).0, x);
            for (elbow, (t2, beta)) in [(elbow_plus, (t2, beta)), (-elbow_plus, mirror)] {
                let t3 = beta - self.phi;
                let (st, ct) = sin_cos(t2 + t3);
                let r36 = r03(st1, ct1, st, ct, self.sigma1, self.sigma3).tr_mul(&t6.rotation);
                let ([t4, t5, t6a], singular) = wrist_angles(&r36, self.sigma4, self.sigma5, 1.0, t4_ref);
                let flipped = if singular {
                    wrist_angles(&r36, self.sigma4, self.sigma5, -1.0, t4_ref).0
                } else {
                    use std::f64::consts::PI;
                    [wrap_angle(t4 + PI), -t5, wrap_angle(t6a + PI)]
                };
                for (wrist, [a4, a5, a6]) in [(1i8, [t4, t5, t6a]), (-1, flipped)] {
                    let config = Configuration { arm: flag(shoulder), elbow, wrist };
                    let q = self.dh.joints_of(&[t1, t2, t3, a4, a5, a6]);
                    slots[branch_index(config)] = Some(IkSolution { q, config, wrist_singular: singular });
                }
            }
        }
        let out: Vec<IkSolution> = slots.into_iter().flatten().collect();
        if out.is_empty() {
            return Err(last_err.unwrap_or(Error::NoSolution { detail: "no branch reaches".into() }));
        }
        Ok(out)
    }

    /// The branch flags of a joint vector, as [`SphericalWristIk::solve`] labels them.
    pub fn configuration(&self, q: &Joints) -> Configuration {
        let th = self.dh.theta(q);
        let l = self.links();
        let a2 = l[1].a;
        let beta = th[2] + self.phi;
        let x = a2 * th[1].cos() + self.l3 * (th[1] + beta).cos();
        Configuration {
            arm: flag(x + l[0].a),
            elbow: elbow_flag(self.sigma1, a2, beta.sin(), x),
            wrist: flag(th[4].sin()),
        }
    }
}

/// The wrist centre C (m, base frame) by the paper's closed form, from the
/// parameters alone: an independent check of [`OpwParameters::chain`].
pub fn opw_wrist_centre(p: &OpwParameters, q: &Joints) -> Vector3<f64> {
    let th: [f64; 6] = std::array::from_fn(|i| f64::from(p.sign_corrections[i]) * q[i] - p.offsets[i]);
    // The paper's eq. for the wrist centre C.
    let psi3 = p.a2.atan2(p.c3);
    let k = p.a2.hypot(p.c3);
    let cx1 = p.c2 * th[1].sin() + k * (th[1] + th[2] + psi3).sin() + p.a1;
    let cy1 = p.b;
    let cz1 = p.c2 * th[1].cos() + k * (th[1] + th[2] + psi3).cos();
    let (s1, c1) = th[0].sin_cos();
    Vector3::new(cx1 * c1 - cy1 * s1, cx1 * s1 + cy1 * c1, cz1 + p.c1)
}
