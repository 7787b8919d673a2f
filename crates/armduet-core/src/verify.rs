//! An independent checker of joint trajectories.
//!
//! From the joint vectors alone (and the period, the path and the limits) it
//! recomputes the finite differences of eqs. (3.5)-(3.7), the torques of eq.
//! (3.21), each set point's distance from the path and its orientation error,
//! and lists every violation: set point, joint, bound, value, limit. It shares
//! no state with the planners; the planners call it on their own output.

use std::fmt;

use nalgebra::Vector3;

use crate::dynamics::Payload;
use crate::limits::{Joints, SmoothnessBounds};
use crate::path::differences::{Differences, REST_TAIL};
use crate::path::line::StraightLine;
use crate::pose::rotation_angle_between;
use crate::robot::Arm;

/// Largest distance (m) of an on-line set point from the path.
pub const LINE_TOLERANCE: f64 = 1e-9;
/// Largest orientation error (rad) of an on-line set point.
pub const ORIENTATION_TOLERANCE: f64 = 1e-9;
/// Relative slack on every bound: rounding in a bound computed from degrees.
pub const RELATIVE_SLACK: f64 = 1e-9;
/// Absolute joint-position noise (rad) assumed when differencing: inverse
/// kinematics is exact to ~1e-15 rad; 1e-13 leaves a margin of a hundred.
/// The n-th difference then carries up to 2^n 1e-13 / T^n of noise.
pub const POSITION_NOISE: f64 = 1e-13;

/// Which bound a violation concerns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Bound {
    /// Joint range (rad).
    Range,
    /// VB (rad/s).
    Velocity,
    /// AB (rad/s^2).
    Acceleration,
    /// JB (rad/s^3).
    Jerk,
    /// Torque envelope (N m).
    Torque,
    /// Distance from the path (m).
    Line,
    /// Orientation error (rad).
    Orientation,
    /// Progress along the path went backwards (lambda decreased).
    Progress,
    /// The first or last set point is not at the path's start or end.
    Endpoint,
    /// Linear hand speed (m/s).
    HandSpeed,
    /// Angular hand speed (rad/s).
    HandAngularSpeed,
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Bound::Range => "joint range [rad]",
            Bound::Velocity => "velocity bound VB [rad/s]",
            Bound::Acceleration => "acceleration bound AB [rad/s^2]",
            Bound::Jerk => "jerk bound JB [rad/s^3]",
            Bound::Torque => "torque envelope [N m]",
            Bound::Line => "distance from the line [m]",
            Bound::Orientation => "orientation error [rad]",
            Bound::Progress => "progress along the path [lambda]",
            Bound::Endpoint => "end point [m or rad]",
            Bound::HandSpeed => "hand speed [m/s]",
            Bound::HandAngularSpeed => "hand angular speed [rad/s]",
        })
    }
}

/// One violated bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Set point index k (indices past the last set point are the rest tail).
    pub k: usize,
    /// Zero-based joint, when the bound is per joint.
    pub joint: Option<usize>,
    /// The bound.
    pub bound: Bound,
    /// The value found (signed where the bound is two-sided).
    pub value: f64,
    /// The limit it exceeds (the nearer side for two-sided bounds).
    pub limit: f64,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.joint {
            Some(j) => write!(
                f,
                "k={} joint {}: {} = {:.9e} exceeds {:.9e}",
                self.k,
                j + 1,
                self.bound,
                self.value,
                self.limit
            ),
            None => write!(f, "k={}: {} = {:.9e} exceeds {:.9e}", self.k, self.bound, self.value, self.limit),
        }
    }
}

/// What to check.
#[derive(Debug, Clone, PartialEq)]
pub struct Checks {
    /// Servo period T (s).
    pub period: f64,
    /// VB, AB, JB.
    pub smoothness: SmoothnessBounds,
    /// Check the torque envelope (with this payload) when set.
    pub torque: Option<Payload>,
    /// The path: one or more straight lines, traversed in order.
    pub path: Vec<StraightLine>,
    /// Set points exempt from the path checks (relaxation points), by index.
    pub off_path: Vec<bool>,
    /// Hold the last set point and check the differences that follows (at rest after).
    pub rest_after: bool,
    /// Linear hand speed limit (m/s), if any.
    pub hand_speed: Option<f64>,
    /// Angular hand speed limit (rad/s), if any.
    pub hand_angular_speed: Option<f64>,
}

/// Utilisation of one bound of one joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Usage {
    /// Largest |value| / limit over the trajectory.
    pub peak_ratio: f64,
    /// Set point where the peak occurs.
    pub peak_k: usize,
    /// Set points where the ratio is at least 0.999 (the bound binds).
    pub binding: Vec<usize>,
}

