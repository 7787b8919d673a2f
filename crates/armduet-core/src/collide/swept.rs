//! The collision check between servo instants.
//!
//! Between two consecutive instants of the common grid ([`super::track`])
//! both sphere centres move on chords, so their difference is
//! r(tau) = r0 + tau (r1 - r0), tau in [0, 1], and |r(tau)|^2 is a quadratic
//! in time whose minimum and whose crossings of the clearance are closed
//! forms. The true hand path strays from the chord by at most a `deviation`
//! per track (see [`chord_deviation`]); both deviations are added to the radii,
//! so a contact of the true paths is always reported.

use nalgebra::Vector3;

use super::distance::{line_sphere_raw, point_segment};
use super::track::{common_grid, Track};
use super::{check_length, check_points, TIME_COINCIDENT};
use crate::error::{Error, Result};

/// A closed time interval [start, end] (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeInterval {
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
}

/// Result of the continuous check of two sphere tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct SweptDetection {
    /// r_a + r_b + deviation_a + deviation_b (m): the centre distance below
    /// which a collision of the true paths cannot be excluded.
    pub clearance: f64,
    /// Smallest centre distance of the chord model over the whole grid (m).
    pub min_distance: f64,
    /// When it occurs (s); the earliest such time if several tie.
    pub min_distance_time: f64,
    /// min_distance - clearance (m); >= 0 guarantees no collision of the
    /// true paths between the first and the last grid instant.
    pub min_margin: f64,
    /// Maximal time intervals, in order, on which the chord-model distance is
    /// below the clearance (closures of the open sets). Limited to the grid's
    /// span: before it and after it both robots rest, so a contact at the
    /// first (last) instant extends to all earlier (later) times.
    pub contacts: Vec<TimeInterval>,
}

impl SweptDetection {
    /// True if a collision cannot be excluded.
    pub fn collides(&self) -> bool {
        !self.contacts.is_empty()
    }
}

/// Checks two sphere tracks continuously in time: the closest approach of the
/// chord model and every interval with centre distance below
/// r_a + r_b + deviation_a + deviation_b (all m, radii > 0, deviations >= 0).
///
/// # Errors
/// [`Error::InvalidParameter`] or [`Error::NonFinite`] for a radius that is
/// not positive and finite or a deviation that is negative or not finite.
pub fn detect_swept(
    a: &Track,
    b: &Track,
    r_a: f64,
    r_b: f64,
    deviation_a: f64,
    deviation_b: f64,
) -> Result<SweptDetection> {
    check_length("r_a", r_a, true, "m")?;
    check_length("r_b", r_b, true, "m")?;
    check_length("deviation_a", deviation_a, false, "m")?;
    check_length("deviation_b", deviation_b, false, "m")?;
    let clearance = r_a + r_b + deviation_a + deviation_b;
    let merge = TIME_COINCIDENT * a.period().min(b.period());
    let grid = common_grid(a, b);
    let rel = |i: usize| {
        let g = &grid[i];
        a.position_at_instant(g.time, g.index_a) - b.position_at_instant(g.time, g.index_b)
    };
    let mut r0 = rel(0);
    let mut min_distance = r0.norm();
    let mut min_time = grid[0].time;
    let mut contacts: Vec<TimeInterval> = Vec::new();
    if grid.len() == 1 && min_distance < clearance {
        contacts.push(TimeInterval { start: min_time, end: min_time });
    }
    let origin = Vector3::zeros();
    for j in 1..grid.len() {
        let (t0, t1) = (grid[j - 1].time, grid[j].time);
        let r1 = rel(j);
        let at = |tau: f64| if tau >= 1.0 { t1 } else { t0 + tau * (t1 - t0) };
        let (dist, tau) = point_segment(&origin, &r0, &r1);
        if dist < min_distance {
            min_distance = dist;
            min_time = at(tau);
        }
        let e = r1 - r0;
        let ee = e.norm_squared();
        let inside = if dist >= clearance {
            None
        } else if ee == 0.0 {
            (r0.norm() < clearance).then_some((0.0, 1.0))
        } else {
            // The open set |r(tau)| < clearance is (lo, hi) from eq. (4.29)'s
            // quadratic in tau; a double root (touching) is no contact.
            line_sphere_raw(&r0, &r1, &e, ee, &origin, clearance)
                .filter(|&(lo, hi)| lo < hi && hi > 0.0 && lo < 1.0)
                .map(|(lo, hi)| (lo.max(0.0), hi.min(1.0)))
        };
        if let Some((lo, hi)) = inside {
            let (s, f) = (if lo <= 0.0 { t0 } else { at(lo) }, at(hi));
            match contacts.last_mut() {
                Some(last) if s - last.end <= merge => last.end = f,
                _ => contacts.push(TimeInterval { start: s, end: f }),
            }
        }
        r0 = r1;
    }
    Ok(SweptDetection {
        clearance,
        min_distance,
        min_distance_time: min_time,
        min_margin: min_distance - clearance,
        contacts,
    })
}

