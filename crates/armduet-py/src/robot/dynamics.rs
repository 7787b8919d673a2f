//! Dynamics of `Arm`: Newton-Euler, mass matrix, gravity, Coriolis, forward dynamics, torque and smoothness limits.

use super::*;

/// What `Arm.torque_envelope` returns: (6,) arrays.
#[derive(IntoPyObject)]
pub(crate) struct EnvelopeOut<'py> {
    peak: Bound<'py, PyArray1<f64>>,
    stall: Bound<'py, PyArray1<f64>>,
    no_load_speed: Bound<'py, PyArray1<f64>>,
}

/// What `Arm.smoothness_limits` returns: (6,) arrays.
#[derive(IntoPyObject)]
pub(crate) struct SmoothnessOut<'py> {
    velocity: Bound<'py, PyArray1<f64>>,
    acceleration: Bound<'py, PyArray1<f64>>,
    jerk: Bound<'py, PyArray1<f64>>,
}

#[pymethods]
impl PyArm {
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
            self.map_joints::<36>(py, "mass_matrix", q, check_range, &[6, 6], |q| {
                row_major6(&self.arm().mass_matrix(q, &load))
            })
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
            self.map_joints::<6>(py, "gravity", q, check_range, &[6], |q| arr6(&self.arm().gravity(q, &load)))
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
    fn torque_envelope<'py>(&self, py: Python<'py>) -> EnvelopeOut<'py> {
        let e = self.arm().torque_envelope();
        EnvelopeOut {
            peak: e.peak.as_slice().to_vec().into_pyarray(py),
            stall: e.stall.as_slice().to_vec().into_pyarray(py),
            no_load_speed: e.no_load_speed.as_slice().to_vec().into_pyarray(py),
        }
    }

    /// The data's smoothness bounds as a dict of (6,) arrays (rad/s, rad/s^2,
    /// rad/s^3: velocity, acceleration, jerk), or None (the PUMA's are the
    /// thesis's Table 6.2, given by ``Limits.table_6_2()``).
    #[getter]
    fn smoothness_limits<'py>(&self, py: Python<'py>) -> Option<SmoothnessOut<'py>> {
        let b = self.arm().smoothness_limits()?;
        Some(SmoothnessOut {
            velocity: b.velocity.as_slice().to_vec().into_pyarray(py),
            acceleration: b.acceleration.as_slice().to_vec().into_pyarray(py),
            jerk: b.jerk.as_slice().to_vec().into_pyarray(py),
        })
    }
}
