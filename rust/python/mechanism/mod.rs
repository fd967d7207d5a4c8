//! Python entry points of the general machine model (`core::mechanism`),
//! one file per concern as in the core: the `Machine` handle, validated
//! once ([`machine`]); how every call reads its poses or axes and returns
//! the core's table ([`call`]); the batches ([`ops`]); the grid
//! ([`grid`]); the best guide position ([`guide`]); forward kinematics
//! ([`forward`]); and what a machine delivers, per pose and in the grid
//! ([`capability_fields`]). This file registers them and the model's
//! constants. No machine's core or binding is used here.

mod call;
mod capability_fields;
mod forward;
mod grid;
mod guide;
mod machine;
mod ops;

use pyo3::prelude::*;

use crate::core::choice::Choice;
use crate::core::mechanism::kernel::{SINGULAR_RCOND, ZERO_LENGTH};
use crate::core::mechanism::tasks::rps3::{NEWTON_STEPS, TOLERANCE};
use crate::core::mechanism::Kind;

/// Registers the functions, the `Machine` class and the constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<machine::PyMachine>()?;
    m.add_function(wrap_pyfunction!(ops::mechanism_batch, m)?)?;
    m.add_function(wrap_pyfunction!(grid::mechanism_grid, m)?)?;
    m.add_function(wrap_pyfunction!(guide::mechanism_best_guide, m)?)?;
    m.add_function(wrap_pyfunction!(forward::mechanism_forward, m)?)?;
    let kinds: Vec<&str> = Kind::CHOICES.iter().map(|(n, _)| *n).collect();
    m.add("MECHANISM_KINDS", kinds)?;
    m.add("MECHANISM_SINGULAR_RCOND", SINGULAR_RCOND)?;
    m.add("MECHANISM_ZERO_LENGTH", ZERO_LENGTH)?;
    m.add("RPS3_NEWTON_STEPS", NEWTON_STEPS)?;
    m.add("RPS3_TOLERANCE", TOLERANCE)?;
    m.add_function(wrap_pyfunction!(
        capability_fields::mechanism_capability,
        m
    )?)?;
    m.add_function(wrap_pyfunction!(
        capability_fields::mechanism_capability_grid,
        m
    )?)?;
    Ok(())
}
