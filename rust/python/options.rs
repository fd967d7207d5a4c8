//! Arguments parsed once, with one message each: named options (through
//! their core [`Choice`]) and counts (`threads`, `chunk`, `samples`,
//! `max_iter`), and the short reprs their messages quote.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString};

use crate::core::batch::pool::MAX_THREADS;
use crate::core::choice::Choice;

/// A named option: a Python `str` that is one of `T`'s names.
#[derive(Debug, Clone, Copy)]
pub struct Opt<T>(pub T);

impl<'a, 'py, T: Choice> FromPyObject<'a, 'py> for Opt<T> {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        match obj.cast::<PyString>() {
            Ok(s) => Ok(Opt(T::parse(&s.to_cow()?)?)),
            Err(_) => Err(T::unknown(short_repr(&obj)).into()),
        }
    }
}

/// `repr(obj)` for a message, cut to [`REPR_CHARS`] characters; `<type>`
/// when it has none (an int too long to print, say).
pub fn short_repr(obj: &Bound<'_, PyAny>) -> String {
    match obj.repr() {
        Ok(r) => {
            let text = r.to_string();
            if text.chars().count() > REPR_CHARS {
                let head: String = text.chars().take(REPR_CHARS - 3).collect();
                format!("{head}...")
            } else {
                text
            }
        }
        Err(_) => format!(
            "<{}>",
            obj.get_type()
                .name()
                .map_or_else(|_| "?".into(), |n| n.to_string())
        ),
    }
}

/// The longest value a message prints.
const REPR_CHARS: usize = 60;

/// A positive integer argument (a Python `int` or NumPy integer, not a
/// bool), at most `max`.
fn count(obj: Borrowed<'_, '_, PyAny>, name: &str, max: usize) -> PyResult<usize> {
    let bad = || {
        let bound = if max == usize::MAX {
            String::new()
        } else {
            format!(" (at most {max})")
        };
        PyValueError::new_err(format!(
            "{name} must be a positive integer{bound}, got {}",
            short_repr(&obj)
        ))
    };
    if obj.is_instance_of::<PyBool>() {
        return Err(bad());
    }
    let Ok(index) = obj.call_method0("__index__") else {
        return Err(bad());
    };
    match index.extract::<i128>() {
        Ok(n) if n >= 1 && n <= max as i128 => Ok(n as usize),
        _ => Err(bad()),
    }
}

/// `threads=`: worker threads, from 1 to [`MAX_THREADS`] (`None`: the
/// global pool).
#[derive(Debug, Clone, Copy)]
pub struct Threads(pub usize);

impl<'a, 'py> FromPyObject<'a, 'py> for Threads {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        count(obj, "threads", MAX_THREADS).map(Threads)
    }
}

/// `chunk=`: rows per parallel task, positive.
#[derive(Debug, Clone, Copy)]
pub struct Chunk(pub usize);

impl<'a, 'py> FromPyObject<'a, 'py> for Chunk {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        count(obj, "chunk", usize::MAX).map(Chunk)
    }
}

/// `samples=`: samples of l5's stroke, at least 2.
#[derive(Debug, Clone, Copy)]
pub struct Samples(pub usize);

impl<'a, 'py> FromPyObject<'a, 'py> for Samples {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        match count(obj, "samples", MAX_SAMPLES)? {
            1 => Err(PyValueError::new_err("samples must be at least 2, got 1")),
            n => Ok(Samples(n)),
        }
    }
}

/// Most samples of l5's stroke (a million: far past any use).
const MAX_SAMPLES: usize = 1_000_000;

/// `max_iter=`: most Newton steps per pose, positive.
#[derive(Debug, Clone, Copy)]
pub struct MaxIter(pub usize);

impl<'a, 'py> FromPyObject<'a, 'py> for MaxIter {
    type Error = PyErr;
    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        count(obj, "max_iter", MAX_ITER).map(MaxIter)
    }
}

/// Most Newton steps per pose.
const MAX_ITER: usize = 1_000_000;

/// The thread count of an optional `threads=`.
pub fn threads(t: Option<Threads>) -> Option<usize> {
    t.map(|Threads(n)| n)
}
