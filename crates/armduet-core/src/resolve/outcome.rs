//! The outcome of one alternative: a plan that was made and judged, or the
//! typed reason why there is none. Messages come from `Display`; no logic
//! reads them.

use std::fmt;

use nalgebra::Vector3;

use super::occupancy::Assessment;
use super::rules::Strategy;
use crate::error::Error;
use crate::plan::Trajectory;

/// An alternative, planned and judged.
#[derive(Debug, Clone)]
pub struct Alternative {
    /// Which.
    pub strategy: Strategy,
    /// The new trajectory with its timing, or why there is none.
    pub outcome: Outcome,
}

impl Alternative {
    /// The plan, when there is one.
    pub fn planned(&self) -> Option<&Planned> {
        match &self.outcome {
            Outcome::Planned(p) => Some(p),
            Outcome::Rejected(_) => None,
        }
    }

    /// Why there is no plan, when there is none.
    pub fn rejection(&self) -> Option<&Rejection> {
        match &self.outcome {
            Outcome::Planned(_) => None,
            Outcome::Rejected(r) => Some(r),
        }
    }
}

/// A plan, or why there is none.
// Most alternatives are planned: boxing the plan would only add an allocation each.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Outcome {
    /// Planned, verified and judged (it may still break a rule: see
    /// [`Planned::limits`]).
    Planned(Planned),
    /// No plan of this kind.
    Rejected(Rejection),
}

/// A planned alternative.
#[derive(Debug, Clone)]
pub struct Planned {
    /// The set points (base frame of the robot, with any wait at an
    /// intermediate point inserted as rest set points).
    pub trajectory: Trajectory,
    /// When it starts (s): the original start plus any start delay.
    pub start_time: f64,
    /// Start delay (s).
    pub start_delay: f64,
    /// Wait at an intermediate point (s) and the traveled length there (m).
    pub wait: Option<(f64, f64)>,
    /// Arrival (s).
    pub arrival: f64,
    /// The corner of a modified path (m, world), and its deviation from the original path (m).
    pub via: Option<(Vector3<f64>, f64)>,
    /// The collision verdict.
    pub assessment: Assessment,
    /// The rules it breaks (none when admissible).
    pub limits: Vec<Limit>,
}

impl Planned {
    /// Whether the constraints of the rules (Δk_allow, deadline) and the verifier hold.
    pub fn admissible(&self) -> bool {
        self.limits.is_empty()
    }

    /// Why not, if not: every broken rule, joined by "; ".
    pub fn inadmissible(&self) -> Option<String> {
        (!self.limits.is_empty()).then(|| join(&self.limits))
    }

    /// The deviation of a modified path from the original (m); 0 on the original path.
    pub fn deviation(&self) -> f64 {
        self.via.map_or(0.0, |v| v.1)
    }
}

fn join<T: fmt::Display>(items: &[T]) -> String {
    items.iter().map(|x| x.to_string()).collect::<Vec<_>>().join("; ")
}

/// A rule a planned alternative breaks.
#[derive(Debug, Clone, PartialEq)]
pub enum Limit {
    /// The planner's verifier found violations.
    Unverified {
        /// How many.
        violations: usize,
    },
    /// The start delay exceeds Δk_allow.
    StartDelay {
        /// The delay (s).
        delay: f64,
        /// Δk_allow (s).
        allowed: f64,
    },
    /// The arrival is after the deadline.
    Deadline {
        /// Arrival (s).
        arrival: f64,
        /// Deadline (s).
        deadline: f64,
    },
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::Unverified { violations } => write!(f, "the verifier found {violations} violations"),
            Limit::StartDelay { delay, allowed } => {
                write!(f, "needs a start delay of {delay:.2} s, more than the allowed Δk_allow = {allowed:.2} s")
            }
            Limit::Deadline { arrival, deadline } => {
                write!(f, "arrives at {arrival:.2} s, after the deadline {deadline:.2} s")
            }
        }
    }
}

