//! Python entry points for the parallel-drive arm (SPEC Part 2): parameter
//! checks, vectorised dynamics of both arms, and the design conditions.
//!
//! The arm is passed as its link table (`(4, 6)`: the 3-DOF arm, links 2–5;
//! `(7, 6)`: the six-axis arm, links 2–8; columns `I_a, I_t1, I_t2, m, rho,
//! a`), `I1a` and `g`; the table's shape picks the arm.

use std::sync::Mutex;

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;

use super::convert::{array, fixed, shape_str, with_tail};
use super::errors::{to_py, ArgShape};
use crate::core::parallel::{with_threads, DEFAULT_CHUNK};
use crate::core::parallel_drive::batch::{evaluate, Model, Quantity, INPUTS};
use crate::core::parallel_drive::design::{
    balance3, balance6, linearized3, linearized6, residuals3, residuals6, Given, Residual,
};
use crate::core::parallel_drive::params::{Params, COLUMNS, STANDARD_GRAVITY};
use crate::core::parallel_drive::{Arm3, SixAxisArm, TABLE1, TABLE1_I1A};
use crate::core::Error;

/// Rows per task of the parallel input copy.
const COPY_CHUNK: usize = 16_384;

/// Either arm's validated parameters.
enum Arm {
    Three(Params<4>),
    Six(Params<7>),
}

fn param_error(e: Error, links: usize) -> PyErr {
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
    to_py(e, &shapes)
}

fn arm(table: &PyReadonlyArrayDyn<'_, f64>, i1a: f64, g: f64) -> PyResult<Arm> {
    match table.as_array().shape() {
        [4, 6] => Params::new(fixed::<4, 6>("table", table)?, i1a, g)
            .map(Arm::Three)
            .map_err(|e| param_error(e, 4)),
        [7, 6] => Params::new(fixed::<7, 6>("table", table)?, i1a, g)
            .map(Arm::Six)
            .map_err(|e| param_error(e, 7)),
        other => Err(PyValueError::new_err(format!(
            "table must have shape (4, 6) (links 2-5) or (7, 6) (links 2-8), got {}",
            shape_str(other)
        ))),
    }
}

/// Validates an arm; returns messages for links that are not rigid bodies
/// (the Python layer warns with them).
#[pyfunction]
pub fn arm_check(table: PyReadonlyArrayDyn<'_, f64>, i1a: f64, g: f64) -> PyResult<Vec<String>> {
    Ok(match arm(&table, i1a, g)? {
        Arm::Three(p) => p.non_physical_links(),
        Arm::Six(p) => p.non_physical_links(),
    })
}

fn quantity(name: &str) -> PyResult<Quantity> {
    Ok(match name {
        "mass_matrix" => Quantity::MassMatrix,
        "coriolis" => Quantity::Coriolis,
        "gravity" => Quantity::Gravity,
        "potential_energy" => Quantity::PotentialEnergy,
        "inverse_dynamics" => Quantity::InverseDynamics,
        other => return Err(PyValueError::new_err(format!("unknown quantity {other:?}"))),
    })
}

/// A joint-state row that has a pool of recycled input buffers.
///
/// Copying an input into fresh memory costs more in page faults than in
/// the copy itself (about 3x on this machine's VM), so input buffers are
/// kept between calls: at most [`POOL_BUFFERS`] per row type, each at most
/// [`POOL_BYTES`]. Larger batches use fresh memory and drop it.
trait Row: Copy + Send + Sync + 'static {
    const ZERO: Self;
    fn pool() -> &'static Mutex<Vec<Vec<Self>>>;
}

impl Row for [f64; 3] {
    const ZERO: Self = [0.0; 3];
    fn pool() -> &'static Mutex<Vec<Vec<Self>>> {
        static POOL: Mutex<Vec<Vec<[f64; 3]>>> = Mutex::new(Vec::new());
        &POOL
    }
}

impl Row for [f64; 6] {
    const ZERO: Self = [0.0; 6];
    fn pool() -> &'static Mutex<Vec<Vec<Self>>> {
        static POOL: Mutex<Vec<Vec<[f64; 6]>>> = Mutex::new(Vec::new());
        &POOL
    }
}

/// Buffers kept per row type: one per input of the inverse dynamics.
const POOL_BUFFERS: usize = 3;
/// Largest buffer kept (bytes).
const POOL_BYTES: usize = 64 << 20;

fn locked<R: Row>() -> std::sync::MutexGuard<'static, Vec<Vec<R>>> {
    R::pool()
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// `n` rows of [`Row::ZERO`], in a recycled buffer when one is free.
/// `MemoryError` for a batch whose buffers cannot be allocated (the
/// allocator would otherwise abort the interpreter).
fn too_large(what: &str, values: usize) -> PyErr {
    PyMemoryError::new_err(format!(
        "cannot allocate {what} of {values} values ({:.3e} bytes)",
        values as f64 * 8.0
    ))
}

fn take<R: Row>(n: usize) -> PyResult<Vec<R>> {
    let mut buf = locked::<R>().pop().unwrap_or_default();
    buf.clear();
    let values = n.saturating_mul(std::mem::size_of::<R>() / 8);
    buf.try_reserve_exact(n)
        .map_err(|_| too_large("an input copy", values))?;
    buf.resize(n, R::ZERO);
    Ok(buf)
}

