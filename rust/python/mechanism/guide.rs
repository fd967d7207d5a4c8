//! The best position of one guide of any machine at each pose
//! (`core::mechanism::guide_search`), as a dict of arrays `l5`,
//! `objective` and `reachable`.

use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::call::over_poses;
use super::machine::PyMachine;
use crate::core::mechanism::guide_search::{best_guide, GuideObjective, CHUNK, DEFAULT_SAMPLES};
use crate::core::mechanism::tasks::casing_line::LineModel;
use crate::python::options::{Opt, Samples, Threads};

/// The position of guide `guide` (0-based) that maximises `objective` at
/// each of `poses (..., N)`, searched over `samples` samples and a
/// golden-section refinement.
#[pyfunction]
#[pyo3(signature = (machine, poses, objective=Opt(GuideObjective::Margin), guide=0, samples=Samples(DEFAULT_SAMPLES), constraint=Opt(LineModel::Exact), threads=None))]
#[allow(clippy::too_many_arguments)]
pub(super) fn mechanism_best_guide<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    poses: PyReadonlyArrayDyn<'py, f64>,
    objective: Opt<GuideObjective>,
    guide: usize,
    samples: Samples,
    constraint: Opt<LineModel>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    over_poses(py, machine, &poses, threads, |m, rows| {
        best_guide(m, rows, guide, objective.0, samples.0, constraint.0, CHUNK)
    })
}
