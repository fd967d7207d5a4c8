//! Python entry points for what a machine delivers (`core::capability`):
//! force capability and load factors ([`force`]), task stiffness
//! ([`stiffness`]) and leg limits ([`limits`]), from a batch of task
//! Jacobians or leg segments that the machine's Python face computed, over
//! the arrays they share ([`arrays`]). Arrays in, arrays out; the core
//! computes. No machine here.

mod arrays;
mod force;
mod limits;
mod stiffness;

use pyo3::prelude::*;

use crate::core::capability::MAX_DIM;

/// Adds the capability functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CAPABILITY_MAX_DIM", MAX_DIM)?;
    m.add_function(wrap_pyfunction!(force::force_capability, m)?)?;
    m.add_function(wrap_pyfunction!(force::load_factor, m)?)?;
    m.add_function(wrap_pyfunction!(stiffness::task_stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(limits::leg_limits, m)?)?;
    Ok(())
}
