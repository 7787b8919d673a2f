//! What the yielding robot must keep clear of, as seen from its own path.
//!
//! Two kinds: another robot on its planned trajectory ([`MovingRobot`], the
//! thesis's robot 1), and collision windows given directly in the
//! (time, traveled length) plane ([`AssumedWindows`], the assumed box of
//! Section 6.4, which came from no second robot). Several at once are
//! [`Obstacles`]: the resolver judges every alternative against all of them.
//!
//! A new collision model (another body than the wrist sphere) is a new
//! implementation of [`Occupancy`]; the resolver does not look inside.

use nalgebra::Vector3;

use crate::collide::{Polyline, SweptDetection};
use crate::error::Result;

pub use super::moving::MovingRobot;
pub use super::obstacles::{next_wait, Obstacles, Scan};
pub use super::windows::{AssumedWindows, MAX_WINDOW_TIME};

/// A collision window (Fig. 4.9): the box of times [t_start, t_end] (s) and
/// traveled lengths [length_start, length_end] (m) along the yielding robot's
/// path that encloses one collision region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// k_s T (s, absolute time).
    pub t_start: f64,
    /// k_e T (s).
    pub t_end: f64,
    /// l_s (m).
    pub length_start: f64,
    /// l_e (m).
    pub length_end: f64,
}

impl Window {
    /// Whether the point (t, s) lies in the closed box.
    pub fn contains(&self, t: f64, s: f64) -> bool {
        self.t_start <= t && t <= self.t_end && self.length_start <= s && s <= self.length_end
    }
}

/// A timed motion of the yielding robot: sphere centres (m, world) and
/// traveled lengths (m, along its path) at start + i T.
///
/// The robot rests at its first sample before `start` and at its last after
/// the end. It is judged from `from` (s; -inf: it has always stood there) to
/// `hold` seconds after its last sample (inf: it stays there for good). A
/// move in the middle of a task has both finite: before `from` the robot was
/// on its previous move, and `hold` after its arrival it leaves for the next.
#[derive(Debug, Clone, Copy)]
pub struct Motion<'a> {
    /// Sphere centres.
    pub centres: &'a [Vector3<f64>],
    /// Traveled lengths.
    pub lengths: &'a [f64],
    /// Time of the first sample (s).
    pub start: f64,
    /// Servo period (s).
    pub period: f64,
    /// Bound on the hand's distance from the chord between samples (m).
    pub deviation: f64,
    /// Judged from this time on (s, <= start; -inf for always).
    pub from: f64,
    /// Judged until this long after the last sample (s, >= 0; inf for ever).
    pub hold: f64,
    /// The yielding robot's joint samples at the same instants, for an
    /// occupancy that judges the whole arm ([`super::WholeArmOccupancy`],
    /// which refuses a motion without them); None when only the hand's
    /// centres are known (a cell's timeline of sphere centres).
    pub joints: Option<JointMotion<'a>>,
}

impl Motion<'_> {
    /// Time of the last sample (s).
    pub fn end(&self) -> f64 {
        self.start + (self.lengths.len().max(1) - 1) as f64 * self.period
    }

    /// The span [from, end + hold] (s) when it is bounded on either side.
    pub fn span(&self) -> Option<(f64, f64)> {
        let until = self.end() + self.hold;
        (self.from.is_finite() || until.is_finite()).then_some((self.from, until))
    }
}

/// The yielding robot's joint samples at the instants of a [`Motion`] (rad;
/// eqs. (3.5)-(3.7) for velocities, accelerations and jerks), for an
/// occupancy that judges the whole arm ([`Motion::joints`]).
#[derive(Debug, Clone, Copy)]
pub struct JointMotion<'a> {
    /// Joint vectors (rad).
    pub q: &'a [crate::limits::Joints],
    /// Velocities (rad/s).
    pub qd: &'a [crate::limits::Joints],
    /// Accelerations (rad/s^2).
    pub qdd: &'a [crate::limits::Joints],
    /// Jerks (rad/s^3).
    pub jerk: &'a [crate::limits::Joints],
}

/// The verdict on one motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    /// No collision (with the required clearance).
    pub clear: bool,
    /// How much room is left (m): for a robot, the swept check's margin less
    /// the required clearance; for windows, the smallest distance in length
    /// from a window at the instants inside its time span.
    pub margin: f64,
    /// The first time (s) of a contact, if any.
    pub first_contact: Option<f64>,
    /// The swept check itself, when the obstacle is a robot.
    pub swept: Option<SweptDetection>,
}

/// What the yielding robot must avoid. `Sync`: the resolver judges
/// alternatives on several threads at once.
pub trait Occupancy: Sync {
    /// The collision windows on `path` (world), each enlarged by `pad` (m)
    /// of radius (for a robot; windows given directly are returned as they are).
    ///
    /// # Errors
    /// Invalid geometry.
    fn windows(&self, path: &Polyline, period: f64, pad: f64) -> Result<Vec<Window>>;

    /// Whether `motion` is clear.
    ///
    /// # Errors
    /// Invalid geometry.
    fn assess(&self, motion: &Motion<'_>) -> Result<Assessment>;

    /// A quick necessary condition of [`Occupancy::assess`]: a servo instant
    /// (s) of the judged span at which `motion` is surely not clear (the
    /// distance there alone is short of what `assess` demands), trying the
    /// instant `hint` (s) first; None when no such instant was found, which
    /// says nothing (a motion may collide between instants: only `assess`
    /// decides). The wait searches skip the full check of every wait this
    /// rejects. The default finds none.
    fn contact_instant(&self, motion: &Motion<'_>, hint: f64) -> Option<f64> {
        let _ = (motion, hint);
        None
    }

    /// The obstacle's own path (world), for the geometric detour of Section 4.4.2.
    fn path(&self) -> Option<&Polyline>;

    /// After this time (s) the obstacle no longer moves: a delay beyond it cannot help.
    fn settles_at(&self) -> f64;

    /// The distance (m) a detour must keep from the obstacle's path: r1 + r2
    /// plus the obstacle's chord deviation and the clearance (0 without a path).
    fn detour_radius(&self) -> f64;

    /// Where the obstacle's sphere centre rests once it has settled (m,
    /// world), for a detour around it (Section 4.2); None without a robot.
    fn settled_centre(&self) -> Option<Vector3<f64>>;
}
