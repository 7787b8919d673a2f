//! Tracking error of an executed motion against its plan: the hand's
//! position and orientation distance at each servo instant, as
//! [`super::run_closed_loop`] records it and the Python layer reports its
//! MuJoCo runs.

use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::pose::rotation_error;
use crate::robot::Arm;

/// Hand position error (m) and orientation error (rad: the angle of the
/// rotation between the two hand frames) of the joint vector `q` against the
/// planned `q_ref`, both by the arm's forward kinematics.
pub fn tracking_error<A: Arm + ?Sized>(arm: &A, q: &Joints, q_ref: &Joints) -> (f64, f64) {
    let pose = arm.fk(q);
    let nominal = arm.fk(q_ref);
    ((pose.position - nominal.position).norm(), rotation_error(&nominal.rotation, &pose.rotation).norm())
}

/// [`tracking_error`] at every instant: (position errors in m, orientation
/// errors in rad), one per row of `q` and `q_ref`.
///
/// # Errors
/// [`Error::InvalidParameter`] when `q` and `q_ref` have different lengths.
pub fn tracking_errors<A: Arm + ?Sized>(arm: &A, q: &[Joints], q_ref: &[Joints]) -> Result<(Vec<f64>, Vec<f64>)> {
    if q.len() != q_ref.len() {
        return Err(Error::InvalidParameter {
            name: "q_ref".into(),
            detail: format!("has {} rows, q has {}; one planned joint vector per executed one", q_ref.len(), q.len()),
        });
    }
    Ok(q.iter().zip(q_ref).map(|(a, b)| tracking_error(arm, a, b)).unzip())
}
