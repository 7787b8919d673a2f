//! Wrist-sphere collision geometry for Python (thesis Sections 2.4-2.5 and
//! 4.2-4.3): detection on the common time grid, the swept check, chord
//! deviation bounds, the collision map, and via points around a stationary
//! robot. Conversions and error mapping only; every algorithm lives in
//! `armduet_core::collide`.
//!
//! Units: m, s, rad. Point sets are numpy arrays of shape (N, 3).

use armduet_core::collide::stationary::{
    corner_angle as core_corner_angle, via_count_curve_deviation, via_count_path_deviation,
};
use armduet_core::collide::{
    chord_deviation as core_chord_deviation, chord_deviation_from_samples as core_chord_from_samples, detect,
    detect_swept as core_detect_swept, CollisionMap, Crossing, Detour, Measure, Plane, Polyline, StationaryProblem,
    Track,
};
use armduet_core::error::Error;
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyArray1, PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{array, output, vec3};
use crate::errors::{guard, to_py, InvalidInputError};

type V3 = Vector3<f64>;

/// Core errors with the core's argument names replaced by the binding's
/// (`positions` -> `centres_a`, `r_a` -> `radius_a`, ...); names with an
/// index suffix (`positions[3][1]`) keep the suffix.
fn renamed(err: Error, names: &[(&str, &'static str)]) -> PyErr {
    let err = match err {
        Error::NonFinite { name, index, value } => {
            let name = names.iter().find(|(from, _)| *from == name).map_or(name, |(_, to)| *to);
            Error::NonFinite { name, index, value }
        }
        Error::InvalidParameter { name, detail } => {
            let name = names
                .iter()
                .find_map(|(from, to)| {
                    let rest = name.strip_prefix(from)?;
                    (rest.is_empty() || rest.starts_with('[')).then(|| format!("{to}{rest}"))
                })
                .unwrap_or(name);
            Error::InvalidParameter { name, detail }
        }
        other => other,
    };
    to_py(err, None)
}

/// Reads an (N, 3) array of points (m), N >= 0; NaN or infinity is named by row.
pub(crate) fn points(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<V3>> {
    let a = array(obj)?;
    let view = a.as_array();
    let shape = view.shape().to_vec();
    if !matches!(shape.as_slice(), [_, 3]) {
        return Err(InvalidInputError::new_err(format!("{name} has shape {shape:?}; expected (N, 3)")));
    }
    let data = flat(&a);
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        let err = Error::NonFinite { name, index: i % 3, value: data[i] };
        return Err(to_py(err, Some(format!("row {}", i / 3))));
    }
    Ok(data.chunks_exact(3).map(V3::from_column_slice).collect())
}

/// Reads a 1-D array of values (m).
fn values(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let a = array(obj)?;
    let view = a.as_array();
    if view.ndim() != 1 {
        return Err(InvalidInputError::new_err(format!("{name} has shape {:?}; expected (N,)", view.shape())));
    }
    Ok(flat(&a))
}

/// The elements in C order; a straight copy for a contiguous array (iterating
/// a dynamic-dimension view costs ~10 ns per element).
fn flat(a: &PyReadonlyArrayDyn<'_, f64>) -> Vec<f64> {
    match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    }
}

fn rows3<'py>(py: Python<'py>, v: &[V3]) -> Bound<'py, PyArrayDyn<f64>> {
    output(py, true, v.len(), &[3], v.iter().flat_map(|x| [x.x, x.y, x.z]).collect())
}

