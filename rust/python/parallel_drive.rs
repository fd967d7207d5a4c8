//! Python entry points for the parallel-drive arm (docs/parallel_drive.md): parameter
//! checks, vectorised dynamics of both arms, and the design conditions.
//!
//! The arm is passed as its link table (`(4, 6)`: the 3-DOF arm, links 2–5;
//! `(7, 6)`: the six-axis arm, links 2–8; columns `I_a, I_t1, I_t2, m, rho,
//! a`), `I1a` and `g`; the table's shape picks the arm.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::convert::{
    array, fixed, give, rows, shape_str, too_large, values, vector, with_tail, Row,
};
use super::errors::{ArgShape, Locate};
use super::options::{threads, Opt, Threads};
use crate::core::batch::buffers::zeroed;
use crate::core::batch::pool::with_threads;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::choice::Choice;
use crate::core::parallel_drive::batch::{evaluate, Model, Quantity};
use crate::core::parallel_drive::design::{
    balance3, balance6, linearized3, linearized6, residual_units, residuals3, residuals6, Given,
    Residual,
};
use crate::core::parallel_drive::forward::PD_RTOL;
use crate::core::parallel_drive::params::{
    link_number, Link, Params, COLUMNS, STANDARD_GRAVITY, TRIANGLES,
};
use crate::core::parallel_drive::simulate::{
    default_chunk, simulate, Buffers, Control, Controller, Grid, Trajectories, GRID_RTOL, INPUTS,
};
use crate::core::parallel_drive::{Arm3, SixAxisArm, TABLE1, TABLE1_I1A, TABLE1_REALISABLE};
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
    let names = quantity.input_names();
    let mut lead = Vec::new();
    let mut data = Vec::with_capacity(inputs.len());
    for (name, a) in names.iter().zip(inputs) {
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
    let shapes = names.map(|name| ArgShape {
        name,
        shape: &full,
        row: N,
    });
    let out = result.at(&shapes)?;
    let tail: &[usize] = match quantity {
        Quantity::MassMatrix | Quantity::Coriolis => &[N, N],
        Quantity::Gravity | Quantity::InverseDynamics | Quantity::ForwardDynamics => &[N],
        Quantity::PotentialEnergy => &[],
    };
    array(py, out, &with_tail(&lead, tail))
}

/// One dynamics quantity of the arm for every sample. `q` (and `qd`, `qdd`
/// or `tau` as the quantity needs, passed as `qd`, `qdd`) have one shape
/// `(..., n)`, n = 3 or 6.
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
            quantity.input_names()[..quantity.inputs()].join(", ")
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

/// The triangle inequalities that the arm's links break about their
/// centres of mass, as `(link, inequality, amount in kg*m^2)`.
#[pyfunction]
fn arm_physical_violations(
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
fn arm_design_constraints(tables: PyReadonlyArrayDyn<'_, f64>) -> PyResult<(Vec<f64>, Vec<f64>)> {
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

/// The shape the next simulation input should have, if `lead` (its shape
/// without the joint axis) is not it, given the leading shapes `before` of
/// the inputs before it (in `INPUTS` order).
fn shape_problem(
    lead: &[usize],
    before: &[Vec<usize>],
    samples: usize,
    n: usize,
) -> Option<String> {
    match before {
        [] => (lead.last() != Some(&samples))
            .then(|| format!("(..., {samples}, {n}) (T = len(t) = {samples})")),
        [first, ..] if before.len() < 3 => (lead != first.as_slice())
            .then(|| format!("{} like q_desired", shape_str(&with_tail(first, &[n])))),
        [first, ..] => {
            let batch = &first[..first.len() - 1];
            (lead != batch).then(|| {
                format!(
                    "{} (q_desired's without its time axis)",
                    shape_str(&with_tail(batch, &[n]))
                )
            })
        }
    }
}

/// What [`arm_simulate`] returns: q, q̇, τ (`(..., T, n)`), saturated
/// (`(..., T, n)`), failed (`(...)`) and the RK4 step.
type Simulated<'py> = (
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<bool>>,
    Bound<'py, PyArrayDyn<bool>>,
    f64,
);

/// The arrays of one simulation call.
struct SimArgs<'a, 'py> {
    t: &'a PyReadonlyArrayDyn<'py, f64>,
    /// q_desired, qd_desired, qdd_desired, q0, qd0 (in `INPUTS` order).
    arrays: [&'a PyReadonlyArrayDyn<'py, f64>; 5],
    /// kp, kd, tau_max.
    gains: [&'a PyReadonlyArrayDyn<'py, f64>; 3],
    controller: Controller,
    dt: Option<f64>,
    threads: Option<usize>,
}

fn run_simulation<'py, const N: usize, M: Model<N> + Send>(
    py: Python<'py>,
    model: M,
    inertia: [f64; N],
    args: SimArgs<'_, 'py>,
) -> PyResult<Simulated<'py>>
where
    [f64; N]: Row,
{
    let (t_shape, t) = values(args.t)?;
    if t_shape.len() != 1 {
        return Err(PyValueError::new_err(format!(
            "t must have shape (T,), got {}",
            shape_str(&t_shape)
        )));
    }
    let t_shapes = [ArgShape {
        name: "t",
        shape: &t_shape,
        row: 1,
    }];
    let grid = Grid::new(&t, args.dt).at(&t_shapes)?;
    let [kp, kd, tau_max] =
        [("kp", 0), ("kd", 1), ("tau_max", 2)].map(|(name, k)| vector::<N>(name, args.gains[k]));
    let control = Control::new(args.controller, kp?, kd?, inertia, tau_max?);
    let gain_shapes = ["kp", "kd", "tau_max"].map(|name| ArgShape {
        name,
        shape: &[N],
        row: 1,
    });
    let control = control.at(&gain_shapes)?;
    let mut leads: Vec<Vec<usize>> = Vec::new();
    let mut data: Vec<Vec<[f64; N]>> = Vec::with_capacity(INPUTS.len());
    for (name, a) in INPUTS.iter().zip(args.arrays) {
        let (lead, rows) = match rows::<[f64; N]>(name, a, args.threads) {
            Ok(x) => x,
            Err(e) => {
                data.into_iter().for_each(give);
                return Err(e);
            }
        };
        if let Some(want) = shape_problem(&lead, &leads, grid.samples, N) {
            give(rows);
            data.into_iter().for_each(give);
            return Err(PyValueError::new_err(format!(
                "{name} must have shape {want}, got {}",
                shape_str(&with_tail(&lead, &[N]))
            )));
        }
        leads.push(lead);
        data.push(rows);
    }
    let batch = leads[3].iter().product::<usize>();
    let width = grid.samples * N;
    let result = py.detach(move || {
        let [q, qd, qdd, q0, qd0] = [0, 1, 2, 3, 4].map(|k| data[k].as_slice());
        let inputs = Trajectories {
            q,
            qd,
            qdd,
            q0,
            qd0,
        };
        let result = with_threads(args.threads, || {
            let mut out = Buffers::zeroed(batch, width)?;
            let chunk = default_chunk(&grid, batch);
            simulate(&model, &control, &grid, &inputs, out.outputs(), chunk).map(|()| out)
        });
        data.into_iter().for_each(give);
        result.and_then(|r| r)
    });
    let full = with_tail(&leads[0], &[N]);
    let start = with_tail(&leads[3], &[N]);
    let shapes = INPUTS.map(|name| ArgShape {
        name,
        shape: if name.ends_with("desired") {
            &full
        } else {
            &start
        },
        row: N,
    });
    let out = result.at(&shapes)?;
    Ok((
        array(py, out.q, &full)?,
        array(py, out.qd, &full)?,
        array(py, out.tau, &full)?,
        array(py, out.saturated, &full)?,
        array(py, out.failed, &leads[3])?,
        grid.dt(),
    ))
}

