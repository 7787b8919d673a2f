//! The path a plan follows and the finite differences of joint samples:
//! straight lines in Cartesian space with their orientation interpolation
//! and IK branch tracking (Section 3.1, eq. 3.2), and the backward
//! differences that give joint velocity, acceleration and jerk at each servo
//! instant (eqs. 3.7-3.9). Both the planner ([`crate::plan`]) and the
//! independent verifier ([`crate::verify`]) stand on this module; neither
//! depends on the other through it.

pub mod detour;
pub mod differences;
pub mod line;

pub use detour::{via_orientations, ViaOrientation};
pub use line::{projection_fraction, Orientation, StraightLine};
