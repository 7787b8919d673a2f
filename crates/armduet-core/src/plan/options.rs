//! What a plan is asked for: the method, the start branch, the period, the
//! bounds and the tuning ([`PlanOptions`]), checked before any work.

use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::robot::Configuration;

use super::*;

/// The shortest servo period accepted (s).
pub const MIN_PERIOD: f64 = 1e-4;

/// Which planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Chapter 3 as written.
    Thesis,
    /// The fewest servo periods (the default).
    #[default]
    Optimal,
}

/// How the arm configuration at the start is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Start {
    /// An in-range branch that stays in range along the whole line,
    /// preferring the fastest (by a lower estimate of its duration).
    #[default]
    Auto,
    /// The branch with these flags.
    Flags(Configuration),
    /// This joint vector (rad), which must reach the start pose.
    Joints(Joints),
}

/// Everything a plan needs besides the arm and the path.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// Servo period T (s), > 0.
    pub period: f64,
    /// Bounds.
    pub limits: PlanLimits,
    /// Planner.
    pub method: Method,
    /// Chapter 3 tunables (method Thesis).
    pub tuning: Tuning,
    /// Relaxation after the final search point (method Thesis).
    pub relaxation: Relaxation,
    /// Start configuration.
    pub start: Start,
    /// Give up beyond this many periods per segment.
    pub max_periods: usize,
}

impl PlanOptions {
    /// The thesis's setting: Table 6.2 bounds, torque off, at period `period`.
    pub fn thesis(period: f64, method: Method) -> Self {
        Self {
            period,
            limits: PlanLimits::thesis(),
            method,
            tuning: Tuning::default(),
            relaxation: Relaxation::default(),
            start: Start::Auto,
            max_periods: 20_000,
        }
    }

    /// Checks the options.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the option.
    pub fn validate(&self) -> Result<()> {
        if !(self.period > 0.0 && self.period.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "period".into(),
                detail: format!("must be a positive number of seconds, got {}", self.period),
            });
        }
        // Below 0.1 ms the set-point count of any motion (and the finite
        // differences' 1/T^3) leave the range this planner is built for.
        if self.period < MIN_PERIOD {
            return Err(Error::InvalidParameter {
                name: "period".into(),
                detail: format!("{} s is below the shortest supported servo period, {MIN_PERIOD} s", self.period),
            });
        }
        self.limits.smoothness.validate()?;
        self.limits.payload.validate()?;
        for (name, v) in
            [("hand_speed", self.limits.hand_speed), ("hand_angular_speed", self.limits.hand_angular_speed)]
        {
            if let Some(v) = v {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(Error::InvalidParameter {
                        name: name.into(),
                        detail: format!("must be positive, got {v}"),
                    });
                }
            }
        }
        let t = &self.tuning;
        for (name, v) in
            [("delta1", t.delta1), ("delta2", t.delta2), ("kd", t.kd), ("rho2_fw", t.rho2_fw), ("rho2_mfw", t.rho2_mfw)]
        {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    detail: format!("must be finite and >= 0, got {v}"),
                });
            }
        }
        if t.rho1_fw >= t.rho2_fw || t.rho1_mfw >= t.rho2_mfw {
            return Err(Error::InvalidParameter {
                name: "rho1/rho2".into(),
                detail: format!(
                    "rho1 must be below rho2 (FW {} / {}, MFW {} / {})",
                    t.rho1_fw, t.rho2_fw, t.rho1_mfw, t.rho2_mfw
                ),
            });
        }
        if t.max_bisections == 0 {
            return Err(Error::InvalidParameter { name: "max_bisections".into(), detail: "must be at least 1".into() });
        }
        Ok(())
    }
}
