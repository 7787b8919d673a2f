//! The one-step feasibility test shared by the search passes: given the
//! recent joint history, is a candidate next set point within every bound?

use crate::dynamics::Payload;
use crate::limits::{Joints, SmoothnessBounds};
use crate::plan::differences::Differences;
use crate::plan::line::{BranchIk, StraightLine};
use crate::robot::{Arm, Configuration};

/// Limits a planned trajectory must respect.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanLimits {
    /// VB, AB, JB of eqs. (3.9)-(3.11).
    pub smoothness: SmoothnessBounds,
    /// Apply the torque envelope of eq. (3.23) (the thesis ran without it).
    pub torque: bool,
    /// The payload held by the hand (used by the torque bounds).
    pub payload: Payload,
    /// Linear hand speed limit (m/s).
    pub hand_speed: Option<f64>,
    /// Angular hand speed limit (rad/s).
    pub hand_angular_speed: Option<f64>,
}

impl PlanLimits {
    /// Table 6.2 bounds, torque bounds off: the thesis's own setting.
    pub fn thesis() -> Self {
        Self {
            smoothness: SmoothnessBounds::table_6_2(),
            torque: false,
            payload: Payload::none(),
            hand_speed: None,
            hand_angular_speed: None,
        }
    }
}

/// Joint history, newest first: q(k-1), q(k-2), q(k-3).
pub(crate) type History = [Joints; 3];

/// History of an arm at rest at `q`.
pub(crate) fn at_rest(q: Joints) -> History {
    [q; 3]
}

/// Pushes a new joint vector into a history.
pub(crate) fn push(h: &History, q: Joints) -> History {
    [q, h[0], h[1]]
}

/// How the search passes decide their bisection steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Certify {
    /// Exact IK at every step.
    Off,
    /// Certified decisions where the enclosure decides (`thesis/certified.rs`).
    On,
    /// Certified decisions, each also checked against the exact IK (tests).
    Audit,
}

/// Counts of the search passes' oracle work.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct SearchStats {
    /// Exact IK calls (`q_at`) in the bisections and their final points.
    pub(crate) exact_ik: u64,
    /// Steps decided by the certified enclosure.
    pub(crate) certified: u64,
    /// Search points whose bound did not close (all steps exact).
    pub(crate) uncertified_points: u64,
    /// Audit: certified decisions the exact IK contradicted.
    pub(crate) mismatches: u64,
    /// Search points redone exactly because the final check failed.
    pub(crate) redone: u64,
}

/// The feasibility oracle of FW6/FW7.
#[derive(Debug)]
pub(crate) struct Oracle<'a, A: Arm + ?Sized> {
    pub(crate) arm: &'a A,
    pub(crate) ik: BranchIk<'a, A>,
    pub(crate) line: &'a StraightLine,
    pub(crate) period: f64,
    pub(crate) limits: &'a PlanLimits,
    pub(crate) certify: Certify,
    pub(crate) stats: std::cell::Cell<SearchStats>,
}

impl<'a, A: Arm + ?Sized> Oracle<'a, A> {
    pub(crate) fn new(
        arm: &'a A,
        line: &'a StraightLine,
        config: Configuration,
        period: f64,
        limits: &'a PlanLimits,
    ) -> Self {
        Self {
            arm,
            ik: BranchIk { arm, line, config },
            line,
            period,
            limits,
            certify: Certify::On,
            stats: Default::default(),
        }
    }

    /// Adds to the counts.
    pub(crate) fn count(&self, f: impl FnOnce(&mut SearchStats)) {
        let mut s = self.stats.get();
        f(&mut s);
        self.stats.set(s);
    }

    /// Whether q (after `history`) meets every bound: the differences of eqs.
    /// (3.5)-(3.7) against VB/AB/JB, the joint ranges, the torques of eq.
    /// (3.21) against the envelope, and the hand speed limits.
    pub(crate) fn feasible(&self, q: &Joints, history: &History) -> bool {
        let d = Differences::from_history(q, &history[0], &history[1], &history[2], self.period);
        self.differences_feasible(q, &d) && self.hand_speed_ok(q, &history[0])
    }

    pub(crate) fn differences_feasible(&self, q: &Joints, d: &Differences) -> bool {
        let b = &self.limits.smoothness;
        for i in 0..6 {
            if !(d.velocity[i].abs() <= b.velocity[i]
                && d.acceleration[i].abs() <= b.acceleration[i]
                && d.jerk[i].abs() <= b.jerk[i])
            {
                return false;
            }
        }
        let ranges = self.arm.joint_ranges();
        if (0..6).any(|i| q[i] < ranges.min[i] || q[i] > ranges.max[i]) {
            return false;
        }
        if self.limits.torque {
            let tau = self.arm.inverse_dynamics(q, &d.velocity, &d.acceleration, &self.limits.payload);
            let (lo, hi) = self.arm.torque_limits(q, &d.velocity);
            if (0..6).any(|i| !(tau[i] >= lo[i] && tau[i] <= hi[i])) {
                return false;
            }
        }
        true
    }

    fn hand_speed_ok(&self, q: &Joints, previous: &Joints) -> bool {
        if self.limits.hand_speed.is_none() && self.limits.hand_angular_speed.is_none() {
            return true;
        }
        let a = self.arm.fk(q);
        let b = self.arm.fk(previous);
        let t = self.period;
        self.limits.hand_speed.is_none_or(|v| (a.position - b.position).norm() / t <= v)
            && self
                .limits
                .hand_angular_speed
                .is_none_or(|w| crate::pose::rotation_angle_between(&a.rotation, &b.rotation) / t <= w)
    }

    /// The bounds q (after `history`) violates, as "joint i bound = value > limit" phrases.
    pub(crate) fn violations(&self, q: &Joints, history: &History) -> Vec<String> {
        let d = Differences::from_history(q, &history[0], &history[1], &history[2], self.period);
        let b = &self.limits.smoothness;
        let mut out = Vec::new();
        for i in 0..6 {
            for (name, value, limit, unit) in [
                ("velocity", d.velocity[i], b.velocity[i], "rad/s"),
                ("acceleration", d.acceleration[i], b.acceleration[i], "rad/s^2"),
                ("jerk", d.jerk[i], b.jerk[i], "rad/s^3"),
            ] {
                if value.abs() > limit {
                    out.push(format!(
                        "joint {} {name} {value:.4} {unit} beyond +-{limit:.4} by {:.3e}",
                        i + 1,
                        value.abs() - limit
                    ));
                }
            }
        }
        if self.limits.torque {
            let tau = self.arm.inverse_dynamics(q, &d.velocity, &d.acceleration, &self.limits.payload);
            let (lo, hi) = self.arm.torque_limits(q, &d.velocity);
            for i in 0..6 {
                if tau[i] > hi[i] || tau[i] < lo[i] {
                    out.push(format!("joint {} torque {:.3} N m outside [{:.3}, {:.3}]", i + 1, tau[i], lo[i], hi[i]));
                }
            }
        }
        out
    }
}
