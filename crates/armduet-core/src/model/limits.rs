//! Joint ranges and the torque envelope tau_min(q, qdot) <= tau <= tau_max(q, qdot) of eq. (3.23).

use nalgebra::Vector6;

use crate::error::{ensure_finite, Error, Quantity, Result};
use crate::tolerance::JOINT_RANGE_SLACK;

/// Six joint values (rad, rad/s, ... by context).
pub type Joints = Vector6<f64>;

/// Closed joint ranges [min_i, max_i] (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRanges {
    /// Lower limits (rad).
    pub min: Joints,
    /// Upper limits (rad).
    pub max: Joints,
}

impl JointRanges {
    /// Ranges from degrees, checked for min < max and finiteness.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the joint whose lower limit is not below its upper.
    pub fn from_degrees(min_deg: [f64; 6], max_deg: [f64; 6]) -> Result<Self> {
        let r = Self {
            min: Joints::from_iterator(min_deg.iter().map(|d| d.to_radians())),
            max: Joints::from_iterator(max_deg.iter().map(|d| d.to_radians())),
        };
        r.validate()?;
        Ok(r)
    }

    /// Checks finiteness and min < max for every joint.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::InvalidParameter`] naming the joint.
    pub fn validate(&self) -> Result<()> {
        ensure_finite("joint_ranges.min", self.min.as_slice())?;
        ensure_finite("joint_ranges.max", self.max.as_slice())?;
        for i in 0..6 {
            if self.min[i] >= self.max[i] {
                return Err(Error::InvalidParameter {
                    name: format!("joint_ranges[{}]", i + 1),
                    detail: format!(
                        "lower limit {:.6} rad is not below upper limit {:.6} rad",
                        self.min[i], self.max[i]
                    ),
                });
            }
        }
        Ok(())
    }

    /// Whether joint `i` at `value` (rad) lies in its range (with 1e-12 rad slack).
    pub fn contains_joint(&self, i: usize, value: f64) -> bool {
        value >= self.min[i] - JOINT_RANGE_SLACK && value <= self.max[i] + JOINT_RANGE_SLACK
    }

    /// Checks that every joint of `q` is finite and within range.
    ///
    /// # Errors
    /// [`Error::NonFinite`], or [`Error::JointOutOfRange`] for the first joint outside.
    pub fn check(&self, q: &Joints) -> Result<()> {
        ensure_finite("q", q.as_slice())?;
        for i in 0..6 {
            if !self.contains_joint(i, q[i]) {
                return Err(Error::JointOutOfRange {
                    joint: i,
                    quantity: Quantity::Position,
                    value: q[i],
                    min: self.min[i],
                    max: self.max[i],
                });
            }
        }
        Ok(())
    }

    /// Every value `value + 2 pi n` of joint `i` that lies in range, ascending.
    pub fn representatives(&self, i: usize, value: f64) -> impl Iterator<Item = f64> + '_ {
        let tau = std::f64::consts::TAU;
        let lo = ((self.min[i] - JOINT_RANGE_SLACK - value) / tau).ceil() as i64;
        let hi = ((self.max[i] + JOINT_RANGE_SLACK - value) / tau).floor() as i64;
        (lo..=hi).map(move |n| {
            let v = value + n as f64 * tau;
            // Land exactly on the limit when the slack admitted a value just past it.
            v.clamp(self.min[i], self.max[i])
        })
    }
}

/// A DC-drive torque envelope per joint, on the joint side of the gears.
///
/// The motor is limited by its amplifier current (the peak torque tau_I) and
/// by its supply voltage, which back-EMF uses up as speed grows: driving
/// torque in the direction of motion falls along the line
/// tau_0 (1 - |qdot| / qdot_0), where tau_0 is the stall torque and qdot_0 the
/// no-load speed. Braking torque is helped, not hindered, by back-EMF and is
/// limited by the current alone. So, for each joint,
///
/// ```text
/// tau_max(qdot) = min(tau_I, tau_0 (1 - qdot / qdot_0))
/// tau_min(qdot) = -min(tau_I, tau_0 (1 + qdot / qdot_0))
/// ```
///
/// Past the no-load speed in one direction, the torque in that direction is
/// negative: the drive can only brake. The envelope does not depend on q for
/// this model; eq. (3.23) allows it to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueEnvelope {
    /// Current-limited peak torque tau_I (N m, joint side).
    pub peak: Joints,
    /// Stall torque tau_0 of the voltage line (N m, joint side); tau_0 >= tau_I.
    pub stall: Joints,
    /// No-load speed qdot_0 at the joint, where the voltage line reaches zero (rad/s).
    pub no_load_speed: Joints,
}

