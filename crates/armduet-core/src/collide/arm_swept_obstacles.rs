//! The whole-arm check between servo instants against fixed obstacles: one arm's track, every part against every shape, refined where the bounds cannot decide.

use super::arm::may_beat;
use super::motion::{lerp_capsule, ArmTrack};
use super::separation::capsule_shape_distance;
use super::shape::Shape;
use super::{check_length, TIME_COINCIDENT};
use crate::error::Result;

use super::arm_swept::*;

/// Checks an arm against fixed obstacles continuously in time, as
/// [`detect_swept_arms`] with the obstacles at rest (their chord and
/// deviation 0). Parts fixed to the base (frame 0) are not checked.
/// `closest` and the contacts name (part, obstacle).
///
/// # Errors
/// As [`detect_swept_arms`].
pub fn detect_swept_obstacles(track: &ArmTrack, obstacles: &[Shape], clearance: f64) -> Result<ArmSweptDetection> {
    check_length("clearance", clearance, false, "m")?;
    let s = track.samples();
    let parts = s.part_count();
    let frames = s.part_frames();
    let merge = TIME_COINCIDENT * track.period();
    let mut refiner = Refiner { clearance, lower_bound: f64::INFINITY, leaves: Vec::new() };
    let mut min = (f64::INFINITY, track.start(), (0, 0));
    let balls: Vec<Option<(nalgebra::Vector3<f64>, f64)>> = obstacles.iter().map(Shape::bounding_ball).collect();
    let at_instant = |l: usize, min: &mut (f64, f64, (usize, usize))| {
        for (p, c) in s.at(l).iter().enumerate() {
            if frames[p] == 0 {
                continue;
            }
            for (o, obstacle) in obstacles.iter().enumerate() {
                let d = capsule_shape_distance(c, obstacle);
                if d < min.0 {
                    *min = (d, track.sample_time(l), (p, o));
                }
            }
        }
    };
    at_instant(0, &mut min);
    if s.len() == 1 {
        for (p, c) in s.at(0).iter().enumerate().filter(|(p, _)| frames[*p] != 0) {
            for (o, obstacle) in obstacles.iter().enumerate() {
                let d = capsule_shape_distance(c, obstacle);
                refiner.lower_bound = refiner.lower_bound.min(d);
                if d < clearance {
                    refiner.leaves.push((track.start(), track.start(), p, o, d));
                }
            }
        }
    }
    for l in 1..s.len() {
        at_instant(l, &mut min);
        let (c0s, c1s) = (s.at(l - 1), s.at(l));
        let (t0, t1) = (track.sample_time(l - 1), track.sample_time(l));
        for p in 0..parts {
            if frames[p] == 0 {
                continue;
            }
            let (c0, c1) = (c0s[p], c1s[p]);
            let (chord, dev) = (s.chord(l - 1, p), s.deviation(l - 1, p));
            for (o, obstacle) in obstacles.iter().enumerate() {
                if let Some((m, r)) = balls[o] {
                    let (mc, rc) = (c0.centre(), c0.bounding_radius() + chord + dev);
                    if !may_beat(&mc, rc, &m, r, clearance) {
                        refiner.screened(&mc, rc, &m, r);
                        continue;
                    }
                }
                let d0 = capsule_shape_distance(&c0, obstacle);
                let d1 = capsule_shape_distance(&c1, obstacle);
                let mut dist = |tau: f64| capsule_shape_distance(&lerp_capsule(&c0, &c1, tau), obstacle);
                refiner.refine((p, o), (t0, t1), (0.0, 1.0), (d0, d1), chord, dev, 0, &mut dist);
            }
        }
    }
    let (lower_bound, contacts) = refiner.contacts(merge);
    let lower_bound = lower_bound.min(min.0);
    Ok(ArmSweptDetection {
        clearance,
        min_distance: min.0,
        min_distance_time: min.1,
        closest: min.2,
        lower_bound,
        contacts,
    })
}
