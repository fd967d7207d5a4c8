//! Python entry point for the oscillator's Jacobians at a batch of poses,
//! into new arrays or, with `out=`, into the caller's (every field, checked
//! by name, dtype, shape, C order and writeability, borrowed for writing
//! while the GIL is released, then handed back in the result).

use numpy::{PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::geometry::{geometry, GeometryArrays};
use super::poses::over_poses;
use crate::core::batch::buffers::zeroed;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::oscillator::batched::{jacobians_batch, JacobianBuffers};
use crate::core::oscillator::Constraint;
use crate::core::Result;
use crate::python::convert::{array, with_tail};
use crate::python::options::{Opt, Threads};
use crate::python::out::{checked, given_arrays, known_names, required};

/// Each float output of [`jacobians`], by name, with its trailing shape.
const JACOBIAN_FIELDS: [(&str, &[usize]); 8] = [
    ("J_b", &[4, 6]),
    ("G", &[6, 4]),
    ("J_omega", &[4, 4]),
    ("J_v", &[4, 4]),
    ("J_T", &[3, 4]),
    ("J_R", &[3, 4]),
    ("lengths", &[4]),
    ("rcond", &[]),
];

/// The l5 Jacobians of a geometry with an l5, with their trailing shapes.
const JACOBIAN5_FIELDS: [(&str, &[usize]); 3] =
    [("J_v5", &[4, 5]), ("J_T5", &[3, 5]), ("J_R5", &[3, 5])];

/// The bool output of [`jacobians`].
const SINGULAR: &str = "singular";

/// Every Jacobian for poses `(..., 4)` (with l5 `(...)`, or at mid-stroke),
/// as a dict of arrays; `J_v5`, `J_T5`, `J_R5` with an l5. With `out` (a
/// dict holding an array for every one of these fields), the values are
/// written into the caller's arrays, which the dict then holds.
#[pyfunction]
#[pyo3(signature = (
    geometry_arrays, poses, l5=None, constraint=Opt(Constraint::Exact), threads=None, out=None
))]
pub(super) fn jacobians<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    l5: Option<PyReadonlyArrayDyn<'py, f64>>,
    constraint: Opt<Constraint>,
    threads: Option<Threads>,
    out: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry(&geometry_arrays)?;
    let fields = fields_of(geo.l5().is_some());
    // A `poses` that is not `(..., 4)` is reported by `over_poses`.
    if let (Some(out), Some((&4, lead))) = (&out, poses.shape().split_last()) {
        let (mut floats, mut singular) = borrow_all(out, lead, &fields)?;
        let not_contiguous = |_| PyValueError::new_err("out's arrays must be C-contiguous");
        let slices = floats
            .iter_mut()
            .map(|a| a.as_slice_mut().map_err(not_contiguous))
            .collect::<PyResult<Vec<_>>>()?;
        let buffers = buffers_of(slices, singular.as_slice_mut().map_err(not_contiguous)?);
        over_poses(py, &poses, l5.as_ref(), threads, |p, l5| {
            jacobians_batch(&geo, p, l5, constraint.0, buffers, DEFAULT_CHUNK)
        })?;
        drop((floats, singular));
        return given_arrays(out, fields.iter().map(|(name, _)| *name).chain([SINGULAR]));
    }
    let (lead, (floats, singular)) = over_poses(
        py,
        &poses,
        l5.as_ref(),
        threads,
        |p, l5| -> Result<(Vec<Vec<f64>>, Vec<bool>)> {
            let n = p.len();
            let mut floats = fields
                .iter()
                .map(|(_, tail)| zeroed("the Jacobians", n * tail.iter().product::<usize>()))
                .collect::<Result<Vec<_>>>()?;
            let mut singular = zeroed("the singular flags", n)?;
            let out = buffers_of(floats.iter_mut().map(|v| &mut v[..]), &mut singular);
            jacobians_batch(&geo, p, l5, constraint.0, out, DEFAULT_CHUNK)?;
            Ok((floats, singular))
        },
    )?;
    let d = PyDict::new(py);
    for (v, (name, tail)) in floats.into_iter().zip(&fields) {
        d.set_item(*name, array(py, v, &with_tail(&lead, tail))?)?;
    }
    d.set_item(SINGULAR, array(py, singular, &lead)?)?;
    Ok(d)
}

/// The float fields of a geometry with or without an l5, in the order of
/// [`JacobianBuffers`].
fn fields_of(has_l5: bool) -> Vec<(&'static str, &'static [usize])> {
    let five: &[_] = if has_l5 { &JACOBIAN5_FIELDS } else { &[] };
    JACOBIAN_FIELDS.iter().chain(five).copied().collect()
}

/// Every array of `out`, borrowed for writing and checked against the
/// poses' leading shape `lead`: the float fields in `fields`' order, then
/// the singular flags. An unknown or missing name is an error naming it.
fn borrow_all<'py>(
    out: &Bound<'py, PyDict>,
    lead: &[usize],
    fields: &[(&str, &[usize])],
) -> PyResult<(
    Vec<PyReadwriteArrayDyn<'py, f64>>,
    PyReadwriteArrayDyn<'py, bool>,
)> {
    let names: Vec<&str> = fields.iter().map(|(f, _)| *f).chain([SINGULAR]).collect();
    known_names(out, &names, |name| {
        if JACOBIAN5_FIELDS.iter().any(|(f, _)| *f == name) {
            " (the geometry has no l5)"
        } else {
            ""
        }
    })?;
    let get = |name: &str| required(out, name, "the Jacobians");
    let floats = fields
        .iter()
        .map(|(name, tail)| checked(name, &get(name)?, "float64", &with_tail(lead, tail)))
        .collect::<PyResult<Vec<_>>>()?;
    let singular = checked(SINGULAR, &get(SINGULAR)?, "bool", lead)?;
    Ok((floats, singular))
}

/// The core's view of the float buffers, in the order of [`fields_of`]
/// (the l5 Jacobians' last, when there), and the flags. A buffer missing
/// is an empty slice, which the core reports as of the wrong length.
fn buffers_of<'a>(
    floats: impl IntoIterator<Item = &'a mut [f64]>,
    singular: &'a mut [bool],
) -> JacobianBuffers<'a> {
    let mut floats = floats.into_iter();
    let mut next = || floats.next().unwrap_or_default();
    let (j_b, g, j_omega, j_v, j_t, j_r, lengths, rcond) = (
        next(),
        next(),
        next(),
        next(),
        next(),
        next(),
        next(),
        next(),
    );
    JacobianBuffers {
        j_b,
        g,
        j_omega,
        j_v,
        j_t,
        j_r,
        lengths,
        rcond,
        singular,
        j_v5: floats.next(),
        j_t5: floats.next(),
        j_r5: floats.next(),
    }
}
