//! Forward kinematics of any machine (`core::mechanism::forward`): rows of
//! measured lengths, starts and guide positions in, a dict of arrays
//! `poses`, `residual`, `rcond`, `iterations`, `converged` and
//! `mode_changed` out.

use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::call::over_poses;
use super::machine::PyMachine;
use crate::core::mechanism::forward::{forward_kinematics, Settings, CHUNK};
use crate::python::convert::values;
use crate::python::options::{MaxIter, Threads};

/// Damped Newton from `initial (n, N)` to the poses whose leg lengths are
/// `lengths (n, N)`, with every guide at `guides (n, G)` (None: where the
/// machine holds it).
#[pyfunction]
#[pyo3(signature = (machine, lengths, initial, guides, tol, max_iter, threads=None))]
#[allow(clippy::too_many_arguments)]
pub(super) fn mechanism_forward<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    lengths: PyReadonlyArrayDyn<'py, f64>,
    initial: PyReadonlyArrayDyn<'py, f64>,
    guides: Option<PyReadonlyArrayDyn<'py, f64>>,
    tol: f64,
    max_iter: MaxIter,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    let (_, starts) = values(&initial)?;
    let positions = match &guides {
        Some(g) => values(g)?.1,
        None => Vec::new(),
    };
    let settings = Settings {
        tol,
        max_iter: max_iter.0,
    };
    over_poses(py, machine, &lengths, threads, move |m, rows| {
        forward_kinematics(m, rows, &starts, &positions, settings, CHUNK)
    })
}
