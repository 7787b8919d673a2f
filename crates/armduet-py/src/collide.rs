//! Wrist-sphere collision geometry for Python (thesis Sections 2.4-2.5 and
//! 4.2-4.3): detection on the common time grid, the swept check, chord
//! deviation bounds, the collision map, and via points around a stationary
//! robot; and whole arms: exact capsule distances on arrays, arm
//! geometries posed from frames, whole-arm distances to another arm and to
//! fixed obstacles. Conversions and error mapping only; every algorithm
//! lives in `armduet_core::collide`.
//!
//! Units: m, s, rad. Point sets are numpy arrays of shape (N, 3).

use armduet_core::collide::arm::FRAME_COUNT;
use armduet_core::collide::stationary::{
    corner_angle as core_corner_angle, via_count_curve_deviation, via_count_path_deviation,
};
use armduet_core::collide::{
    arm_arm_distance, arm_obstacle_distance as core_arm_obstacle_distance, capsule_box, capsule_capsule,
    capsule_half_space, capsule_sphere, chord_deviation as core_chord_deviation,
    chord_deviation_from_samples as core_chord_from_samples, detect, detect_swept as core_detect_swept, ArmGeometry,
    ArmSeparation, Capsule, CollisionMap, Crossing, Cuboid, Detour, HalfSpace, Measure, Part, PartKind, Plane,
    Polyline, PosedArm, Separation, Shape, Sphere, StationaryProblem, Tool, Track,
};
use armduet_core::collide::{detect_swept_arms, detect_swept_obstacles, ArmSweptDetection, ArmTrack};
use armduet_core::error::Error;
use armduet_core::limits::Joints;
use armduet_core::pose::Pose;
use armduet_core::schedule::{arm_samples, JointSamples};
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyArray1, PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{array, output, vec3};
use crate::errors::{guard, to_py, InvalidInputError};
use crate::robot::PyArm;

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

// ------------------------------------------------------------------ whole arms

/// Reads (3,) or (N, 3) points as (points, batch).
fn points_or_one(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<V3>, bool)> {
    let r = crate::convert::rows(name, obj, 3)?;
    Ok((r.data.chunks_exact(3).map(V3::from_column_slice).collect(), r.batch))
}

/// Reads a scalar or (N,) values.
fn scalars(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(v) = obj.extract::<f64>() {
        return Ok(vec![v]);
    }
    let v = values(name, obj)?;
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(to_py(Error::NonFinite { name, index: i, value: v[i] }, None));
    }
    Ok(v)
}

/// The common batch size N of several inputs (each 1 or N long).
fn batch_size(sizes: &[(&str, usize)]) -> PyResult<usize> {
    let n = sizes.iter().map(|s| s.1).max().unwrap_or(1);
    for (name, len) in sizes {
        if *len != 1 && *len != n {
            return Err(InvalidInputError::new_err(format!(
                "{name} has {len} rows; every input must have 1 or the same N = {n} rows"
            )));
        }
    }
    Ok(n)
}

fn pick<T: Copy>(v: &[T], i: usize) -> T {
    v[if v.len() == 1 { 0 } else { i }]
}

/// Axis ends, radii, and whether any input was a batch.
type CapsuleRows = (Vec<V3>, Vec<V3>, Vec<f64>, bool);

fn capsules_in(
    name: (&'static str, &'static str, &'static str),
    a0: &Bound<'_, PyAny>,
    a1: &Bound<'_, PyAny>,
    radius: &Bound<'_, PyAny>,
) -> PyResult<CapsuleRows> {
    let (p0, b0) = points_or_one(name.0, a0)?;
    let (p1, b1) = points_or_one(name.1, a1)?;
    let r = scalars(name.2, radius)?;
    Ok((p0, p1, r, b0 || b1))
}

/// Validated capsule i of a batch.
fn capsule_at(p0: &[V3], p1: &[V3], r: &[f64], i: usize, row: bool) -> PyResult<Capsule> {
    Capsule::new(pick(p0, i), pick(p1, i), pick(r, i)).map_err(|e| to_py(e, row.then(|| format!("row {i}"))))
}

/// A dict of separations: distance (N,) or scalar, point_a, point_b, normal (N, 3) or (3,).
fn separations<'py>(py: Python<'py>, batch: bool, seps: &[Separation]) -> PyResult<Bound<'py, PyDict>> {
    let n = seps.len();
    let d = PyDict::new(py);
    if batch {
        d.set_item("distance", output(py, true, n, &[], seps.iter().map(|s| s.distance).collect()))?;
    } else {
        d.set_item("distance", seps[0].distance)?;
    }
    let vecs = |f: fn(&Separation) -> V3| -> Vec<f64> {
        seps.iter()
            .flat_map(|s| {
                let v = f(s);
                [v.x, v.y, v.z]
            })
            .collect()
    };
    d.set_item("point_a", output(py, batch, n, &[3], vecs(|s| s.point_a)))?;
    d.set_item("point_b", output(py, batch, n, &[3], vecs(|s| s.point_b)))?;
    d.set_item("normal", output(py, batch, n, &[3], vecs(|s| s.normal)))?;
    Ok(d)
}

