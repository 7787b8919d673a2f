//! The via-point counts of Section 4.2 (eqs. 4.18-4.25): how many via points keep a detour within an allowable deviation, and the corner angles.

use super::{check_length, LENGTH_MERGE, MAX_VIA_POINTS};
use crate::error::{Error, Result};
use nalgebra::Vector3;

/// arccos(R / (R + d)), written to keep its accuracy for d << R.
pub(super) fn half_step_angle(radius: f64, deviation: f64) -> f64 {
    (deviation * (2.0 * radius + deviation)).sqrt().atan2(radius)
}

/// Via points for Measure (1), eq. (4.20):
/// c = max(1, ceil((phi / 2) / arccos(R / (R + d1)))).
///
/// # Errors
/// [`Error::InvalidParameter`] for phi outside [0, 2 pi), a radius sum or
/// deviation that is not positive, or more than [`MAX_VIA_POINTS`].
pub fn via_count_curve_deviation(phi: f64, radius_sum: f64, allowable: f64) -> Result<usize> {
    via_count(phi, radius_sum, allowable, "phi")
}

/// Via points for Measure (2), eq. (4.25):
/// c = max(1, ceil((phi' / 2) / arccos(R / (R + d2)))), phi' from eq. (4.23).
///
/// # Errors
/// As [`via_count_curve_deviation`].
pub fn via_count_path_deviation(phi_prime: f64, radius_sum: f64, allowable: f64) -> Result<usize> {
    via_count(phi_prime, radius_sum, allowable, "phi_prime")
}

pub(super) fn via_count(phi: f64, radius_sum: f64, allowable: f64, name: &'static str) -> Result<usize> {
    check_angle(name, phi)?;
    check_length("radius_sum", radius_sum, true, "m")?;
    check_length("allowable", allowable, true, "m")?;
    let ratio = (phi / 2.0) / half_step_angle(radius_sum, allowable);
    if ratio > MAX_VIA_POINTS as f64 {
        return Err(Error::InvalidParameter {
            name: "allowable".into(),
            detail: format!(
                "{allowable:e} m on a radius sum of {radius_sum} m over {phi:.6} rad needs {ratio:.3e} via points; at most {MAX_VIA_POINTS} are supported"
            ),
        });
    }
    Ok((ratio.ceil() as usize).max(1))
}

pub(super) fn check_angle(name: &'static str, phi: f64) -> Result<()> {
    if !phi.is_finite() {
        return Err(Error::NonFinite { name, index: 0, value: phi });
    }
    if !(0.0..std::f64::consts::TAU).contains(&phi) {
        return Err(Error::InvalidParameter { name: name.into(), detail: format!("{phi} rad is outside [0, 2 pi)") });
    }
    Ok(())
}

/// The corner angle delta of Measure (2), eq. (4.22):
/// arccos((R - d2) / R) (pi for d2 >= 2 R).
///
/// # Errors
/// [`Error::InvalidParameter`] for a radius sum or deviation that is not positive.
pub fn corner_angle(radius_sum: f64, allowable: f64) -> Result<f64> {
    check_length("radius_sum", radius_sum, true, "m")?;
    check_length("allowable", allowable, true, "m")?;
    Ok(corner(radius_sum, allowable))
}

pub(super) fn corner(radius: f64, d: f64) -> f64 {
    if d >= 2.0 * radius {
        std::f64::consts::PI
    } else {
        (d * (2.0 * radius - d)).sqrt().atan2(radius - d)
    }
}

pub(super) fn push_distinct(points: &mut Vec<Vector3<f64>>, p: Vector3<f64>) {
    if points.last().is_none_or(|q| (p - q).norm() > LENGTH_MERGE) {
        points.push(p);
    }
}
