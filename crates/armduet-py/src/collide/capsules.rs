//! Exact signed distances between capsules and capsules, spheres, boxes and
//! half-spaces, on single shapes or batches of arrays.

use armduet_core::collide::{
    capsule_box, capsule_capsule, capsule_half_space, capsule_sphere, Capsule, Cuboid, HalfSpace, Separation, Sphere,
};
use numpy::{PyArray1, PyArrayDyn};
use pyo3::prelude::*;

use super::{values, V3};
use crate::convert::output;
use crate::errors::{to_py, InvalidInputError};
use armduet_core::error::Error;

/// A float for one query, an (N,) array for a batch.
#[derive(IntoPyObject)]
pub(crate) enum FloatOrArray<'py> {
    One(f64),
    Many(Bound<'py, PyArrayDyn<f64>>),
}

/// An index for one query, an (N,) int array for a batch.
#[derive(IntoPyObject)]
pub(crate) enum IndexOrArray<'py> {
    One(usize),
    Many(Bound<'py, PyArray1<i64>>),
}

impl<'py> IndexOrArray<'py> {
    /// `indices` as one index or an array.
    pub(super) fn new(py: Python<'py>, batch: bool, indices: impl Iterator<Item = usize>) -> Self {
        use numpy::IntoPyArray;
        let v: Vec<usize> = indices.collect();
        if batch {
            Self::Many(v.iter().map(|&i| i as i64).collect::<Vec<_>>().into_pyarray(py))
        } else {
            Self::One(v[0])
        }
    }
}

/// What the capsule distances return: distance (N,) or float, point_a,
/// point_b, normal (N, 3) or (3,).
#[derive(IntoPyObject)]
pub(crate) struct SeparationOut<'py> {
    pub(super) distance: FloatOrArray<'py>,
    pub(super) point_a: Bound<'py, PyArrayDyn<f64>>,
    pub(super) point_b: Bound<'py, PyArrayDyn<f64>>,
    pub(super) normal: Bound<'py, PyArrayDyn<f64>>,
}

/// Reads (3,) or (N, 3) points as (points, batch).
pub(super) fn points_or_one(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<V3>, bool)> {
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
pub(super) fn batch_size(sizes: &[(&str, usize)]) -> PyResult<usize> {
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

/// Separations as one result (`batch` false: the first) or arrays.
pub(super) fn separations<'py>(py: Python<'py>, batch: bool, seps: &[Separation]) -> SeparationOut<'py> {
    let n = seps.len();
    let distance = if batch {
        FloatOrArray::Many(output(py, true, n, &[], seps.iter().map(|s| s.distance).collect()))
    } else {
        FloatOrArray::One(seps[0].distance)
    };
    let vecs = |f: fn(&Separation) -> V3| -> Vec<f64> {
        seps.iter()
            .flat_map(|s| {
                let v = f(s);
                [v.x, v.y, v.z]
            })
            .collect()
    };
    SeparationOut {
        distance,
        point_a: output(py, batch, n, &[3], vecs(|s| s.point_a)),
        point_b: output(py, batch, n, &[3], vecs(|s| s.point_b)),
        normal: output(py, batch, n, &[3], vecs(|s| s.normal)),
    }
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
) -> PyResult<SeparationOut<'py>> {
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
    Ok(separations(py, ba || bb || n > 1, &out))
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
) -> PyResult<SeparationOut<'py>> {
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
    Ok(separations(py, ba || bc || n > 1, &out))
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
) -> PyResult<SeparationOut<'py>> {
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
    Ok(separations(py, ba || bp || bh || n > 1, &out))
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
) -> PyResult<SeparationOut<'py>> {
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
    Ok(separations(py, ba || bn || n > 1, &out))
}
