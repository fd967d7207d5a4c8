//! The oscillator grid's `out=` (and its batch measures'): caller-given
//! NumPy arrays, one per requested field, checked (name, dtype, shape, C
//! order, writeable, no overlap; the checks in `crate::python::out`) and
//! borrowed for writing while the GIL is released, then handed back in the
//! result.

use numpy::PyReadwriteArrayDyn;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::core::oscillator::fields::{PART_FIELD_NAMES, PART_NAMES, POSE_FIELD_NAMES};
use crate::core::oscillator::grid::GridRest;
use crate::core::oscillator::grid_out::{GridOut, PartOut};
use crate::python::convert::array;
use crate::python::out::checked;

/// One borrowed buffer: float64, or bool for the flags.
enum Buffer<'py> {
    F64(PyReadwriteArrayDyn<'py, f64>),
    Bool(PyReadwriteArrayDyn<'py, bool>),
}

/// The arrays of `out=`, by field name, borrowed for writing.
pub struct OutArrays<'py> {
    arrays: Vec<(String, Bound<'py, PyAny>, Buffer<'py>)>,
}

/// The trailing dimensions of a field (`lengths` 4, `singular_values` 3).
fn tail(name: &str) -> Option<usize> {
    match name {
        "lengths" => Some(4),
        _ if name.ends_with(".singular_values") => Some(3),
        _ => None,
    }
}

fn is_field(name: &str) -> bool {
    POSE_FIELD_NAMES.contains(&name)
        || name.split_once('.').is_some_and(|(part, field)| {
            PART_NAMES.contains(&part) && PART_FIELD_NAMES.contains(&field)
        })
}

impl<'py> OutArrays<'py> {
    /// Borrows every array of `out` for a grid of `shape`.
    pub fn new(out: &Bound<'py, PyDict>, shape: &[usize]) -> PyResult<Self> {
        let mut arrays = Vec::with_capacity(out.len());
        for (key, value) in out.iter() {
            let name: String = key
                .extract()
                .map_err(|_| PyTypeError::new_err("out's keys must be field names (str)"))?;
            if !is_field(&name) {
                return Err(PyValueError::new_err(format!(
                    "out: unknown field '{name}'"
                )));
            }
            let mut expected = shape.to_vec();
            expected.extend(tail(&name));
            let buffer = if name == "reachable" || name == "singular" {
                Buffer::Bool(checked(&name, &value, "bool", &expected)?)
            } else {
                Buffer::F64(checked(&name, &value, "float64", &expected)?)
            };
            arrays.push((name, value, buffer));
        }
        Ok(Self { arrays })
    }

    /// The core's view of the buffers.
    pub fn grid_out(&mut self) -> PyResult<GridOut<'_>> {
        let mut out = GridOut::default();
        for (name, _, buffer) in &mut self.arrays {
            let not_contiguous =
                |_| PyValueError::new_err(format!("out['{name}'] must be C-contiguous"));
            match buffer {
                Buffer::Bool(a) => {
                    let s = Some(a.as_slice_mut().map_err(not_contiguous)?);
                    match name.as_str() {
                        "reachable" => out.reachable = s,
                        _ => out.singular = s,
                    }
                }
                Buffer::F64(a) => {
                    let s = Some(a.as_slice_mut().map_err(not_contiguous)?);
                    match name.split_once('.') {
                        None => out.lengths = s,
                        Some((p, field)) => {
                            let part: &mut PartOut<'_> = if p == "trans" {
                                &mut out.trans
                            } else {
                                &mut out.rot
                            };
                            let slot = match field {
                                "singular_values" => &mut part.singular_values,
                                "volume" => &mut part.volume,
                                "isotropy" => &mut part.isotropy,
                                "volume_norm" => &mut part.volume_norm,
                                "isotropy_norm" => &mut part.isotropy_norm,
                                _ => &mut part.index,
                            };
                            *slot = s;
                        }
                    }
                }
            }
        }
        Ok(out)
    }

    /// The caller's arrays under their names, the parts' in dicts `trans`
    /// and `rot` (returned apart, to add to).
    fn into_dicts(
        self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyDict>, [Bound<'py, PyDict>; 2])> {
        let d = PyDict::new(py);
        let parts = [PyDict::new(py), PyDict::new(py)];
        for (name, value, _) in self.arrays {
            match name.split_once('.') {
                None => d.set_item(name, value)?,
                Some((p, field)) => parts[usize::from(p == "rot")].set_item(field, value)?,
            }
        }
        Ok((d, parts))
    }

    /// The result dict of the batch measures: the caller's arrays under
    /// their names, the parts' in `trans` and `rot`.
    pub fn into_measures(self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (d, parts) = self.into_dicts(py)?;
        for (part, dict) in PART_NAMES.iter().zip(parts) {
            d.set_item(part, dict)?;
        }
        Ok(d)
    }

    /// The result dict of the grid: the caller's arrays under their names
    /// (the parts' in `trans` and `rot` with their ranges), and `best_l5`.
    pub fn into_result(
        self,
        py: Python<'py>,
        rest: GridRest,
        shape: &[usize],
    ) -> PyResult<Bound<'py, PyDict>> {
        let (d, parts) = self.into_dicts(py)?;
        for ((part, dict), (volume, isotropy)) in PART_NAMES.iter().zip(parts).zip(rest.ranges) {
            dict.set_item("volume_range", volume)?;
            dict.set_item("isotropy_range", isotropy)?;
            d.set_item(part, dict)?;
        }
        if let Some(v) = rest.best_l5 {
            d.set_item("best_l5", array(py, v, shape)?)?;
        }
        Ok(d)
    }
}
