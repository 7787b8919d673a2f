//! Wrist spheres on two tracks (thesis Sections 2.4-2.5): distances on the
//! common time grid, the swept check between instants, and chord-deviation
//! bounds.

use armduet_core::collide::{
    chord_deviation as core_chord_deviation, chord_deviation_from_samples as core_chord_from_samples, detect,
    detect_swept as core_detect_swept, GridInstant, Track,
};
use numpy::{IntoPyArray, PyArray1, PyArrayDyn};
use pyo3::prelude::*;

use super::{points, renamed};
use crate::convert::output;
use crate::errors::guard;

/// What `detect_spheres` returns (see there for the keys).
#[derive(IntoPyObject)]
pub(crate) struct SphereDetection<'py> {
    times: Bound<'py, PyArrayDyn<f64>>,
    distances: Bound<'py, PyArray1<f64>>,
    index_a: Bound<'py, PyArray1<i64>>,
    index_b: Bound<'py, PyArray1<i64>>,
    radius_sum: f64,
    collides: bool,
    first_collision_index: Option<usize>,
    first_collision_time: Option<f64>,
    last_collision_index: Option<usize>,
    last_collision_time: Option<f64>,
    min_margin: f64,
    min_margin_index: usize,
    min_margin_time: f64,
}

/// What `detect_swept` returns (see there for the keys).
#[derive(IntoPyObject)]
pub(crate) struct SweptDetection<'py> {
    clearance: f64,
    min_distance: f64,
    min_distance_time: f64,
    min_margin: f64,
    collides: bool,
    contacts: Bound<'py, PyArrayDyn<f64>>,
}

fn tracks(
    centres_a: &Bound<'_, PyAny>,
    period_a: f64,
    start_a: f64,
    centres_b: &Bound<'_, PyAny>,
    period_b: f64,
    start_b: f64,
) -> PyResult<(Track, Track)> {
    let a = Track::new(points("centres_a", centres_a)?, period_a, start_a)
        .map_err(|e| renamed(e, &[("positions", "centres_a"), ("period", "period_a"), ("start", "start_a")]))?;
    let b = Track::new(points("centres_b", centres_b)?, period_b, start_b)
        .map_err(|e| renamed(e, &[("positions", "centres_b"), ("period", "period_b"), ("start", "start_b")]))?;
    Ok((a, b))
}

const RADII: &[(&str, &str)] =
    &[("r_a", "radius_a"), ("r_b", "radius_b"), ("deviation_a", "deviation_a"), ("deviation_b", "deviation_b")];

/// Wrist-sphere distances at every instant of the common time grid of two
/// tracks (Sections 2.4-2.5).
///
/// centres_a (N, 3), centres_b (M, 3): sphere centres (m, world frame) at
/// times start + i period (s; period > 0). radius_a, radius_b (m, > 0).
/// The grid is the union of both tracks' sample times (coincident within
/// 1e-9 of the shorter period merged); a track is interpolated linearly
/// between its samples and rests at its first/last centre outside its span.
/// A collision is a distance strictly below radius_a + radius_b.
///
/// Returns a dict: times (G,) s; distances (G,) m; index_a, index_b (G,)
/// int, the track's own sample at that instant or -1 where interpolated;
/// radius_sum (m); collides (bool); first_collision_index,
/// first_collision_time, last_collision_index, last_collision_time (int, s,
/// or None); min_margin (m, distance - radius_sum, negative when
/// colliding); min_margin_index; min_margin_time (s).
#[pyfunction]
#[pyo3(signature = (centres_a, period_a, start_a, centres_b, period_b, start_b, radius_a, radius_b))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn detect_spheres<'py>(
    py: Python<'py>,
    centres_a: &Bound<'py, PyAny>,
    period_a: f64,
    start_a: f64,
    centres_b: &Bound<'py, PyAny>,
    period_b: f64,
    start_b: f64,
    radius_a: f64,
    radius_b: f64,
) -> PyResult<SphereDetection<'py>> {
    guard(|| {
        let (a, b) = tracks(centres_a, period_a, start_a, centres_b, period_b, start_b)?;
        let det = py.detach(|| detect(&a, &b, radius_a, radius_b)).map_err(|e| renamed(e, RADII))?;
        let g = det.grid.len();
        let own = |f: fn(&GridInstant) -> Option<usize>| -> Vec<i64> {
            det.grid.iter().map(|x| f(x).map_or(-1, |i| i as i64)).collect()
        };
        Ok(SphereDetection {
            times: output(py, true, g, &[], det.grid.iter().map(|x| x.time).collect()),
            distances: det.distances.clone().into_pyarray(py),
            index_a: own(|x| x.index_a).into_pyarray(py),
            index_b: own(|x| x.index_b).into_pyarray(py),
            radius_sum: det.radius_sum,
            collides: det.collides(),
            first_collision_index: det.first_collision,
            first_collision_time: det.first_collision_time(),
            last_collision_index: det.last_collision,
            last_collision_time: det.last_collision_time(),
            min_margin: det.min_margin,
            min_margin_index: det.min_margin_index,
            min_margin_time: det.min_margin_time(),
        })
    })
}

