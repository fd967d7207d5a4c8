//! What every capability call reads and how it runs: a batch of task
//! Jacobians `(..., M, C)`, arrays of an exact shape, and the core run with
//! the GIL released on a pool of `threads`.

use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;

use crate::core::batch::pool::with_threads;
use crate::core::capability::MAX_DIM;
use crate::core::Result;
use crate::python::convert::{shape_error, shape_str, values};
use crate::python::options::{threads, Threads};

/// A batch of Jacobians `(..., M, C)`: leading shape, `M`, `C`, values.
pub(super) fn jacobian(
    a: &PyReadonlyArrayDyn<'_, f64>,
) -> PyResult<(Vec<usize>, usize, usize, Vec<f64>)> {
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
pub(super) fn exactly(
    name: &str,
    a: &PyReadonlyArrayDyn<'_, f64>,
    want: &[usize],
) -> PyResult<Vec<f64>> {
    let (shape, v) = values(a)?;
    if shape != want {
        return Err(shape_error(name, &shape_str(want), &shape));
    }
    Ok(v)
}

/// Runs `f` with the GIL released on a pool of `threads`.
pub(super) fn detached<T: Send>(
    py: Python<'_>,
    threads: Option<Threads>,
    f: impl FnOnce() -> Result<T> + Send,
) -> PyResult<T> {
    let t = self::threads(threads);
    Ok(py.detach(move || with_threads(t, f).and_then(|r| r))?)
}
