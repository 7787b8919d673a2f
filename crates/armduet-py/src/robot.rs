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
use pyo3::types::{PyAny, PyDict};

use crate::convert::{finite_output, mat3, output, pose_to_vec, poses, rows, same_layout, vec3, Rows};
use crate::errors::{guard, to_py, IntoPyResult, InvalidInputError};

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
        finite_output(py, "result", q.batch, n, item, data)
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

#[pymethods]
impl PyArm {
    /// The thesis's PUMA 560 (Appendix A geometry; CAH94 inertias; AKB86 /
    /// Corke 1996 torque envelope). motor_inertia: rotor inertia G^2 Jm;
    /// friction: CAH94 viscous and Coulomb friction; gravity (m/s^2) along -z.
    #[staticmethod]
    #[pyo3(signature = (*, motor_inertia = true, friction = false, gravity = 9.81))]
    fn puma560(motor_inertia: bool, friction: bool, gravity: f64) -> PyResult<Self> {
        guard(|| {
            opts_err(gravity)?;
            let p = Puma560::with_options(motor_inertia, friction, gravity);
            p.validate().py()?;
            Ok(Self::new_data(ArmData::Puma(Box::new(p))))
        })
    }

    /// A built-in arm by name (see ``armduet.arm_names()``); ModelError lists the known names.
    #[staticmethod]
    #[pyo3(signature = (name, *, motor_inertia = true, friction = false, gravity = 9.81))]
    fn builtin(name: &str, motor_inertia: bool, friction: bool, gravity: f64) -> PyResult<Self> {
        guard(|| {
            if name == "puma560" {
                return Self::puma560(motor_inertia, friction, gravity);
            }
            Self::serial(armduet_core::registry::serial_arm(name).py()?, motor_inertia, friction, gravity)
        })
    }

