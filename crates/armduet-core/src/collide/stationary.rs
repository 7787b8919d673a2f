//! Via points around a stationary robot's wrist sphere (Section 4.2).
//!
//! Robot 2 moves on the straight line W-Z; robot 1 rests with its sphere
//! centre at Q. Robot 2's centre must stay at least R = r1 + r2 from Q, i.e.
//! outside the pseudo-sphere of radius R (eq. 4.6). The line enters it at A
//! and leaves at B (eqs. 4.5-4.6); the collision-free curve is the arc A-B
//! of the great circle in the plane TP_Q through Q, A and B (eq. 4.11), the
//! minor arc, on the far side of the chord from Q. Via points are corners of
//! tangent lines to that arc, so that a planner can follow W, ..., Z as
//! connected straight segments:
//!
//! - Measure (1), [`Measure::CurveDeviation`] (Section 4.2.2): leave the line
//!   at A, rejoin at B; c via points V_i where tangents at
//!   P_i = rot(i phi / c) A meet (eqs. 4.12-4.17); deviation from the arc
//!   R (sec(phi / 2c) - 1) (eq. 4.18); c from eq. (4.20).
//! - Measure (2), [`Measure::PathDeviation`] (Section 4.2.3): cut the corners
//!   at A and B too: leave the line at C, where the tangent at an angle
//!   delta past A meets it (eqs. 4.21-4.22), rejoin at D, and cover the
//!   remaining arc phi' = phi - 2 delta (eq. 4.23) with c via points
//!   (eqs. 4.24-4.25).
//!
//! Reconstructions (the OCR of Section 4.2 is garbled or incomplete here):
//!
//! - Eqs. (4.15)-(4.17) print i = 1..c-1 for the via points; with tangent
//!   lines at P_0 = A, P_1, ..., P_c = B there are c + 1 tangents and c
//!   corners, as the text says ("c intermediate via points ... require
//!   c - 1 intermediate tangential lines"), so i = 1..c.
//! - Eq. (4.24) prints "(r1 + r2) sec(phi'/2c) - 1 <= d2"; the deviation of
//!   eq. (4.18) is (r1 + r2)(sec(phi'/2c) - 1), which is what eq. (4.25)
//!   solves for.
//! - Measure (2)'s via points lie between the tangents at P_1 and P_{c+1}
//!   (angles delta and phi - delta from A), i.e. c + 1 tangents, c corners;
//!   C and D are extra points on the original line, not counted in c.
//! - The thesis does not say what happens when C would fall before W (or D
//!   after Z), which happens when W or Z is close to the sphere or d2 is
//!   large. The corner angle is then reduced to the tangent from W (or Z),
//!   so C = W (D = Z); the corner deviation only shrinks, and eq. (4.23)
//!   becomes phi' = phi - delta_start - delta_end.
//! - The line through the centre (Section 4.2.2's "ultimate case": QA and
//!   QB antiparallel, TP_A parallel to TP_B, eq. 4.12 undefined): any plane
//!   through the line will do. The plane is chosen to contain the `side`
//!   direction (default world +z), so the detour bulges that way; the
//!   counts of eqs. (4.20) and (4.25) with phi = pi force c >= 2.

use std::f64::consts::FRAC_PI_2;

use nalgebra::Vector3;

use super::distance::line_sphere_raw;
pub use super::stationary_counts::*;
use super::{check_length, check_point, MAX_VIA_POINTS, THROUGH_CENTRE};
use crate::error::{Error, Result};

/// A plane n . x = offset (eq. 4.1), n a unit vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: Vector3<f64>,
    /// n . x for every point x of the plane (m).
    pub offset: f64,
}

impl Plane {
    /// Signed distance of `p` from the plane (m), positive on the normal's side.
    pub fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        self.normal.dot(p) - self.offset
    }
}

/// Which deviation the via points bound (Section 4.2.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// Measure (1): minimum deviation from the collision-free curve; the path
    /// keeps the original line up to A and from B (eqs. 4.12-4.20).
    CurveDeviation,
    /// Measure (2): minimum deviation from the original path and the curve
    /// together; the path cuts the corners at A and B (eqs. 4.21-4.25).
    PathDeviation,
}

/// A moving robot's straight line and a stationary robot's sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationaryProblem {
    /// Start W of robot 2's line (m, world frame); must be outside the sphere.
    pub start: Vector3<f64>,
    /// End Z of robot 2's line (m); must be outside the sphere.
    pub end: Vector3<f64>,
    /// Centre Q of robot 1's sphere (m).
    pub centre: Vector3<f64>,
    /// r1 + r2 (m, > 0).
    pub radius_sum: f64,
    /// For a line through Q only: the detour bulges toward this direction's
    /// component perpendicular to the line (default world +z; if that is
    /// parallel to the line, the world axis least aligned with it).
    pub side: Option<Vector3<f64>>,
}