/// A zeroed output buffer of `len` values, zeroed on the rayon pool (its
/// pages are touched for the first time there, in parallel).
fn output(len: usize) -> Option<Vec<f64>> {
    let mut out = Vec::new();
    out.try_reserve_exact(len).ok()?;
    out.par_extend(rayon::iter::repeat_n(0.0, len));
    Some(out)
}

/// Returns `buf` to the pool unless the pool is full or `buf` is large.
fn give<R: Row>(buf: Vec<R>) {
    if buf.capacity() * std::mem::size_of::<R>() <= POOL_BYTES {
        let mut pool = locked::<R>();
        if pool.len() < POOL_BUFFERS {
            pool.push(buf);
        }
    }
}

/// The rows of an array of shape `(..., N)` in C order (any strides).
fn rows<const N: usize>(
    name: &str,
    a: &PyReadonlyArrayDyn<'_, f64>,
    threads: Option<usize>,
) -> PyResult<(Vec<usize>, Vec<[f64; N]>)>
where
    [f64; N]: Row,
{
    let v = a.as_array();
    let shape = v.shape();
    if shape.last() != Some(&N) {
        return Err(PyValueError::new_err(format!(
            "{name} must have shape (..., {N}), got {}",
            shape_str(shape)
        )));
    }
    let lead = shape[..shape.len() - 1].to_vec();
    let mut out = take::<[f64; N]>(lead.iter().product())?;
    // ndarray's `as_slice` is `Some` only in C order (numpy's `as_slice`
    // also accepts Fortran order, whose flat order is not the rows').
    match v.as_slice() {
        Some(flat) => {
            // Copied on the rayon pool: the GIL is held, but the workers
            // only read this slice, and the copy is most of the cost.
            with_threads(threads, || {
                out.par_chunks_mut(COPY_CHUNK)
                    .zip(flat.par_chunks(COPY_CHUNK * N))
                    .for_each(|(dst, src)| {
                        for (d, s) in dst.iter_mut().zip(src.chunks_exact(N)) {
                            d.copy_from_slice(s);
                        }
                    })
            })
            .map_err(|e| to_py(e, &[]))?;
        }
        None => {
            for (k, x) in v.iter().enumerate() {
                out[k / N][k % N] = *x;
            }
        }
    }
    Ok((lead, out))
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
        let (l, rows) = rows::<N>(name, a, threads)?;
        if !data.is_empty() && l != lead {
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
            let mut out = output(len)?;
            Some(evaluate(&model, quantity, &slices, &mut out, DEFAULT_CHUNK).map(|()| out))
        });
        data.into_iter().for_each(give);
        result
    });
    let result = match result {
        Ok(Some(r)) => r,
        Ok(None) => return Err(too_large("the output", len)),
        Err(e) => Err(e),
    };
    let full = with_tail(&lead, &[N]);
    let out = result.map_err(|e| {
        let shapes = INPUTS.map(|name| ArgShape {
            name,
            shape: &full,
            row: N,
        });
        to_py(e, &shapes)
    })?;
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
pub fn arm_dynamics<'py>(
    py: Python<'py>,
    table: PyReadonlyArrayDyn<'py, f64>,
    i1a: f64,
    g: f64,
    quantity: &str,
    q: PyReadonlyArrayDyn<'py, f64>,
    qd: Option<PyReadonlyArrayDyn<'py, f64>>,
    qdd: Option<PyReadonlyArrayDyn<'py, f64>>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let arm = arm(&table, i1a, g)?;
    let quantity = self::quantity(quantity)?;
    let given: Vec<&PyReadonlyArrayDyn<'py, f64>> = [Some(&q), qd.as_ref(), qdd.as_ref()]
        .into_iter()
        .flatten()
        .collect();
    if given.len() < quantity.inputs() {
        return Err(PyValueError::new_err(format!(
            "{quantity:?} needs {}",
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
pub fn arm_design_residuals(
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
/// `rho5` or `rho4` (exactly one is given).
#[pyfunction]
#[pyo3(signature = (table, i1a, g, rho5=None, rho4=None))]
pub fn arm_balance(
    table: PyReadonlyArrayDyn<'_, f64>,
    i1a: f64,
    g: f64,
    rho5: Option<f64>,
    rho4: Option<f64>,
) -> PyResult<Vec<f64>> {
    let given = match (rho5, rho4) {
        (Some(x), None) => Given::Rho5(x),
        (None, Some(x)) => Given::Rho4(x),
        _ => return Err(PyValueError::new_err("give exactly one of rho5 and rho4")),
    };
    let rho = |links: &[crate::core::parallel_drive::Link]| links.iter().map(|l| l.rho).collect();
    match arm(&table, i1a, g)? {
        Arm::Three(p) => balance3(&p, given)
            .map(|b| rho(&b.links))
            .map_err(|e| param_error(e, 4)),
        Arm::Six(p) => balance6(&p, given)
            .map(|b| rho(&b.links))
            .map_err(|e| param_error(e, 7)),
    }
}

/// The constant joint inertias of the linearised arm: eq. (18) for the
/// 3-DOF arm, the corrected eq. (29) diagonal for the six-axis arm.
#[pyfunction]
pub fn arm_linearized_inertias(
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
    m.add_function(wrap_pyfunction!(arm_check, m)?)?;
    m.add_function(wrap_pyfunction!(arm_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(arm_design_residuals, m)?)?;
    m.add_function(wrap_pyfunction!(arm_balance, m)?)?;
    m.add_function(wrap_pyfunction!(arm_linearized_inertias, m)?)?;
    Ok(())
}