/// Exact signed distance between capsules a (axis a0-a1, radius_a) and b
/// (b0-b1, radius_b), m. Points (3,) or (N, 3), radii scalars or (N,);
/// a sphere is a capsule with a0 = a1. Distance > 0 apart; <= 0 overlapping,
/// minus the penetration depth (the shortest separating translation).
///
/// Returns a dict: distance (N,) or float; point_a, point_b (closest
/// points, on the surfaces when apart; the deepest points along the normal
/// when overlapping); normal (unit, from b towards a), with
/// point_a - point_b = distance * normal.
#[pyfunction]
pub(crate) fn capsule_distance<'py>(
    py: Python<'py>,
    a0: &Bound<'py, PyAny>,
    a1: &Bound<'py, PyAny>,
    radius_a: &Bound<'py, PyAny>,
    b0: &Bound<'py, PyAny>,
    b1: &Bound<'py, PyAny>,
    radius_b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let (pa0, pa1, ra, ba) = capsules_in(("a0", "a1", "radius_a"), a0, a1, radius_a)?;
    let (pb0, pb1, rb, bb) = capsules_in(("b0", "b1", "radius_b"), b0, b1, radius_b)?;
    let n = batch_size(&[
        ("a0", pa0.len()),
        ("a1", pa1.len()),
        ("radius_a", ra.len()),
        ("b0", pb0.len()),
        ("b1", pb1.len()),
        ("radius_b", rb.len()),
    ])?;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let a = capsule_at(&pa0, &pa1, &ra, i, n > 1)?;
        let b = capsule_at(&pb0, &pb1, &rb, i, n > 1)?;
        out.push(capsule_capsule(&a, &b));
    }
    separations(py, ba || bb || n > 1, &out)
}

/// Exact signed distance between capsules (a0-a1, radius_a) and spheres
/// (centre, radius_b), as `capsule_distance`.
#[pyfunction]
pub(crate) fn capsule_sphere_distance<'py>(
    py: Python<'py>,
    a0: &Bound<'py, PyAny>,
    a1: &Bound<'py, PyAny>,
    radius_a: &Bound<'py, PyAny>,
    centre: &Bound<'py, PyAny>,
    radius_b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let (pa0, pa1, ra, ba) = capsules_in(("a0", "a1", "radius_a"), a0, a1, radius_a)?;
    let (c, bc) = points_or_one("centre", centre)?;
    let rb = scalars("radius_b", radius_b)?;
    let n = batch_size(&[
        ("a0", pa0.len()),
        ("a1", pa1.len()),
        ("radius_a", ra.len()),
        ("centre", c.len()),
        ("radius_b", rb.len()),
    ])?;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let a = capsule_at(&pa0, &pa1, &ra, i, n > 1)?;
        let s = Sphere::new(pick(&c, i), pick(&rb, i)).map_err(|e| to_py(e, (n > 1).then(|| format!("row {i}"))))?;
        out.push(capsule_sphere(&a, &s));
    }
    separations(py, ba || bc || n > 1, &out)
}

/// Exact signed distance between capsules (a0-a1, radius_a) and boxes:
/// `box_pose` (4, 4) or (N, 4, 4) homogeneous (the box's centre and axes,
/// a rotation to 1e-9), `half_extents` (3,) or (N, 3) (m, >= 0); as
/// `capsule_distance`. When they overlap, the depth is the least overlap
/// over the separating axes of a segment and a box, exact.
#[pyfunction]
pub(crate) fn capsule_box_distance<'py>(
    py: Python<'py>,
    a0: &Bound<'py, PyAny>,
    a1: &Bound<'py, PyAny>,
    radius_a: &Bound<'py, PyAny>,
    box_pose: &Bound<'py, PyAny>,
    half_extents: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let (pa0, pa1, ra, ba) = capsules_in(("a0", "a1", "radius_a"), a0, a1, radius_a)?;
    let (poses, bp) = crate::convert::poses("box_pose", box_pose)?;
    let (h, bh) = points_or_one("half_extents", half_extents)?;
    let n = batch_size(&[
        ("a0", pa0.len()),
        ("a1", pa1.len()),
        ("radius_a", ra.len()),
        ("box_pose", poses.len()),
        ("half_extents", h.len()),
    ])?;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let a = capsule_at(&pa0, &pa1, &ra, i, n > 1)?;
        let b = Cuboid::new(pick(&poses, i), pick(&h, i)).map_err(|e| to_py(e, (n > 1).then(|| format!("row {i}"))))?;
        out.push(capsule_box(&a, &b));
    }
    separations(py, ba || bp || bh || n > 1, &out)
}