/// Simulates the arm's closed loop over a batch of desired trajectories:
/// `t` `(T,)`, `q_desired`, `qd_desired`, `qdd_desired` `(..., T, n)`,
/// `q0`, `qd0` `(..., n)`, `kp`, `kd`, `tau_max` `(n,)`.
#[pyfunction]
#[pyo3(signature = (
    table, i1a, g, controller, t, q_desired, qd_desired, qdd_desired, q0, qd0, kp, kd, tau_max,
    dt=None, threads=None
))]
#[allow(clippy::too_many_arguments)]
fn arm_simulate<'py>(
    py: Python<'py>,
    table: PyReadonlyArrayDyn<'py, f64>,
    i1a: f64,
    g: f64,
    controller: Opt<Controller>,
    t: PyReadonlyArrayDyn<'py, f64>,
    q_desired: PyReadonlyArrayDyn<'py, f64>,
    qd_desired: PyReadonlyArrayDyn<'py, f64>,
    qdd_desired: PyReadonlyArrayDyn<'py, f64>,
    q0: PyReadonlyArrayDyn<'py, f64>,
    qd0: PyReadonlyArrayDyn<'py, f64>,
    kp: PyReadonlyArrayDyn<'py, f64>,
    kd: PyReadonlyArrayDyn<'py, f64>,
    tau_max: PyReadonlyArrayDyn<'py, f64>,
    dt: Option<f64>,
    threads: Option<Threads>,
) -> PyResult<Simulated<'py>> {
    let args = SimArgs {
        t: &t,
        arrays: [&q_desired, &qd_desired, &qdd_desired, &q0, &qd0],
        gains: [&kp, &kd, &tau_max],
        controller: controller.0,
        dt,
        threads: self::threads(threads),
    };
    match arm(&table, i1a, g)? {
        Arm::Three(p) => run_simulation::<3, _>(py, Arm3::new(p), linearized3(&p), args),
        Arm::Six(p) => run_simulation::<6, _>(py, SixAxisArm::new(p), linearized6(&p), args),
    }
}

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
    m.add_function(wrap_pyfunction!(arm_check, m)?)?;
    m.add_function(wrap_pyfunction!(arm_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(arm_design_residuals, m)?)?;
    m.add_function(wrap_pyfunction!(arm_balance, m)?)?;
    m.add_function(wrap_pyfunction!(arm_linearized_inertias, m)?)?;
    m.add_function(wrap_pyfunction!(arm_physical_violations, m)?)?;
    m.add_function(wrap_pyfunction!(arm_design_constraints, m)?)?;
    m.add_function(wrap_pyfunction!(arm_simulate, m)?)?;
    Ok(())
}
