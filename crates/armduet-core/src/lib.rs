//! # armduet-core
//!
//! The algorithms of armduet, free of Python and I/O: the robot model
//! (kinematics, inverse kinematics, Jacobians, Newton-Euler dynamics, torque
//! envelope) after B. H. Lee, *An Approach to Motion Planning and Motion
//! Control of Two Robots in a Common Workspace* (University of Michigan, 1985).
//!
//! Units are SI throughout: metres, radians, seconds, kilograms, newton metres.
//! Orientation is R = Rz(gamma) Ry(beta) Rx(alpha) (the thesis's eq. 2.2).
//!
//! ```
//! use armduet_core::prelude::*;
//! let puma = Puma560::new();
//! let q = Joints::from([0.1, -0.5, 0.3, 0.2, 0.4, -0.1]);
//! let pose = puma.fk(&q);
//! let solutions = puma.ik(&pose, &IkQuery::default()).unwrap();
//! assert!(solutions.iter().any(|s| (s.q - q).norm() < 1e-9));
//! ```

// `!(x <= bound)` is how this crate refuses NaN together with values over a
// bound: `partial_cmp` would hide that intent, not clarify it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Joint loops index several per-joint arrays (bounds, differences, usage)
// in lockstep by the joint number, as the thesis's equations do.
#![allow(clippy::needless_range_loop)]

pub mod collide;
pub mod control;
pub mod error;
pub mod model;
pub mod plan;
pub mod schedule;
pub mod tolerance;
pub mod verify;

// The model's modules at their old paths (`crate::robot::Arm`,
// `crate::limits::Joints`, ...), so that code written before the `model/`
// folder keeps compiling.
pub use model::{chain, dh, dynamics, limits, numeric, opw, pose, puma560, registry, robot, serial, ur, urdf};

/// The names most programs need.
pub mod prelude {
    pub use crate::dynamics::Payload;
    pub use crate::error::{Error, Result};
    pub use crate::limits::{JointRanges, Joints, TorqueEnvelope};
    pub use crate::model::chain::SerialChain;
    pub use crate::model::serial::SerialArm;
    pub use crate::pose::{euler_from_rotation, rotation_from_euler, Pose};
    pub use crate::puma560::Puma560;
    pub use crate::registry::arm;
    pub use crate::robot::{Arm, Configuration, IkQuery, IkSolution};
}
