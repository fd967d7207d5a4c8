//! Core errors to Python exceptions, in one place, with NumPy-style
//! multi-indices.
//!
//! `?` on a core [`Error`] gives a `PyErr` through `From<Error>`; where the
//! error may index into an argument, [`Locate::at`] adds the arguments'
//! shapes so that a flat index prints as `poses[1, 2]`.

use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::PyErr;

use crate::core::Error;

/// How to print indices into one argument: its NumPy shape, and how many
/// trailing values make one row (4 for poses, 1 for a 1-D axis).
#[derive(Debug, Clone, Copy)]
pub struct ArgShape<'a> {
    pub name: &'static str,
    pub shape: &'a [usize],
    pub row: usize,
}

/// `[i, j, k]` for a flat C-order index into `shape`, or `[flat]` when the
/// shape does not hold it.
fn unravel(mut flat: usize, shape: &[usize]) -> String {
    let total: usize = shape.iter().product();
    if shape.is_empty() || flat >= total {
        return if shape.is_empty() {
            String::new()
        } else {
            format!("[{flat}]")
        };
    }
    let mut idx = vec![0usize; shape.len()];
    for (k, &n) in shape.iter().enumerate().rev() {
        idx[k] = flat % n;
        flat /= n;
    }
    let parts: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
    format!("[{}]", parts.join(", "))
}

fn find<'a>(shapes: &'a [ArgShape<'a>], name: &str) -> Option<&'a ArgShape<'a>> {
    shapes.iter().find(|s| s.name == name)
}

/// Element position in `name` (flat element index).
fn element(shapes: &[ArgShape<'_>], name: &str, index: usize) -> String {
    match find(shapes, name) {
        Some(s) => unravel(index, s.shape),
        None => format!("[{index}]"),
    }
}

/// Row position in `name` (flat row index): the leading axes only.
fn row(shapes: &[ArgShape<'_>], name: &str, index: usize) -> String {
    match find(shapes, name) {
        Some(s) if s.row > 1 && !s.shape.is_empty() => {
            unravel(index, &s.shape[..s.shape.len() - 1])
        }
        Some(s) => unravel(index, s.shape),
        None => format!("[{index}]"),
    }
}

/// The message of `err`, with indices printed against `shapes`.
fn describe(err: &Error, shapes: &[ArgShape<'_>]) -> String {
    match err {
        Error::NonFinite {
            argument,
            index,
            value,
        } => format!(
            "{argument}{} is {value}; it must be finite",
            element(shapes, argument, *index)
        ),
        Error::OutOfRange {
            argument,
            index,
            value,
            limit,
        } => format!(
            "{argument}{} is {value:e} m; its magnitude must be at most {limit:e} m",
            element(shapes, argument, *index)
        ),
        Error::Tilted {
            argument,
            index,
            n_z,
        } => format!(
            "{argument}{} tilts the casing by 90 degrees or more \
             (n_z = cos(roll)*cos(pitch) = {n_z:.3e} <= 0)",
            row(shapes, argument, *index)
        ),
        Error::ZeroLength {
            argument,
            index,
            actuator,
            length,
        } => format!(
            "{argument}{}: actuator l{} has zero length ({length:.3e} m)",
            row(shapes, argument, *index),
            actuator + 1
        ),
        Error::TooLarge {
            poses,
            bytes_per_pose,
            needed,
            limit,
        } => format!(
            "the grid needs {} of output ({poses} poses x {bytes_per_pose} bytes), more than \
             the limit of {} (max_bytes); ask for fewer fields (fields=), give fewer values \
             to the axes, or raise max_bytes (None: no limit)",
            size(*needed),
            size(*limit)
        ),
        Error::OutOfMemory { what, bytes } => format!(
            "cannot allocate {what}: {} ({bytes} bytes); ask for fewer poses or fields",
            size(*bytes)
        ),
        other => other.to_string(),
    }
}

/// A size for messages: `24.27 GB` from 0.1 GB up, `2.5 MB` from 0.1 MB
/// up, else `100 bytes` (as `casing._memory.format_gb`).
fn size(bytes: u128) -> String {
    // u128 to f64 rounds to 53 bits, plenty for two printed decimals.
    let b = bytes as f64;
    if bytes >= 100_000_000 {
        format!("{:.2} GB", b / 1e9)
    } else if bytes >= 100_000 {
        format!("{:.1} MB", b / 1e6)
    } else {
        format!("{bytes} bytes")
    }
}

/// `MemoryError` for what cannot be allocated (buffers, or the threads'
/// stacks), `ValueError` for the rest.
fn to_py(err: Error, shapes: &[ArgShape<'_>]) -> PyErr {
    let msg = describe(&err, shapes);
    match err {
        Error::TooLarge { .. } | Error::OutOfMemory { .. } | Error::NoThreads { .. } => {
            PyMemoryError::new_err(msg)
        }
        _ => PyValueError::new_err(msg),
    }
}

impl From<Error> for PyErr {
    fn from(err: Error) -> PyErr {
        to_py(err, &[])
    }
}

/// Adds argument shapes to a core error on its way to Python.
pub trait Locate<T> {
    /// The result, its error located against `shapes`.
    fn at(self, shapes: &[ArgShape<'_>]) -> Result<T, PyErr>;
}

impl<T> Locate<T> for Result<T, Error> {
    fn at(self, shapes: &[ArgShape<'_>]) -> Result<T, PyErr> {
        self.map_err(|e| to_py(e, shapes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_unravel_in_c_order() {
        assert_eq!(unravel(7, &[2, 3, 4]), "[0, 1, 3]");
        assert_eq!(unravel(23, &[2, 3, 4]), "[1, 2, 3]");
        assert_eq!(unravel(0, &[]), "");
        let shapes = [ArgShape {
            name: "poses",
            shape: &[2, 3, 4],
            row: 4,
        }];
        let e = Error::Tilted {
            argument: "poses",
            index: 4,
            n_z: -0.5,
        };
        assert!(describe(&e, &shapes).starts_with("poses[1, 1] tilts"));
        let e = Error::NonFinite {
            argument: "poses",
            index: 5,
            value: f64::NAN,
        };
        assert_eq!(
            describe(&e, &shapes),
            "poses[0, 1, 1] is NaN; it must be finite"
        );
    }
}