/// The continuous check between instants: both centres move on chords
/// between consecutive grid instants (see `detect_spheres` for the grid),
/// the closest approach is found in closed form, and the radii are enlarged
/// by deviation_a, deviation_b (m, >= 0), bounds on how far each true path
/// strays from its chords (see `chord_deviation`).
///
/// Inputs as `detect_spheres` (m, s), plus the deviations.
///
/// Returns a dict: clearance (m, radius_a + radius_b + deviation_a +
/// deviation_b); min_distance (m, chord model); min_distance_time (s);
/// min_margin (m, min_distance - clearance; >= 0 guarantees no collision);
/// collides (bool); contacts (K, 2) array of [start, end] times (s) of the
/// maximal intervals with distance below the clearance.
#[pyfunction]
#[pyo3(signature = (centres_a, period_a, start_a, centres_b, period_b, start_b, radius_a, radius_b, deviation_a = 0.0, deviation_b = 0.0))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn detect_swept<'py>(
    py: Python<'py>,
    centres_a: &Bound<'py, PyAny>,
    period_a: f64,
    start_a: f64,
    centres_b: &Bound<'py, PyAny>,
    period_b: f64,
    start_b: f64,
    radius_a: f64,
    radius_b: f64,
    deviation_a: f64,
    deviation_b: f64,
) -> PyResult<SweptDetection<'py>> {
    guard(|| {
        let (a, b) = tracks(centres_a, period_a, start_a, centres_b, period_b, start_b)?;
        let s = py
            .detach(|| core_detect_swept(&a, &b, radius_a, radius_b, deviation_a, deviation_b))
            .map_err(|e| renamed(e, RADII))?;
        let c: Vec<f64> = s.contacts.iter().flat_map(|c| [c.start, c.end]).collect();
        Ok(SweptDetection {
            clearance: s.clearance,
            min_distance: s.min_distance,
            min_distance_time: s.min_distance_time,
            min_margin: s.min_margin,
            collides: s.collides(),
            contacts: output(py, true, s.contacts.len(), &[2], c),
        })
    })
}

/// Bound (m) on how far a path strays from the chord between two samples
/// one `period` (s, > 0) apart when its acceleration norm is at most
/// `max_accel` (m/s^2, >= 0): period^2 / 8 * max_accel.
#[pyfunction]
pub(crate) fn chord_deviation(period: f64, max_accel: f64) -> PyResult<f64> {
    guard(|| core_chord_deviation(period, max_accel).map_err(|e| renamed(e, &[("max_acceleration", "max_accel")])))
}

/// `chord_deviation` (m) from sampled accelerations (N, 3) (m/s^2, one per
/// servo instant, e.g. a trajectory's `vdot`) and a jerk bound `max_jerk`
/// (m/s^3, >= 0) limiting how far the acceleration exceeds its samples in
/// between; max_jerk = 0 trusts the samples as the supremum.
#[pyfunction]
pub(crate) fn chord_deviation_from_samples(
    period: f64,
    accelerations: &Bound<'_, PyAny>,
    max_jerk: f64,
) -> PyResult<f64> {
    guard(|| {
        let acc = points("accelerations", accelerations)?;
        core_chord_from_samples(period, &acc, max_jerk).map_err(|e| renamed(e, &[]))
    })
}
