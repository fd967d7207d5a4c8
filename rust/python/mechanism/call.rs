//! One call of a machine, read and run the same way by every entry point:
//! its rows of task coordinates `poses (..., N)` or its grid axes (1-D, one
//! per task coordinate) read and checked, the core run on them with the GIL
//! released on a pool of `threads`, and the core's table of named fields
//! handed back as a dict of arrays.

use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::machine::PyMachine;
use crate::core::batch::pool::with_threads;
use crate::core::mechanism::table::Table;
use crate::core::mechanism::Machine;
use crate::core::Result;
use crate::python::convert::{array, shape_error, values, with_tail};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::{threads, Threads};

/// The table's fields as a dict of arrays of leading shape `lead`.
fn to_dict<'py>(py: Python<'py>, t: Table, lead: &[usize]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for f in t.values {
        d.set_item(f.name, array(py, f.data, &with_tail(lead, &f.tail))?)?;
    }
    for f in t.flags {
        d.set_item(f.name, array(py, f.data, &with_tail(lead, &f.tail))?)?;
    }
    Ok(d)
}

/// Runs `f` on the machine and the rows of `poses (..., N)` (flat), with
/// the GIL released on a pool of `threads`; the table as a dict of arrays
/// of the poses' leading shape, errors located against `poses`.
pub(super) fn over_poses<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    poses: &PyReadonlyArrayDyn<'py, f64>,
    threads: Option<Threads>,
    f: impl FnOnce(&Machine, &[f64]) -> Result<Table> + Send,
) -> PyResult<Bound<'py, PyDict>> {
    let n = machine.inner.kind().legs();
    let shape = poses.shape().to_vec();
    if shape.last() != Some(&n) {
        return Err(shape_error("poses", &format!("(..., {n})"), &shape));
    }
    let (_, flat) = values(poses)?;
    let lead = shape[..shape.len() - 1].to_vec();
    let m = machine.inner.clone();
    let t = py
        .detach(|| with_threads(self::threads(threads), || f(&m, &flat)).and_then(|r| r))
        .at(&[ArgShape {
            name: "poses",
            shape: &shape,
            row: n,
        }])?;
    to_dict(py, t, &lead)
}

/// Runs `f` on the machine and the values of `axes` (each 1-D, named in
/// errors by its task coordinate), with the GIL released on a pool of
/// `threads`; the table as a dict of arrays of the grid's shape (one
/// length per axis).
pub(super) fn over_axes<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    axes: &[PyReadonlyArrayDyn<'py, f64>],
    threads: Option<Threads>,
    f: impl FnOnce(&Machine, &[Vec<f64>]) -> Result<Table> + Send,
) -> PyResult<Bound<'py, PyDict>> {
    let mut lead = Vec::new();
    let mut owned = Vec::new();
    for (a, name) in axes.iter().zip(machine.inner.kind().names()) {
        if a.ndim() != 1 {
            return Err(shape_error(name, "(n,)", a.shape()));
        }
        let (_, v) = values(a)?;
        lead.push(v.len());
        owned.push(v);
    }
    if axes.len() != machine.inner.kind().legs() {
        lead.clear();
    }
    let m = machine.inner.clone();
    let t = py.detach(|| with_threads(self::threads(threads), || f(&m, &owned)).and_then(|r| r))?;
    to_dict(py, t, &lead)
}
