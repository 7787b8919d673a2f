//! # armduet-core
//!
//! The algorithms of armduet, free of Python and I/O, after B. H. Lee, *An
//! Approach to Motion Planning and Motion Control of Two Robots in a Common
//! Workspace* (University of Michigan, 1985). The modules are the stages of
//! the pipeline, in the order a program meets them:
//!
//! 1. [`model`]: arms as values ([`Arm`](robot::Arm)): the thesis's PUMA 560,
//!    the built-in industrial arms, URDF, DH and OPW chains; kinematics, every
//!    inverse-kinematics branch, Jacobians, Newton-Euler dynamics, torque
//!    envelopes (Chapter 2, Appendices A-D).
//! 2. [`plan`]: straight lines and connected segments as set points at every
//!    servo period, on the line and within the joint bounds (Chapter 3).
//! 3. [`verify`]: the independent check of any joint trajectory against its
//!    path and bounds.
//! 4. [`collide`]: wrist spheres and whole-arm capsules, detection at and
//!    between servo instants, the collision map (Sections 2.4, 4.2, 4.3).
//! 5. [`resolve`]: conflict resolution for two robots and the coordinator for
//!    cells of up to eight (Sections 2.5, 4.4).
//! 6. [`control`]: the resolved-motion adaptive controller and its baselines
//!    (Chapter 5).
//!
//! Units are SI throughout: metres, radians, seconds, kilograms, newton metres.
//! Orientation is R = Rz(gamma) Ry(beta) Rx(alpha) (the thesis's eq. 2.2).
//!
//! The model, one identity: inverse kinematics returns the configuration that
//! forward kinematics started from.
//!
//! ```
//! use armduet_core::prelude::*;
//! let puma = Puma560::new();
//! let q = Joints::from([0.1, -0.5, 0.3, 0.2, 0.4, -0.1]);
//! let pose = puma.fk(&q);
//! let solutions = puma.ik(&pose, &IkQuery::default()).unwrap();
//! assert!(solutions.iter().any(|s| (s.q - q).norm() < 1e-9));
//! ```
//!
//! The pipeline end to end: two PUMA 560s facing each other across a table
//! (the built-in `two_pumas_table`), each planned on its line (stage 2) and
//! verified (3); robot 1's wrist sphere becomes the obstacle robot 2 must
//! yield to (4), and the resolver picks robot 2's earliest admissible
//! alternative, each planned, verified and swept-checked (5).
//!
//! ```
//! use armduet_core::collide::{chord_deviation_from_samples, Polyline, Track};
//! use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, StraightLine};
//! use armduet_core::prelude::*;
//! use armduet_core::resolve::{resolve, MovingRobot, Mover, Rules};
//! use nalgebra::{Matrix3, Vector3};
//!
//! let deg = |a: f64, b: f64, c: f64| Vector3::new(a.to_radians(), b.to_radians(), c.to_radians());
//! let puma = Puma560::new();
//! let options = PlanOptions::thesis(0.01, Method::Optimal);
//! // Stage 2: robot 1 on the thesis line (Table 6.1), robot 2 across the table.
//! let line1 = armduet_core::reference::thesis_line();
//! let line2 = StraightLine::new(Vector3::new(-0.25, 0.60, 0.36), deg(0.0, 90.0, 90.0),
//!                               Vector3::new(0.20, 0.55, 0.46), deg(0.0, 90.0, 90.0), Orientation::Euler)?;
//! let (plan1, plan2) = (plan_line(&puma, &line1, &options)?, plan_line(&puma, &line2, &options)?);
//! // Stage 3: every set point on its line and within its bounds.
//! assert!(plan1.summary.verification.passed() && plan2.summary.verification.passed());
//! // Stage 4: robot 1 (base at the origin) as a moving sphere of 0.1 m.
//! let centres = plan1.position.clone();
//! let mut corners = vec![plan1.segments[0].p0];
//! corners.extend(plan1.segments.iter().map(|l| l.p1));
//! let jerk = plan1.acceleration.windows(2).map(|w| (w[1] - w[0]).norm() / plan1.period).fold(0.0, f64::max);
//! let deviation = chord_deviation_from_samples(plan1.period, &plan1.acceleration, jerk)?;
//! let robot1 = MovingRobot::new(Track::new(centres, plan1.period, 0.0)?, Polyline::new(corners)?,
//!                               0.1, deviation, 0.1, 1e-3)?;
//! // Stage 5: robot 2 (1.1 m away, facing robot 1) yields.
//! let base2 = Pose { position: Vector3::new(0.0, 1.1, 0.0),
//!                    rotation: Matrix3::new(-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0) };
//! let mover = Mover { arm: &puma, base: base2, original: &plan2, options, start_time: 0.0 };
//! let rules = Rules { may_retime: true, may_change_path: true, ..Rules::default() };
//! let resolution = resolve(&mover, &robot1, &rules)?;
//! assert!(resolution.conflict, "the original plans collide");
//! let chosen = resolution.chosen().expect("a collision-free alternative");
//! assert!(chosen.arrival >= plan2.summary.duration);
//! # Ok::<(), armduet_core::error::Error>(())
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
pub mod path;
pub mod plan;
pub mod reference;
pub mod resolve;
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