/// The verifier's findings.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Every violation, in set-point order.
    pub violations: Vec<Violation>,
    /// Largest distance of an on-path set point from the path (m).
    pub max_line_deviation: f64,
    /// Largest orientation error of an on-path set point (rad).
    pub max_orientation_error: f64,
    /// Per joint: utilisation of velocity, acceleration, jerk and (if checked) torque.
    pub usage: Vec<[Usage; 4]>,
    /// Path progress of each set point: (segment index, lambda).
    pub progress: Vec<(usize, f64)>,
}

impl Report {
    /// True when nothing is violated.
    pub fn passed(&self) -> bool {
        self.violations.is_empty()
    }
}

fn usage_new() -> Usage {
    Usage { peak_ratio: 0.0, peak_k: 0, binding: Vec::new() }
}

fn record(u: &mut Usage, ratio: f64, k: usize) {
    if ratio > u.peak_ratio {
        u.peak_ratio = ratio;
        u.peak_k = k;
    }
    if ratio >= 0.999 {
        u.binding.push(k);
    }
}

/// Where on the path a hand pose lies: (segment, lambda, distance, orientation error).
fn locate(
    path: &[StraightLine],
    from_segment: usize,
    p: &Vector3<f64>,
    r: &nalgebra::Matrix3<f64>,
) -> (usize, f64, f64, f64) {
    let mut best = (from_segment, 0.0, f64::INFINITY, f64::INFINITY);
    for (s, line) in path.iter().enumerate().skip(from_segment) {
        let (dist, mut lambda) = line.distance(p);
        if line.length() < LINE_TOLERANCE {
            lambda = orientation_lambda(line, r);
        }
        let rot = rotation_angle_between(&line.rotation_at(lambda), r);
        // Prefer the earliest segment that holds the pose: at a corner both do.
        if dist + rot < best.2 + best.3 - 1e-12 {
            best = (s, lambda, dist, rot);
        }
        if dist <= LINE_TOLERANCE && rot <= ORIENTATION_TOLERANCE {
            break;
        }
    }
    best
}