fn arr3<'py>(py: Python<'py>, v: &V3) -> Bound<'py, PyArray1<f64>> {
    vec![v.x, v.y, v.z].into_pyarray(py)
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
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let (a, b) = tracks(centres_a, period_a, start_a, centres_b, period_b, start_b)?;
        let det = py.detach(|| detect(&a, &b, radius_a, radius_b)).map_err(|e| renamed(e, RADII))?;
        let d = PyDict::new(py);
        let g = det.grid.len();
        d.set_item("times", output(py, true, g, &[], det.grid.iter().map(|x| x.time).collect()))?;
        d.set_item("distances", det.distances.clone().into_pyarray(py))?;
        let own = |f: fn(&armduet_core::collide::GridInstant) -> Option<usize>| -> Vec<i64> {
            det.grid.iter().map(|x| f(x).map_or(-1, |i| i as i64)).collect()
        };
        d.set_item("index_a", own(|x| x.index_a).into_pyarray(py))?;
        d.set_item("index_b", own(|x| x.index_b).into_pyarray(py))?;
        d.set_item("radius_sum", det.radius_sum)?;
        d.set_item("collides", det.collides())?;
        d.set_item("first_collision_index", det.first_collision)?;
        d.set_item("first_collision_time", det.first_collision_time())?;
        d.set_item("last_collision_index", det.last_collision)?;
        d.set_item("last_collision_time", det.last_collision_time())?;
        d.set_item("min_margin", det.min_margin)?;
        d.set_item("min_margin_index", det.min_margin_index)?;
        d.set_item("min_margin_time", det.min_margin_time())?;
        Ok(d)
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
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let (a, b) = tracks(centres_a, period_a, start_a, centres_b, period_b, start_b)?;
        let s = py
            .detach(|| core_detect_swept(&a, &b, radius_a, radius_b, deviation_a, deviation_b))
            .map_err(|e| renamed(e, RADII))?;
        let d = PyDict::new(py);
        d.set_item("clearance", s.clearance)?;
        d.set_item("min_distance", s.min_distance)?;
        d.set_item("min_distance_time", s.min_distance_time)?;
        d.set_item("min_margin", s.min_margin)?;
        d.set_item("collides", s.collides())?;
        let c: Vec<f64> = s.contacts.iter().flat_map(|c| [c.start, c.end]).collect();
        d.set_item("contacts", output(py, true, s.contacts.len(), &[2], c))?;
        Ok(d)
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

/// The collision map of Section 4.3.3 (eq. 4.29): at each servo instant k of
/// robot 1, the traveled-length intervals of robot 2's path within the
/// radius sum of robot 1's sphere centre, grouped into regions (connected
/// components in the time-length plane) with bounding windows.
///
/// Lengths are m of traveled length along robot 2's path (0 at its first
/// vertex). Intervals are closed: a touching point is a zero-width interval.
#[pyclass(module = "armduet._core", name = "CollisionMap", frozen)]
#[derive(Debug)]
pub(crate) struct PyCollisionMap {
    inner: CollisionMap,
}

