//! The collision map of Section 4.3.3 (eq. 4.29) for Python.

use armduet_core::collide::{CollisionMap, Polyline, Region};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use super::{points, renamed, values};
use crate::convert::{output, ListRow};
use crate::errors::guard;

/// One region of the map (see `PyCollisionMap::regions`).
#[derive(IntoPyObject)]
pub(crate) struct RegionOut {
    k_start: usize,
    k_end: usize,
    length_start: f64,
    length_end: f64,
    intervals: usize,
}

impl From<&Region> for RegionOut {
    fn from(r: &Region) -> Self {
        Self {
            k_start: r.k_start,
            k_end: r.k_end,
            length_start: r.length_start,
            length_end: r.length_end,
            intervals: r.intervals,
        }
    }
}

/// A traveled-length curve against the map (see `PyCollisionMap::check_curve`).
#[derive(IntoPyObject)]
pub(crate) struct CurveCheckOut<'py> {
    touches: bool,
    enters: bool,
    first_contact_k: Option<usize>,
    first_contact_length: Option<f64>,
    regions: Vec<usize>,
    contacts: Bound<'py, PyArrayDyn<f64>>,
}

/// The map as plain data (see `PyCollisionMap::to_dict`): rows as lists.
#[derive(IntoPyObject)]
pub(crate) struct MapData {
    radius_sum: f64,
    path_length: f64,
    steps: usize,
    intervals: Vec<ListRow<(usize, f64, f64, usize)>>,
    regions: Vec<RegionOut>,
    windows: Vec<ListRow<(usize, usize, f64, f64)>>,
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
    fn regions(&self) -> Vec<RegionOut> {
        self.inner.regions().iter().map(RegionOut::from).collect()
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
    fn check_curve<'py>(&self, py: Python<'py>, lengths: &Bound<'py, PyAny>) -> PyResult<CurveCheckOut<'py>> {
        guard(|| {
            let s = values("lengths", lengths)?;
            let c = py.detach(|| self.inner.check_curve(&s)).map_err(|e| renamed(e, &[]))?;
            let data = c.contacts.iter().flat_map(|x| [x.k as f64, x.length, x.region as f64, x.depth]).collect();
            Ok(CurveCheckOut {
                touches: !c.is_clear(),
                enters: c.enters(),
                first_contact_k: c.first().map(|x| x.k),
                first_contact_length: c.first().map(|x| x.length),
                regions: c.regions(),
                contacts: output(py, true, c.contacts.len(), &[4], data),
            })
        })
    }

    /// The map as JSON-ready plain Python data: radius_sum (m), path_length
    /// (m), steps, intervals (list of [k, lo, hi, region]), regions (list of
    /// dicts as `regions`), windows (list of [k_s, k_e, l_s, l_e]).
    fn to_dict(&self) -> MapData {
        MapData {
            radius_sum: self.inner.radius_sum(),
            path_length: self.inner.total_length(),
            steps: self.inner.steps(),
            intervals: self.inner.intervals().iter().map(|i| ListRow((i.k, i.lo, i.hi, i.region))).collect(),
            regions: self.regions(),
            windows: self
                .inner
                .regions()
                .iter()
                .map(|r| ListRow((r.k_start, r.k_end, r.length_start, r.length_end)))
                .collect(),
        }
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
