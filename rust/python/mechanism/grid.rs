//! The grid of any machine: one 1-D axis per task coordinate, the measures
//! at every pose of their Cartesian product, as a dict of arrays.

use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::call::over_axes;
use super::machine::PyMachine;
use crate::core::batch::normalize::NormalizeOver;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::mechanism::grid::grid;
use crate::core::mechanism::tasks::casing_line::LineModel;
use crate::core::mechanism::Inputs;
use crate::python::options::{Opt, Threads};

/// The grid over one axis per task coordinate (1-D arrays, in the task's
/// order); fields of shape `(len(axis_0), ..., len(axis_N-1)) + tail`.
#[pyfunction]
#[pyo3(signature = (machine, axes, inputs=Opt(Inputs::Legs), constraint=Opt(LineModel::Exact), normalize_over=Opt(NormalizeOver::Reachable), threads=None))]
pub(super) fn mechanism_grid<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    axes: Vec<PyReadonlyArrayDyn<'py, f64>>,
    inputs: Opt<Inputs>,
    constraint: Opt<LineModel>,
    normalize_over: Opt<NormalizeOver>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    over_axes(py, machine, &axes, threads, |m, axes| {
        grid(
            m,
            axes,
            inputs.0,
            constraint.0,
            normalize_over.0,
            DEFAULT_CHUNK,
        )
    })
}
