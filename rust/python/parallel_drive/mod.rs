//! Python entry points for the parallel-drive arm (docs/parallel_drive.md),
//! one file per concern as in `core::parallel_drive`: parameter checks
//! ([`params`]), vectorised dynamics of both arms ([`batch`]), the design
//! conditions ([`design`]) and the closed-loop simulation ([`simulate`]);
//! this file registers them and the arm's constants.
//!
//! The arm is passed as its link table (`(4, 6)`: the 3-DOF arm, links 2–5;
//! `(7, 6)`: the six-axis arm, links 2–8; columns `I_a, I_t1, I_t2, m, rho,
//! a`), `I1a` and `g`; the table's shape picks the arm.

mod batch;
mod design;
mod params;
mod simulate;

use pyo3::prelude::*;

use crate::core::choice::Choice;
use crate::core::parallel_drive::batch::Quantity;
use crate::core::parallel_drive::design::residual_units;
use crate::core::parallel_drive::forward::PD_RTOL;
use crate::core::parallel_drive::params::{COLUMNS, STANDARD_GRAVITY, TRIANGLES};
use crate::core::parallel_drive::simulate::{Controller, GRID_RTOL};
use crate::core::parallel_drive::{TABLE1, TABLE1_I1A, TABLE1_REALISABLE};

/// Adds the parallel-drive functions and constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("STANDARD_GRAVITY", STANDARD_GRAVITY)?;
    m.add("TABLE1", TABLE1.map(|r| r.to_vec()).to_vec())?;
    m.add("TABLE1_I1A", TABLE1_I1A)?;
    m.add(
        "TABLE1_REALISABLE",
        TABLE1_REALISABLE.map(|r| r.to_vec()).to_vec(),
    )?;
    m.add("COLUMNS", COLUMNS)?;
    m.add("RESIDUAL_UNITS", residual_units())?;
    m.add("QUANTITIES", Quantity::names())?;
    m.add("CONTROLLERS", Controller::names())?;
    m.add("TRIANGLES", TRIANGLES)?;
    m.add("PD_RTOL", PD_RTOL)?;
    m.add("GRID_RTOL", GRID_RTOL)?;
    m.add_function(wrap_pyfunction!(params::arm_check, m)?)?;
    m.add_function(wrap_pyfunction!(batch::arm_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(design::arm_design_residuals, m)?)?;
    m.add_function(wrap_pyfunction!(design::arm_balance, m)?)?;
    m.add_function(wrap_pyfunction!(design::arm_linearized_inertias, m)?)?;
    m.add_function(wrap_pyfunction!(design::arm_physical_violations, m)?)?;
    m.add_function(wrap_pyfunction!(design::arm_design_constraints, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::arm_simulate, m)?)?;
    Ok(())
}
