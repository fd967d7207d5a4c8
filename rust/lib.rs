//! casing: kinematics, manipulability and dynamics of parallel-mechanism machines.
//!
//! The crate is a pure Rust core ([`core`]) with an optional PyO3 binding
//! (the `python` feature) that only converts arrays, validates, releases the
//! GIL and maps errors. Everything numerical lives in [`core`] and is usable
//! without a Python interpreter.

pub mod core;

#[cfg(feature = "python")]
mod python;