/// Where the line crosses the pseudo-sphere, and the planes of Section 4.2.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Collision start A = W + lambda_a (Z - W) (eqs. 4.5-4.6).
    pub a: Vector3<f64>,
    /// Collision end B = W + lambda_b (Z - W).
    pub b: Vector3<f64>,
    /// Line parameter of A, in [0, 1].
    pub lambda_a: f64,
    /// Line parameter of B, in [0, 1].
    pub lambda_b: f64,
    /// Angle between QA and QB (rad): the arc of the collision-free curve.
    pub phi: f64,
    /// Unit normal ON_Q of the plane TP_Q (eq. 4.12), also the direction of
    /// the line SS' (eq. 4.10); rotating QA about it by phi gives QB (eq. 4.13).
    pub normal: Vector3<f64>,
    /// Tangential plane TP_A at A (eq. 4.7).
    pub plane_a: Plane,
    /// Tangential plane TP_B at B (eq. 4.8).
    pub plane_b: Plane,
    /// The plane TP_Q through Q, A and B (eqs. 4.10-4.11).
    pub plane_q: Plane,
    /// The point C where the line SS' (TP_A and TP_B, eq. 4.9) meets TP_Q;
    /// `None` when the line passes through the centre (TP_A parallel to TP_B).
    pub tangent_meet: Option<Vector3<f64>>,
    /// True when the line passes within [`THROUGH_CENTRE`] R of Q and the
    /// plane was chosen by the `side` hint.
    pub through_centre: bool,
    frame: Frame,
}

/// The in-plane frame: Q' (Q projected on TP_Q), R', the line's direction
/// e_l and the unit normal e_p from Q' toward the line, which lies at
/// signed distance h from Q' and has its closest point F.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Frame {
    q: Vector3<f64>,
    r: f64,
    e_l: Vector3<f64>,
    e_p: Vector3<f64>,
    h: f64,
    foot: Vector3<f64>,
}

impl Frame {
    /// Unit vector from Q' at angle theta from QA toward QB (eq. 4.13).
    fn direction(&self, crossing: &Crossing, theta: f64) -> Vector3<f64> {
        let ua = self.e_p * (crossing.phi / 2.0).cos() - self.e_l * (crossing.phi / 2.0).sin();
        rotate(&crossing.normal, theta, &ua)
    }

    /// The point of the line (F + x e_l) where the tangent at angle psi from
    /// e_p meets it: x sin psi + h cos psi = R'.
    fn tangent_on_line(&self, psi: f64) -> Vector3<f64> {
        self.foot + self.e_l * ((self.r - self.h * psi.cos()) / psi.sin())
    }

    /// Angle from A (toward B) of the tangent point seen from the line point
    /// at x (x < 0 before A); `sign` = -1 mirrors for the end side.
    fn tangent_angle_from(&self, x: f64, phi: f64) -> f64 {
        let rho = x.hypot(self.h);
        let t = (x.atan2(self.h) + (self.r / rho).min(1.0).acos() + phi / 2.0).max(0.0);
        t.min(phi / 2.0)
    }
}

/// Rotation of `v` about the unit axis `n` by `theta`:
/// v cos + n (n . v)(1 - cos) + (n x v) sin, eqs. (4.13)-(4.14) (R_N v = n x v).
pub(super) fn rotate(n: &Vector3<f64>, theta: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (s, c) = theta.sin_cos();
    v * c + n * (n.dot(v) * (1.0 - c)) + n.cross(v) * s
}

