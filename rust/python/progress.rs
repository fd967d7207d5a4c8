//! Long computations: the GIL released, and between slabs a progress
//! callback and a Ctrl-C check, either of which may stop the work.

use std::ops::ControlFlow;

use pyo3::prelude::*;

use crate::core::{Error, Result};

/// Runs `work` with the GIL released, giving it an `on_slab(done, total)`
/// that checks for signals and calls `progress`. A signal or an exception
/// of `progress` cancels the work and is raised; any other result is
/// returned for the caller to locate.
pub fn with_progress<T: Send>(
    py: Python<'_>,
    progress: Option<&Py<PyAny>>,
    work: impl FnOnce(&mut dyn FnMut(usize, usize) -> ControlFlow<()>) -> Result<T> + Send,
) -> PyResult<Result<T>> {
    let mut stashed: Option<PyErr> = None;
    let result = py.detach(|| {
        let mut on_slab = |done: usize, total: usize| {
            Python::attach(|py| {
                let status = py.check_signals().and_then(|()| match progress {
                    Some(cb) => cb.call1(py, (done, total)).map(|_| ()),
                    None => Ok(()),
                });
                match status {
                    Ok(()) => ControlFlow::Continue(()),
                    Err(e) => {
                        stashed = Some(e);
                        ControlFlow::Break(())
                    }
                }
            })
        };
        work(&mut on_slab)
    });
    match (result, stashed) {
        (Err(Error::Cancelled), Some(e)) => Err(e),
        (r, _) => Ok(r),
    }
}
