//! `Puma560`, `Payload` and `IkSolution` for Python.

use armduet_core::dynamics::Payload as CorePayload;
use armduet_core::error::Error;
use armduet_core::limits::{Joints, TorqueEnvelope};
use armduet_core::prelude::*;
use nalgebra::{Matrix3, Vector3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyAny;

use crate::convert::{mat3, output, pose_to_vec, poses, rows, same_layout, vec3, Rows};
use crate::errors::{to_py, IntoPyResult, InvalidInputError};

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

/// One inverse-kinematics solution: joint vector (rad) and the thesis's
/// configuration flags ARM, ELBOW, WRIST (each +1 or -1).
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
    /// ARM: +1 right arm, -1 left arm.
    #[getter]
    fn arm(&self) -> i8 {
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

/// The PUMA 560 of the thesis (Appendix A geometry; CAH94 inertias; AKB86 /
/// Corke 1996 torque envelope). SI units and radians; every joint argument
/// is shape (6,) or a batch (N, 6).
#[pyclass(module = "armduet._core", name = "Puma560")]
#[derive(Clone, Debug)]
pub(crate) struct PyPuma560 {
    inner: Puma560,
}

impl PyPuma560 {
    pub(crate) fn core(&self) -> &Puma560 {
        &self.inner
    }

    fn check_rows(&self, name: &'static str, r: &Rows, check_range: bool) -> PyResult<()> {
        if !check_range {
            return Ok(());
        }
        for i in 0..r.len() {
            self.inner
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
        Ok(output(py, q.batch, n, item, data))
    }
}

fn row_major6(m: &nalgebra::Matrix6<f64>) -> [f64; 36] {
    std::array::from_fn(|k| m[(k / 6, k % 6)])
}

fn arr6(v: &Joints) -> [f64; 6] {
    std::array::from_fn(|i| v[i])
}

#[pymethods]
impl PyPuma560 {
    /// motor_inertia: include rotor inertia G^2 Jm (CAH94) in the dynamics.
    /// friction: include CAH94 viscous and Coulomb friction.
    /// gravity: magnitude (m/s^2) along -z of the base frame.
    #[new]
    #[pyo3(signature = (*, motor_inertia = true, friction = false, gravity = 9.81))]
    fn new(motor_inertia: bool, friction: bool, gravity: f64) -> PyResult<Self> {
        let mut inner = Puma560::new();
        inner.model.motor_inertia = motor_inertia;
        inner.model.friction = friction;
        inner.model.gravity = Vector3::new(0.0, 0.0, -gravity);
        inner.validate().py()?;
        Ok(Self { inner })
    }

    /// Hand pose(s) in the base frame: (4, 4) or (N, 4, 4).
    #[pyo3(signature = (q, *, check_range = true))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.map_joints::<16>(py, q, check_range, &[4, 4], |q| {
            let mut v = Vec::with_capacity(16);
            pose_to_vec(&self.inner.fk(q), &mut v);
            v.try_into().expect("16 entries")
        })
    }

    /// Inverse kinematics of one (4, 4) hand pose.
    ///
    /// Returns every in-range solution (list of IkSolution), filtered by the
    /// flags given (arm, elbow, wrist: +1 or -1), sorted nearest-first to
    /// `nearest` (rad) when given. Raises UnreachableError with the distance
    /// outside the workspace, or NoSolutionError when flags or ranges exclude all.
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
        let sols = self.inner.ik(&targets[0], &IkQuery { config: None, nearest, ignore_ranges }).py()?;
        let keep = |s: &IkSolution| {
            arm.is_none_or(|a| a == s.config.arm)
                && elbow.is_none_or(|e| e == s.config.elbow)
                && wrist.is_none_or(|w| w == s.config.wrist)
        };
        let out: Vec<PyIkSolution> = sols.into_iter().filter(keep).map(|inner| PyIkSolution { inner }).collect();
        if out.is_empty() {
            return Err(to_py(
                Error::NoSolution {
                    detail: {
                        let show = |f: Option<i8>| f.map_or("any".to_string(), |v| format!("{v:+}"));
                        format!(
                            "no in-range solution has arm={}, elbow={}, wrist={}",
                            show(arm),
                            show(elbow),
                            show(wrist)
                        )
                    },
                },
                None,
            ));
        }
        Ok(out)
    }

    /// All eight analytic branches of (4, 4) or (N, 4, 4) poses, unfiltered,
    /// angles in (-pi, pi]: returns (q, flags) with q of shape (8, 6) or
    /// (N, 8, 6) and flags (8, 3) in the fixed branch order.
    fn ik_branches<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArray2<i8>>)> {
        let (targets, batch) = poses("pose", pose)?;
        let mut data = Vec::with_capacity(targets.len() * 48);
        let mut failure: Option<(usize, Error)> = None;
        py.detach(|| {
            for (i, t) in targets.iter().enumerate() {
                match self.inner.ik_branches(t, None) {
                    Ok(b) => b.iter().for_each(|s| data.extend_from_slice(s.q.as_slice())),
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
        let flags: Vec<Vec<i8>> = Configuration::all().iter().map(|c| vec![c.arm, c.elbow, c.wrist]).collect();
        Ok((output(py, batch, targets.len(), &[8, 6], data), PyArray2::from_vec2(py, &flags)?))
    }

    /// Configuration flags (ARM, ELBOW, WRIST) of a joint vector.
    fn configuration(&self, q: &Bound<'_, PyAny>) -> PyResult<(i8, i8, i8)> {
        let r = rows("q", q, 6)?;
        if r.batch {
            return Err(InvalidInputError::new_err("configuration takes q of shape (6,)"));
        }
        let c = self.inner.configuration(&r.joints(0));
        Ok((c.arm, c.elbow, c.wrist))
    }

    /// Geometric Jacobian (v; Omega) at the hand origin, base frame, eq. (2.6): (6, 6) or (N, 6, 6).
    #[pyo3(signature = (q, *, check_range = true))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.map_joints::<36>(py, q, check_range, &[6, 6], |q| row_major6(&self.inner.jacobian(q)))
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
        let q = rows("q", q, 6)?;
        let qd = rows("qd", qd, 6)?;
        same_layout(&["q", "qd"], &[&q, &qd])?;
        self.check_rows("q", &q, check_range)?;
        let data =
            py.detach(|| (0..q.len()).flat_map(|i| arr6(&self.inner.jdot_qdot(&q.joints(i), &qd.joints(i)))).collect());
        Ok(output(py, q.batch, q.len(), &[6], data))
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
        let (q, qd, qdd) = (rows("q", q, 6)?, rows("qd", qd, 6)?, rows("qdd", qdd, 6)?);
        same_layout(&["q", "qd", "qdd"], &[&q, &qd, &qdd])?;
        self.check_rows("q", &q, check_range)?;
        let load = payload_of(payload.as_ref());
        let data = py.detach(|| {
            (0..q.len())
                .flat_map(|i| arr6(&self.inner.inverse_dynamics(&q.joints(i), &qd.joints(i), &qdd.joints(i), &load)))
                .collect()
        });
        Ok(output(py, q.batch, q.len(), &[6], data))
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
        let load = payload_of(payload.as_ref());
        self.map_joints::<36>(py, q, check_range, &[6, 6], |q| row_major6(&self.inner.mass_matrix(q, &load)))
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
        let load = payload_of(payload.as_ref());
        self.map_joints::<6>(py, q, check_range, &[6], |q| arr6(&self.inner.gravity(q, &load)))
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
        let (q, qd) = (rows("q", q, 6)?, rows("qd", qd, 6)?);
        same_layout(&["q", "qd"], &[&q, &qd])?;
        self.check_rows("q", &q, check_range)?;
        let load = payload_of(payload.as_ref());
        let data = py.detach(|| {
            (0..q.len()).flat_map(|i| arr6(&self.inner.coriolis(&q.joints(i), &qd.joints(i), &load))).collect()
        });
        Ok(output(py, q.batch, q.len(), &[6], data))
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
        let (q, qd, tau) = (rows("q", q, 6)?, rows("qd", qd, 6)?, rows("tau", tau, 6)?);
        same_layout(&["q", "qd", "tau"], &[&q, &qd, &tau])?;
        self.check_rows("q", &q, check_range)?;
        let load = payload_of(payload.as_ref());
        let mut data = Vec::with_capacity(q.len() * 6);
        for i in 0..q.len() {
            let qdd = self
                .inner
                .forward_dynamics(&q.joints(i), &qd.joints(i), &tau.joints(i), &load)
                .map_err(|e| to_py(e, q.batch.then(|| format!("row {i}"))))?;
            data.extend_from_slice(qdd.as_slice());
        }
        Ok(output(py, q.batch, q.len(), &[6], data))
    }

    /// Torque limits (tau_min, tau_max) (N m) at (q, qd), eq. (3.23): each (6,) or (N, 6).
    fn torque_limits<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>)> {
        let (q, qd) = (rows("q", q, 6)?, rows("qd", qd, 6)?);
        same_layout(&["q", "qd"], &[&q, &qd])?;
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for i in 0..q.len() {
            let (l, h) = self.inner.torque_limits(&q.joints(i), &qd.joints(i));
            lo.extend_from_slice(l.as_slice());
            hi.extend_from_slice(h.as_slice());
        }
        Ok((output(py, q.batch, q.len(), &[6], lo), output(py, q.batch, q.len(), &[6], hi)))
    }

    /// Replaces the torque envelope: peak (tau_I), stall (tau_0), no-load speed (rad/s), each (6,).
    fn set_torque_envelope(
        &mut self,
        peak: &Bound<'_, PyAny>,
        stall: &Bound<'_, PyAny>,
        no_load_speed: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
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
        self.inner.envelope = env;
        Ok(())
    }

    /// Torque envelope as a dict of (6,) arrays: peak, stall (N m), no_load_speed (rad/s).
    #[getter]
    fn torque_envelope<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        let e = &self.inner.envelope;
        d.set_item("peak", e.peak.as_slice().to_vec().into_pyarray(py))?;
        d.set_item("stall", e.stall.as_slice().to_vec().into_pyarray(py))?;
        d.set_item("no_load_speed", e.no_load_speed.as_slice().to_vec().into_pyarray(py))?;
        Ok(d)
    }

    /// Standard DH table, shape (6, 4): columns a (m), alpha (rad), d (m), offset (rad).
    #[getter]
    fn dh<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let data = self.inner.model.chain.links.iter().flat_map(|l| [l.a, l.alpha, l.d, l.offset]).collect();
        output(py, false, 1, &[6, 4], data)
    }

    /// Joint ranges (rad), shape (6, 2): [min, max] per joint.
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let r = self.inner.joint_ranges();
        output(py, false, 1, &[6, 2], (0..6).flat_map(|i| [r.min[i], r.max[i]]).collect())
    }

    /// Link masses (kg), shape (6,).
    #[getter]
    fn link_masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.model.links.iter().map(|l| l.mass).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Link centres of mass in their DH frames (m), shape (6, 3).
    #[getter]
    fn link_coms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        output(py, false, 1, &[6, 3], self.inner.model.links.iter().flat_map(|l| [l.com.x, l.com.y, l.com.z]).collect())
    }

    /// Link inertias about their centres of mass, link-frame axes (kg m^2), shape (6, 3, 3).
    #[getter]
    fn link_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let data = self.inner.model.links.iter().flat_map(|l| (0..9).map(move |k| l.inertia[(k / 3, k % 3)])).collect();
        output(py, false, 1, &[6, 3, 3], data)
    }

    /// Rotor inertias, motor side (kg m^2), shape (6,).
    #[getter]
    fn motor_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.model.drives.iter().map(|d| d.motor_inertia).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Gear ratios G (motor angle / joint angle), shape (6,).
    #[getter]
    fn gear_ratios<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.model.drives.iter().map(|d| d.gear_ratio).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Rotor inertia reflected to the joints, G^2 Jm (kg m^2), shape (6,); zero entries if motor_inertia is off.
    #[getter]
    fn reflected_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let on = self.inner.model.motor_inertia;
        self.inner
            .model
            .drives
            .iter()
            .map(|d| if on { d.reflected_inertia() } else { 0.0 })
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// Joint-side friction per joint, shape (6, 3): viscous (N m s/rad), Coulomb + and - (N m).
    #[getter]
    fn friction_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let data =
            self.inner.model.drives.iter().flat_map(|d| [d.viscous, d.coulomb_positive, d.coulomb_negative]).collect();
        output(py, false, 1, &[6, 3], data)
    }

    /// Whether rotor inertia is included.
    #[getter]
    fn motor_inertia(&self) -> bool {
        self.inner.model.motor_inertia
    }

    /// Whether friction is included.
    #[getter]
    fn friction(&self) -> bool {
        self.inner.model.friction
    }

    /// Gravity vector in the base frame (m/s^2), shape (3,).
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.model.gravity.as_slice().to_vec().into_pyarray(py)
    }

    /// The arm's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    fn __repr__(&self) -> String {
        format!(
            "Puma560(motor_inertia={}, friction={}, gravity={})",
            self.inner.model.motor_inertia, self.inner.model.friction, -self.inner.model.gravity.z
        )
    }
}
