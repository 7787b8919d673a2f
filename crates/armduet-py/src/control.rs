//! `Controller` for Python: the core's adaptive controller (Chapter 5) and
//! its baselines, stepped once per servo period with measured q, qdot.

use armduet_core::control::{
    self, ops, tune_baseline, AdaptiveController, AdaptiveOptions, Baseline, BaselineTuning, ComputedTorque,
    Controller, Feedforward, GainModel, JointPd, SetPoint, StepOutput,
};
use armduet_core::error::Error;
use armduet_core::limits::Joints;
use armduet_core::prelude::*;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyDict, PyList};

use crate::convert::rows;
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::robot::{PyArm, PyPayload};
use std::sync::Arc;

fn joints(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<Joints> {
    let r = rows(name, obj, 6)?;
    if r.batch {
        return Err(InvalidInputError::new_err(format!("{name} must have shape (6,), got a batch of {}", r.len())));
    }
    Ok(r.joints(0))
}

fn fixed<const N: usize>(name: &'static str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
    let r = rows(name, obj, N)?;
    if r.batch {
        return Err(InvalidInputError::new_err(format!("{name} must have shape ({N},)")));
    }
    let mut out = [0.0; N];
    out.copy_from_slice(&r.data);
    Ok(out)
}

/// Three numpy matrices (or a matrix pair and a vector) returned together.
type Arrays3<'py, A, B, C> = (Bound<'py, A>, Bound<'py, B>, Bound<'py, C>);

#[derive(Debug)]
enum Inner {
    Adaptive(Box<AdaptiveController<Arc<dyn Arm>>>),
    Other(Box<dyn Controller>),
}

/// A joint-torque controller for one arm (default: the PUMA 560), stepped once per servo period.
///
/// ``kind``: "adaptive" (Chapter 5), "feedforward" (Newton-Euler torques of
/// the set point), "pd" (feedforward plus joint PD, gains D_ii(q0) omega^2 and
/// 2 zeta omega D_ii(q0)), "computed_torque" (D(q)(qdd_n + omega^2 e + 2 zeta
/// omega e') + h + c). ``payload`` is what the controller believes the hand
/// holds. ``omega`` None: the baseline's tuned bandwidth at the period
/// (``tune_baseline``). Adaptive options (None: the core's defaults for the
/// period, or with ``printed`` the thesis's printed forms): ``sigma``
/// (P(0) = sigma I), ``sigma_blocks`` ((s_F, s_G, s_E), overrides sigma),
/// ``rho``, ``q`` (12 weights), ``r`` (6 weights), ``bias_in_control``,
/// ``adapt``, ``trace_bound`` (<= 0: none), ``gain_model`` ("unloaded" or
/// "believed"), ``bias_drift`` (0: none), ``schedule_input`` (the input
/// matrix follows the set point through the model's J D^-1; default on,
/// off with ``printed``).
#[pyclass(module = "armduet._core", name = "Controller")]
#[derive(Debug)]
pub(crate) struct PyController {
    inner: Inner,
    last: Option<StepOutput>,
    omega: Option<f64>,
}

fn baseline_of(kind: &str) -> PyResult<Baseline> {
    match kind {
        "pd" => Ok(Baseline::JointPd),
        "computed_torque" => Ok(Baseline::ComputedTorque),
        other => {
            Err(InvalidInputError::new_err(format!("kind {other:?} has no tuned gain; expected pd or computed_torque")))
        }
    }
}

