//! The UR family: axes 2, 3 and 4 parallel, axis 1 perpendicular to them,
//! axes 4, 5 and 5, 6 perpendicular and meeting, no spherical wrist (Universal
//! Robots UR3/5/10/16 and their e-Series, and look-alikes). The closed form
//! follows K. P. Hawkins, "Analytic inverse kinematics for the Universal
//! Robots UR-5/UR-10 arms", Georgia Institute of Technology, 2013, written on
//! the chain's standard-DH form ([`DhForm`]) with the twist signs left
//! general: joint 1 from the lateral offset of the wrist-2 point (two
//! shoulder solutions), joint 5 from the lateral component of the tool axis
//! (two wrist solutions), joint 6 from the tool's other axes, then the planar
//! three-link problem of joints 2-4 (two elbow solutions).

use nalgebra::Vector3;

use crate::dh::DhForm;
use crate::error::{Error, Result, Unreachable};
use crate::limits::Joints;
use crate::model::trig::sin_cos;
use crate::opw::{branch_index, elbow_flag, flag, TwoLink};
use crate::pose::{wrap_angle, Pose};
use crate::robot::{Configuration, IkSolution};
use crate::tolerance::{REACH_SLACK, WRIST_SINGULAR_SIN};

/// The UR-family solver of one chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UrIk {
    dh: DhForm,
    sigma1: f64,
    sigma4: f64,
    sigma5: f64,
    /// b = d2 + d3 + d4 (m): the distance of the arm plane from axis 1.
    lateral: f64,
    l3: f64,
    phi: f64,
    base_inv: Pose,
    tool_inv: Pose,
}

