//! Bounded work before work starts: the periods a segment needs at least,
//! from its joints' net motion and the bounds, against the caps of
//! [`PlanOptions::max_periods`] and the working memory.

use crate::limits::Joints;
use crate::robot::Arm;

use super::*;

/// The most working memory one plan may use (bytes): 8 GiB, a third of a
/// 24 GiB machine. With [`BYTES_PER_PERIOD`] it caps the periods of a segment
/// beside [`PlanOptions::max_periods`].
pub const MAX_WORKING_BYTES: usize = 8 << 30;

/// An upper estimate of the planners' working memory per period (bytes),
/// measured by `benches/plan.rs` (about 2-3 kB for "optimal", torque bounds off).
pub const BYTES_PER_PERIOD: usize = 4096;

/// The most periods a segment may take: `max_periods`, and no more than
/// [`MAX_WORKING_BYTES`] of working memory.
pub(super) fn period_cap(options: &PlanOptions) -> usize {
    options.max_periods.clamp(1, MAX_WORKING_BYTES / BYTES_PER_PERIOD)
}

/// A lower bound on a segment's number of periods, and what sets it.
#[derive(Debug, Clone)]
pub(super) struct LeastPeriods {
    pub(super) periods: f64,
    pub(super) reason: String,
}

/// A lower bound on the periods of one segment from rest to rest. For a
/// joint that moves by D (net, along the branch), K periods with
/// |first difference| <= VB T cover at most K VB T; with |second difference|
/// <= AB T^2 the velocity grows and shrinks by AB T^2 a step, so at most
/// AB T^2 (K + 1)^2 / 4; with |third difference| <= JB T^3 the continuous
/// bound J tau^3 / 32 (four jerk phases of tau / 4) taken with a factor 2 to
/// spare for the discrete sequence. The hand's path length and turning angle
/// give the same for the hand speed limits. Used to refuse impossible work
/// before it starts; a refusal never depends on the planner itself.
pub(super) fn periods_lower_bound<A: Arm + ?Sized>(
    arm: &A,
    line: &StraightLine,
    q_start: &Joints,
    scan: &Scan,
    options: &PlanOptions,
) -> LeastPeriods {
    let t = options.period;
    let b = &options.limits.smoothness;
    let mut best = LeastPeriods { periods: 0.0, reason: "no motion".into() };
    let mut consider = |periods: f64, reason: &dyn Fn() -> String| {
        // NaN or infinity counts as unbounded.
        let periods = if periods.is_nan() { f64::INFINITY } else { periods };
        if periods > best.periods {
            best = LeastPeriods { periods, reason: reason() };
        }
    };
    for i in 0..6 {
        let d = (scan.q_end[i] - q_start[i]).abs();
        if d == 0.0 {
            continue;
        }
        consider(d / (b.velocity[i] * t), &|| {
            format!("joint {} moves {d:.4} rad within VB = {:.4e} rad/s", i + 1, b.velocity[i])
        });
        consider(2.0 * (d / (b.acceleration[i] * t * t)).sqrt() - 1.0, &|| {
            format!("joint {} moves {d:.4} rad within AB = {:.4e} rad/s^2", i + 1, b.acceleration[i])
        });
        consider((16.0 * d / (b.jerk[i] * t * t * t)).cbrt() - 2.0, &|| {
            format!("joint {} moves {d:.4} rad within JB = {:.4e} rad/s^3", i + 1, b.jerk[i])
        });
    }
    if let Some(v) = options.limits.hand_speed {
        let len = line.length();
        consider(len / (v * t), &|| format!("the hand travels {len:.4} m within {v:.4e} m/s"));
    }
    if let Some(w) = options.limits.hand_angular_speed {
        let a = arm.fk(q_start).rotation;
        let angle = crate::pose::rotation_angle_between(&a, &line.rotation_at(1.0));
        consider(angle / (w * t), &|| format!("the hand turns {angle:.4} rad within {w:.4e} rad/s"));
    }
    best
}
