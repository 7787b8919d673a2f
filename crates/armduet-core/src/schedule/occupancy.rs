//! What the yielding robot must keep clear of, as seen from its own path.
//!
//! Two kinds: another robot on its planned trajectory ([`MovingRobot`], the
//! thesis's robot 1), and collision windows given directly in the
//! (time, traveled length) plane ([`AssumedWindows`], the assumed box of
//! Section 6.4, which came from no second robot).

use nalgebra::Vector3;

use crate::collide::{detect_swept, CollisionMap, Polyline, SweptDetection, Track};
use crate::error::{Error, Result};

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
}

/// The yielding robot's joint samples at the instants of a [`Motion`] (rad;
/// eqs. (3.5)-(3.7) for velocities, accelerations and jerks), for an
/// occupancy that judges the whole arm ([`Occupancy::assess_joints`]).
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

    /// Whether `motion`, whose joint samples are `joints`, is clear. The
    /// resolver asks this; an occupancy that needs only the hand's centres
    /// (the wrist sphere, windows) answers [`Occupancy::assess`], and the
    /// whole-arm one ([`super::arm_occupancy::WholeArmOccupancy`]) poses the arm.
    ///
    /// # Errors
    /// Invalid geometry.
    fn assess_joints(&self, motion: &Motion<'_>, joints: &JointMotion<'_>) -> Result<Assessment> {
        let _ = joints;
        self.assess(motion)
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

/// Robot 1 on its trajectory: its sphere centres (world) and radius, the
/// chord deviation of its track, and the yielding robot's radius and the
/// clearance demanded beyond touching.
#[derive(Debug, Clone)]
pub struct MovingRobot {
    track: Track,
    path: Polyline,
    radius: f64,
    deviation: f64,
    mover_radius: f64,
    clearance: f64,
}

impl MovingRobot {
    /// The obstacle robot: `track` of centres (world), its `path` (world
    /// polyline of its corners), its sphere `radius` (m) and chord `deviation`
    /// (m); the yielding robot's `mover_radius` (m); `clearance` (m, >= 0) of
    /// swept margin required.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a radius that is not positive or a
    /// negative deviation or clearance.
    pub fn new(
        track: Track,
        path: Polyline,
        radius: f64,
        deviation: f64,
        mover_radius: f64,
        clearance: f64,
    ) -> Result<Self> {
        for (name, v, positive) in [
            ("radius", radius, true),
            ("mover_radius", mover_radius, true),
            ("deviation", deviation, false),
            ("clearance", clearance, false),
        ] {
            if !v.is_finite() || v < 0.0 || (positive && v == 0.0) {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    detail: format!("must be finite and {} (m), got {v}", if positive { "> 0" } else { ">= 0" }),
                });
            }
        }
        Ok(Self { track, path, radius, deviation, mover_radius, clearance })
    }

    /// The obstacle's track.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// r1 + r2 (m).
    pub fn radius_sum(&self) -> f64 {
        self.radius + self.mover_radius
    }

    /// Required swept margin (m).
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// The collision map of this robot's centres against `path`, on a grid
    /// starting at the track's start, padded at rest to `until` (s).
    ///
    /// # Errors
    /// Invalid geometry.
    pub fn map(&self, path: &Polyline, until: f64, pad: f64) -> Result<CollisionMap> {
        let mut centres = self.track.positions().to_vec();
        let extra = ((until - self.track.end()) / self.track.period()).ceil();
        if extra > 0.0 {
            let last = centres[centres.len() - 1];
            centres.extend(std::iter::repeat_n(last, extra as usize + 1));
        }
        CollisionMap::new(&centres, path, self.radius_sum() + pad)
    }
}

impl Occupancy for MovingRobot {
    fn windows(&self, path: &Polyline, period: f64, pad: f64) -> Result<Vec<Window>> {
        let map = self.map(path, self.track.end(), pad + self.deviation + self.clearance)?;
        let t0 = self.track.start();
        let _ = period;
        Ok(map
            .regions()
            .iter()
            .map(|r| Window {
                t_start: t0 + r.k_start as f64 * self.track.period(),
                t_end: t0 + r.k_end as f64 * self.track.period(),
                length_start: r.length_start,
                length_end: r.length_end,
            })
            .collect())
    }

    fn assess(&self, motion: &Motion<'_>) -> Result<Assessment> {
        let mover = Track::new(motion.centres.to_vec(), motion.period, motion.start)?;
        let swept =
            detect_swept(&self.track, &mover, self.radius, self.mover_radius, self.deviation, motion.deviation)?;
        let margin = swept.min_margin - self.clearance;
        // Swept contacts are below r1 + r2 + deviations; the clearance is
        // demanded on top, so a positive margin below it also fails.
        let first_contact =
            swept.contacts.first().map(|c| c.start).or(if margin < 0.0 { Some(swept.min_distance_time) } else { None });
        Ok(Assessment { clear: margin >= 0.0, margin, first_contact, swept: Some(swept) })
    }

