//! The checks every `out=` shares: a caller-given NumPy array borrowed for
//! writing (dtype, shape, C order, writeable, no overlap), the keys of an
//! `out` dict known and present, and the caller's arrays handed back.

use numpy::{PyArrayDyn, PyArrayMethods, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::convert::shape_str;

fn borrow<'py, T: numpy::Element>(
    name: &str,
    value: &Bound<'py, PyAny>,
    dtype: &str,
) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    let a = value.cast::<PyArrayDyn<T>>().map_err(|_| {
        PyValueError::new_err(format!(
            "out['{name}'] must be a NumPy array of dtype {dtype}"
        ))
    })?;
    a.try_readwrite().map_err(|e| {
        PyValueError::new_err(format!(
            "out['{name}'] cannot be written: {e} (it must be writeable and share no memory \
             with another buffer or input)"
        ))
    })
}

/// `out[name]` borrowed for writing and checked: dtype `dtype` (`T`'s
/// name), shape `expected`, C order.
pub fn checked<'py, T: numpy::Element>(
    name: &str,
    value: &Bound<'py, PyAny>,
    dtype: &str,
    expected: &[usize],
) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    let a = borrow::<T>(name, value, dtype)?;
    if a.shape() != expected {
        return Err(PyValueError::new_err(format!(
            "out['{name}'] has shape {}, expected {}",
            shape_str(a.shape()),
            shape_str(expected)
        )));
    }
    if !a.is_c_contiguous() {
        return Err(PyValueError::new_err(format!(
            "out['{name}'] must be C-contiguous"
        )));
    }
    Ok(a)
}

/// Checks that every key of `out` is a str among `known`; `hint(name)` is
/// added to the message of an unknown one (why it is not known here).
pub fn known_names(
    out: &Bound<'_, PyDict>,
    known: &[&str],
    hint: impl Fn(&str) -> &'static str,
) -> PyResult<()> {
    for key in out.keys() {
        let name: String = key
            .extract()
            .map_err(|_| PyTypeError::new_err("out's keys must be field names (str)"))?;
        if !known.contains(&name.as_str()) {
            return Err(PyValueError::new_err(format!(
                "out: unknown field '{name}'{}",
                hint(&name)
            )));
        }
    }
    Ok(())
}

/// `out[name]`, or an error naming it missing from every field of `what`.
pub fn required<'py>(
    out: &Bound<'py, PyDict>,
    name: &str,
    what: &str,
) -> PyResult<Bound<'py, PyAny>> {
    out.get_item(name)?.ok_or_else(|| {
        PyValueError::new_err(format!(
            "out must hold every field of {what}; missing '{name}'"
        ))
    })
}

/// The result of a call that wrote into `out`: a new dict of the caller's
/// arrays under `names` (every one of them checked present before).
pub fn given_arrays<'py>(
    out: &Bound<'py, PyDict>,
    names: impl IntoIterator<Item = &'py str>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(out.py());
    for name in names {
        d.set_item(name, out.get_item(name)?)?;
    }
    Ok(d)
}