/// Exact signed distance between capsules (a0-a1, radius_a) and the
/// half-spaces {x : normal . x <= offset} (`normal` (3,) or (N, 3), any
/// non-zero length, normalised with the offset; `offset` m), as
/// `capsule_distance`. The floor z >= h is normal (0, 0, 1), offset h.
#[pyfunction]
pub(crate) fn capsule_half_space_distance<'py>(
    py: Python<'py>,
    a0: &Bound<'py, PyAny>,
    a1: &Bound<'py, PyAny>,
    radius_a: &Bound<'py, PyAny>,
    normal: &Bound<'py, PyAny>,
    offset: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let (pa0, pa1, ra, ba) = capsules_in(("a0", "a1", "radius_a"), a0, a1, radius_a)?;
    let (nv, bn) = points_or_one("normal", normal)?;
    let off = scalars("offset", offset)?;
    let n = batch_size(&[
        ("a0", pa0.len()),
        ("a1", pa1.len()),
        ("radius_a", ra.len()),
        ("normal", nv.len()),
        ("offset", off.len()),
    ])?;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let a = capsule_at(&pa0, &pa1, &ra, i, n > 1)?;
        let h =
            HalfSpace::new(pick(&nv, i), pick(&off, i)).map_err(|e| to_py(e, (n > 1).then(|| format!("row {i}"))))?;
        out.push(capsule_half_space(&a, &h));
    }
    separations(py, ba || bn || n > 1, &out)
}

fn kind_name(k: PartKind) -> String {
    match k {
        PartKind::Link(i) => format!("link{i}"),
        PartKind::Tool => "tool".into(),
        PartKind::WristSphere => "wrist_sphere".into(),
    }
}

fn part_from_dict(i: usize, d: &Bound<'_, PyAny>) -> PyResult<Part> {
    let get = |key: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(key).map_err(|_| InvalidInputError::new_err(format!("parts[{i}] has no key {key:?}")))
    };
    let frame: usize = get("frame")?.extract()?;
    let kind = match d.get_item("kind").ok() {
        None => PartKind::Link(frame),
        Some(k) => match k.extract::<String>()?.as_str() {
            "link" => PartKind::Link(frame),
            // The names `parts` reports ("link0" .. "link6") read back as links.
            name if name.strip_prefix("link").and_then(|n| n.parse::<usize>().ok()) == Some(frame) => {
                PartKind::Link(frame)
            }
            "tool" => PartKind::Tool,
            "wrist_sphere" => PartKind::WristSphere,
            other => {
                return Err(InvalidInputError::new_err(format!(
                    "parts[{i}].kind is {other:?}; use \"link\", \"tool\" or \"wrist_sphere\""
                )))
            }
        },
    };
    Ok(Part { kind, frame, a: vec3("a", &get("a")?)?, b: vec3("b", &get("b")?)?, radius: get("radius")?.extract()? })
}

fn part_dict<'py>(py: Python<'py>, p: &Part) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kind", kind_name(p.kind))?;
    d.set_item("frame", p.frame)?;
    d.set_item("a", arr3(py, &p.a))?;
    d.set_item("b", arr3(py, &p.b))?;
    d.set_item("radius", p.radius)?;
    Ok(d)
}

/// An arm's collision geometry: capsules fixed in its link
/// frames (frame 0 = base, i = link i, 6 = hand), an optional tool, or the
/// thesis's wrist sphere. Build one with `ArmGeometry.puma560()`,
/// `ArmGeometry.wrist_sphere(radius)` or `ArmGeometry(parts)` with parts
/// a list of dicts {frame, a (3,), b (3,), radius, kind ("link", "tool",
/// "wrist_sphere"; default "link")} in m.
#[pyclass(module = "armduet._core", name = "ArmGeometry", frozen)]
#[derive(Debug, Clone)]
pub(crate) struct PyArmGeometry {
    pub(crate) inner: ArmGeometry,
}