    fn path(&self) -> Option<&Polyline> {
        Some(&self.path)
    }

    fn settles_at(&self) -> f64 {
        self.track.end()
    }

    fn detour_radius(&self) -> f64 {
        self.radius_sum() + self.deviation + self.clearance
    }

    fn settled_centre(&self) -> Option<Vector3<f64>> {
        self.track.positions().last().copied()
    }
}

/// The largest window time accepted (s): one hour of the workcell clock.
pub const MAX_WINDOW_TIME: f64 = 3600.0;

/// Collision windows given directly (the thesis's assumed box of Section 6.4).
/// A motion is clear when no servo instant's (t, traveled length) lies in a
/// closed window: the test of step TS4.
#[derive(Debug, Clone, PartialEq)]
pub struct AssumedWindows {
    windows: Vec<Window>,
}

impl AssumedWindows {
    /// # Errors
    /// [`Error::InvalidParameter`] for no window, a non-finite bound or an
    /// empty box (start after end).
    pub fn new(windows: Vec<Window>) -> Result<Self> {
        if windows.is_empty() {
            return Err(Error::InvalidParameter {
                name: "windows".into(),
                detail: "is empty; give at least one collision window".into(),
            });
        }
        for (i, w) in windows.iter().enumerate() {
            let finite = [w.t_start, w.t_end, w.length_start, w.length_end].iter().all(|v| v.is_finite());
            if finite && (w.t_start.abs() > MAX_WINDOW_TIME || w.t_end.abs() > MAX_WINDOW_TIME) {
                return Err(Error::InvalidParameter {
                    name: format!("windows[{i}]"),
                    detail: format!(
                        "times {}..{} s reach beyond the supported +-{MAX_WINDOW_TIME} s (one hour) of the workcell clock",
                        w.t_start, w.t_end
                    ),
                });
            }
            if !finite || w.t_start > w.t_end || w.length_start > w.length_end || w.length_start < 0.0 {
                return Err(Error::InvalidParameter {
                    name: format!("windows[{i}]"),
                    detail: format!(
                        "must be finite with t_start <= t_end and 0 <= length_start <= length_end, got t {}..{} s, length {}..{} m",
                        w.t_start, w.t_end, w.length_start, w.length_end
                    ),
                });
            }
        }
        Ok(Self { windows })
    }
}

impl Occupancy for AssumedWindows {
    fn windows(&self, _path: &Polyline, _period: f64, _pad: f64) -> Result<Vec<Window>> {
        Ok(self.windows.clone())
    }

    fn assess(&self, motion: &Motion<'_>) -> Result<Assessment> {
        // Step TS4 at every servo instant start + k T of the motion's grid,
        // before its start too: the robot rests at its first length before
        // it starts and at its last after it ends (closed forms for both).
        let (n, t) = (motion.lengths.len(), motion.period);
        let (first, last) = (motion.lengths[0], motion.lengths[n - 1]);
        let t_last = motion.start + (n - 1) as f64 * t;
        let mut margin = f64::INFINITY;
        let mut first_contact: Option<f64> = None;
        let mut note = |tc: f64, room: f64| {
            margin = margin.min(room);
            if room <= 0.0 {
                first_contact = Some(first_contact.map_or(tc, |f: f64| f.min(tc)));
            }
        };
        let room = |w: &Window, s: f64| {
            if s < w.length_start {
                w.length_start - s
            } else if s > w.length_end {
                s - w.length_end
            } else {
                -(s - w.length_start).min(w.length_end - s)
            }
        };
        for w in &self.windows {
            // Resting at the first length: instants start - j T, j >= 1, inside [t_start, t_end].
            let j_max = ((motion.start - w.t_start) / t + 1e-9).floor();
            let j_min = ((motion.start - w.t_end) / t - 1e-9).ceil().max(1.0);
            if j_max >= j_min {
                note(motion.start - j_max * t, room(w, first));
            }
            // Resting at the last length: instants t_last + j T, j >= 1.
            let j_min = ((w.t_start - t_last) / t - 1e-9).ceil().max(1.0);
            let j_max = ((w.t_end - t_last) / t + 1e-9).floor();
            if j_max >= j_min {
                note(t_last + j_min * t, room(w, last));
            }
        }
        for (k, &s) in motion.lengths.iter().enumerate() {
            let tk = motion.start + k as f64 * t;
            for w in &self.windows {
                if w.t_start <= tk && tk <= w.t_end {
                    note(tk, room(w, s));
                }
            }
        }
        // A contact is a point in a closed window (room <= 0).
        Ok(Assessment { clear: first_contact.is_none(), margin, first_contact, swept: None })
    }

    fn path(&self) -> Option<&Polyline> {
        None
    }

    fn settles_at(&self) -> f64 {
        self.windows.iter().map(|w| w.t_end).fold(f64::NEG_INFINITY, f64::max)
    }

    fn detour_radius(&self) -> f64 {
        0.0
    }

    fn settled_centre(&self) -> Option<Vector3<f64>> {
        None
    }
}
