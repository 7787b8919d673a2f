//! Exact whole-arm distances for Python: an arm against another arm, an arm
//! against fixed obstacles; and the readers of obstacle dicts and joint
//! samples the swept checks and the conflict resolution share.

use armduet_core::collide::{
    arm_arm_distance, arm_obstacle_distance as core_arm_obstacle_distance, ArmSeparation, Capsule, Cuboid, HalfSpace,
    PosedArm, Separation, Shape, Sphere,
};
use armduet_core::error::Error;
use armduet_core::limits::Joints;
use armduet_core::resolve::JointSamples;
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use super::capsules::{batch_size, separations, FloatOrArray, IndexOrArray, SeparationOut};
use super::geometry::{base_pose, frame_sets, PyArmGeometry};
use crate::convert::vec3;
use crate::errors::{to_py, InvalidInputError};

/// What `arm_distance` returns: the separation and the closest pair of parts.
#[derive(IntoPyObject)]
pub(crate) struct ArmPairDistance<'py> {
    distance: FloatOrArray<'py>,
    point_a: Bound<'py, PyArrayDyn<f64>>,
    point_b: Bound<'py, PyArrayDyn<f64>>,
    normal: Bound<'py, PyArrayDyn<f64>>,
    part_a: IndexOrArray<'py>,
    part_b: IndexOrArray<'py>,
}

/// What `arm_obstacle_distance` returns: the separation, the closest part and obstacle.
#[derive(IntoPyObject)]
pub(crate) struct ArmObstacleDistance<'py> {
    distance: FloatOrArray<'py>,
    point_a: Bound<'py, PyArrayDyn<f64>>,
    point_b: Bound<'py, PyArrayDyn<f64>>,
    normal: Bound<'py, PyArrayDyn<f64>>,
    part: IndexOrArray<'py>,
    obstacle: IndexOrArray<'py>,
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
) -> PyResult<ArmPairDistance<'py>> {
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
    let SeparationOut { distance, point_a, point_b, normal } = separations(py, batch, &seps);
    Ok(ArmPairDistance {
        distance,
        point_a,
        point_b,
        normal,
        part_a: IndexOrArray::new(py, batch, result.iter().map(|r| r.part_a)),
        part_b: IndexOrArray::new(py, batch, result.iter().map(|r| r.part_b)),
    })
}

fn obstacle_from_dict(i: usize, d: &Bound<'_, PyAny>) -> PyResult<Shape> {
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
) -> PyResult<ArmObstacleDistance<'py>> {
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
    let SeparationOut { distance, point_a, point_b, normal } = separations(py, batch, &seps);
    Ok(ArmObstacleDistance {
        distance,
        point_a,
        point_b,
        normal,
        part: IndexOrArray::new(py, batch, out.iter().map(|r| r.part)),
        obstacle: IndexOrArray::new(py, batch, out.iter().map(|r| r.obstacle)),
    })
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
