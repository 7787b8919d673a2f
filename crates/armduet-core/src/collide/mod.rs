//! Wrist-sphere collision geometry of the thesis's Chapters 2.4-2.5 and 4.2-4.3.
//!
//! Pure geometry over plain inputs (sphere-centre positions in the world
//! frame, m; times, s), so that it depends on no planner:
//!
//! - [`track`]: a timed sequence of sphere centres and the common time grid
//!   of two of them.
//! - [`mod@detect`]: centre distance at every instant of that grid, first and
//!   last colliding instants, minimum margin (Sections 2.4-2.5).
//! - [`swept`]: the closed-form check between instants, with a bound on how
//!   far the true hand path strays from the chord between set points.
//! - [`polyline`]: a path of straight segments, parametrised by traveled length.
//! - [`map`]: the collision map of Section 4.3.3 (eq. 4.29): collision
//!   intervals at every servo instant, regions, windows, and the test of a
//!   traveled-length curve against them.
//! - [`stationary`]: via points around a stationary robot, Section 4.2,
//!   Measures (1) and (2).
//! - [`distance`]: the closed forms the others share (point-segment distance,
//!   line-sphere intersection).
//!
//! Whole arms, tools and fixed obstacles (the thesis's Section 7.2
//! lists whole-arm models as future research):
//!
//! - [`shape`]: spheres, capsules, boxes ([`Cuboid`]) and half-spaces in the
//!   world frame.
//! - [`separation`]: their exact signed distances to a capsule, with the
//!   closest points.
//! - [`arm`]: an arm's geometry (a capsule per link, a tool, or the wrist
//!   sphere), posed from its frames; whole-arm distances to another arm and
//!   to fixed obstacles, with the closest pair reported; the PUMA 560's
//!   capsules.
//! - [`motion`]: an arm posed at a sequence of samples, with a proven bound
//!   on how far each part strays from its chord in between.
//! - [`arm_swept`]: the whole-arm check between servo instants.
//! - [`arm_map`]: the whole-arm collision map, and the stretches of a path
//!   that meet fixed obstacles.
//!
//! Conventions. A collision is a centre distance *strictly less* than the
//! radius sum r1 + r2 ([`mod@detect`], [`swept`]); touching (distance equal to
//! the sum) is not a collision but shows as a zero margin. The collision map
//! uses closed sets as eq. (4.27) does ("less than or equal"), so a touching
//! point appears as a zero-width interval: the thesis's double root, which
//! marks where a region begins or ends.
//!
//! Every input coordinate, radius and deviation must be finite and at most
//! [`MAX_COORDINATE`] in magnitude; this keeps every square and product of
//! the closed forms far from overflow, so no NaN or infinity leaves the module.

pub mod arm;
mod arm_distance;
pub mod arm_map;
mod arm_path_contacts;
pub mod arm_pose;
pub mod arm_swept;
mod arm_swept_obstacles;
mod arm_track;
pub mod detect;
pub mod distance;
mod exact;
pub mod map;
mod map_curve;
pub mod motion;
pub mod polyline;
pub mod separation;
pub mod shape;
pub mod stationary;
mod stationary_counts;
pub mod swept;
pub mod track;

pub use arm::{
    arm_arm_distance, arm_obstacle_distance, ArmGeometry, ArmSeparation, ObstacleSeparation, Part, PartKind, PosedArm,
    Tool,
};
pub use arm_map::{arm_collision_map, path_obstacle_contacts, MapTime, PathContact};
pub use arm_pose::{ArmPair, ArmPoser};
pub use arm_swept::{detect_swept_arms, detect_swept_obstacles, ArmSweptDetection, SweptContact};
pub use detect::{detect, Detection};
pub use distance::{line_sphere, point_segment_distance};
pub use map::{CollisionMap, Contact, CurveCheck, MapInterval, Region};
pub use motion::{ArmPath, ArmSamples, ArmTrack, JointBounds};
pub use polyline::Polyline;
pub use separation::{
    capsule_box, capsule_capsule, capsule_half_space, capsule_shape, capsule_sphere, sphere_box, sphere_half_space,
    sphere_sphere, Separation,
};
pub use shape::{Capsule, Cuboid, HalfSpace, Shape, Sphere};
pub use stationary::{Crossing, Detour, Measure, Plane, StationaryProblem};
pub use swept::{
    chord_deviation, chord_deviation_from_samples, chord_deviation_of_accelerations, detect_swept, SweptDetection,
    TimeInterval,
};
pub use track::{common_grid, resample_lengths, GridInstant, Track};

