//! NumPy arrays in and out. Inputs are read through `as_array()` (any
//! strides, read-only is fine) and copied into owned Rust values, so the
//! core can run with the GIL released; outputs are Rust `Vec`s moved into
//! NumPy without a copy.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{Element, IntoPyArray, PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::errors::{to_py, ArgShape};
use crate::core::Geometry;

/// A NumPy shape as Python prints it: `(4, 3)`, `(5,)`, `()`.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(|n| n.to_string()).collect();
            format!("({})", parts.join(", "))
        }
    }
}

fn shape_error(name: &str, expected: &str, got: &[usize]) -> PyErr {
    PyValueError::new_err(format!(
        "{name} must have shape {expected}, got {}",
        shape_str(got)
    ))
}

/// An `R × C` array, exactly.
pub fn fixed<const R: usize, const C: usize>(
    name: &str,
    a: &PyReadonlyArrayDyn<'_, f64>,
) -> PyResult<[[f64; C]; R]> {
    let v = a.as_array();
    if v.shape() != [R, C] {
        return Err(shape_error(name, &shape_str(&[R, C]), v.shape()));
    }
    let mut out = [[0.0; C]; R];
    for ((r, c), x) in v.indexed_iter().map(|(i, x)| ((i[0], i[1]), x)) {
        out[r][c] = *x;
    }
    Ok(out)
}

/// A length-`N` vector, exactly.
pub fn vector<const N: usize>(name: &str, a: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<[f64; N]> {
    let v = a.as_array();
    if v.shape() != [N] {
        return Err(shape_error(name, &shape_str(&[N]), v.shape()));
    }
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(v.iter()) {
        *o = *x;
    }
    Ok(out)
}

/// An array of shape `(..., K)`, as its leading shape and its rows in C order.
pub fn rows<const K: usize>(
    name: &str,
    a: &PyReadonlyArrayDyn<'_, f64>,
) -> PyResult<(Vec<usize>, Vec<[f64; K]>)> {
    let v = a.as_array();
    let shape = v.shape();
    if shape.last() != Some(&K) {
        return Err(shape_error(name, &format!("(..., {K})"), shape));
    }
    let lead = shape[..shape.len() - 1].to_vec();
    let n: usize = lead.iter().product();
    let mut out = vec![[0.0; K]; n];
    // `iter()` walks in logical C order whatever the strides.
    for (k, x) in v.iter().enumerate() {
        out[k / K][k % K] = *x;
    }
    Ok((lead, out))
}

/// Any-shape array as its shape and values in C order.
pub fn values(a: &PyReadonlyArrayDyn<'_, f64>) -> (Vec<usize>, Vec<f64>) {
    let v = a.as_array();
    (v.shape().to_vec(), v.iter().copied().collect())
}

/// The four geometry arrays, validated by the core.
pub type GeometryArrays<'py> = (
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
    PyReadonlyArrayDyn<'py, f64>,
);

/// Builds a core [`Geometry`] from `(base (4,3), platform (4,3), stroke (4,2), max_rate (4,))`.
pub fn geometry(g: &GeometryArrays<'_>) -> PyResult<Geometry> {
    let base = fixed::<4, 3>("base", &g.0)?;
    let platform = fixed::<4, 3>("platform", &g.1)?;
    let stroke = fixed::<4, 2>("stroke", &g.2)?;
    let max_rate = vector::<4>("max_rate", &g.3)?;
    Geometry::new(base, platform, stroke, max_rate).map_err(|e| {
        to_py(
            e,
            &[
                ArgShape {
                    name: "base",
                    shape: &[4, 3],
                    row: 3,
                },
                ArgShape {
                    name: "platform",
                    shape: &[4, 3],
                    row: 3,
                },
                ArgShape {
                    name: "stroke",
                    shape: &[4, 2],
                    row: 2,
                },
                ArgShape {
                    name: "max_rate",
                    shape: &[4],
                    row: 1,
                },
            ],
        )
    })
}

/// Moves `data` into a NumPy array of `shape` (no copy).
pub fn array<'py, T: Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// `lead` followed by `tail`.
pub fn with_tail(lead: &[usize], tail: &[usize]) -> Vec<usize> {
    lead.iter().chain(tail).copied().collect()
}
