//! Python entry points for the parallel-drive arm (docs/parallel_drive.md): parameter
//! checks, vectorised dynamics of both arms, and the design conditions.
//!
//! The arm is passed as its link table (`(4, 6)`: the 3-DOF arm, links 2–5;
//! `(7, 6)`: the six-axis arm, links 2–8; columns `I_a, I_t1, I_t2, m, rho,
//! a`), `I1a` and `g`; the table's shape picks the arm.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::convert::{array, fixed, give, rows, shape_str, too_large, with_tail, Row};
use super::errors::{ArgShape, Locate};
use super::options::{threads, Opt, Threads};
use crate::core::batch::buffers::zeroed;
use crate::core::batch::pool::with_threads;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::choice::Choice;
use crate::core::parallel_drive::batch::{evaluate, Model, Quantity, INPUTS};
use crate::core::parallel_drive::design::{
    balance3, balance6, linearized3, linearized6, residual_units, residuals3, residuals6, Given,
    Residual,
};
use crate::core::parallel_drive::params::{Params, COLUMNS, STANDARD_GRAVITY};
use crate::core::parallel_drive::{Arm3, SixAxisArm, TABLE1, TABLE1_I1A};
use crate::core::Result;

/// Either arm's validated parameters.
enum Arm {
    Three(Params<4>),
    Six(Params<7>),
}

/// A core error about the parameters of an arm of `links` links.
fn at_params<T>(r: Result<T>, links: usize) -> PyResult<T> {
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

fn arm(table: &PyReadonlyArrayDyn<'_, f64>, i1a: f64, g: f64) -> PyResult<Arm> {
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
fn arm_check(table: PyReadonlyArrayDyn<'_, f64>, i1a: f64, g: f64) -> PyResult<Vec<String>> {
    Ok(match arm(&table, i1a, g)? {
        Arm::Three(p) => p.non_physical_links(),
        Arm::Six(p) => p.non_physical_links(),
    })
}

fn run<'py, const N: usize, M: Model<N> + Send>(
    py: Python<'py>,
    model: M,
    quantity: Quantity,
    inputs: &[&PyReadonlyArrayDyn<'py, f64>],
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    [f64; N]: Row,
{
    let mut lead = Vec::new();
    let mut data = Vec::with_capacity(inputs.len());
    for (name, a) in INPUTS.iter().zip(inputs) {
        let (l, rows) = rows::<[f64; N]>(name, a, threads)?;
        if !data.is_empty() && l != lead {
            data.into_iter().for_each(give);
            return Err(PyValueError::new_err(format!(
                "{name} has shape {}, but q has shape {} (broadcast them first)",
                shape_str(&with_tail(&l, &[N])),
                shape_str(&with_tail(&lead, &[N]))
            )));
        }
        lead = l;
        data.push(rows);
    }
    let width = quantity.width(N);
    let n = data.first().map_or(0, Vec::len);
    let len = n
        .checked_mul(width)
        .ok_or_else(|| too_large("the output", usize::MAX))?;
    let result = py.detach(move || {
        let slices: Vec<&[[f64; N]]> = data.iter().map(Vec::as_slice).collect();
        let result = with_threads(threads, || {
            let mut out = zeroed("the output", len)?;
            evaluate(&model, quantity, &slices, &mut out, DEFAULT_CHUNK).map(|()| out)
        });
        data.into_iter().for_each(give);
        result.and_then(|r| r)
    });
    let full = with_tail(&lead, &[N]);
    let shapes = INPUTS.map(|name| ArgShape {
        name,
        shape: &full,
        row: N,
    });
    let out = result.at(&shapes)?;
    let tail: &[usize] = match quantity {
        Quantity::MassMatrix | Quantity::Coriolis => &[N, N],
        Quantity::Gravity | Quantity::InverseDynamics => &[N],
        Quantity::PotentialEnergy => &[],
    };
    array(py, out, &with_tail(&lead, tail))
}

/// One dynamics quantity of the arm for every sample. `q` (and `qd`, `qdd`
/// as the quantity needs) have one shape `(..., n)`, n = 3 or 6.
#[pyfunction]
#[pyo3(signature = (table, i1a, g, quantity, q, qd=None, qdd=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn arm_dynamics<'py>(
    py: Python<'py>,
    table: PyReadonlyArrayDyn<'py, f64>,
    i1a: f64,
    g: f64,
    quantity: Opt<Quantity>,
    q: PyReadonlyArrayDyn<'py, f64>,
    qd: Option<PyReadonlyArrayDyn<'py, f64>>,
    qdd: Option<PyReadonlyArrayDyn<'py, f64>>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let arm = arm(&table, i1a, g)?;
    let quantity = quantity.0;
    let threads = self::threads(threads);
    let given: Vec<&PyReadonlyArrayDyn<'py, f64>> = [Some(&q), qd.as_ref(), qdd.as_ref()]
        .into_iter()
        .flatten()
        .collect();
    if given.len() < quantity.inputs() {
        return Err(PyValueError::new_err(format!(
            "{} needs {}",
            quantity.name(),
            INPUTS[..quantity.inputs()].join(", ")
        )));
    }
    let inputs = &given[..quantity.inputs()];
    match arm {
        Arm::Three(p) => run::<3, _>(py, Arm3::new(p), quantity, inputs, threads),
        Arm::Six(p) => run::<6, _>(py, SixAxisArm::new(p), quantity, inputs, threads),
    }
}

fn residual_list(r: &[Residual]) -> Vec<(String, f64, String)> {
    r.iter()
        .map(|x| (x.name.to_string(), x.value, x.unit.to_string()))
        .collect()
}

/// The design conditions' residuals as `(name, value, unit)`.
#[pyfunction]
fn arm_design_residuals(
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
fn arm_balance(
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
fn arm_linearized_inertias(
    table: PyReadonlyArrayDyn<'_, f64>,
    i1a: f64,
    g: f64,
) -> PyResult<Vec<f64>> {
    Ok(match arm(&table, i1a, g)? {
        Arm::Three(p) => linearized3(&p).to_vec(),
        Arm::Six(p) => linearized6(&p).to_vec(),
    })
}

/// Adds the parallel-drive functions and constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("STANDARD_GRAVITY", STANDARD_GRAVITY)?;
    m.add("TABLE1", TABLE1.map(|r| r.to_vec()).to_vec())?;
    m.add("TABLE1_I1A", TABLE1_I1A)?;
    m.add("COLUMNS", COLUMNS)?;
    m.add("RESIDUAL_UNITS", residual_units())?;
    m.add("QUANTITIES", Quantity::names())?;
    m.add_function(wrap_pyfunction!(arm_check, m)?)?;
    m.add_function(wrap_pyfunction!(arm_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(arm_design_residuals, m)?)?;
    m.add_function(wrap_pyfunction!(arm_balance, m)?)?;
    m.add_function(wrap_pyfunction!(arm_linearized_inertias, m)?)?;
    Ok(())
}
