//! Core errors as Python exceptions: one base class `armduet.Error`, one
//! subclass per kind of failure, each message carrying the numbers.

use armduet_core::error::Error;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(armduet, ArmduetError, PyException, "Base class of every armduet error.");
create_exception!(armduet, InvalidInputError, ArmduetError, "An argument is NaN/infinite or has the wrong shape.");
create_exception!(armduet, JointLimitError, ArmduetError, "A joint value is outside its allowed range.");
create_exception!(armduet, UnreachableError, ArmduetError, "A pose lies outside the arm's workspace.");
create_exception!(
    armduet,
    NoSolutionError,
    ArmduetError,
    "A reachable pose has no solution with the requested flags or ranges."
);
create_exception!(armduet, SingularError, ArmduetError, "A map is singular where it was evaluated.");
create_exception!(armduet, ParameterError, ArmduetError, "Model or limit parameters are invalid.");
create_exception!(
    armduet,
    PathError,
    ArmduetError,
    "A path leaves the workspace or a joint range, crosses a singularity, or needs a branch change."
);
create_exception!(
    armduet,
    InfeasibleError,
    ArmduetError,
    "No trajectory meets the bounds (a planner's answer, not a crash)."
);
create_exception!(
    armduet,
    ModelError,
    ParameterError,
    "A robot description (URDF, DH or OPW table, data file, model name) cannot be used; the message names the element."
);
create_exception!(
    armduet,
    InternalError,
    ArmduetError,
    "A bug in armduet (a Rust panic caught at the binding boundary)."
);
create_exception!(
    armduet,
    ConflictError,
    ArmduetError,
    "No collision-free plan exists under the given constraints (an answer, not a crash)."
);

/// Maps a core error to its Python exception, prefixing `context` (e.g. "row 3").
pub(crate) fn to_py(err: Error, context: Option<String>) -> PyErr {
    let msg = match context {
        Some(c) => format!("{c}: {err}"),
        None => err.to_string(),
    };
    match err {
        Error::NonFinite { .. } | Error::Shape { .. } | Error::NotARotation { .. } => InvalidInputError::new_err(msg),
        Error::JointOutOfRange { .. } => JointLimitError::new_err(msg),
        Error::Unreachable { .. } => UnreachableError::new_err(msg),
        Error::NoSolution { .. } => NoSolutionError::new_err(msg),
        Error::Singular { .. } => SingularError::new_err(msg),
        Error::InvalidParameter { .. } => ParameterError::new_err(msg),
        Error::Path { .. } => PathError::new_err(msg),
        Error::Infeasible { .. } => InfeasibleError::new_err(msg),
        Error::Conflict { .. } => ConflictError::new_err(msg),
        Error::Model { .. } => ModelError::new_err(msg),
        _ => ArmduetError::new_err(msg),
    }
}

/// Extension to turn core results into Python results.
pub(crate) trait IntoPyResult<T> {
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, Error> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| to_py(e, None))
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<ArmduetError>())?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("JointLimitError", py.get_type::<JointLimitError>())?;
    m.add("UnreachableError", py.get_type::<UnreachableError>())?;
    m.add("NoSolutionError", py.get_type::<NoSolutionError>())?;
    m.add("ConflictError", py.get_type::<ConflictError>())?;
    m.add("SingularError", py.get_type::<SingularError>())?;
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add("PathError", py.get_type::<PathError>())?;
    m.add("InfeasibleError", py.get_type::<InfeasibleError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    Ok(())
}

/// Runs a binding's body, turning a Rust panic (a bug in armduet) into
/// `armduet.InternalError` instead of letting it cross into Python.
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_string()))
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(InternalError::new_err(format!("internal error (a bug in armduet, please report it): {msg}")))
        }
    }
}
