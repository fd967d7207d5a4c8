//! The arm's design conditions: their residuals, the balanced centres of
//! mass, the linearised joint inertias, the links' triangle inequalities,
//! and the constraints of an optimiser's trial tables.

use numpy::PyReadonlyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::params::{arm, at_params, Arm};
use crate::core::parallel_drive::design::{
    balance3, balance6, linearized3, linearized6, residuals3, residuals6, Given, Residual,
};
use crate::core::parallel_drive::params::{link_number, Link, Params, TRIANGLES};
use crate::python::convert::{shape_str, values};
use crate::python::errors::{ArgShape, Locate};

fn residual_list(r: &[Residual]) -> Vec<(String, f64, String)> {
    r.iter()
        .map(|x| (x.name.to_string(), x.value, x.unit.to_string()))
        .collect()
}

/// The design conditions' residuals as `(name, value, unit)`.
#[pyfunction]
pub(super) fn arm_design_residuals(
    table: PyReadonlyArrayDyn<'_, f64>,
    i1a: f64,
    g: f64,
) -> PyResult<Vec<(String, f64, String)>> {
    Ok(match arm(&table, i1a, g)? {
        Arm::Three(p) => residual_list(&residuals3(&p)),
        Arm::Six(p) => residual_list(&residuals6(&p)),
    })
}

/// The centres of mass `rho` (links 2, 3, …) of the balanced arm, keeping
/// `rho5` or `rho4` (at most one is given; neither: the arm's own ρ5).
#[pyfunction]
#[pyo3(signature = (table, i1a, g, rho5=None, rho4=None))]
pub(super) fn arm_balance(
    table: PyReadonlyArrayDyn<'_, f64>,
    i1a: f64,
    g: f64,
    rho5: Option<f64>,
    rho4: Option<f64>,
) -> PyResult<Vec<f64>> {
    let rho = |links: &[crate::core::parallel_drive::Link]| links.iter().map(|l| l.rho).collect();
    match arm(&table, i1a, g)? {
        Arm::Three(p) => {
            let given = at_params(Given::choose(rho5, rho4, p.link(5).rho), 4)?;
            at_params(balance3(&p, given), 4).map(|b| rho(&b.links))
        }
        Arm::Six(p) => {
            let given = at_params(Given::choose(rho5, rho4, p.link(5).rho), 7)?;
            at_params(balance6(&p, given), 7).map(|b| rho(&b.links))
        }
    }
}

/// The constant joint inertias of the linearised arm: eq. (18) for the
/// 3-DOF arm, the corrected eq. (29) diagonal for the six-axis arm.
#[pyfunction]
pub(super) fn arm_linearized_inertias(
    table: PyReadonlyArrayDyn<'_, f64>,
    i1a: f64,
    g: f64,
) -> PyResult<Vec<f64>> {
    Ok(match arm(&table, i1a, g)? {
        Arm::Three(p) => linearized3(&p).to_vec(),
        Arm::Six(p) => linearized6(&p).to_vec(),
    })
}

/// The triangle inequalities that the arm's links break about their
/// centres of mass, as `(link, inequality, amount in kg*m^2)`.
#[pyfunction]
pub(super) fn arm_physical_violations(
    table: PyReadonlyArrayDyn<'_, f64>,
    i1a: f64,
    g: f64,
) -> PyResult<Vec<(usize, &'static str, f64)>> {
    let found = match arm(&table, i1a, g)? {
        Arm::Three(p) => p.physical_violations(),
        Arm::Six(p) => p.physical_violations(),
    };
    Ok(found
        .into_iter()
        .map(|v| (link_number(v.row), TRIANGLES[v.inequality], v.amount))
        .collect())
}

/// The design residuals (`(K, R)`) and triangle margins (`(K, L, 3)`) of a
/// stack of `K` link tables `(K, L, 6)`, L = 4 or 7, as flat lists. For an
/// optimiser's trial points: only finiteness is checked (no sign or
/// parallelogram checks), since the formulas are plain polynomials.
#[pyfunction]
pub(super) fn arm_design_constraints(
    tables: PyReadonlyArrayDyn<'_, f64>,
) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let (shape, flat) = values(&tables)?;
    let links = match shape.as_slice() {
        [_, links @ (4 | 7), 6] => *links,
        _ => {
            return Err(PyValueError::new_err(format!(
                "tables must have shape (K, 4, 6) or (K, 7, 6), got {}",
                shape_str(&shape)
            )))
        }
    };
    if let Some(k) = flat.iter().position(|x| !x.is_finite()) {
        let shapes = [ArgShape {
            name: "tables",
            shape: &shape,
            row: 1,
        }];
        return Err(crate::core::Error::NonFinite {
            argument: "tables",
            index: k,
            value: flat[k],
        })
        .at(&shapes);
    }
    let (mut residuals, mut margins) = (Vec::new(), Vec::new());
    for table in flat.chunks_exact(links * 6) {
        let link = |r: usize| Link::from_row(std::array::from_fn(|c| table[r * 6 + c]));
        if links == 4 {
            let p = Params {
                i1a: 0.0,
                g: 0.0,
                links: std::array::from_fn(link),
            };
            residuals.extend(residuals3(&p).iter().map(|r| r.value));
            margins.extend(p.triangle_margins().iter().flatten());
        } else {
            let p = Params {
                i1a: 0.0,
                g: 0.0,
                links: std::array::from_fn::<Link, 7, _>(link),
            };
            residuals.extend(residuals6(&p).iter().map(|r| r.value));
            margins.extend(p.triangle_margins().iter().flatten());
        }
    }
    Ok((residuals, margins))
}
