//! The arm's vectorised dynamics: one quantity (inertia, Coriolis, gravity,
//! torques, ...) of either arm for every sample.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::params::{arm, Arm};
use crate::core::batch::buffers::zeroed;
use crate::core::batch::pool::with_threads;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::choice::Choice;
use crate::core::parallel_drive::batch::{evaluate, Model, Quantity};
use crate::core::parallel_drive::{Arm3, SixAxisArm};
use crate::python::convert::{array, give, rows, shape_str, too_large, with_tail, Row};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::{threads, Opt, Threads};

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
pub(super) fn arm_dynamics<'py>(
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