impl TorqueEnvelope {
    /// Checks positivity, finiteness and stall >= peak.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the joint and the value.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("torque_envelope.peak", &self.peak),
            ("torque_envelope.stall", &self.stall),
            ("torque_envelope.no_load_speed", &self.no_load_speed),
        ] {
            ensure_finite(name, v.as_slice())?;
            if let Some(i) = v.iter().position(|x| *x <= 0.0) {
                return Err(Error::InvalidParameter {
                    name: format!("{name}[{}]", i + 1),
                    detail: format!("must be positive, got {}", v[i]),
                });
            }
        }
        if let Some(i) = (0..6).find(|&i| self.stall[i] < self.peak[i]) {
            return Err(Error::InvalidParameter {
                name: format!("torque_envelope.stall[{}]", i + 1),
                detail: format!(
                    "stall torque {} N m is below the peak torque {} N m; the current limit would never bind",
                    self.stall[i], self.peak[i]
                ),
            });
        }
        Ok(())
    }

    /// (tau_min, tau_max) at joint velocity `qd` (rad/s), eq. (3.23).
    pub fn limits(&self, qd: &Joints) -> (Joints, Joints) {
        let mut lo = Joints::zeros();
        let mut hi = Joints::zeros();
        for i in 0..6 {
            let ratio = qd[i] / self.no_load_speed[i];
            hi[i] = self.peak[i].min(self.stall[i] * (1.0 - ratio));
            lo[i] = -self.peak[i].min(self.stall[i] * (1.0 + ratio));
        }
        (lo, hi)
    }
}

/// The smoothness bounds of eqs. (3.9)-(3.11): |qdot_i| <= VB_i,
/// |qddot_i| <= AB_i, |jerk_i| <= JB_i, applied to the finite differences of
/// eqs. (3.5)-(3.7). Units rad/s, rad/s^2, rad/s^3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothnessBounds {
    /// VB, eq. (3.9) (rad/s).
    pub velocity: Joints,
    /// AB, eq. (3.10) (rad/s^2).
    pub acceleration: Joints,
    /// JB, eq. (3.11) (rad/s^3).
    pub jerk: Joints,
}

impl SmoothnessBounds {
    /// Table 6.2 of the thesis: VB = (100, 95, 100, 150, 130, 110) deg/s,
    /// AB = (45, 40, 75, 70, 90, 80) deg/s^2, JB = (700, 500, 2100, 4000, 2100,
    /// 8100) deg/s^3. The velocity and acceleration bounds come from Lin, Chang
    /// and Luh (1983); the jerk bounds were chosen by the thesis's author.
    pub fn table_6_2() -> Self {
        let deg = |v: [f64; 6]| Joints::from_iterator(v.iter().map(|d| d.to_radians()));
        Self {
            velocity: deg([100.0, 95.0, 100.0, 150.0, 130.0, 110.0]),
            acceleration: deg([45.0, 40.0, 75.0, 70.0, 90.0, 80.0]),
            jerk: deg([700.0, 500.0, 2100.0, 4000.0, 2100.0, 8100.0]),
        }
    }

    /// Every bound scaled by `factor` (velocity by factor, acceleration by
    /// factor^2, jerk by factor^3: the same motion played `factor` times faster).
    pub fn time_scaled(&self, factor: f64) -> Self {
        Self {
            velocity: self.velocity * factor,
            acceleration: self.acceleration * factor.powi(2),
            jerk: self.jerk * factor.powi(3),
        }
    }

    /// Checks every bound is finite and positive.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the bound and joint, e.g. `jerk[3]`.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [("velocity", &self.velocity), ("acceleration", &self.acceleration), ("jerk", &self.jerk)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite() || *x <= 0.0) {
                return Err(Error::InvalidParameter {
                    name: format!("{name}[{}]", i + 1),
                    detail: format!("bound must be finite and positive, got {}", v[i]),
                });
            }
        }
        Ok(())
    }

    /// The bound of a quantity (velocity, acceleration or jerk).
    pub fn of(&self, quantity: Quantity) -> Option<&Joints> {
        match quantity {
            Quantity::Velocity => Some(&self.velocity),
            Quantity::Acceleration => Some(&self.acceleration),
            Quantity::Jerk => Some(&self.jerk),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn representatives_cover_a_wide_range() {
        let r = JointRanges::from_degrees([-10.0; 6], [10.0, 10.0, 10.0, 10.0, 10.0, 400.0]).unwrap();
        let v: Vec<f64> = r.representatives(5, 0.1).collect();
        assert_eq!(v.len(), 2);
        assert!((v[1] - v[0] - std::f64::consts::TAU).abs() < 1e-15);
        assert_eq!(r.representatives(0, 1.0).count(), 0);
    }

    #[test]
    fn envelope_is_four_quadrant() {
        let e = TorqueEnvelope {
            peak: Joints::repeat(10.0),
            stall: Joints::repeat(20.0),
            no_load_speed: Joints::repeat(2.0),
        };
        e.validate().unwrap();
        let (lo, hi) = e.limits(&Joints::repeat(1.5));
        // Driving forward at 1.5 of 2 rad/s leaves 20 (1 - 0.75) = 5 N m.
        assert!((hi[0] - 5.0).abs() < 1e-12);
        // Braking is current-limited.
        assert!((lo[0] + 10.0).abs() < 1e-12);
        let (lo, hi) = e.limits(&Joints::repeat(3.0));
        assert!(hi[0] < 0.0 && lo[0] == -10.0);
    }

    #[test]
    fn bad_ranges_are_named() {
        let err = JointRanges::from_degrees([0.0; 6], [1.0, 1.0, -1.0, 1.0, 1.0, 1.0]).unwrap_err();
        assert!(err.to_string().contains("joint_ranges[3]"), "{err}");
    }
}
