//! The planned trajectory as Python sees it (`Trajectory`): its set points' arrays and its summary.

use armduet_core::limits::Joints;
use armduet_core::plan::{self, PlanOptions};
use nalgebra::Vector3;
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use super::summary::SummaryOut;
use crate::convert::output;
use crate::errors::guard;

/// A planned trajectory: one row per servo instant k = 0, 1, ...
#[pyclass(module = "armduet._core", name = "Trajectory", frozen)]
#[derive(Debug)]
pub(crate) struct PyTrajectory {
    pub(crate) inner: plan::Trajectory,
    /// The options it was planned with (reused when it is replanned, e.g. by conflict resolution).
    pub(crate) options: PlanOptions,
}

fn vec3s<'py>(py: Python<'py>, v: &[Vector3<f64>]) -> Bound<'py, PyArrayDyn<f64>> {
    output(py, true, v.len(), &[3], v.iter().flat_map(|x| [x.x, x.y, x.z]).collect())
}

fn joint_rows<'py>(py: Python<'py>, v: &[Joints]) -> Bound<'py, PyArrayDyn<f64>> {
    output(py, true, v.len(), &[6], v.iter().flat_map(|x| x.iter().copied().collect::<Vec<_>>()).collect())
}

#[pymethods]
impl PyTrajectory {
    /// The path's corners (V, 6): x, y, z (m), alpha, beta, gamma (rad), base frame.
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let segs = &self.inner.segments;
        let mut data = Vec::with_capacity(6 * (segs.len() + 1));
        if let Some(first) = segs.first() {
            data.extend(first.p0.iter().chain(first.euler0.iter()).copied());
        }
        for s in segs {
            data.extend(s.p1.iter().chain(s.euler1.iter()).copied());
        }
        output(py, true, data.len() / 6, &[6], data)
    }

    /// Servo period T (s).
    #[getter]
    fn period(&self) -> f64 {
        self.inner.period
    }
    /// Servo index k, shape (N,).
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        output(py, true, self.inner.len(), &[], (0..self.inner.len()).map(|k| k as f64).collect())
    }
    /// Time t = k T (s), shape (N,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        output(py, true, self.inner.len(), &[], (0..self.inner.len()).map(|k| k as f64 * self.inner.period).collect())
    }
    /// Path ratio lambda on each set point's segment (projection for relaxation points), shape (N,).
    #[getter]
    fn lam<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        output(py, true, self.inner.len(), &[], self.inner.lambda.clone())
    }
    /// Segment index of each set point, shape (N,).
    #[getter]
    fn segment<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        output(py, true, self.inner.len(), &[], self.inner.segment.iter().map(|s| *s as f64).collect())
    }
    /// Traveled length along the path (m), shape (N,).
    #[getter]
    fn length<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        output(py, true, self.inner.len(), &[], self.inner.length.clone())
    }
    /// Hand position (m), shape (N, 3).
    #[getter]
    fn p<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vec3s(py, &self.inner.position)
    }
    /// Hand Euler angles (alpha, beta, gamma) (rad), shape (N, 3).
    #[getter]
    fn euler<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vec3s(py, &self.inner.euler)
    }
    /// Hand linear velocity (m/s), shape (N, 3).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vec3s(py, &self.inner.velocity)
    }
    /// Hand angular velocity (rad/s), shape (N, 3).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vec3s(py, &self.inner.omega)
    }
    /// Hand linear acceleration (m/s^2), shape (N, 3).
    #[getter]
    fn vdot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vec3s(py, &self.inner.acceleration)
    }
    /// Hand angular acceleration (rad/s^2), shape (N, 3).
    #[getter]
    fn omegadot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vec3s(py, &self.inner.omega_dot)
    }
    /// Joint positions (rad), shape (N, 6).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        joint_rows(py, &self.inner.q)
    }
    /// Joint velocities of eq. (3.5) (rad/s), shape (N, 6).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        joint_rows(py, &self.inner.qd)
    }
    /// Joint accelerations of eq. (3.6) (rad/s^2), shape (N, 6).
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        joint_rows(py, &self.inner.qdd)
    }
    /// Joint jerks of eq. (3.7) (rad/s^3), shape (N, 6).
    #[getter]
    fn jerk<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        joint_rows(py, &self.inner.jerk)
    }
    /// Joint torques of eq. (3.21) with the plan's payload (N m), shape (N, 6).
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        joint_rows(py, &self.inner.tau)
    }
    /// Phase names per set point: acceleration, deceleration, relaxation, dwell.
    #[getter]
    fn phase(&self) -> Vec<&'static str> {
        self.inner.phase.iter().map(|p| p.name()).collect()
    }
    /// Number of set points.
    fn __len__(&self) -> usize {
        self.inner.len()
    }
    /// The summary as a dict (see README: duration, break points, the Table
    /// 6.3/6.4 quantities, bound use per joint, verification, compute time).
    fn summary(&self) -> PyResult<SummaryOut> {
        guard(|| Ok(SummaryOut::new(&self.inner.summary)))
    }
    fn __repr__(&self) -> String {
        let s = &self.inner.summary;
        format!(
            "Trajectory({} set points, {:.3} s at T = {} s, method {:?}, verified {})",
            s.set_points,
            s.duration,
            s.period,
            s.method,
            s.verification.passed()
        )
    }
}
