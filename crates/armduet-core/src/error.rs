//! The one error type of the core.
//!
//! Every variant carries the numbers a user needs to act: which joint, which
//! value, which limit, and by how much. Errors are for input that cannot be
//! served; they are never used for control flow inside an algorithm.

use std::fmt;

/// Which quantity a message is about. Kept as a small enum so that the
/// bindings can map it without parsing strings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Joint position `q` (rad).
    Position,
    /// Joint velocity `qdot` (rad/s).
    Velocity,
    /// Joint acceleration `qddot` (rad/s^2).
    Acceleration,
    /// Joint jerk (rad/s^3).
    Jerk,
    /// Joint torque `tau` (N m).
    Torque,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (name, unit) = match self {
            Quantity::Position => ("position", "rad"),
            Quantity::Velocity => ("velocity", "rad/s"),
            Quantity::Acceleration => ("acceleration", "rad/s^2"),
            Quantity::Jerk => ("jerk", "rad/s^3"),
            Quantity::Torque => ("torque", "N m"),
        };
        write!(f, "{name} [{unit}]")
    }
}

/// Why a pose cannot be reached by the arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unreachable {
    /// The wrist centre is farther from the shoulder than the fully stretched
    /// arm reaches.
    BeyondReach,
    /// The wrist centre is closer to the shoulder than the folded arm allows.
    InsideInnerReach,
    /// The wrist centre lies inside the cylinder of radius d2 about the
    /// joint-1 axis, which the shoulder offset makes unreachable.
    InsideShoulderCylinder,
}

impl fmt::Display for Unreachable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Unreachable::BeyondReach => "the wrist centre is beyond the arm's reach",
            Unreachable::InsideInnerReach => "the wrist centre is inside the folded arm's inner reach",
            Unreachable::InsideShoulderCylinder => {
                "the wrist centre is inside the shoulder-offset cylinder about joint 1"
            }
        })
    }
}

/// Errors of the armduet core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A number that must be finite is NaN or infinite.
    #[error("{name}[{index}] is {value}, which is not a finite number")]
    NonFinite {
        /// Name of the argument.
        name: &'static str,
        /// Index of the element within the argument.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// An argument has the wrong number of elements.
    #[error("{name} has {got} elements; {expected} are required")]
    Shape {
        /// Name of the argument.
        name: &'static str,
        /// Number of elements given.
        got: usize,
        /// Number of elements required.
        expected: usize,
    },
    /// A joint value lies outside its allowed range.
    #[error(
        "joint {joint} {quantity} is {value:.6}, outside [{min:.6}, {max:.6}] by {excess:.3e}",
        joint = joint + 1,
        excess = if value < min { min - value } else { value - max }
    )]
    JointOutOfRange {
        /// Zero-based joint index (the message prints it one-based, as the thesis does).
        joint: usize,
        /// What is out of range.
        quantity: Quantity,
        /// The offending value.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// A pose that no joint vector reaches.
    #[error("unreachable pose: {reason}, by {distance:.6} m")]
    Unreachable {
        /// Which part of the workspace boundary is violated.
        reason: Unreachable,
        /// How far outside the reachable set the wrist centre lies (m).
        distance: f64,
    },
    /// A pose that is reachable, but none of whose solutions satisfy the
    /// requested configuration flags or the joint ranges.
    #[error("no inverse-kinematics solution satisfies the request: {detail}")]
    NoSolution {
        /// What was asked and what was found.
        detail: String,
    },
    /// A geometric construction of conflict resolution that does not exist
    /// for this situation (Section 4.4.2: no point C2, an end inside the
    /// other robot's clearance).
    #[error("no collision-free construction: {detail}")]
    Conflict {
        /// What is missing and why.
        detail: String,
    },
    /// A straight line that cannot be followed on one configuration branch:
    /// it leaves the workspace or a joint range, crosses a singularity, or
    /// would need a change of IK branch.
    #[error("the path cannot be followed at lambda = {lambda:.6}{segment}: {detail}", segment = segment.map_or(String::new(), |s| format!(" of segment {}", s + 1)))]
    Path {
        /// Path ratio where the problem starts (0 at the start, 1 at the end).
        lambda: f64,
        /// Segment index for a path of several segments.
        segment: Option<usize>,
        /// What fails there, with the numbers.
        detail: String,
    },
    /// No trajectory meets the bounds (the planner's answer, not a crash).
    #[error("no trajectory within the bounds: {detail}{hint}", hint = speed_scale.map_or(String::new(), |s| format!("; the largest feasible speed scaling of VB/AB/JB is {s:.4}")))]
    Infeasible {
        /// Where and which bound.
        detail: String,
        /// Largest scaling s of the smoothness bounds (VB s, AB s^2, JB s^3) at which a plan exists.
        speed_scale: Option<f64>,
    },
    /// A map that is singular at the given point (for example the Euler-rate
    /// map at beta = +-90 deg).
    #[error("{what} is singular: {detail}")]
    Singular {
        /// Which map.
        what: &'static str,
        /// Where, with the measure of singularity.
        detail: String,
    },
    /// A rotation matrix that is not orthonormal with determinant +1.
    #[error("{name} is not a rotation matrix: {detail}")]
    NotARotation {
        /// Name of the argument.
        name: &'static str,
        /// The measured defect.
        detail: String,
    },
    /// A robot description (URDF, DH or OPW table, registry entry) that
    /// cannot be used: malformed, the wrong joints between base and tip, a
    /// missing inertial where dynamics are asked for, an unknown name.
    #[error("{source_name}: {element}: {detail}")]
    Model {
        /// The file or model name.
        source_name: String,
        /// The element at fault (a joint, link or key, by name).
        element: String,
        /// What is wrong, with the numbers or the alternatives.
        detail: String,
    },
    /// Parameters of a model or of limits that contradict each other or physics.
    #[error("invalid parameter {name}: {detail}")]
    InvalidParameter {
        /// Which parameter (for example `links[2].mass`).
        name: String,
        /// What is wrong with it, with the value.
        detail: String,
    },
}

/// Result type of the core.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Checks that every element of `values` is finite.
///
/// # Errors
/// [`Error::NonFinite`] naming the first offending element.
pub fn ensure_finite(name: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite { name, index, value: values[index] }),
        None => Ok(()),
    }
}
