//! The planned trajectory as Python sees it (`Trajectory`): its set points' arrays and its summary.

use armduet_core::limits::Joints;
use armduet_core::plan::{self, PlanOptions};
use armduet_core::verify::Report;
use nalgebra::Vector3;
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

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
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guard(|| summary_dict(py, &self.inner.summary))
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

fn deg6(v: &Joints) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

pub(super) fn report_dict<'py>(py: Python<'py>, r: &Report, torque_checked: bool) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("passed", r.passed())?;
    let v = PyList::empty(py);
    for x in &r.violations {
        let e = PyDict::new(py);
        e.set_item("k", x.k)?;
        e.set_item("joint", x.joint.map(|j| j + 1))?;
        e.set_item("bound", format!("{:?}", x.bound).to_lowercase())?;
        e.set_item("value", x.value)?;
        e.set_item("limit", x.limit)?;
        e.set_item("message", x.to_string())?;
        v.append(e)?;
    }
    d.set_item("violations", v)?;
    d.set_item("max_line_deviation_m", r.max_line_deviation)?;
    d.set_item("max_orientation_error_rad", r.max_orientation_error)?;
    let usage = PyList::empty(py);
    for (i, u) in r.usage.iter().enumerate() {
        let j = PyDict::new(py);
        j.set_item("joint", i + 1)?;
        for (slot, name) in ["velocity", "acceleration", "jerk", "torque"].iter().enumerate() {
            if slot == 3 && !torque_checked {
                continue;
            }
            let b = PyDict::new(py);
            b.set_item("peak_ratio", u[slot].peak_ratio)?;
            b.set_item("peak_k", u[slot].peak_k)?;
            b.set_item("binding_k", compress(&u[slot].binding))?;
            j.set_item(*name, b)?;
        }
        usage.append(j)?;
    }
    d.set_item("usage", usage)?;
    Ok(d)
}

/// Consecutive indices as [first, last] ranges.
fn compress(ks: &[usize]) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for &k in ks {
        match out.last_mut() {
            Some(last) if last.1 + 1 == k => last.1 = k,
            _ => out.push((k, k)),
        }
    }
    out
}

fn final_point_dict<'py>(py: Python<'py>, f: &plan::trajectory::FinalSearchPoint) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("break_point", f.break_point)?;
    d.set_item("reachable", f.reachable)?;
    d.set_item("k", f.k)?;
    d.set_item("lambda", f.lambda)?;
    d.set_item("position_error_mm", f.position_error_mm)?;
    d.set_item("orientation_error_deg", f.orientation_error_deg)?;
    d.set_item("velocity_error_mm_s", f.velocity_error_mm_s)?;
    d.set_item("acceleration_error_mm_s2", f.acceleration_error_mm_s2)?;
    d.set_item("position_m", f.position.as_slice().to_vec())?;
    d.set_item("euler_deg", f.euler_deg.as_slice().to_vec())?;
    d.set_item("qd_deg_s", f.qd_deg.as_slice().to_vec())?;
    d.set_item("qdd_deg_s2", f.qdd_deg.as_slice().to_vec())?;
    d.set_item("m_eq_3_76", f.m_eq_3_76)?;
    d.set_item("set_points", f.set_points)?;
    d.set_item("relaxation_points", f.relaxation_points)?;
    d.set_item("total_set_points", f.set_points + f.relaxation_points)?;
    d.set_item("after_printed_relaxation_mm", f.after_printed_mm)?;
    d.set_item("after_printed_relaxation_deg", f.after_printed_deg)?;
    Ok(d)
}

fn summary_dict<'py>(py: Python<'py>, s: &plan::Summary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("method", format!("{:?}", s.method).to_lowercase())?;
    d.set_item("period_s", s.period)?;
    d.set_item("duration_s", s.duration)?;
    d.set_item("set_points", s.set_points)?;
    d.set_item("periods", s.set_points.saturating_sub(1))?;
    d.set_item("configuration", (s.config.arm, s.config.elbow, s.config.wrist))?;
    d.set_item("q_start_deg", deg6(&s.q_start))?;
    d.set_item("break_points", s.break_points.clone())?;
    d.set_item("relaxation_points", s.relaxation_points)?;
    d.set_item(
        "verification",
        report_dict(py, &s.verification, s.verification.usage.iter().any(|u| u[3].peak_ratio > 0.0))?,
    )?;
    let corner = PyList::empty(py);
    for (p, r) in &s.corner_errors {
        corner.append((p, r.to_degrees()))?;
    }
    d.set_item("segment_end_errors_m_deg", corner)?;
    d.set_item("compute_time_s", s.compute_time)?;
    let thesis = PyList::empty(py);
    for r in &s.thesis {
        let t = PyDict::new(py);
        t.set_item("forward_points", r.forward_points)?;
        t.set_item("backward_points", r.backward_points)?;
        t.set_item("break_points", r.break_points.clone())?;
        t.set_item("eslt", r.eslt)?;
        t.set_item("passes", r.passes.clone())?;
        t.set_item("relaxation_used", r.relaxation_used)?;
        t.set_item("final_search_point", r.chosen.as_ref().map(|f| final_point_dict(py, f)).transpose()?)?;
        let c = PyList::empty(py);
        for f in &r.candidates {
            c.append(final_point_dict(py, f)?)?;
        }
        t.set_item("break_point_candidates", c)?;
        thesis.append(t)?;
    }
    d.set_item("thesis", thesis)?;
    let opt = PyList::empty(py);
    for o in &s.optimal {
        let t = PyDict::new(py);
        t.set_item("periods_tried", o.tried.clone())?;
        t.set_item("lp_solves", o.lp_solves)?;
        opt.append(t)?;
    }
    d.set_item("optimal", opt)?;
    Ok(d)
}
