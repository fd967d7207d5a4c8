//! The poses of the oscillator's batch calls: `poses (..., 4)` and one l5
//! per pose, read once, the core run on them with the GIL released, and its
//! errors located against the arguments.

use numpy::PyReadonlyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::core::batch::pool::with_threads;
use crate::core::oscillator::batched::PerPose;
use crate::core::Result;
use crate::python::convert::{give, rows, shape_str, values, with_tail};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::{threads, Threads};

/// One l5 per pose of leading shape `lead`, or `None`.
pub(super) fn per_pose(
    l5: Option<&PyReadonlyArrayDyn<'_, f64>>,
    lead: &[usize],
) -> PyResult<Option<Vec<f64>>> {
    let Some(a) = l5 else { return Ok(None) };
    let (shape, v) = values(a)?;
    if shape != lead {
        return Err(PyValueError::new_err(format!(
            "l5 must have the leading shape of the poses, {}, got {} (broadcast it first)",
            shape_str(lead),
            shape_str(&shape)
        )));
    }
    Ok(Some(v))
}

/// Reads `poses` `(..., 4)` and one l5 per pose (or none), runs `f` on them
/// with the GIL released, on a pool of `threads`, and returns the leading
/// shape and `f`'s result; errors are located against `poses` and `l5`.
pub(super) fn over_poses<T: Send>(
    py: Python<'_>,
    poses: &PyReadonlyArrayDyn<'_, f64>,
    l5: Option<&PyReadonlyArrayDyn<'_, f64>>,
    threads: Option<Threads>,
    f: impl FnOnce(&[[f64; 4]], PerPose<'_>) -> Result<T> + Send,
) -> PyResult<(Vec<usize>, T)> {
    let threads = self::threads(threads);
    let (lead, p) = rows::<[f64; 4]>("poses", poses, threads)?;
    let l5 = per_pose(l5, &lead)?;
    let result = py.detach(move || {
        let r = with_threads(threads, || f(&p, PerPose(l5.as_deref())));
        give(p);
        r.and_then(|r| r)
    });
    let full = with_tail(&lead, &[4]);
    let out = result.at(&[
        ArgShape {
            name: "poses",
            shape: &full,
            row: 4,
        },
        ArgShape {
            name: "l5",
            shape: &lead,
            row: 1,
        },
    ])?;
    Ok((lead, out))
}
