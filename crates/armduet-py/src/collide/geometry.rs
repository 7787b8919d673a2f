//! Arm geometries (capsules fixed in the link frames, a tool, or the wrist
//! sphere) for Python, posed from link frames.

use armduet_core::collide::arm::FRAME_COUNT;
use armduet_core::collide::{ArmGeometry, Part, PartKind, PosedArm, Tool};
use armduet_core::error::Error;
use armduet_core::pose::Pose;
use numpy::{IntoPyArray, PyArray1, PyArrayDyn};
use pyo3::prelude::*;

use super::{arr3, flat, V3};
use crate::convert::{array, output, vec3};
use crate::errors::{to_py, InvalidInputError};

/// One part as `ArmGeometry.parts` gives it (and the constructor reads back).
#[derive(IntoPyObject)]
pub(crate) struct PartOut<'py> {
    kind: String,
    frame: usize,
    a: Bound<'py, PyArray1<f64>>,
    b: Bound<'py, PyArray1<f64>>,
    radius: f64,
}

impl<'py> PartOut<'py> {
    fn new(py: Python<'py>, p: &Part) -> Self {
        Self { kind: kind_name(p.kind), frame: p.frame, a: arr3(py, &p.a), b: arr3(py, &p.b), radius: p.radius }
    }
}

/// The parts in the world (see `ArmGeometry.pose`).
#[derive(IntoPyObject)]
pub(crate) struct PosedParts<'py> {
    a: Bound<'py, PyArrayDyn<f64>>,
    b: Bound<'py, PyArrayDyn<f64>>,
    radius: Bound<'py, PyArray1<f64>>,
    kind: Vec<String>,
}

pub(super) fn kind_name(k: PartKind) -> String {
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
    fn puma560_pedestal(py: Python<'_>) -> PartOut<'_> {
        PartOut::new(py, &ArmGeometry::puma560_pedestal())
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
    fn parts<'py>(&self, py: Python<'py>) -> Vec<PartOut<'py>> {
        self.inner.parts().iter().map(|p| PartOut::new(py, p)).collect()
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
    ) -> PyResult<PosedParts<'py>> {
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
        let item = [p, 3];
        Ok(PosedParts {
            a: output(py, batch, fr.len(), &item, a),
            b: output(py, batch, fr.len(), &item, b),
            radius: self.inner.parts().iter().map(|q| q.radius).collect::<Vec<_>>().into_pyarray(py),
            kind: self.inner.parts().iter().map(|q| kind_name(q.kind)).collect(),
        })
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
pub(super) fn frame_sets(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<[Pose; FRAME_COUNT]>, bool)> {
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