#[pymethods]
impl PyArmGeometry {
    #[new]
    fn new(parts: &Bound<'_, PyAny>) -> PyResult<Self> {
        let list: Vec<Bound<'_, PyAny>> = parts.try_iter()?.collect::<PyResult<_>>()?;
        let parts = list.iter().enumerate().map(|(i, d)| part_from_dict(i, d)).collect::<PyResult<Vec<_>>>()?;
        Ok(Self { inner: ArmGeometry::new(parts).map_err(|e| to_py(e, None))? })
    }

    /// The PUMA 560's six link capsules in the thesis's Appendix A frames,
    /// fitted to the link meshes of Robotics Toolbox for Python with a 5 mm
    /// margin (see the core's `ArmGeometry::puma560`).
    #[staticmethod]
    fn puma560() -> Self {
        Self { inner: ArmGeometry::puma560() }
    }

    /// The PUMA 560's base column as a part dict (frame 0), to add with
    /// `with_part` where the other arm must keep clear of it.
    #[staticmethod]
    fn puma560_pedestal<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        part_dict(py, &ArmGeometry::puma560_pedestal())
    }

    /// The thesis's model (Section 2.4): one sphere of `radius` (m) at the hand origin.
    #[staticmethod]
    fn wrist_sphere(radius: f64) -> PyResult<Self> {
        Ok(Self { inner: ArmGeometry::wrist_sphere(radius).map_err(|e| to_py(e, None))? })
    }

    /// This geometry with a tool capsule a-b (m, hand frame) of `radius` (m).
    fn with_tool_capsule(&self, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>, radius: f64) -> PyResult<Self> {
        let tool = Tool::Capsule { a: vec3("a", a)?, b: vec3("b", b)?, radius };
        Ok(Self { inner: self.inner.with_tool(tool).map_err(|e| to_py(e, None))? })
    }

    /// This geometry with a tool sphere about `centre` (m, hand frame) of `radius` (m).
    fn with_tool_sphere(&self, centre: &Bound<'_, PyAny>, radius: f64) -> PyResult<Self> {
        let tool = Tool::Sphere { centre: vec3("centre", centre)?, radius };
        Ok(Self { inner: self.inner.with_tool(tool).map_err(|e| to_py(e, None))? })
    }

    /// This geometry with one more part (a dict as in the constructor).
    fn with_part(&self, part: &Bound<'_, PyAny>) -> PyResult<Self> {
        let p = part_from_dict(self.inner.len(), part)?;
        Ok(Self { inner: self.inner.with_part(p).map_err(|e| to_py(e, None))? })
    }

    /// The parts as dicts {kind ("link1".. "link6", "link0" for the base,
    /// "tool", "wrist_sphere"), frame, a, b, radius}, in order: the indices
    /// distances report.
    #[getter]
    fn parts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for p in self.inner.parts() {
            out.append(part_dict(py, p)?)?;
        }
        Ok(out)
    }

    /// The parts in the world: `frames` (7, 4, 4) or (N, 7, 4, 4), the
    /// arm's frames 0..6 in its base frame (as a DH chain gives them; the
    /// rotations taken as given), `base` (4, 4) the base in the world
    /// (identity by default).
    ///
    /// Returns a dict: a, b (P, 3) or (N, P, 3) axis ends (m); radius (P,);
    /// kind (list of P names).
    #[pyo3(signature = (frames, base = None))]
    fn pose<'py>(
        &self,
        py: Python<'py>,
        frames: &Bound<'py, PyAny>,
        base: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (fr, batch) = frame_sets("frames", frames)?;
        let base = base_pose(base)?;
        let p = self.inner.len();
        let (mut a, mut b) = (Vec::with_capacity(fr.len() * p * 3), Vec::with_capacity(fr.len() * p * 3));
        let mut posed = PosedArm::default();
        for (i, f) in fr.iter().enumerate() {
            self.inner.pose_into(&base, f, &mut posed).map_err(|e| to_py(e, batch.then(|| format!("row {i}"))))?;
            for c in posed.capsules() {
                a.extend_from_slice(c.a().as_slice());
                b.extend_from_slice(c.b().as_slice());
            }
        }
        let d = PyDict::new(py);
        let item = [p, 3];
        d.set_item("a", output(py, batch, fr.len(), &item, a))?;
        d.set_item("b", output(py, batch, fr.len(), &item, b))?;
        d.set_item("radius", self.inner.parts().iter().map(|q| q.radius).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("kind", self.inner.parts().iter().map(|q| kind_name(q.kind)).collect::<Vec<_>>())?;
        Ok(d)
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        let kinds: Vec<String> = self.inner.parts().iter().map(|p| kind_name(p.kind)).collect();
        format!("ArmGeometry({} parts: {})", self.inner.len(), kinds.join(", "))
    }
}

