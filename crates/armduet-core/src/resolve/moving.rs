//! Robot 1 of the thesis: another robot on its timed track, judged by the
//! swept check between servo instants.

use nalgebra::Vector3;

use super::occupancy::{Assessment, Motion, Occupancy, Window};
use crate::collide::{detect_swept, CollisionMap, Polyline, Track, TIME_COINCIDENT};
use crate::error::{Error, Result};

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

/// How far inside the demanded distance (m) an instant's distance must be
/// for [`Occupancy::contact_instant`] to call it a contact (see there).
const CONTACT_TOLERANCE: f64 = 1e-6;

/// `track` sampled at a + k `period`, k = 0 ..= (b - a) / period, when those
/// instants are its own sample times (or fall where it rests); None when its
/// grid differs, since resampling would cut corners off its chords.
fn clip(track: &Track, a: f64, b: f64, period: f64) -> Option<Track> {
    let same_period = (track.period() - period).abs() <= TIME_COINCIDENT * period;
    let phase = (a - track.start()) / period;
    if !same_period || (phase - phase.round()).abs() > 1e-6 {
        return None;
    }
    let count = ((b - a) / period + 1e-9).floor() as usize + 1;
    let positions = (0..count).map(|k| track.position_at(a + k as f64 * period)).collect();
    Track::new(positions, period, a).ok()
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
        // A motion judged on a bounded span: both tracks cut to it (on the
        // shared servo grid the cut tracks have the same chords, so this is
        // the full check restricted to the span).
        let clipped = motion.span().and_then(|(from, until)| {
            let a = if from.is_finite() { from } else { mover.start().min(self.track.start()) };
            let b = if until.is_finite() { until } else { mover.end().max(self.track.end()) };
            Some((clip(&self.track, a, b, motion.period)?, clip(&mover, a, b, motion.period)?))
        });
        let (obstacle, mover) = match &clipped {
            Some((o, m)) => (o, m),
            None => (&self.track, &mover),
        };
        let swept = detect_swept(obstacle, mover, self.radius, self.mover_radius, self.deviation, motion.deviation)?;
        let margin = swept.min_margin - self.clearance;
        // Swept contacts are below r1 + r2 + deviations; the clearance is
        // demanded on top, so a positive margin below it also fails.
        let first_contact =
            swept.contacts.first().map(|c| c.start).or(if margin < 0.0 { Some(swept.min_distance_time) } else { None });
        Ok(Assessment { clear: margin >= 0.0, margin, first_contact, swept: Some(swept) })
    }

    fn contact_instant(&self, motion: &Motion<'_>, hint: f64) -> Option<f64> {
        let period = motion.period;
        let count_m = motion.centres.len();
        if count_m == 0 || (self.track.period() - period).abs() > TIME_COINCIDENT * period {
            return None;
        }
        // The instants `assess` judges: the span the motion is clipped to,
        // else both tracks whole (the union of their sample times, which is
        // one grid when their phases agree).
        let mover_end = motion.start + (count_m - 1) as f64 * period;
        let (from, until) = motion.span().unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        let a = if from.is_finite() { from } else { motion.start.min(self.track.start()) };
        let b = if until.is_finite() { until } else { mover_end.max(self.track.end()) };
        let offset = |start: f64| {
            let phase = (a - start) / period;
            ((phase - phase.round()).abs() <= 1e-6).then(|| phase.round() as i64)
        };
        let (Some(off_m), Some(off_o)) = (offset(motion.start), offset(self.track.start())) else { return None };
        if b < a {
            return None;
        }
        let count = ((b - a) / period + 1e-9).floor() as i64 + 1;
        let obstacle = self.track.positions();
        let last_m = count_m as i64 - 1;
        let last_o = obstacle.len() as i64 - 1;
        // What `assess` demands of the smallest distance, less 1 µm so that a
        // distance at an instant that rounding or an interpolated sample
        // (the clipped tracks allow a phase error of 1e-6 of a period, well
        // under 1 µm at a few m/s) might put on the other side never rejects
        // a wait the full check would accept.
        let reach = self.radius_sum() + self.deviation + motion.deviation + self.clearance - CONTACT_TOLERANCE;
        if reach <= 0.0 {
            return None;
        }
        let reach2 = reach * reach;
        let touches = |k: i64| {
            let pm = motion.centres[(k + off_m).clamp(0, last_m) as usize];
            let po = obstacle[(k + off_o).clamp(0, last_o) as usize];
            (pm - po).norm_squared() < reach2
        };
        let at = |k: i64| a + k as f64 * period;
        // The last contact's instant, and the next one: a wait one period
        // longer meets the obstacle one period later at the same point of
        // its path, where the obstacle has moved little.
        let h = ((hint - a) / period).round();
        if h.is_finite() {
            for k in [h as i64 + 1, h as i64] {
                if (0..count).contains(&k) && touches(k) {
                    return Some(at(k));
                }
            }
        }
        (0..count).find(|&k| touches(k)).map(at)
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
