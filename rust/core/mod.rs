//! The pure numerical core: no Python types anywhere below this module.
//!
//! - [`numerics`]: lane-generic scalars, the one run-time choice of
//!   instruction set, small dense linear algebra, 3-vectors, `sin_cos`, dual
//!   numbers. Knows no machine.
//! - [`batch`]: chunking rows across rayon workers, thread pools, output
//!   buffers, ranges and normalisation. Knows no machine.
//! - [`oscillator`]: the casing oscillator (geometry, kinematics, Jacobians,
//!   manipulability measures, batches and grids).
//! - [`parallel_drive`]: the parallel-drive arm (3-DOF and six-axis
//!   dynamics, design conditions, batches).
//! - [`capability`]: what a machine delivers (force, stiffness, leg
//!   limits) from its task Jacobian or legs. Knows no machine.
//! - [`error`] and [`choice`]: the error type and named options, shared.
//!
//! A machine may use `numerics`, `batch`, `error` and `choice`; neither
//! machine uses the other, and `numerics` and `batch` use no machine.

pub mod batch;
pub mod capability;
pub mod choice;
pub mod error;
pub mod mechanism;
pub mod numerics;
pub mod oscillator;
pub mod parallel_drive;

pub use error::{Error, Result};