/// For a line that only turns the hand: the lambda whose orientation is nearest `r`.
fn orientation_lambda(line: &StraightLine, r: &nalgebra::Matrix3<f64>) -> f64 {
    let err = |l: f64| rotation_angle_between(&line.rotation_at(l), r);
    let grid = 200;
    let mut best = (0.0, f64::INFINITY);
    for i in 0..=grid {
        let l = i as f64 / grid as f64;
        let e = err(l);
        if e < best.1 {
            best = (l, e);
        }
    }
    // Golden-section refinement around the best grid point.
    let (mut a, mut b) = ((best.0 - 1.0 / grid as f64).max(0.0), (best.0 + 1.0 / grid as f64).min(1.0));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if err(c) < err(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// Checks a joint trajectory `qs` (one joint vector per servo instant, k = 0, 1, ...).
pub fn verify<A: Arm + ?Sized>(arm: &A, qs: &[Joints], checks: &Checks) -> Report {
    let t = checks.period;
    let mut violations = Vec::new();
    let mut usage: Vec<[Usage; 4]> = (0..6).map(|_| std::array::from_fn(|_| usage_new())).collect();
    let ranges = arm.joint_ranges();
    for (k, q) in qs.iter().enumerate() {
        for i in 0..6 {
            if !q[i].is_finite() || !ranges.contains_joint(i, q[i]) {
                let limit = if q[i] < ranges.min[i] { ranges.min[i] } else { ranges.max[i] };
                violations.push(Violation { k, joint: Some(i), bound: Bound::Range, value: q[i], limit });
            }
        }
    }
    let extra = if checks.rest_after { REST_TAIL } else { 0 };
    let diffs = Differences::of_sequence(qs, t, extra);
    let noise = |order: i32| 2f64.powi(order) * POSITION_NOISE / t.powi(order);
    let b = &checks.smoothness;
    for (k, d) in diffs.iter().enumerate() {
        for i in 0..6 {
            for (slot, bound, value, limit, order) in [
                (0, Bound::Velocity, d.velocity[i], b.velocity[i], 1),
                (1, Bound::Acceleration, d.acceleration[i], b.acceleration[i], 2),
                (2, Bound::Jerk, d.jerk[i], b.jerk[i], 3),
            ] {
                record(&mut usage[i][slot], value.abs() / limit, k);
                if !(value.abs() <= limit * (1.0 + RELATIVE_SLACK) + noise(order)) {
                    violations.push(Violation { k, joint: Some(i), bound, value, limit: limit.copysign(value) });
                }
            }
        }
        if let Some(payload) = &checks.torque {
            let q = &qs[k.min(qs.len() - 1)];
            let tau = arm.inverse_dynamics(q, &d.velocity, &d.acceleration, payload);
            let (lo, hi) = arm.torque_limits(q, &d.velocity);
            for i in 0..6 {
                let span = hi[i].abs().max(lo[i].abs()).max(1e-300);
                let ratio = if tau[i] >= 0.0 { tau[i] / hi[i].max(1e-300) } else { tau[i] / lo[i].min(-1e-300) };
                record(&mut usage[i][3], ratio.max(0.0), k);
                let slack = RELATIVE_SLACK * span + 1e-9;
                if !(tau[i] <= hi[i] + slack && tau[i] >= lo[i] - slack) {
                    let limit = if tau[i] > hi[i] { hi[i] } else { lo[i] };
                    violations.push(Violation { k, joint: Some(i), bound: Bound::Torque, value: tau[i], limit });
                }
            }
        }
    }
    // Path, progress, end points and hand speeds.
    let mut progress = Vec::with_capacity(qs.len());
    let mut max_dev = 0.0f64;
    let mut max_rot = 0.0f64;
    let mut segment = 0;
    let mut last: Option<(usize, f64)> = None;
    let mut previous_position: Option<Vector3<f64>> = None;
    let mut previous_rotation: Option<nalgebra::Matrix3<f64>> = None;
    for (k, q) in qs.iter().enumerate() {
        let pose = arm.fk(q);
        if let (Some(p_prev), Some(r_prev)) = (previous_position, previous_rotation) {
            if let Some(limit) = checks.hand_speed {
                let v = (pose.position - p_prev).norm() / t;
                if v > limit * (1.0 + RELATIVE_SLACK) + 2.0 * LINE_TOLERANCE / t {
                    violations.push(Violation { k, joint: None, bound: Bound::HandSpeed, value: v, limit });
                }
            }
            if let Some(limit) = checks.hand_angular_speed {
                let w = rotation_angle_between(&r_prev, &pose.rotation) / t;
                if w > limit * (1.0 + RELATIVE_SLACK) + 2.0 * ORIENTATION_TOLERANCE / t {
                    violations.push(Violation { k, joint: None, bound: Bound::HandAngularSpeed, value: w, limit });
                }
            }
        }
        previous_position = Some(pose.position);
        previous_rotation = Some(pose.rotation);
        if checks.path.is_empty() {
            continue;
        }
        let exempt = checks.off_path.get(k).copied().unwrap_or(false);
        let (s, lambda, dist, rot) = locate(&checks.path, segment, &pose.position, &pose.rotation);
        progress.push((s, lambda));
        if exempt {
            continue;
        }
        max_dev = max_dev.max(dist);
        max_rot = max_rot.max(rot);
        if dist > LINE_TOLERANCE {
            violations.push(Violation { k, joint: None, bound: Bound::Line, value: dist, limit: LINE_TOLERANCE });
        }
        if rot > ORIENTATION_TOLERANCE {
            violations.push(Violation {
                k,
                joint: None,
                bound: Bound::Orientation,
                value: rot,
                limit: ORIENTATION_TOLERANCE,
            });
        }
        if let Some((ls, ll)) = last {
            // Progress may not go back: by more than the position noise along the line.
            let back = if s == ls { ll - lambda } else { 0.0 };
            let tol = LINE_TOLERANCE / checks.path[s].length().max(LINE_TOLERANCE);
            if s < ls || back > tol {
                violations.push(Violation { k, joint: None, bound: Bound::Progress, value: lambda, limit: ll });
            }
        }
        segment = s;
        last = Some((s, lambda));
    }
    if let (Some(first), Some(lastq), Some(start), Some(end)) =
        (qs.first(), qs.last(), checks.path.first(), checks.path.last())
    {
        for (k, q, line_pose) in [(0, first, start.pose_at(0.0)), (qs.len() - 1, lastq, end.pose_at(1.0))] {
            if checks.off_path.get(k).copied().unwrap_or(false) {
                continue;
            }
            let pose = arm.fk(q);
            let dp = (pose.position - line_pose.position).norm();
            let dr = rotation_angle_between(&pose.rotation, &line_pose.rotation);
            if dp > LINE_TOLERANCE {
                violations.push(Violation { k, joint: None, bound: Bound::Endpoint, value: dp, limit: LINE_TOLERANCE });
            }
            if dr > ORIENTATION_TOLERANCE {
                violations.push(Violation {
                    k,
                    joint: None,
                    bound: Bound::Endpoint,
                    value: dr,
                    limit: ORIENTATION_TOLERANCE,
                });
            }
        }
    }
    violations.sort_by_key(|v| (v.k, v.joint, v.bound));
    Report { violations, max_line_deviation: max_dev, max_orientation_error: max_rot, usage, progress }
}