/// The path around the sphere and what it was built from.
#[derive(Debug, Clone, PartialEq)]
pub struct Detour {
    /// The path to plan as connected straight segments: W, A (or C),
    /// V_1..V_c, B (or D), Z, with coincident consecutive points (closer
    /// than [`LENGTH_MERGE`](super::LENGTH_MERGE)) removed. Just W, Z when the line stays
    /// outside the sphere.
    pub points: Vec<Vector3<f64>>,
    /// Number c of via points V_i (eq. 4.20 or 4.25); 0 without a crossing.
    pub via_count: usize,
    /// The via points V_i alone (eq. 4.17).
    pub via_points: Vec<Vector3<f64>>,
    /// Tangent points on the sphere, one per tangent line (P_0..P_c for
    /// Measure 1, P_1..P_{c+1} for Measure 2).
    pub tangent_points: Vec<Vector3<f64>>,
    /// Where the path leaves the original line (A, or C for Measure 2).
    pub departure: Option<Vector3<f64>>,
    /// Where it rejoins it (B, or D).
    pub rejoin: Option<Vector3<f64>>,
    /// Arc covered by the via points (rad): phi, or phi' for Measure 2.
    pub arc: f64,
    /// The largest deviation the construction allows (m): eq. (4.18) for
    /// Measure 1; for Measure 2 the larger of that and the corner deviations
    /// R (1 - cos delta) (eq. 4.21).
    pub deviation: f64,
    /// The crossing, `None` when the line stays outside the sphere.
    pub crossing: Option<Crossing>,
}