    /// An arm from a URDF file, from ``base_link`` (default: the root) to
    /// ``tip_link`` (default: the end of the single chain). Meshes and
    /// ``package://`` URIs are ignored; xacro must be expanded first.
    #[staticmethod]
    #[pyo3(signature = (path, *, base_link = None, tip_link = None, motor_inertia = true, gravity = 9.81))]
    fn from_urdf(
        path: std::path::PathBuf,
        base_link: Option<&str>,
        tip_link: Option<&str>,
        motor_inertia: bool,
        gravity: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let source = path.display().to_string();
            let text = std::fs::read_to_string(&path).map_err(|e| {
                to_py(Error::Model { source_name: source.clone(), element: "file".into(), detail: e.to_string() }, None)
            })?;
            let mut arm = armduet_core::urdf::arm_from_urdf(&text, &source, base_link, tip_link).py()?;
            arm.info.key = path.file_stem().map_or(source.clone(), |s| s.to_string_lossy().into_owned());
            Self::serial(arm, motor_inertia, false, gravity)
        })
    }

    /// As ``from_urdf``, from URDF text; ``source`` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, *, base_link = None, tip_link = None, source = "urdf", motor_inertia = true, gravity = 9.81))]
    fn from_urdf_string(
        text: &str,
        base_link: Option<&str>,
        tip_link: Option<&str>,
        source: &str,
        motor_inertia: bool,
        gravity: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let arm = armduet_core::urdf::arm_from_urdf(text, source, base_link, tip_link).py()?;
            Self::serial(arm, motor_inertia, false, gravity)
        })
    }

    /// An arm from a data file in the registry's TOML format (the files of crates/armduet-core/data/arms/).
    #[staticmethod]
    #[pyo3(signature = (path, *, motor_inertia = true, gravity = 9.81))]
    fn from_file(path: std::path::PathBuf, motor_inertia: bool, gravity: f64) -> PyResult<Self> {
        guard(|| {
            let source = path.display().to_string();
            let text = std::fs::read_to_string(&path).map_err(|e| {
                to_py(Error::Model { source_name: source.clone(), element: "file".into(), detail: e.to_string() }, None)
            })?;
            Self::serial(armduet_core::registry::arm_from_toml(&text, &source).py()?, motor_inertia, false, gravity)
        })
    }

    /// An arm from a DH table, shape (6, 4): rows (a m, alpha rad, d m,
    /// offset rad); standard DH (A_i = Rz(q + offset) Tz(d) Tx(a) Rx(alpha))
    /// or, with ``modified``, Craig's (row i holds a_{i-1}, alpha_{i-1}, d_i,
    /// offset_i). Link masses (6,), centres of mass (6, 3) and inertias
    /// (6, 3, 3) in the DH link frames are needed for dynamics; ``armature``
    /// (6,) is the reflected rotor inertia (kg m^2).
    #[staticmethod]
    #[pyo3(signature = (table, *, modified = false, joint_ranges = None, masses = None, coms = None, inertias = None,
        armature = None, name = "DH arm", gravity = 9.81))]
    #[allow(clippy::too_many_arguments)]
    fn from_dh(
        table: &Bound<'_, PyAny>,
        modified: bool,
        joint_ranges: Option<&Bound<'_, PyAny>>,
        masses: Option<&Bound<'_, PyAny>>,
        coms: Option<&Bound<'_, PyAny>>,
        inertias: Option<&Bound<'_, PyAny>>,
        armature: Option<&Bound<'_, PyAny>>,
        name: &str,
        gravity: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let t = rows("table", table, 4)?;
            if !t.batch || t.len() != 6 {
                return Err(InvalidInputError::new_err("table must have shape (6, 4): a, alpha, d, offset per joint"));
            }
            let links: [DhLink; 6] = std::array::from_fn(|i| DhLink {
                a: t.data[4 * i],
                alpha: t.data[4 * i + 1],
                d: t.data[4 * i + 2],
                offset: t.data[4 * i + 3],
            });
            let chain = if modified {
                armduet_core::dh::modified_dh_chain(&links, Pose::identity())
            } else {
                armduet_core::dh::DhChain { links }.to_chain()
            };
            Self::assemble(name, chain, masses, coms, inertias, armature, joint_ranges, gravity)
        })
    }

    /// An arm from the seven OPW parameters (m) of ROS-Industrial's
    /// ``opw_kinematics`` (theta_i = sign_i q_i - offset_i; offsets rad).
    #[staticmethod]
    #[pyo3(signature = (a1, a2, b, c1, c2, c3, c4, *, offsets = None, sign_corrections = None, joint_ranges = None,
        masses = None, coms = None, inertias = None, armature = None, name = "OPW arm", gravity = 9.81))]
    #[allow(clippy::too_many_arguments)]
    fn from_opw(
        a1: f64,
        a2: f64,
        b: f64,
        c1: f64,
        c2: f64,
        c3: f64,
        c4: f64,
        offsets: Option<[f64; 6]>,
        sign_corrections: Option<[i8; 6]>,
        joint_ranges: Option<&Bound<'_, PyAny>>,
        masses: Option<&Bound<'_, PyAny>>,
        coms: Option<&Bound<'_, PyAny>>,
        inertias: Option<&Bound<'_, PyAny>>,
        armature: Option<&Bound<'_, PyAny>>,
        name: &str,
        gravity: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let p = OpwParameters {
                a1,
                a2,
                b,
                c1,
                c2,
                c3,
                c4,
                offsets: offsets.unwrap_or([0.0; 6]),
                sign_corrections: sign_corrections.unwrap_or([1; 6]),
            };
            let chain = p.chain().py()?;
            Self::assemble(name, chain, masses, coms, inertias, armature, joint_ranges, gravity)
        })
    }

    /// The same arm with its inverse kinematics by the numerical solver
    /// (damped least squares seeded from the closed form), for cross-checks.
    fn with_numeric_ik(&self) -> PyResult<Self> {
        guard(|| {
            let s = match &self.data {
                ArmData::Puma(_) => armduet_core::registry::puma_as_serial(),
                ArmData::Serial(s) => (**s).clone(),
            };
            Ok(Self::new_data(ArmData::Serial(Box::new(s.with_numeric_ik()))))
        })
    }

    /// Hand pose(s) in the base frame: (4, 4) or (N, 4, 4).
    #[pyo3(signature = (q, *, check_range = true))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| self.map_joints::<16>(py, q, check_range, &[4, 4], |q| pose16(&self.arm().fk(q))))
    }

    /// Frame 0 (base) and link frames 1..6 in the base frame: (7, 4, 4) or (N, 7, 4, 4).
    /// For the PUMA 560 these are the DH frames of Appendix A.
    #[pyo3(signature = (q, *, check_range = true))]
    fn link_frames<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.map_joints::<112>(py, q, check_range, &[7, 4, 4], |q| {
                let f = self.arm().link_frames(q);
                std::array::from_fn(|k| pose16(&f[k / 16])[k % 16])
            })
        })
    }

    /// Points that draw the arm, base frame (m): (14, 3) or (N, 14, 3):
    /// the base origin, then per joint its axis point and the foot of the
    /// next point on its axis, then the hand origin (for the PUMA 560: the
    /// DH frames' origins and the points d_i along z_{i-1}).
    #[pyo3(signature = (q, *, check_range = false))]
    fn skeleton<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.map_joints::<42>(py, q, check_range, &[14, 3], |q| {
                let p = self.arm().skeleton(q);
                std::array::from_fn(|k| p[k / 3][k % 3])
            })
        })
    }

    /// Inverse kinematics of one (4, 4) hand pose.
    ///
    /// Returns every in-range solution (list of IkSolution), filtered by the
    /// flags given (arm (= shoulder), elbow, wrist: +1 or -1), sorted
    /// nearest-first to `nearest` (rad) when given. Raises UnreachableError
    /// with the distance outside the workspace, or NoSolutionError when flags
    /// or ranges exclude all.
    #[pyo3(signature = (pose, *, arm = None, elbow = None, wrist = None, nearest = None, ignore_ranges = false))]
    fn ik(
        &self,
        pose: &Bound<'_, PyAny>,
        arm: Option<i8>,
        elbow: Option<i8>,
        wrist: Option<i8>,
        nearest: Option<&Bound<'_, PyAny>>,
        ignore_ranges: bool,
    ) -> PyResult<Vec<PyIkSolution>> {
        guard(|| {
            let (targets, batch) = poses("pose", pose)?;
            if batch {
                return Err(InvalidInputError::new_err("ik takes one (4, 4) pose; use ik_branches for a batch"));
            }
            for (name, flag) in [("arm", arm), ("elbow", elbow), ("wrist", wrist)] {
                if let Some(f) = flag {
                    if f != 1 && f != -1 {
                        return Err(InvalidInputError::new_err(format!("{name} must be +1 or -1, got {f}")));
                    }
                }
            }
            let nearest = match nearest {
                Some(n) => {
                    let r = rows("nearest", n, 6)?;
                    if r.batch {
                        return Err(InvalidInputError::new_err("nearest must have shape (6,)"));
                    }
                    Some(r.joints(0))
                }
                None => None,
            };
            let sols = self.arm().ik(&targets[0], &IkQuery { config: None, nearest, ignore_ranges }).py()?;
            let keep = |s: &IkSolution| {
                arm.is_none_or(|a| a == s.config.arm)
                    && elbow.is_none_or(|e| e == s.config.elbow)
                    && wrist.is_none_or(|w| w == s.config.wrist)
            };
            let out: Vec<PyIkSolution> = sols.into_iter().filter(keep).map(|inner| PyIkSolution { inner }).collect();
            if out.is_empty() {
                let show = |f: Option<i8>| f.map_or("any".to_string(), |v| format!("{v:+}"));
                return Err(to_py(
                    Error::NoSolution {
                        detail: format!(
                            "no in-range solution has arm={}, elbow={}, wrist={}",
                            show(arm),
                            show(elbow),
                            show(wrist)
                        ),
                    },
                    None,
                ));
            }
            Ok(out)
        })
    }

    /// Every inverse-kinematics branch of (4, 4) or (N, 4, 4) poses,
    /// unfiltered, angles in (-pi, pi]: returns (q, flags, found) with q of
    /// shape (8, 6) or (N, 8, 6), flags (8, 3) in the fixed branch order, and
    /// found (8,) or (N, 8) bool: False where that branch does not reach
    /// (possible for arms with shoulder or wrist offsets; q is then zeros).
    fn ik_branches<'py>(&self, py: Python<'py>, pose: &Bound<'py, PyAny>) -> PyResult<Branches<'py>> {
        guard(|| {
            let (targets, batch) = poses("pose", pose)?;
            let mut data = Vec::with_capacity(targets.len() * 48);
            let mut found = Vec::with_capacity(targets.len() * 8);
            let mut failure: Option<(usize, Error)> = None;
            let order = Configuration::all();
            py.detach(|| {
                for (i, t) in targets.iter().enumerate() {
                    match self.arm().ik_branches(t, None) {
                        Ok(b) => {
                            for c in &order {
                                match b.iter().find(|s| s.config == *c) {
                                    Some(s) => {
                                        data.extend_from_slice(s.q.as_slice());
                                        found.push(true);
                                    }
                                    None => {
                                        data.extend_from_slice(&[0.0; 6]);
                                        found.push(false);
                                    }
                                }
                            }
                        }
                        Err(e) => {
                            failure = Some((i, e));
                            return;
                        }
                    }
                }
            });
            if let Some((i, e)) = failure {
                return Err(to_py(e, batch.then(|| format!("row {i}"))));
            }
            let flags: Vec<Vec<i8>> = order.iter().map(|c| vec![c.arm, c.elbow, c.wrist]).collect();
            let np = py.import("numpy")?;
            let mut shape = if batch { vec![targets.len()] } else { vec![] };
            shape.push(8);
            let found = np.call_method1("array", (found,))?.call_method1("reshape", (shape,))?;
            Ok((output(py, batch, targets.len(), &[8, 6], data), PyArray2::from_vec2(py, &flags)?, found))
        })
    }

    /// Branch flags (arm (= shoulder), elbow, wrist) of a joint vector.
    fn configuration(&self, q: &Bound<'_, PyAny>) -> PyResult<(i8, i8, i8)> {
        guard(|| {
            let r = rows("q", q, 6)?;
            if r.batch {
                return Err(InvalidInputError::new_err("configuration takes q of shape (6,)"));
            }
            let c = self.arm().configuration(&r.joints(0));
            Ok((c.arm, c.elbow, c.wrist))
        })
    }

    /// Geometric Jacobian (v; Omega) at the hand origin, base frame, eq. (2.6): (6, 6) or (N, 6, 6).
    #[pyo3(signature = (q, *, check_range = true))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| self.map_joints::<36>(py, q, check_range, &[6, 6], |q| row_major6(&self.arm().jacobian(q))))
    }

    /// Jdot(q, qd) qd (m/s^2 and rad/s^2), eq. (2.7): (6,) or (N, 6).
    #[pyo3(signature = (q, qd, *, check_range = true))]
    fn jdot_qdot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            let q = rows("q", q, 6)?;
            let qd = rows("qd", qd, 6)?;
            same_layout(&["q", "qd"], &[&q, &qd])?;
            self.check_rows("q", &q, check_range)?;
            let data = py.detach(|| {
                (0..q.len()).flat_map(|i| arr6(&self.arm().jdot_qdot(&q.joints(i), &qd.joints(i)))).collect()
            });
            finite_output(py, "jdot_qdot", q.batch, q.len(), &[6], data)
        })
    }

    /// Inverse dynamics tau (N m) by Newton-Euler: (6,) or (N, 6).
    #[pyo3(signature = (q, qd, qdd, *, payload = None, check_range = true))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        payload: Option<PyPayload>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.check_dynamics()?;
            let (q, qd, qdd) = (rows("q", q, 6)?, rows("qd", qd, 6)?, rows("qdd", qdd, 6)?);
            same_layout(&["q", "qd", "qdd"], &[&q, &qd, &qdd])?;
            self.check_rows("q", &q, check_range)?;
            let load = payload_of(payload.as_ref());
            let data = py.detach(|| {
                (0..q.len())
                    .flat_map(|i| {
                        arr6(&self.arm().inverse_dynamics(&q.joints(i), &qd.joints(i), &qdd.joints(i), &load))
                    })
                    .collect()
            });
            finite_output(py, "inverse_dynamics", q.batch, q.len(), &[6], data)
        })
    }

    /// Inertia matrix D(q) (kg m^2), eq. (3.20): (6, 6) or (N, 6, 6).
    #[pyo3(signature = (q, *, payload = None, check_range = true))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        payload: Option<PyPayload>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.check_dynamics()?;
            let load = payload_of(payload.as_ref());
            self.map_joints::<36>(py, q, check_range, &[6, 6], |q| row_major6(&self.arm().mass_matrix(q, &load)))
        })
    }

    /// Gravity torques c(q) (N m), eq. (3.20): (6,) or (N, 6).
    #[pyo3(signature = (q, *, payload = None, check_range = true))]
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        payload: Option<PyPayload>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.check_dynamics()?;
            let load = payload_of(payload.as_ref());
            self.map_joints::<6>(py, q, check_range, &[6], |q| arr6(&self.arm().gravity(q, &load)))
        })
    }

    /// Coriolis and centrifugal torques h(q, qd) (N m), eq. (3.20): (6,) or (N, 6).
    #[pyo3(signature = (q, qd, *, payload = None, check_range = true))]
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        payload: Option<PyPayload>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.check_dynamics()?;
            let (q, qd) = (rows("q", q, 6)?, rows("qd", qd, 6)?);
            same_layout(&["q", "qd"], &[&q, &qd])?;
            self.check_rows("q", &q, check_range)?;
            let load = payload_of(payload.as_ref());
            let data = py.detach(|| {
                (0..q.len()).flat_map(|i| arr6(&self.arm().coriolis(&q.joints(i), &qd.joints(i), &load))).collect()
            });
            finite_output(py, "coriolis", q.batch, q.len(), &[6], data)
        })
    }

    /// Forward dynamics qdd (rad/s^2) for applied torques tau (N m): (6,) or (N, 6).
    #[pyo3(signature = (q, qd, tau, *, payload = None, check_range = true))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        payload: Option<PyPayload>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.check_dynamics()?;
            let (q, qd, tau) = (rows("q", q, 6)?, rows("qd", qd, 6)?, rows("tau", tau, 6)?);
            same_layout(&["q", "qd", "tau"], &[&q, &qd, &tau])?;
            self.check_rows("q", &q, check_range)?;
            let load = payload_of(payload.as_ref());
            let mut data = Vec::with_capacity(q.len() * 6);
            for i in 0..q.len() {
                let qdd = self
                    .arm()
                    .forward_dynamics(&q.joints(i), &qd.joints(i), &tau.joints(i), &load)
                    .map_err(|e| to_py(e, q.batch.then(|| format!("row {i}"))))?;
                data.extend_from_slice(qdd.as_slice());
            }
            Ok(output(py, q.batch, q.len(), &[6], data))
        })
    }

    /// Torque limits (tau_min, tau_max) (N m) at (q, qd), eq. (3.23): each (6,) or (N, 6).
    fn torque_limits<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Pair<'py>> {
        guard(|| {
            let (q, qd) = (rows("q", q, 6)?, rows("qd", qd, 6)?);
            same_layout(&["q", "qd"], &[&q, &qd])?;
            let (mut lo, mut hi) = (Vec::new(), Vec::new());
            for i in 0..q.len() {
                let (l, h) = self.arm().torque_limits(&q.joints(i), &qd.joints(i));
                lo.extend_from_slice(l.as_slice());
                hi.extend_from_slice(h.as_slice());
            }
            Ok((output(py, q.batch, q.len(), &[6], lo), output(py, q.batch, q.len(), &[6], hi)))
        })
    }

    /// Replaces the torque envelope: peak (tau_I), stall (tau_0), no-load speed (rad/s), each (6,).
    fn set_torque_envelope(
        &mut self,
        peak: &Bound<'_, PyAny>,
        stall: &Bound<'_, PyAny>,
        no_load_speed: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        guard(|| {
            let get = |name: &'static str, o: &Bound<'_, PyAny>| -> PyResult<Joints> {
                let r = rows(name, o, 6)?;
                if r.batch {
                    return Err(InvalidInputError::new_err(format!("{name} must have shape (6,)")));
                }
                Ok(r.joints(0))
            };
            let env = TorqueEnvelope {
                peak: get("peak", peak)?,
                stall: get("stall", stall)?,
                no_load_speed: get("no_load_speed", no_load_speed)?,
            };
            env.validate().py()?;
            let data = match &self.data {
                ArmData::Puma(p) => {
                    let mut p = p.clone();
                    p.envelope = env;
                    ArmData::Puma(p)
                }
                ArmData::Serial(s) => {
                    let mut s = s.clone();
                    s.set_envelope(env).py()?;
                    ArmData::Serial(s)
                }
            };
            *self = Self::new_data(data);
            Ok(())
        })
    }

    /// Torque envelope as a dict of (6,) arrays: peak, stall (N m), no_load_speed (rad/s).
    #[getter]
    fn torque_envelope<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let e = self.arm().torque_envelope();
        d.set_item("peak", e.peak.as_slice().to_vec().into_pyarray(py))?;
        d.set_item("stall", e.stall.as_slice().to_vec().into_pyarray(py))?;
        d.set_item("no_load_speed", e.no_load_speed.as_slice().to_vec().into_pyarray(py))?;
        Ok(d)
    }

    /// The data's smoothness bounds as a dict of (6,) arrays (rad/s, rad/s^2,
    /// rad/s^3: velocity, acceleration, jerk), or None (the PUMA's are the
    /// thesis's Table 6.2, given by ``Limits.table_6_2()``).
    #[getter]
    fn smoothness_limits<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(b) = self.arm().smoothness_limits() else { return Ok(None) };
        let d = PyDict::new(py);
        d.set_item("velocity", b.velocity.as_slice().to_vec().into_pyarray(py))?;
        d.set_item("acceleration", b.acceleration.as_slice().to_vec().into_pyarray(py))?;
        d.set_item("jerk", b.jerk.as_slice().to_vec().into_pyarray(py))?;
        Ok(Some(d))
    }

    /// Standard DH table of the chain, shape (6, 4): columns a (m), alpha
    /// (rad), d (m), offset (rad), with theta_i = dh_signs_i q_i + offset_i.
    /// The PUMA 560's is Appendix A's; other arms' is found from the axes
    /// (DH frame 0 is ``dh_base`` in the base frame). ParameterError when
    /// two consecutive axes coincide.
    #[getter]
    fn dh<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let links = match &self.data {
            ArmData::Puma(p) => p.model.chain.links,
            ArmData::Serial(s) => match s.dh_form() {
                Some(f) => f.links,
                None => armduet_core::dh::DhForm::of_chain(s.chain_model().chain()).py()?.links,
            },
        };
        Ok(output(py, false, 1, &[6, 4], links.iter().flat_map(|l| [l.a, l.alpha, l.d, l.offset]).collect()))
    }

    /// Joint ranges (rad), shape (6, 2): [min, max] per joint.
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let r = self.arm().joint_ranges();
        output(py, false, 1, &[6, 2], (0..6).flat_map(|i| [r.min[i], r.max[i]]).collect())
    }

    /// Joint frames X_i (before the joint's rotation, z along its axis) in
    /// the previous body frame, shape (6, 4, 4); body frame i is X_i
    /// turned by (q_i + joint_offsets_i) about z. The MuJoCo plant is built on these.
    #[getter]
    fn joint_origins<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let c = self.arm().chain_model().chain();
        poses_out(py, &c.joints, false, 1, &[6, 4, 4])
    }

    /// Constant joint offsets of the chain (rad), shape (6,): body angle = q + offset.
    #[getter]
    fn joint_offsets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.arm().chain_model().chain().offsets.to_vec().into_pyarray(py)
    }

    /// The hand frame in body frame 6, shape (4, 4).
    #[getter]
    fn tip_frame<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        poses_out(py, &[self.arm().chain_model().chain().tip], false, 1, &[4, 4])
    }

    /// Link frame i in body frame i, shape (6, 4, 4).
    #[getter]
    fn link_in_body<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        poses_out(py, &self.arm().chain_model().chain().link_in_body, false, 1, &[6, 4, 4])
    }

    /// Link masses (kg), shape (6,).
    #[getter]
    fn link_masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.arm().chain_model().links().iter().map(|l| l.mass).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Link centres of mass in their link frames (m), shape (6, 3).
    #[getter]
    fn link_coms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let l = self.arm().chain_model().links();
        output(py, false, 1, &[6, 3], l.iter().flat_map(|l| [l.com.x, l.com.y, l.com.z]).collect())
    }

    /// Link inertias about their centres of mass, link-frame axes (kg m^2), shape (6, 3, 3).
    #[getter]
    fn link_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let l = self.arm().chain_model().links();
        output(
            py,
            false,
            1,
            &[6, 3, 3],
            l.iter().flat_map(|l| (0..9).map(move |k| l.inertia[(k / 3, k % 3)])).collect(),
        )
    }

    /// Link centres of mass in their body frames (m), shape (6, 3).
    #[getter]
    fn body_coms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let m = self.arm().chain_model();
        output(py, false, 1, &[6, 3], (0..6).flat_map(|i| m.link_in_body_frame(i).com.as_slice().to_vec()).collect())
    }

    /// Link inertias about their centres of mass, body-frame axes (kg m^2), shape (6, 3, 3).
    #[getter]
    fn body_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let m = self.arm().chain_model();
        let data = (0..6)
            .flat_map(|i| {
                let t = m.link_in_body_frame(i).inertia;
                (0..9).map(move |k| t[(k / 3, k % 3)])
            })
            .collect();
        output(py, false, 1, &[6, 3, 3], data)
    }

    /// Rotor inertias, motor side (kg m^2), shape (6,).
    #[getter]
    fn motor_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.arm().chain_model().drives.iter().map(|d| d.motor_inertia).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Gear ratios G (motor angle / joint angle), shape (6,).
    #[getter]
    fn gear_ratios<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.arm().chain_model().drives.iter().map(|d| d.gear_ratio).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Rotor inertia reflected to the joints, G^2 Jm (kg m^2), shape (6,); zero entries if motor_inertia is off.
    #[getter]
    fn reflected_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let on = self.motor_inertia();
        self.arm()
            .chain_model()
            .drives
            .iter()
            .map(|d| if on { d.reflected_inertia() } else { 0.0 })
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// Joint-side friction per joint, shape (6, 3): viscous (N m s/rad), Coulomb + and - (N m).
    #[getter]
    fn friction_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let data = self
            .arm()
            .chain_model()
            .drives
            .iter()
            .flat_map(|d| [d.viscous, d.coulomb_positive, d.coulomb_negative])
            .collect();
        output(py, false, 1, &[6, 3], data)
    }

    /// Whether rotor inertia is included.
    #[getter]
    fn motor_inertia(&self) -> bool {
        match &self.data {
            ArmData::Puma(p) => p.model.motor_inertia,
            ArmData::Serial(s) => s.chain_model().motor_inertia,
        }
    }

    /// Whether friction is included.
    #[getter]
    fn friction(&self) -> bool {
        match &self.data {
            ArmData::Puma(p) => p.model.friction,
            ArmData::Serial(s) => s.chain_model().friction,
        }
    }

    /// Gravity vector in the base frame (m/s^2), shape (3,).
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = match &self.data {
            ArmData::Puma(p) => p.model.gravity,
            ArmData::Serial(s) => s.chain_model().gravity,
        };
        g.as_slice().to_vec().into_pyarray(py)
    }

    /// The arm's name, e.g. "PUMA 560", "Universal Robots UR5e".
    #[getter]
    fn name(&self) -> String {
        self.arm().name().to_string()
    }

    /// The registry name or file stem, e.g. "puma560", "ur5e".
    #[getter]
    fn key(&self) -> String {
        self.info().map_or("puma560".to_string(), |i| i.key.clone())
    }

    /// The inverse-kinematics solver: "puma560" (the thesis's closed form), "opw", "ur" or "numeric".
    #[getter]
    fn family(&self) -> &'static str {
        match &self.data {
            ArmData::Puma(_) => "puma560",
            ArmData::Serial(s) => s.family(),
        }
    }

    /// What the data say about themselves: sources, notes (estimates),
    /// joint and link names, links without inertial, whether the inertias
    /// are estimates, and collision capsules (link, a, b in the link frame
    /// (m), radius (m)).
    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("name", self.name())?;
        d.set_item("key", self.key())?;
        d.set_item("family", self.family())?;
        let puma = ArmInfo {
            key: "puma560".into(),
            sources: vec![
                "B. H. Lee 1985, Appendix A (geometry, joint ranges)".into(),
                "Corke and Armstrong-Helouvry 1994 (CAH94): link inertias, drives".into(),
                "Armstrong, Khatib and Burdick 1986, Table 7: peak torques; Corke 1996, Table 2.21: no-load speeds"
                    .into(),
            ],
            notes: vec![
                "Link 1's mass is 0 and link 3's inertia violates the triangle inequality, as published (CAH94)".into(),
                "Smoothness bounds are the thesis's Table 6.2 (limits = \"table_6_2\")".into(),
            ],
            joint_names: (1..=6).map(|i| format!("joint {i}")).collect(),
            link_names: (0..=6).map(|i| format!("link {i}")).collect(),
            tip_link: "hand".into(),
            ..ArmInfo::default()
        };
        let info = self.info().unwrap_or(&puma);
        d.set_item("sources", info.sources.clone())?;
        d.set_item("notes", info.notes.clone())?;
        d.set_item("joint_names", info.joint_names.clone())?;
        d.set_item("link_names", info.link_names.clone())?;
        d.set_item("tip_link", info.tip_link.clone())?;
        d.set_item("missing_inertials", info.missing_inertials.clone())?;
        d.set_item("inertia_estimated", info.inertia_estimated)?;
        let caps = pyo3::types::PyList::empty(py);
        for c in &info.capsules {
            let cd = PyDict::new(py);
            cd.set_item("link", c.link)?;
            cd.set_item("a", c.a.as_slice().to_vec())?;
            cd.set_item("b", c.b.as_slice().to_vec())?;
            cd.set_item("radius", c.radius)?;
            caps.append(cd)?;
        }
        d.set_item("capsules", caps)?;
        Ok(d)
    }

    /// The arm as URDF text (canonical frames, body-frame inertials, rotor inertia left out).
    #[pyo3(signature = (name = None))]
    fn to_urdf(&self, name: Option<&str>) -> String {
        armduet_core::urdf::to_urdf(self.arm(), name.unwrap_or(&self.key()))
    }

    fn __repr__(&self) -> String {
        format!(
            "Arm({:?}, family={}, motor_inertia={}, friction={})",
            self.key(),
            self.family(),
            self.motor_inertia(),
            self.friction()
        )
    }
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
