//! Python entry points for what a machine delivers (`core::capability`):
//! force capability, load factors, task stiffness and leg limits, from a
//! batch of task Jacobians or leg segments that the machine's Python face
//! computed. Arrays in, arrays out; the core computes.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::{array, shape_error, shape_str, values, with_tail};
use super::options::{threads, Threads};
use crate::core::batch::pool::with_threads;
use crate::core::capability::force::{capability_batch, load_factor_batch, ForceLimits};
use crate::core::capability::limits::{limits_batch, LimitBuffers};
use crate::core::capability::stiffness::{stiffness_batch, StiffnessBuffers};
use crate::core::capability::MAX_DIM;
use crate::core::Result;

/// A batch of Jacobians `(..., M, C)`: leading shape, `M`, `C`, values.
fn jacobian(a: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<(Vec<usize>, usize, usize, Vec<f64>)> {
    let (shape, v) = values(a)?;
    match shape.as_slice() {
        [lead @ .., m, c] if (1..=MAX_DIM).contains(m) && (1..=MAX_DIM).contains(c) => {
            Ok((lead.to_vec(), *m, *c, v))
        }
        _ => Err(shape_error(
            "jacobian",
            &format!("(..., M, C) with M and C from 1 to {MAX_DIM}"),
            &shape,
        )),
    }
}

/// An array of exactly `want`'s shape, as values.
fn exactly(name: &str, a: &PyReadonlyArrayDyn<'_, f64>, want: &[usize]) -> PyResult<Vec<f64>> {
    let (shape, v) = values(a)?;
    if shape != want {
        return Err(shape_error(name, &shape_str(want), &shape));
    }
    Ok(v)
}

/// `(push, pull)` limits from a `(C, 2)` array.
fn limits(a: &PyReadonlyArrayDyn<'_, f64>, c: usize) -> PyResult<ForceLimits> {
    let v = exactly("max_force", a, &[c, 2])?;
    let push = v.iter().step_by(2).copied().collect();
    let pull = v.iter().skip(1).step_by(2).copied().collect();
    Ok(ForceLimits::new(push, pull)?)
}

/// A float and an int array.
type FloatsInts<'py> = (Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<i32>>);

/// Runs `f` with the GIL released on a pool of `threads`.
fn detached<T: Send>(
    py: Python<'_>,
    threads: Option<Threads>,
    f: impl FnOnce() -> Result<T> + Send,
) -> PyResult<T> {
    let t = self::threads(threads);
    Ok(py.detach(move || with_threads(t, f).and_then(|r| r))?)
}

/// The largest `α >= 0` with `α d` held, and the binding input (−1 where
/// none), at every pose: `jacobian (..., M, C)`, `max_force (C, 2)`,
/// `direction (..., M)`.
#[pyfunction]
#[pyo3(signature = (jacobian, max_force, direction, threads=None))]
fn force_capability<'py>(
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
fn load_factor<'py>(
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

/// Task compliance `(..., M, M)`, stiffness `(..., M, M)`, the smallest
/// stiffness per part `(..., P)` and, with `direction (..., M)`, the
/// compliance along it `(...)`: `jacobian (..., M, C)`, `stiffness (C,)`,
/// `parts` lists of task coordinate indices.
#[pyfunction]
#[pyo3(signature = (jacobian, stiffness, parts, direction=None, threads=None))]
fn task_stiffness<'py>(
    py: Python<'py>,
    jacobian: PyReadonlyArrayDyn<'py, f64>,
    stiffness: PyReadonlyArrayDyn<'py, f64>,
    parts: Vec<Vec<usize>>,
    direction: Option<PyReadonlyArrayDyn<'py, f64>>,
    threads: Option<Threads>,
) -> PyResult<Bound<'py, PyDict>> {
    let (lead, m, c, jv) = self::jacobian(&jacobian)?;
    let k = exactly("stiffness", &stiffness, &[c])?;
    let d = match &direction {
        Some(a) => Some(exactly("direction", a, &with_tail(&lead, &[m]))?),
        None => None,
    };
    let n: usize = lead.iter().product();
    let np = parts.len();
    let (cm, km, sm, al) = detached(py, threads, move || {
        let (mut cm, mut km, mut sm) = (
            vec![0.0; n * m * m],
            vec![0.0; n * m * m],
            vec![0.0; n * np],
        );
        let mut al = d.as_ref().map(|_| vec![0.0; n]);
        let out = StiffnessBuffers {
            compliance: &mut cm,
            stiffness: &mut km,
            smallest: &mut sm,
            along: al.as_deref_mut(),
        };
        stiffness_batch(&jv, m, c, &k, &parts, d.as_deref(), out).map(|()| (cm, km, sm, al))
    })?;
    let out = PyDict::new(py);
    out.set_item("compliance", array(py, cm, &with_tail(&lead, &[m, m]))?)?;
    out.set_item("stiffness", array(py, km, &with_tail(&lead, &[m, m]))?)?;
    out.set_item("smallest", array(py, sm, &with_tail(&lead, &[np]))?)?;
    if let Some(al) = al {
        out.set_item("along", array(py, al, &lead)?)?;
    }
    Ok(out)
}

