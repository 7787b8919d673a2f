//! Euler-angle helpers of eqs. (2.2), (2.12), (2.13) for Python.

use armduet_core::pose;
use nalgebra::Vector3;
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::errors::guard;

use crate::convert::{mat3, output, rows};
use crate::errors::IntoPyResult;

fn mat_out<'py>(py: Python<'py>, m: &nalgebra::Matrix3<f64>) -> Bound<'py, PyArrayDyn<f64>> {
    output(py, false, 1, &[3, 3], m.transpose().as_slice().to_vec())
}

/// R = Rz(gamma) Ry(beta) Rx(alpha), eq. (2.2). `euler` = (alpha, beta, gamma) in rad,
/// shape (3,) or (N, 3); returns (3, 3) or (N, 3, 3).
#[pyfunction]
pub(crate) fn rotation_from_euler<'py>(
    py: Python<'py>,
    euler: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    guard(|| {
        let e = rows("euler", euler, 3)?;
        let mut data = Vec::with_capacity(e.len() * 9);
        for i in 0..e.len() {
            let r = pose::rotation_from_euler(Vector3::from_column_slice(&e.data[i * 3..i * 3 + 3]));
            data.extend_from_slice(r.transpose().as_slice());
        }
        Ok(output(py, e.batch, e.len(), &[3, 3], data))
    })
}

/// Euler angles (alpha, beta, gamma) in rad of a rotation matrix (Appendix C).
/// At beta = +-90 deg alpha is 0, or the reference's alpha when `reference` is given.
#[pyfunction]
#[pyo3(signature = (rotation, reference = None))]
pub(crate) fn euler_from_rotation<'py>(
    py: Python<'py>,
    rotation: &Bound<'py, PyAny>,
    reference: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    guard(|| {
        let r = mat3("rotation", rotation)?;
        pose::check_rotation("rotation", &r).py()?;
        let reference = match reference {
            Some(o) => Some(Vector3::from_column_slice(&rows("reference", o, 3)?.data[..3])),
            None => None,
        };
        let e = pose::euler_from_rotation_near(&r, reference);
        Ok(output(py, false, 1, &[3], e.as_slice().to_vec()))
    })
}

/// E(Phi) of eq. (2.12): Omega = E(Phi) Phidot. Shape (3, 3).
#[pyfunction]
pub(crate) fn angular_velocity_map<'py>(
    py: Python<'py>,
    euler: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    guard(|| {
        let e = Vector3::from_column_slice(&rows("euler", euler, 3)?.data[..3]);
        Ok(mat_out(py, &pose::angular_velocity_map(e)))
    })
}

/// M(Phi) of eq. (2.13): Phidot = M(Phi) Omega. Raises SingularError at beta = +-90 deg.
#[pyfunction]
pub(crate) fn euler_rate_map<'py>(py: Python<'py>, euler: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    guard(|| {
        let e = Vector3::from_column_slice(&rows("euler", euler, 3)?.data[..3]);
        Ok(mat_out(py, &pose::euler_rate_map(e).py()?))
    })
}