/// Reads (7, 4, 4) or (N, 7, 4, 4) frame sets: finite, last row (0, 0, 0, 1);
/// rotations taken as given (as the core does).
fn frame_sets(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<[Pose; FRAME_COUNT]>, bool)> {
    let a = array(obj)?;
    let view = a.as_array();
    let shape = view.shape().to_vec();
    let batch = match shape.as_slice() {
        [7, 4, 4] => false,
        [_, 7, 4, 4] => true,
        _ => {
            return Err(InvalidInputError::new_err(format!(
                "{name} has shape {shape:?}; expected (7, 4, 4) or (N, 7, 4, 4)"
            )))
        }
    };
    let data = flat(&a);
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        let err = Error::NonFinite { name, index: i % 112, value: data[i] };
        return Err(to_py(err, batch.then(|| format!("row {}", i / 112))));
    }
    let mut out = Vec::with_capacity(data.len() / 112);
    for (r, set) in data.chunks_exact(112).enumerate() {
        let mut frames = [Pose::identity(); FRAME_COUNT];
        for (k, m) in set.chunks_exact(16).enumerate() {
            if m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0 {
                let at = if batch { format!("row {r}, frame {k}") } else { format!("frame {k}") };
                return Err(InvalidInputError::new_err(format!(
                    "{at}: {name}'s last row is {:?}, not [0, 0, 0, 1]",
                    &m[12..16]
                )));
            }
            frames[k] = Pose {
                position: V3::new(m[3], m[7], m[11]),
                rotation: nalgebra::Matrix3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]),
            };
        }
        out.push(frames);
    }
    Ok((out, batch))
}

pub(crate) fn base_pose(base: Option<&Bound<'_, PyAny>>) -> PyResult<Pose> {
    match base {
        None => Ok(Pose::identity()),
        Some(b) => {
            let (p, batch) = crate::convert::poses("base", b)?;
            if batch {
                return Err(InvalidInputError::new_err("base must have shape (4, 4)"));
            }
            Ok(p[0])
        }
    }
}

/// Exact whole-arm distance between arm a (`geometry_a` at `frames_a`
/// (7, 4, 4) or (N, 7, 4, 4), base `base_a` (4, 4)) and arm b, over every
/// pair of parts; a single frame set of one arm is used against every row
/// of the other.
///
/// Returns a dict: distance (N,) or float (m, signed as
/// `capsule_distance`); part_a, part_b (N,) int or int (the closest pair,
/// indices into each geometry's parts); point_a, point_b, normal as
/// `capsule_distance`.
#[pyfunction]
#[pyo3(signature = (geometry_a, frames_a, geometry_b, frames_b, base_a = None, base_b = None))]
pub(crate) fn arm_distance<'py>(
    py: Python<'py>,
    geometry_a: &PyArmGeometry,
    frames_a: &Bound<'py, PyAny>,
    geometry_b: &PyArmGeometry,
    frames_b: &Bound<'py, PyAny>,
    base_a: Option<&Bound<'py, PyAny>>,
    base_b: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (fa, batch_a) = frame_sets("frames_a", frames_a)?;
    let (fb, batch_b) = frame_sets("frames_b", frames_b)?;
    let (base_a, base_b) = (base_pose(base_a)?, base_pose(base_b)?);
    let n = batch_size(&[("frames_a", fa.len()), ("frames_b", fb.len())])?;
    let batch = batch_a || batch_b;
    let (ga, gb) = (&geometry_a.inner, &geometry_b.inner);
    let result: Result<Vec<ArmSeparation>, PyErr> = py.detach(|| {
        let (mut pa, mut pb) = (PosedArm::default(), PosedArm::default());
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let row = |e| to_py(e, batch.then(|| format!("row {i}")));
            ga.pose_into(&base_a, &fa[if fa.len() == 1 { 0 } else { i }], &mut pa).map_err(row)?;
            gb.pose_into(&base_b, &fb[if fb.len() == 1 { 0 } else { i }], &mut pb).map_err(row)?;
            out.push(arm_arm_distance(&pa, &pb));
        }
        Ok(out)
    });
    let result = result?;
    let seps: Vec<Separation> = result.iter().map(|r| r.separation).collect();
    let d = separations(py, batch, &seps)?;
    if batch {
        d.set_item("part_a", result.iter().map(|r| r.part_a as i64).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("part_b", result.iter().map(|r| r.part_b as i64).collect::<Vec<_>>().into_pyarray(py))?;
    } else {
        d.set_item("part_a", result[0].part_a)?;
        d.set_item("part_b", result[0].part_b)?;
    }
    Ok(d)
}

