//! Numerical tolerances of the core, in one place, each with its reason.
//!
//! Units are those of the quantity compared (m, rad, or dimensionless).

/// Largest |R^T R - I| entry (and |det R - 1|) accepted for a user-given
/// rotation matrix. A matrix typed with 10 significant digits passes; one
/// built from degrees rounded to 0.01 does not.
pub const ROTATION_DEFECT: f64 = 1e-9;

/// Below this cos(beta) the Euler angles are at the gimbal point: gamma is not
/// determined by the first column (|n_x|, |n_y| are rounding noise of ~1e-16).
pub const EULER_GIMBAL_COS: f64 = 1e-12;

/// Below this |cos beta| the Euler-rate map M(Phi) of eq. (2.13) is reported
/// singular instead of amplifying rates by more than 1e9.
pub const EULER_RATE_SINGULAR_COS: f64 = 1e-9;

/// Below this |sin q5| the PUMA wrist is treated as singular: q4 and q6 are
/// then not separately determined by the hand orientation.
pub const WRIST_SINGULAR_SIN: f64 = 1e-10;

/// Slack (m) allowed on the reach tests of inverse kinematics, so that a pose
/// produced by forward kinematics on the workspace boundary is still solved.
pub const REACH_SLACK: f64 = 1e-12;

/// Slack (rad) on joint-range tests, so that a joint exactly on its limit
/// after a round trip through trigonometry is not rejected.
pub const JOINT_RANGE_SLACK: f64 = 1e-12;
