//! The PyO3 binding: converts NumPy arrays, validates shapes, releases the
//! GIL around the core, and maps core errors to Python exceptions. No
//! numerics here.

mod convert;
mod errors;
mod manipulability;
mod module;
mod oscillator;
mod parallel_drive;
