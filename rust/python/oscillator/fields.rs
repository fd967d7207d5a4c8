//! `fields=` of the oscillator's grid: a sequence of grid field names,
//! parsed once into the core's [`Fields`].

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::core::oscillator::fields::Fields;
use crate::python::options::short_repr;

/// The most names `fields=` may hold (repeats included).
const MAX_FIELD_NAMES: usize = 1024;

/// `fields=`: a sequence of grid field names (not one string), at most
/// [`MAX_FIELD_NAMES`].
#[derive(Debug, Clone, Copy)]
pub struct FieldNames(pub Fields);

impl<'a, 'py> FromPyObject<'a, 'py> for FieldNames {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_instance_of::<PyString>() {
            return Err(PyTypeError::new_err(
                "fields must be a sequence of field names, not a string",
            ));
        }
        let not_names = || {
            PyTypeError::new_err(format!(
                "fields must be a sequence of field names, got {}",
                short_repr(&obj)
            ))
        };
        let mut names = Vec::new();
        for item in obj.try_iter().map_err(|_| not_names())? {
            // An endless iterator is not a list of names.
            if names.len() == MAX_FIELD_NAMES {
                return Err(PyValueError::new_err(format!(
                    "fields must hold at most {MAX_FIELD_NAMES} names"
                )));
            }
            let item = item?;
            let name = item.cast::<PyString>().map_err(|_| not_names())?;
            names.push(name.to_cow()?.into_owned());
        }
        Ok(FieldNames(Fields::parse(&names)?))
    }
}