/// Joint angles `(..., N, 2)` (base, platform; rad), the least clearance
/// `(...)` (m) and its pair of legs `(..., 2)` (−1 where none): `base`,
/// `platform`, `base_axes`, `platform_axes` `(..., N, 3)` in the base
/// frame, `leg_diameter (N,)`.
#[pyfunction]
#[pyo3(signature = (base, platform, base_axes, platform_axes, leg_diameter, threads=None))]
#[allow(clippy::type_complexity)]
fn leg_limits<'py>(
    py: Python<'py>,
    base: PyReadonlyArrayDyn<'py, f64>,
    platform: PyReadonlyArrayDyn<'py, f64>,
    base_axes: PyReadonlyArrayDyn<'py, f64>,
    platform_axes: PyReadonlyArrayDyn<'py, f64>,
    leg_diameter: PyReadonlyArrayDyn<'py, f64>,
    threads: Option<Threads>,
) -> PyResult<(
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<i32>>,
)> {
    let (shape, b) = values(&base)?;
    let (lead, n) = match shape.as_slice() {
        [lead @ .., n, 3] if *n >= 1 => (lead.to_vec(), *n),
        _ => return Err(shape_error("base", "(..., N, 3)", &shape)),
    };
    let p = exactly("platform", &platform, &shape)?;
    let ba = exactly("base_axes", &base_axes, &shape)?;
    let pa = exactly("platform_axes", &platform_axes, &shape)?;
    let dia = exactly("leg_diameter", &leg_diameter, &[n])?;
    let poses: usize = lead.iter().product();
    let (angles, clearance, pair) = detached(py, threads, move || {
        let (mut an, mut cl, mut pr) = (
            vec![0.0; poses * 2 * n],
            vec![0.0; poses],
            vec![0; 2 * poses],
        );
        let out = LimitBuffers {
            angles: &mut an,
            clearance: &mut cl,
            pair: &mut pr,
        };
        limits_batch(n, &b, &p, &ba, &pa, &dia, out).map(|()| (an, cl, pr))
    })?;
    Ok((
        array(py, angles, &with_tail(&lead, &[n, 2]))?,
        array(py, clearance, &lead)?,
        array(py, pair, &with_tail(&lead, &[2]))?,
    ))
}

/// Adds the capability functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CAPABILITY_MAX_DIM", MAX_DIM)?;
    m.add_function(wrap_pyfunction!(force_capability, m)?)?;
    m.add_function(wrap_pyfunction!(load_factor, m)?)?;
    m.add_function(wrap_pyfunction!(task_stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(leg_limits, m)?)?;
    Ok(())
}