/// Bound (m) on how far a twice-differentiable path strays from the chord
/// between two samples one `period` T (s) apart, when its acceleration is at
/// most `max_acceleration` (m/s^2) in norm: T^2 / 8 * max_acceleration.
///
/// The chord error e(t) vanishes at both samples, and
/// e(t) = -int G(t, s) p''(s) ds with a Peano kernel G >= 0 whose integral is
/// (t - t0)(t1 - t) / 2 <= T^2 / 8; so |e(t)| <= T^2 / 8 * sup |p''| for a
/// vector path, not only per component.
///
/// # Errors
/// [`Error::InvalidParameter`] or [`Error::NonFinite`] for a period that is
/// not positive or an acceleration that is negative or not finite.
pub fn chord_deviation(period: f64, max_acceleration: f64) -> Result<f64> {
    check_length("period", period, true, "s")?;
    check_length("max_acceleration", max_acceleration, false, "m/s^2")?;
    Ok(period * period / 8.0 * max_acceleration)
}

/// [`chord_deviation`] from sampled accelerations (m/s^2, world frame, one per
/// servo instant, e.g. the planner's vdot) and a jerk bound `max_jerk`
/// (m/s^3, >= 0) that limits how much the acceleration can exceed its samples
/// in between: on [t_i, t_i+1] the acceleration norm is at most
/// (|a_i| + |a_i+1| + max_jerk T) / 2, and the largest of these enters the bound.
/// With `max_jerk` = 0 the samples are trusted as the supremum. A single
/// sample gives |a_0| + max_jerk T.
///
/// # Errors
/// As [`chord_deviation`]; [`Error::InvalidParameter`] for no samples.
pub fn chord_deviation_from_samples(period: f64, accelerations: &[Vector3<f64>], max_jerk: f64) -> Result<f64> {
    check_length("period", period, true, "s")?;
    check_length("max_jerk", max_jerk, false, "m/s^3")?;
    if accelerations.is_empty() {
        return Err(Error::InvalidParameter {
            name: "accelerations".into(),
            detail: "is empty; at least one sample is required".into(),
        });
    }
    check_points("accelerations", accelerations)?;
    let sup = if accelerations.len() == 1 {
        accelerations[0].norm() + max_jerk * period
    } else {
        accelerations.windows(2).map(|w| (w[0].norm() + w[1].norm() + max_jerk * period) / 2.0).fold(0.0, f64::max)
    };
    Ok(period * period / 8.0 * sup)
}

/// [`chord_deviation_from_samples`] with the jerk bound taken from the samples
/// themselves: the largest finite-difference jerk |a_i+1 - a_i| / T between
/// consecutive accelerations (m/s^2, one per servo instant; 0 for a single
/// sample). The bound the conflict resolution and the Python layer use for a
/// planned trajectory's hand.
///
/// # Errors
/// As [`chord_deviation_from_samples`].
pub fn chord_deviation_of_accelerations(period: f64, accelerations: &[Vector3<f64>]) -> Result<f64> {
    let jerk = accelerations.windows(2).map(|w| (w[1] - w[0]).norm() / period).fold(0.0, f64::max);
    chord_deviation_from_samples(period, accelerations, jerk)
}