pub(crate) fn obstacle_from_dict(i: usize, d: &Bound<'_, PyAny>) -> PyResult<Shape> {
    let ctx = |e: Error| to_py(e, Some(format!("obstacles[{i}]")));
    let get = |key: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(key).map_err(|_| InvalidInputError::new_err(format!("obstacles[{i}] has no key {key:?}")))
    };
    let kind: String = get("type")?.extract()?;
    Ok(match kind.as_str() {
        "sphere" => {
            Shape::Sphere(Sphere::new(vec3("centre", &get("centre")?)?, get("radius")?.extract()?).map_err(ctx)?)
        }
        "capsule" => Shape::Capsule(
            Capsule::new(vec3("a", &get("a")?)?, vec3("b", &get("b")?)?, get("radius")?.extract()?).map_err(ctx)?,
        ),
        "box" => {
            let (p, batch) = crate::convert::poses("pose", &get("pose")?)?;
            if batch {
                return Err(InvalidInputError::new_err(format!("obstacles[{i}].pose must have shape (4, 4)")));
            }
            Shape::Box(Cuboid::new(p[0], vec3("half_extents", &get("half_extents")?)?).map_err(ctx)?)
        }
        "half_space" => {
            Shape::HalfSpace(HalfSpace::new(vec3("normal", &get("normal")?)?, get("offset")?.extract()?).map_err(ctx)?)
        }
        other => {
            return Err(InvalidInputError::new_err(format!(
                "obstacles[{i}].type is {other:?}; use \"sphere\", \"capsule\", \"box\" or \"half_space\""
            )))
        }
    })
}

/// Exact distance from an arm (`geometry` at `frames` (7, 4, 4) or
/// (N, 7, 4, 4), base `base`) to fixed obstacles, a list of dicts:
/// {"type": "sphere", "centre", "radius"}, {"type": "capsule", "a", "b",
/// "radius"}, {"type": "box", "pose" (4, 4), "half_extents"},
/// {"type": "half_space", "normal", "offset"} (m, world frame). Parts on
/// frame 0 (fixed to the base) are not checked.
///
/// Returns a dict: distance, part, obstacle (the closest pair), point_a
/// (on the part), point_b (on the obstacle), normal, as `arm_distance`.
#[pyfunction]
#[pyo3(signature = (geometry, frames, obstacles, base = None))]
pub(crate) fn arm_obstacle_distance<'py>(
    py: Python<'py>,
    geometry: &PyArmGeometry,
    frames: &Bound<'py, PyAny>,
    obstacles: &Bound<'py, PyAny>,
    base: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (fr, batch) = frame_sets("frames", frames)?;
    let base = base_pose(base)?;
    let list: Vec<Bound<'_, PyAny>> = obstacles.try_iter()?.collect::<PyResult<_>>()?;
    let shapes = list.iter().enumerate().map(|(i, d)| obstacle_from_dict(i, d)).collect::<PyResult<Vec<_>>>()?;
    if shapes.is_empty() {
        return Err(InvalidInputError::new_err("obstacles is empty; give at least one"));
    }
    let mut posed = PosedArm::default();
    let mut out = Vec::with_capacity(fr.len());
    for (i, f) in fr.iter().enumerate() {
        geometry.inner.pose_into(&base, f, &mut posed).map_err(|e| to_py(e, batch.then(|| format!("row {i}"))))?;
        let s = core_arm_obstacle_distance(&posed, &shapes)
            .ok_or_else(|| InvalidInputError::new_err("the geometry has no moving part (all on frame 0)"))?;
        out.push(s);
    }
    let seps: Vec<Separation> = out.iter().map(|r| r.separation).collect();
    let d = separations(py, batch, &seps)?;
    if batch {
        d.set_item("part", out.iter().map(|r| r.part as i64).collect::<Vec<_>>().into_pyarray(py))?;
        d.set_item("obstacle", out.iter().map(|r| r.obstacle as i64).collect::<Vec<_>>().into_pyarray(py))?;
    } else {
        d.set_item("part", out[0].part)?;
        d.set_item("obstacle", out[0].obstacle)?;
    }
    Ok(d)
}

/// Joint samples read from Python: q (N, 6) rad and, optionally, qd, qdd
/// and jerk (N, 6) at the same instants.
pub(crate) struct JointArrays {
    pub(crate) q: Vec<Joints>,
    pub(crate) qd: Vec<Joints>,
    pub(crate) qdd: Vec<Joints>,
    pub(crate) jerk: Vec<Joints>,
}

