//! The oscillator's rotation matrices and inverse kinematics (the actuator
//! lengths of a batch of poses, into new arrays or `out=`).

use numpy::{
    PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use super::geometry::{geometry, GeometryArrays};
use super::poses::over_poses;
use crate::core::batch::buffers::zeroed;
use crate::core::batch::pool::with_threads;
use crate::core::batch::rows::DEFAULT_CHUNK;
use crate::core::oscillator::batched::inverse_kinematics_batch;
use crate::core::oscillator::kinematics::rotation_of;
use crate::core::oscillator::Pose;
use crate::core::{Error, Result};
use crate::python::convert::{array, shape_error, shape_str, values, with_tail};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::Threads;

/// `R = Rz(yaw)·Ry(pitch)·Rx(roll)` for arrays of one shape `S`: `S + (3, 3)`.
#[pyfunction]
pub(super) fn rotation<'py>(
    py: Python<'py>,
    roll: PyReadonlyArrayDyn<'py, f64>,
    pitch: PyReadonlyArrayDyn<'py, f64>,
    yaw: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (shape, r) = values(&roll)?;
    let (shape_p, p) = values(&pitch)?;
    let (shape_y, y) = values(&yaw)?;
    if shape_p != shape || shape_y != shape {
        return Err(PyValueError::new_err(
            "roll, pitch and yaw must have the same shape (broadcast them first)",
        ));
    }
    for (name, v) in [("roll", &r), ("pitch", &p), ("yaw", &y)] {
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            let e = Error::NonFinite {
                argument: name,
                index,
                value: v[index],
            };
            return Err(e).at(&[ArgShape {
                name,
                shape: &shape,
                row: 1,
            }]);
        }
    }
    let out = py.detach(move || -> Result<Vec<f64>> {
        // On the default pool: `zeroed` writes its zeros from the workers.
        let mut out = with_threads(None, || zeroed("the rotation matrices", 9 * r.len()))??;
        for (((m, &roll), &pitch), &yaw) in out.chunks_exact_mut(9).zip(&r).zip(&p).zip(&y) {
            let rot = rotation_of(&Pose::new(0.0, roll, pitch, yaw).trig());
            m.copy_from_slice(rot.as_flattened());
        }
        Ok(out)
    })?;
    array(py, out, &with_tail(&shape, &[3, 3]))
}

/// Actuator lengths `(..., 4)` for poses `(..., 4)` (with l5 `(...)`, or at
/// mid-stroke), into `out` when given (float64, the poses' shape, C order,
/// writeable, sharing no memory with an input), which is then returned.
#[pyfunction]
#[pyo3(signature = (geometry_arrays, poses, l5=None, threads=None, out=None))]
pub(super) fn inverse_kinematics<'py>(
    py: Python<'py>,
    geometry_arrays: GeometryArrays<'py>,
    poses: PyReadonlyArrayDyn<'py, f64>,
    l5: Option<PyReadonlyArrayDyn<'py, f64>>,
    threads: Option<Threads>,
    out: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let geo = geometry(&geometry_arrays)?;
    let Some(given) = out else {
        let (lead, lengths) = over_poses(py, &poses, l5.as_ref(), threads, |p, l5| {
            let mut lengths = zeroed("the lengths", 4 * p.len())?;
            inverse_kinematics_batch(&geo, p, l5, &mut lengths, DEFAULT_CHUNK).map(|()| lengths)
        })?;
        return Ok(array(py, lengths, &with_tail(&lead, &[4]))?.into_any());
    };
    if poses.shape().last() != Some(&4) {
        return Err(shape_error("poses", "(..., 4)", poses.shape()));
    }
    let mut buffer = lengths_out(&given, poses.shape())?;
    let lengths = buffer.as_slice_mut().map_err(|_| not_c_order())?;
    over_poses(py, &poses, l5.as_ref(), threads, |p, l5| {
        inverse_kinematics_batch(&geo, p, l5, lengths, DEFAULT_CHUNK)
    })?;
    drop(buffer);
    Ok(given)
}

/// `out` of [`inverse_kinematics`], borrowed for writing: float64, of the
/// poses' shape (`(..., 4)`, as the lengths), in C order.
fn lengths_out<'py>(
    out: &Bound<'py, PyAny>,
    shape: &[usize],
) -> PyResult<PyReadwriteArrayDyn<'py, f64>> {
    let a = out
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| PyTypeError::new_err("out must be a NumPy array of dtype float64"))?;
    if a.shape() != shape {
        return Err(PyValueError::new_err(format!(
            "out has shape {}, expected {} (the poses' shape)",
            shape_str(a.shape()),
            shape_str(shape)
        )));
    }
    if !a.is_c_contiguous() {
        return Err(not_c_order());
    }
    a.try_readwrite().map_err(|e| {
        PyValueError::new_err(format!(
            "out cannot be written: {e} (it must be writeable and share no memory with an input)"
        ))
    })
}

fn not_c_order() -> PyErr {
    PyValueError::new_err("out must be C-contiguous")
}
