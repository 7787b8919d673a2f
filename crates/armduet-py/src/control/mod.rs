//! `Controller` for Python: the core's adaptive controller (Chapter 5) and
//! its baselines, stepped once per servo period with measured q, qdot. This
//! file builds one; `step.rs` steps and inspects it, `offline.rs` holds the
//! helpers used before and beside the loop (reference, counts, tuning).

use armduet_core::control::{
    tune_baseline, AdaptiveController, AdaptiveOptions, Baseline, ComputedTorque, Controller, Feedforward, GainModel,
    JointPd, StepOutput,
};
use armduet_core::limits::Joints;
use armduet_core::prelude::*;
use pyo3::prelude::*;
use pyo3::types::PyAny;

use crate::convert::rows;
use crate::errors::{guard, IntoPyResult, InvalidInputError};
use crate::robot::{PyArm, PyPayload};
use std::sync::Arc;

mod offline;
mod step;

pub(crate) use offline::{control_operation_counts, control_reference, tune_baseline_gain};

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
}
