//! The `casing._casing` extension module.

use pyo3::prelude::*;

use super::{manipulability, oscillator};
use crate::core::jacobian::SINGULAR_RCOND;
use crate::core::kinematics::ZERO_LENGTH;

#[pymodule]
fn _casing(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SINGULAR_RCOND", SINGULAR_RCOND)?;
    m.add("ZERO_LENGTH", ZERO_LENGTH)?;
    m.add_function(wrap_pyfunction!(oscillator::validate_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(oscillator::rotation, m)?)?;
    m.add_function(wrap_pyfunction!(oscillator::inverse_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(oscillator::jacobians, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability::manipulability, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability::ellipsoid, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability::manipulability_grid, m)?)?;
    m.add_function(wrap_pyfunction!(manipulability::grid_bytes_per_pose, m)?)?;
    super::parallel_drive::register(m)?;
    Ok(())
}
