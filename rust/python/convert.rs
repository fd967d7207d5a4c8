//! NumPy arrays in and out, for every machine.
//!
//! Inputs are read through `as_array()` (any strides; read-only is fine)
//! and copied into owned Rust values, so that the core can run with the GIL
//! released. Rows of `(..., K)` arrays go through one converter, [`rows`]:
//! sizes checked before anything is allocated, `MemoryError` when the copy
//! cannot be allocated, the copy made on the rayon pool, and buffers
//! recycled between calls. Outputs are Rust `Vec`s moved into NumPy without
//! a copy.

use std::sync::Mutex;

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{Element, IntoPyArray, PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::core::batch::pool::with_threads;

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

/// `ValueError`: `name must have shape {expected}, got {got}`.
pub fn shape_error(name: &str, expected: &str, got: &[usize]) -> PyErr {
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

/// A small any-shape array as its shape and values in C order.
pub fn values(a: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let v = a.as_array();
    let mut out = Vec::new();
    out.try_reserve_exact(v.len())
        .map_err(|_| too_large("an input copy", v.len()))?;
    out.extend(v.iter().copied());
    Ok((v.shape().to_vec(), out))
}

/// `MemoryError` for a copy of `values` f64 that cannot be allocated.
pub fn too_large(what: &str, values: usize) -> PyErr {
    PyMemoryError::new_err(format!(
        "cannot allocate {what} of {values} values ({:.3e} bytes)",
        values as f64 * 8.0
    ))
}

/// A row of `K` values with a pool of recycled buffers.
///
/// Copying an input into fresh memory costs more in page faults than in
/// the copy itself (about 3x on this project's VM), so input buffers are
/// kept between calls: at most [`POOL_BUFFERS`] per row type, each at most
/// [`POOL_BYTES`]. Larger batches use fresh memory and drop it.
pub trait Row: Copy + Send + Sync + 'static {
    /// A row of zeros.
    const ZERO: Self;
    /// Values per row.
    const WIDTH: usize;
    /// This row type's pool.
    fn pool() -> &'static Mutex<Vec<Vec<Self>>>;
    /// The values of a slice of rows, flat.
    fn flat(rows: &mut [Self]) -> &mut [f64];
}

macro_rules! row {
    ($($k:literal),*) => {$(
        impl Row for [f64; $k] {
            const ZERO: Self = [0.0; $k];
            const WIDTH: usize = $k;
            fn pool() -> &'static Mutex<Vec<Vec<Self>>> {
                static POOL: Mutex<Vec<Vec<[f64; $k]>>> = Mutex::new(Vec::new());
                &POOL
            }
            fn flat(rows: &mut [Self]) -> &mut [f64] {
                rows.as_flattened_mut()
            }
        }
    )*};
}
row!(3, 4, 6);

/// Buffers kept per row type (one per input of the arm's inverse dynamics).
const POOL_BUFFERS: usize = 3;
/// Largest buffer kept (bytes).
const POOL_BYTES: usize = 64 << 20;
/// Rows per task of the parallel copy.
const COPY_CHUNK: usize = 16_384;

fn locked<R: Row>() -> std::sync::MutexGuard<'static, Vec<Vec<R>>> {
    R::pool()
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// `n` rows of zeros, in a recycled buffer when one is free.
fn take<R: Row>(n: usize) -> PyResult<Vec<R>> {
    let mut buf = locked::<R>().pop().unwrap_or_default();
    buf.clear();
    buf.try_reserve_exact(n)
        .map_err(|_| too_large("an input copy", n.saturating_mul(R::WIDTH)))?;
    buf.resize(n, R::ZERO);
    Ok(buf)
}

/// Returns `buf` to its pool unless the pool is full or `buf` is large.
pub fn give<R: Row>(buf: Vec<R>) {
    if buf.capacity() * std::mem::size_of::<R>() <= POOL_BYTES {
        let mut pool = locked::<R>();
        if pool.len() < POOL_BUFFERS {
            pool.push(buf);
        }
    }
}

/// The rows of an array of shape `(..., K)` in C order (any strides), with
/// its leading shape. Hand the rows back with [`give`] when done.
pub fn rows<R: Row>(
    name: &str,
    a: &PyReadonlyArrayDyn<'_, f64>,
    threads: Option<usize>,
) -> PyResult<(Vec<usize>, Vec<R>)> {
    let k = R::WIDTH;
    let v = a.as_array();
    let shape = v.shape();
    if shape.last() != Some(&k) {
        return Err(shape_error(name, &format!("(..., {k})"), shape));
    }
    let lead = shape[..shape.len() - 1].to_vec();
    let mut out = take::<R>(lead.iter().product())?;
    let rows = R::flat(&mut out);
    // ndarray's `as_slice` is `Some` only in C order (numpy's `as_slice`
    // also accepts Fortran order, whose flat order is not the rows').
    match v.as_slice() {
        // One task's worth: copied here, not worth a trip to the pool.
        Some(flat) if flat.len() <= COPY_CHUNK * k => rows.copy_from_slice(flat),
        Some(flat) => {
            // Copied on the rayon pool: the GIL is held, but the workers
            // only read this slice, and the copy is most of the cost.
            with_threads(threads, || {
                rows.par_chunks_mut(COPY_CHUNK * k)
                    .zip(flat.par_chunks(COPY_CHUNK * k))
                    .for_each(|(dst, src)| dst.copy_from_slice(src))
            })?;
        }
        None => {
            for (d, x) in rows.iter_mut().zip(v.iter()) {
                *d = *x;
            }
        }
    }
    Ok((lead, out))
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