impl JointArrays {
    pub(crate) fn samples(&self) -> JointSamples<'_> {
        JointSamples { q: &self.q, qd: &self.qd, qdd: &self.qdd, jerk: &self.jerk }
    }
}

pub(crate) fn joint_arrays(
    names: [&'static str; 4],
    q: &Bound<'_, PyAny>,
    qd: Option<&Bound<'_, PyAny>>,
    qdd: Option<&Bound<'_, PyAny>>,
    jerk: Option<&Bound<'_, PyAny>>,
) -> PyResult<JointArrays> {
    let read = |name: &'static str, obj: &Bound<'_, PyAny>| -> PyResult<Vec<Joints>> {
        let r = crate::convert::rows(name, obj, 6)?;
        Ok((0..r.len()).map(|i| r.joints(i)).collect())
    };
    let q = read(names[0], q)?;
    let given = [qd.is_some(), qdd.is_some(), jerk.is_some()];
    if given.iter().any(|g| *g) && !given.iter().all(|g| *g) {
        return Err(InvalidInputError::new_err(format!(
            "give all of {}, {} and {}, or none (the joints then move linearly between set points)",
            names[1], names[2], names[3]
        )));
    }
    let opt = |name, obj: Option<&Bound<'_, PyAny>>| -> PyResult<Vec<Joints>> {
        let v = match obj {
            None => return Ok(Vec::new()),
            Some(o) => read(name, o)?,
        };
        if v.len() != q.len() {
            return Err(InvalidInputError::new_err(format!("{name} has {} rows for {} rows of q", v.len(), q.len())));
        }
        Ok(v)
    };
    Ok(JointArrays { qd: opt(names[1], qd)?, qdd: opt(names[2], qdd)?, jerk: opt(names[3], jerk)?, q })
}

pub(crate) fn obstacle_list(obstacles: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Shape>> {
    match obstacles {
        None => Ok(Vec::new()),
        Some(o) => {
            let list: Vec<Bound<'_, PyAny>> = o.try_iter()?.collect::<PyResult<_>>()?;
            list.iter().enumerate().map(|(i, d)| obstacle_from_dict(i, d)).collect()
        }
    }
}

pub(crate) fn swept_arm_dict<'py>(
    py: Python<'py>,
    d: &ArmSweptDetection,
    names_first: &[String],
    names_second: &[String],
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let finite = |v: f64| v.is_finite().then_some(v);
    out.set_item("collides", d.collides())?;
    out.set_item("clearance", d.clearance)?;
    out.set_item("min_distance", finite(d.min_distance))?;
    out.set_item("min_margin", finite(d.min_margin()))?;
    out.set_item("min_distance_time", d.min_distance_time)?;
    out.set_item("lower_bound", finite(d.lower_bound))?;
    out.set_item("closest", (d.closest.0, d.closest.1))?;
    let name = |v: &[String], i: usize| v.get(i).cloned().unwrap_or_else(|| i.to_string());
    out.set_item("closest_names", (name(names_first, d.closest.0), name(names_second, d.closest.1)))?;
    let contacts = PyList::empty(py);
    for c in &d.contacts {
        let cd = PyDict::new(py);
        cd.set_item("start", c.interval.start)?;
        cd.set_item("end", c.interval.end)?;
        cd.set_item("first", c.first)?;
        cd.set_item("second", c.second)?;
        cd.set_item("first_name", name(names_first, c.first))?;
        cd.set_item("second_name", name(names_second, c.second))?;
        cd.set_item("lower_bound", c.lower_bound)?;
        contacts.append(cd)?;
    }
    out.set_item("contacts", contacts)?;
    Ok(out)
}

pub(crate) fn part_names(g: &ArmGeometry) -> Vec<String> {
    g.parts().iter().map(|p| kind_name(p.kind)).collect()
}

