//! Python entry point for the shared numerics: the singular values of a
//! batch of 3×C matrices by the kernels' own SVD (for tests and tools).

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::core::numerics::svd_batch::singular_values;
use crate::python::convert::{array, shape_str, too_large, values, with_tail};

/// `(..., 3)`: σ1 ≥ σ2 ≥ σ3 of each matrix of `matrices` `(..., 3, C)`,
/// `C` from 3 to 6, as the batched measures compute them.
#[pyfunction]
pub(super) fn svd3_values<'py>(
    py: Python<'py>,
    matrices: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (shape, flat) = values(&matrices)?;
    let bad = || {
        PyValueError::new_err(format!(
            "matrices must have shape (..., 3, C) with C from 3 to 6, got {}",
            shape_str(&shape)
        ))
    };
    let (lead, tail) = match shape.len() {
        n if n >= 2 => shape.split_at(n - 2),
        _ => return Err(bad()),
    };
    if tail[0] != 3 || !(3..=6).contains(&tail[1]) {
        return Err(bad());
    }
    let n: usize = lead.iter().product();
    let mut out = Vec::new();
    out.try_reserve_exact(n)
        .map_err(|_| too_large("the singular values", 3 * n))?;
    out.resize(n, [0.0; 3]);
    macro_rules! run {
        ($c:literal) => {{
            let m: Vec<[[f64; $c]; 3]> = flat
                .chunks_exact(3 * $c)
                .map(|x| std::array::from_fn(|r| std::array::from_fn(|c| x[r * $c + c])))
                .collect();
            py.detach(|| singular_values::<$c>(&m, &mut out));
        }};
    }
    match tail[1] {
        3 => run!(3),
        4 => run!(4),
        5 => run!(5),
        _ => run!(6),
    }
    let flat_out: Vec<f64> = out.into_iter().flatten().collect();
    array(py, flat_out, &with_tail(lead, &[3]))
}
