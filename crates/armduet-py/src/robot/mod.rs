//! `Arm` (any six-axis arm: the PUMA 560, the registry's, DH / OPW tables,
//! URDF files), `Payload` and `IkSolution` for Python.

use std::sync::Arc;

use armduet_core::dh::DhLink;
use armduet_core::dynamics::{Drive, LinkInertia, Payload as CorePayload};
use armduet_core::error::Error;
use armduet_core::limits::{JointRanges, Joints, TorqueEnvelope};
use armduet_core::opw::OpwParameters;
use armduet_core::prelude::*;
use armduet_core::serial::ArmInfo;
use nalgebra::{Matrix3, Vector3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyAny;

use crate::convert::{finite_output, mat3, output, pose_to_vec, poses, rows, same_layout, vec3, Rows};
use crate::errors::{guard, to_py, IntoPyResult, InvalidInputError};

mod build;
mod dynamics;
mod kinematics;
mod properties;

/// A load held rigidly by the hand: mass (kg), centre of mass (m, hand
/// frame) and inertia about the centre of mass (kg m^2, hand-frame axes).
#[pyclass(module = "armduet._core", name = "Payload", frozen, from_py_object)]
#[derive(Clone, Debug)]
pub(crate) struct PyPayload {
    pub(crate) inner: CorePayload,
}

#[pymethods]
impl PyPayload {
    #[new]
    #[pyo3(signature = (mass, com = None, inertia = None))]
    fn new(mass: f64, com: Option<&Bound<'_, PyAny>>, inertia: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let com = match com {
            Some(c) => vec3("com", c)?,
            None => Vector3::zeros(),
        };
        let inertia = match inertia {
            Some(i) => mat3("inertia", i)?,
            None => Matrix3::zeros(),
        };
        let inner = CorePayload { mass, com, inertia };
        inner.validate().py()?;
        Ok(Self { inner })
    }

    /// Mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass
    }

    /// Centre of mass in the hand frame (m), shape (3,).
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.com.as_slice().to_vec().into_pyarray(py)
    }

    /// Inertia about the centre of mass (kg m^2), shape (3, 3).
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        output(py, false, 1, &[3, 3], self.inner.inertia.transpose().as_slice().to_vec())
    }

    fn __repr__(&self) -> String {
        format!("Payload(mass={}, com={:?})", self.inner.mass, self.inner.com.as_slice())
    }
}

/// One inverse-kinematics solution: joint vector (rad) and its branch
/// flags, the thesis's ARM, ELBOW, WRIST for the PUMA 560 and shoulder,
/// elbow, wrist for every arm (each +1 or -1; `arm` and `shoulder` are the same flag).
#[pyclass(module = "armduet._core", name = "IkSolution", frozen)]
#[derive(Clone, Debug)]
pub(crate) struct PyIkSolution {
    inner: IkSolution,
}

#[pymethods]
impl PyIkSolution {
    /// Joint vector (rad), shape (6,).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.q.as_slice().to_vec().into_pyarray(py)
    }
    /// ARM: +1 right arm, -1 left arm (the shoulder flag).
    #[getter]
    fn arm(&self) -> i8 {
        self.inner.config.arm
    }
    /// Shoulder: +1 when the wrist point is in front of the joint-1 axis, -1 behind (= `arm`).
    #[getter]
    fn shoulder(&self) -> i8 {
        self.inner.config.arm
    }
    /// ELBOW: +1 above, -1 below.
    #[getter]
    fn elbow(&self) -> i8 {
        self.inner.config.elbow
    }
    /// WRIST: +1 when sin q5 >= 0, else -1.
    #[getter]
    fn wrist(&self) -> i8 {
        self.inner.config.wrist
    }
    /// True when sin q5 ~ 0 and q4 was held at the reference (or 0).
    #[getter]
    fn wrist_singular(&self) -> bool {
        self.inner.wrist_singular
    }
    /// (ARM, ELBOW, WRIST).
    #[getter]
    fn flags(&self) -> (i8, i8, i8) {
        let c = self.inner.config;
        (c.arm, c.elbow, c.wrist)
    }
    fn __repr__(&self) -> String {
        let deg: Vec<String> = self.inner.q.iter().map(|v| format!("{:.4}", v.to_degrees())).collect();
        format!("IkSolution(q_deg=[{}], {})", deg.join(", "), self.inner.config)
    }
}

fn payload_of(p: Option<&PyPayload>) -> CorePayload {
    p.map_or_else(CorePayload::none, |p| p.inner)
}