/// The whole-arm swept check of arm a on its joint samples
/// against arm b on its own, and against fixed obstacles (dicts as
/// `arm_obstacle_distance`'s), with `clearance` (m) required.
///
/// Arm a: its model `arm_a` (an `Arm`), `geometry_a`, joint vectors `q_a`
/// (N, 6) rad at `start_a` + i `period` (s), base `base_a` (4, 4, world);
/// with `qd_a`, `qdd_a`, `jerk_a` (N, 6) the joints' deviation between set
/// points is bounded from them, else the joints move linearly between set
/// points. Arm b likewise (optional). Before its first sample and after its
/// last an arm rests there.
///
/// Returns {"pair": dict or None, "obstacles": dict or None}, each with
/// collides, clearance, min_distance (m, the least exact distance at the
/// instants of the common grid), min_margin, min_distance_time (s),
/// lower_bound (m, a lower bound of the true distance over the whole span),
/// closest (part indices) and closest_names ("link3", "tool", ...; for
/// obstacles the obstacle's index), and contacts [{start, end, first,
/// second, first_name, second_name, lower_bound}].
#[pyfunction]
#[pyo3(signature = (
    arm_a, geometry_a, q_a, *, period, base_a = None, start_a = 0.0, qd_a = None, qdd_a = None, jerk_a = None,
    arm_b = None, geometry_b = None, q_b = None, base_b = None, start_b = 0.0, qd_b = None, qdd_b = None,
    jerk_b = None, obstacles = None, clearance = 0.0
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn detect_swept_whole_arm<'py>(
    py: Python<'py>,
    arm_a: &PyArm,
    geometry_a: &PyArmGeometry,
    q_a: &Bound<'py, PyAny>,
    period: f64,
    base_a: Option<&Bound<'py, PyAny>>,
    start_a: f64,
    qd_a: Option<&Bound<'py, PyAny>>,
    qdd_a: Option<&Bound<'py, PyAny>>,
    jerk_a: Option<&Bound<'py, PyAny>>,
    arm_b: Option<&PyArm>,
    geometry_b: Option<&PyArmGeometry>,
    q_b: Option<&Bound<'py, PyAny>>,
    base_b: Option<&Bound<'py, PyAny>>,
    start_b: f64,
    qd_b: Option<&Bound<'py, PyAny>>,
    qdd_b: Option<&Bound<'py, PyAny>>,
    jerk_b: Option<&Bound<'py, PyAny>>,
    obstacles: Option<&Bound<'py, PyAny>>,
    clearance: f64,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let ja = joint_arrays(["q_a", "qd_a", "qdd_a", "jerk_a"], q_a, qd_a, qdd_a, jerk_a)?;
        let pa = base_pose(base_a)?;
        let shapes = obstacle_list(obstacles)?;
        let arm_a = arm_a.shared();
        let track_a = {
            let s = arm_samples(arm_a.as_ref(), &geometry_a.inner, &pa, &ja.samples(), period)
                .map_err(|e| to_py(e, None))?;
            ArmTrack::new(s, period, start_a).map_err(|e| to_py(e, None))?
        };
        let pair = match (arm_b, geometry_b, q_b) {
            (Some(arm_b), Some(gb), Some(q_b)) => {
                let jb = joint_arrays(["q_b", "qd_b", "qdd_b", "jerk_b"], q_b, qd_b, qdd_b, jerk_b)?;
                let pb = base_pose(base_b)?;
                let arm_b = arm_b.shared();
                let s =
                    arm_samples(arm_b.as_ref(), &gb.inner, &pb, &jb.samples(), period).map_err(|e| to_py(e, None))?;
                let track_b = ArmTrack::new(s, period, start_b).map_err(|e| to_py(e, None))?;
                let d = py.detach(|| detect_swept_arms(&track_a, &track_b, clearance)).map_err(|e| to_py(e, None))?;
                Some(swept_arm_dict(py, &d, &part_names(&geometry_a.inner), &part_names(&gb.inner))?)
            }
            (None, None, None) => None,
            _ => return Err(InvalidInputError::new_err("give arm_b, geometry_b and q_b together, or none of them")),
        };
        let fixed = if shapes.is_empty() {
            None
        } else {
            let d = py.detach(|| detect_swept_obstacles(&track_a, &shapes, clearance)).map_err(|e| to_py(e, None))?;
            let names: Vec<String> = (0..shapes.len()).map(|i| format!("obstacle {i}")).collect();
            Some(swept_arm_dict(py, &d, &part_names(&geometry_a.inner), &names)?)
        };
        let out = PyDict::new(py);
        out.set_item("pair", pair)?;
        out.set_item("obstacles", fixed)?;
        Ok(out)
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(detect_swept_whole_arm, m)?)?;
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
    // whole arms
    m.add_class::<PyArmGeometry>()?;
    m.add_function(wrap_pyfunction!(capsule_distance, m)?)?;
    m.add_function(wrap_pyfunction!(capsule_sphere_distance, m)?)?;
    m.add_function(wrap_pyfunction!(capsule_box_distance, m)?)?;
    m.add_function(wrap_pyfunction!(capsule_half_space_distance, m)?)?;
    m.add_function(wrap_pyfunction!(arm_distance, m)?)?;
    m.add_function(wrap_pyfunction!(arm_obstacle_distance, m)?)?;
    Ok(())
}
