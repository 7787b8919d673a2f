//! A mover's trajectory as the resolver reads it: its world-frame hand
//! track with the chord deviation the swept checks add, and the same
//! trajectory with a rest inserted at a set point (a wait), re-verified.

use nalgebra::Vector3;

use crate::collide::chord_deviation_of_accelerations;
use crate::error::Result;
use crate::limits::Joints;
use crate::plan::{self, Phase, PlanOptions, Trajectory};
use crate::prelude::{Arm, Pose};
use crate::verify;

/// World-frame centres, traveled lengths and chord deviation of a
/// trajectory, and its joint samples (for a whole-arm occupancy).
#[derive(Debug, Clone)]
pub(crate) struct Sampled {
    pub(crate) centres: Vec<Vector3<f64>>,
    pub(crate) lengths: Vec<f64>,
    pub(crate) deviation: f64,
    pub(crate) q: Vec<Joints>,
    pub(crate) qd: Vec<Joints>,
    pub(crate) qdd: Vec<Joints>,
    pub(crate) jerk: Vec<Joints>,
}

pub(crate) fn sampled(base: &Pose, traj: &Trajectory) -> Result<Sampled> {
    let centres: Vec<Vector3<f64>> = traj.position.iter().map(|p| base.rotation * p + base.position).collect();
    let t = traj.period;
    // The chord bound from the sampled hand accelerations and the largest
    // finite-difference jerk between them (rotation keeps norms).
    let deviation = chord_deviation_of_accelerations(t, &traj.acceleration)?;
    Ok(Sampled {
        centres,
        lengths: traj.length.clone(),
        deviation,
        q: traj.q.clone(),
        qd: traj.qd.clone(),
        qdd: traj.qdd.clone(),
        jerk: traj.jerk.clone(),
    })
}

/// `s` with `n` copies of sample `at` inserted after it.
pub(crate) fn with_rest<T: Clone>(v: &[T], at: usize, n: usize) -> Vec<T> {
    let mut out = Vec::with_capacity(v.len() + n);
    out.extend_from_slice(&v[..=at]);
    out.extend(std::iter::repeat_n(v[at].clone(), n));
    out.extend_from_slice(&v[at + 1..]);
    out
}

/// The trajectory with `n` rest set points inserted after set point `at`
/// (which must be at rest), re-verified.
pub(crate) fn insert_rest<A: Arm + ?Sized>(
    arm: &A,
    traj: &Trajectory,
    options: &PlanOptions,
    at: usize,
    n: usize,
) -> Trajectory {
    if n == 0 {
        return traj.clone();
    }
    let mut out = traj.clone();
    out.q = with_rest(&traj.q, at, n);
    out.qd = with_rest(&traj.qd, at, n);
    out.qdd = with_rest(&traj.qdd, at, n);
    out.jerk = with_rest(&traj.jerk, at, n);
    out.tau = with_rest(&traj.tau, at, n);
    out.lambda = with_rest(&traj.lambda, at, n);
    out.segment = with_rest(&traj.segment, at, n);
    out.length = with_rest(&traj.length, at, n);
    out.position = with_rest(&traj.position, at, n);
    out.euler = with_rest(&traj.euler, at, n);
    out.velocity = with_rest(&traj.velocity, at, n);
    out.omega = with_rest(&traj.omega, at, n);
    out.acceleration = with_rest(&traj.acceleration, at, n);
    out.omega_dot = with_rest(&traj.omega_dot, at, n);
    let mut phase = with_rest(&traj.phase, at, n);
    for p in &mut phase[at + 1..=at + n] {
        *p = Phase::Dwell;
    }
    out.phase = phase;
    let s = &mut out.summary;
    s.set_points = out.q.len();
    s.duration = (out.q.len() - 1) as f64 * out.period;
    s.break_points = s.break_points.iter().map(|&k| if k > at { k + n } else { k }).collect();
    let off_path: Vec<bool> = out.phase.iter().map(|p| *p == Phase::Relaxation).collect();
    let checks = plan::checks_for(options, &out.segments, off_path);
    s.verification = verify::verify(arm, &out.q, &checks);
    out
}
