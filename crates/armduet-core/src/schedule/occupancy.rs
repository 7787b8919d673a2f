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
    pub fn new(track: Track, path: Polyline, radius: f64, deviation: f64, mover_radius: f64, clearance: f64) -> Result<Self> {
        for (name, v, positive) in [("radius", radius, true), ("mover_radius", mover_radius, true), ("deviation", deviation, false), ("clearance", clearance, false)] {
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
        let swept = detect_swept(&self.track, &mover, self.radius, self.mover_radius, self.deviation, motion.deviation)?;
        let margin = swept.min_margin - self.clearance;
        // Swept contacts are below r1 + r2 + deviations; the clearance is
        // demanded on top, so a positive margin below it also fails.
        let first_contact = swept.contacts.first().map(|c| c.start).or(if margin < 0.0 { Some(swept.min_distance_time) } else { None });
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
            return Err(Error::InvalidParameter { name: "windows".into(), detail: "is empty; give at least one collision window".into() });
        }
        for (i, w) in windows.iter().enumerate() {
            let finite = [w.t_start, w.t_end, w.length_start, w.length_end].iter().all(|v| v.is_finite());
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
        let mut margin = f64::INFINITY;
        let mut first_contact = None;
        let n = motion.lengths.len();
        // The robot rests at its last length after its end; check until every window is over.
        let horizon = self.windows.iter().map(|w| w.t_end).fold(f64::NEG_INFINITY, f64::max);
        let extra = (((horizon - motion.start) / motion.period).ceil().max(0.0) as usize + 1).saturating_sub(n);
        for k in 0..n + extra {
            let t = motion.start + k as f64 * motion.period;
            let s = motion.lengths[k.min(n - 1)];
            for w in &self.windows {
                if w.t_start <= t && t <= w.t_end {
                    let room = if s < w.length_start { w.length_start - s } else if s > w.length_end { s - w.length_end } else { -(s - w.length_start).min(w.length_end - s) };
                    margin = margin.min(room);
                    if w.contains(t, s) && first_contact.is_none() {
                        first_contact = Some(t);
                    }
                }
            }
        }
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