#[pymethods]
impl PyCollisionMap {
    /// Every interval as an (n, 4) array of rows [k, lo, hi, region]
    /// (k servo instant, lo/hi in m along robot 2's path, region an index
    /// into `regions`), ordered by k and then by length.
    #[getter]
    fn intervals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let iv = self.inner.intervals();
        let data = iv.iter().flat_map(|i| [i.k as f64, i.lo, i.hi, i.region as f64]).collect();
        output(py, true, iv.len(), &[4], data)
    }

    /// The regions as a list of dicts: k_start, k_end (servo instants),
    /// length_start, length_end (m), intervals (count), ordered by first
    /// instant and then by length.
    #[getter]
    fn regions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        guard(|| {
            let out = PyList::empty(py);
            for r in self.inner.regions() {
                let d = PyDict::new(py);
                d.set_item("k_start", r.k_start)?;
                d.set_item("k_end", r.k_end)?;
                d.set_item("length_start", r.length_start)?;
                d.set_item("length_end", r.length_end)?;
                d.set_item("intervals", r.intervals)?;
                out.append(d)?;
            }
            Ok(out)
        })
    }

    /// The regions' bounding windows (Fig. 4.9) as an (R, 4) array of rows
    /// [k_s, k_e, l_s, l_e] (instants, m).
    #[getter]
    fn windows<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let r = self.inner.regions();
        let data = r.iter().flat_map(|w| [w.k_start as f64, w.k_end as f64, w.length_start, w.length_end]).collect();
        output(py, true, r.len(), &[4], data)
    }

    /// Length l_f of robot 2's path (m).
    #[getter]
    fn path_length(&self) -> f64 {
        self.inner.total_length()
    }

    /// r1 + r2 (m).
    #[getter]
    fn radius_sum(&self) -> f64 {
        self.inner.radius_sum()
    }

    /// Number of servo instants K + 1.
    #[getter]
    fn steps(&self) -> usize {
        self.inner.steps()
    }

    /// Robot 2's traveled-length curve `lengths` (m, shape (K+1,), one value
    /// per servo instant of robot 1; past either end that robot rests)
    /// against the map.
    ///
    /// Returns a dict: touches (bool, the curve lies in some closed
    /// interval); enters (bool, strictly inside, depth > 0);
    /// first_contact_k, first_contact_length (int, m, or None); regions
    /// (list of region indices touched); contacts (C, 4) array of rows
    /// [k, length, region, depth] (depth in m from the nearer interval end).
    fn check_curve<'py>(&self, py: Python<'py>, lengths: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let s = values("lengths", lengths)?;
            let c = py.detach(|| self.inner.check_curve(&s)).map_err(|e| renamed(e, &[]))?;
            let d = PyDict::new(py);
            d.set_item("touches", !c.is_clear())?;
            d.set_item("enters", c.enters())?;
            d.set_item("first_contact_k", c.first().map(|x| x.k))?;
            d.set_item("first_contact_length", c.first().map(|x| x.length))?;
            d.set_item("regions", c.regions())?;
            let data = c.contacts.iter().flat_map(|x| [x.k as f64, x.length, x.region as f64, x.depth]).collect();
            d.set_item("contacts", output(py, true, c.contacts.len(), &[4], data))?;
            Ok(d)
        })
    }

    /// The map as JSON-ready plain Python data: radius_sum (m), path_length
    /// (m), steps, intervals (list of [k, lo, hi, region]), regions (list of
    /// dicts as `regions`), windows (list of [k_s, k_e, l_s, l_e]).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let d = PyDict::new(py);
            d.set_item("radius_sum", self.inner.radius_sum())?;
            d.set_item("path_length", self.inner.total_length())?;
            d.set_item("steps", self.inner.steps())?;
            let iv = PyList::empty(py);
            for i in self.inner.intervals() {
                iv.append((i.k, i.lo, i.hi, i.region).into_pyobject(py)?.to_list())?;
            }
            d.set_item("intervals", iv)?;
            d.set_item("regions", self.regions(py)?)?;
            let w = PyList::empty(py);
            for r in self.inner.regions() {
                w.append((r.k_start, r.k_end, r.length_start, r.length_end).into_pyobject(py)?.to_list())?;
            }
            d.set_item("windows", w)?;
            Ok(d)
        })
    }

    fn __len__(&self) -> usize {
        self.inner.intervals().len()
    }

    fn __repr__(&self) -> String {
        format!(
            "CollisionMap({} instants, {} intervals, {} region(s), path length {:.6} m, radius sum {} m)",
            self.inner.steps(),
            self.inner.intervals().len(),
            self.inner.regions().len(),
            self.inner.total_length(),
            self.inner.radius_sum()
        )
    }
}

/// The collision map (Section 4.3.3) of robot 1's sphere centres
/// `centres` (K+1, 3) (m, one per servo instant) against robot 2's path
/// through `path_vertices` (V, 3) (m, straight segments, V >= 1), for
/// `radius_sum` = r1 + r2 (m, > 0). Returns a `CollisionMap`.
#[pyfunction]
pub(crate) fn collision_map(
    py: Python<'_>,
    centres: &Bound<'_, PyAny>,
    path_vertices: &Bound<'_, PyAny>,
    radius_sum: f64,
) -> PyResult<PyCollisionMap> {
    guard(|| {
        let c = points("centres", centres)?;
        let v = points("path_vertices", path_vertices)?;
        let path = Polyline::new(v).map_err(|e| renamed(e, &[("vertices", "path_vertices")]))?;
        let inner = py.detach(|| CollisionMap::new(&c, &path, radius_sum)).map_err(|e| renamed(e, &[]))?;
        Ok(PyCollisionMap { inner })
    })
}

