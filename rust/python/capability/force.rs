//! Force capability along a direction and a load's load factor, at every
//! pose of a batch of task Jacobians, against the inputs' push and pull
//! limits.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;

use super::arrays::{detached, exactly, jacobian};
use crate::core::capability::force::{capability_batch, load_factor_batch, ForceLimits};
use crate::python::convert::{array, with_tail};
use crate::python::options::Threads;

/// `(push, pull)` limits from a `(C, 2)` array.
fn limits(a: &PyReadonlyArrayDyn<'_, f64>, c: usize) -> PyResult<ForceLimits> {
    let v = exactly("max_force", a, &[c, 2])?;
    let push = v.iter().step_by(2).copied().collect();
    let pull = v.iter().skip(1).step_by(2).copied().collect();
    Ok(ForceLimits::new(push, pull)?)
}

/// A float and an int array.
type FloatsInts<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<i32>>);

/// The largest `α >= 0` with `α d` held, and the binding input (−1 where
/// none), at every pose: `jacobian (..., M, C)`, `max_force (C, 2)`,
/// `direction (..., M)`.
#[pyfunction]
#[pyo3(signature = (jacobian, max_force, direction, threads=None))]
pub(super) fn force_capability<'py>(
    py: Python<'py>,
    jacobian: PyReadonlyArrayDyn<'py, f64>,
    max_force: PyReadonlyArrayDyn<'py, f64>,
    direction: PyReadonlyArrayDyn<'py, f64>,
    threads: Option<Threads>,
) -> PyResult<FloatsInts<'py>> {
    let (lead, m, c, jv) = self::jacobian(&jacobian)?;
    let lim = limits(&max_force, c)?;
    let d = exactly("direction", &direction, &with_tail(&lead, &[m]))?;
    let n: usize = lead.iter().product();
    let (alpha, binding) = detached(py, threads, move || {
        let (mut a, mut b) = (vec![0.0; n], vec![0; n]);
        capability_batch(&jv, m, c, &lim, &d, &mut a, &mut b).map(|()| (a, b))
    })?;
    Ok((array(py, alpha, &lead)?, array(py, binding, &lead)?))
}

/// The load factor, the binding input and the input forces at every pose:
/// `jacobian (..., M, C)`, `max_force (C, 2)`, `wrench (..., M)`.
#[pyfunction]
#[pyo3(signature = (jacobian, max_force, wrench, threads=None))]
#[allow(clippy::type_complexity)]
pub(super) fn load_factor<'py>(
    py: Python<'py>,
    jacobian: PyReadonlyArrayDyn<'py, f64>,
    max_force: PyReadonlyArrayDyn<'py, f64>,
    wrench: PyReadonlyArrayDyn<'py, f64>,
    threads: Option<Threads>,
) -> PyResult<(
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<i32>>,
    Bound<'py, PyArrayDyn<f64>>,
)> {
    let (lead, m, c, jv) = self::jacobian(&jacobian)?;
    let lim = limits(&max_force, c)?;
    let w = exactly("wrench", &wrench, &with_tail(&lead, &[m]))?;
    let n: usize = lead.iter().product();
    let (factor, binding, forces) = detached(py, threads, move || {
        let (mut fa, mut b, mut fo) = (vec![0.0; n], vec![0; n], vec![0.0; n * c]);
        load_factor_batch(&jv, m, c, &lim, &w, &mut fa, &mut b, &mut fo).map(|()| (fa, b, fo))
    })?;
    Ok((
        array(py, factor, &lead)?,
        array(py, binding, &lead)?,
        array(py, forces, &with_tail(&lead, &[c]))?,
    ))
}
