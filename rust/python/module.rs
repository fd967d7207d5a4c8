//! The `casing._casing` extension module.

use pyo3::prelude::*;

use super::oscillator;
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
    super::parallel_drive::register(m)?;
    Ok(())
}