/// q (8, 6) or (N, 8, 6), flags (8, 3), found (8,) or (N, 8).
type Branches<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArray2<i8>>, Bound<'py, PyAny>);
/// Two arrays of one shape (tau_min, tau_max).
type Pair<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

/// The two kinds of arm value: the thesis's PUMA 560 (closed forms) and any
/// other six-revolute chain.
#[derive(Clone, Debug)]
pub(crate) enum ArmData {
    Puma(Box<Puma560>),
    Serial(Box<SerialArm>),
}

/// A six-axis arm: the thesis's PUMA 560 (``Arm.puma560()``, also
/// ``armduet.Puma560()``), a built-in one (``armduet.arm("ur5e")``), or one
/// from a URDF file, a DH table or OPW parameters. SI units and radians;
/// every joint argument is shape (6,) or a batch (N, 6).
#[pyclass(module = "armduet._core", name = "Arm")]
#[derive(Clone, Debug)]
pub(crate) struct PyArm {
    data: ArmData,
    shared: Arc<dyn Arm>,
}

fn opts_err(gravity: f64) -> PyResult<()> {
    if !gravity.is_finite() {
        return Err(InvalidInputError::new_err(format!("gravity must be finite, got {gravity}")));
    }
    Ok(())
}

fn ranges_of(joint_ranges: Option<&Bound<'_, PyAny>>) -> PyResult<JointRanges> {
    let Some(r) = joint_ranges else {
        let pi = std::f64::consts::PI;
        return Ok(JointRanges { min: Joints::repeat(-pi), max: Joints::repeat(pi) });
    };
    let rows2 = rows("joint_ranges", r, 2)?;
    if !rows2.batch || rows2.len() != 6 {
        return Err(InvalidInputError::new_err("joint_ranges must have shape (6, 2): [min, max] per joint (rad)"));
    }
    let ranges = JointRanges {
        min: Joints::from_fn(|i, _| rows2.data[2 * i]),
        max: Joints::from_fn(|i, _| rows2.data[2 * i + 1]),
    };
    ranges.validate().py()?;
    Ok(ranges)
}

fn links_of(
    masses: Option<&Bound<'_, PyAny>>,
    coms: Option<&Bound<'_, PyAny>>,
    inertias: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<[LinkInertia; 6]>> {
    let Some(m) = masses else {
        if coms.is_some() || inertias.is_some() {
            return Err(InvalidInputError::new_err("coms and inertias need masses"));
        }
        return Ok(None);
    };
    let m = rows("masses", m, 6)?;
    let c = match coms {
        Some(c) => rows("coms", c, 3)?.data,
        None => vec![0.0; 18],
    };
    let i = match inertias {
        Some(i) => {
            let a = crate::convert::array(i)?;
            if a.as_array().shape() != [6, 3, 3] {
                return Err(InvalidInputError::new_err("inertias must have shape (6, 3, 3)"));
            }
            a.as_array().iter().copied().collect::<Vec<f64>>()
        }
        None => vec![0.0; 54],
    };
    if m.batch || c.len() != 18 {
        return Err(InvalidInputError::new_err("masses must have shape (6,), coms (6, 3)"));
    }
    Ok(Some(std::array::from_fn(|k| LinkInertia {
        mass: m.data[k],
        com: Vector3::new(c[3 * k], c[3 * k + 1], c[3 * k + 2]),
        inertia: Matrix3::from_row_slice(&i[9 * k..9 * k + 9]),
    })))
}

fn drives_of(armature: Option<&Bound<'_, PyAny>>) -> PyResult<[Drive; 6]> {
    let a = match armature {
        Some(a) => {
            let r = rows("armature", a, 6)?;
            if r.batch {
                return Err(InvalidInputError::new_err("armature must have shape (6,)"));
            }
            r.joints(0)
        }
        None => Joints::zeros(),
    };
    Ok(std::array::from_fn(|i| Drive {
        motor_inertia: a[i],
        gear_ratio: 1.0,
        viscous: 0.0,
        coulomb_positive: 0.0,
        coulomb_negative: 0.0,
    }))
}

fn flat_envelope() -> TorqueEnvelope {
    let peak = Joints::repeat(armduet_core::urdf::NO_EFFORT_LIMIT);
    TorqueEnvelope { peak, stall: peak * 2.0, no_load_speed: Joints::repeat(1e6) }
}

fn poses_out<'py>(py: Python<'py>, ps: &[Pose], batch: bool, n: usize, item: &[usize]) -> Bound<'py, PyArrayDyn<f64>> {
    let mut v = Vec::with_capacity(ps.len() * 16);
    for p in ps {
        pose_to_vec(p, &mut v);
    }
    output(py, batch, n, item, v)
}

