//! Hand poses and the thesis's Euler-angle convention.
//!
//! The thesis writes the hand orientation as R = Rz(gamma) Ry(beta) Rx(alpha)
//! (eq. 2.2), with Phi = (alpha, beta, gamma) in radians. The angular velocity
//! Omega and the Euler rates are related by eq. (2.12), Omega = E(Phi) Phidot,
//! and its inverse eq. (2.13), Phidot = M(Phi) Omega, which carries sec(beta)
//! and is singular at beta = +-90 deg.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::error::{ensure_finite, Error, Result};
use crate::tolerance::{EULER_GIMBAL_COS, ROTATION_DEFECT};

/// A rigid pose: position (m) and rotation, both in a parent frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Origin of the frame in the parent frame (m).
    pub position: Vector3<f64>,
    /// Orientation: columns are the frame's x, y, z axes (n, s, a) in the parent frame.
    pub rotation: Matrix3<f64>,
}

impl Pose {
    /// The identity pose.
    pub fn identity() -> Self {
        Self { position: Vector3::zeros(), rotation: Matrix3::identity() }
    }

    /// A pose from position (m) and Euler angles Phi = (alpha, beta, gamma) (rad), eq. (2.2).
    pub fn from_euler(position: Vector3<f64>, euler: Vector3<f64>) -> Self {
        Self { position, rotation: rotation_from_euler(euler) }
    }

    /// A pose from a homogeneous 4x4 matrix given row-major.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for NaN or infinite entries, [`Error::NotARotation`]
    /// when the upper-left block is not a rotation to within 1e-9 or the last
    /// row is not (0, 0, 0, 1).
    pub fn from_homogeneous(name: &'static str, m: &[[f64; 4]; 4]) -> Result<Self> {
        for row in m {
            ensure_finite(name, row)?;
        }
        let last = m[3];
        if last[0] != 0.0 || last[1] != 0.0 || last[2] != 0.0 || last[3] != 1.0 {
            return Err(Error::NotARotation { name, detail: format!("last row is {last:?}, not [0, 0, 0, 1]") });
        }
        let rotation = Matrix3::new(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]);
        check_rotation(name, &rotation)?;
        Ok(Self { position: Vector3::new(m[0][3], m[1][3], m[2][3]), rotation })
    }

    /// The homogeneous 4x4 matrix, row-major.
    pub fn to_homogeneous(&self) -> [[f64; 4]; 4] {
        let r = &self.rotation;
        let p = &self.position;
        [
            [r[(0, 0)], r[(0, 1)], r[(0, 2)], p.x],
            [r[(1, 0)], r[(1, 1)], r[(1, 2)], p.y],
            [r[(2, 0)], r[(2, 1)], r[(2, 2)], p.z],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }

    /// Composition `self * other` (other expressed in self's frame).
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose { position: self.position + self.rotation * other.position, rotation: self.rotation * other.rotation }
    }

    /// The inverse pose.
    pub fn inverse(&self) -> Pose {
        let rt = self.rotation.transpose();
        Pose { position: -(rt * self.position), rotation: rt }
    }

    /// Euler angles of this pose's rotation (rad), see [`euler_from_rotation`].
    pub fn euler(&self) -> Vector3<f64> {
        euler_from_rotation(&self.rotation)
    }
}

/// Checks that `r` is orthonormal with determinant +1, to 1e-9.
///
/// # Errors
/// [`Error::NotARotation`] with the measured defect.
pub fn check_rotation(name: &'static str, r: &Matrix3<f64>) -> Result<()> {
    let defect = (r.transpose() * r - Matrix3::identity()).abs().max();
    let det = r.determinant();
    if defect > ROTATION_DEFECT || (det - 1.0).abs() > ROTATION_DEFECT {
        return Err(Error::NotARotation {
            name,
            detail: format!("max |R^T R - I| = {defect:.3e}, det R = {det:.12} (tolerance {ROTATION_DEFECT:.0e})"),
        });
    }
    Ok(())
}

/// R = Rz(gamma) Ry(beta) Rx(alpha), eq. (2.2); `euler` = (alpha, beta, gamma) in rad.
pub fn rotation_from_euler(euler: Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::of(euler).rotation()
}

/// The sines and cosines of Euler angles (alpha, beta, gamma), taken once
/// where both R and E(Phi) are needed at the same angles (the branch scan).
#[derive(Debug, Clone, Copy)]
pub(crate) struct EulerTrig {
    sa: f64,
    ca: f64,
    sb: f64,
    cb: f64,
    sg: f64,
    cg: f64,
}

impl EulerTrig {
    pub(crate) fn of(euler: Vector3<f64>) -> Self {
        let (sa, ca) = euler.x.sin_cos();
        let (sb, cb) = euler.y.sin_cos();
        let (sg, cg) = euler.z.sin_cos();
        Self { sa, ca, sb, cb, sg, cg }
    }

