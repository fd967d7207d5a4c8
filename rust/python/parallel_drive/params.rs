//! The arm as Python passes it: its link table (`(4, 6)`: the 3-DOF arm,
//! links 2–5; `(7, 6)`: the six-axis arm, links 2–8; columns `I_a, I_t1,
//! I_t2, m, rho, a`), `I1a` and `g`, the table's shape picking the arm;
//! validated once, errors naming the column and the link.

use numpy::PyReadonlyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::core::parallel_drive::params::{Params, COLUMNS};
use crate::core::Result;
use crate::python::convert::{fixed, shape_str};
use crate::python::errors::{ArgShape, Locate};

/// Either arm's validated parameters.
pub(super) enum Arm {
    Three(Params<4>),
    Six(Params<7>),
}

/// A core error about the parameters of an arm of `links` links.
pub(super) fn at_params<T>(r: Result<T>, links: usize) -> PyResult<T> {
    let row = [links];
    let shapes: Vec<ArgShape<'_>> = COLUMNS
        .iter()
        .map(|&name| ArgShape {
            name,
            shape: &row,
            row: 1,
        })
        .chain(["I1a", "g", "rho5", "rho4"].map(|name| ArgShape {
            name,
            shape: &[],
            row: 1,
        }))
        .collect();
    r.at(&shapes)
}

pub(super) fn arm(table: &PyReadonlyArrayDyn<'_, f64>, i1a: f64, g: f64) -> PyResult<Arm> {
    match table.as_array().shape() {
        [4, 6] => at_params(Params::new(fixed::<4, 6>("table", table)?, i1a, g), 4).map(Arm::Three),
        [7, 6] => at_params(Params::new(fixed::<7, 6>("table", table)?, i1a, g), 7).map(Arm::Six),
        other => Err(PyValueError::new_err(format!(
            "table must have shape (4, 6) (links 2-5) or (7, 6) (links 2-8), got {}",
            shape_str(other)
        ))),
    }
}

/// Validates an arm; returns messages for links that are not rigid bodies
/// (the Python layer warns with them).
#[pyfunction]
pub(super) fn arm_check(
    table: PyReadonlyArrayDyn<'_, f64>,
    i1a: f64,
    g: f64,
) -> PyResult<Vec<String>> {
    Ok(match arm(&table, i1a, g)? {
        Arm::Three(p) => p.non_physical_links(),
        Arm::Six(p) => p.non_physical_links(),
    })
}