impl PyArm {
    pub(crate) fn new_data(data: ArmData) -> Self {
        let shared: Arc<dyn Arm> = match &data {
            ArmData::Puma(p) => Arc::new((**p).clone()),
            ArmData::Serial(s) => Arc::new((**s).clone()),
        };
        Self { data, shared }
    }

    /// The arm for the core's planners, verifier, resolver and controllers.
    pub(crate) fn shared(&self) -> Arc<dyn Arm> {
        self.shared.clone()
    }

    fn arm(&self) -> &dyn Arm {
        self.shared.as_ref()
    }

    /// Refuses dynamics for an arm whose description lacks inertials.
    pub(crate) fn check_dynamics(&self) -> PyResult<()> {
        self.arm().check_dynamics().py()
    }

    fn info(&self) -> Option<&ArmInfo> {
        match &self.data {
            ArmData::Puma(_) => None,
            ArmData::Serial(s) => Some(&s.info),
        }
    }

    fn serial(data: SerialArm, motor_inertia: bool, friction: bool, gravity: f64) -> PyResult<Self> {
        opts_err(gravity)?;
        let mut s = data;
        s.set_dynamics_options(motor_inertia, friction, gravity);
        Ok(Self::new_data(ArmData::Serial(Box::new(s))))
    }

    fn check_rows(&self, name: &'static str, r: &Rows, check_range: bool) -> PyResult<()> {
        if !check_range {
            return Ok(());
        }
        for i in 0..r.len() {
            self.arm()
                .joint_ranges()
                .check(&r.joints(i))
                .map_err(|e| to_py(e, r.batch.then(|| format!("{name} row {i}"))))?;
        }
        Ok(())
    }

    fn map_joints<'py, const OUT: usize>(
        &self,
        py: Python<'py>,
        quantity: &str,
        q: &Bound<'py, PyAny>,
        check_range: bool,
        item: &[usize],
        f: impl Fn(&Joints) -> [f64; OUT] + Sync,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let q = rows("q", q, 6)?;
        self.check_rows("q", &q, check_range)?;
        let n = q.len();
        let mut data = Vec::with_capacity(n * OUT);
        py.detach(|| {
            for i in 0..n {
                data.extend_from_slice(&f(&q.joints(i)));
            }
        });
        finite_output(py, quantity, q.batch, n, item, data)
    }
}

fn row_major6(m: &nalgebra::Matrix6<f64>) -> [f64; 36] {
    std::array::from_fn(|k| m[(k / 6, k % 6)])
}

fn arr6(v: &Joints) -> [f64; 6] {
    std::array::from_fn(|i| v[i])
}

fn pose16(p: &Pose) -> [f64; 16] {
    let h = p.to_homogeneous();
    std::array::from_fn(|k| h[k / 4][k % 4])
}

impl PyArm {
    #[allow(clippy::too_many_arguments)]
    fn assemble(
        name: &str,
        chain: armduet_core::chain::SerialChain,
        masses: Option<&Bound<'_, PyAny>>,
        coms: Option<&Bound<'_, PyAny>>,
        inertias: Option<&Bound<'_, PyAny>>,
        armature: Option<&Bound<'_, PyAny>>,
        joint_ranges: Option<&Bound<'_, PyAny>>,
        gravity: f64,
    ) -> PyResult<Self> {
        let links = links_of(masses, coms, inertias)?;
        let mut arm = SerialArm::new(
            name,
            chain,
            links.unwrap_or([LinkInertia::zero(); 6]),
            drives_of(armature)?,
            ranges_of(joint_ranges)?,
            flat_envelope(),
        )
        .py()?;
        arm.info.key = name.to_string();
        arm.info.joint_names = (1..=6).map(|i| format!("joint_{i}")).collect();
        arm.info.link_names = (0..=6).map(|i| format!("link_{i}")).collect();
        arm.info.notes.push("no torque limits given: the torque envelope never binds".into());
        if links.is_none() {
            arm.info.missing_inertials = (1..=6).map(|i| format!("link_{i}")).collect();
        }
        Self::serial(arm, true, false, gravity)
    }
}

/// Names of the built-in arms (``armduet.arm(name)``), "puma560" first.
#[pyfunction]
pub(crate) fn arm_names() -> Vec<&'static str> {
    armduet_core::registry::names()
}
