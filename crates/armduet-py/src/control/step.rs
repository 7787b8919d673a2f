//! Stepping a `Controller` and reading its state after a step.

use std::sync::Arc;

use armduet_core::control::{AdaptiveController, Controller, SetPoint};
use armduet_core::prelude::*;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use super::{joints, Arrays3, Inner, PyController};
use crate::errors::{guard, IntoPyResult, InvalidInputError};

#[pymethods]
impl PyController {
    /// The controller's kind.
    #[getter]
    fn name(&self) -> &'static str {
        self.ctrl().name()
    }

    /// The bandwidth omega (rad/s) of a pd or computed_torque baseline, tuned or given; None otherwise.
    #[getter]
    fn omega(&self) -> Option<f64> {
        self.omega
    }

    /// One control cycle: nominal set point (q_n, qd_n, qdd_n) of instant k
    /// and measured q (rad), qd (rad/s); returns the torques (N m, shape (6,))
    /// to hold until the next period, saturated by the torque envelope.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        q_n: &Bound<'py, PyAny>,
        qd_n: &Bound<'py, PyAny>,
        qdd_n: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let sp = SetPoint { q: joints("q_n", q_n)?, qd: joints("qd_n", qd_n)?, qdd: joints("qdd_n", qdd_n)? };
            let (q, qd) = (joints("q", q)?, joints("qd", qd)?);
            let out = match &mut self.inner {
                Inner::Adaptive(c) => c.step(&sp, &q, &qd),
                Inner::Other(c) => c.step(&sp, &q, &qd),
            }
            .py()?;
            self.last = Some(out);
            Ok(out.torque.as_slice().to_vec().into_pyarray(py))
        })
    }

    /// Nominal torques u_n of the latest step (N m).
    fn nominal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.last.map_or_else(|| vec![0.0; 6], |o| o.nominal.as_slice().to_vec()).into_pyarray(py)
    }

    /// Bit mask of the joints saturated at the latest step.
    #[getter]
    fn saturated(&self) -> u8 {
        self.last.map_or(0, |o| o.saturated)
    }

    /// (F (12, 12), G (12, 6), E (12,)) of eq. (5.27), adaptive only.
    fn estimates<'py>(&self, py: Python<'py>) -> PyResult<Arrays3<'py, PyArray2<f64>, PyArray2<f64>, PyArray1<f64>>> {
        guard(|| {
            let c = self.adaptive()?;
            let (f, g, e) = c.estimates();
            let to2 = |rows: usize, cols: usize, get: &dyn Fn(usize, usize) -> f64| {
                let v: Vec<Vec<f64>> = (0..rows).map(|i| (0..cols).map(|j| get(i, j)).collect()).collect();
                PyArray2::from_vec2(py, &v)
            };
            Ok((
                to2(12, 12, &|i, j| f[(i, j)])?,
                to2(12, 6, &|i, j| g[(i, j)])?,
                e.as_slice().to_vec().into_pyarray(py),
            ))
        })
    }

    /// A-priori one-step prediction error of the identification at the latest step (12,).
    fn prediction_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| Ok(self.adaptive()?.prediction_error().as_slice().to_vec().into_pyarray(py)))
    }

    /// delta x of the latest step (12,): position (m), rotation vector (rad), v (m/s), Omega (rad/s).
    fn state_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| Ok(self.adaptive()?.state_error().as_slice().to_vec().into_pyarray(py)))
    }

    /// trace P(k) of the identification.
    fn covariance_trace(&self) -> PyResult<f64> {
        guard(|| Ok(self.adaptive()?.covariance_trace()))
    }

    /// Steps at which R + G^T Q G was not positive definite (correction 0 then).
    #[getter]
    fn ill_conditioned_steps(&self) -> usize {
        match &self.inner {
            Inner::Adaptive(c) => c.ill_conditioned_steps,
            Inner::Other(_) => 0,
        }
    }

    /// Forget the history; the next step starts the identification again.
    fn reset(&mut self) {
        match &mut self.inner {
            Inner::Adaptive(c) => c.reset(),
            Inner::Other(c) => c.reset(),
        }
        self.last = None;
    }

    fn __repr__(&self) -> String {
        format!("Controller({:?})", self.ctrl().name())
    }
}

impl PyController {
    fn ctrl(&self) -> &dyn Controller {
        match &self.inner {
            Inner::Adaptive(c) => c.as_ref(),
            Inner::Other(c) => c.as_ref(),
        }
    }

    fn adaptive(&self) -> PyResult<&AdaptiveController<Arc<dyn Arm>>> {
        match &self.inner {
            Inner::Adaptive(c) => Ok(c),
            Inner::Other(c) => {
                Err(InvalidInputError::new_err(format!("the {} controller has no identification", c.name())))
            }
        }
    }
}
