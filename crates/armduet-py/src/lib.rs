//! Python bindings of armduet: conversions and error mapping only; every
//! algorithm lives in `armduet-core`.

use pyo3::prelude::*;

mod cell;
mod collide;
// control
mod control;
mod convert;
mod errors;
mod numerics;
mod plan;
mod pose;
mod resolve;
mod robot;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    collide::register(m)?;
    numerics::register(m)?;
    m.add_class::<robot::PyArm>()?;
    m.add_function(wrap_pyfunction!(robot::arm_names, m)?)?;
    m.add_class::<robot::PyPayload>()?;
    m.add_class::<robot::PyIkSolution>()?;
    m.add_class::<plan::PyTrajectory>()?;
    m.add_function(wrap_pyfunction!(plan::plan_path, m)?)?;
    m.add_function(wrap_pyfunction!(plan::verify_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(plan::table_6_2, m)?)?;
    m.add_function(wrap_pyfunction!(resolve::resolve_pair, m)?)?;
    m.add_function(wrap_pyfunction!(cell::resolve_cell, m)?)?;
    m.add_function(wrap_pyfunction!(pose::rotation_from_euler, m)?)?;
    m.add_function(wrap_pyfunction!(pose::euler_from_rotation, m)?)?;
    m.add_function(wrap_pyfunction!(pose::angular_velocity_map, m)?)?;
    m.add_function(wrap_pyfunction!(pose::euler_rate_map, m)?)?;
    // control
    m.add_class::<control::PyController>()?;
    m.add_function(wrap_pyfunction!(control::control_reference, m)?)?;
    m.add_function(wrap_pyfunction!(control::control_operation_counts, m)?)?;
    m.add_function(wrap_pyfunction!(control::tune_baseline_gain, m)?)?;
    Ok(())
}
