//! Python entry point for the best l5 of the oscillator at a batch of poses,
//! into new arrays or, with `out=`, into the caller's (every field, checked
//! by name, dtype, shape, C order and writeability, borrowed for writing
//! while the GIL is released, then handed back).

use numpy::{PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::geometry::{geometry, GeometryArrays};
use super::poses::over_poses;
use crate::core::batch::buffers::zeroed;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::oscillator::redundancy::{best_l5_batch, BestBuffers, Objective, DEFAULT_SAMPLES};
use crate::core::oscillator::sweep::PoseList;
use crate::core::oscillator::Constraint;
use crate::core::Result;
use crate::python::convert::array;
use crate::python::options::{Opt, Samples, Threads};
use crate::python::out::{checked, given_arrays, known_names, required};

/// The fields of [`best_l5`], in the order of [`BestBuffers`].
const FIELDS: [&str; 3] = ["l5", "objective", "reachable"];

/// The caller's arrays of `out=`, borrowed for writing, in the order of
/// [`FIELDS`].
type Borrowed<'py> = (
    PyReadwriteArrayDyn<'py, f64>,
    PyReadwriteArrayDyn<'py, f64>,
    PyReadwriteArrayDyn<'py, bool>,
);

/// The best l5 of every pose `(..., 4)`, as a dict of `l5`, `objective`
/// and `reachable`, each of the poses' leading shape. With `out` (a dict
/// holding an array for each), the values are written into the caller's
/// arrays, which the dict then holds.
#[pyfunction]
#[pyo3(signature = (
    geometry_arrays, poses, objective=Opt(Objective::Margin), constraint=Opt(Constraint::Exact),
    samples=None, threads=None, out=None
))]
#[allow(clippy::too_many_arguments)]
pub(super) fn best_l5<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    objective: Opt<Objective>,
    constraint: Opt<Constraint>,
    samples: Option<Samples>,
    threads: Option<Threads>,
    out: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let samples = samples.map_or(DEFAULT_SAMPLES, |s| s.0);
    // A `poses` that is not `(..., 4)` is reported by `over_poses`.
    let mut given = match (&out, poses.shape().split_last()) {
        (Some(d), Some((&4, lead))) => Some(borrow(d, lead)?),
        _ => None,
    };
    let buffers = given.as_mut().map(buffers_of).transpose()?;
    let (lead, owned) = over_poses(py, &poses, None, threads, |p, _| {
        let n = p.len();
        let run = |out: BestBuffers<'_>| -> Result<()> {
            let (o, c) = (objective.0, constraint.0);
            best_l5_batch(&geo, &PoseList(p), o, c, samples, 0, n, out, DEFAULT_CHUNK)
        };
        if let Some(out) = buffers {
            return run(out).map(|()| None);
        }
        let mut l5 = zeroed("the best l5", n)?;
        let mut value = zeroed("the objectives", n)?;
        let mut reachable = zeroed("the reachable flags", n)?;
        run(BestBuffers {
            l5: Some(&mut l5),
            value: Some(&mut value),
            reachable: Some(&mut reachable),
        })?;
        Ok(Some((l5, value, reachable)))
    })?;
    drop(given);
    let Some((l5, value, reachable)) = owned else {
        // Written into the caller's arrays, which the result holds.
        return match &out {
            Some(out) => given_arrays(out, FIELDS),
            None => Err(PyValueError::new_err("internal error: no output arrays")),
        };
    };
    let d = PyDict::new(py);
    d.set_item("l5", array(py, l5, &lead)?)?;
    d.set_item("objective", array(py, value, &lead)?)?;
    d.set_item("reachable", array(py, reachable, &lead)?)?;
    Ok(d)
}

/// Every array of `out`, borrowed for writing and checked against the
/// poses' leading shape `lead`.
fn borrow<'py>(out: &Bound<'py, PyDict>, lead: &[usize]) -> PyResult<Borrowed<'py>> {
    known_names(out, &FIELDS, |_| "")?;
    let get = |name: &str| required(out, name, "the best l5");
    let [l5, value, reachable] = FIELDS;
    Ok((
        checked(l5, &get(l5)?, "float64", lead)?,
        checked(value, &get(value)?, "float64", lead)?,
        checked(reachable, &get(reachable)?, "bool", lead)?,
    ))
}

/// The core's view of the borrowed arrays.
fn buffers_of<'a>(b: &'a mut Borrowed<'_>) -> PyResult<BestBuffers<'a>> {
    let not_contiguous = |_| PyValueError::new_err("out's arrays must be C-contiguous");
    Ok(BestBuffers {
        l5: Some(b.0.as_slice_mut().map_err(not_contiguous)?),
        value: Some(b.1.as_slice_mut().map_err(not_contiguous)?),
        reachable: Some(b.2.as_slice_mut().map_err(not_contiguous)?),
    })
}
