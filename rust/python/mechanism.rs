//! Python entry points of the general machine model
//! (`core::mechanism`): a `Machine` handle, validated once on
//! construction and passed to every call, and the batches (inverse
//! kinematics, the platform's pose, Jacobians, measures) and the grid,
//! each returning a dict of arrays named as the core names its fields.

use std::sync::Arc;

use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::{array, shape_error, shape_str, values, with_tail};
use super::errors::{ArgShape, Locate};
use super::options::{threads, Opt, Threads};
use crate::core::batch::normalize::NormalizeOver;
use crate::core::batch::pool::with_threads;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::choice::Choice;
use crate::core::mechanism::grid::grid;
use crate::core::mechanism::kernel::{SINGULAR_RCOND, ZERO_LENGTH};
use crate::core::mechanism::ops::{batch, What};
use crate::core::mechanism::table::Table;
use crate::core::mechanism::tasks::casing_line::LineModel;
use crate::core::mechanism::tasks::rps3::{NEWTON_STEPS, TOLERANCE};
use crate::core::mechanism::{Guide, Inputs, Kind, Leg, Machine};

/// A guide as Python gives it: `(anchor, direction, stroke, max_rate,
/// legs (0-based), position)`.
type GuideTuple = ([f64; 3], [f64; 3], [f64; 2], f64, Vec<usize>, f64);

/// A validated machine (`casing.Mechanism` holds one).
#[pyclass(module = "casing._casing", name = "Machine", frozen)]
pub struct PyMachine {
    pub(super) inner: Arc<Machine>,
}

/// An `(n, k)` array's rows, `name` in errors.
fn table_of<const K: usize>(
    name: &str,
    a: &PyReadonlyArrayDyn<'_, f64>,
    n: usize,
) -> PyResult<Vec<[f64; K]>> {
    if a.shape() != [n, K] {
        return Err(shape_error(name, &shape_str(&[n, K]), a.shape()));
    }
    let (_, v) = values(a)?;
    Ok(v.chunks_exact(K)
        .map(|c| {
            let mut r = [0.0; K];
            r.copy_from_slice(c);
            r
        })
        .collect())
}

#[pymethods]
impl PyMachine {
    /// A machine of `kind` from per-leg arrays `base (N, 3)`, `platform
    /// (N, 3)`, `stroke (N, 2)`, `max_rate (N,)`, `axes (N, 3)` (3-RPS
    /// only) and guides. Errors name the field and the 0-based leg.
    #[new]
    #[pyo3(signature = (kind, base, platform, stroke, max_rate, axes=None, guides=Vec::new()))]
    fn new(
        kind: Opt<Kind>,
        base: PyReadonlyArrayDyn<'_, f64>,
        platform: PyReadonlyArrayDyn<'_, f64>,
        stroke: PyReadonlyArrayDyn<'_, f64>,
        max_rate: PyReadonlyArrayDyn<'_, f64>,
        axes: Option<PyReadonlyArrayDyn<'_, f64>>,
        guides: Vec<GuideTuple>,
    ) -> PyResult<Self> {
        let kind = kind.0;
        let n = kind.legs();
        let base = table_of::<3>("base", &base, n)?;
        let platform = table_of::<3>("platform", &platform, n)?;
        let stroke = table_of::<2>("stroke", &stroke, n)?;
        if max_rate.shape() != [n] {
            return Err(shape_error("max_rate", &shape_str(&[n]), max_rate.shape()));
        }
        let (_, rate) = values(&max_rate)?;
        let legs = (0..n)
            .map(|i| Leg {
                base: base[i],
                platform: platform[i],
                stroke: stroke[i],
                max_rate: rate[i],
            })
            .collect();
        let axes = match axes {
            Some(a) => table_of::<3>("axes", &a, n)?,
            None => Vec::new(),
        };
        let guides = guides
            .into_iter()
            .map(
                |(anchor, direction, stroke, max_rate, legs, position)| Guide {
                    anchor,
                    direction,
                    stroke,
                    max_rate,
                    legs,
                    position,
                },
            )
            .collect();
        Ok(Self {
            inner: Arc::new(Machine::new(kind, legs, guides, axes)?),
        })
    }

