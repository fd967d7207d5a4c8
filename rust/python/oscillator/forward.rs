//! Python entry point for the oscillator's forward kinematics at a batch of
//! measured lengths, into new arrays or, with `out=`, into the caller's
//! (every field, checked by name, dtype, shape, C order and writeability,
//! borrowed for writing while the GIL is released, then handed back).

use numpy::{PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::geometry::{geometry, GeometryArrays};
use super::poses::per_pose;
use crate::core::batch::buffers::zeroed;
use crate::core::batch::pool::with_threads;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::oscillator::batched::PerPose;
use crate::core::oscillator::forward::{
    forward_kinematics_batch, ForwardBuffers, Measured, Settings, DEFAULT_MAX_ITER, DEFAULT_TOL,
};
use crate::core::Result;
use crate::python::convert::{array, give, rows, shape_str, with_tail};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::{threads, MaxIter, Threads};
use crate::python::out::{checked, given_arrays, known_names, required};

/// The fields of [`forward_kinematics`], in the order of [`ForwardBuffers`].
const FIELDS: [&str; 5] = [
    "poses",
    "converged",
    "iterations",
    "residual",
    "within_stroke",
];

/// The new arrays of [`forward_kinematics`], in the order of [`FIELDS`].
type Owned = (Vec<f64>, Vec<bool>, Vec<i64>, Vec<f64>, Vec<bool>);

/// The caller's arrays of `out=`, borrowed for writing, in the order of
/// [`FIELDS`].
type Borrowed<'py> = (
    PyReadwriteArrayDyn<'py, f64>,
    PyReadwriteArrayDyn<'py, bool>,
    PyReadwriteArrayDyn<'py, i64>,
    PyReadwriteArrayDyn<'py, f64>,
    PyReadwriteArrayDyn<'py, bool>,
);

/// The poses of measured lengths `(..., 4)` (with l5 `(...)` or at
/// mid-stroke; from `initial` `(..., 4)` or the neutral pose), as a dict of
/// `poses`, `converged`, `iterations`, `residual` and `within_stroke`. With
/// `out` (a dict holding an array for each), the values are written into the
/// caller's arrays, which the dict then holds.
#[pyfunction]
#[pyo3(signature = (
    geometry_arrays, lengths, l5=None, initial=None, tol=DEFAULT_TOL, max_iter=None, threads=None,
    out=None
))]
#[allow(clippy::too_many_arguments)]
pub(super) fn forward_kinematics<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    lengths: PyReadonlyArrayDyn<'py, f64>,
    l5: Option<PyReadonlyArrayDyn<'py, f64>>,
    initial: Option<PyReadonlyArrayDyn<'py, f64>>,
    tol: f64,
    max_iter: Option<MaxIter>,
    threads: Option<Threads>,
    out: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let threads = self::threads(threads);
    // A `lengths` that is not `(..., 4)` is reported by `rows`.
    let mut given = match (&out, lengths.shape().split_last()) {
        (Some(d), Some((&4, lead))) => Some(borrow(d, lead)?),
        _ => None,
    };
    let buffers = given.as_mut().map(buffers_of).transpose()?;
    let (lead, rows_l) = rows::<[f64; 4]>("lengths", &lengths, threads)?;
    let l5 = per_pose(l5.as_ref(), &lead)?;
    let start = match &initial {
        None => None,
        Some(a) => {
            let (lead_i, p) = rows::<[f64; 4]>("initial", a, threads)?;
            if lead_i != lead {
                give(p);
                return Err(PyValueError::new_err(format!(
                    "initial must have the shape of lengths, {}, got {} (broadcast it first)",
                    shape_str(&with_tail(&lead, &[4])),
                    shape_str(&with_tail(&lead_i, &[4]))
                )));
            }
            Some(p)
        }
    };
    let settings = Settings {
        tol,
        max_iter: max_iter.map_or(DEFAULT_MAX_ITER, |m| m.0),
    };
    let result = py.detach(|| -> Result<Option<Owned>> {
        let n = rows_l.len();
        let r = with_threads(threads, || -> Result<Option<Owned>> {
            let input = Measured {
                lengths: &rows_l,
                l5: PerPose(l5.as_deref()),
                initial: start.as_deref(),
            };
            if let Some(out) = buffers {
                forward_kinematics_batch(&geo, input, settings, out, DEFAULT_CHUNK)?;
                return Ok(None);
            }
            let mut o: Owned = (
                zeroed("the poses", 4 * n)?,
                zeroed("the convergence flags", n)?,
                zeroed("the iteration counts", n)?,
                zeroed("the residuals", n)?,
                zeroed("the stroke flags", n)?,
            );
            let out = ForwardBuffers {
                poses: &mut o.0,
                converged: &mut o.1,
                iterations: &mut o.2,
                residual: &mut o.3,
                within_stroke: &mut o.4,
            };
            forward_kinematics_batch(&geo, input, settings, out, DEFAULT_CHUNK)?;
            Ok(Some(o))
        });
        r.and_then(|r| r)
    });
    give(rows_l);
    if let Some(p) = start {
        give(p);
    }
    let full = with_tail(&lead, &[4]);
    let owned = result.at(&[
        ArgShape {
            name: "lengths",
            shape: &full,
            row: 4,
        },
        ArgShape {
            name: "initial",
            shape: &full,
            row: 4,
        },
        ArgShape {
            name: "l5",
            shape: &lead,
            row: 1,
        },
    ])?;
    drop(given);
    let Some((poses, converged, iterations, residual, within)) = owned else {
        // Written into the caller's arrays, which the result holds.
        return match &out {
            Some(out) => given_arrays(out, FIELDS),
            None => Err(PyValueError::new_err("internal error: no output arrays")),
        };
    };
    let d = PyDict::new(py);
    d.set_item("poses", array(py, poses, &full)?)?;
    d.set_item("converged", array(py, converged, &lead)?)?;
    d.set_item("iterations", array(py, iterations, &lead)?)?;
    d.set_item("residual", array(py, residual, &lead)?)?;
    d.set_item("within_stroke", array(py, within, &lead)?)?;
    Ok(d)
}

/// Every array of `out`, borrowed for writing and checked against the
/// lengths' leading shape `lead`.
fn borrow<'py>(out: &Bound<'py, PyDict>, lead: &[usize]) -> PyResult<Borrowed<'py>> {
    known_names(out, &FIELDS, |_| "")?;
    let get = |name: &str| required(out, name, "the forward kinematics");
    let [poses, converged, iterations, residual, within] = FIELDS;
    Ok((
        checked(poses, &get(poses)?, "float64", &with_tail(lead, &[4]))?,
        checked(converged, &get(converged)?, "bool", lead)?,
        checked(iterations, &get(iterations)?, "int64", lead)?,
        checked(residual, &get(residual)?, "float64", lead)?,
        checked(within, &get(within)?, "bool", lead)?,
    ))
}

/// The core's view of the borrowed arrays.
fn buffers_of<'a>(b: &'a mut Borrowed<'_>) -> PyResult<ForwardBuffers<'a>> {
    let not_contiguous = |_| PyValueError::new_err("out's arrays must be C-contiguous");
    Ok(ForwardBuffers {
        poses: b.0.as_slice_mut().map_err(not_contiguous)?,
        converged: b.1.as_slice_mut().map_err(not_contiguous)?,
        iterations: b.2.as_slice_mut().map_err(not_contiguous)?,
        residual: b.3.as_slice_mut().map_err(not_contiguous)?,
        within_stroke: b.4.as_slice_mut().map_err(not_contiguous)?,
    })
}