    /// R of eq. (2.2), as [`rotation_from_euler`].
    pub(crate) fn rotation(&self) -> Matrix3<f64> {
        let Self { sa, ca, sb, cb, sg, cg } = *self;
        // Appendix D lists the same entries: n = (CgCb, SgCb, -Sb), ...
        Matrix3::new(
            cg * cb,
            cg * sb * sa - sg * ca,
            cg * sb * ca + sg * sa,
            sg * cb,
            sg * sb * sa + cg * ca,
            sg * sb * ca - cg * sa,
            -sb,
            cb * sa,
            cb * ca,
        )
    }

    /// E(Phi) of eq. (2.12), as [`angular_velocity_map`].
    pub(crate) fn angular_velocity_map(&self) -> Matrix3<f64> {
        angular_map(self.sb, self.cb, self.sg, self.cg)
    }
}

/// Euler angles (alpha, beta, gamma) in rad of a rotation, Appendix C.
///
/// Ranges: beta in [-pi/2, pi/2], alpha and gamma in (-pi, pi].
///
/// At the gimbal points beta = +-90 deg (where |cos beta| < 1e-12) only
/// gamma - alpha (beta = +90) or gamma + alpha (beta = -90) is defined. The
/// choice made there is alpha = 0, so that gamma carries the whole rotation
/// about the base z axis. This is deterministic and reproduces the thesis's
/// start pose (0, 90, 90) deg. Use [`euler_from_rotation_near`] to keep a
/// sequence of angles continuous through the gimbal point instead.
pub fn euler_from_rotation(r: &Matrix3<f64>) -> Vector3<f64> {
    euler_from_rotation_near(r, None)
}

/// As [`euler_from_rotation`], but at the gimbal points alpha is taken from
/// `reference` (when given) instead of 0, and gamma follows from it.
pub fn euler_from_rotation_near(r: &Matrix3<f64>, reference: Option<Vector3<f64>>) -> Vector3<f64> {
    let (nx, ny, nz) = (r[(0, 0)], r[(1, 0)], r[(2, 0)]);
    let cos_beta = nx.hypot(ny);
    if cos_beta > EULER_GIMBAL_COS {
        // Appendix C: gamma = atan(ny / nx); beta = atan(-nz / (nx Cg + ny Sg));
        // alpha = atan((Sg ax - Cg ay) / (Cg sy - Sg sx)), all in two-argument
        // form. Alpha comes from Rz(-gamma) R = Ry(beta) Rx(alpha), whose
        // entries are O(1) even near the gimbal point, so a rotation rebuilt
        // from the angles stays exact when gamma itself is poorly determined.
        let gamma = ny.atan2(nx);
        let (sg, cg) = gamma.sin_cos();
        let beta = (-nz).atan2(nx * cg + ny * sg);
        let alpha = (sg * r[(0, 2)] - cg * r[(1, 2)]).atan2(cg * r[(1, 1)] - sg * r[(0, 1)]);
        return Vector3::new(alpha, beta, gamma);
    }
    let alpha = reference.map_or(0.0, |e| wrap_angle(e.x));
    // Both gimbal branches read gamma -+ alpha from the second column:
    // beta = +90: R01 = -sin(g - a), R11 = cos(g - a);
    // beta = -90: R01 = -sin(g + a), R11 = cos(g + a).
    let combined = (-r[(0, 1)]).atan2(r[(1, 1)]);
    if nz < 0.0 {
        Vector3::new(alpha, std::f64::consts::FRAC_PI_2, wrap_angle(combined + alpha))
    } else {
        Vector3::new(alpha, -std::f64::consts::FRAC_PI_2, wrap_angle(combined - alpha))
    }
}

/// Wraps an angle into (-pi, pi].
///
/// Angles within (-3 pi, 3 pi) take one addition, which gives the same bits
/// as the remainder below: there `a -+ 2 pi` is exact (Sterbenz) or is the
/// very subtraction the remainder path makes.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > -PI && a <= PI {
        return a;
    }
    if a > PI && a < 3.0 * PI {
        return a - TAU;
    }
    if a > -3.0 * PI && a <= -PI {
        return a + TAU;
    }
    wrap_angle_remainder(a)
}

fn wrap_angle_remainder(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut w = a % two_pi;
    if w <= -std::f64::consts::PI {
        w += two_pi;
    } else if w > std::f64::consts::PI {
        w -= two_pi;
    }
    w
}

/// E(Phi) of eq. (2.12): Omega = E(Phi) Phidot. Defined everywhere; its
/// determinant is cos(beta).
pub fn angular_velocity_map(euler: Vector3<f64>) -> Matrix3<f64> {
    let (sb, cb) = euler.y.sin_cos();
    let (sg, cg) = euler.z.sin_cos();
    angular_map(sb, cb, sg, cg)
}

/// E(Phi) from the sines and cosines of beta and gamma (alpha does not enter).
fn angular_map(sb: f64, cb: f64, sg: f64, cg: f64) -> Matrix3<f64> {
    Matrix3::new(cg * cb, -sg, 0.0, sg * cb, cg, 0.0, -sb, 0.0, 1.0)
}