    /// The kind's name.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind().name()
    }

    /// The task coordinates' names.
    #[getter]
    fn names(&self) -> Vec<&'static str> {
        self.inner.kind().names().to_vec()
    }

    /// Their units.
    #[getter]
    fn units(&self) -> Vec<&'static str> {
        self.inner.kind().units().to_vec()
    }

    /// The number of inputs for `inputs` (`"legs"` or `"with-guides"`).
    fn inputs(&self, inputs: Opt<Inputs>) -> usize {
        self.inner.inputs(inputs.0)
    }
}

/// The table's fields as a dict of arrays of leading shape `lead`.
pub(super) fn to_dict<'py>(
    py: Python<'py>,
    t: Table,
    lead: &[usize],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for f in t.values {
        d.set_item(f.name, array(py, f.data, &with_tail(lead, &f.tail))?)?;
    }
    for f in t.flags {
        d.set_item(f.name, array(py, f.data, &with_tail(lead, &f.tail))?)?;
    }
    Ok(d)
}

/// One of the batches over `poses (..., N)`: `what` is
/// `"inverse_kinematics"`, `"platform_pose"`, `"jacobians"` or
/// `"measures"`.
#[pyfunction]
#[pyo3(signature = (machine, what, poses, inputs=Opt(Inputs::Legs), constraint=Opt(LineModel::Exact), threads=None))]
fn mechanism_batch<'py>(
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
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "what: unknown batch {other:?}"
            )))
        }
    };
    let n = machine.inner.kind().legs();
    let shape = poses.shape().to_vec();
    if shape.last() != Some(&n) {
        return Err(shape_error("poses", &format!("(..., {n})"), &shape));
    }
    let (_, flat) = values(&poses)?;
    let lead = shape[..shape.len() - 1].to_vec();
    let m = machine.inner.clone();
    let t = py
        .detach(|| {
            with_threads(threads_of(threads), || {
                batch(&m, what, &flat, inputs.0, constraint.0, DEFAULT_CHUNK)
            })
            .and_then(|r| r)
        })
        .at(&[ArgShape {
            name: "poses",
            shape: &shape,
            row: n,
        }])?;
    to_dict(py, t, &lead)
}

fn threads_of(t: Option<Threads>) -> Option<usize> {
    threads(t)
}

/// The grid over one axis per task coordinate (1-D arrays, in the task's
/// order); fields of shape `(len(axis_0), ..., len(axis_N-1)) + tail`.
#[pyfunction]
#[pyo3(signature = (machine, axes, inputs=Opt(Inputs::Legs), constraint=Opt(LineModel::Exact), normalize_over=Opt(NormalizeOver::Reachable), threads=None))]
fn mechanism_grid<'py>(
    py: Python<'py>,
    machine: &PyMachine,
    axes: Vec<PyReadonlyArrayDyn<'py, f64>>,
    inputs: Opt<Inputs>,
    constraint: Opt<LineModel>,
    normalize_over: Opt<NormalizeOver>,
    threads: Option<Threads>,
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
    let t = py.detach(|| {
        with_threads(threads_of(threads), || {
            grid(
                &m,
                &owned,
                inputs.0,
                constraint.0,
                normalize_over.0,
                DEFAULT_CHUNK,
            )
        })
        .and_then(|r| r)
    })?;
    to_dict(py, t, &lead)
}

/// Registers the functions, the `Machine` class and the constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMachine>()?;
    m.add_function(wrap_pyfunction!(mechanism_batch, m)?)?;
    m.add_function(wrap_pyfunction!(mechanism_grid, m)?)?;
    let kinds: Vec<&str> = Kind::CHOICES.iter().map(|(n, _)| *n).collect();
    m.add("MECHANISM_KINDS", kinds)?;
    m.add("MECHANISM_SINGULAR_RCOND", SINGULAR_RCOND)?;
    m.add("MECHANISM_ZERO_LENGTH", ZERO_LENGTH)?;
    m.add("RPS3_NEWTON_STEPS", NEWTON_STEPS)?;
    m.add("RPS3_TOLERANCE", TOLERANCE)?;
    Ok(())
}