fn tuned_omega(
    arm: &Arc<dyn Arm>,
    kind: &str,
    period: f64,
    q0: &Joints,
    payload: &Payload,
    zeta: f64,
) -> PyResult<f64> {
    Ok(tune_baseline(arm, baseline_of(kind)?, period, q0, payload, zeta).py()?.omega)
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (kind, period, robot = None, payload = None, *, q0 = None, omega = None, zeta = 1.0,
        printed = false, sigma = None, sigma_blocks = None, rho = None, q = None, r = None, bias_in_control = None,
        adapt = true, trace_bound = None, gain_model = None, bias_drift = None, schedule_input = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        kind: &str,
        period: f64,
        robot: Option<PyRef<'_, PyArm>>,
        payload: Option<PyPayload>,
        q0: Option<&Bound<'_, PyAny>>,
        omega: Option<f64>,
        zeta: f64,
        printed: bool,
        sigma: Option<f64>,
        sigma_blocks: Option<&Bound<'_, PyAny>>,
        rho: Option<f64>,
        q: Option<&Bound<'_, PyAny>>,
        r: Option<&Bound<'_, PyAny>>,
        bias_in_control: Option<bool>,
        adapt: bool,
        trace_bound: Option<f64>,
        gain_model: Option<&str>,
        bias_drift: Option<f64>,
        schedule_input: Option<bool>,
    ) -> PyResult<Self> {
        guard(|| {
            let arm: Arc<dyn Arm> = match &robot {
                Some(r) => {
                    r.check_dynamics()?;
                    r.shared()
                }
                None => armduet_core::registry::arm("puma560").py()?,
            };
            let payload = payload.map_or_else(Payload::none, |p| p.inner);
            let mut used_omega = None;
            let inner = match kind {
                "adaptive" => {
                    let mut o =
                        if printed { AdaptiveOptions::printed(period) } else { AdaptiveOptions::for_period(period) };
                    o.payload = payload;
                    if let Some(s) = sigma {
                        o.sigma = s;
                        o.sigma_blocks = None;
                    }
                    if let Some(b) = sigma_blocks {
                        o.sigma_blocks = Some(fixed::<3>("sigma_blocks", b)?);
                    }
                    if let Some(v) = rho {
                        o.rho = v;
                    }
                    if let Some(v) = q {
                        o.q = fixed::<12>("q", v)?;
                    }
                    if let Some(v) = r {
                        o.r = fixed::<6>("r", v)?;
                    }
                    if let Some(v) = bias_in_control {
                        o.bias_in_control = v;
                    }
                    o.adapt = adapt;
                    if let Some(b) = trace_bound {
                        o.trace_bound = if b > 0.0 { Some(b) } else { None };
                    }
                    match gain_model {
                        None => {}
                        Some("unloaded") => o.gain_model = GainModel::Unloaded,
                        Some("believed") => o.gain_model = GainModel::Believed,
                        Some(other) => {
                            return Err(InvalidInputError::new_err(format!(
                                "gain_model {other:?}; expected \"unloaded\" or \"believed\""
                            )))
                        }
                    }
                    if let Some(v) = bias_drift {
                        o.bias_drift = v;
                    }
                    if let Some(v) = schedule_input {
                        o.schedule_input = v;
                    }
                    Inner::Adaptive(Box::new(AdaptiveController::new(arm, o).py()?))
                }
                "feedforward" => Inner::Other(Box::new(Feedforward::new(arm, payload))),
                "pd" => {
                    let q0 = match q0 {
                        Some(v) => joints("q0", v)?,
                        None => {
                            return Err(InvalidInputError::new_err(
                                "kind 'pd' needs q0, the configuration its gains are tuned at",
                            ))
                        }
                    };
                    let w = match omega {
                        Some(w) => w,
                        None => tuned_omega(&arm, kind, period, &q0, &payload, zeta)?,
                    };
                    used_omega = Some(w);
                    Inner::Other(Box::new(JointPd::tuned(arm, payload, &q0, w, zeta).py()?))
                }
                "computed_torque" => {
                    let w = match omega {
                        Some(w) => w,
                        None => {
                            let q0 = match q0 {
                                Some(v) => joints("q0", v)?,
                                None => Joints::zeros(),
                            };
                            tuned_omega(&arm, kind, period, &q0, &payload, zeta)?
                        }
                    };
                    used_omega = Some(w);
                    Inner::Other(Box::new(ComputedTorque::new(arm, payload, w, zeta).py()?))
                }
                other => {
                    return Err(InvalidInputError::new_err(format!(
                        "unknown controller kind {other:?}; expected adaptive, feedforward, pd or computed_torque"
                    )))
                }
            };
            Ok(Self { inner, last: None, omega: used_omega })
        })
    }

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
pub(crate) fn control_operation_counts(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    guard(|| {
        let d = PyDict::new(py);
        let ours = PyList::empty(py);
        for c in ops::feedback_counts() {
            let e = PyDict::new(py);
            e.set_item("stage", c.stage)?;
            e.set_item("mul", c.mul)?;
            e.set_item("add", c.add)?;
            ours.append(e)?;
        }
        let thesis = PyList::empty(py);
        for (stage, mul, add) in ops::TABLE_5_1 {
            let e = PyDict::new(py);
            e.set_item("stage", stage)?;
            e.set_item("mul", mul)?;
            e.set_item("add", add)?;
            thesis.append(e)?;
        }
        d.set_item("armduet", ours)?;
        d.set_item("table_5_1", thesis)?;
        Ok(d)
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
) -> PyResult<Bound<'py, PyDict>> {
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
        let d = PyDict::new(py);
        d.set_item("kind", t.baseline.name())?;
        d.set_item("period_s", t.period)?;
        d.set_item("zeta", t.zeta)?;
        d.set_item("omega", t.omega)?;
        d.set_item("spectral_radius", t.spectral_radius)?;
        d.set_item("stability_limit", t.stability_limit)?;
        let scan: Vec<Vec<f64>> = t.scan.iter().map(|&(w, r)| vec![w, r]).collect();
        d.set_item("scan", PyArray2::from_vec2(py, &scan)?)?;
        Ok(d)
    })
}
