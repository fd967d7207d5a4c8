//! The batches of any machine over rows of task coordinates (inverse
//! kinematics, the platform's pose, Jacobians, measures), each a dict of
//! arrays named as the core names its fields.

use numpy::PyReadonlyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::call::over_poses;
use super::machine::PyMachine;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::mechanism::ops::{batch, What};
use crate::core::mechanism::tasks::casing_line::LineModel;
use crate::core::mechanism::Inputs;
use crate::python::options::{Opt, Threads};

/// One of the batches over `poses (..., N)`: `what` is
/// `"inverse_kinematics"`, `"platform_pose"`, `"jacobians"` or
/// `"measures"`.
#[pyfunction]
#[pyo3(signature = (machine, what, poses, inputs=Opt(Inputs::Legs), constraint=Opt(LineModel::Exact), threads=None))]
pub(super) fn mechanism_batch<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    what: &str,
    poses: PyReadonlyArrayDyn<'py, f64>,
    inputs: Opt<Inputs>,
    constraint: Opt<LineModel>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    let what = match what {
        "inverse_kinematics" => What::InverseKinematics,
        "platform_pose" => What::PlatformPose,
        "jacobians" => What::Jacobians,
        "measures" => What::Measures,
        other => {
            return Err(PyValueError::new_err(format!(
                "what: unknown batch {other:?}"
            )))
        }
    };
    over_poses(py, machine, &poses, threads, |m, rows| {
        batch(m, what, rows, inputs.0, constraint.0, DEFAULT_CHUNK)
    })
}
