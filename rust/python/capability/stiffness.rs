//! Task compliance and stiffness at every pose of a batch of task
//! Jacobians, from the inputs' stiffness: the smallest per part and the
//! compliance along a direction.

use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::arrays::{detached, exactly, jacobian};
use crate::core::capability::stiffness::{stiffness_batch, StiffnessBuffers};
use crate::python::convert::{array, with_tail};
use crate::python::options::Threads;

/// Task compliance `(..., M, M)`, stiffness `(..., M, M)`, the smallest
/// stiffness per part `(..., P)` and, with `direction (..., M)`, the
/// compliance along it `(...)`: `jacobian (..., M, C)`, `stiffness (C,)`,
/// `parts` lists of task coordinate indices.
#[pyfunction]
#[pyo3(signature = (jacobian, stiffness, parts, direction=None, threads=None))]
pub(super) fn task_stiffness<'py>(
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