impl StationaryProblem {
    fn validate(&self) -> Result<()> {
        check_point("start", &self.start)?;
        check_point("end", &self.end)?;
        check_point("centre", &self.centre)?;
        check_length("radius_sum", self.radius_sum, true, "m")?;
        if let Some(s) = &self.side {
            check_point("side", s)?;
        }
        for (name, p) in [("start", &self.start), ("end", &self.end)] {
            let dist = (p - self.centre).norm();
            if dist < self.radius_sum {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    detail: format!(
                        "lies {:.6e} m inside the pseudo-sphere (distance {dist:.9} m from its centre, radius sum {} m); no path from it avoids the sphere",
                        self.radius_sum - dist,
                        self.radius_sum
                    ),
                });
            }
        }
        Ok(())
    }

    /// Where the line W-Z crosses the pseudo-sphere, with the tangential
    /// planes; `None` when it stays outside (touching is allowed).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when W or Z lies inside the sphere or a
    /// value is out of range; [`Error::NonFinite`] for NaN or infinity.
    pub fn crossing(&self) -> Result<Option<Crossing>> {
        self.validate()?;
        let (w, z, q, r) = (self.start, self.end, self.centre, self.radius_sum);
        let d = z - w;
        let a = d.norm_squared();
        // eqs. (4.5)-(4.6): the line against the pseudo-sphere.
        let Some((lo, hi)) = line_sphere_raw(&w, &z, &d, a, &q, r) else {
            return Ok(None);
        };
        if lo >= hi || hi <= 0.0 || lo >= 1.0 {
            return Ok(None);
        }
        let (lambda_a, lambda_b) = (lo.max(0.0), hi.min(1.0));
        let len = a.sqrt();
        let e_l = d / len;
        let foot = w + d * ((lo + hi) / 2.0);
        let mut off = foot - q;
        off -= e_l * off.dot(&e_l);
        let offset = off.norm();
        let through_centre = offset <= THROUGH_CENTRE * r;
        let e_p = if through_centre {
            let mut s = self.side.unwrap_or_else(Vector3::z);
            let mut perp = s - e_l * s.dot(&e_l);
            if perp.norm() <= 1e-6 * s.norm() || perp.norm() == 0.0 {
                let i = e_l.iamin();
                s = Vector3::ith(i, 1.0);
                perp = s - e_l * s.dot(&e_l);
            }
            perp.normalize()
        } else {
            off / offset
        };
        // eq. (4.12): QA x QB is along e_p x e_l; for a line through Q it
        // vanishes and e_p (from the hint) fixes the plane.
        let normal = e_p.cross(&e_l).normalize();
        let e_p = e_l.cross(&normal);
        let h_n = off.dot(&normal);
        let frame =
            Frame { q: q + normal * h_n, r: ((r - h_n) * (r + h_n)).max(0.0).sqrt(), e_l, e_p, h: off.dot(&e_p), foot };
        // Half-chord from the roots, accurate even near tangency.
        let half = (hi - lo) / 2.0 * len;
        let phi = 2.0 * half.atan2(frame.h);
        let pa = w + d * lambda_a;
        let pb = w + d * lambda_b;
        let plane_at = |p: &Vector3<f64>| {
            let n = (p - q).normalize();
            Plane { normal: n, offset: n.dot(p) } // eqs. (4.7), (4.8)
        };
        let tangent_meet = (!through_centre).then(|| frame.q + e_p * (frame.r / (phi / 2.0).cos()));
        Ok(Some(Crossing {
            a: pa,
            b: pb,
            lambda_a,
            lambda_b,
            phi,
            normal,
            plane_a: plane_at(&pa),
            plane_b: plane_at(&pb),
            plane_q: Plane { normal, offset: normal.dot(&q) }, // eq. (4.11)
            tangent_meet,
            through_centre,
            frame,
        }))
    }

    /// The via-point path for `measure` within the deviation `allowable`
    /// (m, > 0), with c from eq. (4.20) or (4.25).
    ///
    /// # Errors
    /// As [`StationaryProblem::crossing`]; [`Error::InvalidParameter`] when
    /// `allowable` is not positive or needs more than [`MAX_VIA_POINTS`].
    pub fn detour(&self, measure: Measure, allowable: f64) -> Result<Detour> {
        self.detour_impl(measure, allowable, None)
    }

    /// As [`StationaryProblem::detour`] with a given number of via points
    /// `via_count` (>= 1); for Measure (2) `allowable` still fixes the corner
    /// angle delta (eq. 4.22).
    ///
    /// # Errors
    /// As [`StationaryProblem::detour`], and [`Error::InvalidParameter`] when
    /// `via_count` cannot turn through the arc (arc / 2c must stay below
    /// 90 deg, so a line through the centre needs 2).
    pub fn detour_with_count(&self, measure: Measure, allowable: f64, via_count: usize) -> Result<Detour> {
        self.detour_impl(measure, allowable, Some(via_count))
    }

    fn detour_impl(&self, measure: Measure, allowable: f64, count: Option<usize>) -> Result<Detour> {
        check_length("allowable", allowable, true, "m")?;
        let (w, z, r) = (self.start, self.end, self.radius_sum);
        let Some(cr) = self.crossing()? else {
            let mut points = vec![w];
            push_distinct(&mut points, z);
            return Ok(Detour {
                points,
                via_count: 0,
                via_points: vec![],
                tangent_points: vec![],
                departure: None,
                rejoin: None,
                arc: 0.0,
                deviation: 0.0,
                crossing: None,
            });
        };
        let f = cr.frame;
        let phi = cr.phi;
        let (start_angle, arc, departure, rejoin, corner_dev) = match measure {
            Measure::CurveDeviation => (0.0, phi, cr.a, cr.b, 0.0),
            Measure::PathDeviation => {
                let delta = corner(r, allowable); // eq. (4.22)
                let x_w = (w - f.foot).dot(&f.e_l);
                let x_z = (z - f.foot).dot(&f.e_l);
                let limit_w = f.tangent_angle_from(x_w, phi);
                let limit_z = f.tangent_angle_from(-x_z, phi);
                let (ds, de) = (delta.min(limit_w), delta.min(limit_z));
                let c_pt = if delta >= limit_w { w } else { f.tangent_on_line(ds - phi / 2.0) };
                let d_pt = if delta >= limit_z { z } else { f.tangent_on_line(phi / 2.0 - de) };
                let dev = r * (1.0 - ds.max(de).cos()); // eq. (4.21)
                (ds, phi - ds - de, c_pt, d_pt, dev) // eq. (4.23)
            }
        };
        let c = match count {
            Some(c) => c,
            None => via_count(arc, r, allowable, "arc")?,
        };
        let half = arc / (2.0 * c.max(1) as f64);
        if c == 0 || c > MAX_VIA_POINTS || half >= FRAC_PI_2 || half.cos() < 1e-9 {
            return Err(Error::InvalidParameter {
                name: "via_count".into(),
                detail: format!(
                    "{c} via points cannot turn through an arc of {arc:.9} rad (arc / 2c must be below pi / 2, and c at most {MAX_VIA_POINTS})"
                ),
            });
        }
        let sec = 1.0 / half.cos();
        let tangent_dirs: Vec<Vector3<f64>> =
            (0..=c).map(|i| f.direction(&cr, start_angle + arc * i as f64 / c as f64)).collect();
        // eqs. (4.15)-(4.17): V_i on the bisector of QP_{i-1} and QP_i at R sec(arc / 2c).
        let via_points: Vec<Vector3<f64>> =
            tangent_dirs.windows(2).map(|u| f.q + (u[0] + u[1]).normalize() * (f.r * sec)).collect();
        let mut points = vec![w];
        push_distinct(&mut points, departure);
        for v in &via_points {
            push_distinct(&mut points, *v);
        }
        push_distinct(&mut points, rejoin);
        push_distinct(&mut points, z);
        Ok(Detour {
            points,
            via_count: c,
            via_points,
            tangent_points: tangent_dirs.iter().map(|u| f.q + u * f.r).collect(),
            departure: Some(departure),
            rejoin: Some(rejoin),
            arc,
            deviation: (r * (sec - 1.0)).max(corner_dev), // eq. (4.18)
            crossing: Some(cr),
        })
    }
}