fn measure_of(measure: &str) -> PyResult<Measure> {
    match measure {
        "curve" => Ok(Measure::CurveDeviation),
        "path" => Ok(Measure::PathDeviation),
        other => Err(InvalidInputError::new_err(format!(
            "measure must be 'curve' (Measure 1, eqs. 4.12-4.20) or 'path' (Measure 2, eqs. 4.21-4.25), got {other:?}"
        ))),
    }
}

fn problem(
    start: &Bound<'_, PyAny>,
    end: &Bound<'_, PyAny>,
    centre: &Bound<'_, PyAny>,
    radius_sum: f64,
    side: Option<&Bound<'_, PyAny>>,
) -> PyResult<StationaryProblem> {
    Ok(StationaryProblem {
        start: vec3("start", start)?,
        end: vec3("end", end)?,
        centre: vec3("centre", centre)?,
        radius_sum,
        side: side.map(|s| vec3("side", s)).transpose()?,
    })
}

fn plane_dict<'py>(py: Python<'py>, p: &Plane) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("normal", arr3(py, &p.normal))?;
    d.set_item("offset", p.offset)?;
    Ok(d)
}

fn fill_crossing(py: Python<'_>, d: &Bound<'_, PyDict>, c: Option<&Crossing>) -> PyResult<()> {
    d.set_item("crosses", c.is_some())?;
    d.set_item("A", c.map(|c| arr3(py, &c.a)))?;
    d.set_item("B", c.map(|c| arr3(py, &c.b)))?;
    d.set_item("lambda_a", c.map(|c| c.lambda_a))?;
    d.set_item("lambda_b", c.map(|c| c.lambda_b))?;
    d.set_item("phi", c.map(|c| c.phi))?;
    d.set_item("normal", c.map(|c| arr3(py, &c.normal)))?;
    d.set_item("plane_a", c.map(|c| plane_dict(py, &c.plane_a)).transpose()?)?;
    d.set_item("plane_b", c.map(|c| plane_dict(py, &c.plane_b)).transpose()?)?;
    d.set_item("plane_q", c.map(|c| plane_dict(py, &c.plane_q)).transpose()?)?;
    d.set_item("tangent_meet", c.and_then(|c| c.tangent_meet).map(|p| arr3(py, &p)))?;
    d.set_item("through_centre", c.map(|c| c.through_centre))?;
    Ok(())
}

/// Where robot 2's line start -> end (m, (3,) each, both outside the
/// pseudo-sphere) crosses the pseudo-sphere of radius `radius_sum` (m, > 0)
/// about robot 1's resting centre `centre` (m): eqs. (4.5)-(4.11). `side`
/// (3,) picks the plane for a line through the centre (default +z).
///
/// Returns None when the line stays outside (touching allowed), else a dict:
/// crosses (True); A, B (3,) m, collision start and end; lambda_a, lambda_b
/// (line parameters in [0, 1]); phi (rad, the arc A-B); normal (3,), unit
/// normal of TP_Q (eq. 4.12); plane_a, plane_b, plane_q (dicts normal (3,),
/// offset m: n . x = offset; TP_A, TP_B, TP_Q, eqs. 4.7-4.11); tangent_meet
/// (3,) m, where the line SS' meets TP_Q, or None for a line through the
/// centre; through_centre (bool).
#[pyfunction]
#[pyo3(signature = (start, end, centre, radius_sum, side = None))]
pub(crate) fn stationary_crossing<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    centre: &Bound<'py, PyAny>,
    radius_sum: f64,
    side: Option<&Bound<'py, PyAny>>,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    guard(|| {
        let p = problem(start, end, centre, radius_sum, side)?;
        let Some(c) = p.crossing().map_err(|e| renamed(e, &[]))? else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        fill_crossing(py, &d, Some(&c))?;
        Ok(Some(d))
    })
}

fn detour_dict<'py>(py: Python<'py>, det: &Detour, measure: &str, allowable: f64) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    fill_crossing(py, &d, det.crossing.as_ref())?;
    d.set_item("measure", measure)?;
    d.set_item("allowable", allowable)?;
    d.set_item("via_count", det.via_count)?;
    d.set_item("via_points", rows3(py, &det.via_points))?;
    d.set_item("tangent_points", rows3(py, &det.tangent_points))?;
    d.set_item("points", rows3(py, &det.points))?;
    d.set_item("departure", det.departure.map(|p| arr3(py, &p)))?;
    d.set_item("rejoin", det.rejoin.map(|p| arr3(py, &p)))?;
    d.set_item("arc", det.arc)?;
    d.set_item("deviation", det.deviation)?;
    Ok(d)
}