/// Why an alternative has no plan.
#[derive(Debug, Clone, PartialEq)]
pub enum Rejection {
    /// The planner found no trajectory on the new path or timing.
    NoPlan(Error),
    /// The planner found no trajectory through the corner C2 (m, world, rounded to 1 mm).
    NoPlanThroughC2 {
        /// C2.
        c2: [f64; 3],
        /// The planner's error.
        error: Error,
    },
    /// The construction of Section 4.4.2 has no point C2.
    NoC2(Error),
    /// Without a wait the plan still collides.
    StillCollides {
        /// The margin left (m, negative).
        margin: f64,
        /// The first contact (s).
        at: Option<f64>,
    },
    /// No wait up to the obstacles' settling clears the plan.
    NoWait {
        /// The longest wait tried (s).
        longest: f64,
        /// The margin left at the longest wait (m).
        margin: f64,
        /// Its first contact (s).
        at: Option<f64>,
    },
    /// A wait at l_s needs a rest point there, and the plan has none.
    NoRestAtLs,
    /// The obstacles are at rest before this robot starts: no timing helps.
    SettledBeforeStart {
        /// When the last obstacle comes to rest (s).
        settle: f64,
        /// When this robot starts (s).
        start: f64,
    },
    /// l_s is below [`super::timing::L_S_ZERO`]: no speed reduction on l_s.
    LsAtStart {
        /// l_s (m).
        length_start: f64,
    },
    /// No collision window lies on the path.
    NoWindow,
    /// The obstacle is given as windows only: a detour needs its path.
    NoObstaclePath,
    /// No obstacle has come to rest.
    NoSettledPosition,
    /// No via points around the settled sphere (centre m, world, rounded to 1 mm).
    NoSettledDetour {
        /// The sphere's centre.
        centre: [f64; 3],
        /// Why.
        error: Error,
    },
    /// The path does not cross the settled sphere.
    NotCrossingSettled,
    /// The planner found no trajectory around the settled sphere.
    NoPlanAroundSettled(Error),
    /// Procedure PM found no acceptable deviation in δ5 steps.
    NoDeviation {
        /// δ5.
        bisections: usize,
        /// The last deviation tried and what it lacked.
        last: Option<Box<PmStep>>,
    },
}

/// One deviation of Procedure PM that was not acceptable.
#[derive(Debug, Clone, PartialEq)]
pub struct PmStep {
    /// Δd (m).
    pub delta_d: f64,
    /// What it lacked.
    pub lack: PmLack,
}

/// What a deviation of Procedure PM lacked.
#[derive(Debug, Clone, PartialEq)]
pub enum PmLack {
    /// No plan at this deviation.
    NoPlan(Error),
    /// A plan, but no clear timing.
    Rejected(Rejection),
    /// A clear plan that breaks the rules.
    Inadmissible(Vec<Limit>),
    /// A clear plan whose start delay exceeds Δk_allow (s).
    NeedsDelay(f64),
}

impl fmt::Display for PmStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mm = self.delta_d * 1e3;
        match &self.lack {
            PmLack::NoPlan(e) => write!(f, "Δd = {mm:.1} mm: no plan: {e}"),
            PmLack::Rejected(r) => write!(f, "Δd = {mm:.1} mm: {r}"),
            PmLack::Inadmissible(limits) => write!(f, "Δd = {mm:.1} mm: {}", join(limits)),
            PmLack::NeedsDelay(d) => write!(f, "Δd = {mm:.1} mm: needs {d:.2} s of delay"),
        }
    }
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rejection::NoPlan(e) => write!(f, "no plan: {e}"),
            Rejection::NoPlanThroughC2 { c2, error } => write!(f, "no plan through C2 = {c2:?} m: {error}"),
            Rejection::NoC2(e) => write!(f, "{e}"),
            Rejection::StillCollides { margin, at } => write!(
                f,
                "still collides (margin {:.1} mm from {:.2} s)",
                margin * 1e3,
                at.unwrap_or(f64::NAN)
            ),
            Rejection::NoWait { longest, margin, at } => write!(
                f,
                "no wait of up to {longest:.2} s clears it: after the other robot has settled the margin is still {:.1} mm (from {:.2} s)",
                margin * 1e3,
                at.unwrap_or(f64::NAN)
            ),
            Rejection::NoRestAtLs => f.write_str("the plan has no rest point at l_s"),
            Rejection::SettledBeforeStart { settle, start } => write!(
                f,
                "the other robot is at rest from {settle:.2} s, before this robot starts ({start:.2} s): no timing avoids it, only a path change can"
            ),
            Rejection::LsAtStart { length_start } => write!(
                f,
                "l_s = {:.1} mm, below {:.0} mm: the collision region begins at the start of the path, so only a delay at the start avoids it (Section 4.4.1)",
                length_start * 1e3,
                super::timing::L_S_ZERO * 1e3
            ),
            Rejection::NoWindow => f.write_str("no collision window on the path"),
            Rejection::NoObstaclePath => f.write_str(
                "the obstacle is given as collision windows without a path; a detour needs the other robot's path",
            ),
            Rejection::NoSettledPosition => f.write_str("the obstacle has no settled position"),
            Rejection::NoSettledDetour { centre, error } => {
                write!(f, "no detour around the settled sphere at {centre:?} m: {error}")
            }
            Rejection::NotCrossingSettled => {
                f.write_str("the path does not cross the settled robot's sphere; waiting alone decides")
            }
            Rejection::NoPlanAroundSettled(e) => write!(f, "no plan around the settled sphere: {e}"),
            Rejection::NoDeviation { bisections, last } => write!(
                f,
                "Procedure PM found no deviation within Δk_allow in {bisections} steps (last: {})",
                last.as_ref().map_or_else(|| "no deviation tried".to_string(), |s| s.to_string())
            ),
        }
    }
}

/// Rounds a point to 1 mm for messages.
pub(crate) fn round3(v: &Vector3<f64>) -> [f64; 3] {
    [(v.x * 1e3).round() / 1e3, (v.y * 1e3).round() / 1e3, (v.z * 1e3).round() / 1e3]
}
