//! Constant rotations specialised at construction, for the general chain's
//! fixed joint transforms.

use nalgebra::{Matrix3, Vector3};

/// A constant rotation, specialised at construction: most joint origins of
/// DH tables and URDFs are the identity or a quarter turn about a
/// coordinate axis (a signed permutation), which apply by moving and
/// negating coordinates instead of a 3x3 product.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FixedRotation {
    /// The identity.
    Identity,
    /// X e_j = sign_j e_{axis_j}.
    Signed { axis: [usize; 3], sign: [f64; 3] },
    /// Any other rotation.
    General(Matrix3<f64>),
}

/// Entries of a rotation this close to 0 or +-1 (a few roundings of the
/// sines of 0 and 90 deg, as `rpy = "1.5708 0 0"` or Rx(pi/2) give them,
/// 6e-17) are taken as exact when the rotation is classified; the chain
/// moves by less than 1e-15 m per metre of reach, far inside the 1e-12 m
/// that the cross-checks against pinocchio ask.
const SIGNED_SNAP: f64 = 1e-15;

impl FixedRotation {
    pub(crate) fn of(r: &Matrix3<f64>) -> Self {
        let mut axis = [0usize; 3];
        let mut sign = [0.0; 3];
        for j in 0..3 {
            let col = r.column(j);
            let Some(k) = (0..3).find(|&k| (col[k].abs() - 1.0).abs() <= SIGNED_SNAP) else {
                return Self::General(*r);
            };
            if (0..3).any(|m| m != k && col[m].abs() > SIGNED_SNAP) {
                return Self::General(*r);
            }
            axis[j] = k;
            sign[j] = col[k].signum();
        }
        let is_permutation = axis[0] != axis[1] && axis[1] != axis[2] && axis[0] != axis[2];
        if !is_permutation {
            return Self::General(*r);
        }
        if axis == [0, 1, 2] && sign == [1.0; 3] {
            Self::Identity
        } else {
            Self::Signed { axis, sign }
        }
    }

    /// X v.
    #[inline(always)]
    pub(crate) fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::Identity => *v,
            Self::Signed { axis, sign } => {
                let mut out = Vector3::zeros();
                for j in 0..3 {
                    out[axis[j]] = sign[j] * v[j];
                }
                out
            }
            Self::General(m) => m * v,
        }
    }

    /// X^T v.
    #[inline(always)]
    pub(crate) fn apply_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::Identity => *v,
            Self::Signed { axis, sign } => {
                Vector3::new(sign[0] * v[axis[0]], sign[1] * v[axis[1]], sign[2] * v[axis[2]])
            }
            Self::General(m) => m.tr_mul(v),
        }
    }

    /// r X.
    #[inline(always)]
    pub(crate) fn right_of(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        match self {
            Self::Identity => *r,
            Self::Signed { axis, sign } => Matrix3::from_columns(&[
                r.column(axis[0]) * sign[0],
                r.column(axis[1]) * sign[1],
                r.column(axis[2]) * sign[2],
            ]),
            Self::General(m) => r * m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_rotations_apply_as_matrices() {
        use crate::pose::rotation_from_euler;
        let h = std::f64::consts::FRAC_PI_2;
        let v = Vector3::new(0.3, -1.7, 2.9);
        // Quarter turns as rpy gives them (6e-17 residues), the identity, and a general rotation.
        for rpy in [[h, 0.0, 0.0], [0.0, 0.0, 0.0], [h, std::f64::consts::PI, -h], [0.0, -h, h], [0.3, 0.2, -0.1]] {
            let m = rotation_from_euler(Vector3::from(rpy));
            let x = FixedRotation::of(&m);
            let general = rpy == [0.3, 0.2, -0.1];
            assert_eq!(matches!(x, FixedRotation::General(_)), general, "{rpy:?}");
            // 1e-15: the snapped residues (6e-17) times |v| < 4.
            assert!((x.apply(&v) - m * v).norm() < 1e-15);
            assert!((x.apply_t(&v) - m.tr_mul(&v)).norm() < 1e-15);
            assert!((x.right_of(&m) - m * m).norm() < 1e-15);
        }
        assert_eq!(FixedRotation::of(&Matrix3::identity()), FixedRotation::Identity);
    }
}