/// Via points taking robot 2's straight line start -> end (m, (3,)) around
/// robot 1's resting sphere (centre (3,) m, radius_sum = r1 + r2 m) within
/// the deviation `allowable` (m, > 0), by `measure`: "curve" = Measure (1),
/// deviation from the collision-free arc, leaving the line at A and
/// rejoining at B (eqs. 4.12-4.20); "path" = Measure (2), cutting the
/// corners at A and B too (eqs. 4.21-4.25). `side` (3,) picks the detour's
/// plane for a line through the centre (Section 4.2.2; default +z).
///
/// Returns a dict with the `stationary_crossing` keys (None values when the
/// line misses the sphere) and: measure, allowable (m); via_count (c of eq.
/// 4.20 or 4.25; 0 without a crossing); via_points (c, 3) m; tangent_points
/// (c+1, 3) m on the sphere; points (P, 3) m, the full connected-segment path
/// start, departure, via points, rejoin, end; departure, rejoin (3,) m (A/B,
/// or C/D for Measure 2) or None; arc (rad) covered by the via points;
/// deviation (m), the largest deviation the construction allows.
#[pyfunction]
#[pyo3(signature = (start, end, centre, radius_sum, measure, allowable, side = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn stationary_detour<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    end: &Bound<'py, PyAny>,
    centre: &Bound<'py, PyAny>,
    radius_sum: f64,
    measure: &str,
    allowable: f64,
    side: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let m = measure_of(measure)?;
        let p = problem(start, end, centre, radius_sum, side)?;
        let det = p.detour(m, allowable).map_err(|e| renamed(e, &[]))?;
        detour_dict(py, &det, measure, allowable)
    })
}

/// Number of via points for an arc and an allowable deviation (m, > 0) on
/// the radius sum (m, > 0): measure "curve", eq. (4.20) with phi the arc
/// A-B (rad); measure "path", eq. (4.25) with phi the reduced arc phi'
/// (rad, eq. 4.23). c = max(1, ceil((phi / 2) / arccos(R / (R + d)))).
#[pyfunction]
pub(crate) fn via_count(measure: &str, phi: f64, radius_sum: f64, allowable: f64) -> PyResult<usize> {
    guard(|| {
        match measure_of(measure)? {
            Measure::CurveDeviation => via_count_curve_deviation(phi, radius_sum, allowable),
            Measure::PathDeviation => via_count_path_deviation(phi, radius_sum, allowable),
        }
        .map_err(|e| renamed(e, &[("phi_prime", "phi")]))
    })
}

/// The corner angle delta of Measure (2), eq. (4.22):
/// arccos((R - d) / R) (rad; pi for d >= 2 R), R = radius_sum (m),
/// d = allowable (m).
#[pyfunction]
pub(crate) fn corner_angle(radius_sum: f64, allowable: f64) -> PyResult<f64> {
    guard(|| core_corner_angle(radius_sum, allowable).map_err(|e| renamed(e, &[])))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCollisionMap>()?;
    m.add_function(wrap_pyfunction!(detect_spheres, m)?)?;
    m.add_function(wrap_pyfunction!(detect_swept, m)?)?;
    m.add_function(wrap_pyfunction!(chord_deviation, m)?)?;
    m.add_function(wrap_pyfunction!(chord_deviation_from_samples, m)?)?;
    m.add_function(wrap_pyfunction!(collision_map, m)?)?;
    m.add_function(wrap_pyfunction!(stationary_crossing, m)?)?;
    m.add_function(wrap_pyfunction!(stationary_detour, m)?)?;
    m.add_function(wrap_pyfunction!(via_count, m)?)?;
    m.add_function(wrap_pyfunction!(corner_angle, m)?)?;
    Ok(())
}