use nalgebra::Vector3;

use crate::error::{Error, Result};

/// Largest accepted magnitude of a coordinate, radius or deviation (m) and of
/// a time (s). A workcell is metres across; 1e6 keeps squares and products
/// of squares (1e24) far from overflow (1e308) and still leaves 1e-10 m
/// resolution in a coordinate.
pub const MAX_COORDINATE: f64 = 1e6;

/// Two sample times closer than this fraction of the shorter servo period
/// are one instant of the common grid (and a time this close to a sample is
/// that sample). Sample times are computed as start + i T; their rounding
/// error is about i * 1e-16 T, so 1e-9 covers a billion samples, and a
/// billionth of a period is far below any physical timing.
pub const TIME_COINCIDENT: f64 = 1e-9;

/// Collision intervals along a path (m) separated by less than this gap are
/// one interval, a path segment shorter than this is tested as a point, and
/// consecutive via points closer than this are one point. Interval ends are
/// computed to about 1e-15 m (see [`distance::line_sphere`]); a gap below a
/// picometre is rounding at a shared vertex, not geometry. (Contact
/// intervals in time merge within [`TIME_COINCIDENT`] of the period.)
pub const LENGTH_MERGE: f64 = 1e-12;

/// A line passing closer than this fraction of the radius sum to the centre
/// of a stationary sphere is treated as passing through it (Section 4.2.2):
/// the plane through the centre and the line is then chosen by a side hint.
/// At 1e-12 the offset is still 1e3 times the rounding of a metre-scale
/// coordinate, so any larger offset determines the plane reliably.
pub const THROUGH_CENTRE: f64 = 1e-12;

/// Most via points [`stationary`] will produce (eqs. 4.20, 4.25 grow without
/// bound as the allowable deviation goes to zero).
pub const MAX_VIA_POINTS: usize = 100_000;

pub(crate) fn check_points(name: &'static str, points: &[Vector3<f64>]) -> Result<()> {
    for (i, p) in points.iter().enumerate() {
        for axis in 0..3 {
            let v = p[axis];
            if !v.is_finite() {
                return Err(Error::NonFinite { name, index: 3 * i + axis, value: v });
            }
            if v.abs() > MAX_COORDINATE {
                return Err(Error::InvalidParameter {
                    name: format!("{name}[{i}][{axis}]"),
                    detail: format!("coordinate {v:e} m exceeds the supported magnitude {MAX_COORDINATE:e} m"),
                });
            }
        }
    }
    Ok(())
}

pub(crate) fn check_point(name: &'static str, p: &Vector3<f64>) -> Result<()> {
    check_points(name, std::slice::from_ref(p))
}

/// A finite value in [0, MAX_COORDINATE] (or (0, MAX] when `positive`).
pub(crate) fn check_length(name: &'static str, value: f64, positive: bool, unit: &str) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::NonFinite { name, index: 0, value });
    }
    let bad_sign = if positive { value <= 0.0 } else { value < 0.0 };
    if bad_sign {
        let need = if positive { "positive" } else { "non-negative" };
        return Err(Error::InvalidParameter {
            name: name.to_string(),
            detail: format!("{value:e} {unit}; it must be {need}"),
        });
    }
    if value > MAX_COORDINATE {
        return Err(Error::InvalidParameter {
            name: name.to_string(),
            detail: format!("{value:e} {unit} exceeds the supported magnitude {MAX_COORDINATE:e} {unit}"),
        });
    }
    Ok(())
}