/// M(Phi) of eq. (2.13): Phidot = M(Phi) Omega.
///
/// # Errors
/// [`Error::Singular`] when |cos beta| < 1e-9, where sec(beta) would be divided
/// by (beta = +-90 deg, the thesis's start orientation among them);
/// [`Error::NonFinite`] for a NaN or infinite angle.
pub fn euler_rate_map(euler: Vector3<f64>) -> Result<Matrix3<f64>> {
    crate::error::ensure_finite("euler", euler.as_slice())?;
    let (sb, cb) = euler.y.sin_cos();
    if cb.abs() < crate::tolerance::EULER_RATE_SINGULAR_COS {
        return Err(Error::Singular {
            what: "the Euler-rate map M(Phi) of eq. (2.13)",
            detail: format!(
                "beta = {:.9} deg, |cos beta| = {:.3e} < {:.0e}; Euler rates are undefined there, \
                 use the angular velocity instead",
                euler.y.to_degrees(),
                cb.abs(),
                crate::tolerance::EULER_RATE_SINGULAR_COS
            ),
        });
    }
    let (sg, cg) = euler.z.sin_cos();
    let sec = 1.0 / cb;
    Ok(Matrix3::new(cg * sec, sg * sec, 0.0, -sg, cg, 0.0, cg * sb * sec, sg * sb * sec, 1.0))
}

/// The rotation vector (axis times angle, rad) that takes `from` to `to`,
/// expressed in the parent frame: `to = exp([w]x) from`.
pub fn rotation_error(from: &Matrix3<f64>, to: &Matrix3<f64>) -> Vector3<f64> {
    let r = to * from.transpose();
    // sin(theta) times the axis, and cos(theta): the angle by atan2 keeps full
    // precision for small rotations, where acos((tr R - 1) / 2) loses half the digits.
    let v = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5;
    let c = (r.trace() - 1.0) * 0.5;
    let s = v.norm();
    if c > -0.5 {
        let theta = s.atan2(c);
        if s < 1e-300 {
            return Vector3::zeros();
        }
        return v * (theta / s);
    }
    // Near a half turn the antisymmetric part vanishes; the symmetric part holds the axis.
    Rotation3::from_matrix_unchecked(r).scaled_axis()
}

/// The angle (rad) of the rotation between two orientations, in [0, pi].
pub fn rotation_angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    rotation_error(a, b).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn euler_round_trip_away_from_gimbal() {
        for &(a, b, g) in &[(0.3, -0.4, 2.0), (-3.0, 1.2, -0.1), (1.0, 0.0, 3.1)] {
            let e = Vector3::new(a, b, g);
            let back = euler_from_rotation(&rotation_from_euler(e));
            // 1e-12 rad: a handful of roundings in atan2 of O(1) arguments.
            assert!((back - e).abs().max() < 1e-12, "{e:?} -> {back:?}");
        }
    }

    #[test]
    fn gimbal_choice_is_alpha_zero_and_reproduces_thesis_start() {
        let e = Vector3::new(0.0, FRAC_PI_2, FRAC_PI_2);
        let back = euler_from_rotation(&rotation_from_euler(e));
        assert!((back - e).abs().max() < 1e-12, "{back:?}");
        // A different (alpha, gamma) pair with the same gamma - alpha gives the same rotation.
        let other = Vector3::new(0.5, FRAC_PI_2, FRAC_PI_2 + 0.5);
        let r = rotation_from_euler(other);
        assert!((r - rotation_from_euler(e)).abs().max() < 1e-15);
        let near = euler_from_rotation_near(&r, Some(other));
        assert!((near - other).abs().max() < 1e-12);
        // beta = -90 branch.
        let down = Vector3::new(0.7, -FRAC_PI_2, -1.1);
        let near = euler_from_rotation_near(&rotation_from_euler(down), Some(down));
        assert!((near - down).abs().max() < 1e-12, "{near:?}");
    }

    #[test]
    fn rate_maps_are_inverse_and_singularity_is_reported() {
        let e = Vector3::new(0.2, 0.7, -1.3);
        let m = euler_rate_map(e).unwrap();
        let prod = m * angular_velocity_map(e);
        assert!((prod - Matrix3::identity()).abs().max() < 1e-14);
        assert!(matches!(euler_rate_map(Vector3::new(0.0, FRAC_PI_2, FRAC_PI_2)), Err(Error::Singular { .. })));
    }

    #[test]
    fn wrap_angle_fast_path_equals_the_remainder() {
        let mut x = -40.0f64;
        while x < 40.0 {
            for v in [x, std::f64::consts::PI, -std::f64::consts::PI, 3.0 * std::f64::consts::PI, x.next_up()] {
                assert_eq!(wrap_angle(v).to_bits(), wrap_angle_remainder(v).to_bits(), "{v}");
            }
            x += 1.0e-4;
        }
    }

    #[test]
    fn wrap_angle_range() {
        assert_eq!(wrap_angle(std::f64::consts::PI), std::f64::consts::PI);
        assert!((wrap_angle(-std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-15);
        assert!((wrap_angle(7.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-15);
    }
}
