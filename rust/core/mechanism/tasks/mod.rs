//! The tasks of the shipped machines, one file each: the full six-axis pose
//! of a hexapod ([`six_axis`]), the 3-RPS's `(z, roll, pitch)` with its
//! parasitic motion solved ([`rps3`]), and the casing oscillator's casing
//! line ([`casing_line`]).

pub mod casing_line;
pub mod rps3;
pub mod six_axis;

use crate::core::error::{Error, Result};

/// Every coordinate of a row finite (`NonFinite` naming the flat index).
pub fn check_finite<const M: usize>(
    argument: &'static str,
    row: usize,
    e: &[f64; M],
) -> Result<()> {
    for (k, &v) in e.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                argument,
                index: M * row + k,
                value: v,
            });
        }
    }
    Ok(())
}