fn is_right(alpha: f64) -> bool {
    (alpha.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-12
}

impl UrIk {
    /// The solver for `dh`, or None without the structure (a1 = a4 = a5 = 0,
    /// alpha2 = alpha3 = 0, |alpha1| = |alpha4| = |alpha5| = 90 deg).
    pub fn new(dh: &DhForm) -> Option<Self> {
        let l = &dh.links;
        let ok = l[0].a == 0.0
            && is_right(l[0].alpha)
            && l[1].alpha == 0.0
            && l[2].alpha == 0.0
            && is_right(l[3].alpha)
            && is_right(l[4].alpha)
            && l[3].a == 0.0
            && l[4].a == 0.0
            && l[1].a != 0.0
            && l[2].a != 0.0;
        if !ok {
            return None;
        }
        let a3 = l[2].a;
        Some(Self {
            dh: *dh,
            sigma1: l[0].alpha.signum(),
            sigma4: l[3].alpha.signum(),
            sigma5: l[4].alpha.signum(),
            lateral: l[1].d + l[2].d + l[3].d,
            l3: a3.abs(),
            phi: if a3 < 0.0 { std::f64::consts::PI } else { 0.0 },
            base_inv: dh.base.inverse(),
            tool_inv: dh.tool.inverse(),
        })
    }

    /// The DH form it solves.
    pub fn dh(&self) -> &DhForm {
        &self.dh
    }

    /// Every branch of `target` (hand pose, base frame) in [`Configuration::all`] order.
    ///
    /// # Errors
    /// [`Error::Unreachable`] when no branch reaches.
    pub fn solve(&self, target: &Pose, reference: Option<&Joints>) -> Result<Vec<IkSolution>> {
        let t6 = self.base_inv.compose(target).compose(&self.tool_inv);
        let l = &self.dh.links;
        let (d1, a2, d5) = (l[0].d, l[1].a, l[4].d);
        let p5 = t6.position;
        let rho = p5.x.hypot(p5.y);
        let b = self.lateral;
        if rho < b.abs() - REACH_SLACK {
            return Err(Error::Unreachable { reason: Unreachable::InsideShoulderCylinder, distance: b.abs() - rho });
        }
        let psi = p5.y.atan2(p5.x);
        let lean = (self.sigma1 * b / rho.max(1e-300)).clamp(-1.0, 1.0).asin();
        let t6_ref = reference.map_or(l[5].offset, |r| self.dh.sign[5] * r[5] + l[5].offset);
        let (x6, y6, z6) = (
            t6.rotation.column(0).into_owned(),
            t6.rotation.column(1).into_owned(),
            t6.rotation.column(2).into_owned(),
        );
        let mut slots: [Option<IkSolution>; 8] = [None; 8];
        let mut last_err = None;
        let rot = &t6.rotation;
        for shoulder in [1.0, -1.0] {
            // sin(t1 - psi) = sigma1 b / rho; front (+1) when cos(t1 - psi) >= 0.
            let t1 = if shoulder > 0.0 { psi + lean } else { psi + std::f64::consts::PI - lean };
            let (s1, c1) = sin_cos(t1);
            let z1 = Vector3::new(self.sigma1 * s1, -self.sigma1 * c1, 0.0);
            let c5 = (-self.sigma4 * self.sigma5 * z6.dot(&z1)).clamp(-1.0, 1.0);
            let s5_abs = (1.0 - c5 * c5).max(0.0).sqrt();
            let singular = s5_abs < WRIST_SINGULAR_SIN;
            // R01 = Rz(t1) Rx(alpha1): x1 = (c1, s1, 0), y1 = (0, 0, sigma1).
            let row0 = Vector3::new(c1, s1, 0.0).transpose() * rot;
            let row1 = rot.row(2) * self.sigma1;
            let p1 = Vector3::new(c1 * p5.x + s1 * p5.y, self.sigma1 * (p5.z - d1), 0.0);
            let (lx, ly) = (x6.dot(&z1), y6.dot(&z1));
            // Joints 5, 6 and t234 = t2 + t3 + t4 of wrist sign w: (t5, t6, t234, sin t234, cos t234).
            let wrist = |w: f64| {
                let s5 = w * s5_abs;
                let t5 = s5.atan2(c5);
                let (t6a, s6, c6) = if singular {
                    let (s, c) = sin_cos(t6_ref);
                    (t6_ref, s, c)
                } else {
                    // (sigma4 s5 c6, -sigma4 s5 s6) = (lx, ly).
                    let (sy, cx) = (-w * self.sigma4 * ly, w * self.sigma4 * lx);
                    let h = sy.hypot(cx);
                    (sy.atan2(cx), sy / h, cx / h)
                };
                // First column of R14 = R16 (Rz(t5) Rx(alpha5) Rz(t6))^T = Rz(t234) Rx(alpha4):
                // R16 times row 0 of R46, (c5 c6, -c5 s6, sigma5 s5).
                let v = Vector3::new(c5 * c6, -c5 * s6, self.sigma5 * s5);
                let t234 = (row1 * v)[0].atan2((row0 * v)[0]);
                let (s234, c234) = sin_cos(t234);
                (t5, t6a, t234, s234, c234)
            };
            let upper = wrist(1.0);
            let lower = if singular {
                wrist(-1.0)
            } else {
                // The other wrist of a regular pose: s5, sin t6 and cos t6 change sign, so
                // v does, and t5 -> -t5, t6 -> t6 + pi, t234 -> t234 + pi (two atan2
                // and a hypot instead of four atan2, a hypot and a sin_cos).
                let (t5, t6a, t234, s234, c234) = upper;
                let turn = |a: f64| if a > 0.0 { a - std::f64::consts::PI } else { a + std::f64::consts::PI };
                (-t5, turn(t6a), turn(t234), -s234, -c234)
            };
            for (w, (t5, t6a, t234, s234, c234)) in [(1.0, upper), (-1.0, lower)] {
                let x = p1.x - d5 * self.sigma4 * s234;
                let y = p1.y + d5 * self.sigma4 * c234;
                let two = match TwoLink::solve(x, y, a2, self.l3) {
                    Ok(t) => t,
                    Err(e) => {
                        last_err = Some(e);
                        continue;
                    }
                };
                let [(t2, beta), mirror] = two.branches(a2, self.l3);
                // The mirror solution has the other flag, even where sin(beta) = 0.
                let elbow = elbow_flag(self.sigma1, a2, sin_cos(beta).0, x);
                for (elbow, (t2, beta)) in [(elbow, (t2, beta)), (-elbow, mirror)] {
                    let t3 = beta - self.phi;
                    let t4 = t234 - t2 - t3;
                    let config = Configuration { arm: flag(shoulder), elbow, wrist: flag(w) };
                    let q = self.dh.joints_of(&[t1, t2, t3, wrap_angle(t4), t5, t6a]);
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

    /// The branch flags of a joint vector, as [`UrIk::solve`] labels them.
    pub fn configuration(&self, q: &Joints) -> Configuration {
        let th = self.dh.theta(q);
        let l = &self.dh.links;
        let a2 = l[1].a;
        let beta = th[2] + self.phi;
        let t234 = th[1] + th[2] + th[3];
        let x = a2 * th[1].cos() + self.l3 * (th[1] + beta).cos();
        Configuration {
            arm: flag(x + l[4].d * self.sigma4 * t234.sin()),
            elbow: elbow_flag(self.sigma1, a2, beta.sin(), x),
            wrist: flag(th[4].sin()),
        }
    }
}
