//! What a machine delivers, from its task Jacobian: force capability and
//! load factors (`force`), task compliance and stiffness (`stiffness`), and
//! the passive-joint and leg-collision limits of its legs (`limits`).
//!
//! Knows no machine. Per pose, a kernel takes the task Jacobian `J_v`
//! (M × C, row-major: task velocities `ė = J_v q̇` for input rates `q̇`), the
//! inputs' force limits (push, pull) or axial stiffnesses, or the legs as
//! segments in the base frame; a machine computes those and calls these.
//!
//! By virtual work the input forces that hold a generalised force `w` on
//! the task (the force and torque the machine exerts, conjugate to `ė`) are
//! `f = J_vᵀ w`; for more inputs than task coordinates this holds too when
//! no load acts on the extra coordinates (a guide's joint, say), and `f` is
//! then the only solution. A pose whose `J_v` holds a NaN (a singular pose)
//! gives NaN results and binding index −1, never an error.

pub mod eigen;
pub mod force;
pub mod lanes;
pub mod limits;
pub mod small;
pub mod stiffness;

use crate::core::error::{Error, Result};

/// The most task coordinates and inputs of a Jacobian (a hexapod has six,
/// a hexapod on guides twelve).
pub const MAX_DIM: usize = 12;

/// Rows per parallel task in the batches.
pub const CHUNK: usize = 1024;

/// The shape of a batch of task Jacobians: `poses` of `m × c`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shape {
    /// Task coordinates M.
    pub m: usize,
    /// Inputs C.
    pub c: usize,
}

impl Shape {
    /// Checks `1 <= m, c <= MAX_DIM` and that `jv` holds whole poses.
    pub fn checked(m: usize, c: usize, jv: &[f64]) -> Result<(Self, usize)> {
        for (name, n) in [("task coordinates", m), ("inputs", c)] {
            if n == 0 || n > MAX_DIM {
                return Err(Error::Invalid {
                    argument: "jacobian",
                    message: format!("{n} {name}; expected 1 to {MAX_DIM}"),
                });
            }
        }
        if !jv.len().is_multiple_of(m * c) {
            return Err(Error::Shape {
                argument: "jacobian",
                expected: format!("a multiple of {} values", m * c),
                got: jv.len().to_string(),
            });
        }
        Ok((Self { m, c }, jv.len() / (m * c)))
    }

    /// Values of one pose's Jacobian.
    pub fn size(&self) -> usize {
        self.m * self.c
    }
}

/// Checks that `values` has `n` finite values at least `min` (or above
/// `min` when `strict`); errors name `argument` and the flat index.
pub fn check_values(
    argument: &'static str,
    values: &[f64],
    n: usize,
    min: f64,
    strict: bool,
) -> Result<()> {
    if values.len() != n {
        return Err(Error::Shape {
            argument,
            expected: format!("{n} values"),
            got: values.len().to_string(),
        });
    }
    for (index, &value) in values.iter().enumerate() {
        if !value.is_finite() {
            return Err(Error::NonFinite {
                argument,
                index,
                value,
            });
        }
        if value < min || (strict && value == min) {
            let bound = if strict { "greater than" } else { "at least" };
            return Err(Error::Invalid {
                argument,
                message: format!("value [{index}] is {value}; it must be {bound} {min}"),
            });
        }
    }
    Ok(())
}

/// Checks that every value is finite; errors name `argument` and the index.
pub fn check_finite(argument: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite {
            argument,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}
