//! Python entry points of what any machine delivers per pose
//! (`core::mechanism::capability_fields`): the force capability along
//! generalised forces, a load's load factor, the smallest stiffness per
//! part and the legs' limits, at rows of task coordinates or over a grid
//! beside the measures; each a dict of arrays named as the core names its
//! fields. Validated by the core; the GIL released around it.

use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::call::{over_axes, over_poses};
use super::machine::PyMachine;
use crate::core::batch::normalize::NormalizeOver;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::mechanism::capability_fields::{batch, grid, Capability, Direction, LegLimits};
use crate::core::mechanism::tasks::casing_line::LineModel;
use crate::core::mechanism::Inputs;
use crate::python::options::{Opt, Threads};

/// A direction as Python gives it: `(constant, (slot, axis) or None, both)`.
type DirectionTuple = (Vec<f64>, Option<(usize, [f64; 3])>, bool);
/// Leg limits: `(joint_limits, leg_diameter, base_axes, platform_axes, detail)`.
type LimitsTuple = (Vec<[f64; 2]>, Vec<f64>, Vec<[f64; 3]>, Vec<[f64; 3]>, bool);

fn spec(
    max_force: Option<Vec<[f64; 2]>>,
    directions: Vec<DirectionTuple>,
    wrench: Option<Vec<f64>>,
    stiffness: Option<Vec<f64>>,
    parts: Vec<Vec<usize>>,
    limits: Option<LimitsTuple>,
) -> Capability {
    Capability {
        max_force,
        directions: directions
            .into_iter()
            .map(|(constant, platform, both)| Direction {
                constant,
                platform,
                both,
            })
            .collect(),
        wrench,
        stiffness,
        parts,
        limits: limits.map(
            |(joint, diameter, base_axes, platform_axes, detail)| LegLimits {
                joint,
                diameter,
                base_axes,
                platform_axes,
                detail,
            },
        ),
    }
}

/// The capability fields at `poses (..., N)`, with the flags `reachable`,
/// `singular`, `solved` (and `feasible` with `limits`).
#[pyfunction]
#[pyo3(signature = (machine, poses, *, max_force=None, directions=Vec::new(), wrench=None, stiffness=None, parts=Vec::new(), limits=None, inputs=Opt(Inputs::Legs), constraint=Opt(LineModel::Exact), threads=None))]
#[allow(clippy::too_many_arguments)]
pub(super) fn mechanism_capability<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    poses: PyReadonlyArrayDyn<'py, f64>,
    max_force: Option<Vec<[f64; 2]>>,
    directions: Vec<DirectionTuple>,
    wrench: Option<Vec<f64>>,
    stiffness: Option<Vec<f64>>,
    parts: Vec<Vec<usize>>,
    limits: Option<LimitsTuple>,
    inputs: Opt<Inputs>,
    constraint: Opt<LineModel>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = spec(max_force, directions, wrench, stiffness, parts, limits);
    over_poses(py, machine, &poses, threads, |m, rows| {
        batch(m, &s, rows, inputs.0, constraint.0, DEFAULT_CHUNK)
    })
}

/// The grid's fields (as `mechanism_grid`) and the capability fields, in
/// one pass over the grid of `axes` (1-D, one per task coordinate).
#[pyfunction]
#[pyo3(signature = (machine, axes, *, max_force=None, directions=Vec::new(), wrench=None, stiffness=None, parts=Vec::new(), limits=None, inputs=Opt(Inputs::Legs), constraint=Opt(LineModel::Exact), normalize_over=Opt(NormalizeOver::Reachable), threads=None))]
#[allow(clippy::too_many_arguments)]
pub(super) fn mechanism_capability_grid<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    axes: Vec<PyReadonlyArrayDyn<'py, f64>>,
    max_force: Option<Vec<[f64; 2]>>,
    directions: Vec<DirectionTuple>,
    wrench: Option<Vec<f64>>,
    stiffness: Option<Vec<f64>>,
    parts: Vec<Vec<usize>>,
    limits: Option<LimitsTuple>,
    inputs: Opt<Inputs>,
    constraint: Opt<LineModel>,
    normalize_over: Opt<NormalizeOver>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = spec(max_force, directions, wrench, stiffness, parts, limits);
    over_axes(py, machine, &axes, threads, |m, axes| {
        grid(
            m,
            axes,
            &s,
            inputs.0,
            constraint.0,
            normalize_over.0,
            DEFAULT_CHUNK,
        )
    })
}
