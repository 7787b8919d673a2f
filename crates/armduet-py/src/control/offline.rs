//! The controller's helpers before and beside the loop: nominal set points
//! from planned positions, the operation counts of one cycle beside Table
//! 5.1, and the baselines' bandwidth tuning.

use std::sync::Arc;

use armduet_core::control::{self, ops, tune_baseline, BaselineTuning, SetPoint};
use armduet_core::error::Error;
use armduet_core::limits::Joints;
use armduet_core::prelude::*;
use numpy::PyArray2;
use pyo3::prelude::*;

use super::{baseline_of, joints, Arrays3};
use crate::convert::rows;
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::robot::{PyArm, PyPayload};

/// The multiplications and additions of one stage of the feedback cycle.
#[derive(IntoPyObject)]
pub(crate) struct StageCount {
    stage: &'static str,
    mul: usize,
    add: usize,
}

/// What `control_operation_counts` returns.
#[derive(IntoPyObject)]
pub(crate) struct OperationCounts {
    armduet: Vec<StageCount>,
    table_5_1: Vec<StageCount>,
}

/// What `tune_baseline_gain` returns (see there for the keys).
#[derive(IntoPyObject)]
pub(crate) struct BaselineGain<'py> {
    kind: &'static str,
    period_s: f64,
    zeta: f64,
    omega: f64,
    spectral_radius: f64,
    stability_limit: Option<f64>,
    scan: Bound<'py, PyArray2<f64>>,
}

/// Nominal set points from planned joint positions q (N, 6) at period T (s):
/// (q, qd, qdd), velocity and acceleration by central differences, at rest
/// before the first and after the last point (see the core's
/// ``reference_from_positions`` for why).
#[pyfunction]
pub(crate) fn control_reference<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    period: f64,
) -> PyResult<Arrays3<'py, PyArray2<f64>, PyArray2<f64>, PyArray2<f64>>> {
    guard(|| {
        if !(period.is_finite() && period > 0.0) {
            return Err(crate::errors::to_py(
                Error::InvalidParameter {
                    name: "period".into(),
                    detail: format!("must be finite and > 0, got {period}"),
                },
                None,
            ));
        }
        let r = rows("q", q, 6)?;
        if r.len() == 0 {
            return Err(InvalidInputError::new_err("q has no set points"));
        }
        let qs: Vec<Joints> = (0..r.len()).map(|i| r.joints(i)).collect();
        let sp = control::reference_from_positions(&qs, period);
        let conv = |f: &dyn Fn(&SetPoint) -> Joints| -> PyResult<Bound<'py, PyArray2<f64>>> {
            let v: Vec<Vec<f64>> = sp.iter().map(|s| f(s).as_slice().to_vec()).collect();
            Ok(PyArray2::from_vec2(py, &v)?)
        };
        Ok((conv(&|s| s.q)?, conv(&|s| s.qd)?, conv(&|s| s.qdd)?))
    })
}

/// Operation counts of one feedback cycle beside the thesis's Table 5.1:
/// {"armduet": [{stage, mul, add}], "table_5_1": [{stage, mul, add}]}.
#[pyfunction]
pub(crate) fn control_operation_counts() -> PyResult<OperationCounts> {
    guard(|| {
        Ok(OperationCounts {
            armduet: ops::feedback_counts()
                .into_iter()
                .map(|c| StageCount { stage: c.stage, mul: c.mul, add: c.add })
                .collect(),
            table_5_1: ops::TABLE_5_1.iter().map(|&(stage, mul, add)| StageCount { stage, mul, add }).collect(),
        })
    })
}

/// The baseline's bandwidth at a servo period whose nominal closed loop
/// decays fastest (the core's ``control::tune_baseline``): the model (the
/// arm with the believed ``payload``) linearised at rest at ``q0`` (default
/// zeros; pd needs its own q0), discretised exactly with the torques held,
/// closed by the controller's feedback, and the spectral radius minimised
/// over omega by a geometric grid and a golden section. Returns {"kind",
/// "period_s", "zeta", "omega", "spectral_radius", "stability_limit" (rad/s
/// or None), "scan" (N, 2): omega, spectral radius}.
#[pyfunction]
#[pyo3(signature = (kind, period, robot = None, payload = None, *, q0 = None, zeta = 1.0))]
pub(crate) fn tune_baseline_gain<'py>(
    py: Python<'py>,
    kind: &str,
    period: f64,
    robot: Option<PyRef<'_, PyArm>>,
    payload: Option<PyPayload>,
    q0: Option<&Bound<'py, PyAny>>,
    zeta: f64,
) -> PyResult<BaselineGain<'py>> {
    guard(|| {
        let arm: Arc<dyn Arm> = match &robot {
            Some(r) => {
                r.check_dynamics()?;
                r.shared()
            }
            None => armduet_core::registry::arm("puma560").py()?,
        };
        let payload = payload.map_or_else(Payload::none, |p| p.inner);
        let q0 = match q0 {
            Some(v) => joints("q0", v)?,
            None => Joints::zeros(),
        };
        let t: BaselineTuning = tune_baseline(&arm, baseline_of(kind)?, period, &q0, &payload, zeta).py()?;
        let scan: Vec<Vec<f64>> = t.scan.iter().map(|&(w, r)| vec![w, r]).collect();
        Ok(BaselineGain {
            kind: t.baseline.name(),
            period_s: t.period,
            zeta: t.zeta,
            omega: t.omega,
            spectral_radius: t.spectral_radius,
            stability_limit: t.stability_limit,
            scan: PyArray2::from_vec2(py, &scan)?,
        })
    })
}
